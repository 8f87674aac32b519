//! The spine: every check produces one [`Evidence`] record.
//!
//! A record holds a stable id (e.g. `lemma-4.2.1/iii/ex-4.2.1`), the claim in
//! words, the figures measured (name → number, in insertion order), the
//! requirements they are held to, and a verdict. `proofs/` asserts verdicts and
//! snapshots the rounded records; `verify` prints and writes them as JSON.
//!
//! **What a verdict rests on.** Each [`Requirement`] has a [`Kind`]:
//! - `proved`: an enclosure computed with rigorous rounding;
//! - `numerical`: a measured figure against a bound from the thesis or a derivation,
//!   with the figure's numerical `error`: it passes only if its margin exceeds the
//!   error, fails only if it misses by more than the error, and is `inconclusive`
//!   in between (or when it has no error estimate);
//! - `regression`: a value locked to notice change, not a claim of the thesis;
//! - `demonstration`: an erratum shown, or a construction that holds by design.
//!
//! A record fails if any requirement fails (or a figure is NaN), is inconclusive if
//! any is inconclusive, and passes otherwise. Its [`Evidence::kind`] is that of its
//! strongest requirement: a record with no `numerical` or `proved` requirement is
//! not evidence for the thesis, and `verify` counts it apart.

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

/// The outcome of a requirement or a record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Every requirement holds beyond its error bar.
    Pass,
    /// Some requirement is within its error bar of its bound, or not established.
    Inconclusive,
    /// Some requirement misses beyond its error bar (or a figure is NaN).
    Fail,
}

impl Verdict {
    /// `PASS`, `INCONCLUSIVE`, `FAIL`, as the table prints them.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Inconclusive => "INCONCLUSIVE",
            Verdict::Fail => "FAIL",
        }
    }
}

/// What kind of evidence a requirement is (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// A value locked to notice change, not a claim of the thesis.
    Regression,
    /// An erratum shown, or a construction that holds by design.
    Demonstration,
    /// A measured figure against a bound, with its numerical error.
    Numerical,
    /// An enclosure computed with rigorous rounding.
    Proved,
}

impl Kind {
    /// `proved`, `numerical`, `regression`, `demonstration`, as the table prints them.
    pub fn label(self) -> &'static str {
        match self {
            Kind::Proved => "proved",
            Kind::Numerical => "numerical",
            Kind::Regression => "regression",
            Kind::Demonstration => "demonstration",
        }
    }
}

/// One measured number.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The figure's name, with its quantity and where it was measured.
    pub name: String,
    /// The measured value (the unit the name states).
    pub value: f64,
    /// Values with `|value| < floor` are integrator noise: goldens show them as `< floor`.
    pub floor: f64,
    /// A point of a sweep or grid behind a fitted figure: kept in JSON and goldens, left
    /// out of `verify`'s table, which shows the fit.
    pub detail: bool,
    /// An error estimate (a difference of two runs at round-off or tolerance level):
    /// kept in JSON and the table, left out of goldens, where its digits would not be
    /// stable across platforms.
    pub diagnostic: bool,
    /// A proved enclosure `[lower, upper]` of the quantity (outward-rounded interval
    /// arithmetic); `value` is then its midpoint. JSON writes the figure as
    /// `{"value", "lower", "upper"}`.
    pub enclosure: Option<(f64, f64)>,
}

/// One requirement a check holds its figures to.
#[derive(Debug, Clone, PartialEq)]
pub struct Requirement {
    /// The bound, in words and symbols, without measured numbers (stable for goldens).
    pub bound: String,
    /// Where the bound comes from: the theorem, a convergence study, the integrator.
    pub source: String,
    /// Whether the bound holds at the measured value (its error aside).
    pub holds: bool,
    /// What kind of evidence the requirement is.
    pub kind: Kind,
    /// The compared numbers, when the requirement is one comparison (built by
    /// [`Evidence::at_most`] and its siblings): what the margin is computed from.
    pub comparison: Option<Comparison>,
    /// The numerical uncertainty of the compared figure, in its units (≥ 0), and how
    /// it was estimated.
    pub error: Option<(f64, String)>,
    /// Why this claim is not established whatever the comparison says (a tolerance
    /// chosen from the measurement, a contradiction pending its explanation): the
    /// requirement is then inconclusive, and says why.
    pub not_established: Option<String>,
}

impl Requirement {
    /// How far inside the bound the value lies (negative: outside), if a comparison.
    pub fn margin(&self) -> Option<f64> {
        self.comparison.map(|c| c.margin())
    }

    /// The requirement's outcome (module docs).
    pub fn outcome(&self) -> Verdict {
        if self.not_established.is_some() {
            return Verdict::Inconclusive;
        }
        if !self.holds && self.kind != Kind::Numerical {
            return Verdict::Fail;
        }
        match self.kind {
            Kind::Numerical => match (self.margin(), &self.error) {
                (Some(m), Some((err, _))) if m.is_finite() && err.is_finite() && *err >= 0.0 => {
                    if m > *err {
                        Verdict::Pass
                    } else if m < -*err || (!self.holds && *err == 0.0) {
                        Verdict::Fail
                    } else {
                        Verdict::Inconclusive
                    }
                }
                // A NaN value, or a bound that fails outright with no error bar to hide in.
                _ if !self.holds => Verdict::Fail,
                // A claim without a margin and an error bar is not established.
                _ => Verdict::Inconclusive,
            },
            _ => Verdict::Pass,
        }
    }
}

impl Serialize for Requirement {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let num = |x: f64| -> serde_json::Value {
            serde_json::Number::from_f64(x)
                .map(serde_json::Value::Number)
                .unwrap_or_else(|| serde_json::Value::String(round_sig(x, 3, 0.0)))
        };
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("bound", &self.bound)?;
        m.serialize_entry("source", &self.source)?;
        m.serialize_entry("kind", &self.kind)?;
        m.serialize_entry("holds", &self.holds)?;
        m.serialize_entry("outcome", &self.outcome())?;
        if let Some(c) = &self.comparison {
            m.serialize_entry("value", &num(c.value))?;
            m.serialize_entry("relation", c.relation.symbol())?;
            m.serialize_entry("limit", &num(c.limit))?;
            if let Relation::Within(tol) = c.relation {
                m.serialize_entry("tolerance", &num(tol))?;
            }
            m.serialize_entry("margin", &num(c.margin()))?;
        }
        if let Some((err, how)) = &self.error {
            m.serialize_entry("error", &num(*err))?;
            m.serialize_entry("error_source", how)?;
        }
        if let Some(why) = &self.not_established {
            m.serialize_entry("not_established", why)?;
        }
        m.end()
    }
}

/// A requirement as data: `value` against `limit` by `relation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// The measured figure.
    pub value: f64,
    /// How it is held to `limit`.
    pub relation: Relation,
    /// The bound (the target, for [`Relation::Within`]).
    pub limit: f64,
}

/// How a value is held to its limit. `Within(tol)` compares `|value − limit| ≤ tol`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Relation {
    /// `value ≤ limit`.
    AtMost,
    /// `value < limit`.
    Below,
    /// `value ≥ limit`.
    AtLeast,
    /// `value > limit`.
    Above,
    /// `|value − limit| ≤ tol`, the tolerance given.
    Within(f64),
}

impl Relation {
    /// `≤`, `<`, `≥`, `>`, `≈` (within a tolerance).
    pub fn symbol(self) -> &'static str {
        match self {
            Relation::AtMost => "<=",
            Relation::Below => "<",
            Relation::AtLeast => ">=",
            Relation::Above => ">",
            Relation::Within(_) => "within",
        }
    }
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
    /// The record's stable id, e.g. `lemma-4.2.1/iii/ex-4.2.1`.
    pub id: String,
    /// The claim checked, in words.
    pub claim: String,
    /// The figures measured, in insertion order.
    pub figures: Vec<Figure>,
    /// The requirements the figures are held to.
    pub requirements: Vec<Requirement>,
    /// The id of an erratum in `docs/errata.md` this check settles, if any.
    pub erratum: Option<String>,
    /// How an ambiguous print was read for this check, if it was.
    pub reading: Option<String>,
    /// The sweeps behind the record's fitted orders, at full precision, for the report's
    /// log–log plots. Not serialized: JSON and goldens carry the same points as
    /// [`Figure::detail`]s.
    pub sweeps: Vec<SweepData>,
}

/// One sweep behind a fitted order: `values ≈ k·params^order`.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepData {
    /// The swept parameter's name (`T`, `ε`, `N`).
    pub parameter: String,
    /// What was measured at each point (`sup|x−x̄| on [0,b]`).
    pub what: String,
    /// The parameter's values, in the sweep's order.
    pub params: Vec<f64>,
    /// The measured values, one per parameter value.
    pub values: Vec<f64>,
    /// The fitted order `p` of `values ≈ k·params^p`.
    pub order: f64,
    /// The fitted constant `k`.
    pub constant: f64,
    /// `ln(v_{i+1}/v_i)/ln(p_{i+1}/p_i)`, one fewer than the points.
    pub local_slopes: Vec<f64>,
    /// The order the claim holds the fit to, and its tolerance, once a requirement
    /// names them ([`crate::theorems::generic::require_order`]).
    pub expected: Option<(f64, f64)>,
}

/// Default noise floor of a figure: below the integrator's `atol` (1e-12) times a margin.
pub const DEFAULT_FLOOR: f64 = 1e-9;

impl Evidence {
    /// An empty record: its id and its claim in words.
    pub fn new(id: impl Into<String>, claim: impl Into<String>) -> Self {
        Self {
            id: id.into(),
            claim: claim.into(),
            figures: Vec::new(),
            requirements: Vec::new(),
            erratum: None,
            reading: None,
            sweeps: Vec::new(),
        }
    }

    /// Records a figure with the default noise floor.
    pub fn figure(mut self, name: impl Into<String>, value: f64) -> Self {
        self.figures.push(Figure {
            name: name.into(),
            value,
            floor: DEFAULT_FLOOR,
            detail: false,
            diagnostic: false,
            enclosure: None,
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
            diagnostic: false,
            enclosure: None,
        });
        self
    }

    /// Records a [`Figure::detail`] whose values below `floor` are noise (`0.0`: none
    /// are, e.g. an interval result, exact on every platform).
    pub fn detail_with_floor(mut self, name: impl Into<String>, value: f64, floor: f64) -> Self {
        self = self.detail(name, value);
        if let Some(f) = self.figures.last_mut() {
            f.floor = floor;
        }
        self
    }

    /// Records a [`Figure::diagnostic`]: an error estimate, not in goldens.
    pub fn diagnostic(mut self, name: impl Into<String>, value: f64) -> Self {
        self.figures.push(Figure {
            name: name.into(),
            value,
            floor: DEFAULT_FLOOR,
            detail: false,
            diagnostic: true,
            enclosure: None,
        });
        self
    }

    /// Records a proved enclosure `[lower, upper]` ([`Figure::enclosure`]); `detail`
    /// as for [`Evidence::detail`].
    pub fn enclosure(
        mut self,
        name: impl Into<String>,
        lower: f64,
        upper: f64,
        detail: bool,
    ) -> Self {
        self.figures.push(Figure {
            name: name.into(),
            value: 0.5 * lower + 0.5 * upper,
            floor: DEFAULT_FLOOR,
            detail,
            diagnostic: false,
            enclosure: Some((lower, upper)),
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
            diagnostic: false,
            enclosure: None,
        });
        self
    }

    /// Adds a requirement that is a plain condition; a NaN anywhere in `holds`'
    /// computation should make it `false`. It is `numerical` without a margin, so
    /// inconclusive, until [`Evidence::kind`] names it a demonstration or regression:
    /// a thesis claim is a comparison ([`Evidence::at_most`] …) with an error.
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
            kind: Kind::Numerical,
            comparison: None,
            error: None,
            not_established: None,
        });
        self
    }

    /// Applies `f` to the record: for requirements added in a loop inside a builder chain.
    pub fn with(self, f: impl FnOnce(Self) -> Self) -> Self {
        f(self)
    }

    /// Names the kind of the last requirement added.
    pub fn kind(mut self, kind: Kind) -> Self {
        if let Some(r) = self.requirements.last_mut() {
            r.kind = kind;
        }
        self
    }

    /// The last requirement is a demonstration (an erratum shown, a construction).
    pub fn demonstration(self) -> Self {
        self.kind(Kind::Demonstration)
    }

    /// The last requirement is a regression lock, not a claim of the thesis.
    pub fn regression(self) -> Self {
        self.kind(Kind::Regression)
    }

    /// The last requirement is a thesis claim this check does not establish, and why:
    /// it is reported inconclusive whatever its comparison says, never pass and never
    /// fail, because the reason names what the comparison does not decide (an untested
    /// attribution of a shortfall to a modelling choice). Each use is listed, with the
    /// reason, in docs/inconclusive.md; `cargo test` checks the list is exact.
    pub fn not_established(mut self, why: impl Into<String>) -> Self {
        if let Some(r) = self.requirements.last_mut() {
            r.not_established = Some(why.into());
        }
        self
    }

    /// The numerical error of the last requirement's figure, and how it was estimated.
    pub fn error(mut self, error: f64, how: impl Into<String>) -> Self {
        if let Some(r) = self.requirements.last_mut() {
            // A negative error is a bug at the call site: NaN makes it inconclusive.
            r.error = Some((if error >= 0.0 { error } else { f64::NAN }, how.into()));
        }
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
            kind: Kind::Numerical,
            comparison: Some(comparison),
            error: None,
            not_established: None,
        });
        self
    }

    fn relation(
        self,
        bound: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        relation: Relation,
        limit: f64,
    ) -> Self {
        let c = Comparison {
            value,
            relation,
            limit,
        };
        self.compare(bound, source, c)
    }

    /// Requires `value ≤ limit`.
    pub fn at_most(
        self,
        bound: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        limit: f64,
    ) -> Self {
        self.relation(bound, source, value, Relation::AtMost, limit)
    }

    /// Requires `value < limit`.
    pub fn below(
        self,
        bound: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        limit: f64,
    ) -> Self {
        self.relation(bound, source, value, Relation::Below, limit)
    }

    /// Requires `value ≥ limit`.
    pub fn at_least(
        self,
        bound: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        limit: f64,
    ) -> Self {
        self.relation(bound, source, value, Relation::AtLeast, limit)
    }

    /// Requires `value > limit`.
    pub fn above(
        self,
        bound: impl Into<String>,
        source: impl Into<String>,
        value: f64,
        limit: f64,
    ) -> Self {
        self.relation(bound, source, value, Relation::Above, limit)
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

    /// Names the erratum of `docs/errata.md` the record settles.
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

    /// Fail if there is no requirement, a figure is NaN, or a requirement fails;
    /// inconclusive if a requirement is; pass otherwise.
    pub fn verdict(&self) -> Verdict {
        if self.requirements.is_empty() || self.figures.iter().any(|f| f.value.is_nan()) {
            return Verdict::Fail;
        }
        self.requirements
            .iter()
            .map(|r| r.outcome())
            .max()
            .unwrap_or(Verdict::Fail)
    }

    /// The strongest kind among the requirements (`proved` > `numerical` >
    /// `demonstration` > `regression`): what the record is evidence of.
    pub fn kind_of_record(&self) -> Kind {
        self.requirements
            .iter()
            .map(|r| r.kind)
            .max()
            .unwrap_or(Kind::Regression)
    }

    /// Whether the verdict is [`Verdict::Pass`].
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
/// long as the value is stable to about `digits + 2` digits. `digits` from 1 to 17
/// (an f64 has no more: 17 round-trips); 0 counts as 1 and more than 17 as 17.
pub fn round_sig(value: f64, digits: usize, floor: f64) -> String {
    // A digit count beyond what `format!` takes panicked; beyond 17 it is only noise.
    let digits = digits.clamp(1, 17);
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

/// JSON form of an enclosure figure (NaN/inf as strings, like plain figures).
struct EnclosureJson {
    value: f64,
    lower: f64,
    upper: f64,
}

impl Serialize for EnclosureJson {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(3))?;
        for (k, v) in [
            ("value", self.value),
            ("lower", self.lower),
            ("upper", self.upper),
        ] {
            if v.is_finite() {
                m.serialize_entry(k, &v)?;
            } else {
                m.serialize_entry(k, &round_sig(v, 3, 0.0))?;
            }
        }
        m.end()
    }
}

impl Serialize for FiguresMap<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        for f in self.0 {
            if self.1.is_some() && f.diagnostic {
                continue;
            }
            if let Some((lo, hi)) = f.enclosure {
                match self.1 {
                    Some(d) => m.serialize_entry(
                        &f.name,
                        &format!(
                            "[{}, {}]",
                            round_sig(lo, d, f.floor),
                            round_sig(hi, d, f.floor)
                        ),
                    )?,
                    None => m.serialize_entry(
                        &f.name,
                        &EnclosureJson {
                            value: f.value,
                            lower: lo,
                            upper: hi,
                        },
                    )?,
                }
                continue;
            }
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
        m.serialize_entry("kind", &self.kind_of_record())?;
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
        m.serialize_entry("kind", &e.kind_of_record())?;
        m.serialize_entry("figures", &FiguresMap(&e.figures, Some(self.digits)))?;
        let req: Vec<String> = e
            .requirements
            .iter()
            .map(|r| {
                let tag = match r.outcome() {
                    Verdict::Pass => "ok",
                    Verdict::Inconclusive => "INCONCLUSIVE",
                    Verdict::Fail => "FAILS",
                };
                // Margins and errors are in JSON and the table, not here: an error at
                // round-off level is not stable across platforms.
                format!("[{tag} {}] {} ({})", r.kind.label(), r.bound, r.source)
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
