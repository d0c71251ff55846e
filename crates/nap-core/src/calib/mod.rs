//! Laboratory calibration (Section 3.3, Appendix B Section 3, Table 3-1): the
//! 78 system coefficients from calibration records, and the Table 3-1
//! campaign that produces such records.
//!
//! # The fit
//!
//! Each of the six output channels obeys its own laboratory equation
//! (Figure 3), linear in its 13 coefficients:
//!
//! ```text
//! measured_c - true_c = c0 + c1..c3 . wdot + c4..c9 . (wx^2 wy^2 wz^2 wxwy wxwz wywz)
//!                       + c10..c12 . linear acceleration
//! ```
//!
//! so a record's samples give, per channel, one row of an overdetermined
//! linear system whose matrix (the 13 *regressors*) is the same for all six
//! channels. The system is solved by orthogonal transformations only, never
//! by normal equations:
//!
//! * every record is folded, a block of rows at a time, into the triangular
//!   factor `R` (19 x 19) of the Householder QR of `[A | B]` (13 regressor
//!   columns, 6 channel columns), so that `|[A B] z| = |R z|` for every `z`:
//!   a record of any length is held in 19 x 19 numbers, and the campaign's
//!   factor is the QR of its records' stacked factors;
//! * the regressor columns are scaled per *group* (bias, angular
//!   accelerations, angular-velocity products, linear accelerations): each
//!   group by its largest column norm. That evens out the units (rad/s^2 of
//!   order 1e3, in/s^2 of order 1e3, (rad/s)^2 of order 1e2, the constant 1)
//!   without letting a column that is barely excited look as well excited
//!   as its siblings, which would hide a missing test;
//! * the scaled 13 x 13 factor is decomposed by SVD; the solution, the
//!   standard errors `sigma^2 (A^T A)^-1` and the condition number come from
//!   it, and the residuals from the channel part of `R`.
//!
//! # Identifiability
//!
//! A right singular vector whose singular value is below
//! [`MIN_RELATIVE_SINGULAR_VALUE`] times the largest is a direction of
//! coefficient space the records cannot see. Coefficient `k` is undetermined
//! when its weight in those directions (the diagonal of the projector onto
//! them) exceeds [`NULL_SUPPORT`]; the fit is then refused, naming every such
//! coefficient of all six channels and the Table 3-1 test that would determine
//! it ([`test_for_term`]). All six channels share their regressors, so they
//! share their undetermined terms.
//!
//! # Per-record fits
//!
//! Tests 2, 4 and 6 are to be run "at different frequencies" to see whether
//! the coefficients depend on frequency (Section 2.3: only constant ones are
//! compensatable). [`fit`] can also fit each record alone: the terms a record
//! determines are picked greedily in [`RECORD_PREFERENCE`] order (Table 3-1
//! read backwards: each test assumes the unknowns of the earlier ones known,
//! Test 3 "assumes AA0, etc. are known"), and the others are held at the
//! campaign's values.
//!
//! # The campaign
//!
//! [`Campaign`] lists the runs of Table 3-1 ([`PlannedRun`]) and [`simulate`]
//! runs one through the laboratory model ([`crate::lab_run`]), with optional
//! Gaussian noise on the measured channels from the small seeded generator
//! [`Normal`] (of [`crate::random`], re-exported here beside [`Noise`]).

mod campaign;
mod fit;
mod noise;

pub use crate::random::Normal;
pub use campaign::{simulate, simulate_stream, Campaign, PlannedRun};
pub use fit::{
    coefficient_unit, fit, sample_regressors, term_name, test_for_term, CalibError, Calibration,
    Record, RecordFit, EXACT_RESIDUAL, MIN_EXCITATION_RMS, MIN_RELATIVE_SINGULAR_VALUE,
    NULL_SUPPORT, RECORD_PREFERENCE, STEADY_FRACTION,
};
pub use noise::{Noise, ANGULAR_NOISE_PER_G};
