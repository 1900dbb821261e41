//! The faults a gear's teeth can carry, as values (seed 000 §2.2–2.3, seed 003,
//! seed 004, seed 001 §IV). Each fault names its tooth; teeth are numbered
//! 0..z−1 in the order in which they pass through the mesh (rig A sheet).

use serde::{Deserialize, Serialize};

use super::crack::RootCrack;
use super::deviation::ProfileDeviation;
use super::pitting::Pit;

/// Which teeth a fault or deviation applies to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum TeethSelection {
    /// Every tooth of the gear.
    All,
    /// One tooth, by index 0..z−1.
    One(u32),
}

impl TeethSelection {
    /// Whether tooth `tooth` is selected.
    pub fn contains(&self, tooth: u32) -> bool {
        match self {
            TeethSelection::All => true,
            TeethSelection::One(t) => *t == tooth,
        }
    }
}

/// A broken or chipped tooth: the tooth is missing above a radius, over part of
/// the face width (seed 004's tooth fracture).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BrokenTooth {
    /// Radial height lost from the tip, m. A value ≥ the whole tooth height
    /// means the tooth is gone down to the root circle.
    pub height_lost_m: f64,
    /// Axial extent of the missing part, as fractions of the face width from the
    /// gear's left face z = 0: [start, end] with 0 ≤ start < end ≤ 1 (default [0, 1]).
    pub face_span: [f64; 2],
}

/// Geometric run-out of a gear: its toothing's centre sits off the axis of
/// rotation by `eccentricity_m` at angle `phase_rad` in the gear frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Eccentricity {
    /// Eccentricity e, m.
    pub eccentricity_m: f64,
    /// Phase φ_e, rad: angle of the offset from tooth 0's centre line towards
    /// tooth 1 (behind tooth 0 in the sense of rotation).
    pub phase_rad: f64,
}

/// Everything that makes a gear's teeth differ from the perfect involute gear.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ToothFaults {
    /// Root cracks, each on one tooth.
    pub cracks: Vec<(u32, RootCrack)>,
    /// Pits, each on one tooth (several per tooth allowed).
    pub pits: Vec<(u32, Pit)>,
    /// Broken or chipped teeth.
    pub broken: Vec<(u32, BrokenTooth)>,
    /// Profile deviations of the loaded flank, on one tooth or all.
    pub deviations: Vec<(TeethSelection, ProfileDeviation)>,
    /// Gear eccentricity (run-out), if any.
    pub eccentricity: Option<Eccentricity>,
}

impl ToothFaults {
    /// True when no tooth carries any fault or deviation.
    pub fn is_healthy(&self) -> bool {
        self.cracks.is_empty()
            && self.pits.is_empty()
            && self.broken.is_empty()
            && self.deviations.is_empty()
            && self.eccentricity.is_none()
    }

    /// Whether tooth `tooth` has a stiffness fault (crack, pit, breakage); deviations
    /// and eccentricity change the kinematics, not the stiffness.
    pub fn tooth_has_stiffness_fault(&self, tooth: u32) -> bool {
        self.cracks.iter().any(|(t, _)| *t == tooth)
            || self.pits.iter().any(|(t, _)| *t == tooth)
            || self.broken.iter().any(|(t, _)| *t == tooth)
    }
}
