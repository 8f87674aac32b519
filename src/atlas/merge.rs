//! `atlas merge`: the points files of every shard, checked to hold each grid point
//! exactly once and of one grid, written as the atlas (`atlas.jsonl`, sorted by index;
//! `atlas.csv`) and its summary (`summary.json`, `summary.txt`). An unsharded run ends
//! with the same step on its own file, so the two give the same bytes.

use super::grid::Grid;
use super::point::PointRecord;
use super::run::{file_error, read_grid_file, read_points};
use super::summary::Summary;
use crate::error::{AtlasError, Error};
use crate::output::Output;
use std::path::{Path, PathBuf};

/// The merged atlas, one record per line in index order.
/// The merged points, one JSON record per line.
pub const ATLAS_FILE: &str = "atlas.jsonl";
/// The same points as CSV (for heat maps).
pub const CSV_FILE: &str = "atlas.csv";
/// The summary for tools, and for people.
pub const SUMMARY_JSON: &str = "summary.json";
/// The summary in words.
pub const SUMMARY_TEXT: &str = "summary.txt";
/// Points named in a "missing" error; the rest are counted.
const NAMED: usize = 5;

/// The points files (`points-K-of-N.jsonl`) of `dir`, by name.
pub fn points_files(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| file_error(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("points-") && n.ends_with(".jsonl"))
        })
        .collect();
    out.sort();
    Ok(out)
}

/// Every point of `grid` exactly once, from records found at the given locations
/// (`file:line`): sorted by index. A record of a point beyond the grid, at coordinates
/// not its index's, twice, or a point with no record, is an error naming it.
pub fn assemble(grid: &Grid, found: Vec<(String, PointRecord)>) -> Result<Vec<PointRecord>, Error> {
    let n = grid.len();
    let mut slots: Vec<Option<(String, PointRecord)>> = vec![None; n];
    for (loc, rec) in found {
        let corrupt = |reason: String| {
            let (path, line) = loc.rsplit_once(':').unwrap_or((&loc, "0"));
            Error::Atlas(AtlasError::Corrupt {
                path: path.to_string(),
                line: line.parse().unwrap_or(0),
                reason,
            })
        };
        if rec.index >= n {
            return Err(corrupt(format!(
                "point {} is beyond the grid's {n} points",
                rec.index
            )));
        }
        let expected: Vec<(String, f64)> = grid
            .axes
            .iter()
            .zip(grid.coords(rec.index))
            .map(|(a, v)| (a.name.clone(), v))
            .collect();
        let at: Vec<(String, f64)> = rec.at.iter().map(|(k, v)| (k.clone(), *v)).collect();
        let mut sorted = expected.clone();
        sorted.sort_by(|a, b| a.0.cmp(&b.0));
        if at != sorted {
            return Err(corrupt(format!(
                "point {} is recorded at {at:?}, but the grid has it at {}",
                rec.index,
                grid.describe(rec.index)
            )));
        }
        let index = rec.index;
        if let Some((first, _)) = &slots[index] {
            return Err(Error::Atlas(AtlasError::Duplicate {
                index,
                at: grid.describe(index),
                first: first.clone(),
                second: loc,
            }));
        }
        slots[index] = Some((loc, rec));
    }
    let missing: Vec<usize> = (0..n).filter(|i| slots[*i].is_none()).collect();
    if !missing.is_empty() {
        let named: Vec<String> = missing
            .iter()
            .take(NAMED)
            .map(|i| format!("point {i} ({})", grid.describe(*i)))
            .collect();
        return Err(Error::Atlas(AtlasError::Missing {
            count: missing.len(),
            total: n,
            first: named.join("; "),
        }));
    }
    Ok(slots.into_iter().flatten().map(|(_, r)| r).collect())
}

/// Reads the records of the given points files of grid `grid`, with their locations.
pub fn read_files(grid: &Grid, files: &[PathBuf]) -> Result<Vec<(String, PointRecord)>, Error> {
    let hash = grid.hash();
    let mut found = Vec::new();
    for f in files {
        for (k, rec) in read_points(f, &hash, false)?.into_iter().enumerate() {
            found.push((format!("{}:{}", f.display(), k + 1), rec));
        }
    }
    Ok(found)
}

/// Merges the atlas directories `dirs`: one grid (every `grid.json` the same), every
/// point once over all their points files. Returns the grid and the records in
/// index order.
pub fn merge_dirs(dirs: &[PathBuf]) -> Result<(Grid, Vec<PointRecord>), Error> {
    let first = dirs.first().ok_or_else(|| {
        Error::Atlas(AtlasError::Grid {
            message: "atlas merge needs at least one directory".into(),
        })
    })?;
    let grid = read_grid_file(first)?;
    let hash = grid.hash();
    let mut files = Vec::new();
    for d in dirs {
        let g = read_grid_file(d)?;
        if g.hash() != hash {
            return Err(Error::Atlas(AtlasError::OtherGrid {
                path: d.join(super::run::GRID_FILE).display().to_string(),
                expected: hash,
                found: g.hash(),
            }));
        }
        files.extend(points_files(d)?);
    }
    // The same directory given twice would count its points twice: each file once.
    let mut seen = std::collections::BTreeSet::new();
    files.retain(|f| seen.insert(std::fs::canonicalize(f).unwrap_or_else(|_| f.clone())));
    let records = assemble(&grid, read_files(&grid, &files)?)?;
    Ok((grid, records))
}

/// Writes the atlas and its summary into `out` (created if missing), each file
/// atomically; returns the summary.
pub fn write_atlas(grid: &Grid, records: &[PointRecord], out: &Path) -> Result<Summary, Error> {
    std::fs::create_dir_all(out).map_err(|e| file_error(out, e))?;
    let mut jsonl = String::new();
    for r in records {
        jsonl.push_str(&serde_json::to_string(r).map_err(|e| file_error(out, e))?);
        jsonl.push('\n');
    }
    let summary = Summary::of(grid, records);
    let json = serde_json::to_string_pretty(&summary).map_err(|e| file_error(out, e))? + "\n";
    for (name, text) in [
        (ATLAS_FILE, jsonl),
        (CSV_FILE, csv(grid, records)),
        (SUMMARY_JSON, json),
        (SUMMARY_TEXT, summary.text()),
    ] {
        let path = out.join(name);
        Output::prepare(&path)?.write(text.as_bytes())?;
    }
    Ok(summary)
}

/// A number for the CSV: the shortest text that reads back to it, empty for none.
fn cell(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v}"))
}

/// The atlas as CSV: one row per point, axes first.
pub fn csv(grid: &Grid, records: &[PointRecord]) -> String {
    let mut s = String::from("index");
    for a in &grid.axes {
        s.push(',');
        s.push_str(&a.name);
    }
    s.push_str(",bandwidth,ratio,orbit,start,max_mu,max_mu_error,distance_from_one,decay_rate,peak_unclipped_v,offset,pitch_offset_deg,pitch_ripple_deg,holds,cause\n");
    for r in records {
        s.push_str(&r.index.to_string());
        for v in grid.coords(r.index) {
            s.push_str(&format!(",{v}"));
        }
        let d = r.design.as_ref();
        let start = r.start.map_or("", |s| match s {
            super::point::Start::Hover => "hover",
            super::point::Start::Neighbour => "neighbour",
        });
        s.push_str(&format!(
            ",{},{},{},{start},{},{},{},{},{},{},{},{},{},{}\n",
            cell(d.map(|d| d.bandwidth)),
            cell(d.map(|d| d.ratio)),
            r.orbit,
            cell(r.max_mu),
            cell(r.max_mu_error),
            cell(r.distance_from_one),
            cell(r.decay_rate),
            cell(r.peak_unclipped_v),
            cell(r.offset),
            cell(r.pitch_offset_deg),
            cell(r.pitch_ripple_deg),
            r.holds(),
            r.cause.map_or("", |c| c.label()),
        ));
    }
    s
}
