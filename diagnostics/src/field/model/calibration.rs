//! How often verdicts like one were right: the confidence as a measured
//! frequency, and the rule that names a class from the probabilities.

use anyhow::{Context, Result, bail};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::field::model::{CLASSES, Condition};
use crate::kernel::ml::Isotonic;

/// How often the training runs' verdicts were right when a network that
/// did not see them (cross-validation) gave them a probability: for the
/// class named, for the corner, and for the component of a fault.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    pub verdict: Isotonic,
    pub corner: Isotonic,
    pub component: Isotonic,
}

impl Calibration {
    /// From held-out probabilities `p` (one row per run) and the runs'
    /// true classes, with faults named as `threshold` says.
    pub(super) fn fit(p: &DMatrix<f64>, classes: &[usize], threshold: f64) -> Result<Self> {
        let mut verdict = (Vec::new(), Vec::new());
        let mut corner = (Vec::new(), Vec::new());
        let mut component = (Vec::new(), Vec::new());
        let hit = |yes: bool| f64::from(u8::from(yes));
        for (r, &truth) in classes.iter().enumerate() {
            let row: Vec<f64> = p.row(r).iter().copied().collect();
            let named = decide(&row, threshold);
            verdict.0.push(row[named]);
            verdict.1.push(hit(named == truth));
            let (said, is) = (
                Condition::of_class(named, 1.0),
                Condition::of_class(truth, 1.0),
            );
            let (raw_corner, raw_component) = shares(&row, named);
            if let Some(raw) = raw_corner {
                corner.0.push(raw);
                corner.1.push(hit(said.corner == is.corner));
            }
            if let Some(raw) = raw_component {
                component.0.push(raw);
                component.1.push(hit(said.component == is.component));
            }
        }
        if corner.0.is_empty() {
            bail!(
                "no training run held out of training was called faulty at the alarm threshold \
                 {threshold}: the confidence of a fault cannot be measured (more healthy runs, \
                 or a higher train.false_alarm_rate, lower the threshold)"
            );
        }
        Ok(Calibration {
            verdict: Isotonic::fit(&verdict.0, &verdict.1)?,
            corner: Isotonic::fit(&corner.0, &corner.1)?,
            component: Isotonic::fit(&component.0, &component.1)?,
        })
    }

    pub(super) fn check(&self) -> Result<()> {
        for (name, map) in [
            ("verdict", &self.verdict),
            ("corner", &self.corner),
            ("component", &self.component),
        ] {
            map.check().with_context(|| format!("calibration.{name}"))?;
            if map.values.iter().any(|v| !(0.0..=1.0).contains(v)) {
                bail!("calibration.{name} must map to frequencies in [0, 1]");
            }
        }
        Ok(())
    }
}

/// The class named from class probabilities `p`: the likeliest fault when
/// the probability of one (1 - P(healthy)) exceeds `threshold`, else healthy.
pub(super) fn decide(p: &[f64], threshold: f64) -> usize {
    if p[0] < threshold {
        (1..CLASSES)
            .max_by(|&a, &b| p[a].total_cmp(&p[b]))
            .expect("classes")
    } else {
        0
    }
}

/// For a fault class `named`, the summed probability of the classes at its
/// corner and of those of its component; none when healthy.
pub(super) fn shares(p: &[f64], named: usize) -> (Option<f64>, Option<f64>) {
    let condition = Condition::of_class(named, 100.0);
    let share = |keep: &dyn Fn(Condition) -> bool| -> f64 {
        (1..CLASSES)
            .filter(|&c| keep(Condition::of_class(c, 100.0)))
            .map(|c| p[c])
            .sum()
    };
    (
        condition
            .corner
            .map(|corner| share(&|c| c.corner == Some(corner))),
        condition
            .component
            .map(|component| share(&|c| c.component == Some(component))),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_calibration_is_the_frequency_of_right_verdicts_held_out() {
        let row = |class: usize, p: f64| {
            let mut r = vec![0.0; CLASSES];
            r[class] = p;
            r[0] += 1.0 - p;
            r
        };
        // Two runs called "corner 1 spring" at 0.9, one of them right (the
        // other is corner 1's damper); two called healthy at 0.8, one
        // right (the other is corner 2's spring).
        let rows = [row(1, 0.9), row(1, 0.9), row(0, 0.8), row(0, 0.8)];
        let p = DMatrix::from_fn(4, CLASSES, |r, c| rows[r][c]);
        let c = Calibration::fit(&p, &[1, 2, 0, 4], 0.5).unwrap();
        assert_eq!(c.verdict.predict(0.9), 0.5);
        assert_eq!(c.verdict.predict(0.8), 0.5);
        assert_eq!(
            c.corner.predict(0.9),
            1.0,
            "the corner was right both times"
        );
        assert_eq!(c.component.predict(0.9), 0.5);
        c.check().unwrap();
        // Nothing called faulty: no frequency for a fault's confidence.
        let healthy = DMatrix::from_fn(1, CLASSES, |_, c| row(0, 1.0)[c]);
        assert!(Calibration::fit(&healthy, &[0], 0.5).is_err());
    }
}
