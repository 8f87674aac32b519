//! # flapping_flight
//!
//! A numerical verification harness for Luca Schenato's thesis *Analysis and
//! Control of Flapping Flight: from Biological to Robotic Insects* (UC Berkeley,
//! 2003): the averaging theorems of chapter 4 and the flight-model and control
//! claims of chapters 3 and 5 as executable checks, each producing an [`Evidence`]
//! record.
//!
//! ## Module map (layers; each uses only those above it in this list)
//! | module | layer | thesis |
//! |---|---|---|
//! | [`error`], [`evidence`], [`output`] | typed errors; the records; files written atomically | — |
//! | [`numerics`] | the field traits, integration, periodic quadrature, periodic orbits, order fits, linear algebra, roots, branch and bound, LQR | — |
//! | [`certified`] | interval arithmetic (inari), fields generic over the number type, the validated Taylor integrator, Krawczyk's operator, certified orbits | §4.2–4.3 (issue #12) |
//! | [`model`] | models: the chapter-4 catalogue, Brockett's systems, closures as models | §4.1–4.4 |
//! | [`averaging`] | averaged fields, trajectories, the study driver, the two-timescale steady state `h_T` | (4.10), (4.14), Thm 4.4.2 |
//! | [`mfi`] | the flying insect: morphology, kinematics, aerodynamics, rigid body, mean-wrench maps, hover/cruise/turn control, thorax actuators, the sawtooth and PWM wings, the shared scenarios | ch. 3, §5.1–5.4 |
//! | [`theorems`] | the checks, one file per claim family, registered by record id → `Evidence` | Thm 4.2.1–4.4.2, Lemma 4.2.1, 4.4.1, ch. 3, 5 |
//! | [`atlas`] | the stability atlas: a grid of designs flown on the exact insect, sharded, merged, summarized against the 3–5× rule | §4.5, §5.2 |
//! | [`report`] | the records as a table, JSON and an HTML report; the thesis's figures regenerated as data and SVG, and the harness's own (sweeps, multipliers, Brockett, the breaking ratio) | Figs. 3.7, 4.x, 5.x |
//! | [`insect`] | `flapping_flight insect FILE.toml`: chapter 5 on a user's insect (balance, map, LQR, exact orbit, breaking ratio, sensitivity), measured wrench data | §5.1–5.2, §4.5 |
//!
//! `tests/import_graph.rs` holds the crate to this order and to no import cycle.
//!
//! **Your own system:** the [`guide`] walks one system from its field to a verdict (a
//! periodic field and Lemma 4.2.1, a limit cycle, a control system of Theorem 4.3.1).
//!
//! Conventions: SI units, radians, `t` in seconds; a periodic field states its
//! period `T` explicitly (a printed forcing `sin(t/T)` has period `2πT`).

#![warn(missing_docs)]

pub mod atlas;
pub mod averaging;
pub mod certified;
pub mod error;
pub mod evidence;
pub mod guide;
pub mod insect;
pub mod json;
pub mod mfi;
pub mod model;
pub mod numerics;
pub mod output;
pub mod report;
pub mod theorems;

pub use error::{AtlasError, Error, ModelError, NumericsError, ProofError};
pub use evidence::{Evidence, Verdict};
