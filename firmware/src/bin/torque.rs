//! `taskspace-firmware-torque`: the seven joint torque loops (`taskspace-torque`) over recorded
//! inputs, checked against the host's currents (see [`taskspace_firmware::torque`]).
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use taskspace_firmware::{app, torque::Loops};

#[entry]
fn main() -> ! {
    // cortex-m-rt turns this into a `&'static mut`: the loops stay off the stack.
    static mut LOOPS: MaybeUninit<Loops> = MaybeUninit::uninit();
    app::exit(app::run_torque(LOOPS))
}
