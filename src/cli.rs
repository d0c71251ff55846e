//! What the tools share: error reporting and exit codes, the pulse and run
//! flags, the bound on a run's size (`--max-samples`), the parsers and value
//! enums of the command lines, and the flags that mend a library's error
//! (the libraries' messages name none).

use anyhow::{anyhow, bail, Context, Result};
use clap::{Args, ValueEnum};
use nap_core::calib::Campaign;
use nap_core::decimal::Short;
use nap_core::{Arms, Interp, Method, Model, Pulse, PulseSet, TimeGrid, Vec3, Vec6};
use nap_io::calib::{campaign_files, list_records, Listed};
use nap_io::channels::{ChannelError, IntervalFrom, Processing, ReadOptions};
use nap_io::delimited::{ColumnRef, DelimitedOptions, TimeColumn};
use nap_io::detect::FileKind;
use nap_io::error::{FormatError, ParseError};
use nap_io::input::Gap;
use nap_io::isomme::{Fill, IsoError, IsoParseError, IsoUnit};
use nap_io::numbers::fmt_f64;
use nap_io::output::{display_name, open_input, RunFiles};
use nap_io::reference::ReferenceError;
use nap_io::trace::TraceFormat;
use std::io::BufRead;
use std::path::Path;
use std::process::ExitCode;

/// Runs a tool's body: prints `tool: <error chain>` on stderr and exits 1 on
/// failure; a closed output pipe ends the tool quietly with exit 0 (as
/// ripgrep and xsv do), so `napfld ... | head` is not an error. (A stdout
/// closed before the start, `tool >&-`, is an error: nothing can be written,
/// see `nap_io::output::temporaries`.) Running out of memory ends the tool
/// with exit 1 and a message too ([`crate::memory`]).
pub fn main_with(tool: &'static str, body: impl FnOnce() -> Result<()>) -> ExitCode {
    crate::memory::start(tool);
    match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{tool}: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Whether an error chain holds a broken pipe.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Parses a pulse flag's SPEC (a usage error, exit 2, when it does not).
pub fn parse_pulse(s: &str) -> Result<Pulse, String> {
    Pulse::parse(s).map_err(|e| e.to_string())
}

/// The six analytic input flags (DESIGN "PULSES"); each defaults to zero.
#[derive(Debug, Clone, Args)]
pub struct PulseArgs {
    /// Angular acceleration about x (rad/s^2): halfsine:PEAK,DURATION |
    /// sine:AMPLITUDE,FREQ_HZ[,PHASE_RAD] | const:VALUE
    #[arg(long = "wdot-x", value_name = "SPEC", value_parser = parse_pulse)]
    pub wdot_x: Option<Pulse>,
    /// Angular acceleration about y (rad/s^2), same SPEC forms
    #[arg(long = "wdot-y", value_name = "SPEC", value_parser = parse_pulse)]
    pub wdot_y: Option<Pulse>,
    /// Angular acceleration about z (rad/s^2), same SPEC forms
    #[arg(long = "wdot-z", value_name = "SPEC", value_parser = parse_pulse)]
    pub wdot_z: Option<Pulse>,
    /// Linear acceleration along x (g), same SPEC forms
    #[arg(long = "acc-x", value_name = "SPEC", value_parser = parse_pulse)]
    pub acc_x: Option<Pulse>,
    /// Linear acceleration along y (g), same SPEC forms
    #[arg(long = "acc-y", value_name = "SPEC", value_parser = parse_pulse)]
    pub acc_y: Option<Pulse>,
    /// Linear acceleration along z (g), same SPEC forms
    #[arg(long = "acc-z", value_name = "SPEC", value_parser = parse_pulse)]
    pub acc_z: Option<Pulse>,
}

impl PulseArgs {
    /// Whether any pulse flag was given.
    pub fn any(&self) -> bool {
        self.specs().iter().any(|(_, s)| s.is_some())
    }

    fn specs(&self) -> [(&'static str, &Option<Pulse>); 6] {
        [
            ("--wdot-x", &self.wdot_x),
            ("--wdot-y", &self.wdot_y),
            ("--wdot-z", &self.wdot_z),
            ("--acc-x", &self.acc_x),
            ("--acc-y", &self.acc_y),
            ("--acc-z", &self.acc_z),
        ]
    }

    /// The pulse set (absent channels zero).
    pub fn pulses(&self) -> PulseSet {
        let mut out = PulseSet::ZERO;
        for (i, (_, spec)) in self.specs().into_iter().enumerate() {
            let p = spec.unwrap_or(Pulse::ZERO);
            if i < 3 {
                out.angular[i] = p;
            } else {
                out.linear_g[i - 3] = p;
            }
        }
        out
    }
}

/// Parses `--omega0 WX,WY,WZ` (rad/s).
pub fn parse_omega0(s: &str) -> Result<Vec3, String> {
    parse_three(s, "WX,WY,WZ")
}

/// Parses `--at X,Y,Z` (a point: three lengths).
pub fn parse_point(s: &str) -> Result<Vec3, String> {
    parse_three(s, "X,Y,Z")
}

/// Three finite numbers separated by commas; `names` says which in a
/// message.
fn parse_three(s: &str, names: &str) -> Result<Vec3, String> {
    let v: Vec<&str> = s.split(',').map(str::trim).collect();
    if v.len() != 3 {
        return Err(format!("expected {names} (three numbers), found '{s}'"));
    }
    let mut w = Vec3::zeros();
    for (i, x) in v.iter().enumerate() {
        w[i] = match x.parse::<f64>() {
            Ok(f) if f.is_finite() => f,
            _ => return Err(format!("'{x}' is not a finite number")),
        };
    }
    Ok(w)
}

/// Parses a finite number for a flag such as `--dt`.
pub fn parse_finite(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(f) if f.is_finite() => Ok(f),
        _ => Err(format!("'{s}' is not a finite number")),
    }
}

/// Parses a time step: a finite number > 0.
pub fn parse_step(s: &str) -> Result<f64, String> {
    let f = parse_finite(s)?;
    if f > 0.0 {
        Ok(f)
    } else {
        Err(format!("the time step must be > 0, found {s}"))
    }
}

/// Parses a duration (s): a finite number > 0.
pub fn parse_duration(s: &str) -> Result<f64, String> {
    match parse_finite(s)? {
        f if f > 0.0 => Ok(f),
        _ => Err(format!("the duration must be > 0 s, found {s}")),
    }
}

/// Parses a finite number > 0 (an amplitude, a frequency, a speed).
pub fn parse_positive(s: &str) -> Result<f64, String> {
    match parse_finite(s)? {
        f if f > 0.0 => Ok(f),
        _ => Err(format!("expected a number > 0, found {s}")),
    }
}

/// Parses a finite number >= 0 (a noise level).
pub fn non_negative(s: &str) -> Result<f64, String> {
    match parse_finite(s)? {
        v if v >= 0.0 => Ok(v),
        _ => Err(format!("expected a number >= 0, found {s}")),
    }
}

/// A tilt strictly between 0 and 90 degrees: at either end the axis lies on
/// a coordinate axis and the cross term is not excited.
pub fn parse_tilt(s: &str) -> Result<f64, String> {
    match parse_finite(s)? {
        v if v > 0.0 && v < 90.0 => Ok(v),
        _ => Err(format!(
            "expected an angle between 0 and 90 degrees, found {s}"
        )),
    }
}

/// Trace layout on output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum FormatArg {
    /// Header row of lowercase names, one row per sample.
    #[default]
    Csv,
    /// The report's NAPLABG layout (Appendix C), four lines per sample.
    Report,
}

impl From<FormatArg> for nap_io::trace::TraceFormat {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Csv => nap_io::trace::TraceFormat::Csv,
            FormatArg::Report => nap_io::trace::TraceFormat::Report,
        }
    }
}

/// Interpolation of sampled input between samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum InterpArg {
    /// Cubic through the four neighbouring samples (fourth order).
    #[default]
    Cubic,
    /// Quintic through the six neighbouring samples (sixth order).
    Quintic,
    /// Straight line between neighbours (the report's EXTRAP).
    Linear,
}

impl From<InterpArg> for Interp {
    fn from(i: InterpArg) -> Self {
        match i {
            InterpArg::Cubic => Interp::Cubic,
            InterpArg::Quintic => Interp::Quintic,
            InterpArg::Linear => Interp::Linear,
        }
    }
}

/// Integration of the angular velocity in the field model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum MethodArg {
    /// Classical RK4, inputs evaluated at each stage's own time.
    #[default]
    Rk4,
    /// NAPFLDEUL: w(n+1) = w(n) + dt * wdot(n).
    Euler,
    /// NAPFLDRK as listed: RK4 with the inputs frozen at the step's end
    /// (first order; only to reproduce the report's residuals).
    Rk4Frozen,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Rk4 => Method::Rk4,
            MethodArg::Euler => Method::Euler,
            MethodArg::Rk4Frozen => Method::Rk4Frozen,
        }
    }
}

/// Which coefficient model to build from error terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum ModelArg {
    /// Rigid-body kinematics with the sensor model, nothing neglected.
    #[default]
    Exact,
    /// Appendix B Figure 2-2 repaired: angular channels to first order.
    FirstOrder,
    /// Figure 2-2 exactly as printed, slips included (reproduces CREATMAT).
    Report,
}

impl From<ModelArg> for Model {
    fn from(m: ModelArg) -> Self {
        match m {
            ModelArg::Exact => Model::Exact,
            ModelArg::FirstOrder => Model::FirstOrder,
            ModelArg::Report => Model::Report,
        }
    }
}

/// A model input's error as the user sees it (napfld's and naplab's
/// `--input` at `path`): a reader's error names its file and line, and says
/// which tool reads the file when it is of another kind ([`wrong_tool`]);
/// a time outside the record names the record's first or last sample and
/// the flag that keeps the run inside it; past the record's end, with the
/// run's end time `end` (the grid's last time), that time rather than the
/// integrator's own (an RK4 stage half a step on).
pub fn record_error<E>(path: &str, e: nap_core::StreamError<E>, end: Option<f64>) -> anyhow::Error
where
    E: std::error::Error + Send + Sync + 'static,
{
    use nap_core::StreamError;
    let name = display_name(path, true);
    match e {
        StreamError::Source(inner) => wrong_tool(anyhow::Error::new(inner), path, model_input),
        StreamError::OutOfRange { t, first, .. } if t < first => {
            anyhow!("{name}: {e}; give --start {} or later", Short(first))
        }
        StreamError::OutOfRange {
            t,
            last: Some(last),
            ..
        } if t > last && end.is_some_and(|end| end > last) => anyhow!(
            "{name}: the record ends at {} s, before the run's end time {} s; give --end {} or \
             earlier",
            Short(last),
            Short(end.unwrap_or(last)),
            Short(last)
        ),
        StreamError::OutOfRange {
            last: Some(last), ..
        } => anyhow!("{name}: {e}; give --end {} or earlier", Short(last)),
        other => anyhow!("{name}: {other}"),
    }
}

/// Unit of ASCII linear channels (expfile's and nap9's `--linear-units`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LinearUnits {
    /// g, x 386.089 (EXPERFILE's GC).
    #[value(name = "g")]
    G,
    /// in/s^2, as they are.
    #[value(name = "in/s2")]
    InS2,
    /// m/s^2, / 0.0254.
    #[value(name = "m/s2")]
    MS2,
}

impl LinearUnits {
    /// The channel unit it names.
    pub fn unit(self) -> nap_io::channels::Unit {
        use nap_io::channels::Unit;
        match self {
            LinearUnits::G => Unit::G,
            LinearUnits::InS2 => Unit::IN_S2,
            LinearUnits::MS2 => Unit::M_S2,
        }
    }
}

/// Unit of nap9's `--arms`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ArmsUnit {
    /// Inches (the report's unit).
    In,
    /// Millimetres.
    Mm,
}

impl ArmsUnit {
    /// `arms` given in this unit, in inches.
    pub fn to_inches(self, arms: Arms) -> Arms {
        match self {
            ArmsUnit::In => arms,
            ArmsUnit::Mm => Arms(arms.0.map(|r| r / nap_core::constants::MM_PER_IN)),
        }
    }
}

/// How NOVALUE samples of ISO-MME channels are filled (`--fill`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FillArg {
    /// A straight line in time between the valid samples either side.
    Linear,
    /// The previous valid sample.
    Hold,
}

impl From<FillArg> for Fill {
    fn from(f: FillArg) -> Fill {
        match f {
            FillArg::Linear => Fill::Linear,
            FillArg::Hold => Fill::Hold,
        }
    }
}

/// Parses a CSV delimiter: one ASCII character, or `tab`.
pub fn parse_delimiter(s: &str) -> Result<u8, String> {
    match s {
        "tab" | "\\t" | "\t" => Ok(b'\t'),
        s if s.len() == 1 && s.is_ascii() && !s.contains(['"', '\n', '\r']) => Ok(s.as_bytes()[0]),
        _ => Err(format!(
            "expected one ASCII character (`,` `;` `|` ...) or `tab`, found '{s}'"
        )),
    }
}

/// Parses a unit of time: `s`, `ms` or `us`.
pub fn parse_time_unit(s: &str) -> Result<IsoUnit, String> {
    match IsoUnit::parse(s) {
        Some(u) if u.quantity == nap_io::isomme::Quantity::Time => Ok(u),
        _ => Err(format!(
            "expected a unit of time (s, ms or us), found '{s}'"
        )),
    }
}

/// Parses a CSV time column: a header, `#K` (1-based) or `none`.
pub fn parse_time_column(s: &str) -> Result<TimeColumn, String> {
    if s == "none" {
        return Ok(TimeColumn::None);
    }
    match s.strip_prefix('#') {
        Some(k) => match k.parse::<usize>() {
            Ok(k) if k >= 1 => Ok(TimeColumn::Column(ColumnRef::Index(k))),
            _ => Err(format!("expected #K with K >= 1, found '{s}'")),
        },
        None if s.is_empty() => Err("expected a column's header, #K or none".to_string()),
        None => Ok(TimeColumn::Column(ColumnRef::Name(s.to_string()))),
    }
}

/// The channel-reading flags that the tools taking channels share
/// (expfile, nap9, napcfc): the NOVALUE policy of ISO-MME channels and how
/// CSV columns are read. Units of CSV columns are the tool's unit flag for
/// channels that state none (as for ASCII files).
#[derive(Debug, Clone, Args)]
pub struct ChannelFlags {
    /// Fill NOVALUE samples inside an ISO-MME channel: linear (a straight
    /// line between the valid samples either side) or hold (the previous
    /// valid sample) [default: a NOVALUE sample is an error naming it]
    #[arg(long, value_enum, ignore_case = true, value_name = "HOW")]
    pub fill: Option<FillArg>,
    /// Delimiter of CSV channels (FILE:NAME): one character or `tab`
    /// [default: the commonest of tab, `;`, `,` in the header row]
    #[arg(long = "csv-delimiter", value_name = "C", value_parser = parse_delimiter)]
    pub csv_delimiter: Option<u8>,
    /// Time column of CSV channels: its header, #K (1-based) or none
    /// [default: the first column headed t, time, `Time (s)` ...]
    #[arg(long = "csv-time", value_name = "NAME|#K|none", value_parser = parse_time_column)]
    pub csv_time: Option<TimeColumn>,
    /// Unit of the CSV time column: s, ms or us
    #[arg(long = "csv-time-unit", value_name = "UNIT", default_value = "s",
          value_parser = parse_time_unit)]
    pub csv_time_unit: IsoUnit,
    /// Lines before the header row of CSV channels (a logger's preamble)
    #[arg(long = "csv-skip", value_name = "N", default_value_t = 0)]
    pub csv_skip: usize,
}

impl ChannelFlags {
    /// The read options these flags give, for a tool that uses the first
    /// `samples` samples.
    pub fn options(&self, samples: Option<usize>) -> ReadOptions {
        ReadOptions {
            fill: self.fill.map_or(Fill::Refuse, Fill::from),
            delimited: DelimitedOptions {
                delimiter: self.csv_delimiter,
                time: self.csv_time.clone().unwrap_or_default(),
                unit: None,
                time_unit: self.csv_time_unit,
                skip_lines: self.csv_skip,
            },
            samples,
        }
    }
}

/// The processing flags of each raw channel that expfile and nap9 share:
/// the zero-offset correction and the CFC filter (issue 12, SAE J211-1).
#[derive(Debug, Clone, Args)]
pub struct ProcessFlags {
    /// Filter each channel with the SAE J211-1 CFC filter of class N (Hz:
    /// 60, 180, 600, 1000; at least 10 samples per cycle of N) before it is
    /// used. The filter runs forward and backward over the whole record, so
    /// each channel is read whole into memory: about 16 bytes a sample per
    /// channel while it is filtered (without --cfc, memory is flat in the
    /// record's length)
    #[arg(long, value_name = "N", value_parser = parse_cfc)]
    pub cfc: Option<f64>,
    /// Design frequency of --cfc: j211 (2.0775 x CFC) or iso6487 (2.0833 x
    /// CFC)
    #[arg(long, value_enum, ignore_case = true, default_value_t = StandardArg::J211)]
    pub standard: StandardArg,
    /// End treatment of --cfc: reflect (odd reflection over max(10 ms, 100
    /// samples)), steady, zero
    #[arg(long = "cfc-ends", value_enum, ignore_case = true, default_value_t = EndsArg::Reflect)]
    pub cfc_ends: EndsArg,
    /// Subtract each channel's mean over the pre-event window T0..T1 (s),
    /// which must lie inside the record, before filtering and combining
    /// (the samples up to T1 are held)
    #[arg(long, value_name = "T0,T1", value_parser = parse_window, allow_hyphen_values = true)]
    pub zero: Option<(f64, f64)>,
}

impl ProcessFlags {
    /// The processing these flags ask for.
    pub fn processing(&self) -> Processing {
        Processing {
            zero: self.zero,
            cfc: self.cfc.map(|cfc| nap_io::channels::CfcSpec {
                cfc,
                standard: self.standard.into(),
                ends: self.cfc_ends.into(),
            }),
        }
    }

    /// A line of provenance, empty when nothing is done:
    /// `zero offset over -0.02..-0.002 s; CFC 1000 (j211, reflect ends)`.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if let Some((t0, t1)) = self.zero {
            parts.push(format!(
                "zero offset over {}..{} s",
                fmt_f64(t0),
                fmt_f64(t1)
            ));
        }
        if let Some(c) = self.cfc {
            let std = match self.standard {
                StandardArg::J211 => "j211",
                StandardArg::Iso6487 => "iso6487",
            };
            let ends = match self.cfc_ends {
                EndsArg::Reflect => "reflect",
                EndsArg::Steady => "steady",
                EndsArg::Zero => "zero",
            };
            // `180`, not `180.0`: the class as a user types it.
            parts.push(format!("CFC {c} ({std}, {ends} ends)"));
        }
        parts.join("; ")
    }
}

/// Whether more than one whole channel reads stdin, or stdin feeds both a
/// whole channel and columns: it can be read once.
pub fn stdin_conflict<'a>(specs: impl IntoIterator<Item = &'a str>) -> bool {
    let (mut whole, mut columns) = (0, 0);
    for s in specs {
        if s == "-" {
            whole += 1;
        } else if s.starts_with("-:") {
            columns += 1;
        }
    }
    whole > 1 || (whole == 1 && columns > 0)
}

/// The files that channel specs read (`nap_io::channels::spec_files`), as
/// the inputs of a [`RunFiles`] check, so that `-o` cannot name one of them.
pub fn spec_inputs<'a>(specs: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    specs
        .into_iter()
        .flat_map(nap_io::channels::spec_files)
        .map(|p| p.to_string_lossy().into_owned())
        .collect()
}

/// Parses moment arms `R` or `R1,R2,R3` (finite, > 0).
pub fn parse_arms(s: &str) -> Result<Arms, String> {
    let v = s
        .split(',')
        .map(|x| match x.trim().parse::<f64>() {
            Ok(f) if f.is_finite() && f > 0.0 => Ok(f),
            _ => Err(format!("'{}' is not a finite number > 0", x.trim())),
        })
        .collect::<Result<Vec<f64>, String>>()?;
    match v[..] {
        [r] => Ok(Arms::equal(r)),
        [r1, r2, r3] => Ok(Arms([r1, r2, r3])),
        _ => Err(format!("expected R or R1,R2,R3, found {} numbers", v.len())),
    }
}

/// The most samples a run writes unless `--max-samples` says otherwise: a
/// billion rows is some 300 GB of trace, far beyond any crash test (a
/// 0.3 s record at 1 MHz is 300,001), and what a slip such as `--dt 1e-15`
/// or a stray time stamp of 1e9 s would otherwise write until the disk is
/// full.
pub const MAX_SAMPLES: u64 = 1_000_000_000;

/// 2^64, the first f64 past every u64.
const TWO_POW_64: f64 = 18_446_744_073_709_551_616.0;

/// Parses a count such as `--max-samples`: an integer, also in exponent
/// form (`2e9`), at least 1.
pub fn parse_count(s: &str) -> Result<u64, String> {
    let t = s.trim();
    if let Ok(n) = t.parse::<u64>() {
        if n >= 1 {
            return Ok(n);
        }
    }
    match t.parse::<f64>() {
        // At least 1, below 2^64 and whole: exactly a u64.
        Ok(f) if (1.0..TWO_POW_64).contains(&f) && f.fract() == 0.0 => Ok(f as u64),
        _ => Err(format!("expected a whole number >= 1, found {s}")),
    }
}

/// The bound on the samples a run writes (`--max-samples`), for naplab,
/// napfld (in [`RunFlags`]) and napcal plan: a run that would write more
/// is refused before it writes anything, with the number and this flag.
#[derive(Debug, Clone, Args)]
pub struct SampleLimit {
    /// Refuse a run that would write more than N samples (rows), before it
    /// starts; N may be written 2e9.
    #[arg(long = "max-samples", value_name = "N", default_value_t = MAX_SAMPLES,
          value_parser = parse_count)]
    pub max_samples: u64,
}

impl SampleLimit {
    /// Refuses `samples` samples if they exceed the bound; `what` says what
    /// they are ("the run (0 to 1 s every 1e-9 s)").
    pub fn check(&self, samples: u64, what: &str) -> Result<()> {
        if samples > self.max_samples {
            bail!(
                "{what} would write {samples} samples, more than the limit of {}; give \
                 --max-samples {samples} to allow it",
                self.max_samples
            );
        }
        Ok(())
    }

    /// Refuses a closed grid longer than the bound (an open one is bounded
    /// as its record is read: [`RunFlags::cap`]).
    pub fn check_grid(&self, grid: &TimeGrid) -> Result<()> {
        if grid.open {
            return Ok(());
        }
        self.check(
            grid.len(),
            &format!(
                "the run ({} to {} s every {} s)",
                fmt_f64(grid.start),
                fmt_f64(grid.t(grid.steps)),
                fmt_f64(grid.dt)
            ),
        )
    }
}

/// The flags of a run's time grid and initial state, which naplab and
/// napfld share, and the bound on its length. Their help says each tool's
/// own defaults, set with [`parse_with_help`].
#[derive(Debug, Clone, Args)]
pub struct RunFlags {
    /// Output time step (s).
    #[arg(long, value_parser = parse_step)]
    pub dt: Option<f64>,
    /// First output time (s).
    #[arg(long, value_parser = parse_finite)]
    pub start: Option<f64>,
    /// Last output time (s), inclusive.
    #[arg(long, value_parser = parse_finite)]
    pub end: Option<f64>,
    /// Initial angular velocity WX,WY,WZ (rad/s).
    #[arg(long, value_parser = parse_omega0, value_name = "WX,WY,WZ", allow_hyphen_values = true)]
    pub omega0: Option<Vec3>,
    /// The bound on the run's samples (`--max-samples`).
    #[command(flatten)]
    pub limit: SampleLimit,
}

impl RunFlags {
    /// The initial angular velocity (rad/s): `--omega0`, or at rest.
    pub fn omega0(&self) -> Vec3 {
        self.omega0.unwrap_or_else(Vec3::zeros)
    }

    /// Refuses a closed grid longer than `--max-samples`.
    pub fn check_grid(&self, grid: &TimeGrid) -> Result<()> {
        self.limit.check_grid(grid)
    }

    /// The measured record `samples` of `name`, bounded for a run without
    /// `--end` (whose grid runs to the record's last sample, unknown until
    /// the end): as soon as a sample lies so far from the start that the
    /// grid would pass `--max-samples`, the stream fails, before the run
    /// has written anything near that many. The grid's start and step are
    /// taken as napfld takes them: `--start` or the first sample's time,
    /// `--dt` or the tidied first interval. With `--end` the grid is known
    /// and checked up front ([`RunFlags::check_grid`]); the samples pass.
    pub fn cap<I, E>(&self, samples: I, name: &str) -> Capped<I>
    where
        I: Iterator<Item = Result<(f64, Vec6), E>>,
    {
        Capped {
            inner: samples,
            start: self.start,
            dt: self.dt,
            first: None,
            limit: match self.end {
                Some(_) => u64::MAX,
                None => self.limit.max_samples,
            },
            name: name.to_string(),
        }
    }
}

/// A record's samples bounded by [`RunFlags::cap`].
pub struct Capped<I> {
    inner: I,
    start: Option<f64>,
    dt: Option<f64>,
    first: Option<f64>,
    limit: u64,
    name: String,
}

impl<I, E> Iterator for Capped<I>
where
    I: Iterator<Item = Result<(f64, Vec6), E>>,
{
    type Item = Result<(f64, Vec6), CapError<E>>;

    fn next(&mut self) -> Option<Self::Item> {
        let (t, v) = match self.inner.next()? {
            Ok(s) => s,
            Err(e) => return Some(Err(CapError::Source(e))),
        };
        if self.limit == u64::MAX {
            return Some(Ok((t, v)));
        }
        let first = *self.first.get_or_insert(t);
        if self.dt.is_none() && t > first {
            self.dt = Some(nap_core::decimal::tidy_step(t - first));
        }
        let start = self.start.unwrap_or(first);
        if let Some(dt) = self.dt.filter(|dt| *dt > 0.0) {
            // Grid points from the start to t: a lower bound of the run's.
            let points = ((t - start) / dt).floor() + 1.0;
            if points > self.limit as f64 {
                return Some(Err(CapError::TooLong {
                    name: self.name.clone(),
                    t,
                    points,
                    start,
                    dt,
                    limit: self.limit,
                }));
            }
        }
        Some(Ok((t, v)))
    }
}

/// A bounded record's error: the reader's own, or a sample too far out.
#[derive(Debug)]
pub enum CapError<E> {
    /// The reader's error, as it is.
    Source(E),
    /// A sample at `t` makes the open grid longer than `limit`.
    TooLong {
        /// The record.
        name: String,
        /// The sample's time (s).
        t: f64,
        /// Grid points up to it.
        points: f64,
        /// The grid's start (s).
        start: f64,
        /// Its step (s).
        dt: f64,
        /// The bound.
        limit: u64,
    },
}

impl<E: std::fmt::Display> std::fmt::Display for CapError<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CapError::Source(e) => e.fmt(f),
            CapError::TooLong {
                name,
                t,
                points,
                start,
                dt,
                limit,
            } => write!(
                f,
                "{name}: a sample at t = {} s makes the run (from {} s every {} s to the \
                 record's end) write at least {points:.0} samples, more than the limit of \
                 {limit}; give --end, or --max-samples N to allow it",
                fmt_f64(*t),
                fmt_f64(*start),
                fmt_f64(*dt)
            ),
        }
    }
}

impl<E: std::error::Error> std::error::Error for CapError<E> {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CapError::Source(e) => e.source(),
            CapError::TooLong { .. } => None,
        }
    }
}

/// Parses the command line into `A`, first replacing the help of the
/// arguments named in `help` (`(id, text)`): a flattened block such as
/// [`RunFlags`] states each tool's own defaults that way. Exits as clap
/// does on a usage error or `--help`.
pub fn parse_with_help<A: clap::Parser>(help: &[(&'static str, &'static str)]) -> A {
    parse_hinted(help, &[])
}

/// A tool's own tip for a flag it does not have, in place of clap's guess:
/// `(flag, tip)`, or `(subcommand flag, tip)` for a flag of one
/// subcommand (`"plan -o"`). clap suggests the nearest name by spelling
/// (`--noise-linear` -> `--noise-angular`) or, beside a positional
/// argument, `-- --errors` (to pass the flag as a value): where that
/// misleads, the tool says what the user meant.
pub type FlagHint = (&'static str, &'static str);

/// [`parse_with_help`], with the values of every value enum taken in any
/// case, and an unknown flag listed in `hints` given the tool's tip instead
/// of clap's suggestion.
pub fn parse_hinted<A: clap::Parser>(
    help: &[(&'static str, &'static str)],
    hints: &[FlagHint],
) -> A {
    // Value names in any case (`--format CSV`): they are words, not codes.
    fn any_case(a: clap::Arg) -> clap::Arg {
        if a.get_possible_values().is_empty() || !a.get_action().takes_values() {
            a
        } else {
            a.ignore_case(true)
        }
    }
    let mut cmd = A::command()
        .mut_args(any_case)
        .mut_subcommands(|c| c.mut_args(any_case));
    for &(id, text) in help {
        cmd = cmd.mut_arg(id, |a| a.help(text));
    }
    let matches = cmd
        .clone()
        .try_get_matches()
        .unwrap_or_else(|e| with_hint(e, hints, &mut cmd).exit());
    A::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

/// napcal fit's records, listed (a manifest is read for the ones it names),
/// and checked against its outputs (`-o`, None being stdout, and the
/// files of `--report` and `--covariance`) before any record is read.
pub fn fit_records(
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
pub fn check_plan(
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

/// `e` with the tip of `hints` for its unknown flag, if it has one (a
/// subcommand's hints apply when the command line's first word names it),
/// and the plain usage of `cmd` (or of that subcommand) in place of the one
/// clap drew with its guess in it.
fn with_hint(mut e: clap::Error, hints: &[FlagHint], cmd: &mut clap::Command) -> clap::Error {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if e.kind() != ErrorKind::UnknownArgument {
        return e;
    }
    let Some(ContextValue::String(arg)) = e.get(ContextKind::InvalidArg) else {
        return e;
    };
    let flag = arg.split('=').next().unwrap_or(arg).to_string();
    let subcommand = std::env::args()
        .nth(1)
        .filter(|s| cmd.find_subcommand(s).is_some());
    let tip = hints
        .iter()
        .find_map(|&(key, tip)| match key.split_once(' ') {
            Some((sub, f)) => (subcommand.as_deref() == Some(sub) && f == flag).then_some(tip),
            None => (key == flag).then_some(tip),
        });
    if let Some(tip) = tip {
        e.remove(ContextKind::SuggestedArg);
        e.insert(
            ContextKind::Suggested,
            ContextValue::StyledStrs(vec![tip.into()]),
        );
        let name = called_as(cmd);
        *cmd = cmd.clone().bin_name(name);
        cmd.build();
        let usage = match subcommand.and_then(|s| cmd.find_subcommand_mut(s)) {
            Some(sub) => sub.render_usage(),
            None => cmd.render_usage(),
        };
        e.insert(ContextKind::Usage, ContextValue::StyledStr(usage));
    }
    e
}

/// Exits with a usage error (exit 2, clap's form) saying `message`.
pub fn usage_error<A: clap::CommandFactory>(message: impl std::fmt::Display) -> ! {
    let cmd = A::command();
    let name = called_as(&cmd);
    cmd.bin_name(name)
        .error(clap::error::ErrorKind::MissingRequiredArgument, message)
        .exit()
}

/// The tool's name as it was called (as clap names it in its own errors),
/// else `cmd`'s.
fn called_as(cmd: &clap::Command) -> String {
    std::env::args_os()
        .next()
        .and_then(|a| {
            std::path::Path::new(&a)
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
        })
        .unwrap_or_else(|| cmd.get_name().to_string())
}

/// Refuses a run of the field or laboratory model with no input at all
/// (neither `--input` nor a pulse flag), which would otherwise be a run of
/// zeros; a usage error (exit 2).
pub fn require_input<A: clap::CommandFactory>(input: Option<&str>, pulses: &PulseArgs) {
    if input.is_none() && !pulses.any() {
        usage_error::<A>(
            "no input: give --input FILE (a measured record) or at least one pulse \
             (--wdot-x, --wdot-y, --wdot-z, --acc-x, --acc-y, --acc-z)",
        );
    }
}

/// Refuses, before anything is read, two inputs that both read stdin
/// (`--coef - --input -`): the first would take all of it and the second
/// find it empty. `inputs` are `(flag, path)`.
pub fn one_stdin(inputs: &[(&str, Option<&str>)]) -> Result<()> {
    let dashes: Vec<&str> = inputs
        .iter()
        .filter(|(_, p)| *p == Some("-"))
        .map(|(f, _)| *f)
        .collect();
    match dashes[..] {
        [] | [_] => Ok(()),
        [a, b] => Err(anyhow!(
            "{a} and {b} both read stdin (`-`), which holds one input: give one of them as a file"
        )),
        [.., last] => Err(anyhow!(
            "{} and {last} all read stdin (`-`), which holds one input: give all but one of \
             them as files",
            dashes[..dashes.len() - 1].join(", ")
        )),
    }
}

/// Lines of a file's head within which a reader's failure counts as
/// "early" for [`wrong_tool`]: the file's first data lines, past the
/// comment block the report's files open with.
const EARLY_LINES: u64 = 64;

/// `e`, the error of reading `path`, with what that file looks like and
/// which tool reads it (`this looks like a coefficient file; napfld --coef
/// reads it`) when the reader failed early (within [`EARLY_LINES`], or
/// before any line) and the file's head ([`nap_io::detect()`]) is of a kind
/// `accepts` refuses. Stdin cannot be read again and gets no hint.
pub fn wrong_tool(e: anyhow::Error, path: &str, accepts: fn(FileKind) -> bool) -> anyhow::Error {
    let early = e
        .chain()
        .find_map(|c| c.downcast_ref::<FormatError>())
        .is_none_or(|f| f.line().is_none_or(|l| l <= EARLY_LINES));
    if !early || path == "-" {
        return e;
    }
    let Ok(file) = std::fs::File::open(path) else {
        return e;
    };
    let mut head = Vec::with_capacity(4096);
    if std::io::Read::read_to_end(
        &mut std::io::Read::take(file, nap_io::detect::HEAD_LEN as u64),
        &mut head,
    )
    .is_err()
    {
        return e;
    }
    let kind = nap_io::detect(&head);
    match kind.wrong_tool_hint() {
        Some(hint) if !accepts(kind) => anyhow!("{e:#}; {hint}"),
        _ => e,
    }
}

/// The kinds a model's `--input` takes (napfld, naplab): a trace or a
/// 7-column file.
pub fn model_input(kind: FileKind) -> bool {
    matches!(kind, FileKind::Trace(_) | FileKind::SevenColumn)
}

/// The kind creatmat, naplab `--errors` and napcal plan take.
pub fn error_terms(kind: FileKind) -> bool {
    kind == FileKind::ErrorTerms
}

/// The kind napfld `--coef` takes.
pub fn coefficients(kind: FileKind) -> bool {
    kind == FileKind::Coefficients
}

/// The kind conv and napcal fit take: a trace.
pub fn trace(kind: FileKind) -> bool {
    matches!(kind, FileKind::Trace(_))
}

/// Gaps reported one by one before the rest are only counted.
const GAP_WARNINGS: usize = 3;

/// A `tool: warning: ...` line on stderr for each of the first
/// [`GAP_WARNINGS`] gaps of a record (whole missing samples, accepted by
/// the uniformity rule), then one line saying that further ones are not
/// reported.
pub fn gap_warner(tool: &'static str) -> impl FnMut(&Gap) + Send + 'static {
    let mut seen = 0usize;
    move |g: &Gap| {
        seen += 1;
        if seen <= GAP_WARNINGS {
            eprintln!("{tool}: warning: {g}");
        }
        if seen == GAP_WARNINGS + 1 {
            eprintln!(
                "{tool}: warning: {}: more gaps; not reported one by one",
                g.name
            );
        }
    }
}

/// A warning about an error-term file whose header makes a default run of
/// one sample: DTIME longer than FTIME - STIME (creatmat, naplab).
pub fn one_sample_warning(terms: &nap_core::ErrorTerms, name: &str) -> Option<String> {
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

/// Opens an input (`-` is stdin) and names it for messages (`<stdin>`);
/// failing, `cannot open NAME: why`.
pub fn open_named(path: &str) -> Result<(Box<dyn BufRead>, String)> {
    let name = display_name(path, true);
    let r = open_input(path).with_context(|| format!("cannot open {name}"))?;
    Ok((r, name))
}

/// A reference error as napfld's user sees it: a reference on another grid
/// is mended by napfld's own flags.
pub fn reference_error(e: ReferenceError) -> anyhow::Error {
    match e {
        ReferenceError::Mismatch { .. } => {
            anyhow!("{e}; give napfld the reference's --dt and --start")
        }
        other => other.into(),
    }
}

/// A channel error as the user of expfile or nap9 sees it: the library
/// says what is wrong with the files; this adds the flag that mends it.
pub fn channel_error(e: ChannelError) -> anyhow::Error {
    match with_flags(&e) {
        Some(text) => anyhow!(text),
        None => e.into(),
    }
}

/// The message of `e` with the flag that mends it, if one does.
fn with_flags(e: &ChannelError) -> Option<String> {
    const IGNORE: &str = "; give --ignore-yunits to take the values as they are";
    Some(match e {
        ChannelError::UnknownUnit { .. } => format!("{e}{IGNORE}"),
        ChannelError::WrongQuantity { field, .. } if *field != "column" => format!("{e}{IGNORE}"),
        ChannelError::Iso(IsoError::Parse { kind, .. })
            if matches!(**kind, IsoParseError::Missing { .. }) =>
        {
            format!("{e}: --fill linear or --fill hold")
        }
        ChannelError::NoInterval => format!("{e}; give --dt"),
        ChannelError::NoLength => format!("{e}: give at least one channel, or --samples N"),
        ChannelError::LengthMismatch { .. } => {
            format!("{e}; give --samples N to use the first N of each")
        }
        ChannelError::IntervalDisagrees {
            given,
            label,
            name,
            stated,
        } => format!("--dt {given} s disagrees with {label}: {name}: {stated}"),
        ChannelError::TooShort {
            label,
            name,
            len,
            want,
        } => format!("--samples {want}: {label}: {name} has only {len} samples"),
        ChannelError::ColumnStep {
            label,
            name,
            step,
            interval,
            from: IntervalFrom::Given,
        } => format!(
            "{label}: {name}: the time column steps {} s, but --dt is {} s",
            fmt_f64(*step),
            fmt_f64(*interval)
        ),
        ChannelError::Format(FormatError::Parse {
            name,
            line,
            kind: ParseError::HeaderRow { found },
        }) => format!(
            "{name}:{line}: expected the numbers of one channel (uds2ascii without --time, or \
             the UDS file itself), found a header row {found:?}"
        ),
        ChannelError::Labelled { label, error } => format!("{label}: {}", with_flags(error)?),
        _ => return None,
    })
}

/// A picture's error as napplot's user sees it: the library says what is
/// wrong with the files; this adds the flag that mends it.
pub fn figure_error(e: nap_plot::FigureError) -> anyhow::Error {
    use nap_plot::FigureError;
    match e {
        FigureError::NoParam { .. } => anyhow!("{e}: choose with --param NAME (or --page six)"),
        FigureError::NoInterval { .. } => anyhow!("{e}; give --dt S"),
        FigureError::Labels { .. } => anyhow!("{e} (--label)"),
        FigureError::NothingOnLog { .. } => anyhow!("{e}; leave out --log"),
        FigureError::Channel(c) => channel_error(c),
        other => other.into(),
    }
}

// ---------------------------------------------------------------------------
// Filtering, the point of the head, the criteria (napcfc, napfld --at,
// napinj).

/// Parses a zero-offset window `T0,T1` (s): two finite numbers, T0 < T1
/// (`--zero`).
pub fn parse_window(s: &str) -> Result<(f64, f64), String> {
    let v: Vec<&str> = s.split(',').map(str::trim).collect();
    let [a, b] = v[..] else {
        return Err(format!("expected T0,T1 (two times in s), found '{s}'"));
    };
    let (t0, t1) = (parse_finite(a)?, parse_finite(b)?);
    if t0 < t1 {
        Ok((t0, t1))
    } else {
        Err(format!("expected T0 < T1, found {a} and {b}"))
    }
}

/// Parses a channel frequency class: a finite number > 0 (Hz).
pub fn parse_cfc(s: &str) -> Result<f64, String> {
    match parse_finite(s)? {
        v if v > 0.0 => Ok(v),
        _ => Err(format!(
            "a channel frequency class is a number > 0 (60, 180, 600, 1000), found {s}"
        )),
    }
}

/// Whose CFC design frequency (`nap_core::filter::Standard`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum StandardArg {
    /// SAE J211-1 Appendix C: design frequency 2.0775 x CFC.
    #[default]
    J211,
    /// ISO 6487: design frequency 1.25 x 5/3 x CFC (2.0833 x CFC).
    Iso6487,
}

impl From<StandardArg> for nap_core::filter::Standard {
    fn from(s: StandardArg) -> Self {
        match s {
            StandardArg::J211 => nap_core::filter::Standard::J211,
            StandardArg::Iso6487 => nap_core::filter::Standard::Iso6487,
        }
    }
}

/// How the CFC filter starts at the ends (`nap_core::filter::EndTreatment`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum EndsArg {
    /// Odd reflection over max(10 ms, 100 samples), each pass from steady
    /// state.
    #[default]
    Reflect,
    /// No padding, each pass from steady state at its first sample.
    Steady,
    /// No padding, from rest (the bare Appendix C recursion).
    Zero,
}

impl From<EndsArg> for nap_core::filter::EndTreatment {
    fn from(e: EndsArg) -> Self {
        use nap_core::filter::EndTreatment;
        match e {
            EndsArg::Reflect => EndTreatment::Reflect,
            EndsArg::Steady => EndTreatment::SteadyState,
            EndsArg::Zero => EndTreatment::Zero,
        }
    }
}

/// The BrIC critical angular velocities (`nap_core::criteria::BricSet`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum BricSetArg {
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
pub fn parse_frame(s: &str) -> Result<nap_core::criteria::Frame, String> {
    s.parse()
        .map_err(|e: nap_core::criteria::FrameError| e.to_string())
}

/// The unit of `--at`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum AtUnit {
    /// Inches.
    #[default]
    In,
    /// Millimetres (divided by 25.4).
    Mm,
}

/// napfld's `--at X,Y,Z [--at-unit in|mm]`: the corrected linear
/// acceleration at a point of the head instead of the package origin.
#[derive(Debug, Clone, Args)]
pub struct AtFlags {
    /// Write the corrected linear acceleration (rx ry rz) at the point X,Y,Z
    /// of the head, package axes, instead of at the package origin:
    /// a_P = a_0 + wdot x r + w x (w x r), with the corrected wdot and the
    /// estimated w. In inches (or --at-unit mm).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_point, allow_hyphen_values = true,
          conflicts_with = "reference")]
    pub at: Option<Vec3>,
    /// Unit of --at.
    #[arg(long, value_enum, default_value_t = AtUnit::In, requires = "at")]
    pub at_unit: AtUnit,
}

impl AtFlags {
    /// The point in inches, if one is given.
    pub fn point(&self) -> Option<Vec3> {
        self.at.map(|p| match self.at_unit {
            AtUnit::In => p,
            AtUnit::Mm => p / nap_core::constants::MM_PER_IN,
        })
    }

    /// The output transform: the sample at the point, or as it is.
    pub fn apply(&self, s: nap_core::TraceSample) -> nap_core::TraceSample {
        match self.point() {
            Some(r) => nap_core::criteria::at_point(&s, &r),
            None => s,
        }
    }
}

/// A filtering error with the flag that mends it, where one does.
pub fn cfc_error(e: nap_io::cfc::CfcError) -> anyhow::Error {
    use nap_io::cfc::CfcError;
    match &e {
        CfcError::NoInterval { .. } => anyhow!("{e}; give --dt"),
        CfcError::IntervalStated { .. } => anyhow!("{e}; leave out --dt"),
        CfcError::NoColumns { .. } => {
            anyhow!("{e}; --param names columns of traces and 7-column files")
        }
        CfcError::Channel(c) => match with_flags(c) {
            Some(text) => anyhow!(text),
            None => e.into(),
        },
        _ => e.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nap_io::channels::Quantity;

    fn hinted(e: ChannelError) -> String {
        format!("{:#}", channel_error(e))
    }

    #[test]
    fn counts_read_in_either_form_and_only_whole() {
        assert_eq!(parse_count("1000000000"), Ok(MAX_SAMPLES));
        assert_eq!(parse_count("2e9"), Ok(2_000_000_000));
        assert_eq!(parse_count(" 17 "), Ok(17));
        for bad in ["0", "-3", "1.5", "2.5e0", "nan", "inf", "1e20", "x"] {
            assert!(parse_count(bad).is_err(), "{bad} was accepted");
        }
    }

    fn flags(start: Option<f64>, dt: Option<f64>, end: Option<f64>, max: u64) -> RunFlags {
        RunFlags {
            dt,
            start,
            end,
            omega0: None,
            limit: SampleLimit { max_samples: max },
        }
    }

    /// The times a capped record lets through before it fails, and the
    /// failure's grid points.
    fn through(run: &RunFlags, times: &[f64]) -> (usize, Option<f64>) {
        let samples = times
            .iter()
            .map(|&t| Ok::<_, ParseError>((t, Vec6::zeros())));
        let mut passed = 0;
        for s in run.cap(samples, "r.dat") {
            match s {
                Ok(_) => passed += 1,
                Err(CapError::TooLong { points, .. }) => return (passed, Some(points)),
                Err(CapError::Source(e)) => panic!("{e}"),
            }
        }
        (passed, None)
    }

    #[test]
    fn an_open_grid_is_refused_at_the_first_sample_that_passes_the_bound() {
        let times = [0.0, 0.001, 0.002, 0.5, 10.0];
        // dt from the first interval, 0.001 s: 0.5 s is grid point 501, 10 s
        // point 10001.
        assert_eq!(
            through(&flags(None, None, None, 1000), &times),
            (4, Some(10_001.0))
        );
        assert_eq!(through(&flags(None, None, None, 10_001), &times), (5, None));
        // --dt and --start set the grid: from 0.25 s every 0.5 s, 10 s is
        // point 20 (floor(9.75 / 0.5) + 1).
        assert_eq!(
            through(&flags(Some(0.25), Some(0.5), None, 19), &times),
            (4, Some(20.0))
        );
        // With --end the grid is closed, checked up front: nothing is cut.
        assert_eq!(
            through(&flags(None, None, Some(0.002), 3), &times),
            (5, None)
        );
        let e = flags(None, None, None, 1000)
            .cap(
                times
                    .iter()
                    .map(|&t| Ok::<_, ParseError>((t, Vec6::zeros()))),
                "r.dat",
            )
            .find_map(Result::err)
            .unwrap();
        assert_eq!(
            e.to_string(),
            "r.dat: a sample at t = 10.0 s makes the run (from 0.0 s every 0.001 s to the \
             record's end) write at least 10001 samples, more than the limit of 1000; give \
             --end, or --max-samples N to allow it"
        );
    }

    #[test]
    fn a_closed_grid_longer_than_the_bound_is_refused_with_the_flag() {
        let limit = SampleLimit { max_samples: 100 };
        let grid = TimeGrid::new(0.0, 0.1, 0.001).unwrap();
        assert_eq!(
            format!("{:#}", limit.check_grid(&grid).unwrap_err()),
            "the run (0.0 to 0.1 s every 0.001 s) would write 101 samples, more than the limit \
             of 100; give --max-samples 101 to allow it"
        );
        assert!(SampleLimit { max_samples: 101 }.check_grid(&grid).is_ok());
        assert!(limit
            .check_grid(&TimeGrid::open(0.0, 1e-9).unwrap())
            .is_ok());
    }

    #[test]
    fn channel_errors_get_the_flag_that_mends_them() {
        assert_eq!(
            hinted(ChannelError::NoInterval),
            "no sample interval: ASCII channels carry none; give --dt"
        );
        assert_eq!(
            hinted(ChannelError::NoLength),
            "no channel given, so no record length: give at least one channel, or --samples N"
        );
        assert_eq!(
            hinted(ChannelError::TooShort {
                label: "--gdotz".into(),
                name: "short.txt".into(),
                len: 150,
                want: 151,
            }),
            "--samples 151: --gdotz: short.txt has only 150 samples"
        );
        assert_eq!(
            hinted(ChannelError::IntervalDisagrees {
                given: 0.001,
                label: "--qdotx".into(),
                name: "a.uds".into(),
                stated: "DEL 0.0001 s".into(),
            }),
            "--dt 0.001 s disagrees with --qdotx: a.uds: DEL 0.0001 s"
        );
        let wrong = ChannelError::WrongQuantity {
            label: "--gdotx".into(),
            name: "a.uds".into(),
            field: "YUNITS",
            unit: "G'S".into(),
            found: Quantity::Linear,
            want: Quantity::Angular,
        };
        assert!(hinted(wrong).ends_with("; give --ignore-yunits to take the values as they are"));
        // Inside a channel's role, and in a parse error of an ASCII channel.
        let row = ChannelError::Format(FormatError::parse(
            "tv.csv",
            1,
            ParseError::HeaderRow {
                found: "time,value".into(),
            },
        ));
        assert_eq!(
            hinted(ChannelError::Labelled {
                label: "--a0x".into(),
                error: Box::new(row),
            }),
            "--a0x: tv.csv:1: expected the numbers of one channel (uds2ascii without --time, or \
             the UDS file itself), found a header row \"time,value\""
        );
        // What no flag mends keeps the library's message.
        assert_eq!(
            hinted(ChannelError::NoSamples {
                name: "e.txt".into()
            }),
            "e.txt: no samples"
        );
    }

    #[test]
    fn windows_and_classes_are_checked() {
        assert_eq!(parse_window("-0.01, 0"), Ok((-0.01, 0.0)));
        assert!(parse_window("0,0").unwrap_err().contains("T0 < T1"));
        assert!(parse_window("0").unwrap_err().contains("T0,T1"));
        assert!(parse_window("0,1,2").is_err());
        assert!(parse_window("a,1").is_err());
        assert_eq!(parse_cfc("1000"), Ok(1000.0));
        assert!(parse_cfc("0").is_err() && parse_cfc("-60").is_err() && parse_cfc("inf").is_err());
    }

    #[test]
    fn the_point_is_in_inches() {
        let at = AtFlags {
            at: Some(Vec3::new(25.4, -50.8, 0.0)),
            at_unit: AtUnit::Mm,
        };
        assert_eq!(at.point(), Some(Vec3::new(1.0, -2.0, 0.0)));
        let none = AtFlags {
            at: None,
            at_unit: AtUnit::In,
        };
        let s = nap_core::TraceSample {
            time: 0.0,
            w: Vec3::new(0.0, 0.0, 10.0),
            truth: nap_core::Vec6::zeros(),
            measured: nap_core::Vec6::zeros(),
        };
        assert_eq!(none.apply(s), s);
        // Spin about z at 10 rad/s, 1 in out along x: -100 in/s^2 along x.
        let at = AtFlags {
            at: Some(Vec3::new(1.0, 0.0, 0.0)),
            at_unit: AtUnit::In,
        };
        assert_eq!(at.apply(s).truth[3], -100.0);
    }

    #[test]
    fn filtering_errors_get_their_flag() {
        use nap_io::cfc::CfcError;
        let e = cfc_error(CfcError::NoInterval {
            name: "a.txt".into(),
        });
        assert_eq!(
            format!("{e:#}"),
            "a.txt: an ASCII channel states no sample interval; give --dt"
        );
    }
}
