//! Time-varying mesh stiffness, pair-resolved and tabulated (DESIGN.md contract 3).
//!
//! A pair's stiffness (seed 000 §2.1) is the series combination of both teeth's
//! bending, shear, axial and foundation compliances and the Hertz compliance;
//! with the slicing method (seed 003) each slice is such a pair and the slices
//! add in parallel. The pairs in contact add in parallel. Each tooth condition
//! (healthy, or each faulty tooth) is tabulated once over its active profile on
//! a uniform roll-length grid; lookups interpolate linearly.
//!
//! Kinematic error (profile deviations of both flanks, eccentricities) comes
//! with each pair; `loaded_contact` solves the static load sharing under a
//! torque: a pair whose flanks are still apart carries nothing until the
//! approach closes it.

use std::f64::consts::PI;

use serde::Serialize;

use crate::gear::{ContactPair, GearGeometry, GeometryError, MeshGeometry, MeshSpec, ProfileDeviation, ToothFaults};

use super::energy::{LoadPoint, Quadrature, SectionCut, ToothBeam};
use super::foundation::SainsotFactors;
use super::hertz::hertz_compliance;
use super::slicing::{needs_slicing, slice_cuts};

/// How u_f, S_f and θ_f of the Sainsot foundation are taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub enum FoundationConvention {
    /// Sainsot et al. (2004) as published: θ_f the half angle at which the real
    /// fillet meets the root circle, S_f = 2 r_f θ_f, u_f from the root circle to
    /// the point where the load line crosses the tooth centre line.
    #[default]
    Sainsot,
    /// As ROSS 3.0 `GearElementTVMS` computes it: θ_f = (π/2 + 2 tan α (h_a* − ρ*) +
    /// 2 ρ*/cos α) / z, S_f = 2 r_f θ_f, u_f = Y_P − r_f (the contact point's own
    /// height, not the load line's crossing).
    Ross,
}

/// Options of the TVMS computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TvmsOptions {
    /// Slices across the face width (seed 003); `None`: 20 when a crack or
    /// breakage varies across the face, else 1 (the 2-D model).
    pub slices: Option<usize>,
    /// Points of each tooth table over the active profile (default 257).
    pub table_points: usize,
    /// Quadrature of the beam integrals.
    pub quadrature: Quadrature,
    /// Foundation convention (default: Sainsot as published).
    pub foundation: FoundationConvention,
}

impl Default for TvmsOptions {
    fn default() -> Self {
        TvmsOptions {
            slices: None,
            table_points: 257,
            quadrature: Quadrature::default(),
            foundation: FoundationConvention::Sainsot,
        }
    }
}

/// The compliances of one tooth at one contact, m/N (all of its slices in parallel
/// when it comes from `ToothModel::compliance_full`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ToothCompliance {
    /// Bending, m/N.
    pub bending: f64,
    /// Shear, m/N.
    pub shear: f64,
    /// Axial compression, m/N.
    pub axial: f64,
    /// Gear-body foundation, m/N.
    pub foundation: f64,
    /// Fraction of the slice's face width that still touches (pits), 0..1.
    pub contact_width_fraction: f64,
}

impl ToothCompliance {
    /// Sum of the tooth's compliances, m/N.
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.foundation
    }
}

/// One tooth condition of one gear: its slices' beams and its foundation.
#[derive(Debug, Clone)]
pub struct ToothModel {
    beams: Vec<ToothBeam>,
    foundation: SainsotFactors,
    root_thickness_m: f64,
    root_reference_y_m: f64,
    convention: FoundationConvention,
}

impl ToothModel {
    /// Builds the model of one tooth from its slices' cuts.
    pub fn new(geo: &GearGeometry, cuts: Vec<SectionCut>, quad: Quadrature, convention: FoundationConvention) -> Self {
        let n = cuts.len().max(1);
        let width = geo.spec.face_width_m / n as f64;
        let beams = cuts.into_iter().map(|c| ToothBeam::new(geo, width, c, quad)).collect();
        let rf = geo.root_radius_m;
        let theta_f = match convention {
            FoundationConvention::Sainsot => geo.root_half_angle_rad,
            FoundationConvention::Ross => {
                let a = geo.spec.pressure_angle_rad;
                let rho = geo.spec.root_fillet_coeff;
                (PI / 2.0 + 2.0 * a.tan() * (geo.spec.addendum_coeff - rho) + 2.0 * rho / a.cos()) / geo.teeth as f64
            }
        };
        ToothModel {
            beams,
            foundation: SainsotFactors::new(rf / geo.spec.bore_radius_m, theta_f),
            root_thickness_m: 2.0 * rf * theta_f,
            root_reference_y_m: rf,
            convention,
        }
    }

    /// Number of slices.
    pub fn slices(&self) -> usize {
        self.beams.len()
    }

    /// The radius above which slice `slice` is broken away, m (None: whole).
    pub fn broken_above_radius_m(&self, slice: usize) -> Option<f64> {
        self.beams.get(slice).and_then(|b| b.broken_above_radius_m())
    }

    /// The distinct radii (within 1e-12 m) above which some slice is broken
    /// away, in slice order, m: one break edge each.
    pub fn break_radii_m(&self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        for r in (0..self.slices()).filter_map(|sl| self.broken_above_radius_m(sl)) {
            if !out.iter().any(|q| (q - r).abs() < 1e-12) {
                out.push(r);
            }
        }
        out
    }

    /// Compliance of slice `slice` for a contact at roll length `roll_m`.
    pub fn compliance(&self, geo: &GearGeometry, slice: usize, roll_m: f64) -> ToothCompliance {
        let beam = &self.beams[slice];
        let load = LoadPoint::on_involute(geo, roll_m);
        let b = beam.compliance(geo, &load);
        let mut width = beam.width_m();
        for p in &beam.cut().pits {
            if load.y_m >= p.y_lo_m && load.y_m <= p.y_hi_m {
                width -= p.removed_width_m;
            }
        }
        let width = width.max(1e-6 * beam.width_m());
        let u_f = match self.convention {
            FoundationConvention::Sainsot => load.y_m - load.x_m * load.load_angle_rad.tan() - self.root_reference_y_m,
            FoundationConvention::Ross => load.y_m - self.root_reference_y_m,
        };
        let foundation = self.foundation.compliance(
            u_f,
            self.root_thickness_m,
            load.load_angle_rad,
            width,
            geo.spec.material.youngs_modulus_pa,
        );
        ToothCompliance {
            bending: b.bending,
            shear: b.shear,
            axial: b.axial,
            foundation,
            contact_width_fraction: width / beam.width_m(),
        }
    }

    /// Compliance of the whole tooth (slices in parallel) at roll length `roll_m`.
    pub fn compliance_full(&self, geo: &GearGeometry, roll_m: f64) -> ToothCompliance {
        let n = self.beams.len() as f64;
        let mut sum = ToothCompliance::default();
        for s in 0..self.beams.len() {
            let c = self.compliance(geo, s, roll_m);
            // Equal slices in parallel: the mean of the compliances over n.
            sum.bending += c.bending / (n * n);
            sum.shear += c.shear / (n * n);
            sum.axial += c.axial / (n * n);
            sum.foundation += c.foundation / (n * n);
            sum.contact_width_fraction += c.contact_width_fraction / n;
        }
        sum
    }
}

/// A tooth condition tabulated over the active profile.
#[derive(Debug, Clone)]
struct ToothTable {
    roll0_m: f64,
    inv_step: f64,
    points: usize,
    slices: usize,
    /// Tooth compliance (b + s + a + f), m/N, [point * slices + slice].
    compliance: Vec<f64>,
    /// Contact width fraction, [point * slices + slice].
    width: Vec<f64>,
    /// Whether any width fraction differs from 1 (pits); if not, lookups skip it.
    pitted: bool,
}

impl ToothTable {
    fn build(geo: &GearGeometry, model: &ToothModel, roll_lo: f64, roll_hi: f64, points: usize) -> Self {
        let points = points.max(2);
        let slices = model.slices();
        let step = (roll_hi - roll_lo) / (points - 1) as f64;
        let mut compliance = Vec::with_capacity(points * slices);
        let mut width = Vec::with_capacity(points * slices);
        for i in 0..points {
            let s = roll_lo + step * i as f64;
            for k in 0..slices {
                let c = model.compliance(geo, k, s);
                compliance.push(c.total());
                width.push(c.contact_width_fraction);
            }
        }
        let pitted = width.iter().any(|w| (w - 1.0).abs() > 1e-15);
        ToothTable {
            pitted,
            roll0_m: roll_lo,
            inv_step: 1.0 / step,
            points,
            slices,
            compliance,
            width,
        }
    }

    #[inline]
    fn at(&self, roll_m: f64, slice: usize) -> (f64, f64) {
        let u = ((roll_m - self.roll0_m) * self.inv_step).clamp(0.0, (self.points - 1) as f64);
        let i = (u as usize).min(self.points - 2);
        let t = u - i as f64;
        let a = i * self.slices + slice;
        let b = a + self.slices;
        let (ca, cb) = (self.compliance[a], self.compliance[b]);
        // A severed or broken slice (infinite compliance) stays so over its cell.
        let c = if ca.is_finite() && cb.is_finite() {
            ca + t * (cb - ca)
        } else if t < 0.5 {
            ca
        } else {
            cb
        };
        let w = if self.pitted {
            self.width[a] + t * (self.width[b] - self.width[a])
        } else {
            1.0
        };
        (c, w)
    }
}

/// One pair in contact with its stiffness and kinematic error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairState {
    /// Which teeth, and where on their profiles.
    pub pair: ContactPair,
    /// Pair stiffness (all slices), N/m.
    pub stiffness_n_per_m: f64,
    /// Radius of the contact on the pinion, m.
    pub pinion_radius_m: f64,
    /// Radius of the contact on the gear, m.
    pub gear_radius_m: f64,
    /// Kinematic error of the pair along the LOA, m: material added by profile
    /// deviations of both flanks plus the eccentricities' LOA components
    /// (positive closes the pair earlier).
    pub kinematic_error_m: f64,
}

/// Static load sharing at one pinion angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadedContact {
    /// Static transmission error: the approach of the flanks along the LOA under
    /// the load, m (the loaded TE as LOA displacement; F/K for perfect teeth).
    /// `None` when no pair in contact can carry load.
    pub transmission_error_m: Option<f64>,
    /// Load carried by each pair, N (same order as the pairs).
    pub pair_loads_n: Vec<f64>,
}

/// Per-gear tooth data of a mesh.
#[derive(Debug, Clone)]
struct GearSide {
    model_of_tooth: Vec<usize>,
    tables: Vec<ToothTable>,
    models: Vec<ToothModel>,
    deviations: Vec<Vec<ProfileDeviation>>,
    active: (f64, f64),
    eccentricity: Option<(f64, f64)>,
}

impl GearSide {
    fn build(
        geo: &GearGeometry,
        faults: &ToothFaults,
        active: (f64, f64),
        slices: usize,
        opts: &TvmsOptions,
    ) -> Result<Self, GeometryError> {
        let z = geo.teeth;
        let mut models = vec![ToothModel::new(
            geo,
            vec![SectionCut::default(); slices],
            opts.quadrature,
            opts.foundation,
        )];
        let mut model_of_tooth = vec![0usize; z as usize];
        for tooth in 0..z {
            if faults.tooth_has_stiffness_fault(tooth) {
                let cuts = slice_cuts(geo, faults, tooth, slices)?;
                model_of_tooth[tooth as usize] = models.len();
                models.push(ToothModel::new(geo, cuts, opts.quadrature, opts.foundation));
            }
        }
        let tables = models
            .iter()
            .map(|m| ToothTable::build(geo, m, active.0, active.1, opts.table_points))
            .collect();
        let deviations = (0..z)
            .map(|t| {
                faults
                    .deviations
                    .iter()
                    .filter(|(sel, _)| sel.contains(t))
                    .map(|(_, d)| d.clone())
                    .collect()
            })
            .collect();
        Ok(GearSide {
            model_of_tooth,
            tables,
            models,
            deviations,
            active,
            eccentricity: faults.eccentricity.map(|e| (e.eccentricity_m, e.phase_rad)),
        })
    }

    fn profile_error(&self, tooth: u32, roll_m: f64) -> f64 {
        self.deviations[tooth as usize]
            .iter()
            .map(|d| d.at(roll_m, self.active.0, self.active.1))
            .sum()
    }
}

/// The mesh stiffness of one gear pair: geometry, tooth tables, kinematic errors.
#[derive(Debug, Clone)]
pub struct MeshStiffness {
    /// The pair's geometry.
    pub geometry: MeshGeometry,
    slices: usize,
    pinion: GearSide,
    gear: GearSide,
    hertz_slice_compliance: f64,
    fast: FastKinematics,
    /// β₀ of [`MeshGeometry::gear_tooth0_lag_rad`], rad.
    gear_tooth0_lag_rad: f64,
}

/// Constants of `stiffness_at`, hoisted out of the lookup.
#[derive(Debug, Clone, Copy)]
struct FastKinematics {
    base_radius_m: f64,
    period_rad: f64,
    inv_period: f64,
    lead_rad: f64,
    start_angle_rad: f64,
    end_angle_rad: f64,
}

impl FastKinematics {
    fn new(g: &MeshGeometry) -> Self {
        let rb = g.pinion.base_radius_m;
        FastKinematics {
            base_radius_m: rb,
            period_rad: g.mesh_period_rad(),
            inv_period: 1.0 / g.mesh_period_rad(),
            lead_rad: (g.roll_of_index(0, 0.0) - g.pitch_roll_m) / rb,
            start_angle_rad: (g.start_roll_m - g.pitch_roll_m) / rb,
            end_angle_rad: (g.end_roll_m - g.pitch_roll_m) / rb,
        }
    }
}

impl MeshStiffness {
    /// Builds the tables of a mesh (both gears, every tooth condition).
    pub fn new(mesh: &MeshSpec, opts: &TvmsOptions) -> Result<Self, GeometryError> {
        let geometry = MeshGeometry::new(&mesh.pinion, &mesh.gear, mesh.centre_distance_m)?;
        let slices = opts
            .slices
            .unwrap_or(
                if needs_slicing(&mesh.pinion_faults) || needs_slicing(&mesh.gear_faults) {
                    20
                } else {
                    1
                },
            )
            .max(1);
        let pin_active = (geometry.start_roll_m, geometry.end_roll_m);
        let gear_active = (
            geometry.loa_length_m - geometry.end_roll_m,
            geometry.loa_length_m - geometry.start_roll_m,
        );
        let pinion = GearSide::build(&geometry.pinion, &mesh.pinion_faults, pin_active, slices, opts)?;
        let gear = GearSide::build(&geometry.gear, &mesh.gear_faults, gear_active, slices, opts)?;
        let contact_width = mesh.pinion.face_width_m.min(mesh.gear.face_width_m);
        let hertz_slice_compliance = hertz_compliance(
            &mesh.pinion.material,
            &mesh.gear.material,
            contact_width / slices as f64,
        );
        Ok(MeshStiffness {
            fast: FastKinematics::new(&geometry),
            gear_tooth0_lag_rad: geometry.gear_tooth0_lag_rad(),
            geometry,
            slices,
            pinion,
            gear,
            hertz_slice_compliance,
        })
    }

    /// Number of slices across the face.
    pub fn slices(&self) -> usize {
        self.slices
    }

    /// Hertz stiffness of the full contact line, N/m.
    pub fn hertz_stiffness_n_per_m(&self) -> f64 {
        self.slices as f64 / self.hertz_slice_compliance
    }

    /// Stiffness of slice `slice` of a pair, N/m.
    #[inline]
    pub fn slice_stiffness(&self, pair: &ContactPair, slice: usize) -> f64 {
        let tp = &self.pinion.tables[self.pinion.model_of_tooth[pair.pinion_tooth as usize]];
        let tg = &self.gear.tables[self.gear.model_of_tooth[pair.gear_tooth as usize]];
        let (cp, wp) = tp.at(pair.pinion_roll_m, slice);
        let (cg, wg) = tg.at(pair.gear_roll_m, slice);
        let width = (wp + wg - 1.0).max(1e-6);
        let c = cp + cg + self.hertz_slice_compliance / width;
        if c.is_finite() {
            1.0 / c
        } else {
            0.0
        }
    }

    /// Stiffness of a pair (all slices in parallel), N/m.
    #[inline]
    pub fn pair_stiffness(&self, pair: &ContactPair) -> f64 {
        if self.slices == 1 {
            return self.slice_stiffness(pair, 0);
        }
        (0..self.slices).map(|s| self.slice_stiffness(pair, s)).sum()
    }

    /// Kinematic error of a pair at pinion angle θ, m (see `PairState`).
    pub fn kinematic_error(&self, pair: &ContactPair, pinion_angle_rad: f64) -> f64 {
        let e = self.pinion.profile_error(pair.pinion_tooth, pair.pinion_roll_m)
            + self.gear.profile_error(pair.gear_tooth, pair.gear_roll_m);
        e + self.eccentricity_error_m(pinion_angle_rad)
    }

    /// The kinematic error of the toothings' eccentricities at pinion angle θ, m:
    /// the line-of-action component of each toothing's offset, positive where it
    /// moves the flanks into each other.
    ///
    /// The offset e lies at φ from tooth 0's centre line towards tooth 1, i.e.
    /// behind it in the sense of rotation (scene doc). At shaft angle ψ after
    /// tooth 0 crossed the pitch point it points ψ − φ ahead of the direction to
    /// the pitch point; the line of action leans α_w from the normal of the line
    /// of centres towards the mating gear, so the driver's flank advances by
    /// e sin(ψ − φ + α_w) and the driven gear's, pushed back along the line,
    /// closes the mesh by −e sin(ψ_g − φ − α_w), ψ_g = θ/i − β₀ its own angle
    /// since its tooth 0 crossed ([`MeshGeometry::gear_tooth0_lag_rad`]).
    pub fn eccentricity_error_m(&self, pinion_angle_rad: f64) -> f64 {
        let aw = self.geometry.working_pressure_angle_rad;
        let mut e = 0.0;
        if let Some((ecc, phase)) = self.pinion.eccentricity {
            e += ecc * (pinion_angle_rad - phase + aw).sin();
        }
        if let Some((ecc, phase)) = self.gear.eccentricity {
            let gear_angle = pinion_angle_rad / self.geometry.ratio() - self.gear_tooth0_lag_rad;
            e -= ecc * (gear_angle - phase - aw).sin();
        }
        e
    }

    /// The change of the distance between the toothings' centres that the
    /// eccentricities cause at pinion angle θ, m: the radial counterpart of
    /// [`Self::eccentricity_error_m`]. Each offset points ψ − φ ahead of the
    /// direction to the pitch point, i.e. towards the mating gear along the line
    /// of centres by e cos(ψ − φ), which brings the centres closer:
    /// Δa = −e_p cos(ψ_p − φ_p) − e_g cos(ψ_g − φ_g), with ψ_g = θ/i − β₀ as there.
    /// (Its sin α_w share along the line of action is already in the kinematic
    /// error; what it adds is the working geometry at the changed centre
    /// distance, `lumped::operating_mesh`.)
    pub fn eccentricity_centre_distance_m(&self, pinion_angle_rad: f64) -> f64 {
        let mut d = 0.0;
        if let Some((ecc, phase)) = self.pinion.eccentricity {
            d -= ecc * (pinion_angle_rad - phase).cos();
        }
        if let Some((ecc, phase)) = self.gear.eccentricity {
            let gear_angle = pinion_angle_rad / self.geometry.ratio() - self.gear_tooth0_lag_rad;
            d -= ecc * (gear_angle - phase).cos();
        }
        d
    }

    /// How much the eccentricities lengthen the mesh force's lever arms about
    /// the pinion's and the gear's rotation axes at pinion angle θ, m. The line
    /// of action is tangent to base circles about the toothings' centres, not
    /// the axes: an offset o adds o × n̂ to the arm (n̂ the line of action), which
    /// is also the derivative of the kinematic error by the gear's own rotation
    /// (virtual work of V = ½ k (δ + e)²): e_p cos(ψ_p − φ_p + α_w) for the
    /// pinion, e_g cos(ψ_g − φ_g − α_w) for the gear (angles as in
    /// [`Self::eccentricity_error_m`]).
    pub fn eccentricity_lever_arms_m(&self, pinion_angle_rad: f64) -> (f64, f64) {
        let aw = self.geometry.working_pressure_angle_rad;
        let pinion = self
            .pinion
            .eccentricity
            .map_or(0.0, |(ecc, phase)| ecc * (pinion_angle_rad - phase + aw).cos());
        let gear = self.gear.eccentricity.map_or(0.0, |(ecc, phase)| {
            let gear_angle = pinion_angle_rad / self.geometry.ratio() - self.gear_tooth0_lag_rad;
            ecc * (gear_angle - phase - aw).cos()
        });
        (pinion, gear)
    }

    /// Profile deviations (material added along the flank normal, m) of the pair's
    /// pinion and gear flanks at its roll lengths: the two parts of the kinematic
    /// error that are flank geometry (the contact model applies them to the flanks).
    pub fn profile_errors_m(&self, pair: &ContactPair) -> (f64, f64) {
        (
            self.pinion.profile_error(pair.pinion_tooth, pair.pinion_roll_m),
            self.gear.profile_error(pair.gear_tooth, pair.gear_roll_m),
        )
    }

    /// Whether any tooth of the pinion (first) or the gear (second) has a profile deviation.
    pub fn has_profile_deviations(&self) -> (bool, bool) {
        let any = |side: &GearSide| side.deviations.iter().any(|d| !d.is_empty());
        (any(&self.pinion), any(&self.gear))
    }

    /// Eccentricities (offset m, phase rad from tooth 0's centre line towards
    /// tooth 1) of the pinion's and the gear's toothing, as the scene gives them.
    pub fn eccentricities(&self) -> [Option<(f64, f64)>; 2] {
        [self.pinion.eccentricity, self.gear.eccentricity]
    }

    /// Pairs in contact at pinion angle θ with their stiffness and kinematic error.
    pub fn pairs_at(&self, pinion_angle_rad: f64, scratch: &mut Vec<ContactPair>, out: &mut Vec<PairState>) {
        self.geometry.pairs_at(pinion_angle_rad, scratch);
        out.clear();
        let (rbp, rbg) = (self.geometry.pinion.base_radius_m, self.geometry.gear.base_radius_m);
        for p in scratch.iter() {
            out.push(PairState {
                pair: *p,
                stiffness_n_per_m: self.pair_stiffness(p),
                pinion_radius_m: rbp.hypot(p.pinion_roll_m),
                gear_radius_m: rbg.hypot(p.gear_roll_m),
                kinematic_error_m: self.kinematic_error(p, pinion_angle_rad),
            });
        }
    }

    /// Total mesh stiffness at pinion angle θ (no allocation), N/m.
    ///
    /// The hot path of the lumped models: the tooth numbers of consecutive mesh
    /// indices are stepped rather than taken modulo z for each pair (an integer
    /// division costs more than the rest of the lookup).
    pub fn stiffness_at(&self, pinion_angle_rad: f64) -> f64 {
        let q = &self.fast;
        let g = &self.geometry;
        // Mesh index j is on the path while its angle φ_j = θ + ψ_w − j·2π/z_p
        // lies in [φ_A, φ_E] (`MeshGeometry::index_range`, constants hoisted).
        let phase = pinion_angle_rad + q.lead_rad;
        let lo = ((phase - q.end_angle_rad) * q.inv_period).ceil() as i64;
        let hi = ((phase - q.start_angle_rad) * q.inv_period).floor() as i64;
        let (zp, zg) = (g.pinion.teeth, g.gear.teeth);
        // 32-bit remainders are several times cheaper; mesh indices fit in i32 for
        // 2³¹ mesh periods (weeks of rig time), beyond that take the 64-bit path.
        let (mut tp, mut tg) = match i32::try_from(lo) {
            Ok(l) => (l.rem_euclid(zp as i32) as u32, l.rem_euclid(zg as i32) as u32),
            Err(_) => (lo.rem_euclid(zp as i64) as u32, lo.rem_euclid(zg as i64) as u32),
        };
        let mut k = 0.0;
        for j in lo..=hi {
            let s = g.pitch_roll_m + q.base_radius_m * (phase - j as f64 * q.period_rad);
            let s = s.clamp(g.start_roll_m, g.end_roll_m);
            let pair = ContactPair {
                mesh_index: j,
                pinion_tooth: tp,
                gear_tooth: tg,
                pinion_roll_m: s,
                gear_roll_m: g.loa_length_m - s,
            };
            k += self.pair_stiffness(&pair);
            tp = if tp + 1 == zp { 0 } else { tp + 1 };
            tg = if tg + 1 == zg { 0 } else { tg + 1 };
        }
        k
    }

    /// Static load sharing under a mesh force `force_n` along the LOA: the
    /// approach δ with Σ k_i max(0, δ + e_i) = F (pairs closed by their kinematic
    /// error e_i take load first).
    pub fn loaded_contact(pairs: &[PairState], force_n: f64) -> LoadedContact {
        let mut order: Vec<usize> = (0..pairs.len()).filter(|&i| pairs[i].stiffness_n_per_m > 0.0).collect();
        order.sort_by(|&a, &b| pairs[b].kinematic_error_m.total_cmp(&pairs[a].kinematic_error_m));
        let mut loads = vec![0.0; pairs.len()];
        if order.is_empty() {
            return LoadedContact {
                transmission_error_m: None,
                pair_loads_n: loads,
            };
        }
        let (mut sum_k, mut sum_ke) = (0.0, 0.0);
        let mut delta = f64::NAN;
        for (m, &i) in order.iter().enumerate() {
            sum_k += pairs[i].stiffness_n_per_m;
            sum_ke += pairs[i].stiffness_n_per_m * pairs[i].kinematic_error_m;
            delta = (force_n - sum_ke) / sum_k;
            let next_closed = order
                .get(m + 1)
                .is_some_and(|&n| delta + pairs[n].kinematic_error_m > 0.0);
            if !next_closed {
                break;
            }
        }
        for &i in &order {
            loads[i] = pairs[i].stiffness_n_per_m * (delta + pairs[i].kinematic_error_m).max(0.0);
        }
        LoadedContact {
            transmission_error_m: Some(delta),
            pair_loads_n: loads,
        }
    }

    /// The tooth model of pinion tooth `tooth` (for inspection and tests).
    pub fn pinion_tooth_model(&self, tooth: u32) -> &ToothModel {
        &self.pinion.models[self.pinion.model_of_tooth[tooth as usize]]
    }

    /// The tooth model of gear tooth `tooth`.
    pub fn gear_tooth_model(&self, tooth: u32) -> &ToothModel {
        &self.gear.models[self.gear.model_of_tooth[tooth as usize]]
    }

    /// Axial position of slice `slice`'s centre from the pinion's mid-plane, m
    /// (the lever arm L_i of seed 003's rocking and yawing moments).
    pub fn slice_offset_m(&self, slice: usize) -> f64 {
        let b = self.geometry.pinion.spec.face_width_m;
        (slice as f64 + 0.5) / self.slices as f64 * b - 0.5 * b
    }
}
