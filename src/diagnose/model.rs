//! The model `diagnose` runs: a rig (possibly edited by effects), the options
//! the rig cannot hold (unbalance, a housing sensor, the calibration's stiffness
//! scale) and the recording's speed profile; simulated like `geartwin simulate`
//! (8× oversampled, decimated through the anti-aliasing filter) into the
//! recording's accelerometer channels at its sample times.

use super::effects::Shaft;
use super::DiagnoseError;
use crate::gear::{GearSpec, ToothFaults};
use crate::lumped::{
    lumped12_from_rig, simulate, HousingSensor, Lumped18, Lumped6, Lumped8, LumpedModel, MassUnbalance, SimOptions,
    SpeedSchedule,
};
use crate::scene::{Axis, ProbeKind, Rig};
use crate::signal::resample::decimate;
use crate::stiffness::TvmsOptions;

/// Oversampling of the model before decimation (as `geartwin simulate`).
pub const MODEL_OVERSAMPLE: usize = 8;
/// Settling time integrated and discarded before the first sample, s (as `geartwin simulate`).
pub const SETTLE_S: f64 = 0.1;

/// Which lumped model diagnoses (or generates): the models `geartwin simulate` runs.
pub use crate::app::simulate::ModelKind as ModelChoice;

/// A model to run: rig, options, speed profile.
#[derive(Debug, Clone)]
pub struct ModelSpec {
    /// The rig (effects edit it).
    pub rig: Rig,
    /// Mesh name.
    pub mesh: String,
    /// Model.
    pub model: ModelChoice,
    /// Mass unbalances (model option).
    pub unbalance: Vec<MassUnbalance>,
    /// Sensor on a flexible housing (model option).
    pub housing: Option<HousingSensor>,
    /// Nominal speed profile (from the recording's tacho).
    pub schedule: SpeedSchedule,
    /// Scale of the mesh stiffness (calibration; applied to both gears' Young's
    /// modulus, to which every term of the potential-energy TVMS is proportional).
    pub stiffness_scale: f64,
}

/// A simulated run in the recording's layout.
#[derive(Debug, Clone)]
pub struct SimSignals {
    /// Accelerometer channels (name, samples) at t_k = k / f_s.
    pub channels: Vec<(String, Vec<f64>)>,
    /// Tacho channel (1 at a pulse), same length.
    pub tacho: Vec<f64>,
}

impl SimSignals {
    /// The samples of channel `name`.
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        self.channels.iter().find(|(n, _)| n == name).map(|(_, x)| x.as_slice())
    }
}

impl ModelSpec {
    /// The nominal model of `rig`'s mesh `mesh`.
    pub fn nominal(rig: &Rig, mesh: &str, model: ModelChoice) -> Result<Self, DiagnoseError> {
        if rig.mesh(mesh).is_none() {
            return Err(DiagnoseError::Model(format!(
                "{}: no mesh `{mesh}`",
                rig.source().display()
            )));
        }
        Ok(ModelSpec {
            rig: rig.clone(),
            mesh: mesh.to_string(),
            model,
            unbalance: Vec::new(),
            housing: None,
            schedule: SpeedSchedule::default(),
            stiffness_scale: 1.0,
        })
    }

    fn mesh_index(&self) -> Result<usize, DiagnoseError> {
        self.rig
            .meshes
            .iter()
            .position(|m| m.spec.name == self.mesh)
            .ok_or_else(|| DiagnoseError::Model(format!("no mesh `{}`", self.mesh)))
    }

    /// The gear spec on `shaft`.
    pub fn gear_spec(&self, shaft: Shaft) -> Result<GearSpec, DiagnoseError> {
        let m = &self.rig.meshes[self.mesh_index()?].spec;
        Ok(match shaft {
            Shaft::Pinion => m.pinion.clone(),
            Shaft::Gear => m.gear.clone(),
        })
    }

    /// Teeth on `shaft`'s gear.
    pub fn teeth(&self, shaft: Shaft) -> Result<u32, DiagnoseError> {
        Ok(self.gear_spec(shaft)?.teeth)
    }

    /// The link carrying `shaft`'s gear.
    pub fn link_of(&self, shaft: Shaft) -> Result<String, DiagnoseError> {
        let name = self.gear_spec(shaft)?.name;
        self.rig
            .gear(&name)
            .map(|g| g.link.clone())
            .ok_or_else(|| DiagnoseError::Model(format!("no gear `{name}`")))
    }

    /// Edits the faults of `shaft`'s gear, in the mesh and in the gear list alike.
    pub fn faults_mut(&mut self, shaft: Shaft, edit: impl Fn(&mut ToothFaults)) {
        let Ok(i) = self.mesh_index() else { return };
        let spec = &mut self.rig.meshes[i].spec;
        let (name, faults) = match shaft {
            Shaft::Pinion => (spec.pinion.name.clone(), &mut spec.pinion_faults),
            Shaft::Gear => (spec.gear.name.clone(), &mut spec.gear_faults),
        };
        edit(faults);
        if let Some(g) = self.rig.gears.iter_mut().find(|g| g.spec.name == name) {
            edit(&mut g.faults);
        }
    }

    /// Sets the mesh damping ratio (calibration).
    pub fn set_mesh_damping_ratio(&mut self, zeta: f64) {
        if let Ok(i) = self.mesh_index() {
            self.rig.meshes[i].spec.damping_ratio = zeta;
        }
    }

    /// The mesh damping ratio.
    pub fn mesh_damping_ratio(&self) -> f64 {
        self.mesh_index().map_or(0.0, |i| self.rig.meshes[i].spec.damping_ratio)
    }

    /// The radial stiffness of `shaft`'s support (sum of its bearings' kyy), N/m.
    pub fn support_stiffness_n_per_m(&self, shaft: Shaft) -> Result<f64, DiagnoseError> {
        let link = self.link_of(shaft)?;
        Ok(self
            .rig
            .bearings_on(&link)
            .map(|b| match &b.stiffness {
                crate::scene::BearingStiffness::Linear(k) => k[(1, 1)],
                crate::scene::BearingStiffness::Hertz(_) => 0.0,
            })
            .sum())
    }

    /// The rig with the stiffness scale applied.
    fn scaled_rig(&self) -> Rig {
        let mut rig = self.rig.clone();
        let s = self.stiffness_scale;
        if (s - 1.0).abs() > 0.0 {
            for m in &mut rig.meshes {
                m.spec.pinion.material.youngs_modulus_pa *= s;
                m.spec.gear.material.youngs_modulus_pa *= s;
            }
            for g in &mut rig.gears {
                g.spec.material.youngs_modulus_pa *= s;
            }
        }
        rig
    }

    /// Runs the model for `samples` samples at `sample_rate_hz`.
    pub fn simulate(&self, samples: usize, sample_rate_hz: f64) -> Result<SimSignals, DiagnoseError> {
        let rig = self.scaled_rig();
        let tvms = TvmsOptions::default();
        let err =
            |e: crate::lumped::LumpedError| DiagnoseError::Model(format!("model of {}: {e}", rig.source().display()));
        match self.model {
            ModelChoice::Lumped6 => {
                let mut m = Lumped6::from_rig(&rig, &self.mesh, &tvms).map_err(err)?;
                m.set_speed_schedule(self.schedule);
                m.unbalance = self.unbalance.clone();
                self.run(&m, &rig, samples, sample_rate_hz)
            }
            ModelChoice::Lumped8 => {
                let mut m = Lumped8::from_rig(&rig, &self.mesh, &tvms).map_err(err)?;
                m.pair.set_speed_schedule(self.schedule);
                m.pair.unbalance = self.unbalance.clone();
                self.run(&m, &rig, samples, sample_rate_hz)
            }
            ModelChoice::Lumped12 => {
                let mut m = lumped12_from_rig(&rig, &self.mesh, &tvms).map_err(err)?;
                m.set_speed_schedule(self.schedule);
                m.unbalance = self.unbalance.clone();
                self.run(&m, &rig, samples, sample_rate_hz)
            }
            ModelChoice::Lumped18 => {
                // Seed 003's slicing, as `geartwin simulate --model lumped18`.
                let tvms = TvmsOptions {
                    slices: Some(20),
                    ..tvms
                };
                let mut m = Lumped18::from_rig(&rig, &self.mesh, &tvms).map_err(err)?;
                m.set_speed_schedule(self.schedule);
                m.unbalance = self.unbalance.clone();
                self.run(&m, &rig, samples, sample_rate_hz)
            }
        }
    }

    fn run<M: LumpedModel>(
        &self,
        model: &M,
        rig: &Rig,
        samples: usize,
        sample_rate_hz: f64,
    ) -> Result<SimSignals, DiagnoseError> {
        let fast = sample_rate_hz * MODEL_OVERSAMPLE as f64;
        let opts = SimOptions {
            settle_s: SETTLE_S,
            ..SimOptions::new(samples as f64 / sample_rate_hz, fast)
        };
        let sim = simulate(model, &opts).map_err(|e| DiagnoseError::Model(format!("simulation: {e}")))?;
        let rec = &sim.recording;
        let pinion_link = self.link_of(Shaft::Pinion)?;
        let mut channels = Vec::new();
        for p in rig.probes() {
            let ProbeKind::Accelerometer { link, axes, .. } = &p.kind else {
                continue;
            };
            let prefix = if *link == pinion_link {
                "acc".to_string()
            } else {
                housing_prefix(rig, link)
                    .filter(|pre| rec.samples(&format!("{pre}_acc_x")).is_some())
                    .map(|pre| format!("{pre}_acc"))
                    .ok_or_else(|| {
                        DiagnoseError::Model(format!(
                            "probe `{}` on link `{link}`: the model gives the pinion centre's (and lumped18 the housings') acceleration",
                            p.name
                        ))
                    })?
            };
            for (axis, name) in axes.iter().zip(&p.channels) {
                let a = match axis {
                    Axis::X => "x",
                    Axis::Y => "y",
                    Axis::Z => continue,
                };
                let fast_x = rec
                    .samples(&format!("{prefix}_{a}"))
                    .ok_or_else(|| DiagnoseError::Model(format!("the model gives no `{prefix}_{a}`")))?;
                let sensed = match &self.housing {
                    Some(h) => h.apply(fast_x, fast).map_err(|e| DiagnoseError::Model(e.to_string()))?,
                    None => fast_x.to_vec(),
                };
                let mut x = decimate(&sensed, MODEL_OVERSAMPLE)?;
                x.resize(samples, 0.0);
                channels.push((name.clone(), x));
            }
        }
        let tacho_fast = rec.samples("tacho").unwrap_or(&[]);
        let mut tacho: Vec<f64> = tacho_fast
            .chunks(MODEL_OVERSAMPLE)
            .map(|b| b.iter().copied().fold(0.0, f64::max))
            .collect();
        tacho.resize(samples, 0.0);
        Ok(SimSignals { channels, tacho })
    }
}

/// The lumped18 channel prefix (`pinion_housing_1`, …) of the housing whose
/// link is `link`, numbered by the axial order of the bearings on the gear's
/// link (as `Lumped18::from_rig` orders them).
fn housing_prefix(rig: &Rig, link: &str) -> Option<String> {
    let housing = rig.housings().iter().find(|h| h.link == link)?;
    let mesh = rig.meshes().first()?;
    for (gear, name) in [(&mesh.spec.pinion.name, "pinion"), (&mesh.spec.gear.name, "gear")] {
        let shaft_link = &rig.gear(gear)?.link;
        let mut zs: Vec<(f64, bool)> = rig
            .bearings_on(shaft_link)
            .map(|b| {
                let on = matches!(&b.support, crate::scene::Support::Housing(h) if *h == housing.name);
                (b.position_m.z, on)
            })
            .collect();
        zs.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(k) = zs.iter().position(|(_, on)| *on) {
            return Some(format!("{name}_housing_{}", k + 1));
        }
    }
    None
}
