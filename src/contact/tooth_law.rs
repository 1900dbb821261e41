//! One mesh's tooth-contact law, shared by the pair model ([`super::model`])
//! and the train's ([`super::train`]): the loaded tooth contacts found from
//! the exact flanks ([`super::flank`]), each stiffened by its single-pair TVMS
//! at its roll lengths, damped by its share of the mesh damping, with
//! regularised friction (the law is written out in [`super::model`]'s module
//! notes).

use super::flank::{ContactKind, MeshFlanks, Pose2};
use super::model::{LoadedToothContact, PairForces, PairState};
use crate::gear::ContactPair;
use crate::lumped::pair_table::PairTable;
use crate::stiffness::MeshStiffness;

/// Velocity scale of the friction regularisation v₀, m/s.
const FRICTION_REGULARISATION_M_PER_S: f64 = 1e-3;

/// One mesh's tooth-contact law (the contact model's law, [`super::model`]'s module notes: the exact flanks, the
/// pair-resolved TVMS, the shared mesh damping, friction), borrowed from a
/// pair model ([`ContactModel::tooth_law`]) or from a train's mesh
/// (`super::train`): one implementation for both.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ToothLaw<'a> {
    /// The flanks.
    pub flanks: &'a MeshFlanks,
    /// Stiffness tables and profile deviations.
    pub stiffness: &'a MeshStiffness,
    /// The pair-resolved stiffness table.
    pub table: &'a PairTable,
    /// Whether the pinion's and the gear's flanks carry profile deviations.
    pub has_deviations: (bool, bool),
    /// Backlash, m (default 0).
    pub backlash_m: f64,
    /// Tip-corner contact off the line of action (default true).
    pub corner_contact: bool,
    /// Mesh damping c_m, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Tooth friction μ (default 0).
    pub friction_coefficient: f64,
    /// Toothing centres' offsets from the rotation axes in the body frames, m.
    pub eccentric_offsets_m: ([f64; 2], [f64; 2]),
    /// The broken teeth's edges.
    pub edges: &'a BreakEdges,
}

/// The break edges of a mesh's broken teeth: where a tooth broken above r′
/// ends its involute (roll √(r′² − r_b²) on its own flank), its edge is a
/// corner that carries on past the end of its conjugate contact, as a tip
/// corner does past the path's end (the lumped mesh element's `BreakEdge`,
/// session 11). Its stiffness is the pair's a table step inside the intact
/// involute less what the pair table still holds at the conjugate roll (the
/// C¹ tables ramp to zero across the edge), so that the load passes from the
/// conjugate contact to the edge without a step; the PEM slice broken at r′
/// is the whole slice at r′ (the load's lever ends there).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BreakEdges {
    /// (tooth, edge roll on its flank, m) of the pinion's broken teeth.
    pub pinion: Vec<(u32, f64)>,
    /// The same for the gear.
    pub gear: Vec<(u32, f64)>,
    /// How far inside the intact involute the tables' ramp across an edge may begin, m.
    pub ramp_m: f64,
}

impl BreakEdges {
    /// The edges of the broken teeth of `ms` (one per tooth and radius, where
    /// the radius cuts the involute above the form circle and below the tip).
    pub fn of(ms: &MeshStiffness) -> Self {
        let g = &ms.geometry;
        fn side<'m>(
            gear: &crate::gear::GearGeometry,
            model: &dyn Fn(u32) -> &'m crate::stiffness::ToothModel,
        ) -> Vec<(u32, f64)> {
            (0..gear.teeth)
                .flat_map(|tooth| {
                    model(tooth)
                        .break_radii_m()
                        .into_iter()
                        .filter(|&r| r > gear.form_radius_m && r < gear.tip_radius_m)
                        .map(move |r| (tooth, (r * r - gear.base_radius_m.powi(2)).sqrt()))
                })
                .collect()
        }
        BreakEdges {
            pinion: side(&g.pinion, &|t| ms.pinion_tooth_model(t)),
            gear: side(&g.gear, &|t| ms.gear_tooth_model(t)),
            ramp_m: crate::lumped::mesh_force::edge_ramp_m(g.start_roll_m, g.end_roll_m),
        }
    }
}

impl ToothLaw<'_> {
    /// Toothing placements of a state (the eccentric offsets turned with the bodies).
    pub(crate) fn toothing_poses(&self, s: &PairState) -> (Pose2, Pose2) {
        let place = |c: [f64; 3], off: [f64; 2]| {
            let (sn, cs) = c[2].sin_cos();
            Pose2 {
                centre_m: [c[0] + cs * off[0] - sn * off[1], c[1] + sn * off[0] + cs * off[1]],
                angle_rad: c[2],
            }
        };
        (
            place(s.pinion, self.eccentric_offsets_m.0),
            place(s.gear, self.eccentric_offsets_m.1),
        )
    }

    /// Adds the loaded contacts among the tooth pairs `drive` (drive flanks)
    /// and `coast` (coast flanks) at the bodies' state `s` (mesh frame) to
    /// `out`: its contacts, the forces on both bodies and the mesh force.
    pub(crate) fn tooth_forces(&self, s: &PairState, drive: &[(u32, u32)], coast: &[(u32, u32)], out: &mut PairForces) {
        let (p, g) = self.toothing_poses(s);
        for (pairs, is_drive) in [(drive, true), (coast, false)] {
            for &(tp, tg) in pairs {
                let c = if is_drive {
                    let (dev_p, dev_g) = (self.deviation(tp, tg, true), self.deviation(tp, tg, false));
                    self.flanks.drive_contact(&p, &g, tp, tg, &dev_p, &dev_g)
                } else {
                    self.flanks.coast_contact(&p, &g, tp, tg, self.backlash_m)
                };
                if let Some(c) = c {
                    if c.gap_m < 0.0 && (self.corner_contact || c.kind == ContactKind::Conjugate) {
                        let k = self.table.pair_stiffness(&pair(tp, tg, c.pinion_roll_m, c.gear_roll_m));
                        if k > 0.0 {
                            out.contacts.push(LoadedToothContact {
                                contact: c,
                                teeth: (tp, tg),
                                drive: is_drive,
                                stiffness_n_per_m: k,
                                normal_force_n: 0.0,
                                friction_force_n: 0.0,
                            });
                        }
                    }
                }
                if is_drive && self.corner_contact {
                    self.edge_forces(&p, &g, tp, tg, out);
                }
            }
        }
        let k_sum: f64 = out.contacts.iter().map(|c| c.stiffness_n_per_m).sum();
        let c_m = self.damping_n_s_per_m;
        let mu = self.friction_coefficient;
        for lc in out.contacts.iter_mut() {
            let c = &lc.contact;
            let (n, pt) = (c.normal, c.point_m);
            // Velocities of the contact point as a point of each body.
            let vel = |body: [f64; 3], rate: [f64; 3]| {
                [
                    rate[0] - rate[2] * (pt[1] - body[1]),
                    rate[1] + rate[2] * (pt[0] - body[0]),
                ]
            };
            let (vp, vg) = (vel(s.pinion, s.pinion_rate), vel(s.gear, s.gear_rate));
            let rel = [vp[0] - vg[0], vp[1] - vg[1]];
            // Overlap rate: the pinion's point advancing on the gear's along n.
            let overlap_rate = rel[0] * n[0] + rel[1] * n[1];
            let f_n = (lc.stiffness_n_per_m * -c.gap_m + c_m * overlap_rate * lc.stiffness_n_per_m / k_sum).max(0.0);
            let tangent = [-n[1], n[0]];
            let slide = rel[0] * tangent[0] + rel[1] * tangent[1];
            // Friction on the gear drags it along the pinion's sliding direction.
            let f_t = mu * f_n * (slide / FRICTION_REGULARISATION_M_PER_S).tanh();
            lc.normal_force_n = f_n;
            lc.friction_force_n = f_t;
            let f = [f_n * n[0] + f_t * tangent[0], f_n * n[1] + f_t * tangent[1]];
            add_force(&mut out.gear, s.gear, pt, f);
            add_force(&mut out.pinion, s.pinion, pt, [-f[0], -f[1]]);
            out.mesh_force_n += if lc.drive { f_n } else { -f_n };
        }
    }
}

impl ToothLaw<'_> {
    /// The profile deviation (material added along the normal, m) of the
    /// pinion's (`pinion`) or the gear's drive flank of the pair (`tp`, `tg`)
    /// at a roll length on it.
    fn deviation(&self, tp: u32, tg: u32, pinion: bool) -> impl Fn(f64) -> f64 + '_ {
        let has = if pinion {
            self.has_deviations.0
        } else {
            self.has_deviations.1
        };
        move |roll: f64| match (has, pinion) {
            (false, _) => 0.0,
            (true, true) => self.stiffness.profile_errors_m(&pair(tp, tg, roll, 0.0)).0,
            (true, false) => self.stiffness.profile_errors_m(&pair(tp, tg, 0.0, roll)).1,
        }
    }

    /// The loaded break-edge contacts of the drive pair (`tp`, `tg`) at the
    /// toothing poses `p`, `g` ([`BreakEdges`]), pushed to `out.contacts`.
    fn edge_forces(&self, p: &Pose2, g: &Pose2, tp: u32, tg: u32, out: &mut PairForces) {
        let edges = self.edges.pinion.iter().filter(|e| e.0 == tp).map(|e| (true, e.1));
        let edges = edges.chain(self.edges.gear.iter().filter(|e| e.0 == tg).map(|e| (false, e.1)));
        let (dev_p, dev_g) = (self.deviation(tp, tg, true), self.deviation(tp, tg, false));
        for (on_pinion, edge_roll) in edges {
            let Some(e) = self
                .flanks
                .edge_contact((p, g), (tp, tg), (on_pinion, edge_roll), (&dev_p, &dev_g))
            else {
                continue;
            };
            if e.contact.gap_m >= 0.0 {
                continue;
            }
            // The pair's stiffness along the line with the broken tooth at roll s.
            let l = e.loa_length_m;
            let at = |s: f64| {
                if on_pinion {
                    self.table.pair_stiffness(&pair(tp, tg, s, l - s))
                } else {
                    self.table.pair_stiffness(&pair(tp, tg, l - s, s))
                }
            };
            let k = (at(edge_roll - self.edges.ramp_m) - at(e.conjugate_roll_m)).max(0.0);
            if k > 0.0 {
                out.contacts.push(LoadedToothContact {
                    contact: e.contact,
                    teeth: (tp, tg),
                    drive: true,
                    stiffness_n_per_m: k,
                    normal_force_n: 0.0,
                    friction_force_n: 0.0,
                });
            }
        }
    }
}

fn pair(tp: u32, tg: u32, pinion_roll_m: f64, gear_roll_m: f64) -> ContactPair {
    ContactPair {
        mesh_index: 0,
        pinion_tooth: tp,
        gear_tooth: tg,
        pinion_roll_m,
        gear_roll_m,
    }
}

/// Adds force f at point pt to a body centred at `centre`: [f_x, f_y, τ_z].
#[inline]
fn add_force(acc: &mut [f64; 3], centre: [f64; 3], pt: [f64; 2], f: [f64; 2]) {
    acc[0] += f[0];
    acc[1] += f[1];
    acc[2] += (pt[0] - centre[0]) * f[1] - (pt[1] - centre[1]) * f[0];
}
