//! Diagnosis benchmark (issue 5 §5: one 4 s recording in under 2 minutes on
//! the project's 2-core machine): `geartwin diagnose` of the shipped 4 s
//! concealed pinion-eccentricity recording
//! (`assets/recordings/eccentricity_pinion.csv.gz`, lumped18 with 10 % noise
//! and a speed drift) against `scenes/rig_a.urdf` with lumped6, the CLI's
//! defaults, on rayon's default pool; wall and CPU time of each run.
//!
//! With `--case NAME` it diagnoses instead the 4 s concealed case NAME of
//! `geartwin::diagnose::concealed::cases` (written first by lumped18, not timed).
//!
//! ```text
//! cargo bench --no-default-features --bench diagnose -- [--runs N] [--case NAME]
//! ```
//! Prints one JSON line per run: wall and CPU seconds (user + system of every
//! thread of the process, from `/proc/self/stat`; null where it cannot be
//! read), the threads, the finding and the fit, and where the time went
//! (`geartwin::diagnose::profile`).

use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use geartwin::diagnose::concealed::{cases, clean_run, recording};
use geartwin::diagnose::{diagnose, profile, DiagnoseOptions};

/// The shipped 4 s recording diagnosed.
const RECORDING: &str = "assets/recordings/eccentricity_pinion.csv.gz";
/// The scene that writes the concealed cases (`--case`), and their length, s.
const GENERATOR_SCENE: &str = "assets/recordings/rig_a_lumped18.urdf";
const CASE_DURATION_S: f64 = 4.0;
/// The nominal scene.
const SCENE: &str = "scenes/rig_a.urdf";
/// Clock ticks per second of `/proc/<pid>/stat`'s times: USER_HZ, 100 on
/// Linux for every architecture's user interface (proc(5)).
const USER_HZ: f64 = 100.0;

/// CPU seconds (user + system) of this process so far, all threads.
fn cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name: state is field 3; utime 14, stime 15.
    let rest = &stat[stat.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = f.get(11)?.parse().ok()?;
    let stime: f64 = f.get(12)?.parse().ok()?;
    Some((utime + stime) / USER_HZ)
}

fn main() -> Result<()> {
    let mut runs = 1usize;
    let mut case: Option<String> = None;
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "--runs" => runs = it.next().context("--runs needs a value")?.parse().context("--runs")?,
            "--case" => case = Some(it.next().context("--case needs a name")?),
            // cargo bench passes --bench to harness-less benches.
            "--bench" => {}
            other => bail!("unknown argument `{other}` (--runs N, --case NAME)"),
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let rig = geartwin::scene::load(&root.join(SCENE))?;
    let (rec, name) = match &case {
        None => (
            geartwin::record::read(&root.join(RECORDING)).with_context(|| format!("cannot read {RECORDING}"))?,
            RECORDING.to_string(),
        ),
        Some(name) => {
            let c = cases()
                .into_iter()
                .find(|c| c.name == name)
                .with_context(|| format!("no concealed case `{name}`"))?;
            let rig18 = geartwin::scene::load(&root.join(GENERATOR_SCENE))?;
            let fs = 25_600.0;
            let clean = clean_run(&rig18, &c, CASE_DURATION_S, fs)?;
            (recording(&rig18, &clean, &c, fs)?, format!("concealed case {name}"))
        }
    };
    let duration_s = rec.len() as f64 / rec.sample_rate_hz;
    for _ in 0..runs {
        let (t0, c0) = (Instant::now(), cpu_s());
        let d = diagnose(&rig, &rec, &DiagnoseOptions::default(), &|_| {})?;
        let wall = t0.elapsed().as_secs_f64();
        let cpu = c0.zip(cpu_s()).map(|(a, b)| b - a);
        let first = d.findings.first();
        println!(
            "{}",
            serde_json::json!({
                "bench": "diagnose",
                "recording": name,
                "recording_s": duration_s,
                "wall_s": wall,
                "cpu_s": cpu,
                "threads": rayon::current_num_threads(),
                "finding": first.map(|f| f.effect.name()),
                "parameters": first.map(|f| serde_json::Value::Object(f.effect.parameters())),
                "fit": [d.fit[0], d.fit[1]],
                "profile": profile::summary(),
            })
        );
    }
    Ok(())
}
