//! napplot: pictures of traces, 7-column files and channels, as SVG or PNG. The
//! reading and the chart assembly are `nap_plot::figure` (over nap-io's
//! readers); this file is the command line.

use crate::cli::{figure_error, main_with, parse_finite, parse_step};
use anyhow::{bail, Result};
use clap::{Parser, ValueEnum};
use nap_io::output::create_output;
use nap_io::summary::read_csv_path;
use nap_plot::{draw_figure, draw_series_html, sig4, svg_to_png, Figure, Layout, Level, Marker};
use std::io::Write;
use std::process::ExitCode;

/// Draws traces, 7-column files and channel files against time, as SVG or
/// PNG: chosen parameters with several files overlaid, their residuals
/// against a reference, or the six-panel page of a test.
///
/// FILE is a trace (naplab's or napfld's output, csv or report layout), a
/// 7-column experimental file or a channel (ASCII list or UDS-1992; nap-io's
/// channel formats); the kind is detected. --param chooses what to draw of
/// a trace (wx wy wz rx ry rz wdotx wdoty wdotz qdotx qdoty qdotz gdotx
/// gdoty gdotz, any case) or of a 7-column file (ax ay az wdotx wdoty
/// wdotz); a channel is its one signal.
///
/// Units as drawn: time in s; linear acceleration in g (a trace's r* and
/// q*; a 7-column file's in/s^2 divided by g = 386.089 in/s^2; a channel's
/// stated unit converted); angular acceleration in rad/s^2; angular
/// velocity in rad/s. Curves of one unit share a chart; other units get a
/// chart each, stacked.
///
/// --page six draws a trace's page: linear x, y, z, their resultant (HIC
/// windows shaded and the peak marked from napinj's --summary row), angular
/// acceleration and angular velocity with resultants. With -o OUT.html and
/// several FILEs it writes the page of a test series: napinj's summary
/// table (sortable, units in the header) and each FILE's six panels, one
/// self-contained file that fetches nothing. The output's extension chooses
/// SVG, PNG or HTML; the same input gives the same bytes.
///
/// A trace with bands (napfld --covariance's csv: the 16 columns, then
/// sd_wx ... sd_wdotz) draws each of wx wy wz rx ry rz wdotx wdoty wdotz
/// with a shaded band of value +- K sd (--band-k, default 2; --no-band for
/// none), in the sd's unit, which is its column's: rad/s, g, rad/s^2. The
/// measured q*, g* have no sd and get no band, nor do a residual
/// (--reference) and the page's resultants (the file has no sd of a norm).
#[derive(Parser, Debug)]
#[command(
    version,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExamples (from the repository root; Test 20 of the report, Figures 66 and 67):\n  \
        naplab --errors testdata/erterm/ERTERM012.DAT --wdot-y halfsine:10000,0.1 --acc-x halfsine:50,0.1 -o lab.csv\n  \
        creatmat testdata/erterm/ERTERM012.DAT | napfld --coef - --input lab.csv -o fld.csv\n  \
        napplot --param wdoty --param gdoty lab.csv --mark '0.0715,14688,report: 14,688 rad/s^2' -o fig66.svg\n  \
        napplot --param wdoty lab.csv fld.csv --label true --label corrected --wide-first -o fig67.png\n  \
        napplot --param wdoty --reference lab.csv fld.csv --log -o residual.svg\n  \
        napplot --page six fld.csv --x-range 0,0.1 -o page.svg\n  \
        naptol --bias 0.1 --scale 1% --cross 1% --location 0.002 --arms 1.5 -o tol.cov\n  \
        creatmat testdata/erterm/ERTERM012.DAT | napfld --coef - --input lab.csv --covariance tol.cov --draws 200 -o bands.csv\n  \
        napplot --param wdoty bands.csv --band-k 3 -o band.svg\n  \
        napplot --page six lab.csv fld.csv --title 'Test 20, true and corrected' -o index.html"
)]
struct Args {
    /// Parameter to draw of each trace or 7-column file (any case); repeat
    /// for several.
    #[arg(short, long = "param", value_name = "NAME")]
    params: Vec<String>,
    /// Files to draw, overlaid in this order (`-` is stdin).
    #[arg(required = true, value_name = "FILE")]
    files: Vec<String>,
    /// Legend text of each curve, in drawing order: each FILE's parameters
    /// in --param order, file after file (default: FILE: NAME).
    #[arg(long = "label", value_name = "TEXT")]
    labels: Vec<String>,
    /// A page layout instead of an overlay: `six`, the test's six panels.
    #[arg(long, value_enum, conflicts_with_all = ["params", "log", "reference"])]
    page: Option<PageArg>,
    /// napinj's summary CSV: shades the HIC15/HIC36 windows and marks the
    /// peaks on the page (its row is the record's, by name).
    #[arg(long, value_name = "S.csv", requires = "page")]
    summary: Option<String>,
    /// Title (default: the record's header, or the files' names).
    #[arg(long, value_name = "TEXT")]
    title: Option<String>,
    /// Logarithmic y axis (values at or below zero leave a gap).
    #[arg(long)]
    log: bool,
    /// Draw the first curve of each chart wide, so that curves lying on it
    /// stay visible (a true trace under its corrected ones).
    #[arg(long)]
    wide_first: bool,
    /// Time range drawn, s: T0,T1.
    #[arg(long, value_name = "T0,T1", value_parser = parse_range, allow_hyphen_values = true)]
    x_range: Option<(f64, f64)>,
    /// Value range drawn, in the chart's unit: V0,V1.
    #[arg(long, value_name = "V0,V1", value_parser = parse_range, allow_hyphen_values = true)]
    y_range: Option<(f64, f64)>,
    /// A published value at a time, marked on every chart: T,V[,LABEL]
    /// (s, the chart's unit). Repeatable.
    #[arg(long = "mark", value_name = "T,V[,LABEL]", value_parser = parse_mark, allow_hyphen_values = true)]
    marks: Vec<Marker>,
    /// A published value without a time, a dashed line on every chart:
    /// V[,LABEL], or a band V1..V2[,LABEL]. Repeatable.
    #[arg(long = "level", value_name = "V[..V2][,LABEL]", value_parser = parse_level, allow_hyphen_values = true)]
    levels: Vec<Level>,
    /// Draw |value - reference| against this record (same times), as
    /// napfld's --reference measures a residual.
    #[arg(long, value_name = "FILE")]
    reference: Option<String>,
    /// Sample interval of a channel that states none (an ASCII list), s;
    /// its first sample is at t = 0.
    #[arg(long, value_name = "S", value_parser = parse_step)]
    dt: Option<f64>,
    /// PNG pixels per SVG pixel (2 for high-density screens and print).
    #[arg(long, value_name = "K", default_value_t = 1.0, value_parser = parse_scale)]
    scale: f32,
    /// Width of the bands round a trace with bands' curves: value +- K sd
    /// (K > 0; 2 covers about 95 % of a normal error).
    #[arg(long, value_name = "K", default_value_t = nap_plot::DEFAULT_BAND_K, value_parser = parse_band_k)]
    band_k: f64,
    /// Draw no band, even for a trace with bands.
    #[arg(long, conflicts_with = "band_k")]
    no_band: bool,
    /// Output: OUT.svg, OUT.png, or OUT.html for the page of a series with
    /// --page six (default stdout, SVG; `-` is stdout).
    #[arg(short, long, value_name = "OUT.svg|OUT.png|OUT.html", value_parser = parse_output)]
    output: Option<Output>,
}

/// A page layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum PageArg {
    /// Linear x, y, z and resultant (g), angular acceleration (rad/s^2) and
    /// angular velocity (rad/s).
    Six,
}

/// What the output holds, by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Svg,
    Png,
    Html,
}

/// The output and its kind.
#[derive(Debug, Clone)]
struct Output {
    path: Option<String>,
    kind: Kind,
}

fn parse_output(s: &str) -> Result<Output, String> {
    if s == "-" {
        return Ok(Output {
            path: None,
            kind: Kind::Svg,
        });
    }
    let ext = std::path::Path::new(s)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let kind = match ext.as_deref() {
        Some("svg") => Kind::Svg,
        Some("png") => Kind::Png,
        Some("html" | "htm") => Kind::Html,
        _ => {
            return Err(format!(
                "'{s}': the output's name must end in .svg, .png or .html"
            ))
        }
    };
    Ok(Output {
        path: Some(s.to_string()),
        kind,
    })
}

/// `A,B` with A < B, both finite.
fn parse_range(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("'{s}': expected two numbers A,B"))?;
    let (a, b) = (parse_finite(a)?, parse_finite(b)?);
    if a < b {
        Ok((a, b))
    } else {
        Err(format!("'{s}': the first number must be below the second"))
    }
}

/// `T,V[,LABEL]`; the label may hold commas.
fn parse_mark(s: &str) -> Result<Marker, String> {
    let mut it = s.splitn(3, ',');
    let (Some(t), Some(v)) = (it.next(), it.next()) else {
        return Err(format!("'{s}': expected T,V or T,V,LABEL"));
    };
    let (x, y) = (parse_finite(t)?, parse_finite(v)?);
    let label = match it.next() {
        Some(l) if !l.trim().is_empty() => l.trim().to_string(),
        _ => format!("{} at {} s", sig4(y), sig4(x)),
    };
    Ok(Marker { x, y, label })
}

/// `V[,LABEL]` or `V1..V2[,LABEL]`.
fn parse_level(s: &str) -> Result<Level, String> {
    let (values, label) = match s.split_once(',') {
        Some((v, l)) => (v, Some(l.trim())),
        None => (s, None),
    };
    let (lo, hi) = match values.split_once("..") {
        Some((a, b)) => (parse_finite(a)?, parse_finite(b)?),
        None => {
            let v = parse_finite(values)?;
            (v, v)
        }
    };
    if hi < lo {
        return Err(format!(
            "'{s}': the band's upper end is below its lower end"
        ));
    }
    let label = match label {
        Some(l) if !l.is_empty() => l.to_string(),
        _ if hi > lo => format!("{} to {}", sig4(lo), sig4(hi)),
        _ => sig4(lo),
    };
    Ok(Level { lo, hi, label })
}

fn parse_scale(s: &str) -> Result<f32, String> {
    let k = parse_finite(s)?;
    if k > 0.0 && k <= f64::from(nap_plot::MAX_SCALE) {
        Ok(k as f32)
    } else {
        Err(format!(
            "'{s}': the scale must be above 0 and at most {}",
            nap_plot::MAX_SCALE
        ))
    }
}

/// K > 0, finite.
fn parse_band_k(s: &str) -> Result<f64, String> {
    let k = parse_finite(s)?;
    if k > 0.0 {
        Ok(k)
    } else {
        Err(format!("'{s}': K must be above 0"))
    }
}

fn run(args: Args) -> Result<()> {
    let (summary, summary_name) = match &args.summary {
        Some(path) => (
            Some(read_csv_path(path)?),
            nap_io::output::display_name(path, true),
        ),
        None => (None, String::new()),
    };
    let fig = Figure {
        files: args.files,
        labels: args.labels,
        params: args.params,
        layout: match args.page {
            Some(PageArg::Six) => Layout::Six,
            None => Layout::Overlay,
        },
        summary,
        summary_name,
        title: args.title,
        log: args.log,
        wide_first: args.wide_first,
        x_range: args.x_range,
        y_range: args.y_range,
        markers: args.marks,
        levels: args.levels,
        reference: args.reference,
        read: nap_plot::ReadOptions { interval: args.dt },
        band_k: (!args.no_band).then_some(args.band_k),
    };
    let output = args.output.unwrap_or(Output {
        path: None,
        kind: Kind::Svg,
    });
    // Everything is read, checked and drawn before the output exists, so a
    // failure leaves no file.
    let bytes = match output.kind {
        Kind::Html if fig.layout != Layout::Six => bail!(
            "{}: an HTML page shows the six-panel pages of a series: give --page six",
            output.path.as_deref().unwrap_or("<stdout>")
        ),
        Kind::Html => draw_series_html(&fig).map_err(figure_error)?.into_bytes(),
        Kind::Png => svg_to_png(
            draw_figure(&fig).map_err(figure_error)?.as_str(),
            args.scale,
        )?,
        Kind::Svg => draw_figure(&fig)
            .map_err(figure_error)?
            .into_string()
            .into_bytes(),
    };
    let out = create_output(output.path.as_deref())?;
    out.write_and_commit(|w| w.write_all(&bytes))?;
    Ok(())
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    main_with("napplot", || run(Args::parse()))
}
