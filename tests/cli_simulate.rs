//! `geartwin simulate` as a user runs it: a recording that reads back like a
//! real one, the model's modes, and clear errors.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_geartwin"))
}

/// Runs `geartwin simulate ARGS --out OUT`.
fn simulate_to(args: &[&str], out: &std::path::Path) -> std::process::Output {
    bin().arg("simulate").args(args).arg("--out").arg(out).output().unwrap()
}

/// 0.2 s of rig A after 0.05 s of settling, with the DTE channel and `extra` arguments.
fn rig_a_with_dte(extra: &[&str], out: &std::path::Path) -> std::process::Output {
    let mut args = vec![
        "scenes/rig_a.urdf",
        "--duration",
        "0.2",
        "--settle",
        "0.05",
        "--with-dte",
    ];
    args.extend_from_slice(extra);
    simulate_to(&args, out)
}

/// The error output of `geartwin simulate ARGS`, which must fail.
fn refused(args: &[&str]) -> String {
    let out = bin().arg("simulate").args(args).output().unwrap();
    assert!(!out.status.success(), "simulate {args:?} succeeded");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("geartwin-sim-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn rig_a_recording_reads_back_with_the_sheets_channels() {
    let csv = tmp("rig_a.csv");
    // Conjugate contact only, as the TVMS module's static TE assumes.
    let out = rig_a_with_dte(&["--no-corner-contact"], &csv);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rec = geartwin::record::read(&csv).unwrap();
    // Rig A sheet: 25.6 kHz, channels acc_x, acc_y, tacho (+ dte asked for).
    assert!((rec.sample_rate_hz - 25600.0).abs() < 1e-9);
    assert_eq!(rec.len(), 5120);
    let names: Vec<&str> = rec.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["acc_x", "acc_y", "tacho", "dte"]);
    // 1800 rpm for 0.2 s: 6 revolutions, a pulse at t = 0 and then one per 1/30 s.
    let pulses = rec.samples("tacho").unwrap().iter().filter(|v| **v > 0.5).count();
    assert!((6..=7).contains(&pulses), "{pulses} pulses");
    // Mean DTE = mean static TE under 40 N·m (geartwin tvms: 5.99 µm); the
    // dynamic mean differs from the static one by the TVMS ripple's second-order
    // effect only, well under 2 %. (With the extended contact, the default, more
    // pairs share the load and the mean falls to 5.5 µm: tests/contact_rig_a.rs
    // holds it against the contact model's.)
    let dte = rec.samples("dte").unwrap();
    let mean = dte.iter().sum::<f64>() / dte.len() as f64;
    assert!((mean / 5.989e-6 - 1.0).abs() < 0.02, "mean DTE {mean}");
    assert_eq!(rec.operating_point.pinion_speed_rpm.map(f64::round), Some(1800.0));
}

#[test]
fn modes_are_printed_with_their_dominant_coordinate() {
    let out = bin()
        .args([
            "simulate",
            "scenes/rig_a.urdf",
            "--modes",
            "--duration",
            "0.01",
            "--settle",
            "0",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    // Six coordinates: one rigid rotation (0 Hz) and five elastic modes.
    assert_eq!(text.matches(" Hz  dominated by ").count(), 6, "{text}");
    assert!(text.contains("rigid-body rotation"));
}

#[test]
fn lumped8_needs_couplings_and_says_so() {
    let err = refused(&["scenes/rig_a.urdf", "--model", "lumped8", "--duration", "0.01"]);
    assert!(err.contains("rig_a.urdf") && err.contains("coupling"), "{err}");
}

#[test]
fn operating_mesh_geometry_is_recorded_and_refused_where_a_model_has_none() {
    // `--mesh-geometry operating`: lumped6 reads its mesh at the loaded centre
    // distance (rig A: +12.7 µm), whose path of contact is 0.6 % shorter: less
    // double contact, a lower mean stiffness, a mean DTE 0.6 % higher
    // (tests/contact_rig_a.rs: 6.013 against 5.980 µm over 0.5 s); between
    // 0.2 and 1 % here, and the sidecar says which geometry ran. Conjugate
    // contact, as that figure: with the extended contact (the default) the
    // corners carry on beyond the shorter path's ends, and the mean rises
    // by 0.14 % only.
    let run = |geometry: &str, name: &str| {
        let csv = tmp(name);
        let out = rig_a_with_dte(&["--mesh-geometry", geometry, "--no-corner-contact"], &csv);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        geartwin::record::read(&csv).unwrap()
    };
    let (nominal, operating) = (run("nominal", "nominal.csv"), run("operating", "operating.csv"));
    let mean_dte = |r: &geartwin::record::Recording| {
        let d = r.samples("dte").unwrap();
        d.iter().sum::<f64>() / d.len() as f64
    };
    let rise = mean_dte(&operating) / mean_dte(&nominal) - 1.0;
    assert!((0.002..0.01).contains(&rise), "mean DTE rises by {rise}");
    assert_eq!(
        operating
            .operating_point
            .extra
            .get("mesh_geometry")
            .and_then(|v| v.as_str()),
        Some("operating")
    );
    assert!(!nominal.operating_point.extra.contains_key("mesh_geometry"));
    let err = refused(&[
        "scenes/rig_a.urdf",
        "--model",
        "lumped12",
        "--mesh-geometry",
        "operating",
    ]);
    assert!(err.contains("lumped6 and lumped8"), "{err}");
}

#[test]
fn negative_duration_is_refused() {
    let out = bin()
        .args(["simulate", "scenes/rig_a.urdf", "--duration=-1"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--duration"));
}

#[test]
fn contact_model_writes_the_same_recording_as_the_lumped_models() {
    // Issue 4: `--model contact` gives the same probes and files. 0.05 s after
    // 0.02 s of settling: 1280 samples at 25.6 kHz, the sheet's channels.
    let csv = tmp("rig_a_contact.csv");
    let args = [
        "scenes/rig_a.urdf",
        "--model",
        "contact",
        "--duration",
        "0.05",
        "--settle",
        "0.02",
        "--with-dte",
    ];
    let out = simulate_to(&args, &csv);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("µs/step"), "{text}");
    let rec = geartwin::record::read(&csv).unwrap();
    assert_eq!(rec.len(), 1280);
    let names: Vec<&str> = rec.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["acc_x", "acc_y", "tacho", "dte"]);
    // With tip-corner contact the mean approach is below the lumped model's
    // 5.99 µm (extended contact, tests/contact_rig_a.rs) but of its size.
    let dte = rec.samples("dte").unwrap();
    let mean = dte.iter().sum::<f64>() / dte.len() as f64;
    assert!(mean > 4.5e-6 && mean < 5.99e-6, "mean DTE {mean}");
}

#[test]
fn contact_model_refuses_a_rig_it_cannot_take_and_says_why() {
    // This two-stage rig's first stage has a coupling beyond its motor–pinion
    // and gear–load ones (`c_out`, on the second stage): the contact model
    // names the element that it cannot take. (Its coupled bearing `b2` was
    // refused here before the models took coupled supports.)
    let out = bin()
        .args([
            "simulate",
            "tests/data/scenes/good/two_stage_all_features.urdf",
            "--model",
            "contact",
            "--duration",
            "0.01",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("two_stage_all_features.urdf") && err.contains("coupling `c_out`"),
        "{err}"
    );
}
