//! The contact model of a multi-mesh gear train: one rapier rigid body per
//! shaft link, each mesh's tooth contact found from its exact flanks.
//!
//! "Identical parameters" with `--model train` is by construction: every
//! parameter is read from the [`LumpedTrain`] of the same scene — the shafts
//! (centres at their joint origins, masses, polar inertias), their bearings to
//! ground (linear, or Hertzian by their law, cages on the shaft's scene
//! angle), each mesh's pair-resolved TVMS table, damping and backlash, the
//! input speed and torque, the load torque T_L = T_in/ρ_L on the drive's load
//! link and the speed governor on the rigid mode. What differs is the mesh:
//! each tooth pair's contact comes from the exact flanks of the shafts'
//! current poses, with the law of the pair model ([`super::model`]'s module
//! notes: F_i = k_i p_i + c_m ṗ_i k_i / Σ k, cut at zero, along the contact
//! normal at the contact point), instead of from g·q along a fixed line of
//! action.
//!
//! Frames. The shafts live in the scene frame (x, y of the scene, θ
//! counter-clockwise about +z; axial positions ignored: planar), as in
//! `lumped::train`. Each mesh is evaluated in its own mesh frame, the pair
//! model's: origin at the pinion's joint origin, x̂ along the line of centres
//! pinion → gear, ŷ = s_p ẑ × x̂, local ẑ = s_p ẑ_scene (s_p the sense of the
//! pinion's shaft), so that the pinion drives counter-clockwise there
//! (`flank`'s convention). Positions and forces map by the frame's axes,
//! angles and torques by s_p: a mesh sees its pinion at s_p Θ_p and its gear
//! at s_p Θ_g (Θ a shaft's cumulative scene angle), which at t = 0, θ = 0 puts
//! every pinion's tooth 0 on its pitch point, as in the lumped train. The
//! lumped train's coordinates are (x, y, Θ − s ρ φ(t)) of each shaft, and its
//! DTE of a mesh is g·q of them (`TrainMesh::approach_m`).
//!
//! The tooth pairs tested each step are the closed-form facing pairs
//! ([`super::CandidateSource::Kinematic`]): the bodies carry no colliders, so
//! rapier only integrates them (symplectic Euler, as the pair model).
//!
//! Refused (with [`ContactError::Scene`] naming the element and the file):
//! housings, couplings and rotors, tooth friction, eccentric toothings,
//! inertias on links without a gear; and whatever the lumped train refuses
//! (a gear link without bearings, rotated joints, a driven pinion, …).

use std::f64::consts::PI;
use std::time::Instant;

use rapier3d_f64::prelude::*;

use super::flank::MeshFlanks;
use super::model::{ContactOptions, PairForces, PairState, ToothLaw, KINEMATIC_MARGIN_M};
use super::simulate::{window_shares, ContactRunOptions, ContactStats, StepGrid};
use super::world::{integration_parameters, planar_body, unwrapped_angle, RapierSets};
use super::ContactError;
use crate::lumped::pair_table::PairTable;
use crate::lumped::simulate::tacho_pulses;
use crate::lumped::train::{train_channel, train_dte_channel, train_mesh_force_channel};
use crate::lumped::{static_equilibrium, LumpedModel, LumpedTrain, Simulation, StaticOptions, StiffnessSource};
use crate::record::{ChannelMeta, OperatingPoint as RecordOperatingPoint, Recording};
use crate::scene::Rig;
use crate::solve::SolveStats;
use crate::stiffness::{MeshStiffness, TvmsOptions};

/// One mesh of the train as the contact model sees it.
#[derive(Debug, Clone)]
pub struct TrainMeshContact {
    /// The flanks (mesh frame).
    pub flanks: MeshFlanks,
    /// Stiffness tables (pair-resolved TVMS) and profile deviations.
    pub stiffness: MeshStiffness,
    table: PairTable,
    edges: super::tooth_law::BreakEdges,
    has_deviations: (bool, bool),
    /// Backlash, m (default 0).
    pub backlash_m: f64,
    /// The mesh frame's x̂ and ŷ in the scene frame (module notes).
    pub axes: ([f64; 2], [f64; 2]),
    /// Sense s_p of the pinion's shaft (local ẑ = s_p ẑ_scene).
    pub sense: f64,
    /// The gear's rest centre in the mesh frame, (a, 0), m.
    pub gear_rest_m: [f64; 2],
}

/// The contact model of a gear train.
#[derive(Debug, Clone)]
pub struct ContactTrain {
    /// The lumped train of the same scene: the source of every parameter.
    pub lumped: LumpedTrain,
    /// The meshes, in the lumped train's order.
    pub meshes: Vec<TrainMeshContact>,
    /// Options (time step, corner contact; the candidates are always closed-form).
    pub options: ContactOptions,
}

/// State of the train's shafts: per shaft (x, y, Θ, ẋ, ẏ, ω): the centre's
/// displacement from its joint origin (scene frame, m), its cumulative scene
/// angle (rad) and their rates (m/s, rad/s).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrainState {
    /// One entry per shaft, in the lumped train's order.
    pub shafts: Vec<[f64; 6]>,
}

/// Forces of one instant: on each shaft (F_x, F_y in the scene frame, N;
/// τ_z, N·m) and each mesh's contacts (mesh frame).
#[derive(Debug, Clone, Default)]
pub struct TrainForces {
    /// On each shaft.
    pub shafts: Vec<[f64; 3]>,
    /// Each mesh's tooth forces (mesh frame) and loaded contacts.
    pub meshes: Vec<PairForces>,
    /// Tooth pairs tested, all meshes (drive and coast).
    pub tested_pairs: usize,
}

impl ContactTrain {
    /// The contact model of `rig`'s gear train (every mesh reached from the drive's input).
    pub fn from_rig(rig: &Rig, options: ContactOptions) -> Result<Self, ContactError> {
        let scene_error = |what: String| ContactError::Scene(rig.source().display().to_string(), what);
        // Every element it cannot take, named at once.
        let mut refused: Vec<String> = rig
            .housings()
            .iter()
            .map(|h| format!("housing `{}` (bearings on ground only)", h.name))
            .collect();
        refused.extend(rig.couplings().iter().map(|c| {
            format!(
                "coupling `{}` between `{}` and `{}` (no rotors: the drive acts on the shafts' links)",
                c.name, c.from, c.to
            )
        }));
        refused.extend(
            rig.meshes()
                .iter()
                .filter(|m| m.friction_coefficient.is_some_and(|mu| mu != 0.0))
                .map(|m| {
                    format!(
                        "mesh `{}` has tooth friction (none, as in the lumped train)",
                        m.spec.name
                    )
                }),
        );
        if !refused.is_empty() {
            return Err(scene_error(format!(
                "the contact model of a train cannot take {}",
                refused.join("; ")
            )));
        }
        let tvms = TvmsOptions::default();
        let mut lumped = LumpedTrain::from_rig(rig, &tvms)?;
        // The lumped twin (statics, modes) shares the contact assumption.
        lumped.set_corner_contact(options.corner_contact);
        let links = lumped.shaft_links();
        if let Some(r) = rig.inertias().iter().find(|r| !links.contains(&r.link)) {
            return Err(scene_error(format!(
                "inertia `{}` on link `{}`: the contact model of a train has no body for it",
                r.name, r.link
            )));
        }
        let mut meshes = Vec::with_capacity(lumped.meshes().len());
        for tm in lumped.meshes() {
            let StiffnessSource::Tvms(ms) = &tm.coupling.stiffness else {
                return Err(ContactError::Invalid(format!("mesh `{}` has no TVMS tables", tm.name)));
            };
            let stiffness = (**ms).clone();
            if stiffness.eccentricities().iter().any(Option::is_some) {
                return Err(scene_error(format!(
                    "mesh `{}`: eccentric toothings are taken by the pair contact model only",
                    tm.name
                )));
            }
            let table = tm
                .coupling
                .table
                .clone()
                .unwrap_or_else(|| PairTable::new(&stiffness, tvms.table_points));
            let (p, g) = (&lumped.shafts()[tm.pinion_shaft], &lumped.shafts()[tm.gear_shaft]);
            let (dx, dy) = (g.centre_m[0] - p.centre_m[0], g.centre_m[1] - p.centre_m[1]);
            let a = stiffness.geometry.centre_distance_m;
            // The pair model's bound: the flanks mesh at the joints' distance.
            if (dx.hypot(dy) - a).abs() > 1e-6 * a {
                return Err(scene_error(format!(
                    "mesh `{}`: links `{}` and `{}` sit {:.6} m apart, the mesh's centre distance is {a:.6} m",
                    tm.name,
                    p.link,
                    g.link,
                    dx.hypot(dy)
                )));
            }
            let ex = [dx / dx.hypot(dy), dy / dx.hypot(dy)];
            let ey = [-p.sense * ex[1], p.sense * ex[0]];
            meshes.push(TrainMeshContact {
                flanks: MeshFlanks::new(&stiffness.geometry),
                has_deviations: stiffness.has_profile_deviations(),
                edges: super::tooth_law::BreakEdges::of(&stiffness),
                table,
                backlash_m: tm.coupling.backlash_m.unwrap_or(0.0),
                axes: (ex, ey),
                sense: p.sense,
                gear_rest_m: [a, 0.0],
                stiffness,
            });
        }
        Ok(ContactTrain {
            lumped,
            meshes,
            options,
        })
    }

    /// Mesh `m`'s tooth-contact law.
    fn tooth_law(&self, m: usize) -> ToothLaw<'_> {
        let (mc, tm) = (&self.meshes[m], &self.lumped.meshes()[m]);
        ToothLaw {
            flanks: &mc.flanks,
            stiffness: &mc.stiffness,
            table: &mc.table,
            has_deviations: mc.has_deviations,
            backlash_m: mc.backlash_m,
            corner_contact: self.options.corner_contact,
            damping_n_s_per_m: tm.coupling.damping_n_s_per_m,
            friction_coefficient: 0.0,
            eccentric_offsets_m: ([0.0; 2], [0.0; 2]),
            edges: &mc.edges,
        }
    }

    /// The time step the physics needs, s: ω_max Δt ≤ 0.2 for the highest
    /// natural frequency of the linearised train (the pair model's bound,
    /// [`super::ContactModel::physics_time_step_s`]).
    pub fn physics_time_step_s(&self) -> Result<f64, ContactError> {
        let f_max = crate::lumped::modes(&self.lumped)?
            .frequencies_hz
            .iter()
            .copied()
            .fold(0.0, f64::max);
        if f_max <= 0.0 {
            return Err(ContactError::Invalid("the train has no elastic mode".into()));
        }
        Ok(0.2 / (2.0 * PI * f_max))
    }

    /// The lumped train's state [q, q̇] of a state at time t (θ relative to
    /// the nominal rotation s ρ φ(t)).
    pub fn lumped_state(&self, t: f64, s: &TrainState) -> Vec<f64> {
        let op = self.lumped.operating();
        let (phi, rate) = (op.nominal_angle_rad(t), op.nominal_speed_rad_s(t));
        let n = self.lumped.dofs();
        let mut y = vec![0.0; 2 * n];
        for (sh, x) in self.lumped.shafts().iter().zip(&s.shafts) {
            let (o, r) = (sh.first_dof, sh.sense * sh.speed_ratio);
            y[o..o + 3].copy_from_slice(&[x[0], x[1], x[2] - r * phi]);
            y[n + o..n + o + 3].copy_from_slice(&[x[3], x[4], x[5] - r * rate]);
        }
        y
    }

    /// The state of the lumped train's [q, q̇] `y` at time t.
    pub fn state_of_lumped(&self, t: f64, y: &[f64]) -> TrainState {
        let op = self.lumped.operating();
        let (phi, rate) = (op.nominal_angle_rad(t), op.nominal_speed_rad_s(t));
        let n = self.lumped.dofs();
        let shafts = self
            .lumped
            .shafts()
            .iter()
            .map(|sh| {
                let (o, r) = (sh.first_dof, sh.sense * sh.speed_ratio);
                [
                    y[o],
                    y[o + 1],
                    y[o + 2] + r * phi,
                    y[n + o],
                    y[n + o + 1],
                    y[n + o + 2] + r * rate,
                ]
            })
            .collect();
        TrainState { shafts }
    }

    /// Mesh `m`'s two bodies in its mesh frame (module notes).
    pub fn pair_state(&self, m: usize, s: &TrainState) -> PairState {
        let (mc, tm) = (&self.meshes[m], &self.lumped.meshes()[m]);
        let (ex, ey) = mc.axes;
        let to_mesh = |x: f64, y: f64| [x * ex[0] + y * ex[1], x * ey[0] + y * ey[1]];
        let (p, g) = (&s.shafts[tm.pinion_shaft], &s.shafts[tm.gear_shaft]);
        let (up, vp, ug, vg) = (
            to_mesh(p[0], p[1]),
            to_mesh(p[3], p[4]),
            to_mesh(g[0], g[1]),
            to_mesh(g[3], g[4]),
        );
        PairState {
            pinion: [up[0], up[1], mc.sense * p[2]],
            pinion_rate: [vp[0], vp[1], mc.sense * p[5]],
            gear: [mc.gear_rest_m[0] + ug[0], mc.gear_rest_m[1] + ug[1], mc.sense * g[2]],
            gear_rate: [vg[0], vg[1], mc.sense * g[5]],
            ..PairState::default()
        }
    }

    /// Tooth-contact, bearing and drive forces at time t of state `s` into
    /// `out`; `pairs` is scratch for the tested tooth pairs.
    pub fn forces(&self, t: f64, s: &TrainState, pairs: &mut [Vec<(u32, u32)>; 2], out: &mut TrainForces) {
        let shafts = self.lumped.shafts();
        out.shafts.clear();
        out.shafts.resize(shafts.len(), [0.0; 3]);
        out.meshes.resize_with(self.meshes.len(), PairForces::default);
        let y = self.lumped_state(t, s);
        for (i, f) in out.shafts.iter_mut().enumerate() {
            let [fx, fy] = self.lumped.support_force_n(i, t, &y);
            *f = [fx, fy, 0.0];
        }
        // The drive as `lumped::train`: T_in on the input, −s_L T_L on the
        // load link, the governor's regulation on the rigid mode.
        let (input, load) = self.lumped.drive_shafts();
        out.shafts[input][2] += self.lumped.operating().pinion_torque_nm;
        out.shafts[load][2] -= shafts[load].sense * self.lumped.load_torque_nm();
        if let Some(gov) = self.lumped.governor() {
            let n = self.lumped.dofs();
            let mut acc = vec![0.0; n];
            gov.apply(&y[..n], &y[n..], &mut acc);
            for (f, sh) in out.shafts.iter_mut().zip(shafts) {
                f[2] += sh.body.polar_inertia_kg_m2 * acc[sh.theta_dof()];
            }
        }
        let [drive, coast] = pairs;
        out.tested_pairs = 0;
        for (m, (mc, tm)) in self.meshes.iter().zip(self.lumped.meshes()).enumerate() {
            let ps = self.pair_state(m, s);
            let law = self.tooth_law(m);
            let (tp, tg) = law.toothing_poses(&ps);
            mc.flanks.facing_pairs(&tp, &tg, KINEMATIC_MARGIN_M, drive);
            mc.flanks.facing_coast_pairs(&tp, &tg, KINEMATIC_MARGIN_M, coast);
            out.tested_pairs += drive.len() + coast.len();
            let pf = &mut out.meshes[m];
            pf.pinion = [0.0; 3];
            pf.gear = [0.0; 3];
            pf.mesh_force_n = 0.0;
            pf.contacts.clear();
            law.tooth_forces(&ps, drive, coast, pf);
            let (ex, ey) = mc.axes;
            for (shaft, f) in [(tm.pinion_shaft, pf.pinion), (tm.gear_shaft, pf.gear)] {
                let o = &mut out.shafts[shaft];
                o[0] += f[0] * ex[0] + f[1] * ey[0];
                o[1] += f[0] * ex[1] + f[1] * ey[1];
                o[2] += mc.sense * f[2];
            }
        }
    }
}

/// The rapier world of a train: one planar body per shaft, no colliders.
struct TrainWorld {
    sets: RapierSets,
    handles: Vec<RigidBodyHandle>,
    /// Joint origins (x, y), m.
    centres: Vec<[f64; 2]>,
    /// Cumulative angles of the last read.
    angles: Vec<f64>,
}

impl TrainWorld {
    fn new(model: &ContactTrain, s: &TrainState, dt_s: f64) -> Self {
        let mut bodies = RigidBodySet::new();
        let mut handles = Vec::new();
        let mut centres = Vec::new();
        for (sh, x) in model.lumped.shafts().iter().zip(&s.shafts) {
            let c = sh.centre_m;
            let mut rb = planar_body(
                sh.body.mass_kg,
                sh.body.polar_inertia_kg_m2,
                [c[0] + x[0], c[1] + x[1], 0.0],
            );
            rb.set_rotation(Rotation::from_rotation_z(x[2]), false);
            rb.set_linvel(Vector::new(x[3], x[4], 0.0), false);
            rb.set_angvel(Vector::new(0.0, 0.0, x[5]), false);
            handles.push(bodies.insert(rb));
            centres.push(c);
        }
        TrainWorld {
            sets: RapierSets::new(integration_parameters(dt_s), bodies, ColliderSet::new()),
            handles,
            centres,
            angles: s.shafts.iter().map(|x| x[2]).collect(),
        }
    }

    fn state(&mut self) -> TrainState {
        let mut shafts = Vec::with_capacity(self.handles.len());
        for (i, &h) in self.handles.iter().enumerate() {
            let body = &self.sets.bodies[h];
            let angle = unwrapped_angle(body, 0.0, self.angles[i]);
            self.angles[i] = angle;
            let (t, v) = (body.translation(), body.linvel());
            let c = self.centres[i];
            shafts.push([t.x - c[0], t.y - c[1], angle, v.x, v.y, body.angvel().z]);
        }
        TrainState { shafts }
    }

    fn step(&mut self, forces: &[[f64; 3]]) {
        for (&h, f) in self.handles.iter().zip(forces) {
            let body = &mut self.sets.bodies[h];
            body.reset_forces(false);
            body.reset_torques(false);
            body.add_force(Vector::new(f[0], f[1], 0.0), false);
            body.add_torque(Vector::new(0.0, 0.0, f[2]), false);
        }
        self.sets.step(&());
    }
}

/// A contact run of a train: the fast recording (the lumped train's
/// channels: `train:a1`, …, `train:dte:<mesh>`, `train:mesh_force:<mesh>`, and
/// the input's `tacho`) and where the time went.
#[derive(Debug, Clone)]
pub struct ContactTrainRun {
    /// The recording, as the lumped train's `simulate` gives it.
    pub simulation: Simulation,
    /// Cost.
    pub stats: ContactStats,
}

/// Runs the train's contact model from the lumped train's static equilibrium
/// (sampling and settling as [`super::simulate_contact`]: interval-mean
/// accelerations, point samples of DTE and mesh force).
pub fn simulate_contact_train(
    model: &ContactTrain,
    opts: &ContactRunOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<ContactTrainRun, ContactError> {
    let grid = StepGrid::new(opts, model.options.time_step_s, || model.physics_time_step_s())?;
    let eq = static_equilibrium(&model.lumped, &StaticOptions::default())?;
    let mut state = model.state_of_lumped(grid.t0, &eq.state);
    let mut world = TrainWorld::new(model, &state, grid.dt);
    let shafts = model.lumped.shafts();
    // Each probe's shaft and axis.
    let probes: Vec<(String, usize, usize)> = model
        .lumped
        .probe_channels()
        .iter()
        .filter_map(|p| {
            let s = shafts
                .iter()
                .position(|s| s.lateral && (s.first_dof..s.first_dof + 2).contains(&p.dof))?;
            Some((p.channel.clone(), s, p.dof - shafts[s].first_dof))
        })
        .collect();
    let samples = grid.samples;
    let mut mean_acc = vec![vec![0.0f64; probes.len() + 1]; samples];
    let mut mesh_channels = vec![[Vec::with_capacity(samples), Vec::with_capacity(samples)]; model.meshes.len()];
    let mut input_angle = Vec::with_capacity(samples);
    let (mut pairs, mut forces) = ([Vec::new(), Vec::new()], TrainForces::default());
    let mut stats = ContactStats {
        time_step_s: grid.dt,
        ..ContactStats::default()
    };
    let (mut n_candidates, mut n_contacts) = (0usize, 0usize);
    let started = Instant::now();
    let report_every = (grid.total_steps / 100).max(1);
    let first_recorded = grid.settle_samples * grid.per_sample;
    for step in 0..grid.total_steps {
        let t = grid.t0 + step as f64 * grid.dt;
        if step > 0 {
            state = world.state();
        }
        if !state.shafts.iter().flatten().all(|v| v.is_finite()) {
            return Err(ContactError::Diverged { time_s: t });
        }
        let tf = Instant::now();
        model.forces(t, &state, &mut pairs, &mut forces);
        stats.forces_s += tf.elapsed().as_secs_f64();
        n_candidates += forces.tested_pairs;
        n_contacts += forces.meshes.iter().map(|m| m.contacts.len()).sum::<usize>();
        let i = step as f64 - first_recorded as f64;
        for (k, w) in window_shares(i, grid.per_sample, samples) {
            let m = &mut mean_acc[k];
            for (j, (_, s, axis)) in probes.iter().enumerate() {
                m[j] += w * forces.shafts[*s][*axis] / shafts[*s].body.mass_kg;
            }
            m[probes.len()] += w;
        }
        if step >= first_recorded && (step - first_recorded) % grid.per_sample == 0 {
            let y = model.lumped_state(t, &state);
            for ((dte, force), (tm, pf)) in mesh_channels
                .iter_mut()
                .map(|[a, b]| (a, b))
                .zip(model.lumped.meshes().iter().zip(&forces.meshes))
            {
                dte.push(tm.approach_m(&y));
                force.push(pf.mesh_force_n);
            }
            input_angle.push(state.shafts[model.lumped.drive_shafts().0][2]);
        }
        let tr = Instant::now();
        world.step(&forces.shafts);
        stats.rapier_s += tr.elapsed().as_secs_f64();
        if step % report_every == 0 {
            progress(step as f64 / grid.total_steps as f64);
        }
    }
    progress(1.0);
    stats.steps = grid.total_steps;
    stats.wall_s = started.elapsed().as_secs_f64();
    stats.candidates_per_step = n_candidates as f64 / grid.total_steps.max(1) as f64;
    stats.contacts_per_step = n_contacts as f64 / grid.total_steps.max(1) as f64;
    let recording = train_recording(
        model,
        opts.sample_rate_hz,
        &probes,
        &mean_acc,
        mesh_channels,
        &input_angle,
    )?;
    let end = world.state();
    Ok(ContactTrainRun {
        simulation: Simulation {
            recording,
            final_state: model.lumped_state(grid.t0 + grid.total_steps as f64 * grid.dt, &end),
            stats: SolveStats {
                steps: grid.total_steps,
                rejected: 0,
                rhs_evals: grid.total_steps,
                switches: 0,
            },
        },
        stats,
    })
}

/// The run's channels under the lumped train's names.
fn train_recording(
    model: &ContactTrain,
    fs: f64,
    probes: &[(String, usize, usize)],
    mean_acc: &[Vec<f64>],
    mesh_channels: Vec<[Vec<f64>; 2]>,
    input_angle: &[f64],
) -> Result<Recording, ContactError> {
    let op = model.lumped.operating();
    let record_error = |e: crate::record::RecordError| ContactError::Invalid(e.to_string());
    let mut rec = Recording::new(
        fs,
        RecordOperatingPoint {
            pinion_speed_rpm: Some(op.pinion_speed_rad_s * 60.0 / std::f64::consts::TAU),
            pinion_torque_nm: Some(op.pinion_torque_nm),
            ..RecordOperatingPoint::default()
        },
    )
    .map_err(record_error)?;
    let meta = |quantity: &str, unit: &str| ChannelMeta {
        quantity: Some(quantity.into()),
        unit: Some(unit.into()),
        ..ChannelMeta::default()
    };
    let covered = probes.len();
    for (j, (channel, _, _)) in probes.iter().enumerate() {
        // A window the run does not cover whole is the mean over the steps it has.
        let x = mean_acc.iter().map(|m| m[j] / m[covered]).collect();
        rec.push_channel(train_channel(channel), meta("acceleration", "m/s^2"), x)
            .map_err(record_error)?;
    }
    for (tm, [dte, force]) in model.lumped.meshes().iter().zip(mesh_channels) {
        rec.push_channel(train_dte_channel(&tm.name), meta("dte", "m"), dte)
            .map_err(record_error)?;
        rec.push_channel(train_mesh_force_channel(&tm.name), meta("force", "N"), force)
            .map_err(record_error)?;
    }
    let tacho = ChannelMeta {
        quantity: Some(crate::record::TACHO_QUANTITY.into()),
        shaft: model.lumped.shaft_links().first().cloned(),
        pulses_per_rev: Some(1),
        ..ChannelMeta::default()
    };
    rec.push_channel("tacho", tacho, tacho_pulses(input_angle, op.pinion_speed_rad_s / fs))
        .map_err(record_error)?;
    Ok(rec)
}

/// Named channels of a scene's probes (channel name, samples).
pub type SceneChannels = Vec<(String, Vec<f64>)>;

/// The scene's accelerometer, DTE and mesh-force channels of the train's
/// contact model at t_k = k / f_s, k < `samples`, after `settle_s` of
/// settling: run at 8 × f_s and decimated through the anti-aliasing filter,
/// as [`crate::lumped::simulate_train_channels`] gives the lumped train's.
pub fn simulate_contact_train_channels(
    model: &ContactTrain,
    rig: &Rig,
    samples: usize,
    sample_rate_hz: f64,
    settle_s: f64,
) -> Result<(SceneChannels, ContactStats), ContactError> {
    let oversample = crate::app::simulate::OVERSAMPLE;
    let opts = ContactRunOptions {
        settle_s,
        motion_rate_hz: 0.0,
        ..ContactRunOptions::new(samples as f64 / sample_rate_hz, sample_rate_hz * oversample as f64)
    };
    let run = simulate_contact_train(model, &opts, &mut |_| {})?;
    let channels = model.lumped.scene_channels(&run.simulation.recording, rig, samples)?;
    Ok((channels, run.stats))
}
