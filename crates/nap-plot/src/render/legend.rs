//! The legend: a row (or rows) between the title and the plot, outside the
//! data so that it never hides a peak; one entry per series, labelled band,
//! window and level, each a swatch and its text.

use super::prepare::Prepared;
use super::style::{
    dashes, draw_err, font, rgb, text_size, BAND_ALPHA, CURVE_WIDTH, LEGEND_GAP, LEGEND_ROW,
    LEGEND_SIZE, LEGEND_SPACING, LEGEND_SWATCH, LEVEL_ALPHA, LEVEL_COLOR, MAX_CURVE_WIDTH,
    WINDOW_ALPHA,
};
use crate::model::{Rgb, WINDOW_COLOR};
use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A placed legend entry: x offset from the plot's left, row, swatch, text.
pub(super) type LegendEntry<'t> = (i32, i32, Swatch, &'t str);

/// What a legend entry shows before its text.
pub(super) enum Swatch {
    /// A line of the curve's colour and width.
    Line(Rgb, u32),
    Fill(Rgb, f64),
    /// A dashed line (a reference level).
    Dash(Rgb),
    /// A translucent fill between dashed edges (a reference band).
    Band(Rgb, f64),
}

/// The legend's entries, in order: each series (and its band, if
/// labelled), each window, each level. A lone curve with nothing else needs
/// none: the title says what it is.
pub(super) fn legend_entries<'c>(p: &Prepared<'c, '_>) -> Vec<(Swatch, &'c str)> {
    let chart = p.chart;
    let mut entries = Vec::new();
    let lone = chart.series.len() == 1
        && chart.windows.is_empty()
        && chart.levels.is_empty()
        && chart
            .series
            .iter()
            .all(|s| s.band.as_ref().and_then(|b| b.label.as_ref()).is_none());
    for (s, &c) in chart.series.iter().zip(&p.colors) {
        // The swatch as wide as the curve (3 at least, to show its colour).
        let w = s.width.unwrap_or(CURVE_WIDTH).clamp(3, MAX_CURVE_WIDTH);
        entries.push((Swatch::Line(c, w), s.label.as_str()));
        if let Some(label) = s.band.as_ref().and_then(|b| b.label.as_deref()) {
            entries.push((Swatch::Fill(c, BAND_ALPHA), label));
        }
    }
    for win in &chart.windows {
        entries.push((
            Swatch::Fill(win.color.unwrap_or(WINDOW_COLOR), WINDOW_ALPHA),
            win.label.as_str(),
        ));
    }
    for l in &chart.levels {
        let sw = if l.hi > l.lo {
            Swatch::Band(LEVEL_COLOR, LEVEL_ALPHA)
        } else {
            Swatch::Dash(LEVEL_COLOR)
        };
        entries.push((sw, l.label.as_str()));
    }
    if lone {
        entries.clear();
    }
    entries
}

/// Legend entries laid out in rows that fit `width`: (x offset, row, swatch,
/// text) per entry, and the number of rows.
pub(super) fn legend_layout<'t>(
    area: &DrawingArea<SVGBackend, Shift>,
    entries: Vec<(Swatch, &'t str)>,
    width: i32,
) -> Result<(Vec<LegendEntry<'t>>, i32), PlotError> {
    let mut out = Vec::new();
    let (mut x, mut row) = (0, 0);
    for (sw, text) in entries {
        let (tw, _) = text_size(area, text, LEGEND_SIZE)?;
        let w = LEGEND_SWATCH + LEGEND_GAP + tw;
        if x > 0 && x + w > width {
            x = 0;
            row += 1;
        }
        out.push((x, row, sw, text));
        x += w + LEGEND_SPACING;
    }
    let rows = if out.is_empty() { 0 } else { row + 1 };
    Ok((out, rows))
}

/// Draws the laid-out `legend` from `plot_left`, its first row at
/// `legend_top`.
pub(super) fn draw_legend(
    area: &DrawingArea<SVGBackend, Shift>,
    legend: &[LegendEntry],
    plot_left: i32,
    legend_top: i32,
) -> Result<(), PlotError> {
    let legend_style = font(LEGEND_SIZE)
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (x, row, sw, text) in legend {
        let x = plot_left + x;
        let y = legend_top + row * LEGEND_ROW + LEGEND_ROW / 2;
        match sw {
            Swatch::Line(c, w) => area
                .draw(&PathElement::new(
                    vec![(x, y), (x + LEGEND_SWATCH, y)],
                    rgb(*c).stroke_width(*w),
                ))
                .map_err(draw_err)?,
            Swatch::Fill(c, alpha) => area
                .draw(&Rectangle::new(
                    [(x, y - 7), (x + LEGEND_SWATCH, y + 7)],
                    rgb(*c).mix(*alpha).filled(),
                ))
                .map_err(draw_err)?,
            Swatch::Dash(c) => dashes(area, x, x + LEGEND_SWATCH, y, *c)?,
            Swatch::Band(c, alpha) => {
                area.draw(&Rectangle::new(
                    [(x, y - 7), (x + LEGEND_SWATCH, y + 7)],
                    rgb(*c).mix(*alpha).filled(),
                ))
                .map_err(draw_err)?;
                dashes(area, x, x + LEGEND_SWATCH, y - 7, *c)?;
                dashes(area, x, x + LEGEND_SWATCH, y + 7, *c)?;
            }
        }
        area.draw_text(text, &legend_style, (x + LEGEND_SWATCH + LEGEND_GAP, y))
            .map_err(draw_err)?;
    }
    Ok(())
}
