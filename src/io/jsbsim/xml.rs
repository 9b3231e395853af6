//! Helpers over the XML tree of a JSBSim file: errors that name the file,
//! line and element; numbers; JSBSim's `unit` attributes.

use crate::error::Error;
use roxmltree::Node;
use std::path::{Path, PathBuf};

/// A parsed XML file: its path and text (the tree borrows the text).
#[derive(Debug, Clone)]
pub struct Source {
    /// The file's path, for messages.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
}

impl Source {
    /// Read a file; a missing or unreadable file is [`Error::File`].
    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::File {
            path: path.display().to_string(),
            reason: format!("cannot read the file: {e}"),
        })?;
        Ok(Source {
            path: path.to_path_buf(),
            text,
        })
    }

    /// Parse the text into a tree; malformed XML is [`Error::File`] with
    /// the parser's line and column.
    pub fn parse(&self) -> Result<roxmltree::Document<'_>, Error> {
        let opts = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        };
        roxmltree::Document::parse_with_options(&self.text, opts).map_err(|e| Error::File {
            path: self.path.display().to_string(),
            reason: format!("malformed XML: {e}"),
        })
    }
}

/// The context of one file being read: its path, for errors.
#[derive(Debug, Clone, Copy)]
pub struct Ctx<'a> {
    /// The file's path.
    pub path: &'a Path,
}

impl<'a> Ctx<'a> {
    /// An [`Error::File`] naming this file, the node's line and element.
    pub fn err(&self, node: Node, reason: impl std::fmt::Display) -> Error {
        let pos = node.document().text_pos_at(node.range().start);
        let tag = if node.is_element() {
            format!("<{}>", node.tag_name().name())
        } else {
            "text".to_string()
        };
        Error::File {
            path: self.path.display().to_string(),
            reason: format!("line {}: {tag}: {reason}", pos.row),
        }
    }

    /// The trimmed text of an element (empty if none).
    pub fn text(&self, node: Node<'_, '_>) -> String {
        node.children()
            .filter(|c| c.is_text())
            .filter_map(|c| c.text())
            .collect::<String>()
            .trim()
            .to_string()
    }

    /// The element's text as a finite number.
    pub fn number(&self, node: Node) -> Result<f64, Error> {
        let t = self.text(node);
        parse_number(&t).ok_or_else(|| self.err(node, format!("`{t}` is not a finite number")))
    }

    /// The first child element named `name`.
    pub fn child<'b, 'i>(&self, node: Node<'b, 'i>, name: &str) -> Option<Node<'b, 'i>> {
        node.children()
            .find(|c| c.is_element() && c.tag_name().name() == name)
    }

    /// The first child element named `name`, required.
    pub fn need<'b, 'i>(&self, node: Node<'b, 'i>, name: &str) -> Result<Node<'b, 'i>, Error> {
        self.child(node, name)
            .ok_or_else(|| self.err(node, format!("missing element <{name}>")))
    }
}

/// The child elements of a node.
pub fn elements<'b, 'i>(node: Node<'b, 'i>) -> impl Iterator<Item = Node<'b, 'i>> {
    node.children().filter(|c| c.is_element())
}

/// A finite number (JSBSim's `atof`-like syntax, whitespace trimmed).
pub fn parse_number(t: &str) -> Option<f64> {
    t.trim().parse::<f64>().ok().filter(|x| x.is_finite())
}

/// JSBSim's conversion factor from unit `from` to unit `to`
/// (FGXMLElement's table, its own rounded factors, so that a value read
/// here equals JSBSim's to the last bit), or `None` when JSBSim has no such
/// conversion.
pub fn convert(from: &str, to: &str) -> Option<f64> {
    if from == to {
        return Some(1.0);
    }
    let m_ft = 3.2808399;
    let in_ft = 1.0 / 12.0;
    let ft_m = 1.0 / m_ft;
    let rad_deg = 180.0 / std::f64::consts::PI;
    let slug_kg = 14.59390;
    let lbs_kg = 0.45359237;
    let pair = |a: &str, b: &str| from == a && to == b;
    let table: [(&str, &str, f64); 30] = [
        ("M", "FT", m_ft),
        ("CM", "FT", 0.032808399),
        ("KM", "FT", 3280.8399),
        ("FT", "IN", 12.0),
        ("IN", "M", in_ft * ft_m),
        ("M", "IN", m_ft * 12.0),
        ("M2", "FT2", m_ft * m_ft),
        ("CM2", "FT2", 0.032808399 * 0.032808399),
        ("M2", "IN2", (m_ft * 12.0) * (m_ft * 12.0)),
        ("FT2", "IN2", 144.0),
        ("IN3", "CC", 16.387064),
        ("FT3", "IN3", 1728.0),
        ("M3", "FT3", 35.3146667),
        ("LTR", "IN3", 61.0237441),
        ("GAL", "FT3", 0.133681),
        ("LBS", "KG", lbs_kg),
        ("SLUG", "KG", slug_kg),
        ("SLUG", "LBS", slug_kg / lbs_kg),
        ("SLUG*FT2", "KG*M2", 1.35594),
        ("RAD", "DEG", rad_deg),
        ("RAD/SEC", "DEG/SEC", rad_deg),
        ("LBS/FT", "N/M", 14.5939),
        ("LBS/FT/SEC", "N/M/SEC", 14.5939),
        ("WATTS", "HP", 0.001341022),
        ("N", "LBS", 0.22482),
        ("KTS", "FT/SEC", 1.6878098571),
        ("M/S", "FT/S", m_ft),
        ("M/SEC", "FT/SEC", m_ft),
        ("FT*LBS", "N*M", 1.35581795),
        ("INHG", "PSF", 70.7180803),
    ];
    for (a, b, k) in table {
        if pair(a, b) {
            return Some(k);
        }
        if pair(b, a) {
            return Some(1.0 / k);
        }
    }
    // JSBSim's derived pairs
    match (from, to) {
        ("IN", "FT") => Some(1.0 / 12.0),
        ("KM/SEC", "FT/SEC") => Some(3280.8399),
        ("FT/SEC", "KM/SEC") => Some(1.0 / 3280.8399),
        ("PSI", "INHG") => Some(2.03625437),
        ("INHG", "PSI") => Some(1.0 / 2.03625437),
        ("INHG", "PA") => Some(3386.0),
        ("PA", "INHG") => Some(1.0 / 3386.0),
        ("LBS/FT2", "N/M2") | ("LBS/FT2", "PA") => Some(14.5939 / ft_m),
        ("N/M2", "LBS/FT2") | ("PA", "LBS/FT2") => Some(1.0 / (14.5939 / ft_m)),
        ("KG/SEC", "LBS/SEC") => Some(1.0 / lbs_kg),
        _ => None,
    }
}
