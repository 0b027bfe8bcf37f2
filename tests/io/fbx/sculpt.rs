//! Sculpting an FBX rig the way a Maya or Blender user does: `posespace posed` writes the pose as the
//! application writes OBJ (control points in FBX order, the file's polygons, its units), the sculpt
//! is edited in that layout, and `posespace sculpt` brings it back: posed again, the mesh lands on
//! the sculpt.

use std::path::Path;
use std::process::Command;

use posespace::mesh::obj::read_obj;

use super::support::shared;

fn posespace(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_posespace"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_control_point_sculpt_of_an_fbx_rig_round_trips() {
    let Some(fbx) = shared("blender_279_sausage_7400_binary.fbx") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let project = dir.path().join("sausage.json");
    let text = serde_json::json!({
        "format": "posespace-project",
        "version": 2,
        "mesh": fbx.display().to_string(),
        "regions": [{
            "name": "spine",
            "dofs": [{"name": "bend", "joint": "Middle", "channel": "rotate_x",
                      "min": 0.0, "max": 90.0, "default": 0.0}],
            "poses": [{"name": "rest", "values": [0.0]}, {"name": "bent", "values": [60.0]}]
        }]
    });
    std::fs::write(&project, serde_json::to_string_pretty(&text).unwrap()).unwrap();
    let p = |path: &Path| path.to_str().unwrap().to_owned();
    let posed = dir.path().join("posed.obj");
    ok(&posespace(&[
        "posed",
        &p(&project),
        "--pose",
        "spine/bend=60",
        "--out",
        &p(&posed),
    ]));
    let written = std::fs::read_to_string(&posed).unwrap();
    let data = read_obj(&posed).unwrap();
    assert_eq!(
        data.positions.len(),
        290,
        "the FBX control points, not the split vertices"
    );
    assert_eq!(data.faces.len(), 288, "the FBX polygons");

    // Sculpt: push every third point out along +Y by 2 % of the mesh's size, keeping the layout.
    let (lo, hi) = data.positions.iter().fold(
        (glam::Vec3::splat(f32::MAX), glam::Vec3::splat(f32::MIN)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let size = (hi - lo).length();
    let mut sculpt = data.positions.clone();
    let mut k = 0;
    let mut lines = Vec::new();
    for line in written.lines() {
        if line.starts_with("v ") {
            if k % 3 == 0 {
                sculpt[k].y += 0.02 * size;
            }
            let v = sculpt[k];
            lines.push(format!("v {} {} {}", v.x, v.y, v.z));
            k += 1;
        } else {
            lines.push(line.to_owned());
        }
    }
    let sculpt_path = dir.path().join("sculpt.obj");
    std::fs::write(&sculpt_path, lines.join("\n")).unwrap();
    ok(&posespace(&[
        "sculpt",
        &p(&project),
        "--pose",
        "spine/bent",
        "--mesh",
        &p(&sculpt_path),
    ]));

    let after = dir.path().join("after.obj");
    ok(&posespace(&[
        "posed",
        &p(&project),
        "--pose",
        "spine/bend=60",
        "--out",
        &p(&after),
    ]));
    let landed = read_obj(&after).unwrap().positions;
    let worst = landed
        .iter()
        .zip(&sculpt)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f32::max);
    eprintln!("FBX control-point sculpt: worst {worst:e} on a mesh of size {size}");
    assert!(worst <= 1e-5 * size, "{worst} > 1e-5 of {size}");

    // A sculpt whose polygons were changed is refused, naming the line.
    let broken = lines
        .iter()
        .map(|l| match l.strip_prefix("f ") {
            Some(rest) if rest.split_whitespace().count() > 3 => {
                let mut parts: Vec<&str> = rest.split_whitespace().collect();
                parts.swap(0, 1);
                format!("f {}", parts.join(" "))
            }
            _ => l.clone(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    let broken_path = dir.path().join("broken.obj");
    std::fs::write(&broken_path, broken).unwrap();
    let out = posespace(&[
        "sculpt",
        &p(&project),
        "--pose",
        "spine/bent",
        "--mesh",
        &p(&broken_path),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("broken.obj") && stderr.contains("polygon"),
        "{stderr}"
    );
}
