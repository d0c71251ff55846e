//! napfld: the field correction (the report's NAPFLDEUL and NAPFLDRK,
//! Appendix D).

use crate::bands::{write_band_run, BandRun};
use crate::batch::output_channels;
use crate::cli::{
    coefficients, gap_warner, main_with, one_stdin, open_named, parse_hinted, parse_three,
    record_error, reference_error, require_input, wrong_tool, CapError, FlagHint, FormatArg,
    InterpArg, MethodArg, PulseArgs, RunFlags,
};
use anyhow::{Context, Result};
use clap::{Parser, ValueEnum};
use nap_core::{
    field_run, Arms, FieldMatrices, SampleStream, SystemMatrices, TimeGrid, TraceSample, Vec3, Vec6,
};
use nap_io::description::OutputCfc;
use nap_io::input::{measured_samples_ahead, InputText};
use nap_io::isomme::{mme_for_output, write_test, CodeMap, OutTest};
use nap_io::numbers::fmt_f64;
use nap_io::output::{create_output, display_name, RunFiles};
use nap_io::reference::Reference;
use nap_io::trace::{file_values, parallel_trace_writer, ReportHeader, TraceReader};
use nap_io::FormatError;
use std::process::ExitCode;

/// Measured traces -> corrected angular and linear accelerations (the field
/// model, Section 4, Figures 4 and 5).
///
/// The input is a trace file in either layout (its measured q*/g* columns
/// are corrected: naplab's output), a 7-column experimental file
/// `t ax ay az wdotx wdoty wdotz` (linear in/s^2, angular rad/s^2), or
/// analytic pulses taken as the measured signals. The angular velocity is
/// integrated by RK4 (inputs interpolated at each stage's time) or by
/// NAPFLDEUL's Euler rule. Output: a trace whose w* are the estimated angular
/// velocity, r*/wdot* the corrected values (linear in g) and q*/g* the
/// measured ones. With --reference (a naplab output of the true motion) a
/// table of the largest |corrected - true| per channel goes to stderr. With
/// --covariance (naptol's or napcal fit's) each corrected value gets its
/// standard deviation in nine more columns (sd_wx .. sd_wdotz).
#[derive(Parser, Debug)]
#[command(
    version,
    allow_negative_numbers = true,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExample (Test 6 of the report, ERTERM009):\n  \
        naplab --errors testdata/erterm/ERTERM009.DAT --wdot-x halfsine:20000,0.1 \
        --wdot-y halfsine:20000,0.1 --wdot-z halfsine:20000,0.1 -o lab.csv\n  \
        creatmat testdata/erterm/ERTERM009.DAT | napfld --coef - --input lab.csv --reference lab.csv -o fld.csv\n  \
        creatmat testdata/erterm/ERTERM009.DAT | napfld --coef - --input lab.csv --at 1,0,-2 --isomme fld.zip\n  \
        naplab --errors testdata/erterm/ERTERM009.DAT --wdot-y halfsine:2000,0.1 --acc-x halfsine:30,0.1 -o mild.csv\n  \
        naptol --bias 0.1 --scale 1% --cross 1% --location 0.002 --arms 1.5 -o tol.cov\n  \
        creatmat testdata/erterm/ERTERM009.DAT | napfld --coef - --input mild.csv --covariance tol.cov --draws 200 -o bands.csv"
)]
struct Args {
    /// Coefficient file (creatmat or napcal output); `-` reads stdin.
    #[arg(long, value_name = "COEFFILE")]
    coef: String,
    /// Measured record: a trace file (csv or report layout) or a 7-column
    /// experimental file; `-` reads stdin.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["wdot_x", "wdot_y", "wdot_z", "acc_x", "acc_y", "acc_z"])]
    input: Option<String>,
    #[command(flatten)]
    pulses: PulseArgs,
    /// Integration of the angular velocity.
    #[arg(long, value_enum, default_value_t = MethodArg::Rk4)]
    method: MethodArg,
    #[command(flatten)]
    run: RunFlags,
    /// Interpolation of the measured record between samples.
    #[arg(long, value_enum, default_value_t = InterpArg::Cubic)]
    interp: InterpArg,
    /// A trace of the true motion (naplab's output) to measure the residual
    /// against; the table goes to stderr.
    #[arg(long, value_name = "FILE")]
    reference: Option<String>,
    #[command(flatten)]
    at: AtFlags,
    /// Output layout.
    #[arg(long, value_enum, default_value_t = FormatArg::Csv)]
    format: FormatArg,
    /// Output trace file (default stdout, unless --isomme is given).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
    /// Also write the outputs as an ISO-MME test, a folder or a .zip:
    /// rx ry rz (g, at the point of --at if given), wdot (rad/s^2), w
    /// (rad/s) with nap's codes, package axes taken as SAE J211 head axes
    /// (docs/FORMATS.md "ISO-MME out"). Without -o no trace is written.
    #[arg(long, value_name = "DIR|ZIP")]
    isomme: Option<String>,
    /// Coefficient covariance file (naptol's, or napcal fit --covariance):
    /// write beside each corrected value its standard deviation over
    /// --draws coefficient sets drawn about --coef's coefficients, each
    /// through the whole correction (Monte Carlo). Columns sd_wx..sd_wdotz
    /// after the 16 trace columns (rad/s, g, rad/s^2), csv only. Covers the
    /// coefficients' uncertainty only: not sensor noise, omega0, the sample
    /// rate or interpolation (docs/UNCERTAINTY.md; the example below).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["at", "isomme"])]
    covariance: Option<String>,
    /// With --covariance: also write napinj's 18 criteria (HIC15, HIC36,
    /// peaks, 3 ms clip, BrIC, DAMAGE; default options: package axes, the
    /// average BrIC set) of the nominal correction and their standard
    /// deviations over the same draws to FILE (csv: criterion,nominal,sd,
    /// draws).
    #[arg(long, value_name = "FILE", requires = "covariance")]
    criteria: Option<String>,
    /// Coefficient draws of the bands (with --covariance).
    #[arg(long, default_value_t = 1000, requires = "covariance")]
    draws: usize,
    /// Seed of the draws (with --covariance): the same seed gives the same
    /// bytes on any number of threads.
    #[arg(long, default_value_t = 1, requires = "covariance")]
    seed: u64,
}

/// Threads that format the output (formatting costs more than correcting).
const FORMAT_THREADS: usize = 2;

/// Pulse defaults: the report's usual run (its error files' header).
const PULSE_DT: f64 = 0.001;
const PULSE_END: f64 = 0.1;

/// napfld's defaults, in the help of the run flags it shares with naplab.
const RUN_HELP: [(&str, &str); 4] = [
    (
        "dt",
        "Output time step (s) [default: the input's sample interval; 0.001 for pulses]",
    ),
    (
        "start",
        "First output time (s) [default: the first sample; 0 for pulses]",
    ),
    (
        "end",
        "Last output time (s), inclusive [default: the last sample; 0.1 for pulses]",
    ),
    (
        "omega0",
        "Initial angular velocity WX,WY,WZ (rad/s) [default: 0,0,0, at rest]",
    ),
];

/// Tips for flags napfld does not have, where clap's guess would mislead.
const HINTS: [FlagHint; 3] = [
    (
        "--errors",
        "napfld reads coefficients, not error terms: --coef FILE, creatmat's output \
         (creatmat ERRFILE | napfld --coef - --input ...)",
    ),
    (
        "--model",
        "the coefficient model is creatmat's: creatmat --model MODEL ERRFILE",
    ),
    ("--coefficients", "the coefficient file is --coef FILE"),
];

fn read_field(path: &str) -> Result<(FieldMatrices, SystemMatrices)> {
    let (r, name) = open_named(path)?;
    let sys = nap_io::coef::read_coefficients(r, &name)
        .map_err(|e| wrong_tool(e.into(), path, coefficients))?;
    let fm = sys
        .field()
        .with_context(|| format!("{name}: the coefficients cannot correct anything"))?;
    Ok((fm, sys))
}

/// The bands path (`--covariance`), if asked for.
fn band_run<'a>(
    args: &'a Args,
    sys: &'a SystemMatrices,
    grid: TimeGrid,
) -> Result<Option<BandRun<'a>>> {
    let Some(covariance) = args.covariance.as_deref() else {
        return Ok(None);
    };
    let reference = match &args.reference {
        None => None,
        Some(p) => {
            let (r, name) = open_named(p)?;
            Some(Reference::new(TraceReader::new(r, &name)?, name))
        }
    };
    Ok(Some(BandRun {
        covariance,
        sys,
        grid,
        method: args.method.into(),
        omega0: args.run.omega0(),
        draws: args.draws,
        seed: args.seed,
        output: args.output.as_deref(),
        criteria: args.criteria.as_deref(),
        reference,
    }))
}

/// Writes the corrected run, checking it against the reference if asked.
/// Formatting runs on its own threads (see `nap_io::pipeline`).
fn write_run(
    samples: impl Iterator<Item = Result<TraceSample>>,
    header: &ReportHeader,
    args: &Args,
    text: Option<InputText>,
) -> Result<()> {
    let mut reference = match &args.reference {
        None => None,
        Some(p) => {
            let (r, name) = open_named(p)?;
            Some(Reference::new(TraceReader::new(r, &name)?, name))
        }
    };
    let mut sink = match (&args.isomme, &args.output) {
        (Some(_), None) => None,
        _ => {
            let out = create_output(args.output.as_deref())?;
            let mut sink = parallel_trace_writer(out, args.format.into(), header, FORMAT_THREADS)?;
            if let Some(text) = text {
                // The measured values pass through: their text is copied
                // where it is what would be written.
                sink.copy_text_of(text);
            }
            Some(sink)
        }
    };
    // The ISO-MME test is written from the whole trace (each channel file
    // holds one output over the record).
    let mut rows = Vec::new();
    for s in samples {
        let s = args.at.apply(s?);
        if let Some(r) = reference.as_mut() {
            r.compare(&s).map_err(reference_error)?;
        }
        if args.isomme.is_some() {
            rows.push(file_values(&s));
        }
        if let Some(k) = sink.as_mut() {
            k.write(s)?;
        }
    }
    if let Some(k) = sink {
        k.finish()?.commit()?;
    }
    if let Some(path) = &args.isomme {
        write_isomme(path, &rows, header, args)?;
    }
    if let Some(r) = reference {
        eprint!("{}", r.finish());
    }
    Ok(())
}

/// The corrected outputs as an ISO-MME test named after its folder (or
/// zip): nap's codes (at the point with --at), no CFC, identity frame.
fn write_isomme(path: &str, rows: &[[f64; 16]], header: &ReportHeader, args: &Args) -> Result<()> {
    let p = std::path::Path::new(path);
    let name = p
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "nap".to_string());
    let codes = match args.at.point() {
        Some(_) => CodeMap::standard().at_point(),
        None => CodeMap::standard(),
    };
    let channels = output_channels(
        rows,
        header.stime,
        header.dtime,
        &codes,
        &OutputCfc::default(),
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    )?;
    let mut comment = format!(
        "nap napfld {}: corrected with the coefficients {}",
        env!("CARGO_PKG_VERSION"),
        args.coef
    );
    if let Some(r) = args.at.point() {
        comment.push_str(&format!(
            "; linear acceleration at ({}, {}, {}) in, package axes",
            fmt_f64(r.x),
            fmt_f64(r.y),
            fmt_f64(r.z)
        ));
    }
    let test = OutTest {
        name: name.clone(),
        mme: mme_for_output(None, &name, &comment),
        instrumentation: None,
        channels,
    };
    write_test(p, &test).with_context(|| format!("cannot write {path}"))?;
    Ok(())
}

fn run(args: Args) -> Result<()> {
    require_input::<Args>(args.input.as_deref(), &args.pulses);
    if args.covariance.is_some() && args.format != FormatArg::Csv {
        anyhow::bail!(
            "--covariance writes its sd columns in the csv layout only; leave out --format report"
        );
    }
    one_stdin(&[
        ("--coef", Some(&args.coef)),
        ("--input", args.input.as_deref()),
        ("--reference", args.reference.as_deref()),
        ("--covariance", args.covariance.as_deref()),
    ])?;
    let inputs = [
        Some(args.coef.as_str()),
        args.input.as_deref(),
        args.reference.as_deref(),
        args.covariance.as_deref(),
    ];
    RunFiles::new()
        .inputs(inputs.into_iter().flatten())
        .output(args.output.as_deref())
        .outputs(args.isomme.iter())
        .outputs(args.criteria.iter())
        .check()?;
    let (fm, sys) = read_field(&args.coef)?;
    let method = args.method.into();
    let omega0 = args.run.omega0();
    let Some(path) = &args.input else {
        let (start, dt) = (
            args.run.start.unwrap_or(0.0),
            args.run.dt.unwrap_or(PULSE_DT),
        );
        let grid = TimeGrid::new(start, args.run.end.unwrap_or(PULSE_END), dt)?;
        args.run.check_grid(&grid)?;
        if let Some(b) = band_run(&args, &sys, grid)? {
            return write_band_run(b, args.pulses.pulses(), |never| match never {});
        }
        let header = ReportHeader::new(start, dt, grid.t(grid.steps), Arms::equal(0.0));
        let run = field_run(fm, args.pulses.pulses(), grid, method, omega0);
        let run = run.map(|s| s.map_err(anyhow::Error::from));
        return write_run(run, &header, &args, None);
    };
    let name = display_name(path, true);
    // Parsing runs on threads of its own, ahead of the model; the record
    // must be uniformly sampled (docs/FORMATS.md).
    let mut input = measured_samples_ahead(path, &name, gap_warner("napfld"));
    let mut end = args.run.end;
    // The report layout states FTIME before the first sample; to know it
    // the record is read whole (csv output streams), and its text is not
    // kept.
    let whole = end.is_none() && args.format == FormatArg::Report;
    let text = (!whole).then(|| input.text());
    let mut samples: Box<dyn Iterator<Item = Result<(f64, Vec6), CapError<FormatError>>>> =
        Box::new(args.run.cap(input, &name));
    if whole {
        let all = samples.collect::<Result<Vec<_>, _>>()?;
        end = all.last().map(|s| s.0);
        samples = Box::new(all.into_iter().map(Ok));
    }
    let mut stream = SampleStream::new(samples, args.interp.into());
    let first = stream
        .first_time()
        .map_err(|e| record_error(path, e, None))?;
    let dt = match args.run.dt {
        Some(dt) => dt,
        None => nap_core::decimal::tidy_step(
            stream
                .first_interval()
                .map_err(|e| record_error(path, e, None))?
                .with_context(|| format!("{name}: one sample only; give --dt"))?,
        ),
    };
    let start = args.run.start.unwrap_or(first);
    let grid = match end {
        Some(end) => TimeGrid::new(start, end, dt)?,
        None => TimeGrid::open(start, dt)?,
    };
    args.run.check_grid(&grid)?;
    // Only the report layout prints FTIME, and it has `end` by now.
    let ftime = if grid.open { start } else { grid.t(grid.steps) };
    let run_end = (!grid.open).then(|| grid.t(grid.steps));
    if let Some(b) = band_run(&args, &sys, grid)? {
        return write_band_run(b, stream, |e| record_error(path, e, run_end));
    }
    let header = ReportHeader::new(start, dt, ftime, Arms::equal(0.0));
    let run = field_run(fm, stream, grid, method, omega0);
    write_run(
        run.map(|s| s.map_err(|e| record_error(path, e, run_end))),
        &header,
        &args,
        text,
    )
}

/// Parses `--at X,Y,Z` (a point: three lengths).
fn parse_point(s: &str) -> Result<Vec3, String> {
    parse_three(s, "X,Y,Z")
}

/// The unit of `--at`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
enum AtUnit {
    /// Inches.
    #[default]
    In,
    /// Millimetres (divided by 25.4).
    Mm,
}

/// napfld's `--at X,Y,Z [--at-unit in|mm]`: the corrected linear
/// acceleration at a point of the head instead of the package origin.
#[derive(Debug, Clone, clap::Args)]
struct AtFlags {
    /// Write the corrected linear acceleration (rx ry rz) at the point X,Y,Z
    /// of the head, package axes, instead of at the package origin:
    /// a_P = a_0 + wdot x r + w x (w x r), with the corrected wdot and the
    /// estimated w. In inches (or --at-unit mm).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_point, allow_hyphen_values = true,
          conflicts_with = "reference")]
    pub at: Option<Vec3>,
    /// Unit of --at.
    #[arg(long, value_enum, default_value_t = AtUnit::In, requires = "at")]
    pub at_unit: AtUnit,
}

impl AtFlags {
    /// The point in inches, if one is given.
    pub fn point(&self) -> Option<Vec3> {
        self.at.map(|p| match self.at_unit {
            AtUnit::In => p,
            AtUnit::Mm => p / nap_core::constants::MM_PER_IN,
        })
    }

    /// The output transform: the sample at the point, or as it is.
    pub fn apply(&self, s: nap_core::TraceSample) -> nap_core::TraceSample {
        match self.point() {
            Some(r) => nap_core::criteria::at_point(&s, &r),
            None => s,
        }
    }
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    main_with("napfld", || run(parse_hinted(&RUN_HELP, &HINTS)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_point_is_in_inches() {
        let at = AtFlags {
            at: Some(Vec3::new(25.4, -50.8, 0.0)),
            at_unit: AtUnit::Mm,
        };
        assert_eq!(at.point(), Some(Vec3::new(1.0, -2.0, 0.0)));
        let none = AtFlags {
            at: None,
            at_unit: AtUnit::In,
        };
        let s = nap_core::TraceSample {
            time: 0.0,
            w: Vec3::new(0.0, 0.0, 10.0),
            truth: nap_core::Vec6::zeros(),
            measured: nap_core::Vec6::zeros(),
        };
        assert_eq!(none.apply(s), s);
        // Spin about z at 10 rad/s, 1 in out along x: -100 in/s^2 along x.
        let at = AtFlags {
            at: Some(Vec3::new(1.0, 0.0, 0.0)),
            at_unit: AtUnit::In,
        };
        assert_eq!(at.apply(s).truth[3], -100.0);
    }
}
