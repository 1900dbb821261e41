//! Faults in the mesh stiffness: cracks (seed 000 §2.2, seed 003 slicing),
//! pitting (seed 000 §2.3), profile deviations and static TE.

mod common;

use std::f64::consts::PI;

use geartwin::gear::{
    ContactPair, CrackPath, FaceProfile, MeshSpec, Pit, ProfileDeviation, RootCrack, TeethSelection, ToothFaults,
};
use geartwin::stiffness::{MeshStiffness, PairState, TvmsOptions};

/// Interpolation in the tooth tables is linear on 257 points; healthy and
/// cracked tables share the grid, so outside the cracked tooth's mesh they are
/// identical to rounding.
const SAME: f64 = 1e-12;

fn crack(depth_m: f64) -> RootCrack {
    RootCrack {
        path: CrackPath::Straight {
            depth_m,
            angle_rad: 45f64.to_radians(),
            start_radius_m: None,
        },
        across_face: FaceProfile::default(),
    }
}

fn with_pinion_faults(f: ToothFaults) -> MeshSpec {
    let mut m = common::rig_a();
    m.pinion_faults = f;
    m
}

fn tooth0_in_mesh(ms: &MeshStiffness, theta: f64) -> bool {
    let mut v: Vec<ContactPair> = Vec::new();
    ms.geometry.pairs_at(theta, &mut v);
    v.iter().any(|p| p.pinion_tooth == 0)
}

/// Minimum stiffness over one pinion revolution.
fn rev_min(ms: &MeshStiffness) -> f64 {
    common::stats(23 * 100, -0.5, 2.0 * PI, |t| ms.stiffness_at(t)).1
}

#[test]
fn crack_lowers_stiffness_monotonically_with_depth() {
    // Seed 000 §3.1: 1, 1.5, 2 mm at 45°: the TVMS falls more as the crack deepens.
    let healthy = MeshStiffness::new(&common::rig_a(), &TvmsOptions::default()).unwrap();
    let mut last = rev_min(&healthy);
    for q in [1e-3, 1.5e-3, 2e-3] {
        let mut f = ToothFaults::default();
        f.cracks.push((0, crack(q)));
        let ms = MeshStiffness::new(&with_pinion_faults(f), &TvmsOptions::default()).unwrap();
        let m = rev_min(&ms);
        assert!(m < last, "crack {q} m: min {m:.4e} not below {last:.4e}");
        last = m;
    }
}

#[test]
fn crack_lowers_stiffness_only_in_mesh() {
    let healthy = MeshStiffness::new(&common::rig_a(), &TvmsOptions::default()).unwrap();
    let mut f = ToothFaults::default();
    f.cracks.push((0, crack(1.5e-3)));
    let cracked = MeshStiffness::new(&with_pinion_faults(f), &TvmsOptions::default()).unwrap();
    let n = 23 * 64;
    let mut lowered = 0;
    for i in 0..n {
        let t = 2.0 * PI * i as f64 / n as f64;
        let (kh, kc) = (healthy.stiffness_at(t), cracked.stiffness_at(t));
        if tooth0_in_mesh(&cracked, t) {
            assert!(kc <= kh * (1.0 + SAME), "θ {t}: cracked {kc} above healthy {kh}");
            if kc < kh * (1.0 - 1e-4) {
                lowered += 1;
            }
        } else {
            assert!(
                (kc / kh - 1.0).abs() < SAME,
                "θ {t}: tooth 0 out of mesh but {kc} ≠ {kh}"
            );
        }
    }
    // Tooth 0 is in mesh for ε_α/z_p of a revolution (≈ 7.4 %): most of it lowered.
    assert!(lowered as f64 > 0.05 * n as f64, "only {lowered} of {n} angles lowered");
}

#[test]
fn uniform_slices_equal_the_2d_model() {
    // Seed 003: each slice is a 2-D tooth of width W/n_s; every compliance scales
    // as 1/W, so n_s equal slices of a uniform crack give the 2-D stiffness.
    let mut f = ToothFaults::default();
    f.cracks.push((0, crack(1.5e-3)));
    let mesh = with_pinion_faults(f);
    let flat = MeshStiffness::new(
        &mesh,
        &TvmsOptions {
            slices: Some(1),
            ..Default::default()
        },
    )
    .unwrap();
    let sliced = MeshStiffness::new(
        &mesh,
        &TvmsOptions {
            slices: Some(20),
            ..Default::default()
        },
    )
    .unwrap();
    for i in 0..500 {
        let t = -0.3 + 0.6 * i as f64 / 500.0;
        let (a, b) = (flat.stiffness_at(t), sliced.stiffness_at(t));
        assert!((a / b - 1.0).abs() < 1e-10, "θ {t}: {a} vs {b}");
    }
}

#[test]
fn half_width_crack_lies_between_healthy_and_full_width() {
    // Seed 003: a crack over 50 % of the face (from the left) is milder than the
    // same crack over the whole face.
    let healthy = MeshStiffness::new(&common::rig_a(), &TvmsOptions::default()).unwrap();
    let mut full = ToothFaults::default();
    full.cracks.push((0, crack(1.5e-3)));
    let mut half = full.clone();
    half.cracks[0].1.across_face = FaceProfile::partial_width(0.5);
    let opts = TvmsOptions {
        slices: Some(20),
        ..Default::default()
    };
    let full = MeshStiffness::new(&with_pinion_faults(full), &opts).unwrap();
    let half = MeshStiffness::new(&with_pinion_faults(half), &opts).unwrap();
    let (kh, kf, kx) = (rev_min(&healthy), rev_min(&full), rev_min(&half));
    assert!(kf < kx && kx < kh, "full {kf:.4e} < half {kx:.4e} < healthy {kh:.4e}");
}

fn pit(length_m: f64, width_m: f64) -> Pit {
    // Seed 000 §3.1: depth h_s = 1 mm... at rig A's pitch circle the half
    // thickness is 1.57 mm; centred on the pitch circle and the face.
    Pit {
        centre_radius_m: 23e-3,
        length_m,
        width_m,
        depth_m: 1e-3,
        axial_position_m: 10e-3,
    }
}

fn pit_loss(p: Pit) -> (f64, f64) {
    let healthy = MeshStiffness::new(&common::rig_a(), &TvmsOptions::default()).unwrap();
    let mut f = ToothFaults::default();
    f.pits.push((0, p));
    let pitted = MeshStiffness::new(&with_pinion_faults(f), &TvmsOptions::default()).unwrap();
    // Largest relative loss, and where (pinion contact radius of tooth 0).
    let (mut worst, mut at_radius) = (0.0, 0.0);
    let mut scratch = Vec::new();
    let mut pairs: Vec<PairState> = Vec::new();
    for i in 0..4000 {
        let t = -0.4 + 0.8 * i as f64 / 4000.0;
        let loss = 1.0 - pitted.stiffness_at(t) / healthy.stiffness_at(t);
        if loss > worst {
            worst = loss;
            pitted.pairs_at(t, &mut scratch, &mut pairs);
            at_radius = pairs
                .iter()
                .find(|p| p.pair.pinion_tooth == 0)
                .map_or(0.0, |p| p.pinion_radius_m);
        }
    }
    (worst, at_radius)
}

#[test]
fn pitting_loss_grows_with_length_and_sits_at_the_pit() {
    // Seed 000 §3.1 series 1: a_s = 0.5, 0.7, 0.9 mm at w_s = 4 mm.
    let mut last = 0.0;
    for len in [0.5e-3, 0.7e-3, 0.9e-3] {
        let (loss, r) = pit_loss(pit(len, 4e-3));
        assert!(loss > last, "length {len}: loss {loss} not above {last}");
        // The loss is greatest while the contact crosses the pit (its radial band
        // ≈ ±a_s/2 around 23 mm, widened by one table cell).
        assert!((r - 23e-3).abs() < len / 2.0 + 0.1e-3, "largest loss at r = {r}");
        last = loss;
    }
}

#[test]
fn pitting_loss_grows_with_width() {
    // Seed 000 §3.1 series 2: widths 20, 40, 60 % of the face.
    let mut last = 0.0;
    for frac in [0.2, 0.4, 0.6] {
        let (loss, _) = pit_loss(pit(0.7e-3, frac * 20e-3));
        assert!(loss > last, "width {frac}: {loss} ≤ {last}");
        last = loss;
    }
}

fn deviated(dev: ProfileDeviation) -> MeshStiffness {
    let mut f = ToothFaults::default();
    f.deviations.push((TeethSelection::All, dev));
    MeshStiffness::new(&with_pinion_faults(f), &TvmsOptions::default()).unwrap()
}

#[test]
fn zero_deviation_gives_zero_unloaded_te_and_elastic_loaded_te() {
    // Perfect flanks: no geometric TE; under load the approach is F/K exactly.
    let ms = deviated(ProfileDeviation::Slope { f_h_alpha_m: 0.0 });
    let force = 40.0 / ms.geometry.pinion.base_radius_m;
    let sweep = geartwin::stiffness::sweep::sweep(&ms, 40.0, 0.0, ms.geometry.mesh_period_rad(), 200);
    for row in &sweep.rows {
        assert!(row.unloaded_te_m.abs() < 1e-18);
        let te = row.transmission_error_m.unwrap();
        assert!((te - force / row.stiffness_n_per_m).abs() < 1e-12 * te.abs());
    }
    let zero_load = geartwin::stiffness::sweep::sweep(&ms, 0.0, 0.0, ms.geometry.mesh_period_rad(), 50);
    assert!(zero_load
        .rows
        .iter()
        .all(|r| r.transmission_error_m.unwrap().abs() < 1e-18));
}

#[test]
fn slope_deviation_gives_the_geometric_te() {
    // A slope f_Hα on every pinion flank: with no load the pair nearest its exit
    // (most material) touches first, so the unloaded TE is −f_Hα ξ_max, whose
    // leading roll position sweeps [s_f − p_b, s_f]: peak-to-peak f_Hα p_b / L_α
    // = f_Hα / ε_α, mean −f_Hα (1 − 1/(2ε_α)).
    let f = 10e-6;
    let ms = deviated(ProfileDeviation::Slope { f_h_alpha_m: f });
    let eps = ms.geometry.contact_ratio();
    let sweep = geartwin::stiffness::sweep::sweep(&ms, 40.0, 0.0, ms.geometry.mesh_period_rad(), 4000);
    let te: Vec<f64> = sweep.rows.iter().map(|r| r.unloaded_te_m).collect();
    let max = te.iter().copied().fold(f64::MIN, f64::max);
    let min = te.iter().copied().fold(f64::MAX, f64::min);
    let mean = te.iter().sum::<f64>() / te.len() as f64;
    // 4000 samples of a sawtooth: sampling error ≤ f/4000.
    assert!(
        ((max - min) - f / eps).abs() < 1e-3 * f,
        "p-p {} vs {}",
        max - min,
        f / eps
    );
    assert!((mean + f * (1.0 - 1.0 / (2.0 * eps))).abs() < 1e-3 * f, "mean {mean}");
    // Loaded: the approach closes the deviation, δ = −e_lead + F/k_lead in single
    // contact; always at least the unloaded TE.
    assert!(sweep
        .rows
        .iter()
        .all(|r| r.transmission_error_m.unwrap() > r.unloaded_te_m));
}

#[test]
fn separated_pair_carries_no_load_until_closed() {
    // Two pairs, one 5 µm behind: below k1·5 µm of force only the first carries.
    let pair = |e: f64| PairState {
        pair: ContactPair {
            mesh_index: 0,
            pinion_tooth: 0,
            gear_tooth: 0,
            pinion_roll_m: 0.0,
            gear_roll_m: 0.0,
        },
        stiffness_n_per_m: 2e8,
        pinion_radius_m: 0.0,
        gear_radius_m: 0.0,
        kinematic_error_m: e,
    };
    let pairs = [pair(0.0), pair(-5e-6)];
    let light = MeshStiffness::loaded_contact(&pairs, 500.0);
    assert_eq!(light.pair_loads_n[1], 0.0);
    assert!((light.transmission_error_m.unwrap() - 500.0 / 2e8).abs() < 1e-15);
    let heavy = MeshStiffness::loaded_contact(&pairs, 3000.0);
    // δ = (F + k·(−5 µm)·(−1)... ) : 2e8 δ + 2e8 (δ − 5e-6) = 3000 → δ = 10 µm.
    assert!((heavy.transmission_error_m.unwrap() - 10e-6).abs() < 1e-15);
    assert!((heavy.pair_loads_n[1] - 1000.0).abs() < 1e-6);
}

#[test]
fn polyline_crack_equals_the_straight_crack_it_traces() {
    // A two-point polyline from the straight crack's mouth to its tip is the
    // same crack: the section model sees only the mouth height and tip offset.
    let mut straight = ToothFaults::default();
    straight.cracks.push((0, crack(1.5e-3)));
    let ms = MeshStiffness::new(&with_pinion_faults(straight), &TvmsOptions::default()).unwrap();
    let geo = &ms.geometry.pinion;
    let (mouth, tip) = geo.crack_mouth_and_tip(&crack(1.5e-3), 1.0).unwrap();
    let mut poly = ToothFaults::default();
    poly.cracks.push((
        0,
        RootCrack {
            path: CrackPath::Polyline {
                points_m: vec![mouth, [0.5 * (mouth[0] + tip[0]), 0.5 * (mouth[1] + tip[1])], tip],
            },
            across_face: FaceProfile::default(),
        },
    ));
    let mp = MeshStiffness::new(&with_pinion_faults(poly), &TvmsOptions::default()).unwrap();
    for i in 0..400 {
        let t = -0.3 + 0.6 * i as f64 / 400.0;
        assert!((ms.stiffness_at(t) / mp.stiffness_at(t) - 1.0).abs() < 1e-12);
    }
}

#[test]
fn crack_past_the_centre_line_lowers_stiffness_further() {
    // Improved crack model (Chen & Shao 2011): once the tip crosses the centre
    // line, h_q < 0 and every section above the mouth keeps only h + h_q.
    let geo = MeshStiffness::new(&common::rig_a(), &TvmsOptions::default())
        .unwrap()
        .geometry
        .pinion;
    let mouth = geo.fillet_point_at_tangent_angle(30f64.to_radians());
    let path = |v_tip: f64| RootCrack {
        path: CrackPath::Polyline {
            points_m: vec![[mouth.y_m, mouth.x_m], [mouth.y_m - 0.5e-3, v_tip]],
        },
        across_face: FaceProfile::default(),
    };
    let mut last = f64::INFINITY;
    for v_tip in [0.5e-3, 0.0, -0.5e-3, -1.0e-3] {
        let mut f = ToothFaults::default();
        f.cracks.push((0, path(v_tip)));
        let ms = MeshStiffness::new(&with_pinion_faults(f), &TvmsOptions::default()).unwrap();
        let m = rev_min(&ms);
        assert!(m < last, "tip at v = {v_tip}: {m:.4e} not below {last:.4e}");
        last = m;
    }
}

#[test]
fn broken_tooth_carries_nothing_above_the_break() {
    // A tooth missing its top 2 mm: contacts above r_a − 2 mm find no flank, so
    // the pair's stiffness is zero there and unchanged below.
    let mut f = ToothFaults::default();
    f.broken.push((
        0,
        geartwin::gear::BrokenTooth {
            height_lost_m: 2e-3,
            face_span: [0.0, 1.0],
        },
    ));
    let ms = MeshStiffness::new(&with_pinion_faults(f), &TvmsOptions::default()).unwrap();
    let healthy = MeshStiffness::new(&common::rig_a(), &TvmsOptions::default()).unwrap();
    let r_break = ms.geometry.pinion.tip_radius_m - 2e-3;
    let mut scratch = Vec::new();
    let mut pairs: Vec<PairState> = Vec::new();
    let mut hp: Vec<PairState> = Vec::new();
    let mut above = 0;
    for i in 0..2000 {
        let t = -0.4 + 0.8 * i as f64 / 2000.0;
        ms.pairs_at(t, &mut scratch, &mut pairs);
        healthy.pairs_at(t, &mut scratch, &mut hp);
        for (p, h) in pairs.iter().zip(&hp) {
            if p.pair.pinion_tooth != 0 {
                continue;
            }
            // One table cell (≈ 37 µm of roll) around the break is interpolated.
            let cell = 0.1e-3;
            if p.pinion_radius_m > r_break + cell {
                assert_eq!(p.stiffness_n_per_m, 0.0, "r = {}", p.pinion_radius_m);
                above += 1;
            } else if p.pinion_radius_m < r_break - cell {
                assert!((p.stiffness_n_per_m / h.stiffness_n_per_m - 1.0).abs() < 1e-12);
            }
        }
    }
    assert!(above > 0);
}

#[test]
fn eccentricity_modulates_the_kinematic_error_at_the_shaft_rate() {
    // A pinion run-out e at φ from tooth 0's centre line towards tooth 1 gives
    // every pair the LOA error e sin(θ − φ + α_w) (its offset's component along
    // the line of action, which leans α_w off the normal of the centre line):
    // one cycle per pinion revolution, amplitude e.
    let f = ToothFaults {
        eccentricity: Some(geartwin::gear::Eccentricity {
            eccentricity_m: 10e-6,
            phase_rad: 0.3,
        }),
        ..ToothFaults::default()
    };
    let ms = MeshStiffness::new(&with_pinion_faults(f), &TvmsOptions::default()).unwrap();
    let s = geartwin::stiffness::sweep::sweep(&ms, 40.0, 0.0, 2.0 * PI, 2300);
    for row in &s.rows {
        let want = -10e-6 * (row.angle_rad - 0.3 + ms.geometry.working_pressure_angle_rad).sin();
        assert!((row.unloaded_te_m - want).abs() < 1e-15, "θ {}", row.angle_rad);
    }
}

#[test]
fn digitised_chart_gives_its_own_values_as_kinematic_error() {
    // scenes/rig_a_profile_chart.urdf puts assets/charts/rig_a_pinion_example.csv
    // on every pinion flank: at each chart point the deviation is the chart's.
    let rig = geartwin::scene::load(std::path::Path::new("scenes/rig_a_profile_chart.urdf")).unwrap();
    let mesh = &rig.meshes()[0].spec;
    let (_, dev) = &mesh.pinion_faults.deviations[0];
    let ms = MeshStiffness::new(mesh, &TvmsOptions::default()).unwrap();
    let (s0, sf) = (ms.geometry.start_roll_m, ms.geometry.end_roll_m);
    let text = std::fs::read_to_string("assets/charts/rig_a_pinion_example.csv").unwrap();
    for line in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("roll")) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let e = dev.at(s0 + v[0] * 1e-3, s0, sf);
        assert!((e - v[1] * 1e-6).abs() < 1e-12, "{line}: {e}");
    }
}
