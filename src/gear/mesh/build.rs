//! Assembles a gear's closed triangle mesh from its plan.
//!
//! At every axial station each tooth has a ring of vertices from one
//! space-centre point to the next (shared with the neighbours), and the bore a
//! ring of its own. Between stations the rings of one interval have the same
//! vertex count, and quads join them (side walls). Where a tooth's section
//! changes at a station (a pit, a slit or a break starts or ends) the ring below
//! and the ring above share every vertex except those of the changed part; each
//! such difference is a planar polygon in the station's plane, triangulated with
//! its own orientation, which makes its normal face the void (see
//! `transition_faces`). The two end faces are triangulated tooth by tooth: the
//! tooth closed by the chord between its space-centre points, and the hub piece
//! between that chord and the bore.

use std::collections::HashMap;

use super::plan::GearPlan;
use super::triangulate::{ear_clip, is_simple};
use super::{MeshError, TriMesh};

/// The mesh under construction and the tooth of each triangle.
struct Builder {
    mesh: TriMesh,
    plane: Vec<[f64; 2]>,
    tags: Vec<Option<u32>>,
}

impl Builder {
    fn vertex(&mut self, plan: &GearPlan, q: [f64; 2], z: f64) -> u32 {
        self.mesh.positions.push(plan.to_link(q, z));
        self.plane.push(q);
        (self.mesh.positions.len() - 1) as u32
    }

    fn tri(&mut self, t: [u32; 3], tag: Option<u32>) {
        self.mesh.triangles.push(t);
        self.tags.push(tag);
    }

    /// Side wall between the same ring at two stations (a → b along the ring,
    /// material on the left): outward by the right-hand rule. The shorter
    /// diagonal splits each quad.
    fn wall(&mut self, lo: &[u32], hi: &[u32], closed: bool, tag: Option<u32>) {
        let n = lo.len();
        let edges = if closed { n } else { n - 1 };
        for i in 0..edges {
            let j = (i + 1) % n;
            let (a0, b0, a1, b1) = (lo[i], lo[j], hi[i], hi[j]);
            let d = |u: u32, v: u32| {
                let (p, q) = (self.mesh.positions[u as usize], self.mesh.positions[v as usize]);
                (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)
            };
            if d(a0, b1) <= d(b0, a1) {
                self.tri([a0, b0, b1], tag);
                self.tri([a0, b1, a1], tag);
            } else {
                self.tri([a0, b0, a1], tag);
                self.tri([b0, b1, a1], tag);
            }
        }
    }

    /// Triangulates the planar polygon `ring` keeping its orientation (reversed
    /// when `flip`); `None` when it cannot.
    fn polygon(&mut self, ring: &[u32], flip: bool, tag: Option<u32>) -> Option<()> {
        let pts: Vec<[f64; 2]> = ring.iter().map(|&i| self.plane[i as usize]).collect();
        for t in ear_clip(&pts)? {
            let v = t.map(|i| ring[i]);
            self.tri(if flip { [v[0], v[2], v[1]] } else { v }, tag);
        }
        Some(())
    }
}

/// The polygons where ring `lo` (the section just below a station) and ring
/// `hi` (just above) differ, each as lo's run a → b followed by hi's run back
/// b → a. A part of lo's section that hi lacks is counter-clockwise (the face
/// looks up, +axis); a part that hi has and lo lacks is clockwise (looks down).
fn transition_faces(lo: &[u32], hi: &[u32]) -> Option<Vec<Vec<u32>>> {
    let pos: HashMap<u32, usize> = hi.iter().enumerate().map(|(i, &v)| (v, i)).collect();
    let mut out = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i + 1 < lo.len() && j + 1 < hi.len() {
        if lo[i + 1] == hi[j + 1] {
            i += 1;
            j += 1;
            continue;
        }
        // Both rings end at the same space-centre point, so a common vertex follows.
        let (i2, j2) = (i + 1..lo.len()).find_map(|k| pos.get(&lo[k]).filter(|&&q| q > j).map(|&q| (k, q)))?;
        let mut poly: Vec<u32> = lo[i..=i2].to_vec();
        poly.extend(hi[j + 1..j2].iter().rev());
        out.push(poly);
        i = i2;
        j = j2;
    }
    Some(out)
}

/// The closed mesh of the planned gear and each triangle's tooth.
pub(crate) fn assemble(plan: &GearPlan) -> Result<(TriMesh, Vec<Option<u32>>), MeshError> {
    let z = plan.geo.teeth;
    let nb = plan.bore_per_tooth;
    let stations = &plan.stations;
    let ns = stations.len();
    let mut b = Builder {
        mesh: TriMesh::default(),
        plane: Vec::new(),
        tags: Vec::new(),
    };
    let pitch = 2.0 * std::f64::consts::PI / z as f64;
    let rb = plan.geo.spec.bore_radius_m;
    // Shared vertices of each station: space-centre points, then the bore ring
    // counter-clockwise from tooth 0's clockwise space.
    let mut space: Vec<Vec<u32>> = Vec::with_capacity(ns);
    let mut bore: Vec<Vec<u32>> = Vec::with_capacity(ns);
    for &zeta in stations {
        let zc = plan.z_of(zeta);
        let s: Vec<u32> = (0..z)
            .map(|j| {
                let a = (j as f64 - 0.5) * pitch;
                let r = plan.space_radius_m;
                let q = [r * a.cos() + plan.offset_m[0], r * a.sin() + plan.offset_m[1]];
                b.vertex(plan, q, zc)
            })
            .collect();
        let ring: Vec<u32> = (0..z as usize * nb)
            .map(|i| {
                let a = -0.5 * pitch + i as f64 * pitch / nb as f64;
                b.vertex(plan, [rb * a.cos(), rb * a.sin()], zc)
            })
            .collect();
        space.push(s);
        bore.push(ring);
    }
    // Tooth rings: below[j][k] is the ring of the interval under station j,
    // above[j][k] the ring of the interval over it.
    let mut below: Vec<Vec<Vec<u32>>> = vec![Vec::new(); ns];
    let mut above: Vec<Vec<Vec<u32>>> = vec![Vec::new(); ns];
    let mut keyed: Vec<Vec<HashMap<(u64, u64), u32>>> = vec![vec![HashMap::new(); z as usize]; ns];
    for iv in 0..ns - 1 {
        let (za, zb) = (stations[iv], stations[iv + 1]);
        for k in 0..z {
            let tooth = &plan.teeth[k as usize];
            let act = tooth.active(za, zb);
            for (end, station) in [(0usize, iv), (1, iv + 1)] {
                let section_err = |what: String| MeshError::Section {
                    gear: plan.name.clone(),
                    tooth: k,
                    z_m: plan.z_of(stations[station]),
                    what,
                };
                let outline = tooth.outline(plan, &act, end).map_err(section_err)?;
                let zc = plan.z_of(stations[station]);
                let (s_r, s_l) = (space[station][k as usize], space[station][((k + 1) % z) as usize]);
                let mut ring = Vec::with_capacity(outline.len() + 2);
                ring.push(s_r);
                for p in &outline {
                    let key = (p[0].to_bits(), p[1].to_bits());
                    let idx = match keyed[station][k as usize].get(&key) {
                        Some(&i) => i,
                        None => {
                            let q = plan.to_plane(k, *p);
                            let i = b.vertex(plan, q, zc);
                            keyed[station][k as usize].insert(key, i);
                            i
                        }
                    };
                    ring.push(idx);
                }
                ring.push(s_l);
                if tooth.faulty || k == 0 {
                    let mut sector: Vec<[f64; 2]> = ring.iter().map(|&i| b.plane[i as usize]).collect();
                    sector.extend(sector_bore(&bore[station], k, nb).iter().map(|&i| b.plane[i as usize]));
                    if !is_simple(&sector) {
                        return Err(section_err("the outline crosses itself".into()));
                    }
                }
                if end == 0 {
                    above[station].push(ring);
                } else {
                    below[station].push(ring);
                }
            }
        }
    }
    for iv in 0..ns - 1 {
        for k in 0..z as usize {
            let (lo, hi) = (&above[iv][k], &below[iv + 1][k]);
            if lo.len() != hi.len() {
                return Err(MeshError::Section {
                    gear: plan.name.clone(),
                    tooth: k as u32,
                    z_m: plan.z_of(stations[iv]),
                    what: "the section changes inside an axial interval".into(),
                });
            }
            b.wall(lo, hi, false, Some(k as u32));
        }
        let lo: Vec<u32> = bore[iv].iter().rev().copied().collect();
        let hi: Vec<u32> = bore[iv + 1].iter().rev().copied().collect();
        b.wall(&lo, &hi, true, None);
    }
    let tri_err = |k: usize, station: usize, what: &str| MeshError::Section {
        gear: plan.name.clone(),
        tooth: k as u32,
        z_m: plan.z_of(stations[station]),
        what: format!("cannot triangulate the {what}"),
    };
    for j in 1..ns - 1 {
        for k in 0..z as usize {
            if below[j][k] == above[j][k] {
                continue;
            }
            let faces =
                transition_faces(&below[j][k], &above[j][k]).ok_or_else(|| tri_err(k, j, "change of section"))?;
            for poly in faces {
                b.polygon(&poly, false, Some(k as u32))
                    .ok_or_else(|| tri_err(k, j, "change of section"))?;
            }
        }
    }
    for (station, rings, flip) in [(0, &above[0], true), (ns - 1, &below[ns - 1], false)] {
        for (k, ring) in rings.iter().enumerate() {
            end_face(&mut b, ring, &sector_bore(&bore[station], k as u32, nb), flip, k as u32)
                .ok_or_else(|| tri_err(k, station, "end face"))?;
        }
    }
    Ok((b.mesh, b.tags))
}

/// The bore vertices under tooth k, clockwise: from the counter-clockwise space
/// back to the clockwise one.
fn sector_bore(ring: &[u32], k: u32, nb: usize) -> Vec<u32> {
    let n = ring.len();
    let start = k as usize * nb;
    (0..=nb).rev().map(|i| ring[(start + i) % n]).collect()
}

/// One tooth's share of an end face: the tooth closed by its root chord and the
/// hub piece below, or the whole sector when the chord would cut the section
/// (a crack running into the rim).
fn end_face(b: &mut Builder, ring: &[u32], bore: &[u32], flip: bool, k: u32) -> Option<()> {
    let pts: Vec<[f64; 2]> = ring.iter().map(|&i| b.plane[i as usize]).collect();
    let s_r = ring[0];
    let s_l = ring[ring.len() - 1];
    let mut hub = vec![s_r, s_l];
    hub.extend(bore);
    let hub_pts: Vec<[f64; 2]> = hub.iter().map(|&i| b.plane[i as usize]).collect();
    if is_simple(&pts) && is_simple(&hub_pts) {
        b.polygon(ring, flip, Some(k))?;
        b.polygon(&hub, flip, None)
    } else {
        let mut sector = ring.to_vec();
        sector.extend(bore);
        b.polygon(&sector, flip, Some(k))
    }
}
