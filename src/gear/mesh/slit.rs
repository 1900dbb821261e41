//! A root crack as a thin slit cut into the tooth, and its depth across the face.
//!
//! The slit is the band of width w (`MeshOptions::crack_opening_m`) centred on
//! the crack path, mitred at the polyline's corners and squared off at the tip.
//! Where the crack is shallower (seed 003's non-uniform cracks) the path is
//! scaled about its mouth by the face profile's scale s: the same homothety as
//! `GearGeometry::crack_mouth_and_tip`, so the tip is where the stiffness model
//! puts it. A homothety keeps every segment's direction, so the band's sides
//! meet the flank at the same two points (M_low, M_high) for every depth, and
//! each band vertex moves linearly with s: between axial stations where s is
//! linear in z the slit's faces are ruled exactly by the mesh's quads.
//! An area of a mitred band is w × (centre-line length), exactly.

use crate::gear::tooth::bisect;
use crate::gear::{CrackPath, FaceProfile, GearGeometry, RootCrack};

use super::flank::Flank;

/// The slit of one crack on one tooth, tooth frame (X, Y), m.
#[derive(Debug, Clone)]
pub(crate) struct Slit {
    /// Mouth (homothety centre), m.
    pub mouth: [f64; 2],
    /// Path points after the mouth at full depth, relative to the mouth, m.
    pub offsets: Vec<[f64; 2]>,
    /// Half the opening w/2, m.
    pub half_opening_m: f64,
    /// Flank parameters where the band's two sides leave the flank (low < high).
    pub p_low: f64,
    pub p_high: f64,
    /// Side (+1: left of the path direction, −1: right) that meets the flank at p_low.
    side_low: f64,
    /// Linear pieces of the depth scale across the face.
    pub pieces: Vec<DepthPiece>,
}

/// The crack's depth scale over [ζa, ζb] (fractions of the face width from the
/// left face): s = sa at ζa to sb at ζb, linearly; `present` when the slit is
/// cut there (s × full length ≥ the minimum depth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DepthPiece {
    pub zeta: (f64, f64),
    pub scale: (f64, f64),
    pub present: bool,
}

impl DepthPiece {
    /// Scale at ζ inside the piece; exact at the ends so that neighbouring
    /// stations get bit-identical vertices.
    pub(crate) fn scale_at(&self, zeta: f64) -> f64 {
        if zeta <= self.zeta.0 {
            self.scale.0
        } else if zeta >= self.zeta.1 {
            self.scale.1
        } else {
            self.scale.0 + (self.scale.1 - self.scale.0) * (zeta - self.zeta.0) / (self.zeta.1 - self.zeta.0)
        }
    }
}

fn unit(a: [f64; 2]) -> [f64; 2] {
    let l = a[0].hypot(a[1]);
    [a[0] / l, a[1] / l]
}

/// Linear pieces of a face profile over [0, 1]. A step between two depths that
/// are both cut becomes a ramp of width `ramp` (a homothetic slit cannot make a
/// step between two depths with a wall that closes); a step to a depth below
/// `s_min` is an end wall of the slit. Pieces are split where s crosses s_min.
pub(crate) fn depth_pieces(profile: &FaceProfile, s_min: f64, ramp: f64) -> Vec<DepthPiece> {
    let mut pts: Vec<(f64, f64)> = if profile.points.is_empty() {
        vec![(0.0, 1.0), (1.0, 1.0)]
    } else {
        profile.points.clone()
    };
    if pts[0].0 > 0.0 {
        pts.insert(0, (0.0, pts[0].1));
    }
    if pts[pts.len() - 1].0 < 1.0 {
        pts.push((1.0, pts[pts.len() - 1].1));
    }
    for i in 1..pts.len() {
        let ((z0, s0), (z1, s1)) = (pts[i - 1], pts[i]);
        if z1 - z0 <= 1e-12 && s0.min(s1) >= s_min && s0 != s1 {
            let room_after = pts.get(i + 1).map_or(0.0, |p| p.0 - z1);
            let room_before = if i >= 2 { z0 - pts[i - 2].0 } else { 0.0 };
            if room_after > 0.0 {
                pts[i].0 = z1 + ramp.min(room_after / 2.0);
            } else if room_before > 0.0 {
                pts[i - 1].0 = z0 - ramp.min(room_before / 2.0);
            }
        }
    }
    let mut out = Vec::new();
    for w in pts.windows(2) {
        let ((za, sa), (zb, sb)) = (w[0], w[1]);
        if zb - za <= 1e-12 {
            continue;
        }
        let crosses = (sa - s_min) * (sb - s_min) < 0.0;
        if crosses {
            let zc = za + (s_min - sa) / (sb - sa) * (zb - za);
            for (z, s) in [((za, zc), (sa, s_min)), ((zc, zb), (s_min, sb))] {
                let mid = 0.5 * (s.0 + s.1);
                out.push(DepthPiece {
                    zeta: z,
                    scale: s,
                    present: mid >= s_min,
                });
            }
        } else {
            out.push(DepthPiece {
                zeta: (za, zb),
                scale: (sa, sb),
                present: 0.5 * (sa + sb) >= s_min && sa.min(sb) >= s_min * (1.0 - 1e-12),
            });
        }
    }
    out
}

impl Slit {
    /// The slit of `crack` on a tooth whose loaded flank is `flank`; `None` when
    /// a band side never meets the flank near the mouth (reported by the caller).
    pub(crate) fn new(
        geo: &GearGeometry,
        flank: &Flank,
        crack: &RootCrack,
        opening_m: f64,
        min_depth_m: f64,
        ramp_zeta: f64,
    ) -> Result<Self, String> {
        let (mouth, points) = match &crack.path {
            CrackPath::Straight { .. } => {
                let (m, t) = geo.crack_mouth_and_tip(crack, 1.0).map_err(|e| e.to_string())?;
                ([m[1], m[0]], vec![[t[1], t[0]]])
            }
            CrackPath::Polyline { points_m } => (
                [points_m[0][1], points_m[0][0]],
                points_m[1..].iter().map(|p| [p[1], p[0]]).collect::<Vec<_>>(),
            ),
        };
        let offsets: Vec<[f64; 2]> = points.iter().map(|p| [p[0] - mouth[0], p[1] - mouth[1]]).collect();
        let mut full = 0.0;
        let mut prev = [0.0, 0.0];
        for o in &offsets {
            let l = (o[0] - prev[0]).hypot(o[1] - prev[1]);
            if l <= 1e-9 {
                return Err("two consecutive crack path points coincide".into());
            }
            full += l;
            prev = *o;
        }
        let half = opening_m / 2.0;
        let u1 = unit(offsets[0]);
        let n1 = [-u1[1], u1[0]];
        let p_mouth = flank.param_at_height(geo, mouth[1]);
        let crossing = |side: f64| -> Option<f64> {
            let base = [mouth[0] + side * half * n1[0], mouth[1] + side * half * n1[1]];
            let g = |p: f64| {
                let q = flank.point(geo, p);
                u1[0] * (q[1] - base[1]) - u1[1] * (q[0] - base[0])
            };
            // The sign change nearest the mouth, searched outwards in steps of 1e-3.
            let g0 = g(p_mouth);
            if g0 == 0.0 {
                return Some(p_mouth);
            }
            for k in 1..=400 {
                for dir in [-1.0, 1.0] {
                    let (a, b) = (p_mouth + dir * (k - 1) as f64 * 1e-3, p_mouth + dir * k as f64 * 1e-3);
                    if !(0.0..=2.0).contains(&b) {
                        continue;
                    }
                    if g(a) * g(b) <= 0.0 {
                        return Some(bisect(g, a.min(b), a.max(b)));
                    }
                }
            }
            None
        };
        let (pp, pm) = match (crossing(1.0), crossing(-1.0)) {
            (Some(a), Some(b)) => (a, b),
            _ => return Err("the slit's sides do not meet the loaded flank near the crack mouth".into()),
        };
        if (pp - pm).abs() < 1e-12 {
            return Err("the crack runs along the flank".into());
        }
        let (p_low, p_high, side_low) = if pp < pm { (pp, pm, 1.0) } else { (pm, pp, -1.0) };
        let s_min = min_depth_m / full;
        Ok(Slit {
            mouth,
            offsets,
            half_opening_m: half,
            p_low,
            p_high,
            side_low,
            pieces: depth_pieces(&crack.across_face, s_min, ramp_zeta),
        })
    }

    /// The band's vertices at scale s, from the side that meets the flank at
    /// p_low to the tip and back along the other side (the flank points M_low
    /// and M_high themselves excluded).
    pub(crate) fn band(&self, s: f64) -> Vec<[f64; 2]> {
        let q: Vec<[f64; 2]> = std::iter::once(self.mouth)
            .chain(
                self.offsets
                    .iter()
                    .map(|o| [self.mouth[0] + s * o[0], self.mouth[1] + s * o[1]]),
            )
            .collect();
        let normals: Vec<[f64; 2]> = q
            .windows(2)
            .map(|w| {
                let u = unit([w[1][0] - w[0][0], w[1][1] - w[0][1]]);
                [-u[1], u[0]]
            })
            .collect();
        let n = q.len() - 1;
        let h = self.half_opening_m;
        let side = |sigma: f64| -> Vec<[f64; 2]> {
            let mut v = Vec::with_capacity(n);
            for i in 1..n {
                let (a, b) = (normals[i - 1], normals[i]);
                let d = 1.0 + a[0] * b[0] + a[1] * b[1];
                let m = [(a[0] + b[0]) / d, (a[1] + b[1]) / d];
                v.push([q[i][0] + sigma * h * m[0], q[i][1] + sigma * h * m[1]]);
            }
            let t = normals[n - 1];
            v.push([q[n][0] + sigma * h * t[0], q[n][1] + sigma * h * t[1]]);
            v
        };
        let mut out = side(self.side_low);
        let mut back = side(-self.side_low);
        back.reverse();
        out.extend(back);
        out
    }

    /// The depth piece over the axial interval with midpoint ζ.
    pub(crate) fn piece_at(&self, zeta_mid: f64) -> Option<&DepthPiece> {
        self.pieces
            .iter()
            .find(|p| zeta_mid >= p.zeta.0 && zeta_mid <= p.zeta.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partial_width_profile_gives_a_cut_then_an_uncut_piece() {
        let p = depth_pieces(&FaceProfile::partial_width(0.5), 0.05, 1e-3);
        assert_eq!(p.len(), 2);
        assert!(p[0].present && !p[1].present);
        assert!((p[0].zeta.1 - 0.5).abs() < 1e-15 && (p[1].zeta.0 - 0.5).abs() < 1e-15);
    }

    #[test]
    fn ramp_to_zero_is_split_where_the_depth_reaches_the_minimum() {
        let prof = FaceProfile {
            points: vec![(0.0, 1.0), (1.0, 0.0)],
        };
        let p = depth_pieces(&prof, 0.1, 1e-3);
        assert_eq!(p.len(), 2);
        assert!((p[0].zeta.1 - 0.9).abs() < 1e-12 && p[0].present && !p[1].present);
    }

    #[test]
    fn step_between_two_cut_depths_becomes_a_ramp() {
        let prof = FaceProfile {
            points: vec![(0.0, 1.0), (0.5, 1.0), (0.5, 0.5), (1.0, 0.5)],
        };
        let p = depth_pieces(&prof, 0.1, 1e-2);
        assert_eq!(p.len(), 3);
        assert!(p.iter().all(|q| q.present));
        assert!((p[1].zeta.1 - p[1].zeta.0 - 1e-2).abs() < 1e-12);
    }
}
