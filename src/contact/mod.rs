//! The contact-based model (issue 4 §2): the rig's gears as rapier rigid
//! bodies whose tooth contact is compliant, found from the geometry and
//! stiffened by the TVMS module.
//!
//! - [`flank`]: the exact involute flanks and their contact (conjugate, tip
//!   corner, coast side through the backlash) — the model's narrow phase;
//! - [`model`]: the description built from a `Rig` (parameters identical to the
//!   6-DOF lumped model's, or to the 8-DOF model's with a drive train) and the
//!   forces of one instant;
//! - [`tooth_law`]: one mesh's tooth-contact law (exact flanks, TVMS,
//!   damping, friction), shared by the pair and the train;
//! - [`world`]: the rapier world — bodies, per-tooth convex pieces, and the
//!   [`world::ToothContactHook`] that keeps rapier's rigid response out of the
//!   gear-pair contacts;
//! - [`simulate`]: the time loop, sampled like a recording;
//! - [`train`]: the model of a multi-mesh train (one body per shaft, every
//!   mesh's contact from its flanks, parameters of `lumped::train`).
//!
//! Geometric resolution: the forces use the closed-form flanks, so the overlap
//! is resolved to f64 rounding (~1e-17 m; ~1e-12 m from the cumulative angle
//! after an hour), not to a tessellation. A faceted flank would add a ripple of
//! its chord sag L²/(8ρ) at the facet-passing frequency — 5 µm for rig A's
//! pinion hulls of 8 points per flank, as large as the mean overlap itself —
//! which is why the convex pieces only select the pairs to test.
//!
//! What it takes from a scene: the mesh's two gears as planar bodies (axial
//! motion and tilts locked), each on the sum of its bearings to ground, linear
//! (coupled 2×2) or Hertzian, and on bearings to housings, linear or Hertzian
//! (up to [`MAX_HOUSINGS`]: planar masses on springs to ground, under one
//! shaft or both, [`HousingBody`]; a Hertzian bearing there is linearised
//! under the static load for the start and the time step, and acts by its law); and the drive either on the gears' links
//! (as `Lumped6::from_rig`) or on a motor and a load link, each joined to its
//! gear's link by a torsional coupling (as `Lumped8::from_rig`: two more
//! bodies that only turn, [`DriveTrain`]). Measured on seed 002
//! (`tests/contact_drivetrain.rs`, conjugate contact): mean DTE within 0.2 % of
//! lumped8's, the two torsional modes (lumped8's eigen-analysis: 186.20 and
//! 682.48 Hz) ringing at 186.30 and 680.71 Hz (lumped8's time run: 186.30 and
//! 680.77 Hz). Rig A with its pinion bearing on a 5 kg housing
//! (`tests/contact_housing.rs`): the chain's closed-form modes across the LOA
//! 983.25 and 3473.73 Hz ring at 983.12 and 3473.41 Hz, and the static
//! deflection along it is F (k_b + k_h)/(k_b k_h) within 1e-5; seed 003's
//! four housings hold the pinion where lumped18's statics do (17.3511 vs
//! 17.3507 µm). Refused with
//! [`ContactError::Scene`] naming the element: bearings on the rotors, couplings
//! other than motor–pinion and gear–load (or any coupling when the drive acts
//! on the gears), extra inertias on links without a body, a drive on one
//! gear's link and a rotor on the other side.

pub mod flank;
pub mod model;
pub mod simulate;
pub mod tooth_law;
pub mod train;
pub mod world;

pub use flank::{ContactKind, FlankContact, FlankSide, MeshFlanks, Pose2};
pub use model::{
    BearingSet, CandidateSource, ContactModel, ContactOptions, DriveTrain, HousingBody, LoadedToothContact, PairForces,
    PairState, MAX_HOUSINGS,
};
pub use simulate::{simulate_contact, ContactRun, ContactRunOptions, ContactStats};
pub use train::{simulate_contact_train, simulate_contact_train_channels, ContactTrain, ContactTrainRun, TrainState};

use thiserror::Error;

/// Errors of the contact model.
#[derive(Debug, Error)]
pub enum ContactError {
    /// The scene describes something the contact model cannot take.
    #[error("{0}: {1}")]
    Scene(String, String),
    /// A parameter or option is out of range.
    #[error("contact model: {0}")]
    Invalid(String),
    /// Building the parameters through the lumped model failed.
    #[error(transparent)]
    Lumped(#[from] crate::lumped::LumpedError),
    /// The state became non-finite.
    #[error("the contact simulation diverged at t = {time_s:.6} s (non-finite state): try a smaller time step")]
    Diverged {
        /// Simulated time, s.
        time_s: f64,
    },
}
