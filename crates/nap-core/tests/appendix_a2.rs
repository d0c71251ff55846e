//! Appendix A2 and A4 (report lines 1807-2058 and 2179-2418): the coplanar
//! nine-accelerometer array (3-3-3, Figure A2-1), its sensors' signals
//! (A2-1..A2-9), the combinations (A2-10..A2-12, Appendix A4's mean), the
//! coefficients of its angular and translational estimates (Tables A2-2 and
//! A4-2), their standard deviations (Table A2-3) and the example (Table
//! A2-4); and the six-accelerometer array's signals (A-77..A-79).
//!
//! Everything is checked against a rigid body carrying nine sensors of
//! model A1-23..A1-25, simulated here from the physics alone (A1-13 at each
//! sensor's true position), at positions and with combinations written
//! here, so that nap-core's `layout` is checked against them too.
//!
//! Notation of the appendix: `epsilon_{x1y}` is the sensor measuring along
//! x in cluster 1, its sensitivity to y (`0` for its bias);
//! `delta_{x1y}` its location error along y. Cluster `c` is at
//! `r (sqrt3/2, -1/2, 0)`, `r (0, 1, 0)`, `r (-sqrt3/2, -1/2, 0)` for
//! c = 1, 2, 3 (read off A2-1..A2-9, checked below).
// The tables are indexed by coefficient and term, as the report prints
// them.
#![allow(clippy::needless_range_loop)]

use nap_core::constants::G;
use nap_core::layout::{Builtin, Layout};
use nap_core::uncertainty::{first_order, monte_carlo, second_order, SensorTolerance, Tolerances};
use nap_core::{Arms, Coefficients, ErrorTerms, Model, Vec3};
use std::collections::BTreeMap;

/// The report's radius for the example of Table A2-4.
const R: f64 = 4.0;

/// The clusters' positions for radius `r`.
fn clusters(r: f64) -> [Vec3; 3] {
    let h = 3f64.sqrt() / 2.0;
    [
        Vec3::new(h * r, -0.5 * r, 0.0),
        Vec3::new(0.0, r, 0.0),
        Vec3::new(-h * r, -0.5 * r, 0.0),
    ]
}

/// Row of sensor (direction d = 1..3, cluster c = 1..3) in the error file
/// (labels 11 12 13 21 ...: cluster, then direction).
fn row(d: usize, c: usize) -> usize {
    3 * (c - 1) + d - 1
}

/// The 13 regressors' unit motions: (a0, wdot, w) for regressor k, with the
/// products made of two unit angular velocities (see `coefficients`).
fn motion(k: usize) -> Vec<(f64, Vec3, Vec3, Vec3)> {
    let z = Vec3::zeros();
    let e = |i: usize| {
        let mut v = Vec3::zeros();
        v[i] = 1.0;
        v
    };
    match k {
        1..=3 => vec![(1.0, z, e(k - 1), z)],
        4..=6 => vec![(1.0, z, z, e(k - 4))],
        // wa*wb = ((wa + wb)^2 - wa^2 - wb^2)/2 in the product space: a
        // rotation about (e_a + e_b) gives all three, less the two squares.
        7..=9 => {
            let (a, b) = [(0, 1), (0, 2), (1, 2)][k - 7];
            vec![
                (1.0, z, z, e(a) + e(b)),
                (-1.0, z, z, e(a)),
                (-1.0, z, z, e(b)),
            ]
        }
        _ => vec![(1.0, e(k - 10), z, z)],
    }
}

/// The nine readings of a 3-3-3 package `t` (rows as [`row`]) for the
/// motion `(a0, wdot, w)`: A1-13 at the true position, the sensor model
/// A1-23..A1-25, with the centripetal part `w x (w x r)` multiplied by
/// `sign`: -1 is the report's A-1..A-3, which write it with the opposite
/// sign (docs/DEVIATIONS.md, Appendix A Section 2).
fn readings_with(t: &[[f64; 7]], r: f64, a0: Vec3, wdot: Vec3, w: Vec3, sign: f64) -> [f64; 9] {
    let mut q = [0.0; 9];
    for c in 1..=3 {
        for d in 1..=3 {
            let e = &t[row(d, c)];
            let p = clusters(r)[c - 1] + Vec3::new(e[4], e[5], e[6]);
            let a = a0 + wdot.cross(&p) + w.cross(&w.cross(&p)) * sign;
            q[row(d, c)] = e[0] + a[d - 1] + e[1] * a.x + e[2] * a.y + e[3] * a.z;
        }
    }
    q
}

/// The four signals the appendix writes: A2-10 (wdot_z), A2-11 (wdot_y with
/// its product), A2-12 with the divisor 3r (wdot_x with its product), and
/// Appendix A4's mean of the three clusters (x, y, z).
fn signals(q: &[f64; 9], r: f64) -> [f64; 6] {
    let a = |d: usize, c: usize| q[row(d, c)];
    let s3 = 3f64.sqrt();
    [
        (2.0 * a(3, 2) - a(3, 1) - a(3, 3)) / (3.0 * r),
        (a(3, 3) - a(3, 1)) / (s3 * r),
        (a(1, 1) + a(1, 3) - 2.0 * a(1, 2)) / (6.0 * r) + (a(2, 1) - a(2, 3)) / (2.0 * s3 * r),
        (a(1, 1) + a(1, 2) + a(1, 3)) / 3.0,
        (a(2, 1) + a(2, 2) + a(2, 3)) / 3.0,
        (a(3, 1) + a(3, 2) + a(3, 3)) / 3.0,
    ]
}

/// The 6 x 13 coefficients of the signals of package `t` on the simulated
/// body: each signal's response to each regressor's unit motion (exact: the
/// signals are linear in the regressors), with the ideal package's response
/// taken out, so that only the errors' part is left.
fn coefficients(t: &[[f64; 7]], r: f64) -> [[f64; 13]; 6] {
    coefficients_with(t, r, 1.0)
}

/// [`coefficients`] with the centripetal sign of [`readings_with`].
fn coefficients_with(t: &[[f64; 7]], r: f64, sign: f64) -> [[f64; 13]; 6] {
    let perfect = [[0.0; 7]; 9];
    let z = Vec3::zeros();
    let base = signals(&readings_with(t, r, z, z, z, sign), r);
    let mut out = [[0.0; 13]; 6];
    for c in 0..6 {
        out[c][0] = base[c];
    }
    for k in 1..13 {
        let mut got = [0.0; 6];
        for (f, a0, wdot, w) in motion(k) {
            let s = signals(&readings_with(t, r, a0, wdot, w, sign), r);
            let i = signals(&readings_with(&perfect, r, a0, wdot, w, sign), r);
            for c in 0..6 {
                got[c] += f * ((s[c] - base[c]) - i[c]);
            }
        }
        for c in 0..6 {
            out[c][k] = got[c];
        }
    }
    out
}

/// An error set with one term: row `s`, column `col` at `v`.
fn single(s: usize, col: usize, v: f64) -> Vec<[f64; 7]> {
    let mut t = vec![[0.0; 7]; 9];
    t[s][col] = v;
    t
}

/// Number of error terms.
const TERMS: usize = 63;

/// d coefficient / d term, and the mixed second derivatives, of the
/// simulated package (the coefficients are polynomials of degree two in
/// the terms, a single term entering linearly and a pair bilinearly, so a
/// unit step is exact and keeps the differences free of cancellation).
fn kinematic_poly(r: f64, sign: f64) -> [[Poly; 13]; 6] {
    let step = |_: usize| 1.0;
    let mut out: [[Poly; 13]; 6] = Default::default();
    let mut g = vec![[[0.0; 13]; 6]; TERMS];
    for (i, gi) in g.iter_mut().enumerate() {
        let h = step(i);
        let k = coefficients_with(&single(i / 7, i % 7, h), r, sign);
        for c in 0..6 {
            for j in 0..13 {
                gi[c][j] = k[c][j] / h;
                if gi[c][j] != 0.0 {
                    out[c][j].grad.insert(i, gi[c][j]);
                }
            }
        }
    }
    // Products only within a sensor (a sensitivity times a location error).
    for s in 0..9 {
        for a in 1..4 {
            for b in 4..7 {
                let (i, j) = (7 * s + a, 7 * s + b);
                let (hi, hj) = (step(i), step(j));
                let mut t = single(s, a, hi);
                t[s][b] = hj;
                let k = coefficients_with(&t, r, sign);
                for c in 0..6 {
                    for m in 0..13 {
                        let mixed = (k[c][m] - (g[i][c][m] * hi + g[j][c][m] * hj)) / (hi * hj);
                        if mixed.abs() > 1e-9 {
                            out[c][m].quad.insert((i, j), mixed);
                        }
                    }
                }
            }
        }
    }
    out
}

/// A polynomial of degree at most two in the 63 error terms (flat order:
/// row by row), with the symbols that name no sensor of the layout.
#[derive(Debug, Clone, Default, PartialEq)]
struct Poly {
    constant: f64,
    grad: BTreeMap<usize, f64>,
    quad: BTreeMap<(usize, usize), f64>,
    phantoms: Vec<String>,
}

impl Poly {
    fn number(c: f64) -> Poly {
        Poly {
            constant: c,
            ..Poly::default()
        }
    }
    fn is_constant(&self) -> bool {
        self.grad.is_empty() && self.quad.is_empty()
    }
    fn scaled(mut self, f: f64) -> Poly {
        self.constant *= f;
        self.grad.values_mut().for_each(|v| *v *= f);
        self.quad.values_mut().for_each(|v| *v *= f);
        self
    }
    fn plus(mut self, o: Poly, sign: f64) -> Poly {
        self.constant += sign * o.constant;
        for (k, v) in o.grad {
            *self.grad.entry(k).or_default() += sign * v;
        }
        for (k, v) in o.quad {
            *self.quad.entry(k).or_default() += sign * v;
        }
        self.phantoms.extend(o.phantoms);
        self.grad.retain(|_, v| *v != 0.0);
        self.quad.retain(|_, v| *v != 0.0);
        self
    }
    fn times(self, o: Poly) -> Poly {
        if self.is_constant() {
            let mut p = o.scaled(self.constant);
            p.phantoms.extend(self.phantoms);
            return p;
        }
        if o.is_constant() {
            let mut p = self.scaled(o.constant);
            p.phantoms.extend(o.phantoms);
            return p;
        }
        // Two linear terms: their product (one term each, as printed).
        assert!(
            self.quad.is_empty() && o.quad.is_empty() && self.constant == 0.0 && o.constant == 0.0,
            "a product of more than two error terms"
        );
        let mut p = Poly::default();
        for (&i, &a) in &self.grad {
            for (&j, &b) in &o.grad {
                let key = if i <= j { (i, j) } else { (j, i) };
                *p.quad.entry(key).or_default() += a * b;
            }
        }
        p.phantoms = self.phantoms;
        p.phantoms.extend(o.phantoms);
        p
    }
}

/// A reader of the appendix's formulas: signed sums of products of
/// `\frac{..}{..}`, `(..)`, `\sqrt{n}`, numbers, `r` and `a` (the radius),
/// `\epsilon_{..}` and `\delta_{..}`; `\\` (a line break) is skipped.
struct Eval<'a> {
    s: &'a [u8],
    pos: usize,
    r: f64,
    /// Table A4-2 writes the cluster first (`epsilon_{1x2}`), Table A2-2
    /// the direction first (`epsilon_{x1y}`).
    cluster_first: bool,
}

impl Eval<'_> {
    fn skip(&mut self) {
        loop {
            while self.s.get(self.pos) == Some(&b' ') {
                self.pos += 1;
            }
            if self.s[self.pos..].starts_with(b"\\\\") {
                self.pos += 2;
            } else {
                return;
            }
        }
    }
    fn peek(&mut self) -> Option<u8> {
        self.skip();
        self.s.get(self.pos).copied()
    }
    fn eat(&mut self, t: &str) -> bool {
        self.skip();
        let ok = self.s[self.pos..].starts_with(t.as_bytes());
        if ok {
            self.pos += t.len();
        }
        ok
    }
    fn expect(&mut self, t: &str) {
        assert!(
            self.eat(t),
            "expected {t:?} at {} in {}",
            self.pos,
            String::from_utf8_lossy(self.s)
        );
    }
    fn expr(&mut self) -> Poly {
        let mut sign = if self.eat("-") {
            -1.0
        } else {
            self.eat("+");
            1.0
        };
        let mut v = Poly::number(0.0);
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
    fn term(&mut self) -> Poly {
        let mut v = self.factor();
        while matches!(self.peek(), Some(b'\\' | b'(' | b'r' | b'a' | b'0'..=b'9'))
            && !self.s[self.pos..].starts_with(b"\\right")
        {
            let f = self.factor();
            v = v.times(f);
        }
        v
    }
    fn axis(c: u8) -> usize {
        match c {
            b'0'..=b'3' => (c - b'0') as usize,
            b'x' => 1,
            b'y' => 2,
            b'z' => 3,
            _ => panic!("index {}", c as char),
        }
    }
    fn symbol(&mut self, delta: bool) -> Poly {
        self.expect("_{");
        let b = self.s[self.pos..self.pos + 3].to_vec();
        self.pos += 3;
        self.expect("}");
        // Direction letter, cluster digit, axis (or 0, the bias).
        let (d, c, k) = if self.cluster_first {
            (Self::axis(b[1]), Self::axis(b[0]), Self::axis(b[2]))
        } else {
            (Self::axis(b[0]), Self::axis(b[1]), Self::axis(b[2]))
        };
        let mut v = Poly::number(0.0);
        let ok = (1..=3).contains(&d) && (1..=3).contains(&c) && !(delta && k == 0);
        if ok {
            let col = if delta { 3 + k } else { k };
            v.grad.insert(7 * row(d, c) + col, 1.0);
        } else {
            v.phantoms.push(String::from_utf8(b).unwrap());
        }
        v
    }
    fn factor(&mut self) -> Poly {
        if self.eat(r"\frac{") {
            let n = self.expr();
            self.expect("}{");
            let d = self.expr();
            self.expect("}");
            assert!(d.is_constant(), "a constant denominator");
            return n.scaled(1.0 / d.constant);
        }
        if self.eat(r"\sqrt{") {
            let n = self.expr();
            self.expect("}");
            assert!(n.is_constant());
            return Poly::number(n.constant.sqrt());
        }
        if self.eat(r"\left(") {
            let v = self.expr();
            self.expect(r"\right)");
            return v;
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
        if self.eat("r") || self.eat("a") {
            return Poly::number(self.r);
        }
        let start = self.pos;
        while self.pos < self.s.len() && self.s[self.pos].is_ascii_digit() {
            self.pos += 1;
        }
        assert!(self.pos > start, "unexpected text at {start}");
        let n = std::str::from_utf8(&self.s[start..self.pos]).unwrap();
        Poly::number(n.parse().unwrap())
    }
}

fn parse(text: &str, r: f64) -> Poly {
    parse_as(text, r, false)
}

fn parse_as(text: &str, r: f64, cluster_first: bool) -> Poly {
    let mut e = Eval {
        s: text.as_bytes(),
        pos: 0,
        r,
        cluster_first,
    };
    let v = e.expr();
    assert_eq!(e.peek(), None, "trailing text in {text}");
    v
}

/// Table A2-2 as the report's text gives it (lines 1871-1945): A0..A12 of
/// the `wdot_z` estimate, B0..B12 of `wdot_y`, C0..C12 of `wdot_x`.
const TABLE_A2_2: [[&str; 13]; 3] = [
    [
        r"\frac{1}{6r} (\epsilon_{x10} + \epsilon_{x30} - 2\epsilon_{x20} + \sqrt{3} \epsilon_{y10} - \sqrt{3} \epsilon_{y30})",
        r"\frac{\sqrt{3}}{12} (\epsilon_{x1y} - \epsilon_{x3y} + \epsilon_{y1x} - \epsilon_{y3x}) + \frac{1}{12} (3\epsilon_{y2y} + \epsilon_{x1x} + \epsilon_{x3x} + 4\epsilon_{x2x}) \\ + \frac{1}{2\sqrt{3}r} (\delta_{y1x} - \delta_{y3x}) + \frac{1}{6r} (\delta_{x3y} - \delta_{x1y} - 2\delta_{x2y})",
        r"\frac{1}{12} (\sqrt{3} \epsilon_{y3z} - \sqrt{3} \epsilon_{y1z} - 4\epsilon_{x2z} - \epsilon_{x3z} - \epsilon_{x1z}) + \frac{1}{2\sqrt{3}r} (\delta_{y3z} - \delta_{y1z})",
        r"\frac{\sqrt{3}}{12} (\epsilon_{x3z} - \epsilon_{x1z}) - \frac{1}{4} (\epsilon_{y1z} + \epsilon_{y3z}) + \frac{1}{6r} (\delta_{x1z} + \delta_{x3z} - 2\delta_{x2z})",
        r"\frac{1}{12} (\sqrt{3} \epsilon_{y3y} - \sqrt{3} \epsilon_{y1y} - 4\epsilon_{x2y} - \epsilon_{x3y} - \epsilon_{x1y}) + \frac{1}{2\sqrt{3}r} (\delta_{y1y} - \delta_{y3y})",
        r"\frac{\sqrt{3}}{12} (\epsilon_{x1x} - \epsilon_{x3x}) + \frac{1}{4} (\epsilon_{y1x} + \epsilon_{y3x}) + \frac{1}{6r} (\delta_{x1x} + \delta_{x3x} - 2\delta_{x2x})",
        r"\frac{\sqrt{3}}{12} (\epsilon_{x3x} + \epsilon_{x1x}) + \frac{1}{4} (\epsilon_{y1x} + \epsilon_{y3x}) + \frac{\sqrt{3}}{2} (\epsilon_{y3y} - \epsilon_{y1y}) + \frac{1}{6r} (\delta_{x1x} + \delta_{x3x} \\ - 2\delta_{x2x}) + \frac{1}{2\sqrt{3}r} (\delta_{y1y} - \delta_{y3y})",
        r"\frac{1}{12} (\epsilon_{x1x} + \epsilon_{x3x} + 4\epsilon_{x2x} + \sqrt{3} \epsilon_{y1x} - \sqrt{3} \epsilon_{y3x} - \sqrt{3} \epsilon_{x1y} + \frac{\sqrt{3}}{1} \epsilon_{x3y} - 3\epsilon_{y3y}) \\ - \frac{1}{6r} (\delta_{x3y} + \delta_{x1y} - 2\delta_{x2y}) + \frac{1}{2\sqrt{3}r} (\delta_{y3x} - \delta_{y1x})",
        r"\frac{\sqrt{3}}{12} (\epsilon_{x3z} - \epsilon_{x1z}) - \frac{1}{4} (\epsilon_{y1z} + \epsilon_{y3z}) + \frac{1}{6r} (2\delta_{x2z} - \delta_{x1z} - \delta_{x3z})",
        r"\frac{1}{12} (\epsilon_{x1z} + \epsilon_{x3z} + 4\epsilon_{y2z} + \sqrt{3} \epsilon_{y1z} - \sqrt{3} \epsilon_{y3z}) + \frac{1}{2\sqrt{3}r} (\delta_{y3z} - \delta_{y1z})",
        r"\frac{1}{6r} (\epsilon_{x1x} + \epsilon_{x3x} - 2\epsilon_{x2x}) + \frac{1}{2\sqrt{3}r} (\epsilon_{y1x} - \epsilon_{y3x})",
        r"\frac{1}{6r} (\epsilon_{x1y} + \epsilon_{x3y} - 2\epsilon_{x2y}) + \frac{1}{2\sqrt{3}r} (\epsilon_{y1y} - \epsilon_{y3y})",
        r"\frac{1}{6r} (\epsilon_{x1z} + \epsilon_{x3z} - 2\epsilon_{x2z}) + \frac{1}{2\sqrt{3}r} (\epsilon_{y1z} - \epsilon_{y3z})",
    ],
    [
        r"\frac{1}{\sqrt{3}r} (\epsilon_{z30} - \epsilon_{z10})",
        r"\frac{1}{2}(\epsilon_{z1z} + \epsilon_{z3z}) - \frac{1}{\sqrt{3}r} (\delta_{z1x} + \delta_{z3x})",
        r"\frac{\sqrt{3}}{6} (\epsilon_{z1z} - \epsilon_{z3z}) + \frac{1}{\sqrt{3}r} (\delta_{z3y} - \delta_{z1y})",
        r"\frac{\sqrt{3}}{6} (\epsilon_{z3x} - \epsilon_{z1x}) + \frac{1}{\sqrt{3}r} (\delta_{z1y} - \delta_{z3y})",
        r"\frac{\sqrt{3}}{6} (\epsilon_{z1y} - \epsilon_{z3y}) + \frac{1}{\sqrt{3}r} (\delta_{z3z} - \delta_{z1z})",
        r"-\frac{1}{2} (\epsilon_{z1x} + \epsilon_{z3x})",
        r"-\frac{1}{2} (\epsilon_{z1x} + \epsilon_{z3x}) + \frac{1}{\sqrt{3}r} (\delta_{z3y} - \delta_{z1y})",
        r"\frac{\sqrt{3}}{6} (\epsilon_{z3x} - \epsilon_{z1x}) + \frac{1}{2} (\epsilon_{z1y} + \epsilon_{z3y})",
        r"\frac{1}{2} (\epsilon_{z1z} + \epsilon_{z3z}) - \frac{1}{\sqrt{3}r} (\delta_{z1x} + \delta_{z3x})",
        r"\frac{\sqrt{3}}{6} (\epsilon_{z3z} - \epsilon_{z1z}) + \frac{1}{\sqrt{3}r} (\delta_{z1y} - \delta_{z3y})",
        r"\frac{1}{\sqrt{3}r} (\epsilon_{z3x} - \epsilon_{z1x})",
        r"\frac{1}{\sqrt{3}r} (\epsilon_{z3y} - \epsilon_{z1y})",
        r"\frac{1}{\sqrt{3}r} (\epsilon_{z3z} - \epsilon_{z1z})",
    ],
    [
        r"\frac{1}{3r} (2\epsilon_{z20} - \epsilon_{z10} - \epsilon_{z30})",
        r"\frac{1}{3} (2\epsilon_{z2z} + \frac{1}{2} \epsilon_{z1z} - \frac{1}{2} \epsilon_{z3z}) + \frac{1}{3r} (2\delta_{z2y} - \delta_{z1y} - \delta_{z3y})",
        r"\frac{\sqrt{3}}{6} (\epsilon_{z1z} - \epsilon_{z3z}) + \frac{1}{3r} (\delta_{z1x} + \delta_{x3x} - 2\delta_{x2x})",
        r"\frac{1}{3} (-2\epsilon_{z2x} - \frac{1}{2} \epsilon_{z1x} - \frac{1}{2} \epsilon_{z3x} + \frac{\sqrt{3}}{2} \epsilon_{z1y} + \frac{\sqrt{3}}{2} \epsilon_{z3y})",
        r"\frac{1}{3} (2\epsilon_{z2y} + \frac{1}{2} \epsilon_{z1y} + \frac{1}{2} \epsilon_{z3y}) + \frac{1}{3r} (2\delta_{z2z} - \delta_{z1z} - \delta_{z3z})",
        r"\frac{1}{3} (-\frac{\sqrt{3}}{2} \epsilon_{z1x} + \frac{\sqrt{3}}{2} \epsilon_{z3x})",
        r"\frac{1}{6} (-\frac{\sqrt{3}}{2} \epsilon_{z1x} + \frac{\sqrt{3}}{2} \epsilon_{z3x} + 4\epsilon_{z2y} + \epsilon_{z1y} + \epsilon_{z3y}) + \frac{1}{3r} (2\delta_{z2z} - \delta_{z1z} - \delta_{z3z})",
        r"\frac{1}{3} (-2\epsilon_{z2x} - \frac{1}{2} \epsilon_{z1x} - \frac{1}{2} \epsilon_{z3x} + \frac{\sqrt{3}}{2} \epsilon_{z1y} - \frac{\sqrt{3}}{2} \epsilon_{z3y})",
        r"\frac{1}{3} (\frac{\sqrt{3}}{2} \epsilon_{z1z} - \frac{\sqrt{3}}{2} \epsilon_{z3z}) + \frac{1}{3r} (-2\delta_{z2x} + \delta_{x1z} - \delta_{z3x})",
        r"\frac{1}{3} (2\epsilon_{z2z} + \frac{1}{2} \epsilon_{z1z} - \frac{1}{2} \epsilon_{z3z}) + \frac{1}{3r} (2\delta_{z2y} - \delta_{z1y} - \delta_{z3y})",
        r"\frac{1}{3r} (2\epsilon_{z2x} - \epsilon_{z1x} - \epsilon_{z3x})",
        r"\frac{1}{3r} (2\epsilon_{z2y} - \epsilon_{z1y} - \epsilon_{z3y})",
        r"\frac{1}{3r} (2\epsilon_{z2z} - \epsilon_{z1z} - \epsilon_{z3z})",
    ],
];

/// Which of our regressors the printed coefficient `k` of each estimate
/// multiplies (Table A2-1): A (`wdot_z`): A1 wdot_z, A2 wdot_x, A3 wdot_y;
/// B (`wdot_y`): B1 wdot_y, B2 wdot_x, B3 wdot_z; C (`wdot_x`): C1 wdot_x,
/// C2 wdot_y, C3 wdot_z; then wx^2 .. wy wz, Rx, Ry, Rz in order.
fn regressor_of(table: usize, k: usize) -> usize {
    match (table, k) {
        (0, 1) => 3,
        (0, 2) => 1,
        (0, 3) => 2,
        (1, 1) => 2,
        (1, 2) => 1,
        (1, 3) => 3,
        (2, 1..=3) => k,
        _ => k,
    }
}

/// The signal of each table: A -> wdot_z (2), B -> wdot_y (1), C -> wdot_x (0).
const SIGNAL: [usize; 3] = [2, 1, 0];

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

/// The name of error term `i` in the appendix's notation.
fn term_name(i: usize) -> String {
    let (s, col) = (i / 7, i % 7);
    let (c, d) = (s / 3 + 1, s % 3 + 1);
    let axes = ["x", "y", "z"];
    if col < 4 {
        let k = if col == 0 {
            "0".into()
        } else {
            axes[col - 1].to_string()
        };
        format!("e{}{c}{k}", axes[d - 1])
    } else {
        format!("d{}{c}{}", axes[d - 1], axes[col - 4])
    }
}

/// The sign of the centripetal part (`w x (w x r)`) that a coefficient of
/// Table A2-2 was derived with: the products' coefficients (k = 4..9) with
/// A-1..A-3's sign (-1: the products of A2-11, A2-12 and Table A2-1),
/// except C9, which is printed as C1 and so follows A1-13 (+1). For the
/// other coefficients the sign does not matter.
fn table_sign(t: usize, k: usize) -> f64 {
    if (4..=9).contains(&k) && !(t == 2 && k == 9) {
        -1.0
    } else {
        1.0
    }
}

/// The slips of Table A2-2: (table, k, printed text, repaired text). Each
/// is the smallest change of the printed formula that gives the
/// kinematics; the reason is in the comment.
const SLIPS_A2_2: [(usize, usize, &str, &str); 18] = [
    // A1: the y sensors' scale factors enter through a_y = x wdot_z at
    // clusters 1 and 3 (cluster 2 is on the y axis, x = 0); the x sensors
    // displaced along y see -wdot_z d_y, weighted +1, -2, +1 (negated).
    (
        0,
        1,
        r"3\epsilon_{y2y}",
        r"3\epsilon_{y1y} + 3\epsilon_{y3y}",
    ),
    (
        0,
        1,
        r"(\delta_{x3y} - \delta_{x1y} - 2\delta_{x2y})",
        r"(2\delta_{x2y} - \delta_{x1y} - \delta_{x3y})",
    ),
    // A6 (wz^2) is A4 (wx^2, the y components) plus A5 (wy^2, the x
    // components): the sign of e_x3x, the 12 of sqrt3/12, and A4's x
    // sensors' cross-axis terms are lost.
    (
        0,
        6,
        r"\frac{\sqrt{3}}{12} (\epsilon_{x3x} + \epsilon_{x1x})",
        r"\frac{\sqrt{3}}{12} (\epsilon_{x1x} - \epsilon_{x3x})",
    ),
    (
        0,
        6,
        r"\frac{\sqrt{3}}{2} (\epsilon_{y3y} - \epsilon_{y1y})",
        r"\frac{\sqrt{3}}{12} (\epsilon_{y3y} - \epsilon_{y1y}) - \frac{1}{12} (4\epsilon_{x2y} + \epsilon_{x3y} + \epsilon_{x1y})",
    ),
    // A7: both y sensors off the y axis carry wx wy through their scale.
    (
        0,
        7,
        r"- 3\epsilon_{y3y})",
        r"- 3\epsilon_{y1y} - 3\epsilon_{y3y})",
    ),
    // A9: the x sensor of cluster 2 (on the y axis), not a y sensor.
    (0, 9, r"4\epsilon_{y2z}", r"4\epsilon_{x2z}"),
    // B1, B8: a z sensor displaced along x sees -wdot_y d_x, and the two
    // clusters enter A2-11 with opposite signs.
    (
        1,
        1,
        r"- \frac{1}{\sqrt{3}r} (\delta_{z1x} + \delta_{z3x})",
        r"+ \frac{1}{\sqrt{3}r} (\delta_{z1x} - \delta_{z3x})",
    ),
    (
        1,
        8,
        r"- \frac{1}{\sqrt{3}r} (\delta_{z1x} + \delta_{z3x})",
        r"+ \frac{1}{\sqrt{3}r} (\delta_{z1x} - \delta_{z3x})",
    ),
    // B3: wdot_z reaches the z sensors through their sensitivity to
    // a_y = x wdot_z; a location error along y gives no wdot_z (it is B2's).
    (
        1,
        3,
        r"+ \frac{1}{\sqrt{3}r} (\delta_{z1y} - \delta_{z3y})",
        r"- \frac{1}{2} (\epsilon_{z1y} + \epsilon_{z3y})",
    ),
    // B5: a z sensor displaced along z sees the centripetal d_z wy^2.
    (
        1,
        5,
        r"-\frac{1}{2} (\epsilon_{z1x} + \epsilon_{z3x})",
        r"-\frac{1}{2} (\epsilon_{z1x} + \epsilon_{z3x}) + \frac{1}{\sqrt{3}r} (\delta_{z3z} - \delta_{z1z})",
    ),
    // B6: wz^2 reaches the z sensors through their sensitivity to
    // a_y = -y wz^2; the location term printed is not there.
    (
        1,
        6,
        r"+ \frac{1}{\sqrt{3}r} (\delta_{z3y} - \delta_{z1y})",
        r"+ \frac{\sqrt{3}}{6} (\epsilon_{z1y} - \epsilon_{z3y})",
    ),
    // C1 (and C9, printed alike): clusters 1 and 3 both sit at y = -r/2.
    (
        2,
        1,
        r"- \frac{1}{2} \epsilon_{z3z})",
        r"+ \frac{1}{2} \epsilon_{z3z})",
    ),
    // C2: z sensors (the x sensors do not enter A2-12).
    (
        2,
        2,
        r"\delta_{x3x} - 2\delta_{x2x}",
        r"\delta_{z3x} - 2\delta_{z2x}",
    ),
    // C3: cluster 1 is at x = +sqrt3 r/2, cluster 3 at -sqrt3 r/2.
    (
        2,
        3,
        r"+ \frac{\sqrt{3}}{2} \epsilon_{z1y} + \frac{\sqrt{3}}{2} \epsilon_{z3y}",
        r"- \frac{\sqrt{3}}{2} \epsilon_{z1y} + \frac{\sqrt{3}}{2} \epsilon_{z3y}",
    ),
    // C5 and C6: the location term d_z (wx^2 + wy^2) belongs to C5 (wy^2)
    // and was printed in C6 (wz^2); C6's x terms have C5's 1/3.
    (
        2,
        5,
        r"\frac{1}{3} (-\frac{\sqrt{3}}{2} \epsilon_{z1x} + \frac{\sqrt{3}}{2} \epsilon_{z3x})",
        r"\frac{1}{3} (-\frac{\sqrt{3}}{2} \epsilon_{z1x} + \frac{\sqrt{3}}{2} \epsilon_{z3x}) + \frac{1}{3r} (2\delta_{z2z} - \delta_{z1z} - \delta_{z3z})",
    ),
    (
        2,
        6,
        r"\frac{1}{6} (-\frac{\sqrt{3}}{2} \epsilon_{z1x} + \frac{\sqrt{3}}{2} \epsilon_{z3x} + 4\epsilon_{z2y} + \epsilon_{z1y} + \epsilon_{z3y}) + \frac{1}{3r} (2\delta_{z2z} - \delta_{z1z} - \delta_{z3z})",
        r"\frac{1}{3} (-\frac{\sqrt{3}}{2} \epsilon_{z1x} + \frac{\sqrt{3}}{2} \epsilon_{z3x}) + \frac{1}{6} (4\epsilon_{z2y} + \epsilon_{z1y} + \epsilon_{z3y})",
    ),
    // C8: the z sensor of cluster 1 displaced along x (`x1z` has its
    // letters swapped), entering A2-12 like cluster 3's.
    (
        2,
        8,
        r"+ \delta_{x1z} - \delta_{z3x}",
        r"+ \delta_{z1x} + \delta_{z3x}",
    ),
    (
        2,
        9,
        r"- \frac{1}{2} \epsilon_{z3z})",
        r"+ \frac{1}{2} \epsilon_{z3z})",
    ),
];

/// Table A2-2 printed (or repaired), parsed at radius `r`.
fn table_a2_2(repaired: bool, r: f64) -> Vec<Vec<Poly>> {
    (0..3)
        .map(|t| {
            (0..13)
                .map(|k| {
                    let mut text = TABLE_A2_2[t][k].to_string();
                    if repaired {
                        for (_, _, printed, fixed) in
                            SLIPS_A2_2.iter().filter(|s| s.0 == t && s.1 == k)
                        {
                            assert_eq!(text.matches(printed).count(), 1, "{t} {k}: {printed}");
                            text = text.replace(printed, fixed);
                        }
                    }
                    parse(&text, r)
                })
                .collect()
        })
        .collect()
}

/// The first-order differences (term, printed, kinematics) of one formula.
fn differences(p: &Poly, want: &Poly) -> Vec<(String, f64, f64)> {
    (0..TERMS)
        .filter_map(|i| {
            let a = p.grad.get(&i).copied().unwrap_or(0.0);
            let b = want.grad.get(&i).copied().unwrap_or(0.0);
            (!same(a, b)).then(|| (term_name(i), a, b))
        })
        .collect()
}

#[test]
fn table_a2_2_against_the_simulated_sensors() {
    for r in [R, 1.5] {
        let kin = [kinematic_poly(r, -1.0), kinematic_poly(r, 1.0)];
        let want = |t: usize, k: usize| {
            let sign = table_sign(t, k);
            &kin[usize::from(sign > 0.0)][SIGNAL[t]][regressor_of(t, k)]
        };
        let printed = table_a2_2(false, r);
        let fixed = table_a2_2(true, r);
        for t in 0..3 {
            for k in 0..13 {
                let name = format!("{}{k}", ["A", "B", "C"][t]);
                // Repaired, every term of every coefficient is the
                // kinematics (with the table's centripetal sign).
                let left = differences(&fixed[t][k], want(t, k));
                assert!(left.is_empty(), "{name} at r = {r}: {left:?}");
                assert!(fixed[t][k].phantoms.is_empty() && fixed[t][k].constant == 0.0);
                // As printed, exactly the coefficients with a slip differ.
                let slipped = SLIPS_A2_2.iter().any(|s| s.0 == t && s.1 == k);
                let as_printed = differences(&printed[t][k], want(t, k));
                assert_eq!(!as_printed.is_empty(), slipped, "{name}: {as_printed:?}");
                // The products (but C9) follow A-1..A-3's centripetal sign:
                // against A1-13 every one of their terms of the centripetal
                // part has the opposite sign.
                if (4..=9).contains(&k) {
                    let other =
                        &kin[usize::from(table_sign(t, k) < 0.0)][SIGNAL[t]][regressor_of(t, k)];
                    assert!(
                        !differences(&fixed[t][k], other).is_empty(),
                        "{name}: the sign should matter"
                    );
                }
            }
        }
    }
}

/// Table A4-2 (lines 2193-2416), the layout markup of the text (`\begin{aligned}`,
/// `&`, `\quad`, line breaks) taken out: A0..A12 of the x estimate, B of y,
/// C of z. The index order is cluster, direction, axis (`epsilon_{1x2}`),
/// `a` the radius.
const TABLE_A4_2: [[&str; 13]; 3] = [
    [
        r"\frac{1}{3}(\epsilon_{1x0} + \epsilon_{2x0} + \epsilon_{3x0})",
        r"-\frac{1}{3}(\delta_{1x3}\epsilon_{1x2} + \delta_{2x3}\epsilon_{2x2} + \delta_{3x3}\epsilon_{3x2}) + \frac{1}{3} a \left(-\frac{1}{2}\epsilon_{1x3} + \epsilon_{2x3} - \frac{1}{2}\epsilon_{3x3}\right) + \frac{1}{3}(\delta_{1x2}\epsilon_{1x3} + \delta_{2x2}\epsilon_{2x3} + \delta_{3x2}\epsilon_{3x3})",
        r"\frac{1}{3}(\delta_{1x3} + \delta_{2x3} + \delta_{3x3}) + \frac{1}{3}(\delta_{1x3}\epsilon_{1x1} + \delta_{2x3}\epsilon_{2x1} + \delta_{3x3}\epsilon_{3x1}) - \frac{a\sqrt{3}}{6}(\epsilon_{1x3} - \epsilon_{3x3}) - \frac{1}{3}(\delta_{1x1}\epsilon_{1x3} + \delta_{2x1}\epsilon_{2x3} + \delta_{3x1}\epsilon_{3x3})",
        r"-\frac{1}{3}(\delta_{1x2} + \delta_{2x2} + \delta_{3x2}) - \frac{1}{3} a \left(-\frac{1}{2}\epsilon_{1x1} + \epsilon_{2x1} - \frac{1}{2}\epsilon_{3x1}\right) - \frac{1}{3}(\delta_{1x2}\epsilon_{1x1} + \delta_{2x2}\epsilon_{2x1} + \delta_{3x2}\epsilon_{3x1}) + \frac{a\sqrt{3}}{6}(\epsilon_{1x2} - \epsilon_{3x2}) + \frac{1}{3}(\delta_{1x1}\epsilon_{1x2} + \delta_{2x1}\epsilon_{2x2} + \delta_{3x1}\epsilon_{3x2})",
        r"-\frac{1}{3} a \left(-\frac{1}{2} \epsilon_{1x2} + \epsilon_{2x2} - \frac{1}{2} \epsilon_{3x2} \right) - \frac{1}{3} (\delta_{1x2} \epsilon_{1x2} + \delta_{2x2} \epsilon_{2x2} + \delta_{3x2} \epsilon_{3x2}) - \frac{1}{3} (\delta_{1x3} \epsilon_{1x3} + \delta_{2x3} \epsilon_{2x3} + \delta_{3x3} \epsilon_{3x3})",
        r"-\frac{1}{3} (\delta_{1x1} + \delta_{2x1} + \delta_{3x1}) - \frac{a\sqrt{3}}{6} (\epsilon_{1x1} - \epsilon_{3x1}) - \frac{1}{3} (\delta_{1x1} \epsilon_{1x1} + \delta_{2x1} \epsilon_{2x1} + \delta_{3x1} \epsilon_{3x1}) - \frac{1}{3} (\delta_{1x3} \epsilon_{1x3} + \delta_{2x3} \epsilon_{2x3} + \delta_{3x3} \epsilon_{3x3})",
        r"-\frac{1}{3} (\delta_{1x1} + \delta_{2x1} + \delta_{3x1}) - \frac{a\sqrt{3}}{6} (\epsilon_{1x1} - \epsilon_{3x1}) - \frac{1}{3} (\delta_{1x1} \epsilon_{1x1} + \delta_{2x1} \epsilon_{2x1} + \delta_{3x1} \epsilon_{3x1}) - \frac{1}{3} a \left(-\frac{1}{2} \epsilon_{1x2} + \epsilon_{2x2} - \frac{1}{2} \epsilon_{3x2} \right) - \frac{1}{3} (\delta_{1x2} \epsilon_{1x2} + \delta_{2x2} \epsilon_{2x2} + \delta_{3x2} \epsilon_{3x2})",
        r"\frac{1}{3}(\delta_{1x2} + \delta_{2x2} + \delta_{3x2}) + \frac{1}{3} a \left(-\frac{1}{2} \epsilon_{1x1} + \epsilon_{2x1} - \frac{1}{2} \epsilon_{3x1}\right) + \frac{1}{3}(\delta_{1x2} \epsilon_{1x1} + \delta_{2x2} \epsilon_{2x1} + \delta_{3x2} \epsilon_{3x1}) + \frac{a\sqrt{3}}{6} (\epsilon_{1x2} - \epsilon_{3x2}) + \frac{1}{3}(\delta_{1x1} \epsilon_{1x2} + \delta_{2x1} \epsilon_{2x2} + \delta_{3x1} \epsilon_{3x2})",
        r"\frac{1}{3}(\delta_{1x3} + \delta_{2x3} + \delta_{3x3}) + \frac{1}{3}(\delta_{1x3} \epsilon_{1x1} + \delta_{2x3} \epsilon_{2x1} + \delta_{3x3} \epsilon_{3x1}) + \frac{a\sqrt{3}}{6} (\epsilon_{1x3} - \epsilon_{3x3}) + \frac{1}{3}(\delta_{1x1} \epsilon_{1x3} + \delta_{2x1} \epsilon_{2x3} + \delta_{3x1} \epsilon_{3x3})",
        r"\frac{1}{3}(\delta_{1x3} \epsilon_{1x2} + \delta_{2x3} \epsilon_{2x2} + \delta_{3x3} \epsilon_{3x2}) + \frac{1}{3} a \left(-\frac{1}{2} \epsilon_{1x3} + \epsilon_{2x3} - \frac{1}{2} \epsilon_{3x3}\right) + \frac{1}{3}(\delta_{1x2} \epsilon_{1x3} + \delta_{2x2} \epsilon_{2x3} + \delta_{3x2} \epsilon_{3x3})",
        r"\frac{1}{3} (\epsilon_{1x1} + \epsilon_{2x1} + \epsilon_{3x1})",
        r"\frac{1}{3} (\epsilon_{1x2} + \epsilon_{2x2} + \epsilon_{3x2})",
        r"\frac{1}{3} (\epsilon_{1x3} + \epsilon_{2x3} + \epsilon_{3x3})",
    ],
    [
        r"\frac{1}{3}(\epsilon_{1y0} + \epsilon_{2y0} + \epsilon_{3y0})",
        r"-\frac{1}{3}(\delta_{1y3} + \delta_{2y3} + \delta_{3y3}) -\frac{1}{3}(\delta_{1y3}\epsilon_{1y2} + \delta_{2y3}\epsilon_{2y2} + \delta_{3y3}\epsilon_{3y2}) +\frac{1}{3}a\left(-\frac{1}{2}\epsilon_{1y3} + \epsilon_{2y3} - \frac{1}{2}\epsilon_{3y3}\right) +\frac{1}{3}(\delta_{1y2}\epsilon_{1y3} + \delta_{2y2}\epsilon_{2y3} + \delta_{3y2}\epsilon_{3y3})",
        r"\frac{1}{3}(\delta_{1y3}\epsilon_{1y1} + \delta_{2y3}\epsilon_{2y1} + \delta_{3y3}\epsilon_{3y1}) -\frac{a\sqrt{3}}{6}(\epsilon_{1y3} - \epsilon_{3y3}) -\frac{1}{3}(\delta_{1y1}\epsilon_{1y3} + \delta_{2y1}\epsilon_{2y3} + \delta_{3y1}\epsilon_{3y3})",
        r"\frac{1}{3}(\delta_{1y1} + \delta_{2y1} + \delta_{3y1}) -\frac{1}{3}a\left(-\frac{1}{2}\epsilon_{1y1} + \epsilon_{2y1} - \frac{1}{2}\epsilon_{3y1}\right) -\frac{1}{3}(\delta_{1y2}\epsilon_{1y1} + \delta_{2y2}\epsilon_{2y1} + \delta_{3y2}\epsilon_{3y1}) +\frac{a\sqrt{3}}{6}(\epsilon_{1y2} - \epsilon_{3y2}) +\frac{1}{3}(\delta_{1y1}\epsilon_{1y2} + \delta_{2y1}\epsilon_{2y2} + \delta_{3y1}\epsilon_{3y2})",
        r"-\frac{1}{3}(\delta_{1y2} + \delta_{2y2} + \delta_{3y2}) -\frac{1}{3} a \left(-\frac{1}{2} \epsilon_{1y2} + \epsilon_{2y2} - \frac{1}{2} \epsilon_{3y2}\right) -\frac{1}{3}(\delta_{1y2}\epsilon_{1y2} + \delta_{2y2}\epsilon_{2y2} + \delta_{3y2}\epsilon_{3y2}) -\frac{1}{3}(\delta_{1y3}\epsilon_{1y3} + \delta_{2y3}\epsilon_{2y3} + \delta_{3y3}\epsilon_{3y3})",
        r"-\frac{a\sqrt{3}}{6} \left(\frac{1}{2} \epsilon_{1y1} - \frac{1}{2} \epsilon_{3y1}\right) -\frac{1}{3}(\delta_{1y1}\epsilon_{1y1} + \delta_{2y1}\epsilon_{2y1} + \delta_{3y1}\epsilon_{3y1}) -\frac{1}{3}(\delta_{1y3}\epsilon_{1y3} + \delta_{2y3}\epsilon_{2y3} + \delta_{3y3}\epsilon_{3y3})",
        r"-\frac{1}{3}(\delta_{1y2} + \delta_{2y2} + \delta_{3y2}) -\frac{a\sqrt{3}}{6} (\epsilon_{1y1} - \epsilon_{3y1}) -\frac{1}{3}(\delta_{1y1}\epsilon_{1y1} + \delta_{2y1}\epsilon_{2y1} + \delta_{3y1}\epsilon_{3y1}) -\frac{1}{3} a \left(-\frac{1}{2} \epsilon_{1y2} + \epsilon_{2y2} - \frac{1}{2} \epsilon_{3y2}\right) -\frac{1}{3}(\delta_{1y2}\epsilon_{1y2} + \delta_{2y2}\epsilon_{2y2} + \delta_{3y2}\epsilon_{3y2})",
        r"\frac{1}{3}(\delta_{1y1} + \delta_{2y1} + \delta_{3y1}) + \frac{1}{3} a(-\frac{1}{2} \epsilon_{1y1} + \epsilon_{2y1} - \frac{1}{2} \epsilon_{3y1}) + \frac{1}{3}(\delta_{1y2} \epsilon_{1y1} + \delta_{2y2} \epsilon_{2y1} + \delta_{3y2} \epsilon_{3y1}) + \frac{a\sqrt{3}}{6} (\epsilon_{1y2} - \epsilon_{3y2}) + \frac{1}{3}(\delta_{1y1} \epsilon_{1y2} + \delta_{2y1} \epsilon_{2y2} + \delta_{3y1} \epsilon_{3y2})",
        r"\frac{1}{3}(\delta_{1y3} \epsilon_{1y1} + \delta_{2y3} \epsilon_{2y1} + \delta_{3y3} \epsilon_{3y1}) + \frac{a\sqrt{3}}{6} (\epsilon_{1y3} - \epsilon_{3y3}) + \frac{1}{3}(\delta_{1y1} \epsilon_{1y3} + \delta_{2y1} \epsilon_{2y3} + \delta_{3y1} \epsilon_{3y3})",
        r"\frac{1}{3}(\delta_{1y3} + \delta_{2y3} + \delta_{3y3}) + \frac{1}{3}(\delta_{1y3} \epsilon_{1y2} + \delta_{2y3} \epsilon_{2y2} + \delta_{3y3} \epsilon_{3y2}) + \frac{1}{3} a(-\frac{1}{2} \epsilon_{1y3} + \epsilon_{2y3} - \frac{1}{2} \epsilon_{3y3}) + \frac{1}{3}(\delta_{1y2} \epsilon_{1y3} + \delta_{2y2} \epsilon_{2y3} + \delta_{3y2} \epsilon_{3y3})",
        r"\frac{1}{3}(\epsilon_{1y1} + \epsilon_{2y1} + \epsilon_{3y1})",
        r"\frac{1}{3}(\epsilon_{1y2} + \epsilon_{2y2} + \epsilon_{3y2})",
        r"\frac{1}{3}(\epsilon_{1y3} + \epsilon_{2y3} + \epsilon_{3y3})",
    ],
    [
        r"\frac{1}{3}(\epsilon_{1z0} + \epsilon_{2z0} + \epsilon_{3z0})",
        r"\frac{1}{3}(\delta_{1z2} + \delta_{2z2} + \delta_{3z2}) - \frac{1}{3}(\delta_{1z3}\epsilon_{1z2} + \delta_{2z3}\epsilon_{2z2} + \delta_{3z3}\epsilon_{3z2}) + \frac{1}{3} a(-\frac{1}{2}\epsilon_{1z3} + \epsilon_{2z3} - \frac{1}{2}\epsilon_{3z3}) + \frac{1}{3}(\delta_{1z2}\epsilon_{1z3} + \delta_{2z2}\epsilon_{2z3} + \delta_{3z2}\epsilon_{3z3})",
        r"-\frac{1}{3}(\delta_{1z1} + \delta_{2z1} + \delta_{3z1}) + \frac{1}{3}(\delta_{1z3}\epsilon_{1z1} + \delta_{2z3}\epsilon_{2z1} + \delta_{3z3}\epsilon_{3z1}) - \frac{a\sqrt{3}}{6}(\epsilon_{1z3} - \epsilon_{3z3}) - \frac{1}{3}(\delta_{1z1}\epsilon_{1z3} + \delta_{2z1}\epsilon_{2z3} + \delta_{3z1}\epsilon_{3z3})",
        r"-\frac{1}{3} a(-\frac{1}{2}\epsilon_{1z1} + \epsilon_{2z1} - \frac{1}{2}\epsilon_{3z1}) - \frac{1}{3}(\delta_{1z2}\epsilon_{1z1} + \delta_{2z2}\epsilon_{2z1} + \delta_{3z2}\epsilon_{3z1}) + \frac{a\sqrt{3}}{6}(\epsilon_{1z2} - \epsilon_{3z2}) + \frac{1}{3}(\delta_{1z1}\epsilon_{1z2} + \delta_{2z1}\epsilon_{2z2} + \delta_{3z1}\epsilon_{3z2})",
        r"-\frac{1}{3}(\delta_{1z3} + \delta_{2z3} + \delta_{3z3}) -\frac{1}{3}a\left(-\frac{1}{2}\epsilon_{1z2} + \epsilon_{2z2} - \frac{1}{2}\epsilon_{3z2}\right) -\frac{1}{3}(\delta_{1z2}\epsilon_{1z2} + \delta_{2z2}\epsilon_{2z2} + \delta_{3z2}\epsilon_{3z2}) -\frac{1}{3}(\delta_{1z3}\epsilon_{1z3} + \delta_{2z3}\epsilon_{2z3} + \delta_{3z3}\epsilon_{3z3})",
        r"-\frac{1}{3}(\delta_{1z3} + \delta_{2z3} + \delta_{3z3}) -\frac{a\sqrt{3}}{6}(\epsilon_{1z1} - \epsilon_{3z1}) -\frac{1}{3}(\delta_{1z1}\epsilon_{1z1} + \delta_{2z1}\epsilon_{2z1} + \delta_{3z1}\epsilon_{3z1}) -\frac{1}{3}(\delta_{1z3}\epsilon_{1z3} + \delta_{2z3}\epsilon_{2z3} + \delta_{3z3}\epsilon_{3z3})",
        r"-\frac{a\sqrt{3}}{6}(\epsilon_{1z1} - \epsilon_{3z1}) -\frac{1}{3}(\delta_{1z1}\epsilon_{1z1} + \delta_{2z1}\epsilon_{2z1} + \delta_{3z1}\epsilon_{3z1}) -\frac{1}{3}a\left(-\frac{1}{2}\epsilon_{1z2} + \epsilon_{2z2} - \frac{1}{2}\epsilon_{3z2}\right) -\frac{1}{3}(\delta_{1z2}\epsilon_{1z2} + \delta_{2z2}\epsilon_{2z2} + \delta_{3z2}\epsilon_{3z2})",
        r"\frac{1}{3}a\left(-\frac{1}{2}\epsilon_{1z1} + \epsilon_{2z1} - \frac{1}{2}\epsilon_{3z1}\right) +\frac{1}{3}(\delta_{1z2}\epsilon_{1z1} + \delta_{2z2}\epsilon_{2z1} + \delta_{3z2}\epsilon_{3z1}) +\frac{a\sqrt{3}}{6}(\epsilon_{1z2} - \epsilon_{3z2}) +\frac{1}{3}(\delta_{1z1}\epsilon_{1z2} + \delta_{2z1}\epsilon_{2z2} + \delta_{3z1}\epsilon_{3z2})",
        r"\frac{1}{3}(\delta_{1z1} + \delta_{2z1} + \delta_{3z1}) + \frac{1}{3}(\delta_{1z3}\epsilon_{1z1} + \delta_{2z3}\epsilon_{2z1} + \delta_{3z3}\epsilon_{3z1}) + \frac{a\sqrt{3}}{6}(\epsilon_{1z3} - \epsilon_{3z3}) + \frac{1}{3}(\delta_{1z1}\epsilon_{1z3} + \delta_{2z1}\epsilon_{2z3} + \delta_{3z1}\epsilon_{3z3})",
        r"\frac{1}{3}(\delta_{1z2} + \delta_{2z2} + \delta_{3z2}) + \frac{1}{3}(\delta_{1z3}\epsilon_{1z2} + \delta_{2z3}\epsilon_{2z2} + \delta_{3z3}\epsilon_{3z2}) + \frac{1}{3}a\left(-\frac{1}{2}\epsilon_{1z3} + \epsilon_{2z3} - \frac{1}{2}\epsilon_{3z3}\right) + \frac{1}{3}(\delta_{1z2}\epsilon_{1z3} + \delta_{2z2}\epsilon_{2z3} + \delta_{3z2}\epsilon_{3z3})",
        r"\frac{1}{3}(\epsilon_{1z1} + \epsilon_{2z1} + \epsilon_{3z1})",
        r"\frac{1}{3}(\epsilon_{1z2} + \epsilon_{2z2} + \epsilon_{3z2})",
        r"\frac{1}{3}(\epsilon_{1z3} + \epsilon_{2z3} + \epsilon_{3z3})",
    ],
];

/// The first- and second-order differences (term or pair, printed,
/// kinematics) of one formula of degree two.
fn poly_differences(p: &Poly, want: &Poly) -> Vec<(String, f64, f64)> {
    let mut out = differences(p, want);
    let keys: std::collections::BTreeSet<(usize, usize)> =
        p.quad.keys().chain(want.quad.keys()).copied().collect();
    for key in keys {
        let a = p.quad.get(&key).copied().unwrap_or(0.0);
        let b = want.quad.get(&key).copied().unwrap_or(0.0);
        if !same(a, b) {
            out.push((format!("{}*{}", term_name(key.0), term_name(key.1)), a, b));
        }
    }
    out
}

/// The one slip of Table A4-2: B5's inner halves (A5 and C6 have the same
/// term without them, as the kinematics does).
const SLIP_A4_2: (usize, usize, &str, &str) = (
    1,
    5,
    r"\left(\frac{1}{2} \epsilon_{1y1} - \frac{1}{2} \epsilon_{3y1}\right)",
    r"(\epsilon_{1y1} - \epsilon_{3y1})",
);

#[test]
fn table_a4_2_against_the_simulated_sensors() {
    // Table A4-2 keeps the products of a location error with a sensitivity
    // (delta*epsilon), so every first and second derivative is compared.
    // Unlike Table A2-2 it follows A1-13's centripetal sign.
    for r in [R, 1.5] {
        let kin = kinematic_poly(r, 1.0);
        let flipped = kinematic_poly(r, -1.0);
        for (t, formulas) in TABLE_A4_2.iter().enumerate() {
            for (k, text) in formulas.iter().enumerate() {
                let name = format!("{}{k}", ["A", "B", "C"][t]);
                let printed = parse_as(text, r, true);
                assert!(
                    printed.phantoms.is_empty(),
                    "{name}: {:?}",
                    printed.phantoms
                );
                let want = &kin[3 + t][k];
                let slipped = (t, k) == (SLIP_A4_2.0, SLIP_A4_2.1);
                assert_eq!(
                    !poly_differences(&printed, want).is_empty(),
                    slipped,
                    "{name}: {:?}",
                    poly_differences(&printed, want)
                );
                if slipped {
                    assert_eq!(text.matches(SLIP_A4_2.2).count(), 1);
                    let fixed = parse_as(&text.replace(SLIP_A4_2.2, SLIP_A4_2.3), r, true);
                    assert!(poly_differences(&fixed, want).is_empty(), "{name}");
                }
                if (4..=9).contains(&k) {
                    assert!(
                        !poly_differences(&printed, &flipped[3 + t][k]).is_empty(),
                        "{name}: the sign should matter"
                    );
                }
            }
        }
    }
}

/// A numeric reader of the appendix's equations of motion: `R_x`,
/// `\dot{\omega}_x`, `\omega_x` (`^2`), `A_{x1}` (a reading),
/// `\dot{\Omega}_x`, `\Omega_x`, numbers, `r`, `\frac`, `\sqrt`, brackets.
struct Num<'a, F: Fn(&str) -> f64> {
    s: &'a [u8],
    pos: usize,
    var: F,
}

impl<F: Fn(&str) -> f64> Num<'_, F> {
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
    fn expr(&mut self) -> f64 {
        let mut sign = if self.eat("-") {
            -1.0
        } else {
            self.eat("+");
            1.0
        };
        let mut v = 0.0;
        loop {
            v += sign * self.term();
            sign = match self.peek() {
                Some(b'+') => 1.0,
                Some(b'-') => -1.0,
                _ => return v,
            };
            self.pos += 1;
        }
    }
    fn term(&mut self) -> f64 {
        let mut v = self.factor();
        while matches!(
            self.peek(),
            Some(b'\\' | b'(' | b'r' | b'R' | b'A' | b'0'..=b'9')
        ) {
            v *= self.factor();
        }
        v
    }
    fn name(&mut self, prefix: &str) -> f64 {
        // `_x`, `_{x1}`: the subscript, then an optional `^2`.
        assert!(self.eat("_"));
        let sub = if self.eat("{") {
            let start = self.pos;
            while self.s[self.pos] != b'}' {
                self.pos += 1;
            }
            let sub = String::from_utf8(self.s[start..self.pos].to_vec()).unwrap();
            self.pos += 1;
            sub
        } else {
            self.pos += 1;
            (self.s[self.pos - 1] as char).to_string()
        };
        let v = (self.var)(&format!("{prefix}{sub}"));
        if self.eat("^2") {
            v * v
        } else {
            v
        }
    }
    fn factor(&mut self) -> f64 {
        if self.eat(r"\frac{") {
            let n = self.expr();
            assert!(self.eat("}{"));
            let d = self.expr();
            assert!(self.eat("}"));
            return n / d;
        }
        if self.eat(r"\sqrt{") {
            let n = self.expr();
            assert!(self.eat("}"));
            return n.sqrt();
        }
        if self.eat("(") {
            let v = self.expr();
            assert!(self.eat(")"));
            return v;
        }
        for (token, prefix) in [
            (r"\dot{\omega}", "wd"),
            (r"\dot{\Omega}", "Wd"),
            (r"\omega", "w"),
            (r"\Omega", "W"),
            ("R", "R"),
            ("A", "A"),
        ] {
            if self.eat(token) {
                return self.name(prefix);
            }
        }
        if self.eat(r"\sigma") {
            // `\sigma^2(\epsilon_1)`, `\sigma (\delta)`: a tolerance.
            let squared = self.eat("^2");
            assert!(self.eat("("));
            let v = if self.eat(r"\epsilon_") {
                self.pos += 1;
                (self.var)(&format!("s_e{}", self.s[self.pos - 1] as char))
            } else {
                assert!(self.eat(r"\delta"));
                (self.var)("s_d")
            };
            assert!(self.eat(")"));
            return if squared { v * v } else { v };
        }
        if self.eat("r") {
            let r = (self.var)("r");
            return if self.eat("^2") { r * r } else { r };
        }
        let start = self.pos;
        while self.pos < self.s.len() && self.s[self.pos].is_ascii_digit() {
            self.pos += 1;
        }
        assert!(self.pos > start, "unexpected text at {start}");
        std::str::from_utf8(&self.s[start..self.pos])
            .unwrap()
            .parse()
            .unwrap()
    }
}

fn number(text: &str, var: impl Fn(&str) -> f64) -> f64 {
    let mut n = Num {
        s: text.as_bytes(),
        pos: 0,
        var,
    };
    let v = n.expr();
    assert_eq!(n.peek(), None, "trailing text in {text}");
    v
}

/// A2-1..A2-9 as printed (lines 1819-1835): (sensor, right-hand side).
const A2_1_TO_9: [(&str, &str); 9] = [
    (
        "x1",
        r"R_x - \frac{\sqrt{3}}{2} r (\omega_y^2 + \omega_z^2) + \frac{1}{2} r (\dot{\omega}_z - \omega_x \omega_y)",
    ),
    ("x2", r"R_x - r (\dot{\omega}_z - \omega_x \omega_y)"),
    (
        "x3",
        r"R_x + \frac{\sqrt{3}}{2} r (\omega_y^2 + \omega_z^2) + \frac{1}{2} r (\dot{\omega}_z - \omega_x \omega_y)",
    ),
    (
        "y1",
        r"R_y + \frac{\sqrt{3}}{2} r (\dot{\omega}_z + \omega_x \omega_y) + \frac{1}{2} r (\omega_x^2 + \omega_z^2)",
    ),
    ("y2", r"R_y + r (\omega_x^2 + \omega_z^2)"),
    (
        "y3",
        r"R_y - \frac{\sqrt{3}}{2} r (\dot{\omega}_z + \omega_x \omega_y) + \frac{1}{2} r (\omega_x^2 + \omega_z^2)",
    ),
    (
        "z1",
        r"R_z - \frac{\sqrt{3}}{2} r (\dot{\omega}_y - \omega_x \omega_z) - \frac{1}{2} r (\dot{\omega}_x + \omega_y \omega_z)",
    ),
    ("z2", r"R_z + r (\dot{\omega}_x + \omega_y \omega_z)"),
    (
        "z3",
        r"R_z + \frac{\sqrt{3}}{2} r (\dot{\omega}_y - \omega_x \omega_z) - \frac{1}{2} r (\dot{\omega}_x + \omega_y \omega_z)",
    ),
];

/// A2-10..A2-12 as printed (lines 1839-1849): (left, right).
const A2_10_TO_12: [(&str, &str); 3] = [
    (
        r"\dot{\Omega}_z",
        r"\frac{A_{x1} + A_{x3} - 2A_{x2}}{6r} + \frac{A_{y1} - A_{y3}}{2\sqrt{3} r}",
    ),
    (
        r"\dot{\Omega}_y + \Omega_x \Omega_z",
        r"\frac{A_{z3} - A_{z1}}{\sqrt{3} r}",
    ),
    (
        r"\dot{\Omega}_x - \Omega_y \Omega_z",
        r"\frac{2A_{z2} - A_{z1} - A_{z3}}{r}",
    ),
];

/// A few general motions (every component non-zero): (a0, wdot, w).
fn motions() -> Vec<(Vec3, Vec3, Vec3)> {
    vec![
        (
            Vec3::new(812.0, -377.0, 1550.0),
            Vec3::new(1807.0, -944.0, 2501.0),
            Vec3::new(21.0, -17.5, 30.25),
        ),
        (
            Vec3::new(-90.0, 410.0, 33.0),
            Vec3::new(-300.0, 1200.0, -750.0),
            Vec3::new(-8.0, 12.5, 4.0),
        ),
    ]
}

/// The variables of a motion for [`number`]: R, wdot, w, and (for the
/// combinations) the readings `A_{d c}` of ideal sensors with centripetal
/// sign `sign`, the estimates W = w.
fn variables(m: &(Vec3, Vec3, Vec3), r: f64, sign: f64) -> impl Fn(&str) -> f64 {
    let (a0, wdot, w) = *m;
    let q = readings_with(&[[0.0; 7]; 9], r, a0, wdot, w, sign);
    move |name: &str| {
        let axis = |c: u8| (c - b'x') as usize;
        let b = name.as_bytes();
        match name {
            "r" => r,
            _ if name.starts_with("wd") || name.starts_with("Wd") => wdot[axis(b[2])],
            _ if name.starts_with('w') || name.starts_with('W') => w[axis(b[1])],
            _ if name.starts_with('R') => a0[axis(b[1])],
            _ if name.starts_with('A') => q[row(axis(b[1]) + 1, (b[2] - b'0') as usize)],
            _ => panic!("no variable {name}"),
        }
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn a2_1_to_a2_9_give_the_clusters_positions_but_a2_5_the_wrong_sign() {
    // Each printed signal against the reading of an ideal sensor at the
    // positions of Figure A2-1 (this file's `clusters`): all follow A1-13
    // but A2-5, whose centripetal term has A-1..A-3's sign (y2 sits at
    // (0, r, 0), where a_y = R_y - r (wx^2 + wz^2)).
    for m in motions() {
        for (sign, expect_y2) in [(1.0, false), (-1.0, true)] {
            let vars = variables(&m, R, sign);
            for (sensor, rhs) in A2_1_TO_9 {
                let printed = number(rhs, &vars);
                let d = (sensor.as_bytes()[0] - b'x') as usize;
                let c = (sensor.as_bytes()[1] - b'0') as usize;
                let (a0, wdot, w) = m;
                let reading = readings_with(&[[0.0; 7]; 9], R, a0, wdot, w, sign)[row(d + 1, c)];
                let agree = close(printed, reading);
                if sensor == "y2" {
                    assert_eq!(agree, expect_y2, "A2-5 ({sign})");
                } else if sign > 0.0 {
                    assert!(agree, "{sensor}: {printed} against {reading}");
                }
            }
        }
    }
}

#[test]
fn a2_10_holds_a2_11_and_a2_12_carry_the_flipped_products_and_a2_12_a_factor_3() {
    for m in motions() {
        let (_, wdot, w) = m;
        let kin = variables(&m, R, 1.0);
        let flip = variables(&m, R, -1.0);
        // A2-10: wdot_z exactly, whatever the sign.
        let (l, rhs) = A2_10_TO_12[0];
        assert!(close(number(l, &kin), number(rhs, &kin)));
        assert!(close(number(l, &flip), number(rhs, &flip)));
        // A2-11: with A1-13 the right side is wdot_y - wx wz; the printed
        // left side `+ Omega_x Omega_z` is A-1..A-3's sign.
        let (l, rhs) = A2_10_TO_12[1];
        assert!(!close(number(l, &kin), number(rhs, &kin)));
        assert!(close(wdot.y - w.x * w.z, number(rhs, &kin)));
        assert!(close(number(l, &flip), number(rhs, &flip)));
        // A2-12: the right side over r is three times the signal; over 3r
        // it is wdot_x + wy wz (A1-13) or the printed left side (flipped).
        let (l, rhs) = A2_10_TO_12[2];
        let over_3r = rhs.replace("}{r}", "}{3r}");
        assert!(!close(number(l, &flip), number(rhs, &flip)));
        assert!(close(3.0 * number(l, &flip), number(rhs, &flip)));
        assert!(close(number(l, &flip), number(&over_3r, &flip)));
        assert!(close(wdot.x + w.y * w.z, number(&over_3r, &kin)));
    }
}

/// nap-core's coefficients of a package with every error term non-zero
/// (products included): a fixed pseudo-random set of the report's sizes.
fn all_errors(layout: Layout, arms: Arms) -> ErrorTerms {
    let mut t = ErrorTerms::perfect_of(layout, arms);
    let mut x = 0.37f64;
    for (s, row) in t.rows.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            x = (x * 9301.0 + 49297.0) % 233280.0 / 233280.0;
            let scale = match c {
                0 => G,
                1..=3 => 0.05,
                _ => 0.02,
            };
            *v = (2.0 * x - 1.0) * scale * (1.0 + s as f64 / 9.0);
        }
    }
    t
}

#[test]
fn nap_core_333_coefficients_are_the_simulated_ones() {
    // nap-core's exact model of the 3-3-3 layout (its positions and
    // combination) against this file's simulation, every error term
    // non-zero, products included.
    let t = all_errors(Layout::of(Builtin::Coplanar333), Arms::equal(R));
    let ours = Coefficients::from_error_terms(&t, Model::Exact);
    let sim = coefficients(&t.rows, R);
    let p = Layout::coplanar_333().package(&Arms::equal(R)).unwrap();
    for c in 0..6 {
        for k in 0..13 {
            // Ours holds the nominal products too (Q_x's wy*wz, Q_y's wx*wz).
            let want = sim[c][k] + p.nominal()[c][k];
            assert!(
                (ours.rows[c][k] - want).abs() < 1e-12 * (1.0 + want.abs()),
                "[{c}][{k}]: {} against {want}",
                ours.rows[c][k]
            );
        }
    }
}

#[test]
fn the_six_accelerometer_array_gives_a77_to_a79() {
    // Figure A-1a as A-77..A-79 need it: a triaxial cluster at the origin,
    // y and z sensors at (rho_1, 0, 0), a z sensor at (0, rho_2, 0).
    // Ideal sensors, A1-13, the differences over the arms:
    //   Q_x = (A23 - A03)/rho_2 = wdot_x + wy wz        (A-77)
    //   Q_y = -(A13 - A03)/rho_1 = wdot_y - wx wz       (A-78)
    //   Q_z = (A12 - A02)/rho_1 = wdot_z + wx wy        (A-79)
    // and nap-core's 3-2-1 layout combines them so.
    let (r1, r2) = (1.7, 2.3);
    let p = Layout::of(Builtin::Six321)
        .package(&Arms([r1, r2, r2]))
        .unwrap();
    for (a0, wdot, w) in motions() {
        let at = |pos: Vec3, axis: usize| (a0 + wdot.cross(&pos) + w.cross(&w.cross(&pos)))[axis];
        let (o, x, y) = (
            Vec3::zeros(),
            Vec3::new(r1, 0.0, 0.0),
            Vec3::new(0.0, r2, 0.0),
        );
        let q = [at(o, 0), at(o, 1), at(o, 2), at(x, 1), at(x, 2), at(y, 2)];
        let printed = [wdot.x + w.y * w.z, wdot.y - w.x * w.z, wdot.z + w.x * w.y];
        let by_hand = [(q[5] - q[2]) / r2, -(q[4] - q[2]) / r1, (q[3] - q[1]) / r1];
        let ours = p.combine(&q);
        for k in 0..3 {
            assert!(close(by_hand[k], printed[k]), "A-{}", 77 + k);
            assert!(close(ours[k], printed[k]), "A-{}", 77 + k);
            assert!(close(ours[3 + k], a0[k]));
        }
    }
}

/// Table A2-3 as printed (lines 1952-1978): sigma of A0..A12 and B0..B12
/// (the table gives none for C).
const TABLE_A2_3: [[&str; 13]; 2] = [
    [
        r"\frac{\sqrt{3}}{3r} \sigma(\epsilon_0)",
        r"\sqrt{\frac{\sigma^2(\epsilon_2)}{12} + \frac{27 \sigma^2(\epsilon_1)}{144} + \frac{\sigma^2(\delta)}{18r^2}}",
        r"\sqrt{\frac{\sigma^2(\epsilon_2)}{6} + \frac{\sigma^2(\delta)}{6r^2}}",
        r"\sqrt{\frac{\sigma^2(\epsilon_2)}{6} + \frac{\sigma^2(\delta)}{6r^2}}",
        r"\sqrt{\frac{\sigma^2(\epsilon_1)}{24} + \frac{\sigma^2(\epsilon_2)}{8} + \frac{\sigma^2(\delta)}{6r^2}}",
        r"\sqrt{\frac{\sigma^2(\epsilon_1)}{24} + \frac{\sigma^2(\epsilon_2)}{8} + \frac{\sigma^2(\delta)}{6r^2}}",
        r"\sqrt{\frac{\sigma^2(\epsilon_1)}{12} + \frac{\sigma^2(\epsilon_2)}{8} + \frac{\sigma^2(\delta)}{3r^2}}",
        r"\sqrt{\frac{27 \sigma^2(\epsilon_1)}{144} + \frac{\sigma^2(\epsilon_2)}{12} + \frac{\sigma^2(\delta)}{3r^2}}",
        r"\sqrt{\frac{\sigma^2(\epsilon_2)}{6} + \frac{\sigma^2(\delta)}{6r^2}}",
        r"\sqrt{\frac{\sigma^2(\epsilon_2)}{6} + \frac{\sigma^2(\delta)}{6r^2}}",
        r"\sqrt{\frac{\sigma(\epsilon_1)}{6r^2} + \frac{\sigma^2(\epsilon_2)}{6r^2}}",
        r"\sqrt{\frac{\sigma(\epsilon_1)}{6r^2} + \frac{\sigma(\epsilon_2)}{6r^2}}",
        r"\sqrt{\frac{\sigma(\epsilon_1)}{6r^2} + \frac{\sigma(\epsilon_2)}{6r^2}}",
    ],
    [
        r"\frac{\sqrt{6}}{3r} \sigma (\epsilon_0)",
        r"\sqrt{\frac{\sigma^2 (\epsilon_1)}{2} + \frac{2 \sigma^2 (\delta)}{3r^2}}",
        r"\sqrt{\frac{\sigma^2 (\epsilon_1)}{6} + \frac{2 \sigma^2 (\delta)}{3r^2}}",
        r"\frac{\sqrt{6}}{3} \sigma (\epsilon_2)",
        r"\sqrt{\frac{\sigma^2 (\epsilon_2)}{6} + \frac{2 \sigma^2 (\delta)}{3r^2}}",
        r"\frac{1}{\sqrt{2}} \sigma (\epsilon_2)",
        r"\sqrt{\frac{\sigma^2 (\epsilon_2)}{2} + \frac{2 \sigma^2 (\delta)}{3r}}",
        r"\frac{\sqrt{6}}{3} \sigma (\epsilon_2)",
        r"\sqrt{\frac{\sigma^2 (\epsilon_1)}{6} + \frac{2 \sigma^2 (\delta)}{3r^2}}",
        r"\sqrt{\frac{\sigma^2(\epsilon_1)}{6} + \frac{2\sigma^2(\delta)}{3r^2}}",
        r"\frac{\sqrt{6}}{3r} \sigma(\epsilon_2)",
        r"\frac{\sqrt{6}}{3r} \sigma(\epsilon_2)",
        r"\frac{\sqrt{6}}{3r} \sigma(\epsilon_1)",
    ],
];

/// Table A2-4 as printed (lines 1989-2031): A0, B0, C0 in rad/s^2, the
/// others in per cent (per inch for 10..12).
const TABLE_A2_4: [[f64; 13]; 3] = [
    [
        55.7, 2.34, 1.23, 1.23, 1.48, 1.48, 1.80, 2.17, 1.23, 1.23, 0.60, 0.60, 0.60,
    ],
    [
        78.8, 3.54, 2.05, 2.45, 1.24, 2.12, 2.13, 2.45, 3.54, 2.05, 0.61, 0.61, 1.02,
    ],
    [
        78.8, 3.54, 2.05, 2.45, 2.13, 1.22, 2.46, 2.45, 2.05, 3.54, 0.61, 0.61, 1.02,
    ],
];

/// The example's tolerances (Table A2-4): 1 g, 5 %, 3 %, 0.01 in at r = 4 in.
fn example() -> Tolerances {
    Tolerances::uniform_of(
        Layout::of(Builtin::Coplanar333),
        SensorTolerance::APPENDIX_A,
        Arms::equal(R),
    )
}

/// The standard deviation of a linear formula for independent terms with
/// the sigmas `sigma` (flat order).
fn spread(p: &Poly, sigma: &[f64]) -> f64 {
    p.grad
        .iter()
        .map(|(&i, g)| (g * sigma[i]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// A value in Table A2-4's unit.
fn in_table_units(k: usize, v: f64) -> f64 {
    if k == 0 {
        v
    } else {
        100.0 * v
    }
}

/// True when `v` rounds to the printed value at its printed precision.
fn rounds_to(v: f64, printed: f64) -> bool {
    let digits = if printed >= 10.0 { 1 } else { 2 };
    let f = 10f64.powi(digits);
    ((v * f).round() / f - printed).abs() < 1e-9
}

/// The tolerances of Table A2-4 by name, for [`number`].
fn example_sigma(name: &str) -> f64 {
    match name {
        "r" => R,
        "s_e0" => G,
        "s_e1" => 0.05,
        "s_e2" => 0.03,
        "s_d" => 0.01,
        _ => panic!("no variable {name}"),
    }
}

/// Table A2-3's formulas with the squares they lost put back (A10..A12:
/// `sigma` for `sigma^2` over `6r^2`; B6: `3r` for `3r^2`), as the printed
/// values were evidently computed.
fn with_squares(t: usize, k: usize) -> String {
    TABLE_A2_3[t][k]
        .replace(r"\sigma(\epsilon_1)}{6r^2}", r"\sigma^2(\epsilon_1)}{6r^2}")
        .replace(r"\sigma(\epsilon_2)}{6r^2}", r"\sigma^2(\epsilon_2)}{6r^2}")
        .replace(r"(\delta)}{3r}}", r"(\delta)}{3r^2}}")
}

/// Monte Carlo draws and seed of the table.
const DRAWS: usize = 100_000;
const SEED: u64 = 1;

#[test]
fn table_a2_3_and_a2_4_against_the_propagation() {
    let tol = example();
    let sigma = tol.sigmas();
    let fo = first_order(&tol, Model::Exact).unwrap();
    let so = second_order(&tol, Model::Exact).unwrap();
    let (fo_sd, so_sd) = (fo.sds(), so.sds());
    let printed = table_a2_2(false, R);
    let fixed = table_a2_2(true, R);
    let name = |t: usize, k: usize| format!("{}{k}", ["A", "B", "C"][t]);
    // Which printed values each way reproduces (rounded as printed).
    let mut ours_off = Vec::new();
    let mut a2_3_off = Vec::new();
    let mut a2_2_off = Vec::new();
    for t in 0..3 {
        for k in 0..13 {
            let (c, j) = (SIGNAL[t], regressor_of(t, k));
            let value = TABLE_A2_4[t][k];
            // Ours, first order, is the repaired Table A2-2 propagated by
            // hand; the second order adds the delta*epsilon products.
            let ours = fo_sd.rows[c][j];
            assert!(same(ours, spread(&fixed[t][k], &sigma)), "{}", name(t, k));
            let exact = so_sd.rows[c][j];
            assert!(
                exact >= ours && exact - ours < 1e-3 * ours,
                "{}",
                name(t, k)
            );
            if !rounds_to(in_table_units(k, ours), value) {
                ours_off.push(name(t, k));
            }
            if !rounds_to(in_table_units(k, spread(&printed[t][k], &sigma)), value) {
                a2_2_off.push(name(t, k));
            }
            if t < 2
                && !rounds_to(
                    in_table_units(k, number(TABLE_A2_3[t][k], example_sigma)),
                    value,
                )
            {
                a2_3_off.push(name(t, k));
            }
        }
    }
    // The kinematics reproduces 31 of the 39 printed values. The eight it
    // does not: A1, A6, A7, B5, B6, C5, C6 were computed from slipped
    // formulas (A1, B5, B6, C5 from the printed Table A2-2, A6 from the
    // printed Table A2-3), A7 and C6 follow from no formula printed, and
    // A12 repeats A10's value, though Rz reaches the x and y sensors only
    // through their cross-axis sensitivity.
    assert_eq!(ours_off, ["A1", "A6", "A7", "A12", "B5", "B6", "C5", "C6"]);
    assert_eq!(a2_2_off, ["A6", "A7", "A12", "B3", "C6"]);
    assert_eq!(a2_3_off, ["A1", "A7", "A10", "A11", "A12", "B6", "B8"]);
    // Four formulas of Table A2-3 are not even dimensionally consistent:
    // A10..A12 put sigma(e) where its square belongs, B6 divides a squared
    // length by r. With the squares back A10, A11 and B6 give the printed
    // values, and A12 gives A10's 0.595 (the printed 0.60, against the
    // kinematics' 0.433).
    for (t, k) in [(0, 10), (0, 11), (0, 12), (1, 6)] {
        let repaired = number(&with_squares(t, k), example_sigma);
        assert!(
            rounds_to(in_table_units(k, repaired), TABLE_A2_4[t][k]),
            "{}",
            name(t, k)
        );
        assert!(!rounds_to(
            in_table_units(k, number(TABLE_A2_3[t][k], example_sigma)),
            TABLE_A2_4[t][k]
        ));
    }
    // The example's first line, A0 = 55.7 rad/s^2 and B0 = C0 = 78.8: the
    // biases of the six sensors of A2-10 (sqrt3/(3r) sigma(e0)) and of the
    // three z sensors of A2-11 (sqrt6/(3r) sigma(e0)).
    assert!(same(fo_sd.rows[2][0], 3f64.sqrt() / (3.0 * R) * G));
    assert!(same(fo_sd.rows[1][0], 6f64.sqrt() / (3.0 * R) * G));
    assert!(same(fo_sd.rows[0][0], 6f64.sqrt() / (3.0 * R) * G));

    let mc = monte_carlo(&tol, Model::Exact, DRAWS, SEED).unwrap();
    check_doc(&table(&printed, &sigma, &fo, &so, &mc));
}

fn table(
    printed: &[Vec<Poly>],
    sigma: &[f64],
    fo: &nap_core::uncertainty::CoefficientCovariance,
    so: &nap_core::uncertainty::CoefficientCovariance,
    mc: &nap_core::uncertainty::MonteCarlo,
) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "| coefficient | multiplies | unit | report (Table A2-4) | Table A2-3 as printed | Table A2-2 as printed, propagated | ours, first order | ours, second order (exact) | ours, Monte Carlo ({DRAWS} draws, seed {SEED}) |\n"
    ));
    out.push_str("|---|---|---|---|---|---|---|---|---|\n");
    let regressors = [
        "1", "wdot_x", "wdot_y", "wdot_z", "wx²", "wy²", "wz²", "wx wy", "wx wz", "wy wz", "Rx",
        "Ry", "Rz",
    ];
    for t in 0..3 {
        for k in 0..13 {
            let (c, j) = (SIGNAL[t], regressor_of(t, k));
            let i = c * 13 + j;
            let value = TABLE_A2_4[t][k];
            let unit = match k {
                0 => "rad/s²",
                10..=12 => "%/in",
                _ => "%",
            };
            let p = |v: f64| {
                let v = in_table_units(k, v);
                if k == 0 {
                    format!("{v:.2}")
                } else {
                    format!("{v:.3}")
                }
            };
            let mark = |v: f64| {
                if rounds_to(in_table_units(k, v), value) {
                    p(v)
                } else {
                    format!("**{}**", p(v))
                }
            };
            let a2_3 = if t < 2 {
                mark(number(TABLE_A2_3[t][k], example_sigma))
            } else {
                "(not printed)".to_string()
            };
            out.push_str(&format!(
                "| {}{k} | {} | {unit} | {} | {a2_3} | {} | {} | {} | {} ± {} |\n",
                ["A", "B", "C"][t],
                regressors[j],
                if value >= 10.0 {
                    format!("{value:.1}")
                } else {
                    format!("{value:.2}")
                },
                mark(spread(&printed[t][k], sigma)),
                mark(fo.sd(i).unwrap()),
                mark(so.sd(i).unwrap()),
                p(mc.estimate.sd(i).unwrap()),
                p(mc.se_sd[i]),
            ));
        }
    }
    out
}

const DOC: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../docs/VERIFICATION-APPENDIX-A2.md"
);
const BEGIN: &str = "<!-- BEGIN table generated by crates/nap-core/tests/appendix_a2.rs -->\n";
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
