//! Weight curves: each shape's weight along a path of poses — the straight path from the rest pose to
//! the current pose, or the recent slider history — under simplicial interpolation (solid) and under
//! the RBF baselines (Gaussian dashed, thin-plate dotted), over the `[0, 1]` band so that the RBFs'
//! overshoot shows. Computed on a worker thread; the RBFs are solved there once per sample set.

use super::colors::shape_color;
use super::model::{GAUSSIAN_EPSILON, Model, build_baselines};
use crate::interp::Locator;
use crate::ui::worker::Worker;
use egui::{Color32, Ui};
use egui_plot::{Axis, Line, LineStyle, Plot, PlotPoints, Span};
use std::collections::VecDeque;
use std::sync::Arc;

/// Which path the curves follow.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CurvePath {
    /// The straight path from the region's rest pose to the current pose.
    #[default]
    FromRest,
    /// The poses visited recently (newest last).
    History,
}

/// Poses kept in the slider history.
pub const HISTORY_LEN: usize = 200;

/// Points along the path from the rest pose.
const PATH_POINTS: usize = 81;

/// Most shapes plotted at once (those on along the path first, then the RBFs' largest ghosts).
const MAX_SHAPES: usize = 12;

/// A short ring buffer of visited poses (DOF units) of one region.
#[derive(Clone, Debug, Default)]
pub struct History {
    region: String,
    poses: VecDeque<Vec<f64>>,
}

impl History {
    /// Appends `values` if it differs from the last pose; starts over for another region or DOF count.
    pub fn record(&mut self, region: &str, values: &[f64]) {
        let other =
            self.region != region || self.poses.back().is_some_and(|p| p.len() != values.len());
        if other {
            self.region = region.to_owned();
            self.poses.clear();
        }
        if self.poses.back().is_some_and(|p| p.as_slice() == values) {
            return;
        }
        if self.poses.len() == HISTORY_LEN {
            self.poses.pop_front();
        }
        self.poses.push_back(values.to_vec());
    }

    /// The poses, oldest first.
    pub fn poses(&self) -> impl ExactSizeIterator<Item = &Vec<f64>> {
        self.poses.iter()
    }
}

/// One shape's curves.
struct Series {
    column: usize,
    simplicial: Vec<f64>,
    gaussian: Option<Vec<f64>>,
    thin_plate: Option<Vec<f64>>,
}

/// Curves computed for one path.
struct CurveData {
    key: (u64, Vec<f64>),
    x: Vec<f64>,
    series: Vec<Series>,
}

/// The curves' state: the worker, the last request and the curves shown.
pub(crate) struct Curves {
    worker: Worker<CurveData>,
    requested: Option<(u64, Vec<f64>)>,
    shown: Option<CurveData>,
}

impl Default for Curves {
    fn default() -> Self {
        Self {
            worker: Worker::new("posespace curves"),
            requested: None,
            shown: None,
        }
    }
}

fn compute(model: &Model, key: (u64, Vec<f64>), x: Vec<f64>) -> CurveData {
    let dim = model.space.dim();
    let baselines = model.baselines.get_or_init(|| build_baselines(model));
    let m = model.num_shapes;
    let count = x.len();
    let mut simplicial = vec![vec![0.0; count]; m];
    let mut gaussian = baselines
        .gaussian
        .as_ref()
        .map(|_| vec![vec![0.0; count]; m]);
    let mut thin_plate = baselines
        .thin_plate
        .as_ref()
        .map(|_| vec![vec![0.0; count]; m]);
    let mut locator = Locator::default();
    let mut out = vec![0.0; m];
    for (t, u) in key.1.chunks_exact(dim).enumerate() {
        let e = model.space.evaluate_normalized(u, &mut locator);
        for &(sample, w) in e.weights.entries() {
            if let Some(Some(c)) = model.sample_shape.get(sample)
                && let Some(col) = simplicial.get_mut(*c)
            {
                col[t] += w;
            }
        }
        for (rbf, curves) in [
            (&baselines.gaussian, &mut gaussian),
            (&baselines.thin_plate, &mut thin_plate),
        ] {
            if let (Some(rbf), Some(curves)) = (rbf, curves) {
                rbf.weights_normalized_into(u, &mut out);
                for (c, v) in out.iter().enumerate() {
                    curves[c][t] = *v;
                }
            }
        }
    }
    let peak = |v: &[f64]| v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let mut order: Vec<(usize, f64, f64)> = (0..m)
        .map(|c| {
            let ghost = [&gaussian, &thin_plate]
                .iter()
                .filter_map(|g| g.as_ref().map(|g| peak(&g[c])))
                .fold(0.0, f64::max);
            (c, peak(&simplicial[c]), ghost)
        })
        .filter(|&(_, on, ghost)| on > 1e-3 || ghost > 0.1)
        .collect();
    order.sort_by(|a, b| b.1.total_cmp(&a.1).then(b.2.total_cmp(&a.2)));
    order.truncate(MAX_SHAPES);
    let series = order
        .into_iter()
        .map(|(c, _, _)| Series {
            column: c,
            simplicial: std::mem::take(&mut simplicial[c]),
            gaussian: gaussian.as_mut().map(|g| std::mem::take(&mut g[c])),
            thin_plate: thin_plate.as_mut().map(|g| std::mem::take(&mut g[c])),
        })
        .collect();
    CurveData { key, x, series }
}

/// What the curves need from the view.
pub(crate) struct CurveInput<'a> {
    pub model: &'a Arc<Model>,
    pub path: CurvePath,
    /// The rest pose, normalised.
    pub rest: Vec<f64>,
    /// The current pose, normalised.
    pub current: Vec<f64>,
    pub history: &'a History,
    /// Normalises a pose in DOF units.
    pub normalize: &'a dyn Fn(&[f64]) -> Vec<f64>,
}

impl Curves {
    /// Asks for the curves of the current path if they changed, and takes in finished ones.
    pub fn update(&mut self, ctx: &egui::Context, input: &CurveInput<'_>) {
        let (flat, x): (Vec<f64>, Vec<f64>) = match input.path {
            CurvePath::FromRest => {
                let mut flat = Vec::with_capacity(PATH_POINTS * input.current.len());
                let mut x = Vec::with_capacity(PATH_POINTS);
                for i in 0..PATH_POINTS {
                    let t = i as f64 / (PATH_POINTS - 1) as f64;
                    flat.extend(
                        input
                            .rest
                            .iter()
                            .zip(&input.current)
                            .map(|(r, c)| r + t * (c - r)),
                    );
                    x.push(t);
                }
                (flat, x)
            }
            CurvePath::History => {
                let n = input.history.poses().len();
                let flat = input
                    .history
                    .poses()
                    .flat_map(|p| (input.normalize)(p))
                    .collect();
                let x = (0..n).map(|i| i as f64 - (n as f64 - 1.0)).collect();
                (flat, x)
            }
        };
        let key = (input.model.fingerprint, flat);
        if self.requested.as_ref() != Some(&key) {
            self.requested = Some(key.clone());
            let model = Arc::clone(input.model);
            if let Some(done) = self
                .worker
                .submit(ctx, move |p| p.emit(compute(&model, key, x)))
            {
                self.shown = Some(done);
            }
        }
        if let Some(done) = self.worker.poll().results.pop() {
            self.shown = Some(done);
        }
    }

    /// Whether the curves shown are for the model with `fingerprint`.
    fn current(&self, fingerprint: u64) -> Option<&CurveData> {
        self.shown.as_ref().filter(|c| c.key.0 == fingerprint)
    }

    /// Plots the curves.
    pub fn plot_ui(
        &self,
        ui: &mut Ui,
        fingerprint: u64,
        path: CurvePath,
        shape_names: &[String],
        show: [bool; 2],
        (min_height, max_height): (f32, f32),
    ) {
        let x_label = match path {
            CurvePath::FromRest => "from the rest pose (0) to the current pose (1)",
            CurvePath::History => "slider history (steps before now)",
        };
        let data = self.current(fingerprint);
        if let Some(data) = data {
            ui.horizontal_wrapped(|ui| {
                ui.spacing_mut().item_spacing.x = 10.0;
                for s in &data.series {
                    let name = shape_names
                        .get(s.column)
                        .map_or_else(|| format!("shape {}", s.column), Clone::clone);
                    ui.label(
                        egui::RichText::new(name)
                            .color(shape_color(Some(s.column)))
                            .small(),
                    );
                }
            });
        }
        // One short line, so the plot keeps its height in a narrow panel.
        ui.label(
            egui::RichText::new(format!(
                "solid: simplicial{}{}",
                if show[0] { " · dashed: Gaussian" } else { "" },
                if show[1] {
                    " · dotted: thin-plate"
                } else {
                    ""
                }
            ))
            .weak()
            .small(),
        )
        .on_hover_text(
            "Gaussian RBF: exp(-(εr)²) with a constant term, ε = 1 (normalised units); \
             thin-plate RBF: r² log r with an affine term (Lewis et al. 2000)",
        );
        // What is left of the panel, so the plot fits without a hidden scroll (a little room is kept
        // for the plot's frame and the panel's margin).
        let height = (ui.available_height() - 8.0).clamp(min_height, max_height.max(min_height));
        Plot::new("pose space weight curves")
            .height(height)
            .allow_scroll(false)
            .include_y(-0.25)
            .include_y(1.25)
            .x_axis_label(x_label)
            .y_axis_label("weight")
            .show(ui, |plot| {
                plot.span(
                    Span::new("[0, 1]", 0.0..=1.0)
                        .axis(Axis::Y)
                        .fill(Color32::from_rgba_unmultiplied(120, 200, 120, 22)),
                );
                let Some(data) = data else {
                    return;
                };
                let points = |v: &[f64]| -> PlotPoints<'static> {
                    data.x.iter().zip(v).map(|(&x, &y)| [x, y]).collect()
                };
                for s in &data.series {
                    let color = shape_color(Some(s.column));
                    let name = shape_names
                        .get(s.column)
                        .map_or_else(|| format!("shape {}", s.column), Clone::clone);
                    plot.line(
                        Line::new(name.clone(), points(&s.simplicial))
                            .color(color)
                            .width(2.0),
                    );
                    if show[0]
                        && let Some(g) = &s.gaussian
                    {
                        plot.line(
                            Line::new(
                                format!("{name}, Gaussian RBF ε={GAUSSIAN_EPSILON}"),
                                points(g),
                            )
                            .color(color)
                            .width(1.2)
                            .style(LineStyle::dashed_loose()),
                        );
                    }
                    if show[1]
                        && let Some(t) = &s.thin_plate
                    {
                        plot.line(
                            Line::new(format!("{name}, thin-plate RBF"), points(t))
                                .color(color)
                                .width(1.2)
                                .style(LineStyle::dotted_dense()),
                        );
                    }
                }
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_keeps_distinct_recent_poses_of_one_region() {
        let mut h = History::default();
        h.record("arm", &[0.0, 1.0]);
        h.record("arm", &[0.0, 1.0]);
        h.record("arm", &[0.5, 1.0]);
        assert_eq!(h.poses().len(), 2);
        for i in 0..(HISTORY_LEN + 10) {
            h.record("arm", &[i as f64, 0.0]);
        }
        assert_eq!(h.poses().len(), HISTORY_LEN);
        h.record("leg", &[1.0]);
        assert_eq!(h.poses().len(), 1);
    }
}
