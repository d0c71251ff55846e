//! Malformed and hostile inputs to every tool (creatmat, naplab, napfld,
//! conv, expfile; uds2ascii has its own suite). Each must fail cleanly: a
//! non-zero exit (1 for data, 2 for usage), one line on stderr that starts
//! with `<tool>: ` and names the file and line where there is one, no
//! panic, and no file left behind: neither the `-o` output nor a stray
//! `.nap-*.tmp` (the directory listing is compared before and after).

use crate::common;
use crate::common::{erterm, Dir, Run, TEST6};

/// Longer than any reader accepts (nap_io::numbers::MAX_LINE is 1 MiB).
const HUGE: usize = (1 << 20) + 100;

/// A directory holding the good inputs the hostile ones are mixed with:
/// `E.DAT` (ERTERM009), its coefficients `E.coef`, the naplab run of Test 6
/// `lab.csv` (and `lab.rep` in the report layout), a 7-column `exp.dat`, a
/// channel `ch.txt`, a directory `d`.
fn setup() -> Dir {
    let dir = Dir::new();
    dir.write("E.DAT", std::fs::read(erterm("ERTERM009.DAT")).unwrap());
    dir.run("creatmat", &["E.DAT", "-o", "E.coef"]).quiet_ok();
    for (format, out) in [("csv", "lab.csv"), ("report", "lab.rep")] {
        let mut args = TEST6.to_vec();
        args.extend(["--format", format, "-o", out]);
        dir.run("naplab", &args).quiet_ok();
    }
    let exp: String = (0..200)
        .map(|i| format!("{} 1 2 3 4 5 6\n", i as f64 / 1000.0))
        .collect();
    dir.write("exp.dat", exp);
    dir.write("ch.txt", "1 2 3 4 5 6\n7 8\n");
    std::fs::create_dir(dir.join("d")).unwrap();
    dir
}

/// `lab.csv` with its line `line` (1-based) replaced by `text`.
fn lab_with(dir: &Dir, line: usize, text: &str) -> String {
    let mut l: Vec<String> = dir.read("lab.csv").lines().map(String::from).collect();
    l[line - 1] = text.to_string();
    l.join("\n") + "\n"
}

/// The clean error-term rows of `E.DAT`: header then nine rows.
fn erterm_rows(dir: &Dir) -> Vec<String> {
    dir.read("E.DAT")
        .lines()
        .filter(|l| !(l.trim().is_empty() || l.starts_with('#') || l.starts_with('*')))
        .map(String::from)
        .collect()
}

/// Bytes that are no text: invalid UTF-8 from the first byte, NULs, no
/// newline for a while.
fn garbage() -> Vec<u8> {
    (0..4096u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 24) as u8 | 0x80)
        .collect()
}

/// Runs `tool args` in `dir`, then checks that the directory holds exactly
/// what it held before.
fn run_clean(dir: &Dir, tool: &str, args: &[&str]) -> Run {
    let before = dir.listing();
    let r = dir.run(tool, args);
    assert_eq!(dir.listing(), before, "{tool} {args:?} left files behind");
    r
}

/// Asserts a clean data failure of `tool args` starting `<tool>: prefix`.
#[track_caller]
fn fails(dir: &Dir, tool: &str, args: &[&str], prefix: &str) {
    run_clean(dir, tool, args).fails(tool, prefix);
}

/// Asserts a clean usage failure (exit 2) about `token`.
#[track_caller]
fn usage(dir: &Dir, tool: &str, args: &[&str], token: &str) {
    run_clean(dir, tool, args).usage(token);
}

// ---- creatmat -------------------------------------------------------------

#[test]
fn creatmat_empty_error_file() {
    let dir = setup();
    dir.write("empty.DAT", "");
    fails(
        &dir,
        "creatmat",
        &["empty.DAT", "-o", "out.coef"],
        "empty.DAT:1: expected the header line STIME, DTIME, FTIME, R, found end of file",
    );
}

#[test]
fn creatmat_binary_garbage() {
    let dir = setup();
    dir.write("bin.DAT", garbage());
    fails(
        &dir,
        "creatmat",
        &["bin.DAT", "-o", "out.coef"],
        "bin.DAT:1: expected text, found bytes that are not valid UTF-8",
    );
}

#[test]
fn creatmat_header_only() {
    let dir = setup();
    dir.write("hdr.DAT", "0,0.001,0.1,1.5\n");
    fails(
        &dir,
        "creatmat",
        &["hdr.DAT", "-o", "out.coef"],
        "hdr.DAT:1: expected 9 error rows, found 0",
    );
}

#[test]
fn creatmat_ragged_row() {
    let dir = setup();
    let mut rows = erterm_rows(&dir);
    rows[3] = "0,0,0,0,.34,.34".into();
    dir.write("rag.DAT", rows.join("\n"));
    fails(
        &dir,
        "creatmat",
        &["rag.DAT", "-o", "out.coef"],
        "rag.DAT:4: expected 7 numbers (E030 E031 E032 E033 S031 S032 S033), found 6",
    );
}

#[test]
fn creatmat_tenth_row() {
    let dir = setup();
    let mut rows = erterm_rows(&dir);
    rows.push("0,0,0,0,0,0,0".into());
    dir.write("ten.DAT", rows.join("\n"));
    fails(
        &dir,
        "creatmat",
        &["ten.DAT", "-o", "out.coef"],
        "ten.DAT:11: expected only comments after the nine error rows, found a tenth row",
    );
}

#[test]
fn creatmat_nan_and_inf_in_a_row() {
    let dir = setup();
    for (bad, what) in [("NaN", "a finite number"), ("-inf", "a finite number")] {
        let mut rows = erterm_rows(&dir);
        rows[2] = format!("0,{bad},0,0,.34,0,.29");
        dir.write("nan.DAT", rows.join("\n"));
        fails(
            &dir,
            "creatmat",
            &["nan.DAT", "-o", "out.coef"],
            &format!("nan.DAT:3: field 2: expected {what}, found \"{bad}\""),
        );
    }
}

#[test]
fn creatmat_number_beyond_f64() {
    let dir = setup();
    let mut rows = erterm_rows(&dir);
    rows[0] = "0,0.001,0.1,1e400".into();
    dir.write("big.DAT", rows.join("\n"));
    fails(
        &dir,
        "creatmat",
        &["big.DAT", "-o", "out.coef"],
        "big.DAT:1: field 4: expected a number within the range of f64, found \"1e400\"",
    );
}

#[test]
fn creatmat_zero_moment_arm() {
    let dir = setup();
    let mut rows = erterm_rows(&dir);
    rows[0] = "0,0.001,0.1,0".into();
    dir.write("r0.DAT", rows.join("\n"));
    fails(
        &dir,
        "creatmat",
        &["r0.DAT", "-o", "out.coef"],
        "r0.DAT:1: expected R > 0, found 0",
    );
}

#[test]
fn creatmat_singular_matrix_is_a_numeric_error() {
    let dir = setup();
    let mut rows = erterm_rows(&dir);
    // Sensor 01 with a scale factor of -100 %: it reads nothing.
    rows[1] = "0,-1,0,0,0,.34,.29".into();
    dir.write("sing.DAT", rows.join("\n"));
    fails(
        &dir,
        "creatmat",
        &["sing.DAT", "-o", "out.coef"],
        "sing.DAT: cannot build the field matrices: [A+I] is singular",
    );
}

#[test]
fn creatmat_huge_line() {
    let dir = setup();
    dir.write("long.DAT", "1".repeat(HUGE));
    fails(
        &dir,
        "creatmat",
        &["long.DAT", "-o", "out.coef"],
        "long.DAT:1: expected a line of at most 1048576 bytes",
    );
}

#[test]
fn creatmat_input_is_a_directory() {
    let dir = setup();
    fails(
        &dir,
        "creatmat",
        &["d", "-o", "out.coef"],
        "d: is a directory, not a file",
    );
}

#[test]
fn creatmat_missing_file() {
    let dir = setup();
    fails(
        &dir,
        "creatmat",
        &["nope.DAT", "-o", "out.coef"],
        "nope.DAT: No such file",
    );
}

#[test]
fn creatmat_output_in_a_missing_directory() {
    let dir = setup();
    fails(
        &dir,
        "creatmat",
        &["E.DAT", "-o", "nodir/out.coef"],
        "cannot create",
    );
}

#[test]
fn creatmat_unknown_flag() {
    let dir = setup();
    usage(&dir, "creatmat", &["E.DAT", "--bogus"], "--bogus");
    usage(&dir, "creatmat", &["E.DAT", "--model", "best"], "best");
}

// ---- naplab ---------------------------------------------------------------

#[test]
fn naplab_unknown_pulse_spec_is_a_usage_error() {
    let dir = setup();
    usage(
        &dir,
        "naplab",
        &["--errors", "E.DAT", "--wdot-x", "square:1,2"],
        "square",
    );
}

#[test]
fn naplab_unknown_pulse_spec() {
    let dir = setup();
    for (spec, why) in [
        ("square:1,2", "unknown pulse kind 'square'"),
        ("halfsine:1", "halfsine takes two numbers"),
        ("halfsine:1,nan", ""),
    ] {
        let r = run_clean(
            &dir,
            "naplab",
            &["--errors", "E.DAT", "--acc-z", spec, "-o", "out.csv"],
        );
        // A bad spec is a usage error (clap's own message, exit 2).
        assert_eq!(r.code, 2, "{spec}");
        assert!(
            r.stderr
                .contains(&format!("bad pulse spec '{spec}': {why}")),
            "{}",
            r.stderr
        );
    }
}

#[test]
fn naplab_input_repeated_time() {
    let dir = setup();
    dir.write(
        "rep.dat",
        "0 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n",
    );
    fails(
        &dir,
        "naplab",
        &["--errors", "E.DAT", "--input", "rep.dat", "-o", "out.csv"],
        "rep.dat:3: time 0.001 does not increase (previous 0.001)",
    );
}

#[test]
fn naplab_input_decreasing_time() {
    let dir = setup();
    dir.write(
        "dec.dat",
        "# t falls\n0.002 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n",
    );
    fails(
        &dir,
        "naplab",
        &["--errors", "E.DAT", "--input", "dec.dat", "-o", "out.csv"],
        "dec.dat:3: time 0.001 does not increase (previous 0.002)",
    );
}

#[test]
fn naplab_input_ragged_rows() {
    let dir = setup();
    dir.write("rag.dat", "0 1 2 3 4 5 6\n0.001 1 2 3 4 5\n");
    fails(
        &dir,
        "naplab",
        &["--errors", "E.DAT", "--input", "rag.dat", "-o", "out.csv"],
        "rag.dat:2: expected 7 numbers (t ax ay az wdotx wdoty wdotz), found 6",
    );
}

#[test]
fn naplab_input_of_the_wrong_kind() {
    let dir = setup();
    // An error-term file given as the experimental input.
    fails(
        &dir,
        "naplab",
        &["--errors", "E.DAT", "--input", "E.DAT", "-o", "out.csv"],
        "E.DAT:11: expected 7 numbers (t ax ay az wdotx wdoty wdotz), found 4",
    );
}

#[test]
fn naplab_errors_of_the_wrong_kind() {
    let dir = setup();
    // A trace given as the error-term file.
    fails(
        &dir,
        "naplab",
        &[
            "--errors",
            "lab.csv",
            "--wdot-x",
            "halfsine:1,0.1",
            "-o",
            "out.csv",
        ],
        "lab.csv:1: field 1: expected a number, found \"time\"",
    );
}

#[test]
fn naplab_input_header_only() {
    let dir = setup();
    let header = dir.read("lab.csv").lines().next().unwrap().to_string();
    dir.write("hdr.csv", header + "\n");
    fails(
        &dir,
        "naplab",
        &["--errors", "E.DAT", "--input", "hdr.csv", "-o", "out.csv"],
        "hdr.csv: the record holds no samples",
    );
}

#[test]
fn naplab_zero_or_negative_dt() {
    let dir = setup();
    for dt in ["--dt=0", "--dt=-0.001", "--dt=nan", "--dt=inf"] {
        usage(
            &dir,
            "naplab",
            &[
                "--errors",
                "E.DAT",
                "--wdot-x",
                "halfsine:1,0.1",
                dt,
                "-o",
                "o.csv",
            ],
            &dt[5..],
        );
    }
}

#[test]
fn naplab_end_before_start() {
    let dir = setup();
    fails(
        &dir,
        "naplab",
        &[
            "--errors", "E.DAT", "--start", "0.1", "--end", "0", "-o", "out.csv",
        ],
        "the end time 0 lies before the start time 0.1",
    );
}

#[test]
fn naplab_input_is_a_directory() {
    let dir = setup();
    fails(
        &dir,
        "naplab",
        &["--errors", "E.DAT", "--input", "d", "-o", "out.csv"],
        // As napfld says it: the record is opened on its reader's thread.
        "d: is a directory, not a file",
    );
}

#[test]
fn naplab_output_in_a_missing_directory() {
    let dir = setup();
    fails(
        &dir,
        "naplab",
        &[
            "--errors",
            "E.DAT",
            "--input",
            "exp.dat",
            "-o",
            "nodir/out.csv",
        ],
        "cannot create",
    );
}

#[test]
fn naplab_unknown_flag_and_format() {
    let dir = setup();
    usage(&dir, "naplab", &["--errors", "E.DAT", "--bogus"], "--bogus");
    usage(
        &dir,
        "naplab",
        &["--errors", "E.DAT", "--format", "xml"],
        "xml",
    );
    usage(
        &dir,
        "naplab",
        &["--errors", "E.DAT", "--omega0", "1,2"],
        "WX,WY,WZ",
    );
}

// ---- napfld ---------------------------------------------------------------

#[test]
fn napfld_empty_coefficient_file() {
    let dir = setup();
    dir.write("empty.coef", "");
    fails(
        &dir,
        "napfld",
        &[
            "--coef",
            "empty.coef",
            "--input",
            "lab.csv",
            "-o",
            "out.csv",
        ],
        "empty.coef:1: expected block [A+I], found end of file",
    );
}

#[test]
fn napfld_coefficients_of_the_wrong_kind() {
    let dir = setup();
    fails(
        &dir,
        "napfld",
        &["--coef", "E.DAT", "--input", "lab.csv", "-o", "out.csv"],
        "E.DAT:11: expected a block label",
    );
}

#[test]
fn napfld_tampered_c_block() {
    let dir = setup();
    let coef = dir
        .read("E.coef")
        .replacen("0.0 -0.29 0.34", "0.0 -0.30 0.34", 1);
    assert_ne!(coef, dir.read("E.coef"));
    dir.write("bad.coef", coef);
    fails(
        &dir,
        "napfld",
        &["--coef", "bad.coef", "--input", "lab.csv", "-o", "out.csv"],
        "bad.coef:",
    );
    let r = run_clean(
        &dir,
        "napfld",
        &["--coef", "bad.coef", "--input", "lab.csv"],
    );
    assert!(r.stderr.contains("[C] disagrees"), "{}", r.stderr);
}

#[test]
fn napfld_input_binary_garbage() {
    let dir = setup();
    dir.write("bin.csv", garbage());
    fails(
        &dir,
        "napfld",
        &["--coef", "E.coef", "--input", "bin.csv", "-o", "out.csv"],
        "bin.csv:1: expected text, found bytes that are not valid UTF-8",
    );
}

#[test]
fn napfld_input_nan_inf_and_1e400_in_a_trace() {
    let dir = setup();
    let good = dir.read("lab.csv");
    let row = good.lines().nth(5).unwrap().to_string();
    for (bad, what) in [
        ("NaN", "a finite number"),
        ("inf", "a finite number"),
        ("1e400", "a number within the range of f64"),
    ] {
        let mut fields: Vec<&str> = row.split(',').collect();
        fields[12] = bad;
        dir.write("bad.csv", lab_with(&dir, 6, &fields.join(",")));
        fails(
            &dir,
            "napfld",
            &["--coef", "E.coef", "--input", "bad.csv", "-o", "out.csv"],
            &format!("bad.csv:6: field 13: expected {what}, found \"{bad}\""),
        );
    }
}

#[test]
fn napfld_input_huge_line() {
    let dir = setup();
    let mut text = dir.read("exp.dat");
    text.push_str(&"7".repeat(HUGE));
    dir.write("long.dat", text);
    fails(
        &dir,
        "napfld",
        &["--coef", "E.coef", "--input", "long.dat", "-o", "out.csv"],
        "long.dat:201: expected a line of at most 1048576 bytes",
    );
}

#[test]
fn napfld_input_header_only() {
    let dir = setup();
    let header = dir.read("lab.csv").lines().next().unwrap().to_string();
    dir.write("hdr.csv", header + "\n");
    fails(
        &dir,
        "napfld",
        &["--coef", "E.coef", "--input", "hdr.csv", "-o", "out.csv"],
        "hdr.csv: the record holds no samples",
    );
}

#[test]
fn napfld_input_one_sample_without_dt() {
    let dir = setup();
    dir.write("one.dat", "0 1 2 3 4 5 6\n");
    fails(
        &dir,
        "napfld",
        &["--coef", "E.coef", "--input", "one.dat", "-o", "out.csv"],
        "one.dat: one sample only; give --dt",
    );
}

#[test]
fn napfld_trace_with_repeated_time() {
    let dir = setup();
    let third = dir.read("lab.csv").lines().nth(2).unwrap().to_string();
    dir.write("rep.csv", lab_with(&dir, 4, &third));
    fails(
        &dir,
        "napfld",
        &["--coef", "E.coef", "--input", "rep.csv", "-o", "out.csv"],
        "rep.csv:4: time 0.001 does not increase (previous 0.001)",
    );
}

#[test]
fn napfld_row_of_the_wrong_kind_in_a_report_trace() {
    let dir = setup();
    // The report layout's TIME line given six numbers.
    let rep = dir.read("lab.rep");
    let mut l: Vec<&str> = rep.lines().collect();
    let time_line = 16; // 0-based: label line, values, 9 rows, blank, 4 labels
    assert_eq!(l[time_line].trim(), "0.0");
    l[time_line] = " 0.0 0.0 0.0 0.0 0.0 0.0";
    dir.write("bad.rep", l.join("\n"));
    fails(
        &dir,
        "napfld",
        &["--coef", "E.coef", "--input", "bad.rep", "-o", "out.csv"],
        "bad.rep:17: expected 1 number (TIME), found 6",
    );
}

#[test]
fn napfld_output_in_a_missing_directory() {
    let dir = setup();
    fails(
        &dir,
        "napfld",
        &[
            "--coef",
            "E.coef",
            "--input",
            "lab.csv",
            "-o",
            "nodir/out.csv",
        ],
        "cannot create",
    );
}

#[test]
fn napfld_unknown_method_and_flags() {
    let dir = setup();
    usage(
        &dir,
        "napfld",
        &["--coef", "E.coef", "--input", "lab.csv", "--method", "rk45"],
        "rk45",
    );
    usage(
        &dir,
        "napfld",
        &[
            "--coef", "E.coef", "--input", "lab.csv", "--wdot-x", "const:1",
        ],
        "--wdot-x",
    );
}

// ---- conv -----------------------------------------------------------------

#[test]
fn conv_empty_file() {
    let dir = setup();
    dir.write("empty.csv", "");
    fails(
        &dir,
        "conv",
        &["-p", "rx", "empty.csv", "-o", "out.csv"],
        "empty.csv:1: expected a trace",
    );
}

#[test]
fn conv_header_only() {
    let dir = setup();
    let header = dir.read("lab.csv").lines().next().unwrap().to_string();
    dir.write("hdr.csv", header + "\n");
    let r = run_clean(&dir, "conv", &["-p", "rx", "hdr.csv", "-o", "out.csv"]);
    r.fails("conv", "hdr.csv: the trace has a header but no samples");
    // Not even the header on stdout.
    let r = run_clean(&dir, "conv", &["-p", "rx", "hdr.csv"]);
    assert!(r.stdout.is_empty());
}

#[test]
fn conv_ragged_row() {
    let dir = setup();
    dir.write("rag.csv", lab_with(&dir, 3, "0.001,1,2,3"));
    fails(
        &dir,
        "conv",
        &["-p", "rx", "rag.csv", "-o", "out.csv"],
        "rag.csv:3: expected 16 numbers (time,wx,wy,wz,rx,",
    );
}

#[test]
fn conv_seven_column_file_is_not_a_trace() {
    let dir = setup();
    fails(
        &dir,
        "conv",
        &["-p", "rx", "exp.dat", "-o", "out.csv"],
        "exp.dat:1: expected a trace",
    );
}

#[test]
fn conv_report_trace_cut_inside_a_sample() {
    let dir = setup();
    let rep = dir.read("lab.rep");
    let l: Vec<&str> = rep.lines().collect();
    // Header (16 lines), two samples and the first two lines of a third.
    dir.write("cut.rep", l[..16 + 8 + 2].join("\n") + "\n");
    fails(
        &dir,
        "conv",
        &["-p", "rx", "cut.rep", "-o", "out.csv"],
        "cut.rep:26: expected the RX RY RZ WDOTX WDOTY WDOTZ line of the sample at time 0.002, \
         found end of file",
    );
}

#[test]
fn conv_non_increasing_time() {
    let dir = setup();
    let second = dir.read("lab.csv").lines().nth(1).unwrap().to_string();
    dir.write("back.csv", lab_with(&dir, 5, &second));
    fails(
        &dir,
        "conv",
        &["-p", "rx", "back.csv", "-o", "out.csv"],
        "back.csv:5: time 0 does not increase (previous 0.002)",
    );
}

#[test]
fn conv_nan_in_the_trace() {
    let dir = setup();
    let row = dir
        .read("lab.csv")
        .lines()
        .nth(2)
        .unwrap()
        .replacen(',', ",nan,", 1);
    dir.write("nan.csv", lab_with(&dir, 3, &row));
    fails(
        &dir,
        "conv",
        &["-p", "rx", "nan.csv", "-o", "out.csv"],
        "nan.csv:3: field 2: expected a finite number, found \"nan\"",
    );
}

#[test]
fn conv_binary_garbage_on_stdin() {
    let dir = setup();
    let before = dir.listing();
    let r = dir.run_stdin("conv", &["-p", "rx", "-o", "out.csv"], Some(&garbage()));
    assert_eq!(dir.listing(), before);
    r.fails("conv", "<stdin>:1: expected text");
}

#[test]
fn conv_input_is_a_directory() {
    let dir = setup();
    fails(
        &dir,
        "conv",
        &["-p", "rx", "d", "-o", "out.csv"],
        "cannot open d: is a directory, not a file",
    );
}

#[test]
fn conv_missing_file() {
    let dir = setup();
    fails(
        &dir,
        "conv",
        &["-p", "rx", "nope.csv", "-o", "out.csv"],
        "cannot open nope.csv: No such file",
    );
}

#[test]
fn conv_output_in_a_missing_directory() {
    let dir = setup();
    fails(
        &dir,
        "conv",
        &["-p", "rx", "lab.csv", "-o", "nodir/out.csv"],
        "cannot create nodir/out.csv: ",
    );
}

#[test]
fn conv_unknown_param_and_flag() {
    let dir = setup();
    usage(
        &dir,
        "conv",
        &["-p", "rdotx", "lab.csv", "-o", "o.csv"],
        "rdotx",
    );
    usage(&dir, "conv", &["-p", "rx", "--bogus", "lab.csv"], "--bogus");
}

// ---- expfile --------------------------------------------------------------

/// expfile on one linear ASCII channel `file`, every 1 ms, to `out.dat`
/// (its messages name the channel's role first).
fn expfile_fails(dir: &Dir, file: &str, prefix: &str) {
    fails(
        dir,
        "expfile",
        &["--dt", "0.001", "--qdotx", file, "-o", "out.dat"],
        &format!("--qdotx: {prefix}"),
    );
}

#[test]
fn expfile_empty_channel() {
    let dir = setup();
    dir.write("empty.txt", "\n# nothing\n\n");
    expfile_fails(
        &dir,
        "empty.txt",
        "empty.txt:3: expected the numbers of a channel, found end of file",
    );
}

#[test]
fn expfile_binary_channel() {
    let dir = setup();
    dir.write("bin.txt", garbage());
    expfile_fails(&dir, "bin.txt", "bin.txt:1: expected text");
}

#[test]
fn expfile_nan_inf_and_1e400_in_a_channel() {
    let dir = setup();
    for (bad, what) in [
        ("NaN", "a finite number"),
        ("+Infinity", "a finite number"),
        ("-1e400", "a number within the range of f64"),
        ("1.0.0", "a number"),
    ] {
        dir.write("bad.txt", format!("1 2 3 4 5 6\n7, 8, {bad}\n"));
        expfile_fails(
            &dir,
            "bad.txt",
            &format!("bad.txt:2: field 3: expected {what}, found \"{bad}\""),
        );
    }
}

#[test]
fn expfile_empty_field_between_commas() {
    let dir = setup();
    dir.write("gap.txt", "1,,2\n");
    expfile_fails(
        &dir,
        "gap.txt",
        "gap.txt:1: field 2: expected a number, found an empty field",
    );
}

#[test]
fn expfile_time_value_csv_is_not_a_channel() {
    let dir = setup();
    dir.write("tv.csv", "time,value\n0,1\n");
    expfile_fails(
        &dir,
        "tv.csv",
        "tv.csv has a header row of columns (time,value): give tv.csv:NAME (a column's header) \
         or tv.csv:#K (its number, 1-based)",
    );
}

#[test]
fn expfile_huge_line() {
    let dir = setup();
    dir.write("long.txt", format!("1 2\n{}\n", "9".repeat(HUGE)));
    expfile_fails(
        &dir,
        "long.txt",
        "long.txt:2: expected a line of at most 1048576 bytes",
    );
}

#[test]
fn expfile_overflow_when_converting_g() {
    let dir = setup();
    dir.write("big.txt", "1\n1e308\n");
    expfile_fails(
        &dir,
        "big.txt",
        "big.txt: sample 1: 1e308 g is beyond the range of f64 in in/s^2",
    );
}

#[test]
fn expfile_ascii_channels_without_dt() {
    let dir = setup();
    fails(
        &dir,
        "expfile",
        &["--qdotx", "ch.txt", "-o", "out.dat"],
        "no sample interval: ASCII channels carry none; give --dt",
    );
}

#[test]
fn expfile_channels_of_different_lengths() {
    let dir = setup();
    dir.write("seven.txt", "1\n2\n3\n4\n5\n6\n7\n");
    fails(
        &dir,
        "expfile",
        &[
            "--dt",
            "1",
            "--qdotx",
            "ch.txt",
            "--gdotz",
            "seven.txt",
            "-o",
            "out.dat",
        ],
        "the channels differ in length: --gdotz (seven.txt): 7, --qdotx (ch.txt): 8",
    );
}

#[test]
fn expfile_zero_negative_or_nan_dt() {
    let dir = setup();
    for dt in ["--dt=0", "--dt=-0.001", "--dt=NaN"] {
        usage(
            &dir,
            "expfile",
            &[dt, "--qdotx", "ch.txt", "-o", "out.dat"],
            &dt[5..],
        );
    }
}

#[test]
fn expfile_every_or_samples_zero() {
    let dir = setup();
    usage(
        &dir,
        "expfile",
        &["--dt", "1", "--every", "0", "--qdotx", "ch.txt"],
        "--every",
    );
    usage(
        &dir,
        "expfile",
        &["--dt", "1", "--samples", "0", "--qdotx", "ch.txt"],
        "--samples",
    );
}

#[test]
fn expfile_unknown_unit_scale_or_flag() {
    let dir = setup();
    usage(
        &dir,
        "expfile",
        &[
            "--dt",
            "1",
            "--linear-units",
            "furlongs",
            "--qdotx",
            "ch.txt",
        ],
        "furlongs",
    );
    usage(
        &dir,
        "expfile",
        &["--dt", "1", "--angular-scale", "inf", "--gdotx", "ch.txt"],
        "inf",
    );
    usage(
        &dir,
        "expfile",
        &["--dt", "1", "--wdotx", "ch.txt"],
        "--wdotx",
    );
}

#[test]
fn expfile_truncated_uds_file() {
    let dir = setup();
    let uds = std::fs::read(common::root().join("testdata/uds/nap_IEEE.uds")).unwrap();
    dir.write("cut.uds", &uds[..uds.len() - 100]);
    fails(
        &dir,
        "expfile",
        &["--qdotx", "cut.uds", "-o", "out.dat"],
        "--qdotx: cut.uds: truncated",
    );
}

#[test]
fn expfile_uds_tag_followed_by_garbage() {
    let dir = setup();
    let mut bytes = b"UDS-1992".to_vec();
    bytes.extend(garbage());
    dir.write("junk.uds", bytes);
    let r = run_clean(&dir, "expfile", &["--qdotx", "junk.uds", "-o", "out.dat"]);
    r.fails("expfile", "--qdotx: junk.uds: ");
}

#[test]
fn expfile_channel_is_a_directory() {
    let dir = setup();
    expfile_fails(&dir, "d", "d: is a directory, not a file");
    let r = run_clean(&dir, "expfile", &["--dt", "1", "--qdotx", "d"]);
    // Said once, not once more from the error's source.
    assert_eq!(
        r.stderr.matches("is a directory").count(),
        1,
        "{}",
        r.stderr
    );
}

#[test]
fn expfile_missing_channel_file() {
    let dir = setup();
    expfile_fails(&dir, "nope.txt", "cannot read nope.txt: No such file");
}

#[test]
fn expfile_output_in_a_missing_directory() {
    let dir = setup();
    fails(
        &dir,
        "expfile",
        &["--dt", "1", "--qdotx", "ch.txt", "-o", "nodir/out.dat"],
        "cannot create nodir/out.dat: ",
    );
}
