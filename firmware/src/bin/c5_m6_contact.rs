//! `taskspace-firmware-c5-m6-contact`: controller 5 alone at task dimension `M = 6` through the
//! servo loop with the momentum observer and collision detection on, checked against the host's
//! torques (see [`taskspace_firmware::contact`]): the contact image.
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use taskspace_firmware::{app, contact};

#[entry]
fn main() -> ! {
    // cortex-m-rt turns this into a `&'static mut`: the servo loop stays off the stack.
    static mut SERVO: MaybeUninit<contact::Servo<5, 6>> = MaybeUninit::uninit();
    app::exit(app::run_contact(SERVO))
}
