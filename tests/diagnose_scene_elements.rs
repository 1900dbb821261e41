//! A finding's scene element (`Effect::scene_element`, report.json's
//! `scene_element`): loaded into rig A's scene, it gives the models what the
//! diagnosis's `Effect::apply` gave them — the same mesh stiffness and
//! kinematic error of every loaded pair over the hunting period's angles, and
//! the same unbalance — so a user can keep the finding in the rig's twin.

use std::f64::consts::TAU;
use std::path::Path;

use geartwin::diagnose::effects::{Effect, Shaft};
use geartwin::diagnose::model::{ModelChoice, ModelSpec};
use geartwin::gear::MeshSpec;
use geartwin::lumped::{Lumped6, UnbalanceForm};
use geartwin::scene;
use geartwin::stiffness::{MeshStiffness, TvmsOptions};

/// Loaded pairs at 23·84 angles over two pinion turns: (stiffness N/m, kinematic error m).
fn pairs(spec: &MeshSpec) -> Vec<(f64, f64)> {
    let ms = MeshStiffness::new(spec, &TvmsOptions::default()).unwrap();
    let (mut scratch, mut out, mut all) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..23 * 84 {
        ms.pairs_at(2.0 * TAU * (i as f64 + 0.5) / (23.0 * 84.0), &mut scratch, &mut out);
        all.extend(out.iter().map(|p| (p.stiffness_n_per_m, p.kinematic_error_m)));
    }
    all
}

#[test]
fn a_findings_scene_element_gives_the_models_what_the_diagnosis_applied() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf");
    let text = std::fs::read_to_string(&path).unwrap();
    let rig = scene::load_str(&text, &path).unwrap();
    let nominal = ModelSpec::nominal(&rig, "main", ModelChoice::Lumped6).unwrap();
    let effects = [
        Effect::GearEccentricity {
            shaft: Shaft::Pinion,
            eccentricity_m: 5.53e-6,
            phase_rad: 42.2f64.to_radians(),
        },
        Effect::GearEccentricity {
            shaft: Shaft::Gear,
            eccentricity_m: 5.79e-6,
            phase_rad: -158.8f64.to_radians(),
        },
        Effect::MassUnbalance {
            shaft: Shaft::Pinion,
            unbalance_kg_m: 2.068e-5,
            phase_rad: 248.7f64.to_radians(),
            form: UnbalanceForm::MassCentre,
        },
        Effect::ToothCrack {
            shaft: Shaft::Gear,
            tooth: 50,
            depth_m: 1.51e-3,
        },
        Effect::ToothPitting {
            shaft: Shaft::Pinion,
            tooth: 12,
            area_m2: 19.63e-6,
        },
        Effect::ToothBreakage {
            shaft: Shaft::Pinion,
            tooth: 17,
            height_lost_m: 0.601e-3,
        },
        Effect::ProfileDeviation {
            shaft: Shaft::Pinion,
            slope_m: -2.2e-6,
            form_m: 1.0e-6,
        },
    ];
    for effect in effects {
        let element = effect
            .scene_element(&nominal)
            .unwrap_or_else(|| panic!("{}: no scene element", effect.name()));
        println!("{}: {element}", effect.name());
        let with = scene::load_str(
            &text.replace("    <drive ", &format!("    {element}\n    <drive ")),
            &path,
        )
        .unwrap_or_else(|e| panic!("{element}: {e}"));
        let mut applied = nominal.clone();
        effect.apply(&mut applied).unwrap();
        let (a, b) = (
            pairs(applied.mesh_spec().unwrap()),
            pairs(&with.mesh("main").unwrap().spec),
        );
        assert_eq!(a.len(), b.len(), "{element}: loaded pairs");
        // The element's numbers are printed to six significant digits in
        // mm, µm, g·mm, degrees: the same model to that rounding (1e-6
        // relative on a pair's stiffness, 1e-11 m on its kinematic error).
        for ((ka, ea), (kb, eb)) in a.iter().zip(&b) {
            assert!(
                (ka - kb).abs() <= 1e-6 * ka.abs().max(1.0),
                "{element}: stiffness {ka} vs {kb}"
            );
            assert!((ea - eb).abs() <= 1e-11, "{element}: kinematic error {ea} vs {eb}");
        }
        let from_scene = Lumped6::from_rig(&with, "main", &TvmsOptions::default())
            .unwrap()
            .unbalance;
        assert_eq!(from_scene.len(), applied.unbalance.len(), "{element}: unbalances");
        for (u, v) in from_scene.iter().zip(&applied.unbalance) {
            assert!(u.body == v.body && u.form == v.form, "{element}: {u:?} vs {v:?}");
            assert!((u.unbalance_kg_m - v.unbalance_kg_m).abs() < 1e-6 * v.unbalance_kg_m);
            assert!((u.phase_rad - v.phase_rad).abs() < 1e-6);
        }
    }
    // No element where the scene has none.
    let rotating = Effect::MassUnbalance {
        shaft: Shaft::Pinion,
        unbalance_kg_m: 0.02,
        phase_rad: 0.0,
        form: UnbalanceForm::RotatingForce,
    };
    assert!(rotating.scene_element(&nominal).is_none());
}
