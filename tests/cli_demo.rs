//! `geartwin demo` as a user runs it: every step's files exist and the index
//! links them.

use std::process::Command;

#[test]
fn demo_writes_every_output_and_an_index_that_links_them() {
    let dir = std::env::temp_dir().join(format!("geartwin-demo-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_geartwin"))
        .args(["demo", "--duration", "0.1", "--out"])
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
    // 2 TVMS (CSV + PNG), 2 meshes, 3 runs (CSV + PNG), 2 comparisons.
    assert!(links >= 14, "{links} links");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("[8/8]"), "progress: {err}");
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
