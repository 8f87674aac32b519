//! The insects the crate names, and insects read from a file, each with the wing
//! area that carries its weight.
//!
//! Balancing needs the mean wrench (5.7), so it lives here, above [`super::wrench`],
//! and not in [`super::morphology`], which only holds and validates the parameters
//! (the dependency runs morphology ← aero ← wrench ← insects).

use super::morphology::Morphology;
use super::wrench::mean_wrench;
use crate::error::{Error, ModelError};

impl Morphology {
    /// The blowfly of the thesis's line of work, with the wing area balanced
    /// (v = 0 lift = mg). An error only if balancing fails, which these constants
    /// never make it do (tested); no silent fallback to the unbalanced wing.
    pub fn blowfly() -> Result<Self, Error> {
        Self::blowfly_unbalanced().balanced()
    }

    /// A fruit fly (Drosophila-sized), balanced as [`Morphology::blowfly`].
    pub fn fruit_fly() -> Result<Self, Error> {
        Self::fruit_fly_unbalanced().balanced()
    }

    /// The same insect with `A_w` scaled so that the mean vertical force at v = 0 is `mg`.
    ///
    /// Lift is `a·A_w + b·A_w²` (translational ∝ A_w; rotational ∝ A_w·c_max ∝ A_w²),
    /// so two evaluations fix `a`, `b` and the positive root is exact up to the
    /// cancellation in the fit; from a starting area far from the answer the fit is
    /// repeated from the root (at most 4 times). The result carries the weight to 1e-10
    /// relative, else "no wing area balances the weight" (a stroke plane tilted past
    /// 90° lifts downward at every area).
    pub fn balanced(&self) -> Result<Self, Error> {
        self.validate()?;
        let target = self.f0();
        let mut area = self.balanced_area(self.wing_area)?;
        for _ in 0..4 {
            let l = mean_wrench(
                &Self {
                    wing_area: area,
                    ..*self
                },
                &nalgebra::SVector::<f64, 6>::zeros(),
            )?
            .wrench[2];
            let miss = (l / target - 1.0).abs();
            if miss <= 1e-12 {
                break;
            }
            // Refit from the root: a fit near the answer cancels little (a starting area
            // 1e12 times the balanced one carried the weight to only 7e-7).
            area = self.balanced_area(area)?;
        }
        let out = Self {
            wing_area: area,
            ..*self
        };
        out.validate()?;
        let l = mean_wrench(&out, &nalgebra::SVector::<f64, 6>::zeros())?.wrench[2];
        let miss = (l / target - 1.0).abs();
        if miss.is_nan() || miss > 1e-10 {
            return Err(Error::Model(ModelError::WeightNotCarried {
                wing_area: area,
                lift_over_weight: l / target,
                reason: "no wing area balances the weight with this morphology",
            }));
        }
        Ok(out)
    }

    /// The positive root of the two-point fit of lift from `a1` and `2·a1`, m².
    fn balanced_area(&self, a1: f64) -> Result<f64, Error> {
        let lift = |area: f64| -> Result<f64, Error> {
            let m = Self {
                wing_area: area,
                ..*self
            };
            Ok(mean_wrench(&m, &nalgebra::SVector::<f64, 6>::zeros())?.wrench[2])
        };
        let a2 = 2.0 * a1;
        let (l1, l2) = (lift(a1)?, lift(a2)?);
        // l = a·A + b·A²: from l1 = a a1 + b a1², l2 = 2 a a1 + 4 b a1².
        let b = (l2 - 2.0 * l1) / (2.0 * a1 * a1);
        let a = (l1 - b * a1 * a1) / a1;
        let target = self.f0();
        // The cancellation-free root of b A² + a A − mg = 0 (b → 0 for symmetric strokes,
        // whose rotational lift averages out).
        let disc = a * a + 4.0 * b * target;
        if !(disc >= 0.0 && a + disc.sqrt() > 0.0) {
            return Err(Error::Model(ModelError::WeightNotCarried {
                wing_area: a1,
                lift_over_weight: l1 / target,
                reason: "no wing area balances the weight with this morphology",
            }));
        }
        Ok(2.0 * target / (a + disc.sqrt()))
    }

    /// Parses TOML; absent fields take the (balanced) blowfly's value.
    /// Set `balance_wing_area = true` to solve for `A_w` after loading.
    pub fn from_toml_str(text: &str) -> Result<Self, Error> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| Error::Config {
            message: e.to_string(),
        })?;
        Self::from_toml_table(table)
    }

    /// [`Morphology::from_toml_str`] on a parsed table (a caller that reads other keys
    /// of the same file removes them first: every key left must be a field).
    pub fn from_toml_table(mut table: toml::Table) -> Result<Self, Error> {
        let balance = match table.remove("balance_wing_area") {
            None => false,
            Some(toml::Value::Boolean(b)) => b,
            Some(other) => {
                return Err(Error::Config {
                    message: format!("balance_wing_area must be true or false, got {other}"),
                });
            }
        };
        let base = toml::Table::try_from(Self::blowfly()?).map_err(|e| Error::Config {
            message: e.to_string(),
        })?;
        let mut merged = base;
        // Not serialized when it is the thesis's (3.2), so not in `base`: a key all the same.
        merged.insert(
            "coefficients".to_string(),
            toml::Value::String("thesis".to_string()),
        );
        for (k, v) in table {
            if !merged.contains_key(&k) {
                return Err(Error::Config {
                    message: format!("unknown field `{k}`"),
                });
            }
            merged.insert(k, v);
        }
        let m: Self = merged
            .try_into()
            .map_err(|e: toml::de::Error| Error::Config {
                message: e.to_string(),
            })?;
        m.validate()?;
        if balance { m.balanced() } else { Ok(m) }
    }

    /// Reads and parses a TOML file.
    pub fn from_toml_file(path: &std::path::Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::File {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text)
    }
}
