//! `geartwin demo`: the main job on the shipped rig A, every output in one
//! folder with an `index.html` that links them.
//!
//! Steps (each one of geartwin's own commands, run as a user would):
//! 1. the mesh stiffness of rig A healthy and with the root crack of
//!    `rig_a_cracked` (CSV + PNG);
//! 2. the 3-D meshes of the cracked rig's gears (STL + OBJ);
//! 3. the 6-DOF lumped model of both (1 s at 25.6 kHz, CSV + PNG);
//! 4. the contact model of the healthy rig (1 s), logged to a rerun `.rrd`
//!    (meshes, motion, contacts, probes, TVMS, rendered frames);
//! 5. the comparisons lumped vs contact and healthy vs cracked (text + PNG);
//! 6. a headless rendering of the cracked rig (PNG);
//! 7. the diagnosis of a shipped concealed-effect recording
//!    (`assets/recordings/eccentricity_pinion`: a 6 µm pinion run-out under
//!    10 % noise) against the nominal scene.
//!
//! Then the index. A step that fails stops the demo with its error; the index
//! is written last, so a folder with an `index.html` holds a whole run. A
//! geartwin built without the `rerun` or `render` feature says so in the index
//! and leaves out the `.rrd` or the images.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};

use super::compare::{self, CompareArgs};
use super::diagnose::{self, DiagnoseArgs};
use super::indicators::AnalysisOptions;
use super::mesh::{self, MeshArgs, MeshFormat};
use super::render::{self, CameraChoice, RenderArgs};
use super::simulate::{self, ModelKind, SimulateArgs};
use super::tvms::{self, Span, TvmsArgs};
use crate::gear::mesh::MeshOptions;

/// Arguments of `geartwin demo`.
#[derive(Debug, Clone)]
pub struct DemoArgs {
    /// Output folder (created).
    pub out: PathBuf,
    /// Folder of the shipped scenes (default `scenes/` of the working directory,
    /// else of the crate's source tree).
    pub scenes: PathBuf,
    /// Simulated seconds per model run (default 1).
    pub duration_s: f64,
    /// The recording to diagnose (default: the shipped
    /// `assets/recordings/eccentricity_pinion.csv.gz` beside the scenes).
    pub recording: Option<PathBuf>,
}

/// One finished step: its title, what it printed and the files it wrote.
struct Step {
    title: String,
    text: String,
    files: Vec<PathBuf>,
    wall_s: f64,
}

/// The shipped scenes: `scenes/` here, else the source tree's.
pub fn default_scenes() -> PathBuf {
    let here = PathBuf::from("scenes");
    if here.join("rig_a.urdf").is_file() {
        here
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
    }
}

/// The shipped concealed-effect recording the demo diagnoses: the one under
/// `assets/recordings/` beside the scenes folder.
fn default_recording(scenes: &Path) -> PathBuf {
    scenes
        .parent()
        .unwrap_or(Path::new("."))
        .join("assets/recordings/eccentricity_pinion.csv.gz")
}

/// Runs the demo; returns the summary to print.
pub fn run(args: &DemoArgs) -> Result<String> {
    let healthy = args.scenes.join("rig_a.urdf");
    let cracked = args.scenes.join("rig_a_cracked.urdf");
    for s in [&healthy, &cracked] {
        if !s.is_file() {
            anyhow::bail!(
                "{}: the demo needs the shipped rig A scenes (use --scenes DIR)",
                s.display()
            );
        }
    }
    let recording = args
        .recording
        .clone()
        .unwrap_or_else(|| default_recording(&args.scenes));
    if !recording.is_file() {
        anyhow::bail!(
            "{}: the demo diagnoses this shipped recording (use --recording FILE)",
            recording.display()
        );
    }
    std::fs::create_dir_all(&args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let out = |name: &str| args.out.join(name);
    let (with_rrd, with_images) = (cfg!(feature = "rerun"), cfg!(feature = "render"));
    let total = 9 + usize::from(with_images);
    let mut steps: Vec<Step> = Vec::new();
    let mut step = |title: &str, files: Vec<PathBuf>, f: &mut dyn FnMut() -> Result<String>| -> Result<()> {
        eprintln!("[{}/{total}] {title}", steps.len() + 1);
        let t = Instant::now();
        let text = f().with_context(|| format!("demo step `{title}`"))?;
        steps.push(Step {
            title: title.to_string(),
            text,
            files,
            wall_s: t.elapsed().as_secs_f64(),
        });
        Ok(())
    };
    for (scene, stem) in [(&healthy, "rig_a"), (&cracked, "rig_a_cracked")] {
        let (csv, png) = (out(&format!("{stem}_tvms.csv")), out(&format!("{stem}_tvms.png")));
        step(
            &format!("mesh stiffness (TVMS) of {stem}"),
            vec![png.clone(), csv.clone()],
            &mut || {
                tvms::run(&TvmsArgs {
                    scene: scene.clone(),
                    mesh: None,
                    steps: None,
                    out: Some(csv.clone()),
                    plot: Some(png.clone()),
                    json: false,
                    span: Span::Auto,
                    slices: None,
                })
            },
        )?;
    }
    let mesh_dir = out("meshes");
    step(
        "3-D gear meshes of rig_a_cracked (STL + OBJ)",
        vec![mesh_dir.join("pinion.stl"), mesh_dir.join("gear.stl")],
        &mut || {
            mesh::run(&MeshArgs {
                scene: cracked.clone(),
                out: mesh_dir.clone(),
                gear: None,
                format: MeshFormat::Both,
                json: false,
                options: MeshOptions::default(),
            })
        },
    )?;
    let contact_rrd = out("rig_a_contact.rrd");
    let sim = |scene: &Path, model: ModelKind, stem: &str| SimulateArgs {
        scene: scene.to_path_buf(),
        model,
        mesh: None,
        duration_s: args.duration_s,
        settle_s: 0.1,
        sample_rate_hz: 25_600.0,
        out: Some(out(&format!("{stem}.csv"))),
        plot: Some(out(&format!("{stem}.png"))),
        modes: model == ModelKind::Lumped6,
        with_dte: true,
        with_mesh_force: true,
        corner_contact: true,
        mesh_geometry: crate::lumped::MeshGeometryChoice::Nominal,
        rrd: (with_rrd && model == ModelKind::Contact).then(|| contact_rrd.clone()),
        frames: if with_rrd && with_images && model == ModelKind::Contact {
            4
        } else {
            0
        },
    };
    for (scene, model, stem, title) in [
        (
            &healthy,
            ModelKind::Lumped6,
            "rig_a_lumped6",
            "lumped6 simulation of rig_a",
        ),
        (
            &cracked,
            ModelKind::Lumped6,
            "rig_a_cracked_lumped6",
            "lumped6 simulation of rig_a_cracked",
        ),
        (
            &healthy,
            ModelKind::Contact,
            "rig_a_contact",
            "contact model (rapier) of rig_a",
        ),
    ] {
        let a = sim(scene, model, stem);
        let mut files = vec![out(&format!("{stem}.png")), out(&format!("{stem}.csv"))];
        files.extend(a.rrd.clone());
        step(title, files, &mut || {
            let mut text = simulate::run(&a)?;
            if model == ModelKind::Contact && !with_rrd {
                text.push_str("(no .rrd: this geartwin was built without the `rerun` feature)\n");
            }
            Ok(text)
        })?;
    }
    for (a, b, stem, title) in [
        (
            "rig_a_lumped6",
            "rig_a_contact",
            "compare_lumped6_contact",
            "lumped6 vs contact model, rig_a",
        ),
        (
            "rig_a_lumped6",
            "rig_a_cracked_lumped6",
            "compare_healthy_cracked",
            "healthy vs cracked, lumped6",
        ),
    ] {
        let png = out(&format!("{stem}.png"));
        let c = CompareArgs {
            a: out(&format!("{a}.csv")),
            b: out(&format!("{b}.csv")),
            channel: Some("acc_y".into()),
            json: false,
            plot: Some(png.clone()),
            analysis: AnalysisOptions::default(),
        };
        step(title, vec![png], &mut || compare::run(&c))?;
    }
    if with_images {
        let frame = out("rig_a_cracked_frame.png");
        let r = RenderArgs {
            scene: cracked.clone(),
            time_s: 0.0, // pinion tooth 0, the cracked one, in mesh
            out: frame.clone(),
            camera: CameraChoice::Iso,
            eye: None,
            look_at: None,
            width: 960,
            height: 720,
            json: false,
        };
        step(
            "headless rendering of rig_a_cracked (the cracked tooth, orange, in mesh)",
            vec![frame],
            &mut || render::run(&r),
        )?;
    }
    let diag_dir = out("diagnosis");
    let d = DiagnoseArgs {
        scene: healthy.clone(),
        recording: recording.clone(),
        out: diag_dir.clone(),
        model: ModelKind::Lumped6,
        mesh: None,
        no_calibration: false,
        all_candidates: false,
        calibration: None,
    };
    let stem = recording
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    step(
        &format!("diagnosis of the recording {stem} against rig_a (lumped6)"),
        ["report.html", "report.json", "before.csv", "after.csv"]
            .iter()
            .map(|f| diag_dir.join(f))
            .collect(),
        &mut || diagnose::run(&d),
    )?;
    let index = out("index.html");
    crate::atomic::write_atomic(&index, html(&steps, &args.out).as_bytes())
        .with_context(|| format!("cannot write {}", index.display()))?;
    let mut summary = String::new();
    for s in &steps {
        let _ = writeln!(summary, "{:<50} {:>7.2} s", s.title, s.wall_s);
    }
    let _ = writeln!(summary, "wrote {}", index.display());
    Ok(summary)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

fn html(steps: &[Step], dir: &Path) -> String {
    let mut h = String::from(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>geartwin demo: rig A</title>\
         <style>body{font-family:sans-serif;max-width:1250px;margin:auto}pre{background:#f4f4f4;\
         padding:8px;overflow-x:auto;font-size:12px}img{max-width:100%;border:1px solid #ccc}</style>\
         </head><body><h1>geartwin demo: rig A</h1><ol>",
    );
    for (i, s) in steps.iter().enumerate() {
        let _ = write!(
            h,
            "<li><a href=\"#s{i}\">{}</a> ({:.1} s)</li>",
            escape(&s.title),
            s.wall_s
        );
    }
    h.push_str("</ol>");
    for (i, s) in steps.iter().enumerate() {
        let _ = write!(h, "<h2 id=\"s{i}\">{}</h2>", escape(&s.title));
        for f in &s.files {
            let rel = f.strip_prefix(dir).unwrap_or(f).display().to_string();
            if rel.ends_with(".png") {
                let _ = write!(h, "<p><a href=\"{rel}\"><img src=\"{rel}\" alt=\"{rel}\"></a></p>");
            } else {
                let _ = write!(h, "<p><a href=\"{rel}\">{rel}</a></p>");
            }
        }
        let _ = write!(h, "<pre>{}</pre>", escape(&s.text));
    }
    h.push_str("</body></html>\n");
    h
}
