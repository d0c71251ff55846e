//! How the tests read a picture: nap-plot's own (`tests/pixels.rs`) and the
//! napplot tool's (the root `tests/napplot.rs`) share these, so both find a
//! plot and its curves the same way. Nothing in the drawing uses them, and
//! they are hidden from the documentation, as [`crate::bench_decimate`] is
//! for the benchmark: they are not API.
//!
//! The plot's position is not taken from the code under test: it is found in
//! the image, as the 2-pixel black frame round each plot ([`frames`]). With
//! the axis ranges known to the test, a data point (t, v) then belongs at
//! [`Frame::px`], [`Frame::py`], where the test looks for the curve's colour
//! ([`pixels_of`], [`top_in_column`]).
//!
//! These are test checks: they panic (with what they did not find) rather
//! than return errors.

use crate::{Raster, Rgb};

/// How far (pixels) a curve may sit from where the data puts it: one pixel
/// of rounding to the pixel grid, one of the 2-pixel stroke's width.
pub const PIXEL_TOL: f64 = 2.0;

/// Largest distance (sum of channel differences) at which a pixel counts as
/// a curve's colour: the stroke's centre pixels are the pure colour;
/// anti-aliased edges and crossings are further off and are not counted.
pub const COLOR_TOL: i32 = 60;

/// Below this on every channel a pixel is frame black.
pub const BLACK_MAX: u8 = 20;

/// Shortest dark run taken for a frame edge.
pub const MIN_EDGE: u32 = 150;

/// Whether pixel `p` is colour `c`, within [`COLOR_TOL`].
pub fn is_color(p: [u8; 4], c: Rgb) -> bool {
    let d = (i32::from(p[0]) - i32::from(c.0)).abs()
        + (i32::from(p[1]) - i32::from(c.1)).abs()
        + (i32::from(p[2]) - i32::from(c.2)).abs();
    d <= COLOR_TOL
}

/// Whether pixel `p` is frame black (every channel at most [`BLACK_MAX`]).
pub fn is_black(p: [u8; 4]) -> bool {
    p[0] <= BLACK_MAX && p[1] <= BLACK_MAX && p[2] <= BLACK_MAX
}

/// A plot's frame in pixel coordinates of its data edges: the centre line
/// of each 2-pixel edge, i.e. the second pixel of the pair.
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    /// Left data edge (column).
    pub left: f64,
    /// Right data edge (column).
    pub right: f64,
    /// Top data edge (row).
    pub top: f64,
    /// Bottom data edge (row).
    pub bottom: f64,
}

impl Frame {
    /// The column of time `t` on an axis from `t0` to `t1`.
    pub fn px(&self, t: f64, t0: f64, t1: f64) -> f64 {
        self.left + (t - t0) / (t1 - t0) * (self.right - self.left)
    }

    /// The row of value `v` on an axis from `v0` (bottom) to `v1` (top).
    pub fn py(&self, v: f64, v0: f64, v1: f64) -> f64 {
        self.bottom - (v - v0) / (v1 - v0) * (self.bottom - self.top)
    }

    /// Pixels strictly inside, clear of the frame's own pixels.
    pub fn inside(&self, x: u32, y: u32) -> bool {
        let (x, y) = (f64::from(x), f64::from(y));
        x > self.left + 1.0 && x < self.right - 2.0 && y > self.top + 1.0 && y < self.bottom - 2.0
    }
}

/// Every plot frame of the image, top to bottom, left to right: pairs of
/// long horizontal black runs with the same extent, two rows thick (the
/// upper pair the top edge, the lower the bottom), with black sides two
/// columns thick between them.
///
/// # Panics
///
/// When two such runs have no vertical edges between them: a flat black
/// curve is never taken for a frame.
pub fn frames(img: &Raster) -> Vec<Frame> {
    let black = |x: u32, y: u32| img.pixel(x, y).is_some_and(is_black);
    // (row, first column, last column) of each long black run.
    let mut runs = Vec::new();
    for y in 0..img.height {
        let mut x = 0;
        while x < img.width {
            if black(x, y) {
                let start = x;
                while x < img.width && black(x, y) {
                    x += 1;
                }
                if x - start >= MIN_EDGE {
                    runs.push((y, start, x - 1));
                }
            } else {
                x += 1;
            }
        }
    }
    // Edges: runs on consecutive rows with the same extent, two rows thick.
    let mut edges: Vec<(u32, u32, u32)> = Vec::new();
    for &(y, a, b) in &runs {
        let continues = edges
            .iter()
            .any(|&(ey, ea, eb)| ey + 1 == y && ea == a && eb == b);
        if !continues {
            edges.push((y, a, b));
        }
    }
    let mut out = Vec::new();
    let mut used = vec![false; edges.len()];
    for i in 0..edges.len() {
        if used[i] {
            continue;
        }
        let (y0, a, b) = edges[i];
        if let Some(j) =
            (i + 1..edges.len()).find(|&j| !used[j] && edges[j].1 == a && edges[j].2 == b)
        {
            used[i] = true;
            used[j] = true;
            let y1 = edges[j].0;
            // The frame's vertical edges: check both are there, so a flat
            // black curve is never taken for a frame.
            let side = |x: u32| (y0..=y1 + 1).all(|y| black(x, y));
            assert!(
                side(a) && side(a + 1) && side(b - 1) && side(b),
                "no vertical edges at {a}, {b}"
            );
            out.push(Frame {
                left: f64::from(a + 1),
                right: f64::from(b),
                top: f64::from(y0 + 1),
                bottom: f64::from(y1 + 1),
            });
        }
    }
    out.sort_by(|p, q| p.top.total_cmp(&q.top).then(p.left.total_cmp(&q.left)));
    out
}

/// The pixels of colour `c` inside `f`, as (column, row).
pub fn pixels_of(img: &Raster, f: &Frame, c: Rgb) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for y in 0..img.height {
        for x in 0..img.width {
            if f.inside(x, y) && img.pixel(x, y).is_some_and(|p| is_color(p, c)) {
                out.push((x, y));
            }
        }
    }
    out
}

/// The highest pixel (smallest row) of colour `c` in column `x` of `f`.
pub fn top_in_column(img: &Raster, f: &Frame, c: Rgb, x: u32) -> Option<u32> {
    (0..img.height).find(|&y| f.inside(x, y) && img.pixel(x, y).is_some_and(|p| is_color(p, c)))
}

/// Mean of pixel positions.
pub fn mean(v: impl Iterator<Item = u32>) -> f64 {
    let (mut s, mut n) = (0.0, 0.0);
    for x in v {
        s += f64::from(x);
        n += 1.0;
    }
    s / n
}

/// The curve's highest point among `px`: the centre of the pixels of the
/// topmost row, and the data point's row. On a stroke two pixels thick the
/// data point lies on the boundary below that row: one pixel lower than the
/// row's index, counted as the row + 1.
///
/// # Panics
///
/// When `px` is empty (the curve was not drawn).
pub fn apex(px: &[(u32, u32)]) -> (f64, f64) {
    apex_of_width(px, 2)
}

/// [`apex`] of a stroke `width` pixels wide: the data point lies half the
/// width below the top row's upper edge.
///
/// # Panics
///
/// When `px` is empty (the curve was not drawn).
pub fn apex_of_width(px: &[(u32, u32)], width: u32) -> (f64, f64) {
    let top = px.iter().map(|p| p.1).min().expect("curve not drawn");
    let x = mean(px.iter().filter(|p| p.1 == top).map(|p| p.0));
    (x, f64::from(top) + f64::from(width) / 2.0)
}

/// Asserts that `what` was found within [`PIXEL_TOL`] of where the data
/// puts it.
///
/// # Panics
///
/// When it was not, naming `what` and both positions.
#[track_caller]
pub fn assert_near(what: &str, found: f64, expected: f64) {
    assert!(
        (found - expected).abs() <= PIXEL_TOL,
        "{what}: found at pixel {found}, the data puts it at {expected}"
    );
}
