//! Sensor tolerances -> the uncertainty of the 78 system coefficients
//! (docs/UNCERTAINTY.md; the propagation that Appendix A Section 3 does by hand
//! for the 13 coefficients of the uncorrected `wdot_x`, equations A-48..A-76).
//!
//! # What is propagated
//!
//! A package's 63 error terms (per sensor: bias `E_ij0`, sensitivities
//! `E_ij1..E_ij3`, location errors `S_ij1..S_ij3`; `error_terms`) are taken as
//! **independent normal** variables around a nominal error-term set (default
//! a perfect package), with the standard deviations of a [`Tolerances`]. The
//! coefficients are the exact model of `coefficients` (rigid-body kinematics
//! with the sensor model A1-23..A1-25), and three ways give their mean and
//! 78 x 78 covariance:
//!
//! * [`first_order`]: `mean = f(x0)`, `cov = J S J^T`, with `J` the exact
//!   Jacobian of the model at the nominal `x0` (forward-mode dual numbers,
//!   `dual`; no finite differences) and `S` the diagonal covariance of the
//!   error terms. This is what Appendix A does (A-48..A-60).
//! * [`second_order`]: adds the Hessian terms. Every coefficient is a
//!   polynomial of degree two in the error terms (the only products are a
//!   sensitivity times a location error of the same sensor, the
//!   `delta*epsilon` terms of Tables A1-2 and A3-2), so for normal errors
//!   `mean = f(x0) + tr(H S)/2` and
//!   `cov_ab = J_a S J_b^T + tr(H_a S H_b S)/2` are **exact**, not an
//!   approximation. The Hessians come from hyper-dual numbers. Some
//!   coefficients have no first-order part at a perfect nominal (AL1 of the
//!   origin x sensor is `S012 E013 - S013 E012`): first order calls them
//!   certain, second order gives their spread.
//! * [`monte_carlo`]: `draws` error-term sets drawn with the project's seeded
//!   normal generator ([`crate::random::Normal`]), each through the exact
//!   model; the sample mean and covariance, with their own sampling error
//!   ([`MonteCarlo::se_mean`], [`MonteCarlo::se_sd`]).
//!
//! # What is not included
//!
//! Sensor noise (the report's `epsilon_0` is "bias plus noise"; here it is a
//! constant bias per package), the angular velocity at the start of a run
//! (`omega0`), the sample rate and the integration error of the field
//! correction, the acceleration-squared terms `epsilon_4..epsilon_6` of A-31,
//! and any correlation between error terms (a common mounting error that
//! tilts several sensors together would correlate them).
//!
//! # Which cross-axis sigma goes where
//!
//! A-31 writes a sensor's output as `R_u + e1 R_u + e2 R_v + e3 R_w`, with
//! `u` its sensitive axis and `v`, `w` the two others, without saying which
//! is which. Here `(u, v, w)` is cyclic: an x sensor's `v, w` are y, z; a y
//! sensor's z, x; a z sensor's x, y. So [`SensorTolerance::cross2`] is the
//! sigma of `E_ij(j+1)` and [`SensorTolerance::cross3`] of `E_ij(j+2)`
//! (indices modulo 3). With the report's `sigma(e2) = sigma(e3)` the choice
//! does not matter.

use crate::coefficients::{coefficient_rows, Channel, Coefficients, Model, PER_CHANNEL};
use crate::constants::G;
use crate::dual::{Dual, HyperDual, Real};
use crate::error_terms::{Arms, ErrorTerms, Sensor};
use crate::layout::{Layout, Package};
use crate::random::Normal;
use nalgebra::DMatrix;
use thiserror::Error;

/// A dense f64 matrix of any size (the Jacobian, the covariances), so that
/// users need not name nalgebra.
pub type DynMatrix = DMatrix<f64>;

/// Number of error terms of the 3-2-2-2 package: nine sensors of seven
/// terms. A package of another layout has [`PER_SENSOR`] per sensor.
pub const ERROR_TERMS: usize = 63;

/// Number of system coefficients: six channels of [`PER_CHANNEL`].
pub const COEFFICIENTS: usize = 6 * PER_CHANNEL;

/// Error terms per sensor: bias, three sensitivities, three location errors.
pub const PER_SENSOR: usize = 7;

/// Largest asymmetry `|c_ij - c_ji|`, relative to `sqrt(c_ii c_jj)`, that a
/// covariance may show (rounding of a matrix computed unsymmetrically by
/// another tool); the stored matrix is then the symmetric mean of the two.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Largest negative eigenvalue, relative to the largest eigenvalue, that a
/// covariance may have and still count as positive semidefinite: rounding
/// in `J S J^T` and in the eigen-decomposition leaves eigenvalues of a few
/// `1e-16` of the largest where the exact ones are zero (a first-order
/// covariance has rank at most 63 < 78). Such eigenvalues are taken as zero.
pub const SEMIDEFINITE_TOLERANCE: f64 = 1e-10;

/// Why a tolerance specification or a covariance is refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum UncertaintyError {
    /// A standard deviation is negative, NaN or infinite.
    #[error("the {what} sigma of sensor {sensor} must be a finite number >= 0, found {value}")]
    BadTolerance {
        /// The sensor's report label, e.g. `23`.
        sensor: String,
        /// Which sigma (`bias`, `scale-factor`, ...).
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A moment arm is zero, negative or not a number.
    #[error("the moment arm rho_{location} must be a finite number > 0, found {value}")]
    BadArm {
        /// Location of the arm (1, 2 or 3).
        location: usize,
        /// The value given.
        value: f64,
    },
    /// A sensor's axis is not a coordinate axis: its sensitivities'
    /// sigmas, which are given for the axis and the two across it, do not
    /// fall on the error file's x, y, z columns.
    #[error("sensor {sensor}: naptol's tolerances need a sensitive axis along x, y or z")]
    OffAxis {
        /// The sensor's label.
        sensor: String,
    },
    /// The tolerances do not have one entry per sensor of the layout.
    #[error("the tolerances name {found} sensors, the layout has {expected}")]
    SensorCount {
        /// Entries given.
        found: usize,
        /// Sensors of the layout.
        expected: usize,
    },
    /// A nominal error term is NaN or infinite.
    #[error("the nominal error term {name} is not a finite number ({value})")]
    NonFiniteNominal {
        /// The term's name, e.g. `E231`.
        name: String,
        /// The value given.
        value: f64,
    },
    /// Fewer than two Monte Carlo draws: no sample covariance.
    #[error("the Monte Carlo needs at least 2 draws, found {draws}")]
    TooFewDraws {
        /// The number asked for.
        draws: usize,
    },
    /// A covariance that is not 78 x 78.
    #[error("a coefficient covariance is {COEFFICIENTS} x {COEFFICIENTS}, found {rows} x {cols}")]
    Shape {
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
    },
    /// A mean or covariance entry that is NaN or infinite.
    #[error("the {what} of {name} is not a finite number ({value})")]
    NonFinite {
        /// `mean` or `covariance`.
        what: &'static str,
        /// The coefficient (`AA3`) or pair (`AA3 BL10`).
        name: String,
        /// The value.
        value: f64,
    },
    /// A negative variance.
    #[error("the variance of {name} must be >= 0, found {value}")]
    NegativeVariance {
        /// The coefficient.
        name: String,
        /// The variance found.
        value: f64,
    },
    /// `c_ij` and `c_ji` differ by more than [`SYMMETRY_TOLERANCE`].
    #[error(
        "the covariance is not symmetric: ({row}, {col}) is {upper}, ({col}, {row}) is {lower}"
    )]
    NotSymmetric {
        /// First coefficient.
        row: String,
        /// Second coefficient.
        col: String,
        /// `c_row,col`.
        upper: f64,
        /// `c_col,row`.
        lower: f64,
    },
    /// An eigenvalue below `-SEMIDEFINITE_TOLERANCE` times the largest.
    #[error(
        "the covariance is not positive semidefinite: eigenvalue {eigenvalue:e} \
         (largest {largest:e})"
    )]
    NotSemidefinite {
        /// The most negative eigenvalue.
        eigenvalue: f64,
        /// The largest eigenvalue.
        largest: f64,
    },
}

/// Index of coefficient `k` of channel `c` in the flat order used by every
/// vector and matrix here: `AA0..AA12, BA0..BA12, ..., CL0..CL12`.
pub const fn coefficient_index(c: Channel, k: usize) -> usize {
    c.index() * PER_CHANNEL + k
}

/// The report name of flat coefficient `i` (`AA0` for 0, `CL12` for 77),
/// `None` past the end.
pub fn coefficient_name(i: usize) -> Option<String> {
    (i < COEFFICIENTS).then(|| Coefficients::name(Channel::ALL[i / PER_CHANNEL], i % PER_CHANNEL))
}

/// The 78 coefficients in flat order.
pub fn flatten(c: &Coefficients) -> [f64; COEFFICIENTS] {
    std::array::from_fn(|i| c.rows[i / PER_CHANNEL][i % PER_CHANNEL])
}

/// Coefficients from 78 values in flat order.
pub fn unflatten(v: &[f64; COEFFICIENTS]) -> Coefficients {
    Coefficients {
        rows: std::array::from_fn(|c| std::array::from_fn(|k| v[c * PER_CHANNEL + k])),
    }
}

/// The name of error term `i` of the 3-2-2-2 package in the order of an
/// error file read row by row (`E010 E011 E012 E013 S011 S012 S013 E020
/// ...`; Appendix B Figure 2-2's names), `None` past the end.
pub fn error_term_name(i: usize) -> Option<String> {
    (i < ERROR_TERMS).then(|| term_name(&Sensor::ALL[i / PER_SENSOR].label(), i % PER_SENSOR))
}

/// The name of error term `i` of a package of `layout` (its sensors' rows
/// read in order): `E<label><k>` and `S<label><k>` as in Figure 2-2 for a
/// two-digit label, `<label>:E<k>` / `<label>:S<k>` for any other.
pub fn error_term_name_of(layout: &Layout, i: usize) -> Option<String> {
    let s = layout.sensors().get(i / PER_SENSOR)?;
    Some(term_name(&s.label, i % PER_SENSOR))
}

fn term_name(label: &str, col: usize) -> String {
    let (letter, k) = if col < 4 { ('E', col) } else { ('S', col - 3) };
    if label.len() == 2 && label.bytes().all(|b| b.is_ascii_digit()) {
        format!("{letter}{label}{k}")
    } else {
        format!("{label}:{letter}{k}")
    }
}

/// The error terms of a set in flat order (the error file read row by row).
pub fn error_term_values(t: &ErrorTerms) -> Vec<f64> {
    t.rows.iter().flatten().copied().collect()
}

/// Standard deviations of one sensor's errors (Appendix A, A-61..A-63, and
/// the location error below them).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorTolerance {
    /// Bias `sigma(e0)`, in g.
    pub bias_g: f64,
    /// Scale factor `sigma(e1)`, a fraction (0.05 for 5 %).
    pub scale: f64,
    /// Cross-axis `sigma(e2)`, a fraction, for the axis after the sensitive
    /// one (cyclic: y for an x sensor; see the module docs).
    pub cross2: f64,
    /// Cross-axis `sigma(e3)`, a fraction, for the axis after that.
    pub cross3: f64,
    /// Location error `sigma(delta)` along each axis, inches.
    pub location: f64,
}

impl SensorTolerance {
    /// A sensor with both cross-axis sigmas equal (the report's case).
    pub const fn new(bias_g: f64, scale: f64, cross: f64, location: f64) -> SensorTolerance {
        SensorTolerance {
            bias_g,
            scale,
            cross2: cross,
            cross3: cross,
            location,
        }
    }

    /// The report's example (A-61..A-63 and the text below them): an
    /// accelerometer for 200 g with `sigma(e0) = 1 g`, `sigma(e1) = 5 %`,
    /// `sigma(e2) = sigma(e3) = 3 %`, located to `sigma(delta) = 0.01 in`.
    pub const APPENDIX_A: SensorTolerance = SensorTolerance::new(1.0, 0.05, 0.03, 0.01);

    /// Sigma of column `col` (0 bias, 1..3 sensitivity to x, y, z, 4..6
    /// location along x, y, z) of a sensor measuring along `direction`
    /// (1..3), in the error file's units (bias in/s^2).
    fn sigma(&self, direction: usize, col: usize) -> f64 {
        match col {
            0 => self.bias_g * G,
            1..=3 => match (col + 3 - direction) % 3 {
                0 => self.scale,
                1 => self.cross2,
                _ => self.cross3,
            },
            _ => self.location,
        }
    }
}

/// The tolerances of a package: a [`SensorTolerance`] per sensor and the
/// nominal error terms (with the arms) about which the errors vary.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerances {
    /// Per sensor, in the layout's order ([`Sensor::ALL`] for the
    /// 3-2-2-2).
    pub sensors: Vec<SensorTolerance>,
    /// The nominal package (its `arms` are the arms of the propagation; its
    /// run header is not used).
    pub nominal: ErrorTerms,
}

impl Tolerances {
    /// The same tolerance on every sensor of a perfect 3-2-2-2 package with
    /// `arms`.
    pub fn uniform(t: SensorTolerance, arms: Arms) -> Tolerances {
        Tolerances::uniform_of(Layout::nap_3222(), t, arms)
    }

    /// The same tolerance on every sensor of a perfect package of `layout`.
    pub fn uniform_of(layout: Layout, t: SensorTolerance, arms: Arms) -> Tolerances {
        let sensors = vec![t; layout.len()];
        Tolerances {
            sensors,
            nominal: ErrorTerms::perfect_of(layout, arms),
        }
    }

    /// A tolerance per sensor ([`Sensor::ALL`] order) on a perfect 3-2-2-2
    /// package.
    pub fn per_sensor(sensors: impl Into<Vec<SensorTolerance>>, arms: Arms) -> Tolerances {
        Tolerances {
            sensors: sensors.into(),
            nominal: ErrorTerms::perfect_of(Layout::nap_3222(), arms),
        }
    }

    /// The same tolerances about a nominal error-term set (e.g. a package's
    /// calibrated error terms); the arms become the nominal's.
    pub fn about(mut self, nominal: ErrorTerms) -> Tolerances {
        self.nominal = nominal;
        self
    }

    /// Checks every sigma (finite, >= 0), arm (finite, > 0) and nominal
    /// term (finite), one tolerance per sensor, each accelerometer's axis
    /// a coordinate axis.
    pub fn validate(&self) -> Result<(), UncertaintyError> {
        let layout = &self.nominal.layout;
        for (location, &value) in (1..).zip(self.nominal.arms.0.iter()) {
            let used =
                layout.is_nap_3222() || layout.sensors().iter().any(|s| s.arm == Some(location));
            if used && !(value.is_finite() && value > 0.0) {
                return Err(UncertaintyError::BadArm { location, value });
            }
        }
        if self.sensors.len() != layout.len() {
            return Err(UncertaintyError::SensorCount {
                found: self.sensors.len(),
                expected: layout.len(),
            });
        }
        for s in layout.sensors() {
            if s.direction().is_none() {
                return Err(UncertaintyError::OffAxis {
                    sensor: s.label.clone(),
                });
            }
        }
        for (s, t) in layout.sensors().iter().zip(&self.sensors) {
            for (what, value) in [
                ("bias", t.bias_g),
                ("scale-factor", t.scale),
                ("cross-axis 2", t.cross2),
                ("cross-axis 3", t.cross3),
                ("location", t.location),
            ] {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(UncertaintyError::BadTolerance {
                        sensor: s.label.clone(),
                        what,
                        value,
                    });
                }
            }
        }
        for (i, &value) in error_term_values(&self.nominal).iter().enumerate() {
            if !value.is_finite() {
                return Err(UncertaintyError::NonFiniteNominal {
                    name: error_term_name_of(layout, i).unwrap_or_default(),
                    value,
                });
            }
        }
        Ok(())
    }

    /// The standard deviations of the error terms in flat order
    /// ([`error_term_name_of`]), in the error file's units (biases in/s^2,
    /// sensitivities dimensionless, locations inches). Checked by
    /// [`Tolerances::validate`] first (a sensor off the coordinate axes
    /// gets the scale-factor sigma on its x column).
    pub fn sigmas(&self) -> Vec<f64> {
        let sensors = self.nominal.layout.sensors();
        (0..sensors.len() * PER_SENSOR)
            .map(|i| {
                let s = &sensors[i / PER_SENSOR];
                self.sensors[i / PER_SENSOR].sigma(s.direction().unwrap_or(1), i % PER_SENSOR)
            })
            .collect()
    }

    /// One package drawn from the tolerances: every term the nominal plus
    /// its sigma times a standard normal from `rng`, drawn in flat order (63
    /// normals per 3-2-2-2 package, seven per sensor, also for a zero sigma,
    /// so that the stream does not depend on which sigmas are zero).
    pub fn draw(&self, rng: &mut Normal) -> ErrorTerms {
        let sigma = self.sigmas();
        let mut t = self.nominal.clone();
        for (i, s) in sigma.iter().enumerate() {
            t.rows[i / PER_SENSOR][i % PER_SENSOR] += s * rng.sample();
        }
        t
    }
}

/// The model evaluated at `nominal` over scalar `T`, each error term made
/// from its nominal value and flat index by `seed`.
fn evaluate<T: Real>(
    package: &Package,
    nominal: &ErrorTerms,
    model: Model,
    seed: impl Fn(usize, f64) -> T,
) -> [[T; PER_CHANNEL]; 6] {
    let rows: Vec<[T; PER_SENSOR]> = (0..nominal.rows.len())
        .map(|s| std::array::from_fn(|c| seed(s * PER_SENSOR + c, nominal.rows[s][c])))
        .collect();
    coefficient_rows(package, &rows, model)
}

/// The number of error terms of a set.
fn term_count(terms: &ErrorTerms) -> usize {
    terms.rows.len() * PER_SENSOR
}

/// The exact Jacobian (78 x 63 for the 3-2-2-2; 78 x 7N) of the coefficients at `terms`:
/// `J[(a, i)] = d coefficient_a / d error_term_i`, flat orders
/// ([`coefficient_name`], [`error_term_name`]). One forward-mode dual
/// evaluation of the model per error term.
pub fn jacobian(terms: &ErrorTerms, model: Model) -> DMatrix<f64> {
    let n_terms = term_count(terms);
    let package = terms.layout.bind(&terms.arms);
    let mut j = DMatrix::zeros(COEFFICIENTS, n_terms);
    for i in 0..n_terms {
        let d = evaluate(&package, terms, model, |n, v| {
            if n == i {
                Dual::variable(v)
            } else {
                Dual::constant(v)
            }
        });
        for (a, x) in d.iter().flatten().enumerate() {
            j[(a, i)] = x.eps;
        }
    }
    j
}

/// The exact Hessians of the 78 coefficients at `terms`: element `a` is the
/// 63 x 63 (7N x 7N) matrix `d2 coefficient_a / d error_term_i d error_term_j`. The
/// model is quadratic, so they do not depend on `terms`. One hyper-dual
/// evaluation per pair `i <= j`.
pub fn hessians(terms: &ErrorTerms, model: Model) -> Vec<DMatrix<f64>> {
    let n_terms = term_count(terms);
    let package = terms.layout.bind(&terms.arms);
    let mut h = vec![DMatrix::zeros(n_terms, n_terms); COEFFICIENTS];
    for i in 0..n_terms {
        for j in i..n_terms {
            let d = evaluate(&package, terms, model, |n, v| HyperDual {
                re: v,
                e1: if n == i { 1.0 } else { 0.0 },
                e2: if n == j { 1.0 } else { 0.0 },
                e12: 0.0,
            });
            for (a, x) in d.iter().flatten().enumerate() {
                h[a][(i, j)] = x.e12;
                h[a][(j, i)] = x.e12;
            }
        }
    }
    h
}

/// The mean and 78 x 78 covariance of the coefficients, in flat order
/// ([`coefficient_name`]), in the coefficients' own units (the angular rows
/// act on rad/s^2, (rad/s)^2 and in/s^2, so e.g. AA0 is in rad/s^2 and AA10
/// in rad/s^2 per in/s^2). The covariance is symmetric and finite, with a
/// non-negative diagonal (checked on construction); positive
/// semidefiniteness is checked by [`CoefficientSampler::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct CoefficientCovariance {
    mean: Coefficients,
    cov: DMatrix<f64>,
}

impl CoefficientCovariance {
    /// Checks and stores a mean and covariance: 78 x 78, finite, the
    /// diagonal >= 0, symmetric within [`SYMMETRY_TOLERANCE`] (then stored
    /// as the symmetric mean of `c_ij` and `c_ji`).
    pub fn new(
        mean: Coefficients,
        cov: DMatrix<f64>,
    ) -> Result<CoefficientCovariance, UncertaintyError> {
        let (rows, cols) = cov.shape();
        if rows != COEFFICIENTS || cols != COEFFICIENTS {
            return Err(UncertaintyError::Shape { rows, cols });
        }
        let name = |i: usize| coefficient_name(i).unwrap_or_default();
        for (i, &value) in flatten(&mean).iter().enumerate() {
            if !value.is_finite() {
                return Err(UncertaintyError::NonFinite {
                    what: "mean",
                    name: name(i),
                    value,
                });
            }
        }
        for i in 0..COEFFICIENTS {
            for j in 0..COEFFICIENTS {
                let value = cov[(i, j)];
                if !value.is_finite() {
                    return Err(UncertaintyError::NonFinite {
                        what: "covariance",
                        name: format!("{} {}", name(i), name(j)),
                        value,
                    });
                }
            }
            if cov[(i, i)] < 0.0 {
                return Err(UncertaintyError::NegativeVariance {
                    name: name(i),
                    value: cov[(i, i)],
                });
            }
        }
        let mut sym = cov;
        for i in 0..COEFFICIENTS {
            for j in i + 1..COEFFICIENTS {
                let (upper, lower) = (sym[(i, j)], sym[(j, i)]);
                if upper == lower {
                    continue;
                }
                let scale = (sym[(i, i)] * sym[(j, j)]).sqrt();
                if (upper - lower).abs() > SYMMETRY_TOLERANCE * scale {
                    return Err(UncertaintyError::NotSymmetric {
                        row: name(i),
                        col: name(j),
                        upper,
                        lower,
                    });
                }
                let m = 0.5 * (upper + lower);
                sym[(i, j)] = m;
                sym[(j, i)] = m;
            }
        }
        Ok(CoefficientCovariance { mean, cov: sym })
    }

    /// The mean coefficients.
    pub fn mean(&self) -> &Coefficients {
        &self.mean
    }

    /// The 78 x 78 covariance, flat order.
    pub fn covariance(&self) -> &DMatrix<f64> {
        &self.cov
    }

    /// Standard deviation of flat coefficient `i` (`None` past the end).
    pub fn sd(&self, i: usize) -> Option<f64> {
        (i < COEFFICIENTS).then(|| self.cov[(i, i)].sqrt())
    }

    /// The 78 standard deviations, laid out as coefficients.
    pub fn sds(&self) -> Coefficients {
        unflatten(&std::array::from_fn(|i| self.cov[(i, i)].sqrt()))
    }

    /// Correlation of flat coefficients `i` and `j`; 0 when either has no
    /// spread, `None` past the end.
    pub fn correlation(&self, i: usize, j: usize) -> Option<f64> {
        if i >= COEFFICIENTS || j >= COEFFICIENTS {
            return None;
        }
        let s = (self.cov[(i, i)] * self.cov[(j, j)]).sqrt();
        Some(if s > 0.0 { self.cov[(i, j)] / s } else { 0.0 })
    }
}

/// First-order propagation: mean `f(x0)` and covariance `J S J^T` with the
/// exact Jacobian at the nominal terms and `S = diag(sigma^2)`.
pub fn first_order(
    tol: &Tolerances,
    model: Model,
) -> Result<CoefficientCovariance, UncertaintyError> {
    tol.validate()?;
    let mean = Coefficients::from_error_terms(&tol.nominal, model);
    let js = scaled_jacobian(tol, model);
    CoefficientCovariance::new(mean, &js * js.transpose())
}

/// `J diag(sigma)`, so that `J S J^T = (J diag(sigma)) (J diag(sigma))^T`
/// comes out exactly symmetric.
fn scaled_jacobian(tol: &Tolerances, model: Model) -> DMatrix<f64> {
    let mut js = jacobian(&tol.nominal, model);
    for (i, s) in tol.sigmas().iter().enumerate() {
        js.column_mut(i).scale_mut(*s);
    }
    js
}

/// Second-order propagation, exact for the (quadratic) coefficient model
/// under independent normal errors: `mean_a = f_a(x0) + tr(H_a S)/2`,
/// `cov_ab = J_a S J_b^T + tr(H_a S H_b S)/2`.
pub fn second_order(
    tol: &Tolerances,
    model: Model,
) -> Result<CoefficientCovariance, UncertaintyError> {
    tol.validate()?;
    let sigma = tol.sigmas();
    let js = scaled_jacobian(tol, model);
    let h = hessians(&tol.nominal, model);
    // With M_a = diag(sigma) H_a diag(sigma) flattened into row a of `m`,
    // tr(H_a S H_b S) = sum_kl M_a[k,l] M_b[k,l] = (m m^T)_ab.
    let n = sigma.len();
    let mut m = DMatrix::zeros(COEFFICIENTS, n * n);
    let mut mean = flatten(&Coefficients::from_error_terms(&tol.nominal, model));
    for (a, ha) in h.iter().enumerate() {
        for k in 0..n {
            mean[a] += 0.5 * ha[(k, k)] * sigma[k] * sigma[k];
            for l in 0..n {
                m[(a, k * n + l)] = ha[(k, l)] * sigma[k] * sigma[l];
            }
        }
    }
    let cov = &js * js.transpose() + (&m * m.transpose()) * 0.5;
    CoefficientCovariance::new(unflatten(&mean), cov)
}

/// A Monte Carlo estimate of the coefficients' mean and covariance, with its
/// own sampling error.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarlo {
    /// Sample mean and (unbiased, `N - 1`) sample covariance.
    pub estimate: CoefficientCovariance,
    /// Number of draws `N`.
    pub draws: usize,
    /// The seed of the generator.
    pub seed: u64,
    /// Standard error of each sample mean, `s / sqrt(N)` (flat order).
    pub se_mean: [f64; COEFFICIENTS],
    /// Standard error of each sample standard deviation, by the delta method
    /// from the sample's own fourth moment:
    /// `sqrt((m4 - (N-3)/(N-1) s^4) / N) / (2 s)` (for normal draws this is
    /// `s / sqrt(2 (N - 1))`); 0 for a coefficient with no spread.
    pub se_sd: [f64; COEFFICIENTS],
}

/// Monte Carlo through the exact model: `draws` packages drawn by
/// [`Tolerances::draw`] from a generator seeded with `seed`, each turned into
/// coefficients by `model`.
///
/// The sums are accumulated about the first-order mean `f(x0)` (which for
/// this model is the exact mean whenever the Hessians have no diagonal, as
/// for every model here), so that no precision is lost to a large mean.
pub fn monte_carlo(
    tol: &Tolerances,
    model: Model,
    draws: usize,
    seed: u64,
) -> Result<MonteCarlo, UncertaintyError> {
    tol.validate()?;
    if draws < 2 {
        return Err(UncertaintyError::TooFewDraws { draws });
    }
    let shift = flatten(&Coefficients::from_error_terms(&tol.nominal, model));
    let mut rng = Normal::new(seed);
    let mut s1 = [0.0; COEFFICIENTS];
    let mut s3 = [0.0; COEFFICIENTS];
    let mut s4 = [0.0; COEFFICIENTS];
    let mut s2 = DMatrix::<f64>::zeros(COEFFICIENTS, COEFFICIENTS);
    for _ in 0..draws {
        let k = flatten(&Coefficients::from_error_terms(&tol.draw(&mut rng), model));
        let x: [f64; COEFFICIENTS] = std::array::from_fn(|i| k[i] - shift[i]);
        for i in 0..COEFFICIENTS {
            s1[i] += x[i];
            let x2 = x[i] * x[i];
            s3[i] += x2 * x[i];
            s4[i] += x2 * x2;
            // Upper triangle only; mirrored below.
            for j in i..COEFFICIENTS {
                s2[(i, j)] += x[i] * x[j];
            }
        }
    }
    let n = draws as f64;
    let m: [f64; COEFFICIENTS] = std::array::from_fn(|i| s1[i] / n);
    let mut cov = DMatrix::zeros(COEFFICIENTS, COEFFICIENTS);
    for i in 0..COEFFICIENTS {
        for j in i..COEFFICIENTS {
            let c = (s2[(i, j)] - n * m[i] * m[j]) / (n - 1.0);
            cov[(i, j)] = c;
            cov[(j, i)] = c;
        }
        // Rounding can leave a spread-less coefficient at -1e-300.
        cov[(i, i)] = cov[(i, i)].max(0.0);
    }
    let mut se_mean = [0.0; COEFFICIENTS];
    let mut se_sd = [0.0; COEFFICIENTS];
    for i in 0..COEFFICIENTS {
        let var = cov[(i, i)];
        se_mean[i] = (var / n).sqrt();
        // Central fourth moment from the shifted power sums.
        let mu = m[i];
        let m4 =
            s4[i] / n - 4.0 * mu * s3[i] / n + 6.0 * mu * mu * s2[(i, i)] / n - 3.0 * mu.powi(4);
        let var_of_var = ((m4 - (n - 3.0) / (n - 1.0) * var * var) / n).max(0.0);
        se_sd[i] = if var > 0.0 {
            var_of_var.sqrt() / (2.0 * var.sqrt())
        } else {
            0.0
        };
    }
    let mean: [f64; COEFFICIENTS] = std::array::from_fn(|i| shift[i] + m[i]);
    Ok(MonteCarlo {
        estimate: CoefficientCovariance::new(unflatten(&mean), cov)?,
        draws,
        seed,
        se_mean,
        se_sd,
    })
}

/// Draws coefficient sets from a mean and covariance (for Monte Carlo
/// through the field correction): `mean + D V diag(sqrt(lambda)) z`, with
/// `D` the standard deviations, `V, lambda` the symmetric eigen-decomposition
/// of the correlation matrix and `z` standard normals.
///
/// Unlike a Cholesky factor this takes semidefinite covariances (a
/// first-order covariance has rank at most 63 of 78). The decomposition is
/// of the correlation matrix rather than the covariance because the
/// coefficients' scales differ by 1e4 (AA0 in rad/s^2 against AA1, a
/// fraction): rounding in a decomposition of the covariance would leak
/// `sqrt(1e-16 * largest variance)` into the coefficients that have no
/// spread. A coefficient whose variance is zero is drawn as its mean,
/// exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct CoefficientSampler {
    mean: [f64; COEFFICIENTS],
    /// Flat indices of the coefficients with a spread.
    spread: Vec<usize>,
    /// `D V diag(sqrt(lambda))` over those coefficients.
    transform: DMatrix<f64>,
}

impl CoefficientSampler {
    /// Factors the covariance; refuses one whose correlation matrix has an
    /// eigenvalue below `-SEMIDEFINITE_TOLERANCE` times its largest
    /// (smaller negative ones are rounding and are taken as zero).
    pub fn new(c: &CoefficientCovariance) -> Result<CoefficientSampler, UncertaintyError> {
        let spread: Vec<usize> = (0..COEFFICIENTS).filter(|&i| c.cov[(i, i)] > 0.0).collect();
        let n = spread.len();
        if n == 0 {
            // Nothing spreads: every draw is the mean (an all-zero
            // covariance, as naptol writes for zero tolerances).
            return Ok(CoefficientSampler {
                mean: flatten(&c.mean),
                spread,
                transform: DMatrix::zeros(0, 0),
            });
        }
        let sd: Vec<f64> = spread.iter().map(|&i| c.cov[(i, i)].sqrt()).collect();
        let corr = DMatrix::from_fn(n, n, |a, b| c.cov[(spread[a], spread[b])] / (sd[a] * sd[b]));
        let eig = corr.symmetric_eigen();
        let largest = eig.eigenvalues.iter().fold(0.0f64, |m, &v| m.max(v));
        let smallest = eig.eigenvalues.iter().fold(0.0f64, |m, &v| m.min(v));
        if smallest < -SEMIDEFINITE_TOLERANCE * largest {
            return Err(UncertaintyError::NotSemidefinite {
                eigenvalue: smallest,
                largest,
            });
        }
        let mut transform = eig.eigenvectors;
        for (k, &lambda) in eig.eigenvalues.iter().enumerate() {
            transform.column_mut(k).scale_mut(lambda.max(0.0).sqrt());
        }
        for (a, s) in sd.iter().enumerate() {
            transform.row_mut(a).scale_mut(*s);
        }
        Ok(CoefficientSampler {
            mean: flatten(&c.mean),
            spread,
            transform,
        })
    }

    /// One coefficient set; takes one standard normal from `rng` per
    /// coefficient with a spread.
    pub fn draw(&self, rng: &mut Normal) -> Coefficients {
        let z = nalgebra::DVector::from_fn(self.spread.len(), |_, _| rng.sample());
        let x = &self.transform * z;
        let mut v = self.mean;
        for (a, &i) in self.spread.iter().enumerate() {
            v[i] += x[a];
        }
        unflatten(&v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_orders() {
        assert_eq!(coefficient_name(0).as_deref(), Some("AA0"));
        assert_eq!(coefficient_name(13 + 9).as_deref(), Some("BA9"));
        assert_eq!(coefficient_name(77).as_deref(), Some("CL12"));
        assert_eq!(coefficient_name(78), None);
        assert_eq!(coefficient_index(Channel::BL, 10), 4 * 13 + 10);
        assert_eq!(error_term_name(0).as_deref(), Some("E010"));
        assert_eq!(error_term_name(6).as_deref(), Some("S013"));
        // Row 7 of the file is the x sensor on the z axis (31).
        assert_eq!(error_term_name(7 * 7 + 2).as_deref(), Some("E312"));
        assert_eq!(error_term_name(62).as_deref(), Some("S323"));
        assert_eq!(error_term_name(63), None);
        let t = ErrorTerms::perfect(2.0).with_e(3, 1, 2, 0.5);
        assert_eq!(error_term_values(&t)[7 * 7 + 2], 0.5);
        let k = Coefficients::from_error_terms(&t, Model::Exact);
        assert_eq!(unflatten(&flatten(&k)), k);
    }

    #[test]
    fn cross_axis_sigmas_are_cyclic() {
        let t = SensorTolerance {
            bias_g: 2.0,
            scale: 0.1,
            cross2: 0.2,
            cross3: 0.3,
            location: 0.4,
        };
        // x sensor: v = y, w = z; y sensor: v = z, w = x; z sensor: v = x, w = y.
        assert_eq!(
            [t.sigma(1, 1), t.sigma(1, 2), t.sigma(1, 3)],
            [0.1, 0.2, 0.3]
        );
        assert_eq!(
            [t.sigma(2, 1), t.sigma(2, 2), t.sigma(2, 3)],
            [0.3, 0.1, 0.2]
        );
        assert_eq!(
            [t.sigma(3, 1), t.sigma(3, 2), t.sigma(3, 3)],
            [0.2, 0.3, 0.1]
        );
        assert_eq!(t.sigma(2, 0), 2.0 * G);
        assert_eq!([t.sigma(3, 4), t.sigma(3, 6)], [0.4, 0.4]);
    }

    #[test]
    fn bad_specifications_are_refused() {
        let ok = Tolerances::uniform(SensorTolerance::APPENDIX_A, Arms::equal(4.0));
        assert!(ok.validate().is_ok());
        let mut t = ok.clone();
        t.sensors[6].cross3 = -0.1;
        assert_eq!(
            t.validate().unwrap_err().to_string(),
            "the cross-axis 3 sigma of sensor 23 must be a finite number >= 0, found -0.1"
        );
        let t = Tolerances::uniform(SensorTolerance::APPENDIX_A, Arms([4.0, 0.0, 4.0]));
        assert!(matches!(
            first_order(&t, Model::Exact),
            Err(UncertaintyError::BadArm { location: 2, .. })
        ));
        let t = ok
            .clone()
            .about(ErrorTerms::perfect(4.0).with_s(1, 2, 3, f64::NAN));
        assert_eq!(
            t.validate().unwrap_err().to_string(),
            "the nominal error term S123 is not a finite number (NaN)"
        );
        assert_eq!(
            monte_carlo(&ok, Model::Exact, 1, 0).unwrap_err(),
            UncertaintyError::TooFewDraws { draws: 1 }
        );
    }

    #[test]
    fn covariance_checks() {
        let m = Coefficients::zero();
        let n = COEFFICIENTS;
        assert_eq!(
            CoefficientCovariance::new(m, DMatrix::zeros(3, n)).unwrap_err(),
            UncertaintyError::Shape { rows: 3, cols: n }
        );
        let mut c = DMatrix::identity(n, n);
        c[(1, 1)] = -1.0;
        assert!(matches!(
            CoefficientCovariance::new(m, c),
            Err(UncertaintyError::NegativeVariance { .. })
        ));
        let mut c = DMatrix::identity(n, n);
        c[(0, 14)] = 0.5;
        assert_eq!(
            CoefficientCovariance::new(m, c).unwrap_err().to_string(),
            "the covariance is not symmetric: (AA0, BA1) is 0.5, (BA1, AA0) is 0"
        );
        let mut c = DMatrix::identity(n, n);
        c[(0, 14)] = 0.5;
        c[(14, 0)] = 0.5 + 1e-12;
        let ok = CoefficientCovariance::new(m, c).unwrap();
        assert_eq!(ok.covariance()[(0, 14)], ok.covariance()[(14, 0)]);
        assert_eq!(ok.correlation(0, 14), Some(0.5 + 0.5e-12));
        let mut c = DMatrix::identity(n, n);
        c[(5, 5)] = f64::INFINITY;
        assert!(matches!(
            CoefficientCovariance::new(m, c),
            Err(UncertaintyError::NonFinite { .. })
        ));
        // Not semidefinite: a correlation of 2.
        let mut c = DMatrix::identity(n, n);
        c[(0, 1)] = 2.0;
        c[(1, 0)] = 2.0;
        let bad = CoefficientCovariance::new(m, c).unwrap();
        assert!(matches!(
            CoefficientSampler::new(&bad),
            Err(UncertaintyError::NotSemidefinite { .. })
        ));
    }
}
