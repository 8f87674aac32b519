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

pub mod data;

use crate::error::{Error, ModelError};
use crate::mfi::control::{HoverWeights, design_hover};
use crate::mfi::map::{MapFit, decoupling, normalized, singular_values};
use crate::mfi::morphology::Morphology;
use crate::mfi::scenario::{HoverScenario, MAP_SAMPLES, fitted_map};
use crate::mfi::wrench::mean_wrench;
use crate::numerics::periodic_orbit::{find_periodic_orbit, spectral_radius_with_error};
use crate::theorems::flight_control::breaking_ratio::{FloquetBreak, floquet_break};
use crate::theorems::mfi_model::wrench_map::{SENSITIVITY_ENTRIES, sensitivity_variants};
use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

/// A given (not balanced) wing area must carry the weight to this relative error: the
/// hover design linearizes about `w̄(0) = mg ẑ` (5.21), and a 0.1 % miss is a steady
/// vertical force the feedback must hold with a position offset (of ~1e-3·g/ω² ≈ µm at
/// the blowfly's bandwidth). A chosen tolerance: balance the area for an exact trim.
pub const WEIGHT_TOLERANCE: f64 = 1e-3;

/// Largest wing area over wing length squared (one wing's inverse aspect ratio): a
/// mean chord longer than the wing is not the thin wing of the quasi-steady model
/// (§3.3.1); insect wings have `R²/A_w` ≈ 2.5–5. A balanced area above this is an
/// error, not a design (the 3e10 m² wings).
pub const MAX_AREA_OVER_LENGTH_SQUARED: f64 = 1.0;

/// The singular-value ratio below which `W` loses a rank: 1 %, the level of
/// `eq-5.18/five-dof` (the thesis: "rank 5 … the sixth direction is negligible").
pub const RANK_LEVEL: f64 = 0.01;

/// Bryson's rule maxima for the hover LQR (5.22), as the file's `[control]` table gives
/// them. Defaults: the thesis harness's (`HoverWeights::default`): 1 cm, 0.1 m/s, 20°,
/// 10 rad/s, |v| ≤ 0.5.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlWeights {
    /// Largest acceptable position error, m.
    pub position: f64,
    /// Largest acceptable velocity error, m/s.
    pub velocity: f64,
    /// Largest acceptable attitude error, degrees.
    pub angle_deg: f64,
    /// Largest acceptable angular rate, rad/s.
    pub rate: f64,
    /// Largest intended kinematic parameter |v_i| (dimensionless, ≤ 1: the unit box).
    pub input: f64,
}

impl Default for ControlWeights {
    fn default() -> Self {
        let w = HoverWeights::default();
        Self {
            position: w.position,
            velocity: w.velocity,
            angle_deg: w.angle.to_degrees(),
            rate: w.rate,
            input: w.input,
        }
    }
}

impl ControlWeights {
    /// Every maximum finite and > 0; `input` at most 1 (the map is fitted in the unit box).
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |name: &str, v: f64, why: &str| Error::Config {
            message: format!("[control] {name} = {}: {why}", crate::error::num(v)),
        };
        for (name, v) in [
            ("position", self.position),
            ("velocity", self.velocity),
            ("angle_deg", self.angle_deg),
            ("rate", self.rate),
            ("input", self.input),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(name, v, "must be finite and > 0"));
            }
        }
        if self.input > 1.0 {
            return Err(bad(
                "input",
                self.input,
                "must be ≤ 1: v is limited to the unit box, where the map (5.16) is fitted",
            ));
        }
        if self.angle_deg > 180.0 {
            return Err(bad("angle_deg", self.angle_deg, "must be ≤ 180"));
        }
        Ok(())
    }

    /// The weights in the library's units (radians).
    pub fn hover_weights(&self) -> HoverWeights {
        HoverWeights {
            position: self.position,
            velocity: self.velocity,
            angle: self.angle_deg.to_radians(),
            rate: self.rate,
            input: self.input,
        }
    }
}

/// An insect file: the morphology as read (before balancing), whether to balance it,
/// the control weights, a name, and which fields were not in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct InsectFile {
    /// `name = "…"`, else the file's stem.
    pub name: String,
    /// The morphology as written (absent fields: the balanced blowfly's).
    pub morphology: Morphology,
    /// `balance_wing_area = true`.
    pub balance: bool,
    /// The `[control]` table, defaults filled in.
    pub control: ControlWeights,
    /// The morphology fields the file does not give (they take the blowfly's value).
    pub defaulted: Vec<String>,
}

impl InsectFile {
    /// Reads an insect file (at most `atlas::grid::MAX_FILE_BYTES`).
    pub fn from_toml_file(path: &std::path::Path) -> Result<Self, Error> {
        let text = crate::atlas::grid::read_small(path)?;
        let stem = path
            .file_stem()
            .map_or("insect".into(), |s| s.to_string_lossy().into_owned());
        Self::from_toml_str(&text, &stem)
    }

    /// Parses an insect file; `default_name` names it when it has no `name`.
    pub fn from_toml_str(text: &str, default_name: &str) -> Result<Self, Error> {
        let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| Error::Config {
            message: e.to_string(),
        })?;
        let name = match table.remove("name") {
            None => default_name.to_string(),
            Some(toml::Value::String(s)) => s,
            Some(other) => {
                return Err(Error::Config {
                    message: format!("name must be a string, got {other}"),
                });
            }
        };
        let control = match table.remove("control") {
            None => ControlWeights::default(),
            Some(toml::Value::Table(t)) => {
                // Absent keys keep their default: merge onto the defaults' table.
                let mut merged = toml::Table::try_from(ControlWeights::default()).map_err(|e| {
                    Error::Config {
                        message: e.to_string(),
                    }
                })?;
                for (k, v) in t {
                    if !merged.contains_key(&k) {
                        return Err(Error::Config {
                            message: format!(
                                "[control]: unknown field `{k}` (the fields: position, velocity, angle_deg, rate, input)"
                            ),
                        });
                    }
                    merged.insert(k, v);
                }
                merged
                    .try_into()
                    .map_err(|e: toml::de::Error| Error::Config {
                        message: format!("[control]: {e}"),
                    })?
            }
            Some(other) => {
                return Err(Error::Config {
                    message: format!("control must be a table ([control]), got {other}"),
                });
            }
        };
        control.validate()?;
        let balance = match table.remove("balance_wing_area") {
            None => false,
            Some(toml::Value::Boolean(b)) => b,
            Some(other) => {
                return Err(Error::Config {
                    message: format!("balance_wing_area must be true or false, got {other}"),
                });
            }
        };
        let all =
            toml::Table::try_from(Morphology::blowfly_unbalanced()).map_err(|e| Error::Config {
                message: e.to_string(),
            })?;
        let defaulted = all
            .keys()
            .filter(|k| !table.contains_key(*k))
            .cloned()
            .collect();
        // Read unbalanced: balancing (and its check) is the report's first step.
        let morphology = Morphology::from_toml_table(table)?;
        Ok(Self {
            name,
            morphology,
            balance,
            control,
            defaulted,
        })
    }
}

/// Step 1: the wing area, balanced or checked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Balance {
    /// The file asked for the area to be solved for.
    pub balanced: bool,
    /// The area in the file (or the blowfly's, if absent), m².
    pub given_wing_area: f64,
    /// The area flown, m².
    pub wing_area: f64,
    /// Mean lift at v = 0 over mg with the area flown.
    pub lift_over_weight: f64,
    /// The whole mean wrench at v = 0 in units of f₀ = mg (forces) and τ₀ = mgR
    /// (torques): hover is a trim only if all but the third are ≈ 0 (a tilted stroke
    /// plane or offset hinges leave a forward force or a pitch torque).
    pub mean_wrench_at_zero: [f64; 6],
    /// One wing's aspect ratio R²/A_w.
    pub aspect_ratio: f64,
}

/// Step 1 on `file`: the insect flown, and what was measured. An error
/// ([`ModelError::WeightNotCarried`]) if no area carries the weight, if the given one
/// misses it by more than [`WEIGHT_TOLERANCE`], or if the area is larger than
/// [`MAX_AREA_OVER_LENGTH_SQUARED`]·R².
pub fn balance(file: &InsectFile) -> Result<(Morphology, Balance), Error> {
    let given = file.morphology;
    let m = if file.balance {
        given.balanced()?
    } else {
        given.validate()?;
        given
    };
    let w = mean_wrench(&m, &SVector::zeros())?.wrench;
    let lift_over_weight = w[2] / m.f0();
    if !(lift_over_weight - 1.0).abs().le(&WEIGHT_TOLERANCE) {
        return Err(ModelError::WeightNotCarried {
            wing_area: m.wing_area,
            lift_over_weight,
            reason: if file.balance {
                "the balanced area misses the weight"
            } else {
                "the given wing area misses the weight by more than 0.1 % (insect::WEIGHT_TOLERANCE): set balance_wing_area = true, or correct wing_area"
            },
        }
        .into());
    }
    let ratio = m.wing_area / (m.wing_length * m.wing_length);
    // NaN is refused too.
    if ratio.is_nan() || ratio > MAX_AREA_OVER_LENGTH_SQUARED {
        return Err(ModelError::WeightNotCarried {
            wing_area: m.wing_area,
            lift_over_weight,
            reason: "only with a wing area above wing_length² (a mean chord longer than the wing, insect::MAX_AREA_OVER_LENGTH_SQUARED): the wing is too short, too slow or too light-loaded for this mass",
        }
        .into());
    }
    let mut mw = [0.0; 6];
    for i in 0..6 {
        mw[i] = w[i] / if i < 3 { m.f0() } else { m.tau0() };
    }
    Ok((
        m,
        Balance {
            balanced: file.balance,
            given_wing_area: given.wing_area,
            wing_area: m.wing_area,
            lift_over_weight,
            mean_wrench_at_zero: mw,
            aspect_ratio: 1.0 / ratio,
        },
    ))
}

/// Where the map came from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum MapSource {
    /// The quasi-steady model's mean wrench (5.7) on [`MAP_SAMPLES`] uniform samples of
    /// the unit box (seed `mfi::map::SEED`), as Figure 5.3.
    Model {
        /// The number of samples.
        samples: usize,
    },
    /// Measured or computed samples (`--wrench-data`).
    Data {
        /// The data file.
        file: String,
        /// Its number of samples.
        samples: usize,
    },
}

/// Step 2: the map (5.16) and its structure (5.18).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapReport {
    /// Where the map came from.
    pub source: MapSource,
    /// `w₀` in units of f₀, τ₀.
    pub w0: [f64; 6],
    /// `W` in units of f₀ (rows f_x, f_y, f_z), τ₀ (rows τ_x, τ_y, τ_z); columns
    /// γ_r, γ_l, β_r, β_l, ρ_r, ρ_l.
    pub w: [[f64; 6]; 6],
    /// R² of the fit per wrench component.
    pub r_squared: [f64; 6],
    /// Singular values of the normalized `W`, descending.
    pub singular_values: [f64; 6],
    /// Singular values above [`RANK_LEVEL`] times the largest.
    pub rank: usize,
    /// `‖W T − E‖∞` on the five controlled rows (5.18): ≈ 0 when the five degrees of
    /// freedom are independently controllable.
    pub decoupling_residual: Option<f64>,
    /// Why the decoupling does not exist, if it does not.
    pub decoupling_error: Option<String>,
    /// The five controllable degrees of freedom of (5.18).
    pub controllable: [String; 5],
}

/// Step 2 on a fitted map.
pub fn map_report(m: &Morphology, fit: &MapFit, source: MapSource) -> Result<MapReport, Error> {
    let wn = normalized(m, &fit.w);
    let s = singular_values(&wn)?;
    let rank = s.iter().filter(|v| **v > RANK_LEVEL * s[0]).count();
    let (decoupling_residual, decoupling_error) = match decoupling(&wn) {
        Ok((_, res, _)) => (Some(res), None),
        Err(e) => (None, Some(e.to_string())),
    };
    let mut w = [[0.0; 6]; 6];
    let mut w0 = [0.0; 6];
    for i in 0..6 {
        w0[i] = fit.w0[i] / if i < 3 { m.f0() } else { m.tau0() };
        for j in 0..6 {
            w[i][j] = wn[(i, j)];
        }
    }
    Ok(MapReport {
        source,
        w0,
        w,
        r_squared: fit.r_squared,
        singular_values: s,
        rank,
        decoupling_residual,
        decoupling_error,
        controllable: ["f_x", "f_z", "τ_x", "τ_y", "τ_z"].map(String::from),
    })
}

/// Step 3: the hover design (5.21)–(5.22).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlReport {
    /// The Bryson maxima used.
    pub weights: ControlWeights,
    /// Rank of the controllability matrix of (5.21) (12: controllable).
    pub controllability_rank: usize,
    /// Relative residual of the Riccati solution.
    pub lqr_residual: f64,
    /// Closed-loop bandwidth max|λ| of the averaged linear loop, rad/s.
    pub bandwidth: f64,
    /// Slowest closed-loop decay rate, 1/s.
    pub slowest_rate: f64,
    /// Wingbeat 2πf over the bandwidth (§4.5: 3–5× suffices by the rule of thumb).
    pub wingbeat_over_bandwidth: f64,
    /// Largest |entry| of `K_h`.
    pub max_gain: f64,
}

/// Step 4: the exact closed-loop hover orbit (5.23), Figure 5.5.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitReport {
    /// Shooting from hover converged.
    pub found: bool,
    /// Why not, or why the error bar is missing.
    pub message: Option<String>,
    /// Newton iterations.
    pub newton_iterations: Option<usize>,
    /// Every Floquet multiplier, `[re, im]`, by decreasing modulus.
    pub multipliers: Vec<[f64; 2]>,
    /// max |μ| and its error bar (the monodromy again at tolerances / 100).
    pub max_mu: Option<f64>,
    /// The error bar of `max_mu`.
    pub max_mu_error: Option<f64>,
    /// `true`: max|μ| + error < 1; `false`: max|μ| − error > 1; `None`: within the bar.
    pub stable: Option<bool>,
    /// Decay rate −ln(max|μ|)/T, 1/s.
    pub decay_rate: Option<f64>,
    /// Pitch ripple peak to peak on the orbit's samples, and its upper end between
    /// samples, degrees (§5.2: below 1°).
    pub pitch_ripple_deg: Option<f64>,
    /// The ripple's upper end between samples (degrees).
    pub pitch_ripple_upper_deg: Option<f64>,
    /// Mean position offset |p̄|, m, and mean pitch θ̄, degrees.
    pub mean_offset: Option<f64>,
    /// The mean pitch θ̄ (degrees).
    pub mean_pitch_deg: Option<f64>,
    /// Largest unclipped ‖v‖∞ on the orbit (> 1: the command saturates).
    pub peak_unclipped_v: Option<f64>,
}

/// Step 5: the lowest wingbeat frequency with a stable hover orbit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BreakingReport {
    /// Lowest wingbeat frequency found with a stable orbit, Hz.
    pub lowest_stable_hz: f64,
    /// Wingbeat/bandwidth there (the breaking ratio, §4.5).
    pub ratio: f64,
    /// max |μ| there.
    pub max_mu: f64,
    /// Peak unclipped ‖v‖∞ there.
    pub peak_unclipped_v: f64,
    /// The highest frequency with an unstable or no orbit, Hz (`None`: every frequency
    /// scanned was stable, down to `scanned_down_to_hz`).
    pub highest_unstable_hz: Option<f64>,
    /// The lowest frequency scanned (Hz).
    pub scanned_down_to_hz: f64,
    /// How the map is refitted at each frequency.
    pub method: String,
}

/// One variant of step 6.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensitivityRow {
    /// The assumption varied, in words.
    pub variant: String,
    /// The entries of [`SENSITIVITY_ENTRIES`] (units f₀, τ₀), or why the variant fails.
    pub entries: Option<[f64; 6]>,
    /// Why the variant fails, when it does.
    pub message: Option<String>,
}

/// Step 6: the dominant entries of `W` across the unstated assumptions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensitivityReport {
    /// The entries' names, `f_x/β_r` …
    pub entries: [String; 6],
    /// One row per variant.
    pub variants: Vec<SensitivityRow>,
    /// Largest relative change of an entry from the baseline over the variants.
    pub max_relative_change: f64,
    /// Every entry keeps its baseline sign in every variant.
    pub signs_kept: bool,
}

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

// The component names of the rows of `Figures::map`: the figure CSVs' own.
use crate::report::figures::COMPONENTS;

fn map_csv(m: &Morphology, fit: &MapFit) -> String {
    let mut s = String::from("sample,component,predicted,exact\n");
    for (k, (_, exact, pred)) in fit.samples.iter().enumerate() {
        for (i, name) in COMPONENTS.iter().enumerate() {
            let unit = if i < 3 { m.f0() } else { m.tau0() };
            s.push_str(&format!(
                "{k},{name},{:.6e},{:.6e}\n",
                pred[i] / unit,
                exact[i] / unit
            ));
        }
    }
    s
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

/// Step 4: shooting from hover with the checks' options (`flapping_shooting`), the
/// error bar as `fig-5.5/hover-orbit`'s (tolerances / 100).
fn orbit_report(s: &HoverScenario) -> (OrbitReport, String) {
    let lp = s.hover_loop();
    let sh = crate::mfi::body::flapping_shooting();
    let mut r = OrbitReport {
        found: false,
        message: None,
        newton_iterations: None,
        multipliers: Vec::new(),
        max_mu: None,
        max_mu_error: None,
        stable: None,
        decay_rate: None,
        pitch_ripple_deg: None,
        pitch_ripple_upper_deg: None,
        mean_offset: None,
        mean_pitch_deg: None,
        peak_unclipped_v: None,
    };
    let mut csv = String::from("t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg\n");
    let o = match find_periodic_orbit(&lp, &SVector::zeros(), &sh) {
        Ok(o) => o,
        Err(e) => {
            r.message = Some(e.to_string());
            return (r, csv);
        }
    };
    for (t, x) in o.times.iter().zip(&o.samples) {
        csv.push_str(&format!(
            "{t:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}\n",
            x[0],
            x[1],
            x[2],
            x[6].to_degrees(),
            x[7].to_degrees(),
            x[8].to_degrees()
        ));
    }
    r.found = true;
    r.newton_iterations = Some(o.iterations);
    let mut mus: Vec<[f64; 2]> = o.multipliers.iter().map(|z| [z.re, z.im]).collect();
    mus.sort_by(|a, b| {
        b[0].hypot(b[1])
            .total_cmp(&a[0].hypot(a[1]))
            .then(b[0].total_cmp(&a[0]))
            .then(b[1].total_cmp(&a[1]))
    });
    r.multipliers = mus;
    r.max_mu = Some(o.spectral_radius());
    r.decay_rate = Some(o.decay_rate());
    let mean = o.mean();
    r.mean_offset = Some(Vector3::new(mean[0], mean[1], mean[2]).norm());
    r.mean_pitch_deg = Some(mean[7].to_degrees());
    r.peak_unclipped_v = Some(lp.peak_unclipped(&o.samples));
    r.pitch_ripple_deg = o.ripple(7).ok().map(f64::to_degrees);
    match o.ripple_bounds(&lp, 7, &sh.integrator) {
        Ok((_, hi)) => r.pitch_ripple_upper_deg = Some(hi.to_degrees()),
        Err(e) => r.message = Some(format!("the ripple's upper end: {e}")),
    }
    match spectral_radius_with_error(&lp, &o, &sh, 100.0) {
        Ok(rho) => {
            r.max_mu_error = Some(rho.error);
            r.stable = rho.stable();
        }
        Err(e) => {
            r.message = Some(format!(
                "the error bar of max|μ| could not be estimated: {e}"
            ))
        }
    }
    (r, csv)
}

fn breaking_report(b: &FloquetBreak, from_data: bool) -> BreakingReport {
    BreakingReport {
        lowest_stable_hz: b.stable_hz,
        ratio: b.stable.0,
        max_mu: b.stable.1,
        peak_unclipped_v: b.stable.2,
        highest_unstable_hz: b.unstable_hz,
        scanned_down_to_hz: b.scanned_down_to_hz,
        method: if from_data {
            "sec-4.5/breaking-ratio's Floquet scan and bisection: at each frequency the wing area re-balanced and K_h redesigned on the measured W (held: the data are at one frequency)".into()
        } else {
            "sec-4.5/breaking-ratio's Floquet scan and bisection: at each frequency the wing area re-balanced, the map refitted and K_h redesigned with the same weights".into()
        },
    }
}

/// Step 6: `eq-5.17/sensitivity`'s variants on this insect, each re-balanced.
fn sensitivity_report(base: &Morphology) -> Result<SensitivityReport, Error> {
    let mut variants = Vec::new();
    let mut baseline: Option<[f64; 6]> = None;
    let (mut worst, mut signs_kept) = (0.0f64, true);
    for (name, m) in sensitivity_variants(base) {
        let entries = m.balanced().and_then(|m| {
            let w = normalized(&m, &fitted_map(&m)?.w);
            Ok(SENSITIVITY_ENTRIES.map(|(r, c, _)| w[(r, c)]))
        });
        match entries {
            Ok(e) => {
                if let Some(b) = baseline {
                    for j in 0..6 {
                        worst = worst.max(((e[j] - b[j]) / b[j]).abs());
                        signs_kept &= e[j] * b[j] > 0.0;
                    }
                } else {
                    baseline = Some(e);
                }
                variants.push(SensitivityRow {
                    variant: name.into(),
                    entries: Some(e),
                    message: None,
                });
            }
            Err(e) => {
                // The baseline itself was balanced in step 1; a variant may not balance.
                signs_kept = false;
                variants.push(SensitivityRow {
                    variant: name.into(),
                    entries: None,
                    message: Some(e.to_string()),
                });
            }
        }
    }
    Ok(SensitivityReport {
        entries: SENSITIVITY_ENTRIES.map(|(_, _, n)| n.to_string()),
        variants,
        max_relative_change: worst,
        signs_kept,
    })
}

/// A number for the text report: 3 significant digits.
fn n3(x: f64) -> String {
    crate::evidence::round_sig(x, 3, 0.0)
}

fn opt(x: Option<f64>) -> String {
    x.map_or("—".into(), n3)
}

impl InsectReport {
    /// The JSON `--json` writes (pretty, one trailing newline).
    pub fn json(&self) -> Result<String, Error> {
        serde_json::to_string_pretty(self)
            .map(|s| s + "\n")
            .map_err(|e| Error::Config {
                message: format!("cannot serialize the report: {e}"),
            })
    }

    /// The readable report.
    pub fn text(&self) -> String {
        let m = &self.morphology;
        let b = &self.balance;
        let mut s = String::new();
        let mut line = |t: String| {
            s.push_str(&t);
            s.push('\n');
        };
        line(format!("insect: {}", self.name));
        line(format!(
            "  m = {} kg, R = {} m, f = {} Hz, tilt = {} rad",
            n3(m.mass),
            n3(m.wing_length),
            n3(m.wingbeat_frequency),
            n3(m.stroke_plane_tilt)
        ));
        line("1. wing area (§5.1: w̄(0) = mg ẑ)".into());
        line(format!(
            "  {} A_w = {} m² (given {}), lift/weight = {}, aspect ratio R²/A_w = {}",
            if b.balanced { "balanced:" } else { "given:" },
            n3(b.wing_area),
            n3(b.given_wing_area),
            crate::evidence::round_sig(b.lift_over_weight, 6, 0.0),
            n3(b.aspect_ratio)
        ));
        line(format!(
            "  w̄(0)/(f₀, τ₀) = [{}]",
            b.mean_wrench_at_zero.map(n3).join(", ")
        ));
        let mp = &self.map;
        line(format!(
            "2. mean-wrench map (5.16), {}",
            match &mp.source {
                MapSource::Model { samples } => format!("model, {samples} samples"),
                MapSource::Data { file, samples } => format!("data {file}, {samples} samples"),
            }
        ));
        line(format!(
            "  R² (f_x f_y f_z τ_x τ_y τ_z) = [{}]",
            mp.r_squared.map(n3).join(", ")
        ));
        for (i, row) in ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"]
            .iter()
            .enumerate()
        {
            line(format!("  W[{row}] = [{}]", mp.w[i].map(n3).join(", ")));
        }
        line(format!(
            "  singular values = [{}], rank {} at {} %",
            mp.singular_values.map(n3).join(", "),
            mp.rank,
            RANK_LEVEL * 100.0
        ));
        line(match (mp.decoupling_residual, &mp.decoupling_error) {
            (Some(r), _) => format!(
                "  five controllable DOF ({}): decoupling (5.18) residual {}",
                mp.controllable.join(", "),
                n3(r)
            ),
            (None, Some(e)) => format!("  five controllable DOF: no decoupling (5.18): {e}"),
            _ => "  five controllable DOF: —".into(),
        });
        let c = &self.control;
        line("3. hover LQR (5.21)–(5.22)".into());
        line(format!(
            "  weights: {} m, {} m/s, {}°, {} rad/s, |v| ≤ {}",
            n3(c.weights.position),
            n3(c.weights.velocity),
            n3(c.weights.angle_deg),
            n3(c.weights.rate),
            n3(c.weights.input)
        ));
        line(format!(
            "  controllability rank {}, Riccati residual {}, bandwidth {} rad/s, slowest rate {} 1/s, wingbeat/bandwidth {}, max |K_h| {}",
            c.controllability_rank,
            n3(c.lqr_residual),
            n3(c.bandwidth),
            n3(c.slowest_rate),
            n3(c.wingbeat_over_bandwidth),
            n3(c.max_gain)
        ));
        let o = &self.orbit;
        line("4. exact closed-loop hover orbit (5.23), Figure 5.5".into());
        if o.found {
            line(format!(
                "  max |μ| = {} ± {} ({}), decay rate {} 1/s, Newton {} iterations",
                opt(o.max_mu),
                opt(o.max_mu_error),
                match o.stable {
                    Some(true) => "stable",
                    Some(false) => "unstable",
                    None => "marginal",
                },
                opt(o.decay_rate),
                o.newton_iterations.unwrap_or(0)
            ));
            line(format!(
                "  multipliers |μ| = [{}]",
                o.multipliers
                    .iter()
                    .map(|z| n3(z[0].hypot(z[1])))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            line(format!(
                "  pitch ripple {}° (upper end {}°), mean |p̄| {} m, mean pitch {}°, peak unclipped ‖v‖∞ {}",
                opt(o.pitch_ripple_deg),
                opt(o.pitch_ripple_upper_deg),
                opt(o.mean_offset),
                opt(o.mean_pitch_deg),
                opt(o.peak_unclipped_v)
            ));
        }
        if let Some(msg) = &o.message {
            line(format!("  note: {msg}"));
        }
        line("5. lowest wingbeat with a stable orbit (§4.5, the breaking ratio)".into());
        match &self.breaking {
            Some(br) => {
                line(format!(
                    "  {} Hz (wingbeat/bandwidth {}, max |μ| {}, peak unclipped ‖v‖∞ {}); {}",
                    n3(br.lowest_stable_hz),
                    n3(br.ratio),
                    n3(br.max_mu),
                    n3(br.peak_unclipped_v),
                    match br.highest_unstable_hz {
                        Some(f) => format!("unstable or lost at {} Hz", n3(f)),
                        None => format!(
                            "stable at every frequency scanned, down to {} Hz",
                            n3(br.scanned_down_to_hz)
                        ),
                    }
                ));
            }
            None => line(format!(
                "  not computed: {}",
                self.breaking_message.as_deref().unwrap_or("—")
            )),
        }
        line("6. sensitivity of W to the unstated parameters (eq-5.17/sensitivity)".into());
        match &self.sensitivity {
            Some(sr) => {
                line(format!("  {:<28} {}", "variant", sr.entries.join("  ")));
                for v in &sr.variants {
                    line(match (&v.entries, &v.message) {
                        (Some(e), _) => format!("  {:<28} {}", v.variant, e.map(n3).join("  ")),
                        (None, m) => format!("  {:<28} {}", v.variant, m.as_deref().unwrap_or("—")),
                    });
                }
                line(format!(
                    "  largest relative change {}, signs kept: {}",
                    n3(sr.max_relative_change),
                    if sr.signs_kept { "yes" } else { "no" }
                ));
            }
            None => {
                line("  not computed: the map is from data (the variants are the model's)".into())
            }
        }
        line(format!("verdict: {}", self.verdict));
        for n in &self.notes {
            line(format!("note: {n}"));
        }
        s
    }
}
