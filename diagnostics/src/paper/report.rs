//! The paper run as markdown, one function per section; `report.md` is
//! their concatenation, and the recording shows each section on its own.

use std::fmt::Write;

use crate::exposure::report::exposure;
use crate::kernel::markdown::{confusion, pct};
use crate::paper::study::{Judgement, PaperReport};

/// The whole report.
pub fn markdown(r: &PaperReport) -> String {
    [
        header(r),
        table3(r),
        validation(r),
        table4(r),
        table5(r),
        feedback(r),
        exposure(&r.exposure),
    ]
    .concat()
}

/// The title and what the run was made of.
pub fn header(r: &PaperReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Suspension fault diagnosis: the paper's pipeline through the FMU\n"
    );
    let _ = writeln!(
        s,
        "FMU `{}`; {} training runs, {} analysis windows. PCA explained variance ratio of the kept components: {}.\n",
        r.fmu_guid,
        r.runs,
        r.windows,
        r.explained_variance_ratio
            .iter()
            .map(|x| format!("{x:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    s
}

/// Table 3: the clusters and the reductions they hold.
pub fn table3(r: &PaperReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## Table 3: K-means clusters (K = 4) of the training windows\n"
    );
    let _ = writeln!(
        s,
        "Spring reduction: the runs most of whose windows fall in the cluster; windows: the range of all member windows.\n"
    );
    let _ = writeln!(
        s,
        "| cluster | spring reduction | windows | membership | centroid (PCA) | boundary |\n|---|---|---|---|---|---|"
    );
    let range = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => format!("{a:.0} %-{b:.0} %"),
        _ => "no run".to_string(),
    };
    for row in &r.table3 {
        let c = &row.stats;
        let centroid: Vec<String> = c.centroid.iter().map(|x| format!("{x:.4}")).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | ({}) | {:.4} |",
            row.cluster,
            range(c.reduction_min, c.reduction_max),
            range(c.window_reduction_min, c.window_reduction_max),
            pct(c.membership),
            centroid.join(", "),
            c.boundary
        );
    }
    s
}

/// The network's validation: three splits, confusion matrices and Table 2's gaps.
pub fn validation(r: &PaperReport) -> String {
    let mut s = String::new();
    let v = &r.validation;
    let _ = writeln!(
        s,
        "\n## Validation of the neural network (20-10 ReLU, L-BFGS)\n"
    );
    let _ = writeln!(s, "| split | windows tested | accuracy |\n|---|---|---|");
    let _ = writeln!(
        s,
        "| stratified 5 % hold-out of windows (the paper's) | {} | {} |",
        v.holdout.samples,
        pct(v.holdout.accuracy)
    );
    let _ = writeln!(
        s,
        "| whole runs held out ({}) | {} | {} |",
        v.run_held_out.held_out_runs.join(", "),
        v.run_held_out.score.samples,
        pct(v.run_held_out.score.accuracy)
    );
    let _ = writeln!(
        s,
        "| {}-fold cross-validation | {} | {} (folds: {}) |",
        v.k_fold.folds,
        v.k_fold.score.samples,
        pct(v.k_fold.score.accuracy),
        v.k_fold
            .fold_accuracy
            .iter()
            .map(|a| pct(*a))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "\nThe paper reports {} on its hold-out.\n",
        pct(r.paper_accuracy)
    );
    let _ = writeln!(s, "Confusion matrix of the hold-out (Fig. 4):\n");
    confusion(&mut s, &v.classes, &v.holdout.confusion_matrix);
    let _ = writeln!(s, "\nConfusion matrix with whole runs held out:\n");
    confusion(&mut s, &v.classes, &v.run_held_out.score.confusion_matrix);
    if !v.gaps.is_empty() {
        let _ = writeln!(
            s,
            "\nReductions in Table 2's gaps (not trained on), windows per predicted class:\n"
        );
        let _ = writeln!(
            s,
            "| reduction | {} | prediction |\n|---|{}---|",
            v.classes.join(" | "),
            "---|".repeat(v.classes.len())
        );
        for g in &v.gaps {
            let counts: Vec<String> = g.counts.iter().map(|c| c.to_string()).collect();
            let _ = writeln!(
                s,
                "| {:.0} % | {} | {} |",
                g.reduction,
                counts.join(" | "),
                g.prediction
            );
        }
    }
    s
}

/// Table 4: each test set's prediction and whether to trust it.
pub fn table4(r: &PaperReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n## Table 4: predictions on the test sets (noise unseen in training)\n"
    );
    let _ = writeln!(
        s,
        "| set | road | reduction | prediction | confidence | unknown pattern (outlier windows) |\n|---|---|---|---|---|---|"
    );
    for t in &r.table4 {
        let _ = writeln!(
            s,
            "| Set-{} | {} | {:.0} % | {} | {} | {} ({}/{}) |",
            t.set,
            t.road,
            t.reduction,
            t.judged.prediction,
            pct(t.judged.confidence),
            if t.judged.outlier {
                "yes: do not trust the prediction"
            } else {
                "no"
            },
            t.judged.outlier_windows,
            t.judged.windows
        );
    }
    s
}

/// Table 5: each test set's distance to every cluster.
pub fn table5(r: &PaperReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n## Table 5: distance of each set's most anomalous window to each cluster\n"
    );
    let _ = writeln!(
        s,
        "| set | road | reduction | cluster | boundary | outlier radius | distance | outside |\n|---|---|---|---|---|---|---|---|"
    );
    for t in &r.table5 {
        for c in &t.clusters {
            let _ = writeln!(
                s,
                "| Set-{} | {} | {:.0} % | {} | {:.4} | {:.4} | {:.4} | {} |",
                t.set,
                t.road,
                t.reduction,
                c.cluster,
                c.boundary,
                c.outlier_radius,
                c.distance,
                if c.outside { "yes" } else { "no" }
            );
        }
    }
    s
}

/// The unusual roads fed back into training, and Table 4 again.
pub fn feedback(r: &PaperReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n## Unknown patterns fed back into training (the paper's future work)\n"
    );
    let Some(f) = &r.feedback else {
        let _ = writeln!(s, "None: the scenario's `feedback_reductions` is empty.");
        return s;
    };
    let _ = writeln!(
        s,
        "{} runs of the unusual roads ({} windows), at reductions other than the test sets', fed back with their true classes; every stage refitted. The test sets are the same signals as in Table 4. Hold-out accuracy on the usual road: {} before, {} after.\n",
        f.runs.len(),
        f.windows,
        pct(f.holdout_accuracy_before),
        pct(f.holdout_accuracy_after)
    );
    let _ = writeln!(
        s,
        "| set | road | reduction | true class | before | outlier before | after | outlier after |\n|---|---|---|---|---|---|---|---|"
    );
    let cell = |j: &Judgement| format!("{} ({})", j.prediction, pct(j.confidence));
    let outlier = |j: &Judgement| {
        if j.outlier {
            format!("yes ({}/{})", j.outlier_windows, j.windows)
        } else {
            "no".to_string()
        }
    };
    for t in &f.table4 {
        let _ = writeln!(
            s,
            "| Set-{} | {} | {:.0} % | {} | {} | {} | {} | {} |",
            t.set,
            t.road,
            t.reduction,
            t.truth,
            cell(&t.before),
            outlier(&t.before),
            cell(&t.after),
            outlier(&t.after)
        );
    }
    s
}
