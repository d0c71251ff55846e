//! Pictures of files: what napplot draws, as a library call.
//!
//! A [`Figure`] names the files and what to draw of them; [`draw_figure`]
//! reads them (module `record`, through nap-io), checks everything against
//! the data (the parameters exist, the time range holds samples of every
//! file, a reference has the same times) and only then draws one SVG:
//!
//! * **an overlay**: the chosen parameters of every file against time, one
//!   curve per file and parameter, as the report's Figures 66-75 put the
//!   true, the measured and the corrected trace together. Curves of one
//!   quantity and unit share a chart; parameters of different units get one
//!   chart each, stacked on a page.
//! * **residuals**: with a reference record, each curve is |value -
//!   reference value| at the same times, the measure of napfld's
//!   `--reference` (largest |corrected - true|), here over time; on a log
//!   axis the orders of magnitude between integrators show.
//! * **the six-panel page** of one trace ([`crate::six_panel`]), with
//!   napinj's HIC windows and peaks when its summary row is given.
//!
//! A trace with bands (`napfld --covariance`'s) gets, with
//! [`Figure::band_k`], a shaded band of value +- k sd round each curve that
//! has a standard deviation (`wx ... wdotz`; not the measured `q*`, `g*`,
//! not a residual, not a resultant on the page).
//!
//! Published values go on every chart: [`Marker`]s (a value at a time) and
//! [`Level`]s (a value, or a range, without a time).
//!
//! The same files and the same [`Figure`] give the same bytes.

use std::borrow::Cow;

use crate::error::FigureError;
use crate::html::{html_index, TestSection};
use crate::model::{Band, Chart, Level, Marker, Page, Series, Svg, YScale, CHART_SIZE};
use crate::record::{check_param, read_record, ReadOptions, Record, RecordKind, CHANNEL_PARAM};
use crate::render::{chart_svg, page_svg};
use crate::six::{add_bands, six_panel, Summary, TestBands, TestTraces};

/// The parameters of a trace that make the six-panel page, in the order
/// [`TestTraces`] takes them: linear, angular acceleration, angular
/// velocity.
pub const SIX_PARAMS: [&str; 9] = [
    "rx", "ry", "rz", "wdotx", "wdoty", "wdotz", "wx", "wy", "wz",
];

/// Longest default title; a longer list of file names is cut with `...`.
const MAX_TITLE: usize = 90;

/// Width in pixels of the first of several curves on a chart with
/// [`Figure::wide_first`] (the others are drawn 2 pixels wide).
pub const FIRST_CURVE_WIDTH: u32 = 6;

/// The k of the bands napplot draws by default: value +- 2 sd, about 95 %
/// of a normal error (the coverage crates/nap-core/tests/bands.rs checks).
pub const DEFAULT_BAND_K: f64 = 2.0;

/// The band `values +- k sd`, sample by sample, labelled `±k sd`
/// (`±2 sd`).
pub fn band_of(values: &[f64], sd: &[f64], k: f64) -> Band<'static> {
    let (lower, upper) = values
        .iter()
        .zip(sd)
        .map(|(v, s)| (v - k * s, v + k * s))
        .unzip::<f64, f64, Vec<f64>, Vec<f64>>();
    Band {
        lower: Cow::Owned(lower),
        upper: Cow::Owned(upper),
        // `{k}` writes 2.0 as `2` and 1.96 as `1.96`: shortest, exact.
        label: Some(format!("±{k} sd")),
    }
}

/// What to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Layout {
    /// Chosen parameters against time, files overlaid.
    #[default]
    Overlay,
    /// The six-panel page of one trace.
    Six,
}

/// A picture of files, as napplot's command line describes it.
#[derive(Debug, Clone, Default)]
pub struct Figure {
    /// The files, in legend order (`-` is stdin, once).
    pub files: Vec<String>,
    /// Legend texts of the curves, in drawing order: each file's
    /// parameters in the order asked, file after file (fewer than the
    /// curves: the rest are named by file and parameter).
    pub labels: Vec<String>,
    /// Parameters to draw of the traces and 7-column files (any case); a
    /// channel's one signal is drawn whatever is chosen.
    pub params: Vec<String>,
    /// Overlay or six-panel page.
    pub layout: Layout,
    /// napinj's summary rows (`nap_io::summary::read_csv_path`), for the
    /// six-panel page: the row of the record is picked by [`summary_for`];
    /// `summary_name` names them in messages.
    pub summary: Option<Vec<Summary>>,
    /// Display name of the summary file.
    pub summary_name: String,
    /// Title; none takes the record's (one file) or the files' names.
    pub title: Option<String>,
    /// A log y axis (overlay only).
    pub log: bool,
    /// Draw the first curve of each chart wide ([`FIRST_CURVE_WIDTH`]), so
    /// that a curve lying on it (a corrected trace on the true one) shows
    /// as a line inside a band instead of hiding it.
    pub wide_first: bool,
    /// Time range drawn, s; every file must have a sample in it.
    pub x_range: Option<(f64, f64)>,
    /// Value range drawn, in the charts' unit.
    pub y_range: Option<(f64, f64)>,
    /// Published values at a time, on every chart.
    pub markers: Vec<Marker>,
    /// Published values without a time, on every chart.
    pub levels: Vec<Level>,
    /// A record to subtract: each curve becomes |value - reference|.
    pub reference: Option<String>,
    /// How to read files that leave something unsaid.
    pub read: ReadOptions,
    /// Shade value +- `k` sd round every curve whose file gives its
    /// standard deviation (a trace with bands); none draws no band, and a
    /// file without sds draws as it always did.
    pub band_k: Option<f64>,
}

/// Reads the files of `fig` and draws them as one SVG.
pub fn draw_figure(fig: &Figure) -> Result<Svg, FigureError> {
    if fig.files.is_empty() {
        return Err(FigureError::NoFiles);
    }
    match fig.layout {
        Layout::Six => draw_six(fig),
        Layout::Overlay => draw_overlay(fig),
    }
}

/// Checks that `rec` has a sample in the range, so that a range that misses
/// one file is said of that file, not of a chart.
fn check_range(rec: &Record, range: Option<(f64, f64)>) -> Result<(), FigureError> {
    let Some((lo, hi)) = range else { return Ok(()) };
    if rec.times.iter().any(|&t| t >= lo && t <= hi) {
        return Ok(());
    }
    Err(FigureError::NoDataInRange {
        name: rec.name.clone(),
        lo,
        hi,
        first: rec.times.first().copied().unwrap_or(f64::NAN),
        last: rec.times.last().copied().unwrap_or(f64::NAN),
    })
}

fn draw_six(fig: &Figure) -> Result<Svg, FigureError> {
    let [path] = fig.files.as_slice() else {
        return Err(FigureError::PageFiles {
            count: fig.files.len(),
        });
    };
    Ok(six_of(fig, path, false)?.2)
}

/// The six-panel page of the trace at `path` with its summary row (found
/// by name only when `strict`, as in a series where a lone row may be
/// another record's): the record's name, its row, its page.
fn six_of(
    fig: &Figure,
    path: &str,
    strict: bool,
) -> Result<(String, Option<Summary>, Svg), FigureError> {
    // Every name of SIX_PARAMS is a trace's: refused, the file is no trace.
    let rec = read_record(path, &SIX_PARAMS, fig.read).map_err(|e| match e {
        FigureError::UnknownParam { name, kind, .. } => FigureError::PageKind { name, kind },
        other => other,
    })?;
    if rec.kind != RecordKind::Trace {
        return Err(FigureError::PageKind {
            name: rec.name,
            kind: rec.kind.describe(),
        });
    }
    check_range(&rec, fig.x_range)?;
    let summary = match &fig.summary {
        Some(rows) if strict => Some(summary_named(rows, &fig.summary_name, &rec.name)?),
        Some(rows) => Some(summary_for(rows, &fig.summary_name, &rec.name)?),
        None => None,
    };
    let col = |i: usize| rec.params.get(i).map_or(&[][..], |p| p.values.as_slice());
    // In a series each page is titled by its record; alone, by --title.
    let title = match (&fig.title, strict) {
        (Some(t), false) => t.clone(),
        _ => rec.title.clone(),
    };
    let traces = TestTraces {
        title: &title,
        times: &rec.times,
        linear_g: [col(0), col(1), col(2)],
        angular_acc: [col(3), col(4), col(5)],
        angular_vel: [col(6), col(7), col(8)],
    };
    let mut page = six_panel(&traces, summary)?;
    if let Some(k) = fig.band_k {
        let band = |i: usize| {
            let p = rec.params.get(i)?;
            Some(band_of(&p.values, p.sd.as_deref()?, k))
        };
        // rec.params in SIX_PARAMS' order: linear, angular acc, angular vel.
        add_bands(
            &mut page,
            TestBands {
                linear_g: [band(0), band(1), band(2)],
                angular_acc: [band(3), band(4), band(5)],
                angular_vel: [band(6), band(7), band(8)],
            },
        );
    }
    for c in &mut page.charts {
        c.x_range = fig.x_range;
        c.markers.extend(fig.markers.iter().cloned());
        c.levels.extend(fig.levels.iter().cloned());
    }
    let svg = page_svg(&page)?;
    Ok((rec.name, summary.cloned(), svg))
}

/// The page of a test series: one self-contained `index.html`
/// ([`crate::html_index`]) with napinj's summary table (the rows of the
/// series' records, found by name) and each trace's six-panel page, in the
/// order of [`Figure::files`]. Titled by [`Figure::title`], else by the
/// files' names.
pub fn draw_series_html(fig: &Figure) -> Result<String, FigureError> {
    if fig.files.is_empty() {
        return Err(FigureError::NoFiles);
    }
    let mut sections = Vec::with_capacity(fig.files.len());
    for path in &fig.files {
        let (name, summary, page) = six_of(fig, path, true)?;
        sections.push(TestSection {
            name,
            summary,
            page,
        });
    }
    let title = match &fig.title {
        Some(t) => t.clone(),
        None => {
            let names: Vec<&str> = sections.iter().map(|s| s.name.as_str()).collect();
            cut_title(&names.join(", "))
        }
    };
    Ok(html_index(&title, &sections))
}

/// The parameters to read of a record of `kind`, checked.
fn params_of(fig: &Figure, name: &str, kind: RecordKind) -> Result<Vec<String>, FigureError> {
    if kind == RecordKind::Channel {
        return Ok(vec![CHANNEL_PARAM.to_string()]);
    }
    if fig.params.is_empty() {
        return Err(FigureError::NoParam {
            name: name.to_string(),
            kind: kind.describe(),
            valid: kind.params().join(" "),
        });
    }
    fig.params
        .iter()
        .map(|p| check_param(name, kind, p))
        .collect()
}

/// Reads `path` with the parameters `fig` asks for. The kind is known only
/// once the file is read, so the record is read with every name asked, and
/// a name of another kind's is refused by the reader with this file's
/// valid names.
fn read_for(fig: &Figure, path: &str) -> Result<Record, FigureError> {
    let asked: Vec<&str> = fig.params.iter().map(String::as_str).collect();
    let rec = read_record(path, &asked, fig.read)?;
    // A trace or a 7-column file asked for nothing: say which it has.
    params_of(fig, &rec.name, rec.kind)?;
    Ok(rec)
}

/// |values - reference| sample by sample, the times checked equal.
fn residual(rec: &Record, reference: &Record, param: &str) -> Result<Vec<f64>, FigureError> {
    if rec.times.len() != reference.times.len() {
        return Err(FigureError::ReferenceLength {
            name: rec.name.clone(),
            len: rec.times.len(),
            reference: reference.name.clone(),
            ref_len: reference.times.len(),
        });
    }
    if let Some(index) = rec
        .times
        .iter()
        .zip(&reference.times)
        .position(|(a, b)| a != b)
    {
        return Err(FigureError::ReferenceTimes {
            name: rec.name.clone(),
            reference: reference.name.clone(),
            index,
            time: rec.times[index],
            ref_time: reference.times[index],
        });
    }
    let (Some(v), Some(r)) = (rec.param(param), reference.param(param)) else {
        // Both were read with the same names; a channel and a trace differ.
        return Err(FigureError::UnknownParam {
            name: reference.name.clone(),
            param: param.to_string(),
            kind: reference.kind.describe(),
            valid: reference.kind.params().join(" "),
        });
    };
    Ok(v.values
        .iter()
        .zip(&r.values)
        .map(|(a, b)| (a - b).abs())
        .collect())
}

/// On a log axis a curve needs a value above zero in the range drawn;
/// checked here so that the message names the file.
fn check_log(
    rec: &Record,
    param: &str,
    values: &[f64],
    range: Option<(f64, f64)>,
    residual: bool,
) -> Result<(), FigureError> {
    let (lo, hi) = range.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let any = rec
        .times
        .iter()
        .zip(values)
        .any(|(&t, &v)| t >= lo && t <= hi && v > 0.0);
    if any {
        Ok(())
    } else {
        Err(FigureError::NothingOnLog {
            name: rec.name.clone(),
            param: param.to_string(),
            what: if residual {
                "differs from the reference nowhere"
            } else {
                "has no value above zero"
            },
        })
    }
}

/// One curve before it is placed on a chart.
struct Curve<'r> {
    label: String,
    quantity: String,
    unit: String,
    times: &'r [f64],
    values: Cow<'r, [f64]>,
    band: Option<Band<'r>>,
}

/// The default title: the record's own for one file, else the files' names.
fn default_title(records: &[Record]) -> String {
    if let [only] = records {
        return only.title.clone();
    }
    let names: Vec<&str> = records.iter().map(|r| r.name.as_str()).collect();
    cut_title(&names.join(", "))
}

/// `all`, or its first [`MAX_TITLE`] characters and `...`.
fn cut_title(all: &str) -> String {
    if all.chars().count() <= MAX_TITLE {
        all.to_string()
    } else {
        let cut: String = all.chars().take(MAX_TITLE - 3).collect();
        format!("{cut}...")
    }
}

fn draw_overlay(fig: &Figure) -> Result<Svg, FigureError> {
    let records = fig
        .files
        .iter()
        .map(|f| read_for(fig, f))
        .collect::<Result<Vec<_>, _>>()?;
    for r in &records {
        check_range(r, fig.x_range)?;
    }
    let reference = match &fig.reference {
        Some(path) => Some(read_for(fig, path)?),
        None => None,
    };
    let several = records.len() > 1;
    let mut curves: Vec<Curve> = Vec::new();
    for rec in &records {
        for p in &rec.params {
            let label = match fig.labels.get(curves.len()) {
                Some(l) => l.clone(),
                None => match (several, rec.kind) {
                    (_, RecordKind::Channel) => rec.name.clone(),
                    (false, _) => p.name.clone(),
                    (true, _) => format!("{}: {}", rec.name, p.name),
                },
            };
            // A residual |value - reference| has no band: the sd is the
            // value's, not the difference's.
            let band = match (fig.band_k, &p.sd, &reference) {
                (Some(k), Some(sd), None) => Some(band_of(&p.values, sd, k)),
                _ => None,
            };
            let (quantity, values) = match &reference {
                Some(r) => (
                    format!("|{} - reference|", p.quantity),
                    Cow::Owned(residual(rec, r, &p.name)?),
                ),
                None => (p.quantity.clone(), Cow::Borrowed(p.values.as_slice())),
            };
            if fig.log {
                check_log(rec, &p.name, &values, fig.x_range, reference.is_some())?;
            }
            curves.push(Curve {
                label,
                quantity,
                unit: p.unit.clone(),
                times: &rec.times,
                values,
                band,
            });
        }
    }
    if fig.labels.len() > curves.len() {
        return Err(FigureError::Labels {
            labels: fig.labels.len(),
            curves: curves.len(),
        });
    }
    let mut title = fig.title.clone().unwrap_or_else(|| default_title(&records));
    // A lone curve gets no legend, so its name goes into the title.
    // (A channel's curve is named by its file, which the title has.)
    if let (None, [only]) = (&fig.title, curves.as_slice()) {
        if records.iter().all(|r| r.name != only.label) {
            title = format!("{title}: {}", only.label);
        }
    }
    if let (None, Some(r)) = (&fig.title, &reference) {
        title = format!("{title}, residual against {}", r.name);
    }
    // One chart per quantity and unit, in the order they first appear.
    let mut groups: Vec<(String, String, Vec<Curve>)> = Vec::new();
    for c in curves {
        match groups
            .iter_mut()
            .find(|g| g.0 == c.quantity && g.1 == c.unit)
        {
            Some(g) => g.2.push(c),
            None => groups.push((c.quantity.clone(), c.unit.clone(), vec![c])),
        }
    }
    let one = groups.len() == 1;
    let charts: Vec<Chart> = groups
        .into_iter()
        .map(|(quantity, _, curves)| {
            let mut chart =
                Chart::new(if one { title.clone() } else { quantity.clone() }, quantity);
            let n = curves.len();
            for (i, c) in curves.into_iter().enumerate() {
                chart.series.push(Series {
                    label: c.label,
                    unit: c.unit,
                    times: Cow::Borrowed(c.times),
                    values: c.values,
                    band: c.band,
                    color: None,
                    width: (fig.wide_first && n > 1 && i == 0).then_some(FIRST_CURVE_WIDTH),
                });
            }
            chart.markers = fig.markers.clone();
            chart.levels = fig.levels.clone();
            chart.x_range = fig.x_range;
            chart.y_range = fig.y_range;
            if fig.log {
                chart.y_scale = YScale::Log;
            }
            chart
        })
        .collect();
    if one {
        let chart = charts.first().ok_or(FigureError::NoFiles)?;
        Ok(chart_svg(chart, CHART_SIZE)?)
    } else {
        Ok(page_svg(&Page {
            title,
            columns: 1,
            panel: CHART_SIZE,
            charts,
        })?)
    }
}

/// The row of `rows` for the record `record` by name only (see
/// [`summary_for`]), as a series needs.
fn summary_named<'s>(
    rows: &'s [Summary],
    summary: &str,
    record: &str,
) -> Result<&'s Summary, FigureError> {
    find_by_name(rows, record).ok_or_else(|| no_row(rows, summary, record))
}

/// The row whose `record` is the record's display name, or its file name,
/// or that without the extension (tried in that order).
fn find_by_name<'s>(rows: &'s [Summary], record: &str) -> Option<&'s Summary> {
    let path = std::path::Path::new(record);
    let file = path.file_name().and_then(|s| s.to_str());
    let stem = path.file_stem().and_then(|s| s.to_str());
    [Some(record), file, stem]
        .into_iter()
        .flatten()
        .find_map(|name| rows.iter().find(|r| r.record == name))
}

fn no_row(rows: &[Summary], summary: &str, record: &str) -> FigureError {
    FigureError::SummaryRecord {
        summary: summary.to_string(),
        record: record.to_string(),
        records: if rows.is_empty() {
            "none".to_string()
        } else {
            rows.iter()
                .map(|r| r.record.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        },
    }
}

/// The row of `rows` (read from `summary`) for the record `record` (a
/// display name): the row whose `record` is that name, or its file name, or
/// its file name without the extension. A summary of one row whose record
/// is `<stdin>`, or a record read from stdin, cannot be told by name: the
/// lone row is taken then; any other lone row of another name is refused
/// (it is another test's: its HIC window would be drawn on this one).
pub fn summary_for<'s>(
    rows: &'s [Summary],
    summary: &str,
    record: &str,
) -> Result<&'s Summary, FigureError> {
    const STDIN: &str = "<stdin>";
    if let [only] = rows {
        if only.record == STDIN || record == STDIN {
            return Ok(only);
        }
    }
    find_by_name(rows, record).ok_or_else(|| no_row(rows, summary, record))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_band_is_value_plus_minus_k_sd_and_the_page_bands_only_components() {
        let b = band_of(&[1.0, -2.0], &[0.5, 0.25], 2.0);
        assert_eq!(b.lower.as_ref(), &[0.0, -2.5]);
        assert_eq!(b.upper.as_ref(), &[2.0, -1.5]);
        assert_eq!(b.label.as_deref(), Some("±2 sd"));
        assert_eq!(
            band_of(&[0.0], &[1.0], 1.96).label.as_deref(),
            Some("±1.96 sd")
        );
        let t = [0.0, 1.0];
        let v = [1.0, 2.0];
        let traces = TestTraces {
            title: "t",
            times: &t,
            linear_g: [&v; 3],
            angular_acc: [&v; 3],
            angular_vel: [&v; 3],
        };
        let mut page = six_panel(&traces, None).unwrap();
        let one = || Some(band_of(&v, &[1.0, 1.0], 2.0));
        add_bands(
            &mut page,
            TestBands {
                linear_g: [one(), None, one()],
                angular_acc: [one(), one(), one()],
                angular_vel: [None, None, one()],
            },
        );
        let banded: Vec<Vec<bool>> = page
            .charts
            .iter()
            .map(|c| c.series.iter().map(|s| s.band.is_some()).collect())
            .collect();
        // Panels: linear x, y, z, resultant; angular acc x y z + resultant;
        // angular vel x y z + resultant.
        assert_eq!(
            banded,
            vec![
                vec![true],
                vec![false],
                vec![true],
                vec![false],
                vec![true, true, true, false],
                vec![false, false, true, false],
            ]
        );
    }

    #[test]
    fn the_row_of_a_record_is_found_by_its_name() {
        let row = |r: &str| {
            nap_io::summary::from_values(r.to_string(), &[1.0; nap_core::criteria::VALUES])
        };
        let rows = vec![row("a.csv"), row("b")];
        assert_eq!(
            summary_for(&rows, "s.csv", "dir/a.csv").unwrap().record,
            "a.csv"
        );
        assert_eq!(
            summary_for(&rows, "s.csv", "dir/b.csv").unwrap().record,
            "b"
        );
        assert_eq!(
            summary_for(&rows, "s.csv", "c.csv")
                .unwrap_err()
                .to_string(),
            "s.csv: no row for the record c.csv; its records: a.csv, b"
        );
        // One row of another name: another test's, refused; one row read
        // from stdin, or a record read from stdin: taken.
        assert_eq!(
            summary_for(&rows[..1], "s.csv", "c.csv")
                .unwrap_err()
                .to_string(),
            "s.csv: no row for the record c.csv; its records: a.csv"
        );
        let piped = vec![row("<stdin>")];
        assert_eq!(
            summary_for(&piped, "s.csv", "c.csv").unwrap().record,
            "<stdin>"
        );
        assert_eq!(
            summary_for(&rows[..1], "s.csv", "<stdin>").unwrap().record,
            "a.csv"
        );
        assert!(summary_named(&rows[..1], "s.csv", "c.csv").is_err());
        assert_eq!(
            summary_named(&rows[..1], "s.csv", "x/a.csv")
                .unwrap()
                .record,
            "a.csv"
        );
    }
}
