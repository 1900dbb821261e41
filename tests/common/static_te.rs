//! Static transmission error of rig-A-like scenes under 40 N·m: the lumped
//! mesh element's and the contact model's (tip-corner contact by default),
//! at given pinion angles.

use geartwin::contact::{ContactModel, ContactOptions};
use geartwin::lumped::{MeshCoupling, StiffnessSource};
use geartwin::scene::Rig;
use geartwin::stiffness::{MeshStiffness, TvmsOptions};

/// The lumped mesh element's static TE of mesh `main` under 40 N·m, with or
/// without tip-corner contact, m.
pub fn lumped_te(r: &Rig, angles: &[f64], corners: bool) -> Vec<f64> {
    let ms = MeshStiffness::new(&r.mesh("main").unwrap().spec, &TvmsOptions::default()).unwrap();
    let mut c = MeshCoupling::new(StiffnessSource::Tvms(Box::new(ms)), 0.07, 1.0, 0.0, None, 188.5);
    c.set_corner_contact(corners);
    angles
        .iter()
        .map(|&a| c.static_transmission_error_m(a, 40.0).unwrap())
        .collect()
}

/// The contact model's static TE (the scene's drive torque, tip-corner contact), m.
pub fn contact_te(r: &Rig, angles: &[f64]) -> Vec<f64> {
    let model = ContactModel::from_rig(r, "main", ContactOptions::default()).unwrap();
    angles
        .iter()
        .map(|&a| model.static_transmission_error_m(a).unwrap())
        .collect()
}

/// The largest |a − b| of two series, m.
pub fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}
