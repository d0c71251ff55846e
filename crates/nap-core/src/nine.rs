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
use crate::layout::{Layout, LayoutError, Package};
use crate::Vec6;
use thiserror::Error;

/// The nine channel names in [`Sensor::ALL`] order: `a`, the location (0
/// origin, 1 on x, 2 on y, 3 on z), then the measuring direction; spelled
/// out from [`Layout::NAP_3222`], the one table of the package's sensors.
pub const CHANNEL_NAMES: [&str; 9] = {
    let mut out = [""; 9];
    let mut i = 0;
    while i < 9 {
        out[i] = match std::str::from_utf8(&NAME_BYTES[i]) {
            Ok(name) => name,
            Err(_) => panic!("channel names are ASCII"),
        };
        i += 1;
    }
    out
};

/// The bytes of [`CHANNEL_NAMES`].
static NAME_BYTES: [[u8; 3]; 9] = {
    let mut out = [[0u8; 3]; 9];
    let mut i = 0;
    while i < 9 {
        let (location, direction) = Layout::NAP_3222[i];
        out[i] = [b'a', b'0' + location as u8, b"xyz"[direction - 1]];
        i += 1;
    }
    out
};

/// The name of a sensor's channel, e.g. `a2z` for [`Sensor::Y3`].
pub const fn channel_name(s: Sensor) -> &'static str {
    CHANNEL_NAMES[s.row()]
}

/// Why the channels of a package cannot be combined.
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
    /// The layout cannot be used.
    #[error(transparent)]
    Layout(LayoutError),
    /// Not one record per sensor.
    #[error("the layout {layout} has {expected} sensors, {found} records were given")]
    Count {
        /// The layout's name.
        layout: String,
        /// Its number of sensors.
        expected: usize,
        /// Records given.
        found: usize,
    },
    /// Two channels do not hold the same number of samples.
    #[error("channel {channel} has {found} samples, {first} has {expected}")]
    Length {
        /// The channel that disagrees.
        channel: String,
        /// Its number of samples.
        found: usize,
        /// The first channel's name.
        first: String,
        /// The first channel's number of samples.
        expected: usize,
    },
    /// A channel value is NaN or infinite.
    #[error("channel {channel}, sample {index}: {value} is not a finite number")]
    NonFinite {
        /// The channel.
        channel: String,
        /// The sample's index (0-based).
        index: usize,
        /// The value.
        value: f64,
    },
}

impl From<LayoutError> for NineError {
    fn from(e: LayoutError) -> NineError {
        match e {
            LayoutError::BadArm { location, value } => NineError::BadArm { location, value },
            e => NineError::Layout(e),
        }
    }
}

/// The combination of a package's readings into its six outputs: for the
/// 3-2-2-2 A1-17..A1-19 and Appendix A3 with its three moment arms,
/// checked; for another layout its own ([`crate::layout`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Nine {
    package: Package,
}

impl Nine {
    /// The 3-2-2-2 combination for arms `rho_1, rho_2, rho_3` (inches),
    /// each finite and > 0.
    pub fn new(arms: Arms) -> Result<Nine, NineError> {
        Ok(Nine {
            package: Package::nap_3222(arms)?,
        })
    }

    /// The combination of any package.
    pub fn of(package: Package) -> Nine {
        Nine { package }
    }

    /// The arms.
    pub fn arms(&self) -> Arms {
        self.package.arms()
    }

    /// The package.
    pub fn package(&self) -> &Package {
        &self.package
    }

    /// The six outputs (angular x, y, z in rad/s^2, then linear x, y, z in
    /// the channels' unit) of one sample of the readings, `q` in the
    /// layout's order (for the 3-2-2-2 [`Sensor::row`], the order of
    /// [`CHANNEL_NAMES`]).
    #[inline]
    pub fn combine(&self, q: &[f64]) -> Vec6 {
        self.package.combine(q)
    }

    /// [`Nine::combine`] of every sample of equally long records, one per
    /// sensor in the layout's order. Records of different lengths, or a
    /// value that is not finite, are an error naming the channel.
    pub fn combine_records(&self, channels: &[&[f64]]) -> Result<Vec<Vec6>, NineError> {
        let names = self.package.layout().channels();
        if channels.len() != names.len() {
            return Err(NineError::Count {
                layout: self.package.layout().name().to_string(),
                expected: names.len(),
                found: channels.len(),
            });
        }
        let n = channels[0].len();
        for (name, c) in names.iter().zip(channels) {
            if c.len() != n {
                return Err(NineError::Length {
                    channel: name.to_string(),
                    found: c.len(),
                    first: names[0].to_string(),
                    expected: n,
                });
            }
            if let Some(index) = c.iter().position(|v| !v.is_finite()) {
                return Err(NineError::NonFinite {
                    channel: name.to_string(),
                    index,
                    value: c[index],
                });
            }
        }
        let mut q = vec![0.0; channels.len()];
        Ok((0..n)
            .map(|k| {
                for (slot, c) in q.iter_mut().zip(channels) {
                    *slot = c[k];
                }
                self.combine(&q)
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_names_are_the_layout_channels() {
        assert_eq!(Layout::nap_3222().channels(), CHANNEL_NAMES);
    }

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
        assert_eq!(nine.combine_records(&ch).unwrap().len(), 2);
        ch[6] = &b;
        assert_eq!(
            nine.combine_records(&ch).unwrap_err().to_string(),
            "channel a2z has 1 samples, a0x has 2"
        );
        let c = [1.0, f64::NAN];
        ch[6] = &c;
        assert_eq!(
            nine.combine_records(&ch).unwrap_err().to_string(),
            "channel a2z, sample 1: NaN is not a finite number"
        );
        assert!(nine.combine_records(&[&[][..]; 9]).unwrap().is_empty());
        assert!(matches!(
            nine.combine_records(&ch[..8]),
            Err(NineError::Count {
                expected: 9,
                found: 8,
                ..
            })
        ));
    }
}
