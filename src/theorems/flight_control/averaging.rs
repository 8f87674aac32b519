//! The first-order averaging prediction of a periodic orbit's mean (Theorem 4.3.1, and
//! Theorem 4.4.2 / Lemma 4.4.1 with ε = 0: no actuator), for the heading-frame loops of
//! §5.2 (cruise and the banked turn, [`crate::mfi::turn::TurnLoop`]).
//!
//! **Derivation.** Let `ż = F(t, z)` be `T`-periodic with average `F̄(z) = ⟨F(t, z)⟩` and
//! an exponentially stable equilibrium `z̄` (`F̄(z̄) = 0`, `J̄ = ∂F̄/∂z(z̄)` Hurwitz). The
//! near-identity change `z = y + u(t, y)`, `∂u/∂t = F(t, y) − F̄(y)`, `⟨u⟩ = 0`, gives
//! `ẏ = F̄(y) + ⟨F_z(t, y) u(t, y)⟩ + O(T²)` (the `−u_y F̄` term vanishes at `z̄`), so the
//! periodic orbit's mean `⟨z⟩ = y*` sits at
//!
//! `⟨z⟩ − z̄ = δ₁ + O(T²)`, `δ₁ = −J̄⁻¹ ⟨A(t) η(t)⟩`,
//!
//! with `A(t) = F_z(t, z̄)` and `η(t) = u(t, z̄)`, the zero-mean antiderivative of
//! `F(t, z̄)` (the ripple of the state frozen at `z̄`; `η = O(T)`, so `δ₁ = O(T)`). This
//! is the mean-wrench defect of the ripple (the body's velocity and attitude ripple
//! rectified by the wing forces' dependence on them, (3.10), and by the command
//! `v = v_trim − K(z − z*)` that ripples with them) through the closed averaged loop's
//! inverse, as `lemma-4.4.1/thorax-offset-first-order` does for the actuators.
//!
//! **Second order (the remainder's estimate).** Expanding `0 = ⟨F(t, ⟨z⟩ + r(t))⟩`
//! (`r` the orbit's ripple) to `O(T²)`: `0 = J̄d + ⟨A r⟩ + ½⟨F_zz[r, r]⟩ + ⟨F_zz[d, r]⟩ +
//! ½F̄_zz[d, d] + O(T³)`, `d = ⟨z⟩ − z̄`. Each term is computed a priori, from the field
//! at `z̄` (never from the exact orbit):
//! - the linear periodic problem `ξ̇ = A(t)ξ + F(t, z̄)` solved exactly (its mean `ξ̄_L`
//!   holds `δ₁` and every higher order of the linear part, the ripple's second-order
//!   correction included);
//! - the quadratic rectification `Q = ⟨(F(t, z̄ + η) + F(t, z̄ − η))/2 − F(t, z̄)⟩`;
//! - the cross term `X = ⟨(F(t, z̄ + δ₁ + η) − F(t, z̄ + δ₁ − η))/2⟩ − ⟨A η⟩` (the
//!   ripple's rectification at the shifted mean);
//! - the curvature `C = F̄(z̄ + δ₁) − J̄δ₁`;
//!
//! `δ₂ = (ξ̄_L − δ₁) − J̄⁻¹(Q + X + C)`. `|δ₂|` is the estimate of the first order's
//! remainder; it is not a bound (the `O(T³)` terms are not bounded).
//!
//! Averages by the midpoint rule on `n` cells per wingbeat (`n` a multiple of 4, so no
//! cell straddles the quarter-period switches); the kinks of (3.10) move with the body
//! velocity, so the rule's error is `O(n⁻²)`, estimated by `n` against `n/2`.

use crate::error::{Error, NumericsError};
use crate::numerics::field::PeriodicField;
use nalgebra::{SMatrix, SVector};

/// Cells per wingbeat of every average in [`predict`].
pub const CELLS: usize = 2048;

/// What [`predict`] derives for one loop (heading-frame states, the loop's units).
#[derive(Debug, Clone, Copy)]
pub struct Prediction {
    /// `z̄`: the equilibrium of the exact averaged field `F̄` (the mean of the exact wing
    /// forces with (3.10), not the affine map the loop is designed on).
    pub equilibrium: SVector<f64, 9>,
    /// `δ₁ = −J̄⁻¹⟨A η⟩`: the first-order mean offset of the periodic orbit from `z̄`.
    pub first_order: SVector<f64, 9>,
    /// `δ₂`: the second-order terms (module docs), the remainder's estimate.
    pub second_order: SVector<f64, 9>,
    /// `|δ₁(n) − δ₁(n/2)|∞ + |z̄(n) − z̄(n/2)|∞`: the quadrature's error on the prediction.
    pub quadrature_error: f64,
}

/// Midpoint times of `n` cells over one period.
fn cells(period: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| period * (i as f64 + 0.5) / n as f64)
}

/// `F̄(z)` by the midpoint rule on `n` cells.
fn mean_field<F: PeriodicField<9>>(f: &F, z: &SVector<f64, 9>, n: usize) -> SVector<f64, 9> {
    cells(f.period(), n)
        .map(|t| f.eval(t, z))
        .sum::<SVector<f64, 9>>()
        / n as f64
}

/// The equilibrium of `F̄` by Newton from `start` (central differences, step 1e-5,
/// above the rule's jitter as the kinks cross the cells), and `J̄` there.
fn averaged_equilibrium<F: PeriodicField<9>>(
    f: &F,
    start: &SVector<f64, 9>,
    n: usize,
) -> Result<(SVector<f64, 9>, SMatrix<f64, 9, 9>), Error> {
    let field = |z: &SVector<f64, 9>| mean_field(f, z, n);
    let mut z = *start;
    for _ in 0..30 {
        let r = field(&z);
        let j = crate::numerics::differences::central_jacobian_of(field, &z, 1e-5);
        if r.amax() < 1e-10 {
            return Ok((z, j));
        }
        let dz = j.lu().solve(&(-r)).ok_or(NumericsError::Singular {
            context: "averaged loop with (3.10): Newton's Jacobian",
            rank: 8,
            need: 9,
        })?;
        z += dz;
    }
    Err(NumericsError::InvalidArgument {
        name: "averaged loop with (3.10)",
        value: field(&z).amax(),
        reason: "Newton did not reach |F̄| < 1e-10 in 30 steps",
    }
    .into())
}

/// `η` at the midpoints: the zero-mean antiderivative of `F(t, z̄)` (the cell integral
/// to each midpoint, then the mean removed).
fn ripple<F: PeriodicField<9>>(f: &F, z: &SVector<f64, 9>, n: usize) -> Vec<SVector<f64, 9>> {
    let h = f.period() / n as f64;
    let mut acc = SVector::<f64, 9>::zeros();
    let mut eta: Vec<SVector<f64, 9>> = cells(f.period(), n)
        .map(|t| {
            let b = f.eval(t, z);
            let here = acc + b * (0.5 * h);
            acc += b * h;
            here
        })
        .collect();
    let mean = eta.iter().sum::<SVector<f64, 9>>() / n as f64;
    for e in &mut eta {
        *e -= mean;
    }
    eta
}

/// `⟨(F(t, c + η) − F(t, c − η))/2⟩`: the odd part of the ripple's rectification at `c`.
fn odd_rectification<F: PeriodicField<9>>(
    f: &F,
    c: &SVector<f64, 9>,
    eta: &[SVector<f64, 9>],
) -> SVector<f64, 9> {
    let n = eta.len();
    cells(f.period(), n)
        .zip(eta)
        .map(|(t, e)| (f.eval(t, &(c + e)) - f.eval(t, &(c - e))) * 0.5)
        .sum::<SVector<f64, 9>>()
        / n as f64
}

/// The mean over a period of the periodic solution of `ξ̇ = A(t)ξ + F(t, z̄)`, `A(t) =
/// F_z(t, z̄)` by central differences (step 1e-6 on unit directions): RK4 on `n` steps
/// carrying the particular solution from 0 and the fundamental matrix, then
/// `ξ(0) = (I − Φ(T))⁻¹ξ_p(T)`; means by the trapezoid rule on the steps.
fn linear_periodic_mean<F: PeriodicField<9>>(
    f: &F,
    z: &SVector<f64, 9>,
    n: usize,
) -> Result<SVector<f64, 9>, Error> {
    const H: f64 = 1e-6;
    let tp = f.period();
    let dir = |t: f64, c: &SVector<f64, 9>| -> SVector<f64, 9> {
        let s = c.norm();
        if s == 0.0 {
            return SVector::zeros();
        }
        let u = c / s;
        (f.eval(t, &(z + u * H)) - f.eval(t, &(z - u * H))) * (s / (2.0 * H))
    };
    // Columns 0..9: Φ; column 9: ξ_p.
    let rhs = |t: f64, y: &SMatrix<f64, 9, 10>| -> SMatrix<f64, 9, 10> {
        let mut out = SMatrix::<f64, 9, 10>::zeros();
        for j in 0..10 {
            let c: SVector<f64, 9> = y.column(j).into_owned();
            let mut d = dir(t, &c);
            if j == 9 {
                d += f.eval(t, z);
            }
            out.set_column(j, &d);
        }
        out
    };
    let h = tp / n as f64;
    let mut y = SMatrix::<f64, 9, 10>::zeros();
    y.fixed_view_mut::<9, 9>(0, 0)
        .copy_from(&SMatrix::<f64, 9, 9>::identity());
    let mut mean = y * 0.5;
    for k in 0..n {
        let t = k as f64 * h;
        let k1 = rhs(t, &y);
        let k2 = rhs(t + 0.5 * h, &(y + k1 * (0.5 * h)));
        let k3 = rhs(t + 0.5 * h, &(y + k2 * (0.5 * h)));
        let k4 = rhs(t + h, &(y + k3 * h));
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        mean += if k + 1 == n { y * 0.5 } else { y };
    }
    mean /= n as f64;
    let phi = y.fixed_view::<9, 9>(0, 0).into_owned();
    let xp: SVector<f64, 9> = y.column(9).into_owned();
    let x0 = (SMatrix::<f64, 9, 9>::identity() - phi)
        .lu()
        .solve(&xp)
        .ok_or(NumericsError::Singular {
            context: "linear periodic problem: I − Φ(T)",
            rank: 8,
            need: 9,
        })?;
    let mean_phi = mean.fixed_view::<9, 9>(0, 0).into_owned();
    let mean_p: SVector<f64, 9> = mean.column(9).into_owned();
    Ok(mean_p + mean_phi * x0)
}

/// `(z̄, δ₁)` on `n` cells, and `J̄`, `η`.
#[allow(clippy::type_complexity)]
fn first_order<F: PeriodicField<9>>(
    f: &F,
    start: &SVector<f64, 9>,
    n: usize,
) -> Result<
    (
        SVector<f64, 9>,
        SVector<f64, 9>,
        SMatrix<f64, 9, 9>,
        Vec<SVector<f64, 9>>,
    ),
    Error,
> {
    let (z, j) = averaged_equilibrium(f, start, n)?;
    let eta = ripple(f, &z, n);
    let d1 = odd_rectification(f, &z, &eta);
    let delta = j.lu().solve(&(-d1)).ok_or(NumericsError::Singular {
        context: "averaged loop's Jacobian J̄",
        rank: 8,
        need: 9,
    })?;
    Ok((z, delta, j, eta))
}

/// The first-order prediction of the periodic orbit's mean of `f` and its second-order
/// estimate (module docs), Newton for `z̄` started at `start` (the design's trim).
pub fn predict<F: PeriodicField<9>>(f: &F, start: &SVector<f64, 9>) -> Result<Prediction, Error> {
    let (z, d1, j, eta) = first_order(f, start, CELLS)?;
    let (zc, d1c, _, _) = first_order(f, start, CELLS / 2)?;
    let lin = linear_periodic_mean(f, &z, CELLS)?;
    let n = eta.len();
    let q = cells(f.period(), n)
        .zip(&eta)
        .map(|(t, e)| (f.eval(t, &(z + e)) + f.eval(t, &(z - e))) * 0.5 - f.eval(t, &z))
        .sum::<SVector<f64, 9>>()
        / n as f64;
    let x = odd_rectification(f, &(z + d1), &eta) - odd_rectification(f, &z, &eta);
    let c = mean_field(f, &(z + d1), n) - j * d1;
    let pushed = j.lu().solve(&(q + x + c)).ok_or(NumericsError::Singular {
        context: "averaged loop's Jacobian J̄",
        rank: 8,
        need: 9,
    })?;
    Ok(Prediction {
        equilibrium: z,
        first_order: d1,
        second_order: (lin - d1) - pushed,
        quadrature_error: (d1 - d1c).amax() + (z - zc).amax(),
    })
}

/// A loop's exact orbit held to [`predict`]: velocities (heading frame, m/s) only, the
/// quantity of "a straight trajectory with constant velocity" and of the turn's radius.
#[derive(Debug, Clone, Copy)]
pub struct Judged {
    /// The commanded velocity `v*` (the design's trim, heading frame).
    pub commanded: nalgebra::Vector3<f64>,
    /// The exact orbit's mean velocity.
    pub measured: nalgebra::Vector3<f64>,
    /// `z̄ − z*` (velocity part): the design model's own defect at the trim (the affine
    /// map's fit and its lateral force), not an averaging effect.
    pub design_defect: nalgebra::Vector3<f64>,
    /// `δ₁` (velocity part).
    pub first: nalgebra::Vector3<f64>,
    /// `δ₂` (velocity part).
    pub second: nalgebra::Vector3<f64>,
    /// Error of `measured`: the fixed point's error plus the mean's change when the orbit
    /// is shot at tolerances ten times tighter (m/s).
    pub measured_error: f64,
    /// The prediction's quadrature error ([`Prediction::quadrature_error`]: its largest
    /// state component, taken as m/s; conservative for the velocity part).
    pub predicted_error: f64,
    /// Sampled max of `|v(t) − v̄|₂` over the orbit (the velocity ripple; samples only).
    pub ripple: f64,
    /// `z̄`, the whole state (heading-frame velocity m/s, Euler angles rad, rates rad/s).
    pub equilibrium: SVector<f64, 9>,
}

impl Judged {
    /// `|v̄ − z̄|₂`: the measured offset from the exact averaged equilibrium.
    pub fn offset(&self) -> f64 {
        (self.measured - self.commanded - self.design_defect).norm()
    }
    /// `|v̄ − v*|₂`.
    pub fn miss(&self) -> f64 {
        (self.measured - self.commanded).norm()
    }
    /// The figures of a loop judged on the map at its (3.10) trim, with `other` the same
    /// loop designed on another sampling of the map: `|v̄ − v*|`, `|z̄ − v*|`, `|δ₁|`, `|δ₂|`
    /// (m/s) and `|v̄ − v*|` over its derived bound for both samplings. `tag` names the loop.
    pub fn map_at_trim_figures(
        &self,
        other: &Judged,
        e: crate::evidence::Evidence,
        tag: &str,
    ) -> crate::evidence::Evidence {
        e.figure(
            format!("|v̄ − v*| with the map at the trim ({tag}), m/s"),
            self.miss(),
        )
        .figure(
            format!("|z̄ − v*|, the exact averaged equilibrium's defect ({tag}), m/s"),
            self.design_defect.norm(),
        )
        .figure(
            format!("|δ₁|, first-order averaging offset ({tag}), m/s"),
            self.first.norm(),
        )
        .figure(
            format!("|δ₂|, its second-order estimate ({tag}), m/s"),
            self.second.norm(),
        )
        .figure(
            format!("|v̄ − v*| over its derived bound |z̄ − v*| + |δ₁| + |δ₂| ({tag})"),
            self.against_map_bound().0,
        )
        .figure(
            format!("the same, other samples ({tag})"),
            other.against_map_bound().0,
        )
    }

    /// `|v̄ − v*|` over its derived bound `|z̄ − v*| + |δ₁| + |δ₂|`, and that ratio's error
    /// (the measured mean's and the prediction's errors over the bound).
    pub fn against_map_bound(&self) -> (f64, f64) {
        let bound = self.design_defect.norm() + self.derived();
        (
            self.miss() / bound,
            (self.measured_error + self.predicted_error) / bound,
        )
    }

    /// `|δ₁|₂ + |δ₂|₂`: the derived size of the averaging offset at this `T`.
    pub fn derived(&self) -> f64 {
        self.first.norm() + self.second.norm()
    }
    /// `|v̄ − z̄ − δ₁ − δ₂|₂`: what the second-order prediction leaves.
    pub fn beyond_second(&self) -> f64 {
        (self.measured - self.commanded - self.design_defect - self.first - self.second).norm()
    }
}

/// [`predict`] for `lp` and its exact orbit, the orbit re-shot ten times tighter.
pub fn judge(
    lp: &crate::mfi::turn::TurnLoop,
    orbit: &crate::numerics::periodic_orbit::PeriodicOrbit<9>,
) -> Result<Judged, Error> {
    judge_field(lp, &lp.trim.state(), orbit)
}

/// [`judge`] for any heading-frame loop `f` (e.g. [`crate::mfi::turn::TurnLoopWithout310`],
/// the same loop on the wing forces of (3.9)) designed about the trim state `zs` (`v*` in
/// its first three components, m/s): `z̄`, `δ₁`, `δ₂` are those of `f`'s own average.
pub fn judge_field<F: PeriodicField<9>>(
    f: &F,
    zs: &SVector<f64, 9>,
    orbit: &crate::numerics::periodic_orbit::PeriodicOrbit<9>,
) -> Result<Judged, Error> {
    use crate::mfi::body::flapping_shooting;
    use crate::numerics::periodic_orbit::find_periodic_orbit;
    let v3 = |z: &SVector<f64, 9>| nalgebra::Vector3::new(z[0], z[1], z[2]);
    let zs = *zs;
    let p = predict(f, &zs)?;
    let sh = flapping_shooting();
    let tight = find_periodic_orbit(f, &orbit.x0, &sh.tighter(10.0))?;
    let mean = orbit.mean();
    let ripple = orbit
        .samples
        .iter()
        .map(|z| (v3(z) - v3(&mean)).norm())
        .fold(0.0, f64::max);
    Ok(Judged {
        commanded: v3(&zs),
        measured: v3(&mean),
        design_defect: v3(&(p.equilibrium - zs)),
        first: v3(&p.first_order),
        second: v3(&p.second_order),
        measured_error: orbit.fixed_point_error(sh.integrator.rtol)
            + (v3(&tight.mean()) - v3(&mean)).amax(),
        predicted_error: p.quadrature_error,
        ripple,
        equilibrium: p.equilibrium,
    })
}
