//! `geartwin tvms SCENE`: the mesh stiffness of one mesh of a scene over pinion
//! angle, healthy and as the scene's faults make it; CSV, PNG and a JSON summary.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use crate::gear::{MeshSpec, ToothFaults};
use crate::lumped::{MeshCoupling, StiffnessSource};
use crate::plot::{stacked_panels, Panel, Series};
use crate::scene::{self, Rig};
use crate::stiffness::sweep::{sweep, Sweep};
use crate::stiffness::{MeshStiffness, TvmsOptions};

/// Which pinion-angle span a sweep covers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Span {
    /// One mesh period (2π/z_p) when both gears are free of tooth faults, one
    /// pinion revolution for pinion faults, one gear revolution for gear faults.
    Auto,
    /// One mesh period.
    Mesh,
    /// One pinion revolution.
    Pinion,
    /// One gear revolution.
    Gear,
}

/// Arguments of `geartwin tvms`.
#[derive(Debug, Clone)]
pub struct TvmsArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// The mesh to analyse (default: the scene's first).
    pub mesh: Option<String>,
    /// Angles in the sweep (default: 1000, at least 64 per mesh period).
    pub steps: Option<usize>,
    /// CSV output.
    pub out: Option<PathBuf>,
    /// PNG output.
    pub plot: Option<PathBuf>,
    /// Print the JSON summary.
    pub json: bool,
    /// Angle span.
    pub span: Span,
    /// Slices across the face (default: automatic).
    pub slices: Option<usize>,
}

/// Runs the command; returns the text to print.
pub fn run(args: &TvmsArgs) -> Result<String> {
    let rig = scene::load(&args.scene)?;
    let mesh = select_mesh(&rig, args.mesh.as_deref(), &args.scene)?;
    let torque = pinion_torque_nm(&rig, &mesh.name).with_context(|| {
        format!(
            "cannot find the torque on mesh `{}` of {}",
            mesh.name,
            args.scene.display()
        )
    })?;
    let opts = TvmsOptions {
        slices: args.slices,
        ..TvmsOptions::default()
    };
    let faulty = MeshStiffness::new(&mesh, &opts)
        .with_context(|| format!("mesh `{}` of {}", mesh.name, args.scene.display()))?;
    let mut healthy_spec = mesh.clone();
    healthy_spec.pinion_faults = ToothFaults::default();
    healthy_spec.gear_faults = ToothFaults::default();
    let healthy = MeshStiffness::new(&healthy_spec, &opts)?;

    let period = faulty.geometry.mesh_period_rad();
    let pinion_rev = 2.0 * std::f64::consts::PI;
    let gear_rev = pinion_rev * faulty.geometry.ratio();
    let span = match args.span {
        Span::Mesh => period,
        Span::Pinion => pinion_rev,
        Span::Gear => gear_rev,
        Span::Auto if !mesh.gear_faults.is_healthy() => gear_rev,
        Span::Auto if !mesh.pinion_faults.is_healthy() => pinion_rev,
        Span::Auto => period,
    };
    let periods = (span / period).round().max(1.0) as usize;
    let steps = args.steps.unwrap_or_else(|| 1000.max(64 * periods));
    if steps == 0 || steps > 10_000_000 {
        bail!("--steps must lie in 1..=10000000, got {steps}");
    }
    let result = sweep(&faulty, torque, 0.0, span, steps);
    let reference = sweep(&healthy, torque, 0.0, span, steps);
    // The static TE with the tip-corner contact of the lumped models' default
    // (`MeshCoupling::static_transmission_error_m`): the pairs just beyond
    // the path share the load, which the TVMS sweep's conjugate law leaves out.
    let coupling = MeshCoupling::new(
        StiffnessSource::Tvms(Box::new(faulty.clone())),
        0.0,
        1.0,
        0.0,
        None,
        1.0,
    );
    let corner_te: Vec<Option<f64>> = result
        .rows
        .iter()
        .map(|r| coupling.static_transmission_error_m(r.angle_rad, torque))
        .collect();
    let corner_stats = te_stats_um(&corner_te);

    if let Some(path) = &args.out {
        let text = csv_text(&result, &reference, &corner_te);
        crate::atomic::write_atomic(path, text.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        write_plot(
            path,
            &mesh,
            &result,
            &reference,
            !(mesh.pinion_faults.is_healthy() && mesh.gear_faults.is_healthy()),
        )?;
    }
    let mut out = String::new();
    if args.json {
        let mut value = serde_json::to_value(&result.summary)?;
        value["mesh"] = serde_json::Value::String(mesh.name.clone());
        value["scene"] = serde_json::Value::String(args.scene.display().to_string());
        value["healthy"] = serde_json::to_value(&reference.summary)?;
        if let Some((mean, pp)) = corner_stats {
            value["tip_corner_static_te_mean_um"] = mean.into();
            value["tip_corner_static_te_peak_to_peak_um"] = pp.into();
        }
        out = serde_json::to_string_pretty(&value)?;
    } else {
        let s = &result.summary;
        let _ = writeln!(out, "mesh `{}` of {}", mesh.name, args.scene.display());
        let _ = writeln!(out, "  contact ratio          {:.4}", s.contact_ratio);
        let _ = writeln!(
            out,
            "  mesh stiffness         mean {:.4e}  min {:.4e}  max {:.4e} N/m",
            s.mesh_stiffness_mean_n_per_m, s.mesh_stiffness_min_n_per_m, s.mesh_stiffness_max_n_per_m
        );
        let _ = writeln!(out, "  single pair max        {:.4e} N/m", s.single_pair_max_n_per_m);
        let _ = writeln!(
            out,
            "  static TE at {:.2} N·m  mean {:.4} µm  peak-to-peak {:.4} µm",
            s.pinion_torque_nm, s.static_te_mean_um, s.static_te_peak_to_peak_um
        );
        if let Some((mean, pp)) = corner_stats {
            let _ = writeln!(
                out,
                "  with tip-corner contact  mean {mean:.4} µm  peak-to-peak {pp:.4} µm (the lumped models' default)"
            );
        }
        let _ = writeln!(
            out,
            "  slices {}  steps {}  span {:.4} rad",
            s.slices, s.steps, s.span_rad
        );
    }
    Ok(out)
}

fn select_mesh(rig: &Rig, name: Option<&str>, scene: &Path) -> Result<MeshSpec> {
    match name {
        Some(n) => match rig.mesh(n) {
            Some(m) => Ok(m.spec.clone()),
            None => {
                let names: Vec<&str> = rig.meshes().iter().map(|m| m.spec.name.as_str()).collect();
                bail!(
                    "{}: no mesh named `{n}`; the scene has: {}",
                    scene.display(),
                    names.join(", ")
                )
            }
        },
        None => match rig.meshes().first() {
            Some(m) => Ok(m.spec.clone()),
            None => bail!("{}: the scene has no <mesh>", scene.display()),
        },
    }
}

/// The torque on the pinion of mesh `mesh`, N·m: the drive's input torque,
/// carried through the train (couplings pass it unchanged; each mesh multiplies
/// it by z_g/z_p; a link's gears share its torque). Losses are neglected.
pub fn pinion_torque_nm(rig: &Rig, mesh: &str) -> Result<f64> {
    let link_of = |gear: &str| rig.gear(gear).map(|g| g.link.clone());
    let mut torque_on: Vec<(String, f64)> = vec![(rig.drive().input_link.clone(), rig.drive().torque_n_m)];
    let known = |list: &[(String, f64)], link: &str| list.iter().find(|(l, _)| l == link).map(|(_, t)| *t);
    // Each pass settles at least one more link; a train has fewer stages than
    // meshes plus couplings.
    for _ in 0..=(rig.meshes().len() + rig.couplings().len()) {
        for c in rig.couplings() {
            for (a, b) in [(&c.from, &c.to), (&c.to, &c.from)] {
                if let (Some(t), None) = (known(&torque_on, a), known(&torque_on, b)) {
                    torque_on.push((b.clone(), t));
                }
            }
        }
        for m in rig.meshes() {
            let (Some(pl), Some(gl)) = (link_of(&m.spec.pinion.name), link_of(&m.spec.gear.name)) else {
                continue;
            };
            if let Some(t) = known(&torque_on, &pl) {
                if m.spec.name == mesh {
                    return Ok(t);
                }
                if known(&torque_on, &gl).is_none() {
                    torque_on.push((gl, t * m.spec.gear.teeth as f64 / m.spec.pinion.teeth as f64));
                }
            }
        }
    }
    bail!(
        "the mesh's pinion is not driven from the drive's input link `{}` through couplings and meshes",
        rig.drive().input_link
    )
}

/// Mean and peak-to-peak of the defined values of `te` (m), in µm.
fn te_stats_um(te: &[Option<f64>]) -> Option<(f64, f64)> {
    let v: Vec<f64> = te.iter().flatten().map(|x| x * 1e6).collect();
    if v.is_empty() {
        return None;
    }
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    Some((mean, hi - lo))
}

fn csv_text(result: &Sweep, reference: &Sweep, corner_te: &[Option<f64>]) -> String {
    let slots = result.rows.iter().map(|r| r.pairs.len()).max().unwrap_or(0);
    let mut s = String::from(
        "angle_rad,angle_deg,mesh_stiffness_n_per_m,healthy_stiffness_n_per_m,static_te_um,healthy_static_te_um,unloaded_te_um,tip_corner_static_te_um,pairs",
    );
    for k in 1..=slots {
        for col in [
            "pinion_tooth",
            "gear_tooth",
            "stiffness_n_per_m",
            "pinion_roll_mm",
            "pinion_radius_mm",
            "gear_radius_mm",
            "kinematic_error_um",
            "load_n",
        ] {
            let _ = write!(s, ",pair{k}_{col}");
        }
    }
    s.push('\n');
    let um = |v: Option<f64>| v.map(|x| format!("{:.6}", x * 1e6)).unwrap_or_default();
    for ((row, h), corner) in result.rows.iter().zip(&reference.rows).zip(corner_te) {
        let _ = write!(
            s,
            "{:.9},{:.6},{:.6e},{:.6e},{},{},{:.6},{},{}",
            row.angle_rad,
            row.angle_rad.to_degrees(),
            row.stiffness_n_per_m,
            h.stiffness_n_per_m,
            um(row.transmission_error_m),
            um(h.transmission_error_m),
            row.unloaded_te_m * 1e6,
            um(*corner),
            row.pairs.len()
        );
        for k in 0..slots {
            match row.pairs.get(k) {
                Some(p) => {
                    let _ = write!(
                        s,
                        ",{},{},{:.6e},{:.6},{:.6},{:.6},{:.6},{:.4}",
                        p.pair.pinion_tooth,
                        p.pair.gear_tooth,
                        p.stiffness_n_per_m,
                        p.pair.pinion_roll_m * 1e3,
                        p.pinion_radius_m * 1e3,
                        p.gear_radius_m * 1e3,
                        p.kinematic_error_m * 1e6 + 0.0,
                        row.pair_loads_n[k]
                    );
                }
                None => s.push_str(",,,,,,,,"),
            }
        }
        s.push('\n');
    }
    s
}

fn write_plot(path: &Path, mesh: &MeshSpec, result: &Sweep, reference: &Sweep, faulty: bool) -> Result<()> {
    let pts = |f: &dyn Fn(&crate::stiffness::sweep::SweepRow) -> Option<f64>, sw: &Sweep| -> Vec<(f64, f64)> {
        sw.rows
            .iter()
            .filter_map(|r| f(r).map(|v| (r.angle_rad.to_degrees(), v)))
            .collect()
    };
    let k = |r: &crate::stiffness::sweep::SweepRow| Some(r.stiffness_n_per_m * 1e-6);
    let te = |r: &crate::stiffness::sweep::SweepRow| r.transmission_error_m.map(|v| v * 1e6);
    let (kf, kh) = (pts(&k, result), pts(&k, reference));
    let (tf, th) = (pts(&te, result), pts(&te, reference));
    let mut stiff = vec![Series {
        label: "healthy".into(),
        points: &kh,
        colour: 0,
    }];
    let mut trans = vec![Series {
        label: "healthy".into(),
        points: &th,
        colour: 0,
    }];
    if faulty {
        stiff.push(Series {
            label: "with the scene's faults".into(),
            points: &kf,
            colour: 1,
        });
        trans.push(Series {
            label: "with the scene's faults".into(),
            points: &tf,
            colour: 1,
        });
    }
    let panels = [
        Panel {
            title: format!(
                "Mesh stiffness, mesh `{}` ({}/{} teeth)",
                mesh.name, mesh.pinion.teeth, mesh.gear.teeth
            ),
            x_label: "pinion angle (deg)".into(),
            y_label: "stiffness (N/µm)".into(),
            series: stiff,
        },
        Panel {
            title: format!(
                "Static transmission error at {:.1} N·m",
                result.summary.pinion_torque_nm
            ),
            x_label: "pinion angle (deg)".into(),
            y_label: "TE along the LOA (µm)".into(),
            series: trans,
        },
    ];
    stacked_panels(path, 1200, 900, &panels)?;
    Ok(())
}
