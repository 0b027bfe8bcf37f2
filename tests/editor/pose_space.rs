//! The pose-space view driven through egui_kittest: dragging the current pose moves the two axes' DOF
//! values (and only those), clicking a sample asks to go to its pose, the slice arrives from its
//! worker thread, the 3-D view orbits, and a 1-DOF region gets a strip.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use egui::{Pos2, Vec2};
use egui_kittest::Harness;
use posespace::demo::DEMO_PROJECT_JSON;
use posespace::interp::Locator;
use posespace::rig::{Channel, Dof, Pose, Region, RegionSpace, parse_project};
use posespace::ui::pose_space::{
    PoseSpaceAction, PoseSpaceInput, PoseSpaceView, ViewMode, pose_space_ui,
};
use std::path::Path;
use std::time::{Duration, Instant};

struct State {
    view: PoseSpaceView,
    region: Region,
    space: RegionSpace,
    shapes: Vec<String>,
    values: Vec<f64>,
    actions: Vec<PoseSpaceAction>,
}

impl State {
    fn new(region: Region, values: Vec<f64>) -> Self {
        let shapes: Vec<String> = region
            .poses
            .iter()
            .filter_map(|p| p.shape.clone())
            .collect();
        let space = RegionSpace::build(&region, &shapes).unwrap();
        Self {
            view: PoseSpaceView::default(),
            region,
            space,
            shapes,
            values,
            actions: Vec::new(),
        }
    }
}

fn demo_region() -> Region {
    let project = parse_project(Path::new("demo.json"), DEMO_PROJECT_JSON).unwrap();
    project.regions[0].clone()
}

fn harness(state: State) -> Harness<'static, State> {
    Harness::builder()
        .with_size(Vec2::new(520.0, 820.0))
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
                let action = pose_space_ui(ui, &mut s.view, &input, &mut s.values);
                if action != PoseSpaceAction::None {
                    s.actions.push(action);
                }
            },
            state,
        )
}

/// Presses at `from`, moves to `to` in a few steps and releases there.
fn drag(h: &mut Harness<'_, State>, from: Pos2, to: Pos2) {
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for i in 1..=4 {
        h.hover_at(from + (to - from) * (i as f32 / 4.0));
        h.step();
    }
    h.drop_at(to);
    settle(h);
}

fn click(h: &mut Harness<'_, State>, at: Pos2) {
    h.hover_at(at);
    h.step();
    h.drag_at(at);
    h.step();
    h.drop_at(at);
    settle(h);
}

/// Runs frames until the view's worker has nothing in flight and egui asks for no more repaints.
/// The worker's results arrive (and ask for a repaint) whenever its thread finishes, so a plain
/// `Harness::run` could see a repaint land after its step budget; a view still computing after a
/// minute fails the test, as it would never fall idle for a user either.
fn settle(h: &mut Harness<'_, State>) {
    let started = Instant::now();
    loop {
        if !h.state().view.is_computing() && h.try_run().is_ok() && !h.state().view.is_computing() {
            return;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "the pose-space view did not fall idle in 60 s"
        );
        std::thread::sleep(Duration::from_millis(10));
        h.step();
    }
}

/// Settles the view and checks that its worker's slice has arrived.
fn wait_for_slice(h: &mut Harness<'_, State>) {
    settle(h);
    assert!(
        h.state().view.last_slice_millis().is_some(),
        "no slice arrived"
    );
}

fn pose_index(region: &Region, name: &str) -> usize {
    region.poses.iter().position(|p| p.name == name).unwrap()
}

#[test]
fn dragging_the_pose_moves_the_two_axis_sliders_only() {
    let region = demo_region();
    let (rest, abduct, flex) = (
        pose_index(&region, "rest"),
        pose_index(&region, "abduct_90"),
        pose_index(&region, "flex_90"),
    );
    let mut h = harness(State::new(region, vec![30.0, 20.0, 60.0]));
    settle(&mut h);
    let view = &h.state().view;
    assert_eq!(
        view.axes[..2],
        [0, 1],
        "x: shoulder_abduct, y: shoulder_flex"
    );
    let marker = view.marker_position().expect("the pose marker is drawn");
    // Points per degree along each axis, from where the samples were drawn.
    let origin = view.sample_position(rest).unwrap();
    let x_scale = (view.sample_position(abduct).unwrap().x - origin.x) / 90.0;
    let y_scale = (origin.y - view.sample_position(flex).unwrap().y) / 90.0;
    assert!(x_scale > 0.5 && y_scale > 0.5, "{x_scale} {y_scale}");

    let delta = Vec2::new(40.0, -30.0); // right and up
    drag(&mut h, marker, marker + delta);
    let s = h.state();
    let expected = [30.0 + 40.0 / x_scale as f64, 20.0 + 30.0 / y_scale as f64];
    assert!(
        (s.values[0] - expected[0]).abs() < 0.5,
        "abduct {} != {}",
        s.values[0],
        expected[0]
    );
    assert!(
        (s.values[1] - expected[1]).abs() < 0.5,
        "flex {} != {}",
        s.values[1],
        expected[1]
    );
    assert_eq!(s.values[2], 60.0, "the held DOF does not move");
    assert!(s.actions.contains(&PoseSpaceAction::Moved));
    assert!(
        !s.actions
            .iter()
            .any(|a| matches!(a, PoseSpaceAction::GoToPose(_)))
    );
    // The marker followed.
    let moved = s.view.marker_position().unwrap();
    assert!((moved - (marker + delta)).length() < 1.0, "{moved:?}");
}

#[test]
fn dragging_clamps_to_the_dof_limits() {
    let mut h = harness(State::new(demo_region(), vec![80.0, 10.0, 0.0]));
    settle(&mut h);
    let marker = h.state().view.marker_position().unwrap();
    drag(&mut h, marker, marker + Vec2::new(400.0, 0.0));
    assert_eq!(h.state().values[0], 90.0);
    assert_eq!(h.state().values[1], 10.0);
}

#[test]
fn clicking_a_sample_goes_to_its_pose() {
    let region = demo_region();
    let target = pose_index(&region, "abduct_45_flex_45");
    let mut h = harness(State::new(region, vec![10.0, 60.0, 0.0]));
    settle(&mut h);
    let at = h.state().view.sample_position(target).unwrap();
    click(&mut h, at);
    let s = h.state();
    assert_eq!(s.actions, vec![PoseSpaceAction::GoToPose(target)]);
    assert_eq!(
        s.values,
        vec![10.0, 60.0, 0.0],
        "the editor applies the pose, not the view"
    );
}

#[test]
fn the_slice_arrives_from_its_worker_and_drags_like_the_projection() {
    let mut state = State::new(demo_region(), vec![30.0, 20.0, 60.0]);
    state.view.mode = ViewMode::Slice;
    let mut h = harness(state);
    settle(&mut h);
    wait_for_slice(&mut h);
    let marker = h.state().view.marker_position().unwrap();
    drag(&mut h, marker, marker + Vec2::new(-30.0, 0.0));
    let s = h.state();
    assert!(
        s.values[0] < 30.0 && s.values[1] == 20.0 && s.values[2] == 60.0,
        "{:?}",
        s.values
    );
}

#[test]
fn the_3d_view_orbits_and_clicks_go_to_poses() {
    let region = demo_region();
    let target = pose_index(&region, "abduct_90_elbow_145");
    let mut state = State::new(region, vec![30.0, 20.0, 60.0]);
    state.view.mode = ViewMode::ThreeD;
    let mut h = harness(state);
    settle(&mut h);
    let before = h.state().view.orbit;
    let at = h.state().view.sample_position(target).unwrap();
    click(&mut h, at);
    assert_eq!(h.state().actions, vec![PoseSpaceAction::GoToPose(target)]);
    let marker = h.state().view.marker_position().unwrap();
    drag(
        &mut h,
        marker + Vec2::new(25.0, 25.0),
        marker + Vec2::new(85.0, 45.0),
    );
    let s = h.state();
    assert_ne!(s.view.orbit, before, "dragging orbits");
    assert_eq!(
        s.values,
        vec![30.0, 20.0, 60.0],
        "dragging in 3-D moves no slider"
    );
}

#[test]
fn a_one_dof_region_gets_a_strip() {
    let dof = Dof {
        name: "knee_flex".into(),
        joint: "knee".into(),
        channel: Channel::RotateY,
        rotation_order: Default::default(),
        min: 0.0,
        max: 150.0,
        default: 0.0,
    };
    let pose = |name: &str, v: f64, shape: Option<&str>| Pose {
        name: name.into(),
        values: vec![v],
        shape: shape.map(Into::into),
        enabled: true,
    };
    let region = Region {
        name: "knee".into(),
        dofs: vec![dof],
        poses: vec![
            pose("rest", 0.0, None),
            pose("knee_70", 70.0, Some("leg/knee_70")),
            pose("knee_140", 140.0, Some("leg/knee_140")),
        ],
        settings: Default::default(),
    };
    let mut h = harness(State::new(region, vec![35.0]));
    settle(&mut h);
    let marker = h.state().view.marker_position().unwrap();
    drag(&mut h, marker, marker + Vec2::new(30.0, 20.0));
    let v = h.state().values[0];
    assert!(v > 35.0, "{v}");
    let at = h.state().view.sample_position(2).unwrap();
    click(&mut h, at);
    assert_eq!(
        h.state().actions.last(),
        Some(&PoseSpaceAction::GoToPose(2))
    );
}

#[test]
fn a_6d_region_works_in_every_mode() {
    // 60 poses of 6 DOFs, pseudo-random (xorshift), each with its own shape but the first.
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let dofs = (0..6)
        .map(|i| Dof {
            name: format!("dof_{i}"),
            joint: format!("joint_{}", i / 3),
            channel: [Channel::RotateX, Channel::RotateY, Channel::RotateZ][i % 3],
            rotation_order: Default::default(),
            min: 0.0,
            max: 90.0,
            default: 0.0,
        })
        .collect();
    let mut poses = vec![Pose {
        name: "rest".into(),
        values: vec![0.0; 6],
        shape: None,
        enabled: true,
    }];
    for i in 1..60 {
        poses.push(Pose {
            name: format!("pose_{i}"),
            values: (0..6).map(|_| 90.0 * next()).collect(),
            shape: Some(format!("body/shape_{i}")),
            enabled: true,
        });
    }
    let region = Region {
        name: "body".into(),
        dofs,
        poses,
        settings: Default::default(),
    };
    let start = vec![45.0, 40.0, 50.0, 45.0, 35.0, 45.0];
    let mut h = harness(State::new(region, start.clone()));
    for mode in [ViewMode::Projection, ViewMode::Slice, ViewMode::ThreeD] {
        h.state_mut().view.mode = mode;
        h.state_mut().view.axes = [1, 4, 2];
        settle(&mut h);
        assert!(h.state().view.marker_position().is_some(), "{mode:?}");
        assert!(h.state().view.sample_position(7).is_some(), "{mode:?}");
    }
    h.state_mut().view.mode = ViewMode::Slice;
    wait_for_slice(&mut h);
    let marker = h.state().view.marker_position().unwrap();
    drag(&mut h, marker, marker + Vec2::new(20.0, 20.0));
    let v = &h.state().values;
    assert!(v[1] > start[1] && v[4] < start[4], "x right, y down: {v:?}");
    for i in [0, 2, 3, 5] {
        assert_eq!(v[i], start[i], "held DOF {i} moved");
    }
}
