//! Procedural 3-D triangle meshes of whole gears (issue 4 §1): involute flanks
//! and trochoid root fillets from [`GearGeometry`](crate::gear::GearGeometry),
//! each tooth's profile deviation applied along the normal of its loaded flank,
//! tip and root circles, bore and face width; root cracks cut as thin slits
//! whose depth follows the scene's profile across the face, pits as cavities,
//! broken teeth truncated. Every mesh is closed, 2-manifold and oriented with
//! outward normals (counter-clockwise seen from outside).
//!
//! # Frame and numbering
//! Positions are in the gear's link frame (URDF), metres. The gear axis is the
//! axis of the joint whose child is the link (z in every shipped scene); the
//! face runs from z = −b/2 (the "left face", ζ = 0, from which the scene's
//! axial positions and face fractions count) to z = +b/2 along that axis: the
//! `Rig` gives gears no axial offset on their link. Tooth k's centre line lies
//! at polar angle 2πk/z counter-clockwise about +axis from the link's +x axis
//! (projected on the gear plane), the numbering of rig_a.md (tooth k crosses
//! the pitch point at shaft angle 2πk/z after a tacho pulse, so the pinion of
//! rig A turns clockwise about +z). The loaded flank, which carries profile
//! deviations, crack mouths and pits, is the flank on the clockwise side of the
//! centre line: the leading flank of a driver turning clockwise, and the
//! flank a driven gear turning counter-clockwise is pushed on. A gear
//! eccentricity shifts the toothing (not the bore) by e at angle φ_e from
//! tooth 0's centre line towards tooth 1.
//!
//! # Construction
//! `plan` gathers each tooth's flank samples and faults and the axial stations
//! where a section changes; `build` joins the sections with quads, closes the
//! changes with planar faces and triangulates the end faces by ear clipping;
//! `analytic` computes the exact volume the tests compare against.

mod analytic;
mod build;
mod flank;
mod plan;
mod slit;
mod triangulate;
mod trimesh;

use thiserror::Error;

use crate::gear::GeometryError;
use crate::scene::Rig;

pub use trimesh::TriMesh;

/// How finely a gear is meshed. Counts are segments (facets), not points.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshOptions {
    /// Segments along the involute of each flank, uniform in roll length (default 24).
    pub flank_segments: usize,
    /// Segments along each root fillet, uniform in arc length (default 16).
    pub fillet_segments: usize,
    /// Segments of each tip arc (default 6); a broken tooth's cut arc gets as many per angle.
    pub tip_segments: usize,
    /// Segments of each half root arc between a fillet and the space centre (default 3).
    pub root_segments: usize,
    /// Least number of bore segments; rounded up to a multiple of the teeth (default 256).
    pub bore_segments: usize,
    /// Equal axial divisions of the face (default 1). The crack depth is linear
    /// between the profile's points, where the mesh puts stations anyway, so more
    /// slices only refine the twisted faces of a polyline crack's slit.
    pub face_slices: usize,
    /// Opening w of a crack's slit, m (default 50e-6).
    pub crack_opening_m: f64,
    /// Shallowest crack cut, m (default 0.1e-3): where the scene's depth profile
    /// gives less, the slit ends with a wall.
    pub min_crack_depth_m: f64,
    /// Shift the toothing by the scene's eccentricity (default true).
    pub eccentricity: bool,
    /// Number the teeth clockwise (default false): tooth k's centre line at polar
    /// angle −2πk/z instead of 2πk/z. Teeth are numbered in the order they pass
    /// the mesh (rig A sheet), so a driving pinion turning clockwise about +axis
    /// has them counter-clockwise and its driven gear, turning counter-clockwise,
    /// clockwise. Only the labels move: tooth k's faults, `triangle_tooth` and
    /// `faulty_teeth` follow the label.
    pub clockwise_numbering: bool,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            flank_segments: 24,
            fillet_segments: 16,
            tip_segments: 6,
            root_segments: 3,
            bore_segments: 256,
            face_slices: 1,
            crack_opening_m: 50e-6,
            min_crack_depth_m: 0.1e-3,
            eccentricity: true,
            clockwise_numbering: false,
        }
    }
}

impl MeshOptions {
    /// Every count at least one (the tip arc and root arc at least two and one),
    /// lengths positive and finite.
    fn check(&self) -> Result<(), String> {
        let counts = [
            ("flank_segments", self.flank_segments, 1),
            ("fillet_segments", self.fillet_segments, 1),
            ("tip_segments", self.tip_segments, 2),
            ("root_segments", self.root_segments, 1),
            ("bore_segments", self.bore_segments, 3),
            ("face_slices", self.face_slices, 1),
        ];
        for (what, n, min) in counts {
            if n < min || n > 100_000 {
                return Err(format!("{what} = {n} must lie in {min}..=100000"));
            }
        }
        for (what, v) in [
            ("crack_opening_m", self.crack_opening_m),
            ("min_crack_depth_m", self.min_crack_depth_m),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{what} = {v} must be positive and finite"));
            }
        }
        Ok(())
    }
}

/// Why a gear cannot be meshed. Every variant names the gear.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshError {
    /// The scene has no gear of that name.
    #[error("no gear `{gear}` in the scene (its gears: {known})")]
    UnknownGear { gear: String, known: String },
    /// The gear's geometry cannot be built.
    #[error("gear `{gear}`: {source}")]
    Geometry {
        gear: String,
        #[source]
        source: GeometryError,
    },
    /// The options are out of range.
    #[error("gear `{gear}`: mesh options: {reason}")]
    Options { gear: String, reason: String },
    /// A fault the mesher cannot cut as the scene gives it.
    #[error("gear `{gear}`, tooth {tooth}: {reason}")]
    Fault { gear: String, tooth: u32, reason: String },
    /// A section that is not a simple polygon, or that cannot be triangulated.
    #[error("gear `{gear}`, tooth {tooth}, section at z = {z_m:.6} m: {what}")]
    Section {
        gear: String,
        tooth: u32,
        z_m: f64,
        what: String,
    },
}

/// The mesh of one gear.
#[derive(Debug, Clone, PartialEq)]
pub struct GearMesh {
    /// Gear name in the scene.
    pub gear: String,
    /// The link the gear is on; positions are in its frame.
    pub link: String,
    /// The closed triangle mesh, m.
    pub mesh: TriMesh,
    /// Tooth index of each triangle; `None` for the hub (bore wall and the end
    /// faces between the root chords and the bore).
    pub triangle_tooth: Vec<Option<u32>>,
    /// Teeth carrying a crack, pit, break or profile deviation, increasing.
    pub faulty_teeth: Vec<u32>,
}

fn plan_for(rig: &Rig, gear_name: &str, opts: &MeshOptions) -> Result<plan::GearPlan, MeshError> {
    let gear = rig
        .gears()
        .iter()
        .find(|g| g.spec.name == gear_name)
        .ok_or_else(|| MeshError::UnknownGear {
            gear: gear_name.to_string(),
            known: rig
                .gears()
                .iter()
                .map(|g| g.spec.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    plan::GearPlan::new(rig, gear, opts)
}

/// The closed mesh of gear `gear_name` of the rig.
pub fn gear_mesh(rig: &Rig, gear_name: &str, opts: &MeshOptions) -> Result<GearMesh, MeshError> {
    let plan = plan_for(rig, gear_name, opts)?;
    let (mesh, slots) = build::assemble(&plan)?;
    let z = plan.geo.teeth;
    // Geometric slot k (at 2πk/z) carries tooth label(k).
    let label = |k: u32| if opts.clockwise_numbering { (z - k) % z } else { k };
    let triangle_tooth = slots.into_iter().map(|t| t.map(label)).collect();
    let mut faulty_teeth: Vec<u32> = (0..z).filter(|&k| plan.teeth[k as usize].faulty).map(label).collect();
    faulty_teeth.sort_unstable();
    Ok(GearMesh {
        gear: plan.name,
        link: plan.link,
        mesh,
        triangle_tooth,
        faulty_teeth,
    })
}

/// The meshes of every gear of the rig, in scene order.
pub fn rig_meshes(rig: &Rig, opts: &MeshOptions) -> Result<Vec<GearMesh>, MeshError> {
    rig.gears().iter().map(|g| gear_mesh(rig, &g.spec.name, opts)).collect()
}

/// The exact volume of the gear as `gear_mesh` shapes it (faults cut with the
/// options' crack opening and minimum depth), from its curves rather than its
/// triangles, m³.
pub fn analytic_volume_m3(rig: &Rig, gear_name: &str, opts: &MeshOptions) -> Result<f64, MeshError> {
    Ok(analytic::volume_m3(&plan_for(rig, gear_name, opts)?))
}

/// Largest chord error of the loaded-flank facets of tooth 0, m: (fillet, involute).
/// The distance of the exact curve's midpoint from each facet; ≈ L²/(8ρ) for a
/// facet of length L on a curve of radius of curvature ρ.
pub fn flank_chord_error_m(rig: &Rig, gear_name: &str, opts: &MeshOptions) -> Result<(f64, f64), MeshError> {
    let plan = plan_for(rig, gear_name, opts)?;
    Ok(analytic::chord_errors_m(&plan, &plan.teeth[0]))
}
