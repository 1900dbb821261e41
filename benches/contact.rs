//! Benchmark of the contact model (issue 4): 1 s of rig A at the physics time
//! step, with the cost per step and where it goes; and the same second with the
//! closed-form pair selection instead of rapier's narrow phase, and of the
//! 6-DOF lumped model, measured in the same run.
//!
//! `cargo bench --bench contact` (add `-- --quick` for 0.2 s). One run each:
//! the figures are wall times on whatever else the machine is doing.

use std::time::Instant;

use geartwin::contact::{simulate_contact, CandidateSource, ContactModel, ContactOptions, ContactRunOptions};
use geartwin::lumped::{simulate, Lumped6, SimOptions};
use geartwin::scene;
use geartwin::stiffness::TvmsOptions;

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let duration = if quick { 0.2 } else { 1.0 };
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf");
    let rig = scene::load(&path).expect("rig A");
    let fs = 25_600.0 * 8.0;
    println!("rig A, {duration} s recorded after 0.1 s of settling, probes at {fs} Hz");
    for (label, candidates, profile) in [
        (
            "contact, rapier narrow phase (stages timed)",
            CandidateSource::Rapier,
            true,
        ),
        ("contact, rapier narrow phase", CandidateSource::Rapier, false),
        ("contact, closed-form pair selection", CandidateSource::Kinematic, false),
    ] {
        let model = ContactModel::from_rig(
            &rig,
            "main",
            ContactOptions {
                candidates,
                ..ContactOptions::default()
            },
        )
        .expect("contact model");
        let opts = ContactRunOptions {
            profile,
            motion_rate_hz: 0.0,
            ..ContactRunOptions::new(duration, fs)
        };
        let run = simulate_contact(&model, &opts, &mut |_| {}).expect("run");
        let s = run.stats;
        let per = |t: f64| t / s.steps as f64 * 1e6;
        println!(
            "{label}: {:.2} s wall, {} steps of {:.3} µs, {:.2} µs/step",
            s.wall_s,
            s.steps,
            s.time_step_s * 1e6,
            per(s.wall_s)
        );
        println!(
            "    contact law {:.2} µs/step ({:.1} pairs tested, {:.2} loaded); rapier step {:.2} µs/step",
            per(s.forces_s),
            s.candidates_per_step,
            s.contacts_per_step,
            per(s.rapier_s)
        );
        if profile {
            println!(
                "    of rapier: broad phase {:.2}, narrow phase {:.2}, solver/integration {:.2} µs/step; \
                 the rest (island, bookkeeping, timers) {:.2}",
                per(s.broad_phase_s),
                per(s.narrow_phase_s),
                per(s.solver_s),
                per(s.rapier_s - s.broad_phase_s - s.narrow_phase_s - s.solver_s)
            );
        }
    }
    let lumped = Lumped6::from_rig(&rig, "main", &TvmsOptions::default()).expect("lumped6");
    let t = Instant::now();
    let sim = simulate(&lumped, &SimOptions::new(duration, fs)).expect("lumped run");
    println!(
        "lumped6 (Dopri5): {:.2} s wall, {} steps",
        t.elapsed().as_secs_f64(),
        sim.stats.steps
    );
}
