//! Good scenes: rig A loads with exactly its data sheet's numbers, and every
//! shipped scene loads.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use geartwin::gear::{CrackPath, TeethSelection};
use geartwin::scene::{self, BearingStiffness, ProbeKind, Rig, Support};

/// Relative tolerance for values that are written in the file and only unit-scaled.
const UNIT_SCALED: f64 = 1e-12;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= UNIT_SCALED * b.abs().max(1e-300)
}

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn rig_a() -> Rig {
    match scene::load(&repo("scenes/rig_a.urdf")) {
        Ok(r) => r,
        Err(e) => panic!("rig A must load: {e}"),
    }
}

#[test]
fn rig_a_gears_match_the_data_sheet() {
    let rig = rig_a();
    assert_eq!(rig.name(), "rig_a");
    let p = &rig.gear("pinion").expect("pinion").spec;
    let g = &rig.gear("gear").expect("gear").spec;
    assert_eq!((p.teeth, g.teeth), (23, 84));
    for s in [p, g] {
        assert!(close(s.module_m, 2e-3));
        assert!(close(s.pressure_angle_rad, 20.0 * PI / 180.0));
        assert!(close(s.face_width_m, 20e-3));
        assert!(close(s.addendum_coeff, 1.0) && close(s.dedendum_coeff, 1.25));
        assert!(close(s.root_fillet_coeff, 0.38));
        assert!(s.profile_shift.abs() < UNIT_SCALED);
        assert!(close(s.material.youngs_modulus_pa, 206e9));
        assert!(close(s.material.poisson_ratio, 0.3));
        assert!(close(s.material.density_kg_per_m3, 7850.0));
    }
    assert!(close(p.bore_radius_m, 10e-3) && close(g.bore_radius_m, 15e-3));
}

#[test]
fn rig_a_masses_and_inertias_come_from_the_links() {
    let rig = rig_a();
    let lp = rig.link(&rig.gear("pinion").unwrap().link).unwrap();
    let lg = rig.link(&rig.gear("gear").unwrap().link).unwrap();
    assert!(close(lp.mass_kg, 0.22) && close(lg.mass_kg, 1.9));
    assert!(close(lp.polar_inertia_kg_m2, 4.86e-5) && close(lg.polar_inertia_kg_m2, 3.51e-3));
    assert!(close(lp.inertia_kg_m2[(2, 2)], 4.86e-5));
    assert!(close(rig.total_polar_inertia_kg_m2("gear"), 3.51e-3));
}

#[test]
fn rig_a_mesh_is_standard_and_healthy() {
    let rig = rig_a();
    assert_eq!(rig.meshes().len(), 1);
    let m = rig.mesh("main").expect("mesh main");
    assert_eq!(m.spec.pinion.name, "pinion");
    assert_eq!(m.spec.gear.name, "gear");
    assert!(close(m.spec.centre_distance_m, 0.107));
    assert!(m.spec.backlash_m.abs() < UNIT_SCALED);
    assert!(close(m.spec.damping_ratio, 0.07));
    assert!(m.friction_coefficient.is_none());
    assert!(m.spec.pinion_faults.is_healthy() && m.spec.gear_faults.is_healthy());
    // No `contact` attribute: the tip-corner contact of unmodified teeth.
    assert!(m.tip_corner_contact);
}

/// `<mesh contact="conjugate">` reaches the lumped models: their mesh has no
/// tip-corner contact, as with `--no-corner-contact`.
#[test]
fn a_conjugate_mesh_reaches_the_lumped_model() {
    let path = repo("scenes/rig_a.urdf");
    let text = std::fs::read_to_string(&path).unwrap();
    let edited = text.replacen(
        "damping_ratio=\"0.07\"",
        "damping_ratio=\"0.07\" contact=\"conjugate\"",
        1,
    );
    assert_ne!(edited, text, "rig A's mesh has damping_ratio=\"0.07\"");
    let rig = scene::load_str(&edited, &path).unwrap();
    assert!(!rig.mesh("main").unwrap().tip_corner_contact);
    let tvms = geartwin::stiffness::TvmsOptions::default();
    let conjugate = geartwin::lumped::Lumped6::from_rig(&rig, "main", &tvms).unwrap();
    assert!(!conjugate.mesh.corner_contact());
    let default = geartwin::lumped::Lumped6::from_rig(&rig_a(), "main", &tvms).unwrap();
    assert!(default.mesh.corner_contact());
}

#[test]
fn rig_a_supports_drive_and_probes_match_the_sheet() {
    let rig = rig_a();
    let expect = [("pinion", 800.0), ("gear", 2000.0)];
    for (link, c) in expect {
        let b: Vec<_> = rig.bearings_on(link).collect();
        assert_eq!(b.len(), 1, "one bearing on {link}");
        assert_eq!(b[0].support, Support::Ground);
        match &b[0].stiffness {
            BearingStiffness::Linear(k) => {
                assert!(close(k[(0, 0)], 1e8) && close(k[(1, 1)], 1e8));
                assert!(k[(0, 1)].abs() < UNIT_SCALED && k[(1, 0)].abs() < UNIT_SCALED);
            }
            other => panic!("rig A bearings are linear, got {other:?}"),
        }
        let d = &b[0].damping_n_s_per_m;
        assert!(close(d[(0, 0)], c) && close(d[(1, 1)], c));
    }
    let d = rig.drive();
    assert_eq!((d.input_link.as_str(), d.load_link.as_str()), ("pinion", "gear"));
    assert!(close(d.speed_rad_per_s, 1800.0 * 2.0 * PI / 60.0));
    assert!(close(d.torque_n_m, 40.0) && close(d.load_torque_n_m, 146.09));
    assert_eq!(rig.channels(), vec!["acc_x", "acc_y", "tacho"]);
    match &rig.probe("pinion_bearing").expect("accelerometer").kind {
        ProbeKind::Accelerometer { link, .. } => assert_eq!(link, "pinion"),
        other => panic!("{other:?}"),
    }
    match &rig.probe("tacho").expect("tacho").kind {
        ProbeKind::Tacho { link, pulses_per_rev } => assert_eq!((link.as_str(), *pulses_per_rev), ("pinion", 1)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn cracked_rig_a_carries_the_seed_000_crack_on_pinion_tooth_0() {
    let rig = scene::load(&repo("scenes/rig_a_cracked.urdf")).unwrap_or_else(|e| panic!("{e}"));
    let m = rig.mesh("main").unwrap();
    assert_eq!(m.spec.pinion_faults.cracks.len(), 1);
    let (tooth, crack) = &m.spec.pinion_faults.cracks[0];
    assert_eq!(*tooth, 0);
    match crack.path {
        CrackPath::Straight { depth_m, angle_rad, .. } => {
            assert!(close(depth_m, 1.5e-3) && close(angle_rad, PI / 4.0));
        }
        ref other => panic!("{other:?}"),
    }
    assert!(m.spec.gear_faults.is_healthy());
    assert_eq!(rig.gear("pinion").unwrap().faults, m.spec.pinion_faults);
}

#[test]
fn every_shipped_scene_loads() {
    let mut n = 0;
    for entry in std::fs::read_dir(repo("scenes")).expect("scenes/") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "urdf") {
            if let Err(e) = scene::load(&path) {
                panic!("{} must load: {e}", path.display());
            }
            n += 1;
        }
    }
    assert!(n >= 1);
}

#[test]
fn every_good_test_scene_loads() {
    for entry in std::fs::read_dir(repo("tests/data/scenes/good")).expect("good/") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "urdf") {
            if let Err(e) = scene::load(&path) {
                panic!("{} must load: {e}", path.display());
            }
        }
    }
}

#[test]
fn every_feature_of_the_format_reaches_the_rig() {
    let rig =
        scene::load(&repo("tests/data/scenes/good/two_stage_all_features.urdf")).unwrap_or_else(|e| panic!("{e}"));
    // Two meshes, each with copies of its gears' faults.
    assert_eq!(rig.meshes().len(), 2);
    let s1 = rig.mesh("stage1").unwrap();
    assert!(close(s1.friction_coefficient.unwrap(), 0.06));
    assert!(close(s1.spec.backlash_m, 20e-6));
    assert!(close(s1.spec.centre_distance_m, 0.070));
    assert!(close(s1.spec.gear.material.density_kg_per_m3, 7850.0));
    assert_eq!(s1.spec.pinion_faults.cracks.len(), 2);
    assert_eq!(s1.spec.gear_faults.pits.len(), 2);
    assert!(s1
        .spec
        .gear_faults
        .deviations
        .iter()
        .all(|(sel, _)| *sel == TeethSelection::All));
    // wheel1's tip relief: 8 µm over 0.8 mm of roll, one term beside slope,
    // crowning and the harmonic.
    assert!(s1.spec.gear_faults.deviations.iter().any(|(_, d)| *d
        == geartwin::gear::ProfileDeviation::TipRelief {
            c_a_m: 8e-6,
            length_m: 0.8e-3
        }));
    assert_eq!(s1.spec.gear_faults, rig.gear("wheel1").unwrap().faults);
    let s2 = rig.mesh("stage2").unwrap();
    assert!(close(s2.spec.damping_ratio, 0.05));
    assert_eq!(s2.spec.gear_faults.broken.len(), 1);
    assert!(close(s2.spec.gear_faults.eccentricity.unwrap().eccentricity_m, 20e-6));
    // `<unbalance>`: 50 g·mm = 5e-5 kg·m at 30°, on the gear (not a tooth fault).
    let u = rig.gear("pinion2").unwrap().unbalance.unwrap();
    assert!(close(u.unbalance_kg_m, 5e-5) && close(u.phase_rad, 30f64.to_radians()));
    assert!(rig.gear("wheel2").unwrap().unbalance.is_none());
    // Four deviation terms on pinion2: form, total, chart (+ none from harmonics).
    assert_eq!(s2.spec.pinion_faults.deviations.len(), 3);
    match &rig.bearing("b2").unwrap().stiffness {
        BearingStiffness::Linear(k) => assert!(close(k[(0, 1)], 1e7) && close(k[(1, 1)], 1.5e8)),
        other => panic!("{other:?}"),
    }
    match &rig.bearing("b3").unwrap().stiffness {
        BearingStiffness::Hertz(h) => {
            assert_eq!(h.n_balls, 9);
            assert!(
                close(h.contact_stiffness, 1e10) && close(h.clearance_m, 5e-6) && close(h.ball_diameter_m, 7.94e-3)
            );
            assert!(
                h.pitch_diameter_m.is_some_and(|d| close(d, 39e-3)),
                "{:?}",
                h.pitch_diameter_m
            );
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(rig.bearing("b1").unwrap().support, Support::Housing("h1".into()));
    assert!(close(rig.bearing("b1").unwrap().position_m.z, -0.03));
    assert!(close(rig.shafts()[0].length_m(), 0.295));
    assert_eq!(rig.couplings().len(), 2);
    assert!(close(rig.total_polar_inertia_kg_m2("load"), 1.05e-2));
    assert!(close(rig.drive().speed_drift_rad_per_s2, 0.5 * 2.0 * PI / 60.0));
    assert_eq!(
        rig.channels(),
        vec!["h_x", "h_y", "h_z", "tacho", "dte1", "mesh_force", "b3_fx", "b3_fy"]
    );
}

/// Contact ratio of Table 1 of seed 002 (1.76), given to two decimals.
const TABLE_CONTACT_RATIO_TOL: f64 = 0.01;
/// Mesh frequencies the seeds state, rounded to about 0.1 %.
const STATED_FREQUENCY_REL_TOL: f64 = 2e-3;

/// Mesh frequency, Hz, of the first mesh, its pinion turning at the drive's
/// input speed (directly or through a coupling).
fn mesh_frequency_hz(rig: &Rig) -> f64 {
    rig.drive().speed_rad_per_s / (2.0 * PI) * rig.meshes()[0].spec.pinion.teeth as f64
}

#[test]
fn seed_002_scene_reproduces_its_tables() {
    let rig = scene::load(&repo("scenes/seed002_mohammed.urdf")).unwrap_or_else(|e| panic!("{e}"));
    let m = rig.mesh("main").unwrap();
    let geo = geartwin::gear::MeshGeometry::new(&m.spec.pinion, &m.spec.gear, m.spec.centre_distance_m).unwrap();
    assert!(
        (geo.contact_ratio() - 1.76).abs() < TABLE_CONTACT_RATIO_TOL,
        "{}",
        geo.contact_ratio()
    );
    assert!(close(m.friction_coefficient.unwrap(), 0.06));
    assert!((mesh_frequency_hz(&rig) / 2000.0 - 1.0).abs() < STATED_FREQUENCY_REL_TOL);
    assert!(close(rig.couplings()[0].torsional_stiffness_n_m_per_rad, 1e4));
    assert!(close(rig.drive().torque_n_m, 50.0) && close(rig.drive().load_torque_n_m, 125.0));
}

#[test]
fn seed_003_crack_is_on_the_gear_over_the_left_half_of_the_face() {
    let rig = scene::load(&repo("scenes/seed003_nonuniform.urdf")).unwrap_or_else(|e| panic!("{e}"));
    let m = rig.mesh("main").unwrap();
    assert!(close(m.spec.pinion.face_width_m, 0.175) && close(m.spec.gear.face_width_m, 0.136));
    assert_eq!((m.spec.pinion.teeth, m.spec.gear.teeth), (23, 120));
    let (_, crack) = &m.spec.gear_faults.cracks[0];
    assert!(close(crack.across_face.scale_at(0.25), 1.0) && crack.across_face.scale_at(0.75).abs() < UNIT_SCALED);
    assert!((mesh_frequency_hz(&rig) / 260.0 - 1.0).abs() < STATED_FREQUENCY_REL_TOL);
    assert_eq!(rig.bearings().len(), 4);
    assert!(rig.bearings().iter().all(|b| matches!(b.support, Support::Housing(_))));
}

#[test]
fn seed_004_and_001_mesh_frequencies_match_the_seeds() {
    let rig = scene::load(&repo("scenes/seed004_ratio1.urdf")).unwrap_or_else(|e| panic!("{e}"));
    assert!((mesh_frequency_hz(&rig) / 620.8 - 1.0).abs() < STATED_FREQUENCY_REL_TOL);
    let rig = scene::load(&repo("scenes/seed001_digital.urdf")).unwrap_or_else(|e| panic!("{e}"));
    assert!((mesh_frequency_hz(&rig) / (14.0 * 16.0) - 1.0).abs() < STATED_FREQUENCY_REL_TOL);
    assert_eq!(rig.shafts().len(), 2);
    assert!(close(rig.shafts()[0].length_m(), 0.295));
    let ky: Vec<f64> = rig
        .bearings_on("output")
        .map(|b| match &b.stiffness {
            BearingStiffness::Linear(k) => k[(1, 1)],
            _ => f64::NAN,
        })
        .collect();
    assert!(ky.iter().all(|k| close(*k, 17785.13)));
}
