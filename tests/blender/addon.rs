//! Headless Blender with the add-on: it imports `assets/demo_arm.glb` with Blender's own glTF
//! importer, loads the setup `posespace export` wrote, plays 200 seeded random poses of the whole
//! DOF box back from keyframes, renders a few and sets some by hand. Its shape key values equal `posespace bake` of
//! the same poses, and Blender's evaluated mesh (its armature deformation and shape keys) equals
//! posespace's deformed mesh: the two agree on the joints' channels, Euler orders and swing-twist.

use super::support::{program, read_f32, repo, run, scratch, scripts};
use posespace::demo::{demo_project, random_poses};
use posespace::mesh::{MeshAsset, ScenePose, deform};
use posespace::rig::{
    Channel, Dof, ExtrapolationSetting, PoseDriver, Project, Region, RegionSettings, RotationOrder,
};
use serde_json::{Map, Value, json};
use std::path::Path;
use std::process::Command;

/// Random poses per case (one Blender run each).
const POSES: usize = 200;
/// Poses also set by hand (a bone edit, no animation).
const EDITS: usize = 5;
/// Frames rendered (Cycles, 4 x 4 pixels).
const RENDERS: usize = 3;

fn posespace() -> Command {
    Command::new(env!("CARGO_BIN_EXE_posespace"))
}

/// Every vertex of the deformed scene, parts in order.
fn positions(asset: &MeshAsset, pose: &ScenePose) -> Vec<[f32; 3]> {
    deform(asset, pose)
        .parts
        .iter()
        .flat_map(|p| p.positions.iter().map(|v| v.to_array()))
        .collect()
}

/// The bake CSV as (header shapes, rows of weights).
fn read_bake(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .skip(1)
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').skip(1).map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// What a case checked, for the caller's own assertions.
struct Outcome {
    result: Value,
    bake: Vec<Vec<f64>>,
}

/// Runs one case: `project` (written to a file unless `project_file` is given) with the demo mesh.
fn case(
    name: &str,
    project: &Project,
    project_file: Option<&Path>,
    bone_dir: &str,
    seed: u64,
) -> Option<Outcome> {
    let blender = program("POSESPACE_BLENDER", "blender")?;
    let dir = scratch(name);
    let project_path = match project_file {
        Some(path) => path.to_owned(),
        None => {
            let path = dir.join("rig.json");
            std::fs::write(&path, project.to_json()).unwrap();
            path
        }
    };
    let asset = demo_project().unwrap().asset;

    // The setup, as `posespace export` writes it (every region: an array).
    let setup = dir.join("setup.json");
    run(posespace()
        .arg("export")
        .arg(&project_path)
        .arg("--out")
        .arg(&setup));
    let setup_text = std::fs::read_to_string(&setup).unwrap();
    let bad = [
        (
            "newer.json",
            setup_text.replacen("\"version\": 1", "\"version\": 2", 1),
        ),
        (
            "bone.json",
            setup_text.replace("\"joint\": \"elbow\"", "\"joint\": \"elbo\""),
        ),
        (
            "shape.json",
            setup_text.replace("\"arm/elbow_90\"", "\"arm/elbow_91\""),
        ),
    ];
    for (file, text) in &bad {
        assert_ne!(text, &setup_text, "{file} differs from the setup");
        std::fs::write(dir.join(file), text).unwrap();
    }

    // The poses: per region, seeded draws over its DOF box.
    let per_region: Vec<Vec<Vec<f64>>> = project
        .regions
        .iter()
        .enumerate()
        .map(|(r, region)| random_poses(region, POSES, seed + r as u64))
        .collect();
    let values: Vec<Vec<Vec<f64>>> = (0..POSES)
        .map(|i| per_region.iter().map(|poses| poses[i].clone()).collect())
        .collect();

    // `posespace bake` of them.
    let mut csv = String::from("frame");
    for region in &project.regions {
        for dof in &region.dofs {
            csv.push_str(&format!(",{}/{}", region.name, dof.name));
        }
    }
    csv.push('\n');
    for (i, pose) in values.iter().enumerate() {
        csv.push_str(&i.to_string());
        for v in pose.iter().flatten() {
            csv.push_str(&format!(",{v}"));
        }
        csv.push('\n');
    }
    std::fs::write(dir.join("anim.csv"), csv).unwrap();
    run(posespace()
        .arg("bake")
        .arg(&project_path)
        .arg("--animation")
        .arg(dir.join("anim.csv"))
        .arg("--out")
        .arg(dir.join("bake.csv")));
    let (shapes, bake) = read_bake(&dir.join("bake.csv"));
    assert_eq!(bake.len(), POSES);

    // posespace's deformed mesh at each pose (the rig evaluation `render` uses).
    let mut driver = PoseDriver::new(project, &asset).unwrap();
    let rest = positions(&asset, &ScenePose::rest(&asset));
    let posed: Vec<Vec<[f32; 3]>> = values
        .iter()
        .map(|v| positions(&asset, &driver.pose(project, &asset, v).0))
        .collect();

    // The same poses as joint channels for the script (a channel read by several regions takes the
    // first region's value, as posespace poses it).
    let mut orders = Map::new();
    let script_poses: Vec<Value> = values
        .iter()
        .map(|pose| {
            let mut joints = Map::new();
            for (region, region_values) in project.regions.iter().zip(pose) {
                for (dof, v) in region.dofs.iter().zip(region_values) {
                    let order = serde_json::to_value(dof.rotation_order).unwrap();
                    orders.entry(dof.joint.clone()).or_insert(order);
                    let channels = joints
                        .entry(dof.joint.clone())
                        .or_insert_with(|| json!({}))
                        .as_object_mut()
                        .unwrap();
                    channels
                        .entry(dof.channel.name().to_owned())
                        .or_insert(json!(v));
                }
            }
            Value::Object(joints)
        })
        .collect();
    let spec = json!({ "orders": orders, "poses": script_poses, "shapes": shapes, "edits": EDITS, "renders": RENDERS });
    std::fs::write(dir.join("poses.json"), spec.to_string()).unwrap();

    let user_scripts = dir.join("user-scripts");
    std::fs::create_dir_all(&user_scripts).unwrap();
    let mut blender_run = Command::new(&blender);
    blender_run
        .env("BLENDER_USER_SCRIPTS", &user_scripts)
        .args([
            "-b",
            "--factory-startup",
            "--python-exit-code",
            "1",
            "--python",
        ])
        .arg(scripts().join("drive_poses.py"))
        .arg("--")
        .arg(repo().join("integrations/blender"))
        .arg(repo().join("assets/demo_arm.glb"))
        .arg(&setup)
        .arg(dir.join("poses.json"))
        .arg(&dir)
        .arg(bone_dir);
    for (file, _) in &bad {
        blender_run.arg(dir.join(file));
    }
    run(&mut blender_run);
    let result: Value =
        serde_json::from_slice(&std::fs::read(dir.join("result.json")).unwrap()).unwrap();

    // Shape key values, on playback, after bone edits and when rendering, against the bake.
    for (what, rows) in [("played", POSES), ("edited", EDITS), ("rendered", RENDERS)] {
        let got: Vec<Vec<f64>> = serde_json::from_value(result[what].clone()).unwrap();
        assert_eq!(got.len(), rows, "{name}: {what} rows");
        let mut worst = 0.0f64;
        for (i, (g, want)) in got.iter().zip(&bake).enumerate() {
            for (c, (a, b)) in g.iter().zip(want).enumerate() {
                worst = worst.max((a - b).abs());
                assert!(
                    (a - b).abs() <= 1e-6,
                    "{name}, {what} pose {i} {:?}, shape {}: Blender {a}, posespace bake {b}",
                    values[i],
                    shapes[c]
                );
            }
        }
        eprintln!("{name}: {what}: {rows} poses, worst shape key difference {worst:e}");
    }

    // Blender's evaluated mesh against posespace's, vertices matched by their rest positions.
    let blender_rest = read_f32(&dir.join("rest.f32"));
    let blender_posed = read_f32(&dir.join("posed.f32"));
    let n = blender_rest.len() / 3;
    assert_eq!(n, rest.len(), "{name}: Blender has every vertex");
    assert_eq!(blender_posed.len(), POSES * n * 3);
    let (lo, hi) = rest
        .iter()
        .fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1]), lo[2].min(p[2])],
                [hi[0].max(p[0]), hi[1].max(p[1]), hi[2].max(p[2])],
            )
        });
    let size = f64::from(
        ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2) + (hi[2] - lo[2]).powi(2)).sqrt(),
    );
    let distance = |a: [f32; 3], b: &[f32]| {
        f64::from(((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt())
    };
    let matched: Vec<usize> = (0..n)
        .map(|i| {
            let b = &blender_rest[3 * i..3 * i + 3];
            let (best, d) = rest
                .iter()
                .enumerate()
                .map(|(j, &p)| (j, distance(p, b)))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap();
            assert!(
                d <= 1e-5 * size,
                "{name}: Blender's rest vertex {i} is {d} from posespace's nearest"
            );
            best
        })
        .collect();
    let mut worst = 0.0f64;
    for (p, mesh) in posed.iter().enumerate() {
        for (i, &j) in matched.iter().enumerate() {
            let at = 3 * (p * n + i);
            let d = distance(mesh[j], &blender_posed[at..at + 3]);
            worst = worst.max(d);
            assert!(
                d <= 1e-4 * size,
                "{name}: pose {p} {:?}, vertex {i}: Blender and posespace {d} apart (size {size})",
                values[p]
            );
        }
    }
    eprintln!(
        "{name}: {POSES} poses x {n} vertices, worst distance {worst:e} = {:e} of the mesh size",
        worst / size
    );
    std::fs::remove_dir_all(&dir).unwrap();
    Some(Outcome { result, bake })
}

#[test]
fn blender_drives_the_demo_exactly_as_posespace_and_refuses_bad_setups() {
    let project = demo_project().unwrap().project;
    let file = repo().join("assets/demo_arm.project.json");
    let Some(outcome) = case("demo", &project, Some(&file), "TEMPERANCE", 20_261_217) else {
        return;
    };
    let result = &outcome.result;
    let refusals = result["refusals"].as_array().unwrap();
    assert_eq!(refusals.len(), 3);
    for (refusal, needle) in refusals.iter().zip([
        "newer than this evaluator's 1",
        "has no bone \"elbo\"",
        "\"arm/elbow_91\"",
    ]) {
        assert_eq!(refusal["result"], json!(["CANCELLED"]), "{refusal}");
        let message = refusal["message"].as_str().unwrap_or_default();
        assert!(message.contains(needle), "{message} names {needle}");
        assert!(!message.contains("Traceback"), "{message}");
    }
    assert_eq!(result["regions_after_refusals"], json!(0));
    assert_eq!(result["regions"], json!(["arm"]));
    // Saved and reopened, the scene drives its shape keys again.
    let reloaded: Vec<f64> = serde_json::from_value(result["reloaded"].clone()).unwrap();
    assert_eq!(reloaded.len(), outcome.bake[1].len());
    for (a, b) in reloaded.iter().zip(&outcome.bake[1]) {
        assert!((a - b).abs() <= 1e-6, "reloaded {a}, bake {b}");
    }
    // Switched off, the region's shapes are 0 whatever the bones do.
    let disabled: Vec<f64> = serde_json::from_value(result["disabled"].clone()).unwrap();
    assert_eq!(disabled.len(), outcome.bake[0].len());
    assert!(disabled.iter().all(|&w| w == 0.0), "{disabled:?}");
    assert!(
        outcome.bake[0].iter().any(|&w| w > 0.1),
        "pose 0 turns a shape on"
    );
    // The panel lists the region, its switch and its live weights (the last edit's).
    let panel: Vec<String> = serde_json::from_value(result["panel"].clone()).unwrap();
    assert!(panel.contains(&"[x] arm".to_owned()), "{panel:?}");
    let at = panel.iter().position(|l| l == "arm/elbow_90").unwrap();
    let shown = format!("{:.3}", outcome.bake[EDITS - 1][0]);
    assert_eq!(panel[at + 1], shown, "{panel:?}");
    let panel: Vec<f64> = serde_json::from_value(result["panel_weights"]["arm"].clone()).unwrap();
    for (a, b) in panel.iter().zip(&outcome.bake[EDITS - 1]) {
        assert!((a - b).abs() <= 1e-6, "panel {a}, bake {b}");
    }
}

fn dof(name: &str, joint: &str, channel: Channel, order: RotationOrder, range: [f64; 2]) -> Dof {
    Dof {
        name: name.into(),
        joint: joint.into(),
        channel,
        rotation_order: order,
        min: range[0],
        max: range[1],
        default: 0.0,
    }
}

fn region(name: &str, dofs: Vec<Dof>, poses: &[(&str, [f64; 3], Option<&str>)]) -> Region {
    Region {
        name: name.into(),
        dofs,
        poses: poses
            .iter()
            .map(|(n, v, s)| posespace::rig::Pose {
                name: (*n).into(),
                values: v.to_vec(),
                shape: s.map(|s| format!("arm/{s}")),
                enabled: true,
            })
            .collect(),
        settings: RegionSettings {
            ranges: None,
            extrapolation: ExtrapolationSetting::Fade { radius: 0.3 },
            rest_pose: Some("rest".into()),
        },
    }
}

#[test]
fn blender_agrees_on_swing_twist_and_a_zyx_euler_order() {
    use Channel::{RotateX, RotateY, RotateZ, SwingY, SwingZ, TwistX};
    use RotationOrder::{Xyz, Zyx};
    // A ball shoulder with all three swing-twist channels; an elbow with three Euler channels in
    // the order Z, then Y, then X, bent past 90° about its middle axis.
    let shoulder = region(
        "shoulder",
        vec![
            dof("flex", "shoulder", SwingY, Xyz, [0.0, 90.0]),
            dof("abduct", "shoulder", SwingZ, Xyz, [0.0, 90.0]),
            dof("twist", "shoulder", TwistX, Xyz, [-60.0, 60.0]),
        ],
        &[
            ("rest", [0.0, 0.0, 0.0], None),
            ("flex_90", [90.0, 0.0, 0.0], Some("flex_90")),
            ("abduct_90", [0.0, 90.0, 0.0], Some("abduct_90")),
            ("diagonal", [45.0, 45.0, 0.0], Some("abduct_45_flex_45")),
            ("twist_in", [0.0, 0.0, 60.0], Some("abduct_90_elbow_90")),
            ("twist_out", [0.0, 0.0, -60.0], Some("flex_90_elbow_145")),
        ],
    );
    let elbow = region(
        "elbow",
        vec![
            dof("flex", "elbow", RotateY, Zyx, [0.0, 145.0]),
            dof("yaw", "elbow", RotateZ, Zyx, [-30.0, 30.0]),
            dof("roll", "elbow", RotateX, Zyx, [-40.0, 40.0]),
        ],
        &[
            ("rest", [0.0, 0.0, 0.0], None),
            ("bent", [90.0, 0.0, 0.0], Some("elbow_90")),
            ("full", [145.0, 0.0, 0.0], Some("elbow_145")),
            ("yaw", [0.0, 30.0, 0.0], Some("abduct_90_elbow_145")),
            ("roll", [0.0, 0.0, 40.0], Some("flex_90_elbow_90")),
            ("bent_roll", [90.0, 0.0, -40.0], Some("elbow_90")),
        ],
    );
    let project = Project {
        mesh: repo().join("assets/demo_arm.glb").display().to_string(),
        regions: vec![shoulder, elbow],
        sculpted: Default::default(),
    };
    let Some(outcome) = case("conventions", &project, None, "BLENDER", 77) else {
        return;
    };
    assert_eq!(outcome.result["regions"], json!(["shoulder", "elbow"]));
}
