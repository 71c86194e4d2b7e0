//! The pointer checks of the boundary: reading an argument, writing a result, borrowing a
//! handle, boxing a new one and freeing it. Every raw pointer the library receives goes through
//! one of these, so that a null pointer is an error code (proofs/ffi.md §1) and every `unsafe`
//! dereference sits in this file.

use crate::error::{Error, SordalenStatus};

/// The error for the null pointer argument `name`.
fn null(name: &str) -> Error {
    Error::new(
        SordalenStatus::NullPointer,
        format!("{name} is a null pointer"),
    )
}

/// The value `ptr` points to, copied; `name` names the argument in the error.
///
/// # Safety
/// `ptr` must be null or point to a valid, initialised `T`.
pub unsafe fn read<T: Copy>(ptr: *const T, name: &str) -> Result<T, Error> {
    // SAFETY: non-null by the check; valid and initialised by the caller's promise.
    (!ptr.is_null())
        .then(|| unsafe { *ptr })
        .ok_or_else(|| null(name))
}

/// The value `ptr` points to, or `default` when `ptr` is null (an optional argument).
///
/// # Safety
/// `ptr` must be null or point to a valid, initialised `T`.
pub unsafe fn read_or<T: Copy>(ptr: *const T, default: T) -> T {
    // SAFETY: non-null by the check; valid by the caller's promise.
    if ptr.is_null() {
        default
    } else {
        unsafe { *ptr }
    }
}

/// The `len` values from `ptr` as a slice; `name` names the argument. A null `ptr` is an error
/// unless `len` is 0 (then the slice is empty).
///
/// # Safety
/// `ptr` must be null or point to `len` valid, initialised `T`s that stay unchanged during the
/// call.
pub unsafe fn slice<'a, T>(ptr: *const T, len: usize, name: &str) -> Result<&'a [T], Error> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(null(name));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Error::new(
            SordalenStatus::InvalidArgument,
            format!("{name}: length {len} is too large"),
        ));
    }
    // SAFETY: non-null, and `len` values there by the caller's promise; the size fits isize.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// Checks that the out-pointer `ptr` (the argument `name`) is not null, before any work.
pub fn check_out<T>(ptr: *mut T, name: &str) -> Result<(), Error> {
    if ptr.is_null() {
        Err(null(name))
    } else {
        Ok(())
    }
}

/// Writes `value` to the out-pointer `ptr`, checked by [`check_out`] before.
///
/// # Safety
/// `ptr` must be null or valid for a write of `T`.
pub unsafe fn write<T>(ptr: *mut T, value: T, name: &str) -> Result<(), Error> {
    check_out(ptr, name)?;
    // SAFETY: non-null by the check; writable by the caller's promise. `write` does not drop
    // whatever uninitialised bytes were there.
    unsafe { ptr.write(value) };
    Ok(())
}

/// The handle `ptr` (the argument `name`), borrowed for the call.
///
/// # Safety
/// `ptr` must be null or a live handle of this type made by this library, used by no other
/// thread during the call.
pub unsafe fn borrow<'a, T>(ptr: *const T, name: &str) -> Result<&'a T, Error> {
    // SAFETY: non-null by the check; a live handle by the caller's promise.
    unsafe { ptr.as_ref() }.ok_or_else(|| null(name))
}

/// The handle `ptr` (the argument `name`), borrowed mutably for the call.
///
/// # Safety
/// As [`borrow`], and no other reference to it exists during the call.
pub unsafe fn borrow_mut<'a, T>(ptr: *mut T, name: &str) -> Result<&'a mut T, Error> {
    // SAFETY: non-null by the check; a live, unaliased handle by the caller's promise.
    unsafe { ptr.as_mut() }.ok_or_else(|| null(name))
}

/// A new handle holding `value`, written to the out-pointer `out` (checked before).
///
/// # Safety
/// As [`write()`].
pub unsafe fn give<T>(out: *mut *mut T, value: T, name: &str) -> Result<(), Error> {
    check_out(out, name)?;
    let handle = Box::into_raw(Box::new(value));
    // SAFETY: `out` is non-null (checked) and writable by the caller's promise.
    unsafe { out.write(handle) };
    Ok(())
}

/// Frees the handle `ptr`; null is accepted and does nothing.
///
/// # Safety
/// `ptr` must be null or a live handle of this type made by this library and not freed before.
pub unsafe fn free<T>(ptr: *mut T) {
    if !ptr.is_null() {
        // SAFETY: made by `Box::into_raw` in `give` and not freed before (the caller's promise).
        drop(unsafe { Box::from_raw(ptr) });
    }
}
