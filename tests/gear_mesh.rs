//! Procedural gear meshes (issue 4 §1): every mesh is a closed, consistently
//! oriented 2-manifold without degenerate triangles, and its volume equals the
//! analytic volume of the same geometry (exact curves, Green's theorem) within
//! what the facets' chord error allows; faults remove what they should, where
//! the numbering and loaded-flank conventions of `gear::mesh` say.

use std::path::{Path, PathBuf};
use std::process::Command;

use geartwin::gear::mesh::{analytic_volume_m3, flank_chord_error_m, gear_mesh, rig_meshes, GearMesh, MeshOptions};
use geartwin::gear::{GearGeometry, MeshError};
use geartwin::scene::{self, Rig};

/// The issue's acceptance: mesh volume within 0.5 % of the analytic volume.
const VOLUME_TOL: f64 = 5e-3;
/// A removed volume (slit, pit, break, deviation) measured as the difference of
/// two meshes agrees with the analytic one to 2 %: the faulty tooth's flank gets
/// extra vertices at the fault's edges, which changes its chord-error area by
/// up to ~0.5 % of a 4e-10 m³ pit (measured); 2 % leaves room, and a fault cut
/// twice, not at all, or at the wrong depth fails by ≥ 50 %.
const REMOVED_TOL: f64 = 0.02;
/// Smallest height/longest-edge ratio accepted (0 is degenerate). Wall quads
/// over the face width b = 20 mm with 10 µm ring edges give ~1e-4 by design.
const MIN_QUALITY: f64 = 1e-6;

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn load(name: &str) -> Rig {
    scene::load(&repo(&format!("scenes/{name}"))).unwrap()
}

/// Rig A with one extra `<fault>` element.
fn rig_a_with(fault: &str) -> Rig {
    let p = repo("scenes/rig_a.urdf");
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replace("    <drive ", &format!("    {fault}\n    <drive "));
    scene::load_str(&text, &p).unwrap()
}

/// Bound on |mesh − analytic| volume: every facet of the outline lies within
/// the chord error of its curve, so the area between outline and polygon is at
/// most perimeter × chord error (perimeter bounded by z flanks of twice the tooth
/// height each plus the tip and root circles), plus the bore polygon's deficit.
fn chord_bound_m3(rig: &Rig, gear: &str, opts: &MeshOptions) -> f64 {
    let g = rig.gears().iter().find(|g| g.spec.name == gear).unwrap();
    let geo = GearGeometry::new(&g.spec).unwrap();
    let (fillet, involute) = flank_chord_error_m(rig, gear, opts).unwrap();
    let perimeter = 4.0 * (geo.tip_radius_m - geo.root_radius_m) * geo.teeth as f64
        + 2.0 * std::f64::consts::PI * (geo.tip_radius_m + geo.root_radius_m);
    let tip_sag = (geo.tip_thickness_m() / opts.tip_segments as f64).powi(2) / (8.0 * geo.tip_radius_m);
    let n = opts.bore_segments.div_ceil(geo.teeth as usize) * geo.teeth as usize;
    let rb = g.spec.bore_radius_m;
    let bore =
        std::f64::consts::PI * rb * rb - 0.5 * n as f64 * rb * rb * (2.0 * std::f64::consts::PI / n as f64).sin();
    g.spec.face_width_m * (perimeter * fillet.max(involute).max(tip_sag) + bore)
}

/// Checks a gear's mesh: closed manifold, no degenerate triangle, one tag per
/// triangle, positive volume equal to the analytic one. Returns the mesh and
/// (mesh volume, analytic volume).
fn check_gear(rig: &Rig, gear: &str, opts: &MeshOptions) -> (GearMesh, f64, f64) {
    let m = gear_mesh(rig, gear, opts).unwrap();
    assert!(m.mesh.is_closed_manifold(), "{gear}: not a closed oriented manifold");
    let q = m.mesh.min_triangle_quality();
    assert!(q > MIN_QUALITY, "{gear}: degenerate triangle, quality {q:e}");
    assert_eq!(m.triangle_tooth.len(), m.mesh.triangles.len());
    let v = m.mesh.signed_volume_m3();
    let a = analytic_volume_m3(rig, gear, opts).unwrap();
    assert!(v > 0.0, "{gear}: volume {v}");
    let rel = (v - a) / a;
    assert!(rel.abs() < VOLUME_TOL, "{gear}: mesh {v:e} vs analytic {a:e} ({rel:e})");
    let bound = chord_bound_m3(rig, gear, opts);
    assert!(
        (v - a).abs() < bound,
        "{gear}: |{v:e} − {a:e}| beyond the chord bound {bound:e}"
    );
    (m, v, a)
}

/// Volume a fault removes, from the meshes and analytically: (mesh, analytic).
fn removed(healthy: &Rig, faulty: &Rig, gear: &str, opts: &MeshOptions) -> (f64, f64) {
    let (_, vh, ah) = check_gear(healthy, gear, opts);
    let (_, vf, af) = check_gear(faulty, gear, opts);
    (vh - vf, ah - af)
}

fn assert_removed(what: &str, (mesh, analytic): (f64, f64), expected: Option<f64>) {
    assert!(analytic > 0.0, "{what}: analytic removed volume {analytic:e}");
    let rel = (mesh - analytic) / analytic;
    assert!(
        rel.abs() < REMOVED_TOL,
        "{what}: mesh removes {mesh:e}, analytic {analytic:e} ({rel:e})"
    );
    if let Some(e) = expected {
        // Closed forms (pit: depth × band × width) hold to the bisection of the
        // band's ends, far below 1e-6 relative.
        assert!(
            (analytic - e).abs() < 1e-6 * e,
            "{what}: analytic {analytic:e} vs closed form {e:e}"
        );
    }
}

/// Vertices of the mesh within `tol` of gear-plane point `xy`, as their z.
fn vertices_near(m: &GearMesh, xy: [f64; 2], tol: f64) -> Vec<f64> {
    m.mesh
        .positions
        .iter()
        .filter(|p| (p[0] - xy[0]).hypot(p[1] - xy[1]) < tol)
        .map(|p| p[2])
        .collect()
}

/// Axial positions of the mesh vertices at the tip of the first crack of tooth
/// 0 of the meshed gear. Tooth frame (u, v) → gear plane of tooth 0: (u, −v),
/// the loaded flank on the clockwise side (negative y); the tip's two corners
/// are w/2 from the tip.
fn crack_tip_vertices(rig: &Rig, m: &GearMesh, opts: &MeshOptions) -> Vec<f64> {
    let g = rig.gears().iter().find(|g| g.spec.name == m.gear).unwrap();
    let geo = GearGeometry::new(&g.spec).unwrap();
    let (mouth, tip) = geo.crack_mouth_and_tip(&g.faults.cracks[0].1, 1.0).unwrap();
    assert!(
        mouth[1] > 0.0 && tip[1] < mouth[1],
        "the crack runs from the loaded flank inwards"
    );
    vertices_near(m, [tip[0], -tip[1]], 0.6 * opts.crack_opening_m)
}

#[test]
fn healthy_rig_a_pinion_and_gear_are_closed_with_the_analytic_volume() {
    let rig = load("rig_a.urdf");
    for gear in ["pinion", "gear"] {
        let (m, _, _) = check_gear(&rig, gear, &MeshOptions::default());
        assert!(m.faulty_teeth.is_empty());
        assert!(
            m.triangle_tooth.iter().any(|t| t.is_none()),
            "hub triangles are untagged"
        );
    }
}

#[test]
fn mesh_volume_converges_to_the_analytic_volume() {
    // Facet chord errors fall as 1/n²: four times the segments must bring the
    // mesh at least 8× closer (16× ideally; the bore polygon is refined 4× too).
    let rig = load("rig_a.urdf");
    let coarse = MeshOptions::default();
    let fine = MeshOptions {
        flank_segments: 4 * coarse.flank_segments,
        fillet_segments: 4 * coarse.fillet_segments,
        tip_segments: 4 * coarse.tip_segments,
        root_segments: 4 * coarse.root_segments,
        bore_segments: 4 * coarse.bore_segments,
        ..coarse.clone()
    };
    let (_, vc, a) = check_gear(&rig, "pinion", &coarse);
    let (_, vf, af) = check_gear(&rig, "pinion", &fine);
    assert!(
        (a - af).abs() < 1e-12 * a,
        "the analytic volume depends on the resolution"
    );
    assert!(
        (vf - a).abs() * 8.0 < (vc - a).abs(),
        "coarse {:e}, fine {:e}",
        vc - a,
        vf - a
    );
}

#[test]
fn teeth_are_tagged_and_lie_in_their_sector() {
    let rig = load("rig_a.urdf");
    let m = gear_mesh(&rig, "pinion", &MeshOptions::default()).unwrap();
    let z = 23.0;
    for (t, tag) in m.mesh.triangles.iter().zip(&m.triangle_tooth) {
        let Some(k) = tag else { continue };
        let c = t.iter().fold([0.0; 2], |a, &i| {
            let p = m.mesh.positions[i as usize];
            [a[0] + p[0] / 3.0, a[1] + p[1] / 3.0]
        });
        let centre = 2.0 * std::f64::consts::PI * *k as f64 / z;
        let d = (c[1].atan2(c[0]) - centre + 3.0 * std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        // Tooth k's sector is ±π/z about its centre line at 2πk/z.
        assert!(
            d.abs() <= std::f64::consts::PI / z + 1e-9,
            "tooth {k} triangle at {d} rad"
        );
    }
}

#[test]
fn cracked_rig_a_pinion_has_its_slit_on_the_loaded_flank_of_tooth_0() {
    let opts = MeshOptions::default();
    let rig = load("rig_a_cracked.urdf");
    let (m, _, _) = check_gear(&rig, "pinion", &opts);
    assert_eq!(m.faulty_teeth, vec![0]);
    let g = &rig.gears()[0];
    assert_eq!(g.faults.cracks[0].0, 0);
    let near = crack_tip_vertices(&rig, &m, &opts);
    assert_eq!(near.len(), 4, "two tip corners at each face, got {near:?}");
    // Slit w × depth × b, less the mouth part outside the fillet (< 5 % here).
    let depth = 1.5e-3;
    let slit = opts.crack_opening_m * depth * g.spec.face_width_m;
    let r = removed(&load("rig_a.urdf"), &rig, "pinion", &opts);
    assert_removed("uniform crack", r, None);
    assert!((r.1 - slit).abs() < 0.05 * slit, "slit {:e} vs w·q·b {slit:e}", r.1);
}

#[test]
fn seed003_nonuniform_crack_runs_over_half_the_face() {
    let opts = MeshOptions::default();
    let rig = load("seed003_nonuniform.urdf");
    let (m, _, _) = check_gear(&rig, "gear", &opts);
    assert_eq!(m.faulty_teeth, vec![0]);
    let zs = crack_tip_vertices(&rig, &m, &opts);
    let b = rig.gears()[1].spec.face_width_m;
    // width_fraction 0.5: the slit from the left face (z = −b/2) to mid-face, its
    // tip corners at both ends of that span.
    assert_eq!(zs.len(), 4, "{zs:?}");
    assert!(zs.iter().all(|z| *z <= 1e-12 && *z >= -b / 2.0 - 1e-12), "{zs:?}");
    let healthy_text = std::fs::read_to_string(repo("scenes/seed003_nonuniform.urdf")).unwrap();
    let start = healthy_text.find("<fault").unwrap();
    let end = healthy_text.find("</fault>").unwrap() + "</fault>".len();
    let healthy_text = format!("{}{}", &healthy_text[..start], &healthy_text[end..]);
    let healthy = scene::load_str(&healthy_text, &repo("scenes/seed003_nonuniform.urdf")).unwrap();
    let r = removed(&healthy, &rig, "gear", &opts);
    assert_removed("non-uniform crack", r, None);
    // Half the face of a 9 mm slit: w × 9 mm × b/2 within 5 % (its mouth sliver).
    let half = opts.crack_opening_m * 9e-3 * b / 2.0;
    assert!((r.1 - half).abs() < 0.05 * half, "{:e} vs {half:e}", r.1);
}

#[test]
fn crack_depth_profiles_ramp_step_and_polyline_are_cut() {
    let opts = MeshOptions::default();
    let healthy = load("rig_a.urdf");
    for (what, fault) in [
        (
            "ramp to zero",
            r#"<fault gear="pinion" tooth="0"><crack depth="1.5 mm" angle="45 deg"><depth_profile><point z="0" scale="1"/><point z="1" scale="0"/></depth_profile></crack></fault>"#,
        ),
        (
            "step between two depths",
            r#"<fault gear="pinion" tooth="0"><crack depth="1.5 mm" angle="45 deg"><depth_profile><point z="0" scale="1"/><point z="0.5" scale="1"/><point z="0.5" scale="0.5"/><point z="1" scale="0.5"/></depth_profile></crack></fault>"#,
        ),
        (
            "polyline",
            r#"<fault gear="pinion" tooth="2"><crack_path width_fraction="0.6"><point u="21.3 mm" v="1.9 mm"/><point u="21.0 mm" v="1.3 mm"/><point u="20.8 mm" v="0.6 mm"/></crack_path></fault>"#,
        ),
    ] {
        let r = removed(&healthy, &rig_a_with(fault), "pinion", &opts);
        assert_removed(what, r, None);
    }
}

#[test]
fn pitted_tooth_loses_depth_times_band_times_width() {
    let opts = MeshOptions::default();
    let healthy = load("rig_a.urdf");
    // Mid-face and touching the left face (an open pit in the end face).
    for axial in ["10 mm", "2 mm"] {
        let rig = rig_a_with(&format!(
            r#"<fault gear="pinion" tooth="3"><pit centre_radius="23 mm" length="1 mm" width="4 mm" depth="0.1 mm" axial_position="{axial}"/></fault>"#
        ));
        let (m, _, _) = check_gear(&rig, "pinion", &opts);
        assert_eq!(m.faulty_teeth, vec![3]);
        assert_removed(
            "pit",
            removed(&healthy, &rig, "pinion", &opts),
            Some(0.1e-3 * 1e-3 * 4e-3),
        );
    }
}

#[test]
fn broken_teeth_are_truncated_over_their_span() {
    let opts = MeshOptions::default();
    let healthy = load("rig_a.urdf");
    let chipped = rig_a_with(
        r#"<fault gear="gear" tooth="5"><broken height_lost="2 mm" face_start="0.25" face_end="0.75"/></fault>"#,
    );
    let r = removed(&healthy, &chipped, "gear", &opts);
    assert_removed("chipped tooth", r, None);
    // Whole tooth gone: the volume of one tooth above the root circle is about
    // its height × mean thickness (≈ m π/2) × b; 15 % covers the fillet's shape.
    let gone = rig_a_with(r#"<fault gear="pinion" tooth="5"><broken height_lost="20 mm"/></fault>"#);
    let r = removed(&healthy, &gone, "pinion", &opts);
    assert_removed("tooth broken to the root", r, None);
    let estimate = 4.5e-3 * 2e-3 * std::f64::consts::FRAC_PI_2 * 20e-3;
    assert!((r.1 - estimate).abs() < 0.15 * estimate, "{:e} vs {estimate:e}", r.1);
}

#[test]
fn profile_deviations_move_the_loaded_flank_along_its_normal() {
    let opts = MeshOptions::default();
    let healthy = load("rig_a.urdf");
    let slope = rig_a_with(r#"<fault gear="pinion" tooth="all"><profile_deviation slope="20 um"/></fault>"#);
    let (m, _, _) = check_gear(&slope, "pinion", &opts);
    assert_eq!(m.faulty_teeth.len(), 23);
    let r = removed(&slope, &healthy, "pinion", &opts);
    assert_removed("slope deviation (added)", r, None);
    // First order: ΔA = ∫ e dσ along the flank, dσ = s ds / r_b, e = f ξ over the
    // active profile [s0, sf] (the pinion's, from the mesh) and f above it. The
    // second-order term e/(2s) is below 0.3 %; 1 % covers it.
    let g = &healthy.gears()[0];
    let mesh = &healthy.meshes()[0].spec;
    let mg = geartwin::gear::MeshGeometry::new(&mesh.pinion, &mesh.gear, mesh.centre_distance_m).unwrap();
    let geo = &mg.pinion;
    let (s0, sf, st) = (mg.start_roll_m, mg.end_roll_m, geo.tip_roll_m());
    let n = 20_000;
    let mut area = 0.0;
    for i in 0..n {
        let s = s0 + (st - s0) * (i as f64 + 0.5) / n as f64;
        let e = 20e-6 * ((s - s0) / (sf - s0)).min(1.0);
        area += e * s / geo.base_radius_m * (st - s0) / n as f64;
    }
    let expected = area * 23.0 * g.spec.face_width_m;
    assert!((r.1 - expected).abs() < 0.01 * expected, "{:e} vs {expected:e}", r.1);
    // The tip vertex of tooth 0's loaded flank sits 20 µm off the perfect tip
    // along the flank normal (tooth frame (X, Y) → plane (Y, −X) for tooth 0).
    let tip = geo.involute_point(geo.tip_radius_m);
    let (tx, ty) = geo.involute_tangent(geo.tip_radius_m);
    let l = tx.hypot(ty);
    let dev = [tip.x_m + 20e-6 * ty / l, tip.y_m - 20e-6 * tx / l];
    // Bisection and the normal from the same formulas: 1 nm.
    assert_eq!(vertices_near(&m, [dev[1], -dev[0]], 1e-9).len(), 2);
    // The chart-deviated scene as shipped.
    check_gear(&load("rig_a_profile_chart.urdf"), "pinion", &opts);
}

#[test]
fn every_shipped_scene_meshes_closed() {
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(repo("scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    scenes.push(repo("tests/data/scenes/good/two_stage_all_features.urdf"));
    for path in scenes.iter().filter(|p| p.extension().is_some_and(|e| e == "urdf")) {
        let rig = scene::load(path).unwrap();
        let opts = MeshOptions::default();
        let meshes = rig_meshes(&rig, &opts).unwrap();
        assert_eq!(meshes.len(), rig.gears().len());
        for m in &meshes {
            check_gear(&rig, &m.gear, &opts);
        }
    }
}

#[test]
fn bad_requests_are_typed_errors_naming_the_gear() {
    let rig = load("rig_a.urdf");
    assert!(matches!(
        gear_mesh(&rig, "wheel", &MeshOptions::default()),
        Err(MeshError::UnknownGear { .. })
    ));
    let bad = MeshOptions {
        flank_segments: 0,
        ..MeshOptions::default()
    };
    let e = gear_mesh(&rig, "pinion", &bad).unwrap_err();
    assert!(
        e.to_string().contains("pinion") && e.to_string().contains("flank_segments"),
        "{e}"
    );
    let clash = rig_a_with(
        r#"<fault gear="pinion" tooth="5"><broken height_lost="1.5 mm" face_start="0.5"/><pit centre_radius="23.4 mm" length="1 mm" width="4 mm" depth="0.1 mm" axial_position="10 mm"/></fault>"#,
    );
    let e = gear_mesh(&clash, "pinion", &MeshOptions::default()).unwrap_err();
    assert!(matches!(e, MeshError::Fault { tooth: 5, .. }), "{e}");
}

#[test]
fn cli_writes_stl_and_obj_that_read_back() {
    let dir = std::env::temp_dir().join(format!("geartwin-mesh-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_geartwin"))
        .args(["mesh", repo("scenes/rig_a_cracked.urdf").to_str().unwrap(), "--out"])
        .arg(&dir)
        .arg("--json")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rig = load("rig_a_cracked.urdf");
    for (i, gear) in ["pinion", "gear"].iter().enumerate() {
        let s = &summary[i];
        assert_eq!(s["gear"], *gear);
        assert_eq!(s["closed_manifold"], true);
        let m = gear_mesh(&rig, gear, &MeshOptions::default()).unwrap();
        let n = m.mesh.triangles.len();
        assert_eq!(s["triangles"].as_u64().unwrap() as usize, n);
        // Binary STL: 80-byte header, u32 count, 50 bytes a facet.
        let stl = std::fs::read(dir.join(format!("{gear}.stl"))).unwrap();
        assert_eq!(stl.len(), 84 + 50 * n);
        assert_eq!(u32::from_le_bytes(stl[80..84].try_into().unwrap()) as usize, n);
        let obj = std::fs::read_to_string(dir.join(format!("{gear}.obj"))).unwrap();
        assert_eq!(obj.lines().filter(|l| l.starts_with("f ")).count(), n);
        assert_eq!(
            obj.lines().filter(|l| l.starts_with("v ")).count(),
            m.mesh.positions.len()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn clockwise_numbering_puts_tooth_k_at_minus_2_pi_k_over_z_with_its_faults() {
    // A crack on pinion tooth 1: counter-clockwise numbering puts it at +2π/23,
    // clockwise numbering (a driven gear's, or a pinion turning counter-
    // clockwise) at −2π/23; the label, the tags and the fault move together.
    let rig = rig_a_with(r#"<fault gear="pinion" tooth="1"><crack depth="1 mm" angle="45 deg"/></fault>"#);
    for (clockwise, sign) in [(false, 1.0), (true, -1.0)] {
        let opts = MeshOptions {
            clockwise_numbering: clockwise,
            ..MeshOptions::default()
        };
        let m = gear_mesh(&rig, "pinion", &opts).unwrap();
        assert!(m.mesh.is_closed_manifold());
        assert_eq!(m.faulty_teeth, vec![1]);
        let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
        for (t, tag) in m.mesh.triangles.iter().zip(&m.triangle_tooth) {
            if *tag == Some(1) {
                for &i in t {
                    sx += m.mesh.positions[i as usize][0];
                    sy += m.mesh.positions[i as usize][1];
                    n += 1.0;
                }
            }
        }
        let angle = (sy / n).atan2(sx / n);
        // The tooth's triangles centre on its centre line within a fraction of
        // the 15.7° pitch (the slit on one flank shifts the centroid slightly).
        let expected = sign * std::f64::consts::TAU / 23.0;
        assert!(
            (angle - expected).abs() < 0.02,
            "tooth 1 at {angle} rad, expected {expected}"
        );
    }
}
