//! Layer 2: numerics that know no theorem.
//!
//! | module | what |
//! |---|---|
//! | [`integrate`] | `x' = f(t, x)` over `ode_solvers`, split at switching times, sampled on grids, with variational equations |
//! | [`quadrature`] | the mean over one period (trapezoid / piecewise Gauss–Legendre) |
//! | [`periodic_orbit`] | Newton shooting, monodromy, Floquet multipliers, amplitude |
//! | [`convergence`] | sweeps and log–log order fits |
//! | [`compare`] | sup-norm distances between trajectories |

pub mod compare;
pub mod convergence;
pub mod integrate;
pub mod newton;
pub mod periodic_orbit;
pub mod quadrature;

pub use convergence::{PowerLawFit, Sweep, fit_power_law};
pub use integrate::{IntegratorOptions, Method, Schedule, flow, flow_with_sensitivity, sample};
pub use periodic_orbit::{PeriodicOrbit, ShootingOptions, find_periodic_orbit};
pub use quadrature::{PeriodicRule, periodic_mean};
