//! napfld's measured input: non-uniform and malformed records. napfld
//! applies the uniformity rule of docs/FORMATS.md ("The uniformity rule")
//! to its `--input` in every layout, through the same code as naplab: a stamp
//! off the grid is refused with its file and line, whole missing samples
//! are taken with a warning.

use super::checks::{coefficients, fails, lab_trace, millis, seven, terms};
use crate::common::{csv_rows, Dir, TEST6};

/// `text` with the line that is exactly `from` (after its leading blanks)
/// written as `to`; there must be one.
fn replaced(text: &[u8], from: &str, to: &str) -> Vec<u8> {
    let text = std::str::from_utf8(text).unwrap();
    let mut hits = 0;
    let out: Vec<String> = text
        .split('\n')
        .map(|l| {
            if l.trim_start() == from {
                hits += 1;
                l.replace(from, to)
            } else {
                l.to_string()
            }
        })
        .collect();
    assert_eq!(hits, 1, "{from:?} in the record");
    out.join("\n").into_bytes()
}

/// The csv trace `text` with the time of the row starting `from,` written
/// as `to`.
fn retimed(text: &[u8], from: &str, to: &str) -> Vec<u8> {
    let text = std::str::from_utf8(text).unwrap();
    let prefix = format!("{from},");
    assert_eq!(text.matches(&format!("\n{prefix}")).count(), 1);
    text.replace(&format!("\n{prefix}"), &format!("\n{to},"))
        .into_bytes()
}

/// napfld's arguments on `input`, output `out.csv`.
fn napfld(input: &str) -> Vec<&str> {
    vec!["--coef", "c.coef", "--input", input, "-o", "out.csv"]
}

#[test]
fn napfld_refuses_a_stamp_moved_off_the_grid() {
    // Issue 11's case: 0.019 moved to 0.0193 in naplab's trace of Test 6
    // (its values kept), which made RX jump by a g; the row is line 21
    // (the header is line 1).
    let coef = coefficients();
    let lab = retimed(&lab_trace(), "0.019", "0.0193");
    fails(
        &[("c.coef", &coef), ("lab.csv", &lab)],
        "napfld",
        &napfld("lab.csv"),
        "lab.csv:21: time 0.0193 s is 1.3 sample intervals after the previous sample at 0.018 s, \
         not a whole number (the interval is 0.001 s, from the first two samples)",
        "not uniformly sampled",
    );
    // The same in a 7-column file (a comment first: line 21 again) ...
    let mut times = millis(0..101);
    times[19] = 0.0193;
    let input = seven(&times);
    fails(
        &[("c.coef", &coef), ("in.txt", input.as_bytes())],
        "napfld",
        &napfld("in.txt"),
        "in.txt:21: time 0.0193 s is 1.3 sample intervals",
        "not uniformly sampled",
    );
    // ... and in the report layout, where the message names the sample's
    // TIME line.
    let d = Dir::new();
    d.write("E.DAT", terms("ERTERM009.DAT"));
    let mut args = TEST6.to_vec();
    args.extend(["--format", "report", "-o", "lab.txt"]);
    d.run("naplab", &args).quiet_ok();
    let report = d.read("lab.txt");
    let line = report
        .lines()
        .position(|l| l.trim() == "0.019")
        .expect("a TIME line 0.019")
        + 1;
    let moved = replaced(report.as_bytes(), "0.019", "0.0193");
    fails(
        &[("c.coef", &coef), ("lab.txt", &moved)],
        "napfld",
        &napfld("lab.txt"),
        &format!("lab.txt:{line}: time 0.0193 s is 1.3 sample intervals"),
        "not uniformly sampled",
    );
}

#[test]
fn napfld_refuses_a_stamp_between_two_samples() {
    // An extra stamp half an interval after 0.004 s: line 7 (header first).
    let coef = coefficients();
    let lab = lab_trace();
    let row = std::str::from_utf8(&lab)
        .unwrap()
        .lines()
        .find(|l| l.starts_with("0.004,"))
        .unwrap()
        .replacen("0.004,", "0.0045,", 1);
    let text =
        std::str::from_utf8(&lab)
            .unwrap()
            .replacen("\n0.005,", &format!("\n{row}\n0.005,"), 1);
    fails(
        &[("c.coef", &coef), ("lab.csv", text.as_bytes())],
        "napfld",
        &napfld("lab.csv"),
        "lab.csv:7: time 0.0045 s is 0.5 sample intervals after the previous sample at 0.004 s",
        "not uniformly sampled",
    );
}

#[test]
fn napfld_says_so_when_an_odd_second_stamp_sets_the_interval() {
    // Issue 11: a second stamp at 0.0005 s in a 1 ms record halved the
    // default step without a word. It now sets the interval (the rule's
    // first step), and every later step is a gap, warned about at once.
    let coef = coefficients();
    let lab = lab_trace();
    let first = std::str::from_utf8(&lab)
        .unwrap()
        .lines()
        .nth(1)
        .unwrap()
        .replacen("0.0,", "0.0005,", 1);
    let text =
        std::str::from_utf8(&lab)
            .unwrap()
            .replacen("\n0.001,", &format!("\n{first}\n0.001,"), 1);
    let d = Dir::new();
    d.write("c.coef", &coef);
    d.write("lab.csv", text.as_bytes());
    let r = d.run("napfld", &napfld("lab.csv"));
    r.ok();
    assert_eq!(
        r.stderr,
        "napfld: warning: lab.csv:5: 1 sample missing between 0.001 s and 0.002 s (interval \
         0.0005 s); interpolated across\n\
         napfld: warning: lab.csv:6: 1 sample missing between 0.002 s and 0.003 s (interval \
         0.0005 s); interpolated across\n\
         napfld: warning: lab.csv:7: 1 sample missing between 0.003 s and 0.004 s (interval \
         0.0005 s); interpolated across\n\
         napfld: warning: lab.csv: more gaps; not reported one by one\n"
    );
}

#[test]
fn napfld_takes_whole_missing_samples_with_a_warning() {
    // Samples 0.030 and 0.031 dropped: a gap of three intervals, reported
    // at the sample after it (line 32: a comment first).
    let times: Vec<f64> = millis(0..101)
        .into_iter()
        .filter(|t| !(0.0295..0.0315).contains(t))
        .collect();
    let d = Dir::new();
    d.write("c.coef", coefficients());
    d.write("in.txt", seven(&times));
    let r = d.run("napfld", &napfld("in.txt"));
    r.ok();
    assert_eq!(
        r.stderr,
        "napfld: warning: in.txt:32: 2 samples missing between 0.029 s and 0.032 s (interval \
         0.001 s); interpolated across\n"
    );
    // The real times are used: the measured wdoty (gdoty, column 14) is
    // 1000 t at the missing times too (a line, which the cubic reproduces
    // to rounding), and the run keeps the record's 1 ms grid.
    let rows = csv_rows(&d.read("out.csv"));
    assert_eq!(rows.len(), 101);
    for row in &rows {
        let want = 1000.0 * row[0];
        assert!(
            (row[14] - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{row:?}"
        );
    }
}
