//! The affine map (5.16)–(5.18): the fit and its quality, the fitted `W` entry by
//! entry against the printed (5.17), five controllable degrees of freedom, and the
//! sensitivity of `W` to the parameters the thesis does not state.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::map::{
    SEED, decoupling, fit_map, jacobian_at_zero, normalized, printed_w, singular_values,
};
use crate::mfi::morphology::Morphology;
use crate::mfi::scenario::{MAP_SAMPLES, fitted_map};

/// (5.16)–(5.18): the fitted map, its quality, the printed W, five degrees of freedom.
pub fn wrench_map() -> Result<Vec<Evidence>, Error> {
    let m = Morphology::blowfly()?;
    let fit = fitted_map(&m)?;
    let (w0, j) = jacobian_at_zero(&m)?;
    let wn = normalized(&m, &fit.w);
    let jn = normalized(&m, &j);
    let pw = printed_w();
    let mut out = Vec::new();
    let names = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];
    let params = ["γ_r", "γ_l", "β_r", "β_l", "ρ_r", "ρ_l"];
    let mut e = Evidence::new(
        "eq-5.16/fit",
        "the affine map w̄(v) ≈ w₀ + Wv fitted on 200 random v in ‖v‖∞ ≤ 1 (seed 517) explains the controlled rows (R² ≥ 0.95)",
    )
    .figure("w₀_z/f₀ (fit)", fit.w0[2] / m.f0())
    .figure("w̄(0)_z/f₀ (exact)", w0[2] / m.f0());
    let mut r2_reqs = Vec::new();
    for (i, name) in names.iter().enumerate() {
        e = e.figure(format!("R² {name}"), fit.r_squared[i]);
        let unit = if i < 3 { m.f0() } else { m.tau0() };
        e = e.figure(
            format!("max residual {}/unit", names[i]),
            fit.max_residual[i] / unit,
        );
        if i != 1 {
            r2_reqs.push((*name, fit.r_squared[i]));
        }
    }
    let dev = (wn - jn).amax();
    let mut e = e.figure("max |W_fit − ∂w̄/∂v(0)| (units f₀, τ₀)", dev);
    for (name, r2) in r2_reqs {
        e = e
            .at_least(
                format!("R² ≥ 0.95 on {name}"),
                "Figure 5.3: 'quite accurate' in the unit box; 0.95 is this crate's reading of 'quite accurate', chosen: a regression lock",
                r2,
                0.95,
            )
            .regression();
    }
    out.push(
        e.below(
            "w̄(0) = mg ẑ to 1e-9",
            "wing area balanced (Morphology::balanced): solved to hold",
            (w0[2] / m.f0() - 1.0).abs(),
            1e-9,
        )
        .demonstration(),
    );
    // Entry by entry against (5.17).
    let mut e = Evidence::new(
        "eq-5.17/W",
        "the fitted W (units f₀, τ₀) against the printed (5.17): sparsity, signs and sizes of the printed non-zero entries",
    )
    .erratum("E10")
    .reading("stroke angle measured toward the tail (see Morphology); φ toward the head flips the f_x, τ_y(ρ), τ_z and β-τ_x signs");
    let mut disagreements = Vec::new();
    for i in 0..6 {
        let row_max = (0..6).map(|c| wn[(i, c)].abs()).fold(0.0, f64::max);
        for c in 0..6 {
            e = e.figure(format!("W[{},{}] fitted", names[i], params[c]), wn[(i, c)]);
            let (fit_v, pr_v) = (wn[(i, c)], pw[(i, c)]);
            let negligible = fit_v.abs() < 0.2 * row_max;
            if pr_v != 0.0 {
                e = e.figure_with_floor(
                    format!("W[{},{}] printed", names[i], params[c]),
                    pr_v,
                    0.0,
                );
                if negligible {
                    disagreements.push(format!(
                        "{}/{}: printed {pr_v}, fitted negligible",
                        names[i], params[c]
                    ));
                } else if fit_v.signum() != pr_v.signum() {
                    disagreements.push(format!("{}/{}: sign", names[i], params[c]));
                } else if !(0.5..=2.0).contains(&(fit_v / pr_v)) {
                    disagreements.push(format!("{}/{}: size", names[i], params[c]));
                }
            } else if i != 1 && !negligible {
                disagreements.push(format!(
                    "{}/{}: printed 0, fitted not negligible",
                    names[i], params[c]
                ));
            }
        }
    }
    // The disagreements documented in docs/errata.md, E10. Any other (or fewer) fails:
    // a changed model must be reviewed against the print again.
    let expected = [
        "f_z/γ_r: sign",
        "f_z/γ_l: sign",
        "τ_y/γ_r: printed 0, fitted not negligible",
        "τ_y/γ_l: printed 0, fitted not negligible",
        "τ_y/β_r: printed 0.01, fitted negligible",
        "τ_y/β_l: printed -0.01, fitted negligible",
    ];
    let agree = disagreements.len() == expected.len()
        && expected
            .iter()
            .all(|x| disagreements.iter().any(|d| d == x));
    let mut e = e.figure("disagreements with the print", disagreements.len() as f64);
    for (k, d) in disagreements.iter().enumerate() {
        e = e.reading(format!("disagreement {}: {d}", k + 1));
    }
    out.push(
        e.require(
            "the fitted W disagrees with (5.17) exactly in the six entries of E10 (sign, size within 2×, negligible = below 0.2 × row max)",
            "the measurement decides; E10 documents each disagreement: a lock on the set found, reviewed against the print",
            agree,
        )
        .regression(),
    );
    // The 5-DOF claim.
    let s = singular_values(&wn)?;
    let (t, res, lateral) = decoupling(&wn)?;
    let mut e = Evidence::new(
        "eq-5.18/five-dof",
        "W has five significant singular values; T ∈ R^{6×5} with WT = [e₁ e₃ e₄ e₅ e₆] exists, so forward and vertical force and the three torques are independently controllable; the lateral force is not",
    );
    for (k, sv) in s.iter().enumerate() {
        e = e.figure(format!("singular value {} of W (f₀, τ₀ units)", k + 1), *sv);
    }
    out.push(
        e.figure_with_floor("max |WT − E| on the five rows", res, 1e-12)
            .figure("max |lateral force per unit ṽ| (units f₀)", lateral.amax())
            .figure("max |T| entry", t.amax())
            .at_least(
                "σ₅/σ₁ ≥ 0.1",
                "five significant singular values (rank 5 at the 1 % level, (5.18)); the levels are chosen: (5.18) itself is WT = E below",
                s[4] / s[0],
                0.1,
            )
            .regression()
            .at_most(
                "σ₆/σ₁ ≤ 0.01",
                "the sixth is negligible: rank 5 at the 1 % level, (5.18); 1 % a chosen level",
                s[5] / s[0],
                0.01,
            )
            .regression()
            .at_most(
                "WT = E on the five controlled rows to 1e-10",
                "(5.18): a right inverse exists only if the five rows have rank 5",
                res,
                1e-10,
            )
            .error(1e-13, "round-off: cond(W₅)·‖T‖·n·ε ≈ 3e-14, factor 3"),
    );
    Ok(out)
}

/// The variants of the unstated assumptions that [`sensitivity`] refits the map on:
/// r̂₂ and ĉ at the ends of the thesis's ranges (§3.3.1), hinges 1 mm above the centre
/// of mass, the stroke plane tilted 10°. Each is `base` with one field changed (the
/// caller re-balances the wing area).
pub fn sensitivity_variants(base: &Morphology) -> [(&'static str, Morphology); 7] {
    let base = *base;
    [
        ("baseline", base),
        (
            "r̂₂ = 0.6",
            Morphology {
                r2_hat: 0.6,
                ..base
            },
        ),
        (
            "r̂₂ = 0.7",
            Morphology {
                r2_hat: 0.7,
                ..base
            },
        ),
        ("ĉ = 0.5", Morphology { c_hat: 0.5, ..base }),
        (
            "ĉ = 0.75",
            Morphology {
                c_hat: 0.75,
                ..base
            },
        ),
        (
            "hinges 1 mm above the CoM",
            Morphology {
                stroke_plane_origin: [0.0, 0.0, 1e-3],
                ..base
            },
        ),
        (
            "stroke plane tilted 10°",
            Morphology {
                stroke_plane_tilt: 10f64.to_radians(),
                ..base
            },
        ),
    ]
}

/// `(row, column, name)` of the entries of `W` that carry the map (5.17), the ones
/// [`sensitivity`] follows.
pub const SENSITIVITY_ENTRIES: [(usize, usize, &str); 6] = [
    (0, 2, "f_x/β_r"),
    (2, 0, "f_z/γ_r"),
    (3, 0, "τ_x/γ_r"),
    (4, 4, "τ_y/ρ_r"),
    (4, 0, "τ_y/γ_r"),
    (5, 2, "τ_z/β_r"),
];

/// How the dominant entries of `W` depend on the assumptions the thesis does not state.
pub fn sensitivity() -> Result<Evidence, Error> {
    let base = Morphology::blowfly()?;
    let variants = sensitivity_variants(&base);
    let entries = SENSITIVITY_ENTRIES;
    let mut e = Evidence::new(
        "eq-5.17/sensitivity",
        "the dominant entries of W keep their signs, and change size by under 10 % (the largest relative change is a figure; the torques scale with r̂₂), across the unstated assumptions (r̂₂, ĉ, hinge offset, stroke-plane tilt)",
    );
    let mut base_signs = [0.0f64; 6];
    let mut base_values = [0.0f64; 6];
    // The largest |entry/baseline − 1| over the variants and entries.
    let mut largest_change = 0.0f64;
    // The smallest entry times the baseline's sign over all variants: > 0 iff every
    // sign is kept.
    let mut least_signed = f64::INFINITY;
    for (k, (name, m)) in variants.iter().enumerate() {
        let m = m.balanced()?;
        let w = normalized(&m, &fitted_map(&m)?.w);
        for (j, (r, c, label)) in entries.iter().enumerate() {
            e = e.figure(format!("{label} ({name})"), w[(*r, *c)]);
            if k == 0 {
                base_signs[j] = w[(*r, *c)].signum();
                base_values[j] = w[(*r, *c)];
            }
            largest_change = largest_change.max((w[(*r, *c)] / base_values[j] - 1.0).abs());
            least_signed = least_signed.min(base_signs[j] * w[(*r, *c)]);
        }
    }
    let base_fit = fitted_map(&variants[0].1.balanced()?)?;
    let base_other = fit_map(&variants[0].1.balanced()?, MAP_SAMPLES, SEED + 1)?;
    let entry_err = entries
        .iter()
        .map(|(r, c, _)| {
            (normalized(&base, &base_fit.w)[(*r, *c)] - normalized(&base, &base_other.w)[(*r, *c)])
                .abs()
        })
        .fold(0.0, f64::max);
    Ok(e.figure("least entry × its baseline sign over the variants", least_signed)
    .figure("largest relative change of a dominant entry over the variants", largest_change)
    .above(
        "every dominant entry keeps its sign in every variant",
        "the reading of (5.17) must not hang on an unstated parameter",
        least_signed,
        0.0,
    )
    .error(entry_err, "the fit's sampling error of the entries: baseline fit vs another 200 samples (seed 518)")
    .reading("wing area re-balanced (w̄(0) = mg ẑ) for each variant; forces in f₀ do not depend on r̂₂ once balanced (U ∝ r̂₂ and A_w absorbs it), torques in τ₀ scale with r̂₂"))
}

/// The maximum-chord variants of [`sensitivity_cmax`]: `c_max/(A_w/R)` at 1.0 (a
/// rectangular wing, the least the ratio can be), 4/π (an elliptic planform) and 1.5
/// (the parabolic chord `6x(1 − x)`, the ratio of a beta-shaped chord with its peak at
/// mid-span), and the products `ĉ·c_max` at both ends of the thesis's ĉ = 0.5–0.75 (§3.3.1)
/// combined with the ratio's ends. (3.8) uses only `ĉ·c_max`, so these span it from
/// 0.667× to 1.5× the baseline's `0.6 × 1.25`.
pub fn cmax_variants(base: &Morphology) -> [(&'static str, Morphology); 6] {
    let base = *base;
    let with = |c_hat: f64, ratio: f64| Morphology {
        c_hat,
        max_chord_ratio: ratio,
        ..base
    };
    [
        ("baseline", base),
        ("c_max = 1.0 A_w/R", with(base.c_hat, 1.0)),
        (
            "c_max = 4/π A_w/R",
            with(base.c_hat, 4.0 / std::f64::consts::PI),
        ),
        ("c_max = 1.5 A_w/R", with(base.c_hat, 1.5)),
        ("ĉ = 0.5, c_max = 1.0 A_w/R", with(0.5, 1.0)),
        ("ĉ = 0.75, c_max = 1.5 A_w/R", with(0.75, 1.5)),
    ]
}

/// `eq-5.17/sensitivity-cmax`: the map (5.16)–(5.17) and the hover design (5.21)–(5.23)
/// against the unstated maximum chord `c_max` (the rotational force (3.8) scales with
/// `ĉ·c_max`). Entries in `f₀ = mg`, `τ₀ = mgR`; rates in 1/s; multipliers per wingbeat.
pub fn sensitivity_cmax() -> Result<Evidence, Error> {
    use crate::mfi::control::HoverWeights;
    use crate::mfi::scenario::HoverScenario;
    let base = Morphology::blowfly()?;
    let mut e = Evidence::new(
        "eq-5.17/sensitivity-cmax",
        "the map (5.17) and the hover design (5.21)–(5.23) against the unstated maximum chord: over c_max = 1.0–1.5 A_w/R and ĉ·c_max from 0.67× to 1.5× the baseline, every dominant entry keeps its sign, and the hover orbit of the exact loop stays exponentially stable",
    )
    .reading("wing area re-balanced (w̄(0) = mg ẑ) for each variant, map refitted (200 samples, seed 517), K_h redesigned with the default Bryson weights; entries of W in f₀, τ₀ = mgR; the exact loop's periodic orbit by shooting from the origin and its Floquet multipliers with their error (as fig-5.5/hover-orbit); relative changes against the baseline");
    let mut base_w = None;
    let mut base_k = None;
    let (mut least_signed, mut largest_dominant, mut largest_any) = (f64::INFINITY, 0.0f64, 0.0f64);
    let (mut worst_rho, mut worst_rho_err) = (0.0f64, 0.0f64);
    for (name, m) in cmax_variants(&base) {
        let m = m.balanced()?;
        let s = HoverScenario::new(m, HoverWeights::default())?;
        let w = normalized(&m, &s.fit.w);
        let (w_ref, k_ref) = match (base_w, base_k) {
            (Some(w0), Some(k0)) => (w0, k0),
            _ => {
                base_w = Some(w);
                base_k = Some(s.design.k);
                (w, s.design.k)
            }
        };
        for (r, c, label) in SENSITIVITY_ENTRIES {
            e = e.figure(format!("{label} ({name})"), w[(r, c)]);
        }
        // Over the printed non-zero entries: signs against the print, relative change.
        let mut dominant = 0.0f64;
        for i in [0usize, 2, 3, 4, 5] {
            let row_max = (0..6).map(|j| w_ref[(i, j)].abs()).fold(0.0, f64::max);
            for j in 0..6 {
                if w_ref[(i, j)].abs() >= 0.2 * row_max {
                    least_signed = least_signed.min(w_ref[(i, j)].signum() * w[(i, j)]);
                    dominant = dominant.max((w[(i, j)] / w_ref[(i, j)] - 1.0).abs());
                }
            }
        }
        let any = (w - w_ref).amax();
        largest_dominant = largest_dominant.max(dominant);
        largest_any = largest_any.max(any);
        let (orbit, rho) = s.hover_orbit()?;
        worst_rho = worst_rho.max(rho.value);
        worst_rho_err = worst_rho_err.max(rho.error);
        let mean = orbit.mean();
        e = e
            .figure(format!("wing area A_w, mm² ({name})"), m.wing_area * 1e6)
            .figure(
                format!("largest relative change of a dominant entry ({name})"),
                dominant,
            )
            .figure(format!("max |ΔW| over all 36 entries ({name})"), any)
            .figure(
                format!("closed-loop bandwidth, rad/s ({name})"),
                s.design.bandwidth(),
            )
            .figure(
                format!("slowest closed-loop rate, 1/s ({name})"),
                s.design.slowest_rate(),
            )
            .figure(
                format!("‖ΔK_h‖∞/‖K_h‖∞ against the baseline ({name})"),
                (s.design.k - k_ref).amax() / k_ref.amax(),
            )
            .figure(
                format!("max |μ| of the exact hover orbit ({name})"),
                rho.value,
            )
            .figure(
                format!("mean position offset of the orbit, m ({name})"),
                nalgebra::Vector3::new(mean[0], mean[1], mean[2]).norm(),
            )
            .diagnostic(format!("error of max |μ| ({name})"), rho.error);
    }
    // The sampling error of an entry: the baseline fit against another 200 samples.
    let b = base.balanced()?;
    let w1 = normalized(&b, &fitted_map(&b)?.w);
    let w2 = normalized(&b, &fit_map(&b, MAP_SAMPLES, SEED + 1)?.w);
    let entry_err = (w1 - w2).amax();
    Ok(e
        .figure("least dominant entry × its baseline sign over the variants", least_signed)
        .figure("largest relative change of a dominant entry over the variants", largest_dominant)
        .figure("max |ΔW| over all entries and variants", largest_any)
        .figure("largest max |μ| over the variants", worst_rho)
        .above(
            "every dominant entry of W (≥ 0.2 × its row's largest, as eq-5.17/W) keeps its sign in every c_max variant",
            "§5.5 ¶2: the method 'is not critically bound to the aerodynamic model'; the reading of (5.17) must not hang on an unstated parameter",
            least_signed,
            0.0,
        )
        .error(entry_err, "the fit's sampling error of an entry: baseline fit vs another 200 samples (seed 518), largest over the 36 entries")
        .below(
            "max |μ| < 1 for the exact hover orbit in every c_max variant",
            "Theorem 4.3.1 with the redesigned K_h (as fig-5.5/hover-orbit)",
            worst_rho,
            1.0,
        )
        .error(worst_rho_err, crate::theorems::flight_control::hover::RHO_ERROR))
}

/// The largest `e_kᵀ W v` over `‖v‖∞ ≤ 1` with the rows `held` of `W v` at zero, when
/// their null space is one- or two-dimensional: the reach of component `k` commanded
/// independently of the `held` ones. A linear programme in the null-space coordinates
/// `a` (`v = N a`), solved at the vertices of the polygon `|N a|∞ ≤ 1`.
fn independent_reach(w: &nalgebra::SMatrix<f64, 6, 6>, k: usize, held: &[usize]) -> f64 {
    use nalgebra::{DMatrix, SVector};
    let rows = DMatrix::from_fn(held.len(), 6, |i, j| w[(held[i], j)]);
    // The null space from the SVD of the held rows padded to 6×6 (zero rows add no constraint).
    let mut padded = DMatrix::<f64>::zeros(6, 6);
    padded.rows_mut(0, held.len()).copy_from(&rows);
    let svd = padded.svd(true, true);
    let v_t = match svd.v_t {
        Some(v) => v,
        None => return f64::NAN,
    };
    let scale = svd.singular_values.max().max(f64::MIN_POSITIVE);
    let mut order: Vec<usize> = (0..6).collect();
    order.sort_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]));
    let dim = order
        .iter()
        .filter(|&&i| svd.singular_values[i] <= 1e-12 * scale)
        .count()
        .max(6 - held.len());
    let basis: Vec<SVector<f64, 6>> = order[..dim]
        .iter()
        .map(|&i| SVector::<f64, 6>::from_fn(|j, _| v_t[(i, j)]))
        .collect();
    let gain = |v: &SVector<f64, 6>| (w.row(k) * v)[0];
    match basis.len() {
        1 => gain(&basis[0]).abs() / basis[0].amax(),
        2 => {
            // Vertices: pairs of active constraints (N a)_i = ±1, (N a)_j = ±1.
            let (b0, b1) = (&basis[0], &basis[1]);
            let mut best = 0.0f64;
            for i in 0..6 {
                for j in (i + 1)..6 {
                    let det = b0[i] * b1[j] - b0[j] * b1[i];
                    if det.abs() < 1e-12 {
                        continue;
                    }
                    for (si, sj) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                        let a0 = (si * b1[j] - sj * b1[i]) / det;
                        let a1 = (b0[i] * sj - b0[j] * si) / det;
                        let v = b0 * a0 + b1 * a1;
                        if v.amax() <= 1.0 + 1e-9 {
                            best = best.max(gain(&v).abs());
                        }
                    }
                }
            }
            best
        }
        _ => f64::NAN,
    }
}

/// The five controlled rows of `W`: f_x, f_z, τ_x, τ_y, τ_z.
const CONTROLLED: [usize; 5] = [0, 2, 3, 4, 5];

/// The independent reaches of a map over `‖v‖∞ ≤ 1` ([`independent_reach`]): the lateral
/// force's with the five controlled components held at zero, and each controlled
/// component's with the other four held (the lateral force free), in the order of
/// [`CONTROLLED`].
fn axis_reaches(w: &nalgebra::SMatrix<f64, 6, 6>) -> (f64, Vec<f64>) {
    let lateral = independent_reach(w, 1, &CONTROLLED);
    let others = CONTROLLED
        .iter()
        .map(|&k| {
            let held: Vec<usize> = CONTROLLED.iter().copied().filter(|&i| i != k).collect();
            independent_reach(w, k, &held)
        })
        .collect();
    (lateral, others)
}

/// §5.4.2: large yaw torque or forward thrust "could be obtained easily by changing the
/// angle of attack, as shown in map (5.17) where it is possible to generate comparable
/// torques or forces along any axis, except along the y-axis". On the printed (5.17) and
/// on the fitted map, units `f₀`, `mgR`: each component's independent reach over
/// `‖v‖∞ ≤ 1` ([`axis_reaches`]); "comparable" read as within a factor 10 of each other
/// (the same order of magnitude), "except y" as the lateral reach below 0.2 of the
/// weakest (E10's "negligible", as `sec-5.1/lateral-force`), "by changing the angle of
/// attack" as the rotation-timing columns `β` (§5.1: `g_β` sets the timing of rotation,
/// so the angle of attack on each half-stroke) carrying most of the `f_x` and `τ_z` rows.
pub fn comparable_reach() -> Result<Evidence, Error> {
    let m = Morphology::blowfly()?;
    let names = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];
    let wn = normalized(&m, &fitted_map(&m)?.w);
    let wo = normalized(&m, &fit_map(&m, MAP_SAMPLES, SEED + 1)?.w);
    let spread = |r: &[f64]| {
        let (lo, hi) = r
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        hi / lo
    };
    let beta_share = |w: &nalgebra::SMatrix<f64, 6, 6>, row: usize| {
        let all: f64 = (0..6).map(|j| w[(row, j)].abs()).sum();
        (w[(row, 2)].abs() + w[(row, 3)].abs()) / all
    };
    let mut e = Evidence::new(
        "sec-5.4.2/comparable-reach",
        "§5.4.2: with the 2-DOF wing, map (5.17) generates comparable torques and forces along every axis but y (each component's independent reach within a factor 10 of the others', the lateral one below 0.2 of the weakest), forward thrust and yaw torque by the angle of attack (the β columns carry most of the f_x and τ_z rows)",
    )
    .reading("reach of a component = max of that component of W v over ‖v‖∞ ≤ 1 with the other controlled components held at zero (an exact linear programme on the map, as sec-5.1/lateral-force); the printed (5.17) (its f_y row is zero) and the map fitted on 200 samples (seed 517); 'comparable' = within a factor 10 (one order of magnitude), a reading: the thesis gives no level; 'changing the angle of attack' = the β columns (g_β, the timing of rotation, §5.1)");
    let mut worst_spread = 0.0f64;
    let mut worst_lateral = 0.0f64;
    let mut least_beta = f64::INFINITY;
    let mut spread_err = 0.0f64;
    let (_, others_o) = axis_reaches(&wo);
    for (label, w) in [("printed (5.17)", printed_w()), ("fitted", wn)] {
        let (lat, others) = axis_reaches(&w);
        for (k, r) in CONTROLLED.iter().zip(&others) {
            e = e.figure(format!("reach of {} ({label})", names[*k]), *r);
        }
        let lo = others.iter().copied().fold(f64::INFINITY, f64::min);
        let sp = spread(&others);
        let betas = [beta_share(&w, 0), beta_share(&w, 5)];
        e = e
            .figure_with_floor(format!("reach of f_y ({label})"), lat, 1e-12)
            .figure(
                format!("largest reach over the smallest, five controlled ({label})"),
                sp,
            )
            .figure_with_floor(
                format!("f_y reach over the weakest other's ({label})"),
                lat / lo,
                1e-12,
            )
            .figure(
                format!("share of the f_x row in the β columns ({label})"),
                betas[0],
            )
            .figure(
                format!("share of the τ_z row in the β columns ({label})"),
                betas[1],
            );
        worst_spread = worst_spread.max(sp);
        worst_lateral = worst_lateral.max(lat / lo);
        least_beta = least_beta.min(betas[0].min(betas[1]));
        if label == "fitted" {
            spread_err = (sp - spread(&others_o)).abs();
        }
    }
    let beta_err = (beta_share(&wn, 0) - beta_share(&wo, 0))
        .abs()
        .max((beta_share(&wn, 5) - beta_share(&wo, 5)).abs());
    let (lat_o, _) = axis_reaches(&wo);
    let lat_err = (lat_o / others_o.iter().copied().fold(f64::INFINITY, f64::min)
        - axis_reaches(&wn).0
            / axis_reaches(&wn)
                .1
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min))
    .abs();
    Ok(e
        .at_most(
            "comparable along every controlled axis: the largest independent reach ≤ 10 × the smallest, printed and fitted",
            "§5.4.2 'comparable torques or forces along any axis', read as one order of magnitude",
            worst_spread,
            10.0,
        )
        .error(spread_err, "the fit's sampling: seed 517 against 518 (the printed map has none)")
        .below(
            "except y: the lateral force's independent reach < 0.2 of the weakest controlled component's, printed and fitted",
            "§5.4.2 'except along the y-axis'; 0.2 as sec-5.1/lateral-force (E10's 'negligible')",
            worst_lateral,
            0.2,
        )
        .error(lat_err, "the fit's sampling: seed 517 against 518")
        .above(
            "the β (rotation-timing) columns carry more than half of the f_x and τ_z rows, printed and fitted",
            "§5.4.2 'large yaw torque or forward thrust could be obtained easily by changing the angle of attack'",
            least_beta,
            0.5,
        )
        .error(beta_err, "the fit's sampling: seed 517 against 518"))
}

/// §5.1: "Only the lateral component of the wrench cannot be controlled, as one would
/// expect since aerodynamic forces are almost perpendicular to the y-axis of the body
/// frame." Read on the fitted map (5.16), units `f₀`, `mgR`: the lateral force's reach when
/// commanded with the five other components held at hover, against the smallest such
/// reach of the five (each with the other four held, the lateral force free). "Cannot" is
/// read as below 0.2 of it, E10's level for "negligible". The reason given is then
/// measured per wing along the hover stroke.
pub fn lateral_force() -> Result<Evidence, Error> {
    use crate::mfi::aero::{Side, wing_force};
    use crate::mfi::kinematics::{WingParams, wing_state};
    use nalgebra::Vector3;
    let m = Morphology::blowfly()?;
    let controlled = CONTROLLED;
    let names = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];
    let reaches = axis_reaches;
    let wn = normalized(&m, &fitted_map(&m)?.w);
    let wo = normalized(&m, &fit_map(&m, MAP_SAMPLES, SEED + 1)?.w);
    let (lat, others) = reaches(&wn);
    let (lat_o, others_o) = reaches(&wo);
    let (min_i, min_other) =
        others
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |a, (i, r)| if r < a.1 { (i, r) } else { a },
            );
    let ratio = lat / min_other;
    let ratio_o = lat_o / others_o[min_i];
    // Per wing along the hover stroke (v = 0, body at rest): the lateral share of the force.
    let period = m.period();
    let (mut max_share, mut int_y, mut int_f, mut net_y) = (0.0f64, 0.0, 0.0, 0.0f64);
    let n = 2000;
    for i in 0..n {
        let t = period * (i as f64 + 0.5) / n as f64;
        let w = wing_state(t, period, &WingParams::default());
        let fr = wing_force(&m, Side::Right, &w, &Vector3::zeros()).force;
        let fl = wing_force(&m, Side::Left, &w, &Vector3::zeros()).force;
        if fr.norm() > 0.0 {
            max_share = max_share.max(fr[1].abs() / fr.norm());
        }
        int_y += fr[1].abs();
        int_f += fr.norm();
        net_y = net_y.max((fr[1] + fl[1]).abs() / m.f0());
    }
    let mut e = Evidence::new(
        "sec-5.1/lateral-force",
        "on the fitted map, the lateral force commanded independently of the five other components reaches less than 0.2 of the weakest of them: only it cannot be controlled; each wing's force is not almost perpendicular to y along the stroke, the wings' lateral forces cancel",
    )
    .figure("independent reach of f_y (the five others held), f₀", lat);
    for (k, r) in controlled.iter().zip(&others) {
        e = e.figure(
            format!(
                "independent reach of {} (four others held, f_y free)",
                names[*k]
            ),
            *r,
        );
    }
    Ok(e
        .figure("f_y reach over the weakest other's", ratio)
        .figure("the same, map fitted on seed 518", ratio_o)
        .figure("one wing, hover stroke: max |F_y|/|F|", max_share)
        .figure("one wing, hover stroke: ∫|F_y| dt / ∫|F| dt", int_y / int_f)
        .figure_with_floor("both wings, hover stroke: max |F_y,r + F_y,l|/f₀", net_y, 1e-12)
        .below("the lateral force's independent reach < 0.2 of the weakest controlled component's", "'cannot be controlled' read as negligible at E10's level (0.2) against the five controlled components (§5.1)", ratio, 0.2)
        .error((ratio - ratio_o).abs(), "the fit's sampling: seed 517 against 518")
        .above("one wing's force leans > 45° toward y somewhere on the stroke", "the literal reason ('almost perpendicular to the y-axis') must be seen to fail per wing: the span turns 60° from y at the stroke's ends (5.10)", max_share, std::f64::consts::FRAC_1_SQRT_2)
        .demonstration()
        .reading("the reason read per wing and per instant fails (force ⊥ span, and the span leaves the y-axis by up to 60°); what holds is that the two wings' lateral forces cancel at v = 0 (mirror) and stay small in the mean: the lateral row of W is up to 0.025 f₀ (E10)")
        .erratum("E10"))
}
