//! Assembly of the train model ([`super::train`]) from a scene's [`Rig`]
//! (DESIGN.md contract 1), and its run into the scene's accelerometer
//! channels as `geartwin simulate` writes them.
//!
//! The train is walked from the drive's input link: across a mesh from its
//! pinion's link to its gear's (sense reversed, speed × z_p/z_g), across a
//! coupling both ways (sense and speed kept). Links that carry a gear are
//! shafts with (x, y, θ); links reached only by couplings (motor, brake) are
//! rotors with θ alone. Every element is taken as `from_rig` takes it for
//! lumped6 ([`super::from_rig`]): masses and polar inertias (rotor inertias on
//! the link included), bearings summed per link (linear parts added, Hertzian
//! laws beside them), the mesh element of
//! `mesh_element`, the drive's operating point of `drive_operating`.

use nalgebra::Vector3;

use super::ball_bearing::BallBearing;
use super::from_rig::{
    bearing_parts, body, drive_operating, invalid, link_of_gear, mesh_element, LOAD_TORQUE_TOLERANCE,
};
use super::mesh_force::{MeshCoupling, StiffnessSource};
use super::simulate::{simulate, AccelerationSampling, SimOptions};
use super::train::{
    train_channel, train_dte_channel, train_mesh_force_channel, LumpedTrain, TrainCoupling, TrainMesh, TrainProbe,
    TrainShaft,
};
use super::{equivalent_mass_kg, GearBody, LumpedError, RadialSupport, TorsionalCoupling};
use crate::app::simulate::OVERSAMPLE;
use crate::scene::{Axis, Mesh, ProbeKind, Rig, Support};
use crate::signal::resample::decimate;
use crate::stiffness::TvmsOptions;

/// Relative disagreement allowed between a mesh's centre distance and the
/// distance of its shafts' joint origins: the scene writes both to about
/// four significant digits ("84 mm", "0.084").
const CENTRE_DISTANCE_TOLERANCE: f64 = 1e-4;

/// Relative disagreement of two speed ratios found along two paths of a
/// closed loop of the train (rounding of the teeth ratios' products).
const LOOP_RATIO_TOLERANCE: f64 = 1e-9;

/// A link reached by the walk from the input: its sense and speed ratio.
struct Reached {
    link: String,
    sense: f64,
    ratio: f64,
}

/// The links of the train in walk order, with their senses and speed ratios.
fn walk(rig: &Rig) -> Result<Vec<Reached>, LumpedError> {
    let d = rig.drive();
    let mut reached = vec![Reached {
        link: d.input_link.clone(),
        sense: 1.0,
        ratio: 1.0,
    }];
    let visit = |reached: &mut Vec<Reached>, link: &str, sense: f64, ratio: f64, via: &str| match reached
        .iter()
        .find(|r| r.link == link)
    {
        Some(r) if r.sense != sense || (r.ratio - ratio).abs() > LOOP_RATIO_TOLERANCE * ratio => Err(invalid(
            rig,
            format!(
                "{via} closes a loop of the train on link `{link}` with speed ratio {:.6} against {:.6}",
                sense * ratio,
                r.sense * r.ratio
            ),
        )),
        Some(_) => Ok(()),
        None => {
            reached.push(Reached {
                link: link.to_string(),
                sense,
                ratio,
            });
            Ok(())
        }
    };
    let mut i = 0;
    while i < reached.len() {
        let (link, sense, ratio) = (reached[i].link.clone(), reached[i].sense, reached[i].ratio);
        for mesh in rig.meshes() {
            let name = &mesh.spec.name;
            let (pl, gl) = (
                link_of_gear(rig, &mesh.spec.pinion.name)?,
                link_of_gear(rig, &mesh.spec.gear.name)?,
            );
            if pl == gl {
                return Err(invalid(
                    rig,
                    format!("mesh `{name}`: pinion and gear on one link `{pl}`"),
                ));
            }
            let (zp, zg) = (mesh.spec.pinion.teeth as f64, mesh.spec.gear.teeth as f64);
            if pl == link {
                visit(&mut reached, gl, -sense, ratio * zp / zg, &format!("mesh `{name}`"))?;
            } else if gl == link && !reached.iter().any(|r| r.link == pl) {
                return Err(invalid(
                    rig,
                    format!(
                        "mesh `{name}`: its pinion `{}` (link `{pl}`) is driven by its gear from the input side; \
                         the train model takes each mesh's pinion as its driving gear",
                        mesh.spec.pinion.name
                    ),
                ));
            }
        }
        for c in rig.couplings() {
            let via = format!("coupling `{}`", c.name);
            if c.from == link {
                visit(&mut reached, &c.to, sense, ratio, &via)?;
            } else if c.to == link {
                visit(&mut reached, &c.from, sense, ratio, &via)?;
            }
        }
        i += 1;
    }
    Ok(reached)
}

/// The centre (x, y) of `link` in the scene frame: its joint chain's origins
/// summed. Refused: a joint with a rotation, or a shaft axis off z.
fn link_centre_m(rig: &Rig, link: &str) -> Result<[f64; 2], LumpedError> {
    let mut p = Vector3::zeros();
    let mut current = link.to_string();
    for _ in 0..=rig.joints().len() {
        let Some(j) = rig.joints().iter().find(|j| j.child == current) else {
            return Ok([p.x, p.y]);
        };
        if j.rpy_rad.norm() > 0.0 {
            return Err(invalid(
                rig,
                format!(
                    "joint `{}` has a rotation (rpy): the train model places shafts by translation only",
                    j.name
                ),
            ));
        }
        let rotates = matches!(
            j.kind,
            crate::scene::JointKind::Continuous | crate::scene::JointKind::Revolute
        );
        if current == link && rotates && j.axis.x.hypot(j.axis.y) > 1e-9 {
            return Err(invalid(
                rig,
                format!("joint `{}`: the train model's shafts turn about the scene's z", j.name),
            ));
        }
        p += j.origin_m;
        current = j.parent.clone();
    }
    Err(invalid(rig, format!("the joints above link `{link}` form a loop")))
}

/// The bearings on `link` summed into one support at its centre (scene
/// frame): their linear parts and their Hertzian laws.
fn ground_support(rig: &Rig, link: &str) -> Result<(RadialSupport, Vec<BallBearing>), LumpedError> {
    let mut s = RadialSupport::isotropic(0.0, 0.0);
    let mut balls = Vec::new();
    let mut any = false;
    for b in rig.bearings_on(link) {
        if b.support != Support::Ground {
            return Err(invalid(
                rig,
                format!(
                    "bearing `{}` sits on a housing: the train model puts bearings on ground \
                     (lumped18 and the contact model take housings)",
                    b.name
                ),
            ));
        }
        let (linear, law) = bearing_parts(rig, b)?;
        s = s.plus(&linear);
        balls.extend(law);
        any = true;
    }
    if !any {
        return Err(invalid(rig, format!("link `{link}` carries a gear and has no bearing")));
    }
    Ok((s, balls))
}

/// `v` turned by `angle` (rad) about the scene's z.
fn rotated(v: [f64; 2], angle: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// Mesh `mesh` between shafts `pi` (pinion) and `gi` (gear), placed in the scene frame.
fn train_mesh(
    rig: &Rig,
    mesh: &Mesh,
    tvms: &TvmsOptions,
    shafts: &[TrainShaft],
    (pi, gi): (usize, usize),
) -> Result<TrainMesh, LumpedError> {
    let name = &mesh.spec.name;
    if let Some(mu) = mesh.friction_coefficient.filter(|mu| *mu != 0.0) {
        return Err(invalid(
            rig,
            format!("mesh `{name}` has friction μ = {mu}: the train model has no tooth friction"),
        ));
    }
    let (ms, params) = mesh_element(mesh, tvms)?;
    let (p, g) = (&shafts[pi], &shafts[gi]);
    let (dx, dy) = (g.centre_m[0] - p.centre_m[0], g.centre_m[1] - p.centre_m[1]);
    let a = dx.hypot(dy);
    let a0 = ms.geometry.centre_distance_m;
    if (a - a0).abs() > CENTRE_DISTANCE_TOLERANCE * a0 {
        return Err(invalid(
            rig,
            format!(
                "mesh `{name}`: centre distance {:.4} mm, but links `{}` and `{}` are {:.4} mm apart",
                a0 * 1e3,
                p.link,
                g.link,
                a * 1e3
            ),
        ));
    }
    let sp = p.sense;
    let alpha_w = ms.geometry.working_pressure_angle_rad;
    let line_of_action = rotated([dx / a, dy / a], sp * (std::f64::consts::FRAC_PI_2 - alpha_w));
    let across = rotated(line_of_action, -sp * std::f64::consts::FRAC_PI_2);
    let (rbp, rbg) = (ms.geometry.pinion.base_radius_m, ms.geometry.gear.base_radius_m);
    let (po, go) = (p.first_dof, g.first_dof);
    let approach_gradient = [
        (po, line_of_action[0]),
        (po + 1, line_of_action[1]),
        (po + 2, sp * rbp),
        (go, -line_of_action[0]),
        (go + 1, -line_of_action[1]),
        (go + 2, sp * rbg),
    ];
    let m_e = equivalent_mass_kg((rbp, rbg), p.body.polar_inertia_kg_m2, g.body.polar_inertia_kg_m2);
    let mut coupling = MeshCoupling::new(
        StiffnessSource::Tvms(Box::new(ms)),
        params.damping_ratio,
        m_e,
        params.friction_coefficient,
        params.backlash_m,
        rig.drive().speed_rad_per_s * p.speed_ratio,
    );
    coupling.set_corner_contact(params.corner_contact);
    Ok(TrainMesh {
        name: name.clone(),
        coupling,
        pinion_shaft: pi,
        gear_shaft: gi,
        line_of_action,
        across,
        approach_gradient,
        pinion_sense: sp,
        pinion_speed_ratio: p.speed_ratio,
    })
}

/// The scene's accelerometer channels on the train's shafts (x and y axes).
fn accelerometers(rig: &Rig, shafts: &[TrainShaft]) -> Vec<TrainProbe> {
    let mut out = Vec::new();
    for p in rig.probes() {
        let ProbeKind::Accelerometer { link, axes, .. } = &p.kind else {
            continue;
        };
        let Some(s) = shafts.iter().find(|s| s.lateral && s.link == *link) else {
            continue;
        };
        for (axis, channel) in axes.iter().zip(&p.channels) {
            let dof = match axis {
                Axis::X => s.first_dof,
                Axis::Y => s.first_dof + 1,
                Axis::Z => continue,
            };
            out.push(TrainProbe {
                channel: channel.clone(),
                dof,
            });
        }
    }
    out
}

impl LumpedTrain {
    /// The train model of `rig`: every mesh, shaft and coupling reached from
    /// the drive's input link (see the module notes of `lumped::train`).
    pub fn from_rig(rig: &Rig, tvms: &TvmsOptions) -> Result<Self, LumpedError> {
        let d = rig.drive();
        if d.speed_rad_per_s <= 0.0 || !d.speed_rad_per_s.is_finite() {
            return Err(invalid(
                rig,
                format!(
                    "the train model turns the input forward: speed {} rad/s",
                    d.speed_rad_per_s
                ),
            ));
        }
        if rig.meshes().is_empty() {
            return Err(invalid(rig, "the scene has no mesh".into()));
        }
        if let Some(g) = rig.gears().iter().find(|g| g.unbalance.is_some()) {
            return Err(invalid(
                rig,
                format!(
                    "gear `{}` has an <unbalance>: the train model's shafts are balanced bodies; \
                     run one mesh with lumped6, lumped8, lumped12, lumped18 or the contact model",
                    g.spec.name
                ),
            ));
        }
        let reached = walk(rig)?;
        let geared = |link: &str| -> Result<bool, LumpedError> {
            for m in rig.meshes() {
                if link_of_gear(rig, &m.spec.pinion.name)? == link || link_of_gear(rig, &m.spec.gear.name)? == link {
                    return Ok(true);
                }
            }
            Ok(false)
        };
        let mut shafts = Vec::with_capacity(reached.len());
        let mut next = 0;
        for r in &reached {
            let lateral = geared(&r.link)?;
            let (centre_m, (support, ball_bearings), body) = if lateral {
                (
                    link_centre_m(rig, &r.link)?,
                    ground_support(rig, &r.link)?,
                    body(rig, &r.link)?,
                )
            } else {
                let rotor = GearBody {
                    mass_kg: 0.0,
                    polar_inertia_kg_m2: rig.total_polar_inertia_kg_m2(&r.link),
                };
                ([0.0; 2], (RadialSupport::isotropic(0.0, 0.0), Vec::new()), rotor)
            };
            shafts.push(TrainShaft {
                link: r.link.clone(),
                lateral,
                first_dof: next,
                centre_m,
                body,
                support,
                ball_bearings,
                sense: r.sense,
                speed_ratio: r.ratio,
            });
            next += if lateral { 3 } else { 1 };
        }
        let index = |link: &str| shafts.iter().position(|s| s.link == link);
        let mut meshes = Vec::with_capacity(rig.meshes().len());
        for mesh in rig.meshes() {
            let (pl, gl) = (
                link_of_gear(rig, &mesh.spec.pinion.name)?,
                link_of_gear(rig, &mesh.spec.gear.name)?,
            );
            let (Some(pi), Some(gi)) = (index(pl), index(gl)) else {
                return Err(invalid(
                    rig,
                    format!(
                        "mesh `{}` is not connected to the drive's input link `{}`",
                        mesh.spec.name, d.input_link
                    ),
                ));
            };
            meshes.push(train_mesh(rig, mesh, tvms, &shafts, (pi, gi))?);
        }
        let couplings = rig
            .couplings()
            .iter()
            .filter_map(|c| {
                let (a, b) = (index(&c.from)?, index(&c.to)?);
                Some(TrainCoupling {
                    from_dof: shafts[a].theta_dof(),
                    to_dof: shafts[b].theta_dof(),
                    coupling: TorsionalCoupling {
                        stiffness_nm_per_rad: c.torsional_stiffness_n_m_per_rad,
                        damping_nm_s_per_rad: c.torsional_damping_n_m_s_per_rad,
                    },
                })
            })
            .collect();
        let input = 0;
        let load = index(&d.load_link).ok_or_else(|| {
            invalid(
                rig,
                format!(
                    "the drive's load link `{}` is not reached from its input link `{}` through meshes and couplings",
                    d.load_link, d.input_link
                ),
            )
        })?;
        if load == input {
            return Err(invalid(rig, "the drive's input and load links are one".into()));
        }
        // The rigid mode's balance: T_in − ρ_L T_L = 0.
        let ratio = shafts[load].speed_ratio;
        let expected = d.torque_n_m / ratio;
        if (d.load_torque_n_m - expected).abs() > LOAD_TORQUE_TOLERANCE * expected.abs().max(1e-9) {
            return Err(invalid(
                rig,
                format!(
                    "load torque {} N·m does not balance the input torque {} N·m over the train's ratio {:.4} \
                     ({expected:.3} N·m)",
                    d.load_torque_n_m,
                    d.torque_n_m,
                    1.0 / ratio
                ),
            ));
        }
        let probes = accelerometers(rig, &shafts);
        LumpedTrain::new(
            shafts,
            meshes,
            couplings,
            drive_operating(rig),
            expected,
            (input, load),
            probes,
        )
    }

    /// The scene's accelerometer, DTE and mesh-force channels (scene probe
    /// order) of a fast run `fast` sampled at OVERSAMPLE × the output rate,
    /// decimated through the anti-aliasing filter to `samples` samples
    /// (`geartwin simulate`'s path). Tacho and bearing-force probes and z axes
    /// are left out.
    pub fn scene_channels(
        &self,
        fast: &crate::record::Recording,
        rig: &Rig,
        samples: usize,
    ) -> Result<Vec<(String, Vec<f64>)>, LumpedError> {
        let mut sources: Vec<(String, String, &str)> = Vec::new();
        for p in rig.probes() {
            match &p.kind {
                ProbeKind::Accelerometer { axes, .. } => {
                    for (axis, channel) in axes.iter().zip(&p.channels) {
                        if *axis != Axis::Z {
                            sources.push((channel.clone(), train_channel(channel), &p.name));
                        }
                    }
                }
                ProbeKind::Dte { mesh } => sources.push((p.channels[0].clone(), train_dte_channel(mesh), &p.name)),
                ProbeKind::MeshForce { mesh } => {
                    sources.push((p.channels[0].clone(), train_mesh_force_channel(mesh), &p.name))
                }
                _ => {}
            }
        }
        let mut out = Vec::with_capacity(sources.len());
        for (channel, source, probe) in sources {
            let x = fast.samples(&source).ok_or_else(|| {
                invalid(
                    rig,
                    format!("probe `{probe}`: not on a shaft or mesh of the train model"),
                )
            })?;
            let mut x = decimate(x, OVERSAMPLE).map_err(|e| LumpedError::Invalid(e.to_string()))?;
            x.resize(samples, 0.0);
            out.push((channel, x));
        }
        Ok(out)
    }
}

/// The scene's accelerometer, DTE and mesh-force channels of `model` at t_k = k / f_s,
/// k < `samples`, after `settle_s` of settling from the static equilibrium:
/// run at 8 × f_s with interval-mean accelerations and decimated through the
/// anti-aliasing filter, as `geartwin simulate` and `diagnose` produce them.
pub fn simulate_train_channels(
    model: &LumpedTrain,
    rig: &Rig,
    samples: usize,
    sample_rate_hz: f64,
    settle_s: f64,
) -> Result<Vec<(String, Vec<f64>)>, LumpedError> {
    let opts = SimOptions {
        settle_s,
        acceleration: AccelerationSampling::IntervalMean,
        ..SimOptions::new(samples as f64 / sample_rate_hz, sample_rate_hz * OVERSAMPLE as f64)
    };
    let sim = simulate(model, &opts)?;
    model.scene_channels(&sim.recording, rig, samples)
}
