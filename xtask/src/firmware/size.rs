//! An image's sections (`arm-none-eabi-size -A`) and symbols (`arm-none-eabi-nm -S -C`):
//! flash, RAM, the test vector's share, software double precision.
use super::tools::output;
use std::path::Path;
use std::process::Command;

/// Flash and RAM of an ELF from `arm-none-eabi-size -A` (bytes), and the share of the
/// embedded test vector (`frames::*` symbols, from `arm-none-eabi-nm -S`).
#[derive(Debug, Default, PartialEq)]
pub struct Sizes {
    pub text: u64,
    pub rodata: u64,
    pub data: u64,
    pub bss: u64,
    pub test_vector: u64,
}

impl Sizes {
    pub fn flash(&self) -> u64 {
        self.text + self.rodata + self.data
    }
    pub fn ram(&self) -> u64 {
        self.data + self.bss
    }
}

fn parse_sizes(out: &str) -> Sizes {
    let mut s = Sizes::default();
    for line in out.lines() {
        let mut w = line.split_whitespace();
        let (Some(name), Some(size)) = (w.next(), w.next().and_then(|x| x.parse::<u64>().ok()))
        else {
            continue;
        };
        match name {
            ".vector_table" | ".text" => s.text += size,
            ".rodata" => s.rodata += size,
            ".data" => s.data += size,
            ".bss" | ".uninit" => s.bss += size,
            _ => {}
        }
    }
    s
}

/// Total size of the symbols of the test vectors (modules `frames` and `torque_frames`) in
/// `nm -S -C` output.
fn test_vector_bytes(nm: &str) -> u64 {
    nm.lines()
        .filter(|l| {
            l.contains("taskspace_firmware::frames::")
                || l.contains("taskspace_firmware::torque_frames::")
        })
        .filter_map(|l| u64::from_str_radix(l.split_whitespace().nth(1)?, 16).ok())
        .sum()
}

/// The software double-precision routines (compiler-rt / libgcc names) among the symbols of
/// `nm -S -C` output: the Cortex-M4F's FPU is single precision, so any of them means `f64`
/// arithmetic somewhere in the image.
pub fn soft_double(nm: &str) -> Vec<String> {
    const ROUTINES: [&str; 22] = [
        "__aeabi_dadd",
        "__aeabi_dsub",
        "__aeabi_drsub",
        "__aeabi_dmul",
        "__aeabi_ddiv",
        "__aeabi_d2f",
        "__aeabi_f2d",
        "__aeabi_d2iz",
        "__aeabi_d2uiz",
        "__aeabi_d2lz",
        "__aeabi_d2ulz",
        "__aeabi_i2d",
        "__aeabi_ui2d",
        "__aeabi_l2d",
        "__aeabi_ul2d",
        "__aeabi_dcmpeq",
        "__aeabi_dcmplt",
        "__aeabi_dcmpun",
        "__adddf3",
        "__muldf3",
        "__divdf3",
        "__extendsfdf2",
    ];
    let mut found: Vec<String> = nm
        .lines()
        .filter_map(|l| l.split_whitespace().last())
        .filter(|name| ROUTINES.contains(name))
        .map(String::from)
        .collect();
    found.sort();
    found.dedup();
    found
}

/// The sections of `elf`, and the software double-precision routines linked into it.
pub fn read(elf: &Path) -> Result<(Sizes, Vec<String>), String> {
    let size_out =
        output(Command::new("arm-none-eabi-size").arg("-A").arg(elf), "arm-none-eabi-size")?;
    let mut sizes = parse_sizes(&String::from_utf8_lossy(&size_out.stdout));
    let nm =
        output(Command::new("arm-none-eabi-nm").args(["-S", "-C"]).arg(elf), "arm-none-eabi-nm")?;
    let nm = String::from_utf8_lossy(&nm.stdout);
    sizes.test_vector = test_vector_bytes(&nm);
    Ok((sizes, soft_double(&nm)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_from_size_a() {
        let s = parse_sizes(
            "taskspace-firmware  :\nsection size addr\n.vector_table 1024 0\n.text 50000 1024\n\
             .rodata 9000 51024\n.data 16 536870912\n.bss 14000 536870928\n.uninit 0 0\n\
             .debug_info 99999 0\nTotal 1\n",
        );
        assert_eq!((s.flash(), s.ram()), (1024 + 50000 + 9000 + 16, 14016));
        let nm =
            "00001000 00000e00 r taskspace_firmware::frames::TAU_M3\n00002000 00000010 T main\n\
                  00003000 00000100 R taskspace_firmware::frames::MODEL\n\
                  00004000 00000020 R taskspace_firmware::torque_frames::INPUTS\n";
        assert_eq!(test_vector_bytes(nm), 0xe00 + 0x100 + 0x20);
    }
}
