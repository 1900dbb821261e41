//! Model updating and diagnosis of a multi-shaft train from recordings without
//! a tacho, in the order domain of [`super::orders`] (issue 5 §3), with the
//! train model (`lumped::train`) as the nominal.
//!
//! **Updating** ([`update`]) fits, on one healthy recording:
//! - per channel, the sensor's gain (the recordings' unit is unknown) and,
//!   optionally, a mounting resonance between the bearing and the sensor
//!   ([`HousingSensor`]: f_h, ζ_h), whose transmissibility multiplies the
//!   model's line amplitudes (exact for line spectra of a linear mount);
//! - for the whole train, the scales of the analytic mesh stiffness and of
//!   the bearings' stiffness, the mesh damping ratio and the contact law
//!   (tip-corner or conjugate, `<mesh contact=…>`: whether the teeth have a
//!   tip relief is not known) — what the replica holds uncertain — on a grid,
//!   each point a simulation;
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
//! The diagnosis against that baseline is [`super::train_diagnose`].

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::orders::{picture, track_input, Blocks, LineKind, OrderPicture, TrainLayout};
use super::train_diagnose::{baseline_levels, merged_baseline};
use super::{nominal_input_hz, DiagnoseError};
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
    pub(crate) fn mount(&self) -> Option<HousingSensor> {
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
    /// The meshes' contact law: tip-corner contact (true, the default) or
    /// conjugate (written into the scene as `<mesh contact="conjugate">`).
    #[serde(default = "yes")]
    pub tip_corner_contact: bool,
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

fn yes() -> bool {
    true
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
    /// Every mesh's contact law: tip-corner contact or not (None: the scene's).
    pub tip_corner_contact: Option<bool>,
}

impl Default for Adjustment {
    fn default() -> Self {
        Adjustment {
            stiffness_scale: 1.0,
            mesh_damping_ratio: None,
            support_scale: 1.0,
            tip_corner_contact: None,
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
            tip_corner_contact: Some(self.tip_corner_contact),
        }
    }
}

/// The train's rig with `adj` applied.
pub fn adjusted_rig(rig: &Rig, adj: Adjustment) -> Rig {
    let Adjustment {
        stiffness_scale,
        mesh_damping_ratio,
        support_scale,
        tip_corner_contact,
    } = adj;
    let mut rig = rig.clone();
    for b in &mut rig.bearings {
        if let crate::scene::BearingStiffness::Linear(k) = &mut b.stiffness {
            *k *= support_scale;
        }
    }
    super::model::scale_mesh_stiffness(&mut rig, stiffness_scale);
    if let Some(z) = mesh_damping_ratio {
        for m in &mut rig.meshes {
            m.spec.damping_ratio = z;
        }
    }
    if let Some(on) = tip_corner_contact {
        for m in &mut rig.meshes {
            m.tip_corner_contact = on;
        }
    }
    rig
}

/// The recording's order picture and its track.
pub fn recording_picture(
    rig: &Rig,
    layout: &TrainLayout,
    rec: &Recording,
) -> Result<(OrderPicture, super::orders::InputTrack), DiagnoseError> {
    let channels = super::scene_channels(rig, rec)?;
    let track = track_input(layout, &channels, rec.sample_rate_hz, nominal_input_hz(rig, rec))?;
    let max_order = max_order(rec.sample_rate_hz, track.input_hz);
    let pic = picture(layout, &track, &channels, rec.sample_rate_hz, max_order)?;
    Ok((pic, track))
}

fn max_order(sample_rate_hz: f64, input_hz: f64) -> f64 {
    MAX_ORDER.min(0.4 * sample_rate_hz / input_hz).floor()
}

/// The train model's channels over `samples` samples at a constant `input_hz`.
pub(crate) fn run_train(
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

pub(crate) fn power_db(x: f64) -> f64 {
    10.0 * x.max(1e-300).log10()
}

/// Lowest ratio of a compared mesh line's power to its noise σ² (10 dB): the
/// dB error of a line at the noise is itself noise (10 log₁₀ of an
/// exponential variable scatters by 5.6 dB), which would swamp the lines
/// that carry the fit.
pub const MIN_LINE_SNR: f64 = 10.0;

/// The mesh harmonics' bins of `rec` channel `c` on `blocks`
/// that stand [`MIN_LINE_SNR`] above their noise.
fn mesh_bins(rec: &OrderPicture, c: usize, nbins: usize, blocks: Blocks) -> Vec<usize> {
    let (p, n) = rec.get(blocks, c);
    (0..nbins.min(rec.kinds.len()))
        .filter(|&k| rec.kinds[k] == LineKind::Mesh && p[k] >= MIN_LINE_SNR * n[k])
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
                .map(|c| mesh_bins(rec, c, nbins, blocks))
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

    /// Channel `c`'s compared lines: the recording's power in dB, the mount's
    /// transmissibility there, the model's power and the recording's noise.
    fn lines(&self, c: usize, mc: usize, mount: Option<HousingSensor>) -> Vec<[f64; 4]> {
        let (p, n) = self.rec.get(self.blocks, c);
        let (m, _) = self.model.get(Blocks::Whole, mc);
        self.bins[c]
            .iter()
            .map(|&k| {
                let t = mount.map_or(1.0, |h| h.transmissibility(self.orders_hz[k]));
                [power_db(p[k]), t, m[k], n[k]]
            })
            .collect()
    }

    /// Mean squared dB error of `lines` with gain `gain`.
    fn error_of(lines: &[[f64; 4]], gain: f64) -> f64 {
        let sum: f64 = lines
            .iter()
            .map(|[p_db, t, m, n]| {
                let e = p_db - power_db(gain * gain * t * t * m + n);
                e * e
            })
            .sum();
        sum / lines.len().max(1) as f64
    }

    /// Mean squared dB error of channel `c` with gain `gain` and mount `mount`.
    fn error(&self, c: usize, mc: usize, gain: f64, mount: Option<HousingSensor>) -> f64 {
        Self::error_of(&self.lines(c, mc, mount), gain)
    }

    /// The gain minimising [`Self::error`] (golden section on ln g over 1e-8..1e8), with that error.
    fn best_gain(&self, c: usize, mc: usize, mount: Option<HousingSensor>) -> (f64, f64) {
        let lines = self.lines(c, mc, mount);
        let (lg, j) = golden_min(
            |lg| Self::error_of(&lines, lg.exp()),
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
                MESH_DAMPING.iter().flat_map(move |z| {
                    [true, false].map(|c| Adjustment {
                        stiffness_scale: *s,
                        mesh_damping_ratio: Some(*z),
                        support_scale: *k,
                        tip_corner_contact: Some(c),
                    })
                })
            })
        })
        .collect();
    progress(&format!(
        "nominal model: {:.2} dB RMS on the mesh lines (gains only); fitting {} models (mesh stiffness × support stiffness × mesh damping × contact law) and each channel's mount",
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
        "best: mesh stiffness ×{}, supports ×{}, mesh damping {:?}, {} contact: {:.2} dB RMS",
        adj.stiffness_scale,
        adj.support_scale,
        adj.mesh_damping_ratio,
        if adj.tip_corner_contact == Some(false) {
            "conjugate"
        } else {
            "tip-corner"
        },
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
            tip_corner_contact: adj.tip_corner_contact.unwrap_or(true),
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
