//! Hostile input: the 40 files that once crashed FBX readers, truncations and bit flips of the
//! shared files, and files that are not FBX. Each is a clean error or an import, never a panic.

use posespace::mesh::{ImportErrorKind, import_fbx, import_fbx_slice, posed_control_points};

use super::support::{Rng, fbx_dir, shared};

/// Imports `bytes` and, when that works, deforms the first clip: neither may panic.
fn exercise(bytes: &[u8], label: &str) -> Result<(), String> {
    let asset = import_fbx_slice(bytes, label).map_err(|e| e.to_string())?;
    let clip = asset.animations.first();
    let t = clip.map_or(0.0, |c| c.duration() * 0.5);
    let posed = posed_control_points(&asset, clip, t);
    assert_eq!(posed.len(), asset.instances.len());
    Ok(())
}

#[test]
fn every_hostile_file_is_a_clean_error_or_an_import() {
    let dir = fbx_dir().join("hostile");
    if shared("hostile/fuzz_0000.fbx").is_none() {
        return;
    }
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "fbx"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 40);
    let (mut refused, mut loaded) = (0, 0);
    for path in &files {
        let label = path.display().to_string();
        match import_fbx(path) {
            Ok(_) => {
                loaded += 1;
                exercise(&std::fs::read(path).unwrap(), &label).unwrap();
            }
            Err(e) => {
                refused += 1;
                let message = e.to_string();
                assert!(message.starts_with(&label), "{message}");
            }
        }
    }
    eprintln!("hostile: {refused} refused, {loaded} loaded");
    assert_eq!(refused + loaded, 40);
}

#[test]
fn not_fbx_and_missing_files_are_errors_naming_the_file() {
    let e = import_fbx_slice(b"this is not an FBX file at all", "notes.fbx").unwrap_err();
    assert!(e.to_string().starts_with("notes.fbx"), "{e}");
    assert!(matches!(e.kind, ImportErrorKind::Fbx(_)), "{e:?}");
    let e = import_fbx_slice(&[], "empty.fbx").unwrap_err();
    assert!(e.to_string().starts_with("empty.fbx"), "{e}");
    let missing = std::path::Path::new("/nonexistent/rig.fbx");
    let e = import_fbx(missing).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/rig.fbx"), "{e}");
    let e = import_fbx(std::path::Path::new("/tmp")).unwrap_err();
    assert!(e.to_string().contains("/tmp"), "{e}");
}

#[test]
fn truncations_and_bit_flips_of_the_shared_files_never_panic() {
    let files = [
        "maya_game_sausage_7500_binary_wiggle.fbx",
        "maya_blend_inbetween_7500_binary.fbx",
        "blender_279_sausage_7400_binary.fbx",
        "blender440_shape_weight_anim_7400_binary.fbx",
    ];
    let mut rng = Rng::new(11);
    let mut errors = 0;
    let mut cases = 0;
    for file in files {
        let Some(path) = shared(file) else { continue };
        let bytes = std::fs::read(&path).unwrap();
        // Truncations at a spread of lengths, the header included.
        for k in 0..24 {
            let cut = if k < 4 { k * 7 } else { rng.below(bytes.len()) };
            cases += 1;
            errors += usize::from(exercise(&bytes[..cut], file).is_err());
        }
        // Bit flips: a few random bits per case.
        for _ in 0..40 {
            let mut flipped = bytes.clone();
            for _ in 0..1 + rng.below(8) {
                let at = rng.below(flipped.len());
                flipped[at] ^= 1 << rng.below(8);
            }
            cases += 1;
            errors += usize::from(exercise(&flipped, file).is_err());
        }
    }
    eprintln!("fuzz: {cases} cases, {errors} clean errors");
    if cases > 0 {
        assert!(errors > 0, "truncated files must be refused");
    }
}
