//! Property tests of the three file loaders on random bytes and on random
//! mutations of the shipped valid files (byte flips, deletions,
//! insertions, duplicated lines, numbers replaced by NaN, inf, -1, 1e308,
//! ...): each loader returns `Ok` or a typed `Error::File` naming the
//! path, never panics, and an `Ok` aircraft validates and holds finite,
//! physical values. Also the regression inputs found by fuzzing
//! (`fuzz/seeds/`).
//!
//! The JSBSim loader (`io::jsbsim`, which reads files, not text) on the
//! seeds of `fuzz/seeds/jsbsim_aircraft/` and on about 1,500 deterministic
//! mutations of the hand-written mini aircraft (its flight control inlined)
//! and of the seeds' richer aircraft: byte flips, truncations, every line
//! deleted and duplicated, every element duplicated, every number replaced
//! by NaN, inf, huge and tiny exponents and text that is not a number,
//! table breakpoints unsorted, equal or a subnormal apart, units and
//! element names mangled, an entity-expansion bomb. The contract checked is
//! the fuzz target's, `fuzz/common/jsbsim.rs` (included below): no panic,
//! an `Error::File` when refused, a finite physical aircraft when accepted,
//! its actions at a plain state finite when its model is tame.

use flightlin::io::aircraft_file::buildup;
use flightlin::io::aircraft_file::{self, FileFormat};
use flightlin::io::verify;
use flightlin::Error;
use proptest::prelude::*;

/// The JSBSim loader's contract, shared with the fuzz target.
#[path = "../../fuzz/common/jsbsim.rs"]
mod jsbsim_contract;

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

// ---- the JSBSim loader ----

/// The mini aircraft (`tests/data/jsbsim/aircraft/mini`) with its flight
/// control inlined: the fuzz target's first seed.
const JSBSIM_MINI: &str = include_str!("../../fuzz/seeds/jsbsim_aircraft/mini_inline.xml");
/// A richer aircraft without includes (tables of 1 to 3 dimensions, most
/// flight-control components and math elements).
const JSBSIM_RICH: &str = include_str!("../../fuzz/seeds/jsbsim_aircraft/rich.xml");

/// A fresh folder with the seeds' engine files (removed on drop).
struct JsbsimDir(std::path::PathBuf);

impl JsbsimDir {
    fn new(what: &str) -> Self {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let d = std::env::temp_dir().join(format!(
            "flightlin-loader-bytes-{what}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::SeqCst)
        ));
        std::fs::create_dir_all(&d).expect("tempdir");
        jsbsim_contract::prepare_dir(&d);
        JsbsimDir(d)
    }

    /// Write `bytes` as `NAME.xml` in the folder and check the contract;
    /// the panic's message if it is broken.
    fn check(
        &self,
        name: &str,
        bytes: &[u8],
    ) -> std::result::Result<jsbsim_contract::Outcome, String> {
        let path = self.0.join(format!("{name}.xml"));
        std::fs::write(&path, bytes).expect("write");
        std::panic::catch_unwind(|| jsbsim_contract::check_file(&path)).map_err(|e| {
            e.downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "a panic".into())
        })
    }
}

impl Drop for JsbsimDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The values a number of a JSBSim file is replaced by.
const JSBSIM_REPLACEMENTS: [&str; 20] = [
    "nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e308", "-1e308", "1e400", "1e99999",
    "1e-320", "0", "-0", "-1", "abc", "", "1,5", "0x10", "1e", "+.5e-3",
];

/// The byte range of the first element `<tag ...>...</tag>` (or `<tag/>`)
/// at or after `from`, nesting of the same tag counted.
fn element_range(text: &str, tag: &str, from: usize) -> Option<(usize, usize)> {
    let open = format!("<{tag}");
    let close = format!("</{tag}>");
    let is_open = |i: usize| {
        text[i..].starts_with(&open)
            && text[i + open.len()..]
                .chars()
                .next()
                .is_some_and(|c| c == '>' || c == '/' || c.is_whitespace())
    };
    let start = (from..text.len()).find(|&i| text.is_char_boundary(i) && is_open(i))?;
    let head_end = start + text[start..].find('>')? + 1;
    if text[..head_end].ends_with("/>") {
        return Some((start, head_end));
    }
    let mut depth = 1;
    let mut i = head_end;
    while i < text.len() {
        if is_open(i) {
            let e = i + text[i..].find('>')? + 1;
            if !text[..e].ends_with("/>") {
                depth += 1;
            }
            i = e;
        } else if text[i..].starts_with(&close) {
            depth -= 1;
            i += close.len();
            if depth == 0 {
                return Some((start, i));
            }
        } else {
            i += text[i..].chars().next().map_or(1, char::len_utf8);
        }
    }
    None
}

/// Every element tag of a file, each once.
fn element_tags(text: &str) -> Vec<String> {
    let mut tags: Vec<String> = Vec::new();
    for (i, _) in text.match_indices('<') {
        let rest = &text[i + 1..];
        if rest.starts_with(['/', '?', '!']) {
            continue;
        }
        let name: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if !name.is_empty() && !tags.contains(&name) {
            tags.push(name);
        }
    }
    tags
}

/// The deterministic mutations of a JSBSim file, each with a label.
fn jsbsim_mutations(base: &str) -> Vec<(String, Vec<u8>)> {
    let b = base.as_bytes();
    let mut out: Vec<(String, Vec<u8>)> = Vec::new();
    // byte flips spread over the file, every bit
    for k in 0..160usize {
        let i = (k * 7919 + 13) % b.len();
        let mut m = b.to_vec();
        m[i] ^= 1 << (k % 8);
        out.push((format!("flip bit {} of byte {i}", k % 8), m));
    }
    // truncations
    for k in 0..40usize {
        let n = b.len() * k / 40;
        out.push((format!("truncated to {n} bytes"), b[..n].to_vec()));
    }
    // every line deleted, every line duplicated
    let lines: Vec<&str> = base.split('\n').collect();
    for i in 0..lines.len() {
        let mut l = lines.clone();
        l.remove(i);
        out.push((format!("line {} deleted", i + 1), l.join("\n").into_bytes()));
        let mut l = lines.clone();
        l.insert(i, lines[i]);
        out.push((
            format!("line {} duplicated", i + 1),
            l.join("\n").into_bytes(),
        ));
    }
    // every element duplicated (the first and the last of each tag), and
    // emptied
    for tag in element_tags(base) {
        let mut from = 0;
        let mut ranges = Vec::new();
        while let Some((s, e)) = element_range(base, &tag, from) {
            ranges.push((s, e));
            from = s + 1;
        }
        let picks: Vec<(usize, usize)> = match (ranges.first(), ranges.last()) {
            (Some(f), Some(l)) if f != l => vec![*f, *l],
            (Some(f), _) => vec![*f],
            _ => Vec::new(),
        };
        for (s, e) in picks {
            let el = &base[s..e];
            out.push((
                format!("<{tag}> at byte {s} duplicated"),
                format!("{}{el}\n{el}{}", &base[..s], &base[e..]).into_bytes(),
            ));
            out.push((
                format!("<{tag}> at byte {s} emptied"),
                format!("{}<{tag}/>{}", &base[..s], &base[e..]).into_bytes(),
            ));
        }
    }
    // every number replaced by each of the replacements
    for (k, (s, e)) in numbers(b).into_iter().enumerate() {
        for r in JSBSIM_REPLACEMENTS {
            out.push((
                format!("number {k} (`{}`) replaced by `{r}`", &base[s..e]),
                format!("{}{r}{}", &base[..s], &base[e..]).into_bytes(),
            ));
        }
    }
    // edits of a kind
    let edits: [(&str, &str); 14] = [
        ("unit=\"", "unit=\"X"),
        ("name=\"", "name=\"/"),
        ("<x>", "<x> 1 2 </x><x>"),
        ("<product>", "<product/><product>"),
        ("<product>", "<quotient>"),
        (
            "<sum>",
            "<sum> <value> 1e308 </value> <value> 1e308 </value>",
        ),
        ("<property>", "<property> -"),
        ("<property>", "<property>[0]"),
        ("</tableData>", " 1 </tableData>"),
        ("<tableData>", "<tableData> x "),
        ("<independentVar>", "<independentVar lookup=\"table\">"),
        ("aero/alpha-rad", "aero/alpha-rad[1]"),
        ("fcs/", "fcs//"),
        ("<?xml version=\"1.0\"?>", "\u{feff}<?xml version=\"1.0\"?>"),
    ];
    for (from, to) in edits {
        out.push((
            format!("every `{from}` made `{to}`"),
            base.replace(from, to).into_bytes(),
        ));
        out.push((
            format!("the first `{from}` made `{to}`"),
            base.replacen(from, to, 1).into_bytes(),
        ));
    }
    out
}

/// Table edits of the mini aircraft's lift table: unsorted, equal, a
/// subnormal apart, non-finite.
const MINI_TABLE_EDITS: [(&str, &str); 11] = [
    ("0.3   1.5", "1e-320   1.5"),
    ("-0.2  -0.8", "-1e-320  -0.8"),
    (
        "-0.2  -0.8\n               0.0   0.2",
        "0.0   0.2\n              -0.2  -0.8",
    ),
    (
        "0.0   0.2\n               0.3   1.5",
        "0.3   0.2\n               0.0   1.5",
    ),
    (
        "0.0   0.2\n               0.3   1.5",
        "0.0   0.2\n               0.0   1.5",
    ),
    ("-0.2  -0.8", "-0.2  nan"),
    ("-0.2  -0.8", "-inf  -0.8"),
    ("0.3   1.5", "0.3   1e308"),
    ("-0.2  -0.8", "-0.2  -1e308"),
    ("-0.2  -0.8\n               0.0   0.2", "-0.2  -0.8"),
    ("-0.2  -0.8", "-0.2"),
];

/// An entity-expansion bomb in a description of the file.
fn entity_bomb(base: &str) -> String {
    let mut ents = String::from("<!ENTITY a0 \"aaaaaaaaaa\">");
    for i in 1..10 {
        ents += &format!("<!ENTITY a{i} \"{}\">", format!("&a{};", i - 1).repeat(10));
    }
    base.replacen(
        "<fdm_config",
        &format!("<!DOCTYPE fdm_config [{ents}]>\n<fdm_config"),
        1,
    )
    .replacen("<metrics>", "<metrics><description>&a9;</description>", 1)
}

/// Every mutation of the two aircraft, labelled by base and mutation.
fn jsbsim_cases() -> Vec<(String, Vec<u8>)> {
    let mut cases = Vec::new();
    for (base_name, base) in [("mini", JSBSIM_MINI), ("rich", JSBSIM_RICH)] {
        for (label, bytes) in jsbsim_mutations(base) {
            cases.push((format!("{base_name}: {label}"), bytes));
        }
    }
    for (from, to) in MINI_TABLE_EDITS {
        assert!(JSBSIM_MINI.contains(from), "{from}");
        cases.push((
            format!("mini: the lift table's `{from}` made `{to}`"),
            JSBSIM_MINI.replacen(from, to, 1).into_bytes(),
        ));
    }
    cases.push((
        "mini: an entity bomb".into(),
        entity_bomb(JSBSIM_MINI).into_bytes(),
    ));
    cases
}

/// The mini aircraft and the rich one load, tame, with finite actions.
#[test]
fn jsbsim_bases_load() {
    let dir = JsbsimDir::new("jsbsim-bases");
    for (name, text) in [("mini", JSBSIM_MINI), ("rich", JSBSIM_RICH)] {
        assert_eq!(
            dir.check(name, text.as_bytes()),
            Ok(jsbsim_contract::Outcome::Loaded {
                tame: true,
                finite: true
            }),
            "{name}"
        );
    }
}

/// Every mutation of the two aircraft keeps the contract; a good share of
/// them loads and a good share is refused (the mutations reach both
/// sides).
#[test]
fn jsbsim_mutations_never_panic() {
    let dir = JsbsimDir::new("jsbsim-mutations");
    let cases = jsbsim_cases();
    let (mut loaded, mut refused, mut not_finite) = (0, 0, 0);
    let mut broken = Vec::new();
    for (label, bytes) in &cases {
        match dir.check("mutated", bytes) {
            Ok(jsbsim_contract::Outcome::Loaded { finite, .. }) => {
                loaded += 1;
                not_finite += usize::from(!finite);
            }
            Ok(jsbsim_contract::Outcome::Refused { .. }) => refused += 1,
            Err(msg) => broken.push(format!("{label}: {msg}")),
        }
    }
    assert!(
        broken.is_empty(),
        "{} of {} mutations break the JSBSim loader's contract:\n{}",
        broken.len(),
        cases.len(),
        broken.join("\n")
    );
    assert!(cases.len() > 1000, "{} mutations", cases.len());
    println!(
        "{} mutations: {loaded} loaded ({not_finite} of them, not tame, with non-finite actions), {refused} refused",
        cases.len()
    );
    assert!(
        loaded > 200 && refused > 200,
        "{loaded} loaded, {refused} refused ({not_finite} with non-finite actions, not tame)"
    );
}

/// Every seed and regression input of the JSBSim fuzz target keeps the
/// contract; the valid seeds load, tame, with finite actions.
#[test]
fn jsbsim_fuzz_seeds_and_regressions() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds/jsbsim_aircraft");
    let dir = JsbsimDir::new("jsbsim-seeds");
    let valid = ["mini_inline.xml", "mini_no_engine.xml", "rich.xml"];
    let mut n = 0;
    for e in std::fs::read_dir(&root).expect("fuzz/seeds/jsbsim_aircraft") {
        let path = e.expect("entry").path();
        let name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        let bytes = std::fs::read(&path).expect("readable");
        let got = dir.check("seed", &bytes);
        match got {
            Err(msg) => panic!("seed {name}: {msg}"),
            Ok(o) if valid.contains(&name.as_str()) => assert_eq!(
                o,
                jsbsim_contract::Outcome::Loaded {
                    tame: true,
                    finite: true
                },
                "{name}"
            ),
            Ok(_) => {}
        }
        n += 1;
    }
    assert!(n >= valid.len(), "{n} seeds");
}
