//! The field study as markdown: the targets and what was measured, the
//! confusion matrix, the severity error and detection by severity, then
//! every figure by held-out set, road and speed.

use std::fmt::Write;

use crate::field::baseline_study::{BaselineDetection, BaselineStudy};
use crate::field::feedback_study::FeedbackStudy;
use crate::field::metrics::{Group, Metrics, Reliability};
use crate::field::model::Component;
use crate::field::sensor_study::SensorStudy;
use crate::field::study::{FieldReport, HeldOutDesigns};
use crate::kernel::markdown::{confusion, pct};

pub fn markdown(r: &FieldReport) -> String {
    let mut s = String::new();
    introduction(&mut s, r);
    targets(&mut s, r);
    if let Some(h) = &r.held_out_designs {
        held_out_designs(&mut s, r, h);
    }
    let _ = writeln!(s, "## Confusion matrix, target region\n");
    let _ = writeln!(
        s,
        "Rows: the true condition; columns: the verdict (unknown or not).\n"
    );
    confusion(&mut s, &r.classes, &r.target.metrics.confusion);
    s.push('\n');
    let _ = writeln!(s, "## Confidence, target region\n");
    reliability(&mut s, &r.reliability);
    let _ = writeln!(s, "## Sensor faults, target region\n");
    sensors(&mut s, &r.sensors);
    let _ = writeln!(s, "## Each car's own baseline\n");
    baseline(&mut s, &r.baseline);
    if let Some(f) = &r.feedback {
        let _ = writeln!(s, "## Runs fed back\n");
        feedback(&mut s, f, &r.target.metrics);
    }
    let _ = writeln!(s, "## Detection against severity, target region\n");
    detection(&mut s, &r.target.metrics);
    let _ = writeln!(s, "## By held-out set\n");
    groups(&mut s, &r.sets, true);
    let _ = writeln!(s, "## By road\n");
    groups(&mut s, &r.by_road, false);
    let _ = writeln!(s, "## By speed\n");
    groups(&mut s, &r.by_speed, false);
    s
}

/// What the model reads, what it was trained and tested on, and the
/// cars it drove.
fn introduction(s: &mut String, r: &FieldReport) {
    let p = &r.plan;
    let _ = writeln!(s, "# Diagnosis in the field\n");
    let _ = writeln!(
        s,
        "The field model reads the four body accelerometers above the wheels, the four wheel accelerometers and the speed, never the road. It was trained on {} runs of {} s ({}) and is tested on {} runs it never saw. A run is *unknown* when its speed is outside the trained {}-{} m/s or it lies farther than {:.2} (scaled inputs) from every training run. A fault is named only when the network gives the car a probability of being healthy below {:.3e}, which {} of the healthy training runs fall below when held out of training (5 folds). The faults it names are one part of one corner, or all four dampers worn alike (an ageing car), each at the trained reductions.\n",
        r.training_runs,
        p.seconds,
        p.training.description,
        r.sets.iter().map(|g| g.metrics.runs).sum::<usize>(),
        r.speed_range[0],
        r.speed_range[1],
        r.novelty_radius,
        r.alarm_threshold,
        pct(p.train.false_alarm_rate)
    );
    let _ = writeln!(
        s,
        "Every run drives a car of its own, training and held-out alike: {}.",
        p.population.describe()
    );
    for set in std::iter::once(&p.training).chain(&p.evaluation) {
        if let Some(population) = &set.population {
            let _ = writeln!(
                s,
                "The set '{}' drives {} instead.",
                set.name,
                population.describe()
            );
        }
    }
    s.push('\n');
}

/// The targets against what was measured, the runs outside training and
/// what the study cost.
fn targets(s: &mut String, r: &FieldReport) {
    let p = &r.plan;
    let _ = writeln!(s, "## Targets\n");
    let _ = writeln!(s, "Measured on the {}.\n", r.target.description);
    let _ = writeln!(s, "| target | goal | measured | met |\n|---|---|---|---|");
    for t in &r.targets {
        let met = if t.met { "yes" } else { "**no**" };
        let _ = writeln!(s, "| {} | {} | {} | {met} |", t.name, t.goal, t.measured);
    }
    let o = &r.outside.metrics;
    let _ = writeln!(
        s,
        "\nOutside training ({}): {} runs, right {}, flagged unknown {}, wrong and not flagged {}.\n",
        r.outside.description,
        o.runs,
        pct(o.right),
        pct(o.unknown),
        pct(o.wrong_trusted)
    );
    let _ = writeln!(
        s,
        "Cost: {}, of a {} s recording{}.\n",
        r.cost.summary(),
        p.seconds,
        r.cost.merged()
    );
}

/// The targets, the confusion matrix and the confidence on the designs
/// held out of training.
fn held_out_designs(s: &mut String, r: &FieldReport, h: &HeldOutDesigns) {
    let _ = writeln!(s, "## Designs held out of training\n");
    let _ = writeln!(
        s,
        "Measured on the {}: {} runs.\n",
        h.group.description, h.group.metrics.runs
    );
    let _ = writeln!(s, "| target | goal | measured | met |\n|---|---|---|---|");
    for t in &h.targets {
        let met = if t.met { "yes" } else { "**no**" };
        let _ = writeln!(s, "| {} | {} | {} | {met} |", t.name, t.goal, t.measured);
    }
    let _ = writeln!(s, "\nRows: the true condition; columns: the verdict.\n");
    confusion(s, &r.classes, &h.group.metrics.confusion);
    let _ = writeln!(s, "\nTheir confidence:\n");
    reliability(s, &h.reliability);
    if let Some(b) = &h.baseline {
        let _ = writeln!(
            s,
            "Cars of these designs, each judged against its own baseline, learned from drives on \
             the region's classes but its roughest; their later drives are on the roughest.\n"
        );
        baseline(s, b);
    }
}

fn detection(s: &mut String, m: &Metrics) {
    let _ = writeln!(
        s,
        "Detected: called faulty at all; located: the corner and component right.\n"
    );
    let mut head = "| reduction |".to_string();
    let mut rule = "|---|".to_string();
    for component in Component::ALL {
        let name = component.name();
        let _ = write!(head, " {name} detected | {name} located |");
        rule.push_str("---|---|");
    }
    let _ = writeln!(s, "{head}\n{rule}");
    let mut reductions: Vec<f64> = m.detection.iter().map(|d| d.reduction).collect();
    reductions.sort_by(f64::total_cmp);
    reductions.dedup();
    for reduction in reductions {
        let cells: Vec<String> = Component::ALL
            .into_iter()
            .map(|component| {
                m.detection
                    .iter()
                    .find(|d| d.component == component && d.reduction == reduction)
                    .map_or(" | ".to_string(), |d| {
                        format!("{} | {}", pct(d.detected), pct(d.located))
                    })
            })
            .collect();
        let _ = writeln!(s, "| {reduction} % | {} |", cells.join(" | "));
    }
    s.push('\n');
}

fn baseline(s: &mut String, b: &BaselineStudy) {
    let _ = writeln!(
        s,
        "Cars of the population on the target region's roads, speeds (a quarter of the drives a ramp) and noise, each keeping its build and tyres while its payload changes from drive to drive. Each learned its baseline from {} healthy drives; {} calibration cars set how far a healthy drive strays from its car's baseline, and the threshold of a change ({:.1}), which {} of their {} healthy drives exceed. {} other cars were then driven healthy ({} drives) and with a fault of their own, one corner and component each. {} of them learned a baseline: a car with a baseline drive that the sensor check or the speeds refuse has none. {} of their later drives lay within a fifth of their baseline's speeds and were judged against it; the others by the fleet model alone. False alarms, fleet model and baseline together: {} (the fleet model alone: {}).\n",
        b.drives,
        b.calibration_cars,
        b.threshold,
        pct(b.calibration_false_alarms),
        b.calibration_drives,
        b.cars,
        b.healthy_drives,
        pct(b.learned),
        pct(b.judged),
        pct(b.false_alarms),
        pct(b.false_alarms_fleet),
    );
    let mut head =
        "| reduction | drives | detected | by the fleet model | by the baseline | located |"
            .to_string();
    let mut rule = "|---|---|---|---|---|---|".to_string();
    for component in Component::ALL {
        let _ = write!(head, " {} detected |", component.name());
        rule.push_str("---|");
    }
    let _ = writeln!(
        s,
        "Faults of one corner:\n\n{head} severity error |\n{rule}---|"
    );
    for d in &b.by_reduction {
        let of = |c: Component| d.by_component.iter().find(|(of, _)| *of == c);
        let components: Vec<String> = (Component::ALL.into_iter())
            .map(|c| of(c).map_or("-".into(), |(_, v)| pct(*v)))
            .collect();
        let _ = writeln!(s, "{}", detection_row(d, components));
    }
    let _ = writeln!(
        s,
        "\nAll four dampers worn alike:\n\n| reduction | drives | detected | by the fleet model | by the baseline | named all dampers | severity error |\n|---|---|---|---|---|---|---|"
    );
    for d in &b.worn_dampers {
        let _ = writeln!(s, "{}", detection_row(d, Vec::new()));
    }
    s.push('\n');
}

/// A row of a baseline's detection table: the cells of every such table,
/// the `own` cells of this one, and the severity error.
fn detection_row(d: &BaselineDetection, own: Vec<String>) -> String {
    let mut cells = vec![
        format!("{} %", d.reduction),
        d.drives.to_string(),
        pct(d.detected),
        pct(d.fleet),
        pct(d.baseline),
        pct(d.located),
    ];
    cells.extend(own);
    cells.push(d.severity_mae.map_or("-".into(), |v| format!("{v:.1} pts")));
    format!("| {} |", cells.join(" | "))
}

fn feedback(s: &mut String, f: &FeedbackStudy, target: &Metrics) {
    let _ = writeln!(
        s,
        "Of {} runs of {}, the model called {} unknown; those were fed back with their true condition and the model fitted again. Held-out runs of the same condition, and the target region, before and after:\n",
        f.runs, f.description, f.fed_back
    );
    let _ = writeln!(
        s,
        "| runs | model | runs | right | unknown | wrong, not flagged | located (>= 30 %) | false alarms |\n|---|---|---|---|---|---|---|---|"
    );
    let opt = |v: Option<f64>| v.map_or("-".into(), pct);
    for (what, model, m) in [
        ("the condition", "before", &f.before),
        ("the condition", "after", &f.after),
        ("target region", "before", target),
        ("target region", "after", &f.target_after),
    ] {
        let _ = writeln!(
            s,
            "| {what} | {model} | {} | {} | {} | {} | {} | {} |",
            m.runs,
            pct(m.right),
            pct(m.unknown),
            pct(m.wrong_trusted),
            opt(m.located_30),
            opt(m.false_alarms)
        );
    }
    s.push('\n');
}

fn sensors(s: &mut String, r: &SensorStudy) {
    let _ = writeln!(
        s,
        "Held-out recordings with their sensor noise, each once as recorded and once with each fault injected into one channel, the channel turning with the run. Named: the kind and the channel right. As recorded, {} of {} were called faulty{}.\n",
        r.sound_flagged.len(),
        r.sound_runs,
        r.sound_flagged
            .iter()
            .map(|f| format!(": {} ({})", f.channel, f.why))
            .collect::<String>()
    );
    let _ = writeln!(
        s,
        "| injected | runs | named | reported as a sensor fault | read as a confident suspension fault the car does not have | past the check: a wrong fault, a trusted one |\n|---|---|---|---|---|---|"
    );
    for i in &r.injections {
        let name = serde_json::to_value(i.injection)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        let unchecked = i
            .unchecked
            .map_or("".into(), |u| format!("{}, {}", u.wrong, u.misread));
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {} | {} | {unchecked} |",
            i.runs, i.named, i.reported, i.misread
        );
    }
    let _ = writeln!(
        s,
        "\nPast the check: a gain's recordings judged as if the sensor check had let them through, which shows how much the suspension's verdict rests on the check."
    );
    s.push('\n');
}

fn reliability(s: &mut String, r: &Reliability) {
    let _ = writeln!(
        s,
        "A verdict's confidence is how often verdicts like it were right on training runs held out of training. Here, on runs it never saw: each bin's share right beside its mean confidence. Expected calibration error {:.3}.\n",
        r.ece
    );
    let _ = writeln!(
        s,
        "| confidence | runs | mean confidence | right |\n|---|---|---|---|"
    );
    for b in r.bins.iter().filter(|b| b.runs > 0) {
        let _ = writeln!(
            s,
            "| {:.1}-{:.1} | {} | {:.3} | {} |",
            b.low,
            b.high,
            b.runs,
            b.mean_confidence,
            pct(b.right)
        );
    }
    if let Some([confidence, right]) = r.false_alarm_confidence {
        let _ = writeln!(
            s,
            "\nThe most confident false alarm: confidence {confidence:.3}, in a bin whose verdicts are right {}.",
            pct(right)
        );
    }
    s.push('\n');
}

fn groups(s: &mut String, groups: &[Group], described: bool) {
    let _ = writeln!(
        s,
        "| {} | runs | right | unknown | wrong, not flagged | located (>= 30 %) | false alarms | severity error (>= 30 %) | >= 50 % missed |\n|---|---|---|---|---|---|---|---|---|",
        if described { "set" } else { "group" }
    );
    let opt = |v: Option<f64>| v.map_or("-".to_string(), pct);
    for g in groups {
        let m = &g.metrics;
        let name = if described && !g.description.is_empty() {
            format!("{} ({})", g.name, g.description)
        } else {
            g.name.clone()
        };
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {} | {} | {} | {} | {} | {} |",
            m.runs,
            pct(m.right),
            pct(m.unknown),
            pct(m.wrong_trusted),
            opt(m.located_30),
            opt(m.false_alarms),
            m.severity_mae_30
                .map_or("-".to_string(), |v| format!("{v:.1} pts")),
            m.missed_50
        );
    }
    s.push('\n');
}
