//! (5.40)–(5.44): the sawtooth wing's linearization against the printed (5.41), the
//! right inverse `B†` of (5.42), and the virtual inputs (5.43)–(5.44).

use super::wings;
use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::morphology::Morphology;
use crate::mfi::sawtooth::Sawtooth;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Error of a central difference with h = 1e-5 of the 16-node quadrature mean, in units
/// of f₀ (τ₀): round-off ε/h ≈ 2e-11 (the printed zeros are exactly 0 at v₀, f_z is
/// quadratic in κ), with a factor 5.
const SAW_FD_ERROR: f64 = 1e-10;
const SAW_FD_SOURCE: &str =
    "central differences h = 1e-5 of the quadrature mean: round-off ε/h ≈ 2e-11, factor 5";

/// (5.40)–(5.41) against central differences of the quadrature mean, and (5.42)'s
/// right inverse `B†` with `BB† = I`.
pub fn linearization() -> Result<Vec<Evidence>, Error> {
    use nalgebra::{DMatrix, DVector, SVector};
    let m = Morphology::blowfly()?;
    let s = Sawtooth::balanced(&m)?;
    let v0 = crate::mfi::sawtooth::v0();
    let mean = |v: &SVector<f64, 6>| {
        let (l, r) = wings(v);
        // 16 nodes is within MAX_GAUSS_NODES, the only error: it cannot fail here (a NaN
        // would fail the check rather than hide).
        s.mean_by_quadrature(&l, &r, 16)
            .unwrap_or_else(|_| SVector::repeat(f64::NAN))
    };
    let j = crate::numerics::differences::central_jacobian_of(mean, &v0, 1e-5);
    let (a0, t, fa) = (s.a0, s.period, s.force_constant);
    let f0 = 32.0 * fa * a0 * a0 / (t * t);
    let tau0 = 32.0 * fa * s.arm * a0.powi(3) / (t * t);
    let p = s.printed_linearization();
    // Sparsity: entries above 1e-9 of their row's scale.
    let unit = |i: usize| if i < 3 { m.f0() } else { m.f0() * s.arm };
    let (mut zeros_max, mut nonzeros_min, mut worst_rel) = (0.0f64, f64::INFINITY, 0.0f64);
    let mut e = Evidence::new(
        "eq-5.41/linearization",
        "the Jacobian of the sawtooth mean wrench at v₀ = (½, ½, 0, 0, 0, 0) has the sparsity of (5.41); its entries (finite differences of the quadrature) against the printed ones",
    )
    .erratum("E12");
    let names = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];
    let params = ["ρ_l", "ρ_r", "κ_l", "κ_r", "γ_l", "γ_r"];
    for i in 0..6 {
        for c in 0..6 {
            let (jv, pv) = (j[(i, c)] / unit(i), p[(i, c)] / unit(i));
            if pv == 0.0 {
                zeros_max = zeros_max.max(jv.abs());
            } else {
                nonzeros_min = nonzeros_min.min(jv.abs());
            }
            if pv != 0.0 {
                e = e
                    .figure(format!("J[{},{}] measured", names[i], params[c]), jv)
                    .figure(format!("J[{},{}] printed", names[i], params[c]), pv);
                worst_rel = worst_rel.max((jv - pv).abs() / pv.abs());
            }
        }
    }
    let e = e
        .figure("max relative deviation of the printed entries", worst_rel)
        .figure("max |J| where (5.41) prints 0 (units)", zeros_max)
        .figure(
            "min |J| where (5.41) prints a non-zero (units)",
            nonzeros_min,
        )
        .at_most(
            "the printed zeros of (5.41) are zero: |J| ≤ 1e-7",
            "the structure the text argues from",
            zeros_max,
            1e-7,
        )
        .error(SAW_FD_ERROR, SAW_FD_SOURCE)
        .above(
            "the ten printed non-zeros are non-zero: |J| > 1e-7",
            "the structure the text argues from",
            nonzeros_min,
            1e-7,
        )
        .error(SAW_FD_ERROR, SAW_FD_SOURCE)
        .below(
            "f_z/κ equals f₀ (to 1e-6)",
            "the one entry (5.38) gets right",
            ((j[(2, 2)] - f0) / f0).abs(),
            1e-6,
        )
        .error(SAW_FD_ERROR, SAW_FD_SOURCE);
    // (5.42): w = B v (order ν = (ρ_l, κ_l, γ_l, ρ_r, κ_r, γ_r)); B† = Bᵀ(BBᵀ)⁻¹, not (BᵀB)⁻¹Bᵀ.
    let sa = crate::mfi::sawtooth::sinc(a0 / 4.0);
    let b = DMatrix::from_row_slice(
        5,
        6,
        &[
            -sa, 0.0, 0.0, -sa, 0.0, 0.0, //
            0.0, 1.0, 0.0, 0.0, 1.0, 0.0, //
            0.0, -sa, 0.0, 0.0, sa, 0.0, //
            0.0, 0.0, -sa, 0.0, 0.0, -sa, //
            1.0, 0.0, 0.0, -1.0, 0.0, 0.0,
        ],
    );
    let btb_rank = (b.transpose() * &b).rank(1e-12);
    let right = b.transpose()
        * (&b * b.transpose())
            .try_inverse()
            .unwrap_or_else(|| DMatrix::from_element(5, 5, f64::NAN));
    let bbd = (&b * &right - DMatrix::<f64>::identity(5, 5)).amax();
    let e2 = Evidence::new(
        "eq-5.42/pseudoinverse",
        "B (5.42) has a right inverse B† = Bᵀ(BBᵀ)⁻¹ with BB† = I; the printed (BᵀB)⁻¹Bᵀ does not exist (BᵀB is 6×6 of rank 5)",
    )
    .figure("rank of BᵀB", btb_rank as f64)
    .figure_with_floor("max |BB† − I|", bbd, 1e-15)
    .at_most("BB† = I to 1e-14", "round-off: the pseudoinverse is a right inverse by construction", bbd, 1e-14)
    .demonstration()
    .require("BᵀB is singular (rank 5)", "an erratum must be seen", btb_rank == 5)
    .demonstration()
    .erratum("E12");
    // (5.43)–(5.44): v = v₀ + B†w gives w̄ = w̄(v₀) + (f₀w₁, 0, f₀w₂, τ₀w₃, τ₀w₄, τ₀w₅) + O(|w|²)
    // when B is the Jacobian's rows in units (f₀, f₀, τ₀, τ₀, τ₀); the printed B leaves O(|w|).
    let rows = [0usize, 2, 3, 4, 5];
    let units = [f0, f0, tau0, tau0, tau0];
    let corrected = DMatrix::from_fn(5, 6, |i, c| j[(rows[i], c)] / units[i]);
    // The printed B is in the order ν = (ρ_l, κ_l, γ_l, ρ_r, κ_r, γ_r); v's index of each.
    let nu_to_v = [0usize, 2, 4, 1, 3, 5];
    let printed = DMatrix::from_fn(5, 6, |i, c| {
        let k = nu_to_v.iter().position(|&x| x == c).unwrap_or(0);
        b[(i, k)]
    });
    let w0 = mean(&v0);
    let mut rng = ChaCha8Rng::seed_from_u64(5_43);
    let dirs: Vec<DVector<f64>> = (0..5)
        .map(|_| {
            let u = DVector::from_fn(5, |_, _| rng.random_range(-1.0..1.0));
            let n = u.norm();
            u / n
        })
        .collect();
    let scales: Vec<f64> = (0..7).map(|k| 0.1 / 2f64.powi(k)).collect();
    let residuals = |bm: &DMatrix<f64>| -> Vec<f64> {
        let pinv = bm.transpose()
            * (bm * bm.transpose())
                .try_inverse()
                .unwrap_or_else(|| DMatrix::from_element(5, 5, f64::NAN));
        scales
            .iter()
            .map(|&sc| {
                dirs.iter()
                    .map(|u| {
                        let w = u * sc;
                        let dv = &pinv * &w;
                        let v = v0 + SVector::<f64, 6>::from_iterator(dv.iter().copied());
                        let pred = w0
                            + SVector::<f64, 6>::from([
                                f0 * w[0],
                                0.0,
                                f0 * w[1],
                                tau0 * w[2],
                                tau0 * w[3],
                                tau0 * w[4],
                            ]);
                        let d = mean(&v) - pred;
                        (0..6)
                            .map(|i| (d[i] / if i < 3 { f0 } else { tau0 }).abs())
                            .fold(0.0, f64::max)
                    })
                    .fold(0.0, f64::max)
            })
            .collect()
    };
    let (rc, rp) = (residuals(&corrected), residuals(&printed));
    let fit_p = crate::numerics::convergence::fit_power_law(&scales, &rp)?;
    let e3 = crate::theorems::generic::order_evidence(
        Evidence::new(
            "eq-5.43/virtual-inputs",
            "with B from the measured linearization, v = v₀ + B†w realizes the maps (5.43)–(5.44) — f̄ = f₀(w₁, 0, 1 + w₂), τ̄ = τ₀(w₃, w₄, w₅) — up to O(|w|²); with the printed B (5.42) the error is O(|w|)",
        ),
        "|w|",
        "max |w̄(v₀ + B†w) − ŵ(w)| in f₀, τ₀",
        &scales,
        &rc,
        2.0,
        "a linear map with the exact Jacobian leaves the quadratic remainder",
    )?
    .figure("fitted order with the printed B", fit_p.order)
    .figure("error with the printed B, |w| = 0.1", rp[0])
    .within(
        "printed B: |order − 1| ≤ 0.1",
        "the printed coefficients (sinc(A₀/4), signs) miss the linear term: an erratum must be seen (E12)", fit_p.order, 1.0, 0.1)
    .demonstration()
    .erratum("E12")
    .reading("5 seeded random unit directions in w, |w| from 0.1 down by halves; f₀ = 32AA₀²/T², τ₀ = 32ARr̂₂A₀³/T² as (5.41) defines them");
    Ok(vec![e, e2, e3])
}
