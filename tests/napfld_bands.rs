//! napfld --covariance: the corrected trace with its standard deviations.
//! The 16 trace columns are napfld's without --covariance, byte for byte;
//! the bands are seeded; and over many packages drawn from stated
//! tolerances, run through naplab and corrected with the nominal
//! package's coefficients, the true motion lies inside the nominal +-2 sd
//! at the normal rate (a binomial bound derived here).

use crate::common::{csv_rows, parse_csv, Dir};
use nap_core::calib::Normal;
use nap_core::uncertainty::{SensorTolerance, Tolerances};
use nap_core::Arms;

/// The motion of the coverage test: wdot x/y/z and linear x/y/z half-sines
/// (rad/s^2, g) over 0.1 s, sampled at 1 kHz (the library's own coverage
/// test, crates/nap-core/tests/bands.rs, uses the same pulses).
const PULSES: [&str; 12] = [
    "--wdot-x",
    "halfsine:1000,0.1",
    "--wdot-y",
    "halfsine:-750,0.1",
    "--wdot-z",
    "halfsine:500,0.1",
    "--acc-x",
    "halfsine:30,0.1",
    "--acc-y",
    "halfsine:0,0.1",
    "--acc-z",
    "halfsine:-10,0.1",
];

/// Calibration-sized tolerances (the sizes a calibrated package's
/// coefficients are known to): 0.1 g, 1 %, 1 %, 0.002 in, arms 1.5 in.
const TOL_ARGS: [&str; 10] = [
    "--bias",
    "0.1",
    "--scale",
    "1%",
    "--cross",
    "1%",
    "--location",
    "0.002",
    "--arms",
    "1.5",
];

fn tolerances() -> Tolerances {
    Tolerances::uniform(
        SensorTolerance::new(0.1, 0.01, 0.01, 0.002),
        Arms::equal(1.5),
    )
}

fn write_terms(d: &Dir, name: &str, t: &nap_core::ErrorTerms) {
    let mut v = Vec::new();
    nap_io::write_error_terms(&mut v, t, &["a package for the band tests"]).unwrap();
    d.write(name, v);
}

/// naptol's covariance, the perfect package's coefficients and one
/// package's naplab record in `d`.
fn setup(d: &Dir, package: &nap_core::ErrorTerms) {
    d.run("naptol", &[&TOL_ARGS[..], &["-o", "tol.cov"]].concat())
        .ok();
    write_terms(d, "perfect.dat", &tolerances().nominal);
    d.run("creatmat", &["perfect.dat", "-o", "perfect.coef"])
        .ok();
    write_terms(d, "package.dat", package);
    d.run(
        "naplab",
        &[
            &["--errors", "package.dat"][..],
            &PULSES,
            &["-o", "lab.csv"],
        ]
        .concat(),
    )
    .ok();
}

#[test]
fn trace_columns_are_napflds_and_the_bands_are_seeded() {
    let d = Dir::new();
    let package = tolerances().draw(&mut Normal::new(3));
    setup(&d, &package);
    d.run(
        "napfld",
        &[
            "--coef",
            "perfect.coef",
            "--input",
            "lab.csv",
            "-o",
            "plain.csv",
        ],
    )
    .ok();
    let bands = |seed: &str, out: &str| {
        d.run(
            "napfld",
            &[
                "--coef",
                "perfect.coef",
                "--input",
                "lab.csv",
                "--covariance",
                "tol.cov",
                "--draws",
                "50",
                "--seed",
                seed,
                "-o",
                out,
            ],
        )
        .ok();
        d.read(out)
    };
    let a = bands("4", "a.csv");
    let plain = d.read("plain.csv");
    // The 16 trace columns, byte for byte.
    let cut: Vec<String> = a
        .lines()
        .map(|l| l.split(',').take(16).collect::<Vec<_>>().join(","))
        .collect();
    assert_eq!(cut.join("\n") + "\n", plain);
    let (names, rows) = parse_csv(&a);
    assert_eq!(
        names[16..],
        [
            "sd_wx", "sd_wy", "sd_wz", "sd_rx", "sd_ry", "sd_rz", "sd_wdotx", "sd_wdoty",
            "sd_wdotz"
        ]
    );
    // Every sd is finite and non-negative; the bias alone gives the
    // angular ones at t = 0: four 0.1 g biases over 2 r, i.e. 0.1 g / 1.5 in
    // (= 25.7 rad/s^2, naptol's sd(AA0)), within the 50 draws' sampling
    // error (sd of an sd from 50 draws: 10 %; bound 5 of them).
    assert!(rows.iter().all(|r| r[16..].iter().all(|v| *v >= 0.0)));
    let bias_sd = 0.1 * nap_core::constants::G / 1.5;
    for (q, v) in rows[0].iter().enumerate().skip(22) {
        assert!((v / bias_sd - 1.0).abs() < 0.5, "column {q}: {v}");
    }
    // --criteria: its nominal column is napinj's summary of the 16
    // columns, to the bit; its sds are non-negative (their calibration is
    // checked over drawn packages below).
    d.run(
        "napfld",
        &[
            "--coef",
            "perfect.coef",
            "--input",
            "lab.csv",
            "--covariance",
            "tol.cov",
            "--draws",
            "50",
            "--seed",
            "4",
            "-o",
            "a2.csv",
            "--criteria",
            "crit.csv",
        ],
    )
    .ok();
    assert_eq!(d.read("a2.csv"), a);
    d.run("napinj", &["plain.csv", "-o", "plain-summary.csv"])
        .ok();
    let summary = &csv_rows_after_record(&d.read("plain-summary.csv"))[0];
    let crit = d.read("crit.csv");
    assert!(
        crit.starts_with("criterion,nominal,sd,draws\nhic15,"),
        "{crit}"
    );
    let rows = criteria_rows(&crit);
    assert_eq!(rows.len(), 18);
    for (i, (nominal, sd)) in rows.iter().enumerate() {
        assert_eq!(*nominal, summary[i], "{}", criteria_name(&crit, i));
        assert!(*sd >= 0.0);
    }
    // Seeded: the same seed the same bytes, another seed other sds.
    assert_eq!(bands("4", "b.csv"), a);
    assert_ne!(bands("5", "c.csv"), a);
    // Pulses in (no --input) take the same path.
    d.run(
        "napfld",
        &[
            &[
                "--coef",
                "perfect.coef",
                "--covariance",
                "tol.cov",
                "--draws",
                "20",
            ][..],
            &PULSES,
            &["-o", "p.csv"],
        ]
        .concat(),
    )
    .ok();
    assert_eq!(parse_csv(&d.read("p.csv")).0.len(), 25);
}

#[test]
fn bad_band_requests_fail_cleanly() {
    let d = Dir::new();
    let package = tolerances().draw(&mut Normal::new(3));
    setup(&d, &package);
    let base = ["--coef", "perfect.coef", "--input", "lab.csv"];
    // The report layout has no room for the sd columns.
    let r = d.run(
        "napfld",
        &[
            &base[..],
            &["--covariance", "tol.cov", "--format", "report", "-o", "x"],
        ]
        .concat(),
    );
    r.fails("napfld", "--covariance writes");
    // One draw has no spread.
    let r = d.run(
        "napfld",
        &[
            &base[..],
            &["--covariance", "tol.cov", "--draws", "1", "-o", "x"],
        ]
        .concat(),
    );
    r.fails("napfld", "bands need at least 2 draws");
    // A covariance file that is not one names its line.
    d.write("bad.cov", "# nap coefficient covariance file\nAA0 1 2\n");
    let r = d.run(
        "napfld",
        &[&base[..], &["--covariance", "bad.cov", "-o", "x"]].concat(),
    );
    r.fails("napfld", "bad.cov:");
    // --draws without --covariance is a usage error.
    d.run("napfld", &[&base[..], &["--draws", "5"]].concat())
        .usage("--covariance");
    assert!(!d.join("x").exists());
}

/// The criteria whose coverage is checked, with their index in napinj's
/// summary row after `record` (the window and peak times are left out:
/// they move by whole samples).
const CRITERIA: [(&str, usize); 11] = [
    ("hic15", 0),
    ("hic36", 3),
    ("a_peak_g", 6),
    ("a3ms_g", 8),
    ("wdot_peak", 9),
    ("w_peak", 11),
    ("wx_peak", 13),
    ("wy_peak", 14),
    ("wz_peak", 15),
    ("bric", 16),
    ("damage", 17),
];

/// napinj's summary rows, the record name dropped.
fn csv_rows_after_record(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// napfld --criteria's rows: (nominal, sd), in file order.
fn criteria_rows(text: &str) -> Vec<(f64, f64)> {
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[1].parse().unwrap(), f[2].parse().unwrap())
        })
        .collect()
}

/// The name of row `i` of napfld --criteria's file.
fn criteria_name(text: &str, i: usize) -> String {
    text.lines()
        .nth(1 + i)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .to_string()
}

/// P(|Z| < 2) for a standard normal Z, computed here.
fn inside_two_sigma() -> f64 {
    // P(|Z| < 2) = erf(sqrt 2), by its series (converges fast at sqrt 2).
    let x = std::f64::consts::SQRT_2;
    let mut term = x;
    let mut sum = x;
    for n in 1..60 {
        term *= -x * x / n as f64;
        sum += term / (2 * n + 1) as f64;
    }
    sum * 2.0 / std::f64::consts::PI.sqrt()
}

#[test]
fn bands_cover_the_truth_at_the_normal_rate_over_drawn_packages() {
    // PACKAGES packages drawn from the tolerances (the test's own seeded
    // draws); each through naplab under PULSES, corrected by napfld with
    // the perfect package's coefficients and naptol's covariance of the
    // same tolerances (DRAWS draws). At two times and for each of the nine
    // quantities, the count of packages whose truth lies within the nominal
    // +-2 sd is binomial. With sd estimated from DRAWS draws, the rate is
    // P(|t_(DRAWS-1)| < 2), a little below P(|Z| < 2) = 0.9545: 0.9523 for
    // 200 draws (Student's t; the difference, 0.0022, is taken into the
    // bound below rather than computed).
    const PACKAGES: usize = 300;
    const DRAWS: &str = "200";
    let d = Dir::new();
    let tol = tolerances();
    setup(&d, &tol.nominal);
    let mut rng = Normal::new(2026);
    let times = [50usize, 100]; // rows: t = 0.05 s, 0.1 s
    let mut inside = [[0usize; 9]; 2];
    let mut z2 = [[0.0f64; 9]; 2];
    let mut crit_inside = [0usize; CRITERIA.len()];
    let mut crit_z2 = [0.0f64; CRITERIA.len()];
    for _ in 0..PACKAGES {
        write_terms(&d, "package.dat", &tol.draw(&mut rng));
        d.run(
            "naplab",
            &[
                &["--errors", "package.dat"][..],
                &PULSES,
                &["-o", "lab.csv"],
            ]
            .concat(),
        )
        .ok();
        d.run(
            "napfld",
            &[
                "--coef",
                "perfect.coef",
                "--input",
                "lab.csv",
                "--covariance",
                "tol.cov",
                "--draws",
                DRAWS,
                "-o",
                "bands.csv",
                "--criteria",
                "criteria.csv",
            ],
        )
        .ok();
        // The true criteria: napinj on naplab's true columns.
        d.run("napinj", &["lab.csv", "-o", "truth.csv"]).ok();
        let truth_row = &csv_rows_after_record(&d.read("truth.csv"))[0];
        let criteria = criteria_rows(&d.read("criteria.csv"));
        for (ci, &(name, field)) in CRITERIA.iter().enumerate() {
            let (nominal, sd) = criteria[field];
            assert_eq!(criteria_name(&d.read("criteria.csv"), field), name);
            let z = (nominal - truth_row[field]) / sd;
            if z.abs() <= 2.0 {
                crit_inside[ci] += 1;
            }
            crit_z2[ci] += z * z / PACKAGES as f64;
        }
        let truth = csv_rows(&d.read("lab.csv"));
        let bands = csv_rows(&d.read("bands.csv"));
        for (ti, &row) in times.iter().enumerate() {
            assert_eq!(truth[row][0], bands[row][0]);
            for q in 0..9 {
                // Columns 1..9 of both: w, linear (g), angular.
                let err = (bands[row][1 + q] - truth[row][1 + q]).abs();
                let sd = bands[row][16 + q];
                if err <= 2.0 * sd {
                    inside[ti][q] += 1;
                }
                z2[ti][q] += (err / sd).powi(2) / PACKAGES as f64;
            }
        }
    }
    let p = inside_two_sigma();
    assert!((p - 0.9545).abs() < 1e-4, "{p}");
    let n = PACKAGES as f64;
    let sd = (n * p * (1.0 - p)).sqrt();
    // 18 counts; each within 4 binomial sd of n p (normal approximation; a
    // false alarm chance of 18 x 6.3e-5), widened by the t correction.
    let (lo, hi) = (n * (p - 0.0022) - 4.0 * sd, n * p + 4.0 * sd);
    eprintln!(
        "inside +-2 sd of {PACKAGES}: {inside:?}; expected {:.1} in [{lo:.1}, {hi:.1}]",
        n * p
    );
    for (ti, counts) in inside.iter().enumerate() {
        for (q, &c) in counts.iter().enumerate() {
            let c = c as f64;
            assert!(
                (lo..=hi).contains(&c),
                "t {} s, quantity {q}: {c} of {PACKAGES} inside",
                times[ti] as f64 / 1000.0
            );
        }
    }
    // The criteria the same way (the same bounds: each count binomial, each
    // mean z^2 about 1.01).
    eprintln!("criteria inside +-2 sd: {crit_inside:?}; mean z^2 {crit_z2:?}");
    for (ci, &(name, _)) in CRITERIA.iter().enumerate() {
        let c = crit_inside[ci] as f64;
        assert!((lo..=hi).contains(&c), "{name}: {c} of {PACKAGES} inside");
        assert!(
            (crit_z2[ci] - 1.0101).abs() < 4.5 * (2.0 / n).sqrt(),
            "{name}: mean (error/sd)^2 {}",
            crit_z2[ci]
        );
    }
    // The count cannot tell a band too wide (all inside is within its
    // bound); the mean of (error / sd)^2 can: E = nu / (nu - 2) = 1.0101
    // for Student's t with nu = 199, and its sd over the packages is about
    // sqrt(2 / PACKAGES) = 0.082 (normal errors); bound 4.5 of them. A band
    // twice as wide as it should be gives 0.25.
    let bound = 4.5 * (2.0 / n).sqrt();
    eprintln!("mean (error/sd)^2: {z2:?}, expected 1.01 +- {bound:.2}");
    for (ti, v) in z2.iter().enumerate() {
        for (q, &m) in v.iter().enumerate() {
            assert!(
                (m - 1.0101).abs() < bound,
                "t {} s, quantity {q}: mean (error/sd)^2 {m}",
                times[ti] as f64 / 1000.0
            );
        }
    }
}
