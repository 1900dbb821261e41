//! Where the rig's bodies are in the world frame: forward kinematics of the
//! scene's links at zero joint angles, and the placement of each mesh's two
//! gears so that their teeth interlock at every pinion angle.
//!
//! Conventions (rig A sheet; `lumped::mesh_force`; `gear::mesh`):
//! - A gear's mesh is built in its link frame, tooth k's centre line at polar
//!   angle 2πk/z about the joint axis from the link's +x.
//! - Each mesh has a *driving axis* d̂: the pinion turns about +d̂. For the
//!   first mesh d̂ = −(the pinion's joint axis), the sense in which the pinion's
//!   teeth pass through the mesh in the order 0, 1, 2, … (tooth k's centre
//!   line crosses the pitch point at pinion angle φ = 2πk/z_p, rig A sheet).
//!   Later meshes take the sense their pinion's link turns in.
//! - Pinion angle φ (the lumped models' Ω t + θ_p, about d̂): 0 when tooth 0's
//!   centre line lies on the centre line ĉ (pinion centre → gear centre, in
//!   the plane ⊥ d̂), i.e. on the pitch point.
//! - The line-of-action frame of the lumped models: ŷ along the line of action
//!   (the direction of the normal force on the gear), x̂ from the pinion centre
//!   towards its base tangency point T1:
//!   x̂ = cos α_w ĉ + sin α_w (ĉ × d̂), ŷ = sin α_w ĉ − cos α_w (ĉ × d̂),
//!   so that (x̂, ŷ, d̂) is right-handed and rotations in the θ sense are about
//!   d̂. (Derivation: the contact moves with the pinion's flank, along
//!   d̂ × ĉ at the pitch point; the line of action through the pitch point
//!   tangent to the base circle on that side has these directions.)
//! - Gear angle in the θ sense: −φ z_p/z_g + θ_g. The gear is phased so that
//!   when pair 0 (pinion tooth 0, gear tooth 0) passes the pitch point, at
//!   φ = −ψ_wp (ψ_wp: the pinion's half tooth angle at its working pitch
//!   circle, by which its loaded flank leads the centre line), gear tooth 0's
//!   centre line lies at π − ψ_wg about d̂ from ĉ, one half tooth ahead of the
//!   pitch point in the direction of motion, so that its flank touches the
//!   pinion's there.
//!
//! Note on gear tooth numbers: with teeth numbered about +axis and both joint
//! axes parallel (rig A), the gear's teeth pass the mesh in the order
//! 0, z_g−1, z_g−2, …, while `gear::ContactPair` pairs pinion tooth j with
//! gear tooth j mod z_g. Tooth 0 of both meets at φ ≈ 0 either way.

use std::collections::HashMap;
use std::f64::consts::PI;

use nalgebra::{UnitQuaternion, Vector3};
use thiserror::Error;

use super::{BodyPose, MotionFrame};
use crate::gear::{GeometryError, MeshGeometry};
use crate::scene::Rig;

/// Errors of placing a rig's bodies.
#[derive(Debug, Error)]
pub enum PlacementError {
    /// A link is missing or the kinematic tree is broken.
    #[error("{0}")]
    Kinematics(String),
    /// The mesh's geometry cannot be built.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

/// A link's frame at zero joint angles.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkFrame {
    /// Link name.
    pub name: String,
    /// Origin in the world frame, m.
    pub origin_m: Vector3<f64>,
    /// Orientation world ← link.
    pub rotation: UnitQuaternion<f64>,
    /// Axis of the joint that carries the link, in the world frame (unit);
    /// the link's z axis for the root.
    pub axis: Vector3<f64>,
    /// Whether the link turns about its joint (continuous or revolute joint).
    pub rotating: bool,
}

impl LinkFrame {
    /// The frame's pose turned by `angle_rad` about the world axis `axis`
    /// through the link origin.
    pub fn turned(&self, axis: &Vector3<f64>, angle_rad: f64) -> BodyPose {
        let r = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(*axis), angle_rad) * self.rotation;
        pose(self.origin_m, r)
    }
}

fn pose(t: Vector3<f64>, r: UnitQuaternion<f64>) -> BodyPose {
    let q = r.quaternion();
    BodyPose {
        translation_m: [t.x, t.y, t.z],
        rotation_xyzw: [q.i, q.j, q.k, q.w],
    }
}

/// Frames of every link at zero joint angles (URDF: child = parent · origin(xyz, rpy)).
pub fn link_frames(rig: &Rig) -> Result<Vec<LinkFrame>, PlacementError> {
    let joints = rig.joints();
    let mut frames: HashMap<&str, LinkFrame> = HashMap::new();
    for l in rig.links() {
        if !joints.iter().any(|j| j.child == l.name) {
            frames.insert(
                &l.name,
                LinkFrame {
                    name: l.name.clone(),
                    origin_m: Vector3::zeros(),
                    rotation: UnitQuaternion::identity(),
                    axis: Vector3::z(),
                    rotating: false,
                },
            );
        }
    }
    // Each pass places the children of placed links; a tree of n links needs at most n passes.
    for _ in 0..=rig.links().len() {
        let mut progress = false;
        for j in joints {
            if frames.contains_key(j.child.as_str()) {
                continue;
            }
            let Some(parent) = frames.get(j.parent.as_str()) else {
                continue;
            };
            let local = UnitQuaternion::from_euler_angles(j.rpy_rad.x, j.rpy_rad.y, j.rpy_rad.z);
            let rotation = parent.rotation * local;
            let axis = rotation * j.axis;
            let frame = LinkFrame {
                name: j.child.clone(),
                origin_m: parent.origin_m + parent.rotation * j.origin_m,
                rotation,
                axis: if axis.norm() > 0.0 {
                    axis.normalize()
                } else {
                    rotation * Vector3::z()
                },
                rotating: matches!(
                    j.kind,
                    crate::scene::JointKind::Continuous | crate::scene::JointKind::Revolute
                ),
            };
            frames.insert(&j.child, frame);
            progress = true;
        }
        if !progress {
            break;
        }
    }
    rig.links()
        .iter()
        .map(|l| {
            frames.remove(l.name.as_str()).ok_or_else(|| {
                PlacementError::Kinematics(format!("link `{}` is not connected to the root by joints", l.name))
            })
        })
        .collect()
}

/// In-plane motion of one gear of a pair at an instant, in the mesh's
/// line-of-action frame (the lumped models' coordinates).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlanarMotion {
    /// Displacement of the centre across the line of action (x̂), m.
    pub x_m: f64,
    /// Displacement of the centre along the line of action (ŷ), m.
    pub y_m: f64,
    /// Total rotation about the driving axis d̂ (the θ sense), rad: the pinion's
    /// Ω t + θ_p, the gear's −Ω t z_p/z_g + θ_g.
    pub angle_rad: f64,
}

/// Both gears of a pair at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairMotion {
    /// Simulated time, s.
    pub time_s: f64,
    /// The pinion (driving gear).
    pub pinion: PlanarMotion,
    /// The gear (driven).
    pub gear: PlanarMotion,
}

impl PairMotion {
    /// Rigid rolling at pinion angle `phi_rad` with ratio z_p/z_g = `ratio`, no deflection.
    pub fn nominal(time_s: f64, phi_rad: f64, ratio: f64) -> Self {
        PairMotion {
            time_s,
            pinion: PlanarMotion {
                angle_rad: phi_rad,
                ..PlanarMotion::default()
            },
            gear: PlanarMotion {
                angle_rad: -phi_rad * ratio,
                ..PlanarMotion::default()
            },
        }
    }
}

/// How the two gears of one mesh sit and turn in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshPlacement {
    /// Mesh name.
    pub mesh: String,
    /// The pinion's rest frame.
    pub pinion: LinkFrame,
    /// The gear's rest frame.
    pub gear: LinkFrame,
    /// Driving axis d̂ (unit): the pinion turns about +d̂.
    pub drive_axis: Vector3<f64>,
    /// Centre line ĉ (unit): pinion centre → gear centre, ⊥ d̂.
    pub centre_line: Vector3<f64>,
    /// x̂ of the line-of-action frame (unit).
    pub loa_x: Vector3<f64>,
    /// ŷ of the line-of-action frame (unit), along the line of action.
    pub loa_y: Vector3<f64>,
    /// Tooth ratio z_p / z_g.
    pub ratio: f64,
    /// Angle about d̂ from ĉ to the pinion link's +x at rest, rad.
    pinion_phase_rad: f64,
    /// Rotation of the gear about d̂ from rest at gear angle 0, rad.
    gear_offset_rad: f64,
}

/// Angle about `axis` from `from` to `to` (both projected onto the plane ⊥ axis).
fn angle_about(axis: &Vector3<f64>, from: &Vector3<f64>, to: &Vector3<f64>) -> f64 {
    from.cross(to)
        .dot(axis)
        .atan2(from.dot(to) - from.dot(axis) * to.dot(axis))
}

impl MeshPlacement {
    /// The placement of mesh `mesh_name` with the pinion turning about `drive_axis`.
    pub fn new(
        rig: &Rig,
        frames: &[LinkFrame],
        mesh_name: &str,
        drive_axis: Vector3<f64>,
    ) -> Result<Self, PlacementError> {
        let missing = |what: String| PlacementError::Kinematics(format!("{}: {what}", rig.source().display()));
        let mesh = rig
            .mesh(mesh_name)
            .ok_or_else(|| missing(format!("no mesh `{mesh_name}`")))?;
        let link_of = |gear: &str| -> Result<LinkFrame, PlacementError> {
            let link = &rig.gear(gear).ok_or_else(|| missing(format!("no gear `{gear}`")))?.link;
            frames
                .iter()
                .find(|f| &f.name == link)
                .cloned()
                .ok_or_else(|| missing(format!("no link `{link}`")))
        };
        let (pinion, gear) = (link_of(&mesh.spec.pinion.name)?, link_of(&mesh.spec.gear.name)?);
        let d = drive_axis.normalize();
        let between = gear.origin_m - pinion.origin_m;
        let planar = between - d * between.dot(&d);
        if planar.norm() < 1e-9 {
            return Err(missing(format!(
                "mesh `{mesh_name}`: the gear centre lies on the pinion's axis"
            )));
        }
        let c = planar.normalize();
        let geo = MeshGeometry::new(&mesh.spec.pinion, &mesh.spec.gear, mesh.spec.centre_distance_m)?;
        let alpha = geo.working_pressure_angle_rad;
        let side = c.cross(&d);
        let loa_x = c * alpha.cos() + side * alpha.sin();
        let loa_y = c * alpha.sin() - side * alpha.cos();
        let cos_w = alpha.cos();
        let lead_p = geo.pinion.half_tooth_angle_at(geo.pinion.base_radius_m / cos_w);
        let half_g = geo.gear.half_tooth_angle_at(geo.gear.base_radius_m / cos_w);
        let ratio = 1.0 / geo.ratio();
        let pinion_phase_rad = angle_about(&d, &c, &(pinion.rotation * Vector3::x()));
        let gear_phase = angle_about(&d, &c, &(gear.rotation * Vector3::x()));
        Ok(MeshPlacement {
            mesh: mesh_name.to_string(),
            pinion,
            gear,
            drive_axis: d,
            centre_line: c,
            loa_x,
            loa_y,
            ratio,
            pinion_phase_rad,
            gear_offset_rad: PI - half_g - lead_p * ratio - gear_phase,
        })
    }

    /// Rotation of the pinion link about d̂ from its rest frame at pinion angle φ, rad.
    pub fn pinion_turn_rad(&self, phi_rad: f64) -> f64 {
        phi_rad - self.pinion_phase_rad
    }

    /// Rotation of the gear link about d̂ from its rest frame at gear angle
    /// (θ sense) `angle_rad`, rad.
    pub fn gear_turn_rad(&self, angle_rad: f64) -> f64 {
        self.gear_offset_rad + angle_rad
    }

    /// The pinion angle φ at which the pinion link has turned by `turn_rad` about d̂.
    pub fn pinion_angle_of_turn(&self, turn_rad: f64) -> f64 {
        turn_rad + self.pinion_phase_rad
    }

    /// World poses of the pinion and gear links.
    pub fn poses(&self, m: &PairMotion) -> [BodyPose; 2] {
        let place = |f: &LinkFrame, p: &PlanarMotion, turn: f64| {
            let r = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_unchecked(self.drive_axis), turn) * f.rotation;
            pose(f.origin_m + self.loa_x * p.x_m + self.loa_y * p.y_m, r)
        };
        [
            place(&self.pinion, &m.pinion, self.pinion_turn_rad(m.pinion.angle_rad)),
            place(&self.gear, &m.gear, self.gear_turn_rad(m.gear.angle_rad)),
        ]
    }
}

/// Nominal rotation of a link: `offset + rate · t` about `axis`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spin {
    axis: Vector3<f64>,
    offset_rad: f64,
    rate_rad_s: f64,
}

impl Spin {
    /// The same rotation about the opposite axis, so that its rate is ≥ 0.
    fn forward(self) -> Spin {
        if self.rate_rad_s < 0.0 {
            Spin {
                axis: -self.axis,
                offset_rad: -self.offset_rad,
                rate_rad_s: -self.rate_rad_s,
            }
        } else {
            self
        }
    }
}

/// The whole rig's kinematics: rest frames of all links, the placement of
/// every mesh, and each rotating link's nominal rotation at the drive's speed.
#[derive(Debug, Clone)]
pub struct RigKinematics {
    /// Rest frames, in the scene's link order.
    pub frames: Vec<LinkFrame>,
    /// Placements of the meshes reached from the drive, in the order reached.
    pub meshes: Vec<MeshPlacement>,
    spins: HashMap<String, Spin>,
}

impl RigKinematics {
    /// Places every link: the first mesh's pinion turns at the drive's speed
    /// about −(its joint axis); couplings carry a rotation unchanged; each mesh
    /// turns its gear at −z_p/z_g of its pinion, phased to interlock.
    pub fn new(rig: &Rig) -> Result<Self, PlacementError> {
        let frames = link_frames(rig)?;
        let frame = |name: &str| frames.iter().find(|f| f.name == name);
        let mut spins: HashMap<String, Spin> = HashMap::new();
        let mut meshes = Vec::new();
        let link_of = |gear: &str| rig.gear(gear).map(|g| g.link.clone());
        if let Some(m) = rig.meshes().first() {
            if let Some(f) = link_of(&m.spec.pinion.name).as_deref().and_then(frame) {
                // Pinion angle 0 at t = 0 (rig A sheet: the tacho pulse at the first sample).
                let p = MeshPlacement::new(rig, &frames, &m.spec.name, -f.axis)?;
                spins.insert(
                    f.name.clone(),
                    Spin {
                        axis: -f.axis,
                        offset_rad: p.pinion_turn_rad(0.0),
                        rate_rad_s: rig.drive().speed_rad_per_s,
                    },
                );
            }
        }
        let mut placed = vec![false; rig.meshes().len()];
        for _ in 0..=rig.meshes().len() + rig.couplings().len() {
            let mut progress = false;
            for c in rig.couplings() {
                for (a, b) in [(&c.from, &c.to), (&c.to, &c.from)] {
                    if let (Some(s), false) = (spins.get(a).copied(), spins.contains_key(b)) {
                        spins.insert(b.clone(), s);
                        progress = true;
                    }
                }
            }
            for (i, m) in rig.meshes().iter().enumerate() {
                let (Some(pl), Some(gl)) = (link_of(&m.spec.pinion.name), link_of(&m.spec.gear.name)) else {
                    continue;
                };
                let Some(s) = (!placed[i]).then(|| spins.get(&pl).copied()).flatten() else {
                    continue;
                };
                let s = s.forward();
                let p = MeshPlacement::new(rig, &frames, &m.spec.name, s.axis)?;
                // The pinion's rest phase is its link's, so that a pinion sharing a
                // link with an earlier gear keeps that gear's rotation.
                let phi0 = p.pinion_angle_of_turn(s.offset_rad);
                let gear = Spin {
                    axis: s.axis,
                    offset_rad: p.gear_turn_rad(-phi0 * p.ratio),
                    rate_rad_s: -s.rate_rad_s * p.ratio,
                };
                spins.entry(gl).or_insert(gear);
                meshes.push(p);
                placed[i] = true;
                progress = true;
            }
            if !progress {
                break;
            }
        }
        Ok(RigKinematics { frames, meshes, spins })
    }

    /// The placement of mesh `name`.
    pub fn mesh(&self, name: &str) -> Option<&MeshPlacement> {
        self.meshes.iter().find(|m| m.mesh == name)
    }

    /// Pose of link `name` at time `t_s` turning at the nominal speed (at rest
    /// for links the drive does not turn); `None` for an unknown link.
    pub fn nominal_pose(&self, name: &str, t_s: f64) -> Option<BodyPose> {
        let f = self.frames.iter().find(|f| f.name == name)?;
        Some(match self.spins.get(name) {
            Some(s) => f.turned(&s.axis, s.offset_rad + s.rate_rad_s * t_s),
            None => f.turned(&f.axis, 0.0),
        })
    }

    /// Whether link `name` turns counter-clockwise about its joint axis (None:
    /// the drive does not turn it). Its gears' teeth pass their meshes in the
    /// order 0, 1, 2, … when numbered clockwise (`MeshOptions::clockwise_numbering`).
    pub fn turns_counter_clockwise(&self, name: &str) -> Option<bool> {
        let f = self.frames.iter().find(|f| f.name == name)?;
        let s = self.spins.get(name)?;
        Some(s.rate_rad_s * s.axis.dot(&f.axis) > 0.0)
    }

    /// Names of the links that the drive turns, in the scene's order.
    pub fn moving_links(&self) -> Vec<String> {
        self.frames
            .iter()
            .filter(|f| self.spins.contains_key(&f.name))
            .map(|f| f.name.clone())
            .collect()
    }

    /// The frame of every link at time `t_s`, in the scene's link order (the
    /// bodies of the frame are `self.frames`' names).
    pub fn nominal_frame(&self, t_s: f64) -> MotionFrame {
        MotionFrame {
            time_s: t_s,
            poses: self
                .frames
                .iter()
                .filter_map(|f| self.nominal_pose(&f.name, t_s))
                .collect(),
            contacts: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{self, Rig};

    /// Angles and lengths computed in f64 from the same data: round-off only.
    const TIGHT: f64 = 1e-9;

    fn rig(name: &str) -> Rig {
        scene::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("scenes")
                .join(name),
        )
        .unwrap()
    }

    fn geometry(rig: &Rig, mesh: &str) -> MeshGeometry {
        let m = rig.mesh(mesh).unwrap();
        MeshGeometry::new(&m.spec.pinion, &m.spec.gear, m.spec.centre_distance_m).unwrap()
    }

    /// Working pitch radii (pinion, gear) and the sum of the half tooth
    /// thicknesses there, r_wp ψ_wp + r_wg ψ_wg, m.
    fn working_half_thicknesses(g: &MeshGeometry) -> (f64, f64, f64) {
        let cos_w = g.working_pressure_angle_rad.cos();
        let (rwp, rwg) = (g.pinion.base_radius_m / cos_w, g.gear.base_radius_m / cos_w);
        (
            rwp,
            rwg,
            rwp * g.pinion.half_tooth_angle_at(rwp) + rwg * g.gear.half_tooth_angle_at(rwg),
        )
    }

    fn rotate(p: &BodyPose, v: Vector3<f64>) -> Vector3<f64> {
        let [x, y, z, w] = p.rotation_xyzw;
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)) * v
    }

    /// World direction of tooth k's centre line (mesh frame: polar angle 2πk/z
    /// about the joint axis from the link's +x).
    fn tooth_direction(p: &BodyPose, f: &LinkFrame, k: u32, z: u32) -> Vector3<f64> {
        let local_axis = f.rotation.inverse() * f.axis;
        let turn = UnitQuaternion::from_axis_angle(
            &nalgebra::Unit::new_normalize(local_axis),
            std::f64::consts::TAU * k as f64 / z as f64,
        );
        rotate(p, turn * Vector3::x())
    }

    #[test]
    fn rig_a_loa_frame_matches_the_mesh_force_conventions() {
        let rig = rig("rig_a.urdf");
        let kin = RigKinematics::new(&rig).unwrap();
        let p = kin.mesh("main").unwrap();
        let g = geometry(&rig, "main");
        let (rbp, rbg) = (g.pinion.base_radius_m, g.gear.base_radius_m);
        let alpha = g.working_pressure_angle_rad;
        let (op, og) = (p.pinion.origin_m, p.gear.origin_m);
        // The pinion turns about −z (its joint axis is +z); the gear lies along +x.
        assert!((p.drive_axis + Vector3::z()).norm() < TIGHT);
        assert!((p.centre_line - Vector3::x()).norm() < TIGHT);
        let pitch = op + p.centre_line * (rbp / alpha.cos());
        // x̂ points to the pinion's base tangency T1, from which the LOA runs along
        // ŷ through the pitch point to the gear's T2 (length a sin α_w).
        let t1 = op + p.loa_x * rbp;
        let t2 = og - p.loa_x * rbg;
        assert!(((pitch - t1).dot(&p.loa_y) - rbp * alpha.tan()).abs() < TIGHT);
        assert!((pitch - t1).cross(&p.loa_y).norm() < TIGHT);
        assert!(((t2 - t1).dot(&p.loa_y) - g.loa_length_m).abs() < TIGHT);
        // mesh_force: F pushes the gear by +F ŷ, which drives it the way it turns
        // (about −d̂), and the pinion by −F ŷ, which resists its rotation (about +d̂).
        assert!((pitch - og).cross(&p.loa_y).dot(&-p.drive_axis) > 0.0);
        assert!((pitch - op).cross(&-p.loa_y).dot(&p.drive_axis) < 0.0);
        // δ = y_p + R_bp θ_p − y_g + R_bg θ_g: a rotation θ about d̂ moves the
        // pinion's flank point by +R_bp θ along ŷ and the gear's by −R_bg θ.
        assert!((p.drive_axis.cross(&(pitch - op)).dot(&p.loa_y) - rbp).abs() < TIGHT);
        assert!((p.drive_axis.cross(&(pitch - og)).dot(&p.loa_y) + rbg).abs() < TIGHT);
    }

    #[test]
    fn pinion_teeth_cross_the_pitch_point_in_order_at_2pi_k_over_z() {
        // Rig A sheet: tooth k's centre line crosses the pitch point at φ = 2πk/z_p.
        let rig = rig("rig_a.urdf");
        let kin = RigKinematics::new(&rig).unwrap();
        let p = kin.mesh("main").unwrap();
        let z = 23;
        for k in [0, 1, 5, 22] {
            let phi = std::f64::consts::TAU * k as f64 / z as f64;
            let [pp, _] = p.poses(&PairMotion::nominal(0.0, phi, p.ratio));
            let d = tooth_direction(&pp, &p.pinion, k, z);
            assert!((d - p.centre_line).norm() < TIGHT, "tooth {k}: {d:?}");
        }
    }

    #[test]
    fn gear_turns_the_other_way_at_the_tooth_ratio() {
        let rig = rig("rig_a.urdf");
        let kin = RigKinematics::new(&rig).unwrap();
        let p = kin.mesh("main").unwrap();
        assert!((p.ratio - 23.0 / 84.0).abs() < TIGHT);
        let dphi = 0.3;
        let [p0, g0] = p.poses(&PairMotion::nominal(0.0, 0.0, p.ratio));
        let [p1, g1] = p.poses(&PairMotion::nominal(0.0, dphi, p.ratio));
        // Signed turn about +z between the two poses of a link's +x.
        let turn =
            |a: &BodyPose, b: &BodyPose| angle_about(&Vector3::z(), &rotate(a, Vector3::x()), &rotate(b, Vector3::x()));
        assert!((turn(&p0, &p1) + dphi).abs() < TIGHT);
        assert!((turn(&g0, &g1) - dphi * 23.0 / 84.0).abs() < TIGHT);
    }

    #[test]
    fn teeth_interlock_half_a_working_pitch_apart_at_every_angle() {
        // Rolling at the working pitch circles, gear tooth 0's centre line stays
        // ahead of pinion tooth 0's (in the direction of motion at the pitch
        // point) by the sum of their half thicknesses there, s_wp/2 + s_wg/2,
        // which for zero backlash is half the working circular pitch π r_wp / z_p:
        // the drive flank of pinion tooth 0 touches gear tooth 0.
        let rig = rig("rig_a.urdf");
        let kin = RigKinematics::new(&rig).unwrap();
        let p = kin.mesh("main").unwrap();
        let g = geometry(&rig, "main");
        let (rwp, rwg, half_sum) = working_half_thicknesses(&g);
        let half_pitch = std::f64::consts::PI * rwp / 23.0;
        // Rig A has zero backlash: the tooth thicknesses fill the pitch (to the geometry's round-off).
        assert!((half_sum / half_pitch - 1.0).abs() < 1e-6, "{half_sum} vs {half_pitch}");
        let motion = p.drive_axis.cross(&p.centre_line);
        for phi in [-0.2, -0.05, 0.0, 0.02, 0.1] {
            let [pp, gp] = p.poses(&PairMotion::nominal(0.0, phi, p.ratio));
            // Arc positions along the direction of motion, measured from the pitch point.
            let tp = tooth_direction(&pp, &p.pinion, 0, 23);
            let tg = tooth_direction(&gp, &p.gear, 0, 84);
            let arc_p = rwp * angle_about(&p.drive_axis, &p.centre_line, &tp);
            let arc_g = rwg * angle_about(&-p.drive_axis, &-p.centre_line, &tg);
            assert!(motion.dot(&tp) * phi >= 0.0);
            assert!((arc_g - arc_p - half_sum).abs() < 1e-9, "φ {phi}: {arc_p} {arc_g}");
        }
    }

    #[test]
    fn lateral_motion_moves_the_centres_in_the_loa_frame() {
        let rig = rig("rig_a.urdf");
        let kin = RigKinematics::new(&rig).unwrap();
        let p = kin.mesh("main").unwrap();
        let mut m = PairMotion::nominal(0.0, 0.0, p.ratio);
        m.pinion.x_m = 1e-5;
        m.gear.y_m = -2e-5;
        let [pp, gp] = p.poses(&m);
        let dp = Vector3::from(pp.translation_m) - p.pinion.origin_m;
        let dg = Vector3::from(gp.translation_m) - p.gear.origin_m;
        assert!((dp - p.loa_x * 1e-5).norm() < 1e-15 && (dg + p.loa_y * 2e-5).norm() < 1e-15);
    }

    #[test]
    fn two_stage_rig_turns_each_shaft_at_its_ratio_and_interlocks_stage_two() {
        // SpectraQuest replica: 32/80 then 48/64, the stage-2 pinion on the
        // stage-1 gear's link (so its phase is that gear's, not chosen).
        let rig = rig("spectraquest_gfd.urdf");
        let kin = RigKinematics::new(&rig).unwrap();
        assert_eq!(kin.meshes.len(), 2);
        let (s1, s2) = (&kin.meshes[0], &kin.meshes[1]);
        assert_eq!(s1.gear.name, s2.pinion.name);
        let omega = rig.drive().speed_rad_per_s;
        let dt = 1e-3;
        let turn = |link: &str| {
            let a = kin.nominal_pose(link, 0.0).unwrap();
            let b = kin.nominal_pose(link, dt).unwrap();
            let f = kin.frames.iter().find(|f| f.name == link).unwrap();
            angle_about(&f.axis, &rotate(&a, Vector3::x()), &rotate(&b, Vector3::x())) / dt
        };
        let w1 = turn(&s1.pinion.name);
        let w2 = turn(&s2.pinion.name);
        let w3 = turn(&s2.gear.name);
        assert!((w1.abs() - omega).abs() < 1e-6 * omega);
        assert!((w2 / w1 + s1.ratio).abs() < 1e-9 && (w3 / w2 + s2.ratio).abs() < 1e-9);
        // Stage 2 interlocks as stage 1 does: the same invariant at two instants.
        let g = geometry(&rig, &s2.mesh);
        let (rwp, rwg, half_sum) = working_half_thicknesses(&g);
        let pitch_arc = std::f64::consts::TAU * rwp / g.pinion.teeth as f64;
        for t in [0.0, 0.0123] {
            let pp = kin.nominal_pose(&s2.pinion.name, t).unwrap();
            let gp = kin.nominal_pose(&s2.gear.name, t).unwrap();
            let tp = rotate(&pp, Vector3::x());
            let tg = rotate(&gp, Vector3::x());
            let arc_p = rwp * angle_about(&s2.drive_axis, &s2.centre_line, &tp);
            let arc_g = rwg * angle_about(&-s2.drive_axis, &-s2.centre_line, &tg);
            // Tooth 0 of each gear is some tooth: the offset holds modulo a working pitch.
            let off = (arc_g - arc_p - half_sum).rem_euclid(pitch_arc);
            assert!(off.min(pitch_arc - off) < 1e-9, "t {t}: offset {off}");
        }
    }
}
