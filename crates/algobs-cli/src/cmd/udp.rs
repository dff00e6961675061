//! `stream --udp`: each output row also sent as one JSON object in a UDP datagram of its own,
//! for a live plot (PlotJuggler's UDP server with its JSON parser, by default on
//! 127.0.0.1:9870): `{"timestamp": t, "position": ..., "velocity": ..., ...}`, every output
//! column by its name (`t` as `timestamp`, the key PlotJuggler takes as the time), each number
//! with the text stdout has; an empty field (a row without an estimate) and a value that JSON
//! has no number for (NaN, inf) leave their key out.
//!
//! Datagrams are at most [`MAX_DATAGRAM`] bytes (a larger row is not sent, and said once) and
//! at least [`PACE`] apart: a log piped in whole would otherwise send thousands at once, more
//! than a receiver's default socket buffer (about 200 KiB, some 200 datagrams on Linux loopback)
//! holds before the listener reads them; a live rig's rows come slower than that anyway.

use std::net::{ToSocketAddrs, UdpSocket};
use std::time::{Duration, Instant};

/// PlotJuggler's UDP server's default address.
pub const DEFAULT: &str = "127.0.0.1:9870";

/// The largest datagram sent.
pub const MAX_DATAGRAM: usize = 2048;

/// The least time between two datagrams.
pub const PACE: Duration = Duration::from_micros(50);

/// A UDP sender of rows.
pub struct Udp {
    socket: UdpSocket,
    to: std::net::SocketAddr,
    next: Instant,
    warned: bool,
}

impl Udp {
    /// A socket for sending to `address` (`HOST:PORT`).
    pub fn new(address: &str) -> anyhow::Result<Self> {
        let to = address
            .to_socket_addrs()
            .map_err(|e| anyhow::anyhow!("--udp {address}: not an address to send to ({e}); give HOST:PORT, e.g. {DEFAULT}"))?
            .next()
            .ok_or_else(|| anyhow::anyhow!("--udp {address}: the name resolves to no address"))?;
        let local = if to.is_ipv4() { "0.0.0.0:0" } else { "[::]:0" };
        let socket = UdpSocket::bind(local)?;
        Ok(Self {
            socket,
            to,
            next: Instant::now(),
            warned: false,
        })
    }

    /// Send each line of `rows` (one or more output rows) as a JSON object, keys from `header`.
    /// A send that fails is said once on stderr; stdout goes on.
    pub fn send(&mut self, header: &str, rows: &str) {
        let names: Vec<&str> = header.split(',').collect();
        for line in rows.lines() {
            let msg = json_row(&names, line);
            if msg.len() > MAX_DATAGRAM {
                self.once(format!("a row of {} bytes as JSON is over the {MAX_DATAGRAM} bytes of a datagram: not sent", msg.len()));
                continue;
            }
            let now = Instant::now();
            if now < self.next {
                std::thread::sleep(self.next - now);
            }
            self.next = self.next.max(now) + PACE;
            if let Err(e) = self.socket.send_to(msg.as_bytes(), self.to) {
                self.once(format!("--udp {}: cannot send ({e})", self.to));
            }
        }
    }

    fn once(&mut self, message: String) {
        if !self.warned {
            super::warn([message]);
            self.warned = true;
        }
    }
}

/// Whether `s` is a JSON number (RFC 8259: `-? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?`).
fn is_json_number(s: &str) -> bool {
    let b = s.as_bytes();
    let mut i = usize::from(b.first() == Some(&b'-'));
    let digits = |i: &mut usize| {
        let start = *i;
        while *i < b.len() && b[*i].is_ascii_digit() {
            *i += 1;
        }
        *i - start
    };
    let start = i;
    let n = digits(&mut i);
    if n == 0 || (n > 1 && b[start] == b'0') {
        return false;
    }
    if b.get(i) == Some(&b'.') {
        i += 1;
        if digits(&mut i) == 0 {
            return false;
        }
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        if digits(&mut i) == 0 {
            return false;
        }
    }
    i == b.len()
}

/// One CSV output row as a JSON object (module docs).
pub fn json_row(names: &[&str], line: &str) -> String {
    let mut out = String::from("{");
    for (name, value) in names.iter().zip(line.trim_end_matches('\r').split(',')) {
        if !is_json_number(value) {
            continue;
        }
        if out.len() > 1 {
            out.push_str(", ");
        }
        let key = if *name == "t" { "timestamp" } else { name };
        out.push('"');
        out.push_str(&key.replace('\\', "\\\\").replace('"', "\\\""));
        out.push_str("\": ");
        out.push_str(value);
    }
    out.push('}');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_become_objects_without_their_empty_fields() {
        let names = ["t", "position", "velocity", "ready"];
        assert_eq!(
            json_row(&names, "0.001,1e-7,,0"),
            r#"{"timestamp": 0.001, "position": 1e-7, "ready": 0}"#
        );
        assert_eq!(
            json_row(&names, "1,NaN,inf,-2.5E+3"),
            r#"{"timestamp": 1, "ready": -2.5E+3}"#
        );
        for bad in ["", "-", "01", "1.", ".5", "1e", "+1", "0x10"] {
            assert!(!is_json_number(bad), "{bad}");
        }
    }
}
