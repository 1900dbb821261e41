//! The rig as coloured triangle meshes in its link frames, for the rerun
//! logger and the renderer: the gears of `gear::mesh` (faulty teeth in another
//! colour), the shafts as cylinders along the joint axes (the scene's stepped
//! `<shaft>`s, or a plain one through each gear's bore where the scene has
//! none), and the housings as boxes around their bearings.

use nalgebra::{UnitQuaternion, Vector3};

use crate::gear::{gear_mesh, GearMesh, MeshError, MeshOptions};
use crate::scene::Rig;

/// sRGB colours of the parts.
pub mod colour {
    /// The driving gear (steel blue).
    pub const PINION: [u8; 3] = [110, 140, 190];
    /// The driven gear (steel grey).
    pub const GEAR: [u8; 3] = [165, 170, 180];
    /// Teeth with a fault (crack, pit, break, deviation): signal orange.
    pub const FAULTY_TOOTH: [u8; 3] = [235, 90, 20];
    /// Shafts.
    pub const SHAFT: [u8; 3] = [80, 80, 85];
    /// Housings.
    pub const HOUSING: [u8; 3] = [190, 160, 110];
}

/// What a solid is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolidKind {
    /// A gear of a mesh.
    Gear,
    /// A shaft.
    Shaft,
    /// A bearing housing.
    Housing,
}

/// One triangle mesh, in its link's frame, with a colour per triangle.
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    /// The link it is fixed to.
    pub link: String,
    /// Name, unique in the rig (`gear_pinion`, `shaft_pinion`, `housing_h1`).
    pub name: String,
    /// Kind of part.
    pub kind: SolidKind,
    /// Vertices in the link frame, m.
    pub positions_m: Vec<[f64; 3]>,
    /// Triangles (counter-clockwise seen from outside).
    pub triangles: Vec<[u32; 3]>,
    /// sRGB colour of each triangle.
    pub triangle_colours: Vec<[u8; 3]>,
}

impl Solid {
    /// One colour per vertex (rerun's meshes colour vertices): a vertex shared
    /// with a faulty tooth's triangle takes the fault colour, so the highlight
    /// bleeds by at most one edge; others take their first triangle's colour.
    pub fn vertex_colours(&self) -> Vec<[u8; 3]> {
        let mut out: Vec<Option<[u8; 3]>> = vec![None; self.positions_m.len()];
        for (t, c) in self.triangles.iter().zip(&self.triangle_colours) {
            for &v in t {
                if let Some(slot) = out.get_mut(v as usize) {
                    if slot.is_none() || *c == colour::FAULTY_TOOTH {
                        *slot = Some(*c);
                    }
                }
            }
        }
        out.into_iter().map(|c| c.unwrap_or(colour::SHAFT)).collect()
    }

    fn push_quad(&mut self, a: u32, b: u32, c: u32, d: u32, colour: [u8; 3]) {
        self.triangles.push([a, b, c]);
        self.triangles.push([a, c, d]);
        self.triangle_colours.extend([colour, colour]);
    }
}

/// A gear's mesh as a solid: `colour`, its faulty teeth in [`colour::FAULTY_TOOTH`].
pub fn gear_solid(gm: &GearMesh, colour: [u8; 3]) -> Solid {
    let triangle_colours = gm
        .triangle_tooth
        .iter()
        .map(|t| match t {
            Some(k) if gm.faulty_teeth.binary_search(k).is_ok() => colour::FAULTY_TOOTH,
            _ => colour,
        })
        .collect();
    Solid {
        link: gm.link.clone(),
        name: format!("gear_{}", gm.gear),
        kind: SolidKind::Gear,
        positions_m: gm.mesh.positions.clone(),
        triangles: gm.mesh.triangles.clone(),
        triangle_colours,
    }
}

/// Facets around a cylinder.
pub const CYLINDER_FACETS: u32 = 32;

/// A closed cylinder of radius `r` from `z0` to `z1` along `axis` through `centre`
/// (link frame).
pub fn cylinder(link: &str, name: &str, centre: Vector3<f64>, axis: Vector3<f64>, r: f64, z0: f64, z1: f64) -> Solid {
    let rot = UnitQuaternion::rotation_between(&Vector3::z(), &axis.normalize())
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    let mut s = Solid {
        link: link.into(),
        name: name.into(),
        kind: SolidKind::Shaft,
        positions_m: Vec::new(),
        triangles: Vec::new(),
        triangle_colours: Vec::new(),
    };
    let n = CYLINDER_FACETS;
    let p = |x: f64, y: f64, z: f64| {
        let v = centre + rot * Vector3::new(x, y, z);
        [v.x, v.y, v.z]
    };
    for k in 0..n {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        let (sn, cs) = a.sin_cos();
        s.positions_m.push(p(r * cs, r * sn, z0));
        s.positions_m.push(p(r * cs, r * sn, z1));
    }
    let (c0, c1) = (2 * n, 2 * n + 1);
    s.positions_m.push(p(0.0, 0.0, z0));
    s.positions_m.push(p(0.0, 0.0, z1));
    for k in 0..n {
        let j = (k + 1) % n;
        s.push_quad(2 * k, 2 * j, 2 * j + 1, 2 * k + 1, colour::SHAFT);
        s.triangles.push([c0, 2 * j, 2 * k]);
        s.triangles.push([c1, 2 * k + 1, 2 * j + 1]);
        s.triangle_colours.extend([colour::SHAFT, colour::SHAFT]);
    }
    s
}

/// An axis-aligned box of half extents `h` about `centre` (link frame).
pub fn cuboid(link: &str, name: &str, centre: Vector3<f64>, h: Vector3<f64>, colour: [u8; 3]) -> Solid {
    let mut s = Solid {
        link: link.into(),
        name: name.into(),
        kind: SolidKind::Housing,
        positions_m: Vec::new(),
        triangles: Vec::new(),
        triangle_colours: Vec::new(),
    };
    for i in 0..8u32 {
        let sx = if i & 1 == 0 { -1.0 } else { 1.0 };
        let sy = if i & 2 == 0 { -1.0 } else { 1.0 };
        let sz = if i & 4 == 0 { -1.0 } else { 1.0 };
        let v = centre + Vector3::new(sx * h.x, sy * h.y, sz * h.z);
        s.positions_m.push([v.x, v.y, v.z]);
    }
    // Faces −x, +x, −y, +y, −z, +z, counter-clockwise from outside.
    for [a, b, c, d] in [
        [0, 4, 6, 2],
        [1, 3, 7, 5],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 2, 3, 1],
        [4, 5, 7, 6],
    ] {
        s.push_quad(a, b, c, d, colour);
    }
    s
}

/// The rig's solids: gears, shafts and housings, each in its link's frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RigGeometry {
    /// All solids, gears first.
    pub solids: Vec<Solid>,
}

/// Length of the plain shaft drawn through a gear without a `<shaft>`, in face widths.
const PLAIN_SHAFT_FACE_WIDTHS: f64 = 4.0;
/// Half extent of a housing box, in radii of the shaft it carries (radially) and
/// in face widths (axially).
const HOUSING_RADII: f64 = 2.5;

impl RigGeometry {
    /// The whole rig: every gear from `gear::mesh` (numbered clockwise where
    /// `clockwise(gear name)` says, see `MeshOptions::clockwise_numbering`),
    /// then the shafts and housings.
    pub fn of_rig(rig: &Rig, clockwise: &dyn Fn(&str) -> bool) -> Result<Self, MeshError> {
        let mut solids = Vec::new();
        for g in rig.gears() {
            let opts = MeshOptions {
                clockwise_numbering: clockwise(&g.spec.name),
                ..MeshOptions::default()
            };
            let driving = rig.meshes().iter().any(|m| m.spec.pinion.name == g.spec.name);
            solids.push(gear_solid(
                &gear_mesh(rig, &g.spec.name, &opts)?,
                if driving { colour::PINION } else { colour::GEAR },
            ));
        }
        solids.extend(Self::supports(rig).solids);
        Ok(RigGeometry { solids })
    }

    /// Shafts and housings of `rig`.
    pub fn supports(rig: &Rig) -> Self {
        let mut solids = Vec::new();
        let axis_of = |link: &str| {
            rig.joints()
                .iter()
                .find(|j| j.child == link)
                .map(|j| j.axis)
                .filter(|a| a.norm() > 0.0)
                .unwrap_or_else(Vector3::z)
        };
        for s in rig.shafts() {
            let mut z = s.start_z_m;
            for (i, seg) in s.segments.iter().enumerate() {
                solids.push(cylinder(
                    &s.link,
                    &format!("shaft_{}_{i}", s.name),
                    Vector3::zeros(),
                    Vector3::z(),
                    0.5 * seg.diameter_m,
                    z,
                    z + seg.length_m,
                ));
                z += seg.length_m;
            }
        }
        for g in rig.gears() {
            if rig.shafts().iter().any(|s| s.link == g.link) {
                continue;
            }
            // Long enough to reach the link's bearings (a quarter face width past them).
            let half = 0.5 * PLAIN_SHAFT_FACE_WIDTHS * g.spec.face_width_m;
            let axis = axis_of(&g.link).normalize();
            let reach = 0.25 * g.spec.face_width_m;
            let (z0, z1) = rig
                .bearings_on(&g.link)
                .map(|b| b.position_m.dot(&axis))
                .fold((-half, half), |(lo, hi), z| (lo.min(z - reach), hi.max(z + reach)));
            solids.push(cylinder(
                &g.link,
                &format!("shaft_{}", g.spec.name),
                Vector3::zeros(),
                axis,
                g.spec.bore_radius_m,
                z0,
                z1,
            ));
        }
        for h in rig.housings() {
            // Sized after the largest bore among the gears whose bearings sit on it.
            let r = rig
                .bearings()
                .iter()
                .filter(|b| matches!(&b.support, crate::scene::Support::Housing(n) if *n == h.name))
                .filter_map(|b| rig.gears().iter().find(|g| g.link == b.link))
                .map(|g| (g.spec.bore_radius_m, g.spec.face_width_m))
                .fold((0.01_f64, 0.01_f64), |a, b| (a.0.max(b.0), a.1.max(b.1)));
            solids.push(cuboid(
                &h.link,
                &format!("housing_{}", h.name),
                Vector3::zeros(),
                Vector3::new(HOUSING_RADII * r.0, HOUSING_RADII * r.0, 0.5 * r.1),
                colour::HOUSING,
            ));
        }
        RigGeometry { solids }
    }

    /// Number of triangles of all solids.
    pub fn triangle_count(&self) -> usize {
        self.solids.iter().map(|s| s.triangles.len()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signed volume of a closed triangle mesh (divergence theorem), m³.
    fn volume(s: &Solid) -> f64 {
        s.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| Vector3::from(s.positions_m[i as usize]));
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    #[test]
    fn cylinder_is_closed_outward_and_of_the_polygon_volume() {
        // Inscribed 32-gon prism: V = (n/2) r² sin(2π/n) h, exact for the tessellation;
        // positive only if every face is counter-clockwise from outside.
        let (r, h) = (0.01, 0.05);
        let s = cylinder(
            "l",
            "c",
            Vector3::new(0.1, 0.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
            r,
            -0.02,
            0.03,
        );
        let n = CYLINDER_FACETS as f64;
        let exact = 0.5 * n * r * r * (std::f64::consts::TAU / n).sin() * h;
        assert!((volume(&s) / exact - 1.0).abs() < 1e-9, "{} vs {exact}", volume(&s));
    }

    #[test]
    fn cuboid_is_closed_outward() {
        let s = cuboid("l", "b", Vector3::zeros(), Vector3::new(1.0, 2.0, 3.0), colour::HOUSING);
        assert!((volume(&s) - 48.0).abs() < 1e-12);
    }
}
