//! Bending, shear and axial compliance of one tooth (or one slice of it) by the
//! potential energy method, on the tooth's real cross-section: root fillet
//! (trochoid) and involute, with cracks and pits changing the sections.
//!
//! Seed 000 §2.1 (Yang & Lin 1987; Tian 2004; Chen & Shao 2011):
//!
//! 1/K_b = ∫ [(Y_P − Y) cos α₁ − X_P sin α₁]² / (E I(Y)) dY
//! 1/K_s = ∫ 1.2 cos²α₁ / (G A(Y)) dY
//! 1/K_a = ∫ sin²α₁ / (E A(Y)) dY
//!
//! from the root circle up to the load point P = (X_P, Y_P) (gear frame of
//! `gear::tooth`), α₁ = α_y − ψ_y the angle of the load to the perpendicular of
//! the centre line, A = H W, I = H³ W / 12 with H the effective section height.
//! Cracked sections (seed 000 §2.2): above the crack mouth, H = h + min(h, h_q)
//! with h_q the crack tip's offset from the centre line (negative once the crack
//! has passed it). Pitted sections (seed 000 §2.3): ΔA = ΔW h_s and
//! ΔI = ΔW h_s³/12 + A ΔA (H/2 − h_s/2)² / (A − ΔA).
//!
//! The bending integrand is a quadratic in Y, so the integrals ∫Yⁿ/(EI) dY
//! (n = 0, 1, 2) and ∫1/A dY are accumulated once per tooth at segment ends;
//! a load point then costs one partial segment. Quadrature: composite
//! Gauss–Legendre in the fillet's generation parameter φ and the involute's
//! radius r, both smooth parametrisations (dY/dφ and dY/dr are finite), split at
//! every section discontinuity (crack mouth, pit edges) so each piece is smooth.

use crate::gear::tooth::bisect;
use crate::gear::GearGeometry;

/// A crack as the section model sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackCut {
    /// Height Y of the crack mouth on the flank, m: sections above it are cracked.
    pub mouth_y_m: f64,
    /// Offset h_q of the crack tip from the centre line, m (negative past it).
    pub tip_v_m: f64,
}

/// A pit as the section model sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitBand {
    /// Lower edge of the pitted band, Y, m.
    pub y_lo_m: f64,
    /// Upper edge, Y, m.
    pub y_hi_m: f64,
    /// Width removed from this slice's face, ΔW, m.
    pub removed_width_m: f64,
    /// Pit depth h_s, m.
    pub depth_m: f64,
}

/// How one tooth slice differs from the healthy one.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SectionCut {
    /// The crack, if any.
    pub crack: Option<CrackCut>,
    /// Pits on the loaded flank.
    pub pits: Vec<PitBand>,
    /// Contacts above this radius find no tooth (broken or chipped), m.
    pub broken_above_radius_m: Option<f64>,
}

/// Quadrature of the beam integrals (defaults converge to better than 1e-9
/// relative; see `tests::beam_quadrature_converges`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrature {
    /// Segments of the fillet in φ (default 12).
    pub fillet_segments: usize,
    /// Segments of the involute in r (default 24).
    pub involute_segments: usize,
    /// Gauss–Legendre points per segment (default 8).
    pub points: usize,
}

impl Default for Quadrature {
    fn default() -> Self {
        Quadrature {
            fillet_segments: 12,
            involute_segments: 24,
            points: 8,
        }
    }
}

/// Bending, shear and axial compliance of a tooth slice at a load point, m/N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BeamCompliance {
    /// 1/K_b, m/N.
    pub bending: f64,
    /// 1/K_s, m/N.
    pub shear: f64,
    /// 1/K_a, m/N.
    pub axial: f64,
}

/// Where and how the mesh force acts on one tooth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadPoint {
    /// Radius of the contact point, m.
    pub radius_m: f64,
    /// Half thickness at the contact, X_P, m.
    pub x_m: f64,
    /// Height of the contact along the centre line, Y_P, m.
    pub y_m: f64,
    /// Load angle α₁ to the perpendicular of the centre line, rad.
    pub load_angle_rad: f64,
}

impl LoadPoint {
    /// The load point of a contact at roll length `roll_m` on the involute.
    pub fn on_involute(geo: &GearGeometry, roll_m: f64) -> Self {
        let rb = geo.base_radius_m;
        let radius = rb.hypot(roll_m);
        let alpha_y = roll_m.atan2(rb);
        let psi = geo.half_tooth_angle_at(radius);
        LoadPoint {
            radius_m: radius,
            x_m: radius * psi.sin(),
            y_m: radius * psi.cos(),
            load_angle_rad: alpha_y - psi,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece {
    Fillet,
    Involute,
}

#[derive(Debug, Clone, Copy)]
struct Segment {
    piece: Piece,
    t0: f64,
    /// Y at t1, m.
    y1: f64,
    /// ∫ from the root to the segment's start: [Y⁰/EI, Y¹/EI, Y²/EI, 1/A], Y from the root.
    before: [f64; 4],
}

/// One tooth slice, precomputed for fast compliance evaluation.
#[derive(Debug, Clone)]
pub struct ToothBeam {
    width_m: f64,
    youngs_pa: f64,
    shear_pa: f64,
    y_root_m: f64,
    cut: SectionCut,
    segments: Vec<Segment>,
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl ToothBeam {
    /// The radius above which this slice is broken away, m (None: whole).
    pub fn broken_above_radius_m(&self) -> Option<f64> {
        self.cut.broken_above_radius_m
    }

    /// Builds the beam of a tooth slice of face width `width_m` with the given cut.
    pub fn new(geo: &GearGeometry, width_m: f64, cut: SectionCut, quad: Quadrature) -> Self {
        let (nodes, weights) = gauss_legendre(quad.points.max(1));
        let (phi0, phi1) = geo.fillet_range();
        let y_root = geo.fillet_point(phi0).y_m;
        let y_form = geo.fillet_point(phi1).y_m;
        // Section discontinuities, as heights.
        let mut breaks_y: Vec<f64> = Vec::new();
        if let Some(c) = cut.crack {
            breaks_y.push(c.mouth_y_m);
        }
        for p in &cut.pits {
            breaks_y.push(p.y_lo_m);
            breaks_y.push(p.y_hi_m);
        }
        let mut fillet_t = uniform(phi0, phi1, quad.fillet_segments.max(1));
        let mut inv_t = uniform(geo.form_radius_m, geo.tip_radius_m, quad.involute_segments.max(1));
        for &y in &breaks_y {
            if y > y_root && y < y_form {
                fillet_t.push(bisect(|p| geo.fillet_point(p).y_m - y, phi0, phi1));
            } else if y >= y_form && y < geo.involute_point(geo.tip_radius_m).y_m {
                inv_t.push(bisect(
                    |r| geo.involute_point(r).y_m - y,
                    geo.form_radius_m,
                    geo.tip_radius_m,
                ));
            }
        }
        sort_dedup(&mut fillet_t);
        sort_dedup(&mut inv_t);
        // φ falls from the root to the form point (the rack moves back as the
        // fillet is generated upwards): integrate root → form.
        if phi0 > phi1 {
            fillet_t.reverse();
        }
        let mut beam = ToothBeam {
            width_m,
            youngs_pa: geo.spec.material.youngs_modulus_pa,
            shear_pa: geo.spec.material.shear_modulus_pa(),
            y_root_m: y_root,
            cut,
            segments: Vec::new(),
            nodes,
            weights,
        };
        let mut acc = [0.0; 4];
        for (piece, ts) in [(Piece::Fillet, &fillet_t), (Piece::Involute, &inv_t)] {
            for w in ts.windows(2) {
                let seg = Segment {
                    piece,
                    t0: w[0],
                    y1: beam.point(geo, piece, w[1]).1,
                    before: acc,
                };
                let part = beam.integrate(geo, piece, w[0], w[1]);
                for k in 0..4 {
                    acc[k] += part[k];
                }
                beam.segments.push(seg);
            }
        }
        beam
    }

    fn point(&self, geo: &GearGeometry, piece: Piece, t: f64) -> (f64, f64, f64) {
        match piece {
            Piece::Fillet => {
                let p = geo.fillet_point(t);
                (p.x_m, p.y_m, geo.fillet_tangent(t).1)
            }
            Piece::Involute => {
                let p = geo.involute_point(t);
                (p.x_m, p.y_m, geo.involute_tangent(t).1)
            }
        }
    }

    /// 1/(E I) and 1/A of the section at height y with half thickness h, for this
    /// slice's cut. Infinite when the section is severed.
    fn section(&self, h: f64, y: f64) -> (f64, f64) {
        let mut height = 2.0 * h;
        if let Some(c) = self.cut.crack {
            if y >= c.mouth_y_m {
                height = h + h.min(c.tip_v_m);
            }
        }
        if height <= 1e-9 * h.max(1e-12) {
            return (f64::INFINITY, f64::INFINITY);
        }
        let mut area = height * self.width_m;
        let mut inertia = height.powi(3) * self.width_m / 12.0;
        for p in &self.cut.pits {
            if y >= p.y_lo_m && y <= p.y_hi_m {
                let da = p.removed_width_m * p.depth_m;
                if da >= area {
                    return (f64::INFINITY, f64::INFINITY);
                }
                let arm = 0.5 * height - 0.5 * p.depth_m;
                let di = p.removed_width_m * p.depth_m.powi(3) / 12.0 + area * da * arm * arm / (area - da);
                area -= da;
                inertia -= di;
            }
        }
        if inertia <= 0.0 || area <= 0.0 {
            return (f64::INFINITY, f64::INFINITY);
        }
        (1.0 / (self.youngs_pa * inertia), 1.0 / area)
    }

    /// [∫1/EI, ∫Y/EI, ∫Y²/EI, ∫1/A] dY over parameter range [t0, t1] of a piece,
    /// with Y measured from the root.
    fn integrate(&self, geo: &GearGeometry, piece: Piece, t0: f64, t1: f64) -> [f64; 4] {
        let half = 0.5 * (t1 - t0);
        let mid = 0.5 * (t1 + t0);
        let mut out = [0.0; 4];
        for (xi, w) in self.nodes.iter().zip(&self.weights) {
            let t = mid + half * xi;
            let (h, y, dy) = self.point(geo, piece, t);
            let (inv_ei, inv_a) = self.section(h, y);
            let yr = y - self.y_root_m;
            let wj = w * half * dy;
            out[0] += wj * inv_ei;
            out[1] += wj * inv_ei * yr;
            out[2] += wj * inv_ei * yr * yr;
            out[3] += wj * inv_a;
        }
        out
    }

    /// Compliance of the slice for a load at `load` (on the involute). Infinite
    /// components mean the slice carries no load there (severed or broken).
    pub fn compliance(&self, geo: &GearGeometry, load: &LoadPoint) -> BeamCompliance {
        if let Some(r) = self.cut.broken_above_radius_m {
            if load.radius_m > r {
                return BeamCompliance {
                    bending: f64::INFINITY,
                    shear: f64::INFINITY,
                    axial: f64::INFINITY,
                };
            }
        }
        let r = load.radius_m.clamp(geo.form_radius_m, geo.tip_radius_m);
        // The last involute segment whose start lies below r.
        let idx = self
            .segments
            .iter()
            .rposition(|s| s.piece == Piece::Involute && s.t0 <= r)
            .unwrap_or(self.segments.len() - 1);
        let seg = self.segments[idx];
        let part = self.integrate(geo, Piece::Involute, seg.t0, r);
        let mut j = seg.before;
        for k in 0..4 {
            j[k] += part[k];
        }
        let (s, c) = load.load_angle_rad.sin_cos();
        let a = c * (load.y_m - self.y_root_m) - s * load.x_m;
        let bending = a * a * j[0] - 2.0 * a * c * j[1] + c * c * j[2];
        BeamCompliance {
            bending: bending.max(0.0),
            shear: 1.2 * c * c / self.shear_pa * j[3],
            axial: s * s / self.youngs_pa * j[3],
        }
    }

    /// Face width of the slice, m.
    pub fn width_m(&self) -> f64 {
        self.width_m
    }

    /// The cut this slice was built with.
    pub fn cut(&self) -> &SectionCut {
        &self.cut
    }

    /// Height of the root (start of the beam), m.
    pub fn root_height_m(&self) -> f64 {
        self.y_root_m
    }

    /// Segment end heights, for diagnostics.
    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    /// Height Y of the tip end of the beam, m.
    pub fn tip_height_m(&self) -> f64 {
        self.segments.last().map(|s| s.y1).unwrap_or(self.y_root_m)
    }
}

fn uniform(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|i| a + (b - a) * i as f64 / n as f64).collect()
}

fn sort_dedup(v: &mut Vec<f64>) {
    v.sort_by(|a, b| a.total_cmp(b));
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-15 * (1.0 + b.abs()));
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n, Golub–Welsch
/// initial guesses cos(π(i − ¼)/(n + ½))).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // Three-term recurrence: after the loop pn = P_n(z), pm = P_{n-1}(z).
            let (mut pm, mut pn) = (1.0, z);
            for k in 2..=n {
                let pk = ((2 * k - 1) as f64 * z * pn - (k - 1) as f64 * pm) / k as f64;
                pm = pn;
                pn = pk;
            }
            dp = n as f64 * (z * pn - pm) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-15 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gear::GearSpec;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        // An n-point rule is exact for degree 2n − 1: ∫_{-1}^{1} x^6 dx = 2/7.
        let (x, w) = gauss_legendre(4);
        let s: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(6)).sum();
        assert!((s - 2.0 / 7.0).abs() < 1e-14);
        let total: f64 = w.iter().sum();
        assert!((total - 2.0).abs() < 1e-14);
    }

    #[test]
    fn beam_quadrature_converges() {
        // Doubling segments and points must change the compliance by < 1e-9
        // relative: the integrands are smooth in φ and r on each segment.
        let geo = GearGeometry::new(&GearSpec::standard("p", 23, 2e-3, 20e-3, 10e-3)).unwrap();
        let load = LoadPoint::on_involute(&geo, 0.5 * (geo.form_roll_m() + geo.tip_roll_m()));
        let coarse = Quadrature {
            fillet_segments: 3,
            involute_segments: 6,
            points: 4,
        };
        let fine = Quadrature {
            fillet_segments: 48,
            involute_segments: 96,
            points: 16,
        };
        let mut prev = f64::NAN;
        let mut errors = Vec::new();
        let reference = ToothBeam::new(&geo, 20e-3, SectionCut::default(), fine).compliance(&geo, &load);
        for q in [coarse, Quadrature::default()] {
            let c = ToothBeam::new(&geo, 20e-3, SectionCut::default(), q).compliance(&geo, &load);
            let err =
                ((c.bending + c.shear + c.axial) / (reference.bending + reference.shear + reference.axial) - 1.0).abs();
            errors.push(err);
            prev = err;
        }
        assert!(prev < 1e-9, "default quadrature error {prev:e} ({errors:?})");
        assert!(errors[0] > errors[1], "{errors:?}");
    }
}
