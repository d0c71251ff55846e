//! naplab: the laboratory model (the report's NAPLABG, Appendix C).

use crate::cli::{
    error_terms, gap_warner, main_with, one_stdin, parse_hinted, record_error, wrong_tool,
    FlagHint, FormatArg, InterpArg, LayoutFlag, ModelArg, PulseArgs, RunFlags,
};
use anyhow::{bail, Result};
use clap::Parser;
use nap_core::constants::G;
use nap_core::decimal::Short;
use nap_core::layout::SensorKind;
use nap_core::sensors::sensor_outputs;
use nap_core::{
    lab_run, Coefficients, ErrorTerms, SampleStream, SystemMatrices, TimeGrid, TraceSample, Vec3,
};
use nap_io::input::true_samples_ahead;
use nap_io::numbers::push_f64;
use nap_io::output::{create_output, display_name, RunFiles};
use nap_io::trace::{parallel_trace_writer, ReportHeader};
use std::io::Write;
use std::process::ExitCode;

/// Known true motion -> what the package reports (the laboratory model,
/// Section 3 and Figure 3).
///
/// The true motion is given as analytic pulses (angular in rad/s^2, linear in
/// g) or as a 7-column experimental file `t ax ay az wdotx wdoty wdotz`
/// (linear in in/s^2, interpolated between samples). The angular velocity is
/// integrated by RK4 from --omega0. Output: a trace file (linear
/// accelerations in g) whose r*/wdot* columns are the true inputs and
/// q*/g* the package's output. --dt, --start and --end default to the error
/// file's DTIME, STIME and FTIME.
///
/// With --layout, the package is of that layout (its error file has one
/// row per sensor) and q*/g* are its combined signals, which for 3-3-3 and
/// 3-2-1 hold angular-velocity products. --raw FILE also writes what each
/// sensor reads, a CSV column per sensor (accelerometers in g, rate sensors
/// in rad/s), for nap9 --channel LABEL=FILE:LABEL.
#[derive(Parser, Debug)]
#[command(
    version,
    allow_negative_numbers = true,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExamples (from the repository root):\n  \
        naplab --errors testdata/erterm/ERTERM012.DAT --wdot-y halfsine:10000,0.1 \
        --acc-x halfsine:50,0.1 -o test20.csv   # Test 20 of the report\n  \
        expfile --dt 0.001 --qdotx testdata/channels/qdotx-g.txt --gdoty testdata/channels/gdoty-rad.txt \
        | naplab --errors testdata/erterm/ERTERM012.DAT --input - --end 0.1 -o lab.csv"
)]
struct Args {
    /// Error-term file (Appendix E); `-` reads stdin.
    #[arg(long, value_name = "ERRFILE")]
    errors: String,
    #[command(flatten)]
    pulses: PulseArgs,
    /// 7-column experimental input (t ax ay az wdotx wdoty wdotz; in/s^2,
    /// rad/s^2) or a trace (its true columns) instead of pulses; `-` reads
    /// stdin. Streamed, in bounded memory. Its times must be uniform (within
    /// 1/1000 of the interval of its first two samples); whole missing
    /// samples are interpolated across with a warning, a time off the grid
    /// is an error (docs/FORMATS-UNIFORMITY.md).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["wdot_x", "wdot_y", "wdot_z", "acc_x", "acc_y", "acc_z"])]
    input: Option<String>,
    #[command(flatten)]
    run: RunFlags,
    /// Interpolation of an experimental input between samples.
    #[arg(long, value_enum, default_value_t = InterpArg::Cubic)]
    interp: InterpArg,
    /// Coefficient model (see creatmat --help).
    #[arg(long, value_enum, default_value_t = ModelArg::Exact)]
    model: ModelArg,
    /// Output layout.
    #[arg(long, value_enum, default_value_t = FormatArg::Csv)]
    format: FormatArg,
    /// Output trace file (default stdout).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
    #[command(flatten)]
    layout: LayoutFlag,
    /// Also write each sensor's reading at every sample: a CSV with a
    /// header `time,LABEL,...` (the layout's labels), accelerometers in g,
    /// rate sensors in rad/s.
    #[arg(long, value_name = "FILE")]
    raw: Option<String>,
}

/// naplab's defaults, in the help of the run flags it shares with napfld.
const RUN_HELP: [(&str, &str); 4] = [
    (
        "dt",
        "Output time step (s) [default: the error file's DTIME]",
    ),
    (
        "start",
        "First output time (s) [default: the error file's STIME]",
    ),
    (
        "end",
        "Last output time (s), inclusive [default: the error file's FTIME]",
    ),
    (
        "omega0",
        "Initial angular velocity WX,WY,WZ (rad/s), e.g. a turntable spinning [default: \
         0,0,0, at rest]",
    ),
];

/// Tips for flags naplab does not have, where clap's guess would mislead.
const HINTS: [FlagHint; 4] = [
    (
        "--coef",
        "naplab builds its coefficients from the error terms: --errors ERRFILE (--coef is \
         napfld's)",
    ),
    (
        "--method",
        "naplab integrates the true angular acceleration by RK4 only (--method is napfld's)",
    ),
    (
        "--reference",
        "naplab's output is the reference: napfld --reference LAB.csv compares against it",
    ),
    ("--errfile", "the error-term file is --errors ERRFILE"),
];

/// Threads that format the output (formatting costs more than the model).
const FORMAT_THREADS: usize = 2;

/// Writes every sample of a run, formatted on their own threads (see
/// `nap_io::pipeline`), and each sensor's reading to `--raw`; the output
/// files appear only if all went well.
fn write_run(
    run: impl Iterator<Item = Result<TraceSample>>,
    header: &ReportHeader,
    terms: &ErrorTerms,
    args: &Args,
) -> Result<()> {
    let out = create_output(args.output.as_deref())?;
    let mut raw = match &args.raw {
        Some(path) => {
            let mut f = std::io::BufWriter::new(create_output(Some(path))?);
            let labels = terms.layout.labels();
            writeln!(f, "time,{}", labels.join(","))?;
            Some(f)
        }
        None => None,
    };
    let mut sink = parallel_trace_writer(out, args.format.into(), header, FORMAT_THREADS)?;
    let mut line = Vec::new();
    for s in run {
        let s = s?;
        if let Some(f) = raw.as_mut() {
            write_readings(f, &mut line, terms, &s)?;
        }
        sink.write(s)?;
    }
    let trace = sink.finish()?;
    if let Some(f) = raw {
        f.into_inner().map_err(|e| e.into_error())?.commit()?;
    }
    Ok(trace.commit()?)
}

/// One row of `--raw`: the time and every sensor's reading of the sample's
/// true motion (A1-13, A1-23..A1-25 with the error terms), accelerometers
/// in g.
fn write_readings(
    f: &mut impl Write,
    line: &mut Vec<u8>,
    terms: &ErrorTerms,
    s: &TraceSample,
) -> Result<()> {
    let wdot = Vec3::new(s.truth[0], s.truth[1], s.truth[2]);
    let a0 = Vec3::new(s.truth[3], s.truth[4], s.truth[5]);
    line.clear();
    push_f64(line, s.time);
    for (q, spec) in sensor_outputs(terms, &a0, &wdot, &s.w)
        .into_iter()
        .zip(terms.layout.sensors())
    {
        line.push(b',');
        push_f64(
            line,
            match spec.kind {
                SensorKind::Accelerometer => q / G,
                SensorKind::Rate => q,
            },
        );
    }
    line.push(b'\n');
    Ok(f.write_all(line)?)
}

fn run(args: Args) -> Result<()> {
    one_stdin(&[
        ("--errors", Some(&args.errors)),
        ("--input", args.input.as_deref()),
    ])?;
    let files = RunFiles::new()
        .input(&args.errors)
        .inputs(args.input.as_deref());
    files
        .output(args.output.as_deref())
        .outputs(args.raw.as_deref())
        .check()?;
    if args.raw.as_deref() == Some("-") && args.output.as_deref().is_none_or(|o| o == "-") {
        bail!("--raw - and the trace would both go to stdout: give -o FILE or --raw FILE");
    }
    let layout = args.layout.resolve()?;
    if !layout.is_nap_3222() {
        if args.model == ModelArg::Report {
            bail!(
                "--model report is Figure 2-2 as printed, the 3-2-2-2's formulas; layout {} has \
                 no printed formulas (use --model exact or first-order)",
                layout.name()
            );
        }
        if args.format == FormatArg::Report {
            bail!(
                "--format report is NAPLABG's layout, whose header holds a 3-2-2-2's nine \
                 error-term rows; layout {} writes csv",
                layout.name()
            );
        }
    }
    let errors = display_name(&args.errors, true);
    let terms = nap_io::erterm::read_error_terms_path_for(&args.errors, &layout)
        .map_err(|e| wrong_tool(e.into(), &args.errors, error_terms))?;
    let coef = Coefficients::from_error_terms(&terms, args.model.into());
    let sys = SystemMatrices::from_coefficients(&coef);
    let r = &args.run;
    let (start, end) = (r.start.unwrap_or(terms.stime), r.end.unwrap_or(terms.ftime));
    let dt = r.dt.unwrap_or(terms.dtime);
    let grid = TimeGrid::new(start, end, dt)?;
    r.check_grid(&grid)?;
    if grid.steps == 0 && end > start {
        let from = if r.dt.is_some() { "--dt" } else { "DTIME" };
        eprintln!(
            "naplab: warning: {errors}: the step {} s ({from}) is longer than the run from {} s \
             to {} s: one sample only",
            Short(dt),
            Short(start),
            Short(end)
        );
    }
    let header = ReportHeader::of_run(&terms, &grid);
    let Some(path) = &args.input else {
        let run = lab_run(sys, args.pulses.pulses(), grid, r.omega0());
        return write_run(
            run.map(|s| s.map_err(anyhow::Error::from)),
            &header,
            &terms,
            &args,
        );
    };
    // The record streams: read and parsed on a thread of its own ahead of
    // the model, never whole; an input that ends before the run says so
    // when the run gets there.
    let name = display_name(path, true);
    let samples = true_samples_ahead(path, &name, gap_warner("naplab"));
    let mut stream = SampleStream::new(samples, args.interp.into());
    stream
        .first_time()
        .map_err(|e| record_error(path, e, None))?;
    let last = grid.t(grid.steps);
    let run = lab_run(sys, stream, grid, r.omega0())
        .map(|s| s.map_err(|e| record_error(path, e, Some(last))));
    write_run(run, &header, &terms, &args)
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    main_with("naplab", || run(parse_hinted(&RUN_HELP, &HINTS)))
}
