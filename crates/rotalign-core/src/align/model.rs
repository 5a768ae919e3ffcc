//! The fine-alignment error model: continuous F and G·Q_c·Gᵀ, and their discretisation.
//!
//! Stationary model (docs/theory.md §2.1, written in ENU):
//!
//! ```text
//! φ̇  = −[ω_ie×]φ − C_p^n (ε + b_GM + ẑ δK_z ω_z + ẑ δK_a |ω_z| + [M_xz ω_z, M_yz ω_z, 0]ᵀ) − C_p^n n_g
//! δv̇ = [f^n×]φ − 2[ω_ie×]δv + C_p^n ∇ + C_p^n n_a
//! ε̇ = n_rrw,   ∇̇ = n_arw,   ḃ_GM = −b_GM/τ + n_gm,   δK, M, r, clones constant
//! ```
//!
//! The rest of a sensor specification enters the same way, as estimated or considered blocks
//! (`kalman` module notes): the x/y scale factors and asymmetries (δK_i ω_i, δK_a,i |ω_i|), the
//! four misalignments the turntable does not excite (M_xy ω_y, M_yx ω_x, M_zx ω_x, M_zy ω_y),
//! and the time-varying bias profiles p(t) of gyros and accelerometers (drift, ramp, warm-up as
//! specified), each scaled by an amplitude state a_i of prior 1σ = 1 (the specification gives
//! the shape and the size; the sign and the exact size are unknown):
//!
//! ```text
//! φ̇ ∋ −C (δK∘ω + δK_a∘|ω| + M ω + a_g∘p_g(t)),      δv̇ ∋ C (a_a∘p_a(t))
//! ```
//!
//! ω is the gyro rate averaged over the step per axis; p(t) is taken at the middle of the step.
//!
//! ω_z is the rotation-axis gyro rate averaged over the step (the turntable rate plus the tiny
//! Earth-rate share). C_p^n is taken at the middle of the step, because at 18 °/s the IMU turns
//! 1.8° in 0.1 s. Discretisation: Φ = I + F·Δt + (F·Δt)²/2 and
//! Q_d = ½(Φ·GQ_cGᵀ·Φᵀ + GQ_cGᵀ)|Δt|. A negative Δt runs the model backwards in time (F → −F),
//! except for the Gauss–Markov block and the swaying base's linear-motion oscillators
//! (`sway`), whose stationary processes are time-reversible and keep decaying.

use crate::attitude::skew;
pub use crate::config::{DriftProfile, ProcessNoise, SpecPriors};
use crate::kalman::{Block, Mat, SparseRows, StateLayout};
use nalgebra::{Matrix3, Vector3};

/// What the model needs to know about one filter step.
#[derive(Clone, Copy, Debug)]
pub struct StepInputs {
    /// C_p^n at the middle of the step.
    pub c_pn_mid: Matrix3<f64>,
    /// Earth rate in n, rad/s.
    pub omega_ie_n: Vector3<f64>,
    /// Specific force in n, m/s².
    pub f_n: Vector3<f64>,
    /// Mean gyro rate per axis over the step, rad/s (ω_z: the rotation axis).
    pub omega: Vector3<f64>,
    /// Mean of |ω| per axis over the step, rad/s.
    pub omega_abs: Vector3<f64>,
    /// Specified gyro bias profile p_g at the middle of the step, rad/s per axis.
    pub gyro_drift: Vector3<f64>,
    /// Specified accelerometer bias profile p_a at the middle of the step, m/s² per axis.
    pub accel_drift: Vector3<f64>,
    /// Step length, s (negative when running backwards).
    pub dt: f64,
    /// Include the Coriolis block −2[ω_ie×] in the δv row.
    pub coriolis: bool,
    /// On a swaying base: the linear-motion lines (E, N, U) of the `SwayMotion` block.
    pub sway: Option<super::sway::Lines>,
}

fn put3(m: &mut Mat, r0: usize, c0: usize, b: &Matrix3<f64>) {
    for i in 0..3 {
        for j in 0..3 {
            m.add(r0 + i, c0 + j, b[(i, j)]);
        }
    }
}

fn put_col(m: &mut Mat, r0: usize, c: usize, v: &Vector3<f64>) {
    for i in 0..3 {
        m.add(r0 + i, c, v[i]);
    }
}

/// Continuous system matrix F, into `f` (cleared first).
pub fn system_matrix(layout: &StateLayout, s: &StepInputs, noise: &ProcessNoise, f: &mut Mat) {
    f.clear();
    let c = s.c_pn_mid;
    let f = &mut *f;
    let phi = layout.index(Block::Attitude).unwrap_or(0);
    let wx = skew(&s.omega_ie_n);
    put3(f, phi, phi, &(-wx));
    if let Some(dv) = layout.index(Block::Velocity) {
        put3(f, dv, phi, &skew(&s.f_n));
        if s.coriolis {
            put3(f, dv, dv, &(-2.0 * wx));
        }
        if let Some(ab) = layout.index(Block::AccelBias) {
            put3(f, dv, ab, &c);
        }
        if let Some(k) = layout.index(Block::AccelDrift) {
            for i in 0..3 {
                let col: Vector3<f64> = c.column(i).into();
                put_col(f, dv, k + i, &(col * s.accel_drift[i]));
            }
        }
    }
    if let Some(gb) = layout.index(Block::GyroBias) {
        put3(f, phi, gb, &(-c));
    }
    let col = |i: usize| -> Vector3<f64> { c.column(i).into() };
    let (w, wa) = (s.omega, s.omega_abs);
    if let Some(k) = layout.index(Block::GyroScaleZ) {
        put_col(f, phi, k, &(-col(2) * w.z));
    }
    if let Some(k) = layout.index(Block::GyroAsymmetryZ) {
        put_col(f, phi, k, &(-col(2) * wa.z));
    }
    if let Some(k) = layout.index(Block::GyroAxisMisalignment) {
        put_col(f, phi, k, &(-col(0) * w.z));
        put_col(f, phi, k + 1, &(-col(1) * w.z));
    }
    if let Some(k) = layout.index(Block::GyroScaleXY) {
        put_col(f, phi, k, &(-col(0) * w.x));
        put_col(f, phi, k + 1, &(-col(1) * w.y));
    }
    if let Some(k) = layout.index(Block::GyroAsymmetryXY) {
        put_col(f, phi, k, &(-col(0) * wa.x));
        put_col(f, phi, k + 1, &(-col(1) * wa.y));
    }
    if let Some(k) = layout.index(Block::GyroCrossMisalignment) {
        // [M_xy, M_yx, M_zx, M_zy]: gyro i's sensitivity to the rate about axis j.
        put_col(f, phi, k, &(-col(0) * w.y));
        put_col(f, phi, k + 1, &(-col(1) * w.x));
        put_col(f, phi, k + 2, &(-col(2) * w.x));
        put_col(f, phi, k + 3, &(-col(2) * w.y));
    }
    if let Some(k) = layout.index(Block::GyroDrift) {
        for i in 0..3 {
            put_col(f, phi, k + i, &(-col(i) * s.gyro_drift[i]));
        }
    }
    if let Some(gm) = layout.index(Block::GyroMarkov) {
        put3(f, phi, gm, &(-c));
        if let Some((_, tau)) = noise.gyro_markov {
            for i in 0..3 {
                f.add(gm + i, gm + i, -1.0 / tau);
            }
        }
    }
    if let Some(lines) = &s.sway {
        super::sway::system_entries(layout, lines, f);
    }
}

/// Continuous noise covariance G·Q_c·Gᵀ, into `q` (cleared first).
pub fn noise_matrix(layout: &StateLayout, s: &StepInputs, noise: &ProcessNoise, q: &mut Mat) {
    q.clear();
    let c = s.c_pn_mid;
    let rotate =
        |d: &[f64; 3]| c * Matrix3::from_diagonal(&Vector3::new(d[0] * d[0], d[1] * d[1], d[2] * d[2])) * c.transpose();
    let phi = layout.index(Block::Attitude).unwrap_or(0);
    put3(q, phi, phi, &rotate(&noise.gyro_white));
    if let Some(dv) = layout.index(Block::Velocity) {
        put3(q, dv, dv, &rotate(&noise.accel_white));
    }
    let diag = |q: &mut Mat, start: Option<usize>, d: [f64; 3]| {
        if let Some(i0) = start {
            for (i, v) in d.iter().enumerate() {
                q.add(i0 + i, i0 + i, v * v);
            }
        }
    };
    diag(q, layout.index(Block::GyroBias), noise.gyro_bias_walk);
    diag(q, layout.index(Block::AccelBias), noise.accel_bias_walk);
    if let (Some(gm), Some((sigma, tau))) = (layout.index(Block::GyroMarkov), noise.gyro_markov) {
        diag(q, Some(gm), sigma.map(|s| s * (2.0 / tau).sqrt()));
    }
    if let Some(lines) = &s.sway {
        super::sway::noise_entries(layout, lines, q);
    }
}

/// Buffers of one discretisation, reused from step to step (no allocation in the loop).
#[derive(Clone, Debug)]
pub struct Discretizer {
    f: Mat,
    f2: Mat,
    phi: Mat,
    qc: Mat,
    scratch: Mat,
    qd: Mat,
    /// Φ of the last step, by its non-zeros.
    pub phi_sparse: SparseRows,
}

impl Discretizer {
    /// Buffers for n states.
    pub fn new(n: usize) -> Self {
        Self {
            f: Mat::zeros(n),
            f2: Mat::zeros(n),
            phi: Mat::zeros(n),
            qc: Mat::zeros(n),
            scratch: Mat::zeros(n),
            qd: Mat::zeros(n),
            phi_sparse: SparseRows::default(),
        }
    }

    /// Φ (as [`Self::phi_sparse`]) and Q_d for one step.
    pub fn step(&mut self, layout: &StateLayout, s: &StepInputs, noise: &ProcessNoise) -> (&SparseRows, &Mat) {
        let n = layout.len();
        system_matrix(layout, s, noise, &mut self.f);
        // F·Δt; the Gauss–Markov decay stays forward in |Δt| (see the module notes).
        for x in self.f.data_mut() {
            *x *= s.dt;
        }
        if let (Some(g), true) = (layout.index(Block::GyroMarkov), s.dt < 0.0) {
            for i in g..g + 3 {
                self.f.set(i, i, -self.f.get(i, i));
            }
        }
        if let (Some(lines), true) = (&s.sway, s.dt < 0.0) {
            super::sway::reverse_damping(layout, lines, &mut self.f);
        }
        self.phi_sparse.load(&self.f);
        self.phi_sparse.mul_into(&self.f, &mut self.f2);
        for ((p, fv), f2v) in self.phi.data_mut().iter_mut().zip(self.f.data()).zip(self.f2.data()) {
            *p = fv + 0.5 * f2v;
        }
        for i in 0..n {
            self.phi.add(i, i, 1.0);
        }
        self.phi_sparse.load(&self.phi);
        noise_matrix(layout, s, noise, &mut self.qc);
        // Φ·Q_c·Φᵀ block by block: Q_c is non-zero only in a few diagonal blocks (φ, δv, bias
        // walks, Gauss–Markov), so Σ_b Φ[:,b]·Q_bb·Φ[:,b]ᵀ costs a fraction of a full product.
        self.qd.clear();
        for &(block, start) in layout.blocks() {
            let k = block.size();
            let q_is_zero = (start..start + k).all(|a| (start..start + k).all(|b| self.qc.get(a, b) == 0.0));
            if q_is_zero {
                continue;
            }
            // W = Φ[:, b]·Q_bb (n×k), kept in the first k columns of `scratch`.
            for i in 0..n {
                for b in 0..k {
                    let w: f64 = (0..k).map(|a| self.phi.get(i, start + a) * self.qc.get(start + a, start + b)).sum();
                    self.scratch.set(i, b, w);
                }
            }
            for i in 0..n {
                if (0..k).all(|b| self.scratch.get(i, b) == 0.0) {
                    continue;
                }
                for j in i..n {
                    let v: f64 = (0..k).map(|b| self.scratch.get(i, b) * self.phi.get(j, start + b)).sum();
                    if v != 0.0 {
                        self.qd.add(i, j, v);
                        if j != i {
                            self.qd.add(j, i, v);
                        }
                    }
                }
            }
        }
        let half_dt = 0.5 * s.dt.abs();
        for (q, qc) in self.qd.data_mut().iter_mut().zip(self.qc.data()) {
            *q = (*q + qc) * half_dt;
        }
        (&self.phi_sparse, &self.qd)
    }
}
