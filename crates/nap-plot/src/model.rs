//! What a picture is made of, as plain data: series of samples against time,
//! grouped into charts, and charts laid out on a page.
//!
//! Nothing here knows about files: a tool reads its trace, 7-column, channel
//! or ISO-MME file with nap-io and hands the columns over as slices. Slices
//! are borrowed ([`Cow::Borrowed`]) so that a record of millions of samples is
//! not copied to be drawn; derived curves (a resultant) are owned.

use std::borrow::Cow;

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

/// The colours given to a chart's series in order, when a series names none:
/// the Okabe-Ito palette (Okabe & Ito, "Color Universal Design", 2002), which
/// stays distinguishable to readers with the common colour-vision deficiencies
/// and in grey-scale print. Yellow is left out: it does not show on white.
pub const PALETTE: [Rgb; 7] = [
    Rgb(0x00, 0x72, 0xb2), // blue
    Rgb(0xd5, 0x5e, 0x00), // vermillion
    Rgb(0x00, 0x9e, 0x73), // bluish green
    Rgb(0xcc, 0x79, 0xa7), // reddish purple
    Rgb(0xe6, 0x9f, 0x00), // orange
    Rgb(0x56, 0xb4, 0xe9), // sky blue
    Rgb(0x33, 0x33, 0x33), // near black
];

/// A shaded band around a series, such as its value +- k sigma
/// (docs/UNCERTAINTY.md): the area between `lower` and `upper`, sample by
/// sample at the series' times.
#[derive(Debug, Clone, PartialEq)]
pub struct Band<'a> {
    /// Lower bound at each time of the series.
    pub lower: Cow<'a, [f64]>,
    /// Upper bound at each time of the series.
    pub upper: Cow<'a, [f64]>,
    /// Legend text for the band (for example "+-2 sigma"); none leaves it out
    /// of the legend.
    pub label: Option<String>,
}

/// One curve: values against time, in one unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Series<'a> {
    /// Legend text.
    pub label: String,
    /// Unit of the values ("g", "rad/s²", ...). Every series of a chart must
    /// have the same unit: it is the y axis' unit.
    pub unit: String,
    /// Sample times in seconds, not decreasing.
    pub times: Cow<'a, [f64]>,
    /// One value per time.
    pub values: Cow<'a, [f64]>,
    /// An optional shaded band drawn under the curve.
    pub band: Option<Band<'a>>,
    /// Line colour; none takes the next colour of [`PALETTE`].
    pub color: Option<Rgb>,
    /// Line width in pixels; none takes the default of 2. A wider curve
    /// under a narrow one keeps both visible where they coincide (a true
    /// trace under its corrected one).
    pub width: Option<u32>,
}

impl<'a> Series<'a> {
    /// A series borrowing its samples, with no band and the palette's colour.
    pub fn new(
        label: impl Into<String>,
        unit: impl Into<String>,
        times: &'a [f64],
        values: &'a [f64],
    ) -> Series<'a> {
        Series {
            label: label.into(),
            unit: unit.into(),
            times: Cow::Borrowed(times),
            values: Cow::Borrowed(values),
            band: None,
            color: None,
            width: None,
        }
    }

    /// The same series drawn in `color`.
    pub fn with_color(mut self, color: Rgb) -> Series<'a> {
        self.color = Some(color);
        self
    }

    /// The same series with a shaded band between `lower` and `upper`.
    pub fn with_band(mut self, band: Band<'a>) -> Series<'a> {
        self.band = Some(band);
        self
    }
}

/// A labelled point, for example a value published in the report drawn on
/// top of our curve: "report: 9,989 rad/s² at 0.0715 s".
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Time in seconds.
    pub x: f64,
    /// Value, in the chart's unit.
    pub y: f64,
    /// Text drawn beside the point.
    pub label: String,
}

/// A horizontal reference across the plot, for example a value the report
/// publishes without a time ("the apparent linear accelerations are quite
/// large (> 2000 g)", Section 5.3): a dashed line at `lo` when `hi == lo`,
/// a shaded band between them with dashed edges when the report gives a
/// range ("from 29 g to 35 g", Section 6.1.1). Listed in the legend under
/// its label, so its text never covers a curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    /// The value, or the lower end of the range, in the chart's unit.
    pub lo: f64,
    /// The upper end of the range; equal to `lo` for a single value.
    pub hi: f64,
    /// Legend text.
    pub label: String,
}

/// A shaded time interval, for example the HIC window t1..t2, listed in the
/// legend under its label.
#[derive(Debug, Clone, PartialEq)]
pub struct Window {
    /// Start, in seconds.
    pub t1: f64,
    /// End, in seconds; not before `t1`.
    pub t2: f64,
    /// Legend text.
    pub label: String,
    /// Fill colour (drawn translucent); none takes [`WINDOW_COLOR`].
    pub color: Option<Rgb>,
}

/// The default fill of a [`Window`]: the palette's orange, drawn translucent
/// so the curves stay visible through it.
pub const WINDOW_COLOR: Rgb = Rgb(0xe6, 0x9f, 0x00);

/// How the y axis maps values to height.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum YScale {
    /// Proportional.
    #[default]
    Linear,
    /// Decades of equal height, for residuals that span orders of magnitude.
    /// Values at or below zero cannot be placed; they break the curve (a
    /// residual that is exactly zero at t = 0 leaves a gap, not an error).
    Log,
}

/// One chart: a title, a y axis, its series and annotations.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart<'a> {
    /// Title drawn above the chart.
    pub title: String,
    /// Name of the y quantity ("Linear acceleration"); the axis reads
    /// "name [unit]" with the series' common unit.
    pub quantity: String,
    /// The curves, drawn in order (the last on top).
    pub series: Vec<Series<'a>>,
    /// Labelled points; one outside the drawn ranges (or at or below zero
    /// on a log axis) is left out.
    pub markers: Vec<Marker>,
    /// Shaded time intervals.
    pub windows: Vec<Window>,
    /// Horizontal reference lines and bands.
    pub levels: Vec<Level>,
    /// Linear or log y axis.
    pub y_scale: YScale,
    /// Time range drawn; none takes the samples' whole extent.
    pub x_range: Option<(f64, f64)>,
    /// Value range drawn; none fits the samples, bands and markers.
    pub y_range: Option<(f64, f64)>,
}

impl<'a> Chart<'a> {
    /// An empty chart with a linear y axis and automatic ranges.
    pub fn new(title: impl Into<String>, quantity: impl Into<String>) -> Chart<'a> {
        Chart {
            title: title.into(),
            quantity: quantity.into(),
            series: Vec::new(),
            markers: Vec::new(),
            windows: Vec::new(),
            levels: Vec::new(),
            y_scale: YScale::Linear,
            x_range: None,
            y_range: None,
        }
    }

    /// The chart with one more series.
    pub fn with_series(mut self, series: Series<'a>) -> Chart<'a> {
        self.series.push(series);
        self
    }

    /// The chart with one more marker.
    pub fn with_marker(mut self, x: f64, y: f64, label: impl Into<String>) -> Chart<'a> {
        self.markers.push(Marker {
            x,
            y,
            label: label.into(),
        });
        self
    }

    /// The chart with one more shaded window in the default colour.
    pub fn with_window(mut self, t1: f64, t2: f64, label: impl Into<String>) -> Chart<'a> {
        self.windows.push(Window {
            t1,
            t2,
            label: label.into(),
            color: None,
        });
        self
    }

    /// The chart with one more horizontal reference: a line at `lo` when
    /// `hi == lo`, else a band from `lo` to `hi`.
    pub fn with_level(mut self, lo: f64, hi: f64, label: impl Into<String>) -> Chart<'a> {
        self.levels.push(Level {
            lo,
            hi,
            label: label.into(),
        });
        self
    }

    /// The chart with the given y scale.
    pub fn with_y_scale(mut self, scale: YScale) -> Chart<'a> {
        self.y_scale = scale;
        self
    }

    /// The chart limited to times `lo..=hi`.
    pub fn with_x_range(mut self, lo: f64, hi: f64) -> Chart<'a> {
        self.x_range = Some((lo, hi));
        self
    }

    /// The chart with a fixed y range.
    pub fn with_y_range(mut self, lo: f64, hi: f64) -> Chart<'a> {
        self.y_range = Some((lo, hi));
        self
    }
}

/// Pixel size of a picture or of one panel of a page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    /// Width in pixels (SVG user units).
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

/// Size of a chart drawn alone: wide enough for a report's page at 100 %.
pub const CHART_SIZE: Size = Size {
    width: 900,
    height: 500,
};

/// Size of one panel of a page such as the six-panel test page.
pub const PANEL_SIZE: Size = Size {
    width: 700,
    height: 400,
};

/// Several charts on a grid, filled row by row, under one title.
#[derive(Debug, Clone, PartialEq)]
pub struct Page<'a> {
    /// Title drawn across the top.
    pub title: String,
    /// Number of panels per row (at least 1).
    pub columns: u32,
    /// Size of each panel.
    pub panel: Size,
    /// The panels, row by row.
    pub charts: Vec<Chart<'a>>,
}

/// An SVG document made by this crate. It can only be made here, so an HTML
/// page that inlines it knows it holds no script and every text in it is
/// escaped.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Svg(pub(crate) String);

impl Svg {
    /// The SVG text.
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// The SVG text, owned.
    pub fn into_string(self) -> String {
        self.0
    }
}

impl AsRef<str> for Svg {
    fn as_ref(&self) -> &str {
        &self.0
    }
}
