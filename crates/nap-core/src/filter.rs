//! Channel frequency class (CFC) filtering of sampled channels, SAE J211-1
//! Appendix C and ISO 6487, with the checks that go with it: uniform time
//! stamps, a sample rate the class can be carried at, and the zero-offset
//! correction over a pre-event window.
//!
//! # The filter
//!
//! SAE J211-1 (Rev. MAR95) Appendix C gives one two-pole Butterworth low-pass
//! section in bilinear-transform form,
//!
//! ```text
//! wd = 2 pi CFC 2.0775          (design angular frequency, rad/s)
//! wa = tan(wd T / 2)            (pre-warped, T the sample interval)
//! a0 = wa^2 / (1 + sqrt2 wa + wa^2),  a1 = 2 a0,  a2 = a0
//! b1 = -2 (wa^2 - 1) / (1 + sqrt2 wa + wa^2)
//! b2 = (-1 + sqrt2 wa - wa^2) / (1 + sqrt2 wa + wa^2)
//! y[t] = a0 x[t] + a1 x[t-1] + a2 x[t-2] + b1 y[t-1] + b2 y[t-2]
//! ```
//!
//! run once forward and once backward over the record, which squares the
//! magnitude response and cancels the phase: a phaseless four-pole filter.
//! ISO 6487 writes the same section with the design frequency
//! `wd = 2 pi CFC 1.25 5/3` (factor 2.0833 instead of 2.0775); both are
//! offered ([`Standard`]), J211 the default. The ISO filter is the wider
//! one: by less than 0.005 dB up to the CFC, 0.03 dB at 1.65 CFC, and
//! towards 0.1 dB (0.16 dB when sampled at 10 x CFC) far above
//! (docs/CRITERIA.md has the table the test
//! `iso_is_wider_than_j211_by_the_analytic_amount` measures).
//!
//! # The sample-rate rule
//!
//! SAE J211-1 asks for a sample rate of at least ten times the channel's
//! F_H (= the CFC number in Hz) for installations with simple reconstruction;
//! FlexPro's CFC filter (Weisang, "CFC Filter Analysis Object") enforces the
//! same table (600 Hz for CFC 60 ... 10 kHz for CFC 1000). We refuse a rate
//! below [`MIN_SAMPLES_PER_CFC`] x CFC. (The bilinear section itself breaks
//! down only at 2 x 2.0775 x CFC, where `tan` passes through infinity; the
//! rule keeps well clear of that.)
//!
//! # End treatment
//!
//! A recursive filter needs a history before the first sample, and the
//! backward pass one after the last. J211-1 leaves the start-up algorithm to
//! the user. What the Python tools labs use do:
//!
//! - crashmetrics (`signals.cfc_filter`): pads 10 ms at each end with the odd
//!   reflection `2 x[0] - x[k]` and starts each pass from steady state at its
//!   first sample;
//! - pyisomme `ISO-6487`: odd reflection over max(10 ms, 100 samples), the
//!   first two outputs of each pass set to the mean of ten samples;
//! - pyisomme `SAE-J211-1`: no padding, the recursion started from zero
//!   (its ends err by up to 4 g on a head channel).
//!
//! Our default, [`EndTreatment::Reflect`], is the odd reflection over
//! max([`PAD_SECONDS`], [`PAD_MIN_SAMPLES`]) samples (at most n - 1), each
//! pass started from steady state at its first (padded) sample. The odd
//! reflection continues the record's value and slope through the end, so a
//! straight line passes through the filter unchanged, ends included; the
//! steady-state start removes the jump a zero start would make; 100 samples
//! at least keep a coarsely sampled record's padding longer than the
//! filter's transient. [`EndTreatment::SteadyState`] (no padding) and
//! [`EndTreatment::Zero`] (no padding, start from rest: the bare Appendix C
//! recursion, pyisomme's J211 mode) are offered for comparison.
//!
//! # Zero offset
//!
//! [`zero_offset`] subtracts a channel's mean over a pre-event window
//! `[T0, T1]`, the usual correction of a lab channel's offset. It commutes
//! with the filter (its DC gain is exactly 1 with the default ends), but J211
//! asks for it first, and so should the callers.

use std::f64::consts::{PI, SQRT_2};
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// SAE J211-1 Appendix C: design frequency = 2.0775 x CFC.
pub const J211_DESIGN_FACTOR: f64 = 2.0775;

/// ISO 6487: design frequency = 1.25 x 5/3 x CFC (= 2.0833 x CFC).
pub const ISO6487_DESIGN_FACTOR: f64 = 1.25 * 5.0 / 3.0;

/// The lowest sample rate accepted, in multiples of the CFC (SAE J211-1:
/// "a minimum of ten times F_H"; FlexPro's CFC table).
pub const MIN_SAMPLES_PER_CFC: f64 = 10.0;

/// Relative slack on the sample-rate rule, so that 10 kHz (dt = 1e-4, not
/// exact in binary) carries CFC 1000.
pub const RATE_SLACK: f64 = 1e-9;

/// Relative tolerance on each step between time stamps, against the
/// record's step ([`check_uniform`]). A stamp off by 0.1 % of a step moves
/// a filtered value by about 0.1 % of one step's change of the signal; more
/// means the record is not on a grid. (crashmetrics uses the same 1e-3.)
pub const UNIFORM_REL_TOL: f64 = 1e-3;

/// Length of the default end padding in seconds (the 10 ms of
/// crashmetrics, pyisomme and the Altair/J211 recommendation).
pub const PAD_SECONDS: f64 = 0.010;

/// The fewest samples the default end padding holds (pyisomme's 100).
pub const PAD_MIN_SAMPLES: usize = 100;

/// Relative slack, in sample steps, on the ends of a zero-offset window:
/// a stamp printed as `0.0009` for `9 * 0.0001` still counts as inside.
pub const WINDOW_SLACK: f64 = 1e-6;

/// Steps whose median is the reference a record's steps are checked
/// against ([`check_uniform`]): enough that one displaced sample (which
/// spoils two steps) cannot move the median.
const REFERENCE_STEPS: usize = 5;

/// Which standard's design frequency the filter uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Standard {
    /// SAE J211-1 Appendix C: wd = 2 pi CFC 2.0775.
    #[default]
    J211,
    /// ISO 6487: wd = 2 pi CFC 1.25 5/3.
    Iso6487,
}

impl Standard {
    /// The design frequency in multiples of the CFC.
    pub const fn design_factor(self) -> f64 {
        match self {
            Standard::J211 => J211_DESIGN_FACTOR,
            Standard::Iso6487 => ISO6487_DESIGN_FACTOR,
        }
    }
}

impl fmt::Display for Standard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Standard::J211 => "j211",
            Standard::Iso6487 => "iso6487",
        })
    }
}

impl FromStr for Standard {
    type Err = FilterError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "j211" => Ok(Standard::J211),
            "iso6487" => Ok(Standard::Iso6487),
            _ => Err(FilterError::UnknownName {
                what: "standard",
                name: s.to_string(),
                expected: "j211 or iso6487",
            }),
        }
    }
}

/// How the filter starts at the ends of a record (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EndTreatment {
    /// Pad each end with the odd reflection `2 x[end] - x[end -+ k]` over
    /// max(10 ms, 100 samples), at most n - 1; start each pass from steady
    /// state at its first sample. The default.
    #[default]
    Reflect,
    /// No padding; each pass starts from steady state at its first sample,
    /// as if the record had been constant before it.
    SteadyState,
    /// No padding; each pass starts from rest (zero history): the bare
    /// recursion of J211 Appendix C, as pyisomme's "SAE-J211-1" mode.
    Zero,
}

impl fmt::Display for EndTreatment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EndTreatment::Reflect => "reflect",
            EndTreatment::SteadyState => "steady",
            EndTreatment::Zero => "zero",
        })
    }
}

impl FromStr for EndTreatment {
    type Err = FilterError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "reflect" => Ok(EndTreatment::Reflect),
            "steady" => Ok(EndTreatment::SteadyState),
            "zero" => Ok(EndTreatment::Zero),
            _ => Err(FilterError::UnknownName {
                what: "end treatment",
                name: s.to_string(),
                expected: "reflect, steady or zero",
            }),
        }
    }
}

/// Why a channel cannot be filtered or zeroed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FilterError {
    /// The CFC is zero, negative or not finite.
    #[error("the channel frequency class must be a finite number > 0 (got {0})")]
    BadCfc(f64),
    /// The sample interval is zero, negative or not finite.
    #[error("the sample interval must be a finite number > 0 (got {0})")]
    BadStep(f64),
    /// The sample rate is below [`MIN_SAMPLES_PER_CFC`] x CFC.
    #[error(
        "a sample rate of {rate} Hz is too low for CFC {cfc}: SAE J211-1 asks for at least \
         {min_rate} Hz (10 x CFC)"
    )]
    RateTooLow {
        /// The record's sample rate (Hz).
        rate: f64,
        /// The class asked for.
        cfc: f64,
        /// The lowest rate that carries it (Hz).
        min_rate: f64,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index}: the value {value} is not a finite number")]
    NotFinite {
        /// 0-based index of the sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// Times and values differ in length.
    #[error("{times} time stamps but {values} values")]
    LengthMismatch {
        /// Number of time stamps.
        times: usize,
        /// Number of values.
        values: usize,
    },
    /// A zero-offset window is not a finite interval with T0 <= T1.
    #[error("the zero-offset window {t0} .. {t1} must be finite with T0 <= T1")]
    BadWindow {
        /// Start asked for.
        t0: f64,
        /// End asked for.
        t1: f64,
    },
    /// A zero-offset window that starts before the record's first sample
    /// or ends after its last (with [`WINDOW_SLACK`] of a step): the mean
    /// would be over part of the window only.
    #[error(
        "the zero-offset window {t0} .. {t1} s {} the record's {} sample, at {at} s",
        if *starts { "starts before" } else { "ends after" },
        if *starts { "first" } else { "last" }
    )]
    WindowOutside {
        /// Start asked for.
        t0: f64,
        /// End asked for.
        t1: f64,
        /// Whether it starts too early (else it ends too late).
        starts: bool,
        /// The record's first (or last) time.
        at: f64,
    },
    /// No sample lies in the zero-offset window.
    #[error("no sample lies in the zero-offset window {t0} .. {t1} (the record spans {first} .. {last})")]
    EmptyWindow {
        /// Start asked for.
        t0: f64,
        /// End asked for.
        t1: f64,
        /// First time of the record.
        first: f64,
        /// Last time of the record.
        last: f64,
    },
    /// A name (standard, end treatment) is not one we know.
    #[error("unknown {what} `{name}` (expected {expected})")]
    UnknownName {
        /// What was being named.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names accepted.
        expected: &'static str,
    },
    /// The time stamps are not uniform.
    #[error(transparent)]
    Uniformity(#[from] UniformityError),
}

/// Why a record's time stamps do not make a uniform grid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum UniformityError {
    /// Fewer than two stamps: no step to speak of.
    #[error("{0} time stamp(s): a sampled record needs at least two")]
    TooFew(usize),
    /// A stamp is NaN or infinite.
    #[error("sample {index}: the time {t} is not a finite number")]
    NotFinite {
        /// 0-based index of the sample.
        index: usize,
        /// Its time.
        t: f64,
    },
    /// A step differs from the record's step by more than
    /// [`UNIFORM_REL_TOL`] (relative), or does not increase.
    #[error(
        "sample {index}: the time step {step} s differs from the record's step {expected} s \
         (sampling must be uniform to a relative {tol})"
    )]
    NonUniform {
        /// 0-based index of the first sample whose step from the one before
        /// is off.
        index: usize,
        /// That step (s).
        step: f64,
        /// The record's step (s).
        expected: f64,
        /// The tolerance applied.
        tol: f64,
    },
}

impl UniformityError {
    /// The 0-based index of the sample the error is about, if it is about
    /// one (a caller turns it into `path:line`). Its message then starts
    /// with `sample {index}: `.
    pub fn index(&self) -> Option<usize> {
        match self {
            UniformityError::TooFew(_) => None,
            UniformityError::NotFinite { index, .. }
            | UniformityError::NonUniform { index, .. } => Some(*index),
        }
    }
}

impl FilterError {
    /// The 0-based index of the sample the error is about, if it is about
    /// one (see [`UniformityError::index`]).
    pub fn index(&self) -> Option<usize> {
        match self {
            FilterError::NotFinite { index, .. } => Some(*index),
            FilterError::Uniformity(u) => u.index(),
            _ => None,
        }
    }
}

/// Checks that `times` are uniformly spaced and returns the sample interval,
/// `(t[n-1] - t[0]) / (n - 1)`.
///
/// Each step is compared with the median of the first few steps (so a
/// displaced stamp near the start is still the one named); the error names
/// the first sample whose step from its predecessor is off by more than
/// [`UNIFORM_REL_TOL`], so a caller can turn the index into `path:line`.
pub fn check_uniform(times: &[f64]) -> Result<f64, UniformityError> {
    let n = times.len();
    if n < 2 {
        return Err(UniformityError::TooFew(n));
    }
    if let Some((index, &t)) = times.iter().enumerate().find(|(_, t)| !t.is_finite()) {
        return Err(UniformityError::NotFinite { index, t });
    }
    // Median of the first steps as the reference.
    let mut first: Vec<f64> = times
        .windows(2)
        .take(REFERENCE_STEPS)
        .map(|w| w[1] - w[0])
        .collect();
    first.sort_by(f64::total_cmp);
    let reference = first[first.len() / 2];
    for (i, w) in times.windows(2).enumerate() {
        let step = w[1] - w[0];
        // The stamps are finite here, so <= catches every bad step.
        if reference <= 0.0 || step <= 0.0 || (step - reference).abs() > UNIFORM_REL_TOL * reference
        {
            return Err(UniformityError::NonUniform {
                index: i + 1,
                step,
                expected: reference,
                tol: UNIFORM_REL_TOL,
            });
        }
    }
    // Every step is within the tolerance of the reference, so the mean step
    // is too; it is the more accurate figure for the filter.
    Ok((times[n - 1] - times[0]) / (n - 1) as f64)
}

/// A CFC filter for one sample interval: the J211-1 Appendix C section with
/// its coefficients, applied forward then backward ([`CfcFilter::apply`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CfcFilter {
    cfc: f64,
    dt: f64,
    standard: Standard,
    ends: EndTreatment,
    a0: f64,
    b1: f64,
    b2: f64,
}

impl CfcFilter {
    /// The filter for class `cfc` (Hz) at sample interval `dt` (s), with the
    /// default ends ([`EndTreatment::Reflect`]). Refuses a rate below
    /// [`MIN_SAMPLES_PER_CFC`] x CFC.
    pub fn new(cfc: f64, dt: f64, standard: Standard) -> Result<CfcFilter, FilterError> {
        if !(cfc.is_finite() && cfc > 0.0) {
            return Err(FilterError::BadCfc(cfc));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(FilterError::BadStep(dt));
        }
        let rate = 1.0 / dt;
        let min_rate = MIN_SAMPLES_PER_CFC * cfc;
        if rate < min_rate * (1.0 - RATE_SLACK) {
            return Err(FilterError::RateTooLow {
                rate,
                cfc,
                min_rate,
            });
        }
        // J211-1 Appendix C (ISO 6487 with its own factor).
        let wd = 2.0 * PI * cfc * standard.design_factor();
        let wa = (wd * dt / 2.0).tan();
        let den = 1.0 + SQRT_2 * wa + wa * wa;
        Ok(CfcFilter {
            cfc,
            dt,
            standard,
            ends: EndTreatment::default(),
            a0: wa * wa / den,
            b1: -2.0 * (wa * wa - 1.0) / den,
            b2: (-1.0 + SQRT_2 * wa - wa * wa) / den,
        })
    }

    /// The same filter with another end treatment.
    pub fn with_ends(self, ends: EndTreatment) -> CfcFilter {
        CfcFilter { ends, ..self }
    }

    /// The channel frequency class (Hz).
    pub fn cfc(&self) -> f64 {
        self.cfc
    }

    /// The sample interval (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The standard whose design frequency is used.
    pub fn standard(&self) -> Standard {
        self.standard
    }

    /// The end treatment.
    pub fn ends(&self) -> EndTreatment {
        self.ends
    }

    /// The design frequency of the two-pole section (Hz): factor x CFC.
    pub fn design_frequency(&self) -> f64 {
        self.cfc * self.standard.design_factor()
    }

    /// Samples of padding at each end for a record of `n` samples.
    fn pad(&self, n: usize) -> usize {
        match self.ends {
            EndTreatment::Reflect => {
                let by_time = (PAD_SECONDS / self.dt).round();
                // `as` saturates; a huge pad is capped by n - 1 anyway.
                let by_time = if by_time.is_finite() {
                    by_time as usize
                } else {
                    usize::MAX
                };
                by_time.max(PAD_MIN_SAMPLES).min(n.saturating_sub(1))
            }
            EndTreatment::SteadyState | EndTreatment::Zero => 0,
        }
    }

    /// Filters one channel sampled every [`CfcFilter::dt`]: forward, then
    /// backward, with the configured end treatment. Refuses a NaN or
    /// infinite sample (naming its index). An empty channel gives an empty
    /// result.
    pub fn apply(&self, x: &[f64]) -> Result<Vec<f64>, FilterError> {
        if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(FilterError::NotFinite { index, value });
        }
        let n = x.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        let p = self.pad(n);
        let mut buf = Vec::with_capacity(n + 2 * p);
        // Odd reflection about the first sample: 2 x0 - x[p], ..., 2 x0 - x[1].
        let (x0, xl) = (x[0], x[n - 1]);
        buf.extend(x[1..=p].iter().rev().map(|&v| 2.0 * x0 - v));
        buf.extend_from_slice(x);
        // ... and about the last: 2 xl - x[n-2], ..., 2 xl - x[n-1-p].
        buf.extend(x[n - 1 - p..n - 1].iter().rev().map(|&v| 2.0 * xl - v));
        let steady = self.ends != EndTreatment::Zero;
        self.pass(&mut buf, steady);
        buf.reverse();
        self.pass(&mut buf, steady);
        buf.reverse();
        buf.truncate(n + p);
        buf.drain(..p);
        Ok(buf)
    }

    /// One pass of the recursion in place. `steady`: the history is the
    /// first sample held (the filter's DC gain is 1, so the output starts
    /// there too); otherwise it is zero.
    fn pass(&self, v: &mut [f64], steady: bool) {
        let (a0, a1, a2, b1, b2) = (self.a0, 2.0 * self.a0, self.a0, self.b1, self.b2);
        let h = match (steady, v.first()) {
            (true, Some(&f)) => f,
            _ => 0.0,
        };
        let (mut x1, mut x2, mut y1, mut y2) = (h, h, h, h);
        for s in v.iter_mut() {
            let x0 = *s;
            let y0 = a0 * x0 + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2;
            *s = y0;
            x2 = x1;
            x1 = x0;
            y2 = y1;
            y1 = y0;
        }
    }
}

/// The mean of `values` over the samples whose time lies in `[t0, t1]` (with
/// [`WINDOW_SLACK`] of a step at either end). The window must lie inside
/// `times` ([`FilterError::WindowOutside`]): a caller streaming a record
/// passes the samples up to one beyond `t1`, or the whole record.
pub fn window_mean(times: &[f64], values: &[f64], t0: f64, t1: f64) -> Result<f64, FilterError> {
    if times.len() != values.len() {
        return Err(FilterError::LengthMismatch {
            times: times.len(),
            values: values.len(),
        });
    }
    if !(t0.is_finite() && t1.is_finite() && t0 <= t1) {
        return Err(FilterError::BadWindow { t0, t1 });
    }
    if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(FilterError::NotFinite { index, value });
    }
    // The slack is a fraction of a step; the window needs no uniform grid.
    let step = match times {
        [a, b, ..] => (b - a).abs(),
        _ => 0.0,
    };
    let slack = WINDOW_SLACK * step;
    if let (Some(&first), Some(&last)) = (times.first(), times.last()) {
        if t0 < first - slack || t1 > last + slack {
            let starts = t0 < first - slack;
            return Err(FilterError::WindowOutside {
                t0,
                t1,
                starts,
                at: if starts { first } else { last },
            });
        }
    }
    let (mut sum, mut count) = (0.0, 0usize);
    for (&t, &v) in times.iter().zip(values) {
        if t >= t0 - slack && t <= t1 + slack {
            sum += v;
            count += 1;
        }
    }
    if count == 0 {
        return Err(FilterError::EmptyWindow {
            t0,
            t1,
            first: times.first().copied().unwrap_or(f64::NAN),
            last: times.last().copied().unwrap_or(f64::NAN),
        });
    }
    Ok(sum / count as f64)
}

/// Zero-offset correction: subtracts from `values` their mean over the
/// pre-event window `[t0, t1]` and returns that mean.
pub fn zero_offset(
    times: &[f64],
    values: &mut [f64],
    t0: f64,
    t1: f64,
) -> Result<f64, FilterError> {
    let mean = window_mean(times, values, t0, t1)?;
    for v in values.iter_mut() {
        *v -= mean;
    }
    Ok(mean)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FN (Hz) of each named class, the frequency where the J211 corridor
    /// ends at +0.5 / -4 dB.
    ///
    /// The corridor of SAE J211-1 (Rev. MAR95) Figure 1 and Table 1, the
    /// same as ISO 6487 Figure 1 (FL <= 0.1 Hz, FH = the CFC number):
    ///
    /// | CFC  | FH (Hz) | FN (Hz) | stop band N |
    /// |------|---------|---------|-------------|
    /// | 1000 | 1000    | 1650    | -40 dB      |
    /// | 600  | 600     | 1000    | -40 dB      |
    /// | 180  | 180     | 300     | -30 dB      |
    /// | 60   | 60      | 100     | -30 dB      |
    ///
    /// with the limits a = +-0.5 dB from FL to FH, b = +0.5 / -1 dB at FH,
    /// c = +0.5 / -4 dB at FN, and above FN an upper limit falling at
    /// d = -9 dB/octave (then e = -24 dB/octave down to the stop band) and
    /// no lower limit (f = infinity). FH, FN and N are corroborated by
    /// FlexPro's CFC table (weisang.com, "CFC Filter Analysis Object":
    /// 3 dB frequencies 100 / 300 / 1000 / 1650 Hz, stop band -30 / -30 /
    /// -40 / -40 dB) and FH = CFC by tnlab.org's J211-1 summary; the
    /// standard's figure itself was not in the stored corpus, so the test
    /// checks only a, b, c and the -9 dB/octave line (not e and N, whose
    /// break points we could not confirm).
    fn fn_of(cfc: f64) -> f64 {
        match cfc as u32 {
            1000 => 1650.0,
            600 => 1000.0,
            180 => 300.0,
            60 => 100.0,
            _ => unreachable!("only the named classes have a corridor"),
        }
    }

    /// The corridor (lower, upper) in dB at frequency f for class `cfc`.
    fn corridor(cfc: f64, f: f64) -> (f64, f64) {
        let (fh, fnn) = (cfc, fn_of(cfc));
        if f < fh {
            (-0.5, 0.5)
        } else if f == fh {
            (-1.0, 0.5)
        } else if f <= fnn {
            (-4.0, 0.5)
        } else {
            (f64::NEG_INFINITY, 0.5 - 9.0 * (f / fnn).log2())
        }
    }

    /// Steady-state gain (dB) and phase (rad) of `filter` for a unit sine at
    /// `f` Hz: the record is 60 periods (at least 4000 samples) long and
    /// the output is fitted by least squares with sin and cos over its
    /// middle half, away from both ends.
    fn measured_response(filter: &CfcFilter, f: f64) -> (f64, f64) {
        let dt = filter.dt();
        let n = ((60.0 / (f * dt)).ceil() as usize).max(4000);
        let w = 2.0 * PI * f;
        let x: Vec<f64> = (0..n).map(|i| (w * i as f64 * dt).sin()).collect();
        let y = filter.apply(&x).unwrap();
        let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (i, &v) in y.iter().enumerate().take(3 * n / 4).skip(n / 4) {
            let (s, c) = (w * i as f64 * dt).sin_cos();
            ss += s * s;
            sc += s * c;
            cc += c * c;
            ys += v * s;
            yc += v * c;
        }
        let det = ss * cc - sc * sc;
        let a = (ys * cc - yc * sc) / det;
        let b = (yc * ss - ys * sc) / det;
        (20.0 * (a * a + b * b).sqrt().log10(), b.atan2(a))
    }

    /// The magnitude (dB) of the bilinear-transform four-pole response,
    /// derived independently: each pass is |H|^2 = 1 / (1 + (tan(pi f T) /
    /// tan(pi fd T))^4), two passes square it.
    fn analytic_gain_db(factor: f64, cfc: f64, dt: f64, f: f64) -> f64 {
        let r = (PI * f * dt).tan() / (PI * factor * cfc * dt).tan();
        -20.0 * (1.0 + r.powi(4)).log10()
    }

    const CLASSES: [f64; 4] = [60.0, 180.0, 600.0, 1000.0];
    const TEST_FREQS: [f64; 8] = [0.1, 0.5, 1.0, 1.3, 1.65, 2.0, 3.0, 4.0];

    #[test]
    fn frequency_response_lies_in_the_j211_corridor() {
        for cfc in CLASSES {
            // The slowest rate allowed (most warping) and a fast one.
            for per_cfc in [MIN_SAMPLES_PER_CFC, 100.0] {
                let filter = CfcFilter::new(cfc, 1.0 / (per_cfc * cfc), Standard::J211).unwrap();
                for k in TEST_FREQS {
                    let f = k * cfc;
                    let (gain, phase) = measured_response(&filter, f);
                    let (lo, hi) = corridor(cfc, f);
                    assert!(
                        gain >= lo && gain <= hi,
                        "CFC {cfc} at {per_cfc} x CFC, {f} Hz: {gain} dB outside {lo} .. {hi}"
                    );
                    // Phaseless: the output is in phase with the input.
                    assert!(phase.abs() < 1e-6, "CFC {cfc}, {f} Hz: phase {phase}");
                }
                // At FN the J211 section is its -3 dB point, give or take.
                let (g, _) = measured_response(&filter, fn_of(cfc));
                assert!(g < -2.0 && g > -4.0, "CFC {cfc}: {g} dB at FN");
            }
        }
    }

    #[test]
    fn the_iso_filter_also_lies_in_the_corridor() {
        for cfc in CLASSES {
            let filter = CfcFilter::new(cfc, 1.0 / (10.0 * cfc), Standard::Iso6487).unwrap();
            for k in TEST_FREQS {
                let f = k * cfc;
                let (gain, _) = measured_response(&filter, f);
                let (lo, hi) = corridor(cfc, f);
                assert!(gain >= lo && gain <= hi, "ISO CFC {cfc}, {f} Hz: {gain} dB");
            }
        }
    }

    /// The measured responses of both standards agree with the analytic
    /// bilinear response to 1e-4 dB, so their difference (printed with
    /// `--nocapture`; docs/CRITERIA.md quotes it) is the analytic one:
    /// ISO 6487's filter is the wider, the difference growing with frequency
    /// towards 80 log10 of the ratio of the pre-warped design frequencies
    /// (0.097 dB at high rates, 0.16 dB at 10 x CFC).
    #[test]
    fn iso_is_wider_than_j211_by_the_analytic_amount() {
        for (cfc, dt) in [(1000.0, 1e-4), (1000.0, 1e-5), (60.0, 1e-4)] {
            let j = CfcFilter::new(cfc, dt, Standard::J211).unwrap();
            let iso = CfcFilter::new(cfc, dt, Standard::Iso6487).unwrap();
            for k in [0.5, 1.0, 1.65, 2.0, 3.0, 4.0] {
                let f = k * cfc;
                let (gj, _) = measured_response(&j, f);
                let (gi, _) = measured_response(&iso, f);
                let aj = analytic_gain_db(J211_DESIGN_FACTOR, cfc, dt, f);
                let ai = analytic_gain_db(1.25 * 5.0 / 3.0, cfc, dt, f);
                assert!((gj - aj).abs() < 1e-4, "J211 {cfc} Hz @ {f}: {gj} vs {aj}");
                assert!((gi - ai).abs() < 1e-4, "ISO {cfc} Hz @ {f}: {gi} vs {ai}");
                // ISO - J211 grows with f towards 80 log10 of the ratio of
                // the pre-warped design frequencies.
                let limit = 80.0
                    * ((PI * ISO6487_DESIGN_FACTOR * cfc * dt).tan()
                        / (PI * J211_DESIGN_FACTOR * cfc * dt).tan())
                    .log10();
                let diff = gi - gj;
                assert!(
                    diff > 0.0 && diff < limit,
                    "ISO - J211 at {f} Hz: {diff} dB"
                );
                println!(
                    "CFC {cfc}, fs {} Hz, {f} Hz: J211 {gj:.4} dB, ISO {gi:.4} dB, ISO - J211 {diff:.4} dB",
                    1.0 / dt
                );
            }
        }
    }

    #[test]
    fn dc_gain_is_one() {
        let x = vec![42.0; 3000];
        for ends in [EndTreatment::Reflect, EndTreatment::SteadyState] {
            let f = CfcFilter::new(1000.0, 1e-4, Standard::J211)
                .unwrap()
                .with_ends(ends);
            for (i, y) in f.apply(&x).unwrap().iter().enumerate() {
                assert!((y - 42.0).abs() < 1e-11, "{ends}: sample {i} = {y}");
            }
        }
        // Started from rest, the ends are a start-up transient (the reason
        // for padding) but the middle settles to the constant.
        let f = CfcFilter::new(1000.0, 1e-4, Standard::J211)
            .unwrap()
            .with_ends(EndTreatment::Zero);
        let y = f.apply(&x).unwrap();
        assert!((y[1500] - 42.0).abs() < 1e-9);
        assert!((y[0] - 42.0).abs() > 10.0, "zero start: y[0] = {}", y[0]);
        assert!(
            (y[2999] - 42.0).abs() > 10.0,
            "zero start: y[n-1] = {}",
            y[2999]
        );
    }

    #[test]
    fn reflection_passes_a_ramp_unchanged_ends_included() {
        let (dt, slope, cfc) = (1e-4, 2500.0, 180.0);
        let x: Vec<f64> = (0..2000).map(|i| 3.0 + slope * i as f64 * dt).collect();
        let f = CfcFilter::new(cfc, dt, Standard::J211).unwrap();
        // What is left is the steady-state start of each pass at the far
        // end of the padding: a lag of slope x (group delay sqrt2 / wd) that
        // decays as exp(-wd t / sqrt2) over the 10 ms pad, twice.
        let wd = 2.0 * PI * J211_DESIGN_FACTOR * cfc;
        let bound = 2.0 * slope * (SQRT_2 / wd) * (-wd * PAD_SECONDS / SQRT_2).exp();
        assert!(bound < 1e-6);
        for (i, (y, x)) in f.apply(&x).unwrap().iter().zip(&x).enumerate() {
            assert!(
                (y - x).abs() < bound,
                "sample {i}: {y} vs {x} (bound {bound})"
            );
        }
        // Without padding the steady-state start lags at the ends (and only
        // there: a zero-phase filter of unit DC gain passes a line).
        let f = f.with_ends(EndTreatment::SteadyState);
        let y = f.apply(&x).unwrap();
        assert!((y[1000] - x[1000]).abs() < 1e-9 * x[1000]);
        assert!(
            (y[0] - x[0]).abs() > 0.1,
            "steady start: {} vs {}",
            y[0],
            x[0]
        );
    }

    #[test]
    fn a_symmetric_pulse_stays_centred_and_symmetric() {
        let dt = 1e-4;
        let c = 1500usize;
        let x: Vec<f64> = (0..=2 * c)
            .map(|i| {
                let u = (i as f64 - c as f64) * dt / 0.002;
                100.0 * (-u * u).exp()
            })
            .collect();
        for cfc in [60.0, 180.0, 1000.0] {
            let y = CfcFilter::new(cfc, dt, Standard::J211)
                .unwrap()
                .apply(&x)
                .unwrap();
            let peak = y
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(i, _)| i)
                .unwrap();
            assert_eq!(peak, c, "CFC {cfc}: peak moved to {peak}");
            for k in 1..=c {
                let (l, r) = (y[c - k], y[c + k]);
                assert!(
                    (l - r).abs() < 1e-9 * y[c],
                    "CFC {cfc}: y[c-{k}] {l} vs y[c+{k}] {r}"
                );
            }
        }
    }

    /// With steady-state ends the filter is exactly the Appendix C
    /// recursion, written out here with its coefficients computed from the
    /// standard's formulas, forward then backward.
    #[test]
    fn steady_state_ends_are_the_appendix_c_recursion() {
        let dt = 1.0 / 12_500.0;
        let cfc = 600.0;
        let wd = 2.0 * PI * cfc * 2.0775;
        let wa = (wd * dt / 2.0).sin() / (wd * dt / 2.0).cos();
        let d = 1.0 + 2f64.sqrt() * wa + wa * wa;
        let (a0, a1, a2) = (wa * wa / d, 2.0 * wa * wa / d, wa * wa / d);
        let b1 = -2.0 * (wa * wa - 1.0) / d;
        let b2 = (-1.0 + 2f64.sqrt() * wa - wa * wa) / d;
        let one_pass = |s: &[f64]| {
            let mut y = vec![0.0; s.len()];
            let (mut x1, mut x2, mut y1, mut y2) = (s[0], s[0], s[0], s[0]);
            for i in 0..s.len() {
                y[i] = a0 * s[i] + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2;
                x2 = x1;
                x1 = s[i];
                y2 = y1;
                y1 = y[i];
            }
            y
        };
        let x: Vec<f64> = (0..700)
            .map(|i| ((i * 37 % 101) as f64 - 50.0) + 20.0 * (i as f64 * 0.05).sin())
            .collect();
        let mut fwd = one_pass(&x);
        fwd.reverse();
        let mut expected = one_pass(&fwd);
        expected.reverse();
        let got = CfcFilter::new(cfc, dt, Standard::J211)
            .unwrap()
            .with_ends(EndTreatment::SteadyState)
            .apply(&x)
            .unwrap();
        for (i, (g, e)) in got.iter().zip(&expected).enumerate() {
            assert!((g - e).abs() < 1e-10, "sample {i}: {g} vs {e}");
        }
    }

    #[test]
    fn padding_is_ten_ms_or_a_hundred_samples_at_most_n_minus_one() {
        let f = |dt: f64| CfcFilter::new(60.0, dt, Standard::J211).unwrap();
        assert_eq!(f(1e-4).pad(100_000), 100);
        assert_eq!(f(1e-5).pad(100_000), 1000);
        assert_eq!(f(1e-3).pad(100_000), 100);
        assert_eq!(f(1e-4).pad(20), 19);
        assert_eq!(f(1e-4).pad(1), 0);
        assert_eq!(f(1e-4).with_ends(EndTreatment::Zero).pad(100_000), 0);
        // A record shorter than the padding still filters, to its length.
        let x = vec![5.0; 20];
        let y = f(1e-4).apply(&x).unwrap();
        assert_eq!(y.len(), 20);
        assert!(y.iter().all(|v| (v - 5.0).abs() < 1e-12));
        assert_eq!(f(1e-4).apply(&[7.5]).unwrap(), vec![7.5]);
        assert!(f(1e-4).apply(&[]).unwrap().is_empty());
    }

    #[test]
    fn refusals() {
        // 10 kHz carries CFC 1000, 9.99 kHz does not.
        assert!(CfcFilter::new(1000.0, 1e-4, Standard::J211).is_ok());
        match CfcFilter::new(1000.0, 1.0 / 9990.0, Standard::J211) {
            Err(FilterError::RateTooLow { min_rate, .. }) => assert_eq!(min_rate, 10_000.0),
            other => panic!("expected RateTooLow, got {other:?}"),
        }
        for cfc in [0.0, -60.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                CfcFilter::new(cfc, 1e-4, Standard::J211),
                Err(FilterError::BadCfc(_))
            ));
        }
        for dt in [0.0, -1e-4, f64::NAN] {
            assert!(matches!(
                CfcFilter::new(60.0, dt, Standard::J211),
                Err(FilterError::BadStep(_))
            ));
        }
        let f = CfcFilter::new(60.0, 1e-4, Standard::J211).unwrap();
        match f.apply(&[1.0, 2.0, f64::NAN, 3.0]) {
            Err(FilterError::NotFinite { index, .. }) => assert_eq!(index, 2),
            other => panic!("expected NotFinite, got {other:?}"),
        }
        // Any CFC > 0 is accepted when the rate carries it.
        let f = CfcFilter::new(13.0, 1e-3, Standard::J211).unwrap();
        assert!((f.design_frequency() - 13.0 * 2.0775).abs() < 1e-12);
    }

    fn grid(n: usize, dt: f64) -> Vec<f64> {
        (0..n).map(|i| i as f64 * dt).collect()
    }

    #[test]
    fn uniform_stamps_give_the_step_and_bad_ones_their_index() {
        let t = grid(1000, 1e-4);
        assert!((check_uniform(&t).unwrap() - 1e-4).abs() < 1e-18);
        // Jitter inside the tolerance is accepted.
        let mut j = t.clone();
        j[500] += 0.5 * UNIFORM_REL_TOL * 1e-4;
        assert!(check_uniform(&j).is_ok());
        // A missing sample: the one after the gap is named.
        let mut gap = t.clone();
        gap.remove(400);
        match check_uniform(&gap) {
            Err(UniformityError::NonUniform { index, .. }) => assert_eq!(index, 400),
            other => panic!("{other:?}"),
        }
        // A displaced stamp near the start is still the one named.
        let mut d = t.clone();
        d[1] += 0.3e-4;
        match check_uniform(&d) {
            Err(UniformityError::NonUniform { index, .. }) => assert_eq!(index, 1),
            other => panic!("{other:?}"),
        }
        let mut back = t.clone();
        back[700] = back[699];
        match check_uniform(&back) {
            Err(UniformityError::NonUniform { index, .. }) => assert_eq!(index, 700),
            other => panic!("{other:?}"),
        }
        let mut nan = t.clone();
        nan[3] = f64::NAN;
        assert!(matches!(
            check_uniform(&nan),
            Err(UniformityError::NotFinite { index: 3, .. })
        ));
        assert_eq!(check_uniform(&[0.0]), Err(UniformityError::TooFew(1)));
        assert!(matches!(
            check_uniform(&[0.0, 0.0, 0.0]),
            Err(UniformityError::NonUniform { index: 1, .. })
        ));
    }

    #[test]
    fn zero_offset_subtracts_the_pre_event_mean() {
        let t = grid(2000, 1e-4);
        let mut v: Vec<f64> = t.iter().map(|&t| 3.5 + (400.0 * t).sin()).collect();
        let expected: f64 = v[..=100].iter().sum::<f64>() / 101.0;
        let mean = zero_offset(&t, &mut v, 0.0, 0.01).unwrap();
        assert!((mean - expected).abs() < 1e-14);
        let after: f64 = v[..=100].iter().sum::<f64>() / 101.0;
        assert!(after.abs() < 1e-14);
        // Outside the record (0 .. 1999 x 1e-4 s) at either end, by more
        // than the slack: refused; within the slack: taken.
        assert_eq!(
            window_mean(&t, &v, 0.5, 0.6).unwrap_err().to_string(),
            format!(
                "the zero-offset window 0.5 .. 0.6 s ends after the record's last sample, at {} s",
                1999.0 * 1e-4
            )
        );
        assert_eq!(
            window_mean(&t, &v, -0.5, 0.0).unwrap_err().to_string(),
            "the zero-offset window -0.5 .. 0 s starts before the record's first sample, at 0 s"
        );
        assert!(window_mean(&t, &v, -1e-11, 0.01).is_ok());
        // Inside, between two samples.
        assert!(matches!(
            window_mean(&t, &v, 0.00003, 0.00006),
            Err(FilterError::EmptyWindow { .. })
        ));
        assert!(matches!(
            window_mean(&t, &v, 0.02, 0.01),
            Err(FilterError::BadWindow { .. })
        ));
        assert!(matches!(
            window_mean(&t[..10], &v, 0.0, 0.01),
            Err(FilterError::LengthMismatch { .. })
        ));
    }

    #[test]
    fn names_parse() {
        assert_eq!("j211".parse::<Standard>().unwrap(), Standard::J211);
        assert_eq!("ISO6487".parse::<Standard>().unwrap(), Standard::Iso6487);
        assert!("iso".parse::<Standard>().is_err());
        for e in [
            EndTreatment::Reflect,
            EndTreatment::SteadyState,
            EndTreatment::Zero,
        ] {
            assert_eq!(e.to_string().parse::<EndTreatment>().unwrap(), e);
        }
        assert!("mirror".parse::<EndTreatment>().is_err());
    }
}
