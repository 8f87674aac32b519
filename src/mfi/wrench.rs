//! The aerodynamic wrench on the body, (3.15)–(3.17) and the fixed stroke-plane
//! transform, and its mean over one wingbeat, eq. (5.7).

use super::aero::{Side, wing_force_at_rest, wing_force_vector};
use super::kinematics::{WingParams, basis, jet, split, wing_state_at};
use super::morphology::Morphology;
use crate::error::NumericsError;
use crate::numerics::quadrature::GaussLegendre;
use crate::numerics::roots::newton_bracketed;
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
    let rot = stroke_plane_rotation(m);
    let v_sp = rot.transpose() * v_body;
    let b = basis(t, m.period());
    let (wr, wl) = (wing_state_at(&b, pr), wing_state_at(&b, pl));
    let stroke_plane = stroke_plane_wrench([
        wing_force_vector(m, Side::Right, &wr, &v_sp),
        wing_force_vector(m, Side::Left, &wl, &v_sp),
    ]);
    to_body(m, &rot, &stroke_plane)
}

/// The wrench of both wings about the hinge origin, stroke-plane frame:
/// `(Σ f, Σ cop × f)` from each wing's (force, centre of pressure).
fn stroke_plane_wrench(wings: [(Vector3<f64>, Vector3<f64>); 2]) -> SVector<f64, 6> {
    let mut out = SVector::<f64, 6>::zeros();
    for (f, cop) in wings {
        let tau = cop.cross(&f);
        out += SVector::<f64, 6>::new(f[0], f[1], f[2], tau[0], tau[1], tau[2]);
    }
    out
}

/// Stroke-plane wrench about the hinge → body wrench about the centre of mass:
/// `f_b = R f`, `τ_b = p_cb × R f + R τ` (the fixed transform of §3.3.2). Linear, so a
/// mean over the wingbeat may be taken before it.
fn to_body(m: &Morphology, rot: &Matrix3<f64>, w: &SVector<f64, 6>) -> SVector<f64, 6> {
    let origin = Vector3::from(m.stroke_plane_origin);
    let f = rot * Vector3::new(w[0], w[1], w[2]);
    let tau = origin.cross(&f) + rot * Vector3::new(w[3], w[4], w[5]);
    SVector::<f64, 6>::new(f[0], f[1], f[2], tau[0], tau[1], tau[2])
}

/// The stroke-plane wrench about the hinge with the body at rest, by
/// [`wing_force_at_rest`]: the mean wrench's integrand, before [`to_body`].
fn stroke_plane_wrench_at_rest(
    m: &Morphology,
    pr: &WingParams,
    pl: &WingParams,
    t: f64,
) -> SVector<f64, 6> {
    let b = basis(t, m.period());
    stroke_plane_wrench([
        wing_force_at_rest(m, Side::Right, &wing_state_at(&b, pr)),
        wing_force_at_rest(m, Side::Left, &wing_state_at(&b, pl)),
    ])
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
    let v_sp = rot.transpose() * v_body;
    let stroke_plane = stroke_plane_wrench([
        wing_force_vector(m, Side::Right, right, &v_sp),
        wing_force_vector(m, Side::Left, left, &v_sp),
    ]);
    to_body(m, &rot, &stroke_plane)
}

/// Phases in (0, 1) where the integrand has a kink, for one wing: stroke reversals
/// (`φ̇ = 0`, where the flow direction flips: `U = r̂₂R|φ̇|` has a corner) and the
/// switch of `C_T` (`|ϕ| = π/4`, i.e. α = 45°: `C_T` is C¹ there).
///
/// The flip (`ϕ = 0`) is not a kink of this model: the normal force
/// `−3.4·½ρA_w (n·d) U n` (`sin α = |n·d|`, direction `−sign(n·d) n`) is smooth through
/// it and `C_T = 0` near it, so it is not cut (the quadrature's refinement check and
/// `kinks_are_where_the_integrand_bends` in the tests show it).
///
/// No sampling: with `a = sin πs`, `u = cos πs` (monotone in `s` on `[0, 1]`),
/// - `φ̇ = (π²/T) a u (γa/5 − 4/3)`: reversals at `s = 1/2`, and at `a = 20/(3γ)` when
///   `γ > 20/3` (far outside the unit box);
/// - `ϕ̇ = (π²/T) P(u)`, `P(u) = u² − 1/2 + (β/5)(u − u³)`: a cubic, whose roots in
///   `(−1, 1)` are bracketed between its critical points (closed form) and refined in
///   `s` by Newton's method with the analytic derivative, safeguarded by bisection;
/// - the `|ϕ| = π/4` crossings are sought between consecutive extrema of `ϕ` (the roots
///   of `ϕ̇`, where `ϕ` is monotone, so each has at most one), which also finds the close
///   pairs a nearly tangent excursion past 45° makes.
pub fn kinks(period: f64, p: &WingParams) -> Vec<f64> {
    kinks_of(period, std::slice::from_ref(p))
}

/// [`kinks`] of several wings at once.
pub fn kinks_of(period: f64, wings: &[WingParams]) -> Vec<f64> {
    let mut out = Kinks::default();
    kinks_into(period, wings, &mut out);
    out.as_slice().to_vec()
}

/// A fixed-capacity list of phases: the kink search allocates nothing.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Kinks {
    len: usize,
    /// A root did not fit (never seen; the mean wrench then refuses to answer).
    overflow: bool,
    at: [f64; Self::CAP],
}

impl Default for Kinks {
    fn default() -> Self {
        Self {
            len: 0,
            overflow: false,
            at: [0.0; Self::CAP],
        }
    }
}

impl Kinks {
    /// Room for twice what the kinematics of (5.8)–(5.13) can make: per wing at most 3
    /// reversals and 8 crossings of ±45° (ϕ has at most 4 monotone pieces, the cubic's
    /// 3 roots); a root beyond it sets `overflow`.
    const CAP: usize = 48;

    pub(crate) fn push(&mut self, s: f64) {
        if self.len < Self::CAP {
            self.at[self.len] = s;
            self.len += 1;
        } else {
            self.overflow = true;
        }
    }

    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.at[..self.len]
    }
}

/// Appends the kinks of the wings to `out`.
pub(crate) fn kinks_into(period: f64, wings: &[WingParams], out: &mut Kinks) {
    for p in wings {
        // Reversals: the zeros of φ̇ ∝ a·u·(γa/5 − 4/3) inside (0, 1).
        out.push(0.5);
        if p.gamma > 20.0 / 3.0 {
            let s1 = (20.0 / (3.0 * p.gamma)).asin() / PI;
            out.push(s1);
            out.push(1.0 - s1);
        }
        let extrema = rotation_extrema(period, p);
        let ex = extrema.as_slice();
        let mut phi_lo = jet(ex[0], period, p).rotation.0;
        for w in ex.windows(2) {
            let (lo, hi) = (w[0], w[1]);
            let phi_hi = jet(hi, period, p).rotation.0;
            for level in [PI / 4.0, -PI / 4.0] {
                let (flo, fhi) = (phi_lo - level, phi_hi - level);
                if flo * fhi < 0.0 {
                    let f = |s: f64| {
                        let (v, d) = jet(s, period, p).rotation;
                        (v - level, d)
                    };
                    out.push(newton_bracketed(f, lo, hi, flo));
                }
            }
            phi_lo = phi_hi;
        }
    }
}

/// `0`, the zeros of `ϕ̇` in `(0, 1)` in increasing order, and `1`.
///
/// `ϕ̇ = (π²/T) P(cos πs)` with `P(u) = −c u³ + u² + c u − 1/2`, `c = β/5`;
/// `P(±1) = 1/2 > 0`. `P′(u) = −3c u² + 2u + c` has the real roots
/// `(1 ∓ √(1 + 3c²))/(3c)` (or `0` when `c = 0`), which split `[−1, 1]` into pieces
/// where `P` is monotone: each holds at most one zero.
fn rotation_extrema(period: f64, p: &WingParams) -> Kinks {
    let c = p.beta / 5.0;
    let poly = |u: f64| ((-c * u + 1.0) * u + c) * u - 0.5;
    // Critical points in (−1, 1), in decreasing u (increasing s).
    let mut cuts = [1.0, 1.0, 1.0, -1.0];
    let mut n = 1;
    let crit = if c == 0.0 {
        [0.0, f64::NAN]
    } else {
        let r = (1.0 + 3.0 * c * c).sqrt();
        // The root 1 − r is computed as −3c²/(1 + r) to avoid cancellation.
        let (u1, u2) = ((1.0 + r) / (3.0 * c), -c / (1.0 + r));
        if u1 > u2 { [u1, u2] } else { [u2, u1] }
    };
    for u in crit {
        if u > -1.0 && u < 1.0 {
            cuts[n] = u;
            n += 1;
        }
    }
    cuts[n] = -1.0;
    let mut out = Kinks::default();
    out.push(0.0);
    let s_of = |u: f64| u.clamp(-1.0, 1.0).acos() / PI;
    for w in cuts[..=n].windows(2) {
        let (u_hi, u_lo) = (w[0], w[1]);
        let (p_hi, p_lo) = (poly(u_hi), poly(u_lo));
        if p_hi * p_lo < 0.0 {
            // In s, the bracket runs from u_hi (smaller s) to u_lo; ϕ̇ has P's signs.
            let (a, b) = (s_of(u_hi), s_of(u_lo));
            let fa = jet(a, period, p).rotation_rate.0;
            let root = if fa * p_hi > 0.0 {
                newton_bracketed(|s| jet(s, period, p).rotation_rate, a, b, fa)
            } else {
                // The end sits on the root to round-off.
                a
            };
            out.push(root);
        }
    }
    out.push(1.0);
    out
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

/// As [`mean_wrench`] with `nodes` per period (at most
/// [`MAX_GAUSS_NODES`](crate::numerics::quadrature::MAX_GAUSS_NODES)) and the period
/// starting at phase `start` (in periods, finite; reduced mod 1 exactly, since the mean
/// is periodic in it).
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
    if nodes > crate::numerics::quadrature::MAX_GAUSS_NODES || !start.is_finite() {
        return Err(NumericsError::InvalidArgument {
            name: "nodes, start",
            value: nodes as f64,
            reason: "at most MAX_GAUSS_NODES (4096) nodes per period, and a finite start phase",
        });
    }
    // The mean is 1-periodic in the start phase: reduce it exactly (fmod) so the nodes
    // start + a + (b − a)x keep their resolution (at start = 1e300 they all collapsed).
    let start = if (0.0..1.0).contains(&start) {
        start
    } else {
        let s = start.rem_euclid(1.0);
        if s < 1.0 { s } else { 0.0 }
    };
    let period = m.period();
    let (pr, pl) = split(v);
    // Phase 0 is a kink too: g_γ = g_β = (π/15) sin³(π·frac(t/T)) is only C² there.
    let mut cuts = Kinks::default();
    kinks_into(period, &[pr, pl], &mut cuts);
    cuts.push(0.0);
    if cuts.overflow {
        return Err(NumericsError::InvalidArgument {
            name: "v",
            value: v.amax(),
            reason: "the wing kinematics have more kinks than the quadrature can place",
        });
    }
    // Cuts relative to the chosen start, in [0, 1), sorted, merged within 1e-13 and kept
    // off the ends, between the ends 0 and 1 (fixed size: no allocation).
    let mut sorted = [0.0; Kinks::CAP];
    let n_cuts = cuts.as_slice().len();
    for (r, c) in sorted.iter_mut().zip(cuts.as_slice()) {
        *r = (c - start).rem_euclid(1.0);
    }
    sorted[..n_cuts].sort_unstable_by(f64::total_cmp);
    let mut rel = [0.0; Kinks::CAP + 2];
    let mut kept = 1;
    for &c in &sorted[..n_cuts] {
        if c > rel[kept - 1] + 1e-13 && c < 1.0 - 1e-13 {
            rel[kept] = c;
            kept += 1;
        }
    }
    rel[kept] = 1.0;
    let rel = &rel[..=kept];
    let mut acc = SVector::<f64, 6>::zeros();
    let mut total = 0;
    for w in rel.windows(2) {
        let (a, b) = (w[0], w[1]);
        let n = ((nodes as f64 * (b - a)).ceil() as usize).max(MIN_NODES);
        total += n;
        let gl = GaussLegendre::cached(n)?;
        for (x, wt) in gl.nodes.iter().zip(&gl.weights) {
            let s = start + a + (b - a) * x;
            acc += stroke_plane_wrench_at_rest(m, &pr, &pl, s * period) * ((b - a) * wt);
        }
    }
    let acc = to_body(m, &stroke_plane_rotation(m), &acc);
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

/// The stroke-plane torque of (3.17) from the two wings' states and forces (body at
/// rest), N·m: `printed` as (3.17) prints it, `τ = r̂₂R(L_l cos φ_l − L_r cos φ_r,
/// −σ_φ(D_l sin φ_l + D_r sin φ_r), σ_φ(D_l − D_r))` with lift `L = F_z` and the signed
/// drag `D = −F·e_φ`; `corrected` with the τ_y that `Σ p × F` gives,
/// `−r̂₂R σ_φ(L_l sin φ_l + L_r sin φ_r)`: lift, not drag (erratum E7).
pub fn torque_3_17(
    m: &Morphology,
    right: (&super::kinematics::WingState, &super::aero::WingForce),
    left: (&super::kinematics::WingState, &super::aero::WingForce),
) -> Torque317 {
    use super::aero::wing_axes;
    let ((wr, fr), (wl, fl)) = (right, left);
    let (_, er_r, _) = wing_axes(Side::Right, wr, m.stroke_sign);
    let (_, er_l, _) = wing_axes(Side::Left, wl, m.stroke_sign);
    let (dr, dl) = (-fr.force.dot(&er_r), -fl.force.dot(&er_l));
    let (lr, ll) = (fr.force[2], fl.force[2]);
    let k_arm = m.r2_hat * m.wing_length;
    let s = m.stroke_sign;
    let (sl, cl) = wl.stroke.sin_cos();
    let (sr, cr) = wr.stroke.sin_cos();
    let printed = Vector3::new(ll * cl - lr * cr, -s * (dl * sl + dr * sr), s * (dl - dr)) * k_arm;
    let fixed_y = -(ll * s * sl + lr * s * sr) * k_arm;
    Torque317 {
        printed,
        corrected: Vector3::new(printed[0], fixed_y, printed[2]),
    }
}

/// (3.17) as printed and corrected; see [`torque_3_17`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torque317 {
    /// The torque as (3.17) prints it (N·m, stroke-plane frame).
    pub printed: Vector3<f64>,
    /// With the `τ_y` that `Σ p × F` gives (erratum E7) (N·m).
    pub corrected: Vector3<f64>,
}
