//! Vibrational control: Kapitza's inverted pendulum, stabilised by a fast vertical
//! vibration of its pivot, through `run_study`; the verdict on both sides of the
//! closed-form stability condition.
//!
//! The pendulum, `θ` from the upright: `θ'' = (g/l − (aΩ²/l) cos Ωt) sin θ − cθ'`, pivot
//! amplitude `a`, frequency `Ω = 2π/T`, with `a·Ω = α` held fixed as `T → 0` (the
//! high-frequency, high-amplitude regime of vibrational control: Bellman, Bentsman &
//! Meerkov, IEEE TAC 31 (1986); Bullo, SIAM J. Control Optim. 41 (2002)). The fast term
//! `αΩ cos Ωt` is `O(1/T)`: it is removed by the momentum `p = θ' + β sin(Ωt) sin θ`,
//! `β = α/l` (s⁻¹), which gives a `T`-periodic field of size `O(1)`:
//!
//! ```text
//! θ' = p − β s sin θ
//! p' = (g/l) sin θ − c(p − β s sin θ) + β s cos θ (p − β s sin θ),   s = sin(2πt/T)
//! ```
//!
//! (`θ` and `θ'` differ from `θ, p` by `O(β)`, and `θ` itself is unchanged.) Averaging
//! over a period (`s̄ = 0`, `s²̄ = 1/2`) gives the closed form
//! `θ̄' = p̄`, `p̄' = (g/l) sin θ̄ − cp̄ − (β²/4) sin 2θ̄`,
//! whose upright equilibrium has the Jacobian `[[0, 1], [g/l − β²/2, −c]]`: exponentially
//! stable iff `c > 0` and **`β² > 2g/l`, i.e. `(aΩ)² > 2gl`** (Kapitza's condition,
//! Landau & Lifshitz, *Mechanics*, §30).
//!
//! **Why the verdicts are right, independently of the crate.** With `g/l = 1` s⁻²,
//! `c = 0.2` s⁻¹:
//! - `β = 2` s⁻¹ (`β²/2 = 2 > 1`): the averaged eigenvalues are `−0.1 ± 0.995j`, so
//!   Lemma 4.2.1 applies and bullets i–iii must PASS (the orbit is the upright
//!   equilibrium itself, `θ = p = 0` for every `T`, so bullet iii sees a size at the
//!   noise floor);
//! - `β = 1` s⁻¹ (`β²/2 = 0.5 < 1`): an averaged eigenvalue is
//!   `(−0.2 + √(0.04 + 2))/2 = 0.614 > 0`, so `run_study` must refuse the study
//!   (`NotStableEquilibrium`), and the exact system's upright equilibrium must be
//!   unstable at small `T`: its Floquet multiplier `≈ e^{0.614·T} > 1`, measured here from
//!   the exact monodromy.
//!
//! The example exits 1 unless both verdicts come out so.
//!
//! **Near x* to the shooting's accuracy.** At the smallest `T` the guesses `±0.1` reach
//! the equilibrium only to the shooting's accuracy (`‖x0 − x*‖` about 3e-8: the tolerance
//! times `‖(M − I)⁻¹‖ ≈ 1/(|λ|T)`). The near rule is floored by each orbit's own shooting
//! resolution (`averaging::study::shooting_resolution`), so these are the orbit at x*, not
//! "orbits found away from x*"; the example prints any orbit still called away (none).
//!
//! Run with `cargo run --release --example controlled_system`.

use flapping_flight::NumericsError;
use flapping_flight::model::from_fn::{FnField, PeriodicFn};
use flapping_flight::numerics::convergence::Sweep;
use flapping_flight::numerics::integrate::{IntegratorOptions, Schedule, flow_with_sensitivity};
use flapping_flight::numerics::linalg::eigenvalues;
use flapping_flight::report;
use flapping_flight::theorems::generic::{AveragingStudy, GuessOutcome, run_study};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// `g/l` (s⁻²).
const G_OVER_L: f64 = 1.0;
/// Damping `c` (s⁻¹).
const C: f64 = 0.2;

/// The exact field in `(θ, p)` (module doc).
#[allow(clippy::type_complexity)]
fn exact(
    beta: f64,
    period: f64,
) -> Result<PeriodicFn<impl Fn(f64, &Vector2<f64>) -> Vector2<f64>>, flapping_flight::Error> {
    Ok(PeriodicFn::new(period, move |t: f64, x: &Vector2<f64>| {
        let s = (2.0 * PI * t / period).sin();
        let (sn, cs) = x[0].sin_cos();
        let dtheta = x[1] - beta * s * sn;
        Vector2::new(dtheta, G_OVER_L * sn - C * dtheta + beta * s * cs * dtheta)
    })?)
}

/// The averaged field in closed form (module doc).
fn averaged(beta: f64) -> FnField<impl Fn(f64, &Vector2<f64>) -> Vector2<f64>> {
    FnField::new(move |_t: f64, x: &Vector2<f64>| {
        Vector2::new(
            x[1],
            G_OVER_L * x[0].sin() - C * x[1] - beta * beta / 4.0 * (2.0 * x[0]).sin(),
        )
    })
}

fn study() -> Result<AveragingStudy<2>, flapping_flight::Error> {
    Ok(AveragingStudy::new(
        "examples/kapitza",
        Sweep::dyadic(3, 9)?,
        Vector2::new(0.3, 0.0),
    ))
}

fn main() -> Result<(), flapping_flight::Error> {
    // Above Kapitza's threshold: β² = 4 > 2g/l = 2.
    let beta = 2.0;
    println!(
        "β = {beta} s⁻¹: β² = {} vs 2g/l = {}",
        beta * beta,
        2.0 * G_OVER_L
    );
    let r = run_study(&study()?, |t| exact(beta, t), |_| Ok(averaged(beta)))?;
    let records = vec![
        r.finite_horizon("kapitza/stable/i")?,
        r.long_horizon("kapitza/stable/ii")?,
        r.orbit("kapitza/stable/iii")?,
    ];
    print!("{}", report::table(&records));
    // Every guess's orbit: the Lemma's (at x*) and any found away from it.
    for p in &r.points {
        for g in &p.guesses {
            if let GuessOutcome::Converged(o) = g
                && !o.near_equilibrium
            {
                println!(
                    "T = {:<12} the guess {:?} reached an orbit called away from x*: ‖x0 − x*‖ = {:.1e}, max|μ| {:.6}",
                    p.parameter, o.guess, o.distance_from_equilibrium, o.spectral_radius
                );
            }
        }
    }
    let stable_ok = records.iter().all(|e| e.passed());
    println!(
        "verdict above the threshold: {}",
        if stable_ok {
            "PASS (the upright pendulum is stabilised)"
        } else {
            "FAIL"
        }
    );

    // Below it: β² = 1 < 2.
    let beta = 1.0;
    println!(
        "β = {beta} s⁻¹: β² = {} vs 2g/l = {}",
        beta * beta,
        2.0 * G_OVER_L
    );
    let refused = match run_study(&study()?, |t| exact(beta, t), |_| Ok(averaged(beta))) {
        Err(flapping_flight::Error::Numerics(e @ NumericsError::NotStableEquilibrium { .. })) => {
            println!("run_study refuses the study: {e}");
            true
        }
        Err(e) => {
            println!("unexpected error: {e}");
            false
        }
        Ok(_) => {
            println!("unexpected: the study ran");
            false
        }
    };
    // The exact system's upright equilibrium over one period at the smallest T.
    let t = 2f64.powi(-9);
    let f = exact(beta, t)?;
    let (_, m) = flow_with_sensitivity(
        &f,
        &Schedule::of(&f)?,
        0.0,
        &Vector2::zeros(),
        t,
        &IntegratorOptions::default(),
    )?;
    let rho = eigenvalues(&m)?
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    let lambda = (-C + (C * C + 4.0 * (G_OVER_L - beta * beta / 2.0)).sqrt()) / 2.0;
    println!(
        "exact monodromy at T = {t}: max|μ| = {rho:.12} (e^(λT) = {:.12} with λ = {lambda:.4})",
        (lambda * t).exp()
    );
    let unstable_ok = refused && rho > 1.0;
    println!(
        "verdict below the threshold: {}",
        if unstable_ok {
            "REFUSED and unstable, as predicted"
        } else {
            "FAIL"
        }
    );
    if stable_ok && unstable_ok {
        Ok(())
    } else {
        std::process::exit(1)
    }
}
