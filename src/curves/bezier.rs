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
//! Evaluation at `x` finds the segment from its x knots, solves `x(u) = x` for `u` by Halley's
//! method (Newton's with a second-derivative correction) safeguarded by bisection, and then
//! evaluates `y(u)` and its derivatives. The iteration starts from cubic Hermite interpolation
//! of the exact inverse `u(x)` between `u = 0, ½, 1` (values and slopes `1/x'(u)` there, nothing
//! fitted). Nothing is allocated at evaluation.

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

/// `(p(u), p'(u), p''(u))` of a quintic in power form, by Horner's scheme.
#[inline(always)]
fn poly5_d2(a: &[f64; 6], u: f64) -> (f64, f64, f64) {
    let mut p = a[5];
    let mut d1 = 0.0;
    let mut d2 = 0.0;
    for k in (0..5).rev() {
        d2 = d2 * u + 2.0 * d1;
        d1 = d1 * u + p;
        p = p * u + a[k];
    }
    (p, d1, d2)
}

/// `(p(u), p'(u))` of a quintic in power form.
#[inline(always)]
fn poly5_d1(a: &[f64; 6], u: f64) -> (f64, f64) {
    let mut p = a[5];
    let mut d1 = 0.0;
    for k in (0..5).rev() {
        d1 = d1 * u + p;
        p = p * u + a[k];
    }
    (p, d1)
}

/// `p(u)` of a quintic in power form.
#[inline(always)]
fn poly5(a: &[f64; 6], u: f64) -> f64 {
    let mut p = a[5];
    for k in (0..5).rev() {
        p = p * u + a[k];
    }
    p
}

/// Stop once a Halley step is this small: the error after it is then of order K·step³
/// (K ~ (x''/2x')² ~ 10 for these segments), far below the 1e-14 target.
const STEP_TOL: f64 = 1e-6;
/// Stop bisecting once the bracket on u is this narrow.
const BRACKET_TOL: f64 = 1e-15;
/// Iteration cap; bisection alone needs about 50 halvings of [0, 1].
const MAX_ITER: usize = 100;

/// Cubic Hermite estimate of the inverse u(x) on half a segment, from `u = u0` to `u0 + ½`.
#[derive(Clone, Copy, Debug)]
struct HalfGuess {
    x0: f64,
    inv_width: f64,
    u0: f64,
    /// u ≈ u0 + ½·t·(m0 + t·(k2 + t·k3)), t = (x − x0)·inv_width
    m0: f64,
    k2: f64,
    k3: f64,
}

impl HalfGuess {
    fn new(cx: &[f64; 6], x0: f64, x1: f64, u0: f64) -> Self {
        // end slopes in units of the half's normalized t: dt/du = 2·x'(u)/(x1 − x0); kept in
        // [0, 3] so the estimate is monotone
        let width = x1 - x0;
        let inv_width = if width > 0.0 { 1.0 / width } else { 0.0 };
        let slope = |u: f64| -> f64 {
            let dxdu = poly5_d1(cx, u).1;
            if dxdu > 0.0 {
                (2.0 * width / dxdu).clamp(0.0, 3.0)
            } else {
                0.0
            }
        };
        let m0 = slope(u0);
        let m1 = slope(u0 + 0.5);
        // g(t) = m0 (t³ − 2t² + t) + (3t² − 2t³) + m1 (t³ − t²)
        HalfGuess {
            x0,
            inv_width,
            u0,
            m0,
            k2: 3.0 - 2.0 * m0 - m1,
            k3: m0 + m1 - 2.0,
        }
    }

    #[inline]
    fn estimate(&self, x: f64) -> f64 {
        let t = ((x - self.x0) * self.inv_width).clamp(0.0, 1.0);
        (self.u0 + 0.5 * (t * (self.m0 + t * (self.k2 + t * self.k3)))).clamp(0.0, 1.0)
    }
}

#[derive(Clone, Copy, Debug)]
struct Segment {
    /// x at u = 0 and u = 1
    x_lo: f64,
    x_hi: f64,
    /// power-basis coefficients of x(u) − x_lo (relative to the left knot, so that the residual
    /// of the u-solve is computed to the segment's width, not to |x|) and of y(u)
    cx: [f64; 6],
    cy: [f64; 6],
    /// coefficients of the antiderivative ∫_0^u y(s) x'(s) ds (degree 10, no constant term)
    ci: [f64; 11],
    /// initial estimate of u(x): on each half, [0, ½] and [½, 1], the cubic Hermite
    /// interpolant of the exact inverse at its ends (values and slopes 1/x'(u))
    guess: [HalfGuess; 2],
    /// x(½) − x_lo, where the halves meet
    x_mid: f64,
    /// ∫ y dx from the curve's left end to x_lo
    cum_integral: f64,
}

impl Segment {
    fn new(px: &[f64; 6], py: &[f64; 6]) -> Self {
        let mut cx = bernstein_to_power(px);
        cx[0] = 0.0;
        let cy = bernstein_to_power(py);

        // integrand y(u)·x'(u): degree 5 × degree 4 = degree 9
        let mut dx = [0.0; 5];
        for k in 0..5 {
            dx[k] = (k + 1) as f64 * cx[k + 1];
        }
        let mut prod = [0.0; 10];
        for i in 0..6 {
            for j in 0..5 {
                prod[i + j] += cy[i] * dx[j];
            }
        }
        let mut ci = [0.0; 11];
        for m in 0..10 {
            ci[m + 1] = prod[m] / (m + 1) as f64;
        }

        // halves in the relative coordinate x − x_lo
        let x_mid = poly5(&cx, 0.5);
        let guess = [
            HalfGuess::new(&cx, 0.0, x_mid, 0.0),
            HalfGuess::new(&cx, x_mid, px[5] - px[0], 0.5),
        ];

        Segment {
            x_lo: px[0],
            x_hi: px[5],
            cx,
            cy,
            ci,
            guess,
            x_mid,
            cum_integral: 0.0,
        }
    }

    /// ∫_0^u y(s) x'(s) ds.
    #[inline]
    fn integral_to(&self, u: f64) -> f64 {
        let mut p = self.ci[10];
        for k in (0..10).rev() {
            p = p * u + self.ci[k];
        }
        p
    }

    /// Solves x(u) = x for u ∈ [0, 1] (x within this segment's knots): Halley's method
    /// (Newton's with the second derivative, cubically convergent) inside a shrinking bracket,
    /// bisecting whenever a step would leave it.
    #[inline]
    fn solve_u(&self, x: f64) -> f64 {
        let x = x - self.x_lo;
        let half = &self.guess[(x > self.x_mid) as usize];
        let mut u = half.estimate(x);
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..MAX_ITER {
            let (xu, d1, d2) = poly5_d2(&self.cx, u);
            let f = xu - x;
            if f == 0.0 {
                return u;
            }
            // x(u) increases with u, so the sign of f tells which side the root is on
            if f < 0.0 {
                lo = u;
            } else {
                hi = u;
            }
            // Halley: du = −f·x' / (x'² − ½·f·x''), Newton's −f/x' if that denominator fails
            let den = d1 * d1 - 0.5 * f * d2;
            let next = if den > 0.0 {
                u - f * d1 / den
            } else if d1 > 0.0 {
                u - f / d1
            } else {
                f64::NAN
            };
            // (a converged step may round onto the bracket end it started from)
            if next >= lo && next <= hi {
                let step = next - u;
                u = next;
                if step.abs() <= STEP_TOL {
                    break;
                }
            } else {
                u = 0.5 * (lo + hi);
                if hi - lo <= BRACKET_TOL {
                    break;
                }
            }
        }
        u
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
            cum += s.integral_to(1.0);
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

    /// Returns the segment holding `x` (in the domain) and its parameter u.
    #[inline]
    fn locate(&self, x: f64) -> (&Segment, f64) {
        let last = self.segments.len() - 1;
        let mut i = 0;
        while i < last && x > self.segments[i].x_hi {
            i += 1;
        }
        let s = &self.segments[i];
        (s, s.solve_u(x))
    }

    #[inline]
    fn in_domain(&self, x: f64) -> bool {
        x >= self.x_left && x <= self.x_right
    }

    /// The curve's value at `x`.
    pub fn value(&self, x: f64) -> f64 {
        if self.in_domain(x) {
            let (s, u) = self.locate(x);
            poly5(&s.cy, u)
        } else if x < self.x_left {
            self.y_left + self.slope_left * (x - self.x_left)
        } else {
            self.y_right + self.slope_right * (x - self.x_right)
        }
    }

    /// dy/dx at `x`.
    pub fn derivative(&self, x: f64) -> f64 {
        self.value_and_derivative(x).1
    }

    /// `(y, dy/dx)` at `x` from one solve for u.
    pub fn value_and_derivative(&self, x: f64) -> (f64, f64) {
        if self.in_domain(x) {
            let (s, u) = self.locate(x);
            let (_, dxdu) = poly5_d1(&s.cx, u);
            let (y, dydu) = poly5_d1(&s.cy, u);
            // x'(u) > 0 on increasing segments; a degenerate zero gives a flat slope
            let dydx = if dxdu != 0.0 { dydu / dxdu } else { 0.0 };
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
            let (s, u) = self.locate(x);
            let (_, dx, ddx) = poly5_d2(&s.cx, u);
            let (y, dy, ddy) = poly5_d2(&s.cy, u);
            if dx != 0.0 {
                let inv = 1.0 / dx;
                // d²y/dx² = (y'' x' − y' x'') / x'³
                (y, dy * inv, (ddy * dx - dy * ddx) * inv * inv * inv)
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
            let (s, u) = self.locate(x);
            s.cum_integral + s.integral_to(u)
        } else if x < self.x_left {
            let d = x - self.x_left;
            d * (self.y_left + 0.5 * self.slope_left * d)
        } else {
            let d = x - self.x_right;
            self.total_integral + d * (self.y_right + 0.5 * self.slope_right * d)
        }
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
