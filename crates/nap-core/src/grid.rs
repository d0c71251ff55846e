//! The output time grid: every `dt` from `start` to `end` inclusive.

use crate::constants::END_SLACK;
use thiserror::Error;

/// A time grid that cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GridError {
    /// dt is zero, negative or not finite.
    #[error("the time step must be a finite number > 0 (got {0})")]
    BadStep(f64),
    /// start or end is not finite.
    #[error("start and end times must be finite (got {start} .. {end})")]
    NotFinite {
        /// Requested start.
        start: f64,
        /// Requested end.
        end: f64,
    },
    /// end lies before start.
    #[error("the end time {end} lies before the start time {start}")]
    EndBeforeStart {
        /// Requested start.
        start: f64,
        /// Requested end.
        end: f64,
    },
    /// More steps than can be counted.
    #[error("{0} steps are too many")]
    TooLong(f64),
}

/// Times `start + i*dt` for `i = 0..=steps`. Each time is computed from its
/// index, never accumulated, so a long record does not drift; and it is the
/// f64 nearest the *decimal* `start + i*dt` (start and dt read as the
/// decimals they print as), so that `i = 9, dt = 0.001` gives `0.009`, not
/// the `0.009000000000000001` of a floating-point product.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeGrid {
    /// First time (s).
    pub start: f64,
    /// Step (s).
    pub dt: f64,
    /// Number of steps; the grid has `steps + 1` times (unbounded for an
    /// open grid).
    pub steps: u64,
    /// An open grid runs until its input record ends.
    pub open: bool,
    /// `start` and `dt` as integers over `10^-exp` (see [`Decimal`]), when
    /// they fit.
    decimal: Option<Decimal>,
}

/// `start = s / 10^-e` and `dt = d / 10^-e` exactly, with `-22 <= e <= 0` so
/// that `10^-e` is an exact f64: then `(s + i*d) / 10^-e` is one correctly
/// rounded division while `|s + i*d| <= 2^53`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Decimal {
    s: i128,
    d: i128,
    scale: f64,
}

/// Largest integer below which every integer is an exact f64.
const EXACT_INT: i128 = 1 << 53;

/// The shortest decimal of `x` as (integer mantissa, exponent of its last
/// digit): `0.0015` -> `(15, -4)`.
fn decimal_parts(x: f64) -> Option<(i128, i32)> {
    // `{:e}` prints the shortest digits that read back to x: `1.5e-3`.
    let text = format!("{x:e}");
    let (digits, exp) = text.split_once('e')?;
    let exp: i32 = exp.parse().ok()?;
    let (int, frac) = digits.split_once('.').unwrap_or((digits, ""));
    let m: i128 = format!("{int}{frac}").parse().ok()?;
    Some((m, exp - frac.len() as i32))
}

impl Decimal {
    fn new(start: f64, dt: f64) -> Option<Decimal> {
        let (ms, es) = decimal_parts(start)?;
        let (md, ed) = decimal_parts(dt)?;
        let e = es.min(ed).min(0);
        if e < -22 {
            return None;
        }
        let up = |m: i128, from: i32| m.checked_mul(10i128.checked_pow((from - e) as u32)?);
        Some(Decimal {
            s: up(ms, es)?,
            d: up(md, ed)?,
            scale: 10f64.powi(-e),
        })
    }

    #[inline]
    fn t(&self, i: u64) -> Option<f64> {
        let p = self.d.checked_mul(i as i128)?.checked_add(self.s)?;
        (p.abs() <= EXACT_INT).then(|| p as f64 / self.scale)
    }
}

/// `x` rounded to 15 significant digits: a sample interval measured as the
/// difference of two decimal times (`0.0004 - 0.0003`) is the decimal it
/// was meant to be (`0.0001`), not that plus rounding noise in the 17th digit.
pub fn tidy_step(x: f64) -> f64 {
    format!("{x:.14e}").parse().unwrap_or(x)
}

impl TimeGrid {
    /// The grid from `start` to `end` inclusive; an end within `dt/1000` of a
    /// step counts as that step ([`END_SLACK`]).
    pub fn new(start: f64, end: f64, dt: f64) -> Result<TimeGrid, GridError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(GridError::BadStep(dt));
        }
        if !(start.is_finite() && end.is_finite()) {
            return Err(GridError::NotFinite { start, end });
        }
        if end < start {
            return Err(GridError::EndBeforeStart { start, end });
        }
        let n = ((end - start) / dt + END_SLACK).floor();
        if n.is_nan() || n >= 1e15 {
            return Err(GridError::TooLong(n));
        }
        Ok(TimeGrid {
            start,
            dt,
            steps: n as u64,
            open: false,
            decimal: Decimal::new(start, dt),
        })
    }

    /// A grid from `start` every `dt` for as long as the input lasts.
    pub fn open(start: f64, dt: f64) -> Result<TimeGrid, GridError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(GridError::BadStep(dt));
        }
        if !start.is_finite() {
            return Err(GridError::NotFinite { start, end: start });
        }
        Ok(TimeGrid {
            start,
            dt,
            steps: u64::MAX,
            open: true,
            decimal: Decimal::new(start, dt),
        })
    }

    /// Time of grid point `i`.
    #[inline]
    pub fn t(&self, i: u64) -> f64 {
        match self.decimal.and_then(|d| d.t(i)) {
            Some(t) => t,
            None => self.start + i as f64 * self.dt,
        }
    }

    /// Number of grid points of a closed grid.
    pub fn len(&self) -> u64 {
        self.steps.saturating_add(1)
    }

    /// A grid always has at least one point.
    pub fn is_empty(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_times_are_the_nearest_f64_to_the_decimal_times() {
        let g = TimeGrid::new(0.0, 0.1, 0.001).unwrap();
        assert_eq!(g.steps, 100);
        assert_eq!(g.t(9), 0.009);
        assert_eq!(g.t(37), 0.037);
        assert_eq!(g.t(100), 0.1);
        let g = TimeGrid::new(-0.01, 0.2, 0.0001).unwrap();
        assert_eq!(g.t(3), -0.0097);
        assert_eq!(g.t(100), 0.0);
        // Every time within half an ulp-ish of the product form.
        for i in 0..=g.steps {
            let naive = -0.01 + i as f64 * 0.0001;
            assert!((g.t(i) - naive).abs() <= 4.0 * f64::EPSILON * naive.abs().max(0.01));
        }
    }

    #[test]
    fn an_end_within_a_thousandth_of_a_step_counts() {
        // DESIGN: "an end within dt/1000 of a step counts".
        assert_eq!(TimeGrid::new(0.0, 0.1 - 5e-7, 0.001).unwrap().steps, 100);
        assert_eq!(TimeGrid::new(0.0, 0.1 + 5e-7, 0.001).unwrap().steps, 100);
        assert_eq!(TimeGrid::new(0.0, 0.1 - 2e-6, 0.001).unwrap().steps, 99);
        assert_eq!(TimeGrid::new(0.0, 0.0, 0.001).unwrap().len(), 1);
        assert!(TimeGrid::new(0.0, -1.0, 0.001).is_err());
        assert!(TimeGrid::new(0.0, 1.0, 0.0).is_err());
        assert!(TimeGrid::new(0.0, 1.0, f64::NAN).is_err());
    }

    #[test]
    fn awkward_steps_fall_back_to_the_product() {
        let dt = std::f64::consts::PI * 1e-3;
        let g = TimeGrid::new(0.0, 1.0, dt).unwrap();
        assert_eq!(g.t(7), 7.0 * dt);
    }

    #[test]
    fn a_measured_interval_is_tidied() {
        assert_eq!(tidy_step(0.0004 - 0.0003), 0.0001);
        assert_eq!(tidy_step(0.001), 0.001);
        assert_eq!(tidy_step(1.0 / 3.0), 0.333333333333333);
    }
}
