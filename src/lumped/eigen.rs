//! Undamped modal analysis at the mean mesh stiffness: K φ = ω² M φ (Hertzian
//! bearings linearised at the static point: their tangent stiffness; coupled
//! linear supports with their x–y terms). A non-symmetric support K (the
//! scene allows one whose symmetric part is positive definite) enters by its
//! symmetric part: the antisymmetric, circulatory part stores no energy and
//! has no undamped modes of its own. Its effect, and the damping's, are in the
//! damped modes ([`damped_modes`]): the eigenvalues λ of the first-order
//! system with the full K and C, A = [0 I; −M⁻¹K −M⁻¹C] (Meirovitch,
//! *Fundamentals of Vibrations*, 2001, §7.15), whose |λ|/2π are the natural
//! frequencies, Im λ/2π the damped ones, −Re λ/|λ| the damping ratios; a
//! circulatory support can drive one unstable (Re λ > 0: Ziegler 1968, ch. 4).
//!
//! The generalised symmetric problem is reduced to a standard one with the
//! Cholesky factor of M (M = L Lᵀ, A = L⁻¹ K L⁻ᵀ, φ = L⁻ᵀ u; for the diagonal
//! mass matrices of these models this is the M^{-1/2} scaling), then solved by
//! nalgebra's symmetric eigensolver. Mode shapes come mass-normalised
//! (φᵀ M φ = I). The free rotation of the drive train is a rigid-body mode:
//! ω = 0 up to rounding, reported as exactly 0.

use nalgebra::{Complex, DMatrix, DVector};

use super::{LumpedError, LumpedModel};

/// Eigenvalues below this fraction of the largest are rigid-body modes (round-off of K's null space).
const RIGID_EIGENVALUE_FRACTION: f64 = 1e-10;

/// Natural frequencies and mode shapes of a linearised model.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// Natural frequencies, Hz, ascending (rigid-body modes first, at 0).
    pub frequencies_hz: Vec<f64>,
    /// Mass-normalised mode shapes, one column per frequency, rows in `dof_names` order.
    pub shapes: DMatrix<f64>,
    /// Names of the coordinates.
    pub dof_names: Vec<String>,
}

impl Modes {
    /// Index of the coordinate with the largest kinetic-energy share in mode `i`
    /// (m_jj φ_j² — a plain |φ_j| would compare metres with radians).
    pub fn dominant_dof(&self, i: usize, mass: &DMatrix<f64>) -> usize {
        let col = self.shapes.column(i);
        (0..col.len())
            .max_by(|&a, &b| (mass[(a, a)] * col[a] * col[a]).total_cmp(&(mass[(b, b)] * col[b] * col[b])))
            .unwrap_or(0)
    }

    /// Elastic (non-rigid) modes' frequencies, Hz.
    pub fn elastic_frequencies_hz(&self) -> Vec<f64> {
        self.frequencies_hz.iter().copied().filter(|f| *f > 0.0).collect()
    }
}

/// Solves K φ = ω² M φ for any symmetric K and symmetric positive definite M.
pub fn generalized_modes(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    dof_names: Vec<String>,
) -> Result<Modes, LumpedError> {
    let n = mass.nrows();
    if mass.ncols() != n || stiffness.shape() != (n, n) {
        return Err(LumpedError::Linear(
            "mass and stiffness must be square and of one size".into(),
        ));
    }
    let chol = mass
        .clone()
        .cholesky()
        .ok_or_else(|| LumpedError::Linear("mass matrix is not positive definite".into()))?;
    let l = chol.l();
    let l_inv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| LumpedError::Linear("mass matrix factor is singular".into()))?;
    let mut a = &l_inv * stiffness * l_inv.transpose();
    // Symmetrise against rounding before the symmetric solver.
    a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lam_max = eig.eigenvalues.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let phi_all = l_inv.transpose() * &eig.eigenvectors;
    let mut shapes = DMatrix::zeros(n, n);
    let mut frequencies_hz = Vec::with_capacity(n);
    for (c, &i) in order.iter().enumerate() {
        let lam = eig.eigenvalues[i];
        let f = if lam <= RIGID_EIGENVALUE_FRACTION * lam_max {
            0.0
        } else {
            lam.sqrt() / (2.0 * std::f64::consts::PI)
        };
        frequencies_hz.push(f);
        let mut col: DVector<f64> = phi_all.column(i).into();
        // A sign convention makes shapes reproducible: largest component positive.
        let imax = col.iamax();
        if col[imax] < 0.0 {
            col = -col;
        }
        shapes.set_column(c, &col);
    }
    Ok(Modes {
        frequencies_hz,
        shapes,
        dof_names,
    })
}

/// Modes of a model linearised at its mean mesh stiffness, Hertzian ball
/// bearings at their tangent stiffness under the static load
/// ([`LumpedModel::linear_matrices`]).
pub fn modes<M: LumpedModel + ?Sized>(model: &M) -> Result<Modes, LumpedError> {
    let (k, _) = model.linear_matrices();
    generalized_modes(&model.mass_matrix(), &k, model.dof_names())
}

/// One damped mode: a complex-conjugate pair λ, λ̄ of the state matrix (or a
/// real, overdamped λ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedMode {
    /// |λ| / 2π, Hz.
    pub natural_hz: f64,
    /// |Im λ| / 2π, Hz (0 for an overdamped mode).
    pub damped_hz: f64,
    /// −Re λ / |λ|: the damping ratio; negative when the mode grows.
    pub damping_ratio: f64,
}

/// Eigenvalues of the first-order system M q̈ + C q̇ + K q = 0 (any real K
/// and C, M symmetric positive definite), as λ of A = [0 I; −M⁻¹K −M⁻¹C].
pub fn state_eigenvalues(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    damping: &DMatrix<f64>,
) -> Result<Vec<Complex<f64>>, LumpedError> {
    let n = mass.nrows();
    if mass.ncols() != n || stiffness.shape() != (n, n) || damping.shape() != (n, n) {
        return Err(LumpedError::Linear(
            "mass, stiffness and damping must be square and of one size".into(),
        ));
    }
    let m_inv = mass
        .clone()
        .cholesky()
        .ok_or_else(|| LumpedError::Linear("mass matrix is not positive definite".into()))?
        .inverse();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-(&m_inv * stiffness)));
    a.view_mut((n, n), (n, n)).copy_from(&(-(&m_inv * damping)));
    Ok(a.complex_eigenvalues().iter().copied().collect())
}

/// The damped modes of `model` linearised as [`modes`] does, with the full
/// (non-symmetric) K and the damping C, ascending in natural frequency;
/// rigid-body pairs (|λ| below [`RIGID_EIGENVALUE_FRACTION`] of the largest,
/// in λ²) are left out.
pub fn damped_modes<M: LumpedModel + ?Sized>(model: &M) -> Result<Vec<DampedMode>, LumpedError> {
    let (k, c) = model.linear_matrices();
    let lambdas = state_eigenvalues(&model.mass_matrix(), &k, &c)?;
    Ok(damped_from_eigenvalues(&lambdas))
}

/// One mode per conjugate pair (Im λ ≥ 0 kept), overdamped real λ each on its own.
pub fn damped_from_eigenvalues(lambdas: &[Complex<f64>]) -> Vec<DampedMode> {
    let largest = lambdas.iter().fold(0.0f64, |m, l| m.max(l.norm()));
    let mut out: Vec<DampedMode> = lambdas
        .iter()
        .filter(|l| l.norm_sqr() > RIGID_EIGENVALUE_FRACTION * largest * largest && l.im >= 0.0)
        .map(|l| DampedMode {
            natural_hz: l.norm() / std::f64::consts::TAU,
            damped_hz: l.im.abs() / std::f64::consts::TAU,
            damping_ratio: -l.re / l.norm(),
        })
        .collect();
    out.sort_by(|a, b| a.natural_hz.total_cmp(&b.natural_hz));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A mass on an isotropic support with a circulatory coupling,
    /// K = [k κ; −κ k], C = c I: λ² m + λ c + (k ± iκ) = 0 (the eigenvalues
    /// of K are k ± iκ), so λ = (−c ± √(c² − 4m(k ± iκ)))/(2m) in closed form;
    /// the state matrix's eigenvalues must be these four to 1e-8 (the Schur
    /// iteration on a state matrix with entries up to 5e7 s⁻²: measured 2e-9).
    #[test]
    fn circulatory_support_matches_the_closed_form() {
        let (m, k, kappa, c) = (2.0, 1.0e8, 3.0e7, 400.0);
        let mass = DMatrix::from_diagonal_element(2, 2, m);
        let stiffness = DMatrix::from_row_slice(2, 2, &[k, kappa, -kappa, k]);
        let damping = DMatrix::from_diagonal_element(2, 2, c);
        let got = state_eigenvalues(&mass, &stiffness, &damping).unwrap();
        let mut expected = Vec::new();
        for sign in [1.0, -1.0] {
            let kk = Complex::new(k, sign * kappa);
            let disc = (Complex::new(c * c, 0.0) - kk * 4.0 * m).sqrt();
            for s in [1.0, -1.0] {
                expected.push((Complex::new(-c, 0.0) + disc * s) / (2.0 * m));
            }
        }
        for e in &expected {
            let nearest = got.iter().map(|g| (g - e).norm()).fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-8 * e.norm(), "{e} not among {got:?}");
        }
        // With κ > c √(k/m) one of the pair grows: Re λ > 0 (Ziegler's
        // circulatory flutter); here κ = 3e7 > 400·√(5e7) = 2.8e6.
        let modes = damped_from_eigenvalues(&got);
        assert!(modes.iter().any(|d| d.damping_ratio < 0.0), "{modes:?}");
    }

    /// Undamped and symmetric: |λ| are the undamped natural frequencies of
    /// `generalized_modes` (to 1e-9), damping ratios 0.
    #[test]
    fn undamped_symmetric_modes_are_the_generalised_ones() {
        let mass = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 0.5]);
        let stiffness = DMatrix::from_row_slice(2, 2, &[3.0e6, -1.0e6, -1.0e6, 1.0e6]);
        let zero = DMatrix::zeros(2, 2);
        let damped = damped_from_eigenvalues(&state_eigenvalues(&mass, &stiffness, &zero).unwrap());
        let undamped = generalized_modes(&mass, &stiffness, vec!["a".into(), "b".into()]).unwrap();
        assert_eq!(damped.len(), 2);
        for (d, f) in damped.iter().zip(&undamped.frequencies_hz) {
            assert!((d.natural_hz / f - 1.0).abs() < 1e-9, "{d:?} vs {f}");
            assert!(d.damping_ratio.abs() < 1e-9);
        }
    }
}
