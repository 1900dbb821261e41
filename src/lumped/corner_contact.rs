//! Extended (tip-corner) contact of loaded teeth for the lumped models.
//!
//! Under load the teeth bend, and a pair touches before the theoretical start
//! of contact A and after its end E: the tip corner of one tooth meets the
//! mating flank off the line of action (the contact model's corner contact,
//! [`crate::contact::flank`]; the "extended tooth contact" of Zheng, Hu, He,
//! Xiao and Zhang 2022, Mech. Mach. Theory 175: 104958, which raises the
//! actual contact ratio with the load). On rig A it raises the
//! mean number of loaded pairs from 1.70 to 1.80 at 10 N·m and 1.89 at
//! 40 N·m (contact model, README "Contact model"), and it moves the mesh
//! harmonics by up to ×4: a lumped model without it holds the load steps at A
//! and E as steps where a loaded rig has ramps.
//!
//! Here the rigid-geometry gap of the corner, ε(u), is tabulated once against
//! the overrun u of the pair's conjugate point beyond the path: u = s_A − s
//! before A (the gear's tip corner on the pinion's flank) and u = s − s_E
//! after E (the pinion's tip corner on the gear's flank), from the exact
//! involute flanks of [`crate::contact::flank::MeshFlanks`] at the nominal
//! centres. The lumped model's pair then has the kinematic error −ε(u) on top
//! of the profile deviations of its tip and of the foot of the corner on the
//! flank: it closes when the approach exceeds ε(u), and its force
//! k (overlap − ε(u)) rises from zero at the instant it touches and continues
//! at A (or ends at E) the conjugate pair's k δ without a step, since ε(0) = 0
//! (the touch is a kink the step control resolves; no step is ended on it).
//!
//! Approximations (Δ the corner's tilt, the angle between the flank normal at
//! the foot of the corner and the line of action, a few degrees where the
//! corner carries load):
//! - δ − ε alone is exact for a rotation of the flank's gear (an involute
//!   moves along its own normal by r_b dθ everywhere), to 1 − cos Δ for
//!   translations along the line of action, and to O(Δ) of the tip gear's
//!   share of δ for its rotation;
//! - the overlap is first order about the nominal centres (models that give
//!   their coordinates, [`super::mesh_force::ApproachParts`]):
//!   n_y (y_p − y_g) + n_x (x_p − x_g) + (L_g / r_bg)(r_bp θ_p + r_bg θ_g) − ε,
//!   whose gradient is the force's (virtual work); without them, and under
//!   the operating geometry, δ − ε;
//! - the force acts along the corner's normal n, as in the contact model: its
//!   component across the line of action moves the gears along x (the only
//!   source of x motion in the contact model without friction: 25 % of acc_y's
//!   RMS at 40 N·m on rig A), and its levers about the two centres are the
//!   tabulated (Q − O) × n at the rigid pose, Q the corner;
//! - the pair's stiffness is that of the contact model's corner contacts: the
//!   pair table at the rolls clamped to the path (k(s_A) before A, k(s_E)
//!   after E);
//! - under the operating geometry ([`super::operating_mesh`]) ε is the
//!   nominal centres' function of the overrun beyond the working path's ends.

use crate::contact::flank::{ContactKind, MeshFlanks, Pose2};
use crate::gear::MeshGeometry;

/// Corner gaps above which a pair is not tabulated, m: far beyond the approach
/// of any load the tooth tables hold (rig A at 40 N·m: δ ≈ 6 µm static).
const GAP_LIMIT_M: f64 = 0.5e-3;

/// Table points per base pitch of overrun.
const POINTS_PER_BASE_PITCH: usize = 2048;

/// Which end of the path of contact a pair is beyond.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathEnd {
    /// Before the start A: the gear's tip corner on the pinion's flank.
    Approach,
    /// After the end E: the pinion's tip corner on the gear's flank.
    Recess,
}

/// The corner gaps of one side per overrun: [ε, the foot's roll on the flank,
/// n_x, n_y (the normal in the lumped frame), the levers L_p, L_g].
#[derive(Debug, Clone, PartialEq)]
struct Side {
    points: Vec<[f64; 6]>,
}

/// The rigid-geometry corner gap ε(u) beyond both ends of the path of contact.
#[derive(Debug, Clone, PartialEq)]
pub struct CornerGaps {
    step_m: f64,
    approach: Side,
    recess: Side,
    /// Tip roll lengths of the pinion and the gear, m (where the corners sit).
    tip_roll_m: (f64, f64),
}

/// A corner contact's rigid gap and the rolls at which it touches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerGap {
    /// Gap of the rigid, undeviated teeth along the flank normal, m (≥ 0).
    pub gap_m: f64,
    /// Pinion roll length of the contact point (its tip after E, the foot before A), m.
    pub pinion_roll_m: f64,
    /// Gear roll length of the contact point (its tip before A, the foot after E), m.
    pub gear_roll_m: f64,
    /// The unit normal of the force on the gear in the lumped frame (x across
    /// the line of action towards T1, y along it): (n_x, n_y) = (sin Δ, cos Δ)
    /// for the tilt Δ; (0, 1) on the path.
    pub normal: [f64; 2],
    /// Lever of a unit force along n about the pinion's centre, in its θ
    /// sense, [(Q − O_p) × n]_z, m (r_bp on the path).
    pub pinion_lever_m: f64,
    /// Lever of a unit force along n about the gear's centre, in its θ sense
    /// (clockwise), [(Q − O_g) × n]_z, m (r_bg on the path).
    pub gear_lever_m: f64,
}

impl CornerGaps {
    /// Tabulates both sides of `g` at its nominal centre distance.
    pub fn new(g: &MeshGeometry) -> Self {
        let flanks = MeshFlanks::new(g);
        let rbp = g.pinion.base_radius_m;
        let ratio = g.gear.base_radius_m / rbp;
        let step = g.pinion.base_pitch_m / POINTS_PER_BASE_PITCH as f64;
        let zero_roll = g.roll_of_index(0, 0.0);
        let none = |_: f64| 0.0;
        let side = |end: PathEnd| {
            let mut s = Side { points: Vec::new() };
            // The lumped frame: x̂ from the pinion centre towards T1, ŷ along the line of action.
            let tau = -g.working_pressure_angle_rad;
            let (x_hat, y_hat) = ([tau.cos(), tau.sin()], [-tau.sin(), tau.cos()]);
            let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
            let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
            for i in 0..=POINTS_PER_BASE_PITCH {
                let u = step * i as f64;
                let roll = match end {
                    PathEnd::Approach => g.start_roll_m - u,
                    PathEnd::Recess => g.end_roll_m + u,
                };
                // Pair 0 with its conjugate point at `roll`, rigid, at the nominal centres.
                let theta = (roll - zero_roll) / rbp;
                let p = Pose2 {
                    centre_m: [0.0, 0.0],
                    angle_rad: theta,
                };
                let q = Pose2 {
                    centre_m: [g.centre_distance_m, 0.0],
                    angle_rad: -theta / ratio,
                };
                let Some(c) = flanks.drive_contact(&p, &q, 0, 0, &none, &none) else {
                    break;
                };
                let (kind, foot) = match end {
                    PathEnd::Approach => (ContactKind::GearCorner, c.pinion_roll_m),
                    PathEnd::Recess => (ContactKind::PinionCorner, c.gear_roll_m),
                };
                if i > 0 && (c.kind != kind || c.gap_m > GAP_LIMIT_M) {
                    break;
                }
                // At u = 0 the pair is still conjugate (gap 0 at A or E).
                let gap = if i == 0 { 0.0 } else { c.gap_m.max(0.0) };
                let (pt, n) = (c.point_m, c.normal);
                let from_gear = [pt[0] - q.centre_m[0], pt[1] - q.centre_m[1]];
                s.points.push([
                    gap,
                    foot,
                    dot(n, x_hat),
                    dot(n, y_hat),
                    cross(pt, n),
                    -cross(from_gear, n),
                ]);
            }
            s
        };
        CornerGaps {
            step_m: step,
            approach: side(PathEnd::Approach),
            recess: side(PathEnd::Recess),
            tip_roll_m: (g.pinion.tip_roll_m(), g.gear.tip_roll_m()),
        }
    }

    /// The corner gap at overrun `overrun_m` (m, ≥ 0) beyond `end`; None
    /// beyond the table (the corner is off the flank or more than
    /// [`GAP_LIMIT_M`] away).
    #[inline]
    pub fn at(&self, end: PathEnd, overrun_m: f64) -> Option<CornerGap> {
        let side = match end {
            PathEnd::Approach => &self.approach,
            PathEnd::Recess => &self.recess,
        };
        let u = overrun_m.max(0.0) / self.step_m;
        let i = u as usize;
        if i + 1 >= side.points.len() {
            return None;
        }
        let t = u - i as f64;
        let (a, b) = (&side.points[i], &side.points[i + 1]);
        let v = |k: usize| a[k] + t * (b[k] - a[k]);
        let (gap_m, foot) = (v(0), v(1));
        let (pinion_roll_m, gear_roll_m) = match end {
            PathEnd::Approach => (foot, self.tip_roll_m.1),
            PathEnd::Recess => (self.tip_roll_m.0, foot),
        };
        Some(CornerGap {
            gap_m,
            pinion_roll_m,
            gear_roll_m,
            normal: [v(2), v(3)],
            pinion_lever_m: v(4),
            gear_lever_m: v(5),
        })
    }

    /// The overrun beyond `end` at which the rigid corner gap reaches `gap_m`,
    /// m (None past the table): how far before A or after E a pair whose
    /// approach is `gap_m` touches.
    pub fn reach_m(&self, end: PathEnd, gap_m: f64) -> Option<f64> {
        let side = match end {
            PathEnd::Approach => &self.approach,
            PathEnd::Recess => &self.recess,
        };
        let i = side.points.iter().position(|p| p[0] >= gap_m)?;
        if i == 0 {
            return Some(0.0);
        }
        let (a, b) = (side.points[i - 1][0], side.points[i][0]);
        Some(self.step_m * ((i - 1) as f64 + (gap_m - a) / (b - a)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lumped::rig_a_mesh_spec;

    fn rig_a() -> MeshGeometry {
        let spec = rig_a_mesh_spec();
        MeshGeometry::new(&spec.pinion, &spec.gear, spec.centre_distance_m).unwrap()
    }

    #[test]
    fn the_corner_gap_grows_from_zero_quadratically_on_both_sides() {
        // Near A and E the corner's path departs from the conjugate flank to
        // second order: ε(u) ≈ u² / (2 ρ) with ρ of the order of the flanks'
        // curvature radii (rig A: roll lengths of ~10–30 mm). So ε(2u)/ε(u)
        // → 4 as u → 0, checked at u = 0.1 and 0.2 mm within 5 %, and the reach
        // for rig A's static approach of 6 µm lies at √(2 δ ρ) ≈ 0.3–0.6 mm
        // (flank.rs's test of the same corner, which bisects the contact model's
        // gap directly, finds it within 0.1–1 mm).
        let g = rig_a();
        let c = CornerGaps::new(&g);
        for end in [PathEnd::Approach, PathEnd::Recess] {
            assert_eq!(c.at(end, 0.0).unwrap().gap_m, 0.0);
            let (e1, e2) = (c.at(end, 0.1e-3).unwrap().gap_m, c.at(end, 0.2e-3).unwrap().gap_m);
            assert!(
                (e2 / e1 - 4.0).abs() < 0.2,
                "{end:?}: ε(0.2 mm)/ε(0.1 mm) = {}",
                e2 / e1
            );
            let reach = c.reach_m(end, 6e-6).unwrap();
            assert!(reach > 0.2e-3 && reach < 0.8e-3, "{end:?}: reach {reach:e} m");
        }
    }

    #[test]
    fn at_the_ends_of_the_path_the_corner_is_the_conjugate_contact() {
        // At u = 0 the corner sits on the line of action: its normal is the
        // line's (0, 1) and its levers are the base radii (1e-9 relative:
        // rounding of the flank geometry). Beyond, the normal tilts off the
        // line by at most a few degrees while the corner carries the 6 µm
        // static approach of rig A.
        let g = rig_a();
        let c = CornerGaps::new(&g);
        let (rbp, rbg) = (g.pinion.base_radius_m, g.gear.base_radius_m);
        for end in [PathEnd::Approach, PathEnd::Recess] {
            let at = c.at(end, 0.0).unwrap();
            assert!(
                at.normal[0].abs() < 1e-9 && (at.normal[1] - 1.0).abs() < 1e-9,
                "{end:?}: {:?}",
                at.normal
            );
            assert!(
                (at.pinion_lever_m / rbp - 1.0).abs() < 1e-9,
                "{end:?}: L_p {}",
                at.pinion_lever_m
            );
            assert!(
                (at.gear_lever_m / rbg - 1.0).abs() < 1e-9,
                "{end:?}: L_g {}",
                at.gear_lever_m
            );
            let reach = c.reach_m(end, 6e-6).unwrap();
            let tilt = c.at(end, reach).unwrap().normal[0].asin().to_degrees();
            assert!(
                tilt.abs() > 0.1 && tilt.abs() < 5.0,
                "{end:?}: tilt {tilt}° at the reach"
            );
        }
    }

    #[test]
    fn the_table_matches_the_contact_models_corner_gap() {
        // The lumped pair's overlap δ − ε(u) against the contact model's exact
        // corner gap with the pinion turned forward by δ / r_bp (a rotation of
        // the flank's gear before A moves the involute by exactly δ along its
        // normal; after E the rotation is the tip's and agrees to O(Δ)): 6 µm
        // at a quarter and half of the 6 µm reach, within 1 % of δ before A
        // and 5 % after E.
        let g = rig_a();
        let c = CornerGaps::new(&g);
        let f = MeshFlanks::new(&g);
        let rbp = g.pinion.base_radius_m;
        let ratio = g.gear.base_radius_m / rbp;
        let delta = 6e-6;
        let none = |_: f64| 0.0;
        for (end, tol) in [(PathEnd::Approach, 0.01), (PathEnd::Recess, 0.05)] {
            let reach = c.reach_m(end, delta).unwrap();
            for frac in [0.25, 0.5] {
                let u = frac * reach;
                let roll = match end {
                    PathEnd::Approach => g.start_roll_m - u,
                    PathEnd::Recess => g.end_roll_m + u,
                };
                let theta = (roll - g.roll_of_index(0, 0.0)) / rbp;
                let p = Pose2 {
                    centre_m: [0.0, 0.0],
                    angle_rad: theta + delta / rbp,
                };
                let q = Pose2 {
                    centre_m: [g.centre_distance_m, 0.0],
                    angle_rad: -theta / ratio,
                };
                let exact = -f.drive_contact(&p, &q, 0, 0, &none, &none).unwrap().gap_m;
                let lumped = delta - c.at(end, u).unwrap().gap_m;
                assert!(
                    (lumped - exact).abs() < tol * delta,
                    "{end:?} at {frac} of the reach: lumped {lumped:e}, contact {exact:e}"
                );
            }
        }
    }
}
