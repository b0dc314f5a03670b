//! The units a logger writes its channels in, and their factors to the SI
//! units the models read.

use anyhow::{Result, bail};

/// What a channel measures, which tells the units it may come in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// An accelerometer's reading, m/s² to the models.
    Acceleration,
    /// The car's forward speed, m/s to the models.
    Speed,
    /// A time base, s.
    Time,
}

/// Standard gravity, m/s² (ISO 80000-3): what a logger's "g" means.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

impl Quantity {
    /// The SI unit the models read.
    pub fn si(self) -> &'static str {
        match self {
            Quantity::Acceleration => "m/s^2",
            Quantity::Speed => "m/s",
            Quantity::Time => "s",
        }
    }

    /// The factor that takes a value in `unit` to [`Quantity::si`]. A unit
    /// that is empty or absent is taken to be the SI one, as an FMU's
    /// output written by fmpy carries none. Spelling is forgiven (`m/s²`,
    /// `m/s2`, `m s^-2`, `km/h`, `kph`), the meaning is not: `G` is not
    /// `g`, and a unit of another quantity is refused.
    pub fn factor(self, unit: Option<&str>) -> Option<f64> {
        let unit = unit.map(str::trim).unwrap_or("");
        let compact: String = unit.chars().filter(|c| !c.is_whitespace()).collect();
        let factor = match (self, compact.as_str()) {
            (_, "") => 1.0,
            (
                Quantity::Acceleration,
                "m/s^2" | "m/s²" | "m/s2" | "ms^-2" | "ms-2" | "m*s^-2" | "m/s/s",
            ) => 1.0,
            (Quantity::Acceleration, "g" | "gn" | "g0") => STANDARD_GRAVITY,
            (Quantity::Speed, "m/s" | "ms^-1" | "ms-1" | "m*s^-1") => 1.0,
            (Quantity::Speed, "km/h" | "kph" | "kmh" | "km/hr" | "kmph") => 1.0 / 3.6,
            (Quantity::Speed, "mph" | "mi/h") => 0.447_04,
            (Quantity::Time, "s" | "sec") => 1.0,
            (Quantity::Time, "ms") => 1e-3,
            _ => return None,
        };
        Some(factor)
    }

    /// [`Quantity::factor`], or an error in one line naming `channel`, its
    /// unit and the units that are read.
    pub fn factor_of(self, channel: &str, unit: Option<&str>) -> Result<f64> {
        match self.factor(unit) {
            Some(f) => Ok(f),
            None => bail!(
                "channel '{channel}' is in '{}', which is not {}",
                unit.unwrap_or(""),
                self.units_read()
            ),
        }
    }

    fn units_read(self) -> &'static str {
        match self {
            Quantity::Acceleration => "an acceleration unit read here (m/s^2, g)",
            Quantity::Speed => "a speed unit read here (m/s, km/h, mph)",
            Quantity::Time => "a time unit read here (s, ms)",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_unit_is_its_own_factor_and_no_other_quantitys() {
        let a = Quantity::Acceleration;
        assert_eq!(a.factor(Some("g")), Some(9.80665));
        assert_eq!(a.factor(Some(" m/s² ")), Some(1.0));
        assert_eq!(a.factor(None), Some(1.0));
        assert_eq!(a.factor(Some("km/h")), None);
        assert_eq!(
            a.factor(Some("G")),
            None,
            "G is the constant of gravitation"
        );
        let v = Quantity::Speed;
        assert!((v.factor(Some("km/h")).unwrap() * 36.0 - 10.0).abs() < 1e-15);
        assert_eq!(v.factor(Some("mph")), Some(0.44704));
        assert_eq!(v.factor(Some("m/s^2")), None);
        let e = v.factor_of("VehSpeed", Some("knots")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "channel 'VehSpeed' is in 'knots', which is not a speed unit read here (m/s, km/h, mph)"
        );
    }
}
