//! Splitting a binary glTF (GLB) container into its JSON and BIN chunks.
//!
//! Written here rather than taken from the `gltf` crate because its GLB reader subtracts
//! before checking and panics (in debug builds) on a header length under 12 bytes.

/// The chunks of a GLB file, borrowed from its bytes.
#[derive(Debug)]
pub(crate) struct GlbChunks<'a> {
    /// The JSON chunk.
    pub json: &'a [u8],
    /// The BIN chunk, if present.
    pub bin: Option<&'a [u8]>,
}

const HEADER_LEN: usize = 12;
const CHUNK_HEADER_LEN: usize = 8;
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// Whether `bytes` starts like a GLB file (the `glTF` magic).
pub(crate) fn is_glb(bytes: &[u8]) -> bool {
    bytes.starts_with(b"glTF")
}

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let chunk: [u8; 4] = bytes.get(at..at.checked_add(4)?)?.try_into().ok()?;
    Some(u32::from_le_bytes(chunk))
}

/// Splits a GLB file. Chunks of unknown type are skipped, as the spec asks; a second JSON or
/// BIN chunk is an error. Trailing bytes past the header's declared length are ignored.
pub(crate) fn split(bytes: &[u8]) -> Result<GlbChunks<'_>, String> {
    if bytes.len() < HEADER_LEN {
        return Err(format!(
            "file is {} bytes, shorter than the 12-byte GLB header",
            bytes.len()
        ));
    }
    if !is_glb(bytes) {
        return Err("missing the glTF magic".to_owned());
    }
    let version = u32_at(bytes, 4).unwrap_or(0);
    if version != 2 {
        return Err(format!(
            "GLB version {version}, only version 2 is supported"
        ));
    }
    let declared = u32_at(bytes, 8).unwrap_or(0) as usize;
    if declared < HEADER_LEN {
        return Err(format!(
            "header declares a total length of {declared} bytes"
        ));
    }
    if declared > bytes.len() {
        return Err(format!(
            "truncated: header declares {declared} bytes, file has {}",
            bytes.len()
        ));
    }
    let bytes = &bytes[..declared];

    let mut json = None;
    let mut bin = None;
    let mut at = HEADER_LEN;
    let mut index = 0usize;
    while at < bytes.len() {
        let (Some(length), Some(kind)) = (u32_at(bytes, at), u32_at(bytes, at + 4)) else {
            return Err(format!("chunk {index} header at byte {at} is cut off"));
        };
        let start = at + CHUNK_HEADER_LEN;
        let end = start
            .checked_add(length as usize)
            .filter(|&end| end <= bytes.len())
            .ok_or_else(|| {
                format!(
                    "chunk {index} at byte {at} declares {length} bytes, only {} remain",
                    bytes.len().saturating_sub(start)
                )
            })?;
        let data = &bytes[start..end];
        match kind {
            CHUNK_JSON if index == 0 => json = Some(data),
            CHUNK_JSON => return Err(format!("chunk {index} is a second JSON chunk")),
            CHUNK_BIN if index == 1 => bin = Some(data),
            CHUNK_BIN => return Err(format!("chunk {index} is a BIN chunk out of place")),
            _ if index == 0 => return Err("the first chunk is not JSON".to_owned()),
            _ => {} // unknown chunk types must be ignored
        }
        at = end;
        index += 1;
    }
    let json = json.ok_or_else(|| "no JSON chunk".to_owned())?;
    Ok(GlbChunks { json, bin })
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn glb(chunks: &[(u32, &[u8])]) -> Vec<u8> {
        let mut body = Vec::new();
        for (kind, data) in chunks {
            body.extend_from_slice(&(data.len() as u32).to_le_bytes());
            body.extend_from_slice(&kind.to_le_bytes());
            body.extend_from_slice(data);
        }
        let mut out = b"glTF".to_vec();
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&((body.len() + 12) as u32).to_le_bytes());
        out.extend_from_slice(&body);
        out
    }

    #[test]
    fn splits_json_and_bin() {
        let file = glb(&[(CHUNK_JSON, b"{}  "), (CHUNK_BIN, &[1, 2, 3, 4])]);
        let chunks = split(&file).unwrap();
        assert_eq!(chunks.json, b"{}  ");
        assert_eq!(chunks.bin, Some(&[1u8, 2, 3, 4][..]));
    }

    #[test]
    fn skips_unknown_chunks() {
        let file = glb(&[
            (CHUNK_JSON, b"{}  "),
            (CHUNK_BIN, &[9; 4]),
            (0x1234, &[0; 8]),
        ]);
        assert!(split(&file).unwrap().bin.is_some());
    }

    #[test]
    fn rejects_broken_headers() {
        let good = glb(&[(CHUNK_JSON, b"{}  ")]);
        let mut short_length = good.clone();
        short_length[8..12].copy_from_slice(&3u32.to_le_bytes());
        assert!(
            split(&short_length)
                .unwrap_err()
                .contains("total length of 3")
        );
        let mut version = good.clone();
        version[4] = 1;
        assert!(split(&version).is_err());
        for cut in 0..good.len() {
            assert!(split(&good[..cut]).is_err(), "cut at {cut}");
        }
        let bin_first = glb(&[(CHUNK_BIN, &[0; 4])]);
        assert!(split(&bin_first).is_err());
        let mut huge_chunk = good;
        huge_chunk[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(split(&huge_chunk).unwrap_err().contains("declares"));
    }
}
