//! uds2ascii, run as a built binary: the NHTSA-written `nap_IEEE.uds`
//! against its data README, the three number forms against each other, and
//! each kind of damaged file against its message, exit code and output file.

use crate::common;
use crate::common::{exe, root, run_in};
use std::fs;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use nap_io::uds::{self, NumForm, UdsFile};

/// The file written by NHTSA's UDS_WRITE (testdata/uds/README.md).
fn real_path() -> PathBuf {
    root().join("testdata/uds/nap_IEEE.uds")
}

fn real() -> Vec<u8> {
    fs::read(real_path()).unwrap()
}

fn text(b: &[u8]) -> &str {
    std::str::from_utf8(b).unwrap()
}

/// The README's 3.14159265 (a Fortran REAL constant, so the f32 nearest pi
/// in the writer; in double precision it is not pi).
#[allow(clippy::approx_constant, clippy::excessive_precision)]
const README_PI: f64 = 3.141_592_65;

/// Y(i) as the data README documents it, in single precision as the
/// Fortran writer computed it (Fortran MOD keeps the sign of i, as `%`).
fn documented_y(i: i32) -> f32 {
    if i < 0 {
        0.01f32 * (i % 7) as f32
    } else {
        let i = i as f32;
        80.0f32 * (README_PI as f32 * i / 1000.0).sin() + 0.5f32 * (0.37f32 * i).sin()
    }
}

/// Parses one value per line.
fn values(stdout: &[u8]) -> Vec<f64> {
    text(stdout)
        .lines()
        .map(|l| l.parse::<f64>().unwrap())
        .collect()
}

#[test]
fn nhtsa_file_gives_the_2000_documented_values() {
    let out = run_in("uds2ascii", &root(), &[real_path().to_str().unwrap()], None);
    assert_eq!(out.code, 0, "{}", out.stderr.as_str());
    assert_eq!(
        out.stderr.as_str(),
        "NUMFORM=IEEE NFP=-100 NLP=1899 DEL=0.0001 PREF=4000.0 FCUT=1000.0 FCOR=1000.0 \
         FSTP=2500.0\nYUNITS=G'S XUNITS=SECONDS\n"
    );
    let y = values(&out.stdout);
    assert_eq!(y.len(), 2000);
    for (k, &v) in y.iter().enumerate() {
        let i = k as i32 - 100;
        // Each printed value is an f32 widened exactly ...
        assert_eq!(
            f64::from(v as f32),
            v,
            "Y({i}) = {v} is not single precision"
        );
        // ... and the documented single-precision value, to an ulp (the
        // writer's sinf and ours could differ in the last bit; here they
        // agree exactly).
        let want = documented_y(i);
        let ulp = f64::from(want.abs()) * f64::from(f32::EPSILON);
        assert!(
            (v - f64::from(want)).abs() <= ulp,
            "Y({i}) = {v}, documented {want}"
        );
        // The same formula in double precision, to the few 1e-5 that the
        // single-precision arguments of the writer's sines cost.
        let exact = if i < 0 {
            0.01 * f64::from(i % 7)
        } else {
            let i = f64::from(i);
            80.0 * (README_PI * i / 1000.0).sin() + 0.5 * (0.37 * i).sin()
        };
        assert!((v - exact).abs() < 1e-4, "Y({i}) = {v}, formula {exact}");
    }
    // The pre-trigger pattern, MOD(i, 7) with the sign of i: Y(-100) is
    // -0.02, Y(-98) is 0, Y(-97) is -0.06.
    assert_eq!(&y[..4], &[-0.02f32, -0.01, 0.0, -0.06].map(f64::from));
}

#[test]
fn nhtsa_file_info_shows_the_documented_fields() {
    let out = run_in(
        "uds2ascii",
        &root(),
        &[real_path().to_str().unwrap(), "--info"],
        None,
    );
    assert_eq!(out.code, 0);
    let info = text(&out.stdout);
    for line in [
        "FILEVER: UDS-1992",
        "NCHAN: 1",
        "FILEFORM: Y",
        "NUMFORM: IEEE",
        "DIMSYS: MET",
        "TSTSRC: NAP TEST",
        "TSTNO: 4242",
        "TITLE: NINE ACCELEROMETER REFERENCE SIGNAL",
        "ICHAN: 1",
        "CHANFORM: Y",
        "CURNO: 7",
        "CURNAM: HEAD X",
        "SENATT: HEAD CG",
        "AXIS: XG",
        "YTYP: ACCELERATION",
        "YUNITS: G'S",
        "XTYP: TIME",
        "XUNITS: SECONDS",
        "CURTYP: TIME SERIES",
        "NFP: -100",
        "NLP: 1899",
        "DEL: 0.0001",
        "PREF: 4000.0",
        "FCUT: 1000.0",
        "FCOR: 1000.0",
        "FSTP: 2500.0",
        "SCLFAC: 1.0",
    ] {
        assert!(
            info.lines().any(|l| l == line),
            "no line {line:?} in\n{info}"
        );
    }
    // Every field of the header (38) and the curve header (38), in file
    // order, and no values.
    let lines: Vec<&str> = info.lines().collect();
    assert_eq!(lines.len(), 38 + 38);
    assert_eq!(lines[0], "FILEVER: UDS-1992");
    assert_eq!(lines[37], "AIS: ");
    assert_eq!(lines[38], "ICHAN: 1");
    assert_eq!(lines[75], "CD2: ");
}

#[test]
fn time_column_is_nfp_plus_k_times_del() {
    let out = run_in(
        "uds2ascii",
        &root(),
        &[real_path().to_str().unwrap(), "--time"],
        None,
    );
    assert_eq!(out.code, 0);
    let s = text(&out.stdout);
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines.len(), 2001);
    assert_eq!(lines[0], "time,value");
    assert_eq!(lines[1], "-0.01,-0.019999999552965164");
    assert_eq!(lines[101].split(',').next(), Some("0.0"));
    assert_eq!(lines[104].split(',').next(), Some("0.0003"));
    assert_eq!(lines[2000].split(',').next(), Some("0.1899"));
    let plain =
        values(&run_in("uds2ascii", &root(), &[real_path().to_str().unwrap()], None).stdout);
    for (k, line) in lines[1..].iter().enumerate() {
        let (t, v) = line.split_once(',').unwrap();
        let t: f64 = t.parse().unwrap();
        let want = (k as f64 - 100.0) * 1e-4;
        assert!((t - want).abs() <= 1e-15, "row {k}: t = {t}");
        assert_eq!(v.parse::<f64>().unwrap(), plain[k]);
    }
}

#[test]
fn dash_reads_stdin_and_o_writes_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let piped = run_in("uds2ascii", dir.path(), &["-", "--time"], Some(&real()));
    assert_eq!(piped.code, 0, "{}", piped.stderr.as_str());
    let direct = run_in(
        "uds2ascii",
        &root(),
        &[real_path().to_str().unwrap(), "--time"],
        None,
    );
    assert_eq!(piped.stdout, direct.stdout);

    let out = run_in(
        "uds2ascii",
        dir.path(),
        &["-", "--time", "-o", "out.csv"],
        Some(&real()),
    );
    assert_eq!(out.code, 0);
    assert!(out.stdout.is_empty());
    assert_eq!(fs::read(dir.path().join("out.csv")).unwrap(), direct.stdout);
    let names: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["out.csv"]);
}

/// Values that stress the conversions: the documented signal, zero, powers of two near the ends of the VAX F-floating range, and
/// values whose bits fill all 23 fraction bits.
fn stress_values() -> Vec<f64> {
    let mut v: Vec<f32> = (-100..300).map(documented_y).collect();
    // No -0.0: VAX F-floating has no negative zero.
    v.extend([0.0, 1.0, -1.0, 100.0, 1e-4, f32::EPSILON]);
    v.extend([2f32.powi(126), -1.7e38, 2f32.powi(-126), 3e-39, -2.95e-39]);
    v.extend([1.0 + f32::EPSILON, 16_777_215.0, -0.1, 1.0 / 3.0]);
    v.into_iter().map(f64::from).collect()
}

fn build(form: NumForm, y: &[f64]) -> Vec<u8> {
    let mut f = UdsFile::default();
    f.header.filever = "UDS-1992".into();
    f.header.nchan = 1;
    f.header.fileform = "Y".into();
    f.header.numform = form;
    f.header.tstno = 17;
    f.header.hic = 1234.5;
    f.curve.chanform = "Y".into();
    f.curve.yunits = "RADIANS/SEC**2".into();
    f.curve.xunits = "SECONDS".into();
    f.curve.nfp = -100;
    f.curve.nlp = -100 + y.len() as i32 - 1;
    f.curve.del = 1.25e-5;
    f.curve.pref = 3000.0;
    f.y = y.to_vec();
    uds::write_uds(&f).unwrap()
}

#[test]
fn vax_ieee_and_sun_files_of_the_same_values_read_back_identical() {
    let dir = tempfile::tempdir().unwrap();
    let y = stress_values();
    let mut outputs = Vec::new();
    for form in NumForm::ALL {
        let path = dir.path().join(format!("{}.uds", form.name()));
        fs::write(&path, build(form, &y)).unwrap();
        let p = path.to_str().unwrap();
        let csv = run_in("uds2ascii", &root(), &[p, "--time"], None);
        assert_eq!(csv.code, 0, "{}", csv.stderr.as_str());
        let plain = run_in("uds2ascii", &root(), &[p], None);
        assert_eq!(values(&plain.stdout), y, "{}", form.name());
        let info = run_in("uds2ascii", &root(), &[p, "--info"], None);
        let info = text(&info.stdout).replace(&format!("NUMFORM: {}", form.name()), "NUMFORM");
        let stderr = csv
            .stderr
            .as_str()
            .replace(&format!("NUMFORM={}", form.name()), "NUMFORM");
        outputs.push((csv.stdout, info, stderr));
    }
    assert_eq!(outputs[0], outputs[1], "VAX and IEEE differ");
    assert_eq!(outputs[1], outputs[2], "IEEE and SUN differ");
    // DEL 1.25e-5: (NFP + 1) * DEL, exactly in decimal.
    assert!(text(&outputs[0].0)
        .lines()
        .nth(2)
        .unwrap()
        .starts_with("-0.0012375,"));
}

/// Runs uds2ascii on `bytes` with `-o out.txt` in a fresh directory and
/// checks the failure: exit 1, one line on stderr naming the tool and
/// containing `want`, and no output file (nor temporary) left behind.
fn fails_cleanly(bytes: &[u8], want: &str) {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("in.uds"), bytes).unwrap();
    let out = run_in(
        "uds2ascii",
        dir.path(),
        &["in.uds", "-o", "out.txt", "--time"],
        None,
    );
    let err = out.stderr.as_str();
    assert_eq!(out.code, 1, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("uds2ascii: in.uds: "), "{err}");
    assert!(err.contains(want), "{err:?} lacks {want:?}");
    assert!(out.stdout.is_empty());
    let names: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["in.uds"]);
}

#[test]
fn truncated_file_fails_cleanly() {
    let b = real();
    fails_cleanly(
        &b[..9000],
        "truncated: the file is 9000 bytes, which ends inside record 17 (byte 8704)",
    );
    fails_cleanly(&b[..100], "truncated: the file is 100 bytes");
    fails_cleanly(
        &b[..512],
        "truncated: expected the curve header (record 1, byte 512), found the end of the file",
    );
}

#[test]
fn wrong_tag_fails_cleanly() {
    let mut b = real();
    b[..8].copy_from_slice(b"UDS-1991");
    fails_cleanly(
        &b,
        "record 0 (byte 0): expected tag `UDS-1992`, found `UDS-1991`",
    );
    fails_cleanly(
        b"time,value\n0,1\n",
        "expected tag `UDS-1992`, found `time,value\\n0`",
    );
}

#[test]
fn nlp_before_nfp_fails_cleanly() {
    let mut b = real();
    b[512 + 282..512 + 286].copy_from_slice(&(-200i32).to_le_bytes());
    fails_cleanly(
        &b,
        "record 1 (byte 790): expected NLP >= NFP, found NFP -100, NLP -200",
    );
}

#[test]
fn bad_record_count_fails_cleanly() {
    let mut b = real();
    b.extend_from_slice(&real()[512 * 17..]);
    fails_cleanly(
        &b,
        "expected 18 records of 512 bytes (header, curve header, 16 Y DATA for \
         NFP -100 .. NLP 1899), found 19",
    );
    // NLP moved on by a record's worth: the data no longer fits the count.
    let mut b = real();
    b[512 + 282..512 + 286].copy_from_slice(&2024i32.to_le_bytes());
    fails_cleanly(&b, "expected 19 records of 512 bytes");
}

#[test]
fn unknown_numform_fails_cleanly() {
    let mut b = real();
    b[26..31].copy_from_slice(b"ieee ");
    fails_cleanly(
        &b,
        "byte 26: NUMFORM: expected `VAX`, `IEEE` or `SUN`, found `ieee`",
    );
}

#[test]
fn missing_input_fails_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_in(
        "uds2ascii",
        dir.path(),
        &["nope.uds", "-o", "out.txt"],
        None,
    );
    assert_eq!(out.code, 1);
    assert!(out
        .stderr
        .as_str()
        .starts_with("uds2ascii: reading nope.uds: "));
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        &[][..],
        &["a.uds", "--info", "--time"],
        &["a.uds", "--bogus"],
    ] {
        let out = run_in("uds2ascii", &root(), args, None);
        assert_eq!(out.code, 2, "{args:?}");
    }
}

#[test]
fn help_has_a_runnable_example_and_units() {
    let out = run_in("uds2ascii", &root(), &["--help"], None);
    assert_eq!(out.code, 0);
    let help = text(&out.stdout);
    assert!(help.contains("uds2ascii testdata/uds/nap_IEEE.uds --time | head"));
    assert!(help.contains("YUNITS") && help.contains("SECONDS"));
    // The example, run from the repository root as it says.
    let ex = run_in(
        "uds2ascii",
        &root(),
        &["testdata/uds/nap_IEEE.uds", "--time"],
        None,
    );
    assert_eq!(ex.code, 0);
    assert!(text(&ex.stdout).starts_with("time,value\n-0.01,"));
}

#[test]
fn broken_pipe_is_a_quiet_success() {
    let dir = tempfile::tempdir().unwrap();
    // Far more output than a pipe holds.
    let y: Vec<f64> = (0..200_000).map(|k| f64::from(k as f32 * 0.25)).collect();
    fs::write(dir.path().join("big.uds"), build(NumForm::Sun, &y)).unwrap();
    let mut child = Command::new(exe("uds2ascii"))
        .args(["big.uds", "--time"])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        !text(&out.stderr).contains("uds2ascii:"),
        "{}",
        text(&out.stderr)
    );
}

/// A stream that is not a UDS file is refused at its first record, and a
/// UDS header followed by junk at the first data record, without reading
/// on (`/dev/zero` would otherwise fill the memory).
#[test]
fn a_stream_is_checked_as_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let r = run_in(
        "uds2ascii",
        dir.path(),
        &["/dev/zero", "-o", "out.txt"],
        None,
    );
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert_eq!(
        r.stderr,
        "uds2ascii: /dev/zero: record 0 (byte 0): expected tag `UDS-1992`, found ``\n"
    );
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    // The real file's two header records, then zeros for ever.
    fs::write(dir.path().join("head.bin"), &real()[..1024]).unwrap();
    let mut cmd = std::process::Command::new("sh");
    cmd.arg("-c").arg(format!(
        "cat head.bin /dev/zero | '{}' - -o out.txt",
        common::exe("uds2ascii")
    ));
    let out = common::spawn_in(cmd, dir.path(), None);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(
        stderr,
        "uds2ascii: <stdin>: record 2 (byte 1024): expected tag `Y DATA`, found ``\n"
    );
    let names: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["head.bin"]);
    // The real file followed by more: refused after one record and a byte.
    let mut longer = real();
    longer.extend_from_slice(&real()[512 * 17..]);
    longer.extend_from_slice(&real()[512 * 17..]);
    let r = run_in("uds2ascii", dir.path(), &["-"], Some(&longer));
    assert_eq!(r.code, 1);
    assert_eq!(
        r.stderr,
        "uds2ascii: <stdin>: expected 18 records of 512 bytes (header, curve header, 16 Y DATA \
         for NFP -100 .. NLP 1899), found more: the input goes on past them\n"
    );
}
