//! The shipped example series (`testdata/series`, described in its README):
//!
//! * its provenance: regenerating it with `nap_series` (what
//!   `examples/simulate_series.rs` runs) writes the shipped files byte for
//!   byte;
//! * its descriptions read and name the shipped tests;
//! * the recovery: each test read through the library (its description,
//!   `nap_io::isomme`), zeroed over the pre-event window, combined
//!   (`nap_core::nine::Nine`), corrected with the package's coefficients
//!   (`Coefficients` -> `SystemMatrices::zeroed` -> `field_run` over a
//!   `SampleStream`) matches the shipped truth within bounds derived from
//!   the injected noise (the derivation is at [`Bounds`]); and on the same
//!   motions without noise the chain is exact to a small fraction of those
//!   bounds, so the bounds need hold nothing but the noise.
//!
//! No CFC is applied here: the recovered motion is compared with the
//! unfiltered truth (the descriptions' `cfc` is naprun's to apply).

use nap_core::constants::G;
use nap_core::nine::Nine;
use nap_core::{
    field_run, Coefficients, ErrorTerms, FieldMatrices, SampleStream, SystemMatrices, TimeGrid,
    TraceSample, Vec3, Vec6,
};
use nap_io::description::{read_description_path, Calibration, ChannelRef, TestDescription};
use nap_io::experimental::ExperimentalReader;
use nap_io::isomme::IsoTest;
use nap_io::read_error_terms_path;
use nap_series::{self as series, NOISE_G, RESOLUTION_G};
use std::collections::BTreeMap;
use std::convert::Infallible;
use std::fs;
use std::io::BufReader;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn series_dir() -> PathBuf {
    root().join("testdata/series")
}

fn package() -> ErrorTerms {
    let p = root().join("testdata/nap9/package.dat");
    read_error_terms_path(p.to_str().unwrap()).unwrap()
}

/// Every file under `dir`, relative, with its bytes.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(base: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(base, &p, out);
            } else {
                out.insert(
                    p.strip_prefix(base).unwrap().to_path_buf(),
                    fs::read(&p).unwrap(),
                );
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Files of the series folder that the generator does not write: its
/// README, its .gitignore, and naprun's outputs.
fn generated(rel: &Path) -> bool {
    let first = rel
        .components()
        .next()
        .map(|c| c.as_os_str().to_string_lossy().into_owned());
    !matches!(first.as_deref(), Some("README.md" | ".gitignore" | "out"))
}

#[test]
fn regenerating_the_series_reproduces_the_shipped_files() {
    let tmp = tempfile::tempdir().unwrap();
    series::write_series(tmp.path(), &package()).unwrap();
    let fresh = tree(tmp.path());
    let shipped: BTreeMap<_, _> = tree(&series_dir())
        .into_iter()
        .filter(|(p, _)| generated(p))
        .collect();
    assert_eq!(
        fresh.keys().collect::<Vec<_>>(),
        shipped.keys().collect::<Vec<_>>(),
        "the files differ; regenerate with \
         `cargo run --release --example simulate_series -- testdata/series`"
    );
    for (rel, bytes) in &fresh {
        assert!(
            shipped[rel] == *bytes,
            "{} differs from what the generator writes",
            rel.display()
        );
    }
    // The series names the shipped package, which is testdata/nap9's.
    assert_eq!(series::PACKAGE_REL, "../nap9/package.dat");
}

/// The shipped descriptions, in test order.
fn descriptions() -> Vec<TestDescription> {
    series::series()
        .iter()
        .map(|t| read_description_path(&series_dir().join(format!("{}.toml", t.name))).unwrap())
        .collect()
}

#[test]
fn every_description_reads_and_names_its_test() {
    for (test, d) in series::series().iter().zip(descriptions()) {
        assert_eq!(d.name, test.name);
        let source = if test.zip {
            series_dir().join(format!("{}.zip", test.name))
        } else {
            series_dir().join(test.name)
        };
        for r in &d.channels.refs {
            match r {
                ChannelRef::IsoMme { test: t, .. } => assert_eq!(t, &source),
                other => panic!("{}: {other:?}", test.name),
            }
        }
        assert_eq!(
            d.package.calibration,
            Calibration::ErrorTerms {
                path: series_dir().join("../nap9/package.dat"),
                model: nap_core::Model::Exact
            }
        );
        assert_eq!(d.processing.zero, Some(test.zero));
        assert_eq!(d.processing.omega0, test.motion.omega0);
        assert_eq!(d.processing.cfc, Some(1000));
        assert_eq!(d.outputs.cfc.angular_velocity, Some(60));
        // The zero window lies before the event, inside the record.
        assert!(test.first <= test.zero[0] && test.zero[1] < 0.0);
    }
}

/// The nine channels of a description (in/s^2) and their time base.
struct Record {
    first: f64,
    dt: f64,
    channels: [Vec<f64>; 9],
}

fn load(d: &TestDescription) -> Record {
    let mut tests: BTreeMap<PathBuf, IsoTest> = BTreeMap::new();
    let mut base: Option<(f64, f64, usize)> = None;
    let channels = d.channels.refs.clone().map(|r| {
        let ChannelRef::IsoMme { test, code } = r else {
            panic!("{}: not an ISO-MME channel", d.name)
        };
        let t = tests
            .entry(test.clone())
            .or_insert_with(|| IsoTest::open(&test).unwrap());
        let ch = t.read_channel(&code).unwrap();
        let (first, dt) = ch.uniform().unwrap();
        let v = ch.values(d.channels.fill).unwrap();
        match base {
            None => base = Some((first, dt, v.len())),
            Some(b) => assert_eq!(b, (first, dt, v.len()), "{}: {code}", d.name),
        }
        v
    });
    let (first, dt, _) = base.unwrap();
    Record {
        first,
        dt,
        channels,
    }
}

/// The sample grid of a record of `n` samples.
fn grid(first: f64, dt: f64, n: usize) -> TimeGrid {
    let g = TimeGrid::new(first, first + (n - 1) as f64 * dt, dt).unwrap();
    assert_eq!(g.len() as usize, n);
    g
}

/// Samples of the zero window [t0, t1] (a millionth of a step of slack at
/// either end for the decimal times).
fn in_window(t: f64, w: [f64; 2], dt: f64) -> bool {
    t >= w[0] - 1e-6 * dt && t <= w[1] + 1e-6 * dt
}

/// What naprun will do without its CFC: zero offset, combination,
/// correction by the zeroed system matrices, RK4 from omega0.
fn recover(d: &TestDescription, rec: &Record) -> (Vec<TraceSample>, FieldMatrices, usize) {
    let n = rec.channels[0].len();
    let g = grid(rec.first, rec.dt, n);
    let times: Vec<f64> = (0..n).map(|i| g.t(i as u64)).collect();
    let zero = d.processing.zero.unwrap();
    let mut zeroed = rec.channels.clone();
    let mut n_pre = 0;
    for ch in &mut zeroed {
        let (mut sum, mut k) = (0.0, 0usize);
        for (t, v) in times.iter().zip(ch.iter()) {
            if in_window(*t, zero, rec.dt) {
                sum += v;
                k += 1;
            }
        }
        let mean = sum / k as f64;
        for v in ch.iter_mut() {
            *v -= mean;
        }
        n_pre = k;
    }
    let nine = Nine::new(d.package.arms).unwrap();
    let m = nine
        .combine_records(&std::array::from_fn::<_, 9, _>(|k| zeroed[k].as_slice()))
        .unwrap();
    let Calibration::ErrorTerms { path, model } = &d.package.calibration else {
        panic!("the series gives error terms")
    };
    let terms = read_error_terms_path(path.to_str().unwrap()).unwrap();
    assert_eq!(terms.arms, d.package.arms);
    let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&terms, *model));
    let fm = sys.zeroed(&d.processing.omega0).field().unwrap();
    let samples = times
        .iter()
        .copied()
        .zip(m)
        .map(Ok::<(f64, Vec6), Infallible>);
    let stream = SampleStream::new(samples, d.processing.interp);
    let run = field_run(fm, stream, g, d.processing.method, d.processing.omega0);
    let out: Vec<TraceSample> = run.map(|s| s.unwrap()).collect();
    assert_eq!(out.len(), n);
    (out, fm, n_pre)
}

/// A truth file's samples: time and the values.
type Samples<T> = Vec<(f64, T)>;

/// The shipped truth: (t, [wdot, a0]) and (t, w).
fn truth(name: &str) -> (Samples<Vec6>, Samples<Vec3>) {
    let path = series_dir().join(format!("{name}.truth.dat"));
    let f = fs::File::open(&path).unwrap();
    let x: Vec<(f64, Vec6)> = ExperimentalReader::new(BufReader::new(f), name, 1.0)
        .map(|r| r.unwrap())
        .collect();
    let text = fs::read_to_string(series_dir().join(format!("{name}.omega.dat"))).unwrap();
    let w = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
            (v[0], Vec3::new(v[1], v[2], v[3]))
        })
        .collect();
    (x, w)
}

/// Standard deviations one would have to exceed many times to fail a
/// bound by chance: the probability that a normal deviate exceeds 6 sd is
/// 2e-9, and these tests look at about 10^5 of them.
const K: f64 = 6.0;

/// The share of each bound allowed to everything but the noise
/// (interpolation and integration, rounding of the truth files, the
/// feedback of the angular-velocity error through [D]); the noise-free
/// test checks that the deterministic part stays within it.
const MODEL_SHARE: f64 = 0.01;

/// The bounds on |recovered - true|, derived from the noise put in.
///
/// Each raw channel carries white noise of sd `NOISE_G` plus the rounding
/// to `RESOLUTION_G` (uniform, variance `RESOLUTION_G^2 / 12`): sd
/// `s_q = G sqrt(NOISE_G^2 + RESOLUTION_G^2 / 12)` in/s^2, independent
/// from channel to channel and sample to sample. The outputs are linear in
/// the channels: the combination `N` (6 x 9, A1-17..A1-19 and A3, written
/// out below independently of `nap_core::nine`) and then the correction's
/// [C], so output `c` carries noise of sd `s_c = s_q |row c of C N|`. The
/// zero offset subtracts the window mean, whose noise has sd
/// `s_c / sqrt(N_pre)` and is the same at every sample; by Minkowski the
/// sd of the sum is at most `s_c (1 + 1/sqrt(N_pre))`. Per sample:
/// `|error| <= K s_c (1 + 1/sqrt(N_pre))`, plus the model share.
///
/// The angular velocity integrates the angular error: RK4 over the cubic
/// interpolant weighs each sample by 1 in the interior (its two step
/// ends 1/6 + 1/6, and 2/3 times the midpoint weights 9/16 + 9/16 - 1/16 -
/// 1/16), a little differently within two samples of either end of the
/// integral, so the white part after k steps has sd at most
/// `s_c dt sqrt(k + 4)`; the constant part grows as `(t - t0) s_c /
/// sqrt(N_pre)`. Per sample: `|error| <= K (s_c dt sqrt(k + 4) + (t - t0)
/// s_c / sqrt(N_pre))` plus the model share.
struct Bounds {
    /// Sd of the white noise on each output, s_c (rad/s^2, in/s^2).
    sd: [f64; 6],
    /// Samples in the zero window.
    n_pre: usize,
}

impl Bounds {
    fn new(arms: [f64; 3], fm: &FieldMatrices, n_pre: usize) -> Bounds {
        let s_q = G * (NOISE_G * NOISE_G + RESOLUTION_G * RESOLUTION_G / 12.0).sqrt();
        // N: rows wdotx wdoty wdotz ax ay az; columns a0x a0y a0z a1y a1z
        // a2x a2z a3x a3y.
        let (h1, h2, h3) = (0.5 / arms[0], 0.5 / arms[1], 0.5 / arms[2]);
        #[rustfmt::skip]
        let n: [[f64; 9]; 6] = [
            // wdot_x = (a2z - a0z)/2r2 - (a3y - a0y)/2r3
            [0.0, h3, -h2, 0.0, 0.0, 0.0, h2, 0.0, -h3],
            // wdot_y = (a3x - a0x)/2r3 - (a1z - a0z)/2r1
            [-h3, 0.0, h1, 0.0, -h1, 0.0, 0.0, h3, 0.0],
            // wdot_z = (a1y - a0y)/2r1 - (a2x - a0x)/2r2
            [h2, -h1, 0.0, h1, 0.0, -h2, 0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ];
        // |row c of [C] N|.
        let gain = |c: usize| {
            (0..9)
                .map(|j| (0..6).map(|i| fm.c[(c, i)] * n[i][j]).sum::<f64>().powi(2))
                .sum::<f64>()
                .sqrt()
        };
        Bounds {
            sd: std::array::from_fn(|c| s_q * gain(c)),
            n_pre,
        }
    }

    fn pre(&self) -> f64 {
        1.0 / (self.n_pre as f64).sqrt()
    }

    /// Bound on output `c` at any sample.
    fn accel(&self, c: usize) -> f64 {
        K * self.sd[c] * (1.0 + self.pre()) * (1.0 + MODEL_SHARE)
    }

    /// Bound on w about axis `c` at sample `k` (time `t - t0` after the
    /// start).
    fn omega(&self, c: usize, k: usize, dt: f64, elapsed: f64) -> f64 {
        let sd = self.sd[c] * (dt * ((k + 4) as f64).sqrt() + elapsed * self.pre());
        K * sd * (1.0 + MODEL_SHARE)
    }
}

const NAMES: [&str; 6] = ["wdotx", "wdoty", "wdotz", "ax", "ay", "az"];

#[test]
fn recovered_motion_matches_the_truth_within_the_noise() {
    let mut report = Vec::new();
    for d in descriptions() {
        let rec = load(&d);
        let (out, fm, n_pre) = recover(&d, &rec);
        let b = Bounds::new(d.package.arms.0, &fm, n_pre);
        let (x, w) = truth(&d.name);
        assert_eq!(x.len(), out.len(), "{}", d.name);
        let n = out.len();
        let mut err: [Vec<f64>; 6] = std::array::from_fn(|_| Vec::with_capacity(n));
        let mut worst = [0.0f64; 9];
        for (k, s) in out.iter().enumerate() {
            assert_eq!(s.time, x[k].0, "{}: sample {k}", d.name);
            assert_eq!(s.time, w[k].0, "{}: sample {k}", d.name);
            for c in 0..6 {
                let e = s.truth[c] - x[k].1[c];
                assert!(
                    e.abs() <= b.accel(c),
                    "{} {} at t = {}: recovered {} true {} (bound {})",
                    d.name,
                    NAMES[c],
                    s.time,
                    s.truth[c],
                    x[k].1[c],
                    b.accel(c)
                );
                worst[c] = worst[c].max(e.abs() / b.sd[c]);
                err[c].push(e);
            }
            let elapsed = s.time - out[0].time;
            for c in 0..3 {
                let e = s.w[c] - w[k].1[c];
                let bound = b.omega(c, k, rec.dt, elapsed);
                assert!(
                    e.abs() <= bound,
                    "{} w{} at t = {}: recovered {} true {} (bound {bound})",
                    d.name,
                    ["x", "y", "z"][c],
                    s.time,
                    s.w[c],
                    w[k].1[c]
                );
                worst[6 + c] = worst[6 + c].max(e.abs() / (bound / K));
            }
        }
        // The errors are the noise, no more and no less: their mean is
        // within K standard errors of zero (the window mean's error
        // included), their RMS within K standard errors of s_c (the
        // relative sd of an RMS over n samples is 1/sqrt(2n)), widened by
        // the window mean's share.
        for c in 0..6 {
            let nn = n as f64;
            let mean = err[c].iter().sum::<f64>() / nn;
            let rms = (err[c].iter().map(|e| e * e).sum::<f64>() / nn).sqrt();
            let sd = b.sd[c];
            assert!(
                mean.abs() <= K * sd * (1.0 / nn.sqrt() + b.pre()),
                "{} {}: mean error {mean} (sd {sd})",
                d.name,
                NAMES[c]
            );
            let ratio = rms / sd;
            assert!(
                (ratio - 1.0).abs() <= K / (2.0 * nn).sqrt() + b.pre(),
                "{} {}: RMS error {rms} is {ratio} sd (sd {sd})",
                d.name,
                NAMES[c]
            );
        }
        report.push(format!(
            "{}: worst |error| / sd: {}",
            d.name,
            worst.map(|v| format!("{v:.2}")).join(" ")
        ));
    }
    eprintln!("{}", report.join("\n"));
}

#[test]
fn without_noise_the_chain_recovers_the_truth_to_a_small_share_of_the_bounds() {
    let terms = package();
    for (test, d) in series::series().iter().zip(descriptions()) {
        let sim = series::simulate(test, &terms, false).unwrap();
        let rec = Record {
            first: test.first,
            dt: test.dt,
            channels: sim
                .channels
                .clone()
                .map(|c| c.into_iter().map(|v| v * G).collect()),
        };
        let (out, fm, n_pre) = recover(&d, &rec);
        let b = Bounds::new(d.package.arms.0, &fm, n_pre);
        let mut worst = [0.0f64; 9];
        for (k, s) in out.iter().enumerate() {
            let x = [
                sim.wdot[k].x,
                sim.wdot[k].y,
                sim.wdot[k].z,
                sim.a0[k].x,
                sim.a0[k].y,
                sim.a0[k].z,
            ];
            for c in 0..6 {
                let e = (s.truth[c] - x[c]).abs();
                let allowed = MODEL_SHARE * K * b.sd[c];
                assert!(
                    e <= allowed,
                    "{} {} at {}: {e} > {allowed}",
                    test.name,
                    NAMES[c],
                    s.time
                );
                worst[c] = worst[c].max(e / allowed);
            }
            let elapsed = s.time - out[0].time;
            for c in 0..3 {
                let e = (s.w[c] - sim.w[k][c]).abs();
                // At the first sample w is omega0 itself: nothing to allow.
                let allowed = MODEL_SHARE * b.omega(c, k, test.dt, elapsed) / (1.0 + MODEL_SHARE);
                assert!(
                    e <= allowed.max(1e-12 * (1.0 + sim.w[k].norm())),
                    "{} w{c} at {}: {e} > {allowed}",
                    test.name,
                    s.time
                );
                worst[6 + c] = worst[6 + c].max(e / allowed.max(f64::MIN_POSITIVE));
            }
        }
        eprintln!(
            "{}: noise-free error / allowance: {}",
            test.name,
            worst.map(|v| format!("{v:.1e}")).join(" ")
        );
    }
}

/// naprun's outputs: each shipped description run by the naprun binary,
/// without its CFCs and its point (the truth is the unfiltered motion at
/// the package origin), gives a csv trace that recovers the truth within
/// the same noise-derived [`Bounds`] as the library chain above. (naprun
/// zeroes and filters each raw channel in its file's unit, g, before the
/// conversion to in/s^2; the chain above converts first, so the two differ
/// by roundings far inside the bounds, not bit for bit.)
#[test]
fn naprun_recovers_the_truth_within_the_noise() {
    let tmp = tempfile::tempdir().unwrap();
    let mut paths = Vec::new();
    for test in series::series() {
        let shipped = series_dir().join(format!("{}.toml", test.name));
        let text = fs::read_to_string(&shipped).unwrap();
        let source = if test.zip {
            format!("{}.zip", test.name)
        } else {
            test.name.to_string()
        };
        let mut out = String::new();
        let mut skip_table = false;
        for line in text.lines() {
            let t = line.trim_start();
            if t.starts_with('[') {
                skip_table = t.starts_with("[point]") || t.starts_with("[outputs.cfc]");
            }
            if skip_table || t.starts_with("cfc =") || t.starts_with("isomme = \"out/") {
                continue;
            }
            let line = line
                .replace(
                    &format!("isomme = \"{source}\""),
                    &format!("isomme = {:?}", series_dir().join(&source)),
                )
                .replace(
                    "errors = \"../nap9/package.dat\"",
                    &format!("errors = {:?}", root().join("testdata/nap9/package.dat")),
                );
            out.push_str(&line);
            out.push('\n');
        }
        let p = tmp.path().join(format!("{}.toml", test.name));
        fs::write(&p, out).unwrap();
        paths.push(p);
    }
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_naprun"))
        .arg("-q")
        .args(&paths)
        .current_dir(tmp.path())
        .stdout(std::process::Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    for (test, p) in series::series().iter().zip(&paths) {
        let d = read_description_path(p).unwrap();
        assert_eq!(d.processing.cfc, None);
        assert_eq!(d.point, None);
        // fm and the window's sample count, as the chain above has them.
        let rec = load(&d);
        let (_, fm, n_pre) = recover(&d, &rec);
        let b = Bounds::new(d.package.arms.0, &fm, n_pre);
        let (x, w) = truth(test.name);
        let csv = fs::read_to_string(tmp.path().join(format!("out/{}.csv", test.name))).unwrap();
        let rows: Vec<Vec<f64>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), x.len(), "{}", test.name);
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(r[0], x[k].0, "{}: sample {k}", test.name);
            // Trace columns: wdot 7..10 (rad/s^2), r 4..7 (g), w 1..4.
            let got = [r[7], r[8], r[9], r[4] * G, r[5] * G, r[6] * G];
            for c in 0..6 {
                let e = got[c] - x[k].1[c];
                assert!(
                    e.abs() <= b.accel(c),
                    "{} {} at t = {}: naprun {} true {} (bound {})",
                    test.name,
                    NAMES[c],
                    r[0],
                    got[c],
                    x[k].1[c],
                    b.accel(c)
                );
            }
            let elapsed = r[0] - rows[0][0];
            for c in 0..3 {
                let e = r[1 + c] - w[k].1[c];
                let bound = b.omega(c, k, rec.dt, elapsed);
                assert!(
                    e.abs() <= bound,
                    "{} w{c} at t = {}: naprun {} true {} (bound {bound})",
                    test.name,
                    r[0],
                    r[1 + c],
                    w[k].1[c]
                );
            }
        }
    }
}
