//! A linear tip relief (`<profile_deviation tip_relief tip_relief_length>`,
//! `gear::ProfileDeviation::TipRelief`) on rig A: the profile modification
//! that takes a loaded tooth's tip corner out of contact.

use std::path::Path;

use geartwin::scene::{self, Rig};

#[path = "common/static_te.rs"]
mod static_te;

use static_te::largest_difference;

fn lumped_te(r: &Rig, corners: bool) -> Vec<f64> {
    static_te::lumped_te(r, &angles(), corners)
}

fn contact_te(r: &Rig) -> Vec<f64> {
    static_te::contact_te(r, &angles())
}

/// Rig A with a tip relief C_a over L_a on every tooth of both gears (none: as shipped).
fn rig(relief: Option<(f64, f64)>) -> Rig {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/rig_a.urdf");
    let mut text = std::fs::read_to_string(&path).unwrap();
    if let Some((c_a, l_a)) = relief {
        let fault = |gear: &str| {
            format!(
                "    <fault gear=\"{gear}\" tooth=\"all\"><profile_deviation tip_relief=\"{} um\" tip_relief_length=\"{} mm\"/></fault>\n",
                c_a * 1e6,
                l_a * 1e3
            )
        };
        text = text.replace(
            "    <drive ",
            &format!("{}{}    <drive ", fault("pinion"), fault("gear")),
        );
    }
    scene::load_str(&text, &path).unwrap()
}

/// Pinion angles over three mesh periods, 200 a period.
fn angles() -> Vec<f64> {
    let period = std::f64::consts::TAU / 23.0;
    (0..600).map(|i| (i as f64 + 0.5) / 200.0 * period).collect()
}

/// A relief deeper than the loaded tip's deflection takes the corner out of
/// contact: the extended-contact law then gives the conjugate law's static
/// TE to rounding (rig A at 40 N·m deflects ~6 µm; C_a = 10 µm over 1 mm:
/// measured identical to the printed 1e-4 µm). Without it the two differ by
/// 3.82 µm at most; a 3 µm relief leaves part of the corners' contact
/// (2.52 µm). The relief also unloads the pairs near the path's ends, so the
/// mean TE rises: 5.99 µm (conjugate, none) → 6.72 µm (10 µm relief).
#[test]
fn a_tip_relief_deeper_than_the_deflection_takes_the_tip_corners_out_of_contact() {
    let difference = |relief| {
        let r = rig(relief);
        largest_difference(&lumped_te(&r, true), &lumped_te(&r, false))
    };
    let (none, shallow, deep) = (
        difference(None),
        difference(Some((3e-6, 1e-3))),
        difference(Some((10e-6, 1e-3))),
    );
    println!(
        "largest static TE difference, extended − conjugate contact: {:.4} µm (no relief), {:.4} µm (3 µm), {:.2e} µm (10 µm)",
        none * 1e6,
        shallow * 1e6,
        deep * 1e6
    );
    assert!(none > 1e-6, "the extended contact changes the TE by {none:e} m only");
    assert!(
        shallow > 0.1e-6 && shallow < none,
        "3 µm relief: {shallow:e} m against {none:e} m"
    );
    assert!(
        deep < 1e-12,
        "10 µm relief: the corners still change the TE by {deep:e} m"
    );
}

/// The contact model, whose corners and flanks carry the relief on the exact
/// involutes, gives the lumped element's static TE within 0.2 µm with and
/// without it (measured 0.169 µm without, 0.122, 0.038 and 0.079 µm with 3,
/// 10 and 20 µm over 1 mm; the lumped corner's first-order overlap,
/// `lumped::corner_contact`, is the difference without relief).
#[test]
fn the_contact_model_gives_the_lumped_static_te_with_a_tip_relief() {
    for relief in [None, Some((3e-6, 1e-3)), Some((10e-6, 1e-3)), Some((20e-6, 1e-3))] {
        let r = rig(relief);
        let d = largest_difference(&contact_te(&r), &lumped_te(&r, true));
        println!("{relief:?}: contact − lumped static TE {:.4} µm at most", d * 1e6);
        assert!(d < 0.2e-6, "{relief:?}: contact and lumped static TE differ by {d:e} m");
    }
}
