//! The link segment: one rigid segment on a pin joint in a vertical plane, turned by the
//! musculotendon (OpenSim's `PinJoint` with a two-point `GeometryPath`).
//!
//! The joint is at the origin, x right, y up; θ [rad] is the angle of the segment's x axis
//! from the ground's +x, counter-clockwise positive. The muscle runs straight from O (fixed in
//! the ground) to P (fixed in the segment):
//! - l_MT(θ) = |O − R(θ)·P| [m], moment arm r(θ) = −dl_MT/dθ = (O − R·P)·(R·P)⊥ / l_MT [m],
//!   with (x, y)⊥ = (−y, x), so dl_MT/dt = −r·ω;
//! - I_joint·θ̈ = r·F_T − τ_g, I_joint = I_com + m_s·c² + m_L·d² [kg·m²],
//!   τ_g = g·(m_s·c + m_L·d)·cos θ [N·m].
//!
//! States: [θ, ω]. With `release_angle` the load leaves when θ first reaches it, with the
//! load point's velocity, and flies ballistically; the segment goes on without it.

use super::{Drive, Finished, Start, System};
use crate::error::Result;
use crate::muscles::{Muscle, MuscleSample, Path};
use crate::output::{ColumnInfo, Summary};

/// The hinge's parameters (SI), as the scenario gives them.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct HingeSpec {
    /// Segment mass m_s [kg] (1.5).
    pub segment_mass: f64,
    /// Distance of the segment's centre of mass from the joint along the segment, c [m] (0.13).
    pub segment_com: f64,
    /// Segment inertia about its centre of mass, I_com [kg·m²] (0.01).
    pub segment_inertia: f64,
    /// Load mass m_L [kg] (2); 0 = no load.
    pub load_mass: f64,
    /// The load's distance from the joint along the segment, d [m] (0.30).
    pub load_distance: f64,
    /// The muscle's origin in the ground frame [m] ([0, 0.28]).
    pub origin: [f64; 2],
    /// The muscle's insertion in the segment frame [m] ([0.04, 0]).
    pub insertion: [f64; 2],
    /// θ at t = 0 [rad] (0: horizontal).
    pub initial_angle: f64,
    /// ω at t = 0 [rad/s] (0).
    pub initial_angular_velocity: f64,
    /// [m/s²] (9.81); 0 = a horizontal plane.
    pub gravity: f64,
    /// The run stops with `joint_limit` when θ leaves [min, max] [rad] ([−3, 2.6]).
    pub angle_limits: [f64; 2],
    /// The load is released when θ first reaches this [rad] (null: never).
    pub release_angle: Option<f64>,
}

impl Default for HingeSpec {
    fn default() -> Self {
        HingeSpec {
            segment_mass: 1.5,
            segment_com: 0.13,
            segment_inertia: 0.01,
            load_mass: 2.0,
            load_distance: 0.30,
            origin: [0.0, 0.28],
            insertion: [0.04, 0.0],
            initial_angle: 0.0,
            initial_angular_velocity: 0.0,
            gravity: 9.81,
            angle_limits: [-3.0, 2.6],
            release_angle: None,
        }
    }
}

impl HingeSpec {
    /// Read the system's fields (after its `type`), with their defaults, units and ranges.
    pub fn read(reader: &mut crate::schema::ObjectReader) -> Result<HingeSpec> {
        use crate::error::Error;
        use crate::schema::{format_number, Range};
        let d = HingeSpec::default();
        let (mass, length, angle) = (Range::closed(0.0, 1e4), Range::closed(-10.0, 10.0), Range::closed(-10.0, 10.0));
        let spec = HingeSpec {
            segment_mass: reader.number("segment_mass", d.segment_mass, "kg", Range::above(0.0, 1e4))?,
            segment_com: reader.number("segment_com", d.segment_com, "m", length)?,
            segment_inertia: reader.number("segment_inertia", d.segment_inertia, "kg·m²", Range::above(0.0, 1e4))?,
            load_mass: reader.number("load_mass", d.load_mass, "kg", mass)?,
            load_distance: reader.number("load_distance", d.load_distance, "m", length)?,
            origin: reader.pair("origin", d.origin, "m", length)?,
            insertion: reader.pair("insertion", d.insertion, "m", length)?,
            initial_angle: reader.number("initial_angle", d.initial_angle, "rad", angle)?,
            initial_angular_velocity: reader.number("initial_angular_velocity", d.initial_angular_velocity, "rad/s", Range::closed(-1e3, 1e3))?,
            gravity: reader.number("gravity", d.gravity, "m/s²", Range::closed(0.0, 100.0))?,
            angle_limits: reader.pair("angle_limits", d.angle_limits, "rad", angle)?,
            release_angle: reader.optional_number("release_angle", "rad", angle)?,
        };
        let [low, high] = spec.angle_limits;
        if !(low < spec.initial_angle && spec.initial_angle < high) {
            return Err(Error::InvalidField {
                field: reader.path_of("angle_limits"),
                value: format!("[{}, {}]", format_number(low), format_number(high)),
                unit: "rad",
                allowed: format!("must be [min, max] with min < initial_angle = {} rad < max", format_number(spec.initial_angle)),
            });
        }
        if let Some(release) = spec.release_angle {
            if !(release > spec.initial_angle && release < high) {
                return Err(reader.error("release_angle", release, "rad", format!("must lie between initial_angle = {} rad and the upper angle limit {} rad", format_number(spec.initial_angle), format_number(high))));
            }
        }
        if spec.geometry(spec.initial_angle).length < 1e-6 {
            return Err(Error::InvalidField {
                field: reader.path_of("insertion"),
                value: format!("[{}, {}]", format_number(spec.insertion[0]), format_number(spec.insertion[1])),
                unit: "m",
                allowed: "must not meet the origin at the initial angle: the muscle path would have no length".into(),
            });
        }
        Ok(spec)
    }
}

/// The segment's geometry at one angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    /// l_MT [m]
    pub length: f64,
    /// r = −dl_MT/dθ [m]
    pub moment_arm: f64,
}

impl HingeSpec {
    /// l_MT and the moment arm at θ, exact from the geometry.
    #[inline]
    pub fn geometry(&self, angle: f64) -> Geometry {
        let (sin, cos) = angle.sin_cos();
        let [px, py] = self.insertion;
        // R(θ)·P, and O − R·P
        let (rx, ry) = (px * cos - py * sin, px * sin + py * cos);
        let (dx, dy) = (self.origin[0] - rx, self.origin[1] - ry);
        let length = (dx * dx + dy * dy).sqrt();
        // d(R·P)/dθ = (R·P)⊥ = (−ry, rx); dl/dθ = −(O − R·P)·(R·P)⊥ / l
        let moment_arm = if length > 0.0 { (dx * -ry + dy * rx) / length } else { 0.0 };
        Geometry { length, moment_arm }
    }
}

/// The released load's flight: where and when it left, with what velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Release {
    time: f64,
    angle: f64,
    position: [f64; 2],
    velocity: [f64; 2],
    /// The muscle's work up to the release [J].
    muscle_work: f64,
}

/// The hinge ready to run.
#[derive(Clone, Debug)]
pub struct Hinge {
    pub spec: HingeSpec,
    release: Option<Release>,
}

impl Hinge {
    pub const COLUMNS: &'static [ColumnInfo] = &[
        ColumnInfo { name: "joint_angle", unit: "rad", description: "segment angle θ from the ground's +x axis, counter-clockwise positive" },
        ColumnInfo { name: "joint_angular_velocity", unit: "rad/s", description: "dθ/dt, counter-clockwise positive" },
        ColumnInfo { name: "moment_arm", unit: "m", description: "moment arm r = −dl_MT/dθ" },
        ColumnInfo { name: "muscle_torque", unit: "N·m", description: "r × tendon force about the joint" },
        ColumnInfo { name: "gravity_torque", unit: "N·m", description: "gravity's torque about the joint (on the segment, and the load until released), resisting flexion when positive" },
        ColumnInfo { name: "joint_power", unit: "W", description: "muscle torque × angular velocity" },
        ColumnInfo { name: "load_x", unit: "m", description: "the load's x (on the segment, then in flight once released)" },
        ColumnInfo { name: "load_y", unit: "m", description: "the load's y (on the segment, then in flight once released)" },
        ColumnInfo { name: "kinetic_energy", unit: "J", description: "kinetic energy of the segment and the load" },
        ColumnInfo { name: "potential_energy", unit: "J", description: "gravitational potential energy of the segment and the load relative to the start" },
    ];
    const PEAKS: &'static [&'static str] = &["joint_angular_velocity", "joint_power"];

    pub fn new(spec: HingeSpec) -> Hinge {
        Hinge { spec, release: None }
    }

    /// The load mass still on the segment [kg].
    #[inline]
    fn carried_load(&self) -> f64 {
        if self.release.is_some() { 0.0 } else { self.spec.load_mass }
    }

    /// I_joint [kg·m²] with what the segment carries.
    #[inline]
    fn inertia(&self) -> f64 {
        let s = &self.spec;
        s.segment_inertia + s.segment_mass * s.segment_com * s.segment_com + self.carried_load() * s.load_distance * s.load_distance
    }

    /// g·(m_s·c + m_L·d) [N·m]: the gravity torque at θ = 0.
    #[inline]
    fn gravity_moment(&self) -> f64 {
        let s = &self.spec;
        s.gravity * (s.segment_mass * s.segment_com + self.carried_load() * s.load_distance)
    }

    /// The load's position and velocity at time t: on the segment at (θ, ω), or in flight.
    fn load_motion(&self, t: f64, angle: f64, omega: f64) -> ([f64; 2], [f64; 2]) {
        let s = &self.spec;
        match self.release {
            Some(r) => {
                let tau = t - r.time;
                let position = [r.position[0] + r.velocity[0] * tau, r.position[1] + r.velocity[1] * tau - 0.5 * s.gravity * tau * tau];
                (position, [r.velocity[0], r.velocity[1] - s.gravity * tau])
            }
            None => {
                let (sin, cos) = angle.sin_cos();
                let d = s.load_distance;
                ([d * cos, d * sin], [-d * sin * omega, d * cos * omega])
            }
        }
    }

    /// Kinetic and potential energy of the segment and the load (relative to the start) [J].
    fn energies(&self, t: f64, angle: f64, omega: f64) -> (f64, f64) {
        let s = &self.spec;
        let segment_inertia = s.segment_inertia + s.segment_mass * s.segment_com * s.segment_com;
        let (position, velocity) = self.load_motion(t, angle, omega);
        let load_start = s.load_distance * s.initial_angle.sin();
        let kinetic = 0.5 * segment_inertia * omega * omega + 0.5 * s.load_mass * (velocity[0] * velocity[0] + velocity[1] * velocity[1]);
        let potential = s.gravity * (s.segment_mass * s.segment_com * (angle.sin() - s.initial_angle.sin()) + s.load_mass * (position[1] - load_start));
        (kinetic, potential)
    }
}

impl System for Hinge {
    fn state_count(&self) -> usize {
        2
    }

    #[inline]
    fn drive(&self, _t: f64, y: &[f64]) -> Drive {
        let g = self.spec.geometry(y[0]);
        Drive::Path(Path { length: g.length, lengthening_speed: -g.moment_arm * y[1] })
    }

    #[inline]
    fn derivatives(&self, y: &[f64], sample: &MuscleSample, dy: &mut [f64]) {
        let (angle, omega) = (y[0], y[1]);
        let r = self.spec.geometry(angle).moment_arm;
        dy[0] = omega;
        dy[1] = (r * sample.tendon_force - self.gravity_moment() * angle.cos()) / self.inertia();
    }

    /// At rest at the initial angle (the fiber in static equilibrium with the path at rest), then free.
    fn start<M: Muscle>(&mut self, muscle: &M, y_muscle: &mut [f64], y: &mut [f64]) -> Result<Start> {
        let length = self.spec.geometry(self.spec.initial_angle).length;
        let initialization = muscle.start_at(length, y_muscle)?;
        self.release = None;
        y[0] = self.spec.initial_angle;
        y[1] = self.spec.initial_angular_velocity;
        Ok(Start { path_length: length, initialization, notes: Vec::new() })
    }

    fn columns(&self) -> &'static [ColumnInfo] {
        Self::COLUMNS
    }

    #[inline]
    fn record(&self, t: f64, y: &[f64], sample: &MuscleSample, out: &mut [f64]) {
        let (angle, omega) = (y[0], y[1]);
        let r = self.spec.geometry(angle).moment_arm;
        let torque = r * sample.tendon_force;
        out[0] = angle;
        out[1] = omega;
        out[2] = r;
        out[3] = torque;
        out[4] = self.gravity_moment() * angle.cos();
        out[5] = torque * omega;
        let ((position, _), (kinetic, potential)) = (self.load_motion(t, angle, omega), self.energies(t, angle, omega));
        out[6] = position[0];
        out[7] = position[1];
        out[8] = kinetic;
        out[9] = potential;
    }

    fn peaks(&self) -> &'static [&'static str] {
        Self::PEAKS
    }

    #[inline]
    fn event(&self, _t: f64, y: &[f64], _sample: &MuscleSample) -> Option<f64> {
        match (self.spec.release_angle, self.release) {
            (Some(angle), None) => Some(y[0] - angle),
            _ => None,
        }
    }

    /// Let the load go with the load point's velocity.
    fn apply_event<M: Muscle>(&mut self, t: f64, y: &mut [f64], _muscle: &M, _sample: &MuscleSample, muscle_work: f64) {
        let (position, velocity) = self.load_motion(t, y[0], y[1]);
        self.release = Some(Release { time: t, angle: y[0], position, velocity, muscle_work });
    }

    #[inline]
    fn at_limit(&self, y: &[f64]) -> bool {
        let [low, high] = self.spec.angle_limits;
        !(y[0] >= low && y[0] <= high)
    }

    /// (time_to_90_degrees interpolates through the joint angle's rows)
    fn summary_needs_rows(&self) -> bool {
        true
    }

    fn summarize(&self, run: &Finished, summary: &mut Summary) {
        let figures = &mut summary.figures;
        figures.insert("peak_joint_angular_velocity", run.peaks[0]);
        figures.insert("peak_joint_power", run.peaks[1]);
        if let Some(angle) = (run.column)("joint_angle") {
            figures.insert("final_joint_angle", angle.last().copied().unwrap_or(self.spec.initial_angle));
            // the first 90° of flexion from the start, interpolated between rows
            let target = self.spec.initial_angle + std::f64::consts::FRAC_PI_2;
            if let Some(i) = angle.iter().position(|&a| a >= target) {
                let t = if i == 0 { run.time[0] } else { run.time[i - 1] + (target - angle[i - 1]) / (angle[i] - angle[i - 1]) * (run.time[i] - run.time[i - 1]) };
                figures.insert("time_to_90_degrees", t);
            }
        }
        if let Some(r) = self.release {
            let (g, [vx, vy], [x, y]) = (self.spec.gravity, r.velocity, r.position);
            figures.insert("release_time", r.time);
            figures.insert("release_angle", r.angle);
            figures.insert("release_speed", vx.hypot(vy));
            figures.insert("release_velocity_angle", vy.atan2(vx));
            figures.insert("muscle_work_at_release", r.muscle_work);
            figures.insert("load_kinetic_energy_at_release", 0.5 * self.spec.load_mass * (vx * vx + vy * vy));
            // the flight back to the joint's height: y + vy·τ − g·τ²/2 = 0
            if g > 0.0 {
                let flight = (vy + (vy * vy + 2.0 * g * y).max(0.0).sqrt()) / g;
                figures.insert("release_range", x + vx * flight);
            }
        }
    }
}
