//! The layout a newcomer sees first: one tab per topic, each view showing
//! data as soon as its tab opens (what lies on other timelines than
//! `sim_time` is shown as bar charts).

use rerun::blueprint::components::{PanelState, PlayState};
use rerun::blueprint::{
    BarChartView, Blueprint, BlueprintPanel, ContainerLike, Grid, Horizontal, SelectionPanel,
    Spatial2DView, Spatial3DView, Tabs, TextDocumentView, TimePanel, TimeSeriesView,
};

use super::entities as e;
use crate::scenario::{Road, Scenario};

/// The tabs of the paper's recording, in order.
pub const PAPER_TABS: [&str; 5] = [
    "Traces",
    "Clusters and outliers",
    "Training",
    "Health",
    "Tables",
];

/// The paper recording's layout; the health tab shows the roads of
/// `scenario`'s exposure study.
pub fn paper(scenario: &Scenario) -> Blueprint {
    layout(paper_tabs(scenario))
}

/// The layout with only tab `index` of [`PAPER_TABS`], for a picture of it.
pub fn paper_tab(scenario: &Scenario, index: usize) -> Blueprint {
    layout(paper_tabs(scenario).into_iter().skip(index).take(1))
}

/// The tabs of [`PAPER_TABS`], in order.
fn paper_tabs(scenario: &Scenario) -> Vec<ContainerLike> {
    let mut traces: Vec<ContainerLike> = vec![
        TimeSeriesView::new(format!("training sweep: measured {}", scenario.channel))
            .with_origin(e::TRAINING_RUNS)
            .with_contents(
                scenario
                    .training_runs()
                    .iter()
                    .map(|run| format!("+ {}/{}", e::run(e::TRAINING_RUNS, &run.id), e::MEASURED)),
            )
            .into(),
    ];
    traces.extend(Road::ALL.iter().map(|road| {
        TimeSeriesView::new(format!("test sets: {}", road.label()))
            .with_origin(format!("{}/{}", e::TEST_RUNS, road.name()))
            .into()
    }));

    let pca = |leaf: &str| format!("+ {}/{leaf}", e::PCA_2D);
    let clusters = Horizontal::new([
        Spatial2DView::new("clusters of the training windows (PCA 1-2), outlier radii")
            .with_origin(e::PCA_2D)
            .with_contents([
                pca(e::PCA_TRAINING),
                pca(e::PCA_CENTROIDS),
                pca(e::PCA_BOUNDARIES),
            ])
            .into(),
        Spatial2DView::new("test sets among the clusters; outliers labelled")
            .with_origin(e::PCA_2D)
            .into(),
        Spatial3DView::new("PCA 1-3").with_origin(e::PCA_3D).into(),
    ]);

    let training = Grid::new([
        BarChartView::new("loss by L-BFGS iteration")
            .with_origin(e::LOSS_CHART)
            .into(),
        BarChartView::new("gradient norm by iteration")
            .with_origin(e::GRADIENT_NORM_CHART)
            .into(),
        Spatial2DView::new("hold-out confusion matrix (rows: true class)")
            .with_origin(e::CONFUSION_IMAGE)
            .into(),
        TextDocumentView::new("hold-out confusion matrix")
            .with_origin(e::CONFUSION_TABLE)
            .into(),
    ]);

    let mut health: Vec<ContainerLike> = scenario
        .exposure
        .roads
        .iter()
        .map(|road| {
            BarChartView::new(format!(
                "driver's A(8), m/s2, by % reduction: {}",
                road.label
            ))
            .with_origin(e::exposure_chart("a8", &road.name))
            .into()
        })
        .collect();
    health.push(
        TextDocumentView::new("driver's exposure (ISO 2631-1)")
            .with_origin(e::EXPOSURE_TABLE)
            .into(),
    );

    let tables = Tabs::new([
        TextDocumentView::new("Table 3")
            .with_origin(e::TABLE3)
            .into(),
        TextDocumentView::new("Table 4")
            .with_origin(e::TABLE4)
            .into(),
        TextDocumentView::new("Table 5")
            .with_origin(e::TABLE5)
            .into(),
        TextDocumentView::new("feedback")
            .with_origin(e::FEEDBACK)
            .into(),
        TextDocumentView::new("report")
            .with_origin(e::REPORT)
            .into(),
    ]);

    let [t, c, l, h, r] = PAPER_TABS;
    vec![
        Grid::new(traces).with_name(t).into(),
        clusters.with_name(c).into(),
        training.with_name(l).into(),
        Grid::new(health).with_name(h).into(),
        tables.with_name(r).into(),
    ]
}

/// The tabs of the field recording, in order.
pub const FIELD_TABS: [&str; 4] = ["Feature space", "Transmissibility", "Confusion", "Report"];

/// The field recording's layout: the feature space, each corner's
/// transmissibility healthy against faulty, the confusion matrix and the
/// report.
pub fn field() -> Blueprint {
    let [space, curves, confusion, report] = FIELD_TABS;
    let corners = (1..=4).map(|c| {
        TimeSeriesView::new(format!(
            "corner {c}: log10 |transmissibility|, wheel to body, against frequency (0.01 Hz)"
        ))
        .with_origin(format!("{}/corner{c}", e::TRANSMISSIBILITY))
        .into()
    });
    layout_on(
        [
        Horizontal::new([Spatial3DView::new(
            "principal axes 1-3 of the scaled inputs: training runs, and the held-out runs (the unknown ones larger), by true class",
        )
        .with_origin(e::FIELD_SPACE)
        .into()])
        .with_name(space)
        .into(),
        Grid::new(corners).with_name(curves).into(),
        Horizontal::new([
            Spatial2DView::new("target region (rows: true class)")
                .with_origin(e::FIELD_CONFUSION_IMAGE)
                .into(),
            TextDocumentView::new("confusion matrix")
                .with_origin(e::FIELD_CONFUSION_TABLE)
                .into(),
        ])
        .with_name(confusion)
        .into(),
        Horizontal::new([TextDocumentView::new("report")
            .with_origin(e::FIELD_REPORT)
            .into()])
        .with_name(report)
        .into(),
        ],
        e::FREQUENCY,
    )
}

/// `tabs` as the viewport, opening on `sim_time`, paused.
fn layout(tabs: impl IntoIterator<Item = ContainerLike>) -> Blueprint {
    layout_on(tabs, "sim_time")
}

/// `tabs` as the viewport, opening on `timeline`, paused.
fn layout_on(tabs: impl IntoIterator<Item = ContainerLike>, timeline: &str) -> Blueprint {
    Blueprint::new(Tabs::new(tabs))
        // The side panels folded away, so the views have the window.
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
        .with_time_panel(
            TimePanel::new()
                .with_timeline(timeline)
                .with_play_state(PlayState::Paused)
                .with_state(PanelState::Collapsed),
        )
}
