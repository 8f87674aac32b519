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
/// `O(T/τ_c)` corrections, measured below 0.01 in this range.
pub const EXPONENT_TOLERANCE: f64 = 0.05;

struct Row {
    name: &'static str,
    values: [f64; 4],
    printed: [f64; 4],
    corrected: [f64; 4],
    make: fn(f64) -> Result<Ex442, crate::error::ModelError>,
}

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
                        "Table 4.1; tolerance from the O(1/Q²), O(T/τ_c) corrections (a chosen allowance, measured below 0.01)",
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
            make: |q| Ex442::from_q(q, 50.0, 1.0),
        },
        Row {
            name: "omega0",
            values: [25.0, 50.0, 100.0, 200.0],
            printed: [-1.0, 1.0, -1.0, -1.0],
            corrected: [-1.0, 1.0, 1.0, -1.0],
            make: |w| Ex442::from_q(25.0, w, 1.0),
        },
        Row {
            name: "k",
            values: [625.0, 2500.0, 10000.0, 40000.0],
            printed: [-0.5, 0.0, 0.0, -0.5],
            corrected: [-0.5, 0.0, 0.0, -0.5],
            make: |k| Ex442::at_resonance(1.0, 2.0, k),
        },
        Row {
            name: "m",
            values: [0.25, 1.0, 4.0, 16.0],
            printed: [0.5, -1.0, 1.0, 0.5],
            corrected: [0.5, -1.0, 0.0, 0.5],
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
        .erratum("E5"),
    );
    Ok(out)
}

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[Check::new(
    &[
        "table-4.1/Q",
        "table-4.1/omega0",
        "table-4.1/k",
        "table-4.1/m",
        "ex-4.4.2/input-gain",
    ],
    Run::Many(records),
)];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
