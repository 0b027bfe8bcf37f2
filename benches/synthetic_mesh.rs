//! A synthetic 100k-vertex skinned mesh with regional morph targets, shared by the benchmarks.
#![allow(dead_code)]

use glam::{Mat4, Vec3};
use posespace::mesh::{
    Mesh, MeshAsset, MeshInstance, MorphTarget, Node, Primitive, Skin, SkinAttributes, Transform,
    area_weighted_normals,
};

/// Vertices per side of the sheet (317² = 100,489).
pub const GRID: usize = 317;
/// Morph targets of the benchmark mesh.
pub const SHAPES: usize = 64;
/// Joints in the chain.
pub const JOINTS: usize = 32;
/// Fraction of the sheet each shape moves.
pub const TOUCHED: f32 = 0.10;

struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// The synthetic sheet: `GRID`² vertices skinned to a chain of `JOINTS` joints along x, with `shapes`
/// regional bumps, each over `TOUCHED` of the sheet, as correctives act on a region.
pub fn synthetic_asset(shapes: usize) -> MeshAsset {
    let mut rng = Rng(42);
    let mut positions = Vec::with_capacity(GRID * GRID);
    for j in 0..GRID {
        for i in 0..GRID {
            let (x, z) = (i as f32 / (GRID - 1) as f32, j as f32 / (GRID - 1) as f32);
            let y = 0.05 * (x * 19.0).sin() * (z * 13.0).cos();
            positions.push(Vec3::new(x * 2.0 - 1.0, y, z * 2.0 - 1.0));
        }
    }
    let mut indices = Vec::with_capacity((GRID - 1) * (GRID - 1) * 6);
    for j in 0..GRID - 1 {
        for i in 0..GRID - 1 {
            let a = (j * GRID + i) as u32;
            let (b, c, d) = (a + 1, a + GRID as u32, a + GRID as u32 + 1);
            indices.extend_from_slice(&[a, c, b, b, c, d]);
        }
    }
    let normals = area_weighted_normals(&positions, &indices);
    // Joints along x; each vertex weighted to the four nearest.
    let joint_x = |k: usize| k as f32 / (JOINTS - 1) as f32 * 2.0 - 1.0;
    let (joints, weights) = positions
        .iter()
        .map(|p| {
            let nearest = ((p.x + 1.0) * 0.5 * (JOINTS - 1) as f32).round() as usize;
            let first = nearest.saturating_sub(1).min(JOINTS - 4);
            let slots: [u16; 4] = std::array::from_fn(|s| (first + s) as u16);
            let raw = slots.map(|k| 1.0 / (0.05 + (p.x - joint_x(usize::from(k))).abs()));
            let sum: f32 = raw.iter().sum();
            (slots, raw.map(|w| w / sum))
        })
        .unzip();
    // Each shape is a smooth bump over a disc covering TOUCHED of the sheet, as a
    // corrective acts on a region; its normal deltas tilt the normals along the slope.
    let radius = (4.0 * TOUCHED / std::f32::consts::PI).sqrt();
    let targets = (0..shapes)
        .map(|_| {
            let center = Vec3::new(
                (rng.unit() * 2.0 - 1.0) * (1.0 - radius),
                0.0,
                (rng.unit() * 2.0 - 1.0) * (1.0 - radius),
            );
            let mut position_deltas = vec![Vec3::ZERO; positions.len()];
            let mut normal_deltas = vec![Vec3::ZERO; positions.len()];
            for (v, p) in positions.iter().enumerate() {
                let offset = Vec3::new(p.x - center.x, 0.0, p.z - center.z);
                let t = offset.length() / radius;
                if t < 1.0 {
                    let falloff = 1.0 - t * t;
                    position_deltas[v] = Vec3::new(0.0, 0.08 * falloff * falloff, 0.0);
                    // Normal of the bump: minus its gradient in x and z.
                    let slope = 0.08 * 4.0 * falloff / (radius * radius);
                    normal_deltas[v] = offset * slope;
                }
            }
            MorphTarget {
                position_deltas,
                normal_deltas: Some(normal_deltas),
            }
        })
        .collect();
    let mut nodes: Vec<Node> = (0..JOINTS)
        .map(|k| Node {
            name: format!("joint{k}"),
            parent: k.checked_sub(1),
            children: if k + 1 < JOINTS {
                vec![k + 1]
            } else {
                Vec::new()
            },
            rest: Transform {
                translation: if k == 0 {
                    Vec3::new(joint_x(0), 0.0, 0.0)
                } else {
                    Vec3::new(joint_x(k) - joint_x(k - 1), 0.0, 0.0)
                },
                ..Transform::IDENTITY
            },
        })
        .collect();
    nodes.push(Node {
        name: "sheet".into(),
        parent: None,
        children: Vec::new(),
        rest: Transform::IDENTITY,
    });
    let mut asset = MeshAsset {
        name: "synthetic".into(),
        nodes,
        meshes: vec![Mesh {
            name: "sheet".into(),
            primitives: vec![Primitive {
                positions,
                normals,
                normals_generated: true,
                indices,
                targets,
                skin: Some(SkinAttributes { joints, weights }),
                base_color: [0.8, 0.7, 0.6, 1.0],
            }],
            target_names: (0..shapes).map(|s| format!("shape{s}")).collect(),
            default_weights: vec![0.0; shapes],
        }],
        skins: Vec::new(),
        instances: vec![MeshInstance {
            node: JOINTS,
            mesh: 0,
            skin: Some(0),
            weights: None,
        }],
        ..MeshAsset::default()
    };
    let world = asset.world_from_local(&asset.rest_locals());
    asset.skins.push(Skin {
        name: "chain".into(),
        joints: (0..JOINTS).collect(),
        inverse_bind_matrices: world[..JOINTS].iter().map(Mat4::inverse).collect(),
        skeleton: Some(0),
    });
    asset
}
