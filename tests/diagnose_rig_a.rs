//! `geartwin diagnose` end to end on rig A (issue 5 §2, §5), at CI size: the
//! recordings shipped under `assets/recordings/` (written by lumped18, a model
//! of higher fidelity than the lumped6 that diagnoses them, with 10 % noise and
//! a slow speed drift): the 2 s control (`cargo run --release
//! --no-default-features --example concealed -- assets/recordings 2 ci`) and
//! the 4 s pinion eccentricity (`… --example concealed -- assets/recordings 4
//! eccentricity_pinion`); the model tolerance against the measured
//! lumped6-vs-lumped18 difference; bad inputs; the breakage fit on a 2 s
//! lumped18 recording of the concealed breakage case (generated in the test).
//!
//! The proof on the 4 s concealed-case set is `#[ignore]`d (minutes):
//! `cargo test --release --no-default-features --test diagnose_rig_a -- --ignored --nocapture`.

use std::path::{Path, PathBuf};
use std::process::Command;

use geartwin::diagnose::concealed::{cases, ci_cases, clean_run, clean_run_with_contact, recording, Case};
use geartwin::diagnose::objective::MODEL_TOLERANCE;
use geartwin::diagnose::sync::{Half, ShaftClock};
use geartwin::diagnose::{diagnose, DiagnoseOptions, Diagnosis, Effect, ModelChoice, ModelSpec, Shaft};

/// The parameter target: key parameters within 20 %.
const PARAMETER_TOLERANCE: f64 = 0.20;
/// The bar for a control: no finding above confidence 0.5.
const CONTROL_CONFIDENCE: f64 = 0.5;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_geartwin"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("geartwin-diag-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn run_cli(recording: &Path, out: &Path) -> serde_json::Value {
    run_cli_on(Path::new("scenes/rig_a.urdf"), recording, out)
}

fn run_cli_on(scene: &Path, recording: &Path, out: &Path) -> serde_json::Value {
    let o = bin()
        .arg("diagnose")
        .arg(scene)
        .arg(recording)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["report.json", "before.csv", "after.csv", "report.html"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

#[test]
fn control_recording_has_no_finding_above_one_half() {
    let out = tmp("control");
    let r = run_cli(Path::new("assets/recordings/rig_a_control_2s.csv.gz"), &out);
    for f in r["findings"].as_array().unwrap() {
        let c = f["confidence"].as_f64().unwrap();
        assert!(c < CONTROL_CONFIDENCE, "control finding {f}");
    }
    assert_eq!(r["verdict"], "no_significant_mismatch");
    // The acquisition delay is calibrated, never a finding.
    assert_eq!(r["calibration"][0]["parameter"], "acquisition_delay_s");
}

/// A control from a generator with conjugate contact (lumped18 without the
/// tip-corner contact, as the seed papers' models; the 2 s CI control's noise
/// and drift): the two contact laws' mesh harmonics differ by far more than
/// any concealed effect (acc_y RMS 860 against 237 m/s²), which, fitted as
/// effects, made a housing resonance at 863 Hz of confidence 0.99 out of
/// it. The contact law is calibrated instead: conjugate, and no finding.
#[test]
fn conjugate_control_calibrates_the_contact_law_and_has_no_finding() {
    let rig18 = geartwin::scene::load(Path::new("assets/recordings/rig_a_lumped18.urdf")).unwrap();
    let rig6 = geartwin::scene::load(Path::new("scenes/rig_a.urdf")).unwrap();
    let case = &ci_cases()[0];
    let fs = 25_600.0;
    let clean = clean_run_with_contact(&rig18, case, 2.0, fs, false).unwrap();
    let rec = recording(&rig18, &clean, case, fs).unwrap();
    let d = diagnose(&rig6, &rec, &DiagnoseOptions::default(), &|_| {}).unwrap();
    for f in &d.findings {
        assert!(f.confidence < CONTROL_CONFIDENCE, "control finding {:?}", f.effect);
    }
    let contact = d.calibration.iter().find(|c| c.parameter == "tip_corner_contact");
    assert_eq!(contact.map(|c| c.fitted), Some(0.0), "calibration {:?}", d.calibration);
}

/// The other way round: the shipped 2 s control (a tip-corner generator)
/// diagnosed against rig A's scene marked `<mesh contact="conjugate">`: the
/// calibration takes the tip-corner law (0 → 1), and nothing is found (a
/// nominal that could not leave its scene's law found a pinion profile
/// deviation of 7.5 µm form at confidence 0.99 on a 4 s tip-corner lumped18
/// control with 10 % noise).
#[test]
fn a_conjugate_scene_calibrates_to_the_tip_corner_law_on_a_tip_corner_control() {
    let path = Path::new("scenes/rig_a.urdf");
    let text = std::fs::read_to_string(path).unwrap();
    let edited = text.replacen(
        "damping_ratio=\"0.07\"",
        "damping_ratio=\"0.07\" contact=\"conjugate\"",
        1,
    );
    assert_ne!(edited, text);
    let rig6 = geartwin::scene::load_str(&edited, path).unwrap();
    let rec = geartwin::record::read(Path::new("assets/recordings/rig_a_control_2s.csv.gz")).unwrap();
    let d = diagnose(&rig6, &rec, &DiagnoseOptions::default(), &|_| {}).unwrap();
    for f in &d.findings {
        assert!(f.confidence < CONTROL_CONFIDENCE, "control finding {:?}", f.effect);
    }
    let contact = d.calibration.iter().find(|c| c.parameter == "tip_corner_contact");
    assert_eq!(
        contact.map(|c| (c.nominal, c.fitted)),
        Some((0.0, 1.0)),
        "calibration {:?}",
        d.calibration
    );
}

/// The shipped 4 s pinion eccentricity (6 µm at 40° from tooth 0 towards
/// tooth 1, lumped18, 10 % noise, speed drift), diagnosed by lumped6 through the
/// CLI: found first, size within 20 %, phase within 20° (measured 6.5 µm at
/// 41.9°). 3 µm is not found: with the accelerations sampled as interval means
/// (`AccelerationSampling`) its signature — sidebands of the mesh harmonics
/// near the pinion's y mode, ≈ 0.25 m/s² per µm and line against a TSA noise
/// of ≈ 0.8 m/s² a line — stays below the 5σ location bar in 4 s at 10 % noise
/// (its earlier finding rode on the point-sampling artefact).
#[test]
fn pinion_eccentricity_is_found_first_or_tied_with_its_size_within_20_percent() {
    let truth = cases().into_iter().find(|c| c.name == "eccentricity_pinion").unwrap();
    let Effect::GearEccentricity {
        eccentricity_m,
        phase_rad,
        ..
    } = truth.effects[0]
    else {
        panic!("the CI case is an eccentricity")
    };
    let out = tmp("eccentricity");
    let r = run_cli(Path::new("assets/recordings/eccentricity_pinion.csv.gz"), &out);
    // The run-out is the first finding, or tied with it and named beside it:
    // a pinion unbalance of ~0.018 kg·m moves the pinion's centre on a 6 µm
    // orbit (F/k below the support's resonance) and explains the order lines
    // as well within the keep threshold (measured: held-out gains 83.7 and
    // 83.4) — the one accelerometer on the pinion bearing cannot tell them
    // apart; the report names both.
    let findings = &r["findings"][0];
    let alternatives = findings["alternatives"].as_array().cloned().unwrap_or_default();
    let first = std::iter::once(findings)
        .chain(alternatives.iter())
        .find(|f| f["effect"] == "gear_eccentricity")
        .unwrap_or_else(|| panic!("no run-out first or tied with the first: {r}"));
    assert_eq!(first["parameters"]["shaft"], "pinion");
    let um = first["parameters"]["eccentricity_um"].as_f64().unwrap();
    let err = (um * 1e-6 / eccentricity_m - 1.0).abs();
    assert!(err < PARAMETER_TOLERANCE, "{um} µm against {} µm", eccentricity_m * 1e6);
    let deg = first["parameters"]["phase_deg"].as_f64().unwrap();
    let off = (deg - phase_rad.to_degrees() + 540.0).rem_euclid(360.0) - 180.0;
    assert!(off.abs() < 20.0, "phase {deg}° against {}°", phase_rad.to_degrees());
    // One metric for fitting and reporting: the kept effect lowers it.
    assert!(r["fit"]["after"].as_f64().unwrap() < r["fit"]["before"].as_f64().unwrap());

    // The finding kept in the twin: its scene element written into rig A's
    // scene, the same recording holds nothing more (no finding at 0.5), and
    // the updated nominal fits it as the first diagnosis's final model did
    // (measured 0.0332 both; within 5 %: the second diagnosis re-calibrates
    // the delay on the updated model).
    let element = first["scene_element"].as_str().expect("a run-out has a scene element");
    let text = std::fs::read_to_string("scenes/rig_a.urdf")
        .unwrap()
        .replace("    <drive ", &format!("    {element}\n    <drive "));
    let dir = tmp("eccentricity_updated_scene");
    std::fs::create_dir_all(&dir).unwrap();
    let updated = dir.join("rig_a_updated.urdf");
    std::fs::write(&updated, text).unwrap();
    let again = run_cli_on(
        &updated,
        Path::new("assets/recordings/eccentricity_pinion.csv.gz"),
        &tmp("eccentricity_updated"),
    );
    for f in again["findings"].as_array().unwrap() {
        assert!(
            f["confidence"].as_f64().unwrap() < CONTROL_CONFIDENCE,
            "finding left: {f}"
        );
    }
    let (after, before_again) = (
        r["fit"]["after"].as_f64().unwrap(),
        again["fit"]["before"].as_f64().unwrap(),
    );
    assert!(
        (before_again / after - 1.0).abs() < 0.05,
        "the updated scene fits at {before_again}, the first diagnosis's final model at {after}"
    );
}

/// The model tolerance ρ stands on a measurement: lumped6 and lumped18 of
/// rig A (the generator of the concealed cases), same speed, same clock,
/// differ on the mesh harmonics below 6 kHz by less than ρ (complex, relative).
#[test]
fn lumped6_and_lumped18_mesh_lines_differ_by_less_than_the_model_tolerance() {
    let fs = 25_600.0;
    let samples = (2.0 * fs) as usize;
    let run = |scene: &str, model: ModelChoice| {
        let rig = geartwin::scene::load(Path::new(scene)).unwrap();
        let mesh = rig.meshes()[0].spec.name.clone();
        ModelSpec::nominal(&rig, &mesh, model)
            .unwrap()
            .simulate(samples, fs)
            .unwrap()
    };
    let l6 = run("scenes/rig_a.urdf", ModelChoice::Lumped6);
    let l18 = run("assets/recordings/rig_a_lumped18.urdf", ModelChoice::Lumped18);
    let pulses: Vec<f64> = l6
        .tacho
        .iter()
        .enumerate()
        .filter(|(_, v)| **v > 0.5)
        .map(|(k, _)| k as f64 / fs)
        .collect();
    let clock = ShaftClock::new(pulses, [23, 84], fs, samples)
        .unwrap()
        .with_band(6000.0);
    let (a, b) = (
        clock.analyse(&l6.channels).unwrap(),
        clock.analyse(&l18.channels).unwrap(),
    );
    let ci = a.channels.iter().position(|c| c == "acc_y").unwrap();
    let (x6, x18) = (a.set(ci, Shaft::Pinion, Half::All), b.set(ci, Shaft::Pinion, Half::All));
    let mut worst: f64 = 0.0;
    for k in (23..x6.coef.len()).step_by(23) {
        worst = worst.max((x6.coef[k] - x18.coef[k]).norm() / x18.coef[k].norm());
    }
    assert!(
        worst < MODEL_TOLERANCE,
        "lumped6 vs lumped18 mesh lines differ by {worst}"
    );
}

/// The stderr of a diagnosis of `recording` that must fail.
fn failure(recording: &Path, out: &str) -> String {
    let o = bin()
        .args(["diagnose", "scenes/rig_a.urdf"])
        .arg(recording)
        .arg("--out")
        .arg(tmp(out))
        .output()
        .unwrap();
    assert!(!o.status.success());
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn bad_inputs_give_errors_that_name_the_file() {
    let missing = tmp("no_such_recording.csv.gz");
    let err = failure(&missing, "bad1");
    assert!(err.contains("no_such_recording"), "{err}");
    // The I/O cause once, not once per error in the chain.
    assert_eq!(err.matches("os error").count(), 1, "{err}");

    // A recording too short to average: 0.1 s is 3 pinion revolutions.
    let rec = geartwin::record::read(Path::new("assets/recordings/rig_a_control_2s.csv.gz")).unwrap();
    let mut short = geartwin::record::Recording::new(rec.sample_rate_hz, rec.operating_point.clone()).unwrap();
    for c in &rec.channels {
        short
            .push_channel(c.name.clone(), c.meta.clone(), c.samples[..2560].to_vec())
            .unwrap();
    }
    let path = tmp("too_short.csv");
    geartwin::record::write(&short, &path).unwrap();
    let err = failure(&path, "bad2");
    assert!(
        err.contains("too_short.csv") && err.contains("pinion revolutions"),
        "{err}"
    );

    // A recording whose channels the scene's probes do not give.
    let mut renamed = geartwin::record::Recording::new(rec.sample_rate_hz, rec.operating_point.clone()).unwrap();
    for c in &rec.channels {
        let name = if c.meta.is_tacho() {
            c.name.clone()
        } else {
            format!("{}_other", c.name)
        };
        renamed.push_channel(name, c.meta.clone(), c.samples.clone()).unwrap();
    }
    let path = tmp("other_channels.csv");
    geartwin::record::write(&renamed, &path).unwrap();
    let err = failure(&path, "bad3");
    assert!(err.contains("other_channels.csv") && err.contains("probes"), "{err}");

    // An accelerometer in volts (no sensitivity applied): not comparable with
    // the model's m/s², and said so with the channel's name.
    let mut volts = geartwin::record::Recording::new(rec.sample_rate_hz, rec.operating_point.clone()).unwrap();
    for c in &rec.channels {
        let mut meta = c.meta.clone();
        if c.name == "acc_y" {
            meta.unit = Some("V".into());
        }
        volts.push_channel(c.name.clone(), meta, c.samples.clone()).unwrap();
    }
    let path = tmp("in_volts.csv");
    geartwin::record::write(&volts, &path).unwrap();
    let err = failure(&path, "bad4");
    assert!(
        err.contains("in_volts.csv") && err.contains("acc_y") && err.contains("m/s^2"),
        "{err}"
    );
}

/// Regression (breakage_pinion was fitted as a 2.23 mm crack): a chipped tip
/// makes its pair leave the mesh early, two stiffness steps whose ringing turns
/// by kΔθ at order k as the window Δθ grows, so a 0.05 mm chip already gives a
/// step's full response and J over the height has a well every few hundredths
/// of a mm; the old fit (tooth-0 shape at 1 mm scaled by a secant in size)
/// ended at its 0.05 mm bound with J_A above the base's. The breakage fit of
/// `diagnose::breakage` scans the windows; on a 2 s lumped18 recording of the
/// concealed case it finds the tooth, the height within 20 % and halves J_A.
#[test]
fn breakage_is_fitted_at_its_tooth_and_height_on_a_short_recording() {
    use geartwin::diagnose::fit::{fit_candidate, CandidateKind};
    let rig18 = geartwin::scene::load(Path::new("assets/recordings/rig_a_lumped18.urdf")).unwrap();
    let rig6 = geartwin::scene::load(Path::new("scenes/rig_a.urdf")).unwrap();
    let truth = Effect::ToothBreakage {
        shaft: Shaft::Pinion,
        tooth: 17,
        height_lost_m: 0.6e-3,
    };
    // At 10 % noise: the fit's resolution is checked here, not the
    // concealment (the proof's case has more noise, to hide it in the raw
    // waveform, and its J_A then stays near the number of lines).
    let case = Case {
        noise_fraction: 0.10,
        ..cases().into_iter().find(|c| c.effects == [truth.clone()]).unwrap()
    };
    let fs = 25_600.0;
    let clean = clean_run(&rig18, &case, 2.0, fs).unwrap();
    let rec = recording(&rig18, &clean, &case, fs).unwrap();
    let al = geartwin::diagnose::align(&rig6, &rec, &DiagnoseOptions::default()).unwrap();
    let ev0 = al.evaluator(al.nominal.clone());
    let nominal = ev0.run_spec(&al.nominal, Vec::new()).unwrap();
    let (spec, _, base, base_fit) = geartwin::diagnose::calibrate::calibrate_delay(&ev0, &nominal).unwrap();
    let ev = al.evaluator(spec);
    let fit = fit_candidate(&ev, &base, &base_fit, CandidateKind::Breakage(Shaft::Pinion)).unwrap();
    let found = fit.effects.first().cloned().unwrap();
    let err = parameter_error(&truth, &found);
    assert!(
        err.is_some_and(|e| e.abs() < PARAMETER_TOLERANCE),
        "found {found:?}, error {err:?}"
    );
    assert!(
        fit.j[1] < 0.5 * base_fit.j[1],
        "J_A {} against the base's {}",
        fit.j[1],
        base_fit.j[1]
    );
}

/// Relative error of the key parameter of `found` against `truth` (same effect
/// and shaft), or None when they are not the same effect.
fn parameter_error(truth: &Effect, found: &Effect) -> Option<f64> {
    use Effect::*;
    match (truth, found) {
        (
            GearEccentricity {
                shaft: a,
                eccentricity_m: x,
                ..
            },
            GearEccentricity {
                shaft: b,
                eccentricity_m: y,
                ..
            },
        ) if a == b => Some(y / x - 1.0),
        (
            ToothCrack {
                shaft: a,
                tooth: t,
                depth_m: x,
            },
            ToothCrack {
                shaft: b,
                tooth: u,
                depth_m: y,
            },
        ) if a == b && t == u => Some(y / x - 1.0),
        (
            ToothBreakage {
                shaft: a,
                tooth: t,
                height_lost_m: x,
            },
            ToothBreakage {
                shaft: b,
                tooth: u,
                height_lost_m: y,
            },
        ) if a == b && t == u => Some(y / x - 1.0),
        (SupportStiffness { shaft: a, k_n_per_m: x }, SupportStiffness { shaft: b, k_n_per_m: y }) if a == b => {
            Some(y / x - 1.0)
        }
        (
            ToothPitting {
                shaft: a,
                tooth: t,
                area_m2: x,
            },
            ToothPitting {
                shaft: b,
                tooth: u,
                area_m2: y,
            },
        ) if a == b && t == u => Some(y / x - 1.0),
        (ToothFriction { coefficient: x }, ToothFriction { coefficient: y }) => Some(y / x - 1.0),
        (
            MassUnbalance {
                shaft: a,
                unbalance_kg_m: x,
                form: f,
                ..
            },
            MassUnbalance {
                shaft: b,
                unbalance_kg_m: y,
                form: g,
                ..
            },
        ) if a == b && f == g => Some(y / x - 1.0),
        // The housing's key parameter is its resonance (its damping ratio is
        // printed in the table beside it).
        (HousingFlexibility { frequency_hz: x, .. }, HousingFlexibility { frequency_hz: y, .. }) => Some(y / x - 1.0),
        _ => (truth.name() == found.name() && truth.shaft() == found.shaft()).then_some(f64::NAN),
    }
}

fn diagnose_case(
    rig18: &geartwin::scene::Rig,
    rig6: &geartwin::scene::Rig,
    case: &Case,
    corner_contact: bool,
) -> (Diagnosis, f64) {
    let fs = 25_600.0;
    let clean = clean_run_with_contact(rig18, case, 4.0, fs, corner_contact).unwrap();
    let rec = recording(rig18, &clean, case, fs).unwrap();
    let t = std::time::Instant::now();
    let d = diagnose(rig6, &rec, &DiagnoseOptions::default(), &|_| {}).unwrap();
    (d, t.elapsed().as_secs_f64())
}

/// The concealed-case proof (4 s recordings, issue 5 §5): prints the table and
/// checks what this branch claims: no finding above 0.5 on the controls;
/// the `claimed` cases found first (or tied for first: a rival within the
/// keep threshold, which the finding names and whose confidence it lowers)
/// with their key parameter within 20 % and the fit at least halved.
#[test]
#[ignore = "minutes: generates and diagnoses the 4 s concealed cases"]
fn concealed_cases_are_diagnosed() {
    // What is claimed with the accelerations sampled as interval means
    // (README table): every single-effect case but the pit, and both effects
    // of the two-effect case.
    let claimed: Vec<&str> = SINGLE_EFFECT_CLAIMED
        .into_iter()
        .chain(["eccentricity_and_crack"])
        .collect();
    proof(true, &claimed);
}

/// The same cases from a generator with conjugate contact (lumped18 without
/// tip-corner contact, as the seed papers' models): the diagnosis calibrates
/// its contact law to conjugate (`calibrate::calibrate_contact`) and must
/// meet the same targets (README, second table) on the single-effect cases
/// (the two-effect case's run-out is 25 % small there).
#[test]
#[ignore = "minutes: generates and diagnoses the 4 s concealed cases"]
fn concealed_cases_from_a_conjugate_generator_are_diagnosed() {
    proof(false, &SINGLE_EFFECT_CLAIMED);
}

/// Issue 5 §5: "the effect must not be visible in the raw waveform". For
/// every effect case and both generator contact laws, the RMS of the
/// effect's noise-free waveform is under the case's noise σ on every channel
/// (SNR below 0 dB per sample). 1 s (8 gear turns; the effects repeat with
/// the turns), about 2 minutes. Measured at 4 s (`examples/concealment`,
/// README "Concealment"): largest 0.70 (support, tip-corner).
#[test]
#[ignore = "minutes: 48 lumped18 runs"]
fn every_concealed_effect_is_under_the_noise_in_the_raw_waveform() {
    use geartwin::diagnose::concealed::raw_waveform_ratio;
    let rig18 = geartwin::scene::load(Path::new("assets/recordings/rig_a_lumped18.urdf")).unwrap();
    let mut over = Vec::new();
    for corner_contact in [true, false] {
        for case in cases().into_iter().filter(|c| !c.effects.is_empty()) {
            let (ratio, channel) = raw_waveform_ratio(&rig18, &case, 1.0, 25_600.0, corner_contact).unwrap();
            println!(
                "{} (corner contact {corner_contact}): {ratio:.3} σ on {channel}",
                case.name
            );
            if ratio >= 1.0 {
                over.push(format!("{} ({corner_contact}): {ratio:.2} σ on {channel}", case.name));
            }
        }
    }
    assert!(over.is_empty(), "visible in the raw waveform: {over:?}");
}

/// The single-effect cases claimed of both generators: all but the pit's
/// area (+148 % and +153 %: the two models' pits differ, README).
const SINGLE_EFFECT_CLAIMED: [&str; 10] = [
    "eccentricity_pinion",
    "eccentricity_gear",
    "support_pinion",
    "crack_pinion",
    "breakage_pinion",
    "housing",
    "unbalance_pinion",
    "unbalance_mass_centre_pinion",
    "crack_gear",
    "friction",
];

fn proof(corner_contact: bool, claimed: &[&str]) {
    let rig18 = geartwin::scene::load(Path::new("assets/recordings/rig_a_lumped18.urdf")).unwrap();
    let rig6 = geartwin::scene::load(Path::new("scenes/rig_a.urdf")).unwrap();
    let mut failures = Vec::new();
    println!("| case | true | found first | parameter error | fit before -> after | contact | s |");
    // GEARTWIN_PROOF_CASES=a,b runs only the named cases (for iterating on
    // a few; the proof is the whole set).
    let only: Option<Vec<String>> = std::env::var("GEARTWIN_PROOF_CASES")
        .ok()
        .map(|v| v.split(',').map(str::to_string).collect());
    for case in cases()
        .into_iter()
        .filter(|c| only.as_ref().is_none_or(|o| o.iter().any(|n| n == c.name)))
    {
        let (d, secs) = diagnose_case(&rig18, &rig6, &case, corner_contact);
        let contact = if d.calibration.iter().any(|c| c.parameter == "tip_corner_contact") {
            "conjugate"
        } else {
            "tip-corner"
        };
        let truth: Vec<String> = case
            .effects
            .iter()
            .map(|e| format!("{} {}", e.name(), serde_json::Value::Object(e.parameters())))
            .collect();
        let first = d.findings.first();
        let err = match (case.effects.first(), first) {
            (Some(t), Some(f)) => parameter_error(t, &f.effect),
            _ => None,
        };
        // The true effect named beside the first finding as a tied
        // alternative (held-out gain within the keep threshold of the
        // first's), and its parameter error.
        let tied = match (case.effects.first(), first) {
            (Some(t), Some(f)) if err.is_none() => f.alternatives.iter().find_map(|a| parameter_error(t, &a.effect)),
            _ => None,
        };
        println!(
            "| {} | {} | {} | {} | {:.3} -> {:.3} | {contact} | {secs:.0} |",
            case.name,
            if truth.is_empty() {
                "none".into()
            } else {
                truth.join("; ")
            },
            if d.findings.is_empty() {
                "none".to_string()
            } else {
                d.findings
                    .iter()
                    .map(|f| {
                        format!(
                            "{} {} ({:.2})",
                            f.effect.name(),
                            serde_json::Value::Object(f.effect.parameters()),
                            f.confidence
                        )
                    })
                    .collect::<Vec<_>>()
                    .join("; ")
            },
            match (err, tied) {
                (Some(e), _) => format!("{:+.0} %", e * 100.0),
                (None, Some(e)) => format!("tied rival {:+.0} %", e * 100.0),
                _ => "-".into(),
            },
            d.fit[0],
            d.fit[1],
        );
        if case.effects.is_empty() && d.findings.iter().any(|f| f.confidence >= CONTROL_CONFIDENCE) {
            failures.push(format!("{}: a finding on a control", case.name));
        }
        if claimed.contains(&case.name) {
            let within = |e: Option<f64>| e.is_some_and(|e| e.abs() < PARAMETER_TOLERANCE);
            // One effect: found first (or tied with the first). Several: each
            // found among the findings (or named as a finding's tied
            // alternative), the first finding being one of them.
            let found = if case.effects.len() == 1 {
                within(err) || within(tied)
            } else {
                let named = |t: &Effect| {
                    d.findings.iter().any(|f| {
                        within(parameter_error(t, &f.effect))
                            || f.alternatives.iter().any(|a| within(parameter_error(t, &a.effect)))
                    })
                };
                let first_true =
                    first.is_some_and(|f| case.effects.iter().any(|t| within(parameter_error(t, &f.effect))));
                first_true && case.effects.iter().all(named)
            };
            let ok = found && d.fit[1] <= 0.5 * d.fit[0];
            if !ok {
                failures.push(format!(
                    "{}: not found first within 20 % with the fit halved",
                    case.name
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}
