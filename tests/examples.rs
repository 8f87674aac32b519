//! The user-facing examples of issue #13 run and end with the verdict their doc comments
//! argue independently. `cargo test` builds the examples next to the test binaries
//! (`target/<profile>/examples/`); each is run as a process and its output checked.

use assert_cmd::Command;
use std::path::PathBuf;

fn example(name: &str) -> Command {
    // target/<profile>/deps/examples-<hash> → target/<profile>/examples/<name>
    let exe = std::env::current_exe().expect("the test binary's path");
    let dir: PathBuf = exe
        .parent()
        .and_then(|d| d.parent())
        .expect("target/<profile>")
        .join("examples");
    let path = dir.join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(
        path.exists(),
        "{} is not built: `cargo test` builds examples (or run `cargo build --release --examples`)",
        path.display()
    );
    Command::new(path)
}

fn stdout_of(name: &str) -> String {
    let out = example(name).assert().success().get_output().stdout.clone();
    String::from_utf8(out).expect("UTF-8 output")
}

#[test]
fn forced_oscillator_passes_with_the_closed_form_orbit() {
    let s = stdout_of("forced_oscillator");
    assert!(s.contains("3 passed, 0 failed"), "{s}");
    assert!(s.contains("verdict: PASS"), "{s}");
    assert_eq!(
        s.matches("closed form").count(),
        7 + 1,
        "one line per T: {s}"
    );
}

#[test]
fn limit_cycle_passes_at_the_published_period() {
    let s = stdout_of("limit_cycle");
    assert!(s.contains("1 passed, 0 failed"), "{s}");
    assert!(s.contains("period 6.663286859"), "{s}");
    assert!(s.contains("verdict: PASS"), "{s}");
}

#[test]
fn controlled_system_is_right_on_both_sides_of_kapitzas_condition() {
    let s = stdout_of("controlled_system");
    assert!(s.contains("3 passed, 0 failed"), "{s}");
    assert!(s.contains("verdict above the threshold: PASS"), "{s}");
    assert!(s.contains("run_study refuses the study"), "{s}");
    // The guesses reach x* to the shooting's resolution: near, not "away".
    assert!(!s.contains("called away"), "{s}");
    assert!(
        s.contains("verdict below the threshold: REFUSED and unstable"),
        "{s}"
    );
}
