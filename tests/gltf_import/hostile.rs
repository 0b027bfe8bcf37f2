//! Truncated and bit-flipped real models: every case returns (an error naming the file or
//! a result), and nothing panics. The parser runs directly in the test, so a panic fails it.

use posespace::mesh::import_gltf_slice;

use crate::support::{Rng, listed_models, models_dir};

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
        let Some(path) = crate::support::model(&relative) else {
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

#[test]
fn truncated_models_are_refused() {
    for_each_model(|relative, bytes, folder| {
        let mut rng = Rng(0x7472_756e_6361_7465 ^ bytes.len() as u64);
        let mut outcome = Outcome { ok: 0, err: 0 };
        let mut cuts: Vec<usize> = (0..100).map(|_| rng.below(bytes.len())).collect();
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
        let mut rng = Rng(0x666c_6970 ^ bytes.len() as u64);
        let mut outcome = Outcome { ok: 0, err: 0 };
        // The JSON is where structure lives: aim half of the flips at the first 4 KiB.
        for case in 0..120 {
            let mut mutated = bytes.to_vec();
            let flips = 1 + rng.below(4);
            for _ in 0..flips {
                let span = if case % 2 == 0 {
                    mutated.len().min(4096)
                } else {
                    mutated.len()
                };
                let at = rng.below(span);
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
