//! Charts and pages to SVG with plotters, one job a module:
//!
//! * `prepare`: each chart checked in full before anything is drawn, so bad
//!   input gives an error and no picture; its ranges and colours;
//! * `layout`: its pixel layout (ticks in proportion to the plot, the y
//!   labels' width, the legend's rows);
//! * `chart`: its drawing, bottom to top: the title, a legend row between
//!   the title and the plot (`legend`: outside the data, so it never hides
//!   a peak), the axes with our own ticks (`axes`, module `ticks`), the
//!   shaded windows, bands and reference levels (`regions`), the curves
//!   (`curves`: decimated per pixel column, module `decimate`, and clipped
//!   to the plot), the frame round the plot, and the markers with their
//!   labels placed clear of each other (`labels`);
//! * `style`: the sizes, colours and drawing primitives they share.
//!
//! plotters places everything on whole pixels and writes numbers with Rust's
//! shortest round-trip formatting, and we add nothing that varies (no
//! times, no random ids), so the same input gives the same bytes.

mod axes;
mod chart;
mod curves;
mod labels;
mod layout;
mod legend;
mod prepare;
mod regions;
mod style;

use crate::font;
use crate::model::{Chart, Page, Size, Svg};
use crate::PlotError;
use chart::draw_chart;
use layout::plan;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use prepare::prepare;
use style::{draw_err, font, PAGE_TITLE_HEIGHT, PAGE_TITLE_SIZE};

/// One chart as an SVG of `size` pixels ([`crate::CHART_SIZE`] is the
/// default of the tools).
pub fn chart_svg(chart: &Chart, size: Size) -> Result<Svg, PlotError> {
    let prepared = prepare(chart)?;
    check_size(size)?;
    font::register()?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (size.width, size.height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let plan = plan(&root, &prepared)?;
        draw_chart(&root, &prepared, plan, 0)?;
        root.present().map_err(draw_err)?;
    }
    Ok(Svg(out))
}

/// Smallest picture or panel: below this no chart fits its labels.
const MIN_SIZE: u32 = 200;
/// Largest: an SVG that no viewer opens is no use.
const MAX_SIZE: u32 = 20_000;

fn check_size(size: Size) -> Result<(), PlotError> {
    let ok = |v| (MIN_SIZE..=MAX_SIZE).contains(&v);
    if ok(size.width) && ok(size.height) {
        Ok(())
    } else {
        Err(PlotError::BadLayout {
            why: format!(
                "size {}x{} is outside {MIN_SIZE}..{MAX_SIZE} pixels a side",
                size.width, size.height
            ),
        })
    }
}

/// A page of charts as one SVG: the title across the top, then the charts
/// row by row, `page.columns` to a row, each `page.panel` pixels.
pub fn page_svg(page: &Page) -> Result<Svg, PlotError> {
    if page.charts.is_empty() {
        return Err(PlotError::BadLayout {
            why: format!("page \"{}\" has no charts", page.title),
        });
    }
    if page.columns == 0 {
        return Err(PlotError::BadLayout {
            why: format!("page \"{}\" has zero columns", page.title),
        });
    }
    check_size(page.panel)?;
    let prepared = page
        .charts
        .iter()
        .map(prepare)
        .collect::<Result<Vec<_>, _>>()?;
    font::register()?;
    let cols = page.columns.min(page.charts.len() as u32);
    let rows = (page.charts.len() as u32).div_ceil(cols);
    let width = cols * page.panel.width;
    let height = PAGE_TITLE_HEIGHT + rows * page.panel.height;
    check_size(Size { width, height })?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        root.draw_text(
            &page.title,
            &font(PAGE_TITLE_SIZE)
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Center)),
            (width as i32 / 2, PAGE_TITLE_HEIGHT as i32 / 2),
        )
        .map_err(draw_err)?;
        let (_, body) = root.split_vertically(PAGE_TITLE_HEIGHT);
        let panels = body.split_evenly((rows as usize, cols as usize));
        let plans = panels
            .iter()
            .zip(&prepared)
            .map(|(area, p)| plan(area, p))
            .collect::<Result<Vec<_>, _>>()?;
        // Legend height per page row: the most any panel of it needs.
        let mut row_legend = vec![0; rows as usize];
        for (i, pl) in plans.iter().enumerate() {
            let r = i / cols as usize;
            if let Some(m) = row_legend.get_mut(r) {
                *m = pl.rows.max(*m);
            }
        }
        for (i, ((area, p), pl)) in panels.iter().zip(&prepared).zip(plans).enumerate() {
            let min_rows = row_legend.get(i / cols as usize).copied().unwrap_or(0);
            draw_chart(area, p, pl, min_rows)?;
        }
        root.present().map_err(draw_err)?;
    }
    Ok(Svg(out))
}
