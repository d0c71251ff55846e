//! naprun: test descriptions -> corrected traces and one summary table, the
//! tests in parallel. The engine is [`crate::batch`]; this is glue.

use crate::batch::{run_batch, BatchOptions, Status};
use crate::cli::main_with;
use anyhow::{bail, Result};
use clap::Parser;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nap_io::output::{create_output, RunFiles};
use nap_io::summary::write_csv;
use nap_plot::html_index;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

/// Runs test descriptions (TOML: the nine channels, the package, the zero
/// window, CFCs, omega0, the point, the outputs): for each, the steps of
/// napcfc (zero offset, raw CFC) | nap9 | creatmat | napfld (zeroed at
/// omega0 when a zero window is given; --at) | napcfc (the outputs' CFCs) |
/// napinj, in one process, with the same numbers. Writes each test's
/// corrected trace (csv, napfld's layout, package axes; linear in g,
/// angular in rad/s^2 and rad/s) and/or ISO-MME test (SAE J211 head axes,
/// the input's .mme copied) where its description says, and one summary
/// table (napinj's columns, one row per test, in the order given) to
/// --summary or stdout.
///
/// Tests run in parallel (-j N; default one per core); a failed test is
/// reported (its description and the error) and the others go on; the exit
/// status is 1 if any failed. The summary file is appended as tests end (an
/// interrupted batch keeps what it finished), then rewritten in order.
/// --resume skips a test whose outputs all exist and are newer than its
/// description and every input (channel files, the ISO-MME test, the
/// error-term or coefficient file), keeping its row from the summary file.
/// Progress shows on a terminal (not with -q or when stderr is not one).
///
/// Nothing is written over or into what a test reads: before any test
/// runs, a test whose output is (or, an ISO-MME folder, holds) one of its
/// own inputs, or lies inside the test folder it reads, fails; outputs that
/// meet another test's files, the summary or the page, or a description
/// given twice, refuse the whole batch.
#[derive(Parser, Debug)]
#[command(
    version,
    after_help = "File formats: docs/FORMATS.md (in the nap repository): \"TOML test description\", \"The summary\".\n\nExample (in a scratch folder, with NAP the repository's root; the series is testdata/series/README.md, its outputs go to series/out/):\n  \
        cp -R \"$NAP/testdata/series\" \"$NAP/testdata/nap9\" .\n  \
        naprun -q series/T01.toml series/T02.toml --summary summary.csv\n  \
        naprun -j 2 --resume series/T0*.toml --summary summary.csv --html index.html"
)]
struct Args {
    /// Tests run at once [default: one per core].
    #[arg(short, long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    jobs: Option<u16>,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
    /// The summary table (CSV) [default, and `-`: stdout, once every test
    /// has ended].
    #[arg(long, value_name = "OUT.csv")]
    summary: Option<PathBuf>,
    /// Skip tests whose outputs are newer than their description and inputs.
    #[arg(long)]
    resume: bool,
    /// Also write the series' page: the summary table and each test's
    /// six-panel page (napplot --page six), one self-contained HTML file
    /// (a test --resume skips is computed again in memory for it).
    #[arg(long, value_name = "index.html")]
    html: Option<PathBuf>,
    /// Test descriptions.
    #[arg(value_name = "DESCRIPTION.toml", required = true)]
    descriptions: Vec<PathBuf>,
}

fn run(mut args: Args) -> Result<()> {
    // `--summary -` is stdout, as every tool's `-` is.
    if args.summary.as_deref() == Some(std::path::Path::new("-")) {
        args.summary = None;
    }
    let names: Vec<String> = args
        .descriptions
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    let summary = args.summary.as_ref().map(|p| p.display().to_string());
    let html = args.html.as_ref().map(|p| p.display().to_string());
    RunFiles::new()
        .inputs(names.iter().map(String::as_str))
        .outputs(summary.iter())
        .outputs(html.iter())
        .check()?;
    let bar = ProgressBar::new(names.len() as u64);
    if args.quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    } else if let Ok(style) = ProgressStyle::with_template("{bar:30} {pos}/{len} tests {msg}") {
        bar.set_style(style);
    }
    let opts = BatchOptions {
        jobs: args.jobs.map(usize::from),
        summary: args.summary.clone(),
        resume: args.resume,
        page: args.html.clone(),
    };
    let report = run_batch(&args.descriptions, &opts, &|o| {
        if let Status::Failed(e) = &o.status {
            bar.suspend(|| eprintln!("naprun: {e}"));
        }
        bar.set_message(o.path.display().to_string());
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    if args.summary.is_none() {
        let rows = report.rows();
        create_output(None)?.write_and_commit(|w| write_csv(w, &rows))?;
    }
    if let Some(p) = &html {
        let page = html_index("Test series (naprun)", &report.pages);
        create_output(Some(p))?.write_and_commit(|w| w.write_all(page.as_bytes()))?;
    }
    let failed = report.failed();
    if failed > 0 {
        bail!("{failed} of {} tests failed", report.outcomes.len());
    }
    Ok(())
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    main_with("naprun", || run(Args::parse()))
}
