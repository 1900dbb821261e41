//! Time simulation of the contact model, sampled like a recording (the same
//! channels, start and settling as `lumped::simulate`).
//!
//! The run starts at t = −settle_s from the lumped model's static equilibrium
//! (identical parameters: the contact model's equilibrium differs from it only
//! by what the geometry adds, which the settling time lets decay), steps at
//! the physics time step Δt = T_s / n with n the smallest integer that keeps
//! Δt at or below [`ContactModel::physics_time_step_s`], and samples the probes
//! at every n-th step from t = 0. Each step: read the poses, find the tooth
//! pairs to test (rapier's manifolds of the last step, or the closed-form
//! facing pairs), compute the forces of this instant, sample if due, step
//! rapier.

use std::time::Instant;

use super::model::{CandidateSource, ContactModel, PairForces, PairState, KINEMATIC_MARGIN_M};
use super::world::ContactWorld;
use super::ContactError;
use crate::lumped::simulate::probe_recording;
use crate::lumped::{static_equilibrium, Probes, Simulation, StaticOptions};
use crate::motion::{BodyPose, ContactSample, MotionFrame, MotionTrace};
use crate::solve::SolveStats;

/// Options of a contact run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactRunOptions {
    /// Recorded duration, s.
    pub duration_s: f64,
    /// Integrated and discarded before recording, s (default 0.1).
    pub settle_s: f64,
    /// Probe sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Motion frames per simulated second in the [`MotionTrace`] (0: none; default 500).
    pub motion_rate_hz: f64,
    /// Time the stages of each step (rapier's counters and the force computation).
    pub profile: bool,
    /// Added to the start state's rates in the lumped coordinates (x_p, y_p,
    /// θ_p, x_g, y_g, θ_g, θ_m, θ_l), m/s and rad/s, for free-vibration checks;
    /// the last two only with a drive train (default zero: the static equilibrium).
    pub start_rate_offset: [f64; 8],
}

impl ContactRunOptions {
    /// `duration_s` at `sample_rate_hz`, 0.1 s settling, 500 motion frames/s.
    pub fn new(duration_s: f64, sample_rate_hz: f64) -> Self {
        ContactRunOptions {
            duration_s,
            settle_s: 0.1,
            sample_rate_hz,
            motion_rate_hz: 500.0,
            profile: false,
            start_rate_offset: [0.0; 8],
        }
    }
}

/// Where the time of a run went.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactStats {
    /// Time steps taken (settling included).
    pub steps: usize,
    /// The time step, s.
    pub time_step_s: f64,
    /// Wall time of the whole run, s.
    pub wall_s: f64,
    /// Wall time in the tooth-pair selection and force computation (the
    /// contact law: exact flanks, TVMS lookups, damping, friction), s.
    pub forces_s: f64,
    /// Wall time in rapier's pipeline step, s.
    pub rapier_s: f64,
    /// Of which (with `profile`): broad phase, narrow phase, solver and
    /// integration, s.
    pub broad_phase_s: f64,
    /// Narrow phase (rapier's hull–hull manifolds of the tooth pieces), s.
    pub narrow_phase_s: f64,
    /// Solver (velocity and position integration), s.
    pub solver_s: f64,
    /// Mean tooth pairs tested per step (drive and coast).
    pub candidates_per_step: f64,
    /// Mean loaded contacts per step.
    pub contacts_per_step: f64,
    /// Times the contact hook filtered the gear pair.
    pub hook_calls: usize,
}

/// The mesh state at one probe sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshSample {
    /// Total stiffness of the loaded tooth contacts, N/m.
    pub contact_stiffness_n_per_m: f64,
    /// Pinion teeth in loaded contact (drive or coast).
    pub loaded_pinion_teeth: Vec<u32>,
    /// Loaded contacts on the coast flanks.
    pub coast_contacts: usize,
    /// Loaded tip-corner contacts (off the line of action).
    pub corner_contacts: usize,
}

/// A contact run: the recording (as the lumped models give it), the motion and
/// where the time went.
#[derive(Debug, Clone)]
pub struct ContactRun {
    /// The mesh state at each probe sample (same length as the channels).
    pub mesh: Vec<MeshSample>,
    /// Channels `acc_x`, `acc_y`, `dte`, `mesh_force`, `tacho` at the sample rate.
    pub simulation: Simulation,
    /// Poses of the two links and the loaded tooth contacts, decimated.
    pub motion: MotionTrace,
    /// Cost.
    pub stats: ContactStats,
}

/// The steps of a run: Δt = T_s / n with n the smallest integer that keeps Δt
/// at or below the time step bound, settling samples before t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepGrid {
    /// Steps per probe sample n.
    pub per_sample: usize,
    /// The time step Δt, s.
    pub dt: f64,
    /// Samples' worth of settling before t = 0.
    pub settle_samples: usize,
    /// Recorded samples.
    pub samples: usize,
    /// Steps of the whole run.
    pub total_steps: usize,
    /// Start time, s (≤ 0).
    pub t0: f64,
}

impl StepGrid {
    /// The grid of `opts` under the time step `time_step_s` (None: the
    /// physics' bound `physics_time_step_s`); refused for non-positive
    /// durations, rates and steps.
    pub(crate) fn new(
        opts: &ContactRunOptions,
        time_step_s: Option<f64>,
        physics_time_step_s: impl FnOnce() -> Result<f64, ContactError>,
    ) -> Result<Self, ContactError> {
        let fs = opts.sample_rate_hz;
        if !(fs.is_finite() && fs > 0.0 && opts.duration_s.is_finite() && opts.duration_s > 0.0) {
            return Err(ContactError::Invalid(format!(
                "duration {} s and sample rate {fs} Hz must be positive",
                opts.duration_s
            )));
        }
        if !(opts.settle_s.is_finite() && opts.settle_s >= 0.0) {
            return Err(ContactError::Invalid(format!(
                "settling time must be non-negative, got {}",
                opts.settle_s
            )));
        }
        let dt_max = match time_step_s {
            Some(dt) if dt.is_finite() && dt > 0.0 => dt,
            Some(dt) => return Err(ContactError::Invalid(format!("time step must be positive, got {dt}"))),
            None => physics_time_step_s()?,
        };
        let per_sample = ((1.0 / fs) / dt_max).ceil().max(1.0) as usize;
        let dt = 1.0 / fs / per_sample as f64;
        let settle_samples = (opts.settle_s * fs).round() as usize;
        let samples = (opts.duration_s * fs).round() as usize;
        Ok(StepGrid {
            per_sample,
            dt,
            settle_samples,
            samples,
            total_steps: (settle_samples + samples) * per_sample,
            t0: -(settle_samples as f64) / fs,
        })
    }
}

/// The acceleration of the pinion's axis (mesh frame), m/s², where the
/// accelerometer's bearing is, under the forces `f` = [F_x, F_y, τ about the
/// axis] at state `s`: F/m for a balanced body; with its mass centre at `com_m`
/// in the body frame (an unbalance), Newton–Euler of the rigid body
/// ([`crate::lumped::unbalance::mass_centre_accelerations`]: the axis is
/// where the mass centre is less r_c, so p̈ = (F + ψ̇² s − ψ̈ ẑ × s)/m with
/// s = m r_c and ψ̈ = (τ − r_c × F)/I_c).
fn axis_acceleration(s: &PairState, f: &[f64; 3], [mass_kg, inertia_kg_m2]: [f64; 2], com_m: [f64; 2]) -> [f64; 2] {
    if com_m == [0.0, 0.0] {
        return [f[0] / mass_kg, f[1] / mass_kg];
    }
    let (sn, cs) = s.pinion[2].sin_cos();
    let u = [
        mass_kg * (cs * com_m[0] - sn * com_m[1]),
        mass_kg * (sn * com_m[0] + cs * com_m[1]),
    ];
    let rotation = crate::lumped::unbalance::Rotation {
        rate_rad_s: s.pinion_rate[2],
        nominal_acceleration_rad_s2: 0.0,
    };
    crate::lumped::unbalance::mass_centre_accelerations(u, mass_kg, inertia_kg_m2, rotation, [f[0], f[1]], f[2]).0
}

/// Runs the contact model; `progress` receives the fraction done now and then.
pub fn simulate_contact(
    model: &ContactModel,
    opts: &ContactRunOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<ContactRun, ContactError> {
    let fs = opts.sample_rate_hz;
    let grid = StepGrid::new(opts, model.options.time_step_s, || model.physics_time_step_s())?;
    let StepGrid {
        per_sample,
        dt,
        settle_samples,
        samples,
        total_steps,
        t0,
    } = grid;

    let eq = match &model.drive_train {
        Some(train) => static_equilibrium(&train.lumped, &StaticOptions::default())?,
        None => static_equilibrium(&model.lumped, &StaticOptions::default())?,
    };
    let (q, v) = eq.state.split_at(eq.state.len() / 2);
    let v: Vec<f64> = v.iter().zip(&opts.start_rate_offset).map(|(a, b)| a + b).collect();
    let start = model.state_of_lumped(t0, q, &v);
    let mut world = ContactWorld::new(model, &start, dt)?;
    let pinion_com = world.mass_centres_m().0;
    if opts.profile {
        world.enable_counters();
    }

    let (pin, _) = model.bodies();
    let (xh, yh) = model.loa_frame;
    let motion_every = if opts.motion_rate_hz > 0.0 {
        ((fs / opts.motion_rate_hz).round() as usize).max(1)
    } else {
        usize::MAX
    };
    let mut motion = MotionTrace::new(motion_bodies(model));
    motion.clockwise_numbering = motion.bodies.iter().enumerate().map(|(i, _)| i == 1).collect();
    let mut probes: Vec<Probes> = Vec::with_capacity(samples);
    let mut mesh: Vec<MeshSample> = Vec::with_capacity(samples);
    let mut forces = PairForces::default();
    let (mut drive, mut coast) = (Vec::new(), Vec::new());
    let mut stats = ContactStats {
        time_step_s: dt,
        ..ContactStats::default()
    };
    let (mut n_candidates, mut n_contacts) = (0usize, 0usize);
    let started = Instant::now();
    let report_every = (total_steps / 100).max(1);
    // Accelerometers average over the sample period T, as the lumped models'
    // do (`lumped::simulate_with_motion`): sample k holds the mean pinion
    // acceleration over [t_k − T/2, t_k + T/2), i.e. [v(t_k + T/2) − v(t_k − T/2)]/T
    // of the symplectic steps v_{j+1} = v_j + a_j Δt, each step weighted by its
    // overlap with the window (a step straddles two windows when the per-sample
    // step count is odd). Point samples of the stepwise tooth force alias each
    // pair's entry and exit by where it falls between two samples.
    // Per sample: Σ w a_x, Σ w a_y, Σ w (the window's covered steps).
    let mut mean_acc = vec![[0.0f64; 3]; samples];
    let first_recorded = settle_samples * per_sample;
    let mut state = start;
    for step in 0..total_steps {
        let t = t0 + step as f64 * dt;
        if step > 0 {
            state = world.state();
        }
        let tf = Instant::now();
        match model.options.candidates {
            CandidateSource::Rapier => {
                world.candidates(&mut drive);
                coast.clone_from(&drive);
            }
            CandidateSource::Kinematic => {
                let (p, g) = model.toothing_poses(&state);
                model.flanks.facing_pairs(&p, &g, KINEMATIC_MARGIN_M, &mut drive);
                model.flanks.facing_coast_pairs(&p, &g, KINEMATIC_MARGIN_M, &mut coast);
            }
        }
        model.forces(t, &state, &drive, &coast, &mut forces);
        n_candidates += drive.len() + coast.len();
        n_contacts += forces.contacts.len();
        stats.forces_s += tf.elapsed().as_secs_f64();
        if !state_is_finite(&state) {
            return Err(ContactError::Diverged { time_s: t });
        }
        {
            // This step's interval [i, i + 1) in steps from the first sample.
            let i = step as f64 - first_recorded as f64;
            let a = axis_acceleration(&state, &forces.pinion, pin, pinion_com);
            for (k, w) in window_shares(i, per_sample, samples) {
                let m = &mut mean_acc[k];
                m[0] += w * a[0];
                m[1] += w * a[1];
                m[2] += w;
            }
        }
        if step >= first_recorded && (step - first_recorded) % per_sample == 0 {
            let k = (step - first_recorded) / per_sample;
            probes.push(Probes {
                pinion_acc_x: 0.0, // the window's mean, once it is complete
                pinion_acc_y: 0.0,
                dte_m: model.dte_m(t, &state),
                mesh_force_n: forces.mesh_force_n,
                pinion_angle_rad: state.pinion[2],
            });
            mesh.push(MeshSample {
                contact_stiffness_n_per_m: forces.contacts.iter().map(|c| c.stiffness_n_per_m).sum(),
                loaded_pinion_teeth: forces.contacts.iter().map(|c| c.teeth.0).collect(),
                coast_contacts: forces.contacts.iter().filter(|c| !c.drive).count(),
                corner_contacts: forces
                    .contacts
                    .iter()
                    .filter(|c| c.contact.kind != super::flank::ContactKind::Conjugate)
                    .count(),
            });
            if k % motion_every == 0 {
                motion.frames.push(motion_frame(model, k as f64 / fs, &state, &forces));
            }
        }
        let tr = Instant::now();
        world.step_with_housings(&forces.pinion, &forces.gear, &forces.rotors_nm, &forces.housings_n);
        stats.rapier_s += tr.elapsed().as_secs_f64();
        if opts.profile {
            let [b, n, s, _] = world.rapier_times_ms();
            stats.broad_phase_s += b * 1e-3;
            stats.narrow_phase_s += n * 1e-3;
            stats.solver_s += s * 1e-3;
        }
        if step % report_every == 0 {
            progress(step as f64 / total_steps as f64);
        }
    }
    progress(1.0);
    // A window the run does not cover whole (the first one without a settling
    // time) is the mean over the steps it has.
    for (p, m) in probes.iter_mut().zip(&mean_acc) {
        let a = [m[0] / m[2], m[1] / m[2]];
        p.pinion_acc_x = a[0] * xh[0] + a[1] * xh[1];
        p.pinion_acc_y = a[0] * yh[0] + a[1] * yh[1];
    }
    stats.steps = total_steps;
    stats.wall_s = started.elapsed().as_secs_f64();
    stats.candidates_per_step = n_candidates as f64 / total_steps.max(1) as f64;
    stats.contacts_per_step = n_contacts as f64 / total_steps.max(1) as f64;
    stats.hook_calls = world.hook.calls();
    let recording = probe_recording(&probes, &model.lumped.params.operating, fs)?;
    let end = world.state();
    let final_state = model.lumped_state(t0 + total_steps as f64 * dt, &end);
    Ok(ContactRun {
        mesh,
        simulation: Simulation {
            recording,
            final_state,
            stats: SolveStats {
                steps: total_steps,
                rejected: 0,
                rhs_evals: total_steps,
                switches: 0,
            },
        },
        motion,
        stats,
    })
}

/// The sample windows that step interval [i, i + 1) (in steps from the first
/// sample) overlaps, with the fraction of the step in each: window k covers
/// [k n − n/2, k n + n/2) for n = `per_sample`, k < `samples` (one or two
/// windows; a step straddles two when n is odd).
pub(crate) fn window_shares(i: f64, per_sample: usize, samples: usize) -> impl Iterator<Item = (usize, f64)> {
    let (n, half_window) = (per_sample as f64, per_sample as f64 / 2.0);
    let (lo, hi) = (((i + half_window) / n).floor(), ((i + 1.0 + half_window) / n).floor());
    let boundary = hi * n - half_window;
    [
        (lo, (boundary.min(i + 1.0) - i).max(0.0)),
        (hi, (i + 1.0 - boundary).min(1.0)),
    ]
    .into_iter()
    .filter(move |&(k, w)| w > 0.0 && k >= 0.0 && (k as usize) < samples)
    .map(|(k, w)| (k as usize, w))
}

fn state_is_finite(s: &PairState) -> bool {
    s.pinion
        .iter()
        .chain(&s.pinion_rate)
        .chain(&s.gear)
        .chain(&s.gear_rate)
        .all(|v| v.is_finite())
}

/// The links a contact run moves, in the order of its motion frames: pinion,
/// gear, then the motor and the load rotor (with a drive train), then each
/// housing.
fn motion_bodies(model: &ContactModel) -> Vec<String> {
    let mut bodies = vec![model.links.0.clone(), model.links.1.clone()];
    if let Some(train) = &model.drive_train {
        bodies.extend([train.links.0.clone(), train.links.1.clone()]);
    }
    bodies.extend(model.housings.iter().map(|h| h.link.clone()));
    bodies
}

/// The world poses of the links at state `s` (for loggers and renderers), in
/// the order of [`motion_bodies`].
///
/// The model works in a frame where the pinion drives counter-clockwise and its
/// teeth are numbered clockwise (`MeshFlanks`); `gear::mesh` builds a tooth's
/// loaded flank on its clockwise side. The poses are those of the mirror image
/// about the line of centres — the same rig turning the other way, pinion
/// clockwise — in which the pinion's mesh has the default counter-clockwise
/// numbering and the gear's `clockwise_numbering` ([`MotionTrace::clockwise_numbering`]).
fn motion_frame(model: &ContactModel, time_s: f64, s: &PairState, f: &PairForces) -> MotionFrame {
    let (sn, cs) = model.centre_line_rad.sin_cos();
    let o = model.origin_m;
    // Mirror (x, y) → (x, −y) in the mesh frame, then into the world.
    let world = |v: [f64; 2]| [o[0] + cs * v[0] + sn * v[1], o[1] + sn * v[0] - cs * v[1], o[2]];
    let rot = |v: [f64; 2]| [cs * v[0] + sn * v[1], sn * v[0] - cs * v[1], 0.0];
    let z = [0.0, 0.0, 1.0];
    let gear_zero = model.flanks.gear.centre0_rad;
    let mut poses = vec![
        BodyPose::about_axis(
            world([s.pinion[0], s.pinion[1]]),
            z,
            model.centre_line_rad - s.pinion[2],
        ),
        BodyPose::about_axis(
            world([s.gear[0], s.gear[1]]),
            z,
            model.centre_line_rad - s.gear[2] - gear_zero,
        ),
    ];
    // The rotors turn about their own origins with the angles of the lumped8
    // coordinates, which share the zeros of the pinion's and the gear's (the
    // coupling twists are their differences).
    if let Some(train) = &model.drive_train {
        poses.push(BodyPose::about_axis(
            train.origins_m.0,
            z,
            model.centre_line_rad - s.motor[0],
        ));
        poses.push(BodyPose::about_axis(
            train.origins_m.1,
            z,
            model.centre_line_rad - s.load[0] - gear_zero,
        ));
    }
    // A housing translates from its link's rest origin by its displacement
    // (mesh frame, mirrored like the centres).
    for (h, u) in model.housings.iter().zip(&s.housings) {
        let d = rot([u[0], u[1]]);
        let at = [h.origin_m[0] + d[0], h.origin_m[1] + d[1], h.origin_m[2]];
        poses.push(BodyPose::about_axis(at, z, 0.0));
    }
    MotionFrame {
        time_s,
        poses,
        contacts: f
            .contacts
            .iter()
            .map(|c| {
                let n = c.contact.normal;
                let t = [-n[1], n[0]];
                ContactSample {
                    point_m: world(c.contact.point_m),
                    force_n: rot([
                        c.normal_force_n * n[0] + c.friction_force_n * t[0],
                        c.normal_force_n * n[1] + c.friction_force_n * t[1],
                    ]),
                    pinion_tooth: c.teeth.0,
                    gear_tooth: c.teeth.1,
                }
            })
            .collect(),
    }
}
