//! The break edge of a broken tooth in the lumped mesh element
//! (`MeshCoupling`, tip-corner contact on): where a tooth is broken above r′
//! its conjugate contact ends on the path and its edge's corner carries on,
//! as the tip corner does beyond E. Checked on the static transmission error
//! of rig A under its 40 N·m over one pinion revolution:
//! - continuity: a chip of vanishing height changes nothing (before the edge
//!   was modelled, 1 µm lost removed the tooth's tip-corner contact whole);
//! - the conjugate law (no corners) is untouched by it.

use std::path::Path;

use geartwin::gear::BrokenTooth;
use geartwin::lumped::{MeshCoupling, StiffnessSource};
use geartwin::scene;
use geartwin::stiffness::{MeshStiffness, TvmsOptions};

fn static_te(height_lost_m: Option<f64>, corners: bool) -> Vec<f64> {
    let rig = scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf")).unwrap();
    let mut spec = rig.mesh("main").unwrap().spec.clone();
    if let Some(h) = height_lost_m {
        spec.pinion_faults.broken.push((
            3,
            BrokenTooth {
                height_lost_m: h,
                face_span: [0.0, 1.0],
            },
        ));
    }
    let ms = MeshStiffness::new(&spec, &TvmsOptions::default()).unwrap();
    let mut c = MeshCoupling::new(StiffnessSource::Tvms(Box::new(ms)), 0.07, 1.0, 0.0, None, 188.5);
    c.set_corner_contact(corners);
    let torque = rig.drive().torque_n_m;
    let n = 23 * 200;
    if std::env::var("GT_ONE").is_ok() {
        let phi = 715.5 / n as f64 * std::f64::consts::TAU;
        return vec![c.static_transmission_error_m(phi, torque).unwrap()];
    }
    (0..n)
        .map(|i| {
            c.static_transmission_error_m((i as f64 + 0.5) / n as f64 * std::f64::consts::TAU, torque)
                .unwrap()
        })
        .collect()
}

fn largest_change(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Largest change of the static TE over the revolution for each height lost.
fn changes(heights_m: &[f64], corners: bool) -> Vec<f64> {
    let healthy = static_te(None, corners);
    heights_m
        .iter()
        .map(|&h| largest_change(&healthy, &static_te(Some(h), corners)))
        .collect()
}

/// A chip of h changes the static TE by O(h). The edge's corner gap is the
/// tip corner's shifted by the roll the chip takes off (Δs ≈ h r_a/s_E ≈ 2h
/// on rig A), and its stiffness the tooth's a table interval inside the edge:
/// measured 0.021 µm for 1 µm lost (session 11; it was 3.16 µm, the whole
/// tip-corner contact of the tooth, before the edge was modelled). Bound:
/// 5 % of the height lost. Then the change grows with the height lost
/// (measured 0.021, 0.21, 1.03, 2.57, 3.77 µm for 1, 10, 50, 150, 300 µm).
#[test]
fn a_chip_of_vanishing_height_changes_the_tip_corner_static_te_by_order_h() {
    let heights = [1e-6, 1e-5, 5e-5, 1.5e-4, 3e-4];
    let d = changes(&heights, true);
    println!("largest ΔTE, µm: {:?}", d.iter().map(|v| v * 1e6).collect::<Vec<_>>());
    assert!(
        d[0] < 0.05 * heights[0],
        "1 µm lost changes the TE by {:.4} µm",
        d[0] * 1e6
    );
    for w in d.windows(2) {
        assert!(w[1] > w[0], "the change does not grow with the height lost: {d:?}");
    }
}

/// Without the corners (conjugate law) no edge is modelled and a 1 µm chip
/// changes the TE only by the tooth tables' resolution (measured 0.0024 µm).
#[test]
fn the_conjugate_law_has_no_edge_and_a_1_um_chip_changes_little() {
    let d = changes(&[1e-6], false);
    assert!(d[0] < 0.01e-6, "{:.4} µm", d[0] * 1e6);
}
