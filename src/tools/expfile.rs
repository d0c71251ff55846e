//! expfile: separate channel files -> the 7-column experimental input (the
//! report's EXPERFILE, Appendix J). Reading, units and the time base are
//! `nap_io::channels`; this is glue.

use crate::cli::{
    channel_error, main_with, parse_finite, parse_step, spec_inputs, stdin_conflict, ChannelFlags,
    LinearUnits, ProcessFlags,
};
use anyhow::Result;
use clap::{CommandFactory, Parser};
use nap_core::Vec6;
use nap_io::channels::{
    open_specs, time_base_of, Block, Lockstep, Member, Quantity, Source, TimeBase, Unit, CHUNK,
};
use nap_io::experimental::ExperimentalWriter;
use nap_io::numbers::fmt_f64;
use nap_io::output::{create_output, RunFiles};
use std::process::ExitCode;

/// Separate channels -> the 7-column experimental input
/// `t ax ay az wdotx wdoty wdotz` (in/s^2, rad/s^2) that naplab --input and
/// napfld --input read (the report's EXPERFILE, Appendix J).
///
/// A channel (docs/FORMATS.md, "Channel specs") is FILE: ASCII (one or more
/// numbers per line, blank- or comma-separated, as UDS2ASCII wrote six a line;
/// `#`/`*` comments and blank lines skipped), an NHTSA UDS-1992 file or an
/// ISO-MME channel file (`Channel/TEST.001`), told apart by their first
/// bytes; TEST:CODE, the channel of ISO code CODE of an ISO-MME test (its
/// folder, .mme, .chn or .zip); FILE:NAME or FILE:#K, a column of a CSV
/// file with a header row, or of a 7-column file; `-` is stdin. A channel
/// not given is zero. Sample i is at t = i * dt from 0 for ASCII channels;
/// UDS and ISO-MME channels give dt (DEL, `Sampling interval`) and the time
/// of their first sample (NFP * DEL, `Time of first sample`), and must agree
/// on both; ASCII channels given with them are taken to share their time
/// base; a CSV time column or a 7-column t gives each sample's time.
/// --every N keeps samples 0, N, 2N, ... (a last partial group included),
/// so the time step becomes N * dt. Channels of different lengths are an
/// error unless --samples N uses the first N of each.
///
/// Units: linear channels are written in in/s^2; an ASCII or CSV linear
/// channel is read in --linear-units (default g, x 386.089 as EXPERFILE's
/// GC). A UDS channel is converted from its YUNITS (G'S, IN/SEC**2,
/// FT/SEC**2, M/SEC**2, CM/SEC**2, MM/SEC**2, RADIANS/SEC**2, DEG/SEC**2),
/// an ISO-MME channel from its Unit (g, m/s**2, m/(s*s), rad/s**2, deg/s**2,
/// ...), so --linear-units does not apply to them; an unknown unit, or a
/// linear unit on an angular channel, is an error unless --ignore-yunits.
/// Angular channels are in rad/s^2, multiplied by --angular-scale: the
/// report used 1000 in Section 5.4 (as EXPERFILE's fixed `*1000.`) to turn
/// linear head data into large angular inputs. A NOVALUE sample of an
/// ISO-MME channel is an error unless --fill says how to fill it.
///
/// Memory: the channels are streamed (flat in their length); stdin is held
/// (8 bytes a sample), and --cfc holds every channel (about 16 bytes a
/// sample per channel while it is filtered).
#[derive(Parser, Debug)]
#[command(
    version,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExamples (from the repository root):\n  \
        expfile --dt 0.001 --qdotx testdata/channels/qdotx-g.txt \
        --gdoty testdata/channels/gdoty-rad.txt -o exp.dat\n  \
        naplab --errors testdata/erterm/ERTERM012.DAT --input exp.dat -o lab.csv\n  \
        expfile --qdotx testdata/uds/nap_IEEE.uds | head -3\n  \
        expfile --gdotx testdata/uds/nap_IEEE.uds --ignore-yunits --angular-scale 1000 --every 8 \
        -o noisy.dat\n  \
        expfile --qdotx testdata/series/T01/T01.mme:11HEADCG00H3ACX0 --zero -0.02,-0.002 \
        --cfc 1000 | head -4"
)]
struct Args {
    /// Sample interval of the channels (s) [default: the UDS channels' DEL;
    /// required for ASCII channels].
    #[arg(long, value_parser = parse_step)]
    dt: Option<f64>,
    /// Keep every Nth sample (the output time step is N * dt).
    #[arg(long, value_name = "N", default_value_t = 1,
          value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
    /// Use the first N samples of every channel (needed when they differ
    /// in length; gives the length of an all-zero record).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    samples: Option<u64>,
    /// Linear acceleration along x (ASCII and CSV in --linear-units; UDS,
    /// ISO-MME in their unit); `-` is stdin.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    qdotx: Option<String>,
    /// Linear acceleration along y.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    qdoty: Option<String>,
    /// Linear acceleration along z.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    qdotz: Option<String>,
    /// Angular acceleration about x (ASCII and CSV in rad/s^2; UDS, ISO-MME
    /// in their unit).
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    gdotx: Option<String>,
    /// Angular acceleration about y.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    gdoty: Option<String>,
    /// Angular acceleration about z.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    gdotz: Option<String>,
    /// Unit of the ASCII and CSV linear channels (not of UDS or ISO-MME
    /// channels: their YUNITS or Unit says).
    #[arg(long, value_enum, ignore_case = true, default_value_t = LinearUnits::G)]
    linear_units: LinearUnits,
    /// Factor on the angular channels, after any unit conversion.
    #[arg(long, value_name = "K", default_value_t = 1.0, value_parser = parse_finite,
          allow_hyphen_values = true)]
    angular_scale: f64,
    /// Take UDS and ISO-MME values as numbers, whatever their YUNITS or
    /// Unit: linear in --linear-units, angular in rad/s^2 (Section 5.4's
    /// G's as angular).
    #[arg(long)]
    ignore_yunits: bool,
    #[command(flatten)]
    channels: ChannelFlags,
    #[command(flatten)]
    process: ProcessFlags,
    /// Output file (default stdout; `-` is stdout).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
}

/// The six channel flags in the crate's six-vector order (angular first).
const ROLES: [(&str, Quantity); 6] = [
    ("--gdotx", Quantity::Angular),
    ("--gdoty", Quantity::Angular),
    ("--gdotz", Quantity::Angular),
    ("--qdotx", Quantity::Linear),
    ("--qdoty", Quantity::Linear),
    ("--qdotz", Quantity::Linear),
];

impl Args {
    fn paths(&self) -> [&Option<String>; 6] {
        [
            &self.gdotx,
            &self.gdoty,
            &self.gdotz,
            &self.qdotx,
            &self.qdoty,
            &self.qdotz,
        ]
    }
}

/// The provenance comment at the top of the output.
fn provenance(args: &Args, members: &[Member], tb: &TimeBase) -> String {
    let mut s = format!(
        "nap expfile {}: {} samples, t from {} s every {} s (every {} of dt {} s)\n\
         t s, ax ay az in/s^2, wdotx wdoty wdotz rad/s^2 (angular x {})",
        env!("CARGO_PKG_VERSION"),
        tb.count(),
        fmt_f64(tb.first_time()),
        fmt_f64(tb.step()),
        tb.every,
        fmt_f64(tb.dt),
        fmt_f64(args.angular_scale),
    );
    let processing = args.process.describe();
    if !processing.is_empty() {
        s.push_str(&format!("\neach channel: {processing}"));
    }
    for m in members {
        let ascii = match m.unit.quantity {
            Quantity::Linear => args.linear_units.unit().name,
            _ => "rad/s^2",
        };
        // ASCII channels say only `ASCII`, as EXPERFILE's did; a CSV
        // column names the unit it was read in.
        let csv = matches!(m.reader.source(), Source::Delimited { .. });
        let source = m
            .reader
            .source()
            .describe(args.ignore_yunits, csv.then_some(ascii));
        s.push_str(&format!(
            "\n{}: {} ({source})",
            &m.label[2..],
            m.reader.name()
        ));
    }
    s
}

fn run(args: Args) -> Result<()> {
    RunFiles::new()
        .inputs(spec_inputs(
            args.paths().into_iter().flatten().map(String::as_str),
        ))
        .output(args.output.as_deref())
        .check()?;
    let samples = args.samples.map(|n| n as usize);
    let given: Vec<(usize, &str, &str)> = ROLES
        .iter()
        .zip(args.paths())
        .enumerate()
        .filter_map(|(i, ((label, _), p))| p.as_deref().map(|p| (i, *label, p)))
        .collect();
    let specs: Vec<(&str, &str)> = given.iter().map(|&(_, l, p)| (l, p)).collect();
    let readers = open_specs(&specs, &args.channels.options(samples)).map_err(channel_error)?;
    let summaries: Vec<(&str, _)> = specs
        .iter()
        .map(|s| s.0)
        .zip(readers.iter().map(|r| r.summary()))
        .collect();
    let tb =
        time_base_of(&summaries, args.dt, samples, args.every as usize).map_err(channel_error)?;
    let members = readers
        .into_iter()
        .zip(&given)
        .map(|(r, &(i, label, _))| {
            let quantity = ROLES[i].1;
            let (ascii_unit, scale) = match quantity {
                Quantity::Linear => (args.linear_units.unit(), 1.0),
                _ => (Unit::RAD_S2, args.angular_scale),
            };
            Member::new(label, r, quantity, ascii_unit, args.ignore_yunits, scale)
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(channel_error)?;
    let head = provenance(&args, &members, &tb);
    let mut stream =
        Lockstep::new(members, tb, args.process.processing()).map_err(channel_error)?;

    let mut w = ExperimentalWriter::new(create_output(args.output.as_deref())?);
    w.comment(&head)?;
    let mut block = Block::default();
    let mut x = Vec6::zeros();
    while stream
        .next_block(&mut block, CHUNK)
        .map_err(channel_error)?
    {
        for (k, t) in block.times.iter().enumerate() {
            x.fill(0.0);
            for (&(i, _, _), v) in given.iter().zip(&block.values) {
                x[i] = v[k];
            }
            w.write(*t, &x)?;
        }
    }
    Ok(w.finish()?.commit()?)
}

/// Stdin can feed one whole channel only (or columns of one file); two
/// would read it twice.
fn check_stdin(args: &Args) {
    if stdin_conflict(args.paths().iter().filter_map(|p| p.as_deref())) {
        Args::command()
            .error(
                clap::error::ErrorKind::ArgumentConflict,
                "`-` (stdin) can be given for one channel only (or for columns of one file: \
                 -:ax -:ay ...)",
            )
            .exit();
    }
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    let args = Args::parse();
    check_stdin(&args);
    main_with("expfile", || run(args))
}
