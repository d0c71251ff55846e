//! The summary of one record: napinj's row.
//!
//! From time stamps (s, uniform), linear acceleration (g), angular
//! acceleration (rad/s^2) and angular velocity (rad/s), each a 3-vector in
//! package axes, mapped to the SAE J211 head axes by a [`Frame`]:
//!
//! | field | meaning | unit |
//! |---|---|---|
//! | record | the caller's name for the record | |
//! | hic15, hic15_t1, hic15_t2 | HIC over windows <= 15 ms of the linear resultant, and its window | -, s, s |
//! | hic36, hic36_t1, hic36_t2 | the same, <= 36 ms | -, s, s |
//! | a_peak_g, a_peak_t | peak linear resultant and its time | g, s |
//! | a3ms_g | the 3 ms clip of the linear resultant | g |
//! | wdot_peak, wdot_peak_t | peak angular-acceleration resultant and its time | rad/s^2, s |
//! | w_peak, w_peak_t | peak angular-velocity resultant and its time | rad/s, s |
//! | wx_peak, wy_peak, wz_peak | peak abs angular velocity about each head axis | rad/s |
//! | bric | BrIC with the chosen critical set | - |
//! | damage | DAMAGE | - |
//!
//! A record must have at least two samples and span at least 3 ms (the
//! clip); it may be shorter than a HIC window, whose HIC is then taken
//! over the whole record.

use super::a3ms::clip_level;
use super::bric::bric_of_peaks;
use super::hic::Prepared;
use super::{
    check_column, peak_abs, peak_magnitude, BricSet, CriteriaError, DamageModel, Frame, Peak,
    A3MS_CLIP, HIC15_WINDOW, HIC36_WINDOW,
};
use crate::filter::check_uniform;
use crate::Vec3;
use std::borrow::Cow;

/// The unit of a summary column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnUnit {
    /// A number without a unit (HIC, BrIC, DAMAGE).
    None,
    /// A time, in s.
    Second,
    /// A linear acceleration, in g.
    G,
    /// An angular acceleration, in rad/s^2.
    RadPerS2,
    /// An angular velocity, in rad/s.
    RadPerS,
}

impl ColumnUnit {
    /// The unit in ASCII (`rad/s^2`), "" for none: for CSV and JSON.
    pub const fn ascii(self) -> &'static str {
        match self {
            ColumnUnit::None => "",
            ColumnUnit::Second => "s",
            ColumnUnit::G => "g",
            ColumnUnit::RadPerS2 => "rad/s^2",
            ColumnUnit::RadPerS => "rad/s",
        }
    }

    /// The unit as a page shows it (`rad/s²`), "" for none.
    pub const fn pretty(self) -> &'static str {
        match self {
            ColumnUnit::RadPerS2 => "rad/s²",
            other => other.ascii(),
        }
    }
}

/// One column of the summary row: its name (the CSV header and the JSON
/// key), its unit, what it is, and how to read and set it in a [`Summary`].
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// The column's name.
    pub name: &'static str,
    /// Its unit.
    pub unit: ColumnUnit,
    /// What it is, in a few words.
    pub what: &'static str,
    /// Its value in a summary.
    pub get: fn(&Summary) -> f64,
    /// Sets it in a summary.
    pub set: fn(&mut Summary, f64),
}

/// The summary row, written once: each line a field of [`Summary`] and a
/// [`Column`] of [`COLUMNS`], in the row's order. A new criterion is one line
/// here (and its computation in [`summarize`]); the CSV and JSON writers
/// and reader (nap-io), the page's table (nap-plot) and every name list
/// follow from it.
macro_rules! summary_row {
    ($($field:ident : $unit:ident, $what:literal;)*) => {
        /// One record's criteria (the columns of [`COLUMNS`]; units in the
        /// module docs).
        #[derive(Debug, Clone, PartialEq, Default)]
        pub struct Summary {
            /// The caller's name for the record.
            pub record: String,
            $(
                #[doc = $what]
                pub $field: f64,
            )*
        }

        /// The numeric columns of the summary row, in order (`record`
        /// comes first and is not one of them).
        pub const COLUMNS: [Column; summary_row!(@count $($field)*)] = [
            $(Column {
                name: stringify!($field),
                unit: ColumnUnit::$unit,
                what: $what,
                get: |s| s.$field,
                set: |s, v| s.$field = v,
            },)*
        ];
    };
    (@count $($field:ident)*) => { 0 $(+ summary_row!(@one $field))* };
    (@one $field:ident) => { 1 };
}

summary_row! {
    hic15: None, "HIC over windows <= 15 ms of the linear resultant.";
    hic15_t1: Second, "Start of the HIC15 window (s).";
    hic15_t2: Second, "End of the HIC15 window (s).";
    hic36: None, "HIC over windows <= 36 ms of the linear resultant.";
    hic36_t1: Second, "Start of the HIC36 window (s).";
    hic36_t2: Second, "End of the HIC36 window (s).";
    a_peak_g: G, "Peak linear resultant (g).";
    a_peak_t: Second, "Its time (s).";
    a3ms_g: G, "The 3 ms clip of the linear resultant (g).";
    wdot_peak: RadPerS2, "Peak angular-acceleration resultant (rad/s^2).";
    wdot_peak_t: Second, "Its time (s).";
    w_peak: RadPerS, "Peak angular-velocity resultant (rad/s).";
    w_peak_t: Second, "Its time (s).";
    wx_peak: RadPerS, "Peak |wx| (rad/s, head axes).";
    wy_peak: RadPerS, "Peak |wy| (rad/s, head axes).";
    wz_peak: RadPerS, "Peak |wz| (rad/s, head axes).";
    bric: None, "BrIC.";
    damage: None, "DAMAGE.";
}

/// The number of numeric columns.
pub const VALUES: usize = COLUMNS.len();

/// The field names of a summary row, in order (the CSV header and the JSON
/// keys): `record`, then [`COLUMNS`]' names.
pub const SUMMARY_FIELDS: [&str; VALUES + 1] = {
    let mut out = ["record"; VALUES + 1];
    let mut i = 0;
    while i < VALUES {
        out[i + 1] = COLUMNS[i].name;
        i += 1;
    }
    out
};

impl Summary {
    /// The numbers of the row in [`COLUMNS`] order.
    pub fn values(&self) -> [f64; VALUES] {
        std::array::from_fn(|i| (COLUMNS[i].get)(self))
    }

    /// A summary from its record's name and its numbers in [`COLUMNS`]
    /// order (the inverse of [`Summary::values`]).
    pub fn from_values(record: String, v: &[f64; VALUES]) -> Summary {
        let mut s = Summary {
            record,
            ..Summary::default()
        };
        for (c, &x) in COLUMNS.iter().zip(v) {
            (c.set)(&mut s, x);
        }
        s
    }

    /// A summary of `record` with every criterion NaN (not computed).
    pub fn empty(record: String) -> Summary {
        Summary::from_values(record, &[f64::NAN; VALUES])
    }
}

/// How a record is summarised.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SummaryOptions {
    /// Package axes to head axes (identity by default).
    pub frame: Frame,
    /// BrIC critical velocities (the average set by default).
    pub bric_set: BricSet,
}

/// The summary of one record. `linear_g`, `angular_acc` and `angular_vel`
/// hold one package-axes vector per time stamp. Errors name the first bad
/// sample by index: NaN, non-uniform stamps, columns of another length, a
/// record shorter than the clip.
pub fn summarize(
    record: &str,
    times: &[f64],
    linear_g: &[Vec3],
    angular_acc: &[Vec3],
    angular_vel: &[Vec3],
    options: &SummaryOptions,
) -> Result<Summary, CriteriaError> {
    let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
    check_column(times, linear_g, "linear acceleration", finite)?;
    check_column(times, angular_acc, "angular acceleration", finite)?;
    check_column(times, angular_vel, "angular velocity", finite)?;
    let dt = check_uniform(times)?;
    let duration = times[times.len() - 1] - times[0];
    // The clip needs 3 ms (a hair of rounding allowed).
    if duration < A3MS_CLIP * (1.0 - super::a3ms::DURATION_SLACK) {
        return Err(CriteriaError::TooShort {
            samples: times.len(),
            duration,
            min_duration: A3MS_CLIP,
            what: "a summary",
        });
    }
    // Resultants do not depend on the frame; components do.
    let map = |v| -> Cow<[Vec3]> {
        if options.frame.is_identity() {
            Cow::Borrowed(v)
        } else {
            Cow::Owned(v.iter().map(|x| options.frame.apply(x)).collect())
        }
    };
    let wdot = map(angular_acc);
    let w = map(angular_vel);
    let a: Vec<f64> = linear_g.iter().map(|v| v.norm()).collect();

    // The criteria are independent of each other: the two HIC searches,
    // the clip and DAMAGE (the costly four) run side by side (rayon), so a
    // long record is summarised in about the time of its slowest one.
    let prepared = Prepared::new(times, dt, &a);
    let ((h15, h36), (a3ms, damage)) = rayon::join(
        || rayon::join(|| prepared.hic(HIC15_WINDOW), || prepared.hic(HIC36_WINDOW)),
        || {
            rayon::join(
                || clip_level(&a, dt, A3MS_CLIP),
                || DamageModel::default().run(times, dt, &wdot),
            )
        },
    );
    let (h15, h36) = (h15?, h36?);
    let (ai, a_peak) =
        a.iter().enumerate().fold(
            (0, f64::NEG_INFINITY),
            |b, (i, &v)| if v > b.1 { (i, v) } else { b },
        );
    // Never empty: check_uniform saw at least two samples.
    let none = Peak {
        value: 0.0,
        t: times[0],
    };
    let wdot_peak = peak_magnitude(times, &wdot).unwrap_or(none);
    let w_peak = peak_magnitude(times, &w).unwrap_or(none);
    let peaks = peak_abs(&w);
    let bric = bric_of_peaks(peaks, options.bric_set);
    Ok(Summary {
        record: record.to_string(),
        hic15: h15.value,
        hic15_t1: h15.t1,
        hic15_t2: h15.t2,
        hic36: h36.value,
        hic36_t1: h36.t1,
        hic36_t2: h36.t2,
        a_peak_g: a_peak,
        a_peak_t: times[ai],
        a3ms_g: a3ms,
        wdot_peak: wdot_peak.value,
        wdot_peak_t: wdot_peak.t,
        w_peak: w_peak.value,
        w_peak_t: w_peak.t,
        wx_peak: peaks[0],
        wy_peak: peaks[1],
        wz_peak: peaks[2],
        bric,
        damage: damage.value,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::criteria::damage;
    use crate::filter::UniformityError;
    use std::f64::consts::PI;

    /// A head impact in package axes: a 10 ms half-sine of 80 g split 0.6 /
    /// 0.8 between package x and z, an angular acceleration half-sine of
    /// 6000 rad/s^2 over 12 ms about package y with its exact integral as
    /// the angular velocity, at 100 kHz over 40 ms.
    fn impact() -> (Vec<f64>, Vec<Vec3>, Vec<Vec3>, Vec<Vec3>) {
        let dt = 1e-5;
        let t: Vec<f64> = (0..=4000).map(|i| i as f64 * dt).collect();
        let (ta, tw, p) = (0.010, 0.012, 6000.0);
        let lin = t
            .iter()
            .map(|&t| {
                let a = if t <= ta {
                    80.0 * (PI * t / ta).sin()
                } else {
                    0.0
                };
                Vec3::new(0.6 * a, 0.0, 0.8 * a)
            })
            .collect();
        let wdot = t
            .iter()
            .map(|&t| {
                Vec3::new(
                    0.0,
                    if t <= tw {
                        p * (PI * t / tw).sin()
                    } else {
                        0.0
                    },
                    0.0,
                )
            })
            .collect();
        let w = t
            .iter()
            .map(|&t| {
                let s = t.min(tw);
                Vec3::new(0.0, p * tw / PI * (1.0 - (PI * s / tw).cos()), 0.0)
            })
            .collect();
        (t, lin, wdot, w)
    }

    #[test]
    fn an_impact_summarised_against_its_closed_forms() {
        let (t, lin, wdot, w) = impact();
        let s = summarize("test 1", &t, &lin, &wdot, &w, &SummaryOptions::default()).unwrap();
        assert_eq!(s.record, "test 1");
        // HIC of the 80 g, 10 ms half-sine (tan u = 5u/3): 237.357.
        for h in [s.hic15, s.hic36] {
            assert!((h - 237.357).abs() < 2e-3, "{h}");
        }
        assert!((0.5 * (s.hic15_t1 + s.hic15_t2) - 0.005).abs() <= 1e-5);
        assert!((s.a_peak_g - 80.0).abs() < 1e-9 && (s.a_peak_t - 0.005).abs() < 1e-12);
        assert!(
            (s.a3ms_g - 80.0 * (0.15 * PI).cos()).abs() < 1e-3,
            "{}",
            s.a3ms_g
        );
        assert!((s.wdot_peak - 6000.0).abs() < 1e-6 && (s.wdot_peak_t - 0.006).abs() < 1e-12);
        // w ends at 2 p tw / pi, reached at tw and held.
        let w_end = 2.0 * 6000.0 * 0.012 / PI;
        assert!((s.w_peak - w_end).abs() < 1e-9 && (s.w_peak_t - 0.012).abs() < 1e-12);
        assert_eq!((s.wx_peak, s.wz_peak), (0.0, 0.0));
        assert!((s.wy_peak - w_end).abs() < 1e-9);
        assert!((s.bric - w_end / 56.45).abs() < 1e-12);
        assert_eq!(s.damage, damage(&t, &wdot).unwrap().value);
        assert!(s.damage > 0.0);
        assert_eq!(s.values().len() + 1, SUMMARY_FIELDS.len());
        assert_eq!(s.values()[0], s.hic15);
        assert_eq!(s.values()[17], s.damage);
    }

    #[test]
    fn the_frame_maps_components_and_the_bric_set_is_used() {
        let (t, lin, wdot, w) = impact();
        let opts = SummaryOptions {
            frame: "x=-y,y=x,z=z".parse().unwrap(),
            bric_set: BricSet::Mps,
        };
        let s = summarize("r", &t, &lin, &wdot, &w, &opts).unwrap();
        let w_end = 2.0 * 6000.0 * 0.012 / PI;
        // Package y is head -x.
        assert!((s.wx_peak - w_end).abs() < 1e-9 && s.wy_peak == 0.0);
        assert!((s.bric - w_end / 66.30).abs() < 1e-12);
        // Resultants are the same in any frame.
        let d = summarize("r", &t, &lin, &wdot, &w, &SummaryOptions::default()).unwrap();
        assert!((s.hic15 - d.hic15).abs() < 1e-12 * d.hic15);
        assert_eq!(s.w_peak, d.w_peak);
        // About head x alone the DAMAGE is its own, not package y's.
        let mapped: Vec<Vec3> = wdot.iter().map(|v| Vec3::new(-v.y, 0.0, 0.0)).collect();
        assert_eq!(s.damage, damage(&t, &mapped).unwrap().value);
        assert!((s.damage - d.damage).abs() > 1e-3 * d.damage);
    }

    #[test]
    fn a_record_shorter_than_the_hic_windows_is_summarised() {
        let (t, lin, wdot, w) = impact();
        // The first 10 ms only: shorter than both windows.
        let n = 1001;
        let s = summarize(
            "short",
            &t[..n],
            &lin[..n],
            &wdot[..n],
            &w[..n],
            &SummaryOptions::default(),
        )
        .unwrap();
        assert!((s.hic36 - 237.357).abs() < 2e-3);
        assert!(s.hic36_t2 <= t[n - 1]);
    }

    #[test]
    fn bad_records_are_refused_with_the_sample() {
        let (t, lin, wdot, mut w) = impact();
        let o = SummaryOptions::default();
        w[5].z = f64::NAN;
        match summarize("r", &t, &lin, &wdot, &w, &o) {
            Err(CriteriaError::NotFinite { index, what }) => {
                assert_eq!((index, what), (5, "angular velocity"))
            }
            other => panic!("{other:?}"),
        }
        w[5].z = 0.0;
        let mut bad_t = t.clone();
        bad_t[1234] += 3e-6;
        match summarize("r", &bad_t, &lin, &wdot, &w, &o) {
            Err(CriteriaError::Uniformity(UniformityError::NonUniform { index, .. })) => {
                assert_eq!(index, 1234)
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            summarize("r", &t[..201], &lin[..201], &wdot[..201], &w[..201], &o),
            Err(CriteriaError::TooShort { .. })
        ));
        assert!(matches!(
            summarize("r", &t, &lin[..10], &wdot, &w, &o),
            Err(CriteriaError::LengthMismatch {
                what: "linear acceleration",
                ..
            })
        ));
    }
}
