//! Example 4.4.2 and Table 4.1: a second-order actuator driven at resonance.
//!
//! `x' = 2ż² − 1`, `m z'' = −b ż − k z + v`, `v = (1/(ω₀A))(1 − x) sin(ω₀t)` with
//! `A = |T(jω₀)|`, `T(s) = 1/(ms² + bs + k)`. The thesis tabulates how the ripple
//! of `x`, its responsiveness, the input amplification `M = 1/(ω₀A)` and the
//! forcing period scale with `Q`, `ω₀`, `k`, `m` (Table 4.1).
//!
//! Measured on the periodic orbit (Newton shooting on the 3-state system):
//! ripple = peak-to-peak of `x_T`; responsiveness = slowest Floquet decay rate
//! `−ln ρ/T` (1/s); input amplification = `sup|v| / sup|1 − x|` on the orbit;
//! period = `2π/ω₀`. Exponents are log–log slopes over a factor-8 sweep about
//! `m = 1`, `ω₀ = 50 rad/s`, `Q = 25` (`b = 2`, `k = 2500`), where `τ_c = 2Q/ω₀ = 1 s`
//! is long against the period (0.126 s) and `Q > 2`, the regime of the table.
//!
//! The measurement decides the input column (erratum E5): `1/(ω₀A) = mω₀/Q = b`,
//! not `Q/ω₀ = m/b`, so it scales as `1/Q`, `ω₀`, const, const — as the text's own
//! sentences on `Q` and `ω₀` say, and unlike its sentence on `m`.
//!
//! `separation` measures §5.4.2's two sentences on `Q` and `ω₀` on the same loop
//! (errata E22, E23).

mod across;
mod separation;

use super::registry::{Check, Run};
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::PeriodicField;
use crate::model::catalogue::Ex442;
use crate::numerics::convergence::fit_power_law;
use crate::numerics::periodic_orbit::{
    ShootingOptions, SpectralRadius, find_periodic_orbit, spectral_radius_with_error,
};
use nalgebra::Vector3;

/// The four measured quantities at one parameter set, and the largest multiplier.
pub fn measure(f: &Ex442) -> Result<([f64; 4], SpectralRadius), Error> {
    // Start on the actuator's steady state for x = 0 (z = −cos(ω₀t)/ω₀ at resonance).
    let guess = Vector3::new(0.0, -1.0 / f.omega, 0.0);
    let orb = find_periodic_orbit(f, &guess, &ShootingOptions::default())?;
    let (mut vmax, mut umax) = (0.0f64, 0.0f64);
    for (t, s) in orb.times.iter().zip(&orb.samples) {
        vmax = vmax.max(f.input(s[0], *t).abs());
        umax = umax.max((1.0 - s[0]).abs());
    }
    let rho = spectral_radius_with_error(f, &orb, &ShootingOptions::default(), 100.0)?;
    Ok((
        [orb.ripple(0)?, orb.decay_rate(), vmax / umax, f.period()],
        rho,
    ))
}

const COLUMNS: [&str; 4] = ["ripple", "responsiveness", "input amplification", "period"];

/// Tolerance on a fitted exponent: the power laws hold up to `O(1/Q²)` and
/// `O(T/τ_c)` corrections, measured below 0.01 in this range; with the actuator faster than
/// the loop (`fast_actuator`), up to `O(loop rate / actuator rate)`, measured below 0.02.
pub const EXPONENT_TOLERANCE: f64 = 0.05;

struct Row {
    name: &'static str,
    values: [f64; 4],
    printed: [f64; 4],
    corrected: [f64; 4],
    make: fn(f64) -> Result<Ex442, crate::error::ModelError>,
    /// Where the exponent tolerance comes from in this regime ([`SLOW_SOURCE`], [`FAST_SOURCE`]).
    tolerance_source: &'static str,
}

/// The tolerance's source where the actuator is the slower (`table-4.1/*`).
const SLOW_SOURCE: &str = "Table 4.1; tolerance from the O(1/Q²), O(T/τ_c) corrections (a chosen allowance, measured below 0.01)";

/// The tolerance's source where the actuator is ≥ 25× faster than the loop
/// (`table-4.1/*/fast-actuator`): there the loop sets the rate, and the corrections are
/// `O(loop rate / actuator rate)`, at most 1/25 in these sweeps.
const FAST_SOURCE: &str = "Table 4.1; tolerance from the O(loop rate / actuator rate) corrections of the fast regime, at most 1/25 here (a chosen allowance, deviations measured below 0.02)";

fn row(r: &Row) -> Result<Evidence, Error> {
    let mut cols: [Vec<f64>; 4] = Default::default();
    let mut radii = Vec::new();
    for &p in &r.values {
        let (m, mu) = measure(&(r.make)(p)?)?;
        radii.push(mu);
        for i in 0..4 {
            cols[i].push(m[i]);
        }
    }
    let mut e = Evidence::new(
        format!("table-4.1/{}", r.name),
        format!(
            "Table 4.1, row {}: exponents of ripple, responsiveness, input amplification and period",
            r.name
        ),
    );
    let (rho, rho_err) =
        SpectralRadius::worst(&radii).map_or((f64::NAN, f64::NAN), |r| (r.value, r.error));
    let mut exponents = Vec::new();
    let mut wrong_seen = true;
    let mut errata = Vec::new();
    for i in 0..4 {
        let fit = fit_power_law(&r.values, &cols[i])?;
        e = e
            .figure(format!("{} exponent (measured)", COLUMNS[i]), fit.order)
            .figure_with_floor(
                format!("{} exponent (printed)", COLUMNS[i]),
                r.printed[i],
                0.0,
            );
        exponents.push((
            COLUMNS[i],
            fit.order,
            r.corrected[i],
            fit.order_half_width(),
        ));
        if r.printed[i] != r.corrected[i] {
            wrong_seen &= (fit.order - r.printed[i]).abs() >= 0.5;
            errata.push(COLUMNS[i]);
        }
    }
    e = e
        .figure("max Floquet multiplier modulus", rho)
        .with(|mut e| {
            for (name, order, corrected, se) in &exponents {
                e = e
                    .within(
                        format!("{name} exponent within {EXPONENT_TOLERANCE} of the table (as corrected)"),
                        r.tolerance_source,
                        *order,
                        *corrected,
                        EXPONENT_TOLERANCE,
                    )
                    .error(*se, "the 95 % half-width of the log–log slope: Student's t (n − 2 dof) × its standard error");
            }
            e
        })
        .below(
            "|μ| < 1 at every point",
            "the closed loop converges to its orbit",
            rho,
            1.0,
        )
        .error(rho_err, "monodromy at rtol and rtol/100 (periodic_orbit::spectral_radius_with_error)");
    if !errata.is_empty() {
        e = e
            .require(
                format!(
                    "the printed {} entry is off by ≥ 0.5 in the exponent",
                    errata.join(", ")
                ),
                "an erratum must be seen, not assumed",
                wrong_seen,
            )
            .demonstration()
            .erratum("E5");
    }
    Ok(e)
}

/// All records of the group: they share one computation.
pub fn records() -> Result<Vec<Evidence>, Error> {
    let rows = [
        Row {
            name: "Q",
            values: [12.5, 25.0, 50.0, 100.0],
            printed: [0.0, -1.0, 1.0, 0.0],
            corrected: [0.0, -1.0, -1.0, 0.0],
            tolerance_source: SLOW_SOURCE,
            make: |q| Ex442::from_q(q, 50.0, 1.0),
        },
        Row {
            name: "omega0",
            values: [25.0, 50.0, 100.0, 200.0],
            printed: [-1.0, 1.0, -1.0, -1.0],
            corrected: [-1.0, 1.0, 1.0, -1.0],
            tolerance_source: SLOW_SOURCE,
            make: |w| Ex442::from_q(25.0, w, 1.0),
        },
        Row {
            name: "k",
            values: [625.0, 2500.0, 10000.0, 40000.0],
            printed: [-0.5, 0.0, 0.0, -0.5],
            corrected: [-0.5, 0.0, 0.0, -0.5],
            tolerance_source: SLOW_SOURCE,
            make: |k| Ex442::at_resonance(1.0, 2.0, k),
        },
        Row {
            name: "m",
            values: [0.25, 1.0, 4.0, 16.0],
            printed: [0.5, -1.0, 1.0, 0.5],
            corrected: [0.5, -1.0, 0.0, 0.5],
            tolerance_source: SLOW_SOURCE,
            make: |m| Ex442::at_resonance(m, 2.0, 2500.0),
        },
    ];
    let mut out = Vec::new();
    for r in &rows {
        out.push(row(r)?);
    }
    // M = 1/(ω₀A) in closed form against the printed Q/ω₀.
    let f = Ex442::from_q(25.0, 50.0, 1.0)?;
    out.push(
        Evidence::new(
            "ex-4.4.2/input-gain",
            "at resonance M = 1/(ω₀A) = mω₀/Q = b (the thesis prints Q/ω₀ = m/b)",
        )
        .figure("M = 1/(ω₀|T(jω₀)|)", f.input_gain())
        .figure("b", f.b)
        .figure("printed Q/ω₀", f.q() / f.omega0())
        .within(
            "M = b to 1e-12",
            "|T(jω₀)| = 1/(bω₀) exactly",
            f.input_gain(),
            f.b,
            1e-12 * f.b,
        )
        .demonstration()
        .above(
            "M ≠ Q/ω₀",
            "an erratum must be seen",
            (f.input_gain() - f.q() / f.omega0()).abs(),
            0.1,
        )
        .demonstration()
        .with(|e| {
            // The earlier v(x, t) = (ω₀/Q)(1 − x) sin(ω₀t): 1/(ω₀A(ω₀)) = ω₀/(QK) = mω₀/Q, so
            // the printed amplitude is M/m, right only for m = 1 (the figures' m = 1).
            let heavy = Ex442::at_resonance(4.0, 2.0, 2500.0);
            match heavy {
                Ok(h) => e
                    .figure("M at m = 4 (b = 2, k = 2500)", h.input_gain())
                    .figure("printed ω₀/Q of v(x, t) at m = 4", h.omega0() / h.q())
                    .within(
                        "the printed amplitude ω₀/Q of v(x, t) is M/m: at m = 4 a quarter of M, to 1e-12",
                        "1/(ω₀A(ω₀)) = ω₀/(QK), K = 1/m",
                        h.omega0() / h.q() * 4.0,
                        h.input_gain(),
                        1e-12 * h.input_gain(),
                    )
                    .demonstration(),
                Err(_) => e.require("the m = 4 system is built", "Ex442::at_resonance", false),
            }
        })
        .erratum("E5"),
    );
    out.push(poles()?);
    Ok(out)
}

/// The poles of Example 4.4.2's mechanical system `mz̈ + bż + kz = v` (E21). The print has
/// `λ = ω₀/(2Q) ± jω₀√(1 − 1/(4Q²))`, in the right half-plane, while the modes it names
/// next, `e^{−t/τ_c}`, decay. The roots of `s² + (ω₀/Q)s + ω₀²` are
/// `−ω₀/(2Q) ± jω₀√(1 − 1/(4Q²))`: measured here as the eigenvalues of the state matrix
/// `[[0, 1], [−k/m, −b/m]]` for `Q = 2, 5, 25` at `ω₀ = 50`, `m = 1` (Table 4.1's Q row).
pub fn poles() -> Result<Evidence, Error> {
    let (mut re_dev, mut im_dev, mut printed_gap) = (0.0f64, 0.0f64, f64::INFINITY);
    let mut worst_re = f64::NEG_INFINITY;
    for q in [2.0, 5.0, 25.0] {
        let f = Ex442::from_q(q, 50.0, 1.0)?;
        let a = nalgebra::Matrix2::new(0.0, 1.0, -f.k / f.m, -f.b / f.m);
        let w0 = f.omega0();
        let derived_re = -w0 / (2.0 * q);
        let derived_im = w0 * (1.0 - 1.0 / (4.0 * q * q)).sqrt();
        for l in crate::numerics::linalg::eigenvalues(&a)? {
            worst_re = worst_re.max(l.re);
            re_dev = re_dev.max((l.re - derived_re).abs() / w0);
            im_dev = im_dev.max((l.im.abs() - derived_im).abs() / w0);
            // The printed real part +ω₀/(2Q), against the measured one.
            printed_gap = printed_gap.min((w0 / (2.0 * q) - l.re).abs() / (w0 / q));
        }
    }
    Ok(Evidence::new(
        "ex-4.4.2/poles",
        "the poles of mz̈ + bż + kz = v are −ω₀/(2Q) ± jω₀√(1 − 1/(4Q²)) (printed with +ω₀/(2Q), in the right half-plane)",
    )
    .figure("largest Re λ over Q = 2, 5, 25 (ω₀ = 50)", worst_re)
    .figure_with_floor("max |Re λ + ω₀/(2Q)| / ω₀", re_dev, 1e-15)
    .figure_with_floor("max ||Im λ| − ω₀√(1 − 1/(4Q²))| / ω₀", im_dev, 1e-15)
    .figure("min |printed Re λ − Re λ| / (ω₀/Q)", printed_gap)
    .at_most(
        "Re λ = −ω₀/(2Q) and |Im λ| = ω₀√(1 − 1/(4Q²)), to 1e-12 ω₀",
        "the roots of s² + (ω₀/Q)s + ω₀²",
        re_dev.max(im_dev),
        1e-12,
    )
    .demonstration()
    .within(
        "the printed real part +ω₀/(2Q) is ω₀/Q away from every pole (the opposite sign)",
        "Example 4.4.2 as printed",
        printed_gap,
        1.0,
        1e-12,
    )
    .demonstration()
    .erratum("E21"))
}

/// The loop's own rate: the averaged `x̄' = (1 − x̄)² − 1` has slope −2 at 0 (1/s).
pub const LOOP_RATE: f64 = 2.0;

/// Table 4.1 in the other regime: the actuator's decay rate `ω₀/(2Q)` ≫ the loop's
/// [`LOOP_RATE`] (at least 25 ×, against 0.03–2 × in `table-4.1/*`, where the actuator
/// is the slower). There the slowest multiplier is the loop's, `e^{−2T}` to first order (the
/// actuator's modes decay within a period), so the responsiveness column is 0 for every
/// parameter; the ripple, input amplification and period columns do not depend on which
/// is slower (the ripple is the period's times the loop's, `M = b` exactly, `T = 2π/ω₀`)
/// and keep the corrected table's exponents. Each row's sweep is a factor 8 about a fast
/// operating point (`b` large: `ω₀/(2Q) = b/(2m)`).
pub fn fast_actuator() -> Result<Vec<Evidence>, Error> {
    let rows = [
        Row {
            name: "Q",
            values: [2.5, 5.0, 10.0, 20.0],
            printed: [0.0, -1.0, 1.0, 0.0],
            corrected: [0.0, 0.0, -1.0, 0.0],
            tolerance_source: FAST_SOURCE,
            make: |q| Ex442::from_q(q, 4000.0, 1.0),
        },
        Row {
            name: "omega0",
            values: [250.0, 500.0, 1000.0, 2000.0],
            printed: [-1.0, 1.0, -1.0, -1.0],
            corrected: [-1.0, 0.0, 1.0, -1.0],
            tolerance_source: FAST_SOURCE,
            make: |w| Ex442::from_q(2.5, w, 1.0),
        },
        Row {
            name: "k",
            values: [1.6e5, 6.4e5, 2.56e6, 1.024e7],
            printed: [-0.5, 0.0, 0.0, -0.5],
            corrected: [-0.5, 0.0, 0.0, -0.5],
            tolerance_source: FAST_SOURCE,
            make: |k| Ex442::at_resonance(1.0, 200.0, k),
        },
        Row {
            name: "m",
            values: [0.25, 1.0, 4.0, 16.0],
            printed: [0.5, -1.0, 1.0, 0.5],
            corrected: [0.5, 0.0, 0.0, 0.5],
            tolerance_source: FAST_SOURCE,
            make: |m| Ex442::at_resonance(m, 3200.0, 2.56e8),
        },
    ];
    let mut out = Vec::new();
    for r in &rows {
        let mut sep = (f64::INFINITY, 0.0f64);
        for &p in &r.values {
            let f = (r.make)(p)?;
            let rate = f.omega0() / (2.0 * f.q());
            sep = (sep.0.min(rate / LOOP_RATE), sep.1.max(rate / LOOP_RATE));
        }
        let e = row(r)?;
        out.push(
            Evidence {
                id: format!("table-4.1/{}/fast-actuator", r.name),
                claim: format!(
                    "Table 4.1, row {}, with the actuator much faster than the loop: the responsiveness exponent is 0 (the loop's rate), the other columns as corrected",
                    r.name
                ),
                ..e
            }
            .figure("actuator rate ω₀/(2Q) over the loop's rate 2, least", sep.0)
            .figure("actuator rate ω₀/(2Q) over the loop's rate 2, largest", sep.1),
        );
    }
    Ok(out)
}

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[
    Check::new(
        &[
            "table-4.1/Q",
            "table-4.1/omega0",
            "table-4.1/k",
            "table-4.1/m",
            "ex-4.4.2/input-gain",
            "ex-4.4.2/poles",
        ],
        Run::Many(records),
    ),
    Check::new(
        &[
            "table-4.1/Q/fast-actuator",
            "table-4.1/omega0/fast-actuator",
            "table-4.1/k/fast-actuator",
            "table-4.1/m/fast-actuator",
        ],
        Run::Many(fast_actuator),
    ),
    Check::new(
        &["table-4.1/across-separation"],
        Run::One(across::across_separation),
    ),
    Check::new(
        &["sec-5.4.2/q-and-omega0", "sec-5.4.2/actuator-bandwidth"],
        Run::Many(separation::records),
    ),
];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
