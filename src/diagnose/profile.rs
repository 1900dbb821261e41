//! Where a diagnosis spends its time: model runs (by length) and synchronous
//! analyses, counted always (relaxed atomics, a few per model run) and printed
//! through the progress callback at the end of [`super::diagnose`] when the
//! environment variable `GEARTWIN_DIAG_PROFILE` is set. Seconds are summed
//! over the threads that ran them (wall time of each call, so under two
//! threads they can exceed the diagnosis's wall time).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Calls and summed seconds of one kind of work.
#[derive(Debug)]
pub struct Counter {
    name: &'static str,
    calls: AtomicU64,
    nanos: AtomicU64,
    samples: AtomicU64,
}

impl Counter {
    const fn new(name: &'static str) -> Self {
        Counter {
            name,
            calls: AtomicU64::new(0),
            nanos: AtomicU64::new(0),
            samples: AtomicU64::new(0),
        }
    }

    /// Runs `f`, counting one call over `samples` samples and its time.
    pub fn time<T>(&self, samples: usize, f: impl FnOnce() -> T) -> T {
        let t = Instant::now();
        let out = f();
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.samples.fetch_add(samples as u64, Ordering::Relaxed);
        self.nanos.fetch_add(t.elapsed().as_nanos() as u64, Ordering::Relaxed);
        out
    }

    fn line(&self) -> String {
        let calls = self.calls.load(Ordering::Relaxed);
        let s = self.nanos.load(Ordering::Relaxed) as f64 * 1e-9;
        let samples = self.samples.load(Ordering::Relaxed);
        format!(
            "{}: {calls} calls, {s:.1} s ({:.3} s a call), {:.2} M samples",
            self.name,
            s / calls.max(1) as f64,
            samples as f64 * 1e-6
        )
    }

    fn reset(&self) {
        self.calls.store(0, Ordering::Relaxed);
        self.nanos.store(0, Ordering::Relaxed);
        self.samples.store(0, Ordering::Relaxed);
    }
}

/// Model runs (build, integration, decimation): [`super::ModelSpec::simulate`].
pub static MODEL_RUNS: Counter = Counter::new("model runs");
/// Of the model runs: building the model (TVMS tables): `from_rig`.
pub static MODEL_BUILDS: Counter = Counter::new("of which model builds");
/// Of the model runs: the integration ([`crate::lumped::simulate`]).
pub static INTEGRATIONS: Counter = Counter::new("of which integrations");
/// Integrator steps and right-hand-side evaluations of the model runs.
pub static SOLVER_STEPS: AtomicU64 = AtomicU64::new(0);
/// See [`SOLVER_STEPS`].
pub static RHS_EVALS: AtomicU64 = AtomicU64::new(0);
/// Synchronous analyses of a signal set: [`super::sync::ShaftClock::analyse`].
pub static ANALYSES: Counter = Counter::new("synchronous analyses");

/// Wall seconds of the diagnosis's steps, in order.
static STEPS: Mutex<Vec<(String, f64)>> = Mutex::new(Vec::new());

/// Records that step `name` took `seconds` of wall time.
pub fn step(name: &str, seconds: f64) {
    if let Ok(mut s) = STEPS.lock() {
        s.push((name.to_string(), seconds));
    }
}

/// Whether `GEARTWIN_DIAG_PROFILE` asks for the profile.
pub fn enabled() -> bool {
    std::env::var_os("GEARTWIN_DIAG_PROFILE").is_some()
}

/// The counters since the last [`reset`], one line each (samples at the
/// recording's rate).
pub fn summary() -> String {
    let steps = STEPS
        .lock()
        .map(|s| {
            s.iter()
                .map(|(n, t)| format!("{n} {t:.1} s"))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default();
    format!(
        "{}; solver: {:.2} M steps, {:.2} M rhs evaluations; steps: {steps}",
        [&MODEL_RUNS, &MODEL_BUILDS, &INTEGRATIONS, &ANALYSES]
            .map(Counter::line)
            .join("; "),
        SOLVER_STEPS.load(Ordering::Relaxed) as f64 * 1e-6,
        RHS_EVALS.load(Ordering::Relaxed) as f64 * 1e-6
    )
}

/// Zeroes the counters (at the start of a diagnosis).
pub fn reset() {
    for c in [&MODEL_RUNS, &MODEL_BUILDS, &INTEGRATIONS, &ANALYSES] {
        c.reset();
    }
    SOLVER_STEPS.store(0, Ordering::Relaxed);
    RHS_EVALS.store(0, Ordering::Relaxed);
    if let Ok(mut s) = STEPS.lock() {
        s.clear();
    }
}
