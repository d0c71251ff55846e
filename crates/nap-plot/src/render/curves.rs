//! The curves: each series decimated per pixel column (module `decimate`),
//! cut where it leaves the plot and comes back, drawn in its colour and
//! width; and the pixels they pass through, which marker labels avoid.

use super::axes::{Plot, View};
use super::prepare::{map_y, Prepared};
use super::style::{draw_err, rgb, CURVE_WIDTH, MAX_CURVE_WIDTH};
use crate::decimate;
use crate::PlotError;
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;

/// Draws every series over the plot's `columns` pixel columns; returns the
/// pixels (relative to the chart's area, whose origin is `base`) that the
/// curves pass through when the chart has markers to place, else none.
pub(super) fn draw_curves(
    cc: &mut Plot,
    p: &Prepared,
    view: View,
    columns: usize,
    base: (i32, i32),
) -> Result<Vec<(i32, i32)>, PlotError> {
    let chart = p.chart;
    // Pixels the curves pass through, where marker labels had better not go.
    let mut curve_px: Vec<(i32, i32)> = Vec::new();
    for (s, &c) in chart.series.iter().zip(&p.colors) {
        let log = p.log;
        let lines = decimate::polylines(&s.times, &s.values, view.x_lo, view.x_hi, columns, |v| {
            map_y(log, v)
        });
        // At most a tenth of the plot's height: a width is a style, not a
        // way to paint the plot over.
        let width = s.width.unwrap_or(CURVE_WIDTH).clamp(1, MAX_CURVE_WIDTH);
        let style = rgb(c).stroke_width(width);
        for line in &lines {
            for piece in clip_y(line, view.y_lo, view.y_hi) {
                if !chart.markers.is_empty() {
                    curve_pixels(cc, &piece, base, &mut curve_px);
                }
                if piece.len() == 1 {
                    cc.draw_series(std::iter::once(Circle::new(
                        piece[0],
                        width + 1,
                        rgb(c).filled(),
                    )))
                    .map_err(draw_err)?;
                } else {
                    cc.draw_series(std::iter::once(PathElement::new(piece, style)))
                        .map_err(draw_err)?;
                }
            }
        }
    }
    Ok(curve_px)
}

/// Cuts a polyline to the band `lo..=hi` of the drawn y coordinate (the x
/// coordinates are inside the plot already). plotters would clamp a point
/// outside the plot to its edge, drawing a false flat line along the frame;
/// cutting shows where the curve leaves the plot and where it comes back.
fn clip_y(line: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    if line.len() == 1 {
        if line[0].1 >= lo && line[0].1 <= hi {
            out.push(line.to_vec());
        }
        return out;
    }
    for w in line.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        // Liang-Barsky in y alone: the parameter interval of the segment
        // inside lo..hi.
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let dy = y1 - y0;
        if dy == 0.0 {
            if y0 < lo || y0 > hi {
                t0 = 1.0;
                t1 = 0.0;
            }
        } else {
            let (a, b) = ((lo - y0) / dy, (hi - y0) / dy);
            let (a, b) = if a < b { (a, b) } else { (b, a) };
            t0 = t0.max(a);
            t1 = t1.min(b);
        }
        if t0 > t1 {
            if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            continue;
        }
        // The ends themselves where the segment is not cut, so that the
        // next segment starts exactly where this one ended.
        let at = |t: f64| {
            if t <= 0.0 {
                (x0, y0)
            } else if t >= 1.0 {
                (x1, y1)
            } else {
                (x0 + (x1 - x0) * t, (y0 + dy * t).clamp(lo, hi))
            }
        };
        let (p, q) = (at(t0), at(t1));
        if cur.last() != Some(&p) {
            if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            cur.push(p);
        }
        cur.push(q);
        if t1 < 1.0 {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Appends the pixels (relative to the chart's area, whose origin is
/// `base`) that the polyline `piece` passes through, one every few pixels
/// along each segment.
fn curve_pixels<X: Ranged<ValueType = f64>, Y: Ranged<ValueType = f64>>(
    cc: &ChartContext<SVGBackend, Cartesian2d<X, Y>>,
    piece: &[(f64, f64)],
    base: (i32, i32),
    out: &mut Vec<(i32, i32)>,
) {
    /// Spacing of the points along a segment, pixels.
    const STEP: f64 = 3.0;
    let px: Vec<(i32, i32)> = piece
        .iter()
        .map(|p| {
            let (x, y) = cc.backend_coord(p);
            (x - base.0, y - base.1)
        })
        .collect();
    if let [only] = px.as_slice() {
        out.push(*only);
    }
    for w in px.windows(2) {
        let (dx, dy) = (f64::from(w[1].0 - w[0].0), f64::from(w[1].1 - w[0].1));
        let n = (dx.hypot(dy) / STEP).ceil().max(1.0) as i32;
        for k in 0..n {
            let f = f64::from(k) / f64::from(n);
            out.push((
                w[0].0 + (dx * f).round() as i32,
                w[0].1 + (dy * f).round() as i32,
            ));
        }
    }
    if let Some(&last) = px.last() {
        out.push(last);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_cuts_where_the_curve_leaves_and_returns() {
        let line = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0)];
        let pieces = clip_y(&line, -1.0, 1.0);
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0], vec![(0.0, 0.0), (0.5, 1.0)]);
        assert_eq!(pieces[1], vec![(1.5, 1.0), (2.0, 0.0)]);
        // Wholly inside: unchanged, one piece.
        let inside = [(0.0, 0.1), (1.0, 0.2), (2.0, -0.3)];
        assert_eq!(clip_y(&inside, -1.0, 1.0), vec![inside.to_vec()]);
        // Wholly outside: nothing.
        assert!(clip_y(&[(0.0, 5.0), (1.0, 6.0)], -1.0, 1.0).is_empty());
    }
}
