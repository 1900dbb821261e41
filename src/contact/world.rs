//! The rapier world of a contact model: one dynamic rigid body per gear link
//! with the scene's mass and inertia, each toothing a compound collider of one
//! convex piece per tooth, and the tooth-contact hook.
//!
//! Rapier integrates the bodies (symplectic Euler, one solver iteration: no
//! constraint is left to solve) and runs its broad and narrow phases on the
//! tooth pieces; the [`ToothContactHook`] lets the gear-pair contacts through the
//! narrow phase but keeps rapier's rigid response out of them, so the contact
//! manifolds only name the tooth pairs within the prediction distance. The
//! forces come from the exact flanks ([`super::flank`]) with the TVMS
//! stiffness ([`super::model`]), applied as external forces before each step.
//!
//! Bodies move in their plane: the rig A data give radial supports only, so the
//! axial translation and the tilts are locked (as in the 6-DOF lumped model).
//! With a drive train the motor and the load rotor are two more bodies, on
//! their links' origins, that only turn about z (every translation and tilt
//! locked; no collider), their coupling torques applied like the other forces.
//! Housings are bodies that only translate in the plane (no collider), on the
//! bearing and ground spring–dampers of [`super::model`].
//!
//! A gear with an unbalance (`<unbalance>`, the lumped models' mass-centre
//! form) is a body whose centre of mass sits U/m off its axis, with the
//! inertia I − U²/m about it (parallel axes), and rapier's Newton–Euler of
//! the rigid body does the rest. The body's origin stays on the axis: the
//! state is the axis's position and velocity (v_axis = v_c − ω × r_c, r_c
//! the mass centre from the axis), and the forces, which act at the axis
//! (bearings, and the mesh's as a force and its moment about the axis), go
//! to the mass centre with the moment τ − r_c × F.
//!
//! The convex pieces are the hulls of the involute part of each tooth (form to
//! tip circle, `HULL_POINTS_PER_FLANK` points per flank, over the face width).
//! They only select the pairs to test: a hull differs from the flank by its
//! chord sag L²/(8ρ) (~5 µm for rig A's pinion), far inside the prediction
//! distance, and never enters a force.

use std::sync::atomic::{AtomicUsize, Ordering};

use rapier3d_f64::prelude::*;

use super::model::{ContactModel, PairState, MAX_HOUSINGS};
use super::ContactError;

/// Points per flank of a tooth's convex piece.
const HULL_POINTS_PER_FLANK: usize = 8;
/// Prediction distance of the narrow phase, m: tooth pairs closer than this get a
/// manifold. Rig A's pitch-line speed (4 m/s) moves a flank ~10 µm per step.
pub const PREDICTION_DISTANCE_M: f64 = 0.3e-3;

/// Keeps rapier's rigid response out of the gear-pair contacts.
#[derive(Debug)]
pub struct ToothContactHook {
    colliders: (ColliderHandle, ColliderHandle),
    calls: AtomicUsize,
}

impl ToothContactHook {
    /// Times the hook was asked about the gear pair.
    pub fn calls(&self) -> usize {
        self.calls.load(Ordering::Relaxed)
    }
}

impl PhysicsHooks for ToothContactHook {
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        let pair = (context.collider1, context.collider2);
        if pair == self.colliders || pair == (self.colliders.1, self.colliders.0) {
            self.calls.fetch_add(1, Ordering::Relaxed);
            // Manifolds computed (they name the tooth pairs), no rigid impulses:
            // the compliant tooth force replaces them.
            Some(SolverFlags::empty())
        } else {
            Some(SolverFlags::COMPUTE_RIGID_IMPULSES)
        }
    }
}

/// The rapier sets of one contact model.
pub struct ContactWorld {
    sets: RapierSets,
    /// The hook.
    pub hook: ToothContactHook,
    handles: (RigidBodyHandle, RigidBodyHandle),
    /// Cumulative angles (the bodies' quaternions only know them modulo 2π).
    angles: (f64, f64),
    /// Motor and load rotors (with a drive train).
    rotors: Option<(RigidBodyHandle, RigidBodyHandle)>,
    /// Their cumulative angles.
    rotor_angles: (f64, f64),
    /// Housing bodies and their links' origins (world), in the model's order.
    housings: Vec<(RigidBodyHandle, [f64; 3])>,
    /// World angle of the mesh frame's x axis (the line of centres), rad.
    frame_rad: f64,
    origin: [f64; 3],
    /// Mass centres of the pinion and the gear in their body frames, m (zero
    /// without an unbalance).
    coms: ([f64; 2], [f64; 2]),
}

/// The mass centres (pinion, gear) in the body frames of `model`'s mass-centre
/// unbalances (`lumped::unbalance`: s = U (cos(ψ + φ_u), sin(ψ + φ_u)) in the
/// LOA frame at body angle ψ; the body frame is the mesh frame at body angle
/// 0, and the LOA frame's axes are `loa_frame` in it), m. A rotating-force
/// unbalance is refused: a rigid body has none.
fn mass_centres_m(model: &ContactModel) -> Result<([f64; 2], [f64; 2]), ContactError> {
    use crate::lumped::unbalance::mass_centre_vector;
    use crate::lumped::{UnbalanceForm, UnbalancedBody};
    let unbalance = &model.lumped.unbalance;
    if unbalance.iter().any(|u| u.form != UnbalanceForm::MassCentre) {
        return Err(ContactError::Invalid(
            "a rotating-force unbalance: the contact model's bodies take an unbalance as their mass centre \
             off the axis (the mass-centre form)"
                .into(),
        ));
    }
    let (pin, gear) = model.bodies();
    let (xh, yh) = model.loa_frame;
    let local = |body, mass_kg: f64| {
        let s = mass_centre_vector(unbalance, body, 0.0);
        [
            (s[0] * xh[0] + s[1] * yh[0]) / mass_kg,
            (s[0] * xh[1] + s[1] * yh[1]) / mass_kg,
        ]
    };
    let coms = (
        local(UnbalancedBody::Pinion, pin[0]),
        local(UnbalancedBody::Gear, gear[0]),
    );
    for (c, [m, i], name) in [(coms.0, pin, "pinion"), (coms.1, gear, "gear")] {
        if m * (c[0] * c[0] + c[1] * c[1]) >= i {
            return Err(ContactError::Invalid(format!(
                "the {name}'s unbalance puts its mass centre {:.3e} m off the axis, beyond its radius of gyration",
                c[0].hypot(c[1])
            )));
        }
    }
    Ok(coms)
}

/// `r` (body frame) turned by the body's world angle: the mass centre from the axis, world, m.
fn com_from_axis(body: &RigidBody, local: [f64; 2]) -> [f64; 2] {
    if local == [0.0, 0.0] {
        return local;
    }
    let r = body.rotation() * Vector::new(local[0], local[1], 0.0);
    [r.x, r.y]
}

impl ContactWorld {
    /// Builds the world at state `s` with time step `dt_s`.
    pub fn new(model: &ContactModel, s: &PairState, dt_s: f64) -> Result<Self, ContactError> {
        let params = integration_parameters(dt_s);
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let (pin, gear) = model.bodies();
        let face = model.stiffness.geometry.pinion.spec.face_width_m;
        let geo = &model.stiffness.geometry;
        let mut handles = Vec::new();
        let mut collider_handles = Vec::new();
        let coms = mass_centres_m(model)?;
        for (body, side, gg, offset, com) in [
            (
                pin,
                &model.flanks.pinion,
                &geo.pinion,
                model.eccentric_offset_m(true),
                coms.0,
            ),
            (
                gear,
                &model.flanks.gear,
                &geo.gear,
                model.eccentric_offset_m(false),
                coms.1,
            ),
        ] {
            let h = bodies.insert(planar_body_off_centre(body[0], body[1], [0.0; 3], com));
            let mut pieces = Vec::with_capacity(side.teeth as usize);
            for tooth in 0..side.teeth {
                let c = side.tooth_centre_rad(tooth);
                let mut pts = Vec::with_capacity(4 * HULL_POINTS_PER_FLANK);
                for i in 0..HULL_POINTS_PER_FLANK {
                    let r = gg.form_radius_m
                        + (gg.tip_radius_m - gg.form_radius_m) * i as f64 / (HULL_POINTS_PER_FLANK - 1) as f64;
                    let psi = gg.half_tooth_angle_at(r);
                    for a in [c + psi, c - psi] {
                        for z in [-0.5 * face, 0.5 * face] {
                            pts.push(Vector::new(offset[0] + r * a.cos(), offset[1] + r * a.sin(), z));
                        }
                    }
                }
                let shape = SharedShape::convex_hull(&pts).ok_or_else(|| {
                    ContactError::Invalid(format!("tooth {tooth}: no convex hull of its involute part"))
                })?;
                pieces.push((Pose::IDENTITY, shape));
            }
            let collider = ColliderBuilder::compound(pieces)
                .density(0.0)
                .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS)
                .build();
            collider_handles.push(colliders.insert_with_parent(collider, h, &mut bodies));
            handles.push(h);
        }
        let rotors = model.drive_train.as_ref().map(|train| {
            let l8 = &train.lumped.params;
            let mut rotor = |inertia: f64, at: [f64; 3]| {
                let rb = RigidBodyBuilder::dynamic()
                    .translation(Vector::new(at[0], at[1], at[2]))
                    .locked_axes(
                        LockedAxes::TRANSLATION_LOCKED | LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Y,
                    )
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        0.0,
                        Vector::new(inertia, inertia, inertia),
                    ))
                    .can_sleep(false)
                    .build();
                bodies.insert(rb)
            };
            (
                rotor(l8.motor_inertia_kg_m2, train.origins_m.0),
                rotor(l8.load_inertia_kg_m2, train.origins_m.1),
            )
        });
        let housings = model
            .housings
            .iter()
            .map(|h| {
                let rb = RigidBodyBuilder::dynamic()
                    .translation(Vector::new(h.origin_m[0], h.origin_m[1], h.origin_m[2]))
                    .locked_axes(LockedAxes::TRANSLATION_LOCKED_Z | LockedAxes::ROTATION_LOCKED)
                    .additional_mass_properties(MassProperties::new(Vector::ZERO, h.mass_kg, Vector::ZERO))
                    .can_sleep(false)
                    .build();
                (bodies.insert(rb), h.origin_m)
            })
            .collect();
        let hook = ToothContactHook {
            colliders: (collider_handles[0], collider_handles[1]),
            calls: AtomicUsize::new(0),
        };
        let mut world = ContactWorld {
            sets: RapierSets::new(params, bodies, colliders),
            hook,
            handles: (handles[0], handles[1]),
            angles: (s.pinion[2], s.gear[2]),
            rotors,
            rotor_angles: (s.motor[0], s.load[0]),
            housings,
            frame_rad: model.centre_line_rad,
            origin: model.origin_m,
            coms,
        };
        world.set_state(s);
        // A step of zero length runs the collision detection only: the first candidates.
        let dt = world.sets.params.dt;
        world.sets.params.dt = 0.0;
        world.step(&[0.0; 3], &[0.0; 3], &[0.0; 2]);
        world.sets.params.dt = dt;
        Ok(world)
    }

    fn to_world(&self, v: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.frame_rad.sin_cos();
        [c * v[0] - s * v[1], s * v[0] + c * v[1]]
    }

    fn to_mesh(&self, v: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.frame_rad.sin_cos();
        [c * v[0] + s * v[1], -s * v[0] + c * v[1]]
    }

    /// The pinion's and the gear's mass centres in their body frames, m
    /// ([`mass_centres_m`]; zero without an unbalance).
    pub(crate) fn mass_centres_m(&self) -> ([f64; 2], [f64; 2]) {
        self.coms
    }

    /// Places both bodies at state `s`.
    pub fn set_state(&mut self, s: &PairState) {
        for (h, pos, rate, com) in [
            (self.handles.0, s.pinion, s.pinion_rate, self.coms.0),
            (self.handles.1, s.gear, s.gear_rate, self.coms.1),
        ] {
            let p = self.to_world([pos[0], pos[1]]);
            let v = self.to_world([rate[0], rate[1]]);
            let body = &mut self.sets.bodies[h];
            let pose = Pose::from_parts(
                Vector::new(self.origin[0] + p[0], self.origin[1] + p[1], self.origin[2]),
                Rotation::from_rotation_z(pos[2] + self.frame_rad),
            );
            body.set_position(pose, true);
            // Rapier's linear velocity is the mass centre's: v_c = v + ω × r_c.
            let r = com_from_axis(body, com);
            body.set_linvel(Vector::new(v[0] - rate[2] * r[1], v[1] + rate[2] * r[0], 0.0), true);
            body.set_angvel(Vector::new(0.0, 0.0, rate[2]), true);
        }
        self.angles = (s.pinion[2], s.gear[2]);
        if let Some((hm, hl)) = self.rotors {
            for (h, [angle, rate]) in [(hm, s.motor), (hl, s.load)] {
                let body = &mut self.sets.bodies[h];
                let t = body.translation();
                body.set_position(
                    Pose::from_parts(t, Rotation::from_rotation_z(angle + self.frame_rad)),
                    true,
                );
                body.set_angvel(Vector::new(0.0, 0.0, rate), true);
            }
            self.rotor_angles = (s.motor[0], s.load[0]);
        }
        for (i, &(h, o)) in self.housings.iter().enumerate() {
            let u = s.housings[i];
            let (p, v) = (self.to_world([u[0], u[1]]), self.to_world([u[2], u[3]]));
            let body = &mut self.sets.bodies[h];
            body.set_translation(Vector::new(o[0] + p[0], o[1] + p[1], o[2]), true);
            body.set_linvel(Vector::new(v[0], v[1], 0.0), true);
        }
    }

    /// Cumulative angle (in the mesh frame) of a body whose last read angle was `prev`.
    fn unwrapped_angle(&self, h: RigidBodyHandle, prev: f64) -> f64 {
        unwrapped_angle(&self.sets.bodies[h], self.frame_rad, prev)
    }

    /// The bodies' state in the mesh frame, angles unwrapped from the last read.
    pub fn state(&mut self) -> PairState {
        let mut out = PairState::default();
        for (i, (h, com)) in [(self.handles.0, self.coms.0), (self.handles.1, self.coms.1)]
            .into_iter()
            .enumerate()
        {
            let body = &self.sets.bodies[h];
            let t = body.translation();
            let p = self.to_mesh([t.x - self.origin[0], t.y - self.origin[1]]);
            let (lv, w) = (body.linvel(), body.angvel().z);
            // The axis's velocity: v = v_c − ω × r_c.
            let r = com_from_axis(body, com);
            let v = self.to_mesh([lv.x + w * r[1], lv.y - w * r[0]]);
            let prev = if i == 0 { self.angles.0 } else { self.angles.1 };
            let cumulative = self.unwrapped_angle(h, prev);
            if i == 0 {
                self.angles.0 = cumulative;
                out.pinion = [p[0], p[1], cumulative];
                out.pinion_rate = [v[0], v[1], w];
            } else {
                self.angles.1 = cumulative;
                out.gear = [p[0], p[1], cumulative];
                out.gear_rate = [v[0], v[1], w];
            }
        }
        if let Some((hm, hl)) = self.rotors {
            let (m, l) = (
                self.unwrapped_angle(hm, self.rotor_angles.0),
                self.unwrapped_angle(hl, self.rotor_angles.1),
            );
            self.rotor_angles = (m, l);
            out.motor = [m, self.sets.bodies[hm].angvel().z];
            out.load = [l, self.sets.bodies[hl].angvel().z];
        }
        for (i, &(h, o)) in self.housings.iter().enumerate() {
            let body = &self.sets.bodies[h];
            let (t, lv) = (body.translation(), body.linvel());
            let (p, v) = (self.to_mesh([t.x - o[0], t.y - o[1]]), self.to_mesh([lv.x, lv.y]));
            out.housings[i] = [p[0], p[1], v[0], v[1]];
        }
        out
    }

    /// Applies forces [f_x, f_y, τ_z] (mesh frame) to the pinion and the gear,
    /// torques τ_z to the motor and the load rotor (ignored without a drive
    /// train), and advances one time step.
    pub fn step(&mut self, pinion: &[f64; 3], gear: &[f64; 3], rotors_nm: &[f64; 2]) {
        self.step_with_housings(pinion, gear, rotors_nm, &[[0.0; 2]; MAX_HOUSINGS]);
    }

    /// [`Self::step`] with forces (mesh frame) on the housings too.
    pub fn step_with_housings(
        &mut self,
        pinion: &[f64; 3],
        gear: &[f64; 3],
        rotors_nm: &[f64; 2],
        housings_n: &[[f64; 2]; MAX_HOUSINGS],
    ) {
        for (i, &(h, _)) in self.housings.iter().enumerate() {
            let fw = self.to_world(housings_n[i]);
            let body = &mut self.sets.bodies[h];
            body.reset_forces(false);
            body.add_force(Vector::new(fw[0], fw[1], 0.0), false);
        }
        if let Some((hm, hl)) = self.rotors {
            for (h, tau) in [(hm, rotors_nm[0]), (hl, rotors_nm[1])] {
                let body = &mut self.sets.bodies[h];
                body.reset_torques(false);
                body.add_torque(Vector::new(0.0, 0.0, tau), false);
            }
        }
        for (h, f, com) in [
            (self.handles.0, pinion, self.coms.0),
            (self.handles.1, gear, self.coms.1),
        ] {
            let fw = self.to_world([f[0], f[1]]);
            let body = &mut self.sets.bodies[h];
            // Rapier takes the force at the mass centre and the torque about
            // it: the moment about the axis less r_c × F.
            let r = com_from_axis(body, com);
            body.reset_forces(false);
            body.reset_torques(false);
            body.add_force(Vector::new(fw[0], fw[1], 0.0), false);
            body.add_torque(Vector::new(0.0, 0.0, f[2] - (r[0] * fw[1] - r[1] * fw[0])), false);
        }
        self.sets.step(&self.hook);
    }

    /// The tooth pairs (pinion tooth, gear tooth) that the narrow phase found
    /// within the prediction distance at the start of the last step.
    pub fn candidates(&self, out: &mut Vec<(u32, u32)>) {
        out.clear();
        let (cp, cg) = self.hook.colliders;
        let Some(pair) = self.sets.narrow_phase.contact_pair(cp, cg) else {
            return;
        };
        let Some(rigid) = pair.rigid() else {
            return;
        };
        let flipped = pair.collider1 != cp;
        for m in &rigid.manifolds {
            if m.points.is_empty() {
                continue;
            }
            let (a, b) = (m.subshape1, m.subshape2);
            out.push(if flipped { (b, a) } else { (a, b) });
        }
    }

    /// Rapier's own timers of the last step, ms: (broad phase, narrow phase, solver, whole step).
    pub fn rapier_times_ms(&self) -> [f64; 4] {
        let c = &self.sets.pipeline.counters;
        [
            c.cd.broad_phase_time.time_ms(),
            c.cd.narrow_phase_time.time_ms(),
            c.stages.solver_time.time_ms(),
            c.step_time.time_ms(),
        ]
    }

    /// Turns rapier's stage timers on (they cost a few clock reads per step).
    pub fn enable_counters(&mut self) {
        self.sets.pipeline.counters.enable();
    }
}

/// The integration parameters of a contact world stepping by `dt_s`: one
/// solver iteration (no constraint is left to solve), the narrow phase's
/// prediction distance [`PREDICTION_DISTANCE_M`], no speed cap, no CCD.
pub(crate) fn integration_parameters(dt_s: f64) -> IntegrationParameters {
    let mut params = IntegrationParameters {
        dt: dt_s,
        num_solver_iterations: 1,
        length_unit: 1.0,
        normalized_prediction_distance: PREDICTION_DISTANCE_M,
        normalized_max_linear_velocity: f64::MAX,
        ..IntegrationParameters::default()
    };
    params.max_ccd_substeps = 0;
    params
}

/// Cumulative angle about z, less `frame_rad`, of `body` whose last read
/// angle was `prev` (its quaternion only knows it modulo 2π), rad.
pub(crate) fn unwrapped_angle(body: &RigidBody, frame_rad: f64, prev: f64) -> f64 {
    let q = body.rotation();
    let angle = 2.0 * q.z.atan2(q.w) - frame_rad;
    let d = angle - prev;
    prev + (d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round())
}

/// A rigid body that moves in the scene's xy plane (axial motion and tilts
/// locked) with mass `mass_kg` and polar inertia `inertia_kg_m2` about z, at
/// rest at `at_m`.
pub(crate) fn planar_body(mass_kg: f64, inertia_kg_m2: f64, at_m: [f64; 3]) -> RigidBody {
    planar_body_off_centre(mass_kg, inertia_kg_m2, at_m, [0.0; 2])
}

/// [`planar_body`] whose mass centre sits at `com_m` in its body frame (its
/// origin, the axis, at `at_m`), `inertia_kg_m2` about the axis: about the
/// mass centre it has I − m |r_c|² (parallel axes).
pub(crate) fn planar_body_off_centre(mass_kg: f64, inertia_kg_m2: f64, at_m: [f64; 3], com_m: [f64; 2]) -> RigidBody {
    let ic = inertia_kg_m2 - mass_kg * (com_m[0] * com_m[0] + com_m[1] * com_m[1]);
    RigidBodyBuilder::dynamic()
        .translation(Vector::new(at_m[0], at_m[1], at_m[2]))
        .locked_axes(LockedAxes::TRANSLATION_LOCKED_Z | LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Y)
        .additional_mass_properties(MassProperties::new(
            Vector::new(com_m[0], com_m[1], 0.0),
            mass_kg,
            Vector::new(ic, ic, ic),
        ))
        .can_sleep(false)
        .build()
}

/// Rapier's sets and pipeline of one world (data and the pipeline that steps it).
pub(crate) struct RapierSets {
    pub pipeline: PhysicsPipeline,
    pub params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    pub narrow_phase: NarrowPhase,
    pub bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
}

impl RapierSets {
    /// Sets holding `bodies` and `colliders`, stepped with `params`.
    pub(crate) fn new(params: IntegrationParameters, bodies: RigidBodySet, colliders: ColliderSet) -> Self {
        RapierSets {
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    /// One step of the pipeline without gravity, the contact pairs filtered by `hooks`.
    pub(crate) fn step(&mut self, hooks: &dyn PhysicsHooks) {
        self.pipeline.step(
            Vector::ZERO,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            hooks,
            &(),
        );
    }
}
