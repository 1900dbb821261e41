//! The tacho-free order-domain updating and diagnosis of a gear train
//! (issue 5 §3; `diagnose::train_fit`) on recordings with a known truth: the
//! two-stage SpectraQuest replica run by the train model with a mesh
//! stiffness, sensor gains, sensor mounts and (for the diagnosis) a broken
//! tooth of our choosing, plus white measurement noise. These check that the
//! pipeline recovers what was put in; what it finds on the real recordings is
//! in the README ("Real recordings").

use std::path::Path;

use geartwin::diagnose::concealed::Normal;
use geartwin::diagnose::train_diagnose;
use geartwin::diagnose::train_fit::{self, TrainCalibration};
use geartwin::lumped::{simulate_train_channels, LumpedTrain};
use geartwin::record::{ChannelMeta, OperatingPoint, Recording};
use geartwin::scene::{self, Rig};
use geartwin::stiffness::TvmsOptions;

const FS: f64 = 12800.0;
/// 80 input revolutions at 30 Hz: 8 blocks of the train's 10-revolution period.
const SAMPLES: usize = 34_560;

fn rig() -> Rig {
    scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/spectraquest_gfd.urdf")).unwrap()
}

/// Per channel: gain and mount of the synthetic sensors.
const SENSORS: [(f64, f64); 4] = [(2.0, 2600.0), (0.5, 1800.0), (1.0, 3400.0), (3.0, 2200.0)];
const MOUNT_DAMPING: f64 = 0.06;

/// A recording of `truth` through the synthetic sensors, with white noise of
/// `noise` × each channel's RMS.
fn recording(truth: &Rig, noise: f64, seed: u64) -> Recording {
    let model = LumpedTrain::from_rig(truth, &TvmsOptions::default()).unwrap();
    let channels = simulate_train_channels(&model, truth, SAMPLES, FS, 0.1).unwrap();
    let op = OperatingPoint {
        pinion_speed_rpm: Some(1800.0),
        ..OperatingPoint::default()
    };
    let mut rec = Recording::new(FS, op).unwrap();
    let mut rng = Normal::new(seed);
    for (i, (name, x)) in channels.into_iter().enumerate() {
        let (gain, f_h) = SENSORS[i];
        let y: Vec<f64> = analog_mount(&x, f_h, MOUNT_DAMPING)
            .into_iter()
            .map(|v| gain * v)
            .collect();
        let rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
        let y = y.into_iter().map(|v| v + noise * rms * rng.sample()).collect();
        let meta = ChannelMeta {
            quantity: Some("acceleration".into()),
            unit: Some("unknown".into()),
            ..ChannelMeta::default()
        };
        rec.push_channel(name, meta, y).unwrap();
    }
    rec
}

/// `x` through the base-excited mount H(s) = (2ζω s + ω²)/(s² + 2ζω s + ω²)
/// (the transmissibility `HousingSensor` gives the fit), applied exactly in
/// the frequency domain: the bilinear filter of `HousingSensor::apply` warps
/// the lines at 1–3.6 kHz of a 12.8 kHz record by several per cent, which is
/// a difference of generator and fit, not of the rig.
fn analog_mount(x: &[f64], f_h: f64, zeta: f64) -> Vec<f64> {
    use rustfft::num_complex::Complex;
    let n = x.len();
    let mut buf: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(*v, 0.0)).collect();
    let mut planner = rustfft::FftPlanner::new();
    planner.plan_fft_forward(n).process(&mut buf);
    let w = std::f64::consts::TAU * f_h;
    for (k, v) in buf.iter_mut().enumerate() {
        let f = if k <= n / 2 { k as f64 } else { k as f64 - n as f64 } * FS / n as f64;
        let s = Complex::new(0.0, std::f64::consts::TAU * f);
        *v *= (2.0 * zeta * w * s + w * w) / (s * s + 2.0 * zeta * w * s + w * w);
    }
    planner.plan_fft_inverse(n).process(&mut buf);
    buf.iter().map(|v| v.re / n as f64).collect()
}

fn quiet(_: &str) {}

fn updated(truth: &Rig) -> (train_fit::Updated, TrainCalibration) {
    let rec = recording(truth, 0.1, 1);
    let u = train_fit::update(&rig(), &rec, "synthetic healthy", &[], &quiet).unwrap();
    let cal = u.calibration.clone();
    (u, cal)
}

#[test]
fn update_recovers_the_mesh_stiffness_and_the_sensors() {
    // Truth: mesh stiffness ×1.25, the scene's damping 0.07 and supports (all
    // on the update's grid, so a right fit lands on them exactly), and the
    // sensors above; 10 % noise.
    let truth = train_fit::adjusted_rig(
        &rig(),
        train_fit::Adjustment {
            stiffness_scale: 1.25,
            ..Default::default()
        },
    );
    let (u, cal) = updated(&truth);
    assert_eq!(cal.stiffness_scale, 1.25, "{cal:#?}");
    // The truth's contact law (the scene's tip-corner contact), against the
    // conjugate law on the same grid.
    assert!(cal.tip_corner_contact, "{cal:#?}");
    // The mesh damping is not identified by the mesh harmonics when every
    // channel's mount damping is free as well: measured, 0.035 fits this
    // recording of the true 0.07 to 0.43 dB RMS, within its noise. It is not
    // asserted.
    assert_eq!(cal.support_scale, 1.0, "{cal:#?}");
    for (c, (gain, f_h)) in cal.channels.iter().zip(SENSORS) {
        // Gains within 5 % (10 % noise over the 8 mesh harmonics).
        assert!(
            (c.gain / gain - 1.0).abs() < 0.05,
            "{}: gain {} for {gain}",
            c.channel,
            c.gain
        );
        // Mount frequency within one step of the grid (its ratio is
        // (0.45 f_s / 300 Hz)^(1/39) = 1.079).
        let f = c.mount_frequency_hz.expect("a mount");
        assert!(
            (f / f_h).ln().abs() < 1.079f64.ln(),
            "{}: mount {f} Hz for {f_h}",
            c.channel
        );
    }
    // The fit falls from the nominal model's (stiffness ×1, no mounts) to
    // the updated one's, here to the noise: at least by half.
    assert!(cal.fit_db[1] < 0.5 * cal.fit_db[0], "{:?}", cal.fit_db);
    // Judged on another recording of the same rig (another noise draw):
    // the updated model fits it better, with the gains carried over.
    let other = recording(&truth, 0.1, 7);
    let k = train_fit::check(&rig(), &u, &other, "synthetic other").unwrap();
    assert!(k.carried_db[1] < 0.5 * k.carried_db[0], "{k:?}");
}

#[test]
fn diagnose_names_the_shaft_of_a_broken_tooth_and_nothing_on_a_control() {
    let healthy = rig();
    let (_, cal) = updated(&healthy);
    // Control: another healthy recording. No shaft located, no finding.
    let control = train_diagnose::diagnose(&healthy, &recording(&healthy, 0.1, 3), &cal, false, &quiet).unwrap();
    assert!(control.findings.is_empty(), "control: {:#?}", control.findings);
    // A tooth of the output gear (64 teeth, module 1.5 mm) broken 0.75 mm
    // from the tip: the output shaft's lines rise.
    let mut broken = healthy.clone();
    train_diagnose::break_tooth(&mut broken, "gear_64", 0.75e-3);
    let d = train_diagnose::diagnose(&healthy, &recording(&broken, 0.1, 4), &cal, false, &quiet).unwrap();
    assert_eq!(
        d.located.first().map(|e| e.shaft.as_str()),
        Some("output_shaft"),
        "{:#?}",
        d.excess
    );
    let (f, confidence) = d.findings.first().expect("a finding");
    assert_eq!(f.shaft, "output_shaft");
    assert_eq!(f.gear, "gear_64");
    assert!(*confidence > 0.5, "{confidence}");
    // The fitted height on the breakage grid (0.05, 0.1, 0.25, 0.5, 1, 1.5, 2.25
    // modules): the true half module.
    assert!((f.height_lost_m - 0.75e-3).abs() < 1e-9, "{}", f.height_lost_m);
}
