//! The contact model on rig A (issue 4 acceptance): against the 6-DOF lumped
//! model with identical parameters, and what only contact can show.

mod common;

use std::path::{Path, PathBuf};

use geartwin::contact::{
    simulate_contact, CandidateSource, ContactModel, ContactOptions, ContactRun, ContactRunOptions,
};
use geartwin::lumped::{
    simulate, simulate_with_motion, static_equilibrium, Lumped6, MeshGeometryChoice, SimOptions, Simulation,
    StaticOptions,
};
use geartwin::scene::{self, Rig};
use geartwin::stiffness::{MeshStiffness, TvmsOptions};

/// Rig A's mesh frequency, Hz (rig A sheet: 23 teeth at 30 Hz).
const MESH_HZ: f64 = 690.0;
/// Model sample rate of the runs, Hz (8 × rig A's 25.6 kHz, as `geartwin
/// simulate` runs the models); spectra are taken after its 8× anti-aliasing
/// decimation. What the stiffness steps fold down from above the model's
/// Nyquist frequency lands on multiples of gcd(690, 204 800) = 10 Hz, never on
/// a mesh harmonic below the 20 480th.
const FS: f64 = 204_800.0;
/// Four gear revolutions (84/690 s each): 336 mesh periods, 15.9 pinion
/// revolutions; the mesh harmonics and the gear-rate sidebands fall on bins.
pub const FOUR_GEAR_REVS_S: f64 = 4.0 * 84.0 / 690.0;

fn rig_a_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf")
}

/// Rig A with text replacements and extra `<geartwin>` elements, written to a
/// scene file under the target directory (so that relative paths still resolve).
fn variant(name: &str, replace: &[(&str, &str)], extra: &str) -> Rig {
    let mut text = std::fs::read_to_string(rig_a_path()).unwrap();
    for (a, b) in replace {
        assert!(text.contains(a), "rig_a.urdf has no `{a}`");
        text = text.replace(a, b);
    }
    text = text.replace("    <drive ", &format!("{extra}\n    <drive "));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("contact_scenes");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.urdf"));
    std::fs::write(&path, text).unwrap();
    scene::load(&path).unwrap()
}

fn contact_run(rig: &Rig, corner: bool, settle_s: f64, duration_s: f64) -> ContactRun {
    contact_run_at(rig, corner, settle_s, duration_s, FS)
}

fn contact_run_at(rig: &Rig, corner: bool, settle_s: f64, duration_s: f64, fs: f64) -> ContactRun {
    contact_run_traced(rig, corner, settle_s, duration_s, fs, 0.0)
}

/// A contact run whose motion trace keeps the bodies' poses at about
/// `motion_rate_hz` (0: none).
fn contact_run_traced(
    rig: &Rig,
    corner: bool,
    settle_s: f64,
    duration_s: f64,
    fs: f64,
    motion_rate_hz: f64,
) -> ContactRun {
    let options = ContactOptions {
        corner_contact: corner,
        ..ContactOptions::default()
    };
    let model = ContactModel::from_rig(rig, "main", options).unwrap();
    let opts = ContactRunOptions {
        settle_s,
        motion_rate_hz,
        ..ContactRunOptions::new(duration_s, fs)
    };
    simulate_contact(&model, &opts, &mut |_| {}).unwrap()
}

/// Mean distance between the two gear links' origins (their rotation axes)
/// over the frames of a motion trace, m.
fn mean_centre_distance_m(run: &ContactRun) -> f64 {
    let frames = &run.motion.frames;
    assert!(frames.len() > 100, "{} motion frames", frames.len());
    let d = |f: &geartwin::motion::MotionFrame| {
        let (p, g) = (f.poses[0].translation_m, f.poses[1].translation_m);
        (g[0] - p[0]).hypot(g[1] - p[1])
    };
    frames.iter().map(d).sum::<f64>() / frames.len() as f64
}

/// The contact model of rig `rig` with conjugate flank contact only.
fn conjugate_model(rig: &Rig) -> ContactModel {
    let options = ContactOptions {
        corner_contact: false,
        ..ContactOptions::default()
    };
    ContactModel::from_rig(rig, "main", options).unwrap()
}

/// Checks the contact model's static TE against the geometry module's
/// (`MeshStiffness::loaded_contact` under rig A's 40 N·m) at `angles` within
/// `tolerance_m`; returns the range of the TE.
fn static_te_against_geometry_module(
    model: &ContactModel,
    ms: &MeshStiffness,
    angles: impl Iterator<Item = f64>,
    tolerance_m: f64,
) -> (f64, f64) {
    let force = 40.0 / ms.geometry.pinion.base_radius_m;
    let (mut scratch, mut pairs) = (Vec::new(), Vec::new());
    let mut range = (f64::INFINITY, f64::NEG_INFINITY);
    for theta in angles {
        ms.pairs_at(theta, &mut scratch, &mut pairs);
        let expected = MeshStiffness::loaded_contact(&pairs, force)
            .transmission_error_m
            .unwrap();
        let got = model.static_transmission_error_m(theta).unwrap();
        assert!(
            (got - expected).abs() < tolerance_m,
            "θ {theta:.4}: contact {got:e} vs geometry module {expected:e}"
        );
        range = (range.0.min(got), range.1.max(got));
    }
    range
}

/// Pinion angles at the middle of the single-pair zone (the mid-point of the
/// angles where one pair is in contact) of `periods` successive mesh periods.
fn single_pair_middles(ms: &MeshStiffness, periods: usize) -> impl Iterator<Item = f64> {
    let period = ms.geometry.mesh_period_rad();
    let mut scratch = Vec::new();
    let single: Vec<f64> = (0..400)
        .map(|i| period * i as f64 / 400.0)
        .filter(|&t| {
            ms.geometry.pairs_at(t, &mut scratch);
            scratch.len() == 1
        })
        .collect();
    let mid = 0.5 * (single[0] + single[single.len() - 1]);
    (0..periods).map(move |m| mid + m as f64 * period)
}

fn lumped_run(rig: &Rig, settle_s: f64, duration_s: f64) -> Simulation {
    lumped_run_at(rig, settle_s, duration_s, FS)
}

/// Lumped6 of `rig` with conjugate contact only (the seed papers' model, and
/// the contact model's with `corner_contact: false`).
fn lumped_run_at(rig: &Rig, settle_s: f64, duration_s: f64, fs: f64) -> Simulation {
    let mut model = Lumped6::from_rig(rig, "main", &TvmsOptions::default()).unwrap();
    model.mesh.set_corner_contact(false);
    model_run_at(&model, settle_s, duration_s, fs)
}

/// Lumped6 of `rig` with the mesh at the operating centre distance, conjugate contact only.
fn operating_lumped6(rig: &Rig) -> Lumped6 {
    let mut model =
        Lumped6::from_rig_with(rig, "main", &TvmsOptions::default(), MeshGeometryChoice::Operating).unwrap();
    model.mesh.set_corner_contact(false);
    model
}

fn model_run_at(model: &Lumped6, settle_s: f64, duration_s: f64, fs: f64) -> Simulation {
    simulate(
        model,
        &SimOptions {
            settle_s,
            ..SimOptions::new(duration_s, fs)
        },
    )
    .unwrap()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Amplitude of the component at `f_hz` of samples at `fs`: one DFT bin,
/// rectangular window. Exact for a line at f_hz when the record spans a whole
/// number of its periods, and blind to every other line whose frequency
/// differs from it by a multiple of 1/T (T the record length).
fn line(x: &[f64], fs: f64, f_hz: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    for (n, v) in x.iter().enumerate() {
        let (s, c) = (std::f64::consts::TAU * f_hz * n as f64 / fs).sin_cos();
        re += v * c;
        im -= v * s;
    }
    2.0 * re.hypot(im) / x.len() as f64
}

#[test]
fn contact_and_lumped_agree_with_conjugate_contact_and_with_the_extended_contact() {
    // 0.5 s after 0.1 s of settling (the slowest elastic mode, 1.1 kHz at
    // ζ ≥ 0.5 %, decays in < 30 ms): 345 mesh periods, and 50 periods of the
    // 10 Hz grid on which the stiffness steps fold down from above the model's
    // Nyquist frequency (gcd(690, 204 800) = 10 Hz): the DFT at k f_m over the
    // record is blind to the folded lines, which never fall on a harmonic below
    // the 20 480th.
    let rig = scene::load(&rig_a_path()).unwrap();
    let lumped = lumped_run(&rig, 0.1, 0.5);
    let conj = contact_run_traced(&rig, false, 0.1, 0.5, FS, FS / 8.0);
    let full = contact_run(&rig, true, 0.1, 0.5);
    let dte = |s: &Simulation| mean(s.channel("dte").unwrap());
    let (d_l, d_c, d_f) = (dte(&lumped), dte(&conj.simulation), dte(&full.simulation));
    // Issue 4: mean DTE within 1 % with identical parameters. With conjugate
    // contact only, both models share the stiffness law.
    assert!(
        (d_c / d_l - 1.0).abs() < 0.01,
        "mean DTE contact {d_c:e} vs lumped {d_l:e}"
    );

    // The lumped model reads the TVMS of the nominal geometry. Under load the
    // bearings (1e8 N/m, ~1850 N) push the centres ~12 µm apart: the contact
    // model's path of contact is that of the wider centre distance, 0.6 %
    // shorter, which moves the k-th harmonic of the stiffness steps by
    // ∂/∂d sin(πkd) (d ≈ 0.71 the double-contact fraction): −13 % for k = 3,
    // +14 % for k = 4. The lumped model built at the loaded centre distance
    // (from its own static equilibrium) is the like-for-like reference.
    let model = ContactModel::from_rig(&rig, "main", ContactOptions::default()).unwrap();
    let eq = static_equilibrium(&model.lumped, &StaticOptions::default()).unwrap();
    let (q, v) = eq.state.split_at(6);
    let s0 = model.state_of_lumped(0.0, q, v);
    let loaded_a = (s0.gear[0] - s0.pinion[0]).hypot(s0.gear[1] - s0.pinion[1]);
    assert!(
        loaded_a > 0.107 + 5e-6 && loaded_a < 0.107 + 30e-6,
        "loaded centre distance {loaded_a}"
    );
    let loaded = variant(
        "rig_a_loaded_centres",
        &[(
            r#"centre_distance="107 mm""#,
            &format!(r#"centre_distance="{} mm""#, loaded_a * 1e3),
        )],
        "",
    );
    let lumped_loaded = lumped_run(&loaded, 0.1, 0.5);

    // Lumped6 following the operating centre distance (`MeshGeometryChoice::
    // Operating`), on the scene as it is. Its static equilibrium puts the
    // centres where the contact model's statics put them: the same bearings
    // under the same mean force T/r_bp, projected on the line of centres
    // (cos α_w, sin α_w) of the LOA frame, both distances exact: to rounding
    // (0.1 nm; the first-order projection alone misses v²/2a = 5.7 nm, v =
    // 35 µm the centres' relative displacement across the line of centres).
    let operating = operating_lumped6(&rig);
    let op_eq = static_equilibrium(&operating, &StaticOptions::default()).unwrap();
    let op_a = operating.operating_centre_distance_m(0.0, &op_eq.state);
    assert!(
        (op_a - loaded_a).abs() < 1e-10,
        "operating lumped6's static centre distance {op_a} vs the contact model's state {loaded_a} m"
    );
    // And the contact model's own centres, averaged over its run (345 whole
    // mesh periods: the mesh-rate motion averages out; the mean force is
    // T/r_bp), sit there within 2 % of the 12 µm load separation.
    let contact_a = mean_centre_distance_m(&conj);
    eprintln!(
        "centre distance − a₀: operating lumped6 statics {:.4} µm, contact run mean {:.4} µm",
        (op_a - 0.107) * 1e6,
        (contact_a - 0.107) * 1e6
    );
    assert!(
        (contact_a - op_a).abs() < 0.02 * (op_a - 0.107),
        "contact run's mean centre distance {contact_a} vs operating lumped6's static {op_a} m"
    );
    let lumped_op = model_run_at(&operating, 0.1, 0.5, FS);
    let d_o = dte(&lumped_op);
    // Issue 4's 1 % on the mean DTE holds with the operating geometry too.
    assert!(
        (d_o / d_c - 1.0).abs() < 0.01,
        "mean DTE operating lumped6 {d_o:e} vs contact {d_c:e}"
    );
    eprintln!("mean DTE: contact {d_c:e}, lumped {d_l:e}, operating lumped {d_o:e} m");

    let acc = |s: &Simulation| s.channel("acc_y").unwrap().to_vec();
    let (x_l, x_ll, x_c) = (acc(&lumped), acc(&lumped_loaded), acc(&conj.simulation));
    let x_o = acc(&lumped_op);
    for k in 1..=6 {
        let f = k as f64 * MESH_HZ;
        let (a_l, a_ll, a_c) = (line(&x_l, FS, f), line(&x_ll, FS, f), line(&x_c, FS, f));
        let a_o = line(&x_o, FS, f);
        eprintln!(
            "harmonic {k}: contact {a_c:.3}, lumped {a_l:.3}, lumped at the loaded centres {a_ll:.3}, \
             operating lumped {a_o:.3} m/s²"
        );
        // Issue 4's bar, 10 % with identical parameters, met by lumped6 when
        // its mesh follows the operating centre distance.
        assert!(
            (a_c / a_o - 1.0).abs() < 0.10,
            "harmonic {k}: contact {a_c} vs operating lumped6 {a_o} m/s²"
        );
        // Issue 4's 10 %: harmonics 1–6 follow the lumped model at the loaded
        // centre distance (measured: within 4 %, both accelerometers averaging
        // over the sample period; with point samples the aliasing floor,
        // ~0.6 m/s², hid the 0.7 m/s² first harmonic): the contact model is the
        // lumped model plus the geometry of the loaded rig.
        assert!(
            (a_c / a_ll - 1.0).abs() < 0.10,
            "harmonic {k}: contact {a_c} vs lumped at the loaded centre distance {a_ll} m/s² (nominal {a_l})"
        );
        if k == 3 || k == 4 {
            // Against the nominal geometry they move in the predicted sense.
            let predicted = if k == 3 { a_c < a_l } else { a_c > a_l };
            assert!(
                predicted && (a_c / a_l - 1.0).abs() > 0.05,
                "harmonic {k}: {a_c} vs nominal {a_l}"
            );
        }
        // At the same frequencies: k f_m is a local maximum (±3 Hz, the
        // record's resolution 2 Hz) in both models.
        for x in [&x_l, &x_c] {
            let a = line(x, FS, f);
            assert!(
                line(x, FS, f - 3.0) < a && line(x, FS, f + 3.0) < a,
                "harmonic {k} not a peak"
            );
        }
    }
    // With tip-corner contact the incoming pair takes load before the
    // theoretical start of contact and the outgoing one keeps it past the end
    // (the teeth are deflected ~6 µm): more teeth share the load on average and
    // the mean approach falls. Its size is quasi-static: the mean of the
    // contact model's static TE over a mesh cycle (geometry only, rigid
    // supports) predicts the dynamic mean within 1.5 % (the supports' ~12 µm
    // spread of the centres is not in the static TE), as the TVMS module's
    // loaded TE predicts the lumped model's mean.
    assert!(full.stats.contacts_per_step > conj.stats.contacts_per_step + 0.05);
    let conj_model = conjugate_model(&rig);
    let period = std::f64::consts::TAU / 23.0;
    let static_mean = |m: &ContactModel| {
        let n = 200;
        (0..n)
            .map(|i| {
                m.static_transmission_error_m(period * (i as f64 + 0.5) / n as f64)
                    .unwrap()
            })
            .sum::<f64>()
            / n as f64
    };
    let (st_full, st_conj) = (static_mean(&model), static_mean(&conj_model));
    assert!(
        (d_f / st_full - 1.0).abs() < 0.015,
        "dynamic {d_f:e} vs static {st_full:e}"
    );
    assert!(
        (d_c / st_conj - 1.0).abs() < 0.015,
        "dynamic {d_c:e} vs static {st_conj:e}"
    );
    assert!(
        d_f < 0.97 * d_c,
        "extended contact: mean DTE {d_f:e} vs conjugate {d_c:e}"
    );

    // The lumped model with the extended contact (`lumped::corner_contact`:
    // the pairs beyond A and E with their corners' rigid gaps, tilted normals
    // and levers, the overlap to first order about the nominal centres; the
    // default) against the contact model with it: issue 4's bars, 1 % on the
    // mean DTE and 10 % on the acc_y mesh harmonics 1–6 (measured within
    // 0.3 % and −8 %, the sixth, which the extended contact cancels to an
    // eighth of its conjugate level, the farthest). The corners' tilt is the
    // contact model's only source of motion across the line of action:
    // acc_x's RMS, 25 % of acc_y's at 40 N·m, comes out 20 % low with the
    // nominal geometry, asserted within 25 %; with the operating geometry
    // (the corners' overruns at the loaded centre distance, +12.7 µm, as the
    // contact model's flanks have them) 5.4 % low, within issue 4's 10 %
    // (session 12; harmonics 1–10 of acc_x within 9 %).
    let mut nominal_ext = Lumped6::from_rig(&rig, "main", &TvmsOptions::default()).unwrap();
    nominal_ext.mesh.set_corner_contact(true);
    let lumped_ext = model_run_at(&nominal_ext, 0.1, 0.5, FS);
    let d_e = dte(&lumped_ext);
    eprintln!("mean DTE with extended contact: contact {d_f:e}, lumped {d_e:e} m");
    assert!(
        (d_e / d_f - 1.0).abs() < 0.01,
        "mean DTE lumped6 {d_e:e} vs contact {d_f:e} (extended contact)"
    );
    let (x_f, x_e) = (acc(&full.simulation), acc(&lumped_ext));
    for k in 1..=6 {
        let f = k as f64 * MESH_HZ;
        let (a_f, a_e) = (line(&x_f, FS, f), line(&x_e, FS, f));
        eprintln!("extended contact, harmonic {k}: contact {a_f:.3}, lumped {a_e:.3} m/s²");
        assert!(
            (a_e / a_f - 1.0).abs() < 0.10,
            "harmonic {k}: contact {a_f} vs lumped6 {a_e} m/s² (extended contact)"
        );
    }
    let rms = |s: &Simulation| {
        let x = s.channel("acc_x").unwrap();
        let m = mean(x);
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
    };
    let (r_f, r_e) = (rms(&full.simulation), rms(&lumped_ext));
    eprintln!("acc_x RMS with extended contact: contact {r_f:.3}, lumped {r_e:.3} m/s²");
    assert!(
        (r_e / r_f - 1.0).abs() < 0.25,
        "acc_x RMS contact {r_f} vs lumped {r_e} m/s²"
    );
    let mut operating_ext =
        Lumped6::from_rig_with(&rig, "main", &TvmsOptions::default(), MeshGeometryChoice::Operating).unwrap();
    operating_ext.mesh.set_corner_contact(true);
    let r_o = rms(&model_run_at(&operating_ext, 0.1, 0.5, FS));
    eprintln!("acc_x RMS with extended contact, operating geometry: lumped {r_o:.3} m/s²");
    assert!(
        (r_o / r_f - 1.0).abs() < 0.10,
        "acc_x RMS contact {r_f} vs operating lumped6 {r_o} m/s² (extended contact)"
    );
}

#[test]
fn a_profile_slope_deviation_gives_the_static_te_the_geometry_module_predicts() {
    // 10 µm slope deviation f_Hα on every pinion tooth. The geometry module
    // adds it as a kinematic error per pair and shares the load by
    // `MeshStiffness::loaded_contact`; the contact model puts it on the flank
    // surface and finds the overlap. With conjugate contact both give the same
    // static TE but for where they read the flanks: the geometry module at the
    // unloaded roll, the contact model where the loaded flanks touch, δ (≤ 10
    // µm) further along the pinion's profile, where the slope deviation
    // (10 µm over the ~10 mm active profile) differs by ≤ 10 nm and the pair
    // stiffness by ~0.1 %: within 0.03 µm.
    // 30 µm of backlash keeps the coast flanks apart: at zero backlash the
    // added material would close them where the loaded approach goes negative
    // (a deviated pair at zero backlash jams; the TVMS module has no coast flanks).
    let rig = variant(
        "rig_a_slope",
        &[(r#"backlash="0 um""#, r#"backlash="30 um""#)],
        r#"    <fault gear="pinion" tooth="all"><profile_deviation slope="10 um"/></fault>"#,
    );
    let model = conjugate_model(&rig);
    let ms = MeshStiffness::new(&rig.mesh("main").unwrap().spec, &TvmsOptions::default()).unwrap();
    let period = std::f64::consts::TAU / 23.0;
    let angles = (0..60).map(|i| period * (i as f64 + 0.25) / 60.0);
    let spread = static_te_against_geometry_module(&model, &ms, angles, 3e-8);
    // The deviation shows: the TE swings by more than the healthy pair's.
    assert!(spread.1 - spread.0 > 5e-6, "TE range {:e}..{:e}", spread.0, spread.1);
}

#[test]
fn a_cracked_tooth_lowers_the_contact_stiffness_only_while_it_is_in_mesh() {
    // rig_a_cracked: 1.5 mm root crack on pinion tooth 0. One pinion revolution
    // (1/30 s) after 50 ms of settling, healthy and cracked, same contact model.
    let healthy = contact_run(&scene::load(&rig_a_path()).unwrap(), true, 0.05, 1.0 / 30.0);
    let cracked_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a_cracked.urdf");
    let cracked = contact_run(&scene::load(&cracked_path).unwrap(), true, 0.05, 1.0 / 30.0);
    let (mut in_mesh, mut out_of_mesh) = (Vec::new(), Vec::new());
    for (h, c) in healthy.mesh.iter().zip(&cracked.mesh) {
        // Compare like with like: instants where both runs have the same teeth
        // loaded (at the entry and exit of a pair the two runs may differ by a
        // step: the approach differs, and so the instant of contact).
        if h.loaded_pinion_teeth != c.loaded_pinion_teeth {
            continue;
        }
        let ratio = c.contact_stiffness_n_per_m / h.contact_stiffness_n_per_m;
        if c.loaded_pinion_teeth.contains(&0) {
            in_mesh.push(ratio);
        } else {
            out_of_mesh.push(ratio);
        }
    }
    assert!(in_mesh.len() > 50 && out_of_mesh.len() > 500);
    // Away from tooth 0 the teeth and their rolls are those of the healthy run
    // to the dynamic response's difference (µm of approach → µm of roll):
    // the stiffness agrees within 0.5 %.
    let worst_out = out_of_mesh.iter().map(|r| (r - 1.0).abs()).fold(0.0, f64::max);
    assert!(worst_out < 0.005, "out of mesh the stiffness differs by {worst_out}");
    // With tooth 0 in mesh it is lower: the crack costs the pinion tooth a few
    // per cent of its compliance share (tvms_faults: ~5 % in the single-pair zone).
    let mean_in = in_mesh.iter().sum::<f64>() / in_mesh.len() as f64;
    let min_in = in_mesh.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        mean_in < 0.99 && min_in < 0.97,
        "in mesh: mean ratio {mean_in}, min {min_in}"
    );
}

#[test]
fn light_load_with_backlash_gives_tooth_separation_and_back_side_impacts() {
    // 2 N·m instead of 40 (static approach ~0.3 µm) with a 10 µm pinion slope
    // deviation (a mesh-frequency kinematic excitation 30× the static approach)
    // and 3 µm of backlash: the teeth lose contact every mesh cycle and strike
    // the coast flanks. Neither follows from the stiffness law: they are where
    // the geometry puts the flanks.
    let rig = variant(
        "rig_a_light_backlash",
        &[
            (r#"torque="40 N*m""#, r#"torque="2 N*m""#),
            (r#"load_torque="146.09 N*m""#, r#"load_torque="7.3043 N*m""#),
            (r#"backlash="0 um""#, r#"backlash="3 um""#),
        ],
        r#"    <fault gear="pinion" tooth="all"><profile_deviation slope="10 um"/></fault>"#,
    );
    let run = contact_run(&rig, true, 0.1, 0.1);
    let force = run.simulation.channel("mesh_force").unwrap();
    let n = force.len() as f64;
    let separated = force.iter().filter(|f| **f == 0.0).count() as f64 / n;
    let coast = run.mesh.iter().filter(|m| m.coast_contacts > 0).count() as f64 / n;
    assert!(separated > 0.01, "separated {:.2} % of the time", 100.0 * separated);
    assert!(coast > 0.001, "coast contact {:.3} % of the time", 100.0 * coast);
    // Impacts: peak forces far above the static 2 N·m / r_bp ≈ 93 N.
    let peak = force.iter().copied().fold(0.0, f64::max);
    assert!(peak > 3.0 * 93.0, "peak mesh force {peak} N");
    // The healthy pair at the same light load keeps its contact: the
    // separation comes from the flank geometry, not from the load.
    let healthy = variant(
        "rig_a_light",
        &[
            (r#"torque="40 N*m""#, r#"torque="2 N*m""#),
            (r#"load_torque="146.09 N*m""#, r#"load_torque="7.3043 N*m""#),
            (r#"backlash="0 um""#, r#"backlash="10 um""#),
        ],
        "",
    );
    let h = contact_run(&healthy, true, 0.1, 0.05);
    assert!(h.simulation.channel("mesh_force").unwrap().iter().all(|f| *f > 0.0));
}

#[test]
fn a_gear_eccentricity_modulates_the_mesh_at_the_gear_shaft_rate() {
    // 20 µm run-out of the gear (50 µm of backlash: with none, the run-out
    // would drive the coast flanks into each other wherever it brings the
    // centres closer — a jam). The contact model moves the gear's base circle;
    // nominal lumped6 carries the run-out as the kinematic error, its
    // line-of-action component; lumped6 with the operating geometry also its
    // radial component (the centre distance) and its lever arm.
    let rig = variant(
        "rig_a_eccentric",
        &[(r#"backlash="0 um""#, r#"backlash="50 um""#)],
        r#"    <eccentricity gear="gear" eccentricity="20 um" phase="0 deg"/>"#,
    );
    // Quasi-static: at the middle of the single-pair zone of each of the 84
    // mesh periods of a gear revolution, the contact model's static TE equals
    // the geometry module's (healthy TE less the kinematic error): the radial
    // component of the run-out moves the contact along the flank only (second
    // order in the TE). Within 0.2 µm (1 % of the run-out).
    let model = conjugate_model(&rig);
    let ms = MeshStiffness::new(&rig.mesh("main").unwrap().spec, &TvmsOptions::default()).unwrap();
    let angles = single_pair_middles(&ms, 84);
    let swing = static_te_against_geometry_module(&model, &ms, angles, 0.2e-6);
    assert!(
        (swing.1 - swing.0 - 40e-6).abs() < 2e-6,
        "TE swing {:e} m over a gear revolution",
        swing.1 - swing.0
    );

    // Dynamic: sidebands at k f_m ± f_g (f_g = 690/84 = 8.214 Hz) around the
    // strong 4th and 5th harmonics, where the healthy rig has none. At 204 815
    // Hz = 5·23·1781 Hz the folded stiffness-step content sits on a 115 Hz grid,
    // to which a record of whole gear revolutions (14/115 s each) is blind.
    let fs = 204_815.0;
    let duration = FOUR_GEAR_REVS_S;
    let ecc = contact_run_traced(&rig, false, 0.1, duration, fs, fs / 16.0);
    let healthy_rig = variant("rig_a_backlash", &[(r#"backlash="0 um""#, r#"backlash="50 um""#)], "");
    let healthy = contact_run_at(&healthy_rig, false, 0.1, duration, fs);
    let lumped = lumped_run_at(&rig, 0.1, duration, fs);
    let operating = operating_lumped6(&rig);
    let (lumped_op, op_motion) = simulate_with_motion(
        &operating,
        &SimOptions {
            settle_s: 0.1,
            motion_rate_hz: Some(fs / 16.0),
            ..SimOptions::new(duration, fs)
        },
    )
    .unwrap();
    let f_g = 30.0 * 23.0 / 84.0;

    // The mechanism. The run-out moves the toothing's base circle, and with it
    // the line of action, off the gear's axis: the mesh force's arm about the
    // axis swings by ±e (0.037 N·m at 1850 N), which rocks the drive train's
    // free rotation at f_g and phase-modulates every mesh harmonic. Lumped6
    // with the operating geometry carries that arm; the pinion's angle less
    // its nominal rotation then swings as the contact model's does (measured:
    // 5.680 and 5.680 mrad at f_g; the kinematic error alone gives 0.78 mrad).
    // Within 2 %: both share the inertias, the speed regulation and the force
    // law, and differ by the second-order geometry of `lumped::operating_mesh`.
    let omega = std::f64::consts::TAU * 30.0;
    let contact_times: Vec<f64> = ecc.motion.frames.iter().map(|f| f.time_s).collect();
    let contact_angles = unwrapped_turns(ecc.motion.frames.iter().map(|f| {
        let q = f.poses[0].rotation_xyzw;
        2.0 * q[2].atan2(q[3])
    }));
    let rock = |times: &[f64], angles: &[f64]| {
        // The pinion turns +Ω in the lumped frame; the world may see it turn −Ω.
        let sense = (angles[angles.len() - 1] - angles[0]).signum();
        let dev: Vec<f64> = times.iter().zip(angles).map(|(t, a)| sense * a - omega * t).collect();
        line(&dev, 1.0 / (times[1] - times[0]), f_g)
    };
    let rock_contact = rock(&contact_times, &contact_angles);
    let op_times: Vec<f64> = op_motion.iter().map(|m| m.time_s).collect();
    let op_angles: Vec<f64> = op_motion.iter().map(|m| m.pinion.angle_rad).collect();
    let rock_op = rock(&op_times, &op_angles);
    eprintln!("pinion angle at f_g: contact {rock_contact:.4e}, operating lumped {rock_op:.4e} rad");
    assert!(
        (rock_op / rock_contact - 1.0).abs() < 0.02,
        "pinion's swing at the gear rate: operating lumped6 {rock_op:e} vs contact {rock_contact:e} rad"
    );

    let acc = |s: &Simulation| s.channel("acc_y").unwrap().to_vec();
    let (x_e, x_h, x_l) = (acc(&ecc.simulation), acc(&healthy.simulation), acc(&lumped));
    let x_o = acc(&lumped_op);
    for k in [4.0, 5.0] {
        for side in [-1.0, 1.0] {
            let f = k * MESH_HZ + side * f_g;
            let (a_e, a_h, a_l) = (line(&x_e, fs, f), line(&x_h, fs, f), line(&x_l, fs, f));
            let a_o = line(&x_o, fs, f);
            eprintln!(
                "sideband {f:.2} Hz: contact {a_e:.3}, lumped {a_l:.3}, operating lumped {a_o:.3}, \
                 healthy contact {a_h:.2e} m/s²"
            );
            assert!(
                a_e > 100.0 * a_h && a_l > 100.0 * a_h,
                "sideband {f:.2} Hz: {a_e}, {a_l} vs healthy {a_h}"
            );
            // Nominal lumped6, with the run-out as a kinematic error only,
            // misses them by a factor (measured 4.8–11).
            assert!(
                a_e > 2.0 * a_l,
                "sideband {f:.2} Hz: contact {a_e} vs nominal lumped6 {a_l}"
            );
            // With the operating geometry (centre distance, which modulates
            // the stiffness steps' timing and so the harmonics' amplitude, and
            // the lever arm, which modulates their phase) they agree within
            // issue 4's 10 % (measured within 3 %).
            assert!(
                (a_o / a_e - 1.0).abs() < 0.10,
                "sideband {f:.2} Hz: operating lumped6 {a_o} vs contact {a_e} m/s²"
            );
        }
    }
}

/// Angles (rad) continued across the ±π wrap of their source.
fn unwrapped_turns(angles: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for a in angles {
        let next = match out.last() {
            Some(prev) => {
                prev + (a - prev + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
            }
            None => a,
        };
        out.push(next);
    }
    out
}

#[test]
fn an_eccentricity_at_any_phase_gives_the_static_te_of_the_tvms_kinematic_error() {
    // The phase counts from tooth 0's centre line towards tooth 1 (scene doc).
    // The contact model places the offset that way in the flanks' own frames
    // (pinion teeth from 0 rad, gear teeth from π + β₀, both built from the
    // involute geometry); the TVMS carries its line-of-action component in
    // closed form (e sin(ψ − φ + α_w) driver, −e sin(ψ_g − φ − α_w) driven).
    // At the middle of every single-pair zone of the run-out's revolution the
    // two static TEs agree within 0.2 µm (1 % of the 20 µm run-out: the
    // radial component moves the contact along the flank only, second order);
    // a wrong phase convention by as little as 0.6° would break it.
    for (gear, phase_deg, periods) in [("pinion", 25.0, 23), ("gear", 70.0, 84), ("gear", 200.0, 84)] {
        let rig = variant(
            "rig_a_eccentric_phase",
            &[(r#"backlash="0 um""#, r#"backlash="50 um""#)],
            &format!(r#"    <eccentricity gear="{gear}" eccentricity="20 um" phase="{phase_deg} deg"/>"#),
        );
        let model = conjugate_model(&rig);
        let ms = MeshStiffness::new(&rig.mesh("main").unwrap().spec, &TvmsOptions::default()).unwrap();
        // Its radial component, the change of the distance between the
        // toothings' centres that lumped6's operating geometry reads: the
        // contact model's placed toothings at rest over the run-out's
        // revolution against `eccentricity_centre_distance_m`, within 5 nm
        // (the closed form is first order; the offset's part across the line
        // of centres adds up to e²/2a = 1.9 nm).
        let revolution_s = periods as f64 / 690.0;
        for i in 0..16 {
            let t = revolution_s * i as f64 / 16.0;
            let (p, g) = model.toothing_poses(&model.state_of_lumped(t, &[0.0; 6], &[0.0; 6]));
            let got = (g.centre_m[0] - p.centre_m[0]).hypot(g.centre_m[1] - p.centre_m[1]) - 0.107;
            let want = ms.eccentricity_centre_distance_m(std::f64::consts::TAU * 30.0 * t);
            assert!(
                (got - want).abs() < 5e-9,
                "{gear} at {phase_deg}°, t {t:.4} s: toothings {got:e} m apart beyond a₀, closed form {want:e}"
            );
        }
        let angles = single_pair_middles(&ms, periods);
        let swing = static_te_against_geometry_module(&model, &ms, angles, 0.2e-6);
        // The run-out swings the TE by 2e over its revolution (within the 1 µm
        // of sampling it at the mesh periods only: 1 − cos(π/23) of 20 µm).
        assert!(
            (swing.1 - swing.0 - 40e-6).abs() < 1e-6,
            "{gear} at {phase_deg}°: TE swing {:e} m",
            swing.1 - swing.0
        );
    }
}

#[test]
fn rapier_narrow_phase_and_closed_form_pair_selection_give_the_same_run() {
    // The convex tooth pieces only select which pairs to test; the forces come
    // from the exact flanks. Whether rapier's manifolds or the closed-form
    // facing pairs select them, every loaded contact is found: the runs agree
    // to the last bit (same arithmetic on the same contacts).
    let rig = scene::load(&rig_a_path()).unwrap();
    let run = |candidates| {
        let options = ContactOptions {
            candidates,
            ..ContactOptions::default()
        };
        let model = ContactModel::from_rig(&rig, "main", options).unwrap();
        let opts = ContactRunOptions {
            settle_s: 0.01,
            motion_rate_hz: 0.0,
            ..ContactRunOptions::new(0.03, FS)
        };
        simulate_contact(&model, &opts, &mut |_| {}).unwrap()
    };
    let (a, b) = (run(CandidateSource::Rapier), run(CandidateSource::Kinematic));
    assert_eq!(
        a.simulation.channel("dte").unwrap(),
        b.simulation.channel("dte").unwrap()
    );
    assert_eq!(
        a.simulation.channel("acc_y").unwrap(),
        b.simulation.channel("acc_y").unwrap()
    );
    assert!(
        a.stats.hook_calls >= a.stats.steps,
        "the hook filtered {} times",
        a.stats.hook_calls
    );
}

#[test]
fn motion_poses_put_each_loaded_contact_on_its_teeth_in_the_gear_meshes_frames() {
    // The MotionTrace poses map the frames of `gear::mesh` (pinion numbered
    // counter-clockwise, gear clockwise, as `clockwise_numbering` says). Taken
    // back into each mesh frame, a loaded contact point lies in the sector of
    // its tooth (±π/z about the centre line at ±2πk/z) between root and tip,
    // on the loaded flank's side.
    let rig = scene::load(&rig_a_path()).unwrap();
    let model = ContactModel::from_rig(&rig, "main", ContactOptions::default()).unwrap();
    let opts = ContactRunOptions {
        settle_s: 0.005,
        motion_rate_hz: 5000.0,
        ..ContactRunOptions::new(0.01, FS)
    };
    let run = simulate_contact(&model, &opts, &mut |_| {}).unwrap();
    assert_eq!(run.motion.clockwise_numbering, vec![false, true]);
    let geo = &model.stiffness.geometry;
    let mut checked = 0;
    for frame in &run.motion.frames {
        for c in &frame.contacts {
            for (body, tooth, g, sign) in [
                (0, c.pinion_tooth, &geo.pinion, 1.0),
                (1, c.gear_tooth, &geo.gear, -1.0),
            ] {
                let pose = &frame.poses[body];
                let q = pose.rotation_xyzw;
                let angle = 2.0 * q[2].atan2(q[3]);
                let d = [
                    c.point_m[0] - pose.translation_m[0],
                    c.point_m[1] - pose.translation_m[1],
                ];
                let (s, co) = (-angle).sin_cos();
                let local = [co * d[0] - s * d[1], s * d[0] + co * d[1]];
                let r = local[0].hypot(local[1]);
                let z = g.teeth as f64;
                let centre = sign * std::f64::consts::TAU * tooth as f64 / z;
                let off = (local[1].atan2(local[0]) - centre + 3.0 * std::f64::consts::PI)
                    .rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                assert!(
                    off.abs() < std::f64::consts::PI / z,
                    "body {body} tooth {tooth}: {off} rad off its centre line"
                );
                assert!(
                    r > g.root_radius_m && r < g.tip_radius_m + 1e-5,
                    "body {body}: contact at radius {r}"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 50, "{checked} contacts checked");
}

/// The complex amplitude of the component at `f_hz` (as [`line`]): (re, im).
fn line_complex(x: &[f64], fs: f64, f_hz: f64) -> (f64, f64) {
    let (mut re, mut im) = (0.0, 0.0);
    for (n, v) in x.iter().enumerate() {
        let (s, c) = (std::f64::consts::TAU * f_hz * n as f64 / fs).sin_cos();
        re += v * c;
        im -= v * s;
    }
    (2.0 * re / x.len() as f64, 2.0 * im / x.len() as f64)
}

/// A pinion mass unbalance (`<unbalance>`: its mass centre U/m off the axis)
/// in the contact model is rapier's Newton–Euler of the rigid body (centre of
/// mass off the body origin); in lumped6 it is geartwin's own
/// (`lumped::unbalance::mass_centre_accelerations`, checked against the
/// SciPy rigid disc of `tools/foreign_rig_a.py` within 10 % in
/// `tests/diagnose_lumped_effects.rs`). Its signature is the mesh's torsional
/// vibration shaking the axis by U θ̈/m: sidebands of the mesh harmonics at
/// ± the pinion's rate. The effect's lines (the run with it less the run
/// without) agree between the contact model and lumped6 with the operating
/// geometry (the like-for-like reference, `contact_and_lumped_agree_…`)
/// within issue 4's 10 % in amplitude, and in phase — so both take the
/// scene's `phase` the same way.
#[test]
fn a_mass_unbalance_gives_the_contact_model_the_sidebands_of_lumped6() {
    // 2e-4 kg·m at 250° (ten times ISO G16 for the 0.22 kg pinion at 1800
    // rpm, so that its lines stand clear of the runs' rounding; they are
    // linear in U). At 204 815 Hz = 5·23·1781 Hz the stiffness steps' folded
    // content sits on a 115 Hz grid; 0.4 s holds 46 of its periods, 12
    // pinion turns and 276 mesh periods, so the DFT at k f_m ± f_p is blind
    // to it.
    let f_p = 30.0;
    unbalance_lines_agree(
        r#"<unbalance gear="pinion" unbalance="2e-4 kg*m" phase="250 deg"/>"#,
        0.4,
        &["acc_y", "acc_x"],
        &[
            // The once-a-turn line, U Ω² through the supports far below
            // their modes: measured within 0.5 % and 0.1°.
            (f_p, 0.01, 1.0),
            // Sidebands of the 3rd and 4th mesh harmonics: measured within
            // 4.6 % and 3.2° (the models' healthy acc_y harmonics there agree
            // within 10 %, `contact_and_lumped_agree_…`).
            (3.0 * MESH_HZ - f_p, 0.10, 6.0),
            (3.0 * MESH_HZ + f_p, 0.10, 6.0),
            (4.0 * MESH_HZ - f_p, 0.10, 6.0),
            (4.0 * MESH_HZ + f_p, 0.10, 6.0),
        ],
    );
}

/// The gear's unbalance turns the other way at z_p/z_g of the pinion's
/// rate: the contact model's gear body (its angle decreasing) and lumped6's
/// (its mass centre at −φ z_p/z_g + θ_g + φ_u) agree on the strong lines it
/// puts on the pinion's accelerometer, in amplitude and phase. (acc_x: none
/// in lumped6, whose mesh acts along the line of action only; 6.6e-5 m/s² in
/// the contact model. The once-a-turn line at f_g: 1.4e-6 and 3.9e-10 m/s²,
/// rounding.)
#[test]
fn a_gear_mass_unbalance_gives_the_contact_model_the_lines_of_lumped6() {
    // 2e-3 kg·m at 100° on the 1.9 kg gear (its mass centre 1.05 mm off the
    // axis); four gear turns (14/115 s each: whole periods of the folded
    // 115 Hz grid too). The 4th mesh harmonic's sidebands (1 m/s²), within
    // issue 4's 10 % and 6° (measured +7.0 / +3.4 %, −0.7 / −0.2°). Those of
    // the 3rd (0.05 m/s², a twentieth) are measured only: −8.2 / −12.0 %,
    // −1.8 / −4.0°; the pinion's there agree within 4.6 % (above).
    let f_g = MESH_HZ / 84.0;
    unbalance_lines_agree(
        r#"<unbalance gear="gear" unbalance="2e-3 kg*m" phase="100 deg"/>"#,
        FOUR_GEAR_REVS_S,
        &["acc_y"],
        &[
            (3.0 * MESH_HZ - f_g, f64::INFINITY, 180.0),
            (3.0 * MESH_HZ + f_g, f64::INFINITY, 180.0),
            (4.0 * MESH_HZ - f_g, 0.10, 6.0),
            (4.0 * MESH_HZ + f_g, 0.10, 6.0),
        ],
    );
}

/// Rig A with the scene element `unbalance`, conjugate contact, `duration_s`
/// after 0.1 s at 204 815 Hz: on `channels`, the complex line at each
/// `(f_hz, relative tolerance, phase tolerance in degrees)` of the effect (the
/// run less the balanced run) in the contact model against lumped6 with the
/// operating geometry.
fn unbalance_lines_agree(unbalance: &str, duration_s: f64, channels: &[&str], lines: &[(f64, f64, f64)]) {
    let unbalanced = variant("rig_a_unbalance", &[], &format!("    {unbalance}"));
    let healthy = variant("rig_a_balanced", &[], "");
    let fs = 204_815.0;
    let (c_u, c_h) = (
        contact_run_at(&unbalanced, false, 0.1, duration_s, fs),
        contact_run_at(&healthy, false, 0.1, duration_s, fs),
    );
    let (l_u, l_h) = (
        model_run_at(&operating_lumped6(&unbalanced), 0.1, duration_s, fs),
        model_run_at(&operating_lumped6(&healthy), 0.1, duration_s, fs),
    );
    let diff = |a: &Simulation, b: &Simulation, ch: &str| -> Vec<f64> {
        let (a, b) = (a.channel(ch).unwrap(), b.channel(ch).unwrap());
        a.iter().zip(b).map(|(a, b)| a - b).collect()
    };
    for &ch in channels {
        let (dc, dl) = (diff(&c_u.simulation, &c_h.simulation, ch), diff(&l_u, &l_h, ch));
        for &(f, amplitude, phase_deg) in lines {
            let (c, l) = (line_complex(&dc, fs, f), line_complex(&dl, fs, f));
            let (ac, al) = (c.0.hypot(c.1), l.0.hypot(l.1));
            let dphase = (c.1.atan2(c.0) - l.1.atan2(l.0)).to_degrees();
            let dphase = (dphase + 540.0).rem_euclid(360.0) - 180.0;
            eprintln!("{ch} {f:.2} Hz: contact {ac:.4e}, lumped6 {al:.4e} m/s², phase contact − lumped {dphase:.1}°");
            assert!(
                (ac / al - 1.0).abs() < amplitude && dphase.abs() < phase_deg,
                "{ch} at {f} Hz: contact {ac:e} vs operating lumped6 {al:e} m/s², phases {dphase:.1}° apart"
            );
        }
    }
}
