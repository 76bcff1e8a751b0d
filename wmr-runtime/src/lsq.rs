//! The allocation-free least squares of the forward kinematics, shared by generated
//! code, the plan evaluator and the model.

use crate::error::FkError;
use crate::math::Float;

/// Least squares `rows . eta = rhs` over all three columns; see [`least_squares_in`].
pub fn least_squares<F: Float>(rows: &mut [[F; 3]], rhs: &mut [F]) -> Result<([F; 3], F), FkError> {
    least_squares_in(rows, rhs, 3)
}

/// Least squares `rows . z = rhs` over the first `cols` (1 to 3) columns, by modified
/// Gram-Schmidt with column pivoting on the augmented matrix (Björck): the solution
/// (zero past `cols`) and the norm of the residual, without squaring the conditioning.
/// Columns should be commensurate (scale omega by the robot's size). A column left
/// below the type's [`Float::TOLERANCE`] of the largest is rank deficiency. Overwrites
/// its arguments; allocates nothing.
pub fn least_squares_in<F: Float>(
    rows: &mut [[F; 3]],
    rhs: &mut [F],
    cols: usize,
) -> Result<([F; 3], F), FkError> {
    let cols = cols.clamp(1, 3);
    let col_norm = |rows: &[[F; 3]], j: usize| {
        let mut s = F::ZERO;
        for r in rows.iter() {
            s = s + r[j] * r[j];
        }
        s.sqrt()
    };
    let mut top = F::ZERO;
    for j in 0..cols {
        top = max(top, col_norm(rows, j));
    }
    if !top.is_finite() {
        return Err(FkError::NonFinite("a wheel reading"));
    }
    let tol = F::TOLERANCE * top;
    let mut perm = [0usize, 1, 2];
    let mut r = [[F::ZERO; 3]; 3];
    let mut z = [F::ZERO; 3];
    for step in 0..cols {
        // Pivot: the remaining column with the largest norm.
        let mut pick = step;
        let mut best = col_norm(rows, perm[step]);
        for (c, &p) in perm.iter().enumerate().take(cols).skip(step + 1) {
            let n = col_norm(rows, p);
            if n > best {
                best = n;
                pick = c;
            }
        }
        perm.swap(step, pick);
        // Earlier rows of R refer to columns by position: keep them with their columns.
        for row in r.iter_mut().take(step) {
            row.swap(step, pick);
        }
        if best.partial_cmp(&tol) != Some(core::cmp::Ordering::Greater) {
            return Err(FkError::Singular { rank: step, needed: cols });
        }
        let j = perm[step];
        for row in rows.iter_mut() {
            row[j] = row[j] / best;
        }
        r[step][step] = best;
        for later in step + 1..cols {
            let k = perm[later];
            let mut d = F::ZERO;
            for row in rows.iter() {
                d = d + row[j] * row[k];
            }
            for row in rows.iter_mut() {
                row[k] = row[k] - d * row[j];
            }
            r[step][later] = d;
        }
        let mut d = F::ZERO;
        for (row, b) in rows.iter().zip(rhs.iter()) {
            d = d + row[j] * *b;
        }
        for (row, b) in rows.iter().zip(rhs.iter_mut()) {
            *b = *b - d * row[j];
        }
        z[step] = d;
    }
    // Back substitution in pivoted order.
    let mut y = [F::ZERO; 3];
    for i in (0..cols).rev() {
        let mut s = z[i];
        for k in i + 1..cols {
            s = s - r[i][k] * y[k];
        }
        y[i] = s / r[i][i];
    }
    let mut eta = [F::ZERO; 3];
    for i in 0..cols {
        eta[perm[i]] = y[i];
    }
    Ok((eta, norm(rhs)))
}

/// Euclidean norm; the sum of squares, rescaled by the largest entry only where it
/// overflows (readings near 1e154 and above), so that huge finite values stay finite.
#[inline]
pub fn norm<F: Float>(xs: &[F]) -> F {
    let mut ss = F::ZERO;
    for &x in xs {
        ss = ss + x * x;
    }
    if ss.is_finite() { ss.sqrt() } else { scaled_norm(xs) }
}

#[cold]
fn scaled_norm<F: Float>(xs: &[F]) -> F {
    let top = xs.iter().fold(F::ZERO, |m, x| max(m, x.abs()));
    if !(top.is_finite() && top > F::ZERO) {
        return top;
    }
    let mut ss = F::ZERO;
    for &x in xs {
        let y = x / top;
        ss = ss + y * y;
    }
    top * ss.sqrt()
}

#[inline]
fn max<F: Float>(a: F, b: F) -> F {
    if a > b { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn least_squares_solves_and_measures_the_residual() {
        // rows . (1, -2, 0.5) = rhs exactly for the first four; the fifth is off by 1.
        let eta = [1.0, -2.0, 0.5];
        let mut rows =
            [[0.0, 1.0, 3.0], [2.0, 0.5, 0.0], [1.0, 1.0, 1.0], [0.0, 0.0, 1.0], [0.3, -0.7, 0.2]];
        let mut rhs = [0.0; 5];
        for (b, r) in rhs.iter_mut().zip(rows.iter()) {
            *b = r[0] * eta[0] + r[1] * eta[1] + r[2] * eta[2];
        }
        let (x, res) = least_squares(&mut rows.clone(), &mut rhs.clone()).unwrap();
        for i in 0..3 {
            assert!((x[i] - eta[i]).abs() < 1e-14, "{x:?}");
        }
        assert!(res < 1e-14);
        rhs[4] += 1.0;
        let (_, res) = least_squares(&mut rows, &mut rhs).unwrap();
        // The residual of a least-squares fit is the part of rhs outside the column
        // space: here, with the projection of e5 onto the columns' complement.
        assert!(res > 0.1 && res < 1.0, "{res}");
    }

    #[test]
    fn least_squares_in_two_columns() {
        // Two unknowns, three rows: the normal equations' solution, by hand.
        // A = [[1, 0], [0, 1], [1, 1]], b = (1, 2, 4): A^T A = [[2, 1], [1, 2]],
        // A^T b = (5, 6), z = (4/3, 7/3), residual = |b - A z| = 1/sqrt(3).
        let mut rows = [[1.0, 0.0, 9.0], [0.0, 1.0, 9.0], [1.0, 1.0, 9.0]];
        let mut rhs = [1.0, 2.0, 4.0];
        let (z, res) = least_squares_in(&mut rows, &mut rhs, 2).unwrap();
        assert!((z[0] - 4.0 / 3.0).abs() < 1e-15 && (z[1] - 7.0 / 3.0).abs() < 1e-15);
        assert_eq!(z[2], 0.0);
        assert!((res - 1.0 / 3f64.sqrt()).abs() < 1e-15, "{res}");
    }

    #[test]
    fn least_squares_reports_rank() {
        let mut rows = [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let mut rhs = [1.0, 2.0, 3.0];
        assert_eq!(
            least_squares(&mut rows, &mut rhs),
            Err(FkError::Singular { rank: 2, needed: 3 })
        );
        let mut rows = [[0.0, 0.0, 0.0]];
        assert_eq!(
            least_squares(&mut rows, &mut [1.0]),
            Err(FkError::Singular { rank: 0, needed: 3 })
        );
        let mut rows = [[f64::NAN, 0.0, 0.0]];
        assert!(least_squares(&mut rows, &mut [1.0]).is_err());
    }

    #[test]
    fn norm_stays_finite_for_huge_finite_values() {
        assert_eq!(norm(&[3.0, 4.0]), 5.0);
        assert!((norm(&[3e300, -4e300]) / 5e300 - 1.0).abs() < 1e-15);
        assert_eq!(norm(&[f64::INFINITY, 1.0]), f64::INFINITY);
        assert!(norm(&[f64::NAN, 1.0]).is_nan());
        assert_eq!(norm::<f64>(&[]), 0.0);
    }
}
