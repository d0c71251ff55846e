//! napcal: laboratory calibration of the package's 78 system coefficients
//! (Section 3.3, Appendix B Section 3, Table 3-1). The report describes the
//! tests but ships no program to solve for the coefficients; this is it.

use crate::cli::{
    error_terms, main_with, parse_finite, parse_hinted, parse_step, trace, wrong_tool, FlagHint,
    FormatArg, LayoutFlag, ModelArg, SampleLimit,
};
use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use nap_core::calib::{self, Campaign, Noise, ANGULAR_NOISE_PER_G};
use nap_core::decimal::Short;
use nap_core::{Coefficients, SystemMatrices};
use nap_io::calib::CampaignError;
use nap_io::calib::MANIFEST;
use nap_io::calib::{
    campaign_files, list_records, read_listed, summary, write_campaign, CalibrationReport,
    CampaignPlan, Listed,
};
use nap_io::numbers::fmt_f64;
use nap_io::output::{create_output, RunFiles};
use nap_io::trace::TraceFormat;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

/// Laboratory calibration: fit the 78 coefficients of the laboratory
/// equations (Figure 3) to calibration records, or plan (simulate) the
/// Table 3-1 campaign that produces them.
///
/// Records are trace files (naplab's layout): angular velocity in rad/s,
/// angular acceleration in rad/s^2, linear acceleration in g (in/s^2 inside
/// the fit). The coefficient file is in the units of creatmat's (see
/// docs/CALIBRATION.md for each coefficient's unit).
#[derive(Parser, Debug)]
#[command(
    version,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExample:\n  napcal plan testdata/erterm/ERTERM004.DAT --dir cal\n  \
                  napcal fit --manifest cal/manifest.txt -o fit.coef --report fit.txt\n  \
                  naplab --errors testdata/erterm/ERTERM004.DAT --wdot-y halfsine:10000,0.1 -o lab.csv\n  \
                  napfld --coef fit.coef --input lab.csv --reference lab.csv -o fld.csv"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    Fit(FitArgs),
    Plan(PlanArgs),
}

/// Fit the coefficients to calibration records and write a coefficient file
/// for napfld.
///
/// Each RECORD is a trace file (csv or report layout) of one calibration run:
/// the rig's reference motion in the true columns (wx wy wz, rx ry rz in g,
/// wdotx wdoty wdotz) and the package's output in the measured ones (qdot*,
/// gdot*), as naplab writes them. Each channel is solved by least squares
/// (QR and SVD) over all records. If the records leave a coefficient
/// undetermined, or excite its regressor no more than rounding (RMS below
/// 1e-6 rad/s^2, rad^2/s^2 or g), napcal refuses and names it with the
/// Table 3-1 test that would determine it. Each record is given once (a
/// manifest's test is one of 1a .. 6c). A summary goes to stderr. With
/// --per-record, a noiseless record's deviations read `exact`.
#[derive(Args, Debug)]
#[command(
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExample (from the repository root; `napcal plan` writes the records first):\n  \
        napcal plan testdata/erterm/ERTERM004.DAT --dir cal\n  \
        napcal fit cal/*.csv -o fit.coef --report fit.txt --per-record"
)]
struct FitArgs {
    /// Calibration records (trace files); `-` reads stdin.
    #[arg(value_name = "RECORD", required_unless_present = "manifest")]
    records: Vec<String>,
    /// A manifest written by `napcal plan` (run,test,description,frequency_hz,file):
    /// its records are fitted too, with their test and frequency.
    #[arg(long, value_name = "FILE")]
    manifest: Option<String>,
    /// Output coefficient file (default stdout).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
    /// Write the report (residual RMS, coefficients with standard errors,
    /// condition number) to FILE.
    #[arg(long, value_name = "FILE")]
    report: Option<String>,
    /// Write the covariance of the 78 fitted coefficients to FILE (the
    /// covariance format of naptol, read by napfld --covariance):
    /// Sigma_cd (A^T A)^-1, with Sigma the 6 x 6 covariance of the
    /// channels' residuals (rad/s^2, in/s^2) and A the regressors; it
    /// covers the noise of the records only, not a bias the rig shares
    /// with every record (docs/UNCERTAINTY.md).
    #[arg(long, value_name = "FILE")]
    covariance: Option<String>,
    /// Also fit each record alone for the terms it determines, and tabulate
    /// them against the record's excitation frequency (in the report).
    #[arg(long)]
    per_record: bool,
}

/// Simulate the Table 3-1 campaign for a package described by an error-term
/// file: one trace file per run and a manifest, in DIR.
///
/// Test 1 static +-1 g on each axis; Test 2 linear sines; Test 3 constant
/// angular velocity on each axis (a turntable at two speeds); Test 4
/// sinusoidal rotation a*sin(wt) about each axis; Test 5 constant rotation
/// about an axis in each coordinate plane tilted by --delta; Test 6 the
/// tilted sinusoidal rotation. Rotation axes pass through the origin and
/// gravity is left out of Tests 2-6 (Appendix B Section 3.1). Noise is
/// Gaussian, seeded, on the measured channels only.
#[derive(Args, Debug)]
#[command(
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExample:\n  napcal plan testdata/erterm/ERTERMA.DAT --noise 0.5 --seed 7 --dir cal"
)]
struct PlanArgs {
    /// Error-term file (Appendix E) of the simulated package; `-` reads stdin.
    errfile: String,
    /// Directory for the records and manifest.txt (created if missing).
    #[arg(long, value_name = "DIR", default_value = ".")]
    dir: String,
    /// RMS noise on the linear channels (g); the angular channels get
    /// 100 rad/s^2 per g unless --noise-angular is given.
    #[arg(long, value_name = "G", default_value_t = 0.0, value_parser = non_negative)]
    noise: f64,
    /// RMS noise on the angular channels (rad/s^2).
    #[arg(long, value_name = "RAD_S2", value_parser = non_negative)]
    noise_angular: Option<f64>,
    /// Seed of the noise generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Which tests to run (1-6).
    #[arg(long, value_delimiter = ',', default_value = "1,2,3,4,5,6",
          value_parser = clap::value_parser!(u8).range(1..=6))]
    tests: Vec<u8>,
    /// Sample interval (s).
    #[arg(long, default_value_t = 0.001, value_parser = parse_step)]
    dt: f64,
    /// Length of each record (s).
    #[arg(long, default_value_t = 0.5, value_parser = parse_duration)]
    duration: f64,
    /// Amplitude of the linear sines of Test 2 (g).
    #[arg(long, value_name = "G", default_value_t = 10.0, value_parser = parse_positive)]
    linear_amplitude: f64,
    /// Frequencies of Test 2 (Hz), each below the Nyquist frequency
    /// 1/(2 dt) (500 Hz at the default --dt).
    #[arg(long, value_delimiter = ',', default_value = "10,40,160", value_parser = parse_positive)]
    linear_hz: Vec<f64>,
    /// Frequencies of Tests 4 and 6 (Hz), each below the Nyquist frequency
    /// 1/(2 dt).
    #[arg(long, value_delimiter = ',', default_value = "5,20,80", value_parser = parse_positive)]
    rotation_hz: Vec<f64>,
    /// Amplitude `a` of the angular velocity a*sin(wt) of Tests 4 and 6 (rad/s).
    #[arg(long, value_name = "RAD_S", default_value_t = 10.0, value_parser = parse_positive)]
    rotation_amplitude: f64,
    /// Turntable speeds of Test 3, each on each axis (rad/s).
    #[arg(long, value_name = "RAD_S", value_delimiter = ',', default_value = "20,40",
          value_parser = parse_positive)]
    turntable: Vec<f64>,
    /// Turntable speed of Test 5 about the tilted axis (rad/s).
    #[arg(long, value_name = "RAD_S", default_value_t = 30.0, value_parser = parse_positive)]
    tilt_speed: f64,
    /// Tilt of the rotation axis of Tests 5 and 6 (degrees).
    #[arg(long, default_value_t = 30.0, value_parser = parse_tilt)]
    delta: f64,
    /// Coefficient model of the simulated package (see creatmat --help).
    #[arg(long, value_enum, default_value_t = ModelArg::Exact)]
    model: ModelArg,
    /// Layout of the records.
    #[arg(long, value_enum, default_value_t = FormatArg::Csv)]
    format: FormatArg,
    /// The bound on the samples of all the records together.
    #[command(flatten)]
    limit: SampleLimit,
    #[command(flatten)]
    layout: LayoutFlag,
}

/// Tips for flags napcal does not have, where clap's guess would mislead
/// (`--records` -> `--report`, `--noise-linear` -> `--noise-angular`).
const HINTS: [FlagHint; 8] = [
    (
        "fit --records",
        "the records are napcal fit's arguments: napcal fit A.csv B.csv ..., or --manifest FILE",
    ),
    (
        "fit --coef",
        "the coefficient file is -o FILE (napfld --coef reads it)",
    ),
    (
        "fit --dir",
        "napcal fit reads a campaign by its manifest: --manifest DIR/manifest.txt",
    ),
    (
        "plan --noise-linear",
        "the noise of the linear channels is --noise G (of the angular ones --noise-angular)",
    ),
    (
        "plan -o",
        "napcal plan writes its records and manifest.txt into --dir DIR",
    ),
    (
        "plan --output",
        "napcal plan writes its records and manifest.txt into --dir DIR",
    ),
    (
        "plan --out",
        "napcal plan writes its records and manifest.txt into --dir DIR",
    ),
    (
        "plan --errors",
        "the error-term file is napcal plan's argument: napcal plan ERRFILE --dir DIR",
    ),
];

/// A record's reading error, with which tool reads the file when it is not
/// a trace.
fn record_error(e: CampaignError) -> anyhow::Error {
    let name = match &e {
        CampaignError::Format(f) => match f {
            nap_io::FormatError::Parse { name, .. } | nap_io::FormatError::Io { name, .. } => {
                Some(name.clone())
            }
        },
        _ => None,
    };
    match name {
        Some(name) => wrong_tool(e.into(), &name, trace),
        None => e.into(),
    }
}

/// Refuses frequencies the sampling cannot carry: at or above the Nyquist
/// frequency 1/(2 dt) a sine's samples are an alias of another (at an
/// integer multiple of 1/dt every sample is zero), and the record would
/// not excite what its manifest says.
fn check_nyquist(flag: &str, frequencies: &[f64], dt: f64) -> Result<()> {
    let nyquist = 0.5 / dt;
    match frequencies.iter().find(|&&f| f >= nyquist) {
        Some(&f) => anyhow::bail!(
            "{flag} {} Hz is at or above the Nyquist frequency {} Hz of --dt {} s: its sine \
             cannot be sampled; give frequencies below {} Hz, or a smaller --dt",
            Short(f),
            Short(nyquist),
            Short(dt),
            Short(nyquist)
        ),
        None => Ok(()),
    }
}

fn fit(args: FitArgs) -> Result<()> {
    let extra: Vec<&str> = [args.report.as_deref(), args.covariance.as_deref()]
        .into_iter()
        .flatten()
        .collect();
    let outputs = (args.output.as_deref(), extra.as_slice());
    let listed = fit_records(&args.records, args.manifest.as_deref(), outputs)?;
    let records = read_listed(&listed).map_err(record_error)?;
    let cal = calib::fit(&records, args.per_record)?;
    let sys = SystemMatrices::from_coefficients(&cal.coefficients);
    let field = sys
        .field()
        .context("the fitted coefficients cannot correct anything")?;
    let mut header = vec![format!(
        "nap napcal {} fit to {} records ({} samples)",
        env!("CARGO_PKG_VERSION"),
        cal.records,
        cal.samples
    )];
    header.extend(summary(&cal).lines().skip(1).map(str::to_string));
    header.extend(records.iter().map(|r| format!("record {}", r.name)));
    let mut out = create_output(args.output.as_deref())?;
    let covariance = match &args.covariance {
        Some(_) => Some(
            cal.covariance()
                .context("no covariance: the fit has no degrees of freedom left")?,
        ),
        None => None,
    };
    let mut report = match &args.report {
        Some(p) => Some(create_output(Some(p))?),
        None => None,
    };
    let mut cov_out = match &args.covariance {
        Some(p) => Some(create_output(Some(p))?),
        None => None,
    };
    nap_io::coef::write_coefficients(&mut out, &header, &sys, &field)?;
    if let Some(r) = report.as_mut() {
        write!(r, "{}", CalibrationReport(&cal)).map_err(|e| r.error(e))?;
    }
    if let (Some(w), Some(c)) = (cov_out.as_mut(), &covariance) {
        let mut cov_header = header.clone();
        cov_header[0] = format!(
            "nap napcal {} fit covariance: Sigma_cd (A^T A)^-1 from {} records ({} samples)",
            env!("CARGO_PKG_VERSION"),
            cal.records,
            cal.samples
        );
        nap_io::covariance::write_covariance(&mut *w, &cov_header, c).map_err(|e| w.error(e))?;
    }
    out.commit()?;
    if let Some(r) = report {
        r.commit()?;
    }
    if let Some(w) = cov_out {
        w.commit()?;
    }
    eprintln!("napcal: {}", summary(&cal));
    Ok(())
}

fn plan(args: PlanArgs) -> Result<()> {
    if args.tests.contains(&2) {
        check_nyquist("--linear-hz", &args.linear_hz, args.dt)?;
    }
    if args.tests.contains(&4) || args.tests.contains(&6) {
        check_nyquist("--rotation-hz", &args.rotation_hz, args.dt)?;
    }
    let campaign = Campaign {
        tests: std::array::from_fn(|i| args.tests.contains(&(i as u8 + 1))),
        dt: args.dt,
        duration: args.duration,
        static_g: 1.0,
        linear_amplitude_g: args.linear_amplitude,
        linear_frequencies_hz: args.linear_hz.clone(),
        turntable_speeds: args.turntable.clone(),
        rotation_amplitude: args.rotation_amplitude,
        rotation_frequencies_hz: args.rotation_hz.clone(),
        tilt_speed: args.tilt_speed,
        tilt: args.delta.to_radians(),
    };
    let (dir, format) = (Path::new(&args.dir), args.format.into());
    check_plan(&args.errfile, dir, &campaign, format, &args.limit)?;
    let layout = args.layout.resolve()?;
    if args.model == ModelArg::Report && !layout.is_nap_3222() {
        anyhow::bail!(
            "--model report is Figure 2-2 as printed, the 3-2-2-2's formulas; layout {} has no \
             printed formulas (use --model exact or first-order)",
            layout.name()
        );
    }
    if args.format == FormatArg::Report && !layout.is_nap_3222() {
        anyhow::bail!(
            "--format report is NAPLABG's layout, whose header holds a 3-2-2-2's nine error-term \
             rows; layout {} writes csv",
            layout.name()
        );
    }
    let terms = nap_io::erterm::read_error_terms_path_for(&args.errfile, &layout)
        .map_err(|e| wrong_tool(e.into(), &args.errfile, error_terms))?;
    let coef = Coefficients::from_error_terms(&terms, args.model.into());
    let noise = Noise {
        linear_g: args.noise,
        angular: args
            .noise_angular
            .unwrap_or(args.noise * ANGULAR_NOISE_PER_G),
    };
    let plan = CampaignPlan {
        campaign: &campaign,
        sys: &SystemMatrices::from_coefficients(&coef),
        terms: &terms,
        noise,
        seed: args.seed,
        format,
        comment: format!(
            "napcal plan: Table 3-1 campaign for {}; noise {} g linear, {} rad/s^2 angular \
             (RMS); seed {}",
            args.errfile, noise.linear_g, noise.angular, args.seed
        ),
    };
    let entries = write_campaign(dir, &plan)?;
    eprintln!(
        "napcal: wrote {} records of {} samples and {MANIFEST} to {}",
        entries.len(),
        campaign.grid()?.len(),
        dir.display()
    );
    Ok(())
}

/// Parses a duration (s): a finite number > 0.
fn parse_duration(s: &str) -> Result<f64, String> {
    match parse_finite(s)? {
        f if f > 0.0 => Ok(f),
        _ => Err(format!("the duration must be > 0 s, found {s}")),
    }
}

/// Parses a finite number > 0 (an amplitude, a frequency, a speed).
fn parse_positive(s: &str) -> Result<f64, String> {
    match parse_finite(s)? {
        f if f > 0.0 => Ok(f),
        _ => Err(format!("expected a number > 0, found {s}")),
    }
}

/// Parses a finite number >= 0 (a noise level).
fn non_negative(s: &str) -> Result<f64, String> {
    match parse_finite(s)? {
        v if v >= 0.0 => Ok(v),
        _ => Err(format!("expected a number >= 0, found {s}")),
    }
}

/// A tilt strictly between 0 and 90 degrees: at either end the axis lies on
/// a coordinate axis and the cross term is not excited.
fn parse_tilt(s: &str) -> Result<f64, String> {
    match parse_finite(s)? {
        v if v > 0.0 && v < 90.0 => Ok(v),
        _ => Err(format!(
            "expected an angle between 0 and 90 degrees, found {s}"
        )),
    }
}

/// napcal fit's records, listed (a manifest is read for the ones it names),
/// and checked against its outputs (`-o`, None being stdout, and the
/// files of `--report` and `--covariance`) before any record is read.
fn fit_records(
    records: &[String],
    manifest: Option<&str>,
    (output, report): (Option<&str>, &[&str]),
) -> Result<Vec<Listed>> {
    let listed = list_records(records, manifest)?;
    let inputs = manifest
        .into_iter()
        .chain(listed.iter().map(|l| l.path.as_str()));
    RunFiles::new()
        .inputs(inputs)
        .output(output)
        .outputs(report.iter())
        .check()?;
    Ok(listed)
}

/// Checks napcal plan's run before the error file `errfile` is read: no
/// record or manifest it would write into `dir` is the error file, and all
/// the records together stay within `limit`.
fn check_plan(
    errfile: &str,
    dir: &Path,
    campaign: &Campaign,
    format: TraceFormat,
    limit: &SampleLimit,
) -> Result<()> {
    let files = campaign_files(dir, campaign, format);
    RunFiles::new().input(errfile).outputs(&files).check()?;
    let records = files.len().saturating_sub(1) as u64;
    let what = format!(
        "the campaign ({records} records of {} s every {} s)",
        fmt_f64(campaign.duration),
        fmt_f64(campaign.dt)
    );
    limit.check(records.saturating_mul(campaign.grid()?.len()), &what)
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    main_with("napcal", || {
        match parse_hinted::<Cli>(&[], &HINTS).command {
            Command::Fit(a) => fit(a),
            Command::Plan(a) => plan(a),
        }
    })
}
