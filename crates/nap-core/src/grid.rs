//! The output time grid: every `dt` from `start` to `end` inclusive.

use crate::constants::END_SLACK;
use crate::decimal::{Short, UniformTimes};
use thiserror::Error;

/// A time grid that cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GridError {
    /// dt is zero, negative or not finite.
    #[error("the time step must be a finite number > 0 (got {})", Short(*.0))]
    BadStep(f64),
    /// start or end is not finite.
    #[error("start and end times must be finite (got {} .. {})", Short(*start), Short(*end))]
    NotFinite {
        /// Requested start.
        start: f64,
        /// Requested end.
        end: f64,
    },
    /// end lies before start.
    #[error("the end time {} lies before the start time {}", Short(*end), Short(*start))]
    EndBeforeStart {
        /// Requested start.
        start: f64,
        /// Requested end.
        end: f64,
    },
    /// More steps than can be counted.
    #[error("{} steps are too many", Short(*.0))]
    TooLong(f64),
}

/// Times `start + i*dt` for `i = 0..=steps`, by the rule of
/// [`crate::decimal`]: each time is computed from its index, never
/// accumulated, so a long record does not drift; and it is the f64 nearest
/// the *decimal* `start + i*dt` (start and dt read as the decimals they
/// print as), so that `i = 9, dt = 0.001` gives `0.009`, not the
/// `0.009000000000000001` of a floating-point product.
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
    /// The grid's times.
    times: UniformTimes,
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
            times: UniformTimes::new(start, dt),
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
            times: UniformTimes::new(start, dt),
        })
    }

    /// Time of grid point `i`.
    #[inline]
    pub fn t(&self, i: u64) -> f64 {
        // A grid has fewer than 1e15 steps (an open one ends with its
        // record long before 2^63).
        self.times.at(i64::try_from(i).unwrap_or(i64::MAX))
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
        // An end within dt/1000 of a step counts (constants::END_SLACK).
        assert_eq!(TimeGrid::new(0.0, 0.1 - 5e-7, 0.001).unwrap().steps, 100);
        assert_eq!(TimeGrid::new(0.0, 0.1 + 5e-7, 0.001).unwrap().steps, 100);
        assert_eq!(TimeGrid::new(0.0, 0.1 - 2e-6, 0.001).unwrap().steps, 99);
        assert_eq!(TimeGrid::new(0.0, 0.0, 0.001).unwrap().len(), 1);
        assert!(TimeGrid::new(0.0, -1.0, 0.001).is_err());
        assert!(TimeGrid::new(0.0, 1.0, 0.0).is_err());
        assert!(TimeGrid::new(0.0, 1.0, f64::NAN).is_err());
    }

    #[test]
    fn awkward_steps_round_once_too() {
        // Beyond the fast path (see `decimal`): the exact decimal
        // 7 * 0.0031415926535897933, written out, parsed.
        let dt = std::f64::consts::PI * 1e-3;
        let g = TimeGrid::new(0.0, 1.0, dt).unwrap();
        assert_eq!(g.t(7), "0.0219911485751285531".parse::<f64>().unwrap());
    }
}
