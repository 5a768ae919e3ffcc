//! Attitude algebra: DCMs, quaternions, rotation vectors, Euler angles.
//!
//! Conventions (docs/theory.md §0): frames are right-handed; `c_ab` maps vectors from frame b to frame
//! a (v_a = C_b^a v_b). Euler angles follow PSINS: C_b^n = Rz(yaw)·Rx(pitch)·Ry(roll), yaw
//! positive counter-clockwise seen from above; users see heading = −yaw (clockwise from north).
//! The φ-angle attitude error is defined by Ĉ_p^n = (I − [φ×])·C_p^n.
//!
//! API: [`skew`], [`rx`], [`ry`], [`rz`], [`dcm_from_euler`], [`euler_from_dcm`],
//! [`dcm_from_heading_pitch_roll`], [`heading_pitch_roll_from_dcm`], [`quat_from_rotvec`],
//! [`quat_from_dcm`], [`rotvec_from_dcm`], [`phi_from_dcms`], [`orthonormalize`].

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use std::f64::consts::PI;

/// Skew-symmetric cross-product matrix: `skew(a) * b == a.cross(&b)`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Elementary rotation about x by `angle` (rad), as the DCM of the rotated frame.
pub fn rx(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Elementary rotation about y by `angle` (rad).
pub fn ry(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Elementary rotation about z by `angle` (rad): C_p^b = Rz(θ) for the turntable.
pub fn rz(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// C_b^n from PSINS Euler angles (rad): Rz(yaw)·Rx(pitch)·Ry(roll).
pub fn dcm_from_euler(pitch: f64, roll: f64, yaw: f64) -> Matrix3<f64> {
    rz(yaw) * rx(pitch) * ry(roll)
}

/// PSINS Euler angles (pitch, roll, yaw) in rad from C_b^n; yaw in (−π, π].
pub fn euler_from_dcm(c: &Matrix3<f64>) -> (f64, f64, f64) {
    // C = Rz(y)Rx(p)Ry(r): C[2,1] = sin p, C[2,0] = −cos p sin r, C[2,2] = cos p cos r,
    // C[0,1] = −sin y cos p, C[1,1] = cos y cos p.
    let pitch = c[(2, 1)].clamp(-1.0, 1.0).asin();
    let roll = (-c[(2, 0)]).atan2(c[(2, 2)]);
    let yaw = (-c[(0, 1)]).atan2(c[(1, 1)]);
    (pitch, roll, yaw)
}

/// Wrap an angle to [0, 2π).
pub fn wrap_two_pi(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w >= 2.0 * PI {
        0.0
    } else {
        w
    }
}

/// Wrap an angle to (−π, π].
pub fn wrap_pi(a: f64) -> f64 {
    let w = wrap_two_pi(a);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

/// C_b^n from heading (clockwise from north), pitch and roll, all in rad.
pub fn dcm_from_heading_pitch_roll(heading: f64, pitch: f64, roll: f64) -> Matrix3<f64> {
    dcm_from_euler(pitch, roll, -heading)
}

/// (heading in [0, 2π), pitch, roll) in rad from C_b^n.
pub fn heading_pitch_roll_from_dcm(c: &Matrix3<f64>) -> (f64, f64, f64) {
    let (pitch, roll, yaw) = euler_from_dcm(c);
    (wrap_two_pi(-yaw), pitch, roll)
}

/// Unit quaternion of the rotation vector `v` (rad), accurate for any magnitude.
pub fn quat_from_rotvec(v: &Vector3<f64>) -> UnitQuaternion<f64> {
    let angle2 = v.norm_squared();
    // Series for small angles keeps full precision where sin(|v|/2)/|v| would cancel.
    // Taylor series below 0.01 rad (every sample of a turning IMU): truncation < 1e-22, and no
    // trigonometry in the strapdown's inner loop.
    let (w, k) = if angle2 < 1e-4 {
        let a2 = angle2 / 4.0; // (|v|/2)²
        let w = 1.0 - a2 / 2.0 * (1.0 - a2 / 12.0 * (1.0 - a2 / 30.0 * (1.0 - a2 / 56.0)));
        let k = 0.5 * (1.0 - a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0 * (1.0 - a2 / 72.0))));
        (w, k)
    } else {
        let angle = angle2.sqrt();
        let (s, c) = (0.5 * angle).sin_cos();
        (c, s / angle)
    };
    UnitQuaternion::new_unchecked(Quaternion::new(w, k * v.x, k * v.y, k * v.z))
}

/// Unit quaternion of a DCM by Shepperd's method (closed form, stable for every rotation;
/// nalgebra's `from_matrix` is iterative and slow far from the identity).
pub fn quat_from_dcm(c: &Matrix3<f64>) -> UnitQuaternion<f64> {
    let tr = c[(0, 0)] + c[(1, 1)] + c[(2, 2)];
    // Pick the largest of 4w², 4x², 4y², 4z² to divide by.
    let cands = [tr, c[(0, 0)], c[(1, 1)], c[(2, 2)]];
    let big = (0..4).fold(0, |b, i| if cands[i] > cands[b] { i } else { b });
    let q = match big {
        0 => {
            let s = 2.0 * (1.0 + tr).sqrt();
            Quaternion::new(
                0.25 * s,
                (c[(2, 1)] - c[(1, 2)]) / s,
                (c[(0, 2)] - c[(2, 0)]) / s,
                (c[(1, 0)] - c[(0, 1)]) / s,
            )
        }
        1 => {
            let s = 2.0 * (1.0 + c[(0, 0)] - c[(1, 1)] - c[(2, 2)]).sqrt();
            Quaternion::new(
                (c[(2, 1)] - c[(1, 2)]) / s,
                0.25 * s,
                (c[(0, 1)] + c[(1, 0)]) / s,
                (c[(0, 2)] + c[(2, 0)]) / s,
            )
        }
        2 => {
            let s = 2.0 * (1.0 - c[(0, 0)] + c[(1, 1)] - c[(2, 2)]).sqrt();
            Quaternion::new(
                (c[(0, 2)] - c[(2, 0)]) / s,
                (c[(0, 1)] + c[(1, 0)]) / s,
                0.25 * s,
                (c[(1, 2)] + c[(2, 1)]) / s,
            )
        }
        _ => {
            let s = 2.0 * (1.0 - c[(0, 0)] - c[(1, 1)] + c[(2, 2)]).sqrt();
            Quaternion::new(
                (c[(1, 0)] - c[(0, 1)]) / s,
                (c[(0, 2)] + c[(2, 0)]) / s,
                (c[(1, 2)] + c[(2, 1)]) / s,
                0.25 * s,
            )
        }
    };
    UnitQuaternion::new_normalize(q)
}

/// Rotation vector (rad) of a DCM, the inverse of `quat_from_rotvec(v).to_rotation_matrix()`.
pub fn rotvec_from_dcm(c: &Matrix3<f64>) -> Vector3<f64> {
    quat_from_dcm(c).scaled_axis()
}

/// φ-angle between an estimated and a true DCM of the same pair of frames (rad):
/// the φ with Ĉ = (I − [φ×])·C, i.e. Ĉ·Cᵀ = exp(−[φ×]), exact for any size.
pub fn phi_from_dcms(c_est: &Matrix3<f64>, c_true: &Matrix3<f64>) -> Vector3<f64> {
    -rotvec_from_dcm(&(c_est * c_true.transpose()))
}

/// An orthonormal matrix near a slightly perturbed DCM (through its quaternion).
pub fn orthonormalize(c: &Matrix3<f64>) -> Matrix3<f64> {
    quat_from_dcm(c).to_rotation_matrix().into_inner()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_round_trip_and_heading_sense() {
        let c = dcm_from_heading_pitch_roll(30f64.to_radians(), 0.5f64.to_radians(), -0.3f64.to_radians());
        let (h, p, r) = heading_pitch_roll_from_dcm(&c);
        assert!((h - 30f64.to_radians()).abs() < 1e-14);
        assert!((p - 0.5f64.to_radians()).abs() < 1e-14);
        assert!((r + 0.3f64.to_radians()).abs() < 1e-14);
        // Heading 90° (east): the body front axis (y) points east, n = ENU, so C·[0,1,0] = [1,0,0].
        let c = dcm_from_heading_pitch_roll(90f64.to_radians(), 0.0, 0.0);
        let front = c * Vector3::new(0.0, 1.0, 0.0);
        assert!((front - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
        // Positive pitch raises the front axis.
        let c = dcm_from_heading_pitch_roll(0.0, 0.1, 0.0);
        assert!((c * Vector3::new(0.0, 1.0, 0.0)).z > 0.0);
    }

    #[test]
    fn phi_definition_matches_small_angle_form() {
        let c = dcm_from_heading_pitch_roll(1.0, 0.2, -0.1);
        let phi = Vector3::new(2e-5, -3e-5, 5e-5);
        let c_est = (Matrix3::identity() - skew(&phi)) * c;
        assert!((phi_from_dcms(&c_est, &c) - phi).norm() < 1e-9);
        // A positive φ_U makes the computed heading larger: heading error = +φ_U.
        let c0 = dcm_from_heading_pitch_roll(0.3, 0.0, 0.0);
        let c_est = quat_from_rotvec(&Vector3::new(0.0, 0.0, -1e-4)).to_rotation_matrix().into_inner() * c0;
        let (h, _, _) = heading_pitch_roll_from_dcm(&c_est);
        assert!((h - 0.3 - 1e-4).abs() < 1e-10);
    }

    #[test]
    fn shepperd_matches_the_rotation_in_every_branch() {
        // Rotations near 0 and near π about each axis exercise the four branches.
        for v in [
            Vector3::new(0.1, -0.2, 0.3),
            Vector3::new(3.1, 0.05, -0.02),
            Vector3::new(0.02, 3.1, 0.05),
            Vector3::new(-0.05, 0.02, 3.1),
        ] {
            let c = UnitQuaternion::from_scaled_axis(v).to_rotation_matrix().into_inner();
            let q = quat_from_dcm(&c);
            assert!((q.to_rotation_matrix().into_inner() - c).norm() < 1e-14, "{v:?}");
        }
    }

    #[test]
    fn quaternion_small_and_large_angles() {
        for v in [Vector3::new(1e-9, -2e-9, 3e-9), Vector3::new(0.3, -1.2, 2.0)] {
            let q = quat_from_rotvec(&v);
            let expect = UnitQuaternion::from_scaled_axis(v);
            assert!((q.quaternion() - expect.quaternion()).norm() < 1e-15);
            assert!((rotvec_from_dcm(&q.to_rotation_matrix().into_inner()) - v).norm() < 1e-12);
        }
    }
}
