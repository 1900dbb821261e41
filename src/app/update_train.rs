//! `geartwin update SCENE RECORDING`: model updating of a gear train from a
//! healthy recording (no FRF, no tacho; issue 5 §3), in the order domain
//! (`diagnose::train_fit`). Writes the scene with its meshes' stiffness
//! (the gears' Young's modulus) and damping ratio updated, and beside it
//! `NAME.calibration.json`: the channels' gains and mounts and the healthy
//! baseline, which `geartwin diagnose --calibration` reads.

use std::fmt::Write as _;
use std::ops::Range;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context, Result};

use super::update::UpdateArgs;
use crate::diagnose::train_fit::{self, CheckFit, TrainCalibration};
use crate::plot::{stacked_panels, Panel, Series};
use crate::scene;

/// Whether `path` is a recording (a `.csv.gz` or `.wav`, or a `.csv` with a
/// JSON sidecar) rather than an FRF file.
pub fn is_recording(path: &Path) -> bool {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    name.ends_with(".csv.gz") || name.ends_with(".wav") || crate::record::sidecar_path(path).is_file()
}

/// The calibration file written beside the updated scene `scene`.
pub fn calibration_path(scene: &Path) -> PathBuf {
    scene.with_extension("calibration.json")
}

/// Runs the command; returns the text to print.
pub fn run(args: &UpdateArgs) -> Result<String> {
    let text = std::fs::read_to_string(&args.scene).with_context(|| format!("cannot read {}", args.scene.display()))?;
    let rig = scene::load_str(&text, &args.scene)?;
    let rec = crate::record::read(&args.frf)?;
    let progress = |m: &str| eprintln!("{m}");
    let name = args.frf.display().to_string();
    let mut more = Vec::new();
    for path in &args.baseline {
        more.push(crate::record::read(path)?);
    }
    let updated = train_fit::update(&rig, &rec, &name, &more, &progress)
        .with_context(|| format!("cannot update {} on {}", args.scene.display(), args.frf.display()))?;
    let mut checks = Vec::new();
    for path in &args.check {
        let other = crate::record::read(path)?;
        progress(&format!("checking on {}", path.display()));
        checks.push(
            train_fit::check(&rig, &updated, &other, &path.display().to_string())
                .with_context(|| format!("cannot check the update on {}", path.display()))?,
        );
    }
    let cal = &updated.calibration;
    let new_text = edit_train(&text, cal)?;
    let reloaded = scene::load_str(&new_text, &args.scene).context("the updated scene does not load")?;
    for m in reloaded.meshes() {
        if m.tip_corner_contact != cal.tip_corner_contact {
            return Err(anyhow!(
                "the updated scene's mesh `{}` did not take the contact law",
                m.spec.name
            ));
        }
        if (m.spec.damping_ratio - cal.mesh_damping_ratio).abs() > 1e-12 {
            return Err(anyhow!(
                "the updated scene's mesh `{}` did not take the damping ratio",
                m.spec.name
            ));
        }
    }
    if let Some(out) = &args.out {
        let calibration = calibration_path(out);
        let json = serde_json::to_string_pretty(&serde_json::json!({
            "calibration": cal,
            "rate_check": {
                "sample_rate_hz": rec.sample_rate_hz,
                "input_hz": updated.track.input_hz,
                "sample_rate_if_nominal_speed_hz": updated.track.rate_if_nominal_hz,
            },
            "checks": checks,
        }))?;
        crate::atomic::write_atomic(&calibration, json.as_bytes())
            .with_context(|| format!("cannot write {}", calibration.display()))?;
        crate::atomic::write_atomic(out, new_text.as_bytes())
            .with_context(|| format!("cannot write {}", out.display()))?;
        scene::load(out).with_context(|| format!("the written scene {} does not load", out.display()))?;
    }
    if let Some(path) = &args.plot {
        write_plot(path, &updated)?;
    }
    Ok(report(args, &updated, &checks))
}

/// Per channel, the compared mesh lines of the recording, the nominal and the updated model (dB).
fn write_plot(path: &Path, u: &train_fit::Updated) -> Result<()> {
    let lines = u.mesh_lines_db();
    let panels: Vec<Panel> = lines
        .iter()
        .map(|l| Panel {
            title: format!("{}: mesh harmonics, dB re 1 recording unit²", l.channel),
            x_label: "order of the input shaft".into(),
            y_label: "dB".into(),
            series: vec![
                Series {
                    label: "recording".into(),
                    points: &l.recording,
                    colour: 0,
                },
                Series {
                    label: "nominal (gain fitted)".into(),
                    points: &l.nominal,
                    colour: 5,
                },
                Series {
                    label: "updated".into(),
                    points: &l.updated,
                    colour: 1,
                },
            ],
        })
        .collect();
    stacked_panels(path, 1000, 260 * panels.len().max(1) as u32, &panels)
        .with_context(|| format!("cannot write {}", path.display()))
}

fn report(args: &UpdateArgs, u: &train_fit::Updated, checks: &[CheckFit]) -> String {
    let c: &TrainCalibration = &u.calibration;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: input {:.3} Hz from the first mesh line of {} (the nominal speed would put the sample rate at {:.0} Hz)",
        args.frf.display(),
        u.track.input_hz,
        u.track.channel,
        u.track.rate_if_nominal_hz
    );
    let _ = writeln!(
        s,
        "train period {} input revolutions; shafts {}",
        u.layout.period_revs,
        u.layout
            .shafts
            .iter()
            .map(|x| format!("{} (order {:.4})", x.link, x.order))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "mesh stiffness scale {} (gears' Young's modulus), bearing stiffness scale {}, mesh damping ratio {}, {} contact",
        c.stiffness_scale,
        c.support_scale,
        c.mesh_damping_ratio,
        if c.tip_corner_contact {
            "tip-corner"
        } else {
            "conjugate"
        }
    );
    for ch in &c.channels {
        let mount = match (ch.mount_frequency_hz, ch.mount_damping_ratio) {
            (Some(f), Some(z)) => format!("mount {f:.0} Hz, ζ {z}"),
            _ => "no mount".into(),
        };
        let _ = writeln!(s, "  {}: gain {:.4e} per m/s², {mount}", ch.channel, ch.gain);
    }
    let _ = writeln!(
        s,
        "fit on the mesh lines of {}: {:.2} dB RMS nominal (gains fitted) → {:.2} dB RMS updated",
        args.frf.display(),
        c.fit_db[0],
        c.fit_db[1]
    );
    for k in checks {
        let _ = writeln!(
            s,
            "check on {} ({:.3} Hz): {:.2} → {:.2} dB RMS with the gains carried; {:.2} → {:.2} dB RMS with the gains re-fitted",
            k.recording, k.input_hz, k.carried_db[0], k.carried_db[1], k.shape_db[0], k.shape_db[1]
        );
    }
    if let Some(out) = &args.out {
        let _ = writeln!(s, "wrote {} and {}", out.display(), calibration_path(out).display());
    }
    s
}

/// The scene text with every `<mesh>`'s `damping_ratio` and `contact` law set, every gear
/// `<material>`'s `youngs_modulus` and every linear `<bearing>`'s stiffness
/// (`kx`, `ky`, its `<stiffness_matrix>`) scaled as `cal` says; every other
/// byte unchanged.
pub fn edit_train(text: &str, cal: &TrainCalibration) -> Result<String> {
    let doc = roxmltree::Document::parse(text).context("the scene is not XML")?;
    let mut edits: Vec<(Range<usize>, String)> = Vec::new();
    let scaled = |a: &roxmltree::Attribute, dim: scene::Dimension, scale: f64, unit: &str| -> Result<String> {
        let v = scene::parse_quantity(a.value(), dim).map_err(|e| anyhow!("{} `{}`: {e}", a.name(), a.value()))?;
        Ok(format!("{:.6e} {unit}", v * scale))
    };
    for node in doc.descendants() {
        let parent_is = |tag: &str| node.parent().is_some_and(|p| p.has_tag_name(tag));
        if node.has_tag_name("mesh") && parent_is("geartwin") {
            let a = node.attributes().find(|a| a.name() == "damping_ratio").ok_or_else(|| {
                anyhow!(
                    "mesh `{}` has no damping_ratio attribute to update",
                    node.attribute("name").unwrap_or("?")
                )
            })?;
            edits.push((a.range_value(), format!("{}", cal.mesh_damping_ratio)));
            let law = if cal.tip_corner_contact {
                "tip_corner"
            } else {
                "conjugate"
            };
            match node.attributes().find(|c| c.name() == "contact") {
                Some(c) => edits.push((c.range_value(), law.to_string())),
                // After the damping ratio's closing quote.
                None if !cal.tip_corner_contact => {
                    let at = a.range_value().end + 1;
                    edits.push((at..at, format!(" contact=\"{law}\"")));
                }
                None => {}
            }
        }
        if node.has_tag_name("material") && parent_is("gear") {
            if let Some(a) = node.attributes().find(|a| a.name() == "youngs_modulus") {
                edits.push((
                    a.range_value(),
                    scaled(&a, scene::Dimension::Pressure, cal.stiffness_scale, "Pa")?,
                ));
            }
        }
        let bearing_attr = node.has_tag_name("bearing") && parent_is("geartwin");
        let matrix = node.has_tag_name("stiffness_matrix") && parent_is("bearing");
        if bearing_attr || matrix {
            let names: &[&str] = if matrix {
                &["xx", "xy", "yx", "yy"]
            } else {
                &["kx", "ky"]
            };
            for a in node.attributes().filter(|a| names.contains(&a.name())) {
                edits.push((
                    a.range_value(),
                    scaled(&a, scene::Dimension::Stiffness, cal.support_scale, "N/m")?,
                ));
            }
        }
    }
    Ok(super::update::apply_edits(text, edits))
}
