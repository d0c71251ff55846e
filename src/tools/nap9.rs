//! nap9: nine raw accelerometer channels -> the package's six outputs (the
//! combination A1-17..A1-19 and Appendix A3, `nap_core::nine`), written as
//! the 7-column experimental file that naplab and napfld read. Reading,
//! units, the time base and the streaming are `nap_io::channels`; this is
//! glue.

use crate::cli::{
    channel_error, main_with, parse_arms, parse_step, spec_inputs, stdin_conflict, ChannelFlags,
    LinearUnits, ProcessFlags,
};
use anyhow::{bail, Result};
use clap::error::{ContextKind, ContextValue, ErrorKind};
use clap::{CommandFactory, Parser, ValueEnum};
use nap_core::nine::{Nine, CHANNEL_NAMES};
use nap_core::Arms;
use nap_io::channels::{open_specs, time_base_of, Block, Lockstep, Member, Quantity, CHUNK};
use nap_io::experimental::ExperimentalWriter;
use nap_io::numbers::fmt_f64;
use nap_io::output::{create_output, RunFiles};
use std::process::ExitCode;

/// Shortest moment arm taken without --any-arms (in): a head package's
/// blocks sit a few centimetres from its origin; 0.2 in (5 mm) is less than
/// any mount allows.
const ARMS_MIN_IN: f64 = 0.2;

/// Longest moment arm taken without --any-arms (in): 12 in (30 cm) is
/// beyond the size of a head.
const ARMS_MAX_IN: f64 = 12.0;

/// Longest sample interval taken without a warning (s): impact data are
/// sampled at 10 kHz or more (SAE J211-1: at least 10 x CFC 1000); 1 ms is
/// already coarse, and `--dt 0.1` is milliseconds typed as seconds.
const LONG_INTERVAL_S: f64 = 1e-3;

/// Nine raw accelerometer channels -> the package's three angular and three
/// linear accelerations, as the 7-column experimental file
/// `t ax ay az wdotx wdoty wdotz` (s, in/s^2, rad/s^2) for naplab/napfld --input.
///
/// The channels are named by location and direction (Appendix A1):
///   location 0, the origin:          a0x a0y a0z
///   location 1, on x at rho_1:       a1y a1z      (no x sensor)
///   location 2, on y at rho_2:       a2x a2z      (no y sensor)
///   location 3, on z at rho_3:       a3x a3y      (no z sensor)
///
/// The outputs (A1-17..A1-19):
///   wdot_x = (a2z - a0z)/(2 rho_2) - (a3y - a0y)/(2 rho_3)
///   wdot_y = (a3x - a0x)/(2 rho_3) - (a1z - a0z)/(2 rho_1)
///   wdot_z = (a1y - a0y)/(2 rho_1) - (a2x - a0x)/(2 rho_2)
///   a      = (a0x, a0y, a0z)
/// exact for ideal sensors whatever the angular velocity. The errors of a
/// real package are corrected afterwards by napfld with its coefficients.
///
/// A channel (docs/FORMATS.md, "Channel specs") is one of:
///   FILE            ASCII numbers (in --linear-units), a UDS-1992 file
///                   (converted from its YUNITS; its DEL and NFP*DEL give
///                   the time base) or an ISO-MME channel file
///                   (Channel/TEST.001: its Unit, Time of first sample and
///                   Sampling interval), told apart by the first bytes
///   TEST:CODE       the channel of ISO code CODE of an ISO-MME test (its
///                   folder, .mme, .chn or .zip); `?` matches any character
///   FILE:NAME       a column of a CSV file with a header row (in
///   FILE:#K         --linear-units, timed by its time column), or of a
///                   7-column file (ax ay az, in/s^2, timed by its t)
///   -, -:NAME       stdin (one whole channel, or columns of one file)
///
/// All nine channels are required and must agree in length (or give
/// --samples N) and in time base; ASCII channels take the time base of the
/// others, or start at 0 with --dt. A NOVALUE sample of an ISO-MME channel
/// is an error unless --fill says how to fill it.
///
/// Memory: the channels are streamed, so memory is flat in their length
/// (about 20 MB whatever the length); stdin and pipes are held in memory
/// (8 bytes a sample); --cfc holds every channel (about 16 bytes a sample
/// per channel while it is filtered).
#[derive(Parser, Debug)]
#[command(
    version,
    verbatim_doc_comment,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExamples (from the repository root; testdata/nap9/README.md):\n  \
        nap9 --a0x testdata/nap9/a0x.txt --a0y testdata/nap9/a0y.txt --a0z testdata/nap9/a0z.txt \
        --a1y testdata/nap9/a1y.txt --a1z testdata/nap9/a1z.txt --a2x testdata/nap9/a2x.txt \
        --a2z testdata/nap9/a2z.txt --a3x testdata/nap9/a3x.txt --a3y testdata/nap9/a3y.txt \
        --arms 1.2,1.9,2.4 --dt 0.0001 -o nap9.dat\n  \
        creatmat testdata/nap9/package.dat -o package.coef\n  \
        napfld --coef package.coef --input nap9.dat --omega0 40,-30,50 -o corrected.csv\n  \
        nap9 --a0x testdata/series/T01/T01.mme:11HEADCG00H3ACX0 --a0y \
        testdata/series/T01/T01.mme:11HEADCG00H3ACY0 --a0z \
        testdata/series/T01/T01.mme:11HEADCG00H3ACZ0 --a1y \
        testdata/series/T01/T01.mme:11HEADFR00H3ACY0 --a1z \
        testdata/series/T01/T01.mme:11HEADFR00H3ACZ0 --a2x \
        testdata/series/T01/T01.mme:11HEADLE00H3ACX0 --a2z \
        testdata/series/T01/T01.mme:11HEADLE00H3ACZ0 --a3x \
        testdata/series/T01/T01.mme:11HEADTP00H3ACX0 --a3y \
        testdata/series/T01/T01.mme:11HEADTP00H3ACY0 --arms 1.2,1.9,2.4 --zero -0.02,-0.002 \
        --cfc 1000 -o T01.dat"
)]
struct Args {
    /// Origin, x direction.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    a0x: String,
    /// Origin, y direction.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    a0y: String,
    /// Origin, z direction.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    a0z: String,
    /// On the x axis (rho_1), y direction.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    a1y: String,
    /// On the x axis (rho_1), z direction.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    a1z: String,
    /// On the y axis (rho_2), x direction.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    a2x: String,
    /// On the y axis (rho_2), z direction.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    a2z: String,
    /// On the z axis (rho_3), x direction.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    a3x: String,
    /// On the z axis (rho_3), y direction.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    a3y: String,
    /// Moment arms: one for all three locations, or rho_1,rho_2,rho_3
    /// (0.2 to 12 in unless --any-arms).
    #[arg(long, value_name = "R|R1,R2,R3", value_parser = parse_arms)]
    arms: Arms,
    /// Unit of --arms.
    #[arg(long, value_enum, ignore_case = true, default_value_t = ArmsUnit::In)]
    arms_unit: ArmsUnit,
    /// Take --arms as given even outside 0.2 to 12 in.
    #[arg(long)]
    any_arms: bool,
    /// Sample interval (s) of ASCII channels [default: that of the UDS,
    /// ISO-MME, CSV or 7-column channels, which it must then match]; over
    /// 1 ms is warned about.
    #[arg(long, value_parser = parse_step)]
    dt: Option<f64>,
    /// Use the first N samples of every channel (needed when they differ in
    /// length).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    samples: Option<u64>,
    /// Unit of the channels that state none (ASCII files, CSV columns);
    /// UDS channels: their YUNITS, ISO-MME: their Unit, 7-column: in/s^2.
    #[arg(long, value_enum, ignore_case = true, default_value_t = LinearUnits::G)]
    linear_units: LinearUnits,
    /// Take UDS and ISO-MME values as numbers in --linear-units, whatever
    /// their YUNITS or Unit.
    #[arg(long)]
    ignore_yunits: bool,
    #[command(flatten)]
    channels: ChannelFlags,
    #[command(flatten)]
    process: ProcessFlags,
    /// Output 7-column file (default stdout; `-` is stdout).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
}

impl Args {
    fn specs(&self) -> [&str; 9] {
        [
            &self.a0x, &self.a0y, &self.a0z, &self.a1y, &self.a1z, &self.a2x, &self.a2z, &self.a3x,
            &self.a3y,
        ]
    }
}

/// The provenance comment at the top of the output.
fn provenance(args: &Args, arms: &Arms, members: &[Member], count: usize, t0: f64) -> String {
    let a = arms.0.map(fmt_f64);
    let mut s = format!(
        "nap9 {}: {} samples from t = {} s; arms rho_1 {} rho_2 {} rho_3 {} in\n\
         t s, ax ay az in/s^2 (origin sensors, Appendix A3), \
         wdotx wdoty wdotz rad/s^2 (A1-17..A1-19)",
        env!("CARGO_PKG_VERSION"),
        count,
        if count == 0 { "-".into() } else { fmt_f64(t0) },
        a[0],
        a[1],
        a[2],
    );
    let processing = args.process.describe();
    if !processing.is_empty() {
        s.push_str(&format!("\neach channel: {processing}"));
    }
    let ascii = args.linear_units.unit().name;
    for (n, m) in CHANNEL_NAMES.iter().zip(members) {
        let source = m.reader.source().describe(args.ignore_yunits, Some(ascii));
        s.push_str(&format!("\n{n}: {} ({source})", m.reader.name()));
    }
    s
}

/// Refuses arms outside the plausible range of a head package, saying
/// what they would be in the other unit.
fn check_arms(args: &Args, inches: &Arms) -> Result<()> {
    let plausible = |a: &Arms| a.0.iter().all(|r| (ARMS_MIN_IN..=ARMS_MAX_IN).contains(r));
    if args.any_arms || plausible(inches) {
        return Ok(());
    }
    // Six significant decimals: a message, not a value to read back.
    let list = |a: &Arms| {
        a.0.map(|r| {
            let t = format!("{r:.6}");
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        })
        .join(",")
    };
    let (given, unit) = (list(&args.arms), args.arms_unit);
    let range =
        format!("{ARMS_MIN_IN} to {ARMS_MAX_IN} in, the plausible range for a head package");
    match unit {
        ArmsUnit::In => {
            let as_mm = ArmsUnit::Mm.to_inches(args.arms);
            let other = if plausible(&as_mm) {
                format!(
                    "; read as millimetres they would be {} in: give --arms-unit mm",
                    list(&as_mm)
                )
            } else {
                String::new()
            };
            bail!("--arms {given} (in) is outside {range}{other}; or give --any-arms to use them as given")
        }
        ArmsUnit::Mm => {
            let other = if plausible(&args.arms) {
                "; read as inches they would be in range: drop --arms-unit mm".to_string()
            } else {
                String::new()
            };
            bail!(
                "--arms {given} mm is {} in, outside {range}{other}; or give --any-arms to use \
                 them as given",
                list(inches)
            )
        }
    }
}

fn run(args: Args) -> Result<()> {
    RunFiles::new()
        .inputs(spec_inputs(args.specs()))
        .output(args.output.as_deref())
        .check()?;
    let arms = args.arms_unit.to_inches(args.arms);
    check_arms(&args, &arms)?;
    let nine = Nine::new(arms)?;
    let labels = CHANNEL_NAMES.map(|n| format!("--{n}"));
    let specs: Vec<(&str, &str)> = labels
        .iter()
        .map(String::as_str)
        .zip(args.specs())
        .collect();
    let samples = args.samples.map(|n| n as usize);
    let readers = open_specs(&specs, &args.channels.options(samples)).map_err(channel_error)?;
    let summaries: Vec<(&str, _)> = specs
        .iter()
        .map(|s| s.0)
        .zip(readers.iter().map(|r| r.summary()))
        .collect();
    let tb = time_base_of(&summaries, args.dt, samples, 1).map_err(channel_error)?;
    if tb.dt > LONG_INTERVAL_S {
        eprintln!(
            "nap9: warning: the sample interval is {} s, longer than {} ms: head-impact data are \
             sampled at 10 kHz or more (is --dt in seconds?)",
            fmt_f64(tb.dt),
            fmt_f64(LONG_INTERVAL_S * 1e3)
        );
    }
    let unit = args.linear_units.unit();
    let members = readers
        .into_iter()
        .zip(&labels)
        .map(|(r, label)| Member::new(label, r, Quantity::Linear, unit, args.ignore_yunits, 1.0))
        .collect::<Result<Vec<_>, _>>()
        .map_err(channel_error)?;
    let count = tb.count();
    let t0 = tb.first_time();
    let head = provenance(&args, &arms, &members, count, t0);
    let mut stream =
        Lockstep::new(members, tb, args.process.processing()).map_err(channel_error)?;

    let mut w = ExperimentalWriter::new(create_output(args.output.as_deref())?);
    w.comment(&head)?;
    let mut block = Block::default();
    while stream
        .next_block(&mut block, CHUNK)
        .map_err(channel_error)?
    {
        let v = &block.values;
        let outputs = nine.combine_records(&std::array::from_fn::<_, 9, _>(|i| v[i].as_slice()))?;
        for (t, x) in block.times.iter().zip(&outputs) {
            w.write(*t, x)?;
        }
    }
    Ok(w.finish()?.commit()?)
}

/// Location `l` and the directions it carries (Appendix A1).
const LOCATIONS: [(&str, &str, &str); 3] = [
    ("1", "on the x axis, rho_1", "y and z (--a1y, --a1z)"),
    ("2", "on the y axis, rho_2", "x and z (--a2x, --a2z)"),
    ("3", "on the z axis, rho_3", "x and y (--a3x, --a3y)"),
];

/// For an unknown `--aLD` flag naming a sensor the package does not have,
/// what it does have (clap would suggest the nearest spelling, `--a3x` for
/// `--a1x`, which is another sensor).
fn sensor_hint(e: &clap::Error) -> Option<String> {
    if e.kind() != ErrorKind::UnknownArgument {
        return None;
    }
    let Some(ContextValue::String(arg)) = e.get(ContextKind::InvalidArg) else {
        return None;
    };
    let flag = arg.split('=').next().unwrap_or(arg);
    let rest = flag.strip_prefix("--a")?;
    let (loc, dir) = (rest.get(..1)?, rest.get(1..)?);
    let (_, where_, carries) = LOCATIONS.iter().find(|(l, _, _)| *l == loc)?;
    if !matches!(dir, "x" | "y" | "z") {
        return None;
    }
    Some(format!(
        "error: unexpected argument '{flag}': location {loc} ({where_}) carries {carries} \
         sensors only; the nine are --a0x --a0y --a0z --a1y --a1z --a2x --a2z --a3x --a3y\n\n\
         For more information, try '--help'.\n"
    ))
}

/// Unit of nap9's `--arms`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ArmsUnit {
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

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(a) => a,
        Err(e) => match sensor_hint(&e) {
            Some(text) => {
                eprint!("{text}");
                return ExitCode::from(2);
            }
            None => e.exit(),
        },
    };
    if stdin_conflict(args.specs()) {
        Args::command()
            .error(
                ErrorKind::ArgumentConflict,
                "`-` (stdin) can be given for one channel only (or for columns of one file: \
                 -:ax -:ay ...)",
            )
            .exit();
    }
    main_with("nap9", || run(args))
}
