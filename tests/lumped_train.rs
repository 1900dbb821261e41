//! The multi-mesh train (`lumped::train`): against lumped6 and lumped8 on
//! one-pair scenes, against the torque balance and the torsional chain's
//! closed form on the two-stage SpectraQuest scene, and its spectrum's mesh
//! lines.

mod common;
#[path = "common/hertz.rs"]
mod hertz;

use std::f64::consts::{FRAC_PI_2, TAU};
use std::path::Path;

use geartwin::lumped::{
    modes, simulate, simulate_train_channels, static_equilibrium, IntegratorChoice, Lumped6, Lumped8, LumpedModel,
    LumpedTrain, SimOptions, StaticOptions, StiffnessSource,
};
use geartwin::scene::{self, Rig};
use geartwin::signal::spectrum::{amplitude_spectrum, Window};
use geartwin::solve::Dopri5Options;
use geartwin::stiffness::TvmsOptions;

/// Same physics assembled twice: frequencies agree to the eigensolver's
/// rounding (1e-6 relative is far above it, far below any modelling change).
const SAME_MODEL_REL: f64 = 1e-6;
/// Static forces from the converged equilibrium (iteration to 1e-12 of the
/// state): 1e-6 relative, as tests/lumped_rig_a.rs.
const STATIC_FORCE_REL: f64 = 1e-6;
/// Supports at 1e12 N/m, two in series with each mesh of 2.7e8 and 4.2e8 N/m, leave a
/// lateral compliance of order 1e-3 of the mesh's: the torsional
/// frequencies move by a few 1e-4 (measured 3.8e-4); 0.5 % (the issue's)
/// bounds it.
const TORSIONAL_CHAIN_REL: f64 = 5e-3;

fn load(file: &str) -> Rig {
    scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(file)).unwrap()
}

fn train(rig: &Rig) -> LumpedTrain {
    LumpedTrain::from_rig(rig, &TvmsOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn assert_same_frequencies(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: {a:?} vs {b:?}");
    let worst = a
        .iter()
        .zip(b)
        .map(|(fa, fb)| ((fa - fb) / fb).abs())
        .fold(0.0, f64::max);
    println!("{what}: {a:.2?} Hz, largest relative difference {worst:.1e}");
    for (fa, fb) in a.iter().zip(b) {
        // Source: the two models share every parameter; tolerance SAME_MODEL_REL.
        assert!((fa - fb).abs() <= SAME_MODEL_REL * fb, "{what}: {fa} Hz vs {fb} Hz");
    }
}

/// The base radius of a standard gear, r_b = m z cos α / 2 (ISO 21771), m.
fn base_radius_m(module_m: f64, teeth: f64) -> f64 {
    0.5 * module_m * teeth * 20f64.to_radians().cos()
}

#[test]
fn rig_a_train_has_lumped6_frequencies_and_mean_mesh_force() {
    let rig = load("rig_a.urdf");
    let t = train(&rig);
    let l6 = Lumped6::from_rig(&rig, "main", &TvmsOptions::default()).unwrap();
    let (ft, f6) = (modes(&t).unwrap(), modes(&l6).unwrap());
    assert_same_frequencies(&ft.elastic_frequencies_hz(), &f6.elastic_frequencies_hz(), "rig A");
    let s = static_equilibrium(&t, &StaticOptions::default()).unwrap();
    assert!(s.converged);
    let force = t.mesh_load(0, 0.0, &s.state).normal_n;
    println!("rig A static mesh force {force} N");
    // Source: the pinion's torque balance T_p = r_bp F (seed 000 §1); STATIC_FORCE_REL.
    let expected = 40.0 / base_radius_m(2e-3, 23.0);
    assert!(
        (force - expected).abs() <= STATIC_FORCE_REL * expected,
        "F {force} N vs {expected} N"
    );
}

/// Two assemblies of one model integrated at rtol 1e-6 in differently
/// rotated coordinates (the step control sees other components): their runs
/// agree to a few rtol of the signal with conjugate contact only. The
/// extended contact's corner pairs touch where δ reaches their rigid gap, a
/// kink in the force that no step is ended on (unlike the contact switches):
/// the step control alone resolves it, and the runs then agree to 1.0e-4 of
/// acc_y's rms (measured); 3e-4 bounds that.
const SAME_RUN_REL: f64 = 3e-4;

#[test]
fn rig_a_train_runs_as_lumped6() {
    let rig = load("rig_a.urdf");
    let t = train(&rig);
    let l6 = Lumped6::from_rig(&rig, "main", &TvmsOptions::default()).unwrap();
    let opts = SimOptions::new(0.02, 102_400.0);
    let (rt, r6) = (simulate(&t, &opts).unwrap(), simulate(&l6, &opts).unwrap());
    // The train's probes are its first mesh's in the LOA frame, as lumped6's.
    // (acc_x is zero in lumped6 without friction: it is measured on acc_y's scale.)
    for (name, scale_of) in [
        ("acc_x", "acc_y"),
        ("acc_y", "acc_y"),
        ("dte", "dte"),
        ("mesh_force", "mesh_force"),
    ] {
        let (a, b) = (rt.channel(name).unwrap(), r6.channel(name).unwrap());
        let scale = common::rms(r6.channel(scale_of).unwrap().iter().copied());
        let diff = common::rms(a.iter().zip(b).map(|(x, y)| x - y));
        println!("{name}: rms difference {diff:e} of {scale:e}");
        // Source: same physics; SAME_RUN_REL of the signal's rms.
        assert!(diff <= SAME_RUN_REL * scale, "{name}: rms difference {diff} of {scale}");
    }
}

/// Rig A's gear centre placed at the working pressure angle (20°) from the
/// pinion's, 107 mm away: the mesh's local frame is then the scene's, and
/// lumped6's line-of-action frame the train's scene frame, whatever the
/// supports' symmetry.
const RIG_A_ALIGNED: (&str, &str) = (
    "<origin xyz=\"0.107 0 0\"",
    "<origin xyz=\"0.1005471104240922 0.03659615533584655 0\"",
);

#[test]
fn rig_a_on_ball_bearings_train_matches_lumped6() {
    // Seed 001's ball bearings, the pinion's cage turning (tests/common/hertz.rs).
    let law = |b: &str| hertz::Law::Hertz((b == "pinion_bearing").then_some("18 mm"));
    let aligned = [(RIG_A_ALIGNED.0, RIG_A_ALIGNED.1.to_string())];
    let rig = hertz::with_bearings("rig_a.urdf", "rig_a_hertz_aligned", &law, &aligned);
    let t = train(&rig);
    let l6 = Lumped6::from_rig(&rig, "main", &TvmsOptions::default()).unwrap();
    for g in 0..2 {
        let (u, u6) = (t.ball_static(g).0, l6.ball_static_deflection_m(g));
        for k in 0..2 {
            // Source: one law under one load (F = T_p/r_bp along ŷ); SAME_MODEL_REL of the deflection.
            assert!(
                (u[k] - u6[k]).abs() <= SAME_MODEL_REL * u6[1].abs(),
                "shaft {g}: {u:?} vs {u6:?}"
            );
        }
    }
    let (ft, f6) = (modes(&t).unwrap(), modes(&l6).unwrap());
    assert_same_frequencies(
        &ft.elastic_frequencies_hz(),
        &f6.elastic_frequencies_hz(),
        "rig A on ball bearings",
    );
    let opts = SimOptions::new(0.02, 102_400.0);
    let (rt, r6) = (simulate(&t, &opts).unwrap(), simulate(&l6, &opts).unwrap());
    for name in ["acc_y", "mesh_force"] {
        let (a, b) = (rt.channel(name).unwrap(), r6.channel(name).unwrap());
        let (diff, scale) = (
            common::rms(a.iter().zip(b).map(|(x, y)| x - y)),
            common::rms(b.iter().copied()),
        );
        println!("rig A on ball bearings, {name}: rms difference {diff:e} of {scale:e}");
        // Source: same physics; SAME_RUN_REL of the signal's rms.
        assert!(diff <= SAME_RUN_REL * scale, "{name}: rms difference {diff} of {scale}");
    }
}

#[test]
fn seed002_train_has_lumped8_frequencies() {
    // Motor and load on couplings become rotors (θ alone); seed 002's
    // supports are isotropic, so the scene frame and the LOA frame agree.
    // The train refuses friction, which the linearisation leaves out anyway.
    let no_friction = [(" friction_coefficient=\"0.06\"", "")];
    let rig = common::scene_variant("seed002_mohammed.urdf", "seed002_no_friction", &no_friction);
    let t = train(&rig);
    assert_eq!(t.shaft_links(), ["motor", "pinion", "gear", "load"]);
    let l8 = Lumped8::from_rig(&rig, &rig.meshes()[0].spec.name, &TvmsOptions::default()).unwrap();
    let (ft, f8) = (modes(&t).unwrap(), modes(&l8).unwrap());
    assert_same_frequencies(&ft.elastic_frequencies_hz(), &f8.elastic_frequencies_hz(), "seed 002");
}

/// The line of action ŷ of a mesh in the scene frame: the centre line c
/// turned by s_p (90° − α_w) (module notes of `lumped::train`).
fn line_of_action(from: [f64; 2], to: [f64; 2], pinion_sense: f64) -> [f64; 2] {
    let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
    let a = dx.hypot(dy);
    let (s, c) = (pinion_sense * (FRAC_PI_2 - 20f64.to_radians())).sin_cos();
    [(c * dx - s * dy) / a, (s * dx + c * dy) / a]
}

#[test]
fn two_stage_static_mesh_forces_follow_the_torque_through_the_train() {
    let rig = load("spectraquest_gfd.urdf");
    let t = train(&rig);
    assert_eq!(t.shaft_links(), ["input_shaft", "intermediate_shaft", "output_shaft"]);
    // Source: the speed ratios 32/80 and (32/80)(48/64), senses alternating.
    let ratio = |l: &str| t.shaft_speed_ratio(l).unwrap();
    assert!((ratio("intermediate_shaft") + 0.4).abs() < 1e-12);
    assert!((ratio("output_shaft") - 0.3).abs() < 1e-12);
    let s = static_equilibrium(&t, &StaticOptions::default()).unwrap();
    assert!(s.converged);
    let (f1, f2) = (
        t.mesh_load(0, 0.0, &s.state).normal_n,
        t.mesh_load(1, 0.0, &s.state).normal_n,
    );
    // Source: torque balance of the input shaft (T_in = r_b1 F1) and of the
    // intermediate one (r_b80 F1 = r_b48 F2); STATIC_FORCE_REL.
    let (e1, e2) = (
        6.0 / base_radius_m(1.5e-3, 32.0),
        6.0 * 80.0 / 32.0 / base_radius_m(1.5e-3, 48.0),
    );
    println!("static mesh forces {f1} N and {f2} N against {e1} N and {e2} N");
    assert!((f1 - e1).abs() <= STATIC_FORCE_REL * e1, "stage 1: {f1} N vs {e1} N");
    assert!((f2 - e2).abs() <= STATIC_FORCE_REL * e2, "stage 2: {f2} N vs {e2} N");
    // The supports carry the mesh forces: −F ŷ on a pinion's shaft, +F ŷ on a
    // gear's, with ŷ from the scene's layout (input and output at the origin,
    // intermediate at x = 84 mm; stage 1's pinion turns +, stage 2's −).
    let (input, intermediate) = ([0.0, 0.0], [0.084, 0.0]);
    let (y1, y2) = (
        line_of_action(input, intermediate, 1.0),
        line_of_action(intermediate, input, -1.0),
    );
    let mesh_on = [
        [-f1 * y1[0], -f1 * y1[1]],
        [f1 * y1[0] - f2 * y2[0], f1 * y1[1] - f2 * y2[1]],
        [f2 * y2[0], f2 * y2[1]],
    ];
    for (i, m) in mesh_on.iter().enumerate() {
        let r = t.support_force_n(i, 0.0, &s.state);
        for k in 0..2 {
            // Source: equilibrium of each shaft's centre; STATIC_FORCE_REL of the larger mesh force.
            assert!(
                (r[k] + m[k]).abs() <= STATIC_FORCE_REL * e2,
                "shaft {i} axis {k}: support {} N, meshes {} N",
                r[k],
                m[k]
            );
        }
    }
}

#[test]
fn two_stage_torsional_chain_matches_its_closed_form() {
    let stiff = [
        ("kx=\"1e8 N/m\" ky=\"1e8 N/m\"", "kx=\"1e12 N/m\" ky=\"1e12 N/m\""),
        ("cx=\"800 N*s/m\"", "cx=\"0 N*s/m\""),
    ];
    let rig = common::scene_variant("spectraquest_gfd.urdf", "spectraquest_stiff", &stiff);
    let t = train(&rig);
    let (k1, k2) = (
        t.meshes()[0].coupling.mean_stiffness_n_per_m,
        t.meshes()[1].coupling.mean_stiffness_n_per_m,
    );
    // The scene's polar inertias (izz) and base radii of 32, 80, 48, 64 teeth.
    let (i1, i2, i3) = (5.952e-5, 2.8008e-3, 1.2967e-3);
    let [r1, r2, r3, r4] = [32.0, 80.0, 48.0, 64.0].map(|z| base_radius_m(1.5e-3, z));
    // In the mesh deflections u1 = r1 θ1 + r2 θ2, u2 = r3 θ2 + r4 θ3 (local
    // senses) the chain is ü = −A K u with A = J M⁻¹ Jᵀ, K = diag(k1, k2):
    // ω² are the roots of λ² − tr(AK) λ + det(AK) = 0.
    let (a11, a12, a22) = (r1 * r1 / i1 + r2 * r2 / i2, r2 * r3 / i2, r3 * r3 / i2 + r4 * r4 / i3);
    let (tr, det) = (a11 * k1 + a22 * k2, (a11 * a22 - a12 * a12) * k1 * k2);
    let disc = (tr * tr - 4.0 * det).sqrt();
    let closed = [(tr - disc) / 2.0, (tr + disc) / 2.0].map(|l: f64| l.sqrt() / TAU);
    let elastic = modes(&t).unwrap().elastic_frequencies_hz();
    println!(
        "torsional chain (k̄ {k1:.4e}, {k2:.4e} N/m): model {:.3?} Hz, closed form {closed:.3?} Hz",
        &elastic[..2]
    );
    for (f, e) in elastic.iter().zip(closed) {
        // Source: the closed form above; TORSIONAL_CHAIN_REL.
        assert!((f - e).abs() <= TORSIONAL_CHAIN_REL * e, "{f} Hz vs closed form {e} Hz");
    }
}

/// The default Dormand–Prince (rtol 1e-6) and RK4 at 8 steps per fast
/// sample against Dormand–Prince at rtol 1e-9: errors of a few 1e-6 of the
/// signal (measured ≤ 3.2e-6); 1e-4 bounds them, while a wrongly held contact
/// state would leave errors of the order of the TVMS ripple (~10 %).
const CONVERGED_REL: f64 = 1e-4;

#[test]
fn two_stage_run_converges_and_steps_onto_every_switch_of_both_meshes() {
    let rig = load("spectraquest_gfd.urdf");
    let t = train(&rig);
    let fast = 102_400.0;
    let run = |integrator: IntegratorChoice| {
        simulate(
            &t,
            &SimOptions {
                integrator,
                ..SimOptions::new(0.05, fast)
            },
        )
        .unwrap()
    };
    let dopri = |rtol: f64| {
        IntegratorChoice::Dopri5(Dopri5Options {
            rtol,
            atol: rtol * 1e-6,
            ..Dopri5Options::default()
        })
    };
    let reference = run(dopri(1e-9));
    let others = [
        run(dopri(1e-6)),
        run(IntegratorChoice::Rk4 {
            max_step_s: 1.0 / fast / 8.0,
        }),
    ];
    for name in [
        "train:a1",
        "train:a3",
        "train:a4",
        "train:mesh_force:stage1",
        "train:mesh_force:stage2",
    ] {
        let r = reference.channel(name).unwrap();
        let scale = common::rms(r.iter().copied());
        for o in &others {
            let diff = common::rms(o.channel(name).unwrap().iter().zip(r).map(|(a, b)| a - b));
            // Source: integrator convergence; CONVERGED_REL of the signal's rms.
            assert!(diff <= CONVERGED_REL * scale, "{name}: {diff} of {scale}");
        }
    }
    // Every mesh's switches (entry, pitch point, exit per mesh period) over the
    // 0.1 s of settling and the 0.05 s recorded (and the half sample before it):
    // Σ_m n_m z_p,m ρ_p,m f_in T, each mesh ±1 at the ends.
    let span = 0.1 + 0.05 + 0.5 / fast;
    let expected: f64 = t
        .meshes()
        .iter()
        .map(|m| {
            let per_period = m.coupling.switches.as_ref().unwrap().per_period() as f64;
            let StiffnessSource::Tvms(ms) = &m.coupling.stiffness else {
                panic!("a scene's mesh has a TVMS")
            };
            let teeth = ms.geometry.pinion.teeth as f64;
            per_period * teeth * m.pinion_speed_ratio * 30.0 * span
        })
        .sum();
    for r in std::iter::once(&reference).chain(&others) {
        let switches = r.stats.switches as f64;
        // Source: the count above; one switch per mesh at either end.
        assert!(
            (switches - expected).abs() <= 2.0,
            "{switches} switches, expected {expected}"
        );
    }
}

/// The frequencies (Hz) of the `count` largest local maxima of the
/// Hann-windowed amplitude spectrum of `x` (mean removed), and the bin width.
fn largest_lines(x: &[f64], fs: f64, count: usize) -> (Vec<f64>, f64) {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let centred: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let s = amplitude_spectrum(&centred, fs, Window::Hann).unwrap();
    let a = &s.amplitude;
    let mut peaks: Vec<usize> = (1..a.len() - 1)
        .filter(|&i| a[i] > a[i - 1] && a[i] >= a[i + 1])
        .collect();
    peaks.sort_by(|&i, &j| a[j].total_cmp(&a[i]));
    (peaks.iter().take(count).map(|&i| s.axis[i]).collect(), s.resolution)
}

/// Accelerometer lines checked against the mesh harmonics: the five largest.
/// (Rig A's lumped6 shows the same picture: its acc_y's largest lines are
/// 5, 9, 4, 8 and 6 × 690 Hz, the fundamental below 1 % of them; the ω² of
/// an acceleration and the modes at 1–6 kHz lift the harmonics.)
const ACCELERATION_LINES: usize = 5;

#[test]
fn two_stage_spectra_are_the_mesh_frequencies_and_their_harmonics() {
    // The scene with DTE probes on both meshes (the train writes every mesh's).
    let probes = "<probe name=\"sensor_1\"";
    let dte = "<probe name=\"dte_1\" type=\"dte\" mesh=\"stage1\" channels=\"dte1\"/>\n    \
               <probe name=\"dte_2\" type=\"dte\" mesh=\"stage2\" channels=\"dte2\"/>\n    \
               <probe name=\"sensor_1\"";
    let rig = common::scene_variant("spectraquest_gfd.urdf", "sq_dte", &[(probes, dte)]);
    let t = train(&rig);
    let fs = 12800.0;
    let started = std::time::Instant::now();
    let channels = simulate_train_channels(&t, &rig, (0.5 * fs) as usize, fs, 0.1).unwrap();
    println!(
        "0.5 s of the two-stage train at 12.8 kHz: {:.2} s wall",
        started.elapsed().as_secs_f64()
    );
    let names: Vec<&str> = channels.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["dte1", "dte2", "a1", "a2", "a3", "a4"]);
    assert!(channels.iter().all(|(_, x)| x.iter().all(|v| v.is_finite())));
    // Input 1800 rpm: mesh frequencies 32 × 30 = 960 Hz and 19.2 × 30 = 576 Hz.
    let (f1, f2) = (960.0, 576.0);
    for ((_, x), mesh_hz) in channels.iter().zip([f1, f2]) {
        let (lines, bin) = largest_lines(x, fs, 1);
        // Source: the TVMS's period, one mesh (z f_shaft); within one bin (2 Hz).
        assert!(
            (lines[0] - mesh_hz).abs() <= bin,
            "DTE's largest line {} Hz, not {mesh_hz}",
            lines[0]
        );
    }
    for (name, x) in &channels[2..] {
        let (lines, bin) = largest_lines(x, fs, ACCELERATION_LINES);
        println!("{name}: largest lines {lines:?} Hz");
        let harmonic = |f: f64, base: f64| ((f / base).round() * base - f).abs() <= bin;
        for f in &lines {
            // Source: the meshes excite their harmonics k z f_shaft; within one bin.
            assert!(harmonic(*f, f1) || harmonic(*f, f2), "{name}: line {f} Hz of {lines:?}");
        }
    }
}

#[test]
fn spectraquest_one_second_wall_time() {
    let rig = load("spectraquest_gfd.urdf");
    let t = train(&rig);
    let started = std::time::Instant::now();
    let channels = simulate_train_channels(&t, &rig, 12800, 12800.0, 0.1).unwrap();
    println!(
        "1 s of the SpectraQuest scene at 12.8 kHz (8× oversampled, after 0.1 s settling): {:.2} s wall",
        started.elapsed().as_secs_f64()
    );
    assert_eq!(channels[0].1.len(), 12800);
}

/// The refusal's message for `rig`.
fn refusal(rig: &Rig) -> String {
    LumpedTrain::from_rig(rig, &TvmsOptions::default())
        .unwrap_err()
        .to_string()
}

#[test]
fn train_refuses_friction_housings_and_unbalanced_torques() {
    let mesh1 = "damping_ratio=\"0.07\"/>\n    <mesh name=\"stage2\"";
    let friction = mesh1.replace("/>", " friction_coefficient=\"0.05\"/>");
    let e = refusal(&common::scene_variant(
        "spectraquest_gfd.urdf",
        "sq_friction",
        &[(mesh1, friction)],
    ));
    assert!(e.contains("`stage1`") && e.contains("friction"), "{e}");
    let e = refusal(&load("seed003_nonuniform.urdf"));
    assert!(e.contains("housing") && e.contains("seed003_nonuniform.urdf"), "{e}");
    let unbalanced = [("load_torque=\"20 N*m\"", "load_torque=\"15 N*m\"")];
    let e = refusal(&common::scene_variant(
        "spectraquest_gfd.urdf",
        "sq_unbalanced",
        &unbalanced,
    ));
    assert!(e.contains("does not balance"), "{e}");
    assert_eq!(train(&load("spectraquest_gfd.urdf")).dofs(), 9);
}

/// CSV round trip of the recording: 15 significant digits.
const CSV_REL: f64 = 1e-12;

#[test]
fn cli_train_writes_the_scene_channels_as_simulate_train_channels_gives_them() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_train");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("sq.csv");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_geartwin"))
        .args([
            "simulate",
            "scenes/spectraquest_gfd.urdf",
            "--model",
            "train",
            "--duration",
            "0.1",
        ])
        .args(["--sample-rate", "12800", "--modes", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("natural frequencies of Train"), "{stdout}");
    let rec = geartwin::record::read(&csv).unwrap();
    let names: Vec<&str> = rec.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["a1", "a2", "a3", "a4"]);
    // The CLI's default settling (0.1 s) and path: the same samples.
    let rig = load("spectraquest_gfd.urdf");
    let channels = simulate_train_channels(&train(&rig), &rig, rec.len(), 12800.0, 0.1).unwrap();
    for (name, x) in &channels {
        let written = rec.samples(name).unwrap();
        let scale = common::rms(x.iter().copied());
        for (a, b) in written.iter().zip(x) {
            // Source: one computation written and read back; CSV_REL of the rms.
            assert!((a - b).abs() <= CSV_REL * scale.max(a.abs()), "{name}: {a} vs {b}");
        }
    }
}

/// A scene's `<unbalance>` is refused by the train model, naming the gear,
/// rather than dropped: its shafts are balanced bodies.
#[test]
fn the_train_refuses_an_unbalance_by_name() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/spectraquest_gfd.urdf");
    let text = std::fs::read_to_string(&path).unwrap();
    let gear = load("spectraquest_gfd.urdf").gears()[0].spec.name.clone();
    let text = text.replace(
        "    <drive ",
        &format!("    <unbalance gear=\"{gear}\" unbalance=\"1 g*mm\"/>\n    <drive "),
    );
    let rig = scene::load_str(&text, &path).unwrap();
    let e = LumpedTrain::from_rig(&rig, &TvmsOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains(&format!("gear `{gear}` has an <unbalance>")), "{e}");
}
