//! rotalign-core: the physics of initial alignment for rotation-modulated strapdown INS.
//!
//! Frames: n = East-North-Up; carrier b and IMU p = right-front-up; the IMU turns about z
//! (up) by the encoder angle θ, C_p^b = Rz(θ). SI everywhere; [`units`] converts.
//!
//! Modules, one concern each:
//! * [`units`] — datasheet units ↔ SI
//! * [`attitude`] — DCM, quaternion, rotation vector, Euler angles, φ-angle
//! * [`earth`] — WGS-84 gravity, Earth rate, radii
//! * [`scheme`] — rotation schedules, exact θ(t), θ̇(t), θ̈(t)
//! * [`truth`] — exact increments for a still carrier with a turning IMU
//! * [`sea`] — a moored ship's sway and the exact increments on it
//! * [`sensor`] — the gyro/accelerometer error model, seeded streams
//! * [`encoder`] — the encoder's error set of a simulated log (sense, scale, latency, LSB, offset)
//! * [`lsb`] — the step of a quantised encoder column, and the aid's noise floor for it
//! * [`modulation`] — period and window averages of each error term, predicted effects
//! * [`strapdown`] — attitude and velocity update with coning/sculling
//! * [`kalman`] — the error-state filter with named state blocks
//! * [`config`] — what an alignment is told (the configuration types) and its estimate record
//! * [`align`] — coarse (analytic, inertial-frame) and fine alignment, multi-pass
//! * [`base`] — is the base still or swaying (from the log, the IMU's own turn removed)
//! * [`checks`] — data-integrity checks of a log (time base, gravity, axes, encoder, latitude)
//! * [`pipeline`] — the alignment as a user runs it: checks, filter, checks on its answer
//! * [`findings`] — integrity findings (checks, innovation monitors) as numbers
//! * [`montecarlo`] — parallel seeded simulate+align runs
//! * [`allan`] — overlapping Allan deviation (noise identification and tests)
//! * [`noise`] — the log's own white and bounded noise terms, each with a 1σ
//! * [`logfmt`] — the IMU log CSV text format (parse and write bytes; no file I/O)

#![deny(missing_docs)]

pub mod align;
pub mod allan;
pub mod attitude;
pub mod base;
pub mod checks;
pub mod config;
pub mod earth;
pub mod encoder;
pub mod error;
pub mod findings;
pub mod kalman;
pub mod logfmt;
pub mod lsb;
pub mod modulation;
pub mod montecarlo;
pub mod noise;
pub mod pipeline;
pub mod quadrature;
pub mod scheme;
pub mod sea;
pub mod sensor;
pub mod strapdown;
pub mod truth;
pub mod units;

pub use error::{CoreError, CoreResult};
