//! The `verify` command as a user runs it: table, JSON, exit code.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flapping_flight"))
}

#[test]
fn verify_writes_json_with_stable_fields_and_exits_zero() {
    let dir = std::env::temp_dir().join(format!("ff-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("out.json");
    let out = bin()
        .args(["verify", "--quiet", "--only", "Example 4.1", "--json"])
        .arg(&path)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("PASS  ex-4.1/solution") && table.contains("4 passed, 0 failed"),
        "{table}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let list = v.as_array().expect("a JSON list");
    assert_eq!(list.len(), 4);
    for e in list {
        assert!(e["id"].is_string() && e["claim"].is_string());
        assert_eq!(e["verdict"], "pass");
        assert!(e["figures"].as_object().is_some_and(|m| !m.is_empty()));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn verify_reports_an_unwritable_json_path() {
    let out = bin()
        .args([
            "verify",
            "--quiet",
            "--only",
            "Example 4.1",
            "--json",
            "/nonexistent-dir/x.json",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("does not exist"));
}

#[test]
fn list_names_every_group() {
    let out = bin().arg("list").output().expect("runs");
    let s = String::from_utf8_lossy(&out.stdout);
    for g in [
        "Example 4.1",
        "Lemma 4.2.1",
        "Theorem 4.3.1",
        "Brockett",
        "Theorem 4.4.1",
        "Lemma 4.4.1",
        "Table 4.1",
    ] {
        assert!(s.contains(g), "missing {g} in {s}");
    }
}

/// Runs `figure <number> --out <tmp>` and returns the file's text.
fn figure_csv(number: &str) -> String {
    let path = std::env::temp_dir().join(format!("ff-fig{number}-{}.csv", std::process::id()));
    let out = bin()
        .args(["figure", number, "--out"])
        .arg(&path)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    text
}

#[test]
fn figure_5_3_writes_the_scatter_as_csv() {
    let text = figure_csv("5.3");
    assert_eq!(text.lines().count(), 1 + 200 * 6);
    assert!(text.starts_with("sample,component,predicted,exact"));
    let bad = bin()
        .args(["figure", "9.9", "--out", "/tmp/x.csv"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn figure_5_9_writes_the_pwm_scatter_as_csv() {
    let text = figure_csv("5.9");
    assert_eq!(text.lines().count(), 1 + 200 * 6);
    assert!(text.starts_with("sample,component,predicted_fitted,predicted_printed,exact"));
}

#[test]
fn figure_list_names_every_figure_with_its_caption() {
    let out = bin().args(["figure", "list"]).output().expect("runs");
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    for n in ["3.7", "4.1", "4.2", "4.12", "5.3", "5.9"] {
        assert!(
            s.lines().any(|l| l.starts_with(&format!("{n}  "))),
            "{n} missing in {s}"
        );
    }
    assert!(s.contains("Example 4.2.1"), "captions missing: {s}");
}

#[test]
fn figure_writes_an_svg_and_its_csv_and_refuses_bad_requests() {
    let dir = std::env::temp_dir().join(format!("ff-fig-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (svg, csv) = (dir.join("f.svg"), dir.join("f.csv"));
    let out = bin()
        .args(["figure", "4.1", "--svg"])
        .arg(&svg)
        .arg("--csv")
        .arg(&csv)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    let data = std::fs::read_to_string(&csv).unwrap();
    assert!(data.starts_with("panel,series,x,y\n"));
    // Unknown number, no output named, an unwritable path: status 2, nothing written.
    for args in [
        vec!["figure", "9.9", "--svg", "-"],
        vec!["figure", "4.1"],
        vec!["figure", "4.1", "--svg", "/nonexistent-dir/f.svg"],
        vec!["figure", "list", "--svg", "-"],
    ] {
        let out = bin().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?} wrote to stdout");
        assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn verify_only_an_id_prefix_runs_only_those_checks() {
    let out = bin()
        .args(["verify", "--quiet", "--only", "eq-5.24"])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    let ids: Vec<&str> = table
        .lines()
        .filter_map(|l| {
            l.strip_prefix("PASS  ")
                .or_else(|| l.strip_prefix("FAIL  "))
                .and_then(|rest| rest.split_whitespace().next())
        })
        .collect();
    assert_eq!(
        ids,
        [
            "eq-5.24/unstable-but-controllable",
            "eq-5.24/cruise-trim",
            "eq-5.24/linearization"
        ],
        "{table}"
    );
    assert!(table.contains("3 passed, 0 failed"), "{table}");
}

#[test]
fn verify_only_one_record_of_a_shared_check_prints_that_record() {
    let out = bin()
        .args(["verify", "--quiet", "--only", "lemma-4.2.1/iii/ex-4.1"])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("PASS  lemma-4.2.1/iii/ex-4.1"), "{table}");
    assert!(table.contains("1 passed, 0 failed"), "{table}");
}

#[test]
fn verify_only_nothing_matching_is_an_error_listing_what_exists() {
    for pattern in ["nomatch", "thm-4.3", "example 4.1"] {
        let out = bin()
            .args(["verify", "--quiet", "--only", pattern])
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(2), "`{pattern}` should be refused");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("no group or record id matches") && err.contains("Example 4.1"),
            "{err}"
        );
        assert!(out.stdout.is_empty(), "nothing runs for `{pattern}`");
    }
}

#[test]
fn a_closed_pipe_ends_quietly_without_a_panic() {
    use std::process::Stdio;
    for args in [
        vec!["list"],
        vec!["verify", "--quiet", "--only", "Example 4.1"],
    ] {
        let mut child = bin()
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("runs");
        // Close the read end at once: every write sees a broken pipe (like `| head -0`).
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("waits");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
    }
}

#[test]
fn a_bad_output_path_is_refused_before_the_run() {
    let out = bin()
        .args([
            "verify",
            "--only",
            "Flight control",
            "--json",
            "/nonexistent-dir/x.json",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty(), "nothing ran");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("does not exist") && !err.contains("verify: ["),
        "{err}"
    );
}

#[test]
fn a_full_disk_is_an_error_and_leaves_no_partial_file() {
    if !std::path::Path::new("/dev/full").exists() {
        return;
    }
    let out = bin()
        .args([
            "verify",
            "--quiet",
            "--only",
            "Example 4.1",
            "--json",
            "/dev/full",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("No space left"));
    let out = bin()
        .args(["verify", "--quiet", "--only", "Example 4.1"])
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2), "a full stdout is an error");
}

#[test]
fn json_to_stdout_with_the_table_on_stderr() {
    let out = bin()
        .args(["verify", "--quiet", "--only", "Example 4.1", "--json", "-"])
        .output()
        .expect("runs");
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is the JSON");
    assert_eq!(v.as_array().map(|a| a.len()), Some(4));
    assert!(String::from_utf8_lossy(&out.stderr).contains("4 passed, 0 failed"));
}

#[test]
fn a_piped_run_shows_life_on_stderr() {
    let out = bin()
        .args(["verify", "--only", "Example 4.1"])
        .output()
        .expect("runs");
    assert!(String::from_utf8_lossy(&out.stderr).contains("verify: [1/4] Example 4.1"));
}

/// `verify --jobs N` on a selection of two groups (7 checks, over a second): the JSON
/// (to standard output) and the table (then on standard error) for `jobs`, and the
/// exit status. `RAYON_NUM_THREADS` is `rayon_env` (or unset).
fn verify_4_4_2(jobs: Option<&str>, rayon_env: Option<&str>) -> (Vec<u8>, Vec<u8>, Option<i32>) {
    let mut cmd = bin();
    cmd.args(["verify", "--quiet", "--only", "4.4.2", "--json", "-"]);
    if let Some(j) = jobs {
        cmd.args(["--jobs", j]);
    }
    match rayon_env {
        Some(v) => cmd.env("RAYON_NUM_THREADS", v),
        None => cmd.env_remove("RAYON_NUM_THREADS"),
    };
    let out = cmd.output().expect("runs");
    (out.stdout, out.stderr, out.status.code())
}

#[test]
fn verify_in_parallel_is_byte_identical_to_one_thread() {
    let serial = verify_4_4_2(Some("1"), None);
    assert!(
        String::from_utf8_lossy(&serial.1).contains("passed, 0 failed"),
        "{}",
        String::from_utf8_lossy(&serial.1)
    );
    let v: serde_json::Value = serde_json::from_slice(&serial.0).expect("stdout is the JSON");
    assert!(v.as_array().is_some_and(|a| a.len() >= 7), "{v}");
    for (jobs, env) in [(Some("2"), None), (Some("3"), Some("1")), (None, Some("2"))] {
        let par = verify_4_4_2(jobs, env);
        assert_eq!(
            par.2, serial.2,
            "--jobs {jobs:?}, RAYON_NUM_THREADS {env:?}: status"
        );
        assert!(
            par.0 == serial.0,
            "--jobs {jobs:?}, RAYON_NUM_THREADS {env:?}: the JSON differs"
        );
        assert!(
            par.1 == serial.1,
            "--jobs {jobs:?}, RAYON_NUM_THREADS {env:?}: the table differs"
        );
    }
}

#[test]
fn verify_refuses_a_bad_thread_count() {
    for bad in ["0", "-1", "1025", "many", ""] {
        let out = bin()
            .args(["verify", "--quiet", "--only", "Example 4.1", "--jobs", bad])
            .output()
            .expect("runs");
        assert_eq!(
            out.status.code(),
            Some(2),
            "--jobs {bad:?} should be refused"
        );
        assert!(out.stdout.is_empty(), "nothing runs for --jobs {bad:?}");
    }
}
