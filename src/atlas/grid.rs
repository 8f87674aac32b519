//! The atlas's grid: read from TOML, resolved into explicit axis values, hashed, cut
//! into frequency lines and shards.
//!
//! ```toml
//! insect = "blowfly"            # or "fruit_fly", or { file = "my_insect.toml" }
//! loop = "continuous"           # or "actuated" (through the thorax actuators), "held"
//!                               # (v held over each wingbeat), "actuated_held"
//! balance_wing_area = true      # re-balance A_w at every point (default true)
//!
//! [[axis]]
//! name = "wingbeat_frequency"   # Hz; any number field of `Morphology`, `weight_scale`
//!                               # or `bandwidth` (rad/s: the weight scale solved for)
//! range = [30.0, 600.0]
//! count = 34
//! spacing = "log"               # or "linear" (the default)
//!
//! [[axis]]
//! name = "weight_scale"
//! values = [1.0, 2.0, 4.0]
//! ```
//!
//! Points are numbered row-major in the axes' declared order (the last axis fastest).
//! A **line** is the set of points that differ only in the wingbeat frequency: the
//! atlas follows the orbit along it (continuation), so a line is the unit of work, of
//! sharding (`line mod N`) and of parallelism. Without a frequency axis every point is
//! its own line.

use crate::error::{AtlasError, Error};
use crate::mfi::Morphology;
use serde::{Deserialize, Serialize};

/// Most points of a grid (2²⁰ ≈ 10⁶, the size the issue asks for): a merge holds every
/// record in memory (about 1 kB each).
pub const MAX_POINTS: usize = 1 << 20;
/// Most axes of a grid.
pub const MAX_AXES: usize = 8;
/// Largest grid or insect file read (1 MiB): a grid is a few lines; a larger file is
/// a mistake, refused before it is read.
pub const MAX_FILE_BYTES: u64 = 1 << 20;
/// Version of the record format, part of the grid hash: records of another format
/// never merge.
pub const FORMAT: u32 = 2;

/// The name of the axis that scales the LQR weights (see [`Grid::weights`]).
pub const WEIGHT_SCALE: &str = "weight_scale";
/// The axis of target closed-loop bandwidths `max|λ|` (rad/s): at each point the weight
/// scale is solved for (`HoverScenario::with_bandwidth`), instead of set by
/// [`WEIGHT_SCALE`]; a grid has one or the other.
pub const BANDWIDTH: &str = "bandwidth";
/// The frequency axis, along which the atlas continues the orbit.
pub const FREQUENCY: &str = "wingbeat_frequency";

/// Which closed loop each point flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LoopKind {
    /// `v = −K_h x` updated continuously (`HoverLoop`, (5.23)), 12 states.
    Continuous,
    /// The same feedback through the thorax actuators (5.27)–(5.31) with the
    /// feedforward (5.31) (`ActuatedHover`, `Thorax::blowfly`), 20 states.
    Actuated,
    /// The other reading of (5.23): `v = −K_h x` computed at each wingbeat's start and
    /// held over it (`HoverLoop::held_wingbeat`, wingbeat-by-wingbeat as in §3.2), 12
    /// states; the orbit is a fixed point of the wingbeat map.
    Held,
    /// The held command through the thorax actuators with the feedforward (5.31) of
    /// the held `v` (`ActuatedHeld`), 20 states.
    ActuatedHeld,
}

impl LoopKind {
    /// The loop in words, as the summary prints it.
    pub fn label(&self) -> &'static str {
        match self {
            LoopKind::Continuous => "continuous-v",
            LoopKind::Actuated => "thorax-actuated",
            LoopKind::Held => "held-v",
            LoopKind::ActuatedHeld => "thorax-actuated held-v",
        }
    }
}

/// One axis: its name and every value it takes, in order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The parameter's name (a key of the grid file).
    pub name: String,
    /// Its values, in the order the grid runs them (the parameter's unit).
    pub values: Vec<f64>,
}

/// A resolved grid: everything a point's result depends on, so two runs with the same
/// [`Grid::hash`] compute the same records.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// [`FORMAT`].
    pub format: u32,
    /// The crate's version: a point computed by other code is another grid.
    pub crate_version: String,
    /// `blowfly`, `fruit_fly`, or the insect file as written in the grid file.
    pub insect_name: String,
    /// The insect every point starts from (balanced if it was loaded so), SI units.
    pub insect: Morphology,
    /// The closed loop flown at every point.
    #[serde(rename = "loop")]
    pub loop_kind: LoopKind,
    /// Re-balance the wing area at every point (after the morphology axes are set).
    pub balance_wing_area: bool,
    /// The axes, the last one varying fastest.
    pub axes: Vec<Axis>,
}

/// What the grid file says, before it is resolved.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GridFile {
    insect: Option<toml::Value>,
    #[serde(rename = "loop")]
    loop_kind: Option<LoopKind>,
    balance_wing_area: Option<bool>,
    #[serde(default)]
    axis: Vec<AxisFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisFile {
    name: String,
    values: Option<Vec<f64>>,
    range: Option<Vec<f64>>,
    count: Option<i64>,
    spacing: Option<String>,
}

fn grid_error(message: impl Into<String>) -> Error {
    Error::Atlas(AtlasError::Grid {
        message: message.into(),
    })
}

/// The file's text, refused above [`MAX_FILE_BYTES`] before it is read (also the
/// `insect` command's files).
pub fn read_small(path: &std::path::Path) -> Result<String, Error> {
    let file_error = |m: String| Error::File {
        path: path.display().to_string(),
        message: m,
    };
    let meta = std::fs::metadata(path).map_err(|e| file_error(e.to_string()))?;
    if !meta.is_file() {
        return Err(file_error("is not a regular file".into()));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(file_error(format!(
            "is {} bytes, more than the limit atlas::grid::MAX_FILE_BYTES = {MAX_FILE_BYTES}",
            meta.len()
        )));
    }
    std::fs::read_to_string(path).map_err(|e| file_error(e.to_string()))
}

impl Grid {
    /// Reads a grid file; an insect file it names is read relative to it.
    pub fn from_toml_file(path: &std::path::Path) -> Result<Self, Error> {
        let text = read_small(path)?;
        let dir = path.parent().unwrap_or(std::path::Path::new("."));
        Self::from_toml_str(&text, dir)
    }

    /// Parses and resolves a grid (see the module docs); an insect file is read
    /// relative to `dir`. Every axis value is checked on the base insect here, so a bad
    /// value is an error before any point runs; a combination that cannot hover (no
    /// wing area balances it) is a point's failure, recorded, not an error.
    pub fn from_toml_str(text: &str, dir: &std::path::Path) -> Result<Self, Error> {
        let file: GridFile = toml::from_str(text).map_err(|e| grid_error(e.to_string()))?;
        let (insect_name, insect) = match &file.insect {
            None => ("blowfly".to_string(), Morphology::blowfly()?),
            Some(toml::Value::String(s)) if s == "blowfly" => (s.clone(), Morphology::blowfly()?),
            Some(toml::Value::String(s)) if s == "fruit_fly" => {
                (s.clone(), Morphology::fruit_fly()?)
            }
            Some(toml::Value::Table(t))
                if t.len() == 1 && t.get("file").is_some_and(|f| f.is_str()) =>
            {
                let name = t["file"].as_str().unwrap_or_default().to_string();
                let text = read_small(&dir.join(&name))?;
                (name, insect_file_morphology(&text)?)
            }
            Some(other) => {
                return Err(grid_error(format!(
                    "insect must be \"blowfly\", \"fruit_fly\" or {{ file = \"insect.toml\" }}, got {other}"
                )));
            }
        };
        if file.axis.is_empty() {
            return Err(grid_error("no [[axis]]: a grid needs at least one axis"));
        }
        if file.axis.len() > MAX_AXES {
            return Err(Error::Atlas(AtlasError::TooLarge {
                what: "the number of axes",
                needed: file.axis.len().to_string(),
                limit: "atlas::grid::MAX_AXES",
                allowed: MAX_AXES,
            }));
        }
        let mut axes: Vec<Axis> = Vec::new();
        let mut points: usize = 1;
        for a in &file.axis {
            if axes.iter().any(|b| b.name == a.name) {
                return Err(grid_error(format!("axis `{}` is declared twice", a.name)));
            }
            if a.name != WEIGHT_SCALE
                && a.name != BANDWIDTH
                && !MORPHOLOGY_AXES.contains(&a.name.as_str())
            {
                return Err(grid_error(format!(
                    "unknown axis `{}`: the axes are `{WEIGHT_SCALE}`, `{BANDWIDTH}` and the number fields of the insect: {}",
                    a.name,
                    MORPHOLOGY_AXES.join(", ")
                )));
            }
            if [WEIGHT_SCALE, BANDWIDTH].contains(&a.name.as_str())
                && axes
                    .iter()
                    .any(|b| [WEIGHT_SCALE, BANDWIDTH].contains(&b.name.as_str()))
            {
                return Err(grid_error(format!(
                    "axes `{WEIGHT_SCALE}` and `{BANDWIDTH}` both set the LQR weights: declare one"
                )));
            }
            if a.name == "wing_area" && file.balance_wing_area.unwrap_or(true) {
                return Err(grid_error(
                    "axis `wing_area`: balance_wing_area = true solves for the wing area at every point; set balance_wing_area = false to sweep it",
                ));
            }
            let values = axis_values(a)?;
            points = points
                .checked_mul(values.len())
                .filter(|p| *p <= MAX_POINTS)
                .ok_or_else(|| {
                    Error::Atlas(AtlasError::TooLarge {
                        what: "the number of grid points",
                        needed: file
                            .axis
                            .iter()
                            .map(|a| {
                                a.count.map_or_else(
                                    || a.values.as_ref().map_or(0, Vec::len).to_string(),
                                    |c| c.to_string(),
                                )
                            })
                            .collect::<Vec<_>>()
                            .join(" × "),
                        limit: "atlas::grid::MAX_POINTS",
                        allowed: MAX_POINTS,
                    })
                })?;
            for &v in &values {
                check_value(&insect, &a.name, v)?;
            }
            axes.push(Axis {
                name: a.name.clone(),
                values,
            });
        }
        Ok(Self {
            format: FORMAT,
            crate_version: env!("CARGO_PKG_VERSION").to_string(),
            insect_name,
            insect,
            loop_kind: file.loop_kind.unwrap_or(LoopKind::Continuous),
            balance_wing_area: file.balance_wing_area.unwrap_or(true),
            axes,
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Never: an axis has at least one value.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The grid's identity: FNV-1a (64 bits) of its canonical JSON, 16 hex digits.
    /// Not cryptographic: it tells grids apart, it does not authenticate them.
    pub fn hash(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        format!("{h:016x}")
    }

    /// The axis values of point `index` (row-major, last axis fastest), axis order.
    pub fn coords(&self, index: usize) -> Vec<f64> {
        let mut rest = index;
        let mut out = vec![0.0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len();
            out[k] = a.values[rest % n];
            rest /= n;
        }
        out
    }

    /// Point `index` in words: `wingbeat_frequency = 30, weight_scale = 2`.
    pub fn describe(&self, index: usize) -> String {
        if index >= self.len() {
            return format!("beyond the grid's {} points", self.len());
        }
        self.axes
            .iter()
            .zip(self.coords(index))
            .map(|(a, v)| format!("{} = {}", a.name, crate::error::num(v)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Index of the frequency axis, if there is one.
    pub fn frequency_axis(&self) -> Option<usize> {
        self.axes.iter().position(|a| a.name == FREQUENCY)
    }

    /// The lines (see the module docs), each in the order the continuation walks it:
    /// from the highest wingbeat frequency down, where averaging holds best first.
    pub fn lines(&self) -> Vec<Vec<usize>> {
        let Some(f) = self.frequency_axis() else {
            return (0..self.len()).map(|i| vec![i]).collect();
        };
        // Stride of the frequency axis in the row-major numbering.
        let stride: usize = self.axes[f + 1..].iter().map(|a| a.values.len()).product();
        let nf = self.axes[f].values.len();
        let mut order: Vec<usize> = (0..nf).collect();
        order.sort_by(|&a, &b| self.axes[f].values[b].total_cmp(&self.axes[f].values[a]));
        (0..self.len())
            .filter(|i| (i / stride).is_multiple_of(nf))
            .map(|first| order.iter().map(|k| first + k * stride).collect())
            .collect()
    }

    /// The insect at a point: the morphology axes set, the wing area re-balanced if the
    /// grid says so. An error is the point's (it cannot hover), not the grid's.
    pub fn morphology_at(&self, coords: &[f64]) -> Result<Morphology, Error> {
        let mut m = self.insect;
        for (a, v) in self.axes.iter().zip(coords) {
            if a.name != WEIGHT_SCALE && a.name != BANDWIDTH {
                m = with_field(&m, &a.name, *v)?;
            }
        }
        if self.balance_wing_area {
            m.balanced()
        } else {
            m.validate()?;
            Ok(m)
        }
    }

    /// The weight scale at a point (1 without that axis): the Bryson state maxima are
    /// divided by it, `scenario::faster_weights` (Q × s², R unchanged; s > 1 is a
    /// faster loop).
    pub fn weights(&self, coords: &[f64]) -> f64 {
        self.axes
            .iter()
            .zip(coords)
            .find(|(a, _)| a.name == WEIGHT_SCALE)
            .map_or(1.0, |(_, v)| *v)
    }

    /// The target bandwidth at a point (rad/s), if the grid has that axis.
    pub fn target_bandwidth(&self, coords: &[f64]) -> Option<f64> {
        self.axes
            .iter()
            .zip(coords)
            .find(|(a, _)| a.name == BANDWIDTH)
            .map(|(_, v)| *v)
    }
}

/// The morphology of an insect file as `insect FILE.toml` reads it: its `name` is
/// ignored (the file's path names the insect here) and a `[control]` table is accepted
/// only when it holds the crate's weights (`HoverWeights::default`, which the atlas
/// scales by its `weight_scale` or `bandwidth` axis): other weights are refused, not
/// silently replaced.
fn insect_file_morphology(text: &str) -> Result<Morphology, Error> {
    let mut table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| grid_error(format!("the insect file: {e}")))?;
    let _ = table.remove("name");
    if let Some(control) = table.remove("control") {
        let d = crate::mfi::control::HoverWeights::default();
        let defaults = [
            ("position", d.position),
            ("velocity", d.velocity),
            ("angle_deg", d.angle.to_degrees()),
            ("rate", d.rate),
            ("input", d.input),
        ];
        let same = control.as_table().is_some_and(|t| {
            t.iter().all(|(k, v)| {
                let x = v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
                defaults
                    .iter()
                    .any(|(n, dv)| n == k && x.is_some_and(|x| (x - dv).abs() <= 1e-12 * dv.abs()))
            })
        });
        if !same {
            return Err(grid_error(
                "the insect file's [control] weights differ from the crate's (HoverWeights::default): the atlas scales those by its weight_scale or bandwidth axis; remove [control] or set it to the defaults",
            ));
        }
    }
    let text = toml::to_string(&table).map_err(|e| grid_error(e.to_string()))?;
    Morphology::from_toml_str(&text)
}

/// The number fields of `Morphology`, every one an axis (arrays such as `inertia` are
/// not). A test holds this list to the struct's serialized fields.
pub const MORPHOLOGY_AXES: [&str; 13] = [
    "mass",
    "wing_length",
    "wingbeat_frequency",
    "r2_hat",
    "c_hat",
    "x0_hat",
    "air_density",
    "wing_area",
    "max_chord_ratio",
    "body_damping",
    "gravity",
    "stroke_plane_tilt",
    "stroke_sign",
];

/// The field of `m` an axis sets (a match, not a TOML round trip: an axis of 10⁶ values
/// is checked in milliseconds).
fn field_mut<'a>(m: &'a mut Morphology, name: &str) -> Option<&'a mut f64> {
    Some(match name {
        "mass" => &mut m.mass,
        "wing_length" => &mut m.wing_length,
        "wingbeat_frequency" => &mut m.wingbeat_frequency,
        "r2_hat" => &mut m.r2_hat,
        "c_hat" => &mut m.c_hat,
        "x0_hat" => &mut m.x0_hat,
        "air_density" => &mut m.air_density,
        "wing_area" => &mut m.wing_area,
        "max_chord_ratio" => &mut m.max_chord_ratio,
        "body_damping" => &mut m.body_damping,
        "gravity" => &mut m.gravity,
        "stroke_plane_tilt" => &mut m.stroke_plane_tilt,
        "stroke_sign" => &mut m.stroke_sign,
        _ => return None,
    })
}

/// `m` with the number field `name` set to `v`.
fn with_field(m: &Morphology, name: &str, v: f64) -> Result<Morphology, Error> {
    let mut out = *m;
    *field_mut(&mut out, name).ok_or_else(|| grid_error(format!("unknown axis `{name}`")))? = v;
    Ok(out)
}

/// A value of an axis on the base insect: finite, and a valid insect field.
fn check_value(insect: &Morphology, name: &str, v: f64) -> Result<(), Error> {
    if name == WEIGHT_SCALE || name == BANDWIDTH {
        if !(v.is_finite() && v > 0.0) {
            return Err(grid_error(format!(
                "axis `{name}` = {}: must be finite and > 0",
                crate::error::num(v)
            )));
        }
        return Ok(());
    }
    with_field(insect, name, v)?
        .validate()
        .map_err(|e| grid_error(format!("axis `{name}` = {}: {e}", crate::error::num(v))))
}

/// The values of an axis: a list, or a range `[a, b]` with `count ≥ 2` points, linear
/// or logarithmic; finite, without repeats.
fn axis_values(a: &AxisFile) -> Result<Vec<f64>, Error> {
    let name = &a.name;
    let values = match (&a.values, &a.range) {
        (Some(v), None) => {
            if a.count.is_some() || a.spacing.is_some() {
                return Err(grid_error(format!(
                    "axis `{name}`: `count` and `spacing` go with `range`, not `values`"
                )));
            }
            if v.len() > MAX_POINTS {
                return Err(Error::Atlas(AtlasError::TooLarge {
                    what: "the number of values of an axis",
                    needed: v.len().to_string(),
                    limit: "atlas::grid::MAX_POINTS",
                    allowed: MAX_POINTS,
                }));
            }
            v.clone()
        }
        (None, Some(r)) => {
            let [lo, hi] = r[..] else {
                return Err(grid_error(format!(
                    "axis `{name}`: range must be [from, to], got {} numbers",
                    r.len()
                )));
            };
            let count = a
                .count
                .ok_or_else(|| grid_error(format!("axis `{name}`: a range needs `count`")))?;
            if count < 2 {
                return Err(grid_error(format!(
                    "axis `{name}`: count = {count}, a range needs at least 2 points (one value: values = [x])"
                )));
            }
            if count as u64 > MAX_POINTS as u64 {
                return Err(Error::Atlas(AtlasError::TooLarge {
                    what: "the number of values of an axis",
                    needed: count.to_string(),
                    limit: "atlas::grid::MAX_POINTS",
                    allowed: MAX_POINTS,
                }));
            }
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(grid_error(format!(
                    "axis `{name}`: range [{}, {}] must be finite and increasing",
                    crate::error::num(lo),
                    crate::error::num(hi)
                )));
            }
            let n = count as usize;
            let s = |k: usize| k as f64 / (n - 1) as f64;
            match a.spacing.as_deref().unwrap_or("linear") {
                "linear" => (0..n)
                    .map(|k| {
                        if k + 1 == n {
                            hi
                        } else {
                            lo + (hi - lo) * s(k)
                        }
                    })
                    .collect(),
                "log" => {
                    if lo <= 0.0 {
                        return Err(grid_error(format!(
                            "axis `{name}`: a log range needs from > 0, got {}",
                            crate::error::num(lo)
                        )));
                    }
                    let (l0, l1) = (lo.ln(), hi.ln());
                    (0..n)
                        .map(|k| match k {
                            0 => lo,
                            k if k + 1 == n => hi,
                            k => (l0 + (l1 - l0) * s(k)).exp(),
                        })
                        .collect()
                }
                other => {
                    return Err(grid_error(format!(
                        "axis `{name}`: spacing must be \"linear\" or \"log\", got \"{other}\""
                    )));
                }
            }
        }
        (None, None) => {
            return Err(grid_error(format!(
                "axis `{name}`: give `values = [...]` or `range = [from, to]` with `count`"
            )));
        }
        (Some(_), Some(_)) => {
            return Err(grid_error(format!(
                "axis `{name}`: give `values` or `range`, not both"
            )));
        }
    };
    if values.is_empty() {
        return Err(grid_error(format!("axis `{name}` has no values")));
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(grid_error(format!(
            "axis `{name}`: value {} is not finite",
            crate::error::num(*v)
        )));
    }
    let mut sorted = values.clone();
    sorted.sort_by(f64::total_cmp);
    if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
        return Err(grid_error(format!(
            "axis `{name}`: value {} appears twice (a range this fine repeats a value)",
            crate::error::num(w[0])
        )));
    }
    Ok(values)
}

/// The `k`-th of `n` deterministic, interleaved slices of the lines: line `j` is in
/// shard `j mod n`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard's index, `0 ≤ k < n`.
    pub k: usize,
    /// The number of shards.
    pub n: usize,
}

/// Most shards: far above any job array, low enough that a typo is caught.
pub const MAX_SHARDS: usize = 1 << 20;

impl Shard {
    /// The whole grid.
    pub const ALL: Shard = Shard { k: 0, n: 1 };

    /// `K/N` with `0 ≤ K < N ≤ MAX_SHARDS`.
    pub fn parse(spec: &str) -> Result<Self, Error> {
        let bad = |reason: &str| {
            Error::Atlas(AtlasError::Shard {
                spec: spec.to_string(),
                reason: reason.to_string(),
            })
        };
        let (k, n) = spec
            .split_once('/')
            .ok_or_else(|| bad("must be K/N, e.g. 0/4 (K counts from 0)"))?;
        let parse = |s: &str, what: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| bad(&format!("{what} `{s}` is not a whole number")))
        };
        Self::new(parse(k, "K")?, parse(n, "N")?).map_err(|e| match e {
            Error::Atlas(AtlasError::Shard { reason, .. }) => bad(&reason),
            e => e,
        })
    }

    /// Shard `k` of `n`, checked.
    pub fn new(k: usize, n: usize) -> Result<Self, Error> {
        let bad = |reason: String| {
            Error::Atlas(AtlasError::Shard {
                spec: format!("{k}/{n}"),
                reason,
            })
        };
        if n == 0 || n > MAX_SHARDS {
            return Err(bad(format!("N must be in 1..={MAX_SHARDS}")));
        }
        if k >= n {
            return Err(bad(format!("K must be below N (0..={})", n - 1)));
        }
        Ok(Self { k, n })
    }

    /// The shard a Slurm job array gives: `SLURM_ARRAY_TASK_ID` and
    /// `SLURM_ARRAY_TASK_COUNT`, with `SLURM_ARRAY_TASK_MIN` and `_STEP` when set (an
    /// array `--array=1-8` or `0-14:2` still gives shards 0, 1, 2, …). `None` when
    /// `SLURM_ARRAY_TASK_ID` is not set; an error when it is but the rest is missing or
    /// inconsistent. `env` reads a variable (the process environment, or a test's).
    pub fn from_slurm(env: impl Fn(&str) -> Option<String>) -> Result<Option<Self>, Error> {
        let Some(id) = env("SLURM_ARRAY_TASK_ID") else {
            return Ok(None);
        };
        let spec = format!(
            "SLURM_ARRAY_TASK_ID={id}, SLURM_ARRAY_TASK_COUNT={}",
            env("SLURM_ARRAY_TASK_COUNT").unwrap_or_else(|| "(unset)".into())
        );
        let bad = |reason: &str| {
            Error::Atlas(AtlasError::Shard {
                spec: spec.clone(),
                reason: reason.to_string(),
            })
        };
        let num = |name: &str, v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| bad(&format!("{name} `{v}` is not a whole number")))
        };
        let id = num("SLURM_ARRAY_TASK_ID", &id)?;
        let count = env("SLURM_ARRAY_TASK_COUNT")
            .ok_or_else(|| bad("SLURM_ARRAY_TASK_COUNT is not set"))?;
        let count = num("SLURM_ARRAY_TASK_COUNT", &count)?;
        let min = match env("SLURM_ARRAY_TASK_MIN") {
            Some(v) => num("SLURM_ARRAY_TASK_MIN", &v)?,
            None => 0,
        };
        let step = match env("SLURM_ARRAY_TASK_STEP") {
            Some(v) => num("SLURM_ARRAY_TASK_STEP", &v)?.max(1),
            None => 1,
        };
        if id < min || (id - min) % step != 0 {
            return Err(bad(&format!(
                "the task id is not min + k·step (min {min}, step {step})"
            )));
        }
        Self::new((id - min) / step, count)
            .map(Some)
            .map_err(|e| bad(&e.to_string()))
    }

    /// Whether line `j` is this shard's.
    pub fn has_line(&self, j: usize) -> bool {
        j % self.n == self.k
    }

    /// The name of this shard's points file.
    pub fn file_name(&self) -> String {
        format!("points-{}-of-{}.jsonl", self.k, self.n)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(text: &str) -> Result<Grid, Error> {
        Grid::from_toml_str(text, std::path::Path::new("."))
    }

    #[test]
    fn lines_walk_the_frequency_down_and_cover_every_point_once() {
        let g = grid(
            "[[axis]]\nname = \"weight_scale\"\nvalues = [1.0, 2.0]\n[[axis]]\nname = \"wingbeat_frequency\"\nvalues = [100.0, 300.0, 200.0]\n",
        )
        .unwrap();
        assert_eq!(g.len(), 6);
        let lines = g.lines();
        assert_eq!(lines, vec![vec![1, 2, 0], vec![4, 5, 3]]);
        assert_eq!(g.coords(4), vec![2.0, 300.0]);
        assert_eq!(g.describe(4), "weight_scale = 2, wingbeat_frequency = 300");
    }

    #[test]
    fn ranges_end_exactly_at_their_ends() {
        let g = grid("[[axis]]\nname = \"wingbeat_frequency\"\nrange = [30.0, 600.0]\ncount = 7\nspacing = \"log\"\n").unwrap();
        let v = &g.axes[0].values;
        assert_eq!((v[0], v[6]), (30.0, 600.0));
        assert!(v.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn bad_grids_are_typed_errors_naming_what_is_wrong() {
        for (text, needle) in [
            ("", "no [[axis]]"),
            (
                "[[axis]]\nname = \"wing_length\"\nvalues = []\n",
                "no values",
            ),
            (
                "[[axis]]\nname = \"nope\"\nvalues = [1.0]\n",
                "unknown axis `nope`",
            ),
            (
                "[[axis]]\nname = \"inertia\"\nvalues = [1.0]\n",
                "unknown axis `inertia`",
            ),
            (
                "[[axis]]\nname = \"mass\"\nvalues = [-1.0]\n",
                "must be > 0",
            ),
            (
                "[[axis]]\nname = \"mass\"\nrange = [1.0, 2.0]\ncount = 1\n",
                "at least 2",
            ),
            (
                "[[axis]]\nname = \"mass\"\nrange = [1.0, 2.0]\ncount = 9223372036854775807\n",
                "MAX_POINTS",
            ),
            (
                "[[axis]]\nname = \"mass\"\nrange = [0.001, 0.002]\ncount = 1024\n[[axis]]\nname = \"weight_scale\"\nrange = [1.0, 2.0]\ncount = 1025\n",
                "number of grid points",
            ),
            (
                "[[axis]]\nname = \"weight_scale\"\nvalues = [1.0, 1.0]\n",
                "appears twice",
            ),
            ("[[axis]]\nname = \"weight_scale\"\nvalues = [0.0]\n", "> 0"),
            (
                "[[axis]]\nname = \"weight_scale\"\nvalues = [1.0]\n[[axis]]\nname = \"weight_scale\"\nvalues = [2.0]\n",
                "declared twice",
            ),
            (
                "loop = \"holding\"\n[[axis]]\nname = \"weight_scale\"\nvalues = [1.0]\n",
                "unknown variant",
            ),
            (
                "insect = 3\n[[axis]]\nname = \"weight_scale\"\nvalues = [1.0]\n",
                "insect must be",
            ),
            (
                "insect = { file = \"/nonexistent.toml\" }\n[[axis]]\nname = \"weight_scale\"\nvalues = [1.0]\n",
                "nonexistent",
            ),
            (
                "[[axis]]\nname = \"mass\"\nrange = [1e-4, nan]\ncount = 3\n",
                "finite",
            ),
            (
                "[[axis]]\nname = \"mass\"\nrange = [-1.0, 1.0]\ncount = 3\nspacing = \"log\"\n",
                "from > 0",
            ),
            ("bogus = 1\n", "unknown field"),
            ("[[axis\n", "TOML"),
        ] {
            let e = grid(text).map(|_| ()).unwrap_err().to_string();
            assert!(
                e.contains(needle) || (needle == "TOML" && e.contains("atlas grid")),
                "{text:?}: {e}"
            );
        }
    }

    #[test]
    fn every_number_field_of_the_morphology_is_an_axis() {
        let t = toml::Table::try_from(Morphology::blowfly_unbalanced()).unwrap();
        let mut fields: Vec<&str> = t
            .iter()
            .filter(|(_, v)| v.is_float() || v.is_integer())
            .map(|(k, _)| k.as_str())
            .collect();
        let mut axes = MORPHOLOGY_AXES.to_vec();
        fields.sort();
        axes.sort();
        assert_eq!(fields, axes);
        let mut m = Morphology::blowfly_unbalanced();
        for (k, name) in MORPHOLOGY_AXES.iter().enumerate() {
            *field_mut(&mut m, name).unwrap() = k as f64 + 0.5;
        }
        let t = toml::Table::try_from(m).unwrap();
        for (k, name) in MORPHOLOGY_AXES.iter().enumerate() {
            assert_eq!(t[*name].as_float(), Some(k as f64 + 0.5), "{name}");
        }
    }

    #[test]
    fn shards_parse_and_refuse_what_is_not_a_shard() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
        for bad in [
            "3/3",
            "0/0",
            "-1/3",
            "a/3",
            "1",
            "",
            "1/2/3",
            "0/99999999999999999999",
        ] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        let env = |vars: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                vars.iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            }
        };
        assert_eq!(Shard::from_slurm(env(&[])).unwrap(), None);
        assert_eq!(
            Shard::from_slurm(env(&[
                ("SLURM_ARRAY_TASK_ID", "2"),
                ("SLURM_ARRAY_TASK_COUNT", "4")
            ]))
            .unwrap(),
            Some(Shard { k: 2, n: 4 })
        );
        assert_eq!(
            Shard::from_slurm(env(&[
                ("SLURM_ARRAY_TASK_ID", "5"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_STEP", "2")
            ]))
            .unwrap(),
            Some(Shard { k: 2, n: 3 })
        );
        assert!(Shard::from_slurm(env(&[("SLURM_ARRAY_TASK_ID", "2")])).is_err());
        assert!(
            Shard::from_slurm(env(&[
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "4")
            ]))
            .is_err()
        );
    }
}
