//! The harness's own figures (issue #14): what the checks measure, drawn.
//!
//! - [`sweep_figure`]: for a record with a fitted order, the sweep on log–log axes
//!   with the fitted line `k·T^p`, and the local slopes against the order the claim
//!   holds the fit to (with its tolerance band). Drawn from the record itself
//!   ([`Evidence::sweeps`]), so it shows exactly what the verdict rests on.
//! - The registry figures `H.1`–`H.3` ([`figures`]), computed like the thesis's:
//!   Floquet multipliers of the chapter-4 examples' orbits and the blowfly's hover
//!   orbit in the unit disk with their error bars; Brockett's certificate for
//!   Example 4.3.3 and the nonholonomic integrator (the image of the neighbourhood and
//!   the missed points); and max|μ| of the blowfly's hover orbit against the wingbeat
//!   frequency, with §4.5's 3–5× band.

use super::{Figure, FigureData, MAX_LOG_SPAN, Panel, Series, Style, linspace, log_drawable};
use crate::error::Error;
use crate::evidence::{Evidence, SweepData, round_sig};
use crate::model::catalogue::{Ex41, Ex421, Ex441, ex_4_3_1};
use crate::numerics::field::PeriodicField;
use crate::numerics::periodic_orbit::{
    ShootingOptions, find_periodic_orbit, spectral_radius_with_error,
};
use crate::theorems::brockett::{DELTAS, RADIUS, best_certificate};
use nalgebra::SVector;
use std::f64::consts::PI;

pub(super) fn figures() -> Vec<Figure> {
    vec![
        Figure {
            number: "H.1",
            caption: "Floquet multipliers of the periodic orbits in the unit disk, with their \
                      error bars",
            note: "Harness figure. Each panel: the orbit found by Newton shooting from the \
                   averaged equilibrium at one period of the example's sweep (the panel's \
                   title); its multipliers (eigenvalues of the monodromy); a radial error bar \
                   of ± the error of max|μ| (the monodromy recomputed at 100× tighter \
                   tolerances: the change of the matrix bounds every eigenvalue's for a normal \
                   monodromy), drawn to scale, so below about 1e-3 it is inside the marker; \
                   the unit circle. Stable: every marker inside the circle by more than its \
                   bar. The blowfly's 12 multipliers are those of fig-5.5/hover-orbit at 150 Hz. \
                   Example 4.3.3's PWM loop is not drawn: its feedback is not Lipschitz at its \
                   orbit, the origin (E15), so it has no monodromy (a finite-difference one \
                   there depends on the step); ex-4.3.3/certified proves its contraction in a \
                   homogeneous norm instead.",
            compute: multipliers,
        },
        Figure {
            number: "H.2",
            caption: "Brockett's condition: the image of the neighbourhood N and the points \
                      it misses",
            note: "Harness figure. N is the box |x_i|, |u_j| ≤ 0.1 of brockett/*. Left: \
                   Example 4.3.3's f(x, y, u) = (u, u³) maps N onto the curve drawn (x and y \
                   do not enter); the circles |w| = δ for δ = 0.05, 0.025, 0.0125 and on each \
                   the missed point w the branch-and-bound certificate found (proved \
                   dist(w, f(N)) ≥ δ/4). Right: the nonholonomic integrator's image projected on \
                   the (f₁, f₃) plane, the region |f₃| ≤ r² + r|u₁| between the two edges \
                   drawn (f₁ = u₁, f₃ = x u₂ − y u₁; checked on a 5⁴ grid of N), and its \
                   missed points w = (0, 0, δ), projected likewise: outside the region, so \
                   missed.",
            compute: brockett,
        },
        Figure {
            number: "H.3",
            caption: "Where averaging breaks: max|μ| of the blowfly's hover orbit against the \
                      wingbeat frequency, with the 3–5× band of §4.5",
            note: "Harness figure, computed with the atlas's point measurement (`atlas`, \
                   continuation down the frequency line) on the nominal blowfly (weight scale \
                   1): 17 wingbeat frequencies from 30 to 600 Hz, log-spaced; map refitted and \
                   K_h redesigned per frequency. Two readings of (5.23): v updated \
                   continuously, and v computed at each wingbeat's start and held (the \
                   wingbeat map's fixed point). Left: against wingbeat/bandwidth \
                   (2πf / max|λ|), with the band 3–5× dashed; right: against the frequency \
                   (the continuous reading, thick, lies under the held one above ~60 Hz). \
                   Error bars: ± the error of max|μ|. Points without an orbit are left out.",
            compute: breaking,
        },
    ]
}

/// The report's plot of a record's sweeps, or `None` when it has none: per sweep, the
/// values on log–log axes with the fitted line, and the local slopes with the expected
/// order and its tolerance band (when a requirement names them). Points ≤ 0 (at the
/// noise floor) cannot be drawn on a log axis and are left out.
pub fn sweep_figure(e: &Evidence) -> Option<FigureData> {
    let mut panels = Vec::new();
    for s in &e.sweeps {
        panels.extend(sweep_panels(s));
    }
    (!panels.is_empty()).then_some(FigureData {
        number: "record",
        columns: 2,
        panels,
        legacy_csv: None,
    })
}

fn sweep_panels(s: &SweepData) -> Vec<Panel> {
    let pts: Vec<(f64, f64)> = s
        .params
        .iter()
        .zip(&s.values)
        .filter(|(p, v)| log_drawable(**p) && log_drawable(**v))
        .map(|(p, v)| (*p, *v))
        .collect();
    if pts.len() < 2 || !s.order.is_finite() || !s.constant.is_finite() || s.constant <= 0.0 {
        return Vec::new();
    }
    let spread = |pick: fn(&(f64, f64)) -> f64| {
        let (a, b) = pts
            .iter()
            .map(pick)
            .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        b / a
    };
    if spread(|q| q.0) > MAX_LOG_SPAN || spread(|q| q.1) > MAX_LOG_SPAN {
        return Vec::new();
    }
    let (lo, hi) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), (p, _)| {
        (a.min(*p), b.max(*p))
    });
    // Only what a log axis can draw: a fit that overflows (a hostile order) is left out.
    let line: Vec<(f64, f64)> = (0..=40)
        .map(|k| {
            let p = lo * (hi / lo).powf(k as f64 / 40.0);
            (p, s.constant * p.powf(s.order))
        })
        // The line stays within the points' decades: it shares their panel.
        .filter(|(p, v)| {
            log_drawable(*p)
                && log_drawable(*v)
                && pts.iter().all(|q| (v / q.1).max(q.1 / v) <= MAX_LOG_SPAN)
        })
        .collect();
    let fit = Panel::new(
        format!("{}: fitted order {}", s.what, round_sig(s.order, 4, 0.0)),
        &s.parameter,
        &s.what,
    )
    .log_log()
    .with(Series::new(
        format!(
            "fit k·{}^p, k = {}",
            s.parameter,
            round_sig(s.constant, 3, 0.0)
        ),
        Style::Dashed,
        line,
    ))
    .with(Series::new("measured", Style::Points, pts));
    // A local slope sits between its two points: at their geometric mean.
    let mut sorted: Vec<(f64, f64)> = s
        .params
        .windows(2)
        .zip(&s.local_slopes)
        .map(|(w, m)| ((w[0] * w[1]).sqrt(), *m))
        .filter(|(p, m)| log_drawable(*p) && m.is_finite())
        .collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut slopes = Panel::new(
        format!("local slopes of {}", s.what),
        &s.parameter,
        "local slope",
    )
    .log_x();
    if sorted.is_empty() {
        return vec![fit];
    }
    let (a, b) = (sorted[0].0, sorted[sorted.len() - 1].0);
    slopes = slopes.with(Series::new("local slope", Style::Solid, sorted));
    slopes = slopes.with(Series::new(
        format!("fitted order {}", round_sig(s.order, 4, 0.0)),
        Style::Dashed,
        vec![(a, s.order), (b, s.order)],
    ));
    if let Some((p, tol)) = s
        .expected
        .filter(|(p, t)| (p - t).is_finite() && (p + t).is_finite())
    {
        slopes = slopes.with(Series::new(
            format!("claimed order {p} ± {tol}"),
            Style::Segments,
            vec![(a, p - tol), (b, p - tol), (a, p + tol), (b, p + tol)],
        ));
    }
    vec![fit, slopes]
}

/// One panel of multipliers in the unit disk.
fn disk_panel(title: String, mus: &[nalgebra::Complex<f64>], err: f64) -> Panel {
    let circle: Vec<(f64, f64)> = linspace(0.0, 2.0 * PI, 180)
        .into_iter()
        .map(|t| (t.cos(), t.sin()))
        .collect();
    let points: Vec<(f64, f64)> = mus.iter().map(|z| (z.re, z.im)).collect();
    let mut bars = Vec::new();
    for z in mus {
        let r = z.norm();
        let (ux, uy) = if r > 0.0 {
            (z.re / r, z.im / r)
        } else {
            (1.0, 0.0)
        };
        bars.push((z.re - err * ux, z.im - err * uy));
        bars.push((z.re + err * ux, z.im + err * uy));
    }
    // The plot area is about 400 × 255 px: these ranges keep the circle round.
    Panel::new(title, "Re μ", "Im μ")
        .ranges((-1.8, 1.8), (-1.15, 1.15))
        .with(Series::new("|μ| = 1", Style::Solid, circle))
        .with(Series::new("multipliers", Style::Points, points))
        .with(Series::new("± error (to scale)", Style::Segments, bars))
}

fn orbit_panel<const N: usize, F: PeriodicField<N>>(
    name: &str,
    f: &F,
    guess: &SVector<f64, N>,
    sh: &ShootingOptions,
) -> Result<Panel, Error> {
    let o = find_periodic_orbit(f, guess, sh)?;
    let rho = spectral_radius_with_error(f, &o, sh, 100.0)?;
    Ok(disk_panel(
        format!(
            "{name}: max|μ| = {}, error {}",
            round_sig(rho.value, 5, 0.0),
            power_bound(rho.error)
        ),
        &o.multipliers,
        rho.error,
    ))
}

/// `< 1e-N`: an error bar by its power of ten, the digits a golden can keep (an error
/// estimate's own digits differ between platforms).
fn power_bound(err: f64) -> String {
    if err > 0.0 && err.is_finite() {
        format!("< 1e{}", err.log10().ceil() as i32)
    } else {
        round_sig(err, 1, 0.0)
    }
}

fn multipliers() -> Result<FigureData, Error> {
    let sh = ShootingOptions::default();
    let ex441 = Ex441::new(0.05, 0.0625)?;
    let z0 = ex441.slow_manifold(0.0, 0.0);
    let hover = crate::mfi::scenario::HoverScenario::blowfly_at(150.0)?.hover_loop();
    Ok(FigureData {
        number: "H.1",
        columns: 3,
        panels: vec![
            orbit_panel(
                "Ex. 4.1, T = 0.125",
                &Ex41::new(1.0, 0.125)?,
                &SVector::zeros(),
                &sh,
            )?,
            orbit_panel(
                "Ex. 4.2.1, T = 0.0625",
                &Ex421::new(0.0625)?,
                &SVector::zeros(),
                &sh,
            )?,
            orbit_panel(
                "Ex. 4.3.1, T = 0.125",
                &ex_4_3_1(0.125)?,
                &SVector::zeros(),
                &sh,
            )?,
            orbit_panel(
                "Ex. 4.4.1, ε = 0.05, T = 0.0625",
                &ex441,
                &nalgebra::Vector2::new(0.0, z0),
                &sh,
            )?,
            orbit_panel(
                "blowfly hover, 150 Hz",
                &hover,
                &SVector::zeros(),
                &crate::mfi::body::flapping_shooting(),
            )?,
        ],
        legacy_csv: None,
    })
}

fn circles(mut p: Panel) -> Panel {
    for d in DELTAS {
        p = p.with(Series::new(
            format!("|w| = {d}"),
            Style::Dashed,
            linspace(0.0, 2.0 * PI, 120)
                .into_iter()
                .map(|t| (d * t.cos(), d * t.sin()))
                .collect(),
        ));
    }
    p
}

/// The missed point `brockett/*` keeps at each δ ([`best_certificate`]).
fn missed<const N: usize, const M: usize, S: crate::model::brockett::ColumnBounds<N, M>>(
    s: &S,
) -> Result<Vec<SVector<f64, N>>, Error> {
    let mut out = Vec::new();
    for d in DELTAS {
        if let Some((w, _)) = best_certificate(s, d)? {
            out.push(w);
        }
    }
    Ok(out)
}

fn brockett() -> Result<FigureData, Error> {
    use crate::model::ControlSystem;
    use crate::model::brockett::NonholonomicIntegrator;
    use crate::model::catalogue::CubicPair;
    use nalgebra::{Vector1, Vector2, Vector3};
    let image: Vec<(f64, f64)> = linspace(-RADIUS, RADIUS, 400)
        .into_iter()
        .map(|u| {
            let f = CubicPair.eval(&Vector2::zeros(), &Vector1::new(u));
            (f[0], f[1])
        })
        .collect();
    let w1: Vec<(f64, f64)> = missed(&CubicPair)?.iter().map(|w| (w[0], w[1])).collect();
    let left = circles(
        Panel::new("Ex. 4.3.3: x' = u, y' = u³", "f₁", "f₂")
            .ranges((-0.11, 0.11), (-0.07, 0.07))
            .with(Series::new("f(N)", Style::Solid, image)),
    )
    .with(Series::new("missed points w", Style::OpenPoints, w1));
    // The projection of f(N) on (f₁, f₃) exactly: f₁ = u₁, and over |x|, |y|, |u₂| ≤ r,
    // f₃ = x u₂ − y u₁ fills |f₃| ≤ r² + r|u₁|, whatever the third state (it does not
    // enter f).
    let edge = |sign: f64| -> Vec<(f64, f64)> {
        linspace(-RADIUS, RADIUS, 80)
            .into_iter()
            .map(|u1| (u1, sign * (RADIUS * RADIUS + RADIUS * u1.abs())))
            .collect()
    };
    // Sanity of that closed form on a grid of N, as the note claims.
    let grid = linspace(-RADIUS, RADIUS, 4);
    for &x in &grid {
        for &y in &grid {
            for &u1 in &grid {
                for &u2 in &grid {
                    let f = NonholonomicIntegrator
                        .eval(&Vector3::new(x, y, 0.0), &Vector2::new(u1, u2));
                    let bound = RADIUS * RADIUS + RADIUS * u1.abs();
                    if f[2].abs() > bound * (1.0 + 1e-12) {
                        return Err(crate::error::NumericsError::InvalidArgument {
                            name: "nonholonomic image bound",
                            value: f[2],
                            reason: "exceeds r² + r|u₁| (a bug in Figure H.2)",
                        }
                        .into());
                    }
                }
            }
        }
    }
    let w2: Vec<(f64, f64)> = missed(&NonholonomicIntegrator)?
        .iter()
        .map(|w| (w[0], w[2]))
        .collect();
    let right = circles(
        Panel::new(
            "nonholonomic integrator, (f₁, f₃) projection",
            "f₁ = u₁",
            "f₃ = x u₂ − y u₁",
        )
        .ranges((-0.11, 0.11), (-0.07, 0.07))
        .with(Series::new("f(N): upper edge", Style::Solid, edge(1.0)))
        .with(Series::new("f(N): lower edge", Style::Solid, edge(-1.0))),
    )
    .with(Series::new("missed points w", Style::OpenPoints, w2));
    Ok(FigureData {
        number: "H.2",
        columns: 2,
        panels: vec![left, right],
        legacy_csv: None,
    })
}

/// The atlas grid behind Figure H.3 for one loop reading.
fn breaking_grid(loop_kind: &str) -> String {
    format!(
        "insect = \"blowfly\"\nloop = \"{loop_kind}\"\n\
[[axis]]\nname = \"wingbeat_frequency\"\nrange = [30.0, 600.0]\ncount = 17\nspacing = \"log\"\n\
[[axis]]\nname = \"weight_scale\"\nvalues = [1.0]\n"
    )
}

/// `(wingbeat Hz, ratio, max|μ|, error)` of every point with an orbit, walking the
/// frequency line down from 600 Hz as the atlas does.
fn breaking_line(loop_kind: &str) -> Result<Vec<(f64, f64, f64, f64)>, Error> {
    use crate::atlas::grid::Grid;
    use crate::atlas::point::measure;
    let grid = Grid::from_toml_str(&breaking_grid(loop_kind), std::path::Path::new("."))?;
    let hash = grid.hash();
    let mut out = Vec::new();
    for line in grid.lines() {
        let mut prev = None;
        for i in line {
            let r = measure(&grid, &hash, i, prev.as_ref());
            if let (Some(f), Some(ratio), Some(mu)) = (
                r.at.get("wingbeat_frequency").copied(),
                r.ratio(),
                r.max_mu.filter(|m| m.is_finite()),
            ) {
                out.push((f, ratio, mu, r.max_mu_error.unwrap_or(0.0)));
            }
            prev = Some(r);
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(out)
}

fn breaking() -> Result<FigureData, Error> {
    let cont = breaking_line("continuous")?;
    let held = breaking_line("held")?;
    let mut by_ratio = Panel::new(
        "max|μ| against wingbeat/bandwidth",
        "2πf / max|λ|",
        "max|μ|",
    )
    .log_x();
    let mut by_freq = Panel::new("max|μ| against wingbeat frequency", "f, Hz", "max|μ|").log_x();
    let all = cont.iter().chain(&held);
    let (rlo, rhi) = all.clone().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.1), b.max(p.1))
    });
    let (mlo, mhi) = all.clone().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.2), b.max(p.2))
    });
    let (mlo, mhi) = (mlo.min(1.0), mhi.max(1.0));
    for (name, style, pts) in [
        ("v continuous", Style::Thick, &cont),
        ("v held over each wingbeat", Style::Solid, &held),
    ] {
        by_ratio = by_ratio.with(Series::new(
            name,
            style,
            pts.iter().map(|p| (p.1, p.2)).collect(),
        ));
        by_freq = by_freq.with(Series::new(
            name,
            style,
            pts.iter().map(|p| (p.0, p.2)).collect(),
        ));
    }
    let bars = |x: fn(&(f64, f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
        cont.iter()
            .chain(&held)
            .flat_map(|p| [(x(p), p.2 - p.3), (x(p), p.2 + p.3)])
            .collect()
    };
    by_ratio = by_ratio
        .with(Series::new("± error", Style::Segments, bars(|p| p.1)))
        .with(Series::new(
            "3–5× band (§4.5)",
            Style::Dashed,
            vec![(3.0, mlo), (3.0, mhi), (5.0, mhi), (5.0, mlo)],
        ))
        .with(Series::new(
            "|μ| = 1",
            Style::Dashed,
            vec![(rlo.min(3.0), 1.0), (rhi.max(5.0), 1.0)],
        ));
    let (flo, fhi) = (30.0, 600.0);
    by_freq = by_freq
        .with(Series::new("± error", Style::Segments, bars(|p| p.0)))
        .with(Series::new(
            "|μ| = 1",
            Style::Dashed,
            vec![(flo, 1.0), (fhi, 1.0)],
        ));
    Ok(FigureData {
        number: "H.3",
        columns: 2,
        panels: vec![by_ratio, by_freq],
        legacy_csv: None,
    })
}
