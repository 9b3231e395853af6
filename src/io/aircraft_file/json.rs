//! JSON derivative files read with line tracking: [`JsonReader`] reads the
//! value tree of text serde_json has accepted, parsing numbers exactly and
//! recording the byte offset of every key.

use super::derivative::Node;
use super::line_col;
use crate::error::{Error, Result};

/// Parse JSON: serde_json checks the syntax (and gives the line and column
/// of an error); the value tree is then read by [`JsonReader`], which
/// parses each number literal with Rust's correctly rounded `f64` parser
/// (serde_json without its `float_roundtrip` feature can be one ulp off for
/// 17-digit numbers, which would break exact round trips).
pub(super) fn parse_json(text: &str, path: &str) -> Result<(Node, Vec<(String, usize)>)> {
    if let Err(e) = serde_json::from_str::<serde::de::IgnoredAny>(text) {
        return Err(Error::File {
            path: path.into(),
            reason: format!(
                "malformed JSON at line {}, column {}: {}",
                e.line(),
                e.column(),
                e
            ),
        });
    }
    let mut r = JsonReader {
        text,
        bytes: text.as_bytes(),
        pos: 0,
        stack: Vec::new(),
        keys: Vec::new(),
    };
    let root = r.value().map_err(|reason| Error::File {
        path: path.into(),
        reason,
    })?;
    Ok((root, r.keys))
}

/// A reader of JSON text that serde_json has already accepted as valid.
struct JsonReader<'t> {
    text: &'t str,
    bytes: &'t [u8],
    pos: usize,
    /// The keys of the objects being read, outermost first.
    stack: Vec<String>,
    /// Every key read, as a dotted path (`mass.m`), with its byte offset.
    keys: Vec<(String, usize)>,
}

impl JsonReader<'_> {
    fn skip_ws(&mut self) {
        while self
            .bytes
            .get(self.pos)
            .is_some_and(|b| b.is_ascii_whitespace())
        {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip_ws();
        self.bytes.get(self.pos).copied()
    }

    fn here(&self) -> String {
        let (l, c) = line_col(self.text, self.pos);
        format!("line {l}, column {c}")
    }

    fn string(&mut self) -> std::result::Result<String, String> {
        let start = self.pos;
        self.pos += 1; // opening quote
        while let Some(&b) = self.bytes.get(self.pos) {
            self.pos += 1;
            match b {
                b'\\' => self.pos += 1,
                b'"' => {
                    let lit = self.text.get(start..self.pos).unwrap_or("\"\"");
                    return serde_json::from_str::<String>(lit)
                        .map_err(|e| format!("malformed JSON string at {}: {e}", self.here()));
                }
                _ => {}
            }
        }
        Err(format!("unterminated JSON string at {}", self.here()))
    }

    fn value(&mut self) -> std::result::Result<Node, String> {
        match self.peek() {
            Some(b'{') => {
                self.pos += 1;
                let mut entries: Vec<(String, Node)> = Vec::new();
                if self.peek() == Some(b'}') {
                    self.pos += 1;
                    return Ok(Node::Table(entries));
                }
                loop {
                    self.skip_ws();
                    let offset = self.pos;
                    let key = self.string()?;
                    if entries.iter().any(|(k, _)| *k == key) {
                        let (l, c) = line_col(self.text, offset);
                        return Err(format!(
                            "line {l}: duplicate key `{key}` (line {l}, column {c})"
                        ));
                    }
                    let mut dotted = self.stack.join(".");
                    if !dotted.is_empty() {
                        dotted.push('.');
                    }
                    dotted.push_str(&key);
                    self.keys.push((dotted, offset));
                    if self.peek() == Some(b':') {
                        self.pos += 1;
                    }
                    self.stack.push(key.clone());
                    let v = self.value();
                    self.stack.pop();
                    entries.push((key, v?));
                    match self.peek() {
                        Some(b',') => self.pos += 1,
                        _ => {
                            self.pos += 1; // closing brace
                            return Ok(Node::Table(entries));
                        }
                    }
                }
            }
            Some(b'[') => {
                let mut depth = 0usize;
                let mut in_string = false;
                while let Some(&b) = self.bytes.get(self.pos) {
                    self.pos += 1;
                    match (in_string, b) {
                        (true, b'\\') => self.pos += 1,
                        (true, b'"') => in_string = false,
                        (false, b'"') => in_string = true,
                        (false, b'[') | (false, b'{') => depth += 1,
                        (false, b']') | (false, b'}') => {
                            depth -= 1;
                            if depth == 0 {
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                Ok(Node::Other("an array"))
            }
            Some(b'"') => Ok(Node::Text(self.string()?)),
            Some(b't') | Some(b'f') => {
                self.pos += if self.bytes[self.pos] == b't' { 4 } else { 5 };
                Ok(Node::Other("a boolean"))
            }
            Some(b'n') => {
                self.pos += 4;
                Ok(Node::Other("null"))
            }
            Some(_) => {
                let start = self.pos;
                while self
                    .bytes
                    .get(self.pos)
                    .is_some_and(|b| matches!(b, b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9'))
                {
                    self.pos += 1;
                }
                let lit = self.text.get(start..self.pos).unwrap_or("");
                lit.parse::<f64>()
                    .map(Node::Number)
                    .map_err(|e| format!("malformed JSON number `{lit}` at {}: {e}", self.here()))
            }
            None => Err("unexpected end of JSON".into()),
        }
    }
}
