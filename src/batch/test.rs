//! One test: its description in, its corrected traces and summary row out.
//!
//! [`process`] computes everything in memory ([`Corrected`]: the trace's
//! rows as napfld writes them, after the outputs' CFCs, and the summary
//! row); [`write_outputs`] writes the csv trace and the ISO-MME test the
//! description asks for; [`run_test`] is both.

use anyhow::{anyhow, bail, Context, Result};
use nap_core::criteria::{at_point, summarize, Frame, Summary, SummaryOptions};
use nap_core::decimal::{tidy_step, UniformTimes};
use nap_core::filter::{check_uniform, zero_offset, CfcFilter, EndTreatment, WINDOW_SLACK};
use nap_core::nine::{Nine, CHANNEL_NAMES};
use nap_core::{
    field_run, Arms, Coefficients, SampleStream, SystemMatrices, TimeGrid, TraceSample, Vec6,
};
use nap_io::channels::{read_channel_path, read_ref, time_base, Channel, ReadOptions, Timing};
use nap_io::description::{Calibration, ChannelRef, OutputCfc, Processing, TestDescription};
use nap_io::isomme::{
    check_target, mme_for_output, write_test, CodeMap, Header, IsoTest, IsoUnit, OutChannel,
    OutTest, OUTPUT_NAMES,
};
use nap_io::numbers::fmt_f64;
use nap_io::output::create_output;
use nap_io::trace::{file_values, ReportHeader, TraceFormat, TraceWriter};
use nap_io::{read_coefficients, read_error_terms_path, Quantity, Unit};
use std::collections::BTreeMap;
use std::convert::Infallible;
use std::io::BufReader;
use std::path::{Path, PathBuf};

/// A test's results, in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Corrected {
    /// The test's name (the summary's `record`).
    pub name: String,
    /// The corrected trace, one row per sample: the 16 values of a trace
    /// file in file order and file units (`nap_io::trace::TRACE_NAMES`,
    /// linear in g), package axes, after the outputs' CFCs.
    pub rows: Vec<[f64; 16]>,
    /// The summary row (napinj's columns).
    pub summary: Summary,
    /// The input ISO-MME test's `.mme` lines and `Instrumentation
    /// standard`, when the channels came from one (copied to the output
    /// test).
    pub input_mme: Option<Header>,
    /// The input ISO-MME test's `Instrumentation standard`, if any.
    pub instrumentation: Option<String>,
    /// The sample interval of the trace (s).
    pub dt: f64,
}

/// The first and last trace column of each output group, and its CFC.
fn output_groups(d: &TestDescription) -> [(std::ops::Range<usize>, Option<u32>); 3] {
    let c = &d.outputs.cfc;
    [
        (1..4, c.angular_velocity),
        (4..7, c.linear),
        (7..10, c.angular_acceleration),
    ]
}

/// The nine raw channels in in/s^2, zeroed and filtered as the description
/// says, and their times.
struct Record {
    times: Vec<f64>,
    /// The sample interval the channels state (s).
    dt: f64,
    channels: [Vec<f64>; 9],
    mme: Option<Header>,
    instrumentation: Option<String>,
    /// Whether an ISO-MME test was read (its `.mme` is then `mme`).
    iso: bool,
}

/// Zero offset, then CFC, of one raw channel sampled at `times`, in its
/// file's unit (as napcfc does to the file: `--zero` first, then the
/// filter forward and backward with odd-reflection ends).
fn condition(
    label: &str,
    name: &str,
    times: &[f64],
    v: &mut Vec<f64>,
    p: &Processing,
) -> Result<()> {
    if p.zero.is_none() && p.cfc.is_none() {
        return Ok(());
    }
    let at = || format!("channel {label} ({name})");
    let dt = check_uniform(times).with_context(at)?;
    if let Some([t0, t1]) = p.zero {
        let (first, last) = (times[0], times[times.len() - 1]);
        let slack = WINDOW_SLACK * dt;
        let window = format!(
            "the zero-offset window {} .. {} s",
            fmt_f64(t0),
            fmt_f64(t1)
        );
        if t0 < first - slack {
            bail!(
                "{}: {window} starts before the record's first sample, at {} s",
                at(),
                fmt_f64(first)
            );
        }
        if t1 > last + slack {
            bail!(
                "{}: {window} ends after the record's last sample, at {} s",
                at(),
                fmt_f64(last)
            );
        }
        zero_offset(times, v, t0, t1).with_context(at)?;
    }
    if let Some(cfc) = p.cfc {
        let f = CfcFilter::new(f64::from(cfc), dt, p.standard)
            .with_context(at)?
            .with_ends(EndTreatment::default());
        *v = f.apply(v).with_context(at)?;
    }
    Ok(())
}

/// The times `base` gives `n` samples.
fn times_of(base: &UniformTimes, n: usize) -> Vec<f64> {
    (0..n).map(|i| base.at(i as i64)).collect()
}

/// Channels that are files (ASCII, UDS-1992, 7-column columns): read and
/// lined up as nap9 does ([`line_up`]).
fn read_files(d: &TestDescription, paths: &[&Path]) -> Result<Record> {
    let mut read: Vec<Channel> = Vec::with_capacity(9);
    for p in paths {
        let s = p
            .to_str()
            .with_context(|| format!("{}: not UTF-8", p.display()))?;
        read.push(read_channel_path(s)?);
    }
    line_up(d, read)
}

/// Channels of more than one kind (channel files beside ISO-MME codes or
/// CSV columns): each read as nap9 reads its spec
/// (`nap_io::channels::read_ref`), then lined up as [`read_files`] does;
/// the first ISO-MME test named gives the output test its `.mme`.
fn read_mixed(d: &TestDescription) -> Result<Record> {
    let (opts, _) = ReadOptions::from_description(&d.channels);
    let mut read: Vec<Channel> = Vec::with_capacity(9);
    for (label, r) in CHANNEL_NAMES.iter().zip(&d.channels.refs) {
        read.push(read_ref(r, &opts).with_context(|| format!("{}: channel {label}", d.file))?);
    }
    let mut rec = line_up(d, read)?;
    let first_test = d.channels.refs.iter().find_map(|r| match r {
        ChannelRef::IsoMme { test, .. } => Some(test),
        _ => None,
    });
    if let Some(test) = first_test {
        let t = IsoTest::open(test)?;
        rec.mme = t.mme().cloned();
        rec.instrumentation = t.chn().value("Instrumentation standard").map(String::from);
        rec.iso = true;
    }
    Ok(rec)
}

/// Nine channels read whole, lined up on one time base as nap9 does
/// (`nap_io::channels::time_base`), each conditioned over its own whole
/// record first, as napcfc would filter its file, then converted to in/s^2
/// (a channel without a unit, ASCII or a CSV column, by `channels.unit`).
fn line_up(d: &TestDescription, read: Vec<Channel>) -> Result<Record> {
    let ch = &d.channels;
    let roles: Vec<(&str, &Channel)> = CHANNEL_NAMES.iter().copied().zip(&read).collect();
    let samples = ch.samples.map(|n| n as usize);
    let tb = time_base(&roles, ch.dt, samples, 1)?;
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(9);
    for (label, c) in &roles {
        let n = c.values.len();
        let own = match &c.timing {
            // From 0 at `dt`, as napcfc --dt times the file; without `dt`,
            // at the times the other channels state (time_base has
            // refused a record where none does).
            Timing::Unstated => match ch.dt {
                Some(dt) => times_of(&UniformTimes::new(0.0, dt), n),
                None => (0..n).map(|i| tb.index_time(i)).collect(),
            },
            Timing::Uniform(base) => times_of(base, n),
            Timing::Column(t) => t.clone(),
        };
        let mut raw = c.values.clone();
        condition(label, &c.name, &own, &mut raw, &d.processing)?;
        let conditioned = Channel {
            values: raw,
            ..(*c).clone()
        };
        let mut v = match (&conditioned.source, ch.unit) {
            (s, Some(unit)) if s.is_unitless() => conditioned
                .values
                .iter()
                .map(|&x| unit.to_toolchain(x))
                .collect(),
            (s, None) if s.is_unitless() => bail!(
                "{}: {} carries no unit; give `unit` in [channels]",
                d.file,
                c.name
            ),
            _ => conditioned.values_in(label, Quantity::Linear, Unit::IN_S2, false, 1.0)?,
        };
        v.truncate(tb.len);
        out.push(v);
    }
    let channels: [Vec<f64>; 9] = out
        .try_into()
        .map_err(|_| anyhow!("{}: not nine channels", d.file))?;
    Ok(Record {
        dt: tb.dt,
        times: tb.times(),
        channels,
        mme: None,
        instrumentation: None,
        iso: false,
    })
}

/// Channels of ISO-MME tests (each test opened once) and CSV columns: each
/// states its own uniform time base; all nine must share it.
fn read_uniform(d: &TestDescription) -> Result<Record> {
    let ch = &d.channels;
    let mut tests: BTreeMap<PathBuf, IsoTest> = BTreeMap::new();
    let mut mme = None;
    let mut instrumentation = None;
    let mut iso = false;
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(9);
    let mut base: Option<(f64, f64, usize, String)> = None;
    for (label, r) in CHANNEL_NAMES.iter().zip(&ch.refs) {
        // (name, raw values, first, interval, conversion to the toolchain)
        let (name, mut raw, first, dt, unit): (String, Vec<f64>, f64, f64, Option<IsoUnit>) =
            match r {
                ChannelRef::IsoMme { test, code } => {
                    if !tests.contains_key(test) {
                        tests.insert(test.clone(), IsoTest::open(test)?);
                    }
                    let t = tests
                        .get_mut(test)
                        .ok_or_else(|| anyhow!("{}: not opened", test.display()))?;
                    if !iso {
                        iso = true;
                        mme = t.mme().cloned();
                        instrumentation =
                            t.chn().value("Instrumentation standard").map(String::from);
                    }
                    let c = t.read_channel(code)?;
                    if c.quantity() != nap_io::isomme::Quantity::Linear {
                        bail!(
                            "{}: channel {label} ({}) is not a linear acceleration",
                            d.file,
                            c.name()
                        );
                    }
                    let (first, dt) = c.uniform()?;
                    (
                        c.name().to_string(),
                        c.values_raw(ch.fill)?,
                        first,
                        dt,
                        Some(c.file.unit),
                    )
                }
                ChannelRef::Column { file, column } => {
                    let c = nap_io::delimited::read_column_path(file, column, &ch.delimited)?;
                    let (first, dt) = match (c.uniform()?, ch.dt) {
                        (Some(b), _) => b,
                        (None, Some(dt)) => (0.0, dt),
                        (None, None) => bail!("{}: no time column; give `dt`", c.name),
                    };
                    (
                        format!("{}:{}", c.name, c.header),
                        c.values,
                        first,
                        dt,
                        None,
                    )
                }
                // `read_record` sends a record with channel files to
                // `read_files` or `read_mixed`.
                ChannelRef::File(p) => bail!(
                    "{}: channel {label}: {} is a channel file, read with the others by \
                     read_mixed",
                    d.file,
                    p.display()
                ),
            };
        let mut n = raw.len();
        if let Some(k) = ch.samples {
            n = n.min(k as usize);
        }
        match &base {
            None => base = Some((first, dt, n, name.clone())),
            Some((f0, d0, n0, other)) => {
                if (*f0, *d0) != (first, dt) {
                    bail!(
                        "{}: channel {label} ({name}) starts at {} s every {} s, {other} at {} s \
                         every {} s",
                        d.file,
                        fmt_f64(first),
                        fmt_f64(dt),
                        fmt_f64(*f0),
                        fmt_f64(*d0)
                    );
                }
                if *n0 != n {
                    bail!(
                        "{}: channel {label} ({name}) has {n} samples, {other} {n0}; give \
                         `samples`",
                        d.file
                    );
                }
            }
        }
        let own = times_of(&UniformTimes::new(first, dt), raw.len());
        condition(label, &name, &own, &mut raw, &d.processing)?;
        raw.truncate(n);
        if let Some(u) = unit {
            for x in &mut raw {
                *x = u.to_toolchain(*x);
            }
        }
        out.push(raw);
    }
    let (first, dt, n, _) = base.ok_or_else(|| anyhow!("{}: no channel", d.file))?;
    let channels: [Vec<f64>; 9] = out
        .try_into()
        .map_err(|_| anyhow!("{}: not nine channels", d.file))?;
    Ok(Record {
        dt,
        times: times_of(&UniformTimes::new(first, dt), n),
        channels,
        mme,
        instrumentation,
        iso,
    })
}

fn read_record(d: &TestDescription) -> Result<Record> {
    let files: Vec<&Path> = d
        .channels
        .refs
        .iter()
        .filter_map(|r| match r {
            ChannelRef::File(p) => Some(p.as_path()),
            _ => None,
        })
        .collect();
    match files.len() {
        0 => read_uniform(d),
        9 => read_files(d, &files),
        _ => read_mixed(d),
    }
}

/// The system matrices of the description's package (creatmat's, or the
/// coefficient file's), zeroed at omega0 when the channels were zeroed.
fn system(d: &TestDescription) -> Result<SystemMatrices> {
    let sys = match &d.package.calibration {
        Calibration::ErrorTerms { path, model } => {
            let s = path
                .to_str()
                .with_context(|| format!("{}: not UTF-8", path.display()))?;
            let terms = read_error_terms_path(s)?;
            SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&terms, *model))
        }
        Calibration::Coefficients(path) => {
            let name = path.display().to_string();
            let f = std::fs::File::open(path).with_context(|| format!("cannot open {name}"))?;
            read_coefficients(BufReader::new(f), &name)?
        }
    };
    // Zeroing took off what the package read at rest: [BI] + [B] p(omega0)
    // (docs/FORMATS.md, step 5); correcting with [BI] would take the
    // biases off twice.
    Ok(match d.processing.zero {
        Some(_) => sys.zeroed(&d.processing.omega0),
        None => sys,
    })
}

/// Runs the test in memory: channels, zero offset, CFC, combination,
/// correction, the point, the outputs' CFCs, the summary row.
pub fn process(d: &TestDescription) -> Result<Corrected> {
    let rec = read_record(d)?;
    let nine = Nine::new(d.package.arms)?;
    let m = nine.combine_records(&std::array::from_fn::<_, 9, _>(|k| {
        rec.channels[k].as_slice()
    }))?;
    let fm = system(d)?
        .field()
        .with_context(|| format!("{}: the coefficients cannot correct anything", d.file))?;
    let samples = rec
        .times
        .iter()
        .copied()
        .zip(m)
        .map(Ok::<(f64, Vec6), Infallible>);
    let mut stream = SampleStream::new(samples, d.processing.interp);
    let first = stream
        .first_time()
        .map_err(|e| anyhow!("{}: {e}", d.file))?;
    if rec.times.len() < 2 {
        bail!("{}: one sample only", d.file);
    }
    // The grid of napfld --dt DT: from the first sample, every interval the
    // channels state, to the record's end. (napfld without --dt infers the
    // interval from the first two stamps, the same for a record that starts
    // at 0 s; -0.0199 - -0.02 is not 0.0001 in binary.)
    let grid = TimeGrid::open(first, tidy_step(rec.dt))?;
    let run = field_run(fm, stream, grid, d.processing.method, d.processing.omega0);
    let mut rows: Vec<[f64; 16]> = Vec::with_capacity(rec.times.len());
    for s in run {
        let s: TraceSample = s.map_err(|e| anyhow!("{}: {e}", d.file))?;
        let s = match &d.point {
            Some(p) => at_point(&s, p),
            None => s,
        };
        rows.push(file_values(&s));
    }
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    for (cols, cfc) in output_groups(d) {
        let Some(cfc) = cfc else { continue };
        let dt = check_uniform(&times).with_context(|| format!("{}: the output", d.file))?;
        let f = CfcFilter::new(f64::from(cfc), dt, d.processing.standard)
            .with_context(|| format!("{}: the outputs' CFC {cfc}", d.file))?
            .with_ends(EndTreatment::default());
        for j in cols {
            let col: Vec<f64> = rows.iter().map(|r| r[j]).collect();
            for (r, v) in rows.iter_mut().zip(f.apply(&col)?) {
                r[j] = v;
            }
        }
    }
    let vec3 = |r: &[f64; 16], j: usize| nap_core::Vec3::new(r[j], r[j + 1], r[j + 2]);
    let options = SummaryOptions {
        frame: Frame::from_matrix(d.package.frame.matrix)?,
        bric_set: d.bric_set,
    };
    let summary = summarize(
        &d.name,
        &times,
        &rows.iter().map(|r| vec3(r, 4)).collect::<Vec<_>>(),
        &rows.iter().map(|r| vec3(r, 7)).collect::<Vec<_>>(),
        &rows.iter().map(|r| vec3(r, 1)).collect::<Vec<_>>(),
        &options,
    )
    .with_context(|| format!("{}: the criteria", d.file))?;
    Ok(Corrected {
        name: d.name.clone(),
        rows,
        summary,
        input_mme: if rec.iso { rec.mme } else { None },
        instrumentation: rec.instrumentation,
        dt: tidy_step(rec.dt),
    })
}

/// Creates the folder an output goes in (a batch's `out/` need not exist).
fn make_parent(path: &Path) -> Result<()> {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => std::fs::create_dir_all(p)
            .with_context(|| format!("cannot create the folder {}", p.display())),
        _ => Ok(()),
    }
}

/// Writes the trace as napfld's csv layout (atomically: a temporary file
/// renamed into place, removed on a signal).
pub fn write_trace_csv(path: &Path, rows: &[[f64; 16]]) -> Result<()> {
    make_parent(path)?;
    let s = path
        .to_str()
        .with_context(|| format!("{}: not UTF-8", path.display()))?;
    let header = ReportHeader::new(0.0, 0.0, 0.0, Arms::equal(0.0));
    create_output(Some(s))?.write_and_commit(|w| {
        let mut tw = TraceWriter::new(w, TraceFormat::Csv, &header)?;
        for r in rows {
            tw.write_values(r)?;
        }
        tw.finish().map(|_| ())
    })?;
    Ok(())
}

/// The output test's `.mme`: the input's lines (or nap's three), the
/// description's `comment` (a `Comments` line for each of its lines,
/// control characters as blanks), then nap's provenance.
fn output_mme(d: &TestDescription, c: &Corrected) -> Header {
    let mut mme = c.input_mme.clone();
    if let Some(text) = &d.comment {
        for line in text.lines().filter(|l| !l.trim().is_empty()) {
            let clean: String = line
                .chars()
                .map(|ch| if ch.is_control() { ' ' } else { ch })
                .collect();
            mme = Some(mme_for_output(mme.as_ref(), &d.name, clean.trim()));
        }
    }
    mme_for_output(mme.as_ref(), &d.name, &provenance(d))
}

/// What the output `.mme`'s added `Comments` line says.
fn provenance(d: &TestDescription) -> String {
    // Paths as the description gives them, not where this run stood.
    let rel = |p: &Path| {
        p.strip_prefix(&d.base_dir)
            .unwrap_or(p)
            .display()
            .to_string()
    };
    let cal = match &d.package.calibration {
        Calibration::ErrorTerms { path, model } => format!(
            "error terms {} (model {})",
            rel(path),
            format!("{model:?}").to_lowercase()
        ),
        Calibration::Coefficients(p) => format!("coefficients {}", rel(p)),
    };
    let mut s = format!(
        "nap naprun {}: corrected with the {cal}",
        env!("CARGO_PKG_VERSION")
    );
    if let Some([t0, t1]) = d.processing.zero {
        s.push_str(&format!(
            "; zeroed over {} .. {} s",
            fmt_f64(t0),
            fmt_f64(t1)
        ));
    }
    if let Some(c) = d.processing.cfc {
        s.push_str(&format!("; raw channels CFC {c}"));
    }
    if let Some(p) = &d.point {
        s.push_str(&format!(
            "; linear acceleration at ({}, {}, {}) in, package axes",
            fmt_f64(p.x),
            fmt_f64(p.y),
            fmt_f64(p.z)
        ));
    }
    s.push_str(&format!(
        "; SAE J211 head axes (frame {})",
        d.package.frame.text
    ));
    s
}

/// The nine outputs of a trace (`rows` in trace file order and units) as
/// ISO-MME channels, `rx ry rz wdotx wdoty wdotz wx wy wz`, in SAE J211
/// head axes: `frame` (head = R package) applied to each vector, each
/// channel's code from `codes` with the letter of its group's CFC.
pub fn output_channels(
    rows: &[[f64; 16]],
    first: f64,
    interval: f64,
    codes: &CodeMap,
    cfc: &OutputCfc,
    frame: [[f64; 3]; 3],
) -> Result<Vec<OutChannel>> {
    let identity = Frame::from_matrix(frame)?.is_identity();
    let mut out = Vec::with_capacity(9);
    // (trace column of x, unit, what)
    let groups = [
        (4, IsoUnit::G, "linear acceleration"),
        (7, IsoUnit::RAD_S2, "angular acceleration"),
        (1, IsoUnit::RAD_S, "angular velocity"),
    ];
    for (g, (col, unit, what)) in groups.iter().enumerate() {
        for axis in 0..3 {
            let name = OUTPUT_NAMES[3 * g + axis];
            let class = cfc.of(name);
            let code = codes.output_code(name, class)?;
            // The identity is not applied: x + 0 y + 0 z is x, but -0.0
            // would print as -0.
            let values = rows
                .iter()
                .map(|row| {
                    if identity {
                        row[col + axis]
                    } else {
                        (0..3).map(|k| frame[axis][k] * row[col + k]).sum()
                    }
                })
                .collect();
            out.push(OutChannel {
                code,
                name: format!("Head {what} {} (nap, corrected)", ["X", "Y", "Z"][axis]),
                unit: *unit,
                first,
                interval,
                values,
                cfc: class,
                extra: Vec::new(),
            });
        }
    }
    Ok(out)
}

/// The nine outputs of a test as ISO-MME channels ([`output_channels`]
/// with the description's codes, CFCs and frame).
pub fn iso_channels(d: &TestDescription, c: &Corrected) -> Result<Vec<OutChannel>> {
    let first = c.rows.first().map_or(0.0, |r| r[0]);
    output_channels(
        &c.rows,
        first,
        c.dt,
        &d.outputs.codes,
        &d.outputs.cfc,
        d.package.frame.matrix,
    )
}

/// Writes the outputs the description asks for.
pub fn write_outputs(d: &TestDescription, c: &Corrected) -> Result<()> {
    // What either writer would refuse is found before either writes, so
    // that a refused test leaves no output (the csv writer refuses a value
    // that is not finite; a test without a csv keeps its trace unchecked).
    let bad_row = || {
        c.rows
            .iter()
            .enumerate()
            .find_map(|(i, r)| r.iter().position(|v| !v.is_finite()).map(|j| (i, j)))
    };
    if let Some((i, j)) = d.outputs.csv.as_ref().and_then(|_| bad_row()) {
        bail!(
            "{}: the corrected trace's {} at sample {i} (t = {} s) is {}: not written",
            d.file,
            nap_io::trace::TRACE_NAMES[j],
            fmt_f64(c.rows[i][0]),
            c.rows[i][j]
        );
    }
    let iso = match &d.outputs.isomme {
        Some(p) => {
            let test = OutTest {
                name: d.name.clone(),
                mme: output_mme(d, c),
                instrumentation: c.instrumentation.clone(),
                channels: iso_channels(d, c)?,
            };
            check_target(p, &test)?;
            Some((p, test))
        }
        None => None,
    };
    if let Some(p) = &d.outputs.csv {
        write_trace_csv(p, &c.rows)?;
    }
    if let Some((p, test)) = iso {
        make_parent(p)?;
        write_test(p, &test)?;
    }
    Ok(())
}

/// [`process`] then [`write_outputs`]: the summary row.
pub fn run_test(d: &TestDescription) -> Result<Summary> {
    let c = process(d)?;
    write_outputs(d, &c)?;
    Ok(c.summary)
}
