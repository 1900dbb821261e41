//! Assembles the [`Rig`] from the URDF part and the `<geartwin>` block,
//! checking names (unique per kind, every reference resolved) and geometry
//! (each gear cuttable, each mesh able to mesh, each fault on its tooth).

use std::collections::HashMap;
use std::path::Path;

use roxmltree::Node;

use super::error::Problem;
use super::extension::{self, BearingElem, GearElem, MeshElem};
use super::faults::{self, ECCENTRICITY_ATTRS, FAULT_ATTRS, UNBALANCE_ATTRS};
use super::rig::{Gear, GearUnbalance, JointKind, Mesh, Probe, ProbeKind, Rig, Support};
use super::urdf::{unknown, UrdfPart};
use super::xml::{Elem, Result};
use crate::gear::{GearGeometry, GeometryError, MeshGeometry, MeshSpec, ToothFaults};

/// Attributes of each block element.
fn allowed_attrs(tag: &str) -> &'static [&'static str] {
    match tag {
        "gear" => &[
            "name",
            "link",
            "teeth",
            "module",
            "pressure_angle",
            "face_width",
            "profile_shift",
            "addendum_coefficient",
            "dedendum_coefficient",
            "root_fillet_coefficient",
            "bore_radius",
        ],
        "mesh" => &[
            "name",
            "pinion",
            "gear",
            "centre_distance",
            "backlash",
            "damping_ratio",
            "friction_coefficient",
            "contact",
        ],
        "shaft" => &["name", "link", "start"],
        "bearing" => &["name", "link", "housing", "position", "kx", "ky", "cx", "cy"],
        "housing" => &["name", "link", "mass", "kx", "ky", "cx", "cy"],
        "coupling" => &["name", "from", "to", "torsional_stiffness", "torsional_damping"],
        "inertia" => &["name", "link", "polar_inertia", "role"],
        "drive" => &[
            "input_link",
            "speed",
            "torque",
            "load_link",
            "load_torque",
            "speed_drift",
        ],
        "probe" => &[
            "name",
            "type",
            "link",
            "position",
            "axes",
            "channels",
            "pulses_per_rev",
            "mesh",
            "bearing",
        ],
        "fault" => FAULT_ATTRS,
        "eccentricity" => ECCENTRICITY_ATTRS,
        "unbalance" => UNBALANCE_ATTRS,
        _ => &[],
    }
}

/// Names seen so far, per kind, with the line of their first definition.
#[derive(Default)]
struct Names(HashMap<&'static str, Vec<(String, u32)>>);

impl Names {
    fn add(&mut self, el: &Elem, attr: &str, kind: &'static str, name: &str) -> Result<()> {
        let list = self.0.entry(kind).or_default();
        if let Some((_, first_line)) = list.iter().find(|(n, _)| n == name) {
            return Err(el.err(
                Some(attr),
                Problem::Duplicate {
                    kind,
                    name: name.to_string(),
                    first_line: *first_line,
                },
            ));
        }
        list.push((name.to_string(), el.line()));
        Ok(())
    }
}

/// Checks that `name` is one of `known` (of `kind`), else an error at `attr`.
fn resolve<'s>(
    el: &Elem,
    attr: &str,
    kind: &'static str,
    name: &str,
    known: impl Iterator<Item = &'s str> + Clone,
) -> Result<()> {
    if known.clone().any(|k| k == name) {
        Ok(())
    } else {
        Err(el.err(Some(attr), unknown(kind, name, known)))
    }
}

/// The attribute of `<gear>` a geometry error is about.
fn gear_attribute(e: &GeometryError) -> &'static str {
    match e {
        GeometryError::NonPositive { what, .. } | GeometryError::OutOfRange { what, .. } => match *what {
            "module" => "module",
            "face width" => "face_width",
            "bore radius" => "bore_radius",
            "number of teeth" => "teeth",
            "pressure angle (rad)" => "pressure_angle",
            "addendum coefficient" => "addendum_coefficient",
            "dedendum coefficient" => "dedendum_coefficient",
            "root fillet radius coefficient" => "root_fillet_coefficient",
            _ => "profile_shift",
        },
        GeometryError::BoreTooLarge { .. } => "bore_radius",
        _ => "profile_shift",
    }
}

/// The attribute of `<mesh>` a geometry error is about.
fn mesh_attribute(e: &GeometryError) -> &'static str {
    match e {
        GeometryError::ModuleMismatch { .. } | GeometryError::PressureAngleMismatch { .. } => "gear",
        _ => "centre_distance",
    }
}

/// Builds the rig from the `<geartwin>` block `block` and the URDF part.
pub(crate) fn build(block: Node, file: &Path, urdf: UrdfPart) -> Result<Rig> {
    let block_el = Elem::new(block, file, &["version"])?;
    let version = block_el.req_str("version", "the extension version, `1`")?;
    if version.trim() != "1" {
        return Err(block_el.err(
            Some("version"),
            Problem::BadValue {
                text: version.to_string(),
                expected: "version `1` (the only one this geartwin reads)".into(),
            },
        ));
    }
    let mut by_tag: HashMap<&str, Vec<Elem>> = HashMap::new();
    for node in block_el.children(extension::BLOCK_TAGS)? {
        let tag = node.tag_name().name();
        by_tag
            .entry(tag)
            .or_default()
            .push(Elem::new(node, file, allowed_attrs(tag))?);
    }
    let of = |tag: &str| by_tag.get(tag).cloned().unwrap_or_default();
    let link_names = || urdf.links.iter().map(|l| l.name.as_str());
    let mut names = Names::default();

    // Gears, each checked to be cuttable.
    let mut gears: Vec<(Elem, GearElem, GearGeometry)> = Vec::new();
    for el in of("gear") {
        let g = extension::gear(&el)?;
        names.add(&el, "name", "gear", &g.spec.name)?;
        resolve(&el, "link", "link", &g.link, link_names())?;
        let link = urdf.links.iter().find(|l| l.name == g.link);
        if let Some(l) = link {
            if !(l.mass_kg > 0.0 && l.polar_inertia_kg_m2 > 0.0) {
                return Err(el.err(
                    Some("link"),
                    Problem::Inconsistent(format!(
                        "link `{}` carries the gear, so its <inertial> needs a positive mass and izz (got {} kg, {} kg·m²)",
                        l.name, l.mass_kg, l.polar_inertia_kg_m2
                    )),
                ));
            }
            let off_axis = l.centre_of_mass_m.x.hypot(l.centre_of_mass_m.y);
            if off_axis > 0.0 {
                return Err(el.err(
                    Some("link"),
                    Problem::Inconsistent(format!(
                        "link `{}` carries the gear and its <inertial><origin xyz> puts the centre of mass {off_axis:e} m \
                         off the shaft axis; the models put it on the axis: give it as \
                         <unbalance gear=\"{}\" unbalance=\"… kg*m\" phase=\"… deg\"/>",
                        l.name, g.spec.name
                    )),
                ));
            }
        }
        check_rotates_about_z(&el, &g.link, &urdf, file)?;
        let geo = GearGeometry::new(&g.spec).map_err(|e| el.err(Some(gear_attribute(&e)), Problem::Geometry(e)))?;
        gears.push((el, g, geo));
    }
    let gear_names = || gears.iter().map(|(_, g, _)| g.spec.name.as_str());

    // Faults and eccentricities, per gear.
    let mut faults: Vec<ToothFaults> = vec![ToothFaults::default(); gears.len()];
    let gear_index = |el: &Elem| -> Result<usize> {
        let name = el.req_name("gear", "the name of the gear")?;
        gears
            .iter()
            .position(|(_, g, _)| g.spec.name == name)
            .ok_or_else(|| el.err(Some("gear"), unknown("gear", &name, gear_names())))
    };
    for el in of("fault") {
        let i = gear_index(&el)?;
        faults::fault(&el, &gears[i].2, &mut faults[i])?;
    }
    for el in of("eccentricity") {
        let i = gear_index(&el)?;
        if faults[i].eccentricity.is_some() {
            return Err(el.err(
                Some("gear"),
                Problem::Inconsistent(format!("gear `{}` already has an <eccentricity>", gears[i].1.spec.name)),
            ));
        }
        faults[i].eccentricity = Some(faults::eccentricity(&el)?);
    }
    let mut unbalances: Vec<Option<GearUnbalance>> = vec![None; gears.len()];
    for el in of("unbalance") {
        let i = gear_index(&el)?;
        if unbalances[i].is_some() {
            return Err(el.err(
                Some("gear"),
                Problem::Inconsistent(format!("gear `{}` already has an <unbalance>", gears[i].1.spec.name)),
            ));
        }
        unbalances[i] = Some(faults::unbalance(&el)?);
    }

    // Meshes, each checked to mesh.
    let mut meshes = Vec::new();
    for el in of("mesh") {
        let m: MeshElem = extension::mesh(&el)?;
        names.add(&el, "name", "mesh", &m.name)?;
        resolve(&el, "pinion", "gear", &m.pinion, gear_names())?;
        resolve(&el, "gear", "gear", &m.gear, gear_names())?;
        if m.pinion == m.gear {
            return Err(el.err(
                Some("gear"),
                Problem::Inconsistent("a gear cannot mesh with itself".into()),
            ));
        }
        let ip = gear_names().position(|n| n == m.pinion).unwrap_or(0);
        let ig = gear_names().position(|n| n == m.gear).unwrap_or(0);
        let (pinion, gear) = (&gears[ip].1.spec, &gears[ig].1.spec);
        let a = m
            .centre_distance_m
            .unwrap_or_else(|| MeshGeometry::default_centre_distance_m(pinion, gear));
        MeshGeometry::new(pinion, gear, a).map_err(|e| el.err(Some(mesh_attribute(&e)), Problem::Geometry(e)))?;
        meshes.push(Mesh {
            spec: MeshSpec {
                name: m.name,
                pinion: pinion.clone(),
                gear: gear.clone(),
                centre_distance_m: a,
                backlash_m: m.backlash_m,
                damping_ratio: m.damping_ratio,
                pinion_faults: faults[ip].clone(),
                gear_faults: faults[ig].clone(),
            },
            friction_coefficient: m.friction_coefficient,
            tip_corner_contact: m.tip_corner_contact,
        });
    }

    let mut shafts = Vec::new();
    for el in of("shaft") {
        let s = extension::shaft(&el)?;
        names.add(&el, "name", "shaft", &s.name)?;
        resolve(&el, "link", "link", &s.link, link_names())?;
        shafts.push(s);
    }
    let mut housings = Vec::new();
    for el in of("housing") {
        let h = extension::housing(&el)?;
        names.add(&el, "name", "housing", &h.name)?;
        resolve(&el, "link", "link", &h.link, link_names())?;
        housings.push(h);
    }
    let mut bearings = Vec::new();
    for el in of("bearing") {
        let BearingElem {
            mut bearing,
            housing_ref,
        } = extension::bearing(&el)?;
        names.add(&el, "name", "bearing", &bearing.name)?;
        resolve(&el, "link", "link", &bearing.link, link_names())?;
        bearing.support = match housing_ref.as_deref() {
            None | Some("ground") => Support::Ground,
            Some(h) => {
                // A housing by its name, or by the link that represents it.
                let found = housings
                    .iter()
                    .find(|x| x.name == h)
                    .or_else(|| housings.iter().find(|x| x.link == h));
                match found {
                    Some(x) => Support::Housing(x.name.clone()),
                    None => {
                        let known = std::iter::once("ground").chain(housings.iter().map(|x| x.name.as_str()));
                        return Err(el.err(Some("housing"), unknown("housing", h, known)));
                    }
                }
            }
        };
        if let Support::Housing(h) = &bearing.support {
            if housings.iter().any(|x| &x.name == h && x.link == bearing.link) {
                return Err(el.err(
                    Some("housing"),
                    Problem::Inconsistent("a bearing cannot sit on its own link".into()),
                ));
            }
        }
        bearings.push(bearing);
    }
    let mut couplings = Vec::new();
    for el in of("coupling") {
        let c = extension::coupling(&el)?;
        names.add(&el, "name", "coupling", &c.name)?;
        resolve(&el, "from", "link", &c.from, link_names())?;
        resolve(&el, "to", "link", &c.to, link_names())?;
        if c.from == c.to {
            return Err(el.err(
                Some("to"),
                Problem::Inconsistent("a coupling joins two different links".into()),
            ));
        }
        couplings.push(c);
    }
    let mut inertias = Vec::new();
    for el in of("inertia") {
        let i = extension::inertia(&el)?;
        names.add(&el, "name", "inertia", &i.name)?;
        resolve(&el, "link", "link", &i.link, link_names())?;
        inertias.push(i);
    }
    let drives = of("drive");
    let drive_el = match drives.as_slice() {
        [one] => *one,
        [] => return Err(block_el.err(None, Problem::MissingElement { child: "drive".into() })),
        [_, second, ..] => {
            return Err(second.err(None, Problem::Inconsistent("a scene has exactly one <drive>".into())));
        }
    };
    let drive = extension::drive(&drive_el)?;
    resolve(&drive_el, "input_link", "link", &drive.input_link, link_names())?;
    resolve(&drive_el, "load_link", "link", &drive.load_link, link_names())?;

    let mut probes: Vec<Probe> = Vec::new();
    let mut channels: Vec<(String, u32)> = Vec::new();
    for el in of("probe") {
        let p = extension::probe(&el)?;
        names.add(&el, "name", "probe", &p.name)?;
        match &p.kind {
            ProbeKind::Accelerometer { link, .. } | ProbeKind::Tacho { link, .. } => {
                resolve(&el, "link", "link", link, link_names())?
            }
            ProbeKind::Dte { mesh } | ProbeKind::MeshForce { mesh } => {
                resolve(&el, "mesh", "mesh", mesh, meshes.iter().map(|m| m.spec.name.as_str()))?
            }
            ProbeKind::BearingForce { bearing } => resolve(
                &el,
                "bearing",
                "bearing",
                bearing,
                bearings.iter().map(|b| b.name.as_str()),
            )?,
        }
        for c in &p.channels {
            if let Some((_, first_line)) = channels.iter().find(|(n, _)| n == c) {
                return Err(el.err(
                    Some("channels"),
                    Problem::Duplicate {
                        kind: "channel",
                        name: c.clone(),
                        first_line: *first_line,
                    },
                ));
            }
            channels.push((c.clone(), el.line()));
        }
        probes.push(p);
    }

    let gears = gears
        .into_iter()
        .zip(faults)
        .zip(unbalances)
        .map(|(((_, g, _), faults), unbalance)| Gear {
            spec: g.spec,
            link: g.link,
            faults,
            unbalance,
        })
        .collect();
    Ok(Rig {
        name: urdf.name,
        source: file.to_path_buf(),
        links: urdf.links,
        joints: urdf.joints,
        gears,
        meshes,
        shafts,
        bearings,
        housings,
        couplings,
        inertias,
        drive,
        probes,
    })
}

/// A gear's link, if a rotating joint moves it, must turn about z (the shaft
/// axis of every model). A joint of another axis is a modelling error.
fn check_rotates_about_z(el: &Elem, link: &str, urdf: &UrdfPart, file: &Path) -> Result<()> {
    for j in urdf.joints.iter().filter(|j| j.child == link) {
        let rotating = matches!(j.kind, JointKind::Continuous | JointKind::Revolute);
        if rotating && (j.axis.z.abs() - 1.0).abs() > 1e-9 {
            // Point at the joint's <axis> (or the joint itself when it has none).
            let joint_el = urdf
                .joint_nodes
                .get(&j.name)
                .and_then(|id| el.node.document().get_node(*id))
                .map(|n| n.children().find(|c| c.has_tag_name("axis")).unwrap_or(n))
                .map(|n| Elem { node: n, file });
            let problem = Problem::Inconsistent(format!(
                "joint `{}` turns gear link `{link}` about ({:.3}, {:.3}, {:.3}); gear shafts turn about z (<axis xyz=\"0 0 1\"/>)",
                j.name, j.axis.x, j.axis.y, j.axis.z
            ));
            return Err(match joint_el {
                Some(je) => je.err(Some("xyz"), problem),
                None => el.err(Some("link"), problem),
            });
        }
    }
    Ok(())
}
