//! napcfc: CFC filtering (SAE J211-1 Appendix C, ISO 6487) of a channel
//! file, a 7-column experimental file or a trace, written back in its own
//! format. The reading, the filter and the writing are `nap_io::cfc` over
//! `nap_core::filter`; this is glue.

use crate::cli::{cfc_error, main_with, parse_cfc, parse_step, parse_window, EndsArg, StandardArg};
use anyhow::{Context, Result};
use clap::Parser;
use nap_io::cfc::{filter_file, CfcOptions};
use nap_io::output::{create_output, display_name, read_input, RunFiles};
use std::io::Write;
use std::process::ExitCode;

/// CFC filtering of a channel file, a 7-column experimental file or a
/// trace, written back in the same format (same layout, header, comments;
/// only the filtered values change, in shortest round-trip form).
///
/// The filter is SAE J211-1 Appendix C: the two-pole Butterworth section
/// with wd = 2 pi CFC 2.0775, wa = tan(wd T / 2), run forward then backward
/// (phaseless, four-pole); --standard iso6487 uses ISO 6487's design
/// frequency 1.25 x 5/3 x CFC (2.0833 x CFC; the filter is wider by less
/// than 0.005 dB up to the CFC, 0.03 dB at 1.65 CFC). Any CFC > 0 (60, 180,
/// 600 and 1000 are J211's classes).
///
/// Sample rate: at least 10 x CFC samples/s (SAE J211-1: a sample rate of
/// ten times F_H, F_H = the CFC in Hz), so CFC 1000 needs 10 kHz, CFC 180
/// 1.8 kHz; a slower record is refused. The time stamps must be uniform to
/// 0.1 % of a step, and the record at least two samples long.
///
/// What is filtered: a trace (naplab/napfld output, csv or report layout):
/// every value column wx ... gdotz, or those named by --param, each in the
/// file's unit (w* rad/s, r*/q* g, wdot*/gdot* rad/s^2); a 7-column file
/// `t ax ay az wdotx wdoty wdotz`: ax ... wdotz (in/s^2, rad/s^2), or those
/// named; a channel file (an ASCII list, which needs --dt and starts at
/// t = 0, or a UDS-1992 file, whose single-precision values and every other
/// byte are kept) in its own unit. The filter does not change units.
///
/// --zero T0,T1 first subtracts each filtered column's mean over the
/// pre-event window [T0, T1] (s), which must lie inside the record (SAE
/// J211 asks for the offset to be removed before filtering). --ends says
/// how each pass starts: reflect (default: odd reflection over max(10 ms,
/// 100 samples), from steady state), steady (no padding, from steady
/// state), zero (no padding, from rest: the bare Appendix C recursion).
#[derive(Parser, Debug)]
#[command(
    version,
    allow_negative_numbers = true,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExample (from the repository root):\n  \
        naplab --errors testdata/erterm/ERTERM009.DAT --acc-x halfsine:80,0.01 \
        --wdot-y halfsine:6000,0.012 --dt 0.0001 --end 0.05 -o lab.csv\n  \
        napcfc --cfc 1000 --param qdotx --param qdoty --param qdotz lab.csv -o lab-cfc.csv\n  \
        napcfc --cfc 180 --zero 0,0.001 --dt 0.0001 testdata/nap9/a0x.txt -o a0x-cfc180.txt"
)]
struct Args {
    /// Channel frequency class (Hz): 60, 180, 600, 1000 or any number > 0.
    #[arg(long, value_name = "N", value_parser = parse_cfc)]
    cfc: f64,
    /// Whose design frequency: SAE J211-1 (2.0775 x CFC) or ISO 6487
    /// (2.0833 x CFC).
    #[arg(long, value_enum, default_value_t = StandardArg::J211)]
    standard: StandardArg,
    /// A column to filter (trace: wx ... gdotz; 7-column: ax ... wdotz;
    /// any case); repeat for several [default: every value column].
    #[arg(long = "param", value_name = "NAME")]
    params: Vec<String>,
    /// Subtract each filtered column's mean over [T0, T1] (s) first.
    #[arg(long, value_name = "T0,T1", value_parser = parse_window, allow_hyphen_values = true)]
    zero: Option<(f64, f64)>,
    /// How each pass starts at the record's ends.
    #[arg(long, value_enum, default_value_t = EndsArg::Reflect)]
    ends: EndsArg,
    /// Sample interval (s) of an ASCII channel, which states none (its first
    /// sample is at t = 0).
    #[arg(long, value_name = "S", value_parser = parse_step)]
    dt: Option<f64>,
    /// The file to filter; `-` reads stdin.
    #[arg(value_name = "FILE")]
    file: String,
    /// Output file (default stdout).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
}

fn run(args: Args) -> Result<()> {
    RunFiles::new()
        .input(&args.file)
        .output(args.output.as_deref())
        .check()?;
    let name = display_name(&args.file, true);
    let bytes = read_input(&args.file).with_context(|| format!("cannot read {name}"))?;
    let opts = CfcOptions {
        cfc: args.cfc,
        standard: args.standard.into(),
        ends: args.ends.into(),
        zero: args.zero,
        columns: args.params,
        interval: args.dt,
    };
    let filtered = filter_file(&bytes, &name, &opts).map_err(cfc_error)?;
    create_output(args.output.as_deref())?.write_and_commit(|w| w.write_all(&filtered.bytes))?;
    Ok(())
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    main_with("napcfc", || run(Args::parse()))
}
