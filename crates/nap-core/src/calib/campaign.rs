//! The Table 3-1 campaign that produces calibration records: its runs
//! ([`Campaign::runs`]) and their simulation through the laboratory model
//! ([`simulate`]).

use super::noise::Noise;
use crate::constants::G;
use crate::random::Normal;
use crate::signal::{Pulse, PulseSet};
use crate::{lab_run, SystemMatrices, TimeGrid, TraceSample, Vec3};
use std::f64::consts::{FRAC_PI_2, PI};

/// Decimals of the tilt angle in a run's label (10^9): a degree value given
/// on the command line survives the trip through radians.
const LABEL_DEGREE_SCALE: f64 = 1e9;

/// The Table 3-1 campaign: which tests, and the rig's settings. Each run is
/// one record of `duration` seconds sampled every `dt`, starting at rest
/// (Tests 3 and 5 start already spinning: a turntable is brought up to speed
/// before recording). The rotation axes pass through the package's origin
/// and gravity is left out of Tests 2-6, as Appendix B Section 3.1 assumes.
#[derive(Debug, Clone, PartialEq)]
pub struct Campaign {
    /// Which of Tests 1-6 to include.
    pub tests: [bool; 6],
    /// Sample interval (s).
    pub dt: f64,
    /// Length of each record (s).
    pub duration: f64,
    /// Test 1: the static acceleration (g), applied +- on each axis.
    pub static_g: f64,
    /// Test 2: amplitude of the linear sines (g).
    pub linear_amplitude_g: f64,
    /// Test 2: their frequencies (Hz).
    pub linear_frequencies_hz: Vec<f64>,
    /// Test 3: the turntable speeds (rad/s), each on each axis (two speeds
    /// separate the bias from the squares without Test 1).
    pub turntable_speeds: Vec<f64>,
    /// Tests 4 and 6: amplitude `a` of the angular velocity `a sin(wt)` (rad/s).
    pub rotation_amplitude: f64,
    /// Tests 4 and 6: the frequencies (Hz).
    pub rotation_frequencies_hz: Vec<f64>,
    /// Test 5: the turntable speed about the tilted axis (rad/s).
    pub tilt_speed: f64,
    /// Tests 5 and 6: the tilt `delta` of the axis (rad) from its plane's
    /// first axis (y for the y-z plane, z for x-z, x for x-y; Table 3-1).
    pub tilt: f64,
}

impl Default for Campaign {
    /// Table 3-1 with the defaults of `napcal plan`: 0.5 s records at
    /// 1 kHz; +-1 g; 10 g sines at 10, 40, 160 Hz; 20 and 40 rad/s; 10 rad/s
    /// rotation amplitude at 5, 20, 80 Hz; 30 rad/s at a 30 degree tilt.
    fn default() -> Campaign {
        Campaign {
            tests: [true; 6],
            dt: 0.001,
            duration: 0.5,
            static_g: 1.0,
            linear_amplitude_g: 10.0,
            linear_frequencies_hz: vec![10.0, 40.0, 160.0],
            turntable_speeds: vec![20.0, 40.0],
            rotation_amplitude: 10.0,
            rotation_frequencies_hz: vec![5.0, 20.0, 80.0],
            tilt_speed: 30.0,
            tilt: 30f64.to_radians(),
        }
    }
}

/// One run of the campaign: its true motion and how to file it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedRun {
    /// File-name stem, e.g. `test4b-20hz`.
    pub name: String,
    /// Table 3-1 test and letter, e.g. `4b`.
    pub test: String,
    /// What the rig does (no commas: it goes into a CSV manifest).
    pub description: String,
    /// Excitation frequency (Hz), 0 for the steady tests.
    pub frequency_hz: f64,
    /// The true accelerations (angular rad/s^2, linear g).
    pub pulses: PulseSet,
    /// The angular velocity at the start (rad/s).
    pub omega0: Vec3,
}

/// `x`, `y`, `z` for axis 0, 1, 2.
const AXES: [&str; 3] = ["x", "y", "z"];
/// Test letters a, b, c.
const LETTERS: [&str; 3] = ["a", "b", "c"];

/// A frequency or speed as a name part: `40`, `2.5`.
fn tag(v: f64) -> String {
    format!("{v}")
}

impl Campaign {
    /// The sample grid of every record.
    pub fn grid(&self) -> Result<TimeGrid, crate::GridError> {
        TimeGrid::new(0.0, self.duration, self.dt)
    }

    /// The unit vector of the tilted axis of Tests 5 and 6, letter `i`
    /// (Table 3-1): a, perpendicular to x at `delta` from y; b, perpendicular
    /// to y at `delta` from z; c, perpendicular to z at `delta` from x.
    pub fn tilted_axis(&self, i: usize) -> Vec3 {
        let (c, s) = (self.tilt.cos(), self.tilt.sin());
        match i {
            0 => Vec3::new(0.0, c, s),
            1 => Vec3::new(s, 0.0, c),
            _ => Vec3::new(c, s, 0.0),
        }
    }

    /// The runs of the campaign, in Table 3-1 order.
    pub fn runs(&self) -> Vec<PlannedRun> {
        let mut out = Vec::new();
        let planes = ["y-z", "x-z", "x-y"];
        let first_axis = ["y", "z", "x"];
        // For the label only (the runs use `tilt` in radians): the degrees
        // the user gave came back through a radian conversion as
        // 29.999999999999996; nine decimals say them as given.
        let deg = (self.tilt.to_degrees() * LABEL_DEGREE_SCALE).round() / LABEL_DEGREE_SCALE;
        for axis in 0..3 {
            if !self.tests[0] {
                break;
            }
            for (sign, word) in [(1.0, "plus"), (-1.0, "minus")] {
                let mut p = PulseSet::ZERO;
                p.linear_g[axis] = Pulse::Const(sign * self.static_g);
                out.push(PlannedRun {
                    name: format!("test1{}-{word}", LETTERS[axis]),
                    test: format!("1{}", LETTERS[axis]),
                    description: format!(
                        "static {}{} g along {}",
                        if sign > 0.0 { "+" } else { "-" },
                        self.static_g,
                        AXES[axis]
                    ),
                    frequency_hz: 0.0,
                    pulses: p,
                    omega0: Vec3::zeros(),
                });
            }
        }
        for axis in 0..3 {
            for &f in self.linear_frequencies_hz.iter().filter(|_| self.tests[1]) {
                let mut p = PulseSet::ZERO;
                p.linear_g[axis] = Pulse::Sine {
                    amplitude: self.linear_amplitude_g,
                    freq_hz: f,
                    phase: 0.0,
                };
                out.push(PlannedRun {
                    name: format!("test2{}-{}hz", LETTERS[axis], tag(f)),
                    test: format!("2{}", LETTERS[axis]),
                    description: format!(
                        "linear sine {} g at {} Hz along {}",
                        self.linear_amplitude_g, f, AXES[axis]
                    ),
                    frequency_hz: f,
                    pulses: p,
                    omega0: Vec3::zeros(),
                });
            }
        }
        for axis in 0..3 {
            for &w in self.turntable_speeds.iter().filter(|_| self.tests[2]) {
                let mut omega0 = Vec3::zeros();
                omega0[axis] = w;
                out.push(PlannedRun {
                    name: format!("test3{}-{}rads", LETTERS[axis], tag(w)),
                    test: format!("3{}", LETTERS[axis]),
                    description: format!(
                        "constant angular velocity {} rad/s about {}",
                        w, AXES[axis]
                    ),
                    frequency_hz: 0.0,
                    pulses: PulseSet::ZERO,
                    omega0,
                });
            }
        }
        for axis in 0..3 {
            for &f in self
                .rotation_frequencies_hz
                .iter()
                .filter(|_| self.tests[3])
            {
                let mut p = PulseSet::ZERO;
                p.angular[axis] = self.cosine(f, 1.0);
                out.push(PlannedRun {
                    name: format!("test4{}-{}hz", LETTERS[axis], tag(f)),
                    test: format!("4{}", LETTERS[axis]),
                    description: format!(
                        "sinusoidal rotation {} sin(wt) rad/s at {} Hz about {}",
                        self.rotation_amplitude, f, AXES[axis]
                    ),
                    frequency_hz: f,
                    pulses: p,
                    omega0: Vec3::zeros(),
                });
            }
        }
        for i in (0..3).filter(|_| self.tests[4]) {
            out.push(PlannedRun {
                name: format!("test5{}", LETTERS[i]),
                test: format!("5{}", LETTERS[i]),
                description: format!(
                    "constant rotation {} rad/s about an axis in the {} plane at {} deg from {}",
                    self.tilt_speed, planes[i], deg, first_axis[i]
                ),
                frequency_hz: 0.0,
                pulses: PulseSet::ZERO,
                omega0: self.tilted_axis(i) * self.tilt_speed,
            });
        }
        for i in 0..3 {
            for &f in self
                .rotation_frequencies_hz
                .iter()
                .filter(|_| self.tests[5])
            {
                let u = self.tilted_axis(i);
                let mut p = PulseSet::ZERO;
                for (axis, slot) in p.angular.iter_mut().enumerate() {
                    if u[axis] != 0.0 {
                        *slot = self.cosine(f, u[axis]);
                    }
                }
                out.push(PlannedRun {
                    name: format!("test6{}-{}hz", LETTERS[i], tag(f)),
                    test: format!("6{}", LETTERS[i]),
                    description: format!(
                        "sinusoidal rotation {} sin(wt) rad/s at {} Hz about an axis in the {} \
                         plane at {} deg from {}",
                        self.rotation_amplitude, f, planes[i], deg, first_axis[i]
                    ),
                    frequency_hz: f,
                    pulses: p,
                    omega0: Vec3::zeros(),
                });
            }
        }
        out
    }

    /// `wdot = a w cos(wt)` times `share`, whose integral from rest is the
    /// angular velocity `a sin(wt)` of Tests 4 and 6.
    fn cosine(&self, f: f64, share: f64) -> Pulse {
        Pulse::Sine {
            amplitude: share * self.rotation_amplitude * 2.0 * PI * f,
            freq_hz: f,
            phase: FRAC_PI_2,
        }
    }
}

/// Runs `run` through the laboratory model of the package `sys` on `grid`,
/// adding `noise` to the measured channels (drawn from `rng` in sample
/// order, angular x y z then linear x y z).
pub fn simulate(
    sys: &SystemMatrices,
    run: &PlannedRun,
    grid: TimeGrid,
    noise: Noise,
    rng: &mut Normal,
) -> Vec<TraceSample> {
    simulate_stream(sys, run, grid, noise, rng).collect()
}

/// [`simulate`] one sample at a time, for a writer that streams: memory
/// stays flat however long the record (napcal plan's records are written
/// as they are simulated).
pub fn simulate_stream<'a>(
    sys: &SystemMatrices,
    run: &PlannedRun,
    grid: TimeGrid,
    noise: Noise,
    rng: &'a mut Normal,
) -> impl Iterator<Item = TraceSample> + 'a {
    let noisy = noise.linear_g != 0.0 || noise.angular != 0.0;
    lab_run(*sys, run.pulses, grid, run.omega0).map(move |s| {
        // The pulse signal cannot fail.
        let mut s = match s {
            Ok(s) => s,
            Err(never) => match never {},
        };
        if noisy {
            for c in 0..6 {
                let sd = if c < 3 {
                    noise.angular
                } else {
                    noise.linear_g * G
                };
                s.measured[c] += sd * rng.sample();
            }
        }
        s
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn campaign_lists_table_3_1() {
        let runs = Campaign::default().runs();
        let tests: Vec<&str> = runs.iter().map(|r| r.test.as_str()).collect();
        assert_eq!(runs.len(), 6 + 9 + 6 + 9 + 3 + 9);
        assert_eq!(tests[0], "1a");
        assert_eq!(tests.last(), Some(&"6c"));
        assert!(runs.iter().all(|r| !r.description.contains(',')));
        let mut names: Vec<&str> = runs.iter().map(|r| r.name.as_str()).collect();
        names.dedup();
        assert_eq!(names.len(), runs.len());
        // 5a: perpendicular to x at delta from y.
        let c = Campaign::default();
        let u = c.tilted_axis(0);
        assert_eq!(u.x, 0.0);
        assert!((u.y - c.tilt.cos()).abs() < 1e-15);
    }
}
