//! The insect file: `name`, the morphology (absent fields take the balanced blowfly's
//! value), `balance_wing_area` and the `[control]` table of Bryson maxima.

use crate::error::Error;
use crate::mfi::control::HoverWeights;
use crate::mfi::morphology::Morphology;
use serde::{Deserialize, Serialize};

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
