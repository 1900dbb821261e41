//! The static transmission error of the mesh element
//! (`MeshCoupling::static_transmission_error_m`), the pinion turned against a
//! gear held fixed under rig A's 40 N·m:
//! - with conjugate contact it is the TVMS module's loaded contact
//!   (`MeshStiffness::loaded_contact`, Σ k_i (δ + e_i) = T / r_bp), an
//!   independent computation of the same law;
//! - with the tip-corner contact its mean over the mesh period is the mean of
//!   lumped6's dynamic transmission error at the drive's speed on supports
//!   made 1000× stiffer (1e11 N/m), where the approach is the teeth's
//!   rotation as in the static definition (on rig A's 1e8 N/m supports the
//!   pinion centre moves 18.5 µm along the line of action, which a corner's
//!   tilted normal weighs by n_y rather than by its lever: the mean DTE is
//!   then 5.545 µm against 5.518 µm static); it is lower than the conjugate
//!   one (the corner pairs share the load).

use std::path::Path;

use geartwin::lumped::{simulate, IntegratorChoice, Lumped6, MeshCoupling, SimOptions, StiffnessSource};
use geartwin::scene;
use geartwin::solve::Dopri5Options;
use geartwin::stiffness::{MeshStiffness, TvmsOptions};

/// The mesh element reads each pair's stiffness from its C¹ resampling of the
/// tooth tables (`pair_table`, monotone cubic Hermite on a 4× finer grid),
/// the TVMS module from the tables' linear interpolation: they differ by
/// up to 8.3e-7 of the static TE (measured over 97 angles; the bisection
/// itself ends at 1e-15 m).
const CONJUGATE_REL: f64 = 1e-5;
/// The dynamic mean against the static one: lumped6's mean DTE over whole mesh
/// periods differs from the static mean by the mean of the mesh's nonlinear
/// (pair switching) response and what is left of the supports' translation,
/// measured 0.05 % (5.520 against 5.518 µm); 0.1 % allowed (the corners move
/// the mean by 7.8 %).
const DYNAMIC_MEAN_REL: f64 = 1e-3;

fn rig_a() -> scene::Rig {
    scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf")).unwrap()
}

fn coupling(ms: &MeshStiffness, corners: bool) -> MeshCoupling {
    let mut c = MeshCoupling::new(StiffnessSource::Tvms(Box::new(ms.clone())), 0.07, 1.0, 0.0, None, 188.5);
    c.set_corner_contact(corners);
    c
}

#[test]
fn conjugate_static_te_is_the_tvms_loaded_contact() {
    let rig = rig_a();
    let ms = MeshStiffness::new(&rig.mesh("main").unwrap().spec, &TvmsOptions::default()).unwrap();
    let torque = rig.drive().torque_n_m;
    let force = torque / ms.geometry.pinion.base_radius_m;
    let c = coupling(&ms, false);
    let period = ms.geometry.mesh_period_rad();
    let mut worst: f64 = 0.0;
    for i in 0..97 {
        let phi = (i as f64 + 0.37) / 97.0 * period;
        let (mut scratch, mut pairs) = (Vec::new(), Vec::new());
        ms.pairs_at(phi, &mut scratch, &mut pairs);
        let expected = MeshStiffness::loaded_contact(&pairs, force)
            .transmission_error_m
            .unwrap();
        let got = c.static_transmission_error_m(phi, torque).unwrap();
        let rel = (got / expected - 1.0).abs();
        worst = worst.max(rel);
        assert!(rel < CONJUGATE_REL, "φ {phi}: {got:e} against {expected:e}");
    }
    println!("largest relative difference {worst:e}");
}

#[test]
fn tip_corner_static_te_is_the_mean_of_lumped6s_dte() {
    let rig = rig_a();
    let ms = MeshStiffness::new(&rig.mesh("main").unwrap().spec, &TvmsOptions::default()).unwrap();
    let torque = rig.drive().torque_n_m;
    let period = ms.geometry.mesh_period_rad();
    let n = 2000;
    let mean = |c: &MeshCoupling| -> f64 {
        (0..n)
            .map(|i| {
                c.static_transmission_error_m((i as f64 + 0.5) / n as f64 * period, torque)
                    .unwrap()
            })
            .sum::<f64>()
            / n as f64
    };
    let (conjugate, corners) = (mean(&coupling(&ms, false)), mean(&coupling(&ms, true)));
    assert!(corners < conjugate, "corners {corners:e}, conjugate {conjugate:e}");

    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf");
    let text = std::fs::read_to_string(&path).unwrap();
    let stiff_text = text.replace("kx=\"1e8 N/m\" ky=\"1e8 N/m\"", "kx=\"1e11 N/m\" ky=\"1e11 N/m\"");
    assert_eq!(
        stiff_text.matches("1e11 N/m").count(),
        4,
        "rig A's two bearings at 1e8 N/m"
    );
    let stiff = scene::load_str(&stiff_text, &path).unwrap();
    let m = Lumped6::from_rig(&stiff, "main", &TvmsOptions::default()).unwrap();
    let omega = m.params.operating.pinion_speed_rad_s;
    // Whole mesh periods at the drive's speed, after the settling.
    let mesh_hz = omega / period;
    let fs = 64.0 * mesh_hz;
    let mut o = SimOptions::new(40.0 / mesh_hz, fs);
    o.integrator = IntegratorChoice::Dopri5(Dopri5Options::default());
    let sim = simulate(&m, &o).unwrap();
    let dte = sim.channel("dte").unwrap();
    let dynamic = dte.iter().sum::<f64>() / dte.len() as f64;
    println!("static mean: conjugate {conjugate:e}, tip-corner {corners:e}; lumped6 mean DTE {dynamic:e}");
    assert!(
        (dynamic / corners - 1.0).abs() < DYNAMIC_MEAN_REL,
        "lumped6 mean DTE {dynamic:e} against the static {corners:e} (conjugate {conjugate:e})"
    );
}
