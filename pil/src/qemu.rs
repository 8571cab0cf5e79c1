//! The firmware image as the controller: `qemu-system-arm` (`mps2-an386`, Cortex-M4F)
//! with UART0 on a Unix socket this process listens on, semihosting for the image's
//! report, `-icount shift=0,align=off,sleep=off` (guest time counts instructions, so the
//! guest's run does not depend on host speed), and the instruction-count plugin of
//! `firmware/tools/qemu-insn` counting each cycle between the image's `probe_start` and
//! `probe_stop`.
//!
//! Lockstep: [`Qemu::exchange`] writes one cycle and reads up to the reply's delimiter; the
//! image does nothing between cycles but wait for bytes, so the byte streams, and with
//! them the run, are the same on every host. A reply that does not come within
//! [`TIMEOUT`] is an error, as is a QEMU that exits early.
use crate::controller::Controller;
use std::io::{Read, Write};
use std::os::unix::net::{UnixListener, UnixStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Longest wait for QEMU to connect or to reply.
pub const TIMEOUT: Duration = Duration::from_secs(20);

/// A running image.
pub struct Qemu {
    child: Child,
    stream: UnixStream,
    socket: PathBuf,
    stdout: Option<JoinHandle<String>>,
    stderr: Option<JoinHandle<String>>,
}

/// What the image and the plugin printed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Transcript {
    /// The image's semihosting output.
    pub stdout: String,
    /// The plugin's window lines (and any QEMU messages).
    pub stderr: String,
    /// Whether QEMU exited with success.
    pub success: bool,
}

fn drain<R: Read + Send + 'static>(r: Option<R>) -> Option<JoinHandle<String>> {
    let mut r = r?;
    Some(std::thread::spawn(move || {
        let mut s = String::new();
        let _ = r.read_to_string(&mut s);
        s
    }))
}

/// The address of symbol `name` in `elf` (`arm-none-eabi-nm`).
pub fn symbol(elf: &Path, name: &str) -> Result<String, String> {
    let out = Command::new("arm-none-eabi-nm")
        .arg(elf)
        .output()
        .map_err(|e| format!("could not start arm-none-eabi-nm: {e}"))?;
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.len() == 3 && w[2] == name).then(|| format!("0x{}", w[0]))
        })
        .ok_or_else(|| format!("{} has no symbol {name}", elf.display()))
}

/// The plugin, compiled from `source` into the temporary directory when missing or older.
pub fn plugin(source: &Path) -> Result<PathBuf, String> {
    let so = std::env::temp_dir().join("libinsncount.so");
    let fresh = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    if fresh(&so).is_none() || fresh(&so) < fresh(source) {
        let status = Command::new("gcc")
            .args(["-O2", "-shared", "-fPIC", "-o"])
            .arg(&so)
            .arg(source)
            .status()
            .map_err(|e| format!("could not start gcc: {e}"))?;
        if !status.success() {
            return Err(format!("gcc failed on {}", source.display()));
        }
    }
    Ok(so)
}

impl Qemu {
    /// Starts `elf` with the plugin `so` and waits for it to connect.
    pub fn start(elf: &Path, so: &Path) -> Result<Self, String> {
        let (start, stop) = (symbol(elf, "probe_start")?, symbol(elf, "probe_stop")?);
        static NEXT: AtomicU64 = AtomicU64::new(0);
        let socket = std::env::temp_dir().join(format!(
            "taskspace-pil-{}-{}.sock",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_file(&socket);
        let listener =
            UnixListener::bind(&socket).map_err(|e| format!("{}: {e}", socket.display()))?;
        listener.set_nonblocking(true).map_err(|e| e.to_string())?;
        let mut child = Command::new("qemu-system-arm")
            .args(["-cpu", "cortex-m4", "-machine", "mps2-an386", "-display", "none"])
            .args(["-monitor", "none", "-semihosting-config", "enable=on,target=native"])
            .args(["-icount", "shift=0,align=off,sleep=off"])
            .arg("-serial")
            .arg(format!("unix:{}", socket.display()))
            .arg("-plugin")
            .arg(format!("{},start={start},stop={stop}", so.display()))
            .arg("-kernel")
            .arg(elf)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("could not start qemu-system-arm: {e}"))?;
        let (stdout, stderr) = (drain(child.stdout.take()), drain(child.stderr.take()));
        let t0 = Instant::now();
        let stream = loop {
            match listener.accept() {
                Ok((s, _)) => break s,
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                    if let Ok(Some(status)) = child.try_wait() {
                        return Err(format!("qemu-system-arm exited before connecting ({status})"));
                    }
                    if t0.elapsed() > TIMEOUT {
                        let _ = child.kill();
                        return Err("qemu-system-arm did not connect to the link socket".into());
                    }
                    std::thread::sleep(Duration::from_millis(5));
                }
                Err(e) => return Err(format!("link socket: {e}")),
            }
        };
        let _ = std::fs::remove_file(&socket);
        stream.set_nonblocking(false).map_err(|e| e.to_string())?;
        stream.set_read_timeout(Some(TIMEOUT)).map_err(|e| e.to_string())?;
        Ok(Self { child, stream, socket, stdout, stderr })
    }

    /// Sends the last cycle (the image then ends its run) and collects what it printed.
    pub fn finish(mut self, last: &[u8]) -> Result<Transcript, String> {
        self.stream.write_all(last).map_err(|e| format!("link write: {e}"))?;
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = self.child.try_wait().map_err(|e| e.to_string())? {
                break s;
            }
            if t0.elapsed() > TIMEOUT {
                let _ = self.child.kill();
                return Err("the image did not end after the end-of-run setpoint".into());
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let join =
            |h: Option<JoinHandle<String>>| h.and_then(|h| h.join().ok()).unwrap_or_default();
        Ok(Transcript {
            stdout: join(self.stdout.take()),
            stderr: join(self.stderr.take()),
            success: status.success(),
        })
    }
}

impl Controller for Qemu {
    fn exchange(&mut self, down: &[u8]) -> Result<Vec<u8>, String> {
        self.stream.write_all(down).map_err(|e| format!("link write: {e}"))?;
        let mut reply = Vec::with_capacity(64);
        let mut byte = [0u8; 1];
        loop {
            match self.stream.read(&mut byte) {
                Ok(1) => {
                    reply.push(byte[0]);
                    if byte[0] == 0 {
                        return Ok(reply);
                    }
                }
                Ok(_) => return Err("the image closed the link".into()),
                Err(e) => return Err(format!("no reply from the image: {e}")),
            }
        }
    }
}

impl Drop for Qemu {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
        let _ = std::fs::remove_file(&self.socket);
    }
}

/// The plugin's per-window instruction counts, in order.
pub fn windows(stderr: &str) -> Vec<u64> {
    stderr
        .lines()
        .filter(|l| l.starts_with("insncount: window"))
        .filter_map(|l| l.split_whitespace().find_map(|w| w.strip_prefix("insns=")?.parse().ok()))
        .collect()
}

/// `key=value` of the image's `link` line.
pub fn field(stdout: &str, key: &str) -> Option<u64> {
    let line = stdout.lines().find(|l| l.starts_with("link "))?;
    line.split_whitespace().find_map(|w| w.strip_prefix(key)?.strip_prefix('=')?.parse().ok())
}

/// Flash of `elf` (bytes): vector table, `.text`, `.rodata` and `.data`, from
/// `arm-none-eabi-size -A` (what `cargo xtask firmware` counts).
pub fn flash(elf: &Path) -> Result<u64, String> {
    let out = Command::new("arm-none-eabi-size")
        .arg("-A")
        .arg(elf)
        .output()
        .map_err(|e| format!("could not start arm-none-eabi-size: {e}"))?;
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| {
            let mut w = l.split_whitespace();
            let (name, size) = (w.next()?, w.next()?.parse::<u64>().ok()?);
            [".vector_table", ".text", ".rodata", ".data"].contains(&name).then_some(size)
        })
        .sum())
}
