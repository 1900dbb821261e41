//! Parameter blocks shared by the lumped models (SI; each field gives its unit).

use std::f64::consts::PI;

use nalgebra::Matrix2;

use super::LumpedError;
use crate::gear::{GearSpec, MeshGeometry, MeshSpec};

/// Mass and polar inertia of a rigid gear body (gear, hub and its share of shaft).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearBody {
    /// Mass, kg (rig A pinion 0.22, gear 1.9).
    pub mass_kg: f64,
    /// Polar moment of inertia about the shaft, kg·m² (rig A pinion 4.86e-5, gear 3.51e-3).
    pub polar_inertia_kg_m2: f64,
}

impl GearBody {
    pub(crate) fn check(&self, what: &str) -> Result<(), LumpedError> {
        positive(&format!("{what} mass"), self.mass_kg)?;
        positive(&format!("{what} polar inertia"), self.polar_inertia_kg_m2)
    }
}

/// Linear spring-dampers in x (across the LOA) and y (along it), possibly
/// coupled: the force on the gear centre is F = −K [x y]ᵀ − C [ẋ ẏ]ᵀ with
/// K = [[kx, kxy], [kyx, ky]] and C likewise (the scene's `<stiffness_matrix
/// xx xy yx yy/>` and `<damping_matrix/>`; the scene's bearing frame is the
/// models' LOA frame, so they enter unrotated). K and C need not be
/// symmetric: the scene requires their symmetric parts positive definite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialSupport {
    /// Stiffness in x, K_xx, N/m (rig A: 1e8).
    pub kx_n_per_m: f64,
    /// Stiffness in y, K_yy, N/m (rig A: 1e8).
    pub ky_n_per_m: f64,
    /// Damping in x, C_xx, N·s/m (rig A pinion 800, gear 2000).
    pub cx_n_s_per_m: f64,
    /// Damping in y, C_yy, N·s/m (rig A pinion 800, gear 2000).
    pub cy_n_s_per_m: f64,
    /// Off-diagonal stiffness (K_xy, K_yx): the x force per y displacement and
    /// the y force per x displacement, N/m (default 0: uncoupled).
    pub k_cross_n_per_m: [f64; 2],
    /// Off-diagonal damping (C_xy, C_yx), N·s/m (default 0: uncoupled).
    pub c_cross_n_s_per_m: [f64; 2],
}

impl RadialSupport {
    /// The same stiffness (N/m) and damping (N·s/m) in x and y.
    pub fn isotropic(stiffness_n_per_m: f64, damping_n_s_per_m: f64) -> Self {
        Self::diagonal([stiffness_n_per_m; 2], [damping_n_s_per_m; 2])
    }

    /// Uncoupled stiffness (kx, ky), N/m, and damping (cx, cy), N·s/m.
    pub fn diagonal(stiffness_n_per_m: [f64; 2], damping_n_s_per_m: [f64; 2]) -> Self {
        RadialSupport {
            kx_n_per_m: stiffness_n_per_m[0],
            ky_n_per_m: stiffness_n_per_m[1],
            cx_n_s_per_m: damping_n_s_per_m[0],
            cy_n_s_per_m: damping_n_s_per_m[1],
            k_cross_n_per_m: [0.0; 2],
            c_cross_n_s_per_m: [0.0; 2],
        }
    }

    /// The coupled stiffness K (N/m) and damping C (N·s/m) in the LOA frame.
    pub fn from_matrices(stiffness_n_per_m: &Matrix2<f64>, damping_n_s_per_m: &Matrix2<f64>) -> Self {
        let (k, c) = (stiffness_n_per_m, damping_n_s_per_m);
        RadialSupport {
            kx_n_per_m: k[(0, 0)],
            ky_n_per_m: k[(1, 1)],
            cx_n_s_per_m: c[(0, 0)],
            cy_n_s_per_m: c[(1, 1)],
            k_cross_n_per_m: [k[(0, 1)], k[(1, 0)]],
            c_cross_n_s_per_m: [c[(0, 1)], c[(1, 0)]],
        }
    }

    /// K, N/m.
    pub fn stiffness_matrix(&self) -> Matrix2<f64> {
        let [xy, yx] = self.k_cross_n_per_m;
        Matrix2::new(self.kx_n_per_m, xy, yx, self.ky_n_per_m)
    }

    /// C, N·s/m.
    pub fn damping_matrix(&self) -> Matrix2<f64> {
        let [xy, yx] = self.c_cross_n_s_per_m;
        Matrix2::new(self.cx_n_s_per_m, xy, yx, self.cy_n_s_per_m)
    }

    /// Whether K and C are diagonal (no x–y coupling).
    pub fn is_diagonal(&self) -> bool {
        self.k_cross_n_per_m == [0.0; 2] && self.c_cross_n_s_per_m == [0.0; 2]
    }

    /// The force −K u − C v on the gear centre at displacement `u` (m) and
    /// velocity `v` (m/s), N.
    #[inline]
    pub fn force_n(&self, u: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        let ([kxy, kyx], [cxy, cyx]) = (self.k_cross_n_per_m, self.c_cross_n_s_per_m);
        [
            -self.kx_n_per_m * u[0] - kxy * u[1] - self.cx_n_s_per_m * v[0] - cxy * v[1],
            -kyx * u[0] - self.ky_n_per_m * u[1] - cyx * v[0] - self.cy_n_s_per_m * v[1],
        ]
    }

    /// Two supports side by side (parallel springs and dampers): K and C add.
    pub fn plus(&self, other: &RadialSupport) -> Self {
        Self::from_matrices(
            &(self.stiffness_matrix() + other.stiffness_matrix()),
            &(self.damping_matrix() + other.damping_matrix()),
        )
    }

    /// Stiffness and damping multiplied by `factor` (a support shared by bearings).
    pub fn scaled(&self, factor: f64) -> Self {
        Self::from_matrices(&(self.stiffness_matrix() * factor), &(self.damping_matrix() * factor))
    }

    pub(crate) fn check(&self, what: &str) -> Result<(), LumpedError> {
        for (name, v) in [
            ("kx", self.kx_n_per_m),
            ("ky", self.ky_n_per_m),
            ("cx", self.cx_n_s_per_m),
            ("cy", self.cy_n_s_per_m),
        ] {
            non_negative(&format!("{what} {name}"), v)?;
        }
        let cross = self.k_cross_n_per_m.iter().chain(&self.c_cross_n_s_per_m);
        if !cross.clone().all(|v| v.is_finite()) {
            return Err(LumpedError::Invalid(format!(
                "{what} off-diagonal stiffness and damping must be finite"
            )));
        }
        // The symmetric parts must not be indefinite (a spring that feeds energy in).
        for (name, m) in [
            ("stiffness", self.stiffness_matrix()),
            ("damping", self.damping_matrix()),
        ] {
            let sym = (m + m.transpose()) * 0.5;
            if sym.determinant() < -1e-12 * sym.trace().powi(2) {
                return Err(LumpedError::Invalid(format!(
                    "{what} {name}: its symmetric part {sym:?} is indefinite"
                )));
            }
        }
        Ok(())
    }
}

/// A torsional spring-damper between two rotating inertias (coupling, shaft).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionalCoupling {
    /// Torsional stiffness, N·m/rad (seed 002 Table 2: 1e4).
    pub stiffness_nm_per_rad: f64,
    /// Torsional damping, N·m·s/rad (seed 002 Table 2: 10).
    pub damping_nm_s_per_rad: f64,
}

impl TorsionalCoupling {
    pub(crate) fn check(&self, what: &str) -> Result<(), LumpedError> {
        positive(&format!("{what} stiffness"), self.stiffness_nm_per_rad)?;
        non_negative(&format!("{what} damping"), self.damping_nm_s_per_rad)
    }
}

/// Mesh properties beyond the stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshParams {
    /// Mesh damping ratio ζ, dimensionless (rig A: 0.07); c_m = 2ζ√(k̄ m_e).
    pub damping_ratio: f64,
    /// Flank friction coefficient μ, dimensionless (default 0: no friction).
    pub friction_coefficient: f64,
    /// Backlash along the LOA, m (default `None`: back flanks never touch).
    pub backlash_m: Option<f64>,
    /// Tip-corner (extended) contact of the pairs just beyond the path of
    /// contact (default true; false: only the path's pairs carry load, as in
    /// the seed papers; [`super::corner_contact`]).
    pub corner_contact: bool,
}

impl Default for MeshParams {
    fn default() -> Self {
        MeshParams {
            damping_ratio: 0.07,
            friction_coefficient: 0.0,
            backlash_m: None,
            corner_contact: true,
        }
    }
}

impl MeshParams {
    pub(crate) fn check(&self) -> Result<(), LumpedError> {
        non_negative("mesh damping ratio", self.damping_ratio)?;
        non_negative("friction coefficient", self.friction_coefficient)?;
        if let Some(b) = self.backlash_m {
            non_negative("backlash", b)?;
        }
        Ok(())
    }

    /// From a scene's mesh: its damping ratio; a circumferential backlash j_t > 0
    /// becomes j_t cos α_w along the LOA (0 in the scene: back flanks not modelled).
    pub fn from_mesh_spec(spec: &MeshSpec, working_pressure_angle_rad: f64, friction: Option<f64>) -> Self {
        MeshParams {
            damping_ratio: spec.damping_ratio,
            friction_coefficient: friction.unwrap_or(0.0),
            backlash_m: (spec.backlash_m > 0.0).then(|| spec.backlash_m * working_pressure_angle_rad.cos()),
            corner_contact: true,
        }
    }
}

/// Default speed-regulation bandwidth, Hz: two decades below rig A's lowest
/// elastic mode (~1.1 kHz); with friction on, the quasi-static loss estimate
/// leaves ~0.005 N·m unbalanced, which 10 Hz holds to a few mrad of pinion
/// angle (1–2 % of a mesh period) after ~0.1 s.
pub const DEFAULT_SPEED_CONTROL_HZ: f64 = 10.0;

/// The steady operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Nominal pinion speed Ω, rad/s (rig A: 1800 rpm = 188.5 rad/s).
    pub pinion_speed_rad_s: f64,
    /// Input torque on the pinion (or the motor), N·m (rig A: 40).
    pub pinion_torque_nm: f64,
    /// Bandwidth of the speed regulation that holds the mean rotation at Ω t
    /// (motor and brake controllers; see `governor`), Hz (default 10; 0: none).
    pub speed_control_hz: f64,
    /// Slow variation of the speed about Ω and the angle at t = 0 (default
    /// none: the pinion turns at Ω from angle 0). The models follow the
    /// nominal angle φ(t) of [`OperatingPoint::nominal_angle_rad`] instead of Ω t.
    pub schedule: SpeedSchedule,
}

/// A prescribed slow speed profile Ω(t) = Ω + c₁ t + c₂ t² + c₃ t³ + c₄ t⁴ and the
/// nominal angle at t = 0, as a drive's speed drifts over a recording
/// (`geartwin diagnose` fits it to the recording's tacho).
///
/// The models' coordinates are deviations from the nominal rotation φ(t) =
/// φ₀ + Ω t + c₁ t²/2 + c₂ t³/3 + c₃ t⁴/4 + c₄ t⁵/5. The reference acceleration φ̈ adds
/// the inertial forces −φ̈ R_bp M r (r the rigid mode of `governor`) to the
/// equations; they lie along M r, which is M-orthogonal to every elastic mode,
/// so the speed regulation takes them up as a rigid lag of φ̈ R_bp / ω_c²
/// (0.47 rad/s² for 1 % drift over 4 s: 1e-4 rad at 10 Hz) and the vibration is
/// unchanged; they are therefore left out.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpeedSchedule {
    /// Nominal pinion angle at t = 0, rad (default 0: tooth 0 on the pitch point).
    pub angle_at_zero_rad: f64,
    /// c₁, c₂, c₃, c₄ of Ω(t) − Ω, in rad/s², rad/s³, rad/s⁴, rad/s⁵ (default 0).
    pub drift: [f64; 4],
}

impl SpeedSchedule {
    /// A linear drift Ω(t) = Ω + a t (a in rad/s², as a scene's `speed_drift`).
    pub fn linear(drift_rad_per_s2: f64) -> Self {
        SpeedSchedule {
            angle_at_zero_rad: 0.0,
            drift: [drift_rad_per_s2, 0.0, 0.0, 0.0],
        }
    }

    /// φ(t) = φ₀ + Ω t + c₁ t²/2 + c₂ t³/3 + c₃ t⁴/4 + c₄ t⁵/5, rad, for the base speed Ω (rad/s).
    #[inline]
    pub fn angle_rad(&self, omega: f64, t: f64) -> f64 {
        let [c1, c2, c3, c4] = self.drift;
        self.angle_at_zero_rad + t * (omega + t * (c1 / 2.0 + t * (c2 / 3.0 + t * (c3 / 4.0 + t * c4 / 5.0))))
    }

    /// Ω(t) = φ̇(t), rad/s.
    #[inline]
    pub fn speed_rad_s(&self, omega: f64, t: f64) -> f64 {
        let [c1, c2, c3, c4] = self.drift;
        omega + t * (c1 + t * (c2 + t * (c3 + t * c4)))
    }

    /// Ω̇(t), rad/s².
    #[inline]
    pub fn acceleration_rad_s2(&self, t: f64) -> f64 {
        let [c1, c2, c3, c4] = self.drift;
        c1 + t * (2.0 * c2 + t * (3.0 * c3 + 4.0 * t * c4))
    }
}

impl OperatingPoint {
    /// From a speed in rpm and a torque in N·m.
    pub fn from_rpm(rpm: f64, torque_nm: f64) -> Self {
        OperatingPoint {
            pinion_speed_rad_s: rpm * 2.0 * PI / 60.0,
            pinion_torque_nm: torque_nm,
            speed_control_hz: DEFAULT_SPEED_CONTROL_HZ,
            schedule: SpeedSchedule::default(),
        }
    }

    /// Nominal pinion angle φ(t), rad (Ω t without a schedule).
    #[inline]
    pub fn nominal_angle_rad(&self, t: f64) -> f64 {
        self.schedule.angle_rad(self.pinion_speed_rad_s, t)
    }

    /// Nominal pinion speed Ω(t), rad/s.
    #[inline]
    pub fn nominal_speed_rad_s(&self, t: f64) -> f64 {
        self.schedule.speed_rad_s(self.pinion_speed_rad_s, t)
    }

    /// Nominal angular acceleration Ω̇(t), rad/s².
    #[inline]
    pub fn nominal_acceleration_rad_s2(&self, t: f64) -> f64 {
        self.schedule.acceleration_rad_s2(t)
    }

    /// Pinion shaft rate, Hz.
    pub fn shaft_rate_hz(&self) -> f64 {
        self.pinion_speed_rad_s / (2.0 * PI)
    }

    pub(crate) fn check(&self) -> Result<(), LumpedError> {
        let finite_schedule =
            self.schedule.angle_at_zero_rad.is_finite() && self.schedule.drift.iter().all(|c| c.is_finite());
        if !(self.pinion_speed_rad_s.is_finite() && self.pinion_torque_nm.is_finite() && finite_schedule) {
            return Err(LumpedError::Invalid("speed and torque must be finite".into()));
        }
        non_negative("speed control bandwidth", self.speed_control_hz)
    }
}

/// Equivalent torsional mass along the LOA, m_e = 1/(R_bp²/I_p + R_bg²/I_g), kg (rig A sheet).
pub fn equivalent_mass_kg(base_radii_m: (f64, f64), pinion_inertia_kg_m2: f64, gear_inertia_kg_m2: f64) -> f64 {
    1.0 / (base_radii_m.0.powi(2) / pinion_inertia_kg_m2 + base_radii_m.1.powi(2) / gear_inertia_kg_m2)
}

/// Rig A's gear pair (rig A sheet): 23/84 teeth, module 2 mm, 20 mm face,
/// bores 10 and 15 mm, standard centre distance 107 mm, ζ 0.07, healthy.
pub fn rig_a_mesh_spec() -> MeshSpec {
    let pinion = GearSpec::standard("pinion", 23, 2e-3, 20e-3, 10e-3);
    let gear = GearSpec::standard("gear", 84, 2e-3, 20e-3, 15e-3);
    let centre_distance_m = MeshGeometry::default_centre_distance_m(&pinion, &gear);
    MeshSpec {
        name: "rig_a_mesh".into(),
        pinion,
        gear,
        centre_distance_m,
        backlash_m: 0.0,
        damping_ratio: 0.07,
        pinion_faults: Default::default(),
        gear_faults: Default::default(),
    }
}

pub(crate) fn positive(what: &str, v: f64) -> Result<(), LumpedError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(LumpedError::Invalid(format!(
            "{what} must be positive and finite, got {v}"
        )))
    }
}

pub(crate) fn non_negative(what: &str, v: f64) -> Result<(), LumpedError> {
    if v >= 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(LumpedError::Invalid(format!(
            "{what} must be non-negative and finite, got {v}"
        )))
    }
}
