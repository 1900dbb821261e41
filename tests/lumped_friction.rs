//! Tooth friction in the 6-DOF model (seed 000 §1: F_f = f F_p across the LOA,
//! reversing at the pitch point): it dissipates power, excites the x direction,
//! and with the load torque balanced on the mean loss the drive train keeps
//! its nominal speed.

use geartwin::lumped::{
    rig_a_mesh_spec, simulate, IntegratorChoice, Lumped6, Lumped6Params, MeshParams, SimOptions, StiffnessSource,
};
use geartwin::solve::Dopri5Options;
use geartwin::stiffness::{MeshStiffness, TvmsOptions};

/// Seed 002 Table 2's coefficient of friction.
const MU: f64 = 0.06;

fn rig_a_with_friction(mu: f64) -> Lumped6 {
    let mut p = Lumped6Params::rig_a();
    p.mesh = MeshParams {
        friction_coefficient: mu,
        ..MeshParams::default()
    };
    let ms = MeshStiffness::new(&rig_a_mesh_spec(), &TvmsOptions::default()).unwrap();
    Lumped6::new(p, StiffnessSource::Tvms(Box::new(ms))).unwrap()
}

#[test]
fn friction_lowers_the_balanced_load_torque() {
    let m = rig_a_with_friction(MU);
    let lossless = 40.0 * 84.0 / 23.0;
    let loss = 1.0 - m.gear_torque_nm / lossless;
    // Sliding loss of a spur mesh: ~μ π (1/z_p + 1/z_g) ε/… — about 1 % for μ = 0.06
    // and these tooth numbers (Niemann's estimate gives 1.1 %); the band [0.2 %, 3 %]
    // only asserts the order and the sign.
    assert!(loss > 0.002 && loss < 0.03, "loss {loss}");
}

#[test]
fn balanced_friction_keeps_the_nominal_speed() {
    let m = rig_a_with_friction(MU);
    let mut o = SimOptions::new(0.2, 25_600.0);
    o.settle_s = 0.1;
    o.integrator = IntegratorChoice::Dopri5(Dopri5Options {
        rtol: 1e-5,
        atol: 1e-11,
        ..Default::default()
    });
    let sim = simulate(&m, &o).unwrap();
    let y = &sim.final_state;
    // The rigid rotation's speed along the LOA, v_r = (I_p θ̇_p/R_bp − I_g θ̇_g/R_bg)/J
    // with J = I_p/R_bp² + I_g/R_bg² (m/s; the pitch-line speed is 4.07 m/s).
    // Unbalanced, the ~0.5 N·m friction loss would change it by ~5 m/s in 0.3 s;
    // balanced on the quasi-static loss but unregulated it drifts by ~0.08 m/s;
    // regulated, the mesh-frequency ripple of the friction torque (~0.01 m/s) remains.
    let (ip, ig, rbp, rbg) = (4.86e-5, 3.51e-3, m.mesh.pinion_base_radius_m, m.mesh.gear_base_radius_m);
    let j = ip / (rbp * rbp) + ig / (rbg * rbg);
    let v_r = (ip * y[8] / rbp - ig * y[11] / rbg) / j;
    assert!(v_r.abs() < 0.02, "rigid-rotation speed deviation {v_r} m/s");
    // Friction drives x: the pinion's x acceleration is no longer zero.
    let ax = sim.channel("acc_x").unwrap();
    let rms = (ax.iter().map(|v| v * v).sum::<f64>() / ax.len() as f64).sqrt();
    assert!(rms > 1.0, "acc_x rms {rms} m/s²");
}

#[test]
fn without_friction_x_stays_at_rest() {
    // Conjugate contact pushes along the line of action only; the extended
    // contact's tip corners push along normals tilted off it, and move x
    // (checked against the contact model in tests/contact_rig_a.rs).
    let mut m = rig_a_with_friction(0.0);
    m.mesh.set_corner_contact(false);
    let mut o = SimOptions::new(0.02, 25_600.0);
    o.settle_s = 0.0;
    let sim = simulate(&m, &o).unwrap();
    assert!(sim.channel("acc_x").unwrap().iter().all(|v| *v == 0.0));
    m.mesh.set_corner_contact(true);
    let sim = simulate(&m, &o).unwrap();
    assert!(sim.channel("acc_x").unwrap().iter().any(|v| *v != 0.0));
}
