//! The mathematics of the nine-accelerometer package (NAP, 3-2-2-2 layout) of
//! DOT HS-807-370: error terms, the 78 system coefficients, the system matrices
//! and their inverse, input signals and their interpolation, the laboratory
//! model (NAPLABG) and the field model (NAPFLDEUL / NAPFLDRK), the nine-channel
//! combination, the calibration fit, the verification residual, the one
//! rule for sample times ([`decimal`]), the forward sensor model that
//! simulations put through them (`sensors`), the CFC filter and the head
//! criteria, and the uncertainty of the coefficients and of corrected traces.
//!
//! Units inside this crate: linear acceleration in in/s^2, angular acceleration
//! in rad/s^2, angular velocity in rad/s, lengths in inches, time in seconds.
//! Six-vectors are ordered angular x, y, z then linear x, y, z.
//!
//! There is no I/O here; the file formats live in `nap-io`.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod bands;
pub mod calib;
pub mod coefficients;
pub mod constants;
pub mod criteria;
pub mod dd;
pub mod decimal;
pub mod dual;
pub mod error_terms;
pub mod field;
pub mod filter;
pub mod grid;
pub mod interp;
pub mod kinematics;
pub mod lab;
pub mod layout;
pub mod nine;
pub mod random;
pub mod residual;
pub mod run;
pub mod sensors;
pub mod signal;
pub mod system;
#[doc(hidden)]
pub mod testing;
pub mod uncertainty;

pub use coefficients::{Channel, Coefficients, Model};
pub use error_terms::{Arms, ErrorTerms, Sensor};
pub use field::{field_run, FieldModel, FieldRun};
pub use grid::{GridError, TimeGrid};
pub use interp::{Interp, SampleStream, StreamError};
pub use lab::{lab_run, LabModel, LabRun};
pub use layout::{Class, Layout, Package};
pub use run::{Method, Plant, Run, TraceSample};
pub use signal::{Pulse, PulseSet, PulseSpecError, Signal};
pub use system::{FieldMatrices, SystemError, SystemMatrices};

/// A 3-vector of f64 (angular velocity, one triad of accelerations).
pub type Vec3 = nalgebra::SVector<f64, 3>;
/// A 6-vector of f64: angular x, y, z then linear x, y, z.
pub type Vec6 = nalgebra::SVector<f64, 6>;
/// A 6x6 matrix of f64 ([A+I], [B], [C], [D]).
pub type Mat6 = nalgebra::SMatrix<f64, 6, 6>;

/// The six angular-velocity products multiplied by the columns of [B], in the
/// report's order: wx^2, wy^2, wz^2, wx*wy, wx*wz, wy*wz (Figure 4).
#[inline]
pub fn omega_products(w: &Vec3) -> Vec6 {
    Vec6::new(
        w.x * w.x,
        w.y * w.y,
        w.z * w.z,
        w.x * w.y,
        w.x * w.z,
        w.y * w.z,
    )
}
