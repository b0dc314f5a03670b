//! A model's variable table, checked once when it is built: what the
//! importer reads in the model description must be what the slave serves.

use super::{Access, Causality, Model, Variable};

/// Value references are below this, so that a table can index them: a
/// lookup is then one read, not a search, for every value of every call.
pub const VR_LIMIT: u32 = 1 << 16;

/// The checked variable table of model `M`, indexed by value reference.
pub struct Table<M: 'static> {
    variables: &'static [Variable<M>],
    /// At each value reference, its variable's position in `variables`
    /// (`u32::MAX`: none); up to the last value reference.
    by_vr: Vec<u32>,
    /// The continuous states and their derivatives, in the order of the
    /// derivative rows: Model Exchange's state vector.
    states: Vec<(&'static Variable<M>, &'static Variable<M>)>,
}

impl<M: Model> Table<M> {
    /// Checks `M::variables()`: value references and names unique, setters
    /// exactly where the causality allows a set, units declared, ranges
    /// ordered, the fresh model's start values finite and in range, and each
    /// derivative row the derivative of a calculated Real of its own.
    pub fn new() -> Result<Self, String> {
        let variables = M::variables();
        let mut by_vr: Vec<(u32, usize)> = variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.vr, i))
            .collect();
        by_vr.sort_unstable();
        if let Some(pair) = by_vr.windows(2).find(|w| w[0].0 == w[1].0) {
            let (a, b) = (&variables[pair[0].1], &variables[pair[1].1]);
            return Err(format!(
                "value reference {} is used by both {} and {}",
                a.vr, a.name, b.name
            ));
        }
        if let Some(v) = variables.iter().find(|v| v.vr >= VR_LIMIT) {
            return Err(format!(
                "{} has value reference {}; they must be below {VR_LIMIT}",
                v.name, v.vr
            ));
        }
        // Unique and below the limit, the references number at most
        // VR_LIMIT, so that every position fits below the sentinel.
        let mut index = vec![u32::MAX; by_vr.last().map_or(0, |(vr, _)| *vr as usize + 1)];
        for (vr, i) in by_vr {
            index[vr as usize] = i as u32;
        }
        let mut names: Vec<&str> = variables.iter().map(|v| v.name).collect();
        names.sort_unstable();
        if let Some(pair) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(format!("two variables are named {}", pair[0]));
        }
        let fresh = M::default();
        for v in variables {
            check_variable::<M>(v, &fresh)?;
        }
        let mut table = Table {
            variables,
            by_vr: index,
            states: Vec::new(),
        };
        for derivative in variables {
            let Some(vr) = derivative.derivative else {
                continue;
            };
            let name = derivative.name;
            let state = table.get(vr).ok_or_else(|| {
                format!(
                    "{name} is the derivative of value reference {vr}, which is not in the table"
                )
            })?;
            for v in [derivative, state] {
                if v.is_settable() || !matches!(v.access, Access::Real { .. }) {
                    return Err(format!(
                        "{name} is the derivative of {}: both must be calculated Reals",
                        state.name
                    ));
                }
            }
            if let Some((_, other)) = table.states.iter().find(|(s, _)| s.vr == vr) {
                return Err(format!(
                    "{} has two derivatives, {} and {name}",
                    state.name, other.name
                ));
            }
            table.states.push((state, derivative));
        }
        Ok(table)
    }

    /// The continuous states and their derivatives, in state order; empty
    /// for a model that is Co-Simulation only.
    pub fn states(&self) -> &[(&'static Variable<M>, &'static Variable<M>)] {
        &self.states
    }

    pub fn variables(&self) -> &'static [Variable<M>] {
        self.variables
    }

    /// The value reference after the table's last: free for a variable the
    /// glue adds (FMI 3.0's `time`).
    pub fn vr_after_last(&self) -> u32 {
        self.by_vr.len() as u32
    }

    pub fn get(&self, vr: u32) -> Option<&'static Variable<M>> {
        let i = *self.by_vr.get(usize::try_from(vr).ok()?)?;
        self.variables.get(usize::try_from(i).ok()?)
    }
}

fn check_variable<M: Model>(v: &Variable<M>, fresh: &M) -> Result<(), String> {
    let name = v.name;
    if name.is_empty() {
        return Err(format!("value reference {} has no name", v.vr));
    }
    let settable = matches!(v.causality, Causality::Parameter | Causality::Input);
    if v.is_settable() != settable {
        return Err(if settable {
            format!("{name} can be set by the importer but has no setter")
        } else {
            format!("{name} is calculated but has a setter")
        });
    }
    match v.access {
        Access::Real { .. } => {
            if !v.unit.is_empty() && !M::INFO.units.iter().any(|u| u.name == v.unit) {
                return Err(format!(
                    "{name} has the unit {}, which the model does not declare",
                    v.unit
                ));
            }
        }
        Access::Integer { .. } | Access::Boolean { .. } => {
            if !v.unit.is_empty() {
                return Err(format!("{name} is not Real and cannot have a unit"));
            }
        }
    }
    if let Access::Boolean { .. } = v.access
        && (v.min.is_some() || v.max.is_some())
    {
        return Err(format!("{name} is Boolean and cannot have a range"));
    }
    if let (Some(min), Some(max)) = (v.min, v.max)
        && (min > max || min.is_nan() || max.is_nan())
    {
        return Err(format!("{name} has min {min} above max {max}"));
    }
    if settable {
        let start = v.get_f64(fresh);
        let in_range = start.is_finite()
            && v.min.is_none_or(|min| start >= min)
            && v.max.is_none_or(|max| start <= max);
        if !in_range {
            return Err(format!(
                "{name} starts at {start}, outside its range or not finite"
            ));
        }
    }
    Ok(())
}
