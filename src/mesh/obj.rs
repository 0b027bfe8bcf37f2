//! Wavefront OBJ: the posed mesh out to a sculpting application, and its sculpt back in.
//!
//! The writer puts one object (`o NAME`) per mesh, its vertices (`v`) in the mesh's own vertex
//! order (the primitives' vertices one after the other), one normal (`vn`) per vertex and the
//! triangles in order as `f a//a b//b c//c`. Floats are written in their shortest exact form, so
//! reading the file back gives the same `f32` bits.
//!
//! The reader is small and careful rather than general: it keeps the `v` lines in file order (the
//! only thing a sculpt must preserve), reads `o`/`g` names and faces for the checks the sculpt
//! import makes, and ignores everything else (texture coordinates, materials, smoothing groups).
//! A malformed number, a NaN or an infinite coordinate, or a face index out of range is an
//! [`ObjError`] naming the file and the line.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::Vec3;
use thiserror::Error;

/// The largest OBJ file the reader accepts (bytes): a few million vertices of text.
pub const MAX_OBJ_BYTES: u64 = 1 << 30;

/// One mesh as the OBJ writer takes it: its vertices in order, their normals and its triangles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjMesh {
    /// The object name (the mesh's name).
    pub name: String,
    /// Vertex positions, in the mesh's vertex order.
    pub positions: Vec<Vec3>,
    /// One normal per vertex (may be empty: then no `vn` lines and `f a b c` faces).
    pub normals: Vec<Vec3>,
    /// Triangles as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
    /// Faces of any size as indices into `positions`, written after the triangles: a file's own
    /// polygons (an FBX mesh's, as Maya and Blender write them).
    pub polygons: Vec<Vec<u32>>,
}

/// The text of an OBJ file holding `meshes`, one object each (see the module docs).
pub fn write_obj(meshes: &[ObjMesh]) -> String {
    let mut out = String::from("# written by posespace: vertex order is the mesh's own, keep it\n");
    let mut base = 1usize;
    for mesh in meshes {
        let _ = writeln!(out, "o {}", clean_name(&mesh.name));
        for p in &mesh.positions {
            let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
        }
        let with_normals = mesh.normals.len() == mesh.positions.len() && !mesh.normals.is_empty();
        if with_normals {
            for n in &mesh.normals {
                let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
            }
        }
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| i as usize + base);
            if with_normals {
                let _ = writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}");
            } else {
                let _ = writeln!(out, "f {a} {b} {c}");
            }
        }
        for polygon in &mesh.polygons {
            let mut line = String::from("f");
            for &i in polygon {
                let i = i as usize + base;
                let _ = if with_normals {
                    write!(line, " {i}//{i}")
                } else {
                    write!(line, " {i}")
                };
            }
            let _ = writeln!(out, "{line}");
        }
        base += mesh.positions.len();
    }
    out
}

/// An object name on one line without surrounding blanks (OBJ names run to the end of the line).
fn clean_name(name: &str) -> String {
    let cleaned: String = name
        .chars()
        .map(|c| if c.is_control() { '_' } else { c })
        .collect();
    let trimmed = cleaned.trim();
    if trimmed.is_empty() {
        "mesh".to_owned()
    } else {
        trimmed.to_owned()
    }
}

/// An object (`o` or `g` line) of a read OBJ file: its name, where it starts and its vertices.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObjObject {
    /// The name after `o`/`g`.
    pub name: String,
    /// The 1-based line of the `o`/`g` statement.
    pub line: usize,
    /// The index of its first vertex among all vertices of the file.
    pub first_vertex: usize,
    /// How many `v` lines follow it before the next object.
    pub vertex_count: usize,
}

/// A face as read: 0-based vertex indices (all of the file's vertices) and its line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObjFace {
    /// The polygon's vertices, in order.
    pub vertices: Vec<u32>,
    /// The 1-based line of the `f` statement.
    pub line: usize,
}

/// What the reader keeps of an OBJ file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjData {
    /// Every `v` position, in file order.
    pub positions: Vec<Vec3>,
    /// The 1-based line of each `v` statement.
    pub position_lines: Vec<usize>,
    /// Objects with at least one vertex (the names of `o`/`g` lines before `v` lines).
    pub objects: Vec<ObjObject>,
    /// Every face, in file order.
    pub faces: Vec<ObjFace>,
}

/// Why an OBJ file could not be read. Every variant names the file.
#[derive(Debug, Error)]
pub enum ObjError {
    /// The file could not be read (missing, not a regular file, too large, not text).
    #[error("{path}: cannot read: {why}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// A statement is malformed or holds a value that is not allowed.
    #[error("{path}:{line}: {why}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        why: String,
    },
}

/// Reads the OBJ file at `path` (at most [`MAX_OBJ_BYTES`]; FIFOs and devices are refused).
pub fn read_obj(path: &Path) -> Result<ObjData, ObjError> {
    let text =
        crate::fileio::read_regular_text(path, MAX_OBJ_BYTES).map_err(|e| ObjError::Read {
            path: path.to_owned(),
            why: e.to_string(),
        })?;
    parse_obj(path, &text)
}

/// Parses OBJ text read from `path` (used in messages).
pub fn parse_obj(path: &Path, text: &str) -> Result<ObjData, ObjError> {
    let mut data = ObjData::default();
    let mut pending: Option<(String, usize)> = None;
    let syntax = |line: usize, why: String| ObjError::Syntax {
        path: path.to_owned(),
        line,
        why,
    };
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.split('#').next().unwrap_or_default().trim();
        let mut words = content.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        match keyword {
            "v" => {
                let numbers: Vec<&str> = words.collect();
                if !(3..=7).contains(&numbers.len()) {
                    return Err(syntax(
                        line,
                        format!(
                            "a vertex needs 3 coordinates (found {} values)",
                            numbers.len()
                        ),
                    ));
                }
                let mut xyz = [0f32; 3];
                for (c, word) in numbers.iter().take(3).enumerate() {
                    let value: f32 = word
                        .parse()
                        .map_err(|_| syntax(line, format!("'{word}' is not a number")))?;
                    if !value.is_finite() {
                        return Err(syntax(
                            line,
                            format!("coordinate {} is {word}: not a finite number", c + 1),
                        ));
                    }
                    xyz[c] = value;
                }
                if let Some((name, at)) = pending.take() {
                    data.objects.push(ObjObject {
                        name,
                        line: at,
                        first_vertex: data.positions.len(),
                        vertex_count: 0,
                    });
                }
                if let Some(object) = data.objects.last_mut() {
                    object.vertex_count += 1;
                }
                data.positions.push(Vec3::from_array(xyz));
                data.position_lines.push(line);
            }
            "o" | "g" => {
                let name = content[keyword.len()..].trim().to_owned();
                // A `g` between an object's vertices and its faces (Maya) does not start a new one.
                pending = Some((name, line));
            }
            "f" => {
                let mut corners = Vec::new();
                for word in words {
                    let first = word.split('/').next().unwrap_or_default();
                    let i: i64 = first
                        .parse()
                        .map_err(|_| syntax(line, format!("'{word}' is not a vertex reference")))?;
                    corners.push(i);
                }
                if corners.len() < 3 {
                    return Err(syntax(line, "a face needs at least 3 vertices".into()));
                }
                // Vertex references are resolved against the vertices read so far (OBJ's rule).
                let count = data.positions.len() as i64;
                let mut vertices = Vec::with_capacity(corners.len());
                for i in corners {
                    let resolved = if i > 0 { i - 1 } else { count + i };
                    if i == 0 || resolved < 0 || resolved >= count {
                        return Err(syntax(
                            line,
                            format!("vertex {i} does not exist ({count} vertices so far)"),
                        ));
                    }
                    vertices.push(
                        u32::try_from(resolved)
                            .map_err(|_| syntax(line, format!("vertex {i} is out of range")))?,
                    );
                }
                data.faces.push(ObjFace { vertices, line });
            }
            _ => {}
        }
    }
    Ok(data)
}

impl ObjData {
    /// The faces as triangles (polygons fanned from their first vertex), each with its line.
    pub fn triangles(&self) -> Vec<([u32; 3], usize)> {
        let mut out = Vec::new();
        for face in &self.faces {
            if let Some((&first, rest)) = face.vertices.split_first() {
                for pair in rest.windows(2) {
                    out.push(([first, pair[0], pair[1]], face.line));
                }
            }
        }
        out
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn tri() -> ObjMesh {
        ObjMesh {
            name: "arm".into(),
            positions: vec![Vec3::ZERO, Vec3::new(0.1, 1e-20, -3.5), Vec3::Y],
            normals: vec![Vec3::Z; 3],
            triangles: vec![[0, 1, 2]],
            polygons: Vec::new(),
        }
    }

    #[test]
    fn polygons_are_written_as_they_are() {
        let quad = ObjMesh {
            name: "cube".into(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::ONE, Vec3::Y],
            polygons: vec![vec![0, 1, 2, 3]],
            ..ObjMesh::default()
        };
        let text = write_obj(&[tri(), quad]);
        assert!(text.ends_with("f 4 5 6 7\n"), "{text}");
        let data = parse_obj(Path::new("a.obj"), &text).unwrap();
        assert_eq!(data.positions.len(), 7);
    }

    #[test]
    fn round_trip_keeps_bits_order_and_faces() {
        let mut second = tri();
        second.name = "hand".into();
        second.positions[0] = Vec3::new(f32::MIN_POSITIVE, -0.0, 123_456.79);
        let text = write_obj(&[tri(), second.clone()]);
        let data = parse_obj(Path::new("a.obj"), &text).unwrap();
        assert_eq!(data.positions.len(), 6);
        for (a, b) in data
            .positions
            .iter()
            .zip(tri().positions.iter().chain(&second.positions))
        {
            assert_eq!(
                a.to_array().map(f32::to_bits),
                b.to_array().map(f32::to_bits)
            );
        }
        assert_eq!(data.objects.len(), 2);
        assert_eq!(
            (data.objects[1].name.as_str(), data.objects[1].first_vertex),
            ("hand", 3)
        );
        let tris: Vec<[u32; 3]> = data.triangles().into_iter().map(|t| t.0).collect();
        assert_eq!(tris, [[0, 1, 2], [3, 4, 5]]);
    }

    #[test]
    fn bad_values_name_the_line() {
        for (text, line, what) in [
            ("v 0 0 0\nv 1 nan 0\n", 2, "not a finite"),
            ("v 0 0 0\n\nv inf 0 0\n", 3, "not a finite"),
            ("v 0 0\n", 1, "3 coordinates"),
            ("v 0 0 x\n", 1, "not a number"),
            ("v 0 0 0\nf 1 2 3\n", 2, "does not exist"),
            ("v 0 0 0\nf 1 1\n", 2, "at least 3"),
        ] {
            let e = parse_obj(Path::new("s.obj"), text).unwrap_err().to_string();
            assert!(e.starts_with(&format!("s.obj:{line}: ")), "{e}");
            assert!(e.contains(what), "{e}");
        }
    }

    #[test]
    fn negative_indices_and_quads() {
        let data = parse_obj(
            Path::new("q.obj"),
            "g default\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1 1 1\ng quad\nf -4/1/1 -3 -2 -1\n",
        )
        .unwrap();
        assert_eq!(data.objects.len(), 1);
        let tris: Vec<[u32; 3]> = data.triangles().into_iter().map(|t| t.0).collect();
        assert_eq!(tris, [[0, 1, 2], [0, 2, 3]]);
    }
}
