//! Running one shard of an atlas into a directory: its lines concurrently on the
//! current rayon pool, each line's points one after the other down in frequency (the
//! continuation), every record appended to the shard's points file as one line,
//! flushed and fsync'd before the next point starts. A killed run loses only the
//! points in flight; `resume` skips the points already in the file and continues each
//! line from its last recorded orbit, so it ends with the records an uninterrupted
//! run writes.

use super::grid::{Grid, Shard};
use super::point::{PointRecord, measure};
use crate::error::{AtlasError, Error};
use crate::output::Output;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The grid's description in an atlas directory.
pub const GRID_FILE: &str = "grid.json";

/// What a shard's run did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunReport {
    /// The shard's points file.
    pub points_file: PathBuf,
    /// Points of this shard, computed now, and found in the file (`resume`).
    pub shard_points: usize,
    /// Points computed now.
    pub computed: usize,
    /// Points found in the file (`--resume`).
    pub resumed: usize,
}

pub(super) fn file_error(path: &Path, message: impl std::fmt::Display) -> Error {
    Error::File {
        path: path.display().to_string(),
        message: message.to_string(),
    }
}

/// Writes `DIR/grid.json`, or checks that the one there is this grid's. Shards of one
/// atlas all write the same bytes (atomically), so they may race.
pub fn write_grid_file(grid: &Grid, dir: &Path) -> Result<(), Error> {
    let path = dir.join(GRID_FILE);
    let hash = grid.hash();
    if path.exists() {
        let found = read_grid_file(dir)?;
        if found.hash() != hash {
            return Err(Error::Atlas(AtlasError::OtherGrid {
                path: path.display().to_string(),
                expected: hash,
                found: found.hash(),
            }));
        }
        return Ok(());
    }
    let text = serde_json::to_string_pretty(grid).map_err(|e| file_error(&path, e))? + "\n";
    match Output::prepare(&path).and_then(|o| o.write(text.as_bytes())) {
        Ok(()) => Ok(()),
        // Another shard may have written it meanwhile (its temporary file can even
        // collide with ours, on another host with the same process id): then only
        // the grid it holds matters.
        Err(e) => match read_grid_file(dir) {
            Ok(found) if found.hash() == hash => Ok(()),
            _ => Err(e),
        },
    }
}

/// Reads `DIR/grid.json`.
pub fn read_grid_file(dir: &Path) -> Result<Grid, Error> {
    let path = dir.join(GRID_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| file_error(&path, e))?;
    serde_json::from_str(&text).map_err(|e| {
        Error::Atlas(AtlasError::Corrupt {
            path: path.display().to_string(),
            line: e.line(),
            reason: format!("not an atlas grid: {e}"),
        })
    })
}

/// Parses a points file: one record per line, each of grid `hash`. With `repair`, a
/// last line that is incomplete (no newline: the run was killed while writing it) is
/// cut off the file and its point counted as not done; without, it is an error. Any
/// other bad line is an error naming it.
pub fn read_points(path: &Path, hash: &str, repair: bool) -> Result<Vec<PointRecord>, Error> {
    let bytes = std::fs::read(path).map_err(|e| file_error(path, e))?;
    let complete = match bytes.iter().rposition(|b| *b == b'\n') {
        Some(i) => i + 1,
        None => 0,
    };
    if complete < bytes.len() {
        if !repair {
            return Err(Error::Atlas(AtlasError::Corrupt {
                path: path.display().to_string(),
                line: bytes[..complete].iter().filter(|b| **b == b'\n').count() + 1,
                reason: "the last line is incomplete (is its shard still running, or was it killed? rerun it with --resume)".into(),
            }));
        }
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| file_error(path, e))?;
        f.set_len(complete as u64)
            .and_then(|_| f.sync_all())
            .map_err(|e| file_error(path, e))?;
    }
    let text = std::str::from_utf8(&bytes[..complete]).map_err(|e| {
        Error::Atlas(AtlasError::Corrupt {
            path: path.display().to_string(),
            line: 0,
            reason: format!("not UTF-8: {e}"),
        })
    })?;
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let corrupt = |reason: String| {
            Error::Atlas(AtlasError::Corrupt {
                path: path.display().to_string(),
                line: k + 1,
                reason,
            })
        };
        let rec: PointRecord =
            serde_json::from_str(line).map_err(|e| corrupt(format!("not a point record: {e}")))?;
        if rec.grid != hash {
            return Err(Error::Atlas(AtlasError::OtherGrid {
                path: format!("{}:{}", path.display(), k + 1),
                expected: hash.to_string(),
                found: rec.grid,
            }));
        }
        out.push(rec);
    }
    Ok(out)
}

/// Runs `shard` of `grid` into `dir` (created if missing): `DIR/grid.json` and
/// `DIR/points-K-of-N.jsonl` (see the module docs). Without `resume` an existing,
/// non-empty points file is an error ([`AtlasError::Exists`]). `progress(done, total)`
/// is called after each point (from the worker threads).
pub fn run_shard(
    grid: &Grid,
    dir: &Path,
    shard: Shard,
    resume: bool,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<RunReport, Error> {
    std::fs::create_dir_all(dir).map_err(|e| file_error(dir, e))?;
    write_grid_file(grid, dir)?;
    let hash = grid.hash();
    let path = dir.join(shard.file_name());
    let lines: Vec<Vec<usize>> = grid
        .lines()
        .into_iter()
        .enumerate()
        .filter(|(j, _)| shard.has_line(*j))
        .map(|(_, l)| l)
        .collect();
    let mine: std::collections::BTreeSet<usize> = lines.iter().flatten().copied().collect();
    let exists = std::fs::metadata(&path).is_ok_and(|m| m.len() > 0);
    let mut done: BTreeMap<usize, PointRecord> = BTreeMap::new();
    if exists {
        if !resume {
            return Err(Error::Atlas(AtlasError::Exists {
                path: path.display().to_string(),
            }));
        }
        for (k, rec) in read_points(&path, &hash, true)?.into_iter().enumerate() {
            let corrupt = |reason: String| {
                Error::Atlas(AtlasError::Corrupt {
                    path: path.display().to_string(),
                    line: k + 1,
                    reason,
                })
            };
            if !mine.contains(&rec.index) {
                return Err(corrupt(format!(
                    "point {} ({}) is not in shard {shard}",
                    rec.index,
                    grid.describe(rec.index)
                )));
            }
            let index = rec.index;
            if done.insert(index, rec).is_some() {
                return Err(corrupt(format!(
                    "point {index} ({}) appears twice",
                    grid.describe(index)
                )));
            }
        }
    }
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .map_err(|e| file_error(&path, e))?;
    if !exists {
        // An empty file (a run that wrote nothing) is started again from its start.
        file.set_len(0).map_err(|e| file_error(&path, e))?;
    }
    let file = Mutex::new(file);
    let total = mine.len();
    let counter = Mutex::new(done.len());
    let resumed = done.len();
    // Lines are independent: one task each. Inside a line the points run in order,
    // each from the previous one's record (computed now or read back).
    let per_line = crate::numerics::parallel::par_map_ordered(&lines, |line| {
        let mut previous: Option<PointRecord> = None;
        let mut computed = 0usize;
        for &index in line {
            if let Some(rec) = done.get(&index) {
                previous = Some(rec.clone());
                continue;
            }
            let rec = measure(grid, &hash, index, previous.as_ref());
            let text = serde_json::to_string(&rec).map_err(|e| file_error(&path, e))? + "\n";
            {
                let mut f = file.lock().unwrap_or_else(|p| p.into_inner());
                // One write per record, then to the disk: a kill leaves at most one
                // incomplete last line, which `resume` cuts off.
                f.write_all(text.as_bytes())
                    .and_then(|_| f.flush())
                    .and_then(|_| f.sync_data())
                    .map_err(|e| file_error(&path, e))?;
            }
            computed += 1;
            let n = {
                let mut c = counter.lock().unwrap_or_else(|p| p.into_inner());
                *c += 1;
                *c
            };
            progress(n, total);
            previous = Some(rec);
        }
        Ok::<usize, Error>(computed)
    })?;
    Ok(RunReport {
        points_file: path,
        shard_points: total,
        computed: per_line.iter().sum(),
        resumed,
    })
}
