//! An indexed triangle mesh with its closedness and volume checks and the two
//! export formats (Wavefront OBJ, binary STL), both written atomically.

use std::collections::HashMap;
use std::io::{self, Write as _};
use std::path::Path;

use crate::atomic::write_with;

/// An indexed triangle mesh, m. Triangles are counter-clockwise seen from
/// outside (outward normals by the right-hand rule).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions, m.
    pub positions: Vec<[f64; 3]>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

impl TriMesh {
    fn corners(&self, t: &[u32; 3]) -> [[f64; 3]; 3] {
        t.map(|i| self.positions[i as usize])
    }

    /// Signed enclosed volume, m³: Σ v0 · (v1 × v2) / 6 over the triangles
    /// (divergence theorem); positive for a closed mesh with outward normals.
    pub fn signed_volume_m3(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t);
                let k = cross(b, c);
                a[0] * k[0] + a[1] * k[1] + a[2] * k[2]
            })
            .sum::<f64>()
            / 6.0
    }

    /// Whether the mesh is a closed, consistently oriented 2-manifold: every
    /// directed edge appears exactly once and its reverse exactly once, and no
    /// triangle repeats a vertex.
    pub fn is_closed_manifold(&self) -> bool {
        let mut directed: HashMap<(u32, u32), u32> = HashMap::with_capacity(self.triangles.len() * 3);
        for t in &self.triangles {
            if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
                return false;
            }
            if t.iter().any(|&i| i as usize >= self.positions.len()) {
                return false;
            }
            for e in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *directed.entry(e).or_insert(0) += 1;
            }
        }
        directed
            .iter()
            .all(|(&(a, b), &n)| n == 1 && directed.get(&(b, a)) == Some(&1))
    }

    /// Area of triangle `i`, m².
    pub fn triangle_area_m2(&self, i: usize) -> f64 {
        let [a, b, c] = self.corners(&self.triangles[i]);
        norm(cross(sub(b, a), sub(c, a))) / 2.0
    }

    /// Smallest height-to-longest-edge ratio over the triangles (2A / l²): 0 for
    /// a degenerate (collinear or repeated-vertex) triangle, √3/2 for equilateral.
    pub fn min_triangle_quality(&self) -> f64 {
        (0..self.triangles.len())
            .map(|i| {
                let [a, b, c] = self.corners(&self.triangles[i]);
                let l2 = |p: [f64; 3], q: [f64; 3]| norm(sub(p, q)).powi(2);
                let longest = l2(a, b).max(l2(b, c)).max(l2(c, a));
                if longest > 0.0 {
                    2.0 * self.triangle_area_m2(i) / longest
                } else {
                    0.0
                }
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Total surface area, m².
    pub fn surface_area_m2(&self) -> f64 {
        (0..self.triangles.len()).map(|i| self.triangle_area_m2(i)).sum()
    }

    /// Writes a Wavefront OBJ file (positions in metres, 1-based faces), atomically.
    pub fn write_obj(&self, path: &Path) -> io::Result<()> {
        write_with(path, |tmp| {
            let mut w = io::BufWriter::new(std::fs::File::create(tmp)?);
            writeln!(
                w,
                "# geartwin gear mesh, metres, counter-clockwise faces seen from outside"
            )?;
            for p in &self.positions {
                writeln!(w, "v {:.9e} {:.9e} {:.9e}", p[0], p[1], p[2])?;
            }
            for t in &self.triangles {
                writeln!(w, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
            }
            w.flush()
        })
    }

    /// Writes a binary STL file (80-byte header, f32 little endian, metres,
    /// facet normals from the winding), atomically.
    pub fn write_stl(&self, path: &Path) -> io::Result<()> {
        write_with(path, |tmp| {
            let mut w = io::BufWriter::new(std::fs::File::create(tmp)?);
            let mut header = [0u8; 80];
            let text = b"geartwin gear mesh, metres";
            header[..text.len()].copy_from_slice(text);
            w.write_all(&header)?;
            let count = u32::try_from(self.triangles.len())
                .map_err(|_| io::Error::other("more triangles than binary STL can count"))?;
            w.write_all(&count.to_le_bytes())?;
            for t in &self.triangles {
                let [a, b, c] = self.corners(t);
                let n = cross(sub(b, a), sub(c, a));
                let l = norm(n);
                let n = if l > 0.0 {
                    [n[0] / l, n[1] / l, n[2] / l]
                } else {
                    [0.0; 3]
                };
                for v in [n, a, b, c] {
                    for x in v {
                        w.write_all(&(x as f32).to_le_bytes())?;
                    }
                }
                w.write_all(&[0u8; 2])?;
            }
            w.flush()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_tetrahedron() -> TriMesh {
        TriMesh {
            positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        }
    }

    #[test]
    fn tetrahedron_is_closed_with_volume_one_sixth() {
        let m = unit_tetrahedron();
        assert!(m.is_closed_manifold());
        assert!((m.signed_volume_m3() - 1.0 / 6.0).abs() < 1e-15);
    }

    #[test]
    fn flipped_or_open_tetrahedron_is_not_a_closed_manifold() {
        let mut m = unit_tetrahedron();
        m.triangles[0] = [0, 1, 2];
        assert!(!m.is_closed_manifold());
        let mut open = unit_tetrahedron();
        open.triangles.pop();
        assert!(!open.is_closed_manifold());
    }
}
