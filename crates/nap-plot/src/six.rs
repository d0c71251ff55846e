//! The standard six-panel page of a test, and napinj's summary row.
//!
//! Panels, row by row (3 rows of 2):
//!
//! 1. linear acceleration x, 2. y, 3. z (g), each on its own scale so a
//!    small component is not flattened by the large one;
//! 4. the resultant linear acceleration (g), with napinj's HIC36 and HIC15
//!    windows shaded and its peak marked, when a summary is given;
//! 5. angular acceleration x, y, z and resultant (rad/s²), peak marked;
//! 6. angular velocity x, y, z and resultant (rad/s), peak marked.
//!
//! The axes are SAE J211's head axes, as napinj reports them (docs/CRITERIA.md,
//! "Head frame"); the resultant is the Euclidean norm of the three components
//! at each sample, the quantity HIC is computed from (FMVSS 208, S6.2).
//!
//! [`add_bands`] shades a band (value +- k sd, docs/UNCERTAINTY.md) round each
//! component that has one; the resultants get none: a trace with bands carries
//! no standard deviation of a norm, and one made up from the components' would
//! need their correlations, which the file does not hold.

use nap_core::criteria::{COLUMNS, VALUES};
use std::borrow::Cow;

use crate::model::{Band, Chart, Marker, Page, Rgb, Series, Svg, Window, PALETTE, PANEL_SIZE};
use crate::render::page_svg;
use crate::ticks::sig4;
use crate::PlotError;

/// Colour of every x component.
pub const X_COLOR: Rgb = PALETTE[0];
/// Colour of every y component.
pub const Y_COLOR: Rgb = PALETTE[1];
/// Colour of every z component.
pub const Z_COLOR: Rgb = PALETTE[2];
/// Colour of every resultant.
pub const RESULTANT_COLOR: Rgb = PALETTE[6];
/// Fill of the HIC15 window.
pub const HIC15_COLOR: Rgb = PALETTE[4];
/// Fill of the HIC36 window.
pub const HIC36_COLOR: Rgb = PALETTE[5];

/// Unit of linear acceleration in trace files and on the page.
pub const UNIT_G: &str = "g";
/// Unit of angular acceleration.
pub const UNIT_ANGULAR_ACC: &str = "rad/s²";
/// Unit of angular velocity.
pub const UNIT_ANGULAR_VEL: &str = "rad/s";

/// The columns of napinj's summary row (docs/CRITERIA.md, "The summary")
/// with their units, as the HTML table heads them ("" for a number without a unit): `record`, then nap-core's
/// summary columns.
pub const SUMMARY_COLUMNS: [(&str, &str); VALUES + 1] = {
    let mut out = [("record", ""); VALUES + 1];
    let mut i = 0;
    while i < VALUES {
        out[i + 1] = (COLUMNS[i].name, COLUMNS[i].unit.pretty());
        i += 1;
    }
    out
};

/// napinj's summary of one record (`nap_core::criteria`, read from its CSV
/// by `nap_io::summary`): HIC from the resultant in g with its window in s,
/// peaks in g, rad/s² and rad/s with their times in s, BrIC and DAMAGE. A
/// criterion that was not computed is NaN: the table leaves its cell empty
/// and the page draws no window or marker for it.
pub use nap_core::criteria::Summary;

/// The traces of one test at common times: linear acceleration in g,
/// angular acceleration in rad/s², angular velocity in rad/s, each x, y, z.
#[derive(Debug, Clone, Copy)]
pub struct TestTraces<'a> {
    /// Page title (the record's name or header).
    pub title: &'a str,
    /// Sample times in s.
    pub times: &'a [f64],
    /// Linear acceleration x, y, z in g.
    pub linear_g: [&'a [f64]; 3],
    /// Angular acceleration x, y, z in rad/s².
    pub angular_acc: [&'a [f64]; 3],
    /// Angular velocity x, y, z in rad/s.
    pub angular_vel: [&'a [f64]; 3],
}

/// Norm of three components, sample by sample.
fn resultant(c: [&[f64]; 3]) -> Vec<f64> {
    c[0].iter()
        .zip(c[1])
        .zip(c[2])
        .map(|((x, y), z)| (x * x + y * y + z * z).sqrt())
        .collect()
}

const AXES: [(&str, Rgb); 3] = [("x", X_COLOR), ("y", Y_COLOR), ("z", Z_COLOR)];

fn component<'a>(label: &str, unit: &str, times: &'a [f64], v: &'a [f64], c: Rgb) -> Series<'a> {
    Series::new(label, unit, times, v).with_color(c)
}

fn resultant_series<'a>(unit: &str, times: &'a [f64], v: Vec<f64>) -> Series<'a> {
    Series {
        label: "resultant".to_string(),
        unit: unit.to_string(),
        times: Cow::Borrowed(times),
        values: Cow::Owned(v),
        band: None,
        color: Some(RESULTANT_COLOR),
        width: None,
    }
}

/// A peak marker, if the summary has the peak.
fn peak(value: f64, t: f64, unit: &str) -> Option<Marker> {
    (value.is_finite() && t.is_finite()).then(|| Marker {
        x: t,
        y: value,
        label: format!("peak {} {unit} at {} s", sig4(value), sig4(t)),
    })
}

/// A HIC window, if the summary has it.
fn hic_window(name: &str, hic: f64, t1: f64, t2: f64, color: Rgb) -> Option<Window> {
    (hic.is_finite() && t1.is_finite() && t2.is_finite() && t2 >= t1).then(|| Window {
        t1,
        t2,
        label: format!("{name} {} ({}–{} s)", sig4(hic), sig4(t1), sig4(t2)),
        color: Some(color),
    })
}

/// The six-panel page of a test (module docs), annotated from `summary`
/// when given.
pub fn six_panel<'a>(t: &TestTraces<'a>, summary: Option<&Summary>) -> Result<Page<'a>, PlotError> {
    let n = t.times.len();
    let named = [
        ("linear x", t.linear_g[0]),
        ("linear y", t.linear_g[1]),
        ("linear z", t.linear_g[2]),
        ("angular acceleration x", t.angular_acc[0]),
        ("angular acceleration y", t.angular_acc[1]),
        ("angular acceleration z", t.angular_acc[2]),
        ("angular velocity x", t.angular_vel[0]),
        ("angular velocity y", t.angular_vel[1]),
        ("angular velocity z", t.angular_vel[2]),
    ];
    for (trace, v) in named {
        if v.len() != n {
            return Err(PlotError::TraceLength {
                test: t.title.to_string(),
                trace,
                times: n,
                found: v.len(),
            });
        }
    }
    let mut charts = Vec::with_capacity(6);
    for (i, (axis, color)) in AXES.iter().enumerate() {
        charts.push(
            Chart::new(format!("Linear acceleration {axis}"), "Linear acceleration")
                .with_series(component(axis, UNIT_G, t.times, t.linear_g[i], *color)),
        );
    }
    let mut res = Chart::new("Resultant linear acceleration", "Linear acceleration")
        .with_series(resultant_series(UNIT_G, t.times, resultant(t.linear_g)));
    let mut acc = Chart::new("Angular acceleration", "Angular acceleration");
    let mut vel = Chart::new("Angular velocity", "Angular velocity");
    for (i, (axis, color)) in AXES.iter().enumerate() {
        acc = acc.with_series(component(
            axis,
            UNIT_ANGULAR_ACC,
            t.times,
            t.angular_acc[i],
            *color,
        ));
        vel = vel.with_series(component(
            axis,
            UNIT_ANGULAR_VEL,
            t.times,
            t.angular_vel[i],
            *color,
        ));
    }
    acc = acc.with_series(resultant_series(
        UNIT_ANGULAR_ACC,
        t.times,
        resultant(t.angular_acc),
    ));
    vel = vel.with_series(resultant_series(
        UNIT_ANGULAR_VEL,
        t.times,
        resultant(t.angular_vel),
    ));
    if let Some(s) = summary {
        // HIC36 first, so the (usually shorter) HIC15 window is drawn over it.
        res.windows.extend(hic_window(
            "HIC36",
            s.hic36,
            s.hic36_t1,
            s.hic36_t2,
            HIC36_COLOR,
        ));
        res.windows.extend(hic_window(
            "HIC15",
            s.hic15,
            s.hic15_t1,
            s.hic15_t2,
            HIC15_COLOR,
        ));
        res.markers.extend(peak(s.a_peak_g, s.a_peak_t, UNIT_G));
        acc.markers
            .extend(peak(s.wdot_peak, s.wdot_peak_t, UNIT_ANGULAR_ACC));
        vel.markers
            .extend(peak(s.w_peak, s.w_peak_t, UNIT_ANGULAR_VEL));
    }
    charts.push(res);
    charts.push(acc);
    charts.push(vel);
    Ok(Page {
        title: t.title.to_string(),
        columns: 2,
        panel: PANEL_SIZE,
        charts,
    })
}

/// Bands round the components of a test's page, each at the page's times;
/// none where a component has no band.
#[derive(Debug, Clone, Default)]
pub struct TestBands<'a> {
    /// Linear acceleration x, y, z, in g.
    pub linear_g: [Option<Band<'a>>; 3],
    /// Angular acceleration x, y, z, in rad/s².
    pub angular_acc: [Option<Band<'a>>; 3],
    /// Angular velocity x, y, z, in rad/s.
    pub angular_vel: [Option<Band<'a>>; 3],
}

/// Puts `bands` on the components of `page`, a page made by [`six_panel`]
/// (module docs: panels 1-3 hold one component each, panels 5 and 6 the
/// three components before the resultant). The resultants get none.
pub fn add_bands<'a>(page: &mut Page<'a>, bands: TestBands<'a>) {
    let TestBands {
        linear_g,
        angular_acc,
        angular_vel,
    } = bands;
    // (panel, series) of each component, in TestBands' order.
    let slots = [
        (0, 0),
        (1, 0),
        (2, 0),
        (4, 0),
        (4, 1),
        (4, 2),
        (5, 0),
        (5, 1),
        (5, 2),
    ];
    let all = linear_g.into_iter().chain(angular_acc).chain(angular_vel);
    for ((panel, series), band) in slots.into_iter().zip(all) {
        let target = page
            .charts
            .get_mut(panel)
            .and_then(|c| c.series.get_mut(series));
        if let (Some(s), Some(b)) = (target, band) {
            s.band = Some(b);
        }
    }
}

/// [`six_panel`] drawn as one SVG.
pub fn six_panel_svg(t: &TestTraces, summary: Option<&Summary>) -> Result<Svg, PlotError> {
    page_svg(&six_panel(t, summary)?)
}
