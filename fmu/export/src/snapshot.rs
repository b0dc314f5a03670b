//! A saved FMU state and its bytes: what fmi2GetFMUstate keeps and
//! fmi2SerializeFMUstate writes, read back with the setters' checks.

use crate::fmi2::description;
use crate::slave::check_value;
use crate::{Access, Fail, Mode, Model};

/// A saved FMU state (fmi2GetFMUstate): everything but the log settings.
#[derive(Clone, Debug)]
pub struct Snapshot<M> {
    pub(crate) model: M,
    pub(crate) mode: Mode,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) accepted: f64,
}

/// The form's name and version. A state saved in the first form, which had
/// no checksum, starts with [`UNCHECKED_MAGIC`] and is refused by name.
const SNAPSHOT_MAGIC: &[u8; 8] = b"FMUSNAP2";
const UNCHECKED_MAGIC: &[u8; 8] = b"FMI2SNAP";
/// The magic, then the CRC-32 of every byte after it.
const SEAL: usize = 8 + 4;

impl<M: Model> Snapshot<M> {
    /// Bytes that restore this state bit for bit: the magic and a CRC-32 of
    /// the rest, a header naming the model (its GUID), the mode and the
    /// times, then every settable variable in table order, then the model's
    /// hidden state, all little-endian. The checksum makes a damaged copy
    /// fail as a whole, before any value in it is believed.
    pub fn serialize(&self) -> Vec<u8> {
        let guid = description::guid::<M>();
        let vars: Vec<f64> = M::variables()
            .iter()
            .filter(|v| v.is_settable())
            .map(|v| v.get_f64(&self.model))
            .collect();
        let mut hidden = Vec::new();
        self.model.hidden_state(&mut hidden);
        let mut out = Vec::with_capacity(64 + 8 * (vars.len() + hidden.len()));
        out.extend_from_slice(SNAPSHOT_MAGIC);
        out.extend_from_slice(&[0; 4]);
        out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
        out.extend_from_slice(guid.as_bytes());
        out.push(mode_code(self.mode));
        out.extend_from_slice(&self.start_time.to_le_bytes());
        out.extend_from_slice(&self.stop_time.unwrap_or(f64::NAN).to_le_bytes());
        out.extend_from_slice(&self.accepted.to_le_bytes());
        out.extend_from_slice(&self.time.to_le_bytes());
        for list in [&vars, &hidden] {
            out.extend_from_slice(&(list.len() as u32).to_le_bytes());
            for v in list.iter() {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        let crc = crc32fast::hash(&out[SEAL..]);
        out[8..SEAL].copy_from_slice(&crc.to_le_bytes());
        out
    }

    /// The inverse of [`Snapshot::serialize`]; refuses bytes whose checksum
    /// fails, those of another form, model or model version, and a
    /// truncated buffer.
    pub fn deserialize(bytes: &[u8]) -> Result<Self, Fail> {
        unsealed(bytes)?;
        let mut r = Reader { bytes, at: SEAL };
        let mode = header::<M>(&mut r)?;
        let Times {
            start_time,
            stop,
            accepted,
            time,
        } = times(&mut r)?;
        let vars = r.f64_list().ok_or_else(|| bad("truncated"))?;
        let hidden = r.f64_list().ok_or_else(|| bad("truncated"))?;
        if r.at != bytes.len() {
            return Err(bad("trailing bytes"));
        }
        let mut model = model_from::<M>(&vars, &hidden)?;
        model.set_time(time);
        // A state past initialization passed fmi2ExitInitializationMode's
        // checks; the bytes must too.
        if matches!(
            mode,
            Mode::StepComplete | Mode::Terminated | Mode::EventMode | Mode::ContinuousTimeMode
        ) {
            started(&model, time)?;
        }
        Ok(Snapshot {
            model,
            mode,
            time,
            start_time,
            stop_time: (!stop.is_nan()).then_some(stop),
            accepted,
        })
    }
}

fn bad(why: &str) -> Fail {
    Fail::Refused(format!("not a serialized FMU state of this model: {why}"))
}

/// The magic of this form and a checksum that holds.
fn unsealed(bytes: &[u8]) -> Result<(), Fail> {
    let crc = bytes.get(8..SEAL).and_then(|c| <[u8; 4]>::try_from(c).ok());
    let (Some(magic), Some(crc)) = (bytes.get(..8), crc) else {
        return Err(bad("too short"));
    };
    if magic == UNCHECKED_MAGIC {
        return Err(bad(
            "it is in the first form of saved states, which had no checksum; save it again with this FMU",
        ));
    }
    if magic != SNAPSHOT_MAGIC {
        return Err(bad("wrong header"));
    }
    if crc32fast::hash(&bytes[SEAL..]) != u32::from_le_bytes(crc) {
        return Err(bad("its checksum fails: the bytes were damaged"));
    }
    Ok(())
}

/// Model `M`'s GUID and a mode a state can be saved in.
fn header<M: Model>(r: &mut Reader) -> Result<Mode, Fail> {
    let guid_len = r.u32().ok_or_else(|| bad("truncated"))? as usize;
    let guid = r.take(guid_len).ok_or_else(|| bad("truncated"))?;
    if guid != description::guid::<M>().as_bytes() {
        return Err(bad(
            "it was saved by a different model version (GUID differs)",
        ));
    }
    r.take(1)
        .and_then(|b| mode_from_code(b[0]))
        .filter(|m| Mode::SAVED.contains(m))
        .ok_or_else(|| bad("unknown mode"))
}

/// A saved state's times.
struct Times {
    start_time: f64,
    /// NaN: none.
    stop: f64,
    accepted: f64,
    time: f64,
}

/// The start, stop, accepted and current times, with the same checks as
/// fmi2SetupExperiment and fmi2SetTime.
fn times(r: &mut Reader) -> Result<Times, Fail> {
    let mut next = || r.f64().ok_or_else(|| bad("truncated"));
    let (start_time, stop, accepted, time) = (next()?, next()?, next()?, next()?);
    for (name, t) in [
        ("startTime", start_time),
        ("the accepted time", accepted),
        ("the time", time),
    ] {
        if !t.is_finite() {
            return Err(bad(&format!("{name} {t} is not finite")));
        }
    }
    if stop < start_time {
        return Err(bad(&format!(
            "stopTime {stop} is before startTime {start_time}"
        )));
    }
    Ok(Times {
        start_time,
        stop,
        accepted,
        time,
    })
}

/// A model with the settable variables `vars`, in table order, and the
/// hidden state `hidden`. The bytes may come from anywhere: each value
/// passes the same checks as fmi2Set*.
fn model_from<M: Model>(vars: &[f64], hidden: &[f64]) -> Result<M, Fail> {
    let settable: Vec<_> = M::variables().iter().filter(|v| v.is_settable()).collect();
    if vars.len() != settable.len() {
        return Err(bad("wrong number of variables"));
    }
    let mut model = M::default();
    for (var, &value) in settable.into_iter().zip(vars) {
        check_value(var, value).map_err(|f| bad(f.message()))?;
        match var.access {
            Access::Real { set: Some(set), .. } => set(&mut model, value),
            Access::Integer { set: Some(set), .. } if value.fract() == 0.0 => {
                set(&mut model, value as i32)
            }
            Access::Integer { .. } => {
                return Err(bad(&format!(
                    "{} = {value} is not a whole number",
                    var.name
                )));
            }
            Access::Boolean { set: Some(set), .. } if value == 0.0 || value == 1.0 => {
                set(&mut model, value == 1.0)
            }
            Access::Boolean { .. } => {
                return Err(bad(&format!("{} = {value} is not 0 or 1", var.name)));
            }
            _ => unreachable!("filtered to settable variables"),
        }
    }
    model.set_hidden_state(hidden).map_err(|e| bad(&e))?;
    Ok(model)
}

/// What fmi2ExitInitializationMode checks of a model, and a time that
/// resolves its steps.
fn started<M: Model>(model: &M, time: f64) -> Result<(), Fail> {
    model
        .validate()
        .map_err(|e| bad(&format!("invalid parameters: {e}")))?;
    if !model.step_limits().resolves(time) {
        return Err(bad(&format!(
            "time {time} s cannot resolve the model's steps"
        )));
    }
    Ok(())
}

fn mode_code(mode: Mode) -> u8 {
    mode as u8
}

fn mode_from_code(code: u8) -> Option<Mode> {
    Mode::ALL.into_iter().find(|m| *m as u8 == code)
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let slice = self.bytes.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(slice)
    }

    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }

    fn f64(&mut self) -> Option<f64> {
        Some(f64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }

    fn f64_list(&mut self) -> Option<Vec<f64>> {
        let n = self.u32()? as usize;
        if n > self.bytes.len() / 8 {
            return None;
        }
        (0..n).map(|_| self.f64()).collect()
    }
}
