//! The simulated example test series of `testdata/series` (its README.md):
//! a few head impacts in ISO-MME, each with its test description and its
//! true motion, written by
//! `cargo run --release --example simulate_series -- testdata/series`.
//!
//! A crate of its own, unpublished and a dev-dependency of `nap` only: no
//! tool needs it, yet the example that writes the series, the test that
//! checks it (tests/series.rs) and the batch benchmark's example all build
//! on it, and a crate is the one thing examples and tests can share without
//! it being public API of the tools' library.
//!
//! Each test is a known rigid-body motion put through the exact sensor
//! model of the shipped package (`testdata/nap9/package.dat`; see
//! [`nap_core::sensors`]):
//!
//! * **Motion.** The angular acceleration and the origin's linear
//!   acceleration are sums of bell-shaped pulses
//!   `P sin^4(pi (t - t_s) / T)` on `[t_s, t_s + T]` (zero elsewhere;
//!   [`Bell`]), the angular velocity their exact integral from `omega0`.
//!   `sin^4` is smooth to its third derivative, so the field model's
//!   fourth-order integration and interpolation are limited by the noise,
//!   not by corners of the pulse; its full width at half height is
//!   `T (pi - 2) / pi = 0.36 T`, its integral `3 T / 8` times the peak.
//!   Before `t = 0` the head does not accelerate (it may turn at a constant
//!   `omega0`, about the package origin).
//! * **Sensors.** The nine outputs of each sample: the full kinematics at
//!   each sensor's true position (nominal plus location error) and
//!   A1-23..A1-25 (bias, scale factor, cross axis), nothing linearised.
//! * **Acquisition.** Each channel in g, plus a constant zero offset
//!   (normal, sd [`OFFSET_SD_G`]), plus white Gaussian noise (sd
//!   [`NOISE_G`]), rounded to the resolution [`RESOLUTION_G`], as a data
//!   logger records it; a pre-event record of 10-20 ms before `t = 0`.
//!   The generator is `nap_core::calib::Normal` seeded per test: the nine
//!   offsets first, then the noise sample by sample, the nine channels of
//!   a sample in `a0x ... a3y` order.
//! * **Files.** The test as ISO-MME (folders, one zip), its description
//!   `<name>.toml` for naprun, and the truth: `<name>.truth.dat`, the
//!   7-column `t ax ay az wdotx wdoty wdotz` (in/s^2, rad/s^2, the origin's
//!   linear acceleration) and `<name>.omega.dat`, `t wx wy wz` (rad/s), both
//!   rounded to [`TRUTH_DIGITS`] significant digits (far below the noise)
//!   so that a platform whose `sin` differs in the last bit writes the same
//!   bytes.
//!
//! Gravity is not simulated: the zero offset takes the static 1 g out with
//! the sensors' biases, and the change of its direction as the head turns
//! (up to 1 g times the angle turned, a few tenths of a g here) is not in
//! the truth either.

#![deny(missing_docs)]
#![forbid(unsafe_code)]

use anyhow::{Context, Result};
use nap_core::calib::Normal;
use nap_core::constants::G;
use nap_core::nine::CHANNEL_NAMES;
use nap_core::sensors::sensor_outputs;
use nap_core::{ErrorTerms, TimeGrid, Vec3, Vec6};
use nap_io::experimental::ExperimentalWriter;
use nap_io::isomme::{write_test, ChannelCode, CodeMap, Header, IsoUnit, OutChannel, OutTest};
use nap_io::numbers::{fmt_f64, write_f64};
use std::f64::consts::PI;
use std::fs;
use std::io::{BufWriter, Write};
use std::path::Path;

/// RMS of the white noise on every raw channel, g.
pub const NOISE_G: f64 = 0.1;

/// Resolution of the recorded values, g (a 16-bit logger over +-327 g).
pub const RESOLUTION_G: f64 = 0.01;

/// Standard deviation of the per-channel zero offsets, g.
pub const OFFSET_SD_G: f64 = 1.5;

/// Significant digits of the truth files.
pub const TRUTH_DIGITS: usize = 12;

/// The error-term file the descriptions name, relative to the series
/// folder (`testdata/series` beside `testdata/nap9`).
pub const PACKAGE_REL: &str = "../nap9/package.dat";

/// One bell-shaped pulse `peak sin^4(pi (t - start) / duration)` on
/// `[start, start + duration]`, zero elsewhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bell {
    /// Start, s.
    pub start: f64,
    /// Duration (the support), s; the full width at half height is 0.36 of it.
    pub duration: f64,
    /// The vector peak (g for linear, rad/s^2 for angular acceleration).
    pub peak: Vec3,
}

impl Bell {
    /// A pulse of `magnitude` along `direction` (normalised here).
    pub fn along(start: f64, duration: f64, magnitude: f64, direction: [f64; 3]) -> Bell {
        let d = Vec3::from(direction);
        Bell {
            start,
            duration,
            peak: d * (magnitude / d.norm()),
        }
    }

    /// The pulse at `t`.
    pub fn value(&self, t: f64) -> Vec3 {
        let tau = t - self.start;
        if tau <= 0.0 || tau >= self.duration {
            return Vec3::zeros();
        }
        let s = (PI * tau / self.duration).sin();
        self.peak * (s * s * s * s)
    }

    /// Its integral from `-infinity` to `t`: with `x = pi tau / T`,
    /// `int sin^4 = 3x/8 - sin(2x)/4 + sin(4x)/32`, times `T / pi`; `3T/8`
    /// once the pulse is over.
    pub fn integral(&self, t: f64) -> Vec3 {
        let tau = t - self.start;
        if tau <= 0.0 {
            return Vec3::zeros();
        }
        if tau >= self.duration {
            return self.peak * (3.0 * self.duration / 8.0);
        }
        let x = PI * tau / self.duration;
        let f = 3.0 * x / 8.0 - (2.0 * x).sin() / 4.0 + (4.0 * x).sin() / 32.0;
        self.peak * (f * self.duration / PI)
    }
}

/// A rigid-body motion: the origin's acceleration and the angular
/// acceleration as sums of pulses, the angular velocity their integral.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// Angular velocity before anything happens, rad/s.
    pub omega0: Vec3,
    /// Pulses of the origin's linear acceleration, g.
    pub linear_g: Vec<Bell>,
    /// Pulses of the angular acceleration, rad/s^2.
    pub angular: Vec<Bell>,
}

impl Motion {
    /// The origin's acceleration, in/s^2.
    pub fn a0(&self, t: f64) -> Vec3 {
        self.linear_g.iter().map(|b| b.value(t)).sum::<Vec3>() * G
    }

    /// The angular acceleration, rad/s^2.
    pub fn wdot(&self, t: f64) -> Vec3 {
        self.angular.iter().map(|b| b.value(t)).sum()
    }

    /// The angular velocity, rad/s: `omega0` plus the integral of `wdot`.
    pub fn w(&self, t: f64) -> Vec3 {
        self.omega0 + self.angular.iter().map(|b| b.integral(t)).sum::<Vec3>()
    }
}

/// One simulated test.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesTest {
    /// The test's name (folder, `.mme`, description).
    pub name: &'static str,
    /// The `.mme` `Title`.
    pub title: &'static str,
    /// `Subtype of the test` and `Impact side test object 1`.
    pub subtype: &'static str,
    /// Impact side.
    pub side: &'static str,
    /// First and last sample time, sample interval (s).
    pub first: f64,
    /// Last sample time, s.
    pub last: f64,
    /// Sample interval, s.
    pub dt: f64,
    /// The zero-offset window the description gives (pre-event), s.
    pub zero: [f64; 2],
    /// The motion.
    pub motion: Motion,
    /// Seed of the noise and offsets.
    pub seed: u64,
    /// Written as a zip (else a folder).
    pub zip: bool,
    /// The position character of the channel codes (`1` front left, ...).
    pub position: char,
    /// The frame the description gives (package axes in head axes).
    pub frame: Option<&'static str>,
    /// The point of `--at` the description gives, mm.
    pub point_mm: Option<[f64; 3]>,
}

/// The five tests. Package axes are SAE J211 head axes (x forward, y
/// right, z down) except in T05, whose package is mounted turned 90 degrees
/// about z (`x=-y,y=x,z=z`); the motions are in package axes.
pub fn series() -> Vec<SeriesTest> {
    let bell = Bell::along;
    vec![
        SeriesTest {
            // A forehead strike: 90 g rearward and a little upward, the
            // head extending (+y) at up to 1,800 rad/s^2 to 8 rad/s, then
            // slowing and rebounding to -2 rad/s.
            name: "T01",
            title: "Simulated frontal head impact: 90 g, 5.8 ms FWHM; extension 8 rad/s",
            subtype: "frontal",
            side: "front",
            first: -0.020,
            last: 0.050,
            dt: 1e-4,
            zero: [-0.020, -0.002],
            motion: Motion {
                omega0: Vec3::zeros(),
                linear_g: vec![bell(0.0, 0.016, 90.0, [-0.96, 0.0, -0.28])],
                angular: vec![
                    Bell {
                        start: 0.001,
                        duration: 0.012,
                        peak: Vec3::new(150.0, 1800.0, -200.0),
                    },
                    Bell {
                        start: 0.013,
                        duration: 0.030,
                        peak: Vec3::new(-75.0, -900.0, 100.0),
                    },
                ],
            },
            seed: 0x5e71_e501,
            zip: false,
            position: '1',
            frame: None,
            point_mm: None,
        },
        SeriesTest {
            // A blow to the left side: 70 g to the right, a little forward
            // and up; angular acceleration 6,500 rad/s^2 about an oblique
            // axis to 24 rad/s, then 2,200 rad/s^2 about another.
            name: "T02",
            title: "Simulated oblique head impact, left side: 70 g; 6,500 rad/s^2, 24 rad/s",
            subtype: "oblique lateral",
            side: "left",
            first: -0.020,
            last: 0.060,
            dt: 1e-4,
            zero: [-0.020, -0.002],
            motion: Motion {
                omega0: Vec3::zeros(),
                linear_g: vec![bell(0.0, 0.020, 70.0, [0.30, 0.92, -0.25])],
                angular: vec![
                    bell(0.0, 0.010, 6500.0, [0.55, 0.25, 0.80]),
                    bell(0.008, 0.030, 2200.0, [-0.30, 0.20, -0.93]),
                ],
            },
            seed: 0x5e71_e502,
            zip: false,
            position: '1',
            frame: None,
            point_mm: Some([15.0, 0.0, -10.0]),
        },
        SeriesTest {
            // The head already turning (flexion, -18 rad/s about y, with
            // 6 rad/s about z) when the face strikes: 100 g rearward and
            // down, 4,500 rad/s^2 stopping the flexion.
            name: "T03",
            title: "Simulated facial impact of a turning head: omega0 19 rad/s; 100 g",
            subtype: "frontal, head in flexion",
            side: "front",
            first: -0.015,
            last: 0.045,
            dt: 1e-4,
            zero: [-0.015, -0.002],
            motion: Motion {
                omega0: Vec3::new(0.0, -18.0, 6.0),
                linear_g: vec![bell(0.0, 0.014, 100.0, [-0.80, 0.0, 0.60])],
                angular: vec![Bell {
                    start: 0.0,
                    duration: 0.012,
                    peak: Vec3::new(0.0, 4500.0, -1200.0),
                }],
            },
            seed: 0x5e71_e503,
            zip: false,
            position: '1',
            frame: None,
            point_mm: None,
        },
        SeriesTest {
            // A low-speed rear impact of a rear-seat occupant (position 4):
            // 12 g forward over 36 ms FWHM, the head extending to 21 rad/s
            // and back, 250 ms recorded.
            name: "T04",
            title: "Simulated low-level long event (rear seat): 12 g, 36 ms FWHM; 21 rad/s",
            subtype: "rear, low speed",
            side: "rear",
            first: -0.020,
            last: 0.250,
            dt: 1e-4,
            zero: [-0.020, -0.002],
            motion: Motion {
                omega0: Vec3::zeros(),
                linear_g: vec![
                    bell(0.0, 0.100, 12.0, [1.0, 0.0, -0.35]),
                    bell(0.090, 0.080, 6.0, [-1.0, 0.0, 0.2]),
                ],
                angular: vec![
                    Bell {
                        start: 0.0,
                        duration: 0.080,
                        peak: Vec3::new(0.0, 700.0, 0.0),
                    },
                    Bell {
                        start: 0.080,
                        duration: 0.120,
                        peak: Vec3::new(40.0, -500.0, -30.0),
                    },
                ],
            },
            seed: 0x5e71_e504,
            zip: false,
            position: '4',
            frame: None,
            point_mm: None,
        },
        SeriesTest {
            // A severe blow to the back of the head, sampled at 20 kHz, the
            // package mounted turned 90 degrees about z: 120 g, 4.4 ms
            // FWHM; 8,000 rad/s^2 to 30 rad/s.
            name: "T05",
            title: "Simulated severe occipital impact at 20 kHz: 120 g; 8,000 rad/s^2, 30 rad/s",
            subtype: "rear, high severity",
            side: "rear",
            first: -0.010,
            last: 0.040,
            dt: 5e-5,
            zero: [-0.010, -0.001],
            motion: Motion {
                omega0: Vec3::zeros(),
                linear_g: vec![bell(0.0, 0.012, 120.0, [0.20, -0.95, 0.25])],
                angular: vec![
                    bell(0.0, 0.010, 8000.0, [-0.90, 0.10, 0.42]),
                    bell(0.007, 0.020, 3000.0, [0.85, -0.20, -0.49]),
                ],
            },
            seed: 0x5e71_e505,
            zip: true,
            position: '1',
            frame: Some("x=-y,y=x,z=z"),
            point_mm: None,
        },
    ]
}

/// A test's samples: raw channels and truth.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulated {
    /// Sample times, s (the decimal grid `first + i dt`).
    pub times: Vec<f64>,
    /// The nine raw channels in g, [`CHANNEL_NAMES`] order.
    pub channels: [Vec<f64>; 9],
    /// The zero offset of each channel, g.
    pub offsets: [f64; 9],
    /// True origin acceleration, in/s^2.
    pub a0: Vec<Vec3>,
    /// True angular acceleration, rad/s^2.
    pub wdot: Vec<Vec3>,
    /// True angular velocity, rad/s.
    pub w: Vec<Vec3>,
}

/// `x` to [`TRUTH_DIGITS`] significant digits (correctly rounded decimal
/// formatting and parsing: the same on every platform).
pub fn round_truth(x: f64) -> f64 {
    format!("{x:.*e}", TRUTH_DIGITS - 1).parse().unwrap_or(x)
}

/// `x` g rounded to the logger's resolution: an integer number of steps,
/// divided once, so the decimal it stands for is what prints.
fn quantize(x: f64) -> f64 {
    // `+ 0.0` turns a rounded -0 into 0, which prints as `0.0`.
    (x / RESOLUTION_G).round() / (1.0 / RESOLUTION_G).round() + 0.0
}

/// Simulates `test` on the package `terms`; without `noise`, the channels
/// are the sensor outputs plus the offsets only (no noise, no rounding):
/// what the chain should recover to numerical accuracy.
pub fn simulate(test: &SeriesTest, terms: &ErrorTerms, noise: bool) -> Result<Simulated> {
    let grid = TimeGrid::new(test.first, test.last, test.dt)
        .with_context(|| format!("test {}: time grid", test.name))?;
    let n = grid.len() as usize;
    let mut rng = Normal::new(test.seed);
    let offsets: [f64; 9] = std::array::from_fn(|_| OFFSET_SD_G * rng.sample());
    let mut out = Simulated {
        times: Vec::with_capacity(n),
        channels: std::array::from_fn(|_| Vec::with_capacity(n)),
        offsets,
        a0: Vec::with_capacity(n),
        wdot: Vec::with_capacity(n),
        w: Vec::with_capacity(n),
    };
    for i in 0..n {
        let t = grid.t(i as u64);
        let m = &test.motion;
        let (a0, wdot, w) = (m.a0(t), m.wdot(t), m.w(t));
        let q = sensor_outputs(terms, &a0, &wdot, &w);
        for (k, ch) in out.channels.iter_mut().enumerate() {
            let v = q[k] / G + offsets[k];
            ch.push(if noise {
                quantize(v + NOISE_G * rng.sample())
            } else {
                v
            });
        }
        out.times.push(t);
        out.a0.push(a0);
        out.wdot.push(wdot);
        out.w.push(w);
    }
    Ok(out)
}

/// The raw channel codes of `test`: nap's standard ones (fine location
/// `CG`, `FR`, `LE`, `TP`) at the test's position, unfiltered (`0`).
pub fn raw_codes(test: &SeriesTest) -> Result<[ChannelCode; 9]> {
    let std = CodeMap::standard();
    let mut out = Vec::with_capacity(9);
    for name in CHANNEL_NAMES {
        let pattern = std.get(name).context("a standard code")?;
        let mut code: Vec<char> = pattern.chars().collect();
        if let Some(c) = code.get_mut(1) {
            *c = test.position;
        }
        if let Some(c) = code.last_mut() {
            *c = '0';
        }
        let text: String = code.into_iter().collect();
        out.push(ChannelCode::parse(&text).with_context(|| format!("code {text}"))?);
    }
    out.try_into()
        .map_err(|_| anyhow::anyhow!("nine raw channel codes"))
}

/// Where each channel is, for its `Name of the channel`.
const CHANNEL_TEXT: [&str; 9] = [
    "origin triaxial, x",
    "origin triaxial, y",
    "origin triaxial, z",
    "front block (on x, rho_1), y",
    "front block (on x, rho_1), z",
    "left block (on y, rho_2), x",
    "left block (on y, rho_2), z",
    "top block (on z, rho_3), x",
    "top block (on z, rho_3), y",
];

/// The `.mme` of a test: the labels of ISO-MME 1.6 test files.
fn mme(test: &SeriesTest) -> Header {
    let mut h = Header::new();
    for (k, v) in [
        ("Data format edition number", "1.6"),
        (
            "Laboratory name",
            "nap example series (simulated, no laboratory)",
        ),
        ("Laboratory contact name", "NOVALUE"),
        ("Laboratory test ref. number", test.name),
        ("Customer name", "NOVALUE"),
        ("Title", test.title),
        ("Medium No./number of media", "1/1"),
        ("Timestamp", "NOVALUE"),
        ("Type of the test", "Head impact (simulated)"),
        ("Subtype of the test", test.subtype),
        ("Regulation", "NOVALUE"),
        ("Date of the test", "NOVALUE"),
        ("Reference temperature", "NOVALUE"),
        ("Relative air humidity", "NOVALUE"),
        ("Number of test objects", "1"),
        (
            "Name of test object 1",
            "Hybrid III 50th male head, nine-accelerometer package (3-2-2-2)",
        ),
        ("Velocity test object 1", "NOVALUE"),
        ("Mass test object 1", "NOVALUE"),
        ("Driver position object 1", "NOVALUE"),
        ("Impact side test object 1", test.side),
        ("Type of test object 1", "H3"),
        (
            "Comments",
            "Simulated, not measured: a known rigid-body motion through the sensor model of \
             the package testdata/nap9/package.dat, with zero offsets and noise; see \
             testdata/series/README.md",
        ),
        (
            "Comments",
            "Written by: cargo run --release --example simulate_series -- testdata/series",
        ),
    ] {
        h.push(k, v);
    }
    h.push(
        "Comments",
        &format!("Noise and offset seed {:#x}", test.seed),
    );
    h
}

/// The ISO-MME test of the raw channels.
pub fn iso_test(test: &SeriesTest, sim: &Simulated) -> Result<OutTest> {
    let codes = raw_codes(test)?;
    let channels = (0..9)
        .map(|k| OutChannel {
            code: codes[k],
            name: format!(
                "Head acceleration, {} ({})",
                CHANNEL_TEXT[k], CHANNEL_NAMES[k]
            ),
            unit: IsoUnit::G,
            first: test.first,
            interval: test.dt,
            values: sim.channels[k].clone(),
            cfc: None,
            extra: vec![
                (
                    "Laboratory channel code".to_string(),
                    CHANNEL_NAMES[k].to_string(),
                ),
                (
                    "Comments".to_string(),
                    format!(
                        "simulated; resolution {} g, noise {} g RMS",
                        fmt_f64(RESOLUTION_G),
                        fmt_f64(NOISE_G)
                    ),
                ),
            ],
        })
        .collect();
    Ok(OutTest {
        name: test.name.to_string(),
        mme: mme(test),
        instrumentation: Some("ISO 6487 / SAE J211".to_string()),
        channels,
    })
}

/// A number for a description: shortest round-trip form.
fn num(x: f64) -> String {
    fmt_f64(x)
}

/// The test description naprun reads.
pub fn description(test: &SeriesTest) -> String {
    let mut s = String::new();
    let mut line = |t: &str| {
        s.push_str(t);
        s.push('\n');
    };
    line(&format!(
        "# {}: {} (testdata/series/README.md).",
        test.name, test.title
    ));
    line("# Written by examples/simulate_series.rs; paths are relative to this file.");
    line(&format!("name = \"{}\"", test.name));
    line(&format!(
        "comment = \"Simulated example test {} of the nap series\"",
        test.name
    ));
    line("");
    line("[channels]");
    let source = if test.zip {
        format!("{}.zip", test.name)
    } else {
        test.name.to_string()
    };
    line(&format!("isomme = \"{source}\""));
    let std = CodeMap::standard();
    if test.position != '1' {
        line("# This test's codes differ from nap's standard ones (position 4, rear left):");
        for name in CHANNEL_NAMES {
            let code: String = std
                .get(name)
                .unwrap_or_default()
                .chars()
                .enumerate()
                .map(|(i, c)| if i == 1 { test.position } else { c })
                .collect();
            line(&format!("{name} = \"{code}\""));
        }
    }
    line("");
    line("[package]");
    line("arms = [1.2, 1.9, 2.4]");
    line("arms_unit = \"in\"");
    line(&format!("errors = \"{PACKAGE_REL}\""));
    if let Some(f) = test.frame {
        line(&format!(
            "frame = \"{f}\"                 # the package is mounted turned 90 degrees about z"
        ));
    }
    line("");
    line("[processing]");
    line(&format!(
        "zero = [{}, {}]            # pre-event: the head does not accelerate",
        num(test.zero[0]),
        num(test.zero[1])
    ));
    line("cfc = 1000                        # SAE J211: head accelerations, CFC 1000");
    let w0 = test.motion.omega0;
    if w0 != Vec3::zeros() {
        line(&format!(
            "omega0 = [{}, {}, {}]         # the head turns before the impact",
            num(w0.x),
            num(w0.y),
            num(w0.z)
        ));
    }
    if let Some(p) = test.point_mm {
        line("");
        line("[point]                           # the linear acceleration reported here");
        line(&format!(
            "at = [{}, {}, {}]",
            num(p[0]),
            num(p[1]),
            num(p[2])
        ));
        line("unit = \"mm\"");
    }
    line("");
    line("[outputs]");
    line(&format!("csv = \"out/{}.csv\"", test.name));
    line(&format!("isomme = \"out/{}\"", test.name));
    line("");
    line("[outputs.cfc]");
    line("angular_velocity = 60              # BrIC's angular velocity is CFC 60");
    s
}

/// Writes the 7-column truth and the angular velocity.
fn write_truth(dir: &Path, test: &SeriesTest, sim: &Simulated) -> Result<()> {
    let path = dir.join(format!("{}.truth.dat", test.name));
    let f = fs::File::create(&path).with_context(|| format!("creating {}", path.display()))?;
    let mut w = ExperimentalWriter::new(BufWriter::new(f));
    w.comment(&format!(
        "{}: the true motion of the package origin ({}).\n\
         t ax ay az wdotx wdoty wdotz: s, in/s^2 (origin), rad/s^2; {} significant digits.",
        test.name, test.title, TRUTH_DIGITS
    ))?;
    for i in 0..sim.times.len() {
        let (a, wd) = (sim.a0[i].map(round_truth), sim.wdot[i].map(round_truth));
        w.write(sim.times[i], &Vec6::new(wd.x, wd.y, wd.z, a.x, a.y, a.z))?;
    }
    w.finish()?;
    let path = dir.join(format!("{}.omega.dat", test.name));
    let f = fs::File::create(&path).with_context(|| format!("creating {}", path.display()))?;
    let mut w = BufWriter::new(f);
    writeln!(
        w,
        "# {}: the true angular velocity.\n# t wx wy wz: s, rad/s; {} significant digits.",
        test.name, TRUTH_DIGITS
    )?;
    for (t, om) in sim.times.iter().zip(&sim.w) {
        write_f64(&mut w, *t)?;
        for v in om.iter() {
            w.write_all(b" ")?;
            write_f64(&mut w, round_truth(*v))?;
        }
        w.write_all(b"\n")?;
    }
    w.flush()?;
    Ok(())
}

/// Writes every test of the series into `dir` (created if needed): the
/// ISO-MME test, its description and its truth.
pub fn write_series(dir: &Path, terms: &ErrorTerms) -> Result<()> {
    fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    for test in series() {
        let sim = simulate(&test, terms, true)?;
        let iso = iso_test(&test, &sim)?;
        let target = if test.zip {
            dir.join(format!("{}.zip", test.name))
        } else {
            dir.join(test.name)
        };
        write_test(&target, &iso).with_context(|| format!("writing {}", target.display()))?;
        let desc = dir.join(format!("{}.toml", test.name));
        fs::write(&desc, description(&test))
            .with_context(|| format!("writing {}", desc.display()))?;
        write_truth(dir, &test, &sim)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bell_integral_is_the_integral_of_the_bell() {
        // Simpson's rule on a fine grid against the closed form.
        let b = Bell::along(0.002, 0.010, 1000.0, [1.0, -2.0, 2.0]);
        let (a, t_end, n) = (0.0, 0.02, 20_000);
        let h = (t_end - a) / n as f64;
        let mut sum = b.value(a) + b.value(t_end);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            sum += b.value(a + i as f64 * h) * w;
        }
        let simpson = sum * (h / 3.0);
        let exact = b.integral(t_end);
        assert!((simpson - exact).norm() < 1e-9 * exact.norm());
        // 3T/8 times the peak once over; the peak is at mid-pulse.
        assert_eq!(exact, b.peak * (3.0 * 0.010 / 8.0));
        assert!((b.value(0.007) - b.peak).norm() < 1e-9 * b.peak.norm());
        assert!((b.peak.norm() - 1000.0).abs() < 1e-9);
        // Halfway through, half the area (the bell is symmetric).
        assert!((b.integral(0.007) - exact * 0.5).norm() < 1e-12 * exact.norm());
    }

    #[test]
    fn the_angular_velocity_is_the_integral_of_the_acceleration() {
        for test in series() {
            let m = &test.motion;
            assert_eq!(m.w(test.first), m.omega0);
            // Central differences of w against wdot, h = 1e-6 s.
            let h = 1e-6;
            let mut t = 0.0005;
            while t < test.last {
                let d = (m.w(t + h) - m.w(t - h)) / (2.0 * h);
                let scale = 1.0 + m.angular.iter().map(|b| b.peak.norm()).sum::<f64>();
                assert!(
                    (d - m.wdot(t)).norm() < 1e-6 * scale,
                    "{} at {t}",
                    test.name
                );
                t += 0.0007;
            }
        }
    }

    #[test]
    fn the_levels_are_the_ones_stated() {
        // The README's levels, from the pulses: peak |a0| and |wdot|, and
        // the angular velocity's largest magnitude, sampled every 10 us.
        let want = [
            ("T01", 90.0, 1817.0, 8.2),
            ("T02", 70.0, 6500.0, 24.4),
            ("T03", 100.0, 4657.0, 19.0),
            ("T04", 12.0, 700.0, 21.0),
            ("T05", 120.0, 8000.0, 30.0),
        ];
        for (test, (name, a, wd, w)) in series().iter().zip(want) {
            assert_eq!(test.name, name);
            let (mut pa, mut pwd, mut pw) = (0.0f64, 0.0f64, 0.0f64);
            let mut t = test.first;
            while t <= test.last {
                let m = &test.motion;
                pa = pa.max(m.a0(t).norm() / G);
                pwd = pwd.max(m.wdot(t).norm());
                pw = pw.max(m.w(t).norm());
                t += 1e-5;
            }
            assert!((pa - a).abs() < 0.01 * a, "{name}: peak a {pa}");
            assert!((pwd - wd).abs() < 0.01 * wd, "{name}: peak wdot {pwd}");
            assert!((pw - w).abs() < 0.02 * w, "{name}: peak w {pw}");
        }
    }

    #[test]
    fn quantize_prints_the_decimal() {
        assert_eq!(fmt_f64(quantize(1.23456)), "1.23");
        assert_eq!(fmt_f64(quantize(-0.004)), "0.0");
        assert_eq!(fmt_f64(quantize(0.016)), "0.02");
        assert_eq!(fmt_f64(quantize(-7.777)), "-7.78");
        assert_eq!(round_truth(1.0 / 3.0), 0.333333333333);
    }
}
