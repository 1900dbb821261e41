//! Assembly of the lumped models from a scene's [`Rig`] (DESIGN.md contract 1:
//! models are built from a `Rig` and never read files).
//!
//! What the 2-D lumped models take from a rig:
//! - masses and polar inertias from the gears' links (rotor inertias on the
//!   same link included);
//! - each gear's support: the sum of the bearings on its link, acting at the
//!   gear centre, in the rig's x (across the LOA) and y (along it): linear
//!   springs, coupled in x–y as the scene's `<stiffness_matrix>` and
//!   `<damping_matrix>` give them (F = −K u − C u̇; several bearings on a link
//!   add their K and C), and Hertzian ball bearings ([`BallBearing`],
//!   linearised at the static load), all with their linear dampers. The
//!   scene's bearing frame is the models' (y along the LOA), so K and C are
//!   not rotated. Bearings on housings are not representable here and are
//!   rejected with the bearing's name (the 18-DOF model and the contact model
//!   carry them);
//! - mesh damping ratio, friction and backlash from the mesh;
//! - speed and input torque from the drive; the load torque is re-derived from
//!   the torque balance (the scene's value must agree within 1 %).
//!
//! The spatial models take each bearing where it sits instead: two per gear
//! link, at their axial positions from the link's centre of mass, on ground
//! ([`lumped12_from_rig`]) or on housings ([`Lumped18::from_rig`]), linear or
//! Hertzian (`spatial::SpatialBall`).

use super::ball_bearing::BallBearing;
use super::lumped12::{Lumped12, Lumped12Params, TwoBearings};
use super::lumped18::{Lumped18, Lumped18Params, ShaftSupports};
use super::lumped6::{Lumped6, Lumped6Params};
use super::lumped8::{Lumped8, Lumped8Params};
use super::mesh_force::StiffnessSource;
use super::{
    GearBody, LumpedError, MassUnbalance, MeshGeometryChoice, MeshParams, OperatingPoint, RadialSupport, SpeedSchedule,
    TorsionalCoupling, UnbalanceForm, UnbalancedBody,
};
use crate::scene::{Bearing, BearingStiffness, Mesh, Rig, Support};
use crate::stiffness::{MeshStiffness, TvmsOptions};

/// Relative disagreement allowed between the scene's load torque and T_p z_g/z_p
/// (rig A's sheet rounds 146.087 to 146.09).
pub(crate) const LOAD_TORQUE_TOLERANCE: f64 = 0.01;

pub(crate) fn invalid(rig: &Rig, what: String) -> LumpedError {
    LumpedError::Invalid(format!("{}: {what}", rig.source().display()))
}

fn mesh_of<'a>(rig: &'a Rig, mesh_name: &str) -> Result<&'a Mesh, LumpedError> {
    rig.mesh(mesh_name).ok_or_else(|| {
        let names: Vec<&str> = rig.meshes().iter().map(|m| m.spec.name.as_str()).collect();
        invalid(rig, format!("no mesh `{mesh_name}` (meshes: {})", names.join(", ")))
    })
}

pub(crate) fn link_of_gear<'a>(rig: &'a Rig, gear: &str) -> Result<&'a str, LumpedError> {
    rig.gear(gear)
        .map(|g| g.link.as_str())
        .ok_or_else(|| invalid(rig, format!("no gear `{gear}`")))
}

/// The scene's `<unbalance>` of the mesh's pinion and gear, as the rigid
/// bodies' mass centres off their axes ([`UnbalanceForm::MassCentre`]: the
/// physics of a body whose mass centre is off its axis, Newton–Euler).
pub(crate) fn scene_unbalances(rig: &Rig, mesh: &Mesh) -> Vec<MassUnbalance> {
    [
        (&mesh.spec.pinion.name, UnbalancedBody::Pinion),
        (&mesh.spec.gear.name, UnbalancedBody::Gear),
    ]
    .into_iter()
    .filter_map(|(name, body)| {
        let u = rig.gear(name)?.unbalance?;
        Some(MassUnbalance {
            body,
            unbalance_kg_m: u.unbalance_kg_m,
            phase_rad: u.phase_rad,
            form: UnbalanceForm::MassCentre,
        })
    })
    .collect()
}

pub(crate) fn body(rig: &Rig, link: &str) -> Result<GearBody, LumpedError> {
    let l = rig
        .link(link)
        .ok_or_else(|| invalid(rig, format!("no link `{link}`")))?;
    Ok(GearBody {
        mass_kg: l.mass_kg,
        polar_inertia_kg_m2: rig.total_polar_inertia_kg_m2(link),
    })
}

/// A linear bearing's stiffness K and damping C, coupled as the scene gives
/// them (`<stiffness_matrix>`, `<damping_matrix>`). The scene's bearing x/y is
/// the models' LOA frame (x across the LOA, y along it), so R = I: K and C
/// enter as they are, with no R K Rᵀ.
pub(crate) fn linear_bearing(rig: &Rig, b: &Bearing) -> Result<RadialSupport, LumpedError> {
    let BearingStiffness::Linear(k) = &b.stiffness else {
        return Err(invalid(
            rig,
            format!("bearing `{}` is Hertzian: a linear bearing is needed here", b.name),
        ));
    };
    Ok(RadialSupport::from_matrices(k, &b.damping_n_s_per_m))
}

/// A bearing to ground split as [`bearing_parts`]; one on a housing is refused, saying `why`.
fn on_ground(rig: &Rig, b: &Bearing, why: &str) -> Result<(RadialSupport, Option<BallBearing>), LumpedError> {
    if b.support != Support::Ground {
        return Err(invalid(rig, format!("bearing `{}` sits on a housing: {why}", b.name)));
    }
    bearing_parts(rig, b)
}

/// A bearing's linear part (springs and dampers; no springs for a Hertzian
/// one) and its Hertzian law, if it has one.
pub(crate) fn bearing_parts(rig: &Rig, b: &Bearing) -> Result<(RadialSupport, Option<BallBearing>), LumpedError> {
    let BearingStiffness::Hertz(law) = &b.stiffness else {
        return Ok((linear_bearing(rig, b)?, None));
    };
    let dampers = RadialSupport::from_matrices(&nalgebra::Matrix2::zeros(), &b.damping_n_s_per_m);
    Ok((dampers, Some(BallBearing::from_law(&b.name, law))))
}

/// The bearings on `link` added into one support at the gear centre: the
/// linear parts summed, and the Hertzian laws.
fn support(rig: &Rig, link: &str) -> Result<(RadialSupport, Vec<BallBearing>), LumpedError> {
    let mut s = RadialSupport::isotropic(0.0, 0.0);
    let mut balls = Vec::new();
    let mut any = false;
    for b in rig.bearings_on(link) {
        let (one, law) = on_ground(rig, b, "the 2-D lumped models have none")?;
        balls.extend(law);
        s = s.plus(&one);
        any = true;
    }
    if !any {
        return Err(invalid(rig, format!("link `{link}` has no bearing")));
    }
    Ok((s, balls))
}

/// The Hertzian ball bearings of the gears' links (pinion, gear) of mesh `mesh`.
fn ball_bearings_of(rig: &Rig, mesh: &Mesh) -> Result<[Vec<BallBearing>; 2], LumpedError> {
    let pl = link_of_gear(rig, &mesh.spec.pinion.name)?;
    let gl = link_of_gear(rig, &mesh.spec.gear.name)?;
    Ok([support(rig, pl)?.1, support(rig, gl)?.1])
}

/// The mesh's stiffness tables (its gears' faults included) and its damping
/// ratio, friction and backlash: the mesh element of every lumped model.
pub(crate) fn mesh_element(mesh: &Mesh, tvms: &TvmsOptions) -> Result<(MeshStiffness, MeshParams), LumpedError> {
    let ms = MeshStiffness::new(&mesh.spec, tvms)?;
    let alpha_w = ms.geometry.working_pressure_angle_rad;
    let params = MeshParams {
        corner_contact: mesh.tip_corner_contact,
        ..MeshParams::from_mesh_spec(&mesh.spec, alpha_w, mesh.friction_coefficient)
    };
    Ok((ms, params))
}

/// The drive's operating point: input speed and torque, the speed drift.
pub(crate) fn drive_operating(rig: &Rig) -> OperatingPoint {
    let d = rig.drive();
    OperatingPoint {
        pinion_speed_rad_s: d.speed_rad_per_s,
        pinion_torque_nm: d.torque_n_m,
        schedule: SpeedSchedule::linear(d.speed_drift_rad_per_s2),
        ..OperatingPoint::from_rpm(0.0, 0.0)
    }
}

/// The mesh's stiffness tables, mesh parameters and the drive's operating point.
fn mesh_and_drive(
    rig: &Rig,
    mesh: &Mesh,
    tvms: &TvmsOptions,
) -> Result<(StiffnessSource, MeshParams, OperatingPoint), LumpedError> {
    let (ms, params) = mesh_element(mesh, tvms)?;
    let d = rig.drive();
    let operating = drive_operating(rig);
    let expected = d.torque_n_m * ms.geometry.ratio();
    if (d.load_torque_n_m - expected).abs() > LOAD_TORQUE_TOLERANCE * expected.abs().max(1e-9) {
        return Err(invalid(
            rig,
            format!(
                "load torque {} N·m does not balance the input torque {} N·m over ratio {:.4} ({expected:.3} N·m)",
                d.load_torque_n_m,
                d.torque_n_m,
                ms.geometry.ratio()
            ),
        ));
    }
    Ok((StiffnessSource::Tvms(Box::new(ms)), params, operating))
}

fn pair_params(
    rig: &Rig,
    mesh: &Mesh,
    operating: OperatingPoint,
    params: MeshParams,
) -> Result<Lumped6Params, LumpedError> {
    let (pl, gl) = (
        link_of_gear(rig, &mesh.spec.pinion.name)?,
        link_of_gear(rig, &mesh.spec.gear.name)?,
    );
    pair_params_on(rig, mesh, operating, params, (support(rig, pl)?.0, support(rig, gl)?.0))
}

/// The pair's parameters with the gears' supports (pinion, gear) given.
fn pair_params_on(
    rig: &Rig,
    mesh: &Mesh,
    operating: OperatingPoint,
    params: MeshParams,
    supports: (RadialSupport, RadialSupport),
) -> Result<Lumped6Params, LumpedError> {
    Ok(Lumped6Params {
        pinion: body(rig, link_of_gear(rig, &mesh.spec.pinion.name)?)?,
        gear: body(rig, link_of_gear(rig, &mesh.spec.gear.name)?)?,
        pinion_support: supports.0,
        gear_support: supports.1,
        mesh: params,
        operating,
    })
}

/// The 6-DOF model of mesh `mesh_name` of `rig` with the gears' supports
/// (pinion, gear) given instead of read from the bearings: the contact model's
/// statics and linearisation where bearings sit on housings (each in series
/// with its housing). The drive must act on the gears' links.
pub(crate) fn lumped6_on_supports(
    rig: &Rig,
    mesh_name: &str,
    tvms: &TvmsOptions,
    supports: (RadialSupport, RadialSupport),
) -> Result<Lumped6, LumpedError> {
    let mesh = mesh_of(rig, mesh_name)?;
    let (src, params, operating) = mesh_and_drive(rig, mesh, tvms)?;
    let mut model = Lumped6::new(pair_params_on(rig, mesh, operating, params, supports)?, src)?;
    model.unbalance = scene_unbalances(rig, mesh);
    Ok(model)
}

impl Lumped6 {
    /// The 6-DOF model of mesh `mesh_name` of `rig` (see the module notes).
    /// The drive must act on the pinion's and the gear's links.
    pub fn from_rig(rig: &Rig, mesh_name: &str, tvms: &TvmsOptions) -> Result<Self, LumpedError> {
        Self::from_rig_with(rig, mesh_name, tvms, MeshGeometryChoice::Nominal)
    }

    /// [`Lumped6::from_rig`] with the mesh at the nominal or the operating
    /// centre distance (`lumped::operating_mesh`). (Lumped8 shares lumped6's
    /// mesh: `Lumped8::pair.set_mesh_geometry` with the rig's mesh spec.)
    pub fn from_rig_with(
        rig: &Rig,
        mesh_name: &str,
        tvms: &TvmsOptions,
        geometry: MeshGeometryChoice,
    ) -> Result<Self, LumpedError> {
        let mesh = mesh_of(rig, mesh_name)?;
        let pl = link_of_gear(rig, &mesh.spec.pinion.name)?;
        let gl = link_of_gear(rig, &mesh.spec.gear.name)?;
        let d = rig.drive();
        if d.input_link != pl || d.load_link != gl {
            return Err(invalid(
                rig,
                format!(
                    "the drive acts on `{}` and `{}`, not on the gears' links `{pl}` and `{gl}`: use Lumped8",
                    d.input_link, d.load_link
                ),
            ));
        }
        let (src, params, operating) = mesh_and_drive(rig, mesh, tvms)?;
        let mut model = Lumped6::new(pair_params(rig, mesh, operating, params)?, src)?;
        model.set_mesh_geometry(geometry, &mesh.spec, tvms)?;
        model.set_ball_bearings(ball_bearings_of(rig, mesh)?)?;
        model.unbalance = scene_unbalances(rig, mesh);
        Ok(model)
    }
}

/// The drive train around the pair: the drive's input link is the motor, its
/// load link the load, each joined to its gear's link by a coupling.
struct DriveTrain {
    motor_inertia_kg_m2: f64,
    load_inertia_kg_m2: f64,
    input_coupling: TorsionalCoupling,
    output_coupling: TorsionalCoupling,
}

fn drive_train(rig: &Rig, pinion_link: &str, gear_link: &str) -> Result<DriveTrain, LumpedError> {
    let d = rig.drive();
    if d.input_link == pinion_link || d.load_link == gear_link {
        return Err(invalid(
            rig,
            format!(
                "the drive acts on `{}` and `{}`: a motor and a load on couplings to the gears' links `{pinion_link}` and `{gear_link}` are needed",
                d.input_link, d.load_link
            ),
        ));
    }
    let coupling = |a: &str, b: &str| -> Result<TorsionalCoupling, LumpedError> {
        rig.couplings()
            .iter()
            .find(|c| (c.from == a && c.to == b) || (c.from == b && c.to == a))
            .map(|c| TorsionalCoupling {
                stiffness_nm_per_rad: c.torsional_stiffness_n_m_per_rad,
                damping_nm_s_per_rad: c.torsional_damping_n_m_s_per_rad,
            })
            .ok_or_else(|| invalid(rig, format!("no coupling between `{a}` and `{b}`")))
    };
    Ok(DriveTrain {
        motor_inertia_kg_m2: rig.total_polar_inertia_kg_m2(&d.input_link),
        load_inertia_kg_m2: rig.total_polar_inertia_kg_m2(&d.load_link),
        input_coupling: coupling(&d.input_link, pinion_link)?,
        output_coupling: coupling(gear_link, &d.load_link)?,
    })
}

impl Lumped8 {
    /// The 8-DOF model of mesh `mesh_name` of `rig`: the drive's input link is
    /// the motor, its load link the load, each joined to its gear by a coupling.
    pub fn from_rig(rig: &Rig, mesh_name: &str, tvms: &TvmsOptions) -> Result<Self, LumpedError> {
        lumped8_with(rig, mesh_name, tvms, None)
    }
}

/// The 8-DOF model of mesh `mesh_name` of `rig` with the gears' supports
/// (pinion, gear) given instead of read from the bearings (as
/// [`lumped6_on_supports`]).
pub(crate) fn lumped8_on_supports(
    rig: &Rig,
    mesh_name: &str,
    tvms: &TvmsOptions,
    supports: (RadialSupport, RadialSupport),
) -> Result<Lumped8, LumpedError> {
    lumped8_with(rig, mesh_name, tvms, Some(supports))
}

fn lumped8_with(
    rig: &Rig,
    mesh_name: &str,
    tvms: &TvmsOptions,
    supports: Option<(RadialSupport, RadialSupport)>,
) -> Result<Lumped8, LumpedError> {
    let mesh = mesh_of(rig, mesh_name)?;
    let pl = link_of_gear(rig, &mesh.spec.pinion.name)?;
    let gl = link_of_gear(rig, &mesh.spec.gear.name)?;
    let train = drive_train(rig, pl, gl)?;
    let (src, params, operating) = mesh_and_drive(rig, mesh, tvms)?;
    let (pair, balls) = match supports {
        Some(s) => (
            pair_params_on(rig, mesh, operating, params, s)?,
            [Vec::new(), Vec::new()],
        ),
        None => (pair_params(rig, mesh, operating, params)?, ball_bearings_of(rig, mesh)?),
    };
    let params = Lumped8Params {
        pair,
        motor_inertia_kg_m2: train.motor_inertia_kg_m2,
        load_inertia_kg_m2: train.load_inertia_kg_m2,
        input_coupling: train.input_coupling,
        output_coupling: train.output_coupling,
    };
    let mut model = Lumped8::new(params, src)?;
    model.set_ball_bearings(balls)?;
    model.pair.unbalance = scene_unbalances(rig, mesh);
    Ok(model)
}

/// Two bearings' axial positions and payloads, ordered axially; any other
/// count is an error naming `link` and `model`.
fn two_in_axial_order<T>(
    rig: &Rig,
    link: &str,
    model: &str,
    mut found: Vec<(f64, T)>,
) -> Result<[(f64, T); 2], LumpedError> {
    if found.len() != 2 {
        return Err(invalid(
            rig,
            format!(
                "link `{link}` has {} bearing(s): the {model} model takes two per shaft",
                found.len()
            ),
        ));
    }
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    found
        .try_into()
        .map_err(|_| invalid(rig, format!("link `{link}`: two bearings expected")))
}

/// A link's diametral inertia (the mean of its ixx and iyy) and the axial
/// position of its centre of mass.
fn diametral(rig: &Rig, link: &str) -> Result<(f64, f64), LumpedError> {
    let l = rig
        .link(link)
        .ok_or_else(|| invalid(rig, format!("no link `{link}`")))?;
    Ok((
        0.5 * (l.inertia_kg_m2[(0, 0)] + l.inertia_kg_m2[(1, 1)]),
        l.centre_of_mass_m.z,
    ))
}

/// The two bearings of `link` on ground, positions from `centre_z_m`,
/// axially ordered, and their Hertzian laws.
fn ground_bearings(rig: &Rig, link: &str, centre_z_m: f64) -> Result<(TwoBearings, ShaftLaws), LumpedError> {
    let mut found = Vec::new();
    for b in rig.bearings_on(link) {
        let parts = on_ground(
            rig,
            b,
            "the 12-DOF model puts each bearing on ground (lumped18 takes housings)",
        )?;
        found.push((b.position_m.z - centre_z_m, parts));
    }
    let [(za, (sa, la)), (zb, (sb, lb))] = two_in_axial_order(rig, link, "12-DOF", found)?;
    let two = TwoBearings {
        bearing_z_m: [za, zb],
        bearings: [sa, sb],
    };
    Ok((two, [la, lb]))
}

/// The Hertzian laws of a shaft's two bearings, in axial order (None: linear).
type ShaftLaws = [Option<BallBearing>; 2];

/// Seed 002's fourth model (12 DOF) of mesh `mesh_name` of `rig`: the motor,
/// load and couplings as [`Lumped8::from_rig`] takes them, two bearings on
/// ground per gear link (positions relative to the link's centre of mass),
/// diametral inertias from the links' ixx, iyy (their mean), gyroscopic.
/// (A function, not `Lumped12::from_rig`: `Lumped12` and `Lumped18` are the
/// same type.)
pub fn lumped12_from_rig(rig: &Rig, mesh_name: &str, tvms: &TvmsOptions) -> Result<Lumped12, LumpedError> {
    let mesh = mesh_of(rig, mesh_name)?;
    let pl = link_of_gear(rig, &mesh.spec.pinion.name)?;
    let gl = link_of_gear(rig, &mesh.spec.gear.name)?;
    let ((dp, zp), (dg, zg)) = (diametral(rig, pl)?, diametral(rig, gl)?);
    let ((pinion_bearings, pinion_laws), (gear_bearings, gear_laws)) =
        (ground_bearings(rig, pl, zp)?, ground_bearings(rig, gl, zg)?);
    let train = drive_train(rig, pl, gl)?;
    let (src, params, operating) = mesh_and_drive(rig, mesh, tvms)?;
    let p = Lumped12Params {
        pinion: body(rig, pl)?,
        gear: body(rig, gl)?,
        pinion_diametral_inertia_kg_m2: dp,
        gear_diametral_inertia_kg_m2: dg,
        pinion_bearings,
        gear_bearings,
        motor_inertia_kg_m2: train.motor_inertia_kg_m2,
        load_inertia_kg_m2: train.load_inertia_kg_m2,
        input_coupling: train.input_coupling,
        output_coupling: train.output_coupling,
        mesh: params,
        operating,
        gyroscopic: true,
    };
    let mut model = Lumped12::new(p, src)?;
    model.set_ball_bearings([pinion_laws, gear_laws])?;
    model.unbalance = scene_unbalances(rig, mesh);
    Ok(model)
}

/// The two bearings of `link`, each on its housing, ordered by axial
/// position, and their Hertzian laws.
fn shaft_supports(rig: &Rig, link: &str, centre_z_m: f64) -> Result<(ShaftSupports, ShaftLaws), LumpedError> {
    let mut found = Vec::new();
    for b in rig.bearings_on(link) {
        let Support::Housing(h) = &b.support else {
            return Err(invalid(
                rig,
                format!(
                    "bearing `{}` sits on ground: the 18-DOF model puts each bearing on a housing",
                    b.name
                ),
            ));
        };
        let housing = rig
            .housing(h)
            .ok_or_else(|| invalid(rig, format!("no housing `{h}`")))?;
        let (bearing, law) = bearing_parts(rig, b)?;
        let ground = RadialSupport::diagonal(housing.stiffness_n_per_m, housing.damping_n_s_per_m);
        found.push((b.position_m.z - centre_z_m, (bearing, housing.mass_kg, ground, law)));
    }
    let [(za, (ba, ma, ga, la)), (zb, (bb, mb, gb, lb))] = two_in_axial_order(rig, link, "18-DOF", found)?;
    let supports = ShaftSupports {
        bearing_z_m: [za, zb],
        bearings: [ba, bb],
        housing_mass_kg: [ma, mb],
        housings: [ga, gb],
    };
    Ok((supports, [la, lb]))
}

impl Lumped18 {
    /// The 18-DOF model of mesh `mesh_name` of `rig`: two bearings per gear
    /// link, each on a housing; diametral inertias from the links' ixx, iyy
    /// (their mean); bearing positions relative to the link's centre of mass.
    pub fn from_rig(rig: &Rig, mesh_name: &str, tvms: &TvmsOptions) -> Result<Self, LumpedError> {
        let mesh = mesh_of(rig, mesh_name)?;
        let pl = link_of_gear(rig, &mesh.spec.pinion.name)?;
        let gl = link_of_gear(rig, &mesh.spec.gear.name)?;
        let (src, params, operating) = mesh_and_drive(rig, mesh, tvms)?;
        let ((dp, zp), (dg, zg)) = (diametral(rig, pl)?, diametral(rig, gl)?);
        let ((pinion_shaft, pinion_laws), (gear_shaft, gear_laws)) =
            (shaft_supports(rig, pl, zp)?, shaft_supports(rig, gl, zg)?);
        let p = Lumped18Params {
            pinion: body(rig, pl)?,
            gear: body(rig, gl)?,
            pinion_diametral_inertia_kg_m2: dp,
            gear_diametral_inertia_kg_m2: dg,
            pinion_shaft,
            gear_shaft,
            mesh: params,
            operating,
            gyroscopic: true,
        };
        let mut model = Lumped18::new(p, src)?;
        model.set_ball_bearings([pinion_laws, gear_laws])?;
        model.unbalance = scene_unbalances(rig, mesh);
        Ok(model)
    }
}
