//! napinj through the built binary: a simulated head impact whose criteria
//! have closed forms (or, for DAMAGE, an independent integration written
//! here), CSV and JSON, the frame and the BrIC sets, stdin and the report
//! layout, reading the summary back, and bad input.

use crate::common::{erterm, parse_csv, Dir};
use nap_core::criteria::SUMMARY_FIELDS;
use std::f64::consts::PI;

/// The impact: 80 g for 10 ms along x; angular half-sines about x, y, z
/// (peak rad/s^2, duration s); 100 kHz over 40 ms.
const ACC: (f64, f64) = (80.0, 0.010);
const WDOT: [(f64, f64); 3] = [(3000.0, 0.010), (6000.0, 0.012), (-2000.0, 0.015)];
const DT: f64 = 1e-5;

/// The naplab run of the impact with the perfect package (ERTERM000): its
/// r*, wdot* are the pulses sampled, w* their integral (RK4 at the exact
/// stage times).
fn impact(d: &Dir, format: &str, out: &str) {
    d.write("E0.DAT", std::fs::read(erterm("ERTERM000.DAT")).unwrap());
    let spec = |(p, t): (f64, f64)| format!("halfsine:{p},{t}");
    let (wx, wy, wz) = (spec(WDOT[0]), spec(WDOT[1]), spec(WDOT[2]));
    let ax = spec(ACC);
    d.run(
        "naplab",
        &[
            "--errors", "E0.DAT", "--acc-x", &ax, "--wdot-x", &wx, "--wdot-y", &wy, "--wdot-z",
            &wz, "--dt", "1e-5", "--end", "0.04", "--format", format, "-o", out,
        ],
    )
    .quiet_ok();
}

/// The one row of a napinj CSV as (name, value) pairs.
fn row(csv: &str) -> (String, Vec<f64>) {
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(SUMMARY_FIELDS.join(",").as_str()));
    let r: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(lines.next().is_none());
    (
        r[0].to_string(),
        r[1..].iter().map(|x| x.parse().unwrap()).collect(),
    )
}

/// The field `name` of a row.
fn field(v: &[f64], name: &str) -> f64 {
    v[SUMMARY_FIELDS.iter().position(|f| *f == name).unwrap() - 1]
}

/// HIC of a half-sine of peak `a` (g) and duration `t` (s), in closed form:
/// the best window is centred, of length 2 t u / pi with tan u = 5 u / 3
/// (d/du of ln(u^-1.5 sin^2.5 u) = 0), and HIC = (2 t / pi) a^2.5
/// u^-1.5 sin^2.5 u. u by bisection.
fn half_sine_hic(a: f64, t: f64) -> f64 {
    let (mut lo, mut hi) = (0.5f64, 1.5f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid.tan() - 5.0 * mid / 3.0 < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let u = 0.5 * (lo + hi);
    2.0 * t / PI * a.powf(2.5) * u.powf(-1.5) * u.sin().powf(2.5)
}

/// The angular velocity of the impact about axis i at t: the integral of
/// the half-sine, P T / pi (1 - cos(pi min(t, T) / T)).
fn w_exact(i: usize, t: f64) -> f64 {
    let (p, d) = WDOT[i];
    p * d / PI * (1.0 - (PI * t.min(d) / d).cos())
}

/// DAMAGE written out (Gabler, Crandall, Panzer 2019, with the parameters
/// of their reference implementation github.com/UVA-CAB/DAMAGE v2.0: unit
/// masses, kxx 32142, kyy 23493, kzz 16935, kxz 1636.3, kxy = kyz = 0 N/m,
/// damping a1 K with a1 = 5.9148 ms, beta = 2.9903 1/m, the z angular
/// acceleration reversed as that implementation does):
/// `d'' = u'' - a1 K d' - K d` from rest, by classical RK4 with 8 steps per sample interval on
/// the input interpolated linearly between samples, |d| taken at the
/// samples.
fn damage(t: &[f64], wdot: &[[f64; 3]]) -> f64 {
    let (kxx, kyy, kzz, kxz) = (32142.0, 23493.0, 16935.0, 1636.3);
    let k = [
        [kxx + kxz, 0.0, -kxz],
        [0.0, kyy, 0.0],
        [-kxz, 0.0, kxz + kzz],
    ];
    let (a1, beta) = (5.9148e-3, 2.9903);
    let kv = |v: &[f64; 3]| -> [f64; 3] {
        let mut o = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                o[i] += k[i][j] * v[j];
            }
        }
        o
    };
    // State (d, v); f = (v, u - a1 K v - K d).
    let f = |s: &[f64; 6], u: &[f64; 3]| -> [f64; 6] {
        let (d, v) = ([s[0], s[1], s[2]], [s[3], s[4], s[5]]);
        let (kd, kvv) = (kv(&d), kv(&v));
        let mut o = [0.0; 6];
        for i in 0..3 {
            o[i] = v[i];
            o[3 + i] = u[i] - a1 * kvv[i] - kd[i];
        }
        o
    };
    let input = |k: usize, frac: f64| -> [f64; 3] {
        let (a, b) = (wdot[k], wdot[k + 1]);
        let mut u = [0.0; 3];
        for i in 0..3 {
            u[i] = a[i] + frac * (b[i] - a[i]);
        }
        u[2] = -u[2];
        u
    };
    let add = |s: &[f64; 6], k: &[f64; 6], h: f64| -> [f64; 6] {
        let mut o = *s;
        for i in 0..6 {
            o[i] += h * k[i];
        }
        o
    };
    let sub = 8;
    let mut s = [0.0; 6];
    let mut best: f64 = 0.0;
    for k in 0..t.len() - 1 {
        let h = (t[k + 1] - t[k]) / sub as f64;
        for j in 0..sub {
            let (f0, fm, f1) = (
                j as f64 / sub as f64,
                (j as f64 + 0.5) / sub as f64,
                (j + 1) as f64 / sub as f64,
            );
            let k1 = f(&s, &input(k, f0));
            let k2 = f(&add(&s, &k1, h / 2.0), &input(k, fm));
            let k3 = f(&add(&s, &k2, h / 2.0), &input(k, fm));
            let k4 = f(&add(&s, &k3, h), &input(k, f1));
            for i in 0..6 {
                s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        best = best.max((s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt());
    }
    beta * best
}

#[test]
fn a_head_impact_against_its_closed_forms() {
    let d = Dir::new();
    impact(&d, "csv", "lab.csv");
    let r = d.run("napinj", &["lab.csv"]);
    r.quiet_ok();
    let (record, v) = row(r.out());
    assert_eq!(record, "lab.csv");
    let (a, ta) = ACC;
    // HIC of the half-sine, sampled: the trapezoid's error on a window's
    // mean is (pi dt / T)^2 / 12 relative at most, 2.5 times that in HIC,
    // and a window on the sample grid is off the optimum by half a step
    // at each end, a loss second order in (pi dt / T): (pi dt / T)^2
    // bounds both.
    let exact = half_sine_hic(a, ta);
    assert!((exact - 237.357).abs() < 5e-4, "{exact}");
    let bound = (PI * DT / ta).powi(2) * exact;
    for h in ["hic15", "hic36"] {
        assert!(
            (field(&v, h) - exact).abs() <= bound,
            "{h} {} vs {exact}",
            field(&v, h)
        );
    }
    // The window is centred on the peak and 6.70 ms long.
    let (t1, t2) = (field(&v, "hic15_t1"), field(&v, "hic15_t2"));
    assert!((0.5 * (t1 + t2) - ta / 2.0).abs() <= DT);
    assert!(((t2 - t1) - 0.0067023).abs() <= 2.0 * DT, "{}", t2 - t1);
    assert!((field(&v, "a_peak_g") - a).abs() <= 1e-12 * a);
    assert_eq!(field(&v, "a_peak_t"), 0.005);
    // The 3 ms clip: the level a half-sine keeps for 3 ms, a cos(pi 3 ms /
    // 2T), from below by at most the chord error a (pi dt / T)^2 / 8.
    let clip = a * (PI * 0.003 / (2.0 * ta)).cos();
    let a3 = field(&v, "a3ms_g");
    assert!(
        a3 <= clip + 1e-9 && a3 >= clip - a * (PI * DT / ta).powi(2) / 8.0,
        "{a3} vs {clip}"
    );
    // Angular peaks from the pulses at the sample times (computed here).
    let times: Vec<f64> = (0..=4000).map(|k| k as f64 / 100_000.0).collect();
    let wdot = |i: usize, t: f64| {
        let (p, dur) = WDOT[i];
        if t <= dur {
            p * (PI * t / dur).sin()
        } else {
            0.0
        }
    };
    let norm =
        |f: &dyn Fn(usize, f64) -> f64, t: f64| (0..3).map(|i| f(i, t).powi(2)).sum::<f64>().sqrt();
    let peak = |f: &dyn Fn(usize, f64) -> f64| {
        times
            .iter()
            .map(|&t| (norm(f, t), t))
            .fold((0.0, 0.0), |b, x| if x.0 > b.0 { x } else { b })
    };
    let (wd, wdt) = peak(&wdot);
    assert!((field(&v, "wdot_peak") - wd).abs() <= 1e-9 * wd);
    assert_eq!(field(&v, "wdot_peak_t"), wdt);
    // naplab's w is RK4 of the half-sines: Simpson's rule, off the exact
    // integral by dt^4 T max|wdot''''| / 2880 = 1e-12 rad/s here.
    let (w, _) = peak(&w_exact);
    assert!((field(&v, "w_peak") - w).abs() <= 1e-9 * w);
    let each: Vec<f64> = (0..3)
        .map(|i| 2.0 * WDOT[i].0.abs() * WDOT[i].1 / PI)
        .collect();
    for (i, name) in ["wx_peak", "wy_peak", "wz_peak"].iter().enumerate() {
        assert!(
            (field(&v, name) - each[i]).abs() <= 1e-9 * each[i],
            "{name}"
        );
    }
    // BrIC with the average set (Takhounts et al. 2013).
    let crit = [66.25, 56.45, 42.87];
    let bric = (0..3)
        .map(|i| (each[i] / crit[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!((field(&v, "bric") - bric).abs() <= 1e-9 * bric);
    // DAMAGE against the integration written here, on the trace's samples.
    let rows = parse_csv(&d.read("lab.csv")).1;
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let u: Vec<[f64; 3]> = rows.iter().map(|r| [r[7], r[8], r[9]]).collect();
    let dmg = damage(&t, &u);
    assert!(dmg > 0.1);
    assert!(
        (field(&v, "damage") - dmg).abs() <= 1e-9 * dmg,
        "{} vs {dmg}",
        field(&v, "damage")
    );
}

/// The values of a napinj JSON array, object by object (the writer puts
/// one object on a line).
fn json_rows(text: &str) -> Vec<(String, Vec<f64>)> {
    text.lines()
        .filter(|l| l.starts_with('{'))
        .map(|l| {
            let body = l
                .trim_end_matches(',')
                .trim_start_matches('{')
                .trim_end_matches('}');
            let mut name = String::new();
            let mut vals = Vec::new();
            for (k, kv) in body.split(",\"").enumerate() {
                let (key, value) = kv.split_once("\":").unwrap();
                assert_eq!(key.trim_start_matches('"'), SUMMARY_FIELDS[k]);
                if k == 0 {
                    name = value.trim_matches('"').to_string();
                } else {
                    vals.push(value.parse::<f64>().unwrap());
                }
            }
            (name, vals)
        })
        .collect()
}

#[test]
fn csv_json_and_the_reader_agree_bit_for_bit() {
    let d = Dir::new();
    impact(&d, "csv", "lab.csv");
    impact(&d, "report", "lab.rep");
    d.run("napinj", &["lab.csv", "lab.rep", "-o", "s.csv"])
        .quiet_ok();
    d.run("napinj", &["--json", "lab.csv", "lab.rep", "-o", "s.json"])
        .quiet_ok();
    let back = nap_io::summary::read_csv_path(d.join("s.csv").to_str().unwrap()).unwrap();
    let json = json_rows(&d.read("s.json"));
    assert_eq!(back.len(), 2);
    assert_eq!(json.len(), 2);
    for (s, (name, vals)) in back.iter().zip(&json) {
        assert_eq!(&s.record, name);
        for (a, b) in s.values().iter().zip(vals) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
    }
    // Both layouts hold the same numbers, so the same criteria.
    assert_eq!(
        (back[0].record.as_str(), back[1].record.as_str()),
        ("lab.csv", "lab.rep")
    );
    assert_eq!(back[0].values(), back[1].values());
    // stdin is a record too.
    let r = d.run_stdin("napinj", &["-"], Some(d.read("lab.csv").as_bytes()));
    r.quiet_ok();
    let (name, v) = row(r.out());
    assert_eq!(name, "<stdin>");
    assert_eq!(v, back[0].values());
}

#[test]
fn the_frame_maps_the_axes_and_the_bric_set_is_used() {
    let d = Dir::new();
    impact(&d, "csv", "lab.csv");
    let plain = row(d.run("napinj", &["lab.csv"]).ok().out()).1;
    // Head x = -package y, head y = package x, head z = package z.
    let r = d.run(
        "napinj",
        &["--frame", "x=-y,y=x,z=z", "--bric-set", "mps", "lab.csv"],
    );
    let mapped = row(r.ok().out()).1;
    assert_eq!(field(&mapped, "wx_peak"), field(&plain, "wy_peak"));
    assert_eq!(field(&mapped, "wy_peak"), field(&plain, "wx_peak"));
    assert_eq!(field(&mapped, "wz_peak"), field(&plain, "wz_peak"));
    let crit = [66.30, 53.80, 41.50];
    let bric = [
        field(&mapped, "wx_peak"),
        field(&mapped, "wy_peak"),
        field(&mapped, "wz_peak"),
    ]
    .iter()
    .zip(crit)
    .map(|(w, c)| (w / c).powi(2))
    .sum::<f64>()
    .sqrt();
    assert!((field(&mapped, "bric") - bric).abs() <= 1e-12 * bric);
    // Resultants do not depend on the frame.
    for f in ["hic15", "a_peak_g", "a3ms_g", "wdot_peak", "w_peak"] {
        assert!(
            (field(&mapped, f) - field(&plain, f)).abs() <= 1e-12 * field(&plain, f),
            "{f}"
        );
    }
    // The same rotation as nine numbers gives the same row.
    let r = d.run(
        "napinj",
        &[
            "--frame",
            "0,-1,0, 1,0,0, 0,0,1",
            "--bric-set",
            "mps",
            "lab.csv",
        ],
    );
    assert_eq!(row(r.ok().out()).1, mapped);
    // A mirror is no frame; neither is a repeated axis.
    d.run("napinj", &["--frame", "x=y,y=x,z=z", "lab.csv"])
        .usage("determinant");
    d.run("napinj", &["--frame", "x=x,y=x,z=z", "lab.csv"])
        .usage("twice");
}

/// A bad run: exit 1, one line `napinj: message...`, no output file, the
/// inputs unchanged.
#[track_caller]
fn refused(d: &Dir, args: &[&str], message: &str) {
    let snapshot = |d: &Dir| -> Vec<(String, Vec<u8>)> {
        d.listing()
            .into_iter()
            .map(|n| {
                let b = std::fs::read(d.join(&n)).unwrap_or_default();
                (n, b)
            })
            .collect()
    };
    let before = snapshot(d);
    let mut a = args.to_vec();
    a.extend(["-o", "out.csv"]);
    let r = d.run("napinj", &a);
    r.fails("napinj", message);
    assert!(r.stdout.is_empty());
    assert_eq!(before, snapshot(d), "the directory changed");
}

#[test]
fn bad_records_are_refused_with_their_file_and_line() {
    let d = Dir::new();
    impact(&d, "csv", "lab.csv");
    let lines: Vec<String> = d.read("lab.csv").lines().map(String::from).collect();
    let with = |k: usize, f: &dyn Fn(&mut Vec<String>)| {
        let mut l = lines.clone();
        let mut fields: Vec<String> = l[k].split(',').map(String::from).collect();
        let mut v = fields.clone();
        f(&mut v);
        fields = v;
        l[k] = fields.join(",");
        l.join("\n") + "\n"
    };
    d.write("nan.csv", with(1201, &|f| f[5] = "NaN".into()));
    // Sample 700 (line 702) a tenth of a step late.
    d.write("gap.csv", with(701, &|f| f[0] = "0.007001".into()));
    d.write("short.csv", lines[..251].join("\n") + "\n");
    d.write("empty.csv", format!("{}\n", lines[0]));
    d.write("ch.txt", "1\n2\n3\n");
    refused(
        &d,
        &["lab.csv", "nan.csv"],
        "nan.csv:1202: field 6: expected a finite number, found \"NaN\"",
    );
    refused(&d, &["gap.csv"], "gap.csv:702: the time step 0.0000");
    // 250 samples at 1e-5 s: 2.49 ms, less than the 3 ms clip needs.
    refused(
        &d,
        &["short.csv"],
        "short.csv:251: the record spans 0.00249 s in 250 samples; a summary needs at least 0.003 s",
    );
    refused(
        &d,
        &["empty.csv"],
        "empty.csv:1: 0 time stamp(s): a sampled record needs at least two",
    );
    refused(&d, &["ch.txt"], "ch.txt:1: expected a trace");
    refused(&d, &["missing.csv"], "missing.csv: ");
    refused(
        &d,
        &["-", "lab.csv", "-"],
        "stdin (-) can be read only once",
    );
    d.run("napinj", &[]).usage("FILE");
}
