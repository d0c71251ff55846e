//! The plot's coordinates and what frames them: our ticks as a plotters
//! axis ([`Ticked`]), the mesh with its labels and axis names, and the
//! frame round the plot.

use super::prepare::Prepared;
use super::style::{
    draw_err, font, DESC_SIZE, FRAME_WIDTH, GRID, MARGIN, MARGIN_RIGHT, MINOR_GRID, TICK_MARK,
    TICK_SIZE, X_DESC, X_LABEL_AREA,
};
use crate::ticks::Axis;
use crate::PlotError;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::Shift;
use plotters::prelude::*;

/// A plotters axis with our ticks. plotters' own key-point wrapper does not
/// accept a label formatter for f64 axes, so this is the small adapter.
pub(super) struct Ticked {
    lo: f64,
    hi: f64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ticked {
    fn new(a: &Axis) -> Ticked {
        Ticked {
            lo: a.lo,
            hi: a.hi,
            bold: a.ticks.clone(),
            light: a.minor.clone(),
        }
    }
}

impl Ranged for Ticked {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    /// Linear map to the nearest whole pixel (`lo < hi`, checked by
    /// `prepare`).
    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let f = (v - self.lo) / (self.hi - self.lo);
        let px = f64::from(limit.0) + f * f64::from(limit.1 - limit.0);
        // Far outside values saturate; `as` saturates and maps NaN to 0.
        px.round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// A chart's plot: its area in drawn coordinates (time, and y as drawn:
/// the log10 of the value on a log axis).
pub(super) type Plot<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<Ticked, Ticked>>;

/// The drawn ranges of a plot: its axes' ends.
#[derive(Debug, Clone, Copy)]
pub(super) struct View {
    pub(super) x_lo: f64,
    pub(super) x_hi: f64,
    pub(super) y_lo: f64,
    pub(super) y_hi: f64,
}

impl View {
    /// The ranges of the axes `x` and `y`.
    pub(super) fn of(x: &Axis, y: &Axis) -> View {
        View {
            x_lo: x.lo,
            x_hi: x.hi,
            y_lo: y.lo,
            y_hi: y.hi,
        }
    }
}

/// The plot in `area` below `top`, right of a y label area `y_area` wide,
/// with its mesh drawn: grid lines at the ticks, the tick labels, the axis
/// names (the y axis' with the chart's unit).
pub(super) fn draw_axes<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    p: &Prepared,
    (x_axis, y_axis): (&Axis, &Axis),
    top: i32,
    y_area: i32,
) -> Result<Plot<'a, 'b>, PlotError> {
    let chart = p.chart;
    let mut cc = ChartBuilder::on(area)
        .margin_top(top)
        .margin_left(MARGIN)
        .margin_right(MARGIN_RIGHT)
        .margin_bottom(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(y_area)
        .build_cartesian_2d(Ticked::new(x_axis), Ticked::new(y_axis))
        .map_err(draw_err)?;
    let x_fmt = |v: &f64| x_axis.label_of(*v);
    let y_fmt = |v: &f64| y_axis.label_of(*v);
    let y_desc = if p.unit.is_empty() {
        chart.quantity.clone()
    } else {
        format!("{} [{}]", chart.quantity, p.unit)
    };
    cc.configure_mesh()
        .x_desc(X_DESC)
        .y_desc(y_desc)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(font(TICK_SIZE).color(&BLACK))
        .axis_desc_style(font(DESC_SIZE).color(&BLACK))
        .bold_line_style(GRID.stroke_width(1))
        .light_line_style(MINOR_GRID.stroke_width(1))
        .axis_style(BLACK.stroke_width(1))
        .set_all_tick_mark_size(TICK_MARK)
        .draw()
        .map_err(draw_err)?;
    Ok(cc)
}

/// The frame round the plot, drawn on top of the curves so that a curve
/// running along an edge does not hide it.
pub(super) fn draw_frame(cc: &mut Plot, v: View) -> Result<(), PlotError> {
    let View {
        x_lo,
        x_hi,
        y_lo,
        y_hi,
    } = v;
    // (A closed path, not a rectangle: plotters' SVG backend leaves the
    // stroke width off an unfilled rect. The path starts and ends mid-edge,
    // so every corner is a join and none is a cap with a missing pixel.)
    let x_mid = 0.5 * (x_lo + x_hi);
    cc.draw_series(std::iter::once(PathElement::new(
        vec![
            (x_mid, y_lo),
            (x_hi, y_lo),
            (x_hi, y_hi),
            (x_lo, y_hi),
            (x_lo, y_lo),
            (x_mid, y_lo),
        ],
        BLACK.stroke_width(FRAME_WIDTH),
    )))
    .map_err(draw_err)?;
    Ok(())
}
