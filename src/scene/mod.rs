//! Scene files: a URDF file whose `<link>`s and `<joint>`s are standard and whose
//! gear-rig extensions live in one top-level `<geartwin version="1">` element
//! (like Gazebo's `<gazebo>` blocks, which other URDF tools skip).
//!
//! [`load`] reads, checks and converts a scene into the immutable [`Rig`] (SI
//! units). Quantities carry units in the file (`module="2 mm"`); see
//! [`units`] and docs/scene-format.md. Every error is a [`SceneError`] naming
//! the file, line, element, name and attribute; no input makes the loader panic.
//!
//! Layers: `urdf.rs` (urdf-rs for the standard part, with located pre-checks),
//! `extension.rs` and `faults.rs` (the `<geartwin>` elements, read with
//! roxmltree), `validate.rs` (references and geometry), `rig.rs` (the result).

pub mod error;
mod extension;
mod faults;
pub mod rig;
pub mod units;
mod urdf;
mod validate;
mod xml;

use std::path::Path;

pub use error::{Location, Problem, SceneError};
pub use rig::{
    Axis, Bearing, BearingStiffness, Coupling, Drive, Gear, GearUnbalance, HertzBearing, Housing, InertiaRole, Joint,
    JointKind, Link, Mesh, Probe, ProbeKind, Rig, RotorInertia, Shaft, ShaftSegment, Support,
};
pub use units::{parse_quantity, Dimension, UnitError};

use xml::Elem;

/// Loads the scene file at `path`.
pub fn load(path: &Path) -> Result<Rig, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    load_str(&text, path)
}

/// Loads a scene from `text`; `path` names it in messages and is the base for
/// relative chart files.
pub fn load_str(text: &str, path: &Path) -> Result<Rig, SceneError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let pos = e.pos();
        SceneError::Xml {
            file: path.to_path_buf(),
            line: pos.row,
            column: pos.col,
            message: e.to_string(),
        }
    })?;
    let root = doc.root_element();
    let blocks: Vec<_> = root.children().filter(|c| c.has_tag_name("geartwin")).collect();
    let block = match blocks.as_slice() {
        [one] => *one,
        [] => {
            return Err(Elem { node: root, file: path }.err(
                None,
                Problem::MissingElement {
                    child: "geartwin version=\"1\" (the gear extension block)".into(),
                },
            ))
        }
        [_, second, ..] => {
            return Err(Elem {
                node: *second,
                file: path,
            }
            .err(
                None,
                Problem::Inconsistent("a scene has exactly one <geartwin> block".into()),
            ))
        }
    };
    let urdf = urdf::read(&doc, text, path)?;
    validate::build(block, path, urdf)
}
