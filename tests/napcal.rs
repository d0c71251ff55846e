//! napcal against creatmat: simulated Table 3-1 campaigns of the shipped
//! error-term matrices must give back the coefficients that creatmat
//! computes from the matrices themselves (`Coefficients::from_error_terms`,
//! never napcal's own output), with noise within their reported standard
//! errors; incomplete campaigns must be refused with the missing tests
//! named; and a fitted file must correct the report's Test 6 as well as
//! creatmat's.

use crate::common::{erterm, ok_in, run_in, Run, TEST6_PULSES};
use std::fs;
use std::path::{Path, PathBuf};

use nap_core::calib::{self, Campaign, Noise, Normal, Record};
use nap_core::{Channel, Coefficients, Model, SystemMatrices, TraceSample};
use nap_io::trace::{ReportHeader, TraceFormat, TraceReader, TraceWriter};

/// The coefficients held by a coefficient file.
fn coefficients(path: &Path) -> Coefficients {
    let text = fs::read(path).unwrap();
    nap_io::read_coefficients(&text[..], &path.display().to_string())
        .unwrap()
        .coefficients()
}

/// Largest |a - b| relative to |b| (absolute where |b| < 1e-12: the zeros).
fn worst_relative(a: &Coefficients, b: &Coefficients) -> (f64, String) {
    let mut worst = (0.0f64, String::new());
    for c in Channel::ALL {
        for k in 0..13 {
            let (x, y) = (a.get(c, k), b.get(c, k));
            let d = (x - y).abs();
            let r = if y.abs() < 1e-12 { d } else { d / y.abs() };
            if r > worst.0 {
                worst = (r, Coefficients::name(c, k));
            }
        }
    }
    worst
}

/// The numbers of a csv trace (header skipped), row by row.
fn trace_values(path: &Path) -> Vec<Vec<f64>> {
    fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// napfld's residual table on stderr: the six max |corrected - true|.
fn residuals(out: &Run) -> Vec<f64> {
    let text = &out.stderr;
    let v: Vec<f64> = text
        .lines()
        .filter(|l| {
            ["wdotx", "wdoty", "wdotz", "rx ", "ry ", "rz "]
                .iter()
                .any(|c| l.starts_with(c))
        })
        .map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(v.len(), 6, "{text}");
    v
}

/// `napcal plan` then `napcal fit` in `dir`; returns the fitted file.
fn plan_and_fit(dir: &Path, errfile: &str, plan_args: &[&str]) -> PathBuf {
    let mut args = vec!["plan", errfile, "--dir", "cal"];
    args.extend_from_slice(plan_args);
    ok_in("napcal", dir, &args);
    ok_in(
        "napcal",
        dir,
        &[
            "fit",
            "--manifest",
            "cal/manifest.txt",
            "-o",
            "fit.coef",
            "--report",
            "fit.txt",
        ],
    );
    dir.join("fit.coef")
}

#[test]
fn noise_free_campaign_gives_creatmats_coefficients_and_correction() {
    for name in ["ERTERM004.DAT", "ERTERMA.DAT"] {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let errfile = erterm(name);
        let errfile = errfile.to_str().unwrap();
        let fitted = plan_and_fit(d, errfile, &[]);
        ok_in("creatmat", d, &[errfile, "-o", "exact.coef"]);
        let (worst, at) =
            worst_relative(&coefficients(&fitted), &coefficients(&d.join("exact.coef")));
        eprintln!("{name}: max |napcal - creatmat| relative {worst:.3e} ({at})");
        assert!(worst <= 1e-9, "{name}: {worst:e} at {at}");

        // The same napfld correction of a record neither was fitted to.
        ok_in(
            "naplab",
            d,
            &[
                "--errors",
                errfile,
                "--wdot-x",
                "halfsine:8000,0.05",
                "--wdot-z",
                "sine:3000,30",
                "--acc-y",
                "halfsine:40,0.05",
                "--dt",
                "0.0005",
                "--end",
                "0.05",
                "-o",
                "lab.csv",
            ],
        );
        for (coef, out) in [("fit.coef", "f.csv"), ("exact.coef", "e.csv")] {
            ok_in(
                "napfld",
                d,
                &["--coef", coef, "--input", "lab.csv", "-o", out],
            );
        }
        let (f, e) = (
            trace_values(&d.join("f.csv")),
            trace_values(&d.join("e.csv")),
        );
        assert_eq!(f.len(), e.len());
        // Columns compared on the scale of their group (time, w, r, wdot,
        // q, gdot): a nominally zero column holds rounding-level values.
        let group = |col: usize| match col {
            0 => 0..1,
            1..=3 => 1..4,
            4..=6 => 4..7,
            7..=9 => 7..10,
            10..=12 => 10..13,
            _ => 13..16,
        };
        for col in 0..16 {
            let scale = e
                .iter()
                .flat_map(|r| r[group(col)].iter().map(|v| v.abs()))
                .fold(0.0, f64::max)
                .max(1e-300);
            let diff = f
                .iter()
                .zip(&e)
                .map(|(a, b)| (a[col] - b[col]).abs())
                .fold(0.0, f64::max);
            assert!(
                diff <= 1e-9 * scale,
                "{name} column {col}: {diff:e} of {scale:e}"
            );
        }
    }
}

/// Simulates a campaign and passes every record through a trace file (in
/// memory) and its reader, as `napcal fit` reads them.
fn records_via_files(
    sys: &SystemMatrices,
    campaign: &Campaign,
    noise: Noise,
    seed: u64,
) -> Vec<Record> {
    let grid = campaign.grid().unwrap();
    let mut rng = Normal::new(seed);
    let header = ReportHeader::new(0.0, grid.dt, grid.t(grid.steps), nap_core::Arms::equal(1.5));
    campaign
        .runs()
        .iter()
        .map(|run| {
            let mut w = TraceWriter::new(Vec::new(), TraceFormat::Csv, &header).unwrap();
            for s in calib::simulate(sys, run, grid, noise, &mut rng) {
                w.write(&s).unwrap();
            }
            let bytes = w.finish().unwrap();
            let samples: Vec<TraceSample> = TraceReader::new(&bytes[..], &run.name)
                .unwrap()
                .collect::<Result<_, _>>()
                .unwrap();
            Record::from_samples(&run.name, &samples).unwrap()
        })
        .collect()
}

#[test]
fn noisy_coefficients_lie_within_four_standard_errors_over_20_seeds() {
    // 0.5 g RMS on the linear, 50 rad/s^2 on the angular channels.
    let noise = Noise {
        linear_g: 0.5,
        angular: 50.0,
    };
    let campaign = Campaign {
        duration: 0.2,
        ..Campaign::default()
    };
    for name in ["ERTERM004.DAT", "ERTERMA.DAT"] {
        let terms = nap_io::read_error_terms_path(erterm(name).to_str().unwrap()).unwrap();
        let truth = Coefficients::from_error_terms(&terms, Model::Exact);
        let sys = SystemMatrices::from_coefficients(&truth);
        let mut worst = (0.0f64, String::new());
        for seed in 1..=20 {
            let cal = calib::fit(&records_via_files(&sys, &campaign, noise, seed), false).unwrap();
            for c in Channel::ALL {
                for k in 0..13 {
                    let i = c.index();
                    let z = (cal.coefficients.rows[i][k] - truth.rows[i][k]).abs()
                        / cal.standard_errors[i][k];
                    assert!(z.is_finite());
                    if z > worst.0 {
                        worst = (z, format!("{} seed {seed}", Coefficients::name(c, k)));
                    }
                }
            }
        }
        eprintln!("{name}: worst |error|/stderr {:.3} at {}", worst.0, worst.1);
        assert!(worst.0 < 4.0, "{name}: {worst:?}");
    }
}

/// The report's rows `NAME term value stderr unit` of the 78 coefficients.
fn report_values(report: &str) -> Vec<(String, f64, f64)> {
    report
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (f.len() == 5 && Coefficients::zero().by_name(f[0]).is_some()).then(|| {
                (
                    f[0].to_string(),
                    f[2].parse().unwrap(),
                    f[3].parse().unwrap(),
                )
            })
        })
        .collect()
}

#[test]
fn noisy_cli_campaign_reports_honest_standard_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let errfile = erterm("ERTERM004.DAT");
    let errfile = errfile.to_str().unwrap();
    // --noise 0.5 gives 50 rad/s^2 on the angular channels by default.
    let fitted = plan_and_fit(
        d,
        errfile,
        &["--noise", "0.5", "--seed", "3", "--duration", "0.2"],
    );
    let manifest = fs::read_to_string(d.join("cal/manifest.txt")).unwrap();
    assert!(
        manifest.contains("noise 0.5 g linear, 50 rad/s^2 angular"),
        "{manifest}"
    );
    ok_in("creatmat", d, &[errfile, "-o", "exact.coef"]);
    let exact = coefficients(&d.join("exact.coef"));
    let fit = coefficients(&fitted);
    let report = fs::read_to_string(d.join("fit.txt")).unwrap();
    let rows = report_values(&report);
    assert_eq!(rows.len(), 78, "{report}");
    for (name, value, se) in rows {
        // The file holds [A+I], whose diagonal carries 1 + AA1: equal to
        // rounding of that sum.
        let in_file = fit.by_name(&name).unwrap();
        assert!(
            (value - in_file).abs() <= 1e-15 * (1.0 + value.abs()),
            "{name}"
        );
        let z = (value - exact.by_name(&name).unwrap()) / se;
        assert!(z.abs() < 4.0, "{name}: {z}");
    }
    assert!(report.contains("channel AL: residual RMS"), "{report}");
    assert!(
        report.contains("condition number of the scaled regressors"),
        "{report}"
    );

    // --covariance: the same fit's covariance file, whose means are the
    // report's values and whose standard deviations its standard errors
    // (the statistical check of the covariance itself is nap-core's
    // tests/calib.rs, over many campaigns).
    ok_in(
        "napcal",
        d,
        &[
            "fit",
            "--manifest",
            "cal/manifest.txt",
            "-o",
            "fit2.coef",
            "--covariance",
            "fit.cov",
        ],
    );
    assert_eq!(
        fs::read(d.join("fit2.coef")).unwrap(),
        fs::read(&fitted).unwrap()
    );
    let cov =
        nap_io::covariance::read_covariance_path(d.join("fit.cov").to_str().unwrap()).unwrap();
    for (name, value, se) in report_values(&report) {
        let i = (0..78)
            .find(|&i| nap_core::uncertainty::coefficient_name(i).as_deref() == Some(&name))
            .unwrap();
        let mean = nap_core::uncertainty::flatten(cov.mean())[i];
        assert!(
            (mean - value).abs() <= 1e-15 * (1.0 + value.abs()),
            "{name}"
        );
        let sd = cov.sd(i).unwrap();
        assert!((sd / se - 1.0).abs() < 1e-12, "{name}: {sd} {se}");
    }
    // Independent channel noise (napcal plan's): the cross-channel blocks
    // are near zero, the within-channel ones not.
    let within = cov.correlation(0, 10).unwrap().abs();
    let across = cov.correlation(0, 4 * 13).unwrap().abs();
    assert!(across < 0.05, "AA0-BL0 {across}");
    assert!(within > 0.0, "AA0-AA10 {within}");
}

/// Runs a fit that must be refused; returns stderr.
fn refused(d: &Path, tests: &str) -> String {
    let errfile = erterm("ERTERM004.DAT");
    ok_in(
        "napcal",
        d,
        &[
            "plan",
            errfile.to_str().unwrap(),
            "--dir",
            "cal",
            "--tests",
            tests,
            "--duration",
            "0.1",
        ],
    );
    let out = run_in(
        "napcal",
        d,
        &["fit", "--manifest", "cal/manifest.txt", "-o", "fit.coef"],
        None,
    );
    assert_eq!(out.code, 1);
    assert!(out.stdout.is_empty());
    assert!(!d.join("fit.coef").exists(), "a refused fit leaves no file");
    out.stderr
}

/// The coefficient names in a refusal message.
fn named(msg: &str) -> Vec<String> {
    msg.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| w.len() >= 3 && Coefficients::zero().by_name(w).is_some())
        .map(String::from)
        .collect()
}

#[test]
fn campaign_without_tests_5_and_6_is_refused_naming_the_cross_terms() {
    let dir = tempfile::tempdir().unwrap();
    let msg = refused(dir.path(), "1,2,3,4");
    let want: Vec<String> = (7..=9)
        .flat_map(|k| Channel::ALL.map(|c| Coefficients::name(c, k)))
        .collect();
    assert_eq!(named(&msg), want, "{msg}");
    assert!(
        msg.starts_with("napcal: the records do not determine 18 of the 78"),
        "{msg}"
    );
    assert!(
        msg.contains(
            "AA9 BA9 CA9 AL9 BL9 CL9 need Test 5a: rotation about an axis between y and z"
        ),
        "{msg}"
    );
}

#[test]
fn campaign_without_rotation_is_refused_naming_terms_1_to_9() {
    let dir = tempfile::tempdir().unwrap();
    let msg = refused(dir.path(), "1,2");
    let want: Vec<String> = (1..=9)
        .flat_map(|k| Channel::ALL.map(|c| Coefficients::name(c, k)))
        .collect();
    assert_eq!(named(&msg), want, "{msg}");
    assert!(
        msg.contains("AA1 BA1 CA1 AL1 BL1 CL1 need Test 4a: sinusoidal rotation about x"),
        "{msg}"
    );
    assert!(
        msg.contains("AA6 BA6 CA6 AL6 BL6 CL6 need Test 3c"),
        "{msg}"
    );
}

#[test]
fn fitted_file_corrects_the_reports_test_6_like_creatmats() {
    // Test 6 of the report: ERTERM009, 20,000 rad/s^2 half-sines of 0.1 s
    // about all three axes, 1000 samples/s; naplab, then napfld.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let errfile = erterm("ERTERM009.DAT");
    let errfile = errfile.to_str().unwrap();
    plan_and_fit(d, errfile, &[]);
    ok_in("creatmat", d, &[errfile, "-o", "exact.coef"]);
    let lab = [
        &["--errors", errfile][..],
        &TEST6_PULSES,
        &["-o", "lab.csv"],
    ]
    .concat();
    ok_in("naplab", d, &lab);
    let residual = |coef: &str| {
        residuals(&ok_in(
            "napfld",
            d,
            &[
                "--coef",
                coef,
                "--input",
                "lab.csv",
                "--reference",
                "lab.csv",
                "-o",
                "fld.csv",
            ],
        ))
    };
    let (fit, exact) = (residual("fit.coef"), residual("exact.coef"));
    let worst_fit = fit.iter().cloned().fold(0.0, f64::max);
    let worst_exact = exact.iter().cloned().fold(0.0, f64::max);
    eprintln!("Test 6 residual: fitted {fit:?}, exact {exact:?}");
    for (f, e) in fit.iter().zip(&exact) {
        // Channel by channel within 10x (a zero residual must stay tiny).
        assert!(*f <= 10.0 * e + 1e-9, "{f} vs {e}");
    }
    eprintln!(
        "ratio of the largest residuals {:.6}",
        worst_fit / worst_exact
    );
    assert!(worst_fit <= 10.0 * worst_exact);
}

#[test]
fn per_record_report_tabulates_coefficients_against_frequency() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let errfile = erterm("ERTERMA.DAT");
    ok_in(
        "napcal",
        d,
        &[
            "plan",
            errfile.to_str().unwrap(),
            "--dir",
            "cal",
            "--duration",
            "0.25",
        ],
    );
    // With the manifest: its tests and frequencies.
    ok_in(
        "napcal",
        d,
        &[
            "fit",
            "--manifest",
            "cal/manifest.txt",
            "--per-record",
            "--report",
            "m.txt",
            "-o",
            "m.coef",
        ],
    );
    let report = fs::read_to_string(d.join("m.txt")).unwrap();
    let rows = |report: &str, coef: &str| -> Vec<(String, f64)> {
        report
            .lines()
            .filter(|l| l.starts_with(&format!("{coef} ")))
            .filter_map(|l| {
                let f: Vec<&str> = l.split_whitespace().collect();
                (f.len() == 8).then(|| (f[1].to_string(), f[3].parse().unwrap()))
            })
            .collect()
    };
    let al10 = rows(&report, "AL10");
    // Tests 1a (0 Hz, both ways) and 2a at 10, 40, 160 Hz, in frequency order.
    let freqs: Vec<f64> = al10.iter().map(|r| r.1).collect();
    assert_eq!(freqs, [0.0, 0.0, 10.0, 40.0, 160.0], "{report}");
    assert!(al10[4].0.ends_with("test2a-160hz.csv"), "{al10:?}");
    assert_eq!(
        rows(&report, "CA7").len(),
        1 + 3,
        "5c and 6c at three frequencies"
    );

    // Without it: frequencies estimated from the reference signals.
    let mut args = vec!["fit", "--per-record", "--report", "p.txt", "-o", "p.coef"];
    let files: Vec<String> = {
        let mut v: Vec<String> = fs::read_dir(d.join("cal"))
            .unwrap()
            .map(|e| format!("cal/{}", e.unwrap().file_name().to_string_lossy()))
            .filter(|n| n.ends_with(".csv"))
            .collect();
        v.sort();
        v
    };
    args.extend(files.iter().map(String::as_str));
    ok_in("napcal", d, &args);
    let report = fs::read_to_string(d.join("p.txt")).unwrap();
    let est = rows(&report, "AL10");
    assert_eq!(est.len(), 5, "{report}");
    for ((_, f), want) in est.iter().zip([0.0, 0.0, 10.0, 40.0, 160.0]) {
        assert!((f - want).abs() <= 0.01 * want, "{f} vs {want}");
    }
    // The same coefficients, whatever the order of the records.
    let (w, at) = worst_relative(
        &coefficients(&d.join("p.coef")),
        &coefficients(&d.join("m.coef")),
    );
    assert!(w < 1e-12, "{w:e} at {at}");
}

#[test]
fn report_layout_records_fit_like_csv_ones() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let errfile = erterm("ERTERMA.DAT");
    let errfile = errfile.to_str().unwrap();
    ok_in(
        "napcal",
        d,
        &[
            "plan",
            errfile,
            "--dir",
            "rep",
            "--format",
            "report",
            "--duration",
            "0.1",
        ],
    );
    ok_in(
        "napcal",
        d,
        &["plan", errfile, "--dir", "csv", "--duration", "0.1"],
    );
    assert!(d.join("rep/test5a.dat").exists());
    ok_in(
        "napcal",
        d,
        &["fit", "--manifest", "rep/manifest.txt", "-o", "rep.coef"],
    );
    ok_in(
        "napcal",
        d,
        &["fit", "--manifest", "csv/manifest.txt", "-o", "csv.coef"],
    );
    let (w, at) = worst_relative(
        &coefficients(&d.join("rep.coef")),
        &coefficients(&d.join("csv.coef")),
    );
    assert!(w < 1e-12, "{w:e} at {at}");
}

#[test]
fn plan_noise_is_seeded() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let errfile = erterm("ERTERM004.DAT");
    let errfile = errfile.to_str().unwrap();
    let plan = |sub: &str, extra: &[&str]| {
        let mut args = vec![
            "plan",
            errfile,
            "--dir",
            sub,
            "--tests",
            "2",
            "--duration",
            "0.05",
        ];
        args.extend_from_slice(extra);
        ok_in("napcal", d, &args);
        fs::read(d.join(sub).join("test2b-40hz.csv")).unwrap()
    };
    let a = plan("a", &["--noise", "0.5", "--seed", "9"]);
    let b = plan("b", &["--noise", "0.5", "--seed", "9"]);
    let c = plan("c", &["--noise", "0.5", "--seed", "10"]);
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert_eq!(plan("d", &["--seed", "1"]), plan("e", &["--seed", "2"]));
    // --noise-angular alone leaves the linear channels clean.
    let clean = plan("f", &[]);
    let ang = plan("g", &["--noise-angular", "50"]);
    let (clean, ang) = (
        String::from_utf8(clean).unwrap(),
        String::from_utf8(ang).unwrap(),
    );
    for (l1, l2) in clean.lines().zip(ang.lines()).skip(1) {
        let (f1, f2): (Vec<&str>, Vec<&str>) = (l1.split(',').collect(), l2.split(',').collect());
        assert_eq!(f1[..13], f2[..13]);
        assert_ne!(f1[13..], f2[13..]);
    }
}

#[test]
fn bad_inputs_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    fs::write(d.join("m.txt"), "# comment\nrun,test,file\n").unwrap();
    let out = run_in(
        "napcal",
        d,
        &["fit", "--manifest", "m.txt", "-o", "x.coef"],
        None,
    );
    assert_eq!(out.code, 1);
    assert_eq!(
        out.stderr,
        "napcal: m.txt:2: expected the header run,test,description,frequency_hz,file, found \"run,test,file\"\n"
    );
    fs::write(
        d.join("m.txt"),
        "run,test,description,frequency_hz,file\nr,1a,static, with a comma,fast,r.csv\n",
    )
    .unwrap();
    let out = run_in("napcal", d, &["fit", "--manifest", "m.txt"], None);
    assert_eq!(
        out.stderr,
        "napcal: m.txt:2: expected a frequency_hz >= 0, found \"fast\"\n"
    );
    fs::write(d.join("r.csv"), "time,wx\n").unwrap();
    let out = run_in("napcal", d, &["fit", "r.csv", "-o", "x.coef"], None);
    assert_eq!(out.code, 1);
    assert!(
        out.stderr.starts_with("napcal: r.csv:1: "),
        "{}",
        out.stderr
    );
    let out = run_in("napcal", d, &["fit", "missing.csv", "-o", "x.coef"], None);
    assert!(
        out.stderr.starts_with("napcal: cannot open missing.csv"),
        "{}",
        out.stderr
    );
    // A record with no samples.
    fs::write(d.join("e.csv"), nap_io::TRACE_NAMES.join(",") + "\n").unwrap();
    let out = run_in("napcal", d, &["fit", "e.csv", "-o", "x.coef"], None);
    assert_eq!(out.stderr, "napcal: e.csv: the record has no samples\n");
    assert!(!d.join("x.coef").exists());
    let out = run_in("napcal", d, &["plan", "nothing.dat", "--dir", "p"], None);
    assert_eq!(out.code, 1);
    assert!(
        out.stderr.starts_with("napcal: nothing.dat"),
        "{}",
        out.stderr
    );
}

#[test]
fn usage_errors_exit_2_and_help_has_examples() {
    let d = Path::new(env!("CARGO_MANIFEST_DIR"));
    for args in [
        &[][..],
        &["fit"][..],
        &["plan", "x", "--delta", "90"][..],
        &["plan", "x", "--tests", "7"][..],
        &["plan", "x", "--noise", "-1"][..],
    ] {
        assert_eq!(run_in("napcal", d, args, None).code, 2, "{args:?}");
    }
    for args in [
        &["--help"][..],
        &["fit", "--help"][..],
        &["plan", "--help"][..],
    ] {
        let out = ok_in("napcal", d, args);
        assert!(
            String::from_utf8_lossy(&out.stdout).contains("Example"),
            "{args:?}"
        );
    }
}
