//! The GLB container: a 12-byte header, the JSON chunk padded with spaces, the BIN chunk
//! padded with zeros, each chunk's length a multiple of 4.

use super::ExportError;

const MAGIC: &[u8; 4] = b"glTF";
const VERSION: u32 = 2;
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

fn chunk(out: &mut Vec<u8>, kind: u32, data: &[u8], pad: u8) -> Result<(), ExportError> {
    let padded = data.len().next_multiple_of(4);
    let length = u32::try_from(padded).map_err(|_| ExportError::TooLarge {
        what: "chunk".into(),
    })?;
    out.extend_from_slice(&length.to_le_bytes());
    out.extend_from_slice(&kind.to_le_bytes());
    out.extend_from_slice(data);
    out.resize(out.len() + (padded - data.len()), pad);
    Ok(())
}

/// The GLB file of `json` and `bin` (no BIN chunk when `bin` is empty).
pub(super) fn glb(json: &[u8], bin: &[u8]) -> Result<Vec<u8>, ExportError> {
    let mut out = Vec::with_capacity(12 + 8 + json.len() + 8 + bin.len() + 6);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    chunk(&mut out, CHUNK_JSON, json, b' ')?;
    if !bin.is_empty() {
        chunk(&mut out, CHUNK_BIN, bin, 0)?;
    }
    let total = u32::try_from(out.len()).map_err(|_| ExportError::TooLarge {
        what: "file".into(),
    })?;
    out[8..12].copy_from_slice(&total.to_le_bytes());
    Ok(out)
}
