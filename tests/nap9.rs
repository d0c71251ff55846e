//! nap9, run as a built binary, and the unequal-arm error-term header
//! through creatmat, naplab and napfld.
//!
//! The sensors are simulated independently of the lab model by
//! `nap_core::testing` (full kinematics at each sensor's true position, the
//! sensor model A1-23..A1-25):
//!
//! * ideal sensors, equal and unequal arms, |w| up to 3000 rad/s: nap9 gives
//!   the true angular and linear accelerations to 1e-9 relative at every
//!   sample, from ASCII, UDS-1992 and 7-column channels alike;
//! * sensors with errors: nap9 equals naplab's prediction from the matching
//!   error-term file to rounding with `--model exact`, and with
//!   `--model first-order` the residual quarters when the errors halve;
//! * nap9 -> creatmat/napfld with the matching coefficients recovers the
//!   true motion;
//! * a 6-value header with R1 = R2 = R3 gives byte-identical creatmat,
//!   naplab and napfld output to the 4-value form, and unequal arms reach
//!   the coefficients in their places.

use crate::common;
use crate::common::{fails_in, ok_in, root, run_in, uds_channel, Run};
use nap_core::constants::G;
use nap_core::decimal::UniformTimes;
use nap_core::testing::{sensor_outputs, Rng};
use nap_core::{Arms, Coefficients, ErrorTerms, Model, Sensor, SystemMatrices, Vec3, Vec6};
use nap_io::numbers::fmt_f64;
use nap_io::trace::TraceReader;
use nap_io::uds::NumForm;
use std::fs;
use std::path::{Path, PathBuf};

const CHANNELS: [&str; 9] = nap_core::nine::CHANNEL_NAMES;
const EQUAL: [f64; 3] = [1.5; 3];
const UNEQUAL: [f64; 3] = [1.2, 1.9, 2.4];
/// Sample interval of the simulated records (s): 101 samples over 10 ms.
const DT: f64 = 1e-4;
const SAMPLES: usize = 101;

/// The rows `t ax ay az wdotx wdoty wdotz` of a 7-column file, as a time
/// and a six-vector in the crate's order (angular first).
fn read_exp(bytes: &[u8]) -> Vec<(f64, Vec6)> {
    nap_io::experimental::ExperimentalReader::new(bytes, "nap9 output", 1.0)
        .collect::<Result<_, _>>()
        .unwrap()
}

/// The samples of a trace file (linear in in/s^2).
fn read_trace(path: &Path) -> Vec<nap_core::TraceSample> {
    let r = std::io::BufReader::new(fs::File::open(path).unwrap());
    TraceReader::new(r, "trace")
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap()
}

/// A smooth rigid-body motion with analytic angular velocity and its exact
/// derivative (as in nap-core's tests/nine.rs): `w = w0 + c t + (A/W)
/// sin(W t)`, `wdot = c + A cos(W t)`, `a0 = b + B sin(W2 t + 1)`; no
/// component passes through zero.
struct Motion {
    w0: Vec3,
}

impl Motion {
    const C: [f64; 3] = [1.2e4, -0.9e4, 1.5e4];
    const A: [f64; 3] = [0.8e4, 0.6e4, -1.0e4];
    const B: [f64; 3] = [3e4, -2e4, 2.5e4];
    const BB: [f64; 3] = [1e4, 1.5e4, -2e4];
    const OMEGA: f64 = 600.0;
    const OMEGA2: f64 = 450.0;

    fn w(&self, t: f64) -> Vec3 {
        let (c, a) = (Vec3::from(Self::C), Vec3::from(Self::A));
        self.w0 + c * t + a * ((Self::OMEGA * t).sin() / Self::OMEGA)
    }

    fn wdot(&self, t: f64) -> Vec3 {
        Vec3::from(Self::C) + Vec3::from(Self::A) * (Self::OMEGA * t).cos()
    }

    fn a0(&self, t: f64) -> Vec3 {
        Vec3::from(Self::B) + Vec3::from(Self::BB) * (Self::OMEGA2 * t + 1.0).sin()
    }

    fn truth(&self, t: f64) -> Vec6 {
        let (wd, a0) = (self.wdot(t), self.a0(t));
        Vec6::new(wd.x, wd.y, wd.z, a0.x, a0.y, a0.z)
    }

    /// What the nine sensors of `terms` report at the sample times.
    fn sensors(&self, terms: &ErrorTerms) -> Vec<[f64; 9]> {
        (0..SAMPLES)
            .map(|k| {
                let t = time(k);
                sensor_outputs(terms, self.a0(t), self.wdot(t), self.w(t))
            })
            .collect()
    }
}

/// Time of sample `k`, as nap9 forms it from `--dt`.
fn time(k: usize) -> f64 {
    UniformTimes::new(0.0, DT).at(k as i64)
}

fn perfect(arms: [f64; 3]) -> ErrorTerms {
    let mut t = ErrorTerms::perfect(1.0);
    t.arms = Arms(arms);
    (t.stime, t.dtime, t.ftime) = (0.0, DT, time(SAMPLES - 1));
    t
}

/// A package with every kind of error on `arms`: biases up to 40 in/s^2,
/// scale-factor and cross-axis errors up to `eps`, location errors up to
/// `delta` inches.
fn faulty(arms: [f64; 3], eps: f64, delta: f64, seed: u64) -> ErrorTerms {
    let mut t = Rng(seed).error_terms(40.0, eps, delta, arms);
    (t.stime, t.dtime, t.ftime) = (0.0, DT, time(SAMPLES - 1));
    t
}

/// Writes the nine channels as ASCII files `<stem><name>.txt` in `dir`, one
/// value per line divided by `unit` (so `unit = G` writes g), and returns
/// nap9's channel arguments.
fn write_ascii(dir: &Path, stem: &str, q: &[[f64; 9]], unit: f64) -> Vec<String> {
    let mut args = Vec::new();
    for (i, name) in CHANNELS.iter().enumerate() {
        let file = format!("{stem}{name}.txt");
        let text: String = q.iter().map(|s| fmt_f64(s[i] / unit) + "\n").collect();
        fs::write(dir.join(&file), text).unwrap();
        args.push(format!("--{name}"));
        args.push(file);
    }
    args
}

fn arms_arg(arms: [f64; 3]) -> String {
    arms.map(fmt_f64).join(",")
}

/// Runs nap9 in `dir` on `channel_args` plus `extra` and returns its output.
fn nap9(dir: &Path, channel_args: &[String], extra: &[&str]) -> Vec<(f64, Vec6)> {
    let mut args: Vec<&str> = channel_args.iter().map(String::as_str).collect();
    args.extend_from_slice(extra);
    read_exp(&ok_in("nap9", dir, &args).stdout)
}

/// Largest relative error of `got` against the motion, per component.
fn worst_relative(got: &[(f64, Vec6)], m: &Motion) -> f64 {
    assert_eq!(got.len(), SAMPLES);
    let mut worst: f64 = 0.0;
    for (k, (t, x)) in got.iter().enumerate() {
        assert_eq!(*t, time(k));
        let want = m.truth(*t);
        for (g, w) in x.iter().zip(want.iter()) {
            worst = worst.max((g - w).abs() / w.abs());
        }
    }
    worst
}

#[test]
fn ideal_sensors_through_nap9_give_the_true_motion_to_1e9_whatever_the_angular_velocity() {
    let dir = tempfile::tempdir().unwrap();
    for arms in [EQUAL, UNEQUAL] {
        for w in [0.0, 300.0, 3000.0] {
            let m = Motion {
                w0: Vec3::new(0.8, -0.6, 1.0) * w,
            };
            let ch = write_ascii(dir.path(), "", &m.sensors(&perfect(arms)), 1.0);
            let a = arms_arg(arms);
            let got = nap9(
                dir.path(),
                &ch,
                &["--arms", &a, "--dt", "0.0001", "--linear-units", "in/s2"],
            );
            let worst = worst_relative(&got, &m);
            assert!(worst <= 1e-9, "arms {arms:?}, |w| ~ {w}: {worst:e}");
        }
    }
}

/// The same motion in SI: channels in m/s^2 and arms in mm give the same
/// rad/s^2 (and linear outputs back in in/s^2).
#[test]
fn millimetre_arms_and_si_channels_give_the_same_motion() {
    let dir = tempfile::tempdir().unwrap();
    let m = Motion {
        w0: Vec3::new(200.0, -150.0, 250.0),
    };
    let ch = write_ascii(dir.path(), "", &m.sensors(&perfect(UNEQUAL)), 1.0 / 0.0254);
    let mm = arms_arg(UNEQUAL.map(|r| r * 25.4));
    let extra = ["--arms", &mm, "--arms-unit", "mm", "--dt", "0.0001"];
    let got = nap9(
        dir.path(),
        &ch,
        &[&extra[..], &["--linear-units", "m/s2"]].concat(),
    );
    assert!(worst_relative(&got, &m) <= 1e-9);
    // Channels in g (the default unit) likewise.
    let ch = write_ascii(dir.path(), "g-", &m.sensors(&perfect(UNEQUAL)), G);
    assert!(worst_relative(&nap9(dir.path(), &ch, &extra), &m) <= 1e-9);
}

/// The data lines of a 7-column output (its provenance comment names the
/// files and their kinds, so it differs).
fn data_lines(out: &Run) -> Vec<String> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(str::to_string)
        .collect()
}

/// ASCII, UDS-1992 (IEEE, SUN and VAX) and 7-column channels holding the
/// same numbers give byte-identical data, also with all three origin
/// channels taken from one 7-column stream on stdin.
#[test]
fn ascii_uds_and_seven_column_channels_give_identical_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let m = Motion {
        w0: Vec3::new(100.0, 80.0, -60.0),
    };
    // Values exact in single precision, in/s^2, so every form holds them.
    let q: Vec<[f64; 9]> = m
        .sensors(&faulty(UNEQUAL, 0.03, 0.05, 5))
        .iter()
        .map(|s| s.map(|v| v as f32 as f64))
        .collect();
    let a = arms_arg(UNEQUAL);
    let mut ascii = write_ascii(d, "", &q, 1.0);
    ascii.extend(["--linear-units", "in/s2", "--dt", "0.0001"].map(String::from));
    let mut args = vec!["--arms".to_string(), a.clone()];
    args.extend(ascii);
    let base = ok_in(
        "nap9",
        d,
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
    );
    let base_lines = data_lines(&base);
    assert_eq!(base_lines.len(), SAMPLES);

    for (form, ext) in [
        (NumForm::Ieee, "ieee"),
        (NumForm::Sun, "sun"),
        (NumForm::Vax, "vax"),
    ] {
        let mut args = vec!["--arms".to_string(), a.clone()];
        for (i, name) in CHANNELS.iter().enumerate() {
            let y: Vec<f64> = q.iter().map(|s| s[i]).collect();
            // Mixed units on purpose: YUNITS decides, not --linear-units.
            let file = format!("{name}.{ext}.uds");
            let bytes = if i % 2 == 0 {
                uds_channel(&y, 0, 1e-4, "IN/SEC**2", form)
            } else {
                let g: Vec<f64> = y.iter().map(|v| v / G).collect();
                uds_channel(&g, 0, 1e-4, "G'S", form)
            };
            fs::write(d.join(&file), bytes).unwrap();
            args.extend([format!("--{name}"), file]);
        }
        let out = ok_in(
            "nap9",
            d,
            &args.iter().map(String::as_str).collect::<Vec<_>>(),
        );
        // The G'S channels went through single precision after division by
        // g, so they agree to single precision only.
        let (got, want) = (read_exp(&out.stdout), read_exp(&base.stdout));
        assert_eq!(got.len(), want.len());
        for ((t1, x1), (t2, x2)) in got.iter().zip(&want) {
            assert_eq!(t1, t2, "{ext}");
            assert!((x1 - x2).amax() <= 1e-6 * x2.amax(), "{ext}: {x1} vs {x2}");
        }
    }

    // All in/s^2 UDS: byte-identical data lines.
    let mut args = vec!["--arms".to_string(), a.clone()];
    for (i, name) in CHANNELS.iter().enumerate() {
        let y: Vec<f64> = q.iter().map(|s| s[i]).collect();
        let file = format!("{name}.uds");
        fs::write(
            d.join(&file),
            uds_channel(&y, 0, 1e-4, "IN/SEC**2", NumForm::Ieee),
        )
        .unwrap();
        args.extend([format!("--{name}"), file]);
    }
    let out = ok_in(
        "nap9",
        d,
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
    );
    assert_eq!(data_lines(&out), base_lines);

    // 7-column files: origin sensors in ax ay az of one file, location 1 in
    // ay az of another, and so on (the unused columns hold junk).
    let table = |cols: [Option<usize>; 3]| -> Vec<u8> {
        let mut s = String::from("# t ax ay az wdotx wdoty wdotz\n");
        for (k, row) in q.iter().enumerate() {
            let v = cols.map(|c| c.map_or(-7.5, |i| row[i]));
            s += &format!(
                "{} {} {} {} 1 2 3\n",
                fmt_f64(time(k)),
                fmt_f64(v[0]),
                fmt_f64(v[1]),
                fmt_f64(v[2])
            );
        }
        s.into_bytes()
    };
    let r = |s: Sensor| Some(s.row());
    fs::write(
        d.join("loc1.dat"),
        table([None, r(Sensor::X2), r(Sensor::X3)]),
    )
    .unwrap();
    fs::write(
        d.join("loc2.dat"),
        table([r(Sensor::Y1), None, r(Sensor::Y3)]),
    )
    .unwrap();
    fs::write(
        d.join("loc3.dat"),
        table([r(Sensor::Z1), r(Sensor::Z2), None]),
    )
    .unwrap();
    let origin = table([r(Sensor::O1), r(Sensor::O2), r(Sensor::O3)]);
    let args = [
        "--a0x",
        "-:ax",
        "--a0y",
        "-:ay",
        "--a0z",
        "-:az",
        "--a1y",
        "loc1.dat:ay",
        "--a1z",
        "loc1.dat:az",
        "--a2x",
        "loc2.dat:ax",
        "--a2z",
        "loc2.dat:az",
        "--a3x",
        "loc3.dat:ax",
        "--a3y",
        "loc3.dat:ay",
        "--arms",
        &a,
    ];
    let out = run_in("nap9", d, &args, Some(&origin));
    out.ok();
    assert_eq!(data_lines(&out), base_lines);

    // Mixed: 7-column origin, UDS location 1, ASCII the rest (their time
    // base comes from the others, no --dt).
    fs::write(d.join("origin.dat"), &origin).unwrap();
    let args = [
        "--a0x",
        "origin.dat:ax",
        "--a0y",
        "origin.dat:ay",
        "--a0z",
        "origin.dat:az",
        "--a1y",
        "a1y.uds",
        "--a1z",
        "a1z.uds",
        "--a2x",
        "a2x.txt",
        "--a2z",
        "a2z.txt",
        "--a3x",
        "a3x.txt",
        "--a3y",
        "a3y.txt",
        "--arms",
        &a,
        "--linear-units",
        "in/s2",
    ];
    assert_eq!(data_lines(&ok_in("nap9", d, &args)), base_lines);
}

/// naplab's trace: per sample the angular velocity it integrated, the true
/// accelerations and what the package reports.
fn naplab(dir: &Path, errfile: &str, model: &str) -> Vec<nap_core::TraceSample> {
    let out = format!("lab-{model}.csv");
    ok_in(
        "naplab",
        dir,
        &[
            "--errors",
            errfile,
            "--model",
            model,
            "--omega0",
            "300,-200,250",
            "--wdot-x",
            "halfsine:20000,0.01",
            "--wdot-y",
            "sine:8000,70,0.3",
            "--wdot-z",
            "const:-6000",
            "--acc-x",
            "halfsine:100,0.01",
            "--acc-y",
            "const:-20",
            "--acc-z",
            "sine:50,120",
            "--start",
            "0",
            "--end",
            "0.01",
            "--dt",
            "0.0001",
            "-o",
            &out,
        ],
    );
    read_trace(&dir.join(out))
}

/// Largest |nap9 - naplab| over a lab run (angular rad/s^2, linear in/s^2),
/// the nine sensors simulated from naplab's own angular velocity and true
/// accelerations.
fn nap9_against_naplab(dir: &Path, terms: &ErrorTerms, model: &str) -> (f64, f64) {
    let mut f = Vec::new();
    nap_io::erterm::write_error_terms(&mut f, terms, &["nap9 test"]).unwrap();
    fs::write(dir.join("package.dat"), f).unwrap();
    let lab = naplab(dir, "package.dat", model);
    let q: Vec<[f64; 9]> = lab
        .iter()
        .map(|s| {
            let wdot = s.truth.fixed_rows::<3>(0).into_owned();
            let a0 = s.truth.fixed_rows::<3>(3).into_owned();
            sensor_outputs(terms, a0, wdot, s.w)
        })
        .collect();
    let ch = write_ascii(dir, "lab-", &q, 1.0);
    let a = arms_arg(terms.arms.0);
    let got = nap9(
        dir,
        &ch,
        &["--arms", &a, "--dt", "0.0001", "--linear-units", "in/s2"],
    );
    assert_eq!(got.len(), lab.len());
    let (mut ang, mut lin): (f64, f64) = (0.0, 0.0);
    for ((t, x), s) in got.iter().zip(&lab) {
        assert!((t - s.time).abs() < 1e-12);
        let d = x - s.measured;
        ang = ang.max(d.fixed_rows::<3>(0).amax());
        lin = lin.max(d.fixed_rows::<3>(3).amax());
    }
    (ang, lin)
}

/// Through the binaries: with `--model exact` naplab predicts nap9's output
/// from the matching error-term file to rounding (angular velocity about
/// 300 rad/s, 6-value header for the unequal arms).
#[test]
fn nap9_equals_naplab_exact_prediction_to_rounding() {
    let dir = tempfile::tempdir().unwrap();
    for arms in [EQUAL, UNEQUAL] {
        let t = faulty(arms, 0.05, 0.025, 11);
        let (ang, lin) = nap9_against_naplab(dir.path(), &t, "exact");
        eprintln!("naplab --model exact, arms {arms:?}: |nap9 - naplab| angular {ang:.1e} rad/s^2, linear {lin:.1e} in/s^2");
        // Sensor values are up to ~1e5 in/s^2 here; rounding ~1e-11.
        assert!(ang < 1e-8 && lin < 1e-8, "{ang:e} {lin:e}");
    }
}

/// Through the binaries: with `--model first-order` (Figure 2-2's angular
/// model) the residual is the neglected location x sensitivity products,
/// so halving every error quarters it.
#[test]
fn nap9_against_naplab_first_order_residual_falls_as_the_square_of_the_errors() {
    let dir = tempfile::tempdir().unwrap();
    let base = faulty(UNEQUAL, 1.0, 1.0, 23);
    let mut prev: Option<f64> = None;
    for l in [0.04, 0.02, 0.01] {
        let mut t = base.clone();
        for row in t.rows.iter_mut() {
            row[0] = 0.0;
            row[1..].iter_mut().for_each(|v| *v *= l);
        }
        let (ang, lin) = nap9_against_naplab(dir.path(), &t, "first-order");
        assert!(lin < 1e-8, "{lin:e}");
        if let Some(p) = prev {
            let ratio = p / ang;
            eprintln!(
                "naplab --model first-order, errors x {l}: residual {ang:.4e} rad/s^2, \
                 ratio 4 {:+.1e}",
                ratio - 4.0
            );
            assert!((ratio - 4.0).abs() < 1e-6, "ratio {ratio}");
        }
        prev = Some(ang);
    }
}

/// Writes `terms` as an error-term file and makes its coefficient file with
/// creatmat; returns the coefficient file's name.
fn coefficients(dir: &Path, terms: &ErrorTerms, name: &str) -> String {
    let mut f = Vec::new();
    nap_io::erterm::write_error_terms(&mut f, terms, &["nap9 test package"]).unwrap();
    fs::write(dir.join(name), f).unwrap();
    let coef = format!("{name}.coef");
    ok_in("creatmat", dir, &[name, "-o", &coef]);
    coef
}

/// nap9 -> napfld with the coefficients of the matching error-term file
/// recovers the true motion (angular and linear accelerations, and the
/// angular velocity napfld integrates), where nap9 alone is off by the
/// package's errors.
#[test]
fn nap9_then_napfld_with_matching_coefficients_recovers_the_true_motion() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (arms, w) in [(EQUAL, 300.0), (UNEQUAL, 300.0), (UNEQUAL, 1000.0)] {
        let m = Motion {
            w0: Vec3::new(0.8, -0.6, 1.0) * w,
        };
        let terms = faulty(arms, 0.05, 0.025, 31);
        let ch = write_ascii(d, "", &m.sensors(&terms), 1.0);
        let a = arms_arg(arms);
        let mut args: Vec<&str> = ch.iter().map(String::as_str).collect();
        args.extend([
            "--arms",
            &a,
            "--dt",
            "0.0001",
            "--linear-units",
            "in/s2",
            "-o",
            "nap9.dat",
        ]);
        ok_in("nap9", d, &args);
        let raw = worst_relative(&read_exp(&fs::read(d.join("nap9.dat")).unwrap()), &m);

        let coef = coefficients(d, &terms, "package.dat");
        let w0 =
            m.w0.iter()
                .map(|v| fmt_f64(*v))
                .collect::<Vec<_>>()
                .join(",");
        ok_in(
            "napfld",
            d,
            &[
                "--coef", &coef, "--input", "nap9.dat", "--omega0", &w0, "-o", "fld.csv",
            ],
        );
        let fld = read_trace(&d.join("fld.csv"));
        assert_eq!(fld.len(), SAMPLES);
        let (mut acc, mut vel): (f64, f64) = (0.0, 0.0);
        for s in &fld {
            let want = m.truth(s.time);
            for (g, w) in s.truth.iter().zip(want.iter()) {
                acc = acc.max((g - w).abs() / w.abs());
            }
            vel = vel.max((s.w - m.w(s.time)).amax() / m.w(s.time).amax());
        }
        eprintln!(
            "arms {arms:?}, |w| ~ {w}: nap9 alone {raw:.1e}, after napfld {acc:.1e} (relative); \
             angular velocity {vel:.1e}"
        );
        assert!(raw > 1e-3, "the package's errors must show: {raw:e}");
        assert!(acc < 1e-6, "corrected {acc:e}");
        assert!(vel < 1e-7, "angular velocity {vel:e}");
    }
}

/// An error-term file's text with its header line replaced by `header`.
fn with_header(text: &str, header: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            let t = l.trim();
            if !done && !t.is_empty() && !t.starts_with(['*', '#']) {
                done = true;
                format!("{header}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect()
}

/// Every shipped Appendix E matrix: its 4-value header `STIME, DTIME,
/// FTIME, R` rewritten as `STIME, DTIME, FTIME, R, R, R` gives a
/// byte-identical creatmat coefficient file (every model), naplab trace and
/// napfld trace.
#[test]
fn six_value_header_with_equal_arms_gives_byte_identical_creatmat_naplab_and_napfld_output() {
    let dir = tempfile::tempdir().unwrap();
    let (four, six) = (dir.path().join("four"), dir.path().join("six"));
    fs::create_dir(&four).unwrap();
    fs::create_dir(&six).unwrap();
    let mut files: Vec<PathBuf> = fs::read_dir(root().join("testdata/erterm"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "DAT"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 19);
    for path in files {
        let text = fs::read_to_string(&path).unwrap();
        let terms = nap_io::read_error_terms(text.as_bytes(), "e").unwrap();
        assert!(terms.arms.is_equal());
        let h = [terms.stime, terms.dtime, terms.ftime, terms.arms.of(1)].map(fmt_f64);
        let r = &h[3];
        fs::write(four.join("E.DAT"), with_header(&text, &h.join(", "))).unwrap();
        fs::write(
            six.join("E.DAT"),
            with_header(&text, &format!("{}, {r}, {r}", h.join(", "))),
        )
        .unwrap();
        let mut outputs: Vec<Vec<u8>> = Vec::new();
        for dir in [&four, &six] {
            let mut got = Vec::new();
            for model in ["exact", "first-order", "report"] {
                got.push(ok_in("creatmat", dir, &["E.DAT", "--model", model]).stdout);
            }
            ok_in("creatmat", dir, &["E.DAT", "-o", "E.coef"]);
            let pulses = [
                "--wdot-x",
                "halfsine:20000,0.1",
                "--wdot-y",
                "halfsine:10000,0.1",
                "--acc-z",
                "halfsine:50,0.1",
                "--omega0",
                "10,-20,30",
            ];
            let lab = ok_in(
                "naplab",
                dir,
                &[&["--errors", "E.DAT", "-o", "lab.csv"], &pulses[..]].concat(),
            );
            got.push(lab.stdout);
            got.push(fs::read(dir.join("lab.csv")).unwrap());
            let fld = ok_in("napfld", dir, &["--coef", "E.coef", "--input", "lab.csv"]);
            got.push(fld.stdout);
            outputs.push(got.concat());
        }
        assert!(outputs[0].len() > 10_000);
        assert!(outputs[0] == outputs[1], "{}", path.display());
    }
}

/// Unequal arms in a 6-value header reach the coefficients in their places:
/// creatmat's file is bit-for-bit the coefficients of the error terms on
/// those arms, and no permutation of the arms gives the same file.
#[test]
fn unequal_arms_in_the_header_reach_each_coefficient_in_its_place() {
    let dir = tempfile::tempdir().unwrap();
    let terms = faulty(UNEQUAL, 0.05, 0.025, 41);
    let coef = coefficients(dir.path(), &terms, "vrtc.dat");
    let text = fs::read_to_string(dir.path().join("vrtc.dat")).unwrap();
    assert!(
        text.lines()
            .any(|l| l == "0.0, 0.0001, 0.01, 1.2, 1.9, 2.4"),
        "{text}"
    );
    let read = |name: &str| {
        let bytes = fs::read(dir.path().join(name)).unwrap();
        nap_io::read_coefficients(&bytes[..], name).unwrap()
    };
    let got = read(&coef);
    let want =
        SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&terms, Model::Exact));
    assert_eq!(got, want);
    for perm in [[1.9, 1.2, 2.4], [1.2, 2.4, 1.9], [2.4, 1.9, 1.2]] {
        let mut t = terms.clone();
        t.arms = Arms(perm);
        let other = read(&coefficients(dir.path(), &t, "perm.dat"));
        assert_ne!(other.a_plus_i, got.a_plus_i, "{perm:?}");
        assert_ne!(other.b, got.b, "{perm:?}");
        assert_ne!(other.bi, got.bi, "{perm:?}");
    }
}

/// The nine channel arguments for files `<name>.txt` in a directory.
fn plain_args() -> Vec<String> {
    CHANNELS
        .iter()
        .flat_map(|n| [format!("--{n}"), format!("{n}.txt")])
        .collect()
}

/// Nine small ASCII channels (in g) of an ideal package in `dir`.
fn small_channels(dir: &Path, n: usize) {
    for (i, name) in CHANNELS.iter().enumerate() {
        let text: String = (0..n)
            .map(|k| format!("{}\n", (i + k) as f64 * 0.5))
            .collect();
        fs::write(dir.join(format!("{name}.txt")), text).unwrap();
    }
}

#[test]
fn every_channel_is_required_and_the_message_names_the_missing_one() {
    let dir = tempfile::tempdir().unwrap();
    small_channels(dir.path(), 3);
    let mut args = plain_args();
    args.drain(14..16); // --a3x
    args.extend(["--arms", "1.5", "--dt", "0.001"].map(String::from));
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let err = fails_in("nap9", dir.path(), &a, 2);
    assert!(err.contains("--a3x <SPEC>"), "{err}");
}

/// Runs nap9 on the small channels with `extra`; returns its stderr (it
/// must fail with exit 1 and leave no output file).
fn nap9_error(dir: &Path, extra: &[&str]) -> String {
    let mut args = plain_args();
    args.extend(extra.iter().map(|s| s.to_string()));
    args.extend(["-o", "out.dat"].map(String::from));
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let err = fails_in("nap9", dir, &a, 1);
    assert!(
        !dir.join("out.dat").exists(),
        "a failed run left its output"
    );
    let leftovers: Vec<_> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with(".nap-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    err
}

#[test]
fn bad_input_is_an_error_naming_the_channel_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    small_channels(d, 3);
    // Arms.
    let e = fails_in(
        "nap9",
        d,
        &[
            &plain_args().iter().map(String::as_str).collect::<Vec<_>>()[..],
            &["--arms", "1,2"],
        ]
        .concat(),
        2,
    );
    assert!(e.contains("expected R or R1,R2,R3, found 2 numbers"), "{e}");
    let e = fails_in(
        "nap9",
        d,
        &[
            &plain_args().iter().map(String::as_str).collect::<Vec<_>>()[..],
            &["--arms", "1.5,0,2"],
        ]
        .concat(),
        2,
    );
    assert!(e.contains("'0' is not a finite number > 0"), "{e}");
    // No time base.
    let e = nap9_error(d, &["--arms", "1.5"]);
    assert_eq!(
        e,
        "nap9: no sample interval: ASCII channels carry none; give --dt\n"
    );
    // A word in a channel.
    fs::write(d.join("a2z.txt"), "1\n2\nthree\n").unwrap();
    let e = nap9_error(d, &["--arms", "1.5", "--dt", "0.001"]);
    assert_eq!(
        e,
        "nap9: --a2z: a2z.txt:3: field 1: expected a number, found \"three\"\n"
    );
    // Lengths.
    fs::write(d.join("a2z.txt"), "1\n2\n").unwrap();
    let e = nap9_error(d, &["--arms", "1.5", "--dt", "0.001"]);
    assert!(
        e.contains("the channels differ in length") && e.contains("--a2z (a2z.txt): 2"),
        "{e}"
    );
    // ... unless --samples.
    let mut args = plain_args();
    args.extend(["--arms", "1.5", "--dt", "0.001", "--samples", "2"].map(String::from));
    let out = ok_in(
        "nap9",
        d,
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
    );
    assert_eq!(data_lines(&out).len(), 2);
    // A 7-column file without a column, and an angular column.
    fs::write(
        d.join("a2z.txt"),
        "0 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n0.002 1 2 3 4 5 6\n",
    )
    .unwrap();
    let e = nap9_error(d, &["--arms", "1.5", "--dt", "0.001"]);
    assert!(
        e.contains("--a2z: a2z.txt looks like a 7-column file") && e.contains("give a2z.txt:ax"),
        "{e}"
    );
    let mut args = plain_args();
    args[13] = "a2z.txt:wdotx".into();
    args.extend(["--arms", "1.5", "--dt", "0.001"].map(String::from));
    let e = fails_in(
        "nap9",
        d,
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        1,
    );
    assert!(
        e.contains("an accelerometer channel is a linear acceleration"),
        "{e}"
    );
    // A 7-column time column that disagrees with --dt.
    args[13] = "a2z.txt:az".into();
    let pos = args.iter().position(|a| a == "0.001").unwrap();
    args[pos] = "0.002".into();
    let e = fails_in(
        "nap9",
        d,
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        1,
    );
    assert!(
        e.contains("--a2z: a2z.txt:az: the time column steps 0.001 s, but --dt is 0.002 s"),
        "{e}"
    );
    // Two 7-column channels whose time columns differ (the ASCII channels
    // take their interval from them: no --dt).
    fs::write(
        d.join("t1.dat"),
        "0 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n0.002 1 2 3 4 5 6\n",
    )
    .unwrap();
    fs::write(
        d.join("t2.dat"),
        "0 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n0.0025 1 2 3 4 5 6\n",
    )
    .unwrap();
    let mut two = plain_args();
    two[1] = "t1.dat:ax".into();
    two[3] = "t2.dat:ay".into();
    two[13] = "a2z.txt:az".into();
    two.extend(["--arms", "1.5"].map(String::from));
    let e = fails_in(
        "nap9",
        d,
        &two.iter().map(String::as_str).collect::<Vec<_>>(),
        1,
    );
    assert_eq!(
        e,
        "nap9: --a0y and --a0x have different time columns: t2.dat:ay: sample 2 at 0.0025 s, \
         t1.dat:ax: at 0.002 s\n"
    );
    two[3] = "t1.dat:ay".into();
    assert_eq!(
        data_lines(&ok_in(
            "nap9",
            d,
            &two.iter().map(String::as_str).collect::<Vec<_>>()
        ))
        .len(),
        3
    );
    // A UDS channel whose DEL disagrees with --dt.
    fs::write(
        d.join("a2z.txt"),
        uds_channel(&[1.0, 2.0, 3.0], 0, 1e-4, "G'S", NumForm::Ieee),
    )
    .unwrap();
    let e = nap9_error(d, &["--arms", "1.5", "--dt", "0.001"]);
    assert!(
        e.contains("--dt 0.001 s disagrees with --a2z: a2z.txt: DEL 0.0001 s"),
        "{e}"
    );
    // A missing file.
    fs::remove_file(d.join("a2z.txt")).unwrap();
    let e = nap9_error(d, &["--arms", "1.5", "--dt", "0.001"]);
    assert!(e.starts_with("nap9: --a2z: cannot read a2z.txt: "), "{e}");
}

// ---------------------------------------------------------------------------
// The shipped example data (testdata/nap9) and the --help example.

/// The package of testdata/nap9: unequal arms, report-sized errors.
fn shipped_package() -> ErrorTerms {
    faulty(UNEQUAL, 0.03, 0.025, 2024)
}

/// The motion of testdata/nap9: the --help example's --omega0 40,-30,50.
fn shipped_motion() -> Motion {
    Motion {
        w0: Vec3::new(40.0, -30.0, 50.0),
    }
}

/// testdata/nap9's generated files, by name: the nine channels (in g, one
/// value per line), the package's error-term file and the true motion.
fn shipped_files() -> Vec<(String, Vec<u8>)> {
    let m = shipped_motion();
    let terms = shipped_package();
    let q = m.sensors(&terms);
    let mut files = Vec::new();
    for (i, name) in CHANNELS.iter().enumerate() {
        let text: String = q.iter().map(|s| fmt_f64(s[i] / G) + "\n").collect();
        files.push((format!("{name}.txt"), text.into_bytes()));
    }
    let mut e = Vec::new();
    let note = "package of testdata/nap9 (tests/nap9.rs, shipped_package): arms 1.2, 1.9, 2.4 in";
    nap_io::erterm::write_error_terms(&mut e, &terms, &[note]).unwrap();
    files.push(("package.dat".into(), e));
    let mut t = Vec::new();
    let mut w = nap_io::ExperimentalWriter::new(&mut t);
    w.comment("true motion of testdata/nap9 (tests/nap9.rs, shipped_motion)")
        .unwrap();
    for k in 0..SAMPLES {
        w.write(time(k), &m.truth(time(k))).unwrap();
    }
    w.finish().unwrap();
    files.push(("truth.dat".into(), t));
    files
}

/// testdata/nap9 is what the generator writes (set NAP9_REGENERATE=1 to
/// rewrite it).
#[test]
fn shipped_testdata_is_what_the_generator_writes() {
    let dir = root().join("testdata/nap9");
    for (name, bytes) in shipped_files() {
        let path = dir.join(&name);
        if std::env::var_os("NAP9_REGENERATE").is_some() {
            fs::write(&path, &bytes).unwrap();
        }
        assert!(
            fs::read(&path).unwrap() == bytes,
            "{} differs from the generator",
            path.display()
        );
    }
}

/// The commands of the --help example, run in a scratch directory holding a
/// copy of testdata/nap9: nap9 -> creatmat -> napfld recovers the true
/// motion of testdata/nap9/truth.dat.
#[test]
fn help_example_runs_on_the_shipped_data_and_recovers_the_truth() {
    let help = String::from_utf8(ok_in("nap9", &root(), &["--help"]).stdout).unwrap();
    let example: Vec<&str> = help
        .split_once("Example")
        .unwrap()
        .1
        .lines()
        .skip(1)
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    assert_eq!(example.len(), 4, "{help}");
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("testdata/nap9");
    fs::create_dir_all(&data).unwrap();
    for (name, _) in shipped_files() {
        fs::copy(root().join("testdata/nap9").join(&name), data.join(&name)).unwrap();
    }
    // The ISO-MME example reads the shipped series (read only).
    #[cfg(unix)]
    std::os::unix::fs::symlink(
        root().join("testdata/series"),
        dir.path().join("testdata/series"),
    )
    .unwrap();
    for line in &example {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words[0] {
            "nap9" | "creatmat" | "napfld" => ok_in(words[0], dir.path(), &words[1..]),
            other => panic!("unexpected command {other}"),
        };
    }
    // The ISO-MME example wrote its 701 samples of T01.
    let t01 = read_exp(&fs::read(dir.path().join("T01.dat")).unwrap());
    assert_eq!(t01.len(), 701);
    let truth = read_exp(&fs::read(data.join("truth.dat")).unwrap());
    let fld = read_trace(&dir.path().join("corrected.csv"));
    assert_eq!(fld.len(), truth.len());
    for (s, (t, x)) in fld.iter().zip(&truth) {
        // napfld's step is the record's first interval, tidied: equal to rounding.
        assert!((s.time - t).abs() <= 1e-12, "{} vs {t}", s.time);
        assert!(
            (s.truth - x).amax() <= 1e-6 * x.amax(),
            "t {t}: {} vs {x}",
            s.truth
        );
    }
}

// ---------------------------------------------------------------------------
// Every channel spec: ISO-MME (by code in a folder, a .mme, a zip; a channel
// file), CSV columns; NOVALUE, units; processing; a newcomer's slips.

/// The ISO codes of the nine channels of testdata/series (its `.chn`).
const T01_CODES: [&str; 9] = [
    "11HEADCG00H3ACX0",
    "11HEADCG00H3ACY0",
    "11HEADCG00H3ACZ0",
    "11HEADFR00H3ACY0",
    "11HEADFR00H3ACZ0",
    "11HEADLE00H3ACX0",
    "11HEADLE00H3ACZ0",
    "11HEADTP00H3ACX0",
    "11HEADTP00H3ACY0",
];

/// T01's arms (testdata/nap9/package.dat).
const T01_ARMS: &str = "1.2,1.9,2.4";

/// The sample lines of an ISO-MME channel file as written (its header
/// lines hold a colon, its samples do not).
fn iso_samples(path: &Path) -> Vec<String> {
    fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.contains(':') && !l.trim().is_empty())
        .map(|l| l.trim().to_string())
        .collect()
}

/// T01's sample `k` time, -0.02 + k * 1e-4 s, as the decimal it is.
fn t01_time(k: usize) -> f64 {
    (k as f64 - 200.0) / 1e4
}

/// Copies a folder tree.
fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for e in fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.path().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            fs::copy(e.path(), target).unwrap();
        }
    }
}

/// A copy of testdata/series/T01 in `dir` (so that a test can alter it).
fn t01_copy(dir: &Path) -> PathBuf {
    let t = dir.join("T01");
    copy_dir(&root().join("testdata/series/T01"), &t);
    t
}

/// The small channels' arguments with channel `name` read from `spec`,
/// then `extra`.
fn swapped(name: &str, spec: &str, extra: &[&str]) -> Vec<String> {
    let mut args = plain_args();
    let at = args.iter().position(|a| *a == format!("--{name}")).unwrap();
    args[at + 1] = spec.to_string();
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

/// nap9 in `dir` with `args` and `-o out.dat`: must fail with exit 1 and
/// leave nothing; its stderr.
fn nap9_refuses(dir: &Path, args: &[String]) -> String {
    let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
    a.extend(["-o", "out.dat"]);
    let before = fs::read_dir(dir).unwrap().count();
    let e = fails_in("nap9", dir, &a, 1);
    assert!(
        !dir.join("out.dat").exists(),
        "a failed run left its output"
    );
    assert_eq!(
        fs::read_dir(dir).unwrap().count(),
        before,
        "a failed run left a file"
    );
    e
}

/// The nine channel flags with `spec(i)` for channel i.
fn nine_args(spec: impl Fn(usize) -> String) -> Vec<String> {
    CHANNELS
        .iter()
        .enumerate()
        .flat_map(|(i, n)| [format!("--{n}"), spec(i)])
        .collect()
}

/// nap9 in `dir` with `args` and `extra`: must succeed quietly; its data
/// lines.
fn nap9_lines(dir: &Path, args: &[String], extra: &[&str]) -> Vec<String> {
    let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
    a.extend_from_slice(extra);
    let r = run_in("nap9", dir, &a, None);
    r.quiet_ok();
    data_lines(&r)
}

/// T01 through its ISO-MME codes gives the 7-column output of the same
/// samples exported as ASCII channels: every value column byte for byte,
/// and the times of the ISO time base (-0.02 s every 1e-4 s) where the
/// ASCII run starts at 0. The same from the test folder, its `.mme`, its
/// channel files, a `?` pattern, and a zip of the folder.
#[test]
fn iso_mme_channels_give_the_output_of_the_same_samples_as_ascii() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let t01 = t01_copy(d);
    // The ASCII export: each channel file's samples as written.
    for (i, n) in CHANNELS.iter().enumerate() {
        let s = iso_samples(&t01.join(format!("Channel/T01.00{}", i + 1)));
        assert_eq!(s.len(), 701);
        fs::write(d.join(format!("{n}.txt")), s.join("\n") + "\n").unwrap();
    }
    let ascii = nap9_lines(d, &plain_args(), &["--arms", T01_ARMS, "--dt", "0.0001"]);
    let by_code = nap9_lines(
        d,
        &nine_args(|i| format!("T01/T01.mme:{}", T01_CODES[i])),
        &["--arms", T01_ARMS],
    );
    assert_eq!(by_code.len(), 701);
    for (k, (a, b)) in ascii.iter().zip(&by_code).enumerate() {
        let (ta, va) = a.split_once(' ').unwrap();
        let (tb, vb) = b.split_once(' ').unwrap();
        assert_eq!(va, vb, "sample {k}");
        assert_eq!(ta.parse::<f64>().unwrap(), k as f64 / 1e4);
        assert_eq!(tb.parse::<f64>().unwrap(), t01_time(k), "sample {k}");
    }
    // The folder, channel files, a pattern: the same lines.
    let folder = nap9_lines(
        d,
        &nine_args(|i| format!("T01:{}", T01_CODES[i])),
        &["--arms", T01_ARMS],
    );
    assert_eq!(folder, by_code);
    let files = nap9_lines(
        d,
        &nine_args(|i| format!("T01/Channel/T01.00{}", i + 1)),
        &["--arms", T01_ARMS],
    );
    assert_eq!(files, by_code);
    let pattern = nap9_lines(
        d,
        &nine_args(|i| format!("T01/T01.mme:{}?", &T01_CODES[i][..15])),
        &["--arms", T01_ARMS],
    );
    assert_eq!(pattern, by_code);
    // A zip of the folder, the test inside it in its own folder.
    let zf = fs::File::create(d.join("T01.zip")).unwrap();
    let mut z = zip::ZipWriter::new(zf);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let mut names: Vec<PathBuf> = vec![t01.join("T01.mme")];
    names.extend(
        fs::read_dir(t01.join("Channel"))
            .unwrap()
            .map(|e| e.unwrap().path()),
    );
    for p in names {
        let rel = p.strip_prefix(d).unwrap().to_string_lossy().into_owned();
        z.start_file(rel, opts).unwrap();
        std::io::Write::write_all(&mut z, &fs::read(&p).unwrap()).unwrap();
    }
    z.finish().unwrap();
    let zipped = nap9_lines(
        d,
        &nine_args(|i| format!("T01.zip:{}", T01_CODES[i])),
        &["--arms", T01_ARMS],
    );
    assert_eq!(zipped, by_code);
    // The provenance names each channel's code and unit.
    let r = run_in(
        "nap9",
        d,
        &nine_args(|i| format!("T01/T01.mme:{}", T01_CODES[i]))
            .iter()
            .map(String::as_str)
            .chain(["--arms", T01_ARMS])
            .collect::<Vec<_>>(),
        None,
    );
    let out = String::from_utf8(r.stdout).unwrap();
    assert!(
        out.contains("# a0x: T01/Channel/T01.001 (ISO-MME 11HEADCG00H3ACX0, Unit g)"),
        "{out}"
    );
}

/// A logger's CSV with a time column and the nine channels as columns:
/// `FILE:NAME` and `FILE:#K` read them, in --linear-units, timed by the
/// time column; the output is T01's.
#[test]
fn csv_columns_are_channels_timed_by_their_time_column() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let t01 = root().join("testdata/series/T01");
    let cols: Vec<Vec<String>> = (0..9)
        .map(|i| iso_samples(&t01.join(format!("Channel/T01.00{}", i + 1))))
        .collect();
    for (name, sep) in [("all9.csv", ","), ("all9.tsv", "\t")] {
        let mut text = format!("Time (s){sep}{}\n", CHANNELS.join(sep));
        for k in 0..701 {
            let row: Vec<&str> = cols.iter().map(|c| c[k].as_str()).collect();
            text.push_str(&format!("{}{sep}{}\n", fmt_f64(t01_time(k)), row.join(sep)));
        }
        fs::write(d.join(name), text).unwrap();
    }
    let iso = nap9_lines(
        d,
        &nine_args(|i| format!("{}:{}", t01.join("T01.mme").display(), T01_CODES[i])),
        &["--arms", T01_ARMS],
    );
    let by_name = nap9_lines(
        d,
        &nine_args(|i| format!("all9.csv:{}", CHANNELS[i])),
        &["--arms", T01_ARMS],
    );
    assert_eq!(by_name, iso);
    let by_number = nap9_lines(
        d,
        &nine_args(|i| format!("all9.tsv:#{}", i + 2)),
        &["--arms", T01_ARMS],
    );
    assert_eq!(by_number, iso);
    // A CSV in m/s^2: --linear-units says so.
    let r = run_in(
        "nap9",
        d,
        &nine_args(|i| format!("all9.csv:{}", CHANNELS[i]))
            .iter()
            .map(String::as_str)
            .chain(["--arms", T01_ARMS, "--linear-units", "m/s2"])
            .collect::<Vec<_>>(),
        None,
    );
    r.quiet_ok();
    let first: Vec<f64> = data_lines(&r)[0]
        .split(' ')
        .map(|x| x.parse().unwrap())
        .collect();
    let v: f64 = cols[0][0].parse().unwrap();
    assert_eq!(first[1], v / 0.0254);
    // A column that is not there, a file named without a column.
    small_channels(d, 3);
    let e = nap9_refuses(d, &swapped("a0x", "all9.csv:b0x", &["--arms", "1.5"]));
    assert!(
        e.starts_with(
            "nap9: --a0x: all9.csv:1: no column \"b0x\"; the header has: #1 \"Time (s)\", #2 \
             \"a0x\""
        ),
        "{e}"
    );
    let e = nap9_refuses(d, &swapped("a0x", "all9.csv", &["--arms", "1.5"]));
    assert!(
        e.starts_with(
            "nap9: --a0x: all9.csv has a header row of columns (Time (s),a0x,a0y,a0z,a1y,a1z,\
             a2x,a2z,a3x,a3y): give all9.csv:NAME (a column's header) or all9.csv:#K"
        ),
        "{e}"
    );
}

/// A NOVALUE sample inside an ISO-MME channel is an error naming the file,
/// its line, the channel and the sample, with the flag that fills it;
/// --fill linear puts it on the line between its neighbours, --fill hold
/// repeats the one before.
#[test]
fn novalue_is_refused_unless_filled() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let t01 = t01_copy(d);
    let f = t01.join("Channel/T01.001");
    let text = fs::read_to_string(&f).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let first = lines.iter().position(|l| !l.contains(':')).unwrap();
    let (before, after): (f64, f64) = (
        lines[first + 299].trim().parse().unwrap(),
        lines[first + 301].trim().parse().unwrap(),
    );
    lines[first + 300] = "NOVALUE".into();
    fs::write(&f, lines.join("\n") + "\n").unwrap();
    let args = nine_args(|i| format!("T01:{}", T01_CODES[i]));
    let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
    a.extend(["--arms", T01_ARMS, "-o", "out.dat"]);
    let e = fails_in("nap9", d, &a, 1);
    assert_eq!(
        e,
        format!(
            "nap9: --a0x: T01/Channel/T01.001:{}: channel 11HEADCG00H3ACX0: sample 300 (t = \
             0.01 s) is NOVALUE; give a fill policy (linear or hold) to fill it: --fill linear \
             or --fill hold\n",
            first + 301
        )
    );
    assert!(!d.join("out.dat").exists());
    for (fill, want) in [
        ("linear", (before + after) / 2.0),
        ("hold", before),
        ("LINEAR", (before + after) / 2.0),
    ] {
        let lines = nap9_lines(d, &args, &["--arms", T01_ARMS, "--fill", fill]);
        let ax: f64 = lines[300].split(' ').nth(1).unwrap().parse().unwrap();
        let rel = (ax - want * G).abs() / (want * G).abs();
        assert!(rel <= 1e-15, "{fill}: {ax} vs {}", want * G);
    }
}

/// ISO-MME units: the channel's `Unit` converts (m/s**2 divides by
/// 0.0254); a unit of another quantity than the code's, or one not known,
/// is an error naming the file and the line of `Unit`.
#[test]
fn iso_mme_units_come_from_the_channel() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let t01 = t01_copy(d);
    let f = t01.join("Channel/T01.001");
    let text = fs::read_to_string(&f).unwrap();
    let unit_line = 1 + text.lines().position(|l| l.starts_with("Unit")).unwrap();
    let v0: f64 = iso_samples(&f)[0].parse().unwrap();
    let args = nine_args(|i| format!("T01:{}", T01_CODES[i]));
    let set_unit = |u: &str| {
        let t: String = text
            .lines()
            .map(|l| {
                if l.starts_with("Unit") {
                    format!("Unit                        :{u}\n")
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        fs::write(&f, t).unwrap();
    };
    set_unit("m/(s*s)");
    let lines = nap9_lines(d, &args, &["--arms", T01_ARMS]);
    let ax: f64 = lines[0].split(' ').nth(1).unwrap().parse().unwrap();
    assert_eq!(ax, v0 / 0.0254);
    let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
    a.extend(["--arms", T01_ARMS]);
    set_unit("rad/s");
    let e = fails_in("nap9", d, &a, 1);
    assert!(
        e.starts_with(&format!(
            "nap9: --a0x: T01/Channel/T01.001:{unit_line}: `Unit`: rad/s is an angular \
             velocity (rad/s), but the channel code's dimension AC is a linear acceleration"
        )),
        "{e}"
    );
    set_unit("furlongs/fortnight");
    let e = fails_in("nap9", d, &a, 1);
    assert!(
        e.starts_with(&format!(
            "nap9: --a0x: T01/Channel/T01.001:{unit_line}: `Unit`: \"furlongs/fortnight\" is \
             not a unit this toolchain knows"
        )),
        "{e}"
    );
    // --ignore-yunits takes the numbers in --linear-units, as for UDS (an
    // unknown unit is the ISO-MME reader's error all the same).
    set_unit("g");
    let lines = nap9_lines(
        d,
        &args,
        &[
            "--arms",
            T01_ARMS,
            "--ignore-yunits",
            "--linear-units",
            "in/s2",
        ],
    );
    let ax: f64 = lines[0].split(' ').nth(1).unwrap().parse().unwrap();
    assert_eq!(ax, v0);
}

/// Arms outside 0.2 to 12 in are refused, saying what they would be in the
/// other unit; --any-arms takes them.
#[test]
fn arms_outside_a_head_package_are_refused_with_the_other_unit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    small_channels(d, 3);
    let e = nap9_error(d, &["--arms", "30.48,48.26,60.96", "--dt", "0.0001"]);
    assert_eq!(
        e,
        "nap9: --arms 30.48,48.26,60.96 (in) is outside 0.2 to 12 in, the plausible range for a \
         head package; read as millimetres they would be 1.2,1.9,2.4 in: give --arms-unit mm; \
         or give --any-arms to use them as given\n"
    );
    let e = nap9_error(d, &["--arms", "1.5", "--arms-unit", "mm", "--dt", "0.0001"]);
    assert_eq!(
        e,
        format!(
            "nap9: --arms 1.5,1.5,1.5 mm is {} in, outside 0.2 to 12 in, the plausible range for a head \
             package; read as inches they would be in range: drop --arms-unit mm; or give \
             --any-arms to use them as given\n",
            ["0.059055"; 3].join(",")
        )
    );
    let e = nap9_error(d, &["--arms", "400", "--dt", "0.0001"]);
    assert!(
        e.contains("is outside 0.2 to 12 in") && !e.contains("millimetres"),
        "{e}"
    );
    let mut args = plain_args();
    args.extend(
        [
            "--arms",
            "30.48,48.26,60.96",
            "--dt",
            "0.0001",
            "--any-arms",
        ]
        .map(String::from),
    );
    let out = ok_in(
        "nap9",
        d,
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
    );
    assert_eq!(data_lines(&out).len(), 3);
    // In millimetres, the same as inches (25.4, 2 x 25.4 and 4 x 25.4 mm
    // divide exactly).
    let mm = nap9_lines(
        d,
        &plain_args(),
        &[
            "--arms",
            "25.4,50.8,101.6",
            "--arms-unit",
            "MM",
            "--dt",
            "0.0001",
        ],
    );
    let inch = nap9_lines(d, &plain_args(), &["--arms", "1,2,4", "--dt", "0.0001"]);
    assert_eq!(mm, inch);
}

/// A sample interval over 1 ms is warned about (impact data are sampled at
/// 10 kHz or more); the run goes on.
#[test]
fn a_long_sample_interval_is_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    small_channels(d, 3);
    let mut args = plain_args();
    args.extend(["--arms", "1.5", "--dt", "0.1"].map(String::from));
    let r = run_in(
        "nap9",
        d,
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        None,
    );
    r.ok();
    assert_eq!(
        r.stderr,
        "nap9: warning: the sample interval is 0.1 s, longer than 1.0 ms: head-impact data are \
         sampled at 10 kHz or more (is --dt in seconds?)\n"
    );
    assert_eq!(data_lines(&r).len(), 3);
    let mut args = plain_args();
    args.extend(["--arms", "1.5", "--dt", "0.001"].map(String::from));
    run_in(
        "nap9",
        d,
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        None,
    )
    .quiet_ok();
}

/// stdin can feed one whole channel; two would get the same data: refused
/// as a usage error, as expfile does. Columns of one 7-column stream may
/// share it.
#[test]
fn stdin_for_two_whole_channels_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    small_channels(d, 3);
    let mut args = plain_args();
    args[1] = "-".into();
    args[3] = "-".into();
    args.extend(["--arms", "1.5", "--dt", "0.001"].map(String::from));
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let r = run_in("nap9", d, &a, Some(b"1\n2\n3\n"));
    r.usage("`-` (stdin) can be given for one channel only");
    assert!(r.stdout.is_empty());
    args[3] = "-:ay".into();
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    run_in("nap9", d, &a, Some(b"1\n2\n3\n")).usage("(stdin)");
    // One whole channel from stdin is fine.
    args[3] = "a0y.txt".into();
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let r = run_in("nap9", d, &a, Some(b"0\n0.5\n1\n"));
    r.quiet_ok();
    assert_eq!(data_lines(&r).len(), 3);
}

/// `--a1x` names a sensor the package does not have: the message says
/// what location 1 carries instead of clap's "similar argument --a3x".
/// `--linear-units G` is taken ignoring case.
#[test]
fn sensor_slips_and_unit_case() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    small_channels(d, 3);
    let mut args = plain_args();
    args.extend(["--arms", "1.5", "--dt", "0.001", "--a1x", "a1y.txt"].map(String::from));
    let e = fails_in(
        "nap9",
        d,
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        2,
    );
    assert_eq!(
        e,
        "error: unexpected argument '--a1x': location 1 (on the x axis, rho_1) carries y and z \
         (--a1y, --a1z) sensors only; the nine are --a0x --a0y --a0z --a1y --a1z --a2x --a2z \
         --a3x --a3y\n\nFor more information, try '--help'.\n"
    );
    for (flag, loc) in [
        ("--a2y", "location 2 (on the y axis"),
        ("--a3z=x", "location 3 (on the z axis"),
    ] {
        let mut args = plain_args();
        args.extend(["--arms", "1.5", flag].map(String::from));
        let e = fails_in(
            "nap9",
            d,
            &args.iter().map(String::as_str).collect::<Vec<_>>(),
            2,
        );
        assert!(e.contains(loc), "{e}");
    }
    let upper = nap9_lines(
        d,
        &plain_args(),
        &["--arms", "1.5", "--dt", "0.001", "--linear-units", "G"],
    );
    let lower = nap9_lines(
        d,
        &plain_args(),
        &["--arms", "1.5", "--dt", "0.001", "--linear-units", "g"],
    );
    assert_eq!(upper, lower);
}

/// --help lays out the sensors and the three formulas one a line.
#[test]
fn help_lays_out_the_formulas() {
    let help = String::from_utf8(ok_in("nap9", &root(), &["--help"]).stdout).unwrap();
    for line in [
        "  wdot_x = (a2z - a0z)/(2 rho_2) - (a3y - a0y)/(2 rho_3)",
        "  wdot_y = (a3x - a0x)/(2 rho_3) - (a1z - a0z)/(2 rho_1)",
        "  wdot_z = (a1y - a0y)/(2 rho_1) - (a2x - a0x)/(2 rho_2)",
        "  location 1, on x at rho_1:       a1y a1z      (no x sensor)",
    ] {
        assert!(
            help.lines().any(|l| l == line),
            "no line {line:?} in:\n{help}"
        );
    }
    assert!(
        help.contains("--cfc <N>") && help.contains("16 bytes a sample"),
        "{help}"
    );
}

/// --zero subtracts each channel's mean over the window (here a constant
/// offset of 2 g before the event, so the output before it is exactly 0);
/// --cfc passes a constant unchanged (the filter's DC gain is 1) and
/// removes a tone far above the class; a rate the class cannot be carried
/// at is refused naming the channel.
#[test]
fn zero_offset_and_cfc_filter_each_raw_channel() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    const N: usize = 2000;
    // 2 g offset everywhere, an event of 10 g on a0x from sample 1000.
    for (i, name) in CHANNELS.iter().enumerate() {
        let text: String = (0..N)
            .map(|k| {
                let event = if i == 0 && k >= 1000 { 10.0 } else { 0.0 };
                format!("{}\n", 2.0 + event)
            })
            .collect();
        fs::write(d.join(format!("{name}.txt")), text).unwrap();
    }
    let zeroed = nap9_lines(
        d,
        &plain_args(),
        &["--arms", "1.5", "--dt", "0.0001", "--zero", "0,0.05"],
    );
    assert_eq!(zeroed.len(), N);
    // The window holds samples 0..=500; their mean is a sum of 501 equal
    // numbers divided by 501, off by at most 501 roundings of the 2 g in
    // in/s^2 (and the 12 g after the event by one rounding more).
    let slack = 501.0 * f64::EPSILON * 12.0 * G;
    for (k, l) in zeroed.iter().enumerate() {
        let v: Vec<f64> = l.split(' ').map(|x| x.parse().unwrap()).collect();
        // After the event, A1-18 and A1-19 with a0x = 10 g and rho = 1.5:
        // wdot_y = -a0x / 3, wdot_z = +a0x / 3.
        let ax = if k >= 1000 { 10.0 * G } else { 0.0 };
        let want = [ax, 0.0, 0.0, 0.0, -ax / 3.0, ax / 3.0];
        for (g, w) in v[1..].iter().zip(want) {
            assert!((g - w).abs() <= slack, "sample {k}: {l}");
        }
    }
    // A constant through CFC 60: unchanged to rounding.
    for (i, name) in CHANNELS.iter().enumerate() {
        let text: String = (0..N).map(|_| format!("{}\n", 1.0 + i as f64)).collect();
        fs::write(d.join(format!("{name}.txt")), text).unwrap();
    }
    let flat = nap9_lines(
        d,
        &plain_args(),
        &["--arms", "1.5", "--dt", "0.0001", "--cfc", "60"],
    );
    for l in &flat {
        let v: Vec<f64> = l.split(' ').map(|x| x.parse().unwrap()).collect();
        assert!((v[1] - G).abs() <= 1e-9 * G, "{l}");
    }
    // A 2 kHz tone on a0x, sampled at 10 kHz, through CFC 60 (its
    // corridor's stop band is -30 dB by 100 Hz... here 2 kHz): gone to
    // below 1e-3 of its amplitude away from the ends.
    let tone: String = (0..N)
        .map(|k| {
            format!(
                "{}\n",
                (2.0 * std::f64::consts::PI * 2000.0 * k as f64 * 1e-4).sin()
            )
        })
        .collect();
    fs::write(d.join("a0x.txt"), tone).unwrap();
    let filtered = nap9_lines(
        d,
        &plain_args(),
        &["--arms", "1.5", "--dt", "0.0001", "--cfc", "60"],
    );
    for l in &filtered[200..N - 200] {
        let ax: f64 = l.split(' ').nth(1).unwrap().parse().unwrap();
        assert!(ax.abs() <= 1e-3 * G, "{l}");
    }
    let e = nap9_error(d, &["--arms", "1.5", "--dt", "0.001", "--cfc", "1000"]);
    assert_eq!(
        e,
        "nap9: --a0x: a0x.txt: a sample rate of 1000 Hz is too low for CFC 1000: SAE J211-1 asks \
         for at least 10000 Hz (10 x CFC)\n"
    );
    // A window reaching outside the record (0 .. 0.1999 s) is refused, as
    // napcfc and naprun refuse it: its mean would be over part of it.
    let e = nap9_error(d, &["--arms", "1.5", "--dt", "0.0001", "--zero", "1,2"]);
    assert_eq!(
        e,
        "nap9: --a0x: a0x.txt: the zero-offset window 1 .. 2 s ends after the record's last \
         sample, at 0.1999 s\n"
    );
    for cfc in [&[][..], &["--cfc", "60"][..]] {
        let mut args = vec!["--arms", "1.5", "--dt", "0.0001", "--zero", "-0.5,0.001"];
        args.extend(cfc);
        assert_eq!(
            nap9_error(d, &args),
            "nap9: --a0x: a0x.txt: the zero-offset window -0.5 .. 0.001 s starts before the \
             record's first sample, at 0 s\n",
            "{cfc:?}"
        );
    }
}

/// Files of other tools given as a channel say what they are and which
/// tool reads them.
#[test]
fn a_file_of_another_tool_says_which_tool_reads_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    small_channels(d, 3);
    fs::copy(common::erterm("ERTERM009.DAT"), d.join("e.dat")).unwrap();
    let e = nap9_refuses(
        d,
        &swapped("a0x", "e.dat", &["--arms", "1.5", "--dt", "0.001"]),
    );
    assert_eq!(
        e,
        "nap9: --a0x: e.dat is an error-term file, not a channel: creatmat, naplab --errors and \
         napcal plan read it\n"
    );
    fs::write(d.join("lab.csv"), "time,wx,wy,wz\n0,1,2,3\n").unwrap();
    let e = nap9_refuses(
        d,
        &swapped("a0x", "lab.csv", &["--arms", "1.5", "--dt", "0.001"]),
    );
    assert!(
        e.starts_with(
            "nap9: --a0x: lab.csv is a trace (csv layout), not a channel: conv, napfld --input"
        ),
        "{e}"
    );
    let t01 = root().join("testdata/series/T01");
    fs::copy(t01.join("Channel/T01.chn"), d.join("list.txt")).unwrap();
    let e = nap9_refuses(
        d,
        &swapped("a0x", "list.txt", &["--arms", "1.5", "--dt", "0.001"]),
    );
    assert!(
        e.starts_with(
            "nap9: --a0x: list.txt is an ISO-MME channel listing (.chn), not one channel"
        ),
        "{e}"
    );
    let e = nap9_refuses(
        d,
        &swapped(
            "a0x",
            t01.to_str().unwrap(),
            &["--arms", "1.5", "--dt", "0.001"],
        ),
    );
    assert!(
        e.contains("names an ISO-MME test, not one channel: add :CODE"),
        "{e}"
    );
}
