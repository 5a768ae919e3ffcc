//! Error-state Kalman filter with named state blocks.
//!
//! The state is a concatenation of [`Block`]s chosen at run time ([`StateLayout`]); every index
//! is looked up by name, never written as a number. The base blocks of fine alignment are
//! φ(3), δv(3), ε^p(3), ∇^p(3) (PSINS `alignvn`'s 12 states); the optional ones follow
//! docs/theory.md §2.3–§2.4.
//!
//! A block is either *estimated* or *considered*. A considered block c is never estimated (its
//! gain is zero) and the estimated states' gains are those of the filter that ignores c
//! ("consider covariance", not the Schmidt gain); P is then the *true* covariance of the errors
//! of that filter, c's share included. The filter's own covariance is the Schur complement
//! P_f = P_xx − P_xc P_cc⁻¹ P_cx (P_cc stays the constant diagonal prior: ċ = 0, no gain), so
//! the gain k = P_f hᵀ/(h P_f hᵀ + r) costs O(n·n_c) more than the plain one, and the Joseph
//! form below, valid for any gain, keeps the augmented P exact. Why not the Schmidt gain: it
//! treats the considered errors as measurement noise and, with a large considered term (a
//! misalignment times the turntable rate acts like a 3 °/h bias), stops learning the heading
//! from the measurements altogether; the ignoring filter learns it, since those terms are
//! nearly orthogonal to the heading signature, and its σ still covers them honestly.
//!
//! Numerics: time update P ← Φ P Φᵀ + Q_d; measurement update one scalar at a time (R is
//! diagonal) in Joseph form, P ← (I − k h)P(I − k h)ᵀ + k r kᵀ, written as
//! P − k aᵀ − a kᵀ + s k kᵀ with a = P hᵀ and s = h P hᵀ + r (O(n²), valid for any gain), then
//! symmetrised; the diagonal is floored at zero variance and a non-positive innovation variance
//! is refused, so P stays symmetric positive definite.
//!
//! API: [`Block`], [`StateLayout`], [`Kalman::new`], [`Kalman::predict`],
//! [`Kalman::update_scalar`], [`Kalman::sigma`].

use crate::error::{CoreError, CoreResult};

/// A named block of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Block {
    /// Attitude error φ in n (E, N, U), rad.
    Attitude,
    /// Velocity error δv in n, m/s.
    Velocity,
    /// Gyro bias ε in p, rad/s.
    GyroBias,
    /// Accelerometer bias ∇ in p, m/s².
    AccelBias,
    /// Rotation-axis (z) gyro symmetric scale-factor error δK_z.
    GyroScaleZ,
    /// Rotation-axis gyro asymmetric scale-factor error δK_a,z (error δK_a,z·|ω_z|).
    GyroAsymmetryZ,
    /// Sensitivity of the x and y gyros to the rotation rate: M_xz, M_yz, rad.
    GyroAxisMisalignment,
    /// Symmetric scale-factor errors of the x and y gyros, δK_x, δK_y.
    GyroScaleXY,
    /// Asymmetric scale-factor errors of the x and y gyros, δK_a,x, δK_a,y.
    GyroAsymmetryXY,
    /// The gyro misalignments not excited by the turntable: M_xy, M_yx, M_zx, M_zy, rad.
    GyroCrossMisalignment,
    /// Amplitudes (1σ = 1) of the specified time-varying gyro bias profile per axis
    /// (drift, ramp, warm-up), dimensionless.
    GyroDrift,
    /// Amplitudes (1σ = 1) of the specified time-varying accelerometer bias profile per axis.
    AccelDrift,
    /// First-order Gauss–Markov gyro bias in p, rad/s.
    GyroMarkov,
    /// Accelerometer lever arm from the rotation axis in p, m.
    LeverArm,
    /// Clone of φ_U at the start (the encoder heading-constancy reference), rad.
    HeadingClone,
    /// Clone of the whole φ at the start (three-axis encoder constancy), rad.
    AttitudeClone,
    /// Swaying base: the rotation-axis point's lever arm from the ship's centre of rotation, in
    /// the carrier frame b, m (`align::sway`).
    SwayLeverArm,
    /// Swaying base: the linear motion of the centre of rotation, second-order Markov per n
    /// axis: displacement (E, N, U) then velocity (E, N, U), m and m/s (`align::sway`).
    SwayMotion,
    /// Swaying base with the encoder aid: the carrier's yaw about its mean and its rate,
    /// second-order Markov, rad and rad/s (`align::sway`).
    SwayYaw,
}

impl Block {
    /// Number of states in the block.
    pub fn size(self) -> usize {
        match self {
            Block::Attitude | Block::Velocity | Block::GyroBias | Block::AccelBias => 3,
            Block::GyroMarkov | Block::LeverArm | Block::AttitudeClone | Block::SwayLeverArm => 3,
            Block::SwayMotion => 6,
            Block::SwayYaw => 2,
            Block::GyroDrift | Block::AccelDrift => 3,
            Block::GyroCrossMisalignment => 4,
            Block::GyroAxisMisalignment | Block::GyroScaleXY | Block::GyroAsymmetryXY => 2,
            Block::GyroScaleZ | Block::GyroAsymmetryZ | Block::HeadingClone => 1,
        }
    }

    /// Name used in results and configuration.
    pub fn name(self) -> &'static str {
        match self {
            Block::Attitude => "phi",
            Block::Velocity => "dv",
            Block::GyroBias => "gyro_bias",
            Block::AccelBias => "accel_bias",
            Block::GyroScaleZ => "gyro_scale_z",
            Block::GyroAsymmetryZ => "gyro_asymmetry_z",
            Block::GyroAxisMisalignment => "gyro_axis_misalignment",
            Block::GyroScaleXY => "gyro_scale_xy",
            Block::GyroAsymmetryXY => "gyro_asymmetry_xy",
            Block::GyroCrossMisalignment => "gyro_cross_misalignment",
            Block::GyroDrift => "gyro_drift",
            Block::AccelDrift => "accel_drift",
            Block::GyroMarkov => "gyro_markov",
            Block::LeverArm => "lever_arm",
            Block::HeadingClone => "heading_clone",
            Block::AttitudeClone => "attitude_clone",
            Block::SwayLeverArm => "sway_lever_arm",
            Block::SwayMotion => "sway_motion",
            Block::SwayYaw => "sway_yaw",
        }
    }

    /// Parse a configuration name of an optional block.
    pub fn parse_optional(name: &str) -> CoreResult<Self> {
        const OPTIONAL: [Block; 10] = [
            Block::GyroScaleZ,
            Block::GyroAsymmetryZ,
            Block::GyroAxisMisalignment,
            Block::GyroMarkov,
            Block::LeverArm,
            Block::GyroScaleXY,
            Block::GyroAsymmetryXY,
            Block::GyroCrossMisalignment,
            Block::GyroDrift,
            Block::AccelDrift,
        ];
        OPTIONAL.into_iter().find(|b| b.name() == name).ok_or_else(|| {
            let names: Vec<&str> = OPTIONAL.iter().map(|b| b.name()).collect();
            CoreError::invalid("states", format!("optional state blocks among {}, got '{name}'", names.join(", ")))
        })
    }
}

/// Which blocks the state holds, in order, and where each starts.
#[derive(Clone, Debug, PartialEq)]
pub struct StateLayout {
    blocks: Vec<(Block, usize)>,
    n: usize,
    considered: Vec<Block>,
}

impl StateLayout {
    /// Layout of the given blocks in order; duplicates are an error.
    pub fn new(blocks: &[Block]) -> CoreResult<Self> {
        let mut out = Vec::with_capacity(blocks.len());
        let mut n = 0;
        for &b in blocks {
            if out.iter().any(|&(x, _)| x == b) {
                return Err(CoreError::invalid("states", format!("each block once, got '{}' twice", b.name())));
            }
            out.push((b, n));
            n += b.size();
        }
        Ok(Self { blocks: out, n, considered: Vec::new() })
    }
    /// Layout of `estimated` then `considered` blocks; the considered ones are never estimated
    /// (zero gain) but carry their covariance (Schmidt).
    pub fn with_considered(estimated: &[Block], considered: &[Block]) -> CoreResult<Self> {
        let all: Vec<Block> = estimated.iter().chain(considered).copied().collect();
        let mut layout = Self::new(&all)?;
        layout.considered = considered.to_vec();
        Ok(layout)
    }
    /// Whether a block is considered (not estimated).
    pub fn is_considered(&self, block: Block) -> bool {
        self.considered.contains(&block)
    }
    /// Per state index: true when the state is estimated (non-zero gain allowed).
    pub fn estimated_mask(&self) -> Vec<bool> {
        let mut mask = vec![true; self.n];
        for &(b, i) in &self.blocks {
            if self.is_considered(b) {
                mask[i..i + b.size()].iter_mut().for_each(|m| *m = false);
            }
        }
        mask
    }
    /// Total number of states.
    pub fn len(&self) -> usize {
        self.n
    }
    /// True for an empty layout.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
    /// Start index of a block, if present.
    pub fn index(&self, block: Block) -> Option<usize> {
        self.blocks.iter().find(|(b, _)| *b == block).map(|&(_, i)| i)
    }
    /// Whether the block is present.
    pub fn has(&self, block: Block) -> bool {
        self.index(block).is_some()
    }
    /// The blocks in order with their start index.
    pub fn blocks(&self) -> &[(Block, usize)] {
        &self.blocks
    }
}

/// Dense row-major square matrix of the filter's size.
#[derive(Clone, Debug, PartialEq)]
pub struct Mat {
    n: usize,
    data: Vec<f64>,
}

impl Mat {
    /// n×n zeros.
    pub fn zeros(n: usize) -> Self {
        Self { n, data: vec![0.0; n * n] }
    }
    /// n×n identity.
    pub fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n);
        for i in 0..n {
            m.data[i * n + i] = 1.0;
        }
        m
    }
    /// Size.
    pub fn n(&self) -> usize {
        self.n
    }
    /// Row-major elements.
    pub fn data(&self) -> &[f64] {
        &self.data
    }
    /// Row-major elements, mutable.
    pub fn data_mut(&mut self) -> &mut [f64] {
        &mut self.data
    }
    /// Element (i, j).
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.data[i * self.n + j]
    }
    /// Set element (i, j).
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        self.data[i * self.n + j] = v;
    }
    /// Add to element (i, j).
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        self.data[i * self.n + j] += v;
    }
    /// out = a·b.
    pub fn mul_into(a: &Mat, b: &Mat, out: &mut Mat) {
        let n = a.n;
        out.data.iter_mut().for_each(|x| *x = 0.0);
        for i in 0..n {
            for k in 0..n {
                let aik = a.data[i * n + k];
                if aik == 0.0 {
                    continue;
                }
                let (row_out, row_b) = (&mut out.data[i * n..(i + 1) * n], &b.data[k * n..(k + 1) * n]);
                for (o, bv) in row_out.iter_mut().zip(row_b) {
                    *o += aik * bv;
                }
            }
        }
    }
    /// out = selfᵀ.
    pub fn transpose_into(&self, out: &mut Mat) {
        let n = self.n;
        for i in 0..n {
            for j in 0..n {
                out.data[j * n + i] = self.data[i * n + j];
            }
        }
    }
    /// Set every element to zero.
    pub fn clear(&mut self) {
        self.data.iter_mut().for_each(|x| *x = 0.0);
    }
    /// Symmetrise in place: (M + Mᵀ)/2.
    pub fn symmetrize(&mut self) {
        let n = self.n;
        for i in 0..n {
            for j in i + 1..n {
                let m = 0.5 * (self.data[i * n + j] + self.data[j * n + i]);
                self.data[i * n + j] = m;
                self.data[j * n + i] = m;
            }
        }
    }
}

/// A matrix stored by rows of its non-zeros (compressed sparse rows), rebuilt in place each step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SparseRows {
    n: usize,
    row_start: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

impl SparseRows {
    /// Load the non-zeros of a dense matrix (reusing the buffers).
    pub fn load(&mut self, m: &Mat) {
        let n = m.n;
        self.n = n;
        self.row_start.clear();
        self.cols.clear();
        self.vals.clear();
        for i in 0..n {
            self.row_start.push(self.cols.len());
            for j in 0..n {
                let v = m.data[i * n + j];
                if v != 0.0 {
                    self.cols.push(j);
                    self.vals.push(v);
                }
            }
        }
        self.row_start.push(self.cols.len());
    }

    /// out = S·b for a dense b.
    pub fn mul_into(&self, b: &Mat, out: &mut Mat) {
        let n = self.n;
        out.data.iter_mut().for_each(|x| *x = 0.0);
        for i in 0..n {
            let row_out = &mut out.data[i * n..(i + 1) * n];
            for idx in self.row_start[i]..self.row_start[i + 1] {
                let (k, a) = (self.cols[idx], self.vals[idx]);
                for (o, bv) in row_out.iter_mut().zip(&b.data[k * n..(k + 1) * n]) {
                    *o += a * bv;
                }
            }
        }
    }

    /// y = S·x.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate().take(self.n) {
            *yi = (self.row_start[i]..self.row_start[i + 1]).map(|idx| self.vals[idx] * x[self.cols[idx]]).sum();
        }
    }

    /// Φ·M·Φᵀ for symmetric M into `out`, with two n×n scratch buffers. Both products are
    /// row-axpy loops over the non-zeros of Φ (contiguous inner loops that vectorise):
    /// A = Φ·M, then Φ·Aᵀ = (A·Φᵀ)ᵀ, which is the result because it is symmetric.
    pub fn sandwich(&self, m: &Mat, scratch: &mut Mat, scratch_t: &mut Mat, out: &mut Mat) {
        self.mul_into(m, scratch);
        scratch.transpose_into(scratch_t);
        self.mul_into(scratch_t, out);
    }
}

/// Result of one scalar measurement update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Innovation {
    /// z − h·x̂.
    pub value: f64,
    /// h P hᵀ + r.
    pub variance: f64,
}

/// The filter: state estimate and covariance.
#[derive(Clone, Debug)]
pub struct Kalman {
    /// State layout.
    pub layout: StateLayout,
    /// State estimate.
    pub x: Vec<f64>,
    /// Covariance.
    pub p: Mat,
    scratch: Mat,
    scratch_t: Mat,
    p_next: Mat,
    gain: Vec<f64>,
    pht: Vec<f64>,
    estimated: Vec<bool>,
    considered: Vec<usize>,
}

impl Kalman {
    /// Filter with x = 0 and P = diag(σ0²).
    pub fn new(layout: StateLayout, sigma0: &[f64]) -> CoreResult<Self> {
        let n = layout.len();
        if sigma0.len() != n {
            return Err(CoreError::invalid("initial sigma", format!("{n} values")));
        }
        let mut p = Mat::zeros(n);
        for (i, s) in sigma0.iter().enumerate() {
            if !(s.is_finite() && *s >= 0.0) {
                return Err(CoreError::invalid("initial sigma", "finite values >= 0"));
            }
            p.set(i, i, s * s);
        }
        let estimated = layout.estimated_mask();
        let considered = (0..n).filter(|&i| !estimated[i] && sigma0[i] > 0.0).collect();
        Ok(Self {
            layout,
            estimated,
            considered,
            x: vec![0.0; n],
            p,
            scratch: Mat::zeros(n),
            scratch_t: Mat::zeros(n),
            p_next: Mat::zeros(n),
            gain: vec![0.0; n],
            pht: vec![0.0; n],
        })
    }

    /// Time update with transition Φ and discrete process noise Q_d.
    pub fn predict(&mut self, phi: &Mat, q: &Mat) {
        let mut sparse = SparseRows::default();
        sparse.load(phi);
        self.predict_sparse(&sparse, q);
    }

    /// Time update with Φ given by its non-zeros.
    pub fn predict_sparse(&mut self, phi: &SparseRows, q: &Mat) {
        let mut x = std::mem::take(&mut self.gain);
        x.resize(self.x.len(), 0.0);
        phi.mul_vec(&self.x, &mut x);
        std::mem::swap(&mut self.x, &mut x);
        self.gain = x;
        phi.sandwich(&self.p, &mut self.scratch, &mut self.scratch_t, &mut self.p_next);
        for (pv, qv) in self.p_next.data.iter_mut().zip(&q.data) {
            *pv += qv;
        }
        self.p_next.symmetrize();
        std::mem::swap(&mut self.p, &mut self.p_next);
    }

    /// The innovation of a scalar measurement without updating: z − h·x̂ and h P hᵀ + r (the
    /// true variance, considered states included); None if the variance is not positive.
    pub fn innovation(&self, h: &[(usize, f64)], z: f64, r: f64) -> Option<Innovation> {
        let mut hph = 0.0;
        for &(i, ci) in h {
            for &(j, cj) in h {
                hph += ci * cj * self.p.get(i, j);
            }
        }
        let variance = hph + r;
        (variance.is_finite() && variance > 0.0)
            .then(|| Innovation { value: z - h.iter().map(|&(j, c)| c * self.x[j]).sum::<f64>(), variance })
    }

    /// Scalar update with a sparse measurement row `h` ((index, coefficient) pairs), value z and
    /// noise variance r. Returns the innovation, or None if its variance is not positive.
    pub fn update_scalar(&mut self, h: &[(usize, f64)], z: f64, r: f64) -> Option<Innovation> {
        self.update_robust(h, z, r, f64::INFINITY).map(|(inn, _)| inn)
    }

    /// Scalar update that down-weights an outlier (Huber): when the normalised innovation
    /// squared ν²/s exceeds `gate`, the noise is inflated so that it equals `gate`, which bounds
    /// the update's influence without ignoring the measurement. Returns the innovation (with the
    /// variance of the nominal model, for monitoring) and whether it was down-weighted.
    pub fn update_robust(&mut self, h: &[(usize, f64)], z: f64, r: f64, gate: f64) -> Option<(Innovation, bool)> {
        let n = self.x.len();
        for i in 0..n {
            self.pht[i] = h.iter().map(|&(j, c)| self.p.get(i, j) * c).sum();
        }
        let hph = h.iter().map(|&(j, c)| c * self.pht[j]).sum::<f64>();
        let s_true = hph + r;
        if !(s_true.is_finite() && s_true > 0.0) {
            return None;
        }
        // The filter's own P hᵀ and h P hᵀ (Schur complement of the considered block, module
        // notes); the gain is built on them.
        let mut hph_f = hph;
        for (i, g) in self.gain.iter_mut().enumerate() {
            *g = self.pht[i];
        }
        for &c in &self.considered {
            let w = self.pht[c] / self.p.get(c, c);
            for i in 0..n {
                self.gain[i] -= self.p.get(i, c) * w;
            }
            hph_f -= self.pht[c] * w;
        }
        let innovation = z - h.iter().map(|&(j, c)| c * self.x[j]).sum::<f64>();
        let nis = innovation * innovation / s_true;
        let down_weighted = nis > gate;
        // Down-weighting inflates r so that ν²/s equals the gate.
        let r_used = if down_weighted { r + innovation * innovation / gate - s_true } else { r };
        let s_f = hph_f + r_used;
        let s = hph + r_used;
        if !(s_f.is_finite() && s_f > 0.0) {
            return None;
        }
        for i in 0..n {
            self.gain[i] = if self.estimated[i] { self.gain[i] / s_f } else { 0.0 };
            self.x[i] += self.gain[i] * innovation;
        }
        let (k, a) = (&self.gain, &self.pht);
        for i in 0..n {
            let row = &mut self.p.data[i * n..(i + 1) * n];
            let (ki, ai) = (k[i], a[i]);
            for j in 0..n {
                row[j] += -ki * a[j] - ai * k[j] + s * ki * k[j];
            }
        }
        self.p.symmetrize();
        for i in 0..n {
            if self.p.get(i, i) < 0.0 {
                self.p.set(i, i, 0.0);
            }
        }
        Some((Innovation { value: innovation, variance: s_true }, down_weighted))
    }

    /// 1σ of state i.
    pub fn sigma(&self, i: usize) -> f64 {
        self.p.get(i, i).max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_indices_are_by_name() {
        let l =
            StateLayout::new(&[Block::Attitude, Block::Velocity, Block::GyroBias, Block::AccelBias, Block::GyroScaleZ])
                .unwrap();
        assert_eq!(l.len(), 13);
        assert_eq!(l.index(Block::AccelBias), Some(9));
        assert_eq!(l.index(Block::GyroScaleZ), Some(12));
        assert!(l.index(Block::LeverArm).is_none());
        assert!(StateLayout::new(&[Block::Attitude, Block::Attitude]).is_err());
        assert!(Block::parse_optional("warp").unwrap_err().to_string().contains("gyro_scale_z"));
    }

    // A scalar random constant observed N times with noise r: the posterior variance is the
    // closed form 1/(1/p0 + N/r) and the estimate is the precision-weighted mean.
    #[test]
    fn scalar_updates_match_closed_form() {
        let l = StateLayout::new(&[Block::GyroScaleZ]).unwrap();
        let mut kf = Kalman::new(l, &[2.0]).unwrap();
        let zs = [1.0, 1.4, 0.7, 1.2, 0.9];
        let r = 0.25;
        for z in zs {
            kf.update_scalar(&[(0, 1.0)], z, r).unwrap();
        }
        let p = 1.0 / (1.0 / 4.0 + zs.len() as f64 / r);
        assert!((kf.p.get(0, 0) - p).abs() < 1e-15);
        let mean = p * zs.iter().sum::<f64>() / r;
        assert!((kf.x[0] - mean).abs() < 1e-14);
    }

    // Random walk x_{k+1} = x_k + w, Q = q, observed with R = r: the steady-state prior
    // variance solves P = P − P²/(P + r) + q, i.e. P = (q + √(q² + 4qr))/2.
    #[test]
    fn riccati_steady_state() {
        let l = StateLayout::new(&[Block::GyroScaleZ]).unwrap();
        let mut kf = Kalman::new(l, &[1.0]).unwrap();
        let (q, r) = (0.01, 0.5);
        let phi = Mat::identity(1);
        let mut qm = Mat::zeros(1);
        qm.set(0, 0, q);
        for _ in 0..2000 {
            kf.predict(&phi, &qm);
            kf.update_scalar(&[(0, 1.0)], 0.0, r).unwrap();
        }
        kf.predict(&phi, &qm);
        let expect = (q + (q * q + 4.0 * q * r).sqrt()) / 2.0;
        assert!((kf.p.get(0, 0) - expect).abs() < 1e-12);
    }
}
