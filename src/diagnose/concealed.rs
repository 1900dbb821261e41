//! Concealed-effect recordings of rig A (issue 5 §5): made by a model of
//! higher fidelity than the one that diagnoses them (lumped18 on
//! `assets/recordings/rig_a_lumped18.urdf`: tilting discs, the mesh in 20
//! slices, bearing housings), each with zero, one or two catalogue effects
//! switched on through the catalogue, a slow speed drift of the drive and
//! white measurement noise, written in the rig A recording format.
//!
//! Noise: Gaussian, the same standard deviation on every accelerometer channel
//! (one sensor's noise floor), a stated fraction of the noise-free `acc_y` RMS.
//! The generator is deterministic (a seeded xorshift64* with Box–Muller
//! normals: Marsaglia 2003, J. Stat. Softw. 8(14); Vigna 2016, ACM TOMS 42(4)).

use super::effects::{Effect, Shaft};
use super::model::{ModelChoice, ModelSpec, SimSignals};
use super::DiagnoseError;
use crate::lumped::{SpeedSchedule, UnbalanceForm};
use crate::record::{ChannelMeta, OperatingPoint, Recording, TACHO_QUANTITY};
use crate::scene::Rig;
use crate::signal::indicators::rms;

/// One concealed case.
#[derive(Debug, Clone)]
pub struct Case {
    /// Case name (file stem).
    pub name: &'static str,
    /// Effects switched on (none for a control).
    pub effects: Vec<Effect>,
    /// Noise standard deviation as a fraction of the noise-free acc_y RMS.
    pub noise_fraction: f64,
    /// Speed drift c₁, c₂, c₃ of Ω(t) − Ω (rad/s², rad/s³, rad/s⁴).
    pub drift: [f64; 3],
    /// Noise seed.
    pub seed: u64,
}

/// Drifts of a few tenths of a percent over 4 s, as a speed-controlled drive
/// wanders (Ω = 188.5 rad/s): slow ramps and a slow bend.
const DRIFTS: [[f64; 3]; 4] = [
    [0.25, 0.0, 0.0],
    [-0.2, 0.05, 0.0],
    [0.1, 0.08, -0.02],
    [-0.3, 0.0, 0.015],
];

/// The shipped case set (≥ 12, two controls), each effect hidden in the raw
/// waveform: its noise-free waveform's RMS (the case less the same run
/// without it) under the noise's σ on every channel, with both generator
/// contact laws (`examples/concealment`, README "Concealment"). The small
/// effects (run-outs, cracks, the ISO G16 mass centre) are under 0.6 σ at
/// 10 % noise. The larger ones are given the noise that hides them at about
/// 0.7 σ on the worse of the two laws (session 11): the pit 40 %, the
/// breakage 30 %, the rotating-force unbalance 20 %, and the effects that
/// reshape every mesh line (support 130 %, housing 185 %, friction 225 % of
/// the acc_y RMS), which change the whole waveform by 20–155 % of its RMS.
/// The synchronous average, not the raw waveform, shows them: 120 pinion
/// revolutions take the noise down 21 dB on every order line.
pub fn cases() -> Vec<Case> {
    use Shaft::*;
    let c = |name, effects, noise_fraction, i: usize| Case {
        name,
        effects,
        noise_fraction,
        drift: DRIFTS[i % DRIFTS.len()],
        seed: 0x9e37_79b9_7f4a_7c15 ^ (i as u64 + 1),
    };
    vec![
        c("control_a", vec![], 0.10, 0),
        c("control_b", vec![], 0.20, 1),
        c(
            "eccentricity_pinion",
            vec![Effect::GearEccentricity {
                shaft: Pinion,
                eccentricity_m: 6e-6,
                phase_rad: 40f64.to_radians(),
            }],
            0.10,
            2,
        ),
        c(
            "eccentricity_gear",
            vec![Effect::GearEccentricity {
                shaft: Gear,
                eccentricity_m: 6e-6,
                phase_rad: 200f64.to_radians(),
            }],
            0.10,
            3,
        ),
        c(
            "crack_pinion",
            vec![Effect::ToothCrack {
                shaft: Pinion,
                tooth: 7,
                // 0.8 mm is below what 4 s of averaging at 10 % noise shows
                // (sideband family Z = 3.4 against the 5 of `locate`); 1.2 mm
                // gives Z = 8.5 (smallest located ≈ 1.0 mm, Z ∝ depth^2.3).
                depth_m: 1.2e-3,
            }],
            0.10,
            4,
        ),
        c(
            "crack_gear",
            vec![Effect::ToothCrack {
                shaft: Gear,
                tooth: 30,
                depth_m: 1.5e-3,
            }],
            0.10,
            5,
        ),
        c(
            "pitting_pinion",
            vec![Effect::ToothPitting {
                shaft: Pinion,
                tooth: 12,
                area_m2: 8e-6,
            }],
            0.40,
            6,
        ),
        c(
            "breakage_pinion",
            vec![Effect::ToothBreakage {
                shaft: Pinion,
                tooth: 17,
                height_lost_m: 0.6e-3,
            }],
            0.30,
            7,
        ),
        c(
            "unbalance_pinion",
            vec![Effect::MassUnbalance {
                shaft: Pinion,
                unbalance_kg_m: 0.02,
                phase_rad: 120f64.to_radians(),
                form: UnbalanceForm::RotatingForce,
            }],
            0.20,
            8,
        ),
        c(
            "support_pinion",
            vec![Effect::SupportStiffness {
                shaft: Pinion,
                k_n_per_m: 6e7,
            }],
            1.30,
            9,
        ),
        c(
            "housing",
            vec![Effect::HousingFlexibility {
                frequency_hz: 4200.0,
                damping_ratio: 0.04,
            }],
            1.85,
            10,
        ),
        c("friction", vec![Effect::ToothFriction { coefficient: 0.05 }], 2.25, 11),
        c(
            "eccentricity_and_crack",
            vec![
                Effect::GearEccentricity {
                    shaft: Pinion,
                    eccentricity_m: 4e-6,
                    phase_rad: 300f64.to_radians(),
                },
                Effect::ToothCrack {
                    shaft: Gear,
                    tooth: 50,
                    depth_m: 1.5e-3,
                },
            ],
            0.10,
            12,
        ),
        c(
            "unbalance_mass_centre_pinion",
            vec![Effect::MassUnbalance {
                shaft: Pinion,
                // ISO 21940 G16 for the 0.22 kg pinion at 1800 rpm: its mass
                // centre 91 µm off the axis; its order-1 line is 2.5e-4 m/s²,
                // its mesh sidebands ~2 m/s² (`lumped::unbalance`).
                unbalance_kg_m: 2e-5,
                phase_rad: 250f64.to_radians(),
                form: UnbalanceForm::MassCentre,
            }],
            0.10,
            13,
        ),
    ]
}

/// The short control shipped under `assets/recordings/` for the CI tests
/// (`tests/diagnose_rig_a.rs`): 2 s (60 pinion and 16 gear revolutions), so
/// that its diagnosis runs in seconds. The eccentricity the CI tests find is
/// the 4 s `eccentricity_pinion` case of [`cases`], shipped as
/// `assets/recordings/eccentricity_pinion.csv.gz`: at 2 s the held-out half
/// does not confirm a pinion eccentricity (see the README's open issues).
pub fn ci_cases() -> Vec<Case> {
    vec![Case {
        name: "rig_a_control_2s",
        effects: vec![],
        noise_fraction: 0.10,
        drift: DRIFTS[1],
        seed: 0x51_7cc1_b727_220a,
    }]
}

/// A seeded xorshift64* generator of standard normal numbers.
pub struct Normal {
    state: u64,
    spare: Option<f64>,
}

impl Normal {
    /// A generator from `seed` (0 is replaced by a fixed non-zero state).
    pub fn new(seed: u64) -> Self {
        Normal {
            state: if seed == 0 { 0x2545_f491_4f6c_dd1d } else { seed },
            spare: None,
        }
    }
    fn uniform(&mut self) -> f64 {
        self.state ^= self.state >> 12;
        self.state ^= self.state << 25;
        self.state ^= self.state >> 27;
        let x = self.state.wrapping_mul(0x2545_f491_4f6c_dd1d);
        ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// The next N(0, 1) number.
    pub fn sample(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let r = (-2.0 * u.ln()).sqrt();
        let t = std::f64::consts::TAU * v;
        self.spare = Some(r * t.sin());
        r * t.cos()
    }
}

/// The noise-free run of `case` on `rig` (the lumped18 scene).
pub fn clean_run(rig: &Rig, case: &Case, duration_s: f64, sample_rate_hz: f64) -> Result<SimSignals, DiagnoseError> {
    clean_run_with_contact(rig, case, duration_s, sample_rate_hz, true)
}

/// [`clean_run`] with the generator's contact law chosen: tip-corner
/// (extended) contact of the loaded teeth (`true`, the default) or conjugate
/// contact on the path of contact only (`false`), as the seed papers' models
/// and most lumped models outside geartwin have it.
pub fn clean_run_with_contact(
    rig: &Rig,
    case: &Case,
    duration_s: f64,
    sample_rate_hz: f64,
    corner_contact: bool,
) -> Result<SimSignals, DiagnoseError> {
    let mesh = rig
        .meshes()
        .first()
        .map(|m| m.spec.name.clone())
        .ok_or_else(|| DiagnoseError::Model("the scene has no mesh".into()))?;
    let mut spec = ModelSpec::nominal(rig, &mesh, ModelChoice::Lumped18)?;
    spec.set_corner_contact(corner_contact);
    spec.schedule = SpeedSchedule {
        angle_at_zero_rad: 0.0,
        drift: [case.drift[0], case.drift[1], case.drift[2], 0.0],
    };
    for e in &case.effects {
        e.apply(&mut spec)?;
    }
    spec.simulate((duration_s * sample_rate_hz).round() as usize, sample_rate_hz)
}

/// The noise-free waveform of `case`'s effects on every channel: the clean
/// run less the same run without its effects (same drift).
pub struct EffectWaveforms {
    /// Per channel: its name, the effect's waveform d(t) and the run without
    /// the effects.
    pub channels: Vec<(String, Vec<f64>, Vec<f64>)>,
    /// The case's noise σ (its fraction of the clean acc_y RMS), m/s².
    pub sigma: f64,
}

/// [`EffectWaveforms`] of `case` over `duration_s`.
pub fn effect_waveforms(
    rig: &Rig,
    case: &Case,
    duration_s: f64,
    sample_rate_hz: f64,
    corner_contact: bool,
) -> Result<EffectWaveforms, DiagnoseError> {
    let with = clean_run_with_contact(rig, case, duration_s, sample_rate_hz, corner_contact)?;
    let healthy = Case {
        effects: Vec::new(),
        ..case.clone()
    };
    let without = clean_run_with_contact(rig, &healthy, duration_s, sample_rate_hz, corner_contact)?;
    let channels = with
        .channels
        .iter()
        .filter_map(|(name, x)| {
            let y = without.channel(name)?;
            Some((name.clone(), x.iter().zip(y).map(|(a, b)| a - b).collect(), y.to_vec()))
        })
        .collect();
    Ok(EffectWaveforms {
        channels,
        sigma: case.noise_fraction * rms(with.channel("acc_y").unwrap_or(&[])),
    })
}

impl EffectWaveforms {
    /// RMS(d)/σ on the channel where it is largest, and that channel's name
    /// (0 and none for a control).
    pub fn raw_ratio(&self) -> (f64, String) {
        self.channels
            .iter()
            .map(|(name, d, _)| (rms(d) / self.sigma, name.clone()))
            .fold((0.0, String::new()), |a, b| if b.0 > a.0 { b } else { a })
    }
}

/// How far `case`'s effect stands out of its noise in the raw waveform: the
/// RMS of its noise-free waveform ([`effect_waveforms`]) over the noise σ, on
/// the channel where it is largest, with that channel's name. Under 1 is an
/// SNR below 0 dB per sample (issue 5 §5: "not visible in the raw
/// waveform"). A control gives 0.
pub fn raw_waveform_ratio(
    rig: &Rig,
    case: &Case,
    duration_s: f64,
    sample_rate_hz: f64,
    corner_contact: bool,
) -> Result<(f64, String), DiagnoseError> {
    Ok(effect_waveforms(rig, case, duration_s, sample_rate_hz, corner_contact)?.raw_ratio())
}

/// The recording of `case`: the clean run plus noise, with rig A's sidecar data.
pub fn recording(rig: &Rig, clean: &SimSignals, case: &Case, sample_rate_hz: f64) -> Result<Recording, DiagnoseError> {
    let d = rig.drive();
    let mut op = OperatingPoint {
        rig: Some("rig_a".into()),
        pinion_speed_rpm: Some(d.speed_rad_per_s * 60.0 / std::f64::consts::TAU),
        pinion_torque_nm: Some(d.torque_n_m),
        ..OperatingPoint::default()
    };
    op.extra.insert("concealed_case".into(), case.name.into());
    let mut rec = Recording::new(sample_rate_hz, op).map_err(|e| DiagnoseError::Input(e.to_string()))?;
    let reference = clean.channel("acc_y").unwrap_or(&[]);
    let rms = (reference.iter().map(|v| v * v).sum::<f64>() / reference.len().max(1) as f64).sqrt();
    let sigma = case.noise_fraction * rms;
    let mut rng = Normal::new(case.seed);
    for (name, x) in &clean.channels {
        let axis = name.rsplit('_').next().filter(|a| *a == "x" || *a == "y");
        let meta = ChannelMeta {
            probe: Some("pinion_bearing".into()),
            axis: axis.map(str::to_string),
            quantity: Some("acceleration".into()),
            unit: Some("m/s^2".into()),
            ..ChannelMeta::default()
        };
        let noisy: Vec<f64> = x.iter().map(|v| v + sigma * rng.sample()).collect();
        rec.push_channel(name.as_str(), meta, noisy)
            .map_err(|e| DiagnoseError::Input(e.to_string()))?;
    }
    let tacho = ChannelMeta {
        quantity: Some(TACHO_QUANTITY.into()),
        shaft: Some("pinion".into()),
        pulses_per_rev: Some(1),
        ..ChannelMeta::default()
    };
    rec.push_channel("tacho", tacho, clean.tacho.clone())
        .map_err(|e| DiagnoseError::Input(e.to_string()))?;
    Ok(rec)
}
