//! # User guide: your own system, from field to verdict
//!
//! This module holds no code: it walks through the generic API with examples that are
//! compiled and run as doctests (`cargo test --release --doc guide`). Every verdict
//! below is also argued by hand, so that you can see why it must come out so.
//!
//! ## 1. A `T`-periodic field and Lemma 4.2.1
//!
//! Take `x' = −x + sin(2πt/T)`. Its average over a period is `x̄' = −x̄` (the sine has mean
//! 0), whose equilibrium `x* = 0` is exponentially stable (eigenvalue −1). Lemma 4.2.1
//! then claims: (i) `x − x̄ = O(T)` on a finite horizon, (ii) on `[0, ∞)`, and (iii) a
//! unique, exponentially stable `T`-periodic orbit of size `O(T)`. By hand, the orbit is
//! `x_T = (sin ωt − ω cos ωt)/(1 + ω²)` with `ω = 2π/T`: size `≈ T/2π`, and its Floquet
//! multiplier is exactly `e^{−T}`.
//!
//! 1. The exact field is a closure with its period ([`crate::model::from_fn::PeriodicFn`]);
//!    the averaged one a closure of `x` ([`crate::model::from_fn::FnField`]), or the
//!    quadrature mean [`crate::averaging::Averaged`] of the exact one.
//! 2. An [`crate::averaging::study::AveragingStudy`] says what to measure: the sweep of
//!    `T`, the start `x(0) = x̄(0)`, the horizons, the equilibrium and the orbit's guesses.
//! 3. [`crate::theorems::generic::run_study`] validates the study (the field's declared
//!    period is spot-checked, `x*` must be a stable zero of `f̄`), integrates both fields
//!    and shoots the orbit at every `T`, and returns a
//!    [`crate::averaging::study::StudyResult`]: one [`crate::averaging::study::StudyPoint`]
//!    per `T`, each with its own orbit outcome.
//! 4. The result's `finite_horizon`, `long_horizon` and `orbit` methods give one
//!    [`crate::evidence::Evidence`] record per bullet: the figures (fitted order, every
//!    value, the multipliers), the requirements with their error bars, and a
//!    [`crate::evidence::Verdict`].
//!
//! ```
//! use flapping_flight::evidence::Verdict;
//! use flapping_flight::model::from_fn::{FnField, PeriodicFn};
//! use flapping_flight::numerics::convergence::Sweep;
//! use flapping_flight::theorems::generic::{AveragingStudy, run_study};
//! use nalgebra::Vector1;
//! use std::f64::consts::PI;
//!
//! # fn main() -> Result<(), flapping_flight::Error> {
//! let exact = |t: f64| {
//!     Ok(PeriodicFn::new(t, move |s: f64, x: &Vector1<f64>| {
//!         Vector1::new(-x[0] + (2.0 * PI * s / t).sin())
//!     })?)
//! };
//! let averaged = |_t: f64| Ok(FnField::new(|_s: f64, x: &Vector1<f64>| -x));
//! // T = 2⁻³ … 2⁻⁹ (an order is fitted over at least a factor 50), x(0) = 0.5.
//! let mut study = AveragingStudy::new("user/forced", Sweep::dyadic(3, 9)?, Vector1::new(0.5));
//! study.long_horizon = 6.0; // time constants of 1 s: the transient is gone by then
//! let result = run_study(&study, exact, averaged)?;
//!
//! let records = [
//!     result.finite_horizon("user/forced/i")?,
//!     result.long_horizon("user/forced/ii")?,
//!     result.orbit("user/forced/iii")?,
//! ];
//! for r in &records {
//!     assert_eq!(r.verdict(), Verdict::Pass, "{}", r.id);
//! }
//! // The independent argument: multiplier e^{−T}, size ≈ T/2π.
//! let last = result.points.last().unwrap();
//! let orbit = last.orbit_report().unwrap();
//! assert!((orbit.spectral_radius - (-last.parameter).exp()).abs() < 1e-9);
//! assert!((orbit.amplitude / last.parameter * 2.0 * PI - 1.0).abs() < 1e-3);
//! // A study is data: it writes as JSON and reads back equal.
//! let text = serde_json::to_string(&result).unwrap();
//! let back: flapping_flight::theorems::generic::StudyResult = serde_json::from_str(&text).unwrap();
//! assert_eq!(back, result);
//! # Ok(())
//! # }
//! ```
//!
//! What can go wrong is typed, never a panic: a field whose true period is not the
//! declared one is `NumericsError::NotPeriodic`; an `x*` that is not an exponentially
//! stable zero of `f̄` is `NumericsError::NotStableEquilibrium` (with the Jacobian's
//! eigenvalues), unless the study sets
//! [`crate::averaging::study::EquilibriumCheck::Measure`]; a shooting that fails at one
//! `T` is that point's [`crate::averaging::study::OrbitOutcome::Failed`], naming `T`,
//! the guess and the cause, and makes bullet iii inconclusive rather than failed; an orbit
//! found away from `x*` (a saddle, another attractor) is named in bullet iii.
//!
//! ## 2. An autonomous limit cycle
//!
//! Van der Pol `x₁' = x₂`, `x₂' = μ(1 − x₁²)x₂ − x₁` at `μ = 1` has an attracting limit
//! cycle of period 6.6632868593231 (Hairer, Nørsett & Wanner). Its period is unknown to
//! the shooting: [`crate::theorems::generic::check_limit_cycle`] solves for the state and
//! the period together, on a Poincaré section, identifies the trivial multiplier (the one
//! nearest 1) and holds the others below 1 in modulus, with error bars.
//!
//! ```
//! use flapping_flight::evidence::Verdict;
//! use flapping_flight::model::from_fn::FnField;
//! use flapping_flight::numerics::periodic_orbit::ShootingOptions;
//! use flapping_flight::theorems::generic::{PhaseCondition, check_limit_cycle};
//! use nalgebra::Vector2;
//!
//! # fn main() -> Result<(), flapping_flight::Error> {
//! let f = FnField::new(|_t: f64, x: &Vector2<f64>| {
//!     Vector2::new(x[1], (1.0 - x[0] * x[0]) * x[1] - x[0])
//! });
//! let (report, record) = check_limit_cycle(
//!     "user/van-der-pol",
//!     "van der Pol (μ = 1) has an orbitally stable limit cycle",
//!     &f,
//!     &Vector2::new(2.0, 0.0),
//!     6.0,
//!     PhaseCondition::Section { component: 1, value: 0.0 },
//!     &ShootingOptions::default(),
//! )?;
//! assert!((report.period - 6.663_286_859_323_13).abs() < 1e-9);
//! assert_eq!(record.verdict(), Verdict::Pass);
//! # Ok(())
//! # }
//! ```
//!
//! ## 3. A control system (Theorem 4.3.1)
//!
//! A control system `x' = f(x, u)`, a periodic input parametrization `u = g(v, t/T)` and a
//! feedback `v = h(x)` make the closed loop `x' = f(x, g(h(x), t/T))`, a `T`-periodic
//! field: [`crate::model::from_fn::control_loop`] builds it from three closures, and
//! [`crate::theorems::generic::check_control_study`] averages it by quadrature and returns
//! four records (the hypothesis on the averaged closed loop, then bullets i–iii) through
//! the same `run_study` path as the thesis's Example 4.3.1.
//!
//! Take `x' = u`, `y' = u² − 2y`, `u = v + sin 2πτ`, `v = −x`. By hand,
//! `∫₀¹ sin = 0` and `∫₀¹ sin² = ½`, so `f̄(x, y) = (−x, x² + ½ − 2y)`: the equilibrium
//! `(0, ¼)` with eigenvalues −1 and −2, and the exact loop's multipliers are `e^{−T}`,
//! `e^{−2T}` (its variational equation is triangular). Every record passes.
//!
//! ```
//! use flapping_flight::evidence::Verdict;
//! use flapping_flight::model::from_fn::control_loop;
//! use flapping_flight::numerics::convergence::Sweep;
//! use flapping_flight::theorems::generic::{AveragingStudy, BulletIds, check_control_study};
//! use nalgebra::{Vector1, Vector2};
//! use std::f64::consts::PI;
//!
//! # fn main() -> Result<(), flapping_flight::Error> {
//! let mut study = AveragingStudy::new("user/square", Sweep::dyadic(3, 9)?, Vector2::new(0.5, 0.0));
//! study.equilibrium = Vector2::new(0.0, 0.25);
//! study.long_horizon = 6.0;
//! let ids = BulletIds::for_system(&study.system);
//! let ev = check_control_study(&study, &ids, |t| {
//!     Ok(control_loop(
//!         t,
//!         |x: &Vector2<f64>, u: &Vector1<f64>| Vector2::new(u[0], u[0] * u[0] - 2.0 * x[1]),
//!         |v: &Vector1<f64>, tau: f64| Vector1::new(v[0] + (2.0 * PI * tau).sin()),
//!         |x: &Vector2<f64>| Vector1::new(-x[0]),
//!     )?)
//! })?;
//! for r in ev.records() {
//!     assert_eq!(r.verdict(), Verdict::Pass, "{}", r.id);
//! }
//! # Ok(())
//! # }
//! ```
//!
//! A slow system driven through a fast linear actuator, `εz' = A_z z + g(v, t)` (Lemma
//! 4.4.1), is studied the same way with
//! [`crate::theorems::generic::check_two_timescale_study`]: the actuator's periodic
//! steady state `h_T` is shot, the averaged slow field checked, and the orbit's slow and
//! fast sizes held to `O(T)` at each `ε`. An autonomous one, `x' = f(x, y)`,
//! `εy' = A_y y + ε p(x, y)` (Theorem 4.4.1), with
//! [`crate::theorems::generic::check_singular_study`]: its equilibrium at each `ε` by
//! Newton, its size against `O(ε)` and its stability.
//!
//! ## 4. Reading the records
//!
//! [`crate::report::table`] prints records as the `verify` table; each requirement says
//! what it is held to, where the bound comes from and how large its error bar is, and
//! whether it is numerical, a demonstration or a regression (README, "What a verdict rests
//! on"). `examples/` has three complete programs (a forced oscillator, van der Pol, and
//! Kapitza's pendulum as vibrational control), each with its verdict argued in its doc
//! comment.
