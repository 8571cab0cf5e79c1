//! Text output over semihosting without `core::fmt`: strings and unsigned integers only,
//! so the image carries no float formatting and no formatting machinery at all.
use cortex_m_semihosting::hio::{self, HostStream};

/// The host's standard output (silently absent if the debugger refuses to open it).
pub struct Out(Option<HostStream>);

impl Out {
    /// Opens the host's standard output.
    pub fn new() -> Self {
        Self(hio::hstdout().ok())
    }

    /// Writes `s`.
    pub fn str(&mut self, s: &str) -> &mut Self {
        self.bytes(s.as_bytes())
    }

    /// Writes `b`. Out of line: one semihosting call site for every piece of the output.
    #[inline(never)]
    fn bytes(&mut self, b: &[u8]) -> &mut Self {
        if let Some(h) = self.0.as_mut() {
            let _ = h.write_all(b);
        }
        self
    }

    /// Writes `n` in decimal.
    pub fn u32(&mut self, n: u32) -> &mut Self {
        let mut buf = [b'0'; 10];
        let (mut n, mut len) = (n, 0);
        for slot in buf.iter_mut().rev() {
            *slot = b'0' + (n % 10) as u8;
            n /= 10;
            len += 1;
            if n == 0 {
                break;
            }
        }
        self.bytes(buf.get(buf.len() - len..).unwrap_or(&[]))
    }

    /// Writes `key=n` preceded by a space.
    pub fn kv(&mut self, key: &str, n: u32) -> &mut Self {
        self.str(" ").str(key).str("=").u32(n)
    }
}

impl Default for Out {
    fn default() -> Self {
        Self::new()
    }
}
