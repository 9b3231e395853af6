//! Fuzz the hand-matrix parser (`flightlin::io::verify::parse_hand`) and the
//! evaluation of the parsed expressions (`flightlin::io::verify::verify` at one
//! random aircraft per condition).
#![no_main]

use flightlin::io::verify::{parse_hand, verify, HandEntry};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match parse_hand("fuzz.toml", text) {
        Ok(hand) => {
            let n = hand.form.n();
            for (name, rows) in &hand.matrices {
                let cols = if name == "U" || name == "B" { 2 } else { n };
                assert_eq!(rows.len(), n, "{name}");
                for row in rows {
                    assert_eq!(row.len(), cols, "{name}");
                    for e in row {
                        if let HandEntry::Number(x) = e {
                            assert!(x.is_finite());
                        }
                    }
                }
            }
            // evaluation: Ok (a list of mismatches) or a typed error
            let _ = verify(&hand, 1, 7);
        }
        Err(flightlin::Error::File { path, reason }) => {
            assert_eq!(path, "fuzz.toml");
            assert!(!reason.is_empty());
        }
        Err(e) => panic!("untyped parser error (not Error::File): {e:?}"),
    }
});
