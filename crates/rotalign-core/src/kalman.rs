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
//! Numerics: time update P ← Φ P Φᵀ + Q_d over the rows of Φ that move a state (the others
//! are the identity's); measurement update one scalar at a time (R is diagonal) in Joseph
//! form, P ← (I − k h)P(I − k h)ᵀ + k r kᵀ, written as P − k aᵀ − a kᵀ + s k kᵀ with a = P hᵀ
//! and s = h P hᵀ + r (O(n²), valid for any gain), in a form symmetric to the bit; the
//! diagonal is floored at zero variance and a non-positive innovation variance is refused, so P
//! stays symmetric positive definite.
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

    /// Empty, for n rows to be pushed.
    pub fn clear(&mut self, n: usize) {
        self.n = n;
        self.row_start.clear();
        self.cols.clear();
        self.vals.clear();
        self.row_start.push(0);
    }

    /// Append the next row from its (column, value) pairs in column order.
    pub fn push_row(&mut self, entries: &[(usize, f64)]) {
        for &(j, v) in entries {
            self.cols.push(j);
            self.vals.push(v);
        }
        self.row_start.push(self.cols.len());
    }

    /// Append the next row's non-zeros from a dense row.
    pub fn push_dense_row(&mut self, row: &[f64]) {
        for (j, &v) in row.iter().enumerate() {
            if v != 0.0 {
                self.cols.push(j);
                self.vals.push(v);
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

    /// Row i's non-zeros: (columns, values), in column order.
    #[inline]
    pub fn row(&self, i: usize) -> (&[usize], &[f64]) {
        let r = self.row_start[i]..self.row_start[i + 1];
        (&self.cols[r.clone()], &self.vals[r])
    }

    /// Whether row i is the identity's (a single 1 on the diagonal): a state that does not move.
    #[inline]
    pub fn is_unit_row(&self, i: usize) -> bool {
        let (c, v) = self.row(i);
        c.len() == 1 && c[0] == i && v[0] == 1.0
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
    gain: Vec<f64>,
    pht: Vec<f64>,
    estimated: Vec<bool>,
    considered: Vec<usize>,
    /// √s·k of the last update.
    scaled_gain: Vec<f64>,
    /// The states whose row of the last Φ moves them (not the identity's row).
    moving: Vec<usize>,
    /// The estimated states are 0..n_estimated (the considered ones follow), or n_estimated
    /// is n when the layout mixes them.
    n_estimated: usize,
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
        let first_considered = estimated.iter().position(|e| !e).unwrap_or(n);
        let n_estimated = if estimated[first_considered..].iter().any(|e| *e) { n } else { first_considered };
        Ok(Self {
            layout,
            estimated,
            considered,
            x: vec![0.0; n],
            p,
            scratch: Mat::zeros(n),
            gain: vec![0.0; n],
            pht: vec![0.0; n],
            scaled_gain: vec![0.0; n],
            moving: Vec::with_capacity(n),
            n_estimated,
        })
    }

    /// Time update with transition Φ and discrete process noise Q_d.
    pub fn predict(&mut self, phi: &Mat, q: &Mat) {
        let mut sparse = SparseRows::default();
        sparse.load(phi);
        self.predict_sparse(&sparse, q);
    }

    /// Time update with Φ given by its non-zeros.
    ///
    /// Only the rows of Φ that move a state are multiplied. Most states do not move (biases,
    /// scale factors, the considered blocks: Φ's row is the identity's), so with D the moving
    /// states and S the others, P_SS stays (plus Q_d), P_DS becomes A = Φ_D·P (which is
    /// Φ_DD·P_DS + Φ_DS·P_SS: the cross-covariance of a considered block without multiplying
    /// its constant covariance more than once), and P_DD = A·Φ_Dᵀ. P is kept exactly symmetric
    /// (the lower triangle mirrored), which the measurement update relies on.
    pub fn predict_sparse(&mut self, phi: &SparseRows, q: &Mat) {
        let mut x = std::mem::take(&mut self.gain);
        x.resize(self.x.len(), 0.0);
        phi.mul_vec(&self.x, &mut x);
        std::mem::swap(&mut self.x, &mut x);
        self.gain = x;
        let n = self.x.len();
        self.moving.clear();
        self.moving.extend((0..n).filter(|&i| !phi.is_unit_row(i)));
        let (p, a) = (&mut self.p.data, &mut self.scratch.data);
        // A = Φ_D·P, one row per moving state (rows 0..|D| of `scratch`).
        for (r, &i) in self.moving.iter().enumerate() {
            let row = &mut a[r * n..(r + 1) * n];
            row.iter_mut().for_each(|o| *o = 0.0);
            let (cols, vals) = phi.row(i);
            for (&k, &v) in cols.iter().zip(vals) {
                for (o, pv) in row.iter_mut().zip(&p[k * n..(k + 1) * n]) {
                    *o += v * pv;
                }
            }
        }
        // P_DS (and its mirror P_SD) = A; then P_DD = A·Φ_Dᵀ, upper triangle mirrored.
        for (r, &i) in self.moving.iter().enumerate() {
            let row = &a[r * n..(r + 1) * n];
            p[i * n..(i + 1) * n].copy_from_slice(row);
            for (j, v) in row.iter().enumerate() {
                p[j * n + i] = *v;
            }
        }
        for (r, &i) in self.moving.iter().enumerate() {
            let row = &a[r * n..(r + 1) * n];
            for &j in &self.moving[r..] {
                let (cols, vals) = phi.row(j);
                let v = cols.iter().zip(vals).fold(0.0, |s, (&k, &c)| s + c * row[k]);
                p[i * n + j] = v;
                p[j * n + i] = v;
            }
        }
        for (pv, qv) in p.iter_mut().zip(&q.data) {
            *pv += qv;
        }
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
        // P hᵀ from P's rows (P is symmetric): contiguous, unlike its columns.
        self.pht.iter_mut().for_each(|v| *v = 0.0);
        for &(j, c) in h {
            for (v, pv) in self.pht.iter_mut().zip(&self.p.data[j * n..(j + 1) * n]) {
                *v += pv * c;
            }
        }
        let hph = h.iter().map(|&(j, c)| c * self.pht[j]).sum::<f64>();
        let s_true = hph + r;
        if !(s_true.is_finite() && s_true > 0.0) {
            return None;
        }
        // The filter's own P hᵀ and h P hᵀ (Schur complement of the considered block, module
        // notes); the gain is built on them.
        let mut hph_f = hph;
        self.gain.copy_from_slice(&self.pht);
        // The considered states' own gains are zero (below): their columns are skipped when
        // the estimated states come first.
        let n_est = self.n_estimated;
        for &c in &self.considered {
            let w = self.pht[c] / self.p.get(c, c);
            for (g, pv) in self.gain[..n_est].iter_mut().zip(&self.p.data[c * n..c * n + n_est]) {
                *g -= pv * w;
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
        let root_s = s.max(0.0).sqrt();
        for i in 0..n {
            self.gain[i] = if self.estimated[i] { self.gain[i] / s_f } else { 0.0 };
            self.x[i] += self.gain[i] * innovation;
            self.scaled_gain[i] = root_s * self.gain[i];
        }
        // Joseph form P − k aᵀ − a kᵀ + s k kᵀ written as P + u uᵀ − (k aᵀ + a kᵀ), u = √s·k:
        // each term is symmetric to the bit, so P stays symmetric without a pass over its
        // transpose. Between two states of zero gain (the considered block) the update is
        // zero: those rows are updated only in the estimated columns.
        let (k, a, u) = (&self.gain, &self.pht, &self.scaled_gain);
        for i in 0..n {
            let (ki, ai, ui) = (k[i], a[i], u[i]);
            let m = if i < n_est { n } else { n_est };
            let row = &mut self.p.data[i * n..i * n + m];
            for (((pv, kj), aj), uj) in row.iter_mut().zip(&k[..m]).zip(&a[..m]).zip(&u[..m]) {
                *pv += ui * uj - (ki * aj + ai * kj);
            }
        }
        for i in 0..n {
            if self.p.data[i * n + i] < 0.0 {
                self.p.data[i * n + i] = 0.0;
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

    /// Dense reference products for the structured time and measurement updates.
    fn dense_mul(a: &Mat, b: &Mat) -> Mat {
        let n = a.n();
        let mut out = Mat::zeros(n);
        for i in 0..n {
            for j in 0..n {
                out.set(i, j, (0..n).map(|k| a.get(i, k) * b.get(k, j)).sum());
            }
        }
        out
    }

    // The structured time update (only Φ's moving rows multiplied) and the symmetric Joseph
    // update against their textbook dense forms, Φ P Φᵀ + Q and (I − k h) P (I − k h)ᵀ + k r kᵀ
    // with the considered state's gain zeroed: equal to rounding (1e-12 relative on entries of
    // order 1), and P exactly symmetric after each.
    #[test]
    #[allow(clippy::needless_range_loop)] // matrix indices read as the formulas
    fn structured_updates_match_dense_forms() {
        let l = StateLayout::with_considered(
            &[Block::Attitude, Block::Velocity, Block::GyroBias],
            &[Block::GyroScaleZ, Block::GyroAsymmetryZ],
        )
        .unwrap();
        let n = l.len();
        let sigma: Vec<f64> = (0..n).map(|i| 0.5 + 0.1 * i as f64).collect();
        let mut kf = Kalman::new(l, &sigma).unwrap();
        // A correlated P0 (positive definite: diagonally dominant), P_cc diagonal as the
        // filter keeps it.
        let c0 = kf.layout.index(Block::GyroScaleZ).unwrap();
        for i in 0..n {
            for j in (0..i).filter(|&j| j < c0) {
                let v = 0.01 * ((i * 7 + j * 3) % 5) as f64;
                kf.p.set(i, j, v);
                kf.p.set(j, i, v);
            }
        }
        // Φ: φ and δv rows move (dense-ish), every other row is the identity's.
        let mut phi = Mat::identity(n);
        for i in 0..6 {
            for j in 0..n {
                if (i + j) % 3 != 0 {
                    phi.add(i, j, 0.05 * (1.0 + (i * j % 4) as f64));
                }
            }
        }
        let mut q = Mat::zeros(n);
        for i in 0..6 {
            q.set(i, i, 1e-3 * (1 + i) as f64);
        }
        q.set(0, 1, 2e-4);
        q.set(1, 0, 2e-4);
        let mut phi_t = Mat::zeros(n);
        phi.transpose_into(&mut phi_t);
        let mut expect = dense_mul(&dense_mul(&phi, &kf.p), &phi_t);
        for (e, qv) in expect.data_mut().iter_mut().zip(q.data()) {
            *e += qv;
        }
        kf.predict(&phi, &q);
        let close =
            |a: &Mat, b: &Mat| a.data().iter().zip(b.data()).all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + y.abs()));
        let symmetric = |m: &Mat| (0..n).all(|i| (0..n).all(|j| m.get(i, j) == m.get(j, i)));
        assert!(close(&kf.p, &expect));
        assert!(symmetric(&kf.p));
        // Measurement of φ_U + 0.5·δv_E with r = 0.3: the dense Joseph form with the gain of the
        // filter that ignores the considered states (its Schur complement), zero on them.
        let h = [(2, 1.0), (3, 0.5)];
        let r = 0.3;
        let hv: Vec<f64> = (0..n).map(|i| h.iter().filter(|(j, _)| *j == i).map(|(_, c)| *c).sum()).collect();
        let p0 = kf.p.clone();
        let pht: Vec<f64> = (0..n).map(|i| (0..n).map(|j| p0.get(i, j) * hv[j]).sum()).collect();
        // With P_cc diagonal and no cross terms between the considered states, the Schur
        // complement's P_f hᵀ subtracts each considered state's share on its own.
        let mut pf_ht = pht.clone();
        let mut hpfh: f64 = (0..n).map(|i| hv[i] * pht[i]).sum();
        for c in c0..n {
            let w = pht[c] / p0.get(c, c);
            for (i, v) in pf_ht.iter_mut().enumerate() {
                *v -= p0.get(i, c) * w;
            }
            hpfh -= pht[c] * w;
        }
        let k: Vec<f64> = (0..n).map(|i| if i < c0 { pf_ht[i] / (hpfh + r) } else { 0.0 }).collect();
        let mut ikh = Mat::identity(n);
        for i in 0..n {
            for j in 0..n {
                ikh.add(i, j, -k[i] * hv[j]);
            }
        }
        let mut ikh_t = Mat::zeros(n);
        ikh.transpose_into(&mut ikh_t);
        let mut joseph = dense_mul(&dense_mul(&ikh, &p0), &ikh_t);
        for i in 0..n {
            for j in 0..n {
                joseph.add(i, j, k[i] * r * k[j]);
            }
        }
        kf.update_scalar(&h, 0.01, r).unwrap();
        assert!(close(&kf.p, &joseph));
        assert!(symmetric(&kf.p));
        assert!((c0..n).all(|c| kf.p.get(c, c) == p0.get(c, c)), "the considered covariance never changes");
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
