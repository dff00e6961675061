//! The state buffer's frame, the same for the double- and the single-precision functions:
//! its header's checks, the ring after the header, and init, update and reset around the
//! observer the header holds; every call guarded against panics.

use crate::{
    core_config, AlgobsFmConfig, ALGOBS_ERR_BUFFER_TOO_SMALL, ALGOBS_ERR_CONFIG,
    ALGOBS_ERR_MISALIGNED, ALGOBS_ERR_MOVED, ALGOBS_ERR_NOT_INITIALISED, ALGOBS_ERR_NULL,
    ALGOBS_FM_ALIGN, ALGOBS_OK,
};
use algobs::{FiniteMemoryConfig, MotorParams};
use core::ffi::c_void;

/// Run `f`, turning a panic into `ALGOBS_ERR_PANIC` (with `std`).
pub(crate) fn guard(f: impl FnOnce() -> i32) -> i32 {
    #[cfg(feature = "std")]
    {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or(crate::ALGOBS_ERR_PANIC)
    }
    #[cfg(not(feature = "std"))]
    {
        f()
    }
}

/// A shared reference from a C pointer: None when NULL or misaligned.
///
/// # Safety
/// A non-NULL aligned `p` points to a valid `T` for `'a`.
#[allow(unsafe_code)]
pub(crate) unsafe fn deref<'a, T>(p: *const T) -> Option<&'a T> {
    if !p.is_aligned() {
        return None;
    }
    // SAFETY: not NULL (as_ref checks) and aligned; the API's contract is that a non-NULL
    // pointer points to a valid T for the call.
    unsafe { p.as_ref() }
}

/// Whether a state's header `H` and its ring's slots `T` have the layout the constants give:
/// the header within `header_bytes`, a slot of `slot_bytes`, both aligned by
/// `ALGOBS_FM_ALIGN`, and the ring (at `header_bytes`) aligned for its slots.
pub(crate) const fn layout_fits<H, T>(header_bytes: usize, slot_bytes: usize) -> bool {
    use core::mem::{align_of, size_of};
    size_of::<H>() <= header_bytes
        && size_of::<T>() == slot_bytes
        && ALGOBS_FM_ALIGN % align_of::<H>() == 0
        && ALGOBS_FM_ALIGN % align_of::<T>() == 0
        && header_bytes % align_of::<T>() == 0
}

/// Bytes of a state whose header is `header_bytes` and whose ring holds `config.capacity()`
/// slots of `slot_bytes` (None on overflow).
pub(crate) fn state_bytes(
    config: &FiniteMemoryConfig,
    header_bytes: usize,
    slot_bytes: usize,
) -> Option<usize> {
    config
        .capacity()
        .checked_mul(slot_bytes)?
        .checked_add(header_bytes)
}

/// `state_bytes` for a window and a nominal step; 0 when they are out of range or on overflow.
pub(crate) fn size_for(window: f64, step: f64, header_bytes: usize, slot_bytes: usize) -> usize {
    let config = FiniteMemoryConfig::new(MotorParams::PAPER, window, step);
    if config.validate().is_err() {
        return 0;
    }
    state_bytes(&config, header_bytes, slot_bytes).unwrap_or(0)
}

/// A state buffer's header (`State`, `StateF32`): `#[repr(C)]`, its magic number first
/// (written last by its init), then the buffer's address at init.
pub(crate) trait Header {
    /// The magic number its init writes.
    const MAGIC: u64;
    /// The buffer's address at init.
    fn addr(&self) -> usize;
    /// Forget every sample (the configuration stays).
    fn reset(&mut self);
}

/// The initialised state `H` behind `state`, or the error code.
///
/// # Safety
/// A non-NULL `state` points to at least the header's bytes (`ALGOBS_FM_HEADER_BYTES` or
/// `ALGOBS_FM32_HEADER_BYTES`), readable and writable, not used by anything else for `'a`.
#[allow(unsafe_code)]
unsafe fn state_mut<'a, H: Header>(state: *mut c_void) -> Result<&'a mut H, i32> {
    if state.is_null() {
        return Err(ALGOBS_ERR_NULL);
    }
    if state as usize % ALGOBS_FM_ALIGN != 0 {
        return Err(ALGOBS_ERR_MISALIGNED);
    }
    // SAFETY: non-NULL, aligned for u64, and the buffer is at least the header's bytes
    // long by the contract (a buffer the init never saw fails this check but for a 1-in-2^64
    // match of its first 8 bytes).
    let magic = unsafe { (state as *const u64).read() };
    if magic != H::MAGIC {
        return Err(ALGOBS_ERR_NOT_INITIALISED);
    }
    // SAFETY: the magic says the init wrote an `H` here (it writes the magic last).
    let s = unsafe { &mut *(state as *mut H) };
    if s.addr() != state as usize {
        return Err(ALGOBS_ERR_MOVED);
    }
    Ok(s)
}

/// The checks of an init before it touches the buffer: the configuration (NULL, valid) and
/// the state pointer (NULL, aligned); the core's configuration or the error code.
///
/// # Safety
/// `config` is NULL or points to a configuration.
#[allow(unsafe_code)]
unsafe fn init_config(
    state: *mut c_void,
    config: *const AlgobsFmConfig,
) -> Result<FiniteMemoryConfig, i32> {
    // SAFETY: the caller's contract.
    let Some(c) = (unsafe { deref(config) }) else {
        return Err(ALGOBS_ERR_NULL);
    };
    if state.is_null() {
        return Err(ALGOBS_ERR_NULL);
    }
    if state as usize % ALGOBS_FM_ALIGN != 0 {
        return Err(ALGOBS_ERR_MISALIGNED);
    }
    core_config(c).map_err(|_| ALGOBS_ERR_CONFIG)
}

/// The ring of `capacity` default slots `offset` bytes into the buffer at `state`.
///
/// # Safety
/// `state` is aligned to `ALGOBS_FM_ALIGN` and has at least `offset + capacity *
/// size_of::<T>()` writable bytes that nothing else uses while the ring lives (the API's
/// contract behind `'static`); `offset` is a multiple of `T`'s alignment, which divides
/// `ALGOBS_FM_ALIGN` (the constant assertions).
#[allow(unsafe_code)]
unsafe fn ring_at<T: Default>(
    state: *mut c_void,
    offset: usize,
    capacity: usize,
) -> &'static mut [T] {
    // SAFETY: the offset stays inside the buffer (the contract).
    let ring = unsafe { (state as *mut u8).add(offset) } as *mut T;
    for i in 0..capacity {
        // SAFETY: slot `i < capacity` is inside the buffer and aligned (the contract).
        unsafe { ring.add(i).write(T::default()) };
    }
    // SAFETY: the `capacity` slots were just written, and nothing else refers to them; they
    // live as long as the caller's buffer.
    unsafe { core::slice::from_raw_parts_mut(ring, capacity) }
}

/// An init: the configuration and the pointer checked (`init_config`), `capacity` the ring's
/// slots for the configuration (None: the buffer is too small), the ring's default slots
/// written at `header_bytes`, the header `build` gives on them (None: the configuration is
/// refused) written at the buffer's start; `ALGOBS_OK` or the error code.
///
/// # Safety
/// As for `algobs_fm_init`; `capacity` gives at most `(size - header_bytes) / size_of::<T>()`
/// slots, and `H`, `T` have the layout of `layout_fits` at `header_bytes`.
#[allow(unsafe_code)]
pub(crate) unsafe fn init<H: Header, T: Default + 'static>(
    state: *mut c_void,
    config: *const AlgobsFmConfig,
    header_bytes: usize,
    capacity: impl FnOnce(&FiniteMemoryConfig) -> Option<usize>,
    build: impl FnOnce(FiniteMemoryConfig, &'static mut [T]) -> Option<H>,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract.
        let config = match unsafe { init_config(state, config) } {
            Ok(config) => config,
            Err(code) => return code,
        };
        let Some(capacity) = capacity(&config) else {
            return ALGOBS_ERR_BUFFER_TOO_SMALL;
        };
        // SAFETY: `state` is aligned (checked) with `size >= header_bytes + capacity * SLOT`
        // bytes (the caller's `capacity`), for the observer alone (the contract).
        let ring = unsafe { ring_at::<T>(state, header_bytes, capacity) };
        let Some(header) = build(config, ring) else {
            return ALGOBS_ERR_CONFIG;
        };
        // SAFETY: the header's bytes are in the buffer and aligned for `H` (checked above, and
        // the layout's assertions); the previous content, if any, needs no drop (a header owns
        // nothing).
        unsafe { (state as *mut H).write(header) };
        ALGOBS_OK
    })
}

/// An update of the state `H` behind `state`: `out` checked (NULL, aligned), `step` on the
/// state, its estimate (or, with the state's error code, an estimate not ready) to `out`;
/// returns the code.
///
/// # Safety
/// As for `algobs_fm_update`'s `state` and `out`.
#[allow(unsafe_code)]
pub(crate) unsafe fn update_into<H: Header, E: Default>(
    state: *mut c_void,
    out: *mut E,
    step: impl FnOnce(&mut H) -> (i32, E),
) -> i32 {
    guard(|| {
        if out.is_null() || !out.is_aligned() {
            return ALGOBS_ERR_NULL;
        }
        // SAFETY: the caller's contract.
        let (code, e) = match unsafe { state_mut::<H>(state) } {
            Err(code) => (code, E::default()),
            Ok(s) => step(s),
        };
        // SAFETY: non-NULL and aligned (checked); the contract: it points to an estimate.
        unsafe { out.write(e) };
        code
    })
}

/// The reset of the state `H` behind `state`: `ALGOBS_OK` or the error code.
///
/// # Safety
/// As for `algobs_fm_update`'s `state`.
#[allow(unsafe_code)]
pub(crate) unsafe fn reset<H: Header>(state: *mut c_void) -> i32 {
    // SAFETY: the caller's contract.
    guard(|| match unsafe { state_mut::<H>(state) } {
        Err(code) => code,
        Ok(s) => {
            s.reset();
            ALGOBS_OK
        }
    })
}
