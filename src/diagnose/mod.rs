//! `geartwin diagnose`: find, model and fit the physics a rig's nominal model
//! leaves out, from a recording of the rig (issue 5 §2; DESIGN.md's picture:
//! align ► compare ► locate ► hypothesise ► fit ► select ► report).
//!
//! 1. **align** ([`sync`]): the tacho's pulses give the speed profile (a
//!    quintic angle fitted to them: [`sync::fit_speed_profile`]); the nominal
//!    model runs at the recording's torque and on that speed profile, from the
//!    same angle at t = 0, so its samples fall at the recording's times;
//! 2. **compare**: both are order-tracked on the recording's clock and averaged
//!    per shaft (TSA); the spread of the single revolutions gives the noise
//!    floor of every order line;
//! 3. **locate** ([`locate`]): families of order lines (mesh, shaft orders,
//!    sidebands) per channel and shaft that exceed noise and model tolerance;
//! 4. **calibrate** ([`calibrate`]): the mesh stiffness scale and mesh damping
//!    ratio within stated bounds, kept only if the held-out half improves;
//! 5. **hypothesise**: the catalogue effects ([`effects`]) whose signatures
//!    match the located families (while nothing is located, every fittable
//!    one);
//! 6. **fit** ([`fit`]; a tooth breakage in [`breakage`]): each candidate's
//!    parameters on half A of the revolutions, candidates in parallel (rayon);
//! 7. **select**: the candidate that lowers the objective most on the held-out
//!    half B is kept if that gain exceeds its class's bar ([`keep_gain`]:
//!    [`KEEP_GAIN_MESH_ONLY`], [`KEEP_GAIN_RUNOUT`], [`KEEP_GAIN_LOCALISED`]); then
//!    again for a second and third effect over the updated model;
//! 8. **report** ([`report`]).

pub mod breakage;
pub mod calibrate;
pub mod concealed;
pub mod effects;
pub mod fit;
pub mod locate;
pub mod model;
pub mod objective;
pub mod orders;
pub mod profile;
pub mod report;
pub mod sync;
pub mod train_diagnose;
pub mod train_fit;

use rayon::prelude::*;
use thiserror::Error;

pub use effects::{Effect, Shaft, CATALOGUE};
use fit::{CandidateKind, Evaluated, Evaluator};
use locate::{Family, Mismatch};
pub use model::{ModelChoice, ModelSpec, SimSignals};
use sync::{fit_speed_profile, ShaftClock, SyncSpectra};

use crate::lumped::SpeedSchedule;
use crate::record::Recording;
use crate::scene::Rig;

/// Errors of a diagnosis.
#[derive(Debug, Error)]
pub enum DiagnoseError {
    /// The recording cannot be diagnosed (what is missing or wrong).
    #[error("recording: {0}")]
    Input(String),
    /// The model cannot be built or run.
    #[error("model: {0}")]
    Model(String),
    /// A signal-processing step failed.
    #[error(transparent)]
    Signal(#[from] crate::signal::SignalError),
}

/// Held-out gain of J (half B) that an effect acting on the mesh harmonics
/// alone (support stiffness, housing, profile deviation, friction) must bring
/// to be kept: 70; [`KEEP_GAIN`] for every other effect.
///
/// Noise alone cannot reach either: a p-parameter fit to noise on half A
/// changes J on half B by −p ± √(2p) on average. What reaches further is the
/// systematic difference between the diagnosing model and the rig (here
/// lumped6 against lumped18), the same on both halves; it sits on the mesh
/// harmonics (where the two models differ by up to 8 %), so the effects that
/// act there can absorb part of it. Measured with `--all-candidates` (every
/// fittable effect fitted, located or not) on the two 4 s controls
/// (`concealed::cases`): the largest held-out gain of a mesh-only effect was 33
/// (profile deviation of the pinion), of any other 10 (pinion eccentricity);
/// each threshold is twice its class's largest control gain, rounded up.
/// Those gains were measured with point-sampled model accelerations; with
/// interval means ([`crate::lumped::AccelerationSampling::IntervalMean`]) the
/// largest control gains are 1.3 and 1.4 (support stiffness of the pinion on
/// both), so the thresholds now stand far above the null; they are kept until
/// more controls are measured.
pub const KEEP_GAIN_MESH_ONLY: f64 = 70.0;
/// Held-out gain the mesh stiffness and damping calibration must bring to be
/// taken, and a train's candidate to be kept ([`train_diagnose`]): 25 (see
/// [`KEEP_GAIN_MESH_ONLY`]); the ranking scale of every effect off the mesh
/// harmonics ([`rank_scale`]).
pub const KEEP_GAIN: f64 = 25.0;

/// Held-out gain a run-out or an unbalance (the shaft-order effects) must
/// bring to be kept: 14, twice the largest such gain over the measured
/// controls, rounded up (the rule of [`KEEP_GAIN_MESH_ONLY`]).
///
/// Measured with `--all-candidates` or `examples/null_gains`: over 16 lumped18
/// controls (sessions 7 and 8, `null_gains -- 8 4 0` and `-- 8 4 6`, and again
/// in session 9) the largest was 6.79 (gear eccentricity, control 6), the
/// unbalance's 2.47; over three controls from a model that is not geartwin's
/// (`tools/foreign_rig_a.py`: 40 and 10 N·m, and a sinusoidally wandering
/// drive) every run-out and unbalance gain was negative (largest of any
/// candidate 1.86). It was 25 (twice the 10 of point-sampled accelerations)
/// until session 10; at 25 a foreign 6 µm gear run-out, held-out gain 18.8,
/// was not kept.
pub const KEEP_GAIN_RUNOUT: f64 = 14.0;

/// Held-out gain a localised tooth fault (crack, pit, breakage of one tooth)
/// must bring to be kept: 5.
///
/// Its signature is the once-a-turn modulation of one tooth, in sidebands no
/// healthy model holds, however faithful: the diagnosing model's own error,
/// which sits on the mesh harmonics and the shafts' low orders, is not what
/// such a candidate can absorb; noise is. Over 16 controls
/// (`examples/null_gains`, every candidate fitted: 8, then 8 more from index
/// 6) the largest held-out gains of these candidates were 1.74 (tooth crack;
/// 0.32 in the second eight), 1.07 (pitting; 0.71) and negative (breakage,
/// whose smallest window is no small change): 5 is about three times the
/// largest, and a p-parameter fit to noise moves J on the held-out
/// half by −p ± √(2p) (p ≤ 2 here, with the tooth chosen on half A), so 5
/// stands more than 3 σ above it. The bar for run-out and unbalance stays at
/// [`KEEP_GAIN`]: they act on the shafts' first orders, where mounting and
/// the model's support differ from rig to rig.
pub const KEEP_GAIN_LOCALISED: f64 = 5.0;

/// The held-out gain `kind` must bring; a finding's confidence is
/// g / (g + that gain), one half at the threshold, so the controls' largest
/// candidate gains map to at most 0.26 (1.74 against 5).
pub fn keep_gain(kind: CandidateKind) -> f64 {
    if kind.mesh_only() {
        KEEP_GAIN_MESH_ONLY
    } else if kind.localised() {
        KEEP_GAIN_LOCALISED
    } else {
        KEEP_GAIN_RUNOUT
    }
}

/// The scale a candidate's held-out gain is ranked on within a round: the
/// mesh-only effects' gains discounted by [`KEEP_GAIN_MESH_ONLY`] /
/// [`KEEP_GAIN`] for the model error they can absorb, every other effect's
/// taken as it is (a localised fault's lower bar decides whether it is kept,
/// not whether it outranks a run-out that explains more).
fn rank_scale(kind: CandidateKind) -> f64 {
    if kind.mesh_only() {
        KEEP_GAIN_MESH_ONLY
    } else {
        KEEP_GAIN
    }
}
/// RMS distance (samples) of the tacho pulses from the fitted smooth speed
/// profile below which the profile's pulse times are the clock: 1 sample, three
/// times the 0.29-sample RMS of sample quantisation, and well below the speed
/// wander a real drive shows within a second (tens of samples).
pub const SMOOTH_CLOCK_SAMPLES: f64 = 1.0;
/// Most effects kept.
pub const MAX_EFFECTS: usize = 3;

/// Options of [`diagnose`].
#[derive(Debug, Clone)]
pub struct DiagnoseOptions {
    /// The model that diagnoses (default lumped6).
    pub model: ModelChoice,
    /// The mesh (default: the rig's first).
    pub mesh: Option<String>,
    /// Calibrate stiffness scale and damping first (default true).
    pub calibrate: bool,
    /// Upper end of the compared band, Hz (default [`sync::DEFAULT_BAND_HZ`]).
    pub band_hz: f64,
    /// Fit every fittable catalogue effect in the first round, located or not
    /// (default false): the null distribution of held-out gains on a control,
    /// which [`KEEP_GAIN`] must stand above.
    pub all_candidates: bool,
}

impl Default for DiagnoseOptions {
    fn default() -> Self {
        DiagnoseOptions {
            model: ModelChoice::Lumped6,
            mesh: None,
            calibrate: true,
            band_hz: sync::DEFAULT_BAND_HZ,
            all_candidates: false,
        }
    }
}

/// One kept effect.
#[derive(Debug, Clone)]
pub struct Finding {
    /// The effect with its fitted parameters.
    pub effect: Effect,
    /// Confidence 0..1 from the held-out gain g: g / (g + [`keep_gain`] of its kind).
    pub confidence: f64,
    /// The located mismatches that led to it, in words.
    pub evidence: String,
    /// Other effects that explain the recording about as well (`tied_rivals`):
    /// the recording does not tell them from this one.
    pub alternatives: Vec<Alternative>,
    /// The fit metric ([`objective::fit_metric`]) of the model before adding it.
    pub fit_before: f64,
    /// The fit metric after.
    pub fit_after: f64,
    /// Held-out gain of J.
    pub held_out_gain: f64,
    /// The scene element that puts it into the rig's scene
    /// ([`Effect::scene_element`]), where the format has one.
    pub scene_element: Option<String>,
}

/// An effect fitted beside a finding whose held-out gain came within the keep
/// threshold of the finding's.
#[derive(Debug, Clone)]
pub struct Alternative {
    /// The effect with its fitted parameters.
    pub effect: Effect,
    /// Its held-out gain of J.
    pub held_out_gain: f64,
    /// Its scene element ([`Effect::scene_element`]), where the format has one.
    pub scene_element: Option<String>,
}

/// One fitted candidate, kept or not: the record that shows how far noise and
/// model error move the gains of candidates that are not in the recording.
#[derive(Debug, Clone)]
pub struct CandidateScore {
    /// Round (1-based).
    pub round: usize,
    /// Catalogue name.
    pub kind: &'static str,
    /// The fitted effect (None when the fit gave nothing to switch on).
    pub effect: Option<Effect>,
    /// Fall of J on the fit half A.
    pub fit_gain: f64,
    /// Fall of J on the held-out half B.
    pub held_out_gain: f64,
}

/// One calibrated parameter.
#[derive(Debug, Clone)]
pub struct Calibrated {
    /// Parameter name.
    pub parameter: String,
    /// Nominal value.
    pub nominal: f64,
    /// Fitted value.
    pub fitted: f64,
    /// Bounds searched.
    pub bounds: [f64; 2],
    /// The `<geartwin>` elements that put the calibrated value into the rig's
    /// scene, where the format has them (a tip relief's two `<fault>`s).
    pub scene_element: Option<String>,
}

/// The result of a diagnosis.
#[derive(Debug, Clone)]
pub struct Diagnosis {
    /// Mismatches of the (calibrated) nominal model, strongest first.
    pub mismatches: Vec<Mismatch>,
    /// Kept effects, most important first.
    pub findings: Vec<Finding>,
    /// Calibration of the nominal model.
    pub calibration: Vec<Calibrated>,
    /// Every candidate fitted, in every round, with its gains.
    pub candidates: Vec<CandidateScore>,
    /// Fit metric ([`objective::fit_metric`]) of the calibrated nominal and of the final model.
    pub fit: [f64; 2],
    /// Fit metric of the nominal model before calibration.
    pub fit_uncalibrated: f64,
    /// The recording's synchronous picture.
    pub recording: SyncSpectra,
    /// The calibrated nominal model's and the final model's.
    pub models: [SyncSpectra; 2],
    /// The calibrated nominal and the final model's signals at the recording's times.
    pub signals: [SimSignals; 2],
    /// Channel names compared.
    pub channels: Vec<String>,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
}

impl Diagnosis {
    /// Whether a finding stands at confidence ≥ 0.5.
    pub fn missing_physics(&self) -> bool {
        self.findings.iter().any(|f| f.confidence >= 0.5)
    }
}

/// The pinion's pulse times: from the tacho, or from the first mesh line.
fn pinion_pulses(rec: &Recording, teeth: u32, nominal_hz: f64) -> Result<Vec<f64>, DiagnoseError> {
    if let Some(t) = rec.tacho(Some("pinion")).or_else(|| rec.tacho(None)) {
        let ppr = t.meta.pulses_per_rev.unwrap_or(1).max(1) as usize;
        let all = rec.tacho_pulse_times_s(t);
        return Ok(all.into_iter().step_by(ppr).collect());
    }
    let x = rec
        .signal_channels()
        .next()
        .ok_or_else(|| DiagnoseError::Input("the recording has no signal channel".into()))?;
    let line = crate::signal::order::MeshLine {
        teeth: teeth as usize,
        harmonic: 1,
        nominal_shaft_hz: nominal_hz,
        half_band_hz: 0.5 * nominal_hz,
    };
    let profile = crate::signal::order::speed_from_mesh_line(&x.samples, rec.sample_rate_hz, &line)?;
    Ok(profile.pulse_times_s(1))
}

/// Progress callback: a message per step.
pub type Progress<'a> = &'a (dyn Fn(&str) + Sync);

/// A recording aligned with the nominal model: the model on the recording's
/// operating point and speed profile, the shaft clocks (whole recording and
/// fit half) and the recording's synchronous picture.
#[derive(Debug, Clone)]
pub struct Aligned {
    /// The nominal model at the recording's torque and speed profile.
    pub nominal: ModelSpec,
    /// The recording's shaft clock.
    pub clock: ShaftClock,
    /// The clock of the fit half (A).
    pub fit_clock: ShaftClock,
    /// Samples the fit half's runs span.
    pub fit_samples: usize,
    /// The recording's synchronous picture (the channels the scene's probes give).
    pub rec_sync: SyncSpectra,
    /// The compared channels (name, samples).
    pub channels: Vec<(String, Vec<f64>)>,
    /// Samples of the recording.
    pub samples: usize,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
}

impl Aligned {
    /// An evaluator of models over `base` against this recording.
    pub fn evaluator(&self, base: ModelSpec) -> Evaluator<'_> {
        Evaluator {
            base,
            rec: &self.rec_sync,
            clock: &self.clock,
            fit_clock: &self.fit_clock,
            fit_samples: self.fit_samples,
            samples: self.samples,
            sample_rate_hz: self.sample_rate_hz,
        }
    }
}

/// The input (pinion) shaft's nominal rate, Hz: the recording's operating
/// point, else the scene's drive.
pub fn nominal_input_hz(rig: &Rig, rec: &Recording) -> f64 {
    rec.operating_point
        .pinion_shaft_hz()
        .unwrap_or(rig.drive().speed_rad_per_s / std::f64::consts::TAU)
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

/// Metres per second squared in one `unit` of acceleration as a sidecar
/// writes it (none: the m/s² of `../shared/rigs/rig_a.md`); None for a unit
/// that is not an acceleration geartwin knows (`scene::units`' table).
pub fn acceleration_unit_si(unit: Option<&str>) -> Option<f64> {
    crate::scene::units::unit_factor(unit.unwrap_or("m/s^2"), crate::scene::units::Dimension::Acceleration).ok()
}

/// The compared channels in m/s², the model's unit: each acceleration
/// channel converted from its sidecar unit; an error naming the channel for a
/// unit that cannot be converted (the pair models compare absolute levels;
/// a gear train's recordings of unknown unit go through `update`'s fitted
/// per-channel gains instead).
fn in_si(channels: Vec<(String, Vec<f64>)>, rec: &Recording) -> Result<Vec<(String, Vec<f64>)>, DiagnoseError> {
    channels
        .into_iter()
        .map(|(name, samples)| {
            let meta = rec.channel(&name).map(|c| &c.meta);
            let quantity = meta.and_then(|m| m.quantity.as_deref()).unwrap_or("acceleration");
            let unit = meta.and_then(|m| m.unit.as_deref());
            if quantity != "acceleration" {
                return Err(DiagnoseError::Input(format!(
                    "channel `{name}` measures {quantity}: the model's probes give acceleration (m/s^2)"
                )));
            }
            let factor = acceleration_unit_si(unit).ok_or_else(|| {
                DiagnoseError::Input(format!(
                    "channel `{name}` has unit `{}`: expected an acceleration in m/s^2, mm/s^2, g or mg",
                    unit.unwrap_or("")
                ))
            })?;
            let samples = if factor == 1.0 {
                samples
            } else {
                samples.into_iter().map(|v| v * factor).collect()
            };
            Ok((name, samples))
        })
        .collect()
}

/// Step 1 (align): the tacho's speed profile, the nominal model on it at the
/// recording's torque, and the recording's synchronous picture.
pub fn align(rig: &Rig, rec: &Recording, opts: &DiagnoseOptions) -> Result<Aligned, DiagnoseError> {
    let mesh = match &opts.mesh {
        Some(m) => m.clone(),
        None => rig
            .meshes()
            .first()
            .map(|m| m.spec.name.clone())
            .ok_or_else(|| DiagnoseError::Model(format!("{}: the scene has no mesh", rig.source().display())))?,
    };
    let mut nominal = ModelSpec::nominal(rig, &mesh, opts.model)?;
    let teeth = [nominal.teeth(Shaft::Pinion)?, nominal.teeth(Shaft::Gear)?];
    let fs = rec.sample_rate_hz;
    let n = rec.len();
    let pulses = pinion_pulses(rec, teeth[0], nominal_input_hz(rig, rec))?;
    let (omega, phi0, drift) = fit_speed_profile(&pulses)?;
    let smooth = sync::profile_pulse_times(&pulses, omega, phi0, drift);
    let rms = (pulses.iter().zip(&smooth).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / pulses.len() as f64).sqrt();
    // Quantised to the sample, pulses scatter by 1/√12 of a sample about the
    // true crossings; a profile within one sample of them is the cleaner clock.
    // The profile's first pulse can fall a hair before the first sample when
    // the recording starts on a pulse: it is only the clock inside the record.
    let inside = smooth.iter().all(|t| *t >= 0.0 && *t <= (n.max(1) - 1) as f64 / fs);
    let clock_pulses = if rms * fs <= SMOOTH_CLOCK_SAMPLES && inside {
        smooth
    } else {
        pulses
    };
    let clock = ShaftClock::new(clock_pulses, teeth, fs, n)?.with_band(opts.band_hz);
    let (fit_clock, fit_samples) = clock.fit_half(n)?;
    nominal.rig.drive.speed_rad_per_s = omega;
    nominal.rig.drive.speed_drift_rad_per_s2 = 0.0;
    if let Some(t) = rec.operating_point.pinion_torque_nm {
        let ratio = teeth[1] as f64 / teeth[0] as f64;
        nominal.rig.drive.torque_n_m = t;
        nominal.rig.drive.load_torque_n_m = t * ratio;
    }
    // The pulses fix the pinion's angle only modulo a revolution: the fit
    // counts from the first pulse in the record, which is revolution 1 when
    // the record starts just after a pulse. The gear's angle follows the
    // pinion's whole angle (θ_g = θ_p / i): one revolution off turns every
    // gear-side phase by 2π z_p/z_g (98.6° on rig A) and moves gear teeth by
    // z_p. The model's angle is the one within half a revolution of zero at
    // the first sample: gear tooth 0 meets pinion tooth 0 in the pinion
    // revolution that holds t = 0, the convention the simulations use.
    let phi0_model = phi0 - std::f64::consts::TAU * (phi0 / std::f64::consts::TAU).round();
    nominal.schedule = SpeedSchedule {
        angle_at_zero_rad: phi0_model,
        drift,
    };
    let channels = in_si(scene_channels(rig, rec)?, rec)?;
    let rec_sync = clock.analyse(&channels)?;
    Ok(Aligned {
        nominal,
        clock,
        fit_clock,
        fit_samples,
        rec_sync,
        channels,
        samples: n,
        sample_rate_hz: fs,
    })
}

/// Diagnoses `rec` against the nominal model of `rig`.
pub fn diagnose(
    rig: &Rig,
    rec: &Recording,
    opts: &DiagnoseOptions,
    progress: Progress,
) -> Result<Diagnosis, DiagnoseError> {
    progress("aligning: tacho, speed profile");
    profile::reset();
    let mut clock = std::time::Instant::now();
    let mut lap = |name: &str| {
        profile::step(name, clock.elapsed().as_secs_f64());
        clock = std::time::Instant::now();
    };
    let al = align(rig, rec, opts)?;
    lap("align");
    let (n, fs) = (al.samples, al.sample_rate_hz);
    let nominal = al.nominal.clone();
    let rec_sync = &al.rec_sync;
    progress("simulating the nominal model");
    let ev0 = al.evaluator(nominal.clone());
    let uncalibrated = ev0.run_spec(&nominal, Vec::new())?;
    lap("nominal");
    let searched = if opts.calibrate {
        progress("calibrating the acquisition delay");
        let extended = calibrate::calibrate_delay(&ev0, &uncalibrated)?;
        progress("calibrating the contact law (tip-corner or conjugate)");
        let choice = calibrate::calibrate_contact(&ev0, extended)?;
        lap("delay");

        let undecided = choice.undecided(rec_sync);
        // A tip relief is fitted under the tip-corner law whichever law the
        // search starts from: once, here, for the rounds' first judgement.
        let (chosen_spec, chosen_run) = (&choice.chosen.0 .0, &choice.chosen.0 .2);
        let ev_chosen = Evaluator {
            base: chosen_spec.clone(),
            ..ev0
        };
        let first_relief = if calibrate::relief_wanted(&ev_chosen, chosen_run) {
            Some(calibrate::fit_tip_relief(&ev_chosen, chosen_run, progress)?)
        } else {
            None
        };
        lap("relief");
        let first_relief = first_relief.as_ref();
        let run_search =
            |from: SearchStart, records, progress| search(&ev0, rec, from, records, first_relief, opts, progress);
        let calibrate::ContactChoice {
            chosen: ((spec, _, run, fit_run), records),
            rejected: ((o_spec, _, o_run, o_fit_run), o_records),
        } = choice;
        let start = |spec, run, fit_run| SearchStart {
            spec,
            run,
            fit_run: Some(fit_run),
        };
        if undecided {
            // An effect may overturn the law: both are searched, and the other
            // replaces the chosen only on the terms of the law's own
            // calibration (J_A lower, J_B lower by the mesh-only bar).
            let law = if o_spec.corner_contact() {
                "tip-corner"
            } else {
                "conjugate"
            };
            let other_progress = |m: &str| progress(&format!("[{law} contact] {m}"));
            let (first, second) = rayon::join(
                || run_search(start(spec, run, fit_run), records, progress),
                || run_search(start(o_spec, o_run, o_fit_run), o_records, &other_progress),
            );
            let (first, second) = (first?, second?);
            let (j_first, j_second) = (first.base.j, second.base.j);
            let mut taken = if j_second[1] < j_first[1] && j_first[2] - j_second[2] > KEEP_GAIN_MESH_ONLY {
                second
            } else {
                first
            };
            taken.tried.push(CandidateScore {
                round: 0,
                effect: None,
                kind: "calibration: tip_corner_contact, searched with the effects under both laws",
                fit_gain: (j_first[1] - j_second[1]).abs(),
                held_out_gain: (j_first[2] - j_second[2]).abs(),
            });
            taken
        } else {
            run_search(start(spec, run, fit_run), records, progress)?
        }
    } else {
        lap("delay");
        let start = SearchStart {
            spec: nominal.clone(),
            run: uncalibrated.clone(),
            fit_run: None,
        };
        search(&ev0, rec, start, Vec::new(), None, opts, progress)?
    };
    let Search {
        spec: final_spec,
        base,
        before_spec,
        before_run,
        mut findings,
        tried,
        calibration,
        mismatches,
    } = searched;
    // A rival that was kept itself, in a later round, is a finding of its own.
    let found: Vec<(&'static str, Option<Shaft>)> =
        findings.iter().map(|f| (f.effect.name(), f.effect.shaft())).collect();
    for f in &mut findings {
        f.alternatives
            .retain(|a| !found.contains(&(a.effect.name(), a.effect.shaft())));
    }
    findings.sort_by(|a, b| b.held_out_gain.total_cmp(&a.held_out_gain));
    progress("simulating the calibrated nominal and the updated model");
    // Both were run over the whole recording already (their Evaluated keep the signals).
    let signals = |run: &Evaluated, spec: &ModelSpec| -> Result<SimSignals, DiagnoseError> {
        match &run.signals {
            Some(s) => Ok((**s).clone()),
            None => spec.simulate(n, fs),
        }
    };
    let (before_sim, final_sim) = rayon::join(|| signals(&before_run, &before_spec), || signals(&base, &final_spec));
    let (before_sim, final_sim) = (before_sim?, final_sim?);
    lap("final runs");
    let fit = [
        objective::fit_metric(rec_sync, &before_run.sync),
        objective::fit_metric(rec_sync, &base.sync),
    ];
    Ok(Diagnosis {
        mismatches,
        findings,
        calibration,
        candidates: tried,
        fit,
        fit_uncalibrated: objective::fit_metric(rec_sync, &uncalibrated.sync),
        recording: rec_sync.clone(),
        models: [before_run.sync, base.sync],
        signals: [before_sim, final_sim],
        channels: al.channels.iter().map(|c| c.0.clone()).collect(),
        sample_rate_hz: fs,
    })
}

/// Where an effect search starts: the calibrated nominal, its run over the
/// whole recording and (where it was run already) over the fit half.
struct SearchStart {
    spec: ModelSpec,
    run: Evaluated,
    fit_run: Option<Evaluated>,
}

/// What an effect search leaves.
struct Search {
    /// The final model (calibrated nominal and the kept effects) and its run.
    spec: ModelSpec,
    base: Evaluated,
    /// The calibrated nominal (with stiffness and damping where taken) and its run.
    before_spec: ModelSpec,
    before_run: Evaluated,
    findings: Vec<Finding>,
    tried: Vec<CandidateScore>,
    calibration: Vec<Calibrated>,
    mismatches: Vec<Mismatch>,
}

/// Steps 3–6 of the diagnosis from a calibrated nominal: locate, hypothesise,
/// fit and select, round by round, while the held-out half improves.
fn search(
    ev0: &Evaluator,
    rec: &Recording,
    start: SearchStart,
    mut calibration: Vec<Calibrated>,
    first_relief: Option<&calibrate::Relief>,
    opts: &DiagnoseOptions,
    progress: Progress,
) -> Result<Search, DiagnoseError> {
    let mut clock = std::time::Instant::now();
    let rec_sync = ev0.rec;
    let SearchStart {
        spec: base_spec,
        run: calibrated,
        fit_run: mut base_fit,
    } = start;
    let mut ev = Evaluator {
        base: base_spec.clone(),
        ..*ev0
    };
    let mut base = calibrated.clone();
    let mut before_spec = base_spec;
    let mut before_run = calibrated;
    let mismatches = locate::locate(rec_sync, &base.sync);
    let mut findings: Vec<Finding> = Vec::new();
    let mut kept: Vec<Effect> = Vec::new();
    let mut tried: Vec<CandidateScore> = Vec::new();
    let mut stiffness_open = opts.calibrate;
    // A tip relief is judged in the first round only, against the model it
    // was fitted on before the rounds (no effect kept, no stiffness or
    // damping taken): a later search would cost a diagnosis that kept a
    // mesh-reshaping effect another 15–20 s (rig A, 4 s).
    let mut relief_open = opts.calibrate;
    // Whether every round so far located nothing; and then the candidates
    // that lowered J on the held-out half in the first round, the only ones
    // a later such round refits (the effects add nearly independently: the
    // two-effect case's crack gains 16.5 before and 16.6 after the run-out
    // is kept; a candidate of no gain in the first round has none to show).
    let mut blind = true;
    let mut promising: Option<Vec<CandidateKind>> = None;
    // Two rounds more than effects: the ones where stiffness and damping, and
    // a tip relief, are taken.
    for round in 0..MAX_EFFECTS + 2 {
        if findings.len() == MAX_EFFECTS {
            break;
        }
        let located = locate::locate(rec_sync, &base.sync);
        blind &= located.is_empty();
        // Nothing located (in this round and every one before): the effects,
        // if any, are below every family's bar (concealed), so every fittable
        // candidate not yet kept is fitted and the held-out gain alone
        // decides, in this round as in the first. The controls' largest
        // held-out gain over every candidate is 1.74 (8 controls,
        // `examples/null_gains`), far below the keep bars.
        let candidates = if (opts.all_candidates && round == 0) || blind {
            every_candidate()
                .into_iter()
                .filter(|(k, _)| !is_kept(*k, &kept) && promising.as_ref().is_none_or(|p| p.contains(k)))
                .collect()
        } else {
            hypothesise(&located, &kept, rec)
        };
        if candidates.is_empty() {
            break;
        }
        progress(&format!(
            "round {}: fitting {} candidates ({}){}",
            round + 1,
            candidates.len(),
            candidates.iter().map(|c| c.0.name()).collect::<Vec<_>>().join(", "),
            if stiffness_open {
                " and the mesh stiffness and damping"
            } else {
                ""
            }
        ));
        let reference = match base_fit.take() {
            Some(b) => b,
            None => ev.run(Vec::new())?,
        };
        type Fitted = Result<(Evaluated, Evaluated), DiagnoseError>;
        let (fitted, recalibrated) = rayon::join(
            || -> Vec<(CandidateKind, String, Fitted)> {
                candidates
                    .into_par_iter()
                    .map(|(kind, evidence)| {
                        // Fitted on half A; then one run over the whole recording to judge it on half B.
                        let r = fit::fit_candidate(&ev, &base, &reference, kind)
                            .and_then(|e| Ok((ev.run_full(e.effects.clone(), e.delay_s)?, e)));
                        (kind, evidence, r)
                    })
                    .collect()
            },
            || {
                rayon::join(
                    || stiffness_open.then(|| calibrate::stiffness_and_damping(&ev, &base)),
                    || relief_open.then(|| calibrate::tip_relief(&ev, &base, first_relief, progress)),
                )
            },
        );
        let (recalibrated, relieved) = recalibrated;
        profile::step("rounds", clock.elapsed().as_secs_f64());
        clock = std::time::Instant::now();
        let mut best: Option<(f64, String, Evaluated, CandidateKind, Evaluated)> = None;
        // Every candidate of the round that lowered J_A: (held-out gain, effect, kind).
        let mut rivals: Vec<(f64, Effect, CandidateKind)> = Vec::new();
        let first_blind = blind && promising.is_none();
        let mut gained: Vec<CandidateKind> = Vec::new();
        for (kind, evidence, r) in fitted {
            let (e, on_fit_half) = r?;
            let gain = base.j[2] - e.j[2];
            if gain > 0.0 {
                gained.push(kind);
            }
            if let (true, Some(eff)) = (e.j[1] < base.j[1], e.effects.last()) {
                rivals.push((gain, eff.clone(), kind));
            }
            tried.push(CandidateScore {
                round: round + 1,
                effect: e.effects.last().cloned(),
                kind: kind.name(),
                fit_gain: base.j[1] - e.j[1],
                held_out_gain: gain,
            });
            // Of the candidates that pass their bar, the one of largest
            // ranked gain ([`rank_scale`]); else the best of the rest, for
            // the report.
            let score = |g: f64, k: CandidateKind| ((g > keep_gain(k)) as u8, g / rank_scale(k));
            if e.j[1] < base.j[1] && best.as_ref().is_none_or(|b| score(gain, kind) > score(b.0, b.3)) {
                best = Some((gain, evidence, e, kind, on_fit_half));
            }
        }
        if first_blind {
            promising = Some(gained);
        }
        if let Some(relief) = relieved.transpose()?.flatten() {
            let gain = base.j[2] - relief.run.j[2];
            tried.push(CandidateScore {
                round: round + 1,
                effect: None,
                kind: "calibration: tip_relief_m, tip_relief_length_m",
                fit_gain: base.j[1] - relief.run.j[1],
                held_out_gain: gain,
            });
            if best.as_ref().is_none_or(|b| gain >= b.0) {
                // A relief explains the mesh harmonics better than any
                // effect: the teeth were not as the scene has them. Taken
                // once, with its delay and the tip-corner law it is fitted
                // under, before the effects are judged again.
                relief_open = false;
                take_relief(&mut calibration, &relief, ev0.base.corner_contact());
                if kept.is_empty() {
                    before_spec = relief.spec.clone();
                    before_run = relief.run.clone();
                }
                ev.base = relief.spec;
                base = relief.run;
                continue;
            }
        }
        relief_open = false;
        if let Some(r) = recalibrated {
            let (spec, cal, run) = r?;
            let gain = base.j[2] - run.j[2];
            tried.push(CandidateScore {
                round: round + 1,
                effect: None,
                kind: "calibration: mesh_stiffness_scale, mesh_damping_ratio",
                fit_gain: base.j[1] - run.j[1],
                held_out_gain: gain,
            });
            if !cal.is_empty() && best.as_ref().is_none_or(|b| gain >= b.0) {
                // Stiffness and damping explain it better than any effect: the
                // model was off, not short of physics. Taken once, before the
                // effects found so far are judged again.
                stiffness_open = false;
                calibration.extend(cal);
                if kept.is_empty() {
                    before_spec = spec.clone();
                    before_run = run.clone();
                }
                ev.base = spec;
                base = run;
                continue;
            }
        }
        let Some((gain, evidence, e, kind, on_fit_half)) = best.filter(|b| b.0 > keep_gain(b.3)) else {
            break;
        };
        let Some(effect) = e.effects.last().cloned() else { break };
        let alternatives = tied_rivals(&effect, (kind, gain), &rivals, &ev.base);
        findings.push(Finding {
            effect: effect.clone(),
            confidence: gain / (gain + keep_gain(kind)),
            evidence,
            alternatives,
            fit_before: objective::fit_metric(rec_sync, &base.sync),
            fit_after: objective::fit_metric(rec_sync, &e.sync),
            held_out_gain: gain,
            scene_element: effect.scene_element(&ev.base),
        });
        effect.apply(&mut ev.base)?;
        if let Some(d) = e.delay_s {
            // The fit re-calibrated the delay with its effect (the housing's):
            // the base takes both, and the calibration record the new delay.
            ev.base.delay_s = d;
            if let Some(c) = calibration.iter_mut().find(|c| c.parameter == "acquisition_delay_s") {
                c.fitted = d;
            }
        }
        kept.push(effect);
        // The candidate's last fit-half run is the updated base's: the same model.
        if on_fit_half.effects == e.effects {
            base_fit = Some(Evaluated {
                effects: Vec::new(),
                ..on_fit_half
            });
        }
        base = Evaluated {
            effects: Vec::new(),
            delay_s: None,
            ..e
        };
    }
    Ok(Search {
        spec: ev.base,
        base,
        before_spec,
        before_run,
        findings,
        tried,
        calibration,
        mismatches,
    })
}

/// `calibration` with a taken tip relief: its records, the acquisition delay
/// it was calibrated with, and the tip-corner law it is fitted under (the
/// law's record dropped where the scene's law, `scene_corner`, is
/// tip-corner, set to 0 → 1 where it is conjugate).
fn take_relief(calibration: &mut Vec<Calibrated>, relief: &calibrate::Relief, scene_corner: bool) {
    if let Some(c) = calibration.iter_mut().find(|c| c.parameter == "acquisition_delay_s") {
        c.fitted = relief.spec.delay_s;
    }
    calibration.retain(|c| c.parameter != "tip_corner_contact");
    if !scene_corner {
        calibration.push(Calibrated {
            parameter: "tip_corner_contact".into(),
            nominal: 0.0,
            fitted: 1.0,
            bounds: [0.0, 1.0],
            scene_element: None,
        });
    }
    calibration.extend(relief.records.iter().cloned());
}

/// Every fittable candidate (for [`DiagnoseOptions::all_candidates`]).
fn every_candidate() -> Vec<(CandidateKind, String)> {
    let mut out = Vec::new();
    for s in Shaft::BOTH {
        for k in [
            CandidateKind::Eccentricity(s),
            CandidateKind::Unbalance(s),
            CandidateKind::Crack(s),
            CandidateKind::Pitting(s),
            CandidateKind::Breakage(s),
            CandidateKind::Support(s),
            CandidateKind::Profile(s),
        ] {
            out.push((k, "fitted without a located mismatch (all candidates)".to_string()));
        }
    }
    out.push((
        CandidateKind::Housing,
        "fitted without a located mismatch (all candidates)".into(),
    ));
    out.push((
        CandidateKind::Friction,
        "fitted without a located mismatch (all candidates)".into(),
    ));
    out
}

/// The catalogue effects whose signatures match the located families, with the evidence.
/// The rivals of a kept `effect` (of candidate `kind`, held-out gain `gain`)
/// among a round's candidates, best first: the other catalogue effects of its
/// class (or the same effect on the other shaft) whose held-out gain comes
/// within the class's keep bar of it; the classes are the mesh-only effects,
/// the localised tooth faults and the shaft-order effects (run-out and
/// unbalance). An effect of another class is judged in its own right in the
/// next round (the two-effect case's gear crack, within 25 of the pinion
/// run-out in the first round, is kept in the second). The data cannot tell such a rival from the finding at the level the
/// keep rule demands of any effect against noise, so the report names it
/// beside the finding. (A gear run-out and a mass unbalance of the same shaft
/// are the common pair: below the support's resonance the unbalance moves the
/// shaft's centre on an orbit of about F/k, which the mesh sees as a run-out
/// of that size; only the orbit's component across the line of action and the
/// ω² growth with speed tell them apart.)
fn tied_rivals(
    effect: &Effect,
    (kind, gain): (CandidateKind, f64),
    rivals: &[(f64, Effect, CandidateKind)],
    spec: &ModelSpec,
) -> Vec<Alternative> {
    let class = |k: CandidateKind| (k.mesh_only(), k.localised());
    let keep = keep_gain(kind);
    let mut out: Vec<Alternative> = rivals
        .iter()
        .filter(|(g, r, k)| {
            (r.name() != effect.name() || r.shaft() != effect.shaft()) && class(*k) == class(kind) && gain - g < keep
        })
        .map(|(g, r, _)| Alternative {
            effect: r.clone(),
            held_out_gain: *g,
            scene_element: r.scene_element(spec),
        })
        .collect();
    out.sort_by(|a, b| b.held_out_gain.total_cmp(&a.held_out_gain));
    out
}

/// Whether candidate `k` is already among the `kept` effects (the same effect on the same shaft).
fn is_kept(k: CandidateKind, kept: &[Effect]) -> bool {
    kept.iter().any(|e| {
        e.name() == k.name()
            && match k {
                CandidateKind::Housing | CandidateKind::Friction => true,
                CandidateKind::Eccentricity(s)
                | CandidateKind::Unbalance(s)
                | CandidateKind::Crack(s)
                | CandidateKind::Pitting(s)
                | CandidateKind::Breakage(s)
                | CandidateKind::Support(s)
                | CandidateKind::Profile(s) => e.shaft() == Some(s),
            }
    })
}

fn hypothesise(located: &[Mismatch], kept: &[Effect], rec: &Recording) -> Vec<(CandidateKind, String)> {
    let mut out: Vec<(CandidateKind, String)> = Vec::new();
    let mut add = |k: CandidateKind, why: &[&Mismatch]| {
        if !is_kept(k, kept) && !why.is_empty() && !out.iter().any(|o| o.0 == k) {
            let text = why.iter().map(|m| locate::describe(m)).collect::<Vec<_>>().join("; ");
            out.push((k, text));
        }
    };
    let of = |shaft: Option<Shaft>, families: &[Family]| -> Vec<&Mismatch> {
        located
            .iter()
            .filter(|m| shaft.is_none_or(|s| m.shaft == s) && families.contains(&m.family))
            .collect()
    };
    for s in Shaft::BOTH {
        let local = of(Some(s), &[Family::Sidebands, Family::ShaftLines]);
        add(CandidateKind::Eccentricity(s), &local);
        let side = of(Some(s), &[Family::Sidebands]);
        add(CandidateKind::Crack(s), &side);
        add(CandidateKind::Pitting(s), &side);
        add(CandidateKind::Breakage(s), &side);
        // An unbalance's rotating force moves the shaft's centre on an orbit
        // of about F/k below the support's resonance, which the mesh sees as
        // a run-out of that size: sidebands as well as the shaft's own lines.
        add(CandidateKind::Unbalance(s), &local);
    }
    let mesh = of(None, &[Family::Mesh]);
    add(CandidateKind::Support(Shaft::Pinion), &mesh);
    add(CandidateKind::Support(Shaft::Gear), &mesh);
    add(CandidateKind::Housing, &mesh);
    add(CandidateKind::Profile(Shaft::Pinion), &mesh);
    let across: Vec<&Mismatch> = mesh
        .iter()
        .copied()
        .filter(|m| rec.channel(&m.channel).and_then(|c| c.meta.axis.as_deref()) == Some("x"))
        .collect();
    add(CandidateKind::Friction, &across);
    out
}

#[cfg(test)]
mod tests {
    use super::acceleration_unit_si;

    /// g is 9.80665 m/s² exactly (ISO 80000-3); no unit is the rig sheet's m/s².
    #[test]
    fn acceleration_units_convert_to_si() {
        assert_eq!(acceleration_unit_si(None), Some(1.0));
        assert_eq!(acceleration_unit_si(Some("m/s^2")), Some(1.0));
        assert_eq!(acceleration_unit_si(Some("m/s²")), Some(1.0));
        assert_eq!(acceleration_unit_si(Some("g")), Some(9.80665));
        assert_eq!(acceleration_unit_si(Some("mm/s^2")), Some(1e-3));
        assert_eq!(acceleration_unit_si(Some("unknown")), None);
        assert_eq!(acceleration_unit_si(Some("m/s")), None);
    }
}
