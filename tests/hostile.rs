//! Hostile input: physically impossible scenarios are refused before a run
//! with the key, value, allowed range and line:column; and a bounded fuzz
//! of scenario texts and checkpoint bytes never panics or hangs.

//!
//! Facts checked: each impossible input (negative or inverted sizes,
//! restitution outside (0, 1], negative friction, NaN or infinite numbers,
//! a region too small, more particles than the densest packing holds, a
//! non-finite wall normal) is refused naming the key, the value, the
//! allowed range and the place; a misspelt key gets the nearest valid one
//! and its place; particles placed outside a drum are refused, inside it
//! accepted; fuzzed scenario texts and checkpoint bytes never panic, and a
//! mutated scenario is handled within 10 s.

mod support;

use proptest::prelude::*;
use scree::checkpoint::Checkpoint;
use scree::scenario::Loaded;
use support::scenarios::{BOX, DRUM, edit};

/// The error text of `text` with `from` replaced by `to` (load or prepare).
fn refused(text: &str, from: &str, to: &str) -> String {
    let t = edit(text, from, to);
    match Loaded::from_text("s.toml", &t, &[]).and_then(|l| l.prepare().map(|_| ())) {
        Ok(()) => panic!("accepted: {from} -> {to}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn impossible_inputs_are_refused_with_key_value_range_and_place() {
    let cases: &[(&str, &str, &str, &[&str])] = &[
        (
            "min = 0.004",
            "min = -0.004",
            "particles[0].radius.min",
            &["-0.004", "(0, inf)", "s.toml:27:44"],
        ),
        (
            "density = 2500.0",
            "density = -2500.0",
            "particles[0].density",
            &["-2500", "(0, inf)"],
        ),
        (
            "min = 0.004",
            "min = 0.006",
            "particles[0].radius.min",
            &["must not exceed max = 0.005"],
        ),
        (
            "restitution = 0.5",
            "restitution = 0.0",
            "contact.pp.restitution",
            &["(0, 1]"],
        ),
        (
            "restitution = 0.5",
            "restitution = 1.5",
            "contact.pp.restitution",
            &["1.5", "(0, 1]"],
        ),
        (
            "mu_s = 0.5",
            "mu_s = -0.1",
            "contact.pp.mu_s",
            &["-0.1", "[0, inf)"],
        ),
        ("dt = 2e-5", "dt = nan", "run.dt", &["NaN"]),
        ("kn = 1.0e4", "kn = inf", "contact.kn", &["inf"]),
        (
            "max = [0.1, 0.1, 0.1]",
            "max = [0.1, 0.1, 0.005]",
            "particles[0].region",
            &["too small"],
        ),
        (
            "count = 40",
            "count = 400000",
            "particles[0].count",
            &["densest packing", "allowed: at most"],
        ),
        (
            "count = 40",
            "count = 2000000000",
            "particles[0].count",
            &["densest packing"],
        ),
        (
            "count = 40",
            "mass = 1e9",
            "particles[0].mass",
            &["densest packing"],
        ),
        (
            "normal = [0.0, 0.0, 1.0]",
            "normal = [0.0, 0.0, nan]",
            "walls[0].normal",
            &["finite"],
        ),
    ];
    for (from, to, key, needles) in cases {
        let e = refused(BOX, from, to);
        assert!(e.contains(&format!("`{key}`")), "{to}: {e}");
        for n in *needles {
            assert!(e.contains(n), "{to}: missing {n:?} in {e}");
        }
    }
    // a misspelt key: the nearest valid one is suggested, with its place
    let e = refused(BOX, "restitution = 0.5", "restitutoin = 0.5");
    assert!(
        e.contains("did you mean `restitution`") && e.contains("s.toml:11:1"),
        "{e}"
    );
}

#[test]
fn a_drum_refuses_particles_placed_outside_it() {
    // the region pokes out of the drum's shell
    let e = refused(
        DRUM,
        "radius = 0.14, length = 0.196",
        "radius = 0.16, length = 0.196",
    );
    assert!(
        e.contains("`particles[0].region`") && e.contains("not inside the cylinder wall `drum`"),
        "{e}"
    );
    // a box around the whole drum
    let e = refused(
        DRUM,
        r#"region = { kind = "cylinder", center = [0.0, 0.0, 0.0], axis = [0.0, 1.0, 0.0], radius = 0.14, length = 0.196 }"#,
        r#"region = { kind = "box", min = [-0.3, -0.3, -0.3], max = [0.3, 0.3, 0.3] }"#,
    );
    assert!(e.contains("not inside the cylinder wall `drum`"), "{e}");
    // wholly inside: accepted
    let ok = DRUM.replacen(
        "radius = 0.14, length = 0.196",
        "radius = 0.145, length = 0.19",
        1,
    );
    Loaded::from_text("d.toml", &ok, &[]).unwrap();
}

/// Mutations of a valid scenario text.
fn mutate(base: &str, kind: u8, pos: usize, byte: u8, pick: usize) -> String {
    let mut b = base.as_bytes().to_vec();
    let i = pos % b.len().max(1);
    match kind % 6 {
        0 => {
            b[i] ^= byte | 1;
        }
        1 => b.truncate(i),
        2 => {
            // swap two lines (keys move between tables)
            let mut lines: Vec<&str> = base.lines().collect();
            let n = lines.len();
            lines.swap(i % n, pick % n);
            return lines.join("\n");
        }
        3 | 4 => {
            // replace one number with an extreme value
            const EXTREME: [&str; 10] = [
                "nan",
                "inf",
                "-inf",
                "1e308",
                "-1e308",
                "0",
                "-1",
                "5e-324",
                "18446744073709551615",
                "4294967296",
            ];
            let nums: Vec<usize> = base
                .char_indices()
                .filter(|&(k, c)| {
                    c.is_ascii_digit()
                        && (k == 0
                            || !base.as_bytes()[k - 1].is_ascii_alphanumeric()
                                && base.as_bytes()[k - 1] != b'.'
                                && base.as_bytes()[k - 1] != b'-')
                })
                .map(|(k, _)| k)
                .collect();
            let at = nums[i % nums.len()];
            let end = base[at..]
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '+'))
                .map_or(base.len(), |e| at + e);
            return format!(
                "{}{}{}",
                &base[..at],
                EXTREME[pick % EXTREME.len()],
                &base[end..]
            );
        }
        _ => {
            b.insert(i, byte);
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenarios_never_panic(which in 0usize..2, kind in any::<u8>(), pos in any::<usize>(), byte in any::<u8>(), pick in any::<usize>()) {
        let base = if which == 0 { DRUM } else { BOX };
        let text = mutate(base, kind, pos, byte, pick);
        let t0 = std::time::Instant::now();
        if let Ok(l) = Loaded::from_text("fuzz.toml", &text, &[]) {
            let _ = l.prepare();
        }
        prop_assert!(t0.elapsed().as_secs_f64() < 10.0, "slow case: {text}");
    }

    #[test]
    fn random_scenario_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        if let Ok(l) = Loaded::from_text("fuzz.toml", &text, &[]) {
            let _ = l.prepare();
        }
    }

    #[test]
    fn mutated_checkpoints_never_panic(flips in proptest::collection::vec((any::<usize>(), any::<u8>()), 0..4), cut in any::<usize>(), fix_crc in any::<bool>()) {
        let mut bytes = good_checkpoint().to_vec();
        for (at, x) in flips {
            let n = bytes.len();
            bytes[at % n] ^= x;
        }
        let keep = bytes.len() - cut % 64.min(bytes.len());
        bytes.truncate(keep);
        if fix_crc && bytes.len() > 16 {
            // a consistent checksum over garbage: the decoder's own checks must hold
            let crc = crc32fast::hash(&bytes[16..]);
            bytes[12..16].copy_from_slice(&crc.to_le_bytes());
        }
        let _ = Checkpoint::decode(&bytes);
    }

    #[test]
    fn random_checkpoint_bytes_never_panic(mut bytes in proptest::collection::vec(any::<u8>(), 0..300), magic in any::<bool>()) {
        if magic && bytes.len() >= 12 {
            bytes[..8].copy_from_slice(scree::checkpoint::MAGIC);
            bytes[8..12].copy_from_slice(&scree::checkpoint::FORMAT_VERSION.to_le_bytes());
        }
        let _ = Checkpoint::decode(&bytes);
    }
}

fn good_checkpoint() -> &'static [u8] {
    static BYTES: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    BYTES.get_or_init(|| {
        let l = Loaded::from_text("s.toml", BOX, &[]).unwrap();
        let mut sim = l.prepare().unwrap().sim;
        for _ in 0..50 {
            sim.step();
        }
        Checkpoint::capture(&sim, Default::default(), BOX).encode()
    })
}
