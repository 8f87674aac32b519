//! Example 4.3.3: is φ of (4.22)–(4.23) invertible? (erratum E15)

use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::catalogue::Pwm;
use nalgebra::Vector2;

/// Tolerance on a fold's κ located by bisection: 1000× the bisection's bracket (1e-12),
/// far above the cubic's round-off (the discriminant's sign is decided to a few ε).
const FOLD_TOL: f64 = 1e-9;
/// Tolerance on a jump's size in `s = v₁/V₁`: 300× the Hölder bound `√w/3` of the middle
/// branch at a bracket of width `w = 1e-12` (`κ − 1 = 9(s − 1)² + O(s − 1)³` at the fold).
const JUMP_TOL: f64 = 1e-4;

/// `s = v₁/V₁` of [`Pwm::inverse`] on the path `V = (c, κc³)`.
fn selected_s(pwm: &Pwm, c: f64, kappa: f64) -> f64 {
    pwm.inverse(&Vector2::new(c, kappa * c.powi(3)))[0] / c
}

/// `max(|v₁|, |v₂|)/|V₁| = max(|s|, |3s − 4|)`, the amplitude the tie-break minimizes.
fn amplitude(s: f64) -> f64 {
    s.abs().max((3.0 * s - 4.0).abs())
}

/// Example 4.3.3: is φ of (4.22)–(4.23) invertible (erratum E15)?
///
/// With `s = v₁/V₁` and `κ = V₂/V₁³` (V₁ ≠ 0), `v₂ = 3v₁ − 4V₁` turns (4.23) into
/// `κ = g(s) = −6s³ + 27s² − 36s + 16`, `g' = −18(s − 1)(s − 2)`: `g` falls from +∞ to
/// `g(1) = 1`, rises to `g(2) = 4`, and falls to −∞. So φ has three preimages for
/// `1 < κ < 4` and one otherwise (and one on `V₁ = 0`: `v₁ = (−V₂/6)^{1/3}`): onto,
/// not one-to-one. A continuous right inverse `s(κ)` on an interval is one-to-one, hence
/// monotone, and `g` inverts it, so `g` would be monotone on an interval it maps onto
/// that κ-interval; `g`'s monotone pieces map onto `[1, ∞)`, `[1, 4]` and `(−∞, 4]`, so
/// no continuous inverse exists on any κ-interval reaching below 1 and above 4, and
/// every neighbourhood of the origin holds such a segment `{V₁ = c}` (small `c`).
/// `Pwm::inverse`'s rule (smallest `max(|v₁|, |v₂|)`) picks the middle root on
/// `[1, 4]` (no tie inside: `4 − 3s_a = s_b` only at `s_b = 1` or `16/7 ∉ (1, 2)`), so it
/// jumps at `κ = 1` from `s = 5/2` to `1` and at `κ = 4` from `2` to `1/2`.
pub fn ex_4_3_3_phi_inverse() -> Result<Evidence, Error> {
    let pwm = Pwm::new(1.0, 0.75)?;
    // (i) Preimage counts on both sides of each critical value, on three paths V₁ = c.
    let probes = [
        (-2.0, 1usize),
        (0.5, 1),
        (0.99, 1),
        (1.01, 3),
        (2.5, 3),
        (3.99, 3),
        (4.01, 1),
        (10.0, 1),
    ];
    let paths = [1.0f64, -1.0, 0.1];
    let (mut counts_ok, mut residual) = (true, 0.0f64);
    let mut e = Evidence::new(
        "ex-4.3.3/phi-inverse",
        "φ of (4.22)–(4.23) is not invertible: three preimages for 1 < κ = V₂/V₁³ < 4, one otherwise; no continuous inverse exists near the origin, and Pwm::inverse jumps at κ = 1 and κ = 4, so the feedback (4.26) is discontinuous",
    )
    .erratum("E15");
    for &c in &paths {
        for &(k, n) in &probes {
            let big_v = Vector2::new(c, k * c.powi(3));
            let pre = pwm.preimages(&big_v);
            counts_ok &= pre.len() == n;
            for p in &pre {
                let d = pwm.phi(p) - big_v;
                residual = residual.max((d[0] / c.abs()).abs().max((d[1] / c.abs().powi(3)).abs()));
            }
            if c == 1.0 {
                e = e.detail(format!("real preimages at κ={k}"), pre.len() as f64);
            }
        }
    }
    // V₁ = 0: one preimage, v₁ = (−V₂/6)^{1/3}: |h(0, y)| = (|y|/6)^{1/3}, not Lipschitz at 0.
    let mut axis = 0.0f64;
    for v2 in [-1e6, -1.0, -1e-6, 1e-6, 1.0, 1e6] {
        let big_v = Vector2::new(0.0, v2);
        counts_ok &= pwm.preimages(&big_v).len() == 1;
        let v = pwm.inverse(&big_v);
        let want = (-v2 / 6.0f64).cbrt();
        axis = axis.max(
            ((v[0] - want) / want)
                .abs()
                .max(((v[1] - 3.0 * want) / want).abs()),
        );
    }
    // Homogeneity: φ(λv) = (λV₁, λ³V₂), so φ⁻¹(λV₁, λ³V₂) = λφ⁻¹(V): the closed loop
    // commutes with the dilation (x, y) → (λx, λ³y).
    let mut homog = 0.0f64;
    for &(k, _) in &probes {
        for lambda in [1e-3, 1e3] {
            let v = pwm.inverse(&Vector2::new(1.0, k));
            let w = pwm.inverse(&Vector2::new(lambda, k * lambda.powi(3)));
            homog = homog.max((w / lambda - v).amax() / v.amax());
        }
    }
    // (ii) Scan each path for jumps of s: a continuous branch moves by at most
    // √(h/9) + h/13.5 ≈ 0.011 per step h = 1e-3 (the middle branch is Hölder-½ at
    // the folds), a jump by 3/2.
    let (k_lo, k_hi, n) = (-10.0, 20.0, 30_000usize);
    let mut brackets: Vec<Vec<(f64, f64)>> = Vec::new();
    for &c in &paths {
        let mut found = Vec::new();
        let mut prev = (k_lo, selected_s(&pwm, c, k_lo));
        for i in 1..=n {
            let k = k_lo + (k_hi - k_lo) * i as f64 / n as f64;
            let s = selected_s(&pwm, c, k);
            if (s - prev.1).abs() > 0.1 {
                found.push((prev.0, k));
            }
            prev = (k, s);
        }
        brackets.push(found);
    }
    let jumps_ok = brackets
        .iter()
        .all(|b| b.len() == 2 && b[0].0 <= 1.0 && 1.0 <= b[0].1 && b[1].0 <= 4.0 && 4.0 <= b[1].1);
    for (c, b) in paths.iter().zip(&brackets) {
        e = e.figure(
            format!("jumps of Pwm::inverse on V₁ = {c}, κ ∈ [−10, 20]"),
            b.len() as f64,
        );
    }
    // (iii) Bisect each jump on V₁ = 1 to a bracket of 1e-12.
    let mut folds = Vec::new();
    for &(a, b) in brackets[0].iter().take(2) {
        let (sa, sb) = (selected_s(&pwm, 1.0, a), selected_s(&pwm, 1.0, b));
        let mid = 0.5 * (sa + sb);
        let (mut lo, mut hi) = (a, b);
        while hi - lo > 1e-12 {
            let m = 0.5 * (lo + hi);
            if (selected_s(&pwm, 1.0, m) > mid) == (sa > mid) {
                lo = m;
            } else {
                hi = m;
            }
        }
        folds.push((lo, hi, selected_s(&pwm, 1.0, lo), selected_s(&pwm, 1.0, hi)));
    }
    let fold = |i: usize| {
        folds
            .get(i)
            .copied()
            .unwrap_or((f64::NAN, f64::NAN, f64::NAN, f64::NAN))
    };
    let (l1, h1, s1m, s1p) = fold(0);
    let (l4, h4, s4m, s4p) = fold(1);
    let (k1, k4) = (0.5 * (l1 + h1), 0.5 * (l4 + h4));
    // The one-sided values at the bracket ends sit within √w/3 + w of the fold's
    // (w their distance to the fold): the error of a measured jump size.
    let holder = |lo: f64, hi: f64, k: f64| {
        let w = (lo - k).abs().max((hi - k).abs());
        2.0 * (w.sqrt() / 3.0 + w)
    };
    Ok(e
        .figure("κ of the jump near 1 (bisected to 1e-12)", k1)
        .figure_with_floor("|κ* − 1|", (k1 - 1.0).abs(), 1e-12)
        .figure("s = v₁/V₁ just below κ = 1", s1m)
        .figure("s = v₁/V₁ just above κ = 1", s1p)
        .figure("amplitude max(|v₁|,|v₂|)/|V₁| just below κ = 1", amplitude(s1m))
        .figure("amplitude max(|v₁|,|v₂|)/|V₁| just above κ = 1", amplitude(s1p))
        .figure("κ of the jump near 4 (bisected to 1e-12)", k4)
        .figure_with_floor("|κ* − 4|", (k4 - 4.0).abs(), 1e-12)
        .figure("s = v₁/V₁ just below κ = 4", s4m)
        .figure("s = v₁/V₁ just above κ = 4", s4p)
        .figure("amplitude max(|v₁|,|v₂|)/|V₁| just below κ = 4", amplitude(s4m))
        .figure("amplitude max(|v₁|,|v₂|)/|V₁| just above κ = 4", amplitude(s4p))
        .figure("|φ⁻¹(0, −y)|/|y| at y = 1e-6 (= (6y²)^{−1/3})", pwm.inverse(&Vector2::new(0.0, -1e-6))[0] / 1e-6)
        .figure_with_floor("max relative |φ(v) − V| over the preimages", residual, 1e-13)
        .figure_with_floor("max relative |φ⁻¹(0, V₂) − (−V₂/6)^{1/3}(1, 3)|", axis, 1e-13)
        .figure_with_floor("max relative |φ⁻¹(λV₁, λ³V₂)/λ − φ⁻¹(V)|, λ = 1e±3", homog, 1e-12)
        .require(
            "3 real preimages for κ ∈ {1.01, 2.5, 3.99}, 1 for κ ∈ {−2, 0.5, 0.99, 4.01, 10} and on V₁ = 0, on V₁ = 1, −1, 0.1",
            "the cubic κ = g(s) = −6s³ + 27s² − 36s + 16 of (4.22)–(4.23): critical values g(1) = 1, g(2) = 4",
            counts_ok,
        )
        .demonstration()
        .at_most(
            "every preimage maps back: relative |φ(v) − V| ≤ 1e-12, and φ⁻¹(0, V₂) = (−V₂/6)^{1/3}(1, 3), and φ⁻¹ commutes with (V₁, V₂) → (λV₁, λ³V₂), to 1e-12",
            "Newton-polished cubic roots: round-off",
            residual.max(axis).max(homog),
            1e-12,
        )
        .demonstration()
        .require(
            "Pwm::inverse jumps exactly twice on each path V₁ = c ∈ {1, −1, 0.1}, κ ∈ [−10, 20] (steps 1e-3), once across κ = 1 and once across κ = 4",
            "no continuous inverse: a continuous right inverse of g on a κ-interval is monotone, and g maps none of its monotone pieces onto an interval reaching below 1 and above 4",
            jumps_ok,
        )
        .demonstration()
        .within(
            format!("the jump near 1 lies at κ = 1 to {FOLD_TOL:e}"),
            "closed form: the fold g(1) = 1 (double root s = 1, simple root 5/2)",
            k1,
            1.0,
            FOLD_TOL,
        )
        .error(0.5 * (h1 - l1) + 64.0 * f64::EPSILON, "half the bisection's bracket, plus the cubic's round-off")
        .within(
            format!("the jump near 4 lies at κ = 4 to {FOLD_TOL:e}"),
            "closed form: the fold g(2) = 4 (double root s = 2, simple root 1/2)",
            k4,
            4.0,
            FOLD_TOL,
        )
        .error(0.5 * (h4 - l4) + 256.0 * f64::EPSILON, "half the bisection's bracket, plus the cubic's round-off")
        .within(
            format!("the jump at κ = 1 is Δs = −3/2 (s: 5/2 → 1; Δv = (−1.5, −4.5)V₁) to {JUMP_TOL:e}"),
            "closed form: the simple root 5/2 below the fold, the double root 1 above it",
            s1p - s1m,
            -1.5,
            JUMP_TOL,
        )
        .error(holder(l1, h1, 1.0), "the one-sided values at the bracket ends: 2(√w/3 + w), w their distance to the fold")
        .within(
            format!("the jump at κ = 4 is Δs = −3/2 (s: 2 → 1/2) to {JUMP_TOL:e}"),
            "closed form: the double root 2 below the fold, the simple root 1/2 above it",
            s4p - s4m,
            -1.5,
            JUMP_TOL,
        )
        .error(holder(l4, h4, 4.0), "the one-sided values at the bracket ends: 2(√w/3 + w), w their distance to the fold")
        .reading("φ⁻¹ = Pwm::inverse (smallest max(|v₁|, |v₂|)), duty 0.75"))
}
