//! Quantities with explicit units, as scene files write them: `"2 mm"`,
//! `"20 deg"`, `"1e8 N/m"`, `"1800 rpm"`. Converted to SI here and nowhere else.
//!
//! A quantity is a number, optional white space, and a unit. Unit spellings are
//! compared after normalisation: `·`, `×` and inner spaces read as `*`, `²`/`³`
//! as `^2`/`^3`, and the micro signs `µ`/`μ` as `u`; so `N·s/m`, `N s/m` and
//! `N*s/m` are the same unit.

use std::f64::consts::PI;
use std::fmt;

use thiserror::Error;

/// The physical dimension an attribute expects, with its accepted units.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// Length, SI unit m.
    Length,
    /// Plane angle, SI unit rad.
    Angle,
    /// Pressure or elastic modulus, SI unit Pa.
    Pressure,
    /// Mass density, SI unit kg/m³.
    Density,
    /// Translational stiffness, SI unit N/m.
    Stiffness,
    /// Translational viscous damping, SI unit N·s/m.
    Damping,
    /// Torque, SI unit N·m.
    Torque,
    /// Angular speed, SI unit rad/s (rpm and Hz are revolutions).
    AngularSpeed,
    /// Angular acceleration, SI unit rad/s².
    AngularAcceleration,
    /// Mass, SI unit kg.
    Mass,
    /// Mass moment of inertia, SI unit kg·m².
    Inertia,
    /// Torsional stiffness, SI unit N·m/rad.
    TorsionalStiffness,
    /// Torsional viscous damping, SI unit N·m·s/rad.
    TorsionalDamping,
    /// Linear acceleration, SI unit m/s² (a recording's accelerometers; g is
    /// the standard 9.80665 m/s², ISO 80000-3).
    Acceleration,
    /// Mass unbalance U = m e (ISO 21940-1 §3.2), SI unit kg·m.
    Unbalance,
    /// A pure number: no unit allowed.
    Dimensionless,
}

impl Dimension {
    /// Human name of the dimension, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Dimension::Length => "length",
            Dimension::Angle => "angle",
            Dimension::Pressure => "pressure",
            Dimension::Density => "density",
            Dimension::Stiffness => "stiffness",
            Dimension::Damping => "damping",
            Dimension::Torque => "torque",
            Dimension::AngularSpeed => "angular speed",
            Dimension::AngularAcceleration => "angular acceleration",
            Dimension::Mass => "mass",
            Dimension::Inertia => "moment of inertia",
            Dimension::TorsionalStiffness => "torsional stiffness",
            Dimension::TorsionalDamping => "torsional damping",
            Dimension::Acceleration => "acceleration",
            Dimension::Unbalance => "mass unbalance",
            Dimension::Dimensionless => "dimensionless number",
        }
    }

    /// Accepted unit spellings (normalised) and their factor to SI.
    fn units(self) -> &'static [(&'static str, f64)] {
        match self {
            Dimension::Length => &[("m", 1.0), ("cm", 1e-2), ("mm", 1e-3), ("um", 1e-6), ("nm", 1e-9)],
            Dimension::Angle => &[("rad", 1.0), ("mrad", 1e-3), ("deg", PI / 180.0), ("°", PI / 180.0)],
            Dimension::Pressure => &[
                ("Pa", 1.0),
                ("kPa", 1e3),
                ("MPa", 1e6),
                ("GPa", 1e9),
                ("N/m^2", 1.0),
                ("N/mm^2", 1e6),
            ],
            Dimension::Density => &[("kg/m^3", 1.0), ("g/cm^3", 1e3)],
            Dimension::Stiffness => &[
                ("N/m", 1.0),
                ("kN/m", 1e3),
                ("MN/m", 1e6),
                ("N/mm", 1e3),
                ("kN/mm", 1e6),
                ("N/um", 1e6),
            ],
            Dimension::Damping => &[("N*s/m", 1.0), ("Ns/m", 1.0), ("kg/s", 1.0), ("N*s/mm", 1e3)],
            Dimension::Torque => &[("N*m", 1.0), ("Nm", 1.0), ("kN*m", 1e3), ("N*mm", 1e-3)],
            Dimension::AngularSpeed => &[
                ("rad/s", 1.0),
                ("rpm", 2.0 * PI / 60.0),
                ("rev/min", 2.0 * PI / 60.0),
                ("Hz", 2.0 * PI),
                ("rev/s", 2.0 * PI),
            ],
            Dimension::AngularAcceleration => &[("rad/s^2", 1.0), ("rpm/s", 2.0 * PI / 60.0), ("Hz/s", 2.0 * PI)],
            Dimension::Mass => &[("kg", 1.0), ("g", 1e-3)],
            Dimension::Inertia => &[("kg*m^2", 1.0), ("kg*mm^2", 1e-6), ("g*cm^2", 1e-7)],
            Dimension::TorsionalStiffness => &[("N*m/rad", 1.0), ("Nm/rad", 1.0), ("kN*m/rad", 1e3)],
            Dimension::TorsionalDamping => &[("N*m*s/rad", 1.0), ("Nms/rad", 1.0), ("Nm*s/rad", 1.0)],
            Dimension::Acceleration => &[
                ("m/s^2", 1.0),
                ("m/s2", 1.0),
                ("m*s^-2", 1.0),
                ("ms^-2", 1.0),
                ("mm/s^2", 1e-3),
                ("mm/s2", 1e-3),
                ("g", 9.80665),
                ("gn", 9.80665),
                ("g0", 9.80665),
                ("g_n", 9.80665),
                ("mg", 9.80665e-3),
            ],
            Dimension::Unbalance => &[("kg*m", 1.0), ("kg*mm", 1e-3), ("g*mm", 1e-6), ("g*m", 1e-3)],
            Dimension::Dimensionless => &[],
        }
    }

    /// The accepted units as a comma-separated list, for messages.
    pub fn accepted(self) -> String {
        if self == Dimension::Dimensionless {
            return "no unit".to_string();
        }
        self.units().iter().map(|(u, _)| *u).collect::<Vec<_>>().join(", ")
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a quantity string could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum UnitError {
    /// No number at the start.
    #[error("`{text}` is not a number followed by a unit; expected a {dimension} such as `{example}`")]
    NotANumber {
        /// The attribute text.
        text: String,
        /// Expected dimension.
        dimension: Dimension,
        /// An example of a valid value.
        example: String,
    },
    /// NaN or infinite.
    #[error("`{text}` is not a finite number")]
    NonFinite {
        /// The attribute text.
        text: String,
    },
    /// The unit is missing.
    #[error("`{text}` has no unit; expected a {dimension} in one of: {accepted}")]
    MissingUnit {
        /// The attribute text.
        text: String,
        /// Expected dimension.
        dimension: Dimension,
        /// Accepted units.
        accepted: String,
    },
    /// The unit is not one of the dimension's.
    #[error("unit `{unit}` is not a {dimension}; accepted units: {accepted}")]
    WrongUnit {
        /// The unit as written.
        unit: String,
        /// Expected dimension.
        dimension: Dimension,
        /// Accepted units.
        accepted: String,
    },
}

/// Normalises a unit spelling (see the module doc).
fn normalise_unit(unit: &str) -> String {
    let mut s = unit.trim().to_string();
    for (from, to) in [
        ("·", "*"),
        ("×", "*"),
        ("⋅", "*"),
        ("²", "^2"),
        ("³", "^3"),
        ("µ", "u"),
        ("μ", "u"),
    ] {
        s = s.replace(from, to);
    }
    s.split_whitespace().collect::<Vec<_>>().join("*")
}

/// Splits `text` into its leading number and the rest.
fn split_number(text: &str) -> Option<(f64, &str)> {
    let t = text.trim();
    // The whole first token first (catches "NaN", "inf", "1e8").
    let first_end = t.find(char::is_whitespace).unwrap_or(t.len());
    if let Ok(v) = t[..first_end].parse::<f64>() {
        return Some((v, &t[first_end..]));
    }
    // Else the longest numeric prefix ("2mm", "20deg").
    let end = t
        .char_indices()
        .take_while(|(_, c)| c.is_ascii_digit() || matches!(c, '.' | '+' | '-' | 'e' | 'E'))
        .map(|(i, c)| i + c.len_utf8())
        .last()?;
    (1..=end)
        .rev()
        .find_map(|k| t.get(..k).and_then(|p| p.parse::<f64>().ok()).map(|v| (v, &t[k..])))
}

fn example(dimension: Dimension) -> String {
    match dimension.units().first() {
        Some((u, _)) => format!("1 {u}"),
        None => "1".to_string(),
    }
}

/// SI units in one `unit` (spelt as a scene or sidecar writes it) of `dimension`.
pub fn unit_factor(unit: &str, dimension: Dimension) -> Result<f64, UnitError> {
    let unit = normalise_unit(unit);
    dimension
        .units()
        .iter()
        .find(|(u, _)| *u == unit)
        .map(|(_, f)| *f)
        .ok_or_else(|| UnitError::WrongUnit {
            unit,
            dimension,
            accepted: dimension.accepted(),
        })
}

/// Parses a quantity of `dimension` and returns it in SI units.
pub fn parse_quantity(text: &str, dimension: Dimension) -> Result<f64, UnitError> {
    let (value, rest) = split_number(text).ok_or_else(|| UnitError::NotANumber {
        text: text.to_string(),
        dimension,
        example: example(dimension),
    })?;
    if !value.is_finite() {
        return Err(UnitError::NonFinite { text: text.to_string() });
    }
    let unit = normalise_unit(rest);
    if dimension == Dimension::Dimensionless {
        if unit.is_empty() {
            return Ok(value);
        }
        return Err(UnitError::WrongUnit {
            unit,
            dimension,
            accepted: dimension.accepted(),
        });
    }
    if unit.is_empty() {
        return Err(UnitError::MissingUnit {
            text: text.to_string(),
            dimension,
            accepted: dimension.accepted(),
        });
    }
    let si = value * unit_factor(&unit, dimension)?;
    if !si.is_finite() {
        return Err(UnitError::NonFinite { text: text.to_string() });
    }
    Ok(si)
}

/// Parses a vector of numbers sharing one trailing unit, e.g. `"0 0 30 mm"`.
pub fn parse_vector(text: &str, dimension: Dimension, len: usize) -> Result<Vec<f64>, UnitError> {
    let tokens: Vec<&str> = text.split_whitespace().collect();
    let numbers: Vec<f64> = tokens.iter().map_while(|t| t.parse::<f64>().ok()).collect();
    if numbers.len() != len {
        return Err(UnitError::NotANumber {
            text: text.to_string(),
            dimension,
            example: format!(
                "{} {}",
                vec!["0"; len].join(" "),
                example(dimension).trim_start_matches("1 ")
            ),
        });
    }
    let unit = tokens[len..].join(" ");
    // Reuse the scalar parser for the unit factor and the checks.
    let factor = parse_quantity(&format!("1 {unit}"), dimension).map_err(|e| match e {
        UnitError::MissingUnit {
            dimension, accepted, ..
        } => UnitError::MissingUnit {
            text: text.to_string(),
            dimension,
            accepted,
        },
        other => other,
    })?;
    numbers
        .iter()
        .map(|v| {
            let si = v * factor;
            if si.is_finite() {
                Ok(si)
            } else {
                Err(UnitError::NonFinite { text: text.to_string() })
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIGHT: f64 = 1e-12;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= TIGHT * b.abs().max(1.0)
    }

    #[test]
    fn lengths_convert_to_metres_with_both_micro_signs() {
        assert!(close(parse_quantity("2 mm", Dimension::Length).unwrap(), 2e-3));
        assert!(close(parse_quantity("10 um", Dimension::Length).unwrap(), 10e-6));
        assert!(close(parse_quantity("10 µm", Dimension::Length).unwrap(), 10e-6));
        assert!(close(parse_quantity("10 μm", Dimension::Length).unwrap(), 10e-6));
        assert!(close(parse_quantity("2mm", Dimension::Length).unwrap(), 2e-3));
    }

    #[test]
    fn angular_speed_reads_rpm_hz_and_rad_per_s() {
        assert!(close(
            parse_quantity("1800 rpm", Dimension::AngularSpeed).unwrap(),
            60.0 * PI
        ));
        assert!(close(
            parse_quantity("30 Hz", Dimension::AngularSpeed).unwrap(),
            60.0 * PI
        ));
        assert!(close(
            parse_quantity("71 rad/s", Dimension::AngularSpeed).unwrap(),
            71.0
        ));
    }

    #[test]
    fn compound_units_accept_dot_star_and_space() {
        for t in ["800 N*s/m", "800 N·s/m", "800 N s/m", "800 Ns/m"] {
            assert!(close(parse_quantity(t, Dimension::Damping).unwrap(), 800.0), "{t}");
        }
        assert!(close(
            parse_quantity("4.86e-5 kg*m^2", Dimension::Inertia).unwrap(),
            4.86e-5
        ));
        assert!(close(
            parse_quantity("4.86e-5 kg·m²", Dimension::Inertia).unwrap(),
            4.86e-5
        ));
        assert!(close(parse_quantity("206 GPa", Dimension::Pressure).unwrap(), 206e9));
        assert!(close(
            parse_quantity("7850 kg/m^3", Dimension::Density).unwrap(),
            7850.0
        ));
    }

    #[test]
    fn wrong_or_missing_unit_names_the_dimension() {
        let e = parse_quantity("2 kg", Dimension::Length).unwrap_err();
        assert!(e.to_string().contains("length") && e.to_string().contains("mm"), "{e}");
        let e = parse_quantity("2", Dimension::Length).unwrap_err();
        assert!(matches!(e, UnitError::MissingUnit { .. }), "{e}");
        let e = parse_quantity("0.3 mm", Dimension::Dimensionless).unwrap_err();
        assert!(matches!(e, UnitError::WrongUnit { .. }), "{e}");
    }

    #[test]
    fn non_finite_and_garbage_are_rejected() {
        assert!(matches!(
            parse_quantity("NaN mm", Dimension::Length),
            Err(UnitError::NonFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("inf mm", Dimension::Length),
            Err(UnitError::NonFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("1e400 mm", Dimension::Length),
            Err(UnitError::NonFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("mm", Dimension::Length),
            Err(UnitError::NotANumber { .. })
        ));
        assert!(matches!(
            parse_quantity("", Dimension::Length),
            Err(UnitError::NotANumber { .. })
        ));
    }

    #[test]
    fn vectors_share_one_unit() {
        let v = parse_vector("0 10 30 mm", Dimension::Length, 3).unwrap();
        assert!(close(v[1], 0.01) && close(v[2], 0.03));
        assert!(parse_vector("0 10 mm", Dimension::Length, 3).is_err());
        assert!(parse_vector("0 0 0", Dimension::Length, 3).is_err());
    }
}
