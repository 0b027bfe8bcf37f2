//! Truncated and bit-flipped real models: every case returns (an error naming the file or
//! a result), and nothing panics. The parser runs directly in the test, so a panic fails it.

use posespace::mesh::import_gltf_slice;

use super::support::{Rng, listed_models, models_dir};

/// `POSESPACE_FUZZ_SCALE` multiplies the number of random cases (default 1), for a deeper
/// search now and then without slowing every test run.
fn fuzz_scale() -> usize {
    std::env::var("POSESPACE_FUZZ_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
        .max(1)
}

struct Outcome {
    ok: usize,
    err: usize,
}

fn run_case(bytes: &[u8], folder: &std::path::Path, label: &str) -> bool {
    match import_gltf_slice(bytes, Some(folder), label) {
        Ok(_) => true,
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.starts_with(label),
                "error does not name the file: {message}"
            );
            false
        }
    }
}

fn for_each_model(mut f: impl FnMut(&str, &[u8], &std::path::Path) -> Outcome) {
    let mut total = Outcome { ok: 0, err: 0 };
    for relative in listed_models() {
        let Some(path) = super::support::model(&relative) else {
            continue;
        };
        let bytes = std::fs::read(&path).unwrap();
        let folder = path.parent().unwrap().to_owned();
        let outcome = f(&relative, &bytes, &folder);
        total.ok += outcome.ok;
        total.err += outcome.err;
    }
    eprintln!(
        "{}: {} imported, {} refused",
        models_dir().display(),
        total.ok,
        total.err
    );
}

/// Where the JSON lies: the JSON chunk of a GLB, the whole of a .gltf.
fn json_range(bytes: &[u8]) -> std::ops::Range<usize> {
    if bytes.starts_with(b"glTF") {
        let length = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
        20..20 + length
    } else {
        0..bytes.len()
    }
}

/// `bytes` with its JSON replaced by `json` (GLB lengths fixed up, the BIN chunk kept).
fn with_json(bytes: &[u8], json: &[u8]) -> Vec<u8> {
    if !bytes.starts_with(b"glTF") {
        return json.to_vec();
    }
    let old = json_range(bytes);
    let mut chunk = json.to_vec();
    chunk.resize(json.len().next_multiple_of(4), b' ');
    let rest = &bytes[old.end..];
    let mut out = b"glTF".to_vec();
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&((12 + 8 + chunk.len() + rest.len()) as u32).to_le_bytes());
    out.extend_from_slice(&(chunk.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&chunk);
    out.extend_from_slice(rest);
    out
}

/// Start and end offsets of the runs of digits in `json` that start a number.
fn number_runs(json: &[u8]) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut i = 0;
    while i < json.len() {
        let starts = json[i].is_ascii_digit() && (i == 0 || !json[i - 1].is_ascii_alphanumeric());
        if starts {
            let end = (i..json.len())
                .find(|&j| !json[j].is_ascii_digit())
                .unwrap_or(json.len());
            runs.push((i, end));
            i = end;
        } else {
            i += 1;
        }
    }
    runs
}

#[test]
fn numbers_in_the_json_set_to_extremes() {
    // Byte flips mostly break the JSON syntax; this keeps it valid and attacks the meaning:
    // counts, offsets, strides, indices and lengths set to values a hostile file would use.
    const EXTREMES: [&str; 10] = [
        "0",
        "1",
        "3",
        "-1",
        "255",
        "65535",
        "4294967295",
        "4294967296",
        "18446744073709551615",
        "1e30",
    ];
    for_each_model(|relative, bytes, folder| {
        let mut rng = Rng::new(0x6e75_6d62 ^ bytes.len() as u64);
        let mut outcome = Outcome { ok: 0, err: 0 };
        let json = &bytes[json_range(bytes)];
        let numbers = number_runs(json);
        for case in 0..150 * fuzz_scale() {
            let (start, end) = numbers[rng.below(numbers.len())];
            let replacement = EXTREMES[rng.below(EXTREMES.len())];
            let mut mutated = json[..start].to_vec();
            mutated.extend_from_slice(replacement.as_bytes());
            mutated.extend_from_slice(&json[end..]);
            let label = format!("{relative}#number{case}@{start}={replacement}");
            if run_case(&with_json(bytes, &mutated), folder, &label) {
                outcome.ok += 1;
            } else {
                outcome.err += 1;
            }
        }
        outcome
    });
}

#[test]
fn truncated_models_are_refused() {
    for_each_model(|relative, bytes, folder| {
        let mut rng = Rng::new(0x7472_756e_6361_7465 ^ bytes.len() as u64);
        let mut outcome = Outcome { ok: 0, err: 0 };
        let mut cuts: Vec<usize> = (0..100 * fuzz_scale())
            .map(|_| rng.below(bytes.len()))
            .collect();
        cuts.extend([0, 1, 11, 12, 19, 20, bytes.len() / 2, bytes.len() - 1]);
        for cut in cuts {
            let label = format!("{relative}[..{cut}]");
            if run_case(&bytes[..cut], folder, &label) {
                // Only cutting trailing whitespace off a .gltf leaves a valid file.
                assert!(
                    bytes[cut..].iter().all(u8::is_ascii_whitespace),
                    "{label}: truncated file imported"
                );
                outcome.ok += 1;
            } else {
                outcome.err += 1;
            }
        }
        outcome
    });
}

#[test]
fn flipped_bytes_never_panic() {
    for_each_model(|relative, bytes, folder| {
        let mut rng = Rng::new(0x666c_6970 ^ bytes.len() as u64);
        let mut outcome = Outcome { ok: 0, err: 0 };
        // The JSON is where structure lives: aim half of the flips at it.
        let json = json_range(bytes);
        for case in 0..120 * fuzz_scale() {
            let mut mutated = bytes.to_vec();
            let flips = 1 + rng.below(4);
            for _ in 0..flips {
                let at = if case % 2 == 0 {
                    json.start + rng.below(json.len())
                } else {
                    rng.below(mutated.len())
                };
                mutated[at] ^= 1 + rng.below(255) as u8;
            }
            let label = format!("{relative}#flip{case}");
            if run_case(&mutated, folder, &label) {
                outcome.ok += 1;
            } else {
                outcome.err += 1;
            }
        }
        outcome
    });
}

#[test]
fn header_fields_at_their_limits_never_panic() {
    // The GLB header and chunk-length words set to extreme values, one at a time.
    for_each_model(|relative, bytes, folder| {
        let mut outcome = Outcome { ok: 0, err: 0 };
        if !bytes.starts_with(b"glTF") {
            return outcome;
        }
        let json_length = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
        // Version, total length, JSON chunk length and type, BIN chunk length and type.
        let bin_header = 20 + json_length;
        for at in [4, 8, 12, 16, bin_header, bin_header + 4] {
            for value in [0u32, 1, 11, 12, 13, u32::MAX, u32::MAX - 7, 0x8000_0000] {
                let mut mutated = bytes.to_vec();
                mutated[at..at + 4].copy_from_slice(&value.to_le_bytes());
                let label = format!("{relative}#byte{at}={value}");
                if run_case(&mutated, folder, &label) {
                    outcome.ok += 1;
                } else {
                    outcome.err += 1;
                }
            }
        }
        outcome
    });
}
