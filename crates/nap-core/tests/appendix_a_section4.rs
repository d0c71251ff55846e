//! Appendix A Section 1 and Section 4 (report lines 1045 and 1331-1473):
//! the growth of the angular-acceleration estimates of the arrays that
//! integrate the angular velocity (3-3-3, 3-2-1) against the 3-2-2-2, and
//! whether f64 changes a conclusion the report drew with "about 35
//! significant figures" (Section 4.3).
//!
//! The estimator is the field model (`field_run`, NAPFLDEUL's Euler) with a
//! perfect package's matrices, whose [B] holds the layout's nominal
//! products: for 3-3-3 `wdot_x = Q_x - wy wz`, `wdot_y = Q_y + wx wz`,
//! `wdot_z = Q_z` (A-25..A-30 with A1-13's signs; docs/DEVIATIONS.md
//! section 21). The command-line runs of the same studies, and their
//! figures, are scripts/appendix-a-studies.sh's (docs/VERIFICATION.md).

use nap_core::dd::euler_dd;
use nap_core::layout::{Builtin, Layout};
use nap_core::signal::Signal;
use nap_core::system::FieldMatrices;
use nap_core::{
    lab_run, Arms, Coefficients, ErrorTerms, Model, SystemMatrices, TimeGrid, Vec3, Vec6,
};
use std::convert::Infallible;

/// The field matrices of a perfect package of layout `b` with arm `r`.
fn perfect(b: Builtin, r: f64) -> FieldMatrices {
    let t = ErrorTerms::perfect_of(Layout::of(b), Arms::equal(r));
    SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&t, Model::Exact))
        .field()
        .unwrap()
}

/// The f64 Euler estimates (angular) of the record `m` on `grid`.
fn euler_f64(fm: FieldMatrices, grid: TimeGrid, m: Vec<Vec6>) -> (Vec<f64>, Vec<Vec3>) {
    let times: Vec<f64> = (0..grid.len()).map(|i| grid.t(i)).collect();
    let est = nap_core::dd::euler_f64(&fm, grid, &times, &m, &Vec3::zeros());
    (times, est)
}

#[test]
fn section_1_a_bias_of_100_grows_to_about_1700_after_one_second_in_f64_as_in_double_double() {
    // "for accelerometer bias errors equivalent to an error of 100 rad/s^2
    // at the initialization of the integration, the angular acceleration
    // error will be of the order of 1700 rad/s^2 for an integration step of
    // one millionth of a second carrying the computation for a one second
    // period of time" (3-3-3; Section 4.2: E_x = E_y = E_z = 100).
    let fm = perfect(Builtin::Coplanar333, 4.0);
    let grid = TimeGrid::new(0.0, 1.0, 1e-6).unwrap();
    let e = Vec6::new(100.0, 100.0, 100.0, 0.0, 0.0, 0.0);
    let m = vec![e; grid.len() as usize];
    let (times, f64_est) = euler_f64(fm, grid, m.clone());
    let dd_est = euler_dd(&fm, &times, &m, &Vec3::zeros());
    let last = f64_est.last().unwrap();
    let error = (last - Vec3::new(0.0, 0.0, 0.0)).abs().max();
    // The largest of the three errors after 1 s is 1.7e3 to two figures.
    assert_eq!((error / 100.0).round(), 17.0, "{last}");
    // z needs no integration: its estimate is the bias, exactly.
    assert_eq!(last.z, 100.0);
    // f64 and double-double agree to 1e-9 of the error over the 10^6 steps.
    let d = dd_est.last().unwrap();
    assert!((last - d).abs().max() < 1e-9 * error, "{last} {d}");
}

/// A sine of angular acceleration about `axis`, amplitude 11,580 rad/s^2,
/// period 100 ms, from 50 ms (Figure A-4).
#[derive(Clone, Copy)]
struct Figure4 {
    axis: usize,
}

impl Signal for Figure4 {
    type Error = Infallible;
    fn at(&mut self, t: f64) -> Result<Vec6, Infallible> {
        let mut v = Vec6::zeros();
        if t >= 0.05 {
            v[self.axis] = 11_580.0 * (2.0 * std::f64::consts::PI * (t - 0.05) / 0.1).sin();
        }
        Ok(v)
    }
}

/// The package of Section 4.3's runs: every sensitivity 2 %, its sign drawn
/// from a seeded generator (the report does not give its pattern).
fn two_percent(b: Builtin, seed: u64) -> ErrorTerms {
    let mut t = ErrorTerms::perfect_of(Layout::of(b), Arms::equal(4.0));
    let mut x = seed;
    for row in t.rows.iter_mut() {
        for v in row[1..4].iter_mut() {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            *v = if (x >> 33) & 1 == 1 { 0.02 } else { -0.02 };
        }
    }
    t
}

/// The first time the estimate of `wdot_x` is off by more than ten times the
/// input's amplitude, in f64 and in double-double.
fn blow_up(b: Builtin, axis: usize, dt: f64, seed: u64) -> (Option<f64>, Option<f64>) {
    let t = two_percent(b, seed);
    let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&t, Model::Exact));
    let grid = TimeGrid::new(0.0, 1.0, dt).unwrap();
    let lab: Vec<_> = lab_run(sys, Figure4 { axis }, grid, Vec3::zeros())
        .map(|s| s.unwrap())
        .collect();
    let m: Vec<Vec6> = lab.iter().map(|s| s.measured).collect();
    let fm = perfect(b, 4.0);
    let (times, est) = euler_f64(fm, grid, m.clone());
    let dd = euler_dd(&fm, &times, &m, &Vec3::zeros());
    let first = |e: &[Vec3]| {
        e.iter()
            .zip(&lab)
            .find(|(e, s)| {
                // NaN counts as off.
                let off = (e.x - s.truth[0]).abs();
                off.is_nan() || off > 115_800.0
            })
            .map(|(_, s)| s.time)
    };
    (first(&est), first(&dd))
}

#[test]
fn section_4_3_the_six_accelerometer_array_is_unstable_and_f64_agrees() {
    // "the six accelerometer configuration is shown to produce unstable
    // estimates ... after less than 0.15 seconds for certain conditions":
    // about y, at 1 ms and at 0.1 ms, for every one of several sign
    // patterns;
    // the 3-2-2-2, which integrates nothing, never leaves the bound. The
    // time it happens is the same in double-double (to a step or two).
    for seed in 1..=5 {
        for dt in [1e-3, 1e-4] {
            let (f, d) = blow_up(Builtin::Six321, 1, dt, seed);
            let (f, d) = (f.unwrap(), d.unwrap());
            // At a 1 ms step within 0.15 s (0.10-0.12 s), at 0.1 ms later
            // (0.17-0.20 s) but within the second.
            if dt == 1e-3 {
                assert!(f < 0.15, "seed {seed} dt {dt}: {f}");
            }
            assert!((f - d).abs() <= 2.0 * dt, "seed {seed} dt {dt}: {f} {d}");
            assert_eq!(blow_up(Builtin::Nap3222, 1, dt, seed), (None, None));
        }
    }
}
