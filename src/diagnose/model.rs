//! The model `diagnose` runs: a rig (possibly edited by effects), the options
//! the rig cannot hold (unbalance, a housing sensor, the calibration's stiffness
//! scale) and the recording's speed profile; simulated like `geartwin simulate`
//! (8× oversampled, decimated through the anti-aliasing filter) into the
//! recording's accelerometer channels at its sample times, but with the
//! accelerations sampled as interval means ([`AccelerationSampling::IntervalMean`]):
//! point samples of the mesh force's jumps moved by whole fast samples with
//! sub-sample shifts of the contact switches, which made two runs that differ
//! by a micrometre of eccentricity differ by one-sample pulses in a random
//! third of the revolutions — larger than the eccentricity's own response at
//! most orders, different on the two halves of a recording, and reproducible
//! only by a model that shares the generator's sample grid.

use super::effects::Shaft;
use super::DiagnoseError;
use crate::gear::{GearSpec, MeshGeometry, MeshSpec, ProfileDeviation, TeethSelection, ToothFaults};
use crate::lumped::{
    housing_channel_prefix, lumped12_from_rig, simulate, AccelerationSampling, HousingSensor, Lumped18, Lumped6,
    Lumped8, LumpedModel, MassUnbalance, SimOptions, SpeedSchedule,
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
    /// Delay of the accelerometer channels behind the tacho, s (calibration,
    /// default 0): the acquisition's timing between the tacho edge and the
    /// converters, which no model of the rig holds (see [`super::calibrate`]).
    pub delay_s: f64,
}

/// Scales every gear's Young's modulus, in the meshes and in the gear list
/// alike, by `s`: every term of the potential-energy TVMS is proportional to
/// it, so the mesh stiffness scales by `s`.
pub(crate) fn scale_mesh_stiffness(rig: &mut Rig, s: f64) {
    for m in &mut rig.meshes {
        m.spec.pinion.material.youngs_modulus_pa *= s;
        m.spec.gear.material.youngs_modulus_pa *= s;
    }
    for g in &mut rig.gears {
        g.spec.material.youngs_modulus_pa *= s;
    }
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
            delay_s: 0.0,
        })
    }

    fn mesh_index(&self) -> Result<usize, DiagnoseError> {
        self.rig
            .meshes
            .iter()
            .position(|m| m.spec.name == self.mesh)
            .ok_or_else(|| DiagnoseError::Model(format!("no mesh `{}`", self.mesh)))
    }

    /// The spec of the diagnosed mesh.
    pub fn mesh_spec(&self) -> Result<&MeshSpec, DiagnoseError> {
        Ok(&self.rig.meshes()[self.mesh_index()?].spec)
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

    /// Sets the diagnosed mesh's contact law: tip-corner (extended) contact of
    /// the loaded teeth beyond the path of contact (`lumped::corner_contact`),
    /// or conjugate contact on the path only, as the seed papers' models
    /// (calibration, [`super::calibrate::calibrate_contact`]); the models read
    /// it from the rig (`<mesh contact=…>`, tip-corner by default).
    pub fn set_corner_contact(&mut self, on: bool) {
        if let Ok(i) = self.mesh_index() {
            self.rig.meshes[i].tip_corner_contact = on;
        }
    }

    /// The diagnosed mesh's contact law (true: tip-corner contact).
    pub fn corner_contact(&self) -> bool {
        self.mesh_index()
            .map_or(true, |i| self.rig.meshes[i].tip_corner_contact)
    }

    /// Gives every tooth of both gears of the diagnosed mesh the same linear
    /// tip relief, C_a = `c_a_m` over the roll length `length_m`
    /// ([`ProfileDeviation::TipRelief`]), replacing a relief of every tooth
    /// set before (calibration, [`super::calibrate::tip_relief`]).
    pub fn set_tip_relief(&mut self, c_a_m: f64, length_m: f64) {
        for shaft in [Shaft::Pinion, Shaft::Gear] {
            self.faults_mut(shaft, |f| {
                f.deviations
                    .retain(|(t, d)| !(*t == TeethSelection::All && matches!(d, ProfileDeviation::TipRelief { .. })));
                f.deviations
                    .push((TeethSelection::All, ProfileDeviation::TipRelief { c_a_m, length_m }));
            });
        }
    }

    /// Whether a tooth of the diagnosed mesh carries a tip relief (the scene's
    /// or the calibration's).
    pub fn has_tip_relief(&self) -> bool {
        self.mesh_spec().is_ok_and(|m| {
            [&m.pinion_faults, &m.gear_faults].iter().any(|f| {
                f.deviations
                    .iter()
                    .any(|(_, d)| matches!(d, ProfileDeviation::TipRelief { .. }))
            })
        })
    }

    /// The roll length of a long tip relief, m: from the highest point of
    /// single tooth contact to the tip, (ε_α − 1) p_b (Niemann & Winter,
    /// Maschinenelemente II §21.2.4: a long relief for gears that run near
    /// their design load; a short one is half of it).
    pub fn long_tip_relief_m(&self) -> Result<f64, DiagnoseError> {
        let m = self.mesh_spec()?;
        let g = MeshGeometry::new(&m.pinion, &m.gear, m.centre_distance_m)
            .map_err(|e| DiagnoseError::Model(format!("mesh `{}`: {e}", self.mesh)))?;
        Ok((g.contact_ratio() - 1.0) * g.pinion.base_pitch_m)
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
        scale_mesh_stiffness(&mut rig, self.stiffness_scale);
        rig
    }

    /// Runs the model for `samples` samples at `sample_rate_hz`.
    pub fn simulate(&self, samples: usize, sample_rate_hz: f64) -> Result<SimSignals, DiagnoseError> {
        super::profile::MODEL_RUNS.time(samples, || self.simulate_untimed(samples, sample_rate_hz))
    }

    fn simulate_untimed(&self, samples: usize, sample_rate_hz: f64) -> Result<SimSignals, DiagnoseError> {
        let rig = self.scaled_rig();
        let tvms = TvmsOptions::default();
        let err =
            |e: crate::lumped::LumpedError| DiagnoseError::Model(format!("model of {}: {e}", rig.source().display()));
        match self.model {
            ModelChoice::Contact => Err(DiagnoseError::Model(
                "the contact model cannot diagnose yet: it runs at constant speed (no speed schedule) and \
                 its unbalance is the mass-centre form only; diagnose with lumped6, lumped8, lumped12 or lumped18"
                    .into(),
            )),
            ModelChoice::Train => Err(DiagnoseError::Model(
                "the multi-mesh train cannot diagnose yet: diagnose with lumped6, lumped8, lumped12 or lumped18".into(),
            )),
            ModelChoice::Lumped6 => {
                let mut m = super::profile::MODEL_BUILDS
                    .time(0, || Lumped6::from_rig(&rig, &self.mesh, &tvms))
                    .map_err(err)?;
                m.set_speed_schedule(self.schedule);
                m.unbalance.extend(self.unbalance.iter().cloned());
                self.run(&m, &rig, samples, sample_rate_hz)
            }
            ModelChoice::Lumped8 => {
                let mut m = super::profile::MODEL_BUILDS
                    .time(0, || Lumped8::from_rig(&rig, &self.mesh, &tvms))
                    .map_err(err)?;
                m.pair.set_speed_schedule(self.schedule);
                m.pair.unbalance.extend(self.unbalance.iter().cloned());
                self.run(&m, &rig, samples, sample_rate_hz)
            }
            ModelChoice::Lumped12 => {
                let mut m = super::profile::MODEL_BUILDS
                    .time(0, || lumped12_from_rig(&rig, &self.mesh, &tvms))
                    .map_err(err)?;
                m.set_speed_schedule(self.schedule);
                m.unbalance.extend(self.unbalance.iter().cloned());
                self.run(&m, &rig, samples, sample_rate_hz)
            }
            ModelChoice::Lumped18 => {
                // Seed 003's slicing, as `geartwin simulate --model lumped18`.
                let tvms = TvmsOptions {
                    slices: Some(20),
                    ..tvms
                };
                let mut m = super::profile::MODEL_BUILDS
                    .time(0, || Lumped18::from_rig(&rig, &self.mesh, &tvms))
                    .map_err(err)?;
                m.set_speed_schedule(self.schedule);
                m.unbalance.extend(self.unbalance.iter().cloned());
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
            acceleration: AccelerationSampling::IntervalMean,
            ..SimOptions::new(samples as f64 / sample_rate_hz, fast)
        };
        let sim = super::profile::INTEGRATIONS
            .time(samples, || simulate(model, &opts))
            .map_err(|e| DiagnoseError::Model(format!("simulation: {e}")))?;
        super::profile::SOLVER_STEPS.fetch_add(sim.stats.steps as u64, std::sync::atomic::Ordering::Relaxed);
        super::profile::RHS_EVALS.fetch_add(sim.stats.rhs_evals as u64, std::sync::atomic::Ordering::Relaxed);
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
                let gear_link = self.link_of(Shaft::Gear)?;
                housing_channel_prefix(rig, link, &pinion_link, &gear_link)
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
                if self.delay_s != 0.0 {
                    x = delayed(&x, self.delay_s * sample_rate_hz);
                }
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

/// `x` delayed by `d` samples (any real d): the band-limited shift, a linear
/// phase e^{−iωd} on the spectrum of the record zero-padded to twice its length
/// (so that nothing wraps around its ends).
pub fn delayed(x: &[f64], d: f64) -> Vec<f64> {
    use rustfft::num_complex::Complex64;
    let n = x.len();
    if n == 0 {
        return Vec::new();
    }
    let m = (2 * n).next_power_of_two();
    let mut planner = rustfft::FftPlanner::<f64>::new();
    let mut buf: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    buf.resize(m, Complex64::new(0.0, 0.0));
    planner.plan_fft_forward(m).process(&mut buf);
    for (k, c) in buf.iter_mut().enumerate() {
        // Signed frequency index; the Nyquist bin gets the real part of its shift.
        let f = if k <= m / 2 { k as f64 } else { k as f64 - m as f64 };
        let w = -std::f64::consts::TAU * f * d / m as f64;
        *c *= if k == m / 2 {
            Complex64::new(w.cos(), 0.0)
        } else {
            Complex64::from_polar(1.0, w)
        };
    }
    planner.plan_fft_inverse(m).process(&mut buf);
    buf.iter().take(n).map(|c| c.re / m as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Band-limited shift of a tone at 0.2 f_s: exact but for the ends; the
    /// interior error stays below 1e-6 of the amplitude (padding keeps the
    /// circular wrap out, and the tone's leakage is what is left).
    const SHIFT_TOLERANCE: f64 = 1e-3;

    #[test]
    fn delayed_shifts_a_tone_by_a_fraction_of_a_sample() {
        let w = std::f64::consts::TAU * 0.2;
        let x: Vec<f64> = (0..4096).map(|k| (w * k as f64).sin()).collect();
        let y = delayed(&x, 0.37);
        for (k, v) in y.iter().enumerate().take(3500).skip(500) {
            let expected = (w * (k as f64 - 0.37)).sin();
            assert!((v - expected).abs() < SHIFT_TOLERANCE, "sample {k}: {v} vs {expected}");
        }
    }
}
