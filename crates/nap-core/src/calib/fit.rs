//! The fit: each channel's 13 coefficients by least squares over all
//! records (QR folding, group scaling, SVD), their standard errors and
//! identifiability, and the per-record fits (see the module docs of
//! [`crate::calib`]).

use crate::coefficients::{Channel, Coefficients, PER_CHANNEL};
use crate::decimal::Short;
use crate::uncertainty::{CoefficientCovariance, UncertaintyError};
use crate::TraceSample;
use nalgebra::{DMatrix, SMatrix, SVD};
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

/// RMS over all records (in the fit's units) below which a regressor
/// column counts as not excited at all, by group: the bias (never: it is
/// 1), angular accelerations (rad/s^2), angular-velocity products
/// (rad^2/s^2), linear accelerations (in/s^2, here 1e-6 g). Each lies some
/// six orders of magnitude below what a Table 3-1 rig gives (1 g static,
/// 10 g sines, turntables at tens of rad/s, sinusoidal rotations of
/// hundreds of rad/s^2), and far above the rounding-level values of a
/// signal that is zero but not exactly (a sine sampled at a multiple of its
/// frequency leaves about 1e-10 g). Without it the group scaling would
/// blow such noise up to a full column, and the fit would report
/// coefficients fitted to rounding.
pub const MIN_EXCITATION_RMS: [f64; 4] = [0.0, 1e-6, 1e-6, 1e-6 * crate::constants::G];

/// Residual RMS of a per-record fit, relative to the largest RMS of the
/// record's columns (its regressors and its channels' errors, the scale of the
/// rounding in its numbers), at or below which the record determines the
/// channel's coefficients exactly (a noiseless record: all that is left is
/// rounding). Its deviations from the campaign are then not measured in
/// standard errors (a ratio of two rounding errors, which can come out at
/// any size) but reported as exact. The noise of any real rig leaves
/// residuals many orders above it.
pub const EXACT_RESIDUAL: f64 = 1e-9;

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
    #[error("{record}: the sample at t = {} s holds a value that is not finite", Short(*time))]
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
    /// Regressor columns the records do not excite at all (their RMS lies
    /// below [`MIN_EXCITATION_RMS`]): nothing to fit their coefficients to.
    #[error("{}", not_excited_message(terms, rms))]
    NotExcited {
        /// The terms `k` (1..=12), the same for every channel.
        terms: Vec<usize>,
        /// Each term's RMS over all records (its group's unit).
        rms: Vec<f64>,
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

/// The unit of term `k`'s regressor in the fit, for messages.
fn regressor_unit(k: usize) -> &'static str {
    match group(k) {
        0 => "-",
        1 => "rad/s^2",
        2 => "rad^2/s^2",
        _ => "in/s^2",
    }
}

fn not_excited_message(terms: &[usize], rms: &[f64]) -> String {
    let mut s = format!(
        "the records do not excite {} of the regressors (RMS below the floor: 1e-6 rad/s^2, \
         1e-6 rad^2/s^2, 1e-6 g), so {} of the 78 coefficients would be fitted to rounding \
         noise:",
        terms.len(),
        terms.len() * 6
    );
    for (&k, &r) in terms.iter().zip(rms) {
        let names: Vec<String> = Channel::ALL
            .iter()
            .map(|&c| Coefficients::name(c, k))
            .collect();
        s += &format!(
            "\n  {} (RMS {} {}) need {}",
            term_name(k),
            Short(r),
            regressor_unit(k),
            test_for_term(k)
        );
        s += &format!(" for {}", names.join(" "));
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
    /// Per channel: the residual is rounding only ([`EXACT_RESIDUAL`]), so
    /// the fitted coefficients are exact and their standard errors are
    /// rounding too.
    pub exact: [bool; 6],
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
    /// The channels' residual covariance `E^T E / (n - 13)` (6 x 6,
    /// channel order `AA BA CA AL BL CL`; rad/s^2 and in/s^2 products): the
    /// noise of the package's outputs, including between channels (NaN
    /// without degrees of freedom).
    pub residual_covariance: [[f64; 6]; 6],
    /// `(A^T A)^-1` of the unscaled regressors (13 x 13, in the products of
    /// the terms' inverse units), shared by every channel.
    pub inverse_normal: [[f64; PER_CHANNEL]; PER_CHANNEL],
}

impl Calibration {
    /// The covariance of the 78 fitted coefficients, in the flat order of
    /// [`crate::uncertainty::coefficient_index`]:
    /// `cov(c_k, d_l) = Sigma_cd (A^T A)^-1_kl`, with `Sigma` the residual
    /// covariance. All six channels are fitted on the same regressors, so
    /// per-channel least squares is the multivariate least-squares
    /// estimate and its covariance is `Sigma (x) (A^T A)^-1` (a Kronecker
    /// product; e.g. Seber and Lee, *Linear Regression Analysis*, 2003,
    /// section 12.1). Within a channel the 13 coefficients are coupled by
    /// `(A^T A)^-1`; across channels by `Sigma_cd`, which is not zero
    /// when one sensor's noise enters two channels (the origin y sensor is
    /// all of `a_y` and a term of `wdot_x`). Its diagonal is the square of
    /// [`Calibration::standard_errors`]. An error when the fit had no
    /// degrees of freedom (the residual covariance is then unknown).
    pub fn covariance(&self) -> Result<CoefficientCovariance, UncertaintyError> {
        let n = crate::uncertainty::COEFFICIENTS;
        let cov = DMatrix::from_fn(n, n, |i, j| {
            let (c, k) = (i / PER_CHANNEL, i % PER_CHANNEL);
            let (d, l) = (j / PER_CHANNEL, j % PER_CHANNEL);
            self.residual_covariance[c][d] * self.inverse_normal[k][l]
        });
        CoefficientCovariance::new(self.coefficients, cov)
    }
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

    // A column of rounding noise is no information, whatever the scaling
    // below would make of it: refuse it by name.
    let quiet: Vec<(usize, f64)> = (1..PER_CHANNEL)
        .map(|k| (k, full.column(k).norm() / (n as f64).sqrt()))
        .filter(|&(k, rms)| rms < MIN_EXCITATION_RMS[group(k)] && rms > 0.0)
        .collect();
    if !quiet.is_empty() {
        return Err(CalibError::NotExcited {
            terms: quiet.iter().map(|q| q.0).collect(),
            rms: quiet.iter().map(|q| q.1).collect(),
        });
    }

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

    // The residuals' cross products: the part inside the regressors' rows
    // (rounding for a full-rank factor) and the channel block of `R` below
    // them, whose `R_bb^T R_bb` is `E^T E` of the rows outside the span.
    let inside = &a * &sol.y - &b;
    let cross = |c: usize, d: usize| {
        let mut v = inside.column(c).dot(&inside.column(d));
        for i in PER_CHANNEL..COLS {
            v += full[(i, PER_CHANNEL + c)] * full[(i, PER_CHANNEL + d)];
        }
        v
    };
    // Each pair computed once and placed on both sides: exactly symmetric.
    let upper: [[f64; 6]; 6] = std::array::from_fn(|c| {
        std::array::from_fn(|d| {
            if dof > 0 && d >= c {
                cross(c, d) / dof as f64
            } else {
                f64::NAN
            }
        })
    });
    let residual_covariance: [[f64; 6]; 6] =
        std::array::from_fn(|c| std::array::from_fn(|d| upper[c.min(d)][c.max(d)]));
    // (A^T A)^-1 = diag(1/scale) V S^-2 V^T diag(1/scale), from the SVD of
    // the scaled factor (full rank: checked above). Each entry is the same
    // sum for (k, l) and (l, k), so the matrix is exactly symmetric.
    let inverse_normal = std::array::from_fn(|k| {
        std::array::from_fn(|l| {
            let v: f64 = (0..PER_CHANNEL)
                .map(|i| v_t[(i, k)] * v_t[(i, l)] / (s[i] * s[i]))
                .sum();
            v / (scale[k] * scale[l])
        })
    });

    let mut cal = Calibration {
        coefficients,
        standard_errors,
        residual_rms,
        condition,
        singular_values,
        samples: n,
        records: records.len(),
        per_record: Vec::new(),
        residual_covariance,
        inverse_normal,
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

    // A term the record excites no more than rounding is not its to fit.
    let quiet = |k: usize| {
        k > 0 && rec.r.column(k).norm() / (rec.samples as f64).sqrt() < MIN_EXCITATION_RMS[group(k)]
    };
    let mut fitted: Vec<usize> = Vec::new();
    for &k in &RECORD_PREFERENCE {
        if norms[k] <= floor || quiet(k) {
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
    let n = rec.samples as f64;
    let residual_rms: [f64; 6] = std::array::from_fn(|c| (sol.rss[c] / n).sqrt());
    // Rounding in a record is relative to the largest numbers it holds: the
    // largest RMS of its columns (regressors and errors, from the factor).
    let largest = (0..COLS)
        .map(|k| rec.r.column(k).norm())
        .fold(0.0, f64::max)
        / n.sqrt();
    let exact = std::array::from_fn(|c| residual_rms[c] <= EXACT_RESIDUAL * largest);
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
        residual_rms,
        exact,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Normal;
    use crate::{Vec3, Vec6};
    use std::f64::consts::PI;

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
}
