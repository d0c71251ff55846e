//! Unequal moment arms in the coefficient math (Appendix A1's rho_1, rho_2,
//! rho_3; docs/ARMS.md).
//!
//! Two independent checks that every angular coefficient takes the arm of the
//! location it comes from:
//!
//! * **kinematics**: each of the 78 coefficients is measured on the rigid-body
//!   simulation of `common` (nine sensors, full kinematics, the sensor model
//!   A1-23..A1-25) by probing it with one input at a time, and compared with
//!   `Coefficients::from_error_terms`;
//! * **the printed tables**: Table A1-2 (angular) and Table A3-2 (linear) are
//!   embedded below verbatim as the report's text gives them, parsed and
//!   evaluated with `rho_1, rho_2, rho_3` as printed. They agree with the
//!   model everywhere except the four slips listed in [`A1_2_SLIPS`]; one of
//!   them (C2, a location-2 term over `2 rho_3`) only shows with unequal arms.

use crate::common::{sensor_outputs, Rng};
use nap_core::nine::Nine;
use nap_core::{Arms, Channel, Coefficients, ErrorTerms, Model, Sensor, Vec3, Vec6};

/// Arms of a VRTC-like head (Section 6.1.2: unequal arms; Figure 59's
/// dimensions are not in the text, so these are only distinct values).
const UNEQUAL: [f64; 3] = [1.2, 1.9, 2.4];
const EQUAL: [f64; 3] = [1.5; 3];

/// Table A1-2 (report lines 1619-1806), verbatim, blank lines dropped.
const TABLE_A1_2: &str = r#"
$$A_0 = \frac{\epsilon_{2z0} - \epsilon_{0z0}}{2\rho_2} - \frac{\epsilon_{3y0} - \epsilon_{0y0}}{2\rho_3}$$
$$A_1 = \frac{1}{2} (\epsilon_{2z3} + \epsilon_{3y2}) + \frac{\delta_{2z2} - \delta_{0z2}}{2\rho_2} + \frac{\delta_{3y3} - \delta_{0y3}}{2\rho_3}$$
$$- \frac{\delta_{2z3}\epsilon_{2z2} - \delta_{0z3}\epsilon_{0z2}}{2\rho_2} + \frac{\delta_{2z2}\epsilon_{2z3} - \delta_{0z2}\epsilon_{0z3}}{2\rho_2}$$
$$+ \frac{\delta_{3y3}\epsilon_{3y2} - \delta_{0y3}\epsilon_{0y2}}{2\rho_3} - \frac{\delta_{3y2}\epsilon_{3y3} - \delta_{0y2}\epsilon_{0y3}}{2\rho_3}$$
$$A_2 = -\frac{1}{2}\epsilon_{3y1} + \frac{\delta_{2z1} - \delta_{0z1}}{2\rho_2} + \frac{\delta_{2z3}\epsilon_{2z1} - \delta_{0z3}\epsilon_{0z1}}{2\rho_2}$$
$$- \frac{\delta_{2z1}\epsilon_{2z3} - \delta_{0z1}\epsilon_{0z3}}{2\rho_2} - \frac{\delta_{3y3}\epsilon_{3y1} - \delta_{0y3}\epsilon_{0y1}}{2\rho_3}$$
$$+ \frac{\delta_{3y1}\epsilon_{3y3} - \delta_{0y1}\epsilon_{0y3}}{2\rho_3}$$
$$A_3 = -\frac{1}{2}\epsilon_{2z1} - \frac{\delta_{3y1} - \delta_{0y1}}{2\rho_3} - \frac{\delta_{2z2}\epsilon_{2z1} - \delta_{0z2}\epsilon_{0z1}}{2\rho_2}$$
$$+ \frac{\delta_{2z1}\epsilon_{2z2} - \delta_{0z1}\epsilon_{0z2}}{2\rho_2} + \frac{\delta_{3y2}\epsilon_{3y1} - \delta_{0y2}\epsilon_{0y1}}{2\rho_3}$$
$$- \frac{\delta_{3y1}\epsilon_{3y2} - \delta_{0y1}\epsilon_{0y2}}{2\rho_3}$$
$$A_4 = -\frac{1}{2} (\epsilon_{2z2} - \epsilon_{3y3}) - \frac{\delta_{2z3} - \delta_{0z3}}{2\rho_2} + \frac{\delta_{3y2} - \delta_{0y2}}{2\rho_3}$$
$$- \frac{\delta_{2z2}\epsilon_{2z2} - \delta_{0z2}\epsilon_{0z2}}{2\rho_2} - \frac{\delta_{2z3}\epsilon_{2z3} - \delta_{0z3}\epsilon_{0z3}}{2\rho_2}$$
$$+ \frac{\delta_{3y2}\epsilon_{3y2} - \delta_{0y2}\epsilon_{0y2}}{2\rho_3} + \frac{\delta_{3y3}\epsilon_{3y3} - \delta_{0y3}\epsilon_{0y3}}{2\rho_3}$$
$$A_5 = \frac{1}{2} \epsilon_{3y3} - \frac{\delta_{2z3} - \delta_{0z3}}{2\rho_2} - \frac{\delta_{2z1}\epsilon_{2z1} - \delta_{0z1}\epsilon_{0z1}}{2\rho_2}$$
$$- \frac{\delta_{2z3}\epsilon_{2z3} - \delta_{0z3}\epsilon_{0z3}}{2\rho_2} + \frac{\delta_{3y1}\epsilon_{3y1} - \delta_{0y1}\epsilon_{0y1}}{2\rho_3}$$
$$+ \frac{\delta_{3y3}\epsilon_{3y3} - \delta_{0y3}\epsilon_{0y3}}{2\rho_3}$$
$$A_6 = -\frac{1}{2} \epsilon_{2z2} + \frac{\delta_{3y2} - \delta_{0y2}}{2\rho_3} - \frac{\delta_{2z1}\epsilon_{2z1} - \delta_{0z1}\epsilon_{0z1}}{2\rho_2}$$
$$- \frac{\delta_{2z2}\epsilon_{2z2} - \delta_{0z2}\epsilon_{0z2}}{2\rho_2} + \frac{\delta_{3y1}\epsilon_{3y1} - \delta_{0y1}\epsilon_{0y1}}{2\rho_3}$$
$$+ \frac{\delta_{3y2}\epsilon_{3y2} - \delta_{0y2}\epsilon_{0y2}}{2\rho_3}$$
$$A_7 = \frac{1}{2} \epsilon_{2z1} - \frac{\delta_{3y1} - \delta_{0y1}}{2\rho_3} + \frac{\delta_{2z2}\epsilon_{2z1} - \delta_{0z2}\epsilon_{0z1}}{2\rho_2}$$
$$+ \frac{\delta_{2z1}\epsilon_{2z2} - \delta_{0z1}\epsilon_{0z2}}{2\rho_2} - \frac{\delta_{3y2}\epsilon_{3y1} - \delta_{0y2}\epsilon_{0y1}}{2\rho_3}$$
$$- \frac{\delta_{3y1}\epsilon_{3y2} - \delta_{0y1}\epsilon_{0y2}}{2\rho_3}$$
$$A_8 = -\frac{1}{2} \epsilon_{3y1} + \frac{\delta_{2z1} - \delta_{0z1}}{2\rho_2} + \frac{\delta_{2z3}\epsilon_{2z1} - \delta_{0z3}\epsilon_{0z1}}{2\rho_2}$$
$$+ \frac{\delta_{2z1}\epsilon_{2z3} - \delta_{0z1}\epsilon_{0z3}}{2\rho_2} - \frac{\delta_{3y3}\epsilon_{3y1} - \delta_{0y3}\epsilon_{0y1}}{2\rho_3}$$
$$- \frac{\delta_{3y1}\epsilon_{3y3} - \delta_{0y1}\epsilon_{0y3}}{2\rho_3}$$
$$A_9 = \frac{1}{2} (\epsilon_{2z3} - \epsilon_{3y2}) + \frac{\delta_{2z2} - \delta_{0z2}}{2\rho_2} - \frac{\delta_{3y3} - \delta_{0y3}}{2\rho_3}$$
$$+ \frac{\delta_{2z3}\epsilon_{2z2} - \delta_{0z3}\epsilon_{0z2}}{2\rho_2} + \frac{\delta_{2z2}\epsilon_{2z3} - \delta_{0z2}\epsilon_{0z3}}{2\rho_2}$$
$$- \frac{\delta_{3y3}\epsilon_{3y2} - \delta_{0y3}\epsilon_{0y2}}{2\rho_3} - \frac{\delta_{3y2}\epsilon_{3y3} - \delta_{0y2}\epsilon_{0y3}}{2\rho_3}$$
$$A_{10} = \frac{\epsilon_{2z1} - \epsilon_{0z1}}{2\rho_2} - \frac{\epsilon_{3y1} - \epsilon_{0y1}}{2\rho_3}$$
$$A_{11} = \frac{\epsilon_{2z2} - \epsilon_{0z2}}{2\rho_2} - \frac{\epsilon_{3y2} - \epsilon_{0y2}}{2\rho_3}$$
$$A_{12} = \frac{\epsilon_{2z3} - \epsilon_{0z3}}{2\rho_2} - \frac{\epsilon_{3y3} - \epsilon_{0y3}}{2\rho_3}$$
$$B_0 = \frac{\epsilon_{3x0} - \epsilon_{0x0}}{2\rho_3} - \frac{\epsilon_{1z0} - \epsilon_{0z0}}{2\rho_1}$$
$$B_1 = \frac{1}{2} \epsilon_{3x2} - \frac{\delta_{1z2} - \delta_{0z2}}{2\rho_1} - \frac{\delta_{3x3}\epsilon_{3x2} - \delta_{0x3}\epsilon_{0x2}}{2\rho_3}$$
$$+ \frac{\delta_{3x2}\epsilon_{3x2} - \delta_{0x2}\epsilon_{0x2}}{2\rho_3} + \frac{\delta_{1z3}\epsilon_{1z2} - \delta_{0z3}\epsilon_{0z2}}{2\rho_1}$$
$$- \frac{\delta_{1z2}\epsilon_{1z3} - \delta_{0z2}\epsilon_{0z3}}{2\rho_1}$$
$$B_2 = \frac{1}{2} (\epsilon_{3x1} + \epsilon_{1z3}) + \frac{\delta_{3x3} - \delta_{0x3}}{2\rho_3} + \frac{\delta_{1z1} - \delta_{0z1}}{2\rho_1}$$
$$+ \frac{\delta_{3x3}\epsilon_{3x1} - \delta_{0x3}\epsilon_{0x1}}{2\rho_3} - \frac{\delta_{3x1}\epsilon_{3x3} - \delta_{0x1}\epsilon_{0x3}}{2\rho_3}$$
$$- \frac{\delta_{1z3}\epsilon_{1z1} - \delta_{0z3}\epsilon_{0z1}}{2\rho_1} + \frac{\delta_{1z1}\epsilon_{1z3} - \delta_{0z1}\epsilon_{0z3}}{2\rho_1}$$
$$B_3 = -\frac{1}{2} \epsilon_{1z2} - \frac{\delta_{3x2} - \delta_{0x2}}{2\rho_3} - \frac{\delta_{3x2}\epsilon_{3x1} - \delta_{0x2}\epsilon_{0x1}}{2\rho_3}$$
$$+ \frac{\delta_{3x1}\epsilon_{3x2} - \delta_{0x1}\epsilon_{0x2}}{2\rho_3} + \frac{\delta_{1z2}\epsilon_{1z1} - \delta_{0z2}\epsilon_{0z1}}{2\rho_1}$$
$$- \frac{\delta_{1z1}\epsilon_{1z2} - \delta_{0z1}\epsilon_{0z2}}{2\rho_1}$$
$$B_4 = -\frac{1}{2} \epsilon_{3x3} + \frac{\delta_{1z3} - \delta_{0z3}}{2\rho_1} - \frac{\delta_{3x2}\epsilon_{3x2} - \delta_{0x2}\epsilon_{0x2}}{2\rho_3}$$
$$- \frac{\delta_{3x3}\epsilon_{3x3} - \delta_{0x3}\epsilon_{0x3}}{2\rho_3} + \frac{\delta_{1z2}\epsilon_{1z2} - \delta_{0z2}\epsilon_{0z2}}{2\rho_1}$$
$$+ \frac{\delta_{1z3}\epsilon_{1z3} - \delta_{0z3}\epsilon_{0z3}}{2\rho_1}$$
$$B_5 = -\frac{1}{2} (\epsilon_{3x3} - \epsilon_{1z1}) - \frac{\delta_{3x1} - \delta_{0x1}}{2\rho_3} + \frac{\delta_{1z3} - \delta_{0z3}}{2\rho_1}$$
$$- \frac{\delta_{3x1}\epsilon_{3x1} - \delta_{0x1}\epsilon_{0x1}}{2\rho_3} - \frac{\delta_{3x3}\epsilon_{3x3} - \delta_{0x3}\epsilon_{0x3}}{2\rho_3}$$
$$+ \frac{\delta_{1z1}\epsilon_{1z1} - \delta_{0z1}\epsilon_{0z1}}{2\rho_1} + \frac{\delta_{1z3}\epsilon_{1z3} - \delta_{0z3}\epsilon_{0z3}}{2\rho_1}$$
$$B_6 = \frac{1}{2} \epsilon_{1z1} - \frac{\delta_{3x1} - \delta_{0x1}}{2\rho_3} - \frac{\delta_{3x1}\epsilon_{3x1} - \delta_{0x1}\epsilon_{0x1}}{2\rho_3}$$
$$- \frac{\delta_{3x2}\epsilon_{3x2} - \delta_{0x2}\epsilon_{0x2}}{2\rho_3} + \frac{\delta_{1z1}\epsilon_{1z1} - \delta_{0z1}\epsilon_{0z1}}{2\rho_1}$$
$$- \frac{\delta_{1z2}\epsilon_{1z2} - \delta_{0z2}\epsilon_{0z2}}{2\rho_1}$$
$$B_7 = -\frac{1}{2} \epsilon_{1z2} + \frac{\delta_{3x2} - \delta_{0x2}}{2\rho_3} + \frac{\delta_{3x2}\epsilon_{3x1} - \delta_{0x2}\epsilon_{0x1}}{2\rho_3}$$
$$+ \frac{\delta_{3x1}\epsilon_{3x2} - \delta_{0x1}\epsilon_{0x2}}{2\rho_3} - \frac{\delta_{1z2}\epsilon_{1z1} - \delta_{0z2}\epsilon_{0z1}}{2\rho_1}$$
$$- \frac{\delta_{1z1}\epsilon_{1z2} - \delta_{0z1}\epsilon_{0z2}}{2\rho_1}$$
$$B_8 = \frac{1}{2} (\epsilon_{3x1} - \epsilon_{1z3}) + \frac{\delta_{3x3} - \delta_{0x3}}{2\rho_3} - \frac{\delta_{1z1} - \delta_{0z1}}{2\rho_1}$$
$$+ \frac{\delta_{3x3}\epsilon_{3x1} - \delta_{0x3}\epsilon_{0x1}}{2\rho_3} + \frac{\delta_{3x1}\epsilon_{3x3} - \delta_{0x1}\epsilon_{0x3}}{2\rho_3}$$
$$- \frac{\delta_{1z3}\epsilon_{1z1} - \delta_{0z3}\epsilon_{0z1}}{2\rho_1} - \frac{\delta_{1z1}\epsilon_{1z3} - \delta_{0z1}\epsilon_{0z3}}{2\rho_1}$$
$$B_9 = \frac{1}{2} \epsilon_{3x2} - \frac{\delta_{1z2} - \delta_{0z2}}{2\rho_1} + \frac{\delta_{3x3}\epsilon_{3x2} - \delta_{0x3}\epsilon_{0x2}}{2\rho_3}$$
$$+ \frac{\delta_{3x2}\epsilon_{3x3} - \delta_{0x2}\epsilon_{0x3}}{2\rho_3} - \frac{\delta_{1z3}\epsilon_{1z2} - \delta_{0z3}\epsilon_{0z2}}{2\rho_1}$$
$$- \frac{\delta_{1z2}\epsilon_{1z3} - \delta_{0z2}\epsilon_{0z3}}{2\rho_1}$$
$$B_{10} = \frac{\epsilon_{3x1} - \epsilon_{0x1}}{2\rho_3} - \frac{\epsilon_{1z1} - \epsilon_{0z1}}{2\rho_1}$$
$$B_{11} = \frac{\epsilon_{3x2} - \epsilon_{0x2}}{2\rho_3} - \frac{\epsilon_{1z2} - \epsilon_{0z2}}{2\rho_1}$$
$$B_{12} = \frac{\epsilon_{3x3} - \epsilon_{0x3}}{2\rho_3} - \frac{\epsilon_{1z3} - \epsilon_{0z3}}{2\rho_1}$$
$$C_0 = \frac{\epsilon_{1y0} - \epsilon_{0y0}}{2\rho_1} - \frac{\epsilon_{2x0} - \epsilon_{0x0}}{2\rho_2}$$
$$C_1 = -\frac{1}{2} \epsilon_{2x3} - \frac{\delta_{1y3} - \delta_{0y3}}{2\rho_1} - \frac{\delta_{1y3}\epsilon_{1y2} - \delta_{0y3}\epsilon_{0y2}}{2\rho_1}$$
$$+ \frac{\delta_{1y2}\epsilon_{1y3} - \delta_{0y2}\epsilon_{0y3}}{2\rho_1} + \frac{\delta_{2x3}\epsilon_{2x2} - \delta_{0x3}\epsilon_{0x2}}{2\rho_2}$$
$$- \frac{\delta_{2x2}\epsilon_{2x3} - \delta_{0x2}\epsilon_{0x3}}{2\rho_2}$$
$$C_2 = -\frac{1}{2} \epsilon_{1y3} - \frac{\delta_{2x3} - \delta_{0x3}}{2\rho_3} + \frac{\delta_{1y3}\epsilon_{1y1} - \delta_{0y3}\epsilon_{0y1}}{2\rho_1}$$
$$- \frac{\delta_{1y1}\epsilon_{1y3} - \delta_{0y1}\epsilon_{0y3}}{2\rho_1} - \frac{\delta_{2x3}\epsilon_{2x1} - \delta_{0x3}\epsilon_{0x1}}{2\rho_2}$$
$$+ \frac{\delta_{2x1}\epsilon_{2x3} - \delta_{0x1}\epsilon_{0x3}}{2\rho_2}$$
$$C_3 = \frac{1}{2} (\epsilon_{1y2} + \epsilon_{2x1}) + \frac{\delta_{1y1} - \delta_{0y1}}{2\rho_1} + \frac{\delta_{2x2} - \delta_{0x2}}{2\rho_2}$$
$$- \frac{\delta_{1y2}\epsilon_{1y1} - \delta_{0y2}\epsilon_{0y1}}{2\rho_1} + \frac{\delta_{1y1}\epsilon_{1y2} - \delta_{0y1}\epsilon_{0y2}}{2\rho_1}$$
$$+ \frac{\delta_{2x2}\epsilon_{2x1} - \delta_{0x2}\epsilon_{0x1}}{2\rho_2} - \frac{\delta_{2x1}\epsilon_{2x2} - \delta_{0x1}\epsilon_{0x2}}{2\rho_2}$$
$$C_4 = \frac{1}{2} \epsilon_{2x2} - \frac{\delta_{1y2} - \delta_{0y2}}{2\rho_1} - \frac{\delta_{1y2}\epsilon_{1y2} - \delta_{0y2}\epsilon_{0y2}}{2\rho_1}$$
$$- \frac{\delta_{1y3}\epsilon_{1y3} - \delta_{0y3}\epsilon_{0y3}}{2\rho_1} + \frac{\delta_{2x2}\epsilon_{2x2} - \delta_{0x2}\epsilon_{0x2}}{2\rho_2}$$
$$+ \frac{\delta_{2x3}\epsilon_{2x3} - \delta_{0x3}\epsilon_{0x3}}{2\rho_2}$$
$$C_5 = -\frac{1}{2} \epsilon_{1y1} + \frac{\delta_{2x1} - \delta_{0x1}}{2\rho_2} - \frac{\delta_{1y1}\epsilon_{1y1} - \delta_{0y1}\epsilon_{0y1}}{2\rho_1}$$
$$- \frac{\delta_{1y3}\epsilon_{1y3} - \delta_{0y3}\epsilon_{0y3}}{2\rho_1} + \frac{\delta_{2x1}\epsilon_{2x1} - \delta_{0x1}\epsilon_{0x1}}{2\rho_2}$$
$$+ \frac{\delta_{2x3}\epsilon_{2x3} - \delta_{0x3}\epsilon_{0x3}}{2\rho_2}$$
$$C_6 = -\frac{1}{2} (\epsilon_{1y1} - \epsilon_{2x2}) - \frac{\delta_{1y2} - \delta_{0y2}}{2\rho_1} + \frac{\delta_{2x1} - \delta_{0x1}}{2\rho_2}$$
$$- \frac{\delta_{1y1}\epsilon_{1y1} - \delta_{0y1}\epsilon_{0y1}}{2\rho_1} - \frac{\delta_{1y2}\epsilon_{1y2} - \delta_{0y2}\epsilon_{0y2}}{2\rho_1}$$
$$+ \frac{\delta_{2x1}\epsilon_{2x1} - \delta_{0x1}\epsilon_{0x1}}{2\rho_2} + \frac{\delta_{2x2}\epsilon_{2x2} - \delta_{0x2}\epsilon_{0x2}}{2\rho_2}$$
$$C_7 = \frac{1}{2} (\epsilon_{1y2} - \epsilon_{2x1}) + \frac{\delta_{1y1} - \delta_{0y1}}{2\rho_1} - \frac{\delta_{2y2} - \delta_{0y2}}{2\rho_2}$$
$$+ \frac{\delta_{1y2}\epsilon_{1y1} - \delta_{0y2}\epsilon_{0y1}}{2\rho_1} + \frac{\delta_{1y1}\epsilon_{1y2} - \delta_{0y1}\epsilon_{0y2}}{2\rho_1}$$
$$- \frac{\delta_{2x2}\epsilon_{2x1} - \delta_{0x2}\epsilon_{0x1}}{2\rho_2} - \frac{\delta_{2x1}\epsilon_{2x2} - \delta_{0x1}\epsilon_{0x2}}{2\rho_2}$$
$$C_8 = \frac{1}{2} \epsilon_{1y3} - \frac{\delta_{2x3} - \delta_{0x3}}{2\rho_2} + \frac{\delta_{1y3}\epsilon_{1y1} - \delta_{0y3}\epsilon_{0y1}}{2\rho_1}$$
$$- \frac{\delta_{1y1}\epsilon_{1y3} - \delta_{0y1}\epsilon_{0y3}}{2\rho_1} - \frac{\delta_{2x3}\epsilon_{2x1} - \delta_{0x3}\epsilon_{0x1}}{2\rho_2}$$
$$- \frac{\delta_{2x1}\epsilon_{2x3} - \delta_{0x1}\epsilon_{0x3}}{2\rho_2}$$
$$C_9 = -\frac{1}{2} \epsilon_{2x3} + \frac{\delta_{1y3} - \delta_{0y3}}{2\rho_1} + \frac{\delta_{1y3}\epsilon_{1y2} - \delta_{0y3}\epsilon_{0y2}}{2\rho_1}$$
$$+ \frac{\delta_{1y2}\epsilon_{1y3} - \delta_{0y2}\epsilon_{0y3}}{2\rho_1} - \frac{\delta_{2x3}\epsilon_{2x2} - \delta_{0x3}\epsilon_{0x2}}{2\rho_2}$$
$$- \frac{\delta_{2x2}\epsilon_{2x3} - \delta_{0x2}\epsilon_{0x3}}{2\rho_2}$$
$$C_{10} = \frac{\epsilon_{1y1} - \epsilon_{0y1}}{2\rho_1} - \frac{\epsilon_{2x1} - \epsilon_{0x1}}{2\rho_2}$$
$$C_{11} = \frac{\epsilon_{1y2} - \epsilon_{0y2}}{2\rho_1} - \frac{\epsilon_{2x2} - \epsilon_{0x2}}{2\rho_2}$$
$$C_{12} = \frac{\epsilon_{1y3} - \epsilon_{0y3}}{2\rho_1} - \frac{\epsilon_{2x3} - \epsilon_{0x3}}{2\rho_2}$$"#;

/// Table A3-2 (report lines 2099-2178), verbatim, blank lines dropped.
const TABLE_A3_2: &str = r#"
$$A_0 = \epsilon_{0x0}$$
$$A_1 = -\delta_{0x3}\epsilon_{0x2} + \delta_{0x2}\epsilon_{0x3}$$
$$A_2 = \delta_{0x3} + \delta_{0x3}\epsilon_{0x1} - \delta_{0x1}\epsilon_{0x3}$$
$$A_3 = -\delta_{0x2} - \delta_{0x2}\epsilon_{0x1} + \delta_{0x1}\epsilon_{0x2}$$
$$A_4 = -\delta_{0x2}\epsilon_{0x2} - \delta_{0x3}\epsilon_{0x3}$$
$$A_5 = -\delta_{0x1} - \delta_{0x1}\epsilon_{0x1} - \delta_{0x3}\epsilon_{0x3}$$
$$A_6 = -\delta_{0x1} - \delta_{0x1}\epsilon_{0x1} - \delta_{0x2}\epsilon_{0x2}$$
$$A_7 = \delta_{0x2} + \delta_{0x2}\epsilon_{0x1} + \delta_{0x1}\epsilon_{0x2}$$
$$A_8 = \delta_{0x3} + \delta_{0x3}\epsilon_{0x1} + \delta_{0x1}\epsilon_{0x3}$$
$$A_9 = \delta_{0x3}\epsilon_{0x2} + \delta_{0x2}\epsilon_{0x3}$$
$$A_{10} = \epsilon_{0x1}$$
$$A_{11} = \epsilon_{0x2}$$
$$A_{12} = \epsilon_{0x3}$$
$$B_0 = \epsilon_{0y0}$$
$$B_1 = -\delta_{0y3} - \delta_{0y3}\epsilon_{0y2} + \delta_{0y2}\epsilon_{0y3}$$
$$B_2 = \delta_{0y3}\epsilon_{0y1} - \delta_{0y1}\epsilon_{0y3}$$
$$B_3 = -\delta_{0y2}\epsilon_{0y1} + \delta_{0y1} + \delta_{0y1}\epsilon_{0y2}$$
$$B_4 = -\delta_{0y2} - \delta_{0y2}\epsilon_{0y2} - \delta_{0y3}\epsilon_{0y3}$$
$$B_5 = -\delta_{0y1}\epsilon_{0y1} - \delta_{0y3}\epsilon_{0y3}$$
$$B_6 = -\delta_{0y1}\epsilon_{0y1} - \delta_{0y2} - \delta_{0y2}\epsilon_{0y2}$$
$$B_7 = \delta_{0y2}\epsilon_{0y1} + \delta_{0y1} + \delta_{0y1}\epsilon_{0y2}$$
$$B_8 = \delta_{0y3}\epsilon_{0y1} + \delta_{0y1}\epsilon_{0y3}$$
$$B_9 = \delta_{0y3} + \delta_{0y3}\epsilon_{0y2} + \delta_{0y2}\epsilon_{0y3}$$
$$B_{10} = \epsilon_{0y1}$$
$$B_{11} = \epsilon_{0y2}$$
$$B_{12} = \epsilon_{0y3}$$
$$C_0 = \epsilon_{0z0}$$
$$C_1 = -\delta_{0z3}\epsilon_{0z2} + \delta_{0z2} + \delta_{0z2}\epsilon_{0z3}$$
$$C_2 = \delta_{0z3}\epsilon_{0z1} - \delta_{0z1} - \delta_{0z1}\epsilon_{0z3}$$
$$C_3 = -\delta_{0z2}\epsilon_{0z1} + \delta_{0z1}\epsilon_{0z2}$$
$$C_4 = -\delta_{0z2}\epsilon_{0z2} - \delta_{0z3} - \delta_{0z3}\epsilon_{0z3}$$
$$C_5 = -\delta_{0z1}\epsilon_{0z1} - \delta_{0z3} - \delta_{0z3}\epsilon_{0z3}$$
$$C_6 = -\delta_{0z1}\epsilon_{0z1} - \delta_{0z2}\epsilon_{0z2}$$
$$C_7 = \delta_{0z2}\epsilon_{0z1} + \delta_{0z1}\epsilon_{0z2}$$
$$C_8 = \delta_{0z3}\epsilon_{0z1} + \delta_{0z1} + \delta_{0z1}\epsilon_{0z3}$$
$$C_9 = \delta_{0z3}\epsilon_{0z2} + \delta_{0z2} + \delta_{0z2}\epsilon_{0z3}$$
$$C_{10} = \epsilon_{0z1}$$
$$C_{11} = \epsilon_{0z2}$$
$$C_{12} = \epsilon_{0z3}$$"#;

/// The slips of the printed Table A1-2, as (coefficient, printed text,
/// corrected text); each printed text occurs exactly once in the table.
/// Derivations in docs/ARMS.md. First order (they change Figure 2-2's
/// formulas too, where noted):
///
/// * A2: `(wdot x d)_z = -wdot_y d_x` for the z sensor on the y axis, so the
///   location term is `-(d2z1 - d0z1)/2rho2` (printed `+`; so is Figure 2-2's
///   AA2);
/// * B1: the x sensor on the z axis at `rho_3 u_z` moves by
///   `wdot x r = (.., -wdot_x rho_3, ..)` along y, so its cross-axis term is
///   `-e3x2/2` (printed `+`; so is Figure 2-2's BA1);
/// * C2: `(d2x3 - d0x3)` belongs to the location-2 pair, divided by `2 rho_2`
///   (printed `2 rho_3`: invisible with the report's equal arms);
/// * C7: the x sensor on the y axis is `2x`, so `d2x2 - d0x2` (printed
///   `d2y2 - d0y2`, a sensor the 3-2-2-2 layout does not have).
///
/// Second order (the `delta*epsilon` products, which Figure 2-2 drops):
///
/// * B1: `(d x e)_x = d_y e_z - d_z e_y`, so the x sensors' second product is
///   `d3x2 e3x3 - d0x2 e0x3` (printed `e3x2`, `e0x2`);
/// * B6: the `w_z^2` product of the z sensors is `-(d1 e1 + d2 e2)` and enters
///   over `-2rho1`, so `+(d1z2 e1z2 - d0z2 e0z2)/2rho1` (printed `-`);
/// * C8: the `w_x w_z` product is `e1 d3 + e3 d1`, so
///   `+(d1y1 e1y3 - d0y1 e0y3)/2rho1` (printed `-`).
const A1_2_SLIPS: [(&str, &str, &str); 7] = [
    (
        "AA2",
        r"A_2 = -\frac{1}{2}\epsilon_{3y1} + \frac{\delta_{2z1}",
        r"A_2 = -\frac{1}{2}\epsilon_{3y1} - \frac{\delta_{2z1}",
    ),
    (
        "BA1",
        r"B_1 = \frac{1}{2} \epsilon_{3x2}",
        r"B_1 = -\frac{1}{2} \epsilon_{3x2}",
    ),
    (
        "CA2",
        r"- \frac{\delta_{2x3} - \delta_{0x3}}{2\rho_3}",
        r"- \frac{\delta_{2x3} - \delta_{0x3}}{2\rho_2}",
    ),
    (
        "CA7",
        r"\frac{\delta_{2y2} - \delta_{0y2}}{2\rho_2}",
        r"\frac{\delta_{2x2} - \delta_{0x2}}{2\rho_2}",
    ),
    (
        "BA1",
        r"+ \frac{\delta_{3x2}\epsilon_{3x2} - \delta_{0x2}\epsilon_{0x2}}{2\rho_3}",
        r"+ \frac{\delta_{3x2}\epsilon_{3x3} - \delta_{0x2}\epsilon_{0x3}}{2\rho_3}",
    ),
    (
        "BA6",
        r"$$- \frac{\delta_{1z2}\epsilon_{1z2} - \delta_{0z2}\epsilon_{0z2}}{2\rho_1}$$",
        r"$$+ \frac{\delta_{1z2}\epsilon_{1z2} - \delta_{0z2}\epsilon_{0z2}}{2\rho_1}$$",
    ),
    (
        "CA8",
        concat!(
            r"$$- \frac{\delta_{1y1}\epsilon_{1y3} - \delta_{0y1}\epsilon_{0y3}}{2\rho_1} - ",
            r"\frac{\delta_{2x3}\epsilon_{2x1} - \delta_{0x3}\epsilon_{0x1}}{2\rho_2}$$",
            "\n",
            r"$$- \frac{\delta_{2x1}",
        ),
        concat!(
            r"$$+ \frac{\delta_{1y1}\epsilon_{1y3} - \delta_{0y1}\epsilon_{0y3}}{2\rho_1} - ",
            r"\frac{\delta_{2x3}\epsilon_{2x1} - \delta_{0x3}\epsilon_{0x1}}{2\rho_2}$$",
            "\n",
            r"$$- \frac{\delta_{2x1}",
        ),
    ),
];

/// A value of a printed formula as a polynomial in the error size:
/// `[constant, first order, second order]`. Every error term is first
/// order, so the `delta*epsilon` products of the tables land in `[2]`.
type Poly = [f64; 3];

fn mul(a: Poly, b: Poly) -> Poly {
    assert!(a[2] * b[1] == 0.0 && a[1] * b[2] == 0.0 && a[2] * b[2] == 0.0);
    [
        a[0] * b[0],
        a[0] * b[1] + a[1] * b[0],
        a[0] * b[2] + a[1] * b[1] + a[2] * b[0],
    ]
}

fn add(a: Poly, b: Poly, sign: f64) -> Poly {
    [a[0] + sign * b[0], a[1] + sign * b[1], a[2] + sign * b[2]]
}

/// A tiny evaluator for the report's formula text: sums of signed terms,
/// each a product of `\frac{..}{..}`, `( .. )`, numbers, `\epsilon_{ijk}`,
/// `\delta_{ijk}` and `\rho_i`.
struct Eval<'a> {
    s: &'a [u8],
    pos: usize,
    terms: &'a ErrorTerms,
    /// Symbols naming a sensor the 3-2-2-2 layout does not have (valued 0).
    phantoms: Vec<String>,
}

impl Eval<'_> {
    fn skip_blanks(&mut self) {
        while self.pos < self.s.len() && self.s[self.pos] == b' ' {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip_blanks();
        self.s.get(self.pos).copied()
    }

    fn eat(&mut self, text: &str) -> bool {
        self.skip_blanks();
        let ok = self.s[self.pos..].starts_with(text.as_bytes());
        if ok {
            self.pos += text.len();
        }
        ok
    }

    fn expect(&mut self, text: &str) {
        assert!(self.eat(text), "expected {text:?} at {:?}", self.rest());
    }

    fn rest(&self) -> &str {
        std::str::from_utf8(&self.s[self.pos..]).unwrap()
    }

    fn expr(&mut self) -> Poly {
        let mut sign = if self.eat("-") {
            -1.0
        } else {
            self.eat("+");
            1.0
        };
        let mut v = [0.0; 3];
        loop {
            v = add(v, self.term(), sign);
            sign = match self.peek() {
                Some(b'+') => 1.0,
                Some(b'-') => -1.0,
                _ => return v,
            };
            self.pos += 1;
        }
    }

    fn term(&mut self) -> Poly {
        let mut v = self.factor();
        while matches!(self.peek(), Some(b'\\' | b'(' | b'0'..=b'9')) {
            v = mul(v, self.factor());
        }
        v
    }

    /// `i`, a direction letter, `k` of a subscript such as `{2z3}`.
    fn indices(&mut self) -> (usize, usize, usize) {
        self.expect("_{");
        let b = &self.s[self.pos..self.pos + 3];
        self.pos += 3;
        self.expect("}");
        let dir = match b[1] {
            b'x' => 1,
            b'y' => 2,
            b'z' => 3,
            c => panic!("direction {}", c as char),
        };
        ((b[0] - b'0') as usize, dir, (b[2] - b'0') as usize)
    }

    fn symbol(&mut self, kind: &str, (i, j, k): (usize, usize, usize)) -> Poly {
        let Some(s) = Sensor::from_indices(i, j) else {
            self.phantoms
                .push(format!("{kind}{i}{}{k}", ["x", "y", "z"][j - 1]));
            return [0.0; 3];
        };
        let v = if kind == "e" {
            self.terms.rows[s.row()][k]
        } else {
            self.terms.location_error(s, k)
        };
        [0.0, v, 0.0]
    }

    fn factor(&mut self) -> Poly {
        if self.eat(r"\frac{") {
            let n = self.expr();
            self.expect("}{");
            let d = self.expr();
            self.expect("}");
            assert!(d[1] == 0.0 && d[2] == 0.0, "denominators are constants");
            return [n[0] / d[0], n[1] / d[0], n[2] / d[0]];
        }
        if self.eat("(") {
            let v = self.expr();
            self.expect(")");
            return v;
        }
        if self.eat(r"\epsilon") {
            let ix = self.indices();
            return self.symbol("e", ix);
        }
        if self.eat(r"\delta") {
            let ix = self.indices();
            return self.symbol("d", ix);
        }
        if self.eat(r"\rho_") {
            let i = (self.s[self.pos] - b'0') as usize;
            self.pos += 1;
            return [self.terms.arms.of(i), 0.0, 0.0];
        }
        let start = self.pos;
        while self.pos < self.s.len() && self.s[self.pos].is_ascii_digit() {
            self.pos += 1;
        }
        assert!(self.pos > start, "unexpected {:?}", self.rest());
        [self.rest_from(start).parse().unwrap(), 0.0, 0.0]
    }

    fn rest_from(&self, start: usize) -> &str {
        std::str::from_utf8(&self.s[start..self.pos]).unwrap()
    }
}

/// A printed table evaluated for `terms`: per coefficient name (e.g. `AA7`,
/// `CL2`) its value as a polynomial in the error size and the phantom
/// symbols it names. `channels` maps the table's A, B, C to our channels.
fn evaluate(
    table: &str,
    channels: [Channel; 3],
    terms: &ErrorTerms,
) -> Vec<(String, Poly, Vec<String>)> {
    // Join each coefficient's continuation lines onto its first line.
    let mut formulas: Vec<(String, String)> = Vec::new();
    for line in table.lines().filter(|l| !l.is_empty()) {
        let body = line.trim().trim_start_matches("$$").trim_end_matches("$$");
        match body.split_once(" = ") {
            Some((name, rhs)) if !rhs.is_empty() && name.len() <= 6 => {
                let (letter, index) = name.split_once('_').unwrap();
                let index = index.trim_matches(|c| c == '{' || c == '}');
                let c = channels["ABC".find(letter).unwrap()];
                formulas.push((format!("{}{index}", c.prefix()), rhs.to_string()));
            }
            _ => {
                let last = formulas.last_mut().unwrap();
                last.1.push(' ');
                last.1.push_str(body);
            }
        }
    }
    formulas
        .into_iter()
        .map(|(name, text)| {
            let mut e = Eval {
                s: text.as_bytes(),
                pos: 0,
                terms,
                phantoms: Vec::new(),
            };
            let v = e.expr();
            assert_eq!(e.peek(), None, "{name}: trailing {:?}", e.rest());
            (name, v, e.phantoms)
        })
        .collect()
}

/// Table A1-2 with the four slips repaired.
fn corrected_a1_2() -> String {
    let mut t = TABLE_A1_2.to_string();
    for (name, printed, fixed) in A1_2_SLIPS {
        assert_eq!(t.matches(printed).count(), 1, "{name}: {printed}");
        t = t.replace(printed, fixed);
    }
    t
}

const ANGULAR: [Channel; 3] = [Channel::AA, Channel::BA, Channel::CA];
const LINEAR: [Channel; 3] = [Channel::AL, Channel::BL, Channel::CL];

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-13 * (1.0 + a.abs().max(b.abs()))
}

/// Error terms of every kind (bias, scale factor, cross-axis, location) on
/// the given arms, sized like the report's worst matrices.
fn random_terms(rng: &mut Rng, arms: [f64; 3]) -> ErrorTerms {
    rng.error_terms(40.0, 0.05, 0.1, arms)
}

#[test]
fn printed_tables_parse_to_all_78_coefficients() {
    let t = random_terms(&mut Rng(1), UNEQUAL);
    let a = evaluate(TABLE_A1_2, ANGULAR, &t);
    let l = evaluate(TABLE_A3_2, LINEAR, &t);
    let names: Vec<&str> = a.iter().chain(&l).map(|(n, _, _)| n.as_str()).collect();
    let expected: Vec<String> = Channel::ALL
        .iter()
        .flat_map(|c| (0..13).map(move |k| Coefficients::name(*c, k)))
        .collect();
    assert_eq!(names, expected);
}

/// The corrected Table A1-2 and Table A3-2, with each `rho_i` as printed,
/// are the exact model term by term: first-order parts equal
/// [`Model::FirstOrder`]'s angular coefficients, first plus product parts
/// [`Model::Exact`]'s; both with equal and with unequal arms.
#[test]
fn corrected_table_a1_2_and_table_a3_2_are_the_model_with_each_arm_in_place() {
    let fixed = corrected_a1_2();
    let mut rng = Rng(0xA12);
    for arms in [EQUAL, UNEQUAL, [0.4, 3.0, 1.1]] {
        for _ in 0..20 {
            let t = random_terms(&mut rng, arms);
            let exact = Coefficients::from_error_terms(&t, Model::Exact);
            let first = Coefficients::from_error_terms(&t, Model::FirstOrder);
            let table = evaluate(&fixed, ANGULAR, &t)
                .into_iter()
                .chain(evaluate(TABLE_A3_2, LINEAR, &t));
            for (name, v, phantoms) in table {
                assert!(phantoms.is_empty(), "{name}: {phantoms:?}");
                assert_eq!(v[0], 0.0, "{name}");
                let e = exact.by_name(&name).unwrap();
                assert!(
                    close(v[1] + v[2], e),
                    "{name} {arms:?}: table {} exact {e}",
                    v[1] + v[2]
                );
                let f = first.by_name(&name).unwrap();
                // Figure 2-2 keeps the products only in the linear channels.
                let want = if name.as_bytes()[1] == b'A' {
                    v[1]
                } else {
                    v[1] + v[2]
                };
                assert!(
                    close(want, f),
                    "{name} {arms:?}: table {want} first-order {f}"
                );
            }
        }
    }
}

/// The printed Table A1-2 disagrees with the model exactly at A2, B1, B6, C7
/// and C8 whatever the arms, and at C2 too once the arms differ; C7 names
/// the sensor `2y`, which the layout does not have.
#[test]
fn printed_table_a1_2_slips_are_a2_b1_b6_c2_c7_c8() {
    let mut rng = Rng(0x5115);
    for (arms, slips) in [
        (EQUAL, &["AA2", "BA1", "BA6", "CA7", "CA8"][..]),
        (UNEQUAL, &["AA2", "BA1", "BA6", "CA2", "CA7", "CA8"][..]),
    ] {
        let t = random_terms(&mut rng, arms);
        let exact = Coefficients::from_error_terms(&t, Model::Exact);
        let mut differ = Vec::new();
        for (name, v, phantoms) in evaluate(TABLE_A1_2, ANGULAR, &t) {
            if !close(v[1] + v[2], exact.by_name(&name).unwrap()) {
                differ.push(name.clone());
            }
            let want: &[&str] = if name == "CA7" { &["d2y2"] } else { &[] };
            assert_eq!(phantoms, want, "{name}");
        }
        assert_eq!(differ, slips, "arms {arms:?}");
    }
    // Table A3-2 has no slip (and no arm: only the origin sensors).
    let t = random_terms(&mut rng, UNEQUAL);
    let exact = Coefficients::from_error_terms(&t, Model::Exact);
    for (name, v, _) in evaluate(TABLE_A3_2, LINEAR, &t) {
        assert!(close(v[1] + v[2], exact.by_name(&name).unwrap()), "{name}");
    }
}

/// Probes the simulated package (independent kinematics of `common`, nine
/// sensors combined by A1-17..A1-19) one input at a time and returns the 78
/// coefficients it shows: the bias at rest, then each angular and linear
/// acceleration alone, each `w_a^2` alone and each `w_a w_b` from
/// `(w_a + w_b)^2` less the two squares. Probe sizes keep every difference
/// well above rounding.
fn kinematic_coefficients(t: &ErrorTerms) -> Coefficients {
    const WDOT: f64 = 1e3;
    const A0: f64 = 1e3;
    const W: f64 = 30.0;
    let nine = Nine::new(t.arms).unwrap();
    let p = |a0: Vec3, wdot: Vec3, w: Vec3| nine.combine(&sensor_outputs(t, a0, wdot, w));
    let z = Vec3::zeros();
    let unit = |k: usize| Vec3::from_fn(|i, _| if i == k { 1.0 } else { 0.0 });
    let bias = p(z, z, z);
    let mut c = Coefficients::zero();
    let sq: [Vec6; 3] = std::array::from_fn(|a| (p(z, z, unit(a) * W) - bias) / (W * W));
    for ch in 0..6 {
        c.rows[ch][0] = bias[ch];
        for (k, square) in sq.iter().enumerate() {
            let nominal = |on: usize| if ch == on { 1.0 } else { 0.0 };
            c.rows[ch][1 + k] = (p(z, unit(k) * WDOT, z) - bias)[ch] / WDOT - nominal(k);
            c.rows[ch][10 + k] = (p(unit(k) * A0, z, z) - bias)[ch] / A0 - nominal(3 + k);
            c.rows[ch][4 + k] = square[ch];
        }
        for (slot, (a, b)) in [(7, (0, 1)), (8, (0, 2)), (9, (1, 2))] {
            let both = (p(z, z, (unit(a) + unit(b)) * W) - bias)[ch] / (W * W);
            c.rows[ch][slot] = both - sq[a][ch] - sq[b][ch];
        }
    }
    c
}

fn assert_coefficients_close(got: &Coefficients, want: &Coefficients, tol: f64, what: &str) {
    for c in Channel::ALL {
        for k in 0..13 {
            let (g, w) = (got.get(c, k), want.get(c, k));
            assert!(
                (g - w).abs() <= tol * (1.0 + w.abs()),
                "{what}: {} = {g}, kinematics {w}",
                Coefficients::name(c, k)
            );
        }
    }
}

/// With unequal arms every one of the 78 exact coefficients is what the
/// simulated rigid body shows.
#[test]
fn every_exact_coefficient_with_unequal_arms_equals_kinematics() {
    let mut rng = Rng(0xBEEF);
    for arms in [UNEQUAL, [0.4, 3.0, 1.1], [2.5, 0.9, 1.6]] {
        for _ in 0..10 {
            let t = random_terms(&mut rng, arms);
            let model = Coefficients::from_error_terms(&t, Model::Exact);
            assert_coefficients_close(&model, &kinematic_coefficients(&t), 1e-11, "exact");
        }
    }
}

/// The first-order model with unequal arms is the first-order part of the
/// kinematics in the angular channels (Richardson: `K(l) = l K1 + l^2 K2`
/// exactly, so `l K1 = (4 K(l) - K(2l))/2`) and all of it in the linear ones.
#[test]
fn every_first_order_coefficient_with_unequal_arms_is_the_first_order_kinematics() {
    let mut rng = Rng(0xF157);
    for arms in [UNEQUAL, [0.4, 3.0, 1.1]] {
        let base = random_terms(&mut rng, arms);
        let scaled = |l: f64| {
            let mut t = base.clone();
            t.rows.iter_mut().flatten().for_each(|v| *v *= l);
            t
        };
        let (k1, k2) = (
            kinematic_coefficients(&scaled(1.0)),
            kinematic_coefficients(&scaled(2.0)),
        );
        let mut want = k1;
        for ch in 0..3 {
            for k in 0..13 {
                want.rows[ch][k] = (4.0 * k1.rows[ch][k] - k2.rows[ch][k]) / 2.0;
            }
        }
        let model = Coefficients::from_error_terms(&scaled(1.0), Model::FirstOrder);
        assert_coefficients_close(&model, &want, 1e-10, "first-order");
    }
}

/// Changing one arm moves exactly the coefficients of that location's pairs:
/// a bias on the z sensor on the y axis enters AA0 over `2 rho_2` only.
#[test]
fn each_arm_scales_only_its_own_pairs() {
    let t = ErrorTerms::perfect(1.0).with_e(2, 3, 0, 10.0);
    for arms in [UNEQUAL, [0.4, 3.0, 1.1]] {
        let mut t = t.clone();
        t.arms = Arms(arms);
        let k = Coefficients::from_error_terms(&t, Model::Exact);
        assert_eq!(k.by_name("AA0"), Some(10.0 / (2.0 * arms[1])));
        let nonzero = Channel::ALL
            .iter()
            .flat_map(|c| (0..13).map(move |i| (*c, i)))
            .filter(|(c, i)| k.get(*c, *i) != 0.0)
            .count();
        assert_eq!(nonzero, 1);
    }
    // Every sensor's bias: over twice its own location's arm, with the sign
    // of its pair in A1-17..A1-19 (the origin sensors feed two channels).
    let arms = UNEQUAL;
    for s in Sensor::ALL.into_iter().filter(|s| s.location() > 0) {
        let mut t = ErrorTerms::perfect(1.0);
        t.arms = Arms(arms);
        t.rows[s.row()][0] = 1.0;
        let k = Coefficients::from_error_terms(&t, Model::Exact);
        let total: f64 = (0..3).map(|c| k.rows[c][0].abs()).sum();
        assert_eq!(total, 1.0 / (2.0 * arms[s.location() - 1]), "{}", s.label());
    }
}

/// The arms are bit-for-bit the only thing the header form changes: equal
/// arms given as one R or as three give identical coefficients in every
/// model (the file-level check, through creatmat and napfld, is in the
/// workspace's tests/nap9.rs).
#[test]
fn one_arm_or_three_equal_arms_give_identical_coefficients() {
    let mut rng = Rng(99);
    for r in [1.5, 0.7, 2.0 / 3.0] {
        let mut t = random_terms(&mut rng, [1.0; 3]);
        t.arms = Arms::equal(r);
        let three = ErrorTerms {
            arms: Arms([r, r, r]),
            ..t.clone()
        };
        for m in [Model::Exact, Model::FirstOrder, Model::Report] {
            let (a, b) = (
                Coefficients::from_error_terms(&t, m),
                Coefficients::from_error_terms(&three, m),
            );
            for (x, y) in a.rows.iter().flatten().zip(b.rows.iter().flatten()) {
                assert_eq!(x.to_bits(), y.to_bits());
            }
        }
    }
}
