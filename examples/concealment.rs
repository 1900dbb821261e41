//! Issue 5 §5 asks that a concealed effect "must not be visible in the raw
//! waveform". This prints, for every concealed case (`diagnose::concealed`)
//! and both generator contact laws, the RMS of the effect's noise-free
//! waveform against the noise added to the recording:
//!
//! ```text
//! cargo run --release --no-default-features --example concealment [DURATION_S]
//! ```
//! The effect's waveform is the case's clean lumped18 run less the same run
//! without its effects (same drift); σ is the case's noise, its fraction of
//! the clean acc_y RMS. A ratio under 1 is an SNR below 0 dB per sample.
//! 1 s by default (8 gear turns; the effects are periodic in the turns),
//! about 90 s on the project's 2-core machine. It asserts nothing: session 10
//! found 6 of the 12 effect cases above 1 (README, "Concealment in the raw
//! waveform").

use std::path::Path;

use geartwin::diagnose::concealed::{cases, clean_run_with_contact, Case};

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let duration: f64 = std::env::args().nth(1).map(|d| d.parse()).transpose()?.unwrap_or(1.0);
    let rig = geartwin::scene::load(Path::new("assets/recordings/rig_a_lumped18.urdf"))?;
    let fs = 25_600.0;
    println!("| case | generator | channel | effect RMS, m/s² | noise σ, m/s² | ratio |");
    println!("| --- | --- | --- | --- | --- | --- |");
    for corner_contact in [true, false] {
        for case in cases().into_iter().filter(|c| !c.effects.is_empty()) {
            let with = clean_run_with_contact(&rig, &case, duration, fs, corner_contact)?;
            let healthy = Case {
                effects: Vec::new(),
                ..case.clone()
            };
            let without = clean_run_with_contact(&rig, &healthy, duration, fs, corner_contact)?;
            let sigma = case.noise_fraction * rms(with.channel("acc_y").unwrap_or(&[]));
            for (name, x) in &with.channels {
                let Some(y) = without.channel(name) else { continue };
                let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
                println!(
                    "| {} | {} | {name} | {:.2} | {sigma:.2} | {:.3} |",
                    case.name,
                    if corner_contact { "tip-corner" } else { "conjugate" },
                    rms(&d),
                    rms(&d) / sigma
                );
            }
        }
    }
    Ok(())
}
