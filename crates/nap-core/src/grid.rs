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
/// index, never accumulated, so a long record does not drift.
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
        })
    }

    /// Time of grid point `i`.
    #[inline]
    pub fn t(&self, i: u64) -> f64 {
        self.start + i as f64 * self.dt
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
