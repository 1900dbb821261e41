//! `geartwin mesh SCENE --out DIR`: closed triangle meshes of every gear of a
//! scene, one file per gear and format (binary STL and Wavefront OBJ, both by
//! default; metres, link frame), and a summary of each: triangles, volume
//! against the analytic volume, closedness, flank chord error.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use serde::Serialize;

use crate::gear::mesh::{analytic_volume_m3, flank_chord_error_m, gear_mesh, MeshOptions};
use crate::scene;

/// Which files `geartwin mesh` writes per gear.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MeshFormat {
    /// Binary STL (`GEAR.stl`).
    Stl,
    /// Wavefront OBJ (`GEAR.obj`).
    Obj,
    /// Both.
    Both,
}

/// Arguments of `geartwin mesh`.
#[derive(Debug, Clone)]
pub struct MeshArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// Output folder (created if missing).
    pub out: PathBuf,
    /// Only this gear (default: every gear).
    pub gear: Option<String>,
    /// Files to write.
    pub format: MeshFormat,
    /// Print JSON instead of text.
    pub json: bool,
    /// Mesh resolution.
    pub options: MeshOptions,
}

/// What `geartwin mesh` reports about one gear.
#[derive(Debug, Clone, Serialize)]
pub struct MeshSummary {
    /// Gear name.
    pub gear: String,
    /// Link frame of the positions.
    pub link: String,
    /// Triangle count.
    pub triangles: usize,
    /// Vertex count.
    pub vertices: usize,
    /// Signed volume of the mesh, m³.
    pub volume_m3: f64,
    /// Exact volume of the same geometry from its curves, m³.
    pub analytic_volume_m3: f64,
    /// (mesh − analytic) / analytic.
    pub volume_relative_error: f64,
    /// Every edge shared by two triangles of opposite orientation.
    pub closed_manifold: bool,
    /// Largest chord error of the fillet and involute facets of tooth 0, m.
    pub fillet_chord_error_m: f64,
    /// See `fillet_chord_error_m`.
    pub involute_chord_error_m: f64,
    /// Teeth with a crack, pit, break or profile deviation.
    pub faulty_teeth: Vec<u32>,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Runs the command; returns the text to print.
pub fn run(args: &MeshArgs) -> Result<String> {
    let rig = scene::load(&args.scene)?;
    let names: Vec<String> = match &args.gear {
        Some(g) => vec![g.clone()],
        None => rig.gears().iter().map(|g| g.spec.name.clone()).collect(),
    };
    if names.is_empty() {
        bail!("{} has no gears to mesh", args.scene.display());
    }
    let mut summaries = Vec::new();
    for name in &names {
        let ctx = || format!("meshing gear `{name}` of {}", args.scene.display());
        let gm = gear_mesh(&rig, name, &args.options).with_context(ctx)?;
        let analytic = analytic_volume_m3(&rig, name, &args.options).with_context(ctx)?;
        let (fillet, involute) = flank_chord_error_m(&rig, name, &args.options).with_context(ctx)?;
        let mut files = Vec::new();
        for (ext, wanted) in [
            ("stl", matches!(args.format, MeshFormat::Stl | MeshFormat::Both)),
            ("obj", matches!(args.format, MeshFormat::Obj | MeshFormat::Both)),
        ] {
            if !wanted {
                continue;
            }
            let p = args.out.join(format!("{name}.{ext}"));
            let written = if ext == "stl" {
                gm.mesh.write_stl(&p)
            } else {
                gm.mesh.write_obj(&p)
            };
            written.with_context(|| format!("writing {}", p.display()))?;
            files.push(p);
        }
        let volume = gm.mesh.signed_volume_m3();
        summaries.push(MeshSummary {
            gear: gm.gear,
            link: gm.link,
            triangles: gm.mesh.triangles.len(),
            vertices: gm.mesh.positions.len(),
            volume_m3: volume,
            analytic_volume_m3: analytic,
            volume_relative_error: (volume - analytic) / analytic,
            closed_manifold: gm.mesh.is_closed_manifold(),
            fillet_chord_error_m: fillet,
            involute_chord_error_m: involute,
            faulty_teeth: gm.faulty_teeth,
            files,
        });
    }
    if args.json {
        return Ok(serde_json::to_string_pretty(&summaries)?);
    }
    let mut text = String::new();
    for s in &summaries {
        let _ = writeln!(
            text,
            "{} (link {}): {} triangles, {} vertices, volume {:.6} cm³ (analytic {:.6} cm³, {:+.2e}), {}, \
             chord error fillet {:.2} µm / involute {:.2} µm{}",
            s.gear,
            s.link,
            s.triangles,
            s.vertices,
            s.volume_m3 * 1e6,
            s.analytic_volume_m3 * 1e6,
            s.volume_relative_error,
            if s.closed_manifold { "closed" } else { "NOT CLOSED" },
            s.fillet_chord_error_m * 1e6,
            s.involute_chord_error_m * 1e6,
            if s.faulty_teeth.is_empty() {
                String::new()
            } else {
                format!(", faulty teeth {:?}", s.faulty_teeth)
            }
        );
        for f in &s.files {
            let _ = writeln!(text, "  wrote {}", f.display());
        }
    }
    Ok(text.trim_end().to_string())
}
