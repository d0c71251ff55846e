//! Appendix A, Section 3 (report lines 1157-1296): the 13 coefficients
//! `A0..A12` of the uncorrected angular-acceleration estimate (A-32,
//! A-35..A-47), the standard deviations the report derives for them
//! (A-48..A-60) and its numbers at the example tolerances (A-61..A-76).
//!
//! What `A0..A12` are: A-32 writes the package's uncorrected estimate of
//! `wdot_x`, the combination A1-17 of the nine sensor outputs, as
//! `wdot_x + A0 + A1 wdot_x + A2 wdot_y + A3 wdot_z + A4 wx^2 + A5 wy^2 +
//! A6 wz^2 + A7 wx wy + A8 wx wz + A9 wy wz + A10 Rx + A11 Ry + A12 Rz`.
//! That is term for term the first row of the laboratory equations: `A_k`
//! is the system coefficient `AA_k` (with the identity taken out of AA1).
//! `A0` is in rad/s^2; `A1..A9` are dimensionless (rad/s^2 per rad/s^2 or
//! per (rad/s)^2), the report's "% of signal"; `A10..A12` multiply a linear
//! acceleration in in/s^2, so they are in rad/s^2 per in/s^2 = 1/in, and
//! their "%" is per inch.
//!
//! The tests:
//!
//! * the printed formulas A-35..A-47 (verbatim below), parsed and evaluated
//!   term by term against the simulated sensors of `common` (the uncorrected
//!   estimate of a rigid body carrying nine sensors of model A1-23..A1-25,
//!   each error term alone): they disagree in exactly the places listed in
//!   [`SLIPS`], and with those repaired they agree everywhere;
//! * the same through a general motion: the uncorrected estimate minus the
//!   repaired first-order formulas is second order in the errors (ratio 4
//!   per halving), minus the printed ones first order (ratio 2);
//! * the standard deviations: ours (first order, second order, Monte Carlo)
//!   at the report's inputs, the printed A-48..A-60 evaluated as printed,
//!   and the printed values A-64..A-76; which agree and which do not is
//!   asserted, and the table of docs/VERIFICATION-APPENDIX-A.md is
//!   regenerated and compared (`NAP_BLESS=1` rewrites it).

use crate::common::{kinematic_coefficients, sensor_outputs, Rng};
use nap_core::constants::G;
use nap_core::nine::Nine;
use nap_core::uncertainty::{
    error_term_name, first_order, monte_carlo, second_order, SensorTolerance, Tolerances,
    ERROR_TERMS,
};
use nap_core::{omega_products, Arms, ErrorTerms, Model, Sensor, Vec3};

/// The report's arm for the example: "assuming r = 4"".
const R: f64 = 4.0;

/// The report's tolerances (A-61..A-63 and the sentence after them).
const SIGMA_E0_G: f64 = 1.0;
const SIGMA_E1: f64 = 0.05;
const SIGMA_E23: f64 = 0.03;
const SIGMA_DELTA: f64 = 0.01;

/// A-35..A-47 as the report's text gives them (lines 1181-1212), the
/// `\tag`/`\quad` equation numbers dropped.
const PRINTED: [&str; 13] = [
    r"\frac{\epsilon_{2z0} - \epsilon_{0z0} - \epsilon_{3y0} + \epsilon_{0y0}}{2r}",
    r"\frac{\epsilon_{2z3} + \epsilon_{3yz}}{2} + \frac{\delta_{2zy} - \delta_{0zy} + \delta_{3yz} - \delta_{0yz}}{2r}",
    r"\frac{\epsilon_{3y1}}{2} + \frac{\delta_{2zx} - \delta_{0zx}}{2r}",
    r"\frac{-\epsilon_{2z1}}{2} - \frac{\delta_{3yx} - \delta_{0yx}}{2r}",
    r"\frac{-(\epsilon_{2z2} - \epsilon_{3z3})}{2} + \frac{(\delta_{3yy} - \delta_{0yy} + \delta_{0zz} - \delta_{2zz})}{2r}",
    r"\frac{\epsilon_{3y3}}{2} + \frac{\delta_{0zz} - \delta_{2zz}}{2r}",
    r"\frac{-\epsilon_{3y3}}{2} + \frac{\delta_{3yy} - \delta_{0yy}}{2r}",
    r"\frac{\epsilon_{2z1}}{2} + \frac{\delta_{0yx} - \delta_{3yx}}{2r}",
    r"\frac{-\epsilon_{3y1}}{2} + \frac{\delta_{2zx} - \delta_{0zx}}{2r}",
    r"\frac{\epsilon_{2z3} - \epsilon_{3yz}}{2} + \frac{(\delta_{2zy} - \delta_{0zy} - \delta_{3yz} + \delta_{0yz})}{2r}",
    r"\frac{\epsilon_{2y1} - \epsilon_{3y1}}{2r}",
    r"\frac{\epsilon_{2z2} - \epsilon_{0z2} - \epsilon_{3y2} - \epsilon_{0y2}}{2r}",
    r"\frac{\epsilon_{2z3} - \epsilon_{0z3} - \epsilon_{3y3} + \epsilon_{0y3}}{2r}",
];

/// The slips of A-35..A-47: (coefficient, equation, printed text, repaired
/// text). Notation: `epsilon_{ijk}` is the sensor at location i measuring
/// along j, sensitive to axis k (0 bias); `delta_{ijk}` its location error
/// along k; the third index is written as a digit or a letter.
const SLIPS: [(usize, &str, &str, &str); 7] = [
    // The scale factor of the y sensor at location 3 is epsilon_3yy; the
    // printed epsilon_3yz is its sensitivity to z.
    (1, "A-36", r"+ \epsilon_{3yz}", r"+ \epsilon_{3yy}"),
    // The y sensor on z sees a_x = r wdot_y and enters with -1/2r; the z
    // sensor on y displaced along x sees (wdot x d)_z = -wdot_y d_x.
    (
        2,
        "A-37",
        r"\frac{\epsilon_{3y1}}{2} + \frac{\delta_{2zx}",
        r"\frac{-\epsilon_{3y1}}{2} - \frac{\delta_{2zx}",
    ),
    // No z sensor at location 3: the term is the y sensor's sensitivity to z.
    (4, "A-39", r"\epsilon_{3z3}", r"\epsilon_{3y3}"),
    // wz^2 reaches the z sensor on y through its sensitivity to a_y = -r wz^2.
    (
        6,
        "A-41",
        r"\frac{-\epsilon_{3y3}}{2}",
        r"\frac{-\epsilon_{2z2}}{2}",
    ),
    (9, "A-44", r"- \epsilon_{3yz}", r"- \epsilon_{3yy}"),
    // No y sensor at location 2 (it is the z sensor), and the two origin
    // twins of the pairs are missing.
    (
        10,
        "A-45",
        r"\epsilon_{2y1} - \epsilon_{3y1}",
        r"\epsilon_{2z1} - \epsilon_{0z1} - \epsilon_{3y1} + \epsilon_{0y1}",
    ),
    // The origin y sensor enters the second pair with +1/2r (as in A0, A12).
    (11, "A-46", r"- \epsilon_{0y2}", r"+ \epsilon_{0y2}"),
];

/// A linear formula: its coefficient on every error term (flat order, the
/// error file read row by row) and the symbols naming a sensor the 3-2-2-2
/// layout does not have.
#[derive(Debug, Clone, PartialEq)]
struct Linear {
    grad: [f64; ERROR_TERMS],
    constant: f64,
    phantoms: Vec<String>,
}

impl Linear {
    fn constant(c: f64) -> Linear {
        Linear {
            grad: [0.0; ERROR_TERMS],
            constant: c,
            phantoms: Vec::new(),
        }
    }
    fn is_constant(&self) -> bool {
        self.grad.iter().all(|g| *g == 0.0)
    }
    fn scaled(mut self, f: f64) -> Linear {
        self.grad.iter_mut().for_each(|g| *g *= f);
        self.constant *= f;
        self
    }
    fn plus(mut self, o: Linear, sign: f64) -> Linear {
        for (a, b) in self.grad.iter_mut().zip(o.grad) {
            *a += sign * b;
        }
        self.constant += sign * o.constant;
        self.phantoms.extend(o.phantoms);
        self
    }
}

/// A small evaluator of the printed formulas: signed sums of products of
/// `\frac{..}{..}`, `(..)`, numbers, `r`, `\epsilon_{..}` and `\delta_{..}`.
/// Every formula is linear in the error terms; a product of two of them is
/// refused.
struct Eval<'a> {
    s: &'a [u8],
    pos: usize,
    r: f64,
}

impl Eval<'_> {
    fn peek(&mut self) -> Option<u8> {
        while self.s.get(self.pos) == Some(&b' ') {
            self.pos += 1;
        }
        self.s.get(self.pos).copied()
    }
    fn eat(&mut self, t: &str) -> bool {
        self.peek();
        let ok = self.s[self.pos..].starts_with(t.as_bytes());
        if ok {
            self.pos += t.len();
        }
        ok
    }
    fn expect(&mut self, t: &str) {
        assert!(self.eat(t), "expected {t:?} at {}", self.pos);
    }
    fn expr(&mut self) -> Linear {
        let mut sign = if self.eat("-") {
            -1.0
        } else {
            self.eat("+");
            1.0
        };
        let mut v = Linear::constant(0.0);
        loop {
            v = v.plus(self.term(), sign);
            sign = match self.peek() {
                Some(b'+') => 1.0,
                Some(b'-') => -1.0,
                _ => return v,
            };
            self.pos += 1;
        }
    }
    fn term(&mut self) -> Linear {
        let mut v = self.factor();
        while matches!(self.peek(), Some(b'\\' | b'(' | b'r' | b'0'..=b'9')) {
            let f = self.factor();
            v = match (v.is_constant(), f.is_constant()) {
                (true, _) => f.scaled(v.constant),
                (_, true) => v.scaled(f.constant),
                _ => panic!("a product of two error terms"),
            };
        }
        v
    }
    /// Axis of an index character: a digit `0..3` or a letter `x y z`.
    fn axis(c: u8) -> usize {
        match c {
            b'0'..=b'3' => (c - b'0') as usize,
            b'x' => 1,
            b'y' => 2,
            b'z' => 3,
            _ => panic!("index {}", c as char),
        }
    }
    fn symbol(&mut self, delta: bool) -> Linear {
        self.expect("_{");
        let b = &self.s[self.pos..self.pos + 3];
        self.pos += 3;
        self.expect("}");
        let (i, j, k) = ((b[0] - b'0') as usize, Self::axis(b[1]), Self::axis(b[2]));
        let mut v = Linear::constant(0.0);
        match Sensor::from_indices(i, j) {
            Some(s) => v.grad[7 * s.row() + if delta { 3 + k } else { k }] = 1.0,
            None => v.phantoms.push(String::from_utf8(b.to_vec()).unwrap()),
        }
        v
    }
    fn factor(&mut self) -> Linear {
        if self.eat(r"\frac{") {
            let n = self.expr();
            self.expect("}{");
            let d = self.expr();
            self.expect("}");
            assert!(d.is_constant(), "a constant denominator");
            return n.scaled(1.0 / d.constant);
        }
        if self.eat("(") {
            let v = self.expr();
            self.expect(")");
            return v;
        }
        if self.eat(r"\epsilon") {
            return self.symbol(false);
        }
        if self.eat(r"\delta") {
            return self.symbol(true);
        }
        if self.eat("r") {
            return Linear::constant(self.r);
        }
        let start = self.pos;
        while self.pos < self.s.len() && self.s[self.pos].is_ascii_digit() {
            self.pos += 1;
        }
        assert!(self.pos > start, "unexpected text at {start}");
        let n = std::str::from_utf8(&self.s[start..self.pos]).unwrap();
        Linear::constant(n.parse().unwrap())
    }
}

fn parse(text: &str, r: f64) -> Linear {
    let mut e = Eval {
        s: text.as_bytes(),
        pos: 0,
        r,
    };
    let v = e.expr();
    assert_eq!(e.peek(), None, "trailing text in {text}");
    v
}

/// The 13 formulas, printed or repaired.
fn formulas(repaired: bool, r: f64) -> Vec<Linear> {
    (0..13)
        .map(|k| {
            let mut t = PRINTED[k].to_string();
            if repaired {
                for (_, eq, printed, fixed) in SLIPS.iter().filter(|s| s.0 == k) {
                    assert_eq!(t.matches(printed).count(), 1, "{eq}: {printed}");
                    t = t.replace(printed, fixed);
                }
            }
            parse(&t, r)
        })
        .collect()
}

/// `d A_k / d term_i` from the simulated sensors: the package with term i
/// alone at `h` (the coefficients are linear in a single term: the only
/// products are of two different terms).
fn kinematic_gradients(r: f64) -> Vec<[f64; ERROR_TERMS]> {
    let mut g = vec![[0.0; ERROR_TERMS]; 13];
    for i in 0..ERROR_TERMS {
        let h = if i % 7 == 0 { 100.0 } else { 0.01 };
        let mut t = ErrorTerms::perfect(r);
        t.rows[i / 7][i % 7] = h;
        let k = kinematic_coefficients(&t);
        for (a, row) in g.iter_mut().enumerate() {
            row[i] = k[0][a] / h;
        }
    }
    g
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

/// Every (coefficient, error term, printed, kinematic) where they differ.
fn mismatches(f: &[Linear], g: &[[f64; ERROR_TERMS]]) -> Vec<(usize, String, f64, f64)> {
    let mut out = Vec::new();
    for (k, (fk, gk)) in f.iter().zip(g).enumerate() {
        for (i, (a, b)) in fk.grad.iter().zip(gk).enumerate() {
            if !same(*a, *b) {
                out.push((k, error_term_name(i).unwrap(), *a, *b));
            }
        }
    }
    out
}

#[test]
fn printed_a35_to_a47_against_the_simulated_sensors() {
    let r = R;
    let g = kinematic_gradients(r);
    let printed = formulas(false, r);
    let h = 0.5;
    let hr = 1.0 / (2.0 * r);
    // Each slip, term by term: (A_k, term, printed, kinematics). E<i><j><k>
    // with j the direction as a digit (1 x, 2 y, 3 z).
    let want: Vec<(usize, String, f64, f64)> = [
        (1, "E322", 0.0, h), // A-36: epsilon_3yy missing ...
        (1, "E323", h, 0.0), // ... epsilon_3yz in its place
        (2, "E321", h, -h),  // A-37: both signs
        (2, "S031", -hr, hr),
        (2, "S231", hr, -hr),
        (4, "E323", 0.0, h),  // A-39: epsilon_3z3 names no sensor
        (6, "E232", 0.0, -h), // A-41: epsilon_2z2 missing ...
        (6, "E323", -h, 0.0), // ... epsilon_3y3 in its place
        (9, "E322", 0.0, -h), // A-44: as A-36
        (9, "E323", -h, 0.0),
        (10, "E021", 0.0, hr), // A-45: the origin twins missing ...
        (10, "E031", 0.0, -hr),
        (10, "E231", 0.0, hr), // ... and epsilon_2y1 names no sensor
        (11, "E022", -hr, hr), // A-46: the sign of epsilon_0y2
    ]
    .into_iter()
    .map(|(k, n, p, q)| (k, n.to_string(), p, q))
    .collect();
    let mut got = mismatches(&printed, &g);
    got.sort_by(|a, b| (a.0, &a.1).cmp(&(b.0, &b.1)));
    assert_eq!(got.len(), want.len(), "{got:?}");
    for (a, b) in got.iter().zip(&want) {
        assert!(
            a.0 == b.0 && a.1 == b.1 && same(a.2, b.2) && same(a.3, b.3),
            "{a:?} vs {b:?}"
        );
    }
    let phantoms: Vec<(usize, Vec<String>)> = printed
        .iter()
        .enumerate()
        .filter(|(_, f)| !f.phantoms.is_empty())
        .map(|(k, f)| (k, f.phantoms.clone()))
        .collect();
    assert_eq!(
        phantoms,
        vec![(4, vec!["3z3".to_string()]), (10, vec!["2y1".to_string()])]
    );

    // Repaired, every term of every coefficient is the kinematics, at the
    // report's arm and at the ENDEVCO mount's.
    for r in [R, 1.5] {
        let fixed = formulas(true, r);
        assert!(mismatches(&fixed, &kinematic_gradients(r)).is_empty());
        assert!(fixed
            .iter()
            .all(|f| f.phantoms.is_empty() && f.constant == 0.0));
    }
}

/// The 13 regressors of A-32 for a motion.
fn regressors(wdot: Vec3, w: Vec3, a0: Vec3) -> [f64; 13] {
    let p = omega_products(&w);
    [
        1.0, wdot.x, wdot.y, wdot.z, p[0], p[1], p[2], p[3], p[4], p[5], a0.x, a0.y, a0.z,
    ]
}

#[test]
fn uncorrected_estimate_of_a_rigid_body_against_the_printed_formulas() {
    // A general motion (every regressor non-zero) and every error term
    // non-zero, at two error sizes. The package's uncorrected wdot_x (nine
    // simulated sensors combined by nap_core::nine, A1-17) less
    // wdot_x + sum A_k regressor_k: with the repaired A-35..A-47 only the
    // neglected delta*epsilon products remain, so halving the errors quarters
    // it; with the printed ones the slips leave a first-order part, halved.
    let mut rng = Rng(2024);
    let (wdot, w, a0) = (rng.vec3(5000.0), rng.vec3(60.0), rng.vec3(50.0 * G));
    let base = rng.error_terms(1.0, 1.0, 1.0, [R; 3]);
    let reg = regressors(wdot, w, a0);
    let nine = Nine::new(Arms::equal(R)).unwrap();
    let residual = |f: &[Linear], size: f64| {
        let mut t = base.clone();
        // Biases of `size` g, sensitivities of `size` %, locations of `size`
        // hundredths of an inch: the report's example at size 1.
        for row in t.rows.iter_mut() {
            row[0] *= size * G;
            row[1..4].iter_mut().for_each(|v| *v *= size * 0.01);
            row[4..7].iter_mut().for_each(|v| *v *= size * 0.01);
        }
        let x: Vec<f64> = t.rows.iter().flatten().copied().collect();
        let estimate = nine.combine(&sensor_outputs(&t, a0, wdot, w))[0];
        let predicted: f64 = wdot.x
            + f.iter()
                .zip(reg)
                .map(|(a, r)| a.grad.iter().zip(&x).map(|(g, v)| g * v).sum::<f64>() * r)
                .sum::<f64>();
        (estimate - predicted).abs()
    };
    let (fixed, printed) = (formulas(true, R), formulas(false, R));
    let ratio_fixed = residual(&fixed, 0.2) / residual(&fixed, 0.1);
    let ratio_printed = residual(&printed, 0.2) / residual(&printed, 0.1);
    assert!((ratio_fixed - 4.0).abs() < 1e-6, "{ratio_fixed}");
    assert!((ratio_printed - 2.0).abs() < 0.05, "{ratio_printed}");
    // And the printed slips are not small: at the report's sizes they are
    // tens of times the second-order remainder.
    assert!(residual(&printed, 1.0) > 10.0 * residual(&fixed, 1.0));
}

/// A-48..A-60 exactly as printed, evaluated with the sigmas they name.
fn printed_sigma_formulas() -> [f64; 13] {
    let (e0, e1, e2, e3, d, r) = (
        SIGMA_E0_G * G,
        SIGMA_E1,
        SIGMA_E23,
        SIGMA_E23,
        SIGMA_DELTA,
        R,
    );
    let s2 = std::f64::consts::SQRT_2;
    let a0 = e0 / r; // A-48
    let a1 = (e1 * e1 / 2.0 + d * d / (r * r)).sqrt(); // A-49
    let a2 = (e1 * e1 / 4.0 + d * d / ((s2 * r) * (s2 * r))).sqrt(); // A-50
    let a3 = a2; // A-51
    let a4 = (e2 * e2 / (s2 * s2) + d * d / (r * r)).sqrt(); // A-52
    let a5 = (e3 * e3 / 4.0 + d * d / ((s2 * r) * (s2 * r))).sqrt(); // A-53
    let a6 = a5; // A-54
    let a7 = a3; // A-55
    let a8 = a5; // A-56
    let a9 = a4; // A-57
    let a10 = e1 / (s2 * r); // A-58
    let a11 = e2 / r; // A-59
    let a12 = e3 / r; // A-60
    [a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12]
}

/// A-64..A-76: rad/s^2 for A0, per cent for the others.
const PRINTED_VALUES: [f64; 13] = [
    96.5, 3.54, 1.51, 1.51, 2.14, 1.51, 1.51, 1.51, 1.51, 3.54, 0.53, 1.03, 1.03,
];

/// A value in the report's unit: rad/s^2 for A0, per cent (per inch for
/// A10..A12) for the others.
fn in_report_units(k: usize, v: f64) -> f64 {
    if k == 0 {
        v
    } else {
        100.0 * v
    }
}

/// True when `v` rounds to the printed value at the printed precision.
fn rounds_to(v: f64, printed: f64) -> bool {
    let digits = if printed >= 10.0 { 1 } else { 2 };
    let f = 10f64.powi(digits);
    (v * f).round() / f == printed
}

fn tolerances() -> Tolerances {
    Tolerances::uniform(
        SensorTolerance::new(SIGMA_E0_G, SIGMA_E1, SIGMA_E23, SIGMA_DELTA),
        Arms::equal(R),
    )
}

/// The standard deviation a linear formula gives for independent terms.
fn propagated(f: &Linear, sigma: &[f64]) -> f64 {
    f.grad
        .iter()
        .zip(sigma)
        .map(|(g, s)| (g * s).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Monte Carlo draws and seed of the table.
const DRAWS: usize = 100_000;
const SEED: u64 = 1;

#[test]
fn appendix_a_standard_deviations() {
    let tol = tolerances();
    let sigma = tol.sigmas();
    let fo = first_order(&tol, Model::Exact).unwrap();
    let so = second_order(&tol, Model::Exact).unwrap();
    let fixed = formulas(true, R);
    let printed = formulas(false, R);
    let by_formula = printed_sigma_formulas();
    for k in 0..13 {
        // Ours, first order, is the repaired A-35..A-47 propagated by hand.
        let ours = fo.sd(k).unwrap();
        assert!(same(ours, propagated(&fixed[k], &sigma)), "A{k}");
        // Second order adds the products, < 0.01 % here.
        let exact = so.sd(k).unwrap();
        assert!(exact >= ours && exact - ours < 1e-4 * ours, "A{k}");
        // Ours reproduces every printed value but A10 (A-74: 0.53 %; the
        // kinematics gives 0.75 %/in).
        let ours_r = in_report_units(k, ours);
        assert_eq!(
            rounds_to(ours_r, PRINTED_VALUES[k]),
            k != 10,
            "A{k}: {ours_r}"
        );
        // A-48..A-60 evaluated as printed give the printed value except
        // where the formula's label or reference is wrong: A-50 (sigma(e1)
        // for a cross-axis term; A3 and A7 inherit it through A-51, A-55),
        // A-57 (sigma(A4) for sigma(A1)), A-58 (sigma(e1), and a sqrt 2 from
        // the origin terms A-45 lost), A-59 and A-60.
        let as_printed = in_report_units(k, by_formula[k]);
        let follows = rounds_to(as_printed, PRINTED_VALUES[k]);
        assert_eq!(
            follows,
            ![2, 3, 7, 9, 10, 11, 12].contains(&k),
            "A{k}: {as_printed}"
        );
        // The printed value A-74 of A10 is what A-45 gives with its
        // phantom epsilon_2y1 read as the z sensor there (epsilon_2z1) and
        // the origin twins still missing: two cross-axis terms over 2r. As
        // printed (epsilon_2y1 naming no sensor) it would be one term.
        if k == 10 {
            let two_terms = parse(r"\frac{\epsilon_{2z1} - \epsilon_{3y1}}{2r}", R);
            let from_a45 = in_report_units(k, propagated(&two_terms, &sigma));
            assert!(rounds_to(from_a45, 0.53), "{from_a45}");
            let one_term = in_report_units(k, propagated(&printed[k], &sigma));
            assert!(rounds_to(one_term, 0.38), "{one_term}");
        }
    }
    // The analytic values behind the printed ones, written out: the four
    // biases of A0 over 2r; A1 and A9 two scale factors over 2 and four
    // locations over 2r; A4 two cross-axis terms and four locations; A2, A3,
    // A5..A8 one cross-axis term and two locations; A10 four cross-axis
    // terms over 2r; A11, A12 two cross-axis and two scale factors over 2r.
    let (e0, e1, ec, d, r) = (SIGMA_E0_G * G, SIGMA_E1, SIGMA_E23, SIGMA_DELTA, R);
    let one = ((ec / 2.0).powi(2) + 2.0 * (d / (2.0 * r)).powi(2)).sqrt();
    let analytic = [
        2.0 * e0 / (2.0 * r),
        (2.0 * (e1 / 2.0).powi(2) + 4.0 * (d / (2.0 * r)).powi(2)).sqrt(),
        one,
        one,
        (2.0 * (ec / 2.0).powi(2) + 4.0 * (d / (2.0 * r)).powi(2)).sqrt(),
        one,
        one,
        one,
        one,
        (2.0 * (e1 / 2.0).powi(2) + 4.0 * (d / (2.0 * r)).powi(2)).sqrt(),
        2.0 * ec / (2.0 * r),
        (2.0 * ec * ec + 2.0 * e1 * e1).sqrt() / (2.0 * r),
        (2.0 * ec * ec + 2.0 * e1 * e1).sqrt() / (2.0 * r),
    ];
    for (k, a) in analytic.iter().enumerate() {
        assert!(same(fo.sd(k).unwrap(), *a), "A{k}");
    }

    // The table of docs/VERIFICATION-APPENDIX-A.md.
    let mc = monte_carlo(&tol, Model::Exact, DRAWS, SEED).unwrap();
    let table = table(&by_formula, &printed, &sigma, &fo, &so, &mc);
    check_doc(&table);
}

fn table(
    by_formula: &[f64; 13],
    printed: &[Linear],
    sigma: &[f64],
    fo: &nap_core::uncertainty::CoefficientCovariance,
    so: &nap_core::uncertainty::CoefficientCovariance,
    mc: &nap_core::uncertainty::MonteCarlo,
) -> String {
    let eq = |k: usize, base: usize| format!("A-{}", base + k);
    let mut t = String::new();
    t.push_str(&format!(
        "| coefficient | unit | report (A-64..A-76) | A-48..A-60 as printed | A-35..A-47 as printed, propagated | ours, first order | ours, second order (exact) | ours, Monte Carlo ({} draws, seed {}) |\n",
        DRAWS, SEED
    ));
    t.push_str("|---|---|---|---|---|---|---|---|\n");
    for k in 0..13 {
        let unit = match k {
            0 => "rad/s²",
            10..=12 => "%/in",
            _ => "%",
        };
        let p = |v: f64| {
            let v = in_report_units(k, v);
            if k == 0 {
                format!("{v:.2}")
            } else {
                format!("{v:.3}")
            }
        };
        let mark = |v: f64| {
            if rounds_to(in_report_units(k, v), PRINTED_VALUES[k]) {
                p(v)
            } else {
                format!("**{}**", p(v))
            }
        };
        t.push_str(&format!(
            "| A{k} | {unit} | {} ({}) | {} ({}) | {} | {} | {} | {} ± {} |\n",
            PRINTED_VALUES[k],
            eq(k, 64),
            mark(by_formula[k]),
            eq(k, 48),
            mark(propagated(&printed[k], sigma)),
            mark(fo.sd(k).unwrap()),
            mark(so.sd(k).unwrap()),
            p(mc.estimate.sd(k).unwrap()),
            p(mc.se_sd[k]),
        ));
    }
    t
}

const DOC: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../docs/VERIFICATION-APPENDIX-A.md"
);
const BEGIN: &str = "<!-- BEGIN table generated by crates/nap-core/tests/appendix_a.rs -->\n";
const END: &str = "<!-- END table -->";

/// The doc's generated block must be `table`; `NAP_BLESS=1` rewrites it.
fn check_doc(table: &str) {
    let doc = std::fs::read_to_string(DOC).unwrap_or_default();
    let (Some(b), Some(e)) = (doc.find(BEGIN), doc.find(END)) else {
        panic!("{DOC} lacks the generated block");
    };
    let current = &doc[b + BEGIN.len()..e];
    if current != table {
        if std::env::var_os("NAP_BLESS").is_some() {
            let new = format!("{}{BEGIN}{table}{}", &doc[..b], &doc[e..]);
            std::fs::write(DOC, new).unwrap();
        } else {
            panic!("{DOC} is stale; rerun with NAP_BLESS=1. Table:\n{table}");
        }
    }
}

#[test]
fn section_2_a4_to_a6_carry_the_angular_velocity_products_with_the_wrong_sign() {
    // A-4..A-6 (report lines 1067-1071), the accelerations of points with
    // r_x = 0 (x sensors), r_y = 0 (y sensors), r_z = 0 (z sensors), as
    // printed:
    //   A_x = R_x + r_z (wdot_y - wx wz) - r_y (wdot_z + wx wy)
    //   A_y = R_y + r_x (wdot_z - wx wy) - r_z (wdot_x + wy wz)
    //   A_z = R_z - r_x (wdot_y + wx wz) + r_y (wdot_x - wy wz)
    // Rigid-body kinematics a0 + wdot x r + w x (w x r) gives every
    // angular-velocity product the opposite sign (A-1..A-3 share the slip,
    // and their centripetal terms r(w^2) too). The combination A-16..A-18
    // cancels the products whatever their sign, so nothing downstream
    // (Appendix A1, Table A1-2, the programs) inherits it.
    let mut rng = Rng(99);
    for _ in 0..20 {
        let (a0, wdot, w) = (rng.vec3(100.0), rng.vec3(100.0), rng.vec3(10.0));
        let r = rng.vec3(3.0);
        let kin = |p: Vec3| a0 + wdot.cross(&p) + w.cross(&w.cross(&p));
        let printed = |p: Vec3, flip: f64| {
            let (wx, wy, wz) = (w.x, w.y, w.z);
            Vec3::new(
                a0.x + p.z * (wdot.y - flip * wx * wz) - p.y * (wdot.z + flip * wx * wy),
                a0.y + p.x * (wdot.z - flip * wx * wy) - p.z * (wdot.x + flip * wy * wz),
                a0.z - p.x * (wdot.y + flip * wx * wz) + p.y * (wdot.x - flip * wy * wz),
            )
        };
        for axis in 0..3 {
            let mut p = r;
            p[axis] = 0.0;
            let (k, as_printed, flipped) =
                (kin(p)[axis], printed(p, 1.0)[axis], printed(p, -1.0)[axis]);
            assert!(
                (k - flipped).abs() <= 1e-9 * (1.0 + k.abs()),
                "{k} {flipped}"
            );
            assert!((k - as_printed).abs() > 1e-3, "{k} {as_printed}");
        }
    }
}
