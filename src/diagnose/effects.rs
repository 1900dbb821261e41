//! The physics catalogue (DESIGN.md contract 4): each effect is a value with a
//! fixed name, named parameters in stated units, a way to switch it on in a
//! model ([`Effect::apply`] edits a [`ModelSpec`]: the typed `Rig` where the
//! scene already describes the physics, a model option where it does not)
//! and the signature it leaves in a recording ([`CatalogueEntry::signature`]).
//!
//! Tooth numbering is rig A's (`../shared/rigs/rig_a.md`): tooth k's centre line
//! crosses the pitch point at shaft angle 2πk/z after a tacho pulse.

use std::f64::consts::PI;

use nalgebra::Matrix2;
use serde_json::{json, Map, Value};

use super::model::ModelSpec;
use super::DiagnoseError;
use crate::gear::{
    BrokenTooth, CrackPath, Eccentricity, FaceProfile, Pit, ProfileDeviation, RootCrack, TeethSelection,
};
use crate::lumped::{HousingSensor, MassUnbalance, UnbalanceForm, UnbalancedBody};
use crate::scene::BearingStiffness;

/// A shaft of the gear pair, by the gear it carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shaft {
    /// The pinion's (driving) shaft.
    Pinion,
    /// The gear's (driven) shaft.
    Gear,
}

impl Shaft {
    /// Its name in reports (`pinion`, `gear`).
    pub fn name(self) -> &'static str {
        match self {
            Shaft::Pinion => "pinion",
            Shaft::Gear => "gear",
        }
    }
    /// Both shafts.
    pub const BOTH: [Shaft; 2] = [Shaft::Pinion, Shaft::Gear];
}

/// Root-crack angle used for `tooth_crack`: 45° from the tooth centre line,
/// straight, across the whole face, from the default start point (the rig A
/// cracked scene's crack; seed 000 §2.2 uses 45° in its crack cases).
pub const CRACK_ANGLE_RAD: f64 = PI / 4.0;
/// Radial extent of a `tooth_pitting` pit along the profile, m: a 2 mm band
/// about the pitch circle (seed 000 §2.3's pits are a few mm long); its width
/// across the face is area / 2 mm, its depth 0.2 mm.
pub const PIT_LENGTH_M: f64 = 2.0e-3;
/// Depth of a `tooth_pitting` pit, m (seed 000 §2.3: shallow pits of 0.1–0.5 mm).
pub const PIT_DEPTH_M: f64 = 0.2e-3;

/// One effect with its parameter values (SI inside; report units in `parameters`).
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// A support stiffness other than the scene's (both radial directions), N/m.
    SupportStiffness { shaft: Shaft, k_n_per_m: f64 },
    /// The sensor sits on a flexible housing (mode f, ζ between bearing and sensor).
    HousingFlexibility { frequency_hz: f64, damping_ratio: f64 },
    /// Geometric run-out e (m) of a gear at phase φ (rad, from tooth 0's centre line).
    GearEccentricity {
        shaft: Shaft,
        eccentricity_m: f64,
        phase_rad: f64,
    },
    /// Mass unbalance U (kg·m) at phase φ (rad, from tooth 0's centre line),
    /// as a rotating force or as the body's mass centre off its axis
    /// ([`crate::lumped::unbalance`]).
    MassUnbalance {
        shaft: Shaft,
        unbalance_kg_m: f64,
        phase_rad: f64,
        form: UnbalanceForm,
    },
    /// Torsional modes of motor, coupling and load (Hz): catalogue only.
    DrivetrainTorsion { frequencies_hz: Vec<f64> },
    /// A straight root crack of depth (m) on one tooth.
    ToothCrack { shaft: Shaft, tooth: u32, depth_m: f64 },
    /// A pit of area (m²) on one tooth's loaded flank about the pitch circle.
    ToothPitting { shaft: Shaft, tooth: u32, area_m2: f64 },
    /// A chipped tooth: height lost from the tip (m) across the whole face.
    ToothBreakage {
        shaft: Shaft,
        tooth: u32,
        height_lost_m: f64,
    },
    /// Profile slope f_Hα and form (crowning C_α) deviation of every tooth of a gear, m.
    ProfileDeviation { shaft: Shaft, slope_m: f64, form_m: f64 },
    /// Coulomb tooth friction coefficient.
    ToothFriction { coefficient: f64 },
    /// Nonlinear (Hertzian) bearings: switched on in the scene, not fitted.
    BearingNonlinearity,
    /// Backlash along the pitch circle, m.
    Backlash { backlash_m: f64 },
}

/// What the catalogue says of one effect.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CatalogueEntry {
    /// The fixed name (DESIGN.md contract 4).
    pub name: &'static str,
    /// Parameters as reported: (name, unit).
    pub parameters: &'static [(&'static str, &'static str)],
    /// How the model switches it on.
    pub switch: &'static str,
    /// The signature it leaves in a recording.
    pub signature: &'static str,
    /// Whether `diagnose` can switch it on in the lumped models and fit it.
    pub fittable: bool,
}

/// The whole catalogue, in the contract's order.
pub const CATALOGUE: [CatalogueEntry; 12] = [
    CatalogueEntry {
        name: "support_stiffness",
        parameters: &[("shaft", ""), ("k_n_per_m", "N/m")],
        switch: "the bearings of the shaft's link in the Rig get radial stiffness k (split evenly)",
        signature: "moves the lateral modes: changes the mesh harmonics near them (synchronous, every tooth)",
        fittable: true,
    },
    CatalogueEntry {
        name: "housing_flexibility",
        parameters: &[("frequency_hz", "Hz"), ("damping_ratio", "")],
        switch: "model option: the sensor reads the bearing motion through a base-excited housing mode (lumped::HousingSensor)",
        signature: "amplifies every line near frequency_hz and attenuates those far above it, in both axes",
        fittable: true,
    },
    CatalogueEntry {
        name: "gear_eccentricity",
        parameters: &[("shaft", ""), ("eccentricity_um", "µm"), ("phase_deg", "deg")],
        switch: "Rig: the gear's eccentricity (its toothing offset e at φ from tooth 0 towards tooth 1; the kinematic error is its line-of-action component)",
        signature: "once-per-revolution modulation of the mesh: sidebands h·z ± 1 of the shaft, and order 1 along the LOA",
        fittable: true,
    },
    CatalogueEntry {
        name: "mass_unbalance",
        parameters: &[("shaft", ""), ("unbalance_kg_m", "kg·m"), ("phase_deg", "deg"), ("form", "")],
        switch: "model option (lumped::MassUnbalance), in two forms fitted side by side: `rotating_force`, U Ω² on the gear centre at the nominal angle; `mass_centre`, the body's mass centre U/m off its axis (Newton–Euler, torsion coupled); in a scene `<unbalance gear unbalance phase>` (the mass-centre form, in every lumped model and the contact model)",
        signature: "rotating force: order 1 of the shaft in both radial axes, a quarter period apart, no mesh sidebands to first order; mass centre: the same order 1 and, above it, U θ̈/m at the mesh harmonics ± 1 of the shaft",
        fittable: true,
    },
    CatalogueEntry {
        name: "drivetrain_torsion",
        parameters: &[("frequencies_hz", "Hz")],
        switch: "needs a motor and load on couplings (lumped8); not fitted on a two-inertia scene",
        signature: "lines near the torsional modes, excited by the mesh and by speed ripple",
        fittable: false,
    },
    CatalogueEntry {
        name: "tooth_crack",
        parameters: &[("shaft", ""), ("tooth", ""), ("depth_mm", "mm")],
        switch: "Rig: a straight 45° root crack on the tooth (TVMS of that tooth lowered while it meshes)",
        signature: "a once-per-revolution impulse at the tooth's angle: a broad family of sidebands h·z ± j of the shaft",
        fittable: true,
    },
    CatalogueEntry {
        name: "tooth_pitting",
        parameters: &[("shaft", ""), ("tooth", ""), ("area_mm2", "mm²")],
        switch: "Rig: a 2 mm × (area/2 mm) × 0.2 mm pit about the tooth's pitch circle",
        signature: "a short once-per-revolution stiffness dip near the pitch point: sidebands of the shaft",
        fittable: true,
    },
    CatalogueEntry {
        name: "tooth_breakage",
        parameters: &[("shaft", ""), ("tooth", "")],
        switch: "Rig: the tooth chipped from the tip across the face (height_lost_mm reported besides)",
        signature: "once-per-revolution loss of contact at the tooth's tip: strong sidebands and an impulse",
        fittable: true,
    },
    CatalogueEntry {
        name: "profile_deviation",
        parameters: &[("shaft", ""), ("slope_um", "µm"), ("form_um", "µm")],
        switch: "Rig: every tooth of the gear gets a slope deviation f_Hα and a crowning C_α = form",
        signature: "a kinematic error repeating every tooth: changes the mesh harmonics only",
        fittable: true,
    },
    CatalogueEntry {
        name: "tooth_friction",
        parameters: &[("coefficient", "")],
        switch: "Rig: the mesh's Coulomb friction coefficient",
        signature: "mesh harmonics across the LOA (x), where a frictionless model has none; reversal at the pitch point",
        fittable: true,
    },
    CatalogueEntry {
        name: "bearing_nonlinearity",
        parameters: &[],
        switch: "Rig: a bearing's <hertz> law (every lumped model and the contact model; pitch_diameter turns the cage); not fitted",
        signature: "load-dependent support stiffness; with a turning cage a line at the ball-pass frequency N f_c and its mesh sidebands",
        fittable: false,
    },
    CatalogueEntry {
        name: "backlash",
        parameters: &[("backlash_um", "µm")],
        switch: "Rig: the mesh's backlash (back-flank contact)",
        signature: "only where the teeth part (light load): impacts, broadband energy, subharmonics",
        fittable: false,
    },
];

/// The catalogue entry named `name`.
pub fn entry(name: &str) -> Option<&'static CatalogueEntry> {
    CATALOGUE.iter().find(|e| e.name == name)
}

impl Effect {
    /// The catalogue name.
    pub fn name(&self) -> &'static str {
        match self {
            Effect::SupportStiffness { .. } => "support_stiffness",
            Effect::HousingFlexibility { .. } => "housing_flexibility",
            Effect::GearEccentricity { .. } => "gear_eccentricity",
            Effect::MassUnbalance { .. } => "mass_unbalance",
            Effect::DrivetrainTorsion { .. } => "drivetrain_torsion",
            Effect::ToothCrack { .. } => "tooth_crack",
            Effect::ToothPitting { .. } => "tooth_pitting",
            Effect::ToothBreakage { .. } => "tooth_breakage",
            Effect::ProfileDeviation { .. } => "profile_deviation",
            Effect::ToothFriction { .. } => "tooth_friction",
            Effect::BearingNonlinearity => "bearing_nonlinearity",
            Effect::Backlash { .. } => "backlash",
        }
    }

    /// The shaft it sits on, if any.
    pub fn shaft(&self) -> Option<Shaft> {
        match self {
            Effect::SupportStiffness { shaft, .. }
            | Effect::GearEccentricity { shaft, .. }
            | Effect::MassUnbalance { shaft, .. }
            | Effect::ToothCrack { shaft, .. }
            | Effect::ToothPitting { shaft, .. }
            | Effect::ToothBreakage { shaft, .. }
            | Effect::ProfileDeviation { shaft, .. } => Some(*shaft),
            _ => None,
        }
    }

    /// The tooth it sits on, if any.
    pub fn tooth(&self) -> Option<u32> {
        match self {
            Effect::ToothCrack { tooth, .. }
            | Effect::ToothPitting { tooth, .. }
            | Effect::ToothBreakage { tooth, .. } => Some(*tooth),
            _ => None,
        }
    }

    /// The parameters in the report's names and units.
    pub fn parameters(&self) -> Map<String, Value> {
        let v = match self {
            Effect::SupportStiffness { shaft, k_n_per_m } => json!({"shaft": shaft.name(), "k_n_per_m": k_n_per_m}),
            Effect::HousingFlexibility {
                frequency_hz,
                damping_ratio,
            } => json!({"frequency_hz": frequency_hz, "damping_ratio": damping_ratio}),
            Effect::GearEccentricity {
                shaft,
                eccentricity_m,
                phase_rad,
            } => json!({"shaft": shaft.name(), "eccentricity_um": eccentricity_m * 1e6,
                        "phase_deg": phase_rad.to_degrees().rem_euclid(360.0)}),
            Effect::MassUnbalance {
                shaft,
                unbalance_kg_m,
                phase_rad,
                form,
            } => json!({"shaft": shaft.name(), "unbalance_kg_m": unbalance_kg_m,
                        "phase_deg": phase_rad.to_degrees().rem_euclid(360.0), "form": form.name()}),
            Effect::DrivetrainTorsion { frequencies_hz } => json!({"frequencies_hz": frequencies_hz}),
            Effect::ToothCrack { shaft, tooth, depth_m } => {
                json!({"shaft": shaft.name(), "tooth": tooth, "depth_mm": depth_m * 1e3})
            }
            Effect::ToothPitting { shaft, tooth, area_m2 } => {
                json!({"shaft": shaft.name(), "tooth": tooth, "area_mm2": area_m2 * 1e6})
            }
            Effect::ToothBreakage {
                shaft,
                tooth,
                height_lost_m,
            } => json!({"shaft": shaft.name(), "tooth": tooth, "height_lost_mm": height_lost_m * 1e3}),
            Effect::ProfileDeviation { shaft, slope_m, form_m } => {
                json!({"shaft": shaft.name(), "slope_um": slope_m * 1e6, "form_um": form_m * 1e6})
            }
            Effect::ToothFriction { coefficient } => json!({"coefficient": coefficient}),
            Effect::BearingNonlinearity => json!({}),
            Effect::Backlash { backlash_m } => json!({"backlash_um": backlash_m * 1e6}),
        };
        match v {
            Value::Object(m) => m,
            _ => Map::new(),
        }
    }

    /// The effect as the `<geartwin>` scene element that switches it on in a
    /// scene of the rig (`docs/scene-format.md`), for the gears of `spec`'s
    /// mesh: what a user adds to the rig's scene to keep the finding in the
    /// digital twin. None where the scene has no element for it (a support
    /// or friction edits an existing element; a housing sensor, torsional
    /// modes and a rotating force have none: the scene's `<unbalance>` is
    /// the body's mass centre, not the textbook force). Loaded into the
    /// scene, the element gives the models what [`Effect::apply`] gives them
    /// (`tests/diagnose_scene_elements.rs`).
    pub fn scene_element(&self, spec: &ModelSpec) -> Option<String> {
        let gear = |shaft: Shaft| spec.gear_spec(shaft).ok();
        let deg = |rad: f64| six(rad.to_degrees().rem_euclid(360.0));
        let fault = |shaft: Shaft, tooth: String, inner: String| {
            Some(format!(
                r#"<fault gear="{}" tooth="{tooth}">{inner}</fault>"#,
                gear(shaft)?.name
            ))
        };
        match self {
            Effect::GearEccentricity {
                shaft,
                eccentricity_m,
                phase_rad,
            } => Some(format!(
                r#"<eccentricity gear="{}" eccentricity="{} um" phase="{} deg"/>"#,
                gear(*shaft)?.name,
                six(eccentricity_m * 1e6),
                deg(*phase_rad)
            )),
            Effect::MassUnbalance {
                shaft,
                unbalance_kg_m,
                phase_rad,
                form: UnbalanceForm::MassCentre,
            } => Some(format!(
                r#"<unbalance gear="{}" unbalance="{} g*mm" phase="{} deg"/>"#,
                gear(*shaft)?.name,
                six(unbalance_kg_m * 1e6),
                deg(*phase_rad)
            )),
            Effect::ToothCrack { shaft, tooth, depth_m } => fault(
                *shaft,
                tooth.to_string(),
                format!(
                    r#"<crack depth="{} mm" angle="{} deg"/>"#,
                    six(depth_m * 1e3),
                    six(CRACK_ANGLE_RAD.to_degrees())
                ),
            ),
            Effect::ToothPitting { shaft, tooth, area_m2 } => {
                let pit = pit_of(&gear(*shaft)?, *area_m2);
                fault(
                    *shaft,
                    tooth.to_string(),
                    format!(
                        r#"<pit centre_radius="{} mm" length="{} mm" width="{} mm" depth="{} mm" axial_position="{} mm"/>"#,
                        six(pit.centre_radius_m * 1e3),
                        six(pit.length_m * 1e3),
                        six(pit.width_m * 1e3),
                        six(pit.depth_m * 1e3),
                        six(pit.axial_position_m * 1e3)
                    ),
                )
            }
            Effect::ToothBreakage {
                shaft,
                tooth,
                height_lost_m,
            } => fault(
                *shaft,
                tooth.to_string(),
                format!(r#"<broken height_lost="{} mm"/>"#, six(height_lost_m * 1e3)),
            ),
            Effect::ProfileDeviation { shaft, slope_m, form_m } => fault(
                *shaft,
                "all".into(),
                format!(
                    r#"<profile_deviation slope="{} um" crowning="{} um"/>"#,
                    six(slope_m * 1e6),
                    six(form_m * 1e6)
                ),
            ),
            _ => None,
        }
    }

    /// Switches the effect on in `spec` (on top of what it already holds).
    pub fn apply(&self, spec: &mut ModelSpec) -> Result<(), DiagnoseError> {
        let unsupported = |what: &str| {
            Err(DiagnoseError::Model(format!(
                "effect `{}` cannot be switched on in the lumped models: {what}",
                self.name()
            )))
        };
        match self {
            Effect::SupportStiffness { shaft, k_n_per_m } => {
                let link = spec.link_of(*shaft)?;
                let bearings: Vec<usize> = (0..spec.rig.bearings.len())
                    .filter(|&i| spec.rig.bearings[i].link == link)
                    .collect();
                let share = k_n_per_m / bearings.len().max(1) as f64;
                for i in bearings {
                    spec.rig.bearings[i].stiffness = BearingStiffness::Linear(Matrix2::new(share, 0.0, 0.0, share));
                }
            }
            Effect::HousingFlexibility {
                frequency_hz,
                damping_ratio,
            } => {
                spec.housing = Some(HousingSensor {
                    frequency_hz: *frequency_hz,
                    damping_ratio: *damping_ratio,
                })
            }
            Effect::GearEccentricity {
                shaft,
                eccentricity_m,
                phase_rad,
            } => {
                spec.faults_mut(*shaft, |f| {
                    f.eccentricity = Some(Eccentricity {
                        eccentricity_m: *eccentricity_m,
                        phase_rad: *phase_rad,
                    })
                });
            }
            Effect::MassUnbalance {
                shaft,
                unbalance_kg_m,
                phase_rad,
                form,
            } => spec.unbalance.push(MassUnbalance {
                body: match shaft {
                    Shaft::Pinion => UnbalancedBody::Pinion,
                    Shaft::Gear => UnbalancedBody::Gear,
                },
                unbalance_kg_m: *unbalance_kg_m,
                phase_rad: *phase_rad,
                form: *form,
            }),
            Effect::ToothCrack { shaft, tooth, depth_m } => {
                let crack = RootCrack {
                    path: CrackPath::Straight {
                        depth_m: *depth_m,
                        angle_rad: CRACK_ANGLE_RAD,
                        start_radius_m: None,
                    },
                    across_face: FaceProfile::default(),
                };
                spec.faults_mut(*shaft, |f| f.cracks.push((*tooth, crack.clone())));
            }
            Effect::ToothPitting { shaft, tooth, area_m2 } => {
                let pit = pit_of(&spec.gear_spec(*shaft)?, *area_m2);
                spec.faults_mut(*shaft, |f| f.pits.push((*tooth, pit)));
            }
            Effect::ToothBreakage {
                shaft,
                tooth,
                height_lost_m,
            } => {
                let broken = BrokenTooth {
                    height_lost_m: *height_lost_m,
                    face_span: [0.0, 1.0],
                };
                spec.faults_mut(*shaft, |f| f.broken.push((*tooth, broken.clone())));
            }
            Effect::ProfileDeviation { shaft, slope_m, form_m } => {
                spec.faults_mut(*shaft, |f| {
                    f.deviations
                        .push((TeethSelection::All, ProfileDeviation::Slope { f_h_alpha_m: *slope_m }));
                    f.deviations
                        .push((TeethSelection::All, ProfileDeviation::Crowning { c_alpha_m: *form_m }));
                });
            }
            Effect::ToothFriction { coefficient } => {
                for m in &mut spec.rig.meshes {
                    m.friction_coefficient = Some(*coefficient);
                }
            }
            Effect::Backlash { backlash_m } => {
                for m in &mut spec.rig.meshes {
                    m.spec.backlash_m = *backlash_m;
                }
            }
            Effect::DrivetrainTorsion { .. } => return unsupported("the scene has no motor and load inertias"),
            Effect::BearingNonlinearity => return unsupported("the 2-D lumped models take linear bearings"),
        }
        Ok(())
    }
}

/// The `tooth_pitting` pit of `area_m2` on gear `g`: `PIT_LENGTH_M` along the
/// profile at the pitch circle, `PIT_DEPTH_M` deep, across the face's middle
/// (its width area / length, at most the face).
fn pit_of(g: &crate::gear::GearSpec, area_m2: f64) -> Pit {
    let face = g.face_width_m;
    Pit {
        centre_radius_m: g.pitch_radius_m(),
        length_m: PIT_LENGTH_M,
        width_m: (area_m2 / PIT_LENGTH_M).min(face),
        depth_m: PIT_DEPTH_M,
        axial_position_m: 0.5 * face,
    }
}

/// `v` to six significant digits, without trailing zeros (a scene's numbers
/// for a person: the fits hold three or four).
pub(crate) fn six(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (5 - v.abs().log10().floor() as i32).max(0) as usize;
    let t = format!("{v:.decimals$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn catalogue_holds_the_contract_names_in_order() {
        let names: Vec<&str> = CATALOGUE.iter().map(|e| e.name).collect();
        assert_eq!(
            names,
            [
                "support_stiffness",
                "housing_flexibility",
                "gear_eccentricity",
                "mass_unbalance",
                "drivetrain_torsion",
                "tooth_crack",
                "tooth_pitting",
                "tooth_breakage",
                "profile_deviation",
                "tooth_friction",
                "bearing_nonlinearity",
                "backlash"
            ]
        );
    }

    #[test]
    fn every_effect_reports_its_catalogue_parameters() {
        let effects = [
            Effect::SupportStiffness {
                shaft: Shaft::Pinion,
                k_n_per_m: 1e8,
            },
            Effect::GearEccentricity {
                shaft: Shaft::Gear,
                eccentricity_m: 5e-6,
                phase_rad: 0.5,
            },
            Effect::ToothCrack {
                shaft: Shaft::Pinion,
                tooth: 3,
                depth_m: 1e-3,
            },
            Effect::ToothPitting {
                shaft: Shaft::Pinion,
                tooth: 3,
                area_m2: 4e-6,
            },
            Effect::ProfileDeviation {
                shaft: Shaft::Pinion,
                slope_m: 1e-6,
                form_m: 2e-6,
            },
            Effect::Backlash { backlash_m: 1e-5 },
        ];
        for e in effects {
            let entry = entry(e.name()).unwrap();
            let p = e.parameters();
            for (name, _) in entry.parameters {
                assert!(p.contains_key(*name), "{} lacks {name}", e.name());
            }
        }
    }
}
