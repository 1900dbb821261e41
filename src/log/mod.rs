//! Outputs for looking at a run: the rerun logger (`.rrd`, feature `rerun`)
//! and the headless wgpu renderer (PNG, feature `render`). Both consume a
//! [`crate::motion::MotionTrace`] and the rig's solids ([`rig_geometry`]);
//! neither computes physics. [`view`] is the renderer's pure part (posed
//! triangles, cameras), built and tested without wgpu.

pub mod rig_geometry;
pub mod view;

#[cfg(feature = "render")]
pub mod render;
#[cfg(feature = "rerun")]
pub mod rrd;

pub use rig_geometry::{RigGeometry, Solid, SolidKind};
pub use view::{Camera, CameraPreset, Projection, Vertex};
