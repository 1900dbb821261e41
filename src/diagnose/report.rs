//! The diagnosis as files: `report.json` (issue 5's schema), `before.csv` and
//! `after.csv` (the nominal and the final model at the recording's sample
//! times, the recording's columns), `report.html` with its PNG plots. Every
//! file is written atomically (DESIGN.md contract 5).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use super::effects::Shaft;
use super::locate::{describe, Mismatch};
use super::model::SimSignals;
use super::sync::{Half, SyncSpectra};
use super::{Diagnosis, Finding};
use crate::plot::{stacked_panels, Panel, Series};
use crate::record::Recording;

/// Name of the reported metric.
pub const METRIC: &str = "order_line_chi2_excess";

fn mismatch_json(m: &Mismatch) -> Value {
    json!({
        "channel": m.channel,
        "band_hz": m.band_hz,
        "orders": m.orders,
        "shaft": m.shaft.name(),
        "tooth": m.tooth,
        "excess_db": m.excess_db,
        "description": describe(m),
    })
}

fn finding_json(f: &Finding) -> Value {
    json!({
        "effect": f.effect.name(),
        "confidence": f.confidence,
        "parameters": f.effect.parameters(),
        "evidence": f.evidence,
        "fit_before": f.fit_before,
        "fit_after": f.fit_after,
        "held_out_gain": f.held_out_gain,
        "scene_element": f.scene_element,
        "alternatives": f.alternatives.iter().map(|a| json!({
            "effect": a.effect.name(),
            "parameters": a.effect.parameters(),
            "held_out_gain": a.held_out_gain,
            "scene_element": a.scene_element,
        })).collect::<Vec<_>>(),
    })
}

/// report.json's content.
pub fn report_json(d: &Diagnosis) -> Value {
    json!({
        "verdict": if d.missing_physics() { "missing_physics" } else { "no_significant_mismatch" },
        "mismatches": d.mismatches.iter().map(mismatch_json).collect::<Vec<_>>(),
        "findings": d.findings.iter().map(finding_json).collect::<Vec<_>>(),
        "calibration": d.calibration.iter().map(|c| json!({
            "parameter": c.parameter, "nominal": c.nominal, "fitted": c.fitted, "bounds": c.bounds,
            "scene_element": c.scene_element,
        })).collect::<Vec<_>>(),
        "fit": {"metric": METRIC, "before": d.fit[0], "after": d.fit[1], "before_calibration": d.fit_uncalibrated},
        "candidates": d.candidates.iter().map(|c| json!({
            "round": c.round, "effect": c.kind,
            "parameters": c.effect.as_ref().map(|e| e.parameters()),
            "fit_gain": c.fit_gain, "held_out_gain": c.held_out_gain,
        })).collect::<Vec<_>>(),
    })
}

/// `v` to five significant digits: fixed point from 1e-3 to 1e6, else
/// scientific (an unbalance of 2e-5 kg·m is not "0.0000").
fn significant(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-3..1e6).contains(&a) || !a.is_finite() {
        let decimals = if a == 0.0 || !a.is_finite() {
            4
        } else {
            (4 - a.log10().floor() as i32).clamp(0, 7) as usize
        };
        format!("{v:.decimals$}")
    } else {
        format!("{v:.4e}")
    }
}

/// One sentence per finding, with the numbers.
pub fn finding_sentence(f: &Finding) -> String {
    let params: Vec<String> = f
        .effect
        .parameters()
        .iter()
        .map(|(k, v)| match v {
            Value::Number(n) => format!("{k} = {}", significant(n.as_f64().unwrap_or(f64::NAN))),
            other => format!("{k} = {}", other.to_string().trim_matches('"')),
        })
        .collect();
    let alternatives: Vec<String> = f
        .alternatives
        .iter()
        .map(|a| {
            format!(
                "{} with {} (held-out gain {:.0})",
                a.effect.name(),
                a.effect
                    .parameters()
                    .iter()
                    .map(|(k, v)| format!("{k} = {v}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                a.held_out_gain
            )
        })
        .collect();
    let tie = if alternatives.is_empty() {
        String::new()
    } else {
        format!(
            " The recording explains about as well, within the keep threshold, {}: it does not tell them from this finding.",
            alternatives.join("; or ")
        )
    };
    let scene = f
        .scene_element
        .as_ref()
        .map_or(String::new(), |e| format!(" To keep it in the rig's scene: {e}"));
    format!(
        "The model lacks {}: with {} the order-line chi-square excess falls from {:.3} to {:.3}, and the held-out half improves by {:.0} (confidence {:.2}). Evidence: {}.{tie}{scene}",
        f.effect.name(),
        params.join(", "),
        f.fit_before,
        f.fit_after,
        f.held_out_gain,
        f.confidence,
        f.evidence
    )
}

/// A model's signals in the recording's columns (time, then the recording's
/// channels in order; those the model lacks are left out).
/// The model's signals in the recording's columns and units (the model's
/// m/s² turned back into each channel's unit: a recording in g gets its
/// before and after in g).
fn csv(rec: &Recording, sim: &SimSignals) -> String {
    let mut owned: Vec<(&str, Vec<f64>)> = Vec::new();
    for c in &rec.channels {
        if c.meta.is_tacho() {
            owned.push((c.name.as_str(), sim.tacho.clone()));
        } else if let Some(x) = sim.channel(&c.name) {
            let per = super::acceleration_unit_si(c.meta.unit.as_deref()).unwrap_or(1.0);
            owned.push((c.name.as_str(), x.iter().map(|v| v / per).collect()));
        }
    }
    let cols: Vec<(&str, &[f64])> = owned.iter().map(|(n, x)| (*n, x.as_slice())).collect();
    columns_csv(rec, &cols)
}

/// CSV of `cols` at the recording's sample times: a `time_s` column, then one
/// column per (name, samples), missing samples as 0.
pub fn columns_csv(rec: &Recording, cols: &[(&str, &[f64])]) -> String {
    let mut s = String::from("time_s");
    for (n, _) in cols {
        s.push(',');
        s.push_str(n);
    }
    s.push('\n');
    for k in 0..rec.len() {
        let _ = write!(s, "{:e}", rec.time_s(k));
        for (_, x) in cols {
            let _ = write!(s, ",{:e}", x.get(k).copied().unwrap_or(0.0));
        }
        s.push('\n');
    }
    s
}

fn db(x: f64) -> f64 {
    20.0 * x.max(1e-12).log10()
}

/// Plots of channel `ci`: order spectra of the pinion and gear TSA and the
/// pinion TSA waveform, recording vs nominal vs final.
fn plot_channel(d: &Diagnosis, ci: usize, path: &Path) -> Result<(), crate::plot::PlotError> {
    let name = &d.channels[ci];
    let pick = |s: &SyncSpectra| s.channels.iter().position(|c| c == name);
    let sets = [&d.recording, &d.models[0], &d.models[1]];
    let labels = ["recording", "nominal model", "updated model"];
    let mut data: Vec<Vec<Vec<(f64, f64)>>> = Vec::new();
    for shaft in Shaft::BOTH {
        let si = if shaft == Shaft::Pinion { 0 } else { 1 };
        data.push(
            sets.iter()
                .map(|s| {
                    pick(s).map_or(Vec::new(), |i| {
                        let set = s.set(i, shaft, Half::All);
                        set.coef
                            .iter()
                            .enumerate()
                            .skip(1)
                            .map(|(k, c)| (k as f64 * s.shaft_hz[si], db(c.norm())))
                            .collect()
                    })
                })
                .collect(),
        );
    }
    data.push(
        sets.iter()
            .map(|s| {
                pick(s).map_or(Vec::new(), |i| {
                    let a = &s.set(i, Shaft::Pinion, Half::All).average;
                    a.iter()
                        .enumerate()
                        .map(|(j, v)| (360.0 * j as f64 / a.len() as f64, *v))
                        .collect()
                })
            })
            .collect(),
    );
    let series = |i: usize| -> Vec<Series> {
        data[i]
            .iter()
            .enumerate()
            .map(|(c, p)| Series {
                label: labels[c].into(),
                points: p,
                colour: c,
            })
            .collect()
    };
    let panels = [
        Panel {
            title: format!("`{name}`: pinion TSA order lines"),
            x_label: "frequency at the mean speed (Hz)".into(),
            y_label: "dB re 1".into(),
            series: series(0),
        },
        Panel {
            title: format!("`{name}`: gear TSA order lines"),
            x_label: "frequency at the mean speed (Hz)".into(),
            y_label: "dB re 1".into(),
            series: series(1),
        },
        Panel {
            title: format!("`{name}`: pinion TSA (tooth k at 360 k / z deg)"),
            x_label: "pinion angle (deg)".into(),
            y_label: "signal".into(),
            series: series(2),
        },
    ];
    stacked_panels(path, 1200, 1200, &panels)
}

fn html(d: &Diagnosis, plots: &[String]) -> String {
    let mut s = String::from(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>geartwin diagnose</title>\
         <style>body{font-family:sans-serif;max-width:70em;margin:auto}td,th{padding:0 1em}</style></head><body>\n",
    );
    let verdict = if d.missing_physics() {
        "missing physics"
    } else {
        "no significant mismatch"
    };
    let _ = writeln!(s, "<h1>Diagnosis: {verdict}</h1>");
    let _ = writeln!(
        s,
        "<p>Fit ({METRIC}: J/n − 1, the chi-square of the TSA order lines of every channel against each line's noise and the model tolerance, per line, less the 1 that noise alone gives): calibrated nominal model {:.3}, updated model {:.3} (before calibration {:.3}).</p>",
        d.fit[0], d.fit[1], d.fit_uncalibrated
    );
    let _ = writeln!(s, "<h2>Findings</h2>");
    if d.findings.is_empty() {
        let _ = writeln!(
            s,
            "<p>None: no catalogue effect improves the held-out half of the recording.</p>"
        );
    }
    for f in &d.findings {
        let _ = writeln!(s, "<p>{}</p>", escape(&finding_sentence(f)));
    }
    let _ = writeln!(s, "<h2>Calibration</h2>");
    if d.calibration.is_empty() {
        let _ = writeln!(s, "<p>The nominal values were kept.</p>");
    }
    for c in &d.calibration {
        let _ = writeln!(
            s,
            "<p>{}: nominal {:.4e}, fitted {:.4e} (bounds {:.3e}–{:.3e}).{}</p>",
            c.parameter,
            c.nominal,
            c.fitted,
            c.bounds[0],
            c.bounds[1],
            c.scene_element.as_ref().map_or(String::new(), |e| format!(
                " To keep it in the rig's scene: <code>{}</code>",
                escape(e)
            ))
        );
    }
    let _ = writeln!(s, "<h2>Located mismatches of the nominal model</h2><ul>");
    for m in &d.mismatches {
        let _ = writeln!(s, "<li>{}</li>", escape(&describe(m)));
    }
    let _ = writeln!(s, "</ul><h2>Plots</h2>");
    for p in plots {
        let _ = writeln!(s, "<p><img src=\"{p}\" width=\"100%\"></p>");
    }
    s.push_str("</body></html>\n");
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Writes report.json, before.csv, after.csv, the plots and report.html into `dir`.
pub fn write(d: &Diagnosis, rec: &Recording, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut written = Vec::new();
    let json_text = serde_json::to_string_pretty(&report_json(d)).map_err(std::io::Error::other)?;
    for (name, text) in [
        ("report.json", json_text),
        ("before.csv", csv(rec, &d.signals[0])),
        ("after.csv", csv(rec, &d.signals[1])),
    ] {
        let p = dir.join(name);
        crate::atomic::write_atomic(&p, text.as_bytes())?;
        written.push(p);
    }
    let mut plots = Vec::new();
    for ci in 0..d.channels.len() {
        let name = format!("tsa_{}.png", d.channels[ci]);
        let p = dir.join(&name);
        plot_channel(d, ci, &p).map_err(|e| std::io::Error::other(e.to_string()))?;
        plots.push(name);
        written.push(p);
    }
    let p = dir.join("report.html");
    crate::atomic::write_atomic(&p, html(d, &plots).as_bytes())?;
    written.push(p);
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::significant;

    /// Five significant digits, whatever the size.
    #[test]
    fn numbers_keep_five_significant_digits() {
        assert_eq!(significant(2.068289e-5), "2.0683e-5");
        assert_eq!(significant(248.67838), "248.68");
        assert_eq!(significant(5.525151), "5.5252");
        assert_eq!(significant(0.0499844), "0.049984");
        assert_eq!(significant(59_628_572.6), "5.9629e7");
        assert_eq!(significant(0.0), "0.0000");
    }
}
