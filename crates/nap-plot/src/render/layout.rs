//! A chart's pixel layout in its area, before anything is drawn: the ticks
//! in proportion to the plot's size, the width of the y labels, the legend
//! in rows.

use super::legend::{legend_entries, legend_layout, LegendEntry};
use super::prepare::Prepared;
use super::style::{
    text_size, DESC_SIZE, LEGEND_ROW, MARGIN, MARGIN_RIGHT, TICK_MARK, TICK_SIZE, TITLE_HEIGHT,
    TITLE_TOP, X_LABEL_AREA,
};
use crate::ticks::{self, Axis};
use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;

/// About how many pixels between labelled ticks: room for a label of
/// "0.000" and some air on x, a comfortable grid on y.
const PX_PER_X_TICK: f64 = 90.0;
const PX_PER_Y_TICK: f64 = 50.0;

/// The pixel layout of a chart in its area.
pub(super) struct Plan<'c> {
    pub(super) x_axis: Axis,
    pub(super) y_axis: Axis,
    /// Width of the y label area.
    pub(super) y_area: i32,
    /// Legend entries.
    pub(super) legend: Vec<LegendEntry<'c>>,
    /// Rows the legend needs.
    pub(super) rows: i32,
}

/// Lays out a prepared chart in `area`: ticks, label areas and legend.
pub(super) fn plan<'c>(
    area: &DrawingArea<SVGBackend, Shift>,
    p: &Prepared<'c, '_>,
) -> Result<Plan<'c>, PlotError> {
    let chart = p.chart;
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);

    // Ticks in proportion to the plot's size. The height is known but for
    // the legend rows, which depend on the width: one row is assumed.
    let est_height = h - TITLE_TOP - TITLE_HEIGHT - LEGEND_ROW - 12 - X_LABEL_AREA - MARGIN;
    let y_axis = p.y.axis(f64::from(est_height.max(1)) / PX_PER_Y_TICK);

    // The y label area holds the widest tick label, the tick marks and the
    // rotated axis name.
    let mut widest = 0i32;
    for l in &y_axis.labels {
        widest = widest.max(text_size(area, l, TICK_SIZE)?.0);
    }
    let y_area = widest + TICK_MARK + 8 + DESC_SIZE as i32 + 12;
    let plot_left = MARGIN + y_area;
    let plot_width = w - plot_left - MARGIN_RIGHT;
    if plot_width < 50 {
        return Err(PlotError::BadLayout {
            why: format!("chart \"{}\" is too narrow for its labels", chart.title),
        });
    }
    let x_axis = ticks::linear_axis(p.x_lo, p.x_hi, f64::from(plot_width) / PX_PER_X_TICK);
    let (legend, rows) = legend_layout(area, legend_entries(p), plot_width)?;
    Ok(Plan {
        x_axis,
        y_axis,
        y_area,
        legend,
        rows,
    })
}
