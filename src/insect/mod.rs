//! `flapping_flight insect FILE.toml`: chapter 5 on a user's insect or robot.
//!
//! The steps, each the code the thesis's own checks run:
//! 1. the wing area balanced so that the mean lift at `v = 0` is `mg` (§5.1's
//!    normalization, [`Morphology::balanced`]), or the given area checked to carry the
//!    weight to [`WEIGHT_TOLERANCE`];
//! 2. the mean-wrench map `w̄(v) ≈ w₀ + W v` (5.16) fitted on 200 samples
//!    ([`fitted_map`]) or on measured samples ([`data`]), with R², the singular values
//!    of `W`, its rank at 1 % and the decoupling (5.18) of the five controllable
//!    degrees of freedom (f_x, f_z, τ_x, τ_y, τ_z);
//! 3. the hover gain `K_h` by LQR on (5.21) with Bryson weights ([`ControlWeights`],
//!    overridable in the file's `[control]` table), (5.22);
//! 4. the exact closed loop (5.23) shot for its periodic orbit from hover, its Floquet
//!    multipliers with an error bar and its pitch ripple (Figure 5.5's figures);
//! 5. the lowest wingbeat frequency at which that orbit stays stable, by the search of
//!    `sec-4.5/breaking-ratio` ([`floquet_break`]);
//! 6. the sensitivity of the dominant entries of `W` to the parameters the thesis does
//!    not state, by the variants of `eq-5.17/sensitivity` (model map only).
//!
//! The file is an insect file as [`Morphology::from_toml_str`] reads it (absent fields
//! take the balanced blowfly's value, and the report lists them), plus an optional
//! `name = "…"` and an optional `[control]` table. See `examples/insects/`.

mod balance;
pub mod data;
mod file;
mod flight;
mod map;
mod text;

pub use balance::{Balance, MAX_AREA_OVER_LENGTH_SQUARED, WEIGHT_TOLERANCE, balance};
pub use file::{ControlWeights, InsectFile};
pub use flight::{BreakingReport, ControlReport, OrbitReport, SensitivityReport, SensitivityRow};
pub use map::{MapReport, MapSource, RANK_LEVEL, map_report};

use crate::error::Error;
use crate::mfi::control::design_hover;
use crate::mfi::morphology::Morphology;
use crate::mfi::scenario::{HoverScenario, MAP_SAMPLES, fitted_map};
use crate::theorems::flight_control::breaking_ratio::floquet_break;
use flight::{breaking_report, orbit_report, sensitivity_report};
use map::map_csv;
use serde::{Deserialize, Serialize};
use text::n3;

/// The whole report: what `--json` writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InsectReport {
    /// The insect's name (the file's `name`, else its stem).
    pub name: String,
    /// The morphology flown (wing area balanced), SI units.
    pub morphology: Morphology,
    /// Fields the file did not give (the blowfly's values were taken).
    pub defaulted: Vec<String>,
    /// Step 1: the wing area balance.
    pub balance: Balance,
    /// Step 2: the mean-wrench map.
    pub map: MapReport,
    /// Step 3: the hover LQR design.
    pub control: ControlReport,
    /// Step 4: the exact hover orbit.
    pub orbit: OrbitReport,
    /// `None` when the search could not run (the message says why).
    pub breaking: Option<BreakingReport>,
    /// Why the breaking-ratio search could not run, when it could not.
    pub breaking_message: Option<String>,
    /// `None` with a data map (the variants are the model's).
    pub sensitivity: Option<SensitivityReport>,
    /// `true`: a stable hover orbit whose command stays in the unit box.
    pub hovers: bool,
    /// One line: the verdict and its reason.
    pub verdict: String,
    /// What a reader should know beside the verdict ([`notes`]).
    pub notes: Vec<String>,
    /// The data behind the figures (`--figures DIR`), not in the JSON.
    #[serde(skip)]
    pub figures: Figures,
}

/// CSV data of the insect's Figure 5.3 and Figure 5.5 (`insect --figures DIR`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Figures {
    /// Figure 5.3: `sample,component,predicted,exact` for every sample of the fit, in
    /// units of f₀ (forces) and τ₀ (torques); "exact" is the model's mean wrench (5.7),
    /// or the measured one with `--wrench-data`.
    pub map: String,
    /// Figure 5.5: the hover orbit over one period, `t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg`
    /// (the header alone when no orbit was found).
    pub orbit: String,
}

/// Below this wingbeat/bandwidth the design is outside §4.5's rule of thumb (3–5×, at
/// its upper end): averaging is not what carries it.
pub const RULE_OF_THUMB: f64 = 5.0;

/// Cautions beside the verdict: fields taken from the blowfly; a hover that is not a
/// trim (w̄(0) has components other than lift, beyond 1e-3 of f₀ or τ₀; with data, the
/// measured w₀ more than 5 % from mg ẑ); a wing of
/// an aspect ratio outside 1.5–10 (insects: about 2.5–5); a wingbeat less than
/// [`RULE_OF_THUMB`] times the bandwidth; a pitch ripple of 1° or more (§5.2).
pub fn notes(r: &InsectReport) -> Vec<String> {
    let mut out = Vec::new();
    if !r.defaulted.is_empty() {
        out.push(format!(
            "not in the file, the blowfly's values were taken: {}",
            r.defaulted.join(", ")
        ));
    }
    let names = [
        "f_x/f₀",
        "f_y/f₀",
        "f_z/f₀ − 1",
        "τ_x/τ₀",
        "τ_y/τ₀",
        "τ_z/τ₀",
    ];
    for (i, v) in r.balance.mean_wrench_at_zero.iter().enumerate() {
        let v = if i == 2 { v - 1.0 } else { *v };
        if v.abs() > 1e-3 {
            out.push(format!(
                "hover is not a trim: w̄(0) has {} = {} (the design linearizes about w̄(0) = mg ẑ; the feedback holds the rest with an offset)",
                names[i],
                n3(v)
            ));
        }
    }
    if matches!(r.map.source, MapSource::Data { .. }) {
        // The wing area is balanced on the model; the data may lift otherwise.
        let w0 = r.map.w0;
        let miss = (w0[2] - 1.0).abs().max(w0[0].abs()).max(w0[1].abs());
        if miss.is_nan() || miss > 0.05 {
            out.push(format!(
                "the measured map's w₀ is [{}] (f₀, τ₀): more than 5 % from the trim mg ẑ the model's wing area was balanced to; the design assumes that trim",
                w0.map(n3).join(", ")
            ));
        }
    }
    let ar = r.balance.aspect_ratio;
    if !(1.5..=10.0).contains(&ar) {
        out.push(format!(
            "the wing's aspect ratio R²/A_w = {} is outside 1.5–10 (insect wings: about 2.5–5): the quasi-steady coefficients of chapter 3 may not describe this wing",
            n3(ar)
        ));
    }
    if r.control.wingbeat_over_bandwidth < RULE_OF_THUMB {
        out.push(format!(
            "the wingbeat is only {}× the closed-loop bandwidth, below §4.5's 3–5× rule at its upper end: slower weights ([control]) give averaging more room",
            n3(r.control.wingbeat_over_bandwidth)
        ));
    }
    if let Some(rip) = r.orbit.pitch_ripple_upper_deg
        && rip >= 1.0
    {
        {
            out.push(format!(
                "the pitch ripple {}° is not below the 1° of §5.2 (Figure 5.5)",
                n3(rip)
            ));
        }
    }
    out
}

/// What [`run`] may skip.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Options {
    /// Skip the breaking-ratio search (the slowest step).
    pub skip_breaking: bool,
}

/// Runs steps 1–6 on `file`, with the map from `data` if given. An error only for a
/// design that cannot exist (no wing area, no map, no LQR); an orbit that is not found
/// or unstable is the report's verdict.
pub fn run(
    file: &InsectFile,
    data: Option<&data::WrenchData>,
    opts: Options,
) -> Result<InsectReport, Error> {
    let (m, balance) = balance(file)?;
    let weights = file.control.hover_weights();
    let (fit, source) = match data {
        None => (
            fitted_map(&m)?,
            MapSource::Model {
                samples: MAP_SAMPLES,
            },
        ),
        Some(d) => (
            d.fit()?,
            MapSource::Data {
                file: d.path.clone(),
                samples: d.len(),
            },
        ),
    };
    let map = map_report(&m, &fit, source)?;
    let design = design_hover(&m, &fit.w, &weights)?;
    let s = HoverScenario {
        morphology: m,
        fit: fit.clone(),
        weights,
        design,
    };
    let (a, b) = crate::mfi::control::hover_linearization(&m, &s.fit.w);
    let control = ControlReport {
        weights: file.control,
        controllability_rank: crate::mfi::control::controllability_rank(&a, &b)?,
        lqr_residual: s.design.lqr.relative_residual,
        bandwidth: s.design.bandwidth(),
        slowest_rate: s.design.slowest_rate(),
        wingbeat_over_bandwidth: s.wingbeat_over_bandwidth(),
        max_gain: s.design.k.amax(),
    };
    let (orbit, orbit_csv) = orbit_report(&s);
    let figures = Figures {
        map: map_csv(&m, &fit),
        orbit: orbit_csv,
    };
    // The search re-balances the wing area at each frequency (as `blowfly_at`); with a
    // data map, the measured W (in N and N·m per unit v) is held at every frequency.
    let data_fit = data.map(|_| fit.clone());
    let at = |f: f64| -> Result<HoverScenario, Error> {
        let mf = Morphology {
            wingbeat_frequency: f,
            ..m
        }
        .balanced()?;
        match &data_fit {
            None => HoverScenario::new(mf, weights),
            Some(fit) => Ok(HoverScenario {
                morphology: mf,
                fit: fit.clone(),
                weights,
                design: design_hover(&mf, &fit.w, &weights)?,
            }),
        }
    };
    let (breaking, breaking_message) = if opts.skip_breaking {
        (None, Some("skipped (--no-breaking)".to_string()))
    } else {
        match floquet_break(m.wingbeat_frequency, &at) {
            Ok(b) => (Some(breaking_report(&b, data.is_some())), None),
            Err(e) => (None, Some(e.to_string())),
        }
    };
    let sensitivity = match data {
        Some(_) => None,
        None => Some(sensitivity_report(&m)?),
    };
    let hovers = orbit.stable == Some(true) && orbit.peak_unclipped_v.is_some_and(|p| p <= 1.0);
    let verdict = verdict(&orbit, hovers);
    let mut report = InsectReport {
        name: file.name.clone(),
        morphology: m,
        defaulted: file.defaulted.clone(),
        balance,
        map,
        control,
        orbit,
        breaking,
        breaking_message,
        sensitivity,
        hovers,
        verdict,
        notes: Vec::new(),
        figures,
    };
    report.notes = notes(&report);
    Ok(report)
}

fn verdict(o: &OrbitReport, hovers: bool) -> String {
    if hovers {
        return "hovers: the exact closed loop has a stable periodic orbit near hover (every |μ| < 1 beyond its error bar) and its command stays in the unit box".into();
    }
    if !o.found {
        return format!(
            "does not hover: shooting from hover finds no periodic orbit ({})",
            o.message.as_deref().unwrap_or("no message")
        );
    }
    match o.stable {
        Some(false) => "does not hover: the orbit near hover is unstable (max |μ| > 1 beyond its error bar)".into(),
        None => "undecided: max |μ| is within its error bar of 1 (or the bar could not be estimated)".into(),
        Some(true) => "does not hover within the unit box: the orbit is stable but its unclipped command leaves ‖v‖∞ ≤ 1 (saturates)".into(),
    }
}
