//! What the tests of this crate and of the nap tools share: a rigid-body
//! simulation of the nine sensors written from the physics alone, and a
//! small deterministic generator of packages. nap-core's own tests
//! (`tests/common`) build their checks on them, and the nap9 tool's tests
//! (the root `tests/nap9.rs`) generate its channels and `testdata/nap9` with
//! them. Nothing in the crate uses them, and they are hidden from the
//! documentation: they are not API.
//!
//! The simulation is deliberately not [`crate::sensors`]: it is the
//! independent computation that module (and the coefficient code) is
//! checked against, so it shares no code with them.

use crate::{Arms, ErrorTerms, Sensor, Vec3};

/// What the nine accelerometers of `t` report on a rigid body whose origin
/// accelerates at `a0` (in/s^2), with angular acceleration `wdot` and angular
/// velocity `w`: the full kinematics `a_P = a_O + wdot x r + w x (w x r)` at
/// each sensor's true position (A1-13), and the sensor model A1-23..A1-25.
/// Indexed by [`Sensor::row`].
pub fn sensor_outputs(t: &ErrorTerms, a0: Vec3, wdot: Vec3, w: Vec3) -> [f64; 9] {
    let mut out = [0.0; 9];
    for s in Sensor::ALL {
        let i = s.location();
        let j = s.direction();
        let mut r = Vec3::new(t.s(i, j, 1), t.s(i, j, 2), t.s(i, j, 3));
        if i > 0 {
            r[i - 1] += t.arms.of(i);
        }
        let a = a0 + wdot.cross(&r) + w.cross(&w.cross(&r));
        let mut q = t.e(i, j, 0) + a[j - 1];
        for k in 1..=3 {
            q += t.e(i, j, k) * a[k - 1];
        }
        out[s.row()] = q;
    }
    out
}

/// A small deterministic generator (xorshift), so tests need no extra crate
/// and a seed gives the same numbers on every platform.
#[derive(Debug, Clone)]
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// A vector with components uniform in [-scale, scale).
    pub fn vec3(&mut self, scale: f64) -> Vec3 {
        Vec3::new(self.uniform(), self.uniform(), self.uniform()) * scale
    }

    /// Error terms with biases up to `bias`, sensitivities up to `eps` and
    /// location errors up to `delta`, on arms `arms`.
    pub fn error_terms(&mut self, bias: f64, eps: f64, delta: f64, arms: [f64; 3]) -> ErrorTerms {
        let mut t = ErrorTerms::perfect(1.0);
        t.arms = Arms(arms);
        for row in t.rows.iter_mut() {
            row[0] = bias * self.uniform();
            for v in &mut row[1..4] {
                *v = eps * self.uniform();
            }
            for v in &mut row[4..7] {
                *v = delta * self.uniform();
            }
        }
        t
    }
}
