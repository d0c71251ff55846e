//! napfld through the built binaries: the report's verification runs, the
//! residual table, and bad input.

use crate::common;
use crate::common::{assert_fails, testdata, Dir, TEST6_PULSES};
use nap_core::constants::G;
use nap_core::TraceSample;
use nap_io::TraceReader;

fn trace(text: &str) -> Vec<TraceSample> {
    TraceReader::new(text.as_bytes(), "t")
        .unwrap()
        .map(|s| s.unwrap())
        .collect()
}

/// Largest |corrected - true| (angular rad/s^2, linear g).
fn residual(truth: &[TraceSample], corrected: &[TraceSample]) -> (f64, f64) {
    assert_eq!(truth.len(), corrected.len());
    truth
        .iter()
        .zip(corrected)
        .fold((0.0, 0.0), |(a, l), (t, c)| {
            assert_eq!(t.time, c.time);
            let d = c.truth - t.truth;
            (
                f64::max(a, d.fixed_rows::<3>(0).amax()),
                f64::max(l, d.fixed_rows::<3>(3).amax() / G),
            )
        })
}

/// naplab with `pulses`, creatmat, napfld: (lab, corrected).
fn verify(
    d: &Dir,
    erterm: &str,
    pulses: &[&str],
    fld: &[&str],
) -> (Vec<TraceSample>, Vec<TraceSample>) {
    let e = testdata(&format!("erterm/{erterm}.DAT"));
    let o = d.run(
        "naplab",
        &[&["--errors", e.as_str(), "-o", "lab.csv"], pulses].concat(),
    );
    assert!((o.code == 0), "{}", o.stderr.clone());
    let o = d.run("creatmat", &[&e, "-o", "c.coef"]);
    assert!((o.code == 0), "{}", o.stderr.clone());
    let o = d.run(
        "napfld",
        &[&["--coef", "c.coef", "--input", "lab.csv"], fld].concat(),
    );
    assert!((o.code == 0), "{}", o.stderr.clone());
    (trace(&d.read("lab.csv")), trace(o.out()))
}

#[test]
fn tests_2_4_6_rk4_leaves_under_1e_4_g() {
    // Tests 2, 4, 6: ERTERM001, 002, 009; the report was left with 29-35 g.
    for m in ["ERTERM001", "ERTERM002", "ERTERM009"] {
        let d = Dir::new();
        let (lab, fld) = verify(&d, m, &TEST6_PULSES, &[]);
        let apparent = lab
            .iter()
            .map(|s| s.measured.fixed_rows::<3>(3).amax() / G)
            .fold(0.0, f64::max);
        let (ang, lin) = residual(&lab, &fld);
        assert!(apparent > 2000.0, "{m}: apparent {apparent} g");
        assert!(lin <= 1e-4, "{m}: linear residual {lin} g");
        assert!(ang <= 1e-3, "{m}: angular residual {ang} rad/s^2");
    }
}

#[test]
fn test_6_euler_is_napfldeul() {
    let d = Dir::new();
    let (lab, fld) = verify(&d, "ERTERM009", &TEST6_PULSES, &["--method", "euler"]);
    let (_, lin) = residual(&lab, &fld);
    // NAPFLDEUL's residual for Test 6: about 29 g.
    assert!((25.0..35.0).contains(&lin), "euler residual {lin} g");
}

#[test]
fn test_20_corrected_peak_is_10000_within_1() {
    let d = Dir::new();
    let (_, fld) = verify(
        &d,
        "ERTERM012",
        &[
            "--wdot-y",
            "halfsine:10000,0.1",
            "--acc-x",
            "halfsine:50,0.1",
        ],
        &[],
    );
    let peak = fld.iter().map(|s| s.truth[1]).fold(f64::MIN, f64::max);
    assert!((peak - 10_000.0).abs() <= 1.0, "corrected peak {peak}");
}

#[test]
fn report_layout_input_and_reference_table() {
    let d = Dir::new();
    let e = testdata("erterm/ERTERM009.DAT");
    let o = d.run(
        "naplab",
        &[
            &[
                "--errors",
                e.as_str(),
                "--format",
                "report",
                "-o",
                "lab.txt",
            ],
            &TEST6_PULSES[..],
        ]
        .concat(),
    );
    assert!((o.code == 0));
    d.run("creatmat", &[&e, "-o", "c.coef"]);
    let o = d.run(
        "napfld",
        &[
            "--coef",
            "c.coef",
            "--input",
            "lab.txt",
            "--reference",
            "lab.txt",
            "-o",
            "f.csv",
        ],
    );
    assert!((o.code == 0), "{}", o.stderr.clone());
    let table = o.stderr.clone();
    assert!(
        table.contains("residual against lab.txt (101 samples)"),
        "{table}"
    );
    for ch in ["wdotx", "wdoty", "wdotz", "rx", "ry", "rz"] {
        assert!(table.lines().any(|l| l.starts_with(ch)), "{table}");
    }
    // The table's figure is the largest |corrected - true| of the files.
    let (_, lin) = residual(&trace(&d.read("lab.txt")), &trace(&d.read("f.csv")));
    let rz: f64 = table
        .lines()
        .find(|l| l.starts_with("rz"))
        .unwrap()
        .split_whitespace()
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!((rz - lin).abs() <= 1e-6 * lin, "{rz} vs {lin}");
}

#[test]
fn a_7_column_input_is_corrected_too() {
    // The same record as a 7-column file (measured columns, in/s^2).
    let d = Dir::new();
    let (lab, fld) = verify(&d, "ERTERM009", &TEST6_PULSES, &[]);
    let mut text = String::new();
    for s in &lab {
        let m = s.measured;
        text += &format!(
            "{} {} {} {} {} {} {}\n",
            s.time, m[3], m[4], m[5], m[0], m[1], m[2]
        );
    }
    d.write("m.txt", &text);
    let o = d.run("napfld", &["--coef", "c.coef", "--input", "m.txt"]);
    assert!((o.code == 0), "{}", o.stderr.clone());
    let (_, lin) = residual(&lab, &trace(o.out()));
    let (_, lin0) = residual(&lab, &fld);
    assert!(lin <= 1e-4 && (lin - lin0).abs() <= 1e-6, "{lin} vs {lin0}");
}

fn bad(files: &[(&str, &str)], args: &[&str], needle: &str) {
    let d = Dir::new();
    d.run(
        "creatmat",
        &[&testdata("erterm/ERTERM009.DAT"), "-o", "c.coef"],
    );
    for (n, t) in files {
        d.write(n, t);
    }
    let before = d.listing();
    let o = d.run("napfld", &[args, &["-o", "out.csv"]].concat());
    assert_fails(&o, "napfld", needle);
    assert_eq!(d.listing(), before, "no output left behind");
}

#[test]
fn singular_coefficients_are_refused() {
    let d = Dir::new();
    let o = d.run("creatmat", &[&testdata("erterm/ERTERM009.DAT")]);
    // Zero the whole [A+I] block.
    let text = o.out().to_string();
    let mut out = String::new();
    let mut in_a = false;
    for l in text.lines() {
        if l.starts_with("# [") {
            in_a = l == "# [A+I]";
            out += l;
        } else if in_a && !l.trim().is_empty() {
            out += "0 0 0 0 0 0";
        } else {
            out += l;
        }
        out += "\n";
    }
    let cut = out.find("# [C]").unwrap();
    bad(
        &[("s.coef", &out[..cut])],
        &["--coef", "s.coef", "--wdot-y", "halfsine:1,0.1"],
        "singular",
    );
}

#[test]
fn a_time_that_does_not_increase_names_its_line() {
    let t = "0 0 0 0 0 0 0\n0.001 0 0 0 0 0 0\n0.0005 0 0 0 0 0 0\n";
    bad(
        &[("m.txt", t)],
        &["--coef", "c.coef", "--input", "m.txt"],
        "m.txt:3:",
    );
}

#[test]
fn a_file_of_another_kind_is_refused() {
    // An error-term file is not a measured record.
    let e = std::fs::read_to_string(testdata("erterm/ERTERM009.DAT")).unwrap();
    bad(
        &[("e.dat", &e)],
        &["--coef", "c.coef", "--input", "e.dat"],
        "e.dat:",
    );
}

#[test]
fn nan_in_a_trace_names_its_line() {
    let t = "time,wx,wy,wz,rx,ry,rz,wdotx,wdoty,wdotz,qdotx,qdoty,qdotz,gdotx,gdoty,gdotz\n\
             0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0,0,0,0,NaN,0,0,0,0,0\n";
    bad(
        &[("t.csv", t)],
        &["--coef", "c.coef", "--input", "t.csv"],
        "t.csv:3:",
    );
}

#[test]
fn an_overflowing_correction_is_refused_and_leaves_no_file() {
    // 1e308 in/s^2 through [C] (entries above 1 for ERTERM012's angular
    // rows) overflows to inf: the formatter threads refuse to write it and
    // the uncommitted output is removed.
    let d = Dir::new();
    d.run(
        "creatmat",
        &[&testdata("erterm/ERTERM012.DAT"), "-o", "c.coef"],
    );
    let mut t = String::new();
    for i in 0..5000 {
        let v = if i == 4000 { "1e308" } else { "0" };
        t += &format!("{} {v} 0 {v} 0 0 0\n", i as f64 / 1000.0);
    }
    d.write("m.txt", &t);
    let before = d.listing();
    let o = d.run(
        "napfld",
        &["--coef", "c.coef", "--input", "m.txt", "-o", "out.csv"],
    );
    assert_fails(&o, "napfld", "not a finite number");
    assert_eq!(d.listing(), before, "no output left behind");
}

#[test]
fn report_layout_output_without_end_reads_the_record_first() {
    let d = Dir::new();
    let (lab, _) = verify(&d, "ERTERM009", &TEST6_PULSES, &[]);
    let o = d.run(
        "napfld",
        &[
            "--coef", "c.coef", "--input", "lab.csv", "--format", "report",
        ],
    );
    assert!(o.code == 0, "{}", o.stderr);
    let out = o.out();
    // FTIME in the header is the record's last time.
    assert_eq!(out.lines().nth(1).unwrap(), " 0.0 0.001 0.1 0.0");
    assert_eq!(trace(out).len(), lab.len());
}

/// `napfld --at`: the corrected linear acceleration at a point of the head
/// against the exact kinematics of the point, a_P = a_0 + wdot x r + w x (w
/// x r) in body axes (the rigid-body identity nap-core's
/// `criteria::transfer` tests against attitude matrices), with w the exact
/// integral of the body angular acceleration from omega0.
mod at_point {
    use super::*;
    use nap_core::Vec3;
    use std::f64::consts::PI;

    /// The point: a head CG 1.5 in forward, 0.5 in left, 2.5 in above the
    /// package origin (J211 axes: z down).
    const R: [f64; 3] = [1.5, -0.5, -2.5];
    const OMEGA0: [f64; 3] = [10.0, -20.0, 15.0];

    /// The rows of a csv trace.
    fn rows(text: &str) -> Vec<Vec<f64>> {
        common::csv_rows(text)
    }

    /// Largest |got - exact| / |exact| of rx ry rz over the run, and the
    /// same per sample as (t, error, |exact| in/s^2).
    fn compare(got: &[Vec<f64>], exact: impl Fn(f64) -> Vec3) -> Vec<(f64, f64, f64)> {
        got.iter()
            .map(|r| {
                let a = exact(r[0]);
                let g = Vec3::new(r[4], r[5], r[6]) * G;
                (r[0], (g - a).norm(), a.norm())
            })
            .collect()
    }

    fn run(d: &Dir, erterm: &str, pulses: &[&str], dt: &str) -> Vec<Vec<f64>> {
        let e = testdata(&format!("erterm/{erterm}.DAT"));
        let w0 = format!("{},{},{}", OMEGA0[0], OMEGA0[1], OMEGA0[2]);
        let r = format!("{},{},{}", R[0], R[1], R[2]);
        let mut lab = vec![
            "--errors",
            e.as_str(),
            "--omega0",
            w0.as_str(),
            "--dt",
            dt,
            "-o",
            "lab.csv",
        ];
        lab.extend_from_slice(pulses);
        d.run("naplab", &lab).quiet_ok();
        d.run("creatmat", &[&e, "-o", "c.coef"]).quiet_ok();
        d.run(
            "napfld",
            &[
                "--coef", "c.coef", "--input", "lab.csv", "--omega0", &w0, "--at", &r, "-o",
                "cg.csv",
            ],
        )
        .quiet_ok();
        // --at-unit mm: the same point in millimetres, the same numbers.
        let mm = format!("{},{},{}", R[0] * 25.4, R[1] * 25.4, R[2] * 25.4);
        d.run(
            "napfld",
            &[
                "--coef",
                "c.coef",
                "--input",
                "lab.csv",
                "--omega0",
                &w0,
                "--at",
                &mm,
                "--at-unit",
                "mm",
                "-o",
                "mm.csv",
            ],
        )
        .quiet_ok();
        let (a, b) = (rows(&d.read("cg.csv")), rows(&d.read("mm.csv")));
        for (x, y) in a.iter().zip(&b) {
            for c in 4..7 {
                assert!((x[c] - y[c]).abs() <= 1e-12 * x[c].abs().max(1.0));
            }
        }
        a
    }

    /// Constant angular accelerations about three axes from a nonzero
    /// omega0 (so w turns direction), constant linear acceleration, the
    /// report's ERTERM009 package. Every input the correction sees is a
    /// polynomial of degree <= 2 in t (w is linear, the package's
    /// centripetal errors quadratic), which the cubic interpolation and RK4
    /// (Simpson's rule here) integrate exactly: napfld recovers w and the
    /// corrected accelerations to rounding, so a_P agrees to 1e-9.
    #[test]
    fn constant_rates_about_all_axes_agree_to_1e_9() {
        let d = Dir::new();
        let c = [3000.0, -2000.0, 4000.0];
        let a0 = [20.0, -10.0, 5.0];
        let got = run(
            &d,
            "ERTERM009",
            &[
                "--wdot-x",
                "const:3000",
                "--wdot-y",
                "const:-2000",
                "--wdot-z",
                "const:4000",
                "--acc-x",
                "const:20",
                "--acc-y",
                "const:-10",
                "--acc-z",
                "const:5",
            ],
            "0.001",
        );
        assert_eq!(got.len(), 101);
        let r = Vec3::from(R);
        let exact = |t: f64| {
            let wdot = Vec3::from(c);
            let w = Vec3::from(OMEGA0) + wdot * t;
            Vec3::from(a0) * G + wdot.cross(&r) + w.cross(&w.cross(&r))
        };
        for (t, err, mag) in compare(&got, exact) {
            assert!(err <= 1e-9 * mag, "t = {t}: |error| {err} of {mag} in/s^2");
        }
        // Not the origin's: the transfer is large here (w reaches 480 rad/s).
        let last = &got[100];
        assert!((last[4] - 20.0).abs() > 100.0);
    }

    /// Sines about all three axes with the perfect package (ERTERM000, so
    /// the correction is the identity and only napfld's estimate of w can
    /// err): w is integrated by RK4 with the inputs at each stage's time,
    /// the midpoint ones interpolated by the cubic through four samples.
    /// For w' = f(t) that is Simpson's rule with f(t + dt/2) interpolated:
    /// per step, Simpson's error dt^5 max|f''''| / 2880 plus 4/6 dt times
    /// the cubic's error at a midpoint, at most (0.5 0.5 1.5 2.5 / 4!) dt^4
    /// max|f''''| = 0.0390625 dt^4 max|f''''| (the one-sided stencil at
    /// the record's start; 0.0234 centred). So |dw_i(t)| <= 0.026389 t dt^4
    /// max|f_i''''|, with max|f''''| = A (2 pi f)^4 for a sine, and the
    /// point's error |dw x (w x r) + w x (dw x r) + dw x (dw x r)| <= (2|w|
    /// |dw| + |dw|^2) |r|. The test asserts that bound at every sample, and
    /// that the bound (hence the error) is below 1e-9 of |a_P| here.
    #[test]
    fn sines_about_all_axes_agree_within_the_integration_bound() {
        let d = Dir::new();
        // (amplitude rad/s^2, frequency Hz, phase rad) per axis.
        let s = [(2000.0, 5.0, 0.0), (-1500.0, 4.0, 0.5), (1000.0, 7.0, 1.0)];
        let lin = [(30.0, 5.0, 0.0), (40.0, 0.0, PI / 2.0), (12.0, 9.0, 0.3)];
        let specs: Vec<String> = s
            .iter()
            .chain(&lin)
            .map(|(a, f, p)| format!("sine:{a},{f},{p}"))
            .collect();
        let names = [
            "--wdot-x", "--wdot-y", "--wdot-z", "--acc-x", "--acc-y", "--acc-z",
        ];
        let pulses: Vec<&str> = names
            .iter()
            .zip(&specs)
            .flat_map(|(n, s)| [*n, s.as_str()])
            .collect();
        let got = run(&d, "ERTERM000", &pulses, "0.0001");
        assert_eq!(got.len(), 1001);
        let r = Vec3::from(R);
        let sine = |(a, f, p): (f64, f64, f64), t: f64| a * (2.0 * PI * f * t + p).sin();
        let integral = |(a, f, p): (f64, f64, f64), t: f64| {
            a / (2.0 * PI * f) * (p.cos() - (2.0 * PI * f * t + p).cos())
        };
        let wdot = |t: f64| Vec3::new(sine(s[0], t), sine(s[1], t), sine(s[2], t));
        let w = |t: f64| {
            Vec3::from(OMEGA0) + Vec3::new(integral(s[0], t), integral(s[1], t), integral(s[2], t))
        };
        let a0 = |t: f64| Vec3::new(sine(lin[0], t), sine(lin[1], t), sine(lin[2], t)) * G;
        let exact = |t: f64| a0(t) + wdot(t).cross(&r) + w(t).cross(&w(t).cross(&r));
        let dt: f64 = 1e-4;
        let m4: Vec<f64> = s
            .iter()
            .map(|(a, f, _)| a.abs() * (2.0 * PI * f).powi(4))
            .collect();
        let mut worst: f64 = 0.0;
        for (t, err, mag) in compare(&got, exact) {
            let dw = m4
                .iter()
                .map(|m| (0.026389 * t * dt.powi(4) * m).powi(2))
                .sum::<f64>()
                .sqrt();
            let bound = (2.0 * w(t).norm() * dw + dw * dw) * r.norm();
            // Rounding: a few ulps of the largest term, |w|^2 |r|.
            let rounding = 1e-13 * (mag + w(t).norm_squared() * r.norm());
            assert!(
                err <= bound + rounding,
                "t = {t}: |error| {err} above the bound {bound}"
            );
            assert!(bound <= 1e-9 * mag, "t = {t}: bound {bound} of {mag}");
            worst = worst.max(err / mag);
        }
        assert!(worst <= 1e-9, "{worst}");
    }
}

/// `--isomme`: the corrected outputs as an ISO-MME test (docs/FORMATS.md
/// "ISO-MME out").
mod isomme_out {
    use crate::common::{testdata, Dir};
    use nap_io::isomme::{Fill, IsoTest};

    fn lab(dir: &Dir) {
        dir.run(
            "naplab",
            &[
                "--errors",
                &testdata("erterm/ERTERM009.DAT"),
                "--acc-x",
                "halfsine:80,0.01",
                "--wdot-y",
                "halfsine:6000,0.012",
                "--dt",
                "0.0001",
                "--end",
                "0.05",
                "-o",
                "lab.csv",
            ],
        )
        .quiet_ok();
        dir.run(
            "creatmat",
            &[&testdata("erterm/ERTERM009.DAT"), "-o", "E.coef"],
        )
        .quiet_ok();
    }

    #[test]
    fn every_channel_holds_the_traces_column_with_nap_codes() {
        let dir = Dir::new();
        lab(&dir);
        for (at, zip) in [(false, false), (true, true)] {
            let target = if zip { "fld.zip" } else { "fld" };
            let mut args = vec![
                "--coef", "E.coef", "--input", "lab.csv", "-o", "fld.csv", "--isomme", target,
            ];
            if at {
                args.extend(["--at", "1,0,-2"]);
            }
            dir.run("napfld", &args).quiet_ok();
            let rows = crate::common::csv_rows(&dir.read("fld.csv"));
            let mut t = IsoTest::open(&dir.join(target)).unwrap();
            let fine = if at { "00" } else { "CG" };
            // (code, trace column)
            let cases = [
                (format!("11HEAD{fine}00H3ACX0"), 4),
                (format!("11HEAD{fine}00H3ACY0"), 5),
                (format!("11HEAD{fine}00H3ACZ0"), 6),
                ("11HEADCG00H3AAX0".to_string(), 7),
                ("11HEADCG00H3AAY0".to_string(), 8),
                ("11HEADCG00H3AAZ0".to_string(), 9),
                ("11HEADCG00H3AVX0".to_string(), 1),
                ("11HEADCG00H3AVY0".to_string(), 2),
                ("11HEADCG00H3AVZ0".to_string(), 3),
            ];
            assert_eq!(t.channels().len(), 9);
            for (code, col) in cases {
                let ch = t.read_channel(&code).unwrap();
                assert_eq!(ch.uniform().unwrap(), (0.0, 0.0001), "{code}");
                // In the file's unit (g, rad/s^2, rad/s): the trace's numbers.
                let v = ch.values_raw(Fill::Refuse).unwrap();
                let want: Vec<f64> = rows.iter().map(|r| r[col]).collect();
                assert_eq!(v, want, "{code}");
            }
            let mme = t.mme().unwrap();
            assert_eq!(mme.value("Laboratory test ref. number"), Some("fld"));
            let comment = mme.get_all("Comments").last().unwrap().to_string();
            let want = if at {
                "nap napfld 0.1.0: corrected with the coefficients E.coef; \
                 linear acceleration at (1.0, 0.0, -2.0) in, package axes"
            } else {
                "nap napfld 0.1.0: corrected with the coefficients E.coef"
            };
            assert_eq!(comment, want);
        }
    }

    #[test]
    fn without_o_only_the_test_is_written() {
        let dir = Dir::new();
        lab(&dir);
        let r = dir.run(
            "napfld",
            &["--coef", "E.coef", "--input", "lab.csv", "--isomme", "T"],
        );
        r.quiet_ok();
        assert!(r.stdout.is_empty());
        assert_eq!(dir.listing(), ["E.coef", "T", "lab.csv"]);
        // An output that is the input is refused before anything is written.
        let r = dir.run(
            "napfld",
            &[
                "--coef", "E.coef", "--input", "lab.csv", "--isomme", "lab.csv",
            ],
        );
        assert_eq!(r.code, 1, "{}", r.stderr);
        assert_eq!(dir.listing(), ["E.coef", "T", "lab.csv"]);
    }
}
