//! Mass unbalance of a gear body: the rotating centrifugal force of a mass
//! m_u at radius e from the shaft axis (ISO 21940-1 §3: unbalance U = m_u e,
//! kg·m).
//!
//! With ψ(t) the unbalance's angle in the fixed x–y frame, the mass sits at
//! e (cos ψ, sin ψ); its acceleration is e ψ̈ (−sin ψ, cos ψ) − e ψ̇² (cos ψ,
//! sin ψ), so the force it puts on the shaft is (Rao, *Mechanical
//! Vibrations*, 5th ed., §3.11)
//! ```text
//! F = U [ψ̇² (cos ψ, sin ψ) + ψ̈ (sin ψ, −cos ψ)].
//! ```
//! Angles: the pinion's unbalance turns with the pinion's nominal angle,
//! ψ_p = φ(t) + φ_u (counted from x towards y); the gear turns the other way at
//! z_p/z_g of the pinion's rate, ψ_g = −φ(t) z_p/z_g + φ_u. The vibration θ
//! is left out of ψ. Its angle is small (mrad at most), but not its second
//! derivative at the mesh harmonics (session 9, measured on rig A at 40 N·m in
//! the SciPy model of `tools/foreign_rig_a.py`: the pinion's θ̈ has an RMS of
//! 6.8e4 rad/s², 1.9 Ω²; 2 Ω θ̇, the vibration's share of ψ̇², 577 rad/s²,
//! 1.6 % of Ω²). So this force leaves out a tangential U θ̈ at the mesh
//! harmonics' sidebands that is larger than the centrifugal force itself:
//! right for an unbalance small beside the mesh forces (ISO G6.3's 7e-6 kg·m:
//! 0.5 N RMS), not for the concealed case's 0.02 kg·m, which puts the pinion's
//! mass centre 91 mm off its axis. A model with it couples the body's torsion
//! and translation through the mass matrix (off-diagonal U terms); left open.

use super::OperatingPoint;

/// Which gear body carries an unbalance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnbalancedBody {
    /// The pinion (driving gear).
    Pinion,
    /// The gear (driven).
    Gear,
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
}

impl MassUnbalance {
    /// The force (F_x, F_y) on the body at time t, N, for the operating point
    /// `op` and the teeth ratio `zp_over_zg`.
    #[inline]
    pub fn force_n(&self, op: &OperatingPoint, zp_over_zg: f64, t: f64) -> (f64, f64) {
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
        };
        let ratio = 23.0 / 84.0;
        let wg = op.pinion_speed_rad_s * ratio;
        let t = 0.01;
        let (fx, fy) = u.force_n(&op, ratio, t);
        assert!((fx - 1e-3 * wg * wg * (wg * t).cos()).abs() < 1e-9);
        assert!((fy + 1e-3 * wg * wg * (wg * t).sin()).abs() < 1e-9);
    }
}
