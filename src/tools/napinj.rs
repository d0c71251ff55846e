//! napinj: head-injury criteria of corrected traces, one summary row per
//! record. Reading is `nap_io::kinematics`, the criteria
//! `nap_core::criteria`, the row `nap_io::summary`; this is glue.

use crate::cli::main_with;
use anyhow::{bail, Result};
use clap::{Parser, ValueEnum};
use nap_core::criteria::{Frame, SummaryOptions};
use nap_io::kinematics::read_kinematics_path;
use nap_io::output::{create_output, display_name, RunFiles};
use nap_io::summary::{write_csv, write_json};
use std::process::ExitCode;

/// Head-injury criteria of napfld's output (one or more trace files), one
/// row per record: HIC15, HIC36, the 3 ms clip, peaks, BrIC and DAMAGE.
///
/// From each trace napinj takes the corrected linear acceleration rx ry rz
/// (g), the corrected angular acceleration wdotx wdoty wdotz (rad/s^2) and
/// the estimated angular velocity wx wy wz (rad/s); the measured q*/g* are
/// not used. (On naplab's output the same columns are the true motion.)
/// Criteria are computed in SAE J211 head axes, x forward, y right, z down;
/// --frame maps a package mounted otherwise (head = R package): a signed
/// permutation such as x=-y,y=x,z=z (head x = -package y, ...), or the nine
/// numbers of a rotation R row by row, orthonormal to 1e-6, no mirror.
/// Apply napfld --at first for the head's centre of gravity.
///
/// Columns (CSV with a header row; --json: an array of objects with the
/// same keys):
///   record                 the trace file as named
///   hic15, hic36           HIC over windows <= 15 ms / 36 ms of the linear
///                          resultant in g, exact over every pair of samples
///   hic15_t1, hic15_t2,    the window (s)
///   hic36_t1, hic36_t2
///   a_peak_g, a_peak_t     peak linear resultant (g) and its time (s)
///   a3ms_g                 the 3 ms clip: the level exceeded for 3 ms (g)
///   wdot_peak, wdot_peak_t peak angular-acceleration resultant (rad/s^2), s
///   w_peak, w_peak_t       peak angular-velocity resultant (rad/s), s
///   wx_peak, wy_peak,      peak |w| about each head axis (rad/s)
///   wz_peak
///   bric                   BrIC (Takhounts et al. 2013) with --bric-set
///   damage                 DAMAGE (Gabler et al. 2019)
///
/// A record must be uniformly sampled (to 0.1 % of a step) and span at
/// least 3 ms; one shorter than a HIC window is searched whole. Any bad
/// record stops the run with its file and line, and nothing is written.
#[derive(Parser, Debug)]
#[command(
    version,
    verbatim_doc_comment,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExample (from the repository root):\n  \
        naplab --errors testdata/erterm/ERTERM009.DAT --acc-x halfsine:80,0.01 \
        --wdot-y halfsine:6000,0.012 --dt 0.0001 --end 0.05 -o lab.csv\n  \
        creatmat testdata/erterm/ERTERM009.DAT -o E.coef\n  \
        napfld --coef E.coef --input lab.csv --at 1,0,-2 -o cg.csv\n  \
        napinj cg.csv\n  \
        napinj --json --bric-set csdm --frame x=-y,y=x,z=z lab.csv cg.csv -o summary.json"
)]
struct Args {
    /// Package axes to SAE J211 head axes: `x=-y,y=x,z=z` or nine numbers.
    #[arg(long, value_name = "SPEC", value_parser = parse_frame, allow_hyphen_values = true)]
    frame: Option<Frame>,
    /// BrIC critical angular velocities (wxC, wyC, wzC in rad/s): average
    /// 66.25, 56.45, 42.87; csdm 66.20, 59.10, 44.25; mps 66.30, 53.80, 41.50.
    #[arg(long, value_enum, default_value_t = BricSetArg::Average)]
    bric_set: BricSetArg,
    /// Write JSON (an array of objects, one per record) instead of CSV.
    #[arg(long)]
    json: bool,
    /// Trace files (napfld output, csv or report layout); `-` reads stdin.
    #[arg(value_name = "FILE", required = true)]
    files: Vec<String>,
    /// Output file (default stdout).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
}

fn run(args: Args) -> Result<()> {
    if args.files.iter().filter(|f| *f == "-").count() > 1 {
        bail!("stdin (-) can be read only once");
    }
    RunFiles::new()
        .inputs(&args.files)
        .output(args.output.as_deref())
        .check()?;
    let options = SummaryOptions {
        frame: args.frame.unwrap_or_default(),
        bric_set: args.bric_set.into(),
    };
    let mut rows = Vec::with_capacity(args.files.len());
    for path in &args.files {
        let k = read_kinematics_path(path)?;
        rows.push(k.summarize(&display_name(path, true), &options)?);
    }
    let out = create_output(args.output.as_deref())?;
    if args.json {
        out.write_and_commit(|w| write_json(w, &rows))?;
    } else {
        out.write_and_commit(|w| write_csv(w, &rows))?;
    }
    Ok(())
}

/// The BrIC critical angular velocities (`nap_core::criteria::BricSet`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
enum BricSetArg {
    /// The average of the CSDM and MPS sets: 66.25, 56.45, 42.87 rad/s.
    #[default]
    Average,
    /// From the cumulative strain damage measure: 66.20, 59.10, 44.25 rad/s.
    Csdm,
    /// From the maximum principal strain: 66.30, 53.80, 41.50 rad/s.
    Mps,
}

impl From<BricSetArg> for nap_core::criteria::BricSet {
    fn from(b: BricSetArg) -> Self {
        use nap_core::criteria::BricSet;
        match b {
            BricSetArg::Average => BricSet::Average,
            BricSetArg::Csdm => BricSet::Csdm,
            BricSetArg::Mps => BricSet::Mps,
        }
    }
}

/// Parses `--frame`: a signed axis permutation (`x=-y,y=x,z=z`) or the nine
/// numbers of a rotation, head = R package (`nap_core::criteria::Frame`).
fn parse_frame(s: &str) -> Result<nap_core::criteria::Frame, String> {
    s.parse()
        .map_err(|e: nap_core::criteria::FrameError| e.to_string())
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    main_with("napinj", || run(Args::parse()))
}
