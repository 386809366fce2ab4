//! Checked conversions of the raw pointers callers pass: null, alignment and length checks
//! before anything is read or written, so a refused call leaves the caller's memory untouched.

use std::ffi::{CStr, c_char};

use crate::error::{Error, TensionStatus};

/// A string argument as `&str`.
///
/// # Safety
///
/// `ptr` is null or points to a NUL-terminated string that stays valid and unchanged for `'a`.
pub(crate) unsafe fn read_str<'a>(ptr: *const c_char, what: &str) -> Result<&'a str, Error> {
    if ptr.is_null() {
        return Err(Error::null(what));
    }
    // SAFETY: non-null, and the caller guarantees a NUL-terminated string valid for 'a.
    let c = unsafe { CStr::from_ptr(ptr) };
    c.to_str().map_err(|e| {
        Error::new(
            TensionStatus::InvalidUtf8,
            format!("`{what}` is not UTF-8 (invalid byte at offset {})", e.valid_up_to()),
        )
    })
}

/// A nullable string argument: `None` for null.
///
/// # Safety
///
/// As [`read_str`].
pub(crate) unsafe fn read_opt_str<'a>(ptr: *const c_char, what: &str) -> Result<Option<&'a str>, Error> {
    if ptr.is_null() {
        Ok(None)
    } else {
        // SAFETY: as the caller guarantees.
        unsafe { read_str(ptr, what) }.map(Some)
    }
}

/// The first `needed` elements of a caller's output buffer of `len` elements; refused (and
/// nothing written) if null, misaligned or shorter than `needed`.
///
/// # Safety
///
/// `ptr` is null or valid for writes of `len` elements of `T` for `'a`, and not aliased.
pub(crate) unsafe fn out_slice<'a, T>(
    ptr: *mut T,
    len: usize,
    needed: usize,
    what: &str,
) -> Result<&'a mut [T], Error> {
    if ptr.is_null() {
        return Err(Error::null(what));
    }
    if !ptr.is_aligned() {
        return Err(Error::invalid(format!(
            "`{what}` is not aligned to {} bytes",
            std::mem::align_of::<T>()
        )));
    }
    if len < needed {
        return Err(Error::new(
            TensionStatus::BufferTooSmall,
            format!("`{what}` holds {len} elements, {needed} are needed; nothing was written"),
        ));
    }
    // SAFETY: non-null, aligned, and the caller guarantees `len >= needed` writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, needed) })
}

/// A caller's input array of `len` elements.
///
/// # Safety
///
/// `ptr` is null or valid for reads of `len` elements of `T` for `'a`, unchanged meanwhile.
pub(crate) unsafe fn in_slice<'a, T>(ptr: *const T, len: usize, what: &str) -> Result<&'a [T], Error> {
    if ptr.is_null() {
        return Err(Error::null(what));
    }
    if !ptr.is_aligned() {
        return Err(Error::invalid(format!(
            "`{what}` is not aligned to {} bytes",
            std::mem::align_of::<T>()
        )));
    }
    // SAFETY: non-null, aligned, and the caller guarantees `len` readable elements.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// Writes one value through an output pointer.
///
/// # Safety
///
/// `ptr` is null or valid for a write of one `T`.
pub(crate) unsafe fn write_out<T>(ptr: *mut T, value: T, what: &str) -> Result<(), Error> {
    if ptr.is_null() {
        return Err(Error::null(what));
    }
    if !ptr.is_aligned() {
        return Err(Error::invalid(format!(
            "`{what}` is not aligned to {} bytes",
            std::mem::align_of::<T>()
        )));
    }
    // SAFETY: non-null, aligned, and the caller guarantees it is writable.
    unsafe { ptr.write(value) };
    Ok(())
}

/// Checks an optional output pointer before any work, so a misaligned one refuses the call
/// before anything changes: `true` if it is to be written.
pub(crate) fn check_out_opt<T>(ptr: *mut T, what: &str) -> Result<bool, Error> {
    if ptr.is_null() {
        Ok(false)
    } else if ptr.is_aligned() {
        Ok(true)
    } else {
        Err(Error::invalid(format!(
            "`{what}` is not aligned to {} bytes",
            std::mem::align_of::<T>()
        )))
    }
}

/// A handle argument as a shared reference.
///
/// # Safety
///
/// `ptr` is null or a live handle of type `T` made by this library and not yet freed.
pub(crate) unsafe fn handle<'a, T>(ptr: *const T, what: &str) -> Result<&'a T, Error> {
    // SAFETY: the caller guarantees a live handle or null.
    unsafe { ptr.as_ref() }.ok_or_else(|| Error::null(what))
}

/// Hands a new handle to the caller through `out` (checked non-null before any work by
/// [`clear_out`]).
///
/// # Safety
///
/// `out` is valid for a write of one pointer.
pub(crate) unsafe fn give<T>(out: *mut *mut T, value: T) {
    let raw = Box::into_raw(Box::new(value));
    // SAFETY: the caller checked `out` with `clear_out` and guarantees it is writable.
    unsafe { out.write(raw) };
}

/// Checks an output handle pointer and sets it to null, so a failed call leaves null there.
///
/// # Safety
///
/// `out` is null or valid for a write of one pointer.
pub(crate) unsafe fn clear_out<T>(out: *mut *mut T, what: &str) -> Result<(), Error> {
    // SAFETY: as the caller guarantees.
    unsafe { write_out(out, std::ptr::null_mut(), what) }
}

/// Frees a handle made by [`give`]; null is ignored.
///
/// # Safety
///
/// `ptr` is null or a live handle of type `T` made by this library, not used again afterwards.
pub(crate) unsafe fn free<T>(ptr: *mut T) {
    if !ptr.is_null() {
        // SAFETY: made by `Box::into_raw` in `give`, freed once, as the caller guarantees.
        drop(unsafe { Box::from_raw(ptr) });
    }
}
