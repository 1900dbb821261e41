//! `geartwin simulate SCENE --model ...`: runs a model of the scene's rig and
//! writes what a real recording of the rig would contain: the scene's probes as
//! channels (CSV + JSON sidecar, `crate::record`), optionally with the DTE and
//! the mesh force, a plot, and the model's natural frequencies.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::render;
use crate::contact::{
    simulate_contact, simulate_contact_train, ContactModel, ContactOptions, ContactRunOptions, ContactTrain,
};
use crate::lumped::{
    housing_channel_prefix, lumped12_from_rig, modes, simulate_with_motion, train, Lumped18, Lumped6, Lumped8,
    LumpedModel, LumpedTrain, MeshGeometryChoice, SimOptions, Simulation, HOUSING_CHANNELS,
};
use crate::plot::{stacked_panels, Panel, Series};
use crate::record::{ChannelMeta, OperatingPoint, Recording};
use crate::scene::{self, Axis, ProbeKind, Rig};
use crate::signal::resample::decimate;
use crate::signal::spectrum::{amplitude_spectrum, Window};
use crate::stiffness::TvmsOptions;

/// Internal oversampling before the anti-aliasing decimation.
pub const OVERSAMPLE: usize = 8;

/// The lumped models `simulate` can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelKind {
    /// Seed 000 §1: 6-DOF lateral–torsional pair.
    Lumped6,
    /// Seed 002: lumped6 plus motor and load on torsional couplings.
    Lumped8,
    /// Seed 002's fourth model: 12 DOF, lumped8 with tilting gyroscopic discs,
    /// each on two bearings to ground.
    Lumped12,
    /// Seed 003: 18 DOF, two bearings per shaft on housings, the mesh sliced
    /// across the face width; also records the housings' accelerations.
    Lumped18,
    /// The contact model on rapier (issue 4): the 6-DOF model's bodies and
    /// parameters (the 8-DOF model's with a motor and a load on couplings),
    /// tooth contact found from the exact flanks.
    Contact,
    /// The multi-mesh train (`lumped::train`): any number of shafts and
    /// meshes, 3 DOF per shaft in the scene frame (x, y, θ), bearings to
    /// ground; motor and load rotors on couplings; the scene's accelerometers
    /// read their shaft's centre.
    Train,
}

/// Which centre distance the lumped models' mesh follows (`--mesh-geometry`;
/// see [`MeshGeometryChoice`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum MeshGeometryArg {
    /// The scene's centre distance (default).
    #[default]
    Nominal,
    /// The operating centre distance (support deflection, run-out) and the
    /// run-out's lever arms (lumped6 and lumped8).
    Operating,
}

impl From<MeshGeometryArg> for MeshGeometryChoice {
    fn from(a: MeshGeometryArg) -> Self {
        match a {
            MeshGeometryArg::Nominal => MeshGeometryChoice::Nominal,
            MeshGeometryArg::Operating => MeshGeometryChoice::Operating,
        }
    }
}

/// Arguments of `geartwin simulate`.
#[derive(Debug, Clone)]
pub struct SimulateArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// Which model.
    pub model: ModelKind,
    /// Mesh of the scene (default: its first).
    pub mesh: Option<String>,
    /// Recorded duration, s.
    pub duration_s: f64,
    /// Settling time integrated and discarded before recording, s.
    pub settle_s: f64,
    /// Output sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Recording output (CSV + JSON sidecar of the same stem).
    pub out: Option<PathBuf>,
    /// PNG of waveforms and spectrum.
    pub plot: Option<PathBuf>,
    /// Print the natural frequencies of the model linearised at the mean mesh stiffness.
    pub modes: bool,
    /// Add the DTE channel (m) even when the scene has no DTE probe.
    pub with_dte: bool,
    /// Add the mesh-force channel (N) even when the scene has no mesh-force probe.
    pub with_mesh_force: bool,
    /// Tip-corner (extended) contact beyond the path of contact (default true):
    /// off the line of action in the contact model, as the pairs' corner gaps
    /// in the lumped models (`lumped::corner_contact`).
    pub corner_contact: bool,
    /// Lumped6 and lumped8 only: the mesh at the nominal (default) or the
    /// operating centre distance.
    pub mesh_geometry: MeshGeometryChoice,
    /// Rerun `.rrd` file of the run: rig, motion, probes, TVMS (`app::render::write_run_rrd`).
    pub rrd: Option<PathBuf>,
    /// Frames rendered into the `.rrd` (0: none).
    pub frames: usize,
}

/// Runs the command; returns the text to print.
pub fn run(args: &SimulateArgs) -> Result<String> {
    let mut rig = scene::load(&args.scene)?;
    // `--no-corner-contact` overrides the scene's contact law in every model.
    if !args.corner_contact {
        rig.set_tip_corner_contact(false);
    }
    let mesh = match &args.mesh {
        Some(m) => m.clone(),
        None => match rig.meshes().first() {
            Some(m) => m.spec.name.clone(),
            None => bail!("{}: the scene has no <mesh>", args.scene.display()),
        },
    };
    for (what, v) in [
        ("--duration", args.duration_s),
        ("--settle", args.settle_s),
        ("--sample-rate", args.sample_rate_hz),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            bail!("{what} must be a non-negative number, got {v}");
        }
    }
    if args.sample_rate_hz <= 0.0 || args.duration_s <= 0.0 {
        bail!("--duration and --sample-rate must be positive");
    }
    let tvms = TvmsOptions::default();
    let ctx = || format!("model {:?} of mesh `{mesh}` in {}", args.model, args.scene.display());
    let operating = args.mesh_geometry == MeshGeometryChoice::Operating;
    if operating && !matches!(args.model, ModelKind::Lumped6 | ModelKind::Lumped8) {
        bail!(
            "--mesh-geometry operating: only lumped6 and lumped8 follow the operating centre distance (the contact \
             model always meshes at the bodies' poses), not {:?}",
            args.model
        );
    }
    match args.model {
        ModelKind::Lumped6 => {
            let model = Lumped6::from_rig_with(&rig, &mesh, &tvms, args.mesh_geometry).with_context(ctx)?;
            run_model(&model, &rig, &mesh, args)
        }
        ModelKind::Lumped8 => {
            let mut model = Lumped8::from_rig(&rig, &mesh, &tvms).with_context(ctx)?;
            let spec = &rig.mesh(&mesh).with_context(ctx)?.spec;
            model
                .pair
                .set_mesh_geometry(args.mesh_geometry, spec, &tvms)
                .with_context(ctx)?;
            run_model(&model, &rig, &mesh, args)
        }
        ModelKind::Lumped12 => {
            let model = lumped12_from_rig(&rig, &mesh, &tvms).with_context(ctx)?;
            run_model(&model, &rig, &mesh, args)
        }
        // A train of several meshes: the train's contact model; one mesh: the pair's.
        ModelKind::Contact if rig.meshes().len() > 1 => run_contact_train(&rig, args),
        ModelKind::Contact => run_contact(&rig, &mesh, args),
        ModelKind::Train => {
            if args.rrd.is_some() {
                bail!("--rrd: the train model logs no motion yet (its shafts have no single gear pair to place)");
            }
            let ctx = || format!("model train of {}", args.scene.display());
            let model = LumpedTrain::from_rig(&rig, &tvms).with_context(ctx)?;
            run_model(&model, &rig, &mesh, args)
        }
        ModelKind::Lumped18 => {
            // Seed 003's slicing: 20 slices across the face unless the TVMS
            // options ask otherwise.
            let tvms = TvmsOptions {
                slices: Some(20),
                ..tvms
            };
            let model = Lumped18::from_rig(&rig, &mesh, &tvms).with_context(ctx)?;
            run_model(&model, &rig, &mesh, args)
        }
    }
}

fn run_model<M: LumpedModel>(model: &M, rig: &Rig, mesh: &str, args: &SimulateArgs) -> Result<String> {
    let mut out = String::new();
    if args.modes {
        let m = modes(model)?;
        let mass = model.mass_matrix();
        let hertz = rig
            .bearings()
            .iter()
            .any(|b| matches!(b.stiffness, crate::scene::BearingStiffness::Hertz(_)));
        let bearings = if hertz {
            ", Hertzian bearings at their tangent stiffness under the static load"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "natural frequencies of {:?} at the mean mesh stiffness{bearings}:",
            args.model
        );
        for (i, f) in m.frequencies_hz.iter().enumerate() {
            let dof = &m.dof_names[m.dominant_dof(i, &mass)];
            let kind = if *f == 0.0 { " (rigid-body rotation)" } else { "" };
            let _ = writeln!(out, "  mode {:>2}  {:>10.2} Hz  dominated by {dof}{kind}", i + 1, f);
        }
        let damped = crate::lumped::eigen::damped_modes(model)?;
        let _ = writeln!(
            out,
            "damped modes (full stiffness, circulatory terms included, and damping):"
        );
        for (i, d) in damped.iter().enumerate() {
            let growing = if d.damping_ratio < 0.0 {
                "  UNSTABLE (grows)"
            } else {
                ""
            };
            let _ = writeln!(
                out,
                "  mode {:>2}  {:>10.2} Hz natural, {:>10.2} Hz damped, damping ratio {:>8.4}{growing}",
                i + 1,
                d.natural_hz,
                d.damped_hz,
                d.damping_ratio
            );
        }
    }
    // The model runs at OVERSAMPLE × the output rate and is decimated through an
    // anti-aliasing low-pass, as a DAQ's filter would: sampled directly, mesh
    // harmonics above the Nyquist frequency fold into the band (`signal::resample`).
    render::check_run_outputs(args.rrd.as_deref(), args.frames)?;
    let opts = SimOptions {
        settle_s: args.settle_s,
        motion_rate_hz: args.rrd.as_ref().map(|_| render::MOTION_RATE_HZ),
        ..SimOptions::new(args.duration_s, args.sample_rate_hz * OVERSAMPLE as f64)
    };
    let bar = spinner(&format!(
        "simulating {:.3} s of `{}` ({:?}) after {:.3} s of settling",
        args.duration_s,
        rig.name(),
        args.model,
        args.settle_s
    ));
    let started = std::time::Instant::now();
    let (sim, motion) = simulate_with_motion(model, &opts).with_context(|| format!("simulating mesh `{mesh}`"))?;
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let rec = report(&sim, rig, args, wall, &mut out)?;
    if let Some(path) = &args.rrd {
        let trace = render::lumped_trace(rig, mesh, &motion)?;
        write_rrd(rig, &trace, &rec, path, args, &mut out)?;
    }
    Ok(out)
}

/// `--rrd`/`--frames`: the run's rerun file, with a line of summary.
fn write_rrd(
    rig: &Rig,
    trace: &crate::motion::MotionTrace,
    rec: &Recording,
    path: &std::path::Path,
    args: &SimulateArgs,
    out: &mut String,
) -> Result<()> {
    let frames = render::FrameOptions {
        count: args.frames,
        ..render::FrameOptions::default()
    };
    let line = render::write_run_rrd(rig, trace, rec, path, Some(&frames))?;
    let _ = writeln!(out, "{line}");
    Ok(())
}

/// Writes the recording and plot of a finished run, appends the summary to
/// `out` and returns the recording.
fn report(sim: &Simulation, rig: &Rig, args: &SimulateArgs, wall: f64, out: &mut String) -> Result<Recording> {
    let rec = to_recording(sim, rig, args)?;
    if let Some(path) = &args.out {
        crate::record::write(&rec, path).with_context(|| format!("cannot write {}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        plot(path, &rec)?;
    }
    let _ = writeln!(
        out,
        "simulated {:.3} s ({} samples at {} Hz) in {:.2} s wall; {} steps, {} rejected",
        args.duration_s,
        rec.len(),
        args.sample_rate_hz,
        wall,
        sim.stats.steps,
        sim.stats.rejected
    );
    for c in &rec.channels {
        if c.meta.quantity.as_deref() == Some("tacho") {
            continue;
        }
        let mean = c.samples.iter().sum::<f64>() / c.samples.len().max(1) as f64;
        let rms = (c.samples.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / c.samples.len().max(1) as f64).sqrt();
        let unit = c.meta.unit.clone().unwrap_or_default();
        let _ = writeln!(
            out,
            "  {:<12} mean {mean:>12.5e} {unit}   rms about the mean {rms:>12.5e} {unit}",
            c.name
        );
    }
    if let Some(path) = &args.out {
        let _ = writeln!(out, "wrote {} (+ sidecar .json)", path.display());
    }
    Ok(rec)
}

/// `--model contact`: the rapier model with the exact-flank tooth contact.
fn run_contact(rig: &Rig, mesh: &str, args: &SimulateArgs) -> Result<String> {
    // The scene's contact law (`<mesh contact=…>`, `--no-corner-contact` applied).
    let options = ContactOptions {
        corner_contact: rig.mesh(mesh).is_none_or(|m| m.tip_corner_contact),
        ..ContactOptions::default()
    };
    let model = ContactModel::from_rig(rig, mesh, options)
        .with_context(|| format!("contact model of mesh `{mesh}` in {}", args.scene.display()))?;
    let mut out = String::new();
    if args.modes {
        let twin = if model.drive_train.is_some() {
            "lumped8"
        } else {
            "lumped6"
        };
        let _ = writeln!(
            out,
            "(--modes: the contact model shares {twin}'s linearisation; see --model {twin} --modes)"
        );
    }
    render::check_run_outputs(args.rrd.as_deref(), args.frames)?;
    let (opts, bar) = contact_run_start(args, &format!("`{}`", rig.name()));
    let run = simulate_contact(&model, &opts, &mut |f| bar.set_position((f * 1000.0) as u64))
        .with_context(|| format!("simulating mesh `{mesh}` with the contact model"))?;
    bar.finish_and_clear();
    let st = &run.stats;
    let rec = report(&run.simulation, rig, args, st.wall_s, &mut out)?;
    let _ = writeln!(out, "{}", cost_line("contact model", st));
    if let Some(path) = &args.rrd {
        write_rrd(rig, &run.motion, &rec, path, args, &mut out)?;
    }
    Ok(out)
}

/// `--model contact` on a scene of several meshes: the train's contact model
/// (`contact::train`), its channels as `--model train` writes them.
fn run_contact_train(rig: &Rig, args: &SimulateArgs) -> Result<String> {
    if args.rrd.is_some() {
        bail!(
            "--rrd: the contact model of a train ({}) logs no motion yet",
            args.scene.display()
        );
    }
    if args.mesh.is_some() {
        bail!(
            "--mesh: the contact model of a train ({}) runs every mesh",
            args.scene.display()
        );
    }
    let options = ContactOptions {
        corner_contact: rig.meshes().iter().all(|m| m.tip_corner_contact),
        ..ContactOptions::default()
    };
    let model = ContactTrain::from_rig(rig, options)
        .with_context(|| format!("contact model of the train in {}", args.scene.display()))?;
    let mut out = String::new();
    if args.modes {
        let _ = writeln!(
            out,
            "(--modes: the contact model of a train shares the lumped train's linearisation; see --model train --modes)"
        );
    }
    let (opts, bar) = contact_run_start(args, &format!("the train `{}`", rig.name()));
    let run =
        simulate_contact_train(&model, &opts, &mut |f| bar.set_position((f * 1000.0) as u64)).with_context(|| {
            format!(
                "simulating the train of {} with the contact model",
                args.scene.display()
            )
        })?;
    bar.finish_and_clear();
    let st = &run.stats;
    report(&run.simulation, rig, args, st.wall_s, &mut out)?;
    let _ = writeln!(out, "{}", cost_line("contact model of the train", st));
    Ok(out)
}

/// A contact run's options from the command line (oversampled as the lumped
/// models' runs) and its progress bar, naming `what` runs.
fn contact_run_start(args: &SimulateArgs, what: &str) -> (ContactRunOptions, ProgressBar) {
    let opts = ContactRunOptions {
        settle_s: args.settle_s,
        ..ContactRunOptions::new(args.duration_s, args.sample_rate_hz * OVERSAMPLE as f64)
    };
    let bar = progress_bar(&format!(
        "contact model: {:.3} s of {what} after {:.3} s of settling",
        args.duration_s, args.settle_s
    ));
    (opts, bar)
}

/// One line on where a contact run's time went.
fn cost_line(what: &str, st: &crate::contact::ContactStats) -> String {
    let per_step_us = |s: f64| s / st.steps.max(1) as f64 * 1e6;
    format!(
        "{what}: {} steps of {:.3} µs, {:.2} µs/step ({:.2} in the contact law, {:.2} in rapier); \
         {:.2} tooth pairs tested and {:.2} loaded per step",
        st.steps,
        st.time_step_s * 1e6,
        per_step_us(st.wall_s),
        per_step_us(st.forces_s),
        per_step_us(st.rapier_s),
        st.candidates_per_step,
        st.contacts_per_step
    )
}

fn progress_bar(message: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{msg} [{elapsed}] {wide_bar} {percent}% (eta {eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(message.to_string());
    bar
}

fn spinner(message: &str) -> ProgressBar {
    // Drawn on stderr only when it is a terminal: quiet when piped.
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{elapsed}]")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.set_message(message.to_string());
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

/// The scene's probes as channels of a recording, from the model's outputs.
fn to_recording(sim: &Simulation, rig: &Rig, args: &SimulateArgs) -> Result<Recording> {
    let d = rig.drive();
    let op = OperatingPoint {
        rig: Some(rig.name().to_string()),
        pinion_speed_rpm: Some(d.speed_rad_per_s * 60.0 / std::f64::consts::TAU),
        pinion_torque_nm: Some(d.torque_n_m),
        ..OperatingPoint::default()
    };
    let mut op = op;
    let mesh_name = args
        .mesh
        .clone()
        .or_else(|| rig.meshes().first().map(|m| m.spec.name.clone()));
    if let Some(m) = mesh_name.as_deref().and_then(|m| rig.mesh(m)) {
        // The teeth counts, so that `indicators` and `compare` find the orders.
        op.extra.insert("pinion_teeth".into(), m.spec.pinion.teeth.into());
        op.extra.insert("gear_teeth".into(), m.spec.gear.teeth.into());
        op.extra
            .insert("model".into(), format!("{:?}", args.model).to_lowercase().into());
        if args.mesh_geometry == MeshGeometryChoice::Operating {
            op.extra.insert("mesh_geometry".into(), "operating".into());
        }
    }
    let mut rec = Recording::new(args.sample_rate_hz, op)?;
    let gear_link_of = |which: fn(&crate::scene::Mesh) -> &str| {
        mesh_name
            .as_deref()
            .and_then(|m| rig.mesh(m))
            .and_then(|m| rig.gear(which(m)))
            .map(|g| g.link.clone())
            .unwrap_or_default()
    };
    let pinion_link = gear_link_of(|m| &m.spec.pinion.name);
    let gear_link = gear_link_of(|m| &m.spec.gear.name);
    let take = |name: &str| -> Result<Vec<f64>> {
        let x = sim
            .channel(name)
            .with_context(|| format!("the model gives no `{name}` output"))?;
        if name == "tacho" {
            // A pulse stays one sample: the output sample whose block holds it.
            return Ok(x
                .chunks(OVERSAMPLE)
                .map(|b| b.iter().copied().fold(0.0, f64::max))
                .collect());
        }
        Ok(decimate(x, OVERSAMPLE)?)
    };
    let meta = |probe: &str, quantity: &str, unit: &str| ChannelMeta {
        probe: Some(probe.to_string()),
        quantity: Some(quantity.to_string()),
        unit: Some(unit.to_string()),
        ..ChannelMeta::default()
    };
    // The train model gives every mesh's DTE and force; the pair models their one mesh's.
    let of_mesh = |train_name: String, pair_name: &str| {
        if sim.channel(&train_name).is_some() {
            train_name
        } else {
            pair_name.to_string()
        }
    };
    let (mut has_dte, mut has_force) = (false, false);
    let mut consumed: Vec<String> = Vec::new();
    for p in rig.probes() {
        match &p.kind {
            ProbeKind::Accelerometer { axes, .. }
                if p.channels
                    .iter()
                    .any(|c| sim.channel(&train::train_channel(c)).is_some()) =>
            {
                // The train model: each channel is its shaft centre's acceleration along the axis (scene frame).
                for (axis, channel) in axes.iter().zip(&p.channels) {
                    let source = train::train_channel(channel);
                    if *axis == Axis::Z || sim.channel(&source).is_none() {
                        bail!("probe `{}`: the train model has no axial (z) motion", p.name);
                    }
                    let mut m = meta(&p.name, "acceleration", "m/s^2");
                    m.axis = Some(if *axis == Axis::X { "x" } else { "y" }.into());
                    rec.push_channel(channel.clone(), m, take(&source)?)?;
                }
            }
            ProbeKind::Accelerometer { link, axes, .. } => {
                let prefix = if *link == pinion_link {
                    String::from("acc")
                } else {
                    match housing_channel_prefix(rig, link, &pinion_link, &gear_link) {
                        Some(p) if sim.channel(&format!("{p}_acc_x")).is_some() => format!("{p}_acc"),
                        _ => bail!(
                            "probe `{}` sits on link `{link}`; this model gives the acceleration of the pinion centre \
                             (link `{pinion_link}`){}",
                            p.name,
                            if matches!(args.model, ModelKind::Lumped18) {
                                " and of the bearing housings"
                            } else {
                                "; lumped18 also gives the housings'"
                            }
                        ),
                    }
                };
                for (axis, channel) in axes.iter().zip(&p.channels) {
                    let axis_name = match axis {
                        Axis::X => "x",
                        Axis::Y => "y",
                        Axis::Z => bail!("probe `{}`: the lumped models have no axial (z) motion", p.name),
                    };
                    let mut m = meta(&p.name, "acceleration", "m/s^2");
                    m.axis = Some(axis_name.into());
                    let source = format!("{prefix}_{axis_name}");
                    rec.push_channel(channel.clone(), m, take(&source)?)?;
                    consumed.push(source);
                }
            }
            ProbeKind::Tacho { link, pulses_per_rev } => {
                if *link != pinion_link || *pulses_per_rev != 1 {
                    bail!(
                        "probe `{}`: the models give a once-per-revolution tacho of the pinion (link `{pinion_link}`), not {pulses_per_rev}/rev on `{link}`",
                        p.name
                    );
                }
                let mut m = meta(&p.name, "tacho", "1");
                m.shaft = Some(link.clone());
                m.pulses_per_rev = Some(1);
                rec.push_channel(
                    p.channels.first().cloned().unwrap_or_else(|| "tacho".into()),
                    m,
                    take("tacho")?,
                )?;
            }
            ProbeKind::Dte { mesh } => {
                has_dte = true;
                let source = of_mesh(train::train_dte_channel(mesh), "dte");
                rec.push_channel(
                    p.channels[0].clone(),
                    meta(&p.name, "displacement", "m"),
                    take(&source)?,
                )?;
            }
            ProbeKind::MeshForce { mesh } => {
                has_force = true;
                let source = of_mesh(train::train_mesh_force_channel(mesh), "mesh_force");
                rec.push_channel(p.channels[0].clone(), meta(&p.name, "force", "N"), take(&source)?)?;
            }
            ProbeKind::BearingForce { bearing } => {
                bail!(
                    "probe `{}`: bearing forces (`{bearing}`) are not yet an output of the lumped models",
                    p.name
                )
            }
        }
    }
    for name in HOUSING_CHANNELS {
        if sim.channel(name).is_some() && !consumed.iter().any(|c| c == name) {
            let mut m = meta("housing", "acceleration", "m/s^2");
            m.axis = Some(if name.ends_with('x') { "x" } else { "y" }.into());
            rec.push_channel(name, m, take(name)?)?;
        }
    }
    if args.with_dte && !has_dte {
        rec.push_channel("dte", meta("model", "displacement", "m"), take("dte")?)?;
    }
    if args.with_mesh_force && !has_force {
        rec.push_channel("mesh_force", meta("model", "force", "N"), take("mesh_force")?)?;
    }
    Ok(rec)
}

fn plot(path: &std::path::Path, rec: &Recording) -> Result<()> {
    let signals: Vec<&crate::record::Channel> = rec
        .channels
        .iter()
        .filter(|c| c.meta.quantity.as_deref() == Some("acceleration"))
        .collect();
    let fs = rec.sample_rate_hz;
    // Waveform: the first 0.05 s (a pinion revolution and a half at 1800 rpm).
    let n_wave = ((0.05 * fs) as usize).min(rec.len());
    let waves: Vec<Vec<(f64, f64)>> = signals
        .iter()
        .map(|c| (0..n_wave).map(|k| (k as f64 / fs * 1e3, c.samples[k])).collect())
        .collect();
    let spectra: Vec<Vec<(f64, f64)>> = signals
        .iter()
        .map(|c| {
            let mean = c.samples.iter().sum::<f64>() / c.samples.len().max(1) as f64;
            let x: Vec<f64> = c.samples.iter().map(|v| v - mean).collect();
            amplitude_spectrum(&x, fs, Window::Hann)
                .map(|s| {
                    s.axis
                        .iter()
                        .zip(&s.amplitude)
                        .filter(|(f, _)| **f <= (fs / 2.0).min(5000.0))
                        .map(|(f, a)| (*f, 20.0 * (a.max(1e-12)).log10()))
                        .collect()
                })
                .unwrap_or_default()
        })
        .collect();
    fn series<'a>(data: &'a [Vec<(f64, f64)>], names: &[&crate::record::Channel]) -> Vec<Series<'a>> {
        data.iter()
            .zip(names)
            .enumerate()
            .map(|(i, (d, c))| Series {
                label: c.name.clone(),
                points: d,
                colour: i,
            })
            .collect()
    }
    let panels = [
        Panel {
            title: "Acceleration, first 50 ms".into(),
            x_label: "time (ms)".into(),
            y_label: "m/s²".into(),
            series: series(&waves, &signals),
        },
        Panel {
            title: "Amplitude spectrum (Hann)".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "dB re 1 m/s²".into(),
            series: series(&spectra, &signals),
        },
    ];
    stacked_panels(path, 1200, 900, &panels)?;
    Ok(())
}
