//! The spine: every check produces one [`Evidence`] record.
//!
//! A record holds a stable id (e.g. `lemma-4.2.1/iii/ex-4.2.1`), the claim in
//! words, the figures measured (name → number, in insertion order), the bound
//! they are held to, and a verdict. `proofs/` asserts verdicts and snapshots
//! the rounded records; `verify` prints and writes them as JSON.

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

/// Pass or fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    Pass,
    Fail,
}

/// One measured number.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub name: String,
    pub value: f64,
    /// Values with `|value| < floor` are integrator noise: goldens show them as `< floor`.
    pub floor: f64,
    /// A point of a sweep or grid behind a fitted figure: kept in JSON and goldens, left
    /// out of `verify`'s table, which shows the fit.
    pub detail: bool,
}

/// One requirement a check holds its figures to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Requirement {
    /// The bound, in words and symbols, without measured numbers (stable for goldens).
    pub bound: String,
    /// Where the bound comes from: the theorem, a convergence study, the integrator.
    pub source: String,
    pub holds: bool,
    /// The compared numbers, when the requirement is one comparison (built by
    /// [`Evidence::at_most`] and its siblings): what margins are computed from.
    /// Not yet written to JSON or goldens.
    #[serde(skip)]
    pub comparison: Option<Comparison>,
}

/// A requirement as data: `value` against `limit` by `relation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    pub value: f64,
    pub relation: Relation,
    pub limit: f64,
}

/// How a value is held to its limit. `Within(tol)` compares `|value − limit| ≤ tol`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Relation {
    AtMost,
    Below,
    AtLeast,
    Above,
    Within(f64),
}

impl Comparison {
    /// Whether it holds; any NaN makes it fail.
    pub fn holds(&self) -> bool {
        let (v, l) = (self.value, self.limit);
        match self.relation {
            Relation::AtMost => v <= l,
            Relation::Below => v < l,
            Relation::AtLeast => v >= l,
            Relation::Above => v > l,
            Relation::Within(tol) => (v - l).abs() <= tol,
        }
    }

    /// How far inside the bound the value lies (negative: outside), in the value's units.
    pub fn margin(&self) -> f64 {
        let (v, l) = (self.value, self.limit);
        match self.relation {
            Relation::AtMost | Relation::Below => l - v,
            Relation::AtLeast | Relation::Above => v - l,
            Relation::Within(tol) => tol - (v - l).abs(),
        }
    }
}

/// The record of one check.
#[derive(Debug, Clone, PartialEq)]
pub struct Evidence {
    pub id: String,
    pub claim: String,
    pub figures: Vec<Figure>,
    pub requirements: Vec<Requirement>,
    /// The id of an erratum in `docs/errata.md` this check settles, if any.
    pub erratum: Option<String>,
    /// How an ambiguous print was read for this check, if it was.
    pub reading: Option<String>,
}

/// Default noise floor of a figure: below the integrator's `atol` (1e-12) times a margin.
pub const DEFAULT_FLOOR: f64 = 1e-9;

impl Evidence {
    pub fn new(id: impl Into<String>, claim: impl Into<String>) -> Self {
        Self {
            id: id.into(),
            claim: claim.into(),
            figures: Vec::new(),
            requirements: Vec::new(),
            erratum: None,
            reading: None,
        }
    }

    /// Records a figure with the default noise floor.
    pub fn figure(mut self, name: impl Into<String>, value: f64) -> Self {
        self.figures.push(Figure {
            name: name.into(),
            value,
            floor: DEFAULT_FLOOR,
            detail: false,
        });
        self
    }

    /// Records a [`Figure::detail`]: one point of a sweep or grid.
    pub fn detail(mut self, name: impl Into<String>, value: f64) -> Self {
        self.figures.push(Figure {
            name: name.into(),
            value,
            floor: DEFAULT_FLOOR,
            detail: true,
        });
        self
    }

    /// Records a figure whose values below `floor` are noise.
    pub fn figure_with_floor(mut self, name: impl Into<String>, value: f64, floor: f64) -> Self {
        self.figures.push(Figure {
            name: name.into(),
            value,
            floor,
            detail: false,
        });
        self
    }

    /// Adds a requirement; a NaN anywhere in `holds`' computation should make it `false`.
    pub fn require(
        mut self,
        bound: impl Into<String>,
        source: impl Into<String>,
        holds: bool,
    ) -> Self {
        self.requirements.push(Requirement {
            bound: bound.into(),
            source: source.into(),
            holds,
            comparison: None,
        });
        self
    }

    /// Adds a requirement that is one comparison, kept as data: the threshold is
    /// written once, and the margin can be computed.
    pub fn compare(
        mut self,
        bound: impl Into<String>,
        source: impl Into<String>,
        comparison: Comparison,
    ) -> Self {
        self.requirements.push(Requirement {
            bound: bound.into(),
            source: source.into(),
            holds: comparison.holds(),
            comparison: Some(comparison),
        });
        self
    }

    /// Requires `value ≤ limit`.
    pub fn at_most(
        self,
        bound: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        limit: f64,
    ) -> Self {
        self.compare(
            bound,
            source,
            Comparison {
                value,
                relation: Relation::AtMost,
                limit,
            },
        )
    }

    /// Requires `value < limit`.
    pub fn below(
        self,
        bound: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        limit: f64,
    ) -> Self {
        self.compare(
            bound,
            source,
            Comparison {
                value,
                relation: Relation::Below,
                limit,
            },
        )
    }

    /// Requires `value ≥ limit`.
    pub fn at_least(
        self,
        bound: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        limit: f64,
    ) -> Self {
        self.compare(
            bound,
            source,
            Comparison {
                value,
                relation: Relation::AtLeast,
                limit,
            },
        )
    }

    /// Requires `value > limit`.
    pub fn above(
        self,
        bound: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        limit: f64,
    ) -> Self {
        self.compare(
            bound,
            source,
            Comparison {
                value,
                relation: Relation::Above,
                limit,
            },
        )
    }

    /// Requires `|value − target| ≤ tol` (an order rule is `within(order, 1, 0.1)`).
    pub fn within(
        self,
        bound: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        target: f64,
        tol: f64,
    ) -> Self {
        self.compare(
            bound,
            source,
            Comparison {
                value,
                relation: Relation::Within(tol),
                limit: target,
            },
        )
    }

    pub fn erratum(mut self, id: impl Into<String>) -> Self {
        self.erratum = Some(id.into());
        self
    }

    /// Records how the print was read; repeated calls append (`; `-separated).
    pub fn reading(mut self, text: impl Into<String>) -> Self {
        let text = text.into();
        self.reading = Some(match self.reading.take() {
            Some(prev) => format!("{prev}; {text}"),
            None => text,
        });
        self
    }

    /// Pass iff there is at least one requirement, all hold, and every figure is finite
    /// or explicitly infinite (a NaN figure always fails).
    pub fn verdict(&self) -> Verdict {
        let ok = !self.requirements.is_empty()
            && self.requirements.iter().all(|r| r.holds)
            && self.figures.iter().all(|f| !f.value.is_nan());
        if ok { Verdict::Pass } else { Verdict::Fail }
    }

    pub fn passed(&self) -> bool {
        self.verdict() == Verdict::Pass
    }

    /// Value of a figure by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.figures
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.value)
    }

    /// All requirement bounds joined, for tables.
    pub fn bound_text(&self) -> String {
        self.requirements
            .iter()
            .map(|r| r.bound.as_str())
            .collect::<Vec<_>>()
            .join("; ")
    }

    /// The record with figures rounded to `digits` significant digits, for goldens.
    pub fn rounded(&self, digits: usize) -> RoundedEvidence<'_> {
        RoundedEvidence { e: self, digits }
    }
}

/// Rounds to `digits` significant digits, as text: stable across platforms as
/// long as the value is stable to about `digits + 2` digits.
pub fn round_sig(value: f64, digits: usize, floor: f64) -> String {
    if value.is_nan() {
        return "NaN".into();
    }
    if value.is_infinite() {
        return if value > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    if value.abs() < floor {
        return format!("< {floor:e}");
    }
    let s = format!("{:.*e}", digits.saturating_sub(1), value);
    // Present mid-sized numbers plainly: 1.23e0 → 1.23, 4.56e-2 → 0.0456.
    let (_, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-3..=4).contains(&exp) {
        let decimals = (digits as i32 - 1 - exp).max(0) as usize;
        let v: f64 = s.parse().unwrap_or(value);
        format!("{v:.decimals$}")
    } else {
        s
    }
}

struct FiguresMap<'a>(&'a [Figure], Option<usize>);

impl Serialize for FiguresMap<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for f in self.0 {
            match self.1 {
                Some(d) => m.serialize_entry(&f.name, &round_sig(f.value, d, f.floor))?,
                None => {
                    // JSON has no NaN/inf: write them as strings so the file stays valid.
                    if f.value.is_finite() {
                        m.serialize_entry(&f.name, &f.value)?
                    } else {
                        m.serialize_entry(&f.name, &round_sig(f.value, 3, 0.0))?
                    }
                }
            }
        }
        m.end()
    }
}

impl Serialize for Evidence {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("id", &self.id)?;
        m.serialize_entry("claim", &self.claim)?;
        m.serialize_entry("verdict", &self.verdict())?;
        m.serialize_entry("figures", &FiguresMap(&self.figures, None))?;
        m.serialize_entry("bound", &self.bound_text())?;
        m.serialize_entry("requirements", &self.requirements)?;
        m.serialize_entry("erratum", &self.erratum)?;
        m.serialize_entry("reading", &self.reading)?;
        m.end()
    }
}

/// [`Evidence`] with rounded figures, as snapshotted in `golden/`.
pub struct RoundedEvidence<'a> {
    e: &'a Evidence,
    digits: usize,
}

impl Serialize for RoundedEvidence<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let e = self.e;
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("id", &e.id)?;
        m.serialize_entry("claim", &e.claim)?;
        m.serialize_entry("verdict", &e.verdict())?;
        m.serialize_entry("figures", &FiguresMap(&e.figures, Some(self.digits)))?;
        let req: Vec<String> = e
            .requirements
            .iter()
            .map(|r| {
                format!(
                    "[{}] {} ({})",
                    if r.holds { "ok" } else { "FAILS" },
                    r.bound,
                    r.source
                )
            })
            .collect();
        m.serialize_entry("requirements", &req)?;
        if let Some(x) = &e.erratum {
            m.serialize_entry("erratum", x)?;
        }
        if let Some(x) = &e.reading {
            m.serialize_entry("reading", x)?;
        }
        m.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comparisons_hold_fail_and_give_margins() {
        let e = Evidence::new("x", "c")
            .at_most("a ≤ 1", "s", 0.5, 1.0)
            .below("b < 1", "s", 1.0, 1.0)
            .at_least("c ≥ 2", "s", 3.0, 2.0)
            .above("d > 0", "s", f64::NAN, 0.0)
            .within("|p − 1| ≤ 0.1", "s", 1.05, 1.0, 0.1);
        let holds: Vec<bool> = e.requirements.iter().map(|r| r.holds).collect();
        assert_eq!(holds, [true, false, true, false, true]);
        let m: Vec<f64> = e
            .requirements
            .iter()
            .map(|r| r.comparison.map(|c| c.margin()).unwrap_or(f64::NAN))
            .collect();
        assert!((m[0] - 0.5).abs() < 1e-15 && m[1] == 0.0 && m[2] == 1.0);
        assert!((m[4] - 0.05).abs() < 1e-12);
        assert_eq!(e.verdict(), Verdict::Fail);
    }
}
