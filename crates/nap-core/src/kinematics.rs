//! Rigid-body kinematics in the 13 regressors of the laboratory equations:
//! the one place where a sensor's reading is written in terms of the
//! motion, for every layout (`layout`), the coefficient model
//! (`coefficients`) and the simulations (`sensors`).
//!
//! A point at `r` of a rigid body whose origin accelerates at `a0`, turning
//! at `w` with angular acceleration `wdot`, accelerates at (A1-13)
//!
//! ```text
//! a(r) = a0 + wdot x r + w x (w x r)
//! ```
//!
//! and an accelerometer with sensitive axis `v` reads `v . a(r)`, which is
//! linear in the 13 regressors of Figure 3 (the columns of the laboratory
//! equations):
//!
//! ```text
//! [1, wdot_x, wdot_y, wdot_z, wx^2, wy^2, wz^2, wx*wy, wx*wz, wy*wz, a0x, a0y, a0z]
//! ```
//!
//! * `v . (wdot x r) = wdot . (r x v)`;
//! * `v . (w x (w x r)) = (v.w)(w.r) - (v.r)|w|^2`, whose `w_a^2`
//!   coefficient is `v_a r_a - v.r` and whose `w_a w_b` coefficient is
//!   `v_a r_b + v_b r_a`;
//! * `v . a0` gives the last three.

use crate::dual::Real;
use crate::Vec3;

/// Number of regressors (coefficients per channel): bias, 3 angular
/// accelerations, 6 angular-velocity products, 3 linear accelerations.
pub const PER_CHANNEL: usize = 13;

/// Index of the first angular-velocity product among the regressors.
pub const PRODUCTS: usize = 4;

/// Index of the first linear acceleration among the regressors.
pub const LINEAR: usize = 10;

/// `a x b`, in the operation order of nalgebra's `Vector3::cross`.
#[inline]
pub fn cross<T: Real>(a: &[T; 3], b: &[T; 3]) -> [T; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a . b`, in the operation order of nalgebra's `Vector3::dot`.
#[inline]
pub fn dot<T: Real>(a: &[T; 3], b: &[T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The 13 coefficients of the rotational part of `v . a(q)`, that is of
/// `v . (wdot x q + w x (w x q))` (A1-13 without the origin's `a0`), in the
/// regressors of the module docs; bilinear in `(v, q)`, the constant and
/// `a0` slots zero.
pub fn regressors(v: &Vec3, q: &Vec3) -> [f64; PER_CHANNEL] {
    regressors_of(&[v.x, v.y, v.z], &[q.x, q.y, q.z])
}

/// [`regressors`] over any [`Real`] scalar.
pub fn regressors_of<T: Real>(v: &[T; 3], q: &[T; 3]) -> [T; PER_CHANNEL] {
    let zero = T::constant(0.0);
    let qv = cross(q, v);
    let vq = dot(v, q);
    [
        zero,
        qv[0],
        qv[1],
        qv[2],
        v[0] * q[0] - vq,
        v[1] * q[1] - vq,
        v[2] * q[2] - vq,
        v[0] * q[1] + v[1] * q[0],
        v[0] * q[2] + v[2] * q[0],
        v[1] * q[2] + v[2] * q[1],
        zero,
        zero,
        zero,
    ]
}

/// The whole reading of an ideal accelerometer with axis `v` at `q`, in the
/// regressors: [`regressors`] plus `v . a0` (the constant slot zero).
pub fn reading_regressors(v: &Vec3, q: &Vec3) -> [f64; PER_CHANNEL] {
    let mut r = regressors(v, q);
    r[LINEAR..].copy_from_slice(v.as_slice());
    r
}

/// The acceleration of the point `r` of a rigid body (A1-13):
/// `a_0 + wdot x r + w x (w x r)`.
#[inline]
pub fn point_acceleration(a0: &Vec3, wdot: &Vec3, w: &Vec3, r: &Vec3) -> Vec3 {
    a0 + wdot.cross(r) + w.cross(&w.cross(r))
}

/// The 13 regressors' values for one motion, in the order of the module
/// docs (the constant slot 1).
pub fn regressor_values(a0: &Vec3, wdot: &Vec3, w: &Vec3) -> [f64; PER_CHANNEL] {
    [
        1.0,
        wdot.x,
        wdot.y,
        wdot.z,
        w.x * w.x,
        w.y * w.y,
        w.z * w.z,
        w.x * w.y,
        w.x * w.z,
        w.y * w.z,
        a0.x,
        a0.y,
        a0.z,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_regressors_reproduce_the_point_acceleration() {
        // Any axis, point and motion: the reading written in the 13
        // regressors equals the axis dotted with A1-13 evaluated directly.
        let v = Vec3::new(0.3, -0.5, 0.81);
        let q = Vec3::new(1.2, -2.5, 0.7);
        let (a0, wdot, w) = (
            Vec3::new(100.0, -40.0, 7.0),
            Vec3::new(900.0, -300.0, 1200.0),
            Vec3::new(12.0, -30.0, 21.0),
        );
        let direct = v.dot(&point_acceleration(&a0, &wdot, &w, &q));
        let r = reading_regressors(&v, &q);
        let x = regressor_values(&a0, &wdot, &w);
        let via: f64 = r.iter().zip(&x).map(|(a, b)| a * b).sum();
        assert!(
            (direct - via).abs() < 1e-12 * direct.abs().max(1.0),
            "{direct} {via}"
        );
    }
}
