//! Table 4.1 across the separation between the actuator and the loop (row R1-12).
//!
//! `table-4.1/*` measures the table where the actuator is the slower (its decay rate
//! `ω₀/(2Q)` at 0.03–2× the loop's rate 2/s) and `table-4.1/*/fast-actuator` where it is
//! ≥ 25× faster. Here the separation `s = (ω₀/(2Q))/2` is swept through 0.3, 1, 3, 10 and 30
//! at one forcing frequency (`ω₀ = 400 rad/s`, `m = 1`, `Q = 100/s`, so `b = 4s`,
//! `k = 1.6·10⁵`), and each row's exponents are fitted locally over a factor 2 about that
//! centre (three points, `c/√2, c, c√2`), so that each fit stays in one regime.

use super::{COLUMNS, EXPONENT_TOLERANCE, LOOP_RATE, measure};
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::catalogue::Ex442;
use crate::numerics::convergence::{fit_power_law, student_t_975};
use crate::numerics::periodic_orbit::SpectralRadius;
use crate::theorems::thm_4_4_2::ex442_envelope_rate;

/// The separations swept: actuator rate `ω₀/(2Q)` over the loop's rate 2/s.
pub const SEPARATIONS: [f64; 5] = [0.3, 1.0, 3.0, 10.0, 30.0];

/// The forcing (= resonant) frequency of every centre (rad/s).
const OMEGA0: f64 = 400.0;

/// One row's system at parameter value `p`, about the centre of separation `s`.
fn make(row: &str, s: f64, p: f64) -> Result<Ex442, crate::error::ModelError> {
    let q = OMEGA0 / (4.0 * s);
    let b = 4.0 * s;
    match row {
        "Q" => Ex442::from_q(p, OMEGA0, 1.0),
        "omega0" => Ex442::from_q(q, p, 1.0),
        "k" => Ex442::at_resonance(1.0, b, p),
        _ => Ex442::at_resonance(p, b, OMEGA0 * OMEGA0),
    }
}

/// The row's centre value at separation `s`.
fn centre(row: &str, s: f64) -> f64 {
    match row {
        "Q" => OMEGA0 / (4.0 * s),
        "omega0" => OMEGA0,
        "k" => OMEGA0 * OMEGA0,
        _ => 1.0,
    }
}

/// Table 4.1 as printed, `[row][column]` (rows Q, ω₀, k, m; columns ripple,
/// responsiveness, input amplification, period).
const PRINTED: [[f64; 4]; 4] = [
    [0.0, -1.0, 1.0, 0.0],
    [-1.0, 1.0, -1.0, -1.0],
    [-0.5, 0.0, 0.0, -0.5],
    [0.5, -1.0, 1.0, 0.5],
];

/// The regime-independent columns as corrected (E5's input column: `M = b`).
const CORRECTED: [[f64; 4]; 4] = [
    [0.0, f64::NAN, -1.0, 0.0],
    [-1.0, f64::NAN, 1.0, -1.0],
    [-0.5, f64::NAN, 0.0, -0.5],
    [0.5, f64::NAN, 0.0, 0.5],
];

/// One separation's fits: `[row][column] = (order, standard error)`, the envelope model's
/// responsiveness exponent per row, the exponent error from the rates' own error per row,
/// and the multipliers.
struct Regime {
    fits: [[(f64, f64); 4]; 4],
    envelope: [f64; 4],
    rate_err: [f64; 4],
    radii: Vec<SpectralRadius>,
}

fn regime(s: f64) -> Result<Regime, Error> {
    let mut out = Regime {
        fits: [[(0.0, 0.0); 4]; 4],
        envelope: [0.0; 4],
        rate_err: [0.0; 4],
        radii: Vec::new(),
    };
    for (i, row) in ["Q", "omega0", "k", "m"].iter().enumerate() {
        let c = centre(row, s);
        let ps = [c / 2f64.sqrt(), c, c * 2f64.sqrt()];
        let mut cols: [Vec<f64>; 4] = Default::default();
        let mut env = Vec::new();
        let mut rel_err = 0.0f64;
        for &p in &ps {
            let f = make(row, s, p)?;
            let (m, mu) = measure(&f)?;
            // The rate −ln ρ/T₀ and its relative error from the multiplier's error.
            rel_err = rel_err.max(mu.error / (mu.value * m[3]) / m[1]);
            out.radii.push(mu);
            env.push(ex442_envelope_rate(f.omega0() / (2.0 * f.q()) / LOOP_RATE));
            for j in 0..4 {
                cols[j].push(m[j]);
            }
        }
        for (j, col) in cols.iter().enumerate() {
            let fit = fit_power_law(&ps, col)?;
            out.fits[i][j] = (fit.order, fit.order_std_error);
        }
        out.envelope[i] = fit_power_law(&ps, &env)?.order;
        // Two end points a factor 2 apart: a relative error δ in each moves the slope by
        // at most 2δ/ln 2.
        out.rate_err[i] = 2.0 * rel_err / 2f64.ln();
    }
    Ok(out)
}

/// Table 4.1's exponents at each separation of [`SEPARATIONS`].
pub fn across_separation() -> Result<Evidence, Error> {
    let mut e = Evidence::new(
        "table-4.1/across-separation",
        "Table 4.1's exponents as the actuator's rate ω₀/(2Q) goes from 0.3× to 30× the loop's rate 2/s: the ripple, input-amplification (as corrected, E5) and period columns hold in every regime; the responsiveness column follows the envelope model s² + λs + 2λ = 0 (λ = ω₀/2Q), so its printed trend (1/Q, ω₀, const., 1/m) holds while the actuator is the slower or comparable (≤ 1×) and fails from 3× on, where the loop sets the rate",
    )
    .reading("ω₀ = 400 rad/s, m = 1, Q = 100/s at separation s (b = 4s, k = 1.6·10⁵); each exponent a log–log slope over a factor 2 (three points, c/√2, c, c√2) about the centre; quantities as table-4.1/*; the responsiveness reference is E53's envelope model (thm_4_4_2::ex442_envelope_rate) fitted over the same points");
    let mut radii = Vec::new();
    let mut reqs = Vec::new();
    for s in SEPARATIONS {
        let r = regime(s)?;
        radii.extend(r.radii.iter().copied());
        for (i, row) in ["Q", "omega0", "k", "m"].iter().enumerate() {
            for (j, col) in COLUMNS.iter().enumerate() {
                e = e
                    .figure(
                        format!("{} exponent in {row} at s={s}", col),
                        r.fits[i][j].0,
                    )
                    .figure(
                        format!("its standard error ({} in {row} at s={s})", col),
                        r.fits[i][j].1,
                    );
            }
            e = e.figure(
                format!("envelope model's responsiveness exponent in {row} at s={s}"),
                r.envelope[i],
            );
        }
        reqs.push((s, r));
    }
    let (rho, rho_err) =
        SpectralRadius::worst(&radii).map_or((f64::NAN, f64::NAN), |r| (r.value, r.error));
    e = e.figure("max Floquet multiplier modulus", rho);
    let half = "the 95 % half-width of the log–log slope: Student's t (1 dof) × its standard error";
    for (s, r) in &reqs {
        for (i, row) in ["Q", "omega0", "k", "m"].iter().enumerate() {
            for j in [0usize, 2, 3] {
                let fit = r.fits[i][j];
                e = e
                    .within(
                        format!("{} exponent in {row} at s={s} within {EXPONENT_TOLERANCE} of the table (as corrected)", COLUMNS[j]),
                        "Table 4.1 (input column as corrected, E5): these columns do not depend on which rate is slower; tolerance as table-4.1/*",
                        fit.0,
                        CORRECTED[i][j],
                        EXPONENT_TOLERANCE,
                    )
                    .error(fit.1 * student_t_975(1), half);
            }
            e = e
                .within(
                    format!("responsiveness exponent in {row} at s={s} within {EXPONENT_TOLERANCE} of the envelope model's"),
                    "E53's envelope model s² + λs + 2λ = 0: the slowest rate λ/2 for λ < 8, (λ − √(λ² − 8λ))/2 above; tolerance its O(T), O(1/Q) terms",
                    r.fits[i][1].0,
                    r.envelope[i],
                    EXPONENT_TOLERANCE,
                )
                .error(r.rate_err[i], "the rates' error from the multipliers' (periodic_orbit::spectral_radius_with_error) over the factor-2 span: 2δ/ln 2");
            // Where the printed responsiveness entry is said to hold or fail.
            if *s <= 1.0 {
                e = e
                    .within(
                        format!("the printed responsiveness entry holds at s={s} in {row} (within {EXPONENT_TOLERANCE})"),
                        "Table 4.1 as printed, where the actuator is the slower: the rate is λ/2",
                        r.fits[i][1].0,
                        PRINTED[i][1],
                        EXPONENT_TOLERANCE,
                    )
                    .error(r.rate_err[i], "the rates' error, as above");
            } else if *s >= 10.0 && PRINTED[i][1] != 0.0 {
                e = e
                    .above(
                        format!("the printed responsiveness entry fails at s={s} in {row} (off by > 0.5)"),
                        "the envelope model: for λ ≫ 8 the slowest rate tends to the loop's 2/s, exponent → 0",
                        (r.fits[i][1].0 - PRINTED[i][1]).abs(),
                        0.5,
                    )
                    .error(r.rate_err[i], "the rates' error, as above");
            }
        }
    }
    Ok(e.below(
        "|μ| < 1 at every point",
        "the closed loop converges to its orbit",
        rho,
        1.0,
    )
    .error(
        rho_err,
        "monodromy at rtol and rtol/100 (periodic_orbit::spectral_radius_with_error)",
    ))
}
