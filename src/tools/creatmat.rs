//! creatmat: error-term matrix -> system matrices (the report's CREATMAT,
//! Appendix G).

use crate::cli::{
    error_terms, main_with, parse_hinted, wrong_tool, FlagHint, LayoutFlag, ModelArg,
};
use anyhow::{Context, Result};
use clap::Parser;
use nap_core::decimal::Short;
use nap_core::{Coefficients, SystemMatrices};
use nap_io::output::{create_output, RunFiles};
use std::process::ExitCode;

/// Error-term matrix -> the system matrices [A+I], [B], [BI] and their field
/// forms [C] = [A+I]^-1, [D] = [C][B], [E] = [C][BI] (Appendix G, Figure 4).
///
/// Reads an Appendix E error-term file (biases in in/s^2, sensitivities
/// dimensionless, location errors and arms in inches) and writes a
/// coefficient file for napfld. The matrices act on the report's internal
/// units: angular accelerations in rad/s^2, linear in in/s^2, angular
/// velocities in rad/s (so [BI] holds rad/s^2 for the angular rows, in/s^2
/// for the linear ones). A singular or ill-conditioned [A+I] is an error
/// that gives the condition number. Run the example from the repository
/// root.
#[derive(Parser, Debug)]
#[command(
    version,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExample:\n  creatmat testdata/erterm/ERTERM009.DAT -o erterm009.coef\n  \
                  creatmat - < testdata/erterm/ERTERM012.DAT | napfld --coef - --wdot-y halfsine:10000,0.1"
)]
struct Args {
    /// Error-term file (Appendix E layout); `-` reads stdin.
    errfile: String,
    /// Output coefficient file (default stdout; `-` is stdout).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
    /// Coefficient model: `exact` (rigid-body kinematics, nothing
    /// neglected), `first-order` (Figure 2-2 repaired), `report` (Figure 2-2
    /// as printed, to reproduce CREATMAT's numbers).
    #[arg(long, value_enum, default_value_t = ModelArg::Exact)]
    model: ModelArg,
    #[command(flatten)]
    layout: LayoutFlag,
}

/// Tips for flags creatmat does not have, where clap's guess (`-- --errors`,
/// to pass the flag as the file's name) would mislead.
const HINTS: [FlagHint; 4] = [
    (
        "--errors",
        "the error-term file is creatmat's argument: creatmat ERRFILE -o FILE",
    ),
    (
        "--input",
        "the error-term file is creatmat's argument: creatmat ERRFILE -o FILE",
    ),
    (
        "--format",
        "creatmat writes one layout, the coefficient file (docs/FORMATS.md)",
    ),
    (
        "--coef",
        "creatmat writes the coefficient file with -o FILE (napfld --coef reads it)",
    ),
];

fn run(args: Args) -> Result<()> {
    RunFiles::new()
        .input(&args.errfile)
        .output(args.output.as_deref())
        .check()?;
    let layout = args.layout.resolve()?;
    if args.model == ModelArg::Report && !layout.is_nap_3222() {
        anyhow::bail!(
            "--model report is Figure 2-2 as printed, the 3-2-2-2's formulas; layout {} has \
             no printed formulas (use --model exact or first-order)",
            layout.name()
        );
    }
    let terms = nap_io::erterm::read_error_terms_path_for(&args.errfile, &layout)
        .map_err(|e| wrong_tool(e.into(), &args.errfile, error_terms))?;
    let name = nap_io::output::display_name(&args.errfile, true);
    if let Some(w) = one_sample_warning(&terms, &name) {
        eprintln!("creatmat: warning: {w}");
    }
    let coef = Coefficients::from_error_terms(&terms, args.model.into());
    let sys = SystemMatrices::from_coefficients(&coef);
    let field = sys
        .field()
        .with_context(|| format!("{}: cannot build the field matrices", args.errfile))?;
    let model = match args.model {
        ModelArg::Exact => "exact",
        ModelArg::FirstOrder => "first-order",
        ModelArg::Report => "report",
    };
    // The 3-2-2-2's header stays as it always was; another layout is named.
    let layout_note = if layout.is_nap_3222() {
        String::new()
    } else {
        format!(", layout {}", layout.name())
    };
    let header = [format!(
        "nap creatmat {} from {} (model {model}{layout_note})",
        env!("CARGO_PKG_VERSION"),
        args.errfile
    )];
    let mut out = create_output(args.output.as_deref())?;
    nap_io::coef::write_coefficients(&mut out, &header, &sys, &field)?;
    Ok(out.commit()?)
}

/// A warning about an error-term file whose header makes a default run of
/// one sample: DTIME longer than FTIME - STIME (creatmat, naplab).
fn one_sample_warning(terms: &nap_core::ErrorTerms, name: &str) -> Option<String> {
    let grid = nap_core::TimeGrid::new(terms.stime, terms.ftime, terms.dtime).ok()?;
    (grid.steps == 0 && terms.ftime > terms.stime).then(|| {
        format!(
            "{name}: DTIME {} s is longer than the run from STIME {} s to FTIME {} s: its \
             default run holds one sample",
            Short(terms.dtime),
            Short(terms.stime),
            Short(terms.ftime)
        )
    })
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    main_with("creatmat", || run(parse_hinted(&[], &HINTS)))
}
