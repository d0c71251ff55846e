//! The field model (Section 4, NAPFLDEUL and NAPFLDRK of Appendix D): from
//! what the package measured to the corrected accelerations, integrating the
//! angular velocity as it goes (Figures 4 and 5).
//!
//! NAPFLDRK handed IMSL's DVERK inputs frozen at the end of each step; here
//! RK4 evaluates the measured record at every stage's own time through the
//! signal's interpolation, which is what makes it fourth order.

use crate::run::{Plant, Run};
use crate::signal::Signal;
use crate::system::FieldMatrices;
use crate::{TimeGrid, Vec3, Vec6};

pub use crate::run::{Method, TraceSample as FieldSample};

/// The field model as a [`Plant`]: `w' = ` the corrected angular
/// acceleration, sample = (corrected, measured).
#[derive(Debug, Clone, Copy)]
pub struct FieldModel(pub FieldMatrices);

impl Plant for FieldModel {
    #[inline]
    fn rate(&self, m: &Vec6, w: &Vec3) -> Vec3 {
        self.0.angular(m, w)
    }
    #[inline]
    fn sample(&self, m: &Vec6, w: &Vec3) -> (Vec6, Vec6) {
        (self.0.correct(m, w), *m)
    }
}

/// A field run: an iterator of trace samples.
pub type FieldRun<S> = Run<S, FieldModel>;

/// Starts a field correction of the measured record `signal` with the field
/// matrices `fm`, on `grid`, by `method`, from angular velocity `omega0`.
pub fn field_run<S: Signal>(
    fm: FieldMatrices,
    signal: S,
    grid: TimeGrid,
    method: Method,
    omega0: Vec3,
) -> FieldRun<S> {
    Run::new(FieldModel(fm), signal, grid, method, omega0)
}
