//! Step 2: the mean-wrench map (5.16) with R², the singular values of `W`, its rank and
//! the decoupling (5.18) of the five controllable degrees of freedom.

use crate::error::Error;
use crate::mfi::map::{MapFit, decoupling, normalized, singular_values};
use crate::mfi::morphology::Morphology;
use serde::{Deserialize, Serialize};

/// The singular-value ratio below which `W` loses a rank: 1 %, the level of
/// `eq-5.18/five-dof` (the thesis: "rank 5 … the sixth direction is negligible").
pub const RANK_LEVEL: f64 = 0.01;

/// Where the map came from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum MapSource {
    /// The quasi-steady model's mean wrench (5.7) on [`MAP_SAMPLES`](crate::mfi::scenario::MAP_SAMPLES) uniform samples of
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
    #[serde(with = "crate::json::reals")]
    pub w0: [f64; 6],
    /// `W` in units of f₀ (rows f_x, f_y, f_z), τ₀ (rows τ_x, τ_y, τ_z); columns
    /// γ_r, γ_l, β_r, β_l, ρ_r, ρ_l.
    #[serde(with = "crate::json::reals")]
    pub w: [[f64; 6]; 6],
    /// R² of the fit per wrench component.
    #[serde(with = "crate::json::reals")]
    pub r_squared: [f64; 6],
    /// Singular values of the normalized `W`, descending.
    #[serde(with = "crate::json::reals")]
    pub singular_values: [f64; 6],
    /// Singular values above [`RANK_LEVEL`] times the largest.
    pub rank: usize,
    /// `‖W T − E‖∞` on the five controlled rows (5.18): ≈ 0 when the five degrees of
    /// freedom are independently controllable.
    #[serde(with = "crate::json::reals")]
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

// The component names of the rows of `Figures::map`: the figure CSVs' own.
use crate::report::figures::COMPONENTS;

/// Figure 5.3's data for the insect (`Figures::map`).
pub(super) fn map_csv(m: &Morphology, fit: &MapFit) -> String {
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
