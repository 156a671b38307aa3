//! The project's memory of its results: a digest of every preset's trace (CSV) and
//! metrics for every scheme, recorded when they were last checked. A refactor that
//! moves any bit of any preset's run fails here, naming the preset and scheme; a
//! change meant to move them updates the table with the reason in its commit.
#![cfg(not(target_arch = "wasm32"))]

use els_playground::{report, simulate, Scenario, Scheme};

/// FNV-1a, 64 bits: enough to tell two texts apart, and written out here so that
/// the digests do not depend on a hashing crate's version.
fn digest(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

fn preset(name: &str) -> Scenario {
    let path = format!("{}/scenarios/{name}.json", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// (preset, scheme, digest of the CSV trace, digest of the metrics.json entry).
const GOLDEN: &[(&str, &str, u64, u64)] = &[
    ("paper-printed", "direct", 0x86ba32b07b85ca6e, 0x0cd1fa4d9a5446bd),
    (
        "paper-printed",
        "indirect",
        0x96ac2883f433d512,
        0x3e1d0d20d1591254,
    ),
    ("paper-printed", "smc", 0x77ada2c5e0f7fe28, 0x73c8edecb4680708),
    ("paper-printed", "damwooc", 0x96a900d63e54ea27, 0x75d2c6e8cea13eeb),
    ("paper-printed", "iamwooc", 0xc2b8f8bb33aeb864, 0x584c189fd4ea3a54),
    ("kappa-c", "direct", 0xeb2ec768bb60ec5e, 0x9e02be1935d95a93),
    ("kappa-c", "indirect", 0x6497571ee31554c8, 0x0726a48b322e26bc),
    ("kappa-c", "smc", 0xf51a8623d816e275, 0x17d834804effd942),
    ("kappa-c", "damwooc", 0x04c19a2af5ffdc22, 0x15489dd2f531f87e),
    ("kappa-c", "iamwooc", 0x2f8fc3eb2b817e99, 0xf18c6fe91a4fad4d),
    ("gentle-start", "direct", 0xe60c0904f08ecbcc, 0x1e782f2b4c77bf42),
    ("gentle-start", "indirect", 0x46276623730c75b0, 0x13f5e00d5d49fc81),
    ("gentle-start", "smc", 0xbfcd7794dddef460, 0x10429916a8428e3b),
    ("gentle-start", "damwooc", 0x91fcccaabc48e276, 0xd1d8323bea646875),
    ("gentle-start", "iamwooc", 0xd4fa58d14aa5871f, 0xe7390a71a5e091b0),
    (
        "vessel-figure-eight",
        "direct",
        0x60be63604e00eb5b,
        0x7317d8dc1edcdb32,
    ),
    (
        "vessel-figure-eight",
        "indirect",
        0x26fb0626a3e87742,
        0x1a8896eb16a36f92,
    ),
    (
        "vessel-figure-eight",
        "smc",
        0xc248602cba893a99,
        0xe6627ec9fe355fc2,
    ),
    (
        "vessel-figure-eight",
        "damwooc",
        0xde3a56cf8cb0a06d,
        0xcefb8b084139dbfc,
    ),
    (
        "vessel-figure-eight",
        "iamwooc",
        0xce943669ebd4d5e2,
        0x34339395228f8ea2,
    ),
    ("vessel-at-rest", "direct", 0xb2040b181f249ecc, 0x83469b36408be210),
    (
        "vessel-at-rest",
        "indirect",
        0xb5222d0113ce03e3,
        0xea8a9689aaf6ced2,
    ),
    ("vessel-at-rest", "smc", 0x954a1b72fef43a7d, 0xaa21fa53cd9da1fa),
    (
        "vessel-at-rest",
        "damwooc",
        0xb2f811193e496419,
        0xe98ea3232fb28c57,
    ),
    (
        "vessel-at-rest",
        "iamwooc",
        0xaf9861cd0cddb659,
        0x8c759d4c26928641,
    ),
    ("nlink-3", "direct", 0x3491401f24fe8793, 0x86ff65d453918ffd),
    ("nlink-3", "indirect", 0xbc68b8b382e597ba, 0xa2c70a036bd927d5),
    ("nlink-3", "smc", 0x07ea1c6b09e3ca05, 0x3eaa2cdd0caea32f),
    ("nlink-3", "damwooc", 0xd38656e9d9aba920, 0xa92dc3dac709b767),
    ("nlink-3", "iamwooc", 0x42b1b570ea8fbd4a, 0x6c257c8bca47fe70),
    ("nlink-6", "direct", 0xfd40683b35332be6, 0x7bc4cde88e536493),
    ("nlink-6", "indirect", 0xe7d4ae2945e1d1fc, 0x0875ce9ad3b89ee6),
    ("nlink-6", "smc", 0x1911655426d36276, 0x5e162f6ad8f564f5),
    ("nlink-6", "damwooc", 0xac92702709c49519, 0xcdd65257635b7bd9),
    ("nlink-6", "iamwooc", 0x5f0a94dcd3854d7d, 0xb3ac103891824e62),
];

#[test]
fn every_preset_run_is_bit_for_bit_what_it_was() {
    let mut moved = Vec::new();
    for &(name, scheme, csv, metrics) in GOLDEN {
        let run = simulate(&preset(name), Scheme::from_name(scheme).unwrap()).unwrap();
        let (c, m) = (
            digest(&run.trace.to_csv()),
            digest(&report::metrics_json(std::slice::from_ref(&run))),
        );
        if (c, m) != (csv, metrics) {
            moved.push(format!("{name}/{scheme}: trace 0x{c:016x}, metrics 0x{m:016x}"));
        }
    }
    assert!(moved.is_empty(), "runs that moved:\n{}", moved.join("\n"));
}
