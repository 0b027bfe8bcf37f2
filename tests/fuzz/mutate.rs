//! Mutations of seed inputs: bit flips, interesting bytes, truncations, splices, deletions,
//! repetitions, and replacements of numbers (JSON/CSV text) and of little-endian counts (GLB binary).

use posespace::interp::SplitMix64;

/// A seeded random source for mutations.
pub struct Rng(SplitMix64);

impl Rng {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        Self(SplitMix64::new(seed))
    }

    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.0.next_u64() % n.max(1) as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Numbers that break parsers and allocators: overflows, huge counts, negative, NaN, denormals.
const NUMBERS: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e309",
    "1e-320",
    "NaN",
    "inf",
    "4294967295",
    "4294967296",
    "2147483648",
    "18446744073709551615",
    "99999999999999999999999",
    "65535",
    "0.5",
    "-0",
    "1e18",
    "3e17",
];

/// Little-endian words for binary fields (GLB lengths, chunk sizes).
const WORDS: &[u32] = &[
    0,
    1,
    0x7FFF_FFFF,
    0xFFFF_FFFF,
    0x8000_0000,
    0x1000_0000,
    0xFFFF,
];

const BYTES: &[u8] = b"\0\xff\x7f\x80\"{}[],:\n#-.e0 \\";

/// One to four stacked mutations of `seed`, some splicing in pieces of `other`.
pub fn mutate(seed: &[u8], other: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut data = seed.to_vec();
    for _ in 0..=rng.below(4) {
        mutate_once(&mut data, other, rng);
    }
    data
}

fn mutate_once(data: &mut Vec<u8>, other: &[u8], rng: &mut Rng) {
    if data.is_empty() {
        data.extend_from_slice(&other[..other.len().min(64)]);
        return;
    }
    let at = rng.below(data.len());
    match rng.below(10) {
        0 => {
            for _ in 0..=rng.below(8) {
                let i = rng.below(data.len());
                data[i] ^= 1 << rng.below(8);
            }
        }
        1 => data[at] = *rng.pick(BYTES),
        2 => data.truncate(at),
        3 if !other.is_empty() => {
            let from = rng.below(other.len());
            let len = rng.below(256).min(other.len() - from);
            let chunk = other[from..from + len].to_vec();
            data.splice(at..at, chunk);
        }
        4 => {
            let end = (at + 1 + rng.below(64)).min(data.len());
            data.drain(at..end);
        }
        5 => {
            let end = (at + 1 + rng.below(64)).min(data.len());
            let chunk = data[at..end].to_vec();
            for _ in 0..=rng.below(8) {
                data.splice(at..at, chunk.iter().copied());
            }
        }
        6 | 7 => replace_number(data, at, rng),
        _ => {
            let word = *rng.pick(WORDS);
            let i = (at / 4) * 4;
            if i + 4 <= data.len() {
                data[i..i + 4].copy_from_slice(&word.to_le_bytes());
            }
        }
    }
}

/// Replaces the first number at or after `at` (a run of digits, sign, point, exponent) with one of
/// [`NUMBERS`]; inserts one when there is none.
fn replace_number(data: &mut Vec<u8>, at: usize, rng: &mut Rng) {
    let number = |b: u8| b.is_ascii_digit() || matches!(b, b'-' | b'+' | b'.' | b'e' | b'E');
    let Some(start) = (at..data.len()).find(|&i| data[i].is_ascii_digit()) else {
        data.splice(at..at, rng.pick(NUMBERS).bytes());
        return;
    };
    let start = (0..=start)
        .rev()
        .take_while(|&i| number(data[i]))
        .last()
        .unwrap_or(start);
    let end = (start..data.len())
        .find(|&i| !number(data[i]))
        .unwrap_or(data.len());
    data.splice(start..end, rng.pick(NUMBERS).bytes());
}
