//! The break edge of a broken tooth in the contact model (tip-corner contact
//! on): where a tooth broken above r′ ends its involute, its conjugate contact
//! ends and the edge's corner carries on past it, as a tip corner does past
//! the end of the path (`contact::tooth_law::BreakEdges`). Checked against
//! the lumped mesh element's edge (`lumped::mesh_force`, session 11). The two
//! share the edge's stiffness rule (the pair's a table step inside the intact
//! involute less what the table still holds at the conjugate roll), but find
//! its gap independently: the contact model from the exact flanks at the
//! bodies' poses (the corner point at r′ on the involute, its distance along
//! the mating involute's normal), the lumped element from the corner-gap
//! tables of the geometry cut at r′ (`CornerGaps`). Before the edge, the
//! contact model lost the tooth's whole tip-corner contact for any height
//! lost: 3.82 µm of static TE for 1 µm (session 12).

use std::path::Path;

use geartwin::contact::{simulate_contact, ContactModel, ContactOptions, ContactRunOptions};
use geartwin::lumped::{simulate, Lumped6, MeshGeometryChoice, SimOptions, Simulation};
use geartwin::scene::{self, Rig};
use geartwin::stiffness::TvmsOptions;

#[path = "common/static_te.rs"]
mod static_te;

/// The broken pinion tooth.
const TOOTH: u32 = 3;

/// Rig A with pinion tooth `TOOTH` broken by `height_lost_m` (none: healthy),
/// with the `<broken>` attributes `extra`.
fn rig(height_lost_m: Option<f64>, extra: &str) -> Rig {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf");
    let mut text = std::fs::read_to_string(&path).unwrap();
    if let Some(h) = height_lost_m {
        text = text.replace(
            "    <drive ",
            &format!(
                "    <fault gear=\"pinion\" tooth=\"{TOOTH}\"><broken height_lost=\"{} um\"{extra}/></fault>\n    <drive ",
                h * 1e6
            ),
        );
    }
    scene::load_str(&text, &path).unwrap()
}

/// Pinion angles over the four pitches about tooth `TOOTH`'s mesh, 100 a pitch.
fn angles() -> Vec<f64> {
    let pitch = std::f64::consts::TAU / 23.0;
    (0..400)
        .map(|i| (TOOTH as f64 - 2.0) * pitch + (i as f64 + 0.5) / 100.0 * pitch)
        .collect()
}

fn contact_te(r: &Rig) -> Vec<f64> {
    static_te::contact_te(r, &angles())
}

fn lumped_te(r: &Rig) -> Vec<f64> {
    static_te::lumped_te(r, &angles(), true)
}

/// The largest change of the static TE a break makes, in both models, within
/// 10 % of each other (measured: 0.0187 / 0.0178, 0.2105 / 0.2049, 1.025 /
/// 0.999, 2.624 / 2.598, 3.779 / 3.691 µm for 1, 10, 50, 150, 300 µm lost,
/// contact / lumped; 1.089 / 1.097 µm for 150 µm over half the face); and a
/// chip of vanishing height changes the contact model's by O(h), under 5 % of
/// the 1 µm lost (the bound of `tests/lumped_break_edge.rs`).
#[test]
fn a_break_edge_gives_the_contact_model_the_lumped_elements_static_te() {
    let healthy = rig(None, "");
    let (c0, l0) = (contact_te(&healthy), lumped_te(&healthy));
    let cases: [(f64, &str); 6] = [
        (1e-6, ""),
        (1e-5, ""),
        (5e-5, ""),
        (1.5e-4, ""),
        (3e-4, ""),
        (1.5e-4, r#" face_start="0.5""#),
    ];
    for (h, extra) in cases {
        let r = rig(Some(h), extra);
        let (dc, dl) = (
            static_te::largest_difference(&contact_te(&r), &c0),
            static_te::largest_difference(&lumped_te(&r), &l0),
        );
        println!(
            "{:.0} µm lost{extra}: static TE changes by {:.4} µm (contact), {:.4} µm (lumped)",
            h * 1e6,
            dc * 1e6,
            dl * 1e6
        );
        assert!(
            (dc / dl - 1.0).abs() < 0.10,
            "{h} m lost{extra}: contact {dc:e} vs lumped {dl:e} m"
        );
        if h <= 1e-6 {
            assert!(dc < 0.05 * h, "1 µm lost changes the contact model's TE by {dc:e} m");
        }
    }
}

/// Dynamics: rig A at 40 N·m, 0.4 s (12 pinion turns) after 0.1 s, the
/// break's effect on acc_y (the broken run less the healthy one) has the same
/// RMS in the contact model as in lumped6 with the operating geometry (the
/// like-for-like reference of `tests/contact_rig_a.rs`), within 10 %
/// (measured 9.69 / 9.28, 56.17 / 55.85, 46.60 / 46.44 m/s² for 10, 150 and
/// 600 µm lost, against an acc_y RMS of 286 m/s²).
#[test]
fn a_break_edge_changes_the_contact_models_acceleration_as_lumped6s() {
    let fs = 204_815.0;
    let (settle_s, duration) = (0.1, 0.4);
    let contact = |r: &Rig| {
        let model = ContactModel::from_rig(r, "main", ContactOptions::default()).unwrap();
        let opts = ContactRunOptions {
            settle_s,
            ..ContactRunOptions::new(duration, fs)
        };
        simulate_contact(&model, &opts, &mut |_| {}).unwrap().simulation
    };
    let lumped = |r: &Rig| {
        let m = Lumped6::from_rig_with(r, "main", &TvmsOptions::default(), MeshGeometryChoice::Operating).unwrap();
        let opts = SimOptions {
            settle_s,
            ..SimOptions::new(duration, fs)
        };
        simulate(&m, &opts).unwrap()
    };
    let rms_of_change = |a: &Simulation, b: &Simulation| {
        let (x, y) = (a.channel("acc_y").unwrap(), b.channel("acc_y").unwrap());
        (x.iter().zip(y).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
    };
    let healthy = rig(None, "");
    let (ch, lh) = (contact(&healthy), lumped(&healthy));
    for h in [1e-5, 1.5e-4, 6e-4] {
        let r = rig(Some(h), "");
        let (dc, dl) = (rms_of_change(&contact(&r), &ch), rms_of_change(&lumped(&r), &lh));
        println!(
            "{:.0} µm lost: RMS of the change of acc_y {dc:.3} (contact), {dl:.3} (lumped6) m/s²",
            h * 1e6
        );
        assert!(
            (dc / dl - 1.0).abs() < 0.10,
            "{h} m lost: contact {dc} vs operating lumped6 {dl} m/s²"
        );
    }
}
