//! The contact model with a drive train (issue 4 §2: motor, load and their
//! torsional couplings) on seed 002's rig, against the 8-DOF lumped model of
//! the same scene (seed 002's models 2–3), whose parameters it takes by
//! construction; and the scene elements it still refuses, by name.

mod common;

use std::path::{Path, PathBuf};

use geartwin::contact::{simulate_contact, ContactError, ContactModel, ContactOptions, ContactRun, ContactRunOptions};
use geartwin::lumped::{
    modes, simulate, static_equilibrium, InitialState, Lumped8, LumpedModel, SimOptions, Simulation, StaticOptions,
};
use geartwin::scene::{self, Rig};
use geartwin::signal::spectrum::{amplitude_spectrum, Window};
use geartwin::stiffness::TvmsOptions;

/// Seed 002's mesh frequency, Hz: 36 teeth at 55.55 Hz.
const MESH_HZ: f64 = 36.0 * 55.55;
/// Model sample rate, Hz: 80 samples per mesh period, so that every mesh
/// harmonic and the record of whole mesh periods fall on DFT bins.
const FS: f64 = 80.0 * MESH_HZ;

fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name)
}

fn contact_run(rig: &Rig, corner: bool, opts: &ContactRunOptions) -> (ContactModel, ContactRun) {
    let options = ContactOptions {
        corner_contact: corner,
        ..ContactOptions::default()
    };
    let model = ContactModel::from_rig(rig, "main", options).unwrap();
    let run = simulate_contact(&model, opts, &mut |_| {}).unwrap();
    (model, run)
}

/// Lumped8 with conjugate contact only, as the contact runs here.
fn lumped8(rig: &Rig) -> Lumped8 {
    let mut l8 = Lumped8::from_rig(rig, "main", &TvmsOptions::default()).unwrap();
    l8.pair.mesh.set_corner_contact(false);
    l8
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Amplitude of the mesh harmonic `k` of `x`: the rectangular-window bin of
/// `geartwin::signal::spectrum` (exact for a line on a bin: the records span
/// whole mesh periods) and whether it is the largest of its two neighbours.
fn mesh_harmonic(x: &[f64], k: u32) -> (f64, bool) {
    let spec = amplitude_spectrum(x, FS, Window::Rectangular).unwrap();
    let i = spec.nearest_bin(k as f64 * MESH_HZ).unwrap();
    let a = spec.amplitude[i];
    (a, a > spec.amplitude[i - 1] && a > spec.amplitude[i + 1])
}

/// The Hann-windowed peak of `x` within ±`span` (relative) of `f0_hz`, on a
/// 0.01 Hz grid: (frequency, amplitude).
fn peak_near(x: &[f64], f0_hz: f64, span: f64) -> (f64, f64) {
    common::hann_peak(x, FS, f0_hz * (1.0 - span), f0_hz * (1.0 + span), 0.01)
}

#[test]
fn seed002_contact_with_motor_and_load_matches_lumped8() {
    let rig = scene::load(&scene_path("seed002_mohammed.urdf")).unwrap();
    // 200 mesh periods after 0.1 s of settling (the couplings are overdamped,
    // ζ = c ω / 2k ≈ 2: their slow root decays with k/c = 1 ms; the mesh mode
    // at ζ 0.07 within a few ms).
    let duration = 200.0 / MESH_HZ;
    let opts = ContactRunOptions {
        motion_rate_hz: 0.0,
        ..ContactRunOptions::new(duration, FS)
    };
    let (model, conj) = contact_run(&rig, false, &opts);
    let train = model.drive_train.as_ref().expect("seed 002 has a motor and a load");
    assert_eq!(train.links, ("motor".to_string(), "load".to_string()));
    // Identical parameters by construction: the rotors and couplings are the
    // 8-DOF model's (scene: 0.0021 and 0.0105 kg·m², 1e4 N·m/rad, 10 N·m·s/rad).
    let l8 = lumped8(&rig);
    assert_eq!(train.lumped.params, l8.params);
    assert_eq!(conj.simulation.final_state.len(), 16);
    let lumped = simulate(&l8, &SimOptions::new(duration, FS)).unwrap();
    let dte = |s: &Simulation| mean(s.channel("dte").unwrap());
    let (d_l, d_c) = (dte(&lumped), dte(&conj.simulation));
    eprintln!("mean DTE: contact (conjugate) {d_c:e} m, lumped8 {d_l:e} m");
    // Issue 4: mean DTE within 1 % with identical parameters (conjugate
    // contact: both models share the stiffness law).
    assert!(
        (d_c / d_l - 1.0).abs() < 0.01,
        "mean DTE contact {d_c:e} vs lumped8 {d_l:e}"
    );
    // The drive train carries the torque through the couplings: the rotors'
    // statics give k_1 (θ_m − θ_p) = T_p = 50 N·m and k_2 (θ_l − θ_g) = T_g
    // (k = 1e4 N·m/rad: 5 and 12.5 mrad), within 2 % (measured 1.2 % and
    // 0.1 % off in both time models, at one instant: the twists' vibration,
    // the mesh friction and the governor's regulating torque on the rotors
    // are not in the statics; not separated here). The final states, lumped8's
    // (q, q̇), at the same instant of the mesh cycle: the twists within 0.5 %
    // (measured 0.06 % and 0.02 %).
    let (qc, ql) = (&conj.simulation.final_state, &lumped.final_state);
    for (rotor, gear, statics) in [(6, 2, 50.0 / 1e4), (7, 5, l8.pair.gear_torque_nm / 1e4)] {
        let (tc, tl) = (qc[rotor] - qc[gear], ql[rotor] - ql[gear]);
        eprintln!("coupling twist: contact {tc:e}, lumped8 {tl:e}, frictionless statics {statics:e} rad");
        assert!(
            (tc / tl - 1.0).abs() < 0.005,
            "coupling twist contact {tc:e} vs lumped8 {tl:e}"
        );
        assert!(
            (tc / statics - 1.0).abs() < 0.02,
            "coupling twist {tc:e} vs statics {statics:e}"
        );
    }
    // The mesh harmonics of the DTE at the same frequencies, and within issue
    // 4's 10 % of the lumped model where both share the tooth-force law. The
    // scene's friction (μ 0.06) is where the two laws part: the lumped models
    // reverse it at the nominal pitch point with nominal arms, the contact
    // model at the actual zero of the sliding speed with the contact points'
    // arms. Measured with it: harmonics 1–3 within 3 %, the 4th 13 % lower
    // and the 5th 9 % higher in the contact model; without it (below) all
    // five within 4 %.
    let (x_l, x_c) = (lumped.channel("dte").unwrap(), conj.simulation.channel("dte").unwrap());
    for k in 1..=5 {
        let ((a_l, _), (a_c, _)) = (mesh_harmonic(x_l, k), mesh_harmonic(x_c, k));
        eprintln!("DTE harmonic {k} (μ 0.06): contact {a_c:e}, lumped8 {a_l:e} m");
        if k <= 3 {
            assert!(
                (a_c / a_l - 1.0).abs() < 0.10,
                "harmonic {k}: contact {a_c:e} vs lumped8 {a_l:e}"
            );
        }
    }
    let frictionless = common::scene_variant(
        "seed002_mohammed.urdf",
        "seed002_frictionless",
        &[(r#"friction_coefficient="0.06""#, r#"friction_coefficient="0""#)],
    );
    let (_, conj) = contact_run(&frictionless, false, &opts);
    let lumped = simulate(&lumped8(&frictionless), &SimOptions::new(duration, FS)).unwrap();
    let (x_l, x_c) = (lumped.channel("dte").unwrap(), conj.simulation.channel("dte").unwrap());
    for k in 1..=5 {
        let ((a_l, peak_l), (a_c, peak_c)) = (mesh_harmonic(x_l, k), mesh_harmonic(x_c, k));
        eprintln!("DTE harmonic {k} (no friction): contact {a_c:e}, lumped8 {a_l:e} m");
        assert!(
            (a_c / a_l - 1.0).abs() < 0.10,
            "harmonic {k} without friction: contact {a_c:e} vs lumped8 {a_l:e}"
        );
        // At the same frequencies: the k f_m bin is a local maximum in both.
        assert!(
            peak_l && peak_c,
            "harmonic {k} not a peak (lumped8 {peak_l}, contact {peak_c})"
        );
    }
}

#[test]
fn seed002_contact_rings_at_lumped8s_torsional_natural_frequencies() {
    // The scene's couplings (10 N·m·s/rad) are overdamped (ζ ≈ 2), so no mode
    // rings; with 1000× less coupling damping (ζ ≈ 0.002) the free vibration
    // after a kick on the motor and the load shows the drive train's torsional
    // modes in the DTE (the pair's inertial load through the mesh).
    let rig = common::scene_variant(
        "seed002_mohammed.urdf",
        "seed002_light_couplings",
        &[(
            r#"torsional_damping="10 N*m*s/rad""#,
            r#"torsional_damping="0.01 N*m*s/rad""#,
        )],
    );
    let l8 = lumped8(&rig);
    let m = modes(&l8).unwrap();
    // lumped8's elastic modes below the mesh frequency: the two torsional
    // modes of the drive train (the bearings' lateral modes lie above 2.9 kHz,
    // the mesh mode above 5 kHz).
    let torsional: Vec<f64> = m
        .elastic_frequencies_hz()
        .into_iter()
        .filter(|f| *f < MESH_HZ)
        .collect();
    eprintln!("lumped8 modes {:?} Hz", m.frequencies_hz);
    assert_eq!(torsional.len(), 2, "modes {:?}", m.frequencies_hz);
    let mass = l8.mass_matrix();
    for (i, f) in m.frequencies_hz.iter().enumerate() {
        if *f > 0.0 && *f < MESH_HZ {
            let energy = |dofs: &[usize]| {
                dofs.iter()
                    .map(|&j| mass[(j, j)] * m.shapes[(j, i)].powi(2))
                    .sum::<f64>()
            };
            let share = energy(&[2, 5, 6, 7]) / energy(&[0, 1, 2, 3, 4, 5, 6, 7]);
            // Torsional: the rotations carry > 99 % of the kinetic energy
            // (measured 100.00 % and 99.89 %).
            assert!(
                share > 0.99,
                "mode {f:.2} Hz: rotations' share of the kinetic energy {share}"
            );
        }
    }
    // 0.25 s of free vibration (resolution 1/T = 4 Hz; ζ 0.002 at ~300 Hz
    // decays in 1/(ζω) ≈ 0.27 s), no settling, kick 1 rad/s on both rotors.
    let duration = 500.0 / MESH_HZ;
    let kick = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0];
    let opts = ContactRunOptions {
        settle_s: 0.0,
        motion_rate_hz: 0.0,
        start_rate_offset: kick,
        ..ContactRunOptions::new(duration, FS)
    };
    let (_, run) = contact_run(&rig, false, &opts);
    let mut start = static_equilibrium(&l8, &StaticOptions::default()).unwrap().state;
    for (s, k) in start[8..].iter_mut().zip(kick) {
        *s += k;
    }
    let lumped = simulate(
        &l8,
        &SimOptions {
            settle_s: 0.0,
            initial: InitialState::Given(start),
            ..SimOptions::new(duration, FS)
        },
    )
    .unwrap();
    let (x_c, x_l) = (run.simulation.channel("dte").unwrap(), lumped.channel("dte").unwrap());
    for f in torsional {
        let ((p_c, a_c), (p_l, a_l)) = (peak_near(x_c, f, 0.1), peak_near(x_l, f, 0.1));
        eprintln!(
            "torsional mode {f:.2} Hz (lumped8 eigen): contact {p_c:.2} Hz ({a_c:e} m), lumped8 {p_l:.2} Hz ({a_l:e} m)"
        );
        // Same parameters and, with conjugate contact, the same stiffness law:
        // the two time models ring at one frequency (measured within 0.1 Hz),
        // asserted within 0.1 %, and with one amplitude within issue 4's 10 %
        // (measured 0.3 % and 0.1 %).
        assert!((p_c / p_l - 1.0).abs() < 1e-3, "contact {p_c} Hz vs lumped8 {p_l} Hz");
        assert!(
            (a_c / a_l - 1.0).abs() < 0.10,
            "amplitude contact {a_c:e} vs lumped8 {a_l:e}"
        );
        // Against the eigen-analysis (undamped, frictionless, at the mean mesh
        // stiffness): within 0.5 %. Measured −0.25 % at 682 Hz in both time
        // models: −0.16 % from the mesh friction (lumped8 without it: 681.86 Hz)
        // and the rest from the stiffness varying over the mesh cycle; the
        // windowed DFT's own error on a lightly damped line is ≪ 1/T = 4 Hz.
        assert!((p_c / f - 1.0).abs() < 5e-3, "contact peak {p_c} Hz vs eigen {f} Hz");
    }
}
#[test]
fn rigs_without_a_drive_train_keep_lumped6s_parameters() {
    // Rig A: the drive on the gears' links; the contact model's parameters are
    // lumped6's, no rotors (tests/contact_rig_a.rs checks its runs).
    let rig = scene::load(&scene_path("rig_a.urdf")).unwrap();
    let model = ContactModel::from_rig(&rig, "main", ContactOptions::default()).unwrap();
    assert!(model.drive_train.is_none());
}

fn scene_error(rig: &Rig) -> String {
    match ContactModel::from_rig(rig, "main", ContactOptions::default()) {
        Err(ContactError::Scene(_, what)) => what,
        Err(e) => panic!("not a scene error: {e}"),
        Ok(_) => panic!("the contact model took it"),
    }
}

#[test]
fn what_the_contact_model_cannot_take_is_refused_by_name() {
    // A coupling with the drive on the gears' links: no rotor to put it on.
    let coupled = common::scene_variant(
        "rig_a.urdf",
        "rig_a_stray_coupling",
        &[(
            "    <drive ",
            r#"    <coupling name="stray" from="pinion" to="gear" torsional_stiffness="1e4 N*m/rad" torsional_damping="1 N*m*s/rad"/>
    <drive "#,
        )],
    );
    let what = scene_error(&coupled);
    assert!(what.contains("`stray`"), "{what}");
}
