//! The live link: a save of the sculpt file by another application becomes the pose's corrective as
//! one undoable step; a file half written is never applied, and one that stops matching the mesh is
//! reported naming the file.

use crate::sculpt::demo_on_disk;
use crate::support::settle;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::Vec3;
use posespace::mesh::{MeshAsset, deform, posed_file_meshes};
use posespace::rig::PoseDriver;
use posespace::rig::sculpt::pose_values;
use posespace::ui::EditorApp;
use posespace::ui::live_link::{GIVE_UP_AFTER, LinkUpdate, LiveLink};
use posespace::ui::sculpt_pose::sculpt_file;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// `obj` with every 7th vertex moved by a smooth field of up to 1 cm; returns the text and the
/// positions it holds.
fn sculpted(obj: &str) -> (String, Vec<Vec3>) {
    let mut out = String::new();
    let mut positions = Vec::new();
    for line in obj.lines() {
        if let Some(rest) = line.strip_prefix("v ") {
            let c: Vec<f32> = rest
                .split_whitespace()
                .map(|w| w.parse().unwrap())
                .collect();
            let i = positions.len();
            let mut p = Vec3::new(c[0], c[1], c[2]);
            if i % 7 == 0 {
                let t = i as f32 * 0.01;
                p += 0.01 * Vec3::new(t.sin(), t.cos(), 0.5);
            }
            out.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
            positions.push(p);
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    (out, positions)
}

/// Saves `text` as a sculpting application that writes to a new file and renames it does.
fn save_by_rename(path: &Path, text: &str) {
    let temp = path.with_extension("obj.tmp");
    std::fs::write(&temp, text).unwrap();
    std::fs::rename(&temp, path).unwrap();
}

/// The mesh as posed at pose `pose` of region 0, in the OBJ's order.
fn posed_at(app: &EditorApp, asset: &MeshAsset, pose: usize) -> Vec<Vec3> {
    let project = &app.doc.project;
    let mut driver = PoseDriver::new(project, asset).unwrap();
    let (scene, _) = driver.pose(project, asset, &pose_values(project, 0, pose));
    posed_file_meshes(asset, &deform(asset, &scene))
        .into_iter()
        .flat_map(|m| m.positions)
        .collect()
}

fn max_distance(a: &[Vec3], b: &[Vec3]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| x.distance(*y))
        .fold(0.0, f32::max)
}

/// Steps the editor until `done` holds (at most 10 s; the link reads a save within a second).
fn step_until(
    harness: &mut Harness<'static, EditorApp>,
    done: impl Fn(&EditorApp) -> bool,
) -> Duration {
    let started = Instant::now();
    while !done(harness.state()) {
        assert!(
            started.elapsed() < Duration::from_secs(10),
            "the live link did not deliver: {:?}",
            harness.state().live_link
        );
        harness.run_steps(1);
        std::thread::sleep(Duration::from_millis(20));
    }
    started.elapsed()
}

#[test]
fn a_save_of_the_sculpt_file_becomes_the_corrective_as_one_undoable_step() {
    let (_dir, path, mut harness) = demo_on_disk();
    let pose = 1;
    let name = harness.state().doc.project.regions[0].poses[pose]
        .name
        .clone();
    harness.state_mut().doc.selected_pose = Some(pose);
    settle(&mut harness);
    harness.get_by_label("Sculpt…").click();
    settle(&mut harness);
    let link = harness
        .state()
        .live_link
        .as_ref()
        .expect("the live link is on");
    assert_eq!(
        (link.region.as_str(), link.pose.as_str()),
        ("arm", name.as_str())
    );
    let obj = sculpt_file(&path, "arm", &name);
    assert_eq!(link.file, obj);
    harness.get_by_label("Live link");
    let before_asset = harness.state().doc.asset().clone();
    let before_project = harness.state().doc.project.clone();
    let undo_before = harness.state().doc.history.undo_label().map(str::to_owned);

    let (text, sculpt) = sculpted(&std::fs::read_to_string(&obj).unwrap());
    save_by_rename(&obj, &text);
    let label = format!("sculpt arm/{name}");
    let took = step_until(&mut harness, |app| {
        app.doc.history.undo_label() == Some(label.as_str())
    });
    eprintln!("live link: the save was applied after {took:?}");
    let app = harness.state();
    assert!(
        !app.doc.project.sculpted.is_empty(),
        "the shape is the project's own"
    );
    let size = posespace::mesh::Aabb::from_points(sculpt.iter().copied())
        .unwrap()
        .size()
        .length();
    let error = max_distance(&posed_at(app, app.doc.asset(), pose), &sculpt);
    assert!(
        error <= 1e-5 * size,
        "posed mesh {error} from the sculpt (size {size})"
    );
    assert!(
        max_distance(&posed_at(app, &before_asset, pose), &sculpt) > 0.005,
        "the sculpt moved vertices by up to 1 cm"
    );
    let note = app.live_link.as_ref().unwrap().last.clone().unwrap().1;
    assert!(
        note.as_ref().is_ok_and(|n| n.contains("vertices sculpted")),
        "{note:?}"
    );

    // One undo gives back the project and the mesh as they were; redo brings the sculpt back.
    harness.state_mut().doc.undo();
    harness.run_steps(2);
    let app = harness.state();
    assert_eq!(app.doc.project, before_project);
    assert!(
        app.doc.asset().meshes == before_asset.meshes,
        "undo restores the mesh"
    );
    assert_eq!(app.doc.history.undo_label().map(str::to_owned), undo_before);
    harness.state_mut().doc.redo();
    harness.run_steps(2);
    let app = harness.state();
    let error = max_distance(&posed_at(app, app.doc.asset(), pose), &sculpt);
    assert!(error <= 1e-5 * size, "after redo: {error}");

    // Saved, the shape is in the project's sidecar and loads back as the editor had it.
    assert!(harness.state_mut().save_to(&path));
    let loaded = posespace::rig::load_project(&path).unwrap();
    assert!(path.with_file_name("arm.shapes.glb").is_file());
    let app = harness.state();
    assert_eq!(loaded.project.sculpted, app.doc.project.sculpted);
    assert!(
        loaded.asset.meshes == app.doc.asset().meshes,
        "reloaded mesh differs"
    );

    // A save that no longer matches the mesh is reported, naming the file; the project stays.
    let project = app.doc.project.clone();
    let half: String = text.lines().take(1500).map(|l| format!("{l}\n")).collect();
    save_by_rename(&obj, &half);
    step_until(&mut harness, |app| {
        app.live_link
            .as_ref()
            .and_then(|l| l.last.as_ref())
            .is_some_and(|(_, outcome)| outcome.is_err())
    });
    let app = harness.state();
    assert_eq!(app.doc.project, project, "a broken save changes nothing");
    assert!(
        app.views
            .messages
            .iter()
            .any(|m| m.error && m.text.contains(&obj.display().to_string())),
        "{:?}",
        app.views.messages
    );

    // Stop: the file is no longer watched.
    harness.get_by_label("Stop").click();
    harness.run_steps(2);
    assert!(harness.state().live_link.is_none());
}

/// The demo's posed OBJ and a link on it, outside the editor.
fn linked_file() -> (tempfile::TempDir, std::path::PathBuf, LiveLink, String) {
    let loaded = posespace::demo::demo_project().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("arm.arm.pose.obj");
    let posed = posed_file_meshes(
        &loaded.asset,
        &deform(
            &loaded.asset,
            &posespace::mesh::ScenePose::rest(&loaded.asset),
        ),
    );
    let text = posespace::mesh::obj::write_obj(&posed);
    std::fs::write(&obj, &text).unwrap();
    let link = LiveLink::start("arm", "pose", &obj, Arc::new(loaded.asset), || {}).unwrap();
    (dir, obj, link, text)
}

#[test]
fn a_file_written_slowly_in_place_is_read_once_complete_never_half() {
    let (_dir, obj, mut link, text) = linked_file();
    let (full, sculpt) = sculpted(&text);
    // In place, in pieces, with pauses longer than the settle time between them.
    let mut file = std::fs::File::create(&obj).unwrap();
    let bytes = full.as_bytes();
    // Cuts inside the `v` lines (mid-line, then fewer vertices than the mesh), after them, at the end.
    let cuts = [0.07, 0.2, 0.6, 0.9, 1.0].map(|f: f64| (f * bytes.len() as f64) as usize);
    let mut from = 0;
    for cut in cuts {
        file.write_all(&bytes[from..cut]).unwrap();
        file.flush().unwrap();
        from = cut;
        std::thread::sleep(Duration::from_millis(300));
    }
    drop(file);
    let update = link.wait(Duration::from_secs(10)).expect("an update");
    assert_eq!(
        update,
        LinkUpdate::Sculpt(sculpt),
        "only the complete file is applied"
    );
    assert_eq!(
        link.wait(GIVE_UP_AFTER + Duration::from_secs(1)),
        None,
        "and once"
    );
}

#[test]
fn a_file_left_broken_is_reported_then_a_good_save_is_read_again() {
    let (_dir, obj, mut link, text) = linked_file();
    // Cut inside the `v` lines: fewer vertices than the mesh, and a last line cut in the middle.
    save_by_rename(&obj, &text[..text.len() / 8]);
    let started = Instant::now();
    match link.wait(Duration::from_secs(10)) {
        Some(LinkUpdate::Failed(why)) => {
            // The file and the place: the line cut in the middle.
            assert!(why.starts_with(&format!("{}:", obj.display())), "{why}");
            assert!(why.contains("a vertex needs 3 coordinates"), "{why}");
        }
        other => panic!("expected a failure, got {other:?}"),
    }
    assert!(
        started.elapsed() >= GIVE_UP_AFTER,
        "a failing file is retried before it is reported"
    );
    let (full, sculpt) = sculpted(&text);
    save_by_rename(&obj, &full);
    assert_eq!(
        link.wait(Duration::from_secs(10)),
        Some(LinkUpdate::Sculpt(sculpt))
    );
}
