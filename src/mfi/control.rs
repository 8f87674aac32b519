//! Hover control designed on the averaged model, eqs. (5.19)–(5.23).
//!
//! State order here is the body's, `x = (p, ṗ, Θ, Θ̇)` (the thesis's (5.21) orders
//! it `(Θ, Θ̇, p, ṗ)`). The blocks are (5.20)'s: (5.21) as printed puts `−(c/m)I` on
//! `p` instead of `ṗ` (erratum E18, `eq-5.21/a-matrix`). Linearizing the averaged model
//! (5.19) at hover with `w̄(v) ≈ w₀ + Wv`, `w₀ = mg ẑ`:
//! `p̈ = −(b/m)ṗ + MΘ + W_f v/m` with `M = [[0, g, 0], [−g, 0, 0], [0, 0, 0]]` and
//! `Θ̈ = I⁻¹W_τ v` (5.20)–(5.21). The feedback is `v = −K x` (the thesis writes
//! `v = K_h x`; the sign is absorbed in `K`), and the flapping insect flies
//! `u = g₀(t) + G(t)v` (5.23) with `v` updated continuously from the state.

use super::body::flapping_rhs;
use super::morphology::Morphology;
pub use super::trim::{CruiseTrim, cruise_trim};
use crate::error::NumericsError;
use crate::model::{PeriodicField, VectorField};
use crate::numerics::lqr::{Lqr, lqr};
use nalgebra::{DMatrix, SMatrix, SVector};

/// `(A, B)` of the linearized averaged hover model (5.21), body state order.
pub fn hover_linearization(
    m: &Morphology,
    w: &SMatrix<f64, 6, 6>,
) -> (SMatrix<f64, 12, 12>, SMatrix<f64, 12, 6>) {
    let mut a = SMatrix::<f64, 12, 12>::zeros();
    let mut b = SMatrix::<f64, 12, 6>::zeros();
    for i in 0..3 {
        a[(i, 3 + i)] = 1.0; // ṗ
        a[(3 + i, 3 + i)] = -m.body_damping / m.mass;
        a[(6 + i, 9 + i)] = 1.0; // Θ̇
    }
    a[(3, 7)] = m.gravity; // ẍ = g θ
    a[(4, 6)] = -m.gravity; // ÿ = −g φ
    for j in 0..6 {
        for i in 0..3 {
            b[(3 + i, j)] = w[(i, j)] / m.mass;
            b[(9 + i, j)] = w[(3 + i, j)] / m.inertia[i];
        }
    }
    (a, b)
}

/// Rank of the controllability matrix `[B, AB, …, A¹¹B]` (relative tolerance 1e-9 after column scaling).
pub fn controllability_rank(
    a: &SMatrix<f64, 12, 12>,
    b: &SMatrix<f64, 12, 6>,
) -> Result<usize, NumericsError> {
    let s = scaled_controllability_singular_values(a, b)?;
    let smax = s.iter().copied().fold(0.0, f64::max);
    Ok(s.iter().filter(|v| **v > 1e-9 * smax).count())
}

/// `σ₁₂/σ₁` of the block-scaled controllability matrix: how far (5.21) is from losing
/// rank (the rank test's margin; round-off puts a rank-deficient matrix near 1e-16).
pub fn controllability_gap(
    a: &SMatrix<f64, 12, 12>,
    b: &SMatrix<f64, 12, 6>,
) -> Result<f64, NumericsError> {
    let s = scaled_controllability_singular_values(a, b)?;
    let smax = s.iter().copied().fold(0.0, f64::max);
    let smin = s.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(smin / smax)
}

fn scaled_controllability_singular_values(
    a: &SMatrix<f64, 12, 12>,
    b: &SMatrix<f64, 12, 6>,
) -> Result<Vec<f64>, NumericsError> {
    let mut c = DMatrix::<f64>::zeros(12, 72);
    let mut blk = *b;
    for k in 0..12 {
        // Scale each block so that powers of A do not swamp the rank test.
        let n = blk.norm().max(1e-300);
        c.view_mut((0, 6 * k), (12, 6)).copy_from(&(blk / n));
        blk = a * blk;
    }
    Ok(crate::numerics::linalg::singular_values(&c)?
        .iter()
        .copied()
        .collect())
}

/// LQR weights by Bryson's rule: `Q = diag(1/x_max²)`, `R = diag(1/v_max²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoverWeights {
    /// Largest acceptable position error, m.
    pub position: f64,
    /// Largest acceptable velocity error, m/s.
    pub velocity: f64,
    /// Largest acceptable attitude error, rad.
    pub angle: f64,
    /// Largest acceptable angular rate, rad/s.
    pub rate: f64,
    /// Largest intended kinematic parameter (|v_i|).
    pub input: f64,
}

impl Default for HoverWeights {
    /// 1 cm, 0.1 m/s, 20°, 10 rad/s, |v| ≤ 0.5: chosen so that the test disturbances
    /// (mm offsets, several degrees) keep ‖v‖∞ ≤ 1 and the closed-loop bandwidth stays an
    /// order of magnitude below the 942 rad/s wingbeat (`eq-5.23/hover-design` measures both).
    fn default() -> Self {
        Self {
            position: 0.01,
            velocity: 0.1,
            angle: 20f64.to_radians(),
            rate: 10.0,
            input: 0.5,
        }
    }
}

/// The hover gain and what it does on the averaged linear model.
#[derive(Debug, Clone, PartialEq)]
pub struct HoverDesign {
    /// `A` of the averaged linear hover model (5.21), state `(p, ṗ, Θ, Θ̇)`.
    pub a: SMatrix<f64, 12, 12>,
    /// `B` of (5.21): the fitted map's `W` entering through `S(0)`.
    pub b: SMatrix<f64, 12, 6>,
    /// The hover gain `K_h` of (5.22): `v = −K_h x`.
    pub k: SMatrix<f64, 6, 12>,
    /// The LQR solution behind `K_h` (Riccati solution, closed-loop eigenvalues).
    pub lqr: Lqr,
}

impl HoverDesign {
    /// Largest |λ| of the closed loop, rad/s (the bandwidth compared with the wingbeat).
    pub fn bandwidth(&self) -> f64 {
        self.lqr
            .closed_loop
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max)
    }
    /// Slowest decay rate of the closed loop, 1/s.
    pub fn slowest_rate(&self) -> f64 {
        self.lqr
            .closed_loop
            .iter()
            .map(|l| -l.re)
            .fold(f64::INFINITY, f64::min)
    }
}

/// LQR on (5.21) with the given weights.
pub fn design_hover(
    m: &Morphology,
    w: &SMatrix<f64, 6, 6>,
    weights: &HoverWeights,
) -> Result<HoverDesign, NumericsError> {
    let (a, b) = hover_linearization(m, w);
    let mut q = DMatrix::<f64>::zeros(12, 12);
    for i in 0..3 {
        q[(i, i)] = weights.position.powi(-2);
        q[(3 + i, 3 + i)] = weights.velocity.powi(-2);
        q[(6 + i, 6 + i)] = weights.angle.powi(-2);
        q[(9 + i, 9 + i)] = weights.rate.powi(-2);
    }
    let r = DMatrix::<f64>::identity(6, 6) * weights.input.powi(-2);
    let ad = DMatrix::from_column_slice(12, 12, a.as_slice());
    let bd = DMatrix::from_column_slice(12, 6, b.as_slice());
    let sol = lqr(&ad, &bd, &q, &r)?;
    let k = SMatrix::<f64, 6, 12>::from_fn(|i, j| sol.k[(i, j)]);
    Ok(HoverDesign { a, b, k, lqr: sol })
}

/// The exact, time-periodic insect under `v = −K x̃` (continuous update), eq. (5.23),
/// hovering at the origin with heading `ψ*` (`heading`, rad; 0 for plain hover).
///
/// Steering on the spot: yaw is a symmetry of the hover dynamics, so the hover gain
/// serves any heading if the error is taken in the target-heading frame:
/// `x̃ = (R_z(−ψ*)p, R_z(−ψ*)ṗ, Θ − (0, 0, ψ*), Θ̇)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoverLoop {
    /// The insect.
    pub morphology: Morphology,
    /// The hover gain `K_h` (5.22).
    pub k: SMatrix<f64, 6, 12>,
    /// The target heading `ψ*` (rad).
    pub heading: f64,
}

impl HoverLoop {
    /// Hover at heading 0.
    pub fn new(morphology: Morphology, k: SMatrix<f64, 6, 12>) -> Self {
        Self {
            morphology,
            k,
            heading: 0.0,
        }
    }

    /// The error state `x̃` in the target-heading frame.
    pub fn error(&self, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        let (s, c) = self.heading.sin_cos();
        let rot = |a: f64, b: f64| (c * a + s * b, -s * a + c * b);
        let mut e = *x;
        (e[0], e[1]) = rot(x[0], x[1]);
        (e[3], e[4]) = rot(x[3], x[4]);
        // Wrap the heading error into (−π, π].
        e[8] = (x[8] - self.heading + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        e
    }

    /// The kinematic parameters flown at state `x`: the command clipped to the unit box
    /// `‖v‖∞ ≤ 1`, where the affine map is trusted (5.17). Checks report
    /// [`HoverLoop::unclipped_command`], so saturation is seen, not hidden.
    pub fn command(&self, x: &SVector<f64, 12>) -> SVector<f64, 6> {
        self.unclipped_command(x).map(|c| c.clamp(-1.0, 1.0))
    }

    /// `sup_t ‖v(t)‖∞` of the unclipped command `v = −K x̃` along a sampled trajectory of the
    /// loop, as an interval: the sampled maximum refined near its peaks, and an upper end for
    /// what lies between samples ([`crate::numerics::compare::sup_along`]). The command is affine in the state, so its
    /// rate is exactly `v(x + ẋτ) − v(x)` over `τ`.
    pub fn command_sup(
        &self,
        sched: &crate::numerics::integrate::Schedule,
        ts: &[f64],
        xs: &[SVector<f64, 12>],
        o: &crate::numerics::integrate::IntegratorOptions,
    ) -> Result<crate::numerics::compare::SupBound, crate::error::Error> {
        let tau = 1e-3;
        Ok(crate::numerics::compare::sup_along(
            self,
            sched,
            ts,
            xs,
            |_, x| self.unclipped_command(x).amax(),
            |t, x| {
                let d = self.eval(t, x);
                (self.unclipped_command(&(x + d * tau)) - self.unclipped_command(x)).amax() / tau
            },
            o,
        )?)
    }

    /// `max ‖v‖∞` of the unclipped command over the states `xs` (an orbit's samples):
    /// above 1 the loop saturates there, outside the box where the affine map (5.17)
    /// is fitted. A sampled maximum (for a bound between samples, [`Self::command_sup`]).
    pub fn peak_unclipped(&self, xs: &[SVector<f64, 12>]) -> f64 {
        xs.iter()
            .map(|x| self.unclipped_command(x).amax())
            .fold(0.0, f64::max)
    }

    /// `−K x̃` before saturation.
    pub fn unclipped_command(&self, x: &SVector<f64, 12>) -> SVector<f64, 6> {
        -(self.k * self.error(x))
    }

    /// The other reading of (5.23): `v` computed from the state at the start of a wingbeat
    /// and held over it (wingbeat-by-wingbeat, §3.2), instead of updated continuously.
    /// One wingbeat `[0, T]` of that loop from `x` (the field is `T`-periodic, so every
    /// wingbeat is this map). The two readings differ in the orbit's offset, not in its
    /// stability (`lemma-4.4.1/thorax-held-v`).
    pub fn held_wingbeat(
        &self,
        x: &SVector<f64, 12>,
        o: &crate::numerics::integrate::IntegratorOptions,
    ) -> Result<SVector<f64, 12>, crate::error::Error> {
        use crate::numerics::integrate::{Schedule, flow};
        let body = super::body::FlappingBody {
            morphology: self.morphology,
            v: self.command(x),
        };
        Ok(flow(
            &body,
            &Schedule::of(&body)?,
            0.0,
            x,
            self.morphology.period(),
            o,
        )?)
    }
}

/// The averaged closed loop `x' = s(x) + S(x) w̄(−Kx)` (5.19)–(5.20) with the exact mean
/// wrench (5.7) by quadrature at every state (not the affine map): the loop Theorem 4.3.1
/// compares the exact [`HoverLoop`] with. A failed quadrature gives a NaN field, which
/// the integrator reports as an error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AveragedHoverLoop {
    /// The insect.
    pub morphology: Morphology,
    /// The hover gain `K_h` (5.22).
    pub k: SMatrix<f64, 6, 12>,
}

impl VectorField<12> for AveragedHoverLoop {
    fn eval(&self, _t: f64, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        let v = -(self.k * x);
        let w = super::wrench::mean_wrench(&self.morphology, &v)
            .map(|m| m.wrench)
            .unwrap_or_else(|_| SVector::repeat(f64::NAN));
        super::body::AveragedBody {
            morphology: self.morphology,
            mean_wrench: w,
        }
        .eval(0.0, x)
    }
}

impl VectorField<12> for HoverLoop {
    fn eval(&self, t: f64, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        flapping_rhs(&self.morphology, &self.command(x), t, x)
    }
}

impl PeriodicField<12> for HoverLoop {
    fn period(&self) -> f64 {
        self.morphology.period()
    }
    /// The nominal kinks (v = 0); they move with v, and the step control handles that.
    fn breakpoints(&self) -> Vec<f64> {
        vec![0.25, 0.5, 0.75]
    }
}

/// The averaged design model about a cruise trim, state `z = (v − v*, Θ − Θ₀, Θ̇)`, by
/// central differences of the nonlinear averaged model with the affine map (step 1e-7).
pub fn cruise_linearization(
    m: &Morphology,
    w0: &SVector<f64, 6>,
    w: &SMatrix<f64, 6, 6>,
    trim: &CruiseTrim,
) -> (SMatrix<f64, 9, 9>, SMatrix<f64, 9, 6>) {
    // A straight cruise is the turn of rate 0 (the heading frame is then the world's).
    super::turn::turn_linearization(m, w0, w, &super::turn::TurnTrim::from_cruise(trim))
}

/// The exact flapping insect in cruise (5.26): [`super::turn::TurnLoop`] about
/// [`super::turn::TurnTrim::from_cruise`] — the turn of rate 0, state `z = (ṗ, Θ, Θ̇)`.
pub type CruiseLoop = super::turn::TurnLoop;

/// LQR for the cruise model with Bryson weights (velocity, angle, rate, input).
pub fn design_cruise(
    a: &SMatrix<f64, 9, 9>,
    b: &SMatrix<f64, 9, 6>,
    weights: &HoverWeights,
) -> Result<(SMatrix<f64, 6, 9>, Lqr), NumericsError> {
    let mut q = DMatrix::<f64>::zeros(9, 9);
    for i in 0..3 {
        q[(i, i)] = weights.velocity.powi(-2);
        q[(3 + i, 3 + i)] = weights.angle.powi(-2);
        q[(6 + i, 6 + i)] = weights.rate.powi(-2);
    }
    let r = DMatrix::<f64>::identity(6, 6) * weights.input.powi(-2);
    let sol = lqr(
        &DMatrix::from_column_slice(9, 9, a.as_slice()),
        &DMatrix::from_column_slice(9, 6, b.as_slice()),
        &q,
        &r,
    )?;
    Ok((SMatrix::<f64, 6, 9>::from_fn(|i, j| sol.k[(i, j)]), sol))
}

/// A design about a steady flight of the averaged model (a cruise trim (5.24) or a banked
/// turn): the trim on an affine map `w₀ + Wv`, the linearization in the heading frame, the
/// LQR gain on it ([`design_cruise`]) and the exact loop (5.26) that flies it.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimDesign {
    /// The trim the loop holds.
    pub trim: super::turn::TurnTrim,
    /// `A` of the linearization about the trim, state `z − z*` (heading frame).
    pub a: SMatrix<f64, 9, 9>,
    /// `B` of the linearization, per unit of `v`.
    pub b: SMatrix<f64, 9, 6>,
    /// The LQR solution behind the gain.
    pub lqr: Lqr,
    /// The exact flapping loop `v = v_trim − K(z − z*)` about the trim.
    pub lp: super::turn::TurnLoop,
}

/// The design about `trim` on the affine map `(w0, w)`: linearization
/// ([`super::turn::turn_linearization`]), LQR with `weights`, the exact loop.
pub fn design_about_trim(
    m: &Morphology,
    w0: &SVector<f64, 6>,
    w: &SMatrix<f64, 6, 6>,
    trim: super::turn::TurnTrim,
    weights: &HoverWeights,
) -> Result<TrimDesign, NumericsError> {
    let (a, b) = super::turn::turn_linearization(m, w0, w, &trim);
    let (k, lqr) = design_cruise(&a, &b, weights)?;
    Ok(TrimDesign {
        trim,
        a,
        b,
        lqr,
        lp: super::turn::TurnLoop {
            morphology: *m,
            trim,
            k,
        },
    })
}

/// The cruise design at `v* = (v_x, 0, v_z)` (m/s) on the affine map `(w0, w)`: the trim
/// of (5.24) ([`cruise_trim`]; an infeasible one is an error), then [`design_about_trim`].
pub fn cruise_design_at(
    m: &Morphology,
    w0: &SVector<f64, 6>,
    w: &SMatrix<f64, 6, 6>,
    vx: f64,
    vz: f64,
    weights: &HoverWeights,
) -> Result<(CruiseTrim, TrimDesign), crate::error::Error> {
    let trim = cruise_trim(m, w0, w, vx, vz)?;
    let d = design_about_trim(m, w0, w, super::turn::TurnTrim::from_cruise(&trim), weights)?;
    Ok((trim, d))
}
