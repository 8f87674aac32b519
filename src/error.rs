//! Typed errors, one enum per domain (numerics, models), joined in [`enum@Error`].
//!
//! Nothing in the crate panics or returns a silent NaN on bad input: every
//! constructor validates, and every numerical routine reports where it failed.

use thiserror::Error;

/// Why an integration stopped early. Mirrors `ode_solvers::dop_shared::IntegrationError`
/// so callers need not depend on the solver crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum IntegrationFailure {
    /// The step-size controller asked for a step below round-off.
    StepSizeUnderflow,
    /// More accepted steps than `IntegratorOptions::max_steps` in one segment.
    TooManySteps,
    /// The solver's stiffness test fired (only when enabled).
    Stiff,
    /// The state or the right-hand side became NaN or infinite.
    NonFinite,
}

/// Failures of the numerical core (`numerics`, `averaging`).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum NumericsError {
    /// A parameter of a numerical routine is out of range (period, tolerance, sweep value …).
    #[error("invalid argument `{name}` = {}: {reason}", num(*value))]
    InvalidArgument {
        /// The argument's name (with what about it, e.g. "values (their count)").
        name: &'static str,
        /// Its value (NaN when the argument is not a number, e.g. a vector).
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// The integrator failed at time `t`.
    #[error("integration failed at t = {}: {kind:?}", num(*t))]
    Integration {
        /// The time reached (s).
        t: f64,
        /// Why the integrator stopped.
        kind: IntegrationFailure,
    },
    /// Newton shooting for a periodic orbit did not reach its tolerance.
    #[error(
        "Newton shooting did not converge in {iterations} iterations (last residual {residual:e})"
    )]
    NewtonDidNotConverge {
        /// Newton iterations taken.
        iterations: usize,
        /// The last residual `‖P(x) − x‖∞` (state units).
        residual: f64,
    },
    /// A sweep or fit was given too few points.
    #[error("{what} needs at least {need} points, got {got}")]
    TooFewPoints {
        /// What needs the points.
        what: &'static str,
        /// The least count accepted.
        need: usize,
        /// The count given.
        got: usize,
    },
    /// A linear system or least-squares problem is singular (rank below `need`).
    #[error("singular problem in {context}: rank {rank} < {need}")]
    Singular {
        /// The problem that is singular.
        context: &'static str,
        /// Its numerical rank.
        rank: usize,
        /// The rank it needs.
        need: usize,
    },
    /// `(A, B)` is not stabilizable: an eigenvalue of `A` with `Re λ ≥ 0` is uncontrollable (PBH test).
    #[error("(A, B) is not stabilizable: uncontrollable eigenvalue {} + {}i", num(*re), num(*im))]
    Unstabilizable {
        /// Real part of the uncontrollable eigenvalue (1/s).
        re: f64,
        /// Its imaginary part (rad/s).
        im: f64,
    },
    /// The Hamiltonian of a Riccati equation has an eigenvalue on the imaginary axis.
    #[error(
        "the Hamiltonian has an eigenvalue on the imaginary axis ({} + {}i): no stabilizing solution",
        num(*re),
        num(*im)
    )]
    ImaginaryAxisEigenvalue {
        /// Real part of the Hamiltonian's eigenvalue (≈ 0).
        re: f64,
        /// Its imaginary part.
        im: f64,
    },
    /// An eigenvalue that cannot be told from 0 in f64: either it is 0 (on the imaginary
    /// axis) or the problem's scales are spread beyond f64's resolution.
    #[error(
        "{context}: an eigenvalue is zero to working precision ({} of the norm): either it is on the imaginary axis at 0, or the problem's scales are spread beyond what f64 resolves (rescale or reweight it)",
        num(*ratio)
    )]
    ZeroToPrecision {
        /// The problem whose eigenvalue it is.
        context: &'static str,
        /// `|λ|/‖·‖`: the eigenvalue relative to the matrix's norm.
        ratio: f64,
    },
    /// A solution was computed but fails its own verification (residual, stability):
    /// the problem is too ill-conditioned for f64 at this scale. Never returned as Ok.
    #[error("{context}: the computed solution fails its check (residual {}): the problem is too ill-conditioned for f64 at this scale (rescale or reweight it)", num(*residual))]
    Inaccurate {
        /// The problem solved.
        context: &'static str,
        /// The failing check's residual.
        residual: f64,
    },
    /// The work a call needs exceeds one of its limits; checked before the work starts.
    #[error("the call needs {} against the limit {limit} = {}: raise that limit, or ask for less work (a shorter horizon, a longer period, fewer points)", num(*needed), num(*allowed))]
    WorkLimit {
        /// The limit's name (an option or constant).
        limit: &'static str,
        /// The work the call needs (in the limit's unit: steps, samples, points).
        needed: f64,
        /// The limit's value.
        allowed: f64,
    },
    /// An adaptive rule did not meet its tolerance before its limit.
    #[error("{what} did not converge: last change {change:e} after {evaluations} evaluations")]
    NotConverged {
        /// The adaptive rule.
        what: &'static str,
        /// Its last change between refinements.
        change: f64,
        /// Function evaluations spent.
        evaluations: usize,
    },
    /// The point an averaging study is centred on is not an exponentially stable
    /// equilibrium of the averaged field at parameter `parameter`: `‖f̄(x*)‖∞ = residual`
    /// (must be ≤ 1e-8(1 + ‖x*‖∞)), and the eigenvalues of `∂f̄/∂x(x*)` (`eigenvalues`,
    /// `re ± im j`; all must have a negative real part).
    #[error(
        "the equilibrium is not an exponentially stable zero of the averaged field at {} = {}: |f̄(x*)| = {}, eigenvalues of its Jacobian {eigenvalues}",
        parameter_name,
        num(*parameter),
        num(*residual)
    )]
    NotStableEquilibrium {
        /// The swept parameter's name (`T`).
        parameter_name: String,
        /// The sweep value at which the check failed.
        parameter: f64,
        /// `‖f̄(x*)‖∞` (state units per second).
        residual: f64,
        /// The Jacobian's eigenvalues as text, `re ± im j` each (1/s).
        eigenvalues: String,
    },
    /// The exact field of an averaging study is not periodic with its declared period at
    /// parameter `parameter_name = parameter`: at time `t` (s) and state `x` (the field's
    /// state units, near the study's equilibrium), `f(t, x) = value` but
    /// `f(t + T, x) = shifted` with `T = period` (s), beyond `1e-9·(1 + ‖f(t, x)‖∞)`
    /// (max-norm). Checked at a few deterministic points before anything is integrated.
    #[error(
        "the exact field is not periodic with its declared period T = {} at {} = {}: at t = {}, x = {}, f(t, x) = {} but f(t + T, x) = {}",
        num(*period),
        parameter_name,
        num(*parameter),
        num(*t),
        mismatch.x,
        mismatch.value,
        mismatch.shifted
    )]
    NotPeriodic {
        /// The swept parameter's name (`T`).
        parameter_name: String,
        /// The sweep value at which the check failed.
        parameter: f64,
        /// The declared period `T` (s).
        period: f64,
        /// The time of the mismatch (s).
        t: f64,
        /// Boxed: keeps `NumericsError` small (clippy's `result_large_err`).
        mismatch: Box<PeriodMismatch>,
    },
    /// A step of an averaging study failed at one sweep value: `what` (the exact or the
    /// averaged trajectory of bullets i/ii) at `parameter_name = parameter`, for `cause`.
    /// A shooting's failure is not this error: it is the point's orbit outcome
    /// (`averaging::study::OrbitOutcome::Failed`).
    #[error("{what} at {} = {}: {cause}", parameter_name, num(*parameter))]
    AtSweepValue {
        /// The swept parameter's name (`T`).
        parameter_name: String,
        /// The sweep value.
        parameter: f64,
        /// The step that failed.
        what: &'static str,
        /// Why it failed.
        cause: Box<NumericsError>,
    },
}

impl NumericsError {
    /// The variant's name (`"Singular"`, `"NewtonDidNotConverge"`, …): the `kind` of a
    /// [`crate::averaging::study::StudyError`] record.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::InvalidArgument { .. } => "InvalidArgument",
            Self::Integration { .. } => "Integration",
            Self::NewtonDidNotConverge { .. } => "NewtonDidNotConverge",
            Self::TooFewPoints { .. } => "TooFewPoints",
            Self::Singular { .. } => "Singular",
            Self::Unstabilizable { .. } => "Unstabilizable",
            Self::ImaginaryAxisEigenvalue { .. } => "ImaginaryAxisEigenvalue",
            Self::ZeroToPrecision { .. } => "ZeroToPrecision",
            Self::Inaccurate { .. } => "Inaccurate",
            Self::WorkLimit { .. } => "WorkLimit",
            Self::NotConverged { .. } => "NotConverged",
            Self::NotStableEquilibrium { .. } => "NotStableEquilibrium",
            Self::NotPeriodic { .. } => "NotPeriodic",
            Self::AtSweepValue { .. } => "AtSweepValue",
        }
    }
}

/// The state and the two field values of [`NumericsError::NotPeriodic`], as text
/// (`(c1, c2, …)`, the field's units).
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodMismatch {
    /// The state `x` at which the field was evaluated.
    pub x: String,
    /// `f(t, x)`.
    pub value: String,
    /// `f(t + T, x)`.
    pub shifted: String,
}

/// A computer-assisted proof could not be completed (`certified`). Never a weaker
/// claim: the enclosure that would have been reported does not exist.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ProofError {
    /// The interval Picard operator did not map a box into its interior: the step is
    /// too long for the field's growth there.
    #[error("no a priori enclosure on step {step}: take more steps per period")]
    NoAprioriEnclosure {
        /// The step (0-based) of the period's grid.
        step: usize,
    },
    /// An enclosure became unbounded or empty (or the floating-point period map of the
    /// Newton iteration overflowed).
    #[error("the enclosure became unbounded on step {step}")]
    Unbounded {
        /// The step (0-based) of the period's grid.
        step: usize,
    },
    /// Krawczyk's image was not inside the box for any radius tried, up to `radius`.
    #[error("Krawczyk's operator did not map the box into its interior (radius up to {})", num(*radius))]
    NoInclusion {
        /// The largest box radius tried (state units).
        radius: f64,
    },
    /// A point's enclosure left the hull of the box run whose step Jacobians it
    /// borrows (the box is too small to hold the point's flow).
    /// `radius` is the point's enclosure's largest radius there.
    #[error("the point's enclosure (radius {}) left the box run's hull on step {step}", num(*radius))]
    OutsideBox {
        /// The step (0-based) of the period's grid.
        step: usize,
        /// The point's enclosure's largest radius there (state units).
        radius: f64,
    },
    /// The Jacobian of `P(x) − x` is singular at working precision.
    #[error("the Jacobian of P(x) − x is singular at working precision")]
    Singular,
    /// The steps per period of a validated integration are out of range.
    #[error("steps per period = {steps}: must be in 1..={max}")]
    InvalidSteps {
        /// The steps per period asked for.
        steps: usize,
        /// The largest accepted.
        max: usize,
    },
    /// A certified field's declaration is inconsistent (its period, its forcing).
    #[error("invalid certified field: {reason}")]
    InvalidField {
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The validated shape flow of a homogeneous loop did not close on some arc of
    /// shapes (`certified::homogeneous`): too many arcs, or none enclosed.
    #[error("the shape flow's enclosure did not close ({arcs} arcs)")]
    NoShapeEnclosure {
        /// Arcs of shapes evaluated.
        arcs: usize,
    },
}

/// Invalid model parameters.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A model parameter is NaN, infinite or out of its range.
    #[error("invalid model parameter `{name}` = {}: {reason}", num(*value))]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// A design target outside what the design's parameter reaches over its range.
    #[error(
        "{what} = {} cannot be reached: {parameter} over [{}, {}] gives {}–{}",
        num(*target),
        num(range.0),
        num(range.1),
        num(reached.0),
        num(reached.1)
    )]
    Unreachable {
        /// The design target's name.
        what: &'static str,
        /// Its value.
        target: f64,
        /// The design parameter varied.
        parameter: &'static str,
        /// The parameter's range searched `(min, max)`.
        range: (f64, f64),
        /// The target's values reached over that range `(min, max)`.
        reached: (f64, f64),
    },
    /// A wing that does not carry the weight: no wing area balances it (balancing, §5.1's
    /// normalization `w̄(0) = mg ẑ`), or the area found or given leaves the mean lift at
    /// v = 0 at `lift_over_weight` times `mg` (a stroke plane tilted past 90° lifts
    /// downward at every area; a wing larger than its length squared is no wing).
    #[error("the wing area {} m² does not carry the weight: mean lift at v = 0 is {} × mg; {reason}", num(*wing_area), num(*lift_over_weight))]
    WeightNotCarried {
        /// The wing area found or given (m²).
        wing_area: f64,
        /// The mean lift at `v = 0` over `mg`.
        lift_over_weight: f64,
        /// Why no area balances it, or what is wrong with the one found.
        reason: &'static str,
    },
}

/// A stability atlas (`atlas`) that cannot be run or merged: a bad grid file, a bad shard
/// specification, or a directory whose points are incomplete, duplicated or of another
/// grid. Every message names the file, line or grid point concerned.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AtlasError {
    /// The grid file is not a valid grid (an unknown key or axis, an empty axis, a
    /// non-finite value, a range with too few points …).
    #[error("atlas grid: {message}")]
    Grid {
        /// What is wrong, naming the key or line.
        message: String,
    },
    /// The grid has more points than `allowed` (`atlas::MAX_POINTS`), or an axis more
    /// values: refused before anything is allocated.
    #[error("atlas grid: {what} is {needed}, more than the limit {limit} = {allowed}")]
    TooLarge {
        /// What is too large (the grid's points, an axis's values).
        what: &'static str,
        /// Its size, as text (it may not fit a `usize`).
        needed: String,
        /// The limit's name.
        limit: &'static str,
        /// The limit's value.
        allowed: usize,
    },
    /// `--shard K/N` (or `SLURM_ARRAY_TASK_ID`/`SLURM_ARRAY_TASK_COUNT`) is not a shard.
    #[error("shard `{spec}`: {reason}")]
    Shard {
        /// The specification given.
        spec: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A line of a points file is not a point record of this grid.
    #[error("`{path}` line {line}: {reason}")]
    Corrupt {
        /// The points file.
        path: String,
        /// The line (1-based).
        line: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A directory holds another grid's points or description.
    #[error("`{path}` belongs to grid {found}, not to grid {expected}")]
    OtherGrid {
        /// The file.
        path: String,
        /// The grid being run or merged.
        expected: String,
        /// The grid the file belongs to.
        found: String,
    },
    /// A points file exists and `--resume` was not given.
    #[error("`{path}` exists: add --resume to continue it, or remove it to start again")]
    Exists {
        /// The points file.
        path: String,
    },
    /// `atlas merge`: a grid point appears more than once.
    #[error("point {index} ({at}) appears twice: {first} and {second}")]
    Duplicate {
        /// The grid point's index.
        index: usize,
        /// Its parameters, as text.
        at: String,
        /// The first file holding it.
        first: String,
        /// The second.
        second: String,
    },
    /// `atlas merge`: grid points are missing (the first few named).
    #[error("{count} of {total} points missing, first: {first}")]
    Missing {
        /// How many points are missing.
        count: usize,
        /// The grid's points.
        total: usize,
        /// The first missing points, as text.
        first: String,
    },
}

/// Any error of the crate.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum Error {
    /// A numerical routine failed.
    #[error(transparent)]
    Numerics(#[from] NumericsError),
    /// A model's parameters are invalid.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A computer-assisted proof could not be completed.
    #[error(transparent)]
    Proof(#[from] ProofError),
    /// A stability atlas cannot be run or merged.
    #[error(transparent)]
    Atlas(#[from] AtlasError),
    /// A configuration text could not be parsed (bad TOML, unknown field, wrong type).
    #[error("configuration: {message}")]
    Config {
        /// The parser's message.
        message: String,
    },
    /// Reading or writing a file (config, data, report) failed.
    #[error("file `{path}`: {message}")]
    File {
        /// The file.
        path: String,
        /// The system's message.
        message: String,
    },
    /// A line of a data file (`insect --wrench-data`) is not what the format asks.
    #[error("`{path}` line {line}: {reason}")]
    Data {
        /// The data file.
        path: String,
        /// The line (1-based).
        line: usize,
        /// What is wrong with it.
        reason: String,
    },
}

/// A number for a message: the shortest text that reads back to the same `f64`, in
/// plain notation for magnitudes in [1e-4, 1e6) and scientific otherwise (never the
/// 40-digit plain form of 1e-300).
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn positive(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        });
    }
    if value <= 0.0 {
        return Err(ModelError::InvalidParameter {
            name,
            value,
            reason: "must be > 0",
        });
    }
    Ok(value)
}

/// Checks that `value` is finite.
pub fn finite(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// Same as [`positive`], for numerical routines.
pub fn positive_arg(name: &'static str, value: f64) -> Result<f64, NumericsError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(NumericsError::InvalidArgument {
            name,
            value,
            reason: "must be finite and > 0",
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_are_short_and_round_trip() {
        for x in [
            1e-300,
            -2.5e-17,
            1e300,
            0.1,
            123456.0,
            1e6,
            f64::MIN_POSITIVE,
            5e-324,
        ] {
            let s = num(x);
            assert!(s.len() <= 24, "{s}");
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
        }
        assert_eq!(num(f64::NAN), "NaN");
        let e = ModelError::InvalidParameter {
            name: "mass",
            value: 1e-300,
            reason: "must be > 0",
        };
        assert_eq!(
            e.to_string(),
            "invalid model parameter `mass` = 1e-300: must be > 0"
        );
    }
}
