//! The diagnosis's tip relief calibration (issue 5 §2 step 3,
//! `diagnose::calibrate::calibrate_relief`): rig A recordings made by
//! lumped18 (`assets/recordings/rig_a_lumped18.urdf`) of teeth with a linear
//! tip relief on both gears, the 2 s control's noise (10 %) and speed drift,
//! diagnosed by lumped6 on `scenes/rig_a.urdf`, whose teeth have none.
//! Before the relief was calibrated, the long relief's recording gave a pinion
//! profile deviation at confidence 0.99 and a gear support at 0.88 (fit 6.67
//! → 0.090), and a 10 µm relief over 2.1 mm a housing resonance at 188 Hz at
//! 0.999 (fit 44.9 → 0.29): neither contact law holds a relieved tooth.

use std::path::Path;

use geartwin::diagnose::concealed::{ci_cases, clean_run_with_contact, recording};
use geartwin::diagnose::{diagnose, DiagnoseOptions, Diagnosis, ModelChoice, ModelSpec};
use geartwin::gear::{ProfileDeviation, TeethSelection};

/// The bar for a recording of the rig as the scene describes it: no
/// finding above confidence 0.5 (a relief is a calibration, never a finding).
const CONTROL_CONFIDENCE: f64 = 0.5;
/// The parameter target: within 20 %.
const PARAMETER_TOLERANCE: f64 = 0.20;

/// The lumped18 scene with a linear relief of `c_a_um` over `length_mm` on
/// every tooth of both gears.
fn relieved_rig18(c_a_um: f64, length_mm: f64) -> geartwin::scene::Rig {
    let path = Path::new("assets/recordings/rig_a_lumped18.urdf");
    let text = std::fs::read_to_string(path).unwrap();
    let faults: String = ["pinion", "gear"]
        .iter()
        .map(|g| {
            format!(
                "<fault gear=\"{g}\" tooth=\"all\"><profile_deviation tip_relief=\"{c_a_um} um\" \
                 tip_relief_length=\"{length_mm} mm\"/></fault>\n"
            )
        })
        .collect();
    let edited = text.replacen("</geartwin>", &format!("{faults}</geartwin>"), 1);
    assert_ne!(edited, text);
    geartwin::scene::load_str(&edited, path).unwrap()
}

fn diagnose_relieved(c_a_um: f64, length_mm: f64) -> Diagnosis {
    let rig18 = relieved_rig18(c_a_um, length_mm);
    let rig6 = geartwin::scene::load(Path::new("scenes/rig_a.urdf")).unwrap();
    let case = &ci_cases()[0];
    let fs = 25_600.0;
    let clean = clean_run_with_contact(&rig18, case, 2.0, fs, true).unwrap();
    let rec = recording(&rig18, &clean, case, fs).unwrap();
    diagnose(&rig6, &rec, &DiagnoseOptions::default(), &|_| {}).unwrap()
}

fn calibrated(d: &Diagnosis, parameter: &str) -> Option<f64> {
    d.calibration
        .iter()
        .find(|c| c.parameter == parameter)
        .map(|c| c.fitted)
}

/// Rig A's long relief, (ε_α − 1) p_b, against the closed form of the
/// standard pair (ISO 21771-1 eq. for g_α: √(r_a1² − r_b1²) + √(r_a2² −
/// r_b2²) − a sin α; p_b = π m cos α): 4.20 mm (ε_α = 1.712).
#[test]
fn rig_a_long_relief_is_its_path_of_contact_less_one_base_pitch() {
    let rig6 = geartwin::scene::load(Path::new("scenes/rig_a.urdf")).unwrap();
    let spec = ModelSpec::nominal(&rig6, "main", ModelChoice::Lumped6).unwrap();
    let (m, alpha, a) = (2e-3, 20f64.to_radians(), 107e-3);
    let path = |z: f64| {
        let (ra, rb) = (m * (z / 2.0 + 1.0), m * z / 2.0 * alpha.cos());
        (ra * ra - rb * rb).sqrt()
    };
    let g_alpha = path(23.0) + path(84.0) - a * alpha.sin();
    let p_b = std::f64::consts::PI * m * alpha.cos();
    let long = spec.long_tip_relief_m().unwrap();
    assert!(
        (long - (g_alpha - p_b)).abs() < 1e-9,
        "{long} against {}",
        g_alpha - p_b
    );
    assert!(!spec.has_tip_relief());
}

/// A long relief, 5 µm over 4.20 mm: calibrated, not found. Measured:
/// C_a 5.03 µm (+0.5 %), L_a 4.20 mm (the bound), no finding, fit 0.076 (the
/// same control without a relief: 0.076).
#[test]
fn a_long_tip_relief_is_calibrated_within_20_percent_and_is_no_finding() {
    let d = diagnose_relieved(5.0, 4.2025);
    check_relief(&d, 5e-6, 4.2025e-3);
}

/// A relief deeper than the deflection (rig A's ≈ 6.6 µm at 40 N·m), 7 µm
/// over 3.0 mm, between the search grid's points: the teeth part before the
/// path's end. Measured: C_a 7.24 µm (+3 %), L_a 2.78 mm (−7 %), no finding,
/// fit 0.131 (0.076 without a relief: lumped6's lift-off differs from the
/// 20-slice lumped18's). A first, coarser search (a 5 × 2 grid, then a
/// pattern search on J_A) landed at 9.2 µm over 4.2 mm and left a pinion
/// support stiffness at confidence 0.66: J is rugged in both parameters.
#[test]
fn a_relief_deeper_than_the_deflection_is_calibrated_within_20_percent() {
    let d = diagnose_relieved(7.0, 3.0);
    check_relief(&d, 7e-6, 3.0e-3);
}

fn check_relief(d: &Diagnosis, c_a_m: f64, length_m: f64) {
    for f in &d.findings {
        assert!(
            f.confidence < CONTROL_CONFIDENCE,
            "finding {:?} at {}",
            f.effect,
            f.confidence
        );
    }
    let c_a = calibrated(d, "tip_relief_m").expect("a tip relief calibrated");
    let l_a = calibrated(d, "tip_relief_length_m").expect("its length calibrated");
    assert!((c_a / c_a_m - 1.0).abs() < PARAMETER_TOLERANCE, "C_a {c_a}");
    assert!((l_a / length_m - 1.0).abs() < PARAMETER_TOLERANCE, "L_a {l_a}");
    assert_eq!(calibrated(d, "tip_corner_contact"), None, "{:?}", d.calibration);
    // Its scene elements, loaded into rig A's scene, give both gears that
    // relief (to their six printed digits).
    let elements = d
        .calibration
        .iter()
        .find_map(|c| c.scene_element.clone())
        .expect("the relief's scene elements");
    let path = Path::new("scenes/rig_a.urdf");
    let text = std::fs::read_to_string(path).unwrap();
    let rig = geartwin::scene::load_str(
        &text.replacen("</geartwin>", &format!("{elements}\n</geartwin>"), 1),
        path,
    )
    .unwrap();
    let spec = ModelSpec::nominal(&rig, "main", ModelChoice::Lumped6).unwrap();
    let mesh = spec.mesh_spec().unwrap();
    for faults in [&mesh.pinion_faults, &mesh.gear_faults] {
        let reliefs: Vec<_> = faults
            .deviations
            .iter()
            .filter_map(|(t, dev)| match dev {
                ProfileDeviation::TipRelief { c_a_m, length_m } if *t == TeethSelection::All => {
                    Some((*c_a_m, *length_m))
                }
                _ => None,
            })
            .collect();
        assert_eq!(reliefs.len(), 1, "{elements}");
        assert!((reliefs[0].0 / c_a - 1.0).abs() < 1e-5 && (reliefs[0].1 / l_a - 1.0).abs() < 1e-5);
    }
}

/// The relief search's short runs are scored on the mesh lines of the
/// pinion's first revolutions (`ShaftClock::pinion_prefix_lines`): a line
/// x = A cos(2π k u + φ) at pinion order k = 23 (u in revolutions, the speed
/// drifting by 1 %) gives X(23) = A e^{iφ} (the TSA's convention, g(u) =
/// Re Σ X(k) e^{2πiku}), to the cubic angle interpolation's 1e-4.
#[test]
fn pinion_prefix_lines_hold_a_mesh_line_with_its_amplitude_and_phase() {
    use geartwin::diagnose::sync::ShaftClock;
    let (fs, n) = (25_600.0, 25_600);
    // Pinion angle u(t) = f t + ½ a t² revolutions, f = 30 Hz, a = 0.3 Hz/s.
    let (f, a) = (30.0, 0.3);
    let u = |t: f64| f * t + 0.5 * a * t * t;
    let pulses: Vec<f64> = (0..29)
        .map(|m| (-f + (f * f + 2.0 * a * m as f64).sqrt()) / a)
        .collect();
    let clock = ShaftClock::new(pulses, [23, 84], fs, n).unwrap();
    let (amp, phase) = (3.0, 0.7);
    let x: Vec<f64> = (0..n)
        .map(|i| amp * (std::f64::consts::TAU * 23.0 * u(i as f64 / fs) + phase).cos())
        .collect();
    let lines = clock.pinion_prefix_lines(&x, 6).unwrap();
    let x23 = lines.coef[23];
    assert!((x23.norm() - amp).abs() < 1e-4 * amp, "|X(23)| {}", x23.norm());
    assert!((x23.arg() - phase).abs() < 1e-4, "arg X(23) {}", x23.arg());
    assert!(lines.coef[22].norm() < 1e-4 * amp && lines.coef[24].norm() < 1e-4 * amp);
    assert_eq!(lines.revolutions, 6);
}
