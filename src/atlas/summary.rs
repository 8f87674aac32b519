//! The atlas's summary: how many points hold hover and why the others fail, and,
//! along each axis, where the outcome changes (the boundary) and at which
//! wingbeat/bandwidth ratio, against the thesis's rule of thumb (§4.5: averaging
//! holds when the wingbeat is 3–5× faster than the closed loop).
//!
//! A **crossing** is a pair of neighbouring values of one axis, all other axes equal,
//! where one point passes and the other does not. Its bracket is the two points'
//! ratios. Against the rule: a bracket at or above 5 means the loop fails where the
//! rule promises averaging holds (the rule **fails** there); at or below 3 the loop holds
//! below the rule's range (the rule is **conservative** there); otherwise the bracket
//! meets 3–5 (**consistent**). Two criteria are summarized: a stable orbit (Floquet,
//! beyond the error bar), and holding hover (stable and ‖v‖∞ ≤ 1 on the orbit).

use super::grid::Grid;
use super::point::{Cause, PointRecord};
use crate::evidence::round_sig;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Crossings listed one by one in `summary.txt` when an axis has at most this many
/// (all are in `summary.json`).
const LISTED: usize = 12;

/// The rule of thumb's range of wingbeat/bandwidth (§4.5).
pub const RULE: (f64, f64) = (3.0, 5.0);

/// One crossing along an axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossing {
    /// The other axes' values.
    pub at: BTreeMap<String, f64>,
    /// The axis value where the criterion holds, and where it does not.
    #[serde(with = "crate::json::reals")]
    pub passing: f64,
    /// The axis value where it does not.
    #[serde(with = "crate::json::reals")]
    pub failing: f64,
    /// Their wingbeat/bandwidth ratios (`None`: no design there).
    #[serde(with = "crate::json::reals")]
    pub ratio_passing: Option<f64>,
    /// The failing point's ratio.
    #[serde(with = "crate::json::reals")]
    pub ratio_failing: Option<f64>,
    /// Why the failing point fails.
    pub cause: Option<Cause>,
    /// `fails`, `conservative` or `consistent` (see the module docs).
    pub rule: &'static str,
}

/// min, median (the lower middle), max.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// The smallest value.
    #[serde(with = "crate::json::reals")]
    pub min: f64,
    /// The lower middle value.
    #[serde(with = "crate::json::reals")]
    pub median: f64,
    /// The largest value.
    #[serde(with = "crate::json::reals")]
    pub max: f64,
}

impl Spread {
    fn of(mut xs: Vec<f64>) -> Option<Self> {
        if xs.is_empty() {
            return None;
        }
        xs.sort_by(f64::total_cmp);
        Some(Self {
            min: xs[0],
            median: xs[(xs.len() - 1) / 2],
            max: xs[xs.len() - 1],
        })
    }
}

/// One criterion along one axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Boundary {
    /// Lines along the axis (other axes fixed) that pass everywhere, nowhere, or change.
    pub lines_all_pass: usize,
    /// Lines that pass nowhere.
    pub lines_none_pass: usize,
    /// Lines that change along the axis.
    pub lines_changing: usize,
    /// The critical ratio: the passing side's ratio at each crossing.
    pub critical_ratio: Option<Spread>,
    /// Crossings by their verdict on the rule.
    pub rule_fails: usize,
    /// Crossings consistent with the rule.
    pub rule_consistent: usize,
    /// Crossings where the rule is conservative.
    pub rule_conservative: usize,
    /// Crossings whose failing point has no design (`Cause::Design`: no wing area
    /// carries the weight, or the target bandwidth is out of reach): a limit of the
    /// design, not of averaging, so neither counted against the rule nor in the
    /// critical ratio.
    pub no_design: usize,
    /// Every crossing.
    pub crossings: Vec<Crossing>,
}

/// Both criteria along one axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisSummary {
    /// The axis's name.
    pub axis: String,
    /// Its number of values.
    pub values: usize,
    /// The boundary of "a stable orbit".
    pub stable: Boundary,
    /// The boundary of "holds hover".
    pub holds: Boundary,
}

/// The summary written as `summary.json` (and, in words, `summary.txt`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The grid's hash ([`super::grid::Grid::hash`]).
    pub grid: String,
    /// The insect's name.
    pub insect: String,
    /// The loop flown.
    #[serde(rename = "loop")]
    pub loop_kind: super::grid::LoopKind,
    /// The grid's points.
    pub points: usize,
    /// Points that hold hover, that have a stable orbit, and the failures by cause.
    pub holding: usize,
    /// Points with a stable orbit.
    pub stable: usize,
    /// Failures by cause.
    pub causes: BTreeMap<&'static str, usize>,
    /// The unstable orbits by their dominant multiplier: `real_positive` (through +1),
    /// `real_negative` (through −1, period doubling), `complex` (a pair).
    pub unstable_through: BTreeMap<&'static str, usize>,
    /// The wingbeat/bandwidth ratios over the grid's designs.
    pub ratio: Option<Spread>,
    /// One summary per axis.
    pub axes: Vec<AxisSummary>,
}

fn rule_verdict(a: Option<f64>, b: Option<f64>) -> &'static str {
    match (a, b) {
        (Some(a), Some(b)) => {
            let (lo, hi) = (a.min(b), a.max(b));
            if lo >= RULE.1 {
                "fails"
            } else if hi <= RULE.0 {
                "conservative"
            } else {
                "consistent"
            }
        }
        // Without both ratios the bracket is open: its side is the known one's.
        (Some(r), None) | (None, Some(r)) if r >= RULE.1 => "fails",
        (Some(r), None) | (None, Some(r)) if r <= RULE.0 => "conservative",
        _ => "consistent",
    }
}

/// The boundary of `pass` along axis `k` (records in index order).
fn boundary(
    grid: &Grid,
    records: &[PointRecord],
    k: usize,
    pass: fn(&PointRecord) -> bool,
) -> Boundary {
    let axis = &grid.axes[k];
    // Lines along axis k: points equal in every other coordinate, walked in the axis's
    // increasing values.
    let mut order: Vec<usize> = (0..axis.values.len()).collect();
    order.sort_by(|&a, &b| axis.values[a].total_cmp(&axis.values[b]));
    let stride: usize = grid.axes[k + 1..].iter().map(|a| a.values.len()).product();
    let n = axis.values.len();
    let mut b = Boundary {
        lines_all_pass: 0,
        lines_none_pass: 0,
        lines_changing: 0,
        critical_ratio: None,
        rule_fails: 0,
        rule_consistent: 0,
        rule_conservative: 0,
        no_design: 0,
        crossings: Vec::new(),
    };
    let mut critical = Vec::new();
    for first in (0..records.len()).filter(|i| (i / stride).is_multiple_of(n)) {
        let line: Vec<&PointRecord> = order.iter().map(|j| &records[first + j * stride]).collect();
        let passes: Vec<bool> = line.iter().map(|r| pass(r)).collect();
        if passes.iter().all(|p| *p) {
            b.lines_all_pass += 1;
        } else if !passes.iter().any(|p| *p) {
            b.lines_none_pass += 1;
        } else {
            b.lines_changing += 1;
        }
        for w in 0..line.len().saturating_sub(1) {
            if passes[w] == passes[w + 1] {
                continue;
            }
            let (p, f) = if passes[w] {
                (line[w], line[w + 1])
            } else {
                (line[w + 1], line[w])
            };
            let at =
                p.at.iter()
                    .filter(|(name, _)| **name != axis.name)
                    .map(|(a, v)| (a.clone(), *v))
                    .collect();
            let rule = if f.cause == Some(Cause::Design) {
                "no_design"
            } else {
                rule_verdict(p.ratio(), f.ratio())
            };
            match rule {
                "no_design" => b.no_design += 1,
                "fails" => b.rule_fails += 1,
                "conservative" => b.rule_conservative += 1,
                _ => b.rule_consistent += 1,
            }
            if let (Some(r), false) = (p.ratio(), rule == "no_design") {
                critical.push(r);
            }
            b.crossings.push(Crossing {
                at,
                passing: p.at[&axis.name],
                failing: f.at[&axis.name],
                ratio_passing: p.ratio(),
                ratio_failing: f.ratio(),
                cause: f.cause,
                rule,
            });
        }
    }
    b.critical_ratio = Spread::of(critical);
    b
}

impl Summary {
    /// The summary of a complete atlas (`records` in index order, one per point).
    pub fn of(grid: &Grid, records: &[PointRecord]) -> Self {
        let mut causes: BTreeMap<&'static str, usize> =
            Cause::ALL.iter().map(|c| (c.label(), 0)).collect();
        for r in records {
            if let Some(c) = r.cause {
                *causes.entry(c.label()).or_default() += 1;
            }
        }
        let mut unstable_through: BTreeMap<&'static str, usize> =
            ["complex", "real_negative", "real_positive"]
                .into_iter()
                .map(|k| (k, 0))
                .collect();
        for r in records.iter().filter(|r| r.cause == Some(Cause::Unstable)) {
            if let Some([re, im]) = r.dominant_multiplier {
                // A real multiplier's imaginary part is 0 or round-off of the modulus.
                let key = if im.abs() > 1e-9 * re.hypot(im) {
                    "complex"
                } else if re > 0.0 {
                    "real_positive"
                } else {
                    "real_negative"
                };
                *unstable_through.entry(key).or_default() += 1;
            }
        }
        Self {
            grid: grid.hash(),
            insect: grid.insect_name.clone(),
            loop_kind: grid.loop_kind,
            points: records.len(),
            holding: records.iter().filter(|r| r.holds()).count(),
            stable: records.iter().filter(|r| r.stable()).count(),
            causes,
            unstable_through,
            ratio: Spread::of(records.iter().filter_map(PointRecord::ratio).collect()),
            axes: (0..grid.axes.len())
                .map(|k| AxisSummary {
                    axis: grid.axes[k].name.clone(),
                    values: grid.axes[k].values.len(),
                    stable: boundary(grid, records, k, PointRecord::stable),
                    holds: boundary(grid, records, k, PointRecord::holds),
                })
                .collect(),
        }
    }

    /// The summary in words (`summary.txt`, and what `atlas` prints).
    pub fn text(&self) -> String {
        let g = |x: f64| round_sig(x, 3, 0.0);
        let mut s = String::new();
        let _ = writeln!(
            s,
            "atlas {}: {} points, insect {}, {} loop",
            self.grid,
            self.points,
            self.insect,
            self.loop_kind.label()
        );
        let causes: Vec<String> = Cause::ALL
            .iter()
            .map(|c| {
                format!(
                    "{} {}",
                    self.causes.get(c.label()).copied().unwrap_or(0),
                    c.label()
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "  {} hold hover, {} have a stable orbit; failures: {}",
            self.holding,
            self.stable,
            causes.join(", ")
        );
        let _ = writeln!(
            s,
            "  unstable orbits by their dominant multiplier: {} real > 0 (through +1), {} real < 0 (through -1), {} complex",
            self.unstable_through
                .get("real_positive")
                .copied()
                .unwrap_or(0),
            self.unstable_through
                .get("real_negative")
                .copied()
                .unwrap_or(0),
            self.unstable_through.get("complex").copied().unwrap_or(0)
        );
        if let Some(r) = &self.ratio {
            let _ = writeln!(
                s,
                "  wingbeat/bandwidth over the grid: {} to {} (median {})",
                g(r.min),
                g(r.max),
                g(r.median)
            );
        }
        let _ = writeln!(
            s,
            "the rule of thumb (section 4.5): averaging holds when the wingbeat is {}-{}x the closed loop's bandwidth",
            RULE.0, RULE.1
        );
        for a in &self.axes {
            let _ = writeln!(s, "  along {} ({} values):", a.axis, a.values);
            for (name, b) in [
                ("stable orbit", &a.stable),
                ("holds hover (stable, |v| <= 1)", &a.holds),
            ] {
                let lines = format!(
                    "{} lines change, {} pass throughout, {} fail throughout{}",
                    b.lines_changing,
                    b.lines_all_pass,
                    b.lines_none_pass,
                    if b.no_design > 0 {
                        format!(
                            "; {} crossings into a point without a design (not counted)",
                            b.no_design
                        )
                    } else {
                        String::new()
                    }
                );
                match &b.critical_ratio {
                    Some(c) => {
                        let verdict = if b.rule_fails > 0
                            && b.rule_consistent == 0
                            && b.rule_conservative == 0
                        {
                            "the rule fails: the loop breaks at ratios above 5"
                        } else if b.rule_conservative > 0
                            && b.rule_fails == 0
                            && b.rule_consistent == 0
                        {
                            "the rule is conservative: the loop holds below 3"
                        } else if b.rule_consistent > 0
                            && b.rule_fails == 0
                            && b.rule_conservative == 0
                        {
                            "consistent with the rule"
                        } else {
                            "the rule holds at some crossings and not at others"
                        };
                        let _ = writeln!(
                            s,
                            "    {name}: critical ratio {} / {} / {} (min / median / max over {} crossings); {} above 5x, {} within 3-5x, {} below 3x: {verdict}; {lines}",
                            g(c.min),
                            g(c.median),
                            g(c.max),
                            b.crossings.len() - b.no_design,
                            b.rule_fails,
                            b.rule_consistent,
                            b.rule_conservative
                        );
                    }
                    None => {
                        let _ = writeln!(s, "    {name}: no crossing along this axis; {lines}");
                    }
                }
                if b.crossings.len() <= LISTED {
                    for c in &b.crossings {
                        let at: Vec<String> =
                            c.at.iter()
                                .map(|(k, v)| format!("{k} = {}", g(*v)))
                                .collect();
                        let r = |x: Option<f64>| {
                            x.map_or("no design".to_string(), |x| format!("ratio {}", g(x)))
                        };
                        let _ = writeln!(
                            s,
                            "      {}: passes at {} ({}), not at {} ({}, {}) [{}]",
                            if at.is_empty() {
                                "-".to_string()
                            } else {
                                at.join(", ")
                            },
                            g(c.passing),
                            r(c.ratio_passing),
                            g(c.failing),
                            r(c.ratio_failing),
                            c.cause.map_or("?", |c| c.label()),
                            c.rule
                        );
                    }
                }
            }
        }
        s
    }
}
