//! Fitting one candidate effect's parameters to the recording, on the fit
//! half (A) of its revolutions, by the objective J of [`super::objective`].
//!
//! Strategies, by how the effect enters the response:
//! - **two-phase linear** (eccentricity, unbalance, profile deviation): for small
//!   amplitudes the response change is linear in (p cos φ, p sin φ) (or in the
//!   two profile terms), so two runs at a reference size give a basis Δ₁, Δ₂
//!   and the weighted least squares of R = X_rec − X_model on them gives both
//!   parameters at once; a third run checks them (and a Gauss–Newton step
//!   corrects the size when the response is not quite linear);
//! - **localised tooth fault** (crack, pit; a breakage in [`super::breakage`],
//!   whose response is no size times a shape): one run with the fault
//!   on tooth 0 gives the fault's response Δ₀; a fault on tooth n is the same
//!   response delayed by 2πn/z (every other tooth being the same), i.e.
//!   Δ₀(k) e^{−2πikn/z}, so the tooth is the n whose shifted Δ₀ explains R
//!   best; the size then follows by secant iteration on the log of the
//!   response scale (response ∝ size^p, p from the last two runs);
//! - **one-dimensional** (support stiffness, friction): golden-section search
//!   on the logarithm of the parameter within its bounds;
//! - **housing filter**: the housing transmissibility H(f) multiplies each
//!   order line of the model at its frequency k f_shaft; (f, ζ) are fitted on
//!   the order lines without new runs, then one run checks them.

use std::f64::consts::{FRAC_PI_2, TAU};
use std::sync::Arc;

use rustfft::num_complex::Complex64;

use super::effects::{Effect, Shaft};
use super::model::{ModelSpec, SimSignals};
use super::objective::{counted, delayed_objective, objective, weights};
use super::sync::{Half, ShaftClock, SyncSpectra};
use super::DiagnoseError;
use crate::lumped::{HousingSensor, UnbalanceForm};

/// Reference size of the mass-centre unbalance's two-phase fit, kg·m: 2e-5
/// (rig A's pinion at ISO G16 and 1800 rpm), where its torsion coupling
/// (U/m)|F|/I moves the pinion's θ̈ by 0.5 % (|F| = m |p̈| ≈ 180 N dynamic).
const UNBALANCE_MASS_CENTRE_REFERENCE: f64 = 2e-5;
/// Largest mass-centre unbalance fitted, kg·m: 5e-3, rig A's pinion with its
/// mass centre at its pitch radius (23 mm).
const UNBALANCE_MASS_CENTRE_MAX: f64 = 5e-3;

/// A candidate family to fit (the hypothesis before its parameters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CandidateKind {
    /// `gear_eccentricity` of a shaft's gear.
    Eccentricity(Shaft),
    /// `mass_unbalance` of a shaft.
    Unbalance(Shaft),
    /// `tooth_crack` on a shaft's gear.
    Crack(Shaft),
    /// `tooth_pitting` on a shaft's gear.
    Pitting(Shaft),
    /// `tooth_breakage` on a shaft's gear.
    Breakage(Shaft),
    /// `support_stiffness` of a shaft.
    Support(Shaft),
    /// `housing_flexibility`.
    Housing,
    /// `profile_deviation` of a shaft's gear.
    Profile(Shaft),
    /// `tooth_friction`.
    Friction,
}

impl CandidateKind {
    /// Whether the effect acts on the mesh harmonics alone (every tooth alike,
    /// nothing once per revolution), where the diagnosing model's own error lies.
    pub fn mesh_only(self) -> bool {
        matches!(
            self,
            CandidateKind::Support(_) | CandidateKind::Housing | CandidateKind::Profile(_) | CandidateKind::Friction
        )
    }

    /// Whether the effect is a localised tooth fault (crack, pit, breakage):
    /// one tooth of one gear, seen once a turn of its shaft, in sidebands that
    /// no healthy model of the rig holds, however faithful.
    pub fn localised(self) -> bool {
        matches!(
            self,
            CandidateKind::Crack(_) | CandidateKind::Pitting(_) | CandidateKind::Breakage(_)
        )
    }

    /// The catalogue name.
    pub fn name(self) -> &'static str {
        match self {
            CandidateKind::Eccentricity(_) => "gear_eccentricity",
            CandidateKind::Unbalance(_) => "mass_unbalance",
            CandidateKind::Crack(_) => "tooth_crack",
            CandidateKind::Pitting(_) => "tooth_pitting",
            CandidateKind::Breakage(_) => "tooth_breakage",
            CandidateKind::Support(_) => "support_stiffness",
            CandidateKind::Housing => "housing_flexibility",
            CandidateKind::Profile(_) => "profile_deviation",
            CandidateKind::Friction => "tooth_friction",
        }
    }
}

/// A model run and its synchronous picture.
#[derive(Debug, Clone)]
pub struct Evaluated {
    /// Effects switched on over the evaluator's base.
    pub effects: Vec<Effect>,
    /// Synchronous picture of the run.
    pub sync: SyncSpectra,
    /// J on the whole recording, half A, half B.
    pub j: [f64; 3],
    /// The signals of a run over the whole recording (None for a fit-half
    /// run): kept so that the report's before and after signals are not run again.
    pub signals: Option<Arc<SimSignals>>,
    /// The acquisition delay of the run, s, where the fit re-calibrated it
    /// together with its effect (the housing's; None: the base's).
    pub delay_s: Option<f64>,
}

impl Evaluated {
    /// Whether the geometry refused the effect (J = +∞). A fit-half run
    /// ([`Evaluator::run`]) holds J_A only (its J and J_B are NaN), so this
    /// looks at J_A: looking at J made every localised fit give up at once.
    pub fn refused(&self) -> bool {
        self.j[1] == f64::INFINITY
    }
}

/// Runs models against the recording.
pub struct Evaluator<'a> {
    /// The model the candidates are added to (calibrated nominal + kept effects).
    pub base: ModelSpec,
    /// The recording's synchronous picture.
    pub rec: &'a SyncSpectra,
    /// The recording's clock (used for the model too: same revolutions).
    pub clock: &'a ShaftClock,
    /// The clock of the fit half (A) and the samples it spans.
    pub fit_clock: &'a ShaftClock,
    /// Samples of the fit half's runs.
    pub fit_samples: usize,
    /// Samples and sample rate of the recording.
    pub samples: usize,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
}

impl Evaluator<'_> {
    /// Runs `spec` and scores it.
    pub fn run_spec(&self, spec: &ModelSpec, effects: Vec<Effect>) -> Result<Evaluated, DiagnoseError> {
        let sim = spec.simulate(self.samples, self.sample_rate_hz)?;
        let sync = self.clock.analyse(&sim.channels)?;
        Ok(Evaluated {
            signals: Some(Arc::new(sim)),
            ..self.score(sync, effects)
        })
    }

    /// Scores a synchronous picture.
    pub fn score(&self, sync: SyncSpectra, effects: Vec<Effect>) -> Evaluated {
        let j = [Half::All, Half::A, Half::B].map(|h| objective(self.rec, &sync, h).0);
        Evaluated {
            effects,
            sync,
            j,
            signals: None,
            delay_s: None,
        }
    }

    /// Runs `spec` over the fit half only: its picture holds that half's
    /// revolutions in place of half A (and in place of the whole); J is J_A.
    pub fn fit_run_spec(&self, spec: &ModelSpec, effects: Vec<Effect>) -> Result<Evaluated, DiagnoseError> {
        let sim = spec.simulate(self.fit_samples, self.sample_rate_hz)?;
        let mut sync = self.fit_clock.analyse(&sim.channels)?;
        for ch in &mut sync.sets {
            for shaft in ch.iter_mut() {
                shaft[1] = shaft[0].clone();
            }
        }
        let ja = objective(self.rec, &sync, Half::A).0;
        Ok(Evaluated {
            effects,
            sync,
            j: [f64::NAN, ja, f64::NAN],
            signals: None,
            delay_s: None,
        })
    }

    /// Runs the base with `effects` over the fit half (see [`Evaluator::fit_run_spec`]);
    /// an effect the geometry refuses scores +∞.
    pub fn run(&self, effects: Vec<Effect>) -> Result<Evaluated, DiagnoseError> {
        self.run_with(effects, true, None)
    }

    /// Runs the base with `effects` over the whole recording, at the
    /// acquisition delay `delay_s` where given (else the base's).
    pub fn run_full(&self, effects: Vec<Effect>, delay_s: Option<f64>) -> Result<Evaluated, DiagnoseError> {
        self.run_with(effects, false, delay_s)
    }

    fn run_with(&self, effects: Vec<Effect>, fit_half: bool, delay_s: Option<f64>) -> Result<Evaluated, DiagnoseError> {
        let mut spec = self.base.clone();
        for e in &effects {
            e.apply(&mut spec)?;
        }
        if let Some(d) = delay_s {
            spec.delay_s = d;
        }
        let r = if fit_half {
            self.fit_run_spec(&spec, effects.clone())
        } else {
            self.run_spec(&spec, effects.clone())
        };
        match r {
            Ok(ev) => Ok(Evaluated { delay_s, ..ev }),
            Err(DiagnoseError::Model(_)) => Ok(Evaluated {
                effects,
                sync: self.rec.clone(),
                j: [f64::INFINITY; 3],
                signals: None,
                delay_s,
            }),
            Err(e) => Err(e),
        }
    }
}

/// Flattened order lines of half A: (channel of rec, shaft, order).
pub(super) struct Lines {
    /// (recording channel, model channel, shaft, order) of each line.
    pub(super) index: Vec<(usize, usize, Shaft, usize)>,
    weight: Vec<f64>,
}

impl Lines {
    fn new(rec: &SyncSpectra, model: &SyncSpectra) -> Lines {
        let (mut index, mut weight) = (Vec::new(), Vec::new());
        for (ci, mi) in super::objective::channel_pairs(rec, model) {
            for shaft in Shaft::BOTH {
                let r = rec.set(ci, shaft, Half::A);
                let w = weights(r);
                for (k, wk) in w.iter().enumerate() {
                    if counted(shaft, k, rec.teeth) {
                        index.push((ci, mi, shaft, k));
                        weight.push(*wk);
                    }
                }
            }
        }
        Lines { index, weight }
    }

    /// Model lines (model channel index) on half A.
    fn of(&self, s: &SyncSpectra) -> Vec<Complex64> {
        self.index
            .iter()
            .map(|&(_, mi, shaft, k)| s.set(mi, shaft, Half::A).coef.get(k).copied().unwrap_or_default())
            .collect()
    }

    /// Recording lines on half A.
    fn rec(&self, s: &SyncSpectra) -> Vec<Complex64> {
        self.index
            .iter()
            .map(|&(ci, _, shaft, k)| s.set(ci, shaft, Half::A).coef[k])
            .collect()
    }

    /// Weighted least squares of `target` on real multiples of `basis`; (coefficients, J reduction).
    pub(super) fn solve(&self, target: &[Complex64], basis: &[Vec<Complex64>], mask: Option<Shaft>) -> (Vec<f64>, f64) {
        let p = basis.len();
        let mut a = nalgebra::DMatrix::<f64>::zeros(p, p);
        let mut b = nalgebra::DVector::<f64>::zeros(p);
        for (i, w) in self.weight.iter().enumerate() {
            if mask.is_some_and(|s| s != self.index[i].2) {
                continue;
            }
            for r in 0..p {
                b[r] += w * (basis[r][i].conj() * target[i]).re;
                for c in 0..p {
                    a[(r, c)] += w * (basis[r][i].conj() * basis[c][i]).re;
                }
            }
        }
        match a.clone().cholesky() {
            Some(ch) => {
                let x = ch.solve(&b);
                let gain = x.dot(&b);
                (x.as_slice().to_vec(), gain)
            }
            None => (vec![0.0; p], 0.0),
        }
    }
}

fn diff(a: &[Complex64], b: &[Complex64]) -> Vec<Complex64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

/// Fits candidate `kind` over the evaluator's base (whose run is `base`).
/// `tooth_hint` seeds nothing but the evidence; the tooth is fitted.
///
/// `base_fit` is the base's run over the fit half ([`Evaluator::run`] with no
/// effect): the responses Δ are differences of fit-half runs, so that what a
/// shorter run does at its ends cancels out of them.
pub fn fit_candidate(
    ev: &Evaluator,
    base: &Evaluated,
    base_fit: &Evaluated,
    kind: CandidateKind,
) -> Result<Evaluated, DiagnoseError> {
    let lines = Lines::new(ev.rec, &base.sync);
    let base_lines = lines.of(&base_fit.sync);
    let target = diff(&lines.rec(ev.rec), &base_lines);
    let delta = |e: &Evaluated| diff(&lines.of(&e.sync), &base_lines);
    let residual = Residual {
        lines: &lines,
        target: &target,
        delta: &delta,
    };
    match kind {
        CandidateKind::Eccentricity(shaft) => {
            two_phase(ev, &lines, &target, &delta, shaft, 10e-6, 200e-6, |size, phase| {
                Effect::GearEccentricity {
                    shaft,
                    eccentricity_m: size,
                    phase_rad: phase,
                }
            })
        }
        CandidateKind::Unbalance(shaft) => {
            // Both forms, each linear in U (the mass centre's to first order:
            // I_c = I − U²/m), at references that keep the response linear
            // (the mass-centre form's U θ̈/m is ~10⁴ times its U Ω²/m on rig
            // A); the one of the lower objective on the fit half is the
            // candidate, and the held-out half judges it as any other.
            let fit = |form: UnbalanceForm, reference: f64, max: f64| {
                two_phase(ev, &lines, &target, &delta, shaft, reference, max, |size, phase| {
                    Effect::MassUnbalance {
                        shaft,
                        unbalance_kg_m: size,
                        phase_rad: phase,
                        form,
                    }
                })
            };
            let (force, centre) = rayon::join(
                || fit(UnbalanceForm::RotatingForce, 1e-3, 0.5),
                || {
                    fit(
                        UnbalanceForm::MassCentre,
                        UNBALANCE_MASS_CENTRE_REFERENCE,
                        UNBALANCE_MASS_CENTRE_MAX,
                    )
                },
            );
            let (force, centre) = (force?, centre?);
            Ok(if centre.j[1] < force.j[1] { centre } else { force })
        }
        CandidateKind::Profile(shaft) => {
            let r = 5e-6;
            let e1 = ev.run(vec![Effect::ProfileDeviation {
                shaft,
                slope_m: r,
                form_m: 0.0,
            }])?;
            let e2 = ev.run(vec![Effect::ProfileDeviation {
                shaft,
                slope_m: 0.0,
                form_m: r,
            }])?;
            let (x, _) = lines.solve(&target, &[delta(&e1), delta(&e2)], None);
            let clamp = |v: f64| (v * r).clamp(-50e-6, 50e-6);
            ev.run(vec![Effect::ProfileDeviation {
                shaft,
                slope_m: clamp(x[0]),
                form_m: clamp(x[1]),
            }])
        }
        CandidateKind::Crack(shaft) => localised(ev, &residual, shaft, 1.0e-3, (0.05e-3, 3.0e-3), |t, s| {
            Effect::ToothCrack {
                shaft,
                tooth: t,
                depth_m: s,
            }
        }),
        CandidateKind::Pitting(shaft) => localised(ev, &residual, shaft, 8e-6, (0.2e-6, 40e-6), |t, s| {
            Effect::ToothPitting {
                shaft,
                tooth: t,
                area_m2: s,
            }
        }),
        CandidateKind::Breakage(shaft) => super::breakage::fit_breakage(ev, &residual, shaft, 1e-3, (0.01e-3, 4.4e-3)),
        CandidateKind::Support(shaft) => support(ev, shaft),
        CandidateKind::Friction => friction(ev),
        CandidateKind::Housing => housing(ev, base),
    }
}

/// Two runs at size `reference` and phases 0, π/2; least squares on the lines
/// of `shaft`'s TSA (which hold the mesh harmonics too: what is synchronous
/// with the shaft that carries the effect); a checking run.
#[allow(clippy::too_many_arguments)]
fn two_phase(
    ev: &Evaluator,
    lines: &Lines,
    target: &[Complex64],
    delta: &dyn Fn(&Evaluated) -> Vec<Complex64>,
    shaft: Shaft,
    reference: f64,
    max: f64,
    make: impl Fn(f64, f64) -> Effect,
) -> Result<Evaluated, DiagnoseError> {
    let e0 = ev.run(vec![make(reference, 0.0)])?;
    let e90 = ev.run(vec![make(reference, FRAC_PI_2)])?;
    let (x, _) = lines.solve(target, &[delta(&e0), delta(&e90)], Some(shaft));
    let size = (reference * x[0].hypot(x[1])).clamp(1e-3 * reference, max);
    let phase = x[1].atan2(x[0]);
    let first = ev.run(vec![make(size, phase)])?;
    // One Gauss–Newton step on the size: the checked run's response, scaled.
    let (s, _) = lines.solve(target, &[delta(&first)], Some(shaft));
    let scale = s[0];
    if (scale - 1.0).abs() > 0.03 && scale > 0.0 {
        let second = ev.run(vec![make((size * scale).clamp(1e-3 * reference, max), phase)])?;
        if second.j[1] < first.j[1] {
            return Ok(second);
        }
    }
    Ok(first)
}

/// What a localised fit explains: the order lines, the recording's excess
/// over the base on them, and the response of a run (its lines less the base's).
pub(super) struct Residual<'a> {
    pub(super) lines: &'a Lines,
    pub(super) target: &'a [Complex64],
    pub(super) delta: &'a dyn Fn(&Evaluated) -> Vec<Complex64>,
}

/// Tooth from the shifted tooth-0 response; size by secant on log scale.
fn localised(
    ev: &Evaluator,
    res: &Residual,
    shaft: Shaft,
    reference: f64,
    bounds: (f64, f64),
    make: impl Fn(u32, f64) -> Effect,
) -> Result<Evaluated, DiagnoseError> {
    let Residual { lines, target, delta } = *res;
    let z = ev.base.teeth(shaft)?;
    let e0 = ev.run(vec![make(0, reference)])?;
    if e0.refused() {
        return Ok(e0);
    }
    let d0 = delta(&e0);
    let mut best = (0u32, f64::MIN, 0.0);
    for n in 0..z {
        let shifted: Vec<Complex64> = lines
            .index
            .iter()
            .zip(&d0)
            .map(|(&(_, _, s, k), d)| {
                if s == shaft {
                    d * Complex64::from_polar(1.0, -TAU * (k as f64) * n as f64 / z as f64)
                } else {
                    *d
                }
            })
            .collect();
        let (x, gain) = lines.solve(target, &[shifted], Some(shaft));
        if x[0] > 0.0 && gain > best.1 {
            best = (n, gain, x[0]);
        }
    }
    let (tooth, _, mut a) = best;
    if a <= 0.0 {
        return Ok(e0);
    }
    // Secant on ln(size): response scale a(s) ∝ s^p.
    let (mut s_prev, mut a_prev) = (reference, a);
    let mut p = 1.0;
    let mut size = (reference * a.powf(1.0 / p)).clamp(bounds.0, bounds.1);
    let mut runs: Vec<Evaluated> = Vec::new();
    for _ in 0..4 {
        let e = ev.run(vec![make(tooth, size)])?;
        if e.refused() {
            size = 0.5 * (size + s_prev);
            continue;
        }
        let (x, _) = lines.solve(target, &[delta(&e)], Some(shaft));
        a = x[0];
        runs.push(e);
        if (a - 1.0).abs() < 0.03 || a <= 0.0 {
            break;
        }
        if (size / s_prev).ln().abs() > 1e-6 && a_prev > 0.0 {
            p = ((a_prev / a).ln() / (size / s_prev).ln()).clamp(0.3, 4.0);
        }
        let next = (size * a.powf(1.0 / p)).clamp(bounds.0, bounds.1);
        (s_prev, a_prev) = (size, a);
        if (next / size - 1.0).abs() < 0.01 {
            break;
        }
        size = next;
    }
    Ok(runs.into_iter().min_by(|x, y| x.j[1].total_cmp(&y.j[1])).unwrap_or(e0))
}

/// Tooth friction μ in [0.005, 0.3], fitted with the acquisition delay.
///
/// Friction and the delay are confounded as the housing and the delay are
/// ([`housing`]): the friction force's reversal at the pitch point turns the
/// mesh lines of `acc_y` about as a delay does, so the delay calibrated on
/// the frictionless nominal model absorbs part of the friction's phase. On a
/// noise-free 4 s lumped6 recording at μ = 0.05 (diagnosed by lumped6 itself),
/// the calibration took 4.8e-5 s (1.24 samples, against the half sample the
/// tacho's quantisation gives) and μ was fitted at 0.0275, with a spurious
/// gear support of 1.2e7 N/m after it; at the half-sample delay J_A is least
/// at μ = 0.050. Each μ's run is judged at its best delay (within the
/// calibration's bound, on the order lines: no extra runs); the last run is
/// at the best pair.
fn friction(ev: &Evaluator) -> Result<Evaluated, DiagnoseError> {
    // Ten runs close the bracket to ±4 % of μ (seven left ±18 %).
    golden_log_with_delay(ev, 0.005, 0.3, |mu| Effect::ToothFriction { coefficient: mu })
}

/// Support stiffness k in [k₀/10, 10 k₀], fitted with the acquisition delay.
///
/// A support moves the shaft's lateral mode and so turns the phases of the
/// mesh lines near it, which the delay calibrated on the nominal model (no
/// support change) partly absorbs, as it does a housing's or friction's
/// ([`housing`], [`friction`]). Found on a recording from a model that is not
/// geartwin's (`tools/foreign_rig_a.py`, pinion supports 6e7 N/m, 10 % noise):
/// the calibration took 1.8 samples where that model's other cases take
/// 0.2–0.6, the support fitted behind it at 6.7e7 N/m improved the held-out
/// half by only 19 (fit half 112), and a housing, whose fit re-fits the
/// delay, was kept instead (1.85 kHz, ζ 0.2). Each k's run is judged at its
/// best delay (within the calibration's bound; no extra runs), as friction's;
/// the last run is at the best pair.
fn support(ev: &Evaluator, shaft: Shaft) -> Result<Evaluated, DiagnoseError> {
    let k0 = ev.base.support_stiffness_n_per_m(shaft)?;
    golden_log_with_delay(ev, k0 / 10.0, k0 * 10.0, |k| Effect::SupportStiffness {
        shaft,
        k_n_per_m: k,
    })
}

/// One parameter p in [lo, hi] and the acquisition delay together: ten runs
/// of [`golden_log_by`] scored at each run's best delay ([`at_best_delay`],
/// no extra runs), then the fit-half run at the best pair.
fn golden_log_with_delay(
    ev: &Evaluator,
    lo: f64,
    hi: f64,
    make: impl Fn(f64) -> Effect,
) -> Result<Evaluated, DiagnoseError> {
    let (p, run) = golden_log_by(ev, lo, hi, 10, &make, |e| at_best_delay(ev, &e.sync).0)?;
    let (_, d) = at_best_delay(ev, &run.sync);
    ev.run_with(vec![make(p)], true, Some(ev.base.delay_s + d))
}

/// (J_A, relative delay) of the model picture `s` (run at the base's delay)
/// at its best acquisition delay: the delay relative to the base's, searched
/// over the whole calibration range ([`super::calibrate::delay_bound_s`]) on
/// a grid of a quarter sample (the delay's phase at the top mesh line, 6 kHz,
/// moves 0.37 rad per quarter sample at 25.6 kHz: finer than J's wells).
fn at_best_delay(ev: &Evaluator, s: &SyncSpectra) -> (f64, f64) {
    let bound = super::calibrate::delay_bound_s(ev);
    let tau0 = ev.base.delay_s;
    let range = [-bound - tau0, bound - tau0];
    let d = super::calibrate::fit_delay_between(ev.rec, s, range, 0.25 / ev.sample_rate_hz);
    (delayed_objective(ev.rec, s, Half::A, d).0, d)
}

/// Golden-section search over ln(p) in [lo, hi] with `runs` runs of the score
/// of a run (`score`: J_A, or J_A at the run's best delay), then one run at
/// the vertex of the parabola through the best three points (the golden
/// bracket alone leaves ±0.618^(runs−2) of the log range, ±4 % in k for
/// support stiffness; J is smooth in ln p near its minimum): the best
/// parameter and its run.
fn golden_log_by(
    ev: &Evaluator,
    lo: f64,
    hi: f64,
    runs: usize,
    make: impl Fn(f64) -> Effect,
    score: impl Fn(&Evaluated) -> f64,
) -> Result<(f64, Evaluated), DiagnoseError> {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let run = |x: f64| -> Result<(Evaluated, f64), DiagnoseError> {
        let e = ev.run(vec![make(x.exp())])?;
        let s = score(&e);
        Ok((e, s))
    };
    let (mut a, mut b) = (lo.ln(), hi.ln());
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let mut fc = run(c)?;
    let mut fd = run(d)?;
    let mut seen: Vec<(f64, f64)> = vec![(c, fc.1), (d, fd.1)];
    for _ in 2..runs {
        if fc.1 < fd.1 {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = run(c)?;
            seen.push((c, fc.1));
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = run(d)?;
            seen.push((d, fd.1));
        }
    }
    let best = if fc.1 < fd.1 { (c, fc) } else { (d, fd) };
    seen.retain(|p| p.1.is_finite());
    seen.sort_by(|p, q| p.1.total_cmp(&q.1));
    if let [(x0, y0), (x1, y1), (x2, y2), ..] = seen[..] {
        // Vertex of the parabola through three points (Brent 1973, ch. 5).
        let num = (x1 - x0).powi(2) * (y1 - y2) - (x1 - x2).powi(2) * (y1 - y0);
        let den = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
        if den.abs() > 1e-300 {
            let v = x1 - 0.5 * num / den;
            if v > a.min(x0.min(x1.min(x2))) && v < b.max(x0.max(x1.max(x2))) && v.is_finite() {
                let e = run(v)?;
                if e.1 < best.1 .1 {
                    return Ok((v.exp(), e.0));
                }
            }
        }
    }
    Ok((best.0.exp(), best.1 .0))
}

/// Housing (f, ζ) fitted on the base's order lines together with the
/// acquisition delay, then one checking run at both.
///
/// The delay is re-fitted here because it and a housing resonance inside the
/// band are confounded: below its resonance a housing turns line k by about
/// 2ζ k f_0/f_h, nearly what a delay of ζ/(π f_h) does, so the delay calibrated
/// on the nominal model (which has no housing) absorbs part of the housing's
/// phase, and a housing fitted behind that delay lands elsewhere (the 4.2 kHz,
/// ζ 0.04 concealed case: the calibration took 2.3 samples where the others
/// take 0.6–1.0, and the housing fit went to 6.5 kHz, ζ 0.41). The magnitude
/// of H(f), which no delay has, tells them apart once both are free. The
/// total delay stays within the calibration's bound ([`super::calibrate::delay_bound_s`]).
///
/// The resonance is searched within the compared band only (200 Hz to the
/// clock's `band_hz`): one above it leaves a smooth rise of the top lines by
/// which f and ζ cannot be told apart (the FRF update refuses such data for
/// the same reason), and such a rise is what a model error of the mesh lines
/// looks like too: on the friction case, searched up to 0.45 f_s, the housing
/// was kept beside the friction at 11.45 kHz, ζ 0.56.
fn housing(ev: &Evaluator, base: &Evaluated) -> Result<Evaluated, DiagnoseError> {
    let top_hz = ev.clock.band_hz;
    let tau0 = ev.base.delay_s;
    let filtered = |h: &HousingSensor| -> SyncSpectra {
        let mut s = base.sync.clone();
        for set in &mut s.sets {
            for (si, shaft) in set.iter_mut().enumerate() {
                let f0 = base.sync.shaft_hz[si];
                for part in shaft.iter_mut() {
                    for (k, c) in part.coef.iter_mut().enumerate() {
                        *c *= transfer(h, k as f64 * f0);
                    }
                }
            }
        }
        s
    };
    // (J_A, relative delay) at (f, ζ), the delay at its best for them.
    let score = |f: f64, z: f64| -> (f64, f64) {
        let h = HousingSensor {
            frequency_hz: f,
            damping_ratio: z,
        };
        at_best_delay(ev, &filtered(&h))
    };
    let mut best = (f64::INFINITY, 1000.0, 0.05, 0.0);
    let zetas = [0.01, 0.02, 0.035, 0.05, 0.08, 0.12, 0.2, 0.35];
    for i in 0..=60 {
        let f = 200.0 * (top_hz / 200.0).powf(i as f64 / 60.0);
        for &z in &zetas {
            let (j, d) = score(f, z);
            if j < best.0 {
                best = (j, f, z, d);
            }
        }
    }
    // Refine on a finer grid about the best point.
    let (_, f0, z0, _) = best;
    for i in -10..=10 {
        let f = f0 * 1.006f64.powi(i);
        for m in -6..=6 {
            let z = z0 * 1.08f64.powi(m);
            if f <= top_hz {
                let (j, d) = score(f, z);
                if j < best.0 {
                    best = (j, f, z, d);
                }
            }
        }
    }
    ev.run_with(
        vec![Effect::HousingFlexibility {
            frequency_hz: best.1,
            damping_ratio: best.2,
        }],
        true,
        Some(tau0 + best.3),
    )
}

/// H(i 2π f) of the housing sensor (see `lumped::housing_sensor`).
fn transfer(h: &HousingSensor, f: f64) -> Complex64 {
    let r = f / h.frequency_hz;
    let num = Complex64::new(1.0, 2.0 * h.damping_ratio * r);
    let den = Complex64::new(1.0 - r * r, 2.0 * h.damping_ratio * r);
    num / den
}
