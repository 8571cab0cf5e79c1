//! `identification.md`: the report of an identification (and of the controller comparison,
//! if it was run). Deterministic: no timings or paths, so equal runs give equal bytes.
use super::controllers::Comparison;
use super::outcome::{Estimator, Evaluated, Identification};
use super::protocol::DataSource;
use super::samples::TorqueSource;
use inertial_ident::LinkConsistency;
use rbd_dynamics::params::PARAMS_PER_LINK;
use std::fmt::Write as _;

/// Relative tolerance of the consistency verdicts (of the largest principal moment).
const TOL: f64 = 1e-12;

/// What is wrong with a link, or `ok`.
fn verdict(c: &LinkConsistency) -> String {
    let mut bad = Vec::new();
    if c.mass <= 0.0 {
        bad.push("m <= 0");
    }
    if c.com_inertia_min < -TOL * c.com_inertia_max.abs() {
        bad.push("I_com indefinite");
    } else if c.com_inertia_min <= 0.0 {
        bad.push("I_com singular");
    }
    if c.mass > 0.0 && c.triangle_margin < -TOL * c.com_inertia_max.abs() {
        bad.push("triangle");
    }
    if c.friction < 0.0 {
        bad.push("d < 0");
    }
    if bad.is_empty() {
        "ok".into()
    } else {
        bad.join(", ")
    }
}

fn held_out_table<const N: usize>(s: &mut String, rows: &[Evaluated<N>], joints: &[String]) {
    let _ = write!(s, "| model |");
    for j in joints {
        let _ = write!(s, " {j} |");
    }
    let _ = writeln!(s, " relative |\n|---|{}---:|", "---:|".repeat(N));
    if let Some(r) = rows.first() {
        let _ = write!(s, "| _measured torque RMS_ |");
        for x in r.held_out.tau_rms {
            let _ = write!(s, " _{x:.4}_ |");
        }
        let _ = writeln!(s, " |");
    }
    for r in rows {
        let _ = write!(s, "| {} |", r.name);
        for x in r.held_out.rms {
            let _ = write!(s, " {x:.4} |");
        }
        let _ = writeln!(s, " {:.4} |", r.held_out.relative);
    }
}

fn consistency_tables<const N: usize>(s: &mut String, rows: &[Evaluated<N>], joints: &[String]) {
    let _ = write!(s, "| link |");
    for r in rows {
        let _ = write!(s, " {} |", r.name);
    }
    let _ = writeln!(s, "\n|---|{}", "---|".repeat(rows.len()));
    for (j, name) in joints.iter().enumerate() {
        let _ = write!(s, "| {} {name} |", j + 1);
        for r in rows {
            let v = r.links.get(j).map_or_else(|| "-".into(), verdict);
            let _ = write!(s, " {v} |");
        }
        s.push('\n');
    }
    let _ = writeln!(
        s,
        "\nSmallest values over the links: mass (kg), eigenvalue of the COM inertia and \
         triangle margin `min (l_i + l_j - l_k) / 2` of its principal moments (kg m^2), \
         eigenvalue of the 4 x 4 pseudo-inertia (positive iff all hold strictly).\n"
    );
    let _ = writeln!(s, "| model | min mass | min eig I_com | min triangle margin | min eig pseudo-inertia | min d |");
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|");
    for r in rows {
        let min =
            |f: fn(&LinkConsistency) -> f64| r.links.iter().map(f).fold(f64::INFINITY, f64::min);
        let _ = writeln!(
            s,
            "| {} | {:.4} | {:.3e} | {:.3e} | {:.3e} | {:.4} |",
            r.name,
            min(|c| c.mass),
            min(|c| c.com_inertia_min),
            min(|c| c.triangle_margin),
            min(|c| c.pseudo_inertia_min),
            min(|c| c.friction)
        );
    }
}

fn mass_table<const N: usize>(s: &mut String, rows: &[Evaluated<N>], postures: usize) {
    let _ = writeln!(
        s,
        "| model | min eig M(q) | at posture # | postures with M not positive definite |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|");
    for r in rows {
        let m = &r.mass;
        let _ = writeln!(
            s,
            "| {} | {:.4e} | {} | {} of {postures} |",
            r.name, m.min_eigenvalue, m.argmin, m.not_positive_definite
        );
    }
}

fn comparison_table<const N: usize>(s: &mut String, c: &Comparison<N>) {
    let _ = writeln!(
        s,
        "RMS position error (mm), noise seed {}, one column per controller, each cell \
         `virtual / log-Cholesky / OLS`; † marks a run that stopped (notes below).\n",
        c.seed
    );
    let _ = write!(s, "| task |");
    for k in &c.controllers {
        let _ = write!(s, " {k} |");
    }
    let _ = writeln!(s, "\n|---|{}", "---:|".repeat(c.controllers.len()));
    let order = [Estimator::Virtual, Estimator::LogCholesky, Estimator::Ols];
    for &t in &c.tasks {
        let _ = write!(s, "| {t} |");
        for &k in &c.controllers {
            let cells: Vec<String> = order
                .iter()
                .map(|&e| match c.run(e, k, t) {
                    Some(r) => {
                        let dagger = if r.diverged.is_some() { " †" } else { "" };
                        format!("{:.1}{dagger}", r.rms_position * 1e3)
                    }
                    None => "-".into(),
                })
                .collect();
            let _ = write!(s, " {} |", cells.join(" / "));
        }
        s.push('\n');
    }
    let _ = writeln!(s, "\nSmallest eigenvalue of M at the start posture of every task:");
    for (e, _, eig) in &c.results {
        let _ = writeln!(s, "- {}: {eig:.4e}", e.name());
    }
    let mut notes = String::new();
    for (e, runs, _) in &c.results {
        // Runs with the same note are listed once (an OLS model faults every run alike).
        let mut groups: Vec<(&str, Vec<String>)> = Vec::new();
        for r in runs {
            let Some(note) = r.diverged.as_deref() else { continue };
            let id = format!("{}/{}", r.spec.controller, r.spec.task);
            match groups.iter_mut().find(|g| g.0 == note) {
                Some(g) => g.1.push(id),
                None => groups.push((note, vec![id])),
            }
        }
        for (note, ids) in groups {
            let which = if ids.len() == runs.len() {
                format!("all {} runs", ids.len())
            } else {
                format!("controller/task {}", ids.join(", "))
            };
            let _ = writeln!(notes, "- {}, {which}: {note}", e.name());
        }
    }
    if !notes.is_empty() {
        let _ = writeln!(s, "\nStopped runs:\n\n{notes}");
    }
    let _ = writeln!(
        s,
        "A run that stops early counts its error at the stop (at least the 0.5 m divergence \
         limit) for the rest of its window. A servo fault at t = -1 s (the first tick of the \
         settle phase) is the controller's MODEL_FAULT on an M(q) that is not positive \
         definite: the controller outputs its safe torque and the servo loop latches the fault."
    );
}

/// The report of `ident` (and `comparison`).
pub fn markdown<const N: usize>(
    ident: &Identification<N>,
    comparison: Option<&Comparison<N>>,
) -> String {
    let p = &ident.protocol;
    let mut s = String::new();
    let _ = writeln!(s, "# Identification of the emulated arm's rigid-body parameters\n");
    let _ = writeln!(
        s,
        "Seed {}, {} protocol. Plant: {}. Nominal model (the prior of every estimator and \
         the excitation controller's model): the arm with masses, COM inertias and viscous \
         friction scaled by up to {:.0} % and COMs moved by up to {} radii of gyration (seed \
         {}). `cargo xtask identify{} --seed {}` (with `--quick` for the quick protocol) \
         reproduces it; `firmware-sim/src/experiments/identify.rs` documents the method.\n",
        p.seed,
        p.name,
        ident.plant,
        100.0 * p.nominal_fraction,
        p.nominal_fraction,
        p.nominal_seed,
        ident.robot_flags,
        p.seed
    );
    let torque = match ident.torque {
        TorqueSource::LoadCell => "load-cell torque",
        TorqueSource::Command => "commanded torque (no load cells)",
    };
    let data = match p.data {
        DataSource::Measured => format!(
            "encoder positions and {torque}, both filtered by a zero-phase 2nd-order Butterworth \
             ({} Hz, forward-backward), velocity and acceleration by central differences, one \
             servo tick in {}",
            p.processing.cutoff_hz, p.processing.decimate
        ),
        DataSource::Exact => "the plant's exact state, acceleration and actuator torque".into(),
    };
    let _ = writeln!(
        s,
        "Excitation: Fourier series, {} harmonics per joint, centred in the joint ranges, \
         {:.0} % of the room to the limits kept free, at most {:.0} % of the velocity limits and \
         {} rad/s^2, tracked by PD + nominal feedforward (error dynamics {} rad/s, critically \
         damped) through the servo loop. Training: period {} s, {:.0} s, {} samples (peak \
         tracking error {:.3} rad, {} saturated ticks, {} ticks in an end stop). Held-out test: \
         other coefficients, period {} s, {:.0} s, {} samples. Samples: {data}.\n",
        super::excitation::HARMONICS,
        100.0 * p.train.margin,
        100.0 * p.train.velocity_fraction,
        p.train.acceleration_max,
        p.train.bandwidth,
        p.train.period,
        ident.train.seconds,
        ident.train.samples,
        ident.train.peak_tracking_error,
        ident.train.saturated_ticks,
        ident.train.stop_ticks,
        p.test.period,
        ident.test.seconds,
        ident.test.samples
    );
    let e = &ident.estimates;
    let _ = writeln!(
        s,
        "Identifiable parameter combinations: {} of {} (numerical rank of the equilibrated \
         `Y^T Y`, condition number of that part {:.2e}); OLS pins the other directions to the \
         nominal model by a ridge of relative weight {:.0e}.\n",
        e.rank,
        PARAMS_PER_LINK * N,
        e.condition,
        p.settings.rel
    );
    let scores: Vec<String> =
        e.validation.iter().map(|(rho, rms)| format!("rho = {rho}: {rms:.5}")).collect();
    let _ = writeln!(
        s,
        "Prior of the consistent estimators (MAP, `firmware-sim/DESIGN.md`): the \
         entropic divergence from the nominal link, weight `sigma^2 / rho^2` per link, \
         `sigma^2` = {:.3e} N^2 m^2 the OLS residual variance per torque sample. Many \
         combinations are identifiable only in name: the wrist's inertial torques (about \
         1e-3 kg m^2 x 8 rad/s^2) are below the load-cell noise and the unmodelled Coulomb \
         friction, so a prior that only breaks the rank deficiency (such as the OLS ridge of `1e-8`) lets \
         the noise set them. `rho`, the nominal model's relative accuracy, is chosen on a \
         separate validation trajectory (period {} s, {} samples; neither trained on nor the \
         held-out test below): torque RMS (N m) of the log-Cholesky MAP fit {}; chosen \
         rho = {}.\n",
        e.noise_var,
        p.validation.period,
        ident.validation_samples,
        scores.join(", "),
        e.prior_std
    );
    let _ = writeln!(s, "## Held-out torque prediction (N m RMS per joint, test trajectory)\n");
    held_out_table(&mut s, &ident.rows, &ident.joint_names);
    let _ = writeln!(
        s,
        "\n`relative` = `|tau_pred - tau| / |tau|` over all joints and samples. The true model's \
         row is the floor set by the unmodelled Coulomb friction, the noise and the filtering.\n"
    );
    let _ = writeln!(s, "## Physical consistency per link\n");
    consistency_tables(&mut s, &ident.rows, &ident.joint_names);
    let _ = writeln!(s, "\n## M(q) over {} random postures within the joint limits\n", p.postures);
    mass_table(&mut s, &ident.rows, p.postures);
    let _ = writeln!(s, "\n## Fits\n");
    let _ = writeln!(
        s,
        "Objective `F` = 1/2 |Y theta - tau|^2 over the training samples plus the MAP prior \
         (the same entropic prior for all three fits, so their `F` are comparable and, the \
         problem being convex in `theta`, the virtual and log-Cholesky fits meet at one \
         optimum). The virtual-parameter model is the start with the lower final `F` \
         (`firmware-sim/DESIGN.md` says why there are two).\n"
    );
    let _ = writeln!(s, "| fit | start | iterations | accepted | stop | F at start | F at end |");
    let _ = writeln!(s, "|---|---|---:|---:|---|---:|---:|");
    let winner = match e.virt_start {
        super::estimate::VirtualStart::Nominal => "nominal",
        super::estimate::VirtualStart::LogCholesky => "log-Cholesky solution",
    };
    let fits = [
        ("virtual, LM (the model)", winner, Some(&e.virt)),
        ("virtual, GN + full-Newton LM", "nominal", Some(&e.virt_nominal)),
        ("log-Cholesky, LM (MAP prior)", "nominal", Some(&e.log_chol)),
        ("virtual, gradient descent", "nominal", e.gd.as_ref()),
    ];
    for (name, start, fit) in fits {
        if let Some(f) = fit {
            let r = &f.report;
            let _ = writeln!(
                s,
                "| {name} | {start} | {} | {} | {:?} | {:.6e} | {:.6e} |",
                r.iterations, r.accepted, r.stop, r.initial_cost, r.cost
            );
        }
    }
    let _ = writeln!(s, "\n## Checks\n");
    for line in checks(ident) {
        let _ = writeln!(s, "- {line}");
    }
    if let Some(c) = comparison {
        let _ = writeln!(s, "\n## Controllers 3, 4, 6-8 on the identified models\n");
        comparison_table(&mut s, c);
    } else {
        let _ = writeln!(
            s,
            "\nThe controllers on these models: `cargo xtask identify` (runs controllers 3, 4, 6-8 \
             on every identified model), or `cargo xtask paper --model ols --controllers 3,4,6-8`."
        );
    }
    s
}

/// The must-hold conditions, one line each, `PASS`/`FAIL` first.
pub fn checks<const N: usize>(ident: &Identification<N>) -> Vec<String> {
    let mut out = Vec::new();
    let mark = |ok: bool| if ok { "PASS" } else { "FAIL" };
    let Some(ols) = ident.row("OLS") else { return out };
    for (name, full) in [("virtual", false), ("log-Cholesky", true)] {
        let Some(r) = ident.row(name) else { continue };
        let consistent = if full {
            super::evaluate::fully_consistent(&r.links)
        } else {
            r.links.iter().all(|c| c.semidefinite(TOL))
        };
        let what = if full {
            "m > 0, I_com > 0, triangle inequalities, pseudo-inertia > 0"
        } else {
            "m > 0, I_com >= 0, d >= 0 (what the parametrisation guarantees)"
        };
        out.push(format!("{} {name}: every link {what}", mark(consistent)));
        let m = &r.mass;
        out.push(format!(
            "{} {name}: M(q) positive definite at all {} postures (min eig {:.3e})",
            mark(m.not_positive_definite == 0 && m.min_eigenvalue > 0.0),
            m.postures,
            m.min_eigenvalue
        ));
        let ratio = r.held_out.relative / ols.held_out.relative;
        out.push(format!(
            "{} {name}: held-out relative RMS {:.4} = {ratio:.3} x OLS's {:.4} (must be <= 1.1)",
            mark(ratio <= 1.1),
            r.held_out.relative,
            ols.held_out.relative
        ));
    }
    let m = &ols.mass;
    out.push(format!(
        "info OLS: M(q) not positive definite at {} of {} postures (min eig {:.3e}); links: {}",
        m.not_positive_definite,
        m.postures,
        m.min_eigenvalue,
        ols.links.iter().map(verdict).collect::<Vec<_>>().join("; ")
    ));
    out
}
