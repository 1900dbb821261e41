//! Mass unbalance of a gear body (ISO 21940-1 §3: unbalance U = m e, kg·m,
//! m the body's mass and e its mass centre's distance from the shaft axis), in
//! two forms ([`UnbalanceForm`]).
//!
//! **Rotating force** (the textbook form, Rao, *Mechanical Vibrations*, 5th
//! ed., §3.11). With ψ(t) the unbalance's angle in the fixed x–y frame, the
//! mass centre sits e (cos ψ, sin ψ) off the axis; its acceleration is
//! e ψ̈ (−sin ψ, cos ψ) − e ψ̇² (cos ψ, sin ψ), and the force on the shaft
//! ```text
//! F = U [ψ̇² (cos ψ, sin ψ) + ψ̈ (sin ψ, −cos ψ)]
//! ```
//! is taken at the nominal angle: the pinion's unbalance turns with
//! ψ_p = φ(t) + φ_u (counted from x towards y), the gear's the other way at
//! z_p/z_g of the pinion's rate, ψ_g = −φ(t) z_p/z_g + φ_u. The body's
//! torsional vibration θ is left out of ψ, and the force does nothing to the
//! torsion. That is right for θ, which is mrad at most, but not for θ̈ at the
//! mesh harmonics: on rig A at 40 N·m the pinion's θ̈ has an RMS of
//! 6.8e4 rad/s² (1.9 Ω², session 9, in the SciPy model of
//! `tools/foreign_rig_a.py`).
//!
//! **Mass centre** (Newton–Euler of the rigid body). With s = U (cos ψ, sin ψ)
//! the unbalance vector, ψ = the body's angle (vibration included) + φ_u, F
//! the sum of the external forces on the body (supports, mesh, friction), T
//! their moment about the axis, I the polar inertia about the axis and
//! I_c = I − U²/m the one about the mass centre:
//! ```text
//! m p̈ = F + ψ̇² s − ψ̈ (ẑ × s)          (the mass centre p + s/m moves by F/m)
//! I_c ψ̈ = T − (s × F)/m                 (the moment of F about the mass centre)
//! ```
//! p the axis (where the bearing and the accelerometer are). Exact for a
//! rigid body in the plane (no small-U approximation; the models' mass matrices
//! for eigen-analysis and the speed governor keep the balanced body). ψ̈ is
//! the body's angular acceleration in the models' torsional coordinate (the
//! nominal rotation's own acceleration, ≤ 1 rad/s² for the rigs' drifts, is
//! added in the force term only, as the models carry it in the drive).
//! What it adds over the rotating force: the mesh's torsional vibration θ̈
//! shakes the axis by U θ̈/m across the unbalance, at the mesh harmonics'
//! sidebands of the shaft's order 1. Measured on rig A (session 10, 1 s
//! noise-free, the SciPy model of `tools/foreign_rig_a.py` with this form
//! against its rotating force, U = 2e-5 kg·m on the pinion, ISO G16 at
//! 1800 rpm): acc_y at orders 91/93 (mesh harmonic 4 ± 1) 2.25/2.63 m/s²
//! against 0.031/0.035, and the order-1 line 2.5e-4 m/s² in both — so a
//! real unbalance shows in its sidebands, which the rotating force lacks, far
//! before its once-per-turn line does.

use super::OperatingPoint;

/// Which gear body carries an unbalance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnbalancedBody {
    /// The pinion (driving gear).
    Pinion,
    /// The gear (driven).
    Gear,
}

/// How an unbalance acts on its body (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UnbalanceForm {
    /// The textbook rotating force U Ω² at the nominal angle and speed.
    #[default]
    RotatingForce,
    /// The body's mass centre off its axis: Newton–Euler, torsion coupled.
    MassCentre,
}

impl UnbalanceForm {
    /// Its name in reports: `rotating_force` or `mass_centre`.
    pub fn name(self) -> &'static str {
        match self {
            UnbalanceForm::RotatingForce => "rotating_force",
            UnbalanceForm::MassCentre => "mass_centre",
        }
    }
}

/// An unbalance U = m_u e on one body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassUnbalance {
    /// The body.
    pub body: UnbalancedBody,
    /// Unbalance U = m_u e, kg·m (ISO 21940 grade G6.3 of the 0.22 kg rig A
    /// pinion at 1800 rpm: 7e-6 kg·m).
    pub unbalance_kg_m: f64,
    /// Angle of the unbalance from the body's angle 0 (tooth 0's centre line), rad.
    pub phase_rad: f64,
    /// How it acts.
    pub form: UnbalanceForm,
}

impl MassUnbalance {
    /// The rotating force (F_x, F_y) on the body at time t, N, for the
    /// operating point `op` and the teeth ratio `zp_over_zg`
    /// ([`UnbalanceForm::RotatingForce`]; zero for the mass-centre form, which
    /// acts through [`mass_centre_accelerations`]).
    #[inline]
    pub fn force_n(&self, op: &OperatingPoint, zp_over_zg: f64, t: f64) -> (f64, f64) {
        if self.form != UnbalanceForm::RotatingForce {
            return (0.0, 0.0);
        }
        let sense = match self.body {
            UnbalancedBody::Pinion => 1.0,
            UnbalancedBody::Gear => -zp_over_zg,
        };
        let psi = sense * op.nominal_angle_rad(t) + self.phase_rad;
        let rate = sense * op.nominal_speed_rad_s(t);
        let acc = sense * op.nominal_acceleration_rad_s2(t);
        let (s, c) = psi.sin_cos();
        let u = self.unbalance_kg_m;
        (u * (rate * rate * c + acc * s), u * (rate * rate * s - acc * c))
    }
}

/// The unbalance vector s = Σ U (cos(ψ + φ_u), sin(ψ + φ_u)) (kg·m, fixed
/// frame) of the mass-centre unbalances of `body` at body angle `angle_rad`.
#[inline]
pub fn mass_centre_vector(unbalance: &[MassUnbalance], body: UnbalancedBody, angle_rad: f64) -> [f64; 2] {
    let mut s = [0.0; 2];
    for u in unbalance
        .iter()
        .filter(|u| u.body == body && u.form == UnbalanceForm::MassCentre)
    {
        let (sn, cs) = (angle_rad + u.phase_rad).sin_cos();
        s[0] += u.unbalance_kg_m * cs;
        s[1] += u.unbalance_kg_m * sn;
    }
    s
}

/// A body's rotation for [`mass_centre_accelerations`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotation {
    /// Angular rate ψ̇ in the fixed frame (nominal and vibration), rad/s.
    pub rate_rad_s: f64,
    /// The nominal rotation's angular acceleration, rad/s².
    pub nominal_acceleration_rad_s2: f64,
}

/// Newton–Euler of a body of mass `mass_kg` and polar inertia about its axis
/// `inertia_kg_m2` whose mass centre sits s/m off the axis (`s` from
/// [`mass_centre_vector`]), under external forces summing to `force_n`
/// (fixed frame) with moment `torque_nm` about the axis: the axis's
/// acceleration p̈ (m/s²) and the torsional coordinate's ψ̈ (rad/s²), module doc.
#[inline]
pub fn mass_centre_accelerations(
    s: [f64; 2],
    mass_kg: f64,
    inertia_kg_m2: f64,
    rotation: Rotation,
    force_n: [f64; 2],
    torque_nm: f64,
) -> ([f64; 2], f64) {
    let m = mass_kg;
    let inertia_c = inertia_kg_m2 - (s[0] * s[0] + s[1] * s[1]) / m;
    let theta_dd = (torque_nm - (s[0] * force_n[1] - s[1] * force_n[0]) / m) / inertia_c;
    let psi_dd = theta_dd + rotation.nominal_acceleration_rad_s2;
    let w2 = rotation.rate_rad_s * rotation.rate_rad_s;
    // ẑ × s = (−s_y, s_x).
    let a = [
        (force_n[0] + w2 * s[0] + psi_dd * s[1]) / m,
        (force_n[1] + w2 * s[1] - psi_dd * s[0]) / m,
    ];
    (a, theta_dd)
}

/// Where one body's in-plane coordinates (x, y, θ) sit in a model's
/// coordinate vector, with its mass, its polar inertia about the axis and its
/// sense of rotation (1 for the pinion, −z_p/z_g for the gear: its angle is
/// sense · φ(t) + θ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarBody {
    /// The body.
    pub body: UnbalancedBody,
    /// Indices of x, y and θ.
    pub at: [usize; 3],
    /// Mass, kg.
    pub mass_kg: f64,
    /// Polar inertia about the axis, kg·m².
    pub inertia_kg_m2: f64,
    /// Sense and rate of its nominal rotation relative to the pinion's.
    pub sense: f64,
}

/// Replaces the accelerations `acc` (each force over its mass or inertia) at
/// the (x, y, θ) of every body of `bodies` that carries a mass-centre
/// unbalance by Newton–Euler's ([`mass_centre_accelerations`]), at time `t`
/// and state (`q`, `v`) on the operating point `op`.
pub fn apply_mass_centres(
    unbalance: &[MassUnbalance],
    op: &OperatingPoint,
    t: f64,
    (q, v): (&[f64], &[f64]),
    bodies: &[PlanarBody],
    acc: &mut [f64],
) {
    for b in bodies {
        let [ix, iy, ith] = b.at;
        let s = mass_centre_vector(unbalance, b.body, b.sense * op.nominal_angle_rad(t) + q[ith]);
        if s == [0.0, 0.0] {
            continue;
        }
        let rotation = Rotation {
            rate_rad_s: b.sense * op.nominal_speed_rad_s(t) + v[ith],
            nominal_acceleration_rad_s2: b.sense * op.nominal_acceleration_rad_s2(t),
        };
        let force = [acc[ix] * b.mass_kg, acc[iy] * b.mass_kg];
        let torque = acc[ith] * b.inertia_kg_m2;
        let (a, theta) = mass_centre_accelerations(s, b.mass_kg, b.inertia_kg_m2, rotation, force, torque);
        acc[ix] = a[0];
        acc[iy] = a[1];
        acc[ith] = theta;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At constant speed the force is U Ω² along the unbalance's direction.
    #[test]
    fn force_is_u_omega_squared_at_constant_speed() {
        let op = OperatingPoint::from_rpm(1800.0, 40.0);
        let u = MassUnbalance {
            body: UnbalancedBody::Pinion,
            unbalance_kg_m: 1e-4,
            phase_rad: 0.3,
            form: UnbalanceForm::RotatingForce,
        };
        let t = 0.0123;
        let (fx, fy) = u.force_n(&op, 23.0 / 84.0, t);
        let w = op.pinion_speed_rad_s;
        let psi = w * t + 0.3;
        // Closed form to rounding (1e-12 relative).
        assert!((fx - 1e-4 * w * w * psi.cos()).abs() < 1e-12 * 1e-4 * w * w);
        assert!((fy - 1e-4 * w * w * psi.sin()).abs() < 1e-12 * 1e-4 * w * w);
    }

    /// The gear's unbalance turns backwards at the teeth ratio.
    #[test]
    fn gear_unbalance_turns_backwards_at_the_ratio() {
        let op = OperatingPoint::from_rpm(1800.0, 40.0);
        let u = MassUnbalance {
            body: UnbalancedBody::Gear,
            unbalance_kg_m: 1e-3,
            phase_rad: 0.0,
            form: UnbalanceForm::RotatingForce,
        };
        let ratio = 23.0 / 84.0;
        let wg = op.pinion_speed_rad_s * ratio;
        let t = 0.01;
        let (fx, fy) = u.force_n(&op, ratio, t);
        assert!((fx - 1e-3 * wg * wg * (wg * t).cos()).abs() < 1e-9);
        assert!((fy + 1e-3 * wg * wg * (wg * t).sin()).abs() < 1e-9);
    }

    /// With no external force the mass centre stays put: m p̈ + s̈ = 0, so the
    /// axis orbits it (p̈ = −s̈/m), and ψ̈ = T/I_c (a free body turns about
    /// its mass centre); Newton–Euler to rounding.
    #[test]
    fn a_free_body_turns_about_its_mass_centre() {
        let (m, i, u) = (0.22, 4.86e-5, 2e-4);
        let angle = 0.7_f64;
        let s = [u * angle.cos(), u * angle.sin()];
        let rot = Rotation {
            rate_rad_s: 190.0,
            nominal_acceleration_rad_s2: 0.0,
        };
        let torque = 1.5;
        let (a, th) = mass_centre_accelerations(s, m, i, rot, [0.0, 0.0], torque);
        let ic = i - u * u / m;
        assert!((th - torque / ic).abs() < 1e-12 * th.abs());
        // s̈ = ψ̈ (ẑ × s) − ψ̇² s.
        let sdd = [
            -th * s[1] - 190.0f64.powi(2) * s[0],
            th * s[0] - 190.0f64.powi(2) * s[1],
        ];
        for k in 0..2 {
            assert!((m * a[k] + sdd[k]).abs() < 1e-12 * sdd[k].abs().max(1e-9));
        }
    }

    /// A force F at the axis of a body at rest (ψ̇ = 0, T = 0) turns it by its
    /// moment about the mass centre, −(s × F)/m = I_c ψ̈, and the mass centre
    /// accelerates at F/m: p̈ + (ẑ × s) ψ̈ / m = F/m.
    #[test]
    fn a_force_at_the_axis_turns_the_body_about_its_mass_centre() {
        let (m, i, u) = (1.9, 3.51e-3, 5e-3);
        let s = [0.0, u]; // mass centre on +y
        let rot = Rotation {
            rate_rad_s: 0.0,
            nominal_acceleration_rad_s2: 0.0,
        };
        let f = [100.0, 0.0];
        let (a, th) = mass_centre_accelerations(s, m, i, rot, f, 0.0);
        let ic = i - u * u / m;
        // s × F = s_x F_y − s_y F_x = −u·100: the body turns counter-clockwise.
        assert!((th - u * 100.0 / m / ic).abs() < 1e-12 * th.abs());
        assert!((a[0] + th * -u / m - 100.0 / m).abs() < 1e-12 * 100.0 / m);
        assert!(a[1].abs() < 1e-12);
    }

    /// At constant speed and no other force the two forms put the same
    /// U Ω² on the shaft: the mass-centre form's axis acceleration times m is
    /// the rotating force (T = 0 and F = 0 give ψ̈ = 0).
    #[test]
    fn the_forms_agree_at_constant_speed() {
        let op = OperatingPoint::from_rpm(1800.0, 40.0);
        let (t, m) = (0.0123, 0.22);
        let mut u = MassUnbalance {
            body: UnbalancedBody::Pinion,
            unbalance_kg_m: 1e-4,
            phase_rad: 0.3,
            form: UnbalanceForm::RotatingForce,
        };
        let (fx, fy) = u.force_n(&op, 23.0 / 84.0, t);
        u.form = UnbalanceForm::MassCentre;
        let s = mass_centre_vector(&[u], UnbalancedBody::Pinion, op.nominal_angle_rad(t));
        let rot = Rotation {
            rate_rad_s: op.nominal_speed_rad_s(t),
            nominal_acceleration_rad_s2: 0.0,
        };
        let (a, th) = mass_centre_accelerations(s, m, 4.86e-5, rot, [0.0, 0.0], 0.0);
        assert_eq!(th, 0.0);
        assert!((m * a[0] - fx).abs() < 1e-12 * fx.abs().max(fy.abs()));
        assert!((m * a[1] - fy).abs() < 1e-12 * fx.abs().max(fy.abs()));
        assert_eq!(u.force_n(&op, 23.0 / 84.0, t), (0.0, 0.0));
    }
}
