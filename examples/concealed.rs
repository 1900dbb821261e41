//! Writes the concealed-effect recordings of rig A (issue 5 §5; see
//! `geartwin::diagnose::concealed`) and, beside each, the truth as JSON:
//!
//! ```text
//! cargo run --release --no-default-features --example concealed -- OUTDIR [DURATION_S] [CASE…]
//! ```
//! Recordings are `OUTDIR/CASE.csv.gz` + `CASE.json`; `CASE.truth.json` lists
//! the effects and parameters switched on. CASE `ci` writes the two short
//! recordings shipped under `assets/recordings/` (`concealed::ci_cases`):
//! `cargo run --release --no-default-features --example concealed -- assets/recordings 2 ci`.
//! With `GEARTWIN_CONJUGATE=1` in the environment the generator runs with
//! conjugate contact (no tip-corner contact beyond the path), as the seed
//! papers' models do.

use std::path::PathBuf;

use geartwin::diagnose::concealed::{cases, ci_cases, clean_run_with_contact, recording};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = PathBuf::from(args.next().ok_or("usage: concealed OUTDIR [DURATION_S] [CASE…]")?);
    let duration: f64 = args.next().map(|d| d.parse()).transpose()?.unwrap_or(4.0);
    let wanted: Vec<String> = args.collect();
    let rig = geartwin::scene::load(std::path::Path::new("assets/recordings/rig_a_lumped18.urdf"))?;
    let fs = 25_600.0;
    let corner_contact = std::env::var("GEARTWIN_CONJUGATE").map_or(true, |v| v != "1");
    std::fs::create_dir_all(&out)?;
    let set = if wanted.iter().any(|w| w == "ci") {
        ci_cases()
    } else {
        cases()
    };
    for case in set {
        if !wanted.is_empty() && !wanted.iter().any(|w| w == case.name || w == "ci") {
            continue;
        }
        let clean = clean_run_with_contact(&rig, &case, duration, fs, corner_contact)?;
        let rec = recording(&rig, &clean, &case, fs)?;
        geartwin::record::write(&rec, &out.join(format!("{}.csv.gz", case.name)))?;
        let truth: Vec<serde_json::Value> = case
            .effects
            .iter()
            .map(|e| serde_json::json!({"effect": e.name(), "parameters": e.parameters()}))
            .collect();
        let text = serde_json::to_string_pretty(&serde_json::json!({
            "case": case.name, "noise_fraction": case.noise_fraction, "drift": case.drift,
            "generator_contact": if corner_contact { "tip_corner" } else { "conjugate" }, "effects": truth}))?;
        geartwin::atomic::write_atomic(&out.join(format!("{}.truth.json", case.name)), text.as_bytes())?;
        println!("wrote {}", case.name);
    }
    Ok(())
}
