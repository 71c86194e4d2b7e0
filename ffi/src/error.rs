//! The status codes every entry point returns, the thread-local message of the last error, and
//! the guard that runs each entry point's body: a panic is caught there and never unwinds into
//! the caller (proofs/ffi.md §2).

use std::cell::RefCell;
use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// What a call did. Every function of the library returns one; `SORDALEN_STATUS_OK` (0) is
/// success, and any other value leaves the out-pointers untouched and sets the message that
/// `sordalen_last_error` returns on the calling thread.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SordalenStatus {
    /// Success.
    Ok = 0,
    /// A pointer argument that must not be null was null.
    NullPointer = 1,
    /// A number is NaN or infinite.
    NotFinite = 2,
    /// A number, a length or an enumeration value is out of its range.
    InvalidArgument = 3,
    /// The gains were rejected (γ or k not finite and > 0).
    Gains = 4,
    /// The actuator limits or the speed limit were rejected.
    Limits = 5,
    /// The arrival tolerances of the point law were rejected.
    Arrival = 6,
    /// The sequencer settings were rejected.
    Config = 7,
    /// The waypoints were rejected (the message names the waypoint, 1-based, and the field).
    Path = 8,
    /// The route, its settings or the dense poses were rejected, or no route was found (the
    /// message names the pose, 0-based, or the setting).
    Route = 9,
    /// The buffer given to `sordalen_last_error_copy` is too small for the message.
    BufferTooSmall = 10,
    /// An internal error: the library panicked, and the panic was caught at the boundary. It is a
    /// bug of the library; please report the message.
    Internal = 11,
}

/// An error at the boundary: its status and its message.
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    /// The status returned.
    pub status: SordalenStatus,
    /// The message, as `sordalen_last_error` gives it.
    pub message: String,
}

impl Error {
    /// The error of `status` with `message`.
    pub fn new(status: SordalenStatus, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
        }
    }
}

thread_local! {
    /// The message of the last failed call on this thread (empty before any).
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

/// Sets the message of the last error on this thread. A NUL inside the message (none of the
/// library's messages has one) is replaced by a space.
fn set_last_error(message: &str) {
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    // During the thread's teardown there is no thread-local any more: the message is dropped.
    let _ = LAST_ERROR.try_with(|last| *last.borrow_mut() = text);
}

/// Runs the body of an entry point named `name`: its `Ok` is `SORDALEN_STATUS_OK`; its `Err`
/// sets the message `name: message` and returns the error's status; a panic is caught, sets
/// the message `name: internal error: ...` and returns `SORDALEN_STATUS_INTERNAL`.
pub fn guard(name: &str, body: impl FnOnce() -> Result<(), Error>) -> SordalenStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => SordalenStatus::Ok,
        Ok(Err(e)) => {
            set_last_error(&format!("{name}: {}", e.message));
            e.status
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".to_owned());
            set_last_error(&format!("{name}: internal error: {what}"));
            SordalenStatus::Internal
        }
    }
}

/// The message of the last failed call on the calling thread, as a NUL-terminated UTF-8 string
/// ("" before any). Each message starts with the name of the function that failed and names the
/// argument, field, waypoint (1-based) or route pose (0-based) at fault, as the Rust errors do.
/// The pointer stays valid until the next failed call on the same thread; successful calls leave
/// the message as it was. Never null; the caller must not free it. Allocates nothing.
#[unsafe(no_mangle)]
pub extern "C" fn sordalen_last_error() -> *const c_char {
    // The thread-local outlives the call; its buffer moves only when a later failure replaces it.
    // During the thread's teardown (no thread-local any more) the message is "".
    catch_unwind(|| LAST_ERROR.try_with(|last| last.borrow().as_ptr()).ok())
        .ok()
        .flatten()
        .unwrap_or(c"".as_ptr())
}

/// Copies the message of the last failed call on the calling thread, NUL-terminated, into
/// `buffer` of `capacity` bytes, and writes the number of bytes it needs (with the NUL) to
/// `needed` (when not null). `SORDALEN_STATUS_BUFFER_TOO_SMALL` when `capacity` is smaller
/// (nothing is copied; the message is kept); `SORDALEN_STATUS_NULL_POINTER` when `buffer` is
/// null and `capacity` is not 0. This call does not replace the message it copies.
///
/// # Safety
/// `buffer` must point to `capacity` writable bytes; `needed` must be null or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_last_error_copy(
    buffer: *mut c_char,
    capacity: usize,
    needed: *mut usize,
) -> SordalenStatus {
    let copy = catch_unwind(|| {
        LAST_ERROR.with(|last| {
            let last = last.borrow();
            let bytes = last.as_bytes_with_nul();
            if !needed.is_null() {
                // SAFETY: the caller gives a valid `needed` or null, checked above.
                unsafe { *needed = bytes.len() };
            }
            if capacity < bytes.len() {
                return if buffer.is_null() && capacity != 0 {
                    SordalenStatus::NullPointer
                } else {
                    SordalenStatus::BufferTooSmall
                };
            }
            if buffer.is_null() {
                return SordalenStatus::NullPointer;
            }
            // SAFETY: `buffer` holds `capacity` ≥ bytes.len() writable bytes (the caller's
            // promise), and it cannot overlap the thread-local's own buffer.
            unsafe {
                std::ptr::copy_nonoverlapping(bytes.as_ptr().cast(), buffer, bytes.len());
            }
            SordalenStatus::Ok
        })
    });
    copy.unwrap_or(SordalenStatus::Internal)
}
