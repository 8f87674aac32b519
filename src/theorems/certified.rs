//! Computer-assisted proofs (issue #12): for worked examples of chapter 4, at every
//! `T` of a sweep, a validated integration over the period (interval Taylor method,
//! `certified::integrate`) and Krawczyk's operator prove that a `T`-periodic orbit
//! exists and is unique in an explicit box, enclose its size `sup_t |x_T(t)|`, and
//! prove its multiplier inside the unit disk. Every number in these records is an
//! outward-rounded enclosure, so the requirements are of kind `proved`.
//!
//! The sweep is the one the floating-point checks use; above it, `T` doubles while
//! the proof succeeds (up to a cap), and the largest `T` certified is reported: for
//! these stable examples it shows the method's reach, a proved lower bound on the
//! `T*` of each claim.

use super::registry::{Check, Run};
use crate::certified::field::CertifiedField;
use crate::certified::orbit::{CertifiedOrbit, certify};
use crate::error::Error;
use crate::evidence::{Evidence, Kind};
use crate::model::catalogue::{Ex41, Ex421, Ex432Exact, Ex441, ex_4_3_1 as ex431};
use crate::numerics::convergence::Sweep;
use std::f64::consts::PI;

/// Every certified check.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[
    Check::new(&["ex-4.1/certified"], Run::One(ex_4_1)),
    Check::new(&["ex-4.2.1/certified"], Run::One(ex_4_2_1)),
    Check::new(&["lemma-4.2.1/iv/certified"], Run::One(homogeneous)),
    Check::new(&["ex-4.3.1/certified"], Run::One(ex_4_3_1)),
    Check::new(&["ex-4.3.2/certified"], Run::One(ex_4_3_2)),
    Check::new(&["ex-4.3.3/certified"], Run::One(ex_4_3_3)),
    Check::new(&["ex-4.4.1/certified"], Run::One(ex_4_4_1)),
];

/// Largest `T` tried above a sweep when looking for the method's reach.
const T_CAP: f64 = 8.0;

/// Steps per period: the field's highest harmonic of the forcing turns by at most
/// 1/2 rad per step and its own rate `lipschitz·h` stays below 1/2 (the order-16
/// remainder is then far below round-off). `harmonics` is the highest multiple of ω
/// in the field (measured for Example 4.3.1: 16 steps leave a size enclosure 100×
/// wider than 32 do; 40 steps are as tight as 96).
fn steps_for(period: f64, lipschitz: f64, harmonics: f64) -> usize {
    (2.0 * (2.0 * PI * harmonics + period * lipschitz)).ceil() as usize + 2
}

/// One `T`'s proof, or why it failed.
struct Point {
    t: f64,
    proof: Result<CertifiedOrbit<1>, crate::error::ProofError>,
}

fn sweep_and_reach<F: CertifiedField<1>>(
    sweep: &Sweep,
    field: impl Fn(f64) -> Result<F, Error>,
    guess: impl Fn(f64) -> f64,
    lipschitz: f64,
    harmonics: f64,
) -> Result<(Vec<Point>, f64), Error> {
    let run = |t: f64| -> Result<Point, Error> {
        let f = field(t)?;
        let period = f.period().sup();
        let proof = certify(
            &f,
            [guess(t)],
            [0.0],
            steps_for(period, lipschitz, harmonics),
        );
        Ok(Point { t, proof })
    };
    let mut points = Vec::new();
    for &t in sweep.values() {
        points.push(run(t)?);
    }
    let mut reach = points
        .iter()
        .filter(|p| p.proof.is_ok())
        .map(|p| p.t)
        .fold(0.0, f64::max);
    let mut t = sweep.values().iter().copied().fold(0.0, f64::max);
    if reach == t {
        while t * 2.0 <= T_CAP {
            t *= 2.0;
            if run(t)?.proof.is_err() {
                break;
            }
            reach = t;
        }
    }
    Ok((points, reach))
}

/// The common figures and requirements of a certified record.
fn record(mut e: Evidence, points: &[Point], reach: f64, size_floor: f64) -> Evidence {
    let mut all_exist = true;
    let mut all_stable = true;
    let mut widest = 0.0f64;
    let mut worst_mu = 0.0f64;
    let mut largest_box = 0.0f64;
    for p in points {
        match &p.proof {
            Ok(o) => {
                let tag = format!("T = {}", crate::error::num(p.t));
                largest_box = largest_box.max(o.box_[0].rad());
                worst_mu = worst_mu.max(o.multiplier_bound);
                all_stable &= o.stable;
                let (lo, hi) = (o.size.inf(), o.size.sup());
                if lo > size_floor {
                    widest = widest.max((hi - lo) / lo);
                }
                e = e
                    .enclosure(format!("sup|x_T| at {tag}"), lo, hi, true)
                    .enclosure(
                        format!("sup|x_T|/T at {tag}"),
                        (o.size / crate::certified::ring::point(p.t)).inf(),
                        (o.size / crate::certified::ring::point(p.t)).sup(),
                        true,
                    )
                    // Interval arithmetic is IEEE-exact, so these round-off-sized radii are
                    // reproducible on every platform: shown, not floored.
                    .detail_with_floor(
                        format!("existence box radius at {tag}"),
                        o.box_[0].rad(),
                        0.0,
                    )
                    .detail(format!("max|μ| upper bound at {tag}"), o.multiplier_bound);
            }
            Err(_) => all_exist = false,
        }
    }
    let span = points.iter().map(|p| p.t).fold(0.0, f64::max)
        / points.iter().map(|p| p.t).fold(f64::INFINITY, f64::min);
    e.figure("T values certified", points.iter().filter(|p| p.proof.is_ok()).count() as f64)
        .figure("span of the T sweep (max/min)", span)
        .figure("largest T certified (a proved lower bound on T*)", reach)
        .figure_with_floor("largest existence-box radius", largest_box, 1e-300)
        .figure("largest max|μ| upper bound", worst_mu)
        .figure_with_floor("widest relative width of the size enclosure", widest, 1e-15)
        .require(
            "a T-periodic orbit exists and is unique in the box x̂ ± r, at every T of the sweep",
            "Krawczyk's operator of P(x) − x maps the box into its interior (validated Taylor integration of the period map and its derivative)",
            all_exist,
        )
        .kind(Kind::Proved)
        .require(
            "max|μ| < 1 at every T of the sweep: the orbit is exponentially stable",
            "‖M^m‖∞ < 1 for the interval monodromy M enclosing DP on the box",
            all_stable && all_exist,
        )
        .kind(Kind::Proved)
        .require(
            "the size enclosures are tight: relative width ≤ 1e-6 wherever sup|x_T| is above its noise floor",
            "the standard of the certified checks: a wide enclosure that proves only a loose bound does not count",
            widest <= 1e-6 && all_exist,
        )
        .kind(Kind::Proved)
}

/// The largest `sup|x_T|/T` upper end over the proofs, and whether every proof has
/// `sup|x_T| < kT` (`k` enclosed as `k_interval`, compared upper end < lower end).
fn against_k(points: &[Point], k: inari::Interval) -> (f64, bool) {
    let mut worst = 0.0f64;
    let mut holds = true;
    for p in points {
        match &p.proof {
            Ok(o) => {
                let bound = k * crate::certified::ring::point(p.t);
                worst = worst.max((o.size / crate::certified::ring::point(p.t)).sup());
                holds &= o.size.sup() < bound.inf();
            }
            Err(_) => holds = false,
        }
    }
    (worst, holds)
}

/// Where the theorem's explicit constants come from.
const CONSTANTS: &str = "the chain of Khalil's Theorem 10.4 (the thesis's proof of Theorem 4.2.1 is a sketch) with its constants evaluated for the example: docs/certified_constants.md";

/// Example 4.1 with `A = 1`: the thesis's bound `|x_T(t)| ≤ AT/2π` (below (4.1)),
/// and the theorem's own `k = 2/π` (`T* = ∞`), proved at each `T` from the upper end
/// of the size enclosure.
pub fn ex_4_1() -> Result<Evidence, Error> {
    let sweep = Sweep::dyadic(2, 8)?;
    let (points, reach) = sweep_and_reach(
        &sweep,
        |t| Ok(Ex41::new(1.0, t)?),
        |t| {
            Ex41 {
                amplitude: 1.0,
                period: t,
            }
            .limit_cycle(0.0)
        },
        1.0,
        1.0,
    )?;
    use crate::certified::ring::point;
    let (worst, holds) = against_k(&points, point(1.0) / inari::Interval::TAU);
    let (_, holds_theorem) = against_k(&points, point(2.0) / inari::Interval::PI);
    let e = Evidence::new(
        "ex-4.1/certified",
        "Example 4.1 (A = 1): at every T of the sweep a unique T-periodic orbit exists, it is exponentially stable, and sup|x_T| ≤ AT/2π",
    );
    Ok(record(e, &points, reach, 1e-9)
        .figure("max over T of sup|x_T|/T (upper end)", worst)
        .figure("k of the theorem's proof (T* = ∞)", 2.0 / PI)
        .figure("conservativeness: k of the proof / max sup|x_T|/T", 2.0 / PI / worst)
        .require(
            "sup_t |x_T(t)| ≤ AT/2π at every T of the sweep",
            "the thesis's bound below (4.1); the upper end of the proved size enclosure against an enclosure of T/2π",
            holds,
        )
        .kind(Kind::Proved)
        .require(
            "sup_t |x_T(t)| ≤ kT with the theorem's k = 2A/π, at every T of the sweep",
            CONSTANTS,
            holds_theorem,
        )
        .kind(Kind::Proved)
        .erratum("E59"))
}

/// Example 4.2.1: `x' = −2x sin²(t/T) + sin(t/T)`, period `2πT`: proved enclosures of
/// `sup|x_T|/T` at each `T`, against the theorem's explicit `k = 7.5944` on
/// `T < T* = 0.131676` (on `|x| ≤ 1`; no `k` is fitted).
pub fn ex_4_2_1() -> Result<Evidence, Error> {
    let sweep = Sweep::dyadic(4, 10)?;
    let (points, reach) = sweep_and_reach(&sweep, |t| Ok(Ex421::new(t)?), |t| t, 2.0, 1.0)?;
    let e = Evidence::new(
        "ex-4.2.1/certified",
        "Example 4.2.1: at every T of the sweep a unique 2πT-periodic orbit exists and is exponentially stable, and sup|x_T| ≤ kT with the k of the theorem's proof",
    );
    // k = 7.5944 rounded up, T* = 0.131676 rounded down (docs/certified_constants.md).
    let (k, t_star) = (7.5945, 0.13167);
    let (worst, holds) = against_k(&points, crate::certified::ring::point(k));
    let below = points.iter().all(|p| p.t < t_star);
    Ok(record(e, &points, reach, 1e-9)
        .figure("max over T of sup|x_T|/T (upper end)", worst)
        .figure("k of the theorem's proof (uniform on T < T*)", k)
        .figure("T* of the theorem's proof", t_star)
        .figure("conservativeness: k of the proof / max sup|x_T|/T", k / worst)
        .require(
            "sup_t |x_T(t)| ≤ kT with the theorem's k = 7.5945, at every T of the sweep (all below its T* = 0.13167)",
            CONSTANTS,
            holds && below,
        )
        .kind(Kind::Proved)
        .erratum("E59"))
}

/// Lemma 4.2.1(iv)'s homogeneous system `x' = −2x sin²(t/T) + x² sin(t/T)`: the orbit
/// is the origin; its box and its size enclosure contain 0.
pub fn homogeneous() -> Result<Evidence, Error> {
    let sweep = Sweep::dyadic(3, 9)?;
    let (points, reach) =
        sweep_and_reach(&sweep, |t| Ok(Ex421::homogeneous(t)?), |_| 0.0, 3.0, 1.0)?;
    let origin = points.iter().all(|p| {
        p.proof
            .as_ref()
            .is_ok_and(|o| o.start[0].contains(0.0) && o.size.inf() == 0.0)
    });
    let e = Evidence::new(
        "lemma-4.2.1/iv/certified",
        "x' = −2x sin²(t/T) + x² sin(t/T): at every T of the sweep the origin is the unique periodic orbit in an explicit box, and it is exponentially stable",
    )
    .reading("system constructed for bullet (iv) (not in the thesis); same f̄ = −x as Example 4.2.1");
    Ok(record(e, &points, reach, 1e-9)
        .require(
            "the unique orbit in the box is the origin (its enclosure contains 0)",
            "f(0, t) = 0: the origin is a periodic orbit, and Krawczyk's uniqueness leaves no other in the box",
            origin,
        )
        .kind(Kind::Proved))
}

/// Example 4.3.1's closed loop `x' = 2(1 − x)² cos²(2πt/T) − 1` (4.18), averaged
/// `x̄' = (1 − x̄)² − 1` with the stable equilibrium 0: Theorem 4.3.1's orbit, proved
/// at each `T` of the sweep; its size is reported as proved `sup|x_T|/T` (no `k` was
/// derived for this example).
pub fn ex_4_3_1() -> Result<Evidence, Error> {
    let sweep = Sweep::dyadic(2, 8)?;
    let (points, reach) = sweep_and_reach(&sweep, |t| Ok(ex431(t)?), |_| 0.0, 4.0, 3.0)?;
    let e = Evidence::new(
        "ex-4.3.1/certified",
        "Example 4.3.1's closed loop (4.18): at every T of the sweep a unique T-periodic orbit exists near the averaged equilibrium 0 and is exponentially stable; sup|x_T|/T is enclosed at each T",
    )
    .reading("the loop's gain is the f64 value of T/2π and ω = 2π/T is enclosed: the proof is about that model");
    Ok(record(e, &points, reach, 1e-9))
}

/// Example 4.3.2's closed loop with the sawtooth stroke, integrated piece by piece
/// (`u̇ = +4v/T`, then `−4v/T`, switching at `T/2`), with the thesis's exact gain
/// `T/(4√2)` enclosed: the real field is `(1 − x)² − 1` on both pieces, the origin is
/// an equilibrium, and Krawczyk's uniqueness makes it the orbit: `x_T ≡ 0`, enclosed.
pub fn ex_4_3_2() -> Result<Evidence, Error> {
    let sweep = Sweep::dyadic(2, 8)?;
    let (points, reach) = sweep_and_reach(&sweep, |t| Ok(Ex432Exact::new(t)?), |_| 0.0, 2.0, 0.0)?;
    let zero = points.iter().all(|p| {
        p.proof
            .as_ref()
            .is_ok_and(|o| o.start[0].contains(0.0) && o.size.inf() == 0.0)
    });
    let e = Evidence::new(
        "ex-4.3.2/certified",
        "Example 4.3.2 (sawtooth stroke): at every T of the sweep the exact closed loop's unique periodic orbit in an explicit box is x_T ≡ 0, and it is exponentially stable",
    )
    .reading("the gain T/(4√2) and 4/T are enclosed (the thesis's exact loop; the f64 loop's rounded gain moves the equilibrium by ~1e-16); the two halves of the period are integrated as separate pieces");
    Ok(record(e, &points, reach, 1e-9)
        .require(
            "the unique orbit in the box is x_T ≡ 0 (its enclosure contains 0, and sup|x_T| has lower end 0)",
            "32(T/(4√2))²/T² = 1 exactly, so f(0, t) = 0 on both pieces: 0 is an orbit, and Krawczyk's uniqueness leaves no other in the box",
            zero,
        )
        .kind(Kind::Proved))
}

/// Example 4.3.3's stabilizing PWM loop (4.26) with the crate's φ⁻¹: its feedback is
/// discontinuous on y = x³ and y = 4x³ and not Lipschitz at the origin (E15), so there is
/// no monodromy to bound. The loop commutes with `(x, y) → (λx, λ³y)`, and
/// `certified::homogeneous` proves `ρ(P^m z) ≤ c ρ(z)` with `c < 1` for the homogeneous
/// norm `ρ = (x⁶ + y²)^{1/6}`, from validated integration of the shape `y/x³` over every
/// arc of the circle `ρ = 1`: the origin is then globally exponentially stable and the
/// only periodic orbit in the plane. `c` is the analogue here of max|μ|.
pub fn ex_4_3_3() -> Result<Evidence, Error> {
    use crate::certified::homogeneous::{
        Contraction, SearchOptions, fold_rates, folds_as_assumed, prove_contraction,
    };
    let sweep = Sweep::dyadic(3, 9)?;
    let attempt = |t: f64, o: SearchOptions| -> Option<Contraction> {
        // m = 1 first; P^m for more periods if one is not enough.
        [1usize, 2, 4, 8]
            .into_iter()
            .filter_map(|m| prove_contraction(t, m, o).ok())
            .find(|c| c.contracts())
    };
    let rates = fold_rates()?;
    let folds_ok = folds_as_assumed(&rates);
    let mut e = Evidence::new(
        "ex-4.3.3/certified",
        "Example 4.3.3's stabilizing PWM loop (4.26): at every T of the sweep the origin is the unique T-periodic orbit in the plane and it is exponentially stable: ρ(P(z)) ≤ c ρ(z) with c < 1, ρ = (x⁶ + y²)^{1/6}",
    )
    .reading("with the crate's φ⁻¹ (branch C for y/x³ < 1, B on [1, 4], A above 4; E15); Floquet multipliers do not exist at the origin (φ⁻¹ is not Lipschitz there), so stability is the contraction c < 1 of the period map in a homogeneous norm; solutions are the Carathéodory solutions of the loop, both continuations followed where a solution starts on a repelling fold");
    for r in &rates {
        let tag = format!(
            "phase {}, κ = {}",
            if r.phase == crate::certified::homogeneous::Phase::First {
                1
            } else {
                2
            },
            crate::error::num(r.fold)
        );
        e = e
            .enclosure(
                format!("shape rate F below the fold ({tag})"),
                r.below.inf(),
                r.below.sup(),
                true,
            )
            .enclosure(
                format!("shape rate F above the fold ({tag})"),
                r.above.inf(),
                r.above.sup(),
                true,
            );
    }
    let mut proved = Vec::new();
    for &t in sweep.values() {
        let c = attempt(t, SearchOptions::sweep(t));
        let tag = format!("T = {}", crate::error::num(t));
        if let Some(c) = &c {
            e = e
                .enclosure(
                    format!("sup over ρ(z) = 1 of ρ(P^m z), m = {}, at {tag}", c.periods),
                    c.factor.inf(),
                    c.factor.sup(),
                    true,
                )
                .enclosure(
                    format!("decay rate −ln(c)/(mT) at {tag}, 1/s"),
                    c.decay_rate().inf(),
                    c.decay_rate().sup(),
                    true,
                );
        }
        proved.push((t, c));
    }
    let all = proved.iter().all(|(_, c)| c.is_some());
    let mut reach = proved
        .iter()
        .filter(|(_, c)| c.is_some())
        .map(|(t, _)| *t)
        .fold(0.0, f64::max);
    let top = sweep.values().iter().copied().fold(0.0, f64::max);
    if reach == top {
        let mut t = top;
        while t * 2.0 <= T_CAP && folds_ok {
            t *= 2.0;
            if attempt(t, SearchOptions::REACH).is_none() {
                break;
            }
            reach = t;
        }
    }
    // The smallest proved margin 1 − c (1 − the upper end of c's enclosure).
    let margin = proved
        .iter()
        .filter_map(|(_, c)| {
            c.as_ref()
                .map(|c| (crate::certified::ring::point(1.0) - c.factor).inf())
        })
        .fold(f64::INFINITY, f64::min);
    let slowest = proved
        .iter()
        .filter_map(|(_, c)| c.as_ref().map(|c| c.decay_rate().inf()))
        .fold(f64::INFINITY, f64::min);
    let most_periods = proved
        .iter()
        .filter_map(|(_, c)| c.as_ref().map(|c| c.periods))
        .max()
        .unwrap_or(0);
    let span = top / sweep.values().iter().copied().fold(f64::INFINITY, f64::min);
    let origin = crate::model::catalogue::Pwm::new(0.0625, 0.75)?
        .inverse(&nalgebra::Vector2::zeros())
        == nalgebra::Vector2::zeros();
    Ok(e
        .figure(
            "T values certified",
            proved.iter().filter(|(_, c)| c.is_some()).count() as f64,
        )
        .figure("span of the T sweep (max/min)", span)
        .figure("largest T certified (a proved lower bound on T*)", reach)
        .figure("smallest proved margin 1 − c over the sweep", margin)
        .figure("smallest proved decay rate −ln(c)/(mT) over the sweep, 1/s", slowest)
        .figure_with_floor("periods m needed (largest over the sweep)", most_periods as f64, 0.0)
        .enclosure("sup|x_T| (every T)", 0.0, 0.0, false)
        .figure_with_floor("existence box radius (the orbit is exactly 0; uniqueness holds in the whole plane)", 0.0, 0.0)
        .require(
            "in each PWM phase the fold y = x³ or y = 4x³ either repels (F⁻ < 0 < F⁺) or is crossed (F⁻, F⁺ of one sign): no fold attracts, so no solution slides",
            "the shape rate F = c(c² − 3κ) at κ = 1, 4 from each side, with the roots of (4.23) enclosed",
            folds_ok,
        )
        .kind(Kind::Proved)
        .require(
            "stability: at every T of the sweep, ρ(P^m z) ≤ c ρ(z) for every z with c < 1 (m periods): the origin is globally exponentially stable",
            PROOF,
            all && folds_ok,
        )
        .kind(Kind::Proved)
        .require(
            "existence and uniqueness: at every T of the sweep the origin is a T-periodic orbit and the only one in the plane (z = P^m z gives ρ(z) ≤ c ρ(z), so z = 0)",
            PROOF,
            all && folds_ok && origin,
        )
        .kind(Kind::Proved)
        .require(
            "size: x_T ≡ 0, so sup|x_T| = 0 ≤ kT for every k: φ⁻¹(0, 0) = (0, 0), u ≡ 0 at the origin",
            "the crate's φ⁻¹ at V = 0 (an identity: shown, not measured)",
            origin,
        )
        .demonstration())
}

/// What Example 4.3.3's stability and uniqueness rest on.
const PROOF: &str = "homogeneity of (4.26) under (x, y) → (λx, λ³y); validated first/second-order integration of the shape y/x³ (charts y/x³ and x/y^{1/3}) over a cover of ρ = 1 by arcs, the exponent ln ρ⁶ integrated along every path (certified::homogeneous)";

/// The ε values of the Example 4.4.1 proofs: those of `lemma-4.4.1/orbit/ex-4.4.1`,
/// whose `T` sweep (2⁻³ … 2⁻⁹) they share.
const EPS: [f64; 3] = [0.01, 0.05, 0.2];

/// Example 4.4.1 (4.42), the two-timescale system `x' = 2z² − 1`,
/// `εz' = −z + (√(ε²+T²)/T)(1 − x) sin(t/T)`: at each point of the (ε, T) grid of
/// Lemma 4.4.1's floating-point check, existence, uniqueness and stability of its
/// `2πT`-periodic orbit, and enclosures of `sup|x_T|` and of
/// `sup|z_T − h_T(l(0), t)|`, `h_T(l(0), t) = sin(t/T − φ)`, `φ = atan(ε/T)`
/// (Lemma 4.4.1: both `≤ kT` with `k` uniform in ε; no `k` was derived, so
/// `sup/T` is reported as a proved figure at each point).
pub fn ex_4_4_1() -> Result<Evidence, Error> {
    use crate::certified::ring::Dual;
    use crate::certified::ring::point;
    use crate::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
    let opts = ShootingOptions::default();
    let sweep = Sweep::dyadic(3, 9)?;
    let (mut proved, mut open, mut all_stable, mut tight) = (0usize, Vec::new(), true, true);
    let (mut worst_mu, mut largest_box) = (0.0f64, 0.0f64);
    let (mut kx, mut kz) = (0.0f64, 0.0f64);
    let mut e = Evidence::new(
        "ex-4.4.1/certified",
        "Example 4.4.1 (4.42): at every (ε, T) of the grid a unique 2πT-periodic orbit exists near the floating-point one and is exponentially stable; sup|x_T|/T and sup|z_T − h_T(l(0),t)|/T are enclosed",
    )
    .reading("the gain √(ε²+T²)/T is the model's f64 value and 1/ε is enclosed: the proof is about that model; h_T(l(0), t) = sin(t/T − φ) with cos φ = T/√(T²+ε²), sin φ = ε/√(T²+ε²) enclosed");
    for &eps in &EPS {
        for &t in sweep.values() {
            let f = Ex441::new(eps, t)?;
            let z0 = f.slow_manifold(0.0, 0.0);
            let guess = find_periodic_orbit(&f, &nalgebra::Vector2::new(0.0, z0), &opts)?;
            let period = 2.0 * PI * t;
            let steps = steps_for(period, 2.0 / eps, 2.0);
            let tag = format!(
                "ε = {}, T = {}",
                crate::error::num(eps),
                crate::error::num(t)
            );
            match certify(&f, [guess.x0[0], guess.x0[1]], [0.0, 0.0], steps) {
                Ok(o) => {
                    proved += 1;
                    all_stable &= o.stable;
                    worst_mu = worst_mu.max(o.multiplier_bound);
                    let r = o.box_[0].rad().max(o.box_[1].rad());
                    largest_box = largest_box.max(r);
                    let (ti, ei) = (point(t), point(eps));
                    let norm = (ti * ti + ei * ei).sqrt();
                    let (cphi, sphi) = (ti / norm, ei / norm);
                    let (cphi, sphi) = (Dual::lift(cphi), Dual::lift(sphi));
                    // z − sin(t/T − φ), sin(θ − φ) = sin θ cos φ − cos θ sin φ.
                    let zdist = o.sup_distance(|p, y| y[1] - (p.s * cphi - p.c * sphi));
                    let xs = o.component_size[0];
                    for (lo, hi) in [(xs.inf(), xs.sup()), (zdist.inf(), zdist.sup())] {
                        if lo > 1e-9 {
                            tight &= (hi - lo) / lo <= 1e-6;
                        }
                    }
                    let (xk, zk) = (xs / ti, zdist / ti);
                    kx = kx.max(xk.sup());
                    kz = kz.max(zk.sup());
                    e = e
                        .enclosure(format!("sup|x_T|/T at {tag}"), xk.inf(), xk.sup(), true)
                        .enclosure(
                            format!("sup|z_T − h_T(l(0),t)|/T at {tag}"),
                            zk.inf(),
                            zk.sup(),
                            true,
                        )
                        .detail(format!("max|μ| upper bound at {tag}"), o.multiplier_bound)
                        .detail_with_floor(format!("existence box radius at {tag}"), r, 0.0);
                }
                Err(_) => open.push(tag),
            }
        }
    }
    let total = EPS.len() * sweep.values().len();
    let mut e = e
        .figure("grid points proved", proved as f64)
        .figure("grid points", total as f64)
        .figure_with_floor("largest existence-box radius", largest_box, 1e-300)
        .figure("largest max|μ| upper bound", worst_mu)
        .figure("max over the grid of sup|x_T|/T (upper end)", kx)
        .figure("max over the grid of sup|z_T − h_T(l(0),t)|/T (upper end)", kz)
        .require(
            "at each grid point: a unique periodic orbit in the box x̂ ± r, with max|μ| < 1",
            "Krawczyk's operator of P(x) − x maps the box into its interior, and ‖M^m‖∞ < 1 for the interval monodromy (validated Taylor integration with Lohner's QR method)",
            all_stable && proved == total,
        )
        .kind(Kind::Proved)
        .require(
            "the size enclosures are tight: relative width ≤ 1e-6 wherever a sup is above its noise floor",
            "the standard of the certified checks: a wide enclosure that proves only a loose bound does not count",
            tight && proved == total,
        )
        .kind(Kind::Proved);
    if !open.is_empty() {
        e = e.not_established(format!(
            "the enclosure does not close at {} of {total} grid points ({})",
            open.len(),
            open.join("; ")
        ));
    }
    Ok(e)
}
