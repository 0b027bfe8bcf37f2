//! The built-in demo character: a skinned right arm whose corrective shapes are computed
//! from a reference deformer, not sculpted by hand.
//!
//! [`build_demo`] generates everything in code, deterministically:
//!
//! * a closed tube of about 3,400 vertices (torso stub, upper arm, forearm, hand cap; rings of
//!   48, denser at shoulder and elbow) with smooth two-joint skin weights on a
//!   `root` → `shoulder` → `elbow` → `wrist` skeleton;
//! * the `arm` region with DOFs `shoulder_abduct`, `shoulder_flex` and `elbow_flex` (the
//!   conventions are on [`DemoCharacter`]);
//! * a reference deformer that needs no skin weights: a volume-keeping bend at each joint
//!   with a rounded outside and a clean crease inside, a biceps and a deltoid bulge;
//! * one corrective morph target per sample pose of [`SAMPLE_POSES`] (not the rest pose),
//!   named after it (`arm/elbow_90`, ...): the rest-space offset that makes linear-blend
//!   skinning land exactly on the reference at that pose.
//!
//! Between the sample poses the correctives are blended with weights from the pose space;
//! [`DemoCharacter::corrective_error`] measures how far that lands from the reference, the
//! figure of merit for simplicial interpolation (and for any other weighting: pass any
//! per-shape weights). [`random_poses`] with [`FIGURE_SEED`] draws the test poses.
//!
//! `assets/demo_arm.glb` is this asset written by [`crate::mesh::write_glb`]; `tests/io/demo.rs`
//! checks that the generator still writes exactly those bytes, and rewrites the file when run
//! with `POSESPACE_UPDATE_DEMO=1`.

mod bend;
mod correctives;
mod lbs;
mod muscles;
mod poses;
mod project;
mod reference;
mod rig;
mod shape;
mod weights;

use glam::{DVec3, Vec3};

pub use poses::{FIGURE_SEED, SAMPLE_POSES, random_poses};
pub use project::{
    DEMO_MESH_GLB, DEMO_PROJECT_JSON, demo_project, demo_project_path, generate_demo_project,
};

use crate::interp::{BuildError, PoseSpace, Weights};
use crate::mesh::{Mesh, MeshAsset, MeshInstance, Primitive, SkinAttributes, Transform};
use crate::rig::{Pose, Region, RegionSpace};
use reference::Reference;
use rig::PoseFrames;

/// The demo's mesh name; shapes are `"arm/{pose name}"`.
pub const MESH_NAME: &str = "arm";

/// How far one deformation lands from the reference, over all vertices (metres).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ErrorStats {
    /// Root mean square of the per-vertex distances.
    pub rms: f64,
    /// The largest per-vertex distance.
    pub max: f64,
}

impl ErrorStats {
    /// The statistics of per-vertex distances.
    pub fn of_distances(distances: impl IntoIterator<Item = f64>) -> Self {
        let (mut sum, mut max, mut n) = (0.0, 0.0f64, 0usize);
        for d in distances {
            sum += d * d;
            max = max.max(d);
            n += 1;
        }
        Self {
            rms: if n > 0 { (sum / n as f64).sqrt() } else { 0.0 },
            max,
        }
    }
}

/// The generated demo: its asset, its region and the reference it was corrected against.
///
/// Conventions: the character faces +Z with +Y up; the right arm points along world −X at
/// rest. `shoulder_abduct` (swing about the shoulder's local Z) raises the arm towards +Y,
/// `shoulder_flex` (swing about local Y) swings it forward towards +Z, `elbow_flex` (Euler Y
/// of the elbow) bends the forearm forward; all in degrees, 0 at rest, ranges 0..90, 0..90
/// and 0..145. Value slices everywhere follow the region's DOF order
/// `[shoulder_abduct, shoulder_flex, elbow_flex]`.
#[derive(Clone, Debug)]
pub struct DemoCharacter {
    /// The skinned arm with one corrective target per non-rest sample pose.
    pub asset: MeshAsset,
    /// The `arm` region: DOFs and the sample poses, each pointing at its shape.
    pub region: Region,
    reference: Reference,
}

/// Builds the demo character (deterministic: the same bytes every time).
pub fn build_demo() -> DemoCharacter {
    let nodes = rig::nodes();
    let rest_frames = PoseFrames::new(&nodes, &[0.0; rig::DOF_COUNT]);
    let shoulder_rest = rest_frames.world[rig::SHOULDER];
    let surface = shape::arm_surface();
    let positions: Vec<Vec3> = surface
        .positions
        .iter()
        .map(|&q| shoulder_rest.transform_point3(q).as_vec3())
        .collect();
    let normals = crate::mesh::area_weighted_normals(&positions, &surface.indices);
    let (joints, weights) = surface
        .positions
        .iter()
        .map(|q| weights::influences(q.x))
        .unzip();
    let mut primitive = Primitive {
        positions,
        normals,
        normals_generated: false,
        indices: surface.indices,
        targets: Vec::new(),
        skin: Some(SkinAttributes { joints, weights }),
        base_color: [0.80, 0.58, 0.47, 1.0],
    };
    let skin = rig::skin(&nodes);
    // The reference starts from the stored (f32) rest positions, so that it equals them at rest.
    let to_local = shoulder_rest.inverse();
    let local = primitive
        .positions
        .iter()
        .map(|p| to_local.transform_point3(p.as_dvec3()))
        .collect();
    let reference = Reference::new(local);

    let mut region = rig::region_without_poses();
    let mut target_names = Vec::new();
    for (name, values) in SAMPLE_POSES {
        let shape = if values == [0.0; rig::DOF_COUNT] {
            None
        } else {
            let frames = PoseFrames::new(&nodes, &values);
            let target = correctives::corrective(
                &primitive,
                &skin,
                &frames.world,
                &reference.positions(&frames),
            );
            primitive.targets.push(target);
            target_names.push(name.to_owned());
            Some(format!("{MESH_NAME}/{name}"))
        };
        region.poses.push(Pose {
            name: name.into(),
            values: values.to_vec(),
            shape,
            enabled: true,
        });
    }
    let target_count = target_names.len();
    let asset = MeshAsset {
        name: "demo_arm".into(),
        nodes,
        meshes: vec![Mesh {
            name: MESH_NAME.into(),
            primitives: vec![primitive],
            target_names,
            default_weights: vec![0.0; target_count],
        }],
        skins: vec![skin],
        instances: vec![MeshInstance {
            node: rig::MESH_NODE,
            mesh: 0,
            skin: Some(0),
            weights: None,
        }],
        animations: Vec::new(),
        report: Default::default(),
        source: Default::default(),
    };
    DemoCharacter {
        asset,
        region,
        reference,
    }
}

impl DemoCharacter {
    fn primitive(&self) -> &Primitive {
        &self.asset.meshes[0].primitives[0]
    }

    /// Node local transforms for DOF `values` (region order, degrees): every node at rest
    /// except the shoulder and elbow rotations, built with [`crate::rig::rotation_from_channels`].
    /// Missing or non-finite values count as 0.
    pub fn locals_for(&self, values: &[f64]) -> Vec<Transform> {
        rig::locals_for(&self.asset.nodes, values)
    }

    /// Where the reference deformer puts every vertex at `values` (world space). Equal to
    /// the rest positions at rest.
    pub fn reference_positions(&self, values: &[f64]) -> Vec<Vec3> {
        self.reference_f64(values)
            .into_iter()
            .map(|p| p.as_vec3())
            .collect()
    }

    fn reference_f64(&self, values: &[f64]) -> Vec<DVec3> {
        self.reference
            .positions(&PoseFrames::new(&self.asset.nodes, values))
    }

    /// Linear-blend skinning of `rest + Σ shape_weights[t] · δ_t` at `values` (world space),
    /// computed in f64 from the stored data. `shape_weights` has one weight per morph target
    /// of the arm mesh, in target order (missing ones are 0).
    pub fn lbs_positions(&self, values: &[f64], shape_weights: &[f64]) -> Vec<Vec3> {
        self.lbs_f64(values, shape_weights)
            .into_iter()
            .map(|p| p.as_vec3())
            .collect()
    }

    fn lbs_f64(&self, values: &[f64], shape_weights: &[f64]) -> Vec<DVec3> {
        let primitive = self.primitive();
        let Some(attributes) = &primitive.skin else {
            return Vec::new();
        };
        let frames = PoseFrames::new(&self.asset.nodes, values);
        let matrices = lbs::blend_matrices(&self.asset.skins[0], attributes, &frames.world);
        lbs::skin_points(&matrices, &lbs::morphed_rest(primitive, shape_weights))
    }

    /// How far [`DemoCharacter::lbs_positions`] lands from the reference at `values`.
    pub fn corrective_error(&self, values: &[f64], shape_weights: &[f64]) -> ErrorStats {
        let reference = self.reference_f64(values);
        let skinned = self.lbs_f64(values, shape_weights);
        ErrorStats::of_distances(reference.iter().zip(&skinned).map(|(a, b)| a.distance(*b)))
    }

    /// The pose space of the region's enabled sample poses, normalised by the DOF ranges,
    /// with the region's rest pose and extrapolation: exactly the space the editor and `bake` build.
    pub fn pose_space(&self) -> Result<PoseSpace, BuildError> {
        RegionSpace::build(&self.region, &[])
            .map(|region| region.space)
            .map_err(|e| e.error)
    }

    fn enabled_poses(&self) -> impl Iterator<Item = &Pose> {
        self.region.poses.iter().filter(|p| p.enabled)
    }

    /// Shape weights (one per morph target, as [`DemoCharacter::lbs_positions`] takes them)
    /// from per-sample weights of [`DemoCharacter::pose_space`]: each pose turns its shape on
    /// with its own weight; the rest pose carries none.
    pub fn shape_weights(&self, sample_weights: &Weights) -> Vec<f64> {
        let mesh = &self.asset.meshes[0];
        let mut out = vec![0.0; mesh.target_names.len()];
        for (sample, pose) in self.enabled_poses().enumerate() {
            let target = pose.shape.as_deref().and_then(|shape| {
                let name = shape.strip_prefix(MESH_NAME)?.strip_prefix('/')?;
                mesh.target_names.iter().position(|t| t == name)
            });
            if let Some(t) = target {
                out[t] += sample_weights.get(sample);
            }
        }
        out
    }

    /// The enclosed volume of the arm's closed surface at `positions` (cubic metres), for
    /// judging volume loss.
    pub fn volume(&self, positions: &[Vec3]) -> f64 {
        self.primitive()
            .indices
            .chunks_exact(3)
            .filter_map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| positions.get(i as usize));
                let [a, b, c] = [a?, b?, c?].map(|p| p.as_dvec3());
                Some(a.dot(b.cross(c)) / 6.0)
            })
            .sum()
    }
}
