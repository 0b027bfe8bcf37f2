//! Turning triangle strips and fans into triangle lists.

/// The triangle list of a strip, keeping every triangle's winding (glTF 2.0, section 3.7.2.1:
/// triangle `i` is `p[i], p[i + 1 + i % 2], p[i + 2 - i % 2]`).
pub(crate) fn strip_to_list(strip: &[u32]) -> Vec<u32> {
    let mut out = Vec::with_capacity(strip.len().saturating_sub(2) * 3);
    for (i, w) in strip.windows(3).enumerate() {
        if i % 2 == 0 {
            out.extend_from_slice(&[w[0], w[1], w[2]]);
        } else {
            out.extend_from_slice(&[w[0], w[2], w[1]]);
        }
    }
    out
}

/// The triangle list of a fan: triangle `i` is `p[i + 1], p[i + 2], p[0]`.
pub(crate) fn fan_to_list(fan: &[u32]) -> Vec<u32> {
    let Some((&hub, rim)) = fan.split_first() else {
        return Vec::new();
    };
    let mut out = Vec::with_capacity(rim.len().saturating_sub(1) * 3);
    for w in rim.windows(2) {
        out.extend_from_slice(&[w[0], w[1], hub]);
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn strip_alternates_winding() {
        assert_eq!(strip_to_list(&[0, 1, 2, 3, 4]), [0, 1, 2, 1, 3, 2, 2, 3, 4]);
        assert!(strip_to_list(&[0, 1]).is_empty());
    }

    #[test]
    fn fan_shares_the_hub() {
        assert_eq!(fan_to_list(&[0, 1, 2, 3]), [1, 2, 0, 2, 3, 0]);
        assert!(fan_to_list(&[]).is_empty());
        assert!(fan_to_list(&[5, 6]).is_empty());
    }
}
