//! One chart drawn in its area, as planned, bottom to top: the title, the
//! legend, the axes, the windows, bands and levels, the curves, the frame,
//! the markers and their labels.

use super::axes::{draw_axes, draw_frame, View};
use super::curves::draw_curves;
use super::labels::draw_markers;
use super::layout::Plan;
use super::legend::draw_legend;
use super::prepare::Prepared;
use super::regions::{draw_bands, draw_levels, draw_windows};
use super::style::{draw_err, font, LEGEND_ROW, MARGIN, TITLE_HEIGHT, TITLE_SIZE, TITLE_TOP};
use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Draws a prepared chart filling `area` as planned, with room for at least
/// `min_rows` legend rows (the panels of a page row share one height, so
/// their plots line up).
pub(super) fn draw_chart(
    area: &DrawingArea<SVGBackend, Shift>,
    p: &Prepared,
    plan: Plan,
    min_rows: i32,
) -> Result<(), PlotError> {
    let chart = p.chart;
    let w = area.dim_in_pixel().0 as i32;
    let Plan {
        x_axis,
        y_axis,
        y_area,
        legend,
        rows,
    } = plan;
    let plot_left = MARGIN + y_area;
    let legend_top = TITLE_TOP + TITLE_HEIGHT + 4;
    let top = legend_top + rows.max(min_rows) * LEGEND_ROW + 8;

    area.draw_text(
        &chart.title,
        &font(TITLE_SIZE)
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top)),
        (w / 2, TITLE_TOP),
    )
    .map_err(draw_err)?;
    draw_legend(area, &legend, plot_left, legend_top)?;

    let mut cc = draw_axes(area, p, (&x_axis, &y_axis), top, y_area)?;
    let view = View::of(&x_axis, &y_axis);
    let columns = cc.plotting_area().get_pixel_range().0.len().max(1);
    draw_windows(&mut cc, p, view)?;
    draw_bands(&mut cc, p, view, columns)?;
    // Reference levels under the curves, so the data stays on top.
    draw_levels(area, &mut cc, p, view)?;
    let curve_px = draw_curves(&mut cc, p, view, columns, area.get_base_pixel())?;
    draw_frame(&mut cc, view)?;
    draw_markers(area, &cc, p, view, &curve_px)
}
