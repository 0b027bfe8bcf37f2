//! Bounds-checked reading of glTF accessors (dense, strided and sparse).
//!
//! The `gltf` crate's `Reader` slices buffers without checking and can panic on hostile
//! files, so every read here checks `count × stride` against the buffer view and the buffer
//! before it touches a byte, and every allocation is charged against a budget tied to the
//! input size (see [`AccessorReader::new`]).

use std::borrow::Cow;
use std::cell::Cell;

use gltf::json;
use gltf::json::accessor::{ComponentType, Type};
use gltf::json::validation::Checked;

use super::error::{ErrorContext, ImportError, ImportErrorKind};

/// Decoded bytes the importer may allocate beyond the budget scaled from the input size.
const BASE_BUDGET_BYTES: u64 = 64 << 20;
/// How many decoded bytes one input byte may turn into (u8 → f32 is 4; reuse of one buffer
/// view by several accessors is allowed up to this factor).
const BUDGET_PER_INPUT_BYTE: u64 = 32;

/// How an accessor's elements are laid out in its buffer view.
#[derive(Clone, Copy, Debug)]
struct Layout {
    component: ComponentType,
    component_size: usize,
    normalized: bool,
    /// Components per element (1 for SCALAR ... 16 for MAT4).
    components: usize,
    /// Rows per matrix column, or `components` for non-matrix types.
    rows: usize,
    /// Bytes per element including matrix column padding.
    element_size: usize,
}

impl Layout {
    fn new(component: ComponentType, type_: Type, normalized: bool) -> Self {
        let component_size: usize = match component {
            ComponentType::I8 | ComponentType::U8 => 1,
            ComponentType::I16 | ComponentType::U16 => 2,
            ComponentType::U32 | ComponentType::F32 => 4,
        };
        let (components, rows) = match type_ {
            Type::Scalar => (1, 1),
            Type::Vec2 => (2, 2),
            Type::Vec3 => (3, 3),
            Type::Vec4 => (4, 4),
            Type::Mat2 => (4, 2),
            Type::Mat3 => (9, 3),
            Type::Mat4 => (16, 4),
        };
        let columns = components / rows;
        // Matrix columns start on 4-byte boundaries (glTF 2.0, section 3.6.2.4).
        let column_size = if columns > 1 {
            (rows * component_size).next_multiple_of(4)
        } else {
            rows * component_size
        };
        Self {
            component,
            component_size,
            normalized,
            components,
            rows,
            element_size: columns * column_size,
        }
    }

    /// Byte offset of component `c` inside an element.
    fn component_offset(&self, c: usize) -> usize {
        let columns = self.components / self.rows;
        if columns > 1 {
            let column_size = (self.rows * self.component_size).next_multiple_of(4);
            (c / self.rows) * column_size + (c % self.rows) * self.component_size
        } else {
            c * self.component_size
        }
    }
}

/// A component value as read from the buffer.
trait Component: Copy + Default {
    /// Converts raw bytes of `layout.component` type; `None` if this target type cannot hold it.
    fn decode(bytes: &[u8], layout: &Layout) -> Option<Self>;
    /// What this reader accepts, for error messages.
    const EXPECTS: &'static str;
    /// Whether a component type can be read as `Self`.
    fn accepts(component: ComponentType) -> bool;
}

impl Component for f32 {
    const EXPECTS: &'static str = "a float or integer component type";

    fn accepts(_: ComponentType) -> bool {
        true
    }

    fn decode(bytes: &[u8], layout: &Layout) -> Option<Self> {
        let n = layout.normalized;
        Some(match layout.component {
            ComponentType::F32 => f32::from_le_bytes(bytes.try_into().ok()?),
            ComponentType::U8 => {
                let v = f32::from(bytes[0]);
                if n { v / 255.0 } else { v }
            }
            ComponentType::I8 => {
                let v = f32::from(bytes[0] as i8);
                if n { (v / 127.0).max(-1.0) } else { v }
            }
            ComponentType::U16 => {
                let v = f32::from(u16::from_le_bytes(bytes.try_into().ok()?));
                if n { v / 65535.0 } else { v }
            }
            ComponentType::I16 => {
                let v = f32::from(i16::from_le_bytes(bytes.try_into().ok()?));
                if n { (v / 32767.0).max(-1.0) } else { v }
            }
            ComponentType::U32 => u32::from_le_bytes(bytes.try_into().ok()?) as f32,
        })
    }
}

impl Component for u32 {
    const EXPECTS: &'static str = "an unsigned integer component type (5121, 5123 or 5125)";

    fn accepts(component: ComponentType) -> bool {
        matches!(
            component,
            ComponentType::U8 | ComponentType::U16 | ComponentType::U32
        )
    }

    fn decode(bytes: &[u8], layout: &Layout) -> Option<Self> {
        Some(match layout.component {
            ComponentType::U8 => u32::from(bytes[0]),
            ComponentType::U16 => u32::from(u16::from_le_bytes(bytes.try_into().ok()?)),
            ComponentType::U32 => u32::from_le_bytes(bytes.try_into().ok()?),
            _ => return None,
        })
    }
}

/// Reads accessors of one document with bounds checks and an allocation budget.
pub(crate) struct AccessorReader<'r> {
    root: &'r json::Root,
    buffers: &'r [Cow<'r, [u8]>],
    ctx: ErrorContext<'r>,
    budget_left: Cell<u64>,
}

impl<'r> AccessorReader<'r> {
    /// A reader over `buffers` (indexed like `root.buffers`). The decoded data it will hand
    /// out in total is capped at 64 MiB plus 32 bytes per input byte, so an accessor reused
    /// many times or a sparse accessor with a huge count and no data cannot exhaust memory.
    pub(crate) fn new(
        root: &'r json::Root,
        buffers: &'r [Cow<'r, [u8]>],
        input_bytes: u64,
        ctx: ErrorContext<'r>,
    ) -> Self {
        let budget =
            BASE_BUDGET_BYTES.saturating_add(input_bytes.saturating_mul(BUDGET_PER_INPUT_BYTE));
        Self {
            root,
            buffers,
            ctx,
            budget_left: Cell::new(budget),
        }
    }

    /// The number of elements accessor `index` declares, checked to fit in memory terms.
    pub(crate) fn count(&self, index: usize, what: &str) -> Result<usize, ImportError> {
        let accessor = self.accessor(index, what)?;
        usize::try_from(accessor.count.0).map_err(|_| {
            self.error(
                index,
                what,
                ImportErrorKind::OutOfBounds("count does not fit in memory".into()),
            )
        })
    }

    /// Reads accessor `index` as floats with `N` components per element (normalized integers
    /// become 0..1 or -1..1, other integers their value). Non-finite values are an error.
    /// `what` names the accessor's role for error messages, e.g. "POSITION of mesh 'Cube'
    /// primitive 0"; `expected_count` is checked before anything is read.
    pub(crate) fn floats<const N: usize>(
        &self,
        index: usize,
        what: &str,
        expected_count: Option<usize>,
    ) -> Result<Vec<[f32; N]>, ImportError> {
        let values = self.read::<f32, N>(index, what, expected_count)?;
        if let Some(element) = values.iter().position(|v| v.iter().any(|c| !c.is_finite())) {
            return Err(self.error(
                index,
                what,
                ImportErrorKind::Invalid(format!("element {element} is not a finite number")),
            ));
        }
        Ok(values)
    }

    /// Reads accessor `index` as unsigned integers with `N` components (u8, u16 or u32).
    pub(crate) fn uints<const N: usize>(
        &self,
        index: usize,
        what: &str,
        expected_count: Option<usize>,
    ) -> Result<Vec<[u32; N]>, ImportError> {
        self.read::<u32, N>(index, what, expected_count)
    }

    fn accessor(&self, index: usize, what: &str) -> Result<&'r json::Accessor, ImportError> {
        self.root.accessors.get(index).ok_or_else(|| {
            self.error(
                index,
                what,
                ImportErrorKind::Validation("no such accessor".into()),
            )
        })
    }

    fn error(&self, index: usize, what: &str, kind: ImportErrorKind) -> ImportError {
        let name = self
            .root
            .accessors
            .get(index)
            .and_then(|a| a.name.as_deref())
            .map(|name| format!(" {name:?}"))
            .unwrap_or_default();
        self.ctx
            .at(format_args!("accessor {index}{name} ({what})"), kind)
    }

    /// Charges `bytes` of memory the importer derives from accessor data (such as zero
    /// deltas for a target without POSITION) against the budget; `place` names the culprit.
    pub(crate) fn reserve(&self, place: &str, bytes: u64) -> Result<(), ImportError> {
        self.take_budget(bytes)
            .map_err(|kind| self.ctx.at(place, kind))
    }

    fn charge(&self, index: usize, what: &str, bytes: u64) -> Result<(), ImportError> {
        self.take_budget(bytes)
            .map_err(|kind| self.error(index, what, kind))
    }

    fn take_budget(&self, bytes: u64) -> Result<(), ImportErrorKind> {
        let left = self.budget_left.get();
        if bytes > left {
            return Err(ImportErrorKind::OutOfBounds(format!(
                "decoding it needs {bytes} more bytes of memory; the file is allowed \
                     {left} more (more data than its size can justify)"
            )));
        }
        self.budget_left.set(left - bytes);
        Ok(())
    }

    fn read<T: Component, const N: usize>(
        &self,
        index: usize,
        what: &str,
        expected_count: Option<usize>,
    ) -> Result<Vec<[T; N]>, ImportError> {
        let err = |kind| self.error(index, what, kind);
        let accessor = self.accessor(index, what)?;
        let (Checked::Valid(component), Checked::Valid(type_)) =
            (&accessor.component_type, &accessor.type_)
        else {
            return Err(err(ImportErrorKind::Validation(
                "invalid componentType or type".into(),
            )));
        };
        let layout = Layout::new(component.0, *type_, accessor.normalized);
        if layout.components != N {
            return Err(err(ImportErrorKind::Invalid(format!(
                "has type {type_:?} ({} components), expected {N} components",
                layout.components
            ))));
        }
        if !T::accepts(layout.component) {
            return Err(err(ImportErrorKind::Invalid(format!(
                "has component type {:?}, expected {}",
                layout.component,
                T::EXPECTS
            ))));
        }
        let count = self.count(index, what)?;
        if let Some(expected) = expected_count
            && count != expected
        {
            return Err(err(ImportErrorKind::Invalid(format!(
                "has {count} elements, expected {expected}"
            ))));
        }
        let decoded_bytes = (count as u64).saturating_mul((N * size_of::<T>()) as u64);
        let mut out = match accessor.buffer_view {
            Some(view) => {
                let (data, stride) = self.view_bytes(view.value(), &layout, index, what)?;
                let offset = accessor.byte_offset.map_or(0, |o| o.0);
                let needed = if count == 0 {
                    0
                } else {
                    (stride as u64)
                        .checked_mul(count as u64 - 1)
                        .and_then(|n| n.checked_add(layout.element_size as u64))
                        .and_then(|n| n.checked_add(offset))
                        .unwrap_or(u64::MAX)
                };
                if needed > data.len() as u64 {
                    return Err(err(ImportErrorKind::OutOfBounds(format!(
                        "{count} elements of {} bytes at stride {stride} from byteOffset \
                         {offset} need {needed} bytes, but buffer view {} holds {}",
                        layout.element_size,
                        view.value(),
                        data.len()
                    ))));
                }
                self.charge(index, what, decoded_bytes)?;
                let offset = offset as usize; // <= data.len()
                let mut out = Vec::with_capacity(count);
                for i in 0..count {
                    let start = offset + i * stride;
                    out.push(decode_element::<T, N>(data, start, &layout).ok_or_else(|| {
                        err(ImportErrorKind::OutOfBounds(format!(
                            "element {i} lies outside its buffer view"
                        )))
                    })?);
                }
                out
            }
            None => {
                // No bufferView: all zeros, possibly with sparse substitutions below.
                self.charge(index, what, decoded_bytes)?;
                vec![[T::default(); N]; count]
            }
        };
        if let Some(sparse) = &accessor.sparse {
            self.apply_sparse(sparse, &layout, &mut out, index, what)?;
        }
        Ok(out)
    }

    /// The bytes of buffer view `view`, checked against its buffer, and the element stride.
    fn view_bytes(
        &self,
        view: usize,
        layout: &Layout,
        index: usize,
        what: &str,
    ) -> Result<(&'r [u8], usize), ImportError> {
        let err = |kind| self.error(index, what, kind);
        let json_view = self.root.buffer_views.get(view).ok_or_else(|| {
            err(ImportErrorKind::Validation(format!(
                "buffer view {view} does not exist"
            )))
        })?;
        let buffer = json_view.buffer.value();
        let bytes = self.buffers.get(buffer).ok_or_else(|| {
            err(ImportErrorKind::Validation(format!(
                "buffer view {view} names buffer {buffer}, which does not exist"
            )))
        })?;
        let start = json_view.byte_offset.map_or(0, |o| o.0);
        let length = json_view.byte_length.0;
        let end = start.saturating_add(length);
        if end > bytes.len() as u64 {
            return Err(err(ImportErrorKind::OutOfBounds(format!(
                "buffer view {view} spans bytes {start}..{end}, but buffer {buffer} holds {}",
                bytes.len()
            ))));
        }
        let data = &bytes[start as usize..end as usize];
        let stride = match json_view.byte_stride {
            Some(stride) if stride.0 < layout.element_size => {
                return Err(err(ImportErrorKind::Invalid(format!(
                    "buffer view {view} has byteStride {}, smaller than the {}-byte element",
                    stride.0, layout.element_size
                ))));
            }
            Some(stride) => stride.0,
            None => layout.element_size,
        };
        Ok((data, stride))
    }

    fn apply_sparse<T: Component, const N: usize>(
        &self,
        sparse: &json::accessor::sparse::Sparse,
        layout: &Layout,
        out: &mut [[T; N]],
        index: usize,
        what: &str,
    ) -> Result<(), ImportError> {
        let err = |kind| self.error(index, what, kind);
        let count = usize::try_from(sparse.count.0).unwrap_or(usize::MAX);
        if count > out.len() {
            return Err(err(ImportErrorKind::Invalid(format!(
                "sparse count {} exceeds the accessor count {}",
                sparse.count.0,
                out.len()
            ))));
        }
        let Checked::Valid(index_type) = &sparse.indices.component_type else {
            return Err(err(ImportErrorKind::Validation(
                "invalid sparse index component type".into(),
            )));
        };
        let index_layout = Layout::new(index_type.0, Type::Scalar, false);
        let (index_data, _) = self.view_bytes(
            sparse.indices.buffer_view.value(),
            &index_layout,
            index,
            what,
        )?;
        let (value_data, _) =
            self.view_bytes(sparse.values.buffer_view.value(), layout, index, what)?;
        let index_offset = sparse.indices.byte_offset.0;
        let value_offset = sparse.values.byte_offset.0;
        let fits = |offset: u64, size: usize, data: &[u8]| {
            (count as u64)
                .checked_mul(size as u64)
                .and_then(|n| n.checked_add(offset))
                .is_some_and(|end| end <= data.len() as u64)
        };
        if !fits(index_offset, index_layout.element_size, index_data) {
            return Err(err(ImportErrorKind::OutOfBounds(format!(
                "{count} sparse indices from byteOffset {index_offset} overrun their buffer view ({} bytes)",
                index_data.len()
            ))));
        }
        if !fits(value_offset, layout.element_size, value_data) {
            return Err(err(ImportErrorKind::OutOfBounds(format!(
                "{count} sparse values from byteOffset {value_offset} overrun their buffer view ({} bytes)",
                value_data.len()
            ))));
        }
        let (index_offset, value_offset) = (index_offset as usize, value_offset as usize);
        for k in 0..count {
            let start = index_offset + k * index_layout.element_size;
            let target = decode_element::<u32, 1>(index_data, start, &index_layout)
                .map(|[i]| i as usize)
                .ok_or_else(|| {
                    err(ImportErrorKind::OutOfBounds(format!(
                        "sparse index {k} lies outside its buffer view"
                    )))
                })?;
            let len = out.len();
            let slot = out.get_mut(target).ok_or_else(|| {
                err(ImportErrorKind::OutOfBounds(format!(
                    "sparse index {k} is {target}, but the accessor has {len} elements"
                )))
            })?;
            let start = value_offset + k * layout.element_size;
            *slot = decode_element::<T, N>(value_data, start, layout).ok_or_else(|| {
                err(ImportErrorKind::OutOfBounds(format!(
                    "sparse value {k} lies outside its buffer view"
                )))
            })?;
        }
        Ok(())
    }
}

/// Decodes the element starting at byte `start` of `data`; `None` if any byte is outside.
fn decode_element<T: Component, const N: usize>(
    data: &[u8],
    start: usize,
    layout: &Layout,
) -> Option<[T; N]> {
    let mut element = [T::default(); N];
    for (c, slot) in element.iter_mut().enumerate() {
        let at = start.checked_add(layout.component_offset(c))?;
        let bytes = data.get(at..at.checked_add(layout.component_size)?)?;
        *slot = T::decode(bytes, layout)?;
    }
    Some(element)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    /// One buffer of `bytes` and the given views and accessors.
    fn root(bytes: usize, views: &str, accessors: &str) -> json::Root {
        let text = format!(
            r#"{{"asset": {{"version": "2.0"}}, "buffers": [{{"byteLength": {bytes}}}],
                "bufferViews": {views}, "accessors": {accessors}}}"#
        );
        json::deserialize::from_str(&text).unwrap()
    }

    fn read_floats<const N: usize>(
        root: &json::Root,
        bytes: Vec<u8>,
    ) -> Result<Vec<[f32; N]>, ImportError> {
        let buffers = [Cow::Owned(bytes)];
        let reader = AccessorReader::new(root, &buffers, 0, ErrorContext::new("t.glb"));
        reader.floats::<N>(0, "test", None)
    }

    #[test]
    fn normalized_integers() {
        let bytes = vec![0, 127, 128, 255];
        let doc = |component: u32| {
            root(
                4,
                r#"[{"buffer": 0, "byteLength": 4}]"#,
                &format!(
                    r#"[{{"bufferView": 0, "componentType": {component}, "normalized": true, "count": 1, "type": "VEC4"}}]"#
                ),
            )
        };
        let u8s = read_floats::<4>(&doc(5121), bytes.clone()).unwrap();
        assert_eq!(u8s[0], [0.0, 127.0 / 255.0, 128.0 / 255.0, 1.0]);
        let i8s = read_floats::<4>(&doc(5120), bytes).unwrap();
        assert_eq!(i8s[0], [0.0, 1.0, -1.0, -1.0 / 127.0]);
        let u16s = root(
            4,
            r#"[{"buffer": 0, "byteLength": 4}]"#,
            r#"[{"bufferView": 0, "componentType": 5123, "normalized": true, "count": 1, "type": "VEC2"}]"#,
        );
        let got = read_floats::<2>(&u16s, [0xff, 0xff, 0x00, 0x80].to_vec()).unwrap();
        assert_eq!(got[0], [1.0, 32768.0 / 65535.0]);
    }

    #[test]
    fn interleaved_stride() {
        // Two VEC2 f32 elements at a 12-byte stride (4 bytes of other data between them).
        let mut bytes = Vec::new();
        for v in [1.0f32, 2.0, 99.0, 3.0, 4.0, 99.0] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        let doc = root(
            24,
            r#"[{"buffer": 0, "byteLength": 20, "byteStride": 12}]"#,
            r#"[{"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC2"}]"#,
        );
        assert_eq!(
            read_floats::<2>(&doc, bytes).unwrap(),
            [[1.0, 2.0], [3.0, 4.0]]
        );
    }

    #[test]
    fn matrix_columns_are_padded() {
        // A MAT2 of u8: each 2-byte column padded to 4 bytes.
        let doc = root(
            8,
            r#"[{"buffer": 0, "byteLength": 8}]"#,
            r#"[{"bufferView": 0, "componentType": 5121, "count": 1, "type": "MAT2"}]"#,
        );
        let got = read_floats::<4>(&doc, vec![1, 2, 0, 0, 3, 4, 0, 0]).unwrap();
        assert_eq!(got[0], [1.0, 2.0, 3.0, 4.0]);
        assert_eq!(
            Layout::new(ComponentType::I16, Type::Mat3, false).element_size,
            24
        );
        assert_eq!(
            Layout::new(ComponentType::F32, Type::Mat4, false).element_size,
            64
        );
    }

    #[test]
    fn wrong_shapes_and_non_finite_values_are_errors() {
        let doc = root(
            4,
            r#"[{"buffer": 0, "byteLength": 4}]"#,
            r#"[{"bufferView": 0, "componentType": 5126, "count": 1, "type": "SCALAR"}]"#,
        );
        let err = read_floats::<3>(&doc, vec![0; 4]).unwrap_err().to_string();
        assert!(
            err.contains("accessor 0 (test)") && err.contains("expected 3 components"),
            "{err}"
        );
        let err = read_floats::<1>(&doc, f32::NAN.to_le_bytes().to_vec())
            .unwrap_err()
            .to_string();
        assert!(err.contains("not a finite number"), "{err}");
        let buffers = [Cow::Owned(vec![0; 4])];
        let reader = AccessorReader::new(&doc, &buffers, 0, ErrorContext::new("t.glb"));
        let err = reader
            .uints::<1>(0, "indices", None)
            .unwrap_err()
            .to_string();
        assert!(err.contains("unsigned integer"), "{err}");
    }

    #[test]
    fn budget_stops_reuse_bombs() {
        // One small accessor read far more often than its file size can justify.
        let doc = root(
            4096,
            r#"[{"buffer": 0, "byteLength": 4096}]"#,
            r#"[{"bufferView": 0, "componentType": 5121, "count": 4096, "type": "SCALAR"}]"#,
        );
        let buffers = [Cow::Owned(vec![0; 4096])];
        let reader = AccessorReader::new(&doc, &buffers, 4096, ErrorContext::new("t.glb"));
        let reads = (0..10_000)
            .take_while(|_| reader.floats::<1>(0, "x", None).is_ok())
            .count();
        // 64 MiB + 32 × 4 KiB of budget at 16 KiB per read.
        assert_eq!(reads, ((64 << 20) + 32 * 4096) / (4096 * 4));
    }
}
