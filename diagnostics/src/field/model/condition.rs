//! What the model names: a healthy car, one part of one corner weakened,
//! or all four dampers worn alike, as a class of the network.

use serde::{Deserialize, Serialize};

use crate::field::model::CORNERS;

/// The part that failed. Its number is the FMU's `fault_component`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Component {
    Spring,
    Damper,
    Tyre,
}

impl Component {
    pub const ALL: [Component; 3] = [Component::Spring, Component::Damper, Component::Tyre];

    pub fn name(self) -> &'static str {
        match self {
            Component::Spring => "spring",
            Component::Damper => "damper",
            Component::Tyre => "tyre",
        }
    }

    /// The FMU's `fault_component`.
    pub fn code(self) -> i32 {
        match self {
            Component::Spring => 1,
            Component::Damper => 2,
            Component::Tyre => 3,
        }
    }

    /// Its place in [`Component::ALL`].
    fn index(self) -> usize {
        self as usize
    }
}

/// The components a corner can lose.
pub const COMPONENTS: usize = Component::ALL.len();

/// The state of a car: healthy, one part of one corner weakened, or all
/// four dampers worn alike (an ageing car: no corner).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// 1-4; none when healthy or when all four dampers are worn.
    pub corner: Option<usize>,
    pub component: Option<Component>,
    /// Percent; 0 when healthy.
    pub reduction: f64,
}

impl Condition {
    pub const HEALTHY: Condition = Condition {
        corner: None,
        component: None,
        reduction: 0.0,
    };

    pub fn fault(corner: usize, component: Component, reduction: f64) -> Self {
        Condition {
            corner: Some(corner),
            component: Some(component),
            reduction,
        }
    }

    /// All four dampers weakened by `reduction` percent alike.
    pub fn all_dampers(reduction: f64) -> Self {
        Condition {
            corner: None,
            component: Some(Component::Damper),
            reduction,
        }
    }

    /// The class: 0 healthy, then corner by corner, its components in the
    /// order of [`Component::ALL`], then all four dampers.
    pub fn class(&self) -> usize {
        match (self.corner, self.component) {
            _ if self.reduction <= 0.0 => 0,
            (Some(corner), Some(c)) => 1 + COMPONENTS * (corner - 1) + c.index(),
            (None, Some(Component::Damper)) => ALL_DAMPERS,
            _ => 0,
        }
    }

    /// The condition of class `class` at `reduction` percent.
    pub fn of_class(class: usize, reduction: f64) -> Self {
        match class {
            0 => Condition::HEALTHY,
            ALL_DAMPERS => Condition::all_dampers(reduction),
            _ => Condition::fault(
                1 + (class - 1) / COMPONENTS,
                Component::ALL[(class - 1) % COMPONENTS],
                reduction,
            ),
        }
    }

    /// What a reader calls it: "healthy", "corner 2 spring", "all dampers".
    pub fn name(&self) -> String {
        match (self.corner, self.component) {
            _ if self.is_healthy() => "healthy".into(),
            (Some(corner), Some(component)) => format!("corner {corner} {}", component.name()),
            _ => "all dampers".into(),
        }
    }

    pub fn is_healthy(&self) -> bool {
        self.class() == 0
    }
}

/// The names of the classes, in class order.
pub fn class_names() -> Vec<String> {
    (0..CLASSES)
        .map(|c| Condition::of_class(c, 100.0).name())
        .collect()
}

/// The class of all four dampers worn alike, after every corner's.
pub const ALL_DAMPERS: usize = 1 + COMPONENTS * CORNERS;

/// Healthy, then four corners of three components, then all the dampers.
pub const CLASSES: usize = ALL_DAMPERS + 1;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_go_healthy_then_corner_by_corner_spring_damper_tyre() {
        assert_eq!(Condition::HEALTHY.class(), 0);
        assert_eq!(Condition::fault(1, Component::Spring, 30.0).class(), 1);
        assert_eq!(Condition::fault(1, Component::Damper, 30.0).class(), 2);
        assert_eq!(Condition::fault(1, Component::Tyre, 30.0).class(), 3);
        assert_eq!(Condition::fault(4, Component::Damper, 30.0).class(), 11);
        assert_eq!(Condition::fault(4, Component::Tyre, 30.0).class(), 12);
        assert_eq!(Condition::all_dampers(30.0).class(), 13);
        assert_eq!(Condition::all_dampers(0.0).class(), 0);
        assert_eq!(CLASSES, 14);
        assert_eq!(
            Condition::fault(3, Component::Damper, 0.0).class(),
            0,
            "no reduction is healthy"
        );
        for c in 0..CLASSES {
            assert_eq!(Condition::of_class(c, 50.0).class(), c);
        }
        assert_eq!(class_names()[3], "corner 1 tyre");
        assert_eq!(class_names()[4], "corner 2 spring");
        assert_eq!(class_names()[13], "all dampers");
    }
}
