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
///
/// Only the states with dynamics are worked on: F's non-zero rows are φ, δv and the few
/// Markov blocks, every other row of Φ is the identity's, and Q_c is block-diagonal with few
/// non-zero blocks, so Φ·Q_c·Φᵀ touches only the rows of Φ that reach those blocks.
#[derive(Clone, Debug)]
pub struct Discretizer {
    f: Mat,
    qc: Mat,
    qd: Mat,
    /// F's rows that hold a non-zero.
    rows: Vec<usize>,
    /// One row of Φ, dense.
    row: Vec<f64>,
    /// For one noise block: the rows of Φ reaching it, and their k entries in it, and W = Φ·Q.
    reach: Vec<usize>,
    phi_block: Vec<f64>,
    w: Vec<f64>,
    /// Per row of Q_d: whether the last step wrote it (all others are zero).
    qd_rows: Vec<bool>,
    /// Φ of the last step, by its non-zeros.
    pub phi_sparse: SparseRows,
}

impl Discretizer {
    /// Buffers for n states.
    pub fn new(n: usize) -> Self {
        Self {
            f: Mat::zeros(n),
            qc: Mat::zeros(n),
            qd: Mat::zeros(n),
            rows: Vec::with_capacity(n),
            row: vec![0.0; n],
            reach: Vec::with_capacity(n),
            phi_block: Vec::new(),
            w: Vec::new(),
            qd_rows: vec![false; n],
            phi_sparse: SparseRows::default(),
        }
    }

    /// Φ (as [`Self::phi_sparse`]) and Q_d for one step.
    pub fn step(&mut self, layout: &StateLayout, s: &StepInputs, noise: &ProcessNoise) -> (&SparseRows, &Mat) {
        let n = layout.len();
        system_matrix(layout, s, noise, &mut self.f);
        // F·Δt over F's non-zero rows only (the others are zero and never read), which are kept
        // in `rows`; a row Δt scales to zero (an underflow) is not one of them, and the sign
        // changes below keep the magnitudes. A bitwise OR of the magnitudes finds them (it
        // vectorises, unlike a branch per element). The Gauss–Markov decay stays forward in
        // |Δt| (see the module notes).
        let nonzero = |row: &[f64]| row.iter().fold(0u64, |acc, v| acc | (v.to_bits() << 1)) != 0;
        self.rows.clear();
        for i in 0..n {
            let row = &mut self.f.data_mut()[i * n..(i + 1) * n];
            if nonzero(row) {
                row.iter_mut().for_each(|x| *x *= s.dt);
                if nonzero(row) {
                    self.rows.push(i);
                }
            }
        }
        if let (Some(g), true) = (layout.index(Block::GyroMarkov), s.dt < 0.0) {
            for i in g..g + 3 {
                self.f.set(i, i, -self.f.get(i, i));
            }
        }
        if let (Some(lines), true) = (&s.sway, s.dt < 0.0) {
            super::sway::reverse_damping(layout, lines, &mut self.f);
        }
        // Φ = I + FΔt + (FΔt)²/2, row by row; (F²)_i = Σ_k F_ik F_k sums only F's non-zero rows.
        let f = self.f.data();
        self.phi_sparse.clear(n);
        for i in 0..n {
            if self.rows.binary_search(&i).is_err() {
                self.phi_sparse.push_row(&[(i, 1.0)]);
                continue;
            }
            let fi = &f[i * n..(i + 1) * n];
            self.row.iter_mut().for_each(|x| *x = 0.0);
            for &k in &self.rows {
                let fik = fi[k];
                if fik == 0.0 {
                    continue;
                }
                for (o, fv) in self.row.iter_mut().zip(&f[k * n..(k + 1) * n]) {
                    *o += fik * fv;
                }
            }
            for (o, fv) in self.row.iter_mut().zip(fi) {
                *o = fv + 0.5 * *o;
            }
            self.row[i] += 1.0;
            self.phi_sparse.push_dense_row(&self.row);
        }
        noise_matrix(layout, s, noise, &mut self.qc);
        // Φ·Q_c·Φᵀ block by block: Σ_b Φ[:,b]·Q_bb·Φ[:,b]ᵀ over the few non-zero blocks of Q_c,
        // each over the rows of Φ that reach the block. Only the rows of Q_d written last step
        // are cleared (the others are still zero), and only the rows written now (those
        // reaching a block, and the blocks' own: Q_c is block-diagonal) are finished below.
        for (i, written) in self.qd_rows.iter_mut().enumerate() {
            if std::mem::take(written) {
                self.qd.data_mut()[i * n..(i + 1) * n].fill(0.0);
            }
        }
        for &(block, start) in layout.blocks() {
            let k = block.size();
            let cols = start..start + k;
            if cols.clone().all(|a| cols.clone().all(|b| self.qc.get(a, b) == 0.0)) {
                continue;
            }
            // Q_c's block exactly symmetric (a rotated diagonal C·D·Cᵀ is so only to rounding),
            // so that Q_d and P are.
            for a in cols.clone() {
                for b in a + 1..start + k {
                    let m = 0.5 * (self.qc.get(a, b) + self.qc.get(b, a));
                    self.qc.set(a, b, m);
                    self.qc.set(b, a, m);
                }
            }
            self.reach.clear();
            self.phi_block.clear();
            for i in 0..n {
                let (c, v) = self.phi_sparse.row(i);
                if !c.iter().any(|j| cols.contains(j)) {
                    continue;
                }
                self.reach.push(i);
                let base = self.phi_block.len();
                self.phi_block.resize(base + k, 0.0);
                for (j, x) in c.iter().zip(v).filter(|(j, _)| cols.contains(j)) {
                    self.phi_block[base + j - start] = *x;
                }
            }
            for &i in &self.reach {
                self.qd_rows[i] = true;
            }
            self.qd_rows[cols.clone()].iter_mut().for_each(|w| *w = true);
            // W = Φ[reach, b]·Q_bb.
            let m = self.reach.len();
            self.w.clear();
            for r in 0..m {
                for b in 0..k {
                    let w: f64 = (0..k).map(|a| self.phi_block[r * k + a] * self.qc.get(start + a, start + b)).sum();
                    self.w.push(w);
                }
            }
            for r in 0..m {
                let wi = &self.w[r * k..(r + 1) * k];
                for c in r..m {
                    let v: f64 = (0..k).map(|b| wi[b] * self.phi_block[c * k + b]).sum();
                    let (i, j) = (self.reach[r], self.reach[c]);
                    self.qd.add(i, j, v);
                    if j != i {
                        self.qd.add(j, i, v);
                    }
                }
            }
        }
        let half_dt = 0.5 * s.dt.abs();
        for i in (0..n).filter(|&i| self.qd_rows[i]) {
            let (qd, qc) = (&mut self.qd.data_mut()[i * n..(i + 1) * n], &self.qc.data()[i * n..(i + 1) * n]);
            for (q, qc) in qd.iter_mut().zip(qc) {
                *q = (*q + qc) * half_dt;
            }
        }
        (&self.phi_sparse, &self.qd)
    }
}
