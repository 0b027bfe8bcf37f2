//! Fetching the bytes of glTF buffers: the GLB BIN chunk, `data:` URIs and external files
//! inside the model's folder.

use std::borrow::Cow;
use std::io::Read as _;
use std::path::{Path, PathBuf};

use gltf::json;

use super::base64;
use super::error::{ErrorContext, ImportError, ImportErrorKind};

/// Where buffers without their own bytes come from.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BufferSources<'a> {
    /// The GLB BIN chunk, for the buffer without a URI.
    pub bin: Option<&'a [u8]>,
    /// The folder relative URIs resolve against; `None` refuses external files.
    pub base_dir: Option<&'a Path>,
}

/// Loads the buffers marked in `needed` (others stay empty), each cut to its declared
/// `byteLength`. A buffer that holds fewer bytes than it declares is an error.
pub(crate) fn load<'a>(
    root: &json::Root,
    needed: &[bool],
    sources: BufferSources<'a>,
    ctx: ErrorContext<'_>,
) -> Result<Vec<Cow<'a, [u8]>>, ImportError> {
    let mut out = Vec::with_capacity(root.buffers.len());
    for (index, buffer) in root.buffers.iter().enumerate() {
        if !needed.get(index).copied().unwrap_or(false) {
            out.push(Cow::Borrowed(&[][..]));
            continue;
        }
        let place = match &buffer.name {
            Some(name) => format!("buffer {index} ({name:?})"),
            None => format!("buffer {index}"),
        };
        let declared = buffer.byte_length.0;
        let bytes = match &buffer.uri {
            None if index == 0 => sources.bin.map(Cow::Borrowed).ok_or_else(|| {
                ctx.at(
                    &place,
                    ImportErrorKind::Invalid("has no URI and the file has no GLB BIN chunk".into()),
                )
            })?,
            None => {
                return Err(ctx.at(
                    &place,
                    ImportErrorKind::Invalid(
                        "has no URI; only buffer 0 may use the GLB BIN chunk".into(),
                    ),
                ));
            }
            Some(uri) => from_uri(uri, declared, sources.base_dir, ctx, &place)?,
        };
        let available = bytes.len() as u64;
        if available < declared {
            return Err(ctx.at(
                &place,
                ImportErrorKind::OutOfBounds(format!(
                    "declares byteLength {declared} but holds only {available} bytes"
                )),
            ));
        }
        let declared = declared as usize; // <= available, which is a usize
        out.push(match bytes {
            Cow::Borrowed(slice) => Cow::Borrowed(&slice[..declared]),
            Cow::Owned(mut vec) => {
                vec.truncate(declared);
                Cow::Owned(vec)
            }
        });
    }
    Ok(out)
}

fn from_uri<'a>(
    uri: &str,
    declared: u64,
    base_dir: Option<&Path>,
    ctx: ErrorContext<'_>,
    place: &str,
) -> Result<Cow<'a, [u8]>, ImportError> {
    if let Some(rest) = strip_prefix_ignore_case(uri, "data:") {
        let (header, payload) = rest.split_once(',').ok_or_else(|| {
            ctx.at(
                place,
                ImportErrorKind::Invalid("data URI without a comma".into()),
            )
        })?;
        if !header.to_ascii_lowercase().ends_with(";base64") {
            return Err(ctx.at(
                place,
                ImportErrorKind::Unsupported("data URIs must be base64-encoded".into()),
            ));
        }
        return base64::decode(payload).map(Cow::Owned).ok_or_else(|| {
            ctx.at(
                place,
                ImportErrorKind::Invalid("data URI is not valid base64".into()),
            )
        });
    }
    let path = resolve_relative(uri, base_dir).map_err(|kind| ctx.at(place, kind))?;
    read_bounded(&path, declared)
        .map(Cow::Owned)
        .map_err(|kind| ctx.at(place, kind))
}

fn strip_prefix_ignore_case<'s>(text: &'s str, prefix: &str) -> Option<&'s str> {
    let head = text.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| &text[prefix.len()..])
}

/// Turns a relative URI into a path inside `base_dir`, refusing anything that could reach
/// outside it: schemes, absolute paths, `..` segments and (after resolving links) any path
/// that does not lie under the folder.
pub(crate) fn resolve_relative(
    uri: &str,
    base_dir: Option<&Path>,
) -> Result<PathBuf, ImportErrorKind> {
    let refuse = |reason| ImportErrorKind::UnsafeUri {
        uri: uri.chars().take(200).collect(),
        reason,
    };
    let decoded = percent_decode(uri).ok_or_else(|| refuse("bad percent-encoding"))?;
    if decoded.is_empty() {
        return Err(refuse("empty URI"));
    }
    if decoded.contains('\0') {
        return Err(refuse("contains a NUL character"));
    }
    if decoded.starts_with('/') || decoded.starts_with('\\') {
        return Err(refuse(
            "absolute paths are not allowed; use a path relative to the model",
        ));
    }
    if decoded.contains(':') {
        return Err(refuse(
            "URI schemes and drive letters are not allowed, only data: URIs and relative paths",
        ));
    }
    if decoded.split(['/', '\\']).any(|segment| segment == "..") {
        return Err(refuse("'..' segments would leave the model's folder"));
    }
    let Some(base_dir) = base_dir else {
        return Err(ImportErrorKind::Unsupported(format!(
            "external buffer {uri:?} needs the model's folder, and none was given"
        )));
    };
    let joined = base_dir.join(decoded.replace('\\', "/"));
    let io = |path: &Path| {
        let path = path.to_owned();
        move |source| ImportErrorKind::Io { path, source }
    };
    let real_base = base_dir.canonicalize().map_err(io(base_dir))?;
    let real = joined.canonicalize().map_err(io(&joined))?;
    if !real.starts_with(&real_base) {
        return Err(refuse(
            "resolves (through a link) to a file outside the model's folder",
        ));
    }
    Ok(real)
}

/// Reads at most `limit` bytes of `path`, so a huge file cannot make us allocate more than the
/// buffer declares.
fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, ImportErrorKind> {
    let io = |source| ImportErrorKind::Io {
        path: path.to_owned(),
        source,
    };
    // A FIFO would block here forever and a device never ends: regular files only.
    let file = crate::fileio::open_regular(path).map_err(|e| io(e.into()))?;
    let on_disk = file.metadata().map_err(io)?.len();
    let mut bytes = Vec::with_capacity(on_disk.min(limit) as usize);
    file.take(limit).read_to_end(&mut bytes).map_err(io)?;
    Ok(bytes)
}

/// Decodes `%XX` escapes; `None` if an escape is malformed or the result is not UTF-8.
fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%20b.bin").unwrap(), "a b.bin");
        assert_eq!(percent_decode("%2e%2E").unwrap(), "..");
        assert!(percent_decode("bad%2").is_none());
        assert!(percent_decode("bad%zz").is_none());
    }

    #[test]
    fn refuses_escapes() {
        let dir = tempfile::tempdir().unwrap();
        for uri in [
            "../../etc/passwd",
            "sub/../../x.bin",
            "%2e%2e/x.bin",
            "..\\x.bin",
            "/etc/passwd",
            "\\\\server\\share\\x.bin",
            "C:/x.bin",
            "http://example.invalid/x.bin",
            "file:///etc/passwd",
            "",
        ] {
            let err = resolve_relative(uri, Some(dir.path())).unwrap_err();
            assert!(
                matches!(err, ImportErrorKind::UnsafeUri { .. }),
                "{uri:?}: {err}"
            );
        }
    }

    #[test]
    fn resolves_inside_the_folder() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        std::fs::write(dir.path().join("sub/my data.bin"), [1, 2, 3]).unwrap();
        let path = resolve_relative("sub/my%20data.bin", Some(dir.path())).unwrap();
        assert_eq!(read_bounded(&path, 2).unwrap(), [1, 2]);
        let missing = resolve_relative("nope.bin", Some(dir.path())).unwrap_err();
        assert!(matches!(missing, ImportErrorKind::Io { .. }));
        assert!(matches!(
            resolve_relative("x.bin", None).unwrap_err(),
            ImportErrorKind::Unsupported(_)
        ));
    }

    #[cfg(unix)]
    #[test]
    fn refuses_links_leaving_the_folder() {
        let outside = tempfile::tempdir().unwrap();
        std::fs::write(outside.path().join("secret.bin"), [7]).unwrap();
        let dir = tempfile::tempdir().unwrap();
        std::os::unix::fs::symlink(outside.path().join("secret.bin"), dir.path().join("l.bin"))
            .unwrap();
        let err = resolve_relative("l.bin", Some(dir.path())).unwrap_err();
        assert!(matches!(err, ImportErrorKind::UnsafeUri { .. }), "{err}");
    }
}
