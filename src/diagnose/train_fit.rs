//! Model updating and diagnosis of a multi-shaft train from recordings without
//! a tacho, in the order domain of [`super::orders`] (issue 5 §3), with the
//! train model (`lumped::train`) as the nominal.
//!
//! **Updating** ([`update`]) fits, on one healthy recording:
//! - per channel, the sensor's gain (the recordings' unit is unknown) and,
//!   optionally, a mounting resonance between the bearing and the sensor
//!   ([`HousingSensor`]: f_h, ζ_h), whose transmissibility multiplies the
//!   model's line amplitudes (exact for line spectra of a linear mount);
//! - for the whole train, the scale of the analytic mesh stiffness and the
//!   mesh damping ratio (the two things the nominal model holds uncertain,
//!   as in `diagnose`'s calibration), on a grid, each point a simulation;
//!
//! minimising the mesh-line error over the mesh harmonics
//! ```text
//! J = mean over channels c and mesh bins k of [10 log₁₀(P_k / (g_c² T_c(f_k)² M_k + σ_k²))]²
//! ```
//! with P_k the recording's line power, σ_k² its noise (block spread), M_k
//! the model's line power and T_c the mount's transmissibility. Only the mesh
//! harmonics are compared: they are what a healthy, error-free model holds.
//! Their combinations (32 − 19.2 = 12.8 …) are weak in the model and sit on
//! the intermediate shaft's harmonic grid, where a real gearbox's own shaft
//! content outgrows them by 20–40 dB (measured on the SpectraQuest records).
//! The recording's shaft-order content (the real gears' run-out, pitch
//! errors…) is kept as the **baseline**: per channel and shaft, the
//! synchronous power S of the sidebands that shaft alone puts about the mesh
//! harmonics (±1…3 turns of it), relative to the mesh harmonics' M,
//! 10 log₁₀(S_cs / M_c) in dB; with several healthy recordings, their mean and
//! spread.
//!
//! **Diagnosis** ([`locate_against_baseline`]): a localised tooth fault
//! modulates the mesh once a turn of its shaft and raises that shaft's
//! sidebands relative to the mesh harmonics (McFadden & Smith 1985); the
//! excess over the baseline, against a tolerance (3 dB or twice the
//! baseline's spread) and the noise of the block means, locates the shaft.
//! The shaft's low harmonics are left out: unbalance and misalignment, which
//! change with mounting and load, dominate them.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::orders::{line_kinds, picture, track_input, Blocks, LineKind, OrderPicture, TrainLayout};
use super::DiagnoseError;
use crate::lumped::HousingSensor;
use crate::lumped::{simulate_train_channels, LumpedTrain};
use crate::record::Recording;
use crate::scene::Rig;
use crate::stiffness::TvmsOptions;

/// A value per (channel, shaft): the shaft levels of a model (dB) or the
/// change of their power ratio a fault brings.
pub type ShaftValues = Vec<(String, String, f64)>;
/// One point of the update's grid fitted: the adjustment, the channels' calibration, J and the model's picture.
type GridFit = (Adjustment, Vec<ChannelCalibration>, f64, OrderPicture);
/// One broken-tooth model run: shaft, gear, height lost and the change of the shaft levels.
type BreakageRun = (String, String, f64, ShaftValues);

/// Highest order compared: the lower of 120 input orders and 0.4 f_s.
pub const MAX_ORDER: f64 = 120.0;
/// Mesh stiffness scales tried (the analytic PEM TVMS against measured
/// stiffness differs by tens of per cent; README "Mesh stiffness").
pub const STIFFNESS_SCALES: [f64; 5] = [0.6, 0.8, 1.0, 1.25, 1.6];
/// Scales of every bearing's stiffness tried: the replica's 1e8 N/m is an
/// assumption (its data sheet gives none), real bench bearings in their
/// housings range over a decade or more.
pub const SUPPORT_SCALES: [f64; 4] = [0.1, 0.3, 1.0, 3.0];
/// Mesh damping ratios tried (the range seed 000 §1 and seed 002 quote: 0.03–0.17).
pub const MESH_DAMPING: [f64; 3] = [0.035, 0.07, 0.14];
/// Mount damping ratios tried.
const MOUNT_DAMPING: [f64; 4] = [0.03, 0.06, 0.12, 0.25];
/// Bounds of a mount's damping ratio in its refinement: a bolted housing's
/// modes are damped 2–50 % (below 2 % the fit would grow a narrow peak on
/// one line, which is no mount's).
const MOUNT_DAMPING_BOUNDS: [f64; 2] = [0.02, 0.5];
/// Mount frequencies tried: log-spaced from this to 0.45 f_s.
const MOUNT_LOWEST_HZ: f64 = 300.0;
const MOUNT_STEPS: usize = 40;
/// Train periods simulated (the model is noise-free: two blocks per half).
const MODEL_BLOCKS: usize = 4;
/// Settling time of each simulation, s.
const SETTLE_S: f64 = 0.1;

/// One channel's calibration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChannelCalibration {
    /// Channel name.
    pub channel: String,
    /// Recording unit per m/s² of the model.
    pub gain: f64,
    /// Mounting resonance, Hz (None: the sensor reads the bearing).
    pub mount_frequency_hz: Option<f64>,
    /// Its damping ratio.
    pub mount_damping_ratio: Option<f64>,
}

impl ChannelCalibration {
    fn mount(&self) -> Option<HousingSensor> {
        Some(HousingSensor {
            frequency_hz: self.mount_frequency_hz?,
            damping_ratio: self.mount_damping_ratio?,
        })
    }
}

/// One channel's and shaft's baseline level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaselineLevel {
    /// Channel.
    pub channel: String,
    /// Shaft link.
    pub shaft: String,
    /// 10 log₁₀(S/M), dB (the mean over the baseline's recordings).
    pub level_db: f64,
    /// Its sample standard deviation over those recordings, dB (0 with one).
    #[serde(default)]
    pub spread_db: f64,
}

/// What `update` writes beside the updated scene (the `.calibration.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainCalibration {
    /// The recording it was fitted on.
    pub fitted_on: String,
    /// Scale of the mesh stiffness (applied to the gears' Young's modulus in the scene written).
    pub stiffness_scale: f64,
    /// Mesh damping ratio of every mesh (written into the scene).
    pub mesh_damping_ratio: f64,
    /// Scale of every bearing's stiffness (written into the scene).
    #[serde(default = "one")]
    pub support_scale: f64,
    /// Per channel.
    pub channels: Vec<ChannelCalibration>,
    /// The healthy recording's shaft levels.
    pub baseline: Vec<BaselineLevel>,
    /// J (dB RMS) of the nominal model with fitted gains, and of the updated model.
    pub fit_db: [f64; 2],
}

fn one() -> f64 {
    1.0
}

/// The parameters of the train model that updating fits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adjustment {
    /// Scale of the mesh stiffness (the gears' Young's modulus).
    pub stiffness_scale: f64,
    /// Mesh damping ratio of every mesh (None: the scene's).
    pub mesh_damping_ratio: Option<f64>,
    /// Scale of every linear bearing's stiffness.
    pub support_scale: f64,
}

impl Default for Adjustment {
    fn default() -> Self {
        Adjustment {
            stiffness_scale: 1.0,
            mesh_damping_ratio: None,
            support_scale: 1.0,
        }
    }
}

impl TrainCalibration {
    /// The adjustment it holds.
    pub fn adjustment(&self) -> Adjustment {
        Adjustment {
            stiffness_scale: self.stiffness_scale,
            mesh_damping_ratio: Some(self.mesh_damping_ratio),
            support_scale: self.support_scale,
        }
    }
}

/// The train's rig with `adj` applied.
pub fn adjusted_rig(rig: &Rig, adj: Adjustment) -> Rig {
    let Adjustment {
        stiffness_scale,
        mesh_damping_ratio,
        support_scale,
    } = adj;
    let mut rig = rig.clone();
    for b in &mut rig.bearings {
        if let crate::scene::BearingStiffness::Linear(k) = &mut b.stiffness {
            *k *= support_scale;
        }
    }
    for m in &mut rig.meshes {
        m.spec.pinion.material.youngs_modulus_pa *= stiffness_scale;
        m.spec.gear.material.youngs_modulus_pa *= stiffness_scale;
        if let Some(z) = mesh_damping_ratio {
            m.spec.damping_ratio = z;
        }
    }
    for g in &mut rig.gears {
        g.spec.material.youngs_modulus_pa *= stiffness_scale;
    }
    rig
}

/// A recording's channels that the scene's probes give.
pub fn scene_channels(rig: &Rig, rec: &Recording) -> Result<Vec<(String, Vec<f64>)>, DiagnoseError> {
    let names: Vec<String> = rig.channels().iter().map(|s| s.to_string()).collect();
    let out: Vec<(String, Vec<f64>)> = rec
        .signal_channels()
        .filter(|c| names.contains(&c.name))
        .map(|c| (c.name.clone(), c.samples.clone()))
        .collect();
    if out.is_empty() {
        return Err(DiagnoseError::Input(format!(
            "no channel of the recording is one of the scene's probes ({})",
            names.join(", ")
        )));
    }
    Ok(out)
}

/// The recording's order picture and its track.
pub fn recording_picture(
    rig: &Rig,
    layout: &TrainLayout,
    rec: &Recording,
) -> Result<(OrderPicture, super::orders::InputTrack), DiagnoseError> {
    let channels = scene_channels(rig, rec)?;
    let nominal_hz = rec
        .operating_point
        .pinion_shaft_hz()
        .unwrap_or(rig.drive().speed_rad_per_s / std::f64::consts::TAU);
    let track = track_input(layout, &channels, rec.sample_rate_hz, nominal_hz)?;
    let max_order = max_order(rec.sample_rate_hz, track.input_hz);
    let pic = picture(layout, &track, &channels, rec.sample_rate_hz, max_order)?;
    Ok((pic, track))
}

fn max_order(sample_rate_hz: f64, input_hz: f64) -> f64 {
    MAX_ORDER.min(0.4 * sample_rate_hz / input_hz).floor()
}

/// The train model's channels over `samples` samples at a constant `input_hz`.
fn run_train(
    rig: &Rig,
    input_hz: f64,
    samples: usize,
    sample_rate_hz: f64,
) -> Result<Vec<(String, Vec<f64>)>, DiagnoseError> {
    let mut rig = rig.clone();
    rig.drive.speed_rad_per_s = std::f64::consts::TAU * input_hz;
    rig.drive.speed_drift_rad_per_s2 = 0.0;
    let err =
        |e: crate::lumped::LumpedError| DiagnoseError::Model(format!("train model of {}: {e}", rig.source().display()));
    let model = LumpedTrain::from_rig(&rig, &TvmsOptions::default()).map_err(err)?;
    simulate_train_channels(&model, &rig, samples, sample_rate_hz, SETTLE_S).map_err(err)
}

/// The train model's order picture at `input_hz`, sampled at `sample_rate_hz`.
pub fn model_picture(
    rig: &Rig,
    layout: &TrainLayout,
    input_hz: f64,
    sample_rate_hz: f64,
) -> Result<OrderPicture, DiagnoseError> {
    let revs = (MODEL_BLOCKS * layout.period_revs + 2) as f64;
    let samples = (revs * sample_rate_hz / input_hz).ceil() as usize;
    let channels = run_train(rig, input_hz, samples, sample_rate_hz)?;
    let track = track_input(layout, &channels, sample_rate_hz, input_hz)?;
    picture(
        layout,
        &track,
        &channels,
        sample_rate_hz,
        max_order(sample_rate_hz, input_hz),
    )
}

fn power_db(x: f64) -> f64 {
    10.0 * x.max(1e-300).log10()
}

/// Lowest ratio of a compared mesh line's power to its noise σ² (10 dB): the
/// dB error of a line at the noise is itself noise (10 log₁₀ of an
/// exponential variable scatters by 5.6 dB), which would swamp the lines
/// that carry the fit.
pub const MIN_LINE_SNR: f64 = 10.0;

/// The mesh harmonics' bins of `rec` channel `c` on `blocks`
/// that stand [`MIN_LINE_SNR`] above their noise.
fn mesh_bins(layout: &TrainLayout, rec: &OrderPicture, c: usize, nbins: usize, blocks: Blocks) -> Vec<usize> {
    let kinds = line_kinds(layout, layout.order_of(nbins.saturating_sub(1)));
    let (p, n) = rec.get(blocks, c);
    (0..nbins.min(kinds.len()))
        .filter(|&k| kinds[k] == LineKind::Mesh && p[k] >= MIN_LINE_SNR * n[k])
        .collect()
}

/// A recording's picture against a model's, on the mesh lines.
struct Comparison<'a> {
    rec: &'a OrderPicture,
    model: &'a OrderPicture,
    blocks: Blocks,
    /// Compared bins per recording channel ([`mesh_bins`]).
    bins: Vec<Vec<usize>>,
    /// Frequency of every bin, Hz.
    orders_hz: Vec<f64>,
}

impl<'a> Comparison<'a> {
    fn new(layout: &TrainLayout, rec: &'a OrderPicture, model: &'a OrderPicture, blocks: Blocks) -> Self {
        let len = |p: &OrderPicture| p.whole[0].first().map_or(0, |v| v.len());
        let nbins = len(rec).min(len(model));
        Comparison {
            rec,
            model,
            blocks,
            bins: (0..rec.channels.len())
                .map(|c| mesh_bins(layout, rec, c, nbins, blocks))
                .collect(),
            orders_hz: (0..nbins).map(|k| layout.order_of(k) * rec.input_hz).collect(),
        }
    }

    /// The model's channel of recording channel `c`.
    fn model_channel(&self, c: usize) -> Result<usize, DiagnoseError> {
        let name = &self.rec.channels[c];
        self.model
            .channels
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| DiagnoseError::Model(format!("the model has no channel `{name}`")))
    }

    /// Mean squared dB error of channel `c` with gain `gain` and mount `mount`.
    fn error(&self, c: usize, mc: usize, gain: f64, mount: Option<HousingSensor>) -> f64 {
        let (p, n) = self.rec.get(self.blocks, c);
        let (m, _) = self.model.get(Blocks::Whole, mc);
        let bins = &self.bins[c];
        let sum: f64 = bins
            .iter()
            .map(|&k| {
                let t = mount.map_or(1.0, |h| h.transmissibility(self.orders_hz[k]));
                let e = power_db(p[k]) - power_db(gain * gain * t * t * m[k] + n[k]);
                e * e
            })
            .sum();
        sum / bins.len().max(1) as f64
    }

    /// The gain minimising [`Self::error`] (golden section on ln g over 1e-8..1e8), with that error.
    fn best_gain(&self, c: usize, mc: usize, mount: Option<HousingSensor>) -> (f64, f64) {
        let (lg, j) = golden_min(
            |lg| self.error(c, mc, lg.exp(), mount),
            (1e-8f64).ln(),
            (1e8f64).ln(),
            1e-4,
        );
        (lg.exp(), j)
    }

    /// J (mean dB² over channels) under `cal`; with `refit_gains`, each
    /// channel's gain re-fitted first (the mounts kept).
    fn error_with(&self, cal: &[ChannelCalibration], refit_gains: bool) -> f64 {
        let mut total = 0.0;
        let mut n = 0;
        for (c, name) in self.rec.channels.iter().enumerate() {
            let (Ok(mc), Some(cc)) = (self.model_channel(c), cal.iter().find(|x| &x.channel == name)) else {
                continue;
            };
            total += if refit_gains {
                self.best_gain(c, mc, cc.mount()).1
            } else {
                self.error(c, mc, cc.gain, cc.mount())
            };
            n += 1;
        }
        total / n.max(1) as f64
    }
}

/// The minimum of `f` on [a, b] by golden-section search to a bracket of `tol`: (x, f(x)).
fn golden_min(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> (f64, f64) {
    let (mut a, mut b) = (a, b);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (b - r * (b - a), a + r * (b - a));
    let (mut f1, mut f2) = (f(x1), f(x2));
    while b - a > tol {
        if f1 < f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - r * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + r * (b - a);
            f2 = f(x2);
        }
    }
    let x = 0.5 * (a + b);
    (x, f(x))
}

/// Passes of the mount's refinement after its grid.
const MOUNT_REFINE_PASSES: usize = 3;

/// Every channel's gain and mount fitted on `blocks` of `rec` against `model`
/// (`with_mount` false: gain only); returns them with J (mean dB² over channels).
pub fn fit_channels(
    layout: &TrainLayout,
    rec: &OrderPicture,
    model: &OrderPicture,
    with_mount: bool,
    blocks: Blocks,
    sample_rate_hz: f64,
) -> Result<(Vec<ChannelCalibration>, f64), DiagnoseError> {
    let cmp = Comparison::new(layout, rec, model, blocks);
    let top = 0.45 * sample_rate_hz;
    let mounts: Vec<Option<HousingSensor>> = std::iter::once(None)
        .chain((0..MOUNT_STEPS).flat_map(|i| {
            let f = MOUNT_LOWEST_HZ * (top / MOUNT_LOWEST_HZ).powf(i as f64 / (MOUNT_STEPS - 1) as f64);
            MOUNT_DAMPING.iter().map(move |z| {
                Some(HousingSensor {
                    frequency_hz: f,
                    damping_ratio: *z,
                })
            })
        }))
        .filter(|m| with_mount || m.is_none())
        .collect();
    let mut out = Vec::new();
    let mut total = 0.0;
    for (c, name) in rec.channels.iter().enumerate() {
        let mc = cmp.model_channel(c)?;
        let (mut mount, (mut gain, mut j)) = mounts
            .iter()
            .map(|m| (*m, cmp.best_gain(c, mc, *m)))
            .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
            .expect("at least the no-mount case");
        // Off the grid: the frequency within a grid step either side, the
        // damping within a factor 2, in turns (the gain fitted at each point).
        if let Some(h0) = mount {
            let step = (top / MOUNT_LOWEST_HZ).ln() / (MOUNT_STEPS - 1) as f64;
            let mut h = h0;
            for _ in 0..MOUNT_REFINE_PASSES {
                let with = |f: f64, z: f64| {
                    Some(HousingSensor {
                        frequency_hz: f,
                        damping_ratio: z,
                    })
                };
                let lf0 = h.frequency_hz.ln();
                let (lf, _) = golden_min(
                    |lf| cmp.best_gain(c, mc, with(lf.exp(), h.damping_ratio)).1,
                    lf0 - step,
                    lf0 + step,
                    1e-4,
                );
                h.frequency_hz = lf.exp().min(top);
                let lz0 = h.damping_ratio.ln();
                let [zlo, zhi] = MOUNT_DAMPING_BOUNDS.map(f64::ln);
                let (lz, _) = golden_min(
                    |lz| cmp.best_gain(c, mc, with(h.frequency_hz, lz.exp())).1,
                    (lz0 - 2f64.ln()).max(zlo),
                    (lz0 + 2f64.ln()).min(zhi),
                    1e-3,
                );
                h.damping_ratio = lz.exp();
            }
            let (g, jr) = cmp.best_gain(c, mc, Some(h));
            if jr < j {
                (mount, gain, j) = (Some(h), g, jr);
            }
        }
        total += j;
        out.push(ChannelCalibration {
            channel: name.clone(),
            gain,
            mount_frequency_hz: mount.map(|h| h.frequency_hz),
            mount_damping_ratio: mount.map(|h| h.damping_ratio),
        });
    }
    Ok((out, total / rec.channels.len() as f64))
}

/// J (mean dB² over channels) of `model` under the calibration `cal` against `rec`.
pub fn error_with(
    layout: &TrainLayout,
    rec: &OrderPicture,
    model: &OrderPicture,
    cal: &[ChannelCalibration],
    blocks: Blocks,
) -> f64 {
    Comparison::new(layout, rec, model, blocks).error_with(cal, false)
}

/// The baseline levels of a (healthy) recording's picture.
pub fn baseline_levels(layout: &TrainLayout, rec: &OrderPicture, blocks: Blocks) -> Vec<BaselineLevel> {
    let mut out = Vec::new();
    for (c, name) in rec.channels.iter().enumerate() {
        for (s, sh) in layout.shafts.iter().enumerate() {
            let (level, _) = shaft_level(layout, rec, c, s, blocks);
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
fn shaft_level(layout: &TrainLayout, rec: &OrderPicture, c: usize, s: usize, blocks: Blocks) -> (f64, f64) {
    let (p, n) = rec.get(blocks, c);
    let kinds = line_kinds(layout, layout.order_of(p.len().saturating_sub(1)));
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
            let (level, sd) = shaft_level(layout, rec, c, s, blocks);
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

/// The result of [`update`].
#[derive(Debug, Clone)]
pub struct Updated {
    /// The calibration (scene changes and channels).
    pub calibration: TrainCalibration,
    /// The layout.
    pub layout: TrainLayout,
    /// The recording's track: rate check.
    pub track: super::orders::InputTrack,
    /// The nominal model's gains fitted on the same recording (the "before").
    pub nominal_gains: Vec<ChannelCalibration>,
    /// The order pictures of the recording, the nominal and the updated model.
    pub pictures: [OrderPicture; 3],
}

/// One channel's compared mesh harmonics as (order, dB).
#[derive(Debug, Clone)]
pub struct ChannelLines {
    /// Channel.
    pub channel: String,
    /// The recording's.
    pub recording: Vec<(f64, f64)>,
    /// The nominal model's with its fitted gain.
    pub nominal: Vec<(f64, f64)>,
    /// The updated model's with its gain and mount.
    pub updated: Vec<(f64, f64)>,
}

impl Updated {
    /// Per recording channel, the compared mesh lines as (order, dB) of the
    /// recording, the nominal model (its gain) and the updated model (gain and
    /// mount): what `update --plot` draws.
    pub fn mesh_lines_db(&self) -> Vec<ChannelLines> {
        let [rec, nominal, after] = &self.pictures;
        let cmp = Comparison::new(&self.layout, rec, nominal, Blocks::Whole);
        let mut out = Vec::new();
        for (c, name) in rec.channels.iter().enumerate() {
            let (Ok(mn), Some(ma)) = (cmp.model_channel(c), after.channels.iter().position(|n| n == name)) else {
                continue;
            };
            let cal = |v: &[ChannelCalibration]| v.iter().find(|x| &x.channel == name).cloned();
            let (Some(g0), Some(g1)) = (cal(&self.nominal_gains), cal(&self.calibration.channels)) else {
                continue;
            };
            let (p, _) = rec.get(Blocks::Whole, c);
            let line = |k: usize, m: &OrderPicture, mc: usize, cc: &ChannelCalibration| {
                let t = cc.mount().map_or(1.0, |h| h.transmissibility(cmp.orders_hz[k]));
                power_db(cc.gain * cc.gain * t * t * m.get(Blocks::Whole, mc).0[k])
            };
            let bins = &cmp.bins[c];
            let order = |k: usize| self.layout.order_of(k);
            out.push(ChannelLines {
                channel: name.clone(),
                recording: bins.iter().map(|&k| (order(k), power_db(p[k]))).collect(),
                nominal: bins.iter().map(|&k| (order(k), line(k, nominal, mn, &g0))).collect(),
                updated: bins.iter().map(|&k| (order(k), line(k, after, ma, &g1))).collect(),
            });
        }
        out
    }
}

/// Fits the train model to a healthy recording (see the module doc).
pub fn update(
    rig: &Rig,
    rec: &Recording,
    fitted_on: &str,
    more_healthy: &[Recording],
    progress: super::Progress<'_>,
) -> Result<Updated, DiagnoseError> {
    let layout = TrainLayout::from_rig(rig)?;
    let (pic, track) = recording_picture(rig, &layout, rec)?;
    progress(&format!(
        "tracked {} input revolutions on {}'s first mesh line: {:.3} Hz ({} blocks of {} revolutions)",
        track.pulses_s.len() / track.pulses_per_rev,
        track.channel,
        track.input_hz,
        pic.blocks[0] * 2,
        layout.period_revs
    ));
    let fs = rec.sample_rate_hz;
    let nominal = model_picture(rig, &layout, track.input_hz, fs)?;
    let (gains, j_nominal) = fit_channels(&layout, &pic, &nominal, false, Blocks::Whole, fs)?;
    let grid: Vec<Adjustment> = STIFFNESS_SCALES
        .iter()
        .flat_map(|s| {
            SUPPORT_SCALES.iter().flat_map(move |k| {
                MESH_DAMPING.iter().map(move |z| Adjustment {
                    stiffness_scale: *s,
                    mesh_damping_ratio: Some(*z),
                    support_scale: *k,
                })
            })
        })
        .collect();
    progress(&format!(
        "nominal model: {:.2} dB RMS on the mesh lines (gains only); fitting {} models (mesh stiffness × support stiffness × mesh damping) and each channel's mount",
        j_nominal.sqrt(),
        grid.len()
    ));
    let fits: Vec<Result<GridFit, DiagnoseError>> = grid
        .par_iter()
        .map(|adj| {
            let m = model_picture(&adjusted_rig(rig, *adj), &layout, track.input_hz, fs)?;
            let (cal, j) = fit_channels(&layout, &pic, &m, true, Blocks::Whole, fs)?;
            Ok((*adj, cal, j, m))
        })
        .collect();
    let mut best: Option<GridFit> = None;
    for f in fits {
        let f = f?;
        if best.as_ref().is_none_or(|b| f.2 < b.2) {
            best = Some(f);
        }
    }
    let (adj, channels, j, best_picture) = best.expect("the grid is not empty");
    progress(&format!(
        "best: mesh stiffness ×{}, supports ×{}, mesh damping {:?}: {:.2} dB RMS",
        adj.stiffness_scale,
        adj.support_scale,
        adj.mesh_damping_ratio,
        j.sqrt()
    ));
    let mut levels = vec![baseline_levels(&layout, &pic, Blocks::Whole)];
    for other in more_healthy {
        levels.push(baseline_levels(
            &layout,
            &recording_picture(rig, &layout, other)?.0,
            Blocks::Whole,
        ));
    }
    let baseline = merged_baseline(&levels);
    Ok(Updated {
        calibration: TrainCalibration {
            fitted_on: fitted_on.to_string(),
            stiffness_scale: adj.stiffness_scale,
            mesh_damping_ratio: adj.mesh_damping_ratio.unwrap_or(0.0),
            support_scale: adj.support_scale,
            channels,
            baseline,
            fit_db: [j_nominal.sqrt(), j.sqrt()],
        },
        layout,
        track,
        nominal_gains: gains,
        pictures: [pic, nominal, best_picture],
    })
}

/// The fit of the nominal and the updated model on another recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckFit {
    /// The recording.
    pub recording: String,
    /// Its mean input speed, Hz.
    pub input_hz: f64,
    /// dB RMS on its mesh lines: nominal model with the gains fitted on the
    /// update's recording; updated model with the update's calibration.
    pub carried_db: [f64; 2],
    /// The same with every channel's gain re-fitted on this recording (the
    /// model's shape alone: a load change moves every line's level).
    pub shape_db: [f64; 2],
}

/// Judges an update on `rec` (a recording it was not fitted on).
pub fn check(rig: &Rig, updated: &Updated, rec: &Recording, name: &str) -> Result<CheckFit, DiagnoseError> {
    let layout = &updated.layout;
    let (pic, track) = recording_picture(rig, layout, rec)?;
    let fs = rec.sample_rate_hz;
    let c = &updated.calibration;
    let nominal = model_picture(rig, layout, track.input_hz, fs)?;
    let after = model_picture(&adjusted_rig(rig, c.adjustment()), layout, track.input_hz, fs)?;
    let refit = |m: &OrderPicture, cal: &[ChannelCalibration]| {
        Comparison::new(layout, &pic, m, Blocks::Whole)
            .error_with(cal, true)
            .sqrt()
    };
    Ok(CheckFit {
        recording: name.to_string(),
        input_hz: track.input_hz,
        carried_db: [
            error_with(layout, &pic, &nominal, &updated.nominal_gains, Blocks::Whole).sqrt(),
            error_with(layout, &pic, &after, &c.channels, Blocks::Whole).sqrt(),
        ],
        shape_db: [refit(&nominal, &updated.nominal_gains), refit(&after, &c.channels)],
    })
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
    let mut weighted = m.clone();
    for (c, name) in m.channels.iter().enumerate() {
        let mount = cal.channels.iter().find(|x| &x.channel == name).and_then(|x| x.mount());
        for (k, p) in weighted.whole[0][c].iter_mut().enumerate() {
            let t = mount.map_or(1.0, |h| h.transmissibility(layout.order_of(k) * m.input_hz));
            *p *= t * t;
        }
        weighted.whole[1][c].iter_mut().for_each(|n| *n = 0.0);
    }
    let mut out = Vec::new();
    for (c, name) in m.channels.iter().enumerate() {
        for (s, sh) in layout.shafts.iter().enumerate() {
            out.push((
                name.clone(),
                sh.link.clone(),
                shaft_level(layout, &weighted, c, s, Blocks::Whole).0,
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
