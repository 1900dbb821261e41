//! The spatial gear pair shared by the 12-DOF (seed 002, fourth model) and
//! 18-DOF (seed 003) models: per gear the lateral x, y, the rocking φ, the
//! rotation θ and the yawing ψ, plus what each model adds (bearing housings;
//! motor and load inertias), all joined by linear spring-dampers (or Hertzian
//! ball bearings, below).
//!
//! Coordinates (rig A sheet frame; z along the shafts from the gears' common
//! mid-plane): a gear's centre line is displaced by x(z) = x + z ψ and
//! y(z) = y + z φ, so φ and ψ are the slopes it takes in the y and x
//! directions (φ = −α_x, ψ = α_y for small rotations α about x and y). The
//! first ten coordinates are always
//! q = (x_p, y_p, φ_p, θ_p, ψ_p, x_g, y_g, φ_g, θ_g, ψ_g, …).
//!
//! Slice s at axial offset L_s (`MeshStiffness::slice_offset_m`) has the
//! approach δ_s = δ + L_s (φ_p − φ_g), δ = y_p + R_bp θ_p − y_g + R_bg θ_g
//! (seed 003's δ_i in this frame, where the LOA is y: its cos α_r / sin α_r
//! projections become 1 / 0). Its force F_s and friction f_s load the rocking
//! and yawing with the moments Σ F_s L_s and Σ f_s L_s (seed 003's T_φ, T_ψ).
//! A bearing at z_j pushes back on x + z_j ψ and y + z_j φ (seed 003's N_kxj,
//! N_kzj), relative to its housing where there is one, with its 2×2 K and C
//! (coupled where the scene couples x and y, `Spring::bearing`). The spinning discs
//! couple rocking and yawing gyroscopically (linearised Euler equations):
//! I_d φ̈ − I_p ω ψ̇ = Q_φ, I_d ψ̈ + I_p ω φ̇ = Q_ψ, ω = Ω for the pinion and
//! −Ω z_p/z_g for the gear.
//!
//! A Hertzian ball bearing at z_j ([`SpatialBall`], the law of
//! [`super::ball_bearing`]) takes the inner race's displacement
//! (x + z_j ψ − X, y + z_j φ − Y) relative to its housing (X, Y; zero on
//! ground) and loads the same coordinates with its force; it is linearised at
//! its share of the mean mesh force by the lever rule on the rigid shaft (the
//! mesh's moment across the face, zero for a disc midway between its bearings,
//! left out).

use nalgebra::{DMatrix, DVector, Matrix2};

use super::ball_bearing::{deflection_under, BallBearing};
use super::governor::SpeedGovernor;
use super::lumped12::Lumped12Params;
use super::lumped18::Lumped18Params;
use super::mesh_force::{Approach, ApproachParts, MeshCoupling, StiffnessSource};
use super::unbalance::{apply_mass_centres, MassUnbalance, PlanarBody, UnbalancedBody};
use super::{
    equivalent_mass_kg, GearBody, LumpedError, LumpedModel, MeshParams, OperatingPoint, Probes, RadialSupport,
};
use crate::solve::OdeSystem;

pub(crate) const XP: usize = 0;
pub(crate) const YP: usize = 1;
pub(crate) const PHIP: usize = 2;
pub(crate) const THP: usize = 3;
pub(crate) const PSIP: usize = 4;
pub(crate) const XG: usize = 5;
pub(crate) const YG: usize = 6;
pub(crate) const PHIG: usize = 7;
pub(crate) const THG: usize = 8;
pub(crate) const PSIG: usize = 9;
/// Coordinates every spatial model has.
pub(crate) const BASE: usize = 10;
pub(crate) const BASE_NAMES: [&str; BASE] = [
    "x_p", "y_p", "phi_p", "theta_p", "psi_p", "x_g", "y_g", "phi_g", "theta_g", "psi_g",
];

/// A spring-damper on a linear combination of up to three coordinates:
/// d = Σ c_i q_{n_i}, force k d + c ḋ, generalised forces −a_j (k d + c ḋ)
/// on the combination e = Σ a_j q_{m_j} it acts along (`at`; the same as d for
/// a plain spring, another for the cross terms k_xy, k_yx of a coupled bearing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Spring {
    pub index: [usize; 3],
    pub coef: [f64; 3],
    /// The combination the force acts along (indices, coefficients).
    pub at: ([usize; 3], [f64; 3]),
    pub k: f64,
    pub c: f64,
}

impl Spring {
    /// A spring on one coordinate (to ground).
    pub fn grounded(i: usize, k: f64, c: f64) -> Self {
        Self::on([i, i, i], [1.0, 0.0, 0.0], k, c)
    }

    /// A spring on the combination (`index`, `coef`) acting along it.
    fn on(index: [usize; 3], coef: [f64; 3], k: f64, c: f64) -> Self {
        Spring {
            index,
            coef,
            at: (index, coef),
            k,
            c,
        }
    }

    /// The springs of a bearing at z on the gear coordinates (x, y, φ, ψ), to
    /// the housing coordinates (hx, hy) or to ground: on the deflections
    /// d_x = x + z ψ − hx, d_y = y + z φ − hy, the force −K d − C ḋ with the
    /// support's coupled K, C (an x and a y spring, and the cross terms K_xy,
    /// K_yx, C_xy, C_yx as springs on d_y acting along d_x and back where the
    /// support couples).
    pub fn bearing(z: f64, b: &RadialSupport, gear: [usize; 4], housing: Option<(usize, usize)>) -> Vec<Spring> {
        let [x, y, phi, psi] = gear;
        let (hx, hy, hc) = housing.map_or((x, y, 0.0), |(hx, hy)| (hx, hy, -1.0));
        let (dx, dy) = ([x, psi, hx], [y, phi, hy]);
        let coef = [1.0, z, hc];
        let mut springs = vec![
            Self::on(dx, coef, b.kx_n_per_m, b.cx_n_s_per_m),
            Self::on(dy, coef, b.ky_n_per_m, b.cy_n_s_per_m),
        ];
        let ([kxy, kyx], [cxy, cyx]) = (b.k_cross_n_per_m, b.c_cross_n_s_per_m);
        for (from, along, k, c) in [(dy, dx, kxy, cxy), (dx, dy, kyx, cyx)] {
            if k != 0.0 || c != 0.0 {
                springs.push(Spring {
                    index: from,
                    coef,
                    at: (along, coef),
                    k,
                    c,
                });
            }
        }
        springs
    }

    /// A torsional coupling between coordinates a and b.
    pub fn torsion(a: usize, b: usize, k: f64, c: f64) -> Self {
        Self::on([a, b, b], [1.0, -1.0, 0.0], k, c)
    }
}

/// What a concrete model adds to the spatial pair: its coordinates and springs.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    pub names: Vec<&'static str>,
    pub mass: Vec<f64>,
    pub springs: Vec<Spring>,
    /// Coordinate the input torque acts on (θ_p or the motor's).
    pub input: usize,
    /// Coordinate the load torque acts on (θ_g or the load's).
    pub load: usize,
    /// Acceleration channels reported beside the standard probes: (name, coordinate).
    pub extra: Vec<(&'static str, usize)>,
    /// The housing coordinates (X, Y) under bearing j of shaft g (0 pinion, 1
    /// gear), `None` for a bearing on ground.
    pub housings: [[Option<(usize, usize)>; 2]; 2],
}

impl Layout {
    /// The ten gear coordinates' masses (diametral inertias in kg·m²) and no springs yet.
    pub fn base(pinion: &GearBody, gear: &GearBody, diametral: (f64, f64)) -> Result<Self, LumpedError> {
        super::positive("pinion diametral inertia", diametral.0)?;
        super::positive("gear diametral inertia", diametral.1)?;
        let (bp, bg, (dp, dg)) = (pinion, gear, diametral);
        Ok(Layout {
            names: BASE_NAMES.to_vec(),
            mass: vec![
                bp.mass_kg,
                bp.mass_kg,
                dp,
                bp.polar_inertia_kg_m2,
                dp,
                bg.mass_kg,
                bg.mass_kg,
                dg,
                bg.polar_inertia_kg_m2,
                dg,
            ],
            springs: Vec::new(),
            input: THP,
            load: THG,
            extra: Vec::new(),
            housings: [[None; 2]; 2],
        })
    }

    /// A shaft's two bearings must stand apart to hold its tilts.
    pub fn check_bearing_positions(shaft: &str, z_m: [f64; 2]) -> Result<(), LumpedError> {
        if z_m[0] == z_m[1] || !(z_m[0].is_finite() && z_m[1].is_finite()) {
            return Err(LumpedError::Invalid(format!(
                "{shaft} bearings must sit at two finite axial positions to hold the tilts, got {z_m:?}"
            )));
        }
        Ok(())
    }

    /// Appends a coordinate of mass `m`; returns its index.
    pub fn add(&mut self, name: &'static str, m: f64) -> usize {
        self.names.push(name);
        self.mass.push(m);
        self.mass.len() - 1
    }
}

/// The parameters a spatial model was built from.
// Built once per model and never copied in a step: the 18-DOF variant's
// extra housings (a few hundred bytes) are not worth a box in the API.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum SpatialParams {
    /// Seed 002's fourth model (12 DOF).
    Twelve(Lumped12Params),
    /// Seed 003's model (18 DOF).
    Eighteen(Lumped18Params),
}

impl SpatialParams {
    /// Gear bodies, mesh and operating point, whichever the model.
    fn common(&self) -> (&GearBody, &GearBody, &MeshParams, &OperatingPoint, bool) {
        match self {
            SpatialParams::Twelve(p) => (&p.pinion, &p.gear, &p.mesh, &p.operating, p.gyroscopic),
            SpatialParams::Eighteen(p) => (&p.pinion, &p.gear, &p.mesh, &p.operating, p.gyroscopic),
        }
    }
}

/// A Hertzian ball bearing of a spatial model (see the module notes).
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialBall {
    /// The law.
    pub law: BallBearing,
    /// Axial position from the gear mid-plane, m.
    pub z_m: f64,
    /// The shaft: 0 pinion, 1 gear.
    pub shaft: usize,
    /// The gear's (x, y, φ, ψ) coordinates.
    gear: [usize; 4],
    /// The housing's (X, Y) coordinates (None: on ground).
    housing: Option<(usize, usize)>,
    /// Static deflection of the inner race (m) and the tangent stiffness there (N/m).
    static_point: ([f64; 2], Matrix2<f64>),
}

impl SpatialBall {
    /// The inner race's displacement relative to the outer race, m.
    #[inline]
    fn deflection(&self, q: &[f64]) -> [f64; 2] {
        let [x, y, phi, psi] = self.gear;
        let (hx, hy) = self.housing.map_or((0.0, 0.0), |(a, b)| (q[a], q[b]));
        [q[x] + self.z_m * q[psi] - hx, q[y] + self.z_m * q[phi] - hy]
    }

    /// The coefficients of the x and y deflections on the coordinates:
    /// (index, coefficient) triples, as [`Spring::bearing`] has them.
    fn coefficients(&self) -> [[(usize, f64); 3]; 2] {
        let [x, y, phi, psi] = self.gear;
        let (hx, hy, hc) = self.housing.map_or((x, y, 0.0), |(a, b)| (a, b, -1.0));
        [
            [(x, 1.0), (psi, self.z_m), (hx, hc)],
            [(y, 1.0), (phi, self.z_m), (hy, hc)],
        ]
    }

    /// The static deflection (x, y) of the inner race, m.
    pub fn static_deflection_m(&self) -> [f64; 2] {
        self.static_point.0
    }

    /// The tangent stiffness at the static deflection, N/m.
    pub fn tangent_stiffness_n_per_m(&self) -> Matrix2<f64> {
        self.static_point.1
    }
}

/// A spatial gear-pair model (the 12- and 18-DOF models are this type).
#[derive(Debug, Clone)]
pub struct SpatialPair {
    /// Parameters as given.
    pub params: SpatialParams,
    /// The mesh element (sliced when the TVMS is).
    pub mesh: MeshCoupling,
    /// Load torque, N·m (balanced on the mean friction loss).
    pub gear_torque_nm: f64,
    /// Regulation of the mean rotation.
    pub governor: Option<SpeedGovernor>,
    /// Mass unbalances of the pinion and the gear, at their centres (default none).
    pub unbalance: Vec<MassUnbalance>,
    /// Hertzian ball bearings (default none; see [`SpatialPair::set_ball_bearings`]).
    balls: Vec<SpatialBall>,
    layout: Layout,
    operating: OperatingPoint,
    gyroscopic: bool,
    polar_inertia_kg_m2: (f64, f64),
}

impl SpatialPair {
    pub(crate) fn build(
        params: SpatialParams,
        layout: Layout,
        stiffness: StiffnessSource,
    ) -> Result<Self, LumpedError> {
        let (pinion, gear, mesh_params, operating, gyroscopic) = params.common();
        pinion.check("pinion")?;
        gear.check("gear")?;
        mesh_params.check()?;
        operating.check()?;
        for (i, m) in layout.mass.iter().enumerate() {
            super::positive(&format!("mass of {}", layout.names[i]), *m)?;
        }
        let (operating, gyroscopic) = (*operating, gyroscopic);
        let polar = (pinion.polar_inertia_kg_m2, gear.polar_inertia_kg_m2);
        let m_e = equivalent_mass_kg(stiffness.base_radii_m(), polar.0, polar.1);
        let mut mesh = MeshCoupling::new(
            stiffness,
            mesh_params.damping_ratio,
            m_e,
            mesh_params.friction_coefficient,
            mesh_params.backlash_m,
            operating.pinion_speed_rad_s,
        );
        mesh.set_corner_contact(mesh_params.corner_contact);
        let gear_torque_nm = mesh.balanced_load_torque_nm(operating.pinion_torque_nm);
        let mut model = SpatialPair {
            params,
            mesh,
            gear_torque_nm,
            governor: None,
            unbalance: Vec::new(),
            balls: Vec::new(),
            layout,
            operating,
            gyroscopic,
            polar_inertia_kg_m2: polar,
        };
        let rigid = model.rigid_modes().remove(0);
        model.governor = SpeedGovernor::new(&rigid, &model.mass_matrix(), operating.speed_control_hz);
        Ok(model)
    }

    /// Makes bearing j (axial order) of shaft g (0 pinion, 1 gear) Hertzian
    /// where `laws[g][j]` is given (its linear springs, zero, stay as its
    /// dampers), linearised at its share of the mean mesh force F = T_p/R_bp
    /// (−F ŷ on the pinion, +F ŷ on the gear, at the mid-plane) by the lever
    /// rule, with the cage at 0.
    pub fn set_ball_bearings(&mut self, laws: [[Option<BallBearing>; 2]; 2]) -> Result<(), LumpedError> {
        let force = self.operating.pinion_torque_nm / self.mesh.pinion_base_radius_m;
        let positions = match &self.params {
            SpatialParams::Twelve(p) => [p.pinion_bearings.bearing_z_m, p.gear_bearings.bearing_z_m],
            SpatialParams::Eighteen(p) => [p.pinion_shaft.bearing_z_m, p.gear_shaft.bearing_z_m],
        };
        let mut balls = Vec::new();
        for (g, shaft) in laws.into_iter().enumerate() {
            let z = positions[g];
            let load = if g == 0 { -force } else { force };
            for (j, law) in shaft.into_iter().enumerate() {
                let Some(law) = law else { continue };
                // The bearing's share of the load at z = 0: z_other / (z_other − z_j).
                let share = load * z[1 - j] / (z[1 - j] - z[j]);
                let u = deflection_under(std::slice::from_ref(&law), &Matrix2::zeros(), [0.0, share], 0.0).ok_or_else(
                    || {
                        LumpedError::Invalid(format!(
                            "bearing `{}`: no static deflection under its {share:.1} N share of the mesh force",
                            law.name
                        ))
                    },
                )?;
                let kt = law.tangent_stiffness_n_per_m(u[0], u[1], 0.0);
                if !(kt.determinant() > 0.0 && kt.trace() > 0.0) {
                    return Err(LumpedError::Invalid(format!(
                        "bearing `{}`: no stiffness to linearise at under its {share:.1} N share of the mesh force \
                         (tangent stiffness {kt:?} N/m)",
                        law.name
                    )));
                }
                let gear = if g == 0 {
                    [XP, YP, PHIP, PSIP]
                } else {
                    [XG, YG, PHIG, PSIG]
                };
                balls.push(SpatialBall {
                    law,
                    z_m: z[j],
                    shaft: g,
                    gear,
                    housing: self.layout.housings[g][j],
                    static_point: (u, kt),
                });
            }
        }
        self.balls = balls;
        Ok(())
    }

    /// The Hertzian ball bearings.
    pub fn ball_bearings(&self) -> &[SpatialBall] {
        &self.balls
    }

    /// Number of coordinates.
    fn n(&self) -> usize {
        self.layout.mass.len()
    }

    /// Follows the nominal angle of `schedule` instead of Ω t (see [`super::SpeedSchedule`]).
    pub fn set_speed_schedule(&mut self, schedule: super::SpeedSchedule) {
        self.operating.schedule = schedule;
    }

    /// Pinion angle φ(t) + θ_p, rad (φ(t) = Ω t without a speed schedule).
    #[inline]
    pub fn pinion_angle_rad(&self, t: f64, y: &[f64]) -> f64 {
        self.operating.nominal_angle_rad(t) + y[THP]
    }

    /// The approach at the mid-plane and its slope across the face.
    #[inline]
    fn approach(&self, q: &[f64], v: &[f64]) -> Approach {
        let (rbp, rbg) = (self.mesh.pinion_base_radius_m, self.mesh.gear_base_radius_m);
        Approach {
            delta_m: q[YP] + rbp * q[THP] - q[YG] + rbg * q[THG],
            slope: q[PHIP] - q[PHIG],
            rate_m_per_s: v[YP] + rbp * v[THP] - v[YG] + rbg * v[THG],
            slope_rate_per_s: v[PHIP] - v[PHIG],
            parts: Some(ApproachParts {
                rolling_m: rbp * q[THP] + rbg * q[THG],
                across_m: q[XP] - q[XG],
            }),
        }
    }

    /// Accelerations with the contact mode held; returns the normal mesh force.
    fn accelerations(&self, t: f64, q: &[f64], v: &[f64], mode: i64, acc: &mut [f64]) -> f64 {
        let f = acc;
        f.fill(0.0);
        for s in &self.layout.springs {
            let (mut d, mut r) = (0.0, 0.0);
            for i in 0..3 {
                d += s.coef[i] * q[s.index[i]];
                r += s.coef[i] * v[s.index[i]];
            }
            let force = s.k * d + s.c * r;
            let (at, along) = s.at;
            for i in 0..3 {
                f[at[i]] -= along[i] * force;
            }
        }
        if !self.balls.is_empty() {
            let shaft_angles = [
                self.pinion_angle_rad(t, q),
                -self.operating.nominal_angle_rad(t) * self.mesh.pinion_base_radius_m / self.mesh.gear_base_radius_m
                    + q[THG],
            ];
            for b in &self.balls {
                let [dx, dy] = b.deflection(q);
                let fb = b.law.force_n(dx, dy, b.law.cage_angle_rad(shaft_angles[b.shaft]));
                for (row, fi) in b.coefficients().iter().zip(fb) {
                    for &(i, c) in row {
                        f[i] += c * fi;
                    }
                }
            }
        }
        let m = self.mesh.load(self.pinion_angle_rad(t, q), mode, &self.approach(q, v));
        let (rbp, rbg) = (self.mesh.pinion_base_radius_m, self.mesh.gear_base_radius_m);
        let (across, across_moment) = (
            m.friction_n + m.corner_across_n,
            m.friction_moment_nm + m.corner_across_moment_nm,
        );
        f[XP] += across;
        f[YP] -= m.normal_n;
        f[PHIP] -= m.normal_moment_nm;
        f[PSIP] += across_moment;
        f[THP] += -rbp * m.normal_n + m.friction_torque_pinion_nm + m.corner_torque_pinion_nm;
        f[XG] -= across;
        f[YG] += m.normal_n;
        f[PHIG] += m.normal_moment_nm;
        f[PSIG] -= across_moment;
        f[THG] += -rbg * m.normal_n + m.friction_torque_gear_nm + m.corner_torque_gear_nm;
        for u in &self.unbalance {
            let (fx, fy) = u.force_n(&self.operating, rbp / rbg, t);
            let (ix, iy) = if u.body == UnbalancedBody::Pinion {
                (XP, YP)
            } else {
                (XG, YG)
            };
            f[ix] += fx;
            f[iy] += fy;
        }
        f[self.layout.input] += self.operating.pinion_torque_nm;
        f[self.layout.load] += self.gear_torque_nm;
        if self.gyroscopic {
            let omega = self.operating.nominal_speed_rad_s(t);
            let omega_g = -omega * rbp / rbg;
            for (phi, psi, ip, w) in [
                (PHIP, PSIP, self.polar_inertia_kg_m2.0, omega),
                (PHIG, PSIG, self.polar_inertia_kg_m2.1, omega_g),
            ] {
                f[phi] += ip * w * v[psi];
                f[psi] -= ip * w * v[phi];
            }
        }
        for (a, m) in f.iter_mut().zip(&self.layout.mass) {
            *a /= m;
        }
        if !self.unbalance.is_empty() {
            self.mass_centres(t, q, v, f);
        }
        if let Some(g) = &self.governor {
            g.apply(q, v, f);
        }
        m.normal_n
    }

    /// Replaces the in-plane accelerations (x, y, θ) of a disc whose mass
    /// centre sits off its axis (mass-centre unbalances) by Newton–Euler's
    /// ([`super::unbalance`]); its tilts keep theirs (the offset is in the
    /// disc's plane: its tilt coupling, through the products of inertia, is
    /// second order in U and left out). `acc` holds force over mass.
    fn mass_centres(&self, t: f64, q: &[f64], v: &[f64], acc: &mut [f64]) {
        let mass = &self.layout.mass;
        let body = |body, at: [usize; 3], sense| PlanarBody {
            body,
            at,
            mass_kg: mass[at[0]],
            inertia_kg_m2: mass[at[2]],
            sense,
        };
        let ratio = self.mesh.pinion_base_radius_m / self.mesh.gear_base_radius_m;
        let bodies = [
            body(UnbalancedBody::Pinion, [XP, YP, THP], 1.0),
            body(UnbalancedBody::Gear, [XG, YG, THG], -ratio),
        ];
        apply_mass_centres(&self.unbalance, &self.operating, t, (q, v), &bodies, acc);
    }
}

impl OdeSystem for SpatialPair {
    fn dim(&self) -> usize {
        2 * self.n()
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let mode = self.mesh.mode_at(self.pinion_angle_rad(t, y));
        self.rhs_in_mode(t, y, mode, dy)
    }

    fn switch_phase(&self, t: f64, y: &[f64]) -> Option<f64> {
        self.mesh.switch_phase(self.pinion_angle_rad(t, y))
    }

    fn rhs_in_mode(&self, t: f64, y: &[f64], mode: i64, dy: &mut [f64]) {
        let n = self.n();
        let (q, v) = y.split_at(n);
        let (dq, dv) = dy.split_at_mut(n);
        dq.copy_from_slice(v);
        self.accelerations(t, q, v, mode, dv);
    }
}

impl LumpedModel for SpatialPair {
    fn dof_names(&self) -> Vec<String> {
        self.layout.names.iter().map(|s| s.to_string()).collect()
    }

    fn mass_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&DVector::from_row_slice(&self.layout.mass))
    }

    fn linear_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.n();
        let mut k = DMatrix::zeros(n, n);
        let mut c = DMatrix::zeros(n, n);
        for s in &self.layout.springs {
            let (at, along) = s.at;
            for a in 0..3 {
                for b in 0..3 {
                    let w = along[a] * s.coef[b];
                    k[(at[a], s.index[b])] += s.k * w;
                    c[(at[a], s.index[b])] += s.c * w;
                }
            }
        }
        // The Hertzian bearings at their tangent stiffness: K_t[a][b] c_a c_bᵀ.
        for b in &self.balls {
            let (kt, rows) = (b.static_point.1, b.coefficients());
            for (a, ra) in rows.iter().enumerate() {
                for (bb, rb) in rows.iter().enumerate() {
                    for &(i, ci) in ra {
                        for &(j, cj) in rb {
                            k[(i, j)] += kt[(a, bb)] * ci * cj;
                        }
                    }
                }
            }
        }
        // The mesh at its mean stiffness, spread evenly over the slices (those of a
        // healthy tooth are equal): k̄ w wᵀ for δ and k̄ ⟨L²⟩ (φ_p − φ_g)² for the slope.
        let (rbp, rbg) = (self.mesh.pinion_base_radius_m, self.mesh.gear_base_radius_m);
        let (km, cm) = (self.mesh.mean_stiffness_n_per_m, self.mesh.damping_n_s_per_m);
        let second_moment = self.mesh.slice_second_moment_m2();
        let mut w = vec![0.0; n];
        (w[YP], w[THP], w[YG], w[THG]) = (1.0, rbp, -1.0, rbg);
        let mut wt = vec![0.0; n];
        (wt[PHIP], wt[PHIG]) = (1.0, -1.0);
        for i in 0..n {
            for j in 0..n {
                let e = w[i] * w[j] + second_moment * wt[i] * wt[j];
                k[(i, j)] += km * e;
                c[(i, j)] += cm * e;
            }
        }
        (k, c)
    }

    fn external_force(&self) -> DVector<f64> {
        let mut f = DVector::zeros(self.n());
        f[self.layout.input] += self.operating.pinion_torque_nm;
        f[self.layout.load] += self.gear_torque_nm;
        f
    }

    fn rigid_modes(&self) -> Vec<DVector<f64>> {
        let mut r = DVector::zeros(self.n());
        let (rbp, rbg) = (self.mesh.pinion_base_radius_m, self.mesh.gear_base_radius_m);
        (r[THP], r[THG]) = (1.0 / rbp, -1.0 / rbg);
        (r[self.layout.input], r[self.layout.load]) = (1.0 / rbp, -1.0 / rbg);
        vec![r]
    }

    fn mesh(&self) -> &MeshCoupling {
        &self.mesh
    }

    fn operating(&self) -> &OperatingPoint {
        &self.operating
    }

    fn probes(&self, t: f64, y: &[f64], dy: &[f64]) -> Probes {
        let n = self.n();
        let (q, v) = y.split_at(n);
        let mut acc = vec![0.0; n];
        let mode = self.mesh.mode_at(self.pinion_angle_rad(t, y));
        let force = self.accelerations(t, q, v, mode, &mut acc);
        Probes {
            pinion_acc_x: dy[n + XP],
            pinion_acc_y: dy[n + YP],
            dte_m: self.approach(q, v).delta_m,
            mesh_force_n: force,
            pinion_angle_rad: self.pinion_angle_rad(t, y),
        }
    }

    fn extra_channels(&self) -> Vec<(String, String, String)> {
        self.layout
            .extra
            .iter()
            .map(|(name, _)| (name.to_string(), "acceleration".to_string(), "m/s^2".to_string()))
            .collect()
    }

    fn extra_probes(&self, _t: f64, _y: &[f64], dy: &[f64], out: &mut Vec<f64>) {
        let n = self.n();
        out.extend(self.layout.extra.iter().map(|(_, i)| dy[n + i]));
    }
}
