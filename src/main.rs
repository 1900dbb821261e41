//! The `geartwin` command line: argument handling and output only.

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use geartwin::app::compare::{self, CompareArgs};
use geartwin::app::diagnose::{self, DiagnoseArgs};
use geartwin::app::indicators::{self, AnalysisOptions, IndicatorsArgs};
use geartwin::app::mesh::{self as mesh_cmd, MeshArgs, MeshFormat};
use geartwin::app::render::{self, CameraChoice, RenderArgs};
use geartwin::app::simulate::{self, MeshGeometryArg, ModelKind, SimulateArgs};
use geartwin::app::tvms::{self, Span, TvmsArgs};
use geartwin::app::update::{self, UpdateArgs};

/// geartwin: a digital replica of spur-gear test rigs.
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Mesh stiffness (TVMS) of a scene's mesh over pinion angle: CSV, PNG, JSON summary.
    Tvms {
        /// The scene file (URDF with a <geartwin> block).
        scene: PathBuf,
        /// Mesh to analyse (default: the first in the scene).
        #[arg(long)]
        mesh: Option<String>,
        /// Pinion angles in the sweep (default 1000, at least 64 per mesh period).
        #[arg(long)]
        steps: Option<usize>,
        /// Write the per-angle table (total and per-pair stiffness, contact positions, static TE).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write a PNG of healthy vs faulty stiffness and static TE.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Print a JSON summary instead of text.
        #[arg(long)]
        json: bool,
        /// Angle span of the sweep.
        #[arg(long, value_enum, default_value_t = Span::Auto)]
        span: Span,
        /// Slices across the face width (seed 003); default: 20 for cracks that vary across the face, else 1.
        #[arg(long)]
        slices: Option<usize>,
    },
    /// Condition indicators of a recording's channels: statistics, order spectrum, TSA, FM0…M8A, SER.
    Indicators {
        /// The recording (.csv, .csv.gz or .wav, with its .json sidecar).
        recording: PathBuf,
        /// Analyse only this channel (default: every signal channel).
        #[arg(long)]
        channel: Option<String>,
        /// Print one JSON object per channel instead of text.
        #[arg(long)]
        json: bool,
        /// Write a PNG of the amplitude spectra (and order spectra and TSAs when order-tracked).
        #[arg(long)]
        plot: Option<PathBuf>,
        #[command(flatten)]
        analysis: AnalysisOptions,
    },
    /// Run a model of the scene's rig; write a recording of its probes (CSV + JSON sidecar).
    Simulate {
        /// The scene file.
        scene: PathBuf,
        /// Model to run.
        #[arg(long, value_enum, default_value_t = ModelKind::Lumped6)]
        model: ModelKind,
        /// Mesh of the scene (default: the first).
        #[arg(long)]
        mesh: Option<String>,
        /// Recorded duration, s.
        #[arg(long, default_value_t = 1.0)]
        duration: f64,
        /// Time integrated and discarded before recording, s.
        #[arg(long, default_value_t = 0.1)]
        settle: f64,
        /// Output sample rate, Hz.
        #[arg(long, default_value_t = 25600.0)]
        sample_rate: f64,
        /// Recording to write (CSV; the JSON sidecar goes beside it).
        #[arg(long)]
        out: Option<PathBuf>,
        /// PNG of the acceleration waveforms and spectra.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Print the natural frequencies (model linearised at the mean mesh stiffness).
        #[arg(long)]
        modes: bool,
        /// Also record the dynamic transmission error (channel `dte`, m).
        #[arg(long)]
        with_dte: bool,
        /// Also record the mesh force (channel `mesh_force`, N).
        #[arg(long)]
        with_mesh_force: bool,
        /// Conjugate contact on the path of contact only, no tip-corner (extended)
        /// contact of loaded teeth beyond it: in the contact model none off the line
        /// of action, in the lumped models no pair outside the path (the seed papers'
        /// assumption).
        #[arg(long)]
        no_corner_contact: bool,
        /// Lumped6/lumped8: read the mesh at the scene's centre distance (nominal) or at the
        /// current one, as the supports' deflection and a run-out move it, with the run-out's
        /// lever arms (operating; README "Contact model").
        #[arg(long, value_enum, default_value_t = MeshGeometryArg::Nominal)]
        mesh_geometry: MeshGeometryArg,
        /// Write a rerun .rrd file of the run: gear meshes, body motion, probes, TVMS.
        #[arg(long)]
        rrd: Option<PathBuf>,
        /// Render this many frames of the motion into the .rrd (needs --rrd and a graphics adapter).
        #[arg(long, default_value_t = 0)]
        frames: usize,
    },
    /// The main job on the shipped rig A: TVMS healthy and cracked, meshes, lumped and
    /// contact simulations, comparisons, all in one folder with an index.html.
    Demo {
        /// Output folder.
        #[arg(long, default_value = "out/demo")]
        out: PathBuf,
        /// Folder of the shipped scenes (default: ./scenes, else the source tree's).
        #[arg(long)]
        scenes: Option<PathBuf>,
        /// Simulated seconds per model run.
        #[arg(long, default_value_t = 1.0)]
        duration: f64,
        /// Recording to diagnose (default: assets/recordings/eccentricity_pinion.csv.gz beside the scenes).
        #[arg(long)]
        recording: Option<PathBuf>,
    },
    /// Headless image of the rig (PNG): gears, shafts, housings; faulty teeth highlighted.
    Render {
        /// The scene file.
        scene: PathBuf,
        /// Time at which the gears are posed, turning at the scene's speed, s.
        #[arg(long, default_value_t = 0.0)]
        time: f64,
        /// PNG to write.
        #[arg(long, default_value = "frame.png")]
        out: PathBuf,
        /// Camera placement.
        #[arg(long, value_enum, default_value_t = CameraChoice::Iso)]
        camera: CameraChoice,
        /// Eye position x,y,z in m (world frame; a perspective view of the rig's centre).
        #[arg(long, value_parser = render::parse_point, allow_hyphen_values = true)]
        eye: Option<[f64; 3]>,
        /// Point looked at x,y,z in m (default: the rig's centre).
        #[arg(long, value_parser = render::parse_point, allow_hyphen_values = true)]
        look_at: Option<[f64; 3]>,
        /// Image width, pixels.
        #[arg(long, default_value_t = 1024)]
        width: u32,
        /// Image height, pixels.
        #[arg(long, default_value_t = 768)]
        height: u32,
        /// Print a JSON summary (camera, pixel size, adapter, render time).
        #[arg(long)]
        json: bool,
    },
    /// Two recordings side by side: indicators, spectral and TSA distances (+ PNG).
    Compare {
        /// First recording (A).
        a: PathBuf,
        /// Second recording (B).
        b: PathBuf,
        /// Compare only this channel (default: every signal channel both have).
        #[arg(long)]
        channel: Option<String>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        /// Write a PNG of waveforms, spectra, order spectra and aligned TSAs.
        #[arg(long)]
        plot: Option<PathBuf>,
        #[command(flatten)]
        analysis: AnalysisOptions,
    },
    /// Closed triangle meshes of the scene's gears (binary STL and/or OBJ, link frame, metres) and a summary.
    Mesh {
        /// The scene file.
        scene: PathBuf,
        /// Output folder, one file per gear and format (`GEAR.stl`, `GEAR.obj`).
        #[arg(long)]
        out: PathBuf,
        /// Only this gear (default: every gear).
        #[arg(long)]
        gear: Option<String>,
        /// Files to write.
        #[arg(long, value_enum, default_value_t = MeshFormat::Both)]
        format: MeshFormat,
        /// Segments along each involute flank.
        #[arg(long, default_value_t = geartwin::gear::MeshOptions::default().flank_segments)]
        flank_segments: usize,
        /// Segments along each root fillet.
        #[arg(long, default_value_t = geartwin::gear::MeshOptions::default().fillet_segments)]
        fillet_segments: usize,
        /// Print a JSON summary instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Fit a bearing's coupled support stiffness and damping to a measured FRF, or a gear train's
    /// mesh stiffness, mesh damping and sensor gains and mounts to a healthy recording; write the updated scene.
    Update {
        /// The scene file.
        scene: PathBuf,
        /// The FRF file (CSV; docs/frf-format.md), or a recording (.csv.gz, .wav, or .csv with its .json sidecar).
        frf: PathBuf,
        /// Bearing to update (default: the pinion's).
        #[arg(long)]
        bearing: Option<String>,
        /// Write the updated scene here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write a PNG of measured vs fitted |R_ij| (dB).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Minimise the log-magnitude (dB) error instead of the magnitude error.
        #[arg(long)]
        log_magnitude: bool,
        /// A recording an update from a recording is judged on (not fitted on; repeatable).
        #[arg(long)]
        check: Vec<PathBuf>,
        /// More healthy recordings for the diagnosis baseline (shaft levels: mean and spread; repeatable).
        #[arg(long)]
        baseline: Vec<PathBuf>,
    },
    /// Find, model and fit the physics the scene's model lacks, from a recording of the rig.
    Diagnose {
        /// The scene file (the nominal model).
        scene: PathBuf,
        /// The recording (.csv or .csv.gz with its .json sidecar, rig A format).
        recording: PathBuf,
        /// Output folder for report.json, before.csv, after.csv, report.html.
        #[arg(long, default_value = "diagnosis")]
        out: PathBuf,
        /// Model that diagnoses.
        #[arg(long, value_enum, default_value_t = ModelKind::Lumped6)]
        model: ModelKind,
        /// Mesh of the scene (default: the first).
        #[arg(long)]
        mesh: Option<String>,
        /// No calibration (acquisition delay, mesh stiffness and damping stay nominal).
        #[arg(long)]
        no_calibration: bool,
        /// Fit every catalogue effect in the first round, located or not: the
        /// held-out gains of effects that are not there (report.json `candidates`).
        #[arg(long)]
        all_candidates: bool,
        /// A gear train's calibration and healthy baseline, as `geartwin update SCENE RECORDING --out NAME.urdf`
        /// writes it (NAME.calibration.json): diagnose without a tacho, in orders, against that baseline.
        #[arg(long)]
        calibration: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    // Mesa's Vulkan driver (lavapipe) tries a Wayland connection when wgpu
    // creates its instance, and libwayland prints "error: XDG_RUNTIME_DIR is
    // invalid or not set" on a headless machine that has none — harmless, but
    // it reads like a failure. Set here, before any thread exists.
    #[cfg(feature = "render")]
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Tvms {
            scene,
            mesh,
            steps,
            out,
            plot,
            json,
            span,
            slices,
        } => tvms::run(&TvmsArgs {
            scene,
            mesh,
            steps,
            out,
            plot,
            json,
            span,
            slices,
        }),
        Command::Indicators {
            recording,
            channel,
            json,
            plot,
            analysis,
        } => indicators::run(&IndicatorsArgs {
            recording,
            channel,
            json,
            plot,
            analysis,
        }),
        Command::Simulate {
            scene,
            model,
            mesh,
            duration,
            settle,
            sample_rate,
            out,
            plot,
            modes,
            with_dte,
            with_mesh_force,
            no_corner_contact,
            mesh_geometry,
            rrd,
            frames,
        } => simulate::run(&SimulateArgs {
            scene,
            model,
            mesh,
            duration_s: duration,
            settle_s: settle,
            sample_rate_hz: sample_rate,
            out,
            plot,
            modes,
            with_dte,
            with_mesh_force,
            corner_contact: !no_corner_contact,
            mesh_geometry: mesh_geometry.into(),
            rrd,
            frames,
        }),
        Command::Demo {
            out,
            scenes,
            duration,
            recording,
        } => geartwin::app::demo::run(&geartwin::app::demo::DemoArgs {
            out,
            scenes: scenes.unwrap_or_else(geartwin::app::demo::default_scenes),
            duration_s: duration,
            recording,
        }),
        Command::Render {
            scene,
            time,
            out,
            camera,
            eye,
            look_at,
            width,
            height,
            json,
        } => render::run(&RenderArgs {
            scene,
            time_s: time,
            out,
            camera,
            eye,
            look_at,
            width,
            height,
            json,
        }),
        Command::Compare {
            a,
            b,
            channel,
            json,
            plot,
            analysis,
        } => compare::run(&CompareArgs {
            a,
            b,
            channel,
            json,
            plot,
            analysis,
        }),
        Command::Mesh {
            scene,
            out,
            gear,
            format,
            flank_segments,
            fillet_segments,
            json,
        } => mesh_cmd::run(&MeshArgs {
            scene,
            out,
            gear,
            format,
            json,
            options: geartwin::gear::MeshOptions {
                flank_segments,
                fillet_segments,
                ..Default::default()
            },
        }),
        Command::Update {
            scene,
            frf,
            bearing,
            out,
            plot,
            log_magnitude,
            check,
            baseline,
        } => update::run(&UpdateArgs {
            scene,
            frf,
            bearing,
            out,
            plot,
            log_magnitude,
            check,
            baseline,
        }),
        Command::Diagnose {
            scene,
            recording,
            out,
            model,
            mesh,
            no_calibration,
            all_candidates,
            calibration,
        } => diagnose::run(&DiagnoseArgs {
            scene,
            recording,
            out,
            model,
            mesh,
            no_calibration,
            all_candidates,
            calibration,
        }),
    };
    match result {
        Ok(text) => {
            // A closed pipe (`| head`) is not an error worth a panic.
            if !text.is_empty() {
                let _ = writeln!(std::io::stdout(), "{text}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {}", error_chain(&e));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes joined by ": ", as `{:#}` does, but without a
/// cause its outer message already ends with (a typed error that shows its
/// I/O source in its own message printed it twice: "x.csv: No such file or
/// directory (os error 2): No such file or directory (os error 2)").
fn error_chain(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let m = cause.to_string();
        if out.ends_with(&m) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&m);
    }
    out
}
