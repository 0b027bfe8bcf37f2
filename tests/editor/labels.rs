//! Label placement in the pose-space view, on the demo and on a crowded region, in the projection,
//! slice and 3-D views: no two labels overlap, none covers an axis tick or name, all lie inside the
//! canvas.

use egui::{Rect, Vec2};
use egui_kittest::Harness;
use posespace::demo::DEMO_PROJECT_JSON;
use posespace::interp::Locator;
use posespace::rig::{Region, RegionSpace, parse_project};
use posespace::ui::pose_space::labels::any_overlap;
use posespace::ui::pose_space::{PoseSpaceInput, PoseSpaceView, ViewMode, pose_space_view_ui};
use std::path::Path;

struct State {
    view: PoseSpaceView,
    region: Region,
    space: RegionSpace,
    shapes: Vec<String>,
    values: Vec<f64>,
}

fn state(region: Region, values: Vec<f64>, mode: ViewMode) -> State {
    let shapes: Vec<String> = region
        .poses
        .iter()
        .filter_map(|p| p.shape.clone())
        .collect();
    let space = RegionSpace::build(&region, &shapes).unwrap();
    let mut view = PoseSpaceView::default();
    view.mode = mode;
    State {
        view,
        region,
        space,
        shapes,
        values,
    }
}

fn demo_region() -> Region {
    let project = parse_project(Path::new("demo.json"), DEMO_PROJECT_JSON).unwrap();
    project.regions[0].clone()
}

/// The demo's region with many more poses, several of them projecting onto one point of the
/// shoulder_abduct × shoulder_flex plane (they differ in elbow_flex only), and some packed close.
fn crowded_region() -> Region {
    let mut region = demo_region();
    let template = region.poses[1].clone();
    let mut add = |name: String, values: Vec<f64>| {
        let mut pose = template.clone();
        pose.name = name;
        pose.values = values;
        pose.shape = None;
        region.poses.push(pose);
    };
    for (i, elbow) in [20.0, 40.0, 60.0, 80.0, 100.0, 120.0].iter().enumerate() {
        add(format!("stack_{i}"), vec![45.0, 45.0, *elbow]);
    }
    for i in 0..12 {
        let t = f64::from(i);
        add(
            format!("packed_pose_{i}"),
            vec![80.0 + t * 0.8, 10.0 + t * 6.0, 30.0 + t * 9.0],
        );
    }
    region
}

fn harness(state: State) -> Harness<'static, State> {
    Harness::builder()
        .with_size(Vec2::new(460.0, 900.0))
        .build_ui_state(
            |ui, s: &mut State| {
                let evaluation = s
                    .space
                    .space
                    .evaluate(&s.values, &mut Locator::default())
                    .ok();
                let input = PoseSpaceInput {
                    region: &s.region,
                    space: &s.space,
                    evaluation: evaluation.as_ref(),
                    shape_names: &s.shapes,
                };
                pose_space_view_ui(ui, &mut s.view, &input, &mut s.values);
            },
            state,
        )
}

/// Runs the view a few frames and checks its labels; returns how many were drawn.
fn check(region: Region, values: Vec<f64>, mode: ViewMode, what: &str) -> usize {
    let mut h = harness(state(region, values, mode));
    h.run_steps(4);
    let view = &h.state().view;
    let canvas = view.canvas_rect().expect("a canvas was drawn");
    let labels: Vec<Rect> = view.label_rects().to_vec();
    let reserved = view.reserved_rects();
    assert!(!reserved.is_empty(), "{what}: no axis text recorded");
    for l in &labels {
        assert!(
            canvas.contains_rect(*l),
            "{what}: label {l:?} leaves the canvas {canvas:?}"
        );
        for r in reserved {
            assert!(
                !l.shrink(0.01).intersects(*r),
                "{what}: label {l:?} covers axis text {r:?}"
            );
        }
    }
    assert!(!any_overlap(&labels), "{what}: labels overlap: {labels:?}");
    labels.len()
}

#[test]
fn demo_labels_keep_off_the_ticks_and_each_other_in_every_view() {
    let n = demo_region().poses.len();
    for (mode, values) in [
        (ViewMode::Projection, vec![0.0, 0.0, 0.0]),
        (ViewMode::Slice, vec![0.0, 0.0, 0.0]),
        (ViewMode::Slice, vec![90.0, 45.0, 145.0]),
        (ViewMode::ThreeD, vec![30.0, 20.0, 60.0]),
    ] {
        let what = format!("demo, {mode:?} at {values:?}");
        let drawn = check(demo_region(), values, mode, &what);
        // The demo has room for every label in the projection; on a slice the samples far from the
        // plane are faded and unlabelled, so at least the near ones.
        if mode == ViewMode::Projection {
            assert_eq!(drawn, n, "{what}: {drawn} of {n} labels drawn");
        } else {
            assert!(drawn >= 3, "{what}: only {drawn} labels drawn");
        }
    }
}

#[test]
fn crowded_labels_do_not_overlap_and_stay_inside() {
    let region = crowded_region();
    let n = region.poses.len();
    for mode in [ViewMode::Projection, ViewMode::Slice, ViewMode::ThreeD] {
        let what = format!("crowded ({n} poses), {mode:?}");
        let drawn = check(region.clone(), vec![45.0, 45.0, 60.0], mode, &what);
        assert!(drawn >= 5, "{what}: only {drawn} labels drawn");
        eprintln!("{what}: {drawn} of {n} labels placed");
    }
}
