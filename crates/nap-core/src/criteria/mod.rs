//! Head injury criteria from corrected head kinematics: HIC15 and HIC36, the
//! 3 ms clip, peaks, BrIC and DAMAGE, the mapping of a package's axes to the
//! SAE J211 head axes, the transfer of linear acceleration to another point
//! of the head, and the one-row [`Summary`] napinj writes.
//!
//! Every function is pure, works on slices and names a bad sample by its
//! 0-based index (the caller turns it into `path:line`). Units: linear
//! acceleration in g for HIC, the clip and the linear peak (the trace files'
//! unit); angular acceleration in rad/s^2, angular velocity in rad/s, times
//! in s; [`point_acceleration`] works in any consistent units (the toolchain
//! uses in/s^2, rad/s^2, rad/s and inches). Criteria are computed in the SAE
//! J211 head axes: x forward, y right, z down ([`Frame`] maps a package
//! mounted another way).
//!
//! Each criterion's formula, source and tests are in its own file and in
//! docs/CRITERIA.md.

mod a3ms;
mod bric;
mod damage;
mod frame;
mod hic;
mod peaks;
mod summary;
mod transfer;

pub use a3ms::{a3ms, A3MS_CLIP};
pub use bric::{bric, BricSet};
pub use damage::{damage, Damage, DamageModel};
pub use frame::{Frame, FrameError, ORTHONORMAL_TOL};
pub use hic::{hic, Hic, HIC15_WINDOW, HIC36_WINDOW};
pub use peaks::{peak_abs, peak_magnitude, Peak};
pub use summary::{
    summarize, Column, ColumnUnit, Summary, SummaryOptions, COLUMNS, SUMMARY_FIELDS, VALUES,
};
pub use transfer::{at_point, point_acceleration};

use crate::filter::UniformityError;
use thiserror::Error;

/// Why a criterion cannot be computed from a record.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CriteriaError {
    /// The time stamps are not a uniform grid (the index is the first bad
    /// sample).
    #[error(transparent)]
    Uniformity(#[from] UniformityError),
    /// A value is NaN or infinite.
    #[error("sample {index}: the {what} is not a finite number")]
    NotFinite {
        /// 0-based index of the sample.
        index: usize,
        /// Which quantity.
        what: &'static str,
    },
    /// Two columns of one record differ in length.
    #[error("{found} samples of {what} for {expected} time stamps")]
    LengthMismatch {
        /// Which quantity.
        what: &'static str,
        /// Number of time stamps.
        expected: usize,
        /// Number of values.
        found: usize,
    },
    /// The record is too short for the criterion.
    #[error(
        "the record spans {duration} s in {samples} samples; {what} needs at least {min_duration} s \
         and two samples"
    )]
    TooShort {
        /// Number of samples.
        samples: usize,
        /// Its duration (s).
        duration: f64,
        /// The shortest duration accepted (s).
        min_duration: f64,
        /// Which criterion asked.
        what: &'static str,
    },
    /// A HIC window is not positive or shorter than one sample step.
    #[error("a HIC window of {window} s cannot be evaluated on a record sampled every {dt} s")]
    BadWindow {
        /// The window asked for (s).
        window: f64,
        /// The sample interval (s).
        dt: f64,
    },
    /// A name (BrIC set) is not one we know.
    #[error("unknown {what} `{name}` (expected {expected})")]
    UnknownName {
        /// What was being named.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names accepted.
        expected: &'static str,
    },
    /// A criterion's value overflowed (absurdly large input).
    #[error("{0} overflows for this record")]
    Overflow(&'static str),
}

impl CriteriaError {
    /// The 0-based index of the sample the error is about, if it is about
    /// one (a caller turns it into `path:line`). Its message then starts
    /// with `sample {index}: `.
    pub fn index(&self) -> Option<usize> {
        match self {
            CriteriaError::Uniformity(u) => u.index(),
            CriteriaError::NotFinite { index, .. } => Some(*index),
            _ => None,
        }
    }
}

/// Checks that `values` has one entry per time stamp and no NaN.
fn check_column<T>(
    times: &[f64],
    values: &[T],
    what: &'static str,
    finite: impl Fn(&T) -> bool,
) -> Result<(), CriteriaError> {
    if values.len() != times.len() {
        return Err(CriteriaError::LengthMismatch {
            what,
            expected: times.len(),
            found: values.len(),
        });
    }
    match values.iter().position(|v| !finite(v)) {
        Some(index) => Err(CriteriaError::NotFinite { index, what }),
        None => Ok(()),
    }
}
