//! Computer-assisted proofs about the periodic orbit of a [`CertifiedField`]:
//! existence and uniqueness in an explicit box (Krawczyk), the orbit's size (its
//! sup distance from a given point over the period, enclosed), and stability (its
//! Floquet multipliers in the unit disk).

use super::field::CertifiedField;
use super::integrate::{Enclosure, PeriodRun, period_run, period_run_with};
use super::ring::point;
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
}

/// Inverse of a small real matrix by Gauss–Jordan with partial pivoting (any
/// approximate inverse serves Krawczyk's operator; its quality only sets the margin).
fn inverse<const N: usize>(a: [[f64; N]; N]) -> Option<[[f64; N]; N]> {
    let mut m = a;
    let mut inv: [[f64; N]; N] =
        std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }));
    for col in 0..N {
        let p = (col..N).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        let pivot = m[p][col].abs();
        if pivot.is_nan() || pivot == 0.0 {
            return None;
        }
        m.swap(col, p);
        inv.swap(col, p);
        let d = m[col][col];
        for j in 0..N {
            m[col][j] /= d;
            inv[col][j] /= d;
        }
        for i in 0..N {
            if i != col {
                let f = m[i][col];
                for j in 0..N {
                    m[i][j] -= f * m[col][j];
                    inv[i][j] -= f * inv[col][j];
                }
            }
        }
    }
    inv.iter().flatten().all(|v| v.is_finite()).then_some(inv)
}

fn mat_mul<const N: usize>(a: &[[Interval; N]; N], b: &[[Interval; N]; N]) -> [[Interval; N]; N] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..N).fold(point(0.0), |s, k| s + a[i][k] * b[k][j]))
    })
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
    pub inside: bool,
    /// `‖I − C g'(B)‖∞ < 1`: the operator contracts on the box (else no larger box
    /// will do).
    pub contracts: bool,
    pub box_: [Interval; N],
    pub image: [Interval; N],
    /// The validated run from the whole box (its monodromy encloses `DP(B)`).
    pub run: PeriodRun<N>,
}

/// Runs Krawczyk's test (see [`Krawczyk`]) with `steps` steps per period.
pub fn krawczyk<F: CertifiedField<N>, const N: usize>(
    f: &F,
    xh: [f64; N],
    radius: f64,
    steps: usize,
) -> Result<Krawczyk<N>, ProofError> {
    if !(xh.iter().all(|v| v.is_finite()) && radius.is_finite() && radius > 0.0) {
        return Err(ProofError::InvalidField {
            reason: "the box's centre and radius must be finite, the radius > 0",
        });
    }
    let gx = residual(f, xh, steps)?;
    krawczyk_at(f, xh, &gx, radius, steps)
}

/// An enclosure of `g(x̂) = P(x̂) − x̂` (a point run, no variational equation).
fn residual<F: CertifiedField<N>, const N: usize>(
    f: &F,
    xh: [f64; N],
    steps: usize,
) -> Result<[Interval; N], ProofError> {
    let run = period_run_with(f, xh.map(point), steps, false)?;
    Ok(std::array::from_fn(|i| run.end().x[i] - point(xh[i])))
}

/// Krawczyk's test with `g(x̂)` already enclosed.
fn krawczyk_at<F: CertifiedField<N>, const N: usize>(
    f: &F,
    xh: [f64; N],
    gx: &[Interval; N],
    radius: f64,
    steps: usize,
) -> Result<Krawczyk<N>, ProofError> {
    let r = Interval::try_from((-radius, radius)).unwrap_or(Interval::ENTIRE);
    let b: [Interval; N] = std::array::from_fn(|i| point(xh[i]) + r);
    let run: PeriodRun<N> = period_run(f, b, steps)?;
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

/// Chord steps at most after Newton's step.
const MAX_CHORDS: usize = 8;

/// Box radii tried (each 8× the last) before Krawczyk's test is given up.
const RADII: usize = 6;

/// Proves a unique periodic orbit near `guess` (a Newton step and chord steps refine it),
/// encloses its size about `center` and bounds its multipliers; `steps` steps per
/// period. The box radius starts at the larger of 64 × the point run's width and 8 ×
/// the last correction, and grows by 8, up to [`RADII`] boxes.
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
    // Newton's step from a run with the variational equation, then chord steps
    // (the same C) on cheaper point runs until the correction stops shrinking: the
    // box must cover x̂'s remaining error, which the last correction bounds.
    let run = period_run(f, guess.map(point), steps)?;
    let e = run.end();
    let j: [[f64; N]; N] = std::array::from_fn(|i| {
        std::array::from_fn(|k| e.v[i][k].mid() - if i == k { 1.0 } else { 0.0 })
    });
    let c = inverse(j).ok_or(ProofError::Singular)?;
    let correct = |x: &[f64; N], g: &[f64; N]| -> [f64; N] {
        std::array::from_fn(|i| x[i] - (0..N).map(|k| c[i][k] * g[k]).sum::<f64>())
    };
    let mut xh = correct(&guess, &std::array::from_fn(|i| e.x[i].mid() - guess[i]));
    let scale = xh.iter().fold(1e-10f64, |m, v| m.max(v.abs()));
    let mut gx;
    let mut last = f64::INFINITY;
    let mut chords = 0;
    loop {
        if !xh.iter().all(|v| v.is_finite()) {
            return Err(ProofError::Singular);
        }
        gx = residual(f, xh, steps)?;
        let next = correct(&xh, &gx.map(|a| a.mid()));
        let change = (0..N).map(|i| (next[i] - xh[i]).abs()).fold(0.0, f64::max);
        chords += 1;
        if change <= 1e-15 * scale || change >= 0.5 * last || chords >= MAX_CHORDS {
            last = change;
            break;
        }
        last = change;
        xh = next;
    }
    let width = (0..N).map(|i| gx[i].wid()).fold(0.0, f64::max);
    let mut radius = (64.0 * width).max(8.0 * last).max(1e-13 * scale);
    for _ in 0..RADII {
        let k = krawczyk_at(f, xh, &gx, radius, steps)?;
        if k.inside {
            let dp = k.run.end().v;
            let size = size_enclosure(&k.run, center);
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
                monodromy: dp,
                multiplier_bound: bound,
                stable: norm < 1.0,
                power,
                steps,
            });
        }
        // A larger box cannot help when the operator does not contract on this one.
        if !k.contracts {
            break;
        }
        radius *= 8.0;
    }
    Err(ProofError::NoInclusion { radius })
}

/// `sup_t max_i |x_i(t) − c_i|` over the period, enclosed: the lower end from the
/// enclosures at step points (attained values), the upper end by best-first
/// subdivision of each step's polynomial until it is within 1e-7 of the lower end
/// (10× inside the 1e-6 the records require), or 4000 subdivisions.
fn size_enclosure<const N: usize>(run: &PeriodRun<N>, center: [f64; N]) -> Interval {
    let dist = |e: &[Interval; N]| -> Interval {
        e.iter()
            .zip(center)
            .fold(point(0.0), |m, (a, c)| m.max((*a - point(c)).abs()))
    };
    let mut lower = run
        .points
        .iter()
        .map(|p: &Enclosure<N>| dist(&p.x).inf())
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
        let e: [Interval; N] = std::array::from_fn(|i| run.steps[k].eval(i, tau));
        Piece(dist(&e).sup(), k, a, b)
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
        let at: [Interval; N] = std::array::from_fn(|i| run.steps[k].eval(i, point(m)));
        lower = lower.max(dist(&at).inf());
        heap.push(piece(k, a, m));
        heap.push(piece(k, m, b));
    }
    let upper = heap.peek().map_or(lower, |p| p.0.max(lower));
    Interval::try_from((lower, upper)).unwrap_or(Interval::ENTIRE)
}
