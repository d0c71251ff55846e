//! Bands on corrected traces (docs/UNCERTAINTY.md, "Bands on a corrected trace
//! (library side of part 2)"): how far the field correction of one measured
//! record could be off because the package's coefficients are uncertain.
//!
//! Given the mean and covariance of the 78 coefficients
//! ([`CoefficientCovariance`], from `uncertainty` or from a calibration) and
//! a measured record, [`monte_carlo_bands`] corrects the record once with
//! the mean coefficients (the *nominal* correction, what a lab reports) and
//! `draws` more times with coefficient sets drawn from the covariance
//! ([`CoefficientSampler`]), each through the whole field correction
//! ([`field_run`]: `[C], [D], [E]` from the drawn `[A+I], [B], [BI]`, the
//! angular velocity integrated as the corrected angular acceleration
//! dictates). At every sample it gives the standard deviation of each
//! corrected output and of the estimated angular velocity over the draws.
//!
//! Why the nominal correction plus or minus `k` of these standard deviations
//! is a band on the truth: with the package's true coefficients the
//! correction returns the true motion (to integration error), so the error
//! of the nominal correction is the correction with the nominal less the
//! correction with the true coefficients. If the true coefficients are
//! distributed as the covariance says, that error is distributed as the
//! spread of the drawn corrections about the nominal one, as long as the
//! correction is close to linear in the coefficients over their spread.
//! `tests/bands.rs` checks the coverage over simulated packages: calibrated
//! for calibration-sized tolerances (0.1 g, 1 %, 0.002 in); for an
//! uncalibrated package (Appendix A's 1 g biases) calibrated mid pulse but
//! conservative by its end, where the nominal correction's own angular
//! velocity is off by a large fraction (a 1 g bias over 1.5 in integrates to
//! 26 rad/s in 0.1 s) and the drawn corrections spread wider than its error
//! (about 1.6 times, angular channels).
//!
//! What is not in the band: sensor noise, `omega0`'s own uncertainty (it is
//! taken as given), the sample rate and integration error, and anything the
//! covariance leaves out (see `uncertainty`).
//!
//! The record is read once: the nominal correction records every value it
//! asks of the signal (the times asked depend only on the grid and the
//! method, not on the coefficients), and every draw replays them, so a
//! draw costs only the correction itself. The draws run in parallel
//! (rayon); each draw's generator is seeded from `seed` and the draw's
//! index, and the sums are added in a fixed order, so the result does not
//! depend on the number of threads.

use crate::field::field_run;
use crate::random::Normal;
use crate::run::Method;
use crate::signal::Signal;
use crate::system::{SystemError, SystemMatrices};
use crate::uncertainty::{CoefficientCovariance, CoefficientSampler, UncertaintyError};
use crate::TraceSample;
use crate::{TimeGrid, Vec3, Vec6};
use rayon::prelude::*;
use std::convert::Infallible;
use thiserror::Error;

/// Quantities per sample: the corrected angular accelerations x, y, z
/// (rad/s^2), linear x, y, z (in/s^2), and the angular velocity x, y, z
/// (rad/s).
pub const QUANTITIES: usize = 9;

/// Draws summed together before the sums are combined: the unit of the
/// fixed summation order.
const BLOCK: usize = 8;

/// SplitMix64's increment: the stream of draw `d` starts `d * 2^20` of them
/// after the seed, so the streams of different draws never overlap (a draw
/// takes 78 normals, two per uniform pair).
const STREAM_SPACING: u64 = 0x9e37_79b9_7f4a_7c15 << 20;

/// One sample of the bands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Time (s).
    pub time: f64,
    /// The correction with the mean coefficients: [`QUANTITIES`] values.
    pub nominal: [f64; QUANTITIES],
    /// Their standard deviations over the coefficient draws.
    pub sd: [f64; QUANTITIES],
    /// The measured values the nominal correction was given at `time`
    /// (angular rad/s^2, linear in/s^2): the uncorrected trace beside it.
    pub measured: Vec6,
}

impl Band {
    /// The nominal correction as a trace sample: `w` the estimated angular
    /// velocity, `truth` the corrected accelerations, `measured` the
    /// input, as `field_run` gives them.
    pub fn sample(&self) -> TraceSample {
        let v = &self.nominal;
        TraceSample {
            time: self.time,
            w: Vec3::new(v[6], v[7], v[8]),
            truth: Vec6::from_column_slice(&v[..6]),
            measured: self.measured,
        }
    }
}

/// The bands of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct Bands {
    /// One per sample of the correction.
    pub samples: Vec<Band>,
    /// Number of coefficient draws.
    pub draws: usize,
    /// The seed.
    pub seed: u64,
}

/// Why bands cannot be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BandError<E> {
    /// Fewer than two draws: no standard deviation.
    #[error("bands need at least 2 draws, found {draws}")]
    TooFewDraws {
        /// The number asked for.
        draws: usize,
    },
    /// The covariance cannot be sampled.
    #[error(transparent)]
    Covariance(UncertaintyError),
    /// The mean coefficients give no field matrices.
    #[error("the mean coefficients: {0}")]
    Mean(SystemError),
    /// A drawn coefficient set gives no field matrices (the covariance is so
    /// wide that [A+I] can become singular).
    #[error("coefficient draw {draw}: {source}")]
    Draw {
        /// Index of the draw.
        draw: usize,
        /// Why.
        source: SystemError,
    },
    /// The signal failed.
    #[error(transparent)]
    Signal(E),
    /// A draw's correction read the record differently from the nominal
    /// one, or gave another number of samples (cannot happen: a bug).
    #[error("coefficient draw {draw} read the record differently from the nominal correction")]
    Replay {
        /// Index of the draw.
        draw: usize,
    },
    /// A correction went non-finite: the drawn coefficients make the
    /// angular-velocity equation blow up within the record (its `-[D] p(w)`
    /// term is quadratic in `w`), so no band exists there. `draw` is `None`
    /// for the nominal correction.
    #[error(
        "the correction{} is not finite at t = {time} s: the coefficients' spread is too wide \
         for this record",
        match draw { Some(d) => format!(" of coefficient draw {d}"), None => String::new() }
    )]
    NonFinite {
        /// Index of the draw.
        draw: Option<usize>,
        /// Time of the first non-finite sample.
        time: f64,
    },
}

/// One call of a field run to its signal, recorded.
#[derive(Debug, Clone, Copy)]
enum Call {
    At(f64, Vec6),
    Reaches(f64, bool),
}

/// The signal that records what the nominal correction asks.
struct Recorder<'a, S> {
    signal: S,
    calls: &'a mut Vec<Call>,
}

impl<S: Signal> Signal for Recorder<'_, S> {
    type Error = S::Error;
    fn at(&mut self, t: f64) -> Result<Vec6, S::Error> {
        let v = self.signal.at(t)?;
        self.calls.push(Call::At(t, v));
        Ok(v)
    }
    fn reaches(&mut self, t: f64) -> Result<bool, S::Error> {
        let r = self.signal.reaches(t)?;
        self.calls.push(Call::Reaches(t, r));
        Ok(r)
    }
}

/// A draw asked its replayed signal something the nominal correction did
/// not (cannot happen: the times depend on the grid and method only).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Diverged;

/// The recorded calls, replayed in order.
struct Replay<'a> {
    calls: &'a [Call],
    next: usize,
}

impl Signal for Replay<'_> {
    type Error = Diverged;
    fn at(&mut self, t: f64) -> Result<Vec6, Diverged> {
        match self.calls.get(self.next) {
            Some(Call::At(u, v)) if *u == t => {
                self.next += 1;
                Ok(*v)
            }
            _ => Err(Diverged),
        }
    }
    fn reaches(&mut self, t: f64) -> Result<bool, Diverged> {
        match self.calls.get(self.next) {
            Some(Call::Reaches(u, r)) if *u == t => {
                self.next += 1;
                Ok(*r)
            }
            _ => Err(Diverged),
        }
    }
}

/// The [`QUANTITIES`] values of a sample: corrected accelerations, then the
/// angular velocity.
#[inline]
fn quantities(s: &TraceSample) -> [f64; QUANTITIES] {
    let mut v = [0.0; QUANTITIES];
    v[..6].copy_from_slice(s.truth.as_slice());
    v[6..].copy_from_slice(s.w.as_slice());
    v
}

/// A correction's samples: time and the [`QUANTITIES`] values, and the
/// measured values.
type Trace = Vec<(f64, [f64; QUANTITIES], Vec6)>;

/// The [`QUANTITIES`] values of every sample of a field correction.
fn correct<S: Signal>(
    sys: &SystemMatrices,
    signal: S,
    grid: TimeGrid,
    method: Method,
    omega0: Vec3,
) -> Result<Result<Trace, S::Error>, SystemError> {
    let fm = sys.field()?;
    Ok(field_run(fm, signal, grid, method, omega0)
        .map(|s| s.map(|s| (s.time, quantities(&s), s.measured)))
        .collect())
}

/// Sums over a block of draws: of `x - nominal` and its square, per sample
/// and quantity; and what the per-draw hook returned, in draw order.
struct Sums<R> {
    s1: Vec<[f64; QUANTITIES]>,
    s2: Vec<[f64; QUANTITIES]>,
    per_draw: Vec<R>,
}

impl<R> Sums<R> {
    fn new(n: usize) -> Sums<R> {
        Sums {
            s1: vec![[0.0; QUANTITIES]; n],
            s2: vec![[0.0; QUANTITIES]; n],
            per_draw: Vec::new(),
        }
    }
    fn add(&mut self, o: Sums<R>) {
        for (a, b) in self.s1.iter_mut().zip(&o.s1) {
            a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
        }
        for (a, b) in self.s2.iter_mut().zip(&o.s2) {
            a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
        }
        self.per_draw.extend(o.per_draw);
    }
}

/// Monte Carlo bands of the field correction of `signal` (a measured
/// record, e.g. a [`crate::SampleStream`]), on `grid`, by `method`, from
/// `omega0`, over `draws` coefficient sets drawn from `cov` with `seed`.
pub fn monte_carlo_bands<S: Signal>(
    cov: &CoefficientCovariance,
    signal: S,
    grid: TimeGrid,
    method: Method,
    omega0: Vec3,
    draws: usize,
    seed: u64,
) -> Result<Bands, BandError<S::Error>> {
    let none: Option<fn(&[TraceSample])> = None;
    monte_carlo_bands_with(cov, signal, grid, method, omega0, draws, seed, none).map(|b| b.0)
}

/// [`monte_carlo_bands`], and `per_draw` applied to each draw's whole
/// corrected trace (e.g. its injury criteria), returned in draw order: the
/// same draws as the bands', so the spread of anything computed from a
/// corrected trace comes with them. A draw's trace is held only while its
/// hook runs (one per thread at a time).
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo_bands_with<S, R, F>(
    cov: &CoefficientCovariance,
    signal: S,
    grid: TimeGrid,
    method: Method,
    omega0: Vec3,
    draws: usize,
    seed: u64,
    per_draw: Option<F>,
) -> Result<(Bands, Vec<R>), BandError<S::Error>>
where
    S: Signal,
    R: Send,
    F: Fn(&[TraceSample]) -> R + Sync,
{
    if draws < 2 {
        return Err(BandError::TooFewDraws { draws });
    }
    let sampler = CoefficientSampler::new(cov).map_err(BandError::Covariance)?;
    let mean = SystemMatrices::from_coefficients(cov.mean());
    let mut calls = Vec::new();
    let recorder = Recorder {
        signal,
        calls: &mut calls,
    };
    let nominal = correct(&mean, recorder, grid, method, omega0)
        .map_err(BandError::Mean)?
        .map_err(BandError::Signal)?;
    check_finite(&nominal, None)?;
    let n = nominal.len();
    let hook = per_draw.as_ref();
    // A draw never touches the signal, so its errors carry no signal error
    // (and can cross threads whatever the signal's error type).
    let block = |b: usize| -> Result<Sums<R>, BandError<Infallible>> {
        let mut sums = Sums::new(n);
        let mut trace: Vec<TraceSample> = Vec::new();
        for d in b * BLOCK..((b + 1) * BLOCK).min(draws) {
            let mut rng = Normal::new(seed.wrapping_add((d as u64).wrapping_mul(STREAM_SPACING)));
            let sys = SystemMatrices::from_coefficients(&sampler.draw(&mut rng));
            let replay = Replay {
                calls: &calls,
                next: 0,
            };
            // The replay holds every value the run asks for (the times
            // depend on the grid and the method only), so the run gives the
            // nominal run's samples; anything else is reported, not assumed.
            let fm = sys
                .field()
                .map_err(|source| BandError::Draw { draw: d, source })?;
            let mut count = 0;
            trace.clear();
            for (sample, (_, x0, _)) in field_run(fm, replay, grid, method, omega0).zip(&nominal) {
                let sample = sample.map_err(|Diverged| BandError::Replay { draw: d })?;
                let x = quantities(&sample);
                if !x.iter().all(|v| v.is_finite()) {
                    return Err(BandError::NonFinite {
                        draw: Some(d),
                        time: sample.time,
                    });
                }
                let (s1, s2) = (&mut sums.s1[count], &mut sums.s2[count]);
                for q in 0..QUANTITIES {
                    let e = x[q] - x0[q];
                    s1[q] += e;
                    s2[q] += e * e;
                }
                if hook.is_some() {
                    trace.push(sample);
                }
                count += 1;
            }
            if count != n {
                return Err(BandError::Replay { draw: d });
            }
            if let Some(h) = hook {
                sums.per_draw.push(h(&trace));
            }
        }
        Ok(sums)
    };
    // Blocks in parallel, a wave of them at a time (bounded memory), added
    // into the total in block order (a result independent of the threads).
    let blocks = draws.div_ceil(BLOCK);
    let wave = rayon::current_num_threads().max(1);
    let mut total = Sums::new(n);
    for start in (0..blocks).step_by(wave) {
        let partial: Vec<Result<Sums<R>, BandError<Infallible>>> = (start
            ..(start + wave).min(blocks))
            .into_par_iter()
            .map(block)
            .collect();
        for p in partial {
            total.add(p.map_err(widen)?);
        }
    }
    let m = draws as f64;
    let samples = nominal
        .iter()
        .enumerate()
        .map(|(i, (time, x0, measured))| Band {
            time: *time,
            nominal: *x0,
            measured: *measured,
            sd: std::array::from_fn(|q| {
                let (s1, s2) = (total.s1[i][q], total.s2[i][q]);
                // Rounding can leave a spread-less quantity at -1e-300.
                let v = (s2 - s1 * s1 / m) / (m - 1.0);
                if v > 0.0 {
                    v.sqrt()
                } else {
                    0.0
                }
            }),
        })
        .collect();
    Ok((
        Bands {
            samples,
            draws,
            seed,
        },
        total.per_draw,
    ))
}

/// A draw's error as an error of the whole computation.
fn widen<E>(e: BandError<Infallible>) -> BandError<E> {
    match e {
        BandError::TooFewDraws { draws } => BandError::TooFewDraws { draws },
        BandError::Covariance(c) => BandError::Covariance(c),
        BandError::Mean(m) => BandError::Mean(m),
        BandError::Draw { draw, source } => BandError::Draw { draw, source },
        BandError::Signal(never) => match never {},
        BandError::Replay { draw } => BandError::Replay { draw },
        BandError::NonFinite { draw, time } => BandError::NonFinite { draw, time },
    }
}

/// The first non-finite sample of a correction, as an error.
fn check_finite<E>(run: &Trace, draw: Option<usize>) -> Result<(), BandError<E>> {
    match run
        .iter()
        .find(|(_, x, _)| !x.iter().all(|v| v.is_finite()))
    {
        Some((time, _, _)) => Err(BandError::NonFinite { draw, time: *time }),
        None => Ok(()),
    }
}

/// The sample standard deviation (`N - 1`) of `values`, two-pass (about
/// their own mean); 0 for fewer than two values. For the spread over the
/// draws of anything computed from each draw's trace
/// ([`monte_carlo_bands_with`]), as the bands' own sds are.
pub fn sample_sd(values: &[f64]) -> f64 {
    let n = values.len();
    if n < 2 {
        return 0.0;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let ss: f64 = values.iter().map(|v| (v - mean).powi(2)).sum();
    (ss / (n - 1) as f64).sqrt()
}
