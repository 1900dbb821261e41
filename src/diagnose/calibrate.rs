//! Calibration of what the nominal model itself holds uncertain, before any
//! hypothesis: the scale of the analytic TVMS (potential-energy method; ISO
//! 6336-1's spread between methods is ~±15 %) and the mesh damping ratio
//! (rig A's 0.07 is a convention, measured values run 0.03–0.17: Kasuba &
//! Evans 1981). Bounds: stiffness scale [`SCALE_BOUNDS`], damping ratio
//! [`DAMPING_BOUNDS`] × nominal.
//!
//! A 3 × 3 grid (in parallel) on ln(scale) × ln(ζ), a quadratic surface fitted
//! to J_A on it, one run at its minimum; the best point is kept only if it
//! lowers J on the held-out half by [`super::KEEP_GAIN`] — a control recording
//! of the rig as the scene describes it keeps the nominal values.

use rayon::prelude::*;

use super::fit::{Evaluated, Evaluator};
use super::model::ModelSpec;
use super::{Calibrated, DiagnoseError, KEEP_GAIN};

/// Bounds of the mesh stiffness scale.
pub const SCALE_BOUNDS: [f64; 2] = [0.85, 1.15];
/// Bounds of the mesh damping ratio, as multiples of the nominal.
pub const DAMPING_BOUNDS: [f64; 2] = [0.5, 2.0];

fn spec_at(base: &ModelSpec, scale: f64, zeta: f64) -> ModelSpec {
    let mut s = base.clone();
    s.stiffness_scale = scale;
    s.set_mesh_damping_ratio(zeta);
    s
}

/// The calibrated model and what was calibrated (empty when nothing was kept).
pub fn calibrate(ev: &Evaluator, nominal: &Evaluated) -> Result<(ModelSpec, Vec<Calibrated>), DiagnoseError> {
    let zeta0 = ev.base.mesh_damping_ratio();
    let scales: [f64; 3] = [0.92, 1.0, 1.08];
    let zetas = [0.7 * zeta0, zeta0, 1.4 * zeta0];
    let mut points: Vec<(f64, f64)> = Vec::new();
    for &s in &scales {
        for &z in &zetas {
            if !((s - 1.0).abs() < 1e-12 && (z - zeta0).abs() < 1e-12) {
                points.push((s, z));
            }
        }
    }
    let runs: Vec<Result<(f64, f64, Evaluated), DiagnoseError>> = points
        .par_iter()
        .map(|&(s, z)| Ok((s, z, ev.fit_run_spec(&spec_at(&ev.base, s, z), Vec::new())?)))
        .collect();
    let mut grid: Vec<(f64, f64, Evaluated)> = vec![(1.0, zeta0, nominal.clone())];
    for r in runs {
        grid.push(r?);
    }
    // Quadratic surface J_A ≈ c0 + c1 u + c2 v + c3 u² + c4 uv + c5 v², u = ln s, v = ln(ζ/ζ0).
    let mut a = nalgebra::DMatrix::<f64>::zeros(grid.len(), 6);
    let mut b = nalgebra::DVector::<f64>::zeros(grid.len());
    for (i, (s, z, e)) in grid.iter().enumerate() {
        let (u, v) = (s.ln(), (z / zeta0).ln());
        for (j, t) in [1.0, u, v, u * u, u * v, v * v].into_iter().enumerate() {
            a[(i, j)] = t;
        }
        b[i] = e.j[1];
    }
    let mut best = grid
        .iter()
        .min_by(|x, y| x.2.j[1].total_cmp(&y.2.j[1]))
        .map(|g| (g.0, g.1, g.2.clone()))
        .ok_or_else(|| DiagnoseError::Model("calibration grid is empty".into()))?;
    if let Ok(c) = a.svd(true, true).solve(&b, 1e-12) {
        let h = nalgebra::Matrix2::new(2.0 * c[3], c[4], c[4], 2.0 * c[5]);
        if let Some(inv) = h.try_inverse().filter(|_| c[3] > 0.0 && h.determinant() > 0.0) {
            let x = -(inv * nalgebra::Vector2::new(c[1], c[2]));
            let s = x[0].exp().clamp(SCALE_BOUNDS[0], SCALE_BOUNDS[1]);
            let z = (zeta0 * x[1].exp()).clamp(DAMPING_BOUNDS[0] * zeta0, DAMPING_BOUNDS[1] * zeta0);
            let e = ev.fit_run_spec(&spec_at(&ev.base, s, z), Vec::new())?;
            if e.j[1] < best.2.j[1] {
                best = (s, z, e);
            }
        }
    }
    let (s, z, _) = best;
    if (s - 1.0).abs() < 1e-12 && (z - zeta0).abs() < 1e-12 {
        return Ok((ev.base.clone(), Vec::new()));
    }
    let e = ev.run_spec(&spec_at(&ev.base, s, z), Vec::new())?;
    if nominal.j[2] - e.j[2] <= KEEP_GAIN {
        return Ok((ev.base.clone(), Vec::new()));
    }
    Ok((
        spec_at(&ev.base, s, z),
        vec![
            Calibrated {
                parameter: "mesh_stiffness_scale".into(),
                nominal: 1.0,
                fitted: s,
                bounds: SCALE_BOUNDS,
            },
            Calibrated {
                parameter: "mesh_damping_ratio".into(),
                nominal: zeta0,
                fitted: z,
                bounds: [DAMPING_BOUNDS[0] * zeta0, DAMPING_BOUNDS[1] * zeta0],
            },
        ],
    ))
}
