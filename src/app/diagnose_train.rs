//! `geartwin diagnose SCENE RECORDING --calibration CAL.json`: the diagnosis of
//! a gear train without a tacho against its updated healthy model
//! (`diagnose::train_fit`), written as report.json, before.csv, after.csv,
//! levels.png and report.html into DIR.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde_json::{json, Value};

use super::diagnose::DiagnoseArgs;
use crate::diagnose::train_diagnose::{self, BreakageCandidate, ShaftExcess, TrainDiagnosis};
use crate::diagnose::train_fit::TrainCalibration;
use crate::plot::{stacked_panels, Panel, Series};
use crate::record::Recording;
use crate::{record, scene};

/// Reads the calibration file `update` wrote.
pub fn read_calibration(path: &Path) -> Result<TrainCalibration> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let v: Value = serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
    let cal = v.get("calibration").cloned().with_context(|| {
        format!(
            "{}: no \"calibration\" object (expected the NAME.calibration.json that `geartwin update SCENE RECORDING --out NAME.urdf` writes)",
            path.display()
        )
    })?;
    serde_json::from_value(cal).with_context(|| format!("{}: the \"calibration\" object is malformed", path.display()))
}

/// Runs the command; returns the text to print.
pub fn run(args: &DiagnoseArgs, calibration: &Path) -> Result<String> {
    let rig = scene::load(&args.scene)?;
    let rec = record::read(&args.recording).with_context(|| format!("cannot read {}", args.recording.display()))?;
    let cal = read_calibration(calibration)?;
    let started = std::time::Instant::now();
    let progress = |m: &str| eprintln!("diagnose: {m}");
    let d = train_diagnose::diagnose(&rig, &rec, &cal, args.all_candidates, &progress).with_context(|| {
        format!(
            "diagnosing {} against {} and {}",
            args.recording.display(),
            args.scene.display(),
            calibration.display()
        )
    })?;
    let written =
        write(&d, &cal, &rec, &args.out).with_context(|| format!("cannot write into {}", args.out.display()))?;
    let mut out = String::new();
    let verdict = if d.findings.iter().any(|(_, c)| *c >= 0.5) {
        "missing physics"
    } else {
        "no significant mismatch"
    };
    let _ = writeln!(
        out,
        "{verdict}: {} located shaft level(s), {} finding(s); shaft-level fit {:.2} -> {:.2} dB RMS; mesh lines {:.2} dB RMS; {:.1} s",
        d.located.len(),
        d.findings.len(),
        d.level_fit_db[0],
        d.level_fit_db[1],
        d.mesh_fit_db,
        started.elapsed().as_secs_f64()
    );
    for e in d.excess.iter().take(4) {
        let _ = writeln!(out, "  {}", excess_sentence(e));
    }
    for (f, c) in &d.findings {
        let _ = writeln!(out, "  {}", finding_sentence(f, *c));
    }
    for p in written {
        let _ = writeln!(out, "wrote {}", p.display());
    }
    Ok(out)
}

fn excess_sentence(e: &ShaftExcess) -> String {
    format!(
        "{}: the lines of {} stand {:+.1} dB against the healthy baseline ({:.1} dB re the mesh lines, baseline {:.1} dB, tolerance {:.1} dB; {:.1} σ of the noise)",
        e.channel, e.shaft, e.excess_db, e.level_db, e.baseline_db, e.tolerance_db, e.z
    )
}

fn finding_sentence(f: &BreakageCandidate, confidence: f64) -> String {
    format!(
        "tooth_breakage on {} ({}): {:.2} mm lost from the tip; the held-out χ² of the shaft levels falls from {:.1} to {:.1} (confidence {:.2})",
        f.gear,
        f.shaft,
        f.height_lost_m * 1e3,
        f.held_out_chi2[0],
        f.held_out_chi2[1],
        confidence
    )
}

fn report_json(d: &TrainDiagnosis, cal: &TrainCalibration) -> Value {
    let hz = d.track.input_hz;
    let band = |shaft: &str| -> [f64; 2] {
        let o = d
            .layout
            .shafts
            .iter()
            .find(|s| s.link == shaft)
            .map_or(1.0, |s| s.order);
        [o * hz, crate::diagnose::train_fit::MAX_ORDER * hz]
    };
    let missing = d.findings.iter().any(|(_, c)| *c >= 0.5);
    json!({
        "verdict": if missing { "missing_physics" } else { "no_significant_mismatch" },
        "mismatches": d.located.iter().map(|e| json!({
            "channel": e.channel, "band_hz": band(&e.shaft), "orders": [], "shaft": e.shaft, "tooth": null,
            "excess_db": e.excess_db, "z": e.z, "description": excess_sentence(e),
        })).collect::<Vec<_>>(),
        "findings": d.findings.iter().map(|(f, c)| json!({
            "effect": "tooth_breakage", "confidence": c,
            "parameters": {"shaft": f.shaft, "gear": f.gear, "tooth": null, "height_lost_mm": f.height_lost_m * 1e3},
            "evidence": finding_sentence(f, *c),
            "fit_before": f.held_out_chi2[0], "fit_after": f.held_out_chi2[1],
        })).collect::<Vec<_>>(),
        "calibration": [
            {"parameter": "stiffness_scale", "nominal": 1.0, "fitted": cal.stiffness_scale},
            {"parameter": "mesh_damping_ratio", "nominal": null, "fitted": cal.mesh_damping_ratio},
            {"parameter": "support_scale", "nominal": 1.0, "fitted": cal.support_scale},
        ],
        "fit": {"metric": "shaft-level error over channels and shafts, dB RMS", "before": d.level_fit_db[0], "after": d.level_fit_db[1],
                "mesh_lines_db_rms": d.mesh_fit_db},
        "shaft_levels": d.excess,
        "candidates": d.candidates,
        "sensitivity": d.sensitivity,
        "speed": {"input_hz": hz, "tracked_on": d.track.channel, "sample_rate_if_nominal_speed_hz": d.track.rate_if_nominal_hz},
        "note": "no tacho: teeth are not numbered (the tracked angle's origin is not a mark on the shaft)",
    })
}

fn csv(rec: &Recording, sig: &[(String, Vec<f64>)]) -> String {
    let cols: Vec<(&str, &[f64])> = rec
        .channels
        .iter()
        .filter_map(|c| {
            sig.iter()
                .find(|(n, _)| n == &c.name)
                .map(|(n, x)| (n.as_str(), x.as_slice()))
        })
        .collect();
    crate::diagnose::report::columns_csv(rec, &cols)
}

fn plot_levels(d: &TrainDiagnosis, path: &Path) -> Result<()> {
    let shafts: Vec<&str> = d.layout.shafts.iter().map(|s| s.link.as_str()).collect();
    let mut channels: Vec<&str> = d.excess.iter().map(|e| e.channel.as_str()).collect();
    channels.sort();
    channels.dedup();
    let data: Vec<Vec<Vec<(f64, f64)>>> = channels
        .iter()
        .map(|ch| {
            ["recording", "baseline"]
                .iter()
                .map(|which| {
                    shafts
                        .iter()
                        .enumerate()
                        .filter_map(|(i, s)| {
                            d.excess.iter().find(|e| &e.channel == ch && e.shaft == *s).map(|e| {
                                (
                                    i as f64,
                                    if *which == "recording" {
                                        e.level_db
                                    } else {
                                        e.baseline_db
                                    },
                                )
                            })
                        })
                        .collect()
                })
                .collect()
        })
        .collect();
    let panels: Vec<Panel> = channels
        .iter()
        .zip(&data)
        .map(|(ch, series)| Panel {
            title: format!("{ch}: shaft lines re mesh lines, dB (x: {})", shafts.join(", ")),
            x_label: "shaft".into(),
            y_label: "dB".into(),
            series: vec![
                Series {
                    label: "recording".into(),
                    points: &series[0],
                    colour: 0,
                },
                Series {
                    label: "healthy baseline".into(),
                    points: &series[1],
                    colour: 1,
                },
            ],
        })
        .collect();
    stacked_panels(path, 900, 240 * panels.len() as u32, &panels).map_err(|e| anyhow::anyhow!("{e}"))
}

fn html(d: &TrainDiagnosis, cal: &TrainCalibration) -> String {
    let esc = |t: &str| t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    let mut s = String::from("<!doctype html><meta charset=utf-8><title>geartwin diagnosis</title><body style=\"font-family:sans-serif;max-width:60em\">");
    let _ = write!(
        s,
        "<h1>Diagnosis against the updated healthy model</h1><p>Input shaft {:.3} Hz, tracked on the first mesh line of {} (no tacho; the nominal speed would put the sample rate at {:.0} Hz). Calibration fitted on {}: mesh stiffness ×{}, bearing stiffness ×{}, mesh damping ratio {}. Mesh lines: {:.2} dB RMS from the updated model.</p>",
        d.track.input_hz,
        esc(&d.track.channel),
        d.track.rate_if_nominal_hz,
        esc(&cal.fitted_on),
        cal.stiffness_scale,
        cal.support_scale,
        cal.mesh_damping_ratio,
        d.mesh_fit_db
    );
    s.push_str("<h2>Where the recording differs</h2><ul>");
    if d.located.is_empty() {
        let _ = write!(
            s,
            "<li>No shaft's lines stand above the healthy baseline by their tolerance (at least {} dB, twice the baseline's spread) and {} σ of the noise in any channel.</li>",
            train_diagnose::LOCATE_EXCESS_DB,
            train_diagnose::LOCATE_Z
        );
    }
    for e in &d.located {
        let _ = write!(s, "<li>{}</li>", esc(&excess_sentence(e)));
    }
    s.push_str("</ul><h2>Findings</h2><ul>");
    if d.findings.is_empty() {
        s.push_str("<li>None kept.</li>");
    }
    for (f, c) in &d.findings {
        let _ = write!(s, "<li>{}</li>", esc(&finding_sentence(f, *c)));
    }
    let _ = write!(
        s,
        "</ul><p>Shaft-level fit: {:.2} → {:.2} dB RMS.</p><h2>Every shaft in every channel</h2><ul>",
        d.level_fit_db[0], d.level_fit_db[1]
    );
    for e in &d.excess {
        let _ = write!(s, "<li>{}</li>", esc(&excess_sentence(e)));
    }
    s.push_str("</ul><img src=\"levels.png\" alt=\"shaft levels\"></body>");
    s
}

/// Writes report.json, before.csv, after.csv, levels.png and report.html into `dir`.
pub fn write(d: &TrainDiagnosis, cal: &TrainCalibration, rec: &Recording, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut written = Vec::new();
    for (name, text) in [
        ("report.json", serde_json::to_string_pretty(&report_json(d, cal))?),
        ("before.csv", csv(rec, &d.signals[0])),
        ("after.csv", csv(rec, &d.signals[1])),
    ] {
        let p = dir.join(name);
        crate::atomic::write_atomic(&p, text.as_bytes())?;
        written.push(p);
    }
    let p = dir.join("levels.png");
    plot_levels(d, &p)?;
    written.push(p);
    let p = dir.join("report.html");
    crate::atomic::write_atomic(&p, html(d, cal).as_bytes())?;
    written.push(p);
    Ok(written)
}
