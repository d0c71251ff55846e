//! Nine raw accelerometer channels -> the package's six outputs: the
//! combination that the report assumes is done "through electronics
//! contained in the package or through computer operations" (Appendix A §5).
//!
//! The 3-2-2-2 layout (Appendix A1, equations A1-9..A1-12) puts three
//! sensors at the origin (location 0, measuring x, y, z), two on the x axis
//! at `rho_1` (location 1, measuring y and z), two on the y axis at `rho_2`
//! (location 2, x and z) and two on the z axis at `rho_3` (location 3, x and
//! y). The channels are named by location and direction, `a0x a0y a0z a1y
//! a1z a2x a2z a3x a3y` ([`CHANNEL_NAMES`]), which is also the row order of
//! an error-term file, so a channel is indexed by [`Sensor::row`].
//!
//! The outputs are (A1-17..A1-19 with each arm where it belongs, and
//! Appendix A3):
//!
//! ```text
//! wdot_x = (a2z - a0z)/(2 rho_2) - (a3y - a0y)/(2 rho_3)
//! wdot_y = (a3x - a0x)/(2 rho_3) - (a1z - a0z)/(2 rho_1)
//! wdot_z = (a1y - a0y)/(2 rho_1) - (a2x - a0x)/(2 rho_2)
//! a_x = a0x,  a_y = a0y,  a_z = a0z
//! ```
//!
//! (The printed A1-17 and A1-33 write `Q_2y` for the second term; the y
//! sensor of that pair is the one at location 3, as A1-14 has it.)
//!
//! # Why this is exact for ideal sensors, whatever the angular velocity
//!
//! A sensor at `r = rho_i u_i` on a rigid body sees (A1-13)
//! `a = a_0 + wdot x r + w x (w x r)`, and
//! `w x (w x r) = w (w . r) - r |w|^2`. Its component along a direction
//! `j != i` is therefore
//!
//! ```text
//! a_ij = a_0j + rho_i (wdot x u_i)_j + rho_i w_i w_j       (the r|w|^2 part has no j component)
//! ```
//!
//! so `(a_ij - a_0j)/rho_i = (wdot x u_i)_j + w_i w_j`. The two pairs of one
//! formula see the same product with opposite rotational parts: for
//! `wdot_x`, `(a2z - a0z)/rho_2 = wdot_x + w_y w_z` and
//! `(a3y - a0y)/rho_3 = -wdot_x + w_z w_y`. Their difference is `2 wdot_x`
//! with the centripetal `w_y w_z` gone, and each arm divides only its own
//! pair, so unequal arms change nothing. The same holds for `wdot_y`
//! (`w_x w_z`) and `wdot_z` (`w_x w_y`). The linear outputs are the origin
//! sensors, where `r = 0`. The only error left is rounding, which grows with
//! the cancelled term: about `eps |w|^2` rad/s^2.
//!
//! A real package is not ideal; what its combined outputs then are, in terms
//! of the true motion, is the laboratory model (`SystemMatrices::measure`
//! with `Coefficients::from_error_terms`), and the field model undoes it.
//!
//! The arms are in inches and the channels in in/s^2 (the crate's units), so
//! the angular outputs come out in rad/s^2. Any other consistent pair (mm and
//! mm/s^2) gives the same rad/s^2.

use crate::error_terms::{Arms, Sensor};
use crate::Vec6;
use thiserror::Error;

/// The nine channel names in [`Sensor::ALL`] order: location (0 origin, 1 on
/// x, 2 on y, 3 on z) then measuring direction.
pub const CHANNEL_NAMES: [&str; 9] = [
    "a0x", "a0y", "a0z", "a1y", "a1z", "a2x", "a2z", "a3x", "a3y",
];

/// The name of a sensor's channel, e.g. `a2z` for [`Sensor::Y3`].
pub const fn channel_name(s: Sensor) -> &'static str {
    CHANNEL_NAMES[s.row()]
}

/// Why nine channels cannot be combined.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NineError {
    /// A moment arm is zero, negative or not a number.
    #[error("the moment arm rho_{location} must be a finite number > 0, found {value}")]
    BadArm {
        /// Location of the arm (1, 2 or 3).
        location: usize,
        /// The value given.
        value: f64,
    },
    /// Two channels do not hold the same number of samples.
    #[error("channel {channel} has {found} samples, {first} has {expected}")]
    Length {
        /// The channel that disagrees.
        channel: &'static str,
        /// Its number of samples.
        found: usize,
        /// The first channel's name.
        first: &'static str,
        /// The first channel's number of samples.
        expected: usize,
    },
    /// A channel value is NaN or infinite.
    #[error("channel {channel}, sample {index}: {value} is not a finite number")]
    NonFinite {
        /// The channel.
        channel: &'static str,
        /// The sample's index (0-based).
        index: usize,
        /// The value.
        value: f64,
    },
}

/// The combination of A1-17..A1-19 and Appendix A3 for one package: its
/// three moment arms, checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nine {
    arms: Arms,
}

impl Nine {
    /// The combination for arms `rho_1, rho_2, rho_3` (inches), each finite
    /// and > 0.
    pub fn new(arms: Arms) -> Result<Nine, NineError> {
        for (i, &value) in arms.0.iter().enumerate() {
            if !(value.is_finite() && value > 0.0) {
                return Err(NineError::BadArm {
                    location: i + 1,
                    value,
                });
            }
        }
        Ok(Nine { arms })
    }

    /// The arms.
    pub fn arms(&self) -> Arms {
        self.arms
    }

    /// The six outputs (angular x, y, z in rad/s^2, then linear x, y, z in
    /// the channels' unit) of one sample of the nine channels, `q` indexed by
    /// [`Sensor::row`] (the order of [`CHANNEL_NAMES`]).
    #[inline]
    pub fn combine(&self, q: &[f64; 9]) -> Vec6 {
        let g = |s: Sensor| q[s.row()];
        let (r1, r2, r3) = (self.arms.of(1), self.arms.of(2), self.arms.of(3));
        // Each difference is a sensor minus its origin twin of the same
        // direction, divided by twice the arm of the sensor's own location.
        let a0 = (g(Sensor::O1), g(Sensor::O2), g(Sensor::O3));
        Vec6::new(
            // A1-17: (a2z - a0z)/2rho2 - (a3y - a0y)/2rho3.
            (g(Sensor::Y3) - a0.2) / (2.0 * r2) - (g(Sensor::Z2) - a0.1) / (2.0 * r3),
            // A1-18: (a3x - a0x)/2rho3 - (a1z - a0z)/2rho1.
            (g(Sensor::Z1) - a0.0) / (2.0 * r3) - (g(Sensor::X3) - a0.2) / (2.0 * r1),
            // A1-19: (a1y - a0y)/2rho1 - (a2x - a0x)/2rho2.
            (g(Sensor::X2) - a0.1) / (2.0 * r1) - (g(Sensor::Y1) - a0.0) / (2.0 * r2),
            // Appendix A3: the linear outputs are the origin sensors.
            a0.0,
            a0.1,
            a0.2,
        )
    }

    /// [`Nine::combine`] of every sample of nine equally long records, given
    /// in [`CHANNEL_NAMES`] order. Records of different lengths, or a value
    /// that is not finite, are an error naming the channel.
    pub fn combine_records(&self, channels: [&[f64]; 9]) -> Result<Vec<Vec6>, NineError> {
        let n = channels[0].len();
        for (s, c) in Sensor::ALL.iter().zip(&channels) {
            if c.len() != n {
                return Err(NineError::Length {
                    channel: channel_name(*s),
                    found: c.len(),
                    first: CHANNEL_NAMES[0],
                    expected: n,
                });
            }
            if let Some(index) = c.iter().position(|v| !v.is_finite()) {
                return Err(NineError::NonFinite {
                    channel: channel_name(*s),
                    index,
                    value: c[index],
                });
            }
        }
        Ok((0..n)
            .map(|k| self.combine(&std::array::from_fn(|s| channels[s][k])))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_sensor_order() {
        for s in Sensor::ALL {
            let name = channel_name(s);
            assert_eq!(name[1..2], s.location().to_string());
            let dir = ["x", "y", "z"][s.direction() - 1];
            assert_eq!(&name[2..], dir, "{name}");
        }
    }

    #[test]
    fn arms_are_checked() {
        assert!(Nine::new(Arms([1.0, 2.0, 3.0])).is_ok());
        assert_eq!(
            Nine::new(Arms([1.0, 0.0, 3.0])).unwrap_err().to_string(),
            "the moment arm rho_2 must be a finite number > 0, found 0"
        );
        assert!(Nine::new(Arms([1.0, 2.0, f64::NAN])).is_err());
        assert!(Nine::new(Arms([-1.0, 2.0, 3.0])).is_err());
        assert!(Nine::new(Arms([f64::INFINITY, 2.0, 3.0])).is_err());
    }

    #[test]
    fn each_channel_enters_where_the_formulas_say() {
        // One unit on a single channel at a time: the output is the
        // channel's coefficient in A1-17..A1-19 / Appendix A3.
        let (r1, r2, r3) = (2.0, 4.0, 8.0);
        let nine = Nine::new(Arms([r1, r2, r3])).unwrap();
        let h = |r: f64| 1.0 / (2.0 * r);
        let expected: [[f64; 6]; 9] = [
            [0.0, -h(r3), h(r2), 1.0, 0.0, 0.0], // a0x
            [h(r3), 0.0, -h(r1), 0.0, 1.0, 0.0], // a0y
            [-h(r2), h(r1), 0.0, 0.0, 0.0, 1.0], // a0z
            [0.0, 0.0, h(r1), 0.0, 0.0, 0.0],    // a1y
            [0.0, -h(r1), 0.0, 0.0, 0.0, 0.0],   // a1z
            [0.0, 0.0, -h(r2), 0.0, 0.0, 0.0],   // a2x
            [h(r2), 0.0, 0.0, 0.0, 0.0, 0.0],    // a2z
            [0.0, h(r3), 0.0, 0.0, 0.0, 0.0],    // a3x
            [-h(r3), 0.0, 0.0, 0.0, 0.0, 0.0],   // a3y
        ];
        for (row, want) in expected.iter().enumerate() {
            let mut q = [0.0; 9];
            q[row] = 1.0;
            let got = nine.combine(&q);
            assert_eq!(got.as_slice(), want, "{}", CHANNEL_NAMES[row]);
        }
    }

    #[test]
    fn records_must_agree_in_length_and_be_finite() {
        let nine = Nine::new(Arms::equal(1.5)).unwrap();
        let a = [1.0, 2.0];
        let b = [1.0];
        let mut ch = [&a[..]; 9];
        assert_eq!(nine.combine_records(ch).unwrap().len(), 2);
        ch[6] = &b;
        assert_eq!(
            nine.combine_records(ch).unwrap_err().to_string(),
            "channel a2z has 1 samples, a0x has 2"
        );
        let c = [1.0, f64::NAN];
        ch[6] = &c;
        assert_eq!(
            nine.combine_records(ch).unwrap_err().to_string(),
            "channel a2z, sample 1: NaN is not a finite number"
        );
        assert!(nine.combine_records([&[][..]; 9]).unwrap().is_empty());
    }
}
