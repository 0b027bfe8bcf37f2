//! A sculpt made on the posed mesh, turned into the pose's rest-space corrective ("invert shape").
//!
//! At a sample pose `P` of region `R` simplicial interpolation gives `P`'s shape weight 1 and `R`'s
//! other shapes 0; shapes of other regions (and undriven shapes of the file) may be on. With `s` the
//! sculpted position of a vertex, `M = Σ_j w_j M_j` its blended skinning matrix at `P`, `v` its rest
//! position and `δ_other` the sum of the other active shapes' deltas, the corrective is
//! `δ_P = M⁻¹·s − v − δ_other` (the full affine inverse, in f64). Then the deformed mesh at `P` lands
//! on the sculpt. A vertex whose sculpt equals the posed mesh keeps the delta it had (zero for a new
//! shape), so an untouched vertex costs nothing and the shape stays sparse.
//!
//! Normal deltas are recomputed from the sculpt: its area-weighted normals are carried back the way
//! the deformer carries normals forward (a posed normal is `∝ L⁻ᵀ·n`, `L` the linear part of `M`), so
//! the rest normal is `normalize(Lᵀ·n_sculpt)` and the delta is that minus the rest normal and the
//! other shapes' normal deltas. Where the sculpt's normal equals the posed mesh's, the old delta stays.
//!
//! A vertex whose `L` cannot be inverted (its joints scaled to zero) has no answer: the inversion fails
//! and lists them, unless the caller allows leaving their deltas as they were.

use glam::{DMat3, DMat4, DVec3, Vec3};
use thiserror::Error;

use super::driver::PoseDriver;
use super::evaluate::RegionError;
use super::project::Project;
use crate::mesh::deform::{blend_matrix, shape_indices};
use crate::mesh::obj::ObjData;
use crate::mesh::{MeshAsset, MorphTarget, area_weighted_normals, deform, mesh_vertex_ranges};

/// A vertex counts as unchanged when its sculpt is this close to the posed mesh, relative to the
/// mesh's size (f32 text round trips in other tools may move a coordinate by an ulp).
pub const UNCHANGED_TOLERANCE: f32 = 1e-6;

/// How many vertex numbers an error lists before it says "and N more".
const LISTED: usize = 20;

/// Choices of a sculpt import.
#[derive(Clone, Debug, Default)]
pub struct SculptOptions {
    /// The shape to write (`MESH/TARGET`): default the pose's shape, else `MESH/POSE` for the mesh
    /// the sculpt changes.
    pub shape: Option<String>,
    /// Leave the deltas of vertices with a singular skinning transform as they were instead of failing.
    pub allow_singular: bool,
}

/// A sculpt inverted into a corrective, ready for [`apply_sculpt`].
#[derive(Clone, Debug, PartialEq)]
pub struct SculptOutcome {
    /// The region's index in the project.
    pub region: usize,
    /// The pose's index in the region.
    pub pose: usize,
    /// The shape's full name (`mesh/target`), as [`MeshAsset::shapes`] names it after the import.
    pub shape: String,
    /// The mesh the shape belongs to.
    pub mesh: usize,
    /// The target's name within the mesh.
    pub target_name: String,
    /// Whether the mesh already had this target (it is replaced) rather than a new one.
    pub replaces: bool,
    /// The corrective, one morph target per primitive of the mesh.
    pub deltas: Vec<MorphTarget>,
    /// Vertices of the mesh whose sculpt differs from the posed mesh.
    pub moved: usize,
    /// Vertices of the mesh with a nonzero position delta.
    pub nonzero: usize,
    /// The mesh's vertex count.
    pub vertices: usize,
    /// Vertices (mesh numbering) whose skinning transform is singular; their deltas were left alone.
    pub singular: Vec<usize>,
    /// The largest position delta (mesh units).
    pub max_delta: f32,
}

/// Why a sculpt cannot become a corrective. The caller adds the file the sculpt came from.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SculptError {
    /// No region of that name.
    #[error("no region \"{region}\" (the project has {available})")]
    UnknownRegion {
        /// The name asked for.
        region: String,
        /// The project's regions.
        available: String,
    },
    /// No pose of that name in the region.
    #[error("region \"{region}\" has no pose \"{pose}\" (it has {available})")]
    UnknownPose {
        /// The region.
        region: String,
        /// The name asked for.
        pose: String,
        /// The region's poses.
        available: String,
    },
    /// `--pose` is not `REGION/POSE`.
    #[error("--pose '{0}': expected REGION/POSE")]
    PoseSyntax(String),
    /// The pose takes no part in the interpolation.
    #[error("pose \"{region}/{pose}\" is disabled; enable it before sculpting it")]
    Disabled {
        /// The region.
        region: String,
        /// The pose.
        pose: String,
    },
    /// The shape name does not fit the mesh or is taken.
    #[error("{0}")]
    Shape(String),
    /// The shape's mesh has no skinning data to invert.
    #[error(
        "mesh \"{mesh}\" is not skinned: there is no skinning transform to invert (a sculpted corrective needs a skinned mesh)"
    )]
    NotSkinned {
        /// The mesh.
        mesh: String,
    },
    /// The sculpt does not have the mesh's vertex count.
    #[error("the sculpt has {found} vertices, the mesh has {expected} ({detail})")]
    VertexCount {
        /// Vertices in the sculpt.
        found: usize,
        /// Vertices of the mesh.
        expected: usize,
        /// Per mesh and per object counts.
        detail: String,
    },
    /// The sculpt's faces show its vertices are not in the mesh's order.
    #[error("{0}")]
    Order(String),
    /// The sculpt changes several meshes; a shape belongs to one.
    #[error(
        "the sculpt moves vertices of {0}; a pose's shape belongs to one mesh: sculpt one mesh, or pass --shape MESH/NAME and leave the others as exported"
    )]
    SeveralMeshes(String),
    /// Some vertices' skinning transforms cannot be inverted.
    #[error(
        "{count} vertices of mesh \"{mesh}\" have a skinning transform that cannot be inverted (a joint scaled to zero?): {list}; pass --allow-singular to leave their deltas as they are"
    )]
    Singular {
        /// The mesh.
        mesh: String,
        /// How many.
        count: usize,
        /// The first of them.
        list: String,
    },
    /// At the pose the shape's weight is not 1 (the pose is not a vertex of the triangulation).
    #[error(
        "at pose \"{pose}\" the shape \"{shape}\" has weight {weight}, not 1 (another pose at the same values?)"
    )]
    Weight {
        /// The pose.
        pose: String,
        /// The shape.
        shape: String,
        /// Its weight there.
        weight: f32,
    },
    /// A region's pose space could not be built.
    #[error("{0}")]
    Region(#[from] RegionError),
}

/// Looks up `REGION/POSE` in the project: `(region index, pose index)`.
pub fn find_pose(project: &Project, text: &str) -> Result<(usize, usize), SculptError> {
    let (region, pose) = text
        .split_once('/')
        .ok_or_else(|| SculptError::PoseSyntax(text.to_owned()))?;
    let r = project
        .region_index(region)
        .ok_or_else(|| SculptError::UnknownRegion {
            region: region.to_owned(),
            available: names(project.regions.iter().map(|r| r.name.as_str())),
        })?;
    let poses = &project.regions[r].poses;
    let p = poses
        .iter()
        .position(|p| p.name == pose)
        .ok_or_else(|| SculptError::UnknownPose {
            region: region.to_owned(),
            pose: pose.to_owned(),
            available: names(poses.iter().map(|p| p.name.as_str())),
        })?;
    Ok((r, p))
}

fn names<'a>(items: impl Iterator<Item = &'a str>) -> String {
    let list: Vec<String> = items.map(|n| format!("\"{n}\"")).collect();
    if list.is_empty() {
        "none".into()
    } else {
        list.join(", ")
    }
}

fn list_vertices(vertices: &[usize]) -> String {
    let mut text: Vec<String> = vertices
        .iter()
        .take(LISTED)
        .map(|v| v.to_string())
        .collect();
    if vertices.len() > LISTED {
        text.push(format!("and {} more", vertices.len() - LISTED));
    }
    text.join(", ")
}

/// The sculpt's positions from an OBJ file, in the asset's vertex order, after checking the vertex
/// count (per mesh and per object) and, where the file has faces, that they are the mesh's triangles.
///
/// For a mesh read from FBX the file may also be laid out as Maya and Blender write it (and as
/// `posespace posed` writes such a mesh): the control points in file order and units, with the
/// file's polygons; they are mapped back onto the split vertices.
pub fn sculpt_from_obj(asset: &MeshAsset, obj: &ObjData) -> Result<Vec<Vec3>, SculptError> {
    if let Some(positions) = crate::mesh::control_point_positions(asset, &obj.positions) {
        check_polygons(asset, obj)?;
        return Ok(positions);
    }
    let ranges = mesh_vertex_ranges(asset);
    let expected = ranges.last().map_or(0, |r| r.end);
    if obj.positions.len() != expected {
        let meshes: Vec<String> = asset
            .meshes
            .iter()
            .zip(&ranges)
            .map(|(m, r)| format!("mesh \"{}\": {}", m.name, r.len()))
            .collect();
        let objects: Vec<String> = obj
            .objects
            .iter()
            .map(|o| {
                format!(
                    "object \"{}\" (line {}): {}",
                    o.name, o.line, o.vertex_count
                )
            })
            .collect();
        let mut detail = meshes.join(", ");
        if !objects.is_empty() {
            detail.push_str("; in the sculpt ");
            detail.push_str(&objects.join(", "));
        }
        return Err(SculptError::VertexCount {
            found: obj.positions.len(),
            expected,
            detail,
        });
    }
    if !obj.faces.is_empty() {
        let mesh_triangles = all_triangles(asset);
        let sculpt_triangles = obj.triangles();
        if sculpt_triangles.len() != mesh_triangles.len() {
            return Err(SculptError::Order(format!(
                "the sculpt has {} triangles, the mesh has {}: its faces were changed (keep the topology, or leave the faces out)",
                sculpt_triangles.len(),
                mesh_triangles.len()
            )));
        }
        let mismatch = sculpt_triangles
            .iter()
            .zip(&mesh_triangles)
            .enumerate()
            .filter(|(_, ((s, _), m))| !same_triangle(s, m))
            .map(|(k, ((s, line), m))| (k, *s, *line, *m))
            .collect::<Vec<_>>();
        if let Some(&(k, s, line, m)) = mismatch.first() {
            return Err(SculptError::Order(format!(
                "line {line}: face {} is {:?}, the mesh's triangle {} is {:?} ({} of {} triangles differ): the vertex order does not match the mesh; export the pose with `posespace posed` and keep its vertex order",
                k + 1,
                s.map(|i| i + 1),
                k + 1,
                m.map(|i| i + 1),
                mismatch.len(),
                mesh_triangles.len()
            )));
        }
    }
    Ok(obj.positions.clone())
}

/// Where a control-point sculpt has faces, they must be the file's polygons (control-point layout,
/// one block of points per mesh, as [`crate::mesh::posed_file_meshes`] writes them).
fn check_polygons(asset: &MeshAsset, obj: &ObjData) -> Result<(), SculptError> {
    if obj.faces.is_empty() {
        return Ok(());
    }
    let mut expected: Vec<Vec<u32>> = Vec::new();
    let mut start = 0u32;
    for (m, mesh) in asset.meshes.iter().enumerate() {
        match asset.source.control_points.iter().find(|c| c.mesh == m) {
            Some(map) => {
                expected.extend(
                    map.polygons
                        .iter()
                        .map(|f| f.iter().map(|&i| i + start).collect()),
                );
                start += map.count as u32;
            }
            None => {
                let mut base = start;
                for primitive in &mesh.primitives {
                    expected.extend(
                        primitive
                            .indices
                            .chunks_exact(3)
                            .map(|t| t.iter().map(|&i| i + base).collect()),
                    );
                    base += primitive.vertex_count() as u32;
                }
                start = base;
            }
        }
    }
    if obj.faces.len() != expected.len() {
        return Err(SculptError::Order(format!(
            "the sculpt has {} faces, the mesh's file has {}: its faces were changed (keep the topology, or leave the faces out)",
            obj.faces.len(),
            expected.len()
        )));
    }
    let differs = obj
        .faces
        .iter()
        .zip(&expected)
        .position(|(f, e)| &f.vertices != e);
    if let Some(k) = differs {
        let face = &obj.faces[k];
        return Err(SculptError::Order(format!(
            "line {}: face {} is {:?}, the file's polygon {} is {:?}: the vertex order does not match the mesh; export the pose with `posespace posed` (or from the application the FBX came from) and keep its vertex order",
            face.line,
            k + 1,
            face.vertices.iter().map(|i| i + 1).collect::<Vec<_>>(),
            k + 1,
            expected[k].iter().map(|i| i + 1).collect::<Vec<_>>()
        )));
    }
    Ok(())
}

/// The sculpt's positions from an imported glTF (its meshes' stored positions, in mesh and primitive
/// order), after checking the vertex count and the triangles.
pub fn sculpt_from_asset(asset: &MeshAsset, sculpt: &MeshAsset) -> Result<Vec<Vec3>, SculptError> {
    let obj = ObjData {
        positions: sculpt
            .meshes
            .iter()
            .flat_map(|m| &m.primitives)
            .flat_map(|p| p.positions.iter().copied())
            .collect(),
        ..ObjData::default()
    };
    let triangles = all_triangles(sculpt);
    if obj.positions.len() == mesh_vertex_ranges(asset).last().map_or(0, |r| r.end)
        && triangles != all_triangles(asset)
    {
        let k = triangles
            .iter()
            .zip(all_triangles(asset))
            .position(|(a, b)| *a != b)
            .unwrap_or(triangles.len().min(all_triangles(asset).len()));
        return Err(SculptError::Order(format!(
            "its triangles differ from the mesh's from triangle {} on: the vertex order or topology does not match the mesh",
            k + 1
        )));
    }
    sculpt_from_obj(asset, &obj)
}

/// Whether two triangles are the same up to rotation of their corners.
fn same_triangle(a: &[u32; 3], b: &[u32; 3]) -> bool {
    (0..3).any(|r| (0..3).all(|i| a[(i + r) % 3] == b[i]))
}

/// Every triangle of every mesh, in the numbering of all the asset's vertices.
fn all_triangles(asset: &MeshAsset) -> Vec<[u32; 3]> {
    let mut out = Vec::new();
    let mut base = 0u32;
    for primitive in asset.meshes.iter().flat_map(|m| &m.primitives) {
        out.extend(
            primitive
                .indices
                .chunks_exact(3)
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
        base += primitive.vertex_count() as u32;
    }
    out
}

/// The sculpt's positions read from an OBJ or glTF file (`.obj`, `.glb`, `.gltf`) and checked
/// against `asset` ([`sculpt_from_obj`], [`sculpt_from_asset`]); the error names the file and, where
/// it has one, the place.
pub fn read_sculpt(asset: &MeshAsset, path: &std::path::Path) -> Result<Vec<Vec3>, String> {
    let at = |e: SculptError| format!("{}: {e}", path.display());
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("obj") => {
            let obj = crate::mesh::obj::read_obj(path).map_err(|e| e.to_string())?;
            sculpt_from_obj(asset, &obj).map_err(at)
        }
        Some("glb" | "gltf") => {
            let sculpt = crate::mesh::import_gltf(path).map_err(|e| e.to_string())?;
            sculpt_from_asset(asset, &sculpt).map_err(at)
        }
        _ => Err(format!(
            "{}: a sculpt must be .obj, .glb or .gltf",
            path.display()
        )),
    }
}

/// The DOF values at which pose `pose` of region `region` is sculpted: the pose's values in its region,
/// every other region at its defaults.
pub fn pose_values(project: &Project, region: usize, pose: usize) -> Vec<Vec<f64>> {
    project
        .regions
        .iter()
        .enumerate()
        .map(
            |(r, reg)| match reg.poses.get(pose).filter(|_| r == region) {
                Some(p) => p.values.clone(),
                None => reg.default_values(),
            },
        )
        .collect()
}

/// Which mesh and target the sculpt writes: `(mesh, target name, existing target index)`.
fn choose_shape(
    project: &Project,
    asset: &MeshAsset,
    region: usize,
    pose: usize,
    moved_meshes: &[usize],
    options: &SculptOptions,
) -> Result<(usize, String), SculptError> {
    let the_pose = &project.regions[region].poses[pose];
    if let Some(name) = &options.shape {
        let mesh = asset
            .meshes
            .iter()
            .enumerate()
            .filter(|(_, m)| {
                name.strip_prefix(m.name.as_str())
                    .is_some_and(|rest| rest.len() > 1 && rest.starts_with('/'))
            })
            .max_by_key(|(_, m)| m.name.len())
            .map(|(i, _)| i)
            .ok_or_else(|| {
                SculptError::Shape(format!(
                    "--shape '{name}': expected MESH/NAME with MESH one of {}",
                    names(asset.meshes.iter().map(|m| m.name.as_str()))
                ))
            })?;
        let target = name[asset.meshes[mesh].name.len() + 1..].to_owned();
        return Ok((mesh, target));
    }
    if let Some(shape) = &the_pose.shape
        && let Some(info) = asset.find_shape(shape)
        && let Some(target) = asset.meshes[info.mesh].target_names.get(info.target)
    {
        return Ok((info.mesh, target.clone()));
    }
    let mesh = match moved_meshes {
        [one] => *one,
        [] => (0..asset.meshes.len())
            .find(|&m| skin_of(asset, m).is_some())
            .unwrap_or(0),
        several => {
            return Err(SculptError::SeveralMeshes(
                several
                    .iter()
                    .map(|&m| format!("mesh \"{}\"", asset.meshes[m].name))
                    .collect::<Vec<_>>()
                    .join(", "),
            ));
        }
    };
    Ok((mesh, the_pose.name.clone()))
}

/// The skin index that deforms mesh `mesh` (its first instance's), when every primitive has skin
/// attributes for it.
fn skin_of(asset: &MeshAsset, mesh: usize) -> Option<usize> {
    let instance = asset.instances.iter().find(|i| i.mesh == mesh)?;
    let skin = instance.skin.filter(|&s| s < asset.skins.len())?;
    let primitives = &asset.meshes.get(mesh)?.primitives;
    (!primitives.is_empty() && primitives.iter().all(|p| p.skin.is_some())).then_some(skin)
}

/// Inverts `sculpt` (every vertex of the asset, in [`mesh_vertex_ranges`] order, posed at the pose
/// `REGION/POSE` given as indices) into the pose's corrective. Nothing is changed: see
/// [`apply_sculpt`].
pub fn invert_sculpt(
    project: &Project,
    asset: &MeshAsset,
    (region, pose): (usize, usize),
    sculpt: &[Vec3],
    options: &SculptOptions,
) -> Result<SculptOutcome, SculptError> {
    let region_name = project.regions.get(region).map_or("", |r| r.name.as_str());
    let Some(the_pose) = project.regions.get(region).and_then(|r| r.poses.get(pose)) else {
        return Err(SculptError::UnknownPose {
            region: region_name.to_owned(),
            pose: format!("#{pose}"),
            available: String::new(),
        });
    };
    if !the_pose.enabled {
        return Err(SculptError::Disabled {
            region: region_name.to_owned(),
            pose: the_pose.name.clone(),
        });
    }
    let ranges = mesh_vertex_ranges(asset);
    let expected = ranges.last().map_or(0, |r| r.end);
    if sculpt.len() != expected {
        return Err(SculptError::VertexCount {
            found: sculpt.len(),
            expected,
            detail: "as given".into(),
        });
    }
    let values = pose_values(project, region, pose);

    // The mesh as posed now, and which meshes the sculpt changes.
    let mut driver = PoseDriver::new(project, asset)?;
    let (scene_pose, _) = driver.pose(project, asset, &values);
    let posed = crate::mesh::posed_meshes(asset, &deform(asset, &scene_pose));
    let size =
        crate::mesh::Aabb::from_points(posed.iter().flat_map(|m| m.positions.iter().copied()))
            .map_or(1.0, |b| b.size().length().max(1e-6));
    let tolerance = UNCHANGED_TOLERANCE * size;
    let moved_in = |m: usize| -> usize {
        let (Some(range), Some(p)) = (ranges.get(m), posed.get(m)) else {
            return 0;
        };
        sculpt[range.clone()]
            .iter()
            .zip(&p.positions)
            .filter(|(s, q)| s.distance(**q) > tolerance)
            .count()
    };
    let moved_meshes: Vec<usize> = (0..asset.meshes.len())
        .filter(|&m| moved_in(m) > 0)
        .collect();
    let (mesh, target_name) = choose_shape(project, asset, region, pose, &moved_meshes, options)?;
    if let Some(&other) = moved_meshes.iter().find(|&&m| m != mesh) {
        return Err(SculptError::SeveralMeshes(format!(
            "mesh \"{}\" (the shape's) and mesh \"{}\" ({} vertices)",
            asset.meshes[mesh].name,
            asset.meshes[other].name,
            moved_in(other)
        )));
    }
    let skin = skin_of(asset, mesh).ok_or_else(|| SculptError::NotSkinned {
        mesh: asset.meshes[mesh].name.clone(),
    })?;

    // The project as it will be: the target exists and the pose drives it.
    let mut after_asset = asset.clone();
    let existing = after_asset.meshes[mesh]
        .target_names
        .iter()
        .position(|t| *t == target_name);
    let target = match existing {
        Some(t) => t,
        None => {
            let m = &mut after_asset.meshes[mesh];
            let count = m
                .primitives
                .iter()
                .map(|p| p.targets.len())
                .max()
                .unwrap_or(0);
            m.target_names.resize(count, String::new());
            m.target_names.push(target_name.clone());
            m.default_weights.resize(count + 1, 0.0);
            for p in &mut m.primitives {
                p.targets.resize(count + 1, MorphTarget::default());
            }
            count
        }
    };
    let shape = after_asset
        .shapes()
        .into_iter()
        .find(|s| s.mesh == mesh && s.target == target)
        .map(|s| s.name)
        .unwrap_or_else(|| format!("{}/{target_name}", asset.meshes[mesh].name));
    for (r, reg) in project.regions.iter().enumerate() {
        for (p, other) in reg.poses.iter().enumerate() {
            if (r, p) != (region, pose) && other.shape.as_deref() == Some(shape.as_str()) {
                return Err(SculptError::Shape(format!(
                    "shape \"{shape}\" is already driven by pose \"{}/{}\"; pass --shape MESH/NAME with a new name",
                    reg.name, other.name
                )));
            }
        }
    }
    let mut after_project = project.clone();
    after_project.regions[region].poses[pose].shape = Some(shape.clone());
    let mut after_driver = PoseDriver::new(&after_project, &after_asset)?;
    let (after_pose, _) = after_driver.pose(&after_project, &after_asset, &values);
    let table = shape_indices(&after_asset);
    let column = |t: usize| table.get(mesh).and_then(|row| row.get(t)).copied();
    let weight = column(target).map_or(0.0, |c| after_pose.weight(c));
    if (weight - 1.0).abs() > 1e-6 {
        return Err(SculptError::Weight {
            pose: the_pose.name.clone(),
            shape,
            weight,
        });
    }

    let world = after_asset.world_from_local(&after_pose.locals);
    let joint_matrices = after_asset.skins[skin].joint_matrices(&world);
    let mesh_data = &after_asset.meshes[mesh];
    let (Some(range), Some(posed_mesh)) = (ranges.get(mesh), posed.get(mesh)) else {
        return Err(SculptError::NotSkinned {
            mesh: mesh_data.name.clone(),
        });
    };
    let others: Vec<(usize, f64)> = (0..mesh_data.target_names.len())
        .filter(|&t| t != target)
        .filter_map(|t| column(t).map(|c| (t, f64::from(after_pose.weight(c)))))
        .filter(|&(_, w)| w != 0.0)
        .collect();
    let mut outcome = SculptOutcome {
        region,
        pose,
        shape,
        mesh,
        target_name,
        replaces: existing.is_some(),
        deltas: Vec::new(),
        moved: 0,
        nonzero: 0,
        vertices: range.len(),
        singular: Vec::new(),
        max_delta: 0.0,
    };
    let mut offset = 0;
    for primitive in &mesh_data.primitives {
        let count = primitive.vertex_count();
        let Some(attributes) = &primitive.skin else {
            return Err(SculptError::NotSkinned {
                mesh: mesh_data.name.clone(),
            });
        };
        let sculpt_here = &sculpt[range.start + offset..range.start + offset + count];
        let posed_here = &posed_mesh.positions[offset..offset + count];
        let sculpt_normals = area_weighted_normals(sculpt_here, &primitive.indices);
        let posed_normals = area_weighted_normals(posed_here, &primitive.indices);
        let current = primitive.targets.get(target).cloned().unwrap_or_default();
        let mut position_deltas = Vec::with_capacity(count);
        let mut normal_deltas = Vec::with_capacity(count);
        for v in 0..count {
            let old = current
                .position_deltas
                .get(v)
                .copied()
                .unwrap_or(Vec3::ZERO);
            let old_normal = current
                .normal_deltas
                .as_ref()
                .and_then(|n| n.get(v))
                .copied()
                .unwrap_or(Vec3::ZERO);
            let m = blend_matrix(
                attributes.joints.get(v).copied().unwrap_or([0; 4]),
                attributes
                    .weights
                    .get(v)
                    .copied()
                    .unwrap_or([1.0, 0.0, 0.0, 0.0]),
                &joint_matrices,
            );
            let m = to_f64(m);
            let linear = DMat3::from_mat4(m);
            let scale = linear
                .x_axis
                .length()
                .max(linear.y_axis.length())
                .max(linear.z_axis.length());
            let singular = !(scale > 0.0 && linear.determinant().abs() > 1e-9 * scale.powi(3));
            let position_moved = sculpt_here[v].distance(posed_here[v]) > tolerance;
            let normal_moved = sculpt_normals[v].distance(posed_normals[v]) > 1e-6;
            if singular && (position_moved || normal_moved) {
                outcome.singular.push(offset + v);
            }
            let (mut delta, mut normal_delta) = (old, old_normal);
            if !singular && position_moved {
                outcome.moved += 1;
                let other: DVec3 = others
                    .iter()
                    .map(|&(t, w)| w * delta_of(primitive, t, v).as_dvec3())
                    .sum();
                let rest = primitive.positions[v].as_dvec3();
                delta = (m.inverse().transform_point3(sculpt_here[v].as_dvec3()) - rest - other)
                    .as_vec3();
            }
            if !singular && normal_moved {
                let other: DVec3 = others
                    .iter()
                    .map(|&(t, w)| w * normal_delta_of(primitive, t, v).as_dvec3())
                    .sum();
                let base = primitive
                    .normals
                    .get(v)
                    .copied()
                    .unwrap_or(Vec3::Z)
                    .as_dvec3();
                let carried = (linear.transpose() * sculpt_normals[v].as_dvec3())
                    .try_normalize()
                    .unwrap_or(base);
                normal_delta = (carried - base - other).as_vec3();
            }
            position_deltas.push(delta);
            normal_deltas.push(normal_delta);
        }
        outcome.nonzero += position_deltas.iter().filter(|d| **d != Vec3::ZERO).count();
        outcome.max_delta = position_deltas
            .iter()
            .map(|d| d.length())
            .fold(outcome.max_delta, f32::max);
        outcome.deltas.push(MorphTarget {
            position_deltas,
            normal_deltas: Some(normal_deltas),
        });
        offset += count;
    }
    if !outcome.singular.is_empty() && !options.allow_singular {
        return Err(SculptError::Singular {
            mesh: mesh_data.name.clone(),
            count: outcome.singular.len(),
            list: list_vertices(&outcome.singular),
        });
    }
    Ok(outcome)
}

fn delta_of(primitive: &crate::mesh::Primitive, target: usize, v: usize) -> Vec3 {
    primitive
        .targets
        .get(target)
        .and_then(|t| t.position_deltas.get(v))
        .copied()
        .unwrap_or(Vec3::ZERO)
}

fn normal_delta_of(primitive: &crate::mesh::Primitive, target: usize, v: usize) -> Vec3 {
    primitive
        .targets
        .get(target)
        .and_then(|t| t.normal_deltas.as_ref())
        .and_then(|n| n.get(v))
        .copied()
        .unwrap_or(Vec3::ZERO)
}

/// Makes `outcome` the pose's shape: the mesh's target is added or replaced in `asset`, the pose
/// drives it, and the project records it among its sculpted shapes (saved in its sidecar).
pub fn apply_sculpt(project: &mut Project, asset: &mut MeshAsset, outcome: &SculptOutcome) {
    let Some(mesh) = asset.meshes.get_mut(outcome.mesh) else {
        return;
    };
    let count = mesh
        .primitives
        .iter()
        .map(|p| p.targets.len())
        .max()
        .unwrap_or(0);
    let target = match mesh
        .target_names
        .iter()
        .position(|t| *t == outcome.target_name)
    {
        Some(t) => t,
        None => {
            mesh.target_names.resize(count, String::new());
            mesh.target_names.push(outcome.target_name.clone());
            count
        }
    };
    mesh.default_weights.resize(mesh.target_names.len(), 0.0);
    for (primitive, delta) in mesh.primitives.iter_mut().zip(&outcome.deltas) {
        if primitive.targets.len() <= target {
            primitive.targets.resize(target + 1, MorphTarget::default());
        }
        primitive.targets[target] = delta.clone();
    }
    record_sculpt(project, mesh, outcome);
}

/// The project's half of [`apply_sculpt`]: records the shape among the project's sculpted shapes
/// (`mesh` is the mesh the sculpt was made on; only its rest data is read) and makes the pose drive
/// it. The editor does only this, and derives its mesh from the project's sculpted shapes, so that
/// undo restores both.
pub fn record_sculpt(project: &mut Project, mesh: &crate::mesh::Mesh, outcome: &SculptOutcome) {
    project
        .sculpted
        .set(mesh, &outcome.target_name, outcome.deltas.clone());
    if let Some(pose) = project
        .regions
        .get_mut(outcome.region)
        .and_then(|r| r.poses.get_mut(outcome.pose))
    {
        pose.shape = Some(outcome.shape.clone());
    }
}

/// `m` in f64.
fn to_f64(m: glam::Mat4) -> DMat4 {
    DMat4::from_cols_array(&m.to_cols_array().map(f64::from))
}
