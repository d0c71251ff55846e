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
//!
//! The same seven columns serve every layout (`layout`): an error-term set
//! carries its [`Layout`] and one row per sensor in the layout's order. For
//! a rate sensor the bias is in rad/s and the sensitivities act on the
//! angular velocity; its location errors do not matter.

pub use crate::layout::Arms;
use crate::layout::Layout;

/// One of the nine accelerometers of the 3-2-2-2 layout, in the row order
/// of an error file (01 02 03 12 13 21 23 31 32: location, direction;
/// [`Layout::NAP_3222`]), for the formulas that name them.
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
    /// All nine sensors in the row order of an error file (the order of
    /// [`Layout::NAP_3222`], which a test checks).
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
        Layout::NAP_3222[self as usize].0
    }

    /// Measuring direction: 1 x, 2 y, 3 z.
    pub const fn direction(self) -> usize {
        Layout::NAP_3222[self as usize].1
    }

    /// Row of this sensor in an error file (0-based).
    pub const fn row(self) -> usize {
        self as usize
    }

    /// The sensor at location `i` measuring along `j` (report numbering), if
    /// the 3-2-2-2 layout has one.
    pub fn from_indices(i: usize, j: usize) -> Option<Sensor> {
        let row = Layout::NAP_3222.iter().position(|&s| s == (i, j))?;
        Some(Sensor::ALL[row])
    }

    /// The report's two-digit label, e.g. `"23"` for the z sensor on the y axis.
    pub fn label(self) -> String {
        format!("{}{}", self.location(), self.direction())
    }
}

/// An error-term matrix (Appendix E) with its header, for a layout.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorTerms {
    /// Start time of the run (s): STIME.
    pub stime: f64,
    /// Time step of the run (s): DTIME.
    pub dtime: f64,
    /// Finish time of the run (s): FTIME.
    pub ftime: f64,
    /// Moment arms (inches). For 3-3-3 the first is the radius; for 3-2-1
    /// the first two are the arms on x and y; a layout from data does not
    /// use them.
    pub arms: Arms,
    /// The layout the rows belong to (3-2-2-2 for the report's files).
    pub layout: Layout,
    /// One row `E_ij0 E_ij1 E_ij2 E_ij3 S_ij1 S_ij2 S_ij3` per sensor, in
    /// the layout's order ([`Sensor::ALL`] for the 3-2-2-2).
    pub rows: Vec<[f64; 7]>,
}

impl ErrorTerms {
    /// A perfect 3-2-2-2 package (ERTERM000): every error term zero.
    pub fn perfect(arm: f64) -> ErrorTerms {
        ErrorTerms::perfect_of(Layout::nap_3222(), Arms::equal(arm))
    }

    /// A perfect package of any layout: every error term zero.
    pub fn perfect_of(layout: Layout, arms: Arms) -> ErrorTerms {
        ErrorTerms {
            stime: 0.0,
            dtime: 0.001,
            ftime: 0.1,
            arms,
            rows: vec![[0.0; 7]; layout.len()],
            layout,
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
