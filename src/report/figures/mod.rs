//! The thesis's figures regenerated from the crate's own models (issue #14).
//!
//! Each [`Figure`] of the registry ([`all`]) pairs the thesis's number and caption with
//! a note on what the caption leaves open (periods, initial states, horizons) and a
//! function computing its *data*: a [`FigureData`], panels → series → points, with
//! nothing about drawing in it. [`plot::svg`] draws any of them with `plotters`' SVG
//! backend; [`FigureData::csv`] writes the points; [`FigureData::snapshot`] rounds and
//! decimates them for the insta goldens (`tests/figures.rs`), so a golden records the
//! numbers behind a figure, never its pixels.
//!
//! Where a figure needs a printed formula that `docs/errata.md` lists as wrong, the
//! corrected curve is drawn and the printed one beside it, dashed (or, in a scatter,
//! with open markers: Figure 5.9's printed map (5.52), E14), where the two differ
//! visibly; a figure's note says where they coincide (Figure 3.7, E9).

mod ch4;
mod ch5;
mod harness;
pub use ch5::COMPONENTS;
pub use harness::sweep_figure;
pub mod plot;

use crate::error::Error;
use crate::evidence::round_sig;
use serde::Serialize;
use std::fmt::Write;

/// How a series is drawn; the thesis's own line styles where its caption names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Style {
    /// A solid line (the exact solution, the corrected formula).
    Solid,
    /// A thick solid line (Figure 4.6's averaged solutions).
    Thick,
    /// A dashed line (a printed formula where it differs from the corrected one).
    Dashed,
    /// A dash-dot line (the averaged solutions of Figure 4.1).
    DashDot,
    /// Filled markers without a line (the scatters of Figures 5.3 and 5.9).
    Points,
    /// Open markers without a line (a printed map's predictions beside a fitted one's).
    OpenPoints,
    /// Line segments between successive pairs of points, `(p₀, p₁), (p₂, p₃), …`:
    /// error bars, and the edges of a band.
    Segments,
}

/// One curve or scatter of a panel, in the units of its panel's axis labels.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend's text.
    pub name: String,
    /// How it is drawn.
    pub style: Style,
    /// `(x, y)` in the panel's units; finite (checked by [`FigureData::validate`]).
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A series of `points` named `name`, drawn as `style`.
    pub fn new(name: impl Into<String>, style: Style, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            style,
            points,
        }
    }
}

/// One plot of a figure: axis labels (with units) and its series.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// The panel's title.
    pub title: String,
    /// The x axis's label, with its unit.
    pub x_label: String,
    /// The y axis's label, with its unit.
    pub y_label: String,
    /// The series drawn, in legend order.
    pub series: Vec<Series>,
    /// Logarithmic axes (every value of that axis must then be > 0).
    pub log_x: bool,
    /// The y axis logarithmic.
    pub log_y: bool,
    /// Fixed axis ranges instead of the data's (the unit disk's panel keeps its circle
    /// round).
    pub x_range: Option<(f64, f64)>,
    /// The y axis's fixed range.
    pub y_range: Option<(f64, f64)>,
}

impl Panel {
    /// An empty panel with linear axes and the data's ranges.
    pub fn new(title: impl Into<String>, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            log_x: false,
            log_y: false,
            x_range: None,
            y_range: None,
        }
    }
    /// Adds a series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    /// Both axes logarithmic.
    pub fn log_log(mut self) -> Self {
        self.log_x = true;
        self.log_y = true;
        self
    }
    /// The x axis logarithmic.
    pub fn log_x(mut self) -> Self {
        self.log_x = true;
        self
    }
    /// Fixed ranges for both axes.
    pub fn ranges(mut self, x: (f64, f64), y: (f64, f64)) -> Self {
        self.x_range = Some(x);
        self.y_range = Some(y);
        self
    }
}

/// Widest ratio of largest to smallest value a log axis draws: 60 decades (plotters
/// lays out every decade's lines; a span of 600, from hostile data, takes minutes).
pub const MAX_LOG_SPAN: f64 = 1e60;

/// A value a log axis can place: positive and within 1e±290 (a padded end stays normal).
pub fn log_drawable(v: f64) -> bool {
    (1e-290..=1e290).contains(&v)
}

/// The data behind one figure: its panels on a grid of `columns` columns, filled by row.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureData {
    /// The thesis's figure number, e.g. `4.1`.
    pub number: &'static str,
    /// Panels per row.
    pub columns: usize,
    /// The panels, filled by row.
    pub panels: Vec<Panel>,
    /// The CSV `figure N --csv` wrote before this module existed (5.3, 5.9), kept byte
    /// for byte; `None`: the generic long format of [`FigureData::csv`].
    pub legacy_csv: Option<String>,
}

/// Most points one series keeps in a snapshot: enough to see a curve's shape change,
/// few enough that a golden stays a page per panel.
pub const SNAPSHOT_POINTS: usize = 24;

/// Significant digits of a snapshot: stable across platforms (the integrations are
/// converged to ~1e-10), and fine enough that a changed model shows.
pub const SNAPSHOT_DIGITS: usize = 4;

/// A figure's data rounded for a golden: per panel, per series, up to
/// [`SNAPSHOT_POINTS`] points as `[x, y]` text.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Snapshot {
    /// The figure's number.
    pub figure: String,
    /// Its panels.
    pub panels: Vec<SnapshotPanel>,
}

/// One panel of a [`Snapshot`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SnapshotPanel {
    /// The panel's title.
    pub title: String,
    /// The x axis's label.
    pub x: String,
    /// The y axis's label.
    pub y: String,
    /// Its series.
    pub series: Vec<SnapshotSeries>,
}

/// One series of a [`SnapshotPanel`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SnapshotSeries {
    /// The legend's text.
    pub name: String,
    /// How it is drawn.
    pub style: Style,
    /// How many points the figure draws (the snapshot keeps a subset).
    pub points: usize,
    /// Up to [`SNAPSHOT_POINTS`] of its points, as `[x, y]` rounded to
    /// [`SNAPSHOT_DIGITS`] significant digits.
    pub sample: Vec<[String; 2]>,
}

impl FigureData {
    /// Every point finite, every panel with at least one series of at least one point:
    /// a figure that would draw a NaN or an empty panel is an error, not a picture.
    pub fn validate(&self) -> Result<(), FigureError> {
        for p in &self.panels {
            if p.series.iter().all(|s| s.points.is_empty()) {
                return Err(FigureError::Data {
                    number: self.number.into(),
                    reason: format!("panel `{}` has no points", p.title),
                });
            }
            for s in &p.series {
                if let Some(q) = s.points.iter().find(|(x, y)| {
                    !x.is_finite()
                        || !y.is_finite()
                        || (p.log_x && !log_drawable(*x))
                        || (p.log_y && !log_drawable(*y))
                }) {
                    return Err(FigureError::Data {
                        number: self.number.into(),
                        reason: format!(
                            "series `{}` of panel `{}` has a non-finite point, or one outside [1e-290, 1e290] on a log axis: ({}, {})",
                            s.name, p.title, q.0, q.1
                        ),
                    });
                }
            }
        }
        for p in &self.panels {
            let span = |log: bool, pick: fn(&(f64, f64)) -> f64| {
                let vs = p.series.iter().flat_map(|s| s.points.iter()).map(pick);
                let (lo, hi) = vs.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
                log && hi / lo > MAX_LOG_SPAN
            };
            if span(p.log_x, |q| q.0) || span(p.log_y, |q| q.1) {
                return Err(FigureError::Data {
                    number: self.number.into(),
                    reason: format!(
                        "panel `{}` spans more than {MAX_LOG_SPAN:e} on a log axis",
                        p.title
                    ),
                });
            }
        }
        if self.panels.is_empty() || self.columns == 0 {
            return Err(FigureError::Data {
                number: self.number.into(),
                reason: "no panels".into(),
            });
        }
        Ok(())
    }

    /// Rows of the panel grid.
    pub fn rows(&self) -> usize {
        self.panels.len().div_ceil(self.columns.max(1))
    }

    /// The points as CSV: `panel,series,x,y` with the panel's title and the series'
    /// name, `x` and `y` in the panel's units to 9 significant digits; or the legacy
    /// format of Figures 5.3 and 5.9.
    pub fn csv(&self) -> String {
        if let Some(s) = &self.legacy_csv {
            return s.clone();
        }
        let mut s = String::from("panel,series,x,y\n");
        for p in &self.panels {
            for q in &p.series {
                for (x, y) in &q.points {
                    let _ = writeln!(
                        s,
                        "{},{},{:.8e},{:.8e}",
                        csv_field(&p.title),
                        csv_field(&q.name),
                        x,
                        y
                    );
                }
            }
        }
        s
    }

    /// Rounded and decimated for a golden: [`SNAPSHOT_POINTS`] evenly spaced points
    /// (by index, first and last kept) of each series, [`SNAPSHOT_DIGITS`] digits;
    /// values below 1e-9 of the series' largest (rounded down to a power of ten) are shown as
    /// `< floor` (round-off).
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            figure: self.number.into(),
            panels: self
                .panels
                .iter()
                .map(|p| SnapshotPanel {
                    title: p.title.clone(),
                    x: p.x_label.clone(),
                    y: p.y_label.clone(),
                    series: p
                        .series
                        .iter()
                        .map(|s| {
                            let scale = s
                                .points
                                .iter()
                                .fold(0.0f64, |m, (x, y)| m.max(x.abs()).max(y.abs()));
                            // A power of ten, so that the golden reads `< 1e-9`.
                            let floor = if scale > 0.0 {
                                10f64.powf((1e-9 * scale).log10().floor())
                            } else {
                                0.0
                            };
                            SnapshotSeries {
                                name: s.name.clone(),
                                style: s.style,
                                points: s.points.len(),
                                sample: decimate(&s.points, SNAPSHOT_POINTS)
                                    .into_iter()
                                    .map(|(x, y)| {
                                        [
                                            round_sig(x, SNAPSHOT_DIGITS, floor),
                                            round_sig(y, SNAPSHOT_DIGITS, floor),
                                        ]
                                    })
                                    .collect(),
                            }
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}

/// `n` points of `p` evenly spaced by index, the first and the last included.
fn decimate(p: &[(f64, f64)], n: usize) -> Vec<(f64, f64)> {
    if p.len() <= n || n < 2 {
        return p.to_vec();
    }
    (0..n).map(|k| p[k * (p.len() - 1) / (n - 1)]).collect()
}

/// A CSV field: quoted when it holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Why a figure could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// No figure of that number in the registry.
    #[error("no figure `{number}` (available: {available})")]
    Unknown {
        /// The number asked for.
        number: String,
        /// The registry's numbers.
        available: String,
    },
    /// A model failed while computing the figure's data.
    #[error("figure {number}: {source}")]
    Compute {
        /// The figure's number.
        number: String,
        /// The model's error.
        #[source]
        source: Error,
    },
    /// The data is unfit to draw (a NaN, an empty panel).
    #[error("figure {number}: {reason}")]
    Data {
        /// The figure's number.
        number: String,
        /// What is wrong with the data.
        reason: String,
    },
    /// The plotting library failed (it should not on an in-memory SVG).
    #[error("figure {number}: drawing failed: {message}")]
    Draw {
        /// The figure's number.
        number: String,
        /// The library's message.
        message: String,
    },
}

/// One figure of the thesis: number, caption (as printed), what was chosen where the
/// caption is silent, and the computation of its data.
#[derive(Clone, Copy)]
pub struct Figure {
    /// The thesis's figure number, e.g. `4.1`.
    pub number: &'static str,
    /// The caption as printed.
    pub caption: &'static str,
    /// Parameters the caption does not give, and how the crate reads the figure.
    pub note: &'static str,
    compute: fn() -> Result<FigureData, Error>,
}

impl std::fmt::Debug for Figure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Figure")
            .field("number", &self.number)
            .field("caption", &self.caption)
            .finish()
    }
}

impl Figure {
    /// The figure's data, validated.
    pub fn data(&self) -> Result<FigureData, FigureError> {
        let d = (self.compute)().map_err(|source| FigureError::Compute {
            number: self.number.into(),
            source,
        })?;
        d.validate()?;
        Ok(d)
    }
}

/// Every figure the crate regenerates, in the thesis's order.
pub fn all() -> Vec<Figure> {
    let mut v = ch4::figures();
    v.extend(ch5::figures());
    v.extend(harness::figures());
    v.sort_by_key(|f| number_key(f.number));
    v
}

/// `"4.12"` → `(4, 12)`, so 4.12 sorts after 4.9; the harness's `H.N` after the
/// thesis's figures.
fn number_key(n: &str) -> (u32, u32) {
    let (a, b) = n.split_once('.').unwrap_or((n, "0"));
    (a.parse().unwrap_or(u32::MAX), b.parse().unwrap_or(0))
}

/// The figure numbered `number` (e.g. "4.1"), or [`FigureError::Unknown`] listing those
/// that exist.
pub fn find(number: &str) -> Result<Figure, FigureError> {
    let figures = all();
    figures
        .iter()
        .find(|f| f.number == number)
        .copied()
        .ok_or_else(|| FigureError::Unknown {
            number: number.into(),
            available: figures
                .iter()
                .map(|f| f.number)
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// `figure list`: one line per figure, `NUMBER  CAPTION`.
pub fn listing() -> String {
    all()
        .iter()
        .map(|f| format!("{}  {}\n", f.number, f.caption))
        .collect()
}

/// `n + 1` equally spaced values from `a` to `b`.
fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|k| a + (b - a) * k as f64 / n as f64).collect()
}
