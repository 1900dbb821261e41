//! The physics `diagnose` adds to the lumped models, against closed forms:
//! mass unbalance (a rotating force on a spring–mass–damper) and the
//! prescribed speed profile (the tacho follows φ(t)).

use std::f64::consts::TAU;

use geartwin::lumped::{
    simulate, Lumped6, Lumped6Params, MassUnbalance, SimOptions, SpeedSchedule, StiffnessSource, UnbalanceForm,
    UnbalancedBody,
};
use geartwin::signal::order::tacho_pulse_times_s;

fn constant_mesh_model() -> Lumped6 {
    let src = StiffnessSource::Constant {
        stiffness_n_per_m: 3e8,
        pinion_base_radius_m: 0.0216,
        gear_base_radius_m: 0.0789,
    };
    Lumped6::new(Lumped6Params::rig_a(), src).unwrap()
}

/// Across the LOA (x) the frictionless pinion is a lone spring–mass–damper, so
/// an unbalance U turning at Ω drives it to |a_x| = Ω² U Ω² / |k − mΩ² + icΩ|
/// (Rao, Mechanical Vibrations, §3.11).
#[test]
fn pinion_unbalance_gives_the_closed_form_response_across_the_loa() {
    let mut m = constant_mesh_model();
    let u = 1e-3;
    m.unbalance.push(MassUnbalance {
        body: UnbalancedBody::Pinion,
        unbalance_kg_m: u,
        phase_rad: 0.7,
        form: UnbalanceForm::RotatingForce,
    });
    let p = Lumped6Params::rig_a();
    let w = p.operating.pinion_speed_rad_s;
    let opts = SimOptions {
        settle_s: 0.05,
        ..SimOptions::new(0.1, 51_200.0)
    };
    let sim = simulate(&m, &opts).unwrap();
    let ax = sim.channel("acc_x").unwrap();
    let peak = ax.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let (k, c, mass) = (1e8, 800.0, 0.22);
    let expected = w * w * u * w * w / ((k - mass * w * w).powi(2) + (c * w).powi(2)).sqrt();
    // 1 %: the transient (decay time 0.6 ms) is gone after 50 ms; sampling the
    // 30 Hz sine at 51.2 kHz misses its peak by less than 1e-5.
    assert!((peak / expected - 1.0).abs() < 0.01, "{peak} vs {expected}");
}

/// With the mesh stiffness constant nothing turns the pinion's torsion but
/// the unbalance itself, so the mass-centre form (Newton–Euler of the body,
/// `lumped::unbalance`) drives the pinion across the LOA as the rotating force
/// does: the same closed form |a_x| = Ω² U Ω² / |k − mΩ² + icΩ|.
#[test]
fn mass_centre_unbalance_matches_the_rotating_force_on_a_constant_mesh() {
    let p = Lumped6Params::rig_a();
    let w = p.operating.pinion_speed_rad_s;
    let opts = SimOptions {
        settle_s: 0.05,
        ..SimOptions::new(0.1, 51_200.0)
    };
    let u = 1e-3;
    let mut m = constant_mesh_model();
    m.unbalance.push(MassUnbalance {
        body: UnbalancedBody::Pinion,
        unbalance_kg_m: u,
        phase_rad: 0.7,
        form: UnbalanceForm::MassCentre,
    });
    let sim = simulate(&m, &opts).unwrap();
    let peak = sim.channel("acc_x").unwrap().iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let (k, c, mass) = (1e8, 800.0, 0.22);
    let expected = w * w * u * w * w / ((k - mass * w * w).powi(2) + (c * w).powi(2)).sqrt();
    // 1 %, as the rotating force's test above. The torsion the mass centre
    // adds, (s × F)/m, is second order in U: the supports' force F is along s.
    assert!((peak / expected - 1.0).abs() < 0.01, "{peak} vs {expected}");
}

/// With a speed schedule the tacho pulses where φ(t) = φ₀ + Ω t + a t²/2
/// crosses 2πk (k = 0 first: φ₀ < 0).
#[test]
fn tacho_follows_the_speed_schedule() {
    let mut m = constant_mesh_model();
    let a = 20.0;
    let phi0 = -1.0;
    m.set_speed_schedule(SpeedSchedule {
        angle_at_zero_rad: phi0,
        drift: [a, 0.0, 0.0, 0.0],
    });
    let fs = 25_600.0;
    let sim = simulate(&m, &SimOptions::new(0.3, fs)).unwrap();
    let pulses = tacho_pulse_times_s(sim.channel("tacho").unwrap(), fs);
    let w = Lumped6Params::rig_a().operating.pinion_speed_rad_s;
    assert!(pulses.len() >= 8);
    for (i, t) in pulses.iter().enumerate() {
        let k = i as f64;
        // Root of φ0 + w t + a t²/2 = 2πk.
        let root = (-w + (w * w + 2.0 * a * (TAU * k - phi0)).sqrt()) / a;
        // One sample: the pulse sits on the nearest sample; the static twist
        // θ_p (≈ 1e-4 rad) moves it by less than 1e-6 s.
        assert!((t - root).abs() <= 1.0 / fs, "pulse {i}: {t} vs {root}");
    }
}

/// The mass-centre unbalance's mesh sidebands against a model that is not
/// geartwin's: `tools/foreign_rig_a.py` (SciPy, ROSS 3.0's pair stiffness,
/// the rigid-disc equations written there on their own), 1 s noise-free at
/// 1800 rpm and 40 N·m, conjugate contact, U = 2e-5 kg·m on the pinion,
/// difference from the balanced run (session 10): acc_y 2.25 and 2.63 m/s² at
/// orders 91 and 93 (mesh harmonic 4 ± 1), acc_x 0.862 and 0.873 at 114 and
/// 116 (5 ± 1). The rotating force of the same U gives 0.031, 0.035, 0.015
/// and 0.015 there. 10 %: the two models' healthy mesh harmonics differ by up
/// to 7 % (README, "Recordings from a model that is not geartwin's").
#[test]
fn mass_centre_unbalance_sidebands_match_an_independent_model() {
    use geartwin::diagnose::effects::{Effect, Shaft};
    use geartwin::diagnose::model::{ModelChoice, ModelSpec};
    let rig = geartwin::scene::load(std::path::Path::new("scenes/rig_a.urdf")).unwrap();
    let mesh = rig.meshes()[0].spec.name.clone();
    let fs = 25_600.0;
    let run = |u: f64| {
        let mut spec = ModelSpec::nominal(&rig, &mesh, ModelChoice::Lumped6).unwrap();
        spec.set_corner_contact(false);
        if u > 0.0 {
            Effect::MassUnbalance {
                shaft: Shaft::Pinion,
                unbalance_kg_m: u,
                phase_rad: 120f64.to_radians(),
                form: UnbalanceForm::MassCentre,
            }
            .apply(&mut spec)
            .unwrap();
        }
        let s = spec.simulate(fs as usize, fs).unwrap();
        let channel = |name: &str| s.channels.iter().find(|c| c.0 == name).unwrap().1.clone();
        (channel("acc_x"), channel("acc_y"))
    };
    let (hx, hy) = run(0.0);
    let (ux, uy) = run(2e-5);
    // One-sided amplitude of the difference at pinion order k (30 Hz: 30 k
    // cycles in the 1 s run).
    let amplitude = |a: &[f64], b: &[f64], k: usize| {
        let n = a.len() as f64;
        let (mut re, mut im) = (0.0, 0.0);
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            let phase = TAU * (30 * k) as f64 * i as f64 / n;
            re += (x - y) * phase.cos();
            im -= (x - y) * phase.sin();
        }
        2.0 * re.hypot(im) / n
    };
    for (channel, a, b, k, foreign) in [
        ("acc_y", &uy, &hy, 91, 2.25),
        ("acc_y", &uy, &hy, 93, 2.63),
        ("acc_x", &ux, &hx, 114, 0.862),
        ("acc_x", &ux, &hx, 116, 0.873),
    ] {
        let got = amplitude(a, b, k);
        assert!(
            (got / foreign - 1.0).abs() < 0.10,
            "{channel} order {k}: {got:.3} m/s² against the foreign model's {foreign}"
        );
    }
}
