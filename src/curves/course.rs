//! The course assignment's curves, on normalized inputs.
//!
//! Lengths are in units of the optimal length Lo, forces in units of F0max and
//! velocities in Lo/s, with **shortening positive** (the assignment's sign).

/// Active force-length knots `(length / Lo, force / F0max)` from the assignment.
/// The curve is linear between knots and zero outside them.
pub const FORCE_LENGTH_KNOTS: [(f64, f64); 5] =
    [(0.5, 0.0), (0.7, 0.8), (0.8, 1.0), (1.0, 1.0), (1.5, 0.0)];

/// Active force-length multiplier at `norm_length` (= Lm/Lo), by linear
/// interpolation through [`FORCE_LENGTH_KNOTS`] (MATLAB's `interp1`); 0 outside them.
#[inline]
pub fn active_force_length(norm_length: f64) -> f64 {
    let (first, last) = (FORCE_LENGTH_KNOTS[0], FORCE_LENGTH_KNOTS[4]);
    if !(norm_length > first.0 && norm_length < last.0) {
        return 0.0;
    }
    // find the bracketing pair and interpolate
    for pair in FORCE_LENGTH_KNOTS.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        if norm_length <= x1 {
            return y0 + (y1 - y0) * (norm_length - x0) / (x1 - x0);
        }
    }
    0.0
}

/// Slope d fL / d(Lm/Lo) of [`active_force_length`] (one-sided at knots: the left segment's).
#[inline]
pub fn active_force_length_slope(norm_length: f64) -> f64 {
    let (first, last) = (FORCE_LENGTH_KNOTS[0], FORCE_LENGTH_KNOTS[4]);
    if !(norm_length > first.0 && norm_length < last.0) {
        return 0.0;
    }
    for pair in FORCE_LENGTH_KNOTS.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        if norm_length <= x1 {
            return (y1 - y0) / (x1 - x0);
        }
    }
    0.0
}

/// Hill's equation solved for the shortening velocity [Lo/s]:
/// `v = b (p0 - p) / (p + a)`, where `p0 = α·fL(L)` is the isometric force at this
/// activation and length and `p` the current force, both in F0max.
/// `a` is in F0max and `b` in Lo/s. A force above `p0` gives a negative (lengthening) velocity.
#[inline]
pub fn hill_shortening_velocity(isometric_force: f64, force: f64, a: f64, b: f64) -> f64 {
    // p + a > 0 for any non-negative force, since a > 0 is validated upstream
    let denominator = crate::math::larger(f64::MIN_POSITIVE, force + a);
    b * (isometric_force - force) / denominator
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knots_are_exact() {
        for (x, y) in FORCE_LENGTH_KNOTS {
            assert_eq!(active_force_length(x), y);
        }
        assert_eq!(active_force_length(0.75), 0.9);
        assert_eq!(active_force_length(0.4), 0.0);
        assert_eq!(active_force_length(1.6), 0.0);
    }

    #[test]
    fn hill_velocity_limits() {
        // isometric: no velocity; unloaded: v_max = b p0 / a
        assert_eq!(hill_shortening_velocity(1.0, 1.0, 0.25, 2.0), 0.0);
        assert_eq!(hill_shortening_velocity(1.0, 0.0, 0.25, 2.0), 8.0);
    }
}
