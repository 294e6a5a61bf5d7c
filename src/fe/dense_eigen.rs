//! The dense generalized symmetric eigenproblem `K x = lambda M x` (`M` positive definite),
//! by the Cholesky factor `M = L L^T` and the standard problem `L^-1 K L^-T y = lambda y`.

use nalgebra::{DMatrix, DVector};

/// All eigenpairs, lowest eigenvalue first, with `x^T M x = 1`. Fails when `M` is not
/// positive definite.
pub(crate) fn generalized_symmetric(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Result<Vec<(f64, DVector<f64>)>, String> {
    let n = k.nrows();
    if k.ncols() != n || m.nrows() != n || m.ncols() != n {
        return Err(format!(
            "matrix shapes {}x{} and {}x{} do not match",
            k.nrows(),
            k.ncols(),
            m.nrows(),
            m.ncols()
        ));
    }
    let l = nalgebra::Cholesky::new(m.clone())
        .ok_or_else(|| "mass matrix is not positive definite".to_string())?
        .l();
    // A = L^-1 K L^-T, from two triangular solves (K symmetric: (L^-1 K)^T = K L^-T).
    let x = l
        .solve_lower_triangular(k)
        .ok_or_else(|| "mass factor is singular".to_string())?;
    let a = l
        .solve_lower_triangular(&x.transpose())
        .ok_or_else(|| "mass factor is singular".to_string())?;
    let a = (&a + a.transpose()) * 0.5;
    let eig = nalgebra::SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&p, &q| eig.eigenvalues[p].total_cmp(&eig.eigenvalues[q]));
    let lt = l.transpose();
    order
        .into_iter()
        .map(|i| {
            let y = eig.eigenvectors.column(i).clone_owned();
            lt.solve_upper_triangular(&y)
                .map(|v| (eig.eigenvalues[i], v))
                .ok_or_else(|| "mass factor is singular".to_string())
        })
        .collect()
}
