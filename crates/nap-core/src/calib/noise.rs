//! Noise on the simulated measured channels: its size ([`Noise`]); the
//! numbers are drawn by [`crate::random::Normal`].

/// Default ratio of angular to linear noise (rad/s^2 per g RMS) for
/// `napcal plan --noise`: 0.5 g RMS on the linear channels comes with
/// 50 rad/s^2 on the angular ones, the pairing the noisy calibration tests
/// use. (An angular channel is a difference of two sensors divided by an arm
/// of 1.5-2.5 in, so its noise in rad/s^2 is of order 100-250 times the
/// sensors' noise in g.)
pub const ANGULAR_NOISE_PER_G: f64 = 100.0;

/// Gaussian noise on the measured channels: RMS of the linear (g) and the
/// angular (rad/s^2) channels.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Noise {
    /// Linear channels, RMS in g.
    pub linear_g: f64,
    /// Angular channels, RMS in rad/s^2.
    pub angular: f64,
}
