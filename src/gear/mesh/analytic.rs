//! The gear's volume from its exact geometry, independent of the triangulation:
//! face width × the area of the exact section (Green's theorem, A = ½∮(x dy −
//! y dx), along the involute, the trochoid fillet and the tip and root arcs)
//! minus the bore, minus what the faults remove.
//!
//! Closed forms where the curves have them: a circular arc of radius r over Δβ
//! gives ½ r² Δβ; the involute from roll length s1 to s2 sweeps
//! ½∫ r tan α_r dr = (s2³ − s1³) / (6 r_b) about the gear centre (r² = r_b² + s²).
//! The fillet, the deviated involute and the flank under a crack mouth are
//! integrated by 8-point Gauss–Legendre in their own parameters, split at every
//! breakpoint of the deviation so each panel is smooth. Pits remove depth ×
//! band height × width exactly (Cavalieri: the pit floor is the flank shifted
//! by the depth); a slit removes its band plus the sliver between the band's
//! mouth chord and the flank, integrated over the face with 2-point Gauss (the
//! area is quadratic in the depth scale, which is linear across each interval);
//! a broken tooth removes the section above its cut arc over its span.

use std::f64::consts::PI;

use super::flank::Flank;
use super::plan::{Active, GearPlan, ToothPlan};
use super::slit::Slit;

/// 8-point Gauss–Legendre nodes and weights on [−1, 1] (Abramowitz & Stegun 25.4.30).
const GL8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// Panels per smooth piece; 8 points each integrate the smooth flank to
/// rounding (the test against the closed-form involute checks it).
const PANELS: usize = 16;

/// ∫_a^b f by composite 8-point Gauss–Legendre.
fn gauss(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let h = (b - a) / PANELS as f64;
    let mut sum = 0.0;
    for i in 0..PANELS {
        let c = a + (i as f64 + 0.5) * h;
        for (x, w) in GL8 {
            sum += w * (f(c - 0.5 * h * x) + f(c + 0.5 * h * x));
        }
    }
    sum * 0.5 * h
}

/// ½∫ (x y' − y x') dp along a parametric curve from a to b, with the
/// derivative by central differences (step 1e-7 in p, error ~1e-9 relative).
fn green(point: &impl Fn(f64) -> [f64; 2], a: f64, b: f64) -> f64 {
    let h = 1e-7;
    let f = |p: f64| {
        let (q0, q1) = (point(p - h), point(p + h));
        let q = point(p);
        let d = [(q1[0] - q0[0]) / (2.0 * h), (q1[1] - q0[1]) / (2.0 * h)];
        0.5 * (q[0] * d[1] - q[1] * d[0])
    };
    gauss(&f, a, b)
}

/// ½ (A × B): the Green integral along a straight segment A → B.
fn green_segment(a: [f64; 2], b: [f64; 2]) -> f64 {
    0.5 * (a[0] * b[1] - b[0] * a[1])
}

/// Sector-area contributions of one gear's perfect tooth.
struct Healthy<'a> {
    plan: &'a GearPlan,
}

impl Healthy<'_> {
    /// Fillet from parameter p (0..1) to the form point, by Gauss in φ with the
    /// geometry's tangent.
    fn fillet(&self, flank: &Flank, p: f64) -> f64 {
        let geo = &self.plan.geo;
        let f = |phi: f64| {
            let q = geo.fillet_point(phi);
            let (dx, dy) = geo.fillet_tangent(phi);
            0.5 * (q.x_m * dy - q.y_m * dx)
        };
        gauss(&f, flank.phi_of(p), flank.phi_of(1.0))
    }

    /// The perfect flank from parameter p to the tip.
    fn flank_from(&self, flank: &Flank, p: f64) -> f64 {
        let geo = &self.plan.geo;
        let rb = geo.base_radius_m;
        let s_tip = geo.tip_roll_m();
        if p >= 1.0 {
            (s_tip.powi(3) - flank.roll_of(p).powi(3)) / (6.0 * rb)
        } else {
            self.fillet(flank, p) + (s_tip.powi(3) - geo.form_roll_m().powi(3)) / (6.0 * rb)
        }
    }

    /// The loaded flank (with its deviations and the step back to the perfect
    /// tip corner) from parameter p to the tip.
    fn loaded_from(&self, flank: &Flank, p: f64) -> f64 {
        if !flank.is_deviated() {
            return self.flank_from(flank, p);
        }
        let geo = &self.plan.geo;
        let mut b = flank.breakpoints();
        b.retain(|q| *q > p.max(1.0) && *q < 2.0);
        b.push(p.max(1.0));
        b.push(2.0);
        b.sort_by(f64::total_cmp);
        let point = |q: f64| flank.point(geo, q);
        let mut sum: f64 = b.windows(2).map(|w| green(&point, w[0], w[1])).sum();
        if p < 1.0 {
            sum += self.fillet(flank, p);
        }
        sum + green_segment(flank.point(geo, 2.0), flank.healthy_point(geo, 2.0))
    }

    /// Half the tip arc, ½ r_a² ψ_a.
    fn half_tip(&self) -> f64 {
        let geo = &self.plan.geo;
        0.5 * geo.tip_radius_m.powi(2) * geo.half_tooth_angle_at(geo.tip_radius_m)
    }

    /// Section area of a tooth's sector 2π/z (between the space centre lines), m².
    fn sector(&self, tooth: &ToothPlan) -> f64 {
        let geo = &self.plan.geo;
        let root = 0.5 * geo.root_radius_m.powi(2) * (PI / geo.teeth as f64 - geo.root_half_angle_rad).max(0.0);
        let half = root + self.half_tip();
        2.0 * half + self.flank_from(&tooth.flank, 0.0) + self.loaded_from(&tooth.flank, 0.0)
    }

    /// Area a slit removes at depth scale s: its band and the sliver up to the flank.
    fn slit(&self, tooth: &ToothPlan, slit: &Slit, s: f64) -> f64 {
        let geo = &self.plan.geo;
        let m_low = tooth.flank.point(geo, slit.p_low);
        let m_high = tooth.flank.point(geo, slit.p_high);
        let mut path = vec![m_low];
        path.extend(slit.band(s));
        path.push(m_high);
        let straight: f64 = path.windows(2).map(|w| green_segment(w[0], w[1])).sum();
        let back = -green(&|q: f64| tooth.flank.point(geo, q), slit.p_low, slit.p_high);
        (straight + back).abs()
    }

    /// Section area the faults of `act` remove from a tooth, m², at the ends of
    /// the interval (crack scales s0, s1 are averaged by the caller).
    fn removed_plain(&self, tooth: &ToothPlan, act: &Active) -> f64 {
        let geo = &self.plan.geo;
        let y_cut = act.cut.map(|c| tooth.flank.point(geo, c.p_right)[1]);
        let pits: f64 = act
            .pits
            .iter()
            .map(|p| p.depth_m * (p.y_hi.min(y_cut.unwrap_or(f64::INFINITY)) - p.y_lo).max(0.0))
            .sum();
        let cut = act.cut.map_or(0.0, |c| {
            let pr = tooth.flank.point(geo, c.p_right);
            let pl = tooth.flank.healthy_point(geo, c.p_left);
            let arc = 0.5 * c.radius_m.powi(2) * (pr[0].atan2(pr[1]) + pl[0].atan2(pl[1]));
            self.loaded_from(&tooth.flank, c.p_right) + self.flank_from(&tooth.flank, c.p_left) + 2.0 * self.half_tip()
                - arc
        });
        pits + cut
    }
}

/// The analytic volume of the planned gear, m³.
pub(crate) fn volume_m3(plan: &GearPlan) -> f64 {
    let h = Healthy { plan };
    let b = plan.face_width_m();
    let sectors: Vec<f64> = plan.teeth.iter().map(|t| h.sector(t)).collect();
    let full: f64 = sectors.iter().sum::<f64>() - PI * plan.geo.spec.bore_radius_m.powi(2);
    let mut removed = 0.0;
    for w in plan.stations.windows(2) {
        let (za, zb) = (w[0], w[1]);
        let dz = (zb - za) * b;
        for tooth in plan.teeth.iter().filter(|t| t.faulty) {
            let act = tooth.active(za, zb);
            let mut area = h.removed_plain(tooth, &act);
            // 2-point Gauss across the interval: exact for the quadratic A_slit(s(ζ)).
            let g = 0.5 / 3f64.sqrt();
            for (slit, s0, s1) in &act.slits {
                let at = |t: f64| h.slit(tooth, slit, s0 + (s1 - s0) * t);
                area += 0.5 * (at(0.5 - g) + at(0.5 + g));
            }
            removed += dz * area;
        }
    }
    full * b - removed
}

/// Largest chord error of the loaded-flank facets of the healthy tooth plan
/// `tooth`: distance of the curve's midpoint from each facet's chord, m, for
/// the fillet and the involute.
pub(crate) fn chord_errors_m(plan: &GearPlan, tooth: &ToothPlan) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for w in tooth.right.windows(2) {
        let ((p0, a), (p1, c)) = (w[0], w[1]);
        let m = tooth.flank.point(&plan.geo, 0.5 * (p0 + p1));
        let (dx, dy) = (c[0] - a[0], c[1] - a[1]);
        let d = ((m[0] - a[0]) * dy - (m[1] - a[1]) * dx).abs() / dx.hypot(dy);
        if p1 <= 1.0 {
            worst.0 = worst.0.max(d);
        } else {
            worst.1 = worst.1.max(d);
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn green_along_the_involute_in_roll_length_gives_its_closed_form() {
        // Involute of base radius r_b in roll length s: radius √(r_b² + s²), polar
        // angle inv α = s/r_b − atan(s/r_b); it sweeps (s2³ − s1³)/(6 r_b).
        let rb = 0.02;
        let inv = |s: f64| {
            let (r, th) = ((rb * rb + s * s).sqrt(), s / rb - (s / rb).atan());
            [r * th.cos(), r * th.sin()]
        };
        let (s1, s2): (f64, f64) = (0.002, 0.012);
        let exact = (s2.powi(3) - s1.powi(3)) / (6.0 * rb);
        // Smooth integrand: Gauss is exact to rounding; the central difference
        // (step 1e-7 on a parameter of order 1e-2) leaves ~1e-9 relative.
        assert!((green(&inv, s1, s2) - exact).abs() < 1e-8 * exact);
    }

    #[test]
    fn green_of_a_circle_is_its_area() {
        let r = 0.03;
        let c = |t: f64| [r * t.cos(), r * t.sin()];
        let a = green(&c, 0.0, 2.0 * PI);
        // Central differences with step 1e-7 on a unit-speed parameter: 1e-9 relative.
        assert!((a - PI * r * r).abs() < 1e-9 * PI * r * r);
    }
}
