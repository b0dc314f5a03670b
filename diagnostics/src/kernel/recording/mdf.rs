//! An ASAM MDF 4 file (`.mf4`), the format CANape, CANedge and most
//! loggers write, read with `mf4-rs`: each channel group on its own master
//! time channel, each channel with its unit and its conversion applied.

use std::path::Path;

use anyhow::{Result, bail};
use mf4_rs::api::channel::Channel;
use mf4_rs::api::channel_group::ChannelGroup;
use mf4_rs::api::mdf::MDF;
use mf4_rs::blocks::common::DataType;
use mf4_rs::blocks::conversion::ConversionType;

use super::Recorded;
use super::units::Quantity;

/// The identification block every MDF file starts with.
pub const MAGIC: &[u8; 8] = b"MDF     ";

/// Every numeric channel of the MDF 4 file whose bytes are `bytes`, each
/// on its group's time base. A channel that cannot be read as a number is
/// kept with the reason, so that it is refused only when a model reads it.
pub fn read(path: &Path, bytes: Vec<u8>) -> Result<Vec<Recorded>> {
    let mdf = MDF::from_bytes(bytes).map_err(|e| damaged(path, &e))?;
    let mut channels = Vec::new();
    for group in mdf.channel_groups() {
        let time = master_time(&group);
        for channel in group.channels() {
            if matches!(channel.block().channel_type, 2 | 3) {
                continue;
            }
            let name = channel
                .name()
                .map_err(|e| damaged(path, &e))?
                .unwrap_or_default();
            let unit = channel.unit().map_err(|e| damaged(path, &e))?;
            let recorded = match (time.as_ref(), numeric(&channel).as_ref()) {
                (Ok(time), Ok(())) => Recorded {
                    time: time.clone(),
                    values: channel.values_as_f64().map_err(|e| damaged(path, &e))?,
                    ..Recorded::named(name, unit)
                },
                (Err(why), _) | (_, Err(why)) => Recorded {
                    unreadable: Some(why.clone()),
                    ..Recorded::named(name, unit)
                },
            };
            channels.push(recorded);
        }
    }
    Ok(channels)
}

/// The conversions read: those from a number to a number. The ones to or
/// from text (value to text, range to text, text to value, text to text,
/// bit-field text) are refused by name.
fn numeric(channel: &Channel) -> Result<(), String> {
    let block = channel.block();
    let number = matches!(
        block.data_type,
        DataType::UnsignedIntegerLE
            | DataType::UnsignedIntegerBE
            | DataType::SignedIntegerLE
            | DataType::SignedIntegerBE
            | DataType::FloatLE
            | DataType::FloatBE
    );
    if !number {
        return Err(format!(
            "its data type {:?} is not a number",
            block.data_type
        ));
    }
    let Some(conversion) = &block.conversion else {
        return Ok(());
    };
    match conversion.cc_type {
        ConversionType::Identity
        | ConversionType::Linear
        | ConversionType::Rational
        | ConversionType::Algebraic
        | ConversionType::TableLookupInterp
        | ConversionType::TableLookupNoInterp
        | ConversionType::RangeLookup => Ok(()),
        other => Err(format!(
            "its conversion {other:?} is not read (read are: identity, linear, rational, algebraic and the value tables)"
        )),
    }
}

/// The times of `group`'s samples, s, from its master channel, which must
/// be a time.
fn master_time(group: &ChannelGroup) -> Result<Vec<f64>, String> {
    let Some(master) = group.master_channel() else {
        return Err("its group has no master channel (no time base)".into());
    };
    // Sync type 1 is time; 2, 3 and 4 are angle, distance and index.
    if master.block().sync_type != 1 {
        return Err(format!(
            "its group's master is not a time (sync type {})",
            master.block().sync_type
        ));
    }
    let unit = master.unit().map_err(|e| e.to_string())?;
    let factor = Quantity::Time
        .factor_of("the master", unit.as_deref())
        .map_err(|e| e.to_string())?;
    let time = master.values_as_f64().map_err(|e| e.to_string())?;
    Ok(time.into_iter().map(|t| t * factor).collect())
}

fn damaged(path: &Path, e: &mf4_rs::error::MdfError) -> anyhow::Error {
    let why = match e {
        mf4_rs::error::MdfError::TooShortBuffer {
            actual, expected, ..
        } => format!("it ends at byte {actual}, where a block needs {expected}"),
        other => other.to_string(),
    };
    anyhow::anyhow!("{}: not a whole MDF 4 file: {why}", path.display())
}

/// Refuses a file that says it is MDF but is of version 3.
pub fn check_version(path: &Path, bytes: &[u8]) -> Result<()> {
    let version = bytes.get(8..16).map(String::from_utf8_lossy);
    match version {
        Some(v) if v.trim_start().starts_with('4') => Ok(()),
        Some(v) => bail!(
            "{}: MDF version {} is not read; only MDF 4 is",
            path.display(),
            v.trim()
        ),
        None => bail!(
            "{}: not a whole MDF 4 file: it ends in its identification block",
            path.display()
        ),
    }
}
