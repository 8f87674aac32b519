//! Central differences: the Jacobian of a (possibly fallible) map at a point, and the
//! derivative of a matrix-valued function along a direction. One rule behind all of
//! them (`with_steps`); the step is what differs.

use nalgebra::{SMatrix, SVector};

/// `∂f/∂x` at `x` by central differences with step `h` in every coordinate:
/// column `j` is `(f(x + h e_j) − f(x − h e_j))/(2h)`, truncation `h²/6·f‴`.
/// The first error `f` returns is passed on.
pub fn central_jacobian<const M: usize, const N: usize, E>(
    f: impl Fn(&SVector<f64, N>) -> Result<SVector<f64, M>, E>,
    x: &SVector<f64, N>,
    h: f64,
) -> Result<SMatrix<f64, M, N>, E> {
    with_steps(f, x, |_| h, Divisor::TwiceStep)
}

/// [`central_jacobian`] with a step relative to each coordinate, `h_j = h(1 + |x_j|)`: for
/// states whose components differ by orders of magnitude (mm positions, 400 rad/s rates).
pub fn central_jacobian_rel<const M: usize, const N: usize, E>(
    f: impl Fn(&SVector<f64, N>) -> Result<SVector<f64, M>, E>,
    x: &SVector<f64, N>,
    h: f64,
) -> Result<SMatrix<f64, M, N>, E> {
    with_steps(f, x, |xj| h * (1.0 + xj.abs()), Divisor::TwiceStep)
}

/// [`central_jacobian`] with the step that balances truncation against round-off,
/// `h_j = ε^{1/3}·max(1, |x_j|)`: both errors are then about `ε^{2/3} ≈ 4e-11` relative.
/// The default Jacobian of a [`super::field::VectorField`].
pub fn central_jacobian_balanced<const M: usize, const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, M>,
    x: &SVector<f64, N>,
) -> SMatrix<f64, M, N> {
    central_jacobian_balanced_times(f, x, 1.0)
}

/// [`central_jacobian_balanced`] with every step multiplied by `factor` (> 0): the same
/// Jacobian again at another step, whose difference from the first estimates the error
/// (truncation grows as `factor²`; a noisy `f`'s noise/h shrinks as `1/factor`).
pub fn central_jacobian_balanced_times<const M: usize, const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, M>,
    x: &SVector<f64, N>,
    factor: f64,
) -> SMatrix<f64, M, N> {
    let base = factor * f64::EPSILON.cbrt();
    let steps = with_steps(
        |y| Ok::<_, std::convert::Infallible>(f(y)),
        x,
        |xj| base * xj.abs().max(1.0),
        Divisor::Representable,
    );
    match steps {
        Ok(j) => j,
        Err(never) => match never {},
    }
}

/// What a column is divided by: `2h`, or the representable step `(x + h) − (x − h)`
/// (exact in the numerator's arguments, so it removes the step's own rounding).
#[derive(Clone, Copy)]
enum Divisor {
    TwiceStep,
    Representable,
}

/// The one central-difference rule: column `j` is `(f(x + h_j e_j) − f(x − h_j e_j))/d_j`.
fn with_steps<const M: usize, const N: usize, E>(
    f: impl Fn(&SVector<f64, N>) -> Result<SVector<f64, M>, E>,
    x: &SVector<f64, N>,
    step: impl Fn(f64) -> f64,
    divisor: Divisor,
) -> Result<SMatrix<f64, M, N>, E> {
    let mut j = SMatrix::<f64, M, N>::zeros();
    for c in 0..N {
        let h = step(x[c]);
        let (mut xp, mut xm) = (*x, *x);
        xp[c] += h;
        xm[c] -= h;
        let d = match divisor {
            Divisor::TwiceStep => 2.0 * h,
            Divisor::Representable => xp[c] - xm[c],
        };
        j.set_column(c, &((f(&xp)? - f(&xm)?) / d));
    }
    Ok(j)
}

/// [`central_jacobian`] of an infallible map.
pub fn central_jacobian_of<const M: usize, const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, M>,
    x: &SVector<f64, N>,
    h: f64,
) -> SMatrix<f64, M, N> {
    match central_jacobian(|y| Ok::<_, std::convert::Infallible>(f(y)), x, h) {
        Ok(j) => j,
        Err(never) => match never {},
    }
}

/// `d/dh F(h)` at 0 by the central difference `(F(h) − F(−h))/(2h)`, for any value
/// that subtracts and scales (a vector, a matrix): a directional derivative when
/// `F(h) = G(x + h·d)`. Truncation `h²/6·F‴`, round-off `ε‖F‖/h`.
pub fn central_derivative<T>(f: impl Fn(f64) -> T, h: f64) -> T
where
    T: std::ops::Sub<Output = T> + std::ops::Div<f64, Output = T>,
{
    (f(h) - f(-h)) / (2.0 * h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn jacobian_of_a_quadratic_is_exact_to_round_off() {
        // f(x, y) = (x², xy): J = [[2x, 0], [y, x]]; central differences are exact on quadratics.
        let f = |v: &Vector2<f64>| Vector2::new(v[0] * v[0], v[0] * v[1]);
        let j = central_jacobian_of(f, &Vector2::new(1.5, -2.0), 1e-3);
        let want = nalgebra::Matrix2::new(3.0, 0.0, -2.0, 1.5);
        assert!((j - want).amax() < 1e-12, "{j}");
        let e = central_jacobian(
            |_: &Vector2<f64>| Err::<Vector2<f64>, _>("fails"),
            &Vector2::zeros(),
            1e-3,
        );
        assert_eq!(e.unwrap_err(), "fails");
    }
}
