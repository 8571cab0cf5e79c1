//! Polled driver of UART0 of `mps2-an386`, an ARM CMSDK APB UART at `0x4000_4000` (QEMU
//! connects it to its first `-serial` chardev).
//!
//! Registers (CMSDK APB UART, ARM DDI 0479): `DATA` (+0x00), `STATE` (+0x04: bit 0 TX
//! buffer full, bit 1 RX buffer full), `CTRL` (+0x08: bit 0 TX enable, bit 1 RX enable),
//! `BAUDDIV` (+0x10, at least 16). One byte of buffering each way; no interrupts, the
//! link loop polls.
#![allow(unsafe_code)]

const BASE: usize = 0x4000_4000;
const DATA: *mut u32 = BASE as *mut u32;
const STATE: *mut u32 = (BASE + 0x04) as *mut u32;
const CTRL: *mut u32 = (BASE + 0x08) as *mut u32;
const BAUDDIV: *mut u32 = (BASE + 0x10) as *mut u32;
const TX_FULL: u32 = 1;
const RX_FULL: u32 = 1 << 1;

fn read(reg: *mut u32) -> u32 {
    // SAFETY: `reg` is one of the UART's word-aligned registers, always mapped on this
    // board; a volatile read has no other effect than the device's documented one.
    unsafe { core::ptr::read_volatile(reg) }
}

fn write(reg: *mut u32, value: u32) {
    // SAFETY: as in `read`; the image is single-threaded with interrupts off, so nothing
    // else touches the UART.
    unsafe { core::ptr::write_volatile(reg, value) }
}

/// UART0, enabled both ways.
pub struct Uart(());

impl Uart {
    /// Sets the divider to its minimum (QEMU does not model the bit time) and enables
    /// transmitter and receiver.
    pub fn new() -> Self {
        write(BAUDDIV, 16);
        write(CTRL, 0b11);
        Self(())
    }

    /// Waits for and returns the next received byte.
    pub fn read_byte(&mut self) -> u8 {
        while read(STATE) & RX_FULL == 0 {}
        (read(DATA) & 0xff) as u8
    }

    /// Sends `bytes`, waiting for room before each.
    pub fn write_all(&mut self, bytes: &[u8]) {
        for &b in bytes {
            while read(STATE) & TX_FULL != 0 {}
            write(DATA, u32::from(b));
        }
    }
}

impl Default for Uart {
    fn default() -> Self {
        Self::new()
    }
}
