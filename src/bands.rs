//! napfld `--covariance`: the corrected trace with its bands, a path of its
//! own beside napfld's streaming one (the nominal correction is the same
//! `field_run`, so the 16 trace columns are byte for byte napfld's without
//! `--covariance`; `tests/napfld_bands.rs` checks it).
//!
//! The covariance's mean is replaced by the coefficients of `--coef`: the
//! bands are those of the correction napfld writes, about the coefficients
//! it uses (a naptol covariance about a perfect package is then the spread
//! of a real package about its nominal coefficients; a napcal fit's is
//! about its own). See docs/UNCERTAINTY.md for what the bands include.

use anyhow::{anyhow, Context, Result};
use nap_core::bands::{monte_carlo_bands_with, BandError};
use nap_core::constants::G;
use nap_core::criteria::{summarize, CriteriaError, Summary, SummaryOptions};
use nap_core::uncertainty::CoefficientCovariance;
use nap_core::TraceSample;
use nap_core::{Method, Signal, SystemMatrices, TimeGrid, Vec3};
use nap_io::output::create_output;
use nap_io::reference::Reference;

/// What the bands path needs besides the signal.
pub struct BandRun<'a> {
    /// The `--covariance` file.
    pub covariance: &'a str,
    /// The coefficients of `--coef`.
    pub sys: &'a SystemMatrices,
    /// Output grid, integration method and initial angular velocity.
    pub grid: TimeGrid,
    /// Integration of the angular velocity.
    pub method: Method,
    /// Initial angular velocity (rad/s).
    pub omega0: Vec3,
    /// Coefficient draws.
    pub draws: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// Output file (None: stdout).
    pub output: Option<&'a str>,
    /// The criteria file (`--criteria`), if asked for.
    pub criteria: Option<&'a str>,
    /// The reference trace, already opened.
    pub reference: Option<Reference<Box<dyn std::io::BufRead>>>,
}

/// napinj's summary of a corrected trace with its default options
/// (package axes, the average BrIC set): the linear acceleration in g as a
/// trace file carries it (`truth / G`, the same f64 napinj reads back).
fn summary_of(trace: &[TraceSample]) -> Result<Summary, CriteriaError> {
    let times: Vec<f64> = trace.iter().map(|s| s.time).collect();
    let linear: Vec<Vec3> = trace
        .iter()
        .map(|s| Vec3::new(s.truth[3] / G, s.truth[4] / G, s.truth[5] / G))
        .collect();
    let wdot: Vec<Vec3> = trace
        .iter()
        .map(|s| Vec3::new(s.truth[0], s.truth[1], s.truth[2]))
        .collect();
    let w: Vec<Vec3> = trace.iter().map(|s| s.w).collect();
    summarize(
        "bands",
        &times,
        &linear,
        &wdot,
        &w,
        &SummaryOptions::default(),
    )
}

/// Corrects `signal` with bands and writes the trace with its sd columns
/// (`nap_io::bands`); `signal_error` turns the signal's errors into the
/// tool's message.
pub fn write_band_run<S: Signal>(
    run: BandRun<'_>,
    signal: S,
    signal_error: impl Fn(S::Error) -> anyhow::Error,
) -> Result<()>
where
    S::Error: std::fmt::Display,
{
    let file = nap_io::covariance::read_covariance_path(run.covariance)?;
    let cov = CoefficientCovariance::new(run.sys.coefficients(), file.covariance().clone())
        .with_context(|| format!("{}: the covariance", run.covariance))?;
    let hook = run.criteria.map(|_| summary_of);
    let (bands, per_draw) = monte_carlo_bands_with(
        &cov, signal, run.grid, run.method, run.omega0, run.draws, run.seed, hook,
    )
    .map_err(|e| match e {
        BandError::Signal(s) => signal_error(s),
        BandError::TooFewDraws { .. } => anyhow!("{e}; give --draws 2 or more"),
        other => anyhow!("{}: {other}", run.covariance),
    })?;
    let mut reference = run.reference;
    if let Some(r) = reference.as_mut() {
        for b in &bands.samples {
            r.compare(&b.sample())
                .map_err(crate::cli::reference_error)?;
        }
    }
    let criteria = match run.criteria {
        None => None,
        Some(path) => {
            let nominal: Vec<TraceSample> = bands.samples.iter().map(|b| b.sample()).collect();
            let nominal = summary_of(&nominal).context("the criteria of the nominal correction")?;
            let draws = per_draw
                .into_iter()
                .enumerate()
                .map(|(d, s)| s.with_context(|| format!("the criteria of coefficient draw {d}")))
                .collect::<Result<Vec<_>>>()?;
            Some((path, nominal, draws))
        }
    };
    let mut out = create_output(run.output)?;
    nap_io::bands::write_bands(&mut out, &bands.samples).map_err(|e| out.error(e))?;
    let mut crit_out = match &criteria {
        Some((path, nominal, draws)) => {
            let mut c = create_output(Some(path))?;
            nap_io::bands::write_criteria(&mut c, nominal, draws).map_err(|e| c.error(e))?;
            Some(c)
        }
        None => None,
    };
    out.commit()?;
    if let Some(c) = crit_out.take() {
        c.commit()?;
    }
    if let Some(r) = reference {
        eprint!("{}", r.finish());
    }
    Ok(())
}
