//! The null distribution of held-out gains (issue 5 §2 step 6: "so that
//! noise never produces a finding"): N control recordings of rig A (lumped18,
//! no effect, measurement noise and a speed drift, each its own noise seed and
//! drift), each diagnosed by lumped6 with every fittable candidate fitted in
//! the first round (`DiagnoseOptions::all_candidates`); prints, per
//! candidate kind, the largest held-out gain over the controls, beside the
//! keep thresholds it must stay under. FIRST (default 0) numbers the first
//! control: its noise seed and drift, so that later runs add new controls.
//!
//! ```text
//! cargo run --release --no-default-features --example null_gains -- [N] [DURATION_S] [FIRST]
//! ```

use std::collections::BTreeMap;

use geartwin::diagnose::concealed::{clean_run, recording, Case};
use geartwin::diagnose::{diagnose, DiagnoseOptions, KEEP_GAIN_LOCALISED, KEEP_GAIN_MESH_ONLY, KEEP_GAIN_RUNOUT};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map(|a| a.parse()).transpose()?.unwrap_or(6);
    let duration: f64 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(4.0);
    let first: usize = args.next().map(|a| a.parse()).transpose()?.unwrap_or(0);
    let rig18 = geartwin::scene::load(std::path::Path::new("assets/recordings/rig_a_lumped18.urdf"))?;
    let rig6 = geartwin::scene::load(std::path::Path::new("scenes/rig_a.urdf"))?;
    let fs = 25_600.0;
    let opts = DiagnoseOptions {
        all_candidates: true,
        ..DiagnoseOptions::default()
    };
    let mut worst: BTreeMap<&'static str, f64> = BTreeMap::new();
    for i in first..first + n {
        // Noise 10–20 % of the acc_y RMS; drifts of a few tenths of a percent
        // over the record, different in sign and shape from one control to the next.
        let s = i as f64;
        let case = Case {
            name: "null_control",
            effects: Vec::new(),
            noise_fraction: 0.10 + 0.02 * (i % 6) as f64,
            drift: [0.3 * (0.7 * s).sin(), 0.06 * (1.3 * s).cos(), 0.01 * (2.1 * s).sin()],
            seed: 0x243f_6a88_85a3_08d3 ^ (1000 + i as u64),
        };
        let clean = clean_run(&rig18, &case, duration, fs)?;
        let rec = recording(&rig18, &clean, &case, fs)?;
        let d = diagnose(&rig6, &rec, &opts, &|_| {})?;
        let mut line = Vec::new();
        for c in d.candidates.iter().filter(|c| c.round == 1) {
            let w = worst.entry(c.kind).or_insert(f64::NEG_INFINITY);
            *w = w.max(c.held_out_gain);
            line.push(format!("{} {:.2}", c.kind, c.held_out_gain));
        }
        println!(
            "control {i}: noise {:.2}, findings {}, gains: {}",
            case.noise_fraction,
            d.findings.len(),
            line.join(", ")
        );
    }
    println!("largest held-out gain over {n} controls (keep thresholds: {KEEP_GAIN_LOCALISED} localised tooth faults, {KEEP_GAIN_RUNOUT} run-out and unbalance, {KEEP_GAIN_MESH_ONLY} mesh-only):");
    for (kind, g) in &worst {
        println!("  {kind}: {g:.2}");
    }
    Ok(())
}
