//! The rig-region project: a mesh and its body regions, and its JSON file format.
//!
//! ```json
//! {
//!   "format": "posespace-project",
//!   "version": 2,
//!   "mesh": "demo_arm.glb",
//!   "shapes": "demo_arm.shapes.glb",
//!   "regions": [ { "name": "arm", "dofs": [...], "poses": [...], "settings": {...} } ]
//! }
//! ```
//!
//! Keys are written in a fixed order and numbers in their shortest exact form, so a saved project diffs
//! cleanly and loading then saving gives the same bytes. Every later version of posespace reads version
//! 1 files: [`migrate`] lifts an older document to the current version before it is parsed.
//!
//! Version 2 adds the optional `"shapes"` key: the project's own sidecar of sculpted shapes
//! ([`super::sidecar`]), written beside the project file and never into the user's source mesh.

use super::region::Region;
use super::sidecar::SculptedShapes;
use serde::{Deserialize, Serialize};

/// The value of the `"format"` key.
pub const FORMAT: &str = "posespace-project";

/// The file format version this build writes.
pub const VERSION: u32 = 2;

/// A rig-region project: the mesh with the corrective shapes, and the regions driving them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Project {
    /// The mesh (`.glb` / `.gltf`), relative to the project file, with `/` separators.
    pub mesh: String,
    /// The body regions, each an independent pose space.
    pub regions: Vec<Region>,
    /// The shapes sculpted in posespace, saved in the project's sidecar (empty for most projects).
    pub sculpted: SculptedShapes,
}

/// The document as stored on disk (the project plus its format header).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ProjectDocument {
    pub format: String,
    pub version: u32,
    pub mesh: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shapes: Option<String>,
    pub regions: Vec<Region>,
}

impl Project {
    /// The project as the text of a project file (pretty JSON, trailing newline).
    pub fn to_json(&self) -> String {
        let document = ProjectDocument {
            format: FORMAT.to_owned(),
            version: VERSION,
            mesh: self.mesh.clone(),
            shapes: self.sculpted.reference(),
            regions: self.regions.clone(),
        };
        // Serialising plain data to a String cannot fail.
        let mut text =
            compact_number_arrays(&serde_json::to_string_pretty(&document).unwrap_or_default());
        text.push('\n');
        text
    }

    /// Index of the region called `name`.
    pub fn region_index(&self, name: &str) -> Option<usize> {
        self.regions.iter().position(|r| r.name == name)
    }

    /// Every shape a pose of the project turns on, in order of first use (region order, pose order).
    pub fn driven_shapes(&self) -> Vec<String> {
        let mut shapes: Vec<String> = Vec::new();
        for pose in self.regions.iter().flat_map(|r| &r.poses) {
            if let Some(shape) = &pose.shape
                && !shapes.contains(shape)
            {
                shapes.push(shape.clone());
            }
        }
        shapes
    }
}

/// Puts arrays that hold only numbers on one line (`[0.0, 90.0]`), so that a pose reads as one line.
/// Text inside JSON strings is left alone.
pub(crate) fn compact_number_arrays(pretty: &str) -> String {
    let bytes = pretty.as_bytes();
    let mut out = String::with_capacity(pretty.len());
    let mut i = 0;
    let mut copied = 0;
    let mut in_string = false;
    while i < bytes.len() {
        let b = bytes[i];
        if in_string {
            if b == b'\\' {
                i += 2;
                continue;
            }
            if b == b'"' {
                in_string = false;
            }
        } else if b == b'"' {
            in_string = true;
        } else if b == b'[' {
            let end = bytes[i + 1..]
                .iter()
                .position(|&c| !(c.is_ascii_digit() || b" \n.,-+eE".contains(&c)));
            if let Some(offset) = end
                && bytes[i + 1 + offset] == b']'
                && bytes[i + 1..i + 1 + offset].iter().any(u8::is_ascii_digit)
            {
                let inner = &pretty[i + 1..i + 1 + offset];
                out.push_str(&pretty[copied..i]);
                out.push('[');
                out.push_str(
                    &inner
                        .split(',')
                        .map(str::trim)
                        .collect::<Vec<_>>()
                        .join(", "),
                );
                out.push(']');
                i += offset + 2;
                copied = i;
                continue;
            }
        }
        i += 1;
    }
    out.push_str(&pretty[copied..]);
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::compact_number_arrays;

    #[test]
    fn number_arrays_fold_and_strings_stay() {
        let pretty =
            "{\n  \"v\": [\n    1.0,\n    -2.5e-3\n  ],\n  \"n\": \"a[ 1 ,2]\",\n  \"e\": []\n}";
        let compact = compact_number_arrays(pretty);
        assert_eq!(
            compact,
            "{\n  \"v\": [1.0, -2.5e-3],\n  \"n\": \"a[ 1 ,2]\",\n  \"e\": []\n}"
        );
    }
}

/// Why a document could not be brought to the current version.
#[derive(Debug, Clone, PartialEq)]
pub enum MigrationError {
    /// The `"format"` key is missing or not [`FORMAT`].
    NotAProject(String),
    /// The `"version"` key is missing or not a positive integer.
    BadVersion(String),
    /// The file comes from a newer posespace.
    TooNew(u64),
}

/// Brings a parsed project document of any supported version to [`VERSION`].
///
/// Version 1 is the first; version 2 adds the optional `"shapes"` key (a version 1 file has no sculpted
/// shapes, so it reads unchanged), and version 1 files keep loading.
pub fn migrate(mut document: serde_json::Value) -> Result<serde_json::Value, MigrationError> {
    let format = document
        .get("format")
        .and_then(|f| f.as_str())
        .map(str::to_owned);
    match format.as_deref() {
        Some(FORMAT) => {}
        Some(other) => {
            return Err(MigrationError::NotAProject(format!(
                "\"format\" is \"{other}\""
            )));
        }
        None => return Err(MigrationError::NotAProject("no \"format\" key".into())),
    }
    let version = match document.get("version") {
        Some(v) => v
            .as_u64()
            .filter(|&v| v >= 1)
            .ok_or_else(|| MigrationError::BadVersion(v.to_string()))?,
        None => return Err(MigrationError::BadVersion("no \"version\" key".into())),
    };
    if version > u64::from(VERSION) {
        return Err(MigrationError::TooNew(version));
    }
    // Upgrades from older versions, one step at a time: 1 → 2 only adds the optional "shapes" key.
    if version == 1 && document.get("shapes").is_some() {
        return Err(MigrationError::BadVersion(
            "1 with a \"shapes\" key (sculpted shapes need version 2)".into(),
        ));
    }
    if let Some(object) = document.as_object_mut() {
        object.insert("version".into(), serde_json::Value::from(VERSION));
    }
    Ok(document)
}
