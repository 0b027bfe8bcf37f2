//! Standard base64 decoding for `data:` URIs (the only place glTF uses base64).

/// Decodes standard-alphabet base64 (`A-Z a-z 0-9 + /`), with or without `=` padding.
/// ASCII whitespace is skipped, as some exporters wrap long URIs. Returns `None` on any
/// other character, on padding in the middle, or on a dangling single character.
pub(crate) fn decode(text: &str) -> Option<Vec<u8>> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3 + 3);
    let mut group = 0u32;
    let mut filled = 0u32;
    let mut padding = 0usize;
    for byte in text.bytes() {
        let value = match byte {
            b'A'..=b'Z' => byte - b'A',
            b'a'..=b'z' => byte - b'a' + 26,
            b'0'..=b'9' => byte - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            b'=' => {
                padding += 1;
                continue;
            }
            b' ' | b'\t' | b'\r' | b'\n' => continue,
            _ => return None,
        };
        if padding > 0 {
            return None; // data after padding
        }
        group = (group << 6) | u32::from(value);
        filled += 1;
        if filled == 4 {
            out.extend_from_slice(&group.to_be_bytes()[1..]);
            group = 0;
            filled = 0;
        }
    }
    match filled {
        0 => {}
        2 => out.push((group >> 4) as u8),
        3 => out.extend_from_slice(&((group >> 2) as u16).to_be_bytes()),
        _ => return None,
    }
    if padding > 2 {
        return None;
    }
    Some(out)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::decode;

    #[test]
    fn known_vectors() {
        // RFC 4648 section 10.
        let cases = [
            ("", ""),
            ("Zg==", "f"),
            ("Zm8=", "fo"),
            ("Zm9v", "foo"),
            ("Zm9vYg==", "foob"),
            ("Zm9vYmE=", "fooba"),
            ("Zm9vYmFy", "foobar"),
            ("Zm9vYmE", "fooba"),
            ("Zm9v\nYmFy", "foobar"),
        ];
        for (input, want) in cases {
            assert_eq!(decode(input).unwrap(), want.as_bytes(), "{input:?}");
        }
    }

    #[test]
    fn binary_bytes() {
        assert_eq!(decode("AAECA/3+/w==").unwrap(), [0, 1, 2, 3, 253, 254, 255]);
        assert_eq!(decode("+/+/").unwrap(), [0xfb, 0xff, 0xbf]);
    }

    #[test]
    fn rejects_garbage() {
        for bad in ["Z", "Zm9vY", "Zm-v", "Zg==Zg==", "Zg===", "Z\u{e9}"] {
            assert!(decode(bad).is_none(), "{bad:?}");
        }
    }
}
