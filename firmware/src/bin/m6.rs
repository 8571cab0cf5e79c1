//! `taskspace-firmware-m6`: the eight controllers at task dimension `M = 6` through the servo
//! loop, checked against the host's torques (see [`taskspace_firmware::app`]).
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use taskspace_firmware::{app, replay::Servo};

#[entry]
fn main() -> ! {
    // cortex-m-rt turns this into a `&'static mut`: the servo loop stays off the stack.
    static mut SERVO: MaybeUninit<Servo<6>> = MaybeUninit::uninit();
    app::exit(app::run(SERVO))
}
