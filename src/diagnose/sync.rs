//! Alignment and the synchronous comparison: the speed profile from the
//! tacho, each channel order-tracked on the pinion and on the gear, the
//! time-synchronous average (TSA) of each shaft as complex order
//! coefficients, with the variance of each coefficient from the spread of the
//! single revolutions (the noise floor the average leaves), for the whole
//! recording and for each of its two halves (fit half A, held-out half B).
//!
//! Symbols: S samples per revolution, N revolutions, c_r(k) = (2/S) Σ_j x_rj
//! e^{−2πi jk/S} the order-k coefficient of revolution r; the TSA coefficient
//! is X(k) = (1/N) Σ_r c_r(k) and its variance σ²(k) = Σ_r |c_r − X|² / (N (N − 1))
//! (McFadden 1987, MSSP 1(1): the TSA's noise falls as 1/N in power).
//!
//! The gear has no tacho: its angle is z_p/z_g times the pinion's, counted
//! from the first pinion pulse (gear tooth 0 on the pitch point there, as in
//! the models' start at angle 0).

use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;

use super::effects::Shaft;
use super::DiagnoseError;
use crate::signal::order::{angular_resample, AngleInterpolation};

/// Samples per pinion revolution of the order tracking (rig A: 853 samples a
/// revolution at 25.6 kHz; 1024 resamples without loss).
pub const PINION_SAMPLES_PER_REV: usize = 1024;
/// Highest frequency compared, as a fraction of the sample rate: 0.45 f_s,
/// the decimation filter's pass band edge.
pub const ORDER_BAND_FRACTION: f64 = 0.45;
/// Default upper end of the compared band, Hz: below the first modes that a
/// planar lumped model of rig A lacks (the spatial models' housing and tilting
/// modes start at 7.7 kHz; lumped18 on rig A's supports), so that the nominal
/// model is only judged where its physics can hold.
pub const DEFAULT_BAND_HZ: f64 = 6000.0;

/// Time a fit-half run goes on past its last analysed pulse, s: ten times the
/// decimation filter's half length at rig A's rate (1 ms), so that the fit
/// half's runs see its revolutions as the whole recording's run does.
pub const FIT_END_MARGIN_S: f64 = 0.01;

/// Which part of the recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Half {
    /// Every whole revolution.
    All,
    /// The first half of the revolutions (fitting).
    A,
    /// The second half (judging).
    B,
}

/// One channel's TSA on one shaft over one part.
#[derive(Debug, Clone)]
pub struct OrderSet {
    /// X(k), k = 0..=K (index = order).
    pub coef: Vec<Complex64>,
    /// σ²(k) of X(k).
    pub var: Vec<f64>,
    /// Revolutions averaged.
    pub revolutions: usize,
    /// The averaged revolution in angle (S samples).
    pub average: Vec<f64>,
}

/// The synchronous picture of one signal set: per channel, shaft and part.
#[derive(Debug, Clone)]
pub struct SyncSpectra {
    /// Channel names, in order.
    pub channels: Vec<String>,
    /// [channel][shaft 0 pinion, 1 gear][part 0 all, 1 A, 2 B].
    pub sets: Vec<[[OrderSet; 3]; 2]>,
    /// Mean shaft rates (pinion, gear), Hz.
    pub shaft_hz: [f64; 2],
    /// Teeth (pinion, gear).
    pub teeth: [u32; 2],
}

impl SyncSpectra {
    /// The set of `channel` (index), `shaft`, `half`.
    pub fn set(&self, channel: usize, shaft: Shaft, half: Half) -> &OrderSet {
        let s = match shaft {
            Shaft::Pinion => 0,
            Shaft::Gear => 1,
        };
        let h = match half {
            Half::All => 0,
            Half::A => 1,
            Half::B => 2,
        };
        &self.sets[channel][s][h]
    }
}

/// The angle reference of a recording: pulse times of both shafts.
#[derive(Debug, Clone)]
pub struct ShaftClock {
    /// Pinion pulse times, s.
    pub pinion_pulses_s: Vec<f64>,
    /// Virtual gear pulse times, s (one per gear revolution).
    pub gear_pulses_s: Vec<f64>,
    /// Teeth (pinion, gear).
    pub teeth: [u32; 2],
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Upper end of the compared band, Hz.
    pub band_hz: f64,
    /// Revolutions analysed per shaft (None: all whole ones).
    pub limit: Option<[usize; 2]>,
    /// Pinion angle (revolutions from the first pulse) at each sample; NaN
    /// outside the pulses.
    pub pinion_revs: Vec<f64>,
}

impl ShaftClock {
    /// From the pinion's once-per-revolution pulse times.
    pub fn new(
        pinion_pulses_s: Vec<f64>,
        teeth: [u32; 2],
        sample_rate_hz: f64,
        samples: usize,
    ) -> Result<Self, DiagnoseError> {
        if pinion_pulses_s.len() < 6 {
            return Err(DiagnoseError::Input(format!(
                "the tacho has {} pulses: at least 6 pinion revolutions are needed",
                pinion_pulses_s.len()
            )));
        }
        // Times of the pinion angles on a fine grid, then the gear's whole revolutions on it.
        let ramp: Vec<f64> = (0..samples).map(|k| k as f64 / sample_rate_hz).collect();
        let grid = angular_resample(
            &ramp,
            sample_rate_hz,
            &pinion_pulses_s,
            1,
            PINION_SAMPLES_PER_REV,
            AngleInterpolation::MonotoneCubic,
        )?;
        let ratio = teeth[1] as f64 / teeth[0] as f64;
        let mut gear = Vec::new();
        for m in 0.. {
            let u = m as f64 * ratio * PINION_SAMPLES_PER_REV as f64;
            let i = u.floor() as usize;
            if i + 1 >= grid.time_s.len() {
                break;
            }
            let f = u - i as f64;
            gear.push(grid.time_s[i] * (1.0 - f) + grid.time_s[i + 1] * f);
        }
        let pinion_revs = sample_angles(&grid.time_s, PINION_SAMPLES_PER_REV, sample_rate_hz, samples);
        if gear.len() < 5 {
            return Err(DiagnoseError::Input(format!(
                "the recording covers {} gear revolutions: at least 4 are needed",
                gear.len().saturating_sub(1)
            )));
        }
        Ok(ShaftClock {
            pinion_pulses_s,
            gear_pulses_s: gear,
            teeth,
            sample_rate_hz,
            band_hz: ORDER_BAND_FRACTION * sample_rate_hz,
            limit: None,
            pinion_revs,
        })
    }

    /// The same clock comparing only up to `band_hz` (at most 0.45 f_s).
    pub fn with_band(mut self, band_hz: f64) -> Self {
        self.band_hz = band_hz.min(ORDER_BAND_FRACTION * self.sample_rate_hz);
        self
    }

    /// Revolutions of the fit half (A) of each shaft: the first half of each shaft's whole revolutions.
    pub fn half_revolutions(&self) -> [usize; 2] {
        [(self.pinion_pulses_s.len() - 1) / 2, (self.gear_pulses_s.len() - 1) / 2]
    }

    /// The clock of the fit half: the pinion pulses up to the end of both shafts'
    /// half-A revolutions, the samples that span them, and those revolution counts.
    pub fn fit_half(&self, samples: usize) -> Result<(Self, usize), DiagnoseError> {
        let [rp, rg] = self.half_revolutions();
        let end = self.pinion_pulses_s[rp].max(self.gear_pulses_s[rg]);
        let keep = (self.pinion_pulses_s.iter().take_while(|t| **t <= end).count() + 1).min(self.pinion_pulses_s.len());
        let pulses = self.pinion_pulses_s[..keep].to_vec();
        // Run on past the last pulse, so that neither the cubic interpolation
        // nor the end of the decimation filter (mirrored ends, 27 samples at
        // 8× oversampling) reaches an analysed revolution.
        let margin = (FIT_END_MARGIN_S * self.sample_rate_hz).ceil() as usize;
        let n = (((pulses[keep - 1] * self.sample_rate_hz).ceil() as usize) + margin).min(samples);
        let mut c = ShaftClock::new(pulses, self.teeth, self.sample_rate_hz, n)?.with_band(self.band_hz);
        c.limit = Some([rp, rg]);
        Ok((c, n))
    }

    /// Samples a run needs to cover the first `revs` pinion revolutions (and
    /// the end margin of [`ShaftClock::fit_half`]).
    pub fn prefix_samples(&self, revs: usize) -> usize {
        let last = self.pinion_pulses_s[revs.min(self.pinion_pulses_s.len() - 1)];
        (last * self.sample_rate_hz).ceil() as usize + (FIT_END_MARGIN_S * self.sample_rate_hz).ceil() as usize
    }

    /// The pinion's order lines of `x` (a run of at least
    /// [`ShaftClock::prefix_samples`]`(revs)` samples) averaged over its first
    /// `revs` revolutions, without the other shaft's deflation: what a run
    /// whose every tooth is alike holds on its mesh harmonics, which repeat
    /// every revolution (the model's gear puts nothing on them). Used by the
    /// tip relief search ([`super::calibrate::tip_relief`]), a few
    /// revolutions a point instead of half the recording.
    pub fn pinion_prefix_lines(&self, x: &[f64], revs: usize) -> Result<OrderSet, DiagnoseError> {
        let pulses = &self.pinion_pulses_s[..=revs.min(self.pinion_pulses_s.len() - 1)];
        let [whole, _, _] = self.sets_on(x, pulses, PINION_SAMPLES_PER_REV, self.shaft_hz()[0], Some(revs))?;
        Ok(whole)
    }

    /// Mean shaft rates (pinion, gear), Hz.
    pub fn shaft_hz(&self) -> [f64; 2] {
        let p = &self.pinion_pulses_s;
        let fp = (p.len() - 1) as f64 / (p[p.len() - 1] - p[0]);
        [fp, fp * self.teeth[0] as f64 / self.teeth[1] as f64]
    }

    /// Samples per gear revolution: the gear's teeth ratio times the pinion's, to a power of 2 above.
    fn gear_samples_per_rev(&self) -> usize {
        let s = PINION_SAMPLES_PER_REV as f64 * self.teeth[1] as f64 / self.teeth[0] as f64;
        (s.ceil() as usize).next_power_of_two()
    }

    /// The order sets (all, A, B) of `x` on one shaft (0 pinion, 1 gear).
    fn shaft_sets(&self, x: &[f64], shaft: usize) -> Result<[OrderSet; 3], DiagnoseError> {
        let (pulses, spr) = if shaft == 0 {
            (&self.pinion_pulses_s, PINION_SAMPLES_PER_REV)
        } else {
            (&self.gear_pulses_s, self.gear_samples_per_rev())
        };
        self.sets_on(x, pulses, spr, self.shaft_hz()[shaft], self.limit.map(|l| l[shaft]))
    }

    /// The order sets (all, A, B) of `x` resampled on a shaft's `pulses` at
    /// `spr` samples a revolution, over its first `revs` revolutions (None:
    /// all whole ones), up to the band's order on a shaft of `shaft_hz`.
    fn sets_on(
        &self,
        x: &[f64],
        pulses: &[f64],
        spr: usize,
        shaft_hz: f64,
        revs: Option<usize>,
    ) -> Result<[OrderSet; 3], DiagnoseError> {
        let top = ((self.band_hz / shaft_hz).floor() as usize).min(spr / 2 - 1);
        let ang = angular_resample(
            x,
            self.sample_rate_hz,
            pulses,
            1,
            spr,
            AngleInterpolation::MonotoneCubic,
        )?;
        let mut a = ang.samples;
        if let Some(r) = revs {
            a.truncate(r * spr);
        }
        Ok(order_sets(&a, spr, top))
    }

    /// `x` less the part synchronous with `shaft` that `set` holds (its order
    /// lines 1..=K put back on the time axis at the shaft's angle).
    ///
    /// The synchronous part g(u) = Re Σ_k X(k) e^{2πiku} (u the shaft's angle
    /// in revolutions) is band-limited, so it is tabulated with its derivative
    /// on [`DEFLATION_POINTS_PER_PERIOD`] points per period of order K by two
    /// inverse FFTs and taken at each sample's angle by cubic Hermite
    /// interpolation (O(1) a sample instead of the O(K) of the direct sum).
    fn deflated(&self, x: &[f64], set: &OrderSet, shaft: usize) -> Vec<f64> {
        let per_pinion_rev = if shaft == 0 {
            1.0
        } else {
            self.teeth[0] as f64 / self.teeth[1] as f64
        };
        let table = SyncTable::new(&set.coef);
        x.iter()
            .zip(&self.pinion_revs)
            .map(|(&v, &revs)| {
                if revs.is_finite() {
                    v - table.at(revs * per_pinion_rev)
                } else {
                    v
                }
            })
            .collect()
    }

    /// The synchronous picture of `channels` (name, samples).
    ///
    /// Each shaft's TSA is taken of the signal less the other shaft's
    /// synchronous part (the gear's of the signal less the pinion's TSA, then
    /// the pinion's of the signal less that gear TSA): a TSA passes what is
    /// synchronous with the other shaft only partly, as leakage into its
    /// neighbouring orders that depends on the number of revolutions averaged,
    /// and a fault of one gear must not leave a signature in the other's
    /// lines (McFadden 1987's residual; Randall, *Vibration-based Condition
    /// Monitoring*, 2011, §5.2.3). The mesh harmonics, synchronous with both,
    /// stay in the pinion's TSA and leave the gear's.
    pub fn analyse(&self, channels: &[(String, Vec<f64>)]) -> Result<SyncSpectra, DiagnoseError> {
        let samples = channels.iter().map(|c| c.1.len()).sum();
        super::profile::ANALYSES.time(samples, || self.analyse_untimed(channels))
    }

    fn analyse_untimed(&self, channels: &[(String, Vec<f64>)]) -> Result<SyncSpectra, DiagnoseError> {
        let hz = self.shaft_hz();
        let mut sets = Vec::new();
        for (_, x) in channels {
            let first = self.shaft_sets(x, 0)?;
            let gear = self.shaft_sets(&self.deflated(x, &first[0], 0), 1)?;
            let pinion = self.shaft_sets(&self.deflated(x, &gear[0], 1), 0)?;
            sets.push([pinion, gear]);
        }
        Ok(SyncSpectra {
            channels: channels.iter().map(|(n, _)| n.clone()).collect(),
            sets,
            shaft_hz: hz,
            teeth: self.teeth,
        })
    }
}

/// Table points per period of the highest order in [`SyncTable`]: 32. Cubic
/// Hermite interpolation with exact end slopes errs by at most h⁴ max|g⁗|/384
/// (de Boor, *A Practical Guide to Splines*, 1978, ch. II); for an order-k
/// line of amplitude |X(k)| with h = 1/(32 K) revolutions that is
/// |X(k)| (2πk/(32K))⁴/384 ≤ 3.9e-6 |X(k)|, far below the TSA noise and the
/// model tolerance.
pub const DEFLATION_POINTS_PER_PERIOD: usize = 32;

/// A band-limited periodic signal g(u) = Re Σ_{k≥1} X(k) e^{2πiku} (u in
/// revolutions) tabulated with its derivative on a uniform grid.
struct SyncTable {
    value: Vec<f64>,
    slope: Vec<f64>,
}

impl SyncTable {
    fn new(coef: &[Complex64]) -> Self {
        let top = coef.len().saturating_sub(1).max(1);
        let m = (DEFLATION_POINTS_PER_PERIOD * top).next_power_of_two();
        let ifft = FftPlanner::<f64>::new().plan_fft_inverse(m);
        let mut v = vec![Complex64::new(0.0, 0.0); m];
        let mut d = v.clone();
        for (k, c) in coef.iter().enumerate().skip(1).take(m / 2 - 1) {
            v[k] = *c;
            // d/du of e^{2πiku}, per unit of the table step 1/m.
            d[k] = c * Complex64::new(0.0, std::f64::consts::TAU * k as f64 / m as f64);
        }
        ifft.process(&mut v);
        ifft.process(&mut d);
        SyncTable {
            value: v.iter().map(|c| c.re).collect(),
            slope: d.iter().map(|c| c.re).collect(),
        }
    }

    /// g(u).
    fn at(&self, u: f64) -> f64 {
        let m = self.value.len();
        let x = u.rem_euclid(1.0) * m as f64;
        let j = (x.floor() as usize).min(m - 1);
        let s = x - j as f64;
        let j1 = (j + 1) % m;
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * self.value[j]
            + (s3 - 2.0 * s2 + s) * self.slope[j]
            + (-2.0 * s3 + 3.0 * s2) * self.value[j1]
            + (s3 - s2) * self.slope[j1]
    }
}

/// The pinion angle (revolutions from the first pulse) at each of `samples`
/// sample times, from the times `grid_s` of the angle grid (`per_rev` points a
/// revolution), linear between grid points; NaN outside the grid.
fn sample_angles(grid_s: &[f64], per_rev: usize, sample_rate_hz: f64, samples: usize) -> Vec<f64> {
    let mut out = vec![f64::NAN; samples];
    let mut j = 0usize;
    for (i, o) in out.iter_mut().enumerate() {
        let t = i as f64 / sample_rate_hz;
        while j + 1 < grid_s.len() && grid_s[j + 1] <= t {
            j += 1;
        }
        if j + 1 >= grid_s.len() || t < grid_s[0] {
            continue;
        }
        let f = (t - grid_s[j]) / (grid_s[j + 1] - grid_s[j]).max(1e-300);
        *o = (j as f64 + f) / per_rev as f64;
    }
    out
}

/// The order sets (all, A, B) of an angle-domain signal.
fn order_sets(samples: &[f64], spr: usize, top: usize) -> [OrderSet; 3] {
    let fft = FftPlanner::<f64>::new().plan_fft_forward(spr);
    let scale = 2.0 / spr as f64;
    let revs: Vec<Vec<Complex64>> = samples
        .chunks_exact(spr)
        .map(|rev| {
            let mut buf: Vec<Complex64> = rev.iter().map(|&v| Complex64::new(v, 0.0)).collect();
            fft.process(&mut buf);
            buf.iter().take(top + 1).map(|c| c * scale).collect()
        })
        .collect();
    let n = revs.len();
    let half = n / 2;
    let set = |range: std::ops::Range<usize>| -> OrderSet {
        let count = range.len().max(1);
        let mut coef = vec![Complex64::new(0.0, 0.0); top + 1];
        for r in range.clone() {
            for (c, v) in coef.iter_mut().zip(&revs[r]) {
                *c += v;
            }
        }
        coef.iter_mut().for_each(|c| *c /= count as f64);
        let mut var = vec![0.0; top + 1];
        if count > 1 {
            for r in range.clone() {
                for (k, v) in var.iter_mut().enumerate() {
                    *v += (revs[r][k] - coef[k]).norm_sqr();
                }
            }
            var.iter_mut().for_each(|v| *v /= (count * (count - 1)) as f64);
        }
        let mut average = vec![0.0; spr];
        for r in range {
            for (a, v) in average.iter_mut().zip(&samples[r * spr..(r + 1) * spr]) {
                *a += v / count as f64;
            }
        }
        OrderSet {
            coef,
            var,
            revolutions: count,
            average,
        }
    };
    [set(0..n), set(0..half), set(half..n)]
}

/// Fits the nominal angle φ(t) = φ₀ + Ω t + c₁ t²/2 + c₂ t³/3 + c₃ t⁴/4 +
/// c₄ t⁵/5 to the pulses (angle 2πk at pulse k) by least squares; returns
/// (Ω, φ₀, [c₁, c₂, c₃, c₄]).
///
/// Quintic, since session 9: a drive whose speed wanders as a slow sinusoid
/// (±0.3 % at 0.18 Hz, 0.73 of a cycle in 4 s; `tools/foreign_rig_a.py`)
/// leaves a quartic 1.21 samples RMS (3.8 at most) from the pulses, so the
/// pulses became the recording's clock while the nominal model ran on the
/// quartic: up to 0.028 rad of pinion angle apart, 5 rad at the 8th mesh
/// harmonic, and a healthy recording showed the mesh harmonics 13.7 dB
/// (Z = 63) above the model. A quintic leaves 0.26 samples, the tacho's
/// quantisation (1/√12).
pub fn fit_speed_profile(pulses_s: &[f64]) -> Result<(f64, f64, [f64; 4]), DiagnoseError> {
    let n = pulses_s.len();
    if n < 6 {
        return Err(DiagnoseError::Input(format!(
            "{n} tacho pulses ({} pinion revolutions): at least 6 pulses are needed to fit the speed profile",
            n.saturating_sub(1)
        )));
    }
    // Scaled time u = t / T keeps the normal equations well conditioned.
    let tmax = pulses_s[n - 1].max(1e-9);
    let mut a = nalgebra::DMatrix::<f64>::zeros(n, 6);
    let mut b = nalgebra::DVector::<f64>::zeros(n);
    for (k, &t) in pulses_s.iter().enumerate() {
        let u = t / tmax;
        for j in 0..6 {
            a[(k, j)] = u.powi(j as i32);
        }
        b[k] = std::f64::consts::TAU * k as f64;
    }
    let p = a
        .svd(true, true)
        .solve(&b, 1e-12)
        .map_err(|e| DiagnoseError::Input(format!("speed profile fit: {e}")))?;
    // φ = p0 + p1 u + p2 u² + p3 u³ + p4 u⁴ + p5 u⁵ with u = t/T.
    let omega = p[1] / tmax;
    let c1 = 2.0 * p[2] / tmax.powi(2);
    let c2 = 3.0 * p[3] / tmax.powi(3);
    let c3 = 4.0 * p[4] / tmax.powi(4);
    let c4 = 5.0 * p[5] / tmax.powi(5);
    Ok((omega, p[0], [c1, c2, c3, c4]))
}

/// The pulse times of the fitted speed profile (Ω, φ₀, drift of
/// [`fit_speed_profile`]): the roots of φ(t) = 2πk for each pulse k of
/// `pulses_s`, by Newton's method from the measured time. A tacho sampled with
/// the accelerometers places each pulse on a sample, up to ±½ sample early or
/// late; where the smooth profile explains the pulses to within that, its
/// pulse times are the better clock (no per-revolution jitter, which would
/// smear the high orders of the TSA: ±½ sample is ±39° at 5.5 kHz for rig A).
pub fn profile_pulse_times(pulses_s: &[f64], omega: f64, phi0: f64, drift: [f64; 4]) -> Vec<f64> {
    let profile = crate::lumped::SpeedSchedule {
        angle_at_zero_rad: phi0,
        drift,
    };
    let phi = |t: f64| profile.angle_rad(omega, t);
    let rate = |t: f64| profile.speed_rad_s(omega, t);
    pulses_s
        .iter()
        .enumerate()
        .map(|(k, &t0)| {
            let target = std::f64::consts::TAU * k as f64;
            let mut t = t0;
            for _ in 0..8 {
                let w = rate(t);
                if w.abs() < 1e-9 {
                    break;
                }
                t -= (phi(t) - target) / w;
            }
            t
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Newton on a quintic from within a sample converges to rounding.
    const ROOT_TOLERANCE_S: f64 = 1e-12;

    /// The tabulated synchronous part against the direct sum of its lines:
    /// within the interpolation bound of [`DEFLATION_POINTS_PER_PERIOD`]
    /// (3.9e-6 of Σ|X(k)|; 1e-5 allows for rounding).
    const TABLE_TOLERANCE: f64 = 1e-5;

    #[test]
    fn sync_table_matches_the_direct_sum_of_the_order_lines() {
        let coef: Vec<Complex64> = (0..=731)
            .map(|k| Complex64::from_polar(1.0 / (1.0 + k as f64 * 0.01), 0.37 * k as f64))
            .collect();
        let table = SyncTable::new(&coef);
        let total: f64 = coef.iter().skip(1).map(|c| c.norm()).sum();
        for i in 0..2000 {
            let u = 0.8137 * i as f64 - 3.3;
            let direct: f64 = coef
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, c)| (c * Complex64::from_polar(1.0, std::f64::consts::TAU * k as f64 * u)).re)
                .sum();
            assert!(
                (table.at(u) - direct).abs() < TABLE_TOLERANCE * total,
                "u = {u}: {} vs {direct}",
                table.at(u)
            );
        }
    }

    /// Exact pulse times of a quintic angle (a speed with a t⁴ term) give its
    /// coefficients back: the fit is exact for the profile family it fits
    /// (least squares on 120 pulses, 6 unknowns; tolerance: rounding of the
    /// scaled normal equations, 1e-6 relative on c₄, whose term is 0.4 rad at 4 s).
    #[test]
    fn fit_speed_profile_recovers_a_quintic_angle() {
        let (omega, phi0, drift) = (188.5, -0.3, [0.25, 0.05, -0.01, 0.004]);
        let rough: Vec<f64> = (0..120)
            .map(|k| (std::f64::consts::TAU * k as f64 - phi0) / omega)
            .collect();
        let exact = profile_pulse_times(&rough, omega, phi0, drift);
        let (w, p0, c) = fit_speed_profile(&exact).unwrap();
        assert!((w / omega - 1.0).abs() < 1e-9, "Ω {w}");
        assert!((p0 - phi0).abs() < 1e-7, "φ₀ {p0}");
        for (got, want) in c.iter().zip(drift) {
            assert!(
                (got - want).abs() < 1e-6 * want.abs().max(0.004),
                "drift {c:?} against {drift:?}"
            );
        }
    }

    #[test]
    fn profile_pulse_times_are_the_roots_of_the_fitted_angle() {
        let (omega, phi0, drift) = (188.5, 0.2, [0.25, 0.05, -0.01, 0.004]);
        let phi = |t: f64| {
            phi0 + omega * t
                + drift[0] * t * t / 2.0
                + drift[1] * t.powi(3) / 3.0
                + drift[2] * t.powi(4) / 4.0
                + drift[3] * t.powi(5) / 5.0
        };
        // Rough pulse times (as a sample-quantised tacho gives them).
        let rough: Vec<f64> = (0..100)
            .map(|k| ((std::f64::consts::TAU * k as f64 - phi0) / omega * 25_600.0).round() / 25_600.0)
            .collect();
        let exact = profile_pulse_times(&rough, omega, phi0, drift);
        for (k, t) in exact.iter().enumerate() {
            assert!(
                (phi(*t) - std::f64::consts::TAU * k as f64).abs() < ROOT_TOLERANCE_S * omega * 10.0,
                "pulse {k}"
            );
        }
    }
}
