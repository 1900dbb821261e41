//! `geartwin simulate --rrd`: the `.rrd` file read back by the rerun Python SDK
//! of the matching version (tools/rrd_summary.py, in the venv tools/setup.sh
//! makes): the entity paths, the number of motion frames, probe samples, TVMS
//! points and images as logged, and values that agree with the CSV recording
//! and the rig's nominal motion. The tests fail (they do not skip) when the
//! venv is missing: run tools/setup.sh.
#![cfg(feature = "rerun")]

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_geartwin"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("geartwin-log-rrd-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The Python of the rerun venv (`GEARTWIN_VENV` or ~/.cache/geartwin-venv).
fn venv_python() -> PathBuf {
    let venv = std::env::var_os("GEARTWIN_VENV")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| Path::new(&h).join(".cache/geartwin-venv")))
        .expect("neither GEARTWIN_VENV nor HOME is set");
    let python = venv.join("bin/python");
    assert!(
        python.exists(),
        "{} is missing: tools/setup.sh installs the rerun-sdk venv these tests read .rrd files with",
        python.display()
    );
    python
}

/// What the rerun SDK reads from `rrd` (see tools/rrd_summary.py).
fn read_back(rrd: &Path) -> Value {
    let out = Command::new(venv_python())
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/rrd_summary.py"))
        .arg(rrd)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "rrd_summary.py: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn simulate(args: &[&str]) -> String {
    let out = bin()
        .arg("simulate")
        .arg("scenes/rig_a.urdf")
        .args(args)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Rig A's nominal pinion speed, rad/s (1800 rpm, rig A sheet).
const OMEGA: f64 = 1800.0 * std::f64::consts::TAU / 60.0;
/// The simulation's internal rate: 8 × the 25.6 kHz output (app::simulate::OVERSAMPLE).
const INTERNAL_HZ: f64 = 25_600.0 * 8.0;

#[test]
fn rig_a_rrd_reads_back_with_every_entity_and_sample_count_as_logged() {
    let rrd = tmp("rig_a.rrd");
    let csv = tmp("rig_a.csv");
    let duration = 0.2;
    simulate(&[
        "--duration",
        "0.2",
        "--settle",
        "0.05",
        "--with-dte",
        "--out",
        csv.to_str().unwrap(),
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    let summary = read_back(&rrd);
    let e = summary["entities"].as_object().unwrap();
    let mut paths: Vec<&str> = e.keys().map(String::as_str).filter(|p| !p.starts_with("/__")).collect();
    paths.sort();
    let mut expected = [
        "/world",
        "/world/ground",
        "/world/pinion",
        "/world/gear",
        "/world/pinion/gear_pinion",
        "/world/gear/gear_gear",
        "/world/pinion/shaft_pinion",
        "/world/gear/shaft_gear",
        "/probes/acc_x",
        "/probes/acc_y",
        "/probes/tacho",
        "/probes/dte",
        "/tvms/main/stiffness",
    ];
    expected.sort();
    assert_eq!(paths, expected);

    // Motion: every ⌈204 800 / 1000⌉ = 205th internal sample of the 0.2 s run,
    // k = 0, 205, …, i.e. ⌈40 960 / 205⌉ = 200 frames, the last at 199·205 / 204 800 s.
    let stride = (INTERNAL_HZ / 1000.0).ceil();
    let n_internal = duration * INTERNAL_HZ;
    let frames = (n_internal / stride).ceil() as u64;
    assert_eq!(frames, 200);
    for body in ["/world/pinion", "/world/gear"] {
        assert_eq!(e[body]["rows"]["sim_time"].as_u64(), Some(frames), "{body}");
        let last_ns = e[body]["range"]["sim_time"][1].as_f64().unwrap();
        // Timestamps are stored in whole nanoseconds.
        assert!((last_ns - (frames - 1) as f64 * stride / INTERNAL_HZ * 1e9).abs() <= 1.0);
    }
    // Links the model does not move have one static pose.
    assert_eq!(e["/world/ground"]["static_rows"].as_u64(), Some(1));

    // Probes at the full output rate: 0.2 s × 25 600 Hz, with the CSV's mean.
    let rec = geartwin::record::read(&csv).unwrap();
    assert_eq!(rec.len(), 5120);
    for c in &rec.channels {
        let p = &e[&format!("/probes/{}", c.name)];
        assert_eq!(p["rows"]["sim_time"].as_u64(), Some(5120), "{}", c.name);
        assert_eq!(p["scalars"]["count"].as_u64(), Some(5120));
        let mean = c.samples.iter().sum::<f64>() / c.samples.len() as f64;
        let scale = c.samples.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        // The CSV keeps its values to ~1e-9 relative (record::csv), rerun stores f64.
        assert!(
            (p["scalars"]["mean"].as_f64().unwrap() - mean).abs() <= 1e-8 * scale,
            "{}",
            c.name
        );
        assert_eq!(
            p["range"]["sim_time"][1].as_f64(),
            Some((5119.0 / 25_600.0 * 1e9f64).round())
        );
    }

    // TVMS: one pinion revolution at 64 points per mesh period, mean as `geartwin tvms` (3.317e8 N/m).
    let tvms = &e["/tvms/main/stiffness"];
    assert_eq!(tvms["rows"]["pinion_angle_mdeg"].as_u64(), Some(23 * 64));
    let k_mean = tvms["scalars"]["mean"].as_f64().unwrap();
    assert!((k_mean / 3.317e8 - 1.0).abs() < 0.01, "mean TVMS {k_mean}");

    // The last logged poses: the pinion has turned by −Ω t about z (it turns
    // about −z, motion::placement) and the gear by +Ω t z_p/z_g, each up to its
    // vibration and the speed governor's drift of the mean rotation (a few mrad,
    // lumped::params::DEFAULT_SPEED_CONTROL_HZ) plus f32 storage (~1e-7).
    let t = (frames - 1) as f64 * stride / INTERNAL_HZ;
    let turn = |body: &str| {
        let q = &e[body]["last"]["quaternion"];
        let (z, w) = (q[2].as_f64().unwrap(), q[3].as_f64().unwrap());
        2.0 * z.atan2(w)
    };
    let wrap = |a: f64| (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    const ANGLE_TOL: f64 = 5e-3;
    assert!(wrap(turn("/world/pinion") + OMEGA * t).abs() < ANGLE_TOL);
    // The gear's phase at t = 0 is its interlocking offset: compare the turn since the first frame.
    let gear_turn = wrap(turn("/world/gear") - gear_phase_at_zero());
    assert!(wrap(gear_turn - OMEGA * t * 23.0 / 84.0).abs() < ANGLE_TOL);
    let tr = &e["/world/gear"]["last"]["translation"];
    // The gear centre stays within its bearing deflection (~10 µm at 146 N·m) of 107 mm along x.
    assert!((tr[0].as_f64().unwrap() - 0.107).abs() < 1e-4 && tr[1].as_f64().unwrap().abs() < 1e-4);
}

/// The gear's rotation about +z at t = 0 in the nominal placement (motion::placement).
fn gear_phase_at_zero() -> f64 {
    let rig = geartwin::scene::load(Path::new("scenes/rig_a.urdf")).unwrap();
    let kin = geartwin::motion::RigKinematics::new(&rig).unwrap();
    let q = kin.nominal_pose("gear", 0.0).unwrap().rotation_xyzw;
    2.0 * q[2].atan2(q[3])
}

#[test]
fn one_second_of_rig_a_stays_a_few_megabytes() {
    // Issue 4: decimate the motion so that a 1 s run stays a few MB. Probes
    // are kept at the full 25.6 kHz (3 channels × 25 600 × 16 B ≈ 1.2 MB raw).
    let rrd = tmp("rig_a_1s.rrd");
    let text = simulate(&["--duration", "1", "--settle", "0.02", "--rrd", rrd.to_str().unwrap()]);
    assert!(text.contains("1000 motion frames"), "{text}");
    let bytes = std::fs::metadata(&rrd).unwrap().len();
    assert!(bytes < 5_000_000, "{bytes} bytes");
}

#[test]
fn frames_are_logged_as_png_images_on_sim_time() {
    let rrd = tmp("rig_a_frames.rrd");
    simulate(&[
        "--duration",
        "0.05",
        "--settle",
        "0.01",
        "--frames",
        "3",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    let summary = read_back(&rrd);
    let img = &summary["entities"]["/camera/image"];
    assert_eq!(img["rows"]["sim_time"].as_u64(), Some(3));
    assert!(img["components"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c == "EncodedImage:blob"));
    // First and last frames at the run's ends (the motion frames nearest to 0 and 0.05 s).
    let range = &img["range"]["sim_time"];
    assert_eq!(range[0].as_f64(), Some(0.0));
    assert!((range[1].as_f64().unwrap() - 0.05e9).abs() < 1e6);
}

#[test]
fn frames_without_rrd_and_a_failed_option_leave_no_file() {
    let out = bin()
        .args(["simulate", "scenes/rig_a.urdf", "--frames", "2", "--duration", "0.01"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("give --rrd too"));
    let rrd = tmp("never.rrd");
    let out = bin()
        .args(["simulate", "scenes/rig_a.urdf", "--duration", "-1", "--rrd"])
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(!rrd.exists());
}
