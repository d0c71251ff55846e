//! Physical constants and numerical tolerances, named and documented in one
//! place so that no bare literal hides in the math.

/// Standard gravity in in/s^2: the report's GC (NAPLABG, NAPFLDEUL, EXPERFILE).
pub const G: f64 = 386.089;

/// Largest condition number (1-norm estimate via the explicit inverse) of
/// [A+I] that we accept. Beyond it the field correction would amplify the
/// measurement noise by more than 1e12 and the result means nothing.
pub const MAX_CONDITION: f64 = 1e12;

/// Fraction of a time step within which a requested end time counts as
/// landing on a step (DESIGN: "an end within dt/1000 of a step counts").
/// NAPFLDEUL used the same DTIME/1000 slack (its ETIME).
pub const END_SLACK: f64 = 1e-3;

/// Relative slack, in sample intervals, allowed when a requested time lies
/// just outside the sampled record (rounding of t = start + n*dt).
pub const RECORD_SLACK: f64 = 1e-6;

/// Millimetres per inch (exact, by the 1959 definition of the inch).
pub const MM_PER_IN: f64 = 25.4;
