//! The label table (Table 2 of the paper), as data.

use serde::{Deserialize, Serialize};

/// A class and the fault reductions (percent, inclusive) it covers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Class {
    pub name: String,
    pub from: f64,
    pub to: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LabelTable {
    pub classes: Vec<Class>,
}

impl Default for LabelTable {
    /// Good 10-30 %, Usual 40-50 %, Fail 60-80 %, Fail high 90-100 %.
    fn default() -> Self {
        let class = |name: &str, from, to| Class {
            name: name.into(),
            from,
            to,
        };
        LabelTable {
            classes: vec![
                class("Good", 10.0, 30.0),
                class("Usual", 40.0, 50.0),
                class("Fail", 60.0, 80.0),
                class("Fail high", 90.0, 100.0),
            ],
        }
    }
}

impl LabelTable {
    /// The class of a reduction, or None in the table's gaps.
    pub fn label(&self, reduction: f64) -> Option<usize> {
        self.classes
            .iter()
            .position(|c| reduction >= c.from - 1e-9 && reduction <= c.to + 1e-9)
    }

    /// The class called `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.classes.iter().position(|c| c.name == name)
    }

    pub fn name(&self, class: usize) -> &str {
        &self.classes[class].name
    }

    pub fn len(&self) -> usize {
        self.classes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.classes.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_2_with_its_gaps() {
        let t = LabelTable::default();
        assert_eq!(t.label(10.0), Some(0));
        assert_eq!(t.label(30.0), Some(0));
        assert_eq!(t.label(32.0), None);
        assert_eq!(t.label(40.0), Some(1));
        assert_eq!(t.label(56.0), None);
        assert_eq!(t.label(80.0), Some(2));
        assert_eq!(t.label(86.0), None);
        assert_eq!(t.label(100.0), Some(3));
        assert_eq!(t.name(3), "Fail high");
    }
}
