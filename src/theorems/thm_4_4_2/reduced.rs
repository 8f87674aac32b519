//! Example 4.4.1's reduced systems: the exact two-timescale loop against (4.43) (small
//! ε), (4.44) (small T) and (4.45) (both small), and the (ε, T) grid.

use crate::averaging::Trajectory;
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::catalogue::{Ex441, Ex441SmallEps, Ex441SmallT};
use crate::numerics::compare::{sample_times, sup_distance};
use crate::numerics::convergence::Sweep;
use crate::numerics::integrate::{IntegratorOptions, Schedule, sample};
use crate::theorems::generic::order_evidence;
use nalgebra::{Vector1, Vector2};
use std::f64::consts::PI;

fn reduced_errors(eps: f64, t: f64, o: &IntegratorOptions) -> Result<[f64; 3], Error> {
    let f = Ex441::new(eps, t)?;
    let x0 = 0.5;
    let horizon = 4.0;
    let times = sample_times(horizon, 2.0 * PI * t, 32, 2000)?;
    let xs = sample(
        &f,
        &Schedule::of(&f)?,
        0.0,
        &Vector2::new(x0, 0.0),
        &times,
        o,
    )?;
    let x43 = sample(
        &Ex441SmallEps(f),
        &Schedule::none(),
        0.0,
        &Vector1::new(x0),
        &times,
        o,
    )?;
    // (4.44) starts off the slow manifold like the exact system: y(0) = z(0) − h_T(l(x0), 0).
    let y0 = -f.slow_manifold(x0, 0.0);
    let h44 = Trajectory::smooth(
        &Ex441SmallT(f),
        0.0,
        &Vector2::new(x0, y0),
        horizon,
        20_000,
        o,
    )?;
    let e43 = sup_distance(&times, &xs, &x43, |a, b| (a[0] - b[0]).abs()).0;
    let e44 = times
        .iter()
        .zip(&xs)
        .map(|(s, a)| (a[0] - h44.at(*s)[0]).abs())
        .fold(0.0, f64::max);
    // (4.45): x' = x² − 2x, x(t) = 2x0 e^{−2t} / (2 − x0 + x0 e^{−2t}).
    let e45 = times
        .iter()
        .zip(&xs)
        .map(|(s, a)| {
            let q = (-2.0 * s).exp();
            (a[0] - 2.0 * x0 * q / (2.0 - x0 + x0 * q)).abs()
        })
        .fold(0.0, f64::max);
    Ok([e43, e44, e45])
}

/// The exact system (4.42) against (4.43), (4.44), (4.45) over a grid of (ε, T).
pub fn reduced_systems_check() -> Result<Vec<Evidence>, Error> {
    let o = IntegratorOptions::default();
    let mut out = Vec::new();
    // (4.43): error O(ε) at small fixed T.
    let eps_sweep = Sweep::geometric(0.0025, 2.0, 7)?;
    let t_fixed = 0.0005;
    let e43: Vec<f64> = eps_sweep
        .values()
        .iter()
        .map(|&e| reduced_errors(e, t_fixed, &o).map(|r| r[0]))
        .collect::<Result<_, _>>()?;
    out.push(order_evidence(
        Evidence::new("ex-4.4.1/small-eps", "x of (4.42) follows (4.43) (z replaced by h_T) within O(ε), T = 0.0005 fixed, on [0, 4]")
            .reading("x(0) = 0.5, z(0) = 0: the fast state starts off its steady state"),
        "ε",
        "sup|x − x₄₃|",
        eps_sweep.values(),
        &e43,
        1.0,
        "Theorem 4.4.2 (singular perturbation part)",
    )?);
    // (4.44): error O(T) at fixed ε.
    let t_sweep = Sweep::geometric(0.0005, 2.0, 7)?;
    let eps_fixed = 0.16;
    let e44: Vec<f64> = t_sweep
        .values()
        .iter()
        .map(|&t| reduced_errors(eps_fixed, t, &o).map(|r| r[1]))
        .collect::<Result<_, _>>()?;
    out.push(order_evidence(
        Evidence::new(
            "ex-4.4.1/small-T",
            "x of (4.42) follows the averaged (4.44) within O(T), ε = 0.16 fixed, on [0, 4]",
        ),
        "T",
        "sup|x − x₄₄|",
        t_sweep.values(),
        &e44,
        1.0,
        "Theorem 4.4.2 (averaging part)",
    )?);
    // (4.45): error O(ε + T) along ε = T.
    let diag = Sweep::geometric(0.0025, 2.0, 7)?;
    let e45: Vec<f64> = diag
        .values()
        .iter()
        .map(|&s| reduced_errors(s, s, &o).map(|r| r[2]))
        .collect::<Result<_, _>>()?;
    out.push(order_evidence(
        Evidence::new(
            "ex-4.4.1/both-small",
            "x of (4.42) follows (4.45) x' = (1 − x)² − 1 within O(ε + T), along ε = T",
        )
        .erratum("E4"),
        "ε=T",
        "sup|x − x₄₅|",
        diag.values(),
        &e45,
        1.0,
        "Theorem 4.4.2: k(ε + T)",
    )?);
    out.push(grid_check(&o)?);
    Ok(out)
}

/// The grid: which reduced system is close where.
fn grid_check(o: &IntegratorOptions) -> Result<Evidence, Error> {
    let mut g = Evidence::new(
        "ex-4.4.1/grid",
        "over a grid of (ε, T): (4.43) is within O(ε), (4.44) within O(T), (4.45) within k(ε + T)",
    );
    let (mut k43, mut k44, mut k45) = (0.0f64, 0.0f64, 0.0f64);
    for eps in [0.005, 0.02, 0.08] {
        for t in [0.0025, 0.01, 0.04] {
            let [a, b, c] = reduced_errors(eps, t, o)?;
            let tag = format!("ε={eps}, T={t}");
            g = g
                .detail(format!("sup|x − x₄₃| at {tag}"), a)
                .detail(format!("sup|x − x₄₄| at {tag}"), b)
                .detail(format!("sup|x − x₄₅| at {tag}"), c);
            k43 = k43.max(a / eps);
            k44 = k44.max(b / t);
            k45 = k45.max(c / (eps + t));
        }
    }
    Ok(g.figure("max sup|x − x₄₃|/ε", k43)
        .figure("max sup|x − x₄₄|/T", k44)
        .figure("max sup|x − x₄₅|/(ε + T)", k45)
        .at_most(
            "sup|x − x₄₅| ≤ ε + T on the grid",
            "Theorem 4.4.2, k(ε + T); the theorem gives no k: one k = 1 must serve all 9 points",
            k45,
            1.0,
        )
        .regression()
        .at_most(
            "sup|x − x₄₃| ≤ ε on the grid",
            "singular-perturbation error O(ε), k = 1",
            k43,
            1.0,
        )
        .regression()
        .at_most(
            "sup|x − x₄₄| ≤ 2T on the grid",
            "averaging error O(T), k = 2",
            k44,
            2.0,
        )
        .regression())
}
