//! A computer-assisted proof that Example 4.3.3's stabilizing PWM loop (4.26) contracts
//! to the origin, by its weighted homogeneity instead of Krawczyk's operator (its
//! feedback φ⁻¹ is discontinuous and not Lipschitz at the origin, erratum E15, so the
//! period map has no derivative there and no Floquet multipliers).
//!
//! **The loop.** `x' = u`, `y' = u³`; `u = v₁` on `[kT, kT + 0.75T)` and `u = −v₂` on
//! the rest of the period (4.20); `(v₁, v₂) = φ⁻¹(−x, −y)` (4.22)–(4.23), (4.25), with
//! the crate's choice of preimage ([`crate::model::catalogue::Pwm::inverse`]). Writing
//! `v₁ = sV₁`, `v₂ = (3s − 4)V₁` (from (4.22)), (4.23) reads `κ = g(s)`,
//! `g(s) = −6s³ + 27s² − 36s + 16`, with the shape `κ = V₂/V₁³ = y/x³`. The crate's
//! choice is the branch C (`s ≥ 2`) for `κ < 1`, B (`1 ≤ s ≤ 2`) on `[1, 4]` and A
//! (`s ≤ 1`) for `κ > 4`: it jumps at the folds `κ = 1` and `κ = 4` (E15).
//!
//! **Homogeneity.** `φ⁻¹(λV₁, λ³V₂) = λφ⁻¹(V₁, V₂)`, so the loop commutes with
//! `(x, y) → (λx, λ³y)` with no change of time, and so does its period map `P`. With
//! the homogeneous norm `ρ = (x⁶ + y²)^{1/6}`, `ρ(P(z)) ≤ c·ρ(z)` for every `z` as soon
//! as it holds on the sphere `ρ = 1`; then `ρ(Pᵏz) ≤ cᵏρ(z)` (exponential stability in
//! ρ) and every periodic orbit `z = P(z)` has `ρ(z) ≤ cρ(z)`, so the origin is the only
//! one in the whole plane. `c < 1` is what this module proves, for `P^m` (m periods).
//!
//! **Shape and scale.** Each phase has `u = c_p(κ)·x` with `c₁ = −s`, `c₂ = 3s − 4`, so
//! the shape obeys a 1-D autonomous ODE, `κ' = F_p(κ) = c_p(c_p² − 3κ)`, and
//! `ln ρ⁶` grows at `W_p(κ) = 6c_p + 2κF_p/(1 + κ²)`: `ln(ρ(P^m z)⁶/ρ(z)⁶)` is the
//! integral of `W` along the shape's path, whatever the scale. Near `x = 0` (|κ| large)
//! the chart is `σ = x/y^{1/3}` (`κ = σ⁻³`), with `e = sσ` the unique real root of
//! `−6e³ + 27σe² − 36σ²e + 16σ³ − 1 = 0`, `d = c_pσ` (`−e`, or `3e − 4σ`),
//! `σ' = d − σd³/3` and `W = 2d³ + 6σ⁵σ'/(1 + σ⁶)`.
//!
//! **The folds.** The shape's rate jumps at `κ = 1` and `κ = 4`. In phase 1, `κ = 1`
//! repels (`F⁻ = −8.125 < 0 < F⁺ = 2`) and `κ = 4` is crossed upward (16 and 5.875);
//! in phase 2, `κ = 1` is crossed upward (32.375 and 2) and `κ = 4` repels (−16 and
//! 14.375). [`fold_rates`] encloses these; no fold attracts, so no solution slides
//! (no Filippov sliding mode) and solutions are Carathéodory solutions. Away from the
//! repelling fold at a phase's start they are unique (1-D, and `F ≠ 0` at the folds),
//! so the flow of each phase preserves the order of shapes: the paths from an arc of
//! shapes lie between those of its ends. At a repelling fold a solution may leave to
//! either side: an arc holding it is split there, and both one-sided continuations are
//! followed.
//!
//! **Enclosures.** Each end of an arc is advanced by validated first-order steps: an a
//! priori box `B ⊇ κ + [0, h]·F(B)` (all solutions from κ stay in B over the step),
//! then `κ(h) ∈ κ + h·F(B)`, with `F(B)` the hull over the branches B meets (so a fold
//! inside B is enclosed whatever the crossing time). The arc's exponent gains
//! `h·W(hull of the two ends' boxes)`. The roots `s` and `e` are enclosed by brackets
//! whose signs are checked in interval arithmetic (IVT) on intervals where the root is
//! unique. Every step is outward-rounded (inari); nothing is a tolerance.

use super::elementary::exp;
use super::ring::point;
use crate::error::ProofError;
use inari::Interval;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The duty cycle of (4.20).
pub const DUTY: f64 = 0.75;

/// The PWM phase: `u = v₁` (first, `0.75T`) or `u = −v₂` (second, `0.25T`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// `u = v₁` on `[kT, kT + 0.75T)`.
    First,
    /// `u = −v₂` on `[kT + 0.75T, (k + 1)T)`.
    Second,
}

impl Phase {
    /// The fold the phase's shape flow repels from (the one an arc is split at).
    fn repelling_fold(self) -> f64 {
        match self {
            Phase::First => 1.0,
            Phase::Second => 4.0,
        }
    }
}

/// A phase and the loop's direction: `sign = 1` is (4.26); `sign = −1` reverses every
/// rate (the time-reversed loop, the negative test: its folds attract).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Mode {
    phase: Phase,
    sign: f64,
}

impl Mode {
    fn repelling_fold(self) -> f64 {
        self.phase.repelling_fold()
    }
}

/// A branch of `g(s) = κ`: its `s`-range, on which `g` is strictly monotone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Branch {
    /// `s ≤ 1` (`g` decreasing), used for `κ ≥ 4`.
    A,
    /// `1 ≤ s ≤ 2` (`g` increasing), used on `[1, 4]`.
    B,
    /// `s ≥ 2` (`g` decreasing), used for `κ ≤ 1`.
    C,
}

/// Which one-sided branch a point exactly at a fold follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Below,
    Above,
}

fn iv(lo: f64, hi: f64) -> Interval {
    Interval::try_from((lo.min(hi), hi.max(lo))).unwrap_or(Interval::ENTIRE)
}

fn finite(x: Interval) -> bool {
    !x.is_empty() && x.inf().is_finite() && x.sup().is_finite()
}

/// `g(s) − κ`, Horner form.
fn g_minus(s: Interval, k: Interval) -> Interval {
    ((point(-6.0) * s + point(27.0)) * s - point(36.0)) * s + point(16.0) - k
}

fn g_f64(s: f64) -> f64 {
    ((-6.0 * s + 27.0) * s - 36.0) * s + 16.0
}

/// Bisection for the root of a function with one sign change on `[a, b]`
/// (`decreasing`: positive at `a`). Floating point: only a guess for the bracket.
fn bisect(
    f: impl Fn(f64) -> f64,
    fp: impl Fn(f64) -> f64,
    mut a: f64,
    mut b: f64,
    decreasing: bool,
) -> f64 {
    // Safeguarded Newton: bisection keeps the bracket, Newton's step is taken when it
    // stays inside; it stops when the step is at round-off.
    let mut x = 0.5 * (a + b);
    for _ in 0..100 {
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx > 0.0) == decreasing {
            a = x;
        } else {
            b = x;
        }
        let d = fp(x);
        let newton = x - fx / d;
        let next = if d != 0.0 && newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
        if (next - x).abs() <= 4.0 * f64::EPSILON * x.abs().max(1e-300) || next <= a && next >= b {
            return next;
        }
        x = next;
    }
    x
}

/// Widens a floating-point bracket `[lo, hi]` (clamped to `[min, max]`) until the
/// signs of `check` at its ends prove a root inside for every parameter in the
/// enclosure (`check(x)` encloses the function at `x`; `decreasing`: `≥ 0` at `lo`).
fn verified_bracket(
    check: impl Fn(f64) -> Interval,
    lo: f64,
    hi: f64,
    (min, max): (f64, f64),
    decreasing: bool,
) -> Option<Interval> {
    let mut delta = 1e-15 * (1.0 + lo.abs().max(hi.abs())) + 0.05 * (hi - lo);
    for _ in 0..40 {
        let (a, b) = ((lo - delta).max(min), (hi + delta).min(max));
        let (fa, fb) = (check(a), check(b));
        let ok = if decreasing {
            fa.inf() >= 0.0 && fb.sup() <= 0.0
        } else {
            fa.sup() <= 0.0 && fb.inf() >= 0.0
        };
        if ok {
            return Some(iv(a, b));
        }
        delta *= 2.0;
    }
    None
}

/// An enclosure of `s` on `branch` for every `κ ∈ k` (`k` inside the branch's domain).
fn s_enclosure(k: Interval, branch: Branch) -> Option<Interval> {
    if !finite(k) {
        return None;
    }
    let reach = (k.mag() / 6.0).cbrt() + 8.0;
    let (range, decreasing) = match branch {
        Branch::A => ((-reach, 1.0), true),
        Branch::B => ((1.0, 2.0), false),
        Branch::C => ((2.0, reach), true),
    };
    // g is strictly monotone on the branch, so s(κ) is monotone on k: the hull of the
    // two ends' enclosures is the range (no interval dependency on k's width).
    let at = |kk: f64| {
        let r = bisect(
            |s| g_f64(s) - kk,
            |s| -18.0 * (s - 1.0) * (s - 2.0),
            range.0,
            range.1,
            decreasing,
        );
        verified_bracket(|s| g_minus(point(s), point(kk)), r, r, range, decreasing)
    };
    let lo = at(k.inf())?;
    if k.inf() == k.sup() {
        return Some(lo);
    }
    Some(lo.convex_hull(at(k.sup())?))
}

/// `−6e³ + 27σe² − 36σ²e + 16σ³ − 1`.
fn big_g(e: Interval, sg: Interval) -> Interval {
    ((point(-6.0) * e + point(27.0) * sg) * e - point(36.0) * sg.sqr()) * e
        + point(16.0) * sg.sqr() * sg
        - point(1.0)
}

/// Largest |σ| of the σ-chart: `|κ| ≥ 0.55⁻³ ≈ 6.01`, clear of the folds, where
/// `g(s) = κ` has one real root, so `e = sσ` is unique.
const SIGMA_MAX: f64 = 0.55;

/// An enclosure of `e = sσ` for every `σ ∈ sg` (`|σ| ≤ SIGMA_MAX`).
fn e_enclosure(sg: Interval) -> Option<Interval> {
    if !finite(sg) || sg.mag() > SIGMA_MAX {
        return None;
    }
    let f =
        |e: f64, s: f64| ((-6.0 * e + 27.0 * s) * e - 36.0 * s * s) * e + 16.0 * s * s * s - 1.0;
    let root = |s: f64| {
        bisect(
            |e| f(e, s),
            |e| -18.0 * (e - s) * (e - 2.0 * s),
            -4.0,
            2.0,
            true,
        )
    };
    let at = |s: f64| {
        let r = root(s);
        verified_bracket(|e| big_g(point(e), point(s)), r, r, (-4.0, 2.0), true)
    };
    let lo = at(sg.inf())?;
    if sg.inf() == sg.sup() {
        return Some(lo);
    }
    let (r1, r2) = (root(sg.inf()), root(sg.sup()));
    // A valid but loose enclosure over the whole of sg first; on it, G_e ≠ 0 makes
    // de/dσ = −G_σ/G_e of one sign, e monotone, and the hull of the ends' enclosures
    // its range.
    let coarse = verified_bracket(
        |e| big_g(point(e), sg),
        r1.min(r2),
        r1.max(r2),
        (-4.0, 2.0),
        true,
    )?;
    // G_e = −18(e − σ)(e − 2σ), G_σ = 3(3e − 4σ)² ≥ 0 (factored: no dependency).
    let ge = point(-18.0) * (coarse - sg) * (coarse - point(2.0) * sg);
    if !ge.contains(0.0) {
        Some(lo.convex_hull(at(sg.sup())?))
    } else {
        Some(coarse)
    }
}

/// The pieces of a κ-box by branch, with the rule that a fold's other side is met only
/// if the box extends past it (a path at a fold for an instant contributes nothing to
/// the integral); a point box at a fold takes `side`.
fn pieces(k: Interval, side: Side) -> Pieces {
    let (lo, hi) = (k.inf(), k.sup());
    let mut out = Pieces::default();
    if lo == hi && (lo == 1.0 || lo == 4.0) {
        let b = match (lo == 1.0, side) {
            (true, Side::Below) => Branch::C,
            (true, Side::Above) | (false, Side::Below) => Branch::B,
            (false, Side::Above) => Branch::A,
        };
        out.push(k, b);
        return out;
    }
    if lo < 1.0 {
        out.push(iv(lo, hi.min(1.0)), Branch::C);
    }
    if hi > 1.0 && lo < 4.0 {
        out.push(iv(lo.max(1.0), hi.min(4.0)), Branch::B);
    }
    if hi > 4.0 {
        out.push(iv(lo.max(4.0), hi), Branch::A);
    }
    out
}

/// At most three pieces (one per branch), on the stack: `rates` runs several times per
/// validated step and must not allocate.
#[derive(Debug, Clone, Copy, Default)]
struct Pieces {
    items: [Option<(Interval, Branch)>; 3],
    len: usize,
}

impl Pieces {
    fn push(&mut self, k: Interval, b: Branch) {
        if self.len < 3 {
            self.items[self.len] = Some((k, b));
            self.len += 1;
        }
    }
    fn iter(&self) -> impl Iterator<Item = (Interval, Branch)> + '_ {
        self.items.iter().flatten().copied()
    }
}

/// The chart a shape is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Chart {
    /// `κ = y/x³` (x ≠ 0).
    Kappa,
    /// `σ = x/y^{1/3}` (y ≠ 0, |σ| ≤ [`SIGMA_MAX`]).
    Sigma,
}

/// Enclosures of the shape's rate and of `W = d(ln ρ⁶)/dt` over a box of shapes.
fn rates(chart: Chart, phase: Mode, b: Interval, side: Side) -> Option<(Interval, Interval)> {
    let third = point(1.0) / point(3.0);
    match chart {
        Chart::Kappa => {
            let mut acc: Option<(Interval, Interval)> = None;
            for (k, br) in pieces(b, side).iter() {
                let s = s_enclosure(k, br)?;
                let c = point(phase.sign)
                    * match phase.phase {
                        Phase::First => -s,
                        Phase::Second => point(3.0) * s - point(4.0),
                    };
                let f = c * (c.sqr() - point(3.0) * k);
                let w = point(6.0) * c + point(2.0) * k * f / (point(1.0) + k.sqr());
                acc = Some(match acc {
                    None => (f, w),
                    Some((f0, w0)) => (f0.convex_hull(f), w0.convex_hull(w)),
                });
            }
            acc.filter(|(f, w)| finite(*f) && finite(*w))
        }
        Chart::Sigma => {
            let e = e_enclosure(b)?;
            let d = point(phase.sign)
                * match phase.phase {
                    Phase::First => -e,
                    Phase::Second => point(3.0) * e - point(4.0) * b,
                };
            let d3 = d.sqr() * d;
            let rate = d - b * d3 * third;
            let b5 = b.sqr().sqr() * b;
            let w = point(2.0) * d3 + point(6.0) * b5 * rate / (point(1.0) + b5 * b);
            Some((rate, w)).filter(|(f, w)| finite(*f) && finite(*w))
        }
    }
}

/// Enclosures of `dF/dq` and `dW/dq` (q the chart's coordinate) over a box of shapes
/// on which the field is C¹: one branch and `g'(s) ≠ 0` (κ-chart), or the σ-chart
/// (its root is simple). `None` at or near a fold.
fn derivatives(chart: Chart, phase: Mode, b: Interval) -> Option<(Interval, Interval)> {
    // c = sign·(a·s + b₀).
    let (a, b0) = match phase.phase {
        Phase::First => (-phase.sign, 0.0),
        Phase::Second => (3.0 * phase.sign, -4.0 * phase.sign),
    };
    let one = point(1.0);
    let out = match chart {
        Chart::Kappa => {
            let p = pieces(b, Side::Below);
            let (k, br) = match p.items {
                [Some(only), None, None] => only,
                _ => return None,
            };
            let s = s_enclosure(k, br)?;
            let gp = point(-18.0) * (s - one) * (s - point(2.0));
            if gp.contains(0.0) {
                return None;
            }
            let c = point(a) * s + point(b0);
            let ck = point(a) / gp;
            let f = c * (c.sqr() - point(3.0) * k);
            let fk = point(3.0) * c.sqr() * ck - point(3.0) * c - point(3.0) * k * ck;
            let q = one + k.sqr();
            let wk = point(6.0) * ck
                + point(2.0) * ((f + k * fk) * q - point(2.0) * k.sqr() * f) / q.sqr();
            (fk, wk)
        }
        Chart::Sigma => {
            let e = e_enclosure(b)?;
            let ge = point(-18.0) * (e - b) * (e - point(2.0) * b);
            if ge.contains(0.0) {
                return None;
            }
            let gs = point(3.0) * (point(3.0) * e - point(4.0) * b).sqr();
            let es = -gs / ge;
            let sg = point(phase.sign);
            let (d, ds) = match phase.phase {
                Phase::First => (-e * sg, -es * sg),
                Phase::Second => (
                    (point(3.0) * e - point(4.0) * b) * sg,
                    (point(3.0) * es - point(4.0)) * sg,
                ),
            };
            let third = one / point(3.0);
            let d3 = d.sqr() * d;
            let r = d - b * d3 * third;
            let rs = ds - d3 * third - b * d.sqr() * ds;
            let b4 = b.sqr().sqr();
            let b5 = b4 * b;
            let q = one + b5 * b;
            let ws = point(6.0) * d.sqr() * ds
                + point(6.0) * ((point(5.0) * b4 * r + b5 * rs) * q - point(6.0) * b5 * b5 * r)
                    / q.sqr();
            (rs, ws)
        }
    };
    Some(out).filter(|(f, w)| finite(*f) && finite(*w))
}

/// `F` widened away from its own sign, so a box from a point at a fold does not
/// spill across it when the rate points away.
fn widen(f: Interval) -> Interval {
    let tiny = 1e-300;
    let lo = if f.inf() > 0.0 {
        0.9 * f.inf()
    } else {
        1.1 * f.inf() - tiny
    };
    let hi = if f.sup() < 0.0 {
        0.9 * f.sup()
    } else {
        1.1 * f.sup() + tiny
    };
    iv(lo, hi)
}

/// One validated step of length `h` from the point shape `p`: the a priori box and
/// the enclosure of the shape at `h`.
fn step_point(
    chart: Chart,
    phase: Mode,
    p: f64,
    side: Side,
    h: Interval,
) -> Option<(Interval, Interval)> {
    let p_iv = point(p);
    let span = iv(0.0, h.sup());
    let (f0, _) = rates(chart, phase, p_iv, side)?;
    let mut b = p_iv + span * widen(f0);
    for _ in 0..30 {
        let (fb, _) = rates(chart, phase, b, side)?;
        let image = p_iv + span * fb;
        if image.inf() >= b.inf() && image.sup() <= b.sup() {
            // Second order where the field is C¹ on B: κ'' = F'(κ)F(κ) on the path.
            if let Some((fd, _)) = derivatives(chart, phase, b) {
                let second = p_iv + h * f0 + h.sqr() * point(0.5) * fd * fb;
                let first = p_iv + h * fb;
                if let Some(both) = Some(second.intersection(first)).filter(|x| !x.is_empty()) {
                    return Some((b, both));
                }
            }
            return Some((b, p_iv + h * fb));
        }
        b = p_iv + span * widen(fb);
    }
    None
}

/// An arc of shapes `[lo, hi]` in one chart (order: the chart's coordinate), with
/// the sides its ends take at a fold and the enclosure of `ln(ρ⁶_now/ρ⁶_start)` that
/// holds for every shape of the arc.
#[derive(Debug, Clone, Copy)]
struct Arc {
    chart: Chart,
    lo: f64,
    hi: f64,
    lo_side: Side,
    hi_side: Side,
    exponent: Interval,
}

/// Converts `κ ↔ σ = κ^{−1/3}` (decreasing on each sign): the arc keeps its points.
fn convert(a: &Arc) -> Option<Arc> {
    let (lo, hi) = (a.lo, a.hi);
    if lo == 0.0 || hi == 0.0 || (lo < 0.0) != (hi < 0.0) {
        return None;
    }
    // κ = σ⁻³ and σ = κ^{−1/3} are both decreasing on each sign: the ends swap.
    let (new_lo, new_hi, chart) = match a.chart {
        Chart::Kappa => {
            // σ = 1/cbrt(κ); f64's cbrt is not correctly rounded: bracket it by its cube.
            let down = |k: f64| cbrt_enclosure(k).map(|c| (point(1.0) / c).inf());
            let up = |k: f64| cbrt_enclosure(k).map(|c| (point(1.0) / c).sup());
            (down(hi)?, up(lo)?, Chart::Sigma)
        }
        Chart::Sigma => {
            let cube = |s: f64| point(1.0) / (point(s).sqr() * point(s));
            (cube(hi).inf(), cube(lo).sup(), Chart::Kappa)
        }
    };
    Some(Arc {
        chart,
        lo: new_lo,
        hi: new_hi,
        lo_side: Side::Above,
        hi_side: Side::Below,
        exponent: a.exponent,
    })
}

/// An interval holding the real cube root of `k`, checked by cubing its ends.
fn cbrt_enclosure(k: f64) -> Option<Interval> {
    let c = k.cbrt();
    let mut d = 4.0 * f64::EPSILON * c.abs().max(f64::MIN_POSITIVE);
    for _ in 0..8 {
        let (a, b) = (c - d, c + d);
        let (ca, cb) = (point(a).sqr() * point(a), point(b).sqr() * point(b));
        if ca.sup() <= k && cb.inf() >= k {
            return Some(iv(a, b));
        }
        d *= 4.0;
    }
    None
}

/// The chart an arc should be advanced in, converting when it leaves its chart's core
/// (`|κ| ≤ 10`, `|σ| ≤ 1/2`; the overlap keeps the switch from chattering).
fn rechart(a: Arc) -> Option<Arc> {
    match a.chart {
        Chart::Kappa if a.lo.abs().max(a.hi.abs()) > 10.0 => convert(&a),
        Chart::Sigma if a.lo.abs().max(a.hi.abs()) > 0.5 => convert(&a),
        _ => Some(a),
    }
}

/// Splits an arc at the phase's repelling fold: both one-sided continuations.
fn split(a: Arc, phase: Mode) -> Vec<Arc> {
    let f = phase.repelling_fold();
    if a.chart != Chart::Kappa || a.lo > f || a.hi < f {
        return vec![a];
    }
    let mut out = Vec::with_capacity(2);
    // Below: [lo, f) and its limit at f.
    out.push(Arc {
        hi: f,
        hi_side: Side::Below,
        lo_side: if a.lo == f { Side::Below } else { a.lo_side },
        ..a
    });
    out.push(Arc {
        lo: f,
        lo_side: Side::Above,
        hi_side: if a.hi == f { Side::Above } else { a.hi_side },
        ..a
    });
    out
}

/// The largest step for a shape moving at `rate` in `chart` (its displacement per step
/// at most `frac` of the coordinate's scale).
fn step_length(chart: Chart, coord: f64, rate: f64, frac: f64) -> f64 {
    let scale = match chart {
        Chart::Kappa => 1.0 + coord.abs(),
        Chart::Sigma => 0.5,
    };
    frac * scale / rate.abs().max(1e-3)
}

/// Near a fold the field is not C¹ (`s` has a square-root branch point): steps shrink
/// geometrically towards it and grow away from it (half the time to reach it at the
/// current rate, at least [`MIN_STEP`]), so the first-order steps there are short.
fn fold_step(chart: Chart, coord: f64, rate: f64) -> f64 {
    if chart != Chart::Kappa {
        return f64::INFINITY;
    }
    let d = (coord - 1.0).abs().min((coord - 4.0).abs());
    (0.5 * d / rate.max(1e-3)).max(MIN_STEP)
}

/// The shortest step near a fold, s: a step across a fold costs `h·ΔW` of the exponent.
const MIN_STEP: f64 = 1e-10;

/// Advances an arc through a phase of length `tau`: the arcs it becomes.
fn advance_phase(
    a: Arc,
    phase: Mode,
    tau: f64,
    frac: f64,
    steps: &mut usize,
) -> Result<Vec<Arc>, ProofError> {
    let mut out = Vec::new();
    for start in split(a, phase) {
        out.push(advance_piece(start, phase, tau, frac, steps)?);
    }
    Ok(out)
}

/// Most validated steps one arc may take over all its periods (about 10 µs each).
pub const MAX_RUN_STEPS: usize = 1 << 18;

/// Most arcs [`prove_contraction`] may be asked to evaluate.
pub const MAX_BUDGET: usize = 1 << 14;

/// The range of [`SearchOptions::step_fraction`].
pub const STEP_FRACTION_RANGE: (f64, f64) = (1e-4, 0.1);

fn advance_piece(
    mut a: Arc,
    phase: Mode,
    tau: f64,
    frac: f64,
    counter: &mut usize,
) -> Result<Arc, ProofError> {
    let mut t = 0.0f64;
    while t < tau {
        *counter += 1;
        let steps = *counter;
        if steps > MAX_RUN_STEPS {
            return Err(ProofError::InvalidSteps {
                steps,
                max: MAX_RUN_STEPS,
            });
        }
        a = rechart(a).ok_or(ProofError::OutsideBox {
            step: steps,
            radius: 0.5 * (a.hi - a.lo),
        })?;
        let (f_lo, _) = rates(a.chart, phase, point(a.lo), a.lo_side)
            .ok_or(ProofError::Unbounded { step: steps })?;
        let (f_hi, _) = rates(a.chart, phase, point(a.hi), a.hi_side)
            .ok_or(ProofError::Unbounded { step: steps })?;
        let mut h = step_length(a.chart, a.lo, f_lo.mag(), frac)
            .min(step_length(a.chart, a.hi, f_hi.mag(), frac))
            .min(fold_step(a.chart, a.lo, f_lo.mag()))
            .min(fold_step(a.chart, a.hi, f_hi.mag()))
            .min(tau - t);
        // The last step lands on τ exactly: the remaining time as an enclosure.
        let mut tries = 0;
        let (b_lo, n_lo, b_hi, n_hi, hv) = loop {
            let last = h >= tau - t;
            let hv = if last {
                point(tau) - point(t)
            } else {
                point(h)
            };
            let lo = step_point(a.chart, phase, a.lo, a.lo_side, hv);
            let hi = step_point(a.chart, phase, a.hi, a.hi_side, hv);
            if let (Some((bl, nl)), Some((bh, nh))) = (lo, hi) {
                break (bl, nl, bh, nh, hv);
            }
            tries += 1;
            if tries > 40 {
                return Err(ProofError::NoAprioriEnclosure { step: steps });
            }
            h *= 0.25;
        };
        let hull = iv(b_lo.inf(), b_hi.sup());
        let (f_hull, w_hull) = rates(a.chart, phase, hull, Side::Below)
            .ok_or(ProofError::Unbounded { step: steps })?;
        // ∫W over the step: h·W(q) + (h²/2)·(W'F)(B) for a path from q in the arc,
        // where the field is C¹ on the hull; h·W(hull) otherwise.
        let first = hv * w_hull;
        let increment = match derivatives(a.chart, phase, hull) {
            Some((_, wd)) => {
                let side = if a.lo == a.hi { a.lo_side } else { Side::Below };
                let (_, w_arc) = rates(a.chart, phase, iv(a.lo, a.hi), side)
                    .ok_or(ProofError::Unbounded { step: steps })?;
                let second = hv * w_arc + hv.sqr() * point(0.5) * wd * f_hull;
                let both = second.intersection(first);
                if both.is_empty() { first } else { both }
            }
            None => first,
        };
        a.exponent += increment;
        a.lo = n_lo.inf();
        a.hi = n_hi.sup();
        if a.lo.partial_cmp(&a.hi) == Some(Ordering::Greater)
            || a.lo.is_nan()
            || a.hi.is_nan()
            || !finite(a.exponent)
        {
            return Err(ProofError::Unbounded { step: steps });
        }
        t = if h >= tau - t { tau } else { t + h };
    }
    Ok(a)
}

/// The exponent enclosures `ln(ρ(P^m z)⁶/ρ(z)⁶)` of every path from the arc over `m`
/// periods of length `period`, and their hull.
fn run_arc(a: Arc, period: f64, m: usize, frac: f64, sign: f64) -> Result<Interval, ProofError> {
    let (first, second) = (
        Mode {
            phase: Phase::First,
            sign,
        },
        Mode {
            phase: Phase::Second,
            sign,
        },
    );
    let (t1, t2) = (DUTY * period, (1.0 - DUTY) * period);
    let mut arcs = vec![a];
    let mut steps = 0usize;
    for _ in 0..m {
        let mut next = Vec::new();
        for x in arcs {
            for y in advance_phase(x, first, t1, frac, &mut steps)? {
                next.extend(advance_phase(y, second, t2, frac, &mut steps)?);
            }
        }
        arcs = next;
        if arcs.len() > 1 << 12 {
            return Err(ProofError::NoShapeEnclosure { arcs: arcs.len() });
        }
    }
    let mut hull: Option<Interval> = None;
    for x in arcs {
        hull = Some(hull.map_or(x.exponent, |h| h.convex_hull(x.exponent)));
    }
    hull.ok_or(ProofError::Unbounded { step: 0 })
}

/// The phase rates at a fold from below and from above, enclosed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoldRate {
    /// The fold `κ = y/x³`: 1 or 4.
    pub fold: f64,
    /// The PWM phase whose rate this is.
    pub phase: Phase,
    /// `F_p(κ)` as κ tends to the fold from below (1/s), enclosed.
    pub below: Interval,
    /// `F_p(κ)` as κ tends to the fold from above (1/s), enclosed.
    pub above: Interval,
}

impl FoldRate {
    /// Solutions cross the fold (same strict sign on both sides).
    pub fn crosses(&self) -> bool {
        (self.below.inf() > 0.0 && self.above.inf() > 0.0)
            || (self.below.sup() < 0.0 && self.above.sup() < 0.0)
    }
    /// Solutions leave the fold on both sides (`F⁻ < 0 < F⁺`).
    pub fn repels(&self) -> bool {
        self.below.sup() < 0.0 && self.above.inf() > 0.0
    }
}

/// The shape rates `F_p(κ±)` at `κ = 1` and `κ = 4` in both phases.
pub fn fold_rates() -> Result<[FoldRate; 4], ProofError> {
    fold_rates_of(1.0)
}

fn fold_rates_of(sign: f64) -> Result<[FoldRate; 4], ProofError> {
    let one = |fold: f64, phase: Phase| -> Result<FoldRate, ProofError> {
        let r = |side| {
            rates(Chart::Kappa, Mode { phase, sign }, point(fold), side)
                .map(|x| x.0)
                .ok_or(ProofError::InvalidField {
                    reason: "no root enclosure at a fold",
                })
        };
        Ok(FoldRate {
            fold,
            phase,
            below: r(Side::Below)?,
            above: r(Side::Above)?,
        })
    };
    Ok([
        one(1.0, Phase::First)?,
        one(4.0, Phase::First)?,
        one(1.0, Phase::Second)?,
        one(4.0, Phase::Second)?,
    ])
}

/// The folds are as this module's argument needs: in each phase the repelling fold
/// repels and the other is crossed (no sliding).
pub fn folds_as_assumed(rates: &[FoldRate; 4]) -> bool {
    rates.iter().all(|r| {
        if r.fold == r.phase.repelling_fold() {
            r.repels()
        } else {
            r.crosses()
        }
    })
}

/// What the proof established at one period.
#[derive(Debug, Clone, PartialEq)]
pub struct Contraction {
    /// `T`, s.
    pub period: f64,
    /// `m`: the bound is on `P^m`.
    pub periods: usize,
    /// An enclosure of `c_m = sup_{ρ(z) = 1} ρ(P^m z)`: its upper end is proved for
    /// every `z`, its lower end attained at a proved point.
    pub factor: Interval,
    /// `ln c_m⁶`'s enclosure (the integral of `W`).
    pub exponent: Interval,
    /// Arcs of shapes evaluated.
    pub arcs: usize,
}

impl Contraction {
    /// `ρ(P^m z) ≤ c ρ(z)` with `c < 1`.
    pub fn contracts(&self) -> bool {
        self.exponent.sup() < 0.0
    }
    /// An enclosure of the decay rate per unit time, `−ln(c_m)/(mT)` (1/s): the
    /// averaged loop's slowest is 1/3 (ȳ' = −ȳ, and ρ ≈ |y|^{1/3} where y dominates).
    pub fn decay_rate(&self) -> Interval {
        -self.exponent / (point(6.0) * point(self.periods as f64) * point(self.period))
    }
}

struct Cell {
    bound: f64,
    arc: Arc,
}
impl PartialEq for Cell {
    fn eq(&self, o: &Self) -> bool {
        self.bound == o.bound
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cell {
    fn cmp(&self, o: &Self) -> Ordering {
        self.bound.total_cmp(&o.bound)
    }
}

/// The initial cover of the circle of shapes: κ ∈ [−8, 8] (split at the folds) and
/// σ ∈ [−1/2, 1/2] (|κ| ≥ 8; 8^{−1/3} = 1/2 exactly).
fn cover() -> Vec<Arc> {
    let mut out = Vec::new();
    let mut push = |chart, lo: f64, hi: f64, n: usize| {
        for i in 0..n {
            let a = lo + (hi - lo) * i as f64 / n as f64;
            let b = if i + 1 == n {
                hi
            } else {
                lo + (hi - lo) * (i + 1) as f64 / n as f64
            };
            out.push(Arc {
                chart,
                lo: a,
                hi: b,
                lo_side: Side::Above,
                hi_side: Side::Below,
                exponent: point(0.0),
            });
        }
    };
    push(Chart::Kappa, -8.0, 1.0, 27);
    push(Chart::Kappa, 1.0, 4.0, 12);
    push(Chart::Kappa, 4.0, 8.0, 8);
    push(Chart::Sigma, -0.5, 0.5, 16);
    out
}

fn bisect_arc(a: &Arc) -> [Arc; 2] {
    let m = 0.5 * (a.lo + a.hi);
    [
        Arc {
            hi: m,
            hi_side: Side::Below,
            ..*a
        },
        Arc {
            lo: m,
            lo_side: Side::Above,
            ..*a
        },
    ]
}

/// How hard [`prove_contraction`] works.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Most arcs of shapes evaluated.
    pub budget: usize,
    /// Stop once every arc's bound is below 0 and the largest is within this fraction
    /// of the proved point value (`f64::INFINITY`: stop as soon as it is proved).
    pub rel_gap: f64,
    /// A step moves a shape by at most this fraction of its coordinate's scale.
    pub step_fraction: f64,
}

impl SearchOptions {
    /// For the sweep at period `t`: the arc budget grows as `1/t` (an arc's cost grows
    /// as `t`), between 300 and 1500 arcs.
    pub fn sweep(t: f64) -> SearchOptions {
        SearchOptions {
            budget: (40.0 / t).clamp(300.0, 1500.0) as usize,
            rel_gap: 0.05,
            step_fraction: 5e-3,
        }
    }
    /// For the reach above the sweep: proved, not tight.
    pub const REACH: SearchOptions = SearchOptions {
        budget: 300,
        rel_gap: f64::INFINITY,
        step_fraction: 2e-2,
    };
}

/// Proves `sup_{ρ(z)=1} ρ(P^m z) < 1` at `period` for `m` periods, best first: the arc
/// with the largest upper bound is bisected until every bound is below 0 and the
/// largest is within `rel_gap` of a proved point value (or `budget` arcs evaluated).
pub fn prove_contraction(
    period: f64,
    m: usize,
    options: SearchOptions,
) -> Result<Contraction, ProofError> {
    prove_contraction_of(period, m, options, 1.0)
}

fn prove_contraction_of(
    period: f64,
    m: usize,
    options: SearchOptions,
    sign: f64,
) -> Result<Contraction, ProofError> {
    if !folds_as_assumed(&fold_rates_of(sign)?) {
        return Err(ProofError::InvalidField {
            reason: "a fold attracts (solutions would slide along it, Filippov): outside this proof",
        });
    }
    let SearchOptions {
        budget,
        rel_gap,
        step_fraction,
    } = options;
    if !(STEP_FRACTION_RANGE.0..=STEP_FRACTION_RANGE.1).contains(&step_fraction) {
        return Err(ProofError::InvalidField {
            reason: "step_fraction must be in [1e-4, 0.1]",
        });
    }
    if budget > MAX_BUDGET || rel_gap.is_nan() || rel_gap < 0.0 {
        return Err(ProofError::InvalidField {
            reason: "budget at most MAX_BUDGET = 16384 arcs and rel_gap ≥ 0",
        });
    }
    if !(period.is_finite() && period > 0.0 && period <= 64.0) {
        return Err(ProofError::InvalidField {
            reason: "the period must be finite, positive and at most 64",
        });
    }
    if m == 0 || m > 64 {
        return Err(ProofError::InvalidSteps { steps: m, max: 64 });
    }
    let mut heap = BinaryHeap::new();
    let mut evaluated = 0usize;
    let push = |a: Arc, heap: &mut BinaryHeap<Cell>, evaluated: &mut usize| {
        *evaluated += 1;
        let bound = run_arc(a, period, m, step_fraction, sign).map_or(f64::INFINITY, |e| e.sup());
        heap.push(Cell { bound, arc: a });
    };
    for a in cover() {
        push(a, &mut heap, &mut evaluated);
    }
    let point_value = |a: &Arc| -> Option<Interval> {
        let mid = 0.5 * (a.lo + a.hi);
        run_arc(
            Arc {
                lo: mid,
                hi: mid,
                ..*a
            },
            period,
            m,
            step_fraction,
            sign,
        )
        .ok()
    };
    let mut best_point: Option<Interval> = None;
    let mut probed: Option<(f64, f64)> = None;
    while let Some(top) = heap.peek() {
        if evaluated >= budget {
            break;
        }
        if top.bound < 0.0 {
            // The attained lower end: the worst arc's midpoint, once per arc.
            if probed != Some((top.arc.lo, top.arc.hi)) {
                probed = Some((top.arc.lo, top.arc.hi));
                evaluated += 1;
                if let Some(p) = point_value(&top.arc)
                    && best_point.is_none_or(|b| p.inf() > b.inf())
                {
                    best_point = Some(p);
                }
            }
            if best_point.is_some_and(|p| top.bound - p.inf() <= rel_gap * p.inf().abs()) {
                break;
            }
        }
        let Some(cell) = heap.pop() else { break };
        if cell.arc.hi - cell.arc.lo < 1e-12 * (1.0 + cell.arc.lo.abs()) {
            heap.push(cell);
            break;
        }
        for child in bisect_arc(&cell.arc) {
            push(child, &mut heap, &mut evaluated);
        }
    }
    let top = heap.peek().map_or(f64::INFINITY, |c| c.bound);
    if !top.is_finite() {
        return Err(ProofError::NoShapeEnclosure { arcs: evaluated });
    }
    let lower = best_point.map_or(f64::NEG_INFINITY, |p| p.inf());
    let exponent = iv(lower.min(top), top);
    let sixth = |x: f64| point(x) / point(6.0);
    let factor = iv(
        if lower.is_finite() {
            exp(sixth(lower)).inf()
        } else {
            0.0
        },
        exp(sixth(top)).sup(),
    );
    Ok(Contraction {
        period,
        periods: m,
        factor,
        exponent,
        arcs: evaluated,
    })
}

/// The enclosure of `ln(ρ(P^m z)⁶/ρ(z)⁶)` for the shape `κ₀ = y/x³` of `z` (`x ≠ 0`),
/// over every Carathéodory solution from it (both continuations at a repelling fold).
pub fn exponent_at(
    kappa0: f64,
    period: f64,
    m: usize,
    step_fraction: f64,
) -> Result<Interval, ProofError> {
    let valid = kappa0.is_finite()
        && period.is_finite()
        && period > 0.0
        && period <= 64.0
        && (STEP_FRACTION_RANGE.0..=STEP_FRACTION_RANGE.1).contains(&step_fraction)
        && (1..=64).contains(&m);
    if !valid {
        return Err(ProofError::InvalidField {
            reason: "κ₀ finite, 0 < T ≤ 64, 1e-4 ≤ step_fraction ≤ 0.1 and 1 ≤ m ≤ 64",
        });
    }
    let a = Arc {
        chart: Chart::Kappa,
        lo: kappa0,
        hi: kappa0,
        lo_side: Side::Above,
        hi_side: Side::Below,
        exponent: point(0.0),
    };
    run_arc(a, period, m, step_fraction, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fold_rates_have_the_signs_of_the_argument() {
        let r = fold_rates().unwrap();
        assert!(folds_as_assumed(&r), "{r:?}");
        let want = [(-8.125, 2.0), (16.0, 5.875), (32.375, 2.0), (-16.0, 14.375)];
        for (x, (b, a)) in r.iter().zip(want) {
            assert!(x.below.contains(b) && x.above.contains(a), "{x:?}");
        }
    }

    #[test]
    fn the_reversed_loop_is_refused() {
        // Time reversal flips every rate: the repelling folds attract (sliding), so the
        // argument does not apply and nothing may be reported as proved.
        let r = fold_rates_of(-1.0).unwrap();
        assert!(!folds_as_assumed(&r));
        assert!(prove_contraction_of(0.0625, 1, SearchOptions::REACH, -1.0).is_err());
    }

    #[test]
    fn an_expanding_arc_is_not_called_contracting() {
        // Phase 1 alone near x = 0 expands ρ (W = 2d³ with d = −e ≈ 6^{−1/3} > 0): the
        // enclosure says so (its lower end is positive), it is not averaged away.
        let a = Arc {
            chart: Chart::Sigma,
            lo: -0.1,
            hi: 0.1,
            lo_side: Side::Above,
            hi_side: Side::Below,
            exponent: point(0.0),
        };
        let m = Mode {
            phase: Phase::First,
            sign: 1.0,
        };
        let out = advance_piece(a, m, 0.01, 5e-3, &mut 0).unwrap();
        assert!(out.exponent.inf() > 0.0, "{:?}", out.exponent);
    }

    #[test]
    fn charts_agree_on_their_overlap() {
        for k in [-9.0, -7.0, 6.5, 8.0, 9.5] {
            for phase in [Phase::First, Phase::Second] {
                let phase = Mode { phase, sign: 1.0 };
                let (fk, wk) = rates(Chart::Kappa, phase, point(k), Side::Above).unwrap();
                let sg = point(1.0) / cbrt_enclosure(k).unwrap();
                let (fs, ws) = rates(Chart::Sigma, phase, sg, Side::Above).unwrap();
                // dσ/dt = −σ κ'/(3κ).
                let sm = sg.mid();
                let want = -sm * fk.mid() / (3.0 * k);
                assert!((fs.mid() - want).abs() < 1e-9 * (1.0 + want.abs()), "{k}");
                assert!(
                    (ws.mid() - wk.mid()).abs() < 1e-9 * (1.0 + wk.mid().abs()),
                    "{k}"
                );
            }
        }
    }

    #[test]
    fn roots_are_enclosed_tightly() {
        for (k, br) in [
            (0.0, Branch::C),
            (1.0, Branch::B),
            (2.5, Branch::B),
            (4.0, Branch::B),
            (4.0, Branch::A),
            (100.0, Branch::A),
            (-100.0, Branch::C),
        ] {
            let s = s_enclosure(point(k), br).unwrap();
            assert!(g_minus(s, point(k)).contains(0.0));
            assert!(s.wid() < 1e-6, "{k} {br:?} {s:?}");
        }
    }
}
