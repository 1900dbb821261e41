//! Profile deviations of the loaded flank as a function of roll length (ISO
//! 1328-1 F_α, f_Hα, f_fα, C_α; seed 001 eqs. 1–3; digitised gear charts).
//!
//! The deviation e(s) is material added to the flank (positive) or removed
//! (negative) along its normal, in metres, at roll length s measured along the
//! line of action from the base-circle tangency point. The evaluation range
//! L_α runs from the start of the active profile s0 to its end s_f; ξ = (s − s0)
//! / (s_f − s0) ∈ [0, 1].

use serde::{Deserialize, Serialize};

/// One term of a profile deviation. Terms of a tooth add up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ProfileDeviation {
    /// Profile slope deviation f_Hα: e = f_Hα ξ (seed 001 eq. 2, first term).
    Slope { f_h_alpha_m: f64 },
    /// Profile form deviation f_fα with f_r waves: e = f_fα/2 sin(2π f_r ξ)
    /// (seed 001 eq. 2, second term).
    Form { f_f_alpha_m: f64, cycles: f64 },
    /// Total profile deviation F_α alone (as seed 001 Table XII gives it): modelled
    /// as a slope deviation of the same size, e = F_α ξ, the simplest trace that
    /// ISO 1328's F_α band encloses exactly. An assumption; say so when used.
    Total { f_alpha_m: f64 },
    /// Profile crowning C_α: e = −C_α (2ξ − 1)², material removed towards both ends.
    Crowning { c_alpha_m: f64 },
    /// Harmonic series e = Σ A_n cos(2π n ξ + φ_n) (seed 001 eqs. 1 and 3 over one
    /// passage through the mesh).
    Harmonics { terms: Vec<Harmonic> },
    /// A digitised chart: (roll length from s0, deviation) points, m, linear in between,
    /// constant beyond the ends.
    Chart { points_m: Vec<[f64; 2]> },
    /// Linear tip relief C_a over the roll length L_a that ends at the end of
    /// the evaluation range s_f (the tooth's tip on its path of contact):
    /// e = −C_a (s − (s_f − L_a)) / L_a for s > s_f − L_a, 0 below, −C_a at
    /// the tip (ISO 21771-1:2024 §7.3, a profile modification of the tip;
    /// Niemann & Winter, Maschinenelemente II §21.2.4). It takes the load off
    /// the tip's corner: with C_a above the loaded deflection, no extended
    /// contact beyond the path (`lumped::corner_contact`).
    TipRelief { c_a_m: f64, length_m: f64 },
}

/// One harmonic of a profile error series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Order n (cycles over the evaluation range).
    pub order: u32,
    /// Amplitude A_n, m.
    pub amplitude_m: f64,
    /// Phase φ_n, rad.
    pub phase_rad: f64,
}

impl ProfileDeviation {
    /// Deviation e, m, at roll length `s_m` for an active profile [s0, s_f].
    pub fn at(&self, s_m: f64, s0_m: f64, sf_m: f64) -> f64 {
        let span = (sf_m - s0_m).max(f64::MIN_POSITIVE);
        let xi = ((s_m - s0_m) / span).clamp(0.0, 1.0);
        match self {
            ProfileDeviation::Slope { f_h_alpha_m } => f_h_alpha_m * xi,
            ProfileDeviation::Form { f_f_alpha_m, cycles } => {
                0.5 * f_f_alpha_m * (2.0 * std::f64::consts::PI * cycles * xi).sin()
            }
            ProfileDeviation::Total { f_alpha_m } => f_alpha_m * xi,
            ProfileDeviation::Crowning { c_alpha_m } => -c_alpha_m * (2.0 * xi - 1.0).powi(2),
            ProfileDeviation::Harmonics { terms } => terms
                .iter()
                .map(|h| h.amplitude_m * (2.0 * std::f64::consts::PI * h.order as f64 * xi + h.phase_rad).cos())
                .sum(),
            ProfileDeviation::Chart { points_m } => interpolate_chart(points_m, s_m - s0_m),
            ProfileDeviation::TipRelief { c_a_m, length_m } => {
                let start = sf_m - length_m;
                if s_m <= start {
                    0.0
                } else {
                    -c_a_m * (s_m.min(sf_m) - start) / length_m.max(f64::MIN_POSITIVE)
                }
            }
        }
    }
}

fn interpolate_chart(points: &[[f64; 2]], x: f64) -> f64 {
    match points {
        [] => 0.0,
        [only] => only[1],
        _ => {
            if x <= points[0][0] {
                return points[0][1];
            }
            for w in points.windows(2) {
                if x <= w[1][0] {
                    let t = (x - w[0][0]) / (w[1][0] - w[0][0]).max(f64::MIN_POSITIVE);
                    return w[0][1] + t * (w[1][1] - w[0][1]);
                }
            }
            points[points.len() - 1][1]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Linear tip relief: zero below s_f − L_a, −C_a at the tip and beyond,
    /// linear in between (half-way: −C_a/2).
    #[test]
    fn tip_relief_is_linear_over_its_length_to_c_a_at_the_tip() {
        let d = ProfileDeviation::TipRelief {
            c_a_m: 20e-6,
            length_m: 2e-3,
        };
        let (s0, sf) = (5e-3, 15e-3);
        assert_eq!(d.at(12.9e-3, s0, sf), 0.0);
        assert!((d.at(14e-3, s0, sf) + 10e-6).abs() < 1e-18);
        assert!((d.at(15e-3, s0, sf) + 20e-6).abs() < 1e-18);
        assert!((d.at(16e-3, s0, sf) + 20e-6).abs() < 1e-18);
    }

    #[test]
    fn slope_deviation_is_linear_from_zero_to_f_h_alpha() {
        let d = ProfileDeviation::Slope { f_h_alpha_m: 10e-6 };
        assert!(d.at(1.0, 1.0, 3.0).abs() < 1e-18);
        assert!((d.at(2.0, 1.0, 3.0) - 5e-6).abs() < 1e-15);
        assert!((d.at(3.0, 1.0, 3.0) - 10e-6).abs() < 1e-15);
    }

    #[test]
    fn crowning_removes_c_alpha_at_both_ends() {
        let d = ProfileDeviation::Crowning { c_alpha_m: 4e-6 };
        assert!((d.at(0.0, 0.0, 1.0) + 4e-6).abs() < 1e-15);
        assert!(d.at(0.5, 0.0, 1.0).abs() < 1e-15);
    }

    #[test]
    fn chart_interpolates_linearly() {
        let d = ProfileDeviation::Chart {
            points_m: vec![[0.0, 0.0], [1e-3, 2e-6], [2e-3, -2e-6]],
        };
        assert!((d.at(10e-3 + 0.5e-3, 10e-3, 12e-3) - 1e-6).abs() < 1e-15);
        assert!((d.at(10e-3 + 1.5e-3, 10e-3, 12e-3) - 0.0).abs() < 1e-15);
    }
}
