//! The multi-mesh planar lateral–torsional train: any number of rigid shafts
//! and meshes, each shaft with q = (x, y, θ) in the scene frame, on linear
//! or Hertzian bearings to ground; motor and load rotors on torsional
//! couplings add one θ each. It is lumped6 ([`super::lumped6`]) assembled mesh by mesh, and
//! reduces to it for one pair (tests/lumped_train.rs).
//!
//! Frames and coordinates. Every shaft's centre sits at its joint chain's
//! origin (x, y of the scene; the axial z and the probes' and bearings'
//! positions are ignored: the model is planar). x, y are the centre's
//! displacements along the scene's x, y; θ its rotation counter-clockwise
//! about the scene's +z. Bearings act in the scene's x, y (their K, C enter
//! unrotated; several on one link add), and so do the accelerometers.
//! Hertzian ball bearings (`ball_bearing`) act by their law, their balls'
//! angles from the scene's x and their cages turned by the shaft's scene
//! angle s ρ φ + θ; they are linearised (tangent stiffness) under the mean
//! mesh forces F_m = T_in/(ρ_p r_bp) for the modes and the statics' start.
//!
//! Senses (derived). The input shaft turns +θ (s = +1). A mesh reverses the
//! sense and scales the speed by z_p/z_g, a coupling keeps both: shaft i
//! turns with sense s_i = ±1 at the nominal angle Φ_i(t) = s_i ρ_i φ(t), with
//! φ(t) the input's nominal angle (Ω t, or a [`SpeedSchedule`]'s) and
//! ρ_i = Π z_p/z_g along the train ([`LumpedTrain::shaft_speed_ratio`] is
//! s_i ρ_i). Each mesh's pinion must be its driving gear (the side nearer
//! the input).
//!
//! A mesh in its local frame is lumped6's ([`super::mesh_force`] module
//! notes): local ẑ = s_p ẑ_scene, so that the pinion turns positive; x̂, ŷ
//! right-handed about it; the line of centres pinion → gear is
//! c = cos α_w x̂ + sin α_w ŷ; the pinion's base tangent point T₁ lies at
//! +r_bp x̂ from its centre, the gear's T₂ at −r_bg x̂ from its own; the normal
//! force F pushes the gear by +F ŷ and the pinion by −F ŷ. In the scene
//! frame c comes from the joint origins and ŷ = R(s_p (90° − α_w)) c (a
//! rotation about the scene's z; c at angle α_w from x̂ turned by 90° − α_w
//! about local ẑ is ŷ), x̂ = R(−s_p 90°) ŷ. Local angles are s_p times scene
//! angles (for both gears of the mesh), so lumped6's approach
//! δ = y_p + r_bp θ_p − y_g + r_bg θ_g (seed 000 §1) reads
//! ```text
//! δ = g·q,   g = ( ŷ on (x_p, y_p),  s_p r_bp on θ_p,  −ŷ on (x_g, y_g),  s_p r_bg on θ_g )
//! ```
//! — s_p r_bg = −s_g r_bg on θ_g, which keeps δ = 0 under the nominal rolling
//! Φ̇_p r_bp s_p + Φ̇_g r_bg s_p = ρ_p Ω (r_bp − r_bg z_p/z_g) = 0 (the issue's
//! "s_g r_bg" would double it instead of cancelling it). By virtual work the
//! mesh's generalised force is Q = −F g: −F ŷ on the pinion's centre, +F ŷ on
//! the gear's, the torques −s_p r_bp F and −s_p r_bg F (lumped6's −R_b F about
//! local ẑ). The TVMS ([`MeshCoupling`], built as lumped6's by
//! `from_rig::mesh_element`: faults, damping c_m = 2ζ√(k̄ m_e) with the pair's
//! links' m_e, backlash) is read at the pinion's local angle
//! s_p (Φ_p + θ_p) = ρ_p φ(t) + s_p θ_p; tooth 0 of every pinion is on the
//! pitch point at φ = 0, as in lumped6 (pinion angle Ω t + θ_p).
//!
//! Drive. The input torque T_in acts on the drive's input link in +θ; the
//! load torque T_L on its load link against its rotation, −s_L T_L. The
//! rigid mode r (θ_i = s_i ρ_i, no translation, g·r = 0 for every mesh)
//! receives T_in − ρ_L T_L, so T_L = T_in/ρ_L balances it: the scene's load
//! torque must agree within 1 % and the model uses T_in/ρ_L (as lumped6
//! re-derives T_g). A [`SpeedGovernor`] holds r at the nominal rotation.
//!
//! Contact switches of several meshes: each mesh's switching phase p_m
//! ([`MeshCoupling::switch_phase`]) jumps its mode at integers; the train's
//! phase P = Σ ⌊p_m⌋ + max_m frac(p_m) passes the integer N + 1 exactly when
//! the first mesh switches (monotone, one mode per switch; it jumps in value,
//! which the integrators' bisection does not mind), so its mode N = Σ ⌊p_m⌋
//! counts the switches of all meshes. A mode held while the state lies on
//! the other side of a switch is decoded from the state's modes: a surplus
//! goes to the mesh nearest its next switch (the integrator has stepped onto
//! it from just before), a deficit to the mesh nearest its last one. One
//! mesh: P = p, lumped6's phase.
//!
//! Limits (refused with the element's name): friction on a mesh, bearings
//! on housings, a mesh whose pinion is driven, a gear link without bearings,
//! joints with a rotation (rpy), meshes not connected to the drive's input,
//! more than [`MAX_TRAIN_MESHES`] meshes. Nominal mesh geometry only, no
//! mass unbalance. Bearings on a rotor (a link with no gear) are ignored: it
//! has only its rotation.

use nalgebra::{DMatrix, DVector, Matrix2};

use super::ball_bearing::{deflection_under, set_force_n, set_tangent_n_per_m, BallBearing};
use super::governor::SpeedGovernor;
use super::mesh_force::{Approach, ApproachParts, MeshCoupling, MeshLoad};
use super::{GearBody, LumpedError, LumpedModel, OperatingPoint, Probes, RadialSupport, TorsionalCoupling};
use crate::solve::OdeSystem;

pub use super::train_from_rig::simulate_train_channels;

/// Most meshes of one train (the mode decoding keeps them on the stack).
pub const MAX_TRAIN_MESHES: usize = 16;

/// A rigid shaft of the train (or a rotor: a link with no gear, on a coupling).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainShaft {
    /// The scene link.
    pub link: String,
    /// Whether it has (x, y, θ) (a gear's link) or θ alone (a rotor).
    pub lateral: bool,
    /// Index of its first coordinate in q.
    pub first_dof: usize,
    /// Centre (x, y) in the scene frame, m.
    pub centre_m: [f64; 2],
    /// Mass (kg) and polar inertia (kg·m², rotor inertias on the link included).
    pub body: GearBody,
    /// Its bearings to ground summed, scene frame (none for a rotor): the
    /// linear springs and all the dampers.
    pub support: RadialSupport,
    /// Its Hertzian ball bearings to ground, beside `support` (balls' angles
    /// from the scene's x; default none).
    pub ball_bearings: Vec<BallBearing>,
    /// Sense of rotation s = ±1 about the scene's +z.
    pub sense: f64,
    /// Nominal speed over the input's, ρ = Π z_p/z_g > 0.
    pub speed_ratio: f64,
}

impl TrainShaft {
    /// Index of θ in q.
    pub fn theta_dof(&self) -> usize {
        if self.lateral {
            self.first_dof + 2
        } else {
            self.first_dof
        }
    }
}

/// A shaft's ball bearings linearised: the static deflection (x, y) of its
/// centre, m, and their tangent stiffness there, N/m.
pub type BallStatic = ([f64; 2], Matrix2<f64>);

/// A mesh of the train: lumped6's mesh element placed in the scene frame.
#[derive(Debug, Clone)]
pub struct TrainMesh {
    /// Scene mesh name.
    pub name: String,
    /// The mesh element (TVMS, damping, backlash).
    pub coupling: MeshCoupling,
    /// Index of the pinion's shaft in [`LumpedTrain::shafts`].
    pub pinion_shaft: usize,
    /// Index of the gear's shaft.
    pub gear_shaft: usize,
    /// ŷ, the line of action (positive: the force on the gear), scene frame.
    pub line_of_action: [f64; 2],
    /// x̂, from the pinion's centre towards its base tangent point, scene frame.
    pub across: [f64; 2],
    /// δ = Σ g_k q_k: (coordinate, g_k), see the module notes.
    pub approach_gradient: [(usize, f64); 6],
    /// Sense of the pinion's shaft s_p.
    pub pinion_sense: f64,
    /// Speed ratio of the pinion's shaft ρ_p.
    pub pinion_speed_ratio: f64,
}

impl TrainMesh {
    /// Flank approach δ = g·q (m) and its rate g·q̇ (m/s).
    #[inline]
    pub fn approach(&self, q: &[f64], v: &[f64]) -> Approach {
        let (mut d, mut r) = (0.0, 0.0);
        for &(i, g) in &self.approach_gradient {
            d += g * q[i];
            r += g * v[i];
        }
        let g = &self.approach_gradient;
        let (p, gear) = (g[0].0, g[3].0);
        Approach {
            parts: Some(ApproachParts {
                rolling_m: g[2].1 * q[g[2].0] + g[5].1 * q[g[5].0],
                across_m: self.across[0] * (q[p] - q[gear]) + self.across[1] * (q[p + 1] - q[gear + 1]),
            }),
            ..Approach::planar(d, r)
        }
    }

    /// Flank approach δ = g·q, m.
    #[inline]
    pub fn approach_m(&self, q: &[f64]) -> f64 {
        self.approach_gradient.iter().map(|&(i, g)| g * q[i]).sum()
    }

    /// The pinion's local angle ρ_p φ + s_p θ_p at the input's nominal angle φ, rad.
    #[inline]
    pub fn pinion_angle_rad(&self, input_angle_rad: f64, q: &[f64]) -> f64 {
        let theta = self.approach_gradient[2].0;
        self.pinion_speed_ratio * input_angle_rad + self.pinion_sense * q[theta]
    }
}

/// A torsional coupling between two θ coordinates of the train.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrainCoupling {
    /// θ index of one end.
    pub from_dof: usize,
    /// θ index of the other.
    pub to_dof: usize,
    /// Stiffness and damping.
    pub coupling: TorsionalCoupling,
}

/// An accelerometer channel: a shaft centre's acceleration along a scene axis.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainProbe {
    /// The scene's channel name (`a1`).
    pub channel: String,
    /// The coordinate (x or y of a shaft) whose acceleration it reads.
    pub dof: usize,
}

/// The train model: shafts, meshes, couplings and the drive.
#[derive(Debug, Clone)]
pub struct LumpedTrain {
    shafts: Vec<TrainShaft>,
    meshes: Vec<TrainMesh>,
    couplings: Vec<TrainCoupling>,
    /// Input speed Ω (rad/s) and torque T_in (N·m), schedule, governor bandwidth.
    operating: OperatingPoint,
    /// T_L = T_in/ρ_L, N·m.
    load_torque_nm: f64,
    /// Shaft indices of the drive's input and load links.
    input_shaft: usize,
    load_shaft: usize,
    probes: Vec<TrainProbe>,
    /// Each shaft's ball bearings' static deflection and tangent stiffness
    /// under the mean mesh forces (zero without).
    ball_static: Vec<BallStatic>,
    governor: Option<SpeedGovernor>,
    inverse_mass: Vec<f64>,
    dofs: usize,
}

/// Prefix of the fast recording's channels that carry the scene's probe
/// channels (`train:a1`), the meshes' DTE (`train:dte:stage1`) and force
/// (`train:mesh_force:stage1`).
pub const TRAIN_CHANNEL_PREFIX: &str = "train:";

/// The simulation's channel that holds the scene channel `channel`.
pub fn train_channel(channel: &str) -> String {
    format!("{TRAIN_CHANNEL_PREFIX}{channel}")
}

/// The simulation's DTE channel of mesh `mesh`, m.
pub fn train_dte_channel(mesh: &str) -> String {
    format!("{TRAIN_CHANNEL_PREFIX}dte:{mesh}")
}

/// The simulation's normal-force channel of mesh `mesh`, N.
pub fn train_mesh_force_channel(mesh: &str) -> String {
    format!("{TRAIN_CHANNEL_PREFIX}mesh_force:{mesh}")
}

impl LumpedTrain {
    /// Switches every mesh's tip-corner contact beyond the path of contact
    /// ([`MeshCoupling::set_corner_contact`]; default on).
    pub fn set_corner_contact(&mut self, on: bool) {
        for m in &mut self.meshes {
            m.coupling.set_corner_contact(on);
        }
    }

    /// Assembles the model from its parts (`from_rig` reads them from a
    /// scene): the load torque `load_torque_nm` acts against the load shaft's
    /// rotation, the input torque of `operating` on the input shaft.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        shafts: Vec<TrainShaft>,
        meshes: Vec<TrainMesh>,
        couplings: Vec<TrainCoupling>,
        operating: OperatingPoint,
        load_torque_nm: f64,
        (input_shaft, load_shaft): (usize, usize),
        probes: Vec<TrainProbe>,
    ) -> Result<Self, LumpedError> {
        operating.check()?;
        if meshes.is_empty() || meshes.len() > MAX_TRAIN_MESHES {
            return Err(LumpedError::Invalid(format!(
                "a train has 1 to {MAX_TRAIN_MESHES} meshes, got {}",
                meshes.len()
            )));
        }
        let dofs = shafts.last().map_or(0, |s| s.theta_dof() + 1);
        let in_range = |i: usize| i < dofs;
        let bad_mesh = meshes
            .iter()
            .any(|m| m.approach_gradient.iter().any(|(i, _)| !in_range(*i)));
        let bad_coupling = couplings.iter().any(|c| !in_range(c.from_dof) || !in_range(c.to_dof));
        if bad_mesh
            || bad_coupling
            || probes.iter().any(|p| !in_range(p.dof))
            || input_shaft >= shafts.len()
            || load_shaft >= shafts.len()
        {
            return Err(LumpedError::Invalid(
                "train element refers to a missing coordinate".into(),
            ));
        }
        for s in &shafts {
            if s.lateral {
                s.body.check(&s.link)?;
            } else {
                super::positive(&format!("`{}` polar inertia", s.link), s.body.polar_inertia_kg_m2)?;
            }
            s.support.check(&format!("support of `{}`", s.link))?;
        }
        for c in &couplings {
            c.coupling.check("coupling")?;
        }
        let mut model = LumpedTrain {
            shafts,
            meshes,
            couplings,
            operating,
            load_torque_nm,
            input_shaft,
            load_shaft,
            probes,
            ball_static: Vec::new(),
            governor: None,
            inverse_mass: Vec::new(),
            dofs,
        };
        model.ball_static = model.linearised_ball_bearings()?;
        let mass = LumpedModel::mass_matrix(&model);
        model.inverse_mass = mass.diagonal().iter().map(|m| 1.0 / m).collect();
        model.governor = SpeedGovernor::new(&model.rigid_mode(), &mass, model.operating.speed_control_hz);
        Ok(model)
    }

    /// The shafts (and rotors), in coordinate order.
    pub fn shafts(&self) -> &[TrainShaft] {
        &self.shafts
    }

    /// The meshes, in the scene's order.
    pub fn meshes(&self) -> &[TrainMesh] {
        &self.meshes
    }

    /// The links of the shafts (and rotors), in coordinate order.
    pub fn shaft_links(&self) -> Vec<String> {
        self.shafts.iter().map(|s| s.link.clone()).collect()
    }

    /// Nominal speed of `link`'s shaft over the input's, signed by its sense
    /// (s ρ: −0.4 for the intermediate shaft of a 32 → 80 first stage).
    pub fn shaft_speed_ratio(&self, link: &str) -> Option<f64> {
        self.shafts
            .iter()
            .find(|s| s.link == link)
            .map(|s| s.sense * s.speed_ratio)
    }

    /// The scene's accelerometer channels this model gives.
    pub fn probe_channels(&self) -> &[TrainProbe] {
        &self.probes
    }

    /// The speed regulation of the rigid mode (None without one).
    pub fn governor(&self) -> Option<&SpeedGovernor> {
        self.governor.as_ref()
    }

    /// Shaft indices of the drive's input and load links.
    pub fn drive_shafts(&self) -> (usize, usize) {
        (self.input_shaft, self.load_shaft)
    }

    /// The load torque T_L = T_in/ρ_L on the load link, N·m.
    pub fn load_torque_nm(&self) -> f64 {
        self.load_torque_nm
    }

    /// Follows the nominal input angle of `schedule` instead of Ω t (see [`super::SpeedSchedule`]).
    pub fn set_speed_schedule(&mut self, schedule: super::SpeedSchedule) {
        self.operating.schedule = schedule;
    }

    /// The mean mesh forces' load on each shaft's bearings, N (scene frame):
    /// F_m = T_in/(ρ_p r_bp) (the torque reaching mesh m's pinion over its
    /// base radius, no friction), −F_m ŷ on the pinion's shaft, +F_m ŷ on the gear's.
    pub fn static_bearing_loads_n(&self) -> Vec<[f64; 2]> {
        let mut load = vec![[0.0; 2]; self.shafts.len()];
        for m in &self.meshes {
            let f = self.operating.pinion_torque_nm / (m.pinion_speed_ratio * m.coupling.pinion_base_radius_m);
            for (shaft, sign) in [(m.pinion_shaft, -1.0), (m.gear_shaft, 1.0)] {
                load[shaft][0] += sign * f * m.line_of_action[0];
                load[shaft][1] += sign * f * m.line_of_action[1];
            }
        }
        load
    }

    /// The ball bearings' static deflection and tangent stiffness of each
    /// shaft under [`Self::static_bearing_loads_n`], cages at 0 (as
    /// `Lumped6::set_ball_bearings`); refused where a shaft's support would
    /// have no stiffness there.
    fn linearised_ball_bearings(&self) -> Result<Vec<BallStatic>, LumpedError> {
        let loads = self.static_bearing_loads_n();
        let mut out = vec![([0.0; 2], Matrix2::zeros()); self.shafts.len()];
        for ((s, load), o) in self.shafts.iter().zip(loads).zip(&mut out) {
            let balls = &s.ball_bearings;
            if balls.is_empty() {
                continue;
            }
            let names = balls
                .iter()
                .map(|b| format!("`{}`", b.name))
                .collect::<Vec<_>>()
                .join(", ");
            let linear = s.support.stiffness_matrix();
            let u = deflection_under(balls, &linear, load, 0.0).ok_or_else(|| {
                LumpedError::Invalid(format!(
                    "bearing(s) {names}: no static deflection under the load {load:?} N"
                ))
            })?;
            let kt = set_tangent_n_per_m(balls, u, 0.0);
            let total = linear + kt;
            if !(total.determinant() > 0.0 && total.trace() > 0.0) {
                return Err(LumpedError::Invalid(format!(
                    "bearing(s) {names} of `{}`: no stiffness to linearise at under the load {load:?} N \
                     (a Hertzian bearing needs a load; tangent stiffness {kt:?} N/m)",
                    s.link
                )));
            }
            *o = (u, kt);
        }
        Ok(out)
    }

    /// The ball bearings' static deflection of shaft `s` (m) and their tangent
    /// stiffness there (N/m), where they are linearised (zero without).
    pub fn ball_static(&self, s: usize) -> BallStatic {
        self.ball_static[s]
    }

    /// The rigid mode: θ_i = s_i ρ_i.
    fn rigid_mode(&self) -> DVector<f64> {
        let mut r = DVector::zeros(self.dofs);
        for s in &self.shafts {
            r[s.theta_dof()] = s.sense * s.speed_ratio;
        }
        r
    }

    /// Mesh `m`'s resultant at (t, y), its contact state found from y.
    pub fn mesh_load(&self, m: usize, t: f64, y: &[f64]) -> MeshLoad {
        let mesh = &self.meshes[m];
        let (q, v) = y.split_at(self.dofs);
        let angle = mesh.pinion_angle_rad(self.operating.nominal_angle_rad(t), q);
        mesh.coupling
            .load(angle, mesh.coupling.mode_at(angle), &mesh.approach(q, &v[..self.dofs]))
    }

    /// The bearings' force on shaft `s`'s centre at (t, y), N (scene frame; 0 for a rotor).
    pub fn support_force_n(&self, s: usize, t: f64, y: &[f64]) -> [f64; 2] {
        let sh = &self.shafts[s];
        if !sh.lateral {
            return [0.0; 2];
        }
        let (o, n) = (sh.first_dof, self.dofs);
        let angle = self.shaft_angle_rad(s, t, y);
        self.bearing_force_n(sh, angle, [y[o], y[o + 1]], [y[n + o], y[n + o + 1]])
    }

    /// Shaft `s`'s angle in the scene frame at (t, y), s ρ φ(t) + θ, rad
    /// (which turns its ball bearings' cages).
    #[inline]
    pub fn shaft_angle_rad(&self, s: usize, t: f64, y: &[f64]) -> f64 {
        let sh = &self.shafts[s];
        sh.sense * sh.speed_ratio * self.operating.nominal_angle_rad(t) + y[sh.theta_dof()]
    }

    /// The bearings' force on a shaft's centre at displacement `u` (m) and
    /// velocity `v` (m/s), its angle `angle_rad`: linear springs and dampers
    /// plus the ball bearings' law, N.
    #[inline]
    fn bearing_force_n(&self, sh: &TrainShaft, angle_rad: f64, u: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        let f = sh.support.force_n(u, v);
        if sh.ball_bearings.is_empty() {
            return f;
        }
        let fb = set_force_n(&sh.ball_bearings, u, angle_rad);
        [f[0] + fb[0], f[1] + fb[1]]
    }

    /// Each mesh's mode and pinion angle at (t, q); with `held`, the train's
    /// mode to hold (see the module notes), else the contact state of q.
    #[inline]
    fn mesh_modes(
        &self,
        t: f64,
        q: &[f64],
        held: Option<i64>,
        modes: &mut [i64; MAX_TRAIN_MESHES],
        angles: &mut [f64; MAX_TRAIN_MESHES],
    ) {
        let phi = self.operating.nominal_angle_rad(t);
        let mut frac = [f64::NAN; MAX_TRAIN_MESHES];
        let mut sum = 0;
        for (i, m) in self.meshes.iter().enumerate() {
            angles[i] = m.pinion_angle_rad(phi, q);
            modes[i] = match m.coupling.switch_phase(angles[i]) {
                Some(p) => {
                    let f = p.floor();
                    frac[i] = p - f;
                    f as i64
                }
                None => 0,
            };
            sum += modes[i];
        }
        let Some(mode) = held else { return };
        let n = self.meshes.len();
        for _ in 0..(mode - sum).abs().min(n as i64) {
            // Surplus: the mesh nearest its next switch has passed it; deficit: the one nearest its last.
            let up = mode > sum;
            let pick = (0..n).filter(|&i| !frac[i].is_nan()).max_by(|&a, &b| {
                let o = frac[a].total_cmp(&frac[b]);
                if up {
                    o
                } else {
                    o.reverse()
                }
            });
            let Some(i) = pick else { return };
            let step = if up { 1 } else { -1 };
            modes[i] += step;
            frac[i] -= step as f64;
            sum += step;
        }
    }

    fn accelerations(&self, t: f64, y: &[f64], held: Option<i64>, acc: &mut [f64]) {
        let n = self.dofs;
        let (q, v) = y.split_at(n);
        acc.fill(0.0);
        acc[self.shafts[self.input_shaft].theta_dof()] += self.operating.pinion_torque_nm;
        let load = &self.shafts[self.load_shaft];
        acc[load.theta_dof()] -= load.sense * self.load_torque_nm;
        let phi = self.operating.nominal_angle_rad(t);
        for s in self.shafts.iter().filter(|s| s.lateral) {
            let o = s.first_dof;
            let angle = s.sense * s.speed_ratio * phi + q[o + 2];
            let f = self.bearing_force_n(s, angle, [q[o], q[o + 1]], [v[o], v[o + 1]]);
            acc[o] += f[0];
            acc[o + 1] += f[1];
        }
        for c in &self.couplings {
            let (a, b) = (c.from_dof, c.to_dof);
            let tau = c.coupling.stiffness_nm_per_rad * (q[a] - q[b]) + c.coupling.damping_nm_s_per_rad * (v[a] - v[b]);
            acc[a] -= tau;
            acc[b] += tau;
        }
        let (mut modes, mut angles) = ([0; MAX_TRAIN_MESHES], [0.0; MAX_TRAIN_MESHES]);
        self.mesh_modes(t, q, held, &mut modes, &mut angles);
        for (i, m) in self.meshes.iter().enumerate() {
            let load = m.coupling.load(angles[i], modes[i], &m.approach(q, v));
            for &(k, g) in &m.approach_gradient {
                acc[k] -= load.normal_n * g;
            }
            // The corner contacts' push across the line of action and their levers
            // (`corner_contact`), in the mesh frame's θ sense s_p.
            let g = &m.approach_gradient;
            let (p, gear) = (g[0].0, g[3].0);
            for axis in 0..2 {
                acc[p + axis] += load.corner_across_n * m.across[axis];
                acc[gear + axis] -= load.corner_across_n * m.across[axis];
            }
            acc[g[2].0] += m.pinion_sense * load.corner_torque_pinion_nm;
            acc[g[5].0] += m.pinion_sense * load.corner_torque_gear_nm;
        }
        for (a, w) in acc.iter_mut().zip(&self.inverse_mass) {
            *a *= w;
        }
        if let Some(g) = &self.governor {
            g.apply(q, v, acc);
        }
    }
}

/// The train's switching phase from its meshes' phases (module notes):
/// Σ ⌊p_m⌋ + max frac(p_m); None without switches.
pub fn combined_switch_phase(phases: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let mut out: Option<(f64, f64)> = None;
    for p in phases.flatten() {
        let f = p.floor();
        let (sum, max) = out.unwrap_or((0.0, 0.0));
        out = Some((sum + f, max.max(p - f)));
    }
    out.map(|(sum, max)| sum + max)
}

impl OdeSystem for LumpedTrain {
    fn dim(&self) -> usize {
        2 * self.dofs
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (dq, acc) = dy.split_at_mut(self.dofs);
        dq.copy_from_slice(&y[self.dofs..]);
        self.accelerations(t, y, None, acc);
    }

    fn switch_phase(&self, t: f64, y: &[f64]) -> Option<f64> {
        let phi = self.operating.nominal_angle_rad(t);
        combined_switch_phase(
            self.meshes
                .iter()
                .map(|m| m.coupling.switch_phase(m.pinion_angle_rad(phi, y))),
        )
    }

    fn rhs_in_mode(&self, t: f64, y: &[f64], mode: i64, dy: &mut [f64]) {
        let (dq, acc) = dy.split_at_mut(self.dofs);
        dq.copy_from_slice(&y[self.dofs..]);
        self.accelerations(t, y, Some(mode), acc);
    }
}

impl LumpedModel for LumpedTrain {
    fn dof_names(&self) -> Vec<String> {
        let mut names = Vec::with_capacity(self.dofs);
        for s in &self.shafts {
            if s.lateral {
                names.push(format!("x_{}", s.link));
                names.push(format!("y_{}", s.link));
            }
            names.push(format!("theta_{}", s.link));
        }
        names
    }

    fn mass_matrix(&self) -> DMatrix<f64> {
        let mut m = DVector::zeros(self.dofs);
        for s in &self.shafts {
            if s.lateral {
                m[s.first_dof] = s.body.mass_kg;
                m[s.first_dof + 1] = s.body.mass_kg;
            }
            m[s.theta_dof()] = s.body.polar_inertia_kg_m2;
        }
        DMatrix::from_diagonal(&m)
    }

    fn linear_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.dofs;
        let (mut k, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        for (s, (_, kt)) in self.shafts.iter().zip(&self.ball_static).filter(|(s, _)| s.lateral) {
            let (ks, cs) = (s.support.stiffness_matrix() + kt, s.support.damping_matrix());
            for (i, j) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                k[(s.first_dof + i, s.first_dof + j)] += ks[(i, j)];
                c[(s.first_dof + i, s.first_dof + j)] += cs[(i, j)];
            }
        }
        for cp in &self.couplings {
            let (kt, ct) = (cp.coupling.stiffness_nm_per_rad, cp.coupling.damping_nm_s_per_rad);
            for (i, j, sign) in [
                (cp.from_dof, cp.from_dof, 1.0),
                (cp.to_dof, cp.to_dof, 1.0),
                (cp.from_dof, cp.to_dof, -1.0),
                (cp.to_dof, cp.from_dof, -1.0),
            ] {
                k[(i, j)] += sign * kt;
                c[(i, j)] += sign * ct;
            }
        }
        // δ = g·q: each mesh adds k̄ g gᵀ and c_m g gᵀ.
        for m in &self.meshes {
            for &(i, gi) in &m.approach_gradient {
                for &(j, gj) in &m.approach_gradient {
                    k[(i, j)] += m.coupling.mean_stiffness_n_per_m * gi * gj;
                    c[(i, j)] += m.coupling.damping_n_s_per_m * gi * gj;
                }
            }
        }
        (k, c)
    }

    fn external_force(&self) -> DVector<f64> {
        let mut f = DVector::zeros(self.dofs);
        f[self.shafts[self.input_shaft].theta_dof()] += self.operating.pinion_torque_nm;
        let load = &self.shafts[self.load_shaft];
        f[load.theta_dof()] -= load.sense * self.load_torque_nm;
        f
    }

    fn rigid_modes(&self) -> Vec<DVector<f64>> {
        vec![self.rigid_mode()]
    }

    /// The first mesh.
    fn mesh(&self) -> &MeshCoupling {
        &self.meshes[0].coupling
    }

    fn operating(&self) -> &OperatingPoint {
        &self.operating
    }

    /// The first mesh's: its pinion centre's acceleration in the mesh's local
    /// frame (x̂ across the line of action, ŷ along it), δ, F, pinion angle.
    fn probes(&self, t: f64, y: &[f64], dy: &[f64]) -> Probes {
        let m = &self.meshes[0];
        let o = self.shafts[m.pinion_shaft].first_dof;
        let (ax, ay) = (dy[self.dofs + o], dy[self.dofs + o + 1]);
        let q = &y[..self.dofs];
        Probes {
            pinion_acc_x: ax * m.across[0] + ay * m.across[1],
            pinion_acc_y: ax * m.line_of_action[0] + ay * m.line_of_action[1],
            dte_m: m.approach_m(q),
            mesh_force_n: self.mesh_load(0, t, y).normal_n,
            pinion_angle_rad: m.pinion_angle_rad(self.operating.nominal_angle_rad(t), q),
        }
    }

    /// The scene's accelerometer channels (`train:a1`, …), then each mesh's
    /// DTE and normal force.
    fn extra_channels(&self) -> Vec<(String, String, String)> {
        let mut out: Vec<(String, String, String)> = self
            .probes
            .iter()
            .map(|p| (train_channel(&p.channel), "acceleration".into(), "m/s^2".into()))
            .collect();
        for m in &self.meshes {
            out.push((train_dte_channel(&m.name), "dte".into(), "m".into()));
            out.push((train_mesh_force_channel(&m.name), "force".into(), "N".into()));
        }
        out
    }

    fn extra_probes(&self, t: f64, y: &[f64], dy: &[f64], out: &mut Vec<f64>) {
        out.extend(self.probes.iter().map(|p| dy[self.dofs + p.dof]));
        let q = &y[..self.dofs];
        for (i, m) in self.meshes.iter().enumerate() {
            out.push(m.approach_m(q));
            out.push(self.mesh_load(i, t, y).normal_n);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::combined_switch_phase;

    /// The train's phase counts every mesh's switches: its integer part is
    /// the sum of the meshes' modes, and it passes the next integer when the
    /// first mesh does.
    #[test]
    fn combined_phase_counts_the_switches_of_all_meshes() {
        let p = |a: f64, b: f64| combined_switch_phase([Some(a), Some(b)].into_iter()).unwrap();
        assert!((p(3.25, 7.5) - 10.5).abs() < 1e-12);
        // Just before and after mesh b's switch at 8: the count goes 10 → 11.
        assert!(p(3.4, 7.999) < 11.0 && p(3.4, 8.001) >= 11.0);
        // One mesh: its own phase.
        let one = |ps: &[Option<f64>]| combined_switch_phase(ps.iter().copied());
        assert!(one(&[Some(2.5)]).is_some_and(|v| (v - 2.5).abs() < 1e-15));
        assert!(one(&[None, Some(1.25)]).is_some_and(|v| (v - 1.25).abs() < 1e-15));
        assert!(one(&[None]).is_none());
    }
}
