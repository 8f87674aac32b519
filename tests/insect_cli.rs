//! `flapping_flight insect FILE.toml`: the blowfly file reproduces `verify`'s hover
//! figures to 3 digits (read from the goldens `verify` is held to, so the two cannot
//! drift apart), the RoboBee-class robot runs end to end with a verdict, bad files are
//! status 2 naming what is wrong, and `--wrench-data` fits the map from samples.

use flapping_flight::evidence::round_sig;
use flapping_flight::insect::data::WrenchData;
use flapping_flight::insect::{InsectFile, InsectReport, Options, run};
use flapping_flight::mfi::Morphology;
use flapping_flight::mfi::map::{SEED, fit_map, normalized, unit_box_samples};
use flapping_flight::mfi::scenario::MAP_SAMPLES;
use flapping_flight::mfi::wrench::mean_wrench;
use std::path::{Path, PathBuf};

fn bin() -> assert_cmd::Command {
    assert_cmd::Command::new(env!("CARGO_BIN_EXE_flapping_flight"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ff-insect-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/insects")
        .join(name)
}

/// The figure `name` of record `id` in a golden snapshot, as printed there.
fn golden(file: &str, id: &str, name: &str) -> String {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("golden")
            .join(file),
    )
    .unwrap();
    let start = text
        .find(&format!("- id: {id}\n"))
        .unwrap_or_else(|| panic!("{id} not in {file}"));
    let rest = &text[start + 1..];
    let rec = &rest[..rest.find("\n- id: ").unwrap_or(rest.len())];
    for line in rec.lines() {
        let l = line.trim_start();
        for key in [format!("{name}: "), format!("\"{name}\": ")] {
            if let Some(v) = l.strip_prefix(&key) {
                return v.trim_matches('"').to_string();
            }
        }
    }
    panic!("figure `{name}` not in {id}");
}

fn report_of(json: &Path) -> InsectReport {
    serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap()
}

#[test]
fn the_blowfly_file_reproduces_verify_hover_figures_to_3_digits() {
    let d = scratch("blowfly");
    let out = d.join("out.json");
    bin()
        .arg("insect")
        .arg(example("blowfly.toml"))
        .arg("--json")
        .arg(&out)
        .assert()
        .code(0);
    let r = report_of(&out);
    let s3 = |x: f64| round_sig(x, 3, 0.0);
    let b = r.breaking.as_ref().expect("the breaking-ratio search ran");
    let fl = "flight_control.snap";
    let checks: Vec<(String, f64, &str, &str)> = vec![
        (
            golden(fl, "eq-5.21/controllability", "rank of [B, AB, …, A¹¹B]"),
            r.control.controllability_rank as f64,
            "controllability rank",
            "1",
        ),
        (
            golden(
                fl,
                "eq-5.23/hover-design",
                "closed-loop bandwidth max|λ|, rad/s",
            ),
            r.control.bandwidth,
            "bandwidth",
            "3",
        ),
        (
            golden(fl, "eq-5.23/hover-design", "slowest closed-loop rate, 1/s"),
            r.control.slowest_rate,
            "slowest rate",
            "3",
        ),
        (
            golden(fl, "eq-5.23/hover-design", "wingbeat 2πf / bandwidth"),
            r.control.wingbeat_over_bandwidth,
            "wingbeat/bandwidth",
            "3",
        ),
        (
            golden(fl, "eq-5.23/hover-design", "max |K_h| entry"),
            r.control.max_gain,
            "max |K_h|",
            "3",
        ),
        (
            golden(fl, "fig-5.5/hover-orbit", "max Floquet multiplier modulus"),
            r.orbit.max_mu.unwrap(),
            "max |μ|",
            "3",
        ),
        (
            golden(
                fl,
                "fig-5.5/hover-orbit",
                "decay rate from the multipliers, 1/s",
            ),
            r.orbit.decay_rate.unwrap(),
            "decay rate",
            "3",
        ),
        (
            golden(
                fl,
                "fig-5.5/hover-orbit",
                "pitch ripple (peak-to-peak), deg",
            ),
            r.orbit.pitch_ripple_deg.unwrap(),
            "pitch ripple",
            "3",
        ),
        (
            golden(
                fl,
                "fig-5.5/hover-orbit",
                "pitch ripple, the upper end (between samples), deg",
            ),
            r.orbit.pitch_ripple_upper_deg.unwrap(),
            "pitch ripple upper end",
            "3",
        ),
        (
            golden(fl, "fig-5.5/hover-orbit", "mean position offset |p̄|, m"),
            r.orbit.mean_offset.unwrap(),
            "mean offset",
            "3",
        ),
        (
            golden(fl, "fig-5.5/hover-orbit", "mean pitch offset, deg"),
            r.orbit.mean_pitch_deg.unwrap(),
            "mean pitch",
            "3",
        ),
        (
            golden(
                fl,
                "sec-4.5/breaking-ratio",
                "lowest wingbeat with a stable orbit (Floquet), Hz",
            ),
            b.lowest_stable_hz,
            "lowest stable wingbeat",
            "3",
        ),
        (
            golden(
                fl,
                "sec-4.5/breaking-ratio",
                "highest wingbeat with an unstable or no orbit, Hz",
            ),
            b.highest_unstable_hz.unwrap(),
            "highest unstable wingbeat",
            "3",
        ),
        (
            golden(
                fl,
                "sec-4.5/breaking-ratio",
                "wingbeat/bandwidth, last stable orbit (Floquet)",
            ),
            b.ratio,
            "breaking ratio",
            "3",
        ),
        (
            golden(fl, "sec-4.5/breaking-ratio", "max |μ| there"),
            b.max_mu,
            "max |μ| at the break",
            "3",
        ),
        (
            golden(
                fl,
                "sec-4.5/breaking-ratio",
                "peak unclipped ‖v‖∞ on that orbit",
            ),
            b.peak_unclipped_v,
            "peak ‖v‖∞ at the break",
            "3",
        ),
    ];
    let mut checks = checks;
    let names = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];
    for (i, n) in names.iter().enumerate() {
        checks.push((
            golden("mfi_model.snap", "eq-5.16/fit", &format!("R² {n}")),
            r.map.r_squared[i],
            "R²",
            "3",
        ));
        checks.push((
            golden(
                "mfi_model.snap",
                "eq-5.18/five-dof",
                &format!("singular value {} of W (f₀, τ₀ units)", i + 1),
            ),
            r.map.singular_values[i],
            "singular value",
            "3",
        ));
    }
    let mut bad = Vec::new();
    for (want, got, what, _) in &checks {
        let got_s = if what == &"controllability rank" {
            format!("{got:.1}")
        } else {
            s3(*got)
        };
        if &got_s != want {
            bad.push(format!("{what}: insect {got_s}, verify {want}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    assert!(r.hovers && r.orbit.stable == Some(true));
    assert_eq!(r.map.rank, 5);
    assert!(r.sensitivity.as_ref().is_some_and(|s| s.signs_kept));
    // The same run through the library gives the same report (the JSON round-trips).
    let f = InsectFile::from_toml_file(&example("blowfly.toml")).unwrap();
    let lib = run(
        &f,
        None,
        Options {
            skip_breaking: true,
        },
    )
    .unwrap();
    assert_eq!(lib.orbit, r.orbit);
    assert_eq!(lib.map, r.map);
    assert!(f.defaulted.is_empty(), "{:?}", f.defaulted);
}

#[test]
fn the_robot_runs_end_to_end_with_a_verdict() {
    let d = scratch("robot");
    let out = d.join("robot.json");
    let a = bin()
        .arg("insect")
        .arg(example("robobee.toml"))
        .arg("--json")
        .arg(&out)
        .assert();
    let code = a.get_output().status.code();
    let r = report_of(&out);
    // Status 0 exactly when it hovers; 1 (does not) or 3 (undecided) otherwise.
    assert_eq!(code == Some(0), r.hovers, "{}", r.verdict);
    assert!(matches!(code, Some(0 | 1 | 3)), "{code:?}");
    assert!(
        r.verdict
            .starts_with(if r.hovers { "hovers" } else { "do" })
            || !r.hovers
    );
    assert_eq!(r.morphology.mass, 8e-5);
    assert_eq!(r.morphology.wingbeat_frequency, 120.0);
    assert!((r.balance.lift_over_weight - 1.0).abs() < 1e-9);
    assert!(r.breaking.is_some() || r.breaking_message.is_some());
    let text = String::from_utf8_lossy(&a.get_output().stdout).to_string();
    assert!(text.contains("verdict: "), "{text}");
}

/// Another aerodynamic model from the file: the blowfly with Wang et al. 2004's
/// coefficients hovers, and its report matches `sec-5.5/other-aerodynamic-models`.
#[test]
fn an_insect_file_can_choose_another_aerodynamic_model() {
    let d = scratch("wang");
    let text = std::fs::read_to_string(example("blowfly.toml"))
        .unwrap()
        .replace("coefficients = \"thesis\"", "coefficients = \"wang2004\"");
    assert!(text.contains("wang2004"));
    let p = d.join("wang.toml");
    std::fs::write(&p, text).unwrap();
    let out = d.join("wang.json");
    let a = bin()
        .arg("insect")
        .arg(&p)
        .arg("--no-breaking")
        .arg("--json")
        .arg(&out)
        .assert()
        .code(0);
    let stdout = String::from_utf8_lossy(&a.get_output().stdout).to_string();
    assert!(
        stdout.contains("force coefficients: Wang et al. 2004"),
        "{stdout}"
    );
    let r = report_of(&out);
    assert!(r.hovers, "{}", r.verdict);
    let id = "sec-5.5/other-aerodynamic-models";
    assert_eq!(
        round_sig(r.balance.wing_area * 1e6, 3, 0.0),
        golden(
            "mfi_model.snap",
            id,
            "wing area A_w, mm² (Wang et al. 2004)"
        )
    );
}

#[test]
fn bad_insect_files_are_status_2_and_name_what_is_wrong() {
    let d = scratch("bad");
    let cases = [
        ("mass = -1.0\n", "mass"),
        ("colour = \"blue\"\n", "unknown field `colour`"),
        (
            "balance_wing_area = \"yes\"\n",
            "balance_wing_area must be true or false",
        ),
        ("name = 3\n", "name must be a string"),
        (
            "balance_wing_area = true\n[control]\nposition = 0.0\n",
            "[control] position",
        ),
        (
            "balance_wing_area = true\n[control]\ninput = 2.0\n",
            "[control] input",
        ),
        (
            "balance_wing_area = true\n[control]\nspeed = 1.0\n",
            "unknown field `speed`",
        ),
        (
            "balance_wing_area = true\ncontrol = 3\n",
            "control must be a table",
        ),
        ("wing_area = 3.0e-5\n", "does not carry the weight"),
        // A combination: every field valid, no wing carries 1 kg on a 1 mm wing at
        // 150 Hz with a sane chord.
        (
            "balance_wing_area = true\nmass = 1.0\nwing_length = 1e-3\n",
            "does not carry the weight",
        ),
        ("this is not toml", "configuration"),
        ("coefficients = \"xfoil\"\n", "unknown variant `xfoil`"),
        ("coefficients = 2\n", "configuration"),
    ];
    for (k, (text, needle)) in cases.iter().enumerate() {
        let p = d.join(format!("bad-{k}.toml"));
        std::fs::write(&p, text).unwrap();
        let a = bin().arg("insect").arg(&p).assert().code(2);
        let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
        assert!(err.contains(needle), "case {k} ({text:?}): {err}");
    }
    bin()
        .arg("insect")
        .arg(d.join("missing.toml"))
        .assert()
        .code(2);
    // An unwritable --json is refused before the run.
    bin()
        .arg("insect")
        .arg(example("blowfly.toml"))
        .arg("--json")
        .arg(d.join("no-such-dir/out.json"))
        .assert()
        .code(2);
}

/// The model's mean wrench on `n` samples of seed `seed`, as a data file.
fn model_csv(m: &Morphology, n: usize, seed: u64) -> String {
    let v = unit_box_samples(n, seed).unwrap();
    let w: Vec<_> = v
        .iter()
        .map(|v| mean_wrench(m, v).unwrap().wrench)
        .collect();
    WrenchData::to_csv(&v, &w)
}

#[test]
fn a_csv_generated_from_the_model_gives_the_model_map() {
    let m = Morphology::blowfly().unwrap();
    let model = fit_map(&m, MAP_SAMPLES, SEED).unwrap();
    // The same samples: the same fit, to round-off (the CSV round-trips every f64).
    let same = WrenchData::from_csv_str(&model_csv(&m, MAP_SAMPLES, SEED), "same.csv").unwrap();
    let fit = same.fit().unwrap();
    let d_same = (normalized(&m, &fit.w) - normalized(&m, &model.w)).amax();
    assert!(d_same < 1e-12, "{d_same}");
    // Other samples: the same map to the sampling error, measured as the spread between
    // two model fits on two other sample sets.
    let other = WrenchData::from_csv_str(&model_csv(&m, MAP_SAMPLES, SEED + 10), "other.csv")
        .unwrap()
        .fit()
        .unwrap();
    let d_other = (normalized(&m, &other.w) - normalized(&m, &model.w)).amax();
    let a = fit_map(&m, MAP_SAMPLES, SEED + 11).unwrap();
    let b = fit_map(&m, MAP_SAMPLES, SEED + 12).unwrap();
    let spread = (normalized(&m, &a.w) - normalized(&m, &b.w)).amax();
    assert!(
        d_other <= 3.0 * spread,
        "{d_other} vs sampling spread {spread}"
    );
    // And through the command line: the map of the report is the data's.
    let d = scratch("csv");
    let csv = d.join("model.csv");
    std::fs::write(&csv, model_csv(&m, MAP_SAMPLES, SEED)).unwrap();
    let out = d.join("out.json");
    bin()
        .arg("insect")
        .arg(example("blowfly.toml"))
        .arg("--wrench-data")
        .arg(&csv)
        .arg("--no-breaking")
        .arg("--json")
        .arg(&out)
        .arg("--figures")
        .arg(d.join("figures"))
        .assert()
        .code(0);
    let r = report_of(&out);
    // --figures: Figure 5.3's scatter (200 samples × 6 components) and the orbit of
    // Figure 5.5, whose pitch range is the report's ripple.
    let map = std::fs::read_to_string(d.join("figures/fig_5_3_map.csv")).unwrap();
    assert_eq!(map.lines().count(), 1 + MAP_SAMPLES * 6);
    assert!(map.starts_with("sample,component,predicted,exact\n"));
    let orbit = std::fs::read_to_string(d.join("figures/fig_5_5_orbit.csv")).unwrap();
    let pitch: Vec<f64> = orbit
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(5).unwrap().parse().unwrap())
        .collect();
    assert!(pitch.len() > 10);
    let range = pitch.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - pitch.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(
        round_sig(range, 3, 0.0),
        round_sig(r.orbit.pitch_ripple_deg.unwrap(), 3, 0.0)
    );
    let f = InsectFile::from_toml_file(&example("blowfly.toml")).unwrap();
    let lib = run(
        &f,
        None,
        Options {
            skip_breaking: true,
        },
    )
    .unwrap();
    for i in 0..6 {
        for j in 0..6 {
            assert!((r.map.w[i][j] - lib.map.w[i][j]).abs() < 1e-12);
        }
    }
    assert!((r.orbit.max_mu.unwrap() - lib.orbit.max_mu.unwrap()).abs() < 1e-9);
    assert!(r.sensitivity.is_none());
}

#[test]
fn malformed_csvs_are_errors_naming_the_line() {
    let header = "gamma_r [1], gamma_l [1], beta_r [1], beta_l [1], rho_r [1], rho_l [1], f_x [N], f_y [N], f_z [N], tau_x [N m], tau_y [N m], tau_z [N m]";
    let row = "0.1, 0.2, 0.3, -0.4, 0.5, -0.6, 1e-5, 0, 1e-3, 1e-8, 2e-8, 3e-8";
    let rows = |n: usize| vec![row; n].join("\n");
    let cases = [
        (
            format!("{}\n{}", header.replace(", tau_z [N m]", ""), rows(8)),
            1,
            "11 columns",
        ),
        (
            format!("{}\n{}", header.replace("f_z [N]", "f_z"), rows(8)),
            1,
            "has no unit",
        ),
        (
            format!("{}\n{}", header.replace("f_z [N]", "f_z [kg]"), rows(8)),
            1,
            "unknown unit",
        ),
        (
            format!("{}\n{}", header.replace("beta_r", "alpha"), rows(8)),
            1,
            "expected `beta_r`",
        ),
        (
            format!("{header}\n{}\n{}", rows(3), "0.1, 0.2, 0.3"),
            5,
            "3 columns, expected 12",
        ),
        (
            format!("{header}\n{}\n{}", rows(3), row.replace("1e-3", "NaN")),
            5,
            "not finite",
        ),
        (
            format!("{header}\n{}\n{}", rows(3), row.replace("1e-3", "inf")),
            5,
            "not finite",
        ),
        (
            format!("{header}\n{}\n{}", rows(3), row.replace("1e-3", "abc")),
            5,
            "not a number",
        ),
        (
            format!("{header}\n{}\n{}", rows(3), row.replace("0.5", "1.5")),
            5,
            "unit box",
        ),
        (
            format!("{header}\n{}", rows(6)),
            7,
            "fewer than the 7 parameters",
        ),
        ("# only a comment\n\n".to_string(), 1, "no header"),
    ];
    for (k, (text, line, needle)) in cases.iter().enumerate() {
        let e = WrenchData::from_csv_str(text, "bad.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!("`bad.csv` line {line}:")) && e.contains(needle),
            "case {k}: {e}"
        );
    }
    // Comments, blank lines, Greek names and scaled units are read.
    let greek = header
        .replace("gamma_r", "γ_r")
        .replace("tau_x [N m]", "τ_x [µN·m]")
        .replace("f_z [N]", "f_z [mN]");
    let text = format!("# measured\n{greek}\n\n{}\n", rows(7));
    let d = WrenchData::from_csv_str(&text, "ok.csv").unwrap();
    assert_eq!(d.len(), 7);
    assert_eq!(d.w[0][2], 1e-3 * 1e-3);
    assert_eq!(d.w[0][3], 1e-8 * 1e-6);
    // Identical rows: the design is rank-deficient, an error, not a map.
    assert!(d.fit().is_err());
    // Through the command line: status 2, the line named.
    let dir = scratch("badcsv");
    let p = dir.join("bad.csv");
    std::fs::write(&p, &cases[5].0).unwrap();
    let a = bin()
        .arg("insect")
        .arg(example("blowfly.toml"))
        .arg("--wrench-data")
        .arg(&p)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    assert!(
        err.contains("line 5") && err.contains("not finite"),
        "{err}"
    );
}
