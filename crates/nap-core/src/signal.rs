//! Input signals: the analytic pulses of NAPLABG (option A of NAPFLDEUL) and
//! the [`Signal`] trait that sampled records implement too.

use crate::constants::G;
use crate::Vec6;
use std::convert::Infallible;
use std::f64::consts::PI;
use thiserror::Error;

/// Something that gives the six accelerations (angular rad/s^2 x, y, z, then
/// linear in/s^2 x, y, z) at any time of a run. Times asked for never
/// decrease, which lets a sampled record stream through a small window.
pub trait Signal {
    /// Why a value cannot be given (a bad sample, a time outside the record).
    type Error;
    /// The six accelerations at time `t` (s).
    fn at(&mut self, t: f64) -> Result<Vec6, Self::Error>;
    /// Whether the signal is defined at time `t`: always for an analytic
    /// signal; up to its last sample for a record.
    fn reaches(&mut self, _t: f64) -> Result<bool, Self::Error> {
        Ok(true)
    }
}

/// One channel's analytic pulse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pulse {
    /// `PEAK * sin(pi t / DURATION)` for `0 <= t <= DURATION`, zero elsewhere
    /// (NAPLABG's STEQU; it zeroes the pulse for TIME > DURATION).
    HalfSine {
        /// Peak value.
        peak: f64,
        /// Duration (s), > 0.
        duration: f64,
    },
    /// `AMPLITUDE * sin(2 pi FREQ t + PHASE)`.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Frequency (Hz).
        freq_hz: f64,
        /// Phase (rad).
        phase: f64,
    },
    /// A constant value.
    Const(f64),
}

/// A pulse specification that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("bad pulse spec '{spec}': {why} (expected halfsine:PEAK,DURATION, sine:AMPLITUDE,FREQ_HZ[,PHASE_RAD] or const:VALUE)")]
pub struct PulseSpecError {
    /// The spec as given.
    pub spec: String,
    /// What is wrong with it.
    pub why: String,
}

impl Pulse {
    /// The zero signal.
    pub const ZERO: Pulse = Pulse::Const(0.0);

    /// Value at time `t`.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            Pulse::HalfSine { peak, duration } => {
                if (0.0..=duration).contains(&t) {
                    peak * (PI * t / duration).sin()
                } else {
                    0.0
                }
            }
            Pulse::Sine {
                amplitude,
                freq_hz,
                phase,
            } => amplitude * (2.0 * PI * freq_hz * t + phase).sin(),
            Pulse::Const(v) => v,
        }
    }

    /// Parses `halfsine:PEAK,DURATION`, `sine:AMPLITUDE,FREQ_HZ[,PHASE_RAD]` or
    /// `const:VALUE`. Every number must be finite; a duration must be > 0.
    pub fn parse(spec: &str) -> Result<Pulse, PulseSpecError> {
        let err = |why: &str| PulseSpecError {
            spec: spec.to_string(),
            why: why.to_string(),
        };
        let (kind, args) = spec.split_once(':').ok_or_else(|| err("no ':'"))?;
        let nums = args
            .split(',')
            .map(|a| {
                let a = a.trim();
                match a.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    Ok(_) => Err(err(&format!("'{a}' is not a finite number"))),
                    Err(_) => Err(err(&format!("'{a}' is not a number"))),
                }
            })
            .collect::<Result<Vec<f64>, _>>()?;
        match (kind.trim().to_ascii_lowercase().as_str(), nums.as_slice()) {
            ("halfsine", &[peak, duration]) => {
                if duration > 0.0 {
                    Ok(Pulse::HalfSine { peak, duration })
                } else {
                    Err(err("the duration must be > 0"))
                }
            }
            ("halfsine", _) => Err(err("halfsine takes two numbers")),
            ("sine", &[amplitude, freq_hz]) => Ok(Pulse::Sine {
                amplitude,
                freq_hz,
                phase: 0.0,
            }),
            ("sine", &[amplitude, freq_hz, phase]) => Ok(Pulse::Sine {
                amplitude,
                freq_hz,
                phase,
            }),
            ("sine", _) => Err(err("sine takes two or three numbers")),
            ("const", &[v]) => Ok(Pulse::Const(v)),
            ("const", _) => Err(err("const takes one number")),
            (other, _) => Err(err(&format!("unknown pulse kind '{other}'"))),
        }
    }
}

/// Six analytic channels: angular accelerations in rad/s^2 and linear
/// accelerations given in g (as on the command line), reported in in/s^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulseSet {
    /// Angular accelerations about x, y, z (rad/s^2).
    pub angular: [Pulse; 3],
    /// Linear accelerations along x, y, z (g).
    pub linear_g: [Pulse; 3],
}

impl PulseSet {
    /// All six channels zero.
    pub const ZERO: PulseSet = PulseSet {
        angular: [Pulse::ZERO; 3],
        linear_g: [Pulse::ZERO; 3],
    };
}

impl Signal for PulseSet {
    type Error = Infallible;
    #[inline]
    fn at(&mut self, t: f64) -> Result<Vec6, Infallible> {
        Ok(Vec6::new(
            self.angular[0].at(t),
            self.angular[1].at(t),
            self.angular[2].at(t),
            self.linear_g[0].at(t) * G,
            self.linear_g[1].at(t) * G,
            self.linear_g[2].at(t) * G,
        ))
    }
}
