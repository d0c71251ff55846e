//! A calibration campaign on disk: `napcal plan` writes one trace per run of
//! the Table 3-1 campaign and a manifest into a directory
//! ([`write_campaign`]); `napcal fit` reads records named one by one or
//! listed by a manifest ([`read_records`]).

use super::manifest::{read_manifest, write_manifest, ManifestEntry};
use crate::error::FormatError;
use crate::output::{create_output, display_name, open_input, OutputError};
use crate::trace::{ReportHeader, TraceFormat, TraceReader, TraceWriter};
use nap_core::calib::{simulate_stream, CalibError, Campaign, Noise, Normal, Record};
use nap_core::{ErrorTerms, GridError, SystemMatrices, TraceSample};
use std::io;
use std::path::Path;
use thiserror::Error;

/// Name of the manifest in a campaign's directory.
pub const MANIFEST: &str = "manifest.txt";

/// A campaign that cannot be written or read.
#[derive(Debug, Error)]
pub enum CampaignError {
    /// The directory cannot be created.
    #[error("cannot create {dir}")]
    Dir {
        /// The directory.
        dir: String,
        /// What the operating system said.
        #[source]
        error: io::Error,
    },
    /// A record or manifest cannot be opened.
    #[error("cannot open {name}")]
    Open {
        /// The file.
        name: String,
        /// What the operating system said.
        #[source]
        error: io::Error,
    },
    /// A record or the manifest cannot be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A record or manifest that cannot be read (names `file:line`).
    #[error(transparent)]
    Format(#[from] FormatError),
    /// A record the fit cannot use.
    #[error(transparent)]
    Calib(#[from] CalibError),
    /// The same record given twice (by name, or as two names of one
    /// file): it would count twice in the fit.
    #[error("{second} is the same record as {first}: give each record once")]
    Duplicate {
        /// The record as first given.
        first: String,
        /// The same record given again.
        second: String,
    },
    /// A campaign whose record length and interval make no grid.
    #[error(transparent)]
    Grid(#[from] GridError),
}

/// What `napcal plan` simulates: the campaign, the package (its system
/// matrices, and its error terms for the report layout's header), the noise
/// and its seed, the records' layout and the manifest's comment.
pub struct CampaignPlan<'a> {
    /// The runs and the rig's settings.
    pub campaign: &'a Campaign,
    /// The simulated package.
    pub sys: &'a SystemMatrices,
    /// Its error terms (printed by the report layout).
    pub terms: &'a ErrorTerms,
    /// Noise on the measured channels.
    pub noise: Noise,
    /// Seed of the noise.
    pub seed: u64,
    /// Layout of the records.
    pub format: TraceFormat,
    /// The manifest's `#` comment (provenance).
    pub comment: String,
}

/// The file of the record of run `run` in a campaign of `format`.
fn record_file(run: &str, format: TraceFormat) -> String {
    let extension = match format {
        TraceFormat::Csv => "csv",
        TraceFormat::Report => "dat",
    };
    format!("{run}.{extension}")
}

/// Every file [`write_campaign`] would write into `dir` for `campaign`
/// in `format` (the records, then the manifest), as paths: what a tool
/// checks against its inputs before it reads them
/// ([`crate::output::RunFiles`]).
pub fn campaign_files(dir: &Path, campaign: &Campaign, format: TraceFormat) -> Vec<String> {
    campaign
        .runs()
        .iter()
        .map(|run| record_file(&run.name, format))
        .chain([MANIFEST.to_string()])
        .map(|file| dir.join(file).to_string_lossy().into_owned())
        .collect()
}

/// Writes a trace of every run of `plan` into `dir` (created if missing),
/// named after the run (`.csv`, or `.dat` in the report layout), and the
/// manifest listing them; returns the manifest's entries. Each file appears
/// only when it is whole.
pub fn write_campaign(
    dir: &Path,
    plan: &CampaignPlan,
) -> Result<Vec<ManifestEntry>, CampaignError> {
    let grid = plan.campaign.grid()?;
    std::fs::create_dir_all(dir).map_err(|error| CampaignError::Dir {
        dir: dir.display().to_string(),
        error,
    })?;
    let header = ReportHeader::of_run(plan.terms, &grid);
    let mut rng = Normal::new(plan.seed);
    let mut entries = Vec::new();
    for run in plan.campaign.runs() {
        let file = record_file(&run.name, plan.format);
        let out = create_output(Some(&dir.join(&file).to_string_lossy()))?;
        let name = out.name().to_string();
        let written = (|| {
            let mut w = TraceWriter::new(out, plan.format, &header)?;
            for s in simulate_stream(plan.sys, &run, grid, plan.noise, &mut rng) {
                w.write(&s)?;
            }
            w.finish()
        })();
        written
            .map_err(|error| OutputError::Write { name, error })?
            .commit()?;
        entries.push(ManifestEntry {
            run: run.name,
            test: run.test,
            description: run.description,
            frequency_hz: run.frequency_hz,
            file,
        });
    }
    let out = create_output(Some(&dir.join(MANIFEST).to_string_lossy()))?;
    out.write_and_commit(|w| write_manifest(w, &plan.comment, &entries))?;
    Ok(entries)
}

/// A record to read, with what a manifest says of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Listed {
    /// The record's file (`-` is stdin; a manifest's are joined to its
    /// directory).
    pub path: String,
    /// Its Table 3-1 test, from the manifest.
    pub test: Option<String>,
    /// Its excitation frequency (Hz), from the manifest.
    pub frequency_hz: Option<f64>,
}

/// The records of a fit: each of `paths` (`-` is stdin), then every record
/// `manifest` lists (its file relative to the manifest's directory, with its
/// test and frequency), each reduced for the fit. The same as
/// [`list_records`] then [`read_listed`].
pub fn read_records(
    paths: &[String],
    manifest: Option<&str>,
) -> Result<Vec<Record>, CampaignError> {
    read_listed(&list_records(paths, manifest)?)
}

/// The records a fit would read, in order: each of `paths`, then those
/// `manifest` lists (the manifest is read, no record is), so that a tool
/// can check them against its outputs first.
pub fn list_records(
    paths: &[String],
    manifest: Option<&str>,
) -> Result<Vec<Listed>, CampaignError> {
    let mut listed: Vec<Listed> = paths
        .iter()
        .map(|p| Listed {
            path: p.clone(),
            test: None,
            frequency_hz: None,
        })
        .collect();
    if let Some(path) = manifest {
        let name = display_name(path, true);
        let r = open(path, &name)?;
        let base = Path::new(path).parent().unwrap_or(Path::new(""));
        listed.extend(read_manifest(r, &name)?.into_iter().map(|e| Listed {
            path: base.join(&e.file).to_string_lossy().into_owned(),
            test: Some(e.test).filter(|t| !t.is_empty()),
            frequency_hz: Some(e.frequency_hz),
        }));
    }
    refuse_duplicates(&listed)?;
    Ok(listed)
}

/// Reads each listed record and reduces it for the fit.
pub fn read_listed(listed: &[Listed]) -> Result<Vec<Record>, CampaignError> {
    listed.iter().map(read_record).collect()
}

/// What makes two listed records the same: stdin, or one file (device and
/// inode, so that `a.csv`, `./a.csv` and a link to it are one record).
#[derive(PartialEq)]
enum Identity {
    Stdin,
    #[cfg(unix)]
    File(u64, u64),
    #[cfg(not(unix))]
    Path(std::path::PathBuf),
}

fn identity(path: &str) -> Option<Identity> {
    if path == "-" {
        return Some(Identity::Stdin);
    }
    // A file that cannot be looked at is refused when it is opened.
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let meta = std::fs::metadata(path).ok()?;
        Some(Identity::File(meta.dev(), meta.ino()))
    }
    #[cfg(not(unix))]
    {
        std::fs::canonicalize(path).ok().map(Identity::Path)
    }
}

/// Refuses a record listed twice, before any is read.
fn refuse_duplicates(listed: &[Listed]) -> Result<(), CampaignError> {
    let mut seen: Vec<(Identity, &str)> = Vec::new();
    for l in listed {
        let Some(id) = identity(&l.path) else {
            continue;
        };
        if let Some((_, first)) = seen.iter().find(|(s, _)| *s == id) {
            return Err(CampaignError::Duplicate {
                first: display_name(first, true),
                second: display_name(&l.path, true),
            });
        }
        seen.push((id, &l.path));
    }
    Ok(())
}

/// Reads one record (either trace layout) and reduces it for the fit.
fn read_record(listed: &Listed) -> Result<Record, CampaignError> {
    let name = display_name(&listed.path, true);
    let r = open(&listed.path, &name)?;
    let samples: Vec<TraceSample> = TraceReader::new(r, &name)?.collect::<Result<_, _>>()?;
    let mut rec = Record::from_samples(name, &samples)?;
    rec.test.clone_from(&listed.test);
    rec.frequency_hz = listed.frequency_hz;
    Ok(rec)
}

/// Opens an input for reading, named in the error.
fn open(path: &str, name: &str) -> Result<Box<dyn io::BufRead + Send>, CampaignError> {
    open_input(path).map_err(|error| CampaignError::Open {
        name: name.to_string(),
        error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nap_core::{Coefficients, Model};

    #[test]
    fn a_written_campaign_reads_back_as_its_records() {
        let dir = tempfile::tempdir().unwrap();
        let terms = ErrorTerms::perfect(1.5);
        let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(
            &terms,
            Model::Exact,
        ));
        let campaign = Campaign {
            tests: [true, false, true, false, false, false],
            duration: 0.01,
            ..Campaign::default()
        };
        let plan = CampaignPlan {
            campaign: &campaign,
            sys: &sys,
            terms: &terms,
            noise: Noise::default(),
            seed: 1,
            format: TraceFormat::Report,
            comment: "test campaign".into(),
        };
        let entries = write_campaign(dir.path(), &plan).unwrap();
        // Test 1: six static runs; Test 3: two speeds on each axis.
        assert_eq!(entries.len(), 12);
        assert_eq!(entries[0].file, "test1a-plus.dat");
        let manifest = dir.path().join(MANIFEST);
        let records = read_records(&[], Some(manifest.to_str().unwrap())).unwrap();
        assert_eq!(records.len(), 12);
        assert_eq!(records[0].test.as_deref(), Some("1a"));
        assert_eq!(records[0].samples(), 11);
        assert_eq!(records[11].frequency_hz, Some(0.0));
        let missing = dir.path().join("none.csv").to_string_lossy().into_owned();
        let e = read_records(std::slice::from_ref(&missing), None).unwrap_err();
        assert_eq!(e.to_string(), format!("cannot open {missing}"));
    }
}
