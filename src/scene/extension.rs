//! The `<geartwin version="1">` extension block: gears, meshes, shafts,
//! bearings, housings, couplings, inertias, drive, probes, faults. Each element
//! is read into its typed value here; cross-references and geometry are checked
//! in `validate.rs`. Element reference: docs/scene-format.md.

use nalgebra::{Matrix2, Vector3};
use roxmltree::Node;

use super::error::Problem;
use super::rig::{
    Axis, Bearing, BearingStiffness, Coupling, Drive, HertzBearing, Housing, InertiaRole, Probe, ProbeKind,
    RotorInertia, Shaft, ShaftSegment, Support,
};
use super::units::Dimension as D;
use super::xml::{Elem, Result};
use crate::gear::{GearSpec, Material};

/// Tags allowed inside `<geartwin>`.
pub(crate) const BLOCK_TAGS: &[&str] = &[
    "gear",
    "mesh",
    "shaft",
    "bearing",
    "housing",
    "coupling",
    "inertia",
    "drive",
    "probe",
    "fault",
    "eccentricity",
    "unbalance",
];

/// A `<gear>` as written: its spec and its link.
pub(crate) struct GearElem {
    pub spec: GearSpec,
    pub link: String,
}

/// A `<mesh>` as written: names, not yet resolved.
pub(crate) struct MeshElem {
    pub name: String,
    pub pinion: String,
    pub gear: String,
    pub centre_distance_m: Option<f64>,
    pub backlash_m: f64,
    pub damping_ratio: f64,
    pub friction_coefficient: Option<f64>,
    pub tip_corner_contact: bool,
}

/// A `<bearing>` as written; `support` is the raw `housing` attribute.
pub(crate) struct BearingElem {
    pub bearing: Bearing,
    pub housing_ref: Option<String>,
}

/// Reads `<material youngs_modulus poisson_ratio density/>`.
pub(crate) fn material(node: Node, file: &std::path::Path) -> Result<Material> {
    let el = Elem::new(node, file, &["youngs_modulus", "poisson_ratio", "density"])?;
    el.children(&[])?;
    let youngs_modulus_pa = el.positive("youngs_modulus", D::Pressure)?;
    let poisson_ratio = el.quantity("poisson_ratio", D::Dimensionless)?;
    if !(0.0..0.5).contains(&poisson_ratio) {
        return Err(el.err(
            Some("poisson_ratio"),
            Problem::OutOfRange {
                value: poisson_ratio,
                min: 0.0,
                max: 0.5,
            },
        ));
    }
    Ok(Material {
        youngs_modulus_pa,
        poisson_ratio,
        density_kg_per_m3: el.positive("density", D::Density)?,
    })
}

/// Reads `<gear>`.
pub(crate) fn gear(el: &Elem) -> Result<GearElem> {
    let kids = el.children(&["material"])?;
    let name = el.req_name("name", "the gear's name")?;
    let link = el.req_name("link", "the name of the link the gear is on")?;
    let teeth = el.count("teeth")?;
    let mat = match kids.first() {
        Some(m) => material(*m, el.file)?,
        None => {
            return Err(el.err(
                None,
                Problem::MissingElement {
                    child: "material".into(),
                },
            ))
        }
    };
    if kids.len() > 1 {
        return Err(Elem {
            node: kids[1],
            file: el.file,
        }
        .err(None, Problem::Inconsistent("a gear has one <material>".into())));
    }
    let spec = GearSpec {
        name,
        teeth,
        module_m: el.positive("module", D::Length)?,
        pressure_angle_rad: el.positive("pressure_angle", D::Angle)?,
        face_width_m: el.positive("face_width", D::Length)?,
        profile_shift: el.opt_quantity("profile_shift", D::Dimensionless)?.unwrap_or(0.0),
        addendum_coeff: el
            .opt_positive("addendum_coefficient", D::Dimensionless)?
            .unwrap_or(1.0),
        dedendum_coeff: el
            .opt_positive("dedendum_coefficient", D::Dimensionless)?
            .unwrap_or(1.25),
        root_fillet_coeff: el.non_negative_or("root_fillet_coefficient", D::Dimensionless, 0.38)?,
        bore_radius_m: el.positive("bore_radius", D::Length)?,
        material: mat,
    };
    Ok(GearElem { spec, link })
}

/// Reads `<mesh>`.
pub(crate) fn mesh(el: &Elem) -> Result<MeshElem> {
    el.children(&[])?;
    Ok(MeshElem {
        name: el.req_name("name", "the mesh's name")?,
        pinion: el.req_name("pinion", "the name of the driving gear")?,
        gear: el.req_name("gear", "the name of the driven gear")?,
        centre_distance_m: el.opt_positive("centre_distance", D::Length)?,
        backlash_m: el.non_negative_or("backlash", D::Length, 0.0)?,
        damping_ratio: el.non_negative_or("damping_ratio", D::Dimensionless, 0.07)?,
        tip_corner_contact: el.keyword("contact", &["tip_corner", "conjugate"], Some("tip_corner"))? == "tip_corner",
        friction_coefficient: match el.opt_quantity("friction_coefficient", D::Dimensionless)? {
            None => None,
            Some(f) if (0.0..=1.0).contains(&f) => Some(f),
            Some(f) => {
                return Err(el.err(
                    Some("friction_coefficient"),
                    Problem::OutOfRange {
                        value: f,
                        min: 0.0,
                        max: 1.0,
                    },
                ))
            }
        },
    })
}

/// Reads `<shaft>` with its `<segment>` and optional `<material>` children.
pub(crate) fn shaft(el: &Elem) -> Result<Shaft> {
    let mut segments = Vec::new();
    let mut mat = Material::STEEL;
    for c in el.children(&["segment", "material"])? {
        if c.has_tag_name("material") {
            mat = material(c, el.file)?;
            continue;
        }
        let s = Elem::new(c, el.file, &["length", "diameter"])?;
        s.children(&[])?;
        segments.push(ShaftSegment {
            length_m: s.positive("length", D::Length)?,
            diameter_m: s.positive("diameter", D::Length)?,
        });
    }
    if segments.is_empty() {
        return Err(el.err(
            None,
            Problem::MissingElement {
                child: "segment".into(),
            },
        ));
    }
    Ok(Shaft {
        name: el.req_name("name", "the shaft's name")?,
        link: el.req_name("link", "the name of the shaft's link")?,
        start_z_m: el.opt_quantity("start", D::Length)?.unwrap_or(0.0),
        segments,
        material: mat,
    })
}

/// Reads a `<stiffness_matrix>` or `<damping_matrix>` (attributes xx xy yx yy).
fn matrix(node: Node, file: &std::path::Path, dim: D) -> Result<Matrix2<f64>> {
    let el = Elem::new(node, file, &["xx", "xy", "yx", "yy"])?;
    el.children(&[])?;
    let m = Matrix2::new(
        el.positive("xx", dim)?,
        el.quantity("xy", dim)?,
        el.quantity("yx", dim)?,
        el.positive("yy", dim)?,
    );
    // A passive support: positive definite symmetric part (det > 0 with positive diagonal).
    let sym = (m + m.transpose()) * 0.5;
    if sym.determinant() <= 0.0 {
        return Err(el.err(
            Some("xy"),
            Problem::Inconsistent(
                "the matrix's symmetric part must be positive definite (xx·yy > ((xy+yx)/2)²)".into(),
            ),
        ));
    }
    Ok(m)
}

/// Reads a `<hertz>` law.
fn hertz(node: Node, file: &std::path::Path) -> Result<HertzBearing> {
    let el = Elem::new(
        node,
        file,
        &[
            "ball_diameter",
            "n_balls",
            "exponent",
            "clearance",
            "k_contact",
            "pitch_diameter",
        ],
    )?;
    el.children(&[])?;
    let exponent = el.in_range_or("exponent", D::Dimensionless, 1.5, 1.0, 3.0)?;
    let n_balls = el.count("n_balls")?;
    if n_balls < 3 {
        return Err(el.err(
            Some("n_balls"),
            Problem::OutOfRange {
                value: n_balls as f64,
                min: 3.0,
                max: f64::INFINITY,
            },
        ));
    }
    // k_contact's unit is N/m^n with the law's exponent n.
    let text = el.req_str("k_contact", "a contact stiffness in N/m^n (n = exponent)")?;
    let bad = || {
        el.err(
            Some("k_contact"),
            Problem::BadValue {
                text: text.to_string(),
                expected: format!("a positive number followed by `N/m^{exponent}`"),
            },
        )
    };
    let mut parts = text.split_whitespace();
    let value: f64 = parts.next().and_then(|t| t.parse().ok()).ok_or_else(bad)?;
    let unit = parts.collect::<Vec<_>>().join("");
    let unit_exp: f64 = unit.strip_prefix("N/m^").and_then(|e| e.parse().ok()).ok_or_else(bad)?;
    if !(value.is_finite() && value > 0.0) || (unit_exp - exponent).abs() > 1e-9 {
        return Err(bad());
    }
    let ball_diameter_m = el.positive("ball_diameter", D::Length)?;
    // The balls sit on the pitch circle between the races: D_m > D_b, or the
    // cage ratio (1 − D_b/D_m)/2 would stop or reverse the cage.
    let pitch_diameter_m = el.opt_positive("pitch_diameter", D::Length)?;
    if let Some(d_m) = pitch_diameter_m {
        if d_m <= ball_diameter_m {
            return Err(el.err(
                Some("pitch_diameter"),
                Problem::Inconsistent(format!(
                    "the pitch diameter ({:.3} mm) must be larger than the ball diameter ({:.3} mm)",
                    d_m * 1e3,
                    ball_diameter_m * 1e3
                )),
            ));
        }
    }
    Ok(HertzBearing {
        ball_diameter_m,
        n_balls,
        exponent,
        clearance_m: el.non_negative_or("clearance", D::Length, 0.0)?,
        contact_stiffness: value,
        pitch_diameter_m,
    })
}

/// Reads `<bearing>`.
pub(crate) fn bearing(el: &Elem) -> Result<BearingElem> {
    let kids = el.children(&["stiffness_matrix", "damping_matrix", "hertz"])?;
    let find = |tag: &str| kids.iter().find(|k| k.has_tag_name(tag)).copied();
    let (k_mat, c_mat, law) = (find("stiffness_matrix"), find("damping_matrix"), find("hertz"));
    if let (Some(_), Some(h)) = (k_mat, law) {
        return Err(Elem { node: h, file: el.file }.err(
            None,
            Problem::Inconsistent("a bearing has either a <stiffness_matrix> or a <hertz> law, not both".into()),
        ));
    }
    let stiffness = match (k_mat, law) {
        (Some(k), _) => BearingStiffness::Linear(matrix(k, el.file, D::Stiffness)?),
        (None, Some(h)) => BearingStiffness::Hertz(hertz(h, el.file)?),
        (None, None) => BearingStiffness::Linear(Matrix2::new(
            el.positive("kx", D::Stiffness)?,
            0.0,
            0.0,
            el.positive("ky", D::Stiffness)?,
        )),
    };
    let damping = match c_mat {
        Some(c) => matrix(c, el.file, D::Damping)?,
        None => Matrix2::new(
            el.non_negative("cx", D::Damping)?,
            0.0,
            0.0,
            el.non_negative("cy", D::Damping)?,
        ),
    };
    let p = el.position_or_zero("position")?;
    Ok(BearingElem {
        bearing: Bearing {
            name: el.req_name("name", "the bearing's name")?,
            link: el.req_name("link", "the name of the link on the inner race")?,
            support: Support::Ground,
            position_m: Vector3::new(p[0], p[1], p[2]),
            stiffness,
            damping_n_s_per_m: damping,
        },
        housing_ref: el.opt_str("housing").map(|s| s.trim().to_string()),
    })
}

/// Reads `<housing>`.
pub(crate) fn housing(el: &Elem) -> Result<Housing> {
    el.children(&[])?;
    Ok(Housing {
        name: el.req_name("name", "the housing's name")?,
        link: el.req_name("link", "the name of the housing's link")?,
        mass_kg: el.positive("mass", D::Mass)?,
        stiffness_n_per_m: [el.positive("kx", D::Stiffness)?, el.positive("ky", D::Stiffness)?],
        damping_n_s_per_m: [el.non_negative("cx", D::Damping)?, el.non_negative("cy", D::Damping)?],
    })
}

/// Reads `<coupling>`.
pub(crate) fn coupling(el: &Elem) -> Result<Coupling> {
    el.children(&[])?;
    Ok(Coupling {
        name: el.req_name("name", "the coupling's name")?,
        from: el.req_name("from", "the link on the driving side")?,
        to: el.req_name("to", "the link on the driven side")?,
        torsional_stiffness_n_m_per_rad: el.positive("torsional_stiffness", D::TorsionalStiffness)?,
        torsional_damping_n_m_s_per_rad: el.non_negative("torsional_damping", D::TorsionalDamping)?,
    })
}

/// Reads `<inertia>`.
pub(crate) fn inertia(el: &Elem) -> Result<RotorInertia> {
    el.children(&[])?;
    Ok(RotorInertia {
        name: el.req_name("name", "the inertia's name")?,
        link: el.req_name("link", "the link it sits on")?,
        polar_inertia_kg_m2: el.positive("polar_inertia", D::Inertia)?,
        role: match el.keyword("role", &["motor", "load"], None)? {
            "motor" => InertiaRole::Motor,
            _ => InertiaRole::Load,
        },
    })
}

/// Reads `<drive>`.
pub(crate) fn drive(el: &Elem) -> Result<Drive> {
    el.children(&[])?;
    Ok(Drive {
        input_link: el.req_name("input_link", "the name of the driven input link")?,
        speed_rad_per_s: el.positive("speed", D::AngularSpeed)?,
        torque_n_m: el.non_negative("torque", D::Torque)?,
        load_link: el.req_name("load_link", "the name of the loaded output link")?,
        load_torque_n_m: el.non_negative("load_torque", D::Torque)?,
        speed_drift_rad_per_s2: el.opt_quantity("speed_drift", D::AngularAcceleration)?.unwrap_or(0.0),
    })
}

/// Reads `<probe>`; channel names default per type (accelerometer `acc_x`…,
/// tacho `tacho`, dte `dte`, mesh_force `mesh_force`, bearing_force
/// `<bearing>_fx`, `<bearing>_fy`).
pub(crate) fn probe(el: &Elem) -> Result<Probe> {
    el.children(&[])?;
    let name = el.req_name("name", "the probe's name")?;
    let kind = el.keyword(
        "type",
        &["accelerometer", "tacho", "dte", "mesh_force", "bearing_force"],
        None,
    )?;
    let allowed: &[&str] = match kind {
        "accelerometer" => &["name", "type", "link", "position", "axes", "channels"],
        "tacho" => &["name", "type", "link", "pulses_per_rev", "channels"],
        "dte" | "mesh_force" => &["name", "type", "mesh", "channels"],
        _ => &["name", "type", "bearing", "channels"],
    };
    let el = Elem::new(el.node, el.file, allowed)?;
    let (kind, defaults): (ProbeKind, Vec<String>) = match kind {
        "accelerometer" => {
            let text = el.opt_str("axes").unwrap_or("x y");
            let mut axes = Vec::new();
            for t in text.split_whitespace() {
                let a = match t {
                    "x" => Axis::X,
                    "y" => Axis::Y,
                    "z" => Axis::Z,
                    _ => {
                        return Err(el.err(
                            Some("axes"),
                            Problem::BadValue {
                                text: text.to_string(),
                                expected: "axes from x, y, z separated by spaces".into(),
                            },
                        ))
                    }
                };
                if axes.contains(&a) || axes.len() == 3 {
                    return Err(el.err(Some("axes"), Problem::Inconsistent(format!("axis `{t}` is repeated"))));
                }
                axes.push(a);
            }
            if axes.is_empty() {
                return Err(el.err(
                    Some("axes"),
                    Problem::BadValue {
                        text: text.to_string(),
                        expected: "at least one of x, y, z".into(),
                    },
                ));
            }
            let defaults = axes
                .iter()
                .map(|a| match a {
                    Axis::X => "acc_x".to_string(),
                    Axis::Y => "acc_y".to_string(),
                    Axis::Z => "acc_z".to_string(),
                })
                .collect();
            let p = el.position_or_zero("position")?;
            let link = el.req_name("link", "the link the accelerometer is on")?;
            (
                ProbeKind::Accelerometer {
                    link,
                    position_m: Vector3::new(p[0], p[1], p[2]),
                    axes,
                },
                defaults,
            )
        }
        "tacho" => {
            let pulses = el.count("pulses_per_rev")?;
            if pulses == 0 {
                return Err(el.err(Some("pulses_per_rev"), Problem::NotPositive { value: 0.0 }));
            }
            (
                ProbeKind::Tacho {
                    link: el.req_name("link", "the link whose turns it counts")?,
                    pulses_per_rev: pulses,
                },
                vec!["tacho".into()],
            )
        }
        "dte" => (
            ProbeKind::Dte {
                mesh: el.req_name("mesh", "a mesh name")?,
            },
            vec!["dte".into()],
        ),
        "mesh_force" => (
            ProbeKind::MeshForce {
                mesh: el.req_name("mesh", "a mesh name")?,
            },
            vec!["mesh_force".into()],
        ),
        _ => {
            let bearing = el.req_name("bearing", "a bearing name")?;
            let d = vec![format!("{bearing}_fx"), format!("{bearing}_fy")];
            (ProbeKind::BearingForce { bearing }, d)
        }
    };
    let channels = match el.opt_str("channels") {
        None => defaults,
        Some(t) => {
            let c: Vec<String> = t.split_whitespace().map(str::to_string).collect();
            if c.len() != defaults.len() {
                return Err(el.err(
                    Some("channels"),
                    Problem::BadValue {
                        text: t.to_string(),
                        expected: format!("{} channel names separated by spaces", defaults.len()),
                    },
                ));
            }
            c
        }
    };
    Ok(Probe { name, kind, channels })
}
