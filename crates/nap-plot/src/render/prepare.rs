//! A chart checked in full before anything is drawn, so that bad input
//! gives an error and no picture: every series, every annotation, the
//! ranges; then its axes' ranges ([`YSpec`]) and its curves' colours.

use crate::decimate;
use crate::model::{Chart, Rgb, YScale, PALETTE};
use crate::ticks::{self, Axis};
use crate::PlotError;

/// Share of the data's span left above the data when the chart has
/// markers: on a 250-pixel plot about 50 pixels, room for a label box above
/// a peak.
const MARKER_HEADROOM: f64 = 0.2;

/// Share of the data's span added above and below a fitted y range, so a
/// peak does not touch the frame.
const Y_PAD: f64 = 0.06;

/// The y range found by [`prepare`]; its ticks are chosen when the plot's
/// height is known.
pub(super) enum YSpec {
    /// A linear axis over `lo..hi`.
    Linear(f64, f64),
    /// A log axis labelled at decades `lo_dec..=hi_dec`, drawn over the
    /// exponents `lo..hi`.
    Log {
        lo_dec: i32,
        hi_dec: i32,
        lo: f64,
        hi: f64,
    },
}

impl YSpec {
    /// The axis with about `target` labelled ticks.
    pub(super) fn axis(&self, target: f64) -> Axis {
        match *self {
            YSpec::Linear(lo, hi) => ticks::linear_axis(lo, hi, target),
            YSpec::Log {
                lo_dec,
                hi_dec,
                lo,
                hi,
            } => {
                // Whole decades round the range, then only what lies in it
                // (an explicit range need not start or end on a decade).
                let a = ticks::log_axis(lo_dec, hi_dec);
                let inside = |v: &f64| *v >= lo - 1e-9 && *v <= hi + 1e-9;
                let (ticks, labels) = a
                    .ticks
                    .iter()
                    .zip(&a.labels)
                    .filter(|(t, _)| inside(t))
                    .map(|(t, l)| (*t, l.clone()))
                    .unzip();
                Axis {
                    lo,
                    hi,
                    ticks,
                    labels,
                    minor: a.minor.into_iter().filter(inside).collect(),
                }
            }
        }
    }
}

/// A chart checked, with its ranges and colours, ready to draw.
pub(super) struct Prepared<'c, 'a> {
    pub(super) chart: &'c Chart<'a>,
    pub(super) unit: String,
    pub(super) x_lo: f64,
    pub(super) x_hi: f64,
    pub(super) y: YSpec,
    pub(super) log: bool,
    pub(super) colors: Vec<Rgb>,
}

impl Prepared<'_, '_> {
    /// The drawn y coordinate of a value, or none where a log axis cannot
    /// place it.
    pub(super) fn map_y(&self, v: f64) -> Option<f64> {
        map_y(self.log, v)
    }
}

/// The drawn y coordinate of `v`: itself, or on a log axis its log10
/// (none at or below zero).
pub(super) fn map_y(log: bool, v: f64) -> Option<f64> {
    if !log {
        Some(v)
    } else if v > 0.0 {
        Some(v.log10())
    } else {
        None
    }
}

fn check_finite(
    chart: &str,
    series: &str,
    what: &'static str,
    xs: &[f64],
) -> Result<(), PlotError> {
    match xs.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(PlotError::NonFinite {
            chart: chart.to_string(),
            series: series.to_string(),
            what,
            index,
            value: xs[index],
        }),
        None => Ok(()),
    }
}

fn check_range(chart: &str, axis: &'static str, lo: f64, hi: f64) -> Result<(), PlotError> {
    let why = if !lo.is_finite() || !hi.is_finite() {
        Some("an end is not finite")
    } else if lo >= hi {
        Some("the lower end is not below the upper")
    } else {
        None
    };
    match why {
        Some(why) => Err(PlotError::BadRange {
            chart: chart.to_string(),
            axis,
            lo,
            hi,
            why,
        }),
        None => Ok(()),
    }
}

/// Checks a chart and lays out its axes.
pub(super) fn prepare<'c, 'a>(chart: &'c Chart<'a>) -> Result<Prepared<'c, 'a>, PlotError> {
    let title = chart.title.as_str();
    let first = chart.series.first().ok_or_else(|| PlotError::NoSeries {
        chart: title.to_string(),
    })?;
    let log = chart.y_scale == YScale::Log;
    check_series(chart)?;
    check_annotations(chart)?;
    let (x_lo, x_hi) = x_range(chart)?;
    let (v_lo, v_hi) = value_extent(chart, x_lo, x_hi, log)?;
    let y = y_spec(chart, log, v_lo, v_hi)?;
    Ok(Prepared {
        chart,
        unit: first.unit.clone(),
        x_lo,
        x_hi,
        y,
        log,
        colors: series_colors(chart),
    })
}

/// Every series: samples present, lengths equal, numbers finite, time
/// running forward, one unit (the first series', which exists). Series that
/// share one time slice (the components of a test) have it checked once.
fn check_series(chart: &Chart) -> Result<(), PlotError> {
    let title = chart.title.as_str();
    let Some(first) = chart.series.first() else {
        return Ok(());
    };
    let mut checked_times: Option<&[f64]> = None;
    for s in &chart.series {
        let name = s.label.as_str();
        let n = s.times.len();
        if n == 0 || s.values.is_empty() {
            return Err(PlotError::EmptySeries {
                chart: title.to_string(),
                series: name.to_string(),
            });
        }
        let mut lens = vec![("values", s.values.len())];
        if let Some(b) = &s.band {
            lens.push(("band lower", b.lower.len()));
            lens.push(("band upper", b.upper.len()));
        }
        for (what, found) in lens {
            if found != n {
                return Err(PlotError::LengthMismatch {
                    chart: title.to_string(),
                    series: name.to_string(),
                    what,
                    times: n,
                    found,
                });
            }
        }
        let same_times = checked_times
            .is_some_and(|c| std::ptr::eq(c.as_ptr(), s.times.as_ptr()) && c.len() == n);
        if !same_times {
            check_finite(title, name, "time", &s.times)?;
        }
        check_finite(title, name, "value", &s.values)?;
        if let Some(b) = &s.band {
            check_finite(title, name, "band lower", &b.lower)?;
            check_finite(title, name, "band upper", &b.upper)?;
        }
        if let Some(i) = (!same_times)
            .then(|| s.times.windows(2).position(|w| w[1] < w[0]))
            .flatten()
        {
            return Err(PlotError::TimesDecreasing {
                chart: title.to_string(),
                series: name.to_string(),
                index: i + 1,
                time: s.times[i + 1],
                previous: s.times[i],
            });
        }
        checked_times = Some(&s.times);
        if s.unit != first.unit {
            return Err(PlotError::MixedUnits {
                chart: title.to_string(),
                series: name.to_string(),
                unit: s.unit.clone(),
                expected: first.unit.clone(),
            });
        }
    }
    Ok(())
}

/// Markers at finite points, windows and levels with finite ends in order.
fn check_annotations(chart: &Chart) -> Result<(), PlotError> {
    let title = chart.title.as_str();
    for m in &chart.markers {
        if !m.x.is_finite() || !m.y.is_finite() {
            return Err(PlotError::BadAnnotation {
                chart: title.to_string(),
                what: "marker",
                label: m.label.clone(),
                why: "a coordinate is not finite",
            });
        }
    }
    for w in &chart.windows {
        let why = if !w.t1.is_finite() || !w.t2.is_finite() {
            Some("an end is not finite")
        } else if w.t2 < w.t1 {
            Some("it ends before it starts")
        } else {
            None
        };
        if let Some(why) = why {
            return Err(PlotError::BadAnnotation {
                chart: title.to_string(),
                what: "window",
                label: w.label.clone(),
                why,
            });
        }
    }
    for l in &chart.levels {
        let why = if !l.lo.is_finite() || !l.hi.is_finite() {
            Some("a value is not finite")
        } else if l.hi < l.lo {
            Some("its upper end is below its lower end")
        } else {
            None
        };
        if let Some(why) = why {
            return Err(PlotError::BadAnnotation {
                chart: title.to_string(),
                what: "level",
                label: l.label.clone(),
                why,
            });
        }
    }
    Ok(())
}

/// Time range: as asked, or the samples' extent (the series checked
/// non-empty and sorted).
fn x_range(chart: &Chart) -> Result<(f64, f64), PlotError> {
    Ok(match chart.x_range {
        Some((lo, hi)) => {
            check_range(&chart.title, "x", lo, hi)?;
            (lo, hi)
        }
        None => {
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for s in &chart.series {
                // Non-empty and sorted, checked above.
                if let (Some(&a), Some(&b)) = (s.times.first(), s.times.last()) {
                    lo = lo.min(a);
                    hi = hi.max(b);
                }
            }
            if hi > lo {
                (lo, hi)
            } else {
                // All samples at one instant: a span of one millisecond
                // round it, so it can still be seen.
                (lo - 5e-4, hi + 5e-4)
            }
        }
    })
}

/// Value extent of what falls in the time range `x_lo..x_hi`: the series
/// and their bands, the markers in it, the reference levels (on a log
/// axis, only what lies above zero).
fn value_extent(chart: &Chart, x_lo: f64, x_hi: f64, log: bool) -> Result<(f64, f64), PlotError> {
    let title = chart.title.as_str();
    let mut v_lo = f64::INFINITY;
    let mut v_hi = f64::NEG_INFINITY;
    let mut any = false;
    for s in &chart.series {
        let r = decimate::in_range(&s.times, x_lo, x_hi);
        if r.is_empty() {
            continue;
        }
        any = true;
        let mut positive = false;
        let mut take = |xs: &[f64]| {
            for &v in xs.get(r.clone()).unwrap_or(&[]) {
                if log && v <= 0.0 {
                    continue;
                }
                positive = true;
                v_lo = v_lo.min(v);
                v_hi = v_hi.max(v);
            }
        };
        take(&s.values);
        if let Some(b) = &s.band {
            take(&b.lower);
            take(&b.upper);
        }
        if log && !positive {
            return Err(PlotError::NoPositiveValue {
                chart: title.to_string(),
                series: s.label.clone(),
            });
        }
    }
    if !any {
        return Err(PlotError::NoDataInRange {
            chart: title.to_string(),
            lo: x_lo,
            hi: x_hi,
        });
    }
    for m in &chart.markers {
        if m.x >= x_lo && m.x <= x_hi && (!log || m.y > 0.0) {
            v_lo = v_lo.min(m.y);
            v_hi = v_hi.max(m.y);
        }
    }
    // A reference level is part of what the reader compares: keep it in
    // view (on a log axis, the ends above zero).
    for l in &chart.levels {
        for v in [l.lo, l.hi] {
            if !log || v > 0.0 {
                v_lo = v_lo.min(v);
                v_hi = v_hi.max(v);
            }
        }
    }
    Ok((v_lo, v_hi))
}

/// The y range: as asked (a log axis' above zero), or the values' extent
/// `v_lo..v_hi` padded (with room above for markers' labels), or on a log
/// axis the decades round it.
fn y_spec(chart: &Chart, log: bool, v_lo: f64, v_hi: f64) -> Result<YSpec, PlotError> {
    let title = chart.title.as_str();
    Ok(match (chart.y_range, log) {
        (Some((lo, hi)), false) => {
            check_range(title, "y", lo, hi)?;
            YSpec::Linear(lo, hi)
        }
        (Some((lo, hi)), true) => {
            check_range(title, "y", lo, hi)?;
            if lo <= 0.0 {
                return Err(PlotError::BadRange {
                    chart: title.to_string(),
                    axis: "y",
                    lo,
                    hi,
                    why: "a log axis needs a lower end above zero",
                });
            }
            let (lo, hi) = (lo.log10(), hi.log10());
            YSpec::Log {
                lo_dec: lo.floor() as i32,
                hi_dec: (hi.ceil() as i32).max(lo.floor() as i32 + 1),
                lo,
                hi,
            }
        }
        (None, false) => {
            let span = v_hi - v_lo;
            let pad = if span > 0.0 {
                span * Y_PAD
            } else {
                // A constant: a unit either side, or a tenth of its size.
                (v_hi.abs() * 0.1).max(1.0)
            };
            // A marker's label goes above its point; a peak marker is at
            // the top, so make room there.
            let top = if chart.markers.is_empty() {
                pad
            } else {
                pad.max(span * MARKER_HEADROOM)
            };
            YSpec::Linear(v_lo - pad, v_hi + top)
        }
        (None, true) => {
            let lo = v_lo.log10().floor() as i32;
            let hi = (v_hi.log10().ceil() as i32).max(lo + 1);
            YSpec::Log {
                lo_dec: lo,
                hi_dec: hi,
                lo: f64::from(lo),
                hi: f64::from(hi),
            }
        }
    })
}

/// Each series' colour: its own, or the palette's next.
fn series_colors(chart: &Chart) -> Vec<Rgb> {
    let mut next = 0;
    chart
        .series
        .iter()
        .map(|s| {
            s.color.unwrap_or_else(|| {
                let c = PALETTE[next % PALETTE.len()];
                next += 1;
                c
            })
        })
        .collect()
}
