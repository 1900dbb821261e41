//! Gear geometry, procedural: involute teeth with root fillets, profile
//! deviations and the faults a tooth can carry. Pure: no physics engine, no I/O.

pub mod crack;
pub mod deviation;
pub mod fault;
pub mod involute;
pub mod mesh;
pub mod pitting;
pub mod spec;
pub mod tooth;

pub use crack::{CrackPath, FaceProfile, RootCrack};
pub use deviation::{Harmonic, ProfileDeviation};
pub use fault::{BrokenTooth, Eccentricity, TeethSelection, ToothFaults};
pub use involute::{ContactPair, MeshGeometry};
pub use mesh::{gear_mesh, rig_meshes, GearMesh, MeshError, MeshOptions, TriMesh};
pub use pitting::Pit;
pub use spec::{GearSpec, Material, MeshSpec};
pub use tooth::{FlankPoint, GearGeometry, GeometryError};
