//! JSBSim's `<function>` elements and tables (FGFunction, FGTable) read
//! into [`Expr`]s, with every property a function names interned in
//! [`Names`].

use super::xml::{elements, parse_number, Ctx};
use crate::aero::jsbsim::expr::{Expr, PropId, Unary};
use crate::aero::jsbsim::table::{Grid, Table};
use crate::error::Error;
use crate::model::symbolic::Cmp;
use roxmltree::Node;
use std::collections::HashMap;

/// Where a property was first named: file and line, for errors.
#[derive(Debug, Clone)]
pub struct Place {
    /// The file.
    pub file: String,
    /// The line.
    pub line: u32,
    /// The element.
    pub element: String,
}

/// The property names met so far, each with an id and the place of its
/// first use.
#[derive(Debug, Clone, Default)]
pub struct Names {
    map: HashMap<String, PropId>,
    /// The names, by id.
    pub names: Vec<String>,
    /// Where each was first named.
    pub places: Vec<Place>,
}

/// A property name in JSBSim's canonical form: index `[0]` dropped (JSBSim's
/// property tree makes `engine[0]/x` and `engine/x` one node), whitespace
/// trimmed.
pub fn canonical(name: &str) -> String {
    name.trim().replace("[0]", "")
}

impl Names {
    /// The id of `name` (canonical form), interning it at `place` if new.
    pub fn intern(&mut self, name: &str, place: impl FnOnce() -> Place) -> PropId {
        let name = canonical(name);
        if let Some(id) = self.map.get(&name) {
            return *id;
        }
        let id = PropId(self.names.len() as u32);
        self.map.insert(name.clone(), id);
        self.names.push(name);
        self.places.push(place());
        id
    }

    /// The id of `name`, if it has been named.
    pub fn get(&self, name: &str) -> Option<PropId> {
        self.map.get(&canonical(name)).copied()
    }
}

/// The place of a node in the current file.
pub fn place_of(ctx: &Ctx, node: Node) -> Place {
    let pos = node.document().text_pos_at(node.range().start);
    Place {
        file: ctx.path.display().to_string(),
        line: pos.row,
        element: node.tag_name().name().to_string(),
    }
}

/// A property reference or a number, as JSBSim's parameters accept
/// (`name`, `-name`, `0.5`).
pub fn parameter(ctx: &Ctx, node: Node, text: &str, names: &mut Names) -> Result<Expr, Error> {
    let t = text.trim();
    if t.is_empty() {
        return Err(ctx.err(node, "empty property name"));
    }
    if let Some(x) = parse_number(t) {
        return Ok(Expr::Const(x));
    }
    let (neg, name) = match t.strip_prefix('-') {
        Some(rest) => (true, rest.trim()),
        None => (false, t),
    };
    if name.is_empty() || name.chars().any(char::is_whitespace) {
        return Err(ctx.err(node, format!("`{t}` is not a property name")));
    }
    let id = names.intern(name, || place_of(ctx, node));
    Ok(if neg {
        Expr::Neg(Box::new(Expr::Prop(id)))
    } else {
        Expr::Prop(id)
    })
}

/// The one expression inside a `<function>` (or another element that holds
/// one), skipping `<description>` and `<documentation>`.
pub fn function_body(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Expr, Error> {
    let args = arguments(ctx, node, names)?;
    match args.len() {
        1 => Ok(args.into_iter().next().expect("one argument")),
        0 => Err(ctx.err(node, "holds no operation, property, value or table")),
        n => Err(ctx.err(
            node,
            format!("holds {n} expressions; a function holds exactly one"),
        )),
    }
}

/// The argument expressions of an operation element.
fn arguments(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Vec<Expr>, Error> {
    let mut out = Vec::new();
    for c in elements(node) {
        match c.tag_name().name() {
            "description" | "documentation" => {}
            _ => out.push(expression(ctx, c, names)?),
        }
    }
    Ok(out)
}

/// One expression element of FGFunction.
pub fn expression(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Expr, Error> {
    let tag = node.tag_name().name();
    let bx = Box::new;
    let args = |names: &mut Names, n: Option<usize>| -> Result<Vec<Expr>, Error> {
        let a = arguments(ctx, node, names)?;
        if let Some(n) = n {
            if a.len() != n {
                return Err(ctx.err(node, format!("takes {n} argument(s), got {}", a.len())));
            }
        } else if a.is_empty() {
            return Err(ctx.err(node, "takes at least one argument, got none"));
        }
        Ok(a)
    };
    let two = |names: &mut Names| -> Result<(Box<Expr>, Box<Expr>), Error> {
        let mut a = args(names, Some(2))?.into_iter();
        Ok((bx(a.next().expect("2")), bx(a.next().expect("2"))))
    };
    let one = |names: &mut Names, op: Unary| -> Result<Expr, Error> {
        let a = args(names, Some(1))?.into_iter().next().expect("1");
        Ok(Expr::Unary(op, bx(a)))
    };
    let cmp = |names: &mut Names, op: Cmp| -> Result<Expr, Error> {
        let (a, b) = two(names)?;
        Ok(Expr::Compare(op, a, b))
    };
    Ok(match tag {
        "property" | "p" => parameter(ctx, node, &ctx.text(node), names)?,
        "value" | "v" => Expr::Const(ctx.number(node)?),
        "table" | "t" => Expr::Table(Box::new(table(ctx, node, names)?)),
        "product" => Expr::Product(args(names, None)?),
        "sum" => Expr::Sum(args(names, None)?),
        "difference" => Expr::Difference(args(names, None)?),
        "quotient" => {
            let (a, b) = two(names)?;
            Expr::Quotient(a, b)
        }
        "pow" => {
            let (a, b) = two(names)?;
            Expr::Pow(a, b)
        }
        "atan2" => {
            let (a, b) = two(names)?;
            Expr::Atan2(a, b)
        }
        "mod" => {
            let (a, b) = two(names)?;
            Expr::Mod(a, b)
        }
        "abs" => one(names, Unary::Abs)?,
        "sin" => one(names, Unary::Sin)?,
        "cos" => one(names, Unary::Cos)?,
        "tan" => one(names, Unary::Tan)?,
        "asin" => one(names, Unary::Asin)?,
        "acos" => one(names, Unary::Acos)?,
        "atan" => one(names, Unary::Atan)?,
        "exp" => one(names, Unary::Exp)?,
        "ln" => one(names, Unary::Ln)?,
        "log2" => one(names, Unary::Log2)?,
        "log10" => one(names, Unary::Log10)?,
        "sqrt" => one(names, Unary::Sqrt)?,
        "toradians" => one(names, Unary::ToRadians)?,
        "todegrees" => one(names, Unary::ToDegrees)?,
        "not" => one(names, Unary::Not)?,
        "sign" => one(names, Unary::Sign)?,
        "floor" => one(names, Unary::Floor)?,
        "ceil" => one(names, Unary::Ceil)?,
        "integer" => one(names, Unary::Integer)?,
        "min" => Expr::Min(args(names, None)?),
        "max" => Expr::Max(args(names, None)?),
        "avg" => Expr::Avg(args(names, None)?),
        "lt" => cmp(names, Cmp::Lt)?,
        "le" => cmp(names, Cmp::Le)?,
        "gt" => cmp(names, Cmp::Gt)?,
        "ge" => cmp(names, Cmp::Ge)?,
        "eq" => cmp(names, Cmp::Eq)?,
        "nq" => cmp(names, Cmp::Ne)?,
        "and" => Expr::And(args(names, None)?),
        "or" => Expr::Or(args(names, None)?),
        "ifthen" => {
            let mut a = args(names, Some(3))?.into_iter();
            let (c, t, e) = (a.next(), a.next(), a.next());
            Expr::IfThen(bx(c.expect("3")), bx(t.expect("3")), bx(e.expect("3")))
        }
        "switch" => {
            let mut a = args(names, None)?;
            if a.len() < 2 {
                return Err(ctx.err(node, "takes an index and at least one choice"));
            }
            let i = a.remove(0);
            Expr::Switch(bx(i), a)
        }
        "function" => function_body(ctx, node, names)?,
        other => {
            return Err(ctx.err(
                node,
                format!("unsupported function element <{other}> (flightlin reads product, sum, difference, quotient, pow, abs, sin, cos, tan, asin, acos, atan, atan2, exp, ln, log2, log10, sqrt, mod, min, max, avg, lt, le, gt, ge, eq, nq, and, or, not, ifthen, switch, sign, floor, ceil, integer, toradians, todegrees, property/p, value/v, table/t)"),
            ))
        }
    })
}

/// The numbers of a `<tableData>` element, line by line.
fn table_lines(ctx: &Ctx, node: Node) -> Result<Vec<Vec<f64>>, Error> {
    let text = ctx.text(node);
    let mut out = Vec::new();
    for line in text.lines() {
        let mut row = Vec::new();
        for tok in line.split_whitespace() {
            row.push(
                parse_number(tok)
                    .ok_or_else(|| ctx.err(node, format!("`{tok}` is not a finite number")))?,
            );
        }
        if !row.is_empty() {
            out.push(row);
        }
    }
    Ok(out)
}

/// Check that breakpoints are strictly increasing.
fn check_sorted(ctx: &Ctx, node: Node, what: &str, bp: &[f64]) -> Result<(), Error> {
    if bp.is_empty() {
        return Err(ctx.err(node, format!("the table has no {what} breakpoints")));
    }
    if let Some(w) = bp
        .windows(2)
        .find(|w| !(w[1] - w[0]).is_normal() && w[1] > w[0])
    {
        return Err(ctx.err(
            node,
            format!(
                "the {what} breakpoints {} and {} are too close or too far apart for a finite slope",
                w[0], w[1]
            ),
        ));
    }
    if let Some(w) = bp.windows(2).find(|w| w[1] <= w[0]) {
        return Err(ctx.err(
            node,
            format!(
                "the {what} breakpoints must be strictly increasing, but {} is followed by {}",
                w[0], w[1]
            ),
        ));
    }
    Ok(())
}

/// A block's column breakpoints, row breakpoints and values row by row.
type Block = (Vec<f64>, Vec<f64>, Vec<f64>);

/// A 2-D block (or a 1-D table with one column): the column breakpoints
/// (none for 1-D), the row breakpoints, the values row by row.
fn block(ctx: &Ctx, node: Node, lines: &[Vec<f64>], two_d: bool) -> Result<Block, Error> {
    let tokens: Vec<f64> = lines.iter().flatten().copied().collect();
    if !two_d {
        if !tokens.len().is_multiple_of(2) || tokens.is_empty() {
            return Err(ctx.err(
                node,
                format!(
                    "a 1-D table holds pairs of breakpoint and value, got {} numbers",
                    tokens.len()
                ),
            ));
        }
        let rows: Vec<f64> = tokens.iter().step_by(2).copied().collect();
        let vals: Vec<f64> = tokens.iter().skip(1).step_by(2).copied().collect();
        check_sorted(ctx, node, "row", &rows)?;
        return Ok((Vec::new(), rows, vals));
    }
    let Some(cols) = lines.first().cloned() else {
        return Err(ctx.err(node, "the table has no data"));
    };
    check_sorted(ctx, node, "column", &cols)?;
    let rest: Vec<f64> = lines[1..].iter().flatten().copied().collect();
    let w = cols.len() + 1;
    if rest.is_empty() || !rest.len().is_multiple_of(w) {
        return Err(ctx.err(
            node,
            format!(
                "a 2-D table with {} columns holds rows of {w} numbers (breakpoint and values), got {} numbers after the column breakpoints",
                cols.len(),
                rest.len()
            ),
        ));
    }
    let mut rows = Vec::new();
    let mut vals = Vec::new();
    for r in rest.chunks(w) {
        rows.push(r[0]);
        vals.extend_from_slice(&r[1..]);
    }
    check_sorted(ctx, node, "row", &rows)?;
    Ok((cols, rows, vals))
}

/// The most dimensions a table may have.
pub const MAX_TABLE_DIMS: usize = 8;

/// A `<table>` (FGTable): its dimension is the number of
/// `<independentVar>`s (lookup `row`, `column`, `table`, `axis4`, ...);
/// from three on, its `<tableData>`s are nested, one per breakpoint of the
/// last axis, each a table of one dimension less with its own
/// breakpoints.
pub fn table(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Table, Error> {
    let mut vars: Vec<Option<Expr>> = vec![None; MAX_TABLE_DIMS];
    let mut order = 0;
    for c in elements(node) {
        match c.tag_name().name() {
            "independentVar" => {
                let lookup = c.attribute("lookup");
                let slot = match lookup {
                    Some("row") => Some(0),
                    Some("column") => Some(1),
                    Some("table") => Some(2),
                    None => Some(order),
                    Some(o) => o
                        .strip_prefix("axis")
                        .and_then(|n| n.parse::<usize>().ok())
                        .filter(|n| *n >= 1)
                        .map(|n| n - 1),
                };
                let Some(slot) = slot else {
                    return Err(ctx.err(
                        c,
                        format!(
                            "unknown lookup `{}` (row, column, table or axisN)",
                            lookup.unwrap_or_default()
                        ),
                    ));
                };
                if slot >= MAX_TABLE_DIMS {
                    return Err(ctx.err(
                        c,
                        format!("a table has at most {MAX_TABLE_DIMS} dimensions"),
                    ));
                }
                if vars[slot].is_some() {
                    return Err(ctx.err(c, format!("a second argument for axis {}", slot + 1)));
                }
                vars[slot] = Some(parameter(ctx, c, &ctx.text(c), names)?);
                order += 1;
            }
            "tableData" => {}
            "description" | "documentation" => {}
            other => return Err(ctx.err(c, format!("unsupported table element <{other}>"))),
        }
    }
    let dims = vars.iter().take_while(|v| v.is_some()).count();
    if dims == 0 || vars[dims..].iter().any(Option::is_some) {
        return Err(ctx.err(node, "a table needs a row argument, then optionally column, table, axis4, ... arguments, none missing (<independentVar lookup=\"row\">)"));
    }
    let grid = grid(ctx, node, dims)?;
    Ok(Table {
        args: vars.into_iter().flatten().collect(),
        grid,
    })
}

/// The data of a table or nested `<tableData>` of `dims` dimensions.
fn grid(ctx: &Ctx, node: Node, dims: usize) -> Result<Grid, Error> {
    let data: Vec<Node> = elements(node)
        .filter(|c| c.tag_name().name() == "tableData")
        .collect();
    if dims <= 2 {
        let leaf = if node.tag_name().name() == "tableData" && data.is_empty() {
            node
        } else {
            match data.as_slice() {
                [one] => *one,
                [] => return Err(ctx.err(node, "missing element <tableData>")),
                _ => return Err(ctx.err(node, "a 1-D or 2-D table has one <tableData>")),
            }
        };
        let lines = table_lines(ctx, leaf)?;
        let (cols, rows, data) = block(ctx, leaf, &lines, dims == 2)?;
        return Ok(Grid::Leaf { rows, cols, data });
    }
    if data.is_empty() {
        return Err(ctx.err(
            node,
            format!("a {dims}-D table needs one <tableData breakPoint=...> per breakpoint of its last axis"),
        ));
    }
    let mut breakpoints = Vec::new();
    let mut subs = Vec::new();
    for d in data {
        let bp = d
            .attribute("breakPoint")
            .and_then(parse_number)
            .ok_or_else(|| {
                ctx.err(
                    d,
                    "a nested <tableData> needs a numeric breakPoint attribute",
                )
            })?;
        breakpoints.push(bp);
        subs.push(grid(ctx, d, dims - 1)?);
    }
    check_sorted(ctx, node, "table", &breakpoints)?;
    Ok(Grid::Nested { breakpoints, subs })
}
