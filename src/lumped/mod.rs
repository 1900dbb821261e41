//! Lumped-parameter gear-pair models (seed 000 §1, seed 002, seed 003) and
//! their analyses: modal analysis at the mean mesh stiffness, static
//! equilibrium under the operating torque, and time simulation sampled at a
//! recording's rate.
//!
//! Every model is built once from plain parameter blocks (SI) and a stiffness
//! source (the tabulated, pair-resolved TVMS); its state is a plain vector
//! y = [q, q̇] of generalised coordinates and velocities, which the solvers of
//! [`crate::solve`] advance. Models share the mesh element in [`mesh_force`]
//! and the coordinate convention written there (rig A sheet); lumped6 and
//! lumped8 can read it at the operating centre distance instead of the
//! nominal one ([`operating_mesh`]). Supports are linear spring-dampers, or
//! Hertzian ball bearings ([`ball_bearing`]) whose damping stays linear.
//! [`train`] assembles lumped6's elements over a whole train: any number of
//! shafts and meshes in the scene frame (`--model train`).

pub mod ball_bearing;
pub mod corner_contact;
pub mod eigen;
pub mod from_rig;
pub mod governor;
pub mod housing_sensor;
pub mod lumped12;
pub mod lumped18;
pub mod lumped6;
pub mod lumped8;
pub mod mesh_force;
pub mod operating_mesh;
pub mod pair_table;
pub mod params;
pub mod simulate;
pub mod spatial;
pub mod statics;
pub mod train;
mod train_from_rig;
pub mod unbalance;

pub use ball_bearing::BallBearing;
pub use eigen::{modes, Modes};
pub use from_rig::lumped12_from_rig;
pub use governor::SpeedGovernor;
pub use housing_sensor::HousingSensor;
pub use lumped12::{Lumped12, Lumped12Params, TwoBearings};
pub use lumped18::{housing_channel_prefix, Lumped18, Lumped18Params, ShaftSupports, HOUSING_CHANNELS};
pub use lumped6::{Lumped6, Lumped6Params};
pub use lumped8::{Lumped8, Lumped8Params};
pub use mesh_force::{Approach, ApproachParts, MeshCoupling, MeshLoad, StiffnessSource, SwitchTable};
pub use operating_mesh::{MeshGeometryChoice, OperatingMesh, OperatingMeshOptions, WorkingGeometry};
pub(crate) use params::positive;
pub use params::{
    equivalent_mass_kg, rig_a_mesh_spec, GearBody, MeshParams, OperatingPoint, RadialSupport, SpeedSchedule,
    TorsionalCoupling,
};
pub use simulate::{
    simulate, simulate_with_motion, AccelerationSampling, InitialState, IntegratorChoice, SimOptions, Simulation,
};
pub use spatial::{SpatialBall, SpatialPair, SpatialParams};
pub use statics::{static_equilibrium, StaticOptions, StaticSolution};
pub use train::{simulate_train_channels, LumpedTrain};
pub use unbalance::{MassUnbalance, UnbalanceForm, UnbalancedBody};

use nalgebra::{DMatrix, DVector};
use thiserror::Error;

use crate::gear::GeometryError;
use crate::solve::{OdeSystem, SolveError};

/// Errors of model construction and analysis.
#[derive(Debug, Error)]
pub enum LumpedError {
    /// A parameter is out of its physical range.
    #[error("invalid model parameter: {0}")]
    Invalid(String),
    /// The gear geometry cannot be built.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// The integration failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// The simulated recording could not be assembled.
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
    /// A linear-algebra step failed (singular matrix).
    #[error("linear algebra: {0}")]
    Linear(String),
}

/// What a model reports at one instant (the recording's raw channels).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Probes {
    /// Pinion-centre acceleration across the LOA (x), m/s².
    pub pinion_acc_x: f64,
    /// Pinion-centre acceleration along the LOA (y), m/s².
    pub pinion_acc_y: f64,
    /// Dynamic transmission error as the flank approach δ along the LOA, m
    /// (at the mid-plane for sliced models).
    pub dte_m: f64,
    /// Total normal mesh force, N.
    pub mesh_force_n: f64,
    /// Pinion angle Ω t + θ_p, rad (0 at tooth 0 on the pitch point).
    pub pinion_angle_rad: f64,
}

/// A lumped model: an ODE system y = [q, q̇] with its linearisation.
pub trait LumpedModel: OdeSystem {
    /// Names of the generalised coordinates q, in state order.
    fn dof_names(&self) -> Vec<String>;
    /// Number of generalised coordinates.
    fn dofs(&self) -> usize {
        self.dim() / 2
    }
    /// Mass matrix M (kg, kg·m²), symmetric positive definite.
    fn mass_matrix(&self) -> DMatrix<f64>;
    /// Stiffness K and damping C of the model linearised with the mesh at its
    /// mean stiffness and in full contact (no friction, no gyroscopic terms),
    /// Hertzian ball bearings at their tangent stiffness under the static load.
    fn linear_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>);
    /// Constant external generalised forces (the torques), N or N·m.
    fn external_force(&self) -> DVector<f64>;
    /// The rigid-body modes (free rotation of the drive train), in q.
    fn rigid_modes(&self) -> Vec<DVector<f64>>;
    /// The mesh element.
    fn mesh(&self) -> &MeshCoupling;
    /// Operating point.
    fn operating(&self) -> &OperatingPoint;
    /// Probe values at (t, y), given dy = f(t, y).
    fn probes(&self, t: f64, y: &[f64], dy: &[f64]) -> Probes;
    /// Model-specific channels beyond [`Probes`]: (name, quantity, unit) (default none).
    fn extra_channels(&self) -> Vec<(String, String, String)> {
        Vec::new()
    }
    /// Appends the values of `extra_channels` at (t, y) to `out`.
    fn extra_probes(&self, _t: f64, _y: &[f64], _dy: &[f64], _out: &mut Vec<f64>) {}
    /// The gear pair's in-plane motion at (t, y) in the line-of-action frame,
    /// for logging and rendering (`motion::MeshPlacement` turns it into world
    /// poses): x_p, y_p, x_g, y_g as they are, the angles as the nominal
    /// rotation plus the vibration, Ω t + θ_p and −Ω t R_bp/R_bg + θ_g (rolling
    /// without deflection keeps R_bp θ_p + R_bg θ_g = 0). Coordinates are found
    /// by their names (`x_p`, `y_p`, `theta_p`, `x_g`, `y_g`, `theta_g`, which
    /// every model has); tilts of the spatial models are left out.
    fn pair_motion(&self, t: f64, y: &[f64]) -> crate::motion::PairMotion {
        let names = self.dof_names();
        let q = |name: &str| {
            names
                .iter()
                .position(|n| n == name)
                .and_then(|i| y.get(i))
                .copied()
                .unwrap_or(0.0)
        };
        let phi = self.operating().pinion_speed_rad_s * t;
        let ratio = self.mesh().pinion_base_radius_m / self.mesh().gear_base_radius_m;
        crate::motion::PairMotion {
            time_s: t,
            pinion: crate::motion::PlanarMotion {
                x_m: q("x_p"),
                y_m: q("y_p"),
                angle_rad: phi + q("theta_p"),
            },
            gear: crate::motion::PlanarMotion {
                x_m: q("x_g"),
                y_m: q("y_g"),
                angle_rad: -phi * ratio + q("theta_g"),
            },
        }
    }
}
