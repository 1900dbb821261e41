//! Lumped-model benchmark for rig A (issue 3): `Lumped6::from_rig` on
//! `scenes/rig_a.urdf`, `simulate` over 1 s of rig time at 25.6 kHz after the
//! default 0.1 s of settling from the static equilibrium (Dormand–Prince, rtol
//! 1e-6, atol 1e-12), median wall time of several runs; the samples go to a CSV
//! (time_s, acc_x, acc_y, dte, mesh_force) that `tools/bench_lumped6.sh`
//! compares with the SciPy reference `tools/lumped6_scipy.py`. Then the same
//! run of `Lumped18` with 20 slices, on rig A with each shaft's support split
//! into two bearings at ∓40 mm on stiff housings (rig A has none: from_rig
//! takes a rig with two housed bearings per shaft, made here from the scene).
//!
//! ```text
//! cargo bench --bench lumped6 -- [--out FILE] [--runs N] [--lumped18-runs N]
//! ```
//! Prints one JSON line per model.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use geartwin::lumped::{
    simulate, AccelerationSampling, IntegratorChoice, Lumped18, Lumped6, LumpedModel, SimOptions, Simulation,
};
use geartwin::scene::{self, Rig};
use geartwin::stiffness::TvmsOptions;

/// Recorded rig time, s.
const DURATION_S: f64 = 1.0;
/// Output sample rate, Hz (rig A sheet).
const SAMPLE_RATE_HZ: f64 = 25_600.0;
/// Slices of the 18-DOF model's mesh.
const LUMPED18_SLICES: usize = 20;

/// Fixed RK4 steps per output sample of the second geartwin run (steps are
/// also ended at every contact switch).
const RK4_STEPS_PER_SAMPLE: f64 = 8.0;

struct Args {
    out: Option<PathBuf>,
    out_rk4: Option<PathBuf>,
    runs: usize,
    lumped18_runs: usize,
}

fn parse_args() -> Result<Args> {
    let mut args = Args {
        out: None,
        out_rk4: None,
        runs: 5,
        lumped18_runs: 3,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = || it.next().with_context(|| format!("{a} needs a value"));
        match a.as_str() {
            "--out" => args.out = Some(PathBuf::from(value()?)),
            "--out-rk4" => args.out_rk4 = Some(PathBuf::from(value()?)),
            "--runs" => args.runs = value()?.parse().context("--runs")?,
            "--lumped18-runs" => args.lumped18_runs = value()?.parse().context("--lumped18-runs")?,
            // cargo bench passes --bench to harness-less benches.
            "--bench" => {}
            other => bail!("unknown argument `{other}` (--out FILE, --out-rk4 FILE, --runs N, --lumped18-runs N)"),
        }
    }
    if args.runs == 0 {
        bail!("--runs must be at least 1");
    }
    Ok(args)
}

fn median(times: &mut [Duration]) -> Duration {
    times.sort();
    let n = times.len();
    if n % 2 == 1 {
        times[n / 2]
    } else {
        (times[n / 2 - 1] + times[n / 2]) / 2
    }
}

/// Runs `simulate` `runs` times; the last run's result and the median wall time.
fn time_runs<M: LumpedModel>(model: &M, opts: &SimOptions, runs: usize) -> Result<(Simulation, Duration, Vec<f64>)> {
    let mut times = Vec::with_capacity(runs);
    let mut last = None;
    for _ in 0..runs {
        let t0 = Instant::now();
        let sim = simulate(model, opts)?;
        times.push(t0.elapsed());
        last = Some(sim);
    }
    let secs = times.iter().map(Duration::as_secs_f64).collect();
    let sim = last.context("no run")?;
    Ok((sim, median(&mut times), secs))
}

fn report(name: &str, build: Duration, sim: &Simulation, median: Duration, runs: &[f64]) {
    let s = &sim.stats;
    println!(
        "{{\"model\":\"{name}\",\"build_s\":{},\"simulate_s\":{},\"runs_s\":{:?},\"samples\":{},\"steps\":{},\"rejected\":{},\"rhs_evals\":{},\"switches\":{}}}",
        build.as_secs_f64(),
        median.as_secs_f64(),
        runs,
        sim.recording.len(),
        s.steps,
        s.rejected,
        s.rhs_evals,
        s.switches
    );
}

fn write_csv(sim: &Simulation, path: &Path) -> Result<()> {
    let names = ["acc_x", "acc_y", "dte", "mesh_force"];
    let cols: Vec<&[f64]> = names
        .iter()
        .map(|n| sim.channel(n).with_context(|| format!("no channel {n}")))
        .collect::<Result<_>>()?;
    let mut text = String::from("time_s,acc_x,acc_y,dte,mesh_force\n");
    for k in 0..sim.recording.len() {
        use std::fmt::Write as _;
        let _ = write!(text, "{}", sim.time_s(k));
        for c in &cols {
            let _ = write!(text, ",{}", c[k]);
        }
        text.push('\n');
    }
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// Rig A with each gear's bearing replaced by two at z = ∓40 mm, each with half
/// of the sheet's stiffness and damping, on 1 kg housings of 1e11 N/m (they
/// yield 5e-4 of the bearing deflection and ring at ~50 kHz, above the band).
fn rig_a_on_housings(text: &str, path: &Path) -> Result<Rig> {
    let mut scene = String::with_capacity(text.len() + 4096);
    let mut rest = text;
    // Drop the sheet's one bearing per gear (on ground).
    while let Some(start) = rest.find("<bearing ") {
        let end = start + rest[start..].find("/>").context("unterminated <bearing>")? + 2;
        scene.push_str(&rest[..start]);
        rest = &rest[end..];
    }
    scene.push_str(rest);
    let mut links = String::new();
    let mut housings = String::new();
    for (gear, x_m, cx, cy) in [("pinion", 0.0, 400.0, 400.0), ("gear", 0.107, 1000.0, 1000.0)] {
        for (side, z_m) in [("left", -0.04), ("right", 0.04)] {
            let h = format!("{gear}_housing_{side}");
            links.push_str(&format!(
                "<link name=\"{h}\"/>\n<joint name=\"{h}_mount\" type=\"fixed\"><origin xyz=\"{x_m} 0 {z_m}\"/>\
                 <parent link=\"ground\"/><child link=\"{h}\"/></joint>\n"
            ));
            housings.push_str(&format!(
                "<housing name=\"{h}\" link=\"{h}\" mass=\"1 kg\" kx=\"1e11 N/m\" ky=\"1e11 N/m\" \
                 cx=\"1e4 N*s/m\" cy=\"1e4 N*s/m\"/>\n\
                 <bearing name=\"{gear}_{side}\" link=\"{gear}\" housing=\"{h}\" position=\"0 0 {z_m} m\" \
                 kx=\"5e7 N/m\" ky=\"5e7 N/m\" cx=\"{cx} N*s/m\" cy=\"{cy} N*s/m\"/>\n"
            ));
        }
    }
    let ground = "<link name=\"ground\"/>";
    let at = scene.find(ground).context("rig A has no ground link")? + ground.len();
    scene.insert_str(at, &format!("\n{links}"));
    let at = scene.find("<drive ").context("rig A has no <drive>")?;
    scene.insert_str(at, &housings);
    Ok(scene::load_str(&scene, path)?)
}

fn main() -> Result<()> {
    let args = parse_args()?;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf");
    let rig = scene::load(&path)?;
    // Point-sampled accelerations, as the SciPy peer writes them (q̈ at each
    // sample time): the default interval mean over a 1/25.6 kHz period is a
    // different signal wherever the mesh force steps (acc_y 68 % apart).
    let opts = SimOptions {
        acceleration: AccelerationSampling::Point,
        ..SimOptions::new(DURATION_S, SAMPLE_RATE_HZ)
    };

    let t0 = Instant::now();
    let mut m6 = Lumped6::from_rig(&rig, "main", &TvmsOptions::default())?;
    let build = t0.elapsed();
    // The extended contact (the default) costs the corner pairs' lookups and
    // the kinks where they touch; timed, then switched off for the rest: the
    // SciPy peer is the seed's model, conjugate contact only.
    let (sim, med, runs) = time_runs(&m6, &opts, args.runs)?;
    report("lumped6 extended contact (geartwin Dopri5)", build, &sim, med, &runs);
    m6.mesh.set_corner_contact(false);
    let (sim, med, runs) = time_runs(&m6, &opts, args.runs)?;
    report("lumped6 (geartwin Dopri5)", build, &sim, med, &runs);
    if let Some(out) = &args.out {
        write_csv(&sim, out)?;
    }
    // The same work with a fixed-step RK4: the sampling grid subdivided, steps
    // ended at the contact switches. Whether it is accurate enough is decided by
    // the comparison with the reference (tools/bench_lumped6.sh).
    let rk4 = SimOptions {
        integrator: IntegratorChoice::Rk4 {
            max_step_s: 1.0 / (SAMPLE_RATE_HZ * RK4_STEPS_PER_SAMPLE),
        },
        ..opts.clone()
    };
    let (sim, med, runs) = time_runs(&m6, &rk4, args.runs)?;
    report("lumped6 (geartwin RK4, 8 steps/sample)", build, &sim, med, &runs);
    if let Some(out) = &args.out_rk4 {
        write_csv(&sim, out)?;
    }

    if args.lumped18_runs > 0 {
        let text = std::fs::read_to_string(&path)?;
        let rig18 = rig_a_on_housings(&text, &path)?;
        let tvms = TvmsOptions {
            slices: Some(LUMPED18_SLICES),
            ..TvmsOptions::default()
        };
        let t0 = Instant::now();
        let m18 = Lumped18::from_rig(&rig18, "main", &tvms)?;
        let build = t0.elapsed();
        if m18.mesh.slices() != LUMPED18_SLICES {
            bail!("lumped18 has {} slices, not {LUMPED18_SLICES}", m18.mesh.slices());
        }
        let (sim, med, runs) = time_runs(&m18, &opts, args.lumped18_runs)?;
        report("lumped18, 20 slices (geartwin Dopri5)", build, &sim, med, &runs);
    }
    Ok(())
}
