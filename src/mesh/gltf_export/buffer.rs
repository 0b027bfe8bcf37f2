//! The binary chunk: typed data appended in order, one 4-byte-aligned buffer view and one
//! accessor per array, little-endian.

use gltf::json;
use gltf::json::accessor::{ComponentType, GenericComponentType, Type};
use gltf::json::buffer::Target;
use gltf::json::validation::{Checked, USize64};
use serde_json::Value;

use super::{ExportError, index};

/// Collects the BIN chunk with its buffer views and accessors.
#[derive(Default)]
pub(super) struct BinWriter {
    data: Vec<u8>,
    views: Vec<json::buffer::View>,
    accessors: Vec<json::Accessor>,
}

/// What a float array is, for its accessor.
#[derive(Clone, Copy)]
pub(super) enum Use {
    /// A vertex attribute or morph target delta (`ARRAY_BUFFER`).
    Vertex,
    /// Anything else (inverse bind matrices, animation data): no buffer view target.
    Other,
}

impl BinWriter {
    /// The buffer views, the accessors and the chunk's bytes (a multiple of 4 long).
    pub(super) fn finish(self) -> (Vec<json::buffer::View>, Vec<json::Accessor>, Vec<u8>) {
        (self.views, self.accessors, self.data)
    }

    fn view(
        &mut self,
        bytes: Vec<u8>,
        target: Option<Target>,
    ) -> Result<json::Index<json::buffer::View>, ExportError> {
        let offset = self.data.len();
        let length = bytes.len();
        self.data.extend(bytes);
        // Pad so the next view starts on a 4-byte boundary.
        self.data.resize(self.data.len().next_multiple_of(4), 0);
        if u32::try_from(self.data.len()).is_err() {
            return Err(ExportError::TooLarge {
                what: "binary chunk".into(),
            });
        }
        let view = index(self.views.len(), "buffer views")?;
        self.views.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64(length as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: None,
            name: None,
            target: target.map(Checked::Valid),
            extensions: None,
            extras: None,
        });
        Ok(view)
    }

    fn accessor(
        &mut self,
        view: json::Index<json::buffer::View>,
        count: usize,
        component: ComponentType,
        type_: Type,
        bounds: Option<(Value, Value)>,
    ) -> Result<json::Index<json::Accessor>, ExportError> {
        let accessor = index(self.accessors.len(), "accessors")?;
        let (min, max) = bounds.unzip();
        self.accessors.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64(count as u64),
            component_type: Checked::Valid(GenericComponentType(component)),
            extensions: None,
            extras: None,
            type_: Checked::Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        });
        Ok(accessor)
    }

    /// An f32 accessor of `N`-component elements; `bounds` adds per-component `min`/`max`.
    pub(super) fn floats<const N: usize>(
        &mut self,
        items: &[[f32; N]],
        type_: Type,
        usage: Use,
        bounds: bool,
    ) -> Result<json::Index<json::Accessor>, ExportError> {
        let bytes = items
            .iter()
            .flatten()
            .flat_map(|f| f.to_le_bytes())
            .collect();
        let target = match usage {
            Use::Vertex => Some(Target::ArrayBuffer),
            Use::Other => None,
        };
        let view = self.view(bytes, target)?;
        let bounds = bounds.then(|| min_max(items));
        self.accessor(view, items.len(), ComponentType::F32, type_, bounds)
    }

    /// Like [`Self::floats`] for a morph target delta stored sparsely: an accessor without a buffer
    /// view (all zeros) whose nonzero elements are substituted by a glTF `sparse` block (u32 indices,
    /// then the values). An all-zero array substitutes its first element (with zero), as glTF readers
    /// want every accessor to have data of some kind.
    pub(super) fn sparse_floats<const N: usize>(
        &mut self,
        items: &[[f32; N]],
        type_: Type,
        bounds: bool,
    ) -> Result<json::Index<json::Accessor>, ExportError> {
        let mut nonzero: Vec<usize> = (0..items.len())
            .filter(|&i| items[i].iter().any(|c| c.to_bits() != 0))
            .collect();
        if nonzero.is_empty() && !items.is_empty() {
            nonzero.push(0);
        }
        let sparse = if nonzero.is_empty() {
            None
        } else {
            let mut indices = Vec::with_capacity(4 * nonzero.len());
            for &i in &nonzero {
                let i = u32::try_from(i).map_err(|_| ExportError::TooLarge {
                    what: "sparse index".into(),
                })?;
                indices.extend(i.to_le_bytes());
            }
            let values = nonzero
                .iter()
                .flat_map(|&i| items[i])
                .flat_map(|f| f.to_le_bytes())
                .collect();
            let indices = self.view(indices, None)?;
            let values = self.view(values, None)?;
            Some(json::accessor::sparse::Sparse {
                count: USize64(nonzero.len() as u64),
                indices: json::accessor::sparse::Indices {
                    buffer_view: indices,
                    byte_offset: USize64(0),
                    component_type: Checked::Valid(json::accessor::IndexComponentType(
                        ComponentType::U32,
                    )),
                    extensions: None,
                    extras: None,
                },
                values: json::accessor::sparse::Values {
                    buffer_view: values,
                    byte_offset: USize64(0),
                    extensions: None,
                    extras: None,
                },
                extensions: None,
                extras: None,
            })
        };
        let accessor = index(self.accessors.len(), "accessors")?;
        let (min, max) = bounds.then(|| min_max(items)).unzip();
        self.accessors.push(json::Accessor {
            buffer_view: None,
            byte_offset: None,
            count: USize64(items.len() as u64),
            component_type: Checked::Valid(GenericComponentType(ComponentType::F32)),
            extensions: None,
            extras: None,
            type_: Checked::Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse,
        });
        Ok(accessor)
    }

    /// A `JOINTS_0` accessor: four u16 per vertex.
    pub(super) fn joints(
        &mut self,
        items: &[[u16; 4]],
    ) -> Result<json::Index<json::Accessor>, ExportError> {
        let bytes = items
            .iter()
            .flatten()
            .flat_map(|j| j.to_le_bytes())
            .collect();
        let view = self.view(bytes, Some(Target::ArrayBuffer))?;
        self.accessor(view, items.len(), ComponentType::U16, Type::Vec4, None)
    }

    /// A triangle index accessor: u16 when every index fits below 65535 (the primitive
    /// restart value, which glTF forbids as an index), else u32.
    pub(super) fn indices(
        &mut self,
        indices: &[u32],
        vertex_count: usize,
    ) -> Result<json::Index<json::Accessor>, ExportError> {
        let (bytes, component) = if vertex_count <= usize::from(u16::MAX) {
            let bytes = indices
                .iter()
                .flat_map(|&i| (i as u16).to_le_bytes())
                .collect();
            (bytes, ComponentType::U16)
        } else {
            let bytes = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
            (bytes, ComponentType::U32)
        };
        let view = self.view(bytes, Some(Target::ElementArrayBuffer))?;
        self.accessor(view, indices.len(), component, Type::Scalar, None)
    }
}

/// Per-component minimum and maximum, as JSON arrays of the exact f32 values.
fn min_max<const N: usize>(items: &[[f32; N]]) -> (Value, Value) {
    let mut min = [f32::INFINITY; N];
    let mut max = [f32::NEG_INFINITY; N];
    for item in items {
        for c in 0..N {
            min[c] = min[c].min(item[c]);
            max[c] = max[c].max(item[c]);
        }
    }
    if items.is_empty() {
        (min, max) = ([0.0; N], [0.0; N]);
    }
    let array = |v: [f32; N]| Value::Array(v.iter().map(|&f| Value::from(f)).collect());
    (array(min), array(max))
}
