//! §5.2, cruise (5.24)–(5.26): the trim, the linearization against the printed
//! blocks `N₁`, `N₂`, and the exact insect flown onto straight flight.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::body::{flapping_integrator, flapping_shooting};
use crate::mfi::control::{
    CruiseLoop, HoverWeights, cruise_design_at, cruise_linearization, cruise_trim,
};
use crate::mfi::scenario::HoverScenario;
use crate::mfi::trim::printed_cruise_blocks;
use crate::numerics::periodic_orbit::{find_periodic_orbit, spectral_radius_with_error};
use crate::theorems::flight_control::hover::RHO_ERROR;
use nalgebra::{Matrix3, SVector, Vector3};

/// Error of a central-difference linearization with step 1e-7 on O(1) quantities:
/// round-off ε/h ≈ 2e-9, truncation h² ≈ 1e-14 (the map is affine in v).
const FD_ERROR: f64 = 1e-8;
const FD_SOURCE: &str = "central differences h = 1e-7: round-off ε/h ≈ 2e-9 with a factor 5";

/// The trim of (5.24) at 1 m/s balances damping and weight; an infeasible one is refused.
pub fn trim() -> Result<Evidence, Error> {
    let s = HoverScenario::blowfly()?;
    let (m, fit) = (s.morphology, &s.fit);
    let trim = cruise_trim(&m, &fit.w0, &fit.w, 1.0, 0.0)?;
    // Balance: R(Θ₀)(0, 0, f₀) = c v* + mg ẑ.
    let r = crate::mfi::body::rotation(&Vector3::new(0.0, trim.pitch, 0.0));
    let balance = (r * Vector3::new(0.0, 0.0, trim.thrust)
        - (trim.velocity * m.body_damping + Vector3::new(0.0, 0.0, m.f0())))
    .amax()
        / m.f0();
    let infeasible = cruise_trim(&m, &fit.w0, &fit.w, 5.0, 0.0).is_err();
    Ok(
        Evidence::new("eq-5.24/cruise-trim", "θ₀ = atan(cv_x/(cv_z + mg)) and f₀ = √((cv_z + mg)² + (cv_x)²) balance damping and weight; a trim outside the unit box is refused")
            .figure("θ₀ at 1 m/s, deg", trim.pitch.to_degrees())
            .figure("f₀/mg at 1 m/s", trim.thrust / m.f0())
            .figure("‖v_trim‖∞ at 1 m/s", trim.v.amax())
            .figure_with_floor("|R(Θ₀)f₀ẑ − (cv* + mgẑ)|/mg", balance, 1e-14)
            .at_most("balance to 1e-14 mg", "round-off: the trim is solved in closed form to balance", balance, 1e-14)
            .demonstration()
            .require("5 m/s is a typed error (infeasible trim)", "the crate's error contract: an input outside the model's domain gets a typed error, not a panic or a NaN", infeasible)
            .regression(),
    )
}

/// The central-difference linearization about the 1 m/s trim against (5.24)'s printed blocks.
pub fn linearization() -> Result<Evidence, Error> {
    let s = HoverScenario::blowfly()?;
    let (m, fit) = (s.morphology, &s.fit);
    let trim = cruise_trim(&m, &fit.w0, &fit.w, 1.0, 0.0)?;
    let (a, b) = cruise_linearization(&m, &fit.w0, &fit.w, &trim);
    let (n1, n2) = printed_cruise_blocks(&m, &trim);
    let a_vt = a.fixed_view::<3, 3>(0, 3).into_owned();
    let inertia = Matrix3::from_diagonal(&Vector3::from(m.inertia));
    let w_tau = fit.w.fixed_view::<3, 6>(3, 0).into_owned();
    let b_th = b.fixed_view::<3, 6>(6, 0).into_owned();
    let inv = |x: Matrix3<f64>| x.try_inverse().unwrap_or_else(|| Matrix3::repeat(f64::NAN));
    let dev_in = (b_th - inv(inertia * n2) * w_tau).amax() / b_th.amax();
    let dev_ni = (b_th - inv(n2 * inertia) * w_tau).amax() / b_th.amax();
    // The lateral row of the map gives a small f_y at trim, which (5.24)'s N₁ leaves out.
    let fy = (fit.w0 + fit.w * trim.v)[1] / m.mass;
    let dev_n1 = (a_vt - n1).amax();
    let n1_err = f64::EPSILON * (trim.thrust / m.mass) / 1e-7;
    Ok(
        Evidence::new(
            "eq-5.24/linearization",
            "the linearized cruise model (central differences of the averaged model) has the printed N₁ and Θ̈-block (I N₂)⁻¹W_τ, not the printed (N₂ I)⁻¹W_τ",
        )
        .figure("max |A_vΘ − N₁|, 1/s²", dev_n1)
        .figure("|f_y|/m (trim; the lateral row), m/s²", fy.abs())
        .figure_with_floor("max |B_Θ̈ − (I N₂)⁻¹W_τ| (relative)", dev_in, 1e-6)
        .figure("max |B_Θ̈ − (N₂ I)⁻¹W_τ| (relative)", dev_ni)
        .within("N₁ holds up to the lateral force: |A_vΘ − N₁| = |f_y|/m to five times the differences' round-off (≈ 1e-7)", "N₁ assumes f = f₀ẑ exactly; the lateral force f_y of the map is what it leaves out", dev_n1, fy.abs(), 5.0 * n1_err)
        .error(n1_err, "central differences h = 1e-7 of accelerations of size f₀/m: round-off ε(f₀/m)/h")
        .at_most("(I N₂)⁻¹W_τ to 1e-6", "central differences, h = 1e-7", dev_in, 1e-6)
        .error(FD_ERROR, FD_SOURCE)
        .above("(N₂ I)⁻¹W_τ as printed misses by > 1 %", "an erratum must be seen (I_x ≠ I_z)", dev_ni, 1e-2)
        .demonstration()
        .erratum("E11"),
    )
}

/// The exact insect under the cruise LQR, from hover, at 1 m/s level and climbing, held
/// to Theorem 4.3.1's conclusion about the exact system's average (E35).
pub fn cruise_loop() -> Result<Evidence, Error> {
    let s = HoverScenario::blowfly()?;
    let (m, fit) = (s.morphology, &s.fit);
    let mut e = Evidence::new(
        "eq-5.26/cruise",
        "under u = g₀(t) + G(t)(v_trim − K_c x) the exact insect, started at hover, converges to a stable periodic orbit flying straight at constant mean velocity (1 m/s forward; 1 m/s with a 0.3 m/s climb); as Theorem 4.3.1 concludes, its mean velocity lies within the averaging offset kT of the equilibrium z̄ of the exact system's average; with (3.10) in the exact model that equilibrium is not the design's v* (E35): §5.2's 'following the same reasoning' holds where the design model is the exact system's average (without (3.10): eq-5.26/cruise-body-velocity; with the map at the (3.10) trim: eq-5.26/cruise-map-at-trim), not for the map fitted at hover flown with (3.10), which flies z̄ ≈ 0.8 v*",
    )
    .reading("v clipped to the unit box; the map is fitted at hover, without the body-velocity term (3.10) the exact model has; Theorem 4.3.1's ‖x_T − x̄‖ ≤ kT read on the orbit's mean velocity (heading frame, |·|₂, m/s) with x̄ = z̄, the equilibrium of this loop's exact average (the mean of the exact wing forces with (3.10), 2048 cells per wingbeat), and kT at this T derived per loop as |δ₁| + |δ₂|, the first-order averaging offset and its second-order estimate (flight_control::averaging; from the field at z̄, no measured orbit in it), as eq-5.26/cruise-map-at-trim (δ₂ is the remainder's estimate, not a bound: the O(T³) terms are not bounded); 'not the design's target' read as |z̄ − v*| > 0.1 |v*|, a chosen level more than six times the largest kT/|v*| of these loops");
    let (mut worst, mut worst_err) = (0.0f64, 0.0f64);
    let mut least_defect = f64::INFINITY;
    for (vx, vz) in [(1.0, 0.0), (1.0, 0.3)] {
        let (trim, design) =
            cruise_design_at(&m, &fit.w0, &fit.w, vx, vz, &HoverWeights::default())?;
        let lp = design.lp;
        let (z, peak) = lp.settle(&SVector::zeros(), 300, &flapping_integrator())?;
        let orbit = find_periodic_orbit(&lp, &z, &flapping_shooting())?;
        let rho = spectral_radius_with_error(&lp, &orbit, &flapping_shooting(), 100.0)?;
        let j = super::averaging::judge(&lp, &orbit)?;
        let ratio = j.offset() / j.derived();
        if ratio > worst {
            (worst, worst_err) = (ratio, (j.measured_error + j.predicted_error) / j.derived());
        }
        let defect = j.design_defect.norm() / j.commanded.norm();
        least_defect = least_defect.min(defect);
        let mean = orbit.mean();
        let tag = format!("v*=({vx}, {vz})");
        e = e
            .figure(format!("mean v_x ({tag}), m/s"), mean[0])
            .figure(format!("mean v_y ({tag}), m/s"), mean[1])
            .figure(format!("mean v_z ({tag}), m/s"), mean[2])
            .figure(format!("mean pitch ({tag}), deg"), mean[4].to_degrees())
            .figure(format!("trim pitch ({tag}), deg"), trim.pitch.to_degrees())
            .figure(format!("max |μ| ({tag})"), orbit.spectral_radius())
            .figure(format!("peak unclipped ‖v‖∞ ({tag})"), peak)
            .figure(
                format!("z̄ v_x, exact average's equilibrium ({tag}), m/s"),
                j.commanded[0] + j.design_defect[0],
            )
            .figure(
                format!("z̄ v_z, exact average's equilibrium ({tag}), m/s"),
                j.commanded[2] + j.design_defect[2],
            )
            .figure(format!("|z̄ − v*|/|v*| ({tag})"), defect)
            .figure(
                format!("unclipped ‖v‖∞ commanded at z̄ ({tag})"),
                lp.unclipped_command(&j.equilibrium).amax(),
            )
            .figure(format!("|v̄ − z̄|, measured offset ({tag}), m/s"), j.offset())
            .figure(format!("|δ₁| ({tag}), m/s"), j.first.norm())
            .figure(format!("|δ₂| ({tag}), m/s"), j.second.norm())
            .figure(format!("|v̄ − z̄|/(|δ₁| + |δ₂|) ({tag})"), ratio)
            .figure(
                format!("velocity ripple, sampled max |v − v̄| ({tag}), m/s"),
                j.ripple,
            )
            .diagnostic(format!("error of max |μ| ({tag})"), rho.error)
            .diagnostic(format!("error of v̄ ({tag}), m/s"), j.measured_error)
            .diagnostic(
                format!("quadrature error of z̄, δ₁ ({tag})"),
                j.predicted_error,
            )
            .below(
                format!("|μ| < 1 ({tag})"),
                "Theorem 4.3.1 about a trim",
                rho.value,
                1.0,
            )
            .error(rho.error, RHO_ERROR)
            .above(
                format!("mean forward speed > v*/2 ({tag})"),
                "tolerance chosen below the 0.8 v* measured",
                mean[0],
                0.5 * vx,
            )
            .regression()
            .below(
                format!("lateral speed < 5 % of v* ({tag})"),
                "tolerance chosen",
                mean[1].abs(),
                0.05 * vx,
            )
            .regression()
            .within(
                format!("climb within 0.1 m/s ({tag})"),
                "tolerance chosen",
                mean[2],
                vz,
                0.1,
            )
            .regression();
    }
    Ok(e
        .at_most(
            "Theorem 4.3.1's conclusion: the orbit's mean velocity lies within the derived averaging offset of the exact average's equilibrium, |v̄ − z̄| ≤ |δ₁| + |δ₂|, at both v* (largest ratio)",
            "Theorem 4.3.1 (Theorem 4.4.2 / Lemma 4.4.1 with ε = 0, no actuator): the exact orbit within kT of the equilibrium of the exact system's average; kT at this T derived as δ₁ = −J̄⁻¹⟨A η⟩ plus its second-order estimate δ₂ (flight_control::averaging)",
            worst,
            1.0,
        )
        .error(worst_err, "the orbit's fixed-point error, the mean's change when shot ten times tighter, and the prediction's quadrature error (2048 against 1024 cells), over |δ₁| + |δ₂|")
        .above(
            "E35 shown: the exact average's equilibrium is not the design's target, |z̄ − v*| > 0.1 |v*| at both v* (the smaller): Theorem 4.3.1's hypothesis that the design model is the exact system's average fails with (3.10)",
            "(5.6) without (3.10) is the design model; with (3.10) the exact system's average is another field (E35); 0.1 a chosen level, above the largest kT/|v*| of the hover-map loops (0.011 cruise, 0.015 turn) by more than six times",
            least_defect,
            0.1,
        )
        .demonstration()
        .erratum("E35"))
}

/// The mean wrench (N, N·m, body frame) of kinematic parameters `v` with the body moving at
/// `v_body` (body frame) in the wing forces (3.10): `n` midpoints of a wingbeat (the kinks move
/// with `v_body`, so no fixed schedule of pieces applies; the midpoint rule's error is
/// `O(n⁻²)` there).
pub(super) fn mean_wrench_moving(
    m: &crate::mfi::morphology::Morphology,
    v: &SVector<f64, 6>,
    v_body: &Vector3<f64>,
    n: usize,
) -> SVector<f64, 6> {
    let t = m.period();
    let mut acc = SVector::<f64, 6>::zeros();
    for i in 0..n {
        acc += crate::mfi::wrench::wrench_at(m, v, t * (i as f64 + 0.5) / n as f64, v_body);
    }
    acc / n as f64
}

/// The steady state of the averaged cruise loop (5.6) with the body-velocity term (3.10) in
/// the mean wrench: `z` (heading-frame velocity, Euler angles, Euler rates) where the
/// averaged dynamics under `v = clip(v_trim − K(z − z*))` vanish. Newton with central
/// differences (step 1e-4, above the midpoint rule's jitter); `n` midpoints per wingbeat.
fn averaged_cruise_with_3_10(lp: &CruiseLoop, n: usize) -> Result<SVector<f64, 9>, Error> {
    let m = lp.morphology;
    let field = |z: &SVector<f64, 9>| -> SVector<f64, 9> {
        let mut x = SVector::<f64, 12>::zeros();
        x.fixed_rows_mut::<9>(3).copy_from(z);
        let r = crate::mfi::body::rotation(&Vector3::new(z[3], z[4], z[5]));
        let vb = r.transpose() * Vector3::new(z[0], z[1], z[2]);
        let w = mean_wrench_moving(&m, &lp.command(z), &vb, n);
        let dx = crate::mfi::body::rigid_body_rhs(&m, &x, &w);
        SVector::<f64, 9>::from_fn(|i, _| dx[3 + i])
    };
    let mut z = lp.trim.state();
    for _ in 0..30 {
        let f = field(&z);
        if f.amax() < 1e-9 {
            return Ok(z);
        }
        let j = crate::numerics::differences::central_jacobian_of(field, &z, 1e-4);
        let dz = j
            .lu()
            .solve(&(-f))
            .ok_or(crate::error::NumericsError::Singular {
                context: "averaged cruise with (3.10): Newton's Jacobian",
                rank: 8,
                need: 9,
            })?;
        z += dz;
    }
    Err(crate::error::NumericsError::InvalidArgument {
        name: "averaged cruise with (3.10)",
        value: field(&z).amax(),
        reason: "Newton did not reach |f| < 1e-9 in 30 steps",
    }
    .into())
}

/// The largest ratios of the hover-map loops flown without (3.10) to Theorem 4.3.1's
/// derived bound ([`super::averaging::judge_field`]), and their errors.
#[derive(Debug, Default, Clone, Copy)]
pub(super) struct HeldWithout {
    /// Largest `|v̄ − z̄|/(|δ₁| + |δ₂|)` and its error.
    law: (f64, f64),
    /// Largest `|v̄ − v*|/(|z̄ − v*| + |δ₁| + |δ₂|)` and its error.
    claim: (f64, f64),
}

/// Folds one judged loop into `h`.
pub(super) fn fold_without(h: &mut HeldWithout, j: &super::averaging::Judged) {
    let err = j.measured_error + j.predicted_error;
    let law = j.offset() / j.derived();
    if law > h.law.0 {
        h.law = (law, err / j.derived());
    }
    let bound = j.design_defect.norm() + j.derived();
    if j.miss() / bound > h.claim.0 {
        h.claim = (j.miss() / bound, err / bound);
    }
}

/// The figures of one loop flown without (3.10), held to the averaging bound.
pub(super) fn without_figures(e: Evidence, tag: &str, j: &super::averaging::Judged) -> Evidence {
    e.figure(format!("without (3.10): |v̄ − v*| ({tag}), m/s"), j.miss())
        .figure(
            format!("without (3.10): |z̄ − v*|, the map's defect ({tag}), m/s"),
            j.design_defect.norm(),
        )
        .figure(
            format!("without (3.10): |v̄ − z̄|, measured offset ({tag}), m/s"),
            j.offset(),
        )
        .figure(format!("without (3.10): |δ₁| ({tag}), m/s"), j.first.norm())
        .figure(
            format!("without (3.10): |δ₂| ({tag}), m/s"),
            j.second.norm(),
        )
}

impl HeldWithout {
    /// The two requirements: Theorem 4.3.1's size law, and the claim it gives (`what`
    /// names the target: "v*" or "the circle").
    pub(super) fn requirements(&self, e: Evidence, what: &str) -> Evidence {
        e.figure("without (3.10): largest |v̄ − z̄|/(|δ₁| + |δ₂|)", self.law.0)
            .figure("without (3.10): largest |v̄ − v*|/(|z̄ − v*| + |δ₁| + |δ₂|)", self.claim.0)
            .at_most(
                "without (3.10), Theorem 4.3.1's conclusion: |v̄ − z̄| ≤ |δ₁| + |δ₂| with z̄ the equilibrium of that exact system's average, in every regime (largest ratio)",
                "Theorem 4.3.1 (Theorem 4.4.2 / Lemma 4.4.1 with ε = 0); kT at this T derived as δ₁ plus its second-order estimate δ₂ (flight_control::averaging, judge_field on the loop with the wing forces of (3.9))",
                self.law.0,
                1.0,
            )
            .error(self.law.1, "the orbit's fixed-point error, the mean's change when shot ten times tighter, and the prediction's quadrature error, over |δ₁| + |δ₂|")
            .at_most(
                format!("without (3.10) the hover-map design flies {what}: |v̄ − v*| ≤ |z̄ − v*| + |δ₁| + |δ₂| in every regime (largest ratio)"),
                "§5.2 'following the same reasoning': the design model is then the exact system's average up to the affine map's fit (z̄ − v*, computed); Theorem 4.3.1's kT derived as above",
                self.claim.0,
                1.0,
            )
            .error(self.claim.1, "as above, over the bound")
    }
}

/// `eq-5.26/cruise-body-velocity` (erratum E35): how much of the cruise loop's shortfall the
/// body-velocity term (3.10) explains, by the averaged model (5.6) with and without it and by
/// the exact loop with and without it, at three commanded velocities. Velocities m/s.
pub fn cruise_body_velocity() -> Result<Evidence, Error> {
    let s = HoverScenario::blowfly()?;
    let (m, fit) = (s.morphology, &s.fit);
    let mut e = Evidence::new(
        "eq-5.26/cruise-body-velocity",
        "(5.6)'s x̄' = s(x̄) + S(x̄)w̄(v) 'for any input parametrization' leaves out the body's velocity, which the model used for simulation has in its wing forces (3.10): with it the mean wrench depends on v^b, and the averaged model with (3.10) predicts the exact cruise loop's shortfall, which switching (3.10) off in the exact model removes; without (3.10) the loop is held to Theorem 4.3.1 with kT derived: its mean velocity lies within kT of its exact average's equilibrium z̄ and it flies v* to |z̄ − v*| (the hover map's fit defect) plus kT, at every v*",
    )
    .reading("the cruise loops of eq-5.26/cruise (LQR on the map fitted at hover, v clipped to the unit box); 'without (3.10)' is the exact model with the wings' airspeed of (3.9) (mfi::body::flapping_rhs_without_body_velocity); the averaged model with (3.10) by Newton on its steady state, the mean wrench by 8192 midpoints per wingbeat (4096 for the error); a share is (v* − v)/(v* − v_exact) of the forward-speed shortfall");
    let (mut least_share_exact, mut least_share_avg, mut largest_dfx) =
        (f64::INFINITY, f64::INFINITY, 0.0f64);
    let (mut err_exact, mut err_avg) = (0.0f64, 0.0f64);
    let mut held = HeldWithout::default();
    for (vx, vz) in [(1.0, 0.0), (0.5, 0.0), (1.0, 0.3)] {
        let (trim, design) =
            cruise_design_at(&m, &fit.w0, &fit.w, vx, vz, &HoverWeights::default())?;
        let lp = design.lp;
        let tag = format!("v*=({vx}, {vz})");
        // The mean wrench at the trim: at rest (5.7) and moving at v* (3.10).
        let r = crate::mfi::body::rotation(&Vector3::new(0.0, trim.pitch, 0.0));
        let vb = r.transpose() * trim.velocity;
        let moving = mean_wrench_moving(&m, &trim.v, &vb, 8192);
        let rest = mean_wrench_moving(&m, &trim.v, &Vector3::zeros(), 8192);
        let dfx = (r * Vector3::new(
            moving[0] - rest[0],
            moving[1] - rest[1],
            moving[2] - rest[2],
        ))[0]
            / m.f0();
        largest_dfx = largest_dfx.max(dfx.abs());
        // Exact loops.
        let sh = flapping_shooting();
        let (z, _) = lp.settle(&SVector::zeros(), 300, &flapping_integrator())?;
        let with = find_periodic_orbit(&lp, &z, &sh)?;
        let off = crate::mfi::turn::TurnLoopWithout310(lp);
        let (z2, _) = off.settle(&SVector::zeros(), 300, &flapping_integrator())?;
        let without = find_periodic_orbit(&off, &z2, &sh)?;
        let (v_with, v_without) = (with.mean()[0], without.mean()[0]);
        // Without (3.10): Theorem 4.3.1 on the exact system whose average the design
        // model is (up to the map's fit).
        let j = super::averaging::judge_field(&off, &lp.trim.state(), &without)?;
        fold_without(&mut held, &j);
        let fp_err = with.fixed_point_error(sh.integrator.rtol)
            + without.fixed_point_error(sh.integrator.rtol);
        // Averaged with (3.10).
        let za = averaged_cruise_with_3_10(&lp, 8192)?;
        let za_coarse = averaged_cruise_with_3_10(&lp, 4096)?;
        let v_avg = za[0];
        let gap = vx - v_with;
        let share_exact = (v_without - v_with) / gap;
        let share_avg = (vx - v_avg) / gap;
        least_share_exact = least_share_exact.min(share_exact);
        least_share_avg = least_share_avg.min(share_avg);
        err_exact = err_exact.max(fp_err * (1.0 + share_exact.abs()) / gap.abs());
        err_avg =
            err_avg.max(((za[0] - za_coarse[0]).abs() + fp_err * share_avg.abs()) / gap.abs());
        e = e
            .figure(
                format!("exact loop with (3.10): mean v_x ({tag}), m/s"),
                v_with,
            )
            .figure(
                format!("exact loop without (3.10): mean v_x ({tag}), m/s"),
                v_without,
            )
            .figure(
                format!("averaged (5.6) with (3.10): v_x ({tag}), m/s"),
                v_avg,
            )
            .figure(
                format!("max |μ| without (3.10) ({tag})"),
                without.spectral_radius(),
            )
            .figure(
                format!("share of the shortfall removed by switching (3.10) off ({tag})"),
                share_exact,
            )
            .figure(
                format!("share of the shortfall the averaged model with (3.10) predicts ({tag})"),
                share_avg,
            )
            .figure(
                format!("Δ mean f_x (world) from (3.10) at the trim ({tag}), f₀"),
                dfx,
            );
        e = without_figures(e, &tag, &j);
    }
    Ok(held
        .requirements(e, "v*")
        .above(
            "(5.6) as printed misses the mean wrench of the simulated model in cruise: (3.10) changes the mean forward force at the trim by > 0.01 f₀; an erratum must be seen",
            "(3.10): the wings' airspeed includes v^b, so w̄ depends on x̄; 0.01 f₀ a chosen level, ten times the midpoint rule's error",
            largest_dfx,
            0.01,
        )
        .demonstration()
        .above(
            "the attribution: switching (3.10) off in the exact loop removes more than half of the forward-speed shortfall, at every v*",
            "eq-5.26/cruise attributes the shortfall to (3.10); 'more than half' is what attributing a cause means here",
            least_share_exact,
            0.5,
        )
        .error(err_exact, "the fixed points' errors (periodic_orbit::fixed_point_error) of both loops, over the shortfall")
        .above(
            "the averaged model (5.6) with (3.10) predicts more than half of the shortfall, at every v*",
            "the same attribution, on the averaged side",
            least_share_avg,
            0.5,
        )
        .error(err_avg, "8192 against 4096 midpoints per wingbeat, and the exact loop's fixed-point error, over the shortfall")
        .erratum("E35"))
}

/// Midpoints per wingbeat of each mean wrench with (3.10) in [`trim_with_3_10`] and
/// [`map_at_trim`] (the kinks move with `v^b`, so the rule's error is `O(n⁻²)`).
pub const TRIM_MIDPOINTS: usize = 2048;

/// Radius of the box, in kinematic parameters, about which [`map_at_trim`] samples: the
/// closed loops' steady commands stay within it of their trims.
pub const TRIM_MAP_RADIUS: f64 = 0.25;

/// The body-frame velocity (m/s) of the world velocity `v*` at pitch `θ` (rad), level wings.
fn body_velocity(pitch: f64, v_star: &Vector3<f64>) -> Vector3<f64> {
    crate::mfi::body::rotation(&Vector3::new(0.0, pitch, 0.0)).transpose() * v_star
}

/// The body-frame force (N) the wings must give at pitch `θ` to balance the body damping
/// and the weight at `v*`: `R(θ)ᵀ(c v* + mg ẑ)`.
fn balancing_force(
    m: &crate::mfi::morphology::Morphology,
    pitch: f64,
    v_star: &Vector3<f64>,
) -> Vector3<f64> {
    crate::mfi::body::rotation(&Vector3::new(0.0, pitch, 0.0)).transpose()
        * (v_star * m.body_damping + Vector3::new(0.0, 0.0, m.f0()))
}

/// The cruise trim of the model with (3.10): pitch `θ` (rad) and kinematic parameters `v`
/// such that the mean wrench with the body moving at `R(θ)ᵀv*` (the wings' airspeed of
/// (3.10)) is the balancing force of [`balancing_force`] in `f_x`, `f_z` with zero torque
/// (the lateral force is not controllable, (5.18)). Gauss–Newton with minimum-norm steps
/// in `(v, θ in rad)` (a radian of pitch moves the balance by about `f₀`, a unit of `v` by
/// 0.1–0.3 `f₀`, so the pitch takes most of the change) from
/// the hover map's trim, central differences of step 1e-4; forces in `f₀`, torques in `τ₀`.
/// The pitch is free: (5.24)'s `θ₀ = atan(cv_x/(cv_z + mg))` assumes the wing force along
/// the body's `z` axis, which (3.10)'s drag on the wings no longer allows in the unit box.
fn trim_with_3_10(
    m: &crate::mfi::morphology::Morphology,
    start: &crate::mfi::control::CruiseTrim,
) -> Result<(f64, SVector<f64, 6>), Error> {
    const PITCH_SCALE: f64 = 1.0;
    let v_star = start.velocity;
    let residual = |u: &SVector<f64, 7>| -> SVector<f64, 5> {
        let pitch = u[6] * PITCH_SCALE;
        let v = SVector::<f64, 6>::from_fn(|i, _| u[i]);
        let w = mean_wrench_moving(m, &v, &body_velocity(pitch, &v_star), TRIM_MIDPOINTS);
        let f = balancing_force(m, pitch, &v_star);
        SVector::<f64, 5>::new(
            (w[0] - f[0]) / m.f0(),
            (w[2] - f[2]) / m.f0(),
            w[3] / m.tau0(),
            w[4] / m.tau0(),
            w[5] / m.tau0(),
        )
    };
    let mut u = SVector::<f64, 7>::zeros();
    u.fixed_rows_mut::<6>(0).copy_from(&start.v);
    u[6] = start.pitch / PITCH_SCALE;
    for _ in 0..30 {
        let r = residual(&u);
        if r.amax() < 1e-8 {
            let v = SVector::<f64, 6>::from_fn(|i, _| u[i]);
            return Ok((u[6] * PITCH_SCALE, v));
        }
        let j = crate::numerics::differences::central_jacobian_of(residual, &u, 1e-4);
        let jd = nalgebra::DMatrix::from_column_slice(5, 7, j.as_slice());
        let pinv = crate::numerics::linalg::pseudo_inverse(&jd, 1e-12)?;
        let du = pinv * nalgebra::DVector::from_column_slice(r.as_slice());
        for i in 0..7 {
            u[i] -= du[i];
        }
    }
    Err(crate::error::NumericsError::InvalidArgument {
        name: "cruise trim with (3.10)",
        value: residual(&u).amax(),
        reason: "Gauss–Newton did not reach a residual below 1e-8 (f₀, τ₀) in 30 steps",
    }
    .into())
}

/// The map (5.16) fitted about the kinematic parameters `centre` with the body moving at
/// `v_body` (body frame, m/s) in the wing forces (3.10): [`crate::mfi::scenario::MAP_SAMPLES`]
/// samples `centre + r·u`, `u` uniform in the unit box (seed `seed`), `r` =
/// [`TRIM_MAP_RADIUS`], each mean wrench (N, N·m, body frame) by [`TRIM_MIDPOINTS`]
/// midpoints. The affine fit `w̄ ≈ w₀ + Wv` is in the absolute `v`, so a trim solved on it
/// is the trim of the map re-centred there.
pub(super) fn map_at_trim(
    m: &crate::mfi::morphology::Morphology,
    centre: &SVector<f64, 6>,
    v_body: &Vector3<f64>,
    seed: u64,
) -> Result<crate::mfi::map::MapFit, Error> {
    let us = crate::mfi::map::unit_box_samples(crate::mfi::scenario::MAP_SAMPLES, seed)?;
    let vs: Vec<SVector<f64, 6>> = us.iter().map(|u| centre + u * TRIM_MAP_RADIUS).collect();
    let ws = crate::numerics::parallel::par_map_ordered(&vs, |v| {
        Ok::<_, Error>(mean_wrench_moving(m, v, v_body, TRIM_MIDPOINTS))
    })?;
    crate::mfi::map::fit_pairs(&vs, &ws)
}

/// The minimum-norm kinematic parameters with `(f_x, f_z, τ) = target` on the map `fit`
/// (N, N·m), without the unit box's limit: how far outside it a trim lies.
fn unconstrained_trim(
    fit: &crate::mfi::map::MapFit,
    target: [f64; 5],
) -> Result<SVector<f64, 6>, Error> {
    let rows = [0usize, 2, 3, 4, 5];
    let a = nalgebra::DMatrix::from_fn(5, 6, |i, j| fit.w[(rows[i], j)]);
    let rhs = nalgebra::DVector::from_fn(5, |i, _| target[i] - fit.w0[rows[i]]);
    let v = crate::numerics::linalg::pseudo_inverse(&a, 1e-12)? * rhs;
    Ok(SVector::<f64, 6>::from_iterator(v.iter().copied()))
}

/// One design on the map fitted at the (3.10) trim, flown: `(mean v_x m/s, fixed-point
/// error, max |μ|, ‖v_trim‖∞ on the map, the orbit held to the averaging prediction)`.
fn fly_map_at_trim(
    m: &crate::mfi::morphology::Morphology,
    v_star: &Vector3<f64>,
    pitch: f64,
    centre: &SVector<f64, 6>,
    seed: u64,
) -> Result<(f64, f64, f64, f64, super::averaging::Judged), Error> {
    let fit = map_at_trim(m, centre, &body_velocity(pitch, v_star), seed)?;
    let f = balancing_force(m, pitch, v_star);
    let v = crate::mfi::trim::trim_parameters(
        &fit.w0,
        &fit.w,
        [f[0], f[2], 0.0, 0.0, 0.0],
        "commanded velocity",
        v_star.norm(),
    )?;
    let trim = crate::mfi::turn::TurnTrim {
        speed: v_star[0],
        climb: v_star[2],
        rate: 0.0,
        bank: 0.0,
        pitch,
        thrust: f.norm(),
        v,
    };
    let d =
        crate::mfi::control::design_about_trim(m, &fit.w0, &fit.w, trim, &HoverWeights::default())?;
    let sh = flapping_shooting();
    let (z, _) =
        d.lp.settle(&SVector::zeros(), 300, &flapping_integrator())?;
    let orbit = find_periodic_orbit(&d.lp, &z, &sh)?;
    let judged = super::averaging::judge(&d.lp, &orbit)?;
    Ok((
        orbit.mean()[0],
        orbit.fixed_point_error(sh.integrator.rtol),
        orbit.spectral_radius(),
        v.amax(),
        judged,
    ))
}

/// `eq-5.26/cruise-map-at-trim` (E35's attribution, a second way): the trim of the model
/// with (3.10) ([`trim_with_3_10`]), the map fitted there with (3.10) at the trim's body
/// velocity ([`map_at_trim`]), the LQR redesigned on it
/// ([`crate::mfi::control::design_about_trim`]), flown on the exact model with (3.10) at
/// the cruise records' three velocities. Velocities m/s, angles deg in the figures.
pub fn cruise_map_at_trim() -> Result<Evidence, Error> {
    use crate::mfi::map::SEED;
    let s = HoverScenario::blowfly()?;
    let (m, fit) = (s.morphology, &s.fit);
    let mut e = Evidence::new(
        "eq-5.26/cruise-map-at-trim",
        "the cruise shortfall is (3.10) missing from the design model, shown a second way: with the trim and the map fitted at it on the model with (3.10), the redesigned loop flies v* on the exact model with (3.10), at every v*",
    )
    .reading("the trim of the model with (3.10): pitch free, the wing force balancing c v* + mg with zero torque, minimum-norm kinematics (the thesis's θ₀ keeps the wing force on the body's z axis, which (3.10) makes infeasible in the unit box: figures); the map (5.16) refitted on 200 samples in a box of radius 0.25 about that trim, each mean wrench with (3.10) at the body velocity R(θ)ᵀv* by 2048 midpoints; LQR (Bryson weights) as eq-5.26/cruise; the exact loop from hover at rest, its periodic orbit's mean forward speed; a share is (v_refit − v_hover map)/(v* − v_hover map)");
    let mut least_share = f64::INFINITY;
    let (mut err_share, mut least_theta0_need) = (0.0f64, f64::INFINITY);
    // The largest |v̄ − v*| over its derived bound (both samplings' designs), and its error.
    let (mut worst_ratio, mut err_ratio) = (0.0f64, 0.0f64);
    for (vx, vz) in [(1.0, 0.0), (0.5, 0.0), (1.0, 0.3)] {
        let tag = format!("v*=({vx}, {vz})");
        let (trim_old, d_old) =
            cruise_design_at(&m, &fit.w0, &fit.w, vx, vz, &HoverWeights::default())?;
        let sh = flapping_shooting();
        let (z, _) = d_old
            .lp
            .settle(&SVector::zeros(), 300, &flapping_integrator())?;
        let old = find_periodic_orbit(&d_old.lp, &z, &sh)?;
        let (v_old, fp_old) = (old.mean()[0], old.fixed_point_error(sh.integrator.rtol));
        // At the thesis's θ₀ (wing force on the body z axis): the kinematics the map with
        // (3.10) needs there, box or not.
        let at0 = map_at_trim(
            &m,
            &trim_old.v,
            &body_velocity(trim_old.pitch, &trim_old.velocity),
            SEED,
        )?;
        let need0 = unconstrained_trim(&at0, [0.0, trim_old.thrust, 0.0, 0.0, 0.0])?;
        least_theta0_need = least_theta0_need.min(need0.amax());
        // The trim with (3.10), pitch free.
        let (pitch, v_trim) = trim_with_3_10(&m, &trim_old)?;
        let (v_new, fp_new, mu, v_map, j1) =
            fly_map_at_trim(&m, &trim_old.velocity, pitch, &v_trim, SEED)?;
        let (v_new2, fp_new2, _, _, j2) =
            fly_map_at_trim(&m, &trim_old.velocity, pitch, &v_trim, SEED + 1)?;
        for j in [&j1, &j2] {
            let (r, r_err) = j.against_map_bound();
            if r > worst_ratio {
                worst_ratio = r;
                err_ratio = r_err;
            }
        }
        let sampling = (v_new - v_new2).abs();
        let gap = vx - v_old;
        let share = (v_new - v_old) / gap;
        let miss = (v_new - vx).abs() / vx;
        let e_new = sampling + fp_new + fp_new2;
        least_share = least_share.min(share);
        err_share = err_share.max((e_new + fp_old * (1.0 + share.abs())) / gap.abs());
        e = e
            .figure(
                format!("θ₀ of (5.24) ({tag}), deg"),
                trim_old.pitch.to_degrees(),
            )
            .figure(
                format!("‖v_trim‖∞ the map with (3.10) needs at θ₀ ({tag})"),
                need0.amax(),
            )
            .figure(
                format!("pitch of the trim with (3.10) ({tag}), deg"),
                pitch.to_degrees(),
            )
            .figure(
                format!("‖v_trim‖∞ of the trim with (3.10) ({tag})"),
                v_trim.amax(),
            )
            .figure(format!("‖v_trim‖∞ on the map at that trim ({tag})"), v_map)
            .figure(format!("hover map: mean v_x flown ({tag}), m/s"), v_old)
            .figure(
                format!("map at the trim: mean v_x flown ({tag}), m/s"),
                v_new,
            )
            .figure(
                format!("map at the trim, other samples: mean v_x flown ({tag}), m/s"),
                v_new2,
            )
            .figure(
                format!("|v_x − v*|/v* with the map at the trim ({tag})"),
                miss,
            )
            .figure(
                format!("share of the shortfall removed by the map at the trim ({tag})"),
                share,
            )
            .figure(format!("max |μ| with the map at the trim ({tag})"), mu);
        e = j1.map_at_trim_figures(&j2, e, &tag);
        e = e.diagnostic(
            format!("sampling error of v_x with the map at the trim ({tag}), m/s"),
            sampling,
        );
    }
    Ok(e
        .above(
            "at (5.24)'s θ₀ the trim with (3.10) lies outside the unit box: ‖v_trim‖∞ > 1 at every v* (smallest over the three)",
            "(5.24)'s configuration 'is feasible for the averaged system' holds for (5.6) without (3.10) (eq-5.24/cruise-trim); with it the wings' drag must be cancelled by the kinematics; an effect of E35 shown",
            least_theta0_need,
            1.0,
        )
        .demonstration()
        .above(
            "the attribution, a second way: the design on the map at the trim with (3.10) removes more than half of the forward-speed shortfall, at every v*",
            "eq-5.26/cruise attributes the shortfall to (3.10); 'more than half' as in eq-5.26/cruise-body-velocity",
            least_share,
            0.5,
        )
        .error(err_share, "the refit's sampling error (another 200 samples) and the orbits' fixed-point errors, over the shortfall")
        .at_most(
            "flies v* to the averaging theorem's derived distance: |v̄ − v*| ≤ |z̄ − v*| + |δ₁| + |δ₂| at every v*, both samplings' designs (largest ratio)",
            "Theorem 4.3.1 (Theorem 4.4.2 with ε = 0, no actuator): the exact orbit lies within kT of the exact averaged loop's equilibrium z̄; kT at this T derived as the first-order averaging offset δ₁ = −J̄⁻¹⟨A η⟩ plus its second-order estimate δ₂ (flight_control::averaging; from the field at z̄, no measured orbit enters it); z̄ − v* is the design model's own defect at the trim (the fit, the lateral force), computed. The thesis states no tolerance; the former 1 % was the crate's own reading",
            worst_ratio,
            1.0,
        )
        .error(err_ratio, "the orbit's fixed-point error, the mean's change when shot ten times tighter, and the prediction's quadrature error (2048 against 1024 cells), over the bound")
        .erratum("E35"))
}
