//! `--wrench-data FILE.csv`: measured (or CFD) mean wrenches in place of the model's
//! (5.7), from which the map (5.16) is fitted.
//!
//! The format: a header of twelve columns, each a name and its unit in brackets,
//! then one sample per line; `#` starts a comment line; blank lines are skipped.
//! ```text
//! gamma_r [1], gamma_l [1], beta_r [1], beta_l [1], rho_r [1], rho_l [1], f_x [N], f_y [N], f_z [N], tau_x [N m], tau_y [N m], tau_z [N m]
//! 0.12, -0.5, 0.3, 0.0, 0.9, -0.1, 1.2e-5, 0.0, 9.9e-4, 1.1e-7, 2.0e-8, -3.0e-9
//! ```
//! The six kinematic parameters `v = (γ_r, γ_l, β_r, β_l, ρ_r, ρ_l)` of (5.8)–(5.14)
//! are dimensionless (unit `1` or `-`) and lie in the unit box `|v_i| ≤ 1`; forces in
//! `N`, `mN` or `uN`/`µN`; torques in `N m`, `mN m` or `uN m` (also written `N·m`,
//! `N*m`, `Nm`). The body frame and signs are the model's (`Morphology`'s docs).
//! Greek names (`γ_r`, `τ_x`) are accepted. Every error names the line.

use crate::error::Error;
use crate::mfi::map::{MapFit, fit_pairs};
use nalgebra::SVector;

/// The columns, in order: ASCII names (a Greek spelling is also accepted).
pub const COLUMNS: [(&str, &str); 12] = [
    ("gamma_r", "γ_r"),
    ("gamma_l", "γ_l"),
    ("beta_r", "β_r"),
    ("beta_l", "β_l"),
    ("rho_r", "ρ_r"),
    ("rho_l", "ρ_l"),
    ("f_x", "f_x"),
    ("f_y", "f_y"),
    ("f_z", "f_z"),
    ("tau_x", "τ_x"),
    ("tau_y", "τ_y"),
    ("tau_z", "τ_z"),
];

/// Fewest samples: the affine fit has 7 unknowns per wrench component (`w₀` and a row
/// of `W`).
pub const MIN_SAMPLES: usize = 7;

/// Most samples read (as `mfi::map::MAX_MAP_SAMPLES`).
pub const MAX_SAMPLES: usize = crate::mfi::map::MAX_MAP_SAMPLES;

/// Largest data file read (64 MiB: a million samples of twelve numbers).
pub const MAX_BYTES: u64 = 64 << 20;

/// Measured samples `(v, w̄(v))`, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct WrenchData {
    /// The file as named on the command line.
    pub path: String,
    /// The kinematic parameters `v` (5.14) of each sample, one per data line.
    pub v: Vec<SVector<f64, 6>>,
    /// The mean wrench `w̄(v)` of each sample (N, N·m; body frame).
    pub w: Vec<SVector<f64, 6>>,
}

fn unit_scale(column: usize, unit: &str) -> Option<f64> {
    let u: String = unit
        .chars()
        .filter(|c| !c.is_whitespace() && *c != '·' && *c != '*' && *c != '.')
        .collect();
    match column {
        0..=5 => matches!(u.as_str(), "1" | "-" | "").then_some(1.0),
        6..=8 => match u.as_str() {
            "N" => Some(1.0),
            "mN" => Some(1e-3),
            "uN" | "µN" | "μN" => Some(1e-6),
            _ => None,
        },
        _ => match u.as_str() {
            "Nm" => Some(1.0),
            "mNm" => Some(1e-3),
            "uNm" | "µNm" | "μNm" => Some(1e-6),
            _ => None,
        },
    }
}

impl WrenchData {
    /// Reads and parses a data file (at most [`MAX_BYTES`]).
    pub fn from_csv_file(path: &std::path::Path) -> Result<Self, Error> {
        let name = path.display().to_string();
        let file_error = |m: String| Error::File {
            path: name.clone(),
            message: m,
        };
        let meta = std::fs::metadata(path).map_err(|e| file_error(e.to_string()))?;
        if !meta.is_file() {
            return Err(file_error("is not a regular file".into()));
        }
        if meta.len() > MAX_BYTES {
            return Err(file_error(format!(
                "is {} bytes, more than the limit insect::data::MAX_BYTES = {MAX_BYTES}",
                meta.len()
            )));
        }
        let text = std::fs::read_to_string(path).map_err(|e| file_error(e.to_string()))?;
        Self::from_csv_str(&text, &name)
    }

    /// Parses the CSV text of the file named `path` (see the module docs).
    pub fn from_csv_str(text: &str, path: &str) -> Result<Self, Error> {
        let err = |line: usize, reason: String| Error::Data {
            path: path.to_string(),
            line,
            reason,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (hl, header) = lines.next().ok_or_else(|| {
            err(
                1,
                "no header: the file has no line that is not blank or a comment".into(),
            )
        })?;
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        if cols.len() != 12 {
            return Err(err(
                hl,
                format!(
                    "the header has {} columns, expected 12: the six kinematic parameters then the six wrench components, each with its unit (`f_z [N]`)",
                    cols.len()
                ),
            ));
        }
        let mut scale = [1.0; 12];
        for (k, c) in cols.iter().enumerate() {
            let (ascii, greek) = COLUMNS[k];
            let (name, unit) = match (c.find('['), c.ends_with(']')) {
                (Some(i), true) => (c[..i].trim(), &c[i + 1..c.len() - 1]),
                _ => {
                    return Err(err(
                        hl,
                        format!(
                            "column {} `{c}` has no unit: write it as `{ascii} [unit]`",
                            k + 1
                        ),
                    ));
                }
            };
            if name != ascii && name != greek {
                return Err(err(
                    hl,
                    format!(
                        "column {} is `{name}`, expected `{ascii}` (the order: {})",
                        k + 1,
                        COLUMNS.map(|c| c.0).join(", ")
                    ),
                ));
            }
            scale[k] = unit_scale(k, unit).ok_or_else(|| {
                err(
                    hl,
                    format!(
                        "column {} `{name}`: unknown unit `{unit}` (kinematic parameters: 1; forces: N, mN, uN; torques: N m, mN m, uN m)",
                        k + 1
                    ),
                )
            })?;
        }
        let (mut v, mut w) = (Vec::new(), Vec::new());
        for (ln, l) in lines {
            if v.len() >= MAX_SAMPLES {
                return Err(err(
                    ln,
                    format!("more than insect::data::MAX_SAMPLES = {MAX_SAMPLES} samples"),
                ));
            }
            let fields: Vec<&str> = l.split(',').map(str::trim).collect();
            if fields.len() != 12 {
                return Err(err(ln, format!("{} columns, expected 12", fields.len())));
            }
            let mut row = [0.0f64; 12];
            for (k, f) in fields.iter().enumerate() {
                let x: f64 = f.parse().map_err(|_| {
                    err(
                        ln,
                        format!("column {} `{}`: `{f}` is not a number", k + 1, COLUMNS[k].0),
                    )
                })?;
                let x = x * scale[k];
                if !x.is_finite() {
                    return Err(err(
                        ln,
                        format!("column {} `{}`: {f} is not finite", k + 1, COLUMNS[k].0),
                    ));
                }
                if k < 6 && x.abs() > 1.0 {
                    return Err(err(
                        ln,
                        format!(
                            "column {} `{}` = {f}: the kinematic parameters lie in the unit box |v_i| ≤ 1 (5.8)–(5.14)",
                            k + 1,
                            COLUMNS[k].0
                        ),
                    ));
                }
                row[k] = x;
            }
            v.push(SVector::<f64, 6>::from_fn(|i, _| row[i]));
            w.push(SVector::<f64, 6>::from_fn(|i, _| row[6 + i]));
        }
        if v.len() < MIN_SAMPLES {
            let last = text.lines().count().max(1);
            return Err(err(
                last,
                format!(
                    "{} samples, fewer than the {MIN_SAMPLES} parameters of each component's affine fit (w₀ and six entries of W)",
                    v.len()
                ),
            ));
        }
        Ok(Self {
            path: path.to_string(),
            v,
            w,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.v.len()
    }

    /// No samples (never, once parsed).
    pub fn is_empty(&self) -> bool {
        self.v.is_empty()
    }

    /// The map (5.16) fitted on the samples (a rank-deficient design, such as samples
    /// that vary only some parameters, is an error).
    pub fn fit(&self) -> Result<MapFit, Error> {
        fit_pairs(&self.v, &self.w)
    }

    /// The CSV of `samples` `(v, w̄)` in this format (SI units, shortest round-trip
    /// numbers): what a model-generated data file looks like.
    pub fn to_csv(v: &[SVector<f64, 6>], w: &[SVector<f64, 6>]) -> String {
        let mut s = String::from(
            "gamma_r [1], gamma_l [1], beta_r [1], beta_l [1], rho_r [1], rho_l [1], f_x [N], f_y [N], f_z [N], tau_x [N m], tau_y [N m], tau_z [N m]\n",
        );
        for (a, b) in v.iter().zip(w) {
            let row: Vec<String> = a.iter().chain(b.iter()).map(|x| format!("{x:e}")).collect();
            s.push_str(&row.join(", "));
            s.push('\n');
        }
        s
    }
}
