//! naptol through the built binary: Appendix A's example, the three methods,
//! per-sensor tolerances, a nominal file, and bad input.

use crate::common::{testdata, Dir};
use nap_core::constants::G;
use nap_core::uncertainty::{coefficient_index, CoefficientCovariance};
use nap_core::Channel;

const APPENDIX_A: [&str; 10] = [
    "--bias",
    "1",
    "--scale",
    "5%",
    "--cross",
    "3%",
    "--location",
    "0.01",
    "--arms",
    "4",
];

fn read(text: &str) -> CoefficientCovariance {
    nap_io::covariance::read_covariance(text.as_bytes(), "out").unwrap()
}

#[test]
fn appendix_a_example_gives_the_analytic_sigmas() {
    let d = Dir::new();
    let r = d.run("naptol", &APPENDIX_A);
    r.quiet_ok();
    let c = read(r.out());
    // sigma(A0) = sigma(e0) / r; Table A3-2: AL0 = E010, AL10 = E011.
    let sd = |ch, k| c.sd(coefficient_index(ch, k)).unwrap();
    assert!((sd(Channel::AA, 0) - G / 4.0).abs() < 1e-12 * G);
    assert_eq!(sd(Channel::AL, 0), G);
    assert_eq!(sd(Channel::AL, 10), 0.05);
    assert!(r.out().contains("# method: first order"));
    // The same through -o, and the other methods.
    d.run(
        "naptol",
        &[
            &APPENDIX_A[..],
            &["--method", "second-order", "-o", "so.cov"],
        ]
        .concat(),
    )
    .quiet_ok();
    let so = read(&d.read("so.cov"));
    assert!(so.sd(coefficient_index(Channel::AL, 1)).unwrap() > 0.0);
    let mc = d.run(
        "naptol",
        &[
            &APPENDIX_A[..],
            &["--method", "monte-carlo", "--draws", "2000", "--seed", "3"],
        ]
        .concat(),
    );
    mc.quiet_ok();
    assert!(mc
        .out()
        .contains("# method: Monte Carlo, 2000 draws, seed 3"));
    assert!(mc.out().lines().any(|l| l.starts_with("# se AA0 ")));
    let m = read(mc.out());
    // Within 5 standard errors of a sd (sigma / sqrt(2 (N - 1))).
    let want = G / 4.0;
    let got = m.sd(0).unwrap();
    assert!(
        (got - want).abs() < 5.0 * want / (2.0f64 * 1999.0).sqrt(),
        "{got}"
    );
}

#[test]
fn per_sensor_tolerances_and_a_nominal_file() {
    let d = Dir::new();
    // Only the origin x sensor has a bias: AL0 = E010 carries it alone.
    let r = d.run("naptol", &["--sensor", "01=2,0,0,0,0", "--arms", "1.5"]);
    r.quiet_ok();
    let c = read(r.out());
    assert_eq!(c.sd(coefficient_index(Channel::AL, 0)).unwrap(), 2.0 * G);
    assert_eq!(c.sd(coefficient_index(Channel::BL, 0)).unwrap(), 0.0);
    // ERTERM005 (a 1 g bias on the origin x sensor) as the nominal: the
    // mean is its coefficients, its arm the file's.
    let f = testdata("erterm/ERTERM005.DAT");
    let r = d.run("naptol", &["--nominal", &f, "--scale", "1%"]);
    r.quiet_ok();
    let c = read(r.out());
    let terms = nap_io::erterm::read_error_terms_path(&f).unwrap();
    let k = nap_core::Coefficients::from_error_terms(&terms, nap_core::Model::Exact);
    assert_eq!(c.mean(), &k);
    assert!(r.out().contains(&format!("nominal {f}")));
}

#[test]
fn bad_input_is_refused_and_leaves_no_file() {
    let d = Dir::new();
    d.run("naptol", &["--bias", "1"])
        .fails("naptol", "give the moment arms");
    d.run("naptol", &["--scale", "5", "--arms", "4"])
        .usage("above 100 %");
    d.run("naptol", &["--bias", "-1", "--arms", "4"])
        .usage("'-1'");
    d.run("naptol", &["--sensor", "24=1,1,1,1,1", "--arms", "4"])
        .usage("no sensor '24'");
    d.run("naptol", &["--sensor", "23=1,1", "--arms", "4"])
        .usage("expected 5 values");
    d.run("naptol", &["--arms", "4,0,4"]).usage("'0'");
    d.run(
        "naptol",
        &[
            "--arms",
            "4",
            "--method",
            "monte-carlo",
            "--draws",
            "1",
            "-o",
            "x.cov",
        ],
    )
    .fails("naptol", "the Monte Carlo needs at least 2 draws");
    d.run("naptol", &["--nominal", "missing.dat"])
        .fails("naptol", "missing.dat");
    assert!(d.listing().is_empty(), "{:?}", d.listing());
}
