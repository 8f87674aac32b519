//! One stroke convention across §5.1 and §5.4? The printed signs of the three linear maps
//! (5.17) (the 2-DOF wing), (5.41) (the sawtooth wing) and (5.52) (the PWM wing), counted
//! under each reading of the stroke angle: toward the tail (the crate's 2-DOF wing, E10) and
//! toward the head (the positions printed under (3.17) and the geometry of (5.36)–(5.37),
//! which the crate's 1-DOF wings follow).
//!
//! For the 1-DOF wings the other reading is a mirror image: measuring `φ` toward the tail
//! puts the centre of pressure at `r̂₂R(−sin φ, ±cos φ, 0)`, the reflection `x → −x` of the
//! printed one, with the same `φ(t)` and the angle of attack fixed by `sign(φ̇)`. A
//! reflection maps forces as `(−f_x, f_y, f_z)` and torques (pseudovectors, `τ = p × f`) as
//! `(τ_x, −τ_y, −τ_z)`, so the mean wrench, and its Jacobian, change sign in the rows
//! `f_x`, `τ_y`, `τ_z`. The 2-DOF wing is fitted under both readings directly (its
//! `Morphology::stroke_sign`), and its exact Jacobians obey the same mirror relation.
//!
//! Units: signs only; the maps are in N and N·m per unit parameter (the print's `f₀`, `τ₀`
//! scale rows by positive numbers).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::morphology::Morphology;
use nalgebra::SMatrix;

/// The mirror `x → −x` on a wrench's rows: `f_x`, `τ_y`, `τ_z` change sign.
const MIRROR: [f64; 6] = [-1.0, 1.0, 1.0, 1.0, -1.0, -1.0];

/// A derived entry too small to sign: below this fraction of its row's largest entry (the
/// "negligible" threshold of E10).
const NEGLIGIBLE: f64 = 0.2;

/// `(hold, fail, too small to sign)` over the printed map's non-zero entries: a printed sign
/// holds when the derived entry has it, fails when the derived entry has the other sign and
/// is at least [`NEGLIGIBLE`] of its row's largest.
fn sign_counts(printed: &SMatrix<f64, 6, 6>, derived: &SMatrix<f64, 6, 6>) -> [usize; 3] {
    let mut out = [0usize; 3];
    for i in 0..6 {
        let row_max = (0..6).fold(0.0f64, |a, j| a.max(derived[(i, j)].abs()));
        for j in 0..6 {
            let (p, d) = (printed[(i, j)], derived[(i, j)]);
            if p == 0.0 {
                continue;
            }
            if d.abs() < NEGLIGIBLE * row_max || d == 0.0 {
                out[2] += 1;
            } else if (p > 0.0) == (d > 0.0) {
                out[0] += 1;
            } else {
                out[1] += 1;
            }
        }
    }
    out
}

fn mirrored(j: &SMatrix<f64, 6, 6>) -> SMatrix<f64, 6, 6> {
    SMatrix::<f64, 6, 6>::from_fn(|i, c| MIRROR[i] * j[(i, c)])
}

/// `sec-5.4/stroke-convention-maps`.
pub fn stroke_convention_maps() -> Result<Evidence, Error> {
    use crate::mfi::map::{jacobian_at_zero, printed_w};
    use crate::mfi::pwm::{PwmInsect, jacobian_at_v0, printed_map};
    use crate::mfi::sawtooth::{SawParams, Sawtooth};
    use crate::mfi::scenario::fitted_map;
    use nalgebra::SVector;
    let tail = Morphology::blowfly()?;
    let head = Morphology {
        stroke_sign: 1.0,
        ..tail
    };
    // (5.17): the fitted W under each reading.
    let w_tail = fitted_map(&tail)?.w;
    let w_head = fitted_map(&head)?.w;
    // Is the 2-DOF wing's change of reading a mirror too? Its exact Jacobians at v = 0.
    let (_, j_tail) = jacobian_at_zero(&tail)?;
    let (_, j_head) = jacobian_at_zero(&head)?;
    let scale = j_tail.amax();
    let mirror_dev_2dof = (j_head - mirrored(&j_tail)).amax() / scale;
    // (5.41): central differences of the closed-form mean at v₀ (printed geometry = head).
    let saw = Sawtooth::balanced(&tail)?;
    let v0 = crate::mfi::sawtooth::v0();
    let saw_mean = |v: &SVector<f64, 6>| {
        let (l, r) = SawParams::split(v);
        saw.mean_closed_form(&l, &r)
    };
    let saw_head = crate::numerics::differences::central_jacobian_of(saw_mean, &v0, 1e-5);
    let saw_tail = mirrored(&saw_head);
    // (5.52): the PWM wing's exact Jacobian at its v₀ (printed geometry = head).
    let pwm = PwmInsect::blowfly()?;
    let pwm_head = jacobian_at_v0(&pwm)?;
    let pwm_tail = mirrored(&pwm_head);
    let maps = [
        ("(5.17)", printed_w(), w_tail, w_head),
        ("(5.41)", saw.printed_linearization(), saw_tail, saw_head),
        ("(5.52)", printed_map(), pwm_tail, pwm_head),
    ];
    let mut e = Evidence::new(
        "sec-5.4/stroke-convention-maps",
        "no one stroke convention reproduces the printed signs of all three maps: (5.17) needs φ measured toward the tail, (5.41) and (5.52) toward the head (the geometry of (5.36)–(5.37)); the thesis changes convention between §5.1 and §5.4",
    )
    .reading("a printed non-zero sign holds when the derived entry has it; fails when the derived entry has the other sign and is ≥ 0.2 of its row's largest (E10's 'negligible'); otherwise it is too small to sign. (5.17): the fitted W (200 samples); (5.41): the closed-form mean differenced at v₀ = (½, ½, 0, …); (5.52): the exact PWM Jacobian at its v₀; the tail reading of the 1-DOF wings is the mirror x → −x of the printed geometry (rows f_x, τ_y, τ_z change sign)")
    .figure_with_floor("2-DOF wing: max |J_head − mirror(J_tail)| / max |J| at v = 0", mirror_dev_2dof, 1e-9);
    let mut fails = Vec::new();
    for (name, printed, t, h) in maps {
        let (ct, ch) = (sign_counts(&printed, &t), sign_counts(&printed, &h));
        for (conv, c) in [("tail", ct), ("head", ch)] {
            e = e
                .figure_with_floor(
                    format!("{name} printed signs that hold (φ toward the {conv})"),
                    c[0] as f64,
                    0.0,
                )
                .figure_with_floor(
                    format!("{name} printed signs that fail (φ toward the {conv})"),
                    c[1] as f64,
                    0.0,
                )
                .figure_with_floor(
                    format!("{name} printed signs too small to sign (φ toward the {conv})"),
                    c[2] as f64,
                    0.0,
                );
        }
        fails.push((ct[1] as f64, ch[1] as f64));
    }
    let (f517, f541, f552) = (fails[0], fails[1], fails[2]);
    Ok(e
        .at_most(
            "the 2-DOF wing's change of reading is the mirror x → −x too: |J_head − mirror(J_tail)| ≤ 1e-9 max |J|",
            "the reflection argument of the module docs (the same kinematics, reflected geometry): round-off",
            mirror_dev_2dof,
            1e-9,
        )
        .demonstration()
        .above(
            "(5.17): more printed signs fail toward the head than toward the tail",
            "E10: the tail reading is the one (5.17) needs",
            f517.1 - f517.0,
            0.0,
        )
        .demonstration()
        .above(
            "(5.41): more printed signs fail toward the tail than toward the head",
            "(5.36)–(5.37) print the head-ward positions",
            f541.0 - f541.1,
            0.0,
        )
        .demonstration()
        .above(
            "(5.52): more printed signs fail toward the tail than toward the head",
            "(5.52) is derived from (5.36)–(5.37)",
            f552.0 - f552.1,
            0.0,
        )
        .demonstration()
        .erratum("E51"))
}
