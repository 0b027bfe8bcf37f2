//! `posespace_setup.py` on its own (python3, no Blender) against the engine: the weights of
//! `tests/io/export_runtime.rs`'s regions (the demo, flat and co-spherical regions, a tilted plane,
//! segments, a single pose, every extrapolation rule) to 1e-12, and posespace's channel conventions
//! both ways (every Euler order, hinges past 90°, swing-twist).

use super::support::{program, run, scratch, scripts};
use posespace::demo::demo_project;
use posespace::interp::SplitMix64;
use posespace::rig::{
    Channel, Dof, ExtrapolationSetting, Pose, Project, Region, RegionSettings, RegionSpace,
    RotationOrder, channel_from_rotation, export::region_shapes, export_region,
    rotation_from_channels,
};
use serde_json::{Value, json};
use std::process::Command;

fn dof(name: &str, channel: Channel, min: f64, max: f64) -> Dof {
    Dof {
        name: name.into(),
        joint: format!("j_{name}"),
        channel,
        rotation_order: RotationOrder::default(),
        min,
        max,
        default: 0.0,
    }
}

fn pose(name: &str, values: &[f64], shape: bool) -> Pose {
    Pose {
        name: name.into(),
        values: values.to_vec(),
        shape: shape.then(|| format!("m/{name}")),
        enabled: true,
    }
}

fn project_of(dofs: Vec<Dof>, poses: Vec<Pose>, extrapolation: ExtrapolationSetting) -> Project {
    Project {
        mesh: "m.glb".into(),
        regions: vec![Region {
            name: "r".into(),
            dofs,
            poses,
            settings: RegionSettings {
                ranges: None,
                extrapolation,
                rest_pose: Some("rest".into()),
            },
        }],
        sculpted: Default::default(),
    }
}

/// The regions of `tests/io/export_runtime.rs`.
fn cases() -> Vec<(&'static str, Project)> {
    let demo = demo_project().unwrap().project;
    let mut demo_fade = demo.clone();
    demo_fade.regions[0].settings.extrapolation = ExtrapolationSetting::Fade { radius: 0.3 };
    let mut demo_disabled = demo.clone();
    demo_disabled.regions[0].poses[2].enabled = false;
    let square_dofs = vec![
        dof("a", Channel::RotateX, 0.0, 90.0),
        dof("b", Channel::RotateY, 0.0, 90.0),
        dof("c", Channel::RotateZ, -45.0, 45.0),
    ];
    let square = vec![
        pose("rest", &[45.0, -30.0, 10.0], false),
        pose("p00", &[10.0, 10.0, 10.0], true),
        pose("p10", &[80.0, 10.0, 10.0], true),
        pose("p01", &[10.0, 80.0, 10.0], true),
        pose("p11", &[80.0, 80.0, 10.0], true),
    ];
    let tilted_dofs = vec![
        dof("a", Channel::RotateX, 0.0, 90.0),
        dof("b", Channel::RotateY, 0.0, 90.0),
        dof("c", Channel::RotateZ, 0.0, 90.0),
    ];
    let tilted = vec![
        pose("rest", &[0.0, 0.0, 0.0], false),
        pose("x", &[90.0, 0.0, 90.0], true),
        pose("y", &[0.0, 90.0, 0.0], true),
        pose("xy", &[90.0, 90.0, 90.0], true),
        pose("half", &[45.0, 120.0, 45.0], true),
    ];
    let ball_dofs = vec![
        dof("a", Channel::SwingY, -90.0, 90.0),
        dof("b", Channel::SwingZ, -90.0, 90.0),
        dof("c", Channel::TwistX, -90.0, 90.0),
    ];
    let mut octahedron = vec![pose("rest", &[0.0, 0.0, 0.0], false)];
    for (i, axis) in ["a", "b", "c"].iter().enumerate() {
        for (sign, tag) in [(1.0, "p"), (-1.0, "m")] {
            let mut v = [0.0; 3];
            v[i] = 90.0 * sign;
            octahedron.push(pose(&format!("{axis}{tag}"), &v, true));
        }
    }
    octahedron.push(pose("ab", &[60.0, 60.0, 0.0], true));
    octahedron.push(pose("bc", &[0.0, -60.0, 60.0], true));
    let pair_dofs = vec![
        dof("a", Channel::RotateX, 0.0, 90.0),
        dof("b", Channel::RotateY, 0.0, 90.0),
    ];
    let segment = vec![
        pose("rest", &[0.0, 0.0], false),
        pose("far", &[90.0, 45.0], true),
    ];
    let single = vec![pose("rest", &[30.0, 30.0], false)];
    vec![
        ("demo", demo),
        ("demo fade", demo_fade),
        ("demo, a pose disabled", demo_disabled),
        (
            "flat square",
            project_of(
                square_dofs.clone(),
                square.clone(),
                ExtrapolationSetting::Clamp,
            ),
        ),
        (
            "flat square fade",
            project_of(
                square_dofs,
                square,
                ExtrapolationSetting::Fade { radius: 0.25 },
            ),
        ),
        (
            "tilted plane",
            project_of(
                tilted_dofs,
                tilted,
                ExtrapolationSetting::Fade { radius: 0.5 },
            ),
        ),
        (
            "radial octahedron",
            project_of(ball_dofs, octahedron, ExtrapolationSetting::Radial),
        ),
        (
            "segment",
            project_of(
                pair_dofs.clone(),
                segment.clone(),
                ExtrapolationSetting::Clamp,
            ),
        ),
        (
            "segment fade",
            project_of(
                pair_dofs.clone(),
                segment,
                ExtrapolationSetting::Fade { radius: 0.2 },
            ),
        ),
        (
            "single pose",
            project_of(
                pair_dofs,
                single,
                ExtrapolationSetting::Fade { radius: 0.2 },
            ),
        ),
    ]
}

/// The samples, then `count` random poses over the DOF box and half its width beyond each side.
fn query_poses(region: &Region, count: usize, rng: &mut SplitMix64) -> Vec<Vec<f64>> {
    let mut poses: Vec<Vec<f64>> = region
        .poses
        .iter()
        .filter(|p| p.enabled)
        .map(|p| p.values.clone())
        .collect();
    for _ in 0..count {
        poses.push(
            region
                .dofs
                .iter()
                .map(|d| d.min + (d.max - d.min) * (2.0 * rng.uniform() - 0.5))
                .collect(),
        );
    }
    poses
}

fn engine_weights(space: &RegionSpace, shapes: usize, pose: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; shapes];
    for &(sample, w) in space.space.weights(pose).entries() {
        if let Some(c) = space.sample_shape[sample] {
            out[c] += w;
        }
    }
    out
}

const ORDERS: [RotationOrder; 6] = [
    RotationOrder::Xyz,
    RotationOrder::Xzy,
    RotationOrder::Yxz,
    RotationOrder::Yzx,
    RotationOrder::Zxy,
    RotationOrder::Zyx,
];

fn order_name(order: RotationOrder) -> String {
    serde_json::to_value(order)
        .unwrap()
        .as_str()
        .unwrap()
        .to_owned()
}

/// Random joint rotations (Euler ones in every order with the middle angle up to 160°, swing-twist
/// ones) as `(channel values, order)`.
fn rotations(rng: &mut SplitMix64) -> Vec<(Vec<(Channel, f64)>, RotationOrder)> {
    let mut out = Vec::new();
    let mut angle = |range: f64| range * (2.0 * rng.uniform() - 1.0);
    for order in ORDERS {
        for _ in 0..40 {
            let mut values = vec![
                (Channel::RotateX, angle(70.0)),
                (Channel::RotateY, angle(70.0)),
                (Channel::RotateZ, angle(70.0)),
            ];
            // A hinge past 90° about the middle axis.
            let middle = ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx"]
                .iter()
                .position(|&o| o == order_name(order))
                .map(|i| [1, 2, 0, 2, 0, 1][i])
                .unwrap();
            values[middle].1 = angle(160.0);
            values[(middle + 1) % 3].1 *= 0.2;
            values[(middle + 2) % 3].1 *= 0.2;
            out.push((values, order));
        }
    }
    for _ in 0..60 {
        let values = vec![
            (Channel::SwingY, angle(100.0)),
            (Channel::SwingZ, angle(100.0)),
            (Channel::TwistX, angle(170.0)),
        ];
        out.push((values, RotationOrder::Xyz));
    }
    out
}

#[test]
fn the_standalone_evaluator_gives_the_engines_weights_and_channels() {
    let Some(python) = program("POSESPACE_PYTHON", "python3") else {
        return;
    };
    let dir = scratch("evaluator");
    let mut rng = SplitMix64::new(20_261_217);
    let mut expected = Vec::new();
    let mut spec_cases = Vec::new();
    for (name, project) in cases() {
        let region = &project.regions[0];
        let shapes = region_shapes(region);
        let space = RegionSpace::build(region, &shapes).unwrap();
        let poses = query_poses(region, 300, &mut rng);
        let want: Vec<Vec<f64>> = poses
            .iter()
            .map(|p| engine_weights(&space, shapes.len(), p))
            .collect();
        spec_cases.push(json!({
            "setup": export_region(&project, 0).unwrap().to_json(),
            "poses": poses,
        }));
        expected.push((name, shapes, want));
    }
    let rotations = rotations(&mut rng);
    let mut channels = Vec::new();
    let mut compose = Vec::new();
    for (values, order) in &rotations {
        let q = rotation_from_channels(values, *order);
        let mut by_channel = serde_json::Map::new();
        for (channel, v) in values {
            by_channel.insert(channel.name().to_owned(), json!(v));
        }
        compose.push(json!({ "values": by_channel, "order": order_name(*order) }));
        for (channel, _) in values {
            channels.push(json!({
                "q": [q.w, q.x, q.y, q.z],
                "channel": channel.name(),
                "order": order_name(*order),
            }));
        }
    }
    let demo_json = export_region(&demo_project().unwrap().project, 0)
        .unwrap()
        .to_json();
    let bad = bad_setups(&demo_json);
    let spec = json!({
        "cases": spec_cases,
        "channels": channels,
        "compose": compose,
        "bad": bad.iter().map(|b| b.0.clone()).collect::<Vec<_>>(),
    });
    std::fs::write(dir.join("cases.json"), spec.to_string()).unwrap();
    run(Command::new(&python)
        .arg(scripts().join("evaluate_cases.py"))
        .arg(super::support::repo().join("integrations/blender/posespace"))
        .arg(dir.join("cases.json"))
        .arg(dir.join("out.json")));
    let out: Value = serde_json::from_slice(&std::fs::read(dir.join("out.json")).unwrap()).unwrap();

    for ((name, shapes, want), got) in expected.iter().zip(out["cases"].as_array().unwrap()) {
        let got_shapes: Vec<String> = serde_json::from_value(got["shapes"].clone()).unwrap();
        assert_eq!(&got_shapes, shapes, "{name}: the shape columns");
        let got: Vec<Vec<f64>> = serde_json::from_value(got["weights"].clone()).unwrap();
        assert_eq!(got.len(), want.len());
        let mut worst = 0.0f64;
        for (p, (g, w)) in got.iter().zip(want).enumerate() {
            assert_eq!(g.len(), w.len());
            for (c, (a, b)) in g.iter().zip(w).enumerate() {
                worst = worst.max((a - b).abs());
                assert!(
                    (a - b).abs() <= 1e-12,
                    "{name}: pose {p}, shape {}: python {a}, engine {b}",
                    shapes[c]
                );
            }
        }
        eprintln!("{name}: {} poses, worst difference {worst:e}", got.len());
    }

    // Channels read off posespace's rotations: glam works in f32, so agreement is to ~1e-3°.
    let got: Vec<f64> = serde_json::from_value(out["channels"].clone()).unwrap();
    let mut worst = 0.0f64;
    let mut i = 0;
    for (values, order) in &rotations {
        let q = rotation_from_channels(values, *order);
        for &(channel, set) in values {
            let rust = channel_from_rotation(q, channel, *order);
            let python = got[i];
            i += 1;
            worst = worst.max((rust - python).abs());
            assert!(
                (rust - python).abs() < 2e-3,
                "{order:?} {channel:?} set to {set}: posespace reads {rust}, python {python}"
            );
            assert!(
                (python - set).abs() < 2e-3,
                "{order:?} {channel:?}: set {set}, python reads {python}"
            );
        }
    }
    eprintln!("channels: worst difference {worst:e} degrees");
    let got: Vec<[f64; 4]> = serde_json::from_value(out["compose"].clone()).unwrap();
    for ((values, order), p) in rotations.iter().zip(&got) {
        let q = rotation_from_channels(values, *order);
        let dot = f64::from(q.w) * p[0]
            + f64::from(q.x) * p[1]
            + f64::from(q.y) * p[2]
            + f64::from(q.z) * p[3];
        assert!(
            dot.abs() > 1.0 - 1e-6,
            "{order:?} {values:?}: posespace {q:?}, python {p:?}"
        );
    }
    let refusals: Vec<Option<String>> = serde_json::from_value(out["refusals"].clone()).unwrap();
    assert_eq!(refusals.len(), bad.len());
    for ((_, needle), message) in bad.iter().zip(&refusals) {
        let message = message.as_deref().unwrap_or("accepted");
        assert!(
            message.starts_with("bad.json") && message.contains(needle),
            "{message} names {needle}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Broken variants of a setup's JSON text, each with what its refusal must name.
fn bad_setups(json: &str) -> Vec<(String, &'static str)> {
    let value: Value = serde_json::from_str(json).unwrap();
    let with = |path: &[&str], index: Option<usize>, new: Value| {
        let mut v = value.clone();
        let mut at = &mut v;
        for key in path {
            at = &mut at[*key];
        }
        match index {
            Some(i) => at[i] = new,
            None => *at = new,
        }
        v.to_string()
    };
    let vertices = value["vertices"].as_array().unwrap().len();
    vec![
        (json[..json.len() / 2].to_owned(), "not valid JSON"),
        (with(&["version"], None, json!(2)), "version: is 2, newer"),
        (
            with(&["format"], None, json!("posespace-project")),
            "format: is 'posespace-project'",
        ),
        (
            with(&["simplices"], Some(0), json!([0, 1, 2, vertices])),
            "simplices[0][3]: is not an index below",
        ),
        (
            with(&["simplices"], Some(0), json!([0, 1])),
            "simplices[0]: has 2 indices, expected 4",
        ),
        (
            with(&["working_frame", "origin"], None, json!([0.5, 0.5])),
            "working_frame.origin: has 2 numbers, expected 3",
        ),
        (
            with(&["working_frame", "origin"], Some(0), json!("NAN")).replace("\"NAN\"", "NaN"),
            "working_frame.origin[0]: is not a finite number",
        ),
        (
            with(&["dofs"], Some(1), json!({"name": "x"})),
            "dofs[1].channel: is missing",
        ),
        (
            with(&["extrapolation", "mode"], None, json!("wrap")),
            "extrapolation.mode: unknown mode 'wrap'",
        ),
        ("[]".to_owned(), "holds no setup"),
    ]
}
