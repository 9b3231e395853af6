//! The variables of the build-up ([`Variable`]) and the coefficients built
//! from them: a [`Term`] is a gain times a monomial times an optional table,
//! a [`Coefficient`] a compiled sum of terms, [`Drag`] the polar plus terms.

use super::tables::Table;
use crate::error::{Error, Result};
use crate::model::scalar::{lift, Scalar};

/// Number of [`Variable`]s a term may depend on.
pub const N_VARIABLES: usize = 10;

/// Highest power of a variable in a term.
pub const MAX_POWER: u8 = 3;

/// The variables of the build-up: aerodynamic angles (rad), nondimensional
/// rates, and the controls (throttle 0..1, deflections in rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Variable {
    /// Angle of attack `alpha = atan2(W, U)` (rad).
    Alpha = 0,
    /// Sideslip `beta = asin(V / V_a)` (rad).
    Beta = 1,
    /// Nondimensional roll rate `ph = p b / (2 V_a)`.
    Ph = 2,
    /// Nondimensional pitch rate `qh = q c / (2 V_a)`.
    Qh = 3,
    /// Nondimensional yaw rate `rh = r b / (2 V_a)`.
    Rh = 4,
    /// Nondimensional alpha-dot `adh = alphadot c / (2 V_a)`.
    Adh = 5,
    /// Throttle `dT` (0..1).
    DT = 6,
    /// Elevator `de` (rad).
    De = 7,
    /// Aileron `da` (rad).
    Da = 8,
    /// Rudder `dr` (rad).
    Dr = 9,
}

impl Variable {
    /// Every variable, in index order.
    pub const ALL: [Variable; N_VARIABLES] = [
        Variable::Alpha,
        Variable::Beta,
        Variable::Ph,
        Variable::Qh,
        Variable::Rh,
        Variable::Adh,
        Variable::DT,
        Variable::De,
        Variable::Da,
        Variable::Dr,
    ];

    /// The name used in aircraft files (`alpha`, `beta`, `ph`, `qh`, `rh`,
    /// `adh`, `dT`, `de`, `da`, `dr`).
    pub fn name(self) -> &'static str {
        match self {
            Variable::Alpha => "alpha",
            Variable::Beta => "beta",
            Variable::Ph => "ph",
            Variable::Qh => "qh",
            Variable::Rh => "rh",
            Variable::Adh => "adh",
            Variable::DT => "dT",
            Variable::De => "de",
            Variable::Da => "da",
            Variable::Dr => "dr",
        }
    }

    /// The variable of a file name, if any.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|v| v.name() == s)
    }

    /// True for the angles (rad), which may be given in degrees through
    /// `_deg` keys.
    pub fn is_angle(self) -> bool {
        matches!(
            self,
            Variable::Alpha | Variable::Beta | Variable::De | Variable::Da | Variable::Dr
        )
    }

    /// Index into [`AeroState::values`].
    ///
    /// [`AeroState::values`]: super::AeroState::values
    pub fn index(self) -> usize {
        self as usize
    }
}

/// One term of a coefficient: `gain * prod(var^power) * table`, the table
/// factor omitted when `table` is `None`.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The gain (per rad^power for angles).
    pub gain: f64,
    /// The monomial: variables with their powers (1 to 3).
    pub factors: Vec<(Variable, u8)>,
    /// An optional table factor.
    pub table: Option<Table>,
}

impl Term {
    /// A constant term.
    pub fn constant(gain: f64) -> Self {
        Self {
            gain,
            factors: Vec::new(),
            table: None,
        }
    }

    /// `gain * var`.
    pub fn linear(var: Variable, gain: f64) -> Self {
        Self {
            gain,
            factors: vec![(var, 1)],
            table: None,
        }
    }

    /// `gain * var^power`.
    pub fn power(var: Variable, power: u8, gain: f64) -> Self {
        Self {
            gain,
            factors: vec![(var, power)],
            table: None,
        }
    }

    /// A table, times an optional monomial, times `gain`.
    pub fn table(table: Table, factors: Vec<(Variable, u8)>, gain: f64) -> Self {
        Self {
            gain,
            factors,
            table: Some(table),
        }
    }

    /// The term's value at the given variables.
    #[inline]
    pub fn eval<D: Scalar>(&self, vars: &[D; N_VARIABLES]) -> D {
        if self.table.is_none() {
            match self.factors.as_slice() {
                [] => return lift(self.gain),
                [(var, 1)] => return vars[var.index()] * self.gain,
                _ => {}
            }
        }
        let mut v: Option<D> = None;
        for &(var, p) in &self.factors {
            let x = vars[var.index()];
            for _ in 0..p {
                v = Some(match v {
                    None => x,
                    Some(a) => a * x,
                });
            }
        }
        if let Some(t) = &self.table {
            let tv = t.eval(vars);
            v = Some(match v {
                None => tv,
                Some(a) => a * tv,
            });
        }
        match v {
            None => lift(self.gain),
            Some(a) => a * self.gain,
        }
    }

    /// Validate: finite gain, powers 1..=3, valid table.
    pub fn validate(&self, coefficient: &str) -> Result<()> {
        if !self.gain.is_finite() {
            return Err(Error::InvalidParameter {
                field: coefficient.into(),
                reason: format!(
                    "term gain must be finite, got {}",
                    crate::text::compact(self.gain)
                ),
            });
        }
        for &(v, p) in &self.factors {
            if p == 0 || p > MAX_POWER {
                return Err(Error::InvalidParameter {
                    field: coefficient.into(),
                    reason: format!("power of {} must be 1 to {MAX_POWER}, got {p}", v.name()),
                });
            }
        }
        if let Some(t) = &self.table {
            t.validate()?;
        }
        Ok(())
    }
}

/// A coefficient as a sum of terms (nondimensional).
///
/// The terms are compiled, on construction, into a flat list of operations
/// in the same order (constant terms summed apart, `gain * var` terms
/// inline, the rest evaluated as terms), so that the evaluation does not
/// walk the terms' vectors; the result is the same, operation for
/// operation, as summing [`Term::eval`] over the terms.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Coefficient {
    terms: Vec<Term>,
    ops: Vec<Op>,
    /// The `(index, gain)` of every operation when all are linear (the
    /// common case, the trainer's), else empty: evaluated without matching
    /// on the operation.
    linear: Vec<(usize, f64)>,
    constant: f64,
    has_tables: bool,
}

/// One compiled operation of a [`Coefficient`].
#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    /// `s += vars[index] * gain`.
    Linear(usize, f64),
    /// `s += terms[k].eval(vars)`.
    Term(usize),
}

impl Coefficient {
    /// A coefficient from its terms.
    pub fn new(terms: Vec<Term>) -> Self {
        let mut ops = Vec::with_capacity(terms.len());
        let mut constant = 0.0;
        for (k, t) in terms.iter().enumerate() {
            if t.table.is_none() {
                match t.factors.as_slice() {
                    [] => {
                        constant += t.gain;
                        continue;
                    }
                    [(var, 1)] => {
                        ops.push(Op::Linear(var.index(), t.gain));
                        continue;
                    }
                    _ => {}
                }
            }
            ops.push(Op::Term(k));
        }
        let has_tables = terms.iter().any(|t| t.table.is_some());
        let linear = ops
            .iter()
            .map(|op| match *op {
                Op::Linear(i, gain) => Some((i, gain)),
                Op::Term(_) => None,
            })
            .collect::<Option<Vec<_>>>()
            .unwrap_or_default();
        Self {
            terms,
            ops,
            linear,
            constant,
            has_tables,
        }
    }

    /// The coefficient `c0 + sum gain_i var_i`, the trainer's form.
    pub fn affine(c0: f64, linear: &[(Variable, f64)]) -> Self {
        let mut terms = Vec::with_capacity(linear.len() + 1);
        if c0 != 0.0 {
            terms.push(Term::constant(c0));
        }
        terms.extend(linear.iter().map(|&(v, g)| Term::linear(v, g)));
        Self::new(terms)
    }

    /// The terms, in the order of the file.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// Whether any term has a table factor.
    pub fn has_tables(&self) -> bool {
        self.has_tables
    }

    /// The value at the given variables.
    #[inline]
    pub fn eval<D: Scalar>(&self, vars: &[D; N_VARIABLES]) -> D {
        let mut s = D::zero();
        if self.linear.len() == self.ops.len() {
            // all linear (same operations, same order)
            for &(i, gain) in &self.linear {
                s += vars[i] * gain;
            }
            return s + self.constant;
        }
        for op in &self.ops {
            match *op {
                // the common linear term, accumulated in place (no
                // temporary dual)
                Op::Linear(i, gain) => s += vars[i] * gain,
                Op::Term(k) => s += self.terms[k].eval(vars),
            }
        }
        s + self.constant
    }

    pub(super) fn tables(&self) -> impl Iterator<Item = &Table> {
        self.terms.iter().filter_map(|t| t.table.as_ref())
    }
}

/// Drag: the polar `CD0 + k CL^2` plus optional extra terms.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Drag {
    /// Zero-lift drag coefficient `CD0`.
    pub cd0: f64,
    /// Induced-drag factor `k` of `k CL^2`.
    pub k: f64,
    /// Extra terms added to the polar.
    pub extra: Coefficient,
}
