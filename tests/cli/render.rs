//! `posespace render` end to end on the software GPU: a PNG a person can judge, and clear errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]

use crate::cli_support;

fn render(args: &[&str]) -> std::process::Output {
    cli_support::posespace("render", args)
}

fn has_adapter() -> bool {
    match posespace::gpu::GpuContext::new_headless() {
        Ok(_) => true,
        Err(e) => {
            assert!(
                std::env::var("CI").is_err(),
                "CI must have a (software) GPU adapter: {e}"
            );
            eprintln!("skipping: no GPU adapter ({e})");
            false
        }
    }
}

#[test]
fn renders_the_demo_at_a_pose_and_the_pose_shows() {
    if !has_adapter() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rest = dir.path().join("rest.png");
    let bent = dir.path().join("bent.png");
    let out = render(&["--size", "320x200", "--out", rest.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = render(&[
        "--size",
        "320x200",
        "--pose",
        "arm/elbow_flex=120",
        "--out",
        bent.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let a = image::open(&rest).unwrap().to_rgba8();
    let b = image::open(&bent).unwrap().to_rgba8();
    assert_eq!(a.dimensions(), (320, 200));
    let background = *a.get_pixel(0, 0);
    let covered = a.pixels().filter(|p| **p != background).count();
    assert!(
        covered > 2000,
        "the arm covers part of the frame ({covered} pixels)"
    );
    let changed = a.pixels().zip(b.pixels()).filter(|(x, y)| x != y).count();
    assert!(
        changed > 500,
        "bending the elbow changes the image ({changed} pixels)"
    );
}

#[test]
fn bad_poses_and_sizes_are_input_errors() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("x.png");
    let png = png.to_str().unwrap();
    for (args, expected) in [
        (
            vec!["--pose", "leg/knee=3", "--out", png],
            "no region 'leg'",
        ),
        (
            vec!["--pose", "arm/knee=3", "--out", png],
            "has no DOF 'knee'",
        ),
        (
            vec!["--pose", "arm/elbow_flex=lots", "--out", png],
            "'lots' is not a number",
        ),
        (
            vec!["--pose", "arm/elbow_flex=inf", "--out", png],
            "not a finite number",
        ),
        (vec!["--size", "0x10", "--out", png], "1 to 8192 pixels"),
        (vec!["--camera", "30", "--out", png], "YAW,PITCH"),
    ] {
        let out = render(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(!std::path::Path::new(png).exists());
    }
    let missing = dir.path().join("none.json");
    let out = render(&[missing.to_str().unwrap(), "--out", png]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("none.json"));
}
