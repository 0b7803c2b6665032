//! C2-continuous curves made of quintic Bézier segments, as OpenSim's
//! `SmoothSegmentedFunction` and `SegmentedQuinticBezierToolkit` build them.
//!
//! Each segment is a planar quintic Bézier curve `(x(u), y(u))`, `u ∈ [0, 1]`, whose six
//! control points come from [`corner_control_points`]: the two end points, each with its
//! interior control point repeated twice, which makes d²y/dx² vanish at both ends of every
//! segment. Consecutive segments share end points and end slopes, so the joined curve is C2.
//! Outside its domain the curve continues as the straight line through its end point with
//! its end slope (again C2, since the curvature at the end is zero).
//!
//! Evaluation at `x` finds the segment from its x knots and solves `x(u) = x` for `u`, then
//! evaluates `y(u)` and its derivatives. Each half of a segment is handled in the parameter
//! measured from its own end (`u` from the left knot, `1 − u` from the right one), in power
//! form about that end, where the power form is well conditioned; the coefficients come from
//! the control points by exact algebra. The solve starts from an estimate of the exact inverse:
//! on each eighth of `u`, the quintic Hermite interpolant of the parameter as a function of x
//! between the piece's ends (value, slope `1/x'` and second derivative `−x''/x'³` there;
//! nothing fitted). One step of Householder's fourth-order method (Halley's with a
//! third-derivative term) from there is exact to ~1e-17 in the parameter. A step larger than
//! the piece's error bound allows, or a NaN, gets a second step or falls back to Halley's
//! method safeguarded by bisection. The polynomials are evaluated by Estrin's scheme. Nothing
//! is allocated at evaluation.

/// Maps OpenSim's user curviness in `[0, 1]` to the control-point fraction `0.1 + 0.8·curviness`
/// (`SmoothSegmentedFunctionFactory::scaleCurviness`).
pub fn scale_curviness(curviness: f64) -> f64 {
    0.1 + 0.8 * curviness
}

/// The control points of one C-shaped ("corner") quintic Bézier segment from `(x0, y0)` with
/// slope `dydx0` to `(x1, y1)` with slope `dydx1` (OpenSim's
/// `SegmentedQuinticBezierToolkit::calcQuinticBezierCornerControlPoints`).
///
/// The two tangent lines meet at a corner point `C` (at the midpoint in x when the slopes differ
/// by less than √ε). The interior control points lie the fraction `c` (a scaled curviness, see
/// [`scale_curviness`]) of the way from each end towards `C`, each used twice. `c ∈ [0, 1]`;
/// OpenSim additionally requires the corner to be C-shaped (`C` closer to each end than the ends
/// are to each other). Returns `(x control points, y control points)`.
pub fn corner_control_points(
    x0: f64,
    y0: f64,
    dydx0: f64,
    x1: f64,
    y1: f64,
    dydx1: f64,
    c: f64,
) -> ([f64; 6], [f64; 6]) {
    // intersection of the two tangent lines
    let root_eps = f64::EPSILON.sqrt();
    let x_c = if (dydx0 - dydx1).abs() > root_eps {
        (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1)
    } else {
        0.5 * (x1 + x0)
    };
    let y_c = (x_c - x1) * dydx1 + y1;

    // interior points: a fraction c of the way towards the corner, each repeated
    let x0_mid = x0 + c * (x_c - x0);
    let y0_mid = y0 + c * (y_c - y0);
    let x1_mid = x1 + c * (x_c - x1);
    let y1_mid = y1 + c * (y_c - y1);
    (
        [x0, x0_mid, x0_mid, x1_mid, x1_mid, x1],
        [y0, y0_mid, y0_mid, y1_mid, y1_mid, y1],
    )
}

/// Power-basis coefficients `a[k]` (of `u^k`) of the quintic Bézier polynomial with control
/// values `p`: `a_k = C(5,k) Σ_{i≤k} (-1)^{k-i} C(k,i) p_i`.
fn bernstein_to_power(p: &[f64; 6]) -> [f64; 6] {
    [
        p[0],
        5.0 * (p[1] - p[0]),
        10.0 * (p[2] - 2.0 * p[1] + p[0]),
        10.0 * (p[3] - 3.0 * p[2] + 3.0 * p[1] - p[0]),
        5.0 * (p[4] - 4.0 * p[3] + 6.0 * p[2] - 4.0 * p[1] + p[0]),
        p[5] - 5.0 * p[4] + 10.0 * p[3] - 10.0 * p[2] + 5.0 * p[1] - p[0],
    ]
}

/// `p(u)` of a polynomial in power form (coefficient of `u^k` at index `k`), by Horner's scheme.
#[inline(always)]
fn horner<const N: usize>(a: &[f64; N], u: f64) -> f64 {
    let mut p = a[N - 1];
    for k in (0..N - 1).rev() {
        p = p * u + a[k];
    }
    p
}

/// A quintic `p(u)` in power form with the polynomials of its Taylor coefficients at u,
/// `p'(u)`, `p''(u)/2` and `p'''(u)/6`, each with its own coefficients so that they evaluate as
/// independent short dependency chains (Estrin's scheme; the compiler shares u² and u⁴).
#[derive(Clone, Copy, Debug)]
struct Quintic {
    p: [f64; 6],
    d1: [f64; 5],
    /// ½·p''
    h2: [f64; 4],
    /// ⅙·p'''
    t3: [f64; 3],
}

impl Quintic {
    fn new(p: [f64; 6]) -> Self {
        Quintic {
            p,
            d1: [p[1], 2.0 * p[2], 3.0 * p[3], 4.0 * p[4], 5.0 * p[5]],
            h2: [p[2], 3.0 * p[3], 6.0 * p[4], 10.0 * p[5]],
            t3: [p[3], 4.0 * p[4], 10.0 * p[5]],
        }
    }

    #[inline(always)]
    fn value(&self, u: f64) -> f64 {
        let a = &self.p;
        let u2 = u * u;
        ((a[0] + a[1] * u) + u2 * (a[2] + a[3] * u)) + (u2 * u2) * (a[4] + a[5] * u)
    }

    /// `c − (p(u) − p(0))`.
    #[inline(always)]
    fn residual(&self, c: f64, u: f64) -> f64 {
        let a = &self.p;
        let u2 = u * u;
        ((c - a[1] * u) - u2 * (a[2] + a[3] * u)) - (u2 * u2) * (a[4] + a[5] * u)
    }

    #[inline(always)]
    fn slope(&self, u: f64) -> f64 {
        let a = &self.d1;
        let u2 = u * u;
        ((a[0] + a[1] * u) + u2 * (a[2] + a[3] * u)) + (u2 * u2) * a[4]
    }

    /// ½·p''(u)
    #[inline(always)]
    fn half_curvature(&self, u: f64) -> f64 {
        let a = &self.h2;
        (a[0] + a[1] * u) + (u * u) * (a[2] + a[3] * u)
    }

    #[inline(always)]
    fn curvature(&self, u: f64) -> f64 {
        2.0 * self.half_curvature(u)
    }

    /// ⅙·p'''(u)
    #[inline(always)]
    fn third_taylor(&self, u: f64) -> f64 {
        let a = &self.t3;
        (a[0] + a[1] * u) + (u * u) * a[2]
    }

    /// p''''(u)/24
    fn fourth_taylor(&self, u: f64) -> f64 {
        self.p[4] + 5.0 * self.p[5] * u
    }
}

/// Pieces (equal intervals of u) of each segment's initial estimate of its parameter; the
/// first half are solved on the segment's left side, the second half on its right side.
const PIECES: usize = 8;
/// Their width in u.
const PIECE_U: f64 = 1.0 / PIECES as f64;
/// Bound on the error in the parameter that the one-step solve may leave (about the rounding
/// of x(t) itself).
const STEP_ERROR_TOL: f64 = 1e-15;
/// Largest one-step correction ever accepted.
const MAX_STEP: f64 = 1e-3;
/// Stop the safeguarded iteration once a Halley step is this small: the error after it is then
/// of order K·step³ (K = |x''²/(4x'²) − x'''/(6x')| ≤ ~10 for these segments).
const STEP_TOL: f64 = 1e-6;
/// Stop bisecting once the bracket on the parameter is this narrow.
const BRACKET_TOL: f64 = 1e-15;
/// Iteration cap; bisection alone needs about 50 halvings of [0, 1].
const MAX_ITER: usize = 100;

/// One side of a segment: its x and y in the parameter measured from one end, `t = u` from
/// the left knot or `t = 1 − u` from the right one, with x measured from that end towards the
/// other, `X(t) = x − x_lo` or `x_hi − x` (so X(0) = 0 and X increases). A side serves the
/// half of the segment at its end, `t ≤ ½`, where the power form is well conditioned (its
/// terms shrink like t^k and round to a few ulps of the half's width).
#[derive(Clone, Copy, Debug)]
struct Side {
    /// the end the side is measured from (x_lo or x_hi)
    x_end: f64,
    /// dx/dX: 1 on the left side, −1 on the right
    dir: f64,
    /// X(t), in power form with its Taylor polynomials (X(0) = 0)
    x: Quintic,
    /// y(t)
    y: Quintic,
    /// coefficients of ∫_0^t y·X' dt (degree 10, no constant term): ∫ y dx from the end to x(t),
    /// in the direction of X
    ci: [f64; 11],
    /// ∫ y dx from x_lo to the side's end (0 on the left, the segment's integral on the right)
    integral_base: f64,
}

impl Side {
    /// The side with control points `px`, `py` ordered from its end, whose x grows (dir 1) or
    /// falls (dir −1) away from it.
    fn new(px: [f64; 6], py: [f64; 6], dir: f64) -> Self {
        let x_end = px[0];
        let x = Quintic::new(bernstein_to_power(&px.map(|p| dir * (p - x_end))));
        let y = Quintic::new(bernstein_to_power(&py));
        // integrand y(t)·X'(t): degree 5 × degree 4 = degree 9
        let mut prod = [0.0; 10];
        for i in 0..6 {
            for j in 0..5 {
                prod[i + j] += y.p[i] * x.d1[j];
            }
        }
        let mut ci = [0.0; 11];
        for m in 0..10 {
            ci[m + 1] = prod[m] / (m + 1) as f64;
        }
        Side {
            x_end,
            dir,
            x,
            y,
            ci,
            integral_base: 0.0,
        }
    }

    /// ∫_0^t y·X' dt.
    #[inline]
    fn integral_to(&self, t: f64) -> f64 {
        horner(&self.ci, t)
    }

    /// X for absolute x.
    #[inline(always)]
    fn local_x(&self, x: f64) -> f64 {
        self.dir * (x - self.x_end)
    }
}

/// One piece of a segment's initial estimate of the parameter t of its side, between
/// absolute `x0` and the next piece: the quintic Hermite interpolant of the exact inverse t(x)
/// between the piece's ends (its value, slope and second derivative there, from X'(t) and
/// X''(t)), as a quintic in `d = x − x0`. Nothing is fitted.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct Piece {
    /// x at the piece's left end (absolute)
    x0: f64,
    /// t ≈ Σ c[k]·d^k
    c: [f64; 6],
    /// largest correction of the estimate that [`Segment::solve_on`] accepts from its one
    /// step; 0 where X' is not safely positive
    max_step: f64,
}

/// X's Taylor coefficients f_k = X⁽ᵏ⁾(t)/k! (k = 1…4) at one parameter value.
#[derive(Clone, Copy, Debug)]
struct Taylor {
    f: [f64; 4],
}

impl Taylor {
    fn at(x: &Quintic, t: f64) -> Self {
        Taylor {
            f: [
                x.slope(t),
                x.half_curvature(t),
                x.third_taylor(t),
                x.fourth_taylor(t),
            ],
        }
    }
}

impl Piece {
    /// The piece of `side` from absolute `x0` (at parameter `t0`) to `x1` (at `t1`), with X's
    /// Taylor coefficients at t0, at the middle ½(t0 + t1) and at t1.
    fn new(side: &Side, x0: f64, x1: f64, t0: f64, t1: f64, at: [&Taylor; 3]) -> Self {
        let width = x1 - x0;
        let span = (t1 - t0).abs();
        // the normalized inverse s(τ) = (t − t0)/(t1 − t0), τ = (x − x0)/width, at an end:
        // with dt/dx = dir/X' and d²t/dx² = −X''/X'³, ds/dτ = width/(span·X') and
        // d²s/dτ² = −dir·width²·X''/(span·X'³); an end where X' (nearly) vanishes (a
        // degenerate segment) gets the secant's slope and no curvature
        let ends = |n: &Taylor| -> (f64, f64) {
            let dxdt = n.f[0];
            if width > 0.0 && dxdt > 1e-3 * width / span {
                let m = width / (span * dxdt);
                (
                    m,
                    -side.dir * m * m * m * span * span * (2.0 * n.f[1]) / width,
                )
            } else {
                (1.0, 0.0)
            }
        };
        let (m0, q0) = ends(at[0]);
        let (m1, q1) = ends(at[2]);
        // s(τ) with s(0) = 0, s(1) = 1, s'(0, 1) = m0, m1, s''(0, 1) = q0, q1
        let s = [
            0.0,
            m0,
            0.5 * q0,
            10.0 - 6.0 * m0 - 4.0 * m1 - 1.5 * q0 + 0.5 * q1,
            -15.0 + 8.0 * m0 + 7.0 * m1 + 1.5 * q0 - q1,
            6.0 - 3.0 * m0 - 3.0 * m1 - 0.5 * q0 + 0.5 * q1,
        ];
        // t = t0 + (t1 − t0)·s(d/width)
        let inv_width = if width > 0.0 { 1.0 / width } else { 0.0 };
        let mut c = [t0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let mut scale = t1 - t0;
        for k in 1..6 {
            scale *= inv_width;
            c[k] = s[k] * scale;
        }

        // The step of `Segment::solve_on` from an estimate off by e leaves the error
        // (c4 − 2c2·c3 + c2³)·e⁴ + 4(c5 − 2c2·c4 − c3² + 3c2²·c3 − c2⁴)·e⁵ + …, c_k = f_k/f1
        // with f_k = X⁽ᵏ⁾(t)/k!. Bound the two coefficients term by term at the piece's ends
        // and middle, times 4 for their variation in between (K4, K5), and accept a step
        // e ≤ MAX_STEP while (K4 + MAX_STEP·K5)·e⁴ ≤ STEP_ERROR_TOL. (Only IEEE-exact
        // operations here, so the bound is the same on every platform.)
        let mut k4: f64 = 0.0;
        let mut k5: f64 = 0.0;
        let mut positive = true;
        for n in at {
            let [f1, f2, f3, f4] = n.f;
            // (negated so that a NaN slope also counts as not positive)
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            let flat = !(f1 > 1e-3 * width / span);
            if flat {
                positive = false;
                break;
            }
            let r = 1.0 / f1;
            let (c2, c3) = ((f2 * r).abs(), (f3 * r).abs());
            let (c4, c5) = ((f4 * r).abs(), (side.x.p[5] * r).abs());
            k4 = k4.max(c4 + 2.0 * c2 * c3 + c2 * c2 * c2);
            k5 = k5
                .max(4.0 * (c5 + 2.0 * c2 * c4 + c3 * c3 + 3.0 * c2 * c2 * c3 + c2 * c2 * c2 * c2));
        }
        let k = 4.0 * (k4 + MAX_STEP * k5);
        let max_step = if !positive {
            0.0
        } else if k > 0.0 {
            (STEP_ERROR_TOL / k).sqrt().sqrt().min(MAX_STEP)
        } else {
            MAX_STEP
        };
        Piece { x0, c, max_step }
    }

    /// The estimate of t at absolute `x` in the piece.
    #[inline(always)]
    fn estimate(&self, x: f64) -> f64 {
        let c = &self.c;
        let d = x - self.x0;
        let d2 = d * d;
        ((c[0] + c[1] * d) + d2 * (c[2] + c[3] * d)) + (d2 * d2) * (c[4] + c[5] * d)
    }
}

#[derive(Clone, Copy, Debug)]
struct Segment {
    /// the initial estimate of the parameter, on each eighth of u
    pieces: [Piece; PIECES],
    /// x where the pieces meet (at u = ⅛, ¼, …, ⅞; absolute)
    x_split: [f64; PIECES - 1],
    /// the segment from its left end (u ≤ ½) and from its right end (u ≥ ½)
    sides: [Side; 2],
    /// x at u = 0 and u = 1
    x_lo: f64,
    x_hi: f64,
    /// ∫ y dx over the segment
    integral: f64,
    /// ∫ y dx from the curve's left end to x_lo
    cum_integral: f64,
}

impl Segment {
    fn new(px: &[f64; 6], py: &[f64; 6]) -> Self {
        let rev = |p: &[f64; 6]| [p[5], p[4], p[3], p[2], p[1], p[0]];
        let left = Side::new(*px, *py, 1.0);
        let mut right = Side::new(rev(px), rev(py), -1.0);
        let integral = left.integral_to(0.5) + right.integral_to(0.5);
        right.integral_base = integral;
        let sides = [left, right];

        // the pieces' ends, each from the side it belongs to (the middle from the left)
        let half = PIECES / 2;
        let node = |k: usize| -> f64 {
            let u = k as f64 * PIECE_U;
            if k <= half {
                px[0] + left.x.value(u)
            } else {
                px[5] - right.x.value(1.0 - u)
            }
        };
        // each piece's parameter range on its side, and X's Taylor coefficients at the
        // pieces' ends (shared by neighbours on the same side) and middles
        let side_of = |k: usize| &sides[k / half];
        let param = |k: usize, j: usize| {
            let u = j as f64 * PIECE_U;
            if k < half {
                u
            } else {
                1.0 - u
            }
        };
        let ends: [Taylor; PIECES + 2] = std::array::from_fn(|j| {
            // left side at nodes 0..=half, right side at nodes half..=PIECES
            let k = if j <= half { 0 } else { PIECES - 1 };
            let node = if j <= half { j } else { j - 1 };
            Taylor::at(&side_of(k).x, param(k, node))
        });
        let end_at = |k: usize, node: usize| &ends[if k < half { node } else { node + 1 }];
        let pieces: [Piece; PIECES] = std::array::from_fn(|k| {
            let (t0, t1) = (param(k, k), param(k, k + 1));
            let side = side_of(k);
            let middle = Taylor::at(&side.x, 0.5 * (t0 + t1));
            let at = [end_at(k, k), &middle, end_at(k, k + 1)];
            Piece::new(side, node(k), node(k + 1), t0, t1, at)
        });
        let x_split: [f64; PIECES - 1] = std::array::from_fn(|k| pieces[k + 1].x0);

        Segment {
            pieces,
            x_split,
            sides,
            x_lo: px[0],
            x_hi: px[5],
            integral,
            cum_integral: 0.0,
        }
    }

    /// y at u = 1.
    #[inline(always)]
    fn y_hi(&self) -> f64 {
        self.sides[1].y.p[0]
    }

    /// The pieces' estimate of the parameter u of absolute x (within the knots), without the
    /// correcting step of [`Segment::solve_on`].
    fn estimate_u(&self, x: f64) -> f64 {
        let k = self.x_split.iter().take_while(|&&split| x > split).count();
        let t = self.pieces[k].estimate(x);
        if k < PIECES / 2 {
            t
        } else {
            1.0 - t
        }
    }

    /// Solves x(t) = x on the side of piece `k` (in the piece; x absolute) from the piece's
    /// estimate (error ≲ 2e-5 on these segments) by one step of [`Side::householder_step`]. The
    /// step is accepted while it is no larger than the piece's `max_step`, below which its
    /// error bound is under [`STEP_ERROR_TOL`]; a larger step or NaN (a poor estimate, a
    /// vanishing X') hands over to [`Side::solve_slow`].
    #[inline(always)]
    fn solve_on(&self, k: usize, x: f64) -> (&Side, f64) {
        let piece = &self.pieces[k];
        let side = &self.sides[k / (PIECES / 2)];
        let t0 = piece.estimate(x);
        let local = side.local_x(x);
        let step = side.householder_step(local, t0);
        // (NaN fails the comparison and falls through)
        if step.abs() <= piece.max_step {
            (side, t0 + step)
        } else {
            (side, side.solve_slow(local, t0, step, piece.max_step))
        }
    }

    /// The side serving absolute x (within this segment's knots) and x's parameter on it,
    /// from the piece holding x (binary search of the splits). Written as branches rather than
    /// as an index so that the piece's data need not wait for the comparisons.
    #[inline(always)]
    fn solve(&self, x: f64) -> (&Side, f64) {
        let s = &self.x_split;
        let at = |k: usize| self.solve_on(k, x);
        if x <= s[3] {
            if x <= s[1] {
                if x <= s[0] {
                    at(0)
                } else {
                    at(1)
                }
            } else if x <= s[2] {
                at(2)
            } else {
                at(3)
            }
        } else if x <= s[5] {
            if x <= s[4] {
                at(4)
            } else {
                at(5)
            }
        } else if x <= s[6] {
            at(6)
        } else {
            at(7)
        }
    }
}

impl Side {
    /// One step of Householder's fourth-order method for X(t) = `x` from t: with g = x − X(t)
    /// and the Taylor coefficients f_k = X⁽ᵏ⁾(t)/k!, the step g·D2/D3, D2 = f1² + g·f2,
    /// D3 = f1³ + 2g·f1·f2 + g²·f3 (to the root of the Padé approximant of X(t + δ) − x). From
    /// a t off by e it leaves an error of order e⁴ (see [`Piece::new`]).
    #[inline(always)]
    fn householder_step(&self, x: f64, t: f64) -> f64 {
        let g = self.x.residual(x, t);
        let f1 = self.x.slope(t);
        let f2 = self.x.half_curvature(t);
        let f3 = self.x.third_taylor(t);
        let gf2 = g * f2;
        let d2 = f1 * f1 + gf2;
        let d3 = f1 * (d2 + gf2) + (g * g) * f3;
        g * d2 / d3
    }

    /// The solve when the first step from the estimate `t` was `step`, too large for the
    /// piece's `max_step` (or NaN): a second step from there if the first was moderate, and
    /// accepted on the same terms; otherwise the safeguarded iteration.
    #[cold]
    #[inline(never)]
    fn solve_slow(&self, x: f64, t: f64, step: f64, max_step: f64) -> f64 {
        if step.abs() <= MAX_STEP {
            let t1 = t + step;
            let step1 = self.householder_step(x, t1);
            if step1.abs() <= max_step {
                return t1 + step1;
            }
        }
        self.solve_safeguarded(x, t)
    }

    /// Halley's method for X(t) = `x` inside a shrinking bracket, bisecting whenever a step
    /// would leave it, from the estimate `t`.
    #[inline(never)]
    fn solve_safeguarded(&self, x: f64, t: f64) -> f64 {
        let mut t = if (0.0..=1.0).contains(&t) { t } else { 0.5 };
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..MAX_ITER {
            let f = self.x.value(t) - x;
            let d1 = self.x.slope(t);
            let d2 = self.x.curvature(t);
            if f == 0.0 {
                return t;
            }
            // X(t) increases with t, so the sign of f tells which side the root is on
            if f < 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            // Halley: dt = −f·X' / (X'² − ½·f·X''), Newton's −f/X' if that denominator fails
            let den = d1 * d1 - 0.5 * f * d2;
            let next = if den > 0.0 {
                t - f * d1 / den
            } else if d1 > 0.0 {
                t - f / d1
            } else {
                f64::NAN
            };
            // (a converged step may round onto the bracket end it started from)
            if next >= lo && next <= hi {
                let step = next - t;
                t = next;
                if step.abs() <= STEP_TOL {
                    break;
                }
            } else {
                t = 0.5 * (lo + hi);
                if hi - lo <= BRACKET_TOL {
                    break;
                }
            }
        }
        t
    }
}

/// What [`QuinticBezierCurve::solve_affine_warm`] carries from one solve to the next.
#[derive(Clone, Copy, Debug, Default)]
pub struct AffineWarmStart {
    /// 1 + the segment of the last root (0: none yet)
    segment: usize,
    /// the last root's x: the start when the root moves to another segment
    root_x: f64,
    /// the last point on `segment` where a step was taken: its parameter, x and y there and the
    /// Taylor coefficients of x(u) and y(u) (valid when `has_taylor`)
    u: f64,
    x: f64,
    y: f64,
    xt: [f64; 3],
    yt: [f64; 3],
    has_taylor: bool,
}

impl AffineWarmStart {
    /// A start from a guess of the root's x alone.
    pub fn from_guess(x: f64) -> Self {
        AffineWarmStart { root_x: x, ..Default::default() }
    }
}

/// A C2 curve made of quintic Bézier segments, linearly extrapolated outside its domain.
#[derive(Clone, Debug)]
pub struct QuinticBezierCurve {
    segments: Vec<Segment>,
    x_left: f64,
    x_right: f64,
    y_left: f64,
    y_right: f64,
    slope_left: f64,
    slope_right: f64,
    total_integral: f64,
}

impl QuinticBezierCurve {
    /// Builds a curve from the control points of its segments, ordered left to right, and the
    /// slopes used to extrapolate beyond the first and last end points.
    ///
    /// Conditions: at least one segment; each segment's x(u) increasing in u (true for every
    /// corner segment of [`corner_control_points`] with `c ∈ [0, 1]` and a C-shaped corner);
    /// each segment starting where the previous one ends. As in OpenSim, the extrapolation
    /// slopes are given rather than recomputed from the control points (they agree).
    pub fn from_segments(
        ctrl_x: &[[f64; 6]],
        ctrl_y: &[[f64; 6]],
        slope_left: f64,
        slope_right: f64,
    ) -> Self {
        let n = ctrl_x.len().min(ctrl_y.len());
        assert!(n > 0, "a QuinticBezierCurve needs at least one segment");
        let mut segments: Vec<Segment> = (0..n)
            .map(|i| Segment::new(&ctrl_x[i], &ctrl_y[i]))
            .collect();
        // cumulative integrals at each segment's left knot
        let mut cum = 0.0;
        for s in segments.iter_mut() {
            s.cum_integral = cum;
            cum += s.integral;
        }
        QuinticBezierCurve {
            x_left: ctrl_x[0][0],
            x_right: ctrl_x[n - 1][5],
            y_left: ctrl_y[0][0],
            y_right: ctrl_y[n - 1][5],
            slope_left,
            slope_right,
            total_integral: cum,
            segments,
        }
    }

    /// Builds a curve through `points` = `(x, y, dy/dx)` with one corner segment between each
    /// consecutive pair; `curviness[i]` is the scaled curviness `c` of segment `i`.
    pub fn from_corners(points: &[(f64, f64, f64)], curviness: &[f64]) -> Self {
        let n = points.len().saturating_sub(1).min(curviness.len());
        let mut cx = Vec::with_capacity(n);
        let mut cy = Vec::with_capacity(n);
        for i in 0..n {
            let (x0, y0, d0) = points[i];
            let (x1, y1, d1) = points[i + 1];
            let (px, py) = corner_control_points(x0, y0, d0, x1, y1, d1, curviness[i]);
            cx.push(px);
            cy.push(py);
        }
        Self::from_segments(&cx, &cy, points[0].2, points[n].2)
    }

    /// The segment holding `x` (in the domain), the side of it serving x and x's parameter
    /// on that side.
    #[inline(always)]
    fn locate(&self, x: f64) -> (&Segment, &Side, f64) {
        // (x is in the domain: the last segment takes whatever lies beyond the others)
        let (last, rest) = self.segments.split_last().expect("at least one segment");
        let s = rest.iter().find(|s| x <= s.x_hi).unwrap_or(last);
        let (side, t) = s.solve(x);
        (s, side, t)
    }

    #[inline]
    fn in_domain(&self, x: f64) -> bool {
        x >= self.x_left && x <= self.x_right
    }

    /// The curve's value at `x`.
    #[inline]
    pub fn value(&self, x: f64) -> f64 {
        if self.in_domain(x) {
            let (_, side, t) = self.locate(x);
            side.y.value(t)
        } else if x < self.x_left {
            self.y_left + self.slope_left * (x - self.x_left)
        } else {
            self.y_right + self.slope_right * (x - self.x_right)
        }
    }

    /// dy/dx at `x`.
    #[inline]
    pub fn derivative(&self, x: f64) -> f64 {
        self.value_and_derivative(x).1
    }

    /// `(y, dy/dx)` at `x` from one solve for u.
    #[inline]
    pub fn value_and_derivative(&self, x: f64) -> (f64, f64) {
        if self.in_domain(x) {
            let (_, side, t) = self.locate(x);
            let dxdt = side.x.slope(t);
            let y = side.y.value(t);
            let dydt = side.dir * side.y.slope(t);
            // X'(t) > 0 on increasing segments; a degenerate zero gives a flat slope
            let dydx = if dxdt != 0.0 { dydt / dxdt } else { 0.0 };
            (y, dydx)
        } else if x < self.x_left {
            (
                self.y_left + self.slope_left * (x - self.x_left),
                self.slope_left,
            )
        } else {
            (
                self.y_right + self.slope_right * (x - self.x_right),
                self.slope_right,
            )
        }
    }

    /// d²y/dx² at `x` (zero where the curve is extrapolated).
    pub fn second_derivative(&self, x: f64) -> f64 {
        self.value_and_derivatives(x).2
    }

    /// `(y, dy/dx, d²y/dx²)` at `x` from one solve for u.
    pub fn value_and_derivatives(&self, x: f64) -> (f64, f64, f64) {
        if self.in_domain(x) {
            let (_, side, t) = self.locate(x);
            let (dx, ddx) = (side.x.slope(t), side.x.curvature(t));
            let (y, dy, ddy) = (side.y.value(t), side.y.slope(t), side.y.curvature(t));
            if dx != 0.0 {
                let inv = 1.0 / dx;
                // dy/dx = dir·y'/X' and d²y/dx² = (y'' X' − y' X'') / X'³ (with ' = d/dt;
                // x = x_end + dir·X, dir = ±1)
                (
                    y,
                    (side.dir * dy) * inv,
                    (ddy * dx - dy * ddx) * inv * inv * inv,
                )
            } else {
                (y, 0.0, 0.0)
            }
        } else {
            let (y, d) = self.value_and_derivative(x);
            (y, d, 0.0)
        }
    }

    /// ∫ y dx from the left end of the domain to `x` (negative for `x` left of the domain),
    /// exact up to rounding: on each segment it is a degree-10 polynomial in u; outside the
    /// domain it is the integral of the linear extrapolation.
    pub fn integral(&self, x: f64) -> f64 {
        if self.in_domain(x) {
            let (s, side, t) = self.locate(x);
            s.cum_integral + (side.integral_base + side.dir * side.integral_to(t))
        } else if x < self.x_left {
            let d = x - self.x_left;
            d * (self.y_left + 0.5 * self.slope_left * d)
        } else {
            let d = x - self.x_right;
            self.total_integral + d * (self.y_right + 0.5 * self.slope_right * d)
        }
    }

    /// Solves `a·y(x) + b·x = c` for x, where `a ≥ 0`, `b > 0` and y does not fall with x, so
    /// that the left side rises strictly with x and the root is unique. Returns
    /// `(x, y(x), iterations)`, the first iterate with `|a·y + b·x − c| ≤ tolerance` (or the
    /// root to a bracket on the parameter as narrow as rounding allows). `guess` (an x) starts
    /// the iteration when it lies on the root's segment; see [`Self::solve_affine_warm`].
    pub fn solve_affine(&self, a: f64, b: f64, c: f64, guess: f64, tolerance: f64) -> (f64, f64, u32) {
        self.solve_affine_warm(a, b, c, &mut AffineWarmStart::from_guess(guess), tolerance)
    }

    /// [`Self::solve_affine`] for a sequence of nearby equations (the damped fiber velocity at
    /// successive right-hand-side evaluations), each started from what the last one left in
    /// `warm`.
    ///
    /// Newton's method on x would need a solve of x(u) = x for the Bézier parameter u at every
    /// iterate; instead the equation is solved in u itself. The segment holding the root follows
    /// from the sign of the residual at the knots; on it, Householder's fourth-order method on
    /// the quintic `g(u) = a·y(u) + b·x(u) − c` inside a shrinking bracket of u (bisecting
    /// whenever a step would leave it), each iterate one evaluation of the segment's polynomials
    /// (from the end of the half u lies in, as everywhere here). Beyond the domain the curve is a
    /// line and the root follows directly.
    ///
    /// The first step costs no evaluation of the curve: `warm` keeps x, y and the Taylor
    /// coefficients of x(u) and y(u) at the last point where a step was taken, so the new
    /// equation's g and its Taylor coefficients there are a few products away, and the step
    /// from there lands within O(Δu⁴) of the new root (Δu: how far the root moved since). Only
    /// when that is not yet within the tolerance are the coefficients evaluated again (and kept).
    /// On another segment the start is the parameter of the last root's x, or the secant.
    pub fn solve_affine_warm(&self, a: f64, b: f64, c: f64, warm: &mut AffineWarmStart, tolerance: f64) -> (f64, f64, u32) {
        // the line beyond either end, when the root lies there
        let residual_left = a * self.y_left + b * self.x_left - c;
        if residual_left > 0.0 {
            let x = self.x_left - residual_left / (a * self.slope_left + b);
            warm.root_x = x;
            return (x, self.y_left + self.slope_left * (x - self.x_left), 1);
        }
        let residual_right = a * self.y_right + b * self.x_right - c;
        // a NaN in the equation has no root: pass it on rather than bisect to a finite guess
        if residual_left.is_nan() || residual_right.is_nan() {
            return (f64::NAN, f64::NAN, 1);
        }
        if residual_right < 0.0 {
            let x = self.x_right - residual_right / (a * self.slope_right + b);
            warm.root_x = x;
            return (x, self.y_right + self.slope_right * (x - self.x_right), 1);
        }
        // the first segment whose right knot has a residual ≥ 0 holds the root
        let mut g_lo = residual_left;
        let last_index = self.segments.len() - 1;
        let mut index = last_index;
        for (i, s) in self.segments[..last_index].iter().enumerate() {
            let g_hi = a * s.y_hi() + b * s.x_hi - c;
            if g_hi >= 0.0 {
                index = i;
                break;
            }
            g_lo = g_hi;
        }
        let s = &self.segments[index];
        let g_hi = a * s.y_hi() + b * s.x_hi - c;
        // a root on a knot is exact there (e.g. ṽ = 0 when nothing pulls); keep it exact
        if g_lo == 0.0 {
            warm.root_x = s.x_lo;
            return (s.x_lo, s.sides[0].y.p[0], 1);
        }
        if g_hi == 0.0 {
            warm.root_x = s.x_hi;
            return (s.x_hi, s.y_hi(), 1);
        }
        if warm.segment != index + 1 {
            warm.segment = index + 1;
            warm.has_taylor = false;
        }
        // x and y at u, and apart the Taylor coefficients d^k/du^k / k! (k = 1…3) of x(u) and
        // y(u) there (needed only for a further step), from the side of the half u lies in: with
        // t = t_end + s·u (s = ±1) and x = x_end + dir·X(t), d^k/du^k = s^k d^k/dt^k
        let side_at = |u: f64| -> (&Side, f64, f64) { if u <= 0.5 { (&s.sides[0], u, 1.0) } else { (&s.sides[1], 1.0 - u, -1.0) } };
        let values = |u: f64| -> (f64, f64) {
            let (side, t, _) = side_at(u);
            (side.x_end + side.dir * side.x.value(t), side.y.value(t))
        };
        let taylor = |u: f64| -> ([f64; 3], [f64; 3]) {
            let (side, t, s) = side_at(u);
            let (xs, xd) = (side.dir * s, side.dir);
            (
                [xs * side.x.slope(t), xd * side.x.half_curvature(t), xs * side.x.third_taylor(t)],
                [s * side.y.slope(t), side.y.half_curvature(t), s * side.y.third_taylor(t)],
            )
        };
        // Householder's fourth-order step for g = 0 from a point where g has the Taylor
        // coefficients f: from an estimate off by e it leaves an error of order e⁴
        let householder = |g: f64, [f1, f2, f3]: [f64; 3]| -> f64 {
            let r = -g;
            let rf2 = r * f2;
            let d2 = f1 * f1 + rf2;
            let d3 = f1 * (d2 + rf2) + (r * r) * f3;
            r * d2 / d3
        };
        let combine = |xt: [f64; 3], yt: [f64; 3]| -> [f64; 3] { [b * xt[0] + a * yt[0], b * xt[1] + a * yt[1], b * xt[2] + a * yt[2]] };
        let start = if warm.has_taylor {
            warm.u + householder(a * warm.y + b * warm.x - c, combine(warm.xt, warm.yt))
        } else if warm.root_x >= s.x_lo && warm.root_x <= s.x_hi {
            s.estimate_u(warm.root_x)
        } else {
            // the secant between the knots
            -g_lo / (g_hi - g_lo)
        };
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        // (NaN fails the comparison and starts in the middle)
        let mut u = if (0.0..=1.0).contains(&start) { start } else { 0.5 };
        let (mut x, mut y) = values(u);
        let mut iterations = MAX_ITER as u32;
        for iteration in 1..=MAX_ITER as u32 {
            let g = a * y + b * x - c;
            // (the iterate itself, not a last correction of it: a guess on a knot that already
            // meets the tolerance comes back exactly, so e.g. a fiber at rest, ṽ = 0, stays at 0)
            if g.abs() <= tolerance {
                iterations = iteration;
                break;
            }
            // g rises with u: its sign tells which side of u the root is on
            if g > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let (xt, yt) = taylor(u);
            *warm = AffineWarmStart { u, x, y, xt, yt, has_taylor: true, ..*warm };
            let next = u + householder(g, combine(xt, yt));
            // (NaN fails the comparison and bisects)
            u = if next > lo && next < hi { next } else { 0.5 * (lo + hi) };
            (x, y) = values(u);
            if hi - lo <= BRACKET_TOL {
                iterations = iteration;
                break;
            }
        }
        warm.root_x = x;
        (x, y, iterations)
    }

    /// `(left, right)` ends of the Bézier part; outside it the curve is linear.
    pub fn domain(&self) -> (f64, f64) {
        (self.x_left, self.x_right)
    }

    /// x of every segment knot, from the left end of the domain to the right end (so the
    /// interior joints are all but the first and last entries).
    pub fn segment_boundaries(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.segments.iter().map(|s| s.x_lo).collect();
        v.push(self.x_right);
        v
    }

    /// `(y, dy/dx)` at the left and right ends of the domain:
    /// `((y_left, slope_left), (y_right, slope_right))`.
    pub fn end_conditions(&self) -> ((f64, f64), (f64, f64)) {
        (
            (self.y_left, self.slope_left),
            (self.y_right, self.slope_right),
        )
    }
}
