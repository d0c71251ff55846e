//! The nine-channel combination (`nap_core::nine`) against a rigid body
//! simulated independently (`common::sensor_outputs`: full kinematics
//! `a_P = a_O + wdot x r + w x (w x r)` at each sensor, the sensor model
//! A1-23..A1-25), and against the laboratory model's prediction.
//!
//! * Ideal sensors at their nominal positions: the combination returns the
//!   true angular and linear accelerations to 1e-9 relative at every sample,
//!   with equal or unequal arms, whatever the angular velocity (up to
//!   10^4 rad/s), because the centripetal terms cancel between the pairs.
//! * Sensors with location errors and cross-axis sensitivities: the
//!   combination *is* the laboratory equations with `Model::Exact`
//!   coefficients, to rounding; with `Model::FirstOrder` (Figure 2-2's
//!   angular model) the residual is the neglected `delta*epsilon` products,
//!   so it falls as the square of the error size (ratio 4 per halving).

use crate::common::{sensor_outputs, Rng};
use nap_core::nine::Nine;
use nap_core::{Arms, Coefficients, ErrorTerms, Model, SystemMatrices, Vec3, Vec6};

/// The report's ENDEVCO mount: 1.5 in on every axis.
const EQUAL: [f64; 3] = [1.5; 3];
/// Distinct arms, as on the VRTC head of Section 6.1.2.
const UNEQUAL: [f64; 3] = [1.2, 1.9, 2.4];
/// Strongly unequal arms: any arm in the wrong pair shows at once.
const SKEWED: [f64; 3] = [0.4, 3.0, 1.1];

/// A smooth rigid-body motion with analytic angular velocity and its exact
/// derivative: `w(t) = w0 + c t + (A/W) sin(W t)`, so
/// `wdot(t) = c + A cos(W t)`, and an origin acceleration
/// `a0(t) = b + B sin(W2 t + 1)`. With `|c| > |A|` and `|b| > |B|` no
/// component passes through zero, so a relative tolerance holds at every
/// sample.
struct Motion {
    w0: Vec3,
    c: Vec3,
    a: Vec3,
    b: Vec3,
    bb: Vec3,
}

/// Angular frequencies of the motion (rad/s): about one cycle over the
/// 10 ms of [`times`].
const OMEGA: f64 = 600.0;
const OMEGA2: f64 = 450.0;

impl Motion {
    /// A motion whose angular velocity starts at size `w` (rad/s) and
    /// changes by up to 150 rad/s over [`times`], with angular acceleration
    /// about 10^4 rad/s^2 and origin acceleration about 100 g.
    fn new(w: f64) -> Motion {
        Motion {
            w0: Vec3::new(0.8, -0.6, 1.0) * w,
            c: Vec3::new(1.2e4, -0.9e4, 1.5e4),
            a: Vec3::new(0.8e4, 0.6e4, -1.0e4),
            b: Vec3::new(3e4, -2e4, 2.5e4),
            bb: Vec3::new(1e4, 1.5e4, -2e4),
        }
    }

    fn w(&self, t: f64) -> Vec3 {
        self.w0 + self.c * t + self.a * ((OMEGA * t).sin() / OMEGA)
    }

    fn wdot(&self, t: f64) -> Vec3 {
        self.c + self.a * (OMEGA * t).cos()
    }

    fn a0(&self, t: f64) -> Vec3 {
        self.b + self.bb * (OMEGA2 * t + 1.0).sin()
    }

    /// The true six outputs (angular x, y, z then linear x, y, z).
    fn truth(&self, t: f64) -> Vec6 {
        let (wd, a0) = (self.wdot(t), self.a0(t));
        Vec6::new(wd.x, wd.y, wd.z, a0.x, a0.y, a0.z)
    }
}

/// 201 samples over 10 ms.
fn times() -> impl Iterator<Item = f64> {
    (0..=200).map(|i| i as f64 * 5e-5)
}

fn ideal(arms: [f64; 3]) -> ErrorTerms {
    let mut t = ErrorTerms::perfect(1.0);
    t.arms = Arms(arms);
    t
}

/// Largest relative error over every sample and channel.
fn worst_relative(nine: &Nine, t: &ErrorTerms, m: &Motion) -> f64 {
    let mut worst: f64 = 0.0;
    for time in times() {
        let q = sensor_outputs(t, m.a0(time), m.wdot(time), m.w(time));
        let got = nine.combine(&q);
        let want = m.truth(time);
        for (g, w) in got.iter().zip(want.iter()) {
            worst = worst.max((g - w).abs() / w.abs());
        }
    }
    worst
}

#[test]
fn ideal_sensors_give_the_true_motion_to_1e9_whatever_the_angular_velocity() {
    for arms in [EQUAL, UNEQUAL, SKEWED] {
        let nine = Nine::new(Arms(arms)).unwrap();
        for w in [0.0, 30.0, 300.0, 3e3, 1e4] {
            let worst = worst_relative(&nine, &ideal(arms), &Motion::new(w));
            eprintln!("ideal sensors, arms {arms:?}, |w| ~ {w}: worst relative error {worst:.1e}");
            assert!(worst <= 1e-9, "arms {arms:?}, |w| ~ {w}: {worst:e}");
        }
    }
}

/// Why it is exact: each pair alone carries a centripetal `w_a w_b` far
/// larger than the angular acceleration (at 3000 rad/s, 10^7 against 10^4),
/// and the other pair of the same formula carries the same product with the
/// opposite rotational part, each divided by its own arm.
#[test]
fn each_pair_alone_carries_the_centripetal_product_that_its_partner_cancels() {
    let arms = SKEWED;
    let t = ideal(arms);
    let m = Motion::new(3e3);
    let s = nap_core::Sensor::ALL;
    let [o1, o2, o3, x2, x3, y1, y3, z1, z2] = s.map(|s| s.row());
    for time in times() {
        let (w, wd) = (m.w(time), m.wdot(time));
        let q = sensor_outputs(&t, m.a0(time), wd, w);
        let pair = |i: usize, o: usize, r: f64| (q[i] - q[o]) / r;
        let near = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (w.norm_squared() + wd.amax());
        let (r1, r2, r3) = (arms[0], arms[1], arms[2]);
        // wdot_x: (a2z - a0z)/rho2 = wdot_x + wy wz, (a3y - a0y)/rho3 = -wdot_x + wy wz.
        assert!(near(pair(y3, o3, r2), wd.x + w.y * w.z));
        assert!(near(pair(z2, o2, r3), -wd.x + w.y * w.z));
        // wdot_y: (a3x - a0x)/rho3 = wdot_y + wx wz, (a1z - a0z)/rho1 = -wdot_y + wx wz.
        assert!(near(pair(z1, o1, r3), wd.y + w.x * w.z));
        assert!(near(pair(x3, o3, r1), -wd.y + w.x * w.z));
        // wdot_z: (a1y - a0y)/rho1 = wdot_z + wx wy, (a2x - a0x)/rho2 = -wdot_z + wx wy.
        assert!(near(pair(x2, o2, r1), wd.z + w.x * w.y));
        assert!(near(pair(y1, o1, r2), -wd.z + w.x * w.y));
    }
}

/// The test above has teeth: combining unequal-arm sensors with one common
/// arm (their mean) leaves the centripetal products uncancelled.
#[test]
fn a_common_arm_for_unequal_arms_leaves_the_centripetal_products() {
    let mean = UNEQUAL.iter().sum::<f64>() / 3.0;
    let wrong = Nine::new(Arms::equal(mean)).unwrap();
    let m = Motion::new(300.0);
    let worst = worst_relative(&wrong, &ideal(UNEQUAL), &m);
    assert!(worst > 1e-2, "{worst:e}");
    // At rest the same package would only be mis-scaled (a few per cent).
    let still = worst_relative(&wrong, &ideal(UNEQUAL), &Motion::new(0.0));
    assert!(still < worst, "{still:e} vs {worst:e}");
}

/// Error terms with location errors up to `delta` (in) and cross-axis
/// sensitivities up to `cross` on every sensor (no bias or scale factor),
/// from a fixed draw, on arms `arms`.
fn location_and_cross_axis(delta: f64, cross: f64, arms: [f64; 3]) -> ErrorTerms {
    let mut t = Rng(0x0DD5).error_terms(0.0, 1.0, 1.0, arms);
    for (row, s) in t.rows.iter_mut().zip(nap_core::Sensor::ALL) {
        for k in 1..=3 {
            row[k] = if k == s.direction() {
                0.0
            } else {
                row[k] * cross
            };
            row[3 + k] *= delta;
        }
    }
    t
}

/// Largest |nine-channel output - lab prediction| over the motion, angular
/// (rad/s^2) and linear (in/s^2) separately.
fn lab_residual(t: &ErrorTerms, model: Model, m: &Motion) -> (f64, f64) {
    let nine = Nine::new(t.arms).unwrap();
    let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(t, model));
    let (mut ang, mut lin): (f64, f64) = (0.0, 0.0);
    for time in times() {
        let w = m.w(time);
        let got = nine.combine(&sensor_outputs(t, m.a0(time), m.wdot(time), w));
        let d = got - sys.measure(&m.truth(time), &w);
        ang = ang.max(d.fixed_rows::<3>(0).amax());
        lin = lin.max(d.fixed_rows::<3>(3).amax());
    }
    (ang, lin)
}

/// The report's error sizes (ERTERM003's 0.025 in, ERTERM012's 5 % cross
/// axis) plus biases and scale factors: the exact lab model predicts the
/// nine-channel output to rounding, at every sample, whatever the arms and
/// the angular velocity.
#[test]
fn nine_channel_output_equals_the_exact_lab_model_to_rounding() {
    for arms in [EQUAL, UNEQUAL, SKEWED] {
        for w in [30.0, 300.0, 3e3] {
            let mut t = location_and_cross_axis(0.025, 0.05, arms);
            let mut rng = Rng(7);
            for row in t.rows.iter_mut() {
                row[0] = 40.0 * rng.uniform();
            }
            for s in nap_core::Sensor::ALL {
                t.rows[s.row()][s.direction()] = 0.02 * rng.uniform();
            }
            let m = Motion::new(w);
            let (ang, lin) = lab_residual(&t, Model::Exact, &m);
            // Rounding of sensor values of size a0 + rho w^2, divided by rho.
            let scale = 1e5 + w * w;
            eprintln!("exact model, arms {arms:?}, |w| ~ {w}: angular {ang:.2e} rad/s^2, linear {lin:.2e} in/s^2");
            assert!(ang <= 1e-13 * scale, "angular {ang:e}");
            assert!(lin <= 1e-13 * scale, "linear {lin:e}");
        }
    }
}

/// Figure 2-2's first-order angular model neglects exactly the products of
/// a location error with a sensitivity error: halving every error quarters
/// its residual against the nine-channel output. The observed ratio is 4 to
/// better than 1e-6; the linear channels, which keep the products, stay at
/// rounding.
#[test]
fn first_order_lab_model_residual_falls_as_the_square_of_the_error_size() {
    let m = Motion::new(300.0);
    for arms in [EQUAL, UNEQUAL] {
        let mut prev: Option<f64> = None;
        for (delta, cross) in [(0.04, 0.08), (0.02, 0.04), (0.01, 0.02), (0.005, 0.01)] {
            let t = location_and_cross_axis(delta, cross, arms);
            let (ang, lin) = lab_residual(&t, Model::FirstOrder, &m);
            let (exact, _) = lab_residual(&t, Model::Exact, &m);
            assert!(lin <= 1e-8, "linear {lin:e}");
            assert!(exact < 1e-6 * ang, "exact {exact:e} vs first-order {ang:e}");
            if let Some(p) = prev {
                let ratio = p / ang;
                eprintln!(
                    "first-order model, arms {arms:?}, delta {delta} in, cross {cross}: \
                     residual {ang:.4e} rad/s^2, ratio 4 {:+.1e}",
                    ratio - 4.0
                );
                assert!((ratio - 4.0).abs() < 1e-6, "ratio {ratio}");
            } else {
                eprintln!(
                    "first-order model, arms {arms:?}, delta {delta} in, cross {cross}: \
                     residual {ang:.4e} rad/s^2"
                );
            }
            prev = Some(ang);
        }
    }
}
