//! The contact model's description, built once from a [`Rig`]: bodies, supports,
//! drive, the mesh's flanks and its stiffness tables, and the forces of one
//! instant.
//!
//! "Identical parameters" with the lumped models is by construction: the
//! masses, inertias, supports, mesh damping, friction, backlash, drive and speed
//! regulation are those that [`Lumped6::from_rig`] takes from the scene, and the
//! tooth-pair stiffness is the same pair-resolved TVMS table (`PairTable`) the
//! lumped models sum. What differs is where and whether the teeth touch: the
//! contact model finds every contact from the exact flanks of the bodies'
//! current poses ([`super::flank`]) instead of from the nominal pinion angle.
//!
//! Forces of one instant (all in the mesh frame: origin at the pinion's link
//! origin, x along the line of centres, z along the shafts):
//! - tooth contact, per overlapping tooth pair i with overlap p_i > 0:
//!   F_i = k_i p_i + c_m ṗ_i k_i / Σ_contacts k, cut at zero (a contact does not
//!   pull), along the contact normal at the contact point; k_i the single-pair
//!   stiffness of that pair at that roll length (faults included), c_m the mesh
//!   damping of the rig A sheet (ζ of 2√(k̄ m_e)), shared as the lumped models
//!   share it; friction μ F_i against the sliding velocity, regularised as
//!   tanh(v / v₀) with v₀ = 1 mm/s (sliding speeds are ~1 m/s away from the
//!   pitch point, where the lumped models reverse the friction);
//! - bearings: −K (c − c₀) − C ċ at each gear centre, K and C the coupled 2×2
//!   of the scene in the line-of-action frame (the lumped models' convention:
//!   the scene's x is across the LOA, y along it; the displacement is rotated
//!   into that frame and the force back), or a Hertzian ball bearing's force with its
//!   linear dampers — the lumped model's `Lumped6::support_force_n`, one
//!   implementation (`lumped::ball_bearing`), the cage turning with the body;
//! - drive: the input torque on the pinion, the balanced load torque on the
//!   gear, both +z (against the gear's rotation), and the speed regulation of
//!   the lumped models on the rigid rotation (`SpeedGovernor`).
//!
//! With a drive train ([`DriveTrain`]: the scene's drive on a motor and a load
//! link, each on a torsional coupling to its gear's link) the parameters are
//! those of [`Lumped8::from_rig`] instead, and the drive acts as in the 8-DOF
//! model (seed 002's models 2–3): the input torque T_p on the motor rotor, the
//! balanced load torque on the load rotor, the coupling torques
//! τ_1 = k_1 (θ_m − θ_p) + c_1 (θ̇_m − θ̇_p) on the pinion (−τ_1 on the motor) and
//! τ_2 = k_2 (θ_l − θ_g) + c_2 (θ̇_l − θ̇_g) on the gear (−τ_2 on the load), and
//! the 8-DOF model's speed regulation on the rigid rotation of all four.

use std::f64::consts::PI;

use super::flank::{FlankContact, FlankSide, MeshFlanks, Pose2};
pub(crate) use super::tooth_law::ToothLaw;
use super::ContactError;
use crate::lumped::ball_bearing::{deflection_under, set_force_n, set_tangent_n_per_m, static_bearing_load_n};
use crate::lumped::pair_table::PairTable;
use crate::lumped::{BallBearing, Lumped6, Lumped8, RadialSupport, StiffnessSource};
use crate::scene::{Rig, Support};
use crate::stiffness::{MeshStiffness, TvmsOptions};

/// Roll-length margin of the closed-form pair selection, m: beyond the active
/// profile by more than the corner contact reaches (~0.4 mm at rig A's load).
pub(crate) const KINEMATIC_MARGIN_M: f64 = 2e-3;

/// Options of the contact model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactOptions {
    /// Time step, s (default `None`: from the highest natural frequency, see
    /// [`ContactModel::physics_time_step_s`]).
    pub time_step_s: Option<f64>,
    /// Tip-corner contact off the line of action (default true; false keeps only
    /// conjugate flank contact, for comparison).
    pub corner_contact: bool,
    /// Which tooth pairs are tested each step (default: rapier's narrow phase).
    pub candidates: CandidateSource,
}

impl Default for ContactOptions {
    fn default() -> Self {
        ContactOptions {
            time_step_s: None,
            corner_contact: true,
            candidates: CandidateSource::Rapier,
        }
    }
}

/// Where the tooth pairs to test come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CandidateSource {
    /// The tooth pairs whose convex pieces rapier's narrow phase finds within its
    /// prediction distance (one step behind the poses: the margin covers it).
    Rapier,
    /// The pairs that face each other on the current line of action (closed form).
    Kinematic,
}

/// State of the two gear bodies in the mesh frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairState {
    /// Pinion centre (rotation axis) and cumulative angle, m, m, rad.
    pub pinion: [f64; 3],
    /// Pinion velocity: ẋ, ẏ (m/s), ω (rad/s).
    pub pinion_rate: [f64; 3],
    /// Gear centre and cumulative angle.
    pub gear: [f64; 3],
    /// Gear velocity.
    pub gear_rate: [f64; 3],
    /// Motor rotor: cumulative angle (rad) and rate (rad/s), in the pinion's
    /// sense (zero without a [`DriveTrain`]).
    pub motor: [f64; 2],
    /// Load rotor: cumulative angle and rate, in the gear's sense.
    pub load: [f64; 2],
    /// Housings' displacements from rest and velocities in the mesh frame
    /// (x, y, ẋ, ẏ; m, m/s), in [`ContactModel::housings`] order (zero beyond).
    pub housings: [[f64; 4]; MAX_HOUSINGS],
}

/// Most housings a contact model takes.
pub const MAX_HOUSINGS: usize = 4;

/// A housing (a planar mass on springs to ground, the scene's `<housing>`)
/// and the bearings between it and the gears.
#[derive(Debug, Clone, PartialEq)]
pub struct HousingBody {
    /// The scene's housing name.
    pub name: String,
    /// The housing's link (its pose).
    pub link: String,
    /// World position of the housing link's origin, m.
    pub origin_m: [f64; 3],
    /// Mass, kg.
    pub mass_kg: f64,
    /// Springs and dampers to ground (x across the LOA, y along it).
    pub ground: RadialSupport,
    /// The bearings between the housing and each gear it carries (one entry
    /// per gear: the pinion's, the gear's, or both for a casing under the
    /// two shafts).
    pub bearings: Vec<BearingSet>,
}

/// The bearings between one gear and a housing, or between a gear and the
/// ground beside a housing.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingSet {
    /// The gear (0 pinion, 1 gear).
    pub gear: usize,
    /// The linear parts of the bearings, summed (a Hertzian bearing's dampers only).
    pub linear: RadialSupport,
    /// The Hertzian ball bearings.
    pub balls: Vec<BallBearing>,
    /// The static stiffness, N/m: the linear part plus the balls' secant
    /// stiffness under the static load along the LOA (load over deflection)
    /// and their tangent stiffness across it, with the cages at 0 (the linear
    /// part alone without balls).
    pub static_n_per_m: nalgebra::Matrix2<f64>,
    /// The tangent stiffness under the static load, N/m (the linear part
    /// alone without balls): the time step's bound.
    pub tangent_n_per_m: nalgebra::Matrix2<f64>,
}

impl BearingSet {
    /// No bearing yet, on gear `gear`.
    fn empty(gear: usize) -> Self {
        BearingSet {
            gear,
            linear: RadialSupport::isotropic(0.0, 0.0),
            balls: Vec::new(),
            static_n_per_m: nalgebra::Matrix2::zeros(),
            tangent_n_per_m: nalgebra::Matrix2::zeros(),
        }
    }

    /// Adds the scene's bearing `b`: its linear part, and its Hertzian law if it has one.
    fn add(&mut self, rig: &Rig, b: &crate::scene::Bearing) -> Result<(), ContactError> {
        let (linear, ball) = crate::lumped::from_rig::bearing_parts(rig, b)?;
        self.linear = self.linear.plus(&linear);
        self.balls.extend(ball);
        Ok(())
    }

    /// Force on the gear at displacement `u` and velocity `w` of the gear
    /// relative to the housing (LOA frame), the gear at shaft angle
    /// `angle_rad` (the cages'), N.
    fn force_n(&self, u: [f64; 2], w: [f64; 2], angle_rad: f64) -> [f64; 2] {
        let (f, fb) = (self.linear.force_n(u, w), set_force_n(&self.balls, u, angle_rad));
        [f[0] + fb[0], f[1] + fb[1]]
    }

    /// Sets [`Self::static_n_per_m`] and [`Self::tangent_n_per_m`] under the
    /// mean mesh force `mesh_force_n` (`static_bearing_load_n`) through the
    /// bearings; `None` where the balls carry no load there.
    fn linearise_under(&mut self, mesh_force_n: f64) -> Option<()> {
        let k_lin = self.linear.stiffness_matrix();
        self.static_n_per_m = k_lin;
        self.tangent_n_per_m = k_lin;
        if self.balls.is_empty() {
            return Some(());
        }
        let load_n = static_bearing_load_n(self.gear, mesh_force_n);
        let d = deflection_under(&self.balls, &k_lin, load_n, 0.0)?;
        let tangent = k_lin + set_tangent_n_per_m(&self.balls, d, 0.0);
        let mut secant = tangent;
        if d[1].abs() > 0.0 {
            secant[(1, 1)] = load_n[1].abs() / d[1].abs();
            secant[(0, 1)] = 0.0;
            secant[(1, 0)] = 0.0;
        }
        self.static_n_per_m = secant;
        self.tangent_n_per_m = tangent;
        Some(())
    }
}

impl HousingBody {
    /// The bearings of gear `g` on this housing, if it carries that gear.
    pub fn bearings_of(&self, g: usize) -> Option<&BearingSet> {
        self.bearings.iter().find(|b| b.gear == g)
    }

    /// The static support this housing gives gear `g`, N/m: with one gear,
    /// its bearings and the housing's springs in series, (K_b⁻¹ + K_h⁻¹)⁻¹ =
    /// K_h (K_b + K_h)⁻¹ K_b (k_b k_h / (k_b + k_h) per direction for diagonal
    /// bearings); under both gears, the bearings alone — the static mesh
    /// force pushes the two shafts apart with equal and opposite forces, which
    /// the housing takes from both bearings and balances without moving.
    pub fn static_support_n_per_m(&self, g: usize) -> nalgebra::Matrix2<f64> {
        let Some(b) = self.bearings_of(g) else {
            return nalgebra::Matrix2::zeros();
        };
        if self.bearings.len() > 1 {
            return b.static_n_per_m;
        }
        self.ground.stiffness_matrix() * self.share(g)
    }

    /// (K_h + Σ K_b)⁻¹ K_bg: the housing's static displacement per
    /// displacement of gear `g` (zero where the sum is singular).
    fn share(&self, g: usize) -> nalgebra::Matrix2<f64> {
        let Some(b) = self.bearings_of(g) else {
            return nalgebra::Matrix2::zeros();
        };
        let sum = self
            .bearings
            .iter()
            .fold(self.ground.stiffness_matrix(), |k, b| k + b.static_n_per_m);
        sum.try_inverse()
            .map_or_else(nalgebra::Matrix2::zeros, |inv| inv * b.static_n_per_m)
    }
}

/// One tooth contact carrying load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadedToothContact {
    /// The geometry of the contact.
    pub contact: FlankContact,
    /// Pinion and gear tooth.
    pub teeth: (u32, u32),
    /// Drive (true) or coast flanks.
    pub drive: bool,
    /// Pair stiffness there, N/m.
    pub stiffness_n_per_m: f64,
    /// Normal force on the gear (elastic + damping), N.
    pub normal_force_n: f64,
    /// Friction force on the gear along the flank tangent, N.
    pub friction_force_n: f64,
}

/// Forces of one instant in the mesh frame: [f_x, f_y, torque_z] per body.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PairForces {
    /// On the pinion, N, N, N·m.
    pub pinion: [f64; 3],
    /// On the gear.
    pub gear: [f64; 3],
    /// Total normal mesh force (drive flanks positive, coast negative), N.
    pub mesh_force_n: f64,
    /// Torque on the motor rotor and on the load rotor, N·m (zero without a
    /// [`DriveTrain`]).
    pub rotors_nm: [f64; 2],
    /// Forces on the housings (mesh frame), N.
    pub housings_n: [[f64; 2]; MAX_HOUSINGS],
    /// The loaded contacts.
    pub contacts: Vec<LoadedToothContact>,
}

/// The contact model of one mesh of a rig.
#[derive(Debug, Clone)]
pub struct ContactModel {
    /// The lumped model of the same mesh: the source of every parameter.
    pub lumped: Lumped6,
    /// The flanks.
    pub flanks: MeshFlanks,
    /// The broken teeth's edges.
    edges: super::tooth_law::BreakEdges,
    /// Stiffness tables (pair-resolved TVMS).
    pub stiffness: MeshStiffness,
    table: PairTable,
    /// Pinion and gear link names.
    pub links: (String, String),
    /// World position of the pinion's link origin (the mesh frame's origin), m.
    pub origin_m: [f64; 3],
    /// Angle of the line of centres in the world xy plane, rad.
    pub centre_line_rad: f64,
    /// Rest position of the gear centre in the mesh frame (a, 0), m.
    pub gear_rest_m: [f64; 2],
    /// LOA frame in the mesh frame: x̂ (towards T1), ŷ (along the LOA).
    pub loa_frame: ([f64; 2], [f64; 2]),
    /// Eccentric offsets of the toothings in their body frames (x, y), m.
    eccentric_offsets_m: ([f64; 2], [f64; 2]),
    /// Backlash along the LOA, m (0 where the scene gives none).
    pub backlash_m: f64,
    /// Options.
    pub options: ContactOptions,
    has_deviations: (bool, bool),
    /// Motor and load on torsional couplings (None: the drive acts on the gears' links).
    pub drive_train: Option<DriveTrain>,
    /// Housings carrying bearings (empty: every bearing on ground).
    pub housings: Vec<HousingBody>,
    /// With housings: the bearings on ground of the pinion and of the gear,
    /// linear and Hertzian (the lumped model's supports are then the static
    /// equivalents of these and the housings').
    ground_supports: [BearingSet; 2],
}

/// The motor and the load of a rig whose drive acts on them, each joined to its
/// gear's link by a torsional coupling (the 8-DOF lumped model's topology).
#[derive(Debug, Clone)]
pub struct DriveTrain {
    /// The 8-DOF lumped model of the same rig: the source of the rotors'
    /// inertias, the couplings, the drive and the speed regulation.
    pub lumped: Lumped8,
    /// Motor and load link names.
    pub links: (String, String),
    /// World positions of the motor's and the load's link origins, m.
    pub origins_m: ([f64; 3], [f64; 3]),
}

impl ContactModel {
    /// The contact model of mesh `mesh_name` of `rig`.
    pub fn from_rig(rig: &Rig, mesh_name: &str, options: ContactOptions) -> Result<Self, ContactError> {
        let tvms = TvmsOptions::default();
        let (mut lumped, mut drive_train, housings, ground_supports) = pair_and_drive_train(rig, mesh_name, &tvms)?;
        // The lumped twin (statics, modes, parameters) shares the contact assumption.
        lumped.mesh.set_corner_contact(options.corner_contact);
        if let Some(d) = drive_train.as_mut() {
            d.lumped.pair.mesh.set_corner_contact(options.corner_contact);
        }
        let StiffnessSource::Tvms(ms) = &lumped.mesh.stiffness else {
            return Err(ContactError::Invalid("the mesh has no TVMS tables".into()));
        };
        let stiffness = (**ms).clone();
        let table = lumped
            .mesh
            .table
            .clone()
            .unwrap_or_else(|| PairTable::new(&stiffness, tvms.table_points));
        let mesh = rig
            .mesh(mesh_name)
            .ok_or_else(|| ContactError::Invalid(format!("no mesh `{mesh_name}`")))?;
        let link_of = |gear: &str| rig.gear(gear).map(|g| g.link.clone()).unwrap_or_default();
        let links = (link_of(&mesh.spec.pinion.name), link_of(&mesh.spec.gear.name));
        let origin = |link: &str| -> Result<[f64; 3], ContactError> {
            let j = rig.joints().iter().find(|j| j.child == link).ok_or_else(|| {
                ContactError::Scene(
                    rig.source().display().to_string(),
                    format!("link `{link}` has no joint"),
                )
            })?;
            let axis = j.axis.normalize();
            if (axis.z.abs() - 1.0).abs() > 1e-9 || j.rpy_rad.norm() > 1e-12 {
                return Err(ContactError::Scene(
                    rig.source().display().to_string(),
                    format!(
                        "joint `{}`: the contact model takes shafts along z with no rotated origin (axis {:?})",
                        j.name, j.axis
                    ),
                ));
            }
            if rig.joints().iter().any(|p| p.child == j.parent) {
                return Err(ContactError::Scene(
                    rig.source().display().to_string(),
                    format!("joint `{}`: the gear's link must hang on the root link", j.name),
                ));
            }
            Ok([j.origin_m.x, j.origin_m.y, j.origin_m.z])
        };
        let (po, go) = (origin(&links.0)?, origin(&links.1)?);
        let (dx, dy) = (go[0] - po[0], go[1] - po[1]);
        let a = stiffness.geometry.centre_distance_m;
        if ((dx.hypot(dy)) - a).abs() > 1e-6 * a || (go[2] - po[2]).abs() > 1e-9 {
            return Err(ContactError::Scene(
                rig.source().display().to_string(),
                format!(
                    "the links `{}` and `{}` sit {:.6} m apart in the scene, the mesh's centre distance is {a:.6} m",
                    links.0,
                    links.1,
                    dx.hypot(dy)
                ),
            ));
        }
        let aw = stiffness.geometry.working_pressure_angle_rad;
        let [ecc_p, ecc_g] = stiffness.eccentricities();
        let flanks = MeshFlanks::new(&stiffness.geometry);
        // Each offset lies φ from its tooth 0's centre line towards tooth 1, in the
        // body frame of flank.rs: the pinion's teeth are numbered clockwise from
        // 0 rad, the gear's counter-clockwise from π + β₀. The TVMS's kinematic
        // error is the line-of-action component of the same offsets.
        let offset = |e: Option<(f64, f64)>, side: &FlankSide| {
            e.map(|(m, phase)| {
                let angle = side.centre0_rad + side.sense * phase;
                [m * angle.cos(), m * angle.sin()]
            })
            .unwrap_or([0.0, 0.0])
        };
        let eccentric_offsets_m = (offset(ecc_p, &flanks.pinion), offset(ecc_g, &flanks.gear));
        let has_deviations = stiffness.has_profile_deviations();
        Ok(ContactModel {
            flanks,
            backlash_m: lumped.params.mesh.backlash_m.unwrap_or(0.0),
            lumped,
            edges: super::tooth_law::BreakEdges::of(&stiffness),
            table,
            links,
            origin_m: po,
            centre_line_rad: dy.atan2(dx),
            gear_rest_m: [a, 0.0],
            loa_frame: ([aw.cos(), -aw.sin()], [aw.sin(), aw.cos()]),
            eccentric_offsets_m,
            options,
            has_deviations,
            stiffness,
            drive_train,
            housings,
            ground_supports,
        })
    }

    /// The time step the physics needs, s: ω_max Δt ≤ 0.2 for the highest natural
    /// frequency of the linearised pair (symplectic Euler: stable below 2, and the
    /// frequency error (ωΔt)²/24 stays below 0.2 % on the highest mode and below
    /// 0.01 % on the modes under the fifth mesh harmonic).
    pub fn physics_time_step_s(&self) -> Result<f64, ContactError> {
        let m = match &self.drive_train {
            Some(d) => crate::lumped::modes(&d.lumped)?,
            None => crate::lumped::modes(&self.lumped)?,
        };
        // The housings' rows of the stiffness matrix bound their modes
        // (Gershgorin: ω² ≤ Σ_j |K_ij| / m_i, twice the bearing plus the ground).
        let housing_hz = self.housings.iter().map(|h| {
            let row = |i: usize| -> f64 {
                h.bearings
                    .iter()
                    .map(|b| 2.0 * (b.tangent_n_per_m[(i, 0)].abs() + b.tangent_n_per_m[(i, 1)].abs()))
                    .sum()
            };
            let k = (row(0) + h.ground.kx_n_per_m).max(row(1) + h.ground.ky_n_per_m);
            (k / h.mass_kg).sqrt() / (2.0 * PI)
        });
        let f_max = m.frequencies_hz.iter().copied().chain(housing_hz).fold(0.0, f64::max);
        if f_max <= 0.0 {
            return Err(ContactError::Invalid("the model has no elastic mode".into()));
        }
        Ok(0.2 / (2.0 * PI * f_max))
    }

    /// Offset of the pinion's (`true`) or the gear's toothing centre from its
    /// rotation axis in the body frame, m (zero without eccentricity).
    pub fn eccentric_offset_m(&self, pinion: bool) -> [f64; 2] {
        if pinion {
            self.eccentric_offsets_m.0
        } else {
            self.eccentric_offsets_m.1
        }
    }

    /// Masses and polar inertias (pinion, gear), kg and kg·m².
    pub fn bodies(&self) -> ([f64; 2], [f64; 2]) {
        let p = &self.lumped.params;
        (
            [p.pinion.mass_kg, p.pinion.polar_inertia_kg_m2],
            [p.gear.mass_kg, p.gear.polar_inertia_kg_m2],
        )
    }

    /// The lumped coordinates q = (x_p, y_p, θ_p, x_g, y_g, θ_g) and their rates
    /// of a state at time t (θ relative to the nominal rotation).
    pub fn lumped_coordinates(&self, t: f64, s: &PairState) -> ([f64; 6], [f64; 6]) {
        let (xh, yh) = self.loa_frame;
        let omega = self.lumped.params.operating.pinion_speed_rad_s;
        let ratio = self.stiffness.geometry.gear.base_radius_m / self.stiffness.geometry.pinion.base_radius_m;
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        let (dp, dg) = (
            [s.pinion[0], s.pinion[1]],
            [s.gear[0] - self.gear_rest_m[0], s.gear[1] - self.gear_rest_m[1]],
        );
        let (vp, vg) = ([s.pinion_rate[0], s.pinion_rate[1]], [s.gear_rate[0], s.gear_rate[1]]);
        (
            [
                dot(dp, xh),
                dot(dp, yh),
                s.pinion[2] - omega * t,
                dot(dg, xh),
                dot(dg, yh),
                s.gear[2] + omega * t / ratio,
            ],
            [
                dot(vp, xh),
                dot(vp, yh),
                s.pinion_rate[2] - omega,
                dot(vg, xh),
                dot(vg, yh),
                s.gear_rate[2] + omega / ratio,
            ],
        )
    }

    /// The state of lumped coordinates (q, q̇) at time t.
    pub fn state_of_lumped(&self, t: f64, q: &[f64], v: &[f64]) -> PairState {
        let (xh, yh) = self.loa_frame;
        let omega = self.lumped.params.operating.pinion_speed_rad_s;
        let ratio = self.stiffness.geometry.gear.base_radius_m / self.stiffness.geometry.pinion.base_radius_m;
        let vec = |x: f64, y: f64| [x * xh[0] + y * yh[0], x * xh[1] + y * yh[1]];
        let (dp, dg, vp, vg) = (vec(q[0], q[1]), vec(q[3], q[4]), vec(v[0], v[1]), vec(v[3], v[4]));
        PairState {
            pinion: [dp[0], dp[1], omega * t + q[2]],
            pinion_rate: [vp[0], vp[1], omega + v[2]],
            gear: [
                self.gear_rest_m[0] + dg[0],
                self.gear_rest_m[1] + dg[1],
                -omega * t / ratio + q[5],
            ],
            gear_rate: [vg[0], vg[1], -omega / ratio + v[5]],
            motor: match (q.get(6), v.get(6)) {
                (Some(qm), Some(vm)) => [omega * t + qm, omega + vm],
                _ => [0.0; 2],
            },
            load: match (q.get(7), v.get(7)) {
                (Some(ql), Some(vl)) => [-omega * t / ratio + ql, -omega / ratio + vl],
                _ => [0.0; 2],
            },
            housings: self.housings_at_rest_of(q, v),
        }
    }

    /// The housings' displacements (mesh frame) where their springs balance
    /// the bearings' at gear displacements q (lumped coordinates, LOA frame):
    /// Σ_g K_bg (u_g − u_h) = K_h u_h, u_h = (K_h + Σ_g K_bg)⁻¹ Σ_g K_bg u_g
    /// (per direction k_b u / (k_b + k_h) for one gear on diagonal bearings),
    /// K_b the static bearing stiffness; the same of the velocities.
    fn housings_at_rest_of(&self, q: &[f64], v: &[f64]) -> [[f64; 4]; MAX_HOUSINGS] {
        let (xh, yh) = self.loa_frame;
        let mut out = [[0.0; 4]; MAX_HOUSINGS];
        for (h, o) in self.housings.iter().zip(out.iter_mut()) {
            let (mut p, mut r) = (nalgebra::Vector2::zeros(), nalgebra::Vector2::zeros());
            for b in &h.bearings {
                let at = 3 * b.gear;
                let share = h.share(b.gear);
                p += share * nalgebra::Vector2::new(q[at], q[at + 1]);
                r += share * nalgebra::Vector2::new(v[at], v[at + 1]);
            }
            let (x, y, vx, vy) = (p.x, p.y, r.x, r.y);
            *o = [
                x * xh[0] + y * yh[0],
                x * xh[1] + y * yh[1],
                vx * xh[0] + vy * yh[0],
                vx * xh[1] + vy * yh[1],
            ];
        }
        out
    }

    /// The rotors' lumped coordinates (θ_m, θ_l) and rates of a state at time t
    /// (relative to the nominal rotation, as the 8-DOF model's q₆, q₇).
    pub fn rotor_coordinates(&self, t: f64, s: &PairState) -> ([f64; 2], [f64; 2]) {
        let omega = self.lumped.params.operating.pinion_speed_rad_s;
        let ratio = self.stiffness.geometry.gear.base_radius_m / self.stiffness.geometry.pinion.base_radius_m;
        (
            [s.motor[0] - omega * t, s.load[0] + omega * t / ratio],
            [s.motor[1] - omega, s.load[1] + omega / ratio],
        )
    }

    /// The state (q, q̇) of the lumped model the parameters come from (6-DOF, or
    /// 8-DOF with a drive train) at time t.
    pub fn lumped_state(&self, t: f64, s: &PairState) -> Vec<f64> {
        let (q, v) = self.lumped_coordinates(t, s);
        if self.drive_train.is_some() {
            let (qr, vr) = self.rotor_coordinates(t, s);
            q.iter().chain(&qr).chain(&v).chain(&vr).copied().collect()
        } else {
            q.iter().chain(v.iter()).copied().collect()
        }
    }

    /// The dynamic transmission error of the lumped models, δ = y_p + R_bp θ_p −
    /// y_g + R_bg θ_g, m, at time t.
    pub fn dte_m(&self, t: f64, s: &PairState) -> f64 {
        let (q, _) = self.lumped_coordinates(t, s);
        self.lumped.dte_m(&q)
    }

    /// Static transmission error at pinion angle θ under the drive's input torque:
    /// the pinion's advance r_bp Δθ (m, along the LOA) over the rigid gear at its
    /// nominal angle, centres at rest, such that the tooth contacts found by
    /// the geometry balance the input torque. The contact model's counterpart of
    /// `MeshStiffness::loaded_contact`. None when no contact can carry it.
    pub fn static_transmission_error_m(&self, pinion_angle_rad: f64) -> Option<f64> {
        let torque = self.lumped.params.operating.pinion_torque_nm;
        let rbp = self.stiffness.geometry.pinion.base_radius_m;
        let ratio = self.stiffness.geometry.gear.base_radius_m / rbp;
        let mut out = PairForces::default();
        let (mut drive, mut coast) = (Vec::new(), Vec::new());
        // Resisting torque on the pinion at approach δ (contacts only).
        let mut resisting = |delta: f64| {
            let s = PairState {
                pinion: [0.0, 0.0, pinion_angle_rad + delta / rbp],
                gear: [self.gear_rest_m[0], self.gear_rest_m[1], -pinion_angle_rad / ratio],
                ..PairState::default()
            };
            let (tp, tg) = self.toothing_poses(&s);
            self.flanks.facing_pairs(&tp, &tg, KINEMATIC_MARGIN_M, &mut drive);
            self.flanks.facing_coast_pairs(&tp, &tg, KINEMATIC_MARGIN_M, &mut coast);
            out.pinion = [0.0; 3];
            out.gear = [0.0; 3];
            out.mesh_force_n = 0.0;
            out.contacts.clear();
            self.tooth_forces(&s, &drive, &coast, &mut out);
            -out.pinion[2]
        };
        let (mut lo, mut hi) = (-50e-6, 50e-6);
        if resisting(hi) < torque {
            return None;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if resisting(mid) < torque {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 {
                break;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// Toothing placements of a state (the eccentric offsets turned with the bodies).
    pub fn toothing_poses(&self, s: &PairState) -> (Pose2, Pose2) {
        self.tooth_law().toothing_poses(s)
    }

    /// Tooth-contact, bearing and drive forces at time t, testing the tooth
    /// pairs `drive` (drive flanks) and `coast` (coast flanks).
    pub fn forces(&self, t: f64, s: &PairState, drive: &[(u32, u32)], coast: &[(u32, u32)], out: &mut PairForces) {
        out.pinion = [0.0; 3];
        out.gear = [0.0; 3];
        out.mesh_force_n = 0.0;
        out.rotors_nm = [0.0; 2];
        out.housings_n = [[0.0; 2]; MAX_HOUSINGS];
        out.contacts.clear();
        self.tooth_forces(s, drive, coast, out);
        self.support_and_drive(t, s, out);
    }

    fn tooth_forces(&self, s: &PairState, drive: &[(u32, u32)], coast: &[(u32, u32)], out: &mut PairForces) {
        self.tooth_law().tooth_forces(s, drive, coast, out);
    }

    /// The mesh's tooth-contact law, borrowed from this model.
    pub(crate) fn tooth_law(&self) -> ToothLaw<'_> {
        ToothLaw {
            flanks: &self.flanks,
            stiffness: &self.stiffness,
            table: &self.table,
            has_deviations: self.has_deviations,
            backlash_m: self.backlash_m,
            corner_contact: self.options.corner_contact,
            damping_n_s_per_m: self.lumped.mesh.damping_n_s_per_m,
            friction_coefficient: self.lumped.mesh.friction_coefficient,
            eccentric_offsets_m: self.eccentric_offsets_m,
            edges: &self.edges,
        }
    }

    fn support_and_drive(&self, t: f64, s: &PairState, out: &mut PairForces) {
        let params = &self.lumped.params;
        let (xh, yh) = self.loa_frame;
        let (q, v) = self.lumped_coordinates(t, s);
        // Without housings the lumped model's supports (linear or Hertzian,
        // the cages turning with the bodies' angles); with them the bearings
        // on ground (linear or Hertzian too).
        for (g, body, angle) in [(0, &mut out.pinion, s.pinion[2]), (1, &mut out.gear, s.gear[2])] {
            let (u, w) = ([q[3 * g], q[3 * g + 1]], [v[3 * g], v[3 * g + 1]]);
            let [fx, fy] = if self.housings.is_empty() {
                self.lumped.support_force_n(g, angle, u, w)
            } else {
                self.ground_supports[g].force_n(u, w, angle)
            };
            body[0] += fx * xh[0] + fy * yh[0];
            body[1] += fx * xh[1] + fy * yh[1];
        }
        // Bearings between gear and housing (coupled as the scene gives
        // them), housings on their diagonal springs to ground (LOA frame).
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        for (i, h) in self.housings.iter().enumerate() {
            let u = s.housings[i];
            let (hx, hy, hvx, hvy) = (
                dot([u[0], u[1]], xh),
                dot([u[0], u[1]], yh),
                dot([u[2], u[3]], xh),
                dot([u[2], u[3]], yh),
            );
            let g = &h.ground;
            let (mut gx, mut gy) = (
                -g.kx_n_per_m * hx - g.cx_n_s_per_m * hvx,
                -g.ky_n_per_m * hy - g.cy_n_s_per_m * hvy,
            );
            for b in &h.bearings {
                let at = 3 * b.gear;
                let angle = if b.gear == 0 { s.pinion[2] } else { s.gear[2] };
                let [fx, fy] = b.force_n([q[at] - hx, q[at + 1] - hy], [v[at] - hvx, v[at + 1] - hvy], angle);
                gx -= fx;
                gy -= fy;
                let body = if b.gear == 0 { &mut out.pinion } else { &mut out.gear };
                body[0] += fx * xh[0] + fy * yh[0];
                body[1] += fx * xh[1] + fy * yh[1];
            }
            out.housings_n[i] = [gx * xh[0] + gy * yh[0], gx * xh[1] + gy * yh[1]];
        }
        let Some(train) = &self.drive_train else {
            out.pinion[2] += params.operating.pinion_torque_nm;
            out.gear[2] += self.lumped.gear_torque_nm;
            if let Some(gov) = &self.lumped.governor {
                let mut acc = [0.0; 6];
                gov.apply(&q, &v, &mut acc);
                out.pinion[2] += params.pinion.polar_inertia_kg_m2 * acc[2];
                out.gear[2] += params.gear.polar_inertia_kg_m2 * acc[5];
            }
            return;
        };
        // The 8-DOF model's rotor equations (lumped8.rs): the drive on the
        // rotors, the couplings between rotor and gear.
        let l8 = &train.lumped.params;
        let (qr, vr) = self.rotor_coordinates(t, s);
        let (c1, c2) = (&l8.input_coupling, &l8.output_coupling);
        let t1 = c1.stiffness_nm_per_rad * (qr[0] - q[2]) + c1.damping_nm_s_per_rad * (vr[0] - v[2]);
        let t2 = c2.stiffness_nm_per_rad * (qr[1] - q[5]) + c2.damping_nm_s_per_rad * (vr[1] - v[5]);
        out.pinion[2] += t1;
        out.gear[2] += t2;
        out.rotors_nm = [params.operating.pinion_torque_nm - t1, self.lumped.gear_torque_nm - t2];
        if let Some(gov) = &train.lumped.governor {
            let q8 = [q[0], q[1], q[2], q[3], q[4], q[5], qr[0], qr[1]];
            let v8 = [v[0], v[1], v[2], v[3], v[4], v[5], vr[0], vr[1]];
            let mut acc = [0.0; 8];
            gov.apply(&q8, &v8, &mut acc);
            out.pinion[2] += params.pinion.polar_inertia_kg_m2 * acc[2];
            out.gear[2] += params.gear.polar_inertia_kg_m2 * acc[5];
            out.rotors_nm[0] += l8.motor_inertia_kg_m2 * acc[6];
            out.rotors_nm[1] += l8.load_inertia_kg_m2 * acc[7];
        }
    }
}

/// The gear pair's lumped model and the drive train of mesh `mesh_name` of
/// `rig`: [`Lumped6::from_rig`] where the drive acts on the gears' links,
/// [`Lumped8::from_rig`] (its pair, and the drive train) where it acts on a
/// motor and a load. What the contact model cannot take is refused here with
/// the element's name.
fn pair_and_drive_train(rig: &Rig, mesh_name: &str, tvms: &TvmsOptions) -> Result<PairAndDriveTrain, ContactError> {
    let scene_error = |what: String| ContactError::Scene(rig.source().display().to_string(), what);
    let mesh = rig
        .mesh(mesh_name)
        .ok_or_else(|| ContactError::Invalid(format!("no mesh `{mesh_name}`")))?;
    let link_of = |gear: &str| rig.gear(gear).map(|g| g.link.clone()).unwrap_or_default();
    let (pl, gl) = (link_of(&mesh.spec.pinion.name), link_of(&mesh.spec.gear.name));
    let mut housings = housings(rig, [&pl, &gl])?;
    let d = rig.drive();
    // The static load through a housing's bearings: the mean mesh force
    // F = T_p / r_bp along the LOA (`static_bearing_load_n`), all of it
    // through the housing (exact where the gear has no bearing on ground
    // beside it; otherwise the settling takes up the difference), and so
    // through Hertzian bearings on ground beside a housing. Hertzian bearings
    // are linearised there for the statics (secant along the load) and the
    // time step (tangent).
    let mesh_force_n = d.torque_n_m / mesh.spec.pinion.base_radius_m().max(1e-12);
    let linearise = |set: &mut BearingSet, place: &str| {
        set.linearise_under(mesh_force_n).ok_or_else(|| {
            scene_error(format!(
                "the Hertzian bearings {place} carry no load at the operating torque: \
                 they have no stiffness to start from"
            ))
        })
    };
    for h in &mut housings {
        for b in &mut h.bearings {
            linearise(b, &format!("on housing `{}`", h.name))?;
        }
    }
    // With housings, the statics and linearisation take each housing in series
    // with its bearings (k_b k_h / (k_b + k_h) per direction) beside the
    // bearings on ground; the forces take the bearings on ground alone.
    let mut ground = [ground_support(rig, &pl, 0)?, ground_support(rig, &gl, 1)?];
    let mut equivalent = None;
    if !housings.is_empty() {
        for (b, link) in ground.iter_mut().zip([&pl, &gl]) {
            linearise(b, &format!("on ground of `{link}`"))?;
        }
        let mut e = ground
            .clone()
            .map(|b| RadialSupport::from_matrices(&b.static_n_per_m, &b.linear.damping_matrix()));
        for h in &housings {
            for b in &h.bearings {
                let k = h.static_support_n_per_m(b.gear);
                e[b.gear] = e[b.gear].plus(&RadialSupport::from_matrices(&k, &nalgebra::Matrix2::zeros()));
            }
        }
        if let Some(i) = (0..2).find(|&i| e[i].kx_n_per_m <= 0.0 || e[i].ky_n_per_m <= 0.0) {
            return Err(scene_error(format!("link `{}` has no bearing", [&pl, &gl][i])));
        }
        equivalent = Some((e[0], e[1]));
    }
    if d.input_link == pl && d.load_link == gl {
        if let Some(c) = rig.couplings().first() {
            return Err(scene_error(format!(
                "coupling `{}`: the drive acts on the gears' links, so the contact model has no rotor for it",
                c.name
            )));
        }
        if let Some(r) = rig.inertias().iter().find(|r| r.link != pl && r.link != gl) {
            return Err(scene_error(format!(
                "inertia `{}` on link `{}`: the contact model has no body for it",
                r.name, r.link
            )));
        }
        let lumped = match equivalent {
            Some(e) => crate::lumped::from_rig::lumped6_on_supports(rig, mesh_name, tvms, e)?,
            None => Lumped6::from_rig(rig, mesh_name, tvms)?,
        };
        return Ok((lumped, None, housings, ground));
    }
    if d.input_link == pl || d.load_link == gl {
        return Err(scene_error(format!(
            "the drive acts on `{}` and `{}`: the contact model takes both on the gears' links `{pl}` and `{gl}`, \
             or a motor and a load on couplings to them",
            d.input_link, d.load_link
        )));
    }
    let used = [
        (d.input_link.as_str(), pl.as_str()),
        (gl.as_str(), d.load_link.as_str()),
    ];
    if let Some(c) = rig.couplings().iter().find(|c| {
        !used
            .iter()
            .any(|(a, b)| (c.from == *a && c.to == *b) || (c.from == *b && c.to == *a))
    }) {
        return Err(scene_error(format!(
            "coupling `{}` between `{}` and `{}`: the contact model takes one coupling motor–pinion and one gear–load",
            c.name, c.from, c.to
        )));
    }
    let on_model = |l: &str| [d.input_link.as_str(), d.load_link.as_str(), &pl, &gl].contains(&l);
    if let Some(r) = rig.inertias().iter().find(|r| !on_model(&r.link)) {
        return Err(scene_error(format!(
            "inertia `{}` on link `{}`: the contact model has no body for it",
            r.name, r.link
        )));
    }
    for link in [&d.input_link, &d.load_link] {
        if let Some(b) = rig.bearings_on(link).next() {
            return Err(scene_error(format!(
                "bearing `{}` on rotor link `{link}`: the contact model's rotors only turn",
                b.name
            )));
        }
    }
    let lumped8 = match equivalent {
        Some(e) => crate::lumped::from_rig::lumped8_on_supports(rig, mesh_name, tvms, e)?,
        None => Lumped8::from_rig(rig, mesh_name, tvms)?,
    };
    let origin = |link: &str| {
        rig.joints()
            .iter()
            .find(|j| j.child == link)
            .map(|j| [j.origin_m.x, j.origin_m.y, j.origin_m.z])
            .unwrap_or([0.0; 3])
    };
    let train = DriveTrain {
        links: (d.input_link.clone(), d.load_link.clone()),
        origins_m: (origin(&d.input_link), origin(&d.load_link)),
        lumped: lumped8.clone(),
    };
    Ok((lumped8.pair, Some(train), housings, ground))
}

/// The pair's lumped model, the drive train, the housings and (with housings)
/// the bearings on ground.
type PairAndDriveTrain = (Lumped6, Option<DriveTrain>, Vec<HousingBody>, [BearingSet; 2]);

/// The bearings of `link` (gear `gear`) on ground: their linear parts summed
/// and their Hertzian laws (none of either if it has none).
fn ground_support(rig: &Rig, link: &str, gear: usize) -> Result<BearingSet, ContactError> {
    let mut s = BearingSet::empty(gear);
    for b in rig.bearings_on(link).filter(|b| b.support == Support::Ground) {
        s.add(rig, b)?;
    }
    Ok(s)
}

/// The scene's housings with the bearings of the gear links `gears` (pinion,
/// gear) on them, one entry per gear (a casing may carry both); a housing
/// that carries no bearing, or a bearing of another link, is refused by name.
fn housings(rig: &Rig, gears: [&str; 2]) -> Result<Vec<HousingBody>, ContactError> {
    let scene_error = |what: String| ContactError::Scene(rig.source().display().to_string(), what);
    if rig.housings().len() > MAX_HOUSINGS {
        return Err(scene_error(format!(
            "{} housings: the contact model takes {MAX_HOUSINGS} at most",
            rig.housings().len()
        )));
    }
    let mut out = Vec::new();
    for h in rig.housings() {
        let on: Vec<_> = rig
            .bearings()
            .iter()
            .filter(|b| matches!(&b.support, Support::Housing(n) if *n == h.name || *n == h.link))
            .collect();
        if on.is_empty() {
            return Err(scene_error(format!("housing `{}` carries no bearing", h.name)));
        }
        let mut bearings: Vec<BearingSet> = Vec::new();
        for b in &on {
            let Some(gear) = gears.iter().position(|g| *g == b.link) else {
                return Err(scene_error(format!(
                    "bearing `{}` on housing `{}`: the contact model takes housings under the mesh's gears only",
                    b.name, h.name
                )));
            };
            let i = match bearings.iter().position(|x| x.gear == gear) {
                Some(i) => i,
                None => {
                    bearings.push(BearingSet::empty(gear));
                    bearings.len() - 1
                }
            };
            bearings[i].add(rig, b)?;
        }
        let origin_m = rig
            .joints()
            .iter()
            .find(|j| j.child == h.link)
            .map(|j| [j.origin_m.x, j.origin_m.y, j.origin_m.z])
            .unwrap_or([0.0; 3]);
        out.push(HousingBody {
            name: h.name.clone(),
            link: h.link.clone(),
            origin_m,
            mass_kg: h.mass_kg,
            ground: RadialSupport::diagonal(h.stiffness_n_per_m, h.damping_n_s_per_m),
            bearings,
        });
    }
    Ok(out)
}
