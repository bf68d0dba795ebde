//! The firmware image as the ECU of one car: QEMU boots the `hil` image
//! (`firmware/hil.sh` builds it) with its first UART on a loopback TCP socket that this side
//! listens on; the bytes of [`crate::ecu::link`] go through that socket. QEMU does not model
//! the UART's line rate, so what the latency measures is the emulated ECU's work and the socket.
//! The firmware's defmt log (semihosting, QEMU's stdout) is kept if `FTIC_HIL_LOG` names a file.

use crate::ecu::link::EcuTransport;
use crate::error::HilError;
use std::io::{ErrorKind, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Where `cargo build --profile release-hil --no-default-features --features board-mps2-an386,hil`
/// in `firmware/` puts the image.
pub fn default_image() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../firmware/target/thumbv7em-none-eabihf/release-hil/ftic-firmware")
}

/// A QEMU running the firmware, connected.
pub struct QemuEcu {
    child: Child,
    stream: TcpStream,
}

/// How long QEMU may take to boot and connect.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(20);

impl QemuEcu {
    /// Boots `image` on QEMU's `machine` (`mps2-an386` or `netduinoplus2`). With `icount`,
    /// QEMU runs with `-icount shift=0` (one instruction per ns of virtual time, so the ECU's
    /// cycle counts are instruction counts; slower).
    pub fn launch(image: &Path, machine: &str, icount: bool) -> Result<QemuEcu, HilError> {
        if !image.is_file() {
            return Err(HilError::ImageMissing(image.to_path_buf()));
        }
        let io = |what: &str, e: std::io::Error| HilError::Io(format!("{what}: {e}"));
        let listener = TcpListener::bind("127.0.0.1:0").map_err(|e| io("bind", e))?;
        let port = listener.local_addr().map_err(|e| io("bind", e))?.port();
        let mut cmd = Command::new("qemu-system-arm");
        cmd.args(["-machine", machine, "-cpu", "cortex-m4"]);
        if icount {
            cmd.args(["-icount", "shift=0,sleep=off"]);
        }
        cmd.args(["-display", "none", "-monitor", "none"])
            .arg("-serial")
            .arg(format!("tcp:127.0.0.1:{port},nodelay=on"))
            .args(["-semihosting-config", "enable=on,target=native", "-kernel"])
            .arg(image)
            .stdin(Stdio::null())
            .stdout(log_file()?)
            .stderr(Stdio::piped());
        let mut child = cmd.spawn().map_err(|e| match e.kind() {
            ErrorKind::NotFound => HilError::QemuMissing,
            _ => io("qemu-system-arm", e),
        })?;
        match accept(&listener, &mut child) {
            Ok(stream) => Ok(QemuEcu { child, stream }),
            Err(e) => {
                let _ = child.kill();
                let _ = child.wait();
                Err(e)
            }
        }
    }
}

/// Where the firmware's defmt log goes: the file named by `FTIC_HIL_LOG` (decode it with
/// `defmt-print -e IMAGE < FILE`), or nowhere.
fn log_file() -> Result<Stdio, HilError> {
    match std::env::var_os("FTIC_HIL_LOG") {
        Some(path) => std::fs::File::create(&path)
            .map(Stdio::from)
            .map_err(|e| HilError::Io(format!("FTIC_HIL_LOG {}: {e}", Path::new(&path).display()))),
        None => Ok(Stdio::null()),
    }
}

/// Waits for QEMU's connection, failing early if it exits.
fn accept(listener: &TcpListener, child: &mut Child) -> Result<TcpStream, HilError> {
    let io = |e: std::io::Error| HilError::Io(format!("socket: {e}"));
    listener.set_nonblocking(true).map_err(io)?;
    let until = Instant::now() + CONNECT_TIMEOUT;
    loop {
        match listener.accept() {
            Ok((stream, _)) => {
                stream.set_nonblocking(false).map_err(io)?;
                stream.set_nodelay(true).map_err(io)?;
                return Ok(stream);
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => {}
            Err(e) => return Err(io(e)),
        }
        if let Ok(Some(status)) = child.try_wait() {
            let mut err = String::new();
            if let Some(mut s) = child.stderr.take() {
                let _ = s.read_to_string(&mut err);
            }
            return Err(HilError::Io(format!(
                "qemu-system-arm exited ({status}) before connecting: {}",
                err.trim()
            )));
        }
        if Instant::now() > until {
            return Err(HilError::NoAnswer("connection from QEMU"));
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

impl EcuTransport for QemuEcu {
    fn send(&mut self, bytes: &[u8]) -> Result<(), HilError> {
        self.stream
            .write_all(bytes)
            .map_err(|e| HilError::Io(format!("send to the ECU: {e}")))
    }

    fn recv(&mut self, buf: &mut [u8], deadline: Instant) -> Result<usize, HilError> {
        let Some(left) = deadline.checked_duration_since(Instant::now()) else {
            return Ok(0);
        };
        let left = left.max(Duration::from_micros(100));
        self.stream
            .set_read_timeout(Some(left))
            .map_err(|e| HilError::Io(format!("socket: {e}")))?;
        match self.stream.read(buf) {
            Ok(0) => Err(HilError::Io("the ECU closed the link (QEMU exited)".into())),
            Ok(n) => Ok(n),
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => Ok(0),
            Err(e) => Err(HilError::Io(format!("receive from the ECU: {e}"))),
        }
    }
}

impl Drop for QemuEcu {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
