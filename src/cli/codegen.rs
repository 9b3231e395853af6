//! `flightlin codegen`: an aircraft file traced and printed as C99 or Rust
//! ([`crate::analysis::codegen`]).

use crate::analysis::codegen::{
    check_name, emit_rust_split, emit_with, trace_aircraft, Lang, Layout, Provenance, TracedModel,
};
use crate::error::{Error, Result};
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};

/// The language of `flightlin codegen`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LangArg {
    /// One self-contained C99 file (`<math.h>` only).
    C,
    /// One Rust module (`core`/`std` only, `#![forbid(unsafe_code)]`).
    Rust,
}

/// Arguments of `flightlin codegen`.
#[derive(Debug, Args)]
pub struct CodegenArgs {
    /// Aircraft file: build-up (e.g. aircraft/trainer.toml) or derivative
    /// (.toml or .json; its reference density is built into its model, so
    /// the generated `rho` argument has no effect there).
    pub file: PathBuf,
    /// Output language.
    #[arg(long, value_enum, default_value_t = LangArg::C)]
    pub lang: LangArg,
    /// Prefix of the C functions (`NAME_residual`, ...) or name of the Rust
    /// module: a C identifier. Default: the aircraft's name made one.
    #[arg(long)]
    pub name: Option<String>,
    /// Write the source here (atomically) and print the path; standard
    /// output when omitted.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Order of the matrices' entries in their arrays: `row-major`
    /// (`M[9*i + j]`) or `column-major` (`M[i + 9*j]`, nalgebra's storage).
    #[arg(long, value_enum, default_value_t = LayoutArg::RowMajor)]
    pub layout: LayoutArg,
    /// Rust only: the module as a directory, one file per function
    /// (`mod.rs`, `residual.rs`, ...), written into the directory `--out`
    /// (created if missing); prints the files' paths.
    #[arg(long)]
    pub split: bool,
}

/// The matrix layout of `flightlin codegen`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LayoutArg {
    /// `M[9*i + j]` is row `i`, column `j`.
    RowMajor,
    /// `M[i + 9*j]` (nalgebra's storage).
    ColumnMajor,
}

/// `name` made a C identifier: letters, digits and `_` kept (ASCII, lower
/// case), everything else `_`, a leading digit prefixed by `_`.
pub fn identifier_of(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    if check_name(&s).is_err() {
        s.push('_');
    }
    s
}

/// The generated source for the aircraft file `file` in `lang`, named
/// `name` (default from the aircraft), as `flightlin codegen` prints it.
pub fn generate(file: &Path, lang: LangArg, name: Option<&str>) -> Result<String> {
    generate_with(file, lang, LayoutArg::RowMajor, name)
}

/// [`generate`] with the matrices in `layout` order.
pub fn generate_with(
    file: &Path,
    lang: LangArg,
    layout: LayoutArg,
    name: Option<&str>,
) -> Result<String> {
    let (traced, layout, name, p) = prepare(file, lang, layout, name, false)?;
    let lang = match lang {
        LangArg::C => Lang::C,
        LangArg::Rust => Lang::Rust,
    };
    emit_with(&traced, lang, layout, &name, &p)
}

/// The Rust module for `file` split into one file per function, as
/// `flightlin codegen FILE --lang rust --split --out DIR` writes it: `(file
/// name, source)` pairs, `mod.rs` first.
pub fn generate_split(
    file: &Path,
    layout: LayoutArg,
    name: Option<&str>,
) -> Result<Vec<(String, String)>> {
    let (traced, layout, name, p) = prepare(file, LangArg::Rust, layout, name, true)?;
    emit_rust_split(&traced, layout, &name, &p)
}

/// The traced aircraft of `file`, the layout, the module name and the
/// provenance of the command with these options.
fn prepare(
    file: &Path,
    lang: LangArg,
    layout: LayoutArg,
    name: Option<&str>,
    split: bool,
) -> Result<(TracedModel, Layout, String, Provenance)> {
    if let Some(n) = name {
        check_name(n)?;
    }
    let bytes = std::fs::read(file).map_err(|e| Error::File {
        path: file.display().to_string(),
        reason: format!("cannot read the file: {e}"),
    })?;
    let (aircraft, traced) = if super::flight::is_nonlinear_file(file) {
        let ac = super::flight::load_nonlinear(file)?;
        (ac.name.clone(), trace_aircraft(&ac.mass, ac.g, &ac.aero)?)
    } else {
        super::load::refuse_jsbsim_options(file)?;
        let ac = crate::io::aircraft_file::load(file)?;
        let rigid = ac.rigid_aircraft();
        (
            ac.name.clone(),
            trace_aircraft(&rigid.mass, rigid.g, &rigid.aero)?,
        )
    };
    let name = match name {
        Some(n) => n.to_string(),
        None => identifier_of(&aircraft),
    };
    let lang_name = match lang {
        LangArg::C => "c",
        LangArg::Rust => "rust",
    };
    let shown = file.display().to_string();
    let p = Provenance {
        aircraft,
        file: shown.clone(),
        sha256: crate::analysis::codegen::sha256_hex(&bytes),
        command: format!(
            "flightlin codegen {shown} --lang {lang_name} --name {name}{}{}",
            match layout {
                LayoutArg::RowMajor => "",
                LayoutArg::ColumnMajor => " --layout column-major",
            },
            if split { " --split" } else { "" }
        ),
    };
    let layout = match layout {
        LayoutArg::RowMajor => Layout::RowMajor,
        LayoutArg::ColumnMajor => Layout::ColumnMajor,
    };
    Ok((traced, layout, name, p))
}

/// Run `flightlin codegen`.
pub fn codegen_cmd(a: &CodegenArgs) -> Result<String> {
    if a.split {
        let dir = match (&a.out, a.lang) {
            (Some(d), LangArg::Rust) => d,
            _ => {
                return Err(Error::InvalidParameter {
                    field: "--split".into(),
                    reason: "writes a Rust module directory: give --lang rust and --out DIR".into(),
                })
            }
        };
        let files = generate_split(&a.file, a.layout, a.name.as_deref())?;
        std::fs::create_dir_all(dir).map_err(|e| Error::File {
            path: dir.display().to_string(),
            reason: format!("cannot create the directory: {e}"),
        })?;
        let mut shown = String::new();
        for (name, src) in files {
            let path = dir.join(name);
            crate::io::write_atomically(&path, src.as_bytes(), "file")?;
            shown.push_str(&format!("{}\n", path.display()));
        }
        return Ok(shown);
    }
    let src = generate_with(&a.file, a.lang, a.layout, a.name.as_deref())?;
    match &a.out {
        None => Ok(src),
        Some(p) => {
            crate::io::write_atomically(p, src.as_bytes(), "file")?;
            Ok(format!("{}\n", p.display()))
        }
    }
}
