//! A small kinematic error enters the lumped model linearly: the mesh force
//! k(t)(δ + e(θ)) is linear in e while every pair stays in contact, so the
//! change of the recorded acceleration is linear in the eccentricity vector
//! (e cos φ, e sin φ). The diagnosis fits eccentricities on that property
//! (two runs at phases 0 and 90°, least squares). It holds only because the
//! accelerometer samples are means over the sample period: point samples of
//! the stepwise mesh force aliased each pair's entry and exit step by an amount
//! that jumps as the step crosses a sample instant, and a 1 µm run-out then
//! changed the lines of rig A by as much as their own floor (~0.6 m/s²).

use std::path::Path;

use geartwin::lumped::{simulate, Lumped6, SimOptions};
use geartwin::scene;
use geartwin::stiffness::TvmsOptions;

const FS: f64 = 204_800.0;
/// Rig A: pinion at 30 Hz, mesh at 690 Hz.
const F_PINION: f64 = 30.0;
const F_MESH: f64 = 690.0;

/// acc_y of rig A's lumped6 with a pinion eccentricity (µm, deg), 0.5 s.
fn acc_y(eccentricity: Option<(f64, f64)>) -> Vec<f64> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf");
    let mut text = std::fs::read_to_string(&path).unwrap();
    let name = match eccentricity {
        Some((um, deg)) => {
            let el = format!(r#"    <eccentricity gear="pinion" eccentricity="{um} um" phase="{deg} deg"/>"#);
            text = text.replace("    <drive ", &format!("{el}\n    <drive "));
            format!("rig_a_ecc_{um}_{deg}.urdf")
        }
        None => "rig_a_plain.urdf".into(),
    };
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("eccentricity_linear");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    let rig = scene::load(&file).unwrap();
    let m = Lumped6::from_rig(&rig, "main", &TvmsOptions::default()).unwrap();
    let s = simulate(&m, &SimOptions::new(0.5, FS)).unwrap();
    s.recording.samples("acc_y").unwrap().to_vec()
}

/// Complex DFT line of x at f (a whole number of cycles in 0.5 s), m/s².
fn line(x: &[f64], f: f64) -> (f64, f64) {
    let (mut re, mut im) = (0.0, 0.0);
    for (i, v) in x.iter().enumerate() {
        let w = std::f64::consts::TAU * f * i as f64 / FS;
        re += v * w.cos();
        im -= v * w.sin();
    }
    let n = x.len() as f64;
    (2.0 * re / n, 2.0 * im / n)
}

#[test]
fn the_response_to_a_pinion_eccentricity_is_linear_in_its_vector() {
    let base = acc_y(None);
    let delta = |e: (f64, f64)| -> Vec<f64> { acc_y(Some(e)).iter().zip(&base).map(|(a, b)| a - b).collect() };
    let (d0, d90, d45, d0x2) = (
        delta((1.0, 0.0)),
        delta((1.0, 90.0)),
        delta((1.0, 45.0)),
        delta((2.0, 0.0)),
    );
    // The sidebands k f_m ± f_p of the strong 4th and 5th mesh harmonics: the
    // lines the pinion's TSA holds. 2 % of each line: the residual is the
    // second-order phase modulation of the mesh harmonics (measured 0.06–0.5 %;
    // with point samples the errors were of the order of the lines themselves).
    let mut checked = 0;
    for k in [4.0, 5.0] {
        for side in [-1.0, 1.0] {
            let f = k * F_MESH + side * F_PINION;
            let (a0, a90, a45, a2) = (line(&d0, f), line(&d90, f), line(&d45, f), line(&d0x2, f));
            let size = a0.0.hypot(a0.1);
            assert!(size > 0.05, "{f} Hz: a 1 µm run-out gives only {size} m/s²");
            let s = std::f64::consts::FRAC_1_SQRT_2;
            let superposed = ((a0.0 + a90.0) * s, (a0.1 + a90.1) * s);
            let sup_err = (a45.0 - superposed.0).hypot(a45.1 - superposed.1) / size;
            let hom_err = (a2.0 - 2.0 * a0.0).hypot(a2.1 - 2.0 * a0.1) / (2.0 * size);
            eprintln!("{f} Hz: |Δ| {size:.4} m/s², superposition {sup_err:.4}, homogeneity {hom_err:.4}");
            assert!(sup_err < 0.02 && hom_err < 0.02, "{f} Hz: {sup_err}, {hom_err}");
            checked += 1;
        }
    }
    assert_eq!(checked, 4);
}
