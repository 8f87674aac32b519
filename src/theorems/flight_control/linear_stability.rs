//! §5.2's "this linear system is unstable but controllable", said of the hover model
//! (5.21) and, "once again", of the cruise model (5.24): measured on the crate's `(A, B)`.
//!
//! **What "unstable" means here.** `ẋ = Ax` is asymptotically stable iff every eigenvalue
//! has `Re λ < 0`; it is stable (Lyapunov) iff `Re λ ≤ 0` and every eigenvalue on the
//! imaginary axis has Jordan blocks of size 1; otherwise some solution grows without bound,
//! and the equilibrium is unstable. (5.21) and (5.24) have no eigenvalue with `Re λ > 0`:
//! their eigenvalues are `0` (`Θ̈ = I⁻¹W_τ v` does not depend on the state, and hover is
//! invariant under translation) and `−c/m` (the body damping, 1/s). So "unstable" is decided
//! by the Jordan structure at `0`, which computed eigenvalues cannot show (a block of size
//! `k` scatters them over a disk of radius `~(ε‖A‖)^{1/k}`, in every direction). The
//! number of Jordan blocks at `0` of size `> k` is `rank(Aᵏ) − rank(Aᵏ⁺¹)`; a block of size
//! `≥ 2` means an `x₀` with `A²x₀ = 0 ≠ Ax₀`, whose solution `x₀ + tAx₀` grows like `t`.
//!
//! **Ranks.** Counted as the singular values above [`RANK_TOL`] times the largest, in two
//! forms of `A`: SI units as they are, and the scaled `Â = D⁻¹AD` with `D` the design's own
//! state scales (the Bryson maxima of [`HoverWeights::default`]: 1 cm, 0.1 m/s, 20°,
//! 10 rad/s). A similarity, so `Âᵏ` has the ranks of `Aᵏ` and `Â` the Jordan structure of
//! `A`; a verdict is taken only where both forms agree and both are clear, so it is not an
//! artefact of the units. (Parlett–Reinsch balancing, `numerics::linalg::balance`, is no
//! such form here: `A` is block triangular with zero `Θ̈` rows, the balancing's scalings
//! run away, and the cruise's `Θ` blocks came out below 1e-6 of the largest singular value,
//! a rank of 3 for a matrix of rank 6.)
//!
//! **Controllable.** Kalman's rank condition on `(Â, D⁻¹B S)`, `S` scaling the columns of
//! `D⁻¹B` to unit norm (an input scaling: controllability is invariant under it and under
//! the similarity), each block `ÂᵏB̂` of `[B̂, ÂB̂, …, Âⁿ⁻¹B̂]` scaled to unit Frobenius norm
//! (so powers of `Â` do not swamp the test); the verdict is the smallest singular value
//! relative to the largest, against its error, in both forms. Hautus's test
//! (`σ_min[Â − λI, B̂]` at each eigenvalue, relative to `σ_max[Â, B̂]`) is reported beside it.
//!
//! **Errors.** The change of each deciding figure (the smallest singular value counted in a
//! rank, the largest not counted, the Kalman matrix's `σ_min/σ_max`, all relative to the
//! largest) over the alternative models: the map fitted on another 200 samples, and for
//! (5.24) also the central differences at step 1e-5 against the crate's 1e-7; plus round-off
//! `nkε` for the `k`-th power. This is an estimate, as for `eq-5.21/controllability`, not
//! Weyl's worst case `‖ΔA‖₂/σ₁`: the zero singular values come from the model's structure
//! (`Θ̈` does not depend on `Θ` or on the velocity at zero rates, hover does not depend on
//! `p`), which no sampling of the map changes, while the large ones move with it (by up to
//! 2.6e-6 relative in cruise).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::control::{HoverWeights, cruise_trim, hover_linearization};
use crate::mfi::map::{SEED, fit_map};
use crate::mfi::scenario::{HoverScenario, MAP_SAMPLES};
use crate::mfi::turn::{TurnTrim, turn_linearization_with_step};
use crate::numerics::linalg::{eigenvalues_dyn, singular_values};
use nalgebra::{Complex, DMatrix};

/// The rank threshold: a singular value counts when it exceeds `RANK_TOL` times the
/// largest. Chosen between the errors (≤ 1e-8 relative: round-off, and the central
/// differences of (5.24)) and the smallest physical singular values (≥ 1e-4 relative).
pub const RANK_TOL: f64 = 1e-6;

/// The cruise trims of (5.24) measured, `(v_x, v_z)` m/s: those of `eq-5.26/cruise` and
/// `eq-5.26/cruise-body-velocity`.
pub const CRUISE_TRIMS: [(f64, f64); 3] = [(1.0, 0.0), (0.5, 0.0), (1.0, 0.3)];

/// Singular values relative to the largest, sorted decreasing (all 0 for the zero matrix).
fn relative_singular_values(m: &DMatrix<f64>) -> Result<Vec<f64>, Error> {
    let mut s: Vec<f64> = singular_values(m)?.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    let top = s.first().copied().unwrap_or(0.0);
    Ok(if top > 0.0 {
        s.iter().map(|v| v / top).collect()
    } else {
        vec![0.0; s.len()]
    })
}

/// A numerical rank: how many relative singular values exceed [`RANK_TOL`], the smallest
/// of them (`kept`, 1 if none) and the largest of the others (`dropped`, 0 if none).
#[derive(Debug, Clone, Copy)]
struct RankSplit {
    rank: usize,
    kept: f64,
    dropped: f64,
}

fn rank_split(rel: &[f64]) -> RankSplit {
    let rank = rel.iter().filter(|v| **v > RANK_TOL).count();
    RankSplit {
        rank,
        kept: rel
            .iter()
            .copied()
            .filter(|v| *v > RANK_TOL)
            .fold(1.0, f64::min),
        dropped: rel
            .iter()
            .copied()
            .filter(|v| *v <= RANK_TOL)
            .fold(0.0, f64::max),
    }
}

/// What is measured on one `(A, B)`, in the coordinates `D⁻¹(·)D` of a scaling `D`.
struct Analysis {
    /// Eigenvalues of `Â`.
    eig: Vec<Complex<f64>>,
    /// Relative singular values of `Â`, `Â²`, `Â³`.
    powers: [Vec<f64>; 3],
    /// Relative singular values of the scaled Kalman matrix.
    kalman: Vec<f64>,
    /// Hautus: `min_λ σ_min[Â − λI, B̂] / σ_max[Â, B̂]` over the eigenvalues.
    hautus: f64,
}

/// The Kalman matrix `[B, AB, …, Aⁿ⁻¹B]`, each block scaled to unit Frobenius norm.
fn kalman(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, m) = (a.nrows(), b.ncols());
    let mut c = DMatrix::<f64>::zeros(n, n * m);
    let mut blk = b.clone();
    for k in 0..n {
        let s = blk.norm().max(1e-300);
        c.view_mut((0, m * k), (n, m)).copy_from(&(&blk / s));
        blk = a * blk;
    }
    c
}

/// The analysis of `(a, b)` in the coordinates `D⁻¹(·)D` of the scaling `d`.
fn analyse(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    d: &nalgebra::DVector<f64>,
) -> Result<Analysis, Error> {
    let n = a.nrows();
    let ab = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * d[j] / d[i]);
    let mut bb = DMatrix::from_fn(n, b.ncols(), |i, j| b[(i, j)] / d[i]);
    for mut col in bb.column_iter_mut() {
        let s = col.norm();
        if s > 0.0 {
            col /= s;
        }
    }
    let a2 = &ab * &ab;
    let a3 = &a2 * &ab;
    let powers = [
        relative_singular_values(&ab)?,
        relative_singular_values(&a2)?,
        relative_singular_values(&a3)?,
    ];
    let eig = eigenvalues_dyn(&ab)?;
    let kal = relative_singular_values(&kalman(&ab, &bb))?;
    let scale = singular_values(&concat(&ab, &bb))?
        .iter()
        .copied()
        .fold(0.0, f64::max);
    let mut hautus = f64::INFINITY;
    for l in &eig {
        // [Â − λI, B̂] with λ complex: σ_min of the complex matrix.
        let m = DMatrix::<Complex<f64>>::from_fn(n, n + bb.ncols(), |i, j| {
            if j < n {
                Complex::new(ab[(i, j)], 0.0) - if i == j { *l } else { Complex::new(0.0, 0.0) }
            } else {
                Complex::new(bb[(i, j - n)], 0.0)
            }
        });
        let smin = singular_values(&m)?
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        hautus = hautus.min(smin / scale);
    }
    Ok(Analysis {
        eig,
        powers,
        kalman: kal,
        hautus,
    })
}

fn concat(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    DMatrix::from_fn(n, n + b.ncols(), |i, j| {
        if j < n { a[(i, j)] } else { b[(i, j - n)] }
    })
}

/// One form's analysis and its errors over the alternative models.
struct Form {
    main: Analysis,
    /// Errors of the relative singular values of `Â`, `Â²`, `Â³`.
    err_powers: [f64; 3],
    /// Error of the Kalman matrix's `σ_min/σ_max`.
    err_kalman: f64,
}

/// One regime: the SI form and the scaled form.
struct Regime {
    tag: String,
    si: Form,
    scaled: Form,
    /// `c/m`, 1/s: the scale separating the eigenvalues at 0 from those at `−c/m`.
    c_m: f64,
}

fn form(
    main: &(DMatrix<f64>, DMatrix<f64>),
    alternatives: &[(DMatrix<f64>, DMatrix<f64>)],
    d: &nalgebra::DVector<f64>,
) -> Result<Form, Error> {
    let n = main.0.nrows() as f64;
    let a = analyse(&main.0, &main.1, d)?;
    let mut err_powers = [1.0, 2.0, 3.0].map(|k| n * k * f64::EPSILON);
    let mut err_kalman = n * n * f64::EPSILON;
    let last = |v: &[f64]| v.last().copied().unwrap_or(0.0);
    for alt in alternatives {
        let b = analyse(&alt.0, &alt.1, d)?;
        for (err, (pa, pb)) in err_powers.iter_mut().zip(a.powers.iter().zip(&b.powers)) {
            // The change at the two singular values that decide the rank: the smallest
            // counted and the largest not counted (the others move with the map without
            // bearing on the rank).
            let r = rank_split(pa).rank;
            let at = |v: &[f64], i: Option<usize>| i.and_then(|i| v.get(i)).copied().unwrap_or(0.0);
            let change = |i: Option<usize>| (at(pa, i) - at(pb, i)).abs();
            *err += change(r.checked_sub(1)).max(change(Some(r)));
        }
        // Only the verdict's figure, the smallest relative σ: the large ones move with the
        // map's sampling error without bearing on the rank.
        err_kalman += (last(&a.kalman) - last(&b.kalman)).abs();
    }
    Ok(Form {
        main: a,
        err_powers,
        err_kalman,
    })
}

fn regime(
    tag: String,
    main: (DMatrix<f64>, DMatrix<f64>),
    alternatives: &[(DMatrix<f64>, DMatrix<f64>)],
    c_m: f64,
    scales: &nalgebra::DVector<f64>,
) -> Result<Regime, Error> {
    let ones = nalgebra::DVector::from_element(scales.len(), 1.0);
    Ok(Regime {
        tag,
        si: form(&main, alternatives, &ones)?,
        scaled: form(&main, alternatives, scales)?,
        c_m,
    })
}

fn to_dyn<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

/// The record of one linear model over its regimes.
fn record(id: &str, claim: &str, regimes: &[Regime], eq: &str) -> Evidence {
    let mut e = Evidence::new(id, claim).reading(
        "'unstable' read as Lyapunov-unstable: not asymptotically stable (an eigenvalue at 0), and unbounded solutions (a Jordan block of size ≥ 2 at 0, counted as rank(A) − rank(A²)); ranks by singular values above 1e-6 of the largest, in SI units and in the design's Bryson scales D⁻¹AD (1 cm, 0.1 m/s, 20°, 10 rad/s), both required clear; controllability by Kalman's matrix of the input-scaled (A, B), blocks scaled to unit norm, in both forms",
    );
    let (mut min_kept, mut max_dropped, mut err_rank) = (f64::INFINITY, 0.0f64, 0.0f64);
    let (mut min_blocks2, mut min_gap, mut err_gap) = (usize::MAX, f64::INFINITY, 0.0f64);
    let mut agree = true;
    for r in regimes {
        let mut ranks = Vec::new();
        for f in [&r.si, &r.scaled] {
            let splits: Vec<RankSplit> = f.main.powers.iter().map(|p| rank_split(p)).collect();
            for (k, s) in splits.iter().enumerate() {
                min_kept = min_kept.min(s.kept);
                max_dropped = max_dropped.max(s.dropped);
                err_rank = err_rank.max(f.err_powers[k]);
            }
            min_blocks2 = min_blocks2.min(splits[0].rank - splits[1].rank);
            let gap = f.main.kalman.last().copied().unwrap_or(0.0);
            min_gap = min_gap.min(gap);
            err_gap = err_gap.max(f.err_kalman);
            ranks.push(splits);
        }
        agree &= ranks[0]
            .iter()
            .zip(&ranks[1])
            .all(|(p, q)| p.rank == q.rank);
        let splits = &ranks[1];
        let a = &r.scaled.main;
        let n = a.powers[0].len();
        let blocks = n - splits[0].rank;
        let blocks2 = splits[0].rank - splits[1].rank;
        let blocks3 = splits[1].rank - splits[2].rank;
        let max_re = a.eig.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
        let near0: Vec<&Complex<f64>> = a.eig.iter().filter(|l| l.norm() < 0.5 * r.c_m).collect();
        let radius0 = near0.iter().map(|l| l.norm()).fold(0.0, f64::max);
        let others_re = a
            .eig
            .iter()
            .filter(|l| l.norm() >= 0.5 * r.c_m)
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        let t = &r.tag;
        let kept = |f: &Form| {
            f.main
                .powers
                .iter()
                .map(|p| rank_split(p).kept)
                .fold(1.0, f64::min)
        };
        let dropped = |f: &Form| {
            f.main
                .powers
                .iter()
                .map(|p| rank_split(p).dropped)
                .fold(0.0, f64::max)
        };
        let last = |v: &[f64]| v.last().copied().unwrap_or(0.0);
        e = e
            .figure_with_floor(format!("rank A ({t})"), splits[0].rank as f64, 0.0)
            .figure_with_floor(format!("rank A² ({t})"), splits[1].rank as f64, 0.0)
            .figure_with_floor(format!("rank A³ ({t})"), splits[2].rank as f64, 0.0)
            .figure_with_floor(format!("Jordan blocks at 0, n − rank A ({t})"), blocks as f64, 0.0)
            .figure_with_floor(format!("of size ≥ 2, rank A − rank A² ({t})"), blocks2 as f64, 0.0)
            .figure_with_floor(format!("of size ≥ 3, rank A² − rank A³ ({t})"), blocks3 as f64, 0.0)
            .figure_with_floor(format!("eigenvalues within c/(2m) of 0 ({t})"), near0.len() as f64, 0.0)
            .figure_with_floor(format!("max |λ| of those, 1/s ({t}; their scatter, ~(ε‖A‖)^(1/k) for a block of size k)"), radius0, 1e-2)
            .figure_with_floor(format!("max Re λ, 1/s ({t})"), max_re, 1e-2)
            .figure(format!("max Re λ of the other eigenvalues, 1/s ({t}; −c/m)"), others_re)
            .figure(format!("smallest counted σ/σ₁ of Aᵏ, k ≤ 3, SI ({t})"), kept(&r.si))
            .figure(format!("smallest counted σ/σ₁ of Aᵏ, k ≤ 3, scaled ({t})"), kept(&r.scaled))
            .figure_with_floor(format!("largest uncounted σ/σ₁ of Aᵏ, k ≤ 3, SI ({t})"), dropped(&r.si), 1e-12)
            .figure_with_floor(format!("largest uncounted σ/σ₁ of Aᵏ, k ≤ 3, scaled ({t})"), dropped(&r.scaled), 1e-12)
            .figure(format!("σ_min/σ_max of the Kalman matrix, SI ({t})"), last(&r.si.main.kalman))
            .figure(format!("σ_min/σ_max of the Kalman matrix, scaled ({t})"), last(&r.scaled.main.kalman))
            .figure(format!("Hautus: min over λ of σ_min[A − λI, B]/σ_max[A, B], scaled ({t})"), a.hautus)
            .diagnostic(format!("error of the relative σ of Aᵏ ({t})"), r.scaled.err_powers.iter().chain(&r.si.err_powers).copied().fold(0.0, f64::max))
            .diagnostic(format!("error of the Kalman σ_min/σ_max ({t})"), r.scaled.err_kalman.max(r.si.err_kalman));
    }
    let src = format!("§5.2 below {eq}: 'unstable but controllable'");
    e.figure_with_floor("ranks of A, A², A³ agree between the SI and the scaled forms (1 yes, 0 no)", if agree { 1.0 } else { 0.0 }, 0.0)
    .above(
        "the ranks are clear: every singular value counted in rank(Aᵏ), k = 1, 2, 3, exceeds 1e-6 of the largest (smallest over the regimes and both forms)",
        "the rank threshold 1e-6 (chosen between the errors and the physical singular values)",
        min_kept,
        RANK_TOL,
    )
    .error(err_rank, "the change of the deciding σ (the smallest counted, the largest not counted) over the alternative models (map on seed 518; for (5.24) differences at step 1e-5), plus nkε")
    .below(
        "the ranks are clear: every singular value not counted is below 1e-6 of the largest (largest over the regimes and both forms)",
        "the rank threshold 1e-6",
        max_dropped,
        RANK_TOL,
    )
    .error(err_rank, "as above")
    .require(
        "the two forms give the same ranks of A, A², A³ in every regime",
        "a verdict that is not an artefact of the units",
        agree,
    )
    .demonstration()
    .above(
        "unstable: a Jordan block of size ≥ 2 at λ = 0 in every regime, rank(A) − rank(A²) ≥ 1 (fewest over the regimes and both forms), so a solution x₀ + tAx₀ grows without bound",
        src.clone(),
        min_blocks2 as f64,
        0.0,
    )
    .error(0.0, "an integer, decided by the rank requirements above")
    .above(
        "controllable in every regime: σ_min/σ_max of the Kalman matrix > 1e-6 (smallest over the regimes and both forms)",
        src,
        min_gap,
        RANK_TOL,
    )
    .error(err_gap, "the change of σ_min/σ_max over the alternative models (as for the ranks), plus n²ε")
}

/// The design's state scales (the Bryson maxima): position m, velocity m/s, angle rad, rate
/// rad/s, for the blocks named.
fn scales(blocks: &[f64]) -> nalgebra::DVector<f64> {
    nalgebra::DVector::from_iterator(blocks.len() * 3, blocks.iter().flat_map(|s| [*s; 3]))
}

/// `eq-5.21/unstable-but-controllable` (hover, the crate's `hover_linearization`, which
/// follows (5.20); E18 is the printed `A`'s misplaced damping) and
/// `eq-5.24/unstable-but-controllable` (the cruise linearization at the trims
/// [`CRUISE_TRIMS`], by central differences of the averaged model with the affine map).
pub fn unstable_but_controllable() -> Result<Vec<Evidence>, Error> {
    let s = HoverScenario::blowfly()?;
    let (m, fit) = (s.morphology, &s.fit);
    let other = fit_map(&m, MAP_SAMPLES, SEED + 1)?;
    let c_m = m.body_damping / m.mass;
    let wt = HoverWeights::default();
    let lin = |w: &nalgebra::SMatrix<f64, 6, 6>| {
        let (a, b) = hover_linearization(&m, w);
        (to_dyn(&a), to_dyn(&b))
    };
    let hover = regime(
        "hover".into(),
        lin(&fit.w),
        &[lin(&other.w)],
        c_m,
        &scales(&[wt.position, wt.velocity, wt.angle, wt.rate]),
    )?;
    let mut cruise = Vec::new();
    for (vx, vz) in CRUISE_TRIMS {
        let lin = |f: &crate::mfi::map::MapFit, h: f64| -> Result<_, Error> {
            let trim = TurnTrim::from_cruise(&cruise_trim(&m, &f.w0, &f.w, vx, vz)?);
            let (a, b) = turn_linearization_with_step(&m, &f.w0, &f.w, &trim, h);
            Ok((to_dyn(&a), to_dyn(&b)))
        };
        cruise.push(regime(
            format!("v*=({vx}, {vz})"),
            lin(fit, 1e-7)?,
            &[lin(fit, 1e-5)?, lin(&other, 1e-7)?],
            c_m,
            &scales(&[wt.velocity, wt.angle, wt.rate]),
        )?);
    }
    Ok(vec![
        record(
            "eq-5.21/unstable-but-controllable",
            "the linearized hover model (5.21) is unstable (Jordan blocks of size ≥ 2 at λ = 0: unbounded solutions) but controllable",
            &[hover],
            "(5.21)",
        ),
        record(
            "eq-5.24/unstable-but-controllable",
            "the linearized cruise model (5.24) is 'once again' unstable (Jordan blocks of size ≥ 2 at λ = 0) but controllable, at every cruise trim (1 and 0.5 m/s level, 1 m/s with a 0.3 m/s climb)",
            &cruise,
            "(5.24)",
        ),
    ])
}
