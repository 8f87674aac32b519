//! `src/certified`: interval enclosures of `sin`/`cos`, the ring and series arithmetic,
//! fields written once (`piece_at`, `eval_at`, `jacobian_at`), the validated period
//! run and point images, step polynomials, Krawczyk's test and the certified orbit,
//! on hostile fields (period and ω enclosures that are entire, empty, negative,
//! NaN-built, huge or inconsistent; hostile breakpoints), boxes and step counts. See
//! the crate docs of `tests/fuzz/main.rs`.
//!
//! An `Ok` proof is held to what it claims: every enclosure bounded and non-empty,
//! `start ⊆ box_`, a finite multiplier bound, and, where the truth is known in closed
//! form (linear fields, Example 4.1, Example 4.3.2's orbit ≡ 0), the truth inside the
//! enclosures (with a few ulps of slack for the closed form's own rounding); `stable`
//! never claimed for an unstable orbit.

use crate::*;
use flapping_flight::certified::elementary::exp;
use flapping_flight::certified::field::{CertifiedField, Phase, eval_at, jacobian_at, piece_at};
use flapping_flight::certified::homogeneous::{
    SearchOptions, exponent_at, fold_rates, folds_as_assumed, prove_contraction,
};
use flapping_flight::certified::integrate::{
    MAX_STEPS, PeriodRun, image_of_point, image_of_point_direct, period_map_f64, period_run,
    period_run_with,
};
use flapping_flight::certified::orbit::{CertifiedOrbit, TimeDual, certify, krawczyk};
use flapping_flight::certified::ring::{Dual, Ring, point};
use flapping_flight::certified::series::Series;
use flapping_flight::certified::trig;
use flapping_flight::model::VectorField;
use flapping_flight::model::catalogue::{Ex41, Ex421, Ex432Exact, Ex441, ex_4_3_1};
use inari::Interval;
use nalgebra::Vector2;
use std::f64::consts::{PI, TAU};
use std::sync::OnceLock;

/// Cases in this module (asserted).
const CASES: u32 = 3381;

// ---------------------------------------------------------------------------------------
// Intervals
// ---------------------------------------------------------------------------------------

/// `[a, b]`, or EMPTY when that is not an interval (a NaN, `a > b`, `a = b = ±∞`).
fn iv(a: f64, b: f64) -> Interval {
    Interval::try_from((a, b)).unwrap_or(Interval::EMPTY)
}

/// Non-empty with finite ends.
fn bounded(a: Interval) -> bool {
    !a.is_empty() && a.inf().is_finite() && a.sup().is_finite()
}

/// `[inf, sup]` (inari's `Debug` shows its representation `(−inf, sup)`).
fn show(i: Interval) -> String {
    if i.is_empty() {
        "[empty]".into()
    } else {
        format!("[{:e}, {:e}]", i.inf(), i.sup())
    }
}

/// Every enclosure bounded and non-empty, else `Bad::NonFinite` naming the first.
fn all_bounded(what: &str, xs: impl IntoIterator<Item = Interval>) -> Result<(), Bad> {
    for (i, x) in xs.into_iter().enumerate() {
        if !bounded(x) {
            return Err(Bad::NonFinite(format!("{what}[{i}] = {}", show(x))));
        }
    }
    Ok(())
}

/// `x` inside `i` widened by `slack` (the closed form's own rounding).
fn holds(i: Interval, x: f64, slack: f64) -> bool {
    !i.is_empty() && i.inf() - slack <= x && x <= i.sup() + slack
}

/// Checks the real value `x` (a closed form in f64, of rounding `slack`) is enclosed.
fn encloses(what: &str, i: Interval, x: f64, slack: f64) -> Result<(), Bad> {
    if !x.is_finite() {
        return Ok(());
    }
    check(holds(i, x, slack), || {
        format!(
            "{what}: {} does not enclose {x:e} (slack {slack:e})",
            show(i)
        )
    })
}

/// Slack for a closed form of magnitude `scale`: 64 ulps, plus the smallest normal.
fn ulps(scale: f64) -> f64 {
    64.0 * f64::EPSILON * scale.abs() + f64::MIN_POSITIVE
}

/// Hostile intervals: entire, empty, NaN-built, half-lines, huge, tiny, subnormal
/// widths, ordinary ones and exactly representable multiples of π.
fn hostile_interval() -> BoxedStrategy<Interval> {
    prop_oneof![
        Just(Interval::ENTIRE),
        Just(Interval::EMPTY),
        Just(point(f64::NAN)),
        Just(iv(f64::NEG_INFINITY, 0.0)),
        Just(iv(1e308, f64::INFINITY)),
        Just(iv(1e300, 1e300)),
        Just(iv(-1e300, 1e300)),
        Just(iv(5e-324, 1e-323)),
        (hostile(), hostile()).prop_map(|(a, b)| iv(a.min(b), a.max(b))),
        (-1e3f64..1e3, decades(-20.0, 1.0)).prop_map(|(a, w)| iv(a, a + w)),
        (-8.0f64..8.0).prop_map(|a| iv(a, a)),
        (-8.0f64..8.0).prop_map(|a| iv(a, next_up(a))),
        (-64i32..64, 0u8..3).prop_map(|(k, d)| {
            let x = k as f64 * PI;
            match d {
                0 => iv(x, x),
                1 => iv(next_down(x), next_up(x)),
                _ => iv(x, x + PI),
            }
        }),
        (-1e17f64..1e17).prop_map(|a| iv(a, a)),
        decades(-320.0, -300.0).prop_map(|a| iv(-a, a)),
    ]
    .boxed()
}

fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0.0 {
        return 5e-324;
    }
    let b = x.to_bits();
    f64::from_bits(if x > 0.0 { b + 1 } else { b - 1 })
}

fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// Finite points of `i` to check enclosures at: its ends, midpoint and seven more.
fn samples(i: Interval) -> Vec<f64> {
    if i.is_empty() {
        return vec![];
    }
    let (a, b) = (i.inf(), i.sup());
    let mut v = vec![a, b, i.mid()];
    if a.is_finite() && b.is_finite() {
        for k in 1..8 {
            v.push(a + (b - a) * (k as f64 / 8.0));
        }
    }
    v.retain(|x| x.is_finite() && *x >= a && *x <= b);
    v
}

// ---------------------------------------------------------------------------------------
// Hostile fields
// ---------------------------------------------------------------------------------------

/// How a field encloses its period or ω (`v` a true enclosure of the true value).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Encl {
    Exact,
    /// `v ± r·|v|`.
    Wide(f64),
    Entire,
    Empty,
    Negative,
    Zero,
    Huge,
    Subnormal,
    /// `point(NaN)` (which `ring::point` makes entire).
    NanBuilt,
    /// `1/5e-324`: `[f64::MAX, +∞]`.
    Overflow,
    /// `v·s`: consistent with nothing (the other one then lies).
    Off(f64),
}

impl Encl {
    fn of(self, v: Interval) -> Interval {
        match self {
            Encl::Exact => v,
            Encl::Wide(r) => v + iv(-r * v.mag(), r * v.mag()),
            Encl::Entire => Interval::ENTIRE,
            Encl::Empty => Interval::EMPTY,
            Encl::Negative => -v,
            Encl::Zero => point(0.0),
            Encl::Huge => point(1e300),
            Encl::Subnormal => point(5e-324),
            Encl::NanBuilt => point(f64::NAN),
            Encl::Overflow => point(1.0) / point(5e-324),
            Encl::Off(s) => v * point(s),
        }
    }
    /// Whether the enclosure contains the true value.
    fn truthful(self) -> bool {
        matches!(
            self,
            Encl::Exact | Encl::Wide(_) | Encl::Entire | Encl::NanBuilt
        )
    }
}

fn encl() -> BoxedStrategy<Encl> {
    prop_oneof![
        12 => Just(Encl::Exact),
        2 => prop_oneof![decades(-15.0, -6.0), decades(-2.0, 1.0)].prop_map(Encl::Wide),
        1 => Just(Encl::Entire),
        1 => Just(Encl::Empty),
        1 => Just(Encl::Negative),
        1 => Just(Encl::Zero),
        1 => Just(Encl::Huge),
        1 => Just(Encl::Subnormal),
        1 => Just(Encl::NanBuilt),
        1 => Just(Encl::Overflow),
        2 => prop_oneof![Just(0.5), Just(2.0), Just(1.0 + 1e-6), Just(1.0 - 1e-9)]
            .prop_map(Encl::Off),
    ]
    .boxed()
}

/// The right-hand side of a hostile scalar field.
#[derive(Debug, Clone, Copy, PartialEq)]
enum K1 {
    /// `x' = a x + b sin ωt`.
    Linear(f64, f64),
    /// `x' = a x ± 1`, `+` on even pieces.
    Piecewise(f64),
    /// `x' = c x²`.
    Blowup(f64),
    /// `x' = a x − x³ + b cos ωt`.
    Cubic(f64, f64),
}

/// A scalar field with period `p` (true), hostile enclosures and breakpoints.
#[derive(Debug, Clone, PartialEq)]
struct H1 {
    p: f64,
    pe: Encl,
    we: Encl,
    bps: Vec<f64>,
    kind: K1,
}

impl CertifiedField<1> for H1 {
    fn period(&self) -> Interval {
        self.pe.of(point(self.p))
    }
    fn omega(&self) -> Interval {
        self.we.of(Interval::TAU / point(self.p))
    }
    fn breakpoints(&self) -> &[f64] {
        &self.bps
    }
    fn eval<R: Ring>(&self, x: &[R; 1], ph: &Phase<R>) -> [R; 1] {
        let x = x[0].clone();
        [match self.kind {
            K1::Linear(a, b) => R::constant(a) * x + R::constant(b) * ph.s.clone(),
            K1::Piecewise(a) => {
                R::constant(a) * x
                    + R::constant(if ph.piece.is_multiple_of(2) {
                        1.0
                    } else {
                        -1.0
                    })
            }
            K1::Blowup(c) => R::constant(c) * x.clone() * x,
            K1::Cubic(a, b) => {
                R::constant(a) * x.clone() - x.clone() * x.clone() * x
                    + R::constant(b) * ph.c.clone()
            }
        }]
    }
}

impl H1 {
    /// The enclosures hold the truth and the breakpoints are valid: closed forms apply.
    fn truthful(&self) -> bool {
        self.pe.truthful()
            && self.we.truthful()
            && self.p.is_finite()
            && self.p > 0.0
            && self.bps.len() <= 64
            && self.bps.iter().all(|b| *b > 0.0 && *b < 1.0)
            && self.bps.windows(2).all(|w| w[0] < w[1])
    }

    /// The exact period map `P(x0)` and its derivative, with a scale for the slack;
    /// `None` where there is no closed form (or the solution blows up: `Some` of ∞).
    fn exact_map(&self, x0: f64) -> Option<(f64, f64, f64)> {
        let p = self.p;
        match self.kind {
            K1::Linear(a, b) => {
                let w = TAU / p;
                let beta = -b * w / (a * a + w * w);
                let m = (a * p).exp();
                let dx = if x0 == beta { 0.0 } else { m * (x0 - beta) };
                Some((beta + dx, m, beta.abs() + dx.abs()))
            }
            K1::Piecewise(a) => {
                let ends: Vec<f64> = std::iter::once(0.0)
                    .chain(self.bps.iter().copied())
                    .chain(std::iter::once(1.0))
                    .collect();
                let mut x = x0;
                let mut scale = x0.abs();
                for (k, e) in ends.windows(2).enumerate() {
                    let d = (e[1] - e[0]) * p;
                    let c = if k % 2 == 0 { 1.0 } else { -1.0 };
                    let growth = if a == 0.0 { d } else { (a * d).exp_m1() / a };
                    x = (a * d).exp() * x + c * growth;
                    scale = scale.max(x.abs()) + growth.abs();
                }
                (!x.is_nan()).then_some((x, (a * p).exp(), scale))
            }
            K1::Blowup(c) => {
                let den = 1.0 - c * x0 * p;
                if den > 0.0 {
                    Some((x0 / den, 1.0 / (den * den), (x0 / den).abs() * 4.0))
                } else {
                    Some((f64::INFINITY, f64::INFINITY, 0.0))
                }
            }
            K1::Cubic(..) => None,
        }
    }

    /// The closed-form fixed point of `P` (the orbit's start), with its scale.
    fn fixed_point(&self) -> Option<(f64, f64)> {
        let p = self.p;
        match self.kind {
            K1::Linear(a, b) if a != 0.0 => {
                let w = TAU / p;
                let beta = -b * w / (a * a + w * w);
                Some((beta, beta.abs()))
            }
            K1::Piecewise(a) if a != 0.0 => {
                // P(x) = m x + q: x* = q / (1 − m).
                let (q, _, s) = self.exact_map(0.0)?;
                let x = q / -(a * p).exp_m1();
                Some((x, x.abs() + s / (a * p).exp_m1().abs()))
            }
            _ => None,
        }
    }

    /// The true multiplier `e^{aT}` (`None` without one in closed form).
    fn multiplier(&self) -> Option<f64> {
        match self.kind {
            K1::Linear(a, _) | K1::Piecewise(a) => Some((a * self.p).exp()),
            _ => None,
        }
    }

    /// Whether the field has an unstable (or neutral) orbit, if any: `a ≥ 0`.
    fn unstable(&self) -> bool {
        match self.kind {
            K1::Linear(a, _) | K1::Piecewise(a) => a >= 0.0,
            K1::Blowup(_) => true,
            K1::Cubic(..) => false,
        }
    }
}

fn breakpoints() -> BoxedStrategy<Vec<f64>> {
    prop_oneof![
        6 => Just(vec![]),
        3 => prop::collection::vec(0.01f64..0.99, 1..4).prop_map(|mut v| {
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        }),
        1 => hostile_vec(1..4),
        1 => prop_oneof![
            Just(vec![0.0]),
            Just(vec![1.0]),
            Just(vec![0.5, 0.5]),
            Just(vec![0.7, 0.3]),
            Just(vec![f64::NAN]),
            Just(vec![0.5, 0.5 + 1e-16]),
            Just((1..=64).map(|k| k as f64 / 65.0).collect::<Vec<_>>()),
            Just((1..=65).map(|k| k as f64 / 66.0).collect::<Vec<_>>()),
        ],
    ]
    .boxed()
}

fn k1() -> BoxedStrategy<K1> {
    prop_oneof![
        4 => (mostly(6, -4.0f64..4.0), mostly(6, -3.0f64..3.0)).prop_map(|(a, b)| K1::Linear(a, b)),
        2 => mostly(6, -3.0f64..3.0).prop_map(K1::Piecewise),
        1 => mostly(4, -2.0f64..2.0).prop_map(K1::Blowup),
        1 => (mostly(6, -2.0f64..1.0), mostly(6, -2.0f64..2.0)).prop_map(|(a, b)| K1::Cubic(a, b)),
    ]
    .boxed()
}

fn h1() -> BoxedStrategy<H1> {
    (mostly(8, 0.05f64..2.0), encl(), encl(), breakpoints(), k1())
        .prop_map(|(p, pe, we, bps, kind)| H1 {
            p,
            pe,
            we,
            bps,
            kind,
        })
        .boxed()
}

/// A truthful smooth linear field (the fixtures of the image and polynomial targets).
fn linear(a: f64, b: f64, p: f64) -> H1 {
    H1 {
        p,
        pe: Encl::Exact,
        we: Encl::Exact,
        bps: vec![],
        kind: K1::Linear(a, b),
    }
}

/// `z' = (a + ik) z + b sin ωt` as `(x, y)`: a damped (or growing) rotation, forced.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spiral {
    a: f64,
    k: f64,
    b: f64,
    p: f64,
    pe: Encl,
    we: Encl,
}

impl CertifiedField<2> for Spiral {
    fn period(&self) -> Interval {
        self.pe.of(point(self.p))
    }
    fn omega(&self) -> Interval {
        self.we.of(Interval::TAU / point(self.p))
    }
    fn eval<R: Ring>(&self, x: &[R; 2], ph: &Phase<R>) -> [R; 2] {
        let (a, k) = (R::constant(self.a), R::constant(self.k));
        [
            a.clone() * x[0].clone() - k.clone() * x[1].clone()
                + R::constant(self.b) * ph.s.clone(),
            k * x[0].clone() + a * x[1].clone(),
        ]
    }
}

/// Complex numbers for the spiral's closed form.
#[derive(Debug, Clone, Copy)]
struct C(f64, f64);
impl C {
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
}

impl Spiral {
    fn truthful(&self) -> bool {
        self.pe.truthful() && self.we.truthful() && self.p.is_finite() && self.p > 0.0
    }
    /// The periodic solution's start `u + v` (`z = u e^{iωt} + v e^{−iωt}`) and the
    /// multiplier `e^{λT}`.
    fn fixed_point(&self) -> (C, C, f64) {
        let r = (self.a * self.p).exp();
        let m = C(r * (self.k * self.p).cos(), r * (self.k * self.p).sin());
        if self.b == 0.0 {
            return (C(0.0, 0.0), m, 0.0);
        }
        let w = TAU / self.p;
        let lam = C(self.a, self.k);
        let two_i = C(0.0, 2.0);
        let u = C(self.b, 0.0).div(two_i.mul(C(0.0, w).sub(lam)));
        let v = C(self.b, 0.0).div(two_i.mul(C(0.0, w).add(lam)));
        (u.add(v), m, u.abs() + v.abs())
    }
}

fn spiral() -> BoxedStrategy<Spiral> {
    (
        mostly(6, -3.0f64..1.0),
        mostly(6, -5.0f64..5.0),
        mostly(6, -2.0f64..2.0),
        mostly(8, 0.1f64..2.0),
        encl(),
        encl(),
    )
        .prop_map(|(a, k, b, p, pe, we)| Spiral { a, k, b, p, pe, we })
        .boxed()
}

/// Step counts: 0, 1, small, the limit and past it.
fn steps() -> BoxedStrategy<usize> {
    prop_oneof![
        1 => Just(0usize),
        1 => Just(1usize),
        4 => 2usize..16,
        8 => 16usize..48,
        1 => Just(MAX_STEPS),
        1 => Just(MAX_STEPS + 1),
        1 => Just(usize::MAX),
    ]
    .boxed()
}

/// Whether a step count is past what a case runs in its time limit (a period run at
/// `MAX_STEPS` takes seconds, a proof up to a minute: linear in the count the caller
/// asks for, and bounded by `MAX_STEPS`); such cases are counted `survived`, unrun.
fn costly(steps: usize) -> bool {
    steps > 4096 && steps <= MAX_STEPS
}

/// Hostile boxes: ordinary, points, subnormal widths, entire, empty, huge.
fn hostile_box() -> BoxedStrategy<Interval> {
    prop_oneof![
        6 => (-2.0f64..2.0, decades(-12.0, -1.0)).prop_map(|(c, r)| iv(c - r, c + r)),
        2 => (-2.0f64..2.0).prop_map(|c| iv(c, c)),
        1 => (-2.0f64..2.0).prop_map(|c| iv(c, next_up(c))),
        1 => Just(iv(0.0, 5e-324)),
        1 => Just(Interval::ENTIRE),
        1 => Just(Interval::EMPTY),
        1 => Just(iv(-1e300, 1e300)),
        1 => Just(iv(1e300, 1e300)),
        1 => hostile_interval(),
    ]
    .boxed()
}

/// The checks every period run must pass: lengths, bounded enclosures, the start.
fn run_is_sound<const N: usize>(run: &PeriodRun<N>, x0: &[Interval; N]) -> Result<(), Bad> {
    check(
        run.points.len() == run.steps.len() + 1 && run.jacobians.len() == run.steps.len(),
        || {
            format!(
                "lengths: {} points, {} steps, {} jacobians",
                run.points.len(),
                run.steps.len(),
                run.jacobians.len()
            )
        },
    )?;
    check(run.points[0].x == *x0, || {
        "the first point is not the start".into()
    })?;
    for (k, p) in run.points.iter().enumerate() {
        all_bounded(&format!("points[{k}].x"), p.x)?;
        all_bounded(&format!("points[{k}].v"), p.v.iter().flatten().copied())?;
    }
    for (k, j) in run.jacobians.iter().enumerate() {
        all_bounded(&format!("jacobians[{k}]"), j.iter().flatten().copied())?;
    }
    for (k, s) in run.steps.iter().enumerate() {
        all_bounded(
            &format!("steps[{k}].coef"),
            s.coef.iter().flatten().copied(),
        )?;
        all_bounded(&format!("steps[{k}].h, theta"), [s.h, s.theta, s.omega])?;
    }
    Ok(())
}

/// A Krawczyk box's or orbit's claims: bounded, image inside the box.
fn orbit_is_sound<const N: usize>(o: &CertifiedOrbit<N>) -> Result<(), Bad> {
    all_bounded("box_", o.box_)?;
    all_bounded("start", o.start)?;
    all_bounded("size", [o.size])?;
    all_bounded("component_size", o.component_size)?;
    all_bounded("monodromy", o.monodromy.iter().flatten().copied())?;
    all_finite("multiplier_bound", [o.multiplier_bound])?;
    for i in 0..N {
        check(o.start[i].subset(o.box_[i]), || {
            format!(
                "start[{i}] = {:?} not inside box_ {:?}",
                o.start[i], o.box_[i]
            )
        })?;
        check(o.component_size[i].sup() <= o.size.sup(), || {
            format!("component_size[{i}] above size: {:?}", o.component_size[i])
        })?;
    }
    check(o.size.inf() <= o.size.sup() && o.size.inf() >= 0.0, || {
        format!("size {:?}", o.size)
    })?;
    check(o.multiplier_bound >= 0.0, || {
        format!("multiplier_bound {}", o.multiplier_bound)
    })?;
    check(o.steps == o.run.steps.len(), || {
        "steps ≠ run.steps.len()".into()
    })?;
    if o.stable {
        check(o.multiplier_bound < 1.0 + 1e-12, || {
            format!("stable with a multiplier bound {}", o.multiplier_bound)
        })?;
    }
    // The monodromy's multipliers are bounded by the bound: its diagonal for N = 1.
    if N == 1 {
        check(
            o.monodromy[0][0].mag() <= o.multiplier_bound * (1.0 + 1e-12),
            || {
                format!(
                    "monodromy {:?} above multiplier_bound {}",
                    o.monodromy[0][0], o.multiplier_bound
                )
            },
        )?;
    }
    Ok(())
}

#[test]
fn fuzz_certified() {
    let mut m = Module::new("certified");

    // --- trig ------------------------------------------------------------------------------
    m.fuzz("trig::{sin, cos}", 500, hostile_interval(), |x| {
        let (s, c) = (trig::sin(x), trig::cos(x));
        if x.is_empty() {
            return Ok(Out::Survived);
        }
        for (name, r) in [("sin", s), ("cos", c)] {
            check(!r.is_empty() && r.inf() >= -1.0 && r.sup() <= 1.0, || {
                format!("{name}({x:?}) = {r:?}: not a non-empty part of [−1, 1]")
            })?;
        }
        for t in samples(x) {
            let (vs, vc) = (t.sin(), t.cos());
            // libm's sin and cos are within 1 ulp.
            encloses(
                &format!("sin({t:e}) in sin({x:?})"),
                s,
                vs,
                2.0 * f64::EPSILON * vs.abs() + 1e-320,
            )?;
            encloses(
                &format!("cos({t:e}) in cos({x:?})"),
                c,
                vc,
                2.0 * f64::EPSILON * vc.abs() + 1e-320,
            )?;
        }
        Ok(Out::Accepted)
    });

    // --- ring and series ----------------------------------------------------------------------
    m.fuzz(
        "ring::{point, Dual}, series::Series",
        300,
        (hostile_interval(), hostile_interval(), hostile()),
        |(x, y, k)| {
            // e(x, y) = x·y − (x + y)·x + k·y = −x² + k y, written so that intervals
            // see every operation: the enclosure is wider than the real range but holds it.
            fn e<R: Ring>(x: R, y: R, k: f64) -> R {
                x.clone() * y.clone() - (x.clone() + y.clone()) * x + R::constant(k) * y
            }
            let iv_val = e(x, y, k);
            // Duals along x and y.
            let xd = Dual::<Interval, 2> {
                v: x,
                d: [point(1.0), point(0.0)],
            };
            let yd = Dual::<Interval, 2> {
                v: y,
                d: [point(0.0), point(1.0)],
            };
            let dv = e(xd, yd, k);
            // Series in τ: x + τ, y constant.
            let mut xs = [point(0.0); 4];
            xs[0] = x;
            xs[1] = point(1.0);
            let xs = Series::<Interval, 4>::full(xs);
            let ys = Series::<Interval, 4>::constant_series(y);
            let sv = e(xs, ys, k);
            let _ = (Dual::<f64, 1>::lift(k) * Dual::lift(k)).v;
            let _ = <f64 as Ring>::enclosure(x);
            if !k.is_finite() {
                return Ok(Out::Survived);
            }
            check(
                dv.v == iv_val || (dv.v.is_empty() && iv_val.is_empty()),
                || format!("the dual's value {:?} ≠ the interval's {iv_val:?}", dv.v),
            )?;
            for a in samples(x) {
                for b in samples(y) {
                    let v = -a * a + k * b;
                    let scale = 4.0 * (a * a + (a * b).abs() + (k * b).abs());
                    if !scale.is_finite() {
                        continue;
                    }
                    encloses(&format!("e({a:e}, {b:e})"), iv_val, v, ulps(scale))?;
                    encloses("the dual's value", dv.v, v, ulps(scale))?;
                    encloses("∂e/∂x", dv.d[0], -2.0 * a, ulps(4.0 * a))?;
                    encloses("∂e/∂y", dv.d[1], k, ulps(k))?;
                    // e(a + τ, b) = (−a² + k b) − 2a τ − τ².
                    encloses("series c0", sv.c[0], v, ulps(scale))?;
                    encloses("series c1", sv.c[1], -2.0 * a, ulps(4.0 * a))?;
                    encloses("series c2", sv.c[2], -1.0, ulps(1.0))?;
                    encloses("series c3", sv.c[3], 0.0, ulps(1.0))?;
                }
            }
            Ok(Out::Accepted)
        },
    );

    // --- fields written once -----------------------------------------------------------------
    m.fuzz(
        "field::piece_at",
        200,
        (breakpoints(), prop_oneof![0.0f64..1.0, hostile()]),
        |(bps, s)| {
            let k = piece_at(&bps, s);
            check(k <= bps.len(), || {
                format!("piece {k} of {} breakpoints", bps.len())
            })?;
            let valid =
                bps.iter().all(|b| *b > 0.0 && *b < 1.0) && bps.windows(2).all(|w| w[0] < w[1]);
            if !(valid && (0.0..1.0).contains(&s)) {
                return Ok(Out::Survived);
            }
            let lo = if k == 0 { 0.0 } else { bps[k - 1] };
            let hi = bps.get(k).copied().unwrap_or(1.0);
            check(lo <= s && s < hi, || {
                format!("phase {s} put in piece {k} = [{lo}, {hi})")
            })?;
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "field::{eval_at, jacobian_at}",
        300,
        (
            h1(),
            mostly(4, -10.0f64..10.0),
            mostly(4, -3.0f64..3.0),
            0u8..3,
        ),
        |(f, t, x, which)| {
            let moderate = t.is_finite() && x.is_finite() && t.abs() < 1e6 && x.abs() < 1e6;
            match which {
                0 => {
                    let v = eval_at(&f, t, &[x])[0];
                    let j = jacobian_at(&f, t, &[x])[0][0];
                    let (w, p) = (f.omega().mid(), f.period().mid());
                    if !(moderate && f.truthful() && w.is_finite() && p.is_finite() && p > 0.0) {
                        return Ok(Out::Survived);
                    }
                    let piece = piece_at(&f.bps, (t / p).rem_euclid(1.0));
                    let (want, dwant) = match f.kind {
                        K1::Linear(a, b) => (a * x + b * (w * t).sin(), a),
                        K1::Piecewise(a) => {
                            (a * x + if piece.is_multiple_of(2) { 1.0 } else { -1.0 }, a)
                        }
                        K1::Blowup(c) => (c * x * x, 2.0 * c * x),
                        K1::Cubic(a, b) => (a * x - x * x * x + b * (w * t).cos(), a - 3.0 * x * x),
                    };
                    if !(want.is_finite() && dwant.is_finite()) {
                        return Ok(Out::Survived);
                    }
                    check(close(v, want, 1e-12) && close(j, dwant, 1e-12), || {
                        format!("eval_at = {v}, jacobian_at = {j}; the field is {want}, {dwant}")
                    })?;
                    Ok(Out::Accepted)
                }
                1 => {
                    // Example 4.1 at A = x, T = f.p: −y + A sin(2πt/T) at y = 0.5.
                    let g = match Ex41::new(x, f.p) {
                        Ok(g) => g,
                        Err(e) => return rejected(&e),
                    };
                    let v = eval_at(&g, t, &[0.5])[0];
                    let j = jacobian_at(&g, t, &[0.5])[0][0];
                    if !(moderate && f.p > 1e-3) {
                        return Ok(Out::Survived);
                    }
                    let want = -0.5 + x * (TAU / f.p * t).sin();
                    check(close(v, want, 1e-9) && j == -1.0, || {
                        format!("Ex41: eval_at = {v} (want {want}), jacobian_at = {j}")
                    })?;
                    Ok(Out::Accepted)
                }
                _ => {
                    let g = match Ex441::new(f.p, x.abs()) {
                        Ok(g) => g,
                        Err(e) => return rejected(&e),
                    };
                    let s = [0.25, -0.5];
                    let v = eval_at(&g, t, &s);
                    let j = jacobian_at(&g, t, &s);
                    let vf = VectorField::eval(&g, t, &Vector2::new(s[0], s[1]));
                    let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
                    check(same(v[0], vf[0]) && same(v[1], vf[1]), || {
                        format!("Ex441: eval_at {v:?} ≠ VectorField::eval {vf:?}")
                    })?;
                    if !(moderate && (1e-3..1e3).contains(&x.abs()) && (1e-3..1e3).contains(&f.p)) {
                        return Ok(Out::Survived);
                    }
                    // ∂/∂(x, z) of (2z² − 1, (−z + g(1 − x) sin(t/T))/ε).
                    let sn = (t / x.abs()).sin();
                    let want = [[0.0, 4.0 * s[1]], [-g.gain() * sn / f.p, -1.0 / f.p]];
                    let ok = (0..2).all(|i| (0..2).all(|k| close(j[i][k], want[i][k], 1e-9)));
                    check(ok, || format!("Ex441 jacobian_at {j:?}, want {want:?}"))?;
                    accept_finite("Ex441", [v[0], v[1]])
                }
            }
        },
    );

    // --- the validated period run ----------------------------------------------------------------
    m.fuzz(
        "period_run, period_run_with (scalar)",
        260,
        (h1(), hostile_box(), steps(), any::<bool>()),
        |(f, b, steps, variational)| {
            if costly(steps) {
                return Ok(Out::Survived);
            }
            let r = if variational {
                period_run(&f, [b], steps)
            } else {
                period_run_with(&f, [b], steps, false)
            };
            let run = match r {
                Ok(run) => run,
                Err(e) => return rejected(&e),
            };
            run_is_sound(&run, &[b])?;
            let end = run.end();
            if f.truthful() {
                for x0 in samples(b) {
                    if let Some((px, dp, scale)) = f.exact_map(x0) {
                        check(px.is_finite(), || {
                            format!(
                                "an enclosure {:?} of a solution that blows up from {x0}",
                                end.x[0]
                            )
                        })?;
                        encloses(&format!("P({x0:e})"), end.x[0], px, ulps(scale))?;
                        if variational {
                            encloses(&format!("DP({x0:e})"), end.v[0][0], dp, ulps(dp))?;
                        }
                    }
                }
            }
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "period_run (two-dimensional, Lohner's QR)",
        120,
        (spiral(), hostile_box(), hostile_box(), steps()),
        |(f, bx, by, steps)| {
            if costly(steps) {
                return Ok(Out::Survived);
            }
            let run = match period_run(&f, [bx, by], steps) {
                Ok(run) => run,
                Err(e) => return rejected(&e),
            };
            run_is_sound(&run, &[bx, by])?;
            if f.truthful() {
                let (zs, m, _) = f.fixed_point();
                let end = run.end();
                for x in samples(bx).into_iter().take(3) {
                    for y in samples(by).into_iter().take(3) {
                        // P(z) = z* + e^{λT}(z − z*).
                        let pz = zs.add(m.mul(C(x, y).sub(zs)));
                        let scale = zs.abs() + m.abs() * (C(x, y).sub(zs)).abs();
                        encloses("P(z).x", end.x[0], pz.0, ulps(4.0 * scale))?;
                        encloses("P(z).y", end.x[1], pz.1, ulps(4.0 * scale))?;
                    }
                }
                encloses("DP[0][0]", end.v[0][0], m.0, ulps(4.0 * m.abs()))?;
                encloses("DP[1][0]", end.v[1][0], m.1, ulps(4.0 * m.abs()))?;
            }
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "image_of_point_direct, period_map_f64",
        220,
        (h1(), mostly(6, -2.0f64..2.0), steps()),
        |(f, x, steps)| {
            // The floating-point map is cheap at MAX_STEPS (a third of a second).
            let fl = period_map_f64(&f, [x], steps);
            let direct = (!costly(steps)).then(|| image_of_point_direct(&f, [x], steps));
            let mut out = Out::Rejected;
            match direct {
                None => {}
                Some(Ok(p)) => {
                    all_bounded("image_of_point_direct", p)?;
                    if f.truthful()
                        && let Some((px, _, scale)) = f.exact_map(x)
                    {
                        check(px.is_finite(), || {
                            format!("an enclosure {:?} of a solution that blows up", p[0])
                        })?;
                        encloses(&format!("P({x:e})"), p[0], px, ulps(scale))?;
                    }
                    out = Out::Accepted;
                }
                Some(Err(e)) => {
                    rejected(&e)?;
                }
            }
            match fl {
                Ok((px, dp)) => {
                    all_finite("period_map_f64", [px[0], dp[0][0]])?;
                    out = Out::Accepted;
                }
                Err(e) => {
                    rejected(&e)?;
                }
            }
            Ok(out)
        },
    );
    m.fuzz(
        "image_of_point (own, mismatched, hand-built)",
        160,
        (
            (
                mostly(6, -3.0f64..-0.1),
                mostly(6, -2.0f64..2.0),
                0.1f64..1.0,
            ),
            (-2.0f64..2.0, decades(-8.0, -1.0)),
            mostly(6, -3.0f64..3.0),
            1usize..24,
            0u8..6,
        ),
        |((a, b, p), (c, r), x, steps, how)| {
            let f = linear(a, b, p);
            let b0 = iv(c - r, c + r);
            // The run `image_of_point` borrows: its own, one of another field, one of
            // another step count, one truncated, one with no points.
            let run = match how {
                0 | 1 => period_run(&f, [b0], steps),
                2 => period_run(&linear(a + 1.0, b, p), [b0], steps),
                3 => period_run(&f, [b0], steps + 1),
                _ => period_run(&f, [b0], steps),
            };
            let mut run = match run {
                Ok(run) => run,
                Err(e) => return rejected(&e),
            };
            match how {
                4 => {
                    run.points.truncate(1);
                }
                5 => {
                    run.points.clear();
                    run.steps.clear();
                }
                _ => {}
            }
            let x = if how == 1 { x } else { c };
            match image_of_point(&f, [x], steps, &run) {
                Ok(px) => {
                    all_bounded("image_of_point", px)?;
                    if let Some((want, _, scale)) = f.exact_map(x) {
                        encloses(&format!("P({x:e}) (run {how})"), px[0], want, ulps(scale))?;
                    }
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );

    // --- step polynomials ------------------------------------------------------------------------
    m.fuzz(
        "StepPolynomial::{eval, derivative}",
        200,
        (0usize..4, 0u8..4, hostile_interval(), 0.0f64..1.2),
        |(k, mode, tau, frac)| {
            let run = poly_fixture();
            let s = &run.steps[k.min(run.steps.len() - 1)];
            let h = s.h.sup();
            // A τ range inside [0, 1.2 h], a point there, or a hostile interval. The
            // field is scalar: component 0 (an index ≥ N is a target of its own).
            let tau = match mode {
                0 => iv(0.0, frac * h),
                1 => point(frac * h),
                _ => tau,
            };
            if mode == 3 {
                // A component the scalar field does not have: nothing is known of it.
                for i in [1, 2, usize::MAX] {
                    let (v, d) = (s.eval(i, tau), s.derivative(i, tau));
                    check(v == Interval::ENTIRE && d == Interval::ENTIRE, || {
                        format!(
                            "component {i} of a scalar step: {} and {}",
                            show(v),
                            show(d)
                        )
                    })?;
                }
                return Ok(Out::Accepted);
            }
            let i = 0;
            let v = s.eval(i, tau);
            let d = s.derivative(i, tau);
            if tau.is_empty() {
                return Ok(Out::Survived);
            }
            // The midpoint polynomial is one member of the enclosure.
            let mid: Vec<f64> = s.coef[i].iter().map(|c| c.mid()).collect();
            for t in samples(tau) {
                let (mut pv, mut pd, mut sc, mut sd) = (0.0, 0.0, 0.0, 0.0);
                for (j, c) in mid.iter().enumerate().rev() {
                    pv = pv * t + c;
                    sc = sc * t.abs() + c.abs();
                    if j > 0 {
                        pd = pd * t + c * j as f64;
                        sd = sd * t.abs() + (c * j as f64).abs();
                    }
                }
                if !(pv.is_finite() && pd.is_finite() && sc.is_finite() && sd.is_finite()) {
                    continue;
                }
                encloses(&format!("p({t:e}) in eval({tau:?})"), v, pv, ulps(4.0 * sc))?;
                encloses(
                    &format!("p'({t:e}) in derivative({tau:?})"),
                    d,
                    pd,
                    ulps(4.0 * sd),
                )?;
            }
            Ok(Out::Accepted)
        },
    );

    // --- Krawczyk and the certified orbit -----------------------------------------------------
    m.fuzz(
        "krawczyk (hostile centres, radii, fields)",
        200,
        (
            h1(),
            mostly(4, -1.0f64..1.0),
            mostly(4, decades(-12.0, 0.0)),
            steps(),
        ),
        |(f, xh, radius, steps)| {
            if costly(steps) {
                return Ok(Out::Survived);
            }
            let k = match krawczyk(&f, [xh], radius, steps) {
                Ok(k) => k,
                Err(e) => return rejected(&e),
            };
            all_bounded("box_", k.box_)?;
            run_is_sound(&k.run, &k.box_)?;
            check(
                holds(k.box_[0], xh, 0.0) && k.box_[0].rad() >= radius * (1.0 - 1e-15),
                || format!("box {:?} is not {xh} ± {radius}", k.box_[0]),
            )?;
            if k.inside {
                all_bounded("image", k.image)?;
                check(k.image[0].subset(k.box_[0]), || {
                    format!(
                        "inside, but the image {:?} is not in the box {:?}",
                        k.image[0], k.box_[0]
                    )
                })?;
                // A unique fixed point of the time-T map is claimed in the image.
                if f.truthful()
                    && let Some((xs, scale)) = f.fixed_point()
                {
                    encloses(
                        "the fixed point in Krawczyk's image",
                        k.image[0],
                        xs,
                        ulps(scale),
                    )?;
                }
            }
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "certify (hostile scalar fields)",
        200,
        (
            h1(),
            mostly(6, -1.0f64..1.0),
            mostly(6, -1.0f64..1.0),
            steps(),
        ),
        |(f, guess, centre, steps)| {
            if costly(steps) {
                return Ok(Out::Survived);
            }
            let o = match certify(&f, [guess], [centre], steps) {
                Ok(o) => o,
                Err(e) => return rejected(&e),
            };
            orbit_is_sound(&o)?;
            if f.truthful() {
                if let Some((xs, scale)) = f.fixed_point() {
                    encloses("the closed-form orbit start", o.start[0], xs, ulps(scale))?;
                }
                if let K1::Linear(a, b) = f.kind {
                    let w = TAU / f.p;
                    let amp = b.abs() / (a * a + w * w).sqrt();
                    let s = amp + centre.abs();
                    encloses("sup|x_T − c|", o.size, s, ulps(4.0 * s))?;
                }
                if let Some(mu) = f.multiplier() {
                    encloses("the multiplier e^{aT}", o.monodromy[0][0], mu, ulps(mu))?;
                    check(o.multiplier_bound >= mu * (1.0 - 1e-12), || {
                        format!(
                            "multiplier_bound {} below e^(aT) = {mu}",
                            o.multiplier_bound
                        )
                    })?;
                }
                check(!(o.stable && f.unstable()), || {
                    format!("`stable` claimed for an unstable orbit: {:?}", f.kind)
                })?;
            } else {
                // Enclosures of the period and ω that no pair with ωT = 2π satisfies:
                // the "period" is no period of the forcing, no periodic orbit is proved.
                let wt = f.period() * f.omega();
                check(!wt.intersection(Interval::TAU).is_empty(), || {
                    format!(
                        "a periodic orbit proved for period {} and ω {} (ωT = {} ∌ 2π)",
                        show(f.period()),
                        show(f.omega()),
                        show(wt)
                    )
                })?;
            }
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "certify (two-dimensional spiral)",
        100,
        (
            spiral(),
            mostly(6, -1.0f64..1.0),
            mostly(6, -1.0f64..1.0),
            steps(),
        ),
        |(f, g0, g1, steps)| {
            if costly(steps) {
                return Ok(Out::Survived);
            }
            let o = match certify(&f, [g0, g1], [0.0, 0.0], steps) {
                Ok(o) => o,
                Err(e) => return rejected(&e),
            };
            orbit_is_sound(&o)?;
            if f.truthful() {
                let (zs, m, scale) = f.fixed_point();
                let sc = ulps(16.0 * scale);
                encloses("orbit start x", o.start[0], zs.0, sc)?;
                encloses("orbit start y", o.start[1], zs.1, sc)?;
                encloses("M[0][0]", o.monodromy[0][0], m.0, ulps(4.0 * m.abs()))?;
                check(!(o.stable && f.a >= 0.0), || {
                    format!("`stable` claimed with |μ| = e^(aT) = {}", m.abs())
                })?;
            }
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "certify (the catalogue's CertifiedFields)",
        120,
        (
            0u8..5,
            mostly(4, decades(-2.5, -0.5)),
            mostly(4, -2.0f64..2.0),
            2usize..40,
        ),
        |(which, t, a, steps)| match which {
            0 => {
                let f = match Ex41::new(a, t) {
                    Ok(f) => f,
                    Err(e) => return rejected(&e),
                };
                let o = match certify(&f, [f.limit_cycle(0.0)], [0.0], steps) {
                    Ok(o) => o,
                    Err(e) => return rejected(&e),
                };
                orbit_is_sound(&o)?;
                let x = f.limit_cycle(0.0);
                encloses("Ex41 x_T(0)", o.start[0], x, ulps(4.0 * a))?;
                encloses("Ex41 multiplier", o.monodromy[0][0], (-t).exp(), ulps(1.0))?;
                let w = TAU / t;
                let s = a.abs() / (1.0 + w * w).sqrt();
                encloses("Ex41 size", o.size, s, ulps(4.0 * s))?;
                Ok(Out::Accepted)
            }
            1 => {
                let f = match Ex421::new(t) {
                    Ok(f) => f,
                    Err(e) => return rejected(&e),
                };
                match certify(&f, [t], [0.0], steps) {
                    Ok(o) => {
                        orbit_is_sound(&o)?;
                        Ok(Out::Accepted)
                    }
                    Err(e) => rejected(&e),
                }
            }
            2 => {
                let f = match ex_4_3_1(t) {
                    Ok(f) => f,
                    Err(e) => return rejected(&e),
                };
                match certify(&f, [0.0], [0.0], steps) {
                    Ok(o) => {
                        orbit_is_sound(&o)?;
                        Ok(Out::Accepted)
                    }
                    Err(e) => rejected(&e),
                }
            }
            3 => {
                let f = match Ex432Exact::new(t) {
                    Ok(f) => f,
                    Err(e) => return rejected(&e),
                };
                match certify(&f, [a * 1e-3], [0.0], steps) {
                    Ok(o) => {
                        orbit_is_sound(&o)?;
                        // The orbit is x ≡ 0 exactly.
                        encloses("Ex432Exact orbit ≡ 0", o.start[0], 0.0, 0.0)?;
                        encloses("Ex432Exact size 0", o.size, 0.0, 0.0)?;
                        Ok(Out::Accepted)
                    }
                    Err(e) => rejected(&e),
                }
            }
            _ => {
                let f = match Ex441::new(a.abs().max(1e-3) * 0.1, t) {
                    Ok(f) => f,
                    Err(e) => return rejected(&e),
                };
                match certify(&f, [0.0, 0.0], [0.0, 0.0], steps) {
                    Ok(o) => {
                        orbit_is_sound(&o)?;
                        Ok(Out::Accepted)
                    }
                    Err(e) => rejected(&e),
                }
            }
        },
    );
    m.fuzz(
        "CertifiedOrbit::sup_distance",
        100,
        (mostly(4, -2.0f64..2.0), hostile_interval(), 0u8..4),
        |(c, konst, which)| {
            let (f, o) = orbit_fixture();
            let (a, b) = match f.kind {
                K1::Linear(a, b) => (a, b),
                _ => unreachable!(),
            };
            let w = TAU / f.p;
            let den = a * a + w * w;
            let (alpha, beta) = (-a * b / den, -b * w / den); // x_T = α sin + β cos
            let r = match which {
                0 => o.sup_distance(|_, x| x[0] - Dual::lift(point(c))),
                1 => o.sup_distance(|ph, x| x[0] - TimeDual::constant(c) * ph.s),
                2 => o.sup_distance(|_, _| Dual::lift(konst)),
                _ => o.sup_distance(|_, x| x[0] * Dual::lift(konst)),
            };
            if !c.is_finite() || which >= 2 {
                // Only that it returns (an unbounded or empty distance encloses nothing).
                return Ok(Out::Survived);
            }
            let want = match which {
                0 => (alpha * alpha + beta * beta).sqrt() + c.abs(),
                _ => ((alpha - c) * (alpha - c) + beta * beta).sqrt(),
            };
            all_bounded("sup_distance", [r])?;
            encloses("sup_t |d(t)|", r, want, ulps(8.0 * (want + c.abs())))?;
            Ok(Out::Accepted)
        },
    );

    // --- elementary::exp and Example 4.3.3's homogeneous contraction -----------------------
    m.fuzz("elementary::exp", 300, hostile_interval(), |x| {
        let e = exp(x);
        check(
            e.is_empty() == x.is_empty() && (e.is_empty() || e.inf() >= 0.0),
            || format!("exp({x:?}) = {e:?}: not a part of [0, ∞], empty exactly when x is"),
        )?;
        for t in samples(x) {
            if t.abs() > 700.0 {
                continue;
            }
            let v = t.exp();
            // libm's exp is within 1 ulp.
            encloses(
                &format!("exp({t:e}) in exp({x:?})"),
                e,
                v,
                2.0 * f64::EPSILON * v + 1e-320,
            )?;
        }
        Ok(Out::Accepted)
    });
    m.fuzz(
        "homogeneous::exponent_at",
        60,
        (
            mostly(3, -9.0f64..9.0),
            mostly(3, decades(-3.0, -1.3)),
            prop_oneof![3 => 1usize..4, 1 => hostile_usize()],
            mostly(3, decades(-3.0, -1.0)),
        ),
        |(k0, t, periods, frac)| {
            // Cost grows as m·T/step_fraction (bounded by MAX_RUN_STEPS): long valid runs
            // are counted survived unrun.
            if periods <= 64 && t <= 64.0 && (periods as f64) * t > 0.2 {
                return Ok(Out::Survived);
            }
            match exponent_at(k0, t, periods, frac) {
                Ok(e) => {
                    all_bounded("exponent", [e])?;
                    check(e.wid() < 1.0, || format!("exponent {e:?} wider than 1"))?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "homogeneous::prove_contraction",
        40,
        (
            mostly(4, decades(-3.0, -1.6)),
            prop_oneof![3 => Just(1usize), 1 => hostile_usize()],
            prop_oneof![3 => 0usize..80, 1 => hostile_usize()],
            mostly(3, 0.0f64..1.0),
            mostly(3, decades(-3.0, -1.5)),
        ),
        |(t, periods, budget, rel_gap, frac)| {
            // The initial cover alone is 63 arcs, each costing ∝ m·T: long valid runs are
            // counted survived unrun.
            if periods <= 64 && t <= 64.0 && (periods as f64) * t > 0.03 {
                return Ok(Out::Survived);
            }
            let o = SearchOptions {
                budget,
                rel_gap,
                step_fraction: frac,
            };
            match prove_contraction(t, periods, o) {
                Ok(c) => {
                    all_bounded("factor", [c.factor])?;
                    check(c.factor.inf() >= 0.0, || {
                        format!("factor {:?} below 0", c.factor)
                    })?;
                    // A bound at or above 1 is a weak proof, not a false one; but a
                    // contraction claimed must come with c's upper end below 1.
                    check(!c.contracts() || c.factor.sup() <= 1.0, || {
                        format!("contracts() with factor {:?}", c.factor)
                    })?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "homogeneous::{fold_rates, folds_as_assumed}",
        1,
        Just(()),
        |()| {
            let r = fold_rates().map_err(|e| Bad::Post(e.to_string()))?;
            check(folds_as_assumed(&r), || format!("{r:?}"))?;
            Ok(Out::Accepted)
        },
    );

    m.finish(CASES);
}

/// A run of `x' = −x + sin 2πt` (four steps) whose polynomials the eval target uses.
fn poly_fixture() -> &'static PeriodRun<1> {
    static R: OnceLock<PeriodRun<1>> = OnceLock::new();
    R.get_or_init(|| period_run(&linear(-1.0, 1.0, 1.0), [iv(-0.2, 0.1)], 4).expect("a run"))
}

/// The certified orbit of `x' = −0.7x + 1.3 sin(2πt/0.6)`.
fn orbit_fixture() -> &'static (H1, CertifiedOrbit<1>) {
    static O: OnceLock<(H1, CertifiedOrbit<1>)> = OnceLock::new();
    O.get_or_init(|| {
        let f = linear(-0.7, 1.3, 0.6);
        let o = certify(&f, [0.0], [0.0], 16).expect("the orbit");
        (f, o)
    })
}

// --- reproducers of the findings (docs/fuzz_findings.md) -----------------------------------

#[test]
fn finding_39_period_map_f64_returns_nan_and_infinity() {
    assert_reproducer_holds((), |()| {
        let nan_start = period_map_f64(&linear(-1.0, 1.0, 1.0), [f64::NAN], 4);
        let blowup = H1 {
            kind: K1::Blowup(2.0),
            ..linear(0.0, 0.0, 1.0)
        };
        let overflow = period_map_f64(&blowup, [1e300], 8);
        for r in [nan_start, overflow] {
            match r {
                Ok((x, v)) => all_finite("P(x0), DP(x0)", [x[0], v[0][0]])?,
                Err(e) => {
                    rejected(&e)?;
                }
            }
        }
        Ok(Out::Accepted)
    });
}

#[test]
fn finding_40_image_of_point_panics_on_a_run_with_fewer_points() {
    assert_reproducer_holds((), |()| {
        let f = linear(-1.0, 0.0, 0.1);
        let mut run = period_run(&f, [iv(-0.1, 0.1)], 2).map_err(|e| Bad::Post(e.to_string()))?;
        run.points.truncate(1);
        match image_of_point(&f, [0.0], 2, &run) {
            Ok(_) => Err(Bad::Post("an image from a run without its points".into())),
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_41_period_run_keeps_infinite_step_coefficients() {
    assert_reproducer_holds((), |()| {
        // ω = 1e300: the forcing's Taylor coefficients ω^j/j! overflow.
        let f = H1 {
            we: Encl::Huge,
            ..linear(0.0, 2.91421898616499, 0.05)
        };
        for variational in [false, true] {
            match period_run_with(&f, [iv(0.1, 0.1)], 1, variational) {
                Ok(run) => run_is_sound(&run, &[iv(0.1, 0.1)])?,
                Err(e) => {
                    rejected(&e)?;
                }
            }
        }
        Ok(Out::Accepted)
    });
}

#[test]
fn finding_42_step_polynomial_panics_on_a_missing_component() {
    assert_reproducer_holds((), |()| {
        let s = &poly_fixture().steps[0];
        let (v, d) = (s.eval(1, point(0.0)), s.derivative(1, iv(0.0, 0.1)));
        check(v == Interval::ENTIRE && d == Interval::ENTIRE, || {
            format!("component 1 of a scalar step: {} and {}", show(v), show(d))
        })?;
        Ok(Out::Accepted)
    });
}

#[test]
fn finding_43_certify_proves_an_orbit_for_a_forcing_of_another_period() {
    assert_reproducer_holds((), |()| {
        // ω = 1.000001·2π/T: sin ωt is not T-periodic, so the time-T map's fixed point
        // starts no periodic orbit; certify proved one (and its "size").
        let f = H1 {
            we: Encl::Off(1.000001),
            ..linear(0.6340957081492007, 2.316366234710951, 0.6542309683114033)
        };
        match certify(&f, [0.7103488118856269], [0.4597209602071319], 19) {
            Ok(o) => Err(Bad::Post(format!(
                "a periodic orbit proved in {} with ωT = {}",
                show(o.start[0]),
                show(f.period() * f.omega())
            ))),
            Err(e) => rejected(&e),
        }
    });
}
