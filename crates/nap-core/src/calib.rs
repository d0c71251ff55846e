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
//! [`Normal`].

use crate::coefficients::{Channel, Coefficients, PER_CHANNEL};
use crate::constants::G;
use crate::signal::{Pulse, PulseSet};
use crate::{lab_run, SystemMatrices, TimeGrid, TraceSample, Vec3};
use nalgebra::{DMatrix, SMatrix, SVD};
use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;
use thiserror::Error;

/// Columns of the augmented least-squares matrix: the 13 regressors, then the
/// six channels' errors `measured - true`.
const COLS: usize = PER_CHANNEL + 6;

/// Rows folded into a record's triangular factor at a time: large enough that
/// the 19 rows of the factor carried along are a small overhead, small enough
/// that the block is a few tens of kilobytes.
const BLOCK_ROWS: usize = 512;

/// Smallest singular value, relative to the largest, of the group-scaled
/// regressor matrix that still counts as information (a condition number of
/// at most 1e6). Rounding-level excitation (a product `wx*wy` of 1e-16 where
/// the rig gave none) lies ten orders of magnitude below it; a rig misaligned
/// by a milliradian excites a cross term at 1e-3 and is accepted, with the
/// large standard error that it deserves.
pub const MIN_RELATIVE_SINGULAR_VALUE: f64 = 1e-6;

/// Weight (squared component) of a coefficient in the near-null right
/// singular vectors above which it is named as undetermined: a coefficient
/// with a 1 % component along a direction the records do not see moves
/// with it by that much.
pub const NULL_SUPPORT: f64 = 1e-4;

/// A record whose reference accelerations vary by less than this fraction of
/// the campaign's RMS excitation of their kind is steady: frequency 0 (the
/// "zero frequency values" of Tests 1, 3 and 5).
pub const STEADY_FRACTION: f64 = 1e-6;

/// Default ratio of angular to linear noise (rad/s^2 per g RMS) for
/// `napcal plan --noise`: the pairing 0.5 g / 50 rad/s^2 of the issue's
/// noise test. (An angular channel is a difference of two sensors divided
/// by an arm of 1.5-2.5 in, so its noise in rad/s^2 is of order 100-250
/// times the sensors' noise in g.)
pub const ANGULAR_NOISE_PER_G: f64 = 100.0;

/// Iteration limit of the SVD (nalgebra's implicit-shift QR); a 13 x 13
/// matrix converges in a few dozen.
const SVD_MAX_ITERATIONS: usize = 10_000;

/// Order in which a per-record fit takes the terms a record excites: Table
/// 3-1 read backwards (cross products of Test 5, angular accelerations of
/// Test 4, squares of Test 3, linear terms of Test 1, the bias last). A term
/// excited only in a fixed combination with an earlier one is held.
pub const RECORD_PREFERENCE: [usize; PER_CHANNEL] = [7, 8, 9, 1, 2, 3, 4, 5, 6, 10, 11, 12, 0];

/// Why no calibration could be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CalibError {
    /// No records at all.
    #[error("no calibration records")]
    NoRecords,
    /// A record without samples.
    #[error("{record}: the record has no samples")]
    EmptyRecord {
        /// Name of the record.
        record: String,
    },
    /// A sample holding NaN or an infinity.
    #[error("{record}: the sample at t = {time} s holds a value that is not finite")]
    NonFinite {
        /// Name of the record.
        record: String,
        /// Time of the sample.
        time: f64,
    },
    /// The records leave coefficients undetermined.
    #[error("{}", undetermined_message(terms, *condition))]
    Undetermined {
        /// The undetermined terms `k` (0..=12), the same for every channel.
        terms: Vec<usize>,
        /// Condition number of the group-scaled regressors.
        condition: f64,
    },
    /// The regressors or errors of a record are so large that their squares
    /// overflow.
    #[error("{record}: the values are too large to fit (their squares overflow)")]
    Overflow {
        /// Name of the record (or `the campaign`).
        record: String,
    },
    /// The SVD did not converge (it always should on finite input).
    #[error("the singular value decomposition did not converge")]
    NoConvergence,
}

impl CalibError {
    /// The report names of the undetermined coefficients, term by term and
    /// within a term in channel order (`AA7 BA7 CA7 AL7 BL7 CL7 AA8 ...`);
    /// empty for other errors.
    pub fn undetermined_names(&self) -> Vec<String> {
        match self {
            CalibError::Undetermined { terms, .. } => terms
                .iter()
                .flat_map(|&k| Channel::ALL.iter().map(move |&c| Coefficients::name(c, k)))
                .collect(),
            _ => Vec::new(),
        }
    }
}

fn undetermined_message(terms: &[usize], condition: f64) -> String {
    let mut s = format!(
        "the records do not determine {} of the 78 coefficients (condition number of the \
         scaled regressors {condition:.3e}, limit {:.0e}):",
        terms.len() * 6,
        1.0 / MIN_RELATIVE_SINGULAR_VALUE
    );
    for &k in terms {
        let names: Vec<String> = Channel::ALL
            .iter()
            .map(|&c| Coefficients::name(c, k))
            .collect();
        s += &format!("\n  {} need {}", names.join(" "), test_for_term(k));
    }
    s
}

/// The Table 3-1 test that determines term `k` of every channel (test
/// numbers and letters as in Appendix B Section 3.1: a/b/c are the x/y/z
/// inputs of Tests 1-4, and the y-z, x-z, x-y tilted axes of Tests 5-6).
pub fn test_for_term(k: usize) -> &'static str {
    match k {
        0 => "Test 1: static +-1 g along an axis, both ways (or Test 2: a linear sine)",
        1 => "Test 4a: sinusoidal rotation about x",
        2 => "Test 4b: sinusoidal rotation about y",
        3 => "Test 4c: sinusoidal rotation about z",
        4 => "Test 3a: constant angular velocity about x (at two speeds, or with Test 1)",
        5 => "Test 3b: constant angular velocity about y (at two speeds, or with Test 1)",
        6 => "Test 3c: constant angular velocity about z (at two speeds, or with Test 1)",
        7 => "Test 5c: rotation about an axis between x and y (or Test 6c, sinusoidal)",
        8 => "Test 5b: rotation about an axis between x and z (or Test 6b, sinusoidal)",
        9 => "Test 5a: rotation about an axis between y and z (or Test 6a, sinusoidal)",
        10 => "Test 1a: static +-1 g along x, both ways (or Test 2a: a linear sine along x)",
        11 => "Test 1b: static +-1 g along y, both ways (or Test 2b: a linear sine along y)",
        12 => "Test 1c: static +-1 g along z, both ways (or Test 2c: a linear sine along z)",
        _ => "no test (there are 13 terms)",
    }
}

/// What term `k` multiplies, e.g. `wx*wy`.
pub fn term_name(k: usize) -> &'static str {
    const NAMES: [&str; PER_CHANNEL] = [
        "1", "wdotx", "wdoty", "wdotz", "wx^2", "wy^2", "wz^2", "wx*wy", "wx*wz", "wy*wz", "ax",
        "ay", "az",
    ];
    NAMES.get(k).copied().unwrap_or("?")
}

/// Unit of coefficient `k` of channel `c` (angular channels in rad/s^2,
/// linear in in/s^2; `-` is dimensionless).
pub fn coefficient_unit(c: Channel, k: usize) -> &'static str {
    let angular = c.index() < 3;
    match (angular, k) {
        (true, 0) => "rad/s^2",
        (true, 1..=9) => "-",
        (true, _) => "1/in",
        (false, 0) => "in/s^2",
        (false, 1..=9) => "in",
        (false, _) => "-",
    }
}

/// The 13 regressors of a sample (Figure 3): `1, wdot x y z, wx^2 wy^2 wz^2
/// wxwy wxwz wywz, linear x y z` (linear in in/s^2).
#[inline]
pub fn sample_regressors(s: &TraceSample) -> [f64; PER_CHANNEL] {
    let p = crate::omega_products(&s.w);
    let t = &s.truth;
    [
        1.0, t[0], t[1], t[2], p[0], p[1], p[2], p[3], p[4], p[5], t[3], t[4], t[5],
    ]
}

/// Which scaling group a term belongs to: bias, angular accelerations,
/// angular-velocity products, linear accelerations.
fn group(k: usize) -> usize {
    match k {
        0 => 0,
        1..=3 => 1,
        4..=9 => 2,
        _ => 3,
    }
}

/// The triangular factor of `[A | B]`, 19 x 19.
type Factor = SMatrix<f64, COLS, COLS>;

/// Folds `rows` (each a row of `[A | B]`) into `r`: the R factor of `r`
/// stacked over the rows.
fn fold(r: &mut Factor, rows: &[[f64; COLS]]) {
    if rows.is_empty() {
        return;
    }
    let mut m = DMatrix::<f64>::zeros(COLS + rows.len(), COLS);
    m.view_mut((0, 0), (COLS, COLS)).copy_from(r);
    for (i, row) in rows.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            m[(COLS + i, j)] = *v;
        }
    }
    let f = m.qr().r();
    r.copy_from(&f.view((0, 0), (COLS, COLS)));
}

/// How one reference channel of a record varies: its standard deviation and
/// the frequency of its crossings of its mean.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Excitation {
    std: f64,
    frequency_hz: f64,
}

/// One calibration record, reduced to what the fit needs: its name, its
/// least-squares factor, its sample count and how its reference varies.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Name (a file name) used in messages and the report.
    pub name: String,
    /// The Table 3-1 test it belongs to (`2a`, ...), if known.
    pub test: Option<String>,
    /// Its excitation frequency (Hz), if known (a manifest's); otherwise the
    /// fit estimates it from the reference.
    pub frequency_hz: Option<f64>,
    samples: usize,
    r: Factor,
    excitation: [Excitation; 6],
}

impl Record {
    /// Reduces a record's samples: the reference motion in `w` and `truth`
    /// (linear in in/s^2), the package's output in `measured` (a naplab trace
    /// as read by `nap_io::TraceReader`).
    pub fn from_samples(
        name: impl Into<String>,
        samples: &[TraceSample],
    ) -> Result<Record, CalibError> {
        let name = name.into();
        if samples.is_empty() {
            return Err(CalibError::EmptyRecord { record: name });
        }
        if let Some(s) = samples.iter().find(|s| {
            !(s.time.is_finite()
                && s.w.iter().all(|v| v.is_finite())
                && s.truth.iter().all(|v| v.is_finite())
                && s.measured.iter().all(|v| v.is_finite()))
        }) {
            return Err(CalibError::NonFinite {
                record: name,
                time: s.time,
            });
        }
        let mut r = Factor::zeros();
        let mut block: Vec<[f64; COLS]> = Vec::with_capacity(BLOCK_ROWS);
        for s in samples {
            let mut row = [0.0; COLS];
            row[..PER_CHANNEL].copy_from_slice(&sample_regressors(s));
            for c in 0..6 {
                row[PER_CHANNEL + c] = s.measured[c] - s.truth[c];
            }
            block.push(row);
            if block.len() == BLOCK_ROWS {
                fold(&mut r, &block);
                block.clear();
            }
        }
        fold(&mut r, &block);
        if !r.iter().all(|v| v.is_finite()) {
            return Err(CalibError::Overflow { record: name });
        }
        let excitation = std::array::from_fn(|c| excitation(samples, c));
        Ok(Record {
            name,
            test: None,
            frequency_hz: None,
            samples: samples.len(),
            r,
            excitation,
        })
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.samples
    }
}

/// Standard deviation of reference channel `c` and the frequency of its
/// crossings of its mid-range `(max + min) / 2`: `(n - 1) / (2 (t_n - t_1))`
/// over the `n` crossings (interpolated between samples), NaN with fewer
/// than two. The mid-range of a sine is its centre as soon as the record
/// holds a whole cycle; its mean is off by the part of a cycle left over.
fn excitation(samples: &[TraceSample], c: usize) -> Excitation {
    let n = samples.len() as f64;
    let mean = samples.iter().map(|s| s.truth[c]).sum::<f64>() / n;
    let var = samples
        .iter()
        .map(|s| (s.truth[c] - mean).powi(2))
        .sum::<f64>()
        / n;
    let (lo, hi) = samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.truth[c]), hi.max(s.truth[c]))
        });
    let mid = 0.5 * (lo + hi);
    let mut first = None;
    let mut last = 0.0;
    let mut count = 0usize;
    for pair in samples.windows(2) {
        let (a, b) = (pair[0].truth[c] - mid, pair[1].truth[c] - mid);
        if (a < 0.0) != (b < 0.0) {
            let t = pair[0].time + (pair[1].time - pair[0].time) * a / (a - b);
            first.get_or_insert(t);
            last = t;
            count += 1;
        }
    }
    let frequency_hz = match first {
        Some(t1) if count >= 2 && last > t1 => (count - 1) as f64 / (2.0 * (last - t1)),
        _ => f64::NAN,
    };
    Excitation {
        std: var.sqrt(),
        frequency_hz,
    }
}

/// One record fitted alone (`napcal fit --per-record`).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordFit {
    /// The record's name.
    pub name: String,
    /// Its Table 3-1 test, if known.
    pub test: Option<String>,
    /// Its excitation frequency (Hz): given, estimated, 0 for a steady
    /// record, NaN when no estimate could be made.
    pub frequency_hz: f64,
    /// Its sample count.
    pub samples: usize,
    /// The terms `k` it determines (fitted); the others were held at the
    /// campaign's values.
    pub fitted: Vec<usize>,
    /// Coefficients: fitted ones from the record, held ones the campaign's.
    pub coefficients: Coefficients,
    /// Standard errors of the fitted coefficients, taking the held ones as
    /// exact (NaN for held ones, and when the record has no degrees of
    /// freedom left).
    pub standard_errors: [[f64; PER_CHANNEL]; 6],
    /// RMS of the record's residuals per channel (rad/s^2, in/s^2).
    pub residual_rms: [f64; 6],
}

/// The result of a calibration: the 78 coefficients and how well the
/// records determine them.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The fitted coefficients.
    pub coefficients: Coefficients,
    /// Standard error of each coefficient, `sqrt(sigma_c^2 (A^T A)^-1_kk)`
    /// with `sigma_c^2` the channel's residual variance (NaN without
    /// degrees of freedom).
    pub standard_errors: [[f64; PER_CHANNEL]; 6],
    /// RMS of the residuals per channel (rad/s^2 for the angular, in/s^2 for
    /// the linear channels).
    pub residual_rms: [f64; 6],
    /// Condition number of the group-scaled regressor matrix (shared by the
    /// six channels).
    pub condition: f64,
    /// Its singular values, largest first.
    pub singular_values: [f64; PER_CHANNEL],
    /// Number of samples over all records.
    pub samples: usize,
    /// Number of records.
    pub records: usize,
    /// The per-record fits, if asked for.
    pub per_record: Vec<RecordFit>,
}

/// A least-squares solve on a small (scaled) factor: solution, residual sum
/// of squares per channel, and the diagonal of `(A^T A)^-1`.
struct Solve {
    y: DMatrix<f64>,
    rss: [f64; 6],
    inv_diag: Vec<f64>,
}

impl Solve {
    /// Writes the solution for `terms` (row `j` of the solution is term
    /// `terms[j]`), unscaled, into `coefficients`, with standard errors from
    /// `dof` degrees of freedom.
    fn unpack(
        &self,
        terms: &[usize],
        scale: [f64; PER_CHANNEL],
        dof: usize,
        coefficients: &mut Coefficients,
        standard_errors: &mut [[f64; PER_CHANNEL]; 6],
    ) {
        let rows = coefficients.rows.iter_mut().zip(standard_errors.iter_mut());
        for (c, (row, se)) in rows.enumerate() {
            let sigma2 = if dof > 0 {
                self.rss[c] / dof as f64
            } else {
                f64::NAN
            };
            for (j, &k) in terms.iter().enumerate() {
                row[k] = self.y[(j, c)] / scale[k];
                se[k] = (sigma2 * self.inv_diag[j]).sqrt() / scale[k];
            }
        }
    }
}

fn svd(m: DMatrix<f64>) -> Result<SVD<f64, nalgebra::Dyn, nalgebra::Dyn>, CalibError> {
    SVD::try_new(m, true, true, f64::EPSILON, SVD_MAX_ITERATIONS).ok_or(CalibError::NoConvergence)
}

/// Solves `min |a y - b|` by SVD (every singular value used: the caller has
/// checked the rank), with `extra_rss` added to the residual sums (the part
/// of the residual that lies outside the factor's rows).
fn solve(a: &DMatrix<f64>, b: &DMatrix<f64>, extra_rss: [f64; 6]) -> Result<Solve, CalibError> {
    let d = svd(a.clone())?;
    let (u, v_t) = (
        d.u.as_ref().expect("u computed"),
        d.v_t.as_ref().expect("v computed"),
    );
    let s = &d.singular_values;
    let n = a.ncols();
    let mut y = DMatrix::zeros(n, 6);
    let utb = u.transpose() * b;
    for i in 0..s.len() {
        if s[i] > 0.0 {
            for k in 0..n {
                for c in 0..6 {
                    y[(k, c)] += v_t[(i, k)] * utb[(i, c)] / s[i];
                }
            }
        }
    }
    let resid = a * &y - b;
    let rss = std::array::from_fn(|c| resid.column(c).norm_squared() + extra_rss[c]);
    let inv_diag = (0..n)
        .map(|k| {
            (0..s.len())
                .map(|i| (v_t[(i, k)] / s[i]).powi(2))
                .sum::<f64>()
        })
        .collect();
    Ok(Solve { y, rss, inv_diag })
}

/// Fits the 78 coefficients to the records, and each record alone if
/// `per_record`. Refuses ([`CalibError::Undetermined`]) when the records do
/// not determine every coefficient.
pub fn fit(records: &[Record], per_record: bool) -> Result<Calibration, CalibError> {
    if records.is_empty() {
        return Err(CalibError::NoRecords);
    }
    // The campaign's factor: the QR of the records' stacked factors.
    let mut stacked = DMatrix::<f64>::zeros(COLS * records.len(), COLS);
    for (i, rec) in records.iter().enumerate() {
        stacked
            .view_mut((COLS * i, 0), (COLS, COLS))
            .copy_from(&rec.r);
    }
    let full = stacked.qr().r();
    if !full.iter().all(|v| v.is_finite()) {
        return Err(CalibError::Overflow {
            record: "the campaign".into(),
        });
    }
    let n: usize = records.iter().map(|r| r.samples).sum();

    // Group scales: the largest column norm in each group (|A e_k| = |R e_k|).
    let norms: [f64; PER_CHANNEL] = std::array::from_fn(|k| full.column(k).norm());
    let mut group_norm = [0.0f64; 4];
    for (k, v) in norms.iter().enumerate() {
        group_norm[group(k)] = group_norm[group(k)].max(*v);
    }
    let scale: [f64; PER_CHANNEL] = std::array::from_fn(|k| {
        let g = group_norm[group(k)];
        if g > 0.0 {
            g
        } else {
            1.0
        }
    });

    let a = DMatrix::from_fn(PER_CHANNEL, PER_CHANNEL, |i, k| full[(i, k)] / scale[k]);
    let b = DMatrix::from_fn(PER_CHANNEL, 6, |i, c| full[(i, PER_CHANNEL + c)]);
    // The residual outside the span of the regressors: rows 13..19 of the
    // channel columns.
    let outside: [f64; 6] = std::array::from_fn(|c| {
        (PER_CHANNEL..COLS)
            .map(|i| full[(i, PER_CHANNEL + c)].powi(2))
            .sum()
    });

    let d = svd(a.clone())?;
    let s = &d.singular_values;
    let smax = s[0];
    let condition = if s[PER_CHANNEL - 1] > 0.0 {
        smax / s[PER_CHANNEL - 1]
    } else {
        f64::INFINITY
    };
    let v_t = d.v_t.as_ref().expect("v computed");
    let null: Vec<usize> = (0..PER_CHANNEL)
        .filter(|&i| s[i] < MIN_RELATIVE_SINGULAR_VALUE * smax)
        .collect();
    if !null.is_empty() {
        let terms: Vec<usize> = (0..PER_CHANNEL)
            .filter(|&k| null.iter().map(|&i| v_t[(i, k)].powi(2)).sum::<f64>() > NULL_SUPPORT)
            .collect();
        return Err(CalibError::Undetermined { terms, condition });
    }

    let sol = solve(&a, &b, outside)?;
    let dof = n.saturating_sub(PER_CHANNEL);
    let mut coefficients = Coefficients::zero();
    let mut standard_errors = [[f64::NAN; PER_CHANNEL]; 6];
    let all: Vec<usize> = (0..PER_CHANNEL).collect();
    sol.unpack(&all, scale, dof, &mut coefficients, &mut standard_errors);
    let residual_rms = std::array::from_fn(|c| (sol.rss[c] / n as f64).sqrt());
    let singular_values = std::array::from_fn(|i| s[i]);

    let mut cal = Calibration {
        coefficients,
        standard_errors,
        residual_rms,
        condition,
        singular_values,
        samples: n,
        records: records.len(),
        per_record: Vec::new(),
    };
    if per_record {
        // RMS of the largest column of each group over the campaign: the
        // yardstick of a record's variation for its frequency estimate.
        let rms: [f64; 4] = std::array::from_fn(|g| group_norm[g] / (n as f64).sqrt());
        cal.per_record = records
            .iter()
            .map(|r| fit_record(r, &cal.coefficients, &scale, &rms))
            .collect::<Result<_, _>>()?;
    }
    Ok(cal)
}

/// The frequency of a record: given, else that of its most varying
/// reference channel (measured against the campaign's RMS of its kind), 0
/// if it does not vary.
fn record_frequency(rec: &Record, rms: &[f64; 4]) -> f64 {
    if let Some(f) = rec.frequency_hz {
        return f;
    }
    let relative = |c: usize| {
        let g = if c < 3 { rms[1] } else { rms[3] };
        if g > 0.0 {
            rec.excitation[c].std / g
        } else {
            0.0
        }
    };
    let best = (0..6)
        .max_by(|&a, &b| relative(a).total_cmp(&relative(b)))
        .unwrap_or(0);
    if relative(best) <= STEADY_FRACTION {
        0.0
    } else {
        rec.excitation[best].frequency_hz
    }
}

/// One record alone: the terms it determines (greedy in
/// [`RECORD_PREFERENCE`] order) fitted, the rest held at `campaign`.
fn fit_record(
    rec: &Record,
    campaign: &Coefficients,
    scale: &[f64; PER_CHANNEL],
    rms: &[f64; 4],
) -> Result<RecordFit, CalibError> {
    let a = DMatrix::from_fn(COLS, PER_CHANNEL, |i, k| rec.r[(i, k)] / scale[k]);
    let norms: Vec<f64> = (0..PER_CHANNEL).map(|k| a.column(k).norm()).collect();
    let floor = MIN_RELATIVE_SINGULAR_VALUE * norms.iter().cloned().fold(0.0, f64::max);
    let columns = |set: &[usize]| DMatrix::from_fn(COLS, set.len(), |i, j| a[(i, set[j])]);

    let mut fitted: Vec<usize> = Vec::new();
    for &k in &RECORD_PREFERENCE {
        if norms[k] <= floor {
            continue;
        }
        let mut trial = fitted.clone();
        trial.push(k);
        let d = svd(columns(&trial))?;
        let smin = d
            .singular_values
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        if smin >= floor {
            fitted = trial;
        }
    }
    fitted.sort_unstable();

    // Right-hand side: the channel columns less the held terms' part.
    let mut b = DMatrix::from_fn(COLS, 6, |i, c| rec.r[(i, PER_CHANNEL + c)]);
    for k in (0..PER_CHANNEL).filter(|k| !fitted.contains(k)) {
        for c in 0..6 {
            let y = campaign.rows[c][k] * scale[k];
            for i in 0..COLS {
                b[(i, c)] -= a[(i, k)] * y;
            }
        }
    }
    let sol = solve(&columns(&fitted), &b, [0.0; 6])?;
    let dof = rec.samples.saturating_sub(fitted.len());
    let mut coefficients = *campaign;
    let mut standard_errors = [[f64::NAN; PER_CHANNEL]; 6];
    sol.unpack(
        &fitted,
        *scale,
        dof,
        &mut coefficients,
        &mut standard_errors,
    );
    Ok(RecordFit {
        name: rec.name.clone(),
        test: rec.test.clone(),
        frequency_hz: record_frequency(rec, rms),
        samples: rec.samples,
        fitted,
        coefficients,
        standard_errors,
        residual_rms: std::array::from_fn(|c| (sol.rss[c] / rec.samples as f64).sqrt()),
    })
}

/// A number for the report: shortest round-trip form, `n/a` for NaN.
fn num(v: f64) -> String {
    if v.is_nan() {
        "n/a".into()
    } else {
        format!("{v:e}")
    }
}

/// A frequency for the report: plain decimal, `n/a` for NaN.
fn hz(v: f64) -> String {
    if v.is_nan() {
        "n/a".into()
    } else {
        format!("{v}")
    }
}

/// A residual RMS with its unit (linear channels also in g).
fn rms_text(c: usize, v: f64) -> String {
    if c < 3 {
        format!("{:.6e} rad/s^2", v)
    } else {
        format!("{:.6e} in/s^2 ({:.6e} g)", v, v / G)
    }
}

impl Calibration {
    /// A few lines for the terminal: records, samples, condition number and
    /// residual RMS per channel.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "fitted 78 coefficients to {} records ({} samples)\ncondition number of the scaled \
             regressors {:.4e}\nresidual RMS:",
            self.records, self.samples, self.condition
        );
        for c in Channel::ALL {
            s += &format!(
                "\n  {}  {}",
                c.prefix(),
                rms_text(c.index(), self.residual_rms[c.index()])
            );
        }
        s
    }
}

/// The report of `napcal fit --report`: per channel the residual RMS and
/// every coefficient with its standard error, the condition number, and the
/// per-record fits if they were made.
impl fmt::Display for Calibration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "# napcal calibration report")?;
        writeln!(f, "records: {}", self.records)?;
        writeln!(f, "samples: {}", self.samples)?;
        writeln!(
            f,
            "condition number of the scaled regressors: {:.4e} (shared by the six channels; \
             refused above {:.0e})",
            self.condition,
            1.0 / MIN_RELATIVE_SINGULAR_VALUE
        )?;
        let sv: Vec<String> = self
            .singular_values
            .iter()
            .map(|v| format!("{v:.4e}"))
            .collect();
        writeln!(f, "singular values (scaled): {}", sv.join(" "))?;
        for c in Channel::ALL {
            let i = c.index();
            writeln!(f)?;
            writeln!(
                f,
                "channel {}: residual RMS {}",
                c.prefix(),
                rms_text(i, self.residual_rms[i])
            )?;
            writeln!(
                f,
                "{:<6} {:<7} {:>24} {:>24} {:>8}",
                "coef", "term", "value", "stderr", "unit"
            )?;
            for k in 0..PER_CHANNEL {
                writeln!(
                    f,
                    "{:<6} {:<7} {:>24} {:>24} {:>8}",
                    Coefficients::name(c, k),
                    term_name(k),
                    num(self.coefficients.rows[i][k]),
                    num(self.standard_errors[i][k]),
                    coefficient_unit(c, k)
                )?;
            }
        }
        if !self.per_record.is_empty() {
            write_per_record(f, self)?;
        }
        Ok(())
    }
}

/// The per-record section: the records, then one table row per fitted
/// coefficient and record, sorted by coefficient and frequency.
fn write_per_record(f: &mut fmt::Formatter<'_>, cal: &Calibration) -> fmt::Result {
    writeln!(f)?;
    writeln!(
        f,
        "# per-record fits: each record alone, the terms it does not determine held at the \
         campaign values"
    )?;
    writeln!(
        f,
        "{:<28} {:<5} {:>12} {:>8}  fitted (of every channel)",
        "record", "test", "freq_hz", "samples"
    )?;
    for r in &cal.per_record {
        let terms: Vec<String> = r.fitted.iter().map(|k| format!("*{k}")).collect();
        writeln!(
            f,
            "{:<28} {:<5} {:>12} {:>8}  {}",
            r.name,
            r.test.as_deref().unwrap_or("-"),
            hz(r.frequency_hz),
            r.samples,
            terms.join(" ")
        )?;
    }
    writeln!(f)?;
    writeln!(
        f,
        "{:<6} {:<28} {:<5} {:>12} {:>24} {:>24} {:>24} {:>10}",
        "coef", "record", "test", "freq_hz", "value", "stderr", "campaign", "dev/stderr"
    )?;
    for c in Channel::ALL {
        let i = c.index();
        for k in 0..PER_CHANNEL {
            let mut rows: Vec<&RecordFit> = cal
                .per_record
                .iter()
                .filter(|r| r.fitted.contains(&k))
                .collect();
            rows.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
            for r in rows {
                let v = r.coefficients.rows[i][k];
                let se = r.standard_errors[i][k];
                let campaign = cal.coefficients.rows[i][k];
                let z = (v - campaign) / se;
                writeln!(
                    f,
                    "{:<6} {:<28} {:<5} {:>12} {:>24} {:>24} {:>24} {:>10}",
                    Coefficients::name(c, k),
                    r.name,
                    r.test.as_deref().unwrap_or("-"),
                    hz(r.frequency_hz),
                    num(v),
                    num(se),
                    num(campaign),
                    if z.is_finite() {
                        format!("{z:.2}")
                    } else {
                        "n/a".into()
                    }
                )?;
            }
        }
    }
    Ok(())
}

/// The Table 3-1 campaign: which tests, and the rig's settings. Each run is
/// one record of `duration` seconds sampled every `dt`, starting at rest
/// (Tests 3 and 5 start already spinning: a turntable is brought up to speed
/// before recording). The rotation axes pass through the package's origin
/// and gravity is left out of Tests 2-6, as Appendix B Section 3.1 assumes.
#[derive(Debug, Clone, PartialEq)]
pub struct Campaign {
    /// Which of Tests 1-6 to include.
    pub tests: [bool; 6],
    /// Sample interval (s).
    pub dt: f64,
    /// Length of each record (s).
    pub duration: f64,
    /// Test 1: the static acceleration (g), applied +- on each axis.
    pub static_g: f64,
    /// Test 2: amplitude of the linear sines (g).
    pub linear_amplitude_g: f64,
    /// Test 2: their frequencies (Hz).
    pub linear_frequencies_hz: Vec<f64>,
    /// Test 3: the turntable speeds (rad/s), each on each axis (two speeds
    /// separate the bias from the squares without Test 1).
    pub turntable_speeds: Vec<f64>,
    /// Tests 4 and 6: amplitude `a` of the angular velocity `a sin(wt)` (rad/s).
    pub rotation_amplitude: f64,
    /// Tests 4 and 6: the frequencies (Hz).
    pub rotation_frequencies_hz: Vec<f64>,
    /// Test 5: the turntable speed about the tilted axis (rad/s).
    pub tilt_speed: f64,
    /// Tests 5 and 6: the tilt `delta` of the axis (rad) from its plane's
    /// first axis (y for the y-z plane, z for x-z, x for x-y; Table 3-1).
    pub tilt: f64,
}

impl Default for Campaign {
    /// Table 3-1 with the defaults of `napcal plan`: 0.5 s records at
    /// 1 kHz; +-1 g; 10 g sines at 10, 40, 160 Hz; 20 and 40 rad/s; 10 rad/s
    /// rotation amplitude at 5, 20, 80 Hz; 30 rad/s at a 30 degree tilt.
    fn default() -> Campaign {
        Campaign {
            tests: [true; 6],
            dt: 0.001,
            duration: 0.5,
            static_g: 1.0,
            linear_amplitude_g: 10.0,
            linear_frequencies_hz: vec![10.0, 40.0, 160.0],
            turntable_speeds: vec![20.0, 40.0],
            rotation_amplitude: 10.0,
            rotation_frequencies_hz: vec![5.0, 20.0, 80.0],
            tilt_speed: 30.0,
            tilt: 30f64.to_radians(),
        }
    }
}

/// One run of the campaign: its true motion and how to file it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedRun {
    /// File-name stem, e.g. `test4b-20hz`.
    pub name: String,
    /// Table 3-1 test and letter, e.g. `4b`.
    pub test: String,
    /// What the rig does (no commas: it goes into a CSV manifest).
    pub description: String,
    /// Excitation frequency (Hz), 0 for the steady tests.
    pub frequency_hz: f64,
    /// The true accelerations (angular rad/s^2, linear g).
    pub pulses: PulseSet,
    /// The angular velocity at the start (rad/s).
    pub omega0: Vec3,
}

/// `x`, `y`, `z` for axis 0, 1, 2.
const AXES: [&str; 3] = ["x", "y", "z"];
/// Test letters a, b, c.
const LETTERS: [&str; 3] = ["a", "b", "c"];

/// A frequency or speed as a name part: `40`, `2.5`.
fn tag(v: f64) -> String {
    format!("{v}")
}

impl Campaign {
    /// The sample grid of every record.
    pub fn grid(&self) -> Result<TimeGrid, crate::GridError> {
        TimeGrid::new(0.0, self.duration, self.dt)
    }

    /// The unit vector of the tilted axis of Tests 5 and 6, letter `i`
    /// (Table 3-1): a, perpendicular to x at `delta` from y; b, perpendicular
    /// to y at `delta` from z; c, perpendicular to z at `delta` from x.
    pub fn tilted_axis(&self, i: usize) -> Vec3 {
        let (c, s) = (self.tilt.cos(), self.tilt.sin());
        match i {
            0 => Vec3::new(0.0, c, s),
            1 => Vec3::new(s, 0.0, c),
            _ => Vec3::new(c, s, 0.0),
        }
    }

    /// The runs of the campaign, in Table 3-1 order.
    pub fn runs(&self) -> Vec<PlannedRun> {
        let mut out = Vec::new();
        let planes = ["y-z", "x-z", "x-y"];
        let first_axis = ["y", "z", "x"];
        let deg = self.tilt.to_degrees();
        for axis in 0..3 {
            if !self.tests[0] {
                break;
            }
            for (sign, word) in [(1.0, "plus"), (-1.0, "minus")] {
                let mut p = PulseSet::ZERO;
                p.linear_g[axis] = Pulse::Const(sign * self.static_g);
                out.push(PlannedRun {
                    name: format!("test1{}-{word}", LETTERS[axis]),
                    test: format!("1{}", LETTERS[axis]),
                    description: format!(
                        "static {}{} g along {}",
                        if sign > 0.0 { "+" } else { "-" },
                        self.static_g,
                        AXES[axis]
                    ),
                    frequency_hz: 0.0,
                    pulses: p,
                    omega0: Vec3::zeros(),
                });
            }
        }
        for axis in 0..3 {
            for &f in self.linear_frequencies_hz.iter().filter(|_| self.tests[1]) {
                let mut p = PulseSet::ZERO;
                p.linear_g[axis] = Pulse::Sine {
                    amplitude: self.linear_amplitude_g,
                    freq_hz: f,
                    phase: 0.0,
                };
                out.push(PlannedRun {
                    name: format!("test2{}-{}hz", LETTERS[axis], tag(f)),
                    test: format!("2{}", LETTERS[axis]),
                    description: format!(
                        "linear sine {} g at {} Hz along {}",
                        self.linear_amplitude_g, f, AXES[axis]
                    ),
                    frequency_hz: f,
                    pulses: p,
                    omega0: Vec3::zeros(),
                });
            }
        }
        for axis in 0..3 {
            for &w in self.turntable_speeds.iter().filter(|_| self.tests[2]) {
                let mut omega0 = Vec3::zeros();
                omega0[axis] = w;
                out.push(PlannedRun {
                    name: format!("test3{}-{}rads", LETTERS[axis], tag(w)),
                    test: format!("3{}", LETTERS[axis]),
                    description: format!(
                        "constant angular velocity {} rad/s about {}",
                        w, AXES[axis]
                    ),
                    frequency_hz: 0.0,
                    pulses: PulseSet::ZERO,
                    omega0,
                });
            }
        }
        for axis in 0..3 {
            for &f in self
                .rotation_frequencies_hz
                .iter()
                .filter(|_| self.tests[3])
            {
                let mut p = PulseSet::ZERO;
                p.angular[axis] = self.cosine(f, 1.0);
                out.push(PlannedRun {
                    name: format!("test4{}-{}hz", LETTERS[axis], tag(f)),
                    test: format!("4{}", LETTERS[axis]),
                    description: format!(
                        "sinusoidal rotation {} sin(wt) rad/s at {} Hz about {}",
                        self.rotation_amplitude, f, AXES[axis]
                    ),
                    frequency_hz: f,
                    pulses: p,
                    omega0: Vec3::zeros(),
                });
            }
        }
        for i in (0..3).filter(|_| self.tests[4]) {
            out.push(PlannedRun {
                name: format!("test5{}", LETTERS[i]),
                test: format!("5{}", LETTERS[i]),
                description: format!(
                    "constant rotation {} rad/s about an axis in the {} plane at {} deg from {}",
                    self.tilt_speed, planes[i], deg, first_axis[i]
                ),
                frequency_hz: 0.0,
                pulses: PulseSet::ZERO,
                omega0: self.tilted_axis(i) * self.tilt_speed,
            });
        }
        for i in 0..3 {
            for &f in self
                .rotation_frequencies_hz
                .iter()
                .filter(|_| self.tests[5])
            {
                let u = self.tilted_axis(i);
                let mut p = PulseSet::ZERO;
                for (axis, slot) in p.angular.iter_mut().enumerate() {
                    if u[axis] != 0.0 {
                        *slot = self.cosine(f, u[axis]);
                    }
                }
                out.push(PlannedRun {
                    name: format!("test6{}-{}hz", LETTERS[i], tag(f)),
                    test: format!("6{}", LETTERS[i]),
                    description: format!(
                        "sinusoidal rotation {} sin(wt) rad/s at {} Hz about an axis in the {} \
                         plane at {} deg from {}",
                        self.rotation_amplitude, f, planes[i], deg, first_axis[i]
                    ),
                    frequency_hz: f,
                    pulses: p,
                    omega0: Vec3::zeros(),
                });
            }
        }
        out
    }

    /// `wdot = a w cos(wt)` times `share`, whose integral from rest is the
    /// angular velocity `a sin(wt)` of Tests 4 and 6.
    fn cosine(&self, f: f64, share: f64) -> Pulse {
        Pulse::Sine {
            amplitude: share * self.rotation_amplitude * 2.0 * PI * f,
            freq_hz: f,
            phase: FRAC_PI_2,
        }
    }
}

/// Gaussian noise on the measured channels: RMS of the linear (g) and the
/// angular (rad/s^2) channels.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Noise {
    /// Linear channels, RMS in g.
    pub linear_g: f64,
    /// Angular channels, RMS in rad/s^2.
    pub angular: f64,
}

/// A small seeded generator of standard normal numbers: SplitMix64 for the
/// uniform bits, Box-Muller for the normal pairs. Deterministic for a seed on
/// every platform, with no dependency.
#[derive(Debug, Clone)]
pub struct Normal {
    state: u64,
    spare: Option<f64>,
}

impl Normal {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Normal {
        Normal {
            state: seed,
            spare: None,
        }
    }

    /// The next 64 random bits (SplitMix64, Steele, Lea and Flood 2014).
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1): 53 random bits, never 0 (Box-Muller takes its log).
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal number.
    pub fn sample(&mut self) -> f64 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (2.0 * PI * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// Runs `run` through the laboratory model of the package `sys` on `grid`,
/// adding `noise` to the measured channels (drawn from `rng` in sample
/// order, angular x y z then linear x y z).
pub fn simulate(
    sys: &SystemMatrices,
    run: &PlannedRun,
    grid: TimeGrid,
    noise: Noise,
    rng: &mut Normal,
) -> Vec<TraceSample> {
    let noisy = noise.linear_g != 0.0 || noise.angular != 0.0;
    lab_run(*sys, run.pulses, grid, run.omega0)
        .map(|s| {
            // The pulse signal cannot fail.
            let mut s = match s {
                Ok(s) => s,
                Err(never) => match never {},
            };
            if noisy {
                for c in 0..6 {
                    let sd = if c < 3 {
                        noise.angular
                    } else {
                        noise.linear_g * G
                    };
                    s.measured[c] += sd * rng.sample();
                }
            }
            s
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec6;

    fn sample(t: f64, w: Vec3, truth: Vec6, measured: Vec6) -> TraceSample {
        TraceSample {
            time: t,
            w,
            truth,
            measured,
        }
    }

    #[test]
    fn factor_preserves_norms_of_every_combination() {
        // |[A B] z| = |R z|: the property the per-record fits rely on.
        let mut rng = Normal::new(7);
        let samples: Vec<TraceSample> = (0..1300)
            .map(|i| {
                let v = |rng: &mut Normal| Vec6::from_fn(|_, _| rng.sample() * 100.0);
                let w = Vec3::from_fn(|_, _| rng.sample() * 10.0);
                sample(i as f64 * 1e-3, w, v(&mut rng), v(&mut rng))
            })
            .collect();
        let rec = Record::from_samples("r", &samples).unwrap();
        let z: [f64; COLS] = std::array::from_fn(|_| rng.sample());
        let direct: f64 = samples
            .iter()
            .map(|s| {
                let reg = sample_regressors(s);
                let mut v = 0.0;
                for k in 0..PER_CHANNEL {
                    v += reg[k] * z[k];
                }
                for c in 0..6 {
                    v += (s.measured[c] - s.truth[c]) * z[PER_CHANNEL + c];
                }
                v * v
            })
            .sum();
        let zr = SMatrix::<f64, COLS, 1>::from_column_slice(&z);
        let via = (rec.r * zr).norm_squared();
        assert!((direct - via).abs() <= 1e-10 * direct, "{direct} {via}");
    }

    #[test]
    fn normal_has_unit_variance_and_is_seeded() {
        let mut a = Normal::new(42);
        let mut b = Normal::new(42);
        let xs: Vec<f64> = (0..200_000).map(|_| a.sample()).collect();
        assert!(xs.iter().all(|&x| x == b.sample()));
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.01, "{var}");
        assert_ne!(Normal::new(1).sample(), Normal::new(2).sample());
    }

    #[test]
    fn mean_crossings_give_the_frequency() {
        let samples: Vec<TraceSample> = (0..1001)
            .map(|i| {
                let t = i as f64 * 1e-3;
                let x = Vec6::new(0.0, 0.0, 0.0, 5.0 * (2.0 * PI * 37.0 * t).sin(), 0.0, 0.0);
                sample(t, Vec3::zeros(), x, x)
            })
            .collect();
        let e = excitation(&samples, 3);
        assert!((e.frequency_hz - 37.0).abs() < 0.1, "{}", e.frequency_hz);
        assert!(excitation(&samples, 0).frequency_hz.is_nan());
    }

    #[test]
    fn campaign_lists_table_3_1() {
        let runs = Campaign::default().runs();
        let tests: Vec<&str> = runs.iter().map(|r| r.test.as_str()).collect();
        assert_eq!(runs.len(), 6 + 9 + 6 + 9 + 3 + 9);
        assert_eq!(tests[0], "1a");
        assert_eq!(tests.last(), Some(&"6c"));
        assert!(runs.iter().all(|r| !r.description.contains(',')));
        let mut names: Vec<&str> = runs.iter().map(|r| r.name.as_str()).collect();
        names.dedup();
        assert_eq!(names.len(), runs.len());
        // 5a: perpendicular to x at delta from y.
        let c = Campaign::default();
        let u = c.tilted_axis(0);
        assert_eq!(u.x, 0.0);
        assert!((u.y - c.tilt.cos()).abs() < 1e-15);
    }
}
