//! The library's sensor model (`nap_core::sensors`) against the independent
//! simulation of the test helpers (`common::sensor_outputs`, written from
//! the physics alone), and against the laboratory equations it must agree
//! with; and the zeroed system matrices (`SystemMatrices::zeroed`) against
//! zeroing done by hand.

use crate::common;
use crate::common::Rng;
use nap_core::nine::Nine;
use nap_core::sensors::{sensor_outputs, sensor_position};
use nap_core::{Coefficients, Model, Sensor, SystemMatrices, Vec3};

/// Relative agreement of two computations of the same sum of a few products
/// (different association at most): a few ulps of the largest term.
const SAME_SUM: f64 = 1e-14;

#[test]
fn library_sensor_model_is_the_independent_one() {
    let mut rng = Rng(0x5e45_0125);
    for case in 0..500 {
        let arms = [
            0.5 + 2.5 * (rng.uniform() + 1.0) / 2.0,
            0.5 + 2.5 * (rng.uniform() + 1.0) / 2.0,
            0.5 + 2.5 * (rng.uniform() + 1.0) / 2.0,
        ];
        let t = rng.error_terms(50.0, 0.05, 0.05, arms);
        let a0 = rng.vec3(5e4);
        let wdot = rng.vec3(1e4);
        let w = rng.vec3(60.0);
        let lib = sensor_outputs(&t, &a0, &wdot, &w);
        let ind = common::sensor_outputs(&t, a0, wdot, w);
        // The scale of the terms summed: the largest acceleration at any
        // sensor (about |a0| + |wdot| r + |w|^2 r).
        let scale = a0.norm() + 3.5 * (wdot.norm() + w.norm_squared());
        for s in Sensor::ALL {
            let (a, b) = (lib[s.row()], ind[s.row()]);
            assert!(
                (a - b).abs() <= SAME_SUM * scale,
                "case {case}, {s:?}: {a} vs {b}"
            );
        }
        // The position: nominal plus location error.
        let p = sensor_position(&t, Sensor::Y3);
        assert_eq!(
            p,
            Vec3::new(t.s(2, 3, 1), arms[1] + t.s(2, 3, 2), t.s(2, 3, 3))
        );
    }
}

#[test]
fn combined_outputs_are_the_laboratory_equations() {
    // Nine::combine of the sensor model is SystemMatrices::measure with
    // Model::Exact coefficients: the two ways of writing one model.
    let mut rng = Rng(0x1ab_0ef);
    for _ in 0..200 {
        let t = rng.error_terms(40.0, 0.03, 0.025, [1.2, 1.9, 2.4]);
        let sys =
            SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&t, Model::Exact));
        let nine = Nine::new(t.arms).unwrap();
        let a0 = rng.vec3(4e4);
        let wdot = rng.vec3(8e3);
        let w = rng.vec3(40.0);
        let m = nine.combine(&sensor_outputs(&t, &a0, &wdot, &w));
        let x = nap_core::Vec6::new(wdot.x, wdot.y, wdot.z, a0.x, a0.y, a0.z);
        let want = sys.measure(&x, &w);
        for c in 0..6 {
            // Angular outputs divide differences of ~4e4 in/s^2 by ~2 in.
            let scale = 4e4 + 8e3 * 2.4 + 1600.0 * 2.4;
            assert!(
                (m[c] - want[c]).abs() <= 1e-12 * scale,
                "channel {c}: {} vs {}",
                m[c],
                want[c]
            );
        }
    }
}

#[test]
fn zeroed_matrices_are_zeroing_by_hand() {
    // Channels zeroed over a window at rest rotating at omega0 (x = 0):
    // the zeroed outputs are measure(x, w) - measure(0, omega0), and the
    // field correction of them with the zeroed matrices gives x back.
    let mut rng = Rng(0x2e40);
    for _ in 0..200 {
        let t = rng.error_terms(40.0, 0.03, 0.025, [1.2, 1.9, 2.4]);
        let sys =
            SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&t, Model::Exact));
        let omega0 = rng.vec3(30.0);
        let zeroed = sys.zeroed(&omega0);
        let x = nap_core::Vec6::new(
            8e3 * rng.uniform(),
            8e3 * rng.uniform(),
            8e3 * rng.uniform(),
            4e4 * rng.uniform(),
            4e4 * rng.uniform(),
            4e4 * rng.uniform(),
        );
        let w = rng.vec3(40.0);
        let by_hand = sys.measure(&x, &w) - sys.measure(&nap_core::Vec6::zeros(), &omega0);
        let m = zeroed.measure(&x, &w);
        for c in 0..6 {
            assert!((m[c] - by_hand[c]).abs() <= 1e-10 * 4e4, "{c}");
        }
        let back = zeroed.field().unwrap().correct(&by_hand, &w);
        for c in 0..6 {
            assert!(
                (back[c] - x[c]).abs() <= 1e-9 * 4e4,
                "{c}: {} vs {}",
                back[c],
                x[c]
            );
        }
        // At rest the zeroed bias is nothing at all.
        assert_eq!(sys.zeroed(&Vec3::zeros()).bi, nap_core::Vec6::zeros());
    }
}
