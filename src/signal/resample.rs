//! Anti-aliased decimation: what a data-acquisition system's anti-aliasing
//! filter does before its converter samples. A model sampled directly at the
//! recording's rate folds its content above the Nyquist frequency (mesh
//! harmonics, stiff torsional modes) back into the band; sampling it
//! `factor` times faster and decimating through a low-pass filter does not.
//!
//! Filter: linear-phase windowed-sinc FIR (Oppenheim & Schafer, *Discrete-Time
//! Signal Processing*, 3rd ed., §7.5), Blackman window (stop-band attenuation
//! ≈ 74 dB, transition width ≈ 5.5 / N of the input rate), cutoff at the middle
//! of the transition band [0.45, 0.55] × the output rate, so content that
//! would alias into the band below 0.45 f_out is attenuated. Zero phase: the
//! filter's delay is compensated; the ends are filtered with the record
//! mirrored about its first and last samples.

use super::SignalError;

/// Passband edge as a fraction of the output sample rate.
pub const PASSBAND_FRACTION: f64 = 0.45;

/// Low-pass filters `x` (sampled `factor` times faster than wanted) and keeps
/// every `factor`-th sample, starting with the first.
pub fn decimate(x: &[f64], factor: usize) -> Result<Vec<f64>, SignalError> {
    if factor == 0 {
        return Err(SignalError::InvalidParameter {
            name: "factor",
            value: 0.0,
            reason: "decimation factor must be at least 1",
        });
    }
    if factor == 1 {
        return Ok(x.to_vec());
    }
    let taps = lowpass_taps(factor);
    let half = (taps.len() / 2) as isize;
    let n = x.len() as isize;
    if n == 0 {
        return Ok(Vec::new());
    }
    let at = |i: isize| -> f64 {
        // Mirror about the end samples (whole-sample symmetric extension).
        let mut j = i;
        if n == 1 {
            return x[0];
        }
        while j < 0 || j >= n {
            if j < 0 {
                j = -j;
            }
            if j >= n {
                j = 2 * (n - 1) - j;
            }
        }
        x[j as usize]
    };
    let out_len = x.len().div_ceil(factor);
    let mut out = Vec::with_capacity(out_len);
    for k in 0..out_len {
        let centre = (k * factor) as isize;
        let start = centre - half;
        let mut acc = 0.0;
        if start >= 0 && start + taps.len() as isize <= n {
            // Inside: no mirroring, the same sum in the same order.
            let window = &x[start as usize..start as usize + taps.len()];
            for (h, v) in taps.iter().zip(window) {
                acc += h * v;
            }
        } else {
            for (t, h) in taps.iter().enumerate() {
                acc += h * at(start + t as isize);
            }
        }
        out.push(acc);
    }
    Ok(out)
}

/// Windowed-sinc low-pass taps (odd length, unit DC gain) for decimation by `factor`.
fn lowpass_taps(factor: usize) -> Vec<f64> {
    // Cutoff and transition relative to the input rate.
    let cutoff = 0.5 / factor as f64;
    let transition = (1.0 - 2.0 * PASSBAND_FRACTION) / factor as f64;
    let mut len = (5.5 / transition).ceil() as usize;
    if len % 2 == 0 {
        len += 1;
    }
    let m = (len - 1) as f64;
    let mut taps: Vec<f64> = (0..len)
        .map(|i| {
            let t = i as f64 - m / 2.0;
            let sinc = if t == 0.0 {
                2.0 * cutoff
            } else {
                (2.0 * std::f64::consts::PI * cutoff * t).sin() / (std::f64::consts::PI * t)
            };
            let w = 0.42 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / m).cos()
                + 0.08 * (4.0 * std::f64::consts::PI * i as f64 / m).cos();
            sinc * w
        })
        .collect();
    let sum: f64 = taps.iter().sum();
    for t in &mut taps {
        *t /= sum;
    }
    taps
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone(f: f64, fs: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| (2.0 * std::f64::consts::PI * f * k as f64 / fs).sin())
            .collect()
    }

    fn rms_mid(x: &[f64]) -> f64 {
        let m = &x[x.len() / 4..3 * x.len() / 4];
        (m.iter().map(|v| v * v).sum::<f64>() / m.len() as f64).sqrt()
    }

    #[test]
    fn passband_tone_keeps_its_amplitude() {
        // 690 Hz at 102.4 kHz → 25.6 kHz: deep in the passband, Blackman ripple
        // is far below 0.01 dB; a sine's RMS is 1/√2.
        let y = decimate(&tone(690.0, 102_400.0, 40_960), 4).unwrap();
        assert!((rms_mid(&y) * 2f64.sqrt() - 1.0).abs() < 1e-3);
    }

    #[test]
    fn tone_that_would_alias_is_suppressed() {
        // 20 kHz would fold to 5.6 kHz at 25.6 kHz; the filter must remove it
        // by more than 60 dB (Blackman: ≈ 74 dB stop band).
        let y = decimate(&tone(20_000.0, 102_400.0, 40_960), 4).unwrap();
        assert!(rms_mid(&y) * 2f64.sqrt() < 1e-3, "{}", rms_mid(&y));
    }
}
