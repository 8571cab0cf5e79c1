//! `taskspace-firmware-c5-m6`: controller 5 alone at task dimension `M = 6` through the servo
//! loop, checked against the host's torques (see [`taskspace_firmware::single`]): the
//! single-controller image.
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use taskspace_firmware::{app, replay::Arm, replay::N, single::Only};
use taskspace_servo::ServoLoop;

#[entry]
fn main() -> ! {
    // cortex-m-rt turns this into a `&'static mut`: the servo loop stays off the stack.
    static mut SERVO: MaybeUninit<ServoLoop<f32, N, Only<5, 6>, Arm>> = MaybeUninit::uninit();
    app::exit(app::run_single(SERVO))
}
