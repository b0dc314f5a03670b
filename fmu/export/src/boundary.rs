//! The C boundary that FMI 2.0 and 3.0 share: an instance pointer and
//! the slave behind it, the importer's logger in either version's words,
//! and one way to run a call on an instance, with its panics caught and
//! its log sent. With the two versions' `ffi` modules, the crate's only
//! unsafe code.

use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi_sys::fmi2::*;
use fmi_sys::fmi3::{fmi3InstanceEnvironment, fmi3LogMessageCallback};

use crate::{Call, Category, Fail, Model, Slave};

pub(crate) mod calls;

/// What an instance pointer of either FMI version points to.
struct Component<M: Model> {
    slave: Slave<M>,
    logger: Logger,
}

/// The importer's logger, as each version of the standard hands it over.
pub(crate) enum Logger {
    Fmi2 {
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        name: CString,
    },
    Fmi3 {
        callback: fmi3LogMessageCallback,
        environment: fmi3InstanceEnvironment,
    },
}

impl Logger {
    /// Sends one message, if the importer gave a logger.
    pub(crate) fn send(&self, error: bool, category: &str, message: &str) {
        let category = CString::new(category).unwrap_or_default();
        match self {
            Logger::Fmi2 {
                callback,
                environment,
                name,
            } => {
                let Some(logger) = callback else { return };
                // The text goes as the format string with no arguments, as
                // the Reference FMUs do, so that loggers that do not format
                // (fmpy's) read it too; '%' is escaped for those that do.
                let message =
                    CString::new(message.replace('\0', " ").replace('%', "%%")).unwrap_or_default();
                let status = if error {
                    fmi2Status_fmi2Error
                } else {
                    fmi2Status_fmi2OK
                };
                // SAFETY: `logger` is the importer's callback (FMI 2.0,
                // 2.1.5), valid as long as the instance; every string is
                // NUL-terminated and outlives the call; the format has no
                // conversions, so no variadic argument is read.
                unsafe {
                    logger(
                        *environment,
                        name.as_ptr(),
                        status,
                        category.as_ptr(),
                        message.as_ptr(),
                    )
                };
            }
            Logger::Fmi3 {
                callback,
                environment,
            } => {
                let Some(logger) = callback else { return };
                let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
                let status = if error {
                    fmi_sys::fmi3::fmi3Status_fmi3Error
                } else {
                    fmi_sys::fmi3::fmi3Status_fmi3OK
                };
                // SAFETY: `logger` is the importer's callback (FMI 3.0,
                // 2.3.1), valid as long as the instance; both strings are
                // NUL-terminated and outlive the call (FMI 3 messages are
                // not format strings).
                unsafe { logger(*environment, status, category.as_ptr(), message.as_ptr()) };
            }
        }
    }
}

impl<M: Model> Component<M> {
    fn flush(&mut self) {
        if !self.slave.has_log() {
            return;
        }
        for record in self.slave.drain_log() {
            self.logger
                .send(record.error, record.category.name(), &record.message);
        }
    }
}

fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The status of what [`run`] returned.
pub(crate) fn status(ran: Option<bool>) -> fmi2Status {
    match ran {
        Some(true) => fmi2Status_fmi2OK,
        _ => fmi2Status_fmi2Error,
    }
}

/// An FMI function, as logged.
#[derive(Clone, Copy)]
pub(crate) enum Function {
    /// The one of this call, in the instance's FMI version.
    Of(Call),
    /// An FMI 3.0 function without an FMI 2.0 counterpart.
    Named(&'static str),
}

/// Runs `body` on the slave behind instance pointer `c` as `function`,
/// logging the call and any failure or panic: `Some(true)` if it
/// succeeded, `Some(false)` if it failed, `None` for a null pointer.
pub(crate) fn run<M: Model>(
    c: *mut std::ffi::c_void,
    function: Function,
    body: impl FnOnce(&mut Slave<M>) -> Result<(), Fail>,
) -> Option<bool> {
    if c.is_null() {
        return None;
    }
    // SAFETY: a non-null pointer is the one the instantiate function returned
    // and the importer has not freed it; FMI forbids concurrent calls on one
    // instance, so this is the only reference to it.
    let component = unsafe { &mut *(c as *mut Component<M>) };
    let function = match (function, &component.logger) {
        (Function::Named(name), _) => name,
        (Function::Of(call), Logger::Fmi2 { .. }) => call.name(),
        (Function::Of(call), Logger::Fmi3 { .. }) => call.fmi3_name(),
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let slave = &mut component.slave;
        if slave.is_logging(Category::Calls) {
            slave.note(Category::Calls, false, function.to_string());
        }
        let result = body(slave);
        slave.finish(function, result)
    }));
    let succeeded = match outcome {
        Ok(result) => result.is_ok(),
        Err(panic) => {
            let message = format!("internal error: {}", panic_message(&*panic));
            let _ = component
                .slave
                .finish::<()>(function, Err(Fail::Broken(message)));
            false
        }
    };
    component.flush();
    Some(succeeded)
}

/// An importer's array as a slice; empty when `n` is 0 whatever the pointer.
///
/// # Safety
/// A non-null `ptr` points to `n` valid elements that outlive the call.
pub(crate) unsafe fn array<'a, T>(ptr: *const T, n: usize) -> Result<&'a [T], Fail> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(Fail::Refused("null array".into()))
    } else {
        // SAFETY: non-null and, by the caller's contract, `n` elements long.
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`array`], and nothing else refers to the elements during the call.
pub(crate) unsafe fn array_mut<'a, T>(ptr: *mut T, n: usize) -> Result<&'a mut [T], Fail> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(Fail::Refused("null array".into()))
    } else {
        // SAFETY: non-null, `n` elements long and exclusive by the contract.
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// A non-null `ptr` is a NUL-terminated string that outlives the call.
pub(crate) unsafe fn text<'a>(ptr: *const c_char) -> Option<&'a str> {
    if ptr.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(ptr) }.to_str().ok()
}

pub(crate) fn refuse(message: &str) -> Result<(), Fail> {
    Err(Fail::Refused(message.to_string()))
}

/// A new instance from `make`, or null with the reason sent to `logger` as
/// that of FMI function `function`.
pub(crate) fn instantiate<M: Model>(
    logger: Logger,
    function: &str,
    make: impl FnOnce() -> Result<Slave<M>, String>,
) -> *mut std::ffi::c_void {
    let made = catch_unwind(AssertUnwindSafe(make))
        .unwrap_or_else(|panic| Err(format!("internal error: {}", panic_message(&*panic))));
    match made {
        Ok(slave) => Box::into_raw(Box::new(Component { slave, logger })) as *mut std::ffi::c_void,
        Err(why) => {
            logger.send(
                true,
                Category::StatusError.name(),
                &format!("{function}: {why}"),
            );
            std::ptr::null_mut()
        }
    }
}

/// Frees an instance made by [`instantiate`].
///
/// # Safety
/// A non-null `c` came from [`instantiate`] and is not used again.
pub(crate) unsafe fn free<M: Model>(c: *mut std::ffi::c_void) {
    if c.is_null() {
        return;
    }
    // SAFETY: the pointer came from Box::into_raw in `instantiate` and the
    // standard makes this its last use.
    let component = unsafe { Box::from_raw(c as *mut Component<M>) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(component)));
}

/// The log categories an importer names.
///
/// # Safety
/// A non-null `categories` holds `n` NUL-terminated strings.
pub(crate) unsafe fn category_names<'a>(
    categories: *const *const c_char,
    n: usize,
) -> Result<Vec<&'a str>, Fail> {
    // SAFETY: by the caller's contract.
    let pointers = unsafe { array(categories, n) }?;
    pointers
        .iter()
        // SAFETY: each is a NUL-terminated string by the contract.
        .map(|p| {
            unsafe { text(*p) }.ok_or_else(|| Fail::Refused("null or non-UTF-8 category".into()))
        })
        .collect()
}

/// Writes `value` through an importer's out-pointer, refusing a null one.
///
/// # Safety
/// A non-null `ptr` is valid for writes.
pub(crate) unsafe fn put<T>(ptr: *mut T, what: &str, value: T) -> Result<(), Fail> {
    // SAFETY: by the caller's contract; null is checked.
    match unsafe { ptr.as_mut() } {
        Some(slot) => {
            *slot = value;
            Ok(())
        }
        None => Err(Fail::Refused(format!("null {what} pointer"))),
    }
}
