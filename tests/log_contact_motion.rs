//! The two ways world poses are made agree: the contact model poses its links
//! itself (contact::simulate), the lumped models through motion::placement. On
//! rig A under the same load both turn the pinion clockwise at the drive speed
//! and phase the gear so that the teeth interlock the same way, so the logger
//! and renderer show the same rig whichever model ran.

use std::f64::consts::TAU;
use std::path::Path;

use geartwin::contact::{simulate_contact, ContactModel, ContactOptions, ContactRunOptions};
use geartwin::lumped::{simulate_with_motion, Lumped6, SimOptions};
use geartwin::motion::{BodyPose, MotionTrace, RigKinematics};
use geartwin::stiffness::TvmsOptions;

/// Rotation about +z of a pose whose axis is z, rad.
fn angle_z(p: &BodyPose) -> f64 {
    2.0 * p.rotation_xyzw[2].atan2(p.rotation_xyzw[3])
}

/// `a` reduced to (−period/2, period/2].
fn wrap(a: f64, period: f64) -> f64 {
    a - period * (a / period).round()
}

#[test]
fn lumped_and_contact_poses_turn_and_interlock_alike() {
    let rig = geartwin::scene::load(Path::new("scenes/rig_a.urdf")).unwrap();
    let (settle, duration, fs) = (0.02, 0.01, 204_800.0);
    let contact = ContactModel::from_rig(&rig, "main", ContactOptions::default()).unwrap();
    let run = simulate_contact(
        &contact,
        &ContactRunOptions {
            settle_s: settle,
            motion_rate_hz: 1000.0,
            ..ContactRunOptions::new(duration, fs)
        },
        &mut |_| {},
    )
    .unwrap();
    let lumped = Lumped6::from_rig(&rig, "main", &TvmsOptions::default()).unwrap();
    let (_, motion) = simulate_with_motion(
        &lumped,
        &SimOptions {
            settle_s: settle,
            motion_rate_hz: Some(1000.0),
            ..SimOptions::new(duration, fs)
        },
    )
    .unwrap();
    let kin = RigKinematics::new(&rig).unwrap();
    let trace = MotionTrace::from_pair_motion(kin.mesh("main").unwrap(), &motion);
    assert_eq!(run.motion.bodies, trace.bodies);
    // Both number the driven gear's teeth clockwise (they pass the mesh in order).
    assert_eq!(run.motion.clockwise_numbering, trace.clockwise_numbering);
    let ratio = 23.0 / 84.0;
    let omega = rig.drive().speed_rad_per_s;
    let mut compared = 0;
    for f in &run.motion.frames {
        let Some(l) = trace.frames.iter().find(|l| (l.time_s - f.time_s).abs() < 1e-9) else {
            continue;
        };
        compared += 1;
        // The pinion turns clockwise about +z at Ω: −Ω t up to its vibration and
        // windup (~1e-4 rad) and the speed governor's drift (a few mrad).
        for p in [&f.poses[0], &l.poses[0]] {
            assert!(wrap(angle_z(p) + omega * f.time_s, TAU).abs() < 0.01, "t {}", f.time_s);
        }
        // Interlocking: the gear's angle less −ratio × the pinion's is a constant
        // offset; both models put it at the same phase of the gear's tooth pitch
        // (2π/84), up to the elastic windup of the mesh (~6 µm / r_bg ≈ 8e-5 rad)
        // and the two models' different drifts, scaled by the ratio.
        let offset = |fr: &geartwin::motion::MotionFrame| angle_z(&fr.poses[1]) + ratio * angle_z(&fr.poses[0]);
        let d = wrap(offset(f) - offset(l), TAU / 84.0);
        assert!(d.abs() < 3e-3, "t {}: interlock phases differ by {d} rad", f.time_s);
        // Gear centres 107 mm apart in both, within the bearings' deflection (~20 µm).
        for fr in [f, l] {
            let c = fr.poses[1].translation_m;
            assert!((c[0] - 0.107).abs() < 1e-4 && c[1].abs() < 1e-4);
        }
    }
    assert!(compared >= 5, "only {compared} common frames");
}
