//! The markers: a disc at each point in the plot, and its label in a white
//! box beside it, placed where the box stays inside the plot, covers no
//! other marker and no label placed before it, and hides the fewest curve
//! pixels ([`place_label`]); a leader joins a box that stands off to its
//! disc.

use super::axes::{Plot, View};
use super::prepare::Prepared;
use super::style::{draw_err, font, text_size, MARKER_COLOR, MARKER_SIZE};
use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Distance (pixels) from a marker's centre to its label box, and the
/// radius a marker's disc keeps clear of other labels.
const LABEL_GAP: i32 = 12;
const DISC_CLEAR: i32 = 10;
/// The cost of a label position nearer another marker than its own, in
/// hidden curve pixels: more than any box can hide.
const MISLEADING_COST: usize = 1 << 20;

/// Draws the markers inside the plot `cc` of `area` and their labels, clear
/// of the pixels `curve_px` the curves pass through where it can.
pub(super) fn draw_markers(
    area: &DrawingArea<SVGBackend, Shift>,
    cc: &Plot,
    p: &Prepared,
    v: View,
    curve_px: &[(i32, i32)],
) -> Result<(), PlotError> {
    let View {
        x_lo,
        x_hi,
        y_lo,
        y_hi,
    } = v;
    let (px, py) = cc.plotting_area().get_pixel_range();
    let base = area.get_base_pixel();
    let plot = (
        px.start - base.0,
        py.start - base.1,
        px.end - base.0,
        py.end - base.1,
    );
    let mut points = Vec::new();
    for m in &p.chart.markers {
        let Some(my) = p.map_y(m.y) else { continue };
        if m.x < x_lo || m.x > x_hi || my < y_lo || my > y_hi {
            continue;
        }
        let (bx, by) = cc.backend_coord(&(m.x, my));
        points.push((m, (bx - base.0, by - base.1)));
    }
    let mut placed: Vec<[i32; 4]> = Vec::new();
    for (m, (ax, ay)) in &points {
        let (ax, ay) = (*ax, *ay);
        area.draw(&Circle::new((ax, ay), 5, MARKER_COLOR.filled()))
            .map_err(draw_err)?;
        area.draw(&Circle::new((ax, ay), 8, MARKER_COLOR.stroke_width(2)))
            .map_err(draw_err)?;
        let (tw, th) = text_size(area, &m.label, MARKER_SIZE)?;
        let (tw, th) = (tw + 10, th + 8);
        let discs: Vec<(i32, i32)> = points.iter().map(|q| q.1).collect();
        let [x0, y0, _, _] = place_label((ax, ay), (tw, th), plot, &discs, &placed, curve_px);
        placed.push([x0, y0, x0 + tw, y0 + th]);
        // A leader from the disc's rim to the box's nearest point, so the
        // box is read as this marker's even when it stands off.
        let near = (ax.clamp(x0, x0 + tw), ay.clamp(y0, y0 + th));
        let (dx, dy) = (f64::from(near.0 - ax), f64::from(near.1 - ay));
        let d = dx.hypot(dy);
        if d > f64::from(DISC_CLEAR) {
            let f = f64::from(DISC_CLEAR - 1) / d;
            let rim = (ax + (dx * f).round() as i32, ay + (dy * f).round() as i32);
            area.draw(&PathElement::new(
                vec![rim, near],
                MARKER_COLOR.stroke_width(1),
            ))
            .map_err(draw_err)?;
        }
        area.draw(&Rectangle::new(
            [(x0, y0), (x0 + tw, y0 + th)],
            WHITE.mix(0.9).filled(),
        ))
        .map_err(draw_err)?;
        area.draw(&Rectangle::new(
            [(x0, y0), (x0 + tw, y0 + th)],
            MARKER_COLOR.stroke_width(1),
        ))
        .map_err(draw_err)?;
        area.draw_text(
            &m.label,
            &font(MARKER_SIZE)
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Center)),
            (x0 + 5, y0 + th / 2),
        )
        .map_err(draw_err)?;
    }
    Ok(())
}

/// Distance from the point `p` to the box `b` (0 inside it).
fn box_distance(b: &[i32; 4], p: (i32, i32)) -> f64 {
    let dx = (b[0] - p.0).max(p.0 - b[2]).max(0);
    let dy = (b[1] - p.1).max(p.1 - b[3]).max(0);
    f64::from(dx).hypot(f64::from(dy))
}

/// Where the label box of size `(w, h)` of the marker at `at` goes: of the
/// positions round the point (upper right first, then right, lower right,
/// upper left, left, lower left, then the same twice as far out), those
/// inside `plot` (left, top, right, bottom) that cover no marker disc and
/// no box `placed` before; of these the one that hides the fewest points of
/// `curves`, the first such in that order. If none qualifies, the first
/// position inside the plot. Returns the box as `[x0, y0, x1, y1]`.
fn place_label(
    at: (i32, i32),
    (w, h): (i32, i32),
    plot: (i32, i32, i32, i32),
    discs: &[(i32, i32)],
    placed: &[[i32; 4]],
    curves: &[(i32, i32)],
) -> [i32; 4] {
    let (ax, ay) = at;
    let mut candidates = Vec::new();
    for far in [1, 2] {
        let g = LABEL_GAP * far;
        for (x0, y0) in [
            (ax + g, ay - g - h),
            (ax + g, ay - h / 2),
            (ax + g, ay + g),
            (ax - g - w, ay - g - h),
            (ax - g - w, ay - h / 2),
            (ax - g - w, ay + g),
        ] {
            candidates.push([x0, y0, x0 + w, y0 + h]);
        }
    }
    let inside =
        |b: &[i32; 4]| b[0] >= plot.0 && b[1] >= plot.1 && b[2] <= plot.2 && b[3] <= plot.3;
    let overlaps =
        |a: &[i32; 4], b: &[i32; 4]| a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
    let clear = |b: &[i32; 4]| {
        discs.iter().all(|&(x, y)| {
            !overlaps(
                b,
                &[
                    x - DISC_CLEAR,
                    y - DISC_CLEAR,
                    x + DISC_CLEAR,
                    y + DISC_CLEAR,
                ],
            )
        }) && placed.iter().all(|p| !overlaps(b, p))
    };
    let hidden = |b: &[i32; 4]| {
        curves
            .iter()
            .filter(|&&(x, y)| x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3])
            .count()
    };
    // A box nearer another marker than its own would be read as that
    // marker's label: allowed only where nothing else fits.
    let misleading = |b: &[i32; 4]| {
        let own = box_distance(b, at);
        discs.iter().any(|&d| d != at && box_distance(b, d) <= own)
    };
    let mut best: Option<([i32; 4], usize)> = None;
    for b in candidates.iter().filter(|b| inside(b) && clear(b)) {
        let n = hidden(b) + if misleading(b) { MISLEADING_COST } else { 0 };
        if best.is_none_or(|(_, m)| n < m) {
            best = Some((*b, n));
        }
    }
    if let Some((b, _)) = best {
        return b;
    }
    candidates
        .iter()
        .find(|b| inside(b))
        .copied()
        .unwrap_or(candidates[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn overlaps(a: &[i32; 4], b: &[i32; 4]) -> bool {
        a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
    }

    #[test]
    fn marker_labels_keep_off_each_other_and_off_the_other_markers() {
        // Five markers on a diagonal 40 px apart in x, 20 in y (the peaks of
        // Figure 76), boxes of 60 x 24: placed one after another.
        let plot = (0, 0, 800, 400);
        let discs: Vec<(i32, i32)> = (0..5).map(|k| (500 - 40 * k, 100 + 20 * k)).collect();
        let mut placed: Vec<[i32; 4]> = Vec::new();
        for &d in &discs {
            let b = place_label(d, (60, 24), plot, &discs, &placed, &[]);
            for p in &placed {
                assert!(!overlaps(&b, p), "{b:?} overlaps {p:?}");
            }
            for &o in &discs {
                let r = DISC_CLEAR;
                assert!(
                    !overlaps(&b, &[o.0 - r, o.1 - r, o.0 + r, o.1 + r]),
                    "{b:?} covers the marker at {o:?}"
                );
                // Nearer its own marker than any other.
                if o != d {
                    assert!(
                        box_distance(&b, d) < box_distance(&b, o),
                        "{b:?} nearer {o:?} than {d:?}"
                    );
                }
            }
            assert!(b[0] >= 0 && b[1] >= 0 && b[2] <= 800 && b[3] <= 400);
            placed.push(b);
        }
    }

    #[test]
    fn a_marker_label_goes_where_it_hides_the_least_curve() {
        // A curve through the upper right of the point: the label goes
        // elsewhere; with no curve it goes to the upper right.
        let plot = (0, 0, 400, 400);
        let at = (200, 200);
        let free = place_label(at, (50, 20), plot, &[at], &[], &[]);
        assert_eq!(free, [212, 168, 262, 188]);
        let curve: Vec<(i32, i32)> = (200..300).map(|x| (x, 180)).collect();
        let b = place_label(at, (50, 20), plot, &[at], &[], &curve);
        assert!(
            curve
                .iter()
                .all(|&(x, y)| !(x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3])),
            "{b:?} hides the curve"
        );
        // Near an edge it stays inside the plot.
        let b = place_label((395, 5), (50, 20), plot, &[(395, 5)], &[], &[]);
        assert!(
            b[0] >= 0 && b[1] >= 0 && b[2] <= 400 && b[3] <= 400,
            "{b:?}"
        );
    }
}
