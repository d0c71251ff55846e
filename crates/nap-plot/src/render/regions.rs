//! What is shaded under the curves: the time windows (a HIC window), each
//! series' band, and the reference levels (a dashed line, or a band between
//! two dashed lines), in that order, so that the data stays on top.

use super::axes::{Plot, View};
use super::prepare::Prepared;
use super::style::{dashes, draw_err, rgb, BAND_ALPHA, LEVEL_ALPHA, LEVEL_COLOR, WINDOW_ALPHA};
use crate::decimate;
use crate::model::WINDOW_COLOR;
use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Each window, shaded over the plot's height where it meets the time
/// range.
pub(super) fn draw_windows(cc: &mut Plot, p: &Prepared, v: View) -> Result<(), PlotError> {
    for win in &p.chart.windows {
        let (a, b) = (win.t1.max(v.x_lo), win.t2.min(v.x_hi));
        if a <= b {
            let c = rgb(win.color.unwrap_or(WINDOW_COLOR));
            cc.draw_series(std::iter::once(Rectangle::new(
                [(a, v.y_lo), (b, v.y_hi)],
                c.mix(WINDOW_ALPHA).filled(),
            )))
            .map_err(draw_err)?;
        }
    }
    Ok(())
}

/// Each series' band, between its lower and upper envelopes over the
/// plot's `columns` pixel columns.
pub(super) fn draw_bands(
    cc: &mut Plot,
    p: &Prepared,
    v: View,
    columns: usize,
) -> Result<(), PlotError> {
    let View {
        x_lo,
        x_hi,
        y_lo,
        y_hi,
    } = v;
    for (s, &c) in p.chart.series.iter().zip(&p.colors) {
        let Some(b) = &s.band else { continue };
        let upper = decimate::envelope(&s.times, &b.upper, x_lo, x_hi, columns, f64::max);
        let lower = decimate::envelope(&s.times, &b.lower, x_lo, x_hi, columns, f64::min);
        // A value a log axis cannot place sits on the axis' floor: the band
        // then reaches down to the bottom of the plot, which is what "at or
        // below zero" looks like there.
        let place = |v: f64| p.map_y(v).unwrap_or(y_lo).clamp(y_lo, y_hi);
        let poly: Vec<(f64, f64)> = upper
            .iter()
            .map(|&(t, v)| (t, place(v)))
            .chain(lower.iter().rev().map(|&(t, v)| (t, place(v))))
            .collect();
        if poly.len() >= 3 {
            cc.draw_series(std::iter::once(Polygon::new(
                poly,
                rgb(c).mix(BAND_ALPHA).filled(),
            )))
            .map_err(draw_err)?;
        }
    }
    Ok(())
}

/// Each reference level inside the plot's y range: a band's fill, then
/// its dashed line(s), which are left off where they would lie on the
/// frame.
pub(super) fn draw_levels(
    area: &DrawingArea<SVGBackend, Shift>,
    cc: &mut Plot,
    p: &Prepared,
    v: View,
) -> Result<(), PlotError> {
    let View {
        x_lo,
        x_hi,
        y_lo,
        y_hi,
    } = v;
    let (px_range, py_range) = cc.plotting_area().get_pixel_range();
    let base0 = area.get_base_pixel();
    let (left, right) = (px_range.start - base0.0, px_range.end - 1 - base0.0);
    for l in &p.chart.levels {
        let (Some(lo), Some(hi)) = (p.map_y(l.lo), p.map_y(l.hi)) else {
            continue;
        };
        let (lo, hi) = (lo.max(y_lo), hi.min(y_hi));
        if lo > hi {
            continue;
        }
        if hi > lo {
            cc.draw_series(std::iter::once(Rectangle::new(
                [(x_lo, lo), (x_hi, hi)],
                rgb(LEVEL_COLOR).mix(LEVEL_ALPHA).filled(),
            )))
            .map_err(draw_err)?;
        }
        for v in if hi > lo { vec![lo, hi] } else { vec![lo] } {
            let y = cc.backend_coord(&(x_lo, v)).1 - base0.1;
            // Not on the frame itself, where the dashes would vanish.
            if y > py_range.start - base0.1 && y < py_range.end - 1 - base0.1 {
                dashes(area, left, right, y, LEVEL_COLOR)?;
            }
        }
    }
    Ok(())
}
