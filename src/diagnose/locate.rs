//! Locating the mismatch between the recording and a model, in the
//! synchronous picture: per channel and shaft, the orders fall into families
//! — the mesh harmonics h·z, the first-order shaft lines (orders 1, 2) and the
//! other (sideband) orders — each scored by the chi-square excess of its bins
//! over what noise and the model's tolerance explain:
//! Z = (Σ z_k − n) / √n, z_k the per-bin contributions of
//! [`super::objective`] (for a matching model each z_k has mean 1 and variance
//! ≈ 1, so Z ≈ N(0, 1)); a family is a mismatch when Z > [`FAMILY_Z`]. The
//! pattern across families points to physics: sidebands of one shaft to a
//! fault of its gear, order 1 alone to unbalance or eccentricity, mesh lines
//! alone to supports, housing, profile or friction.
//!
//! A sideband family is placed on a tooth by the residual TSA: the mesh lines
//! removed, its energy smoothed over one tooth pitch peaks where the faulty
//! tooth meshes; the tooth is the nearest 2πk/z to that angle.

use std::f64::consts::TAU;

use super::effects::Shaft;
use super::objective::{contributions, counted};
use super::sync::{Half, SyncSpectra};

/// Family excess (in standard deviations of the noise-only statistic) above
/// which a family is a located mismatch: 5σ, so that the ~12 families of a
/// recording give a false alarm on fewer than 1 in 10⁵ noise-only recordings.
pub const FAMILY_Z: f64 = 5.0;

/// The families of orders.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Mesh harmonics h·z.
    Mesh,
    /// Orders 1 and 2 of the shaft.
    ShaftLines,
    /// Every other order (sidebands of the mesh lines, a fault's comb).
    Sidebands,
}

impl Family {
    fn of(k: usize, z: usize) -> Family {
        if k % z == 0 {
            Family::Mesh
        } else if k <= 2 {
            Family::ShaftLines
        } else {
            Family::Sidebands
        }
    }
    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Family::Mesh => "mesh harmonics",
            Family::ShaftLines => "shaft orders 1-2",
            Family::Sidebands => "sidebands",
        }
    }
}

/// One located mismatch.
#[derive(Debug, Clone)]
pub struct Mismatch {
    /// Channel.
    pub channel: String,
    /// Shaft whose TSA holds it.
    pub shaft: Shaft,
    /// Family.
    pub family: Family,
    /// Strongest orders (up to 8), by excess.
    pub orders: Vec<usize>,
    /// Band of those orders at the mean shaft rate, Hz.
    pub band_hz: [f64; 2],
    /// Tooth placed from the residual TSA (sideband families only).
    pub tooth: Option<u32>,
    /// Excess over noise and tolerance, dB: 10 log₁₀(Σ z_k / n) over the family.
    pub excess_db: f64,
    /// The family statistic Z.
    pub z: f64,
}

/// The mismatches of `model` against `rec` (whole recording), strongest first.
pub fn locate(rec: &SyncSpectra, model: &SyncSpectra) -> Vec<Mismatch> {
    let mut out = Vec::new();
    for (ci, mi) in super::objective::channel_pairs(rec, model) {
        for (si, shaft) in Shaft::BOTH.into_iter().enumerate() {
            let r = rec.set(ci, shaft, Half::All);
            let m = model.set(mi, shaft, Half::All);
            let z = contributions(r, m);
            let teeth = rec.teeth[si] as usize;
            for family in [Family::Mesh, Family::ShaftLines, Family::Sidebands] {
                let bins: Vec<usize> = (0..z.len())
                    .filter(|&k| counted(shaft, k, rec.teeth) && Family::of(k, teeth) == family)
                    .collect();
                if bins.is_empty() {
                    continue;
                }
                let n = bins.len() as f64;
                let sum: f64 = bins.iter().map(|&k| z[k]).sum();
                let stat = (sum - n) / n.sqrt();
                if stat <= FAMILY_Z {
                    continue;
                }
                let mut ranked = bins.clone();
                ranked.sort_by(|a, b| z[*b].total_cmp(&z[*a]));
                let orders: Vec<usize> = ranked.into_iter().take(8).collect();
                let lo = *orders.iter().min().unwrap_or(&0) as f64 * rec.shaft_hz[si];
                let hi = *orders.iter().max().unwrap_or(&0) as f64 * rec.shaft_hz[si];
                let tooth = (family == Family::Sidebands).then(|| residual_tooth(r, m, teeth));
                out.push(Mismatch {
                    channel: rec.channels[ci].clone(),
                    shaft,
                    family,
                    orders,
                    band_hz: [lo, hi],
                    tooth,
                    excess_db: 10.0 * (sum / n).log10(),
                    z: stat,
                });
            }
        }
    }
    out.sort_by(|a, b| b.z.total_cmp(&a.z));
    out
}

/// The tooth where the residual TSA (recording − model, mesh orders and
/// orders 1–2 removed) carries its energy, smoothed over one tooth pitch.
fn residual_tooth(r: &super::sync::OrderSet, m: &super::sync::OrderSet, teeth: usize) -> u32 {
    let s = r.average.len().max(1);
    let mut res = vec![0.0; s];
    for k in 3..r.coef.len().min(m.coef.len()) {
        if k % teeth == 0 {
            continue;
        }
        let d = r.coef[k] - m.coef[k];
        for (j, v) in res.iter_mut().enumerate() {
            let phase = TAU * (k * j) as f64 / s as f64;
            *v += d.re * phase.cos() - d.im * phase.sin();
        }
    }
    let pitch = (s / teeth).max(1);
    // Energy in a window of one pitch starting at each angle: a fault's
    // response starts when its tooth enters the mesh and rings after.
    let e: Vec<f64> = res.iter().map(|v| v * v).collect();
    let mut best = (0usize, f64::MIN);
    for start in 0..s {
        let w: f64 = (0..pitch).map(|i| e[(start + i) % s]).sum();
        if w > best.1 {
            best = (start, w);
        }
    }
    // The window opens about half a pitch before the tooth's centre line
    // crosses the pitch point (it enters the mesh ~ε_α/2 pitches early).
    let centre = best.0 as f64 + 0.5 * pitch as f64;
    ((centre / s as f64 * teeth as f64).round() as usize % teeth) as u32
}

/// A short description of a mismatch.
pub fn describe(m: &Mismatch) -> String {
    let tooth = m.tooth.map_or(String::new(), |t| format!(", strongest near tooth {t}"));
    format!(
        "{} of the {} in `{}` exceed the model by {:.1} dB over the noise (Z = {:.0}), orders {:?} ({:.0}–{:.0} Hz){}",
        m.family.name(),
        m.shaft.name(),
        m.channel,
        m.excess_db,
        m.z,
        m.orders,
        m.band_hz[0],
        m.band_hz[1],
        tooth
    )
}
