//! Sensor layouts as data: where the sensors of a package sit, what each
//! measures, and how their readings combine into the package's six signals
//! (angular x, y, z, then linear x, y, z).
//!
//! A [`Layout`] is the shape of a package: its sensors, each with a label,
//! a sensitive axis, a kind (accelerometer or angular-rate sensor) and a
//! nominal position, either fixed (a layout file) or a direction times one
//! of the package's moment arms (the report's three arrays). A layout bound
//! to its arms is a [`Package`]: the positions, the linear combination of
//! the readings that forms the six signals ([`Combination`]), what those
//! signals hold besides the motion for ideal sensors (the nominal part of
//! the laboratory coefficients, [`Package::nominal`]), and how the layout
//! solves for the motion ([`Class`]).
//!
//! # The report's three arrays (Appendix A, Figure A-1)
//!
//! * **3-2-2-2** ([`Layout::nap_3222`]; Appendix A1, A1-9..A1-12): three
//!   sensors at the origin (x, y, z), two on the x axis at `rho_1` (y, z),
//!   two on the y axis at `rho_2` (x, z), two on the z axis at `rho_3`
//!   (x, y). Labels `01 02 03 12 13 21 23 31 32` (location digit, then
//!   direction digit), channels `a0x a0y a0z a1y a1z a2x a2z a3x a3y`. Its
//!   combination A1-17..A1-19 (each arm dividing its own pair) and
//!   Appendix A3 (the origin sensors) cancels every angular-velocity
//!   product: [`Class::Algebraic`].
//! * **3-3-3** ([`Layout::coplanar_333`]; Appendix A2, Figure A2-1): three
//!   triaxial clusters on a circle of radius `r` in the x-y plane. A2-1..A2-9
//!   place them (read against A-1..A-3, i.e. A1-13): cluster 1 at
//!   `r (sqrt3/2, -1/2, 0)`, cluster 2 at `r (0, 1, 0)`, cluster 3 at
//!   `r (-sqrt3/2, -1/2, 0)`. Labels `11 12 13 21 22 23 31 32 33` (cluster,
//!   direction). The combination is the equal-weight least-squares fit of
//!   A2-10..A2-12 and Appendix A4 (the clusters' mean):
//!
//!   ```text
//!   Q_x = (2 A_z2 - A_z1 - A_z3) / (3 r)                  = wdot_x + wy wz
//!   Q_y = (A_z3 - A_z1) / (sqrt3 r)                       = wdot_y - wx wz
//!   Q_z = (A_x1 + A_x3 - 2 A_x2)/(6 r) + (A_y1 - A_y3)/(2 sqrt3 r) = wdot_z
//!   R   = (A_1 + A_2 + A_3) / 3
//!   ```
//!
//!   (A2-12 prints the divisor `r`, which gives `3 (wdot_x + wy wz)`; the
//!   products' signs are A1-13's, opposite to A2-11, A2-12 and A-23, A-24;
//!   docs/DEVIATIONS.md.) The x and y signals keep a product of the angular
//!   velocity: [`Class::Integrated`].
//! * **3-2-1** ([`Layout::six_321`]; Appendix A, Figure A-1a, the
//!   six-accelerometer array): a triaxial cluster at the origin, y and z
//!   sensors on the x axis at `rho_1`, a z sensor on the y axis at `rho_2`.
//!   Labels `01 02 03 12 13 23`. These are the places A-77..A-79 need:
//!
//!   ```text
//!   Q_x =  (A_23 - A_03) / rho_2  = wdot_x + wy wz
//!   Q_y = -(A_13 - A_03) / rho_1  = wdot_y - wx wz
//!   Q_z =  (A_12 - A_02) / rho_1  = wdot_z + wx wy
//!   R   =  the origin cluster
//!   ```
//!
//!   Every angular signal keeps a product: [`Class::Integrated`].
//!
//! # Any array ([`Layout::from_sensors`])
//!
//! For a layout given as data, each accelerometer `s` with axis `u_s` at
//! `p_s` reads `h_s . x` with `h_s` = [`kinematics::reading_regressors`]
//! and `x` the twelve unknowns `wdot`, the six products of `w`, `R`. The
//! design matrix `H` (one row per accelerometer) decides the class:
//!
//! * every one of `wdot, R` is estimable (`e_k` in the row space of `H`):
//!   [`Class::Algebraic`], combination `S pinv(H)` (`S` picks `wdot, R`);
//!   like 3-2-2-2 or a twelve-accelerometer array;
//! * otherwise, the columns of `wdot` and `R` alone have rank 6:
//!   [`Class::Integrated`], combination `pinv(H_6)`, whose signals hold
//!   `(pinv(H_6) H_p) p(w)` besides the motion, so `w` must be integrated
//!   from `omega0` (3-3-3 and 3-2-1 are of this kind: their built-in
//!   combinations equal these least-squares ones, which the tests check);
//! * otherwise the layout is refused, with the rank that is missing.
//!
//! Angular-rate sensors (kind `rate`) read `u_s . w` directly. With rate
//! axes spanning all three directions the angular velocity is measured,
//! not integrated: [`Class::Measured`] when the accelerometers determine
//! `wdot` and `R` given `w` (the products come from the measured `w`), or
//! [`Class::Differentiated`] when they determine only `R` given `wdot` (a
//! triaxial accelerometer with three rate sensors: `wdot` is the derivative
//! of the measured `w`).
//!
//! Units: inches, in/s^2, rad/s^2, rad/s, as everywhere in the crate.

use crate::dual::Real;
use crate::kinematics::{reading_regressors, regressors_of, LINEAR, PER_CHANNEL, PRODUCTS};
use crate::{Vec3, Vec6};
use nalgebra::DMatrix;
use thiserror::Error;

/// Relative size (of the largest singular value) below which a singular
/// value of a layout's design matrix counts as zero when its rank is
/// decided. The design's entries are positions and unit vectors (order 1
/// to 10 in inches); rounding leaves singular values near 1e-16 of the
/// largest, a real but poor layout leaves them far above 1e-9.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// Largest condition number of the least-squares solve accepted for a
/// layout: beyond it the combination amplifies a sensor's noise by more
/// than 1e8 and the layout is refused as degenerate.
pub const MAX_LAYOUT_CONDITION: f64 = 1e8;

/// Tolerance on the length of a sensor's axis given as a vector.
pub const AXIS_TOLERANCE: f64 = 1e-6;

/// Moment arms (inches) of locations 1, 2 and 3 (rho_1, rho_2, rho_3 of
/// Appendix A1). The report's files carry one R for all three.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arms(pub [f64; 3]);

impl Arms {
    /// Three equal arms (the 4-value header form `STIME, DTIME, FTIME, R`).
    pub const fn equal(r: f64) -> Arms {
        Arms([r, r, r])
    }

    /// Arm of location `i` (1, 2 or 3); location 0 has none.
    pub fn of(&self, i: usize) -> f64 {
        self.0[i - 1]
    }

    /// True when the three arms are equal (the report's case).
    pub fn is_equal(&self) -> bool {
        self.0[0] == self.0[1] && self.0[1] == self.0[2]
    }
}

/// What a sensor measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorKind {
    /// A linear accelerometer: the component of the acceleration at its
    /// position along its axis (in/s^2).
    Accelerometer,
    /// An angular-rate sensor: the component of the angular velocity along
    /// its axis (rad/s); its position does not matter.
    Rate,
}

impl SensorKind {
    /// The layout file's word for it.
    pub const fn word(self) -> &'static str {
        match self {
            SensorKind::Accelerometer => "accelerometer",
            SensorKind::Rate => "rate",
        }
    }
}

/// One sensor of a layout.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSpec {
    /// The layout's label (`"23"`, `"a1"`): the row of an error file, the
    /// key of a description's `[channels]`.
    pub label: String,
    /// The channel name the tools use for it (`a2z` for the 3-2-2-2's
    /// `23`; the label itself for other layouts).
    pub channel: String,
    /// What it measures.
    pub kind: SensorKind,
    /// Its sensitive axis, a unit vector in package axes.
    pub axis: Vec3,
    /// Its nominal position: this vector (inches) if `arm` is `None`, or
    /// this direction times the package's arm `arm` (1, 2 or 3).
    pub offset: Vec3,
    /// The moment arm its position scales with, if any.
    pub arm: Option<usize>,
}

impl SensorSpec {
    /// The nominal position on a package with `arms` (inches).
    pub fn position(&self, arms: &Arms) -> Vec3 {
        match self.arm {
            Some(i) => self.offset * arms.of(i),
            None => self.offset,
        }
    }

    /// The index (1, 2, 3) of the axis the sensor measures along, if it is
    /// a coordinate axis (positive).
    pub fn direction(&self) -> Option<usize> {
        (0..3)
            .find(|&k| self.axis[k] == 1.0 && self.axis.iter().filter(|c| **c == 0.0).count() == 2)
            .map(|k| k + 1)
    }
}

/// Which of the report's arrays a layout is, if any.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Builtin {
    /// The 3-2-2-2 array (Appendix A1).
    Nap3222,
    /// The coplanar 3-3-3 array (Appendix A2).
    Coplanar333,
    /// The six-accelerometer 3-2-1 array (Figure A-1a).
    Six321,
}

impl Builtin {
    /// The three, in the order the docs list them.
    pub const ALL: [Builtin; 3] = [Builtin::Nap3222, Builtin::Coplanar333, Builtin::Six321];

    /// The layout's name (`--layout NAME`).
    pub const fn name(self) -> &'static str {
        match self {
            Builtin::Nap3222 => "3-2-2-2",
            Builtin::Coplanar333 => "3-3-3",
            Builtin::Six321 => "3-2-1",
        }
    }

    /// The numbers of arms an error file's first line may give after
    /// STIME, DTIME, FTIME (one value means all arms equal).
    pub const fn arm_counts(self) -> &'static [usize] {
        match self {
            Builtin::Nap3222 => &[1, 3],
            Builtin::Coplanar333 => &[1],
            Builtin::Six321 => &[1, 2],
        }
    }
}

/// Why a layout cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LayoutError {
    /// No sensor.
    #[error("the layout has no sensor")]
    Empty,
    /// Two sensors share a label.
    #[error("two sensors are labelled `{0}`")]
    DuplicateLabel(String),
    /// A label is empty or holds a blank, a control character, `=` or `:`.
    #[error("the label `{0}` is not usable: a label is 1 to 32 characters, no blank, control character, `=` or `:`")]
    BadLabel(String),
    /// An axis is zero or not a unit vector.
    #[error("sensor `{label}`: the axis {axis} is not a unit vector (length {length}; within {AXIS_TOLERANCE})")]
    BadAxis {
        /// The sensor.
        label: String,
        /// The axis as given.
        axis: String,
        /// Its length.
        length: f64,
    },
    /// A position or axis component is not finite.
    #[error("sensor `{0}`: a position or axis component is not a finite number")]
    NonFinite(String),
    /// Two sensors of one kind measure the same thing.
    #[error("sensors `{0}` and `{1}` measure the same thing: same kind, position and axis")]
    Same(String, String),
    /// Fewer accelerometers than the unknowns they must determine.
    #[error("the layout has {found} accelerometers; it needs at least {needed} ({why})")]
    TooFew {
        /// Accelerometers in the layout.
        found: usize,
        /// How many its class needs.
        needed: usize,
        /// What they are needed for.
        why: &'static str,
    },
    /// The accelerometers cannot determine the motion.
    #[error("the layout cannot determine {what}: its design matrix has rank {rank} where {needed} is needed ({hint})")]
    Unsolvable {
        /// What is missing.
        what: &'static str,
        /// The rank found.
        rank: usize,
        /// The rank needed.
        needed: usize,
        /// What would mend it.
        hint: &'static str,
    },
    /// The rate sensors do not span three directions.
    #[error("the rate sensors' axes span {rank} direction(s); angular velocity needs 3 (or no rate sensor at all)")]
    Rates {
        /// The rank of the rate axes.
        rank: usize,
    },
    /// The solve is too badly conditioned.
    #[error("the layout is nearly degenerate: its least-squares solve has condition number {condition:.3e} (more than {MAX_LAYOUT_CONDITION:e})")]
    IllConditioned {
        /// The condition number.
        condition: f64,
    },
    /// A moment arm is not a finite number > 0.
    #[error("the moment arm rho_{location} must be a finite number > 0, found {value}")]
    BadArm {
        /// Location of the arm (1, 2 or 3).
        location: usize,
        /// The value given.
        value: f64,
    },
}

/// How a layout solves for the motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Class {
    /// `wdot` and `R` are linear combinations of the readings: no angular
    /// velocity is needed (3-2-2-2, a twelve-accelerometer array).
    #[default]
    Algebraic,
    /// The angular signals hold products of the angular velocity, which is
    /// integrated from `omega0` (3-3-3, 3-2-1).
    Integrated,
    /// Rate sensors measure `w`; the accelerometers give `wdot` and `R`
    /// with the products taken from the measured `w`.
    Measured,
    /// Rate sensors measure `w`, whose derivative is `wdot`; the
    /// accelerometers give `R` only.
    Differentiated,
}

impl Class {
    /// A phrase for messages and `--help`.
    pub const fn describe(self) -> &'static str {
        match self {
            Class::Algebraic => "algebraic: no angular velocity needed",
            Class::Integrated => "integrated: the angular velocity is integrated from omega0",
            Class::Measured => "measured: the rate sensors give the angular velocity",
            Class::Differentiated => {
                "differentiated: the rate sensors give the angular velocity, its derivative the angular acceleration"
            }
        }
    }
}

/// A sensor layout: its name and sensors (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    name: String,
    shape: Shape,
    sensors: Vec<SensorSpec>,
}

/// A layout is one of the report's arrays or solved from data.
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// One of the report's arrays: its combination is the report's formulas
    /// on the package's arms.
    Builtin(Builtin),
    /// A layout from data, solved once when it is made (its positions do
    /// not depend on arms).
    Data(Box<Solved>),
}

/// What solving a layout from data gives.
#[derive(Debug, Clone, PartialEq, Default)]
struct Solved {
    combination: Combination,
    class: Class,
    condition: f64,
    nominal: [[f64; PER_CHANNEL]; 6],
    rates: Option<DMatrix<f64>>,
}

/// The unit vector along coordinate axis `k` (1, 2, 3).
fn e(k: usize) -> Vec3 {
    let mut v = Vec3::zeros();
    v[k - 1] = 1.0;
    v
}

/// The letter of axis `k` (1, 2, 3).
const AXIS_LETTERS: [&str; 3] = ["x", "y", "z"];

impl Layout {
    /// The 3-2-2-2 array: the nine sensors in the row order of an error
    /// file, `(location, direction)` (Appendix B Figure 2-2; module docs).
    /// This table is the one place the package's nine sensors are written.
    pub const NAP_3222: [(usize, usize); 9] = [
        (0, 1),
        (0, 2),
        (0, 3),
        (1, 2),
        (1, 3),
        (2, 1),
        (2, 3),
        (3, 1),
        (3, 2),
    ];

    /// The 3-2-2-2 layout (module docs).
    pub fn nap_3222() -> Layout {
        let sensors = Self::NAP_3222
            .iter()
            .map(|&(location, direction)| SensorSpec {
                label: format!("{location}{direction}"),
                channel: format!("a{location}{}", AXIS_LETTERS[direction - 1]),
                kind: SensorKind::Accelerometer,
                axis: e(direction),
                offset: if location == 0 {
                    Vec3::zeros()
                } else {
                    e(location)
                },
                arm: (location > 0).then_some(location),
            })
            .collect();
        Layout {
            name: Builtin::Nap3222.name().into(),
            shape: Shape::Builtin(Builtin::Nap3222),
            sensors,
        }
    }

    /// The coplanar 3-3-3 layout (module docs; Figure A2-1).
    pub fn coplanar_333() -> Layout {
        let h = 3f64.sqrt() / 2.0;
        let clusters = [
            Vec3::new(h, -0.5, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(-h, -0.5, 0.0),
        ];
        let mut sensors = Vec::new();
        for (c, at) in clusters.iter().enumerate() {
            for d in 1..=3 {
                let label = format!("{}{d}", c + 1);
                sensors.push(SensorSpec {
                    channel: label.clone(),
                    label,
                    kind: SensorKind::Accelerometer,
                    axis: e(d),
                    offset: *at,
                    arm: Some(1),
                });
            }
        }
        Layout {
            name: Builtin::Coplanar333.name().into(),
            shape: Shape::Builtin(Builtin::Coplanar333),
            sensors,
        }
    }

    /// The six-accelerometer 3-2-1 layout (module docs; Figure A-1a).
    pub fn six_321() -> Layout {
        let sensors = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
            .iter()
            .map(|&(location, direction)| {
                let label = format!("{location}{direction}");
                SensorSpec {
                    channel: label.clone(),
                    label,
                    kind: SensorKind::Accelerometer,
                    axis: e(direction),
                    offset: if location == 0 {
                        Vec3::zeros()
                    } else {
                        e(location)
                    },
                    arm: (location > 0).then_some(location),
                }
            })
            .collect();
        Layout {
            name: Builtin::Six321.name().into(),
            shape: Shape::Builtin(Builtin::Six321),
            sensors,
        }
    }

    /// A built-in layout by its name (`3-2-2-2`, `3-3-3`, `3-2-1`).
    pub fn builtin(name: &str) -> Option<Layout> {
        Builtin::ALL
            .iter()
            .find(|b| b.name() == name)
            .map(|b| Layout::of(*b))
    }

    /// The built-in layout `b`.
    pub fn of(b: Builtin) -> Layout {
        match b {
            Builtin::Nap3222 => Layout::nap_3222(),
            Builtin::Coplanar333 => Layout::coplanar_333(),
            Builtin::Six321 => Layout::six_321(),
        }
    }

    /// A layout given as data (a layout file): its sensors at fixed
    /// positions (inches). Labels must be distinct and usable, axes unit
    /// vectors, no two sensors of a kind alike, and the layout must
    /// determine the motion (module docs): it is classified and solved
    /// here, once.
    pub fn from_sensors(name: &str, sensors: Vec<SensorSpec>) -> Result<Layout, LayoutError> {
        if sensors.is_empty() {
            return Err(LayoutError::Empty);
        }
        for (i, s) in sensors.iter().enumerate() {
            let usable = !s.label.is_empty()
                && s.label.chars().count() <= 32
                && !s
                    .label
                    .chars()
                    .any(|c| c.is_whitespace() || c.is_control() || c == '=' || c == ':');
            if !usable {
                return Err(LayoutError::BadLabel(s.label.clone()));
            }
            if sensors[..i].iter().any(|o| o.label == s.label) {
                return Err(LayoutError::DuplicateLabel(s.label.clone()));
            }
            if !(s.axis.iter().chain(s.offset.iter()).all(|c| c.is_finite())) {
                return Err(LayoutError::NonFinite(s.label.clone()));
            }
            let length = s.axis.norm();
            if (length - 1.0).abs() > AXIS_TOLERANCE {
                return Err(LayoutError::BadAxis {
                    label: s.label.clone(),
                    axis: format!("[{}, {}, {}]", s.axis.x, s.axis.y, s.axis.z),
                    length,
                });
            }
            for o in &sensors[..i] {
                let same_place = s.kind == SensorKind::Rate || o.offset == s.offset;
                if o.kind == s.kind && same_place && (o.axis - s.axis).norm() <= AXIS_TOLERANCE {
                    return Err(LayoutError::Same(o.label.clone(), s.label.clone()));
                }
            }
        }
        let sensors: Vec<SensorSpec> = sensors
            .into_iter()
            .map(|s| SensorSpec {
                axis: s.axis / s.axis.norm(),
                arm: None,
                ..s
            })
            .collect();
        let mut layout = Layout {
            name: name.to_string(),
            shape: Shape::Data(Box::default()),
            sensors,
        };
        let positions: Vec<Vec3> = layout.sensors.iter().map(|s| s.offset).collect();
        let (combination, class, condition) = solve(&layout, &positions)?;
        if condition > MAX_LAYOUT_CONDITION {
            return Err(LayoutError::IllConditioned { condition });
        }
        let nominal = nominal_of(&layout, &positions, &combination, class);
        let rates = rate_solve(&layout)?;
        layout.shape = Shape::Data(Box::new(Solved {
            combination,
            class,
            condition,
            nominal,
            rates,
        }));
        Ok(layout)
    }

    /// The layout's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Which of the report's arrays it is, if any.
    pub fn builtin_kind(&self) -> Option<Builtin> {
        match self.shape {
            Shape::Builtin(b) => Some(b),
            Shape::Data(_) => None,
        }
    }

    /// True for the 3-2-2-2 layout, whose formats are the report's.
    pub fn is_nap_3222(&self) -> bool {
        self.builtin_kind() == Some(Builtin::Nap3222)
    }

    /// The sensors, in the row order of an error file.
    pub fn sensors(&self) -> &[SensorSpec] {
        &self.sensors
    }

    /// The number of sensors.
    pub fn len(&self) -> usize {
        self.sensors.len()
    }

    /// True if the layout has no sensor (never, for a checked layout).
    pub fn is_empty(&self) -> bool {
        self.sensors.is_empty()
    }

    /// The labels in row order.
    pub fn labels(&self) -> Vec<&str> {
        self.sensors.iter().map(|s| s.label.as_str()).collect()
    }

    /// The channel names in row order.
    pub fn channels(&self) -> Vec<&str> {
        self.sensors.iter().map(|s| s.channel.as_str()).collect()
    }

    /// The row of the sensor with this label or channel name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.sensors
            .iter()
            .position(|s| s.label == name || s.channel == name)
    }

    /// The numbers of arms an error file's first line may give: those of
    /// the built-in, or none for a layout whose positions are fixed.
    pub fn arm_counts(&self) -> &'static [usize] {
        match self.builtin_kind() {
            Some(b) => b.arm_counts(),
            None => &[0],
        }
    }

    /// The layout bound to its arms: positions, combination, class. Arms
    /// are checked finite and > 0 where the layout uses them.
    pub fn package(&self, arms: &Arms) -> Result<Package, LayoutError> {
        for (location, &value) in (1..).zip(arms.0.iter()) {
            let used = self.sensors.iter().any(|s| s.arm == Some(location));
            if used && !(value.is_finite() && value > 0.0) {
                return Err(LayoutError::BadArm { location, value });
            }
        }
        Ok(self.bind(arms))
    }

    /// [`Layout::package`] without the check of the arms: the coefficient
    /// model takes whatever arms it is given (a zero arm gives infinite
    /// coefficients, which the system matrices refuse).
    pub fn bind(&self, arms: &Arms) -> Package {
        let positions: Vec<Vec3> = self.sensors.iter().map(|s| s.position(arms)).collect();
        // The report's arrays keep the report's formulas; a layout from
        // data was solved when it was made.
        let (combination, class, condition, nominal, rates) = match &self.shape {
            Shape::Data(s) => (
                s.combination.clone(),
                s.class,
                Some(s.condition),
                s.nominal,
                s.rates.clone(),
            ),
            Shape::Builtin(b) => {
                let (comb, class, nominal) = builtin_combination(*b, arms);
                (comb, class, None, nominal, None)
            }
        };
        Package {
            layout: self.clone(),
            arms: *arms,
            positions,
            combination,
            class,
            condition,
            nominal,
            rates,
        }
    }
}

/// One term of a combined signal: `sign * (sum of weight * reading) /
/// divisor`. The readings' weights of the report's formulas are small
/// integers; `1` and `-1` are applied as an addition and a subtraction, so
/// that `(a - b) / (2 rho)` is computed exactly as the report writes it.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// Subtract the term from the signal (else add it).
    pub subtract: bool,
    /// `(sensor row, weight)` pairs, in order.
    pub parts: Vec<(usize, f64)>,
    /// The divisor (1 for none).
    pub divisor: f64,
}

impl Term {
    fn new(subtract: bool, parts: &[(usize, f64)], divisor: f64) -> Term {
        Term {
            subtract,
            parts: parts.to_vec(),
            divisor,
        }
    }

    /// The term's value, each reading got by `value(row)`.
    #[inline]
    fn eval<T: Real>(&self, value: &impl Fn(usize) -> T) -> T {
        let mut parts = self.parts.iter();
        let &(s0, w0) = parts.next().expect("a term has a part");
        let mut acc = if w0 == 1.0 {
            value(s0)
        } else if w0 == -1.0 {
            -value(s0)
        } else {
            value(s0) * w0
        };
        for &(s, w) in parts {
            acc = if w == 1.0 {
                acc + value(s)
            } else if w == -1.0 {
                acc - value(s)
            } else {
                acc + value(s) * w
            };
        }
        acc / self.divisor
    }
}

/// The six combined signals of a package: each a list of [`Term`]s of the
/// readings (only accelerometers enter).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Combination {
    /// The terms of angular x, y, z, then linear x, y, z.
    pub signals: [Vec<Term>; 6],
}

impl Combination {
    /// Signal `c`, each reading got by `value(row)`: its first term, then
    /// each next one added or subtracted, in order.
    #[inline]
    pub fn signal<T: Real>(&self, c: usize, value: impl Fn(usize) -> T) -> T {
        let mut terms = self.signals[c].iter();
        let first = terms.next().expect("a signal has a term");
        let mut acc = first.eval(&value);
        if first.subtract {
            acc = -acc;
        }
        for t in terms {
            let v = t.eval(&value);
            acc = if t.subtract { acc - v } else { acc + v };
        }
        acc
    }

    /// The weight of every reading in every signal (6 x N), the terms
    /// multiplied out.
    pub fn weights(&self, n: usize) -> DMatrix<f64> {
        let mut w = DMatrix::zeros(6, n);
        for (c, terms) in self.signals.iter().enumerate() {
            for t in terms {
                let sign = if t.subtract { -1.0 } else { 1.0 };
                for &(s, x) in &t.parts {
                    w[(c, s)] += sign * x / t.divisor;
                }
            }
        }
        w
    }

    /// A dense combination: signal `c` is `sum_s w[(c, s)] q_s`.
    fn dense(w: &DMatrix<f64>) -> Combination {
        Combination {
            signals: std::array::from_fn(|c| {
                let parts: Vec<(usize, f64)> = (0..w.ncols())
                    .filter(|&s| w[(c, s)] != 0.0)
                    .map(|s| (s, w[(c, s)]))
                    .collect();
                let parts = if parts.is_empty() {
                    vec![(0, 0.0)]
                } else {
                    parts
                };
                vec![Term {
                    subtract: false,
                    parts,
                    divisor: 1.0,
                }]
            }),
        }
    }
}

/// The combinations of the report's arrays, their classes and their nominal
/// parts (module docs), written as the report writes them.
fn builtin_combination(b: Builtin, arms: &Arms) -> (Combination, Class, [[f64; PER_CHANNEL]; 6]) {
    let mut nominal = [[0.0; PER_CHANNEL]; 6];
    // The regressor slots of the products: wx^2 wy^2 wz^2 wxwy wxwz wywz.
    let (wxwy, wxwz, wywz) = (PRODUCTS + 3, PRODUCTS + 4, PRODUCTS + 5);
    let signals = match b {
        Builtin::Nap3222 => {
            // Rows: 0 a0x, 1 a0y, 2 a0z, 3 a1y, 4 a1z, 5 a2x, 6 a2z, 7 a3x, 8 a3y.
            let (r1, r2, r3) = (arms.of(1), arms.of(2), arms.of(3));
            let pair = |sub, a, b, d| Term::new(sub, &[(a, 1.0), (b, -1.0)], d);
            [
                // A1-17: (a2z - a0z)/2rho2 - (a3y - a0y)/2rho3.
                vec![pair(false, 6, 2, 2.0 * r2), pair(true, 8, 1, 2.0 * r3)],
                // A1-18: (a3x - a0x)/2rho3 - (a1z - a0z)/2rho1.
                vec![pair(false, 7, 0, 2.0 * r3), pair(true, 4, 2, 2.0 * r1)],
                // A1-19: (a1y - a0y)/2rho1 - (a2x - a0x)/2rho2.
                vec![pair(false, 3, 1, 2.0 * r1), pair(true, 5, 0, 2.0 * r2)],
                // Appendix A3: the origin sensors.
                vec![Term::new(false, &[(0, 1.0)], 1.0)],
                vec![Term::new(false, &[(1, 1.0)], 1.0)],
                vec![Term::new(false, &[(2, 1.0)], 1.0)],
            ]
        }
        Builtin::Coplanar333 => {
            // Rows: cluster c (1..3), direction d (1..3) at 3(c-1) + d - 1.
            let row = |c: usize, d: usize| 3 * (c - 1) + d - 1;
            let r = arms.of(1);
            let s3 = 3f64.sqrt();
            // A wx*wz in Q_y, wy*wz in Q_x (module docs).
            nominal[0][wywz] = 1.0;
            nominal[1][wxwz] = -1.0;
            let mean = |d| {
                Term::new(
                    false,
                    &[(row(1, d), 1.0), (row(2, d), 1.0), (row(3, d), 1.0)],
                    3.0,
                )
            };
            [
                // A2-12, divisor 3r.
                vec![Term::new(
                    false,
                    &[(row(2, 3), 2.0), (row(1, 3), -1.0), (row(3, 3), -1.0)],
                    3.0 * r,
                )],
                // A2-11.
                vec![Term::new(
                    false,
                    &[(row(3, 3), 1.0), (row(1, 3), -1.0)],
                    s3 * r,
                )],
                // A2-10.
                vec![
                    Term::new(
                        false,
                        &[(row(1, 1), 1.0), (row(3, 1), 1.0), (row(2, 1), -2.0)],
                        6.0 * r,
                    ),
                    Term::new(false, &[(row(1, 2), 1.0), (row(3, 2), -1.0)], 2.0 * s3 * r),
                ],
                // Appendix A4: the clusters' mean.
                vec![mean(1)],
                vec![mean(2)],
                vec![mean(3)],
            ]
        }
        Builtin::Six321 => {
            // Rows: 0 01, 1 02, 2 03, 3 12, 4 13, 5 23.
            let (r1, r2) = (arms.of(1), arms.of(2));
            nominal[0][wywz] = 1.0;
            nominal[1][wxwz] = -1.0;
            nominal[2][wxwy] = 1.0;
            [
                // A-77: (A23 - A03)/rho2.
                vec![Term::new(false, &[(5, 1.0), (2, -1.0)], r2)],
                // A-78: -(A13 - A03)/rho1.
                vec![Term::new(true, &[(4, 1.0), (2, -1.0)], r1)],
                // A-79: (A12 - A02)/rho1.
                vec![Term::new(false, &[(3, 1.0), (1, -1.0)], r1)],
                vec![Term::new(false, &[(0, 1.0)], 1.0)],
                vec![Term::new(false, &[(1, 1.0)], 1.0)],
                vec![Term::new(false, &[(2, 1.0)], 1.0)],
            ]
        }
    };
    let class = match b {
        Builtin::Nap3222 => Class::Algebraic,
        _ => Class::Integrated,
    };
    (Combination { signals }, class, nominal)
}

/// The design matrix of the accelerometers (rows in layout order, rate
/// sensors left out) in the twelve unknowns `wdot, p(w), R` (regressors 1..13),
/// and the layout rows it holds.
fn design(layout: &Layout, positions: &[Vec3]) -> (DMatrix<f64>, Vec<usize>) {
    let rows: Vec<usize> = (0..layout.len())
        .filter(|&s| layout.sensors[s].kind == SensorKind::Accelerometer)
        .collect();
    let mut h = DMatrix::zeros(rows.len(), PER_CHANNEL - 1);
    for (i, &s) in rows.iter().enumerate() {
        let r = reading_regressors(&layout.sensors[s].axis, &positions[s]);
        for k in 1..PER_CHANNEL {
            h[(i, k - 1)] = r[k];
        }
    }
    (h, rows)
}

/// The columns of the twelve unknowns that a combined signal estimates, in
/// signal order: wdot x, y, z, then R x, y, z.
const ESTIMATED: [usize; 6] = [0, 1, 2, 9, 10, 11];

/// The rank of `m` (singular values above [`RANK_TOLERANCE`] of the largest,
/// columns scaled to unit length first so that units do not decide) and the
/// condition number of its non-zero part.
fn rank_and_condition(m: &DMatrix<f64>) -> (usize, f64) {
    if m.nrows() == 0 || m.ncols() == 0 {
        return (0, f64::INFINITY);
    }
    let mut scaled = m.clone();
    for mut c in scaled.column_iter_mut() {
        let n = c.norm();
        if n > 0.0 {
            c /= n;
        }
    }
    let sv = scaled.svd(false, false).singular_values;
    let max = sv.iter().cloned().fold(0.0, f64::max);
    if max == 0.0 {
        return (0, f64::INFINITY);
    }
    let kept: Vec<f64> = sv
        .iter()
        .cloned()
        .filter(|s| *s > max * RANK_TOLERANCE)
        .collect();
    let min = kept.iter().cloned().fold(f64::INFINITY, f64::min);
    (kept.len(), max / min)
}

/// The Moore-Penrose inverse of `m` (through its SVD, singular values below
/// [`RANK_TOLERANCE`] of the largest dropped).
fn pinv(m: &DMatrix<f64>) -> DMatrix<f64> {
    let svd = m.clone().svd(true, true);
    let max = svd.singular_values.iter().cloned().fold(0.0, f64::max);
    svd.pseudo_inverse(max * RANK_TOLERANCE)
        .expect("both factors were computed")
}

/// Classifies a layout, and computes the least-squares combination of its
/// accelerometers (in layout rows) and its condition number (module docs).
/// An algebraic layout stays algebraic with rate sensors added (they then
/// only measure the angular velocity).
fn solve(layout: &Layout, positions: &[Vec3]) -> Result<(Combination, Class, f64), LayoutError> {
    let (h, rows) = design(layout, positions);
    let rates = layout
        .sensors
        .iter()
        .filter(|s| s.kind == SensorKind::Rate)
        .count();
    let n = rows.len();
    let (rank_h, cond_h) = rank_and_condition(&h);
    let h6 = h.select_columns(&ESTIMATED);
    let (rank_6, cond_6) = rank_and_condition(&h6);
    let hr = h.select_columns(&ESTIMATED[3..]);
    let (rank_r, cond_r) = rank_and_condition(&hr);
    // Estimable: appending the unit rows of wdot and R leaves the rank.
    let mut stacked = DMatrix::zeros(n + 6, PER_CHANNEL - 1);
    stacked.rows_mut(0, n).copy_from(&h);
    for (i, &c) in ESTIMATED.iter().enumerate() {
        stacked[(n + i, c)] = 1.0;
    }
    let algebraic = n > 0 && rank_and_condition(&stacked).0 == rank_h;
    let expand = |w: &DMatrix<f64>, signals: &[usize]| {
        // Spread the weights of `rows` over the layout's rows.
        let mut full = DMatrix::zeros(6, layout.len());
        for (i, &c) in signals.iter().enumerate() {
            for (j, &s) in rows.iter().enumerate() {
                full[(c, s)] = w[(i, j)];
            }
        }
        full
    };
    let (w, class, condition) = if algebraic {
        let p = pinv(&h);
        let w = p.select_rows(&ESTIMATED);
        (expand(&w, &[0, 1, 2, 3, 4, 5]), Class::Algebraic, cond_h)
    } else if rates > 0 {
        if rank_6 == 6 {
            (
                expand(&pinv(&h6), &[0, 1, 2, 3, 4, 5]),
                Class::Measured,
                cond_6,
            )
        } else if rank_r == 3 {
            (
                expand(&pinv(&hr), &[3, 4, 5]),
                Class::Differentiated,
                cond_r,
            )
        } else {
            return Err(LayoutError::Unsolvable {
                what: "the linear acceleration",
                rank: rank_r,
                needed: 3,
                hint: "add accelerometers along the three axes",
            });
        }
    } else if rank_6 == 6 {
        (
            expand(&pinv(&h6), &[0, 1, 2, 3, 4, 5]),
            Class::Integrated,
            cond_6,
        )
    } else if n < 6 {
        return Err(LayoutError::TooFew {
            found: n,
            needed: 6,
            why: "three linear and three angular accelerations",
        });
    } else {
        return Err(LayoutError::Unsolvable {
            what: "the linear and angular acceleration",
            rank: rank_6,
            needed: 6,
            hint: "sensors at more places or along more axes, or rate sensors",
        });
    };
    Ok((Combination::dense(&w), class, condition))
}

/// What the combined signals of ideal sensors hold besides the motion: the
/// combination applied to each accelerometer's reading in the regressors,
/// less the identity of the six estimated unknowns. For an algebraic layout
/// the product part is zero by construction and is set so (its computed
/// values are rounding).
fn nominal_of(
    layout: &Layout,
    positions: &[Vec3],
    comb: &Combination,
    class: Class,
) -> [[f64; PER_CHANNEL]; 6] {
    let w = comb.weights(layout.len());
    let mut out = [[0.0; PER_CHANNEL]; 6];
    for (s, spec) in layout.sensors.iter().enumerate() {
        if spec.kind != SensorKind::Accelerometer {
            continue;
        }
        let r = reading_regressors(&spec.axis, &positions[s]);
        for (c, row) in out.iter_mut().enumerate() {
            for k in 1..PER_CHANNEL {
                row[k] += w[(c, s)] * r[k];
            }
        }
    }
    for (c, row) in out.iter_mut().enumerate() {
        let own = if c < 3 { 1 + c } else { LINEAR + c - 3 };
        row[own] -= 1.0;
        if class == Class::Algebraic {
            row[PRODUCTS..LINEAR].fill(0.0);
        }
        if class == Class::Differentiated && c < 3 {
            *row = [0.0; PER_CHANNEL];
        }
    }
    out
}

/// The angular velocity from the rate sensors: `pinv(U)` (3 x N, in layout
/// rows) with `U` their axes, if the layout has rate sensors.
fn rate_solve(layout: &Layout) -> Result<Option<DMatrix<f64>>, LayoutError> {
    let rows: Vec<usize> = (0..layout.len())
        .filter(|&s| layout.sensors[s].kind == SensorKind::Rate)
        .collect();
    if rows.is_empty() {
        return Ok(None);
    }
    let mut u = DMatrix::zeros(rows.len(), 3);
    for (i, &s) in rows.iter().enumerate() {
        for k in 0..3 {
            u[(i, k)] = layout.sensors[s].axis[k];
        }
    }
    let (rank, _) = rank_and_condition(&u);
    if rank < 3 {
        return Err(LayoutError::Rates { rank });
    }
    let p = pinv(&u);
    let mut full = DMatrix::zeros(3, layout.len());
    for (j, &s) in rows.iter().enumerate() {
        for k in 0..3 {
            full[(k, s)] = p[(k, j)];
        }
    }
    Ok(Some(full))
}

/// The angular acceleration of a [`Class::Differentiated`] layout: the
/// derivative of the measured angular velocity `w` at the uniform `times`,
/// by central differences (`(w[i+1] - w[i-1]) / (t[i+1] - t[i-1])`, second
/// order) and one-sided first differences at the two ends.
///
/// As a filter a central difference over a step `h` has the gain
/// `sin(2 pi f h) / (2 pi f h)` of the exact derivative at frequency `f`:
/// 0.998 at a tenth of the sampling rate's half (f = 0.05/h), 0.64 at half
/// the Nyquist frequency; the derivative of noise is amplified by up to
/// `1/h`. Records shorter than two samples have no derivative (empty).
pub fn differentiate(times: &[f64], w: &[Vec3]) -> Vec<Vec3> {
    let n = w.len().min(times.len());
    if n < 2 {
        return Vec::new();
    }
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            (w[b] - w[a]) / (times[b] - times[a])
        })
        .collect()
}

/// A layout bound to its arms (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Package {
    layout: Layout,
    arms: Arms,
    positions: Vec<Vec3>,
    combination: Combination,
    class: Class,
    condition: Option<f64>,
    nominal: [[f64; PER_CHANNEL]; 6],
    rates: Option<DMatrix<f64>>,
}

impl Package {
    /// The 3-2-2-2 package with `arms` (checked finite and > 0).
    pub fn nap_3222(arms: Arms) -> Result<Package, LayoutError> {
        Layout::nap_3222().package(&arms)
    }

    /// The layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The arms.
    pub fn arms(&self) -> Arms {
        self.arms
    }

    /// The nominal position of each sensor (inches, layout order).
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// The combination of the readings into the six signals.
    pub fn combination(&self) -> &Combination {
        &self.combination
    }

    /// How the package solves for the motion.
    pub fn class(&self) -> Class {
        self.class
    }

    /// The condition number of the layout's least-squares solve (its design
    /// matrix's, columns scaled to unit length), for the report's arrays
    /// computed on request.
    pub fn condition(&self) -> f64 {
        match self.condition {
            Some(c) => c,
            None => solve(&self.layout, &self.positions).map_or(f64::INFINITY, |(_, _, c)| c),
        }
    }

    /// What the six combined signals of ideal sensors hold besides the
    /// motion, in the 13 regressors (the identity taken out): zero for the
    /// 3-2-2-2, the angular-velocity products for 3-3-3 and 3-2-1 (module
    /// docs). These enter the laboratory coefficients of every package of
    /// the layout.
    pub fn nominal(&self) -> &[[f64; PER_CHANNEL]; 6] {
        &self.nominal
    }

    /// The weights turning the readings (layout order) into the angular
    /// velocity, for a layout with rate sensors (3 x N).
    pub fn rate_weights(&self) -> Option<&DMatrix<f64>> {
        self.rates.as_ref()
    }

    /// The six combined signals of one sample of the readings, `q` in
    /// layout order (angular x, y, z in rad/s^2 per the readings' unit per
    /// inch, then linear x, y, z in the readings' unit).
    #[inline]
    pub fn combine(&self, q: &[f64]) -> Vec6 {
        Vec6::from_fn(|c, _| self.combination.signal(c, |s| q[s]))
    }

    /// The angular velocity the rate sensors measure (rad/s) from one sample
    /// of the readings (layout order), for a layout with rate sensors: the
    /// least-squares solution of `u_s . w = q_s` over the rate sensors.
    pub fn angular_velocity(&self, q: &[f64]) -> Option<Vec3> {
        let w = self.rates.as_ref()?;
        Some(Vec3::from_fn(|k, _| {
            (0..w.ncols())
                .filter(|&s| w[(k, s)] != 0.0)
                .map(|s| w[(k, s)] * q[s])
                .sum()
        }))
    }

    /// The six signals over any [`Real`] scalar, reading `s` got by
    /// `value(s)`.
    pub fn combine_with<T: Real>(&self, value: impl Fn(usize) -> T + Copy) -> [T; 6] {
        std::array::from_fn(|c| self.combination.signal(c, value))
    }

    /// The laboratory coefficients (`[channel][k]`, 6 x 13) of a package of
    /// this layout whose error rows `E0 E1 E2 E3 S1 S2 S3` (one per sensor,
    /// layout order) are `rows`, over any [`Real`] scalar, the identity
    /// taken out: the combination applied to each sensor's error part (its
    /// reading less the ideal one), plus [`Package::nominal`].
    ///
    /// `angular_products`: keep, in the angular signals, the products of a
    /// sensitivity error with a location error (Figure 2-2 drops them; the
    /// exact model keeps them). The linear signals always keep them.
    /// Rate sensors do not enter the combined signals.
    pub fn coefficient_rows<T: Real>(
        &self,
        rows: &[[T; 7]],
        angular_products: bool,
    ) -> [[T; PER_CHANNEL]; 6] {
        let zero = T::constant(0.0);
        let n = self.layout.len();
        let mut first = vec![[zero; PER_CHANNEL]; n];
        let mut product = vec![[zero; PER_CHANNEL]; n];
        for s in 0..n {
            if self.layout.sensors[s].kind == SensorKind::Accelerometer {
                (first[s], product[s]) =
                    sensor_error_rows(&rows[s], &self.positions[s], &self.layout.sensors[s].axis);
            }
        }
        let mut out = [[zero; PER_CHANNEL]; 6];
        #[allow(clippy::needless_range_loop)]
        for k in 0..PER_CHANNEL {
            for (c, channel) in out.iter_mut().enumerate() {
                let keep = c >= 3 || angular_products;
                channel[k] = self.combination.signal(c, |s| {
                    if keep {
                        first[s][k] + product[s][k]
                    } else {
                        first[s][k] + zero
                    }
                });
            }
        }
        for (c, channel) in out.iter_mut().enumerate() {
            for (k, x) in channel.iter_mut().enumerate() {
                let n = self.nominal[c][k];
                if n != 0.0 {
                    *x += T::constant(n);
                }
            }
        }
        out
    }
}

/// The error part of one accelerometer's reading: everything of
/// `E_0 + (u + e) . a(p + d)` except the nominal `u . a(p)`, as
/// (first-order part `E_0 + u . a(d) + e . a(p)`, product part `e . a(d)`),
/// in the 13 regressors. `row` is the sensor's `E0 E1 E2 E3 S1 S2 S3`.
fn sensor_error_rows<T: Real>(
    row: &[T; 7],
    position: &Vec3,
    axis: &Vec3,
) -> ([T; PER_CHANNEL], [T; PER_CHANNEL]) {
    let p = [
        T::constant(position.x),
        T::constant(position.y),
        T::constant(position.z),
    ];
    let u = [
        T::constant(axis.x),
        T::constant(axis.y),
        T::constant(axis.z),
    ];
    let e = [row[1], row[2], row[3]];
    let d = [row[4], row[5], row[6]];
    let mut first = regressors_of(&u, &d);
    for (r, x) in first.iter_mut().zip(regressors_of(&e, &p)) {
        *r += x;
    }
    // The origin's acceleration reaches the sensor unchanged: `(u + e) . a0`,
    // whose error part is `e . a0`.
    first[0] += row[0];
    first[LINEAR..].copy_from_slice(&e);
    (first, regressors_of(&e, &d))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{point_acceleration, regressor_values};

    fn arms() -> Arms {
        Arms([1.2, 1.9, 2.4])
    }

    /// The readings of ideal sensors of `p` for one motion.
    fn ideal(p: &Package, a0: &Vec3, wdot: &Vec3, w: &Vec3) -> Vec<f64> {
        p.layout()
            .sensors()
            .iter()
            .zip(p.positions())
            .map(|(s, r)| match s.kind {
                SensorKind::Accelerometer => s.axis.dot(&point_acceleration(a0, wdot, w, r)),
                SensorKind::Rate => s.axis.dot(w),
            })
            .collect()
    }

    fn motion() -> (Vec3, Vec3, Vec3) {
        (
            Vec3::new(812.0, -377.0, 1550.0),
            Vec3::new(1807.0, -944.0, 2501.0),
            Vec3::new(21.0, -17.5, 30.25),
        )
    }

    #[test]
    fn the_nap_3222_table_is_the_error_file_order() {
        let l = Layout::nap_3222();
        assert_eq!(
            l.labels(),
            ["01", "02", "03", "12", "13", "21", "23", "31", "32"]
        );
        assert_eq!(
            l.channels(),
            ["a0x", "a0y", "a0z", "a1y", "a1z", "a2x", "a2z", "a3x", "a3y"]
        );
    }

    #[test]
    fn each_builtin_signal_is_the_motion_plus_its_nominal_part() {
        // Ideal sensors under a general motion: every signal equals the
        // unknown it estimates plus the nominal products, by the
        // kinematics (A1-13), for all three arrays and unequal arms.
        let (a0, wdot, w) = motion();
        let x = regressor_values(&a0, &wdot, &w);
        for b in Builtin::ALL {
            let arms = if b == Builtin::Coplanar333 {
                Arms::equal(4.0)
            } else {
                arms()
            };
            let p = Layout::of(b).package(&arms).unwrap();
            let m = p.combine(&ideal(&p, &a0, &wdot, &w));
            let truth = [wdot.x, wdot.y, wdot.z, a0.x, a0.y, a0.z];
            for c in 0..6 {
                let extra: f64 = (0..PER_CHANNEL).map(|k| p.nominal()[c][k] * x[k]).sum();
                let want = truth[c] + extra;
                assert!(
                    (m[c] - want).abs() < 1e-11 * want.abs().max(1.0),
                    "{} signal {c}: {} against {want}",
                    b.name(),
                    m[c]
                );
            }
        }
    }

    #[test]
    fn the_builtin_combinations_are_the_least_squares_ones() {
        // 3-3-3 "from a least squares fit which weights each accelerometer
        // output signal equally" (Section 4): the built-in weights equal
        // pinv of the design in wdot and R; 3-2-1's and 3-2-2-2's too.
        for b in Builtin::ALL {
            let arms = if b == Builtin::Coplanar333 {
                Arms::equal(4.0)
            } else {
                arms()
            };
            let l = Layout::of(b);
            let p = l.package(&arms).unwrap();
            let (ls, class, _) = solve(&l, p.positions()).unwrap();
            assert_eq!(class, p.class(), "{}", b.name());
            let want = ls.weights(l.len());
            let got = p.combination().weights(l.len());
            assert!(
                (&want - &got).abs().max() < 1e-12,
                "{}: {got} against {want}",
                b.name()
            );
            let nominal = nominal_of(&l, p.positions(), p.combination(), p.class());
            for (c, (ours, built)) in nominal.iter().zip(p.nominal()).enumerate() {
                for (k, (a, b2)) in ours.iter().zip(built).enumerate() {
                    assert!((a - b2).abs() < 1e-12, "{} nominal [{c}][{k}]", b.name());
                }
            }
        }
    }

    #[test]
    fn layouts_from_data_are_classified_by_their_rank() {
        let acc = |label: &str, at: [f64; 3], axis: [f64; 3]| SensorSpec {
            label: label.into(),
            channel: label.into(),
            kind: SensorKind::Accelerometer,
            axis: Vec3::from(axis),
            offset: Vec3::from(at),
            arm: None,
        };
        let rate = |label: &str, axis: [f64; 3]| SensorSpec {
            kind: SensorKind::Rate,
            ..acc(label, [0.0; 3], axis)
        };
        // Twelve accelerometers: four triaxial clusters at the origin and
        // on the three axes determine all twelve unknowns.
        let mut twelve = Vec::new();
        for (c, at) in [[0.0; 3], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]
            .iter()
            .enumerate()
        {
            for (d, axis) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
                .iter()
                .enumerate()
            {
                twelve.push(acc(&format!("c{c}{d}"), *at, *axis));
            }
        }
        let l = Layout::from_sensors("twelve", twelve.clone()).unwrap();
        let p = l.package(&Arms::equal(1.0)).unwrap();
        assert_eq!(p.class(), Class::Algebraic);
        let (a0, wdot, w) = motion();
        let m = p.combine(&ideal(&p, &a0, &wdot, &w));
        let truth = [wdot.x, wdot.y, wdot.z, a0.x, a0.y, a0.z];
        for c in 0..6 {
            assert!((m[c] - truth[c]).abs() < 1e-9 * 2501.0, "{c}: {}", m[c]);
        }
        // A coplanar array from data is integrated, and three rate sensors
        // make it measured.
        let l333 = Layout::coplanar_333();
        let p333 = l333.package(&Arms::equal(4.0)).unwrap();
        let data: Vec<SensorSpec> = l333
            .sensors()
            .iter()
            .zip(p333.positions())
            .map(|(s, r)| acc(&s.label, [r.x, r.y, r.z], [s.axis.x, s.axis.y, s.axis.z]))
            .collect();
        let p = Layout::from_sensors("coplanar", data.clone())
            .unwrap()
            .package(&Arms::equal(1.0))
            .unwrap();
        assert_eq!(p.class(), Class::Integrated);
        let mut with_rates = data;
        for (i, axis) in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
            .iter()
            .enumerate()
        {
            with_rates.push(rate(&format!("w{i}"), *axis));
        }
        let p = Layout::from_sensors("coplanar+rates", with_rates)
            .unwrap()
            .package(&Arms::equal(1.0))
            .unwrap();
        assert_eq!(p.class(), Class::Measured);
        // One triaxial accelerometer and three rate sensors: differentiated.
        let six_dx = vec![
            acc("ax", [0.0; 3], [1.0, 0.0, 0.0]),
            acc("ay", [0.0; 3], [0.0, 1.0, 0.0]),
            acc("az", [0.0; 3], [0.0, 0.0, 1.0]),
            rate("wx", [1.0, 0.0, 0.0]),
            rate("wy", [0.0, 1.0, 0.0]),
            rate("wz", [0.0, 0.0, 1.0]),
        ];
        let p = Layout::from_sensors("6dx", six_dx.clone())
            .unwrap()
            .package(&Arms::equal(1.0))
            .unwrap();
        assert_eq!(p.class(), Class::Differentiated);
        // Three accelerometers alone cannot give the angular acceleration.
        let err = Layout::from_sensors("three", six_dx[..3].to_vec()).unwrap_err();
        assert!(matches!(err, LayoutError::TooFew { found: 3, .. }), "{err}");
        // Nine accelerometers all along x cannot either.
        let along_x: Vec<SensorSpec> = (0..9)
            .map(|i| {
                acc(
                    &format!("s{i}"),
                    [0.0, i as f64, (i * i) as f64],
                    [1.0, 0.0, 0.0],
                )
            })
            .collect();
        let err = Layout::from_sensors("x", along_x).unwrap_err();
        assert!(matches!(err, LayoutError::Unsolvable { .. }), "{err}");
    }

    #[test]
    fn bad_layouts_are_refused() {
        let acc = |label: &str, axis: [f64; 3]| SensorSpec {
            label: label.into(),
            channel: label.into(),
            kind: SensorKind::Accelerometer,
            axis: Vec3::from(axis),
            offset: Vec3::zeros(),
            arm: None,
        };
        let two = |a, b| {
            Layout::from_sensors("l", vec![a, b])
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            two(acc("a", [1.0, 0.0, 0.0]), acc("a", [0.0, 1.0, 0.0])),
            "two sensors are labelled `a`"
        );
        assert!(two(acc("a", [1.0, 0.0, 0.0]), acc("b", [0.0, 0.0, 0.0]))
            .contains("is not a unit vector (length 0"));
        assert_eq!(
            two(acc("a", [1.0, 0.0, 0.0]), acc("b", [1.0, 0.0, 0.0])),
            "sensors `a` and `b` measure the same thing: same kind, position and axis"
        );
        assert!(two(acc("a b", [1.0, 0.0, 0.0]), acc("c", [0.0, 1.0, 0.0])).contains("not usable"));
        assert_eq!(
            Layout::from_sensors("l", vec![]).unwrap_err(),
            LayoutError::Empty
        );
    }

    #[test]
    fn rates_give_the_angular_velocity_and_its_derivative() {
        let rate = |label: &str, axis: [f64; 3]| SensorSpec {
            label: label.into(),
            channel: label.into(),
            kind: SensorKind::Rate,
            axis: Vec3::from(axis),
            offset: Vec3::zeros(),
            arm: None,
        };
        let acc = |label: &str, axis: [f64; 3]| SensorSpec {
            kind: SensorKind::Accelerometer,
            ..rate(label, axis)
        };
        // Four rate sensors, one skewed: the least-squares w.
        let s = 0.5f64.sqrt();
        let l = Layout::from_sensors(
            "skew",
            vec![
                acc("ax", [1.0, 0.0, 0.0]),
                acc("ay", [0.0, 1.0, 0.0]),
                acc("az", [0.0, 0.0, 1.0]),
                rate("w1", [1.0, 0.0, 0.0]),
                rate("w2", [0.0, 1.0, 0.0]),
                rate("w3", [0.0, 0.0, 1.0]),
                rate("w4", [s, s, 0.0]),
            ],
        )
        .unwrap();
        let p = l.package(&Arms::equal(1.0)).unwrap();
        let w = Vec3::new(3.0, -4.0, 5.0);
        let q: Vec<f64> = l
            .sensors()
            .iter()
            .map(|s| {
                if s.kind == SensorKind::Rate {
                    s.axis.dot(&w)
                } else {
                    0.0
                }
            })
            .collect();
        assert!((p.angular_velocity(&q).unwrap() - w).norm() < 1e-12);
        assert!(Layout::nap_3222()
            .package(&arms())
            .unwrap()
            .angular_velocity(&[0.0; 9])
            .is_none());
        // The derivative of w = (t^2, sin t, 3t): exact for the linear part,
        // second order elsewhere.
        let times: Vec<f64> = (0..=100).map(|i| i as f64 * 1e-3).collect();
        let ws: Vec<Vec3> = times
            .iter()
            .map(|&t| Vec3::new(t * t, t.sin(), 3.0 * t))
            .collect();
        let d = differentiate(&times, &ws);
        for (i, (t, dw)) in times.iter().zip(&d).enumerate().skip(1).take(99) {
            assert!((dw.x - 2.0 * t).abs() < 1e-9, "{i}");
            assert!((dw.y - t.cos()).abs() < 2e-7, "{i}");
            assert!((dw.z - 3.0).abs() < 1e-9, "{i}");
        }
        assert!(differentiate(&times[..1], &ws[..1]).is_empty());
    }

    #[test]
    fn arms_are_checked_where_they_are_used() {
        let l = Layout::nap_3222();
        assert_eq!(
            l.package(&Arms([1.0, 0.0, 3.0])).unwrap_err().to_string(),
            "the moment arm rho_2 must be a finite number > 0, found 0"
        );
        // 3-3-3 uses only the first.
        assert!(Layout::coplanar_333()
            .package(&Arms([4.0, f64::NAN, 0.0]))
            .is_ok());
    }
}
