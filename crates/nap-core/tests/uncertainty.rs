//! Tolerances -> coefficient uncertainty (`nap_core::uncertainty`,
//! docs/UNCERTAINTY.md).
//!
//! * the Jacobian and Hessians against the independent rigid-body simulation
//!   of `common` (the model is quadratic in the error terms, so single-term
//!   and two-term packages give both exactly);
//! * first- and second-order covariances of coefficients that are linear in
//!   a few error terms against their analytic values, written out here;
//! * symmetry, positive semidefiniteness, and the first-order rank bound;
//! * the Monte Carlo against first and second order within its own sampling
//!   error, the bound derived below from the draws themselves;
//! * the sampler of coefficient sets against the covariance it samples.

// Index loops over the flat coefficient and error-term orders read as the
// formulas do.
#![allow(clippy::needless_range_loop)]

use crate::common::{kinematic_coefficients, Rng};
use nalgebra::DMatrix;
use nap_core::calib::Normal;
use nap_core::constants::G;
use nap_core::uncertainty::{
    coefficient_index, error_term_name, first_order, flatten, hessians, jacobian, monte_carlo,
    second_order, CoefficientCovariance, CoefficientSampler, SensorTolerance, Tolerances,
    COEFFICIENTS, ERROR_TERMS,
};
use nap_core::{Arms, Channel, Coefficients, ErrorTerms, Model, Sensor};

const UNEQUAL: Arms = Arms([1.2, 1.9, 2.4]);

/// Half-width of the acceptance band of a Monte Carlo comparison, in
/// standard errors. Each test below compares at most `COMPARISONS`
/// estimates (78 means and 78 * 79 / 2 covariance entries); with this width
/// the chance that any one of them falls outside by sampling alone is below
/// `FAMILY_ALPHA` ([`z_is_wide_enough`] checks it by the normal tail bound).
/// The draws are seeded, so a run is reproducible; the width makes a pass
/// meaningful for any seed.
const Z: f64 = 5.5;
const COMPARISONS: usize = COEFFICIENTS + COEFFICIENTS * (COEFFICIENTS + 1) / 2;
const FAMILY_ALPHA: f64 = 1e-3;

/// Monte Carlo draws in the comparisons: the standard error of a variance
/// is then about 1 % of it.
const DRAWS: usize = 20_000;

/// Relative rounding slack for comparisons of exact quantities computed in
/// two different orders.
const ROUNDING: f64 = 1e-12;

/// Distinct tolerances for every sensor and every kind, so that a sigma
/// landing on the wrong term shows.
fn distinct_tolerances(scale: f64) -> [SensorTolerance; 9] {
    std::array::from_fn(|s| {
        let f = 1.0 + 0.1 * s as f64;
        SensorTolerance {
            bias_g: scale * 1.0 * f,
            scale: scale * 0.05 * f,
            cross2: scale * 0.03 * f,
            cross3: scale * 0.02 * f,
            location: scale * 0.01 * f,
        }
    })
}

fn sensor(i: usize, j: usize) -> usize {
    Sensor::from_indices(i, j).unwrap().row()
}

#[test]
fn z_is_wide_enough() {
    // P(|Z| > z) <= 2 phi(z) / z (Mills' ratio), phi the normal density.
    let tail = 2.0 * (-Z * Z / 2.0).exp() / (Z * (2.0 * std::f64::consts::PI).sqrt());
    assert!(tail * COMPARISONS as f64 <= FAMILY_ALPHA, "{tail:e}");
}

#[test]
fn jacobian_is_the_single_term_kinematics() {
    // No coefficient holds the square of an error term (the only products
    // are a sensitivity times a location error of the same sensor), so the
    // package with term i alone at value h has coefficients exactly
    // h * J[:, i] at a perfect nominal, and f(x0 + h e_i) - f(x0) = h J(x0)[:, i]
    // at any nominal. Both sides are checked against the simulated sensors.
    let mut rng = Rng(7);
    for arms in [Arms::equal(1.5), UNEQUAL] {
        let mut perfect = ErrorTerms::perfect(1.0);
        perfect.arms = arms;
        let mut nominal = rng.error_terms(40.0, 0.05, 0.1, arms.0);
        nominal.arms = arms;
        for x0 in [&perfect, &nominal] {
            let j = jacobian(x0, Model::Exact);
            let base = kinematic_coefficients(x0);
            for i in 0..ERROR_TERMS {
                let h = if i % 7 == 0 { 100.0 } else { 0.01 };
                let mut t = x0.clone();
                t.rows[i / 7][i % 7] += h;
                let k = kinematic_coefficients(&t);
                for a in 0..COEFFICIENTS {
                    let (c, n) = (a / 13, a % 13);
                    let want = (k[c][n] - base[c][n]) / h;
                    let got = j[(a, i)];
                    assert!(
                        (got - want).abs() <= 1e-9 * (1.0 + want.abs()),
                        "d {} / d {}: {got} vs {want}",
                        nap_core::uncertainty::coefficient_name(a).unwrap(),
                        error_term_name(i).unwrap()
                    );
                }
            }
        }
    }
}

#[test]
fn hessians_are_the_two_term_kinematics() {
    // For a quadratic f, f(x+a+b) - f(x+a) - f(x+b) + f(x) = a^T H b exactly.
    // Every pair within one sensor, and pairs across sensors (which must
    // give zero), against the simulated sensors.
    let arms = UNEQUAL;
    let mut x0 = ErrorTerms::perfect(1.0);
    x0.arms = arms;
    let h = hessians(&x0, Model::Exact);
    let step = |i: usize| if i.is_multiple_of(7) { 100.0 } else { 0.01 };
    let with = |pairs: &[(usize, f64)]| {
        let mut t = x0.clone();
        for &(i, v) in pairs {
            t.rows[i / 7][i % 7] += v;
        }
        kinematic_coefficients(&t)
    };
    let f0 = with(&[]);
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for s in 0..9 {
        for a in 0..7 {
            for b in a + 1..7 {
                pairs.push((7 * s + a, 7 * s + b));
            }
        }
    }
    pairs.extend([(1, 11), (4, 62), (20, 41), (0, 7)]);
    let mut nonzero = 0;
    for (i, j) in pairs {
        let (hi, hj) = (step(i), step(j));
        let fij = with(&[(i, hi), (j, hj)]);
        let fi = with(&[(i, hi)]);
        let fj = with(&[(j, hj)]);
        for a in 0..COEFFICIENTS {
            let (c, n) = (a / 13, a % 13);
            let want = (fij[c][n] - fi[c][n] - fj[c][n] + f0[c][n]) / (hi * hj);
            let got = h[a][(i, j)];
            assert!(
                (got - want).abs() <= 1e-6 * (1.0 + want.abs()),
                "d2 {} / d {} d {}: {got} vs {want}",
                nap_core::uncertainty::coefficient_name(a).unwrap(),
                error_term_name(i).unwrap(),
                error_term_name(j).unwrap()
            );
            assert_eq!(h[a][(i, j)], h[a][(j, i)]);
            if got != 0.0 {
                nonzero += 1;
            }
        }
    }
    assert!(nonzero > 100, "the products are there: {nonzero}");
    // No squares: the diagonal of every Hessian is zero, and the first-order
    // model's angular rows have no Hessian at all.
    for ha in &h {
        assert!((0..ERROR_TERMS).all(|k| ha[(k, k)] == 0.0));
    }
    let hf = hessians(&x0, Model::FirstOrder);
    for a in 0..3 * 13 {
        assert!(hf[a].iter().all(|v| *v == 0.0));
    }
}

/// Variance of a flat coefficient and covariance of two, from `c`.
fn var(c: &CoefficientCovariance, a: usize) -> f64 {
    c.covariance()[(a, a)]
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= ROUNDING * a.abs().max(b.abs())
}

#[test]
fn first_order_of_coefficients_linear_in_few_terms_is_analytic() {
    let sens = distinct_tolerances(1.0);
    let tol = Tolerances::per_sensor(sens, UNEQUAL);
    let (r2, r3) = (UNEQUAL.of(2), UNEQUAL.of(3));
    let t = |i: usize, j: usize| sens[sensor(i, j)];
    for model in [Model::Exact, Model::FirstOrder, Model::Report] {
        let fo = first_order(&tol, model).unwrap();
        let ix = coefficient_index;
        // Table A3-2: AL0 = E010, AL10 = E011 (scale factor), AL11 = E012
        // (x sensor, sensitivity to y: cross2), AL12 = E013 (cross3);
        // BL10 = E021 (y sensor, sensitivity to x: its w axis, cross3).
        assert!(close(
            var(&fo, ix(Channel::AL, 0)),
            (t(0, 1).bias_g * G).powi(2)
        ));
        assert!(close(var(&fo, ix(Channel::AL, 10)), t(0, 1).scale.powi(2)));
        assert!(close(var(&fo, ix(Channel::AL, 11)), t(0, 1).cross2.powi(2)));
        assert!(close(var(&fo, ix(Channel::AL, 12)), t(0, 1).cross3.powi(2)));
        assert!(close(var(&fo, ix(Channel::BL, 10)), t(0, 2).cross3.powi(2)));
        // A1-17 / Table A1-2 A0 = (e2z0 - e0z0)/2rho2 - (e3y0 - e0y0)/2rho3.
        let b = |i, j| (t(i, j).bias_g * G).powi(2);
        let aa0 = (b(2, 3) + b(0, 3)) / (4.0 * r2 * r2) + (b(3, 2) + b(0, 2)) / (4.0 * r3 * r3);
        assert!(close(var(&fo, ix(Channel::AA, 0)), aa0));
        // AA0 and BL0 = E020 share e0y0, which enters AA0 with +1/2rho3.
        let c = fo.covariance()[(ix(Channel::AA, 0), ix(Channel::BL, 0))];
        assert!(close(c, b(0, 2) / (2.0 * r3)));
        // A10 = (e2z1 - e0z1)/2rho2 - (e3y1 - e0y1)/2rho3: the z sensors'
        // sensitivity to x is their v axis (cross2), the y sensors' their w
        // axis (cross3).
        let aa10 = (t(2, 3).cross2.powi(2) + t(0, 3).cross2.powi(2)) / (4.0 * r2 * r2)
            + (t(3, 2).cross3.powi(2) + t(0, 2).cross3.powi(2)) / (4.0 * r3 * r3);
        assert!(close(var(&fo, ix(Channel::AA, 10)), aa10));
        let c = fo.covariance()[(ix(Channel::AA, 10), ix(Channel::BL, 10))];
        assert!(close(c, t(0, 2).cross3.powi(2) / (2.0 * r3)));
        // A1 = (e2z3 + e3y2)/2 + (d2z2 - d0z2)/2rho2 + (d3y3 - d0y3)/2rho3.
        let d = |i, j| t(i, j).location.powi(2);
        let aa1 = (t(2, 3).scale.powi(2) + t(3, 2).scale.powi(2)) / 4.0
            + (d(2, 3) + d(0, 3)) / (4.0 * r2 * r2)
            + (d(3, 2) + d(0, 2)) / (4.0 * r3 * r3);
        assert!(close(var(&fo, ix(Channel::AA, 1)), aa1));
    }
}

#[test]
fn second_order_adds_the_location_times_sensitivity_products() {
    // AL1 is the wdot_x coefficient of the origin x sensor: `(d x (u + e))_x
    // = S012 E013 - S013 E012`. At a perfect nominal it has no first-order
    // part: first order says it is certain, the exact variance is
    // sigma_d^2 (sigma_e3^2 + sigma_e2^2). About a nominal E013 = 0.02,
    // E012 = -0.01 the first-order part is 0.02 S012 + 0.01 S013.
    let sens = distinct_tolerances(1.0);
    let o1 = sens[Sensor::O1.row()];
    let al1 = coefficient_index(Channel::AL, 1);
    let product = o1.location.powi(2) * (o1.cross2.powi(2) + o1.cross3.powi(2));
    let perfect = Tolerances::per_sensor(sens, UNEQUAL);
    assert_eq!(var(&first_order(&perfect, Model::Exact).unwrap(), al1), 0.0);
    let so = second_order(&perfect, Model::Exact).unwrap();
    assert!(close(var(&so, al1), product));
    assert_eq!(flatten(so.mean())[al1], 0.0);

    let mut nominal = ErrorTerms::perfect(1.0)
        .with_e(0, 1, 3, 0.02)
        .with_e(0, 1, 2, -0.01);
    nominal.arms = UNEQUAL;
    let about = Tolerances::per_sensor(sens, UNEQUAL).about(nominal);
    let linear = (0.02f64.powi(2) + 0.01f64.powi(2)) * o1.location.powi(2);
    assert!(close(
        var(&first_order(&about, Model::Exact).unwrap(), al1),
        linear
    ));
    let so = second_order(&about, Model::Exact).unwrap();
    assert!(close(var(&so, al1), linear + product));
    // The products of independent zero-mean errors have zero mean: the
    // exact mean is the nominal coefficient.
    let f0 = flatten(&Coefficients::from_error_terms(
        &about.nominal,
        Model::Exact,
    ));
    assert_eq!(flatten(so.mean()), f0);
}

/// Symmetric eigenvalues of a covariance.
fn eigenvalues(c: &CoefficientCovariance) -> Vec<f64> {
    c.covariance()
        .clone()
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .copied()
        .collect()
}

#[test]
fn covariances_are_symmetric_and_positive_semidefinite() {
    let mut nominal = Rng(3).error_terms(40.0, 0.05, 0.1, UNEQUAL.0);
    nominal.arms = UNEQUAL;
    let tol = Tolerances::per_sensor(distinct_tolerances(1.0), UNEQUAL).about(nominal);
    let fo = first_order(&tol, Model::Exact).unwrap();
    let so = second_order(&tol, Model::Exact).unwrap();
    let mc = monte_carlo(&tol, Model::Exact, 500, 1).unwrap().estimate;
    for (what, c) in [("first", &fo), ("second", &so), ("monte carlo", &mc)] {
        let m = c.covariance();
        assert_eq!(m, &m.transpose(), "{what}");
        let ev = eigenvalues(c);
        let largest = ev.iter().fold(0.0f64, |a, &b| a.max(b));
        let smallest = ev.iter().fold(0.0f64, |a, &b| a.min(b));
        assert!(
            smallest >= -1e-12 * largest,
            "{what}: {smallest:e} {largest:e}"
        );
        assert!(CoefficientSampler::new(c).is_ok());
    }
    // J S J^T has rank at most 63: at least 15 eigenvalues are zero (to
    // rounding), while the second order's product terms lift them.
    let zeros = |c: &CoefficientCovariance| {
        let ev = eigenvalues(c);
        let largest = ev.iter().fold(0.0f64, |a, &b| a.max(b));
        ev.iter().filter(|v| v.abs() <= 1e-13 * largest).count()
    };
    assert!(zeros(&fo) >= COEFFICIENTS - ERROR_TERMS, "{}", zeros(&fo));
}

/// The coefficients of `draws` packages drawn from `tol` with `seed`, in
/// flat order: the same stream as `monte_carlo` (one `Tolerances::draw` per
/// package from one generator), kept so that the tests compute their own
/// statistics.
fn draws(tol: &Tolerances, model: Model, n: usize, seed: u64) -> Vec<[f64; COEFFICIENTS]> {
    let mut rng = Normal::new(seed);
    (0..n)
        .map(|_| flatten(&Coefficients::from_error_terms(&tol.draw(&mut rng), model)))
        .collect()
}

/// Two-pass sample statistics of the draws: means, covariances, and the
/// standard error of each covariance entry, `sqrt((m22_ij - s_ij^2) / N)`
/// with `m22_ij` the sample mean of `(x_i - m_i)^2 (x_j - m_j)^2`: the
/// large-sample variance of a sample covariance, whatever the distribution.
struct Sample {
    mean: Vec<f64>,
    cov: DMatrix<f64>,
    se_cov: DMatrix<f64>,
}

fn sample(x: &[[f64; COEFFICIENTS]]) -> Sample {
    let n = x.len() as f64;
    let mean: Vec<f64> = (0..COEFFICIENTS)
        .map(|i| x.iter().map(|d| d[i]).sum::<f64>() / n)
        .collect();
    let mut cov = DMatrix::<f64>::zeros(COEFFICIENTS, COEFFICIENTS);
    let mut m22 = DMatrix::<f64>::zeros(COEFFICIENTS, COEFFICIENTS);
    for d in x {
        let c: Vec<f64> = (0..COEFFICIENTS).map(|i| d[i] - mean[i]).collect();
        for i in 0..COEFFICIENTS {
            for j in i..COEFFICIENTS {
                cov[(i, j)] += c[i] * c[j];
                m22[(i, j)] += (c[i] * c[j]).powi(2);
            }
        }
    }
    let mut se_cov = DMatrix::zeros(COEFFICIENTS, COEFFICIENTS);
    for i in 0..COEFFICIENTS {
        for j in i..COEFFICIENTS {
            let s = cov[(i, j)] / (n - 1.0);
            let v = (m22[(i, j)] / n - s * s).max(0.0) / n;
            for (a, b) in [(i, j), (j, i)] {
                cov[(a, b)] = s;
                se_cov[(a, b)] = v.sqrt();
            }
        }
    }
    Sample { mean, cov, se_cov }
}

/// Asserts every mean and covariance entry of the sample within `Z`
/// standard errors of `want`, allowing a known deterministic gap `gap(i, j)`
/// on covariance entries (zero when `want` is exact).
fn assert_agrees(
    what: &str,
    s: &Sample,
    want: &CoefficientCovariance,
    gap: impl Fn(usize, usize) -> f64,
) {
    let m = flatten(want.mean());
    let name = |i| nap_core::uncertainty::coefficient_name(i).unwrap();
    for i in 0..COEFFICIENTS {
        let se = s.cov[(i, i)].sqrt() / (DRAWS as f64).sqrt();
        assert!(
            (s.mean[i] - m[i]).abs() <= Z * se,
            "{what}: mean of {}: {} vs {} (se {se:e})",
            name(i),
            s.mean[i],
            m[i]
        );
        for j in i..COEFFICIENTS {
            let (got, exp) = (s.cov[(i, j)], want.covariance()[(i, j)]);
            let bound = Z * s.se_cov[(i, j)] + gap(i, j);
            assert!(
                (got - exp).abs() <= bound,
                "{what}: cov({}, {}): {got:e} vs {exp:e}, bound {bound:e}",
                name(i),
                name(j)
            );
        }
    }
}

#[test]
fn monte_carlo_agrees_with_second_order_within_its_sampling_error() {
    // Tolerances five times the report's, about a random nominal, on
    // unequal arms: large enough that the product terms show (AL1 below).
    let mut nominal = Rng(11).error_terms(40.0, 0.05, 0.1, UNEQUAL.0);
    nominal.arms = UNEQUAL;
    let tol = Tolerances::per_sensor(distinct_tolerances(5.0), UNEQUAL).about(nominal);
    let so = second_order(&tol, Model::Exact).unwrap();
    let x = draws(&tol, Model::Exact, DRAWS, 42);
    let s = sample(&x);
    assert_agrees("second order", &s, &so, |_, _| 0.0);

    // The library's own Monte Carlo is the same stream: its (one-pass,
    // shifted) sums give the test's two-pass statistics to rounding.
    let mc = monte_carlo(&tol, Model::Exact, DRAWS, 42).unwrap();
    for i in 0..COEFFICIENTS {
        let sd = s.cov[(i, i)].sqrt();
        assert!((flatten(mc.estimate.mean())[i] - s.mean[i]).abs() <= 1e-9 * sd);
        for j in 0..COEFFICIENTS {
            let scale = (s.cov[(i, i)] * s.cov[(j, j)]).sqrt();
            assert!((mc.estimate.covariance()[(i, j)] - s.cov[(i, j)]).abs() <= 1e-9 * scale);
        }
        // Its stated standard errors are those of the sample: s / sqrt(N)
        // for the mean, and for the sd the delta-method value from the
        // sample's fourth moment (cross-checked against se_cov of the
        // variance: se(s) = se(s^2) / 2s).
        assert!(close(mc.se_mean[i], sd / (DRAWS as f64).sqrt()) || sd == 0.0);
        let se_sd = s.se_cov[(i, i)] / (2.0 * sd);
        assert!((mc.se_sd[i] - se_sd).abs() <= 1e-3 * se_sd, "{i}");
    }

    // First order misses the products, and the same test rejects it: AL1
    // (a pure product at a perfect nominal; here with a small linear part
    // from the nominal) falls outside the band.
    let fo = first_order(&tol, Model::Exact).unwrap();
    let al1 = coefficient_index(Channel::AL, 1);
    assert!((s.cov[(al1, al1)] - var(&fo, al1)).abs() > Z * s.se_cov[(al1, al1)]);
}

#[test]
fn monte_carlo_agrees_with_first_order_at_the_report_inputs() {
    // Appendix A's tolerances on a perfect package, r = 4 in. First order
    // leaves out only the products `e * d` of the same sensor. Each
    // coefficient slot of a sensor holds exactly two such products with
    // coefficient +-1 (`(d x e)_k`; `e_a d_a - e . d`; `e_a d_b + e_b d_a`),
    // independent of each other and of every linear term, so the variance
    // first order leaves out is at most 2 sigma_e^2 sigma_d^2 per sensor
    // times the square of its weight in the channel: 1 in a linear channel,
    // 1/(2r) for each of the four sensors of an angular one. Covariances
    // are bounded by Cauchy-Schwarz.
    let r = 4.0;
    let t = SensorTolerance::APPENDIX_A;
    let tol = Tolerances::uniform(t, Arms::equal(r));
    let e = t.scale.max(t.cross2).max(t.cross3);
    let per_sensor = 2.0 * e * e * t.location * t.location;
    let bound = |a: usize| {
        if a < 3 * 13 {
            4.0 * per_sensor / (4.0 * r * r)
        } else {
            per_sensor
        }
    };
    let fo = first_order(&tol, Model::Exact).unwrap();
    let s = sample(&draws(&tol, Model::Exact, DRAWS, 5));
    assert_agrees("first order", &s, &fo, |i, j| (bound(i) * bound(j)).sqrt());
}

#[test]
fn monte_carlo_is_seeded() {
    let tol = Tolerances::uniform(SensorTolerance::APPENDIX_A, Arms::equal(4.0));
    let a = monte_carlo(&tol, Model::Exact, 50, 9).unwrap();
    let b = monte_carlo(&tol, Model::Exact, 50, 9).unwrap();
    let c = monte_carlo(&tol, Model::Exact, 50, 10).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.estimate, c.estimate);
    assert_eq!((a.draws, a.seed), (50, 9));
}

#[test]
fn sampler_reproduces_the_covariance_it_samples() {
    // The first-order covariance at the report inputs: semidefinite (rank
    // 63 of 78; AL1, AL4, ... have no spread at all) and scaled from
    // 386 in/s^2 (AL0) down to 0.0075 (AA10).
    let tol = Tolerances::uniform(SensorTolerance::APPENDIX_A, Arms::equal(4.0));
    let fo = first_order(&tol, Model::Exact).unwrap();
    let sampler = CoefficientSampler::new(&fo).unwrap();
    let mut rng = Normal::new(77);
    let x: Vec<[f64; COEFFICIENTS]> = (0..DRAWS)
        .map(|_| flatten(&sampler.draw(&mut rng)))
        .collect();
    let al1 = coefficient_index(Channel::AL, 1);
    assert_eq!(var(&fo, al1), 0.0);
    assert!(x.iter().all(|d| d[al1] == 0.0), "no spread, drawn exactly");
    // The draws are exactly normal: a sample covariance then has variance
    // (c_ii c_jj + c_ij^2) / (N - 1) (Anderson 2003, Section 3.3), and the
    // empirical se of `sample` estimates the same.
    let s = sample(&x);
    assert_agrees("sampler", &s, &fo, |_, _| 0.0);
    let n = DRAWS as f64;
    for i in 0..COEFFICIENTS {
        let normal_se = ((var(&fo, i) * var(&fo, i) * 2.0) / (n - 1.0)).sqrt();
        if normal_se > 0.0 {
            let ratio = s.se_cov[(i, i)] / normal_se;
            assert!((0.9..1.1).contains(&ratio), "{i}: {ratio}");
        }
    }
    // Seeded.
    let mut again = Normal::new(77);
    assert_eq!(flatten(&sampler.draw(&mut again)), x[0]);
}
