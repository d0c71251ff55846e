//! What the sensors of a real package report on a rigid body in a known
//! motion: the forward model the simulations (the example test series,
//! `testdata/series`) and the tests put through the toolchain.
//!
//! Two steps, both from Appendix A1 of the report:
//!
//! 1. **Kinematics** (A1-13): a point at `r` (inches, package axes) of a
//!    rigid body whose origin accelerates at `a_0`, turning at `w` with
//!    angular acceleration `wdot`, accelerates at
//!    `a_P = a_0 + wdot x r + w x (w x r)`. Each sensor sits at its *true*
//!    position: its nominal one in the layout (for the 3-2-2-2 the origin,
//!    or `rho_i` along axis `i`) plus its location error `S_ij1, S_ij2,
//!    S_ij3`.
//! 2. **Sensor model** (A1-23..A1-25): the sensor with sensitive axis `u`
//!    reports `E_ij0 + (u + e) . a` with `e = (E_ij1, E_ij2, E_ij3)`: its
//!    bias, the component along its axis, and its scale-factor and
//!    cross-axis sensitivities to the components of the acceleration at the
//!    sensor. For the report's sensors `u` is a coordinate axis `j`, and this
//!    is `E_ij0 + a_j + E_ij1 a_x + E_ij2 a_y + E_ij3 a_z`. An angular-rate
//!    sensor reports `E_0 + (u + e) . w` wherever it sits.
//!
//! Nothing is linearised: products of location errors with sensitivities,
//! and the centripetal terms at any angular velocity, are all kept. The
//! laboratory model with `Model::Exact` coefficients is the same thing
//! written in the 78 coefficients, so that the package's combination
//! (`layout::Package::combine`) of these outputs equals
//! `SystemMatrices::measure` to rounding (checked in `tests/sensors.rs`
//! against the independent simulation of the test helpers).
//!
//! Units: in/s^2, rad/s^2, rad/s, inches, as everywhere in the crate.

use crate::error_terms::{ErrorTerms, Sensor};
pub use crate::kinematics::point_acceleration;
use crate::layout::SensorKind;
use crate::Vec3;

/// Where sensor `row` (the layout's order) of the package `terms` really
/// is: its nominal position plus its location error (inches, package axes).
pub fn position_of(terms: &ErrorTerms, row: usize) -> Vec3 {
    let r = &terms.rows[row];
    terms.layout.sensors()[row].position(&terms.arms) + Vec3::new(r[4], r[5], r[6])
}

/// [`position_of`] a 3-2-2-2 sensor.
pub fn sensor_position(terms: &ErrorTerms, s: Sensor) -> Vec3 {
    position_of(terms, s.row())
}

/// What sensor `row` reports when the quantity it senses is `a` (the
/// acceleration at its position, or the angular velocity for a rate
/// sensor): bias plus its axis's component plus the sensitivities.
#[inline]
pub fn reading_of(terms: &ErrorTerms, row: usize, a: &Vec3) -> f64 {
    let r = &terms.rows[row];
    let axis = &terms.layout.sensors()[row].axis;
    match terms.layout.sensors()[row].direction() {
        // A coordinate axis: its component taken as is (not multiplied by
        // 1 and added to two zeros), as the report's sensor model writes it.
        Some(j) => {
            let mut q = r[0] + a[j - 1];
            for k in 1..=3 {
                q += r[k] * a[k - 1];
            }
            q
        }
        None => {
            let mut q = r[0] + axis.dot(a);
            for k in 1..=3 {
                q += r[k] * a[k - 1];
            }
            q
        }
    }
}

/// What 3-2-2-2 sensor `s` reports when the acceleration at its position is
/// `a` (A1-23..A1-25).
#[inline]
pub fn sensor_reading(terms: &ErrorTerms, s: Sensor, a: &Vec3) -> f64 {
    reading_of(terms, s.row(), a)
}

/// What sensor `row` reports for the motion `(a0, wdot, w)`.
pub fn output_of(terms: &ErrorTerms, row: usize, a0: &Vec3, wdot: &Vec3, w: &Vec3) -> f64 {
    match terms.layout.sensors()[row].kind {
        SensorKind::Accelerometer => {
            let r = position_of(terms, row);
            reading_of(terms, row, &point_acceleration(a0, wdot, w, &r))
        }
        SensorKind::Rate => reading_of(terms, row, w),
    }
}

/// What 3-2-2-2 sensor `s` reports for the motion `(a0, wdot, w)`.
pub fn sensor_output(terms: &ErrorTerms, s: Sensor, a0: &Vec3, wdot: &Vec3, w: &Vec3) -> f64 {
    output_of(terms, s.row(), a0, wdot, w)
}

/// Every sensor's output for the motion `(a0, wdot, w)`, in the layout's
/// order (for the 3-2-2-2 that of `nine::CHANNEL_NAMES`: a0x a0y a0z a1y
/// a1z a2x a2z a3x a3y).
pub fn sensor_outputs(terms: &ErrorTerms, a0: &Vec3, wdot: &Vec3, w: &Vec3) -> Vec<f64> {
    (0..terms.layout.len())
        .map(|row| output_of(terms, row, a0, wdot, w))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Arms;

    #[test]
    fn a_perfect_package_reads_the_kinematics() {
        let mut t = ErrorTerms::perfect(1.0);
        t.arms = Arms([1.0, 2.0, 3.0]);
        // Pure spin about z at 10 rad/s: the sensor on x at 1 in sees the
        // centripetal -100 in/s^2 along x, but measures y and z: nothing.
        let z = Vec3::zeros();
        let w = Vec3::new(0.0, 0.0, 10.0);
        let q = sensor_outputs(&t, &z, &z, &w);
        assert_eq!(q, [0.0; 9]);
        // The sensor on y (2 in) measuring x sees wdot_z x r: -2 * wdot_z.
        let wdot = Vec3::new(0.0, 0.0, 5.0);
        let q = sensor_outputs(&t, &z, &wdot, &z);
        assert_eq!(q[Sensor::Y1.row()], -10.0);
        // ... and the one on x measuring y, +1 * wdot_z.
        assert_eq!(q[Sensor::X2.row()], 5.0);
    }

    #[test]
    fn bias_scale_cross_and_location_errors_enter_as_written() {
        let t = ErrorTerms::perfect(2.0)
            .with_e(0, 1, 0, 3.0) // bias of a0x
            .with_e(0, 1, 1, 0.01) // its scale factor
            .with_e(0, 1, 2, -0.02) // its sensitivity to y
            .with_s(1, 2, 1, 0.1); // a1y sits 0.1 in further out on x
        let a0 = Vec3::new(100.0, 50.0, 0.0);
        let z = Vec3::zeros();
        let q = sensor_outputs(&t, &a0, &z, &z);
        assert_eq!(
            q[Sensor::O1.row()],
            3.0 + 100.0 + 0.01 * 100.0 - 0.02 * 50.0
        );
        let wdot = Vec3::new(0.0, 0.0, 10.0);
        let q = sensor_outputs(&t, &z, &wdot, &z);
        // wdot_z x (2.1, 0, 0) = (0, 21, 0).
        assert!((q[Sensor::X2.row()] - 21.0).abs() < 1e-12);
        assert_eq!(sensor_position(&t, Sensor::X2), Vec3::new(2.1, 0.0, 0.0));
    }
}
