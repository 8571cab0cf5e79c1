//! `taskspace-firmware-link-m6`: the servo loop at task dimension `M = 6` driven by bus cycles
//! on UART0 (see [`taskspace_firmware::link`]).
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use taskspace_firmware::{app, link};

#[entry]
fn main() -> ! {
    // cortex-m-rt turns this into a `&'static mut`: the node stays off the stack.
    static mut NODE: MaybeUninit<link::LinkNode<6>> = MaybeUninit::uninit();
    app::exit(link::run(NODE))
}
