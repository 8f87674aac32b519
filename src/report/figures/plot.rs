//! One SVG writer for every figure, on `plotters`' SVG backend.
//!
//! The page is a title strip of [`TITLE_HEIGHT`] px above a grid of panels, each
//! [`PANEL_WIDTH`] × [`PANEL_HEIGHT`] px, filled by row ([`panel_areas`] gives their
//! rectangles, which the tests use to look for ink in each). Text is written as SVG
//! `<text>` in the generic `sans-serif` family: nothing here reads a font file
//! (plotters is built without its `ttf` feature and lays text out with its own
//! estimate), so the output is the same bytes on every machine.
//!
//! Series colours are saturated (never grey), so that a raster's coloured pixels are
//! the data's, not the axes' or the grid's. Line styles: solid 1.5 px, thick 3 px,
//! dashed (5 px dash, 4 px gap); the thesis's dash-dot is drawn as a long dash (10 px
//! dash, 6 px gap): plotters' dashed series has one dash length, so a true dash-dot
//! would need two overlaid series whose phases do not stay aligned along a curve.

use super::{FigureData, FigureError, Panel, Style};
use plotters::coord::ranged1d::ValueFormatter;
use plotters::prelude::*;

/// Width of one panel, px.
pub const PANEL_WIDTH: u32 = 480;
/// Height of one panel, px.
pub const PANEL_HEIGHT: u32 = 340;
/// Height of the title strip above the panels, px.
pub const TITLE_HEIGHT: u32 = 36;

/// The series colours, in order (a panel with more series reuses them).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
];

/// A panel's rectangle in the SVG's pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Area {
    /// The left edge (px).
    pub x: u32,
    /// The top edge (px).
    pub y: u32,
    /// The width (px).
    pub width: u32,
    /// The height (px).
    pub height: u32,
}

/// The SVG's size, px.
pub fn size(d: &FigureData) -> (u32, u32) {
    (
        d.columns as u32 * PANEL_WIDTH,
        TITLE_HEIGHT + d.rows() as u32 * PANEL_HEIGHT,
    )
}

/// Each panel's rectangle, in the order of `d.panels`.
pub fn panel_areas(d: &FigureData) -> Vec<Area> {
    (0..d.panels.len())
        .map(|k| Area {
            x: (k % d.columns) as u32 * PANEL_WIDTH,
            y: TITLE_HEIGHT + (k / d.columns) as u32 * PANEL_HEIGHT,
            width: PANEL_WIDTH,
            height: PANEL_HEIGHT,
        })
        .collect()
}

/// The figure as an SVG document, `title` in the strip above the panels.
pub fn svg(d: &FigureData, title: &str) -> Result<String, FigureError> {
    d.validate()?;
    let draw_err = |e: &dyn std::fmt::Display| FigureError::Draw {
        number: d.number.into(),
        message: e.to_string(),
    };
    let (w, h) = size(d);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_err(&e))?;
        let (top, body) = root.split_vertically(TITLE_HEIGHT);
        top.draw_text(
            &shorten(title, (w / 8) as usize),
            &("sans-serif", 18).into_font().color(&BLACK),
            (10, 10),
        )
        .map_err(|e| draw_err(&e))?;
        // Split by fixed sizes, not `split_evenly`, so that the areas are exactly those
        // of [`panel_areas`] (no rounding of a division).
        for (k, panel) in d.panels.iter().enumerate() {
            let (r, c) = ((k / d.columns) as u32, (k % d.columns) as u32);
            let area = body.clone().shrink(
                (c * PANEL_WIDTH, r * PANEL_HEIGHT),
                (PANEL_WIDTH, PANEL_HEIGHT),
            );
            draw_panel(&area, panel).map_err(|e| draw_err(&e))?;
        }
        root.present().map_err(|e| draw_err(&e))?;
    }
    Ok(out)
}

/// `s` cut to at most `n` characters, with an ellipsis when cut.
fn shorten(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(n.saturating_sub(1)).collect();
        t.push('…');
        t
    }
}

/// The range of the data on one axis, padded by 5 % (a flat series gets ±1 % of its
/// value, or ±1 around 0), so no curve sits on the frame.
fn range(values: impl Iterator<Item = f64>, pad: bool) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let (lo, hi) = if hi - lo > 1e-12 * hi.abs().max(lo.abs()) {
        (lo, hi)
    } else {
        let w = if lo.abs() > 0.0 { 0.01 * lo.abs() } else { 1.0 };
        (lo - w, hi + w)
    };
    let p = if pad { 0.05 * (hi - lo) } else { 0.0 };
    (lo - p)..(hi + p)
}

type PanelResult<E> = Result<(), DrawingAreaErrorKind<E>>;

/// The range of one axis: fixed, or the data's (padded on a linear axis, by a factor
/// of 1.2 on a log axis).
fn axis_range(
    fixed: Option<(f64, f64)>,
    values: impl Iterator<Item = f64>,
    log: bool,
    pad: bool,
) -> std::ops::Range<f64> {
    match fixed {
        Some((lo, hi)) => lo..hi,
        None if log => {
            let r = range(values.map(f64::ln), false);
            let p = if pad { 1.2f64.ln() } else { 0.0 };
            (r.start - p).exp()..(r.end + p).exp()
        }
        None => range(values, pad),
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
) -> PanelResult<DB::ErrorType> {
    let pts = || panel.series.iter().flat_map(|s| s.points.iter());
    let xr = axis_range(panel.x_range, pts().map(|p| p.0), panel.log_x, panel.log_x);
    let yr = axis_range(panel.y_range, pts().map(|p| p.1), panel.log_y, true);
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.title, ("sans-serif", 15))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(62);
    // One drawing routine for the four axis kinds: plotters types a log axis apart.
    let (x, y) = (xr.clone(), yr.clone());
    match (panel.log_x, panel.log_y) {
        (false, false) => draw_series(builder.build_cartesian_2d(x, y)?, panel, &xr, &yr),
        (true, false) => draw_series(
            builder.build_cartesian_2d(x.log_scale(), y)?,
            panel,
            &xr,
            &yr,
        ),
        (false, true) => draw_series(
            builder.build_cartesian_2d(x, y.log_scale())?,
            panel,
            &xr,
            &yr,
        ),
        (true, true) => draw_series(
            builder.build_cartesian_2d(x.log_scale(), y.log_scale())?,
            panel,
            &xr,
            &yr,
        ),
    }
}

fn draw_series<'a, DB, X, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<X, Y>>,
    panel: &Panel,
    xr: &std::ops::Range<f64>,
    yr: &std::ops::Range<f64>,
) -> PanelResult<DB::ErrorType>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    // A log axis gets fewer labels, written short: plotters' default puts a label at
    // every 1–9 multiple, and they overlap.
    let short = |v: &f64| crate::evidence::round_sig(*v, 3, 0.0);
    let mut mesh = chart.configure_mesh();
    if panel.log_x {
        mesh.x_labels(6).x_label_formatter(&short);
    }
    if panel.log_y {
        mesh.y_labels(6).y_label_formatter(&short);
    }
    // A log axis's minor lines crowd into grey bands: only its major lines are drawn.
    let light = if panel.log_x || panel.log_y {
        WHITE
    } else {
        RGBColor(238, 238, 238)
    };
    mesh.x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .light_line_style(light)
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()?;
    for (i, s) in panel.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let p = s.points.iter().copied();
        let anno = match s.style {
            Style::Solid => chart.draw_series(LineSeries::new(p, color.stroke_width(2)))?,
            Style::Thick => chart.draw_series(LineSeries::new(p, color.stroke_width(3)))?,
            Style::Dashed => {
                chart.draw_series(DashedLineSeries::new(p, 5, 4, color.stroke_width(2)))?
            }
            Style::DashDot => {
                chart.draw_series(DashedLineSeries::new(p, 10, 6, color.stroke_width(2)))?
            }
            Style::Points => chart.draw_series(p.map(|q| Circle::new(q, 2, color.filled())))?,
            Style::OpenPoints => {
                chart.draw_series(p.map(|q| Circle::new(q, 3, color.stroke_width(1))))?
            }
            Style::Segments => chart.draw_series(
                s.points
                    .chunks_exact(2)
                    .map(|c| PathElement::new(vec![c[0], c[1]], color.stroke_width(2))),
            )?,
        };
        let style = s.style;
        anno.label(s.name.as_str()).legend(move |(x, y)| {
            let marker: DynElement<'static, DB, (i32, i32)> = match style {
                Style::Points => Circle::new((x + 8, y), 3, color.filled()).into_dyn(),
                Style::OpenPoints => Circle::new((x + 8, y), 3, color.stroke_width(1)).into_dyn(),
                _ => PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2)).into_dyn(),
            };
            marker
        });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .position(legend_corner(panel, xr, yr))
        .label_font(("sans-serif", 12))
        .draw()?;
    Ok(())
}

/// The corner of the plot with the fewest points under the legend's box (its size
/// estimated from the longest name and the number of entries, in a plot area of about
/// 400 × 255 px), ties to the upper right, so the legend hides the least data.
fn legend_corner(
    panel: &Panel,
    xr: &std::ops::Range<f64>,
    yr: &std::ops::Range<f64>,
) -> SeriesLabelPosition {
    let unit = |v: f64, r: &std::ops::Range<f64>, log: bool| {
        if log {
            (v.ln() - r.start.ln()) / (r.end.ln() - r.start.ln())
        } else {
            (v - r.start) / (r.end - r.start)
        }
    };
    let pts: Vec<(f64, f64)> = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .map(|(x, y)| (unit(*x, xr, panel.log_x), unit(*y, yr, panel.log_y)))
        .collect();
    let longest = panel
        .series
        .iter()
        .map(|s| s.name.chars().count())
        .max()
        .unwrap_or(0);
    let w = ((longest as f64 * 6.5 + 45.0) / 400.0).min(0.9);
    let h = ((panel.series.len() as f64 * 15.0 + 12.0) / 255.0).min(0.9);
    let count = |right: bool, top: bool| {
        pts.iter()
            .filter(|(u, v)| {
                (if right { *u >= 1.0 - w } else { *u <= w })
                    && (if top { *v >= 1.0 - h } else { *v <= h })
            })
            .count()
    };
    [
        (SeriesLabelPosition::UpperRight, count(true, true)),
        (SeriesLabelPosition::UpperLeft, count(false, true)),
        (SeriesLabelPosition::LowerRight, count(true, false)),
        (SeriesLabelPosition::LowerLeft, count(false, false)),
    ]
    .into_iter()
    .min_by_key(|(_, n)| *n)
    .map_or(SeriesLabelPosition::UpperRight, |(p, _)| p)
}
