//! `flapping_flight verify`: run every check, print what was measured against
//! what the theorem bounds, exit non-zero if any check fails.

use clap::{Parser, Subcommand};
use flapping_flight::evidence::Evidence;
use flapping_flight::report;
use flapping_flight::theorems;
use indicatif::{ProgressBar, ProgressStyle};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    version,
    about = "Numerical verification of Schenato's flapping-flight thesis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run every check and print the table of evidence. Exit status: 0 when every
    /// record passes, 1 when one fails, 3 when none fails but one is inconclusive,
    /// 2 for bad usage or an unwritable output file.
    Verify {
        /// Also write the records as a JSON list to FILE.
        #[arg(long, value_name = "FILE")]
        json: Option<std::path::PathBuf>,
        /// Run only the groups whose name contains this text (e.g. "4.3"), or else the
        /// checks producing this record id or id prefix (e.g. "eq-5.24",
        /// "lemma-4.2.1/iii/ex-4.1"). Matching nothing is an error that lists what exists.
        #[arg(long)]
        only: Option<String>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// List the check groups.
    List,
    /// Write the data behind a thesis figure as CSV (e.g. `figure 5.3 --out fig53.csv`).
    Figure {
        /// Figure number: 5.3 (predicted vs exact mean wrench, 200 samples) or 5.9 (the
        /// PWM wing's map (5.52), fitted and printed, vs exact).
        number: String,
        #[arg(long, value_name = "FILE")]
        out: std::path::PathBuf,
    },
}

/// Exit status of `verify` when nothing fails but something is inconclusive
/// (0: all pass; 1: something fails; 2: bad usage or an unwritable file).
const INCONCLUSIVE: u8 = 3;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::List => {
            for g in theorems::all() {
                println!("{}", g.name);
            }
            ExitCode::SUCCESS
        }
        Command::Figure { number, out } => match figure(&number) {
            Ok(csv) => match std::fs::write(&out, csv) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: cannot write `{}`: {e}", out.display());
                    ExitCode::from(2)
                }
            },
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        },
        Command::Verify { json, only, quiet } => {
            let selection = match &only {
                Some(pattern) => match theorems::select(pattern) {
                    Ok(sel) => sel,
                    Err(msg) => {
                        eprintln!("error: {msg}");
                        return ExitCode::from(2);
                    }
                },
                None => theorems::Selection {
                    checks: theorems::all()
                        .into_iter()
                        .flat_map(|g| g.checks.iter().map(move |c| (g, *c)))
                        .collect(),
                    id_filter: None,
                },
            };
            let bar = if quiet {
                ProgressBar::hidden()
            } else {
                ProgressBar::new(selection.checks.len() as u64)
            };
            bar.set_style(
                ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            let mut records: Vec<Evidence> = Vec::new();
            let mut errors = Vec::new();
            for (g, c) in &selection.checks {
                bar.set_message(g.name);
                match c.run() {
                    Ok(r) => records.extend(r.into_iter().filter(|e| {
                        selection
                            .id_filter
                            .as_ref()
                            .is_none_or(|p| theorems::id_matches(&e.id, p))
                    })),
                    Err(e) => errors.push(format!("{} ({}): {e}", g.name, c.ids.join(", "))),
                }
                bar.inc(1);
            }
            bar.finish_and_clear();
            print!("{}", report::table(&records));
            for e in &errors {
                eprintln!("error: {e}");
            }
            if let Some(path) = json
                && let Err(e) = std::fs::write(&path, report::json(&records))
            {
                eprintln!("error: cannot write `{}`: {e}", path.display());
                return ExitCode::from(2);
            }
            use flapping_flight::evidence::Verdict;
            let worst = records.iter().map(|e| e.verdict()).max();
            if !errors.is_empty() || worst == Some(Verdict::Fail) {
                ExitCode::FAILURE
            } else if worst == Some(Verdict::Inconclusive) {
                ExitCode::from(INCONCLUSIVE)
            } else {
                ExitCode::SUCCESS
            }
        }
    }
}

/// Component names of a wrench in units of `f₀` and `τ₀`, the rows of the figure CSVs.
const COMPONENTS: [&str; 6] = [
    "f_x/f0",
    "f_y/f0",
    "f_z/f0",
    "tau_x/tau0",
    "tau_y/tau0",
    "tau_z/tau0",
];

/// A scatter CSV: `header`, then one row per sample and component with the columns
/// `columns(sample)` gives (already in units of `f₀`, `τ₀`).
fn scatter_csv(header: &str, n: usize, columns: impl Fn(usize) -> Vec<[f64; 6]>) -> String {
    let mut s = format!("{header}\n");
    for k in 0..n {
        let cols = columns(k);
        for (i, name) in COMPONENTS.iter().enumerate() {
            s.push_str(&format!("{k},{name}"));
            for c in &cols {
                s.push_str(&format!(",{:.6e}", c[i]));
            }
            s.push('\n');
        }
    }
    s
}

/// CSV data of a thesis figure.
fn figure(number: &str) -> Result<String, String> {
    use flapping_flight::mfi::{Morphology, map, scenario};
    match number {
        "5.3" => {
            let m = Morphology::blowfly().map_err(|e| e.to_string())?;
            let fit = scenario::fitted_map(&m).map_err(|e| e.to_string())?;
            let unit = |w: &nalgebra::SVector<f64, 6>| {
                std::array::from_fn(|i| w[i] / if i < 3 { m.f0() } else { m.tau0() })
            };
            Ok(scatter_csv(
                "sample,component,predicted,exact",
                fit.samples.len(),
                |k| {
                    let (_, exact, pred) = &fit.samples[k];
                    vec![unit(pred), unit(exact)]
                },
            ))
        }
        "5.9" => {
            use flapping_flight::mfi::pwm::{PwmInsect, fit_pwm_map, printed_map};
            let ins = PwmInsect::blowfly().map_err(|e| e.to_string())?;
            let fit = fit_pwm_map(&ins, 200, map::SEED).map_err(|e| e.to_string())?;
            let printed = printed_map();
            let arr = |w: nalgebra::SVector<f64, 6>| std::array::from_fn(|i| w[i]);
            Ok(scatter_csv(
                "sample,component,predicted_fitted,predicted_printed,exact",
                fit.samples.len(),
                |k| {
                    let (dv, exact, pred) = &fit.samples[k];
                    // (5.52) as printed: w₀ = (0, 0, 1, 0, 0, 0) in units, plus W(v − v₀).
                    let q = printed * dv
                        + nalgebra::SVector::<f64, 6>::from([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
                    vec![arr(ins.normalize(pred)), arr(q), arr(ins.normalize(exact))]
                },
            ))
        }
        other => Err(format!(
            "no data for figure `{other}` (available: 5.3, 5.9)"
        )),
    }
}
