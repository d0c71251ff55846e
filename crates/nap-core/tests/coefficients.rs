//! The 78 coefficients against the derivation (Tables A1-2 and A3-2, worked
//! by hand below), against the printed Figure 2-2, and against rigid-body
//! kinematics simulated independently in `common`.

use crate::common::{figure_2_2, kinematic_coefficients, package_outputs, sensor_outputs, Rng};
use approx::assert_relative_eq;
use nap_core::constants::G;
use nap_core::{Coefficients, ErrorTerms, Model, SystemMatrices, Vec3, Vec6};

const R: f64 = 1.5;
const MODELS: [Model; 3] = [Model::Exact, Model::FirstOrder, Model::Report];

/// Asserts that exactly the named coefficients are non-zero, with the given
/// values (relative 1e-14), and every other one is exactly zero.
fn assert_only(k: &Coefficients, expected: &[(&str, f64)]) {
    for c in nap_core::Channel::ALL {
        for i in 0..13 {
            let name = Coefficients::name(c, i);
            let got = k.get(c, i);
            match expected.iter().find(|(n, _)| *n == name) {
                Some((_, v)) => assert_relative_eq!(got, *v, max_relative = 1e-14),
                None => assert_eq!(got, 0.0, "{name} should be 0, is {got}"),
            }
        }
    }
}

fn one(i: usize, j: usize, k: usize, v: f64) -> ErrorTerms {
    ErrorTerms::perfect(R).with_e(i, j, k, v)
}

fn one_s(i: usize, j: usize, k: usize, v: f64) -> ErrorTerms {
    ErrorTerms::perfect(R).with_s(i, j, k, v)
}

#[test]
fn perfect_package_gives_identity_and_zeros() {
    for m in MODELS {
        let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(
            &ErrorTerms::perfect(R),
            m,
        ));
        assert_eq!(sys.a_plus_i, nap_core::Mat6::identity());
        assert_eq!(sys.b, nap_core::Mat6::zeros());
        assert_eq!(sys.bi, Vec6::zeros());
    }
}

#[test]
fn bias_of_origin_y_sensor_is_erterm006() {
    // ERTERM006: a 1 g bias (386.089 in/s^2) on the y sensor at the origin.
    // Table A1-2: A0 = ... - (e3y0 - e0y0)/2rho3 -> +e0y0/2R;
    // C0 = (e1y0 - e0y0)/2rho1 - ... -> -e0y0/2R; Table A3-2: B0 = e0y0.
    for m in [Model::Exact, Model::FirstOrder] {
        let k = Coefficients::from_error_terms(&one(0, 2, 0, G), m);
        assert_only(
            &k,
            &[("AA0", G / (2.0 * R)), ("CA0", -G / (2.0 * R)), ("BL0", G)],
        );
    }
    // The printed CA0 = (E120 - E010 - E210 + E010)/(2R) loses E020.
    let k = Coefficients::from_error_terms(&one(0, 2, 0, G), Model::Report);
    assert_only(&k, &[("AA0", G / (2.0 * R)), ("BL0", G)]);
}

#[test]
fn bias_of_each_sensor_enters_its_pairs() {
    // A0, B0, C0 of Table A1-2 for the off-origin sensors.
    let b = 3.0;
    let k = Coefficients::from_error_terms(&one(2, 3, 0, b), Model::Exact);
    assert_only(&k, &[("AA0", b / (2.0 * R))]);
    let k = Coefficients::from_error_terms(&one(1, 3, 0, b), Model::Exact);
    assert_only(&k, &[("BA0", -b / (2.0 * R))]);
    let k = Coefficients::from_error_terms(&one(2, 1, 0, b), Model::Exact);
    assert_only(&k, &[("CA0", -b / (2.0 * R))]);
    // The origin z sensor feeds the x and y angular channels and CL0.
    let k = Coefficients::from_error_terms(&one(0, 3, 0, b), Model::Exact);
    assert_only(
        &k,
        &[("AA0", -b / (2.0 * R)), ("BA0", b / (2.0 * R)), ("CL0", b)],
    );
}

#[test]
fn scale_factor_errors() {
    // E233 (z sensor on the y axis): A1 = e2z3/2, A9 = e2z3/2, A12 = e2z3/2rho2.
    let s = 0.02;
    let k = Coefficients::from_error_terms(&one(2, 3, 3, s), Model::Exact);
    assert_only(
        &k,
        &[("AA1", s / 2.0), ("AA9", s / 2.0), ("AA12", s / (2.0 * R))],
    );
    // E322 (y sensor on the z axis): A1 += e3y2/2, A9 -= e3y2/2, A11 -= e3y2/2rho3.
    let k = Coefficients::from_error_terms(&one(3, 2, 2, s), Model::Exact);
    assert_only(
        &k,
        &[
            ("AA1", s / 2.0),
            ("AA9", -s / 2.0),
            ("AA11", -s / (2.0 * R)),
        ],
    );
    // E011 (x sensor at the origin): AL10 = e0x1, and through -Q0x the
    // angular channels: B10 = -e0x1/2rho3, C10 = +e0x1/2rho2 (Table A1-2).
    let k = Coefficients::from_error_terms(&one(0, 1, 1, s), Model::Exact);
    assert_only(
        &k,
        &[
            ("AL10", s),
            ("BA10", -s / (2.0 * R)),
            ("CA10", s / (2.0 * R)),
        ],
    );
    // E022, E033: BL11 and CL12 (Figure 2-2: BL11 = E022, CL12 = E033).
    let k = Coefficients::from_error_terms(&one(0, 2, 2, s), Model::Exact);
    assert_only(
        &k,
        &[
            ("BL11", s),
            ("AA11", s / (2.0 * R)),
            ("CA11", -s / (2.0 * R)),
        ],
    );
    let k = Coefficients::from_error_terms(&one(0, 3, 3, s), Model::Exact);
    assert_only(
        &k,
        &[
            ("CL12", s),
            ("AA12", -s / (2.0 * R)),
            ("BA12", s / (2.0 * R)),
        ],
    );
}

#[test]
fn cross_axis_errors() {
    let c = 0.05;
    // E231 (z sensor on y, sensitive to x): A3 = -e2z1/2, A7 = +e2z1/2,
    // A10 = e2z1/2rho2.
    let k = Coefficients::from_error_terms(&one(2, 3, 1, c), Model::Exact);
    assert_only(
        &k,
        &[("AA3", -c / 2.0), ("AA7", c / 2.0), ("AA10", c / (2.0 * R))],
    );
    // E321 (y sensor on z, sensitive to x): A2 = -e3y1/2, A8 = -e3y1/2,
    // A10 = -e3y1/2rho3.
    let k = Coefficients::from_error_terms(&one(3, 2, 1, c), Model::Exact);
    assert_only(
        &k,
        &[
            ("AA2", -c / 2.0),
            ("AA8", -c / 2.0),
            ("AA10", -c / (2.0 * R)),
        ],
    );
    // E131 (z sensor on x, sensitive to x): B5 = e1z1/2, B6 = e1z1/2, and
    // B10 = -e1z1/2rho1. This is the term of Tests 20-24.
    let k = Coefficients::from_error_terms(&one(1, 3, 1, c), Model::Exact);
    assert_only(
        &k,
        &[("BA5", c / 2.0), ("BA6", c / 2.0), ("BA10", -c / (2.0 * R))],
    );
    // E312 (x sensor on z, sensitive to y): wdot_x moves it by -wdot_x*rho,
    // so B1 = -e3x2/2 (Table A1-2 and Figure 2-2 print +); B9 = +e3x2/2;
    // B11 = e3x2/2rho3.
    let k = Coefficients::from_error_terms(&one(3, 1, 2, c), Model::Exact);
    assert_only(
        &k,
        &[("BA1", -c / 2.0), ("BA9", c / 2.0), ("BA11", c / (2.0 * R))],
    );
    // E012 (origin x sensor, sensitive to y): AL11 = e0x2 and through -Q0x
    // B11 -= e0x2/2rho3, C11 += e0x2/2rho2.
    let k = Coefficients::from_error_terms(&one(0, 1, 2, c), Model::Exact);
    assert_only(
        &k,
        &[
            ("AL11", c),
            ("BA11", -c / (2.0 * R)),
            ("CA11", c / (2.0 * R)),
        ],
    );
}

#[test]
fn location_errors() {
    let d = 0.1;
    // S232 (z sensor on y displaced along y): A1 = A9 = d2z2/2rho2.
    let k = Coefficients::from_error_terms(&one_s(2, 3, 2, d), Model::Exact);
    assert_only(&k, &[("AA1", d / (2.0 * R)), ("AA9", d / (2.0 * R))]);
    // S231 (z sensor on y displaced along x): (wdot x q)_z = -wdot_y*d, so
    // A2 = -d2z1/2rho2 (Table A1-2 and Figure 2-2 print +); A8 = +d2z1/2rho2.
    let k = Coefficients::from_error_terms(&one_s(2, 3, 1, d), Model::Exact);
    assert_only(&k, &[("AA2", -d / (2.0 * R)), ("AA8", d / (2.0 * R))]);
    // S033 (origin z sensor displaced along z): A4 = A5 = +d0z3/2rho2,
    // B4 = B5 = -d0z3/2rho1, C4 = C5 = -d0z3 (Table A3-2).
    let k = Coefficients::from_error_terms(&one_s(0, 3, 3, d), Model::Exact);
    let h = d / (2.0 * R);
    assert_only(
        &k,
        &[
            ("AA4", h),
            ("AA5", h),
            ("BA4", -h),
            ("BA5", -h),
            ("CL4", -d),
            ("CL5", -d),
        ],
    );
    // S012 (origin x sensor displaced along y): A3 = -d0x2, A7 = +d0x2,
    // A6 = 0 (Table A3-2), and through -Q0x: B3 = +d/2rho3 ... as kinematics.
    let k = Coefficients::from_error_terms(&one_s(0, 1, 2, d), Model::Exact);
    assert_relative_eq!(k.by_name("AL3").unwrap(), -d);
    assert_relative_eq!(k.by_name("AL7").unwrap(), d);
    assert_eq!(k.by_name("AL6").unwrap(), 0.0);
}

#[test]
fn location_times_sensitivity_products_in_linear_channels() {
    // Table A3-2 with S012 = d and E013 = c on the origin x sensor:
    // A1 = d0x2*e0x3, A3 = -d0x2, A7 = d0x2, A9 = d0x2*e0x3, A12 = e0x3.
    let (d, c) = (0.1, 0.03);
    let t = ErrorTerms::perfect(R).with_s(0, 1, 2, d).with_e(0, 1, 3, c);
    for m in MODELS {
        let k = Coefficients::from_error_terms(&t, m);
        assert_relative_eq!(k.by_name("AL1").unwrap(), d * c, max_relative = 1e-14);
        assert_relative_eq!(k.by_name("AL3").unwrap(), -d, max_relative = 1e-14);
        assert_relative_eq!(k.by_name("AL7").unwrap(), d, max_relative = 1e-14);
        assert_relative_eq!(k.by_name("AL9").unwrap(), d * c, max_relative = 1e-14);
        assert_relative_eq!(k.by_name("AL12").unwrap(), c, max_relative = 1e-14);
        assert_eq!(k.by_name("AL4").unwrap(), 0.0);
    }
    // The same product reaches the angular channels through -Q0x; Figure 2-2
    // drops it there, the exact model keeps it: B1 gets -d*c/2rho3.
    let exact = Coefficients::from_error_terms(&t, Model::Exact);
    let first = Coefficients::from_error_terms(&t, Model::FirstOrder);
    assert_relative_eq!(
        exact.by_name("BA1").unwrap() - first.by_name("BA1").unwrap(),
        -d * c / (2.0 * R),
        max_relative = 1e-12
    );
    // Products in BL (S023 = d, E022 = c): B1 = -d0y3 - d0y3*e0y2.
    let t = ErrorTerms::perfect(R).with_s(0, 2, 3, d).with_e(0, 2, 2, c);
    let k = Coefficients::from_error_terms(&t, Model::FirstOrder);
    assert_relative_eq!(k.by_name("BL1").unwrap(), -d - d * c, max_relative = 1e-14);
    assert_relative_eq!(k.by_name("BL9").unwrap(), d + d * c, max_relative = 1e-14);
    // Products in CL (S031 = d, E033 = c): C2 = -d0z1 - d0z1*e0z3, C8 = d + d*c.
    let t = ErrorTerms::perfect(R).with_s(0, 3, 1, d).with_e(0, 3, 3, c);
    let k = Coefficients::from_error_terms(&t, Model::FirstOrder);
    assert_relative_eq!(k.by_name("CL2").unwrap(), -d - d * c, max_relative = 1e-14);
    assert_relative_eq!(k.by_name("CL8").unwrap(), d + d * c, max_relative = 1e-14);
}

/// The laboratory equations with the exact coefficients reproduce the
/// simulated nine sensors for any motion and any error terms, equal or
/// unequal arms.
#[test]
fn exact_model_equals_rigid_body_kinematics() {
    let mut rng = Rng(0x9E3779B97F4A7C15);
    for arms in [[1.5, 1.5, 1.5], [1.2, 1.9, 2.4]] {
        for _ in 0..200 {
            let t = rng.error_terms(50.0, 0.05, 0.3, arms);
            let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(
                &t,
                Model::Exact,
            ));
            let (a0, wdot, w) = (rng.vec3(1e4), rng.vec3(2e4), rng.vec3(1e3));
            let expected = package_outputs(&t, &sensor_outputs(&t, a0, wdot, w));
            let x = Vec6::new(wdot.x, wdot.y, wdot.z, a0.x, a0.y, a0.z);
            let got = sys.measure(&x, &w);
            let scale = expected.amax();
            assert!(
                (got - expected).amax() <= 1e-12 * scale,
                "{got} vs {expected}"
            );
        }
    }
}

/// The first-order model misses only the location x sensitivity products:
/// its disagreement with kinematics falls as the square of the error size.
#[test]
fn first_order_model_error_is_second_order() {
    let mut rng = Rng(12345);
    let base = rng.error_terms(0.0, 1.0, 1.0, [1.5; 3]);
    let (a0, wdot, w) = (rng.vec3(1e3), rng.vec3(1e4), rng.vec3(300.0));
    let x = Vec6::new(wdot.x, wdot.y, wdot.z, a0.x, a0.y, a0.z);
    let mut prev = None;
    for lambda in [1e-2, 5e-3, 2.5e-3] {
        let mut t = base.clone();
        for row in t.rows.iter_mut() {
            for v in row.iter_mut() {
                *v *= lambda;
            }
        }
        let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(
            &t,
            Model::FirstOrder,
        ));
        let truth = package_outputs(&t, &sensor_outputs(&t, a0, wdot, w));
        let err = (sys.measure(&x, &w) - truth).amax();
        if let Some(p) = prev {
            let ratio: f64 = p / err;
            // Halving lambda quarters the error (second order).
            assert!((ratio - 4.0).abs() < 0.05, "ratio {ratio}");
        }
        prev = Some(err);
    }
}

/// Single error terms: the first-order and the exact model agree (no
/// product can form) and both equal kinematics.
#[test]
fn single_terms_agree_in_every_model() {
    for row in 0..9 {
        for col in 0..7 {
            let mut t = ErrorTerms::perfect(R);
            t.rows[row][col] = 0.07;
            let e = Coefficients::from_error_terms(&t, Model::Exact);
            let f = Coefficients::from_error_terms(&t, Model::FirstOrder);
            assert_eq!(e, f, "row {row} col {col}");
        }
    }
}

/// `Model::Report` is Figure 2-2 exactly as printed: all 78 formulas of the
/// report agree with our sensor-model code except the three slips, which
/// the report model reproduces.
#[test]
fn report_model_is_the_printed_figure_2_2() {
    let mut rng = Rng(777);
    for _ in 0..100 {
        let t = rng.error_terms(100.0, 0.05, 0.3, [1.5; 3]);
        let printed = figure_2_2(&t);
        let ours = Coefficients::from_error_terms(&t, Model::Report);
        for (c, (o, p)) in ours.rows.iter().zip(&printed).enumerate() {
            for (k, (&a, &b)) in o.iter().zip(p).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-13 * (1.0 + b.abs()),
                    "c{c} k{k}: {a} vs {b}"
                );
            }
        }
    }
}

/// The three slips of the printed Figure 2-2, each against kinematics.
#[test]
fn printed_figure_2_2_slips_contradict_kinematics() {
    let cases = [
        // (error terms, coefficient, its kinematic value)
        (one_s(2, 3, 1, 0.1), (0, 2), -0.1 / (2.0 * R)), // AA2 via S231
        (one(3, 1, 2, 0.05), (1, 1), -0.05 / 2.0),       // BA1 via E312
        (one(0, 2, 0, G), (2, 0), -G / (2.0 * R)),       // CA0 via E020
    ];
    for (t, (c, k), kinematic) in cases {
        let ours = Coefficients::from_error_terms(&t, Model::Exact).rows[c][k];
        let printed = figure_2_2(&t)[c][k];
        assert_relative_eq!(ours, kinematic, max_relative = 1e-14);
        assert!(
            (printed - kinematic).abs() > 1e-3 * kinematic.abs(),
            "{printed}"
        );
        // Kinematics decides: a unit angular acceleration about axis k (or
        // no motion for a bias) through the simulated sensors.
        let mut wdot = Vec3::zeros();
        if k > 0 {
            wdot[k - 1] = 1.0;
        }
        let q = package_outputs(&t, &sensor_outputs(&t, Vec3::zeros(), wdot, Vec3::zeros()));
        let nominal = if k > 0 && c == k - 1 { 1.0 } else { 0.0 };
        assert_relative_eq!(q[c] - nominal, kinematic, max_relative = 1e-12);
    }
}

#[test]
fn equal_arms_given_as_three_give_identical_results() {
    let mut rng = Rng(99);
    let mut t = rng.error_terms(10.0, 0.05, 0.3, [1.5; 3]);
    let a = Coefficients::from_error_terms(&t, Model::Exact);
    t.arms = nap_core::Arms([1.5, 1.5, 1.5]);
    assert_eq!(a, Coefficients::from_error_terms(&t, Model::Exact));
}

/// Every one of the 63 error terms alone, on equal and unequal arms: each
/// of the 78 coefficients it moves, by the amount and sign the simulated
/// sensors show, and no other (the first-order and exact models agree on a
/// single term, so this is Figure 2-2 repaired, term by term).
#[test]
fn each_error_term_alone_moves_exactly_the_coefficients_kinematics_says() {
    for arms in [[1.5; 3], [1.2, 1.9, 2.4]] {
        for row in 0..9 {
            for col in 0..7 {
                let mut t = ErrorTerms::perfect(1.5);
                t.arms = nap_core::Arms(arms);
                t.rows[row][col] = if col == 0 { 3.0 } else { 0.07 };
                let expected = kinematic_coefficients(&t);
                for m in [Model::Exact, Model::FirstOrder] {
                    let got = Coefficients::from_error_terms(&t, m);
                    for (c, (g, e)) in got.rows.iter().zip(&expected).enumerate() {
                        for (k, (g, e)) in g.iter().zip(e).enumerate() {
                            assert!(
                                (g - e).abs() <= 1e-14,
                                "row {row} col {col} {m:?}: {} = {g}, kinematics {e}",
                                Coefficients::name(nap_core::Channel::ALL[c], k)
                            );
                        }
                    }
                }
            }
        }
    }
}
