//! The flag blocks that several tools flatten into their `Args`: the
//! analytic pulses, a run's grid and initial state, how channels are read,
//! and how each raw channel is processed.

use super::limit::{Capped, SampleLimit};
use super::values::{
    parse_cfc, parse_delimiter, parse_finite, parse_omega0, parse_pulse, parse_step,
    parse_time_column, parse_time_unit, parse_window, EndsArg, FillArg, StandardArg,
};
use anyhow::Result;
use clap::Args;
use nap_core::{Pulse, PulseSet, TimeGrid, Vec3, Vec6};
use nap_io::channels::{Processing, ReadOptions};
use nap_io::delimited::{DelimitedOptions, TimeColumn};
use nap_io::isomme::{Fill, IsoUnit};
use nap_io::numbers::fmt_f64;

/// The six analytic input flags (`nap_core::Pulse`: halfsine, sine, const);
/// each defaults to zero.
#[derive(Debug, Clone, Args)]
pub struct PulseArgs {
    /// Angular acceleration about x (rad/s^2): halfsine:PEAK,DURATION |
    /// sine:AMPLITUDE,FREQ_HZ[,PHASE_RAD] | const:VALUE
    #[arg(long = "wdot-x", value_name = "SPEC", value_parser = parse_pulse)]
    pub wdot_x: Option<Pulse>,
    /// Angular acceleration about y (rad/s^2), same SPEC forms
    #[arg(long = "wdot-y", value_name = "SPEC", value_parser = parse_pulse)]
    pub wdot_y: Option<Pulse>,
    /// Angular acceleration about z (rad/s^2), same SPEC forms
    #[arg(long = "wdot-z", value_name = "SPEC", value_parser = parse_pulse)]
    pub wdot_z: Option<Pulse>,
    /// Linear acceleration along x (g), same SPEC forms
    #[arg(long = "acc-x", value_name = "SPEC", value_parser = parse_pulse)]
    pub acc_x: Option<Pulse>,
    /// Linear acceleration along y (g), same SPEC forms
    #[arg(long = "acc-y", value_name = "SPEC", value_parser = parse_pulse)]
    pub acc_y: Option<Pulse>,
    /// Linear acceleration along z (g), same SPEC forms
    #[arg(long = "acc-z", value_name = "SPEC", value_parser = parse_pulse)]
    pub acc_z: Option<Pulse>,
}

impl PulseArgs {
    /// Whether any pulse flag was given.
    pub fn any(&self) -> bool {
        self.specs().iter().any(|(_, s)| s.is_some())
    }

    fn specs(&self) -> [(&'static str, &Option<Pulse>); 6] {
        [
            ("--wdot-x", &self.wdot_x),
            ("--wdot-y", &self.wdot_y),
            ("--wdot-z", &self.wdot_z),
            ("--acc-x", &self.acc_x),
            ("--acc-y", &self.acc_y),
            ("--acc-z", &self.acc_z),
        ]
    }

    /// The pulse set (absent channels zero).
    pub fn pulses(&self) -> PulseSet {
        let mut out = PulseSet::ZERO;
        for (i, (_, spec)) in self.specs().into_iter().enumerate() {
            let p = spec.unwrap_or(Pulse::ZERO);
            if i < 3 {
                out.angular[i] = p;
            } else {
                out.linear_g[i - 3] = p;
            }
        }
        out
    }
}

/// The flags of a run's time grid and initial state, which naplab and
/// napfld share, and the bound on its length. Their help says each tool's
/// own defaults, set with
/// [`parse_with_help`](crate::cli::parse_with_help).
#[derive(Debug, Clone, Args)]
pub struct RunFlags {
    /// Output time step (s).
    #[arg(long, value_parser = parse_step)]
    pub dt: Option<f64>,
    /// First output time (s).
    #[arg(long, value_parser = parse_finite)]
    pub start: Option<f64>,
    /// Last output time (s), inclusive.
    #[arg(long, value_parser = parse_finite)]
    pub end: Option<f64>,
    /// Initial angular velocity WX,WY,WZ (rad/s).
    #[arg(long, value_parser = parse_omega0, value_name = "WX,WY,WZ", allow_hyphen_values = true)]
    pub omega0: Option<Vec3>,
    /// The bound on the run's samples (`--max-samples`).
    #[command(flatten)]
    pub limit: SampleLimit,
}

impl RunFlags {
    /// The initial angular velocity (rad/s): `--omega0`, or at rest.
    pub fn omega0(&self) -> Vec3 {
        self.omega0.unwrap_or_else(Vec3::zeros)
    }

    /// Refuses a closed grid longer than `--max-samples`.
    pub fn check_grid(&self, grid: &TimeGrid) -> Result<()> {
        self.limit.check_grid(grid)
    }

    /// The measured record `samples` of `name`, bounded for a run without
    /// `--end` (whose grid runs to the record's last sample, unknown until
    /// the end): as soon as a sample lies so far from the start that the
    /// grid would pass `--max-samples`, the stream fails, before the run
    /// has written anything near that many. The grid's start and step are
    /// taken as napfld takes them: `--start` or the first sample's time,
    /// `--dt` or the tidied first interval. With `--end` the grid is known
    /// and checked up front ([`RunFlags::check_grid`]); the samples pass.
    pub fn cap<I, E>(&self, samples: I, name: &str) -> Capped<I>
    where
        I: Iterator<Item = Result<(f64, Vec6), E>>,
    {
        let limit = match self.end {
            Some(_) => u64::MAX,
            None => self.limit.max_samples,
        };
        Capped::new(samples, self.start, self.dt, limit, name)
    }
}

/// The channel-reading flags that the tools taking channels share
/// (expfile, nap9, napcfc): the NOVALUE policy of ISO-MME channels and how
/// CSV columns are read. Units of CSV columns are the tool's unit flag for
/// channels that state none (as for ASCII files).
#[derive(Debug, Clone, Args)]
pub struct ChannelFlags {
    /// Fill NOVALUE samples inside an ISO-MME channel: linear (a straight
    /// line between the valid samples either side) or hold (the previous
    /// valid sample) [default: a NOVALUE sample is an error naming it]
    #[arg(long, value_enum, ignore_case = true, value_name = "HOW")]
    pub fill: Option<FillArg>,
    /// Delimiter of CSV channels (FILE:NAME): one character or `tab`
    /// [default: the commonest of tab, `;`, `,` in the header row]
    #[arg(long = "csv-delimiter", value_name = "C", value_parser = parse_delimiter)]
    pub csv_delimiter: Option<u8>,
    /// Time column of CSV channels: its header, #K (1-based) or none
    /// [default: the first column headed t, time, `Time (s)` ...]
    #[arg(long = "csv-time", value_name = "NAME|#K|none", value_parser = parse_time_column)]
    pub csv_time: Option<TimeColumn>,
    /// Unit of the CSV time column: s, ms or us
    #[arg(long = "csv-time-unit", value_name = "UNIT", default_value = "s",
          value_parser = parse_time_unit)]
    pub csv_time_unit: IsoUnit,
    /// Lines before the header row of CSV channels (a logger's preamble)
    #[arg(long = "csv-skip", value_name = "N", default_value_t = 0)]
    pub csv_skip: usize,
}

impl ChannelFlags {
    /// The read options these flags give, for a tool that uses the first
    /// `samples` samples.
    pub fn options(&self, samples: Option<usize>) -> ReadOptions {
        ReadOptions {
            fill: self.fill.map_or(Fill::Refuse, Fill::from),
            delimited: DelimitedOptions {
                delimiter: self.csv_delimiter,
                time: self.csv_time.clone().unwrap_or_default(),
                unit: None,
                time_unit: self.csv_time_unit,
                skip_lines: self.csv_skip,
            },
            samples,
        }
    }
}

/// The processing flags of each raw channel that expfile and nap9 share:
/// the zero-offset correction and the CFC filter (SAE J211-1).
#[derive(Debug, Clone, Args)]
pub struct ProcessFlags {
    /// Filter each channel with the SAE J211-1 CFC filter of class N (Hz:
    /// 60, 180, 600, 1000; at least 10 samples per cycle of N) before it is
    /// used. The filter runs forward and backward over the whole record, so
    /// each channel is read whole into memory: about 16 bytes a sample per
    /// channel while it is filtered (without --cfc, memory is flat in the
    /// record's length)
    #[arg(long, value_name = "N", value_parser = parse_cfc)]
    pub cfc: Option<f64>,
    /// Design frequency of --cfc: j211 (2.0775 x CFC) or iso6487 (2.0833 x
    /// CFC)
    #[arg(long, value_enum, ignore_case = true, default_value_t = StandardArg::J211)]
    pub standard: StandardArg,
    /// End treatment of --cfc: reflect (odd reflection over max(10 ms, 100
    /// samples)), steady, zero
    #[arg(long = "cfc-ends", value_enum, ignore_case = true, default_value_t = EndsArg::Reflect)]
    pub cfc_ends: EndsArg,
    /// Subtract each channel's mean over the pre-event window T0..T1 (s),
    /// which must lie inside the record, before filtering and combining
    /// (the samples up to T1 are held)
    #[arg(long, value_name = "T0,T1", value_parser = parse_window, allow_hyphen_values = true)]
    pub zero: Option<(f64, f64)>,
}

impl ProcessFlags {
    /// The processing these flags ask for.
    pub fn processing(&self) -> Processing {
        Processing {
            zero: self.zero,
            cfc: self.cfc.map(|cfc| nap_io::channels::CfcSpec {
                cfc,
                standard: self.standard.into(),
                ends: self.cfc_ends.into(),
            }),
        }
    }

    /// A line of provenance, empty when nothing is done:
    /// `zero offset over -0.02..-0.002 s; CFC 1000 (j211, reflect ends)`.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if let Some((t0, t1)) = self.zero {
            parts.push(format!(
                "zero offset over {}..{} s",
                fmt_f64(t0),
                fmt_f64(t1)
            ));
        }
        if let Some(c) = self.cfc {
            let std = match self.standard {
                StandardArg::J211 => "j211",
                StandardArg::Iso6487 => "iso6487",
            };
            let ends = match self.cfc_ends {
                EndsArg::Reflect => "reflect",
                EndsArg::Steady => "steady",
                EndsArg::Zero => "zero",
            };
            // `180`, not `180.0`: the class as a user types it.
            parts.push(format!("CFC {c} ({std}, {ends} ends)"));
        }
        parts.join("; ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::limit::CapError;
    use nap_io::error::ParseError;

    fn flags(start: Option<f64>, dt: Option<f64>, end: Option<f64>, max: u64) -> RunFlags {
        RunFlags {
            dt,
            start,
            end,
            omega0: None,
            limit: SampleLimit { max_samples: max },
        }
    }

    /// The times a capped record lets through before it fails, and the
    /// failure's grid points.
    fn through(run: &RunFlags, times: &[f64]) -> (usize, Option<f64>) {
        let samples = times
            .iter()
            .map(|&t| Ok::<_, ParseError>((t, Vec6::zeros())));
        let mut passed = 0;
        for s in run.cap(samples, "r.dat") {
            match s {
                Ok(_) => passed += 1,
                Err(CapError::TooLong { points, .. }) => return (passed, Some(points)),
                Err(CapError::Source(e)) => panic!("{e}"),
            }
        }
        (passed, None)
    }

    #[test]
    fn an_open_grid_is_refused_at_the_first_sample_that_passes_the_bound() {
        let times = [0.0, 0.001, 0.002, 0.5, 10.0];
        // dt from the first interval, 0.001 s: 0.5 s is grid point 501, 10 s
        // point 10001.
        assert_eq!(
            through(&flags(None, None, None, 1000), &times),
            (4, Some(10_001.0))
        );
        assert_eq!(through(&flags(None, None, None, 10_001), &times), (5, None));
        // --dt and --start set the grid: from 0.25 s every 0.5 s, 10 s is
        // point 20 (floor(9.75 / 0.5) + 1).
        assert_eq!(
            through(&flags(Some(0.25), Some(0.5), None, 19), &times),
            (4, Some(20.0))
        );
        // With --end the grid is closed, checked up front: nothing is cut.
        assert_eq!(
            through(&flags(None, None, Some(0.002), 3), &times),
            (5, None)
        );
        let e = flags(None, None, None, 1000)
            .cap(
                times
                    .iter()
                    .map(|&t| Ok::<_, ParseError>((t, Vec6::zeros()))),
                "r.dat",
            )
            .find_map(Result::err)
            .unwrap();
        assert_eq!(
            e.to_string(),
            "r.dat: a sample at t = 10.0 s makes the run (from 0.0 s every 0.001 s to the \
             record's end) write at least 10001 samples, more than the limit of 1000; give \
             --end, or --max-samples N to allow it"
        );
    }
}

/// `--layout NAME|FILE`: the package's sensor layout (docs/FORMATS.md,
/// "Sensor layouts"); the report's 3-2-2-2 when not given.
#[derive(Debug, Clone, Default, Args)]
pub struct LayoutFlag {
    /// The package's sensor layout: 3-2-2-2 (the default: the report's
    /// nine accelerometers), 3-3-3 (three triaxial clusters on a circle,
    /// Appendix A2), 3-2-1 (six accelerometers, Figure A-1a), or a layout
    /// file (TOML: name, unit, [[sensor]] label, at, axis, kind;
    /// testdata/layouts has examples). The error-term file then has one row
    /// per sensor in the layout's order.
    #[arg(long, value_name = "NAME|FILE")]
    pub layout: Option<String>,
}

impl LayoutFlag {
    /// The layout named (3-2-2-2 if none): a built-in or a layout file,
    /// refused with the file's own message.
    pub fn resolve(&self) -> Result<nap_core::Layout> {
        match &self.layout {
            None => Ok(nap_core::Layout::nap_3222()),
            Some(spec) => Ok(nap_io::layout_file::resolve(spec)?),
        }
    }
}
