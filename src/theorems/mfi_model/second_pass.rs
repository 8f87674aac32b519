//! Two prints of chapter 3 and §5.1 measured on the model (errata E31, E32).
//!
//! - `eq-3.6/r2-definition` (E31): §3.3.1 defines `r̂₂² = ∫₀ᴿ c(r) r² dr / R²`, which has
//!   units of m² (`c`, `r`, `dr` in m: m⁴/m²). Integrating the blade element (3.5),
//!   `dF_tr,N = ½C_N ρ c(r) (φ̇ r)² dr`, along the wing gives `½ρC_N φ̇² ∫c r² dr`. That is
//!   (3.6)'s `½ρA_w C_N (r̂₂Rφ̇)²` only with Ellington's `r̂₂² = ∫c r² dr/(A_w R²)`, a pure
//!   number (0.6–0.7 in insects, as §3.3.1 quotes).
//! - `sec-5.1/stroke-convention` (E32): §5.1 says "a positive value of ρ shifts forward the
//!   offset of the stroke angle" and "a positive stroke angle offset results in a nose-up
//!   pitch torque"; (5.17) prints `τ_y/ρ = +0.05τ₀`. With the body axes of §3.3.2 (x tail to
//!   head, y right hinge to left hinge, z ventral to dorsal) a positive `τ_y` pitches the
//!   nose **down** (it turns x toward −z). Each stroke reading (φ toward the tail, the
//!   crate's; φ toward the head, the positions printed under (3.17)) is measured.
//!
//! Units: forces N, lengths m, torques in `τ₀ = mgR`, forces in `f₀ = mg`.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::aero::c_n;
use crate::mfi::kinematics::{WingParams, wing_state};
use crate::mfi::map::jacobian_at_zero;
use crate::mfi::morphology::Morphology;
use crate::numerics::quadrature::GaussLegendre;

/// A polynomial chord `c(r) = (A_w/R)[(1 − w)c_a(x) + w c_b(x)]`, `x = r/R`, with
/// `c_p(x) = p(p + 1)x^{p−1}(1 − x)` (a beta shape of unit area) and `b = a + 1`: Ellington's
/// `r̂₂²` of `c_p` is `s_p = p(p + 1)/((p + 2)(p + 3))`, and the moments are linear in the
/// mixture, so `a` is the integer with `s_a ≤ r̂₂² < s_{a+1}` and `w = (r̂₂² − s_a)/(s_b − s_a)`
/// give the morphology's `r̂₂` and `∫₀ᴿ c dr = A_w`. A polynomial, so Gauss–Legendre with 64
/// nodes integrates its moments exactly (to round-off).
struct Chord {
    a: i32,
    w: f64,
    scale: f64,
    r: f64,
}

fn s_of(p: i32) -> f64 {
    let p = p as f64;
    p * (p + 1.0) / ((p + 2.0) * (p + 3.0))
}

impl Chord {
    fn of(m: &Morphology) -> Self {
        let s = m.r2_hat * m.r2_hat;
        let mut a = 1;
        while s_of(a + 1) <= s {
            a += 1;
        }
        Self {
            a,
            w: (s - s_of(a)) / (s_of(a + 1) - s_of(a)),
            scale: m.wing_area / m.wing_length,
            r: m.wing_length,
        }
    }

    /// `c(r)`, m.
    fn at(&self, r: f64) -> f64 {
        let x = r / self.r;
        let c = |p: i32| {
            let pf = p as f64;
            pf * (pf + 1.0) * x.powi(p - 1) * (1.0 - x)
        };
        self.scale * ((1.0 - self.w) * c(self.a) + self.w * c(self.a + 1))
    }

    /// `∫₀ᴿ c(r) rⁿ dr` by 64-point Gauss–Legendre, in units where lengths are multiplied by
    /// `unit` (1 for m, 1000 for mm).
    fn moment(&self, n: i32, unit: f64, gl: &GaussLegendre) -> f64 {
        let r = self.r * unit;
        gl.nodes
            .iter()
            .zip(&gl.weights)
            .map(|(x, w)| {
                let rr = x * r;
                w * r * (self.at(rr / unit) * unit) * rr.powi(n)
            })
            .sum()
    }
}

/// `eq-3.6/r2-definition` (E31).
pub fn r2_definition() -> Result<Evidence, Error> {
    let gl = GaussLegendre::cached(64)?;
    let mut e = Evidence::new(
        "eq-3.6/r2-definition",
        "§3.3.1's r̂₂² = ∫c r² dr / R² carries units of m² and does not turn (3.5) into (3.6); Ellington's r̂₂² = ∫c r² dr/(A_w R²) is a pure number and does",
    )
    .reading("a polynomial chord, a mixture of the beta shapes x^{a−1}(1 − x) and x^a(1 − x), x = r/R, with area A_w and Ellington's r̂₂ equal to the morphology's (the thesis gives no chord); (3.5) at α = 45° and the peak stroke rate (π/3)(2π/T) of the symmetric stroke; 64-point Gauss–Legendre along the span");
    let (mut worst_ell, mut worst_unit_ell, mut worst_unit_printed, mut least_miss) =
        (0.0f64, 0.0f64, 0.0f64, f64::INFINITY);
    for (name, m) in [
        ("blowfly", Morphology::blowfly()?),
        ("fruit fly", Morphology::fruit_fly()?),
    ] {
        let ch = Chord::of(&m);
        let area = ch.moment(0, 1.0, &gl);
        let i2 = ch.moment(2, 1.0, &gl);
        let rr = m.wing_length;
        let ell = (i2 / (m.wing_area * rr * rr)).sqrt();
        let printed_sq = i2 / (rr * rr);
        // The same two definitions with every length in mm.
        let i2_mm = ch.moment(2, 1e3, &gl);
        let (rr_mm, a_mm) = (rr * 1e3, m.wing_area * 1e6);
        let ell_mm = (i2_mm / (a_mm * rr_mm * rr_mm)).sqrt();
        let printed_sq_mm = i2_mm / (rr_mm * rr_mm);
        // (3.5) integrated along the span against (3.6) with each r̂₂.
        let alpha = std::f64::consts::FRAC_PI_4;
        let rate = (std::f64::consts::PI / 3.0) * 2.0 * std::f64::consts::PI / m.period();
        let q = 0.5 * m.air_density * c_n(alpha) * rate * rate;
        let blade = q * i2;
        let eq36 =
            |r2: f64| 0.5 * m.air_density * m.wing_area * c_n(alpha) * (r2 * rr * rate).powi(2);
        let dev_ell = (eq36(ell) / blade - 1.0).abs();
        let miss_printed = (eq36(printed_sq.sqrt()) / blade - 1.0).abs();
        worst_ell = worst_ell.max(dev_ell).max((area / m.wing_area - 1.0).abs());
        worst_unit_ell = worst_unit_ell.max((ell_mm / ell - 1.0).abs());
        worst_unit_printed = worst_unit_printed.max((printed_sq_mm / printed_sq / 1e6 - 1.0).abs());
        least_miss = least_miss.min(miss_printed);
        e = e
            .figure(format!("Ellington r̂₂ ({name})"), ell)
            .figure(format!("printed r̂₂², m² ({name})"), printed_sq)
            .figure(format!("printed r̂₂², mm² ({name})"), printed_sq_mm)
            .figure(format!("printed r̂₂ in mm ({name})"), printed_sq_mm.sqrt())
            .figure_with_floor(
                format!("|(3.6)/(3.5) − 1| with Ellington's r̂₂ ({name})"),
                dev_ell,
                1e-12,
            )
            .figure(
                format!("|(3.6)/(3.5) − 1| with the printed r̂₂ ({name})"),
                miss_printed,
            );
    }
    Ok(e
        .at_most(
            "Ellington's r̂₂ reproduces (3.6) from (3.5) (and the chord's area is A_w), to 1e-12 relative, on both wings",
            "∫₀ᴿ ½C_N ρ c (φ̇r)² dr = ½ρC_N φ̇² ∫c r² dr = ½ρA_w C_N (r̂₂Rφ̇)² by the definition; 64-point Gauss–Legendre, exact for the polynomial integrand",
            worst_ell,
            1e-12,
        )
        .demonstration()
        .at_most(
            "Ellington's r̂₂ is the same in m and in mm, to 1e-12 (a pure number)",
            "m⁴/(m²·m²): dimensionless",
            worst_unit_ell,
            1e-12,
        )
        .demonstration()
        .at_most(
            "the printed r̂₂² grows by exactly 10⁶ = (10³)² from m to mm, to 1e-12: it carries units of m²; an erratum must be seen",
            "§3.3.1's definition: m⁴/m²",
            worst_unit_printed,
            1e-12,
        )
        .demonstration()
        .above(
            "the printed r̂₂ (SI) misses (3.6) by more than 99 %",
            "(3.6) with the printed r̂₂² = A_w × Ellington's: the factor A_w (2.06e-5 m² for the blowfly, 2.17e-6 m² for the fruit fly) is missing",
            least_miss,
            0.99,
        )
        .demonstration()
        .erratum("E31"))
}

/// Mean body-x of the centre of pressure, m, over a period of samples: `r̂₂R·k·mean(sin φ)`
/// with `k` the stroke sign (`e_r = (k sin φ, ±cos φ, 0)`, crate::mfi::aero::wing_axes).
fn mean_cp_x(m: &Morphology, p: &WingParams) -> f64 {
    let n = 4096;
    let s: f64 = (0..n)
        .map(|i| wing_state(i as f64 / n as f64, 1.0, p).stroke.sin())
        .sum::<f64>()
        / n as f64;
    m.r2_hat * m.wing_length * m.stroke_sign * s
}

/// `sec-5.1/stroke-convention` (E32).
pub fn stroke_convention() -> Result<Evidence, Error> {
    let tail = Morphology::blowfly()?;
    let head = Morphology {
        stroke_sign: 1.0,
        ..tail
    };
    let mut e = Evidence::new(
        "sec-5.1/stroke-convention",
        "§5.1's 'ρ > 0 shifts the stroke forward' and 'a positive offset gives a nose-up pitch torque' hold with φ toward the head, where (5.17)'s τ_y/ρ = +0.05τ₀ and the β sentence fail; with φ toward the tail (the crate's) it is the other way round: no single stroke convention makes §5.1 and (5.17) agree",
    )
    .reading("axes of §3.3.2: +τ_y turns the head (x) toward −z, i.e. nose down; 'forward' = +x; the exact Jacobian of the mean wrench at v = 0 (central differences, h = 1e-3, map::jacobian_at_zero), per wing (right-wing columns); the centre of pressure's mean body-x over 4096 samples of a period");
    let dp = 1e-3;
    let mut rows = Vec::new();
    for (name, m) in [("tail", tail), ("head", head)] {
        let (_, j) = jacobian_at_zero(&m)?;
        let (f0, t0) = (m.f0(), m.tau0());
        let ty_rho = j[(4, 4)] / t0;
        let fx_beta = j[(0, 2)] / f0;
        let shift = (mean_cp_x(
            &m,
            &WingParams {
                gamma: 0.0,
                beta: 0.0,
                rho: dp,
            },
        ) - mean_cp_x(
            &m,
            &WingParams {
                gamma: 0.0,
                beta: 0.0,
                rho: -dp,
            },
        )) / (2.0 * dp)
            / m.wing_length;
        rows.push((name, ty_rho, fx_beta, shift));
        e = e
            .figure(format!("τ_y/ρ_r, τ₀ (φ toward the {name})"), ty_rho)
            .figure(format!("f_x/β_r, f₀ (φ toward the {name})"), fx_beta)
            .figure(
                format!("Δ(mean x of the centre of pressure)/ρ_r, R (φ toward the {name})"),
                shift,
            );
    }
    let (t, h) = (rows[0], rows[1]);
    // Each sentence as a sign: > 0 when it holds.
    // S1 'ρ > 0 shifts forward': shift > 0. S2 'positive offset → nose-up': τ_y/ρ < 0.
    // S3 (5.17) τ_y/ρ = +0.05: τ_y/ρ > 0. S4 'delayed rotation (β > 0) → forward thrust', (5.17) f_x/β = +0.1: f_x/β > 0.
    let holds = |r: (&str, f64, f64, f64)| [r.3, -r.1, r.1, r.2];
    let (ht, hh) = (holds(t), holds(h));
    let min = |xs: &[f64]| xs.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(e
        .above(
            "φ toward the tail: (5.17)'s τ_y/ρ > 0 and f_x/β > 0 and the β sentence hold (each > 0.01 in its unit)",
            "(5.17) prints τ_y/ρ = +0.05τ₀ and f_x/β = +0.1f₀; E10",
            min(&[ht[2], ht[3]]),
            0.01,
        )
        .demonstration()
        .above(
            "φ toward the tail: 'ρ > 0 shifts the stroke forward' and 'a positive offset → nose-up' both fail (the stroke moves back > 0.01 R, τ_y/ρ > 0.01τ₀ is nose-down); an erratum must be seen",
            "§5.1; axes of §3.3.2",
            min(&[-ht[0], -ht[1]]),
            0.01,
        )
        .demonstration()
        .above(
            "φ toward the head: both ρ sentences hold (forward > 0.01 R, nose-up < −0.01τ₀)",
            "§5.1; axes of §3.3.2",
            min(&[hh[0], hh[1]]),
            0.01,
        )
        .demonstration()
        .above(
            "φ toward the head: (5.17)'s τ_y/ρ and f_x/β signs fail (each by > 0.01 in its unit); an erratum must be seen",
            "(5.17); the head reading flips the f_x, τ_y(ρ), τ_z and β entries (E10)",
            min(&[-hh[2], -hh[3]]),
            0.01,
        )
        .demonstration()
        .erratum("E32"))
}

/// `∫₀ᴿ c(r)ᵖ rⁿ dr` of a chord `c` by 64-point Gauss–Legendre (exact for a polynomial chord
/// of degree ≤ (127 − n)/p), m^{p+n+1}.
fn chord_moment(c: impl Fn(f64) -> f64, r: f64, p: i32, n: i32, gl: &GaussLegendre) -> f64 {
    gl.nodes
        .iter()
        .zip(&gl.weights)
        .map(|(x, w)| w * r * c(x * r).powi(p) * (x * r).powi(n))
        .sum()
}

/// `eq-3.17/moment-arm` (E46): the arm of (3.17) against the arm (3.5) gives.
///
/// (3.5) puts `dF = ½C ρ c(r)(φ̇r)² dr` on the blade at radius `r`, so the moment of the
/// translational force about the hinge is `½Cρφ̇² ∫c r³ dr = F_tr · ∫c r³ dr/∫c r² dr`:
/// the arm is `(r̂₃³/r̂₂²)R` with Ellington's `r̂ₖᵏ = ∫c rᵏ dr/(A_w Rᵏ)`, not the `r̂₂R` that
/// (3.17) and the positions printed under it use (and the crate, `aero::wing_force_at_rest`'s
/// `cop`). The rotational force `dF_rot ∝ c² r dr` has the arm `∫c² r² dr/∫c² r dr`. By
/// Lyapunov's inequality on the area-weighted moments of `r`, `(E r²)^{1/2} ≤ (E r³)^{1/3}`,
/// so `r̂₃³/r̂₂² ≥ r̂₂` for every chord: (3.17)'s arm is never long enough, and is right only
/// if the whole area sat at one radius. Lengths in `R`.
pub fn moment_arm() -> Result<Evidence, Error> {
    use crate::mfi::aero::{Side, wing_force_at_rest};
    let gl = GaussLegendre::cached(64)?;
    let mut e = Evidence::new(
        "eq-3.17/moment-arm",
        "(3.17) takes the moment arm of the wing's force as r̂₂R; integrating (3.5) along the span gives (r̂₃³/r̂₂²)R for the translational force, longer than r̂₂R for every chord",
    )
    .reading("the polynomial chords of eq-3.6/r2-definition (beta-shape mixtures with the morphology's A_w and Ellington's r̂₂; the thesis gives no chord), and a rectangular chord (r̂₂ = 1/√3); 64-point Gauss–Legendre along the span, exact for these polynomials; the crate's arm is |cop|/R of aero::wing_force_at_rest at mid-stroke");
    let (mut least_excess, mut worst_quad) = (f64::INFINITY, 0.0f64);
    let mut blowfly_ratio = f64::NAN;
    for (name, m) in [
        ("blowfly", Morphology::blowfly()?),
        ("fruit fly", Morphology::fruit_fly()?),
    ] {
        let ch = Chord::of(&m);
        let rr = m.wing_length;
        let c = |r: f64| ch.at(r);
        let (a, i2, i3) = (
            chord_moment(c, rr, 1, 0, &gl),
            chord_moment(c, rr, 1, 2, &gl),
            chord_moment(c, rr, 1, 3, &gl),
        );
        let r2 = (i2 / (a * rr * rr)).sqrt();
        let arm = i3 / (i2 * rr);
        let rot_arm = chord_moment(c, rr, 2, 2, &gl) / (chord_moment(c, rr, 2, 1, &gl) * rr);
        // The crate's arm: |cop|/R of one wing at mid-stroke of the symmetric stroke.
        let w = wing_state(0.25 * m.period(), m.period(), &WingParams::default());
        let (_, cop) = wing_force_at_rest(&m, Side::Left, &w);
        let crate_arm = cop.norm() / rr;
        worst_quad = worst_quad
            .max((a / m.wing_area - 1.0).abs())
            .max((r2 / m.r2_hat - 1.0).abs())
            .max((crate_arm / m.r2_hat - 1.0).abs());
        least_excess = least_excess.min(arm / r2 - 1.0);
        if name == "blowfly" {
            blowfly_ratio = arm / r2;
        }
        e = e
            .figure(format!("r̂₂, the arm (3.17) prints ({name}), R"), r2)
            .figure(format!("the crate's arm |cop| ({name}), R"), crate_arm)
            .figure(
                format!("translational arm ∫c r³/∫c r² = r̂₃³/r̂₂² ({name}), R"),
                arm,
            )
            .figure(format!("rotational arm ∫c² r²/∫c² r ({name}), R"), rot_arm)
            .figure(format!("translational arm / r̂₂R ({name})"), arm / r2)
            .figure(format!("rotational arm / r̂₂R ({name})"), rot_arm / r2);
    }
    // The rectangle: c constant, r̂₂ = 1/√3, arm 3/4.
    let rect_ratio = 0.75 * 3f64.sqrt();
    least_excess = least_excess.min(rect_ratio - 1.0);
    Ok(e
        .figure("translational arm / r̂₂R (rectangular chord)", rect_ratio)
        .figure_with_floor(
            "max |quadrature − closed form| (area, r̂₂, crate's arm), relative",
            worst_quad,
            1e-12,
        )
        .at_most(
            "the chords have the morphology's A_w and r̂₂, and the crate's arm is r̂₂R, to 1e-12 relative",
            "construction (eq-3.6/r2-definition's chord) and aero::wing_force_at_rest",
            worst_quad,
            1e-12,
        )
        .demonstration()
        .above(
            "(3.5)'s translational arm exceeds (3.17)'s r̂₂R by more than 5 % on every chord tested; an erratum must be seen",
            "∫r dF / ∫dF with dF ∝ c r² (3.5); ≥ r̂₂R for every chord by Lyapunov's inequality",
            least_excess,
            0.05,
        )
        .demonstration()
        .figure("blowfly: factor on (3.17)'s translational torques", blowfly_ratio)
        .erratum("E46"))
}
