//! Random arms for the tests: plausible 6- and 7-DOF serial arms as URDF text, one per seed,
//! so that they go through the same loader ([`super::file::load_robot`]) as a user's file.
//!
//! The layouts are those of real arm designs; the numbers are drawn uniformly (`U`) or
//! log-uniformly (`logU`) from ranges around them, with the crate's pinned generator
//! ([`crate::emulator::noise::Rng`], seeded with the arm's seed), so a seed gives the same
//! bytes on every platform. All links point along their joint's `z` at `q = 0` (the arm
//! stands straight up, a singular posture the automatic start posture avoids).
//!
//! | quantity | 7 DOF | 6 DOF | basis |
//! |---|---|---|---|
//! | axes | z y z y z y z | z y y z y z | 7: shoulder-roll-elbow-roll-wrist (S-R-S) of the iiwa, Panda, Sarcos; 6: elbow manipulator with a spherical wrist (industrial arms) |
//! | pedestal, shoulder (m) | U(0.15, 0.35), U(0.05, 0.15) | the same, the shoulder offset sideways along its axis by U(-0.1, 0.1) | iiwa 0.36, Panda 0.33, UR5 0.09 + 0.14 sideways |
//! | upper arm, forearm (m) | U(0.25, 0.5), U(0.2, 0.45), the roll joint at U(0.4, 0.6) of it | the same, joint 4 at U(0.4, 0.6) of the forearm | iiwa 0.42 / 0.4, Panda 0.32 / 0.38, UR5 0.43 / 0.39 |
//! | elbow offset (m) | half the arms U(0, 0.09) | half the arms U(0, 0.1) | Panda 0.0825; industrial arms' forearm offset |
//! | wrist, tool (m) | U(0.04, 0.12), U(0.03, 0.15) | the same | flange and tool point |
//! | position limits (deg) | rolls +-U(165, 175), pitches +-U(115, 125) | joint 3 (elbow) +-U(130, 150), others as 7 DOF | iiwa +-170 / +-120, Panda +-166 |
//! | velocity limits (rad/s) | joints 1-3 U(1.5, 2.5), the rest U(2.5, 4.5) | the same | iiwa 1.5-3.1, Panda 2.2-2.6, UR5 3.1 |
//! | masses (kg) | body 1 logU(3, 15) down to the last logU(0.1, 0.6), geometric in between, each times U(0.75, 1.25), never heavier than the one before | the same | heavy proximal housings, light wrists (iiwa 4 kg to 0.3 kg) |
//! | shape | a solid cylinder (radius `r`) or box (sides `2r` x U(1, 2) `r`) along the link, tilted by roll, pitch, yaw each U(-0.3, 0.3) rad | the same | principal moments of a real solid: positive, triangle inequality |
//! | radius `r` (m) | body 1 U(0.05, 0.08) down to the last U(0.035, 0.06), geometric, each times U(0.85, 1.15) | the same | distal inertias down to about 6e-5 kg m^2 |
//! | centre of mass | along the link at U(0.3, 0.7) of it, sideways U(-0.3, 0.3) `r` each way | the same | housings off the link axis |
//! | effort limit (N m) | U(1.5, 3) times the static bound `G_i` plus 1 N m | the same | `G_i = g sum_j m_j l_ij`, `l_ij` the chain's length from joint `i` to body `j`'s centre of mass: no posture needs more than `G_i` against gravity |
//!
//! The end-effector link is [`EE_LINK`], the tool point.
use crate::emulator::noise::Rng;
use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};

/// The end-effector link of every random arm.
pub const EE_LINK: &str = "tool";
/// Gravity for the effort limits (m/s^2), the loader's.
const G: f64 = 9.81;

/// One joint and the body it carries.
struct Link {
    /// Unit axis in the joint frame (`z` or `y`).
    axis: [f64; 3],
    /// Joint origin in the previous joint's frame (m).
    xyz: [f64; 3],
    /// Symmetric position limit (rad).
    limit: f64,
    velocity: f64,
    /// Effort limit (N m).
    effort: f64,
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
}

const Z: [f64; 3] = [0.0, 0.0, 1.0];
const Y: [f64; 3] = [0.0, 1.0, 0.0];

fn norm(v: &[f64; 3]) -> f64 {
    libm::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
}

fn log_uniform(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    libm::exp(rng.uniform_in(libm::log(lo), libm::log(hi)))
}

/// `a (b / a)^s` for `s` in `[0, 1]`: the geometric run from proximal `a` to distal `b`.
fn geometric(a: f64, b: f64, s: f64) -> f64 {
    a * libm::pow(b / a, s)
}

/// `R = Rz(yaw) Ry(pitch) Rx(roll)` (URDF's convention).
fn rpy(r: f64, p: f64, y: f64) -> [[f64; 3]; 3] {
    let (sr, cr) = (libm::sin(r), libm::cos(r));
    let (sp, cp) = (libm::sin(p), libm::cos(p));
    let (sy, cy) = (libm::sin(y), libm::cos(y));
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// `R diag(d) R^T`.
fn rotated(R: &[[f64; 3]; 3], d: [f64; 3]) -> [[f64; 3]; 3] {
    let mut I = [[0.0; 3]; 3];
    for (i, row) in I.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| R[i][k] * d[k] * R[j][k]).sum();
        }
    }
    I
}

/// Joint origins and axes of the layout (module docs); the last entry is the tool point.
fn layout(rng: &mut Rng, dof: usize) -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<f64>) {
    let deg = |x: f64| x.to_radians();
    let roll = |rng: &mut Rng| deg(rng.uniform_in(165.0, 175.0));
    let pitch = |rng: &mut Rng| deg(rng.uniform_in(115.0, 125.0));
    let base = rng.uniform_in(0.15, 0.35);
    let shoulder = rng.uniform_in(0.05, 0.15);
    let upper = rng.uniform_in(0.25, 0.5);
    let forearm = rng.uniform_in(0.2, 0.45);
    let split = rng.uniform_in(0.4, 0.6);
    let offset = if rng.uniform() < 0.5 { 0.0 } else { rng.uniform() };
    let wrist = rng.uniform_in(0.04, 0.12);
    let tool = rng.uniform_in(0.03, 0.15);
    if dof == 7 {
        let e = 0.09 * offset;
        let u1 = split * upper;
        let f1 = rng.uniform_in(0.4, 0.6) * forearm;
        let xyz = vec![
            [0.0, 0.0, base],
            [0.0, 0.0, shoulder],
            [0.0, 0.0, u1],
            [e, 0.0, upper - u1],
            [-e, 0.0, f1],
            [0.0, 0.0, forearm - f1],
            [0.0, 0.0, wrist],
            [0.0, 0.0, tool],
        ];
        let axes = vec![Z, Y, Z, Y, Z, Y, Z];
        let limits = (0..7).map(|i| if i % 2 == 0 { roll(rng) } else { pitch(rng) }).collect();
        (xyz, axes, limits)
    } else {
        let e = 0.1 * offset;
        let side = rng.uniform_in(-0.1, 0.1);
        let f1 = split * forearm;
        let xyz = vec![
            [0.0, 0.0, base],
            [0.0, side, shoulder],
            [0.0, 0.0, upper],
            [e, 0.0, f1],
            [0.0, 0.0, forearm - f1],
            [0.0, 0.0, wrist],
            [0.0, 0.0, tool],
        ];
        let axes = vec![Z, Y, Y, Z, Y, Z];
        let limits = vec![
            roll(rng),
            pitch(rng),
            deg(rng.uniform_in(130.0, 150.0)),
            roll(rng),
            pitch(rng),
            roll(rng),
        ];
        (xyz, axes, limits)
    }
}

/// The links of the arm of `seed` (module docs) and the tool point in the last link's frame.
fn links(seed: u64, dof: usize) -> (Vec<Link>, [f64; 3]) {
    let mut rng = Rng::new(seed);
    let (xyz, axes, limits) = layout(&mut rng, dof);
    let (m_first, m_last) = (log_uniform(&mut rng, 3.0, 15.0), log_uniform(&mut rng, 0.1, 0.6));
    let (r_first, r_last) = (rng.uniform_in(0.05, 0.08), rng.uniform_in(0.035, 0.06));
    let mut out: Vec<Link> = Vec::with_capacity(dof);
    for i in 0..dof {
        let s = i as f64 / (dof - 1) as f64;
        let heavier = out.last().map_or(f64::INFINITY, |l| l.mass);
        let mass = (geometric(m_first, m_last, s) * rng.uniform_in(0.75, 1.25)).min(heavier);
        let r = geometric(r_first, r_last, s) * rng.uniform_in(0.85, 1.15);
        // The body spans from this joint to the next one (the last: to the tool point).
        let next = xyz[i + 1];
        let length = norm(&next).max(2.0 * r);
        let along = rng.uniform_in(0.3, 0.7);
        let side = [rng.uniform_in(-0.3, 0.3) * r, rng.uniform_in(-0.3, 0.3) * r];
        let com = [along * next[0] + side[0], along * next[1] + side[1], along * next[2]];
        let principal = if rng.uniform() < 0.5 {
            let ixx = mass * (3.0 * r * r + length * length) / 12.0;
            [ixx, ixx, mass * r * r / 2.0]
        } else {
            let (a, b) = (2.0 * r, rng.uniform_in(1.0, 2.0) * r);
            let l2 = length * length;
            [mass * (b * b + l2) / 12.0, mass * (a * a + l2) / 12.0, mass * (a * a + b * b) / 12.0]
        };
        let tilt = [0; 3].map(|_| rng.uniform_in(-0.3, 0.3));
        let inertia = rotated(&rpy(tilt[0], tilt[1], tilt[2]), principal);
        let velocity = if i < 3 { rng.uniform_in(1.5, 2.5) } else { rng.uniform_in(2.5, 4.5) };
        let limit = limits[i];
        let effort = rng.uniform_in(1.5, 3.0);
        out.push(Link { axis: axes[i], xyz: xyz[i], limit, velocity, effort, mass, com, inertia });
    }
    // The factors drawn above become limits once every mass is known.
    let bounds: Vec<f64> = (0..dof).map(|i| gravity_bound(&out, i)).collect();
    for (l, g) in out.iter_mut().zip(bounds) {
        l.effort = l.effort * g + 1.0;
    }
    (out, xyz[dof])
}

/// `G_i` of the module docs: the most torque gravity can ask of joint `i` in any posture.
fn gravity_bound(links: &[Link], i: usize) -> f64 {
    let mut chain = 0.0;
    let mut sum = 0.0;
    for (j, l) in links.iter().enumerate().skip(i) {
        if j > i {
            chain += norm(&l.xyz);
        }
        sum += l.mass * (chain + norm(&l.com));
    }
    G * sum
}

/// The URDF of the random arm of `seed` with `dof` (6 or 7) joints; see the module docs.
pub fn random_arm_urdf(seed: u64, dof: usize) -> Result<String, String> {
    if dof != 6 && dof != 7 {
        return Err(format!("random arms have 6 or 7 joints, not {dof}"));
    }
    let (links, tool) = links(seed, dof);
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<!-- random arm: taskspace_sim::arm::random, seed {seed}, {dof} DOF (generated) -->"
    );
    let _ = writeln!(s, "<robot name=\"random{dof}_{seed}\">");
    let _ = writeln!(s, "  <link name=\"base\"/>");
    for (i, l) in links.iter().enumerate() {
        let n = i + 1;
        let parent = if i == 0 { "base".to_string() } else { format!("link_{i}") };
        let I = &l.inertia;
        let _ = writeln!(s, "  <link name=\"link_{n}\">");
        let _ = writeln!(s, "    <inertial>");
        let _ = writeln!(
            s,
            "      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>",
            l.com[0], l.com[1], l.com[2]
        );
        let _ = writeln!(s, "      <mass value=\"{}\"/>", l.mass);
        let _ = writeln!(
            s,
            "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
            I[0][0], I[0][1], I[0][2], I[1][1], I[1][2], I[2][2]
        );
        let _ = writeln!(s, "    </inertial>");
        let _ = writeln!(s, "  </link>");
        let _ = writeln!(s, "  <joint name=\"joint_{n}\" type=\"revolute\">");
        let _ = writeln!(s, "    <parent link=\"{parent}\"/>");
        let _ = writeln!(s, "    <child link=\"link_{n}\"/>");
        let _ = writeln!(
            s,
            "    <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>",
            l.xyz[0], l.xyz[1], l.xyz[2]
        );
        let _ = writeln!(s, "    <axis xyz=\"{} {} {}\"/>", l.axis[0], l.axis[1], l.axis[2]);
        let _ = writeln!(
            s,
            "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
            -l.limit, l.limit, l.effort, l.velocity
        );
        let _ = writeln!(s, "  </joint>");
    }
    let _ = writeln!(s, "  <link name=\"{EE_LINK}\"/>");
    let _ = writeln!(s, "  <joint name=\"tool_joint\" type=\"fixed\">");
    let _ = writeln!(s, "    <parent link=\"link_{dof}\"/>");
    let _ = writeln!(s, "    <child link=\"{EE_LINK}\"/>");
    let _ = writeln!(s, "    <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>", tool[0], tool[1], tool[2]);
    let _ = writeln!(s, "  </joint>");
    let _ = writeln!(s, "</robot>");
    Ok(s)
}

/// Writes the random arm of `seed` with `dof` joints to `dir` (created if need be); the
/// file's path and the end-effector link, ready for `--robot PATH --ee EE`.
pub fn write_random_arm(dir: &Path, seed: u64, dof: usize) -> io::Result<(PathBuf, &'static str)> {
    let text =
        random_arm_urdf(seed, dof).map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, e))?;
    std::fs::create_dir_all(dir)?;
    let path = dir.join(format!("random{dof}_{seed}.urdf"));
    std::fs::write(&path, text)?;
    Ok((path, EE_LINK))
}
