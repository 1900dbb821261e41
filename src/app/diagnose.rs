//! `geartwin diagnose SCENE RECORDING [--out DIR] [--model …]`: finds, models
//! and fits the physics the scene's nominal model lacks (`crate::diagnose`),
//! and writes report.json, before.csv, after.csv and report.html into DIR.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::app::simulate::ModelKind;
use crate::diagnose::{self, report, DiagnoseOptions};
use crate::{record, scene};

/// Arguments of `geartwin diagnose`.
#[derive(Debug, Clone)]
pub struct DiagnoseArgs {
    /// The scene file (the nominal model).
    pub scene: PathBuf,
    /// The recording (CSV or CSV.gz with its JSON sidecar).
    pub recording: PathBuf,
    /// Output folder.
    pub out: PathBuf,
    /// The model that diagnoses.
    pub model: ModelKind,
    /// Mesh of the scene (default: its first).
    pub mesh: Option<String>,
    /// Skip the calibration of stiffness scale and damping.
    pub no_calibration: bool,
    /// Fit every catalogue effect in the first round (null distribution of the gains).
    pub all_candidates: bool,
    /// A gear train's calibration and healthy baseline (`update SCENE RECORDING` writes it):
    /// diagnose in the order domain without a tacho (`diagnose::train_fit`).
    pub calibration: Option<PathBuf>,
}

/// Runs the command; returns the text to print.
pub fn run(args: &DiagnoseArgs) -> Result<String> {
    if let Some(cal) = &args.calibration {
        return super::diagnose_train::run(args, cal);
    }
    let rig = scene::load(&args.scene)?;
    if rig.meshes().len() > 1 && args.mesh.is_none() {
        anyhow::bail!(
            "{} has {} meshes: a gear train diagnoses against its updated healthy model; run `geartwin update {} \
             HEALTHY_RECORDING --out updated.urdf`, then `geartwin diagnose updated.urdf {} --calibration \
             updated.calibration.json` (or choose one pair with --mesh)",
            args.scene.display(),
            rig.meshes().len(),
            args.scene.display(),
            args.recording.display()
        );
    }
    let rec = record::read(&args.recording).with_context(|| format!("cannot read {}", args.recording.display()))?;
    let opts = DiagnoseOptions {
        model: args.model,
        mesh: args.mesh.clone(),
        calibrate: !args.no_calibration,
        all_candidates: args.all_candidates,
        ..DiagnoseOptions::default()
    };
    // Drawn on stderr only when it is a terminal: quiet when piped.
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{spinner} diagnose: {msg} [{elapsed}]")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.enable_steady_tick(Duration::from_millis(120));
    let started = std::time::Instant::now();
    let progress = |m: &str| bar.set_message(m.to_string());
    let d = diagnose::diagnose(&rig, &rec, &opts, &progress).with_context(|| {
        format!(
            "diagnosing {} against {}",
            args.recording.display(),
            args.scene.display()
        )
    })?;
    bar.set_message("writing the report");
    let written =
        report::write(&d, &rec, &args.out).with_context(|| format!("cannot write into {}", args.out.display()))?;
    bar.finish_and_clear();
    let mut out = String::new();
    let verdict = if d.missing_physics() {
        "missing physics"
    } else {
        "no significant mismatch"
    };
    let _ = writeln!(
        out,
        "{verdict}: {} finding(s); fit ({}) {:.3} -> {:.3}; {:.1} s",
        d.findings.len(),
        report::METRIC,
        d.fit[0],
        d.fit[1],
        started.elapsed().as_secs_f64()
    );
    if diagnose::profile::enabled() {
        let _ = writeln!(out, "profile: {}", diagnose::profile::summary());
    }
    for f in &d.findings {
        let _ = writeln!(out, "  {}", report::finding_sentence(f));
    }
    for c in &d.calibration {
        let _ = writeln!(
            out,
            "  calibration {}: {:.4e} -> {:.4e}",
            c.parameter, c.nominal, c.fitted
        );
        if let Some(e) = &c.scene_element {
            let _ = writeln!(out, "    To keep it in the rig's scene: {e}");
        }
    }
    for p in written {
        let _ = writeln!(out, "wrote {}", p.display());
    }
    Ok(out)
}
