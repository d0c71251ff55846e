//! The error-term matrix of Appendix E: per sensor a bias, three
//! sensitivities and three location errors, plus the run header and the
//! moment arm(s).
//!
//! Naming follows Appendix B Figure 2-2: `E<i><j><k>` belongs to the sensor at
//! location `i` (0 origin, 1 on x, 2 on y, 3 on z) measuring along `j`
//! (1 x, 2 y, 3 z); `k = 0` is its bias (in/s^2) and `k = 1, 2, 3` its
//! sensitivity to the x, y, z component of the acceleration at the sensor
//! (equations A1-23..A1-25), so `k = j` is the scale-factor error.
//! `S<i><j><k>` is that sensor's location error (inches) along `k`.

/// One of the nine accelerometers, in the row order of an error file
/// (01 02 03 12 13 21 23 31 32: location, direction).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sensor {
    /// Origin, measuring x.
    O1,
    /// Origin, measuring y.
    O2,
    /// Origin, measuring z.
    O3,
    /// On the x axis, measuring y.
    X2,
    /// On the x axis, measuring z.
    X3,
    /// On the y axis, measuring x.
    Y1,
    /// On the y axis, measuring z.
    Y3,
    /// On the z axis, measuring x.
    Z1,
    /// On the z axis, measuring y.
    Z2,
}

impl Sensor {
    /// All nine sensors in the row order of an error file.
    pub const ALL: [Sensor; 9] = [
        Sensor::O1,
        Sensor::O2,
        Sensor::O3,
        Sensor::X2,
        Sensor::X3,
        Sensor::Y1,
        Sensor::Y3,
        Sensor::Z1,
        Sensor::Z2,
    ];

    /// Location index: 0 origin, 1 on x, 2 on y, 3 on z.
    pub const fn location(self) -> usize {
        match self {
            Sensor::O1 | Sensor::O2 | Sensor::O3 => 0,
            Sensor::X2 | Sensor::X3 => 1,
            Sensor::Y1 | Sensor::Y3 => 2,
            Sensor::Z1 | Sensor::Z2 => 3,
        }
    }

    /// Measuring direction: 1 x, 2 y, 3 z.
    pub const fn direction(self) -> usize {
        match self {
            Sensor::O1 | Sensor::Y1 | Sensor::Z1 => 1,
            Sensor::O2 | Sensor::X2 | Sensor::Z2 => 2,
            Sensor::O3 | Sensor::X3 | Sensor::Y3 => 3,
        }
    }

    /// Row of this sensor in an error file (0-based).
    pub const fn row(self) -> usize {
        self as usize
    }

    /// The sensor at location `i` measuring along `j` (report numbering), if
    /// the 3-2-2-2 layout has one.
    pub const fn from_indices(i: usize, j: usize) -> Option<Sensor> {
        Some(match (i, j) {
            (0, 1) => Sensor::O1,
            (0, 2) => Sensor::O2,
            (0, 3) => Sensor::O3,
            (1, 2) => Sensor::X2,
            (1, 3) => Sensor::X3,
            (2, 1) => Sensor::Y1,
            (2, 3) => Sensor::Y3,
            (3, 1) => Sensor::Z1,
            (3, 2) => Sensor::Z2,
            _ => return None,
        })
    }

    /// The report's two-digit label, e.g. `"23"` for the z sensor on the y axis.
    pub fn label(self) -> String {
        format!("{}{}", self.location(), self.direction())
    }
}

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

/// An error-term matrix (Appendix E) with its header.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorTerms {
    /// Start time of the run (s): STIME.
    pub stime: f64,
    /// Time step of the run (s): DTIME.
    pub dtime: f64,
    /// Finish time of the run (s): FTIME.
    pub ftime: f64,
    /// Moment arms (inches).
    pub arms: Arms,
    /// The nine rows `E_ij0 E_ij1 E_ij2 E_ij3 S_ij1 S_ij2 S_ij3`, in
    /// [`Sensor::ALL`] order.
    pub rows: [[f64; 7]; 9],
}

impl ErrorTerms {
    /// A perfect package (ERTERM000): every error term zero.
    pub fn perfect(arm: f64) -> ErrorTerms {
        ErrorTerms {
            stime: 0.0,
            dtime: 0.001,
            ftime: 0.1,
            arms: Arms::equal(arm),
            rows: [[0.0; 7]; 9],
        }
    }

    /// Bias of a sensor (E_ij0), in/s^2.
    pub fn bias(&self, s: Sensor) -> f64 {
        self.rows[s.row()][0]
    }

    /// Sensitivity of a sensor to the acceleration component along axis
    /// `k` = 1, 2, 3 (E_ijk); `k` equal to the sensor's direction is its
    /// scale-factor error.
    pub fn sensitivity(&self, s: Sensor, k: usize) -> f64 {
        self.rows[s.row()][k]
    }

    /// Location error of a sensor along axis `k` = 1, 2, 3 (S_ijk), inches.
    pub fn location_error(&self, s: Sensor, k: usize) -> f64 {
        self.rows[s.row()][3 + k]
    }

    /// `E<i><j><k>` by the report's indices. Panics on an index the 3-2-2-2
    /// layout does not have: only for literal indices in formulas and tests.
    pub fn e(&self, i: usize, j: usize, k: usize) -> f64 {
        let s = Sensor::from_indices(i, j).expect("no such sensor in the 3-2-2-2 layout");
        self.rows[s.row()][k]
    }

    /// `S<i><j><k>` by the report's indices (k = 1, 2, 3). Panics like [`ErrorTerms::e`].
    pub fn s(&self, i: usize, j: usize, k: usize) -> f64 {
        let s = Sensor::from_indices(i, j).expect("no such sensor in the 3-2-2-2 layout");
        self.rows[s.row()][3 + k]
    }

    /// Sets `E<i><j><k>` (builder for tests and simulations).
    pub fn with_e(mut self, i: usize, j: usize, k: usize, v: f64) -> ErrorTerms {
        let s = Sensor::from_indices(i, j).expect("no such sensor in the 3-2-2-2 layout");
        self.rows[s.row()][k] = v;
        self
    }

    /// Sets `S<i><j><k>` (builder for tests and simulations).
    pub fn with_s(mut self, i: usize, j: usize, k: usize, v: f64) -> ErrorTerms {
        let s = Sensor::from_indices(i, j).expect("no such sensor in the 3-2-2-2 layout");
        self.rows[s.row()][3 + k] = v;
        self
    }
}
