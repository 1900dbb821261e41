//! `geartwin demo` as a user runs it: every step's files exist and the index
//! links them.

use std::process::Command;

#[test]
fn demo_writes_every_output_and_an_index_that_links_them() {
    let dir = std::env::temp_dir().join(format!("geartwin-demo-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_geartwin"))
        // The 2 s control recording keeps the diagnosis step to seconds; the
        // default (the 4 s eccentricity case) is diagnosed in tests/diagnose_rig_a.rs.
        .args([
            "demo",
            "--duration",
            "0.1",
            "--recording",
            "assets/recordings/rig_a_control_2s.csv.gz",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    // Every linked file exists and is not empty.
    let mut links = 0;
    for part in index.split("href=\"").skip(1) {
        let target = &part[..part.find('"').unwrap()];
        if target.starts_with('#') {
            continue;
        }
        let len = std::fs::metadata(dir.join(target)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 0, "index links {target}, which is missing or empty");
        links += 1;
    }
    // 2 TVMS (CSV + PNG), 2 meshes, 3 runs (CSV + PNG), 2 comparisons, the
    // diagnosis (HTML, JSON, two CSV); the .rrd and the rendered frame with the
    // features that make them.
    let with_rrd = usize::from(cfg!(feature = "rerun"));
    let with_images = usize::from(cfg!(feature = "render"));
    assert!(links >= 18 + with_rrd + with_images, "{links} links");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("diagnosis/report.json")).unwrap()).unwrap();
    assert_eq!(report["verdict"], "no_significant_mismatch", "the control: {report}");
    assert_eq!(index.contains("rig_a_contact.rrd"), with_rrd == 1);
    assert_eq!(index.contains("rig_a_cracked_frame.png"), with_images == 1);
    let total = 9 + with_images;
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("[{total}/{total}]")), "progress: {err}");
}

#[test]
fn demo_without_the_scenes_says_where_it_looked() {
    let out = Command::new(env!("CARGO_BIN_EXE_geartwin"))
        .args(["demo", "--scenes", "/nonexistent/scenes", "--out"])
        .arg(std::env::temp_dir().join("geartwin-demo-none"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/scenes/rig_a.urdf"), "{err}");
}
