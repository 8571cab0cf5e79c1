//! The board's interrupt vectors: the 32 external interrupts of QEMU's MPS2 AN386 model
//! (`num-irq` 32 in QEMU's `hw/arm/mps2.c`), each to cortex-m-rt's `DefaultHandler`.
//!
//! cortex-m-rt without its `device` feature links a table for the architecture's maximum
//! of 240 (960 bytes of flash); with it, the table is the device's, given here (128 bytes).
//! The images enable no interrupt (the UART is polled), so no entry is ever taken.
#![allow(unsafe_code)]

extern "C" {
    /// cortex-m-rt's handler of every vector the image does not define.
    fn DefaultHandler();
}

/// The interrupt part of the vector table (cortex-m-rt's `link.x` places the section).
// SAFETY of the attributes: the symbol name and section are the ones cortex-m-rt's linker
// script expects of a device crate, and nothing else defines them.
#[link_section = ".vector_table.interrupts"]
#[no_mangle]
pub static __INTERRUPTS: [unsafe extern "C" fn(); 32] = [DefaultHandler; 32];
