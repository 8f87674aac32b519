//! Computer-assisted proofs about the periodic orbit of a [`CertifiedField`]:
//! existence and uniqueness in an explicit box (Krawczyk), the orbit's size (its
//! sup distance from a given point over the period, enclosed), and stability (its
//! Floquet multipliers in the unit disk).

use super::field::{CertifiedField, Phase};
use super::integrate::{
    PeriodRun, gauss_jordan_inverse, image_of_point, image_of_point_direct, mat_mul,
    period_map_f64, period_run,
};
use super::ring::{Dual, point};
use crate::error::ProofError;
use inari::Interval;

/// What was proved, with its numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedOrbit<const N: usize> {
    /// The Krawczyk box: a unique periodic orbit starts in it (at phase 0).
    pub box_: [Interval; N],
    /// The Krawczyk image, inside the box (a tighter enclosure of the start).
    pub start: [Interval; N],
    /// Enclosure of `sup_t ‖x_T(t) − x*‖∞` over the period.
    pub size: Interval,
    /// Per component `i`: an enclosure of `sup_t |x_{T,i}(t) − x*_i|` (for `N = 1`,
    /// the same as `size`).
    pub component_size: [Interval; N],
    /// Enclosure of the monodromy matrix at the orbit (row-major).
    pub monodromy: [[Interval; N]; N],
    /// An upper bound on `max |μ|`: `‖M^power‖∞^{1/power}` (rounded up).
    pub multiplier_bound: f64,
    /// Proved: `‖M^power‖∞ < 1` for the interval monodromy, so every multiplier is
    /// inside the unit disk and the orbit is exponentially stable.
    pub stable: bool,
    /// The power of the monodromy whose norm gave the bound.
    pub power: u32,
    /// Steps per period.
    pub steps: usize,
    /// The validated flow over the period from the whole box (its step polynomials
    /// enclose every orbit point, for [`CertifiedOrbit::sup_distance`]).
    pub run: PeriodRun<N>,
}

/// A first-order dual in time: `(value, d/dτ)` over an interval of τ.
pub type TimeDual = Dual<Interval, 1>;

impl<const N: usize> CertifiedOrbit<N> {
    /// An enclosure of `sup_t |d(t)|` over the period, where `d` is a signed distance
    /// written in the [`super::ring::Ring`] of time duals, from the phase's `sin ωt`, `cos ωt` and
    /// the state (e.g. `x_i − c_i`, or the distance from a time-dependent reference):
    /// the closure gets each argument with its τ-derivative, which gives the
    /// mean-value form that keeps the enclosure tight at a maximum.
    pub fn sup_distance(
        &self,
        d: impl Fn(&Phase<TimeDual>, &[TimeDual; N]) -> TimeDual,
    ) -> Interval {
        size_enclosure(&self.run, true, d)
    }
}

/// Inverse of a small real matrix (any approximate inverse serves Krawczyk's
/// operator; its quality only sets the margin).
fn inverse<const N: usize>(a: [[f64; N]; N]) -> Option<[[f64; N]; N]> {
    gauss_jordan_inverse(
        a,
        |v| v.abs(),
        |v| v.is_nan() || *v == 0.0,
        |v| v.is_finite(),
    )
}

/// Upper bound of the induced ∞-norm of an interval matrix.
fn norm_inf<const N: usize>(m: &[[Interval; N]; N]) -> f64 {
    // Rounding of the sum: mag values are summed upward by an interval sum.
    m.iter()
        .map(|r| r.iter().fold(point(0.0), |s, a| s + point(a.mag())).sup())
        .fold(0.0, f64::max)
}

/// Krawczyk's test on the box `x̂ ± radius` (every component): `inside` when
/// `K(B) = x̂ − C g(x̂) + (I − C g'(B))(B − x̂) ⊂ int B` for `g(x) = P(x) − x`, which
/// proves a unique fixed point of the period map in `B` (and in `K(B)`).
pub struct Krawczyk<const N: usize> {
    /// `K(B) ⊂ int B`: a unique fixed point of the period map in `B` is proved.
    pub inside: bool,
    /// `‖I − C g'(B)‖∞ < 1`: the operator contracts on the box (else no larger box
    /// will do).
    pub contracts: bool,
    /// The box `B = x̂ ± radius` tested.
    pub box_: [Interval; N],
    /// Its image `K(B)` under Krawczyk's operator.
    pub image: [Interval; N],
    /// The validated run from the whole box (its monodromy encloses `DP(B)`).
    pub run: PeriodRun<N>,
}

/// Runs Krawczyk's test (see [`Krawczyk`]) with `steps` steps per period: the
/// validated run from the box, then `g(x̂)` from the point `x̂` with that run's step
/// Jacobians ([`image_of_point`]).
pub fn krawczyk<F: CertifiedField<N>, const N: usize>(
    f: &F,
    xh: [f64; N],
    radius: f64,
    steps: usize,
) -> Result<Krawczyk<N>, ProofError> {
    krawczyk_with(f, xh, radius, steps, None)
}

/// [`krawczyk`], trying first a `g(x̂)` already enclosed (by the direct method), and
/// Lohner's point image only if that one does not give the inclusion.
fn krawczyk_with<F: CertifiedField<N>, const N: usize>(
    f: &F,
    xh: [f64; N],
    radius: f64,
    steps: usize,
    first: Option<&[Interval; N]>,
) -> Result<Krawczyk<N>, ProofError> {
    if !(xh.iter().all(|v| v.is_finite()) && radius.is_finite() && radius > 0.0) {
        return Err(ProofError::InvalidField {
            reason: "the box's centre and radius must be finite, the radius > 0",
        });
    }
    let r = Interval::try_from((-radius, radius)).unwrap_or(Interval::ENTIRE);
    let b: [Interval; N] = std::array::from_fn(|i| point(xh[i]) + r);
    let run: PeriodRun<N> = period_run(f, b, steps)?;
    let run = match first {
        Some(gx) => {
            let k = krawczyk_with_run(xh, gx, b, run)?;
            if k.inside {
                return Ok(k);
            }
            k.run
        }
        None => run,
    };
    let px = image_of_point(f, xh, steps, &run)?;
    let gx: [Interval; N] = std::array::from_fn(|i| px[i] - point(xh[i]));
    krawczyk_with_run(xh, &gx, b, run)
}

/// Krawczyk's test with the box run and `g(x̂)` already enclosed.
fn krawczyk_with_run<const N: usize>(
    xh: [f64; N],
    gx: &[Interval; N],
    b: [Interval; N],
    run: PeriodRun<N>,
) -> Result<Krawczyk<N>, ProofError> {
    let dp = run.end().v;
    let jm: [[f64; N]; N] = std::array::from_fn(|i| {
        std::array::from_fn(|k| dp[i][k].mid() - if i == k { 1.0 } else { 0.0 })
    });
    let c = inverse(jm).ok_or(ProofError::Singular)?;
    let ci = c.map(|row| row.map(point));
    let slope: [[Interval; N]; N] = std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let mut m = if i == k { point(1.0) } else { point(0.0) };
            for l in 0..N {
                let jl = dp[l][k] - if l == k { point(1.0) } else { point(0.0) };
                m -= ci[i][l] * jl;
            }
            m
        })
    });
    let contracts = norm_inf(&slope) < 1.0;
    let image: [Interval; N] = std::array::from_fn(|i| {
        let mut acc = point(xh[i]);
        for k in 0..N {
            acc -= ci[i][k] * gx[k];
        }
        for k in 0..N {
            acc += slope[i][k] * (b[k] - point(xh[k]));
        }
        acc
    });
    // An empty interval is "interior" to anything in IEEE 1788: excluded explicitly.
    let inside = (0..N).all(|i| !image[i].is_empty() && image[i].interior(b[i]));
    Ok(Krawczyk {
        inside,
        contracts,
        box_: b,
        image,
        run,
    })
}

/// Newton steps at most (on the floating-point period map).
const MAX_NEWTON: usize = 8;

/// Box radii tried (each 8× the last) before Krawczyk's test is given up.
const RADII: usize = 6;

/// Proves a unique periodic orbit near `guess` (Newton's iteration on the
/// floating-point period map refines it), encloses its size about `center` and bounds
/// its multipliers; `steps` steps per period. The box radius starts at 8 × the
/// larger of the last Newton correction and `‖C‖·wid g(x̂) + |C mid g(x̂)|` (what the
/// interval residual leaves of x̂'s error), and grows by 8, up to `RADII` boxes.
/// The field's `period() · omega()` must enclose 2π (`InvalidField` otherwise).
pub fn certify<F: CertifiedField<N>, const N: usize>(
    f: &F,
    guess: [f64; N],
    center: [f64; N],
    steps: usize,
) -> Result<CertifiedOrbit<N>, ProofError> {
    if !(guess.iter().chain(center.iter()).all(|v| v.is_finite())) {
        return Err(ProofError::InvalidField {
            reason: "the guess and the centre must be finite",
        });
    }
    // A fixed point of the time-T map is a periodic orbit only when the forcing has
    // period T: enclosures of T and ω that no pair with ωT = 2π lies in prove nothing.
    if (f.period() * f.omega())
        .intersection(Interval::TAU)
        .is_empty()
    {
        return Err(ProofError::InvalidField {
            reason: "period·ω must enclose 2π (ω = 2π/period): else the time-T map's fixed point is no periodic orbit",
        });
    }
    // Newton's iteration on the floating-point period map (the same Taylor series
    // without enclosures: cheap), until the correction stops shrinking; the box must
    // then cover x̂'s remaining error, which the last correction and the interval
    // residual's own correction bound.
    let mut xh = guess;
    let mut last = f64::INFINITY;
    let mut c = None;
    for _ in 0..MAX_NEWTON {
        let (px, dp) = period_map_f64(f, xh, steps)?;
        let j: [[f64; N]; N] = std::array::from_fn(|i| {
            std::array::from_fn(|k| dp[i][k] - if i == k { 1.0 } else { 0.0 })
        });
        let ci = inverse(j).ok_or(ProofError::Singular)?;
        let next: [f64; N] = std::array::from_fn(|i| {
            xh[i] - (0..N).map(|k| ci[i][k] * (px[k] - xh[k])).sum::<f64>()
        });
        if !next.iter().all(|v| v.is_finite()) {
            return Err(ProofError::Singular);
        }
        let change = (0..N).map(|i| (next[i] - xh[i]).abs()).fold(0.0, f64::max);
        c = Some(ci);
        let stalled = change >= 0.5 * last;
        last = change;
        if !stalled {
            xh = next;
        }
        if stalled || change <= 1e-15 * xh.iter().fold(1e-10f64, |m, v| m.max(v.abs())) {
            break;
        }
    }
    let c = c.ok_or(ProofError::Singular)?;
    let scale = xh.iter().fold(1e-10f64, |m, v| m.max(v.abs()));
    let cnorm = c
        .iter()
        .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    // The box must cover x̂'s remaining error: the last Newton correction, and what the
    // interval residual leaves, ‖C‖·wid g(x̂) + |C mid g(x̂)|, estimated from the
    // direct method's g(x̂) (cheap; ignored where it is far wider than round-off, as
    // on a stiff field). A box that fails is followed by one of 4 × the Krawczyk
    // image's radius (what the residual turned out to need), at least 8 × larger.
    let direct = image_of_point_direct(f, xh, steps)
        .ok()
        .map(|p| -> [Interval; N] { std::array::from_fn(|i| p[i] - point(xh[i])) });
    let need = |g: &[Interval; N]| -> f64 {
        let width = (0..N).map(|i| g[i].wid()).fold(0.0, f64::max);
        let corr = (0..N)
            .map(|i| (0..N).map(|k| c[i][k] * g[k].mid()).sum::<f64>().abs())
            .fold(0.0, f64::max);
        2.0 * (cnorm * width + corr)
    };
    let direct = direct.filter(|g| need(g) <= 1e-11 * scale.max(1.0));
    let mut radius = (8.0 * last)
        .max(1e-13 * scale)
        .max(4096.0 * f64::EPSILON * scale * cnorm)
        .max(direct.as_ref().map_or(0.0, need));
    for _ in 0..RADII {
        let k = match krawczyk_with(f, xh, radius, steps, direct.as_ref()) {
            Err(ProofError::OutsideBox { radius: r, .. }) => {
                radius = (8.0 * radius).max(4.0 * r);
                continue;
            }
            other => other?,
        };
        if k.inside {
            let dp = k.run.end().v;
            let component_size: [Interval; N] = std::array::from_fn(|i| {
                size_enclosure(&k.run, false, |_, x| x[i] - Dual::lift(point(center[i])))
            });
            // sup_t max_i = max_i sup_t.
            let size = component_size.iter().fold(point(0.0), |m, c| m.max(*c));
            // ρ(M)^m = ρ(M^m) ≤ ‖M^m‖∞: squaring until that is below 1 (or m = 64). The
            // verdict uses ‖M^m‖∞ < 1 itself (no root is taken in it).
            let mut p = dp;
            let mut norm = norm_inf(&p);
            let mut power = 1u32;
            while norm >= 1.0 && power < 64 {
                p = mat_mul(&p, &p);
                power *= 2;
                norm = norm_inf(&p);
            }
            // The m-th root, rounded up by a margin far above powf's ulp error.
            let bound = norm.powf(1.0 / power as f64) * (1.0 + 1e-14);
            // Unbounded coefficients (an overflowing field or forcing) prove nothing.
            if !(size.sup().is_finite() && bound.is_finite() && size.inf().is_finite()) {
                return Err(ProofError::Unbounded { step: steps });
            }
            return Ok(CertifiedOrbit {
                box_: k.box_,
                start: k.image,
                size,
                component_size,
                monodromy: dp,
                multiplier_bound: bound,
                stable: norm < 1.0,
                power,
                steps: k.run.steps.len(),
                run: k.run,
            });
        }
        // A larger box cannot help when the operator does not contract on this one.
        if !k.contracts {
            break;
        }
        let image = (0..N).map(|i| k.image[i].rad()).fold(0.0, f64::max);
        radius = (8.0 * radius).max(4.0 * image);
    }
    Err(ProofError::NoInclusion { radius })
}

/// `sup_t |d(t)|` over the period, enclosed: the lower end from values at points
/// (attained), the upper end by best-first subdivision of each step's τ range, with
/// the mean-value form `d(m) + d'(τ)(τ − m)` on each piece, until it is within 1e-7
/// of the lower end (10× inside the 1e-6 the records require), or 4000 subdivisions.
///
/// `with_phase`: the distance uses the phase (else `sin`/`cos` are not enclosed and
/// the closure sees zeros: a distance of the state alone costs a fifth as much).
fn size_enclosure<const N: usize>(
    run: &PeriodRun<N>,
    with_phase: bool,
    dist: impl Fn(&Phase<TimeDual>, &[TimeDual; N]) -> TimeDual,
) -> Interval {
    // d over τ ∈ tau of step k: (naive ∩ mean-value) enclosure.
    let eval = |k: usize, tau: Interval| -> Interval {
        let st = &run.steps[k];
        let at = |t: Interval, with_slope: bool| -> TimeDual {
            let theta = st.theta + st.omega * t;
            let (s, c) = if with_phase {
                (super::trig::sin(theta), super::trig::cos(theta))
            } else {
                (point(0.0), point(0.0))
            };
            let w = if with_slope { st.omega } else { point(0.0) };
            let phase = Phase {
                s: Dual { v: s, d: [w * c] },
                c: Dual {
                    v: c,
                    d: [-(w * s)],
                },
                piece: 0,
            };
            let x: [TimeDual; N] = std::array::from_fn(|i| Dual {
                v: st.eval(i, t),
                d: [if with_slope {
                    st.derivative(i, t)
                } else {
                    point(0.0)
                }],
            });
            dist(&phase, &x)
        };
        let whole = at(tau, true);
        if tau.wid() == 0.0 {
            return whole.v.abs();
        }
        let m = point(tau.mid());
        let mv = at(m, false).v + whole.d[0] * (tau - m);
        mv.intersection(whole.v).abs()
    };
    let mut lower = (0..run.steps.len())
        .map(|k| eval(k, point(0.0)).inf())
        .fold(0.0, f64::max);
    // Best-first on the pieces' upper ends: (upper end, step, τ range).
    struct Piece(f64, usize, f64, f64);
    impl PartialEq for Piece {
        fn eq(&self, o: &Self) -> bool {
            self.0 == o.0
        }
    }
    impl Eq for Piece {}
    impl PartialOrd for Piece {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Piece {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            self.0.total_cmp(&o.0)
        }
    }
    let piece = |k: usize, a: f64, b: f64| -> Piece {
        let tau = Interval::try_from((a, b)).unwrap_or(Interval::ENTIRE);
        Piece(eval(k, tau).sup(), k, a, b)
    };
    let mut heap = std::collections::BinaryHeap::new();
    for (k, s) in run.steps.iter().enumerate() {
        heap.push(piece(k, 0.0, s.h.sup()));
    }
    for _ in 0..4_000 {
        let Some(top) = heap.peek() else { break };
        let (ub, k, a, b) = (top.0, top.1, top.2, top.3);
        if ub <= lower * (1.0 + 1e-7) || b - a <= 1e-14 * b.abs().max(1e-300) {
            break;
        }
        heap.pop();
        let m = 0.5 * (a + b);
        // An attained value only where τ is surely inside the step (the polynomial
        // runs to h.sup(), past a switch of a piecewise field by a rounding).
        if m <= run.steps[k].h.inf() {
            lower = lower.max(eval(k, point(m)).inf());
        }
        heap.push(piece(k, a, m));
        heap.push(piece(k, m, b));
    }
    let upper = heap.peek().map_or(lower, |p| p.0.max(lower));
    Interval::try_from((lower, upper)).unwrap_or(Interval::ENTIRE)
}
