//! `geartwin update` and `geartwin diagnose` on the real SpectraQuest
//! recordings as they are (issue 5 §3): gzipped CSV, no tacho, estimated
//! sample rate, unknown unit, a two-stage train.

mod cli_util;

use cli_util::{num, real, run, tmp_dir};

#[test]
fn update_on_a_healthy_recording_improves_the_fit_at_another_load_and_diagnose_reports() {
    let (Some(h0), Some(h50), Some(b50)) = (real("h30hz0.csv.gz"), real("h30hz50.csv.gz"), real("b30hz50.csv.gz"))
    else {
        return;
    };
    let dir = tmp_dir("real-train");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/spectraquest_gfd.urdf");
    let updated = dir.join("updated.urdf");
    let plot = dir.join("mesh_lines.png");
    let out = run(&[
        "update",
        scene,
        h0.to_str().unwrap(),
        "--check",
        h50.to_str().unwrap(),
        "--out",
        updated.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let cal_path = dir.join("updated.calibration.json");
    let cal: serde_json::Value = serde_json::from_slice(&std::fs::read(&cal_path).unwrap()).unwrap();
    // The check recording (50 % load) was not fitted on: the updated model
    // must fit its mesh harmonics better than the nominal one with the same
    // carried gains. Measured: 15.84 → 11.27 dB RMS. The bar, 1 dB, is what
    // an update must at least bring to count as one.
    let carried = &cal["checks"][0]["carried_db"];
    let (before, after) = (num(&carried[0], "before"), num(&carried[1], "after"));
    assert!(after < before - 1.0, "check: {before} -> {after} dB RMS");
    // The rate check: the first mesh line at 0 % load puts the input at
    // 29.755 Hz with the sidecar's 12.8 kHz (data README: 0.0744 cycles per
    // sample → 952 Hz); the nominal 30 Hz would need 12.9 kHz.
    let input_hz = num(&cal["rate_check"]["input_hz"], "input_hz");
    assert!((input_hz - 952.16 / 32.0).abs() < 0.01, "{input_hz}");
    assert!(std::fs::metadata(&plot).unwrap().len() > 10_000);

    let diag = dir.join("diag");
    let out = run(&[
        "diagnose",
        updated.to_str().unwrap(),
        b50.to_str().unwrap(),
        "--calibration",
        cal_path.to_str().unwrap(),
        "--out",
        diag.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(diag.join("report.json")).unwrap()).unwrap();
    for key in [
        "verdict",
        "mismatches",
        "findings",
        "calibration",
        "fit",
        "shaft_levels",
    ] {
        assert!(report.get(key).is_some(), "report.json lacks {key}");
    }
    // Every channel and shaft has its level (4 channels × 3 shafts).
    assert_eq!(report["shaft_levels"].as_array().unwrap().len(), 12);
    for f in ["before.csv", "after.csv", "report.html", "levels.png"] {
        assert!(diag.join(f).is_file(), "{f} missing");
    }
    // The before/after signals hold the recording's samples (b30hz50: 94208).
    let before = std::fs::read_to_string(diag.join("before.csv")).unwrap();
    assert_eq!(before.lines().count(), 94_208 + 1);
}

#[test]
fn a_two_stage_scene_without_a_calibration_is_refused_with_the_way_to_get_one() {
    let Some(b0) = real("b30hz0.csv.gz") else {
        return;
    };
    let dir = tmp_dir("real-train-refused");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/spectraquest_gfd.urdf");
    let out = run(&[
        "diagnose",
        scene,
        b0.to_str().unwrap(),
        "--out",
        dir.join("d").to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("2 meshes") && err.contains("--calibration"), "{err}");
    assert!(!dir.join("d").exists(), "nothing may be written");
}
