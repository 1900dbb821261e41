//! Helpers of the seed-signature tests (`tests/ref_seed_signatures.rs`): scene
//! variants written as text, rig runs sampled synchronously with the pinion,
//! sideband energies, and a recorder of generalised accelerations.
#![allow(dead_code)]

use std::f64::consts::TAU;
use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};

use geartwin::lumped::{simulate, static_equilibrium, Lumped6, LumpedModel, SimOptions, StaticOptions};
use geartwin::scene::{self, Rig};
use geartwin::signal::resample::decimate;
use geartwin::signal::sideband::sidebands;
use geartwin::signal::spectrum::{amplitude_spectrum, Spectrum, Window};
use geartwin::solve::{Dopri5, Dopri5Options, Integrator};
use geartwin::stiffness::TvmsOptions;

/// Path of a shipped scene, e.g. `scene_path("rig_a.urdf")`.
pub fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name)
}

/// Text of a shipped scene.
pub fn scene_text(name: &str) -> String {
    std::fs::read_to_string(scene_path(name)).unwrap()
}

/// Loads a scene variant; `name` is the shipped scene it was made from (the
/// folder of relative paths and the name in messages).
pub fn load_variant(text: &str, name: &str) -> Rig {
    scene::load_str(text, &scene_path(name)).unwrap()
}

/// `text` with `fault_xml` (one or more `<fault>` elements) inserted before its `<drive>`.
pub fn with_fault(text: &str, fault_xml: &str) -> String {
    assert!(text.contains("<drive"), "the scene has a <drive>");
    text.replacen("<drive", &format!("{fault_xml}\n    <drive"), 1)
}

/// `text` without its `<fault>…</fault>` elements.
pub fn without_faults(text: &str) -> String {
    let mut out = text.to_string();
    while let Some(start) = out.find("<fault") {
        let end = start + out[start..].find("</fault>").expect("a closed <fault>") + "</fault>".len();
        out.replace_range(start..end, "");
    }
    out
}

/// `text` with `from` replaced by `to`, which must occur exactly once.
pub fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "`{from}` once in the scene");
    text.replacen(from, to, 1)
}

/// A uniform root crack on one tooth (seed 000 §2.2), depth in mm, angle 45°.
pub fn crack_fault(gear: &str, tooth: u32, depth_mm: f64) -> String {
    format!(r#"<fault gear="{gear}" tooth="{tooth}"><crack depth="{depth_mm} mm" angle="45 deg"/></fault>"#)
}

/// Rig A's drive with input torque `torque_nm` and the balancing load torque
/// `torque_nm · 84/23` (the sheet's 40 and 146.09 N·m replaced).
pub fn rig_a_at_torque(text: &str, torque_nm: f64) -> String {
    let t = replace_once(text, r#"torque="40 N*m""#, &format!(r#"torque="{torque_nm} N*m""#));
    replace_once(
        &t,
        r#"load_torque="146.09 N*m""#,
        &format!(r#"load_torque="{} N*m""#, torque_nm * 84.0 / 23.0),
    )
}

/// Samples per pinion revolution of [`run_synchronous`]: 40 per mesh period of
/// a 23-tooth pinion, so every mesh period is sampled at the same phases.
pub const SAMPLES_PER_REV: usize = 920;

/// Oversampling before the anti-aliasing decimation (as `geartwin simulate`).
pub const OVERSAMPLE: usize = 8;

/// A 6-DOF run of a rig, sampled at [`SAMPLES_PER_REV`] per pinion revolution.
#[derive(Debug, Clone)]
pub struct SyncRun {
    /// Pinion-centre acceleration along the LOA, m/s² (anti-aliased).
    pub acc_y: Vec<f64>,
    /// Flank approach δ, m (anti-aliased).
    pub dte: Vec<f64>,
    /// Output sample rate, Hz (`SAMPLES_PER_REV` × the shaft rate).
    pub sample_rate_hz: f64,
    /// Pinion shaft rate, Hz.
    pub shaft_hz: f64,
}

/// Runs the 6-DOF model of `rig`'s mesh `main` for `revolutions + 2` pinion
/// revolutions (after 0.1 s of settling) at `OVERSAMPLE` × the output rate,
/// decimates, and keeps the `revolutions` between the first and the last (the
/// decimation filter's mirrored ends). Sample k then sits at pinion angle
/// 2π (k / SAMPLES_PER_REV + 1): whole revolutions from the tacho's angle 0.
pub fn run_synchronous(rig: &Rig, revolutions: usize) -> SyncRun {
    let mut model = Lumped6::from_rig(rig, "main", &TvmsOptions::default()).unwrap();
    // The seeds' models: conjugate contact only (no extended contact).
    model.mesh.set_corner_contact(false);
    let shaft_hz = model.params.operating.pinion_speed_rad_s / TAU;
    let sample_rate_hz = SAMPLES_PER_REV as f64 * shaft_hz;
    let mut o = SimOptions::new((revolutions + 2) as f64 / shaft_hz, sample_rate_hz * OVERSAMPLE as f64);
    o.settle_s = 0.1;
    let sim = simulate(&model, &o).unwrap();
    let keep = |name: &str| -> Vec<f64> {
        let x = decimate(sim.channel(name).unwrap(), OVERSAMPLE).unwrap();
        x[SAMPLES_PER_REV..SAMPLES_PER_REV * (revolutions + 1)].to_vec()
    };
    SyncRun {
        acc_y: keep("acc_y"),
        dte: keep("dte"),
        sample_rate_hz,
        shaft_hz,
    }
}

/// Amplitude spectrum of a record of whole revolutions (rectangular window:
/// every shaft-periodic component falls on a bin).
pub fn whole_period_spectrum(x: &[f64], sample_rate_hz: f64) -> Spectrum {
    amplitude_spectrum(x, sample_rate_hz, Window::Rectangular).unwrap()
}

/// Σ over mesh harmonics h in `harmonics` and j = 1..=`count` of the squared
/// amplitudes at h·f_m ± j·`spacing_hz` (the sideband energy, signal unit²),
/// each read at its nearest bin.
pub fn sideband_energy(
    s: &Spectrum,
    mesh_hz: f64,
    spacing_hz: f64,
    harmonics: RangeInclusive<usize>,
    count: usize,
) -> f64 {
    harmonics
        .map(|h| {
            let sb = sidebands(s, h as f64 * mesh_hz, spacing_hz, count, 0.0);
            sb.lower.iter().chain(&sb.upper).map(|a| a * a).sum::<f64>()
        })
        .sum()
}

/// Σ of the squared amplitudes of the mesh harmonics h in `harmonics`.
pub fn mesh_line_energy(s: &Spectrum, mesh_hz: f64, harmonics: RangeInclusive<usize>) -> f64 {
    harmonics
        .map(|h| s.amplitude_near(h as f64 * mesh_hz, 0.0).powi(2))
        .sum()
}

/// Index of the largest |x|.
pub fn argmax_abs(x: &[f64]) -> usize {
    (0..x.len()).max_by(|&a, &b| x[a].abs().total_cmp(&x[b].abs())).unwrap()
}

/// Element-wise a − b.
pub fn minus(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

/// Runs `model` from its static equilibrium at t = −`settle_s` and records the
/// accelerations q̈ of the coordinates named in `coordinates` (the model's
/// `dof_names`) at t_k = k / `sample_rate_hz` over `duration_s`; one vector
/// per coordinate. For what `simulate`'s recording leaves out (tilts).
pub fn record_accelerations<M: LumpedModel>(
    model: &M,
    coordinates: &[&str],
    settle_s: f64,
    duration_s: f64,
    sample_rate_hz: f64,
) -> Vec<Vec<f64>> {
    let names = model.dof_names();
    let n = names.len();
    let index: Vec<usize> = coordinates
        .iter()
        .map(|c| {
            names
                .iter()
                .position(|d| d == c)
                .unwrap_or_else(|| panic!("no coordinate {c}"))
        })
        .collect();
    let mut y = static_equilibrium(model, &StaticOptions::default()).unwrap().state;
    let mut solver = Dopri5::new(
        model.dim(),
        Dopri5Options {
            rtol: 1e-6,
            atol: 1e-12,
            ..Dopri5Options::default()
        },
    );
    solver.advance(model, -settle_s, 0.0, &mut y).unwrap();
    let samples = (duration_s * sample_rate_hz).round() as usize;
    let mut out = vec![Vec::with_capacity(samples); index.len()];
    let mut dy = vec![0.0; model.dim()];
    solver
        .sample(model, 0.0, &mut y, sample_rate_hz, samples, &mut |_, t, state| {
            model.rhs(t, state, &mut dy);
            for (o, &i) in out.iter_mut().zip(&index) {
                o.push(dy[n + i]);
            }
        })
        .unwrap();
    out
}
