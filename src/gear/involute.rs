//! Involute functions and the kinematics of a spur gear pair: base pitch, path
//! of contact, contact ratio, roll lengths of the active profiles, and which
//! tooth pairs are in contact at a pinion angle.
//!
//! Symbols (ISO 21771): r pitch radius, r_b base radius, r_a tip radius,
//! α_w working pressure angle, a centre distance, p_b base pitch, ε_α transverse
//! contact ratio. Roll length s on a gear is the distance along the line of
//! action (LOA) from that gear's base-circle tangency point T; on the LOA,
//! s_p + s_g = T1T2 = a sin α_w.

use std::f64::consts::PI;

use serde::Serialize;

use super::spec::GearSpec;
use super::tooth::{GearGeometry, GeometryError};

/// inv α = tan α − α.
pub fn inv(alpha_rad: f64) -> f64 {
    alpha_rad.tan() - alpha_rad
}

/// Inverse of the involute function by Newton's method (α ∈ [0, π/2)).
pub fn inv_inverse(value: f64) -> f64 {
    // Starting guess from the series inv α ≈ α³/3 (good for small angles).
    let mut a = (3.0 * value).cbrt().min(1.5);
    for _ in 0..50 {
        let f = inv(a) - value;
        let df = a.tan().powi(2);
        if df <= 0.0 {
            break;
        }
        let step = f / df;
        a -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    a
}

/// One tooth pair in contact at some pinion angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactPair {
    /// Mesh index j: the j-th pair to pass through the pitch point since pinion
    /// angle 0 (negative before). Pinion tooth j mod z_p meets gear tooth j mod z_g.
    pub mesh_index: i64,
    /// Pinion tooth number 0..z_p−1.
    pub pinion_tooth: u32,
    /// Gear tooth number 0..z_g−1.
    pub gear_tooth: u32,
    /// Roll length of the contact point on the pinion, m.
    pub pinion_roll_m: f64,
    /// Roll length of the contact point on the gear, m.
    pub gear_roll_m: f64,
}

/// The geometry of one mesh: both gears and their relative placement.
#[derive(Debug, Clone)]
pub struct MeshGeometry {
    /// The driving gear's geometry.
    pub pinion: GearGeometry,
    /// The driven gear's geometry.
    pub gear: GearGeometry,
    /// Operating centre distance a, m.
    pub centre_distance_m: f64,
    /// Working pressure angle α_w, rad.
    pub working_pressure_angle_rad: f64,
    /// Length T1T2 of the line of action between the base tangency points, m.
    pub loa_length_m: f64,
    /// Pinion roll length at the start of contact (point A, gear tip), m.
    pub start_roll_m: f64,
    /// Pinion roll length at the end of contact (point E, pinion tip), m.
    pub end_roll_m: f64,
    /// Pinion roll length of the pitch point C, m.
    pub pitch_roll_m: f64,
    /// Angle by which the pinion's loaded flank leads its tooth centre line at the
    /// operating pitch circle, rad.
    flank_lead_rad: f64,
}

impl MeshGeometry {
    /// Standard centre distance plus the effect of profile shifts (ISO 21771:
    /// inv α_w = 2 tan α (x1 + x2)/(z1 + z2) + inv α, a = a_0 cos α / cos α_w).
    pub fn default_centre_distance_m(pinion: &GearSpec, gear: &GearSpec) -> f64 {
        let alpha = pinion.pressure_angle_rad;
        let z_sum = (pinion.teeth + gear.teeth) as f64;
        let a0 = pinion.module_m * z_sum / 2.0;
        let inv_w = 2.0 * alpha.tan() * (pinion.profile_shift + gear.profile_shift) / z_sum + inv(alpha);
        let alpha_w = inv_inverse(inv_w);
        a0 * alpha.cos() / alpha_w.cos()
    }

    /// Builds the mesh geometry, checking that the pair can mesh: same module and
    /// pressure angle, a centre distance that puts the base circles apart and the
    /// tips in reach, contact only on the involutes, and a contact ratio ≥ 1.
    pub fn new(pinion: &GearSpec, gear: &GearSpec, centre_distance_m: f64) -> Result<Self, GeometryError> {
        if (pinion.module_m - gear.module_m).abs() > 1e-9 * pinion.module_m {
            return Err(GeometryError::ModuleMismatch {
                pinion_m: pinion.module_m,
                gear_m: gear.module_m,
            });
        }
        if (pinion.pressure_angle_rad - gear.pressure_angle_rad).abs() > 1e-9 {
            return Err(GeometryError::PressureAngleMismatch {
                pinion_rad: pinion.pressure_angle_rad,
                gear_rad: gear.pressure_angle_rad,
            });
        }
        let pg = GearGeometry::new(pinion)?;
        let gg = GearGeometry::new(gear)?;
        let (rbp, rbg) = (pg.base_radius_m, gg.base_radius_m);
        let a = centre_distance_m;
        if !(a.is_finite() && a > rbp + rbg) {
            return Err(GeometryError::CentreDistance {
                centre_distance_m: a,
                reason: format!("must exceed the sum of the base radii, {:.6} m", rbp + rbg),
            });
        }
        if a >= pg.tip_radius_m + gg.tip_radius_m {
            return Err(GeometryError::CentreDistance {
                centre_distance_m: a,
                reason: "the tip circles do not reach each other".into(),
            });
        }
        let alpha_w = ((rbp + rbg) / a).acos();
        let loa = a * alpha_w.sin();
        let start = loa - (gg.tip_radius_m.powi(2) - rbg * rbg).sqrt();
        let end = (pg.tip_radius_m.powi(2) - rbp * rbp).sqrt();
        let pitch = rbp * alpha_w.tan();
        // The pinion's active profile must begin on its involute: A at or above the
        // pinion's form circle, and symmetrically E above the gear's.
        let pinion_form_roll = pg.form_roll_m();
        let gear_form_roll = gg.form_roll_m();
        if start < pinion_form_roll - 1e-12 || loa - end < gear_form_roll - 1e-12 {
            return Err(GeometryError::Interference {
                detail: format!(
                    "contact starts at pinion roll length {:.4} mm below its involute form point {:.4} mm, \
                     or ends at gear roll length {:.4} mm below {:.4} mm",
                    start * 1e3,
                    pinion_form_roll * 1e3,
                    (loa - end) * 1e3,
                    gear_form_roll * 1e3
                ),
            });
        }
        let eps = (end - start) / pg.base_pitch_m;
        if eps < 1.0 {
            return Err(GeometryError::ContactRatioBelowOne { contact_ratio: eps });
        }
        // Working pitch radius of the pinion and its half tooth angle there.
        let rwp = rbp / alpha_w.cos();
        let flank_lead = pg.half_tooth_angle_at(rwp);
        Ok(MeshGeometry {
            pinion: pg,
            gear: gg,
            centre_distance_m: a,
            working_pressure_angle_rad: alpha_w,
            loa_length_m: loa,
            start_roll_m: start,
            end_roll_m: end,
            pitch_roll_m: pitch,
            flank_lead_rad: flank_lead,
        })
    }

    /// The gear's rotation (clockwise, as it turns when driven) from the mesh's
    /// zero — pinion tooth 0's centre line on the pitch point, the drive flanks of
    /// pinion tooth 0 and gear tooth 0 touching on the line of action — to the
    /// instant gear tooth 0's centre line crosses the pitch point, rad (about half
    /// a gear pitch: at the mesh's zero the pitch point faces a gear space).
    ///
    /// On the line of action the pinion flank touches at roll length
    /// s_p = r_bp (ψ_bp + α_w) from T1 (ψ_b the half tooth angle at the base
    /// circle: the involute of a flank leaving the base circle ψ_b off the centre
    /// line reaches the line of action after rolling ψ_b + α_w); the gear flank at
    /// s_g = r_bg (β₀ + ψ_bg + α_w) from T2, and s_p + s_g = T1T2.
    pub fn gear_tooth0_lag_rad(&self) -> f64 {
        let aw = self.working_pressure_angle_rad;
        let psi_bp = self.pinion.half_tooth_angle_at(self.pinion.base_radius_m);
        let psi_bg = self.gear.half_tooth_angle_at(self.gear.base_radius_m);
        let sp = self.pinion.base_radius_m * (psi_bp + aw);
        (self.loa_length_m - sp) / self.gear.base_radius_m - psi_bg - aw
    }

    /// Length of the path of contact g_α = AE, m.
    pub fn path_of_contact_m(&self) -> f64 {
        self.end_roll_m - self.start_roll_m
    }

    /// Transverse contact ratio ε_α = g_α / p_b.
    pub fn contact_ratio(&self) -> f64 {
        self.path_of_contact_m() / self.pinion.base_pitch_m
    }

    /// Pinion rotation over one mesh period, 2π / z_p, rad.
    pub fn mesh_period_rad(&self) -> f64 {
        2.0 * PI / self.pinion.teeth as f64
    }

    /// Gear ratio z_g / z_p.
    pub fn ratio(&self) -> f64 {
        self.gear.teeth as f64 / self.pinion.teeth as f64
    }

    /// Roll angle (rad) on the pinion at the start and end of its active profile.
    pub fn pinion_roll_angles_rad(&self) -> (f64, f64) {
        let rb = self.pinion.base_radius_m;
        (self.start_roll_m / rb, self.end_roll_m / rb)
    }

    /// Roll angle (rad) on the gear at the start and end of its active profile
    /// (the gear's tip meets the pinion root first: its roll length falls).
    pub fn gear_roll_angles_rad(&self) -> (f64, f64) {
        let rb = self.gear.base_radius_m;
        (
            (self.loa_length_m - self.end_roll_m) / rb,
            (self.loa_length_m - self.start_roll_m) / rb,
        )
    }

    /// Pinion roll length of mesh index j's contact at pinion angle θ.
    ///
    /// The rig A sheet puts tooth k's centre line on the pitch point at θ = 2πk/z;
    /// the loaded flank leads the centre line by the half tooth angle ψ_w at the
    /// working pitch circle, so it reaches the pitch point ψ_w earlier. The contact
    /// then moves along the LOA by r_bp per radian (involute kinematics).
    pub fn roll_of_index(&self, mesh_index: i64, pinion_angle_rad: f64) -> f64 {
        let theta_j = mesh_index as f64 * self.mesh_period_rad();
        self.pitch_roll_m + self.pinion.base_radius_m * (pinion_angle_rad - theta_j + self.flank_lead_rad)
    }

    /// Range of mesh indices that may be in contact at pinion angle θ:
    /// s_j ∈ [s_A, s_E] ⇔ θ_j ∈ [θ + ψ_w − (s_E − s_C)/r_b, θ + ψ_w − (s_A − s_C)/r_b].
    #[inline]
    pub fn index_range(&self, pinion_angle_rad: f64) -> (i64, i64) {
        let rb = self.pinion.base_radius_m;
        let period = self.mesh_period_rad();
        let base = pinion_angle_rad + self.flank_lead_rad;
        let lo = ((base - (self.end_roll_m - self.pitch_roll_m) / rb) / period).ceil() as i64;
        let hi = ((base - (self.start_roll_m - self.pitch_roll_m) / rb) / period).floor() as i64;
        (lo, hi)
    }

    /// Mesh index j's pair at pinion angle θ, if it lies on the path of contact.
    #[inline]
    pub fn pair_of_index(&self, mesh_index: i64, pinion_angle_rad: f64) -> Option<ContactPair> {
        let s = self.roll_of_index(mesh_index, pinion_angle_rad);
        if s < self.start_roll_m - 1e-15 || s > self.end_roll_m + 1e-15 {
            return None;
        }
        Some(ContactPair {
            mesh_index,
            pinion_tooth: mesh_index.rem_euclid(self.pinion.teeth as i64) as u32,
            gear_tooth: mesh_index.rem_euclid(self.gear.teeth as i64) as u32,
            pinion_roll_m: s.clamp(self.start_roll_m, self.end_roll_m),
            gear_roll_m: self.loa_length_m - s.clamp(self.start_roll_m, self.end_roll_m),
        })
    }

    /// The tooth pairs in contact at pinion angle θ (any real value: the angle is
    /// cumulative, so the gear's teeth are tracked over the hunting period).
    /// Pairs come in order of increasing mesh index (the newest pair last).
    pub fn pairs_at(&self, pinion_angle_rad: f64, out: &mut Vec<ContactPair>) {
        out.clear();
        let (lo, hi) = self.index_range(pinion_angle_rad);
        out.extend((lo..=hi).filter_map(|j| self.pair_of_index(j, pinion_angle_rad)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inv_inverse_round_trips() {
        for deg in [5.0f64, 14.5, 20.0, 25.0, 35.0] {
            let a = deg.to_radians();
            assert!((inv_inverse(inv(a)) - a).abs() < 1e-12);
        }
    }

    #[test]
    fn standard_centre_distance_is_m_z_sum_over_two() {
        let p = GearSpec::standard("p", 23, 2e-3, 20e-3, 10e-3);
        let g = GearSpec::standard("g", 84, 2e-3, 20e-3, 15e-3);
        let a = MeshGeometry::default_centre_distance_m(&p, &g);
        assert!((a - 0.107).abs() < 1e-12);
    }
}
