//! Double-double arithmetic (about 32 significant digits) and the field
//! model's Euler integration carried in it: the check that f64 does not
//! change a conclusion of Appendix A Section 4, whose runs used "a word
//! size with about 35 significant figures" (Section 4.3).
//!
//! A [`DD`] is an unevaluated sum `hi + lo` with `|lo| <= ulp(hi)/2`; sums
//! and products are made exact with Knuth's TwoSum and the fused
//! multiply-add (Dekker's TwoProd), then renormalised (Hida, Li and Bailey,
//! "Library for double-double and quad-double arithmetic", 2000). Only what
//! the integration needs is here: `+`, `-`, `*`, and `*` by an `f64`.
//!
//! [`euler_dd`] is NAPFLDEUL (`w(n+1) = w(n) + dt * wdot(n)`, the report's
//! scheme A-25..A-30 and A-92..A-94 with the estimate taken at the step's
//! own angular velocity) with the field matrices applied in double-double:
//! the same recursion as `field::field_run` with `Method::Euler`, so that the
//! two differ only by the rounding of the arithmetic.

use crate::field::field_run;
use crate::grid::TimeGrid;
use crate::run::Method;
use crate::signal::Signal;
use crate::system::FieldMatrices;
use crate::{Vec3, Vec6};
use std::convert::Infallible;
use std::ops::{Add, Mul, Neg, Sub};

/// A double-double number `hi + lo`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DD {
    /// The leading part: the f64 nearest the value.
    pub hi: f64,
    /// The trailing part.
    pub lo: f64,
}

/// `a + b` exactly: (sum, error).
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a + b` exactly when `|a| >= |b|`.
#[inline]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// `a * b` exactly: (product, error), by the fused multiply-add.
#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl DD {
    /// The double-double of an `f64` (exact).
    pub const fn from_f64(v: f64) -> DD {
        DD { hi: v, lo: 0.0 }
    }

    /// The nearest `f64`.
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

impl Add for DD {
    type Output = DD;
    #[inline]
    fn add(self, o: DD) -> DD {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        DD { hi, lo }
    }
}

impl Neg for DD {
    type Output = DD;
    #[inline]
    fn neg(self) -> DD {
        DD {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for DD {
    type Output = DD;
    #[inline]
    fn sub(self, o: DD) -> DD {
        self + (-o)
    }
}

impl Mul for DD {
    type Output = DD;
    #[inline]
    fn mul(self, o: DD) -> DD {
        let (p, e) = two_prod(self.hi, o.hi);
        let e = e + (self.hi * o.lo + self.lo * o.hi);
        let (hi, lo) = quick_two_sum(p, e);
        DD { hi, lo }
    }
}

impl Mul<f64> for DD {
    type Output = DD;
    #[inline]
    fn mul(self, o: f64) -> DD {
        self * DD::from_f64(o)
    }
}

/// The six angular-velocity products of [`crate::omega_products`] in
/// double-double.
fn products(w: &[DD; 3]) -> [DD; 6] {
    [
        w[0] * w[0],
        w[1] * w[1],
        w[2] * w[2],
        w[0] * w[1],
        w[0] * w[2],
        w[1] * w[2],
    ]
}

/// The corrected angular acceleration `[C] m - [D] p(w) - [E]` (the angular
/// rows of the field equations) in double-double.
fn angular(fm: &FieldMatrices, m: &Vec6, w: &[DD; 3]) -> [DD; 3] {
    let p = products(w);
    std::array::from_fn(|r| {
        let mut acc = DD::from_f64(-fm.e[r]);
        for c in 0..6 {
            acc = acc + DD::from_f64(fm.c[(r, c)]) * m[c];
            acc = acc - p[c] * fm.d[(r, c)];
        }
        acc
    })
}

/// The Euler field run (NAPFLDEUL) of the measured samples `m` at `times`
/// (the run's grid; each step is the difference of two grid times, as in
/// `run::Run`), from angular velocity `omega0`, in double-double: the
/// corrected angular acceleration at every sample, rounded to f64.
pub fn euler_dd(fm: &FieldMatrices, times: &[f64], m: &[Vec6], omega0: &Vec3) -> Vec<Vec3> {
    let mut w = [
        DD::from_f64(omega0.x),
        DD::from_f64(omega0.y),
        DD::from_f64(omega0.z),
    ];
    let mut out = Vec::with_capacity(m.len());
    for (i, mk) in m.iter().enumerate() {
        let wdot = angular(fm, mk, &w);
        out.push(Vec3::new(
            wdot[0].to_f64(),
            wdot[1].to_f64(),
            wdot[2].to_f64(),
        ));
        if let Some(&next) = times.get(i + 1) {
            let h = next - times[i];
            for k in 0..3 {
                w[k] = w[k] + wdot[k] * h;
            }
        }
    }
    out
}

/// A record given sample by sample at the times of a grid, for a run that
/// asks for those times only (Euler does).
struct OnGrid<'a> {
    times: &'a [f64],
    m: &'a [Vec6],
    next: usize,
}

impl Signal for OnGrid<'_> {
    type Error = Infallible;
    fn at(&mut self, t: f64) -> Result<Vec6, Infallible> {
        while self.next + 1 < self.times.len() && self.times[self.next] < t {
            self.next += 1;
        }
        Ok(self.m[self.next])
    }
}

/// The same Euler field run in f64, by `field::field_run` (what napfld
/// `--method euler` runs): the corrected angular acceleration at every
/// sample of `m` on `grid` (whose times are `times`).
pub fn euler_f64(
    fm: &FieldMatrices,
    grid: TimeGrid,
    times: &[f64],
    m: &[Vec6],
    omega0: &Vec3,
) -> Vec<Vec3> {
    let signal = OnGrid { times, m, next: 0 };
    field_run(*fm, signal, grid, Method::Euler, *omega0)
        .map(|s| match s {
            Ok(s) => s.truth.fixed_rows::<3>(0).into_owned(),
            Err(never) => match never {},
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_and_products_keep_what_f64_loses() {
        // 1 + 1e-20 - 1 is 0 in f64 and 1e-20 in double-double.
        let one = DD::from_f64(1.0);
        let tiny = DD::from_f64(1e-20);
        assert_eq!((1.0 + 1e-20) - 1.0, 0.0);
        assert_eq!((one + tiny - one).to_f64(), 1e-20);
        // (1 + 2^-30)^2 = 1 + 2^-29 + 2^-60: the last term survives.
        let a = DD::from_f64(1.0 + 2f64.powi(-30));
        let sq = a * a;
        assert_eq!(sq.hi, 1.0 + 2f64.powi(-29));
        assert_eq!(sq.lo, 2f64.powi(-60));
    }
}
