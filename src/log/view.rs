//! What the renderer draws, as plain data: the rig's solids posed in the world
//! frame as flat-shaded triangles, and the camera (view and projection with
//! wgpu's clip conventions: right-handed view looking along −z, depth 0..1).

use nalgebra::{Matrix4, Point3, Quaternion, UnitQuaternion, Vector3};

use super::rig_geometry::RigGeometry;
use crate::motion::{BodyPose, MotionFrame};

/// One vertex of a flat-shaded triangle, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    /// Position, m.
    pub position: [f32; 3],
    /// Unit face normal.
    pub normal: [f32; 3],
    /// Linear-light colour (0..1).
    pub colour: [f32; 3],
}

/// sRGB byte → linear light (IEC 61966-2-1), so that the sRGB target shows
/// the part colours as given.
pub fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn rotation(p: &BodyPose) -> UnitQuaternion<f64> {
    let [x, y, z, w] = p.rotation_xyzw;
    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
}

/// Applies `pose` (world ← body) to a body-frame point.
pub fn transform_point(pose: &BodyPose, p: &[f64; 3]) -> Vector3<f64> {
    rotation(pose) * Vector3::from(*p) + Vector3::from(pose.translation_m)
}

/// The solids of `geometry` posed in the world: a link's pose comes from
/// `frame` where `bodies` lists it, else from `rest` (links the model does
/// not move). Every triangle gets its own three vertices and its face normal.
pub fn posed_triangles(
    geometry: &RigGeometry,
    bodies: &[String],
    frame: Option<&MotionFrame>,
    rest: &dyn Fn(&str) -> Option<BodyPose>,
) -> Vec<Vertex> {
    let mut out = Vec::with_capacity(3 * geometry.triangle_count());
    for s in &geometry.solids {
        let pose = frame
            .and_then(|f| {
                bodies
                    .iter()
                    .position(|b| *b == s.link)
                    .and_then(|i| f.poses.get(i))
                    .copied()
            })
            .or_else(|| rest(&s.link));
        let Some(pose) = pose else { continue };
        let world: Vec<Vector3<f64>> = s.positions_m.iter().map(|p| transform_point(&pose, p)).collect();
        for (t, c) in s.triangles.iter().zip(&s.triangle_colours) {
            let (Some(a), Some(b), Some(cc)) = (
                world.get(t[0] as usize),
                world.get(t[1] as usize),
                world.get(t[2] as usize),
            ) else {
                continue;
            };
            let n = (b - a).cross(&(cc - a));
            let n = if n.norm() > 0.0 { n.normalize() } else { Vector3::z() };
            let colour = c.map(srgb_to_linear);
            for v in [a, b, cc] {
                out.push(Vertex {
                    position: [v.x as f32, v.y as f32, v.z as f32],
                    normal: [n.x as f32, n.y as f32, n.z as f32],
                    colour,
                });
            }
        }
    }
    out
}

/// Axis-aligned bounds of the vertices, m (None when empty).
pub fn bounds(vertices: &[Vertex]) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let mut it = vertices
        .iter()
        .map(|v| Vector3::new(v.position[0], v.position[1], v.position[2]).cast::<f64>());
    let first = it.next()?;
    Some(it.fold((first, first), |(lo, hi), p| (lo.inf(&p), hi.sup(&p))))
}

/// How the camera projects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Pinhole with vertical field of view `fov_y_rad`.
    Perspective {
        /// Vertical field of view, rad.
        fov_y_rad: f64,
    },
    /// Parallel projection showing `half_height_m` above and below the image centre.
    Orthographic {
        /// Half the visible height, m.
        half_height_m: f64,
    },
}

/// A camera in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, m.
    pub eye: Vector3<f64>,
    /// Point looked at, m.
    pub target: Vector3<f64>,
    /// Up direction (need not be ⊥ to the view).
    pub up: Vector3<f64>,
    /// Projection.
    pub projection: Projection,
    /// Near and far clip distances, m.
    pub near_far_m: (f64, f64),
}

/// Camera placements relative to the rig.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraPreset {
    /// Perspective from above the faces, to the side and up (default).
    Iso,
    /// Orthographic along the pinion's shaft axis, onto the gear faces.
    Axial,
    /// Orthographic from "above": along the normal of the plane of the shafts.
    Top,
}

/// Margin around the fitted rig, as a fraction of its half size.
const FIT_MARGIN: f64 = 1.08;
/// Vertical field of view of the perspective preset, rad (35°).
const ISO_FOV_RAD: f64 = 35.0 * std::f64::consts::PI / 180.0;

impl Camera {
    /// A preset camera framing `bounds` (world AABB): `axis` is the pinion's
    /// shaft axis, `centre_line` the direction pinion → gear (both unit).
    pub fn preset(
        preset: CameraPreset,
        bounds: (Vector3<f64>, Vector3<f64>),
        axis: Vector3<f64>,
        centre_line: Vector3<f64>,
        aspect: f64,
    ) -> Camera {
        let (lo, hi) = bounds;
        let centre = 0.5 * (lo + hi);
        let radius = (0.5 * (hi - lo).norm()).max(1e-3);
        let up_dir = axis.cross(&centre_line);
        let up_dir = if up_dir.norm() > 1e-9 {
            up_dir.normalize()
        } else {
            any_perpendicular(&axis)
        };
        // Half extents of the box seen along `dir` with `up` up: the half
        // height needed to show it all in an image of this aspect.
        let fit = |dir: Vector3<f64>, up: Vector3<f64>| {
            let right = dir.cross(&up).normalize();
            let up = right.cross(&dir);
            let half = 0.5 * (hi - lo);
            let extent = |u: Vector3<f64>| half.x * u.x.abs() + half.y * u.y.abs() + half.z * u.z.abs();
            FIT_MARGIN * extent(up).max(extent(right) / aspect)
        };
        let far = 4.0 * radius;
        match preset {
            CameraPreset::Iso => {
                let offset = (0.8 * axis + 0.55 * up_dir - 0.15 * centre_line).normalize();
                // The nearest eye on this line that sees every corner of the box:
                // a corner at depth d towards the eye and lateral (x, y) needs
                // dist ≥ d + |y| / tan(fov_y/2) and dist ≥ d + |x| / tan(fov_x/2).
                let right = (-offset).cross(&up_dir).normalize();
                let up = right.cross(&-offset);
                let tan_y = (0.5 * ISO_FOV_RAD).tan();
                let tan_x = tan_y * aspect;
                let dist = corners(lo, hi)
                    .map(|c| {
                        let r = c - centre;
                        let d = r.dot(&offset);
                        (d + r.dot(&up).abs() * FIT_MARGIN / tan_y).max(d + r.dot(&right).abs() * FIT_MARGIN / tan_x)
                    })
                    .fold(radius, f64::max);
                Camera {
                    eye: centre + offset * dist,
                    target: centre,
                    up: up_dir,
                    projection: Projection::Perspective { fov_y_rad: ISO_FOV_RAD },
                    near_far_m: (0.1 * dist.min(radius), dist + 2.0 * radius),
                }
            }
            CameraPreset::Axial => Camera {
                eye: centre + axis * 2.0 * radius,
                target: centre,
                up: up_dir,
                projection: Projection::Orthographic {
                    half_height_m: fit(-axis, up_dir),
                },
                near_far_m: (0.0, far),
            },
            CameraPreset::Top => Camera {
                eye: centre + up_dir * 2.0 * radius,
                target: centre,
                up: -axis,
                projection: Projection::Orthographic {
                    half_height_m: fit(-up_dir, -axis),
                },
                near_far_m: (0.0, far),
            },
        }
    }

    /// Clip ← world for an image of `aspect` = width / height.
    pub fn view_projection(&self, aspect: f64) -> Matrix4<f32> {
        let view = Matrix4::look_at_rh(&Point3::from(self.eye), &Point3::from(self.target), &self.up);
        let (n, f) = self.near_far_m;
        let proj = match self.projection {
            Projection::Perspective { fov_y_rad } => {
                let s = 1.0 / (0.5 * fov_y_rad).tan();
                let n = n.max(1e-6);
                #[rustfmt::skip]
                let m = Matrix4::new(
                    s / aspect, 0.0, 0.0, 0.0,
                    0.0, s, 0.0, 0.0,
                    0.0, 0.0, f / (n - f), n * f / (n - f),
                    0.0, 0.0, -1.0, 0.0,
                );
                m
            }
            Projection::Orthographic { half_height_m: h } => {
                #[rustfmt::skip]
                let m = Matrix4::new(
                    1.0 / (h * aspect), 0.0, 0.0, 0.0,
                    0.0, 1.0 / h, 0.0, 0.0,
                    0.0, 0.0, 1.0 / (n - f), n / (n - f),
                    0.0, 0.0, 0.0, 1.0,
                );
                m
            }
        };
        (proj * view).cast::<f32>()
    }

    /// Unit vector from the eye towards the target.
    pub fn direction(&self) -> Vector3<f64> {
        (self.target - self.eye).normalize()
    }
}

/// The eight corners of the box [lo, hi].
fn corners(lo: Vector3<f64>, hi: Vector3<f64>) -> impl Iterator<Item = Vector3<f64>> {
    (0..8).map(move |i| {
        Vector3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

fn any_perpendicular(v: &Vector3<f64>) -> Vector3<f64> {
    let trial = if v.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    v.cross(&trial).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clip(m: &Matrix4<f32>, p: Vector3<f64>) -> Vector3<f32> {
        let h = m * nalgebra::Vector4::new(p.x as f32, p.y as f32, p.z as f32, 1.0);
        Vector3::new(h.x / h.w, h.y / h.w, h.z / h.w)
    }

    /// Every corner of the box `b` projects inside the image and the depth range.
    fn assert_corners_inside(m: &Matrix4<f32>, b: (Vector3<f64>, Vector3<f64>)) {
        for p in corners(b.0, b.1) {
            let c = clip(m, p);
            assert!(
                c.x.abs() <= 1.0 && c.y.abs() <= 1.0 && (0.0..=1.0).contains(&c.z),
                "{c:?}"
            );
        }
    }

    #[test]
    fn axial_camera_maps_the_target_to_the_centre_and_depth_into_0_1() {
        let b = (Vector3::new(-0.1, -0.1, -0.02), Vector3::new(0.2, 0.1, 0.02));
        let cam = Camera::preset(CameraPreset::Axial, b, Vector3::z(), Vector3::x(), 1.5);
        let m = cam.view_projection(1.5);
        let c = clip(&m, 0.5 * (b.0 + b.1));
        assert!(c.x.abs() < 1e-6 && c.y.abs() < 1e-6 && (0.0..=1.0).contains(&c.z));
        // Every corner of the box lies inside the image (the preset fits it).
        assert_corners_inside(&m, b);
        // Orthographic: a world length along x maps to x_ndc by 1/(h·aspect).
        let Projection::Orthographic { half_height_m: h } = cam.projection else {
            panic!()
        };
        let dx = clip(&m, Vector3::new(0.06, 0.0, 0.0)).x - clip(&m, Vector3::new(0.05, 0.0, 0.0)).x;
        assert!(((dx as f64) - 0.01 / (h * 1.5)).abs() < 1e-6);
    }

    #[test]
    fn iso_camera_sees_the_whole_box_in_front_of_it() {
        let b = (Vector3::new(-0.03, -0.09, -0.04), Vector3::new(0.2, 0.09, 0.04));
        let cam = Camera::preset(CameraPreset::Iso, b, Vector3::z(), Vector3::x(), 4.0 / 3.0);
        assert_corners_inside(&cam.view_projection(4.0 / 3.0), b);
    }
}
