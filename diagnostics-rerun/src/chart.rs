//! Curves of a magnitude against frequency as a chart a 2-D view draws
//! whole: log10 of both, the axes, their ticks and a legend entities of
//! their own. A time-series view would need the frequency as a timeline,
//! and opens on a window around the time cursor rather than on the curve.

use anyhow::Result;
use rerun::{Color, Radius};

use crate::Writer;

/// Ticks of the frequency axis, Hz, and of the magnitude axis.
const FREQUENCY_TICKS: [f64; 7] = [0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0];
const MAGNITUDE_TICKS: [f64; 5] = [0.001, 0.01, 0.1, 1.0, 10.0];
/// Distinct on white, the first grey for the reference (healthy) curve.
const PALETTE: [[u8; 3]; 6] = [
    [110, 110, 110],
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
];

/// Screen length of a decade of frequency against one of magnitude: the
/// curves span two decades of the one and three or four of the other, and
/// a view is wider than tall.
const FREQUENCY_DECADE: f64 = 3.0;

/// A point of the chart: log10 of the frequency rightwards, log10 of the
/// magnitude upwards (a 2-D view's y grows downwards).
fn at(frequency: f64, magnitude: f64) -> [f32; 2] {
    [x_of(frequency), y_of(magnitude)]
}

fn x_of(frequency: f64) -> f32 {
    (FREQUENCY_DECADE * frequency.log10()) as f32
}

fn y_of(magnitude: f64) -> f32 {
    -(magnitude.max(1e-12).log10()) as f32
}

/// One curve of a chart: its entity's name and its label in the legend.
pub(super) struct Curve<'a> {
    pub name: &'a str,
    pub label: &'a str,
    pub frequency: &'a [f64],
    pub magnitude: &'a [f64],
}

impl Writer {
    /// The curves under `base` (one entity each, by name), with axes over
    /// their range, ticks labelled in Hz and as magnitudes, and a legend
    /// above their upper right.
    pub(super) fn chart(&mut self, base: &str, curves: &[Curve]) -> Result<()> {
        let points: Vec<Vec<[f32; 2]>> = curves
            .iter()
            .map(|c| {
                c.frequency
                    .iter()
                    .zip(c.magnitude)
                    .filter(|(f, _)| **f > 0.0)
                    .map(|(f, m)| at(*f, *m))
                    .collect()
            })
            .collect();
        let all = points.iter().flatten();
        let (x0, x1) = span(all.clone().map(|p| p[0]));
        let (y0, y1) = span(all.map(|p| p[1]));
        let frame = Frame {
            x: (x0, x1),
            y: (y0, y1),
            width: (x1 - x0).max(0.1),
            height: (y1 - y0).max(0.1),
        };
        for (i, (curve, strip)) in curves.iter().zip(&points).enumerate() {
            let path = self.entity(&format!("{base}/{}", curve.name));
            self.rec.log_static(
                path,
                &rerun::LineStrips2D::new([strip.clone()])
                    .with_colors([color(i)])
                    .with_labels([curve.label])
                    .with_show_labels(false),
            )?;
            self.summary.spectrum_samples += strip.len();
        }
        self.axes(base, &frame)?;
        self.legend(base, &frame, curves)
    }

    /// Axes along the lower and left edges of `f`, a tick at each round
    /// value within the range.
    fn axes(&mut self, base: &str, f: &Frame) -> Result<()> {
        let ((x0, x1), (y0, y1)) = (f.x, f.y);
        let (left, bottom) = (x0 - 0.02 * f.width, y1 + 0.02 * f.height);
        let tick = 0.015 * f.height.min(f.width);
        let x_ticks: Vec<f64> = FREQUENCY_TICKS
            .into_iter()
            .filter(|f| (x0..=x1).contains(&x_of(*f)))
            .collect();
        let y_ticks: Vec<f64> = MAGNITUDE_TICKS
            .into_iter()
            .filter(|m| (y0..=y1).contains(&y_of(*m)))
            .collect();
        let mut lines = vec![vec![[left, y0], [left, bottom], [x1, bottom]]];
        lines.extend(x_ticks.iter().map(|f| {
            let x = x_of(*f);
            vec![[x, bottom], [x, bottom + tick]]
        }));
        lines.extend(y_ticks.iter().map(|m| {
            let y = y_of(*m);
            vec![[left - tick, y], [left, y]]
        }));
        let grey = Color::from_rgb(90, 90, 90);
        let axes = self.entity(&format!("{base}/axes"));
        self.rec
            .log_static(axes, &rerun::LineStrips2D::new(lines).with_colors([grey]))?;
        let mut marks: Vec<[f32; 2]> = x_ticks
            .iter()
            .map(|f| [x_of(*f), bottom + 3.0 * tick])
            .collect();
        let mut labels: Vec<String> = x_ticks.iter().map(|f| format!("{f} Hz")).collect();
        marks.extend(
            y_ticks
                .iter()
                .map(|m| [left - 4.0 * tick, -(m.log10() as f32)]),
        );
        labels.extend(y_ticks.iter().map(|m| format!("{m}")));
        let ticks = self.entity(&format!("{base}/ticks"));
        self.rec.log_static(
            ticks,
            &rerun::Points2D::new(marks)
                .with_labels(labels)
                .with_colors([grey])
                .with_radii([Radius::new_ui_points(0.5)]),
        )?;
        Ok(())
    }

    /// The legend: each curve's name in its colour, stacked above the
    /// curves' upper right, where no curve runs.
    fn legend(&mut self, base: &str, f: &Frame, curves: &[Curve]) -> Result<()> {
        let gap = 0.06 * f.height;
        let row = |i: usize| f.y.0 - (curves.len() - i) as f32 * gap;
        let legend = self.entity(&format!("{base}/legend"));
        self.rec.log_static(
            legend,
            &rerun::Points2D::new((0..curves.len()).map(|i| [f.x.1 - 0.2 * f.width, row(i)]))
                .with_labels(curves.iter().map(|c| c.label))
                .with_colors((0..curves.len()).map(color))
                .with_radii([Radius::new_ui_points(0.5)]),
        )?;
        Ok(())
    }
}

/// The range the curves of a chart span, in chart coordinates.
struct Frame {
    x: (f32, f32),
    y: (f32, f32),
    width: f32,
    height: f32,
}

fn color(i: usize) -> Color {
    let [r, g, b] = PALETTE[i % PALETTE.len()];
    Color::from_rgb(r, g, b)
}

/// The least and greatest of `values`.
fn span(values: impl Iterator<Item = f32>) -> (f32, f32) {
    values.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}
