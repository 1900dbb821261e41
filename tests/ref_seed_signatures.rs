//! Fault signatures the seeds report, checked on the lumped models.
//!
//! - seed 000 §5 (rig A, 6 DOF): a cracked pinion tooth puts sidebands at the
//!   pinion shaft rate around the mesh harmonics and a once-per-revolution
//!   impulse into the TSA residual, at the cracked tooth's angle;
//! - seeds 002 (abstract) and 004 (RMS and kurtosis against crack length and
//!   torque): the indicators grow with the crack and the load;
//! - seed 000 §5: pitting modulates the mesh less than a crack;
//! - seed 003 (18 DOF): mesh frequency 260 Hz, rocking stronger than yawing,
//!   the crack-side bearing stronger than the other.
//!
//! Where the model does not reproduce a seed's claim, the test asserts what it
//! does predict and says why it differs. The models run as the seeds' do, with
//! conjugate contact only: with the extended contact of loaded teeth (the
//! default, `lumped::corner_contact`) the neighbours' tip corners take load
//! while a cracked tooth deflects, and the crack's impulse spreads (measured:
//! the residual kurtosis of seeds 002/004's depths falls 185 → 172 with depth
//! instead of rising). All figures quoted as "measured" were
//! read off these runs (release build, Dormand–Prince at rtol 1e-6).
//!
//! Rig A runs (`signatures::run_synchronous`) are sampled at 920 samples per
//! pinion revolution (27.6 kHz at 1800 rpm, 40 per mesh period) instead of the
//! sheet's 25.6 kHz, after 8× oversampling and anti-aliased decimation: with
//! the sampling locked to the shaft, the TSA needs no resampling and a healthy
//! mesh-periodic signal stays on the mesh orders to round-off. Sampled at
//! 25.6 kHz without the anti-aliasing filter and resampled to the shaft
//! angle, the healthy model alone showed a TSA residual of ~600 m/s² RMS and
//! sidebands 17 dB below the mesh lines (folded mesh harmonics of the
//! pair-switching steps): the 1.5 mm crack's 39 m/s² would not show.

#[path = "common/signatures.rs"]
mod signatures;

use std::f64::consts::{PI, TAU};

use geartwin::lumped::{Lumped18, LumpedModel};
use geartwin::signal::indicators::{gear_indicators, kurtosis, peak, rms};
use geartwin::signal::spectrum::{amplitude_spectrum, Window};
use geartwin::signal::tsa::{decompose_tsa, time_synchronous_average, TsaBands, TsaComponents};
use geartwin::stiffness::{MeshStiffness, TvmsOptions};
use signatures::{
    argmax_abs, crack_fault, load_variant, mesh_line_energy, minus, record_accelerations, rig_a_at_torque,
    run_synchronous, scene_text, sideband_energy, whole_period_spectrum, with_fault, without_faults, SyncRun,
    SAMPLES_PER_REV,
};

/// Revolutions averaged (10 at 30 Hz: 1/3 s, 3 Hz bins).
const REVOLUTIONS: usize = 10;
/// Rig A's pinion teeth.
const PINION_TEETH: usize = 23;
/// Sidebands counted each side of a mesh harmonic (seed 003's SER counts 6).
const SIDEBANDS: usize = 6;

fn rig_a(fault_xml: &str, torque_nm: f64) -> SyncRun {
    let text = rig_a_at_torque(&with_fault(&scene_text("rig_a.urdf"), fault_xml), torque_nm);
    run_synchronous(&load_variant(&text, "rig_a.urdf"), REVOLUTIONS)
}

fn residual_of(run: &SyncRun) -> TsaComponents {
    let tsa = time_synchronous_average(&run.acc_y, SAMPLES_PER_REV).unwrap();
    assert_eq!(tsa.revolutions, REVOLUTIONS);
    decompose_tsa(&tsa.average, &TsaBands::for_teeth(PINION_TEETH)).unwrap()
}

/// Sideband energy of acc_y around mesh harmonics `h` (m²/s⁴), sidebands at the shaft rate.
fn acc_sidebands(run: &SyncRun, h: std::ops::RangeInclusive<usize>) -> f64 {
    let s = whole_period_spectrum(&run.acc_y, run.sample_rate_hz);
    sideband_energy(&s, PINION_TEETH as f64 * run.shaft_hz, run.shaft_hz, h, SIDEBANDS)
}

fn db(ratio_of_energies: f64) -> f64 {
    10.0 * ratio_of_energies.log10()
}

#[test]
fn seed000_cracked_pinion_adds_shaft_rate_sidebands_and_a_once_per_revolution_impulse_at_tooth_0() {
    // Rig A with the 1.5 mm, 45° crack on pinion tooth 0 (scene rig_a_cracked.urdf's fault).
    let healthy = rig_a("", 40.0);
    let cracked = rig_a(&crack_fault("pinion", 0, 1.5), 40.0);
    let fr = cracked.shaft_hz;
    assert!((fr - 30.0).abs() < 1e-9, "1800 rpm");
    let fm = PINION_TEETH as f64 * fr;
    let (sh, sc) = (
        whole_period_spectrum(&healthy.acc_y, healthy.sample_rate_hz),
        whole_period_spectrum(&cracked.acc_y, cracked.sample_rate_hz),
    );
    let mesh = mesh_line_energy(&sc, fm, 1..=6);
    let (eh, ec) = (
        sideband_energy(&sh, fm, fr, 1..=6, SIDEBANDS),
        sideband_energy(&sc, fm, fr, 1..=6, SIDEBANDS),
    );
    // Sidebands at f_m·h ± j·30 Hz, h = 1..6, j = 1..6. The healthy model's 23
    // identical teeth make acc_y mesh-periodic: its sidebands are round-off
    // (measured 1.3e-18 m²/s⁴, −227 dB re the mesh lines; a real healthy rig has
    // run-out and pitch errors the nominal scene does not). The crack's:
    // 18.9 m²/s⁴, −36 dB re the mesh lines (7.4e4 m²/s⁴). Asserted: ≥ 60 dB
    // over the healthy model and ≥ −50 dB re the mesh lines.
    eprintln!(
        "sidebands: crack {ec:.3e}, healthy {eh:.3e}, mesh {mesh:.3e} m²/s⁴ ({:.1} dB re the mesh lines)",
        db(ec / mesh)
    );
    assert!(db(ec / eh) >= 60.0, "crack {ec:.3e} vs healthy {eh:.3e} m²/s⁴");
    assert!(
        db(ec / mesh) >= -50.0,
        "sidebands {ec:.3e}, mesh lines {mesh:.3e} m²/s⁴"
    );
    // The spacing is the shaft rate: bins half-way between sidebands
    // (h f_m ± (j + 1/2) f_r) hold only the non-periodic remainder of the
    // start (measured 9e-11 m²/s⁴, 5e-12 of the sidebands).
    let between: f64 = (1..=6)
        .flat_map(|h| (0..SIDEBANDS).flat_map(move |j| [-1.0, 1.0].map(|side| (h, j, side))))
        .map(|(h, j, side)| {
            let f = h as f64 * fm + side * (j as f64 + 0.5) * fr;
            sc.amplitude_near(f, 0.0).powi(2)
        })
        .sum();
    assert!(between < 1e-6 * ec, "between sidebands {between:.3e} vs {ec:.3e}");

    // TSA over 10 revolutions; residual = TSA − mesh harmonics − shaft orders 1..3.
    let (rh, rc) = (residual_of(&healthy), residual_of(&cracked));
    let ind = gear_indicators(
        &time_synchronous_average(&cracked.acc_y, SAMPLES_PER_REV)
            .unwrap()
            .average,
        &TsaBands::for_teeth(PINION_TEETH),
    )
    .unwrap();
    // A healthy residual is round-off (measured 1.6e-8 m/s² RMS, its kurtosis
    // meaningless); the crack's is 38.7 m/s² RMS, one impulse per revolution:
    // kurtosis 57, FM4 47 (3 for Gaussian noise). Asserted ≥ 10 each.
    assert!(rms(&rh.residual) < 1e-4 * rms(&rc.residual));
    let k = kurtosis(&rc.residual);
    eprintln!(
        "residual: healthy {:.2e}, crack {:.2} m/s² RMS, kurtosis {k:.1}, FM4 {:.1}",
        rms(&rh.residual),
        rms(&rc.residual),
        ind.fm4
    );
    assert!(k >= 10.0, "residual kurtosis {k}");
    assert!(ind.fm4 >= 10.0, "FM4 {}", ind.fm4);
    // Tooth k's centre line crosses the pitch point at pinion angle 2πk/z (rig
    // A sheet), the tacho's angle 0 for tooth 0, which is TSA sample 0. The
    // residual peaks at −0.8° (measured); asserted within half a mesh pitch
    // (±7.8°) of 0.
    let j = argmax_abs(&rc.residual);
    let angle = TAU * j as f64 / SAMPLES_PER_REV as f64;
    let from_tooth_0 = (angle + PI).rem_euclid(TAU) - PI;
    assert!(
        from_tooth_0.abs() <= PI / PINION_TEETH as f64,
        "residual peak at {:.1}°",
        angle.to_degrees()
    );
}

#[test]
fn seeds002_004_indicators_grow_with_crack_depth() {
    // Seed 004 (Fig. 18): RMS and kurtosis of the vibration grow with the crack;
    // seed 002 applies RMS, kurtosis, crest factor to the pinion's response.
    // Here: rig A at 40 N·m, cracks of 0.5, 1.0, 1.5, 2.0 mm on pinion tooth 0.
    //
    // Which signal: the model has no noise, and its raw acc_y is the mesh
    // waveform (994 m/s² RMS, kurtosis 5.81 from the pair-switching steps)
    // plus the crack's response (5–71 m/s² RMS). The raw RMS grows
    // monotonically (measured 993.90 healthy, 994.24, 995.21, 996.76,
    // 999.50 m/s²) and is asserted so. The raw kurtosis is NOT monotonic:
    // 5.81006, 5.80901, 5.80859, 5.81405, 5.83685: the crack's part is
    // 0.5–7 % of the raw RMS, and whether adding it raises or lowers
    // E[x⁴]/σ⁴ of a peaky waveform depends on where its impulse falls on
    // that waveform; the kurtosis grows only from 1 mm on. So the kurtosis
    // claim is checked on the TSA residual, which isolates the
    // once-per-revolution part: its RMS (4.9, 18.5, 38.7, 68.9 m/s²) and its
    // kurtosis (52.4, 55.3, 57.2, 60.3) both rise with depth. Kurtosis is
    // scale-free, so its rise says the impulse sharpens as it grows, not
    // merely that it grows.
    let depths = [0.5, 1.0, 1.5, 2.0];
    let healthy = rig_a("", 40.0);
    let runs: Vec<SyncRun> = depths
        .iter()
        .map(|&d| rig_a(&crack_fault("pinion", 0, d), 40.0))
        .collect();
    let raw_rms: Vec<f64> = std::iter::once(&healthy).chain(&runs).map(|r| rms(&r.acc_y)).collect();
    let raw_kurt: Vec<f64> = std::iter::once(&healthy)
        .chain(&runs)
        .map(|r| kurtosis(&r.acc_y))
        .collect();
    let res: Vec<Vec<f64>> = runs.iter().map(|r| residual_of(r).residual).collect();
    let res_rms: Vec<f64> = res.iter().map(|r| rms(r)).collect();
    let res_kurt: Vec<f64> = res.iter().map(|r| kurtosis(r)).collect();
    let increasing = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
    eprintln!("raw RMS {raw_rms:.2?}, raw kurtosis {raw_kurt:.5?}, residual RMS {res_rms:.2?}, residual kurtosis {res_kurt:.1?}");
    assert!(increasing(&raw_rms), "raw RMS {raw_rms:?}");
    assert!(increasing(&res_rms), "residual RMS {res_rms:?}");
    assert!(increasing(&res_kurt), "residual kurtosis {res_kurt:?}");
    // Faster than linear in depth (the stiffness loss is): 2.0 mm gives ≥ 8×
    // the residual of 0.5 mm (measured 14×).
    assert!(res_rms[3] >= 8.0 * res_rms[0], "residual RMS {res_rms:?}");
    // What the model predicts for the raw kurtosis: within 1 % of the healthy
    // value up to 2 mm (measured +0.5 %), and increasing from 1 mm on.
    assert!(
        raw_kurt.iter().all(|k| (k / raw_kurt[0] - 1.0).abs() < 0.01),
        "raw kurtosis {raw_kurt:?}"
    );
    assert!(increasing(&raw_kurt[2..]), "raw kurtosis {raw_kurt:?}");
}

#[test]
fn seed004_crack_signature_grows_with_torque_and_vanishes_unloaded() {
    // Seed 004: at 0 N·m the crack has no obvious influence; with torque the
    // sidebands and the vibration grow. The lumped mesh is linear in the
    // approach, and the crack acts through its stiffness loss times the static
    // deflection, which is proportional to the torque: the residual RMS should
    // be proportional to the torque (measured 9.77, 19.48, 38.72, 76.33 m/s² at
    // 10, 20, 40, 80 N·m: ±2 % of proportional), the sideband energy grows
    // about as its square. Unloaded, the nominal model has no excitation at
    // all (no static deflection, no kinematic error): exactly zero vibration,
    // where the seed's rig shows impact noise.
    let torques = [10.0, 20.0, 40.0, 80.0];
    let runs: Vec<SyncRun> = torques
        .iter()
        .map(|&t| rig_a(&crack_fault("pinion", 0, 1.5), t))
        .collect();
    let res_rms: Vec<f64> = runs.iter().map(|r| rms(&residual_of(r).residual)).collect();
    let sb: Vec<f64> = runs.iter().map(|r| acc_sidebands(r, 1..=6)).collect();
    eprintln!("residual RMS {res_rms:.2?} at {torques:?} N·m; sideband energies {sb:.3?}");
    for (i, t) in torques.iter().enumerate() {
        let per_nm = res_rms[i] / t;
        let reference = res_rms[2] / torques[2];
        assert!((per_nm / reference - 1.0).abs() < 0.05, "residual RMS {res_rms:?}");
    }
    assert!(sb.windows(2).all(|w| w[1] > 2.5 * w[0]), "sideband energies {sb:?}");
    let idle = rig_a(&crack_fault("pinion", 0, 1.5), 0.0);
    assert!(
        idle.acc_y.iter().all(|a| a.abs() < 1e-9),
        "unloaded: peak {}",
        peak(&idle.acc_y)
    );
}

#[test]
fn seed000_a_pit_modulates_less_than_a_crack_only_below_the_first_modes() {
    // Seed 000 §5: pitting gives "less pronounced but identifiable sidebands"
    // than a crack. Both faults here are the middle cases of seed 000 §3.1: the
    // 1.5 mm crack, and the pit a_s = 0.7 mm (along the profile), w_s = 4 mm
    // (20 % of the face), h_s = 1 mm, centred on the pitch circle (23 mm) and
    // the face, each on pinion tooth 0. Both are moderate: the worst TVMS loss
    // is 7.5 % (crack) and 6.3 % (pit), asserted within 5–10 %.
    let pit = r#"<pit centre_radius="23 mm" length="0.7 mm" width="4 mm" depth="1 mm" axial_position="10 mm"/>"#;
    let pit_fault = format!(r#"<fault gear="pinion" tooth="0">{pit}</fault>"#);
    let crack = crack_fault("pinion", 0, 1.5);
    let base = scene_text("rig_a.urdf");
    let spec = |f: &str| {
        load_variant(&with_fault(&base, f), "rig_a.urdf")
            .mesh("main")
            .unwrap()
            .spec
            .clone()
    };
    let tvms = |f: &str| MeshStiffness::new(&spec(f), &TvmsOptions::default()).unwrap();
    let (kh, kc, kp) = (tvms(""), tvms(&crack), tvms(&pit_fault));
    let worst = |k: &MeshStiffness| {
        (0..SAMPLES_PER_REV * 4)
            .map(|i| TAU * i as f64 / (SAMPLES_PER_REV * 4) as f64)
            .map(|a| k.stiffness_at(a) / kh.stiffness_at(a))
            .fold(1.0, f64::min)
    };
    for (name, k) in [("crack", &kc), ("pit", &kp)] {
        let w = worst(k);
        assert!((0.90..=0.95).contains(&w), "{name}: worst stiffness ratio {w}");
    }

    let (c, p) = (rig_a(&crack, 40.0), rig_a(&pit_fault, 40.0));
    // Below the model's first lateral–torsional modes at 2.86 and 3.39 kHz
    // (f_m..3 f_m = 690–2070 Hz) the pit's sidebands are the weaker, as the
    // seed says, but only just: measured 0.111 vs 0.160 m²/s⁴, −1.6 dB;
    // asserted ≤ −1 dB. (With point-sampled accelerations the crack's figure
    // was 0.259, −4.2 dB: the aliased stiffness steps' floor, ~0.6 m/s² under
    // every line, was most of it.)
    let (low_c, low_p) = (acc_sidebands(&c, 1..=3), acc_sidebands(&p, 1..=3));
    let (all_c, all_p) = (acc_sidebands(&c, 1..=6), acc_sidebands(&p, 1..=6));
    eprintln!("f_m..3f_m: pit {low_p:.3e}, crack {low_c:.3e}; f_m..6f_m: pit {all_p:.3e}, crack {all_c:.3e}");
    assert!(
        db(low_p / low_c) <= -1.0,
        "f_m..3f_m: pit {low_p:.3e}, crack {low_c:.3e}"
    );
    // Over f_m..6 f_m they are NOT weaker: measured 25.1 vs 18.9 m²/s⁴,
    // +1.2 dB. The pit removes contact width in steps as the contact line
    // enters and leaves its 0.7 mm band, a short, sharp stiffness notch whose
    // spectrum reaches 4–6 f_m (2.8–4.1 kHz, on the modes above); the crack's
    // loss varies smoothly with the load position over the whole contact
    // (26.8° of pinion angle against the pit's 15.4°). A single pitted tooth
    // is as localised a fault as a cracked one; asserted within ±3 dB.
    assert!(
        db(all_p / all_c).abs() <= 3.0,
        "f_m..6f_m: pit {all_p:.3e}, crack {all_c:.3e}"
    );
    // The seed's reason, "the distributed nature of pitting", holds in the
    // limit: the same pit on every tooth is mesh-periodic and leaves no
    // shaft-rate sidebands. What remains is the integrator's error at the pit
    // edges (stiffness steps inside a contact mode, which the switch table
    // does not stop at): measured 7e-5 m²/s⁴, −54 dB re the crack, as large
    // between the sideband bins, and 3e4× smaller at rtol 1e-8. Asserted
    // ≤ −40 dB.
    let everywhere: String = (0..PINION_TEETH)
        .map(|t| format!(r#"<fault gear="pinion" tooth="{t}">{pit}</fault>"#))
        .collect();
    let d = rig_a(&everywhere, 40.0);
    let all_d = acc_sidebands(&d, 1..=6);
    assert!(all_d < 1e-4 * all_c, "pitted all round {all_d:.3e}, crack {all_c:.3e}");
}

#[test]
fn seed003_mesh_frequency_rocking_over_yawing_and_left_right_bearings() {
    // Seed 003's pair in the 18-DOF model (scene seed003_nonuniform.urdf): a
    // 9 mm, 70° crack over the left half of gear tooth 0's face; 71 rad/s. The
    // healthy reference is the same scene without the fault, sliced alike (20).
    let text = scene_text("seed003_nonuniform.urdf");
    let opts = TvmsOptions {
        slices: Some(20),
        ..TvmsOptions::default()
    };
    // Seed 003's model: conjugate contact only (no extended contact).
    let model = |t: &str| {
        let mut m = Lumped18::from_rig(&load_variant(t, "seed003_nonuniform.urdf"), "main", &opts).unwrap();
        m.mesh.set_corner_contact(false);
        m
    };
    let (mc, mh) = (model(&text), model(&without_faults(&text)));
    let coords = ["phi_p", "psi_p", "phi_g", "psi_g", "X_g1", "Y_g1", "X_g2", "Y_g2"];
    let fs = 20_800.0; // 80 samples per mesh period
    let (c, h) = (
        record_accelerations(&mc, &coords, 0.05, 0.6, fs),
        record_accelerations(&mh, &coords, 0.05, 0.6, fs),
    );

    // Mesh frequency: 23 × 71 rad/s / 2π = 259.9 Hz (the seed's 260 Hz); the
    // strongest line of the healthy gear housing below 400 Hz is on it.
    let omega = mc.operating().pinion_speed_rad_s;
    let fm = 23.0 * omega / TAU;
    assert!((fm - 260.0).abs() < 0.5, "f_m {fm}");
    let s = amplitude_spectrum(&h[5], fs, Window::Hann).unwrap();
    let (f_peak, _) = s
        .band(100.0, 400.0)
        .fold((0.0, 0.0), |b, (f, a)| if a > b.1 { (f, a) } else { b });
    assert!((f_peak - fm).abs() <= s.resolution, "line at {f_peak} Hz, f_m {fm} Hz");

    // The crack's response: cracked − healthy over 0.36–0.56 s, around the
    // cracked tooth's second pass at one gear period T_g = 2π·120/(23·71) =
    // 0.4617 s (its first, at t = 0, overlaps the start). The impulses are a
    // gear period apart (the seed says the pinion's: a crack on the gear
    // repeats with the gear); the left housing's peaks at 0.4614 s (measured).
    let (a, b) = ((0.36 * fs) as usize, (0.56 * fs) as usize);
    let d: Vec<Vec<f64>> = c.iter().zip(&h).map(|(x, y)| minus(&x[a..b], &y[a..b])).collect();
    let [dphi_p, dpsi_p, dphi_g, dpsi_g, dx1, dy1, dx2, dy2] = [0, 1, 2, 3, 4, 5, 6, 7].map(|i| &d[i]);
    let t_gear = TAU * 120.0 / (23.0 * omega);
    let t_peak = (a + argmax_abs(dy1)) as f64 / fs;
    assert!((t_peak - t_gear).abs() < 1.0 / fm, "peak at {t_peak} s, T_g {t_gear} s");

    // Rocking over yawing. In the model's frame (y along the LOA) the mesh force
    // and its moments Σ F_s L_s act in y only: the tilt φ (slope in y) is
    // driven, the yaw ψ (slope across the LOA) only through the gyroscopic
    // coupling I_p ω φ̇ (no friction in the scene). Cracked gear: peak φ̈_g
    // 2.92 rad/s², ψ̈_g 0.58 rad/s² (measured); asserted φ̈ ≥ 3 ψ̈.
    assert!(
        peak(dphi_g) >= 3.0 * peak(dpsi_g),
        "φ̈_g {} ψ̈_g {}",
        peak(dphi_g),
        peak(dpsi_g)
    );
    // The seed's frame has the LOA at α_r to the vertical Z (its δ_i projects Z
    // with cos α_r, X with sin α_r), so one tilt about the axis normal to the
    // LOA reads as rocking φ cos α and yawing φ sin α: yaw/rock = tan α_r =
    // 0.364, the seed's 19.6/53.8 = 0.364 exactly. Projected, the model gives
    // 0.3626 (pinion) and 0.370 (gear, plus its gyroscopic yaw) for the peaks;
    // asserted within 3 % and 10 % of tan 20°. The absolute peaks differ from
    // the seed's 53.8 rad/s² (pinion 752, gear 2.74 rad/s² projected): the
    // seed gives no masses or inertias, the scene's solid-steel ones are chosen.
    let tan_a = 20f64.to_radians().tan();
    let seed_frame_ratio = |phi: &[f64], psi: &[f64]| {
        let (ca, sa) = (20f64.to_radians().cos(), 20f64.to_radians().sin());
        let rock: Vec<f64> = phi.iter().zip(psi).map(|(f, p)| f * ca - p * sa).collect();
        let yaw: Vec<f64> = phi.iter().zip(psi).map(|(f, p)| f * sa + p * ca).collect();
        peak(&yaw) / peak(&rock)
    };
    let (rp, rg) = (seed_frame_ratio(dphi_p, dpsi_p), seed_frame_ratio(dphi_g, dpsi_g));
    assert!((rp / tan_a - 1.0).abs() < 0.03, "pinion yaw/rock {rp}");
    assert!((rg / tan_a - 1.0).abs() < 0.10, "gear yaw/rock {rg}");
    // "Vertical bearing vibrations more pronounced than longitudinal": the
    // gear housings' crack response along the LOA is 12× the one across it
    // (measured RMS 0.18 vs 0.014 m/s²); asserted ≥ 5×. Across the LOA only the
    // gyroscopic yaw acts, about the gear centre between symmetric bearings:
    // the two housings move exactly opposite.
    assert!(rms(dy1) >= 5.0 * rms(dx1), "Y {} X {}", rms(dy1), rms(dx1));
    let x_sum: Vec<f64> = dx1.iter().zip(dx2).map(|(p, q)| p + q).collect();
    assert!(peak(&x_sum) < 1e-9 * peak(dx1), "X1 + X2 peak {}", peak(&x_sum));

    // Left (crack side, z = −0.15 m) against right bearing: NOT reproduced for
    // the cracked gear. The seed's left bearing shows "more distinct impact
    // pulses"; here the gear's two housings respond alike: RMS left/right 0.97,
    // peaks 0.86 (measured). Why: with the torque held, weakening the left
    // slices moves load to the right slices at nearly constant total force —
    // a moment, which the bearings at ±0.15 m take as equal and opposite
    // forces — while the change of total force is shared almost equally by
    // bearings placed symmetrically about the mesh. Each housing reads the
    // sum of the translation (mean of the two: 0.168 m/s² RMS) and the tilt
    // (half their difference: 0.065 m/s²); a left/right contrast needs the two
    // comparable and in phase, which the shaft's modes decide, not the crack's
    // side. The pinion's housings (no crack on that shaft) read left/right
    // 1.18 with the same tilt-to-translation ratio, 0.4, and a different
    // phase. Not the cause: the slice lever arms, taken from the pinion's
    // 175 mm face (±83.1 mm) while the contact is the gear's 136 mm: the scene
    // with a 136 mm pinion (±64.6 mm) gives 0.98; nor which gear is cracked: on
    // the pinion, the gear's housings read 0.97 and the pinion's 1.10.
    // Asserted: the gear housings agree within 15 % and the translation
    // exceeds the tilt by ≥ 2× (measured 2.6×).
    let lr = rms(dy1) / rms(dy2);
    assert!((lr - 1.0).abs() < 0.15, "left/right RMS {lr}");
    let mean: Vec<f64> = dy1.iter().zip(dy2).map(|(p, q)| 0.5 * (p + q)).collect();
    let half_diff: Vec<f64> = dy1.iter().zip(dy2).map(|(p, q)| 0.5 * (p - q)).collect();
    assert!(
        rms(&mean) >= 2.0 * rms(&half_diff),
        "{} vs {}",
        rms(&mean),
        rms(&half_diff)
    );
}
