//! Pictures of nap's traces: charts of values against time as SVG and PNG, the
//! standard six-panel page of a test, and one self-contained `index.html` for a
//! test series.
//!
//! The report's evidence is its figures (DOT HS-807-370, Figures 45, 46, 60,
//! 61 and 66-76, drawn with METAGRAPH); these are the means to redraw them
//! from our runs and to look at any trace before believing a number.
//!
//! The drawing takes plain data: [`Series`] of samples grouped into
//! [`Chart`]s, charts on a [`Page`]. Pictures of files are one layer up:
//! [`read_record`] reads a trace, a 7-column file or a channel through
//! nap-io (module `record`), and [`draw_figure`] turns a [`Figure`] (the
//! files and what to draw of them: napplot's command line) into an SVG
//! (module `figure`). Output is text ([`Svg`], HTML) or bytes (PNG);
//! nothing here writes a file, so a caller that gets an error has nothing
//! to remove.
//!
//! - [`chart_svg`], [`page_svg`]: draw (module `render`).
//! - [`six_panel`], [`six_panel_svg`], [`add_bands`]: the page of a test
//!   (module `six`).
//! - [`html_index`]: the page of a series (module `html`).
//! - [`read_record`], [`draw_figure`]: files to pictures (modules `record`,
//!   `figure`), with napinj's summary rows as `nap_io::summary` reads them.
//! - [`svg_to_png`], [`rasterize`]: pixels, with the embedded font (module
//!   `raster`).
//! - `testing`: how the tests (this crate's and napplot's) find a plot and
//!   its curves in those pixels; hidden, not API.
//!
//! The same input gives the same bytes: no time stamps, no random ids, and
//! every number in the pictures comes from integer pixel positions or from
//! tick values that are exact decimals.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

mod decimate;
mod error;
mod figure;
mod font;
mod html;
mod model;
mod raster;
mod record;
mod render;
mod six;
#[doc(hidden)]
pub mod testing;
mod ticks;

pub use error::{FigureError, PlotError};
pub use figure::{
    band_of, draw_figure, draw_series_html, summary_for, Figure, Layout, DEFAULT_BAND_K,
    FIRST_CURVE_WIDTH, SIX_PARAMS,
};
pub use html::{escape, html_index, TestSection};
pub use model::{
    Band, Chart, Level, Marker, Page, Rgb, Series, Size, Svg, Window, YScale, CHART_SIZE, PALETTE,
    PANEL_SIZE, WINDOW_COLOR,
};
pub use raster::{rasterize, svg_to_png, Raster, MAX_SCALE};
pub use record::{
    check_param, quantity_of, read_record, Param, ReadOptions, Record, RecordKind, CHANNEL_PARAM,
};
pub use render::{chart_svg, page_svg};
pub use six::{
    add_bands, six_panel, six_panel_svg, Summary, TestBands, TestTraces, HIC15_COLOR, HIC36_COLOR,
    RESULTANT_COLOR, SUMMARY_COLUMNS, UNIT_ANGULAR_ACC, UNIT_ANGULAR_VEL, UNIT_G, X_COLOR, Y_COLOR,
    Z_COLOR,
};
pub use ticks::{round_trip, sig4};

/// The decimation used for long records, exposed for the benchmark.
#[doc(hidden)]
pub fn bench_decimate(times: &[f64], values: &[f64], columns: usize) -> usize {
    let (lo, hi) = match (times.first(), times.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => return 0,
    };
    decimate::polylines(times, values, lo, hi, columns, Some)
        .iter()
        .map(Vec::len)
        .sum()
}
