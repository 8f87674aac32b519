//! §3.3.3's thorax model (3.21), `M₀ÿ + B₀ẏ + K₀y = T₀u`, `y = (φ, ϕ)` (stroke and rotation,
//! rad), `u = (u₁, u₂)` (actuator torques, N·m), measured on the crate's matrices.
//!
//! **Assumed, not from the thesis.** The thesis prints no `M₀, B₀, K₀, T₀` ("calculated from
//! the data provided in [4]"). The crate's thorax ([`crate::mfi::actuator::Thorax`]) is one
//! second-order section per angle, `J ÿ + (Jω₀/Q) ẏ + Jω₀² y = u`, `J = 4e-12 kg·m²`,
//! `ω₀ = 2π·150 rad/s`, `Q = 3`: built to have the properties §3.3.3 states. So
//! `eq-3.21/thorax`'s verdicts (stable, decoupled, `|G_ii(jω₀)| = Q|G_ii(0)|`) are
//! demonstrations of the crate's own construction, not evidence about the MFI thorax of
//! [4]; what they measure is that the crate's model is what the text describes.
//!
//! **Harmonics** (`sec-3.3.3/harmonics`): "large Qs would practically remove all higher
//! order harmonics from the input signals and the wing would simply oscillate along the
//! same sinusoidal trajectory". A fixed drive, the crate's feedforward (5.31) at the
//! design `Q = 3` for the kinematics `γ = 1` (stroke) and `β = 1` (rotation), the largest
//! in the unit box, is fed to thoraxes of `Q ∈ {1, 3, 10, 30}` (same `ω₀`, `J`); the
//! periodic response (shooting) is sampled and its harmonics taken by a DFT. At `Q = 3`
//! the response is the tracked kinematics itself. Measure: the total harmonic distortion
//! `THD = √(Σ_{k≥2}|c_k|²)/|c₁|` (and the second and third harmonic ratios), against the
//! transfer function's prediction `|V_k G(jkω)|`.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::actuator::Thorax;
use crate::mfi::kinematics::{WingParams, wing_accelerations, wing_state};
use crate::mfi::morphology::Morphology;
use crate::model::{PeriodicField, VectorField};
use crate::numerics::integrate::{Schedule, sample};
use crate::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use nalgebra::{Complex, Matrix2, SVector};

/// `(M₀, B₀, K₀, T₀)` of (3.21) for one wing's `(φ, ϕ)`: the crate's sections on the
/// diagonal (kg·m², N·m·s, N·m per rad; `T₀` dimensionless).
pub fn thorax_matrices(t: &Thorax) -> (Matrix2<f64>, Matrix2<f64>, Matrix2<f64>, Matrix2<f64>) {
    let j = t.inertia;
    (
        Matrix2::identity() * j,
        Matrix2::identity() * (j * t.omega0 / t.q),
        Matrix2::identity() * (j * t.omega0 * t.omega0),
        Matrix2::identity(),
    )
}

/// `G(jω) = (K₀ − ω²M₀ + jωB₀)⁻¹T₀` (rad per N·m), by the 2×2 inverse; `None` if singular.
pub fn transfer(
    mats: &(Matrix2<f64>, Matrix2<f64>, Matrix2<f64>, Matrix2<f64>),
    omega: f64,
) -> Option<Matrix2<Complex<f64>>> {
    let (m, b, k, t) = mats;
    let d = Matrix2::from_fn(|i, j| {
        Complex::new(k[(i, j)] - omega * omega * m[(i, j)], omega * b[(i, j)])
    });
    let det = d[(0, 0)] * d[(1, 1)] - d[(0, 1)] * d[(1, 0)];
    if det.norm() == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = Matrix2::new(d[(1, 1)], -d[(0, 1)], -d[(1, 0)], d[(0, 0)]) / det;
    Some(inv * t.map(|x| Complex::new(x, 0.0)))
}

/// Points per unit of `ln ω` on the frequency grid: 40Q, so a resonance of half-width
/// `ω₀/2Q` (relative `1/2Q`) holds about 20 points.
fn grid(q: f64) -> Vec<f64> {
    let (lo, hi) = (
        (2.0 * std::f64::consts::PI).ln(),
        (2.0 * std::f64::consts::PI * 1e5).ln(),
    );
    let n = ((hi - lo) * 40.0 * q.max(1.0)).ceil() as usize;
    (0..=n)
        .map(|i| (lo + (hi - lo) * i as f64 / n as f64).exp())
        .collect()
}

/// `eq-3.21/thorax`: stability, decoupling and the resonance gain of the crate's (3.21).
pub fn thorax_model() -> Result<Evidence, Error> {
    let t = Thorax::blowfly();
    let mats = thorax_matrices(&t);
    let (m, b, k, _) = mats;
    let minv = m
        .try_inverse()
        .ok_or(crate::error::NumericsError::Singular {
            context: "M₀ of (3.21)",
            rank: 1,
            need: 2,
        })?;
    // The state matrix [[0, I], [−M⁻¹K, −M⁻¹B]], state (y, ẏ).
    let mut a = nalgebra::DMatrix::<f64>::zeros(4, 4);
    let (mk, mb) = (minv * k, minv * b);
    for i in 0..2 {
        a[(i, 2 + i)] = 1.0;
        for j in 0..2 {
            a[(2 + i, j)] = -mk[(i, j)];
            a[(2 + i, 2 + j)] = -mb[(i, j)];
        }
    }
    let eig = crate::numerics::linalg::balanced_eigenvalues(&a)?;
    let max_re = eig.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    let eig_err = 8.0 * f64::EPSILON * a.amax();
    let g0 = transfer(&mats, 0.0).ok_or(crate::error::NumericsError::Singular {
        context: "K₀ of (3.21)",
        rank: 1,
        need: 2,
    })?;
    let (mut coupling, mut mismatch, mut peak, mut peak_w) = (0.0f64, 0.0f64, 0.0f64, 0.0);
    let w = grid(t.q);
    for &om in &w {
        let g = transfer(&mats, om).ok_or(crate::error::NumericsError::Singular {
            context: "K₀ − ω²M₀ + jωB₀ of (3.21)",
            rank: 1,
            need: 2,
        })?;
        coupling = coupling
            .max(g[(0, 1)].norm() / g[(0, 0)].norm())
            .max(g[(1, 0)].norm() / g[(1, 1)].norm());
        mismatch = mismatch.max((g[(0, 0)].norm() - g[(1, 1)].norm()).abs() / g[(0, 0)].norm());
        let r = g[(0, 0)].norm() / g0[(0, 0)].norm();
        if r > peak {
            (peak, peak_w) = (r, om);
        }
    }
    let g_res = transfer(&mats, t.omega0).ok_or(crate::error::NumericsError::Singular {
        context: "(3.21) at ω₀",
        rank: 1,
        need: 2,
    })?;
    let (r0, r1) = (
        g_res[(0, 0)].norm() / g0[(0, 0)].norm(),
        g_res[(1, 1)].norm() / g0[(1, 1)].norm(),
    );
    let ratio = if (r0 - t.q).abs() >= (r1 - t.q).abs() {
        r0
    } else {
        r1
    };
    // A second-order section peaks at ω₀√(1 − 1/2Q²) with Q/√(1 − 1/4Q²): the grid's max is
    // below this sup, within its curvature over half a grid step.
    let sup = t.q / (1.0 - 1.0 / (4.0 * t.q * t.q)).sqrt();
    let sup_w = t.omega0 * (1.0 - 1.0 / (2.0 * t.q * t.q)).sqrt();
    let ratio_err = 16.0 * f64::EPSILON * t.q;
    Ok(Evidence::new(
        "eq-3.21/thorax",
        "(3.21) is a stable linear MIMO system, almost decoupled at all frequencies (|G₁₁| ≃ |G₂₂| ≫ |G₁₂| ≃ |G₂₁|), with |G_ii(j2πf₀)| ≃ Q|G_ii(0)| for Q = 3 at f₀ = 150 Hz: on the crate's thorax, whose matrices are assumed (one section per angle), so every verdict is a demonstration of that construction",
    )
    .reading("M₀ = J I, B₀ = (Jω₀/Q) I, K₀ = Jω₀² I, T₀ = I with J = 4e-12 kg·m², ω₀ = 2π·150 rad/s, Q = 3 (mfi::actuator::Thorax::blowfly; assumed: the thesis prints no matrices); frequency grid 1 Hz–100 kHz, 40Q points per unit of ln ω")
    .figure("max Re λ of [[0, I], [−M⁻¹K, −M⁻¹B]], 1/s", max_re)
    .figure("−ω₀/2Q, 1/s", -t.omega0 / (2.0 * t.q))
    .figure("frequency grid points", w.len() as f64)
    .figure_with_floor("max over the grid of |G₁₂|/|G₁₁|, |G₂₁|/|G₂₂|", coupling, 1e-12)
    .figure_with_floor("max over the grid of ||G₁₁| − |G₂₂||/|G₁₁|", mismatch, 1e-12)
    .figure("|G_ii(j2πf₀)|/|G_ii(0)| (the one farther from Q)", ratio)
    .figure("max over the grid of |G₁₁|/|G₁₁(0)|", peak)
    .figure("its frequency over f₀", peak_w / t.omega0)
    .figure("analytic sup Q/√(1 − 1/4Q²)", sup)
    .figure("at ω₀√(1 − 1/2Q²), over f₀", sup_w / t.omega0)
    .below("stable: max Re λ < 0", "§3.3.3: '(3.21) is a stable linear MIMO system'", max_re, 0.0)
    .error(eig_err, "eigenvalues of the balanced 4×4 matrix: 8ε max|a|")
    .demonstration()
    .at_most(
        "decoupled: |G₁₂|/|G₁₁| ≤ 0.1 at every grid frequency (≫ read as a factor 10)",
        "§3.3.3: |G₁₁| ≃ |G₂₂| ≫ |G₁₂| ≃ |G₂₁| ∀ω; the crate's B₀, K₀, M₀ are diagonal, so G₁₂ ≡ 0 and the grid's max is exact",
        coupling,
        0.1,
    )
    .demonstration()
    .within(
        "|G_ii(j2πf₀)| = Q|G_ii(0)|, Q = 3",
        "§3.3.3; exact for a second-order section at ω₀ (the damping term alone: |Jω₀²/Q|⁻¹ against |Jω₀²|⁻¹)",
        ratio,
        t.q,
        1e-9,
    )
    .error(ratio_err, "round-off of the 2×2 complex inverse: 16εQ")
    .demonstration()
    .at_most(
        "the grid's max of |G₁₁|/|G₁₁(0)| is at most the analytic sup, and within 1e-4 of it",
        "a second-order section's peak; the grid has ~20 points per resonance half-width",
        sup - peak,
        1e-4,
    )
    .demonstration())
}

/// Which angle of the wing a drive acts on.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Angle {
    Stroke,
    Rotation,
}

/// One angle of a thorax of quality `response.q` driven by the feedforward (5.31) that the
/// design thorax `drive` computes for the kinematics `p`: state `(y, ẏ)`, rad and rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
struct DrivenAngle {
    response: Thorax,
    drive: Thorax,
    period: f64,
    p: WingParams,
    angle: Angle,
}

impl DrivenAngle {
    /// The drive torque `V(t)`, N·m.
    fn torque(&self, t: f64) -> f64 {
        let w = wing_state(t, self.period, &self.p);
        let (sdd, rdd) = wing_accelerations(t, self.period, &self.p);
        match self.angle {
            Angle::Stroke => self.drive.torque(w.stroke, w.stroke_rate, sdd),
            Angle::Rotation => self.drive.torque(w.rotation, w.rotation_rate, rdd),
        }
    }
}

impl VectorField<2> for DrivenAngle {
    fn eval(&self, t: f64, x: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::<f64, 2>::new(x[1], self.response.acceleration(x[0], x[1], self.torque(t)))
    }
}

impl PeriodicField<2> for DrivenAngle {
    fn period(&self) -> f64 {
        self.period
    }
    /// The kinematics' `g_γ = (π/15)|sin πt/T|³` has a jump in its third derivative at
    /// `t = 0`, the period's start: no interior kink.
    fn breakpoints(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// `|c_k|` for `k = 0 … n/2 − 1` of `n` samples of one period.
fn harmonics(xs: &[f64]) -> Vec<f64> {
    let n = xs.len();
    (0..n / 2)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, x) in xs.iter().enumerate() {
                let a = 2.0 * std::f64::consts::PI * (k * i) as f64 / n as f64;
                re += x * a.cos();
                im -= x * a.sin();
            }
            (re * re + im * im).sqrt() * 2.0 / n as f64
        })
        .collect()
}

/// `(THD, |c₂|/|c₁|, |c₃|/|c₁|)` of harmonics `c`.
fn distortion(c: &[f64]) -> (f64, f64, f64) {
    let thd = c[2..].iter().map(|x| x * x).sum::<f64>().sqrt() / c[1];
    (thd, c[2] / c[1], c[3] / c[1])
}

/// Samples per period of the DFT (and half of it, for its error).
const DFT_SAMPLES: usize = 512;

/// The qualities measured.
pub const QUALITIES: [f64; 4] = [1.0, 3.0, 10.0, 30.0];

/// `sec-3.3.3/harmonics`: the harmonic content of the wing's response to a fixed drive
/// against the thorax's `Q` (module docs).
pub fn harmonics_against_q() -> Result<Evidence, Error> {
    let m = Morphology::blowfly()?;
    let design = Thorax::blowfly();
    let period = m.period();
    let om = 2.0 * std::f64::consts::PI / period;
    let mut e = Evidence::new(
        "sec-3.3.3/harmonics",
        "large Qs would practically remove all higher order harmonics from the input signals and the wing would simply oscillate along the same sinusoidal trajectory: the response's harmonic distortion to a fixed drive falls with Q, and the wing moves sinusoidally (THD < 1 %) at the large Qs",
    )
    .reading("the drive is the feedforward (5.31) of the design thorax (Q = 3, ω₀ = 2π·150 rad/s, J = 4e-12 kg·m², assumed) for γ = 1 (stroke) and β = 1 (rotation) at the 150 Hz wingbeat (the resonance), fixed while Q varies with ω₀ and J; THD = √(Σ_{k≥2}|c_k|²)/|c₁| of the periodic response by a 512-point DFT; 'practically remove all … sinusoidal' read as THD < 1 % (stated); 'large' read as Q = 10 and 30, against Q = 1 and 3");
    let (mut worst_large, mut err_large) = (0.0f64, 0.0f64);
    let (mut worst_pred, mut err_pred) = (0.0f64, 0.0f64);
    let mut monotone = true;
    for (angle, p, name) in [
        (
            Angle::Stroke,
            WingParams {
                gamma: 1.0,
                beta: 0.0,
                rho: 0.0,
            },
            "stroke, γ = 1",
        ),
        (
            Angle::Rotation,
            WingParams {
                gamma: 0.0,
                beta: 1.0,
                rho: 0.0,
            },
            "rotation, β = 1",
        ),
    ] {
        // The drive's own harmonics (N·m), for the transfer function's prediction.
        let probe = DrivenAngle {
            response: design,
            drive: design,
            period,
            p,
            angle,
        };
        let vs: Vec<f64> = (0..4 * DFT_SAMPLES)
            .map(|i| probe.torque(period * i as f64 / (4 * DFT_SAMPLES) as f64))
            .collect();
        let cv = harmonics(&vs);
        let (thd_drive, _, _) = distortion(&cv);
        e = e.figure(format!("THD of the drive torque ({name})"), thd_drive);
        let mut last = f64::INFINITY;
        for q in QUALITIES {
            let response = Thorax { q, ..design };
            let f = DrivenAngle {
                response,
                drive: design,
                period,
                p,
                angle,
            };
            let sh = ShootingOptions::default();
            let orbit = find_periodic_orbit(&f, &SVector::zeros(), &sh)?;
            let sched = Schedule::of(&f)?;
            let run = |n: usize| -> Result<(Vec<f64>, f64), Error> {
                let times: Vec<f64> = (1..=n).map(|i| period * i as f64 / n as f64).collect();
                let xs = sample(&f, &sched, 0.0, &orbit.x0, &times, &sh.integrator)?;
                // Start the list at t = 0 (x(T) = x(0) on the orbit).
                let mut ys: Vec<f64> = xs.iter().map(|x| x[0]).collect();
                ys.rotate_right(1);
                let closure = (xs[n - 1] - orbit.x0).amax();
                Ok((ys, closure))
            };
            let (ys, closure) = run(DFT_SAMPLES)?;
            let (ys2, _) = run(DFT_SAMPLES / 2)?;
            let c = harmonics(&ys);
            let c2 = harmonics(&ys2);
            let (thd, h2, h3) = distortion(&c);
            let (thd2, _, _) = distortion(&c2);
            // The transfer function's prediction from the drive's harmonics.
            let g = |k: usize| {
                let d = Complex::new(
                    response.inertia * (response.omega0.powi(2) - (k as f64 * om).powi(2)),
                    response.inertia * response.omega0 / response.q * k as f64 * om,
                );
                1.0 / d.norm()
            };
            let pred: Vec<f64> = (0..cv.len().min(c.len())).map(|k| cv[k] * g(k)).collect();
            let (thd_pred, _, _) = distortion(&pred);
            let err = (thd - thd2).abs() + closure / c[1];
            worst_pred = worst_pred.max((thd - thd_pred).abs() / thd_pred);
            err_pred = err_pred.max(err / thd_pred);
            if q >= 10.0 {
                if thd > worst_large {
                    worst_large = thd;
                    err_large = err;
                }
                err_large = err_large.max(err);
            }
            monotone &= thd < last;
            last = thd;
            let tag = format!("{name}, Q = {q}");
            e = e
                .figure(format!("THD of the response ({tag})"), thd)
                .figure(format!("|c₂|/|c₁| ({tag})"), h2)
                .figure(format!("|c₃|/|c₁| ({tag})"), h3)
                .figure(format!("fundamental amplitude |c₁|, rad ({tag})"), c[1])
                .diagnostic(format!("error of the THD ({tag})"), err);
        }
    }
    Ok(e
        .at_most(
            "the measured THD is the transfer function's |V_k G(jkω)| to 1e-3 (relative, largest over Q and angles)",
            "(3.21) is linear: each harmonic of the drive passes with gain |G(jkω)|; 1e-3 chosen, 20 times the error",
            worst_pred,
            1e-3,
        )
        .error(err_pred, "the DFT on 512 against 256 samples, and the orbit's closure over |c₁|, relative to the THD")
        .require("the THD falls with Q at every step (Q = 1, 3, 10, 30), for both angles", "§3.3.3: large Qs remove the higher harmonics", monotone)
        .demonstration()
        .below(
            "the wing oscillates sinusoidally at the large Qs: THD < 1 % at Q = 10 and 30 (largest over both angles)",
            "§3.3.3: 'large Qs would practically remove all higher order harmonics'; 1 % stated",
            worst_large,
            0.01,
        )
        .error(err_large, "the DFT on 512 against 256 samples, and the orbit's closure over |c₁|"))
}
