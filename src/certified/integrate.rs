//! Validated integration over one period: Moore's interval Taylor method.
//!
//! Each step from `t_k` (an enclosure; phase `θ_k = ω t_k`) of length `h` (an
//! enclosure of `period / K`):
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
//! The state carries its variational equation `V' = ∂f/∂x V` as duals, so one run
//! encloses the period map and its Jacobian. This is the direct method (no Lohner
//! QR): intervals do not contract with the flow, so a box of width `w` grows like
//! `w·e^{L t}`; over the short periods of averaging that is a factor near 1.

use super::field::CertifiedField;
use super::ring::{Dual, Ring, point};
use super::series::Series;
use super::trig;
use crate::error::ProofError;
use inari::Interval;

/// Series length: coefficients 0 … P − 1 exact, coefficient P the remainder.
pub const ORDER: usize = 16;
const P1: usize = ORDER + 1;

type S = Series<Interval, P1>;

/// State and its variational matrix (row `i` of `V` is `∂x_i/∂x_0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Enclosure<const N: usize> {
    pub x: [Interval; N],
    pub v: [[Interval; N]; N],
}

/// One step's polynomial: `y(t_k + τ) ∈ Σ_{j≤P} coef[j] τʲ`, `τ ∈ [0, h]`.
#[derive(Debug, Clone, PartialEq)]
pub struct StepPolynomial<const N: usize> {
    /// Coefficients per state component (the last is the remainder's).
    pub coef: [[Interval; P1]; N],
    /// The step's length (an enclosure).
    pub h: Interval,
}

impl<const N: usize> StepPolynomial<N> {
    /// The enclosure of component `i` over `τ ∈ tau` (Horner; mean-value form when
    /// `tau` is not a point, which keeps it tight near a maximum).
    pub fn eval(&self, i: usize, tau: Interval) -> Interval {
        let c = &self.coef[i];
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

fn inflate(a: Interval, f: f64) -> Interval {
    let r = a.rad() * f + f64::MIN_POSITIVE + 1e-300_f64.max(a.mag() * 1e-15);
    a + Interval::try_from((-r, r)).unwrap_or(Interval::ENTIRE)
}

/// `F(y)` with the forcing `(s, c)`: the field on the state and `J·V` on the duals
/// (`V' = 0` when `variational` is off: the state alone costs a third as much).
fn field_on<R: Ring, F: CertifiedField<N>, const N: usize>(
    f: &F,
    x: &[R; N],
    v: &[[R; N]; N],
    s: &R,
    c: &R,
    variational: bool,
) -> ([R; N], [[R; N]; N]) {
    if !variational {
        return (
            f.eval(x, s, c),
            std::array::from_fn(|_| std::array::from_fn(|_| R::zero())),
        );
    }
    let xd: [Dual<R, N>; N] = std::array::from_fn(|i| Dual {
        v: x[i].clone(),
        d: v[i].clone(),
    });
    let sd = Dual::lift(s.clone());
    let cd = Dual::lift(c.clone());
    let fx = f.eval(&xd, &sd, &cd);
    (
        std::array::from_fn(|i| fx[i].v.clone()),
        std::array::from_fn(|i| fx[i].d.clone()),
    )
}

/// The forcing's series in τ at phase `theta` (an enclosure, possibly wide):
/// `sin(θ + ωτ) = sin θ cos ωτ + cos θ sin ωτ`, and likewise for `cos`.
fn forcing_series(theta: Interval, omega: Interval) -> (S, S) {
    let (st, ct) = (trig::sin(theta), trig::cos(theta));
    // a_j = ω^j / j!
    let mut a = [point(1.0); P1];
    for j in 1..P1 {
        a[j] = a[j - 1] * omega / point(j as f64);
    }
    let mut s = [point(0.0); P1];
    let mut c = [point(0.0); P1];
    for j in 0..P1 {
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
    (S::full(s), S::full(c))
}

/// The solution's series from the constant `y0`, by `P1` Picard iterations.
fn solution_series<F: CertifiedField<N>, const N: usize>(
    f: &F,
    y0: &Enclosure<N>,
    s: &S,
    c: &S,
    variational: bool,
) -> ([S; N], [[S; N]; N]) {
    let mut x: [S; N] = std::array::from_fn(|i| S::constant_series(y0.x[i]));
    let mut v: [[S; N]; N] =
        std::array::from_fn(|i| std::array::from_fn(|j| S::constant_series(y0.v[i][j])));
    // Pass m knows coefficients 0..=m of x; f(x) is then known to degree m, and its
    // integral to degree m + 1.
    for m in 0..P1 {
        for xi in x.iter_mut() {
            xi.n = m + 1;
        }
        for vi in v.iter_mut().flatten() {
            vi.n = m + 1;
        }
        let (fx, fv) = field_on(f, &x, &v, s, c, variational);
        let integrate = |g: &S, start: Interval| -> S {
            let mut out = [point(0.0); P1];
            out[0] = start;
            for j in 0..g.n.min(P1 - 1) {
                out[j + 1] = g.c[j] / point((j + 1) as f64);
            }
            S::full(out)
        };
        x = std::array::from_fn(|i| integrate(&fx[i], y0.x[i]));
        v = std::array::from_fn(|i| std::array::from_fn(|j| integrate(&fv[i][j], y0.v[i][j])));
    }
    (x, v)
}

fn bounded(a: Interval) -> bool {
    !a.is_empty() && a.inf().is_finite() && a.sup().is_finite()
}

/// One validated step; returns the step's polynomials (state and variational) and the
/// enclosure at its end.
fn step<F: CertifiedField<N>, const N: usize>(
    f: &F,
    k: usize,
    y: &Enclosure<N>,
    theta: Interval,
    h: Interval,
    variational: bool,
) -> Result<(StepPolynomial<N>, [StepPolynomial<N>; N], Enclosure<N>), ProofError> {
    let omega = f.omega();
    let span = Interval::try_from((0.0, h.sup())).unwrap_or(Interval::ENTIRE);
    let wide = theta + omega * span;
    let (sw, cw) = (trig::sin(wide), trig::cos(wide));
    // 1. A priori enclosure by the Picard operator.
    let picard = |yy: &Enclosure<N>| -> Enclosure<N> {
        let (fx, fv) = field_on(f, &yy.x, &yy.v, &sw, &cw, variational);
        Enclosure {
            x: std::array::from_fn(|i| y.x[i] + span * fx[i]),
            v: std::array::from_fn(|i| std::array::from_fn(|j| y.v[i][j] + span * fv[i][j])),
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
                && (0..N).all(|j| bounded(z.v[i][j]) && z.v[i][j].interior(g.v[i][j]))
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
    // 2. Point series (its first ORDER coefficients), 3. remainder coefficient.
    let (ps, pc) = forcing_series(theta, omega);
    let (px, pv) = solution_series(f, y, &ps, &pc, variational);
    let (ws, wc) = forcing_series(wide, omega);
    let (wx, wv) = solution_series(f, &apriori, &ws, &wc, variational);
    let join = |p: &S, w: &S| -> [Interval; P1] {
        let mut c = p.c;
        c[ORDER] = w.c[ORDER];
        c
    };
    let xpoly = StepPolynomial {
        coef: std::array::from_fn(|i| join(&px[i], &wx[i])),
        h,
    };
    let vpoly: [StepPolynomial<N>; N] = std::array::from_fn(|i| StepPolynomial {
        coef: std::array::from_fn(|j| join(&pv[i][j], &wv[i][j])),
        h,
    });
    let end = Enclosure {
        x: std::array::from_fn(|i| xpoly.eval(i, h).intersection(apriori.x[i])),
        v: std::array::from_fn(|i| {
            std::array::from_fn(|j| vpoly[i].eval(j, h).intersection(apriori.v[i][j]))
        }),
    };
    if !(end.x.iter().all(|a| bounded(*a)) && end.v.iter().flatten().all(|a| bounded(*a))) {
        return Err(ProofError::Unbounded { step: k });
    }
    Ok((xpoly, vpoly, end))
}

/// The validated flow over one period: every step's polynomial and the enclosures at
/// the step points.
pub struct PeriodRun<const N: usize> {
    /// The state's polynomial on each step.
    pub steps: Vec<StepPolynomial<N>>,
    /// Enclosures at the step points `t_k` (the first is the start).
    pub points: Vec<Enclosure<N>>,
}

impl<const N: usize> PeriodRun<N> {
    /// The enclosure at the end of the period: `P(x0)` and `DP(x0)`.
    pub fn end(&self) -> &Enclosure<N> {
        self.points.last().expect("at least the start")
    }
}

/// Most steps one period may take: the run stores every step's polynomial.
pub const MAX_STEPS: usize = 1 << 16;

/// The validated flow over one period from the box `x0` at phase 0, in `steps` equal
/// steps (1 ≤ steps ≤ [`MAX_STEPS`]).
pub fn period_run<F: CertifiedField<N>, const N: usize>(
    f: &F,
    x0: [Interval; N],
    steps: usize,
) -> Result<PeriodRun<N>, ProofError> {
    period_run_with(f, x0, steps, true)
}

/// [`period_run`], with the variational equation only when `variational` (else the
/// ends' `v` stay the identity and mean nothing).
pub fn period_run_with<F: CertifiedField<N>, const N: usize>(
    f: &F,
    x0: [Interval; N],
    steps: usize,
    variational: bool,
) -> Result<PeriodRun<N>, ProofError> {
    if steps == 0 || steps > MAX_STEPS {
        return Err(ProofError::InvalidSteps {
            steps,
            max: MAX_STEPS,
        });
    }
    if !x0.iter().all(|a| bounded(*a)) {
        return Err(ProofError::Unbounded { step: 0 });
    }
    let (p, w) = (f.period(), f.omega());
    if !(bounded(p) && bounded(w) && p.inf() > 0.0 && w.inf() > 0.0) {
        return Err(ProofError::InvalidField {
            reason: "period and ω must be bounded positive enclosures",
        });
    }
    let h = f.period() / point(steps as f64);
    let omega = f.omega();
    let mut y = Enclosure {
        x: x0,
        v: std::array::from_fn(|i| {
            std::array::from_fn(|j| if i == j { point(1.0) } else { point(0.0) })
        }),
    };
    let mut out = PeriodRun {
        steps: Vec::with_capacity(steps),
        points: vec![y],
    };
    for k in 0..steps {
        let theta = omega * h * point(k as f64);
        let (p, _, end) = step(f, k, &y, theta, h, variational)?;
        out.steps.push(p);
        out.points.push(end);
        y = end;
    }
    Ok(out)
}
