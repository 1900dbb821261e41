//! The rerun logger (feature `rerun`): one `.rrd` file per run, for the rerun
//! viewer of the matching version (0.36.3).
//!
//! Entities (all positions in metres, world = the scene's root link frame):
//! - `world`: view coordinates (right-handed, y up);
//! - `world/<link>`: the link's pose (`Transform3D`, parent ← link) on the
//!   `sim_time` timeline for moving bodies, static for the others;
//! - `world/<link>/<solid>`: the link's solids (`Mesh3D`, static, link frame;
//!   faulty teeth coloured);
//! - `world/contacts/points`, `world/contacts/forces`: tooth contacts of each
//!   motion frame (`Points3D`, `Arrows3D` at 1 mm per kN), where the model reports them;
//! - `probes/<channel>`: every channel of the recording (`Scalars`, full rate);
//! - `tvms/<mesh>/stiffness`: the mesh stiffness over one pinion revolution,
//!   N/m, on the sequence timeline `pinion_angle_mdeg` (pinion angle, millidegrees);
//! - `camera/image`: rendered frames (`EncodedImage`, PNG) on `sim_time`.
//!
//! The file is written under a temporary name, flushed and closed, then renamed
//! (DESIGN.md contract 5).

use std::path::Path;

use re_sdk::log::TimeColumn;
use re_sdk::{RecordingStream, RecordingStreamBuilder};
use re_sdk_types::archetypes::{
    Arrows3D, EncodedImage, Mesh3D, Points3D, Scalars, SeriesLines, Transform3D, ViewCoordinates,
};
use re_sdk_types::components::{Color, MediaType};
use re_sdk_types::datatypes::Quaternion;
use thiserror::Error;

use super::rig_geometry::{RigGeometry, Solid};
use crate::motion::{BodyPose, MotionTrace};
use crate::record::Recording;
use crate::stiffness::MeshStiffness;

/// The timeline of simulated time, s.
pub const SIM_TIME: &str = "sim_time";
/// The timeline of the TVMS curve: pinion angle in millidegrees.
pub const PINION_ANGLE_MDEG: &str = "pinion_angle_mdeg";
/// TVMS points per mesh period in the logged revolution.
pub const TVMS_POINTS_PER_MESH_PERIOD: usize = 64;
/// Length of a contact force arrow per newton, m/N (1 mm per kN).
const ARROW_M_PER_N: f64 = 1e-6;

/// Errors of the rerun logger.
#[derive(Debug, Error)]
pub enum RrdError {
    /// The rerun SDK failed to open, log or flush.
    #[error("rerun: {0}")]
    Rerun(String),
    /// File system.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
}

impl From<std::io::Error> for RrdError {
    fn from(e: std::io::Error) -> Self {
        RrdError::Io {
            path: String::new(),
            source: e,
        }
    }
}

fn rerun_err(e: impl std::fmt::Display) -> RrdError {
    RrdError::Rerun(e.to_string())
}

/// What one run's `.rrd` file holds.
pub struct RrdInput<'a> {
    /// Recording name shown by the viewer (the rig's name).
    pub name: &'a str,
    /// The rig's solids in their link frames.
    pub geometry: &'a RigGeometry,
    /// Rest pose of every link the motion does not move (None: not drawn).
    pub rest_pose: &'a dyn Fn(&str) -> Option<BodyPose>,
    /// Link names of the rig (each gets an entity).
    pub links: &'a [String],
    /// Body motion of the run.
    pub motion: &'a MotionTrace,
    /// The probes' channels.
    pub recording: &'a Recording,
    /// Mesh stiffness per mesh name.
    pub tvms: &'a [(String, &'a MeshStiffness)],
    /// Rendered frames: (sim time s, PNG bytes).
    pub images: &'a [(f64, Vec<u8>)],
    /// Most motion frames logged per simulated second (frames closer than
    /// 1/rate to the last logged one are skipped).
    pub max_motion_rate_hz: f64,
}

/// What was logged.
#[derive(Debug, Clone, PartialEq)]
pub struct RrdSummary {
    /// Every entity path logged to.
    pub entities: Vec<String>,
    /// Motion frames logged (poses per moving body).
    pub motion_frames: usize,
    /// Samples per probe channel.
    pub probe_samples: usize,
    /// Images logged.
    pub images: usize,
    /// File size, bytes.
    pub bytes: u64,
}

/// Writes `input` to `path` atomically.
pub fn write_rrd(path: &Path, input: &RrdInput) -> Result<RrdSummary, RrdError> {
    let mut summary = RrdSummary {
        entities: Vec::new(),
        motion_frames: 0,
        probe_samples: input.recording.len(),
        images: input.images.len(),
        bytes: 0,
    };
    crate::atomic::write_with(path, |tmp| -> Result<(), RrdError> {
        let rec = RecordingStreamBuilder::new("geartwin")
            .recording_name(input.name)
            .save(tmp)
            .map_err(rerun_err)?;
        log_all(&rec, input, &mut summary)?;
        rec.flush_blocking().map_err(rerun_err)?;
        // Closing the file sink writes the footer and joins its writer thread.
        rec.disconnect();
        drop(rec);
        Ok(())
    })
    .map_err(|e| match e {
        RrdError::Io { source, .. } => RrdError::Io {
            path: path.display().to_string(),
            source,
        },
        e => e,
    })?;
    summary.bytes = std::fs::metadata(path)
        .map_err(|source| RrdError::Io {
            path: path.display().to_string(),
            source,
        })?
        .len();
    summary.entities.sort();
    summary.entities.dedup();
    Ok(summary)
}

fn f32x3(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

fn quaternion(p: &BodyPose) -> Quaternion {
    Quaternion::from_xyzw(p.rotation_xyzw.map(|x| x as f32))
}

fn log_all(rec: &RecordingStream, input: &RrdInput, summary: &mut RrdSummary) -> Result<(), RrdError> {
    let entities = &mut summary.entities;
    rec.log_static("world", &ViewCoordinates::RIGHT_HAND_Y_UP())
        .map_err(rerun_err)?;
    entities.push("world".into());
    for s in &input.geometry.solids {
        let path = format!("world/{}/{}", s.link, s.name);
        rec.log_static(path.as_str(), &mesh3d(s)).map_err(rerun_err)?;
        entities.push(path);
    }
    // Moving bodies: one Transform3D per kept frame; the rest: static rest poses.
    let kept = kept_frames(input.motion, input.max_motion_rate_hz);
    summary.motion_frames = kept.len();
    let times: Vec<f64> = kept.iter().map(|&i| input.motion.frames[i].time_s).collect();
    for (b, body) in input.motion.bodies.iter().enumerate() {
        let poses: Vec<BodyPose> = kept
            .iter()
            .filter_map(|&i| input.motion.frames[i].poses.get(b).copied())
            .collect();
        if poses.len() != kept.len() {
            return Err(RrdError::Rerun(format!(
                "motion: body `{body}` lacks a pose in some frames"
            )));
        }
        let path = format!("world/{body}");
        let columns = Transform3D::new()
            .with_many_translation(poses.iter().map(|p| f32x3(p.translation_m)))
            .with_many_quaternion(poses.iter().map(quaternion))
            .columns_of_unit_batches()
            .map_err(rerun_err)?;
        rec.send_columns(
            path.as_str(),
            [TimeColumn::new_duration_secs(SIM_TIME, times.iter().copied())],
            columns,
        )
        .map_err(rerun_err)?;
        entities.push(path);
    }
    for link in input.links {
        if input.motion.body_index(link).is_some() {
            continue;
        }
        if let Some(p) = (input.rest_pose)(link) {
            let path = format!("world/{link}");
            rec.log_static(
                path.as_str(),
                &Transform3D::from_translation_rotation(f32x3(p.translation_m), quaternion(&p)),
            )
            .map_err(rerun_err)?;
            entities.push(path);
        }
    }
    log_contacts(rec, input.motion, &kept, entities)?;
    log_probes(rec, input.recording, entities)?;
    for (name, ms) in input.tvms {
        log_tvms(rec, name, ms, entities)?;
    }
    for (t, png) in input.images {
        rec.set_duration_secs(SIM_TIME, *t);
        rec.log(
            "camera/image",
            &EncodedImage::from_file_contents(png.clone()).with_media_type(MediaType::PNG),
        )
        .map_err(rerun_err)?;
    }
    if !input.images.is_empty() {
        entities.push("camera/image".into());
    }
    Ok(())
}

/// Indices of the frames kept at most `rate` per second (the first always).
pub fn kept_frames(motion: &MotionTrace, rate_hz: f64) -> Vec<usize> {
    let min_gap = if rate_hz > 0.0 && rate_hz.is_finite() {
        1.0 / rate_hz
    } else {
        0.0
    };
    // A frame within 1e-9 of the gap counts as on time (sample times are k/f_s in floating point).
    let slack = 1e-9 * min_gap;
    let mut out = Vec::new();
    let mut last = f64::NEG_INFINITY;
    for (i, f) in motion.frames.iter().enumerate() {
        if f.time_s - last >= min_gap - slack {
            out.push(i);
            last = f.time_s;
        }
    }
    out
}

fn mesh3d(s: &Solid) -> Mesh3D {
    let normals = vertex_normals(s);
    Mesh3D::new(s.positions_m.iter().map(|p| f32x3(*p)))
        .with_triangle_indices(s.triangles.iter().copied())
        .with_vertex_normals(normals)
        .with_vertex_colors(s.vertex_colours().into_iter().map(|[r, g, b]| Color::from_rgb(r, g, b)))
}

/// Area-weighted vertex normals (rerun shades with them).
fn vertex_normals(s: &Solid) -> Vec<[f32; 3]> {
    let mut n = vec![nalgebra::Vector3::<f64>::zeros(); s.positions_m.len()];
    for t in &s.triangles {
        let [a, b, c] = t.map(|i| nalgebra::Vector3::from(s.positions_m[i as usize]));
        let f = (b - a).cross(&(c - a));
        for &i in t {
            n[i as usize] += f;
        }
    }
    n.into_iter()
        .map(|v| {
            let v = if v.norm() > 0.0 {
                v.normalize()
            } else {
                nalgebra::Vector3::z()
            };
            [v.x as f32, v.y as f32, v.z as f32]
        })
        .collect()
}

fn log_contacts(
    rec: &RecordingStream,
    motion: &MotionTrace,
    kept: &[usize],
    entities: &mut Vec<String>,
) -> Result<(), RrdError> {
    let mut any = false;
    for &i in kept {
        let f = &motion.frames[i];
        if f.contacts.is_empty() && !any {
            continue;
        }
        any = true;
        rec.set_duration_secs(SIM_TIME, f.time_s);
        let labels: Vec<String> = f
            .contacts
            .iter()
            .map(|c| format!("p{}/g{}", c.pinion_tooth, c.gear_tooth))
            .collect();
        rec.log(
            "world/contacts/points",
            &Points3D::new(f.contacts.iter().map(|c| f32x3(c.point_m)))
                .with_radii([0.0005f32])
                .with_labels(labels),
        )
        .map_err(rerun_err)?;
        rec.log(
            "world/contacts/forces",
            &Arrows3D::from_vectors(f.contacts.iter().map(|c| f32x3(c.force_n.map(|x| x * ARROW_M_PER_N))))
                .with_origins(f.contacts.iter().map(|c| f32x3(c.point_m))),
        )
        .map_err(rerun_err)?;
    }
    if any {
        entities.push("world/contacts/points".into());
        entities.push("world/contacts/forces".into());
    }
    Ok(())
}

fn log_probes(rec: &RecordingStream, recording: &Recording, entities: &mut Vec<String>) -> Result<(), RrdError> {
    let times: Vec<f64> = (0..recording.len()).map(|k| recording.time_s(k)).collect();
    for c in &recording.channels {
        let path = format!("probes/{}", c.name);
        let label = match &c.meta.unit {
            Some(u) => format!("{} ({u})", c.name),
            None => c.name.clone(),
        };
        rec.log_static(path.as_str(), &SeriesLines::new().with_names([label]))
            .map_err(rerun_err)?;
        rec.send_columns(
            path.as_str(),
            [TimeColumn::new_duration_secs(SIM_TIME, times.iter().copied())],
            Scalars::new(c.samples.iter().copied())
                .columns_of_unit_batches()
                .map_err(rerun_err)?,
        )
        .map_err(rerun_err)?;
        entities.push(path);
    }
    Ok(())
}

fn log_tvms(rec: &RecordingStream, mesh: &str, ms: &MeshStiffness, entities: &mut Vec<String>) -> Result<(), RrdError> {
    let z = ms.geometry.pinion.teeth as usize;
    let n = z * TVMS_POINTS_PER_MESH_PERIOD;
    let angles: Vec<f64> = (0..n).map(|i| std::f64::consts::TAU * i as f64 / n as f64).collect();
    let path = format!("tvms/{mesh}/stiffness");
    rec.log_static(
        path.as_str(),
        &SeriesLines::new().with_names([format!("{mesh} mesh stiffness (N/m)")]),
    )
    .map_err(rerun_err)?;
    rec.send_columns(
        path.as_str(),
        [TimeColumn::new_sequence(
            PINION_ANGLE_MDEG,
            angles.iter().map(|a| (a.to_degrees() * 1e3).round() as i64),
        )],
        Scalars::new(angles.iter().map(|a| ms.stiffness_at(*a)))
            .columns_of_unit_batches()
            .map_err(rerun_err)?,
    )
    .map_err(rerun_err)?;
    entities.push(path);
    Ok(())
}
