//! Planar polygon tools for the mesher: signed area, a simplicity test, and
//! ear clipping that keeps the polygon's orientation (so a clockwise polygon
//! gives clockwise triangles, which is how transition faces get their normals).
//!
//! Ear clipping (Meisters 1975; Eberly, "Triangulation by ear clipping", 2002):
//! a simple polygon always has an ear; among the current ears the one with the
//! largest smallest angle is cut first, which keeps slivers out of the long
//! thin polygons a tooth section makes. O(n²) for n vertices.

/// Twice the signed area of triangle (a, b, c), m² (positive counter-clockwise).
pub(crate) fn cross3(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Signed area of a closed polygon (shoelace), m², positive counter-clockwise.
pub(crate) fn signed_area(points: &[[f64; 2]]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0
}

/// Whether closed segments pq and rs intersect (touching counts).
fn segments_intersect(p: [f64; 2], q: [f64; 2], r: [f64; 2], s: [f64; 2]) -> bool {
    let d1 = cross3(r, s, p);
    let d2 = cross3(r, s, q);
    let d3 = cross3(p, q, r);
    let d4 = cross3(p, q, s);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    let on = |a: [f64; 2], b: [f64; 2], c: [f64; 2], d: f64| {
        d == 0.0 && c[0] >= a[0].min(b[0]) && c[0] <= a[0].max(b[0]) && c[1] >= a[1].min(b[1]) && c[1] <= a[1].max(b[1])
    };
    on(r, s, p, d1) || on(r, s, q, d2) || on(p, q, r, d3) || on(p, q, s, d4)
}

/// Whether the closed polygon is simple: no repeated vertex, no two non-adjacent
/// edges touching. Brute force O(n²), with a bounding-box reject.
pub(crate) fn is_simple(points: &[[f64; 2]]) -> bool {
    let n = points.len();
    if n < 3 {
        return false;
    }
    let edge = |i: usize| (points[i], points[(i + 1) % n]);
    let boxes: Vec<[f64; 4]> = (0..n)
        .map(|i| {
            let (a, b) = edge(i);
            [a[0].min(b[0]), a[0].max(b[0]), a[1].min(b[1]), a[1].max(b[1])]
        })
        .collect();
    for i in 0..n {
        if points[i] == points[(i + 1) % n] {
            return false;
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (bi, bj) = (boxes[i], boxes[j]);
            if bi[1] < bj[0] || bj[1] < bi[0] || bi[3] < bj[2] || bj[3] < bi[2] {
                continue;
            }
            let (p, q) = edge(i);
            let (r, s) = edge(j);
            if segments_intersect(p, q, r, s) {
                return false;
            }
        }
    }
    true
}

/// Smallest angle of a triangle, as its sine-like measure 2A / (longest edge)²
/// (monotone in the smallest angle for the comparisons ear clipping makes).
fn quality(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let l2 = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
    let longest = l2(a, b).max(l2(b, c)).max(l2(c, a));
    cross3(a, b, c).abs() / longest
}

/// Triangulates a simple polygon by ear clipping. Triangles index `points` and
/// keep the polygon's orientation. `None` when no ear is found (the polygon is
/// not simple, or is degenerate to rounding).
pub(crate) fn ear_clip(points: &[[f64; 2]]) -> Option<Vec<[usize; 3]>> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    let sign = signed_area(points).signum();
    if sign == 0.0 {
        return None;
    }
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let mut next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
    let mut alive = vec![true; n];
    let convex = |p: usize, i: usize, q: usize| sign * cross3(points[p], points[i], points[q]) > 0.0;
    // An ear: convex, and no other live vertex (reflex ones suffice, but all are
    // checked for robustness with collinear runs) inside or on the triangle.
    let ear_score = |prev: &[usize], next: &[usize], alive: &[bool], i: usize| -> Option<f64> {
        let (p, q) = (prev[i], next[i]);
        if !convex(p, i, q) {
            return None;
        }
        let (a, b, c) = (points[p], points[i], points[q]);
        for (j, &pt) in points.iter().enumerate() {
            if !alive[j] || j == p || j == i || j == q {
                continue;
            }
            if pt == a || pt == b || pt == c {
                continue;
            }
            let (d1, d2, d3) = (
                sign * cross3(a, b, pt),
                sign * cross3(b, c, pt),
                sign * cross3(c, a, pt),
            );
            if d1 >= 0.0 && d2 >= 0.0 && d3 >= 0.0 {
                return None;
            }
        }
        Some(quality(a, b, c))
    };
    let mut score: Vec<Option<f64>> = (0..n).map(|i| ear_score(&prev, &next, &alive, i)).collect();
    let mut out = Vec::with_capacity(n - 2);
    let mut left = n;
    while left > 3 {
        let best = (0..n)
            .filter(|&i| alive[i])
            .filter_map(|i| score[i].map(|s| (i, s)))
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        let i = best.0;
        let (p, q) = (prev[i], next[i]);
        out.push([p, i, q]);
        alive[i] = false;
        next[p] = q;
        prev[q] = p;
        left -= 1;
        score[p] = ear_score(&prev, &next, &alive, p);
        score[q] = ear_score(&prev, &next, &alive, q);
    }
    let i = (0..n).find(|&i| alive[i])?;
    let (p, q) = (prev[i], next[i]);
    if cross3(points[p], points[i], points[q]) * sign <= 0.0 {
        return None;
    }
    out.push([p, i, q]);
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ear_clip_covers_a_concave_polygon_with_its_orientation() {
        // An L shape of area 3, counter-clockwise, then reversed.
        let l = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]];
        for poly in [l.clone(), l.iter().rev().copied().collect::<Vec<_>>()] {
            let tris = ear_clip(&poly).unwrap();
            assert_eq!(tris.len(), poly.len() - 2);
            let sum: f64 = tris
                .iter()
                .map(|t| cross3(poly[t[0]], poly[t[1]], poly[t[2]]) / 2.0)
                .sum();
            // Exact arithmetic on small integers: the triangles tile the polygon.
            assert!((sum - signed_area(&poly)).abs() < 1e-12);
            assert!(tris
                .iter()
                .all(|t| cross3(poly[t[0]], poly[t[1]], poly[t[2]]) * signed_area(&poly) > 0.0));
        }
    }

    #[test]
    fn bow_tie_is_not_simple() {
        assert!(!is_simple(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]));
        assert!(is_simple(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]));
    }
}
