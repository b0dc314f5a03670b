//! The layout a newcomer sees first: one tab per topic, each view showing
//! data as soon as its tab opens (what lies on other timelines than
//! `sim_time` is shown as bar charts).

use rerun::blueprint::components::{PanelState, PlayState};
use rerun::blueprint::{
    BarChartView, Blueprint, BlueprintPanel, ContainerLike, Grid, Horizontal, SelectionPanel,
    Spatial2DView, Spatial3DView, Tabs, TextDocumentView, TimePanel, TimeSeriesView,
};

use crate::entities as e;
use diagnostics::paper::plan::{Road, Scenario};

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

/// Four training runs, mildest to most severe (all of them would bury each
/// other and the legend), around the fault: the same trace before it, and
/// parted by the spring's loss after.
fn training_traces(scenario: &Scenario) -> ContainerLike {
    let runs = scenario.training_runs();
    let n = runs.len();
    let shown: Vec<_> = [0, n / 3, 2 * n / 3, n.saturating_sub(1)]
        .into_iter()
        .filter_map(|i| runs.get(i))
        .collect();
    let reductions: Vec<String> = shown
        .iter()
        .map(|r| format!("{:.0}", r.reduction))
        .collect();
    let channel = &scenario.channel;
    TimeSeriesView::new(format!(
        "training sweep around the fault at {} s: {channel} at {} % reduction, m/s2",
        scenario.fault_time,
        reductions.join(", ")
    ))
    .with_origin(e::TRAINING_RUNS)
    .with_contents(shown.iter().map(|run| {
        let base = e::run(e::TRAINING_RUNS, &run.id);
        format!("+ {base}/{}/{channel}", e::AROUND_FAULT)
    }))
    .into()
}

/// The tabs of [`PAPER_TABS`], in order.
fn paper_tabs(scenario: &Scenario) -> Vec<ContainerLike> {
    let [t, c, l, h, r] = PAPER_TABS;
    vec![
        Grid::new(paper_traces(scenario))
            .with_grid_columns(3)
            .with_name(t)
            .into(),
        paper_clusters().with_name(c).into(),
        paper_training().with_name(l).into(),
        Grid::new(paper_health(scenario)).with_name(h).into(),
        paper_tables().with_name(r).into(),
    ]
}

/// The training runs' traces, then each road's test runs and the road
/// under them.
fn paper_traces(scenario: &Scenario) -> Vec<ContainerLike> {
    let channel = &scenario.channel;
    let mut traces: Vec<ContainerLike> = vec![training_traces(scenario)];
    let tests = scenario.test_runs();
    for road in Road::ALL {
        let runs: Vec<String> = tests
            .iter()
            .filter(|run| run.road == road)
            .map(|run| e::run(e::TEST_RUNS, &run.id))
            .collect();
        let label = road.label();
        traces.push(
            TimeSeriesView::new(format!("{label}: {channel} of the test runs, m/s2"))
                .with_origin(format!("{}/{}", e::TEST_RUNS, road.name()))
                .with_contents(runs.iter().map(|run| format!("+ {run}/{channel}")))
                .into(),
        );
        // The road is the same under every test run on it.
        let under = runs.first().cloned().unwrap_or_default();
        traces.push(
            TimeSeriesView::new(format!("{label}: the road under each wheel, m"))
                .with_origin(under.clone())
                .with_contents((1..=4).map(|i| format!("+ {under}/road{i}")))
                .into(),
        );
    }
    traces
}

/// The clusters with their outlier radii, the test sets among them, and
/// PCA 1-3.
fn paper_clusters() -> Horizontal {
    let pca = |leaf: &str| format!("+ {}/{leaf}", e::PCA_2D);
    Horizontal::new([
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
    ])
}

/// The network's training and its hold-out confusion matrix.
fn paper_training() -> Grid {
    Grid::new([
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
    ])
}

/// The driver's A(8) by reduction on each road, and the exposure table.
fn paper_health(scenario: &Scenario) -> Vec<ContainerLike> {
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
    health
}

/// Tables 3-5, the feedback and the whole report.
fn paper_tables() -> Tabs {
    Tabs::new([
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
    ])
}

/// The tabs of the field recording, in order.
pub const FIELD_TABS: [&str; 4] = ["Feature space", "Transmissibility", "Confusion", "Report"];

/// The field recording's layout: the feature space, each corner's
/// transmissibility healthy against faulty, the confusion matrix and the
/// report.
pub fn field() -> Blueprint {
    field_layout(field_tabs())
}

/// The layout with only tab `index` of [`FIELD_TABS`], for a picture of it.
pub fn field_tab(index: usize) -> Blueprint {
    field_layout(field_tabs().into_iter().skip(index).take(1))
}

/// The field recording holds nothing on a timeline: the time panel is
/// hidden.
fn field_layout(tabs: impl IntoIterator<Item = ContainerLike>) -> Blueprint {
    layout_on(tabs, None, PanelState::Hidden)
}

fn field_tabs() -> Vec<ContainerLike> {
    let [space, curves, confusion, report] = FIELD_TABS;
    let corners = (1..=4).map(|c| {
        Spatial2DView::new(format!(
            "corner {c}: |transmissibility|, wheel to body, against frequency (both logarithmic)"
        ))
        .with_origin(e::transmissibility(c))
        .into()
    });
    vec![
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
    ]
}

/// The tabs of the tool-chain recording, in order.
pub const TOOLCHAIN_TABS: [&str; 2] = ["Seat", "Tables"];

/// The tool-chain recording's layout: the driver's seat with and without
/// the controller at each of `speeds`, m/s, and the report's tables.
pub fn toolchain(speeds: &[f64]) -> Blueprint {
    layout(toolchain_tabs(speeds))
}

/// The layout with only tab `index` of [`TOOLCHAIN_TABS`].
pub fn toolchain_tab(speeds: &[f64], index: usize) -> Blueprint {
    layout(toolchain_tabs(speeds).into_iter().skip(index).take(1))
}

fn toolchain_tabs(speeds: &[f64]) -> Vec<ContainerLike> {
    let [seat, tables] = TOOLCHAIN_TABS;
    let seats = speeds.iter().map(|v| {
        TimeSeriesView::new(format!(
            "seat acceleration at {v} m/s, passive and with the controller, m/s2"
        ))
        .with_origin(e::seat(*v))
        .into()
    });
    vec![
        Grid::new(seats).with_name(seat).into(),
        Horizontal::new([
            TextDocumentView::new("ride")
                .with_origin(e::RIDE_TABLE)
                .into(),
            TextDocumentView::new("verdicts")
                .with_origin(e::VERDICT_TABLE)
                .into(),
        ])
        .with_name(tables)
        .into(),
    ]
}

/// `tabs` as the viewport, opening on `sim_time`, paused.
fn layout(tabs: impl IntoIterator<Item = ContainerLike>) -> Blueprint {
    layout_on(tabs, Some("sim_time"), PanelState::Collapsed)
}

/// `tabs` as the viewport, opening on `timeline` if any, paused, the time
/// panel in `time_panel`.
fn layout_on(
    tabs: impl IntoIterator<Item = ContainerLike>,
    timeline: Option<&str>,
    time_panel: PanelState,
) -> Blueprint {
    let mut panel = TimePanel::new()
        .with_play_state(PlayState::Paused)
        .with_state(time_panel);
    if let Some(timeline) = timeline {
        panel = panel.with_timeline(timeline);
    }
    Blueprint::new(Tabs::new(tabs))
        // The side panels folded away, so the views have the window.
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
        .with_time_panel(panel)
}
