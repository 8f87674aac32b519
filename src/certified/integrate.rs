//! Validated integration over one period: Moore's interval Taylor method, with
//! Lohner's QR method against the wrapping effect.
//!
//! Each step from `t_k` (an enclosure; phase `θ_k = ω t_k`) of length `h` (an
//! enclosure):
//! 1. **A priori enclosure** `Y` of the solution over `[t_k, t_k + h]`, by the interval
//!    Picard operator: `y_k + [0, h]·F([θ_k, θ_k + ωh], Y) ⊆ int Y` proves that every
//!    solution from `y_k` stays in `Y` over the step (Banach/Schauder on the Picard map).
//! 2. **Taylor coefficients** `c_0 … c_{P−1}` of the solution at `t_k` through `y_k`, by
//!    Picard iteration in truncated-series arithmetic (iteration m fixes coefficient m).
//! 3. **Remainder**: coefficient `P` of the solution at an unknown `ξ ∈ [t_k, t_k + h]`
//!    through an unknown point of `Y`: the same series computation started from `Y`
//!    with the forcing expanded at the step's whole phase interval. Then
//!    `y(t_k + τ) ∈ Σ_{j<P} c_j τʲ + c_P^Y τ^P` for every `τ ∈ [0, h]`.
//!
//! **Wrapping (Lohner 1987).** Evaluating the step's polynomial on a box `y_k` counts
//! the box's width once per term: a contracting component `z' = −z/ε` comes out of a
//! step of `h` a factor `1 + h/ε` wider instead of `1 − h/ε` narrower, so the direct
//! method loses `e^{2t/ε}` over a period. The set is therefore carried as
//! `{c + A r : r ∈ R}` (a point, a matrix, a box of coefficients) and advanced by the
//! mean-value theorem, `φ_h(c + A r) ∈ φ_h(c) + J (A r)` with `J ⊇ Dφ_h` over the
//! box hull: the point `c` goes through the step alone, and the width through `J`.
//! `A` is re-orthogonalized each step (QR of `mid(J A)`, columns ordered by the
//! widths they carry), and `A⁻¹` is enclosed rigorously, so rotation does not wrap
//! either. The hull used for the next step is intersected with the direct method's
//! enclosure (both contain the flow).
//!
//! The step over the hull carries the variational equation `V' = ∂f/∂x V` as duals
//! (from `V = I`), which gives `J`; the monodromy is the product of the `J`s.
//!
//! Piecewise fields ([`CertifiedField::breakpoints`]) are integrated piece by piece:
//! each piece of the period gets its own equal steps, ending exactly at the switching
//! time (enclosed from the period's enclosure), so no Taylor step sees a switch.

use super::field::{CertifiedField, Phase};
use super::ring::{Dual, Ring, point};
use super::series::Series;
use super::trig;
use crate::error::ProofError;
use inari::Interval;

/// The scalars a solution's Taylor series is built over: `f64` (the floating-point
/// Newton iteration of [`super::orbit`]) and [`Interval`] (the proofs). Division by
/// an integer and `sin`/`cos` of a phase are all the integrator needs beyond [`Ring`].
pub trait Scalar: Ring + Copy {
    /// `self / n` (outward rounded for intervals).
    fn div_n(self, n: f64) -> Self;
    /// `(sin θ, cos θ)` (enclosed for intervals).
    fn sin_cos(theta: Self) -> (Self, Self);
}

impl Scalar for f64 {
    fn div_n(self, n: f64) -> Self {
        self / n
    }
    fn sin_cos(theta: Self) -> (Self, Self) {
        // The midpoints of the enclosures, not the platform's libm: the Newton iterate
        // (and so the box radius a record prints) is then the same on every platform.
        let t = point(theta);
        (trig::sin(t).mid(), trig::cos(t).mid())
    }
}

impl Scalar for Interval {
    fn div_n(self, n: f64) -> Self {
        self / point(n)
    }
    fn sin_cos(theta: Self) -> (Self, Self) {
        (trig::sin(theta), trig::cos(theta))
    }
}

/// Series length: coefficients 0 … P − 1 exact, coefficient P the remainder.
pub const ORDER: usize = 16;
const P1: usize = ORDER + 1;
/// Order of the variational equation's series. `Dφ_h` enters Lohner's update only
/// multiplied by the set's width (and the monodromy through a product of 10⁻⁸-wide
/// factors), so order 10 suffices; its duals cost 3× a plain series, and a series
/// costs ~P³/6, so this takes the box step from 6 plain-series costs to about 3.6.
pub const VARIATIONAL_ORDER: usize = 10;
const Q1: usize = VARIATIONAL_ORDER + 1;

type S<R> = Series<R, P1>;

/// State and its variational matrix (row `i` of `V` is `∂x_i/∂x_0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Enclosure<const N: usize> {
    /// An enclosure of the state `x(t)`.
    pub x: [Interval; N],
    /// An enclosure of the variational matrix `V = ∂x(t)/∂x₀` (row `i`: `∂x_i/∂x₀`).
    pub v: [[Interval; N]; N],
}

fn identity<R: Ring, const N: usize>() -> [[R; N]; N] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| if i == j { R::constant(1.0) } else { R::zero() })
    })
}

/// One step's polynomial: `y(t_k + τ) ∈ Σ_{j≤P} coef[j] τʲ`, `τ ∈ [0, h]`.
#[derive(Debug, Clone, PartialEq)]
pub struct StepPolynomial<const N: usize> {
    /// Coefficients per state component (the last is the remainder's).
    pub coef: [[Interval; P1]; N],
    /// The step's length (an enclosure).
    pub h: Interval,
    /// The phase `ω t_k` at the step's start (an enclosure) and `ω`: the phase at
    /// `t_k + τ` is `theta + omega·τ`.
    pub theta: Interval,
    /// The forcing's angular frequency `ω` (rad/s, an enclosure).
    pub omega: Interval,
}

impl<const N: usize> StepPolynomial<N> {
    /// The enclosure of component `i` over `τ ∈ tau` (Horner; mean-value form when
    /// `tau` is not a point, which keeps it tight near a maximum). ENTIRE (nothing is
    /// known) for a component `i ≥ N` the state does not have.
    pub fn eval(&self, i: usize, tau: Interval) -> Interval {
        let Some(c) = self.coef.get(i) else {
            return Interval::ENTIRE;
        };
        let horner = |t: Interval| c.iter().rev().fold(point(0.0), |acc, cj| acc * t + *cj);
        if tau.wid() == 0.0 {
            return horner(tau);
        }
        let m = point(tau.mid());
        let dp = c
            .iter()
            .enumerate()
            .skip(1)
            .rev()
            .fold(point(0.0), |acc, (j, cj)| acc * tau + *cj * point(j as f64));
        let mv = horner(m) + dp * (tau - m);
        mv.intersection(horner(tau))
    }
}

impl<const N: usize> StepPolynomial<N> {
    /// The enclosure of component `i`'s derivative in τ over `tau` (Horner; ENTIRE for
    /// `i ≥ N`).
    pub fn derivative(&self, i: usize, tau: Interval) -> Interval {
        let Some(c) = self.coef.get(i) else {
            return Interval::ENTIRE;
        };
        c.iter()
            .enumerate()
            .skip(1)
            .rev()
            .fold(point(0.0), |acc, (j, cj)| acc * tau + *cj * point(j as f64))
    }
}

fn inflate(a: Interval, f: f64) -> Interval {
    let r = a.rad() * f + f64::MIN_POSITIVE + 1e-300_f64.max(a.mag() * 1e-15);
    a + Interval::try_from((-r, r)).unwrap_or(Interval::ENTIRE)
}

/// `F(y)` at phase `p`: the field on the state and `J·V` on the duals (`V' = 0` when
/// `variational` is off: the state alone costs `1/(N + 1)` as much).
fn field_on<R: Ring, F: CertifiedField<N>, const N: usize>(
    f: &F,
    x: &[R; N],
    v: &[[R; N]; N],
    p: &Phase<R>,
    variational: bool,
) -> ([R; N], [[R; N]; N]) {
    if !variational {
        return (
            f.eval(x, p),
            std::array::from_fn(|_| std::array::from_fn(|_| R::zero())),
        );
    }
    let xd: [Dual<R, N>; N] = std::array::from_fn(|i| Dual {
        v: x[i].clone(),
        d: v[i].clone(),
    });
    let pd = Phase {
        s: Dual::lift(p.s.clone()),
        c: Dual::lift(p.c.clone()),
        piece: p.piece,
    };
    let fx = f.eval(&xd, &pd);
    (
        std::array::from_fn(|i| fx[i].v.clone()),
        std::array::from_fn(|i| fx[i].d.clone()),
    )
}

/// The forcing's series in τ at phase `theta` (an enclosure, possibly wide):
/// `sin(θ + ωτ) = sin θ cos ωτ + cos θ sin ωτ`, and likewise for `cos`.
fn forcing_series<R: Scalar, const L: usize>(
    theta: R,
    omega: R,
    piece: usize,
) -> Phase<Series<R, L>> {
    let (st, ct) = R::sin_cos(theta);
    // a_j = ω^j / j!
    let mut a = [R::constant(1.0); L];
    for j in 1..L {
        a[j] = (a[j - 1] * omega).div_n(j as f64);
    }
    let mut s = [R::zero(); L];
    let mut c = [R::zero(); L];
    for j in 0..L {
        // d^j/dτ^j sin(θ + ωτ) at 0 = ω^j sin(θ + jπ/2).
        let (sj, cj) = match j % 4 {
            0 => (st, ct),
            1 => (ct, -st),
            2 => (-st, -ct),
            _ => (-ct, st),
        };
        s[j] = a[j] * sj;
        c[j] = a[j] * cj;
    }
    Phase {
        s: Series::full(s),
        c: Series::full(c),
        piece,
    }
}

/// The solution's series (length `L`) from the constant `(x0, v0)`, by `L` Picard
/// iterations.
#[allow(clippy::type_complexity)]
fn solution_series<R: Scalar, F: CertifiedField<N>, const N: usize, const L: usize>(
    f: &F,
    x0: &[R; N],
    v0: &[[R; N]; N],
    p: &Phase<Series<R, L>>,
    variational: bool,
) -> ([Series<R, L>; N], [[Series<R, L>; N]; N]) {
    let mut x: [Series<R, L>; N] = std::array::from_fn(|i| Series::constant_series(x0[i]));
    let mut v: [[Series<R, L>; N]; N] =
        std::array::from_fn(|i| std::array::from_fn(|j| Series::constant_series(v0[i][j])));
    // Pass m knows coefficients 0..=m of x; f(x) is then known to degree m, and its
    // integral to degree m + 1.
    for m in 0..L {
        for xi in x.iter_mut() {
            xi.n = m + 1;
        }
        for vi in v.iter_mut().flatten() {
            vi.n = m + 1;
        }
        let (fx, fv) = field_on(f, &x, &v, p, variational);
        let integrate = |g: &Series<R, L>, start: R| -> Series<R, L> {
            let mut out = [R::zero(); L];
            out[0] = start;
            for j in 0..g.n.min(L - 1) {
                out[j + 1] = g.c[j].div_n((j + 1) as f64);
            }
            Series::full(out)
        };
        x = std::array::from_fn(|i| integrate(&fx[i], x0[i]));
        if variational {
            v = std::array::from_fn(|i| std::array::from_fn(|j| integrate(&fv[i][j], v0[i][j])));
        }
    }
    (x, v)
}

fn bounded(a: Interval) -> bool {
    !a.is_empty() && a.inf().is_finite() && a.sup().is_finite()
}

/// One step of the schedule: its start (an enclosure), phase, length and piece.
#[derive(Debug, Clone, Copy)]
struct Slot {
    theta: Interval,
    h: Interval,
    piece: usize,
    /// `(θ, h)` as f64 for the floating-point flow.
    theta_f: f64,
    h_f: f64,
}

/// The steps of one period: every piece of a piecewise field gets
/// `max(1, round(steps · its share))` equal steps that end at its switching time.
fn schedule<F: CertifiedField<N>, const N: usize>(
    f: &F,
    steps: usize,
) -> Result<Vec<Slot>, ProofError> {
    if steps == 0 || steps > MAX_STEPS {
        return Err(ProofError::InvalidSteps {
            steps,
            max: MAX_STEPS,
        });
    }
    let (p, w) = (f.period(), f.omega());
    if !(bounded(p) && bounded(w) && p.inf() > 0.0 && w.inf() > 0.0) {
        return Err(ProofError::InvalidField {
            reason: "period and ω must be bounded positive enclosures",
        });
    }
    let b = f.breakpoints();
    let ordered = b.iter().all(|v| v.is_finite() && *v > 0.0 && *v < 1.0)
        && b.windows(2).all(|w| w[0] < w[1]);
    if !ordered || b.len() > 64 {
        return Err(ProofError::InvalidField {
            reason: "breakpoints must be at most 64 increasing fractions of the period in (0, 1)",
        });
    }
    let ends: Vec<f64> = std::iter::once(0.0)
        .chain(b.iter().copied())
        .chain(std::iter::once(1.0))
        .collect();
    let mut out = Vec::with_capacity(steps + b.len());
    for (piece, e) in ends.windows(2).enumerate() {
        let share = e[1] - e[0];
        let n = ((steps as f64 * share).round() as usize).max(1);
        let h = p * (point(e[1]) - point(e[0])) / point(n as f64);
        let h_f = p.mid() * share / n as f64;
        for j in 0..n {
            let t0 = p * point(e[0]) + h * point(j as f64);
            out.push(Slot {
                theta: w * t0,
                h,
                piece,
                theta_f: w.mid() * (p.mid() * e[0] + h_f * j as f64),
                h_f,
            });
        }
    }
    if out.len() > MAX_STEPS {
        return Err(ProofError::InvalidSteps {
            steps: out.len(),
            max: MAX_STEPS,
        });
    }
    Ok(out)
}

/// One validated step from the box `y`; returns the state's polynomial, the
/// variational polynomials' end value (`Dφ_h` over `y` when `y.v = I`) and the
/// enclosure at the step's end.
fn step<F: CertifiedField<N>, const N: usize>(
    f: &F,
    k: usize,
    y: &Enclosure<N>,
    slot: &Slot,
    variational: bool,
) -> Result<(StepPolynomial<N>, Enclosure<N>), ProofError> {
    let (theta, h) = (slot.theta, slot.h);
    let omega = f.omega();
    let span = Interval::try_from((0.0, h.sup())).unwrap_or(Interval::ENTIRE);
    let wide = theta + omega * span;
    let (sw, cw) = Interval::sin_cos(wide);
    let pw = Phase {
        s: sw,
        c: cw,
        piece: slot.piece,
    };
    // 1. A priori enclosure by the Picard operator.
    let picard = |yy: &Enclosure<N>| -> Enclosure<N> {
        let (fx, fv) = field_on(f, &yy.x, &yy.v, &pw, variational);
        Enclosure {
            x: std::array::from_fn(|i| y.x[i] + span * fx[i]),
            v: std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    if variational {
                        y.v[i][j] + span * fv[i][j]
                    } else {
                        y.v[i][j]
                    }
                })
            }),
        }
    };
    let mut guess = picard(y);
    let mut apriori = None;
    for _ in 0..30 {
        let g = Enclosure {
            x: guess.x.map(|a| inflate(a, 0.1)),
            v: guess.v.map(|r| r.map(|a| inflate(a, 0.1))),
        };
        let z = picard(&g);
        let inside = (0..N).all(|i| {
            bounded(z.x[i])
                && z.x[i].interior(g.x[i])
                && (!variational
                    || (0..N).all(|j| bounded(z.v[i][j]) && z.v[i][j].interior(g.v[i][j])))
        });
        if inside {
            apriori = Some(z);
            break;
        }
        // Rump's ε-inflation: the next guess is the image itself, inflated. (Growing
        // the hull of guess and image instead diverges on coupled components of
        // different scales: inflating a wide component by half its radius can push a
        // narrow one's image past its own inflation, every round.)
        guess = z;
    }
    let apriori = apriori.ok_or(ProofError::NoAprioriEnclosure { step: k })?;
    // 2. Point series (its first ORDER coefficients), 3. remainder coefficient; the
    // state at ORDER, its variational equation at VARIATIONAL_ORDER.
    let pp = forcing_series::<Interval, P1>(theta, omega, slot.piece);
    let (px, _) = solution_series(f, &y.x, &y.v, &pp, false);
    let pwide = forcing_series::<Interval, P1>(wide, omega, slot.piece);
    let (wx, _) = solution_series(f, &apriori.x, &apriori.v, &pwide, false);
    let join = |p: &S<Interval>, w: &S<Interval>| -> [Interval; P1] {
        let mut c = p.c;
        c[ORDER] = w.c[ORDER];
        c
    };
    let xpoly = StepPolynomial {
        coef: std::array::from_fn(|i| join(&px[i], &wx[i])),
        h,
        theta,
        omega,
    };
    let v_end: [[Interval; N]; N] = if variational {
        let qp = forcing_series::<Interval, Q1>(theta, omega, slot.piece);
        let (_, pv) = solution_series(f, &y.x, &y.v, &qp, true);
        let qw = forcing_series::<Interval, Q1>(wide, omega, slot.piece);
        let (_, wv) = solution_series(f, &apriori.x, &apriori.v, &qw, true);
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let mut c = pv[i][j].c;
                c[VARIATIONAL_ORDER] = wv[i][j].c[VARIATIONAL_ORDER];
                let at_h = c.iter().rev().fold(point(0.0), |acc, cj| acc * h + *cj);
                at_h.intersection(apriori.v[i][j])
            })
        })
    } else {
        y.v
    };
    let end = Enclosure {
        x: std::array::from_fn(|i| xpoly.eval(i, h).intersection(apriori.x[i])),
        v: v_end,
    };
    if !(end.x.iter().all(|a| bounded(*a)) && end.v.iter().flatten().all(|a| bounded(*a))) {
        return Err(ProofError::Unbounded { step: k });
    }
    Ok((xpoly, end))
}

/// The validated flow over one period: every step's polynomial and the enclosures at
/// the step points.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodRun<const N: usize> {
    /// The state's polynomial on each step (over the box hull of the set).
    pub steps: Vec<StepPolynomial<N>>,
    /// Enclosures at the step points `t_k` (the first is the start); `v` encloses the
    /// derivative of the flow from the start over the whole start box.
    pub points: Vec<Enclosure<N>>,
    /// Per step `k`: an enclosure of `Dφ_h` over the hull `points[k].x`.
    pub jacobians: Vec<[[Interval; N]; N]>,
}

impl<const N: usize> PeriodRun<N> {
    /// The enclosure at the end of the period: `P(x0)` and `DP(x0)`.
    pub fn end(&self) -> &Enclosure<N> {
        self.points.last().expect("at least the start")
    }
}

/// Most steps one period may take: the run stores every step's polynomial.
pub const MAX_STEPS: usize = 1 << 16;

/// The validated flow over one period from the box `x0` at phase 0, in about `steps`
/// steps (1 ≤ steps ≤ [`MAX_STEPS`]; a piecewise field's pieces round their shares).
pub fn period_run<F: CertifiedField<N>, const N: usize>(
    f: &F,
    x0: [Interval; N],
    steps: usize,
) -> Result<PeriodRun<N>, ProofError> {
    period_run_with(f, x0, steps, true)
}

/// The product of interval matrices.
pub(crate) fn mat_mul<const N: usize>(
    a: &[[Interval; N]; N],
    b: &[[Interval; N]; N],
) -> [[Interval; N]; N] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..N).fold(point(0.0), |s, k| s + a[i][k] * b[k][j]))
    })
}

/// The set `{c + A r : r ∈ R}` of Lohner's method.
struct Lohner<const N: usize> {
    c: [f64; N],
    a: [[f64; N]; N],
    r: [Interval; N],
}

impl<const N: usize> Lohner<N> {
    fn from_box(b: &[Interval; N]) -> Self {
        let c = b.map(|v| v.mid());
        Self {
            c,
            a: identity(),
            r: std::array::from_fn(|i| b[i] - point(c[i])),
        }
    }

    fn hull(&self) -> [Interval; N] {
        std::array::from_fn(|i| {
            (0..N).fold(point(self.c[i]), |s, k| s + point(self.a[i][k]) * self.r[k])
        })
    }

    /// `φ_h(c + A r) ⊆ z + J A r` re-expressed as `c' + A' r'`.
    fn advance(&self, j: &[[Interval; N]; N], z: &[Interval; N]) -> Option<Self> {
        let b: [[Interval; N]; N] = std::array::from_fn(|i| {
            std::array::from_fn(|k| {
                (0..N).fold(point(0.0), |s, l| s + j[i][l] * point(self.a[l][k]))
            })
        });
        let c = z.map(|v| v.mid());
        let a = orthonormal_basis(&b.map(|row| row.map(|v| v.mid())), &self.r);
        let ainv = interval_inverse(&a)?;
        let m = mat_mul(&ainv, &b);
        let r = std::array::from_fn(|i| {
            let mut acc = point(0.0);
            for k in 0..N {
                acc += m[i][k] * self.r[k] + ainv[i][k] * (z[k] - point(c[k]));
            }
            acc
        });
        Some(Self { c, a, r })
    }
}

/// One Lohner step of `set`: the centre's own validated step (no variational
/// equation), then the width through `jac ⊇ Dφ_h` over the set's hull.
fn advance_point<F: CertifiedField<N>, const N: usize>(
    f: &F,
    k: usize,
    slot: &Slot,
    set: &Lohner<N>,
    jac: &[[Interval; N]; N],
) -> Result<Lohner<N>, ProofError> {
    let centre = Enclosure {
        x: set.c.map(point),
        v: identity(),
    };
    let (_, at_c) = step(f, k, &centre, slot, false)?;
    set.advance(jac, &at_c.x)
        .ok_or(ProofError::Unbounded { step: k })
}

/// Lohner's basis: Gram–Schmidt on the columns of `m`, taken in the order of the
/// widths they carry (`‖m_k‖·rad r_k`, largest first), so the widest direction is kept
/// exactly. A degenerate column is replaced by the unit vector that completes the basis.
fn orthonormal_basis<const N: usize>(m: &[[f64; N]; N], r: &[Interval; N]) -> [[f64; N]; N] {
    if N == 1 {
        return identity();
    }
    let col = |k: usize| -> [f64; N] { std::array::from_fn(|i| m[i][k]) };
    let norm = |v: &[f64; N]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut order: Vec<usize> = (0..N).collect();
    order.sort_by(|&p, &q| {
        let wp = norm(&col(p)) * r[p].rad();
        let wq = norm(&col(q)) * r[q].rad();
        wq.total_cmp(&wp)
    });
    let mut basis: Vec<[f64; N]> = Vec::with_capacity(N);
    let mut candidates: Vec<[f64; N]> = order.iter().map(|&k| col(k)).collect();
    candidates.extend((0..N).map(|e| std::array::from_fn(|i| if i == e { 1.0 } else { 0.0 })));
    for v in candidates {
        if basis.len() == N {
            break;
        }
        let scale = norm(&v);
        let mut w = v;
        for _ in 0..2 {
            for q in &basis {
                let d: f64 = (0..N).map(|i| w[i] * q[i]).sum();
                for i in 0..N {
                    w[i] -= d * q[i];
                }
            }
        }
        let n = norm(&w);
        if n.is_finite() && n > 1e-8 * scale && n > 0.0 {
            basis.push(w.map(|x| x / n));
        }
    }
    if basis.len() < N {
        return identity();
    }
    std::array::from_fn(|i| std::array::from_fn(|k| basis[k][i]))
}

/// Gauss–Jordan with partial pivoting (largest `mag`), in any ring with division:
/// `None` when a pivot is `singular` or an entry of the inverse is not `usable`. One
/// routine serves the interval enclosure of `A⁻¹` ([`interval_inverse`]) and the f64
/// approximate inverse of Krawczyk's operator (`orbit`).
pub(crate) fn gauss_jordan_inverse<R, const N: usize>(
    a: [[R; N]; N],
    mag: impl Fn(&R) -> f64,
    singular: impl Fn(&R) -> bool,
    usable: impl Fn(&R) -> bool,
) -> Option<[[R; N]; N]>
where
    R: Ring + Copy + std::ops::Div<Output = R>,
{
    let mut m = a;
    let mut inv: [[R; N]; N] = identity();
    for col in 0..N {
        let p = (col..N).max_by(|&i, &j| mag(&m[i][col]).total_cmp(&mag(&m[j][col])))?;
        if singular(&m[p][col]) {
            return None;
        }
        m.swap(col, p);
        inv.swap(col, p);
        let d = m[col][col];
        for j in 0..N {
            m[col][j] = m[col][j] / d;
            inv[col][j] = inv[col][j] / d;
        }
        for i in 0..N {
            if i != col {
                let f = m[i][col];
                for j in 0..N {
                    m[i][j] = m[i][j] - f * m[col][j];
                    inv[i][j] = inv[i][j] - f * inv[col][j];
                }
            }
        }
    }
    inv.iter().flatten().all(usable).then_some(inv)
}

/// An enclosure of `a⁻¹` (interval Gauss–Jordan, pivots by magnitude); `None` when a
/// pivot contains 0.
fn interval_inverse<const N: usize>(a: &[[f64; N]; N]) -> Option<[[Interval; N]; N]> {
    gauss_jordan_inverse(
        a.map(|r| r.map(point)),
        |v| v.mag(),
        |v| v.contains(0.0) || !bounded(*v),
        |v| bounded(*v),
    )
}

/// [`period_run`], with the monodromy only when `variational` (else the ends' `v`
/// stay the identity and mean nothing; each step still encloses `Dφ_h` on its box for
/// Lohner's update).
pub fn period_run_with<F: CertifiedField<N>, const N: usize>(
    f: &F,
    x0: [Interval; N],
    steps: usize,
    variational: bool,
) -> Result<PeriodRun<N>, ProofError> {
    let slots = schedule(f, steps)?;
    if !x0.iter().all(|a| bounded(*a)) {
        return Err(ProofError::Unbounded { step: 0 });
    }
    let id: [[Interval; N]; N] = identity();
    let mut set = Lohner::from_box(&x0);
    let mut hull = x0;
    let mut v = id;
    let mut out = PeriodRun {
        steps: Vec::with_capacity(slots.len()),
        points: vec![Enclosure { x: x0, v }],
        jacobians: Vec::with_capacity(slots.len()),
    };
    for (k, slot) in slots.iter().enumerate() {
        let (poly, over_box) = step(f, k, &Enclosure { x: hull, v: id }, slot, true)?;
        // The run keeps the polynomial (the orbit's size is enclosed from it): a
        // coefficient that overflowed (ω^j/j! for a huge ω) encloses nothing useful.
        if !poly.coef.iter().flatten().all(|a| bounded(*a)) {
            return Err(ProofError::Unbounded { step: k });
        }
        let jac = over_box.v;
        set = advance_point(f, k, slot, &set, &jac)?;
        let lohner = set.hull();
        hull = std::array::from_fn(|i| lohner[i].intersection(over_box.x[i]));
        if !hull.iter().all(|a| bounded(*a)) {
            return Err(ProofError::Unbounded { step: k });
        }
        if variational {
            v = mat_mul(&jac, &v);
        }
        out.steps.push(poly);
        out.points.push(Enclosure { x: hull, v });
        out.jacobians.push(jac);
    }
    Ok(out)
}

/// An enclosure of `P(x)` for a point `x` by the direct method (each step from the
/// last step's end box, no Lohner set): a third of [`image_of_point`]'s cost plus no
/// box run, and as tight wherever the flow does not contract strongly (the direct
/// method widens a width `w` by `1 + h|∂f/∂x|` per step instead of `|1 + h ∂f/∂x|`).
pub fn image_of_point_direct<F: CertifiedField<N>, const N: usize>(
    f: &F,
    x: [f64; N],
    steps: usize,
) -> Result<[Interval; N], ProofError> {
    let slots = schedule(f, steps)?;
    if !x.iter().all(|v| v.is_finite()) {
        return Err(ProofError::Unbounded { step: 0 });
    }
    let mut y = Enclosure {
        x: x.map(point),
        v: identity(),
    };
    for (k, slot) in slots.iter().enumerate() {
        y = step(f, k, &y, slot, false)?.1;
    }
    Ok(y.x)
}

/// An enclosure of `P(x)` for a point `x` inside the start box of `over`, by Lohner's
/// method with the step Jacobians `over` already enclosed: the point's set stays
/// inside `over`'s hulls (checked at every step), over which those Jacobians hold, so
/// only the point's own Taylor steps are computed (a third of a run's cost for N = 1).
pub fn image_of_point<F: CertifiedField<N>, const N: usize>(
    f: &F,
    x: [f64; N],
    steps: usize,
    over: &PeriodRun<N>,
) -> Result<[Interval; N], ProofError> {
    let slots = schedule(f, steps)?;
    // `over` must be a run of this schedule (its step lengths and phases; a run built
    // by hand may hold fewer points or steps than Jacobians). Its Jacobians themselves
    // are trusted: `over` must be `period_run(f, …, steps)` of this same field.
    let same_schedule = slots.len() == over.jacobians.len()
        && over.points.len() == slots.len() + 1
        && over.steps.len() == slots.len()
        && slots
            .iter()
            .zip(&over.steps)
            .all(|(s, p)| s.h == p.h && s.theta == p.theta && p.omega == f.omega());
    if !same_schedule || !x.iter().all(|v| v.is_finite()) {
        return Err(ProofError::InvalidField {
            reason: "the point run must use the box run's schedule, from a finite point",
        });
    }
    let mut set = Lohner::from_box(&x.map(point));
    for (k, slot) in slots.iter().enumerate() {
        let hull = set.hull();
        if !(0..N).all(|i| hull[i].subset(over.points[k].x[i])) {
            let radius = hull.iter().map(|a| a.rad()).fold(0.0, f64::max);
            return Err(ProofError::OutsideBox { step: k, radius });
        }
        set = advance_point(f, k, slot, &set, &over.jacobians[k])?;
    }
    let end = set.hull();
    if !end.iter().all(|a| bounded(*a)) {
        return Err(ProofError::Unbounded { step: slots.len() });
    }
    Ok(end)
}

/// The floating-point period map and its Jacobian by the same Taylor series (no
/// enclosure): the Newton iteration that finds the orbit the proof then certifies.
/// `x0` finite; a map that overflows (or meets a NaN) is `Unbounded` at that step.
pub fn period_map_f64<F: CertifiedField<N>, const N: usize>(
    f: &F,
    x0: [f64; N],
    steps: usize,
) -> Result<([f64; N], [[f64; N]; N]), ProofError> {
    let slots = schedule(f, steps)?;
    if !x0.iter().all(|v| v.is_finite()) {
        return Err(ProofError::Unbounded { step: 0 });
    }
    let omega = f.omega().mid();
    let (mut x, mut v): ([f64; N], [[f64; N]; N]) = (x0, identity());
    for (k, slot) in slots.iter().enumerate() {
        let p = forcing_series::<f64, P1>(slot.theta_f, omega, slot.piece);
        let (sx, sv) = solution_series(f, &x, &v, &p, true);
        let horner = |s: &S<f64>| s.c.iter().rev().fold(0.0, |acc, c| acc * slot.h_f + c);
        x = sx.each_ref().map(horner);
        v = sv.each_ref().map(|row| row.each_ref().map(horner));
        if !x.iter().chain(v.iter().flatten()).all(|a| a.is_finite()) {
            return Err(ProofError::Unbounded { step: k });
        }
    }
    Ok((x, v))
}
