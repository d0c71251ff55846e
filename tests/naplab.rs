//! naplab through the built binary.

use crate::common;
use crate::common::{assert_fails, csv_rows, testdata, Dir};
use nap_io::{TraceReader, TRACE_NAMES};

fn lab(d: &Dir, args: &[&str]) -> String {
    let o = d.run("naplab", args);
    assert!((o.code == 0), "{}", o.stderr.clone());
    o.out().to_string()
}

#[test]
fn defaults_come_from_the_error_file_header() {
    // ERTERM009's header: STIME 0, DTIME 0.001, FTIME 0.1 -> 101 samples.
    let d = Dir::new();
    let out = lab(
        &d,
        &[
            "--errors",
            &testdata("erterm/ERTERM009.DAT"),
            "--wdot-y",
            "halfsine:20000,0.1",
        ],
    );
    assert_eq!(out.lines().next().unwrap(), TRACE_NAMES.join(","));
    let rows = csv_rows(&out);
    assert_eq!(rows.len(), 101);
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[100][0], 0.1);
    assert_eq!(rows[37][0], 37.0 * 0.001);
}

#[test]
fn csv_and_report_layouts_read_back_identical() {
    let d = Dir::new();
    let e = testdata("erterm/ERTERM004.DAT");
    let common = [
        "--errors",
        e.as_str(),
        "--wdot-x",
        "sine:3000,7",
        "--wdot-z",
        "halfsine:9000,0.08",
        "--acc-y",
        "halfsine:40,0.05",
        "--omega0",
        "1.5,-2,30",
    ];
    let csv = lab(&d, &common);
    let report = lab(&d, &[&common[..], &["--format", "report"]].concat());
    assert!(report.starts_with(" STIME DTIME FTIME R\n"));
    let a: Vec<_> = TraceReader::new(csv.as_bytes(), "csv")
        .unwrap()
        .map(|s| s.unwrap())
        .collect();
    let b: Vec<_> = TraceReader::new(report.as_bytes(), "report")
        .unwrap()
        .map(|s| s.unwrap())
        .collect();
    assert_eq!(a.len(), 101);
    assert_eq!(a, b);
}

#[test]
fn no_sample_limit() {
    // NAPLABG stopped at 5000 samples; 20,001 here.
    let d = Dir::new();
    let out = lab(
        &d,
        &[
            "--errors",
            &testdata("erterm/ERTERM009.DAT"),
            "--wdot-y",
            "halfsine:20000,0.1",
            "--dt",
            "5e-6",
            "-o",
            "-",
        ],
    );
    assert_eq!(csv_rows(&out).len(), 20_001);
}

#[test]
fn experimental_input_matches_pulses_at_the_samples() {
    // A 7-column file (in/s^2, rad/s^2) holding the pulse's own samples:
    // at the sample times the true inputs are the samples themselves.
    let d = Dir::new();
    let mut text = String::from("# t ax ay az wdotx wdoty wdotz\n");
    for i in 0..=100 {
        // The decimal times i/1000, as a lab's file would hold them.
        let t = i as f64 / 1000.0;
        let w = 20_000.0 * (std::f64::consts::PI * t / 0.1).sin();
        text += &format!("{t} 0 0 0 0 {w} 0\n");
    }
    d.write("in.txt", &text);
    let out = lab(
        &d,
        &[
            "--errors",
            &testdata("erterm/ERTERM009.DAT"),
            "--input",
            "in.txt",
        ],
    );
    let rows = csv_rows(&out);
    assert_eq!(rows.len(), 101);
    let expected: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(' ').nth(5).unwrap().parse().unwrap())
        .collect();
    for (r, w) in rows.iter().zip(&expected) {
        assert_eq!(r[8], *w);
    }
}

fn bad_input(text: &str, needle: &str) {
    let d = Dir::new();
    d.write("in.txt", text);
    let o = d.run(
        "naplab",
        &[
            "--errors",
            &testdata("erterm/ERTERM009.DAT"),
            "--input",
            "in.txt",
            "--end",
            "0.002",
            "-o",
            "out.csv",
        ],
    );
    assert_fails(&o, "naplab", needle);
    assert_eq!(d.listing(), vec!["in.txt".to_string()]);
}

#[test]
fn a_non_increasing_time_names_its_line() {
    bad_input(
        "0 0 0 0 0 0 0\n0.001 0 0 0 0 0 0\n0.001 0 0 0 0 0 0\n0.002 0 0 0 0 0 0\n",
        "in.txt:3:",
    );
}

#[test]
fn a_row_of_six_columns_names_its_line() {
    bad_input(
        "0 0 0 0 0 0 0\n0.001 0 0 0 0 0\n0.002 0 0 0 0 0 0\n",
        "in.txt:2:",
    );
}

#[test]
fn nan_in_the_input_names_its_line() {
    bad_input(
        "0 0 0 0 0 0 0\n0.001 0 0 nan 0 0 0\n0.002 0 0 0 0 0 0\n",
        "in.txt:2:",
    );
}

#[test]
fn an_input_shorter_than_the_run_is_an_error() {
    bad_input("0 0 0 0 0 0 0\n0.001 0 0 0 0 0 0\n", "in.txt");
}

#[test]
fn bad_flags_are_errors() {
    let d = Dir::new();
    let e = testdata("erterm/ERTERM009.DAT");
    let o = d.run(
        "naplab",
        &["--errors", &e, "--wdot-y", "square:1,2", "-o", "o.csv"],
    );
    assert_eq!(Some(o.code), Some(2));
    assert!(o.stderr.clone().contains("unknown pulse kind 'square'"));
    let o = d.run("naplab", &["--errors", &e, "--dt", "0", "-o", "o.csv"]);
    assert_eq!(Some(o.code), Some(2));
    assert!(o.stderr.clone().contains("must be > 0"));
    let o = d.run("naplab", &["--errors", &e, "--dt", "-0.001", "-o", "o.csv"]);
    assert_eq!(Some(o.code), Some(2));
    let o = d.run(
        "naplab",
        &[
            "--errors", &e, "--start", "0.1", "--end", "0", "-o", "o.csv",
        ],
    );
    assert_fails(&o, "naplab", "lies before the start");
    assert!(d.listing().is_empty());
}

/// Virtual memory naplab may use in [`a_long_record_streams_in_bounded_memory`]
/// (KiB, `ulimit -v`): room for the program, its threads' stacks and its
/// bounded batches, but not for the record (2,000,000 samples of 56 bytes
/// each, 112 MB, more while a growing buffer is copied).
const MEMORY_LIMIT_KB: u64 = 60_000;

/// Samples of the long record: 20 s at 100,000 samples/s.
const LONG_SAMPLES: u64 = 2_000_000;

#[test]
#[cfg(unix)]
fn a_long_record_streams_in_bounded_memory() {
    use std::io::{BufWriter, Write};
    use std::process::{Command, Stdio};
    // The record is made on a thread as naplab reads it, never whole here
    // either: wdoty = 1000 t rad/s^2, a line every interpolation reproduces.
    let d = Dir::new();
    let e = testdata("erterm/ERTERM009.DAT");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_LIMIT_KB} && exec \"$0\" \"$@\""))
        .arg(common::exe("naplab"))
        .args([
            "--errors", &e, "--input", "-", "--dt", "0.01", "--end", "19.99", "-o", "out.csv",
        ])
        .current_dir(d.path())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pipe = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || {
        let mut w = BufWriter::new(pipe);
        for i in 0..LONG_SAMPLES {
            let t = i as f64 / 1e5;
            // A closed pipe is naplab's answer (it failed), not the test's.
            if writeln!(w, "{t} 0 0 0 0 {} 0", 1000.0 * t).is_err() {
                return;
            }
        }
        w.flush().ok();
    });
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(0),
        "naplab under ulimit -v: {stderr}"
    );
    assert_eq!(stderr, "");
    let rows = csv_rows(&d.read("out.csv"));
    assert_eq!(rows.len(), 2000);
    for row in &rows {
        let want = 1000.0 * row[0];
        assert!((row[8] - want).abs() <= 1e-9 * want.max(1.0), "{row:?}");
    }
}
