//! The finite-memory observer on an STM32F405 (Cortex-M4F, 168 MHz), as firmware would run
//! it: a recorded log in flash goes through the observer (0.05 s window at 8 kHz, the ring a
//! static buffer), each estimate goes out over semihosting as the bits of its numbers (hex:
//! exact, and no float formatting code in flash), and the cost of each update is timed with
//! SysTick.
//!
//! Default: `FiniteMemoryF32` (the FPU's single precision) on the log's steps and encoder
//! increments (f32 triples `dt, dy, input`, from `simulate_log bin32`: 8192 counts per turn),
//! a ring of 411 slots of 24 bytes. Feature `f64`: `WindowObserver` (software double) on the
//! log's `t, position, input` (f64 triples, `simulate_log bin`), 810 slots of 72 bytes.
//!
//! Instructions per update: under `qemu-system-arm -icount shift=0` the virtual clock
//! advances by the same amount per executed instruction, and SysTick counts that clock. The
//! firmware calibrates it on a loop of a known number of instructions (`subs`/`bne`, 2 per
//! turn, 2e6 in all: the difference of two loop lengths, so the reads of SysTick cancel) and
//! prints the raw ticks; `scripts/firmware.sh` divides. (The DWT cycle counter reads 0 under
//! QEMU, and QEMU does not model the M4's pipeline: an instruction count, not cycles.)
//!
//! Output lines: `E k velocity acceleration disturbance` (f32 or f64 bits in hex) for every
//! sample k
//! with an estimate, then `T updates ticks_total ticks_max ticks_overhead calib_ticks
//! calib_instructions`, then `S stack_bytes` (the deepest stack use, from a painted stack).

#![no_std]
#![no_main]

use algobs::{FiniteMemoryConfig, MotorParams};
#[cfg(not(feature = "f64"))]
use algobs::{FiniteMemoryF32, SlotF32};
#[cfg(feature = "f64")]
use algobs::{Sample, StateEstimator, WindowObserver, WindowSlot};
use core::hint::black_box;
use core::mem::MaybeUninit;
use core::ptr::addr_of_mut;
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};

/// The recorded log: little-endian triples, f32 (dt, dy, input) from `simulate_log bin32`, or
/// with `f64` f64 (t, position, input) from `simulate_log bin` (scripts/firmware.sh).
static LOG: &[u8] = include_bytes!(env!("ALGOBS_FW_LOG"));

/// The observer's configuration: the paper's motor without friction, 0.05 s at 8 kHz.
const A: f64 = 61.14;
const B: f64 = 15.14;
const WINDOW: f64 = 0.05;
const STEP: f64 = 1.25e-4;
/// f64: `FiniteMemoryConfig::capacity()`, 2 (round(T/h) + 1) + 8 (checked at start).
#[cfg(feature = "f64")]
const CAPACITY: usize = 2 * 401 + 8;
/// f32: the most samples a window of the log holds (steps at least 0.98 h: 409) and two more.
#[cfg(not(feature = "f64"))]
const CAPACITY: usize = 411;

#[cfg(feature = "f64")]
type Slot = WindowSlot;
#[cfg(not(feature = "f64"))]
type Slot = SlotF32;

/// The observer's ring: 58 KB in f64, 9.9 KB in f32.
static mut RING: [MaybeUninit<Slot>; CAPACITY] = [const { MaybeUninit::uninit() }; CAPACITY];

const SYST_CSR: *mut u32 = 0xE000_E010 as *mut u32;
const SYST_RVR: *mut u32 = 0xE000_E014 as *mut u32;
const SYST_CVR: *mut u32 = 0xE000_E018 as *mut u32;

/// SysTick counting down from 2^24 - 1 on the processor clock, no interrupt.
fn systick_start() {
    // SAFETY: the SysTick registers of every Cortex-M (ARMv7-M architecture manual B3.3);
    // nothing else uses SysTick in this program.
    unsafe {
        SYST_RVR.write_volatile(0x00FF_FFFF);
        SYST_CVR.write_volatile(0);
        SYST_CSR.write_volatile(0b101); // ENABLE | CLKSOURCE = processor clock
    }
}

#[inline(always)]
fn now() -> u32 {
    // SAFETY: a read of SysTick's current value register (no side effect).
    unsafe { SYST_CVR.read_volatile() }
}

/// Ticks from `start` to `end` of the 24-bit down-counter (less than one wrap).
#[inline(always)]
fn elapsed(start: u32, end: u32) -> u32 {
    start.wrapping_sub(end) & 0x00FF_FFFF
}

/// `n` turns of a two-instruction loop.
#[inline(never)]
fn spin(n: u32) {
    // SAFETY: a register-only loop (no memory, no stack).
    unsafe {
        core::arch::asm!("2:", "subs {0}, #1", "bne 2b", inout(reg) n => _, options(nomem, nostack));
    }
}

/// Ticks of `spin(n)`.
fn spin_ticks(n: u32) -> u32 {
    let t0 = now();
    spin(black_box(n));
    elapsed(t0, now())
}

/// Output over semihosting, in blocks (each write is one trap to the host).
struct Out {
    buf: [u8; 2048],
    n: usize,
    stream: hio::HostStream,
}

impl Out {
    fn flush(&mut self) {
        let _ = self.stream.write_all(&self.buf[..self.n]);
        self.n = 0;
    }
    fn bytes(&mut self, b: &[u8]) {
        if self.n + b.len() > self.buf.len() {
            self.flush();
        }
        self.buf[self.n..self.n + b.len()].copy_from_slice(b);
        self.n += b.len();
    }
    /// ` ` and the low `digits` hex digits of `x`.
    fn hex(&mut self, x: u64, digits: usize) {
        let mut s = [0u8; 17];
        s[0] = b' ';
        for (i, c) in s[1..=digits].iter_mut().enumerate() {
            let d = (x >> (4 * (digits - 1 - i))) & 0xf;
            *c = b"0123456789abcdef"[d as usize];
        }
        self.bytes(&s[..=digits]);
    }
    fn dec(&mut self, mut x: u64) {
        let mut s = [0u8; 21];
        let mut i = s.len();
        loop {
            i -= 1;
            s[i] = b'0' + (x % 10) as u8;
            x /= 10;
            if x == 0 {
                break;
            }
        }
        i -= 1;
        s[i] = b' ';
        self.bytes(&s[i..]);
    }
}

extern "C" {
    /// Start of the stack's region below the stack (cortex-m-rt's link.x: after .bss).
    static mut __sheap: u32;
    /// Top of the stack (end of RAM).
    static _stack_start: u32;
}

const PAINT: u32 = 0x5a5a_a5a5;

/// Paint the free RAM between the statics and the current stack pointer (minus a margin).
fn paint_stack() {
    let sp: usize;
    // SAFETY: reads the stack pointer.
    unsafe { core::arch::asm!("mov {}, sp", out(reg) sp, options(nomem, nostack)) };
    // SAFETY: from the end of .bss up to 256 bytes below the live stack is unused RAM
    // (link.x: the stack grows down from the end of RAM towards __sheap; no heap here).
    unsafe {
        let mut p = addr_of_mut!(__sheap);
        while (p as usize) < sp - 256 {
            p.write_volatile(PAINT);
            p = p.add(1);
        }
    }
}

/// The deepest stack use since `paint_stack` (bytes).
fn stack_used() -> usize {
    // SAFETY: reads the words `paint_stack` wrote (unused RAM) up to the first one changed.
    unsafe {
        let top = core::ptr::addr_of!(_stack_start) as usize;
        let mut p = core::ptr::addr_of!(__sheap) as *const u32;
        while (p as usize) < top && p.read_volatile() == PAINT {
            p = p.add(1);
        }
        top - p as usize
    }
}

#[entry]
fn main() -> ! {
    paint_stack();
    systick_start();
    // The ring: a static buffer (in .bss), its slots written before use.
    // SAFETY: `main` runs once and is RING's only user.
    let raw: &'static mut [MaybeUninit<Slot>] = unsafe { &mut *addr_of_mut!(RING) };
    for slot in raw.iter_mut() {
        slot.write(Slot::default());
    }
    // SAFETY: every slot was just initialised; MaybeUninit<T> has T's layout.
    let ring: &'static mut [Slot] =
        unsafe { &mut *(raw as *mut [MaybeUninit<Slot>] as *mut [Slot]) };

    let stream = match hio::hstdout() {
        Ok(s) => s,
        Err(()) => fail(),
    };
    let mut out = Out {
        buf: [0; 2048],
        n: 0,
        stream,
    };
    let Ok(params) = MotorParams::new(A, B, 0.0) else {
        fail()
    };
    let config = FiniteMemoryConfig::new(params, WINDOW, STEP);
    #[cfg(feature = "f64")]
    if config.capacity() != CAPACITY {
        out.bytes(b"error: CAPACITY is not config.capacity()\n");
        out.flush();
        fail();
    }
    #[cfg(feature = "f64")]
    let Ok(mut observer) = WindowObserver::new(config, ring) else {
        fail()
    };
    #[cfg(not(feature = "f64"))]
    let Ok(mut observer) = FiniteMemoryF32::new(config, ring) else {
        fail()
    };

    // Calibration: 2e6 instructions, the loop's entry and SysTick's reads cancelling.
    let calib_ticks = spin_ticks(1_001_000) - spin_ticks(1_000);
    let calib_instructions: u64 = 2 * 1_000_000;
    let mut overhead = u32::MAX;
    for _ in 0..16 {
        let t0 = now();
        black_box(());
        overhead = overhead.min(elapsed(t0, now()));
    }

    let (mut total, mut worst, mut updates) = (0u64, 0u32, 0u64);
    #[cfg(feature = "f64")]
    for (k, row) in LOG.chunks_exact(24).enumerate() {
        let f = |c: &[u8]| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]);
        let s = black_box(Sample::new(f(&row[0..8]), f(&row[8..16]), f(&row[16..24])));
        let t0 = now();
        let e = observer.update(s);
        black_box(&e);
        let ticks = elapsed(t0, now());
        total += ticks as u64;
        worst = worst.max(ticks);
        updates += 1;
        if e.ready {
            out.bytes(b"E");
            out.dec(k as u64);
            out.hex(e.velocity.to_bits(), 16);
            out.hex(e.acceleration.to_bits(), 16);
            out.hex(e.disturbance.unwrap_or(0.0).to_bits(), 16);
            out.bytes(b"\n");
        }
    }
    #[cfg(not(feature = "f64"))]
    for (k, row) in LOG.chunks_exact(12).enumerate() {
        let f = |c: &[u8]| f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
        let (dt, dy, u) = black_box((f(&row[0..4]), f(&row[4..8]), f(&row[8..12])));
        let t0 = now();
        let e = observer.update(dt, dy, u);
        black_box(&e);
        let ticks = elapsed(t0, now());
        total += ticks as u64;
        worst = worst.max(ticks);
        updates += 1;
        if let Some(e) = e {
            out.bytes(b"E");
            out.dec(k as u64);
            out.hex(e.velocity.to_bits() as u64, 8);
            out.hex(e.acceleration.to_bits() as u64, 8);
            out.hex(e.disturbance.to_bits() as u64, 8);
            out.bytes(b"\n");
        }
    }
    out.bytes(b"T");
    for x in [
        updates,
        total,
        worst as u64,
        overhead as u64,
        calib_ticks as u64,
        calib_instructions,
    ] {
        out.dec(x);
    }
    out.bytes(b"\nS");
    out.dec(stack_used() as u64);
    out.bytes(b"\n");
    out.flush();
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        core::hint::spin_loop();
    }
}

fn fail() -> ! {
    debug::exit(debug::EXIT_FAILURE);
    loop {
        core::hint::spin_loop();
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    if let Ok(mut s) = hio::hstdout() {
        let _ = s.write_all(b"panic\n");
    }
    fail()
}
