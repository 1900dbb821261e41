//! Issue 5 §5 asks that a concealed effect "must not be visible in the raw
//! waveform, and for the small ones not above the noise in a plain spectrum".
//! This measures both for every concealed case (`diagnose::concealed`) and
//! both generator contact laws:
//!
//! ```text
//! cargo run --release --no-default-features --example concealment [DURATION_S [CASE,CASE…]]
//! ```
//! The effect's waveform d(t) is the case's clean lumped18 run less the same
//! run without its effects (same drift); σ is the case's noise (its fraction
//! of the clean acc_y RMS, the same on every channel).
//! - **Raw waveform**: RMS(d) / σ on the worst channel. Under 1 is an SNR
//!   below 0 dB per sample.
//! - **Plain spectrum**: the Hann-windowed periodogram of the whole record
//!   (the finest resolution a plain spectrum of it has, so the strictest
//!   test), the effect's largest bin against the noise's mean level σ² Σw²,
//!   in dB, on the worst channel, over the bins where the noise is the floor
//!   (new lines, such as sidebands). On the model's own strong lines, where
//!   its tolerance ρ|S| (`objective::MODEL_TOLERANCE`, 10 %) is above the
//!   noise, the change |D| is judged against ρ|S| (the mesh-line column: under
//!   1 is within what the model is trusted to). White noise's own largest bin of the N/2
//!   is ln(N/2) times its mean (10.8 at 4 s × 25.6 kHz: +10.4 dB), so an
//!   effect's line under that is not above the noise there. The speed drift
//!   is in both runs: lines at high orders smear over bins, as in a real
//!   plain spectrum; order tracking (the diagnosis's TSA) undoes it.
//!
//! 4 s by default, the recordings' length (about 6 minutes on the project's
//! 2-core machine). It asserts nothing; the README's table is its output.
//! The raw-waveform bound is asserted by the ignored test
//! `every_concealed_effect_is_under_the_noise_in_the_raw_waveform`
//! (`tests/diagnose_rig_a.rs`, on `concealed::raw_waveform_ratio`, 1 s).

use std::path::Path;

use geartwin::diagnose::concealed::{cases, effect_waveforms};
use geartwin::signal::hann_window;
use rustfft::{num_complex::Complex64, FftPlanner};

/// Hann periodogram of `x` over the mean level of white noise of σ.
fn periodogram_over_noise(x: &[f64], sigma: f64) -> Vec<f64> {
    let n = x.len();
    let w = hann_window(n);
    let mut buf: Vec<Complex64> = x.iter().zip(&w).map(|(x, w)| Complex64::new(x * w, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let floor = sigma * sigma * w.iter().map(|v| v * v).sum::<f64>();
    buf[..n / 2].iter().map(|c| c.norm_sqr() / floor).collect()
}

/// Largest bin of the effect's periodogram `pd` (over the noise) in dB and
/// its index, among bins 1.. where `keep` holds.
fn peak_db(pd: &[f64], keep: impl Fn(usize) -> bool) -> (f64, usize) {
    let (k, p) = (1..pd.len())
        .filter(|&k| keep(k))
        .map(|k| (k, pd[k]))
        .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    (10.0 * p.log10(), k)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let duration: f64 = std::env::args().nth(1).map(|d| d.parse()).transpose()?.unwrap_or(4.0);
    let only: Option<Vec<String>> = std::env::args()
        .nth(2)
        .map(|v| v.split(',').map(str::to_string).collect());
    let rig = geartwin::scene::load(Path::new("assets/recordings/rig_a_lumped18.urdf"))?;
    let fs = 25_600.0;
    let bins = (duration * fs / 2.0).round();
    println!(
        "noise's own largest periodogram bin: {:+.1} dB over its mean (ln of {bins} bins)",
        10.0 * bins.ln().log10()
    );
    let visible = bins.ln();
    println!("| case | generator | noise σ / acc_y RMS | RMS(d)/σ (channel) | new line: peak dB over the noise floor (channel, Hz) | mesh lines: largest change / model tolerance (channel, Hz) |");
    println!("| --- | --- | --- | --- | --- | --- |");
    for corner_contact in [true, false] {
        for case in cases()
            .into_iter()
            .filter(|c| !c.effects.is_empty() && only.as_ref().is_none_or(|o| o.iter().any(|n| n == c.name)))
        {
            let w = effect_waveforms(&rig, &case, duration, fs, corner_contact)?;
            let sigma = w.sigma;
            let raw = w.raw_ratio();
            let mut line = (String::new(), f64::NEG_INFINITY, 0.0);
            let mut mesh = (String::new(), 0.0, 0.0);
            for (name, d, y) in &w.channels {
                let pd = periodogram_over_noise(d, sigma);
                let ph = periodogram_over_noise(y, sigma);
                // The model's tolerance ρ|S| is the floor where it exceeds the
                // noise's largest bin; elsewhere the noise is.
                let rho = geartwin::diagnose::objective::MODEL_TOLERANCE;
                let tolerance_bin = |k: usize| rho * rho * ph[k] >= visible;
                let (db, k) = peak_db(&pd, |k| !tolerance_bin(k));
                if db > line.1 {
                    line = (name.clone(), db, k as f64 * fs / d.len() as f64);
                }
                // On the model's own strong lines: |D| / (ρ |S|), ρ the
                // diagnosis's model tolerance (`objective::MODEL_TOLERANCE`).
                let (k, r) = (1..pd.len())
                    .filter(|&k| tolerance_bin(k))
                    .map(|k| (k, (pd[k] / ph[k]).sqrt() / rho))
                    .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
                if r > mesh.1 {
                    mesh = (name.clone(), r, k as f64 * fs / d.len() as f64);
                }
            }
            println!(
                "| {} | {} | {:.2} | {:.2} ({}) | {:+.1} ({}, {:.0}) | {:.2} ({}, {:.0}) |",
                case.name,
                if corner_contact { "tip-corner" } else { "conjugate" },
                case.noise_fraction,
                raw.0,
                raw.1,
                line.1,
                line.0,
                line.2,
                mesh.1,
                mesh.0,
                mesh.2
            );
        }
    }
    Ok(())
}
