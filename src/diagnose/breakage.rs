//! Fitting a `tooth_breakage`: which tooth, and how much of its tip is gone.
//!
//! A chipped tooth carries no load above its cut, so its pair leaves the mesh
//! early (pinion: before the end of contact) or enters late (gear: after the
//! start): once a revolution the mesh stiffness loses one pair's k over the
//! window of the path that the missing tip covered. Its response is therefore
//! not a size times a shape, which is what the crack and pit fits
//! ([`super::fit`]'s `localised`) assume: the two stiffness steps (where the
//! pair now leaves and where it used to) each ring the mesh modes, and at
//! order k the window's response turns by k Δθ as the window Δθ grows. Rig A's
//! pair k steps by ~1.6·10⁸ N/m at the tip, so at 1800 rpm a 0.05 mm chip
//! (Δθ = 0.3°, 29 µs, a quarter period of the 8.5 kHz ringing) already gives
//! the full response of a step (acc_y difference 4850 against 5130 for 0.6 mm
//! in the first revolution, correlation 0.34 between the two), and J over the
//! height has a well every few hundredths of a millimetre: the secant from a
//! 1 mm reference fell to the 0.05 mm bound at J worse than the base's.
//!
//! Here the window is the parameter. To first order in the force the missing
//! pair would have carried (the pair's k δ over a window short beside the
//! mesh's time constants), the response is the sum of the responses to each
//! element of the window: a kernel K_k (order k's response per radian of window
//! at the window's fixed end, from one run with a window of 1.5 table cells)
//! times ∫₀^Δθ e^{±ikφ} dφ, delayed by 2πn/z for tooth n, plus a part every
//! window shares: with the extended contact of loaded teeth
//! (`lumped::corner_contact`) the corner contact beyond the end of the path is
//! the break edge's, not the tip's (`lumped::mesh_force`'s `BreakEdge`: until
//! session 11 a broken tip took the tooth's corner contact away whatever the
//! break's height, and this part was most of a small chip's response). Kernel and
//! shared part come from two runs (the small window and the reference one);
//! the sign (the window grows earlier or later from its fixed end) from a
//! third, between them, whichever of the two it predicts better. Every window
//! the tooth tables can hold (the cut lies between two of their nodes: a broken
//! slice's infinite compliance holds over half a cell, `stiffness::tvms`) and
//! every tooth are scored on the lines; the best three windows are run, then the
//! neighbours of the best run.

use rustfft::num_complex::Complex64;

use super::effects::{Effect, Shaft};
use super::fit::{Evaluated, Evaluator, Residual};
use super::model::ModelSpec;
use super::DiagnoseError;
use crate::gear::MeshGeometry;
use crate::stiffness::TvmsOptions;

/// Windows run after the scan: the best few of the surrogate, not adjacent.
const RUN_WINDOWS: usize = 3;

/// The cuts the tooth tables of one gear can hold: the table's nodes over the
/// tooth's active profile, in its own roll length s = √(r² − r_b²).
#[derive(Debug, Clone, Copy)]
pub struct CutGrid {
    /// Own roll length of the first and last node (the active profile), m.
    roll_m: (f64, f64),
    /// Node spacing, m.
    step_m: f64,
    /// Nodes of the table.
    nodes: usize,
    /// Base and tip radius, m.
    base_radius_m: f64,
    tip_radius_m: f64,
}

impl CutGrid {
    /// The grid of `shaft`'s gear in `spec`'s mesh (tables at the default
    /// `TvmsOptions::table_points`, as [`ModelSpec::simulate`] builds them).
    pub fn new(spec: &ModelSpec, shaft: Shaft) -> Result<Self, DiagnoseError> {
        let mesh = spec.mesh_spec()?;
        let g = MeshGeometry::new(&mesh.pinion, &mesh.gear, mesh.centre_distance_m)
            .map_err(|e| DiagnoseError::Model(format!("mesh geometry: {e}")))?;
        let (geo, roll_m) = match shaft {
            Shaft::Pinion => (&g.pinion, (g.start_roll_m, g.end_roll_m)),
            Shaft::Gear => (
                &g.gear,
                (g.loa_length_m - g.end_roll_m, g.loa_length_m - g.start_roll_m),
            ),
        };
        let nodes = TvmsOptions::default().table_points.max(2);
        Ok(CutGrid {
            roll_m,
            step_m: (roll_m.1 - roll_m.0) / (nodes - 1) as f64,
            nodes,
            base_radius_m: geo.base_radius_m,
            tip_radius_m: geo.tip_radius_m,
        })
    }

    /// Own roll length of the cut whose first broken node is `i`: halfway to the
    /// node below, where the table's lookup switches to the broken node, m.
    fn cut_roll_m(&self, i: usize) -> f64 {
        self.roll_m.0 + (i as f64 - 0.5) * self.step_m
    }

    /// Height lost for the cut of node `i`, m.
    pub fn height_m(&self, i: usize) -> f64 {
        self.tip_radius_m - self.cut_roll_m(i).max(0.0).hypot(self.base_radius_m)
    }

    /// The node whose cut is nearest a height lost `h_m`.
    pub fn node_of(&self, h_m: f64) -> usize {
        (1..self.nodes)
            .min_by(|&a, &b| {
                (self.height_m(a) - h_m)
                    .abs()
                    .total_cmp(&(self.height_m(b) - h_m).abs())
            })
            .unwrap_or(self.nodes - 1)
    }

    /// The window of the path the cut of node `i` removes, as an angle of the
    /// gear's own shaft, rad.
    pub fn window_rad(&self, i: usize) -> f64 {
        let span = self.roll_m.1 - self.roll_m.0;
        (self.roll_m.1 - self.cut_roll_m(i)).clamp(0.0, span) / self.base_radius_m
    }
}

/// ∫₀^Δθ e^{i s k φ} dφ: order k of a unit window of Δθ growing from its fixed
/// end towards earlier (s = +1) or later (s = −1) angles (a delay φ turns
/// order k by e^{−ikφ}).
fn window_line(k: f64, window_rad: f64, sign: f64) -> Complex64 {
    let x = sign * k * window_rad;
    if x.abs() < 1e-9 {
        return Complex64::new(window_rad, 0.0);
    }
    (Complex64::from_polar(1.0, x) - 1.0) / Complex64::new(0.0, sign * k)
}

/// Fits a breakage of `shaft`'s gear within heights `bounds` (m); `reference`
/// (m) sets the second run that fixes the window's direction.
pub(super) fn fit_breakage(
    ev: &Evaluator,
    res: &Residual,
    shaft: Shaft,
    reference: f64,
    bounds: (f64, f64),
) -> Result<Evaluated, DiagnoseError> {
    let Residual { lines, target, delta } = *res;
    let z = ev.base.teeth(shaft)?;
    let grid = CutGrid::new(&ev.base, shaft)?;
    let make = |tooth: u32, node: usize| Effect::ToothBreakage {
        shaft,
        tooth,
        height_lost_m: grid.height_m(node),
    };
    let small_node = grid.nodes - 2;
    let small = ev.run(vec![make(0, small_node)])?;
    if small.refused() {
        return Ok(small);
    }
    let ref_node = grid.node_of(reference);
    let refr = ev.run(vec![make(0, ref_node)])?;
    // A third window between the two decides the direction.
    let mid_node = (small_node + ref_node) / 2;
    let mid = ev.run(vec![make(0, mid_node)])?;
    let (d_small, d_ref, d_mid) = (delta(&small), delta(&refr), delta(&mid));
    let on_shaft: Vec<usize> = (0..lines.index.len()).filter(|&i| lines.index[i].2 == shaft).collect();
    let order = |i: usize| lines.index[i].3 as f64;
    let (small_window, ref_window) = (grid.window_rad(small_node), grid.window_rad(ref_node));
    // Predicted lines of a window Δθ at tooth 0 (zero off the shaft): a part
    // C that every window shares — the lost tip's extended contact beyond the
    // end of the path (`lumped::corner_contact`), which any break removes —
    // plus the kernel K times the window's integral, both from the small and
    // the reference run.
    let predict = |window: f64, sign: f64| -> Vec<Complex64> {
        let mut p = vec![Complex64::default(); lines.index.len()];
        for &i in &on_shaft {
            let k = order(i);
            let (w_small, w_ref) = (window_line(k, small_window, sign), window_line(k, ref_window, sign));
            let kernel = if (w_ref - w_small).norm() > 0.0 {
                (d_ref[i] - d_small[i]) / (w_ref - w_small)
            } else {
                d_small[i] / w_small
            };
            let shared = d_small[i] - kernel * w_small;
            p[i] = shared + kernel * window_line(k, window, sign);
        }
        p
    };
    // The direction whose prediction explains the third run better.
    let sign = [1.0, -1.0]
        .into_iter()
        .max_by(|&a, &b| {
            let gain = |s: f64| {
                lines
                    .solve(&d_mid, &[predict(grid.window_rad(mid_node), s)], Some(shaft))
                    .1
            };
            gain(a).total_cmp(&gain(b))
        })
        .unwrap_or(1.0);
    // Surrogate gain of every (window, tooth) the tables hold within the bounds.
    let mut scored: Vec<(f64, usize, u32)> = Vec::new();
    for node in 1..grid.nodes {
        let h = grid.height_m(node);
        if h < bounds.0 || h > bounds.1 {
            continue;
        }
        let p = predict(grid.window_rad(node), sign);
        let mut best = (f64::MIN, 0u32);
        let mut shifted = p.clone();
        for n in 0..z {
            for &i in &on_shaft {
                let turn = -std::f64::consts::TAU * order(i) * n as f64 / z as f64;
                shifted[i] = p[i] * Complex64::from_polar(1.0, turn);
            }
            let (x, gain) = lines.solve(target, &[shifted.clone()], Some(shaft));
            if x[0] > 0.0 && gain > best.0 {
                best = (gain, n);
            }
        }
        if best.0 > f64::MIN {
            scored.push((best.0, node, best.1));
        }
    }
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut picked: Vec<(usize, u32)> = Vec::new();
    for &(_, node, tooth) in &scored {
        if picked.len() == RUN_WINDOWS {
            break;
        }
        if picked.iter().all(|&(m, _)| m.abs_diff(node) > 1) {
            picked.push((node, tooth));
        }
    }
    let mut runs: Vec<(usize, u32, Evaluated)> = Vec::new();
    for (node, tooth) in picked {
        let e = ev.run(vec![make(tooth, node)])?;
        runs.push((node, tooth, e));
    }
    let best = runs
        .iter()
        .min_by(|a, b| a.2.j[1].total_cmp(&b.2.j[1]))
        .map(|r| (r.0, r.1));
    if let Some((node, tooth)) = best {
        for m in [node.saturating_sub(1), node + 1] {
            let h = grid.height_m(m);
            if m >= 1 && m < grid.nodes && h >= bounds.0 && h <= bounds.1 {
                let e = ev.run(vec![make(tooth, m)])?;
                runs.push((m, tooth, e));
            }
        }
    }
    let fallback = [refr, mid]
        .into_iter()
        .fold(small, |a, b| if b.j[1] < a.j[1] { b } else { a });
    Ok(runs
        .into_iter()
        .map(|r| r.2)
        .fold(fallback, |a, b| if b.j[1] < a.j[1] { b } else { a }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stiffness::MeshStiffness;

    /// Angle samples over a revolution of the broken gear in the window test:
    /// 0.7 µm of path (2.6 µm on the gear), under 6 % of a table cell (47 µm).
    const SCAN_POINTS: usize = 200_000;
    /// A pair lost: its k is ~1.6·10⁸ N/m at the tip; the broken tooth's
    /// table differs by ~10⁴ N/m besides, over the half cell below its cut
    /// (held at the last sound node rather than interpolated).
    const LOST_N_PER_M: f64 = 1e6;
    /// Twice the scan's resolution on the gear's path, m.
    const ROLL_TOLERANCE_M: f64 = 6e-6;

    /// The window the grid predicts is the one where the TVMS of a tooth
    /// broken at the grid's height has lost its pair: the cut lies halfway
    /// between two table nodes, whatever height between them is asked for.
    #[test]
    fn cut_grid_window_is_where_the_broken_pair_carries_nothing() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf");
        let rig = crate::scene::load(&path).unwrap();
        let mesh = rig.meshes()[0].spec.name.clone();
        let base = ModelSpec::nominal(&rig, &mesh, super::super::ModelChoice::Lumped6).unwrap();
        let healthy = MeshStiffness::new(base.mesh_spec().unwrap(), &TvmsOptions::default()).unwrap();
        let rb = healthy.geometry.pinion.base_radius_m;
        for shaft in Shaft::BOTH {
            let grid = CutGrid::new(&base, shaft).unwrap();
            // One revolution of the broken tooth's gear, in pinion angle.
            let turns = match shaft {
                Shaft::Pinion => 1.0,
                Shaft::Gear => {
                    f64::from(base.teeth(Shaft::Gear).unwrap()) / f64::from(base.teeth(Shaft::Pinion).unwrap())
                }
            };
            let d_theta = std::f64::consts::TAU * turns / SCAN_POINTS as f64;
            for node in [grid.nodes - 2, grid.nodes - 40, grid.nodes / 2] {
                let mut spec = base.clone();
                Effect::ToothBreakage {
                    shaft,
                    tooth: 0,
                    height_lost_m: grid.height_m(node),
                }
                .apply(&mut spec)
                .unwrap();
                let broken = MeshStiffness::new(spec.mesh_spec().unwrap(), &TvmsOptions::default()).unwrap();
                let lost = (0..SCAN_POINTS)
                    .filter(|&i| {
                        let t = i as f64 * d_theta;
                        healthy.stiffness_at(t) - broken.stiffness_at(t) > LOST_N_PER_M
                    })
                    .count() as f64
                    * d_theta
                    * rb;
                let predicted = grid.window_rad(node) * grid.base_radius_m;
                assert!(
                    (lost - predicted).abs() < ROLL_TOLERANCE_M,
                    "{shaft:?} node {node}: lost {lost:e} m of path, predicted {predicted:e} m"
                );
            }
        }
    }

    /// Closed form against a midpoint sum: well below the lines' noise.
    const WINDOW_TOLERANCE: f64 = 1e-6;

    #[test]
    fn window_line_is_the_integral_of_the_turned_unit() {
        for (k, w, s) in [(3.0, 0.2, 1.0), (40.0, 0.05, -1.0), (0.0, 0.1, 1.0)] {
            let n = 20_000;
            let h = w / n as f64;
            let sum: Complex64 = (0..n)
                .map(|j| Complex64::from_polar(h, s * k * (j as f64 + 0.5) * h))
                .sum();
            assert!((window_line(k, w, s) - sum).norm() < WINDOW_TOLERANCE * w, "k {k}");
        }
    }
}
