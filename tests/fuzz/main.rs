//! The crate's own fuzz suite (issue #10): hostile values — NaN, ±∞, 0, −0, subnormals,
//! ±1e±300, negatives, ordinary values, empty and huge collections (huge as `usize`
//! counts, never allocated by the suite), inconsistent combinations — into every public
//! entry point of the library and into the command line.
//!
//! **The rule.** Every case runs on its own thread under `catch_unwind` and a wall-clock
//! limit ([`CASE_TIME_LIMIT`]); a timeout is reported as a hang with the input. A case
//! passes when the call gave a typed `Err` (whose message is readable: no 40-digit
//! number), or an `Ok` whose every output number is finite and meets its physical
//! postcondition where one exists (a balanced wing carries the weight, a trim balances,
//! an orbit is periodic to its tolerance, a fitted map reproduces its samples, an LQR
//! closed loop is Hurwitz, an exact solution is matched). A *plain-valued* function (no
//! `Result`) is held to: no panic and no hang for any argument, and a finite output that
//! meets its postcondition for arguments in its domain (finite, of representable size,
//! satisfying what its type and docs require); a NaN or ∞ argument may propagate to a
//! NaN result (IEEE behaviour), counted as `survived`. Failures are shrunk with proptest's
//! value trees and shown with the minimal input. Seeds are fixed, case counts are
//! fixed and asserted per module, nothing is persisted. Inputs in the region of a
//! recorded finding are counted as `known` and not run: each has an `#[ignore]`d
//! reproducer test named `finding_N_…` (see `docs/fuzz_findings.md`), to be un-ignored
//! with the fix.
//!
//! Run: `cargo test --release --test fuzz -- --nocapture` (per-module tables and the
//! total); one module: `cargo test --release --test fuzz numerics`.
//!
//! # Coverage: every `pub fn` of `src/` (`grep -rn "pub fn" src`), by module
//!
//! **`numerics`** ([`numerics`]): `error::{num, positive, finite, positive_arg}`;
//! `numerics::validate_phases`; `convergence::{Sweep::new, geometric, dyadic, values,
//! span, fit_power_law, PowerLawFit::order_half_width, student_t_975}`;
//! `integrate::{IntegratorOptions::{new, scaled, validate} (with hostile `max_steps`,
//! `max_switches`), Schedule::none, periodic, of,
//! period, phases, next_after, flow, sample, grid, flow_with_sensitivity}`;
//! `quadrature::{GaussLegendre::new, cached, PeriodicRule::new, len, is_empty, mean,
//! periodic_mean}`; `periodic_orbit::{ShootingOptions::validate, tighter,
//! find_periodic_orbit, PeriodicOrbit::{spectral_radius, amplitude_about,
//! amplitude_bounds, amplitude, ripple, mean, fixed_point_error, ripple_bounds,
//! distance_from_one, decay_rate}, SpectralRadius::{worst, stable},
//! spectral_radius_with_error}`; `roots::{real_cubic_roots, newton_bracketed}`;
//! `differences::{central_jacobian, central_jacobian_rel, central_jacobian_balanced,
//! central_jacobian_of, central_derivative}`; `newton::{equilibrium, fixed_point,
//! map_spectral_radius}`; `branch_bound::minimize_lipschitz`; `compare::{sample_times,
//! sup_distance, SupBound::half_width, interval_upper, sup_bound, sup_along}`; the
//! default `VectorField::jacobian`; `filippov::{FilippovOptions::new, sample_switched}`
//! with hostile `SwitchedField`s (sliding, crossing, repelling, wavy, NaN ψ or field),
//! starts, times, chunks, event limits and schedules (the sign field's closed form).
//!
//! **`linalg`** ([`linalg`]): `lqr::{lqr, lyapunov, check_stabilizable}` (hostile,
//! mismatched, scaled by decades; closed loop Hurwitz, Riccati and Lyapunov residuals,
//! plausible error contents); `linalg::{eigenvalues, eigenvalues_dyn,
//! balanced_eigenvalues, balance, singular_values, svd, pseudo_inverse, safe_norm,
//! solve}`; `lstsq::fit_affine`.
//!
//! **`averaging`** ([`averaging`]): `model::catalogue::{Ex41::{new, printed_solution,
//! limit_cycle, solution}, Ex421::{new, homogeneous}, SineStroke::{new, position},
//! SawtoothStroke::new, ex_4_3_1, ex_4_3_2, averaged_stroke_loop, Pwm::{new, phi,
//! preimages, inverse, branch}, ex_4_3_3, Ex433Tracking::{new, with_law, reference,
//! reference_rate, reference_acceleration, simulate_sampled}, Ex433Law::{eval, time_rate},
//! Ex433TrackingAveraged::solution, Ex433Switched::{new, period, breakpoints, plain}` and
//! its `SwitchedField` (through `filippov::sample_switched` too),
//! Ex441::{new, phase_lag, gain, slow_manifold}, Offset442::{new, gain, steady_state},
//! Ex442::{at_resonance, from_q, q, omega0, magnitude, input_gain, tau_c, input}}` and
//! the fields of every catalogue type (`Ex441SmallEps`, `Ex441SmallT`, `Perturbed441`,
//! `Ex433TrackingAveraged`, the closed loops), shot for their orbits;
//! `model::from_fn::{FnField::new, PeriodicFn::{new, with_breakpoints}, ParamFn::{new,
//! with_breakpoints}, ControlFn, FeedbackFn}` with hostile user closures;
//! `model::closed_loop::ClosedLoop::new`; `model::brockett::eval_joint` and every
//! `ColumnBounds::column_bounds`; `averaging::{Averaged::{new, with_nodes, inner},
//! Trajectory::{smooth, at}}`; `averaging::study::AveragingStudy::new` and
//! `theorems::generic::run_study` with user closures; `theorems::generic::{check_control_study,
//! check_study, equilibrium_evidence, BulletIds::for_system, StudyEvidence::records}`,
//! `averaging::study::EquilibriumTest::{of, abscissa, stable, eigenvalues_text}`,
//! `averaging::study::shooting_resolution` (through `run_study`, every converged guess) and
//! `model::from_fn::control_loop` with hostile linear loops;
//! `theorems::generic::{check_two_timescale_study, TwoTimescaleStudy::new,
//! TwoTimescaleEvidence::records}`, `two_timescale::{FastSlow::{new, steady_state_at,
//! full}, AveragedSlow}` with hostile ε, T, A_z and gains; `theorems::generic::{check_singular_study,
//! SingularStudy::new, SingularEvidence::records}`, `singular::Perturbed::at` with hostile
//! ε sweeps, matrices, perturbations, guesses and tolerances; `theorems::generic::{order_evidence,
//! require_order, with_sweep_figures, StudyResult::{finite_horizon, long_horizon,
//! orbit}}`; `averaging::two_timescale::{spectral_abscissa, steady_state}`;
//! `theorems::brockett::{distance_bounds, directions, search}`;
//! `theorems::ex_4_4_2::measure`.
//!
//! **`mfi`** ([`mfi`]): `morphology::{validate, period, f0, tau0, max_chord, c_rot}` on
//! raw structs; `insects::{blowfly, fruit_fly, balanced, from_toml_str,
//! from_toml_file}` (hostile TOML text and files); `kinematics::{split, basis,
//! wing_state, wing_state_at, inputs, wing_accelerations, wing_accelerations_at}`;
//! `aero::{Side::sign, c_n, c_t, lift_drag_coefficients, wing_axes, wing_force_vector,
//! wing_force_at_rest, wing_force, normal_tangential, lift_3_3, lift_3_12_printed}` (each
//! coefficient model); `coefficients::Coefficients::{normal_tangential, lift_drag}`;
//! `wrench::{stroke_plane_rotation, wrench_at, wrench_from_states, kinks, kinks_of,
//! mean_wrench, mean_wrench_with, torque_3_17}`; `body::{EulerTrig::{new, rotation,
//! body_rate, body_rate_dot, euler_rate}, rotation, euler_to_body_rate,
//! euler_to_body_rate_printed, euler_to_body_rate_dot, vee, body_rate_to_euler,
//! rigid_body_rhs, rigid_body_rhs_with, flapping_rhs, flapping_integrator,
//! flapping_shooting, AveragedBody::vertical_acceleration_printed_gravity}` and the
//! `FlappingBody` field; `map::{unit_box_samples, fit_map, fit_map_on, fit_pairs,
//! jacobian_at_zero, printed_w, normalized, singular_values, decoupling}`;
//! `control::{hover_linearization, controllability_rank, controllability_gap,
//! design_hover, HoverDesign::{bandwidth, slowest_rate}, HoverLoop::{new, error,
//! command, command_sup, unclipped_command, held_wingbeat}, cruise_linearization,
//! design_cruise}` and the `HoverLoop`/`AveragedHoverLoop` fields (hover orbit whose
//! mean force carries the weight, as `tests/hover_balance.rs`); `trim::{cruise_trim,
//! printed_cruise_blocks}`; `turn::{turn_trim, turn_residual, turn_linearization,
//! TurnTrim::{state, radius, from_cruise}, TurnLoop::{unclipped_command, settle,
//! command}}`; `actuator::{Thorax::{blowfly, torque, acceleration},
//! ActuatedHover::{torques, on_steady_state}}` and the `ActuatedHover`/`ActuatedHeld`
//! fields; `sawtooth::{one_dof_wrench, sinc, v0, SawParams::split, Sawtooth::{balanced, stroke,
//! wrench, mean_by_quadrature, mean_closed_form, mean_printed, printed_linearization},
//! SawtoothHover::{unclipped_command, command, wingbeat}}` and the `SawtoothBody` fields; `pwm::{PwmParams::split, v0,
//! PwmActuator::{blowfly, transfer, rhs, propagator}, SteadyState::at,
//! PwmInsect::{blowfly, new, period, tau0, implied_wing_area, voltage, steady_state,
//! fourier, fourier_tail_bounds, stroke_range, reversals, mean_wrench, mean_wrench_with,
//! wrench, normalize}, fit_pwm_map, jacobian_at_v0, printed_map, PwmHover::{unclipped_command,
//! command, start, wingbeat}}` and the `PwmBody` field; `scenario::{fitted_map,
//! HoverScenario::{new, blowfly, fruit_fly, blowfly_at, insect_at, with_weights, with_bandwidth, hover_loop,
//! hover_orbit, wingbeat_over_bandwidth}, PwmHoverScenario::{blowfly, hover_loop}, faster_weights,
//! perturbed_starts}`.
//!
//! **`certified`** ([`certified`]): `trig::{sin, cos}` (hostile intervals, multiples of
//! π: enclosing libm's values at sample points); `ring::{point, Dual}` and
//! `series::Series` arithmetic on hostile intervals (the value, derivatives and Taylor
//! coefficients enclosed); `field::{piece_at, eval_at, jacobian_at}`;
//! `integrate::{period_run, period_run_with, image_of_point, image_of_point_direct,
//! period_map_f64, StepPolynomial::{eval, derivative}}` on hostile fields (period and ω
//! enclosures entire, empty, negative, zero, NaN-built, huge, subnormal, overflowing or
//! inconsistent; breakpoints NaN, 0, 1, unordered, duplicated, more than 64), boxes
//! (entire, empty, huge, subnormal widths) and step counts (0, 1, `MAX_STEPS`,
//! `MAX_STEPS + 1`, `usize::MAX`), with own, mismatched and hand-built runs;
//! `orbit::{krawczyk, certify, CertifiedOrbit::sup_distance}` on scalar linear,
//! piecewise, blowing-up and cubic fields and a two-dimensional spiral (closed-form
//! fixed points, multipliers and sizes enclosed; `stable` never for `a ≥ 0`), and on the
//! catalogue's `CertifiedField`s (`Ex41`, `Ex421`, `ex_4_3_1`, `Ex432Exact::new`,
//! `Ex441`); `elementary::exp` on hostile intervals (libm's values enclosed);
//! `homogeneous::{exponent_at, prove_contraction, fold_rates, folds_as_assumed}` with
//! hostile shapes, periods, period counts, budgets, gaps and step fractions (valid runs
//! whose cost m·T is above 0.2 s, or 0.03 s for a whole proof, are counted survived
//! unrun: their cost is linear in what the caller asks and bounded by `MAX_RUN_STEPS`
//! and `MAX_BUDGET`).
//!
//! **`cli`** ([`cli`]): the binary (`verify`, `list`, `figure`, `atlas`, `atlas merge`,
//! `insect`, `report` (unwritable `--out` directories), `help`, `--version`, garbage)
//! through `assert_cmd`, with hostile `--only`,
//! `--json`, `--jobs`, `--out`, figure numbers (and `figure list`, `--csv`, `--svg`),
//! atlas grids, shard specifications and atlas directories, insect files,
//! `--wrench-data` CSVs and `--figures`, a closed standard output and a full disk; and
//! the library behind it:
//! `atlas::{Grid::{from_toml_str, len, coords, describe, lines, hash, morphology_at},
//! Shard::{parse, new, from_slurm, has_line, file_name}}`;
//! `insect::{InsectFile::from_toml_str, balance, ControlWeights::validate,
//! data::WrenchData::{from_csv_str, fit}}`;
//! `theorems::{select, id_matches, all, chapter4, chapter5, Group::ids}`,
//! `report::{table, counts, json}`, `report::figures::{sweep_figure, plot::svg}`,
//! `report::html::{record_stem, figure_page}`, `output::Output::{prepare, write}`,
//! `evidence::{round_sig, Evidence::{new, figure, detail, detail_with_floor, diagnostic,
//! enclosure, figure_with_floor, require, with, kind, demonstration, regression,
//! not_established, error, compare, at_most, below, at_least, above, within, erratum,
//! reading, verdict, kind_of_record, passed, get, bound_text, rounded},
//! Requirement::{margin, outcome}, Comparison::{holds, margin}, Verdict::label,
//! Kind::label, Relation::symbol}`.
//!
//! # Not fuzzed, and why
//! - Functions without arguments, whose output is fixed and checked by `proofs/` and
//!   the goldens: every check of `theorems::*` (`checks`, `records`, `solution`,
//!   `study_ex_4_1`, …, `Check::run`, `Group::run`, `run_checks`: they take no input but
//!   the registry; the CLI cases run the cheapest of them through `verify --only`);
//!   `Morphology::{blowfly_unbalanced, fruit_fly_unbalanced}`, `PwmActuator::blowfly`,
//!   `Thorax::blowfly`, `printed_w`, `printed_map`, `pwm::v0`, `scenario::perturbed_starts`,
//!   `theorems::brockett::directions` (used as fixtures and checked once);
//!   `Check::new` (a `const fn` building a registry entry).
//! - Pure accessors on an already-validated struct, exercised only through the entry
//!   points that check them: `Sweep::values`, `Averaged::inner`, `Schedule::{period,
//!   phases}`, `PeriodicRule::{len, is_empty}` (checked in the rule's target), `Side::sign`.
//! - `TurnLoop::settle` and `HoverLoop::held_wingbeat`/`PwmHover::wingbeat` with huge
//!   counts of wingbeats: their cost is proportional to an explicit count the caller
//!   asks for (fuzzed with small counts and hostile states and options). Likewise
//!   `PwmInsect::fourier` with more than 4096 harmonics (linear in the count, nothing
//!   allocated).
//! - `Output::write` on a file that another process removes or fills mid-write:
//!   needs a second process racing the first; covered by the `/dev/full` and
//!   read-only-directory cases instead.
//! - `theorems::registry::Run` function pointers: only the registry constructs them;
//!   `run_each` runs the registry's checks (the CLI cases run it through `verify`).
//! - `theorems::certified::*` and `theorems::thm_4_3_1::{ex_4_3_3_phi_inverse,
//!   ex_4_3_3_checks, ex_4_3_3_averaging_checks, ex_4_3_3_continuous_checks, …}`: checks
//!   without arguments (as above); their entry points (`certify`, `sample_switched`, the
//!   catalogue) are fuzzed.
//! - `certified::integrate::{period_run, image_of_point_direct}` and `orbit::{krawczyk,
//!   certify}` with 2^12 < steps ≤ `MAX_STEPS`: a period run at `MAX_STEPS` takes seconds
//!   (5.5 s for N = 1, 15 s for N = 2) and a proof up to a minute, linear in the count the
//!   caller asks for and bounded by `MAX_STEPS`; counted `survived` unrun
//!   (`period_map_f64` is run there, and `MAX_STEPS + 1` and beyond are refused at once).
//! - The enclosure of `certified::integrate::image_of_point` given the run of *another
//!   field* on the same schedule: its Jacobians are trusted by contract (`over` must be
//!   `period_run` of the same field; nothing can tell another field's Jacobians from its
//!   own). The case is run for linear fields (the borrowed Jacobians only carry
//!   round-off widths there); a run of another schedule, step count or shape is refused.
//!   `PeriodRun::end` on a run built by hand without points (its `expect`: every run
//!   holds its start).
//! - `atlas::{run_shard, merge_dirs, write_atlas, merge::{assemble, read_files,
//!   points_files, csv}, run::{read_points, write_grid_file, read_grid_file},
//!   point::measure, Summary::{of, text}}`: file-system and whole-grid work, driven
//!   through the binary by the `atlas` cases here and by `tests/atlas.rs` (killed,
//!   truncated, duplicated, missing and foreign points files).
//! - `fit_map`/`unit_box_samples` with 2^16 to 2^24 samples, and `flow` over 1e5 to 2e6
//!   periods (inside `max_switches`) or with `max_switches` lifted to `u64::MAX`: the cost
//!   is the work the caller asked for (seconds), not a hang; counted `survived` unrun.
//!   Likewise `filippov::sample_switched` between 1e5 chunks and `filippov::MAX_CHUNKS`.
//!   Larger sizes are run (a typed error is due) or are findings (allocations).
//!
//! # Development aids (environment variables)
//! `FUZZ_ONLY=<target>` runs one target (the module's count assertion then fails);
//! `FUZZ_RUN_KNOWN=1` runs the inputs of known findings too (some abort: run the binary
//! under `prlimit --as=…`); `FUZZ_VERBOSE=1` prints every failure as it happens.

// `!(x <= y)` on purpose throughout: a NaN must land on the failing side.
#![allow(
    clippy::type_complexity,
    clippy::neg_cmp_op_on_partial_ord,
    clippy::nonminimal_bool
)]

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use std::cell::RefCell;
use std::fmt::Debug;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Arc, Mutex, Once, OnceLock, mpsc};
use std::time::{Duration, Instant};

mod averaging;
mod certified;
mod cli;
mod linalg;
mod mfi;
mod numerics;

/// Wall-clock limit of one case; a case still running then is a hang. The slowest case
/// takes 1.4 s alone; at 5 s, a run beside other builds on 2 cores (load average 5)
/// reported a false hang, so the limit leaves 10× (a true hang never ends).
pub const CASE_TIME_LIMIT: Duration = Duration::from_secs(15);
/// Base seed of every target (mixed with the target's name).
pub const SEED: u64 = 1010;
/// Most simplification steps when shrinking a failing input.
const MAX_SHRINK_STEPS: usize = 48;
/// Modules whose totals make the final table.
const MODULES: usize = 6;

// ---------------------------------------------------------------------------------------
// Outcomes
// ---------------------------------------------------------------------------------------

/// How a case ended, when it did not fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Out {
    /// A typed error with a readable message.
    Rejected,
    /// An `Ok` (or a plain value) that is finite and meets its postcondition.
    Accepted,
    /// A plain-valued function given an argument outside its domain (NaN, ±∞, an
    /// overflowing size): only that it returned, without a panic or a hang, is checked.
    Survived,
    /// An input in the region of recorded finding N: not run (see the module docs).
    Known(u32),
}

/// Why a case failed (panics and hangs are found by the harness).
#[derive(Debug, Clone)]
pub enum Bad {
    NonFinite(String),
    Post(String),
}

pub type Res = Result<Out, Bad>;

/// Every number finite, else `Bad::NonFinite` naming the first offender.
pub fn all_finite(what: &str, xs: impl IntoIterator<Item = f64>) -> Result<(), Bad> {
    for (i, x) in xs.into_iter().enumerate() {
        if !x.is_finite() {
            return Err(Bad::NonFinite(format!("{what}[{i}] = {x}")));
        }
    }
    Ok(())
}

/// A postcondition.
pub fn check(cond: bool, msg: impl FnOnce() -> String) -> Result<(), Bad> {
    if cond { Ok(()) } else { Err(Bad::Post(msg())) }
}

/// `Ok(Accepted)` if every number is finite.
pub fn accept_finite(what: &str, xs: impl IntoIterator<Item = f64>) -> Res {
    all_finite(what, xs)?;
    Ok(Out::Accepted)
}

/// A typed error: its message must be readable (non-empty, no number of 25+ digits).
pub fn rejected(e: &impl std::fmt::Display) -> Res {
    readable(&e.to_string())?;
    Ok(Out::Rejected)
}

/// Non-empty, and no run of 25 or more digits (the 40-digit plain form of 1e-300).
pub fn readable(msg: &str) -> Result<(), Bad> {
    check(!msg.trim().is_empty(), || "an empty error message".into())?;
    let mut run = 0;
    for c in msg.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        if run >= 25 {
            return Err(Bad::Post(format!("unreadable error message: {msg}")));
        }
    }
    Ok(())
}

/// `|a − b| ≤ tol·(1 + |b|)`.
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

// ---------------------------------------------------------------------------------------
// Counts
// ---------------------------------------------------------------------------------------

/// What the cases of one target (or a module) did.
#[derive(Debug, Default, Clone, Copy)]
pub struct Counts {
    pub cases: u32,
    pub accepted: u32,
    pub rejected: u32,
    pub survived: u32,
    pub known: u32,
    pub panics: u32,
    pub hangs: u32,
    pub non_finite: u32,
    pub post: u32,
    pub slowest: Duration,
    pub time: Duration,
}

impl Counts {
    fn failures(&self) -> u32 {
        self.panics + self.hangs + self.non_finite + self.post
    }
    fn add(&mut self, o: &Counts) {
        self.cases += o.cases;
        self.accepted += o.accepted;
        self.rejected += o.rejected;
        self.survived += o.survived;
        self.known += o.known;
        self.panics += o.panics;
        self.hangs += o.hangs;
        self.non_finite += o.non_finite;
        self.post += o.post;
        self.slowest = self.slowest.max(o.slowest);
        self.time += o.time;
    }
    fn row(&self, name: &str) -> String {
        format!(
            "  {name:<44} {:>6} {:>6} {:>6} {:>6} {:>5} {:>6} {:>5} {:>9} {:>5} {:>7.3} {:>7.2}",
            self.cases,
            self.accepted,
            self.rejected,
            self.survived,
            self.known,
            self.panics,
            self.hangs,
            self.non_finite,
            self.post,
            self.slowest.as_secs_f64(),
            self.time.as_secs_f64(),
        )
    }
}

fn header(title: &str) -> String {
    format!(
        "{title}\n  {:<44} {:>6} {:>6} {:>6} {:>6} {:>5} {:>6} {:>5} {:>9} {:>5} {:>7} {:>7}",
        "target",
        "cases",
        "Ok",
        "Err",
        "surv.",
        "known",
        "panics",
        "hangs",
        "non-fin.",
        "post",
        "max s",
        "total s"
    )
}

/// Module totals, for the final table (printed by the last module to finish).
static TOTALS: Mutex<Vec<(&'static str, Counts, Duration)>> = Mutex::new(Vec::new());

// ---------------------------------------------------------------------------------------
// Running one case
// ---------------------------------------------------------------------------------------

thread_local! {
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

const CASE_THREAD: &str = "fuzz-case";

/// A panic hook that records the message and location of a panic on a case thread
/// (reported with the case, not printed) and leaves other threads to the default hook.
fn install_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if std::thread::current().name() == Some(CASE_THREAD) {
                let msg = info
                    .payload()
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| info.payload().downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "(non-string payload)".into());
                let at = info
                    .location()
                    .map(|l| format!("{}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                LAST_PANIC.with(|p| *p.borrow_mut() = Some(format!("`{msg}` at {at}")));
            } else {
                default(info);
            }
        }));
    });
}

/// How one run of a body ended.
#[derive(Debug, Clone)]
pub enum Ran {
    Done(Res),
    Panicked(String),
    Hung,
}

impl Ran {
    fn failed(&self) -> bool {
        !matches!(self, Ran::Done(Ok(_)))
    }
    fn describe(&self) -> String {
        match self {
            Ran::Done(Ok(o)) => format!("{o:?}"),
            Ran::Done(Err(Bad::NonFinite(s))) => format!("non-finite Ok: {s}"),
            Ran::Done(Err(Bad::Post(s))) => format!("postcondition: {s}"),
            Ran::Panicked(s) => format!("panicked: {s}"),
            Ran::Hung => "hang: still running at the time limit".to_string(),
        }
    }
}

/// Runs `body(v)` on its own thread under `catch_unwind`, waiting at most `limit`.
/// A thread still running then is left behind (it cannot be stopped) and reported hung.
pub fn run_case<V: Send + 'static>(
    body: &Arc<dyn Fn(V) -> Res + Send + Sync>,
    v: V,
    limit: Duration,
) -> (Ran, Duration) {
    install_hook();
    let (tx, rx) = mpsc::channel();
    let b = Arc::clone(body);
    let start = Instant::now();
    let spawned = std::thread::Builder::new()
        .name(CASE_THREAD.into())
        .stack_size(16 << 20)
        .spawn(move || {
            let r = catch_unwind(AssertUnwindSafe(|| b(v)));
            let r = r.map_err(|_| {
                LAST_PANIC
                    .with(|p| p.borrow_mut().take())
                    .unwrap_or_else(|| "(no message)".into())
            });
            let _ = tx.send(r);
        });
    if let Err(e) = spawned {
        return (
            Ran::Panicked(format!("could not spawn: {e}")),
            start.elapsed(),
        );
    }
    let ran = match rx.recv_timeout(limit) {
        Ok(Ok(r)) => Ran::Done(r),
        Ok(Err(msg)) => Ran::Panicked(msg),
        Err(mpsc::RecvTimeoutError::Timeout) => Ran::Hung,
        Err(mpsc::RecvTimeoutError::Disconnected) => Ran::Panicked("the case thread died".into()),
    };
    (ran, start.elapsed())
}

fn seed_of(name: &str) -> u64 {
    // FNV-1a: a fixed, platform-independent seed per target.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    SEED ^ h
}

// ---------------------------------------------------------------------------------------
// A module of targets
// ---------------------------------------------------------------------------------------

/// The targets of one module, their counts and failures.
pub struct Module {
    name: &'static str,
    rows: Vec<(&'static str, Counts)>,
    failures: Vec<String>,
    started: Instant,
}

impl Module {
    pub fn new(name: &'static str) -> Self {
        install_hook();
        Self {
            name,
            rows: Vec::new(),
            failures: Vec::new(),
            started: Instant::now(),
        }
    }

    /// Runs `cases` inputs drawn from `strategy` through `body`, each under
    /// [`run_case`]; failures are shrunk and recorded with the minimal input.
    pub fn fuzz<S, F>(&mut self, target: &'static str, cases: u32, strategy: S, body: F)
    where
        S: Strategy,
        S::Value: Debug + Clone + Send + 'static,
        F: Fn(S::Value) -> Res + Send + Sync + 'static,
    {
        self.fuzz_with_limit(target, cases, CASE_TIME_LIMIT, strategy, body)
    }

    /// [`Module::fuzz`] with a time limit per case other than [`CASE_TIME_LIMIT`] (the
    /// command line's cases wait for a process that has its own, shorter, timeout).
    pub fn fuzz_with_limit<S, F>(
        &mut self,
        target: &'static str,
        cases: u32,
        limit: Duration,
        strategy: S,
        body: F,
    ) where
        S: Strategy,
        S::Value: Debug + Clone + Send + 'static,
        F: Fn(S::Value) -> Res + Send + Sync + 'static,
    {
        if let Some(only) = std::env::var_os("FUZZ_ONLY") {
            // Development aid: run only the target named FUZZ_ONLY.
            if target != only.to_string_lossy() {
                return;
            }
        }
        let body: Arc<dyn Fn(S::Value) -> Res + Send + Sync> = Arc::new(body);
        let mut runner = TestRunner::new(Config {
            cases,
            rng_seed: RngSeed::Fixed(seed_of(target)),
            failure_persistence: None,
            ..Config::default()
        });
        let mut c = Counts::default();
        let mut shown = 0;
        let t0 = Instant::now();
        for _ in 0..cases {
            let mut tree = match strategy.new_tree(&mut runner) {
                Ok(t) => t,
                Err(e) => panic!("{}/{target}: the strategy failed: {e}", self.name),
            };
            let v = tree.current();
            let (ran, dt) = run_case(&body, v.clone(), limit);
            c.cases += 1;
            c.slowest = c.slowest.max(dt);
            match &ran {
                Ran::Done(Ok(Out::Accepted)) => c.accepted += 1,
                Ran::Done(Ok(Out::Rejected)) => c.rejected += 1,
                Ran::Done(Ok(Out::Survived)) => c.survived += 1,
                Ran::Done(Ok(Out::Known(_))) => c.known += 1,
                Ran::Done(Err(Bad::NonFinite(_))) => c.non_finite += 1,
                Ran::Done(Err(Bad::Post(_))) => c.post += 1,
                Ran::Panicked(_) => c.panics += 1,
                Ran::Hung => c.hangs += 1,
            }
            if ran.failed() && std::env::var_os("FUZZ_VERBOSE").is_some() {
                // Development aid: every failure as it happens.
                eprintln!("{}/{target}: {} at {v:?}", self.name, ran.describe());
            }
            if ran.failed() && shown < 3 {
                shown += 1;
                let (min, why) = if matches!(ran, Ran::Hung) {
                    (format!("{v:?}"), ran.describe())
                } else {
                    shrink(&body, &mut tree, format!("{v:?}"), ran.describe(), limit)
                };
                self.failures.push(format!(
                    "{}/{target}: {why}\n    minimal input: {min}\n    first seen at: {v:?}",
                    self.name
                ));
            }
        }
        c.time = t0.elapsed();
        assert_eq!(c.cases, cases, "{}/{target}: every case ran", self.name);
        self.rows.push((target, c));
    }

    /// Prints the module's table, records its totals (and prints the final table when
    /// every module has finished), then asserts no failure and `expected` cases in all.
    pub fn finish(self, expected: u32) {
        let mut total = Counts::default();
        let mut out = header(&format!("fuzz {}", self.name));
        for (name, c) in &self.rows {
            out.push('\n');
            out.push_str(&c.row(name));
            total.add(c);
        }
        let elapsed = self.started.elapsed();
        out.push('\n');
        out.push_str(&total.row(&format!("total {}", self.name)));
        out.push_str(&format!("\n  wall {:.2} s", elapsed.as_secs_f64()));
        println!("{out}");
        {
            let mut all = TOTALS.lock().unwrap_or_else(|e| e.into_inner());
            all.push((self.name, total, elapsed));
            if all.len() == MODULES {
                let mut t = header("fuzz total (all modules)");
                let mut sum = Counts::default();
                for (name, c, _) in all.iter() {
                    t.push('\n');
                    t.push_str(&c.row(name));
                    sum.add(c);
                }
                t.push('\n');
                t.push_str(&sum.row("total"));
                println!("{t}");
            }
        }
        if !self.failures.is_empty() {
            panic!(
                "fuzz {}: {} failing target(s):\n{}",
                self.name,
                self.failures.len(),
                self.failures.join("\n")
            );
        }
        assert_eq!(total.failures(), 0, "fuzz {}: failures", self.name);
        assert_eq!(
            total.cases, expected,
            "fuzz {}: {expected} cases expected (a target was added, removed or skipped)",
            self.name
        );
    }
}

/// Shrinks a failing input: simplify while it still fails (any failure but a hang),
/// complicate back when it passes, for at most [`MAX_SHRINK_STEPS`] steps.
fn shrink<T: ValueTree>(
    body: &Arc<dyn Fn(T::Value) -> Res + Send + Sync>,
    tree: &mut T,
    mut best: String,
    mut why: String,
    limit: Duration,
) -> (String, String)
where
    T::Value: Debug + Send + 'static,
{
    if !tree.simplify() {
        return (best, why);
    }
    for _ in 0..MAX_SHRINK_STEPS {
        let v = tree.current();
        let shown = format!("{v:?}");
        let (ran, _) = run_case(body, v, limit);
        if ran.failed() && !matches!(ran, Ran::Hung) {
            best = shown;
            why = ran.describe();
            if !tree.simplify() {
                break;
            }
        } else if !tree.complicate() {
            break;
        }
    }
    (best, why)
}

/// Runs one reproducer under the harness (thread, `catch_unwind`, time limit) and
/// asserts it holds (panics with what happened otherwise): the body of a `finding_N` test,
/// which fails when the body returns an error or panics, hangs or aborts.
pub fn assert_reproducer_holds<V: Debug + Clone + Send + 'static>(
    v: V,
    body: impl Fn(V) -> Res + Send + Sync + 'static,
) {
    let body: Arc<dyn Fn(V) -> Res + Send + Sync> = Arc::new(body);
    let (ran, _) = run_case(&body, v.clone(), CASE_TIME_LIMIT);
    assert!(!ran.failed(), "input {v:?}: {}", ran.describe());
}

/// Runs a reproducer that may abort the process (an allocation sized by the input) in a
/// child copy of this test binary with a 4 GiB address-space limit, and fails with the
/// child's status and stderr if it does not exit cleanly. `test` is the test's path
/// without the crate name (`numerics::finding_3_…`).
pub fn in_child(test: &str, body: impl FnOnce()) {
    if std::env::var_os("FUZZ_IN_CHILD").is_some() {
        body();
        return;
    }
    let exe = std::env::current_exe().expect("the test binary");
    let mut child = std::process::Command::new("prlimit");
    child
        .arg(format!("--as={}", 4u64 << 30))
        .arg("--")
        .arg(exe)
        .args([
            test,
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("FUZZ_IN_CHILD", "1");
    let out = assert_cmd::Command::from_std(child)
        .timeout(Duration::from_secs(60))
        .output()
        .expect("runs the child");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let tail: String = stderr
        .lines()
        .filter(|l| {
            l.contains("memory allocation") || l.contains("panicked") || l.contains("input")
        })
        .take(6)
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        out.status.success(),
        "{test} in a child with a 4 GiB limit: {} (a signal is an abort or the 60 s timeout)\n{tail}",
        out.status
    );
}

// ---------------------------------------------------------------------------------------
// Strategies
// ---------------------------------------------------------------------------------------

/// Hostile numbers: the special values half the time, ordinary ones otherwise.
pub fn hostile() -> BoxedStrategy<f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(5e-324),
        Just(1e-300),
        Just(-1e-300),
        Just(1e300),
        Just(-1e300),
        Just(-1.0),
        -10.0f64..10.0,
        1e-6f64..1e6,
    ]
    .boxed()
}

/// Hostile values one time in `1 + k`, `valid` otherwise: inputs that reach the `Ok` path.
pub fn mostly(k: u32, valid: impl Strategy<Value = f64> + 'static) -> BoxedStrategy<f64> {
    prop_oneof![1 => hostile(), k => valid].boxed()
}

/// `10^u`, `u` uniform in `[lo, hi]`: a positive magnitude over many decades.
pub fn decades(lo: f64, hi: f64) -> BoxedStrategy<f64> {
    (lo..=hi).prop_map(|u| 10f64.powf(u)).boxed()
}

/// Hostile counts: 0, 1, small, and huge ones that must never be allocated.
pub fn hostile_usize() -> BoxedStrategy<usize> {
    prop_oneof![
        Just(0usize),
        Just(1usize),
        2usize..64,
        Just(1usize << 20),
        Just(1usize << 40),
        Just(u32::MAX as usize),
        Just(usize::MAX),
    ]
    .boxed()
}

/// A vector of hostile numbers.
pub fn hostile_vec(len: std::ops::Range<usize>) -> BoxedStrategy<Vec<f64>> {
    prop::collection::vec(hostile(), len).boxed()
}

/// Hostile text: empty, blanks, control and non-ASCII characters, very long, `/`-led.
pub fn hostile_text() -> BoxedStrategy<String> {
    prop_oneof![
        Just(String::new()),
        Just(" ".to_string()),
        Just("\t\n".to_string()),
        Just("x".repeat(10_000)),
        Just("/".to_string()),
        Just("//".to_string()),
        Just("-".to_string()),
        Just("--".to_string()),
        Just("é∂ƒ😀\u{202e}".to_string()),
        Just("\u{0}".to_string()),
        "[a-z0-9./ -]{0,16}",
        "/[a-z0-9./-]{0,12}",
        "\\PC{0,24}",
        any::<String>(),
    ]
    .boxed()
}

// ---------------------------------------------------------------------------------------
// Shared fixtures (built once; `'static`, so case threads use them freely)
// ---------------------------------------------------------------------------------------

/// The balanced blowfly.
pub fn blowfly() -> &'static flapping_flight::mfi::Morphology {
    static M: OnceLock<flapping_flight::mfi::Morphology> = OnceLock::new();
    M.get_or_init(|| flapping_flight::mfi::Morphology::blowfly().expect("the blowfly"))
}

/// The blowfly's map (5.16), fitted on 200 samples.
pub fn blowfly_fit() -> &'static flapping_flight::mfi::map::MapFit {
    static F: OnceLock<flapping_flight::mfi::map::MapFit> = OnceLock::new();
    F.get_or_init(|| flapping_flight::mfi::scenario::fitted_map(blowfly()).expect("its map"))
}

/// The blowfly's hover scenario (map and LQR design).
pub fn blowfly_scenario() -> &'static flapping_flight::mfi::scenario::HoverScenario {
    static S: OnceLock<flapping_flight::mfi::scenario::HoverScenario> = OnceLock::new();
    S.get_or_init(|| {
        flapping_flight::mfi::scenario::HoverScenario::new(
            *blowfly(),
            flapping_flight::mfi::control::HoverWeights::default(),
        )
        .expect("the hover scenario")
    })
}

/// The PWM-driven blowfly.
pub fn pwm_blowfly() -> &'static flapping_flight::mfi::pwm::PwmInsect {
    static P: OnceLock<flapping_flight::mfi::pwm::PwmInsect> = OnceLock::new();
    P.get_or_init(|| flapping_flight::mfi::pwm::PwmInsect::blowfly().expect("the PWM blowfly"))
}

/// Whether inputs in a recorded finding's region are skipped (the default); set
/// `FUZZ_RUN_KNOWN=1` to run them too (under `prlimit --as=…`: some abort).
pub fn skip_known() -> bool {
    std::env::var_os("FUZZ_RUN_KNOWN").is_none()
}
