//! The certified orbits (issue #12) against closed forms, floating-point shooting,
//! and negative cases: an unstable orbit is not called stable, a box too small to
//! hold the orbit fails Krawczyk's test.

use flapping_flight::certified::field::{CertifiedField, Phase};
use flapping_flight::certified::orbit::{certify, krawczyk};
use flapping_flight::certified::ring::{Ring, point};
use flapping_flight::model::catalogue::{Ex41, Ex421};
use flapping_flight::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use inari::Interval;
use nalgebra::Vector1;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// `x' = (a0 + a1 cos ωt) x + b0 + b1 sin ωt + b2 cos ωt`, period `p`.
#[derive(Debug, Clone, Copy)]
struct Linear {
    a0: f64,
    a1: f64,
    b: [f64; 3],
    p: f64,
}

impl CertifiedField<1> for Linear {
    fn period(&self) -> Interval {
        point(self.p)
    }
    fn omega(&self) -> Interval {
        Interval::TAU / point(self.p)
    }
    fn eval<R: Ring>(&self, x: &[R; 1], p: &Phase<R>) -> [R; 1] {
        let (s, c) = (&p.s, &p.c);
        let a = R::constant(self.a0) + R::constant(self.a1) * c.clone();
        [a * x[0].clone()
            + R::constant(self.b[0])
            + R::constant(self.b[1]) * s.clone()
            + R::constant(self.b[2]) * c.clone()]
    }
}

impl Linear {
    fn steps(&self) -> usize {
        (2.0 * (2.0 * std::f64::consts::PI + self.p * (self.a0.abs() + self.a1.abs()))).ceil()
            as usize
            + 2
    }
    /// With `a1 = 0`: `x_T = −b0/a + α sin ωt + β cos ωt`, so `x_T(0) = −b0/a + β`.
    fn fixed_point(&self) -> f64 {
        let (a, w) = (self.a0, 2.0 * std::f64::consts::PI / self.p);
        let beta = -(a * self.b[2] + self.b[1] * w) / (a * a + w * w);
        -self.b[0] / a + beta
    }
}

/// `x` is inside `i` widened by `ulps` units of its magnitude: a closed form evaluated
/// in f64 carries its own rounding of a few ulps.
fn inside(i: Interval, x: f64, ulps: f64) -> bool {
    let slack = ulps * f64::EPSILON * x.abs().max(i.mag());
    i.inf() - slack <= x && x <= i.sup() + slack
}

proptest! {
    #![proptest_config(Config { cases: 24, rng_seed: RngSeed::Fixed(1788), failure_persistence: None, ..Config::default() })]

    /// Constant a, sinusoidal b: the closed-form fixed point and multiplier e^{a p}.
    #[test]
    fn closed_form_fixed_point_and_multiplier_are_inside(
        a0 in -3.0f64..-0.1, b in proptest::array::uniform3(-2.0f64..2.0), p in 0.01f64..1.0,
    ) {
        let f = Linear { a0, a1: 0.0, b, p };
        let o = certify(&f, [0.0], [0.0], f.steps()).unwrap();
        prop_assert!(inside(o.start[0], f.fixed_point(), 8.0), "{:?} vs {}", o.start[0], f.fixed_point());
        prop_assert!(inside(o.monodromy[0][0], (a0 * p).exp(), 8.0), "{:?} vs {}", o.monodromy[0][0], (a0 * p).exp());
        prop_assert!(o.stable && o.multiplier_bound < 1.0);
    }

    /// Time-varying a = a0 + a1 cos ωt, b = 0: the orbit is 0, the multiplier e^{a0 p}
    /// (the cos term integrates to 0 over a period).
    #[test]
    fn time_varying_coefficient_multiplier_is_inside(
        a0 in -3.0f64..-0.1, a1 in -3.0f64..3.0, p in 0.01f64..1.0,
    ) {
        let f = Linear { a0, a1, b: [0.0; 3], p };
        let o = certify(&f, [0.0], [0.0], f.steps()).unwrap();
        prop_assert!(o.start[0].contains(0.0));
        prop_assert!(inside(o.monodromy[0][0], (a0 * p).exp(), 8.0), "{:?} vs {}", o.monodromy[0][0], (a0 * p).exp());
    }
}

#[test]
fn an_unstable_orbit_is_proved_to_exist_but_not_called_stable() {
    let f = Linear {
        a0: 0.5,
        a1: 0.0,
        b: [1.0, 0.3, 0.0],
        p: 0.5,
    };
    let o = certify(&f, [0.0], [0.0], f.steps()).unwrap();
    assert!(inside(o.start[0], f.fixed_point(), 8.0));
    assert!(!o.stable, "{o:?}");
    assert!(o.multiplier_bound > 1.0);
    assert!(o.monodromy[0][0].inf() > 1.0);
}

#[test]
fn a_box_too_small_to_hold_the_orbit_fails_krawczyk() {
    let f = Ex41::new(1.0, 0.1).unwrap();
    let exact = f.limit_cycle(0.0);
    let steps = 15;
    // Centred 1e-9 away with radius 1e-12: the orbit is outside, the test must fail.
    let k = krawczyk(&f, [exact + 1e-9], 1e-12, steps).unwrap();
    assert!(!k.inside);
    // The same radius around the orbit itself passes.
    let k = krawczyk(&f, [exact], 1e-12, steps).unwrap();
    assert!(k.inside && k.image[0].contains(exact));
}

#[test]
fn example_4_1_enclosures_contain_the_closed_forms() {
    for t in [0.25, 0.1, 0.01, 0.004] {
        let f = Ex41::new(1.0, t).unwrap();
        let o = certify(&f, [f.limit_cycle(0.0)], [0.0], 16).unwrap();
        let w = 2.0 * std::f64::consts::PI / t;
        assert!(inside(o.start[0], f.limit_cycle(0.0), 8.0), "T = {t}");
        assert!(
            inside(o.size, 1.0 / (1.0 + w * w).sqrt(), 8.0),
            "T = {t}: {:?}",
            o.size
        );
        assert!(inside(o.monodromy[0][0], (-t).exp(), 8.0));
    }
}

#[test]
fn example_4_2_1_enclosures_contain_the_quadrature_values() {
    // sup|x_T|/T from the closed-form orbit by 25-digit quadrature
    // (docs/certified_constants.md §4), given to 9 decimals: ±5e-10.
    for (t, v) in [
        (2f64.powi(-4), 0.997232826),
        (2f64.powi(-7), 0.999956600),
        (2f64.powi(-10), 0.999999322),
    ] {
        let f = Ex421::new(t).unwrap();
        let o = certify(&f, [t], [0.0], 17).unwrap();
        let r = o.size / point(t);
        assert!(
            r.inf() <= v + 5e-10 && v - 5e-10 <= r.sup(),
            "T = {t}: [{}, {}] vs {v}",
            r.inf(),
            r.sup()
        );
    }
}

#[test]
fn enclosures_contain_the_floating_point_orbit_within_its_error() {
    let opts = ShootingOptions::default();
    for t in [0.1, 0.01] {
        let f = Ex421::new(t).unwrap();
        let o = certify(&f, [t], [0.0], 17).unwrap();
        let fl = find_periodic_orbit(&f, &Vector1::new(t), &opts).unwrap();
        let err = fl.fixed_point_error(opts.integrator.rtol);
        let x = fl.x0[0];
        assert!(
            o.start[0].inf() - err <= x && x <= o.start[0].sup() + err,
            "T = {t}: {:?} vs {x} ± {err}",
            o.start[0]
        );
        let mu = fl.spectral_radius();
        let m = o.monodromy[0][0];
        assert!(
            m.inf() - 1e-8 <= mu && mu <= m.sup() + 1e-8,
            "{m:?} vs {mu}"
        );
    }
}

/// `x' = a x²`: no periodic orbit near a large guess; the proof must fail cleanly.
struct Blowup(f64);
impl CertifiedField<1> for Blowup {
    fn period(&self) -> Interval {
        point(1.0)
    }
    fn omega(&self) -> Interval {
        Interval::TAU
    }
    fn eval<R: Ring>(&self, x: &[R; 1], _p: &Phase<R>) -> [R; 1] {
        [R::constant(self.0) * x[0].clone() * x[0].clone()]
    }
}

#[test]
fn hostile_input_to_the_certified_entry_points_is_a_typed_error() {
    use flapping_flight::certified::integrate::{MAX_STEPS, period_run};
    let f = Ex41::new(1.0, 0.1).unwrap();
    assert!(period_run(&f, [point(0.0)], 0).is_err());
    assert!(period_run(&f, [point(0.0)], MAX_STEPS + 1).is_err());
    assert!(period_run(&f, [Interval::ENTIRE], 10).is_err());
    assert!(certify(&f, [f64::NAN], [0.0], 10).is_err());
    assert!(certify(&f, [0.0], [f64::INFINITY], 10).is_err());
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(krawczyk(&f, [0.0], r, 10).is_err(), "radius {r}");
    }
    // A field that blows up within the period: an error (no enclosure), not a panic.
    assert!(certify(&Blowup(1e6), [10.0], [0.0], 20).is_err());
    assert!(certify(&Blowup(1.0), [1e300], [0.0], 20).is_err());
}

proptest! {
    #![proptest_config(Config { cases: 64, rng_seed: RngSeed::Fixed(1010), failure_persistence: None, ..Config::default() })]

    /// Hostile coefficients: Ok with bounded enclosures that hold the closed form, or Err.
    #[test]
    fn hostile_coefficients_give_an_error_or_a_valid_proof(
        a0 in prop_oneof![Just(0.0), Just(1e300), Just(-1e300), Just(1e-300), -50.0f64..50.0],
        b in proptest::array::uniform3(prop_oneof![Just(1e300), Just(0.0), -5.0f64..5.0]),
        p in prop_oneof![Just(1e-300), Just(1e300), Just(5e-324), 1e-3f64..10.0],
        steps in prop_oneof![Just(0usize), Just(1), 1usize..200],
    ) {
        let f = Linear { a0, a1: 0.0, b, p };
        let r = std::panic::catch_unwind(|| certify(&f, [0.0], [0.0], steps));
        prop_assert!(r.is_ok(), "panicked");
        if let Ok(Ok(o)) = r {
            prop_assert!(o.start[0].inf().is_finite() && o.start[0].sup().is_finite());
            prop_assert!(o.size.sup().is_finite() && o.multiplier_bound.is_finite());
            if a0 != 0.0 && b.iter().all(|v| v.abs() < 1e3) {
                prop_assert!(inside(o.start[0], f.fixed_point(), 64.0), "{:?} vs {}", o.start[0], f.fixed_point());
            }
        }
    }
}

#[test]
fn example_4_3_1_certified_field_is_the_closed_loop() {
    use flapping_flight::model::VectorField;
    use flapping_flight::model::catalogue::ex_4_3_1;
    for t in [0.25, 0.01] {
        let f = ex_4_3_1(t).unwrap();
        let w = 2.0 * std::f64::consts::PI / t;
        for k in 0..16 {
            let (time, x) = (t * k as f64 / 16.0, -0.3 + 0.05 * k as f64);
            let a = VectorField::eval(&f, time, &Vector1::new(x))[0];
            let phase = Phase {
                s: (w * time).sin(),
                c: (w * time).cos(),
                piece: 0,
            };
            let b = CertifiedField::eval(&f, &[x], &phase)[0];
            assert!(
                (a - b).abs() <= 1e-14 * (1.0 + a.abs()),
                "T = {t}, t = {time}: {a} vs {b}"
            );
        }
    }
}

/// `x' = −x/ε + sin ωt`: stiff. The direct interval Taylor method widens a box by
/// `1 + h/ε` per step (about e^{2p/ε} over the period); Lohner's method carries the
/// width through `Dφ_h ≈ 1 − h/ε` instead, so the proof closes and is tight.
struct Stiff {
    eps: f64,
    p: f64,
}
impl CertifiedField<1> for Stiff {
    fn period(&self) -> Interval {
        point(self.p)
    }
    fn omega(&self) -> Interval {
        Interval::TAU / point(self.p)
    }
    fn eval<R: Ring>(&self, x: &[R; 1], ph: &Phase<R>) -> [R; 1] {
        [R::enclosure(point(-1.0) / point(self.eps)) * x[0].clone() + ph.s.clone()]
    }
}

#[test]
fn a_stiff_scalar_orbit_is_proved_tightly_with_lohners_method() {
    for (eps, p) in [(0.01, 1.0), (0.001, 0.5)] {
        let f = Stiff { eps, p };
        let w = 2.0 * std::f64::consts::PI / p;
        let a = -1.0 / eps;
        // x_T = α sin ωt + β cos ωt, with α = −a/(a² + ω²), β = −ω/(a² + ω²).
        let (alpha, beta) = (-a / (a * a + w * w), -w / (a * a + w * w));
        let steps = (2.0 * (2.0 * std::f64::consts::PI + p / eps)).ceil() as usize + 2;
        let o = certify(&f, [0.0], [0.0], steps).unwrap();
        assert!(inside(o.start[0], beta, 64.0), "{:?} vs {beta}", o.start[0]);
        let amp = (alpha * alpha + beta * beta).sqrt();
        assert!(inside(o.size, amp, 64.0), "{:?} vs {amp}", o.size);
        assert!((o.size.sup() - o.size.inf()) / amp < 1e-6);
        assert!(inside(o.monodromy[0][0], (a * p).exp(), 64.0) || o.monodromy[0][0].sup() < 1e-200);
        assert!(o.stable);
    }
}

/// `x' = −a x − w y + sin ωt`, `y' = w x − a y`: a rotation at rate `w` with decay
/// `a` — the wrapping effect of a box turned by the flow, which Lohner's QR method
/// removes. The fixed point and multipliers `e^{(−a ± iw)p}` are known.
struct Spiral {
    a: f64,
    w: f64,
    p: f64,
}
impl CertifiedField<2> for Spiral {
    fn period(&self) -> Interval {
        point(self.p)
    }
    fn omega(&self) -> Interval {
        Interval::TAU / point(self.p)
    }
    fn eval<R: Ring>(&self, x: &[R; 2], ph: &Phase<R>) -> [R; 2] {
        let (a, w) = (R::constant(self.a), R::constant(self.w));
        [
            -(a.clone() * x[0].clone()) - w.clone() * x[1].clone() + ph.s.clone(),
            w * x[0].clone() - a * x[1].clone(),
        ]
    }
}

#[test]
fn a_rotating_two_dimensional_orbit_is_proved_with_its_multipliers() {
    use nalgebra::{Complex, Matrix2};
    for (a, w, p) in [(0.5, 3.0, 2.0), (0.1, 10.0, 1.0)] {
        let f = Spiral { a, w, p };
        let steps = (2.0 * (2.0 * std::f64::consts::PI + p * (a + w))).ceil() as usize + 2;
        let o = certify(&f, [0.0, 0.0], [0.0, 0.0], steps).unwrap();
        // The periodic solution: z = x + iy, z' = (−a + iw) z + sin ωt; x_T(0) from the
        // phasor of sin ωt = Im e^{iωt}: z = c₊e^{iωt} + c₋e^{−iωt}, c± = ±1/(2i(iω·(±1) − λ)).
        let om = 2.0 * std::f64::consts::PI / p;
        let lam = Complex::new(-a, w);
        let cp = Complex::new(0.0, -0.5) / (Complex::new(0.0, om) - lam);
        let cm = Complex::new(0.0, 0.5) / (Complex::new(0.0, -om) - lam);
        let z0 = cp + cm;
        assert!(
            inside(o.start[0], z0.re, 64.0),
            "{:?} vs {}",
            o.start[0],
            z0.re
        );
        assert!(
            inside(o.start[1], z0.im, 64.0),
            "{:?} vs {}",
            o.start[1],
            z0.im
        );
        // Monodromy e^{Ap} = e^{−ap}·rotation(wp).
        let (r, th) = ((-a * p).exp(), w * p);
        let m = Matrix2::new(r * th.cos(), -r * th.sin(), r * th.sin(), r * th.cos());
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    inside(o.monodromy[i][j], m[(i, j)], 1e3),
                    "M[{i}][{j}] {:?} vs {}",
                    o.monodromy[i][j],
                    m[(i, j)]
                );
            }
        }
        assert!(o.stable && o.multiplier_bound < 1.0);
        assert!(o.box_[0].rad() < 1e-9, "{:?}", o.box_);
    }
}

#[test]
fn example_4_3_2_piecewise_field_is_the_f64_sawtooth_loop_and_its_orbit_is_zero() {
    use flapping_flight::certified::field::eval_at;
    use flapping_flight::model::VectorField;
    use flapping_flight::model::catalogue::{Ex432Exact, ex_4_3_2};
    for t in [0.25, 0.01] {
        let exact = Ex432Exact::new(t).unwrap();
        let loop_ = ex_4_3_2(t).unwrap();
        for k in 0..32 {
            let (time, x) = (t * (k as f64 + 0.5) / 32.0, -0.4 + 0.04 * k as f64);
            let a = VectorField::eval(&loop_, time, &Vector1::new(x))[0];
            let b = eval_at(&exact, time, &[x])[0];
            assert!((a - b).abs() <= 1e-14, "T = {t}, t = {time}: {a} vs {b}");
        }
        let o = certify(&exact, [0.0], [0.0], 8).unwrap();
        assert!(o.start[0].contains(0.0) && o.size.inf() == 0.0);
        assert!(o.size.sup() < 1e-12 && o.stable);
        // μ = e^{−2T}: f'(0) = −2 on both pieces.
        assert!(inside(o.monodromy[0][0], (-2.0 * t).exp(), 64.0));
    }
}

#[test]
fn example_4_4_1_enclosures_contain_the_floating_point_orbit() {
    use flapping_flight::model::catalogue::Ex441;
    use nalgebra::Vector2;
    let opts = ShootingOptions::default();
    for (eps, t) in [(0.01, 0.125), (0.2, 0.002)] {
        let f = Ex441::new(eps, t).unwrap();
        let fl =
            find_periodic_orbit(&f, &Vector2::new(0.0, f.slow_manifold(0.0, 0.0)), &opts).unwrap();
        let steps = (2.0
            * (4.0 * std::f64::consts::PI + 2.0 * std::f64::consts::PI * t * 2.0 / eps))
            .ceil() as usize
            + 2;
        let o = certify(&f, [fl.x0[0], fl.x0[1]], [0.0, 0.0], steps).unwrap();
        let err = fl.fixed_point_error(opts.integrator.rtol);
        for i in 0..2 {
            let x = fl.x0[i];
            assert!(
                o.start[i].inf() - err <= x && x <= o.start[i].sup() + err,
                "ε = {eps}, T = {t}: {:?} vs {x} ± {err}",
                o.start[i]
            );
        }
        // Every sampled |x| of the f64 orbit is at most the proved sup (plus its error).
        let sampled = fl.samples.iter().map(|s| s[0].abs()).fold(0.0, f64::max);
        assert!(
            sampled <= o.component_size[0].sup() + err,
            "{sampled} vs {:?}",
            o.component_size[0]
        );
        assert!(o.stable);
    }
}

/// Example 4.3.3's homogeneous contraction proof against the crate's floating-point
/// PWM loop (4.26): for shapes κ₀ = y/x³ on the sphere ρ = (x⁶ + y²)^{1/6} = 1, the
/// f64 period map's `ln(ρ(P z)⁶)` lies in the proof's point enclosure (to the f64
/// integration's error across the feedback's jumps), and no sampled `ρ(P z)` exceeds
/// the proved upper end of `sup ρ(P z)`.
#[test]
fn ex_4_3_3_contraction_contains_the_f64_loop() {
    use flapping_flight::certified::homogeneous::{SearchOptions, exponent_at, prove_contraction};
    use flapping_flight::model::catalogue::ex_4_3_3;
    use flapping_flight::numerics::integrate::{IntegratorOptions, Schedule, flow};
    use nalgebra::Vector2;
    let o = IntegratorOptions::default().scaled(1e-2);
    for t in [0.125, 0.015625] {
        let f = ex_4_3_3(t).unwrap();
        let schedule = Schedule::of(&f).unwrap();
        let c = prove_contraction(t, 1, SearchOptions::sweep(t)).unwrap();
        assert!(c.contracts());
        let mut sampled_max = 0.0f64;
        let mut worst_miss = 0.0f64;
        for i in 0..24 {
            // κ₀ from −7.9 to 7.9, avoiding the folds exactly.
            let k0 = -7.9 + 15.8 * (i as f64 + 0.37) / 24.0;
            let x0 = (1.0 + k0 * k0).powf(-1.0 / 6.0);
            let z0 = Vector2::new(x0, k0 * x0.powi(3));
            let z1 = flow(&f, &schedule, 0.0, &z0, t, &o).unwrap();
            let rho6 = z1[0].powi(6) + z1[1].powi(2);
            sampled_max = sampled_max.max(rho6.powf(1.0 / 6.0));
            let e = exponent_at(k0, t, 1, 2e-3).unwrap();
            let ln = rho6.ln();
            let miss = (e.inf() - ln).max(ln - e.sup()).max(0.0);
            worst_miss = worst_miss.max(miss);
        }
        eprintln!(
            "T = {t}: f64 sampled max ρ(Pz) {sampled_max:.7}, proved sup in {:?}, worst miss {worst_miss:e}",
            (c.factor.inf(), c.factor.sup())
        );
        // Dop853 steps across the jumps of φ⁻¹ with its error control (no event
        // location): its error there, not the enclosure's, sets this tolerance.
        assert!(
            worst_miss < 1e-6,
            "T = {t}: f64 value outside the enclosure by {worst_miss:e}"
        );
        assert!(
            sampled_max <= c.factor.sup(),
            "T = {t}: {sampled_max} > {:?}",
            c.factor
        );
        assert!(sampled_max < 1.0);
    }
}
