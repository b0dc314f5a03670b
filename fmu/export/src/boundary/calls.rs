//! The calls that FMI 2.0 and 3.0 make alike, with the same C types (an
//! instance pointer, doubles, an FMU state pointer, bytes): each version's
//! C function hands on to one of these, which names the call as the
//! instance's version does.
//!
//! The safety contract of every function is the standard's: `c` is the
//! instance an instantiate function returned, not called from two threads
//! at once, and arrays hold the stated number of elements.

use std::ffi::c_void;

use super::{array, array_mut, refuse, run, status};
use crate::{Call, Fail, Model, Slave, Snapshot};

/// The status: FMI 2's, whose OK and Error are FMI 3's too.
pub(crate) type Status = fmi_sys::fmi2::fmi2Status;

/// Runs `body` on the slave behind `c` as the function of `call`, named as
/// the instance's FMI version names it.
pub(crate) fn call<M: Model>(
    c: *mut c_void,
    call: Call,
    body: impl FnOnce(&mut Slave<M>) -> Result<(), Fail>,
) -> Status {
    status(run::<M>(c, super::Function::Of(call), body))
}

pub(crate) fn exit_initialization_mode<M: Model>(c: *mut c_void) -> Status {
    call::<M>(c, Call::ExitInitializationMode, |s| {
        s.exit_initialization_mode()
    })
}

pub(crate) fn enter_event_mode<M: Model>(c: *mut c_void) -> Status {
    call::<M>(c, Call::EnterEventMode, |s| s.enter_event_mode())
}

pub(crate) fn enter_continuous_time_mode<M: Model>(c: *mut c_void) -> Status {
    call::<M>(c, Call::EnterContinuousTimeMode, |s| {
        s.enter_continuous_time_mode()
    })
}

pub(crate) fn terminate<M: Model>(c: *mut c_void) -> Status {
    call::<M>(c, Call::Terminate, |s| s.terminate())
}

pub(crate) fn reset<M: Model>(c: *mut c_void) -> Status {
    call::<M>(c, Call::Reset, |s| s.reset())
}

pub(crate) fn set_time<M: Model>(c: *mut c_void, time: f64) -> Status {
    call::<M>(c, Call::SetTime, |s| s.set_time(time))
}

/// # Safety
/// `x` holds `nx` elements.
pub(crate) unsafe fn set_continuous_states<M: Model>(
    c: *mut c_void,
    x: *const f64,
    nx: usize,
) -> Status {
    call::<M>(c, Call::SetContinuousStates, |s| {
        // SAFETY: `x` holds `nx` elements by the contract.
        s.set_continuous_states(unsafe { array(x, nx) }?)
    })
}

/// # Safety
/// `derivatives` holds `nx` writable elements.
pub(crate) unsafe fn get_derivatives<M: Model>(
    c: *mut c_void,
    derivatives: *mut f64,
    nx: usize,
) -> Status {
    call::<M>(c, Call::GetDerivatives, |s| {
        // SAFETY: `derivatives` holds `nx` elements by the contract.
        s.get_derivatives(unsafe { array_mut(derivatives, nx) }?)
    })
}

pub(crate) fn get_event_indicators<M: Model>(c: *mut c_void, ni: usize) -> Status {
    call::<M>(c, Call::GetEventIndicators, |s| s.get_event_indicators(ni))
}

/// # Safety
/// `x` holds `nx` writable elements.
pub(crate) unsafe fn get_continuous_states<M: Model>(
    c: *mut c_void,
    x: *mut f64,
    nx: usize,
) -> Status {
    call::<M>(c, Call::GetContinuousStates, |s| {
        // SAFETY: `x` holds `nx` elements by the contract.
        s.get_continuous_states(unsafe { array_mut(x, nx) }?)
    })
}

/// # Safety
/// `nominals` holds `nx` writable elements.
pub(crate) unsafe fn get_nominals<M: Model>(
    c: *mut c_void,
    nominals: *mut f64,
    nx: usize,
) -> Status {
    call::<M>(c, Call::GetNominalsOfContinuousStates, |s| {
        // SAFETY: `nominals` holds `nx` elements by the contract.
        s.get_nominals(unsafe { array_mut(nominals, nx) }?)
    })
}

/// # Safety
/// `slot` is valid for writes; a non-null `*slot` came from this module.
unsafe fn store<M: Model>(slot: *mut *mut c_void, snapshot: Snapshot<M>) -> Result<(), Fail> {
    if slot.is_null() {
        return refuse("null FMU state pointer");
    }
    // SAFETY: `slot` is valid by the caller's contract.
    let existing = unsafe { *slot } as *mut Snapshot<M>;
    if existing.is_null() {
        // SAFETY: as above; the box is freed by `free_state`.
        unsafe { *slot = Box::into_raw(Box::new(snapshot)) as *mut c_void };
    } else {
        // SAFETY: a non-null state came from Box::into_raw here.
        unsafe { *existing = snapshot };
    }
    Ok(())
}

/// # Safety
/// A non-null `state` came from this module and is not freed.
unsafe fn snapshot<'a, M: Model>(state: *mut c_void) -> Result<&'a Snapshot<M>, Fail> {
    if state.is_null() {
        return Err(Fail::Refused("null FMU state".into()));
    }
    // SAFETY: by the caller's contract.
    Ok(unsafe { &*(state as *const Snapshot<M>) })
}

/// # Safety
/// `slot` is writable and holds null or a state of this module.
pub(crate) unsafe fn get_state<M: Model>(c: *mut c_void, slot: *mut *mut c_void) -> Status {
    call::<M>(c, Call::GetFMUstate, |s| {
        let snap = s.get_state()?;
        // SAFETY: the importer passes a writable slot holding null or a state of ours.
        unsafe { store(slot, snap) }
    })
}

/// # Safety
/// `state` is null or a state of this module, not freed.
pub(crate) unsafe fn set_state<M: Model>(c: *mut c_void, state: *mut c_void) -> Status {
    call::<M>(c, Call::SetFMUstate, |s| {
        // SAFETY: the importer passes a state it got from this FMU.
        s.set_state(unsafe { snapshot(state) }?)
    })
}

/// # Safety
/// `slot` is valid and holds null or a state of this module.
pub(crate) unsafe fn free_state<M: Model>(c: *mut c_void, slot: *mut *mut c_void) -> Status {
    call::<M>(c, Call::FreeFMUstate, |s| {
        s.require(Call::FreeFMUstate)?;
        if slot.is_null() {
            return refuse("null FMU state pointer");
        }
        // SAFETY: the slot is valid and holds null or a state from Box::into_raw.
        let state = unsafe { *slot } as *mut Snapshot<M>;
        if !state.is_null() {
            // SAFETY: as above; the slot is cleared so it is freed once.
            unsafe {
                drop(Box::from_raw(state));
                *slot = std::ptr::null_mut();
            }
        }
        Ok(())
    })
}

/// # Safety
/// `state` is null or a state of this module; `size` is writable or null.
pub(crate) unsafe fn serialized_size<M: Model>(
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    call::<M>(c, Call::SerializedFMUstateSize, |s| {
        s.require(Call::SerializedFMUstateSize)?;
        // SAFETY: the importer passes a state it got from this FMU.
        let n = unsafe { snapshot::<M>(state) }?.serialize().len();
        // SAFETY: `size` is writable by the contract (checked for null).
        match unsafe { size.as_mut() } {
            Some(size) => *size = n,
            None => return refuse("null size pointer"),
        }
        Ok(())
    })
}

/// # Safety
/// `state` is null or a state of this module; `out` holds `size` bytes.
pub(crate) unsafe fn serialize<M: Model>(
    c: *mut c_void,
    state: *mut c_void,
    out: *mut u8,
    size: usize,
) -> Status {
    call::<M>(c, Call::SerializeFMUstate, |s| {
        s.require(Call::SerializeFMUstate)?;
        // SAFETY: the importer passes a state it got from this FMU.
        let bytes = unsafe { snapshot::<M>(state) }?.serialize();
        if bytes.len() != size {
            return Err(Fail::Refused(format!(
                "buffer of {size} bytes given, the state needs {} (ask for its serialized size)",
                bytes.len()
            )));
        }
        // SAFETY: the buffer holds `size` bytes by the contract.
        let out = unsafe { array_mut(out, size) }?;
        out.copy_from_slice(&bytes);
        Ok(())
    })
}

/// # Safety
/// `bytes` holds `size` bytes; `slot` is writable and holds null or a
/// state of this module.
pub(crate) unsafe fn deserialize<M: Model>(
    c: *mut c_void,
    bytes: *const u8,
    size: usize,
    slot: *mut *mut c_void,
) -> Status {
    call::<M>(c, Call::DeSerializeFMUstate, |s| {
        s.require(Call::DeSerializeFMUstate)?;
        // SAFETY: the buffer holds `size` bytes by the contract.
        let bytes = unsafe { array(bytes, size) }?;
        let snap = Snapshot::<M>::deserialize(bytes)?;
        // SAFETY: the importer passes a writable slot holding null or a state of ours.
        unsafe { store(slot, snap) }
    })
}
