//! The diagnosis of a gear train without a tacho against its updated healthy
//! model and baseline ([`super::train_fit`], issue 5 §3).
//!
//! **Diagnosis** ([`locate_against_baseline`]): a localised tooth fault
//! modulates the mesh once a turn of its shaft and raises that shaft's
//! sidebands relative to the mesh harmonics (McFadden & Smith 1985); the
//! excess over the baseline, against a tolerance (3 dB or twice the
//! baseline's spread) and the noise of the block means, locates the shaft.
//! The shaft's low harmonics are left out: unbalance and misalignment, which
//! change with mounting and load, dominate them.
//! Then a broken tooth is fitted on each gear of a located shaft on the first
//! half of the blocks and kept if the second half's χ² falls by
//! [`super::KEEP_GAIN`].

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::orders::{Blocks, LineKind, OrderPicture, TrainLayout};
use super::train_fit::{
    error_with, model_picture, power_db, recording_picture, run_train, BaselineLevel, ShaftValues, TrainCalibration,
};
use super::DiagnoseError;
use crate::record::Recording;
use crate::scene::Rig;

/// One broken-tooth model run: shaft, gear, height lost and the change of the shaft levels.
type BreakageRun = (String, String, f64, ShaftValues);

/// The baseline levels of a (healthy) recording's picture.
pub fn baseline_levels(layout: &TrainLayout, rec: &OrderPicture, blocks: Blocks) -> Vec<BaselineLevel> {
    let mut out = Vec::new();
    for (c, name) in rec.channels.iter().enumerate() {
        for (s, sh) in layout.shafts.iter().enumerate() {
            let (level, _) = shaft_level(rec, c, s, blocks);
            out.push(BaselineLevel {
                channel: name.clone(),
                shaft: sh.link.clone(),
                level_db: level,
                spread_db: 0.0,
            });
        }
    }
    out
}

/// The baseline of several healthy recordings' levels: per channel and shaft
/// the mean in dB and the sample standard deviation (the healthy gearbox's
/// own variation, with load among other things).
pub fn merged_baseline(levels: &[Vec<BaselineLevel>]) -> Vec<BaselineLevel> {
    let Some(first) = levels.first() else {
        return Vec::new();
    };
    first
        .iter()
        .map(|b| {
            let v: Vec<f64> = levels
                .iter()
                .filter_map(|l| l.iter().find(|x| x.channel == b.channel && x.shaft == b.shaft))
                .map(|x| x.level_db)
                .collect();
            let n = v.len() as f64;
            let mean = v.iter().sum::<f64>() / n;
            let spread = if v.len() > 1 {
                (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
            } else {
                0.0
            };
            BaselineLevel {
                level_db: mean,
                spread_db: spread,
                ..b.clone()
            }
        })
        .collect()
}

/// Shaft `s`'s sidebands' synchronous power S relative to the mesh harmonics' M, in dB,
/// and the standard deviation of S from the noise of the block means
/// (var(|X̄|² − σ²) ≈ 2|X̄|²σ² + σ⁴ per bin, bins independent), relative to M.
fn shaft_level(rec: &OrderPicture, c: usize, s: usize, blocks: Blocks) -> (f64, f64) {
    let (p, n) = rec.get(blocks, c);
    level_of(&rec.kinds, p, n, s)
}

/// [`shaft_level`] of the line powers `p` with noise `n` on the bins `kinds`.
fn level_of(kinds: &[LineKind], p: &[f64], n: &[f64], s: usize) -> (f64, f64) {
    let mut sync = 0.0;
    let mut var = 0.0;
    let mut mesh = 0.0;
    for k in 0..p.len() {
        match kinds[k] {
            LineKind::Mesh => mesh += p[k],
            LineKind::Sideband(i) if i == s => {
                sync += p[k] - n[k];
                var += 2.0 * p[k] * n[k] + n[k] * n[k];
            }
            _ => {}
        }
    }
    let mesh = mesh.max(1e-300);
    (power_db(sync.max(1e-12 * mesh) / mesh), var.sqrt() / mesh)
}

/// One shaft's excess over the baseline in one channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShaftExcess {
    /// Channel.
    pub channel: String,
    /// Shaft link.
    pub shaft: String,
    /// Level of the recording, dB re its mesh lines.
    pub level_db: f64,
    /// Baseline level, dB.
    pub baseline_db: f64,
    /// Excess, dB.
    pub excess_db: f64,
    /// The excess it must reach to be located: the larger of
    /// [`LOCATE_EXCESS_DB`] and twice the baseline's spread, dB.
    pub tolerance_db: f64,
    /// (S − S_baseline) / σ: the excess in standard deviations of the block
    /// means' noise and the baseline's spread together.
    pub z: f64,
}

/// Excess of every shaft in every channel of `rec` over `baseline`, strongest first.
pub fn locate_against_baseline(
    layout: &TrainLayout,
    rec: &OrderPicture,
    baseline: &[BaselineLevel],
    blocks: Blocks,
) -> Vec<ShaftExcess> {
    let mut out = Vec::new();
    for (c, name) in rec.channels.iter().enumerate() {
        for (s, sh) in layout.shafts.iter().enumerate() {
            let Some(b) = baseline.iter().find(|b| &b.channel == name && b.shaft == sh.link) else {
                continue;
            };
            let (level, sd) = shaft_level(rec, c, s, blocks);
            let ratio = 10f64.powf(level / 10.0);
            let base = 10f64.powf(b.level_db / 10.0);
            out.push(ShaftExcess {
                channel: name.clone(),
                shaft: sh.link.clone(),
                level_db: level,
                baseline_db: b.level_db,
                excess_db: level - b.level_db,
                tolerance_db: LOCATE_EXCESS_DB.max(2.0 * b.spread_db),
                // The noise of the block means and the baseline's own spread
                // (a level known to ±s dB is a ratio known to ±s ln10/10 of itself).
                z: (ratio - base)
                    / (sd * sd + (base * b.spread_db * std::f64::consts::LN_10 / 10.0).powi(2))
                        .sqrt()
                        .max(1e-300),
            });
        }
    }
    out.sort_by(|a, b| b.excess_db.total_cmp(&a.excess_db));
    out
}

/// Excess over the baseline (dB) a shaft's lines must show to be located.
pub const LOCATE_EXCESS_DB: f64 = 3.0;
/// And its significance, in noise standard deviations of the block means.
pub const LOCATE_Z: f64 = 5.0;
/// Broken-tooth heights tried, in modules from the tip (2.25 m: the whole tooth of an ISO 53 rack).
pub const BREAKAGE_MODULES: [f64; 7] = [0.05, 0.1, 0.25, 0.5, 1.0, 1.5, 2.25];

/// One fitted tooth-breakage candidate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BreakageCandidate {
    /// Gear name.
    pub gear: String,
    /// Its shaft's link.
    pub shaft: String,
    /// Height lost, m (fitted on half A).
    pub height_lost_m: f64,
    /// χ² of the shaft levels on half A before and after.
    pub fit_chi2: [f64; 2],
    /// The same on the held-out half B.
    pub held_out_chi2: [f64; 2],
}

impl BreakageCandidate {
    /// Fall of χ² on the held-out half.
    pub fn held_out_gain(&self) -> f64 {
        self.held_out_chi2[0] - self.held_out_chi2[1]
    }
}

/// What one broken-tooth model would show against the baseline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// Gear.
    pub gear: String,
    /// Its shaft.
    pub shaft: String,
    /// Height lost, m.
    pub height_lost_m: f64,
    /// The channel where its shaft's sidebands rise most.
    pub channel: String,
    /// By how much over the baseline, dB.
    pub excess_db: f64,
    /// The tolerance there, dB.
    pub tolerance_db: f64,
}

/// A train diagnosis.
#[derive(Debug, Clone)]
pub struct TrainDiagnosis {
    /// The layout.
    pub layout: TrainLayout,
    /// The recording's track.
    pub track: super::orders::InputTrack,
    /// Every channel's and shaft's excess over the baseline (whole recording), strongest first.
    pub excess: Vec<ShaftExcess>,
    /// The located ones.
    pub located: Vec<ShaftExcess>,
    /// Every candidate fitted.
    pub candidates: Vec<BreakageCandidate>,
    /// Every broken-tooth model run: what it would raise its shaft's
    /// sidebands by over this recording's baseline in the channel where they
    /// rise most, against that channel's tolerance (the sensitivity of the
    /// diagnosis to a breakage of each size on each gear).
    pub sensitivity: Vec<Sensitivity>,
    /// Kept candidates (held-out gain ≥ [`super::KEEP_GAIN`]), best first, with their confidence.
    pub findings: Vec<(BreakageCandidate, f64)>,
    /// Mesh-line fit of the updated model on this recording, dB RMS.
    pub mesh_fit_db: f64,
    /// Shaft-level fit (RMS over channels and shafts of level − predicted, dB): baseline, and final.
    pub level_fit_db: [f64; 2],
    /// The channels of the updated model and of the final one, at the recording's sample times
    /// (calibrated: gains and mounts applied).
    pub signals: [Vec<(String, Vec<f64>)>; 2],
}

/// Shaft levels of a noise-free model picture seen through the calibration's mounts.
fn model_levels(layout: &TrainLayout, m: &OrderPicture, cal: &TrainCalibration) -> ShaftValues {
    let mut out = Vec::new();
    for (c, name) in m.channels.iter().enumerate() {
        let mount = cal.channels.iter().find(|x| &x.channel == name).and_then(|x| x.mount());
        let (p, _) = m.get(Blocks::Whole, c);
        let seen: Vec<f64> = p
            .iter()
            .enumerate()
            .map(|(k, p)| p * mount.map_or(1.0, |h| h.transmissibility(layout.order_of(k) * m.input_hz).powi(2)))
            .collect();
        let noise_free = vec![0.0; seen.len()];
        for (s, sh) in layout.shafts.iter().enumerate() {
            out.push((
                name.clone(),
                sh.link.clone(),
                level_of(&m.kinds, &seen, &noise_free, s).0,
            ));
        }
    }
    out
}

/// χ² of the recording's shaft levels on `blocks` against the baseline with
/// the power ratios `delta` (S/M per channel and shaft; empty: none) added: a
/// fault's lines add to the healthy gears' own in power (their phases are
/// unrelated).
fn level_chi2(
    layout: &TrainLayout,
    rec: &OrderPicture,
    cal: &TrainCalibration,
    delta: &[(String, String, f64)],
    blocks: Blocks,
) -> f64 {
    locate_against_baseline(layout, rec, &shifted(&cal.baseline, delta), blocks)
        .iter()
        .map(|e| e.z * e.z)
        .sum()
}

fn shifted(base: &[BaselineLevel], delta: &[(String, String, f64)]) -> Vec<BaselineLevel> {
    base.iter()
        .map(|b| {
            let d = delta
                .iter()
                .find(|(c, s, _)| c == &b.channel && s == &b.shaft)
                .map_or(0.0, |x| x.2);
            BaselineLevel {
                level_db: power_db((10f64.powf(b.level_db / 10.0) + d).max(0.0)),
                ..b.clone()
            }
        })
        .collect()
}

/// Calibrated channels of the train model over `samples` samples at `input_hz`.
fn calibrated_run(
    rig: &Rig,
    cal: &TrainCalibration,
    input_hz: f64,
    samples: usize,
    sample_rate_hz: f64,
) -> Result<Vec<(String, Vec<f64>)>, DiagnoseError> {
    let err = |e: crate::lumped::LumpedError| DiagnoseError::Model(format!("{}: {e}", rig.source().display()));
    let raw = run_train(rig, input_hz, samples, sample_rate_hz)?;
    raw.into_iter()
        .map(|(name, x)| {
            let c = cal.channels.iter().find(|c| c.channel == name);
            let x = match c.and_then(|c| c.mount()) {
                Some(h) => h.apply(&x, sample_rate_hz).map_err(err)?,
                None => x,
            };
            let g = c.map_or(1.0, |c| c.gain);
            Ok((name, x.into_iter().map(|v| v * g).collect()))
        })
        .collect()
}

/// Diagnoses `rec` against the updated train model `rig` (the scene `update`
/// wrote) and its calibration: locate the shafts whose sidebands stand above
/// the healthy baseline, fit a broken tooth on each gear of a located shaft
/// (every gear with `all_candidates`) on half A, keep it if the held-out half
/// B's χ² falls by at least [`super::KEEP_GAIN`].
pub fn diagnose(
    rig: &Rig,
    rec: &Recording,
    cal: &TrainCalibration,
    all_candidates: bool,
    progress: super::Progress<'_>,
) -> Result<TrainDiagnosis, DiagnoseError> {
    let layout = TrainLayout::from_rig(rig)?;
    let (pic, track) = recording_picture(rig, &layout, rec)?;
    let fs = rec.sample_rate_hz;
    for ch in &pic.channels {
        if !cal.channels.iter().any(|c| &c.channel == ch) || !cal.baseline.iter().any(|b| &b.channel == ch) {
            return Err(DiagnoseError::Input(format!(
                "channel `{ch}` has no calibration or baseline (the calibration was fitted on {})",
                cal.fitted_on
            )));
        }
    }
    progress(&format!(
        "tracked the input at {:.3} Hz; simulating the updated model",
        track.input_hz
    ));
    let healthy = model_picture(rig, &layout, track.input_hz, fs)?;
    let mesh_fit_db = error_with(&layout, &pic, &healthy, &cal.channels, Blocks::Whole).sqrt();
    let excess = locate_against_baseline(&layout, &pic, &cal.baseline, Blocks::Whole);
    let located: Vec<ShaftExcess> = excess
        .iter()
        .filter(|e| e.excess_db >= e.tolerance_db && e.z >= LOCATE_Z)
        .cloned()
        .collect();
    let healthy_levels = model_levels(&layout, &healthy, cal);
    let mut jobs = Vec::new();
    for sh in &layout.shafts {
        if !all_candidates && !located.iter().any(|e| e.shaft == sh.link) {
            continue;
        }
        for (gear, _) in &sh.gears {
            let module = rig
                .gears()
                .iter()
                .find(|g| &g.spec.name == gear)
                .map_or(0.0, |g| g.spec.module_m);
            for m in BREAKAGE_MODULES {
                jobs.push((sh.link.clone(), gear.clone(), m * module));
            }
        }
    }
    progress(&format!(
        "{} shaft level(s) located; fitting {} broken-tooth models",
        located.len(),
        jobs.len()
    ));
    let deltas: Vec<Result<BreakageRun, DiagnoseError>> = jobs
        .par_iter()
        .map(|(shaft, gear, h)| {
            let mut r = rig.clone();
            break_tooth(&mut r, gear, *h);
            let m = model_picture(&r, &layout, track.input_hz, fs)?;
            let lv = model_levels(&layout, &m, cal);
            let delta = lv
                .iter()
                .zip(&healthy_levels)
                .map(|(a, b)| {
                    (
                        a.0.clone(),
                        a.1.clone(),
                        10f64.powf(a.2 / 10.0) - 10f64.powf(b.2 / 10.0),
                    )
                })
                .collect();
            Ok((shaft.clone(), gear.clone(), *h, delta))
        })
        .collect();
    let chi = |d: &[(String, String, f64)], b: Blocks| level_chi2(&layout, &pic, cal, d, b);
    let (a0, b0) = (chi(&[], Blocks::A), chi(&[], Blocks::B));
    let mut candidates: Vec<(BreakageCandidate, ShaftValues)> = Vec::new();
    let mut sensitivity = Vec::new();
    for d in deltas {
        let (shaft, gear, h, delta) = d?;
        let predicted = shifted(&cal.baseline, &delta);
        if let Some((b, p)) = cal
            .baseline
            .iter()
            .zip(&predicted)
            .filter(|(b, _)| b.shaft == shaft)
            .max_by(|x, y| (x.1.level_db - x.0.level_db).total_cmp(&(y.1.level_db - y.0.level_db)))
        {
            sensitivity.push(Sensitivity {
                gear: gear.clone(),
                shaft: shaft.clone(),
                height_lost_m: h,
                channel: b.channel.clone(),
                excess_db: p.level_db - b.level_db,
                tolerance_db: LOCATE_EXCESS_DB.max(2.0 * b.spread_db),
            });
        }
        let a1 = chi(&delta, Blocks::A);
        let better = candidates
            .iter()
            .position(|(c, _)| c.gear == gear)
            .map(|i| (i, a1 < candidates[i].0.fit_chi2[1]));
        let cand = BreakageCandidate {
            gear: gear.clone(),
            shaft,
            height_lost_m: h,
            fit_chi2: [a0, a1],
            held_out_chi2: [b0, chi(&delta, Blocks::B)],
        };
        match better {
            None => candidates.push((cand, delta)),
            Some((i, true)) => candidates[i] = (cand, delta),
            Some((_, false)) => {}
        }
    }
    candidates.sort_by(|a, b| b.0.held_out_gain().total_cmp(&a.0.held_out_gain()));
    let findings: Vec<(BreakageCandidate, f64)> = candidates
        .iter()
        .filter(|(c, _)| c.held_out_gain() >= super::KEEP_GAIN)
        .take(1)
        .map(|(c, _)| (c.clone(), c.held_out_gain() / (c.held_out_gain() + super::KEEP_GAIN)))
        .collect();
    let rms = |v: &[ShaftExcess]| (v.iter().map(|e| e.excess_db.powi(2)).sum::<f64>() / v.len().max(1) as f64).sqrt();
    let final_delta = findings
        .first()
        .and_then(|(f, _)| candidates.iter().find(|(c, _)| c == f))
        .map(|(_, d)| d.clone())
        .unwrap_or_default();
    let after = locate_against_baseline(&layout, &pic, &shifted(&cal.baseline, &final_delta), Blocks::Whole);
    progress("simulating the before and after signals");
    let n = rec.len();
    let before_sig = calibrated_run(rig, cal, track.input_hz, n, fs)?;
    let after_sig = match findings.first() {
        Some((f, _)) => {
            let mut r = rig.clone();
            break_tooth(&mut r, &f.gear, f.height_lost_m);
            calibrated_run(&r, cal, track.input_hz, n, fs)?
        }
        None => before_sig.clone(),
    };
    Ok(TrainDiagnosis {
        level_fit_db: [rms(&excess), rms(&after)],
        layout,
        track,
        excess,
        located,
        candidates: candidates.into_iter().map(|(c, _)| c).collect(),
        sensitivity,
        findings,
        mesh_fit_db,
        signals: [before_sig, after_sig],
    })
}

/// Breaks tooth 0 of gear `gear` by `height_lost_m` from the tip, over the whole face.
pub fn break_tooth(rig: &mut Rig, gear: &str, height_lost_m: f64) {
    let broken = crate::gear::BrokenTooth {
        height_lost_m,
        face_span: [0.0, 1.0],
    };
    for m in &mut rig.meshes {
        if m.spec.pinion.name == gear {
            m.spec.pinion_faults.broken.push((0, broken.clone()));
        }
        if m.spec.gear.name == gear {
            m.spec.gear_faults.broken.push((0, broken.clone()));
        }
    }
    for g in &mut rig.gears {
        if g.spec.name == gear {
            g.faults.broken.push((0, broken.clone()));
        }
    }
}
