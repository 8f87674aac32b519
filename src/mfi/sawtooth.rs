//! The 1-DOF sawtooth wing of §5.4.1, eqs. (5.32)–(5.39).
//!
//! Each wing sweeps at constant rate: `φ = a(1 − 2t/(ρT)) + c` on the downstroke
//! `[0, ρT]`, `φ = a(2(t − ρT)/((1 − ρ)T) − 1) + c` on the upstroke, with
//! `a = A₀(1 + κ)`, `c = γA₀`; the angle of attack is 45° throughout. Only the normal
//! translational force is kept (5.33), so `F_L = Aφ̇²` and, in (3.16)'s convention,
//! `F_D = +A|φ̇|φ̇` (the sign (5.36)–(5.37) use; (5.34) prints `−`, erratum E20),
//! `A = ¼ρ_a C A_w r̂₂²R²` with `C = 3.5` as (5.33) prints it (3.2 has 3.4).
//!
//! The instantaneous wrench is (5.36)–(5.37) with its typo mended (the right wing's
//! `f_x` uses `cos φ_r`, not `cos φ_l`; erratum E12). Its mean has a closed form,
//! derived here (the means of `cos φ`, `sin φ` over a uniform sweep of `c ± a` are
//! `cos c · sinc a`, `sin c · sinc a`), with `K = 4Aa²/T²`, `S = ρ(1 − ρ)`, `D = 1 − 2ρ`,
//! `r = r̂₂R`, `σ = +1` left, `−1` right:
//! `f̄_x = Σ K cos c sinc a D/S`, `f̄_y = −Σ σ K sin c sinc a D/S`, `f̄_z = Σ K/S`,
//! `τ̄_x = Σ σ K r cos c sinc a/S`, `τ̄_y = −Σ K r sin c sinc a/S`, `τ̄_z = −Σ σ K r D/S`.

use super::morphology::Morphology;
use crate::error::{ModelError, NumericsError};
use crate::numerics::quadrature::GaussLegendre;
use nalgebra::SVector;

/// One wing's parameters `(ρ, κ, γ)`: downstroke fraction, amplitude change, offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SawParams {
    /// `ρ`: the downstroke's fraction of the period.
    pub rho: f64,
    /// `κ`: the amplitude change, `a = A₀(1 + κ)`.
    pub kappa: f64,
    /// `γ`: the offset, `c = γA₀`.
    pub gamma: f64,
}

impl SawParams {
    /// `v = (ρ_l, ρ_r, κ_l, κ_r, γ_l, γ_r)` (the order of (5.41)) to (left, right).
    pub fn split(v: &SVector<f64, 6>) -> (Self, Self) {
        (
            Self {
                rho: v[0],
                kappa: v[2],
                gamma: v[4],
            },
            Self {
                rho: v[1],
                kappa: v[3],
                gamma: v[5],
            },
        )
    }
}

/// The sawtooth insect: force constant `A`, stroke range `A₀`, period `T`, arm `r̂₂R`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sawtooth {
    /// `A = ¼ρ_a C A_w r̂₂²R²` (N·s²/rad²): `F_L = Aφ̇²`.
    pub force_constant: f64,
    /// The stroke range `A₀` (rad).
    pub a0: f64,
    /// The wingbeat period `T` (s).
    pub period: f64,
    /// The arm `r̂₂R` (m).
    pub arm: f64,
}

/// The wrench (5.36)–(5.37) of two 1-DOF wings at α = 45° from their `(φ, φ̇)` (left,
/// right), force constant `A` (5.35) and arm `r̂₂R`; the right wing's `cos φ_r` mended (E12).
/// Shared by the sawtooth wing and the PWM-driven wing (§5.4.2).
pub fn one_dof_wrench(
    a: f64,
    arm: f64,
    (pl, dl): (f64, f64),
    (pr, dr): (f64, f64),
) -> SVector<f64, 6> {
    let (ql, qr) = (dl.abs() * dl, dr.abs() * dr);
    let (sl, cl) = libm::sincos(pl);
    let (sr, cr) = libm::sincos(pr);
    let f = [-ql * cl - qr * cr, ql * sl - qr * sr, dl * dl + dr * dr];
    let tau = [
        dl * dl * cl - dr * dr * cr,
        -dl * dl * sl - dr * dr * sr,
        ql - qr,
    ];
    SVector::<f64, 6>::new(
        a * f[0],
        a * f[1],
        a * f[2],
        a * arm * tau[0],
        a * arm * tau[1],
        a * arm * tau[2],
    )
}

/// `sin x / x`, 1 at 0.
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

impl Sawtooth {
    /// From a morphology, with `A₀` chosen so that `f₀ = 32AA₀²/T² = mg` (5.41).
    pub fn balanced(m: &Morphology) -> Result<Self, ModelError> {
        m.validate()?;
        let arm = m.r2_hat * m.wing_length;
        let a = 0.25 * m.air_density * 3.5 * m.wing_area * arm * arm;
        let t = m.period();
        let a0 = t * (m.f0() / (32.0 * a)).sqrt();
        Ok(Self {
            force_constant: a,
            a0,
            period: t,
            arm,
        })
    }

    /// `(φ, φ̇)` of one wing at time `t` (5.32).
    pub fn stroke(&self, p: &SawParams, t: f64) -> (f64, f64) {
        let s = (t / self.period).rem_euclid(1.0);
        let (a, c) = (self.a0 * (1.0 + p.kappa), p.gamma * self.a0);
        if s <= p.rho {
            (
                a * (1.0 - 2.0 * s / p.rho) + c,
                -2.0 * a / (p.rho * self.period),
            )
        } else {
            (
                a * (2.0 * (s - p.rho) / (1.0 - p.rho) - 1.0) + c,
                2.0 * a / ((1.0 - p.rho) * self.period),
            )
        }
    }

    /// The instantaneous wrench (5.36)–(5.37), right wing's `cos φ_r` mended.
    pub fn wrench(&self, left: &SawParams, right: &SawParams, t: f64) -> SVector<f64, 6> {
        one_dof_wrench(
            self.force_constant,
            self.arm,
            self.stroke(left, t),
            self.stroke(right, t),
        )
    }

    /// The mean by Gauss–Legendre with `nodes` nodes (at most
    /// [`MAX_GAUSS_NODES`](crate::numerics::quadrature::MAX_GAUSS_NODES)) on each of the
    /// four smooth pieces (both wings' switches).
    pub fn mean_by_quadrature(
        &self,
        left: &SawParams,
        right: &SawParams,
        nodes: usize,
    ) -> Result<SVector<f64, 6>, NumericsError> {
        let mut cuts = [0.0, left.rho, right.rho, 1.0];
        cuts.sort_by(f64::total_cmp);
        let gl = GaussLegendre::cached(nodes)?;
        let mut acc = SVector::<f64, 6>::zeros();
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            if b - a <= 0.0 {
                continue;
            }
            for (x, wt) in gl.nodes.iter().zip(&gl.weights) {
                acc += self.wrench(left, right, (a + (b - a) * x) * self.period) * ((b - a) * wt);
            }
        }
        Ok(acc)
    }

    /// The derived closed form of the mean (module docs).
    pub fn mean_closed_form(&self, left: &SawParams, right: &SawParams) -> SVector<f64, 6> {
        let mut out = SVector::<f64, 6>::zeros();
        for (p, sigma) in [(left, 1.0), (right, -1.0)] {
            let a = self.a0 * (1.0 + p.kappa);
            let c = p.gamma * self.a0;
            let k = 4.0 * self.force_constant * a * a / self.period.powi(2);
            let (s, d) = (p.rho * (1.0 - p.rho), 1.0 - 2.0 * p.rho);
            let sa = sinc(a);
            out += SVector::<f64, 6>::new(
                k * c.cos() * sa * d / s,
                -sigma * k * c.sin() * sa * d / s,
                k / s,
                sigma * k * self.arm * c.cos() * sa / s,
                -k * self.arm * c.sin() * sa / s,
                -sigma * k * self.arm * d / s,
            );
        }
        out
    }

    /// (5.41) as printed: the Jacobian of the mean wrench at `v₀ = (½, ½, 0, 0, 0, 0)`, N and
    /// N·m per unit parameter, columns `(ρ_l, ρ_r, κ_l, κ_r, γ_l, γ_r)`, with the printed
    /// `f₀ = 32AA₀²/T²`, `τ₀ = 32A r̂₂R A₀³/T²` and `sinc(A₀/4)` (erratum E12).
    pub fn printed_linearization(&self) -> nalgebra::SMatrix<f64, 6, 6> {
        let (a0, t, fa) = (self.a0, self.period, self.force_constant);
        let f0 = 32.0 * fa * a0 * a0 / (t * t);
        let tau0 = 32.0 * fa * self.arm * a0.powi(3) / (t * t);
        let a = sinc(a0 / 4.0);
        #[rustfmt::skip]
        let p = nalgebra::SMatrix::<f64, 6, 6>::from_row_slice(&[
            -a * f0, -a * f0, 0.0,        0.0,       0.0,        0.0,
            0.0,     0.0,     0.0,        0.0,       0.0,        0.0,
            0.0,     0.0,     f0,         f0,        0.0,        0.0,
            0.0,     0.0,     -a * tau0,  a * tau0,  0.0,        0.0,
            0.0,     0.0,     0.0,        0.0,       -a * tau0,  -a * tau0,
            tau0,    -tau0,   0.0,        0.0,       0.0,        0.0,
        ]);
        p
    }

    /// (5.38)–(5.39) exactly as printed (`F = A`, `L = r̂₂R`, `sinc(A₀/4)`, the `A₀³` torque factor).
    pub fn mean_printed(&self, left: &SawParams, right: &SawParams) -> SVector<f64, 6> {
        let (f, l, a0, t) = (self.force_constant, self.arm, self.a0, self.period);
        let sa = sinc(a0 / 4.0);
        let ff = 4.0 * f * a0 * a0 / (t * t);
        let ft = 4.0 * f * l * a0.powi(3) / (t * t);
        let term = |p: &SawParams| {
            (
                (1.0 + p.kappa).powi(2),
                p.rho * (1.0 - p.rho),
                1.0 - 2.0 * p.rho,
                p.gamma * a0,
            )
        };
        let (kl, sl, dl, cl) = term(left);
        let (kr, sr, dr, cr) = term(right);
        SVector::<f64, 6>::new(
            ff * (sa * cl.cos() * kl * dl / sl + sa * cr.cos() * kr * dr / sr),
            ff * (-sa * cl.sin() * kl * dl / sl + sa * cr.sin() * kr * dr / sr),
            ff * (kl / sl + kr / sr),
            ft * (-sa * cl.cos() * kl / sl + sa * cr.cos() * kr / sr),
            ft * (-2.0 * sa * cl.sin() * kl / (a0 * sl) - 2.0 * sa * cr.sin() * kr / (a0 * sr)),
            ft * (-kl * dl / sl + kr * dr / sr),
        )
    }
}

/// `v₀ = (½, ½, 0, 0, 0, 0)`: symmetric strokes (ρ = ½), nominal amplitude and no offset,
/// where the balanced sawtooth insect's mean wrench is `(0, 0, mg, 0, 0, 0)` and (5.41) is
/// taken.
pub fn v0() -> SVector<f64, 6> {
    SVector::<f64, 6>::from([0.5, 0.5, 0.0, 0.0, 0.0, 0.0])
}

/// Half-width of the box `‖v − v₀‖∞ ≤ 0.2` the hover command is clipped to: keeps the
/// downstroke fraction in `[0.3, 0.7]`, away from the degenerate `ρ(1 − ρ) → 0` of (5.38).
pub const HOVER_BOX: f64 = 0.2;

/// The phases in `(0, 1)` where either wing switches (a downstroke fraction, or a PWM duty
/// cycle), increasing, a double one once: a per-wing switch at `a` and `b`; 0 and 1 are the
/// period's own ends.
pub(crate) fn switch_phases(a: f64, b: f64) -> Vec<f64> {
    let mut out = vec![a, b];
    out.retain(|d| *d > 1e-9 && *d < 1.0 - 1e-9);
    out.sort_by(f64::total_cmp);
    out.dedup_by(|x, y| (*x - *y).abs() < 1e-9);
    out
}

/// The rigid body (5.1) driven by the sawtooth wings' instantaneous wrench (5.36)–(5.37),
/// parameters `v = (ρ_l, ρ_r, κ_l, κ_r, γ_l, γ_r)` held over the wingbeat; the stroke plane
/// is the body frame (§5.4.1), the wrench ignores the body's velocity (as (5.36) does).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SawtoothBody {
    /// The insect's body (mass, inertia, damping).
    pub morphology: Morphology,
    /// The sawtooth wings.
    pub saw: Sawtooth,
    /// The held parameters.
    pub v: SVector<f64, 6>,
}

impl crate::model::VectorField<12> for SawtoothBody {
    fn eval(&self, t: f64, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        let (l, r) = SawParams::split(&self.v);
        let w = self.saw.wrench(&l, &r, t);
        super::body::rigid_body_rhs(&self.morphology, x, &w)
    }
}

impl crate::model::PeriodicField<12> for SawtoothBody {
    fn period(&self) -> f64 {
        self.saw.period
    }
    /// The stroke reversals `ρ_l`, `ρ_r`, where `φ̇` jumps.
    fn breakpoints(&self) -> Vec<f64> {
        switch_phases(self.v[0], self.v[1])
    }
}

/// Hover on the sawtooth wing (§5.4.1: "substitute the map (5.17) with map (5.40)"):
/// `v = v₀ + clip(−K x, ±HOVER_BOX)` computed from the body state at the start of each
/// wingbeat and held over it (the sawtooth is defined per period, as the PWM wing's is).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SawtoothHover {
    /// The insect's body.
    pub morphology: Morphology,
    /// The sawtooth wings.
    pub saw: Sawtooth,
    /// The hover gain, designed on (5.21) with the map (5.40)–(5.41).
    pub k: nalgebra::SMatrix<f64, 6, 12>,
}

impl SawtoothHover {
    /// `−K x` before the clip.
    pub fn unclipped_command(&self, x: &SVector<f64, 12>) -> SVector<f64, 6> {
        -(self.k * x)
    }

    /// The held parameters `v₀ + clip(−K x, ±HOVER_BOX)`.
    pub fn command(&self, x: &SVector<f64, 12>) -> SVector<f64, 6> {
        v0() + self
            .unclipped_command(x)
            .map(|c| c.clamp(-HOVER_BOX, HOVER_BOX))
    }

    /// One wingbeat `[kT, (k+1)T]` from `x` with the parameters held at `command(x)`.
    pub fn wingbeat(
        &self,
        k: usize,
        x: &SVector<f64, 12>,
        o: &crate::numerics::integrate::IntegratorOptions,
    ) -> Result<SVector<f64, 12>, crate::error::Error> {
        use crate::numerics::integrate::{Schedule, flow};
        let body = SawtoothBody {
            morphology: self.morphology,
            saw: self.saw,
            v: self.command(x),
        };
        let t = self.saw.period;
        Ok(flow(
            &body,
            &Schedule::of(&body)?,
            k as f64 * t,
            x,
            (k + 1) as f64 * t,
            o,
        )?)
    }
}
