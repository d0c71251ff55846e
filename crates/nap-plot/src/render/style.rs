//! The look of a chart: font sizes, pixel geometry, line widths and
//! colours, and the few drawing primitives every part shares (a colour,
//! a font, a text's size, a dashed line, a drawing error).

use crate::font::FAMILY;
use crate::model::Rgb;
use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Name and unit of the x axis: nap's times are in seconds everywhere.
pub(super) const X_DESC: &str = "Time [s]";

/// Font sizes in plotters' pixel sizes (plotters writes `size / 1.24` as the
/// SVG font-size). Chosen to read at 100 % on a 700-pixel panel.
pub(super) const TITLE_SIZE: f64 = 22.0;
pub(super) const PAGE_TITLE_SIZE: f64 = 28.0;
pub(super) const DESC_SIZE: f64 = 19.0;
pub(super) const TICK_SIZE: f64 = 17.0;
pub(super) const LEGEND_SIZE: f64 = 17.0;
pub(super) const MARKER_SIZE: f64 = 16.0;

/// Pixel geometry of a chart.
pub(super) const MARGIN: i32 = 10;
pub(super) const MARGIN_RIGHT: i32 = 24;
pub(super) const TITLE_TOP: i32 = 8;
pub(super) const TITLE_HEIGHT: i32 = 28;
pub(super) const LEGEND_ROW: i32 = 22;
pub(super) const LEGEND_SWATCH: i32 = 26;
pub(super) const LEGEND_GAP: i32 = 6;
pub(super) const LEGEND_SPACING: i32 = 16;
pub(super) const X_LABEL_AREA: i32 = 54;
pub(super) const TICK_MARK: i32 = 5;
pub(super) const PAGE_TITLE_HEIGHT: u32 = 48;

/// Line widths.
pub(super) const CURVE_WIDTH: u32 = 2;
/// The widest a series may ask to be drawn.
pub(super) const MAX_CURVE_WIDTH: u32 = 12;
/// The frame round the plot. Two pixels on whole-pixel coordinates cover
/// two whole pixel rows, so it rasterises without anti-aliasing grey: the
/// pixel tests find the plot by looking for it.
pub(super) const FRAME_WIDTH: u32 = 2;

/// Grid colours: light enough not to be taken for data.
pub(super) const GRID: RGBColor = RGBColor(0xd9, 0xd9, 0xd9);
pub(super) const MINOR_GRID: RGBColor = RGBColor(0xee, 0xee, 0xee);

/// Opacity of a window's and a band's fill.
pub(super) const WINDOW_ALPHA: f64 = 0.22;
pub(super) const BAND_ALPHA: f64 = 0.25;

/// Colour of markers.
pub(super) const MARKER_COLOR: RGBColor = RGBColor(0x00, 0x00, 0x00);

/// Colour of reference levels: dark grey, apart from the palette's curves
/// and lighter than the black frame.
pub(super) const LEVEL_COLOR: Rgb = Rgb(0x55, 0x55, 0x55);
/// Dash and gap of a level's line, pixels.
const LEVEL_DASH: i32 = 9;
const LEVEL_GAP: i32 = 5;
/// Opacity of a level band's fill.
pub(super) const LEVEL_ALPHA: f64 = 0.18;

/// plotters' colour of ours.
pub(super) fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// The embedded font at `size`.
pub(super) fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FAMILY), size, FontStyle::Normal)
}

/// Width and height of `text` in the embedded font.
pub(super) fn text_size(
    area: &DrawingArea<SVGBackend, Shift>,
    text: &str,
    size: f64,
) -> Result<(i32, i32), PlotError> {
    let (w, h) = area
        .estimate_text_size(text, &TextStyle::from(font(size)))
        .map_err(draw_err)?;
    Ok((w as i32, h as i32))
}

/// A drawing error of plotters as ours.
pub(super) fn draw_err<E: std::error::Error + Send + Sync>(
    e: DrawingAreaErrorKind<E>,
) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// A dashed horizontal line from `x0` to `x1` at row `y` of `area`, drawn
/// as separate whole-pixel segments (a dash pattern of our own: the same
/// bytes everywhere, and each dash a plain line a rasteriser paints alike).
pub(super) fn dashes(
    area: &DrawingArea<SVGBackend, Shift>,
    x0: i32,
    x1: i32,
    y: i32,
    c: Rgb,
) -> Result<(), PlotError> {
    let mut x = x0;
    while x < x1 {
        let end = (x + LEVEL_DASH).min(x1);
        area.draw(&PathElement::new(
            vec![(x, y), (end, y)],
            rgb(c).stroke_width(CURVE_WIDTH),
        ))
        .map_err(draw_err)?;
        x = end + LEVEL_GAP;
    }
    Ok(())
}
