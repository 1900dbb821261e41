//! Exact flank-to-flank contact of two involute gears in the transverse plane:
//! the contact model's narrow phase.
//!
//! Each gear is placed by its toothing centre (the base-circle centre, which an
//! eccentricity moves off the rotation axis) and its cumulative rotation φ
//! (counter-clockwise positive, seen from +z). The pinion turns
//! counter-clockwise when it drives, the gear clockwise, as in the lumped
//! models' convention (rig A sheet: y along the line of action, x towards the
//! pinion's base tangency point T1, right-handed with z).
//!
//! Flanks are involutes, computed in closed form rather than from facets:
//! - the drive flank of a tooth is the involute that unwinds clockwise from the
//!   base circle at polar angle φ + c + ψ_b (c the tooth's centre-line angle,
//!   ψ_b its half angle at the base circle); every normal of it is a tangent of
//!   the base circle, with the flank's outward normal along the string
//!   (−sin τ, cos τ) at the tangency angle τ (involute property: the string
//!   length equals the unwound arc, r_b t);
//! - two drive flanks meet on the internal common tangent of the base circles
//!   (the line of action of the *current* centres: it tilts and the working
//!   pressure angle changes as the centres move); on it the pinion flank lies at
//!   roll length s_p = r_bp t_p from T1 and the gear flank at L − s_g, so the
//!   gap is L − s_p − s_g less the profile deviations of both flanks
//!   (conjugate contact, exact for any centre displacement);
//! - outside the active profiles a tip corner can still touch the mating flank
//!   (corner contact, off the line of action: the extended contact of loaded
//!   teeth, or the premature contact of deviated ones): the gap of a corner
//!   point Q is its distance along the mating involute's normal through Q,
//!   ℓ − r_b t*, with ℓ = √(|Q − O|² − r_b²) the tangent length from Q;
//! - a tooth broken above r′ ends its involute there: past it its edge is a
//!   corner like the tip's, the flank's point at roll √(r′² − r_b²)
//!   ([`MeshFlanks::edge_contact`]);
//! - the coast flanks are the mirror images (reflection y → −y turns them into
//!   drive flanks), reached through the backlash.
//!
//! Rounding, not facets, limits the resolution: lengths of ~0.1 m in f64 carry
//! ~1e-17 m, and the cumulative angle of an hour's run (~7e5 rad) ~1e-10 rad,
//! i.e. ~2e-12 m on rig A's pinion.

use std::f64::consts::{PI, TAU};

use crate::gear::{GearGeometry, MeshGeometry};

/// Placement of one gear's toothing in the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose2 {
    /// Centre of the base circle, m (world x, y).
    pub centre_m: [f64; 2],
    /// Cumulative rotation, counter-clockwise positive, rad.
    pub angle_rad: f64,
}

impl Pose2 {
    /// The mirror image in y → −y (turns coast flanks into drive flanks).
    fn mirrored(&self) -> Self {
        Pose2 {
            centre_m: [self.centre_m[0], -self.centre_m[1]],
            angle_rad: -self.angle_rad,
        }
    }
}

/// Which features of the two teeth touch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactKind {
    /// Flank on flank, on the line of action.
    Conjugate,
    /// The pinion's tip corner on the gear's flank (past the end of the path of contact).
    PinionCorner,
    /// The gear's tip corner on the pinion's flank (before the start of the path).
    GearCorner,
}

/// One contact of a tooth pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlankContact {
    /// Signed gap along the contact normal, m: negative where the flanks overlap.
    pub gap_m: f64,
    /// Contact point (on the pinion's surface), m.
    pub point_m: [f64; 2],
    /// Unit normal: the direction of the force on the gear.
    pub normal: [f64; 2],
    /// Roll length of the contact on the pinion's flank, m.
    pub pinion_roll_m: f64,
    /// Roll length of the contact on the gear's flank, m.
    pub gear_roll_m: f64,
    /// Which features touch.
    pub kind: ContactKind,
}

/// The involute flanks of one gear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlankSide {
    /// Base radius r_b, m.
    pub base_radius_m: f64,
    /// Number of teeth z.
    pub teeth: u32,
    /// Half angular thickness at the base circle ψ_b, rad.
    pub base_half_angle_rad: f64,
    /// Roll length where the involute begins (form circle), m.
    pub form_roll_m: f64,
    /// Roll length at the tip circle, m.
    pub tip_roll_m: f64,
    /// Centre-line angle of tooth 0 in the body frame, rad.
    pub centre0_rad: f64,
    /// +1: tooth k at centre0 + 2πk/z; −1: at centre0 − 2πk/z.
    pub sense: f64,
}

impl FlankSide {
    fn new(geo: &GearGeometry, centre0_rad: f64, sense: f64) -> Self {
        FlankSide {
            base_radius_m: geo.base_radius_m,
            teeth: geo.teeth,
            base_half_angle_rad: geo.half_tooth_angle_at(geo.base_radius_m),
            form_roll_m: geo.form_roll_m(),
            tip_roll_m: geo.tip_roll_m(),
            centre0_rad,
            sense,
        }
    }

    /// Centre-line angle of tooth `tooth` in the body frame, rad.
    #[inline]
    pub fn tooth_centre_rad(&self, tooth: u32) -> f64 {
        self.centre0_rad + self.sense * TAU * tooth as f64 / self.teeth as f64
    }

    /// World polar angle where the drive flank of `tooth` leaves the base circle, rad.
    #[inline]
    fn origin_rad(&self, pose: &Pose2, tooth: u32) -> f64 {
        pose.angle_rad + self.tooth_centre_rad(tooth) + self.base_half_angle_rad
    }

    fn mirrored(&self) -> Self {
        FlankSide {
            centre0_rad: -self.centre0_rad,
            sense: -self.sense,
            ..*self
        }
    }

    /// Whether roll length `s` lies on the involute part of the flank.
    #[inline]
    fn on_flank(&self, s: f64) -> bool {
        s >= self.form_roll_m && s <= self.tip_roll_m
    }

    /// The point of the drive flank of `tooth` at roll length `roll_m`: its
    /// tip corner at the tip roll, a break edge's corner where a tooth broken
    /// there ends its involute, m.
    fn corner_at(&self, pose: &Pose2, tooth: u32, roll_m: f64) -> [f64; 2] {
        let t = roll_m / self.base_radius_m;
        let tau = self.origin_rad(pose, tooth) - t;
        let (s, c) = tau.sin_cos();
        let rb = self.base_radius_m;
        [pose.centre_m[0] + rb * (c - t * s), pose.centre_m[1] + rb * (s + t * c)]
    }

    /// Signed distance of point `q` from the drive flank of `tooth` along the
    /// flank's normal through q, with the roll length of its foot and the normal;
    /// None when q is inside the base circle.
    fn point_gap(&self, pose: &Pose2, tooth: u32, q: [f64; 2]) -> Option<(f64, f64, [f64; 2])> {
        let (vx, vy) = (q[0] - pose.centre_m[0], q[1] - pose.centre_m[1]);
        let rb = self.base_radius_m;
        let rho2 = vx * vx + vy * vy;
        if rho2 <= rb * rb {
            return None;
        }
        let l = (rho2 - rb * rb).sqrt();
        let tau = vy.atan2(vx) - (l / rb).atan();
        let t = wrap(self.origin_rad(pose, tooth) - tau);
        let (s, c) = tau.sin_cos();
        Some((l - rb * t, rb * t, [-s, c]))
    }
}

/// Angle reduced to (−π, π].
#[inline]
fn wrap(a: f64) -> f64 {
    let r = a - TAU * (a / TAU).round();
    if r <= -PI {
        r + TAU
    } else {
        r
    }
}

/// The flanks of a mesh and their contact computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshFlanks {
    /// Pinion flanks: tooth k's centre line at −2πk/z_p (teeth numbered in the
    /// order they enter the mesh of a counter-clockwise pinion; rig A sheet).
    pub pinion: FlankSide,
    /// Gear flanks: tooth j's centre line at π + β₀ + 2πj/z_g, β₀ placing gear
    /// tooth j on pinion tooth j at the nominal centre distance.
    pub gear: FlankSide,
}

impl MeshFlanks {
    /// Flanks of a mesh geometry. With the pinion centre at the origin, the gear
    /// centre at (a, 0) and both angles zero, pinion tooth 0's centre line crosses
    /// the pitch point and the drive flanks of pair 0 touch.
    pub fn new(geometry: &MeshGeometry) -> Self {
        let pinion = FlankSide::new(&geometry.pinion, 0.0, -1.0);
        let mut gear = FlankSide::new(&geometry.gear, PI, 1.0);
        // Gear tooth 0's centre line lags the pitch point by β₀ at the mesh's zero.
        gear.centre0_rad = PI + geometry.gear_tooth0_lag_rad();
        MeshFlanks { pinion, gear }
    }

    /// Contact of the drive flanks of pinion tooth `tp` and gear tooth `tg`, with
    /// the profile deviations `dev_p(s_p)`, `dev_g(s_g)` (material added along the
    /// normal, m). None where neither the flanks nor a tip corner face each other.
    pub fn drive_contact(
        &self,
        p: &Pose2,
        g: &Pose2,
        tp: u32,
        tg: u32,
        dev_p: &dyn Fn(f64) -> f64,
        dev_g: &dyn Fn(f64) -> f64,
    ) -> Option<FlankContact> {
        contact(&self.pinion, &self.gear, p, g, tp, tg, dev_p, dev_g)
    }

    /// Contact of the coast flanks (reached through the backlash `backlash_m`
    /// along the line of action), without profile deviations: the scene's
    /// deviations are those of the loaded flanks.
    pub fn coast_contact(&self, p: &Pose2, g: &Pose2, tp: u32, tg: u32, backlash_m: f64) -> Option<FlankContact> {
        let none = |_: f64| 0.0;
        let c = contact(
            &self.pinion.mirrored(),
            &self.gear.mirrored(),
            &p.mirrored(),
            &g.mirrored(),
            tp,
            tg,
            &none,
            &none,
        )?;
        Some(FlankContact {
            gap_m: c.gap_m + backlash_m,
            point_m: [c.point_m[0], -c.point_m[1]],
            normal: [c.normal[0], -c.normal[1]],
            ..c
        })
    }

    /// Pinion teeth whose drive flank crosses the current line of action within
    /// `margin_m` of the active profile, each with the gear tooth facing it.
    pub fn facing_pairs(&self, p: &Pose2, g: &Pose2, margin_m: f64, out: &mut Vec<(u32, u32)>) {
        out.clear();
        let Some(line) = Line::of(&self.pinion, &self.gear, p, g) else {
            return;
        };
        let (pin, gear) = (&self.pinion, &self.gear);
        let (rbp, rbg) = (pin.base_radius_m, gear.base_radius_m);
        let (zp, zg) = (pin.teeth as f64, gear.teeth as f64);
        // t_p(k) = φ_p + c0 + σ_p 2πk/z_p + ψ_bp − τ within [s_lo, s_hi]/r_bp.
        let (s_lo, s_hi) = (
            (line.length_m - gear.tip_roll_m).max(pin.form_roll_m) - margin_m,
            pin.tip_roll_m + margin_m,
        );
        let phase_p = p.angle_rad + pin.centre0_rad + pin.base_half_angle_rad - line.tau_rad;
        let (a, b) = (
            pin.sense * (s_lo / rbp - phase_p) * zp / TAU,
            pin.sense * (s_hi / rbp - phase_p) * zp / TAU,
        );
        let phase_g = g.angle_rad + gear.centre0_rad + gear.base_half_angle_rad - line.tau_rad - PI;
        for k in (a.min(b).ceil() as i64)..=(a.max(b).floor() as i64) {
            let sp = rbp * (phase_p + pin.sense * TAU * k as f64 / zp);
            // t_g(j) = phase_g + σ_g 2πj/z_g should equal (L − s_p)/r_bg.
            let j = (gear.sense * ((line.length_m - sp) / rbg - phase_g) * zg / TAU).round() as i64;
            out.push((k.rem_euclid(zp as i64) as u32, j.rem_euclid(zg as i64) as u32));
        }
    }
}

impl MeshFlanks {
    /// As [`MeshFlanks::facing_pairs`] for the coast flanks.
    pub fn facing_coast_pairs(&self, p: &Pose2, g: &Pose2, margin_m: f64, out: &mut Vec<(u32, u32)>) {
        let mirrored = MeshFlanks {
            pinion: self.pinion.mirrored(),
            gear: self.gear.mirrored(),
        };
        mirrored.facing_pairs(&p.mirrored(), &g.mirrored(), margin_m, out);
    }
}

/// The current internal common tangent of the base circles (drive sense).
struct Line {
    /// Tangency angle on the pinion τ, rad (the LOA direction is (−sin τ, cos τ)).
    tau_rad: f64,
    /// Length T1T2, m.
    length_m: f64,
    /// T1, m.
    t1: [f64; 2],
    /// Direction from T1 to T2.
    dir: [f64; 2],
}

impl Line {
    fn of(pin: &FlankSide, gear: &FlankSide, p: &Pose2, g: &Pose2) -> Option<Line> {
        let (dx, dy) = (g.centre_m[0] - p.centre_m[0], g.centre_m[1] - p.centre_m[1]);
        let d = dx.hypot(dy);
        let rsum = pin.base_radius_m + gear.base_radius_m;
        if d <= rsum {
            return None;
        }
        let aw = (rsum / d).acos();
        let tau = dy.atan2(dx) - aw;
        let (s, c) = tau.sin_cos();
        Some(Line {
            tau_rad: tau,
            length_m: d * aw.sin(),
            t1: [
                p.centre_m[0] + pin.base_radius_m * c,
                p.centre_m[1] + pin.base_radius_m * s,
            ],
            dir: [-s, c],
        })
    }
}

#[allow(clippy::too_many_arguments)]
fn contact(
    pin: &FlankSide,
    gear: &FlankSide,
    p: &Pose2,
    g: &Pose2,
    tp: u32,
    tg: u32,
    dev_p: &dyn Fn(f64) -> f64,
    dev_g: &dyn Fn(f64) -> f64,
) -> Option<FlankContact> {
    let (line, sp, sg) = facing_rolls(pin, gear, p, g, tp, tg)?;
    if pin.on_flank(sp) && gear.on_flank(sg) {
        return Some(FlankContact {
            gap_m: line.length_m - sp - sg - dev_p(sp) - dev_g(sg),
            point_m: [line.t1[0] + sp * line.dir[0], line.t1[1] + sp * line.dir[1]],
            normal: line.dir,
            pinion_roll_m: sp,
            gear_roll_m: sg,
            kind: ContactKind::Conjugate,
        });
    }
    if sg > gear.tip_roll_m && sp < pin.tip_roll_m {
        // The gear's tip corner against the pinion's flank (approach side).
        return corner_contact((pin, gear), (p, g), (tp, tg), (false, gear.tip_roll_m), (dev_p, dev_g));
    }
    if sp > pin.tip_roll_m && sg < gear.tip_roll_m {
        // The pinion's tip corner against the gear's flank (recess side).
        return corner_contact((pin, gear), (p, g), (tp, tg), (true, pin.tip_roll_m), (dev_p, dev_g));
    }
    None
}

/// The current line of action and the rolls on it of the drive flanks of
/// pinion tooth `tp` and gear tooth `tg`, where they face each other: flanks
/// one base pitch apart along the line belong to neighbouring teeth, so the
/// gear flank facing the pinion's is the one within half a pitch of it.
fn facing_rolls(pin: &FlankSide, gear: &FlankSide, p: &Pose2, g: &Pose2, tp: u32, tg: u32) -> Option<(Line, f64, f64)> {
    let line = Line::of(pin, gear, p, g)?;
    let sp = pin.base_radius_m * wrap(pin.origin_rad(p, tp) - line.tau_rad);
    let sg = gear.base_radius_m * wrap(gear.origin_rad(g, tg) - line.tau_rad - PI);
    let pitch = TAU * pin.base_radius_m / pin.teeth as f64;
    ((line.length_m - sp - sg).abs() <= 0.5 * pitch).then_some((line, sp, sg))
}

/// The corner at roll `corner_roll_m` of pinion tooth `tp` (`on_pinion`) or
/// of gear tooth `tg` against the other's drive flank (a tip corner, or a
/// broken tooth's edge), with both flanks' deviations; the mating flank's
/// outward normal n pushes the corner, so a pinion corner's contact normal
/// (on the gear) is −n.
fn corner_contact(
    (pin, gear): (&FlankSide, &FlankSide),
    (p, g): (&Pose2, &Pose2),
    (tp, tg): (u32, u32),
    (on_pinion, corner_roll_m): (bool, f64),
    (dev_p, dev_g): (&dyn Fn(f64) -> f64, &dyn Fn(f64) -> f64),
) -> Option<FlankContact> {
    if on_pinion {
        let (gap, q, n, roll) = corner(pin, p, tp, corner_roll_m, gear, g, tg, dev_g)?;
        Some(FlankContact {
            gap_m: gap - dev_p(corner_roll_m),
            point_m: q,
            normal: [-n[0], -n[1]],
            pinion_roll_m: corner_roll_m,
            gear_roll_m: roll,
            kind: ContactKind::PinionCorner,
        })
    } else {
        let (gap, q, n, roll) = corner(gear, g, tg, corner_roll_m, pin, p, tp, dev_p)?;
        Some(FlankContact {
            gap_m: gap - dev_g(corner_roll_m),
            point_m: q,
            normal: n,
            pinion_roll_m: roll,
            gear_roll_m: corner_roll_m,
            kind: ContactKind::GearCorner,
        })
    }
}

/// The corner of a broken tooth's edge against the mating drive flank: the
/// edge's contact, the broken tooth's conjugate roll on the current line of
/// action and the line's length T1T2, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeContact {
    /// The corner's contact (kind `PinionCorner` for a pinion tooth's edge,
    /// `GearCorner` for a gear tooth's).
    pub contact: FlankContact,
    /// Roll length of the broken tooth's flank on the line of action, m.
    pub conjugate_roll_m: f64,
    /// Length of the line of action T1T2, m.
    pub loa_length_m: f64,
}

impl MeshFlanks {
    /// The break edge of pinion tooth `tp` (its involute ending at roll
    /// `edge_roll_m`, `on_pinion`) or of gear tooth `tg` against the other's
    /// drive flank, once the line of action has run past the edge on the
    /// broken tooth (its conjugate point lies on material that is gone) and
    /// while the mating flank's involute still faces the corner; the gap is
    /// the corner's distance along the mating involute's normal, as a tip
    /// corner's ([`ContactKind`]), less the mating flank's deviation.
    pub fn edge_contact(
        &self,
        (p, g): (&Pose2, &Pose2),
        (tp, tg): (u32, u32),
        (on_pinion, edge_roll_m): (bool, f64),
        (dev_p, dev_g): (&dyn Fn(f64) -> f64, &dyn Fn(f64) -> f64),
    ) -> Option<EdgeContact> {
        let (pin, gear) = (&self.pinion, &self.gear);
        let (line, sp, sg) = facing_rolls(pin, gear, p, g, tp, tg)?;
        // Past the edge on the broken tooth, the mate still on its involute.
        let (own, mate, mate_tip) = if on_pinion {
            (sp, sg, gear.tip_roll_m)
        } else {
            (sg, sp, pin.tip_roll_m)
        };
        if !(own > edge_roll_m && mate < mate_tip) {
            return None;
        }
        let contact = corner_contact((pin, gear), (p, g), (tp, tg), (on_pinion, edge_roll_m), (dev_p, dev_g))?;
        Some(EdgeContact {
            contact,
            conjugate_roll_m: own,
            loa_length_m: line.length_m,
        })
    }
}

/// The corner at roll `corner_roll_m` (its tip, or a break edge) of tooth `tt`
/// of `tip` against the drive flank of tooth `tf` of `flank`: (gap less the
/// flank's deviation, corner point, the flank's
/// outward normal, roll length of the foot on the flank); None where the foot
/// is off the flank's involute.
#[allow(clippy::too_many_arguments)]
fn corner(
    tip: &FlankSide,
    tip_pose: &Pose2,
    tt: u32,
    corner_roll_m: f64,
    flank: &FlankSide,
    flank_pose: &Pose2,
    tf: u32,
    dev_flank: &dyn Fn(f64) -> f64,
) -> Option<(f64, [f64; 2], [f64; 2], f64)> {
    let q = tip.corner_at(tip_pose, tt, corner_roll_m);
    let (gap, roll, n) = flank.point_gap(flank_pose, tf, q)?;
    flank.on_flank(roll).then(|| (gap - dev_flank(roll), q, n, roll))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lumped::rig_a_mesh_spec;

    fn rig_a() -> (MeshGeometry, MeshFlanks) {
        let spec = rig_a_mesh_spec();
        let g = MeshGeometry::new(&spec.pinion, &spec.gear, spec.centre_distance_m).unwrap();
        let f = MeshFlanks::new(&g);
        (g, f)
    }

    fn poses(g: &MeshGeometry, theta: f64, dp: [f64; 3], dg: [f64; 3]) -> (Pose2, Pose2) {
        let ratio = g.gear.base_radius_m / g.pinion.base_radius_m;
        (
            Pose2 {
                centre_m: [dp[0], dp[1]],
                angle_rad: theta + dp[2],
            },
            Pose2 {
                centre_m: [g.centre_distance_m + dg[0], dg[1]],
                angle_rad: -theta / ratio + dg[2],
            },
        )
    }

    const NONE: fn(f64) -> f64 = |_| 0.0;

    #[test]
    fn rigid_rolling_keeps_the_conjugate_gap_at_zero_on_the_lumped_roll() {
        // Involute kinematics: rigid gears at the nominal centre distance roll
        // with zero gap (to rounding, ~1e-15 m), and the contact sits at the roll
        // length the geometry module gives (`MeshGeometry::roll_of_index`).
        let (g, f) = rig_a();
        let mut pairs = Vec::new();
        for i in 0..400 {
            let theta = 0.013 * i as f64;
            let (p, q) = poses(&g, theta, [0.0; 3], [0.0; 3]);
            f.facing_pairs(&p, &q, 1e-3, &mut pairs);
            let mut conj = 0;
            for &(tp, tg) in &pairs {
                let Some(c) = f.drive_contact(&p, &q, tp, tg, &NONE, &NONE) else {
                    continue;
                };
                if c.kind == ContactKind::Conjugate
                    && c.pinion_roll_m >= g.start_roll_m
                    && c.pinion_roll_m <= g.end_roll_m
                {
                    conj += 1;
                    assert!(c.gap_m.abs() < 1e-14, "gap {:e} at θ {theta}", c.gap_m);
                    // The same pair and roll as the geometry module's kinematics.
                    let mut expected = Vec::new();
                    g.pairs_at(theta, &mut expected);
                    let e = expected
                        .iter()
                        .find(|e| e.pinion_tooth == tp)
                        .expect("pair on the path");
                    assert_eq!(e.gear_tooth, tg);
                    assert!((e.pinion_roll_m - c.pinion_roll_m).abs() < 1e-12);
                }
            }
            let mut expected = Vec::new();
            g.pairs_at(theta, &mut expected);
            assert_eq!(conj, expected.len(), "pairs in contact at θ {theta}");
        }
    }

    #[test]
    fn small_displacements_give_the_lumped_approach() {
        // To first order the overlap is δ = y_p + r_bp θ_p − y_g + r_bg θ_g
        // (seed 000 §1) with y along the LOA; x across it changes it only to second
        // order. Displacements of 1 µm: the second-order terms are ~1e-6 of δ.
        let (g, f) = rig_a();
        let aw = g.working_pressure_angle_rad;
        let (ny, nx) = ([aw.sin(), aw.cos()], [aw.cos(), -aw.sin()]);
        let (rbp, rbg) = (g.pinion.base_radius_m, g.gear.base_radius_m);
        let (yp, tp_, yg, tg_, xp) = (1.0e-6, 2.0e-6 / rbp, -0.5e-6, 1.5e-6 / rbg, 3e-6);
        let theta = 0.05;
        let (p, q) = poses(
            &g,
            theta,
            [yp * ny[0] + xp * nx[0], yp * ny[1] + xp * nx[1], tp_],
            [yg * ny[0], yg * ny[1], tg_],
        );
        let delta = yp + rbp * tp_ - yg + rbg * tg_;
        let mut pairs = Vec::new();
        f.facing_pairs(&p, &q, 0.0, &mut pairs);
        let mut seen = 0;
        for &(a, b) in &pairs {
            if let Some(c) = f.drive_contact(&p, &q, a, b, &NONE, &NONE) {
                if c.kind == ContactKind::Conjugate {
                    seen += 1;
                    assert!((-c.gap_m - delta).abs() < 1e-4 * delta, "{} vs {delta}", -c.gap_m);
                }
            }
        }
        assert!(seen >= 1);
    }

    #[test]
    fn coast_flanks_touch_at_zero_backlash_and_open_by_the_drive_approach() {
        // Standard gears at the standard centre distance have no backlash: both
        // flanks touch (gap 0 to rounding). Turning the pinion forward by δ/r_bp
        // closes the drive flanks by δ and opens the coast flanks by δ.
        let (g, f) = rig_a();
        let rbp = g.pinion.base_radius_m;
        for &(theta, d) in &[(0.0, 0.0), (0.02, 5e-6)] {
            let (p, q) = poses(&g, theta, [0.0, 0.0, d / rbp], [0.0; 3]);
            let mut pairs = Vec::new();
            f.facing_coast_pairs(&p, &q, 0.0, &mut pairs);
            assert!(!pairs.is_empty());
            let coast = pairs
                .iter()
                .filter_map(|&(tp, tg)| f.coast_contact(&p, &q, tp, tg, 0.0))
                .find(|c| c.kind == ContactKind::Conjugate);
            let c = coast.expect("coast flanks face each other");
            assert!((c.gap_m - d).abs() < 1e-12, "coast gap {:e}, expected {d:e}", c.gap_m);
        }
    }

    #[test]
    fn a_profile_slope_deviation_adds_its_value_to_the_overlap() {
        let (g, f) = rig_a();
        let (p, q) = poses(&g, 0.0, [0.0; 3], [0.0; 3]);
        let dev = |s: f64| 1e-5 * s; // 10 µm per metre of roll length
        let c = f.drive_contact(&p, &q, 0, 0, &dev, &NONE).unwrap();
        assert!((-c.gap_m - dev(c.pinion_roll_m)).abs() < 1e-15);
    }

    #[test]
    fn a_gear_tip_corner_touches_before_the_start_of_contact_under_load() {
        // Just before the theoretical start A the incoming pair's conjugate point
        // is beyond the gear's tip; with the pinion turned forward by δ = 6 µm/r_bp
        // (rig A's mean loaded approach) the gear's tip corner meets the pinion
        // flank off the line: corner contact. Near A the corner's path departs
        // from the conjugate flank quadratically, so the overlap falls as
        // δ (1 − (x/x₀)²) with the roll distance x before A, and vanishes at x₀
        // of the order √(2 δ ρ) ≈ 0.3–0.5 mm for flank curvature radii ρ of
        // 10–20 mm. Checked: the quadratic law at x₀/2 within 5 %.
        let (g, f) = rig_a();
        let rbp = g.pinion.base_radius_m;
        let delta = 6e-6;
        let lead = (g.roll_of_index(0, 0.0) - g.start_roll_m) / rbp; // pair 0 at A
        let gap_at = |x: f64| {
            let (p, q) = poses(&g, -lead - x / rbp, [0.0, 0.0, delta / rbp], [0.0; 3]);
            let c = f.drive_contact(&p, &q, 0, 0, &NONE, &NONE).expect("corner faces flank");
            assert_eq!(c.kind, ContactKind::GearCorner);
            c.gap_m
        };
        assert!((gap_at(1e-9) + delta).abs() < 1e-8, "at A the corner overlaps by δ");
        let x0 = crate::gear::tooth::bisect(gap_at, 1e-6, 2e-3);
        assert!(x0 > 0.1e-3 && x0 < 1.0e-3, "corner contact extends {x0:e} m before A");
        let quadratic = -delta * (1.0 - 0.25);
        assert!(
            (gap_at(0.5 * x0) - quadratic).abs() < 0.05 * delta,
            "{:e} vs {quadratic:e}",
            gap_at(0.5 * x0)
        );
    }
}
