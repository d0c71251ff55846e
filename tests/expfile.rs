//! expfile, run as a built binary: channel files written from a known
//! 7-column file give that file back (every unit, --every, --angular-scale,
//! --samples), naplab cannot tell the two apart, and UDS-1992 channels bring
//! their own interval, time base and units.

use crate::common;
use crate::common::{data_lines, erterm, parse_rows, uds_channel, Dir};
use approx::assert_relative_eq;
use nap_core::constants::G;
use nap_core::Vec6;
use nap_io::experimental::write_experimental;
use nap_io::numbers::fmt_f64;
use nap_io::uds::{self, NumForm};
use std::f64::consts::PI;

/// Samples of the known file.
const N: usize = 200;

/// The channel flags in file column order (after t).
const FLAGS: [&str; 6] = [
    "--qdotx", "--qdoty", "--qdotz", "--gdotx", "--gdoty", "--gdotz",
];

/// The known record: N samples every 0.001 s (t = i / 1000, the nearest f64
/// to i * 0.001 as expfile forms it), values with all their digits, linear
/// in in/s^2, angular in rad/s^2. Column 0 is t.
fn known() -> Vec<[f64; 7]> {
    (0..N)
        .map(|i| {
            let x = i as f64;
            let mut row = [x / 1000.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            for (c, v) in row.iter_mut().enumerate().skip(1) {
                let amp = if c <= 3 { 5000.0 } else { 20000.0 };
                *v = amp * (0.0731 * x + c as f64).sin() + 1e-3 * x * x - 7.0 * c as f64;
            }
            row
        })
        .collect()
}

/// A 7-column file as expfile and every writer of the crate writes it.
fn seven_text(rows: &[[f64; 7]]) -> String {
    let mut out = Vec::new();
    write_experimental(
        &mut out,
        rows.iter()
            .map(|r| (r[0], Vec6::new(r[4], r[5], r[6], r[1], r[2], r[3]))),
    )
    .unwrap();
    String::from_utf8(out).unwrap()
}

/// A channel file: `per_line` values a line separated by `sep`, each line
/// opened by a blank (UDS2ASCII's 1X), after a comment and a blank line.
fn channel_text(values: &[f64], per_line: usize, sep: &str) -> String {
    let mut s = String::from("# channel written by the test\n\n");
    for chunk in values.chunks(per_line) {
        let line: Vec<String> = chunk.iter().map(|&v| fmt_f64(v)).collect();
        s.push(' ');
        s.push_str(&line.join(sep));
        s.push('\n');
    }
    s
}

/// Column `c` (1..=6) of `rows`, each value mapped by `f`.
fn column(rows: &[[f64; 7]], c: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
    rows.iter().map(|r| f(r[c])).collect()
}

/// Writes the six channel files `ch1.txt` .. `ch6.txt` of `rows`, column c
/// mapped by `f(c, v)`, in varied layouts, and returns the expfile flags.
fn write_channels(dir: &Dir, rows: &[[f64; 7]], f: impl Fn(usize, f64) -> f64) -> Vec<String> {
    let layouts = [
        (6, " "),
        (1, " "),
        (3, ","),
        (6, ", "),
        (5, "\t"),
        (2, "   "),
    ];
    let mut args = Vec::new();
    for (c, (per_line, sep)) in (1..=6).zip(layouts) {
        let name = format!("ch{c}.txt");
        let values = column(rows, c, |v| f(c, v));
        dir.write(&name, channel_text(&values, per_line, sep));
        args.push(FLAGS[c - 1].to_string());
        args.push(name);
    }
    args
}

/// Runs expfile with `args` plus `extra` and returns its stdout.
fn expfile(dir: &Dir, args: &[String], extra: &[&str]) -> String {
    let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
    all.extend(extra);
    let r = dir.run("expfile", &all);
    r.quiet_ok();
    r.out().to_string()
}

#[test]
fn in_s2_channels_reproduce_the_known_file_bit_identical() {
    let dir = Dir::new();
    let rows = known();
    let args = write_channels(&dir, &rows, |_, v| v);
    let out = expfile(&dir, &args, &["--dt", "0.001", "--linear-units", "in/s2"]);
    assert!(out.starts_with("# nap expfile "), "provenance first");
    assert_eq!(data_lines(&out), data_lines(&seven_text(&rows)));
}

#[test]
fn naplab_on_the_expfile_output_equals_naplab_on_the_original() {
    let dir = Dir::new();
    let rows = known();
    dir.write("E.DAT", std::fs::read(erterm("ERTERM009.DAT")).unwrap());
    dir.write("orig.dat", seven_text(&rows));
    let mut args = write_channels(&dir, &rows, |_, v| v);
    args.extend(["--dt", "0.001", "--linear-units", "in/s2", "-o", "exp.dat"].map(String::from));
    expfile(&dir, &args, &[]);
    for input in ["orig.dat", "exp.dat"] {
        let out = format!("lab-{input}.csv");
        dir.run(
            "naplab",
            &["--errors", "E.DAT", "--input", input, "-o", &out],
        )
        .quiet_ok();
    }
    let (a, b) = (dir.read("lab-orig.dat.csv"), dir.read("lab-exp.dat.csv"));
    assert_eq!(
        a.lines().count(),
        102,
        "0 .. 0.1 s every 0.001 s and a header"
    );
    assert_eq!(a, b);
    // And the field model, for good measure.
    dir.run("creatmat", &["E.DAT", "-o", "E.coef"]).quiet_ok();
    let fld = |input: &str| {
        let r = dir.run("napfld", &["--coef", "E.coef", "--input", input]);
        r.quiet_ok();
        r.stdout
    };
    assert_eq!(fld("orig.dat"), fld("exp.dat"));
}

#[test]
fn g_channels_are_multiplied_by_gc_386_089() {
    let dir = Dir::new();
    let rows = known();
    // Linear channels in g (angular untouched), the default unit.
    let args = write_channels(&dir, &rows, |c, v| if c <= 3 { v / G } else { v });
    let got = parse_rows(&expfile(&dir, &args, &["--dt", "0.001"]));
    for c in 1..=3 {
        let written = parse_rows(&dir.read(&format!("ch{c}.txt"))).concat();
        for (i, row) in got.iter().enumerate() {
            // Exactly one multiplication by GC...
            assert_eq!(row[c].to_bits(), (written[i] * G).to_bits());
            // ... which gives the original back to rounding.
            assert_relative_eq!(row[c], rows[i][c], max_relative = 1e-15);
        }
    }
    for (i, row) in got.iter().enumerate() {
        assert_eq!(row[4..], rows[i][4..]);
    }
}

#[test]
fn m_s2_channels_are_divided_by_0_0254() {
    let dir = Dir::new();
    let rows = known();
    let args = write_channels(&dir, &rows, |c, v| if c <= 3 { v * 0.0254 } else { v });
    let got = parse_rows(&expfile(
        &dir,
        &args,
        &["--dt", "0.001", "--linear-units", "m/s2"],
    ));
    for c in 1..=3 {
        let written = parse_rows(&dir.read(&format!("ch{c}.txt"))).concat();
        for (i, row) in got.iter().enumerate() {
            assert_eq!(row[c].to_bits(), (written[i] / 0.0254).to_bits());
            assert_relative_eq!(row[c], rows[i][c], max_relative = 1e-15);
        }
    }
}

#[test]
fn channels_not_given_are_zero() {
    let dir = Dir::new();
    let rows = known();
    let args = write_channels(&dir, &rows, |_, v| v);
    // Only --qdoty (ch2) and --gdotz (ch6).
    let some = [
        args[2].clone(),
        args[3].clone(),
        args[10].clone(),
        args[11].clone(),
    ];
    let got = parse_rows(&expfile(
        &dir,
        &some,
        &["--dt", "0.001", "--linear-units", "in/s2"],
    ));
    assert_eq!(got.len(), N);
    for (g, r) in got.iter().zip(&rows) {
        assert_eq!(g, &[r[0], 0.0, r[2], 0.0, 0.0, 0.0, r[6]]);
    }
    // No channel at all: --samples gives the length of a record of zeros.
    let zeros = parse_rows(&expfile(&dir, &[], &["--dt", "0.5", "--samples", "3"]));
    assert_eq!(
        zeros,
        [
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        ]
    );
}

#[test]
fn every_nth_keeps_samples_0_n_2n_and_the_step_becomes_n_dt() {
    let dir = Dir::new();
    let rows = known();
    let args = write_channels(&dir, &rows, |_, v| v);
    let all = seven_text(&rows);
    let all = data_lines(&all);
    for n in [2usize, 3, 7, 199, 200, 500] {
        let out = expfile(
            &dir,
            &args,
            &[
                "--dt",
                "0.001",
                "--linear-units",
                "in/s2",
                "--every",
                &n.to_string(),
            ],
        );
        let want: Vec<&str> = all.iter().step_by(n).copied().collect();
        // ceil(N / n): a last partial group keeps its first sample.
        assert_eq!(want.len(), N.div_ceil(n));
        assert_eq!(data_lines(&out), want, "--every {n}");
        assert!(out.contains(&format!("every {} s", fmt_f64(n as f64 / 1000.0))));
    }
}

#[test]
fn angular_scale_multiplies_only_the_angular_channels() {
    let dir = Dir::new();
    let rows = known();
    // Angular channels at a quarter: x 4 is exact, so the file comes back.
    let args = write_channels(&dir, &rows, |c, v| if c >= 4 { v / 4.0 } else { v });
    let out = expfile(
        &dir,
        &args,
        &[
            "--dt",
            "0.001",
            "--linear-units",
            "in/s2",
            "--angular-scale",
            "4",
        ],
    );
    assert_eq!(data_lines(&out), data_lines(&seven_text(&rows)));
    // The report's 1000 (Section 5.4): each angular value times 1000.
    let args = write_channels(&dir, &rows, |_, v| v);
    let got = parse_rows(&expfile(
        &dir,
        &args,
        &[
            "--dt",
            "0.001",
            "--linear-units",
            "in/s2",
            "--angular-scale",
            "1000",
        ],
    ));
    for (g, r) in got.iter().zip(&rows) {
        assert_eq!(g[..4], r[..4]);
        for c in 4..7 {
            assert_eq!(g[c].to_bits(), (r[c] * 1000.0).to_bits());
        }
    }
}

#[test]
fn samples_truncates_channels_of_different_lengths() {
    let dir = Dir::new();
    let rows = known();
    dir.write("long.txt", channel_text(&column(&rows, 1, |v| v), 6, " "));
    dir.write(
        "short.txt",
        channel_text(&column(&rows[..150], 6, |v| v), 6, " "),
    );
    let base = [
        "--dt",
        "0.001",
        "--linear-units",
        "in/s2",
        "--qdotx",
        "long.txt",
        "--gdotz",
        "short.txt",
    ];
    dir.run("expfile", &base).fails(
        "expfile",
        "the channels differ in length: --gdotz (short.txt): 150, --qdotx (long.txt): 200; \
         give --samples N",
    );
    let mut args = base.to_vec();
    args.extend(["--samples", "150"]);
    let r = dir.run("expfile", &args);
    r.quiet_ok();
    let got = parse_rows(r.out());
    assert_eq!(got.len(), 150);
    for (g, r) in got.iter().zip(&rows) {
        assert_eq!(g, &[r[0], r[1], 0.0, 0.0, 0.0, 0.0, r[6]]);
    }
    let mut args = base.to_vec();
    args.extend(["--samples", "151", "-o", "out.dat"]);
    dir.run("expfile", &args).fails(
        "expfile",
        "--samples 151: --gdotz: short.txt has only 150 samples",
    );
    assert!(!dir.join("out.dat").exists());
}

#[test]
fn one_channel_may_come_from_stdin() {
    let dir = Dir::new();
    let rows = known();
    let text = channel_text(&column(&rows, 2, |v| v), 6, " ");
    dir.write("ch.txt", &text);
    let a = dir.run("expfile", &["--dt", "0.001", "--qdoty", "ch.txt"]);
    let b = dir.run_stdin(
        "expfile",
        &["--dt", "0.001", "--qdoty", "-"],
        Some(text.as_bytes()),
    );
    b.quiet_ok();
    assert_eq!(data_lines(a.out()), data_lines(b.out()));
    dir.run_stdin(
        "expfile",
        &["--dt", "0.001", "--qdoty", "-", "--gdotx", "-"],
        Some(b"1\n"),
    )
    .usage("one channel only");
}

/// Single-precision values (UDS data are), different for each channel `c`.
fn uds_values(c: usize, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| f64::from((50.0 * (0.37 * i as f64 + c as f64).sin()) as f32))
        .collect()
}

const UDS_UNITS: [&str; 6] = [
    "G'S",
    "M/SEC**2",
    "IN/SEC**2",
    "RADIANS/SEC**2",
    "DEG/SEC**2",
    "RAD/SEC**2",
];

#[test]
fn uds_channels_bring_their_interval_first_time_and_units() {
    let dir = Dir::new();
    let n = 300;
    let mut args = Vec::new();
    let forms = [NumForm::Ieee, NumForm::Vax, NumForm::Sun];
    for c in 0..6 {
        let name = format!("ch{c}.uds");
        dir.write(
            &name,
            uds_channel(&uds_values(c, n), -20, 1e-4, UDS_UNITS[c], forms[c % 3]),
        );
        args.extend([FLAGS[c].to_string(), name]);
    }
    // No --dt (DEL says), and --linear-units does not apply to UDS channels.
    let out = expfile(&dir, &args, &["--linear-units", "m/s2"]);
    let got = parse_rows(&out);
    assert_eq!(got.len(), n);
    for (i, row) in got.iter().enumerate() {
        // Sample i at (NFP + i) * DEL, formed in decimal: (i - 20) / 10^4.
        assert_eq!(row[0], (i as f64 - 20.0) / 10_000.0, "t of sample {i}");
        let y = |c: usize| uds_values(c, n)[i];
        assert_eq!(row[1], y(0) * G, "G'S");
        assert_eq!(row[2], y(1) / 0.0254, "M/SEC**2");
        assert_eq!(row[3], y(2), "IN/SEC**2");
        assert_eq!(row[4], y(3), "RADIANS/SEC**2");
        assert_eq!(row[5], y(4) * PI / 180.0, "DEG/SEC**2");
        assert_eq!(row[6], y(5), "RAD/SEC**2");
    }
    assert!(out.contains("qdotx: ch0.uds (UDS, YUNITS G'S)"), "{out}");
    // A --dt that agrees changes nothing; --every steps through the points.
    assert_eq!(expfile(&dir, &args, &["--dt", "0.0001"]), out);
    let every = parse_rows(&expfile(&dir, &args, &["--every", "7"]));
    assert_eq!(every.len(), n.div_ceil(7));
    assert_eq!(every[3][0], (21.0 - 20.0) / 10_000.0);
    assert_eq!(every[3][1..], got[21][1..]);
}

#[test]
fn uds_interval_or_time_base_that_disagree_is_an_error_naming_them() {
    let dir = Dir::new();
    let y = uds_values(0, 50);
    dir.write("a.uds", uds_channel(&y, -20, 1e-4, "G'S", NumForm::Ieee));
    dir.write("b.uds", uds_channel(&y, -20, 2e-4, "G'S", NumForm::Ieee));
    dir.write("c.uds", uds_channel(&y, 0, 1e-4, "G'S", NumForm::Ieee));
    let listing = dir.listing();
    dir.run(
        "expfile",
        &["--qdotx", "a.uds", "--dt", "0.001", "-o", "o.dat"],
    )
    .fails(
        "expfile",
        "--dt 0.001 s disagrees with --qdotx: a.uds: DEL 0.0001 s",
    );
    dir.run(
        "expfile",
        &["--qdotx", "a.uds", "--qdoty", "b.uds", "-o", "o.dat"],
    )
    .fails(
        "expfile",
        "--qdotx and --qdoty are sampled differently: a.uds: DEL 0.0001 s, b.uds: DEL 0.0002 s",
    );
    dir.run(
        "expfile",
        &["--qdotx", "a.uds", "--qdotz", "c.uds", "-o", "o.dat"],
    )
    .fails(
        "expfile",
        "--qdotx and --qdotz start at different times: a.uds: NFP -20 (-0.002 s), \
             c.uds: NFP 0 (0 s)",
    );
    assert_eq!(dir.listing(), listing, "no output left behind");
}

#[test]
fn uds_g_on_an_angular_channel_needs_ignore_yunits_as_in_section_5_4() {
    let dir = Dir::new();
    let y = uds_values(1, 40);
    dir.write("head.uds", uds_channel(&y, 0, 1e-4, "G'S", NumForm::Vax));
    dir.run("expfile", &["--gdotx", "head.uds"]).fails(
        "expfile",
        "--gdotx: head.uds: YUNITS \"G'S\" is a linear acceleration (in/s^2), but --gdotx is an \
         angular acceleration (rad/s^2); give --ignore-yunits",
    );
    let got = parse_rows(&expfile(
        &dir,
        &[],
        &[
            "--gdotx",
            "head.uds",
            "--ignore-yunits",
            "--angular-scale",
            "1000",
        ],
    ));
    for (row, v) in got.iter().zip(&y) {
        assert_eq!(row[4], v * 1000.0);
    }
    // Unknown units: named, and --ignore-yunits takes them in --linear-units.
    dir.write(
        "odd.uds",
        uds_channel(&y, 0, 1e-4, "FURLONGS/FTNT**2", NumForm::Sun),
    );
    dir.run("expfile", &["--qdotx", "odd.uds"]).fails(
        "expfile",
        "--qdotx: odd.uds: YUNITS \"FURLONGS/FTNT**2\" is not a unit of acceleration",
    );
    let got = parse_rows(&expfile(
        &dir,
        &[],
        &[
            "--qdotx",
            "odd.uds",
            "--ignore-yunits",
            "--linear-units",
            "in/s2",
        ],
    ));
    for (row, v) in got.iter().zip(&y) {
        assert_eq!(row[1], *v);
    }
}

#[test]
fn uds_and_ascii_channels_share_the_uds_time_base() {
    let dir = Dir::new();
    let y = uds_values(2, 30);
    dir.write("q.uds", uds_channel(&y, -5, 2.5e-5, "G'S", NumForm::Ieee));
    let ascii: Vec<f64> = (0..30).map(|i| i as f64 * 0.5).collect();
    dir.write("g.txt", channel_text(&ascii, 6, " "));
    let got = parse_rows(&expfile(
        &dir,
        &[],
        &["--qdotx", "q.uds", "--gdoty", "g.txt"],
    ));
    assert_eq!(got.len(), 30);
    for (i, row) in got.iter().enumerate() {
        assert_eq!(row[0], (i as f64 - 5.0) * 25.0 / 1e6);
        assert_eq!(row[1], y[i] * G);
        assert_eq!(row[5], ascii[i]);
    }
}

#[test]
fn the_shipped_nhtsa_file_feeds_naplab() {
    let dir = Dir::new();
    let path = common::root().join("testdata/uds/nap_IEEE.uds");
    let path = path.to_str().unwrap();
    let file = uds::read_uds(&std::fs::read(path).unwrap(), "x").unwrap();
    let r = dir.run("expfile", &["--qdotx", path, "-o", "exp.dat"]);
    r.quiet_ok();
    let got = parse_rows(&dir.read("exp.dat"));
    assert_eq!(got.len(), 2000);
    assert_eq!((got[0][0], got[100][0], got[1999][0]), (-0.01, 0.0, 0.1899));
    for (row, y) in got.iter().zip(&file.y) {
        assert_eq!(row[1], y * G);
    }
    dir.write("E.DAT", std::fs::read(erterm("ERTERM009.DAT")).unwrap());
    let lab = dir.run("naplab", &["--errors", "E.DAT", "--input", "exp.dat"]);
    lab.quiet_ok();
    // 0 .. 0.1 s (the error file's run) inside the record's -0.01 .. 0.1899 s.
    assert_eq!(lab.out().lines().count(), 102);
}

#[test]
fn help_gives_units_the_section_5_4_scale_and_an_example() {
    let dir = Dir::new();
    let r = dir.run("expfile", &["--help"]);
    r.quiet_ok();
    let help = r.out();
    for want in [
        "7-column",
        "in/s^2",
        "rad/s^2",
        "386.089",
        "Section 5.4",
        "1000",
        "--linear-units does not apply",
        "UDS-1992",
        "expfile --dt 0.001 --qdotx testdata/channels/qdotx-g.txt",
    ] {
        assert!(help.contains(want), "--help lacks {want:?}:\n{help}");
    }
}

// ---------------------------------------------------------------------------
// ISO-MME channels, CSV columns, 7-column columns, and the processing flags.

/// The sample lines of an ISO-MME channel file as written.
fn iso_samples(path: &std::path::Path) -> Vec<f64> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.contains(':') && !l.trim().is_empty())
        .map(|l| l.trim().parse().unwrap())
        .collect()
}

/// An ISO-MME channel by its code: its Unit (g) converted to in/s^2, its
/// time base (-0.02 s every 1e-4 s) in the t column; the same through its
/// channel file.
#[test]
fn an_iso_mme_channel_brings_its_unit_and_time_base() {
    let dir = Dir::new();
    let t01 = common::root().join("testdata/series/T01");
    let g = iso_samples(&t01.join("Channel/T01.003"));
    let spec = format!("{}:11HEADCG00H3ACZ0", t01.join("T01.mme").display());
    let out = expfile(&dir, &[], &["--qdotz", &spec]);
    let rows = parse_rows(&out);
    assert_eq!(rows.len(), 701);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[0], (k as f64 - 200.0) / 1e4, "t of row {k}");
        assert_eq!(r[1..3], [0.0, 0.0]);
        assert_eq!(r[3], g[k] * nap_core::constants::G, "az of row {k}");
        assert_eq!(r[4..], [0.0, 0.0, 0.0]);
    }
    assert!(
        out.contains("qdotz: ") && out.contains("(ISO-MME 11HEADCG00H3ACZ0, Unit g)"),
        "{out}"
    );
    let file = t01.join("Channel/T01.003");
    let by_file = expfile(&dir, &[], &["--qdotz", file.to_str().unwrap()]);
    assert_eq!(data_lines(&by_file), data_lines(&out));
    // The angular flags want an angular unit: g is refused, naming Unit.
    let r = dir.run("expfile", &["--gdotx", &spec]);
    r.fails("expfile", "--gdotx: ");
    assert!(
        r.stderr
            .contains("Unit \"g\" is a linear acceleration (in/s^2), but --gdotx is an angular"),
        "{}",
        r.stderr
    );
}

/// CSV columns in --linear-units (linear) and rad/s^2 (angular), timed by
/// the time column; 7-column columns by name, angular ones included.
#[test]
fn csv_and_seven_column_columns_are_channels() {
    let dir = Dir::new();
    dir.write(
        "log.csv",
        "t [s];ax g;wz\n0;1,5;10\n0,001;2;20\n0,002;-0,5;30\n",
    );
    let out = expfile(
        &dir,
        &[],
        &["--qdotx", "log.csv:ax g", "--gdotz", "log.csv:#3"],
    );
    let rows = parse_rows(&out);
    let g = nap_core::constants::G;
    assert_eq!(
        rows,
        vec![
            vec![0.0, 1.5 * g, 0.0, 0.0, 0.0, 0.0, 10.0],
            vec![0.001, 2.0 * g, 0.0, 0.0, 0.0, 0.0, 20.0],
            vec![0.002, -0.5 * g, 0.0, 0.0, 0.0, 0.0, 30.0],
        ]
    );
    dir.write(
        "lab.dat",
        "# t ax ay az wdotx wdoty wdotz\n0 1 2 3 4 5 6\n0.5 7 8 9 10 11 12\n",
    );
    let rows = parse_rows(&expfile(
        &dir,
        &[],
        &["--qdoty", "lab.dat:ay", "--gdotx", "lab.dat:wdotx"],
    ));
    assert_eq!(
        rows,
        vec![
            vec![0.0, 0.0, 2.0, 0.0, 4.0, 0.0, 0.0],
            vec![0.5, 0.0, 8.0, 0.0, 10.0, 0.0, 0.0]
        ]
    );
    // A linear column on an angular flag is refused.
    dir.run("expfile", &["--gdotx", "lab.dat:ax"]).fails(
        "expfile",
        "--gdotx: lab.dat:ax: an angular channel is an angular acceleration: give the column \
         wdotx, wdoty or wdotz",
    );
    // stdin feeding two columns of one 7-column file is one read.
    let text = std::fs::read(dir.join("lab.dat")).unwrap();
    let r = dir.run_stdin(
        "expfile",
        &["--qdoty", "-:ay", "--gdotx", "-:wdotx"],
        Some(&text),
    );
    r.quiet_ok();
    assert_eq!(parse_rows(r.out()), rows);
}

/// --zero subtracts each channel's pre-event mean; --cfc filters each
/// channel (a constant is unchanged); the provenance says what was done.
#[test]
fn zero_and_cfc_process_each_channel() {
    let dir = Dir::new();
    let n = 400;
    let text: String = (0..n)
        .map(|k| {
            if k < 100 {
                "0.5\n".to_string()
            } else {
                "2.5\n".to_string()
            }
        })
        .collect();
    dir.write("q.txt", &text);
    let out = expfile(
        &dir,
        &[],
        &["--dt", "0.0001", "--qdotx", "q.txt", "--zero", "0,0.0099"],
    );
    let g = nap_core::constants::G;
    // The window holds samples 0..=99, all 0.5 g: their mean is off by at
    // most 100 roundings of it.
    let slack = 100.0 * f64::EPSILON * 2.5 * g;
    for (k, r) in parse_rows(&out).iter().enumerate() {
        let want = if k < 100 { 0.0 } else { 2.0 * g };
        assert!((r[1] - want).abs() <= slack, "row {k}: {r:?}");
    }
    assert!(
        out.contains("# each channel: zero offset over 0.0..0.0099 s"),
        "{out}"
    );
    dir.write("c.txt", "3\n".repeat(n));
    let out = expfile(
        &dir,
        &[],
        &[
            "--dt",
            "0.0001",
            "--qdotx",
            "c.txt",
            "--cfc",
            "180",
            "--standard",
            "ISO6487",
        ],
    );
    for r in parse_rows(&out) {
        assert!((r[1] - 3.0 * g).abs() <= 1e-12 * 3.0 * g, "{r:?}");
    }
    assert!(out.contains("CFC 180 (iso6487, reflect ends)"), "{out}");
}
