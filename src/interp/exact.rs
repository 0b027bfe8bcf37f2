//! Exact determinant signs for the geometric predicates.
//!
//! Every finite `f64` is a dyadic rational, so a matrix built from differences of input coordinates (and
//! sums of their squares) can be scaled to integers without loss. The determinant is then evaluated with
//! fraction-free Gaussian elimination (Bareiss), in `i128` when a Hadamard bound proves it cannot
//! overflow and in arbitrary precision otherwise. Only reached when the floating-point filter in
//! [`super::predicates`] cannot decide, which happens for (nearly) degenerate input.

use num_bigint::BigInt;
use num_traits::{Signed, Zero};
use std::cmp::Ordering;

/// The sign of a determinant or of an orientation.
pub(crate) type Sign = Ordering;

/// An `f64` split into an integer mantissa and a power-of-two exponent: `value = mantissa * 2^exponent`.
#[derive(Clone, Copy, Debug)]
struct Dyadic {
    mantissa: i64,
    exponent: i32,
}

fn dyadic(x: f64) -> Dyadic {
    if x == 0.0 {
        return Dyadic {
            mantissa: 0,
            exponent: 0,
        };
    }
    let bits = x.to_bits();
    let negative = bits >> 63 == 1;
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = (bits & ((1u64 << 52) - 1)) as i64;
    let (mut mantissa, mut exponent) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1i64 << 52), biased - 1075)
    };
    let shift = mantissa.trailing_zeros() as i32;
    mantissa >>= shift;
    exponent += shift;
    Dyadic {
        mantissa: if negative { -mantissa } else { mantissa },
        exponent,
    }
}

/// Scales a set of finite `f64` values to integers sharing one power-of-two denominator.
fn to_common_integers(values: &[f64]) -> Vec<BigInt> {
    let parts: Vec<Dyadic> = values.iter().map(|&v| dyadic(v)).collect();
    let min_exponent = parts
        .iter()
        .filter(|p| p.mantissa != 0)
        .map(|p| p.exponent)
        .min()
        .unwrap_or(0);
    parts
        .iter()
        .map(|p| BigInt::from(p.mantissa) << ((p.exponent - min_exponent) as usize))
        .collect()
}

/// Exact sign of `det [p_j - p_0]_{j=1..k}` for `k + 1` points of dimension `k`.
pub(crate) fn orientation_sign(points: &[&[f64]]) -> Sign {
    let k = points.len() - 1;
    let flat: Vec<f64> = points.iter().flat_map(|p| p.iter().copied()).collect();
    let ints = to_common_integers(&flat);
    let mut m = Vec::with_capacity(k * k);
    for j in 1..=k {
        for c in 0..k {
            m.push(&ints[j * k + c] - &ints[c]);
        }
    }
    det_sign(m, k)
}

/// Exact sign of the lifted determinant `det [y_i - q, |y_i - q|^2]_{i=0..k}` for `k + 1` points `y_i`
/// and a query `q`, all of dimension `k`.
pub(crate) fn lifted_sign(points: &[&[f64]], q: &[f64]) -> Sign {
    let k = q.len();
    let mut flat: Vec<f64> = points.iter().flat_map(|p| p.iter().copied()).collect();
    flat.extend_from_slice(q);
    let ints = to_common_integers(&flat);
    let base = points.len() * k;
    let n = k + 1;
    let mut m = Vec::with_capacity(n * n);
    for i in 0..points.len() {
        let mut lift = BigInt::zero();
        for c in 0..k {
            let diff = &ints[i * k + c] - &ints[base + c];
            lift += &diff * &diff;
            m.push(diff);
        }
        m.push(lift);
    }
    det_sign(m, n)
}

/// Sign of the determinant of an `n × n` integer matrix (row-major).
fn det_sign(m: Vec<BigInt>, n: usize) -> Sign {
    if let Some(small) = to_small(&m, n) {
        return bareiss_i128(small, n);
    }
    bareiss_big(m, n)
}

/// Converts to `i128` when a Hadamard bound shows that Bareiss elimination cannot overflow: every
/// intermediate value is a minor (at most the bound) and every product of two minors fits.
fn to_small(m: &[BigInt], n: usize) -> Option<Vec<i128>> {
    let mut log2_bound = 0.0f64;
    for row in m.chunks(n) {
        let mut norm2 = 0.0f64;
        for v in row {
            let bits = v.bits() as f64;
            norm2 += 2f64.powf(2.0 * bits);
        }
        log2_bound += 0.5 * norm2.max(1.0).log2();
    }
    if log2_bound > 60.0 {
        return None;
    }
    m.iter()
        .map(|v| i128::try_from(v).ok())
        .collect::<Option<Vec<i128>>>()
}

fn bareiss_i128(mut m: Vec<i128>, n: usize) -> Sign {
    let mut negate = false;
    let mut previous: i128 = 1;
    for k in 0..n {
        if m[k * n + k] == 0 {
            let Some(swap) = (k + 1..n).find(|&r| m[r * n + k] != 0) else {
                return Ordering::Equal;
            };
            for c in 0..n {
                m.swap(k * n + c, swap * n + c);
            }
            negate = !negate;
        }
        let pivot = m[k * n + k];
        for i in k + 1..n {
            for j in k + 1..n {
                m[i * n + j] = (m[i * n + j] * pivot - m[i * n + k] * m[k * n + j]) / previous;
            }
            m[i * n + k] = 0;
        }
        previous = pivot;
    }
    let sign = m[n * n - 1].cmp(&0);
    if negate { sign.reverse() } else { sign }
}

fn bareiss_big(mut m: Vec<BigInt>, n: usize) -> Sign {
    let mut negate = false;
    let mut previous = BigInt::from(1);
    for k in 0..n {
        if m[k * n + k].is_zero() {
            let Some(swap) = (k + 1..n).find(|&r| !m[r * n + k].is_zero()) else {
                return Ordering::Equal;
            };
            for c in 0..n {
                m.swap(k * n + c, swap * n + c);
            }
            negate = !negate;
        }
        let pivot = m[k * n + k].clone();
        for i in k + 1..n {
            let factor = m[i * n + k].clone();
            for j in k + 1..n {
                let value = &m[i * n + j] * &pivot - &factor * &m[k * n + j];
                m[i * n + j] = value / &previous;
            }
            m[i * n + k] = BigInt::zero();
        }
        previous = pivot;
    }
    let last = &m[n * n - 1];
    let sign = if last.is_zero() {
        Ordering::Equal
    } else if last.is_positive() {
        Ordering::Greater
    } else {
        Ordering::Less
    };
    if negate { sign.reverse() } else { sign }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn dyadic_round_trips() {
        for x in [1.0, -0.5, 0.1, 3.75e-300, 5e-324, 1.0e300, 0.0] {
            let d = dyadic(x);
            let half = d.exponent / 2;
            let back = d.mantissa as f64 * 2f64.powi(half) * 2f64.powi(d.exponent - half);
            assert_eq!(back, x, "{x}");
        }
    }

    #[test]
    fn orientation_of_a_unit_triangle_and_its_mirror() {
        let a = [0.0, 0.0];
        let b = [1.0, 0.0];
        let c = [0.0, 1.0];
        assert_eq!(orientation_sign(&[&a, &b, &c]), Ordering::Greater);
        assert_eq!(orientation_sign(&[&a, &c, &b]), Ordering::Less);
        let on_line = [2.0, 0.0];
        assert_eq!(orientation_sign(&[&a, &b, &on_line]), Ordering::Equal);
    }

    #[test]
    fn lifted_sign_sees_exact_cocircularity_of_tiny_and_huge_values() {
        // Four corners of a square are co-circular whatever the scale, in both precisions.
        for s in [1e-200, 0.1, 3.0, 1e150] {
            let p = [[0.0, 0.0], [s, 0.0], [s, s]];
            let q = [0.0, s];
            let refs: Vec<&[f64]> = p.iter().map(|r| r.as_slice()).collect();
            assert_eq!(lifted_sign(&refs, &q), Ordering::Equal, "scale {s}");
            let inside = [0.5 * s, 0.25 * s];
            assert_ne!(lifted_sign(&refs, &inside), Ordering::Equal, "scale {s}");
        }
    }

    #[test]
    fn big_and_small_paths_agree() {
        let m: Vec<BigInt> = [3, 1, 4, 1, 5, 9, 2, 6, 5]
            .iter()
            .map(|&v| BigInt::from(v))
            .collect();
        let small: Vec<i128> = [3, 1, 4, 1, 5, 9, 2, 6, 5].to_vec();
        // det = 3(25-54) - 1(5-18) + 4(6-10) = -87 + 13 - 16 = -90
        assert_eq!(bareiss_big(m, 3), Ordering::Less);
        assert_eq!(bareiss_i128(small, 3), Ordering::Less);
    }
}
