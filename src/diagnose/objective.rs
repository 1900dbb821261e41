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
//! **Metric (reported `fit`).** The same J over the whole recording, as the
//! chi-square excess per compared order line E = J/n − 1 ([`fit_metric`]):
//! E ≈ 0 (± √(2/n)) when the model matches the recording within its noise and
//! the model tolerance, and E is the mean excess power of what the model
//! misses, in units of each line's own noise, otherwise. One quantity is
//! fitted, selected on and reported, so a fit can never improve the objective
//! and worsen the report (an earlier dB-level metric did: it compared
//! magnitudes only while J compared complex lines, and a candidate that shrank
//! mesh lines whose phase the model had wrong lowered J and raised the dB
//! error). Complex lines are kept on purpose: the phase of an order line
//! relative to the tacho is what places an eccentricity's phase and a fault's
//! tooth; the acquisition delay that would otherwise corrupt it is calibrated
//! first ([`super::calibrate`]).
//!
use rustfft::num_complex::Complex64;

use super::effects::Shaft;
use super::sync::{Half, OrderSet, SyncSpectra};

/// Relative (complex) error ρ of the nominal model's lines that is not counted
/// as a mismatch: 10 %. Measured, not tuned: on rig A the planar 6-DOF model and
/// the spatial 18-DOF model (tilting discs, the mesh in 20 slices, bearing
/// housings: `assets/recordings/rig_a_lumped18.urdf`) of the same rig differ on
/// the mesh harmonics below 6 kHz by at most 8 % (|X₆ − X₁₈| / |X₁₈|, 4 % in
/// amplitude and 4° in phase, once the acquisition delay is calibrated;
/// `tests/diagnose_rig_a.rs` checks it stays below ρ). No catalogue effect is
/// meant to absorb the difference between two models of one rig.
pub const MODEL_TOLERANCE: f64 = 0.10;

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
    delayed_objective(rec, model, half, 0.0)
}

/// J of `model` delayed by `delay_s` (each order line turned by e^{−iωτ} at
/// its mean frequency) against `rec` on `half`, and the number of bins.
pub fn delayed_objective(rec: &SyncSpectra, model: &SyncSpectra, half: Half, delay_s: f64) -> (f64, usize) {
    let (mut j, mut n) = (0.0, 0usize);
    for (ci, mi) in channel_pairs(rec, model) {
        for (si, shaft) in Shaft::BOTH.into_iter().enumerate() {
            let r = rec.set(ci, shaft, half);
            let m = model.set(mi, shaft, half);
            let w = weights(r);
            let step = -std::f64::consts::TAU * rec.shaft_hz[si] * delay_s;
            for (k, (wk, (a, b))) in w.iter().zip(r.coef.iter().zip(&m.coef)).enumerate() {
                if counted(shaft, k, rec.teeth) {
                    let turn = if delay_s == 0.0 {
                        Complex64::new(1.0, 0.0)
                    } else {
                        Complex64::from_polar(1.0, step * k as f64)
                    };
                    j += wk * (a - b * turn).norm_sqr();
                    n += 1;
                }
            }
        }
    }
    (j, n)
}

/// J of `model` against `rec` on `half` over the mesh harmonics alone (the
/// pinion's orders that are multiples of its teeth), and their number: what
/// a change of every tooth alike (a contact law, a tip relief) can move.
pub fn mesh_objective(rec: &SyncSpectra, model: &SyncSpectra, half: Half) -> (f64, usize) {
    mesh_lines_objective(rec, half, 0.0, |name| {
        let mi = model.channels.iter().position(|m| m == name)?;
        Some(model.set(mi, Shaft::Pinion, half))
    })
}

/// J of a model's pinion lines `model` (one [`OrderSet`] per channel of
/// `channels`, e.g. [`super::sync::ShaftClock::pinion_prefix_lines`]) against
/// `rec`'s pinion set on `half`, over the mesh harmonics alone, each turned by
/// the delay `delay_s`, and the number of lines.
pub fn delayed_mesh_objective(
    rec: &SyncSpectra,
    channels: &[String],
    model: &[OrderSet],
    half: Half,
    delay_s: f64,
) -> (f64, usize) {
    mesh_lines_objective(rec, half, delay_s, |name| {
        channels.iter().position(|c| c == name).map(|mi| &model[mi])
    })
}

/// J over the mesh harmonics of `rec`'s pinion sets on `half` against the
/// pinion set `model_set` gives for each channel name (channels it has none
/// for are left out), each model line turned by the delay `delay_s`.
fn mesh_lines_objective<'a>(
    rec: &SyncSpectra,
    half: Half,
    delay_s: f64,
    model_set: impl Fn(&str) -> Option<&'a OrderSet>,
) -> (f64, usize) {
    let (mut j, mut n) = (0.0, 0usize);
    let z = rec.teeth[0] as usize;
    let step = -std::f64::consts::TAU * rec.shaft_hz[0] * delay_s;
    for (ci, name) in rec.channels.iter().enumerate() {
        let Some(m) = model_set(name) else { continue };
        let r = rec.set(ci, Shaft::Pinion, half);
        let w = weights(r);
        for (k, (wk, (a, b))) in w.iter().zip(r.coef.iter().zip(&m.coef)).enumerate() {
            if k > 0 && k % z == 0 {
                j += wk * (a - b * Complex64::from_polar(1.0, step * k as f64)).norm_sqr();
                n += 1;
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

/// The reported fit metric of `model` against `rec` over the whole recording:
/// the chi-square excess per compared order line, E = J/n − 1 (see the module
/// doc). The same J the fits minimise and the selection judges, so a fit that
/// lowers J lowers E.
pub fn fit_metric(rec: &SyncSpectra, model: &SyncSpectra) -> f64 {
    let (j, n) = objective(rec, model, Half::All);
    j / n.max(1) as f64 - 1.0
}
