//! 3×3 linear algebra for the Rosenbrock method: LU with partial pivoting.

use super::{M3, V3};

/// An LU factorisation of a 3×3 matrix with row permutation.
pub struct Lu {
    lu: M3,
    perm: [usize; 3],
}

impl Lu {
    /// Factorises `a`; None when it is singular to working precision.
    #[allow(clippy::needless_range_loop)] // Row/column indices read as the textbook algorithm.
    pub fn new(a: &M3) -> Option<Lu> {
        let mut lu = *a;
        let mut perm = [0, 1, 2];
        let scale = a
            .iter()
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()))
            .max(1e-300);
        for k in 0..3 {
            let p = (k..3)
                .max_by(|&i, &j| lu[i][k].abs().total_cmp(&lu[j][k].abs()))
                .unwrap_or(k);
            if lu[p][k].abs() <= 1e-14 * scale {
                return None;
            }
            lu.swap(k, p);
            perm.swap(k, p);
            for i in k + 1..3 {
                let m = lu[i][k] / lu[k][k];
                lu[i][k] = m;
                for j in k + 1..3 {
                    lu[i][j] -= m * lu[k][j];
                }
            }
        }
        Some(Lu { lu, perm })
    }

    /// Solves A x = b.
    pub fn solve(&self, b: &V3) -> V3 {
        let mut x = [b[self.perm[0]], b[self.perm[1]], b[self.perm[2]]];
        for i in 0..3 {
            for j in 0..i {
                x[i] -= self.lu[i][j] * x[j];
            }
        }
        for i in (0..3).rev() {
            for j in i + 1..3 {
                x[i] -= self.lu[i][j] * x[j];
            }
            x[i] /= self.lu[i][i];
        }
        x
    }
}

#[cfg(test)]
mod tests;
