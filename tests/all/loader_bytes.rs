//! Property tests of the three file loaders on random bytes and on random
//! mutations of the shipped valid files (byte flips, deletions,
//! insertions, duplicated lines, numbers replaced by NaN, inf, -1, 1e308,
//! ...): each loader returns `Ok` or a typed `Error::File` naming the
//! path, never panics, and an `Ok` aircraft validates and holds finite,
//! physical values. Also the regression inputs found by fuzzing
//! (`fuzz/seeds/`).

use flightlin::io::aircraft_file::buildup;
use flightlin::io::aircraft_file::{self, FileFormat};
use flightlin::io::verify;
use flightlin::Error;
use proptest::prelude::*;

const NAVION_TOML: &str = include_str!("../../aircraft/navion.toml");
const NAVION_JSON: &str = include_str!("../../aircraft/navion.json");
const TRAINER: &str = include_str!("../../aircraft/trainer.toml");
const HAND_LON: &str = include_str!("../../hand/chapter_longitudinal.toml");
const HAND_LAT: &str = include_str!("../../hand/chapter_lateral.toml");

const LABEL: &str = "mutated.toml";

fn expect_file_error(what: &str, e: &Error) {
    match e {
        Error::File { path, reason } => {
            assert_eq!(path, LABEL, "{what}");
            assert!(!reason.is_empty(), "{what}: empty reason");
        }
        other => panic!("{what}: not an Error::File: {other:?}"),
    }
}

/// Run every loader on `text`; panics (fails the property) on an untyped
/// error or an accepted aircraft that is not physical.
fn check_all_loaders(text: &str) {
    for format in [FileFormat::Toml, FileFormat::Json] {
        match aircraft_file::parse(text, format, LABEL) {
            Ok(ac) => {
                ac.validate()
                    .expect("an accepted derivative aircraft validates");
                let m = &ac.mass;
                let r = &ac.reference;
                let g = &ac.geometry;
                for v in [
                    m.m, m.jx, m.jy, m.jz, m.jxz, g.s, g.b, g.c, r.speed, r.rho, r.g,
                ] {
                    assert!(v.is_finite(), "{v}");
                }
                assert!(m.m > 0.0 && g.s > 0.0 && g.b > 0.0 && g.c > 0.0);
                assert!(r.speed > 0.0 && r.rho > 0.0);
                assert!(m.jx * m.jz > m.jxz * m.jxz);
                assert!(ac.derivatives.values.iter().all(|x| x.is_finite()));
                // the text written back reads to the same aircraft
                let back = aircraft_file::parse(
                    &aircraft_file::to_toml_string(&ac),
                    FileFormat::Toml,
                    LABEL,
                )
                .expect("an accepted aircraft writes back");
                assert_eq!(back.mass, ac.mass);
                assert_eq!(back.geometry, ac.geometry);
            }
            Err(e) => expect_file_error("derivative aircraft", &e),
        }
    }
    match buildup::parse(text, LABEL, "mutated") {
        Ok(ac) => {
            ac.validate()
                .expect("an accepted nonlinear aircraft validates");
            ac.aero.validate().expect("its model validates");
            let m = &ac.mass;
            assert!(m.m > 0.0 && m.m.is_finite() && ac.g.is_finite());
            assert!(m.jx * m.jz > m.jxz * m.jxz);
            for i in 0..4 {
                assert!(ac.limits.lower[i] <= ac.limits.upper[i]);
            }
            assert!(ac.aero.thrust.tmax.is_finite() && ac.aero.thrust.tmax >= 0.0);
        }
        Err(e) => expect_file_error("nonlinear aircraft", &e),
    }
    match verify::parse_hand(LABEL, text) {
        Ok(h) => {
            let n = h.form.n();
            for (name, rows) in &h.matrices {
                assert_eq!(rows.len(), n, "{name}");
                let cols = if name == "U" || name == "B" { 2 } else { n };
                assert!(rows.iter().all(|r| r.len() == cols), "{name}");
            }
        }
        Err(e) => expect_file_error("hand file", &e),
    }
}

/// One mutation of a file's bytes.
#[derive(Debug, Clone)]
enum Mutation {
    /// Flip one bit of the byte at (position modulo length).
    Flip(usize, u8),
    /// Delete up to `len` bytes from a position.
    Delete(usize, usize),
    /// Insert bytes at a position.
    Insert(usize, Vec<u8>),
    /// Duplicate a line (index modulo the number of lines).
    DuplicateLine(usize),
    /// Replace the k-th number literal (modulo their count) by a value.
    Number(usize, &'static str),
}

const REPLACEMENTS: [&str; 14] = [
    "nan", "inf", "-inf", "-1", "1e308", "-1e308", "0", "-0.0", "1e-320", "NaN", "1e400", "\"1\"",
    "[1]", "true",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 0u8..8).prop_map(|(p, b)| Mutation::Flip(p, b)),
        (any::<usize>(), 1usize..40).prop_map(|(p, l)| Mutation::Delete(p, l)),
        (
            any::<usize>(),
            prop_oneof![
                proptest::collection::vec(any::<u8>(), 1..8),
                prop::sample::select(vec![
                    b"[".to_vec(),
                    b"]".to_vec(),
                    b"\"".to_vec(),
                    b"=".to_vec(),
                    b"\n".to_vec(),
                    b"{".to_vec(),
                    b",".to_vec(),
                    b"\n[mass]\n".to_vec(),
                    b"\nJxz = 1e9\n".to_vec(),
                    b"\n[[aero.CL.tables]]\n".to_vec(),
                ]),
            ]
        )
            .prop_map(|(p, b)| Mutation::Insert(p, b)),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), prop::sample::select(REPLACEMENTS.to_vec()))
            .prop_map(|(k, r)| Mutation::Number(k, r)),
    ]
}

/// The byte ranges of the number literals of `text` (a digit run with its
/// sign, point and exponent).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit()
            && (i == 0 || !(text[i - 1].is_ascii_alphanumeric() || text[i - 1] == b'_'));
        if starts {
            let mut s = i;
            if s > 0 && text[s - 1] == b'-' {
                s -= 1;
            }
            let mut e = i;
            while e < text.len()
                && (text[e].is_ascii_digit() || matches!(text[e], b'.' | b'e' | b'E' | b'-' | b'+'))
            {
                e += 1;
            }
            out.push((s, e));
            i = e;
        } else {
            i += 1;
        }
    }
    out
}

fn apply(base: &str, muts: &[Mutation]) -> String {
    let mut b = base.as_bytes().to_vec();
    for m in muts {
        match m {
            Mutation::Flip(p, bit) if !b.is_empty() => {
                let i = p % b.len();
                b[i] ^= 1 << bit;
            }
            Mutation::Delete(p, l) if !b.is_empty() => {
                let i = p % b.len();
                let e = (i + l).min(b.len());
                b.drain(i..e);
            }
            Mutation::Insert(p, bytes) => {
                let i = p % (b.len() + 1);
                b.splice(i..i, bytes.iter().copied());
            }
            Mutation::DuplicateLine(k) => {
                let text = String::from_utf8_lossy(&b).into_owned();
                let mut lines: Vec<&str> = text.split('\n').collect();
                let i = k % lines.len();
                let l = lines[i];
                lines.insert(i, l);
                b = lines.join("\n").into_bytes();
            }
            Mutation::Number(k, r) => {
                let ns = numbers(&b);
                if !ns.is_empty() {
                    let (s, e) = ns[k % ns.len()];
                    b.splice(s..e, r.bytes());
                }
            }
            _ => {}
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

const BASES: [&str; 5] = [NAVION_TOML, NAVION_JSON, TRAINER, HAND_LON, HAND_LAT];

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        check_all_loaders(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn random_printable_text_never_panics(text in "[ -~\n]{0,300}") {
        check_all_loaders(&text);
    }

    #[test]
    fn mutated_shipped_files_never_panic(
        base in 0usize..BASES.len(),
        muts in proptest::collection::vec(mutation(), 1..5),
    ) {
        check_all_loaders(&apply(BASES[base], &muts));
    }

    #[test]
    fn numbers_replaced_in_shipped_files(
        base in 0usize..3,
        k in any::<usize>(),
        r in prop::sample::select(REPLACEMENTS.to_vec()),
    ) {
        let text = apply(BASES[base], &[Mutation::Number(k, r)]);
        check_all_loaders(&text);
        // a non-finite or non-number value is always refused by the
        // aircraft loaders (unless it replaced a number in a comment)
        let b = BASES[base].as_bytes();
        let ns = numbers(b);
        let (s, _) = ns[k % ns.len()];
        let line_start = b[..s].iter().rposition(|&c| c == b'\n').map_or(0, |i| i + 1);
        let in_comment = b[line_start..s].contains(&b'#');
        if !in_comment && ["nan", "inf", "-inf", "NaN", "1e400", "\"1\"", "[1]", "true"].contains(&r) {
            let format = if base == 1 { FileFormat::Json } else { FileFormat::Toml };
            if base < 2 {
                prop_assert!(aircraft_file::parse(&text, format, LABEL).is_err(), "{r}");
            } else {
                prop_assert!(buildup::parse(&text, LABEL, "m").is_err(), "{r}");
            }
        }
    }
}

/// The shipped files load (the mutations start from valid files).
#[test]
fn shipped_files_load() {
    aircraft_file::parse(NAVION_TOML, FileFormat::Toml, LABEL).expect("navion.toml");
    aircraft_file::parse(NAVION_JSON, FileFormat::Json, LABEL).expect("navion.json");
    buildup::parse(TRAINER, LABEL, "trainer").expect("trainer.toml");
    verify::parse_hand(LABEL, HAND_LON).expect("hand lon");
    verify::parse_hand(LABEL, HAND_LAT).expect("hand lat");
}

/// Every seed and regression input kept in `fuzz/seeds/` goes through the
/// loaders without a panic (the first byte of a derivative-aircraft seed
/// selects the format, as in the fuzz target).
#[test]
fn fuzz_seeds_and_regressions() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds");
    let mut n = 0;
    for target in ["derivative_aircraft", "nonlinear_aircraft", "hand_matrix"] {
        let Ok(dir) = std::fs::read_dir(root.join(target)) else {
            continue;
        };
        for e in dir {
            let bytes = std::fs::read(e.expect("entry").path()).expect("readable");
            let text = if target == "derivative_aircraft" && !bytes.is_empty() {
                String::from_utf8_lossy(&bytes[1..]).into_owned()
            } else {
                String::from_utf8_lossy(&bytes).into_owned()
            };
            check_all_loaders(&text);
            n += 1;
        }
    }
    assert!(n > 0, "no seeds found");
}
