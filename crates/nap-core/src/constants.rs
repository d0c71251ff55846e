//! Physical constants and numerical tolerances, named and documented in one
//! place so that no bare literal hides in the math.

/// Standard gravity in in/s^2: the report's GC (NAPLABG, NAPFLDEUL, EXPERFILE).
pub const G: f64 = 386.089;

/// Largest condition number (1-norm estimate via the explicit inverse) of
/// [A+I] that we accept. Beyond it the field correction would amplify the
/// measurement noise by more than 1e12 and the result means nothing.
pub const MAX_CONDITION: f64 = 1e12;

/// Fraction of a time step within which a requested end time counts as landing
/// on that step: an end within dt/1000 of a step counts. NAPFLDEUL used the
/// same DTIME/1000 slack (its ETIME).
pub const END_SLACK: f64 = 1e-3;

/// Relative slack, in sample intervals, allowed when a requested time lies
/// just outside the sampled record (rounding of t = start + n*dt).
pub const RECORD_SLACK: f64 = 1e-6;

/// Relative difference within which a sample interval given by the user and
/// one a file states (UDS DEL) count as the same, and within which a time
/// column's mean step counts as the interval (expfile, nap9): DEL is single
/// precision, good to about 6e-8, and a user types it to a few digits.
pub const DT_TOLERANCE: f64 = 1e-6;

/// Tolerance, in sample intervals, within which two time columns (or a time
/// column and a stated time base) count as the same instant (nap9): far
/// below any sample spacing, far above decimal rounding.
pub const TIME_SLACK: f64 = 1e-3;

/// Fraction of a sample interval by which a time stamp of a uniformly sampled
/// record may miss its place on the record's grid (naplab and napfld `--input`;
/// [`crate::decimal::UniformCheck`] and docs/FORMATS-UNIFORMITY.md). Far above
/// the rounding of stamps written to nine or more significant digits (5e-9 of
/// t: a thousandth of an interval for records of up to 2e5 samples at that
/// precision, any length in shortest round-trip form), far below a stamp moved
/// by a visible part of an interval (0.3 of one at 1 ms for a stamp 0.019
/// written as 0.0193, docs/FORMATS-UNIFORMITY.md), which would bend the
/// interpolated input without a word.
pub const UNIFORM_TOLERANCE: f64 = 1e-3;

/// Relative tolerance (of the larger |t|, at least 1 s) within which a run's
/// sample and a reference trace's sample count as the same instant (napfld
/// `--reference`): both are written in shortest round-trip form from grids
/// of the same decimals, so they agree exactly unless the grids differ.
pub const TIME_MATCH: f64 = 1e-9;

/// Largest difference, relative to the largest entry of the recomputed
/// block, that a coefficient file's `[C]`, `[D]` or `[E]` block may show
/// against the one recomputed from `[A+I]`, `[B]` and `[BI]`. Our own files
/// are written in shortest round-trip form and agree exactly; the slack
/// admits files from tools that print fewer digits or invert differently.
pub const FIELD_TOLERANCE: f64 = 1e-9;

/// Millimetres per inch (exact, by the 1959 definition of the inch).
pub const MM_PER_IN: f64 = 25.4;
