//! The physics `diagnose` adds to the lumped models, against closed forms:
//! mass unbalance (a rotating force on a spring–mass–damper) and the
//! prescribed speed profile (the tacho follows φ(t)).

use std::f64::consts::TAU;

use geartwin::lumped::{
    simulate, Lumped6, Lumped6Params, MassUnbalance, SimOptions, SpeedSchedule, StiffnessSource, UnbalancedBody,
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
