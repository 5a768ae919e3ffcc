//! WGS-84 Earth: normal gravity with height, Earth rate, radii of curvature.
//!
//! n frame = East-North-Up. At rest the specific force is f^n = −g^n = [0, 0, γ(L, h)].
//! API: [`Site`] (latitude, height) with [`Site::omega_ie_n`], [`Site::gravity`],
//! [`Site::specific_force_n`], [`Site::radii`]; constants [`WGS84_A`], [`WGS84_F`],
//! [`OMEGA_IE`].

use crate::error::{CoreError, CoreResult};
use nalgebra::Vector3;

/// WGS-84 semi-major axis, m.
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// WGS-84 Earth rotation rate, rad/s.
pub const OMEGA_IE: f64 = 7.292_115e-5;
/// WGS-84 gravitational constant GM, m³/s².
pub const WGS84_GM: f64 = 3.986_004_418e14;
/// Normal gravity at the equator (Somigliana), m/s².
pub const GAMMA_EQUATOR: f64 = 9.780_325_335_9;
/// Normal gravity at the poles (Somigliana), m/s².
pub const GAMMA_POLE: f64 = 9.832_184_937_8;

/// First eccentricity squared e² = f(2 − f).
pub const WGS84_E2: f64 = WGS84_F * (2.0 - WGS84_F);

/// A place on the ellipsoid where the carrier stands still.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// Geodetic latitude, rad (north positive).
    pub lat: f64,
    /// Height above the ellipsoid, m.
    pub height: f64,
}

impl Site {
    /// A validated site: latitude strictly inside (−90°, 90°) (at a pole the Earth rate has no
    /// horizontal part, so heading is unobservable and East/North undefined) and height within
    /// −1 km … +20 km.
    pub fn new(lat: f64, height: f64) -> CoreResult<Self> {
        if !lat.is_finite() || lat.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(CoreError::invalid(
                "lat",
                "a latitude strictly between -90 and 90 deg (at a pole heading is undefined)",
            ));
        }
        if !height.is_finite() || !(-1000.0..=20_000.0).contains(&height) {
            return Err(CoreError::invalid("height", "a finite height between -1000 and 20000 m"));
        }
        Ok(Self { lat, height })
    }

    /// Earth rate in the ENU n frame: Ω[0, cos L, sin L], rad/s.
    pub fn omega_ie_n(&self) -> Vector3<f64> {
        let (s, c) = self.lat.sin_cos();
        Vector3::new(0.0, OMEGA_IE * c, OMEGA_IE * s)
    }

    /// Normal gravity magnitude γ(L, h), m/s² (Somigliana with the second-order height term).
    pub fn gravity(&self) -> f64 {
        let s2 = self.lat.sin().powi(2);
        let b = WGS84_A * (1.0 - WGS84_F);
        let k = b * GAMMA_POLE / (WGS84_A * GAMMA_EQUATOR) - 1.0;
        let gamma0 = GAMMA_EQUATOR * (1.0 + k * s2) / (1.0 - WGS84_E2 * s2).sqrt();
        let m = OMEGA_IE * OMEGA_IE * WGS84_A * WGS84_A * b / WGS84_GM;
        let h = self.height;
        gamma0
            * (1.0 - 2.0 / WGS84_A * (1.0 + WGS84_F + m - 2.0 * WGS84_F * s2) * h + 3.0 * h * h / (WGS84_A * WGS84_A))
    }

    /// Gravity vector in ENU, m/s²: [0, 0, −γ].
    pub fn gravity_n(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, -self.gravity())
    }

    /// Specific force of a still body in ENU, m/s²: [0, 0, γ].
    pub fn specific_force_n(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.gravity())
    }

    /// Meridian and prime-vertical radii of curvature (R_M, R_N), m.
    pub fn radii(&self) -> (f64, f64) {
        let s2 = self.lat.sin().powi(2);
        let w = 1.0 - WGS84_E2 * s2;
        let r_n = WGS84_A / w.sqrt();
        let r_m = WGS84_A * (1.0 - WGS84_E2) / (w * w.sqrt());
        (r_m + self.height, r_n + self.height)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn site(lat_deg: f64, h: f64) -> Site {
        Site::new(lat_deg.to_radians(), h).unwrap()
    }

    #[test]
    fn normal_gravity_matches_published_wgs84_values() {
        // Somigliana's defining values: γ_e on the equator and γ_p at the pole (built directly,
        // since Site::new refuses the pole).
        assert!((site(0.0, 0.0).gravity() - 9.780_325_335_9).abs() < 1e-12);
        let pole = Site { lat: std::f64::consts::FRAC_PI_2, height: 0.0 };
        assert!((pole.gravity() - 9.832_184_937_8).abs() < 1e-9);
        // ahrs' WGS normal_gravity(50°) = 9.810702135603085 (an independent implementation).
        assert!((site(50.0, 0.0).gravity() - 9.810_702_135_603).abs() < 1e-10);
        // Free-air gradient ≈ 3.086e-6 s⁻² near the surface: 1 km up loses ≈ 3.08 mGal·1000.
        let dg = site(45.0, 0.0).gravity() - site(45.0, 1000.0).gravity();
        assert!((dg - 3.086e-3).abs() < 1e-5, "{dg}");
        // Hemispheres are symmetric.
        assert_eq!(site(35.0, 10.0).gravity(), site(-35.0, 10.0).gravity());
    }

    #[test]
    fn earth_rate_and_radii() {
        // docs/theory.md §0: Ω cos 39.9° = 11.539 °/h, Ω sin 39.9° = 9.648 °/h.
        let w = site(39.9, 0.0).omega_ie_n() / crate::units::DEG_PER_HOUR;
        assert!((w.y - 11.539).abs() < 5e-4 && (w.z - 9.648).abs() < 5e-4 && w.x == 0.0);
        // Southern hemisphere: vertical component reverses.
        assert!(site(-35.0, 0.0).omega_ie_n().z < 0.0);
        let (rm, rn) = site(0.0, 0.0).radii();
        assert!((rn - WGS84_A).abs() < 1e-6);
        assert!((rm - WGS84_A * (1.0 - WGS84_E2)).abs() < 1e-6);
    }

    #[test]
    fn rejects_bad_sites() {
        assert!(Site::new(f64::NAN, 0.0).is_err());
        assert!(Site::new(95f64.to_radians(), 0.0).is_err());
        // The poles are refused, any latitude short of them is accepted (89.9° included).
        assert!(Site::new(std::f64::consts::FRAC_PI_2, 0.0).is_err());
        assert!(Site::new(89.9f64.to_radians(), 0.0).is_ok());
        assert!(Site::new(0.5, 1e6).is_err());
    }
}
