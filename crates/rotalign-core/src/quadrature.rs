//! Gauss–Legendre quadrature on panels, for integrals of smooth functions of θ(t).
//!
//! Inside one schedule piece θ(t) is a polynomial of degree ≤ 2, so cos θ, sin θ and their
//! products with polynomials in t are entire functions. Five-point Gauss–Legendre on panels over
//! which θ changes by at most [`MAX_PANEL_PHASE`] rad has a relative error of order
//! (0.05)^10/10! ≈ 3e-20, i.e. round-off.

/// Largest change of θ across one panel, rad.
pub const MAX_PANEL_PHASE: f64 = 0.05;

/// Five-point Gauss–Legendre nodes on [−1, 1].
const NODES: [f64; 5] =
    [-0.906_179_845_938_664, -0.538_469_310_105_683_1, 0.0, 0.538_469_310_105_683_1, 0.906_179_845_938_664];
/// Matching weights.
const WEIGHTS: [f64; 5] = [
    0.236_926_885_056_189_08,
    0.478_628_670_499_366_47,
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_47,
    0.236_926_885_056_189_08,
];

/// ∫_a^b f(t) dt for a vector-valued `f`, on `panels` equal panels.
pub fn gauss_legendre<const N: usize>(a: f64, b: f64, panels: usize, mut f: impl FnMut(f64) -> [f64; N]) -> [f64; N] {
    let mut sum = [0.0; N];
    let panels = panels.max(1);
    let h = (b - a) / panels as f64;
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * h;
        for (x, w) in NODES.iter().zip(WEIGHTS.iter()) {
            let v = f(mid + 0.5 * h * x);
            for (s, vi) in sum.iter_mut().zip(v.iter()) {
                *s += 0.5 * h * w * vi;
            }
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_polynomials_of_degree_nine_and_accurate_for_trig() {
        let [v] = gauss_legendre(0.0, 2.0, 1, |t| [t.powi(9)]);
        assert!((v - 2f64.powi(10) / 10.0).abs() < 1e-12);
        // ∫0^π sin = 2, with phase per panel 0.05 rad.
        let panels = (std::f64::consts::PI / MAX_PANEL_PHASE).ceil() as usize;
        let [s] = gauss_legendre(0.0, std::f64::consts::PI, panels, |t| [t.sin()]);
        assert!((s - 2.0).abs() < 1e-15);
    }
}
