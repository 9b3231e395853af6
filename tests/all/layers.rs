//! The architecture rules of the source tree, checked over the sources (a
//! "tidy" test, as rust-analyzer keeps one):
//!
//! * `src/` is in folders by layer, bottom up `model`, `aero`, `analysis`,
//!   `io`, `cli`; a file of a layer names, through `crate::`, only its own
//!   layer, the layers below it, and the shared root modules `error` and
//!   `text` (which themselves name no layer). A flat path of before the
//!   layout (`crate::trim`, re-exported at the root for users) is refused
//!   inside the crate: it would hide the layer it reaches.
//! * Unit-test modules (`#[cfg(test)] mod ...`) are exempt: a test of a
//!   lower layer may load an aircraft file through `io`.
//! * Every source file starts with a module doc (`//!`) and stays under
//!   [`MAX_LINES`] lines.
//!
//! Comments are not code: a doc link to a higher layer is allowed.

use std::path::{Path, PathBuf};

/// The layers, bottom up.
const LAYERS: [&str; 5] = ["model", "aero", "analysis", "io", "cli"];

/// Root modules every layer may use.
const SHARED: [&str; 2] = ["error", "text"];

/// Root items every layer may name (`crate::Error`, `crate::Result`).
const ROOT_ITEMS: [&str; 2] = ["Error", "Result"];

/// The most lines a source file may have (the layout issue: split files of
/// over about 1,000 lines by concept).
const MAX_LINES: usize = 1_100;

/// Where a file sits: a layer (index into [`LAYERS`]), a shared root module,
/// or the crate root (`lib.rs`, `main.rs`), which may name anything.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Place {
    Layer(usize),
    Shared,
    Root,
}

/// The place of a file from its path relative to `src/`.
fn place_of(rel: &Path) -> Place {
    let first = rel
        .components()
        .next()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .unwrap_or_default();
    if let Some(i) = LAYERS.iter().position(|l| *l == first) {
        return Place::Layer(i);
    }
    let stem = first.trim_end_matches(".rs");
    if SHARED.contains(&stem) {
        Place::Shared
    } else {
        Place::Root
    }
}

/// The first path segments after `crate::` on one line of code: `crate::a::b`
/// gives `a`; `crate::{a::x, b}` gives `a` and `b`.
fn crate_heads(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find("crate::") {
        // `crate::` must not be the tail of a longer identifier
        let before = rest[..i].chars().next_back();
        let after = &rest[i + "crate::".len()..];
        rest = after;
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        if let Some(list) = after.strip_prefix('{') {
            // the items of the brace list, split at its top-level commas
            let mut depth = 1;
            let mut item = String::new();
            let mut items = Vec::new();
            for c in list.chars() {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    ',' if depth == 1 => {
                        items.push(std::mem::take(&mut item));
                        continue;
                    }
                    _ => {}
                }
                if depth == 0 {
                    break;
                }
                item.push(c);
            }
            items.push(item);
            for it in items {
                let head: String = it
                    .trim_start()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if !head.is_empty() {
                    out.push(head);
                }
            }
        } else {
            let head: String = after
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if !head.is_empty() {
                out.push(head);
            }
        }
    }
    out
}

/// The lines of code of a file, numbered from 1: comments dropped, and the
/// bodies of unit-test modules (`#[cfg(test)]` followed by `mod`) skipped.
fn code_lines(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut lines = text.lines().enumerate().peekable();
    while let Some((i, line)) = lines.next() {
        let t = line.trim_start();
        if t.starts_with("#[cfg(test)]") {
            // skip the next item when it is a module: to its closing brace
            if let Some((_, next)) = lines.peek() {
                if next.trim_start().starts_with("mod ") && next.trim_end().ends_with('{') {
                    let mut depth = 0i32;
                    for (_, l) in lines.by_ref() {
                        let code = l.split("//").next().unwrap_or("");
                        depth += code.matches('{').count() as i32;
                        depth -= code.matches('}').count() as i32;
                        if depth <= 0 {
                            break;
                        }
                    }
                    continue;
                }
            }
        }
        if t.starts_with("//") {
            continue;
        }
        // a trailing comment (a `//` that is not inside a string: good
        // enough for this tree, whose strings with `//` hold no `crate::`)
        let code = match t.find("//") {
            Some(k) if !t[..k].contains('"') => &t[..k],
            _ => t,
        };
        out.push((i + 1, code.to_string()));
    }
    out
}

/// The violations of the layering rule in one file's text.
fn violations(place: Place, text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (n, line) in code_lines(text) {
        for head in crate_heads(&line) {
            let ok = match place {
                Place::Root => true,
                Place::Shared => SHARED.contains(&head.as_str()),
                Place::Layer(mine) => {
                    SHARED.contains(&head.as_str())
                        || ROOT_ITEMS.contains(&head.as_str())
                        || LAYERS[..=mine].contains(&head.as_str())
                }
            };
            if !ok {
                let why = match LAYERS.iter().position(|l| *l == head) {
                    Some(_) => format!("imports upward, from layer `{head}`"),
                    None if place == Place::Shared => {
                        format!("a shared root module names `crate::{head}`")
                    }
                    None => format!(
                        "`crate::{head}` is not a layer, a shared module or a root item \
                         (a flat path of before the layout? use the layered path)"
                    ),
                };
                out.push(format!("line {n}: {why}: {}", line.trim()));
            }
        }
    }
    out
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn src_files() -> Vec<(PathBuf, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    assert!(files.len() > 30, "found only {} source files", files.len());
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p.strip_prefix(&src).unwrap().to_path_buf(), text)
        })
        .collect()
}

#[test]
fn no_source_file_imports_from_a_higher_layer() {
    let mut all = Vec::new();
    let mut seen = [0usize; LAYERS.len()];
    for (rel, text) in src_files() {
        let place = place_of(&rel);
        if let Place::Layer(i) = place {
            seen[i] += 1;
        }
        for v in violations(place, &text) {
            all.push(format!("src/{}: {v}", rel.display()));
        }
    }
    // every layer folder is there and holds code
    for (i, n) in seen.iter().enumerate() {
        assert!(*n > 0, "no source file in src/{}/", LAYERS[i]);
    }
    assert!(all.is_empty(), "layering violations:\n{}", all.join("\n"));
}

#[test]
fn every_source_file_has_a_module_doc_and_stays_short() {
    let mut bad = Vec::new();
    for (rel, text) in src_files() {
        if !text.trim_start().starts_with("//!") {
            bad.push(format!(
                "src/{}: no module doc (`//!`) at the top",
                rel.display()
            ));
        }
        let n = text.lines().count();
        if n > MAX_LINES {
            bad.push(format!(
                "src/{}: {n} lines, more than {MAX_LINES}: split it by concept",
                rel.display()
            ));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The checker itself finds what it is meant to find (so that the test over
/// the tree cannot pass by finding nothing).
#[test]
fn the_checker_finds_planted_violations_and_passes_allowed_imports() {
    let analysis = Place::Layer(2);
    let model = Place::Layer(0);
    // allowed: own layer, lower layers, shared modules, root items
    let ok = "use crate::model::scalar::Scalar;\n\
              use crate::aero::buildup::BuildUp;\n\
              use crate::analysis::linearize::seed;\n\
              use crate::error::{Error, Result};\n\
              use crate::{model::kinematics, text};\n\
              fn f() -> crate::Result<()> { Ok(()) }\n";
    assert_eq!(violations(analysis, ok), Vec::<String>::new());
    // upward, plain and in a brace list, and a flat old path
    let bad = "use crate::io::export::format_number;\n\
               use crate::{model::scalar, cli::main_exit_code};\n\
               let t = crate::trim::trim(&ac);\n";
    let v = violations(analysis, bad);
    assert_eq!(v.len(), 3, "{v:?}");
    assert!(
        v[0].starts_with("line 1: imports upward, from layer `io`"),
        "{v:?}"
    );
    assert!(
        v[1].starts_with("line 2: imports upward, from layer `cli`"),
        "{v:?}"
    );
    assert!(v[2].contains("`crate::trim` is not a layer"), "{v:?}");
    // the model layer may not name aero
    assert_eq!(violations(model, "use crate::aero::buildup;\n").len(), 1);
    // shared modules name no layer
    assert_eq!(
        violations(Place::Shared, "use crate::model::scalar;\n").len(),
        1
    );
    // comments and unit-test modules are exempt; code after a test module is not
    let exempt = "//! see [`crate::io::export`]\n\
                  /// links [`crate::cli`]\n\
                  fn g() {} // crate::io::plot\n\
                  #[cfg(test)]\n\
                  mod tests {\n    \
                      use crate::io::aircraft_file::buildup::load;\n    \
                      fn h() { if true { } }\n\
                  }\n\
                  use crate::io::report;\n";
    let v = violations(analysis, exempt);
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(v[0].starts_with("line 9:"), "{v:?}");
    // `crate::` at the end of a longer name is not a path
    assert!(crate_heads("let mycrate::io = 1;").is_empty());
    assert_eq!(crate_heads("crate::{a::{b, c}, d}"), ["a", "d"]);
}

#[test]
fn places_follow_the_folders() {
    assert_eq!(place_of(Path::new("model/scalar.rs")), Place::Layer(0));
    assert_eq!(
        place_of(Path::new("analysis/trim/newton.rs")),
        Place::Layer(2)
    );
    assert_eq!(place_of(Path::new("cli/mod.rs")), Place::Layer(4));
    assert_eq!(place_of(Path::new("error.rs")), Place::Shared);
    assert_eq!(place_of(Path::new("text.rs")), Place::Shared);
    assert_eq!(place_of(Path::new("lib.rs")), Place::Root);
}
