//! The time-stepping driver shared by the laboratory and the field model.
//!
//! At every grid time the driver asks the signal for the six inputs, lets the
//! model turn them and the current angular velocity into a trace sample, then
//! advances the angular velocity to the next grid time. The step is taken
//! lazily, when the next sample is asked for, so a failure to read ahead never
//! hides a sample already computed.

use crate::grid::TimeGrid;
use crate::signal::Signal;
use crate::{Vec3, Vec6};

/// One sample of a trace (Table 1 of the report): time, angular velocity,
/// the "true" group (`wdot*`, `r*`) and the measured group (`gdot*`, `q*`).
///
/// In a laboratory run the true group holds the inputs and the measured group
/// the package's output; in a field run the true group holds the corrected
/// values and the measured group the package's output that was corrected.
/// Six-vectors are angular x, y, z (rad/s^2) then linear x, y, z (in/s^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceSample {
    /// Time (s).
    pub time: f64,
    /// Angular velocity (rad/s): integrated truth (lab) or estimate (field).
    pub w: Vec3,
    /// True (lab) or corrected (field) accelerations.
    pub truth: Vec6,
    /// Measured accelerations.
    pub measured: Vec6,
}

/// How the angular velocity is advanced over a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Classical fourth-order Runge-Kutta, the inputs evaluated at each
    /// stage's own time.
    #[default]
    Rk4,
    /// NAPFLDEUL: `w(n+1) = w(n) + dt * wdot(n)`.
    Euler,
    /// NAPFLDRK as listed: an accurate integrator (IMSL DVERK there, RK4
    /// here) whose right-hand side sees the inputs frozen at the end of the
    /// step (FCN1 reads TIME, the step's end, instead of its argument X).
    /// Kept only to reproduce the report's residuals; first order.
    Rk4Frozen,
}

/// What a model does at one instant: the rate of the angular velocity and
/// the trace sample, from the signal's six values and the angular velocity.
pub trait Plant {
    /// d(w)/dt.
    fn rate(&self, x: &Vec6, w: &Vec3) -> Vec3;
    /// (true-or-corrected, measured) groups of the trace sample, and d(w)/dt
    /// at that instant (which the sample usually contains: handing it back
    /// saves the first RK4 stage of the next step).
    fn sample(&self, x: &Vec6, w: &Vec3) -> (Vec6, Vec6, Vec3);
}

/// A run of a [`Plant`] over a [`TimeGrid`] fed by a [`Signal`]; an iterator
/// of trace samples. It allocates nothing per sample.
pub struct Run<S: Signal, P: Plant> {
    plant: P,
    signal: S,
    grid: TimeGrid,
    method: Method,
    w: Vec3,
    next_index: u64,
    prev: Option<(f64, Vec3)>,
    done: bool,
}

impl<S: Signal, P: Plant> Run<S, P> {
    /// A run starting at `grid.start` with angular velocity `omega0`.
    pub fn new(plant: P, signal: S, grid: TimeGrid, method: Method, omega0: Vec3) -> Self {
        Run {
            plant,
            signal,
            grid,
            method,
            w: omega0,
            next_index: 0,
            prev: None,
            done: false,
        }
    }

    fn step(&mut self) -> Result<Option<TraceSample>, S::Error> {
        let (t, x) = match self.prev {
            None => {
                let t = self.grid.start;
                (t, self.signal.at(t)?)
            }
            Some((t0, k1)) => {
                if self.next_index > self.grid.steps {
                    return Ok(None);
                }
                let t1 = self.grid.t(self.next_index);
                if self.grid.open && !self.signal.reaches(t1)? {
                    return Ok(None);
                }
                let h = t1 - t0;
                let w = self.w;
                match self.method {
                    Method::Euler => {
                        self.w = w + k1 * h;
                        (t1, self.signal.at(t1)?)
                    }
                    Method::Rk4 | Method::Rk4Frozen => {
                        // Times asked of the signal never decrease.
                        let (k1, xm, x1) = if self.method == Method::Rk4Frozen {
                            let x1 = self.signal.at(t1)?;
                            (self.plant.rate(&x1, &w), x1, x1)
                        } else {
                            let xm = self.signal.at(t0 + 0.5 * h)?;
                            (k1, xm, self.signal.at(t1)?)
                        };
                        let k2 = self.plant.rate(&xm, &(w + k1 * (0.5 * h)));
                        let k3 = self.plant.rate(&xm, &(w + k2 * (0.5 * h)));
                        let k4 = self.plant.rate(&x1, &(w + k3 * h));
                        self.w = w + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
                        (t1, x1)
                    }
                }
            }
        };
        let (truth, measured, rate) = self.plant.sample(&x, &self.w);
        self.prev = Some((t, rate));
        self.next_index += 1;
        Ok(Some(TraceSample {
            time: t,
            w: self.w,
            truth,
            measured,
        }))
    }
}

impl<S: Signal, P: Plant> Iterator for Run<S, P> {
    type Item = Result<TraceSample, S::Error>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        let r = self.step();
        if !matches!(r, Ok(Some(_))) {
            self.done = true;
        }
        r.transpose()
    }
}
