//! §5.5 ¶2: "the mean wrench map has been obtained via simulations, but it could also be
//! computed using experimental data if available. This means that the methodology
//! developed in this chapter is not critically bound to the aerodynamic model presented in
//! Section 3.3.1." Tested by running the methodology (balance the stroke, fit the map
//! (5.16), design `K_h` on (5.21), close the exact loop (5.23)) on insects whose wings obey
//! other published aerodynamic models, and on a map fitted from noisy measurements.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::coefficients::Coefficients;
use crate::mfi::control::{HoverWeights, design_hover};
use crate::mfi::map::{MapFit, SEED, fit_pairs, normalized, unit_box_samples};
use crate::mfi::morphology::Morphology;
use crate::mfi::scenario::{HoverScenario, MAP_SAMPLES};
use crate::mfi::wrench::mean_wrench;
use nalgebra::{SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::wrench_map::SENSITIVITY_ENTRIES;

/// The standard deviation of the simulated measurement noise on each sample's mean
/// wrench, as a fraction of `f₀ = mg` (forces) and `τ₀ = mgR` (torques): 5 %, about half
/// the largest map entry per unit of `v` (0.10 f₀), so the noise is not small beside the
/// signal. A chosen level; the thesis names no measurement.
pub const MEASUREMENT_NOISE: f64 = 0.05;

/// The map (5.16) of `m` fitted on [`MAP_SAMPLES`] samples (seed `seed`) whose mean
/// wrenches carry independent Gaussian noise of [`MEASUREMENT_NOISE`] `f₀`/`τ₀` per
/// component (Box–Muller on a ChaCha8 stream seeded `seed + 1000`): "computed using
/// experimental data".
fn measured_map(m: &Morphology, seed: u64) -> Result<MapFit, Error> {
    let vs = unit_box_samples(MAP_SAMPLES, seed)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_add(1000));
    let mut gauss = move || {
        // u1 ∈ (0, 1]: the logarithm stays finite.
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let mut ws = Vec::with_capacity(vs.len());
    for v in &vs {
        let w = mean_wrench(m, v)?.wrench;
        ws.push(SVector::<f64, 6>::from_fn(|i, _| {
            let unit = if i < 3 { m.f0() } else { m.tau0() };
            w[i] + MEASUREMENT_NOISE * unit * gauss()
        }));
    }
    fit_pairs(&vs, &ws)
}

/// `σ₅/σ₁` of the five controlled rows (f_x, f_z, τ_x, τ_y, τ_z) of `W` in `f₀`, `τ₀`.
fn five_dof_ratio(w: &SMatrix<f64, 6, 6>) -> f64 {
    let rows = [0usize, 2, 3, 4, 5];
    let w5 = SMatrix::<f64, 5, 6>::from_fn(|i, j| w[(rows[i], j)]);
    let s = w5.singular_values();
    s.min() / s.max()
}

/// One regime: its name, the insect (balanced for its own model) and a map fitter.
type Regime = (
    &'static str,
    Morphology,
    fn(&Morphology, u64) -> Result<MapFit, Error>,
);

fn simulated(m: &Morphology, seed: u64) -> Result<MapFit, Error> {
    crate::mfi::map::fit_map(m, MAP_SAMPLES, seed)
}

/// `sec-5.5/other-aerodynamic-models`: the methodology of chapter 5 run on the blowfly
/// with the translational coefficients of Dickinson et al. 1999 and of Wang et al. 2004
/// instead of (3.2), and with the thesis's model but a map fitted from measurements with
/// 5 % noise. Entries of `W` in `f₀`, `τ₀`; rates in 1/s; multipliers per wingbeat.
pub fn other_models() -> Result<Evidence, Error> {
    let base = Morphology::blowfly()?;
    let with = |c: Coefficients| -> Result<Morphology, Error> {
        Morphology {
            coefficients: c,
            ..base
        }
        .balanced()
    };
    let regimes: [Regime; 4] = [
        ("the thesis's model", base, simulated),
        (
            "Dickinson et al. 1999",
            with(Coefficients::Dickinson1999)?,
            simulated,
        ),
        ("Wang et al. 2004", with(Coefficients::Wang2004)?, simulated),
        ("the thesis's model, measured map", base, measured_map),
    ];
    let mut e = Evidence::new(
        "sec-5.5/other-aerodynamic-models",
        "§5.5 ¶2: the methodology is not critically bound to the aerodynamic model of §3.3.1: with the wing forces of two other published quasi-steady models, and with the map fitted from noisy measurements, the refitted map still commands the five components independently and the redesigned hover loop of the exact model is exponentially stable",
    )
    .reading("'the methodology' = balance the wing area (w̄(0) = mg ẑ), fit (5.16) on 200 samples of the unit box (seed 517), design K_h by LQR on (5.21) with the default Bryson weights, close (5.23) on the exact model of the same aerodynamics, (3.10) included; 'another model' = the translational coefficients of Dickinson, Lehmann & Sane, Science 284:1954 (1999) (Robofly) or of Wang, Birch & Dickinson, J. Exp. Biol. 207:449 (2004), eqs (14)–(15), the rotational force (3.8) kept; 'experimental data' = each sample's mean wrench with independent Gaussian noise of 0.05 f₀ or 0.05 mgR per component; 'commands the five components independently' at eq-5.18/five-dof's level σ₅/σ₁ ≥ 0.1 of the five controlled rows");
    let (mut worst_rho, mut worst_rho_err) = (0.0f64, 0.0f64);
    let (mut least_ratio, mut ratio_err) = (f64::INFINITY, 0.0f64);
    let mut least_signed = f64::INFINITY;
    let mut base_w = None;
    for (name, m, fitter) in regimes {
        let fit = fitter(&m, SEED)?;
        let other = fitter(&m, SEED + 1)?;
        let weights = HoverWeights::default();
        let design = design_hover(&m, &fit.w, &weights)?;
        let s = HoverScenario {
            morphology: m,
            fit,
            weights,
            design,
        };
        let w = normalized(&m, &s.fit.w);
        let w_ref = *base_w.get_or_insert(w);
        let ratio = five_dof_ratio(&w);
        least_ratio = least_ratio.min(ratio);
        ratio_err = ratio_err.max((ratio - five_dof_ratio(&normalized(&m, &other.w))).abs());
        for (r, c, label) in SENSITIVITY_ENTRIES {
            e = e.figure(format!("{label} ({name})"), w[(r, c)]);
            least_signed = least_signed.min(w_ref[(r, c)].signum() * w[(r, c)]);
        }
        let (orbit, rho) = s.hover_orbit()?;
        worst_rho = worst_rho.max(rho.value);
        worst_rho_err = worst_rho_err.max(rho.error);
        let mean = orbit.mean();
        e = e
            .figure(format!("wing area A_w, mm² ({name})"), m.wing_area * 1e6)
            .figure(format!("σ₅/σ₁ of the five controlled rows ({name})"), ratio)
            .figure(format!("R² of f_z ({name})"), s.fit.r_squared[2])
            .figure(
                format!("closed-loop bandwidth, rad/s ({name})"),
                s.design.bandwidth(),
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
    Ok(e
        .figure(
            "least dominant entry × the thesis model's sign over the regimes",
            least_signed,
        )
        .figure("least σ₅/σ₁ over the regimes", least_ratio)
        .figure("largest max |μ| over the regimes", worst_rho)
        .at_least(
            "the refitted map commands the five components independently in every regime: σ₅/σ₁ ≥ 0.1",
            "(5.18) and §5.5 ¶1 (the map 'allows direct control of the three mean aerodynamic torques and the x and z components'), at eq-5.18/five-dof's chosen level",
            least_ratio,
            0.1,
        )
        .error(ratio_err, "the fit's sampling: seed 517 against 518 (and the noise's seed with it), largest over the regimes")
        .regression()
        .below(
            "max |μ| < 1 for the exact hover orbit in every regime",
            "Theorem 4.3.1 with the redesigned K_h (as fig-5.5/hover-orbit): the methodology works",
            worst_rho,
            1.0,
        )
        .error(worst_rho_err, crate::theorems::flight_control::hover::RHO_ERROR))
}
