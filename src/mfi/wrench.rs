//! The aerodynamic wrench on the body, (3.15)–(3.17) and the fixed stroke-plane
//! transform, and its mean over one wingbeat, eq. (5.7).

use super::aero::{Side, wing_force_vector};
use super::kinematics::{WingParams, basis, split, wing_state, wing_state_at};
use super::morphology::Morphology;
use crate::error::NumericsError;
use crate::numerics::quadrature::GaussLegendre;
use nalgebra::{Matrix3, SVector, Vector3};
use std::f64::consts::PI;

/// Rotation from the stroke-plane frame to the body frame (`R_cbᵀ` of §3.3.2):
/// a tilt about the body y axis.
pub fn stroke_plane_rotation(m: &Morphology) -> Matrix3<f64> {
    // The default horizontal stroke plane needs no trigonometry on the hot path.
    if m.stroke_plane_tilt == 0.0 {
        return Matrix3::identity();
    }
    let (s, c) = m.stroke_plane_tilt.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// The wrench `(f_a^b, τ_a^b)` about the centre of mass, body frame, at time `t`,
/// for kinematic parameters `v` and body velocity `v_body` (body frame, (3.10)).
pub fn wrench_at(
    m: &Morphology,
    v: &SVector<f64, 6>,
    t: f64,
    v_body: &Vector3<f64>,
) -> SVector<f64, 6> {
    let (pr, pl) = split(v);
    wrench_of(m, &pr, &pl, t, v_body)
}

fn wrench_of(
    m: &Morphology,
    pr: &WingParams,
    pl: &WingParams,
    t: f64,
    v_body: &Vector3<f64>,
) -> SVector<f64, 6> {
    wrench_with(m, &stroke_plane_rotation(m), pr, pl, t, v_body)
}

fn wrench_with(
    m: &Morphology,
    rot: &Matrix3<f64>,
    pr: &WingParams,
    pl: &WingParams,
    t: f64,
    v_body: &Vector3<f64>,
) -> SVector<f64, 6> {
    let origin = Vector3::from(m.stroke_plane_origin);
    let v_sp = rot.transpose() * v_body;
    let period = m.period();
    let mut f = Vector3::zeros();
    let mut tau = Vector3::zeros();
    let b = basis(t, period);
    for (side, p) in [(Side::Right, pr), (Side::Left, pl)] {
        let w = wing_state_at(&b, p);
        let (force, cop) = wing_force_vector(m, side, &w, &v_sp);
        let fb = rot * force;
        f += fb;
        tau += (origin + rot * cop).cross(&fb);
    }
    SVector::<f64, 6>::new(f[0], f[1], f[2], tau[0], tau[1], tau[2])
}

/// The wrench from the wings' actual angles and rates (right, left), e.g. as the
/// thorax actuators deliver them rather than as the kinematics command.
pub fn wrench_from_states(
    m: &Morphology,
    right: &super::kinematics::WingState,
    left: &super::kinematics::WingState,
    v_body: &Vector3<f64>,
) -> SVector<f64, 6> {
    let rot = stroke_plane_rotation(m);
    let origin = Vector3::from(m.stroke_plane_origin);
    let v_sp = rot.transpose() * v_body;
    let mut f = Vector3::zeros();
    let mut tau = Vector3::zeros();
    for (side, w) in [(Side::Right, right), (Side::Left, left)] {
        let (force, cop) = wing_force_vector(m, side, w, &v_sp);
        let fb = rot * force;
        f += fb;
        tau += (origin + rot * cop).cross(&fb);
    }
    SVector::<f64, 6>::new(f[0], f[1], f[2], tau[0], tau[1], tau[2])
}

/// Phases in (0, 1) where the integrand has a kink, for one wing: stroke reversals
/// (`φ̇ = 0`, where the flow direction flips), flips (`ϕ = 0`), and the switch of
/// `C_T` (`|ϕ| = π/4`, i.e. α = 45°).
///
/// One pass of 48 samples brackets the sign changes of `φ̇`, `ϕ` and `ϕ̇`; each is
/// refined by the Illinois false-position method to round-off. The `|ϕ| = π/4`
/// crossings are then sought between consecutive extrema of `ϕ` (where `ϕ` is
/// monotone, so each has at most one), which also finds the close pairs that a
/// nearly tangent excursion past 45° makes and plain sampling would miss.
pub fn kinks(period: f64, p: &WingParams) -> Vec<f64> {
    kinks_of(period, std::slice::from_ref(p))
}

/// [`kinks`] of several wings at once, sharing the sampled basis functions.
pub fn kinks_of(period: f64, wings: &[WingParams]) -> Vec<f64> {
    const N: usize = 48;
    let mut out = Vec::new();
    let mut extrema: Vec<Vec<f64>> = vec![vec![0.0]; wings.len()];
    let mut prev: Vec<super::kinematics::WingState> = {
        let b0 = basis(0.0, period);
        wings.iter().map(|p| wing_state_at(&b0, p)).collect()
    };
    let mut a = 0.0;
    for k in 1..=N {
        let b = k as f64 / N as f64;
        let bb = basis(b * period, period);
        for (j, p) in wings.iter().enumerate() {
            let (wa, wb) = (prev[j], wing_state_at(&bb, p));
            let pairs = [
                (wa.stroke_rate, wb.stroke_rate),
                (wa.rotation, wb.rotation),
                (wa.rotation_rate, wb.rotation_rate),
            ];
            for (which, (fa, fb)) in pairs.into_iter().enumerate() {
                let f = |s: f64| {
                    let w = wing_state(s * period, period, p);
                    [w.stroke_rate, w.rotation, w.rotation_rate][which]
                };
                let root = if fa * fb < 0.0 {
                    Some(illinois(f, a, b, fa, fb))
                } else if fb == 0.0 && k < N {
                    Some(b)
                } else {
                    None
                };
                if let Some(r) = root {
                    if which == 2 {
                        extrema[j].push(r);
                    } else {
                        out.push(r);
                    }
                }
            }
            prev[j] = wb;
        }
        a = b;
    }
    for (j, p) in wings.iter().enumerate() {
        let phi = |s: f64| wing_state(s * period, period, p).rotation;
        extrema[j].push(1.0);
        for w in extrema[j].windows(2) {
            let (lo, hi) = (w[0], w[1]);
            for level in [PI / 4.0, -PI / 4.0] {
                let (flo, fhi) = (phi(lo) - level, phi(hi) - level);
                if flo * fhi < 0.0 {
                    out.push(illinois(|s| phi(s) - level, lo, hi, flo, fhi));
                }
            }
        }
    }
    out
}

/// A root of `f` in `[a, b]` with `f(a)·f(b) < 0`, by the Illinois variant of regula falsi.
fn illinois(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, mut fa: f64, mut fb: f64) -> f64 {
    let mut side = 0;
    for _ in 0..60 {
        let c = (a * fb - b * fa) / (fb - fa);
        if !(c > a.min(b) && c < a.max(b)) || (b - a).abs() <= 4.0 * f64::EPSILON {
            // The root sits on an end of the bracket (to round-off): take that end.
            return if fa.abs() < fb.abs() { a } else { b };
        }
        let fc = f(c);
        if fc == 0.0 {
            return c;
        }
        if fc * fb < 0.0 {
            a = b;
            fa = fb;
            b = c;
            fb = fc;
            side = 0;
        } else {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if (b - a).abs() <= 4.0 * f64::EPSILON * b.abs().max(1e-3) {
            return b;
        }
    }
    b
}

/// Fewest Gauss–Legendre nodes on a piece, however short.
const MIN_NODES: usize = 8;

/// The mean wrench and how it was computed.
#[derive(Debug, Clone, PartialEq)]
pub struct MeanWrench {
    /// `w̄(v) = (f̄_a^b, τ̄_a^b)`, N and N·m.
    pub wrench: SVector<f64, 6>,
    /// Smooth pieces the period was cut into.
    pub pieces: usize,
    /// Gauss–Legendre nodes used over the period.
    pub nodes: usize,
}

/// `w̄(v) = (1/T)∫₀ᵀ w(g(v, t), ġ(v, t)) dt` at hover (body at rest), eq. (5.7),
/// by Gauss–Legendre on each smooth piece between kinks: 48 nodes per period,
/// shared among the pieces in proportion to their length, at least 8 per piece
/// (short pieces next to a reversal need them: with 4 the error plateaus near 1e-11).
pub fn mean_wrench(m: &Morphology, v: &SVector<f64, 6>) -> Result<MeanWrench, NumericsError> {
    mean_wrench_with(m, v, 48, 0.0)
}

/// As [`mean_wrench`] with `nodes` per period and the period starting at phase `start`.
pub fn mean_wrench_with(
    m: &Morphology,
    v: &SVector<f64, 6>,
    nodes: usize,
    start: f64,
) -> Result<MeanWrench, NumericsError> {
    if !v.iter().all(|x| x.is_finite()) {
        return Err(NumericsError::InvalidArgument {
            name: "v",
            value: f64::NAN,
            reason: "kinematic parameters must be finite",
        });
    }
    let period = m.period();
    let (pr, pl) = split(v);
    // Phase 0 is a kink too: g_γ = g_β = (π/15) sin³(π·frac(t/T)) is only C² there.
    let mut cuts: Vec<f64> = vec![0.0];
    cuts.extend(kinks_of(period, &[pr, pl]));
    // Cuts relative to the chosen start, in [0, 1).
    let mut rel: Vec<f64> = cuts
        .iter()
        .map(|c| (c - start).rem_euclid(1.0))
        .filter(|c| *c > 1e-13 && *c < 1.0 - 1e-13)
        .collect();
    rel.push(0.0);
    rel.push(1.0);
    rel.sort_by(f64::total_cmp);
    rel.dedup_by(|a, b| (*a - *b).abs() < 1e-13);
    let rot = stroke_plane_rotation(m);
    let zero = Vector3::zeros();
    let mut acc = SVector::<f64, 6>::zeros();
    let mut total = 0;
    for w in rel.windows(2) {
        let (a, b) = (w[0], w[1]);
        let n = ((nodes as f64 * (b - a)).ceil() as usize).max(MIN_NODES);
        total += n;
        let gl = GaussLegendre::cached(n);
        for (x, wt) in gl.nodes.iter().zip(&gl.weights) {
            let s = start + a + (b - a) * x;
            acc += wrench_with(m, &rot, &pr, &pl, s * period, &zero) * ((b - a) * wt);
        }
    }
    if !acc.iter().all(|x| x.is_finite()) {
        return Err(NumericsError::InvalidArgument {
            name: "mean wrench",
            value: f64::NAN,
            reason: "not finite",
        });
    }
    Ok(MeanWrench {
        wrench: acc,
        pieces: rel.len() - 1,
        nodes: total,
    })
}
