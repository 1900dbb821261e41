//! Time simulation of a lumped model, sampled like a recording.
//!
//! The run starts from the static equilibrium (or a given state) at
//! t = −settle_s, is integrated to t = 0 and discarded there (the transient of
//! the start), then sampled at t_k = k / f_s, k = 0..round(duration · f_s).
//! At t = 0 the nominal pinion angle Ω t is 0, so a tacho pulse falls on the
//! first sample (rig A sheet: the pulse marks pinion angle 0).
//!
//! Channels: `acc_x`, `acc_y` (pinion-centre acceleration averaged over the
//! sample period, m/s²: see `simulate_with_motion`), `dte`
//! (flank approach δ, m), `mesh_force` (N), `tacho` (1 on the sample nearest
//! each crossing of the pinion angle Ω t + θ_p through a multiple of 2π,
//! else 0).

use std::f64::consts::TAU;

use super::statics::{static_equilibrium, StaticOptions};
use super::{LumpedError, LumpedModel, Probes};
use crate::motion::PairMotion;
use crate::record::{ChannelMeta, OperatingPoint as RecordOperatingPoint, Recording, TACHO_QUANTITY};
use crate::solve::{Dopri5, Dopri5Options, Integrator, Rk4, SolveStats};

/// Which integrator runs the model.
#[derive(Debug, Clone, PartialEq)]
pub enum IntegratorChoice {
    /// Fixed-step RK4 with steps of at most `max_step_s` (aligned on the samples).
    Rk4 {
        /// Largest step, s.
        max_step_s: f64,
    },
    /// Adaptive Dormand–Prince 5(4) with dense output.
    Dopri5(Dopri5Options),
}

impl Default for IntegratorChoice {
    /// Dormand–Prince at rtol 1e-6, atol 1e-12 (m, rad, m/s, rad/s): the
    /// relative part governs (rig A's static deflection is ~1e-5 m), the
    /// absolute part only near zero crossings.
    fn default() -> Self {
        IntegratorChoice::Dopri5(Dopri5Options {
            rtol: 1e-6,
            atol: 1e-12,
            ..Dopri5Options::default()
        })
    }
}

/// Where the run starts (at t = −settle_s).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum InitialState {
    /// Static equilibrium under the operating torque (default).
    #[default]
    Static,
    /// Static equilibrium with these options.
    StaticWith(StaticOptions),
    /// Every coordinate and velocity at zero.
    Rest,
    /// A given state [q, q̇].
    Given(Vec<f64>),
}

/// How the acceleration channels are sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AccelerationSampling {
    /// The mean acceleration over the sample period centred on each sample
    /// time (default): [v(t_k + T/2) − v(t_k − T/2)] / T, T = 1/f_s, from the
    /// states integrated to the half-period points. The mesh force jumps where
    /// a tooth pair enters or leaves contact, and a point sample of a jump
    /// moves by a whole sample when the jump crosses a sample time: two runs
    /// whose jumps differ by a small fraction of a sample (a micrometre of
    /// eccentricity shifts them by ~1 % of a sample at 204.8 kHz) then differ
    /// by one-sample pulses of the jump's height. The mean moves continuously
    /// with the jump (as an accelerometer's integrating anti-aliasing front end
    /// does), at the price of a sinc(f/f_s) roll-off: −0.012 dB at 6 kHz for
    /// f_s = 204.8 kHz, −3.9 dB at f_s/2.
    #[default]
    IntervalMean,
    /// The acceleration at each sample time (the model's q̈ there).
    Point,
}

/// Options of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Recorded duration, s.
    pub duration_s: f64,
    /// Time integrated and discarded before recording, s (default 0.1).
    pub settle_s: f64,
    /// Output sample rate, Hz (rig A: 25 600).
    pub sample_rate_hz: f64,
    /// Integrator (default: Dormand–Prince, see [`IntegratorChoice::default`]).
    pub integrator: IntegratorChoice,
    /// Initial state (default: static equilibrium).
    pub initial: InitialState,
    /// Rate at which [`simulate_with_motion`] captures the gears' motion, Hz;
    /// every ⌈f_s / rate⌉-th sample is kept (default `None`: no capture).
    pub motion_rate_hz: Option<f64>,
    /// Acceleration sampling (default [`AccelerationSampling::IntervalMean`]).
    pub acceleration: AccelerationSampling,
}

impl SimOptions {
    /// `duration_s` at `sample_rate_hz` with the defaults for the rest.
    pub fn new(duration_s: f64, sample_rate_hz: f64) -> Self {
        SimOptions {
            duration_s,
            settle_s: 0.1,
            sample_rate_hz,
            integrator: IntegratorChoice::default(),
            initial: InitialState::Static,
            motion_rate_hz: None,
            acceleration: AccelerationSampling::default(),
        }
    }
}

/// A simulated run: its [`Recording`] (DESIGN.md contract 2) and the solver's
/// final state and work.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The recording: channels `acc_x`, `acc_y` (probe `pinion_bearing`),
    /// `dte`, `mesh_force` and `tacho`, at t_k = k / f_s, with the operating point.
    pub recording: Recording,
    /// State [q, q̇] at the last sample.
    pub final_state: Vec<f64>,
    /// Integrator work (settling and recording).
    pub stats: SolveStats,
}

impl Simulation {
    /// The samples of channel `name`.
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        self.recording.samples(name)
    }

    /// Time of sample k, s (k / f_s).
    pub fn time_s(&self, k: usize) -> f64 {
        self.recording.time_s(k)
    }
}

fn meta(quantity: &str, unit: &str, axis: Option<&str>) -> ChannelMeta {
    ChannelMeta {
        probe: axis.map(|_| "pinion_bearing".to_string()),
        axis: axis.map(str::to_string),
        quantity: Some(quantity.into()),
        unit: Some(unit.into()),
        ..ChannelMeta::default()
    }
}

/// Runs `model` and samples its probes.
pub fn simulate<M: LumpedModel>(model: &M, opts: &SimOptions) -> Result<Simulation, LumpedError> {
    simulate_with_motion(model, opts).map(|(sim, _)| sim)
}

/// [`simulate`], also returning the gears' motion ([`LumpedModel::pair_motion`])
/// at the samples `SimOptions::motion_rate_hz` keeps (none without it).
pub fn simulate_with_motion<M: LumpedModel>(
    model: &M,
    opts: &SimOptions,
) -> Result<(Simulation, Vec<PairMotion>), LumpedError> {
    if !(opts.sample_rate_hz > 0.0 && opts.sample_rate_hz.is_finite()) {
        return Err(LumpedError::Invalid(format!(
            "sample rate must be positive, got {}",
            opts.sample_rate_hz
        )));
    }
    if !(opts.duration_s >= 0.0 && opts.settle_s >= 0.0 && opts.duration_s.is_finite() && opts.settle_s.is_finite()) {
        return Err(LumpedError::Invalid(
            "duration and settling time must be non-negative".into(),
        ));
    }
    let dim = model.dim();
    let mut y = match &opts.initial {
        InitialState::Static => static_equilibrium(model, &StaticOptions::default())?.state,
        InitialState::StaticWith(o) => static_equilibrium(model, o)?.state,
        InitialState::Rest => vec![0.0; dim],
        InitialState::Given(s) => {
            if s.len() != dim {
                return Err(LumpedError::Invalid(format!(
                    "initial state has {} components, the model {dim}",
                    s.len()
                )));
            }
            s.clone()
        }
    };
    let mut integrator: Box<dyn Integrator> = match &opts.integrator {
        IntegratorChoice::Rk4 { max_step_s } => Box::new(Rk4::new(dim, *max_step_s)),
        IntegratorChoice::Dopri5(o) => Box::new(Dopri5::new(dim, o.clone())),
    };
    // Accelerometers average over the sample period T (see
    // [`AccelerationSampling::IntervalMean`]): the acceleration sample at t_k is
    // [v(t_k + T/2) − v(t_k − T/2)] / T, the state's central difference over one
    // period. Point samples of the stepwise mesh force made the response to a
    // 1 µm eccentricity non-linear (doubling it did not double the change).
    let period = 1.0 / opts.sample_rate_hz;
    let mean = opts.acceleration == AccelerationSampling::IntervalMean;
    let start = if mean { -0.5 * period } else { 0.0 };
    let mut stats = integrator.advance(model, -opts.settle_s, start, &mut y)?;
    let n = (opts.duration_s * opts.sample_rate_hz).round() as usize;
    let mut probes: Vec<Probes> = Vec::with_capacity(n);
    let extra_names = model.extra_channels();
    let mut extra: Vec<f64> = Vec::with_capacity(n * extra_names.len());
    let mut dy = vec![0.0; dim];
    let motion_stride = motion_stride(opts)?;
    let mut motion = Vec::with_capacity(motion_stride.map_or(0, |s| n / s + 1));
    if mean {
        // Even samples j = 2k at t_k − T/2, odd ones at t_k.
        let (mut before, mut centre) = (vec![0.0; dim], vec![0.0; dim]);
        let mut t_centre = 0.0;
        stats += integrator.sample(
            model,
            start,
            &mut y,
            2.0 * opts.sample_rate_hz,
            2 * n + 1,
            &mut |j, t, state| {
                if j % 2 == 1 {
                    centre.copy_from_slice(state);
                    t_centre = t;
                    return;
                }
                if j > 0 {
                    let k = j / 2 - 1;
                    if motion_stride.is_some_and(|s| k % s == 0) {
                        motion.push(model.pair_motion(t_centre, &centre));
                    }
                    for ((d, after), b) in dy.iter_mut().zip(state).zip(&before) {
                        *d = (after - b) / period;
                    }
                    probes.push(model.probes(t_centre, &centre, &dy));
                    model.extra_probes(t_centre, &centre, &dy, &mut extra);
                }
                before.copy_from_slice(state);
            },
        )?;
    } else {
        stats += integrator.sample(model, 0.0, &mut y, opts.sample_rate_hz, n, &mut |k, t, state| {
            if motion_stride.is_some_and(|s| k % s == 0) {
                motion.push(model.pair_motion(t, state));
            }
            model.rhs(t, state, &mut dy);
            probes.push(model.probes(t, state, &dy));
            model.extra_probes(t, state, &dy, &mut extra);
        })?;
        stats.rhs_evals += n;
    }
    let mut recording = probe_recording(&probes, model.operating(), opts.sample_rate_hz)?;
    let m = extra_names.len();
    for (c, (name, quantity, unit)) in extra_names.iter().enumerate() {
        let samples = extra.iter().skip(c).step_by(m.max(1)).copied().collect();
        recording.push_channel(name.as_str(), meta(quantity, unit, None), samples)?;
    }
    Ok((
        Simulation {
            recording,
            final_state: y,
            stats,
        },
        motion,
    ))
}

/// Samples between two motion captures, ⌈f_s / rate⌉ (None: no capture).
fn motion_stride(opts: &SimOptions) -> Result<Option<usize>, LumpedError> {
    match opts.motion_rate_hz {
        None => Ok(None),
        Some(r) if r > 0.0 && r.is_finite() => Ok(Some((opts.sample_rate_hz / r).ceil().max(1.0) as usize)),
        Some(r) => Err(LumpedError::Invalid(format!(
            "motion capture rate must be positive, got {r}"
        ))),
    }
}

/// The standard channels of a simulated run (`acc_x`, `acc_y`, `dte`,
/// `mesh_force`, `tacho`) from probe samples at `sample_rate_hz`; shared by
/// every model (the contact model too), so all write the same recording.
pub fn probe_recording(
    probes: &[Probes],
    op: &super::OperatingPoint,
    sample_rate_hz: f64,
) -> Result<Recording, LumpedError> {
    let angles: Vec<f64> = probes.iter().map(|p| p.pinion_angle_rad).collect();
    let tacho = tacho_pulses(&angles, op.pinion_speed_rad_s / sample_rate_hz);
    let operating_point = RecordOperatingPoint {
        pinion_speed_rpm: Some(op.pinion_speed_rad_s * 60.0 / TAU),
        pinion_torque_nm: Some(op.pinion_torque_nm),
        ..RecordOperatingPoint::default()
    };
    let mut recording = Recording::new(sample_rate_hz, operating_point)?;
    let column = |f: fn(&Probes) -> f64| probes.iter().map(f).collect::<Vec<f64>>();
    recording.push_channel(
        "acc_x",
        meta("acceleration", "m/s^2", Some("x")),
        column(|p| p.pinion_acc_x),
    )?;
    recording.push_channel(
        "acc_y",
        meta("acceleration", "m/s^2", Some("y")),
        column(|p| p.pinion_acc_y),
    )?;
    recording.push_channel("dte", meta("dte", "m", None), column(|p| p.dte_m))?;
    recording.push_channel("mesh_force", meta("force", "N", None), column(|p| p.mesh_force_n))?;
    let tacho_meta = ChannelMeta {
        quantity: Some(TACHO_QUANTITY.into()),
        shaft: Some("pinion".into()),
        pulses_per_rev: Some(1),
        ..ChannelMeta::default()
    };
    recording.push_channel("tacho", tacho_meta, tacho)?;
    Ok(recording)
}

/// One-sample pulses at the samples nearest each crossing of the angle through
/// a multiple of 2π (forward rotation; `step_rad` is the nominal advance per
/// sample, used to place the sample before the first).
pub fn tacho_pulses(angles_rad: &[f64], step_rad: f64) -> Vec<f64> {
    let mut out = vec![0.0; angles_rad.len()];
    let Some(&first) = angles_rad.first() else {
        return out;
    };
    let mut prev = first - step_rad.abs();
    for (k, &a) in angles_rad.iter().enumerate() {
        let (rev_prev, rev) = ((prev / TAU).floor(), (a / TAU).floor());
        if rev > rev_prev {
            let crossing = rev * TAU;
            if a - crossing <= crossing - prev {
                out[k] = 1.0;
            } else if k > 0 {
                out[k - 1] = 1.0;
            }
        }
        prev = a;
    }
    out
}
