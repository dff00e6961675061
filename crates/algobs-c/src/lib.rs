//! The C ABI of algobs: the finite-memory observer ([`algobs::WindowObserver`]) in memory the
//! caller owns, no heap, errors as return codes. The header `include/algobs.h` is generated
//! from this file by cbindgen (`tests/header.rs` fails when the committed one is stale).
//!
//! ```c
//! algobs_fm_config c = { .a = 61.14, .b = 15.14, .mu = 0.0, .window = 0.05, .step = 1.25e-4,
//!                        .direction_threshold = 0.0, .input_model = ALGOBS_INPUT_SMOOTH };
//! size_t n = algobs_fm_size(c.window, c.step);            /* 0: window/step out of range */
//! void *state = aligned_alloc(ALGOBS_FM_ALIGN, n);        /* or a static buffer */
//! int rc = algobs_fm_init(state, n, &c);                  /* ALGOBS_OK or an error code */
//! algobs_estimate e;
//! rc = algobs_fm_update(state, t, position, input, &e);   /* e.ready: an estimate */
//! puts(algobs_error_message(rc));
//! ```
//!
//! Single precision (a Cortex-M4F's FPU; `algobs::FiniteMemoryF32`): `algobs_fm32_size`,
//! `algobs_fm32_init`, `algobs_fm32_update(state, dt, dy, input, &e)` with the step and the
//! position's increment since the previous sample (no absolute time or position: an hour at
//! 8 kHz or a 1e4-turn offset costs nothing), `algobs_fm32_reset`; same configuration and
//! codes, checked by `algobs_fm32_check` (the f64 checks and B times the window at most 3).
//!
//! The state holds a pointer into itself (the observer's ring follows its header in the same
//! buffer): it must not be moved or copied after `algobs_fm_init` (a moved or copied state is
//! refused with `ALGOBS_ERR_MOVED`; initialise it again). One state per observer, used from
//! one thread at a time.
//!
//! Panics: with the default feature `std` every exported function catches a panic and returns
//! `ALGOBS_ERR_PANIC` (none is known: the core never panics on any input, a property test).
//! Without `std` the crate is `no_std` for a target; the firmware's panic handler applies, or
//! the feature `panic-handler`'s (a loop) for a static library linked from C alone.

#![cfg_attr(not(feature = "std"), no_std)]
#![warn(unsafe_op_in_unsafe_fn)]

use algobs::{
    FiniteMemoryConfig, FiniteMemoryF32, InputModel, MotorParams, ParamError, Sample, SlotF32,
    StateEstimator, WindowObserver, WindowSlot,
};
use core::ffi::{c_char, c_void};
use core::fmt::Write as _;

mod buffer;

use buffer::{deref, guard, init, layout_fits, reset, size_for, state_bytes, update_into, Header};

/// Success.
pub const ALGOBS_OK: i32 = 0;
/// A pointer argument is NULL or not aligned for its type.
pub const ALGOBS_ERR_NULL: i32 = -1;
/// The configuration is out of range (`algobs_fm_check`, or `algobs_fm32_check` for the
/// `algobs_fm32_` functions, says which value and why).
pub const ALGOBS_ERR_CONFIG: i32 = -2;
/// The state buffer is smaller than `algobs_fm_size(window, step)`.
pub const ALGOBS_ERR_BUFFER_TOO_SMALL: i32 = -3;
/// The state buffer is not aligned to `ALGOBS_FM_ALIGN` bytes.
pub const ALGOBS_ERR_MISALIGNED: i32 = -4;
/// The state was not initialised by `algobs_fm_init` (or, for the `algobs_fm32_` functions,
/// by `algobs_fm32_init`).
pub const ALGOBS_ERR_NOT_INITIALISED: i32 = -5;
/// The state was moved or copied after `algobs_fm_init` (it points into itself).
pub const ALGOBS_ERR_MOVED: i32 = -6;
/// The sample's time, position or input is NaN or infinite (state unchanged, not ready).
pub const ALGOBS_ERR_NOT_FINITE: i32 = -7;
/// The sample's time is not after the previous sample's (state unchanged, not ready).
pub const ALGOBS_ERR_TIME_NOT_INCREASING: i32 = -8;
/// An internal error (a panic caught at the boundary); the state should be initialised again.
pub const ALGOBS_ERR_PANIC: i32 = -9;

/// `input_model`: the input is a smooth signal sampled at the samples' times.
pub const ALGOBS_INPUT_SMOOTH: u32 = 0;
/// `input_model`: a sample's input was held over the interval ending at it (a digital
/// controller's output through a zero-order hold, as the control loop knows it at `t_k`).
pub const ALGOBS_INPUT_HOLD: u32 = 1;

/// The alignment (bytes) the state buffer needs.
pub const ALGOBS_FM_ALIGN: usize = 8;
/// Bytes of the state's header; the ring of slots follows it. For a static buffer:
/// `ALGOBS_FM_HEADER_BYTES + ALGOBS_FM_SLOT_BYTES * capacity`, with `capacity = 2 * N + 8`
/// and `N = round(window / step) + 1` (what `algobs_fm_size` computes).
pub const ALGOBS_FM_HEADER_BYTES: usize = 1280;
/// Bytes of one sample's slot in the ring.
pub const ALGOBS_FM_SLOT_BYTES: usize = 72;

/// The finite-memory observer's configuration: the motor `theta'' + b theta' + Gamma = a V`,
/// the window and the nominal step.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlgobsFmConfig {
    /// Input gain A (1/(V s^2)), > 0.
    pub a: f64,
    /// Viscous coefficient B (1/s), >= 0.
    pub b: f64,
    /// Coulomb friction mu (acceleration units), >= 0: when > 0 its switch at reversals is
    /// modelled; 0 leaves the friction in the constant disturbance.
    pub mu: f64,
    /// Window length T (s).
    pub window: f64,
    /// Nominal step h (s): it only sizes the ring (the estimate is exact on the samples' own
    /// times); window / step in [3, 1e7].
    pub step: f64,
    /// Velocity below which the motor counts as at rest (for the switch model), >= 0.
    pub direction_threshold: f64,
    /// `ALGOBS_INPUT_SMOOTH` or `ALGOBS_INPUT_HOLD`.
    pub input_model: u32,
}

/// One estimate. When `ready` is 0 there is none yet (start-up, or a refused sample) and the
/// numbers are 0.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AlgobsEstimate {
    /// Velocity theta' (position unit / s).
    pub velocity: f64,
    /// Acceleration theta'' (position unit / s^2).
    pub acceleration: f64,
    /// Disturbance Gamma (friction and offset, acceleration units), when `disturbance_ready`.
    pub disturbance: f64,
    /// 1 when `velocity` and `acceleration` are estimates, else 0.
    pub ready: i32,
    /// 1 when `disturbance` is an estimate, else 0.
    pub disturbance_ready: i32,
}

/// "algobs" and the layout's version, first in an initialised state.
const MAGIC_F64: u64 = 0x616c_676f_6273_0001;

/// What the buffer holds at its start; the ring of `capacity` slots follows at
/// `ALGOBS_FM_HEADER_BYTES`.
#[repr(C)]
struct State {
    magic: u64,
    /// The buffer's own address at init (a moved or copied state is refused).
    addr: usize,
    /// The previous sample's time (-inf after init or reset).
    last_t: f64,
    /// The ring is the same buffer's tail: `'static` stands for "as long as the buffer",
    /// which the caller guarantees by the API's contract.
    observer: WindowObserver<&'static mut [WindowSlot]>,
}

const _: () = assert!(layout_fits::<State, WindowSlot>(
    ALGOBS_FM_HEADER_BYTES,
    ALGOBS_FM_SLOT_BYTES
));

/// The core's configuration from the C one.
fn core_config(c: &AlgobsFmConfig) -> Result<FiniteMemoryConfig, ParamError> {
    let params = MotorParams::new(c.a, c.b, 0.0)?;
    let input_model = match c.input_model {
        ALGOBS_INPUT_SMOOTH => InputModel::Smooth,
        ALGOBS_INPUT_HOLD => InputModel::ZeroOrderHold,
        _ => {
            return Err(ParamError::OutOfRange {
                name: "input_model (ALGOBS_INPUT_SMOOTH = 0 or ALGOBS_INPUT_HOLD = 1)",
                value: c.input_model as f64,
                min: 0.0,
                max: 1.0,
            })
        }
    };
    let config = FiniteMemoryConfig::new(params, c.window, c.step)
        .with_input_model(input_model)
        .with_coulomb(c.mu)
        .with_direction_threshold(c.direction_threshold);
    config.validate()?;
    Ok(config)
}

impl Header for State {
    const MAGIC: u64 = MAGIC_F64;
    fn addr(&self) -> usize {
        self.addr
    }
    fn reset(&mut self) {
        self.observer.reset();
        self.last_t = f64::NEG_INFINITY;
    }
}

/// Bytes the state buffer needs for a window of `window` s at the nominal step `step` s
/// (the ring holds any steps down to half the nominal one); 0 when window / step is out of
/// [3, 1e7] or either is not a positive number. The ring is the contract: where samples come
/// denser than it holds (more within one window than it has slots), the oldest leave early
/// and every estimate whose window misses one has `ready` 0, until the window holds all of its
/// span again; never a shorter window in silence.
#[allow(unsafe_code)]
#[no_mangle]
pub extern "C" fn algobs_fm_size(window: f64, step: f64) -> usize {
    size_for(window, step, ALGOBS_FM_HEADER_BYTES, ALGOBS_FM_SLOT_BYTES)
}

/// Check a configuration for the double-precision observer (`algobs_fm_init`): `ALGOBS_OK`,
/// or `ALGOBS_ERR_CONFIG` with the reason written to `message` (NUL-terminated, cut to `len`
/// bytes; `message` may be NULL), or `ALGOBS_ERR_NULL`. A configuration it accepts inits with
/// a buffer of `algobs_fm_size` bytes; one it refuses never inits. For the single-precision
/// observer, `algobs_fm32_check`.
///
/// # Safety
/// `config` is NULL or points to a configuration; `message` is NULL or points to `len`
/// writable bytes.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn algobs_fm_check(
    config: *const AlgobsFmConfig,
    message: *mut c_char,
    len: usize,
) -> i32 {
    // SAFETY: the function's contract.
    guard(|| unsafe { check(config, message, len, |_| Ok(())) })
}

/// Check a configuration for the single-precision observer (`algobs_fm32_init`), as
/// `algobs_fm_check` does for the double-precision one; besides its checks, B times the window
/// must be at most 3 (`algobs::finite_memory::F32_MAX_BT`). A configuration it accepts inits
/// with a buffer of `algobs_fm32_size` bytes; one it refuses never inits.
///
/// # Safety
/// As for `algobs_fm_check`.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn algobs_fm32_check(
    config: *const AlgobsFmConfig,
    message: *mut c_char,
    len: usize,
) -> i32 {
    // SAFETY: the function's contract.
    guard(|| unsafe {
        check(
            config,
            message,
            len,
            algobs::finite_memory::check_config_f32,
        )
    })
}

/// The checks of `algobs_fm_check` and `algobs_fm32_check`: the configuration, then `more`
/// (the observer's own) on the core's configuration; the reason to `message`.
///
/// # Safety
/// As for `algobs_fm_check`.
#[allow(unsafe_code)]
unsafe fn check(
    config: *const AlgobsFmConfig,
    message: *mut c_char,
    len: usize,
    more: impl FnOnce(&FiniteMemoryConfig) -> Result<(), ParamError>,
) -> i32 {
    // SAFETY: the function's contract.
    let Some(c) = (unsafe { deref(config) }) else {
        return ALGOBS_ERR_NULL;
    };
    let err = match core_config(c).and_then(|config| more(&config)) {
        Ok(()) => return ALGOBS_OK,
        Err(e) => e,
    };
    if !message.is_null() && len > 0 {
        // SAFETY: the contract: `message` points to `len` writable bytes.
        let buf = unsafe { core::slice::from_raw_parts_mut(message as *mut u8, len) };
        let mut w = Truncating { buf, n: 0 };
        let _ = write!(w, "{err}");
        let end = w.n;
        w.buf[end] = 0;
    }
    ALGOBS_ERR_CONFIG
}

/// Initialise the observer in `state` (`size` bytes, aligned to `ALGOBS_FM_ALIGN`, at least
/// `algobs_fm_size(config->window, config->step)`): `ALGOBS_OK` or an error code. The
/// configuration is copied. Initialising a state again starts it afresh.
///
/// # Safety
/// `config` is NULL or points to a configuration; `state` is NULL or points to `size`
/// writable bytes that nothing else uses while the observer lives in them.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn algobs_fm_init(
    state: *mut c_void,
    size: usize,
    config: *const AlgobsFmConfig,
) -> i32 {
    let capacity = |config: &FiniteMemoryConfig| match state_bytes(
        config,
        ALGOBS_FM_HEADER_BYTES,
        ALGOBS_FM_SLOT_BYTES,
    ) {
        Some(n) if n <= size => Some(config.capacity()),
        _ => None,
    };
    // SAFETY: the function's contract.
    unsafe {
        init(
            state,
            config,
            ALGOBS_FM_HEADER_BYTES,
            capacity,
            |config, ring| {
                Some(State {
                    magic: MAGIC_F64,
                    addr: state as usize,
                    last_t: f64::NEG_INFINITY,
                    observer: WindowObserver::new(config, ring).ok()?,
                })
            },
        )
    }
}

/// Feed one sample: time `t` (s, increasing), measured `position`, `input` (V). Writes the
/// estimate at `t` to `out` (not ready during the first window after init or reset). A sample
/// whose values are not finite, or whose time does not increase, is refused (its code, `out`
/// not ready, the state unchanged).
///
/// # Safety
/// `state` is NULL or points to a buffer given to `algobs_fm_init` (or at least
/// `ALGOBS_FM_HEADER_BYTES` bytes of any other content); `out` is NULL or points to an
/// estimate. One thread at a time.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn algobs_fm_update(
    state: *mut c_void,
    t: f64,
    position: f64,
    input: f64,
    out: *mut AlgobsEstimate,
) -> i32 {
    // SAFETY: the function's contract.
    unsafe { update_into(state, out, |s| update(s, Sample::new(t, position, input))) }
}

fn update(s: &mut State, sample: Sample) -> (i32, AlgobsEstimate) {
    if !sample.is_finite() {
        return (ALGOBS_ERR_NOT_FINITE, AlgobsEstimate::default());
    }
    if sample.t <= s.last_t {
        return (ALGOBS_ERR_TIME_NOT_INCREASING, AlgobsEstimate::default());
    }
    s.last_t = sample.t;
    let e = s.observer.update(sample);
    let out = AlgobsEstimate {
        velocity: e.velocity,
        acceleration: e.acceleration,
        disturbance: e.disturbance.unwrap_or(0.0),
        ready: e.ready as i32,
        disturbance_ready: e.disturbance.is_some() as i32,
    };
    (ALGOBS_OK, out)
}

/// Forget every sample: the next one starts a new estimation (the configuration stays).
///
/// # Safety
/// As for `algobs_fm_update`'s `state`.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn algobs_fm_reset(state: *mut c_void) -> i32 {
    // SAFETY: the function's contract.
    unsafe { reset::<State>(state) }
}

/// Bytes of the single-precision state's header; its ring of slots follows. For a static
/// buffer: `ALGOBS_FM32_HEADER_BYTES + ALGOBS_FM32_SLOT_BYTES * capacity`; as for
/// `algobs_fm_size`, an estimate whose window misses a sample for lack of slots has `ready` 0.
pub const ALGOBS_FM32_HEADER_BYTES: usize = 512;
/// Bytes of one sample's slot in the single-precision ring.
pub const ALGOBS_FM32_SLOT_BYTES: usize = 24;

/// One single-precision estimate. When `ready` is 0 there is none yet (start-up, a refused
/// sample, or up to two windows after a sample too large for single precision) and the numbers
/// are 0; when it is 1 the three numbers are finite.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AlgobsEstimateF32 {
    /// Velocity theta' (position unit / s).
    pub velocity: f32,
    /// Acceleration theta'' (position unit / s^2).
    pub acceleration: f32,
    /// Disturbance Gamma (friction and offset, acceleration units).
    pub disturbance: f32,
    /// 1 when the three numbers are estimates, else 0.
    pub ready: i32,
}

/// "algobs" and the layout's version, first in an initialised single-precision state.
const MAGIC_F32: u64 = 0x616c_676f_6273_0101;

/// The single-precision state's header; the ring follows at `ALGOBS_FM32_HEADER_BYTES`.
#[repr(C)]
struct StateF32 {
    magic: u64,
    addr: usize,
    /// Whether a sample was taken since init or reset (the first one's `dt` is ignored).
    started: bool,
    /// As for [`State`]: the ring is the buffer's own tail.
    observer: FiniteMemoryF32<&'static mut [SlotF32]>,
}

const _: () = assert!(layout_fits::<StateF32, SlotF32>(
    ALGOBS_FM32_HEADER_BYTES,
    ALGOBS_FM32_SLOT_BYTES
));

impl Header for StateF32 {
    const MAGIC: u64 = MAGIC_F32;
    fn addr(&self) -> usize {
        self.addr
    }
    fn reset(&mut self) {
        self.observer.reset();
        self.started = false;
    }
}

/// Bytes of a single-precision state whose ring holds `2 N + 8` samples,
/// `N = round(window / step) + 1` (as `algobs_fm_size`, and as `algobs estimate --precision
/// f32`); 0 when window / step is out of [3, 1e7]. `algobs_fm32_init` uses every slot of the
/// buffer it is given: a smaller buffer, `ALGOBS_FM32_HEADER_BYTES + ALGOBS_FM32_SLOT_BYTES *
/// (window / shortest step + 2)`, keeps every window whole too (a full ring shortens the
/// window, still exact).
#[allow(unsafe_code)]
#[no_mangle]
pub extern "C" fn algobs_fm32_size(window: f64, step: f64) -> usize {
    size_for(
        window,
        step,
        ALGOBS_FM32_HEADER_BYTES,
        ALGOBS_FM32_SLOT_BYTES,
    )
}

/// Initialise the single-precision observer in `state` (`size` bytes, aligned to
/// `ALGOBS_FM_ALIGN`; its ring is every whole slot after the header, at least 5):
/// `ALGOBS_OK` or an error code. The configuration's `step` is only checked (window / step in
/// [3, 1e7]); B times the window must be at most 3 in single precision (`algobs_fm32_check`
/// says why a configuration is refused: it accepts exactly those this init takes).
///
/// # Safety
/// As for `algobs_fm_init`.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn algobs_fm32_init(
    state: *mut c_void,
    size: usize,
    config: *const AlgobsFmConfig,
) -> i32 {
    // Every whole slot after the header, at least `MIN_SAMPLES + 1`.
    let capacity = |_: &FiniteMemoryConfig| {
        let capacity = size.saturating_sub(ALGOBS_FM32_HEADER_BYTES) / ALGOBS_FM32_SLOT_BYTES;
        (size >= ALGOBS_FM32_HEADER_BYTES && capacity > algobs::finite_memory::MIN_SAMPLES)
            .then_some(capacity)
    };
    // SAFETY: the function's contract.
    unsafe {
        init(
            state,
            config,
            ALGOBS_FM32_HEADER_BYTES,
            capacity,
            |config, ring| {
                Some(StateF32 {
                    magic: MAGIC_F32,
                    addr: state as usize,
                    started: false,
                    observer: FiniteMemoryF32::new(config, ring).ok()?,
                })
            },
        )
    }
}

/// Feed one sample in single precision: `dt` the time since the previous sample (s; ignored
/// for the first after init or reset), `dy` the position's change since the previous sample
/// (e.g. `(float)(int16_t)(count - last_count) * scale` from a 16-bit encoder register: exact,
/// whatever the wraps and the offset), `input` (V). No absolute time or position enters, so
/// hours of running cost nothing. Writes the estimate to `out`; a sample with a non-finite
/// value, or a `dt <= 0` after the first, is refused (its code, `out` not ready, the state
/// unchanged). A finite sample too large for single precision (an input near 3e38 / a, an
/// increment from about 1e35) is taken (`ALGOBS_OK`), but no estimate is ready while it makes
/// a number overflow, at most two windows; then the estimates are those of a run without it
/// (`algobs::FiniteMemoryF32`'s docs). A ready estimate is always finite.
///
/// # Safety
/// As for `algobs_fm_update` (a state given to `algobs_fm32_init`).
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn algobs_fm32_update(
    state: *mut c_void,
    dt: f32,
    dy: f32,
    input: f32,
    out: *mut AlgobsEstimateF32,
) -> i32 {
    // SAFETY: the function's contract.
    unsafe { update_into(state, out, |s| update_f32(s, dt, dy, input)) }
}

fn update_f32(s: &mut StateF32, dt: f32, dy: f32, input: f32) -> (i32, AlgobsEstimateF32) {
    if !(dt.is_finite() && dy.is_finite() && input.is_finite()) {
        return (ALGOBS_ERR_NOT_FINITE, AlgobsEstimateF32::default());
    }
    if s.started && dt <= 0.0 {
        return (ALGOBS_ERR_TIME_NOT_INCREASING, AlgobsEstimateF32::default());
    }
    s.started = true;
    let out = match s.observer.update(dt, dy, input) {
        Some(o) => AlgobsEstimateF32 {
            velocity: o.velocity,
            acceleration: o.acceleration,
            disturbance: o.disturbance,
            ready: 1,
        },
        None => AlgobsEstimateF32::default(),
    };
    (ALGOBS_OK, out)
}

/// Forget every sample of a single-precision state: the next one starts a new estimation.
///
/// # Safety
/// As for `algobs_fm_update`'s `state`.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn algobs_fm32_reset(state: *mut c_void) -> i32 {
    // SAFETY: the function's contract.
    unsafe { reset::<StateF32>(state) }
}

/// A static, NUL-terminated English message for a return code.
#[allow(unsafe_code)]
#[no_mangle]
pub extern "C" fn algobs_error_message(code: i32) -> *const c_char {
    message(code).as_ptr()
}

fn message(code: i32) -> &'static core::ffi::CStr {
    match code {
        ALGOBS_OK => c"ok",
        ALGOBS_ERR_NULL => c"a pointer argument is NULL or misaligned",
        ALGOBS_ERR_CONFIG => {
            c"the configuration is out of range (algobs_fm_check, or algobs_fm32_check in single precision, says which value)"
        }
        ALGOBS_ERR_BUFFER_TOO_SMALL => {
            c"the state buffer is smaller than algobs_fm_size(window, step)"
        }
        ALGOBS_ERR_MISALIGNED => c"the state buffer is not aligned to ALGOBS_FM_ALIGN bytes",
        ALGOBS_ERR_NOT_INITIALISED => c"the state was not initialised by algobs_fm_init",
        ALGOBS_ERR_MOVED => {
            c"the state was moved or copied after algobs_fm_init: initialise it again"
        }
        ALGOBS_ERR_NOT_FINITE => c"the sample's time, position or input is NaN or infinite",
        ALGOBS_ERR_TIME_NOT_INCREASING => c"the sample's time is not after the previous sample's",
        ALGOBS_ERR_PANIC => c"internal error (a panic was caught): initialise the state again",
        _ => c"unknown return code",
    }
}

/// The library's version, a static NUL-terminated string.
#[allow(unsafe_code)]
#[no_mangle]
pub extern "C" fn algobs_version() -> *const c_char {
    const V: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");
    V.as_ptr() as *const c_char
}

/// A `fmt::Write` into a byte buffer that keeps its last byte for the NUL and cuts the rest.
struct Truncating<'a> {
    buf: &'a mut [u8],
    n: usize,
}

impl core::fmt::Write for Truncating<'_> {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let room = self.buf.len() - 1 - self.n;
        let k = s.len().min(room);
        self.buf[self.n..self.n + k].copy_from_slice(&s.as_bytes()[..k]);
        self.n += k;
        Ok(())
    }
}

#[cfg(all(not(feature = "std"), feature = "panic-handler", not(test)))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}
