//! The lumped models built from the shipped scenes match the data they state.

use std::path::Path;

use geartwin::lumped::{modes, Lumped6, Lumped6Params, Lumped8};
use geartwin::scene;
use geartwin::stiffness::TvmsOptions;

fn scene(name: &str) -> scene::Rig {
    scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name)).unwrap()
}

#[test]
fn rig_a_scene_gives_the_rig_a_sheet_model() {
    let m = Lumped6::from_rig(&scene("rig_a.urdf"), "main", &TvmsOptions::default()).unwrap();
    let sheet = Lumped6Params::rig_a();
    assert_eq!(m.params.pinion, sheet.pinion);
    assert_eq!(m.params.gear, sheet.gear);
    assert_eq!(m.params.pinion_support, sheet.pinion_support);
    assert_eq!(m.params.gear_support, sheet.gear_support);
    // 1800 rpm and 40 N·m after unit conversion (rounding of the rpm only).
    assert!((m.params.operating.pinion_speed_rad_s - sheet.operating.pinion_speed_rad_s).abs() < 1e-9);
    assert_eq!(m.params.operating.pinion_torque_nm, 40.0);
    assert_eq!(m.params.mesh.damping_ratio, 0.07);
    assert_eq!(
        m.params.mesh.backlash_m, None,
        "zero backlash in the scene: back flanks not modelled"
    );
    // Natural frequencies of rig A's 6-DOF model at its mean mesh stiffness
    // (values of this model; the x modes are √(k/m) exactly).
    let f = modes(&m).unwrap().frequencies_hz;
    let expected = [0.0, 1127.2, 1154.6, 2856.2, 3393.2, 11925.8];
    for (a, b) in f.iter().zip(expected) {
        // Printed to 0.1 Hz above.
        assert!((a - b).abs() < 0.1, "modes {f:?}");
    }
}

#[test]
fn seed002_scene_builds_the_eight_dof_model() {
    let rig = scene("seed002_mohammed.urdf");
    let m = Lumped8::from_rig(&rig, "main", &TvmsOptions::default()).unwrap();
    assert_eq!(m.params.motor_inertia_kg_m2, 0.0021);
    assert_eq!(m.params.load_inertia_kg_m2, 0.0105);
    assert_eq!(m.params.input_coupling.stiffness_nm_per_rad, 1e4);
    assert_eq!(m.params.pair.mesh.friction_coefficient, 0.06);
    // Couplings of 1e4 N·m/rad on 2.1e-3 kg·m² motor: a low torsional mode
    // ~√(k/I_m)/2π ≈ 350 Hz appears below the gear-pair modes.
    let f = modes(&m).unwrap().frequencies_hz;
    assert_eq!(f[0], 0.0);
    assert!(f[1] > 10.0 && f[1] < 1000.0, "{f:?}");
    // The 6-DOF model refuses a drive that acts through couplings.
    let e = Lumped6::from_rig(&rig, "main", &TvmsOptions::default()).unwrap_err();
    assert!(e.to_string().contains("Lumped8"), "{e}");
}

#[test]
fn an_unknown_mesh_is_named_with_the_ones_there_are() {
    let e = Lumped6::from_rig(&scene("rig_a.urdf"), "nope", &TvmsOptions::default()).unwrap_err();
    assert!(
        e.to_string().contains("no mesh `nope`") && e.to_string().contains("main"),
        "{e}"
    );
}

/// A scene's `<unbalance>` reaches every lumped model built from it, as the
/// gear body's mass centre off its axis (the rigid body's physics; the
/// rotating-force form is the diagnosis's textbook alternative only).
#[test]
fn a_scene_unbalance_reaches_every_lumped_model_as_a_mass_centre() {
    use geartwin::lumped::{lumped12_from_rig, Lumped18, MassUnbalance, UnbalanceForm, UnbalancedBody};
    let with = |name: &str| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
        let text = std::fs::read_to_string(&path).unwrap().replace(
            "    <drive ",
            "    <unbalance gear=\"gear\" unbalance=\"100 g*mm\" phase=\"-30 deg\"/>\n    <drive ",
        );
        scene::load_str(&text, &path).unwrap()
    };
    let want = [MassUnbalance {
        body: UnbalancedBody::Gear,
        unbalance_kg_m: 1e-4,
        phase_rad: (-30f64).to_radians(),
        form: UnbalanceForm::MassCentre,
    }];
    let tvms = TvmsOptions::default();
    let close = |got: &[MassUnbalance]| {
        got.len() == 1
            && got[0].body == want[0].body
            && got[0].form == want[0].form
            && (got[0].unbalance_kg_m - 1e-4).abs() < 1e-18
            && (got[0].phase_rad - want[0].phase_rad).abs() < 1e-15
    };
    let rig_a = with("scenes/rig_a.urdf");
    assert!(close(&Lumped6::from_rig(&rig_a, "main", &tvms).unwrap().unbalance));
    let rig_a18 = with("assets/recordings/rig_a_lumped18.urdf");
    assert!(close(&Lumped18::from_rig(&rig_a18, "main", &tvms).unwrap().unbalance));
    let seed002 = with("scenes/seed002_mohammed.urdf");
    assert!(close(
        &Lumped8::from_rig(&seed002, "main", &tvms).unwrap().pair.unbalance
    ));
    let seed002_12 = with("scenes/seed002_mohammed_12dof.urdf");
    assert!(close(&lumped12_from_rig(&seed002_12, "main", &tvms).unwrap().unbalance));
    // And the scene without it has none.
    assert!(Lumped6::from_rig(&scene("rig_a.urdf"), "main", &tvms)
        .unwrap()
        .unbalance
        .is_empty());
}
