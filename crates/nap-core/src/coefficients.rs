//! Error terms -> the 78 system coefficients AA0..CL12 of the laboratory
//! equations (Figure 3 / Appendix B Figure 2-1).
//!
//! Rather than 78 hand-typed formulas, every coefficient is obtained from the
//! sensor model itself, so that the same few lines serve every coefficient,
//! every arm length and every model:
//!
//! * a sensor at `q = p + d` (nominal position `p = rho_i u_i`, location error
//!   `d = (S_ij1, S_ij2, S_ij3)`) on a rigid body sees
//!   `a(q) = a0 + wdot x q + w x (w x q)` (equation A1-13 / A1-26);
//! * it reports `Q = E_ij0 + (u_j + e) . a(q)` with `e = (E_ij1, E_ij2, E_ij3)`
//!   (equations A1-23..A1-25);
//! * the package combines the nine outputs as in A1-17..A1-19 (angular) and
//!   Appendix A3 (linear: the three origin sensors).
//!
//! `(u_j + e) . a(q)` is exactly linear in the 13 regressors `1, wdot, w_a w_b,
//! a0` and bilinear in `(u_j + e, p + d)`; its coefficients are written out in
//! [`regressors`]. The nominal part `(u_j, p)` of the combination is the
//! identity (that is what A1-17..A1-19 are built for) and is left out, so a
//! coefficient is computed from its error terms alone, without cancellation.
//!
//! Three models differ only in the products of a location error with a
//! sensitivity error (`e` with `d`):
//!
//! * [`Model::Exact`] keeps them everywhere. The laboratory equations are then
//!   exact for a rigid body carrying nine sensors of model A1-23..A1-25. They
//!   are the `delta*epsilon` terms of Table A1-2 (angular) and Table A3-2
//!   (linear).
//! * [`Model::FirstOrder`] is Appendix B Figure 2-2 with its slips repaired:
//!   it drops the products in the angular channels (Figure 2-2 does) and keeps
//!   them in the linear ones (Figure 2-2 and Table A3-2 do).
//! * [`Model::Report`] is Figure 2-2 exactly as printed, including the three
//!   places where it contradicts the kinematics (AA2, BA1, CA0; see
//!   docs/DEVIATIONS.md), so that the report's own coefficient values can be
//!   reproduced.
//!
//! The model is written once, in [`coefficient_rows`], over the scalar trait
//! [`Real`]: with `f64` it gives the coefficients, with
//! dual numbers their exact derivatives with respect to the 63 error terms
//! (the Jacobian that `uncertainty` propagates tolerances through). For `f64`
//! every operation is the one a plain-`f64` model would do, in the same
//! order, so the coefficients are bit-identical to the model's earlier
//! `f64`-only form (checked on the 19 shipped matrices' coefficient files in
//! all three models).

use crate::dual::Real;
use crate::error_terms::{Arms, ErrorTerms, Sensor};
pub use crate::kinematics::{regressors, PER_CHANNEL};
use crate::layout::Package;
use crate::Vec3;

/// Which coefficient model to build from error terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Model {
    /// Rigid-body kinematics with the sensor model A1-23..A1-25, nothing
    /// neglected (Table A1-2 and A3-2 including their product terms).
    #[default]
    Exact,
    /// Figure 2-2 repaired: first order in the angular channels, exact in the
    /// linear ones.
    FirstOrder,
    /// Figure 2-2 as printed in the report (with its AA2, BA1 and CA0 slips).
    Report,
}

/// The six output channels of the laboratory equations, in the order of
/// Figure 3 (angular x, y, z, linear x, y, z).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Measured angular acceleration about x (coefficients AA0..AA12).
    AA,
    /// Measured angular acceleration about y (BA0..BA12).
    BA,
    /// Measured angular acceleration about z (CA0..CA12).
    CA,
    /// Measured linear acceleration along x (AL0..AL12).
    AL,
    /// Measured linear acceleration along y (BL0..BL12).
    BL,
    /// Measured linear acceleration along z (CL0..CL12).
    CL,
}

impl Channel {
    /// The six channels in Figure 3 order.
    pub const ALL: [Channel; 6] = [
        Channel::AA,
        Channel::BA,
        Channel::CA,
        Channel::AL,
        Channel::BL,
        Channel::CL,
    ];

    /// Position of the channel in a six-vector.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The coefficient prefix, e.g. `"AA"`.
    pub const fn prefix(self) -> &'static str {
        match self {
            Channel::AA => "AA",
            Channel::BA => "BA",
            Channel::CA => "CA",
            Channel::AL => "AL",
            Channel::BL => "BL",
            Channel::CL => "CL",
        }
    }
}

/// The 78 system coefficients, `rows[channel][k]` = `<prefix><k>` (e.g.
/// `rows[0][9]` is AA9), with `k` = 0 bias, 1..3 wdot x/y/z, 4..9 the products
/// wx^2 wy^2 wz^2 wxwy wxwz wywz, 10..12 linear x/y/z (Figure 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// Coefficients by channel (Figure 3 order) and term.
    pub rows: [[f64; PER_CHANNEL]; 6],
}

impl Coefficients {
    /// All coefficients zero: a perfect package.
    pub const fn zero() -> Coefficients {
        Coefficients {
            rows: [[0.0; PER_CHANNEL]; 6],
        }
    }

    /// Coefficient `<prefix><k>` of a channel.
    pub fn get(&self, c: Channel, k: usize) -> f64 {
        self.rows[c.index()][k]
    }

    /// The report's name of coefficient `k` of channel `c`, e.g. `AA10`.
    pub fn name(c: Channel, k: usize) -> String {
        format!("{}{}", c.prefix(), k)
    }

    /// Looks a coefficient up by its report name (`"BA5"`).
    pub fn by_name(&self, name: &str) -> Option<f64> {
        let c = Channel::ALL.iter().find(|c| name.starts_with(c.prefix()))?;
        let k: usize = name[2..].parse().ok()?;
        (k < PER_CHANNEL).then(|| self.get(*c, k))
    }

    /// Builds the coefficients of a package from its error terms.
    pub fn from_error_terms(terms: &ErrorTerms, model: Model) -> Coefficients {
        Coefficients {
            rows: coefficient_rows(&terms.layout.bind(&terms.arms), &terms.rows, model),
        }
    }
}

/// The 78 coefficients (`[channel][k]` as in [`Coefficients::rows`]) of a
/// package of layout `package` whose error rows `E_ij0 E_ij1 E_ij2 E_ij3
/// S_ij1 S_ij2 S_ij3` (one per sensor, the layout's order;
/// [`ErrorTerms::rows`]) are given over any [`Real`] scalar.
///
/// This is the one implementation of the coefficient model: with `f64` it is
/// [`Coefficients::from_error_terms`]; with [`Dual`](crate::dual::Dual) or
/// [`HyperDual`](crate::dual::HyperDual) error terms it gives the exact first
/// or second derivatives of every coefficient with respect to the error
/// terms (`uncertainty` builds the Jacobian so). The kinematics and the
/// combination are the layout's ([`Package::coefficient_rows`]); for the
/// 3-2-2-2 (A1-17..A1-19, Appendix A3) they are the report's formulas, in
/// the report's order of operations.
pub fn coefficient_rows<T: Real>(
    package: &Package,
    rows: &[[T; 7]],
    model: Model,
) -> [[T; PER_CHANNEL]; 6] {
    // Figure 2-2 drops the products in the angular channels (also those
    // entering through the origin sensors); every model keeps them in the
    // linear channels, as Figure 2-2 and Table A3-2 do.
    let mut out = package.coefficient_rows(rows, model == Model::Exact);
    // The report's slips are slips of its 3-2-2-2 formulas.
    if model == Model::Report && package.layout().is_nap_3222() {
        apply_report_slips(&mut out, rows, &package.arms());
    }
    out
}

/// Nominal position of a 3-2-2-2 location: the origin, or `rho_i` along
/// axis `i`.
pub fn nominal_position(arms: &Arms, location: usize) -> Vec3 {
    let mut p = Vec3::zeros();
    if location > 0 {
        p[location - 1] = arms.of(location);
    }
    p
}

/// Applies the three slips of the printed Figure 2-2 to first-order
/// coefficients (each difference checked against the printed formulas in the
/// tests):
///
/// * AA2 is printed `-E321/2 + (S231 - S031)/(2R)`; kinematics gives
///   `-(S231 - S031)/(2R)` (Table A1-2 shares the printed sign);
/// * BA1 is printed `E312/2 + ...`; kinematics gives `-E312/2` (so does
///   Table A1-2's B1, whose printed sign is also `+`);
/// * CA0 is printed `(E120 - E010 - E210 + E010)/(2R)`: the second E010 should
///   be E020 (Table A1-2's C0 has it right).
fn apply_report_slips<T: Real>(c: &mut [[T; PER_CHANNEL]; 6], rows: &[[T; 7]], arms: &Arms) {
    let (r1, r2) = (arms.of(1), arms.of(2));
    // S231 and S031: location errors along x (column 4) of the z sensors on
    // the y axis and at the origin; E312: the x sensor on z, sensitivity to y;
    // E020, E010: the origin y and x biases.
    let s231 = rows[Sensor::Y3.row()][4];
    let s031 = rows[Sensor::O3.row()][4];
    let e312 = rows[Sensor::Z1.row()][2];
    let (e020, e010) = (rows[Sensor::O2.row()][0], rows[Sensor::O1.row()][0]);
    c[0][2] += (s231 - s031) / r2;
    c[1][1] += e312;
    c[2][0] += e020 / (2.0 * r1) - e010 / (2.0 * r2);
}
