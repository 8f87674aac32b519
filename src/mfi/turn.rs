//! The banked turn (§5.2, steering "by performing a banking maneuver while
//! translating"): a steady coordinated turn of the averaged model, its linearization,
//! and the exact flapping loop, in the frame that turns with the commanded heading.
//!
//! **Frame.** Yaw is a symmetry of (5.1) and of the wing forces (gravity and the linear
//! damping are isotropic in the horizontal plane), so in the heading frame rotating at
//! the commanded rate `Ω` the turn is a steady state. State `z = (ṽ, Θ̃, Θ̇)`: the world
//! velocity in the heading frame, the Euler angles with `ψ̃ = ψ − Ωt`, and the Euler
//! rates. With `x(z)` the body state at heading `ψ̃` and velocity `ṽ`,
//! `dṽ/dt = p̈(x) − Ω ẑ × ṽ`, `dΘ̃/dt = Θ̇ − Ω ẑ`, `dΘ̇/dt = Θ̈(x)`.
//!
//! **Trim** (the thesis gives no formulas; derived here like (5.24)). At speed `V`
//! along the heading, `ṗ = (V, 0, 0)`, the world force must be
//! `F = m Ω ẑ × ṗ + b ṗ + mg ẑ = (bV, mΩV, mg)`, supplied along the body's z axis:
//! `R(Θ)ẑ = (cos φ sin θ, −sin φ, cos φ cos θ) = F/|F|` gives the bank `φ = −asin(mΩV/|F|)`
//! and pitch `θ = atan(bV/mg)`; the Euler rates are `(0, 0, Ω)`, so the body rate
//! `ω = W(Θ)(0, 0, Ω)` is constant and the torque must be `ω × Iω`. The kinematic
//! parameters are the minimum-norm solution of the affine map's rows
//! `(f_x, f_z, τ) = (0, |F|, ω × Iω)` (the lateral force is not controllable, (5.18)).

use super::body::{flapping_rhs, flapping_rhs_without_body_velocity, rigid_body_rhs};
use super::morphology::Morphology;
use super::trim::CruiseTrim;
use crate::error::Error;
use crate::model::{PeriodicField, VectorField};
use nalgebra::{SMatrix, SVector, Vector3};

/// A steady banked turn of the averaged model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnTrim {
    /// Speed along the heading, m/s.
    pub speed: f64,
    /// Vertical speed, m/s (0 for the level turn; a cruise trim may climb).
    pub climb: f64,
    /// Commanded turn rate `Ω`, rad/s (positive: counter-clockwise seen from above).
    pub rate: f64,
    /// Bank (roll) angle, rad.
    pub bank: f64,
    /// Pitch, rad.
    pub pitch: f64,
    /// `|F|`, N.
    pub thrust: f64,
    /// Kinematic parameters of the trim (minimum norm on the affine map).
    pub v: SVector<f64, 6>,
}

impl TurnTrim {
    /// The trim state `z* = ((V, 0, v_z), (φ_b, θ, 0), (0, 0, Ω))`.
    pub fn state(&self) -> SVector<f64, 9> {
        SVector::<f64, 9>::from([
            self.speed, 0.0, self.climb, self.bank, self.pitch, 0.0, 0.0, 0.0, self.rate,
        ])
    }

    /// The turn radius `V/Ω`, m.
    pub fn radius(&self) -> f64 {
        self.speed / self.rate
    }

    /// A straight cruise (5.24) as the turn of rate 0: its linearization and loop are
    /// this module's with `Ω = 0` (the heading frame is then the world's).
    pub fn from_cruise(c: &CruiseTrim) -> Self {
        Self {
            speed: c.velocity[0],
            climb: c.velocity[2],
            rate: 0.0,
            bank: 0.0,
            pitch: c.pitch,
            thrust: c.thrust,
            v: c.v,
        }
    }
}

/// The level turn trim on the affine map `w₀ + Wv` (module docs). A trim needing
/// `‖v‖∞ > 1` is refused, as in [`super::trim::cruise_trim`].
pub fn turn_trim(
    m: &Morphology,
    w0: &SVector<f64, 6>,
    w: &SMatrix<f64, 6, 6>,
    speed: f64,
    rate: f64,
) -> Result<TurnTrim, Error> {
    let speed = crate::error::finite("speed", speed)?;
    let rate = crate::error::finite("rate", rate)?;
    let f = Vector3::new(m.body_damping * speed, m.mass * rate * speed, m.f0());
    let thrust = f.norm();
    let bank = -(f[1] / thrust).asin();
    let pitch = f[0].atan2(f[2]);
    let euler = Vector3::new(bank, pitch, 0.0);
    let omega = super::body::euler_to_body_rate(&euler) * Vector3::new(0.0, 0.0, rate);
    let inertia = Vector3::from(m.inertia);
    let tau = omega.cross(&inertia.component_mul(&omega));
    let v = super::trim::trim_parameters(
        w0,
        w,
        [0.0, thrust, tau[0], tau[1], tau[2]],
        "commanded turn",
        rate * speed,
    )?;
    Ok(TurnTrim {
        speed,
        climb: 0.0,
        rate,
        bank,
        pitch,
        thrust,
        v,
    })
}

/// The body state of heading-frame state `z`.
fn body_state(z: &SVector<f64, 9>) -> SVector<f64, 12> {
    let mut x = SVector::<f64, 12>::zeros();
    x.fixed_rows_mut::<9>(3).copy_from(z);
    x
}

/// `dz/dt` from the body's `ẋ` (module docs).
fn heading_frame(z: &SVector<f64, 9>, dx: &SVector<f64, 12>, rate: f64) -> SVector<f64, 9> {
    let mut out = SVector::<f64, 9>::from_fn(|i, _| dx[3 + i]);
    // −Ω ẑ × ṽ = Ω(v_y, −v_x, 0).
    out[0] += rate * z[1];
    out[1] -= rate * z[0];
    out[5] -= rate;
    out
}

/// The heading-frame averaged dynamics at the trim, `dz/dt(z*)` with the affine map: zero
/// but for the map's small lateral force `f_y(v_trim)`, which the trim cannot cancel.
pub fn turn_residual(
    m: &Morphology,
    w0: &SVector<f64, 6>,
    w: &SMatrix<f64, 6, 6>,
    trim: &TurnTrim,
) -> SVector<f64, 9> {
    let z = trim.state();
    heading_frame(
        &z,
        &rigid_body_rhs(m, &body_state(&z), &(w0 + w * trim.v)),
        trim.rate,
    )
}

/// The averaged design model about the turn trim, by central differences (step 1e-7)
/// of the heading-frame averaged dynamics with the affine map; state `z − z*`.
pub fn turn_linearization(
    m: &Morphology,
    w0: &SVector<f64, 6>,
    w: &SMatrix<f64, 6, 6>,
    trim: &TurnTrim,
) -> (SMatrix<f64, 9, 9>, SMatrix<f64, 9, 6>) {
    turn_linearization_with_step(m, w0, w, trim, 1e-7)
}

/// [`turn_linearization`] with central differences of step `h` (state units: m/s, rad,
/// rad/s; and per unit of `v`): a second step gives the differences' error.
pub fn turn_linearization_with_step(
    m: &Morphology,
    w0: &SVector<f64, 6>,
    w: &SMatrix<f64, 6, 6>,
    trim: &TurnTrim,
    h: f64,
) -> (SMatrix<f64, 9, 9>, SMatrix<f64, 9, 6>) {
    let f = |dz: &SVector<f64, 9>, v: &SVector<f64, 6>| {
        let z = trim.state() + dz;
        let x = body_state(&z);
        heading_frame(&z, &rigid_body_rhs(m, &x, &(w0 + w * v)), trim.rate)
    };
    use crate::numerics::differences::central_jacobian_of;
    let z0 = SVector::<f64, 9>::zeros();
    (
        central_jacobian_of(|dz| f(dz, &trim.v), &z0, h),
        central_jacobian_of(|v| f(&z0, v), &trim.v, h),
    )
}

/// The exact flapping insect in the turn, `v = v_trim − K(z − z*)` clipped to the unit
/// box, in the heading frame (so the loop is `T`-periodic).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnLoop {
    /// The insect.
    pub morphology: Morphology,
    /// The turn's trim `(v_trim, z*)`.
    pub trim: TurnTrim,
    /// The turn gain `K` on the 9-state heading-frame error.
    pub k: SMatrix<f64, 6, 9>,
}

impl TurnLoop {
    /// The command before saturation.
    pub fn unclipped_command(&self, z: &SVector<f64, 9>) -> SVector<f64, 6> {
        let mut dz = z - self.trim.state();
        // Heading error wrapped into (−π, π].
        dz[5] = (dz[5] + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        self.trim.v - self.k * dz
    }

    /// `beats` wingbeats from `z0` (finite) at `t = 0`: the final state and the largest
    /// unclipped `‖v‖∞` seen at the wingbeat ends (saturation reported, not hidden).
    pub fn settle(
        &self,
        z0: &SVector<f64, 9>,
        beats: usize,
        o: &crate::numerics::integrate::IntegratorOptions,
    ) -> Result<(SVector<f64, 9>, f64), Error> {
        settle_field(self, self, z0, beats, o)
    }

    /// The flown parameters, clipped to `‖v‖∞ ≤ 1`.
    pub fn command(&self, z: &SVector<f64, 9>) -> SVector<f64, 6> {
        self.unclipped_command(z).map(|c| c.clamp(-1.0, 1.0))
    }
}

impl VectorField<9> for TurnLoop {
    fn eval(&self, t: f64, z: &SVector<f64, 9>) -> SVector<f64, 9> {
        let dx = flapping_rhs(&self.morphology, &self.command(z), t, &body_state(z));
        heading_frame(z, &dx, self.trim.rate)
    }
}

impl PeriodicField<9> for TurnLoop {
    fn period(&self) -> f64 {
        self.morphology.period()
    }
    fn breakpoints(&self) -> Vec<f64> {
        vec![0.25, 0.5, 0.75]
    }
}

/// `beats` wingbeats of `field` (the loop `lp`, possibly with other wing forces) from `z0`:
/// the final state and the largest unclipped `‖v‖∞` of `lp` at the wingbeat ends.
fn settle_field<F: PeriodicField<9>>(
    field: &F,
    lp: &TurnLoop,
    z0: &SVector<f64, 9>,
    beats: usize,
    o: &crate::numerics::integrate::IntegratorOptions,
) -> Result<(SVector<f64, 9>, f64), Error> {
    use crate::numerics::integrate::{Schedule, flow};
    // Checked here, not only by `flow`: with 0 beats z0 is the answer.
    if let Some(&bad) = z0.iter().find(|v| !v.is_finite()) {
        return Err(crate::error::NumericsError::InvalidArgument {
            name: "z0",
            value: bad,
            reason: "must be finite",
        }
        .into());
    }
    let sched = Schedule::of(field)?;
    let t = lp.morphology.period();
    let (mut z, mut peak) = (*z0, 0.0f64);
    for i in 0..beats {
        z = flow(field, &sched, i as f64 * t, &z, (i + 1) as f64 * t, o)?;
        peak = peak.max(lp.unclipped_command(&z).amax());
    }
    Ok((z, peak))
}

/// [`TurnLoop`] with the wing forces of (3.9), the body's velocity left out of the wings'
/// airspeed ([`flapping_rhs_without_body_velocity`]): the exact loop of the design model's
/// assumption, for measuring what (3.10) does (`eq-5.26/cruise-body-velocity`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnLoopWithout310(pub TurnLoop);

impl TurnLoopWithout310 {
    /// As [`TurnLoop::settle`].
    pub fn settle(
        &self,
        z0: &SVector<f64, 9>,
        beats: usize,
        o: &crate::numerics::integrate::IntegratorOptions,
    ) -> Result<(SVector<f64, 9>, f64), Error> {
        settle_field(self, &self.0, z0, beats, o)
    }
}

impl VectorField<9> for TurnLoopWithout310 {
    fn eval(&self, t: f64, z: &SVector<f64, 9>) -> SVector<f64, 9> {
        let lp = &self.0;
        let dx =
            flapping_rhs_without_body_velocity(&lp.morphology, &lp.command(z), t, &body_state(z));
        heading_frame(z, &dx, lp.trim.rate)
    }
}

impl PeriodicField<9> for TurnLoopWithout310 {
    fn period(&self) -> f64 {
        self.0.morphology.period()
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.0.breakpoints()
    }
}
