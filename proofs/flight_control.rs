//! **§5.2, hovering** (5.19)–(5.23): the averaged model linearized at hover is
//! controllable; `K_h` by LQR stabilizes it; the exact, flapping insect under
//! `u = g₀(t) + G(t)K_h x` converges to an exponentially stable periodic orbit near
//! hover whose pitch ripple is below 1° (Figure 5.5), as Theorem 4.3.1 predicts.

mod common;
use flapping_flight::evidence::round_sig;
use flapping_flight::mfi::scenario::HoverScenario;
use flapping_flight::theorems::flight_control;

#[test]
fn hover_designed_on_the_average_flies_on_the_exact_model() {
    let records = flight_control::checks().expect("checks run");
    common::assert_and_snapshot("flight_control", &records);
}

#[test]
fn hover_gain_and_closed_loop_eigenvalues_golden() {
    let d = HoverScenario::blowfly().unwrap().design;
    let k: Vec<Vec<String>> = (0..6)
        .map(|i| (0..12).map(|j| round_sig(d.k[(i, j)], 3, 1e-3)).collect())
        .collect();
    let mut eig: Vec<(f64, f64)> = d
        .lqr
        .closed_loop
        .iter()
        .map(|z| (z.re, z.im.abs()))
        .collect();
    eig.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    eig.dedup_by(|a, b| {
        (a.0 - b.0).abs() < 1e-9 * a.0.abs().max(1.0)
            && (a.1 - b.1).abs() < 1e-9 * a.1.abs().max(1.0)
    });
    let eig: Vec<String> = eig
        .iter()
        .map(|(re, im)| format!("{} ± {}i", round_sig(*re, 3, 1e-6), round_sig(*im, 3, 1e-6)))
        .collect();
    insta::with_settings!({snapshot_path => "../golden", prepend_module_to_snapshot => false, omit_expression => true}, {
        insta::assert_yaml_snapshot!("eq_5_22_hover_gain", (k, eig));
    });
}

#[test]
fn hover_orbit_floquet_multipliers_golden() {
    // The exact hover loop's orbit (Figure 5.5): its twelve Floquet multipliers by modulus
    // (3 digits; below 1e-3 shown as a floor: the fast modes decay within a wingbeat),
    // beside e^{λT} of the averaged closed loop's eigenvalues, which Theorem 4.3.1 says
    // they approach as T → 0.
    use flapping_flight::mfi::body::flapping_shooting;
    use flapping_flight::numerics::periodic_orbit::find_periodic_orbit;
    let s = HoverScenario::blowfly().unwrap();
    let (m, d, lp) = (s.morphology, &s.design, s.hover_loop());
    let orbit =
        find_periodic_orbit(&lp, &nalgebra::SVector::zeros(), &flapping_shooting()).unwrap();
    let sorted = |mut v: Vec<f64>| {
        v.sort_by(|a, b| b.total_cmp(a));
        v.into_iter()
            .map(|x| round_sig(x, 3, 1e-3))
            .collect::<Vec<_>>()
    };
    let exact = sorted(orbit.multipliers.iter().map(|z| z.norm()).collect());
    let averaged = sorted(
        d.lqr
            .closed_loop
            .iter()
            .map(|l| (l.re * m.period()).exp())
            .collect(),
    );
    insta::with_settings!({snapshot_path => "../golden", prepend_module_to_snapshot => false, omit_expression => true}, {
        insta::assert_yaml_snapshot!("fig_5_5_floquet_multipliers", (exact, averaged));
    });
}
