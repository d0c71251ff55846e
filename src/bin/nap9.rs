//! nap9: nine raw accelerometer channels -> the package's six outputs (the
//! combination A1-17..A1-19 and Appendix A3, `nap_core::nine`), written as
//! the 7-column experimental file that naplab and napfld read. Reading,
//! units and the time base are `nap_io::channels`; this is glue.

use anyhow::{bail, Context, Result};
use clap::{Parser, ValueEnum};
use nap::cli::{main_with, parse_step, LinearUnits};
use nap_core::nine::{Nine, CHANNEL_NAMES};
use nap_core::Arms;
use nap_io::channels::{
    looks_seven_column, read_channel, read_seven_column, time_base, Channel, ChannelSpec, Quantity,
    TimeBase, DT_TOLERANCE,
};
use nap_io::experimental::ExperimentalWriter;
use nap_io::numbers::fmt_f64;
use nap_io::output::{display_name, read_input, Output};
use std::collections::HashMap;
use std::process::ExitCode;

/// Nine raw accelerometer channels -> the package's three angular and three
/// linear accelerations, as the 7-column experimental file
/// `t ax ay az wdotx wdoty wdotz` (in/s^2, rad/s^2) for naplab/napfld --input.
///
/// The channels are named by location and direction (Appendix A1): location 0
/// is the origin (a0x a0y a0z), 1 on the x axis at rho_1 (a1y a1z), 2 on y at
/// rho_2 (a2x a2z), 3 on z at rho_3 (a3x a3y). The outputs are
///   wdot_x = (a2z - a0z)/(2 rho_2) - (a3y - a0y)/(2 rho_3)
///   wdot_y = (a3x - a0x)/(2 rho_3) - (a1z - a0z)/(2 rho_1)
///   wdot_z = (a1y - a0y)/(2 rho_1) - (a2x - a0x)/(2 rho_2)
/// and a = (a0x, a0y, a0z): exact for ideal sensors whatever the angular
/// velocity. The errors of a real package are corrected afterwards by
/// napfld with its coefficients.
///
/// A channel is FILE or FILE:COLUMN. FILE is ASCII (numbers, one or more per
/// line; `#`/`*` comments) read in --linear-units, or a UDS-1992 file
/// (detected by its tag) converted from its YUNITS, giving the sample
/// interval DEL and first time NFP*DEL. FILE:ax, FILE:ay or FILE:az takes
/// that column of a 7-column experimental file (in/s^2), whose t column
/// then gives the times; several channels may share one such file (even
/// `-`, stdin). All nine channels are required and must agree in length
/// (or give --samples N) and in time base; ASCII channels take the time
/// base of the others, or start at 0 with --dt.
#[derive(Parser, Debug)]
#[command(
    version,
    after_help = "Example (from the repository root; testdata/nap9/README.md):\n  \
        nap9 --a0x testdata/nap9/a0x.txt --a0y testdata/nap9/a0y.txt --a0z testdata/nap9/a0z.txt \
        --a1y testdata/nap9/a1y.txt --a1z testdata/nap9/a1z.txt --a2x testdata/nap9/a2x.txt \
        --a2z testdata/nap9/a2z.txt --a3x testdata/nap9/a3x.txt --a3y testdata/nap9/a3y.txt \
        --arms 1.2,1.9,2.4 --dt 0.0001 -o nap9.dat\n  \
        creatmat testdata/nap9/package.dat -o package.coef\n  \
        napfld --coef package.coef --input nap9.dat --omega0 40,-30,50 -o corrected.csv"
)]
struct Args {
    /// Origin, x direction.
    #[arg(long, value_name = "FILE[:COL]", allow_hyphen_values = true)]
    a0x: String,
    /// Origin, y direction.
    #[arg(long, value_name = "FILE[:COL]", allow_hyphen_values = true)]
    a0y: String,
    /// Origin, z direction.
    #[arg(long, value_name = "FILE[:COL]", allow_hyphen_values = true)]
    a0z: String,
    /// On the x axis (rho_1), y direction.
    #[arg(long, value_name = "FILE[:COL]", allow_hyphen_values = true)]
    a1y: String,
    /// On the x axis (rho_1), z direction.
    #[arg(long, value_name = "FILE[:COL]", allow_hyphen_values = true)]
    a1z: String,
    /// On the y axis (rho_2), x direction.
    #[arg(long, value_name = "FILE[:COL]", allow_hyphen_values = true)]
    a2x: String,
    /// On the y axis (rho_2), z direction.
    #[arg(long, value_name = "FILE[:COL]", allow_hyphen_values = true)]
    a2z: String,
    /// On the z axis (rho_3), x direction.
    #[arg(long, value_name = "FILE[:COL]", allow_hyphen_values = true)]
    a3x: String,
    /// On the z axis (rho_3), y direction.
    #[arg(long, value_name = "FILE[:COL]", allow_hyphen_values = true)]
    a3y: String,
    /// Moment arms: one for all three locations, or rho_1,rho_2,rho_3.
    #[arg(long, value_name = "R|R1,R2,R3", value_parser = parse_arms)]
    arms: Arms,
    /// Unit of --arms.
    #[arg(long, value_enum, default_value_t = ArmsUnit::In)]
    arms_unit: ArmsUnit,
    /// Sample interval (s) of ASCII channels [default: that of the UDS or
    /// 7-column channels, which it must then match].
    #[arg(long, value_parser = parse_step)]
    dt: Option<f64>,
    /// Use the first N samples of every channel (needed when they differ in
    /// length).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    samples: Option<u64>,
    /// Unit of the ASCII channels (UDS channels: their YUNITS; 7-column
    /// files: in/s^2).
    #[arg(long, value_enum, default_value_t = LinearUnits::G)]
    linear_units: LinearUnits,
    /// Take UDS values as numbers in --linear-units, whatever their YUNITS.
    #[arg(long)]
    ignore_yunits: bool,
    /// Output 7-column file (default stdout; `-` is stdout).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
}

/// Tolerance, in sample intervals, within which two time columns (or a
/// time column and a UDS time base) count as the same instant: far below
/// any sample spacing, far above decimal rounding.
const TIME_SLACK: f64 = 1e-3;

/// Unit of --arms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ArmsUnit {
    /// Inches (the report's unit).
    In,
    /// Millimetres.
    Mm,
}

/// Parses `R` or `R1,R2,R3` (finite, > 0).
fn parse_arms(s: &str) -> Result<Arms, String> {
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

/// One channel as loaded: its values as the file holds them (a 7-column
/// column already in in/s^2) and, for a 7-column column, the times.
struct Loaded {
    channel: Channel,
    times: Option<Vec<f64>>,
}

/// Reads every channel, each file once (so that `-` can feed several
/// columns of one 7-column stream).
fn read_all(args: &Args) -> Result<Vec<Loaded>> {
    let mut files: HashMap<&str, Vec<u8>> = HashMap::new();
    let mut out = Vec::new();
    for (label, text) in labels().iter().zip(args.specs()) {
        let s = ChannelSpec::parse(text);
        let name = display_name(s.path, true);
        if !files.contains_key(s.path) {
            let bytes =
                read_input(s.path).with_context(|| format!("{label}: cannot read {name}"))?;
            files.insert(s.path, bytes);
        }
        let bytes = &files[s.path];
        out.push(match s.column {
            None => {
                if looks_seven_column(bytes) {
                    bail!(
                        "{label}: {name} looks like a 7-column file (t ax ay az wdotx wdoty \
                         wdotz): give {name}:ax, {name}:ay or {name}:az"
                    );
                }
                Loaded {
                    channel: read_channel(&bytes[..], &name).with_context(|| label.clone())?,
                    times: None,
                }
            }
            Some(i) => {
                let (channel, times) =
                    read_seven_column(bytes, &name, i).with_context(|| label.clone())?;
                Loaded {
                    channel,
                    times: Some(times),
                }
            }
        });
    }
    Ok(out)
}

/// `--a0x` ... `--a3y`.
fn labels() -> [String; 9] {
    CHANNEL_NAMES.map(|n| format!("--{n}"))
}

impl Args {
    fn specs(&self) -> [&str; 9] {
        [
            &self.a0x, &self.a0y, &self.a0z, &self.a1y, &self.a1z, &self.a2x, &self.a2z, &self.a3x,
            &self.a3y,
        ]
    }
}

/// Mean step of a time column (1 for a single sample, which has none).
fn step(times: &[f64]) -> f64 {
    match times {
        [first, .., last] => (last - first) / (times.len() - 1) as f64,
        _ => 1.0,
    }
}

/// The output times: the 7-column channels' t column when there is one
/// (every such column must be the same, and agree with the interval of
/// the other channels), else the time base of the ASCII and UDS channels.
fn times(args: &Args, read: &[Loaded], labels: &[String; 9]) -> Result<(TimeBase, Vec<f64>)> {
    let refs: Vec<(&str, &Channel)> = labels
        .iter()
        .zip(read)
        .map(|(l, r)| (l.as_str(), &r.channel))
        .collect();
    let tables: Vec<(&str, &Channel, &[f64])> = labels
        .iter()
        .zip(read)
        .filter_map(|(l, r)| Some((l.as_str(), &r.channel, r.times.as_deref()?)))
        .collect();
    let any_uds = read.iter().any(|r| r.channel.is_uds());
    let dt = match (args.dt, tables.first()) {
        (None, Some((_, _, t))) if !any_uds => Some(step(t)),
        (dt, _) => dt,
    };
    let tb = time_base(&refs, dt, args.samples.map(|n| n as usize), 1)?;
    let Some(&(label, c, first)) = tables.first() else {
        return Ok((tb, (0..tb.len).map(|k| tb.time(k)).collect()));
    };
    let first = &first[..tb.len];
    for &(other, o, t) in &tables[1..] {
        if let Some(k) = (0..tb.len).find(|&k| (t[k] - first[k]).abs() > TIME_SLACK * tb.dt) {
            bail!(
                "{other} and {label} have different time columns: {}: sample {k} at {} s, \
                 {}: at {} s",
                o.name,
                fmt_f64(t[k]),
                c.name,
                fmt_f64(first[k])
            );
        }
    }
    let s = step(first);
    if first.len() > 1 && (s - tb.dt).abs() > DT_TOLERANCE * tb.dt {
        let source = if any_uds {
            "the UDS channels' DEL"
        } else {
            "--dt"
        };
        bail!(
            "{label}: {}: the time column steps {} s, but {source} is {} s",
            c.name,
            fmt_f64(s),
            fmt_f64(tb.dt)
        );
    }
    if any_uds && (first[0] - tb.time(0)).abs() > TIME_SLACK * tb.dt {
        bail!(
            "{label}: {}: the time column starts at {} s, the UDS channels at {} s",
            c.name,
            fmt_f64(first[0]),
            fmt_f64(tb.time(0))
        );
    }
    Ok((tb, first.to_vec()))
}

/// The provenance comment at the top of the output.
fn provenance(args: &Args, arms: &Arms, read: &[Loaded], times: &[f64]) -> String {
    let a = arms.0.map(fmt_f64);
    let mut s = format!(
        "nap9 {}: {} samples from t = {} s; arms rho_1 {} rho_2 {} rho_3 {} in\n\
         t s, ax ay az in/s^2 (origin sensors, Appendix A3), \
         wdotx wdoty wdotz rad/s^2 (A1-17..A1-19)",
        env!("CARGO_PKG_VERSION"),
        times.len(),
        times.first().map_or("-".into(), |t| fmt_f64(*t)),
        a[0],
        a[1],
        a[2],
    );
    for (n, r) in CHANNEL_NAMES.iter().zip(read) {
        let c = &r.channel;
        let unit = match (&c.units, r.times.is_some()) {
            (_, true) => "7-column, in/s^2".to_string(),
            (Some(u), _) if args.ignore_yunits => format!("UDS, YUNITS {u} ignored"),
            (Some(u), _) => format!("UDS, YUNITS {u}"),
            (None, _) => format!("ASCII, {}", args.linear_units.unit().name),
        };
        s.push_str(&format!("\n{n}: {} ({unit})", c.name));
    }
    s
}

fn run(args: Args) -> Result<()> {
    let arms = match args.arms_unit {
        ArmsUnit::In => args.arms,
        ArmsUnit::Mm => Arms(args.arms.0.map(|r| r / nap_core::constants::MM_PER_IN)),
    };
    let nine = Nine::new(arms)?;
    let labels = labels();
    let read = read_all(&args)?;
    let (tb, times) = times(&args, &read, &labels)?;
    let mut values: Vec<Vec<f64>> = Vec::with_capacity(9);
    for (label, r) in labels.iter().zip(&read) {
        let mut v = match r.times {
            Some(_) => r.channel.values.clone(),
            None => r.channel.values_in(
                label,
                Quantity::Linear,
                args.linear_units.unit(),
                args.ignore_yunits,
                1.0,
            )?,
        };
        v.truncate(tb.len);
        values.push(v);
    }
    let outputs = nine.combine_records(std::array::from_fn(|i| values[i].as_slice()))?;

    let out_name = display_name(args.output.as_deref().unwrap_or("-"), false);
    let out = Output::create(args.output.as_deref())
        .with_context(|| format!("cannot create {out_name}"))?;
    let mut w = ExperimentalWriter::new(out);
    w.comment(&provenance(&args, &arms, &read, &times))?;
    for (t, x) in times.iter().zip(&outputs) {
        w.write(*t, x)?;
    }
    w.finish()?
        .commit()
        .with_context(|| format!("cannot write {out_name}"))
}

fn main() -> ExitCode {
    main_with("nap9", || run(Args::parse()))
}
