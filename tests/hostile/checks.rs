//! Inputs that would make an answer silently wrong, and messages that must
//! say what to do.
//!
//! Each case runs a tool in a fresh directory that holds only its inputs
//! and asserts the exit code, the message (with the file and line where the
//! input has lines), that no output or temporary file is left, and that
//! the inputs are unchanged ([`refused`]).

use crate::common::{csv_rows, erterm, testdata, Dir, Run, TEST6};
use std::fs;

/// The bytes of a shipped error-term file.
pub(crate) fn terms(name: &str) -> Vec<u8> {
    fs::read(erterm(name)).unwrap()
}

/// creatmat's coefficient file of ERTERM009.
pub(crate) fn coefficients() -> Vec<u8> {
    let d = Dir::new();
    d.write("E.DAT", terms("ERTERM009.DAT"));
    d.run("creatmat", &["E.DAT", "-o", "c.coef"]).quiet_ok();
    fs::read(d.join("c.coef")).unwrap()
}

/// naplab's trace of the report's Test 6 (ERTERM009; 0 .. 0.1 s every
/// 0.001 s).
pub(crate) fn lab_trace() -> Vec<u8> {
    let d = Dir::new();
    d.write("E.DAT", terms("ERTERM009.DAT"));
    let mut args = TEST6.to_vec();
    args.extend(["-o", "lab.csv"]);
    d.run("naplab", &args).quiet_ok();
    fs::read(d.join("lab.csv")).unwrap()
}

/// A 7-column record `t 0 0 0 0 wdoty 0` at `times`, wdoty = 1000 t
/// rad/s^2 (a line: every interpolation reproduces it exactly).
pub(crate) fn seven(times: &[f64]) -> String {
    let mut s = String::from("# t ax ay az wdotx wdoty wdotz\n");
    for &t in times {
        s += &format!("{t} 0 0 0 0 {} 0\n", 1000.0 * t);
    }
    s
}

/// The times `i / 1000` s for `i` in `range`.
pub(crate) fn millis(range: std::ops::Range<u32>) -> Vec<f64> {
    range.map(|i| f64::from(i) / 1000.0).collect()
}

/// Runs `tool args` (stdin fed if given) in a directory holding only
/// `files`, and asserts exit `code`, the inputs unchanged and nothing else
/// left behind: no output, no temporary file.
#[track_caller]
fn refused(
    files: &[(&str, &[u8])],
    tool: &str,
    args: &[&str],
    stdin: Option<&[u8]>,
    code: i32,
) -> Run {
    let d = Dir::new();
    for (name, bytes) in files {
        d.write(name, bytes);
    }
    let r = d.run_stdin(tool, args, stdin);
    crate::common::assert_no_panic(&r.stderr);
    assert_eq!(r.code, code, "{tool} {args:?}: stderr:\n{}", r.stderr);
    let mut names: Vec<String> = files.iter().map(|f| f.0.to_string()).collect();
    names.sort();
    assert_eq!(d.listing(), names, "{tool} {args:?} left files behind");
    for (name, bytes) in files {
        assert_eq!(&fs::read(d.join(name)).unwrap(), bytes, "{name} changed");
    }
    r
}

/// [`refused`] with exit 1 and a one-line message `tool: <starts>...`
/// holding `needle`.
#[track_caller]
pub(crate) fn fails(
    files: &[(&str, &[u8])],
    tool: &str,
    args: &[&str],
    starts: &str,
    needle: &str,
) -> String {
    let r = refused(files, tool, args, None, 1);
    r.fails(tool, starts);
    assert!(
        r.stderr.contains(needle),
        "expected {needle:?} in:\n{}",
        r.stderr
    );
    r.stderr
}

// ---- naplab --input streams (item 6) ---------------------------------------

#[test]
fn naplab_says_the_record_ends_early_when_the_run_gets_there() {
    let input = seven(&millis(0..51));
    fails(
        &[
            ("E.DAT", &terms("ERTERM009.DAT")),
            ("in.txt", input.as_bytes()),
        ],
        "naplab",
        &["--errors", "E.DAT", "--input", "in.txt", "-o", "out.csv"],
        "in.txt: ",
        "the record ends at 0.05 s, before the run's end time 0.1 s; give --end",
    );
}

// ---- non-uniform time stamps (item 11) -------------------------------------

#[test]
fn naplab_refuses_a_stamp_moved_off_the_grid() {
    // Issue 11: 0.019 moved to 0.0193 (its value kept); line 21 (a comment
    // first).
    let mut times = millis(0..101);
    times[19] = 0.0193;
    let input = seven(&times);
    fails(
        &[
            ("E.DAT", &terms("ERTERM009.DAT")),
            ("in.txt", input.as_bytes()),
        ],
        "naplab",
        &["--errors", "E.DAT", "--input", "in.txt", "-o", "out.csv"],
        "in.txt:21: time 0.0193 s is 1.3 sample intervals after the previous sample at 0.018 s",
        "not uniformly sampled",
    );
    // A stamp between two samples: half an interval.
    let mut times = millis(0..101);
    times.insert(5, 0.0045);
    let input = seven(&times);
    fails(
        &[
            ("E.DAT", &terms("ERTERM009.DAT")),
            ("in.txt", input.as_bytes()),
        ],
        "naplab",
        &["--errors", "E.DAT", "--input", "in.txt", "-o", "out.csv"],
        "in.txt:7: time 0.0045 s is 0.5 sample intervals",
        "not uniformly sampled",
    );
}

#[test]
fn naplab_takes_whole_missing_samples_with_a_warning() {
    // Samples 0.030 and 0.031 dropped: a gap of three intervals.
    let times: Vec<f64> = millis(0..101)
        .into_iter()
        .filter(|t| !(0.0295..0.0315).contains(t))
        .collect();
    let d = Dir::new();
    d.write("E.DAT", terms("ERTERM009.DAT"));
    d.write("in.txt", seven(&times));
    let r = d.run(
        "naplab",
        &["--errors", "E.DAT", "--input", "in.txt", "-o", "out.csv"],
    );
    r.ok();
    assert_eq!(
        r.stderr,
        "naplab: warning: in.txt:32: 2 samples missing between 0.029 s and 0.032 s (interval \
         0.001 s); interpolated across\n"
    );
    // Interpolated across: wdoty = 1000 t at the missing times too (a
    // line, which the cubic reproduces to rounding).
    let rows = csv_rows(&d.read("out.csv"));
    assert_eq!(rows.len(), 101);
    for row in &rows {
        let want = 1000.0 * row[0];
        assert!(
            (row[8] - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{row:?}"
        );
    }
}

// ---- an input is required (item 12) ----------------------------------------

#[test]
fn napfld_without_input_or_pulse_is_refused() {
    let r = refused(
        &[("c.coef", &coefficients())],
        "napfld",
        &["--coef", "c.coef", "-o", "out.csv"],
        None,
        2,
    );
    r.usage("no input: give --input FILE (a measured record) or at least one pulse");
}

// ---- calibration plans and fits (item 14) ----------------------------------

#[test]
fn napcal_plan_refuses_frequencies_at_or_above_nyquist() {
    let e = terms("ERTERM009.DAT");
    let r = refused(
        &[("E.DAT", &e)],
        "napcal",
        &["plan", "E.DAT", "--linear-hz", "100000", "--dir", "cal"],
        None,
        1,
    );
    r.fails(
        "napcal",
        "--linear-hz 100000 Hz is at or above the Nyquist frequency 500 Hz of --dt 0.001 s",
    );
    // Exactly at Nyquist every sample of the sine is zero.
    let r = refused(
        &[("E.DAT", &e)],
        "napcal",
        &["plan", "E.DAT", "--rotation-hz", "5,500", "--dir", "cal"],
        None,
        1,
    );
    r.fails(
        "napcal",
        "--rotation-hz 500 Hz is at or above the Nyquist frequency 500 Hz",
    );
    // A frequency of a test not run does not matter.
    let d = Dir::new();
    d.write("E.DAT", &e);
    d.run(
        "napcal",
        &[
            "plan",
            "E.DAT",
            "--tests",
            "1",
            "--linear-hz",
            "100000",
            "--dir",
            "cal",
        ],
    )
    .ok();
}

#[test]
fn napcal_fit_refuses_regressors_the_records_do_not_excite() {
    // Tests 3-6 excite no linear acceleration (gravity left out, axes
    // through the origin); three more records, a linear sine along each
    // axis at 1000 Hz sampled every 1 ms, hold only rounding (about 1e-13
    // g), which the group scaling of the fit blew up to full columns: it
    // reported AL10 = -5.7e-4 +- 1.5e-4 fitted to that noise.
    let d = Dir::new();
    d.write("E.DAT", terms("ERTERM009.DAT"));
    d.run(
        "napcal",
        &[
            "plan",
            "E.DAT",
            "--tests",
            "3,4,5,6",
            "--duration",
            "0.1",
            "--dir",
            "cal",
        ],
    )
    .ok();
    for axis in ["x", "y", "z"] {
        let flag = format!("--acc-{axis}");
        let out = format!("cal/alias-{axis}.csv");
        d.run(
            "naplab",
            &["--errors", "E.DAT", &flag, "sine:10,1000", "-o", &out],
        )
        .quiet_ok();
    }
    let before = d.listing();
    let r = d.run(
        "napcal",
        &[
            "fit",
            "--manifest",
            "cal/manifest.txt",
            "cal/alias-x.csv",
            "cal/alias-y.csv",
            "cal/alias-z.csv",
            "-o",
            "fit.coef",
        ],
    );
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr
            .starts_with("napcal: the records do not excite 3 of the regressors"),
        "{}",
        r.stderr
    );
    for term in ["ax (RMS ", "ay (RMS ", "az (RMS "] {
        assert!(r.stderr.contains(term), "{term}: {}", r.stderr);
    }
    assert!(r.stderr.contains("AL10 BL10 CL10"), "{}", r.stderr);
    assert_eq!(d.listing(), before, "no coefficient file");
}

#[test]
fn napcal_per_record_deviations_of_noiseless_records_are_exact() {
    let d = Dir::new();
    d.write("E.DAT", terms("ERTERM004.DAT"));
    d.run(
        "napcal",
        &["plan", "E.DAT", "--duration", "0.1", "--dir", "cal"],
    )
    .ok();
    d.run(
        "napcal",
        &[
            "fit",
            "--manifest",
            "cal/manifest.txt",
            "-o",
            "fit.coef",
            "--report",
            "fit.txt",
            "--per-record",
        ],
    )
    .ok();
    let report = d.read("fit.txt");
    let rows: Vec<&str> = report
        .lines()
        .skip_while(|l| !l.starts_with("coef   record"))
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .collect();
    assert!(rows.len() > 100, "{report}");
    for row in rows {
        assert!(row.ends_with(" exact"), "a ratio of rounding errors: {row}");
    }
}

// ---- smaller ones (item 15) ------------------------------------------------

/// ERTERM009 with its header line replaced by `header`.
fn with_header(header: &str) -> Vec<u8> {
    let text = String::from_utf8(terms("ERTERM009.DAT")).unwrap();
    let mut done = false;
    let lines: Vec<&str> = text
        .lines()
        .map(|l| {
            if !done && l.starts_with("0,0.001,0.1,1.5") {
                done = true;
                header
            } else {
                l
            }
        })
        .collect();
    assert!(done);
    (lines.join("\n") + "\n").into_bytes()
}

#[test]
fn creatmat_refuses_ftime_before_stime_with_its_line() {
    let bad = with_header("0.1,0.001,0.05,1.5");
    let line = String::from_utf8(bad.clone())
        .unwrap()
        .lines()
        .position(|l| l.starts_with("0.1,0.001"))
        .unwrap()
        + 1;
    fails(
        &[("E.DAT", &bad)],
        "creatmat",
        &["E.DAT", "-o", "out.coef"],
        &format!("E.DAT:{line}: expected FTIME >= STIME, found FTIME 0.05 before STIME 0.1"),
        "",
    );
    // naplab reads the same file and says the same.
    fails(
        &[("E.DAT", &bad)],
        "naplab",
        &["--errors", "E.DAT", "--wdot-x", "const:1", "-o", "out.csv"],
        &format!("E.DAT:{line}: expected FTIME >= STIME"),
        "",
    );
}

#[test]
fn a_dtime_longer_than_the_run_is_said() {
    let d = Dir::new();
    d.write("E.DAT", with_header("0,0.5,0.1,1.5"));
    let r = d.run("creatmat", &["E.DAT", "-o", "c.coef"]);
    r.ok();
    assert_eq!(
        r.stderr,
        "creatmat: warning: E.DAT: DTIME 0.5 s is longer than the run from STIME 0 s to FTIME \
         0.1 s: its default run holds one sample\n"
    );
    let r = d.run(
        "naplab",
        &["--errors", "E.DAT", "--wdot-x", "const:1", "-o", "lab.csv"],
    );
    r.ok();
    assert_eq!(
        r.stderr,
        "naplab: warning: E.DAT: the step 0.5 s (DTIME) is longer than the run from 0 s to \
         0.1 s: one sample only\n"
    );
    assert_eq!(csv_rows(&d.read("lab.csv")).len(), 1);
}

#[test]
fn two_inputs_on_stdin_are_refused_before_reading() {
    let c = coefficients();
    let r = refused(
        &[],
        "napfld",
        &["--coef", "-", "--input", "-", "-o", "out.csv"],
        Some(&c),
        1,
    );
    r.fails(
        "napfld",
        "--coef and --input both read stdin (`-`), which holds one input: give one of them as a \
         file",
    );
    let e = terms("ERTERM009.DAT");
    let r = refused(
        &[],
        "naplab",
        &["--errors", "-", "--input", "-", "-o", "out.csv"],
        Some(&e),
        1,
    );
    r.fails("naplab", "--errors and --input both read stdin");
}

#[test]
fn napcal_fit_refuses_a_test_outside_table_3_1_and_a_record_twice() {
    let lab = lab_trace();
    let manifest = "run,test,description,frequency_hz,file\n\
                    a,1a,static,0,a.csv\n\
                    b,9z,static,0,b.csv\n";
    fails(
        &[
            ("m.txt", manifest.as_bytes()),
            ("a.csv", &lab),
            ("b.csv", &lab),
        ],
        "napcal",
        &["fit", "--manifest", "m.txt", "-o", "fit.coef"],
        "m.txt:3: expected a Table 3-1 test 1a .. 6c",
        "found \"9z\"",
    );
    let manifest = "run,test,description,frequency_hz,file\n\
                    a,1a,static,0,a.csv\n\
                    b,1b,static,0,a.csv\n";
    fails(
        &[("m.txt", manifest.as_bytes()), ("a.csv", &lab)],
        "napcal",
        &["fit", "--manifest", "m.txt", "-o", "fit.coef"],
        "m.txt:3: expected each record once, found \"a.csv\" again (first on line 2)",
        "",
    );
    // The same file under two names, on the command line and in the
    // manifest.
    let manifest = "run,test,description,frequency_hz,file\na,1a,static,0,a.csv\n";
    fails(
        &[("m.txt", manifest.as_bytes()), ("a.csv", &lab)],
        "napcal",
        &["fit", "./a.csv", "--manifest", "m.txt", "-o", "fit.coef"],
        "a.csv is the same record as ./a.csv: give each record once",
        "",
    );
}

// ---- a file given to the wrong tool (item 16) ------------------------------

/// A file, its bytes, the tool it is given to, its arguments, how the
/// message starts and the hint it ends with.
type WrongTool<'a> = (&'a str, &'a [u8], &'a str, &'a [&'a str], &'a str, &'a str);

#[test]
fn a_file_for_another_tool_is_named_with_the_tool_that_reads_it() {
    let c = coefficients();
    let e = terms("ERTERM009.DAT");
    let uds = fs::read(testdata("uds/nap_IEEE.uds")).unwrap();
    let lab = lab_trace();
    let iso = fs::read(testdata("series/T01/Channel/T01.001")).unwrap();
    let cases: [WrongTool; 7] = [
        (
            "c.coef",
            &c,
            "creatmat",
            &["c.coef", "-o", "out.coef"],
            "c.coef:5: expected R1 > 0, found 0",
            "; this looks like a coefficient file; napfld --coef reads it",
        ),
        (
            "E.DAT",
            &e,
            "napfld",
            &["--coef", "E.DAT", "--wdot-x", "const:1", "-o", "out.csv"],
            "E.DAT:11: ",
            "; this looks like an error-term file; creatmat, naplab --errors and napcal plan \
             read it",
        ),
        (
            "a.uds",
            &uds,
            "napfld",
            &["--coef", "c.coef", "--input", "a.uds", "-o", "out.csv"],
            "a.uds:1: expected text, found bytes that are not valid UTF-8",
            "; this looks like a UDS-1992 file; uds2ascii reads it, and expfile and nap9 take \
             it as a channel",
        ),
        (
            "one.txt",
            b"1.5\n2.5\n3.5\n",
            "napfld",
            &["--coef", "c.coef", "--input", "one.txt", "-o", "out.csv"],
            "one.txt:1: expected 7 numbers",
            "; this looks like an ASCII channel; expfile and nap9 read it",
        ),
        (
            "in.txt",
            b"0 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n",
            "conv",
            &["--param", "rx", "in.txt", "-o", "out.csv"],
            "in.txt:1: expected a trace",
            "; this looks like a 7-column experimental file; napfld --input and naplab --input \
             read it",
        ),
        (
            "lab.csv",
            &lab,
            "creatmat",
            &["lab.csv", "-o", "out.coef"],
            "lab.csv:1: ",
            "; this looks like a trace (csv layout); conv, napfld --input, naplab --input and \
             napcal fit read it",
        ),
        (
            "T01.001",
            &iso,
            "naplab",
            &["--errors", "E.DAT", "--input", "T01.001", "-o", "out.csv"],
            "T01.001:1: ",
            "; this looks like an ISO-MME file",
        ),
    ];
    for (file, bytes, tool, args, starts, hint) in cases {
        let mut files: Vec<(&str, &[u8])> = vec![(file, bytes)];
        if tool == "napfld" && file != "c.coef" && file != "E.DAT" {
            files.push(("c.coef", &c));
        }
        if tool == "naplab" {
            files.push(("E.DAT", &e));
        }
        fails(&files, tool, args, starts, hint);
    }
    // A file of the right kind gets no hint, whatever is wrong with it.
    let msg = fails(
        &[
            ("in.txt", b"0 1 2 3 4 5 6\n0.001 1 2 3 4 5\n"),
            ("c.coef", &c),
        ],
        "napfld",
        &["--coef", "c.coef", "--input", "in.txt", "-o", "out.csv"],
        "in.txt:2: expected 7 numbers",
        "",
    );
    assert!(!msg.contains("looks like"), "{msg}");
}

// ---- messages (item 17) ----------------------------------------------------

#[test]
fn a_number_beyond_sense_is_quoted_short() {
    let bad = with_header("0,-1e300,0.1,1.5");
    let msg = fails(
        &[("E.DAT", &bad)],
        "creatmat",
        &["E.DAT", "-o", "out.coef"],
        "E.DAT:",
        "expected DTIME > 0, found -1e300\n",
    );
    assert!(msg.len() < 100, "{msg}");
    let input = "0 1 2 3 4 5 6\n1e300 1 2 3 4 5 6\n1 1 2 3 4 5 6\n";
    let msg = fails(
        &[
            ("E.DAT", &terms("ERTERM009.DAT")),
            ("in.txt", input.as_bytes()),
        ],
        "naplab",
        &["--errors", "E.DAT", "--input", "in.txt", "-o", "out.csv"],
        "in.txt:",
        "1e300",
    );
    assert!(msg.len() < 300, "{msg}");
}

#[test]
fn napfld_range_errors_name_the_records_own_ends() {
    let lab = lab_trace();
    let c = coefficients();
    let files: [(&str, &[u8]); 2] = [("lab.csv", &lab), ("c.coef", &c)];
    // Beyond the end: the record's last sample and the run's end as given,
    // not the window's first sample or an RK4 stage's time (0.1005 s).
    for end in ["0.2", "5"] {
        let msg = format!(
            "lab.csv: the record ends at 0.1 s, before the run's end time {end} s; give --end 0.1 \
             or earlier"
        );
        fails(
            &files,
            "napfld",
            &[
                "--coef", "c.coef", "--input", "lab.csv", "--end", end, "-o", "out.csv",
            ],
            &msg,
            &format!("{msg}\n"),
        );
    }
    // Before the start: the record's first sample, not "(0 .. 0.003)".
    let msg = fails(
        &files,
        "napfld",
        &[
            "--coef", "c.coef", "--input", "lab.csv", "--start", "-0.5", "-o", "out.csv",
        ],
        "lab.csv: time -0.5 s lies before the record's first sample at 0 s; give --start 0 or \
         later",
        "",
    );
    assert!(!msg.contains(".."), "{msg}");
}

#[test]
fn a_column_out_of_order_is_named_however_far_along_the_header() {
    let lab = String::from_utf8(lab_trace()).unwrap();
    let swapped = lab.replacen("qdotx,qdoty", "qdoty,qdotx", 1);
    fails(
        &[("lab.csv", swapped.as_bytes()), ("c.coef", &coefficients())],
        "napfld",
        &["--coef", "c.coef", "--input", "lab.csv", "-o", "out.csv"],
        "lab.csv:1: expected the label line time,wx,",
        "found \"qdoty\" as column 11, where qdotx belongs",
    );
}

#[test]
fn an_unreadable_input_is_said_once() {
    let d = Dir::new();
    d.write("E.DAT", terms("ERTERM009.DAT"));
    fs::create_dir(d.join("d")).unwrap();
    let r = d.run(
        "naplab",
        &["--errors", "E.DAT", "--input", "d", "-o", "out.csv"],
    );
    r.fails("naplab", "d: is a directory, not a file");
    assert_eq!(
        r.stderr.matches("is a directory").count(),
        1,
        "{}",
        r.stderr
    );
    assert_eq!(d.listing(), ["E.DAT", "d"]);
}

// ---- flag hints (item 18) --------------------------------------------------

#[test]
fn flags_of_another_tool_get_a_tip_that_helps() {
    let cases: [(&str, &[&str], &str, &str); 7] = [
        (
            "napcal",
            &["fit", "--records", "a.csv"],
            "tip: the records are napcal fit's arguments",
            "similar argument exists: '--report'",
        ),
        (
            "napcal",
            &["plan", "E.DAT", "--noise-linear", "1"],
            "tip: the noise of the linear channels is --noise G",
            "'--noise-angular'",
        ),
        (
            "creatmat",
            &["--errors", "E.DAT"],
            "tip: the error-term file is creatmat's argument: creatmat ERRFILE -o FILE",
            "-- --errors",
        ),
        (
            "conv",
            &["--input", "lab.csv", "--param", "rx"],
            "tip: the trace file is conv's argument: conv --param NAME FILE",
            "-- --input",
        ),
        (
            "naplab",
            &["--errors", "E.DAT", "--coef", "c.coef"],
            "tip: naplab builds its coefficients from the error terms: --errors ERRFILE",
            "similar argument",
        ),
        (
            "napfld",
            &["--errors", "E.DAT"],
            "tip: napfld reads coefficients, not error terms: --coef FILE",
            "similar argument",
        ),
        (
            "napcal",
            &["plan", "E.DAT", "-o", "x"],
            "tip: napcal plan writes its records and manifest.txt into --dir DIR",
            "-- -o",
        ),
    ];
    for (tool, args, tip, not) in cases {
        let r = refused(&[], tool, args, None, 2);
        assert!(r.stderr.contains(tip), "{tool} {args:?}:\n{}", r.stderr);
        assert!(!r.stderr.contains(not), "{tool} {args:?}:\n{}", r.stderr);
        assert!(
            r.stderr.contains(&format!("Usage: {tool} ")),
            "{tool} {args:?}:\n{}",
            r.stderr
        );
    }
}

#[test]
fn value_names_are_taken_in_any_case() {
    let d = Dir::new();
    d.write("E.DAT", terms("ERTERM009.DAT"));
    let lower = d.run(
        "naplab",
        &[
            "--errors", "E.DAT", "--wdot-x", "const:1", "--format", "report", "--model", "exact",
        ],
    );
    let upper = d.run(
        "naplab",
        &[
            "--errors", "E.DAT", "--wdot-x", "const:1", "--format", "Report", "--model", "EXACT",
        ],
    );
    lower.quiet_ok();
    upper.quiet_ok();
    assert_eq!(lower.stdout, upper.stdout);
}

// ---- help (item 21) --------------------------------------------------------

#[test]
fn napfld_help_says_omega0_defaults_to_rest() {
    for tool in ["napfld", "naplab"] {
        let d = Dir::new();
        let r = d.run(tool, &["--help"]);
        r.quiet_ok();
        let help = r.out();
        let at = help.find("--omega0").unwrap();
        let entry = &help[at..help[at..].find("\n  -").map_or(help.len(), |e| at + e)];
        assert!(
            entry.contains("[default: 0,0,0, at rest]"),
            "{tool}:\n{entry}"
        );
    }
}
