//! Linear acceleration at another point of a rigid head.
//!
//! For a point P at body vector r from the package origin O, all in the
//! body (package) frame,
//!
//! ```text
//! a_P = a_O + wdot x r + w x (w x r)
//! ```
//!
//! (rigid-body kinematics: with R the attitude, body-frame vectors rotate
//! with R, R'' = R (W' + W^2) for W = R^T R' the skew matrix of w, so
//! R^T d^2(R r)/dt^2 = wdot x r + w x (w x r)). napfld uses it with the
//! corrected wdot and the estimated w to give the head's centre of gravity
//! (or any point) instead of the package origin: [`at_point`] is that
//! output transform over a whole [`TraceSample`].

use crate::{TraceSample, Vec3};

/// The acceleration at body vector `r` (A1-13; one formula for every
/// caller, in `kinematics`).
pub use crate::kinematics::point_acceleration;

/// napfld's `--at`: the field sample `s` with its corrected linear
/// acceleration (`truth[3..6]`, in/s^2) moved from the package origin to
/// the point at `r` (inches, package axes), using the corrected angular
/// acceleration (`truth[0..3]`) and the estimated angular velocity (`w`) of
/// the same sample. Time, angular values and the measured columns are left
/// as they are: the measured `q*` stay what the package's origin reported.
#[inline]
pub fn at_point(s: &TraceSample, r: &Vec3) -> TraceSample {
    let wdot = s.truth.fixed_rows::<3>(0).into_owned();
    let a0 = s.truth.fixed_rows::<3>(3).into_owned();
    let mut out = *s;
    out.truth
        .fixed_rows_mut::<3>(3)
        .copy_from(&point_acceleration(&a0, &wdot, &s.w, r));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec6;
    use nalgebra::Matrix3;

    /// Rz(th) and its first two derivatives with respect to th.
    fn rz(th: f64) -> [Matrix3<f64>; 3] {
        let (s, c) = th.sin_cos();
        [
            Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            Matrix3::new(-s, -c, 0.0, c, -s, 0.0, 0.0, 0.0, 0.0),
            Matrix3::new(-c, s, 0.0, -s, -c, 0.0, 0.0, 0.0, 0.0),
        ]
    }

    /// Rx(ph) and its first two derivatives with respect to ph.
    fn rx(ph: f64) -> [Matrix3<f64>; 3] {
        let (s, c) = ph.sin_cos();
        [
            Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
            Matrix3::new(0.0, 0.0, 0.0, 0.0, -s, -c, 0.0, c, -s),
            Matrix3::new(0.0, 0.0, 0.0, 0.0, -c, s, 0.0, -s, -c),
        ]
    }

    /// The axial vector of the skew part of m.
    fn vee(m: &Matrix3<f64>) -> Vec3 {
        let s = (m - m.transpose()) * 0.5;
        Vec3::new(s[(2, 1)], s[(0, 2)], s[(1, 0)])
    }

    /// Exact kinematics: attitude R(t) = Rz(alpha t) Rx(beta t + gamma t^2)
    /// (all three body axes turning, w(0) = (beta, 0, alpha) != 0), origin
    /// moving along o(t) = (sin 3t, 2 t^2, t^3 / 3). R' and R'' by the
    /// product rule from the analytic derivatives of Rz and Rx; the
    /// body-frame acceleration of P is R^T (o'' + R'' r), and the body w
    /// and wdot come from R^T R' and its derivative R'^T R' + R^T R''.
    #[test]
    fn matches_exact_kinematics_to_1e_9() {
        let (alpha, beta, gamma) = (30.0, -20.0, 500.0);
        let r = Vec3::new(2.5, -1.2, 3.1);
        for step in 0..=100 {
            let t = step as f64 * 1e-3;
            let (th, th1, th2) = (alpha * t, alpha, 0.0);
            let (ph, ph1, ph2) = (
                beta * t + gamma * t * t,
                beta + 2.0 * gamma * t,
                2.0 * gamma,
            );
            let [z0, z1, z2] = rz(th);
            let [x0, x1, x2] = rx(ph);
            let (zd, zdd) = (z1 * th1, z2 * th1 * th1 + z1 * th2);
            let (xd, xdd) = (x1 * ph1, x2 * ph1 * ph1 + x1 * ph2);
            let rot = z0 * x0;
            let rot1 = zd * x0 + z0 * xd;
            let rot2 = zdd * x0 + zd * xd * 2.0 + z0 * xdd;
            let w = vee(&(rot.transpose() * rot1));
            let wdot = vee(&(rot1.transpose() * rot1 + rot.transpose() * rot2));
            let o2 = Vec3::new(-9.0 * (3.0 * t).sin(), 4.0, 2.0 * t);
            let exact = rot.transpose() * (o2 + rot2 * r);
            let a0 = rot.transpose() * o2;
            let got = point_acceleration(&a0, &wdot, &w, &r);
            assert!(
                (got - exact).norm() <= 1e-9 * exact.norm(),
                "t = {t}: {got:?} vs {exact:?}"
            );
            // The case is not degenerate: all of w's components turn.
            if step == 0 {
                assert!(w.x.abs() > 1.0 && w.z.abs() > 1.0);
            }
            if step == 50 {
                assert!(w.iter().all(|c| c.abs() > 1.0), "{w:?}");
            }
        }
    }

    #[test]
    fn no_rotation_is_no_change_and_pure_spin_is_centripetal() {
        let a0 = Vec3::new(1.0, 2.0, 3.0);
        let r = Vec3::new(0.0, 4.0, 0.0);
        assert_eq!(
            point_acceleration(&a0, &Vec3::zeros(), &Vec3::zeros(), &r),
            a0
        );
        // Spin about z at 10 rad/s: -w^2 r towards the axis.
        let got = point_acceleration(
            &Vec3::zeros(),
            &Vec3::zeros(),
            &Vec3::new(0.0, 0.0, 10.0),
            &r,
        );
        assert_eq!(got, Vec3::new(0.0, -400.0, 0.0));
    }

    #[test]
    fn at_point_moves_only_the_corrected_linear_acceleration() {
        // The docs' head CG: 1 in forward of and 2 in above the origin
        // (J211 z down), 4000 rad/s^2 and 25 rad/s about y. By hand:
        // wdot x r = (-8000, 0, -4000), w x (w x r) = (-625, 0, 1250).
        let s = TraceSample {
            time: 0.0125,
            w: Vec3::new(0.0, 25.0, 0.0),
            truth: Vec6::new(0.0, 4000.0, 0.0, 100.0, -50.0, 20.0),
            measured: Vec6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0),
        };
        let p = at_point(&s, &Vec3::new(1.0, 0.0, -2.0));
        assert_eq!(
            p.truth,
            Vec6::new(0.0, 4000.0, 0.0, 100.0 - 8625.0, -50.0, 20.0 - 2750.0)
        );
        assert_eq!((p.time, p.w, p.measured), (s.time, s.w, s.measured));
        // The origin itself changes nothing.
        assert_eq!(at_point(&s, &Vec3::zeros()), s);
    }
}
