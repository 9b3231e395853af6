//! `<metrics>` and `<mass_balance>` (FGMetrics in FGAircraft,
//! FGMassBalance): the reference geometry, the reference points and the
//! mass, centre of gravity and inertia at load, tanks included.

use super::xml::{elements, Ctx};
use crate::error::Error;
use nalgebra::{Matrix3, Vector3};
use roxmltree::Node;

/// The metrics of an aircraft, JSBSim's units.
#[derive(Debug, Clone, Default)]
pub struct Metrics {
    /// Held properties `(name, value)`: `metrics/Sw-sqft`, ...
    pub props: Vec<(String, f64)>,
    /// `S` (ft^2), `b` (ft), `cbar` (ft).
    pub reference: [f64; 3],
    /// The aerodynamic reference point (structural frame, in).
    pub aero_rp: Vector3<f64>,
}

/// A location element (`<location unit="IN"><x/><y/><z/></location>`)
/// in inches (structural frame).
pub fn location_in(ctx: &Ctx, node: Node) -> Result<Vector3<f64>, Error> {
    let mut v = Vector3::zeros();
    for (i, k) in ["x", "y", "z"].iter().enumerate() {
        if let Some(c) = ctx.child(node, k) {
            let x = ctx.number(c)?;
            let unit = node.attribute("unit").unwrap_or("IN");
            let k = super::xml::convert(unit, "IN")
                .ok_or_else(|| ctx.err(node, format!("unknown length unit `{unit}`")))?;
            v[i] = x * k;
            if !v[i].is_finite() {
                return Err(ctx.err(
                    c,
                    format!("{x} {unit} is beyond the range of a number in inches"),
                ));
            }
        }
    }
    Ok(v)
}

/// A number in JSBSim's unit `native` (`FT2`, `FT`, `LBS`, `SLUG*FT2`, ...)
/// from an element with an optional `unit` attribute (default `native`).
pub fn native(ctx: &Ctx, node: Node, native: &str) -> Result<f64, Error> {
    let x = ctx.number(node)?;
    let unit = node.attribute("unit").unwrap_or(native);
    if unit == native {
        return Ok(x);
    }
    let k = super::xml::convert(unit, native)
        .ok_or_else(|| ctx.err(node, format!("unit `{unit}` does not convert to {native}")))?;
    let v = x * k;
    if !v.is_finite() {
        return Err(ctx.err(
            node,
            format!("{x} {unit} is beyond the range of a number in {native}"),
        ));
    }
    Ok(v)
}

/// Read `<metrics>`.
pub fn metrics(ctx: &Ctx, node: Node) -> Result<Metrics, Error> {
    let mut m = Metrics::default();
    let get = |tag: &str, unit: &str| -> Result<Option<f64>, Error> {
        ctx.child(node, tag)
            .map(|c| native(ctx, c, unit))
            .transpose()
    };
    let sw = get("wingarea", "FT2")?.ok_or_else(|| ctx.err(node, "missing element <wingarea>"))?;
    let bw = get("wingspan", "FT")?.ok_or_else(|| ctx.err(node, "missing element <wingspan>"))?;
    let cbar = get("chord", "FT")?.ok_or_else(|| ctx.err(node, "missing element <chord>"))?;
    let iw = get("wing_incidence", "DEG")?.unwrap_or(0.0);
    let sh = get("htailarea", "FT2")?.unwrap_or(0.0);
    let lh = get("htailarm", "FT")?.unwrap_or(0.0);
    let sv = get("vtailarea", "FT2")?.unwrap_or(0.0);
    let lv = get("vtailarm", "FT")?.unwrap_or(0.0);
    for (n, v) in [("wingarea", sw), ("wingspan", bw), ("chord", cbar)] {
        if v <= 0.0 {
            return Err(ctx.err(node, format!("<{n}> must be positive, got {v}")));
        }
    }
    m.reference = [sw, bw, cbar];
    let props = [
        ("metrics/Sw-sqft", sw),
        ("metrics/bw-ft", bw),
        ("metrics/cbarw-ft", cbar),
        ("metrics/iw-deg", iw),
        ("metrics/iw-rad", iw.to_radians()),
        ("metrics/Sh-sqft", sh),
        ("metrics/lh-ft", lh),
        ("metrics/Sv-sqft", sv),
        ("metrics/lv-ft", lv),
        ("metrics/lh-norm", lh / cbar),
        ("metrics/lv-norm", lv / bw),
        ("metrics/vbarh-norm", sh * lh / (cbar * sw)),
        ("metrics/vbarv-norm", sv * lv / (bw * sw)),
    ];
    m.props
        .extend(props.iter().map(|(n, v)| (n.to_string(), *v)));
    for c in elements(node).filter(|c| c.tag_name().name() == "location") {
        let loc = location_in(ctx, c)?;
        let name = c.attribute("name").unwrap_or("");
        let key = match name {
            "AERORP" => {
                m.aero_rp = loc;
                "aero-rp"
            }
            "EYEPOINT" => "eyepoint",
            "VRP" => "visualrefpoint",
            _ => continue,
        };
        for (i, ax) in ["x", "y", "z"].iter().enumerate() {
            m.props.push((format!("metrics/{key}-{ax}-in"), loc[i]));
        }
    }
    Ok(m)
}

/// A mass at a point (structural frame, in) with its own inertia about its
/// centre (slug ft^2, body axes).
#[derive(Debug, Clone)]
pub struct PointMass {
    /// Weight (lbf).
    pub weight: f64,
    /// Location (in, structural).
    pub location: Vector3<f64>,
    /// Its own inertia about its centre (slug ft^2).
    pub inertia: Matrix3<f64>,
}

/// The mass balance at load, JSBSim's units.
#[derive(Debug, Clone)]
pub struct MassBalance {
    /// Total weight (lbf).
    pub weight: f64,
    /// Centre of gravity (in, structural frame).
    pub cg: Vector3<f64>,
    /// Inertia tensor about the CG, body axes (slug ft^2), `J` of (2.24):
    /// diagonal the moments, off-diagonal minus the products.
    pub inertia: Matrix3<f64>,
}

/// JSBSim's pounds per slug (FGJSBBase's `slugtolb`).
pub const SLUG_TO_LB: f64 = 32.174049;

/// The inertia of a point mass `m` (slug) at `r` (ft, body axes) about the
/// origin: `m (|r|^2 I - r r^T)`.
fn point_inertia(m: f64, r: Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * r.dot(&r) - r * r.transpose()) * m
}

/// The structural frame (in, x aft, z up) to body axes (ft, x forward, z
/// down), for a difference of locations.
pub fn structural_to_body(d: Vector3<f64>) -> Vector3<f64> {
    Vector3::new(-d.x, d.y, -d.z) / 12.0
}

/// Read `<mass_balance>`, with the tanks' contents as point masses.
pub fn mass_balance(ctx: &Ctx, node: Node, tanks: &[PointMass]) -> Result<MassBalance, Error> {
    let get = |tag: &str, unit: &str| -> Result<f64, Error> {
        ctx.child(node, tag)
            .map(|c| native(ctx, c, unit))
            .transpose()
            .map(|v| v.unwrap_or(0.0))
    };
    let (ixx, iyy, izz) = (
        get("ixx", "SLUG*FT2")?,
        get("iyy", "SLUG*FT2")?,
        get("izz", "SLUG*FT2")?,
    );
    let (ixy, ixz, iyz) = (
        get("ixy", "SLUG*FT2")?,
        get("ixz", "SLUG*FT2")?,
        get("iyz", "SLUG*FT2")?,
    );
    // FGMassBalance: no <emptywt> is an empty weight of 0 (the point
    // masses and tanks then make the whole mass)
    let empty = match ctx.child(node, "emptywt") {
        Some(c) => native(ctx, c, "LBS")?,
        None => 0.0,
    };
    if empty < 0.0 {
        return Err(ctx.err(
            node,
            format!("<emptywt> must not be negative, got {empty} lbs"),
        ));
    }
    // the empty CG; FGMassBalance's default is the origin
    let cg_empty = match elements(node)
        .find(|c| c.tag_name().name() == "location" && c.attribute("name") == Some("CG"))
    {
        Some(c) => location_in(ctx, c)?,
        None => Vector3::zeros(),
    };
    // FGMassBalance: negated_crossproduct_inertia (default true) means the
    // file's products enter J with a minus sign
    let neg = node
        .attribute("negated_crossproduct_inertia")
        .map(|v| !(v == "false" || v == "0"))
        .unwrap_or(true);
    let s = if neg { -1.0 } else { 1.0 };
    let j_empty = Matrix3::new(
        ixx,
        s * ixy,
        s * ixz,
        s * ixy,
        iyy,
        s * iyz,
        s * ixz,
        s * iyz,
        izz,
    );
    let mut masses = Vec::new();
    for pm in elements(node).filter(|c| c.tag_name().name() == "pointmass") {
        let w = ctx
            .child(pm, "weight")
            .ok_or_else(|| ctx.err(pm, "missing element <weight>"))
            .and_then(|c| native(ctx, c, "LBS"))?;
        let loc = location_in(ctx, ctx.need(pm, "location")?)?;
        let mut own = Matrix3::zeros();
        if let Some(form) = ctx.child(pm, "form") {
            own = form_inertia(ctx, form, w / SLUG_TO_LB)?;
        } else {
            for (i, k) in ["ixx", "iyy", "izz"].iter().enumerate() {
                if let Some(c) = ctx.child(pm, k) {
                    own[(i, i)] = native(ctx, c, "SLUG*FT2")?;
                }
            }
        }
        masses.push(PointMass {
            weight: w,
            location: loc,
            inertia: own,
        });
    }
    masses.extend(tanks.iter().cloned());
    if let Some(p) = masses.iter().find(|p| p.weight < 0.0) {
        return Err(ctx.err(
            node,
            format!("a point mass or tank weighs {} lbs, below zero", p.weight),
        ));
    }
    let weight = empty + masses.iter().map(|p| p.weight).sum::<f64>();
    if weight <= 0.0 {
        return Err(ctx.err(
            node,
            "the aircraft has no mass: <emptywt>, the point masses and the tanks' contents sum to 0 lbs",
        ));
    }
    let mut moment = cg_empty * empty;
    for p in &masses {
        moment += p.location * p.weight;
    }
    let cg = moment / weight;
    let mut j = j_empty + point_inertia(empty / SLUG_TO_LB, structural_to_body(cg_empty - cg));
    for p in &masses {
        j += p.inertia + point_inertia(p.weight / SLUG_TO_LB, structural_to_body(p.location - cg));
    }
    Ok(MassBalance {
        weight,
        cg,
        inertia: j,
    })
}

/// The inertia of a point mass's `<form shape="...">` (FGMassBalance):
/// tube, solid cylinder, sphere (hollow or solid) with `radius` and
/// `length`, about its centre (slug ft^2).
fn form_inertia(ctx: &Ctx, form: Node, m: f64) -> Result<Matrix3<f64>, Error> {
    let shape = form.attribute("shape").unwrap_or("");
    let radius = ctx
        .child(form, "radius")
        .map(|c| native(ctx, c, "FT"))
        .transpose()?
        .unwrap_or(0.0);
    let length = ctx
        .child(form, "length")
        .map(|c| native(ctx, c, "FT"))
        .transpose()?
        .unwrap_or(0.0);
    let (r2, l2) = (radius * radius, length * length);
    let d = match shape {
        "tube" => [
            m * r2,
            m * (6.0 * r2 + l2) / 12.0,
            m * (6.0 * r2 + l2) / 12.0,
        ],
        "cylinder" => [
            0.5 * m * r2,
            m * (3.0 * r2 + l2) / 12.0,
            m * (3.0 * r2 + l2) / 12.0,
        ],
        "sphere" => [2.0 * m * r2 / 3.0; 3],
        "ball" => [0.4 * m * r2; 3],
        o => {
            return Err(ctx.err(
                form,
                format!("unsupported point-mass shape `{o}` (tube, cylinder, sphere, ball)"),
            ))
        }
    };
    Ok(Matrix3::from_diagonal(&Vector3::new(d[0], d[1], d[2])))
}
