//! `uds2ascii`: an NHTSA UDS-1992 signal file to ASCII, the report's
//! UDS2ASCII (Appendix I). The reading is `nap_io::uds`; this is glue.

use std::process::ExitCode;

use crate::cli::main_with;
use anyhow::Context;
use clap::Parser;
use nap_io::output::{create_output, display_name, open_input, RunFiles};
use nap_io::uds;

/// Write the Y values of an NHTSA UDS-1992 file (VAX, IEEE or SUN number
/// form) one per line, or as a time,value CSV.
#[derive(Parser)]
#[command(
    name = "uds2ascii",
    version,
    long_about = "Write the Y values of an NHTSA UDS-1992 file (the report's UDS2ASCII, \
Appendix I) one per line, or with --time as a `time,value` CSV. Reads all three number \
forms (VAX, IEEE, SUN); only the first channel, as NHTSA's own tools do.\n\n\
Units are the file's: values in its YUNITS (e.g. G'S, RADIANS/SEC**2), time in its \
XUNITS (SECONDS), point k at (NFP + k) * DEL, so pre-trigger points (NFP < 0) have \
negative times. Values are the file's single-precision numbers, written in the \
shortest form that reads back to the same double. SCLFAC is shown, not applied.\n\n\
NUMFORM, NFP, NLP, DEL, PREF, FCUT, FCOR, FSTP (Hz) and the units are printed on \
stderr.\n\n\
The input is checked as it is read: its first 512-byte record must be the UDS-1992 \
header (anything else, `/dev/zero` or a text file, is refused there), and no more is \
read than the header's NFP, NLP and NCHAN announce (plus one record and a byte, to \
tell a file that ends there from one that goes on). Memory is the file's own size.",
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExample (from the repository root):\n  \
uds2ascii testdata/uds/nap_IEEE.uds --time | head\n  \
uds2ascii testdata/uds/nap_IEEE.uds --info"
)]
struct Args {
    /// UDS-1992 file to read (`-` is stdin).
    file: String,
    /// Output file (default and `-`: stdout); written only if the run succeeds.
    #[arg(short, long, value_name = "OUT")]
    output: Option<String>,
    /// Write every header and curve field as `NAME: value`, instead of the values.
    #[arg(long, conflicts_with = "time")]
    info: bool,
    /// Write a CSV with a header row `time,value` (`x,value` for an X-Y channel).
    #[arg(long)]
    time: bool,
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    let args = Args::parse();
    main_with("uds2ascii", || run(&args))
}

fn run(args: &Args) -> anyhow::Result<()> {
    RunFiles::new()
        .input(&args.file)
        .output(args.output.as_deref())
        .check()?;
    let name = display_name(&args.file, true);
    let input = open_input(&args.file).with_context(|| format!("reading {name}"))?;
    // The header first, then no more than it announces: a stream that is
    // not a UDS file is refused within its first record.
    let file = uds::read_uds_from(input, &name)?;
    eprint!("{}", file.summary());
    // Computed before the output exists, so a bad DEL leaves no file.
    let x = if args.time {
        Some(file.abscissa(&name)?)
    } else {
        None
    };
    let out = create_output(args.output.as_deref())?;
    Ok(out.write_and_commit(|w| match (&x, args.info) {
        (_, true) => uds::write_info(w, &file),
        (Some(x), false) => uds::write_columns(w, x, &file.y),
        (None, false) => uds::write_values(w, &file.y),
    })?)
}
