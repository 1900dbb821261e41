//! The loaded (right) flank of one tooth as one parametric curve, with the
//! tooth's profile deviations applied along the flank normal, and the crack
//! slit cut into it.
//!
//! Tooth frame of `gear::tooth`: +Y along the tooth centre line, +X towards the
//! loaded flank. The flank parameter p runs over [0, 2]: p ∈ [0, 1] is the root
//! fillet, uniform in arc length from the root point to the form point; p ∈ [1, 2] is the involute, linear in roll length s from the form
//! circle to the tip circle (uniform in s keeps the chord error of the facets
//! near the base circle small: the involute's radius of curvature there is s).

use crate::gear::tooth::bisect;
use crate::gear::{GearGeometry, ProfileDeviation};

/// The loaded flank of one tooth.
#[derive(Debug, Clone)]
pub(crate) struct Flank {
    /// Deviation terms of this tooth (they add up); empty for a perfect flank.
    deviations: Vec<ProfileDeviation>,
    /// Active profile [s0, s_f] the deviations are evaluated over, m of roll length.
    active: (f64, f64),
    /// Roll lengths of the form and tip circles, m.
    s_form: f64,
    s_tip: f64,
    /// Below this roll length the deviation is ramped linearly to zero at the
    /// form circle, so the deviated involute meets the fillet without a step, m.
    taper_end: f64,
    /// Fillet generation parameter φ at equal steps of arc length from the root
    /// point to the form point, rad (so p ∈ [0, 1] is uniform in arc length).
    fillet_phi: Vec<f64>,
}

/// Arc-length steps of the fillet table.
const FILLET_TABLE: usize = 256;

/// φ at equal arc-length fractions of the fillet, by the trapezoid rule on a
/// fine φ grid and linear inversion.
fn fillet_table(geo: &GearGeometry) -> Vec<f64> {
    let (a, b) = geo.fillet_range();
    let n = 4 * FILLET_TABLE;
    let phis: Vec<f64> = (0..=n).map(|i| a + (b - a) * i as f64 / n as f64).collect();
    let mut cum = vec![0.0];
    for w in phis.windows(2) {
        let (p, q) = (geo.fillet_point(w[0]), geo.fillet_point(w[1]));
        cum.push(cum[cum.len() - 1] + (q.x_m - p.x_m).hypot(q.y_m - p.y_m));
    }
    let total = cum[n];
    let mut out = Vec::with_capacity(FILLET_TABLE + 1);
    let mut j = 0;
    for i in 0..=FILLET_TABLE {
        let target = total * i as f64 / FILLET_TABLE as f64;
        while j + 1 < n && cum[j + 1] < target {
            j += 1;
        }
        let t = ((target - cum[j]) / (cum[j + 1] - cum[j]).max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
        out.push(phis[j] + t * (phis[j + 1] - phis[j]));
    }
    out[0] = a;
    out[FILLET_TABLE] = b;
    out
}

impl Flank {
    /// The flank of `geo` with `deviations` over the active profile `active`.
    pub(crate) fn new(geo: &GearGeometry, deviations: Vec<ProfileDeviation>, active: (f64, f64)) -> Self {
        let (s_form, s_tip) = (geo.form_roll_m(), geo.tip_roll_m());
        // A ramp of at least 0.1 % of the involute: a deviation that is not zero at
        // the form circle (crowning, or an active profile reaching the form circle)
        // becomes a steep flank of that length instead of a step.
        let taper_end = active.0.max(s_form + 1e-3 * (s_tip - s_form)).min(s_tip);
        Flank {
            deviations,
            active,
            s_form,
            s_tip,
            taper_end,
            fillet_phi: fillet_table(geo),
        }
    }

    /// Whether any deviation applies.
    pub(crate) fn is_deviated(&self) -> bool {
        !self.deviations.is_empty()
    }

    /// Roll length of involute parameter p ∈ [1, 2], m.
    pub(crate) fn roll_of(&self, p: f64) -> f64 {
        self.s_form + (p - 1.0) * (self.s_tip - self.s_form)
    }

    /// Involute parameter of roll length s, m.
    pub(crate) fn param_of_roll(&self, s: f64) -> f64 {
        1.0 + (s - self.s_form) / (self.s_tip - self.s_form)
    }

    /// Fillet generation parameter φ of p ∈ [0, 1], rad.
    pub(crate) fn phi_of(&self, p: f64) -> f64 {
        let x = p.clamp(0.0, 1.0) * FILLET_TABLE as f64;
        let i = (x.floor() as usize).min(FILLET_TABLE - 1);
        let t = x - i as f64;
        self.fillet_phi[i] + t * (self.fillet_phi[i + 1] - self.fillet_phi[i])
    }

    /// Deviation e(s) normal to the flank, m (positive adds material), with the
    /// ramp below the start of the active profile.
    pub(crate) fn deviation_m(&self, s: f64) -> f64 {
        if self.deviations.is_empty() {
            return 0.0;
        }
        let e = |s: f64| -> f64 {
            self.deviations
                .iter()
                .map(|d| d.at(s, self.active.0, self.active.1))
                .sum()
        };
        if s >= self.taper_end {
            e(s)
        } else {
            e(self.taper_end) * ((s - self.s_form) / (self.taper_end - self.s_form)).max(0.0)
        }
    }

    /// Points of the perfect involute at roll length s: position and outward unit normal.
    fn involute_with_normal(geo: &GearGeometry, s: f64) -> ([f64; 2], [f64; 2]) {
        let r = (geo.base_radius_m.powi(2) + s * s).sqrt();
        let q = geo.involute_point(r);
        let (tx, ty) = geo.involute_tangent(r);
        let l = tx.hypot(ty);
        ([q.x_m, q.y_m], [ty / l, -tx / l])
    }

    /// Point of the perfect (undeviated) flank at p, m.
    pub(crate) fn healthy_point(&self, geo: &GearGeometry, p: f64) -> [f64; 2] {
        if p < 1.0 {
            let q = geo.fillet_point(self.phi_of(p));
            [q.x_m, q.y_m]
        } else {
            let r = (geo.base_radius_m.powi(2) + self.roll_of(p).powi(2)).sqrt();
            let q = geo.involute_point(r.min(geo.tip_radius_m));
            [q.x_m, q.y_m]
        }
    }

    /// Point of this (deviated) flank at p, m.
    pub(crate) fn point(&self, geo: &GearGeometry, p: f64) -> [f64; 2] {
        if p < 1.0 || !self.is_deviated() {
            return self.healthy_point(geo, p);
        }
        let s = self.roll_of(p);
        let (q, n) = Self::involute_with_normal(geo, s);
        let e = self.deviation_m(s);
        [q[0] + e * n[0], q[1] + e * n[1]]
    }

    /// The parameters where the flank's shape changes character (form point,
    /// ends of the deviation ramp and of the active profile, chart knots): the
    /// sampling puts vertices there.
    pub(crate) fn breakpoints(&self) -> Vec<f64> {
        let mut b = vec![0.0, 1.0, 2.0];
        if self.is_deviated() {
            let mut rolls = vec![self.taper_end, self.active.0, self.active.1];
            for d in &self.deviations {
                match d {
                    ProfileDeviation::Chart { points_m } => {
                        rolls.extend(points_m.iter().map(|pt| self.active.0 + pt[0]))
                    }
                    ProfileDeviation::TipRelief { length_m, .. } => rolls.push(self.active.1 - length_m),
                    _ => {}
                }
            }
            b.extend(
                rolls
                    .into_iter()
                    .filter(|s| *s > self.s_form && *s < self.s_tip)
                    .map(|s| self.param_of_roll(s)),
            );
        }
        b
    }

    /// Parameter where the flank reaches radius r (bisection; the radius grows
    /// monotonically along the flank).
    pub(crate) fn param_at_radius(&self, geo: &GearGeometry, radius_m: f64) -> f64 {
        let f = |p: f64| {
            let q = self.point(geo, p);
            q[0].hypot(q[1]) - radius_m
        };
        if f(0.0) >= 0.0 {
            return 0.0;
        }
        if f(2.0) <= 0.0 {
            return 2.0;
        }
        bisect(f, 0.0, 2.0)
    }

    /// Parameter where the flank reaches height Y (monotone in Y), clamped to [0, 2].
    pub(crate) fn param_at_height(&self, geo: &GearGeometry, y_m: f64) -> f64 {
        let f = |p: f64| self.point(geo, p)[1] - y_m;
        if f(0.0) >= 0.0 {
            return 0.0;
        }
        if f(2.0) <= 0.0 {
            return 2.0;
        }
        bisect(f, 0.0, 2.0)
    }

    /// Samples the flank over [0, 2] with vertices at every breakpoint and
    /// `fillet_segments` / `involute_segments` segments over the whole fillet
    /// and involute (each interval between breakpoints gets its share, at least
    /// one). Returns (p, point) pairs in increasing p.
    pub(crate) fn sample(
        &self,
        geo: &GearGeometry,
        extra: &[f64],
        fillet_segments: usize,
        involute_segments: usize,
        deviated: bool,
    ) -> Vec<(f64, [f64; 2])> {
        let mut b: Vec<f64> = if deviated {
            self.breakpoints()
        } else {
            vec![0.0, 1.0, 2.0]
        };
        b.extend(extra.iter().copied().filter(|p| *p > 0.0 && *p < 2.0));
        b.sort_by(f64::total_cmp);
        b.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let at = |p: f64| {
            if deviated {
                self.point(geo, p)
            } else {
                self.healthy_point(geo, p)
            }
        };
        let mut out = Vec::new();
        for w in b.windows(2) {
            let (a, c) = (w[0], w[1]);
            let per_unit = if c <= 1.0 { fillet_segments } else { involute_segments } as f64;
            let n = ((c - a) * per_unit).ceil().max(1.0) as usize;
            for i in 0..n {
                let p = if i == 0 { a } else { a + (c - a) * i as f64 / n as f64 };
                out.push((p, at(p)));
            }
        }
        out.push((2.0, at(2.0)));
        out
    }
}
