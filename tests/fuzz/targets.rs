//! The fuzz targets: what each reads, its seeds, and the invariants checked beyond "no panic". A new
//! importer is one more line in [`TARGETS`].

use posespace::cli::csv::Table;
use posespace::cli::weights::{read_samples, rest_index};
use posespace::demo::{DEMO_MESH_GLB, DEMO_PROJECT_JSON};
use posespace::interp::{BuildOptions, Extrapolation, PoseSpace};
use posespace::mesh::{MeshAsset, import_fbx_slice, import_gltf_slice, posed_control_points};
use posespace::rig::bake::Baker;
use posespace::rig::{Project, parse_project};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// How one input ended: accepted, or refused with an error (both fine; a panic is a find).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The input was read.
    Accepted,
    /// The input was refused with an error message.
    Refused,
}

/// One fuzz target.
pub struct Target {
    /// Its name (also the folder of its regression inputs under `tests/fixtures/fuzz/`).
    pub name: &'static str,
    /// The seed inputs the mutations start from.
    pub seeds: fn() -> Vec<Vec<u8>>,
    /// Reads one input; panics on a broken invariant.
    pub run: fn(&[u8]) -> Outcome,
}

/// Every target. Adding one (the FBX importer of issue 11) is one line here.
pub const TARGETS: &[Target] = &[
    Target {
        name: "gltf",
        seeds: gltf_seeds,
        run: gltf,
    },
    Target {
        name: "project",
        seeds: project_seeds,
        run: project,
    },
    Target {
        name: "csv_samples",
        seeds: samples_seeds,
        run: csv_samples,
    },
    Target {
        name: "csv_animation",
        seeds: animation_seeds,
        run: csv_animation,
    },
    Target {
        name: "fbx",
        seeds: fbx_seeds,
        run: fbx,
    },
];

/// The folder with the shared files: `$POSESPACE_SHARED`, else `<crate>/../shared`.
pub fn shared_dir() -> PathBuf {
    match std::env::var_os("POSESPACE_SHARED") {
        Some(shared) if !shared.is_empty() => PathBuf::from(shared),
        _ => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"),
    }
}

/// Every file under `dir` whose name ends with one of `extensions`, sorted (for reproducible runs).
/// Under `CI=true` a missing folder fails the run.
fn files_under(dir: &Path, extensions: &[&str]) -> Vec<Vec<u8>> {
    let mut paths = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(folder) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&folder) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if extensions
                .iter()
                .any(|e| path.to_string_lossy().to_lowercase().ends_with(e))
            {
                paths.push(path);
            }
        }
    }
    if paths.is_empty() {
        let message = format!("no seed files under {}", dir.display());
        assert!(
            !std::env::var("CI").is_ok_and(|ci| ci == "true"),
            "{message} (CI=true: the shared files must be present)"
        );
        eprintln!("note: {message}; fuzzing the built-in seeds only");
    }
    paths.sort();
    paths.iter().filter_map(|p| std::fs::read(p).ok()).collect()
}

fn gltf_seeds() -> Vec<Vec<u8>> {
    let mut seeds = vec![DEMO_MESH_GLB.to_vec()];
    seeds.extend(files_under(&shared_dir().join("gltf"), &[".glb", ".gltf"]));
    seeds
}

/// The shared Maya and Blender files and the hostile ones that once crashed FBX readers.
fn fbx_seeds() -> Vec<Vec<u8>> {
    files_under(&shared_dir().join("fbx"), &[".fbx"])
}

/// The FBX importer: what it accepts keeps the same promises as a glTF import, and deforms.
fn fbx(bytes: &[u8]) -> Outcome {
    match import_fbx_slice(bytes, "fuzz.fbx") {
        Ok(asset) => {
            check_asset(&asset);
            let _ = posed_control_points(&asset, asset.animations.first(), 0.5);
            Outcome::Accepted
        }
        Err(e) => refused(&e.to_string(), bytes),
    }
}

fn gltf(bytes: &[u8]) -> Outcome {
    match import_gltf_slice(bytes, None, "fuzz.glb") {
        Ok(asset) => {
            check_asset(&asset);
            Outcome::Accepted
        }
        Err(e) => refused(&e.to_string(), bytes),
    }
}

/// What the importer promises about what it returns (`import_gltf`'s documentation): indices below
/// the vertex count, one entry per vertex in every attribute and morph target, finite floats, skin
/// weights summing to 1, instances naming meshes and nodes that exist.
fn check_asset(asset: &MeshAsset) {
    for (m, mesh) in asset.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let n = primitive.positions.len();
            let at = format!("mesh {m} primitive {p}");
            assert!(
                primitive.indices.iter().all(|&i| (i as usize) < n),
                "{at}: an index past {n} vertices"
            );
            assert!(primitive.normals.len() == n, "{at}: normals");
            assert!(
                primitive.positions.iter().all(|v| v.is_finite()),
                "{at}: a non-finite position"
            );
            for target in &primitive.targets {
                assert_eq!(target.position_deltas.len(), n, "{at}: morph deltas");
                assert!(target.position_deltas.iter().all(|v| v.is_finite()));
            }
            if let Some(skin) = &primitive.skin {
                assert_eq!(skin.weights.len(), n, "{at}: skin weights");
                for w in &skin.weights {
                    let total: f32 = w.iter().sum();
                    assert!(
                        (total - 1.0).abs() < 1e-3,
                        "{at}: skin weights sum to {total}"
                    );
                }
            }
        }
    }
    for instance in &asset.instances {
        assert!(instance.mesh < asset.meshes.len() && instance.node < asset.nodes.len());
        if let Some(skin) = instance.skin {
            assert!(skin < asset.skins.len());
        }
    }
}

/// An error message must stay small whatever the input (no quadratic lists, no repeated megabytes).
fn refused(message: &str, input: &[u8]) -> Outcome {
    assert!(
        message.len() <= 64 * 1024 + input.len().min(4096),
        "an error message of {} bytes",
        message.len()
    );
    Outcome::Refused
}

fn project_seeds() -> Vec<Vec<u8>> {
    let mut seeds = vec![DEMO_PROJECT_JSON.as_bytes().to_vec()];
    // The demo with each extrapolation mode and explicit ranges, so the mutations reach them.
    let clamp = "\"mode\": \"clamp\"";
    assert!(
        DEMO_PROJECT_JSON.contains(clamp),
        "the demo's extrapolation setting moved"
    );
    for mode in [
        "\"mode\": \"fade\", \"radius\": 0.5",
        "\"mode\": \"radial\"",
    ] {
        seeds.push(DEMO_PROJECT_JSON.replace(clamp, mode).into_bytes());
    }
    seeds.push(
        DEMO_PROJECT_JSON
            .replace(
                "\"rest_pose\": \"rest\"",
                "\"rest_pose\": \"rest\", \"ranges\": [[-180, 180], [-180, 180], [0, 145]]",
            )
            .into_bytes(),
    );
    seeds
}

fn demo_asset() -> &'static Option<MeshAsset> {
    static ASSET: OnceLock<Option<MeshAsset>> = OnceLock::new();
    ASSET.get_or_init(|| import_gltf_slice(DEMO_MESH_GLB, None, "demo_arm.glb").ok())
}

fn project(bytes: &[u8]) -> Outcome {
    let text = String::from_utf8_lossy(bytes);
    let project = match parse_project(Path::new("fuzz.json"), &text) {
        Ok(project) => project,
        Err(e) => return refused(&e.to_string(), bytes),
    };
    if let Some(asset) = demo_asset()
        && let Err(e) =
            posespace::rig::file::check_against_mesh(Path::new("fuzz.json"), &project, asset)
    {
        // Still evaluate: the engine must cope with any valid project, mesh or not.
        let _ = refused(&e.to_string(), bytes);
    }
    bake_project(&project);
    Outcome::Accepted
}

/// Bakes a few frames of a valid project (defaults, the DOF range corners, far outside) and checks
/// every weight is finite and in `[0, 1]`.
fn bake_project(project: &Project) {
    let mut baker = match Baker::new(project) {
        Ok(baker) => baker,
        Err(e) => {
            // What validation accepts, the engine must build; an internal failure there means a
            // check is missing (as for a pose value of 1e308, issue 13 case 6).
            assert!(
                !matches!(e.error, posespace::interp::BuildError::Internal(_)),
                "a valid project failed inside the engine: {e}"
            );
            return;
        }
    };
    let dofs: Vec<(f64, f64, f64)> = project
        .regions
        .iter()
        .flat_map(|r| r.dofs.iter().map(|d| (d.min, d.max, d.default)))
        .collect();
    if dofs.len() != baker.width() {
        return;
    }
    let mut out = vec![0.0; baker.shapes().len()];
    let frames: [&dyn Fn(f64, f64, f64) -> f64; 6] = [
        &|_, _, d| d,
        &|lo, _, _| lo,
        &|_, hi, _| hi,
        &|lo, hi, _| 0.5 * (lo + hi),
        &|_, _, _| 1e18,
        &|_, _, _| -1e300,
    ];
    for (i, frame) in frames.iter().enumerate() {
        let values: Vec<f64> = dofs.iter().map(|&(lo, hi, d)| frame(lo, hi, d)).collect();
        if baker.bake_frame(i, &values, &mut out).is_ok() {
            for &w in &out {
                assert!(
                    w.is_finite() && (-1e-9..=1.0 + 1e-9).contains(&w),
                    "weight {w} at frame {i}"
                );
            }
        }
    }
}

fn samples_seeds() -> Vec<Vec<u8>> {
    [
        "name,abduct,flex\nrest,0,0\nup,90,0\nfwd,0,90\nboth,90,90\n",
        "name,abduct,flex\nrest,0,0\nup,90,0\ndown,-90,0\nfwd,0,90\nback,0,-90\n",
        "name,a,b,c\nrest,0,0,0\nx,90,0,0\ny,0,90,0\nz,0,0,90\nxy,90,90,0\nxyz,90,90,90\n",
        "# a comment\nname,flex\nrest,0\nhalf,45\n\"full, bent\",90\n",
        "a,b\n0,0\n1,0\n0,1\n1,1\n0.5,0.5\n",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect()
}

/// The `weights` command's path: a samples table, a pose space in every mode, queries at every
/// sample and far outside, each a partition of unity.
fn csv_samples(bytes: &[u8]) -> Outcome {
    let text = String::from_utf8_lossy(bytes);
    let table = match Table::parse("fuzz.csv", &text) {
        Ok(t) => t,
        Err(e) => return refused(&e.to_string(), bytes),
    };
    let samples = match read_samples(&table) {
        Ok(s) => s,
        Err(e) => return refused(&e.to_string(), bytes),
    };
    let rest = rest_index(Some("rest"), &samples).ok().flatten();
    let mut accepted = false;
    for extrapolation in [
        Extrapolation::Clamp,
        Extrapolation::Fade { radius: 0.3 },
        Extrapolation::Radial,
    ] {
        let options = BuildOptions {
            ranges: None,
            extrapolation,
            rest,
        };
        let Ok(space) = PoseSpace::build(&samples.values, &options) else {
            continue;
        };
        accepted = true;
        let d = space.dim();
        let mut queries: Vec<Vec<f64>> = samples.values.iter().take(64).cloned().collect();
        queries.push(vec![1e18; d]);
        queries.push(
            (0..d)
                .map(|c| if c % 2 == 0 { -1e300 } else { 3e17 })
                .collect(),
        );
        for q in &queries {
            let w = space.weights(q);
            let total: f64 = w.entries().iter().map(|e| e.1).sum();
            assert!(
                w.entries()
                    .iter()
                    .all(|e| e.1.is_finite() && (0.0..=1.0 + 1e-12).contains(&e.1)),
                "{}: weights {:?} at {q:?}",
                extrapolation.name(),
                w.entries()
            );
            assert!(
                (total - 1.0).abs() <= 1e-9,
                "{}: sum {total} at {q:?}",
                extrapolation.name()
            );
        }
    }
    if accepted {
        Outcome::Accepted
    } else {
        Outcome::Refused
    }
}

fn animation_seeds() -> Vec<Vec<u8>> {
    [
        "frame,arm/shoulder_abduct,arm/elbow_flex\n0,0,45\n1,30,90\n2,90,145\n",
        "frame,arm/elbow_flex\n0,0\n1,45\n# comment\n2,90\n3,1000\n",
        "arm/shoulder_flex,frame,arm/shoulder_abduct,arm/elbow_flex\n10,0,20,30\n-40,1,200,-5\n",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect()
}

fn demo_baker() -> Option<(Baker, Project)> {
    static PROJECT: OnceLock<Option<Project>> = OnceLock::new();
    let project = PROJECT
        .get_or_init(|| parse_project(Path::new("demo.json"), DEMO_PROJECT_JSON).ok())
        .clone()?;
    Some((Baker::new(&project).ok()?, project))
}

/// The `bake` command's path with a CSV animation against the demo project.
fn csv_animation(bytes: &[u8]) -> Outcome {
    let text = String::from_utf8_lossy(bytes);
    let table = match Table::parse("fuzz.csv", &text) {
        Ok(t) => t,
        Err(e) => return refused(&e.to_string(), bytes),
    };
    let Some((mut baker, project)) = demo_baker() else {
        return Outcome::Refused;
    };
    let names = baker.dof_names();
    let Some(frame_column) = table.column("frame") else {
        return Outcome::Refused;
    };
    let columns: Vec<(usize, usize)> = table
        .header
        .iter()
        .enumerate()
        .filter(|&(c, _)| c != frame_column)
        .filter_map(|(c, h)| names.iter().position(|n| *n == h.text).map(|d| (c, d)))
        .collect();
    let defaults: Vec<f64> = project
        .regions
        .iter()
        .flat_map(|r| r.dofs.iter().map(|d| d.default))
        .collect();
    let mut out = vec![0.0; baker.shapes().len()];
    for (i, row) in table.rows.iter().enumerate() {
        let mut values = defaults.clone();
        let Some(frame) = row.get(frame_column) else {
            return Outcome::Refused;
        };
        if let Err(e) = table.number(frame) {
            return refused(&e.to_string(), bytes);
        }
        for &(c, d) in &columns {
            match row.get(c).map(|f| table.number(f)) {
                Some(Ok(v)) if d < values.len() => values[d] = v,
                Some(Err(e)) => return refused(&e.to_string(), bytes),
                _ => return Outcome::Refused,
            }
        }
        if let Err(e) = baker.bake_frame(i, &values, &mut out) {
            return refused(&e.to_string(), bytes);
        }
        for &w in &out {
            assert!(
                w.is_finite() && (-1e-9..=1.0 + 1e-9).contains(&w),
                "weight {w} at row {i}"
            );
        }
    }
    Outcome::Accepted
}
