//! A sensor on a flexible housing: the accelerometer does not sit on the
//! bearing but on a housing wall that the bearing moves through the housing's
//! own mode (seed 004's "flexibility of the gearbox housing").
//!
//! The wall is a light single-degree-of-freedom oscillator of natural
//! frequency ω_h = 2π f_h and damping ratio ζ_h, base-excited by the bearing's
//! motion x_b (Rao, *Mechanical Vibrations*, 5th ed., §3.6.2):
//! ```text
//! ẍ_h + 2 ζ_h ω_h ẋ_h + ω_h² x_h = 2 ζ_h ω_h ẋ_b + ω_h² x_b,
//! ```
//! so the wall's acceleration is the bearing's filtered by the displacement
//! transmissibility H(s) = (2 ζ_h ω_h s + ω_h²) / (s² + 2 ζ_h ω_h s + ω_h²).
//! The wall is taken light against the shafts (its reaction on the bearing is
//! left out), so the filter acts on a model's output after the run: exact for
//! the one-way coupling, whatever the model. Discretisation: bilinear
//! (Tustin) with the frequency prewarped to ω_h (Oppenheim & Schafer,
//! *Discrete-Time Signal Processing*, 3rd ed., §7.2.2), so the resonance
//! sits exactly at f_h; run it at the model's oversampled rate.

use super::LumpedError;

/// The housing's mode between the bearing and the sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HousingSensor {
    /// Natural frequency f_h, Hz (must lie below the Nyquist frequency).
    pub frequency_hz: f64,
    /// Damping ratio ζ_h, dimensionless (0 < ζ_h).
    pub damping_ratio: f64,
}

impl HousingSensor {
    /// The transmissibility |H(i 2π f)| at frequency `f_hz`.
    pub fn transmissibility(&self, f_hz: f64) -> f64 {
        let r = f_hz / self.frequency_hz;
        let z = self.damping_ratio;
        ((1.0 + (2.0 * z * r).powi(2)) / ((1.0 - r * r).powi(2) + (2.0 * z * r).powi(2))).sqrt()
    }

    /// The bearing signal `x` (sampled at `sample_rate_hz`) as the housing
    /// sensor reads it; the filter starts at rest on the first sample.
    pub fn apply(&self, x: &[f64], sample_rate_hz: f64) -> Result<Vec<f64>, LumpedError> {
        let nyquist = 0.5 * sample_rate_hz;
        if !(self.frequency_hz > 0.0 && self.frequency_hz < nyquist) {
            return Err(LumpedError::Invalid(format!(
                "housing frequency {} Hz must lie in (0, {nyquist}) Hz",
                self.frequency_hz
            )));
        }
        if !(self.damping_ratio > 0.0 && self.damping_ratio.is_finite()) {
            return Err(LumpedError::Invalid(format!(
                "housing damping ratio must be positive, got {}",
                self.damping_ratio
            )));
        }
        let w = std::f64::consts::TAU * self.frequency_hz;
        // s = K (1 − z⁻¹)/(1 + z⁻¹), K = ω / tan(ω T / 2) prewarps ω_h.
        let k = w / (0.5 * w / sample_rate_hz).tan();
        let (a, b) = (2.0 * self.damping_ratio * w, w * w);
        // H(s) = (a s + b) / (s² + a s + b).
        let n0 = a * k + b;
        let n1 = 2.0 * b;
        let n2 = b - a * k;
        let d0 = k * k + a * k + b;
        let d1 = 2.0 * b - 2.0 * k * k;
        let d2 = k * k - a * k + b;
        let (b0, b1, b2, a1, a2) = (n0 / d0, n1 / d0, n2 / d0, d1 / d0, d2 / d0);
        let first = x.first().copied().unwrap_or(0.0);
        // Start in the steady state of a constant input equal to the first sample.
        let (mut x1, mut x2, mut y1, mut y2) = (first, first, first, first);
        Ok(x.iter()
            .map(|&x0| {
                let y0 = b0 * x0 + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
                (x2, x1, y2, y1) = (x1, x0, y1, y0);
                y0
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A steady sine passes with the closed-form transmissibility, below, at
    /// and above the housing frequency.
    #[test]
    fn sine_gain_is_the_transmissibility() {
        let h = HousingSensor {
            frequency_hz: 3000.0,
            damping_ratio: 0.05,
        };
        let fs = 204_800.0;
        for f in [690.0, 2800.0, 3000.0, 6900.0] {
            let n = 40_960;
            let x: Vec<f64> = (0..n)
                .map(|k| (std::f64::consts::TAU * f * k as f64 / fs).sin())
                .collect();
            let y = h.apply(&x, fs).unwrap();
            let tail = &y[n / 2..];
            let amp = tail.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            // Tolerance 1 %: bilinear warping at f ≤ fs/30 (< 0.5 %) and the
            // peak of a sampled sine (cos(π f/fs) ≥ 0.9995).
            let expected = h.transmissibility(f);
            assert!((amp / expected - 1.0).abs() < 0.01, "f {f}: {amp} vs {expected}");
        }
    }

    #[test]
    fn frequency_above_nyquist_is_an_error() {
        let h = HousingSensor {
            frequency_hz: 20_000.0,
            damping_ratio: 0.05,
        };
        assert!(h.apply(&[0.0; 8], 25_600.0).is_err());
    }
}
