//! conv: one or more parameters' time histories out of a trace file (the
//! report's CONV, Appendix H).
//!
//! The values are echoed exactly: read as the trace's raw numbers (no g ->
//! in/s^2 -> g round trip) and written in shortest round-trip form, so every
//! value reads back to the f64 of the input's text.

use crate::cli::{main_with, open_named, parse_hinted, trace, wrong_tool, FlagHint};
use anyhow::{bail, Result};
use clap::Parser;
use nap_io::numbers::write_f64;
use nap_io::output::{create_output, RunFiles};
use nap_io::trace::{RawTraceReader, TRACE_NAMES};
use std::io::Write;
use std::process::ExitCode;

/// One parameter's time history from a naplab or napfld trace, as a CSV
/// `time,<name>` (the report's CONV, Appendix H).
///
/// The trace may have either layout (csv, or the report's NAPLABG layout);
/// it is detected. --param takes a name of Table 1, in any case (wx wy wz rx
/// ry rz wdotx wdoty wdotz qdotx qdoty qdotz gdotx gdoty gdotz), or CONV's
/// menu index (2 = WX ... 16 = GDOTZ; 1, the time, is always the first
/// column). Repeat it for several columns: `time,a,b`.
///
/// Units are the trace's: time in s, w* in rad/s, wdot*/gdot* in rad/s^2,
/// r*/q* in g. Values are not converted: each is the input's number,
/// written in the shortest form that reads back to the same f64.
#[derive(Parser, Debug)]
#[command(
    version,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExamples (from the repository root):\n  \
        naplab --errors testdata/erterm/ERTERM009.DAT --wdot-x halfsine:20000,0.1 -o lab.csv\n  \
        conv --param QDOTY lab.csv\n  \
        conv --param 11 --param gdotx lab.csv -o qdotx-gdotx.csv\n  \
        creatmat testdata/erterm/ERTERM009.DAT | napfld --coef - --input lab.csv | conv --param RX"
)]
struct Args {
    /// Parameter to extract: a trace name (case-insensitive) or CONV's menu
    /// index 2..16; repeat for several.
    #[arg(short, long = "param", value_name = "NAME|INDEX", required = true, value_parser = parse_param)]
    params: Vec<usize>,
    /// Trace file (csv or report layout); `-` or nothing reads stdin.
    #[arg(default_value = "-")]
    file: String,
    /// Output CSV (default stdout; `-` is stdout).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
}

/// CONV's menu as the valid values, for messages.
fn menu() -> String {
    TRACE_NAMES[1..]
        .iter()
        .enumerate()
        .map(|(i, n)| format!("{} {}", i + 2, n.to_ascii_uppercase()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A parameter as its column in [`TRACE_NAMES`] (1..=15; 0 is the time).
fn parse_param(s: &str) -> Result<usize, String> {
    let t = s.trim();
    let column = match t.parse::<usize>() {
        Ok(i) => (2..=16).contains(&i).then(|| i - 1),
        Err(_) => TRACE_NAMES.iter().position(|n| n.eq_ignore_ascii_case(t)),
    };
    match column {
        Some(c) if c > 0 => Ok(c),
        Some(_) | None if t == "1" || t.eq_ignore_ascii_case("time") => {
            Err("the time (menu 1) is always the first column; choose a parameter".into())
        }
        _ => Err(format!("unknown parameter '{s}'; valid: {}", menu())),
    }
}

/// Appends one CSV row: the time and the chosen columns of sample `v`.
fn push_row(line: &mut Vec<u8>, v: &[f64; 16], params: &[usize]) -> std::io::Result<()> {
    write_f64(line, v[0])?;
    for &c in params {
        line.push(b',');
        write_f64(line, v[c])?;
    }
    line.push(b'\n');
    Ok(())
}

/// Tips for flags conv does not have, where clap's guess (`-- --input`, to
/// pass the flag as the file's name) would mislead.
const HINTS: [FlagHint; 4] = [
    (
        "--input",
        "the trace file is conv's argument: conv --param NAME FILE",
    ),
    (
        "-i",
        "the trace file is conv's argument: conv --param NAME FILE",
    ),
    (
        "--column",
        "a column is --param NAME (repeat it for several: --param rx --param ry)",
    ),
    (
        "--columns",
        "a column is --param NAME (repeat it for several: --param rx --param ry)",
    ),
];

fn run(args: Args) -> Result<()> {
    RunFiles::new()
        .input(&args.file)
        .output(args.output.as_deref())
        .check()?;
    let (r, name) = open_named(&args.file)?;
    let misread = |e: nap_io::FormatError| wrong_tool(e.into(), &args.file, trace);
    let mut reader = RawTraceReader::new(r, &name).map_err(misread)?;
    let mut v = [0.0; 16];
    // The first sample is read before the output exists, so that a trace
    // without samples writes nothing at all, not even the header.
    if !reader.read_values(&mut v).map_err(misread)? {
        bail!("{name}: the trace has a header but no samples");
    }
    let mut out = create_output(args.output.as_deref())?;
    // One line per sample, built in a reused buffer: conv streams.
    let mut line = b"time".to_vec();
    for &c in &args.params {
        line.push(b',');
        line.extend_from_slice(TRACE_NAMES[c].as_bytes());
    }
    line.push(b'\n');
    loop {
        push_row(&mut line, &v, &args.params)?;
        out.write_all(&line)?;
        line.clear();
        if !reader.read_values(&mut v).map_err(misread)? {
            break;
        }
    }
    Ok(out.commit()?)
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    main_with("conv", || run(parse_hinted(&[], &HINTS)))
}
