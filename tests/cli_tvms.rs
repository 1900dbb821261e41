//! `geartwin tvms` as a user runs it: outputs written whole, bad input named.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_geartwin"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("geartwin-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn tvms_writes_csv_png_and_json_summary() {
    let (csv, png) = (tmp("k.csv"), tmp("k.png"));
    let out = bin()
        .args(["tvms", "scenes/rig_a_cracked.urdf", "--json", "--out"])
        .arg(&csv)
        .arg("--plot")
        .arg(&png)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "contact_ratio",
        "mesh_stiffness_mean_n_per_m",
        "mesh_stiffness_max_n_per_m",
        "mesh_stiffness_min_n_per_m",
        "single_pair_max_n_per_m",
        "static_te_mean_um",
        "static_te_peak_to_peak_um",
        "tip_corner_static_te_mean_um",
        "tip_corner_static_te_peak_to_peak_um",
    ] {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key} missing in {v}");
    }
    // The corner pairs share the load: a lower static TE than the conjugate
    // law's (tests/lumped_static_te.rs checks its value against lumped6).
    assert!(v["tip_corner_static_te_mean_um"].as_f64() < v["static_te_mean_um"].as_f64());
    // Rig A ε_α = 1.712 (sheet), and the cracked scene sweeps a pinion revolution.
    assert!((v["contact_ratio"].as_f64().unwrap() - 1.712).abs() < 0.002);
    assert!((v["span_rad"].as_f64().unwrap() - 2.0 * std::f64::consts::PI).abs() < 1e-9);
    let text = std::fs::read_to_string(&csv).unwrap();
    let steps = v["steps"].as_u64().unwrap() as usize;
    assert_eq!(text.lines().count(), steps + 1);
    assert!(text.starts_with("angle_rad,angle_deg,mesh_stiffness_n_per_m"));
    assert!(text.lines().next().unwrap().contains(",tip_corner_static_te_um,"));
    let png_bytes = std::fs::read(&png).unwrap();
    assert_eq!(&png_bytes[1..4], b"PNG");
}

#[test]
fn bad_scene_error_names_the_file_and_writes_nothing() {
    let csv = tmp("never.csv");
    let _ = std::fs::remove_file(&csv);
    let out = bin()
        .args(["tvms", "tests/data/scenes/bad/missing_attribute.urdf", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("missing_attribute.urdf") && err.contains("attribute"),
        "{err}"
    );
    assert!(!csv.exists());
}

#[test]
fn unknown_mesh_is_named_with_the_choices() {
    let out = bin()
        .args(["tvms", "scenes/rig_a.urdf", "--mesh", "nope"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("nope") && err.contains("main"), "{err}");
}
