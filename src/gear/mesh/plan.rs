//! What the mesher and the analytic volume both need to know about one gear:
//! its geometry, the axial stations where the section changes, each tooth's
//! flank samples and faults, and the section outline of a tooth at a station.

use std::f64::consts::PI;

use crate::gear::{GearGeometry, MeshGeometry, ProfileDeviation};
use crate::scene::{Gear, Rig};

use super::flank::Flank;
use super::slit::Slit;
use super::{MeshError, MeshOptions};

/// A pit as the mesher cuts it: the flank between heights y_lo and y_hi moved
/// by −depth in X (the stiffness model's band, `stiffness::slicing`).
#[derive(Debug, Clone)]
pub(crate) struct PitPlan {
    pub p_lo: f64,
    pub p_hi: f64,
    pub y_lo: f64,
    pub y_hi: f64,
    pub depth_m: f64,
    /// Axial span, fractions of the face from the left face.
    pub zeta: (f64, f64),
}

/// A broken tooth: missing above `radius_m` over `zeta`.
#[derive(Debug, Clone)]
pub(crate) struct BreakPlan {
    pub radius_m: f64,
    /// Flank parameters of the cut on the loaded (deviated) and the other flank.
    pub p_right: f64,
    pub p_left: f64,
    /// Interior points of the cut arc, right to left, tooth frame.
    pub arc: Vec<[f64; 2]>,
    pub zeta: (f64, f64),
}

/// One tooth: its loaded flank, the samples of both flanks, its faults.
#[derive(Debug, Clone)]
pub(crate) struct ToothPlan {
    pub flank: Flank,
    /// Samples (p, point) of the loaded flank, increasing p.
    pub right: Vec<(f64, [f64; 2])>,
    /// Samples (p, point) of the perfect flank for the other side (mirrored in X
    /// when used), increasing p.
    pub left: Vec<(f64, [f64; 2])>,
    pub slits: Vec<Slit>,
    pub pits: Vec<PitPlan>,
    pub breaks: Vec<BreakPlan>,
    /// Carries a fault or deviation (so its sections are checked one by one).
    pub faulty: bool,
}

/// The features of one tooth that act over one axial interval, with the crack
/// scales at the interval's two ends.
pub(crate) struct Active<'a> {
    pub slits: Vec<(&'a Slit, f64, f64)>,
    pub pits: Vec<&'a PitPlan>,
    pub cut: Option<&'a BreakPlan>,
}

/// Everything about one gear's mesh but the triangles.
#[derive(Debug, Clone)]
pub(crate) struct GearPlan {
    pub name: String,
    pub link: String,
    pub geo: GearGeometry,
    /// Axial stations, fractions of the face width from the left face (z = −b/2).
    pub stations: Vec<f64>,
    pub teeth: Vec<ToothPlan>,
    /// Interior points of the right half of the root arc, from the space centre
    /// towards the fillet (tooth frame), and of the tip arc, right to left.
    pub root_arc: Vec<[f64; 2]>,
    pub tip_arc: Vec<[f64; 2]>,
    /// The fillets of neighbouring teeth meet above the root circle (no root arc).
    pub fillets_meet: bool,
    /// Radius of the space-centre points, m.
    pub space_radius_m: f64,
    /// Bore segments per tooth pitch.
    pub bore_per_tooth: usize,
    /// Offset of the toothing from the axis in the gear plane (eccentricity), m.
    pub offset_m: [f64; 2],
    /// Unit vectors of the gear plane (e1, e2) and the axis in the link frame.
    pub frame: [[f64; 3]; 3],
}

/// Two flank parameters that the sampling merged (it merges breakpoints closer than 1e-12).
fn near(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-11
}

fn arc(r: f64, from: f64, to: f64, segments: usize) -> Vec<[f64; 2]> {
    (1..segments)
        .map(|i| {
            let b = from + (to - from) * i as f64 / segments as f64;
            [r * b.sin(), r * b.cos()]
        })
        .collect()
}

/// Active profile [s0, s_f] of `gear` in the first mesh it belongs to (the
/// range `stiffness::tvms` evaluates deviations over); the whole involute when
/// it meshes with nothing.
fn active_profile(rig: &Rig, gear: &Gear, geo: &GearGeometry) -> (f64, f64) {
    for m in rig.meshes() {
        let s = &m.spec;
        let is_pinion = s.pinion.name == gear.spec.name;
        if !is_pinion && s.gear.name != gear.spec.name {
            continue;
        }
        if let Ok(g) = MeshGeometry::new(&s.pinion, &s.gear, s.centre_distance_m) {
            return if is_pinion {
                (g.start_roll_m, g.end_roll_m)
            } else {
                (g.loa_length_m - g.end_roll_m, g.loa_length_m - g.start_roll_m)
            };
        }
    }
    (geo.form_roll_m(), geo.tip_roll_m())
}

/// The gear plane and axis in the link frame: the axis of the joint whose child
/// is the gear's link (z when none), e1 the link's x projected on the plane.
fn axis_frame(rig: &Rig, link: &str) -> [[f64; 3]; 3] {
    let a = rig
        .joints()
        .iter()
        .find(|j| j.child == link)
        .map(|j| j.axis)
        .filter(|a| a.norm() > 1e-12)
        .map(|a| a.normalize())
        .unwrap_or_else(nalgebra::Vector3::z);
    let x = nalgebra::Vector3::x();
    let e1 = {
        let p = x - a * a.dot(&x);
        if p.norm() > 1e-6 {
            p.normalize()
        } else {
            let y = nalgebra::Vector3::y();
            (y - a * a.dot(&y)).normalize()
        }
    };
    let e2 = a.cross(&e1);
    [[e1.x, e1.y, e1.z], [e2.x, e2.y, e2.z], [a.x, a.y, a.z]]
}

impl GearPlan {
    pub(crate) fn new(rig: &Rig, gear: &Gear, opts: &MeshOptions) -> Result<Self, MeshError> {
        let name = gear.spec.name.clone();
        opts.check().map_err(|reason| MeshError::Options {
            gear: name.clone(),
            reason,
        })?;
        let geo = GearGeometry::new(&gear.spec).map_err(|source| MeshError::Geometry {
            gear: name.clone(),
            source,
        })?;
        let z = geo.teeth;
        let b = gear.spec.face_width_m;
        let half_space = PI / z as f64;
        let fillets_meet = geo.root_half_angle_rad >= half_space * (1.0 - 1e-9);
        let root0 = geo.fillet_point(geo.fillet_range().0);
        let space_radius_m = if fillets_meet {
            root0.x_m.hypot(root0.y_m)
        } else {
            geo.root_radius_m
        };
        let root_arc = if fillets_meet {
            Vec::new()
        } else {
            // Fewer segments where the root arc is short (fillets nearly meeting).
            let share = (half_space - geo.root_half_angle_rad) / half_space;
            let n = ((opts.root_segments as f64 * share * 2.0).round() as usize).clamp(1, opts.root_segments);
            arc(geo.root_radius_m, half_space, geo.root_half_angle_rad, n)
        };
        let psi_a = geo.half_tooth_angle_at(geo.tip_radius_m);
        let tip_arc = arc(geo.tip_radius_m, psi_a, -psi_a, opts.tip_segments);
        let active = active_profile(rig, gear, &geo);
        let fault = |tooth: u32, reason: String| MeshError::Fault {
            gear: name.clone(),
            tooth,
            reason,
        };
        let faults = &gear.faults;
        let ramp = opts.crack_opening_m / b;
        let mut stations = vec![0.0, 1.0];
        stations.extend((1..opts.face_slices).map(|i| i as f64 / opts.face_slices as f64));
        let mut teeth = Vec::with_capacity(z as usize);
        for slot in 0..z {
            // The faults of the tooth whose label sits in this slot.
            let k = if opts.clockwise_numbering { (z - slot) % z } else { slot };
            let devs: Vec<ProfileDeviation> = faults
                .deviations
                .iter()
                .filter(|(sel, _)| sel.contains(k))
                .map(|(_, d)| d.clone())
                .collect();
            let flank = Flank::new(&geo, devs, active);
            let mut slits = Vec::new();
            for (_, crack) in faults.cracks.iter().filter(|(t, _)| *t == k) {
                let s = Slit::new(&geo, &flank, crack, opts.crack_opening_m, opts.min_crack_depth_m, ramp)
                    .map_err(|r| fault(k, format!("crack: {r}")))?;
                for p in &s.pieces {
                    stations.extend([p.zeta.0, p.zeta.1]);
                }
                slits.push(s);
            }
            let mut pits = Vec::new();
            for (_, pit) in faults.pits.iter().filter(|(t, _)| *t == k) {
                let yc = geo.involute_point(pit.centre_radius_m).y_m;
                let (y_lo, y_hi) = (yc - pit.length_m / 2.0, yc + pit.length_m / 2.0);
                let (y_min, y_max) = (flank.point(&geo, 0.0)[1], flank.point(&geo, 2.0)[1]);
                if y_lo <= y_min || y_hi >= y_max {
                    return Err(fault(
                        k,
                        format!(
                            "pit band Y {:.4}..{:.4} mm leaves the flank ({:.4}..{:.4} mm)",
                            y_lo * 1e3,
                            y_hi * 1e3,
                            y_min * 1e3,
                            y_max * 1e3
                        ),
                    ));
                }
                let zeta = (
                    ((pit.axial_position_m - pit.width_m / 2.0) / b).clamp(0.0, 1.0),
                    ((pit.axial_position_m + pit.width_m / 2.0) / b).clamp(0.0, 1.0),
                );
                if zeta.1 <= zeta.0 {
                    return Err(fault(k, "pit lies outside the face width".into()));
                }
                stations.extend([zeta.0, zeta.1]);
                pits.push(PitPlan {
                    p_lo: flank.param_at_height(&geo, y_lo),
                    p_hi: flank.param_at_height(&geo, y_hi),
                    y_lo,
                    y_hi,
                    depth_m: pit.depth_m,
                    zeta,
                });
            }
            let mut breaks = Vec::new();
            for (_, br) in faults.broken.iter().filter(|(t, _)| *t == k) {
                let r0 = flank.point(&geo, 0.0);
                let r_min = r0[0].hypot(r0[1]);
                let r = (geo.tip_radius_m - br.height_lost_m).max(geo.root_radius_m);
                let (p_right, p_left) = if r <= r_min + 1e-6 * geo.spec.module_m {
                    (0.0, 0.0)
                } else {
                    let healthy = Flank::new(&geo, Vec::new(), active);
                    (flank.param_at_radius(&geo, r), healthy.param_at_radius(&geo, r))
                };
                let pr = flank.point(&geo, p_right);
                let pl = flank.healthy_point(&geo, p_left);
                let (br_, bl) = (pr[0].atan2(pr[1]), -pl[0].atan2(pl[1]));
                let rc = pr[0].hypot(pr[1]);
                let n = ((opts.tip_segments as f64 * (br_ - bl) / (2.0 * psi_a)).ceil() as usize).max(2);
                let zeta = (br.face_span[0], br.face_span[1]);
                stations.extend([zeta.0, zeta.1]);
                breaks.push(BreakPlan {
                    radius_m: rc,
                    p_right,
                    p_left,
                    arc: arc(rc, br_, bl, n),
                    zeta,
                });
            }
            let mut extra: Vec<f64> = Vec::new();
            for s in &slits {
                extra.extend([s.p_low, s.p_high]);
            }
            for p in &pits {
                extra.extend([p.p_lo, p.p_hi]);
            }
            for c in &breaks {
                extra.push(c.p_right);
            }
            let left_extra: Vec<f64> = breaks.iter().map(|c| c.p_left).collect();
            let deviated = flank.is_deviated();
            let right = flank.sample(&geo, &extra, opts.fillet_segments, opts.flank_segments, deviated);
            let left = flank.sample(&geo, &left_extra, opts.fillet_segments, opts.flank_segments, false);
            let faulty = deviated || !slits.is_empty() || !pits.is_empty() || !breaks.is_empty();
            let plan = ToothPlan {
                flank,
                right,
                left,
                slits,
                pits,
                breaks,
                faulty,
            };
            plan.check_overlaps().map_err(|r| fault(k, r))?;
            plan.check_pits_against_breaks().map_err(|r| fault(k, r))?;
            teeth.push(plan);
        }
        stations.sort_by(f64::total_cmp);
        stations.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        // φ_e counts from tooth 0's centre line towards tooth 1 (scene doc).
        let offset_m = match (opts.eccentricity, faults.eccentricity) {
            (true, Some(e)) => {
                let towards_tooth_1 = if opts.clockwise_numbering { -1.0 } else { 1.0 };
                [
                    e.eccentricity_m * e.phase_rad.cos(),
                    towards_tooth_1 * e.eccentricity_m * e.phase_rad.sin(),
                ]
            }
            _ => [0.0, 0.0],
        };
        Ok(GearPlan {
            name,
            link: gear.link.clone(),
            bore_per_tooth: opts.bore_segments.div_ceil(z as usize).max(1),
            geo,
            stations,
            teeth,
            root_arc,
            tip_arc,
            fillets_meet,
            space_radius_m,
            offset_m,
            frame: axis_frame(rig, &gear.link),
        })
    }

    /// Face width b, m.
    pub(crate) fn face_width_m(&self) -> f64 {
        self.geo.spec.face_width_m
    }

    /// Axial coordinate of station ζ in the link frame, m (face centred on z = 0).
    pub(crate) fn z_of(&self, zeta: f64) -> f64 {
        (zeta - 0.5) * self.face_width_m()
    }

    /// Gear-plane point of tooth-frame point (X, Y) on tooth k: the tooth's centre
    /// line at polar angle 2πk/z, its loaded flank (+X) on the clockwise side.
    pub(crate) fn to_plane(&self, k: u32, p: [f64; 2]) -> [f64; 2] {
        let th = 2.0 * PI * k as f64 / self.geo.teeth as f64;
        let (s, c) = th.sin_cos();
        [
            p[1] * c + p[0] * s + self.offset_m[0],
            p[1] * s - p[0] * c + self.offset_m[1],
        ]
    }

    /// Link-frame position of gear-plane point `q` at axial coordinate z.
    pub(crate) fn to_link(&self, q: [f64; 2], z: f64) -> [f64; 3] {
        let [e1, e2, a] = self.frame;
        [0, 1, 2].map(|i| q[0] * e1[i] + q[1] * e2[i] + z * a[i])
    }
}

impl ToothPlan {
    /// Faults whose flank ranges overlap cannot both be cut (they are reported).
    fn check_overlaps(&self) -> Result<(), String> {
        let mut ranges: Vec<(f64, f64, (f64, f64), &str)> = Vec::new();
        for s in &self.slits {
            let zeta = s
                .pieces
                .iter()
                .filter(|p| p.present)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
                    (a.0.min(p.zeta.0), a.1.max(p.zeta.1))
                });
            ranges.push((s.p_low, s.p_high, zeta, "crack"));
        }
        for p in &self.pits {
            ranges.push((p.p_lo, p.p_hi, p.zeta, "pit"));
        }
        for (i, a) in ranges.iter().enumerate() {
            for b in &ranges[i + 1..] {
                let axial = a.2 .0 < b.2 .1 && b.2 .0 < a.2 .1;
                if axial && a.0 < b.1 && b.0 < a.1 {
                    return Err(format!(
                        "a {} and a {} overlap on the flank; the mesher cannot cut both",
                        a.3, b.3
                    ));
                }
            }
        }
        Ok(())
    }

    /// A pit whose band the cut of a broken tooth crosses, over a common axial
    /// span, would leave a lip of material that exists on one side of the break
    /// only; the mesher does not cut that case.
    fn check_pits_against_breaks(&self) -> Result<(), String> {
        for p in &self.pits {
            for c in &self.breaks {
                let axial = p.zeta.0 < c.zeta.1 && c.zeta.0 < p.zeta.1;
                if axial && p.p_lo < c.p_right && c.p_right < p.p_hi {
                    return Err("a pit crosses the cut of the broken tooth; the mesher cannot cut both".into());
                }
            }
        }
        Ok(())
    }

    /// The features acting over the interval [ζa, ζb].
    pub(crate) fn active(&self, za: f64, zb: f64) -> Active<'_> {
        let mid = 0.5 * (za + zb);
        let inside = |z: (f64, f64)| mid > z.0 && mid < z.1;
        Active {
            slits: self
                .slits
                .iter()
                .filter_map(|s| {
                    let piece = s.piece_at(mid)?;
                    piece.present.then(|| (s, piece.scale_at(za), piece.scale_at(zb)))
                })
                .collect(),
            pits: self.pits.iter().filter(|p| inside(p.zeta)).collect(),
            cut: self
                .breaks
                .iter()
                .filter(|c| inside(c.zeta))
                .min_by(|a, b| a.radius_m.total_cmp(&b.radius_m)),
        }
    }

    /// The tooth's section outline (tooth frame) between the two space-centre
    /// points, which are not included, counter-clockwise about the gear centre:
    /// root arc, loaded flank up, tip (or cut), other flank down, root arc.
    /// `scale` picks the crack scale at the interval's start (0) or end (1).
    pub(crate) fn outline(&self, plan: &GearPlan, act: &Active, end: usize) -> Result<Vec<[f64; 2]>, String> {
        let mut out: Vec<[f64; 2]> = plan.root_arc.clone();
        let p_top = act.cut.map_or(2.0, |c| c.p_right);
        let skip_first = plan.fillets_meet;
        let mut i = 0;
        let right = &self.right;
        while i < right.len() {
            let (p, pt) = right[i];
            if p > p_top && !near(p, p_top) {
                break;
            }
            if i == 0 && skip_first {
                i += 1;
                continue;
            }
            if let Some((slit, s0, s1)) = act.slits.iter().find(|(s, _, _)| near(s.p_low, p)) {
                if let Some(c) = act.cut {
                    if slit.p_high >= c.p_right {
                        return Err("a crack mouth above the broken-off part cannot be cut".into());
                    }
                }
                out.push(pt);
                out.extend(slit.band(if end == 0 { *s0 } else { *s1 }));
                while i < right.len() && right[i].0 < slit.p_high && !near(right[i].0, slit.p_high) {
                    i += 1;
                }
                continue;
            }
            if let Some(pit) = act.pits.iter().find(|q| near(q.p_lo, p)) {
                let hi = pit.p_hi.min(p_top);
                out.push(pt);
                let mut last = pt;
                while i < right.len() && (right[i].0 <= hi || near(right[i].0, hi)) {
                    let q = right[i].1;
                    out.push([q[0] - pit.depth_m, q[1]]);
                    last = q;
                    i += 1;
                }
                out.push(last);
                continue;
            }
            out.push(pt);
            i += 1;
        }
        match act.cut {
            Some(c) => out.extend(c.arc.iter().copied()),
            None => {
                let tip = right[right.len() - 1].1;
                let healthy_tip = self.left[self.left.len() - 1].1;
                if tip != healthy_tip {
                    out.push(healthy_tip);
                }
                out.extend(plan.tip_arc.iter().copied());
            }
        }
        let p_left_top = act.cut.map_or(2.0, |c| c.p_left);
        for (j, &(p, pt)) in self.left.iter().enumerate().rev() {
            if (p > p_left_top && !near(p, p_left_top)) || (j == 0 && skip_first) {
                continue;
            }
            out.push([-pt[0], pt[1]]);
        }
        out.extend(plan.root_arc.iter().rev().map(|q| [-q[0], q[1]]));
        for slit in &act.slits {
            let band = slit.0.band(if end == 0 { slit.1 } else { slit.2 });
            if let Some(c) = act.cut {
                if band.iter().any(|q| q[0].hypot(q[1]) >= c.radius_m) {
                    return Err("the crack reaches the broken-off part of the tooth".into());
                }
            }
        }
        Ok(out)
    }
}
