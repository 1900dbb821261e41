//! The gear-mesh force element shared by the lumped models: pair-resolved,
//! contact-aware, with mesh damping, optional backlash and tooth friction.
//!
//! Coordinates (rig A sheet): y along the line of action (LOA), x perpendicular
//! to it in the gear plane, pointing from the pinion centre towards the pinion's
//! base tangency point T1; both rotations θ are counted in the pinion's driving
//! sense, so that rolling without deflection keeps R_bp θ_p + R_bg θ_g = 0 and
//! the flank approach is δ = y_p + R_bp θ_p − y_g + R_bg θ_g (seed 000 §1).
//! A positive normal force F compresses the drive flanks: it pushes the pinion
//! by −F ŷ and the gear by +F ŷ.
//!
//! Per slice s of pair i (seed 003: slices across the face; one slice is the
//! 2-D model of seed 000), with approach δ_s = δ + L_s δ' at axial offset L_s:
//! - drive flank: F_is = k_is (δ_s + e_i) where positive (tooth separation
//!   gives zero force);
//! - back flank, only with a backlash b (along the LOA): F_is = k_is (δ_s + b)
//!   where δ_s < −b. The back flanks are given the drive flanks' stiffness and
//!   no profile error (no tables of the back flanks exist);
//! - damping c_m δ̇_s · k_is / Σk, only on slices in contact: with every pair
//!   closed this is c_m δ̇ (rig A sheet), and it vanishes when the teeth part;
//!   a slice's force is cut at zero (a contact does not pull);
//! - friction μ |F_is| across the LOA, reversing at the pitch point (seed 000
//!   §1, F_f = f F_p, pair by pair). Its lever arms are the roll lengths s_p,
//!   s_g of the contact (seed 000's R tan β ∓ H);
//! - extended contact (default on, [`super::corner_contact`]): the pair just
//!   before A and the pair just after E, each with the kinematic error −ε(u)
//!   of its tip corner's rigid gap, touch when δ exceeds ε;
//! - the break edge of a broken tooth ([`BreakEdge`]): where the involute of
//!   a tooth ends below its tip, its conjugate contact ends there and the
//!   edge's corner carries on off the line of action, as the tip corner does
//!   beyond E (or before A), so that a chip of vanishing height changes
//!   nothing.

use super::corner_contact::{CornerGap, CornerGaps, PathEnd};
use super::operating_mesh::{OperatingMesh, WorkingGeometry};
use super::pair_table::{PairTable, TOOTH_TABLE_POINTS};
use crate::gear::ContactPair;
use crate::stiffness::MeshStiffness;

/// Where the mesh stiffness comes from.
#[derive(Debug, Clone)]
pub enum StiffnessSource {
    /// Tabulated, pair-resolved TVMS (the normal case).
    Tvms(Box<MeshStiffness>),
    /// One constant-stiffness contact at the pitch point (linear checks and
    /// closed-form tests): no kinematic error, no friction lever.
    Constant {
        /// Mesh stiffness, N/m.
        stiffness_n_per_m: f64,
        /// Base radius of the pinion, m.
        pinion_base_radius_m: f64,
        /// Base radius of the gear, m.
        gear_base_radius_m: f64,
    },
}

impl StiffnessSource {
    /// Base radii (pinion, gear), m.
    pub fn base_radii_m(&self) -> (f64, f64) {
        match self {
            StiffnessSource::Tvms(ms) => (ms.geometry.pinion.base_radius_m, ms.geometry.gear.base_radius_m),
            StiffnessSource::Constant {
                pinion_base_radius_m,
                gear_base_radius_m,
                ..
            } => (*pinion_base_radius_m, *gear_base_radius_m),
        }
    }
}

/// The resultant of the mesh on the pinion and the gear.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MeshLoad {
    /// Normal force F along the LOA (elastic + damping), N; positive on the drive flanks.
    pub normal_n: f64,
    /// Σ_s F_s L_s, N·m: the normal force's moment about the mid-plane.
    pub normal_moment_nm: f64,
    /// Friction force on the pinion along x, N (the gear receives its opposite).
    pub friction_n: f64,
    /// Σ_s f_s L_s, N·m: the friction force's moment about the mid-plane.
    pub friction_moment_nm: f64,
    /// Friction torque on the pinion, in the θ sense, N·m.
    pub friction_torque_pinion_nm: f64,
    /// Friction torque on the gear, in the θ sense, N·m.
    pub friction_torque_gear_nm: f64,
    /// Stiffness of the slices in contact, N/m.
    pub contact_stiffness_n_per_m: f64,
    /// Force on the pinion along x from the tilt of the corner contacts'
    /// normals off the line of action, N (the gear receives its opposite;
    /// [`super::corner_contact`]).
    pub corner_across_n: f64,
    /// Σ_s of that force's slices times L_s, N·m.
    pub corner_across_moment_nm: f64,
    /// Torque on the pinion (θ sense) that the corner contacts' levers add to
    /// −r_bp F, N·m.
    pub corner_torque_pinion_nm: f64,
    /// Torque on the gear (θ sense) that the corner contacts' levers add to
    /// −r_bg F, N·m.
    pub corner_torque_gear_nm: f64,
}

/// The mesh element: stiffness, damping, friction, backlash.
#[derive(Debug, Clone)]
pub struct MeshCoupling {
    /// Stiffness source.
    pub stiffness: StiffnessSource,
    /// Mesh damping c_m, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Coulomb friction coefficient μ of the flanks, dimensionless (0: none).
    pub friction_coefficient: f64,
    /// Backlash along the LOA, m; `None`: the back flanks are never reached.
    pub backlash_m: Option<f64>,
    /// Mean mesh stiffness over one pinion revolution, N/m.
    pub mean_stiffness_n_per_m: f64,
    /// Base radius of the pinion, m.
    pub pinion_base_radius_m: f64,
    /// Base radius of the gear, m.
    pub gear_base_radius_m: f64,
    /// Sense of rotation of the pinion: +1 driving in +θ, −1 in −θ (friction direction).
    pub rotation_sign: f64,
    /// Contact switches of the TVMS source (None for a constant stiffness).
    pub switches: Option<SwitchTable>,
    /// C¹ resampling of the TVMS used in the time integration.
    pub table: Option<PairTable>,
    /// Tables at centre distances around the nominal, when the mesh follows
    /// the operating centre distance (default `None`: the nominal geometry;
    /// see [`super::operating_mesh`]).
    operating: Option<Box<OperatingMesh>>,
    /// The pairs in contact in each mode of one mesh period.
    mode_pairs: Vec<ModePairs>,
    /// Whether any pair has a kinematic error (profile deviation, eccentricity).
    kinematic_errors: bool,
    /// Tip-corner contact of the pairs just beyond the path of contact
    /// (`None`: only the pairs on the path carry load; see [`super::corner_contact`]).
    corners: Option<Box<CornerGaps>>,
    /// The break edges of the broken teeth (with the corner contact on).
    edges: Vec<BreakEdge>,
}

/// The corner of a broken tooth's break edge. A tooth broken above radius
/// r′ ends its involute there: its conjugate contact ends at the pinion roll
/// E′ where the contact point reaches r′ (a pinion tooth; A′ for a gear
/// tooth, whose involute's end the path meets first), where the TVMS tables
/// give the slice no stiffness. Beyond it the edge, a corner like the tip's
/// on the tooth cut at r′, meets the mating flank off the line of action:
/// its rigid gap ε′(u) against the overrun u beyond E′ (before A′) is the
/// [`CornerGaps`] of the geometry whose tip radius is r′, from the exact
/// flanks, as for the tip corner ([`super::corner_contact`]). Its stiffness
/// is the slice's at the edge (the potential energy method integrates the
/// tooth from its root to the load, so material above the load does not
/// count: the broken slice at r′ is the whole slice at r′), less what the
/// C¹ table still holds where it ramps down to zero across E′, so that the
/// conjugate contact hands its load to the edge without a step. Without it a
/// broken tooth loses its corner contact for any height lost (rig A's
/// lumped18 at 40 N·m: acc_y changed by 51 % of its RMS for 1 µm lost;
/// session 11).
#[derive(Debug, Clone)]
struct BreakEdge {
    /// Which end of the path the edge acts beyond: `Recess` for a pinion
    /// tooth, `Approach` for a gear tooth.
    side: PathEnd,
    /// The broken tooth, on its gear.
    tooth: u32,
    /// How far inside the path the edge ends the involute: E − E′ or A′ − A, m
    /// (the working path's ends shifted by it under the operating geometry).
    inset_m: f64,
    /// Rigid gap of the edge's corner against the overrun beyond E′ (A′).
    gaps: CornerGaps,
    /// Slices broken at this edge.
    slices: Vec<bool>,
    /// +1 where the edge ends the involute beyond the pitch point, −1 before it
    /// (the friction direction of its corner).
    pitch_side: f64,
}

impl BreakEdge {
    /// The break edges of the broken teeth of `ms`: one per tooth and radius.
    fn of(ms: &MeshStiffness) -> Vec<BreakEdge> {
        let g = &ms.geometry;
        let mut edges = Vec::new();
        for side in [PathEnd::Recess, PathEnd::Approach] {
            let (gear, teeth) = match side {
                PathEnd::Recess => (&g.pinion, g.pinion.teeth),
                PathEnd::Approach => (&g.gear, g.gear.teeth),
            };
            for tooth in 0..teeth {
                let model = match side {
                    PathEnd::Recess => ms.pinion_tooth_model(tooth),
                    PathEnd::Approach => ms.gear_tooth_model(tooth),
                };
                let radii: Vec<Option<f64>> = (0..model.slices()).map(|sl| model.broken_above_radius_m(sl)).collect();
                for r in &model.break_radii_m() {
                    if *r >= gear.tip_radius_m {
                        continue;
                    }
                    // The involute's end on the path, as a pinion roll.
                    let roll = (r * r - gear.base_radius_m.powi(2)).max(0.0).sqrt();
                    let (end, inset) = match side {
                        PathEnd::Recess => (roll, g.end_roll_m - roll),
                        PathEnd::Approach => (g.loa_length_m - roll, g.loa_length_m - roll - g.start_roll_m),
                    };
                    // Broken below the whole path (or below the form circle): no
                    // involute of it is in mesh, and no edge is modelled.
                    if *r <= gear.form_radius_m || !(g.start_roll_m..g.end_roll_m).contains(&end) {
                        continue;
                    }
                    let mut cut = g.clone();
                    match side {
                        PathEnd::Recess => {
                            cut.pinion.tip_radius_m = *r;
                            cut.end_roll_m = end;
                        }
                        PathEnd::Approach => {
                            cut.gear.tip_radius_m = *r;
                            cut.start_roll_m = end;
                        }
                    }
                    let beyond_pitch = end > g.pitch_roll_m;
                    edges.push(BreakEdge {
                        side,
                        tooth,
                        inset_m: inset,
                        gaps: CornerGaps::new(&cut),
                        slices: radii.iter().map(|q| q.is_some_and(|q| (q - r).abs() < 1e-12)).collect(),
                        pitch_side: if beyond_pitch { 1.0 } else { -1.0 },
                    });
                }
            }
        }
        edges
    }
}

/// The pairs in contact in one mode of the first mesh period: their mesh
/// indices (mode n of period j has indices + j) and friction directions.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ModePairs {
    count: usize,
    indices: [i64; MAX_PAIRS],
    friction_sign: [f64; MAX_PAIRS],
}

/// Most pairs in contact at once (transverse contact ratio below 3).
const MAX_PAIRS: usize = 4;
/// Pairs a mesh force reads: those on the path, one corner beyond each end and
/// up to two break edges at each end.
const SLOTS: usize = MAX_PAIRS + 6;

/// The pairs in contact in mode k (0 ≤ k < switches per period) of period 0.
fn mode_pairs(ms: &MeshStiffness, sw: &SwitchTable, k: i64, rotation_sign: f64) -> ModePairs {
    let g = &ms.geometry;
    let angle = sw.mode_angle(k);
    let (lo, hi) = g.index_range(angle);
    let mut m = ModePairs {
        count: 0,
        indices: [0; MAX_PAIRS],
        friction_sign: [0.0; MAX_PAIRS],
    };
    for j in lo..=hi {
        if let Some(p) = g.pair_of_index(j, angle) {
            if m.count < MAX_PAIRS {
                m.indices[m.count] = j;
                m.friction_sign[m.count] = rotation_sign * (p.pinion_roll_m - g.pitch_roll_m).signum();
                m.count += 1;
            }
        }
    }
    m
}

/// Rolls sampled per pair when looking for kinematic errors.
const KINEMATIC_ERROR_PROBES: usize = 9;

/// Whether the mesh has any kinematic error: every pair of the hunting period
/// (all tooth combinations), at rolls across the path of contact.
fn has_kinematic_errors(ms: &MeshStiffness) -> bool {
    let g = &ms.geometry;
    let (zp, zg) = (g.pinion.teeth as i64, g.gear.teeth as i64);
    let hunting = zp * zg / gcd(zp, zg);
    (0..hunting).any(|j| {
        (0..KINEMATIC_ERROR_PROBES).any(|i| {
            let s = g.start_roll_m + (g.end_roll_m - g.start_roll_m) * i as f64 / (KINEMATIC_ERROR_PROBES - 1) as f64;
            let angle = j as f64 * g.mesh_period_rad() + (s - g.roll_of_index(0, 0.0)) / g.pinion.base_radius_m;
            let p = ContactPair {
                mesh_index: j,
                pinion_tooth: j.rem_euclid(zp) as u32,
                gear_tooth: j.rem_euclid(zg) as u32,
                pinion_roll_m: s,
                gear_roll_m: g.loa_length_m - s,
            };
            ms.kinematic_error(&p, angle) != 0.0
        })
    })
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

const PAIR_NONE: ContactPair = ContactPair {
    mesh_index: 0,
    pinion_tooth: 0,
    gear_tooth: 0,
    pinion_roll_m: 0.0,
    gear_roll_m: 0.0,
};
/// A contact at the pitch point without kinematic error (the constant source).
const CONTACT_NONE: ContactAt = ContactAt {
    pinion_roll_m: 0.0,
    gear_roll_m: 0.0,
    kinematic_error_m: 0.0,
    friction_sign: 0.0,
    corner: None,
};

/// The flank approach across the face: δ(L) = δ + L δ', δ̇(L) = δ̇ + L δ̇'.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Approach {
    /// Approach at the mid-plane δ, m.
    pub delta_m: f64,
    /// Its slope across the face δ', m/m (0 in 2-D models).
    pub slope: f64,
    /// Rate δ̇, m/s.
    pub rate_m_per_s: f64,
    /// Rate of the slope δ̇', 1/s.
    pub slope_rate_per_s: f64,
    /// The parts of δ a corner contact weighs by its own geometry (None: the
    /// corner's overlap is δ − ε, to first order in its tilt).
    pub parts: Option<ApproachParts>,
}

/// The coordinates behind δ = (y_p − y_g) + (r_bp θ_p + r_bg θ_g) that a
/// corner contact, whose normal n is tilted off the line of action and whose
/// levers are not the base radii, weighs differently: its overlap is, to first
/// order, n_y (y_p − y_g) + n_x (x_p − x_g) + (L_g / r_bg)(r_bp θ_p + r_bg θ_g)
/// − ε(φ) (virtual work of the force F n with levers L_p, L_g, the rigid
/// gap ε tabulated against the pinion's angle φ, which carries θ_p).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ApproachParts {
    /// r_bp θ_p + r_bg θ_g, m.
    pub rolling_m: f64,
    /// x_p − x_g across the line of action, m.
    pub across_m: f64,
}

impl Approach {
    /// A uniform approach across the face (2-D models).
    pub fn planar(delta_m: f64, rate_m_per_s: f64) -> Self {
        Approach {
            delta_m,
            rate_m_per_s,
            ..Approach::default()
        }
    }

    /// The mid-plane overlap of a corner contact with normal `normal` (n_x,
    /// n_y) and gear lever `gear_lever_m` before its rigid gap, m.
    #[inline]
    fn corner_overlap_m(&self, normal: [f64; 2], gear_lever_m: f64, gear_base_radius_m: f64) -> f64 {
        match &self.parts {
            None => self.delta_m,
            Some(p) => {
                normal[1] * (self.delta_m - p.rolling_m)
                    + normal[0] * p.across_m
                    + gear_lever_m / gear_base_radius_m * p.rolling_m
            }
        }
    }
}

/// The pinion angles at which the contact state jumps: a pair enters (point
/// A), passes the pitch point (friction reverses) or leaves (point E). They
/// repeat every mesh period P at up to three offsets o_0 < o_1 < o_2 in
/// [0, P). The switching phase maps φ continuously and increasingly onto the
/// reals with the k-th switch at the integer k, so the mode floor(phase)
/// names the interval between two switches.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchTable {
    period_rad: f64,
    first_rad: f64,
    /// Breakpoints relative to o_0: [0, o_1 − o_0, …, P].
    breaks: [f64; 4],
    count: usize,
}

impl SwitchTable {
    /// The switches of a mesh.
    pub fn new(ms: &MeshStiffness) -> Self {
        let g = &ms.geometry;
        let p = g.mesh_period_rad();
        let rb = g.pinion.base_radius_m;
        // The flank lead ψ_w, from roll_of_index(0, 0) = s_C + r_b ψ_w.
        let lead = (g.roll_of_index(0, 0.0) - g.pitch_roll_m) / rb;
        let mut offs: Vec<f64> = [g.start_roll_m, g.pitch_roll_m, g.end_roll_m]
            .iter()
            .map(|s| ((s - g.pitch_roll_m) / rb - lead).rem_euclid(p))
            .collect();
        offs.sort_by(f64::total_cmp);
        // Switches closer than this are one (an integer contact ratio).
        let same = 1e-12 * p;
        offs.dedup_by(|a, b| (*a - *b).abs() < same);
        if offs.len() > 1 && offs[0] + p - offs[offs.len() - 1] < same {
            offs.pop();
        }
        let mut breaks = [0.0; 4];
        for (i, o) in offs.iter().enumerate() {
            breaks[i] = o - offs[0];
        }
        breaks[offs.len()] = p;
        SwitchTable {
            period_rad: p,
            first_rad: offs[0],
            breaks,
            count: offs.len(),
        }
    }

    /// The switching phase at pinion angle φ.
    #[inline]
    pub fn phase(&self, pinion_angle_rad: f64) -> f64 {
        switching_phase(
            pinion_angle_rad,
            self.period_rad,
            self.first_rad,
            &self.breaks,
            self.count,
        )
    }

    /// Switches per mesh period.
    pub fn per_period(&self) -> usize {
        self.count
    }

    /// Mode `mode` as (mesh period j, mode k within the period).
    #[inline]
    pub fn split(&self, mode: i64) -> (i64, usize) {
        let n = self.count as i64;
        (mode.div_euclid(n), mode.rem_euclid(n) as usize)
    }

    /// A pinion angle inside mode `mode` (the middle of its interval).
    #[inline]
    pub fn mode_angle(&self, mode: i64) -> f64 {
        let n = self.count as i64;
        let (j, k) = (mode.div_euclid(n), mode.rem_euclid(n) as usize);
        self.first_rad + j as f64 * self.period_rad + 0.5 * (self.breaks[k] + self.breaks[k + 1])
    }
}

/// The switching phase at pinion angle φ of switches that repeat every
/// `period_rad` at `first_rad` + `breaks[k]`, k < `count` (`breaks[count]` =
/// the period): continuous, increasing, the k-th switch at the integer k.
#[inline]
pub(super) fn switching_phase(
    pinion_angle_rad: f64,
    period_rad: f64,
    first_rad: f64,
    breaks: &[f64; 4],
    count: usize,
) -> f64 {
    let u = pinion_angle_rad - first_rad;
    let j = (u / period_rad).floor();
    let r = (u - j * period_rad).clamp(0.0, period_rad);
    let mut k = 0;
    while k + 1 < count && r >= breaks[k + 1] {
        k += 1;
    }
    let (b0, b1) = (breaks[k], breaks[k + 1]);
    j * count as f64 + k as f64 + ((r - b0) / (b1 - b0)).min(1.0 - f64::EPSILON)
}

/// Angles per mesh period at which the mean friction loss is sampled.
const FRICTION_SAMPLES_PER_MESH: usize = 32;
/// Passes of the mean-friction balance.
const FRICTION_PASSES: usize = 3;

/// Samples of the TVMS per pinion revolution used for its mean (64 per mesh period).
const MEAN_SAMPLES_PER_MESH: usize = 64;

impl MeshCoupling {
    /// A coupling on the tabulated TVMS. Damping is set from ζ: c_m = 2 ζ √(k̄ m_e)
    /// with the equivalent mass `equivalent_mass_kg` (rig A sheet).
    pub fn new(
        stiffness: StiffnessSource,
        damping_ratio: f64,
        equivalent_mass_kg: f64,
        friction_coefficient: f64,
        backlash_m: Option<f64>,
        pinion_speed_rad_s: f64,
    ) -> Self {
        let mean = match &stiffness {
            StiffnessSource::Tvms(ms) => {
                let z = ms.geometry.pinion.teeth as usize;
                let n = z * MEAN_SAMPLES_PER_MESH;
                let step = 2.0 * std::f64::consts::PI / n as f64;
                (0..n).map(|i| ms.stiffness_at((i as f64 + 0.5) * step)).sum::<f64>() / n as f64
            }
            StiffnessSource::Constant { stiffness_n_per_m, .. } => *stiffness_n_per_m,
        };
        let base_radii_m = stiffness.base_radii_m();
        let (corners, edges) = match &stiffness {
            StiffnessSource::Tvms(ms) => (Some(Box::new(CornerGaps::new(&ms.geometry))), BreakEdge::of(ms)),
            StiffnessSource::Constant { .. } => (None, Vec::new()),
        };
        let rotation_sign = if pinion_speed_rad_s < 0.0 { -1.0 } else { 1.0 };
        let (switches, table, mode_pairs, kinematic_errors) = match &stiffness {
            StiffnessSource::Tvms(ms) => {
                let sw = SwitchTable::new(ms);
                let modes = (0..sw.count as i64)
                    .map(|k| mode_pairs(ms, &sw, k, rotation_sign))
                    .collect();
                (
                    Some(sw),
                    Some(PairTable::new(ms, TOOTH_TABLE_POINTS)),
                    modes,
                    has_kinematic_errors(ms),
                )
            }
            StiffnessSource::Constant { .. } => (None, None, Vec::new(), false),
        };
        MeshCoupling {
            switches,
            table,
            stiffness,
            damping_n_s_per_m: 2.0 * damping_ratio * (mean * equivalent_mass_kg).sqrt(),
            friction_coefficient,
            backlash_m,
            mean_stiffness_n_per_m: mean,
            pinion_base_radius_m: base_radii_m.0,
            gear_base_radius_m: base_radii_m.1,
            rotation_sign,
            corners,
            edges,
            mode_pairs,
            kinematic_errors,
            operating: None,
        }
    }

    /// Switches the tip-corner contact beyond the path of contact on (the
    /// default for a tabulated TVMS) or off (only the pairs on the path of
    /// contact carry load, as in the seed papers' models).
    pub fn set_corner_contact(&mut self, on: bool) {
        (self.corners, self.edges) = match (&self.stiffness, on) {
            (StiffnessSource::Tvms(ms), true) => (Some(Box::new(CornerGaps::new(&ms.geometry))), BreakEdge::of(ms)),
            _ => (None, Vec::new()),
        };
    }

    /// Whether the tip-corner contact beyond the path of contact is on.
    pub fn corner_contact(&self) -> bool {
        self.corners.is_some()
    }

    /// Makes the mesh follow the operating centre distance (`Some`) or the
    /// nominal one (`None`, the default). The tables must be those of this
    /// mesh (`OperatingMesh::new` on the spec its TVMS was built from).
    pub fn set_operating_geometry(&mut self, operating: Option<OperatingMesh>) -> Result<(), super::LumpedError> {
        if let (Some(om), Some(sw)) = (&operating, &self.switches) {
            if om.switches_per_period() != sw.per_period() {
                return Err(super::LumpedError::Invalid(format!(
                    "operating geometry: {} switches per mesh period against the nominal mesh's {}",
                    om.switches_per_period(),
                    sw.per_period()
                )));
            }
        } else if operating.is_some() {
            return Err(super::LumpedError::Invalid(
                "operating geometry needs a tabulated TVMS, not a constant stiffness".into(),
            ));
        }
        self.operating = operating.map(Box::new);
        Ok(())
    }

    /// The operating-geometry tables, if the mesh follows the operating centre distance.
    pub fn operating_geometry(&self) -> Option<&OperatingMesh> {
        self.operating.as_deref()
    }

    /// The eccentricities' lengthening of the mesh force's arms about the
    /// pinion's and the gear's axes at pinion angle φ, m
    /// (`MeshStiffness::eccentricity_lever_arms_m`; 0 for a constant stiffness).
    #[inline]
    pub fn eccentricity_lever_arms_m(&self, pinion_angle_rad: f64) -> (f64, f64) {
        match &self.stiffness {
            StiffnessSource::Tvms(ms) => ms.eccentricity_lever_arms_m(pinion_angle_rad),
            StiffnessSource::Constant { .. } => (0.0, 0.0),
        }
    }

    /// The run-out's change of the centre distance at pinion angle φ, m
    /// (`MeshStiffness::eccentricity_centre_distance_m`; 0 for a constant stiffness).
    #[inline]
    pub fn eccentricity_centre_distance_m(&self, pinion_angle_rad: f64) -> f64 {
        match &self.stiffness {
            StiffnessSource::Tvms(ms) => ms.eccentricity_centre_distance_m(pinion_angle_rad),
            StiffnessSource::Constant { .. } => 0.0,
        }
    }

    /// Number of slices across the face (1 for the constant source).
    pub fn slices(&self) -> usize {
        match &self.stiffness {
            StiffnessSource::Tvms(ms) => ms.slices(),
            StiffnessSource::Constant { .. } => 1,
        }
    }

    /// The load torque T_g (N·m) that balances an input torque T_p on average.
    ///
    /// The free rotation r = (θ_p, θ_g) ∝ (1/R_bp, −1/R_bg) receives the
    /// generalised force (T_p + T_fp)/R_bp − (T_g + T_fg)/R_bg (the normal force
    /// does no work on it). Without friction T_g = T_p R_bg/R_bp = T_p z_g/z_p;
    /// with friction T_g = R_bg (T_p + ⟨T_fp⟩)/R_bp − ⟨T_fg⟩, the friction
    /// torques averaged over a pinion revolution of quasi-static load sharing
    /// (`MeshStiffness::loaded_contact`) — the power the flanks dissipate.
    pub fn balanced_load_torque_nm(&self, pinion_torque_nm: f64) -> f64 {
        let (rbp, rbg) = (self.pinion_base_radius_m, self.gear_base_radius_m);
        let StiffnessSource::Tvms(ms) = &self.stiffness else {
            return pinion_torque_nm * rbg / rbp;
        };
        if self.friction_coefficient == 0.0 {
            return pinion_torque_nm * rbg / rbp;
        }
        let n = ms.geometry.pinion.teeth as usize * FRICTION_SAMPLES_PER_MESH;
        let (mut scratch, mut pairs) = (Vec::new(), Vec::new());
        let mut force = pinion_torque_nm / rbp;
        let (mut t_fp, mut t_fg) = (0.0, 0.0);
        // The friction torques shift the mean normal force, which scales them: two
        // passes settle it to O(μ²) of the first.
        for _ in 0..FRICTION_PASSES {
            (t_fp, t_fg) = (0.0, 0.0);
            for i in 0..n {
                let angle = std::f64::consts::TAU * (i as f64 + 0.5) / n as f64;
                ms.pairs_at(angle, &mut scratch, &mut pairs);
                let Some(delta) = MeshStiffness::loaded_contact(&pairs, force).transmission_error_m else {
                    continue;
                };
                let load = self.load(angle, self.mode_at(angle), &Approach::planar(delta, 0.0));
                t_fp += load.friction_torque_pinion_nm / n as f64;
                t_fg += load.friction_torque_gear_nm / n as f64;
            }
            force = (pinion_torque_nm + t_fp) / rbp;
        }
        rbg * (pinion_torque_nm + t_fp) / rbp - t_fg
    }

    /// Mean square of the slices' axial offsets, ⟨L²⟩ = Σ L_s² / n_s, m² (0
    /// for an unsliced mesh, whose force acts at the mid-plane).
    pub fn slice_second_moment_m2(&self) -> f64 {
        match &self.stiffness {
            StiffnessSource::Tvms(ms) if ms.slices() > 1 => {
                let n = ms.slices();
                (0..n).map(|s| ms.slice_offset_m(s).powi(2)).sum::<f64>() / n as f64
            }
            _ => 0.0,
        }
    }

    /// Total mesh stiffness at a pinion angle, N/m.
    pub fn stiffness_at(&self, pinion_angle_rad: f64) -> f64 {
        match &self.stiffness {
            StiffnessSource::Tvms(ms) => ms.stiffness_at(pinion_angle_rad),
            StiffnessSource::Constant { stiffness_n_per_m, .. } => *stiffness_n_per_m,
        }
    }

    /// The discrete contact state (mode) at pinion angle φ: the index of the
    /// last contact switch passed (see [`SwitchTable`]); 0 for a constant stiffness.
    #[inline]
    pub fn mode_at(&self, pinion_angle_rad: f64) -> i64 {
        self.switches
            .as_ref()
            .map_or(0, |s| s.phase(pinion_angle_rad).floor() as i64)
    }

    /// The static transmission error at pinion angle φ under the pinion torque
    /// `pinion_torque_nm` (N·m), m: the approach δ = r_bp θ_p of the pinion
    /// turned against a gear held fixed (rigid supports, no speed) at which
    /// the mesh balances the torque, r_bp F(δ) − T_c(δ) = T with T_c the
    /// corner contacts' lever torque ([`MeshLoad::corner_torque_pinion_nm`]).
    /// With the tip-corner contact off this is the TVMS module's
    /// `MeshStiffness::loaded_contact` (Σ k_i (δ + e_i) = T / r_bp); with it on,
    /// the pairs just beyond the path share the load as they do in the
    /// lumped models' runs. Bisection on δ (the resultant grows with δ), to
    /// 1e-15 m; None without a positive torque.
    pub fn static_transmission_error_m(&self, pinion_angle_rad: f64, pinion_torque_nm: f64) -> Option<f64> {
        if pinion_torque_nm.is_nan() || pinion_torque_nm <= 0.0 {
            return None;
        }
        let mode = self.mode_at(pinion_angle_rad);
        let residual = |delta_m: f64| {
            let a = Approach {
                parts: Some(ApproachParts {
                    rolling_m: delta_m,
                    across_m: 0.0,
                }),
                ..Approach::planar(delta_m, 0.0)
            };
            let m = self.load(pinion_angle_rad, mode, &a);
            self.pinion_base_radius_m * m.normal_n - m.corner_torque_pinion_nm - pinion_torque_nm
        };
        // A bracket: no force at a gap of 1 mm; grow the upper end until the mesh carries T.
        let (mut lo, mut hi) = (-1e-3, 1e-5);
        while residual(hi) < 0.0 {
            hi *= 2.0;
            if hi > 1.0 {
                return None;
            }
        }
        while hi - lo > 1e-15 {
            let mid = 0.5 * (lo + hi);
            if residual(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// The switching phase at pinion angle φ (None without switches).
    #[inline]
    pub fn switch_phase(&self, pinion_angle_rad: f64) -> Option<f64> {
        self.switches.as_ref().map(|s| s.phase(pinion_angle_rad))
    }

    /// [`Self::switch_phase`] with the centre distance a₀ + `shift_m` (m),
    /// which only the operating geometry reads.
    #[inline]
    pub fn switch_phase_at(&self, pinion_angle_rad: f64, shift_m: f64) -> Option<f64> {
        match &self.operating {
            Some(om) => Some(om.switch_phase(&om.working(shift_m), pinion_angle_rad)),
            None => self.switch_phase(pinion_angle_rad),
        }
    }

    /// [`Self::mode_at`] with the centre distance a₀ + `shift_m` (m).
    #[inline]
    pub fn mode_at_shift(&self, pinion_angle_rad: f64, shift_m: f64) -> i64 {
        self.switch_phase_at(pinion_angle_rad, shift_m)
            .map_or(0, |p| p.floor() as i64)
    }

    /// The mesh resultant at pinion angle φ with the contact state of `mode`
    /// (which pairs are on the path of contact, which side of the pitch point)
    /// held fixed: the integrators keep it over a step and stop steps at its
    /// switches, so no step straddles the jump of a pair entering or leaving.
    #[inline]
    pub fn load(&self, pinion_angle_rad: f64, mode: i64, a: &Approach) -> MeshLoad {
        self.load_at(pinion_angle_rad, mode, a, 0.0)
    }

    /// [`Self::load`] with the centre distance a₀ + `shift_m` (m), which only
    /// the operating geometry reads: the pairs of `mode` at their rolls on the
    /// working line of action, with its tables' stiffness.
    #[inline]
    pub fn load_at(&self, pinion_angle_rad: f64, mode: i64, a: &Approach, shift_m: f64) -> MeshLoad {
        let mut out = MeshLoad::default();
        let (ms, sw, table) = match (&self.stiffness, &self.switches, &self.table) {
            (StiffnessSource::Tvms(ms), Some(sw), Some(table)) => (ms, sw, table),
            _ => {
                let k = self.stiffness_at(pinion_angle_rad);
                self.add_slice(&mut out, &CONTACT_NONE, k, k, 0.0, a.delta_m, a.rate_m_per_s);
                return out;
            }
        };
        let g = &ms.geometry;
        let path = match &self.operating {
            Some(om) => ContactPath::Operating(om, om.working(shift_m)),
            None => ContactPath::Nominal(table),
        };
        let (period, k_mode) = sw.split(mode);
        let pattern = &self.mode_pairs[k_mode];
        let n_slices = ms.slices();
        let (zp, zg) = (g.pinion.teeth as i64, g.gear.teeth as i64);
        let per_tooth = self.kinematic_errors || table.has_tooth_conditions();
        let teeth = |j: i64| {
            // Tooth numbers cost two integer divisions: only when they matter.
            if per_tooth {
                (j.rem_euclid(zp) as u32, j.rem_euclid(zg) as u32)
            } else {
                (0, 0)
            }
        };
        let mut ks = [0.0; SLOTS];
        let mut pairs = [PAIR_NONE; SLOTS];
        let mut kinematic = [0.0; SLOTS];
        let mut friction = [0.0; SLOTS];
        let mut tilt = [None; SLOTS];
        // Break-edge entries: the edge and the pinion roll of its end E′ (A′).
        let mut edge_of: [Option<(usize, f64)>; SLOTS] = [None; SLOTS];
        let mut n = 0;
        let mut total_k = 0.0;
        for i in 0..pattern.count {
            let j = pattern.indices[i] + period;
            let (s, loa) = path.roll(g, j, pinion_angle_rad);
            let (tp, tg) = teeth(j);
            pairs[n] = ContactPair {
                mesh_index: j,
                pinion_tooth: tp,
                gear_tooth: tg,
                pinion_roll_m: s,
                gear_roll_m: loa - s,
            };
            ks[n] = path.pair_stiffness(&pairs[n]);
            if self.kinematic_errors {
                kinematic[n] = ms.kinematic_error(&pairs[n], pinion_angle_rad);
            }
            friction[n] = pattern.friction_sign[i];
            total_k += ks[n];
            n += 1;
        }
        let (start, end, loa) = path.ends(g);
        let ramp = edge_ramp_m(start, end);
        if let (Some(corners), true) = (&self.corners, pattern.count > 0) {
            // The newest pair's successor is before A, the oldest's predecessor after E.
            let beyond = [
                (pattern.indices[pattern.count - 1] + 1, PathEnd::Approach, -1.0),
                (pattern.indices[0] - 1, PathEnd::Recess, 1.0),
            ];
            for (j, side, pitch_side) in beyond {
                let j = j + period;
                let s = path.unclamped_roll(g, j, pinion_angle_rad);
                let overrun = match side {
                    PathEnd::Approach => start - s,
                    PathEnd::Recess => s - end,
                };
                let Some(c) = corners.at(side, overrun) else {
                    continue;
                };
                let (tp, tg) = teeth(j);
                let held = (s.clamp(start, end), loa);
                let (pair, corner_error, touches) = self.corner_error(ms, a, &c, j, (tp, tg), pinion_angle_rad, held);
                // A 2-D pair that does not touch carries nothing; a sliced one may
                // touch at one end of the face.
                if !touches && n_slices == 1 {
                    continue;
                }
                // The corner's stiffness: the pair table at the rolls held on the path.
                pairs[n] = pair;
                ks[n] = path.pair_stiffness(&pairs[n]);
                kinematic[n] = corner_error;
                friction[n] = self.rotation_sign * pitch_side;
                tilt[n] = Some((c.normal, c.pinion_lever_m, c.gear_lever_m));
                if touches {
                    total_k += ks[n];
                }
                n += 1;
            }
        }
        if !self.edges.is_empty() && pattern.count > 0 {
            for (ei, edge) in self.edges.iter().enumerate() {
                let (edge_end, beyond) = match edge.side {
                    PathEnd::Recess => (end - edge.inset_m, pattern.indices[0] - 1),
                    PathEnd::Approach => (start + edge.inset_m, pattern.indices[pattern.count - 1] + 1),
                };
                for &j in pattern.indices[..pattern.count].iter().chain(std::iter::once(&beyond)) {
                    let j = j + period;
                    let (tp, tg) = teeth(j);
                    let tooth = match edge.side {
                        PathEnd::Recess => tp,
                        PathEnd::Approach => tg,
                    };
                    if tooth != edge.tooth || n == SLOTS {
                        continue;
                    }
                    let s = path.unclamped_roll(g, j, pinion_angle_rad);
                    let overrun = match edge.side {
                        PathEnd::Recess => s - edge_end,
                        PathEnd::Approach => edge_end - s,
                    };
                    if overrun < -ramp {
                        continue;
                    }
                    let Some(c) = edge.gaps.at(edge.side, overrun.max(0.0)) else {
                        continue;
                    };
                    let held = (s.clamp(start, end), loa);
                    let (pair, corner_error, touches) =
                        self.corner_error(ms, a, &c, j, (tp, tg), pinion_angle_rad, held);
                    if !touches && n_slices == 1 {
                        continue;
                    }
                    // The table's rolls held on the path, as the tip corner's.
                    pairs[n] = pair;
                    ks[n] = (0..n_slices)
                        .filter(|&sl| edge.slices[sl])
                        .map(|sl| edge_slice_stiffness(&path, &pairs[n], sl, edge_end, ramp, edge.side))
                        .sum();
                    kinematic[n] = corner_error;
                    friction[n] = self.rotation_sign * edge.pitch_side;
                    tilt[n] = Some((c.normal, c.pinion_lever_m, c.gear_lever_m));
                    edge_of[n] = Some((ei, edge_end));
                    if touches {
                        total_k += ks[n];
                    }
                    n += 1;
                }
            }
        }
        if total_k <= 0.0 {
            return out;
        }
        for i in 0..n {
            let p = &pairs[i];
            let c = ContactAt {
                pinion_roll_m: p.pinion_roll_m,
                gear_roll_m: p.gear_roll_m,
                kinematic_error_m: kinematic[i],
                friction_sign: if self.friction_coefficient != 0.0 {
                    friction[i]
                } else {
                    0.0
                },
                corner: tilt[i],
            };
            if n_slices == 1 {
                if ks[i] > 0.0 {
                    self.add_slice(&mut out, &c, ks[i], total_k, 0.0, a.delta_m, a.rate_m_per_s);
                }
                continue;
            }
            for sl in 0..n_slices {
                let k = match edge_of[i] {
                    None => path.slice_stiffness(p, sl),
                    Some((ei, _)) if !self.edges[ei].slices[sl] => 0.0,
                    Some((ei, edge_end)) => edge_slice_stiffness(&path, p, sl, edge_end, ramp, self.edges[ei].side),
                };
                if k > 0.0 {
                    let l = ms.slice_offset_m(sl);
                    let (d, r) = (a.delta_m + l * a.slope, a.rate_m_per_s + l * a.slope_rate_per_s);
                    self.add_slice(&mut out, &c, k, total_k, l, d, r);
                }
            }
        }
        out
    }

    /// A corner contact `c` of mesh index j (teeth `teeth`): the pair at the
    /// pinion roll `held.0` on the path (T1T2 = `held.1`), where the tables
    /// give its stiffness, its kinematic error (the rigid gap −ε, the profile deviations at
    /// its tip and foot, and the difference from δ that its tilted normal
    /// gives the overlap, shared by every slice; under the operating geometry
    /// the centres' displacement is in the working path's ends already, and
    /// the overlap is δ − ε), and whether it touches at the mid-plane.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn corner_error(
        &self,
        ms: &MeshStiffness,
        a: &Approach,
        c: &CornerGap,
        j: i64,
        teeth: (u32, u32),
        pinion_angle_rad: f64,
        held: (f64, f64),
    ) -> (ContactPair, f64, bool) {
        let at_corner = ContactPair {
            mesh_index: j,
            pinion_tooth: teeth.0,
            gear_tooth: teeth.1,
            pinion_roll_m: c.pinion_roll_m,
            gear_roll_m: c.gear_roll_m,
        };
        let e = -c.gap_m
            + if self.kinematic_errors {
                ms.kinematic_error(&at_corner, pinion_angle_rad)
            } else {
                0.0
            };
        let shift = match &self.operating {
            None => a.corner_overlap_m(c.normal, c.gear_lever_m, self.gear_base_radius_m) - a.delta_m,
            Some(_) => 0.0,
        };
        let on_path = ContactPair {
            pinion_roll_m: held.0,
            gear_roll_m: held.1 - held.0,
            ..at_corner
        };
        (on_path, e + shift, a.delta_m + shift + e > 0.0)
    }

    /// Adds one slice's force: stiffness k (N/m) of `total_k` present, at offset l (m).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn add_slice(&self, out: &mut MeshLoad, c: &ContactAt, k: f64, total_k: f64, l: f64, delta: f64, delta_rate: f64) {
        let drive = delta + c.kinematic_error_m;
        let damping = self.damping_n_s_per_m * (k / total_k) * delta_rate;
        // A contact pushes and never pulls: when the flanks part faster than the
        // elastic force can follow, the damping share is cut at zero force.
        let f = if drive > 0.0 {
            (k * drive + damping).max(0.0)
        } else {
            // The back flanks belong to the pairs on the path, not to a corner.
            match self.backlash_m {
                Some(b) if delta < -b && c.corner.is_none() => (k * (delta + b) + damping).min(0.0),
                _ => return,
            }
        };
        out.contact_stiffness_n_per_m += k;
        if let Some((n, lever_p, lever_g)) = c.corner {
            // A corner pushes along its normal n: F n_y along the line of action,
            // F n_x across it, and levers other than the base radii.
            let along = f * n[1];
            out.normal_n += along;
            out.normal_moment_nm += along * l;
            out.corner_across_n -= f * n[0];
            out.corner_across_moment_nm -= f * n[0] * l;
            out.corner_torque_pinion_nm -= f * lever_p - self.pinion_base_radius_m * along;
            out.corner_torque_gear_nm -= f * lever_g - self.gear_base_radius_m * along;
        } else {
            out.normal_n += f;
            out.normal_moment_nm += f * l;
        }
        if c.friction_sign != 0.0 {
            // Friction on the pinion along x; torques −s_p f_x (pinion) and −s_g f_x (gear)
            // follow from the contact point's position relative to each centre.
            let fx = self.friction_coefficient * f.abs() * c.friction_sign;
            out.friction_n += fx;
            out.friction_moment_nm += fx * l;
            out.friction_torque_pinion_nm -= c.pinion_roll_m * fx;
            out.friction_torque_gear_nm -= c.gear_roll_m * fx;
        }
    }
}

/// How far inside the intact involute the tables' ramp to zero across a break
/// edge may begin, m: one interval of the TVMS tooth tables (257 points over
/// the path, linear in compliance: the slice's stiffness falls from the last
/// node below r′) and one of the C¹ pair table (4× finer, Hermite).
#[inline]
pub(crate) fn edge_ramp_m(start_roll_m: f64, end_roll_m: f64) -> f64 {
    let span = end_roll_m - start_roll_m;
    span / (TOOTH_TABLE_POINTS - 1) as f64 + span / (4 * (TOOTH_TABLE_POINTS - 1)) as f64
}

/// Stiffness of slice `slice` of a break edge's corner for the pair `p` at
/// its unclamped roll: the slice's at the edge `edge_end` (one table step
/// `ramp` inside the intact involute) less what the table still gives at the
/// pair's roll (its C¹ ramp to zero across the edge), never below zero.
#[inline]
fn edge_slice_stiffness(
    path: &ContactPath,
    p: &ContactPair,
    slice: usize,
    edge_end: f64,
    ramp: f64,
    side: PathEnd,
) -> f64 {
    let inside = match side {
        PathEnd::Recess => edge_end - ramp,
        PathEnd::Approach => edge_end + ramp,
    };
    let loa = p.pinion_roll_m + p.gear_roll_m;
    let at = |roll: f64| {
        path.slice_stiffness(
            &ContactPair {
                pinion_roll_m: roll,
                gear_roll_m: loa - roll,
                ..*p
            },
            slice,
        )
    };
    (at(inside) - at(p.pinion_roll_m)).max(0.0)
}

/// Where the pairs of a mode touch and how stiff they are: the nominal
/// tables, or the operating geometry at one centre distance.
#[derive(Clone, Copy)]
enum ContactPath<'a> {
    Nominal(&'a PairTable),
    Operating(&'a OperatingMesh, WorkingGeometry),
}

impl ContactPath<'_> {
    /// Pinion roll of mesh index j at pinion angle φ, held on the path of
    /// contact, and the length T1T2 of the line of action, m.
    #[inline]
    fn roll(&self, g: &crate::gear::MeshGeometry, j: i64, pinion_angle_rad: f64) -> (f64, f64) {
        match self {
            ContactPath::Nominal(_) => (
                g.roll_of_index(j, pinion_angle_rad).clamp(g.start_roll_m, g.end_roll_m),
                g.loa_length_m,
            ),
            ContactPath::Operating(om, w) => (
                om.roll_of_index(w, j, pinion_angle_rad)
                    .clamp(w.start_roll_m, w.end_roll_m),
                w.loa_length_m,
            ),
        }
    }

    /// Pinion roll of mesh index j at pinion angle φ, not held on the path, m.
    #[inline]
    fn unclamped_roll(&self, g: &crate::gear::MeshGeometry, j: i64, pinion_angle_rad: f64) -> f64 {
        match self {
            ContactPath::Nominal(_) => g.roll_of_index(j, pinion_angle_rad),
            ContactPath::Operating(om, w) => om.roll_of_index(w, j, pinion_angle_rad),
        }
    }

    /// Pinion rolls of the start A and the end E of the path of contact and
    /// the length T1T2 of the line of action, m.
    #[inline]
    fn ends(&self, g: &crate::gear::MeshGeometry) -> (f64, f64, f64) {
        match self {
            ContactPath::Nominal(_) => (g.start_roll_m, g.end_roll_m, g.loa_length_m),
            ContactPath::Operating(_, w) => (w.start_roll_m, w.end_roll_m, w.loa_length_m),
        }
    }

    #[inline]
    fn pair_stiffness(&self, p: &ContactPair) -> f64 {
        match self {
            ContactPath::Nominal(t) => t.pair_stiffness(p),
            ContactPath::Operating(om, w) => om.pair_stiffness(w, p),
        }
    }

    #[inline]
    fn slice_stiffness(&self, p: &ContactPair, slice: usize) -> f64 {
        match self {
            ContactPath::Nominal(t) => t.slice_stiffness(p, slice),
            ContactPath::Operating(om, w) => om.slice_stiffness(w, p, slice),
        }
    }
}

/// What the force law needs of one pair.
#[derive(Debug, Clone, Copy)]
struct ContactAt {
    pinion_roll_m: f64,
    gear_roll_m: f64,
    kinematic_error_m: f64,
    friction_sign: f64,
    /// A corner contact's normal (n_x, n_y) and levers (L_p, L_g), m; None on the path.
    corner: Option<([f64; 2], f64, f64)>,
}
