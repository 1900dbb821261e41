//! The typed, validated, immutable description of a test rig, in SI units.
//!
//! A [`Rig`] is only made by [`crate::scene::load`] / [`crate::scene::load_str`],
//! which check every value and reference; models read it and never re-read files
//! (DESIGN.md contract 1). Components are plain values with public fields; the
//! rig itself exposes them read-only.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix2, Matrix3, Vector3};

use crate::gear::{GearSpec, MeshSpec, ToothFaults};

/// A rigid body of the URDF part (`<link>` with its `<inertial>`).
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Link name.
    pub name: String,
    /// Mass, kg (0 for a link without `<inertial>`, such as ground).
    pub mass_kg: f64,
    /// Polar moment of inertia about the shaft axis z (URDF izz), kg·m².
    pub polar_inertia_kg_m2: f64,
    /// Full inertia tensor about the centre of mass in the inertial frame, kg·m².
    pub inertia_kg_m2: Matrix3<f64>,
    /// Centre of mass in the link frame (URDF `<inertial><origin xyz>`), m.
    pub centre_of_mass_m: Vector3<f64>,
}

/// Type of a URDF joint, as far as the rig models care.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Free rotation about the axis (gear shafts).
    Continuous,
    /// Rotation about the axis within limits.
    Revolute,
    /// Rigid connection.
    Fixed,
    /// Any other URDF joint type (prismatic, floating, planar, spherical).
    Other,
}

/// A URDF joint between two links.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// Joint type.
    pub kind: JointKind,
    /// Parent link.
    pub parent: String,
    /// Child link.
    pub child: String,
    /// Origin of the child frame in the parent frame, m.
    pub origin_m: Vector3<f64>,
    /// Roll-pitch-yaw of the child frame, rad.
    pub rpy_rad: Vector3<f64>,
    /// Rotation axis in the child frame (unit vector; z for gear shafts).
    pub axis: Vector3<f64>,
}

/// One gear of the rig, on a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    /// The gear's geometry and material (its `name` is the gear's name).
    pub spec: GearSpec,
    /// The link the gear is fixed to (mass and inertia come from it).
    pub link: String,
    /// Faults and deviations of its teeth (healthy when empty).
    pub faults: ToothFaults,
    /// Its mass unbalance (`<unbalance>`), if any.
    pub unbalance: Option<GearUnbalance>,
}

/// A gear body's mass unbalance (`<unbalance gear unbalance phase>`): its mass
/// centre U/m off the shaft axis (ISO 21940-1 §3.2: U = m e). The models take
/// it as the rigid body's mass centre (`lumped::UnbalanceForm::MassCentre`;
/// in the contact model, the rapier body's centre of mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearUnbalance {
    /// Unbalance U, kg·m.
    pub unbalance_kg_m: f64,
    /// Its direction on the body, rad: counter-clockwise about the shaft
    /// axis z (x towards y) from the body's angle-0 line, whichever way the
    /// body turns — `lumped::MassUnbalance::phase_rad`, and the diagnosis's
    /// `mass_unbalance` `phase_deg`.
    pub phase_rad: f64,
}

/// One gear mesh: the validated `MeshSpec` (carrying copies of its gears'
/// faults) and what `MeshSpec` does not hold.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Gears, centre distance (m), backlash (m), damping ratio and faults.
    pub spec: MeshSpec,
    /// Coulomb coefficient of sliding friction between the teeth, dimensionless;
    /// `None` when the scene gives none (frictionless).
    pub friction_coefficient: Option<f64>,
    /// The mesh's contact law (`<mesh contact="tip_corner|conjugate">`, default
    /// `tip_corner`): loaded teeth also touch at their tip corners just beyond
    /// the path of contact, as unmodified teeth do (`lumped::corner_contact`),
    /// or only on the path, as teeth whose tip relief takes the corner out of
    /// contact (and the seed papers' models). `--no-corner-contact` turns it
    /// off whatever the scene says.
    pub tip_corner_contact: bool,
}

/// One cylindrical segment of a stepped shaft (seed 001 Table I).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftSegment {
    /// Axial length, m.
    pub length_m: f64,
    /// Outer diameter, m.
    pub diameter_m: f64,
}

/// A stepped shaft on a link; segments run along +z from `start_z_m`.
#[derive(Debug, Clone, PartialEq)]
pub struct Shaft {
    /// Shaft name.
    pub name: String,
    /// Link the shaft belongs to.
    pub link: String,
    /// Axial position of the first segment's start in the link frame, m (default 0).
    pub start_z_m: f64,
    /// Segments in order along +z.
    pub segments: Vec<ShaftSegment>,
    /// Shaft material (default: steel, 206 GPa, 0.3, 7850 kg/m³).
    pub material: crate::gear::Material,
}

impl Shaft {
    /// Total length, m.
    pub fn length_m(&self) -> f64 {
        self.segments.iter().map(|s| s.length_m).sum()
    }
}

/// What a bearing's outer race sits on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Support {
    /// The fixed ground.
    Ground,
    /// A flexible housing, by `<housing>` name.
    Housing(String),
}

/// Hertzian point-contact law of a ball bearing (Harris; seed 001 §III.D):
/// each ball of the loaded zone pushes back with k_c · max(δ − c/2, 0)^n.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzBearing {
    /// Ball diameter D_b, m.
    pub ball_diameter_m: f64,
    /// Number of balls.
    pub n_balls: u32,
    /// Load-deflection exponent n, dimensionless (default 1.5 for balls).
    pub exponent: f64,
    /// Diametral clearance c, m (default 0).
    pub clearance_m: f64,
    /// Contact stiffness k_c, N/m^n.
    pub contact_stiffness: f64,
    /// Pitch (ball-centre circle) diameter D_m, m (default `None`: the ball
    /// set is held at fixed angles; with it the cage turns at
    /// ω_c = ω_shaft (1 − D_b/D_m)/2, see `lumped::ball_bearing`).
    pub pitch_diameter_m: Option<f64>,
}

/// How a bearing resists radial motion.
#[derive(Debug, Clone, PartialEq)]
pub enum BearingStiffness {
    /// Linear springs in x and y, possibly coupled: F = −K [x y]ᵀ, N/m.
    Linear(Matrix2<f64>),
    /// Nonlinear Hertzian ball contact.
    Hertz(HertzBearing),
}

/// A radial bearing between a link and ground or a housing.
#[derive(Debug, Clone, PartialEq)]
pub struct Bearing {
    /// Bearing name.
    pub name: String,
    /// The link on the inner race.
    pub link: String,
    /// What the outer race is on (default ground).
    pub support: Support,
    /// Position in the link frame, m (default the link origin).
    pub position_m: Vector3<f64>,
    /// Stiffness law.
    pub stiffness: BearingStiffness,
    /// Viscous damping matrix in x, y, N·s/m (diagonal cx, cy unless coupled).
    pub damping_n_s_per_m: Matrix2<f64>,
}

/// A bearing housing: a lumped mass on springs to ground (seed 003).
#[derive(Debug, Clone, PartialEq)]
pub struct Housing {
    /// Housing name.
    pub name: String,
    /// The link that represents it (for its pose).
    pub link: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Stiffness to ground in x, y, N/m.
    pub stiffness_n_per_m: [f64; 2],
    /// Damping to ground in x, y, N·s/m.
    pub damping_n_s_per_m: [f64; 2],
}

/// A torsional coupling between two links (seed 002 Table 2).
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// Coupling name.
    pub name: String,
    /// Link on the driving side.
    pub from: String,
    /// Link on the driven side.
    pub to: String,
    /// Torsional stiffness, N·m/rad.
    pub torsional_stiffness_n_m_per_rad: f64,
    /// Torsional damping, N·m·s/rad.
    pub torsional_damping_n_m_s_per_rad: f64,
}

/// Role of an extra rotating inertia.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InertiaRole {
    /// The motor rotor.
    Motor,
    /// The load (brake) rotor.
    Load,
}

/// An extra polar inertia on a link (motor or load rotor), added to the link's izz.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorInertia {
    /// Name.
    pub name: String,
    /// Link it sits on.
    pub link: String,
    /// Polar inertia about z, kg·m².
    pub polar_inertia_kg_m2: f64,
    /// Motor or load.
    pub role: InertiaRole,
}

/// The operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// The driven input link (motor side).
    pub input_link: String,
    /// Input speed, rad/s (rig A: 1800 rpm = 188.5 rad/s).
    pub speed_rad_per_s: f64,
    /// Input torque, N·m (rig A: 40).
    pub torque_n_m: f64,
    /// The loaded output link.
    pub load_link: String,
    /// Load torque, N·m (rig A: 146.09).
    pub load_torque_n_m: f64,
    /// Linear drift of the input speed, rad/s² (default 0).
    pub speed_drift_rad_per_s2: f64,
}

/// An axis of an accelerometer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// x: in the plane of the gears, perpendicular to the line of action.
    X,
    /// y: along the line of action.
    Y,
    /// z: along the shafts.
    Z,
}

/// What a probe measures.
#[derive(Debug, Clone, PartialEq)]
pub enum ProbeKind {
    /// Acceleration of a point of a link, m/s², one channel per axis.
    Accelerometer {
        /// Link.
        link: String,
        /// Point in the link frame, m.
        position_m: Vector3<f64>,
        /// Axes measured.
        axes: Vec<Axis>,
    },
    /// Pulses per revolution of a link (1 for one sample at each pulse).
    Tacho {
        /// Link.
        link: String,
        /// Pulses per revolution.
        pulses_per_rev: u32,
    },
    /// Dynamic transmission error of a mesh along its line of action, m.
    Dte {
        /// Mesh.
        mesh: String,
    },
    /// Total normal force of a mesh, N.
    MeshForce {
        /// Mesh.
        mesh: String,
    },
    /// Force of a bearing in x and y, N.
    BearingForce {
        /// Bearing.
        bearing: String,
    },
}

/// A named sensor and the recording channels it writes.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// Probe name (rig A: `pinion_bearing`).
    pub name: String,
    /// What it measures.
    pub kind: ProbeKind,
    /// Channel names in the order of its outputs (rig A: `acc_x`, `acc_y`).
    pub channels: Vec<String>,
}

/// A whole rig.
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    pub(crate) name: String,
    pub(crate) source: PathBuf,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) gears: Vec<Gear>,
    pub(crate) meshes: Vec<Mesh>,
    pub(crate) shafts: Vec<Shaft>,
    pub(crate) bearings: Vec<Bearing>,
    pub(crate) housings: Vec<Housing>,
    pub(crate) couplings: Vec<Coupling>,
    pub(crate) inertias: Vec<RotorInertia>,
    pub(crate) drive: Drive,
    pub(crate) probes: Vec<Probe>,
}

impl Rig {
    /// The rig's name (URDF `<robot name>`).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The file it was loaded from (or the name given to `load_str`).
    pub fn source(&self) -> &Path {
        &self.source
    }
    /// All links, in file order.
    pub fn links(&self) -> &[Link] {
        &self.links
    }
    /// All joints, in file order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// All gears, in file order.
    pub fn gears(&self) -> &[Gear] {
        &self.gears
    }
    /// All meshes, in file order (a multi-stage train has several).
    pub fn meshes(&self) -> &[Mesh] {
        &self.meshes
    }
    /// Sets every mesh's contact law ([`Mesh::tip_corner_contact`]), as
    /// `--no-corner-contact` does for a whole run.
    pub fn set_tip_corner_contact(&mut self, on: bool) {
        for m in &mut self.meshes {
            m.tip_corner_contact = on;
        }
    }
    /// All shafts.
    pub fn shafts(&self) -> &[Shaft] {
        &self.shafts
    }
    /// All bearings.
    pub fn bearings(&self) -> &[Bearing] {
        &self.bearings
    }
    /// All housings.
    pub fn housings(&self) -> &[Housing] {
        &self.housings
    }
    /// All couplings.
    pub fn couplings(&self) -> &[Coupling] {
        &self.couplings
    }
    /// Motor and load inertias.
    pub fn inertias(&self) -> &[RotorInertia] {
        &self.inertias
    }
    /// The operating point.
    pub fn drive(&self) -> &Drive {
        &self.drive
    }
    /// All probes.
    pub fn probes(&self) -> &[Probe] {
        &self.probes
    }

    /// The link named `name`.
    pub fn link(&self, name: &str) -> Option<&Link> {
        self.links.iter().find(|l| l.name == name)
    }
    /// The gear named `name`.
    pub fn gear(&self, name: &str) -> Option<&Gear> {
        self.gears.iter().find(|g| g.spec.name == name)
    }
    /// The mesh named `name`.
    pub fn mesh(&self, name: &str) -> Option<&Mesh> {
        self.meshes.iter().find(|m| m.spec.name == name)
    }
    /// The bearing named `name`.
    pub fn bearing(&self, name: &str) -> Option<&Bearing> {
        self.bearings.iter().find(|b| b.name == name)
    }
    /// The housing named `name`.
    pub fn housing(&self, name: &str) -> Option<&Housing> {
        self.housings.iter().find(|h| h.name == name)
    }
    /// The probe named `name`.
    pub fn probe(&self, name: &str) -> Option<&Probe> {
        self.probes.iter().find(|p| p.name == name)
    }
    /// Bearings on link `link`.
    pub fn bearings_on<'a>(&'a self, link: &'a str) -> impl Iterator<Item = &'a Bearing> + 'a {
        self.bearings.iter().filter(move |b| b.link == link)
    }
    /// All recording channel names, in probe order.
    pub fn channels(&self) -> Vec<&str> {
        self.probes
            .iter()
            .flat_map(|p| p.channels.iter().map(String::as_str))
            .collect()
    }
    /// Polar inertia of a link about z including rotor inertias on it, kg·m².
    pub fn total_polar_inertia_kg_m2(&self, link: &str) -> f64 {
        let own = self.link(link).map_or(0.0, |l| l.polar_inertia_kg_m2);
        own + self
            .inertias
            .iter()
            .filter(|i| i.link == link)
            .map(|i| i.polar_inertia_kg_m2)
            .sum::<f64>()
    }
}
