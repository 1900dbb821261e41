//! `geartwin update SCENE FRF.csv`: fits one bearing's coupled support stiffness
//! and damping to a measured FRF (seed 000 §4) and writes the updated scene: the
//! input text with only that `<bearing>` element edited, re-loaded to prove it valid.
//! Given a recording instead of an FRF, it updates a gear train from its
//! operating response ([`super::update_train`]).

use std::fmt::Write as _;
use std::ops::Range;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use nalgebra::Matrix2;

use crate::plot::{stacked_panels, Panel, Series};
use crate::scene::{self, BearingStiffness, Rig, Support as Seat};
use crate::update::fit::{self, FitResult, Metric, Support};
use crate::update::frf::{self, Frf};

/// Arguments of `geartwin update`.
#[derive(Debug, Clone)]
pub struct UpdateArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// The FRF file (docs/frf-format.md).
    pub frf: PathBuf,
    /// The bearing to update (default: the pinion's).
    pub bearing: Option<String>,
    /// Where to write the updated scene.
    pub out: Option<PathBuf>,
    /// PNG of measured vs fitted |R_ij|.
    pub plot: Option<PathBuf>,
    /// Fit the log-magnitude error instead of the magnitude error.
    pub log_magnitude: bool,
    /// Recordings to judge a recording-based update on (not fitted on).
    pub check: Vec<PathBuf>,
    /// More healthy recordings for the baseline's shaft levels (their mean and spread).
    pub baseline: Vec<PathBuf>,
}

/// Runs the command; returns the text to print.
pub fn run(args: &UpdateArgs) -> Result<String> {
    if super::update_train::is_recording(&args.frf) {
        return super::update_train::run(args);
    }
    if !args.check.is_empty() || !args.baseline.is_empty() {
        bail!(
            "--check and --baseline belong to an update from a recording; {} is an FRF file",
            args.frf.display()
        );
    }
    let text = std::fs::read_to_string(&args.scene).with_context(|| format!("cannot read {}", args.scene.display()))?;
    let rig = scene::load_str(&text, &args.scene)?;
    let bearing_name = select_bearing(&rig, args.bearing.as_deref(), &args.scene)?;
    let bearing = rig.bearing(&bearing_name).expect("selected bearing exists");
    if bearing.support != Seat::Ground {
        bail!("bearing `{bearing_name}` sits on a housing; `update` fits a bearing on ground (mass on a support)");
    }
    let BearingStiffness::Linear(k0) = bearing.stiffness else {
        bail!("bearing `{bearing_name}` has a Hertzian law; `update` fits a linear (coupled) support");
    };
    let link = rig
        .link(&bearing.link)
        .ok_or_else(|| anyhow!("bearing `{bearing_name}`: no link `{}`", bearing.link))?;
    let mass = link.mass_kg;
    let shared = rig.bearings_on(&bearing.link).count();
    let measured = frf::read(&args.frf)?;
    let metric = if args.log_magnitude {
        Metric::LogMagnitude
    } else {
        Metric::Magnitude
    };
    let start = Support {
        k: k0,
        c: bearing.damping_n_s_per_m,
    };
    let result = fit::fit(&measured, mass, &start, metric)
        .with_context(|| format!("cannot fit bearing `{bearing_name}` to {}", args.frf.display()))?;

    let updated = edit_bearing(&text, &bearing_name, &result.fitted)?;
    let reloaded = scene::load_str(&updated, &args.scene).context("the updated scene does not load")?;
    check_reloaded(&reloaded, &bearing_name, &result.fitted)?;
    if let Some(path) = &args.out {
        crate::atomic::write_atomic(path, updated.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        scene::load(path).with_context(|| format!("the written scene {} does not load", path.display()))?;
    }
    if let Some(path) = &args.plot {
        write_plot(path, &measured, mass, &result)?;
    }
    Ok(report(args, &bearing_name, &link.name, mass, shared, metric, &result))
}

fn select_bearing(rig: &Rig, name: Option<&str>, scene: &Path) -> Result<String> {
    let all: Vec<&str> = rig.bearings().iter().map(|b| b.name.as_str()).collect();
    if let Some(n) = name {
        if rig.bearing(n).is_none() {
            bail!(
                "{}: no bearing named `{n}`; the scene has: {}",
                scene.display(),
                all.join(", ")
            );
        }
        return Ok(n.to_string());
    }
    let mesh = rig.meshes().first().ok_or_else(|| {
        anyhow!(
            "{}: no mesh, so no pinion; name the bearing with --bearing",
            scene.display()
        )
    })?;
    let gear = rig.gear(&mesh.spec.pinion.name).ok_or_else(|| {
        anyhow!(
            "{}: the pinion of mesh `{}` is not a gear",
            scene.display(),
            mesh.spec.name
        )
    })?;
    let on: Vec<&str> = rig.bearings_on(&gear.link).map(|b| b.name.as_str()).collect();
    match on.as_slice() {
        [one] => Ok((*one).to_string()),
        [] => bail!(
            "{}: the pinion link `{}` has no bearing; the scene has: {}",
            scene.display(),
            gear.link,
            all.join(", ")
        ),
        many => bail!(
            "{}: the pinion link `{}` has {} bearings ({}); choose one with --bearing",
            scene.display(),
            gear.link,
            many.len(),
            many.join(", ")
        ),
    }
}

fn num(x: f64) -> String {
    format!("{x:.6e}")
}

fn matrix_tag(tag: &str, m: &Matrix2<f64>, unit: &str) -> String {
    format!(
        "<{tag} xx=\"{} {unit}\" xy=\"{} {unit}\" yx=\"{} {unit}\" yy=\"{} {unit}\"/>",
        num(m[(0, 0)]),
        num(m[(0, 1)]),
        num(m[(1, 0)]),
        num(m[(1, 1)])
    )
}

/// The scene text with bearing `name`'s kx, ky, cx, cy attributes (where
/// present) and its `<stiffness_matrix>`/`<damping_matrix>` children set to
/// `s`; every other byte unchanged.
pub fn edit_bearing(text: &str, name: &str, s: &Support) -> Result<String> {
    let doc = roxmltree::Document::parse(text).context("the scene is not XML")?;
    let node = doc
        .descendants()
        .find(|n| n.has_tag_name("bearing") && n.attribute("name").map(str::trim) == Some(name))
        .ok_or_else(|| anyhow!("no <bearing name=\"{name}\"> element"))?;
    let mut edits: Vec<(Range<usize>, String)> = Vec::new();
    for attr in node.attributes() {
        let value = match attr.name() {
            "kx" => format!("{} N/m", num(s.k[(0, 0)])),
            "ky" => format!("{} N/m", num(s.k[(1, 1)])),
            "cx" => format!("{} N*s/m", num(s.c[(0, 0)])),
            "cy" => format!("{} N*s/m", num(s.c[(1, 1)])),
            _ => continue,
        };
        edits.push((attr.range_value(), value));
    }
    let k_tag = matrix_tag("stiffness_matrix", &s.k, "N/m");
    let c_tag = matrix_tag("damping_matrix", &s.c, "N*s/m");
    let child = |tag: &str| node.children().find(|n| n.has_tag_name(tag));
    let range = node.range();
    // Indentation of the element's line, for new children.
    let line_start = text[..range.start].rfind('\n').map_or(0, |i| i + 1);
    let indent: String = text[line_start..range.start]
        .chars()
        .take_while(|c| c.is_whitespace())
        .collect();
    let mut missing = String::new();
    for (tag, new) in [("stiffness_matrix", &k_tag), ("damping_matrix", &c_tag)] {
        match child(tag) {
            Some(c) => edits.push((c.range(), new.clone())),
            None => {
                let _ = write!(missing, "\n{indent}  {new}");
            }
        }
    }
    if !missing.is_empty() {
        let element = &text[range.clone()];
        if element.ends_with("/>") {
            let at = range.end - 2;
            // Drop whitespace before "/>" so the start tag ends neatly.
            let trimmed = text[..at].trim_end().len();
            edits.push((trimmed..range.end, format!(">{missing}\n{indent}</bearing>")));
        } else {
            let close = element
                .rfind("</")
                .ok_or_else(|| anyhow!("bearing `{name}`: no closing tag"))?
                + range.start;
            let before = text[..close].trim_end().len();
            edits.push((before..close, format!("{missing}\n{indent}")));
        }
    }
    Ok(apply_edits(text, edits))
}

/// `text` with each (byte range, replacement) of `edits` made; the ranges
/// must not overlap (they are applied from the last to the first).
pub(crate) fn apply_edits(text: &str, mut edits: Vec<(Range<usize>, String)>) -> String {
    edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    let mut out = text.to_string();
    for (r, new) in edits {
        out.replace_range(r, &new);
    }
    out
}

fn check_reloaded(rig: &Rig, name: &str, s: &Support) -> Result<()> {
    let b = rig
        .bearing(name)
        .ok_or_else(|| anyhow!("the updated scene lost bearing `{name}`"))?;
    let BearingStiffness::Linear(k) = b.stiffness else {
        bail!("the updated bearing `{name}` is not linear");
    };
    let close = |a: &Matrix2<f64>, b: &Matrix2<f64>| (a - b).amax() <= 1e-5 * b.amax();
    if !close(&k, &s.k) || !close(&b.damping_n_s_per_m, &s.c) {
        bail!("the updated scene's bearing `{name}` does not hold the fitted values");
    }
    Ok(())
}

fn report(
    args: &UpdateArgs,
    bearing: &str,
    link: &str,
    mass: f64,
    shared: usize,
    metric: Metric,
    r: &FitResult,
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "bearing `{bearing}` of {} (link `{link}`, m = {mass} kg) fitted to {}",
        args.scene.display(),
        args.frf.display()
    );
    if shared > 1 {
        let _ = writeln!(
            out,
            "  note: link `{link}` has {shared} bearings; the 2-DOF model puts the whole link mass on this one"
        );
    }
    let rows = [
        ("k_xx", "N/m", r.start.k[(0, 0)], r.fitted.k[(0, 0)]),
        ("k_yy", "N/m", r.start.k[(1, 1)], r.fitted.k[(1, 1)]),
        ("k_xy", "N/m", r.start.k[(0, 1)], r.fitted.k[(0, 1)]),
        ("c_xx", "N*s/m", r.start.c[(0, 0)], r.fitted.c[(0, 0)]),
        ("c_yy", "N*s/m", r.start.c[(1, 1)], r.fitted.c[(1, 1)]),
        ("c_xy", "N*s/m", r.start.c[(0, 1)], r.fitted.c[(0, 1)]),
    ];
    let _ = writeln!(out, "  {:<6} {:>14} {:>14}", "", "scene", "fitted");
    for (name, unit, a, b) in rows {
        let _ = writeln!(out, "  {name:<6} {a:>14.6e} {b:>14.6e} {unit}");
    }
    let (label, unit) = match metric {
        Metric::Magnitude => ("Σ(|Rs|−|Re|)²", "m²/N²"),
        Metric::LogMagnitude => ("Σ(20lg|Rs|−20lg|Re|)²", "dB²"),
    };
    let _ = writeln!(
        out,
        "  error {label}: before {:.4e}, after {:.4e} {unit}",
        r.error_before, r.error_after
    );
    let _ = write!(
        out,
        "  relative RMS magnitude error: before {:.2} %, after {:.2} %",
        100.0 * r.relative_before,
        100.0 * r.relative_after
    );
    if let Some(p) = &args.out {
        let _ = write!(out, "\n  updated scene written to {} (re-loaded: valid)", p.display());
    }
    out
}

fn write_plot(path: &Path, measured: &Frf, mass: f64, r: &FitResult) -> Result<()> {
    let before = fit::synthesise(mass, &r.start, &measured.freq_hz);
    let after = fit::synthesise(mass, &r.fitted, &measured.freq_hz);
    // Clip at 80 dB below the measured peak, so an uncoupled scene's |R_xy| = 0 stays on the axes.
    let peak = measured
        .receptance
        .iter()
        .flat_map(|m| m.iter().map(|z| z.norm()))
        .fold(0.0, f64::max);
    let floor = (peak * 1e-4).max(f64::MIN_POSITIVE);
    let db = |f: &Frf, e: usize| -> Vec<(f64, f64)> {
        f.freq_hz
            .iter()
            .zip(&f.receptance)
            .map(|(&hz, m)| (hz, 20.0 * m[e].norm().max(floor).log10()))
            .collect()
    };
    let names = ["xx", "yx", "xy", "yy"]; // column-major order of Matrix2
    let curves: Vec<[Vec<(f64, f64)>; 3]> = (0..4)
        .map(|e| [db(measured, e), db(&before, e), db(&after, e)])
        .collect();
    let panels: Vec<Panel> = [0, 2, 1, 3]
        .iter()
        .map(|&e| Panel {
            title: format!("|R_{}|", names[e]),
            x_label: "frequency, Hz".into(),
            y_label: "20 log10 |R|, dB re 1 m/N".into(),
            series: vec![
                Series {
                    label: "measured".into(),
                    points: &curves[e][0],
                    colour: 5,
                },
                Series {
                    label: "scene".into(),
                    points: &curves[e][1],
                    colour: 0,
                },
                Series {
                    label: "fitted".into(),
                    points: &curves[e][2],
                    colour: 1,
                },
            ],
        })
        .collect();
    stacked_panels(path, 1000, 1400, &panels)?;
    Ok(())
}
