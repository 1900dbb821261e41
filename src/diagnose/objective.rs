//! How well a model's synchronous picture matches the recording's.
//!
//! **Objective (fitting and selection).** Over every channel, both shafts and
//! every order k of the band (the gear's mesh orders are counted once, on the
//! pinion), a weighted squared error of the complex TSA coefficients
//! ```text
//! J = Σ |X_rec(k) − X_mod(k)|² / (σ²(k) + ρ² |X_rec(k)|² + ε²)
//! ```
//! σ²(k) is the recording's own noise on X(k) (from the spread of its
//! revolutions), ρ the relative amplitude the nominal model is trusted to
//! ([`MODEL_TOLERANCE`]), ε a floor against noise-free inputs. J is a
//! chi-square: a model that equals the recording within noise and tolerance
//! scores about one per bin; a line the model lacks scores its power over the
//! noise. It is computed on the fit half (A) for fitting and on the held-out
//! half (B) for selection.
//!
//! **Metric (reported `fit`).** The RMS, over the orders where the recording or
//! a compared model stands 3σ above the recording's noise, of the level
//! difference |20 log₁₀(max(|X_rec|, 2σ) / max(|X_mod|, 2σ))| in dB: a line
//! the model misses counts its height over the noise floor, a line matched
//! within noise counts ~0 dB; lines big and small weigh alike (a sideband
//! 30 dB below the mesh line matters as much as the mesh line), which is what
//! a diagnosis needs; bins at the noise floor are left out, since no model can
//! fit noise.

use rustfft::num_complex::Complex64;

use super::effects::Shaft;
use super::sync::{Half, OrderSet, SyncSpectra};

/// Relative amplitude error ρ of the nominal model's lines that is not
/// counted as a mismatch: 25 % (≈ 2 dB). A planar 6-DOF model and the
/// spatial 18-DOF model of the same rig A differ on the mesh lines below
/// 6 kHz by this much (with ρ = 10 % a control recording of lumped18 showed a
/// mesh-line mismatch against lumped6 at Z = 60), and no catalogue effect is
/// meant to absorb the difference between two models of one rig.
pub const MODEL_TOLERANCE: f64 = 0.25;

/// Whether order k of `shaft` takes part (gear mesh orders are the pinion's).
pub fn counted(shaft: Shaft, k: usize, teeth: [u32; 2]) -> bool {
    k > 0 && !(shaft == Shaft::Gear && k % teeth[1] as usize == 0)
}

fn floor2(rec: &OrderSet) -> f64 {
    let peak = rec.coef.iter().map(|c| c.norm_sqr()).fold(0.0, f64::max);
    1e-12 * peak + 1e-300
}

/// The weight 1/(σ² + ρ²|X|² + ε²) of each order of a recording's set.
pub fn weights(rec: &OrderSet) -> Vec<f64> {
    let e2 = floor2(rec);
    rec.coef
        .iter()
        .zip(&rec.var)
        .map(|(c, v)| 1.0 / (v + MODEL_TOLERANCE * MODEL_TOLERANCE * c.norm_sqr() + e2))
        .collect()
}

/// The channels of `model` matched by name to those of `rec`: (rec index, model index).
pub fn channel_pairs(rec: &SyncSpectra, model: &SyncSpectra) -> Vec<(usize, usize)> {
    rec.channels
        .iter()
        .enumerate()
        .filter_map(|(i, n)| model.channels.iter().position(|m| m == n).map(|j| (i, j)))
        .collect()
}

/// J of `model` against `rec` on `half`, and the number of bins.
pub fn objective(rec: &SyncSpectra, model: &SyncSpectra, half: Half) -> (f64, usize) {
    let (mut j, mut n) = (0.0, 0usize);
    for (ci, mi) in channel_pairs(rec, model) {
        for shaft in Shaft::BOTH {
            let r = rec.set(ci, shaft, half);
            let m = model.set(mi, shaft, half);
            let w = weights(r);
            for (k, (wk, (a, b))) in w.iter().zip(r.coef.iter().zip(&m.coef)).enumerate() {
                if counted(shaft, k, rec.teeth) {
                    j += wk * (a - b).norm_sqr();
                    n += 1;
                }
            }
        }
    }
    (j, n)
}

/// The per-bin chi-square contributions z_k of `model` against `rec` on `half`,
/// for one channel pair and shaft.
pub fn contributions(r: &OrderSet, m: &OrderSet) -> Vec<f64> {
    let w = weights(r);
    (0..r.coef.len().min(m.coef.len()))
        .map(|k| w[k] * (r.coef[k] - m.coef[k]).norm_sqr())
        .collect()
}

/// The dB metric of each of `models` against `rec` (whole recording), on the
/// orders where the recording or any of `models` stands 3σ above the noise.
pub fn level_error_db(rec: &SyncSpectra, models: &[&SyncSpectra]) -> Vec<f64> {
    let mut sums = vec![0.0; models.len()];
    let mut count = 0usize;
    for (ci, n) in rec.channels.iter().enumerate() {
        let idx: Vec<Option<usize>> = models.iter().map(|m| m.channels.iter().position(|c| c == n)).collect();
        if idx.iter().any(Option::is_none) {
            continue;
        }
        for shaft in Shaft::BOTH {
            let r = rec.set(ci, shaft, Half::All);
            let sets: Vec<&OrderSet> = models
                .iter()
                .zip(&idx)
                .filter_map(|(m, i)| i.map(|i| m.set(i, shaft, Half::All)))
                .collect();
            for k in 0..r.coef.len() {
                if !counted(shaft, k, rec.teeth) {
                    continue;
                }
                let sigma = r.var[k].sqrt().max(floor2(r).sqrt());
                let level = |c: Complex64| c.norm();
                let significant = level(r.coef[k]) > 3.0 * sigma
                    || sets
                        .iter()
                        .any(|s| s.coef.get(k).is_some_and(|c| level(*c) > 3.0 * sigma));
                if !significant {
                    continue;
                }
                count += 1;
                let fl = 2.0 * sigma;
                for (acc, s) in sums.iter_mut().zip(&sets) {
                    let m = s.coef.get(k).map_or(0.0, |c| level(*c));
                    let d = 20.0 * (level(r.coef[k]).max(fl) / m.max(fl)).log10();
                    *acc += d * d;
                }
            }
        }
    }
    sums.iter().map(|s| (s / count.max(1) as f64).sqrt()).collect()
}
