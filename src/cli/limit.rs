//! The bound on the samples a run writes (`--max-samples`): a closed grid
//! checked before the run starts, an open one (no `--end`) as its record is
//! read ([`Capped`]).

use anyhow::{bail, Result};
use clap::Args;
use nap_core::{TimeGrid, Vec6};
use nap_io::numbers::fmt_f64;

/// The most samples a run writes unless `--max-samples` says otherwise: a
/// billion rows is some 300 GB of trace, far beyond any crash test (a
/// 0.3 s record at 1 MHz is 300,001), and what a slip such as `--dt 1e-15`
/// or a stray time stamp of 1e9 s would otherwise write until the disk is
/// full.
pub const MAX_SAMPLES: u64 = 1_000_000_000;

/// 2^64, the first f64 past every u64.
const TWO_POW_64: f64 = 18_446_744_073_709_551_616.0;

/// Parses a count such as `--max-samples`: an integer, also in exponent
/// form (`2e9`), at least 1.
pub fn parse_count(s: &str) -> Result<u64, String> {
    let t = s.trim();
    if let Ok(n) = t.parse::<u64>() {
        if n >= 1 {
            return Ok(n);
        }
    }
    match t.parse::<f64>() {
        // At least 1, below 2^64 and whole: exactly a u64.
        Ok(f) if (1.0..TWO_POW_64).contains(&f) && f.fract() == 0.0 => Ok(f as u64),
        _ => Err(format!("expected a whole number >= 1, found {s}")),
    }
}

/// The bound on the samples a run writes (`--max-samples`), for naplab,
/// napfld (in [`RunFlags`](crate::cli::RunFlags)) and napcal plan: a run
/// that would write more is refused before it writes anything, with the
/// number and this flag.
#[derive(Debug, Clone, Args)]
pub struct SampleLimit {
    /// Refuse a run that would write more than N samples (rows), before it
    /// starts; N may be written 2e9.
    #[arg(long = "max-samples", value_name = "N", default_value_t = MAX_SAMPLES,
          value_parser = parse_count)]
    pub max_samples: u64,
}

impl SampleLimit {
    /// Refuses `samples` samples if they exceed the bound; `what` says what
    /// they are ("the run (0 to 1 s every 1e-9 s)").
    pub fn check(&self, samples: u64, what: &str) -> Result<()> {
        if samples > self.max_samples {
            bail!(
                "{what} would write {samples} samples, more than the limit of {}; give \
                 --max-samples {samples} to allow it",
                self.max_samples
            );
        }
        Ok(())
    }

    /// Refuses a closed grid longer than the bound (an open one is bounded
    /// as its record is read: [`RunFlags::cap`](crate::cli::RunFlags::cap)).
    pub fn check_grid(&self, grid: &TimeGrid) -> Result<()> {
        if grid.open {
            return Ok(());
        }
        self.check(
            grid.len(),
            &format!(
                "the run ({} to {} s every {} s)",
                fmt_f64(grid.start),
                fmt_f64(grid.t(grid.steps)),
                fmt_f64(grid.dt)
            ),
        )
    }
}

/// A record's samples bounded by [`RunFlags::cap`](crate::cli::RunFlags::cap).
pub struct Capped<I> {
    inner: I,
    start: Option<f64>,
    dt: Option<f64>,
    first: Option<f64>,
    limit: u64,
    name: String,
}

impl<I> Capped<I> {
    /// `samples` of `name`, failing at the first one past `limit` grid
    /// points from `start` (or the first sample's time) every `dt` (or the
    /// tidied first interval); with `limit` `u64::MAX` every sample passes.
    pub(super) fn new(
        samples: I,
        start: Option<f64>,
        dt: Option<f64>,
        limit: u64,
        name: &str,
    ) -> Self {
        Capped {
            inner: samples,
            start,
            dt,
            first: None,
            limit,
            name: name.to_string(),
        }
    }
}

impl<I, E> Iterator for Capped<I>
where
    I: Iterator<Item = Result<(f64, Vec6), E>>,
{
    type Item = Result<(f64, Vec6), CapError<E>>;

    fn next(&mut self) -> Option<Self::Item> {
        let (t, v) = match self.inner.next()? {
            Ok(s) => s,
            Err(e) => return Some(Err(CapError::Source(e))),
        };
        if self.limit == u64::MAX {
            return Some(Ok((t, v)));
        }
        let first = *self.first.get_or_insert(t);
        if self.dt.is_none() && t > first {
            self.dt = Some(nap_core::decimal::tidy_step(t - first));
        }
        let start = self.start.unwrap_or(first);
        if let Some(dt) = self.dt.filter(|dt| *dt > 0.0) {
            // Grid points from the start to t: a lower bound of the run's.
            let points = ((t - start) / dt).floor() + 1.0;
            if points > self.limit as f64 {
                return Some(Err(CapError::TooLong {
                    name: self.name.clone(),
                    t,
                    points,
                    start,
                    dt,
                    limit: self.limit,
                }));
            }
        }
        Some(Ok((t, v)))
    }
}

/// A bounded record's error: the reader's own, or a sample too far out.
#[derive(Debug)]
pub enum CapError<E> {
    /// The reader's error, as it is.
    Source(E),
    /// A sample at `t` makes the open grid longer than `limit`.
    TooLong {
        /// The record.
        name: String,
        /// The sample's time (s).
        t: f64,
        /// Grid points up to it.
        points: f64,
        /// The grid's start (s).
        start: f64,
        /// Its step (s).
        dt: f64,
        /// The bound.
        limit: u64,
    },
}

impl<E: std::fmt::Display> std::fmt::Display for CapError<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CapError::Source(e) => e.fmt(f),
            CapError::TooLong {
                name,
                t,
                points,
                start,
                dt,
                limit,
            } => write!(
                f,
                "{name}: a sample at t = {} s makes the run (from {} s every {} s to the \
                 record's end) write at least {points:.0} samples, more than the limit of \
                 {limit}; give --end, or --max-samples N to allow it",
                fmt_f64(*t),
                fmt_f64(*start),
                fmt_f64(*dt)
            ),
        }
    }
}

impl<E: std::error::Error> std::error::Error for CapError<E> {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CapError::Source(e) => e.source(),
            CapError::TooLong { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_read_in_either_form_and_only_whole() {
        assert_eq!(parse_count("1000000000"), Ok(MAX_SAMPLES));
        assert_eq!(parse_count("2e9"), Ok(2_000_000_000));
        assert_eq!(parse_count(" 17 "), Ok(17));
        for bad in ["0", "-3", "1.5", "2.5e0", "nan", "inf", "1e20", "x"] {
            assert!(parse_count(bad).is_err(), "{bad} was accepted");
        }
    }

    #[test]
    fn a_closed_grid_longer_than_the_bound_is_refused_with_the_flag() {
        let limit = SampleLimit { max_samples: 100 };
        let grid = TimeGrid::new(0.0, 0.1, 0.001).unwrap();
        assert_eq!(
            format!("{:#}", limit.check_grid(&grid).unwrap_err()),
            "the run (0.0 to 0.1 s every 0.001 s) would write 101 samples, more than the limit \
             of 100; give --max-samples 101 to allow it"
        );
        assert!(SampleLimit { max_samples: 101 }.check_grid(&grid).is_ok());
        assert!(limit
            .check_grid(&TimeGrid::open(0.0, 1e-9).unwrap())
            .is_ok());
    }
}
