//! The reports `firmware.{md,csv}` of measured images: the instruction and stack table, the
//! host comparison, the sections, and the budget table of [`super::budgets`].
use super::budgets::{self, Measured};
use super::image::Image;
use super::motion::{self, Probe};
use super::qemu::Case;
use crate::cargo::root;
use std::path::Path;
use taskspace_control::ControllerKind;

/// The name of controller `n` (`taskspace_control::ControllerKind::name`); case 0 of an
/// image is its `compute_all` alone.
fn controller_name(n: u64) -> &'static str {
    if n == TORQUE {
        return "torque loops, 7 joints";
    }
    u8::try_from(n)
        .ok()
        .and_then(ControllerKind::from_number)
        .map_or("compute_all only", ControllerKind::name)
}

/// The pseudo controller number of the torque-loop case in [`controller_name`].
const TORQUE: u64 = u64::MAX;

/// The controller cases of the eight-controller images, in table order (m = 3, then m = 6).
fn laws(images: &[Image]) -> impl Iterator<Item = &Case> {
    images
        .iter()
        .filter(|i| !i.single && !i.generic)
        .flat_map(|i| i.run.cases.iter().filter(|c| c.controller > 0))
}

/// The case of the comparison images (generic model) with the controller and `m` of `c`.
fn generic_of<'a>(images: &'a [Image], c: &Case) -> Option<&'a Case> {
    images
        .iter()
        .filter(|i| i.generic)
        .flat_map(|i| &i.run.cases)
        .find(|g| g.controller == c.controller && g.m == c.m)
}

/// The controller cases of every image (the host comparison covers them all).
fn all_laws(images: &[Image]) -> impl Iterator<Item = &Case> {
    images.iter().flat_map(|i| i.run.cases.iter().filter(|c| c.controller > 0))
}

/// What the budgets read, from the images' runs and sections (not the comparison images')
/// and the motion probe's run.
fn measured(images: &[Image], probe: Option<&Probe>) -> Measured {
    let c5 = laws(images).find(|c| c.controller == 5 && c.m == 6).map_or(0, Case::max_insns);
    let worst = laws(images)
        .filter(|c| c.m == 6)
        .map(|c| (c.controller, c.max_insns()))
        .max_by_key(|w| w.1)
        .unwrap_or_default();
    let shipped = || images.iter().filter(|i| !i.generic);
    let stack = shipped().flat_map(|i| &i.run.cases).map(|c| c.stack).max().unwrap_or(0);
    let flash = |i: &Image| (i.label(), i.sizes.flash());
    let torque = torque_case(images).map(Case::max_insns);
    let contact = || shipped().find(|i| i.contact);
    Measured {
        insns_c5_m6: c5,
        insns_worst_m6: worst,
        tick_stack: stack,
        soft_double: images.iter().map(|i| i.soft_double.len() as u64).sum(),
        flash_each: shipped().filter(|i| !i.single && !i.is_torque()).map(flash).collect(),
        flash_single: shipped().find(|i| i.single && !i.contact).map(flash),
        motion: probe.map(|p| (p.sample(), p.replan)),
        insns_torque: torque,
        insns_contact: contact().and_then(|i| i.run.cases.first()).map(Case::max_insns),
        flash_contact: contact().map(flash),
    }
}

/// The torque-loop case, if its image was measured.
fn torque_case(images: &[Image]) -> Option<&Case> {
    images.iter().flat_map(|i| &i.run.cases).find(|c| c.torque)
}

/// Servo rate of the task controller and rate of the torque loops (Hz), and the clock of the
/// Cortex-M4F the load is stated for (Hz).
const LOAD_RATES: (u64, u64, u64) = (500, 5000, 168_000_000);

/// The torque loops' host comparison and the CPU load of controller 5 (m = 6) at the servo
/// rate with the torque loops at theirs, from the instruction counts.
fn torque_paragraph(images: &[Image], c5: u64) -> Option<String> {
    let t = torque_case(images)?;
    let exact = if t.inexact == 0 {
        format!("bit-identical (`f32::to_bits`) at all {} ticks", t.ticks)
    } else {
        format!("{} of {} ticks not bit-identical (`f32::to_bits`)", t.inexact, t.ticks)
    };
    let (servo, torque, clock) = LOAD_RATES;
    let load = |insns: u64, rate: u64| 100.0 * (insns * rate) as f64 / clock as f64;
    let (lc, lt) = (load(c5, servo), load(t.max_insns(), torque));
    Some(format!(
        "The torque-loop image runs the seven joint torque loops of `taskspace-torque` \
         (`TorqueLoops<f32, 7>`: PI, velocity compensation with pressure feedback, anti-windup, \
         status) on inputs recorded from the physical actuators on the bench, gains derived on \
         the target; host vs target currents and statuses: {exact}, {} mismatching ticks. \
         CPU load of a {} MHz Cortex-M4F running controller 5 at m = 6 at {servo} Hz ({c5} \
         instructions per tick) and the torque loops at {torque} Hz ({} instructions per tick of \
         all seven joints): {lc:.1} % + {lt:.1} % = {:.1} %, counted as instructions x rate / \
         clock, i.e. from instruction counts, not cycles (wait states, FPU divide and square \
         root latencies and interrupt entry come on top).",
        t.mismatches,
        clock / 1_000_000,
        t.max_insns(),
        lc + lt
    ))
}

fn csv(images: &[Image]) -> String {
    let mut s = String::from(
        "controller,m,instructions_per_tick,stack_bytes,instructions_per_tick_generic\n",
    );
    for c in laws(images) {
        let generic = generic_of(images, c).map_or(String::new(), |g| g.max_insns().to_string());
        s.push_str(&format!("{},{},{},{},{generic}\n", c.controller, c.m, c.max_insns(), c.stack));
    }
    s
}

/// The host comparison: exact ticks (equal `f32` bits), else the largest relative difference.
fn host_comparison(images: &[Image]) -> String {
    let ticks: u64 = all_laws(images).map(|c| c.ticks).sum();
    let inexact: u64 = all_laws(images).map(|c| c.inexact).sum();
    let worst = all_laws(images).map(|c| c.max_rel_e9).max().unwrap_or(0);
    let mism: u64 = all_laws(images).map(|c| c.mismatches).sum();
    let exactness = if inexact == 0 {
        format!("bit-identical (`f32::to_bits`) at all {ticks} ticks")
    } else {
        let rel =
            if worst == 0 { "below 1e-9".into() } else { format!("{:.1e}", worst as f64 * 1e-9) };
        format!("{inexact} of {ticks} ticks not bit-identical (`f32::to_bits`), largest relative difference {rel}")
    };
    format!(
        "Host vs target torques: {exactness}; tolerance 1e-4 of the tick's largest torque; \
         {mism} mismatching ticks."
    )
}

/// The first paragraphs of `results/firmware.md`.
pub const INTRO: &str = "# Firmware on a Cortex-M4F (QEMU mps2-an386)\n\n\
         Written by `cargo xtask firmware`. Two images (`firmware/`, `thumbv7em-none-eabihf`, \
         opt-level 3, fat LTO, `panic = \"abort\"`), one per task dimension m = 3 and 6, each \
         with all eight controllers, a third with controller 5 alone at m = 6 and a fourth with \
         the same and the momentum observer and collision detection on in the servo loop \
         (the contact image: observer gains and thresholds derived on the target in `f32` by \
         the rules of `taskspace-contact`, the thresholds over the residual of a calibration \
         pass of the contact-free frames), replay \
         recorded sensor frames through the servo loop and check the torques against the \
         host's `f32` results; a fifth runs the seven joint torque loops alone on recorded \
         inputs and checks the valve currents likewise. Instructions are guest \
         instructions counted exactly by a QEMU TCG plugin between `probe_start` and \
         `probe_stop` around each servo tick (sensor read, velocity estimate, controller \
         tick, saturation, actuator write) and each torque-loop tick, the maximum over the frames; QEMU has no timing \
         model, so these are instructions, not cycles. Stack: painted below the stack \
         pointer before the ticks, the deepest overwritten word after them (the tick's own \
         call frame included).\n\n";

/// The report of `images` and the motion probe, after the paragraphs `intro`; `arm` names
/// whose generated code the images run ("the built-in arm's").
pub fn markdown(intro: &str, arm: &str, images: &[Image], probe: Option<&Probe>) -> String {
    let mut s = String::from(intro);
    let frames = images.first().map_or(0, |i| i.run.frames);
    s.push_str(&format!("Frames per case: {frames}.\n\n"));
    let compare = images.iter().any(|i| i.generic);
    if compare {
        s.push_str(&format!(
            "Instructions with {arm} generated kinematics and dynamics (what the images run), \
             and with the generic algorithms (feature `generic-model`, the same images \
             otherwise):\n\n"
        ));
        s.push_str("| controller | name | m | instructions per tick (max) | mean | generic model (max) | stack bytes |\n");
        s.push_str("|---|---|---|---|---|---|---|\n");
    } else {
        s.push_str(
            "| controller | name | m | instructions per tick (max) | mean | stack bytes |\n",
        );
        s.push_str("|---|---|---|---|---|---|\n");
    }
    let row = |s: &mut String, c: &Case, g: Option<&Case>, id: String, m: String| {
        let generic = match (compare, g) {
            (true, Some(g)) => format!(" {} |", g.max_insns()),
            (true, None) => " - |".to_string(),
            (false, _) => String::new(),
        };
        s.push_str(&format!(
            "| {id} | {} | {m} | {} | {} |{generic} {} |\n",
            controller_name(if c.torque { TORQUE } else { c.controller }),
            c.max_insns(),
            c.mean_insns(),
            c.stack
        ));
    };
    for c in laws(images) {
        row(&mut s, c, generic_of(images, c), c.controller.to_string(), c.m.to_string());
    }
    for i in images.iter().filter(|i| i.single) {
        for c in &i.run.cases {
            let (id, m) = (c.controller.to_string(), format!("{} (image {})", c.m, i.label()));
            row(&mut s, c, None, id, m);
        }
    }
    if let Some(c) = torque_case(images) {
        row(&mut s, c, None, "-".into(), "(image torque loops)".into());
    }
    for i in images.iter().filter(|i| !i.generic && !i.single && !i.is_torque()) {
        for c in i.run.cases.iter().filter(|c| c.controller == 0) {
            let g = images
                .iter()
                .filter(|g| g.generic && g.run.m == i.run.m)
                .flat_map(|g| g.run.cases.iter().find(|c| c.controller == 0))
                .next();
            row(&mut s, c, g, "-".into(), format!("(image m = {})", i.run.m));
        }
    }
    s.push_str(&format!("\n{}\n\n", host_comparison(images)));
    if let Some(p) = torque_paragraph(images, measured(images, probe).insns_c5_m6) {
        s.push_str(&format!("{p}\n\n"));
    }
    s.push_str("| image | flash | .text (+ vectors) | .rodata | of which test vector | RAM (.data + .bss) | stack high-water, whole run | stack at the first case |\n");
    s.push_str("|---|---|---|---|---|---|---|---|\n");
    for i in images {
        let z = &i.sizes;
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
            i.label(),
            z.flash(),
            z.text,
            z.rodata,
            z.test_vector,
            z.ram(),
            i.run.stack_image,
            i.run.stack_init
        ));
    }
    s.push_str(
        "\nBytes. Flash is `.vector_table + .text + .rodata + .data`; the test vector is the \
         embedded model, frames and host torques; RAM holds the servo loop (a static), the \
         stack comes on top. The whole run's stack high-water is set by the setup of each \
         case (the servo loop, some 6 KB, is built on the stack and moved into its static), \
         not by the ticks. All images are linked against the `panic-never` crate's panic \
         handler, a function that does not exist: they link, so no panic path is reachable \
         anywhere in them.\n\n",
    );
    let doubles: Vec<&str> =
        images.iter().flat_map(|i| i.soft_double.iter().map(String::as_str)).collect();
    s.push_str(&format!(
        "Software double-precision routines (`__aeabi_d*`, `__*df3`, ...) linked: {}. The \
         FPU is single precision, so the `f32` path, tick and setup, runs on it alone.\n\n",
        if doubles.is_empty() { "none".to_string() } else { doubles.join(", ") }
    ));
    if let Some(p) = probe {
        s.push_str(&motion::section(p));
    }
    s.push_str(&budgets::table(&budgets::checks(&measured(images, probe))));
    s
}

/// Writes `firmware.{md,csv}` of `images` and the motion probe into `out` (see [`markdown`]
/// for `intro` and `arm`); an error for a failed run, and with `strict` for a missed
/// enforced budget.
pub fn report(
    intro: &str,
    arm: &str,
    images: &[Image],
    probe: Option<&Probe>,
    failed_runs: &[String],
    out: &Path,
    strict: bool,
) -> Result<(), String> {
    let md = markdown(intro, arm, images, probe);
    println!("\n{md}");
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    for (name, text) in [("firmware.md", md.clone()), ("firmware.csv", csv(images))] {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))?;
        println!("wrote {}", p.strip_prefix(root()).unwrap_or(&p).display());
    }
    if !failed_runs.is_empty() {
        return Err(format!(
            "the firmware image(s) {} reported a torque mismatch or a fault (see above)",
            failed_runs.join(", ")
        ));
    }
    let failed = budgets::failures(&budgets::checks(&measured(images, probe)));
    if strict && !failed.is_empty() {
        return Err(format!("budgets exceeded: {}", failed.join("; ")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::super::qemu::parse;
    use super::super::qemu::tests::{ERR, OUT};
    use super::super::size::{soft_double, Sizes};
    use super::*;

    #[test]
    fn csv_has_a_row_per_controller_case() {
        let images = [Image { run: parse(OUT, ERR).unwrap(), ..Image::default() }];
        assert_eq!(
            csv(&images),
            "controller,m,instructions_per_tick,stack_bytes,instructions_per_tick_generic\n\
             5,6,120,3000,\n"
        );
    }

    #[test]
    fn the_names_are_the_controllers_own() {
        for k in ControllerKind::ALL {
            assert_eq!(controller_name(u64::from(k.number())), k.name());
        }
        assert_eq!(controller_name(0), "compute_all only");
    }

    #[test]
    fn bit_identity_is_the_bits() {
        let mut images = [Image { run: parse(OUT, ERR).unwrap(), ..Image::default() }];
        let text = host_comparison(&images);
        assert!(
            text.contains("1 of 2 ticks not bit-identical") && text.contains("7.0e-9"),
            "{text}"
        );
        images[0].run.cases[0].inexact = 0;
        assert!(host_comparison(&images).contains("bit-identical (`f32::to_bits`) at all 2"));
        assert!(parse(&OUT.replace(" inexact=1", ""), ERR).is_err(), "exactness must be reported");
    }

    #[test]
    fn the_torque_image_has_its_row_load_and_budget() {
        let out = "taskspace-firmware m=0 frames=8 tolerance_e9=100000\n\
                   torque joints=7 ticks=1 mismatches=0 inexact=0 max_rel_e9=0 stack=76 status=0 healthy=1\n\
                   stack image=600 init=148\nresult ok\n";
        let torque = parse(out, "insncount: window 0: insns=1344 est_m4_cycles=1\n").unwrap();
        let images = [
            Image { run: parse(OUT, ERR).unwrap(), ..Image::default() },
            Image { run: torque, ..Image::default() },
        ];
        let md = markdown(INTRO, "the built-in arm's", &images, None);
        assert!(
            md.contains("| - | torque loops, 7 joints | (image torque loops) | 1344 | 1344 | 76 |"),
            "{md}"
        );
        // (120 x 500 + 1344 x 5000) / 168e6 = 0.036 % + 4.0 %.
        assert!(md.contains("0.0 % + 4.0 % = 4.0 %"), "{md}");
        assert!(
            md.contains("| instructions per torque-loop tick, 7 joints | 1344 | 1500 |"),
            "{md}"
        );
        assert!(!md.contains("compute_all only | (image torque"), "{md}");
        let m = measured(&images, None);
        assert_eq!((m.insns_torque, m.flash_each.len()), (Some(1344), 1), "no flash row for it");
        assert!(csv(&images).lines().count() == 2, "the CSV keeps the controllers only");
    }

    #[test]
    fn budgets_read_the_images() {
        let run = parse(OUT, ERR).unwrap();
        let small = Sizes { text: 100, ..Sizes::default() };
        let mut images = vec![Image { run, sizes: small, ..Image::default() }];
        let single = Image { single: true, run: parse(OUT, ERR).unwrap(), ..Image::default() };
        images.push(single);
        images[1].sizes.text = 200;
        images[1].run.cases[0].stack = 3100;
        let m = measured(&images, None);
        assert_eq!((m.insns_c5_m6, m.insns_worst_m6, m.tick_stack), (120, (5, 120), 3100));
        assert_eq!(m.flash_each, [("m = 6".to_string(), 100)]);
        assert_eq!(m.flash_single, Some(("c5, m = 6".to_string(), 200)));
        images[0].soft_double =
            soft_double("0000e174 00000010 t __aeabi_dmul\n00001 T __aeabi_l2f\n");
        assert_eq!(images[0].soft_double, ["__aeabi_dmul"]);
        assert!(
            budgets::failures(&budgets::checks(&measured(&images, None)))
                .iter()
                .any(|f| f.starts_with("software double")),
            "software f64 is a failure"
        );
        let mut generic =
            Image { generic: true, run: parse(OUT, ERR).unwrap(), ..Image::default() };
        generic.run.cases[0].insns = vec![900, 950];
        generic.run.cases[0].stack = 9000;
        generic.sizes.text = 99_000;
        images.push(generic);
        assert_eq!(
            measured(&images, None).tick_stack,
            3100,
            "the comparison images have no budget"
        );
        assert!(csv(&images).ends_with("5,6,120,3000,950\n"));
        images[0].sizes.text = 70_000;
        let md = markdown(INTRO, "the built-in arm's", &images, None);
        assert!(!md.contains("motion generator"), "no probe, no motion rows");
        let probe = Probe { samples: [600, 590], replan: 40_000, ..Probe::default() };
        let with = markdown(INTRO, "the built-in arm's", &images, Some(&probe));
        assert!(with.contains("| instructions per sample, motion generator, 6 axes | 600 | 800 |"));
        assert!(md.contains("| 5 | simplified | 6 | 120 | 110 | 950 | 3000 |"), "{md}");
        assert!(md.contains("| m = 6, generic model | 99000 |"), "{md}");
        assert!(md.contains("| m = 6 | 70000 |") && md.contains("| c5, m = 6 | 200 |"), "{md}");
        assert!(md.contains("| 5 | simplified | 6 (image c5, m = 6) | 120 | 110 | - |"), "{md}");
        assert_eq!((m.insns_contact, m.flash_contact), (None, None), "no contact image yet");
        let mut contact = Image { single: true, contact: true, ..Image::default() };
        contact.run = parse(OUT, ERR).unwrap();
        contact.run.cases[0].insns = vec![9_400, 9_500];
        contact.sizes.text = 47_000;
        images.push(contact);
        let m = measured(&images, None);
        assert_eq!(m.insns_contact, Some(9_500));
        assert_eq!(m.flash_contact, Some(("c5, m = 6, collision detection".to_string(), 47_000)));
        assert_eq!(m.flash_single, Some(("c5, m = 6".to_string(), 200)), "the single image's");
        assert_eq!(m.insns_c5_m6, 120, "the eight-controller image's");
        let md = markdown(INTRO, "the built-in arm's", &images, None);
        assert!(md.contains("| 5 | simplified | 6 (image c5, m = 6, collision detection) | 9500 |"));
        assert!(md.contains("| instructions per tick, controller 5, m = 6, observer and collision detection on | 9500 | 10000 |"), "{md}");
    }
}
