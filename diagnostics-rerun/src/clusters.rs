//! The model's clusters in PCA space, in 2-D and 3-D: training windows
//! coloured by cluster, centroids, outlier radii, and the windows of the
//! runs diagnosed, those outside every cluster apart.

use anyhow::Result;
use rerun::{Radius, Rgba32};

use crate::Writer;
use crate::entities::{
    PCA, PCA_2D, PCA_3D, PCA_BOUNDARIES, PCA_CENTROIDS, PCA_OUTLIERS, PCA_TEST_SETS, PCA_TRAINING,
};
use diagnostics::paper::model::{PaperModel, Verdict, Windows};

/// Cluster colours, mildest to most severe.
const COLORS: [[u8; 3]; 4] = [[46, 160, 67], [230, 180, 30], [235, 110, 30], [200, 30, 45]];
/// Class ids of the diagnosed windows, drawn apart from the clusters.
const TEST_CLASS: u16 = 10;
const OUTLIER_CLASS: u16 = 11;
/// Sizes on screen, whatever the scale of the scores.
const WINDOW: f32 = 2.0;
const TEST_WINDOW: f32 = 3.5;
const CENTROID: f32 = 7.0;

/// A diagnosed run to draw among the clusters.
pub struct Diagnosed<'a> {
    /// Names it in the label of its farthest outlier.
    pub title: String,
    pub verdict: &'a Verdict,
}

fn point2(p: &[f64]) -> [f32; 2] {
    [p[0] as f32, p.get(1).copied().unwrap_or(0.0) as f32]
}

fn point3(p: &[f64]) -> [f32; 3] {
    [
        p[0] as f32,
        p.get(1).copied().unwrap_or(0.0) as f32,
        p.get(2).copied().unwrap_or(0.0) as f32,
    ]
}

fn circle(center: [f32; 2], radius: f32) -> Vec<[f32; 2]> {
    (0..=64)
        .map(|i| {
            let a = i as f32 / 64.0 * std::f32::consts::TAU;
            [center[0] + radius * a.cos(), center[1] + radius * a.sin()]
        })
        .collect()
}

/// What the PCA views draw of the clusters: each centroid, its id, label
/// and outlier radius, and each training window's nearest cluster.
struct Geometry<'a> {
    centroids: Vec<&'a [f64]>,
    ids: Vec<u16>,
    labels: Vec<String>,
    nearest: Vec<u16>,
    radii: Vec<f32>,
}

impl<'a> Geometry<'a> {
    fn of(model: &'a PaperModel, training: &Windows) -> Self {
        let centroids: Vec<&[f64]> = model
            .clusters
            .iter()
            .map(|c| c.centroid.as_slice())
            .collect();
        let nearest = training
            .distances
            .iter()
            .map(|d| {
                (0..d.len())
                    .min_by(|&a, &b| d[a].total_cmp(&d[b]))
                    .unwrap_or(0) as u16
            })
            .collect();
        Geometry {
            ids: (0..centroids.len() as u16).collect(),
            labels: (1..=centroids.len()).map(|k| k.to_string()).collect(),
            nearest,
            radii: model
                .clusters
                .iter()
                .map(|c| model.outlier_radius(c) as f32)
                .collect(),
            centroids,
        }
    }
}

impl Writer {
    /// The clusters, the training windows (if any) and the diagnosed runs.
    pub(super) fn clusters(
        &mut self,
        model: &PaperModel,
        training: &Windows,
        runs: &[Diagnosed],
    ) -> Result<()> {
        self.cluster_classes(model)?;
        self.cluster_geometry(model, training)?;
        let farthest: Vec<Option<Farthest>> = runs.iter().map(|r| farthest(model, r)).collect();
        let everything: Vec<&[f64]> = training
            .scores
            .iter()
            .chain(runs.iter().flat_map(|r| &r.verdict.windows_analysed.scores))
            .map(Vec::as_slice)
            .collect();
        let labels = [2, 3].map(|dims| labels_in(runs, &farthest, &everything, dims));
        for (i, run) in runs.iter().enumerate() {
            let label = [labels[0][i].as_str(), labels[1][i].as_str()];
            let at = farthest[i].as_ref().map(|f| f.window);
            self.diagnosed(model, &format!("set{}", i + 1), run, (at, label))?;
        }
        Ok(())
    }

    /// The classes the PCA views colour by: each cluster with its range of
    /// reductions, a diagnosed window and an outlier.
    fn cluster_classes(&mut self, model: &PaperModel) -> Result<()> {
        let mut classes: Vec<(u16, String, Rgba32)> = model
            .clusters
            .iter()
            .zip(COLORS)
            .enumerate()
            .map(|(k, (c, [r, g, b]))| {
                let range = match (c.reduction_min, c.reduction_max) {
                    (Some(a), Some(b)) => format!("{a:.0}-{b:.0} %"),
                    _ => "no run".into(),
                };
                (
                    k as u16,
                    format!("cluster {}: {range}", k + 1),
                    Rgba32::from_rgb(r, g, b),
                )
            })
            .collect();
        classes.push((
            TEST_CLASS,
            "diagnosed window".into(),
            Rgba32::from_rgb(60, 110, 220),
        ));
        classes.push((
            OUTLIER_CLASS,
            "outlier (unknown pattern)".into(),
            Rgba32::from_rgb(150, 30, 200),
        ));
        let context = self.entity(PCA);
        self.rec.log_static(
            context,
            &rerun::AnnotationContext::new(
                classes
                    .iter()
                    .map(|(id, label, color)| (*id, label.as_str(), *color)),
            ),
        )?;

        Ok(())
    }

    /// The training windows, each coloured by its nearest cluster, the
    /// clusters' outlier boundaries and their centroids, in 2-D and 3-D.
    fn cluster_geometry(&mut self, model: &PaperModel, training: &Windows) -> Result<()> {
        let g = Geometry::of(model, training);
        self.pca_2d(&g, training)?;
        self.pca_3d(&g, training)?;
        self.summary.pca_points += 2 * (training.scores.len() + g.centroids.len());
        Ok(())
    }

    /// Training windows below, boundaries above them, centroids on top.
    fn pca_2d(&mut self, g: &Geometry, training: &Windows) -> Result<()> {
        let p = self.entity(&format!("{PCA_2D}/{PCA_TRAINING}"));
        self.rec.log_static(
            p,
            &rerun::Points2D::new(training.scores.iter().map(|p| point2(p)))
                .with_class_ids(g.nearest.iter().copied())
                .with_radii([Radius::new_ui_points(WINDOW)])
                .with_draw_order(1.0)
                .with_show_labels(false),
        )?;
        let p = self.entity(&format!("{PCA_2D}/{PCA_BOUNDARIES}"));
        self.rec.log_static(
            p,
            &rerun::LineStrips2D::new(
                g.centroids
                    .iter()
                    .zip(&g.radii)
                    .map(|(c, r)| circle(point2(c), *r)),
            )
            .with_class_ids(g.ids.clone())
            .with_radii([Radius::new_ui_points(1.0)])
            .with_draw_order(2.0)
            .with_show_labels(false),
        )?;
        let p = self.entity(&format!("{PCA_2D}/{PCA_CENTROIDS}"));
        self.rec.log_static(
            p,
            &rerun::Points2D::new(g.centroids.iter().map(|c| point2(c)))
                .with_class_ids(g.ids.clone())
                .with_labels(g.labels.clone())
                .with_radii([Radius::new_ui_points(CENTROID)])
                .with_draw_order(4.0),
        )?;
        Ok(())
    }

    fn pca_3d(&mut self, g: &Geometry, training: &Windows) -> Result<()> {
        let p = self.entity(&format!("{PCA_3D}/{PCA_TRAINING}"));
        self.rec.log_static(
            p,
            &rerun::Points3D::new(training.scores.iter().map(|p| point3(p)))
                .with_class_ids(g.nearest.iter().copied())
                .with_radii([Radius::new_ui_points(WINDOW)])
                .with_show_labels(false),
        )?;
        let p = self.entity(&format!("{PCA_3D}/{PCA_CENTROIDS}"));
        self.rec.log_static(
            p,
            &rerun::Points3D::new(g.centroids.iter().map(|c| point3(c)))
                .with_class_ids(g.ids.clone())
                .with_labels(g.labels.clone())
                .with_radii([Radius::new_ui_points(CENTROID)]),
        )?;
        let p = self.entity(&format!("{PCA_3D}/{PCA_BOUNDARIES}"));
        self.rec.log_static(
            p,
            &rerun::Ellipsoids3D::from_centers_and_radii(
                g.centroids.iter().map(|c| point3(c)),
                g.radii.iter().copied(),
            )
            .with_class_ids(g.ids.clone())
            .with_fill_mode(rerun::FillMode::MajorWireframe)
            .with_show_labels(false),
        )?;
        Ok(())
    }

    /// One diagnosed run: windows inside a cluster, and the outliers, the
    /// `farthest` labelled `label` in 2-D and 3-D (empty where another
    /// run's label names it too).
    fn diagnosed(
        &mut self,
        model: &PaperModel,
        name: &str,
        run: &Diagnosed,
        (farthest, label): (Option<usize>, [&str; 2]),
    ) -> Result<()> {
        let w = &run.verdict.windows_analysed;
        let (outside, inside): (Vec<usize>, Vec<usize>) =
            (0..w.scores.len()).partition(|&i| model.beyond(&w.distances[i]) > 0.0);
        let labels = |text: &str| -> Vec<String> {
            outside
                .iter()
                .map(|&i| match Some(i) == farthest {
                    true => text.to_string(),
                    false => String::new(),
                })
                .collect()
        };
        let at = |rows: &[usize]| -> Vec<&[f64]> {
            rows.iter().map(|&i| w.scores[i].as_slice()).collect()
        };
        for (base, three) in [(PCA_2D, false), (PCA_3D, true)] {
            let labels = labels(label[usize::from(three)]);
            let inside_path = self.entity(&format!("{base}/{PCA_TEST_SETS}/{name}"));
            let outside_path = self.entity(&format!("{base}/{PCA_OUTLIERS}/{name}"));
            if three {
                self.rec.log_static(
                    inside_path,
                    &rerun::Points3D::new(at(&inside).into_iter().map(point3))
                        .with_class_ids([TEST_CLASS])
                        .with_radii([Radius::new_ui_points(TEST_WINDOW)])
                        .with_show_labels(false),
                )?;
                self.rec.log_static(
                    outside_path,
                    &rerun::Points3D::new(at(&outside).into_iter().map(point3))
                        .with_class_ids([OUTLIER_CLASS])
                        .with_labels(labels)
                        .with_radii([Radius::new_ui_points(TEST_WINDOW)]),
                )?;
            } else {
                self.rec.log_static(
                    inside_path,
                    &rerun::Points2D::new(at(&inside).into_iter().map(point2))
                        .with_class_ids([TEST_CLASS])
                        .with_radii([Radius::new_ui_points(TEST_WINDOW)])
                        .with_draw_order(3.0)
                        .with_show_labels(false),
                )?;
                self.rec.log_static(
                    outside_path,
                    &rerun::Points2D::new(at(&outside).into_iter().map(point2))
                        .with_class_ids([OUTLIER_CLASS])
                        .with_labels(labels)
                        .with_radii([Radius::new_ui_points(TEST_WINDOW)])
                        .with_draw_order(3.0),
                )?;
            }
        }
        self.summary.pca_points += 2 * w.scores.len();
        Ok(())
    }
}

/// A run's window farthest beyond a cluster's boundary.
struct Farthest {
    window: usize,
    beyond: f64,
}

fn farthest(model: &PaperModel, run: &Diagnosed) -> Option<Farthest> {
    let w = &run.verdict.windows_analysed;
    (0..w.scores.len())
        .map(|i| Farthest {
            window: i,
            beyond: model.beyond(&w.distances[i]),
        })
        .filter(|f| f.beyond > 0.0)
        .max_by(|a, b| a.beyond.total_cmp(&b.beyond))
}

/// Labels close enough on screen to overlap, within this share of the
/// view's extent, are written as one.
const LABELS_APART: f64 = 0.04;

/// A run's farthest outlier, where it lies in the view.
struct Mark<'a> {
    title: &'a str,
    beyond: f64,
    at: Vec<f64>,
}

/// Each run's label in the first `dims` principal axes, for a view that
/// fits `everything` (every point drawn).
fn labels_in(
    runs: &[Diagnosed],
    farthest: &[Option<Farthest>],
    everything: &[&[f64]],
    dims: usize,
) -> Vec<String> {
    let at = |p: &[f64]| -> Vec<f64> {
        (0..dims)
            .map(|d| p.get(d).copied().unwrap_or(0.0))
            .collect()
    };
    let extent = (0..dims)
        .map(|d| {
            let (lo, hi) = everything
                .iter()
                .map(|p| at(p)[d])
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            (hi - lo).powi(2)
        })
        .sum::<f64>()
        .sqrt();
    let marks: Vec<Option<Mark>> = runs
        .iter()
        .zip(farthest)
        .map(|(run, f)| {
            let f = f.as_ref()?;
            Some(Mark {
                title: &run.title,
                beyond: f.beyond,
                at: at(&run.verdict.windows_analysed.scores[f.window]),
            })
        })
        .collect();
    shared_labels(&marks, extent)
}

/// Runs whose marks lie within [`LABELS_APART`] of the `extent` of each
/// other share one label, on the first of them, which names them all; the
/// others' labels are empty.
fn shared_labels(marks: &[Option<Mark>], extent: f64) -> Vec<String> {
    let mut groups: Vec<Vec<&Mark>> = Vec::new();
    let mut first_of: Vec<Option<usize>> = vec![None; marks.len()];
    for (i, mark) in marks.iter().enumerate() {
        let Some(mark) = mark else { continue };
        let near = |g: &Vec<&Mark>| {
            diagnostics::kernel::ml::sq_dist(&mark.at, &g[0].at).sqrt() < LABELS_APART * extent
        };
        match groups.iter().position(near) {
            Some(g) => groups[g].push(mark),
            None => {
                first_of[i] = Some(groups.len());
                groups.push(vec![mark]);
            }
        }
    }
    first_of
        .iter()
        .map(|g| match g {
            Some(g) => {
                let named: Vec<String> = groups[*g]
                    .iter()
                    .map(|m| format!("{}: {:.1}", m.title, m.beyond))
                    .collect();
                format!("{} beyond a boundary", named.join(", "))
            }
            None => String::new(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mark(title: &str, beyond: f64, at: [f64; 2]) -> Option<Mark<'_>> {
        Some(Mark {
            title,
            beyond,
            at: at.to_vec(),
        })
    }

    #[test]
    fn outliers_that_lie_together_share_one_label_that_names_them_all() {
        let marks = [
            mark("Set-1", 19.5, [0.0, 0.0]),
            None,
            mark("Set-3", 1582.4, [50.0, 50.0]),
            mark("Set-4", 20.1, [1.0, 0.5]),
            mark("Set-5", 1592.4, [51.0, 50.0]),
            mark("Set-6", 2102.7, [80.0, 10.0]),
        ];
        let labels = shared_labels(&marks, 100.0);
        assert_eq!(
            labels,
            [
                "Set-1: 19.5, Set-4: 20.1 beyond a boundary",
                "",
                "Set-3: 1582.4, Set-5: 1592.4 beyond a boundary",
                "",
                "",
                "Set-6: 2102.7 beyond a boundary",
            ]
        );
        // In a view 25 times as wide, all lie together on screen.
        let wide = shared_labels(&marks, 2500.0);
        assert_eq!(
            wide[0],
            "Set-1: 19.5, Set-3: 1582.4, Set-4: 20.1, Set-5: 1592.4, Set-6: 2102.7 beyond a boundary"
        );
        assert!(wide[1..].iter().all(String::is_empty));
        // Zoomed in ten times, each stands alone.
        let alone = shared_labels(&marks, 10.0);
        assert_eq!(
            alone.iter().filter(|l| !l.is_empty()).count(),
            5,
            "{alone:?}"
        );
    }
}
