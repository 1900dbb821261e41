//! `<fault>` and `<eccentricity>` elements: cracks, crack paths, pits, broken
//! teeth and profile deviations (with digitised charts), checked against the
//! gear's geometry so that a fault that cannot exist on the tooth is an error.

use std::path::{Path, PathBuf};

use roxmltree::Node;

use super::error::Problem;
use super::rig::GearUnbalance;
use super::units::Dimension as D;
use super::xml::{Elem, Result};
use crate::gear::{
    BrokenTooth, CrackPath, Eccentricity, FaceProfile, GearGeometry, Harmonic, Pit, ProfileDeviation, RootCrack,
    TeethSelection, ToothFaults,
};

/// Attributes of `<fault>`.
pub(crate) const FAULT_ATTRS: &[&str] = &["gear", "tooth"];
/// Attributes of `<eccentricity>`.
pub(crate) const ECCENTRICITY_ATTRS: &[&str] = &["gear", "eccentricity", "phase"];
/// Attributes of `<unbalance>`.
pub(crate) const UNBALANCE_ATTRS: &[&str] = &["gear", "unbalance", "phase"];

/// Reads the tooth selection (`"all"` or an index below z).
fn tooth(el: &Elem, geo: &GearGeometry) -> Result<TeethSelection> {
    let text = el.req_str("tooth", "a tooth index 0..z−1 or `all`")?.trim();
    if text == "all" {
        return Ok(TeethSelection::All);
    }
    let t: u32 = text.parse().map_err(|_| {
        el.err(
            Some("tooth"),
            Problem::BadValue {
                text: text.to_string(),
                expected: "a tooth index 0..z−1 or `all`".into(),
            },
        )
    })?;
    if t >= geo.teeth {
        return Err(el.err(
            Some("tooth"),
            Problem::ToothIndex {
                tooth: t,
                gear: geo.spec.name.clone(),
                teeth: geo.teeth,
                last: geo.teeth.saturating_sub(1),
            },
        ));
    }
    Ok(TeethSelection::One(t))
}

/// Reads `<depth_profile>` or `width_fraction` of a crack.
fn face_profile(el: &Elem, kids: &[Node]) -> Result<FaceProfile> {
    let profile = kids.iter().find(|k| k.has_tag_name("depth_profile"));
    match (profile, el.opt_quantity("width_fraction", D::Dimensionless)?) {
        (Some(p), Some(_)) => Err(Elem {
            node: *p,
            file: el.file,
        }
        .err(
            None,
            Problem::Inconsistent("give either width_fraction or a <depth_profile>, not both".into()),
        )),
        (None, Some(f)) => {
            if !(f > 0.0 && f <= 1.0) {
                return Err(el.err(
                    Some("width_fraction"),
                    Problem::OutOfRange {
                        value: f,
                        min: 0.0,
                        max: 1.0,
                    },
                ));
            }
            Ok(if f >= 1.0 {
                FaceProfile::default()
            } else {
                FaceProfile::partial_width(f)
            })
        }
        (None, None) => Ok(FaceProfile::default()),
        (Some(p), None) => {
            let pel = Elem::new(*p, el.file, &[])?;
            let mut points: Vec<(f64, f64)> = Vec::new();
            for pt in pel.children(&["point"])? {
                let e = Elem::new(pt, el.file, &["z", "scale"])?;
                e.children(&[])?;
                let z = e.in_range("z", D::Dimensionless, 0.0, 1.0)?;
                let s = e.in_range("scale", D::Dimensionless, 0.0, 1.0)?;
                if points.last().is_some_and(|(z0, _)| z < *z0) {
                    return Err(e.err(
                        Some("z"),
                        Problem::Inconsistent("points must have non-decreasing z".into()),
                    ));
                }
                points.push((z, s));
            }
            if points.len() < 2 {
                return Err(pel.err(
                    None,
                    Problem::Inconsistent("a depth profile needs at least two <point>s".into()),
                ));
            }
            Ok(FaceProfile { points })
        }
    }
}

fn check_crack(el: &Elem, geo: &GearGeometry, crack: &RootCrack, attr: &str) -> Result<()> {
    geo.crack_mouth_and_tip(crack, 1.0)
        .map(|_| ())
        .map_err(|e| el.err(Some(attr), Problem::Geometry(e)))
}

/// Reads a `<crack>`.
fn crack(el: &Elem, geo: &GearGeometry) -> Result<RootCrack> {
    let kids = el.children(&["depth_profile"])?;
    let crack = RootCrack {
        path: CrackPath::Straight {
            depth_m: el.positive("depth", D::Length)?,
            angle_rad: el.in_range("angle", D::Angle, 0.0, std::f64::consts::FRAC_PI_2)?,
            start_radius_m: el.opt_positive("start_radius", D::Length)?,
        },
        across_face: face_profile(el, &kids)?,
    };
    check_crack(el, geo, &crack, "depth")?;
    Ok(crack)
}

/// Reads a `<crack_path>`.
fn crack_path(el: &Elem, geo: &GearGeometry) -> Result<RootCrack> {
    let kids = el.children(&["point", "depth_profile"])?;
    let mut points_m = Vec::new();
    for p in kids.iter().filter(|k| k.has_tag_name("point")) {
        let e = Elem::new(*p, el.file, &["u", "v"])?;
        e.children(&[])?;
        points_m.push([e.quantity("u", D::Length)?, e.quantity("v", D::Length)?]);
    }
    if points_m.len() < 2 {
        return Err(el.err(
            None,
            Problem::Inconsistent("a crack path needs at least two <point u v/>".into()),
        ));
    }
    let crack = RootCrack {
        path: CrackPath::Polyline { points_m },
        across_face: face_profile(el, &kids)?,
    };
    check_crack(el, geo, &crack, "point")?;
    Ok(crack)
}

/// Reads a `<pit>`.
fn pit(el: &Elem, geo: &GearGeometry) -> Result<Pit> {
    el.children(&[])?;
    let pit = Pit {
        centre_radius_m: el.positive("centre_radius", D::Length)?,
        length_m: el.positive("length", D::Length)?,
        width_m: el.positive("width", D::Length)?,
        depth_m: el.positive("depth", D::Length)?,
        axial_position_m: el.non_negative("axial_position", D::Length)?,
    };
    geo.check_pit(&pit).map_err(|e| {
        let attr = match &e {
            crate::gear::GeometryError::Pit { reason, .. } if reason.contains("radius") => "centre_radius",
            crate::gear::GeometryError::Pit { reason, .. } if reason.contains("spans") => "axial_position",
            _ => "centre_radius",
        };
        el.err(Some(attr), Problem::Geometry(e))
    })?;
    Ok(pit)
}

/// Reads a `<broken>` tooth.
fn broken(el: &Elem) -> Result<BrokenTooth> {
    el.children(&[])?;
    let start = el.in_range_or("face_start", D::Dimensionless, 0.0, 0.0, 1.0)?;
    let end = el.in_range_or("face_end", D::Dimensionless, 1.0, 0.0, 1.0)?;
    if start >= end {
        return Err(el.err(
            Some("face_end"),
            Problem::Inconsistent(format!("face_end {end} must exceed face_start {start}")),
        ));
    }
    Ok(BrokenTooth {
        height_lost_m: el.positive("height_lost", D::Length)?,
        face_span: [start, end],
    })
}

/// Resolves a chart path: relative to the scene file's folder, then to each
/// folder above it (so `assets/charts/x.csv` works from `scenes/`).
fn find_chart(scene: &Path, name: &str) -> Option<PathBuf> {
    let p = Path::new(name);
    if p.is_absolute() {
        return p.is_file().then(|| p.to_path_buf());
    }
    let base = scene.parent().unwrap_or(Path::new(""));
    let base = std::fs::canonicalize(base).unwrap_or_else(|_| base.to_path_buf());
    base.ancestors()
        .map(|d| d.join(p))
        .chain(std::iter::once(p.to_path_buf()))
        .find(|c| c.is_file())
}

/// Reads a chart CSV `roll_length_mm,deviation_um` into (m, m) points.
pub(crate) fn read_chart(text: &str) -> std::result::Result<Vec<[f64; 2]>, String> {
    let mut points: Vec<[f64; 2]> = Vec::new();
    let mut seen_data_or_header = false;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = line.split(',').map(str::trim).collect();
        let nums: Option<Vec<f64>> = cols.iter().map(|c| c.parse::<f64>().ok()).collect();
        match nums {
            Some(v) if v.len() == 2 => {
                if !v.iter().all(|x| x.is_finite()) {
                    return Err(format!("line {}: values must be finite", i + 1));
                }
                let pt = [v[0] * 1e-3, v[1] * 1e-6];
                if points.last().is_some_and(|q| pt[0] <= q[0]) {
                    return Err(format!("line {}: roll lengths must increase", i + 1));
                }
                points.push(pt);
            }
            _ if !seen_data_or_header && line.replace(' ', "") == "roll_length_mm,deviation_um" => {}
            _ => {
                return Err(format!(
                    "line {}: expected `roll_length_mm,deviation_um` numbers, got `{line}`",
                    i + 1
                ))
            }
        }
        seen_data_or_header = true;
    }
    if points.len() < 2 {
        return Err("a chart needs at least two points".into());
    }
    Ok(points)
}

/// Reads `<profile_deviation>`: each attribute and child adds one term.
fn deviation(el: &Elem) -> Result<Vec<ProfileDeviation>> {
    let mut out = Vec::new();
    if let Some(v) = el.opt_quantity("slope", D::Length)? {
        out.push(ProfileDeviation::Slope { f_h_alpha_m: v });
    }
    if let Some(v) = el.opt_quantity("form", D::Length)? {
        let cycles = el.opt_positive("form_cycles", D::Dimensionless)?.unwrap_or(1.0);
        out.push(ProfileDeviation::Form { f_f_alpha_m: v, cycles });
    }
    if let Some(v) = el.opt_quantity("total", D::Length)? {
        out.push(ProfileDeviation::Total { f_alpha_m: v });
    }
    if let Some(v) = el.opt_quantity("crowning", D::Length)? {
        out.push(ProfileDeviation::Crowning { c_alpha_m: v });
    }
    match (
        el.opt_quantity("tip_relief", D::Length)?,
        el.opt_positive("tip_relief_length", D::Length)?,
    ) {
        (Some(c_a_m), Some(length_m)) => {
            if c_a_m < 0.0 {
                return Err(el.err(Some("tip_relief"), Problem::Negative { value: c_a_m }));
            }
            out.push(ProfileDeviation::TipRelief { c_a_m, length_m });
        }
        (None, None) => {}
        (Some(_), None) => {
            return Err(el.err(
                Some("tip_relief"),
                Problem::Inconsistent("a tip relief needs its tip_relief_length (roll length, > 0)".into()),
            ))
        }
        (None, Some(_)) => {
            return Err(el.err(
                Some("tip_relief_length"),
                Problem::Inconsistent("tip_relief_length without a tip_relief (its depth C_a at the tip)".into()),
            ))
        }
    }
    let mut terms = Vec::new();
    for c in el.children(&["harmonic", "chart"])? {
        if c.has_tag_name("harmonic") {
            let h = Elem::new(c, el.file, &["order", "amplitude", "phase"])?;
            h.children(&[])?;
            terms.push(Harmonic {
                order: h.count("order")?,
                amplitude_m: h.quantity("amplitude", D::Length)?,
                phase_rad: h.opt_quantity("phase", D::Angle)?.unwrap_or(0.0),
            });
        } else {
            let ch = Elem::new(c, el.file, &["file"])?;
            ch.children(&[])?;
            let name = ch.req_name("file", "a CSV file roll_length_mm,deviation_um")?;
            let chart_err = |reason: String| {
                ch.err(
                    Some("file"),
                    Problem::Chart {
                        file: name.clone(),
                        reason,
                    },
                )
            };
            let path = find_chart(el.file, &name)
                .ok_or_else(|| chart_err("not found next to the scene file nor in any folder above it".into()))?;
            let text = std::fs::read_to_string(&path).map_err(|e| chart_err(format!("{}: {e}", path.display())))?;
            let points_m = read_chart(&text).map_err(chart_err)?;
            out.push(ProfileDeviation::Chart { points_m });
        }
    }
    if !terms.is_empty() {
        out.push(ProfileDeviation::Harmonics { terms });
    }
    if out.is_empty() {
        return Err(el.err(
            None,
            Problem::MissingAttribute {
                expected: "at least one of slope, form, total, crowning, tip_relief, or a <harmonic>/<chart> child"
                    .into(),
            },
        ));
    }
    Ok(out)
}

/// Reads one `<fault gear tooth>` into `faults`, checked against `geo`.
pub(crate) fn fault(el: &Elem, geo: &GearGeometry, faults: &mut ToothFaults) -> Result<()> {
    let sel = tooth(el, geo)?;
    let kids = el.children(&["crack", "crack_path", "pit", "broken", "profile_deviation"])?;
    if kids.is_empty() {
        return Err(el.err(
            None,
            Problem::MissingElement {
                child: "crack, crack_path, pit, broken or profile_deviation".into(),
            },
        ));
    }
    for k in kids {
        let tag = k.tag_name().name();
        let allowed: &[&str] = match tag {
            "crack" => &["depth", "angle", "start_radius", "width_fraction"],
            "crack_path" => &["width_fraction"],
            "pit" => &["centre_radius", "length", "width", "depth", "axial_position"],
            "broken" => &["height_lost", "face_start", "face_end"],
            _ => &[
                "slope",
                "form",
                "form_cycles",
                "total",
                "crowning",
                "tip_relief",
                "tip_relief_length",
            ],
        };
        let c = Elem::new(k, el.file, allowed)?;
        let one = match (&sel, tag) {
            (_, "profile_deviation") => None,
            (TeethSelection::One(t), _) => Some(*t),
            (TeethSelection::All, _) => {
                return Err(el.err(
                    Some("tooth"),
                    Problem::BadValue {
                        text: "all".into(),
                        expected: format!("one tooth index for a <{tag}> (`all` is for profile deviations)"),
                    },
                ))
            }
        };
        match (tag, one) {
            ("crack", Some(t)) => faults.cracks.push((t, crack(&c, geo)?)),
            ("crack_path", Some(t)) => faults.cracks.push((t, crack_path(&c, geo)?)),
            ("pit", Some(t)) => faults.pits.push((t, pit(&c, geo)?)),
            ("broken", Some(t)) => faults.broken.push((t, broken(&c)?)),
            _ => {
                for d in deviation(&c)? {
                    faults.deviations.push((sel.clone(), d));
                }
            }
        }
    }
    Ok(())
}

/// Reads `<eccentricity gear eccentricity [phase]>`.
pub(crate) fn eccentricity(el: &Elem) -> Result<Eccentricity> {
    el.children(&[])?;
    Ok(Eccentricity {
        eccentricity_m: el.non_negative("eccentricity", D::Length)?,
        phase_rad: el.opt_quantity("phase", D::Angle)?.unwrap_or(0.0),
    })
}

/// Reads `<unbalance gear unbalance [phase]>`.
pub(crate) fn unbalance(el: &Elem) -> Result<GearUnbalance> {
    el.children(&[])?;
    Ok(GearUnbalance {
        unbalance_kg_m: el.non_negative("unbalance", D::Unbalance)?,
        phase_rad: el.opt_quantity("phase", D::Angle)?.unwrap_or(0.0),
    })
}

#[cfg(test)]
mod tests {
    use super::read_chart;

    #[test]
    fn chart_reads_header_and_converts_mm_and_um() {
        let p = read_chart("# digitised\nroll_length_mm,deviation_um\n0,0\n1.5,2\n3,-1\n").unwrap();
        assert_eq!(p.len(), 3);
        assert!((p[1][0] - 1.5e-3).abs() < 1e-15 && (p[1][1] - 2e-6).abs() < 1e-18);
    }

    #[test]
    fn chart_rejects_non_increasing_and_garbage() {
        assert!(read_chart("0,0\n0,1\n").unwrap_err().contains("line 2"));
        assert!(read_chart("0,0\nx,1\n").unwrap_err().contains("line 2"));
        assert!(read_chart("0,0\n").is_err());
        assert!(read_chart("0,0\n1,NaN\n").is_err());
    }
}
