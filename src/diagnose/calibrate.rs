//! Calibration of what the nominal model itself holds uncertain, before any
//! hypothesis. First the acquisition delay τ of the accelerometers behind the
//! tacho (a tacho edge detector and a converter's anti-aliasing filter put tens
//! of µs between them on a real rig; the sample-quantised tacho of a recording
//! alone puts up to one sample): a pure delay turns order line k by e^{−iωτ},
//! which no catalogue effect does; bounds ± half a mesh period
//! ([`delay_bound_s`]), beyond which a delay is no longer told from a shift of
//! the teeth. It is fitted on half A's lines directly (no model runs) and
//! always kept: a model without it compares the phase of the mesh harmonics
//! wrongly by up to 50° at 5.5 kHz, which is a mismatch of the measurement,
//! not of the rig. Then the scale of the analytic TVMS (potential-energy method; ISO
//! 6336-1's spread between methods is ~±15 %) and the mesh damping ratio
//! (rig A's 0.07 is a convention, measured values run 0.03–0.17: Kasuba &
//! Evans 1981). Bounds: stiffness scale [`SCALE_BOUNDS`], damping ratio
//! [`DAMPING_BOUNDS`] × nominal.
//!
//! A 3 × 3 grid (in parallel) on ln(scale) × ln(ζ), a quadratic surface fitted
//! to J_A on it, one run at its minimum; the best point is kept only if it
//! lowers J on the held-out half by [`super::KEEP_GAIN`] — a control recording
//! of the rig as the scene describes it keeps the nominal values. Stiffness and
//! damping move the same mesh harmonics that a support stiffness, a housing or
//! a profile deviation moves, so they are not fitted ahead of the hypotheses
//! (they would absorb part of an effect and leave the rest to be explained by
//! another, wrong one): [`super::diagnose`] fits them beside each round's
//! candidates, and takes them, as calibration and never as a finding, only
//! when they explain the held-out half better than every candidate.

use rayon::prelude::*;

use super::effects::{six, Shaft};
use super::fit::{Evaluated, Evaluator};
use super::model::ModelSpec;
use super::objective::{delayed_mesh_objective, delayed_objective};
use super::sync::{Half, SyncSpectra};
use super::{Calibrated, DiagnoseError, KEEP_GAIN, KEEP_GAIN_MESH_ONLY};

/// Bound of |τ|, s: half a mesh period of the pinion's first mesh order.
pub fn delay_bound_s(ev: &Evaluator) -> f64 {
    let hz = ev.clock.shaft_hz()[0] * ev.clock.teeth[0] as f64;
    0.5 / hz.max(1e-9)
}

/// The delay τ in [−bound, bound] minimising J_A of `model` (a run without
/// delay) against `rec`: a grid of 1/20 sample, then a golden section.
pub fn fit_delay(rec: &SyncSpectra, model: &SyncSpectra, sample_rate_hz: f64, bound: f64) -> f64 {
    fit_delay_between(rec, model, [-bound, bound], 0.05 / sample_rate_hz)
}

/// The delay τ in `range` (s) minimising J_A of `model` turned by e^{−iωτ}
/// against `rec`: a grid of the multiples of `step` (s) in the range and its
/// ends, from 0 (or the end nearest it), then a golden section in the best
/// grid point's two cells; the better of the two.
pub fn fit_delay_between(rec: &SyncSpectra, model: &SyncSpectra, range: [f64; 2], step: f64) -> f64 {
    minimise_delay(|tau| delayed_objective(rec, model, Half::A, tau).0, range, step)
}

/// The τ in `range` minimising `j`, as [`fit_delay_between`] searches it.
fn minimise_delay(j: impl Fn(f64) -> f64, range: [f64; 2], step: f64) -> f64 {
    let [lo, hi] = range;
    let start = 0f64.clamp(lo, hi);
    let mut best = (start, j(start));
    for i in (lo / step).floor() as i64..=(hi / step).ceil() as i64 {
        let tau = (i as f64 * step).clamp(lo, hi);
        let v = j(tau);
        if v < best.1 {
            best = (tau, v);
        }
    }
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = ((best.0 - step).max(lo), (best.0 + step).min(hi));
    for _ in 0..30 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if j(c) < j(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let tau = 0.5 * (a + b);
    if j(tau) < best.1 {
        tau
    } else {
        best.0
    }
}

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

/// The model with the fitted acquisition delay, its calibration record, its
/// run (the base every later gain is measured from) and its run over the fit
/// half (the first round's reference), the two runs in parallel.
pub fn calibrate_delay(
    ev: &Evaluator,
    nominal: &Evaluated,
) -> Result<(ModelSpec, Calibrated, Evaluated, Evaluated), DiagnoseError> {
    let bound = delay_bound_s(ev);
    let tau = fit_delay(ev.rec, &nominal.sync, ev.sample_rate_hz, bound);
    let mut delayed = ev.base.clone();
    delayed.delay_s = tau;
    let delay = Calibrated {
        parameter: "acquisition_delay_s".into(),
        nominal: 0.0,
        fitted: tau,
        bounds: [-bound, bound],
        scene_element: None,
    };
    let (run, fit_run) = rayon::join(
        || ev.run_spec(&delayed, Vec::new()),
        || ev.fit_run_spec(&delayed, Vec::new()),
    );
    Ok((delayed, delay, run?, fit_run?))
}

/// A delay-calibrated model: its spec, its delay's calibration record, its
/// run over the whole recording and its run over the fit half.
pub type Delayed = (ModelSpec, Calibrated, Evaluated, Evaluated);

/// The contact law of the nominal model: tip-corner (extended) contact of the
/// loaded teeth beyond the path of contact, the default, or conjugate contact
/// on the path only. Whether loaded teeth touch at their tip corners ahead of
/// the path depends on what the scene does not say (tip relief removes it: ISO
/// 21771's profile modifications; Zheng et al. 2022, MMT 175:104958, for
/// unmodified teeth), and the two laws differ by far more than any concealed
/// effect in the mesh harmonics 3–8 (rig A, 40 N·m: acc_y RMS 237 against
/// 860 m/s²; acc_x 48 m/s² against none without friction). So it is chosen
/// like the stiffness scale, never as a finding: the other law than the
/// scene's (`<mesh contact=…>`, tip-corner by default), with its own
/// acquisition delay, replaces `nominal` (the scene's, already
/// delay-calibrated) only if it lowers J on the fit half and lowers J on the
/// held-out half by [`KEEP_GAIN_MESH_ONLY`] (a mesh-harmonic change, judged
/// by the mesh-only effects' bar). Returns the chosen law and the other, each
/// with its calibration records (the delay, and the contact law where it
/// differs from the scene's): [`ContactChoice`].
pub fn calibrate_contact(ev0: &Evaluator, nominal: Delayed) -> Result<ContactChoice, DiagnoseError> {
    let mut other_spec = ev0.base.clone();
    other_spec.set_corner_contact(!ev0.base.corner_contact());
    let ev_o = Evaluator {
        base: other_spec,
        ..*ev0
    };
    let uncalibrated = ev_o.run_spec(&ev_o.base, Vec::new())?;
    let other = calibrate_delay(&ev_o, &uncalibrated)?;
    let law = |on: bool| if on { 1.0 } else { 0.0 };
    let other_records = vec![
        other.1.clone(),
        Calibrated {
            parameter: "tip_corner_contact".into(),
            nominal: law(ev0.base.corner_contact()),
            fitted: law(ev_o.base.corner_contact()),
            bounds: [0.0, 1.0],
            scene_element: None,
        },
    ];
    let nominal_records = vec![nominal.1.clone()];
    let (nom_run, other_run) = (&nominal.2, &other.2);
    let switch = other_run.j[1] < nom_run.j[1] && nom_run.j[2] - other_run.j[2] > KEEP_GAIN_MESH_ONLY;
    Ok(if switch {
        ContactChoice {
            chosen: (other, other_records),
            rejected: (nominal, nominal_records),
        }
    } else {
        ContactChoice {
            chosen: (nominal, nominal_records),
            rejected: (other, other_records),
        }
    })
}

/// Bounds of the calibrated tip relief's depth C_a at the tip, m: from a
/// fifth of rig A's loaded deflection (≈ 6.6 µm at 40 N·m) to about four
/// times it, past which a relief no longer changes what the loaded teeth do.
pub const TIP_RELIEF_BOUNDS_M: [f64; 2] = [1e-6, 25e-6];
/// Bounds of the calibrated relief's roll length, as fractions of the long
/// relief ([`ModelSpec::long_tip_relief_m`]): from under a short relief (half
/// of it) to the long one.
pub const TIP_RELIEF_LENGTH_BOUNDS: [f64; 2] = [0.25, 1.0];

/// Pinion revolutions each point of the tip relief search runs (after the
/// model's settling): 3, 69 mesh periods, on which a run with every
/// tooth alike repeats its mesh harmonics; the judge of the best point is
/// its run over the fit half.
pub const RELIEF_SEARCH_REVOLUTIONS: usize = 3;
/// The tip relief search's grid: C_a × L_a points, evenly over their bounds
/// (1.26 µm × 0.32 mm on rig A: J's basins are about 1 µm × 0.3 mm wide).
pub const RELIEF_GRID: [usize; 2] = [20, 11];

/// A tip relief fitted to the recording ([`tip_relief`]): the model with it
/// (its own acquisition delay), that model's run, and the records.
#[derive(Clone)]
pub struct Relief {
    /// The model with the relief, under the tip-corner law.
    pub spec: ModelSpec,
    /// Its run over the whole recording.
    pub run: Evaluated,
    /// `tip_relief_m` (with the scene elements) and `tip_relief_length_m`.
    pub records: Vec<Calibrated>,
}

/// The tip relief of the model's teeth, when its scene gives none.
/// Unmodified teeth touch at their tip corners ahead of the path of contact
/// (the tip-corner law), teeth relieved deeper than their deflection do not,
/// and most spur gears carry some relief (ISO 21771-1 §7.3): so a recording
/// can sit between [`calibrate_contact`]'s two laws, where neither fits its
/// mesh harmonics and the misfit is left to effects that reshape them (a
/// rig A recording with a 5 µm long relief, diagnosed without it, had a
/// pinion profile deviation at confidence 0.99 and a gear support at 0.88).
/// A relief moves the same mesh harmonics as a support stiffness, a housing
/// or friction, so, like the mesh stiffness and damping, it is fitted beside
/// the first round's candidates and taken, as calibration, only when it
/// explains the held-out half better than every one of them
/// ([`super::diagnose`]; a relief under a larger effect is not fitted after
/// the effect is kept):
/// fitted ahead of them it took 60 % of a 6e7 N/m pinion support's misfit
/// (0.601 → 0.241) and left the support unfound.
///
/// The relief is linear, the same on both gears (a recording does not tell
/// the pinion's from the gear's in the mesh harmonics alone), fitted in its
/// depth C_a and its length L_a on `ev.base` (its effects kept) under the
/// tip-corner law: a grid ([`RELIEF_GRID`], in parallel) over the bounds,
/// then four rounds of a pattern search about the best (± half a grid step,
/// halved each round), each point a short run ([`RELIEF_SEARCH_REVOLUTIONS`])
/// scored on half A's mesh harmonics at its own acquisition delay. J is
/// rugged in both parameters once C_a exceeds the deflection, where the teeth
/// part before the path's end: the mesh harmonic k of such a lift-off turns
/// by 2πk Δs/p_b as it moves by Δs along the path, and the two gears' reliefs
/// interfere (J_A of a 7 µm relief over 3.0 mm doubles 1 µm or 0.3 mm away;
/// the low harmonics alone leave a valley of near-equal J through the plane),
/// so the grid is dense rather than the search clever. Then the best point's
/// delay is calibrated on its run over the whole recording, which must lower
/// `base`'s J_A and its J_B by [`KEEP_GAIN_MESH_ONLY`].
///
/// None when the scene (or an earlier round) gives a relief, when that run
/// does not pass, and when `base`'s held-out excess on the mesh harmonics
/// alone (J_B − n_B over them, [`super::objective::mesh_objective`]) is under
/// that bar: a relief, the same on every tooth, moves the mesh harmonics and
/// not the sidebands, so it could not pass it, and an effect's sidebands do
/// not start it.
///
/// `fitted`: the relief already fitted on this `ev.base` ([`fit_tip_relief`];
/// the diagnosis fits it once before the rounds, and both contact laws'
/// searches start from the same tip-corner model with it).
pub fn tip_relief(
    ev: &Evaluator,
    base: &Evaluated,
    fitted: Option<&Relief>,
    progress: super::Progress,
) -> Result<Option<Relief>, DiagnoseError> {
    if !relief_wanted(ev, base) {
        return Ok(None);
    }
    let relief = match fitted {
        Some(r) => r.clone(),
        None => fit_tip_relief(ev, base, progress)?,
    };
    let run = &relief.run;
    Ok((run.j[1] < base.j[1] && base.j[2] - run.j[2] > KEEP_GAIN_MESH_ONLY).then_some(relief))
}

/// Whether [`tip_relief`] would search on `ev.base` whose run is `base`:
/// no relief in the model, and the held-out mesh harmonics misfit by more
/// than [`KEEP_GAIN_MESH_ONLY`].
pub fn relief_wanted(ev: &Evaluator, base: &Evaluated) -> bool {
    !ev.base.has_tip_relief() && mesh_excess(ev, base).0 >= KEEP_GAIN_MESH_ONLY
}

/// `base`'s held-out excess on the mesh harmonics (J_B − n_B over them) and n_B.
fn mesh_excess(ev: &Evaluator, base: &Evaluated) -> (f64, usize) {
    let (j, n) = super::objective::mesh_objective(ev.rec, &base.sync, Half::B);
    (j - n as f64, n)
}

/// The search of [`tip_relief`] on `ev.base` (whose run is `base`), unjudged:
/// the best relief, under the tip-corner law, with its acquisition delay
/// calibrated on its run over the whole recording.
pub fn fit_tip_relief(ev: &Evaluator, base: &Evaluated, progress: super::Progress) -> Result<Relief, DiagnoseError> {
    let (excess, n_mesh) = mesh_excess(ev, base);
    progress(&format!(
        "fitting a tip relief: the mesh harmonics misfit by {excess:.0} over {n_mesh} lines ({} short runs)",
        RELIEF_GRID[0] * RELIEF_GRID[1]
    ));
    let mut corner = ev.base.clone();
    corner.set_corner_contact(true);
    let long_m = corner.long_tip_relief_m()?;
    let [c_lo, c_hi] = TIP_RELIEF_BOUNDS_M;
    let [l_lo, l_hi] = TIP_RELIEF_LENGTH_BOUNDS.map(|f| f * long_m);
    let clamp = |(c, l): (f64, f64)| (c.clamp(c_lo, c_hi), l.clamp(l_lo, l_hi));
    let spec_at = |c: f64, l: f64| {
        let mut s = corner.clone();
        s.set_tip_relief(c, l);
        s.delay_s = 0.0;
        s
    };
    // A relief turns the mesh harmonics' phases as a delay does (a short one
    // by up to 0.4 ms against the tip-corner law's delay on rig A): each
    // point is scored at its own best delay (fitted on its lines, no run).
    // The relief, the same on every tooth, repeats every revolution: each
    // point runs [`RELIEF_SEARCH_REVOLUTIONS`] pinion revolutions and is
    // scored on the mesh harmonics of half A alone.
    let bound = delay_bound_s(ev);
    let revs = RELIEF_SEARCH_REVOLUTIONS.min(ev.clock.half_revolutions()[0]);
    let samples = ev.clock.prefix_samples(revs).min(ev.samples);
    let step = 0.05 / ev.sample_rate_hz;
    let score = |points: &[(f64, f64)]| -> Result<Vec<(f64, f64, f64)>, DiagnoseError> {
        points
            .par_iter()
            .map(|&(c, l)| {
                let sim = spec_at(c, l).simulate(samples, ev.sample_rate_hz)?;
                let names: Vec<String> = sim.channels.iter().map(|(n, _)| n.clone()).collect();
                let lines = sim
                    .channels
                    .iter()
                    .map(|(_, x)| ev.clock.pinion_prefix_lines(x, revs))
                    .collect::<Result<Vec<_>, _>>()?;
                let j = |tau: f64| delayed_mesh_objective(ev.rec, &names, &lines, Half::A, tau).0;
                let tau = minimise_delay(j, [-bound, bound], step);
                Ok((c, l, j(tau)))
            })
            .collect()
    };
    let mut grid = Vec::new();
    for i in 0..RELIEF_GRID[0] {
        let c = c_lo + (c_hi - c_lo) * i as f64 / (RELIEF_GRID[0] - 1) as f64;
        for k in 0..RELIEF_GRID[1] {
            grid.push((c, l_lo + (l_hi - l_lo) * k as f64 / (RELIEF_GRID[1] - 1) as f64));
        }
    }
    let mut best = score(&grid)?
        .into_iter()
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .ok_or_else(|| DiagnoseError::Model("tip relief grid is empty".into()))?;
    let (mut dc, mut dl) = (
        0.5 * (c_hi - c_lo) / (RELIEF_GRID[0] - 1) as f64,
        0.5 * (l_hi - l_lo) / (RELIEF_GRID[1] - 1) as f64,
    );
    for _ in 0..4 {
        let (c, l) = (best.0, best.1);
        let around: Vec<(f64, f64)> = [(c + dc, l), (c - dc, l), (c, l + dl), (c, l - dl)]
            .into_iter()
            .map(clamp)
            .filter(|&(c2, l2)| (c2 - c).abs() > 1e-12 || (l2 - l).abs() > 1e-12)
            .collect();
        for p in score(&around)? {
            if p.2 < best.2 {
                best = p;
            }
        }
        dc *= 0.5;
        dl *= 0.5;
    }
    let ev_r = Evaluator {
        base: spec_at(best.0, best.1),
        ..*ev
    };
    let uncalibrated = ev_r.run_spec(&ev_r.base, Vec::new())?;
    let (spec, _, run, _) = calibrate_delay(&ev_r, &uncalibrated)?;
    let records = vec![
        Calibrated {
            parameter: "tip_relief_m".into(),
            nominal: 0.0,
            fitted: best.0,
            bounds: TIP_RELIEF_BOUNDS_M,
            scene_element: Some(relief_elements(&spec, best.0, best.1)?),
        },
        Calibrated {
            parameter: "tip_relief_length_m".into(),
            nominal: 0.0,
            fitted: best.1,
            bounds: [l_lo, l_hi],
            scene_element: None,
        },
    ];
    Ok(Relief { spec, run, records })
}

/// The scene's `<fault>` elements of a relief of `c_a_m` over `length_m` on
/// every tooth of both gears of `spec`'s mesh.
fn relief_elements(spec: &ModelSpec, c_a_m: f64, length_m: f64) -> Result<String, DiagnoseError> {
    let mut out = Vec::new();
    for shaft in [Shaft::Pinion, Shaft::Gear] {
        out.push(format!(
            r#"<fault gear="{}" tooth="all"><profile_deviation tip_relief="{} um" tip_relief_length="{} mm"/></fault>"#,
            spec.gear_spec(shaft)?.name,
            six(c_a_m * 1e6),
            six(length_m * 1e3)
        ));
    }
    Ok(out.join(" "))
}

/// The contact law chosen by [`calibrate_contact`] and the other one, each
/// delay-calibrated, with the calibration records each would report.
pub struct ContactChoice {
    /// The law taken.
    pub chosen: (Delayed, Vec<Calibrated>),
    /// The law not taken.
    pub rejected: (Delayed, Vec<Calibrated>),
}

impl ContactChoice {
    /// Whether an effect could still overturn the choice: the chosen law's
    /// held-out J leads the other's by less than the excess it leaves
    /// unexplained (J_B − n_B, n_B the lines compared: what effects can at
    /// most take away). A mesh-reshaping effect the model lacks (friction, a
    /// housing, a support) moves the strong mesh lines that tell the laws
    /// apart, and under heavy noise only those lines tell them apart (rig A,
    /// conjugate generator, friction μ = 0.05: a held-out lead of 8 at noise
    /// 2.25 × the acc_y RMS, 8000 at 0.1); the diagnosis then searches the
    /// effects under both laws ([`super::diagnose`]).
    pub fn undecided(&self, rec: &SyncSpectra) -> bool {
        let (chosen, rejected) = (&self.chosen.0 .2, &self.rejected.0 .2);
        let (_, n_b) = super::objective::objective(rec, &chosen.sync, Half::B);
        let lead = rejected.j[2] - chosen.j[2];
        let excess = chosen.j[2] - n_b as f64;
        lead < excess
    }
}

/// Mesh stiffness scale and damping ratio about `ev.base` (whose run is
/// `nominal`): the calibrated model, what was calibrated (empty when the
/// held-out half does not improve by [`KEEP_GAIN`]) and its run.
pub fn stiffness_and_damping(
    ev: &Evaluator,
    nominal: &Evaluated,
) -> Result<(ModelSpec, Vec<Calibrated>, Evaluated), DiagnoseError> {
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
        return Ok((ev.base.clone(), Vec::new(), nominal.clone()));
    }
    let e = ev.run_spec(&spec_at(&ev.base, s, z), Vec::new())?;
    if nominal.j[2] - e.j[2] <= KEEP_GAIN {
        return Ok((ev.base.clone(), Vec::new(), nominal.clone()));
    }
    Ok((
        spec_at(&ev.base, s, z),
        vec![
            Calibrated {
                parameter: "mesh_stiffness_scale".into(),
                nominal: 1.0,
                fitted: s,
                bounds: SCALE_BOUNDS,
                scene_element: None,
            },
            Calibrated {
                parameter: "mesh_damping_ratio".into(),
                nominal: zeta0,
                fitted: z,
                bounds: [DAMPING_BOUNDS[0] * zeta0, DAMPING_BOUNDS[1] * zeta0],
                scene_element: None,
            },
        ],
        e,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnose::model::delayed;
    use crate::diagnose::sync::ShaftClock;

    /// Delay recovered to 1/50 sample: the golden section ends well inside
    /// that, and a 0.02-sample error turns the 8th mesh harmonic by < 2°.
    const DELAY_TOLERANCE_SAMPLES: f64 = 0.02;

    #[test]
    fn fit_delay_recovers_a_known_acquisition_delay() {
        let (fs, f, teeth) = (25_600.0, 30.0, [23u32, 84]);
        let n = (fs * 2.0) as usize;
        let pulses: Vec<f64> = (0..60).map(|k| k as f64 / f).collect();
        let clock = ShaftClock::new(pulses, teeth, fs, n).unwrap().with_band(6000.0);
        // Mesh harmonics and a sideband comb, as a gear signal has.
        let signal = |t: f64| -> f64 {
            (1..=8)
                .map(|h| {
                    let w = std::f64::consts::TAU * f * (23 * h) as f64;
                    (100.0 / h as f64) * (w * t + 0.3 * h as f64).cos()
                        + 2.0 * ((w + std::f64::consts::TAU * f) * t).sin()
                })
                .sum()
        };
        let x: Vec<f64> = (0..n).map(|i| signal(i as f64 / fs)).collect();
        let d = 0.63;
        let model = clock.analyse(&[("acc_y".into(), x.clone())]).unwrap();
        let rec = clock.analyse(&[("acc_y".into(), delayed(&x, d))]).unwrap();
        let tau = fit_delay(&rec, &model, fs, 0.5 / (23.0 * f));
        assert!(
            (tau * fs - d).abs() < DELAY_TOLERANCE_SAMPLES,
            "delay {} samples, expected {d}",
            tau * fs
        );
    }
}
