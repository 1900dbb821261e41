//! The 6-DOF lateral–torsional gear pair (seed 000 §1; seed 002's first model):
//! q = (x_p, y_p, θ_p, x_g, y_g, θ_g), each gear on x/y spring-dampers at its
//! centre, coupled by the mesh element of [`super::mesh_force`].
//!
//! Equations (signs as in `mesh_force`: F pushes the pinion by −F ŷ; f_x is the
//! friction on the pinion along x; T_fp, T_fg the friction torques):
//! ```text
//! m_p ẍ_p + c_px ẋ_p + k_px x_p =  f_x
//! m_p ÿ_p + c_py ẏ_p + k_py y_p = −F
//! I_p θ̈_p = T_p − R_bp F + T_fp
//! m_g ẍ_g + c_gx ẋ_g + k_gx x_g = −f_x
//! m_g ÿ_g + c_gy ẏ_g + k_gy y_g =  F
//! I_g θ̈_g = T_g − R_bg F + T_fg,     T_g = T_p z_g / z_p
//! ```
//! written for diagonal supports; a coupled support adds k_xy y + c_xy ẏ to
//! the x row and k_yx x + c_yx ẋ to the y row of its gear (F = −K u − C u̇,
//! [`RadialSupport`], in this LOA frame, which is the scene's bearing frame).
//! The load torque acts in +θ_g, against the gear's rotation (which is −θ_g),
//! so the mean mesh force T_p/R_bp balances both gears. With friction T_g is
//! lowered by the mean friction loss (see `MeshCoupling::balanced_load_torque_nm`),
//! so that the drive train does not spin up or down on average. The TVMS is read at
//! the pinion angle Ω t + θ_p: the nominal rotation plus the vibration. With the
//! operating mesh geometry ([`super::MeshGeometryChoice::Operating`]) it is read
//! at the current centre distance too, and a run-out lengthens the arms R_bp,
//! R_bg of F by Δr_p, Δr_g (`super::operating_mesh`).

use nalgebra::{DMatrix, DVector, Matrix2};

use super::ball_bearing::{deflection_under, set_force_n, set_tangent_n_per_m, static_bearing_load_n, BallBearing};
use super::governor::SpeedGovernor;
use super::mesh_force::{Approach, ApproachParts, MeshCoupling, MeshLoad, StiffnessSource};
use super::unbalance::{apply_mass_centres, MassUnbalance, PlanarBody, UnbalancedBody};
use super::{
    equivalent_mass_kg, GearBody, LumpedError, LumpedModel, MeshParams, OperatingPoint, Probes, RadialSupport,
};
use crate::solve::OdeSystem;

/// Parameters of the 6-DOF model (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct Lumped6Params {
    /// Pinion (driving gear) mass and polar inertia.
    pub pinion: GearBody,
    /// Gear (driven) mass and polar inertia.
    pub gear: GearBody,
    /// Pinion support at its centre.
    pub pinion_support: RadialSupport,
    /// Gear support at its centre.
    pub gear_support: RadialSupport,
    /// Mesh damping ratio, friction, backlash.
    pub mesh: MeshParams,
    /// Speed and torque.
    pub operating: OperatingPoint,
}

impl Lumped6Params {
    /// Rig A's nominal data (rig A sheet): masses, inertias, supports, ζ = 0.07,
    /// no friction or backlash, 1800 rpm, 40 N·m.
    pub fn rig_a() -> Self {
        Lumped6Params {
            pinion: GearBody {
                mass_kg: 0.22,
                polar_inertia_kg_m2: 4.86e-5,
            },
            gear: GearBody {
                mass_kg: 1.9,
                polar_inertia_kg_m2: 3.51e-3,
            },
            pinion_support: RadialSupport::isotropic(1.0e8, 800.0),
            gear_support: RadialSupport::isotropic(1.0e8, 2000.0),
            mesh: MeshParams::default(),
            operating: OperatingPoint::from_rpm(1800.0, 40.0),
        }
    }

    /// Checks that masses, inertias and supports are physical.
    pub fn check(&self) -> Result<(), LumpedError> {
        self.pinion.check("pinion")?;
        self.gear.check("gear")?;
        self.pinion_support.check("pinion support")?;
        self.gear_support.check("gear support")?;
        self.mesh.check()?;
        self.operating.check()
    }
}

/// The 6-DOF model: parameters, the mesh element and derived constants.
#[derive(Debug, Clone)]
pub struct Lumped6 {
    /// Parameters as given.
    pub params: Lumped6Params,
    /// The mesh element.
    pub mesh: MeshCoupling,
    /// Load torque on the gear T_g = T_p z_g / z_p (less the friction loss), N·m.
    pub gear_torque_nm: f64,
    /// Regulation of the mean rotation (None without).
    pub governor: Option<SpeedGovernor>,
    /// Mass unbalances of the pinion and the gear (default none; see `unbalance`).
    pub unbalance: Vec<MassUnbalance>,
    /// Hertzian ball bearings at the pinion's (`[0]`) and the gear's (`[1]`)
    /// centre, beside the supports' linear springs (default none; set with
    /// [`Lumped6::set_ball_bearings`]).
    ball_bearings: [Vec<BallBearing>; 2],
    /// The ball bearings' static deflection (x, y) of each gear centre and
    /// their tangent stiffness there, m and N/m (zero without).
    ball_static: [([f64; 2], Matrix2<f64>); 2],
    /// 1/m and 1/I of the six coordinates.
    inverse_mass: [f64; 6],
    /// The line of centres in the LOA frame, (cos α_w, sin α_w) at a₀.
    centre_line: (f64, f64),
    /// Nominal centre distance a₀, m (for a constant stiffness, that of a 20°
    /// pressure angle).
    nominal_centre_distance_m: f64,
}

const DOF_NAMES: [&str; 6] = ["x_p", "y_p", "theta_p", "x_g", "y_g", "theta_g"];

impl Lumped6 {
    /// Builds the model (the gear ratio is the ratio of the source's base radii).
    pub fn new(params: Lumped6Params, stiffness: StiffnessSource) -> Result<Self, LumpedError> {
        params.check()?;
        let base_radii_m = stiffness.base_radii_m();
        let m_e = equivalent_mass_kg(
            base_radii_m,
            params.pinion.polar_inertia_kg_m2,
            params.gear.polar_inertia_kg_m2,
        );
        let mut mesh = MeshCoupling::new(
            stiffness,
            params.mesh.damping_ratio,
            m_e,
            params.mesh.friction_coefficient,
            params.mesh.backlash_m,
            params.operating.pinion_speed_rad_s,
        );
        mesh.set_corner_contact(params.mesh.corner_contact);
        let gear_torque_nm = mesh.balanced_load_torque_nm(params.operating.pinion_torque_nm);
        let (rb_sum, twenty) = (mesh.pinion_base_radius_m + mesh.gear_base_radius_m, 20f64.to_radians());
        let (alpha_w, a0) = match &mesh.stiffness {
            StiffnessSource::Tvms(ms) => (ms.geometry.working_pressure_angle_rad, ms.geometry.centre_distance_m),
            StiffnessSource::Constant { .. } => (twenty, rb_sum / twenty.cos()),
        };
        let mut model = Lumped6 {
            params,
            gear_torque_nm,
            governor: None,
            unbalance: Vec::new(),
            ball_bearings: [Vec::new(), Vec::new()],
            ball_static: [([0.0; 2], Matrix2::zeros()); 2],
            inverse_mass: [0.0; 6],
            centre_line: (alpha_w.cos(), alpha_w.sin()),
            nominal_centre_distance_m: a0,
            mesh,
        };
        model.inverse_mass = model.pair_mass().map(|m| 1.0 / m);
        model.governor = SpeedGovernor::new(
            &model.pair_rigid_mode(6),
            &LumpedModel::mass_matrix(&model),
            model.params.operating.speed_control_hz,
        );
        Ok(model)
    }

    /// Accelerations of the six gear-pair coordinates with the torques
    /// `torque_p`, `torque_g` (N·m) on the pinion and gear bodies; returns the mesh load.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn pair_accelerations(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        mode: i64,
        torque_p: f64,
        torque_g: f64,
        acc: &mut [f64],
    ) -> MeshLoad {
        let (rbp, rbg) = (self.mesh.pinion_base_radius_m, self.mesh.gear_base_radius_m);
        let delta = q[1] + rbp * q[2] - q[4] + rbg * q[5];
        let delta_rate = v[1] + rbp * v[2] - v[4] + rbg * v[5];
        let angle = self.pinion_angle_rad(t, q);
        let shift = self.mesh_shift_m(angle, q);
        let m = self.mesh.load_at(
            angle,
            mode,
            &Approach {
                parts: Some(ApproachParts {
                    rolling_m: rbp * q[2] + rbg * q[5],
                    across_m: q[0] - q[3],
                }),
                ..Approach::planar(delta, delta_rate)
            },
            shift,
        );
        let gear_angle = self.gear_angle_rad(t, q);
        let sp = self.support_force_n(0, angle, [q[0], q[1]], [v[0], v[1]]);
        let sg = self.support_force_n(1, gear_angle, [q[3], q[4]], [v[3], v[4]]);
        let inv = &self.inverse_mass;
        let mut rotating = [0.0; 4];
        for u in &self.unbalance {
            let (fx, fy) = u.force_n(&self.params.operating, rbp / rbg, t);
            let at = if u.body == UnbalancedBody::Pinion { 0 } else { 2 };
            rotating[at] += fx;
            rotating[at + 1] += fy;
        }
        acc[0] = (m.friction_n + m.corner_across_n + rotating[0] + sp[0]) * inv[0];
        acc[1] = (-m.normal_n + rotating[1] + sp[1]) * inv[1];
        // The operating geometry's lever arms of a run-out (`operating_mesh`).
        let (arm_p, arm_g) = if self.mesh.operating_geometry().is_some() {
            self.mesh.eccentricity_lever_arms_m(angle)
        } else {
            (0.0, 0.0)
        };
        let (lever_p, lever_g) = (rbp + arm_p, rbg + arm_g);
        acc[2] = (torque_p - lever_p * m.normal_n + m.friction_torque_pinion_nm + m.corner_torque_pinion_nm) * inv[2];
        acc[3] = (-m.friction_n - m.corner_across_n + rotating[2] + sg[0]) * inv[3];
        acc[4] = (m.normal_n + rotating[3] + sg[1]) * inv[4];
        acc[5] = (torque_g - lever_g * m.normal_n + m.friction_torque_gear_nm + m.corner_torque_gear_nm) * inv[5];
        if !self.unbalance.is_empty() {
            self.mass_centres(t, q, v, acc);
        }
        m
    }

    /// Replaces the accelerations of a body whose mass centre sits off its
    /// axis (mass-centre unbalances) by Newton–Euler's
    /// ([`super::unbalance::apply_mass_centres`]).
    fn mass_centres(&self, t: f64, q: &[f64], v: &[f64], acc: &mut [f64]) {
        let inv = &self.inverse_mass;
        let body = |body, at: usize, sense| PlanarBody {
            body,
            at: [at, at + 1, at + 2],
            mass_kg: 1.0 / inv[at],
            inertia_kg_m2: 1.0 / inv[at + 2],
            sense,
        };
        let ratio = self.mesh.pinion_base_radius_m / self.mesh.gear_base_radius_m;
        let bodies = [
            body(UnbalancedBody::Pinion, 0, 1.0),
            body(UnbalancedBody::Gear, 3, -ratio),
        ];
        apply_mass_centres(&self.unbalance, &self.params.operating, t, (q, v), &bodies, acc);
    }

    /// Mass matrix of the six gear-pair coordinates.
    pub(crate) fn pair_mass(&self) -> [f64; 6] {
        let (p, g) = (&self.params.pinion, &self.params.gear);
        [
            p.mass_kg,
            p.mass_kg,
            p.polar_inertia_kg_m2,
            g.mass_kg,
            g.mass_kg,
            g.polar_inertia_kg_m2,
        ]
    }

    /// Linear stiffness (mesh at coefficient `k_mesh`) and damping (mesh at c_m)
    /// of the six gear-pair coordinates, written into the top-left block of `k`, `c`.
    pub(crate) fn pair_linear(&self, k: &mut DMatrix<f64>, c: &mut DMatrix<f64>) {
        let (rbp, rbg) = (self.mesh.pinion_base_radius_m, self.mesh.gear_base_radius_m);
        // The supports' coupled K and C in the (x, y) block of each gear.
        for (at, s) in [(0, &self.params.pinion_support), (3, &self.params.gear_support)] {
            let (ks, cs) = (s.stiffness_matrix(), s.damping_matrix());
            for (i, j) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                k[(at + i, at + j)] += ks[(i, j)];
                c[(at + i, at + j)] += cs[(i, j)];
            }
        }
        // The ball bearings linearised at their static deflection (tangent stiffness).
        for (at, (_, kt)) in [0, 3].into_iter().zip(&self.ball_static) {
            for (i, j) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                k[(at + i, at + j)] += kt[(i, j)];
            }
        }
        // δ = wᵀ q: the mesh adds k_m w wᵀ and c_m w wᵀ.
        let w = [0.0, 1.0, rbp, 0.0, -1.0, rbg];
        for i in 0..6 {
            for j in 0..6 {
                k[(i, j)] += self.mesh.mean_stiffness_n_per_m * w[i] * w[j];
                c[(i, j)] += self.mesh.damping_n_s_per_m * w[i] * w[j];
            }
        }
    }

    /// The torsional rigid-body mode of the pair: δ = 0, no support deflection.
    pub(crate) fn pair_rigid_mode(&self, n: usize) -> DVector<f64> {
        let mut r = DVector::zeros(n);
        r[2] = 1.0 / self.mesh.pinion_base_radius_m;
        r[5] = -1.0 / self.mesh.gear_base_radius_m;
        r
    }

    /// Gear angle −φ(t) R_bp/R_bg + θ_g at (t, y), rad (its rotation is −θ).
    #[inline]
    pub fn gear_angle_rad(&self, t: f64, y: &[f64]) -> f64 {
        let ratio = self.mesh.pinion_base_radius_m / self.mesh.gear_base_radius_m;
        -self.params.operating.nominal_angle_rad(t) * ratio + y[5]
    }

    /// Force of the support of gear `g` (0 pinion, 1 gear) on its centre at
    /// displacement `u` (m) and velocity `v` (m/s), with the shaft at angle
    /// `shaft_angle_rad` (which turns the ball bearings' cages), N (LOA frame):
    /// the linear springs and dampers −K u − C v (K, C coupled 2×2,
    /// [`RadialSupport::force_n`]) plus the Hertzian ball
    /// bearings' force (`ball_bearing`). The contact model takes its bearing
    /// forces from here.
    #[inline]
    pub fn support_force_n(&self, g: usize, shaft_angle_rad: f64, u: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        let s = if g == 0 {
            &self.params.pinion_support
        } else {
            &self.params.gear_support
        };
        let (f, fb) = (s.force_n(u, v), set_force_n(&self.ball_bearings[g], u, shaft_angle_rad));
        [f[0] + fb[0], f[1] + fb[1]]
    }

    /// Puts Hertzian ball bearings on the pinion (`[0]`) and the gear (`[1]`)
    /// centres, beside the supports' linear springs (whose dampers stay the
    /// bearings' viscous damping), and linearises them at the static load:
    /// the mean mesh force F = T_p/R_bp along the LOA, −F ŷ on the pinion and
    /// +F ŷ on the gear (the friction, which reverses at the pitch point, left
    /// out), with the cages at 0. [`LumpedModel::linear_matrices`] — and so the
    /// eigen-analysis and the static solution's iteration matrix — then holds
    /// their tangent stiffness at that deflection. Refused where a gear's
    /// support would have no stiffness there.
    pub fn set_ball_bearings(&mut self, bearings: [Vec<BallBearing>; 2]) -> Result<(), LumpedError> {
        let load = self.params.operating.pinion_torque_nm / self.mesh.pinion_base_radius_m;
        let mut statics = [([0.0; 2], Matrix2::zeros()); 2];
        for (g, balls) in bearings.iter().enumerate() {
            if balls.is_empty() {
                continue;
            }
            let s = if g == 0 {
                &self.params.pinion_support
            } else {
                &self.params.gear_support
            };
            let linear = s.stiffness_matrix();
            let names = || {
                balls
                    .iter()
                    .map(|b| format!("`{}`", b.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let u = deflection_under(balls, &linear, static_bearing_load_n(g, load), 0.0).ok_or_else(|| {
                LumpedError::Invalid(format!(
                    "bearing(s) {}: no static deflection under the mesh force {load:.1} N",
                    names()
                ))
            })?;
            let kt = set_tangent_n_per_m(balls, u, 0.0);
            let total = linear + kt;
            if !(total.determinant() > 0.0 && total.trace() > 0.0) {
                return Err(LumpedError::Invalid(format!(
                    "bearing(s) {}: no stiffness to linearise at under the mesh force {load:.1} N \
                     (a Hertzian bearing needs a load; tangent stiffness {kt:?} N/m)",
                    names()
                )));
            }
            statics[g] = (u, kt);
        }
        self.ball_static = statics;
        self.ball_bearings = bearings;
        Ok(())
    }

    /// The Hertzian ball bearings of the pinion (`[0]`) and the gear (`[1]`).
    pub fn ball_bearings(&self) -> &[Vec<BallBearing>; 2] {
        &self.ball_bearings
    }

    /// The static deflection (x, y) of gear `g`'s centre (0 pinion, 1 gear)
    /// under the mean mesh force on its supports, m, where the ball bearings
    /// are linearised (zero without ball bearings).
    pub fn ball_static_deflection_m(&self, g: usize) -> [f64; 2] {
        self.ball_static[g.min(1)].0
    }

    /// The ball bearings' tangent stiffness at gear `g`'s static deflection, N/m.
    pub fn ball_tangent_stiffness_n_per_m(&self, g: usize) -> Matrix2<f64> {
        self.ball_static[g.min(1)].1
    }

    /// Pinion angle φ(t) + θ_p at (t, y), rad (φ(t) = Ω t without a speed schedule).
    #[inline]
    pub fn pinion_angle_rad(&self, t: f64, y: &[f64]) -> f64 {
        self.params.operating.nominal_angle_rad(t) + y[2]
    }

    /// Follows the nominal angle of `schedule` instead of Ω t (see [`super::SpeedSchedule`]).
    pub fn set_speed_schedule(&mut self, schedule: super::SpeedSchedule) {
        self.params.operating.schedule = schedule;
    }

    /// Contact mode at (t, y) (see `MeshCoupling::mode_at`).
    #[inline]
    pub fn mode_at(&self, t: f64, y: &[f64]) -> i64 {
        let angle = self.pinion_angle_rad(t, y);
        self.mesh.mode_at_shift(angle, self.mesh_shift_m(angle, y))
    }

    /// The switching phase at (t, y) (see `MeshCoupling::switch_phase`).
    #[inline]
    pub(crate) fn switch_phase_at(&self, t: f64, y: &[f64]) -> Option<f64> {
        let angle = self.pinion_angle_rad(t, y);
        self.mesh.switch_phase_at(angle, self.mesh_shift_m(angle, y))
    }

    /// The change of the centre distance a − a₀ at pinion angle φ and
    /// coordinates q, m: the distance between the displaced centres, whose
    /// relative displacement has the part u along the line of centres ê =
    /// (cos α_w, sin α_w) in the LOA frame and v across it, √((a₀ + u)² + v²) − a₀
    /// (v²/2a₀ is 5.7 nm of rig A's 12.7 µm: y_g − y_p = 37 µm, v = 35 µm), plus
    /// the run-out's radial component (`lumped::operating_mesh`).
    #[inline]
    pub fn centre_distance_change_m(&self, pinion_angle_rad: f64, q: &[f64]) -> f64 {
        let (c, s) = self.centre_line;
        let (dx, dy) = (q[3] - q[0], q[4] - q[1]);
        let a0 = self.nominal_centre_distance_m;
        let bodies = (a0 + dx * c + dy * s).hypot(dy * c - dx * s) - a0;
        bodies + self.mesh.eccentricity_centre_distance_m(pinion_angle_rad)
    }

    /// The operating centre distance a(t) at the state y, m, whether or not the
    /// mesh follows it ([`super::MeshGeometryChoice`]).
    pub fn operating_centre_distance_m(&self, t: f64, y: &[f64]) -> f64 {
        self.nominal_centre_distance_m + self.centre_distance_change_m(self.pinion_angle_rad(t, y), y)
    }

    /// a − a₀ as the mesh reads it: 0 unless it follows the operating geometry.
    #[inline]
    fn mesh_shift_m(&self, pinion_angle_rad: f64, q: &[f64]) -> f64 {
        if self.mesh.operating_geometry().is_some() {
            self.centre_distance_change_m(pinion_angle_rad, q)
        } else {
            0.0
        }
    }

    /// Makes the mesh follow the operating centre distance, with tables of
    /// `spec` (the mesh this model's TVMS was built from), or the nominal one.
    pub fn set_mesh_geometry(
        &mut self,
        choice: super::MeshGeometryChoice,
        spec: &crate::gear::MeshSpec,
        tvms: &crate::stiffness::TvmsOptions,
    ) -> Result<(), LumpedError> {
        let om = match choice {
            super::MeshGeometryChoice::Nominal => None,
            super::MeshGeometryChoice::Operating => Some(super::OperatingMesh::new(
                spec,
                tvms,
                &super::OperatingMeshOptions::default(),
            )?),
        };
        self.mesh.set_operating_geometry(om)
    }

    /// Flank approach δ (m) at the state y.
    pub fn dte_m(&self, y: &[f64]) -> f64 {
        y[1] + self.mesh.pinion_base_radius_m * y[2] - y[4] + self.mesh.gear_base_radius_m * y[5]
    }
}

impl OdeSystem for Lumped6 {
    fn dim(&self) -> usize {
        12
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.rhs_in_mode(t, y, self.mode_at(t, y), dy)
    }

    fn switch_phase(&self, t: f64, y: &[f64]) -> Option<f64> {
        self.switch_phase_at(t, y)
    }

    fn rhs_in_mode(&self, t: f64, y: &[f64], mode: i64, dy: &mut [f64]) {
        let (q, v) = y.split_at(6);
        let (dq, dv) = dy.split_at_mut(6);
        dq.copy_from_slice(v);
        let torque = self.params.operating.pinion_torque_nm;
        self.pair_accelerations(t, q, v, mode, torque, self.gear_torque_nm, dv);
        if let Some(g) = &self.governor {
            g.apply(q, v, dv);
        }
    }
}

impl LumpedModel for Lumped6 {
    fn dof_names(&self) -> Vec<String> {
        DOF_NAMES.iter().map(|s| s.to_string()).collect()
    }

    fn mass_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&DVector::from_row_slice(&self.pair_mass()))
    }

    fn linear_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let mut k = DMatrix::zeros(6, 6);
        let mut c = DMatrix::zeros(6, 6);
        self.pair_linear(&mut k, &mut c);
        (k, c)
    }

    fn external_force(&self) -> DVector<f64> {
        let mut f = DVector::zeros(6);
        f[2] = self.params.operating.pinion_torque_nm;
        f[5] = self.gear_torque_nm;
        f
    }

    fn rigid_modes(&self) -> Vec<DVector<f64>> {
        vec![self.pair_rigid_mode(6)]
    }

    fn mesh(&self) -> &MeshCoupling {
        &self.mesh
    }

    fn operating(&self) -> &OperatingPoint {
        &self.params.operating
    }

    fn probes(&self, t: f64, y: &[f64], dy: &[f64]) -> Probes {
        let m = self.pair_accelerations_load(t, y);
        Probes {
            pinion_acc_x: dy[6],
            pinion_acc_y: dy[7],
            dte_m: self.dte_m(y),
            mesh_force_n: m.normal_n,
            pinion_angle_rad: self.pinion_angle_rad(t, y),
        }
    }
}

impl Lumped6 {
    fn pair_accelerations_load(&self, t: f64, y: &[f64]) -> MeshLoad {
        let mut acc = [0.0; 6];
        self.pair_accelerations(t, &y[..6], &y[6..12], self.mode_at(t, y), 0.0, 0.0, &mut acc)
    }
}
