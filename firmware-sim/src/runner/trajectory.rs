//! Reference trajectories of the benchmark (SPEC section 7): the figure 8 and the star of
//! minimum-jerk strokes, in a plane, mapped to the world.
//!
//! Each pattern is a function of time `t >= 0` returning plane coordinates `(u, v)` (u
//! horizontal, v vertical, metres, origin at the pattern's centre) with their first and
//! second derivatives; [`Plane`] places them in the world.
//!
//! - Minimum jerk (Flash & Hogan 1985): `s(r) = 10 r^3 - 15 r^4 + 6 r^5`, `r = t / T`; `s`, `s'`
//!   and `s''` vanish at both ends.
//! - Figure 8 of size `s`: `u = (s/2) sin(2 phi)`, `v = (s/2) sin(phi)`. The pattern starts at
//!   rest at its centre, so its phase rate `phi'` is raised from 0 to `w = 2 pi / period` with
//!   the minimum-jerk profile over the first cycle: `phi' = w s(t / period)`, hence
//!   `phi = w period (5/2 r^4 - 3 r^5 + r^6)` and `phi = pi` at the end of the ramp (the centre
//!   again, moving at full speed). Measured cycles follow.
//! - Star: 8 directions 45 degrees apart (0 = +u, counter-clockwise), each a stroke out from
//!   the centre and one back, 16 strokes of `stroke_time` each; the pattern is at rest at the
//!   centre between strokes.
use nalgebra::Vector3;

/// World 3-vector.
pub type Vec3 = Vector3<f64>;

/// Minimum-jerk profile `(s, ds/dr, d2s/dr2)` at `r`, clamped to `[0, 1]`.
pub fn min_jerk(r: f64) -> (f64, f64, f64) {
    let r = r.clamp(0.0, 1.0);
    let (r2, r3) = (r * r, r * r * r);
    let s = r3 * (10.0 - 15.0 * r + 6.0 * r2);
    let ds = 30.0 * r2 * (1.0 - 2.0 * r + r2);
    let dds = 60.0 * r * (1.0 - 3.0 * r + 2.0 * r2);
    (s, ds, dds)
}

/// A point of a planar pattern: position, velocity and acceleration in plane coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlanarRef {
    /// `(u, v)` (m).
    pub p: [f64; 2],
    /// `(du, dv)` (m/s).
    pub v: [f64; 2],
    /// `(ddu, ddv)` (m/s^2).
    pub a: [f64; 2],
}

/// A reference in the world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WorldRef {
    /// Position (m).
    pub p: Vec3,
    /// Velocity (m/s).
    pub v: Vec3,
    /// Acceleration (m/s^2).
    pub a: Vec3,
}

/// The figure 8 of SPEC section 7.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Figure8 {
    /// Height and width (m).
    pub size: f64,
    /// Duration of one cycle (s).
    pub period: f64,
    /// Number of measured cycles after the ramp cycle.
    pub cycles: u32,
}

impl Figure8 {
    /// The reference at time `t` (at rest at the centre for `t <= 0`).
    pub fn at(&self, t: f64) -> PlanarRef {
        let w = 2.0 * core::f64::consts::PI / self.period;
        let T = self.period;
        let (phi, dphi, ddphi) = if t <= 0.0 {
            (0.0, 0.0, 0.0)
        } else if t < T {
            let r = t / T;
            let (s, ds, _) = min_jerk(r);
            let r4 = r * r * r * r;
            (w * T * r4 * (2.5 - 3.0 * r + r * r), w * s, w * ds / T)
        } else {
            (w * T * 0.5 + w * (t - T), w, 0.0)
        };
        let h = 0.5 * self.size;
        let (s1, c1) = (libm::sin(phi), libm::cos(phi));
        let (s2, c2) = (libm::sin(2.0 * phi), libm::cos(2.0 * phi));
        PlanarRef {
            p: [h * s2, h * s1],
            v: [2.0 * h * c2 * dphi, h * c1 * dphi],
            a: [
                -4.0 * h * s2 * dphi * dphi + 2.0 * h * c2 * ddphi,
                -h * s1 * dphi * dphi + h * c1 * ddphi,
            ],
        }
    }

    /// Total duration: ramp cycle plus measured cycles (s).
    pub fn duration(&self) -> f64 {
        self.period * (1.0 + self.cycles as f64)
    }

    /// The measurement window `[start, end)` (s): the cycles after the ramp.
    pub fn window(&self) -> (f64, f64) {
        (self.period, self.duration())
    }
}

/// The star of minimum-jerk strokes of SPEC section 7.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Star {
    /// Stroke length (m).
    pub length: f64,
    /// Duration of one stroke, out or back (s).
    pub stroke_time: f64,
}

impl Star {
    /// Number of directions.
    pub const DIRECTIONS: usize = 8;

    /// The reference at time `t` (at rest at the centre outside `[0, duration]`).
    pub fn at(&self, t: f64) -> PlanarRef {
        let strokes = 2 * Self::DIRECTIONS;
        if t <= 0.0 || t >= self.duration() {
            return PlanarRef::default();
        }
        let k = ((t / self.stroke_time) as usize).min(strokes - 1);
        let r = (t - k as f64 * self.stroke_time) / self.stroke_time;
        let (s, ds, dds) = min_jerk(r);
        // Out: 0 -> L; back: L -> 0.
        let (x, dx, ddx) = if k.is_multiple_of(2) { (s, ds, dds) } else { (1.0 - s, -ds, -dds) };
        let angle = (k / 2) as f64 * core::f64::consts::FRAC_PI_4;
        let (su, cu) = (libm::sin(angle), libm::cos(angle));
        let (L, T) = (self.length, self.stroke_time);
        PlanarRef {
            p: [L * x * cu, L * x * su],
            v: [L * dx * cu / T, L * dx * su / T],
            a: [L * ddx * cu / (T * T), L * ddx * su / (T * T)],
        }
    }

    /// Duration of the 16 strokes (s).
    pub fn duration(&self) -> f64 {
        2.0 * Self::DIRECTIONS as f64 * self.stroke_time
    }

    /// The measurement window: the whole pattern.
    pub fn window(&self) -> (f64, f64) {
        (0.0, self.duration())
    }
}

/// One of the two patterns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pattern {
    /// Figure 8.
    Figure8(Figure8),
    /// Star.
    Star(Star),
}

impl Pattern {
    /// The reference at `t` (s, from the start of the pattern).
    pub fn at(&self, t: f64) -> PlanarRef {
        match self {
            Pattern::Figure8(f) => f.at(t),
            Pattern::Star(s) => s.at(t),
        }
    }

    /// Duration of the pattern (s).
    pub fn duration(&self) -> f64 {
        match self {
            Pattern::Figure8(f) => f.duration(),
            Pattern::Star(s) => s.duration(),
        }
    }

    /// The RMS window `[start, end)` (s, pattern time).
    pub fn window(&self) -> (f64, f64) {
        match self {
            Pattern::Figure8(f) => f.window(),
            Pattern::Star(s) => s.window(),
        }
    }
}

/// A vertical plane in the world: the pattern's centre and two orthonormal in-plane axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Pattern centre (world, m).
    pub center: Vec3,
    /// Horizontal in-plane unit axis (world).
    pub u: Vec3,
    /// Vertical in-plane unit axis (world; opposite to gravity).
    pub v: Vec3,
}

impl Plane {
    /// The vertical plane through `center` whose normal is the horizontal part of `facing`
    /// (e.g. the direction from the shoulder to the hand); `u = v x n` so that `(u, v, n)`
    /// is right-handed; falls back to world x when `facing` is vertical.
    pub fn facing(center: Vec3, facing: Vec3, up: Vec3) -> Self {
        let v = up.try_normalize(1e-12).unwrap_or(Vec3::z());
        let n = facing - v * facing.dot(&v);
        let n = n.try_normalize(1e-9).unwrap_or(Vec3::x());
        Plane { center, u: v.cross(&n), v }
    }

    /// The plane normal `u x v`.
    pub fn normal(&self) -> Vec3 {
        self.u.cross(&self.v)
    }

    /// A planar reference in the world.
    pub fn to_world(&self, r: &PlanarRef) -> WorldRef {
        let map = |x: &[f64; 2]| self.u * x[0] + self.v * x[1];
        WorldRef { p: self.center + map(&r.p), v: map(&r.v), a: map(&r.a) }
    }

    /// Plane coordinates of a world point.
    pub fn coords(&self, p: &Vec3) -> [f64; 2] {
        let d = p - self.center;
        [d.dot(&self.u), d.dot(&self.v)]
    }
}
