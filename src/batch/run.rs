//! Many tests: run in parallel on a rayon pool of `jobs` threads, a failed
//! test reported while the others go on, the summary appended and flushed
//! as each test ends (an interrupted batch keeps the rows it finished),
//! then rewritten in the order of the command line; `--resume` skips the
//! tests whose outputs are up to date. Before any of it, the batch's files
//! are checked ([`super::files`]): no output may replace what a test reads
//! or another output.
//!
//! **Up to date** (`--resume`): the test names at least one output (csv or
//! ISO-MME), every output exists, the oldest of them (every file inside an
//! ISO-MME folder) is newer than the newest of its inputs (the description
//! itself, each channel's file, every file of an ISO-MME test folder, the
//! error-term or coefficient file), and, with a summary file, the summary
//! already holds the test's row. A skipped test keeps that row; with a
//! page ([`BatchOptions::page`]) it is computed again in memory for its
//! six-panel page (its outputs are not written again).
//!
//! Memory: each running test holds its record (nine raw channels and the
//! 16-column trace, about 200 bytes a sample); nothing of a finished test
//! is kept but its summary row, so a batch needs `jobs` records at a time,
//! whatever the number of tests.

use super::files::{batch_conflict, inputs, own_conflict, TestFiles};
use super::test::{process, write_outputs, Corrected};
use anyhow::{bail, Context, Result};
use nap_core::criteria::Summary;
use nap_io::description::{read_description_path, TestDescription};
use nap_io::summary::{csv_header, read_csv_path, write_csv};
use nap_plot::{six_panel_svg, TestSection, TestTraces};
use rayon::prelude::*;
use std::collections::HashMap;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::SystemTime;

/// How to run a batch.
#[derive(Debug, Clone, Default)]
pub struct BatchOptions {
    /// Tests run at once (`None`: one per core).
    pub jobs: Option<usize>,
    /// The summary CSV, written as tests end.
    pub summary: Option<PathBuf>,
    /// Skip the tests whose outputs are up to date.
    pub resume: bool,
    /// The series' page (`index.html`), which the caller writes from
    /// [`BatchReport::pages`]: given, each test's six-panel page is drawn,
    /// and the file is checked with the batch's other files
    /// ([`super::files`]).
    pub page: Option<PathBuf>,
}

/// What became of one test.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Run: its summary row.
    Ran(Summary),
    /// Skipped by `--resume`: its row from the summary file, if there was
    /// one.
    Skipped(Option<Summary>),
    /// Failed: the message (names the description and the file at fault).
    Failed(String),
}

/// One test's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The description as given.
    pub path: PathBuf,
    /// What became of it.
    pub status: Status,
}

/// The whole batch, in the order of the descriptions given.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchReport {
    /// One per description.
    pub outcomes: Vec<Outcome>,
    /// With [`BatchOptions::page`]: the page of each test that ran, in the
    /// order of the descriptions.
    pub pages: Vec<TestSection>,
}

impl BatchReport {
    /// The summary rows, in the order of the descriptions (failed tests
    /// have none).
    pub fn rows(&self) -> Vec<Summary> {
        self.outcomes
            .iter()
            .filter_map(|o| match &o.status {
                Status::Ran(s) | Status::Skipped(Some(s)) => Some(s.clone()),
                _ => None,
            })
            .collect()
    }

    /// Number of failed tests.
    pub fn failed(&self) -> usize {
        self.outcomes
            .iter()
            .filter(|o| matches!(o.status, Status::Failed(_)))
            .count()
    }
}

/// One summary row as a CSV line (the writer's text without its header).
fn row_line(s: &Summary) -> Result<String> {
    let mut buf = Vec::new();
    write_csv(&mut buf, std::slice::from_ref(s))?;
    let text = String::from_utf8(buf)?;
    Ok(text
        .split_once('\n')
        .map_or(String::new(), |(_, row)| row.to_string()))
}

/// The summary file while the batch runs: header, then rows appended and
/// flushed as tests end.
struct Appender {
    file: Option<fs::File>,
    name: String,
}

impl Appender {
    fn start(path: Option<&Path>, kept: &[Summary]) -> Result<Appender> {
        let Some(path) = path else {
            return Ok(Appender {
                file: None,
                name: String::new(),
            });
        };
        let name = path.display().to_string();
        let mut f = fs::File::create(path).with_context(|| format!("cannot create {name}"))?;
        let mut text = csv_header();
        text.push('\n');
        for s in kept {
            text.push_str(&row_line(s)?);
        }
        f.write_all(text.as_bytes())
            .with_context(|| format!("cannot write {name}"))?;
        Ok(Appender {
            file: Some(f),
            name,
        })
    }

    fn append(&mut self, s: &Summary) -> Result<()> {
        if let Some(f) = self.file.as_mut() {
            let line = row_line(s)?;
            f.write_all(line.as_bytes())
                .and_then(|()| f.flush())
                .with_context(|| format!("cannot write {}", self.name))?;
        }
        Ok(())
    }
}

/// The newest modification time of `path` (a file, or every file under a
/// folder); `None` if it cannot be read.
fn newest(path: &Path) -> Option<SystemTime> {
    extreme(path, true)
}

/// The oldest modification time of `path` (every file under a folder).
fn oldest(path: &Path) -> Option<SystemTime> {
    extreme(path, false)
}

fn extreme(path: &Path, newest: bool) -> Option<SystemTime> {
    let meta = fs::metadata(path).ok()?;
    if !meta.is_dir() {
        return meta.modified().ok();
    }
    let mut best: Option<SystemTime> = None;
    for e in fs::read_dir(path).ok()? {
        let t = extreme(&e.ok()?.path(), newest)?;
        best = Some(match best {
            None => t,
            Some(b) if newest => b.max(t),
            Some(b) => b.min(t),
        });
    }
    best.or_else(|| meta.modified().ok())
}

/// Whether the outputs of the test at `path` are newer than all its inputs.
pub fn up_to_date(path: &Path, d: &TestDescription) -> bool {
    let outputs: Vec<&PathBuf> = [&d.outputs.csv, &d.outputs.isomme]
        .into_iter()
        .flatten()
        .collect();
    if outputs.is_empty() {
        return false;
    }
    let Some(out) = outputs
        .iter()
        .map(|p| oldest(p))
        .collect::<Option<Vec<_>>>()
        .and_then(|v| v.into_iter().min())
    else {
        return false;
    };
    let Some(inp) = inputs(path, d)
        .iter()
        .map(|p| newest(p))
        .collect::<Option<Vec<_>>>()
        .and_then(|v| v.into_iter().max())
    else {
        return false;
    };
    out > inp
}

/// A failed test's message: its description, then the error (which names
/// the description itself when it is about the description's text).
fn failure(path: &Path, e: &anyhow::Error) -> String {
    let name = path.display().to_string();
    let msg = format!("{e:#}");
    if msg.starts_with(&format!("{name}:")) {
        msg
    } else {
        format!("{name}: {msg}")
    }
}

/// One test: run, written, its summary row and (with `html`) its page.
fn one(d: &TestDescription, html: bool) -> Result<(Summary, Option<TestSection>)> {
    let c = process(d)?;
    // A row the summary cannot hold (a criterion that overflowed) fails
    // the test here, before its outputs are written, not the summary of
    // every test at the end.
    row_line(&c.summary).context("its summary row")?;
    write_outputs(d, &c)?;
    let page = if html { Some(page_of(&c)?) } else { None };
    Ok((c.summary, page))
}

/// The six-panel page of a test (napplot --page six of its trace).
pub fn page_of(c: &Corrected) -> Result<TestSection> {
    let col = |j: usize| c.rows.iter().map(|r| r[j]).collect::<Vec<f64>>();
    let cols: Vec<Vec<f64>> = (0..10).map(col).collect();
    let traces = TestTraces {
        title: &c.name,
        times: &cols[0],
        linear_g: [&cols[4], &cols[5], &cols[6]],
        angular_acc: [&cols[7], &cols[8], &cols[9]],
        angular_vel: [&cols[1], &cols[2], &cols[3]],
    };
    let page = six_panel_svg(&traces, Some(&c.summary))
        .with_context(|| format!("the page of {}", c.name))?;
    Ok(TestSection {
        name: c.name.clone(),
        summary: Some(c.summary.clone()),
        page,
    })
}

/// A test's description (or the message that fails it), and whether
/// `--resume` skips it (with the row it keeps).
type Plan = (
    usize,
    Result<TestDescription, String>,
    Option<Option<Summary>>,
);

/// The plan with its files checked ([`super::files`]): a test whose output
/// would replace its own input or other output fails; a conflict between
/// tests, or with the summary or the page, refuses the batch.
fn check_files(mut plan: Vec<Plan>, paths: &[PathBuf], opts: &BatchOptions) -> Result<Vec<Plan>> {
    let mut tests = Vec::with_capacity(plan.len());
    for (i, d, _) in &mut plan {
        let path = &paths[*i];
        let files = match d {
            Ok(desc) => TestFiles::new(*i, path, desc),
            Err(_) => TestFiles::unread(*i, path),
        };
        if let Some(msg) = own_conflict(&files) {
            *d = Err(format!("{}: {msg}", path.display()));
        }
        tests.push(files);
    }
    let failed: Vec<bool> = plan.iter().map(|p| p.1.is_err()).collect();
    let extra: Vec<(&'static str, &Path)> = [("--summary", &opts.summary), ("--html", &opts.page)]
        .into_iter()
        .filter_map(|(flag, p)| p.as_deref().map(|p| (flag, p)))
        .collect();
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    if let Some(msg) = batch_conflict(&tests, &failed, &extra, &names) {
        bail!(msg);
    }
    // The summary's rows (and --resume, and the page) tell tests apart by
    // their names.
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for (i, d, _) in &plan {
        if let Ok(d) = d {
            if let Some(&j) = seen.get(d.name.as_str()) {
                bail!(
                    "{} and {} both name their test {}: the summary's rows are told apart by \
                     name (give each test its own `name`); nothing was run",
                    names[j],
                    names[*i],
                    d.name
                );
            }
            seen.insert(&d.name, *i);
        }
    }
    Ok(plan)
}

/// Runs the tests of `paths`. `progress` is called as each test ends (from
/// the pool's threads) with its outcome; the summary (if asked) is written
/// as they end, then rewritten whole in the order of `paths`.
pub fn run_batch(
    paths: &[PathBuf],
    opts: &BatchOptions,
    progress: &(dyn Fn(&Outcome) + Sync),
) -> Result<BatchReport> {
    // Rows of a previous run, for the tests --resume skips.
    let previous: HashMap<String, Summary> = match (&opts.summary, opts.resume) {
        (Some(p), true) if p.exists() => {
            let s = p
                .to_str()
                .with_context(|| format!("{}: not UTF-8", p.display()))?;
            read_csv_path(s)?
                .into_iter()
                .map(|r| (r.record.clone(), r))
                .collect()
        }
        _ => HashMap::new(),
    };
    // Which tests are skipped is decided before anything is written.
    let plan: Vec<Plan> = paths
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let d = read_description_path(p).map_err(|e| e.to_string());
            let skip = match &d {
                Ok(d) if opts.resume && up_to_date(p, d) => match &opts.summary {
                    Some(_) => previous.get(&d.name).cloned().map(Some),
                    None => Some(None),
                },
                _ => None,
            };
            (i, d, skip)
        })
        .collect();
    let plan = check_files(plan, paths, opts)?;
    let kept: Vec<Summary> = plan.iter().filter_map(|p| p.2.clone().flatten()).collect();
    let appender = Mutex::new(Appender::start(opts.summary.as_deref(), &kept)?);
    let jobs = opts.jobs.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .context("cannot start the batch's threads")?;
    let results: Vec<Result<(Outcome, Option<TestSection>)>> = pool.install(|| {
        plan.into_par_iter()
            .map(|(i, d, skipped)| {
                let path = paths[i].clone();
                let mut page = None;
                let status = match (d, skipped) {
                    (Err(e), _) => Status::Failed(e),
                    // Up to date, but the page wants its traces: computed
                    // again in memory, nothing written.
                    (Ok(d), Some(row)) if opts.page.is_some() => {
                        match process(&d).and_then(|c| page_of(&c)) {
                            Ok(p) => {
                                page = Some(p);
                                Status::Skipped(row)
                            }
                            Err(e) => Status::Failed(failure(&path, &e)),
                        }
                    }
                    (Ok(_), Some(row)) => Status::Skipped(row),
                    (Ok(d), None) => match one(&d, opts.page.is_some()) {
                        Ok((s, p)) => {
                            let mut a = appender
                                .lock()
                                .map_err(|_| anyhow::anyhow!("the summary's lock"))?;
                            a.append(&s)?;
                            page = p;
                            Status::Ran(s)
                        }
                        Err(e) => Status::Failed(failure(&path, &e)),
                    },
                };
                let o = Outcome { path, status };
                progress(&o);
                Ok((o, page))
            })
            .collect()
    });
    let (outcomes, pages): (Vec<Outcome>, Vec<Option<TestSection>>) = results
        .into_iter()
        .collect::<Result<Vec<_>>>()?
        .into_iter()
        .unzip();
    let report = BatchReport {
        outcomes,
        pages: pages.into_iter().flatten().collect(),
    };
    drop(appender);
    if let Some(p) = &opts.summary {
        // In the order of the command line, so that -j does not change the
        // file; atomically, over the rows appended while running.
        let s = p
            .to_str()
            .with_context(|| format!("{}: not UTF-8", p.display()))?;
        let rows = report.rows();
        nap_io::output::create_output(Some(s))?.write_and_commit(|w| write_csv(w, &rows))?;
    }
    Ok(report)
}
