//! The laboratory model (Section 3, NAPLABG of Appendix C): from a known true
//! motion to what the package reports.
//!
//! The angular velocity is integrated from the true angular acceleration by
//! RK4 with the input evaluated at each stage's own time (for analytic input
//! that is Simpson's rule on the exact pulse); the package's output follows
//! the laboratory equations of Figure 3 through [`SystemMatrices::measure`],
//! the one implementation of those equations.

use crate::run::{Method, Plant, Run};
use crate::signal::Signal;
use crate::system::SystemMatrices;
use crate::{TimeGrid, Vec3, Vec6};

/// The laboratory model as a [`Plant`]: `w' = wdot_true`, output Figure 3.
#[derive(Debug, Clone, Copy)]
pub struct LabModel(pub SystemMatrices);

impl Plant for LabModel {
    #[inline]
    fn rate(&self, x: &Vec6, _w: &Vec3) -> Vec3 {
        x.fixed_rows::<3>(0).into_owned()
    }
    #[inline]
    fn sample(&self, x: &Vec6, w: &Vec3) -> (Vec6, Vec6, Vec3) {
        (*x, self.0.measure(x, w), self.rate(x, w))
    }
}

/// A laboratory run: an iterator of trace samples.
pub type LabRun<S> = Run<S, LabModel>;

/// Starts a laboratory run of the package `sys` driven by the true motion
/// `signal`, sampled on `grid`, from angular velocity `omega0`.
pub fn lab_run<S: Signal>(
    sys: SystemMatrices,
    signal: S,
    grid: TimeGrid,
    omega0: Vec3,
) -> LabRun<S> {
    Run::new(LabModel(sys), signal, grid, Method::Rk4, omega0)
}
