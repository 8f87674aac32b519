//! The 1-DOF wing driven by a PWM voltage through a second-order actuator, §5.4.2,
//! eqs. (5.45)–(5.53).
//!
//! **Actuator (5.45), corrected.** `φ̈ = −ω₀²φ − (ω₀/Q)φ̇ + Kω₀² V`. As printed, (5.45)
//! drives `φ̈` with `K V`, a DC gain `K/ω₀²`, while (5.46) and Table 5.1 give
//! `F(s) = Kω₀²/(s² + (ω₀/Q)s + ω₀²)`, DC gain `K`; the transfer function is kept
//! (erratum E13). Only `K·V₀` matters: `K = 1 rad/V` and `V₀` sets the stroke.
//!
//! **Input (5.48).** `V(t) = V₀(1 + ν) sign(dT − t) + V₀δ` on `[0, T)`, `T = 2π/ω₀`
//! (driven at resonance): `+` on `[0, dT)`, `−` on `[dT, T)`. Per wing `(d, ν, δ)`:
//! duty cycle, amplitude change, offset.
//!
//! **Steady state (Table 5.1, (5.51)).** The periodic solution three ways: in closed form
//! (piecewise: `x(t) = x_eq + e^{A(t − t_k)}(x_k − x_eq)` on each constant-voltage piece,
//! the periodic start from a 2×2 solve), by the Fourier series, and by shooting
//! (`table-5.1/steady-state` compares them). The series, corrected: with
//! `V_a = V₀(1 + ν)`, `h = K(V_a(2d − 1) + V₀δ) + Σₙ aₙ|F(jnω₀)| cos(nω₀t − πdn + ∠F(jnω₀))`,
//! `aₙ = 4V_a sin(πdn)/(πn)` (a signed amplitude), and `ḣ` has `nω₀` where Table 5.1
//! prints `ω₀` (the derivative of the n-th harmonic); the table's `g` column also drops
//! the factor `V_a` that (5.51) carries (erratum E13).
//!
//! **Wrench.** The wing keeps α = 45° with passive flips, so the wrench is (5.36)–(5.37)
//! (the sawtooth's, [`super::sawtooth::one_dof_wrench`]) with `(φ, φ̇)` from the actuator.
//! The body's velocity does not enter (5.36), as in the thesis's model of this section.
//! Units of the map (5.52): `f₀ = mg`, `τ₀ = mg r̂₂R`.

use super::body::{EulerTrig, rigid_body_rhs_with};
use super::map::{MapFit, fit_pairs, unit_box_samples};
use super::morphology::Morphology;
use super::sawtooth::one_dof_wrench;
use crate::error::{ModelError, NumericsError};
use crate::model::{PeriodicField, VectorField};
use crate::numerics::quadrature::GaussLegendre;
use nalgebra::{Complex, Matrix2, SVector, Vector2, Vector3};
use std::f64::consts::PI;

/// One wing's PWM parameters `(d, ν, δ)` of (5.48).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PwmParams {
    /// Duty cycle `d ∈ (0, 1)`.
    pub duty: f64,
    /// Relative amplitude change `ν` (`V_a = V₀(1 + ν)`).
    pub amplitude: f64,
    /// Offset `δ` (`V_off = V₀δ`).
    pub offset: f64,
}

impl PwmParams {
    /// The symmetric stroke: `d = ½`, `ν = δ = 0`.
    pub const NOMINAL: Self = Self {
        duty: 0.5,
        amplitude: 0.0,
        offset: 0.0,
    };

    /// `(d, ν, δ)` of the left and right wing from `v = (d_l, d_r, ν_l, ν_r, δ_l, δ_r)` (5.52).
    pub fn split(v: &SVector<f64, 6>) -> (Self, Self) {
        (
            Self {
                duty: v[0],
                amplitude: v[2],
                offset: v[4],
            },
            Self {
                duty: v[1],
                amplitude: v[3],
                offset: v[5],
            },
        )
    }

    fn validate(&self) -> Result<(), ModelError> {
        let d = crate::error::finite("duty", self.duty).map_err(|_| bad("duty", self.duty))?;
        if !(d > 0.0 && d < 1.0) {
            return Err(bad("duty", d));
        }
        for (name, x) in [("amplitude", self.amplitude), ("offset", self.offset)] {
            if !x.is_finite() {
                return Err(bad(name, x));
            }
        }
        if self.amplitude <= -1.0 {
            return Err(bad("amplitude", self.amplitude));
        }
        Ok(())
    }
}

fn bad(name: &'static str, value: f64) -> ModelError {
    ModelError::InvalidParameter {
        name,
        value,
        reason: "PWM parameters need a duty cycle in (0, 1), ν > −1 and finite values",
    }
}

/// `v₀ = (½, ½, 0, 0, 0, 0)`, the linearization point of (5.52).
pub fn v0() -> SVector<f64, 6> {
    SVector::<f64, 6>::from([0.5, 0.5, 0.0, 0.0, 0.0, 0.0])
}

/// The second-order actuator (5.45)–(5.46): resonance `ω₀`, quality factor `Q`, DC gain `K`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PwmActuator {
    /// The resonance `ω₀` (rad/s).
    pub omega0: f64,
    /// The quality factor `Q`.
    pub q: f64,
    /// DC gain `K`, rad/V.
    pub gain: f64,
}

impl PwmActuator {
    /// `ω₀ = 2π·150 rad/s`, `Q = 3` (§5.4.2), `K = 1 rad/V`.
    pub fn blowfly() -> Self {
        Self {
            omega0: 2.0 * PI * 150.0,
            q: 3.0,
            gain: 1.0,
        }
    }

    /// `F(s) = Kω₀²/(s² + (ω₀/Q)s + ω₀²)` (5.46) at `s = jω`.
    pub fn transfer(&self, omega: f64) -> Complex<f64> {
        let w0 = self.omega0;
        let den = Complex::new(w0 * w0 - omega * omega, w0 * omega / self.q);
        Complex::new(self.gain * w0 * w0, 0.0) / den
    }

    /// `(φ̇, φ̈)` of (5.45), corrected (module docs), under voltage `v`.
    pub fn rhs(&self, phi: f64, dphi: f64, v: f64) -> (f64, f64) {
        let w0 = self.omega0;
        (
            dphi,
            -w0 * w0 * phi - w0 / self.q * dphi + self.gain * w0 * w0 * v,
        )
    }

    fn matrix(&self) -> Matrix2<f64> {
        let w0 = self.omega0;
        Matrix2::new(0.0, 1.0, -w0 * w0, -w0 / self.q)
    }

    /// `e^{At}` in closed form (underdamped, `Q > ½`):
    /// `e^{−ζω₀t}[cos ω_d t · I + sin(ω_d t)/ω_d · (A + ζω₀I)]`, `ζ = 1/(2Q)`.
    pub fn propagator(&self, t: f64) -> Matrix2<f64> {
        let zeta = 0.5 / self.q;
        let wd = self.omega0 * (1.0 - zeta * zeta).sqrt();
        let (s, c) = libm::sincos(wd * t);
        let decay = (-zeta * self.omega0 * t).exp();
        (Matrix2::identity() * c
            + (self.matrix() + Matrix2::identity() * (zeta * self.omega0)) * (s / wd))
            * decay
    }
}

/// The PWM-driven insect: actuator, voltage scale `V₀`, force constant `A` of (5.35), arm `r̂₂R`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PwmInsect {
    /// The insect.
    pub morphology: Morphology,
    /// The wings' actuator (both wings alike).
    pub actuator: PwmActuator,
    /// `V₀`, V: the symmetric stroke spans 120° peak to peak.
    pub voltage: f64,
    /// `A = ¼ρC A_w r̂₂²R²` (5.35), balanced so that `f̄_z(v₀) = mg`.
    pub force_constant: f64,
}

/// The steady state of one wing on one period: the start of each constant-voltage piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// The PWM period `T` (s).
    pub period: f64,
    /// The duty ratio `d`: the high voltage on `[0, dT)`.
    pub duty: f64,
    /// `(φ, φ̇)` at `t = 0` (rad, rad/s).
    pub x0: Vector2<f64>,
    /// `(φ, φ̇)` at `t = dT` (rad, rad/s).
    pub x1: Vector2<f64>,
    /// Voltages of the two pieces: on `[0, dT)` (V).
    pub v_high: f64,
    /// On `[dT, T)` (V).
    pub v_low: f64,
    actuator: PwmActuator,
}

impl SteadyState {
    /// `(φ, φ̇)` at time `t` (any `t`, periodic).
    pub fn at(&self, t: f64) -> Vector2<f64> {
        let s = (t / self.period).rem_euclid(1.0) * self.period;
        let t1 = self.duty * self.period;
        let (start, xk, v) = if s < t1 {
            (0.0, self.x0, self.v_high)
        } else {
            (t1, self.x1, self.v_low)
        };
        let eq = Vector2::new(self.actuator.gain * v, 0.0);
        eq + self.actuator.propagator(s - start) * (xk - eq)
    }
}

impl PwmInsect {
    /// Blowfly morphology and actuator, `V₀` for a 120° stroke, `A` balancing the weight.
    pub fn blowfly() -> Result<Self, crate::error::Error> {
        Self::new(Morphology::blowfly()?, PwmActuator::blowfly())
    }

    /// `V₀` from the 120° peak-to-peak stroke at `v₀` (linear in `V₀`), then `A` from
    /// `f̄_z(v₀) = mg` (the wrench is linear in `A`).
    pub fn new(morphology: Morphology, actuator: PwmActuator) -> Result<Self, crate::error::Error> {
        morphology.validate()?;
        for (name, x) in [
            ("omega0", actuator.omega0),
            ("q", actuator.q),
            ("gain", actuator.gain),
        ] {
            crate::error::positive_arg(name, x)?;
        }
        if actuator.q <= 0.5 {
            return Err(ModelError::InvalidParameter {
                name: "q",
                value: actuator.q,
                reason: "the closed-form propagator assumes an underdamped actuator (Q > 1/2)",
            }
            .into());
        }
        let mut me = Self {
            morphology,
            actuator,
            voltage: 1.0,
            force_constant: 1.0,
        };
        let ss = me.steady_state(&PwmParams::NOMINAL)?;
        let (lo, hi) = me.stroke_range(&ss);
        me.voltage = (2.0 * PI / 3.0) / (hi - lo);
        let fz = me.mean_wrench(&v0())?[2];
        me.force_constant = morphology.f0() / fz;
        // Each actuator field can be positive and the derived constants still overflow
        // (ω₀ = 1e-300 gave force_constant = ∞).
        for (name, v) in [
            ("voltage (derived from omega0, q, gain)", me.voltage),
            (
                "force_constant (derived from omega0, q, gain)",
                me.force_constant,
            ),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ModelError::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be finite and > 0: the actuator's scales are out of range",
                }
                .into());
            }
        }
        Ok(me)
    }

    /// `T = 2π/ω₀` (5.47).
    pub fn period(&self) -> f64 {
        2.0 * PI / self.actuator.omega0
    }

    /// `τ₀ = mg r̂₂R` (the units of (5.52)).
    pub fn tau0(&self) -> f64 {
        self.morphology.f0() * self.morphology.r2_hat * self.morphology.wing_length
    }

    /// The wing area the balanced `A` implies with `C = 3.5` (5.33), m².
    pub fn implied_wing_area(&self) -> f64 {
        let m = &self.morphology;
        self.force_constant / (0.25 * m.air_density * 3.5 * (m.r2_hat * m.wing_length).powi(2))
    }

    /// `(V_a, V_off) = (V₀(1 + ν), V₀δ)` of (5.47)–(5.48).
    fn levels(&self, p: &PwmParams) -> (f64, f64) {
        (self.voltage * (1.0 + p.amplitude), self.voltage * p.offset)
    }

    /// `V(t)` of (5.48).
    pub fn voltage(&self, p: &PwmParams, t: f64) -> f64 {
        let s = (t / self.period()).rem_euclid(1.0);
        let (va, off) = self.levels(p);
        (if s < p.duty { va } else { -va }) + off
    }

    /// The periodic steady state of (5.45) under (5.48), in closed form:
    /// `x₁ = x_eq⁺ + E₁(x₀ − x_eq⁺)`, `x₀ = x_eq⁻ + E₂(x₁ − x_eq⁻)` with `E₁ = e^{AdT}`,
    /// `E₂ = e^{A(1−d)T}`, so `(I − E₂E₁)x₀ = (I − E₂)x_eq⁻ + E₂(I − E₁)x_eq⁺`.
    pub fn steady_state(&self, p: &PwmParams) -> Result<SteadyState, crate::error::Error> {
        p.validate()?;
        let t = self.period();
        let (va, off) = self.levels(p);
        let (vh, vl) = (va + off, -va + off);
        let k = self.actuator.gain;
        let (eh, el) = (Vector2::new(k * vh, 0.0), Vector2::new(k * vl, 0.0));
        let e1 = self.actuator.propagator(p.duty * t);
        let e2 = self.actuator.propagator((1.0 - p.duty) * t);
        let i = Matrix2::identity();
        let lhs = i - e2 * e1;
        let rhs = (i - e2) * el + e2 * (i - e1) * eh;
        let x0 = lhs.lu().solve(&rhs).ok_or(NumericsError::Singular {
            context: "PWM steady state (I − e^{AT} singular)",
            rank: 1,
            need: 2,
        })?;
        let x1 = eh + e1 * (x0 - eh);
        Ok(SteadyState {
            period: t,
            duty: p.duty,
            x0,
            x1,
            v_high: vh,
            v_low: vl,
            actuator: self.actuator,
        })
    }

    /// `(h, ḣ)` at `t` from the first `n` harmonics of the corrected Table 5.1 / (5.51).
    /// With `printed = true`, `ḣ` uses the table's `ω₀` where `nω₀` belongs.
    /// The cost is linear in `n` (about 50 ns a harmonic) and nothing is allocated: a
    /// huge `n` is work the caller asked for, not a limit this checks.
    pub fn fourier(&self, p: &PwmParams, n: usize, t: f64, printed: bool) -> Vector2<f64> {
        let w0 = self.actuator.omega0;
        let (va, off) = self.levels(p);
        let mut h = self.actuator.gain * (va * (2.0 * p.duty - 1.0) + off);
        let mut dh = 0.0;
        for k in 1..=n {
            let kf = k as f64;
            let an = 4.0 * va * (PI * p.duty * kf).sin() / (PI * kf);
            let f = self.actuator.transfer(kf * w0);
            let phase = kf * w0 * t - PI * p.duty * kf + f.arg();
            let amp = an * f.norm();
            h += amp * phase.cos();
            let rate = if printed { w0 } else { kf * w0 };
            dh += amp * rate * (phase + PI / 2.0).cos();
        }
        Vector2::new(h, dh)
    }

    /// The rigorous tail bounds of the series after `n` harmonics, for `h` and `ḣ`:
    /// `|aₙ||F(jnω₀)| ≤ (4V_a/πn)·K/(n² − 1)`, and `Σ_{n>N} 1/(n(n² − 1)) = 1/(2N(N + 1))`,
    /// `Σ_{n>N} 1/(n² − 1) = (1/N + 1/(N + 1))/2`.
    /// For `n = 0` the first harmonic (where `1/(n² − 1)` has no bound) is bounded
    /// directly, `|a₁||F(jω₀)| ≤ (4|V_a|/π)|F(jω₀)|`, and added to the tail after one.
    pub fn fourier_tail_bounds(&self, p: &PwmParams, n: usize) -> (f64, f64) {
        let nf = n.max(1) as f64;
        let va = self.levels(p).0.abs();
        let c = 4.0 * va * self.actuator.gain / PI;
        let tail = (
            c / (2.0 * nf * (nf + 1.0)),
            c * self.actuator.omega0 * 0.5 * (1.0 / nf + 1.0 / (nf + 1.0)),
        );
        if n > 0 {
            return tail;
        }
        let w0 = self.actuator.omega0;
        let first = 4.0 * va / PI * self.actuator.transfer(w0).norm();
        (tail.0 + first, tail.1 + first * w0)
    }

    /// `(min, max)` of the steady-state stroke angle (at the reversals).
    pub fn stroke_range(&self, ss: &SteadyState) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for s in self.reversals(ss).into_iter().chain([0.0, ss.duty]) {
            let phi = ss.at(s * ss.period)[0];
            lo = lo.min(phi);
            hi = hi.max(phi);
        }
        (lo, hi)
    }

    /// Phases in (0, 1) where `φ̇ = 0` in the steady state: 64 samples bracket the sign
    /// changes, bisection refines them (to 1e-15 of the period). Between switches `φ̇` is a
    /// damped sinusoid of frequency `ω_d ≈ ω₀`, so two zeros are at least ~T/2 apart
    /// within a piece; 64 samples per period resolve them.
    pub fn reversals(&self, ss: &SteadyState) -> Vec<f64> {
        const N: usize = 64;
        let rate = |s: f64| ss.at(s * ss.period)[1];
        let mut out = Vec::new();
        let mut fa = rate(0.0);
        // φ̇ is continuous and periodic, so the sample at 1 is the one at 0.
        for k in 1..=N {
            let (a, b) = ((k - 1) as f64 / N as f64, k as f64 / N as f64);
            let fb = rate(b);
            if fa * fb < 0.0 {
                let (mut lo, mut hi, mut flo) = (a, b, fa);
                while hi - lo > 1e-15 {
                    let mid = 0.5 * (lo + hi);
                    let fm = rate(mid);
                    if (fm < 0.0) == (flo < 0.0) {
                        lo = mid;
                        flo = fm;
                    } else {
                        hi = mid;
                    }
                }
                out.push(0.5 * (lo + hi));
            }
            fa = fb;
        }
        out
    }

    /// The mean wrench of (5.36)–(5.37) over the steady state, `v = (d_l, d_r, ν_l, ν_r, δ_l, δ_r)`:
    /// Gauss–Legendre (16 nodes) on each piece between the switches and reversals of both wings
    /// (12 nodes change it by < 1e-11 of τ₀, 16 → 48 by round-off: `table-5.1/mean-wrench-convergence`).
    pub fn mean_wrench(&self, v: &SVector<f64, 6>) -> Result<SVector<f64, 6>, crate::error::Error> {
        self.mean_wrench_with(v, 16)
    }

    /// [`PwmInsect::mean_wrench`] with `nodes` per piece.
    pub fn mean_wrench_with(
        &self,
        v: &SVector<f64, 6>,
        nodes: usize,
    ) -> Result<SVector<f64, 6>, crate::error::Error> {
        let (pl, pr) = PwmParams::split(v);
        let (sl, sr) = (self.steady_state(&pl)?, self.steady_state(&pr)?);
        let mut cuts = vec![0.0, pl.duty, pr.duty, 1.0];
        cuts.extend(self.reversals(&sl));
        cuts.extend(self.reversals(&sr));
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-14);
        let gl = GaussLegendre::cached(nodes)?;
        let t = self.period();
        let mut acc = SVector::<f64, 6>::zeros();
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            for (x, wt) in gl.nodes.iter().zip(&gl.weights) {
                let s = (a + (b - a) * x) * t;
                let (l, r) = (sl.at(s), sr.at(s));
                acc += self.wrench(&l, &r) * ((b - a) * wt);
            }
        }
        if !acc.iter().all(|x| x.is_finite()) {
            return Err(NumericsError::InvalidArgument {
                name: "PWM mean wrench",
                value: f64::NAN,
                reason: "not finite",
            }
            .into());
        }
        Ok(acc)
    }

    /// (5.36)–(5.37) from the wings' `(φ, φ̇)`, left then right.
    pub fn wrench(&self, left: &Vector2<f64>, right: &Vector2<f64>) -> SVector<f64, 6> {
        one_dof_wrench(
            self.force_constant,
            self.morphology.r2_hat * self.morphology.wing_length,
            (left[0], left[1]),
            (right[0], right[1]),
        )
    }

    /// `(f/f₀, τ/τ₀)`, the units of (5.52).
    pub fn normalize(&self, w: &SVector<f64, 6>) -> SVector<f64, 6> {
        let (f0, t0) = (self.morphology.f0(), self.tau0());
        SVector::<f64, 6>::from_fn(|i, _| w[i] / if i < 3 { f0 } else { t0 })
    }
}

/// The empirical map (5.52): least squares on `n` samples uniform in `‖v − v₀‖∞ ≤ 0.2`
/// (ChaCha8, `seed`), `w̄ ≈ w₀ + W(v − v₀)`; the samples' `v` are stored as `v − v₀`.
pub fn fit_pwm_map(ins: &PwmInsect, n: usize, seed: u64) -> Result<MapFit, crate::error::Error> {
    let dvs: Vec<SVector<f64, 6>> = unit_box_samples(n, seed)?
        .into_iter()
        .map(|u| u * BOX)
        .collect();
    let mut ws = Vec::with_capacity(n);
    for dv in &dvs {
        ws.push(ins.mean_wrench(&(v0() + dv))?);
    }
    fit_pairs(&dvs, &ws)
}

/// `∂w̄/∂v` at `v₀` by central differences (step 1e-4; truncation `h²/6·w̄‴` ≈ 1e-9
/// relative), the linear part beside the fit.
pub fn jacobian_at_v0(
    ins: &PwmInsect,
) -> Result<nalgebra::SMatrix<f64, 6, 6>, crate::error::Error> {
    crate::numerics::differences::central_jacobian(|v| ins.mean_wrench(v), &v0(), 1e-4)
}

/// Half-width of the box `‖v − v₀‖∞ ≤ 0.2` where (5.52) is fitted and trusted.
pub const BOX: f64 = 0.2;

/// (5.52) as printed, in units of `f₀` (rows 1–3) and `τ₀ = mg r̂₂R` (rows 4–6),
/// columns `(d_l, d_r, ν_l, ν_r, δ_l, δ_r)` (the printed `d − ½` of column 2 read as `d_r − ½`).
pub fn printed_map() -> nalgebra::SMatrix<f64, 6, 6> {
    nalgebra::SMatrix::<f64, 6, 6>::from_row_slice(&[
        -0.1, -0.1, 0.0, 0.0, 0.0, 0.0, //
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
        0.0, 0.0, 1.0, 1.0, 0.0, 0.0, //
        0.0, 0.0, -1.0, 1.0, 0.0, 0.0, //
        -0.3, -0.3, 0.0, 0.0, -0.3, -0.3, //
        -0.15, 0.15, 0.0, 0.0, 0.0, 0.0,
    ])
}

/// The 16-state PWM insect under parameters `v` held over the wingbeat:
/// body `(p, ṗ, Θ, Θ̇)`, then `(φ_l, φ̇_l, φ_r, φ̇_r)` of the actuators (5.45).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PwmBody {
    /// The PWM insect.
    pub insect: PwmInsect,
    /// The PWM parameters `v`, held over the wingbeat.
    pub v: SVector<f64, 6>,
}

impl VectorField<16> for PwmBody {
    fn eval(&self, t: f64, s: &SVector<f64, 16>) -> SVector<f64, 16> {
        let ins = &self.insect;
        let (pl, pr) = PwmParams::split(&self.v);
        let x = s.fixed_rows::<12>(0).into_owned();
        let (l, r) = (Vector2::new(s[12], s[13]), Vector2::new(s[14], s[15]));
        let w = ins.wrench(&l, &r);
        let trig = EulerTrig::new(&Vector3::new(x[6], x[7], x[8]));
        let dx = rigid_body_rhs_with(&ins.morphology, &x, &w, &trig, &trig.rotation());
        let (dl, ddl) = ins.actuator.rhs(l[0], l[1], ins.voltage(&pl, t));
        let (dr, ddr) = ins.actuator.rhs(r[0], r[1], ins.voltage(&pr, t));
        let mut out = SVector::<f64, 16>::zeros();
        out.fixed_rows_mut::<12>(0).copy_from(&dx);
        out[12] = dl;
        out[13] = ddl;
        out[14] = dr;
        out[15] = ddr;
        out
    }
}

impl PeriodicField<16> for PwmBody {
    fn period(&self) -> f64 {
        self.insect.period()
    }
    /// The voltage switches `d_l`, `d_r` (where `φ̈` jumps).
    fn breakpoints(&self) -> Vec<f64> {
        super::sawtooth::switch_phases(self.v[0], self.v[1])
    }
}

/// Hover with PWM inputs (5.53): `v = v₀ + clip(−K x, ±0.2)` computed from the body state
/// at the start of each wingbeat and held over it — the parameters change "on a
/// wingbeat-by-wingbeat basis" (§5.4.2), and the PWM waveform is defined per period.
/// `K` comes from LQR on (5.21) with the fitted map (5.52) in place of (5.17).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PwmHover {
    /// The PWM insect.
    pub insect: PwmInsect,
    /// The hover gain `K` of (5.53).
    pub k: nalgebra::SMatrix<f64, 6, 12>,
}

impl PwmHover {
    /// `−K x` before saturation.
    pub fn unclipped_command(&self, s: &SVector<f64, 16>) -> SVector<f64, 6> {
        let x = s.fixed_rows::<12>(0).into_owned();
        -(self.k * x)
    }

    /// The held parameters: `v₀ + clip(−K x, ±0.2)`, the box where (5.52) is fitted.
    pub fn command(&self, s: &SVector<f64, 16>) -> SVector<f64, 6> {
        v0() + self.unclipped_command(s).map(|c| c.clamp(-BOX, BOX))
    }

    /// The 16-state start: body `x`, actuators on the steady state of `v₀` at phase 0.
    pub fn start(&self, x: &SVector<f64, 12>) -> Result<SVector<f64, 16>, crate::error::Error> {
        let ss = self.insect.steady_state(&PwmParams::NOMINAL)?;
        let mut s = SVector::<f64, 16>::zeros();
        s.fixed_rows_mut::<12>(0).copy_from(x);
        for (i, v) in [ss.x0[0], ss.x0[1], ss.x0[0], ss.x0[1]]
            .into_iter()
            .enumerate()
        {
            s[12 + i] = v;
        }
        Ok(s)
    }

    /// One wingbeat `[kT, (k+1)T]` from `s` with the parameters held at `command(s)`.
    pub fn wingbeat(
        &self,
        k: usize,
        s: &SVector<f64, 16>,
        o: &crate::numerics::integrate::IntegratorOptions,
    ) -> Result<SVector<f64, 16>, crate::error::Error> {
        use crate::numerics::integrate::{Schedule, flow};
        let body = PwmBody {
            insect: self.insect,
            v: self.command(s),
        };
        let t = self.insect.period();
        Ok(flow(
            &body,
            &Schedule::of(&body)?,
            k as f64 * t,
            s,
            (k + 1) as f64 * t,
            o,
        )?)
    }
}
