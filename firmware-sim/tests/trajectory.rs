//! Trajectory generators: minimum-jerk boundary conditions, star geometry, figure-8 size,
//! period and ramp, and derivatives consistent with finite differences.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_sim::runner::trajectory::{min_jerk, Figure8, Pattern, PlanarRef, Plane, Star, Vec3};

#[test]
fn min_jerk_boundary_conditions() {
    assert_eq!(min_jerk(0.0), (0.0, 0.0, 0.0));
    let (s, ds, dds) = min_jerk(1.0);
    assert!((s - 1.0).abs() < 1e-15 && ds.abs() < 1e-15 && dds.abs() < 1e-13);
    // Hand values: s(1/2) = 1/2, s'(1/2) = 30/16 = 1.875 (the peak), s''(1/2) = 0.
    let (s, ds, dds) = min_jerk(0.5);
    assert!((s - 0.5).abs() < 1e-15 && (ds - 1.875).abs() < 1e-15 && dds.abs() < 1e-15);
    // Clamped outside [0, 1].
    assert_eq!(min_jerk(-1.0), (0.0, 0.0, 0.0));
    assert_eq!(min_jerk(2.0).0, 1.0);
}

fn fd_check(at: impl Fn(f64) -> PlanarRef, t0: f64, t1: f64) {
    let h = 1e-5;
    let mut t = t0;
    while t < t1 {
        let (a, m, b) = (at(t - h), at(t), at(t + h));
        for i in 0..2 {
            let v = (b.p[i] - a.p[i]) / (2.0 * h);
            let acc = (b.v[i] - a.v[i]) / (2.0 * h);
            assert!((v - m.v[i]).abs() < 1e-6, "velocity at t = {t}: {v} vs {}", m.v[i]);
            assert!((acc - m.a[i]).abs() < 1e-5, "acceleration at t = {t}: {acc} vs {}", m.a[i]);
        }
        t += 0.0137;
    }
}

#[test]
fn star_strokes_start_and_end_at_rest() {
    let star = Star { length: 0.1125, stroke_time: 0.5 };
    assert_eq!(star.duration(), 8.0);
    for k in 0..16 {
        let t_end = (k as f64 + 1.0) * 0.5 - 1e-9;
        let r = star.at(t_end);
        let dir = (k / 2) as f64 * std::f64::consts::FRAC_PI_4;
        let expected = if k % 2 == 0 { 0.1125 } else { 0.0 };
        let radius = (r.p[0] * r.p[0] + r.p[1] * r.p[1]).sqrt();
        assert!((radius - expected).abs() < 1e-9, "stroke {k}: radius {radius}");
        assert!(r.v[0].abs() < 1e-6 && r.v[1].abs() < 1e-6, "stroke {k} ends at rest");
        assert!(r.a[0].abs() < 1e-4 && r.a[1].abs() < 1e-4, "stroke {k}: zero acceleration");
        // Mid-stroke the point lies on the stroke's direction, 45 degrees apart.
        let mid = star.at(k as f64 * 0.5 + 0.25);
        let ang = mid.p[1].atan2(mid.p[0]);
        let d = (ang - dir + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        assert!(d.abs() < 1e-9, "stroke {k}: direction {ang} vs {dir}");
    }
    assert_eq!(star.at(-1.0), PlanarRef::default());
    assert_eq!(star.at(9.0), PlanarRef::default());
    fd_check(|t| star.at(t), 0.01, 7.99);
}

#[test]
fn figure8_size_and_period() {
    let f = Figure8 { size: 0.225, period: 2.0, cycles: 2 };
    assert_eq!(f.duration(), 6.0);
    assert_eq!(f.window(), (2.0, 6.0));
    let (mut umax, mut vmax, mut umin, mut vmin) = (f64::MIN, f64::MIN, f64::MAX, f64::MAX);
    let n = 40_000;
    for i in 0..=n {
        let t = 2.0 + 4.0 * i as f64 / n as f64;
        let r = f.at(t);
        umax = umax.max(r.p[0]);
        umin = umin.min(r.p[0]);
        vmax = vmax.max(r.p[1]);
        vmin = vmin.min(r.p[1]);
        // One period later the reference repeats exactly (up to rounding).
        if t + 2.0 <= 6.0 {
            let s = f.at(t + 2.0);
            assert!((s.p[0] - r.p[0]).abs() < 1e-12 && (s.p[1] - r.p[1]).abs() < 1e-12);
        }
    }
    assert!((umax - umin - 0.225).abs() < 1e-6, "width {}", umax - umin);
    assert!((vmax - vmin - 0.225).abs() < 1e-6, "height {}", vmax - vmin);
    // Starts at rest at the centre; back at the centre at full phase rate after the ramp.
    assert_eq!(f.at(0.0), PlanarRef::default());
    let r = f.at(2.0);
    assert!(r.p[0].abs() < 1e-12 && r.p[1].abs() < 1e-12);
    let w = std::f64::consts::PI;
    // At phi = pi: u' = (s/2) 2 cos(2 pi) w = s w, v' = (s/2) cos(pi) w = -(s/2) w.
    assert!((r.v[0] - 0.225 * w).abs() < 1e-9 && (r.v[1] + 0.1125 * w).abs() < 1e-9);
    fd_check(|t| f.at(t), 0.01, 5.99);
}

#[test]
fn plane_is_vertical_and_orthonormal() {
    let p = Plane::facing(Vec3::new(0.4, -0.05, -0.07), Vec3::new(0.4, -0.05, -0.1), Vec3::z());
    assert!((p.u.norm() - 1.0).abs() < 1e-12 && (p.v - Vec3::z()).norm() < 1e-12);
    assert!(p.u.dot(&p.v).abs() < 1e-12 && p.u.z.abs() < 1e-12);
    let n = p.normal();
    assert!(n.z.abs() < 1e-12 && n.x > 0.9, "normal faces away from the shoulder: {n:?}");
    let w = p.to_world(&PlanarRef { p: [0.1, -0.02], ..PlanarRef::default() });
    let c = p.coords(&w.p);
    assert!((c[0] - 0.1).abs() < 1e-12 && (c[1] + 0.02).abs() < 1e-12);
    let pat = Pattern::Star(Star { length: 0.1, stroke_time: 1.0 });
    assert_eq!(pat.window(), (0.0, 16.0));
}
