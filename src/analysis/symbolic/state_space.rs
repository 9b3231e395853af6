//! `A = -M^-1 K` and `B = M^-1 U` (2.102), (2.109) of the chapter's
//! decoupled forms as formulas.
//!
//! `M^-1 = adj(M) / det(M)`, with `det(M)` the product of the determinants
//! of the diagonal blocks of `M`'s block-triangular form (the strongly
//! connected components of its pattern of non-zero entries): for the
//! longitudinal form `Jy1 ((m1 - c1 CX_udot)(m1 - c1 CZ_alphadot) - c1^2
//! CX_alphadot CZ_udot)`, for the lateral form `(m1 - b1 CY_betadot) (Jx1
//! Jz1 - Jxz1^2) cos(theta0)`. Each entry of `A`, `B` is a numerator over
//! those factors, every factor that divides the numerator exactly (by
//! multivariate division) cancelled. `M` is invertible exactly where no
//! factor is zero; those are the conditions the output lists.

use super::normal::{Monomial, Poly, RatFn, Relations};
use num_rational::BigRational;
use num_traits::{One, Zero};
use std::cmp::Ordering;

/// A formula `num / (f1 f2 ...)`: a rational function over a product of
/// polynomial factors.
#[derive(Debug, Clone, PartialEq)]
pub struct Quotient {
    /// The numerator (a rational function whose denominator is a monomial).
    pub num: RatFn,
    /// The remaining factors of the denominator.
    pub factors: Vec<Poly>,
}

impl Quotient {
    /// The quotient as one rational function.
    pub fn to_ratfn(&self) -> RatFn {
        let mut den = self.num.den.clone();
        for f in &self.factors {
            den = den.mul(f);
        }
        RatFn {
            num: self.num.num.clone(),
            den,
        }
    }
}

/// The state-space matrices of a decoupled form.
#[derive(Debug, Clone)]
pub struct StateSpace {
    /// `A = -M^-1 K`.
    pub a: Vec<Vec<Quotient>>,
    /// `B = M^-1 U`.
    pub b: Vec<Vec<Quotient>>,
    /// The factors of `det(M)` (non-constant ones): `M` is invertible where
    /// none of them is zero.
    pub det_factors: Vec<Poly>,
}

/// Compare two monomials in lex order (atom 0 most significant).
fn lex(a: &Monomial, b: &Monomial) -> Ordering {
    let (mut i, mut j) = (0, 0);
    loop {
        match (a.get(i), b.get(j)) {
            (None, None) => return Ordering::Equal,
            (Some(_), None) => return Ordering::Greater,
            (None, Some(_)) => return Ordering::Less,
            (Some(&(x, e)), Some(&(y, f))) => {
                if x != y {
                    // the one with the smaller atom has a positive exponent
                    // there, the other zero
                    return if x < y {
                        Ordering::Greater
                    } else {
                        Ordering::Less
                    };
                }
                if e != f {
                    return e.cmp(&f);
                }
                i += 1;
                j += 1;
            }
        }
    }
}

fn leading(p: &Poly) -> Option<(&Monomial, &BigRational)> {
    p.terms.iter().max_by(|a, b| lex(a.0, b.0))
}

/// `n / f` when `f` divides `n` exactly (multivariate division in lex
/// order with zero remainder).
pub fn divide_exact(n: &Poly, f: &Poly) -> Option<Poly> {
    let (lf, cf) = leading(f)?;
    let (lf, cf) = (lf.clone(), cf.clone());
    let mut r = n.clone();
    let mut q = Poly::zero();
    let mut steps = 0;
    while !r.is_zero() {
        steps += 1;
        if steps > 10_000 {
            return None;
        }
        let (lr, cr) = leading(&r)?;
        let m = Poly::term(lr.clone(), BigRational::one()).div_monomial(&lf)?;
        let (mono, _) = m.as_term()?;
        let c = cr / &cf;
        let mono = mono.clone();
        q = q.add(&Poly::term(mono.clone(), c.clone()));
        r = r.sub(&f.mul_term(&mono, &c));
    }
    Some(q)
}

/// The determinant by Laplace expansion along the first row (skipping zero
/// entries).
fn det(m: &[Vec<RatFn>]) -> RatFn {
    let n = m.len();
    if n == 0 {
        return RatFn::poly(Poly::one());
    }
    if n == 1 {
        return m[0][0].clone();
    }
    let mut acc = RatFn::zero();
    for j in 0..n {
        if m[0][j].is_zero() {
            continue;
        }
        let minor: Vec<Vec<RatFn>> = (1..n)
            .map(|i| {
                (0..n)
                    .filter(|&k| k != j)
                    .map(|k| m[i][k].clone())
                    .collect()
            })
            .collect();
        let t = m[0][j].mul(&det(&minor));
        acc = if j % 2 == 0 { acc.add(&t) } else { acc.sub(&t) };
    }
    acc
}

/// The strongly connected components of the pattern of `m` (edge `i -> j`
/// where `m[i][j]` is not zero), each a list of indices.
fn blocks(m: &[Vec<RatFn>]) -> Vec<Vec<usize>> {
    let n = m.len();
    // reachability by Floyd-Warshall (n <= 9)
    let mut r = vec![vec![false; n]; n];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = i == j || !m[i][j].is_zero();
        }
    }
    for k in 0..n {
        for i in 0..n {
            for j in 0..n {
                if r[i][k] && r[k][j] {
                    r[i][j] = true;
                }
            }
        }
    }
    let mut seen = vec![false; n];
    let mut out = Vec::new();
    for i in 0..n {
        if seen[i] {
            continue;
        }
        let comp: Vec<usize> = (0..n).filter(|&j| r[i][j] && r[j][i]).collect();
        for &j in &comp {
            seen[j] = true;
        }
        out.push(comp);
    }
    out
}

fn cancel(num: RatFn, factors: &[Poly], rel: &Relations) -> Quotient {
    let mut n = num;
    let mut left = Vec::new();
    for f in factors {
        // as it is, or reduced modulo the side relations
        let q = divide_exact(&n.num, f).or_else(|| divide_exact(&rel.reduce(&n.num), f));
        match q {
            Some(q) if !f.is_zero() => n.num = q,
            _ => left.push(f.clone()),
        }
    }
    // a constant factor is folded into the numerator
    let mut kept = Vec::new();
    for f in left {
        match f.as_constant() {
            Some(c) if !c.is_zero() => {
                n.num = n.num.mul_term(&Vec::new(), &(BigRational::one() / c));
            }
            _ => kept.push(f),
        }
    }
    // a single-term factor goes into the monomial denominator
    let mut out = Vec::new();
    for f in kept {
        if let Some((m, c)) = f.as_term() {
            n.den = n.den.mul_term(m, c);
        } else {
            out.push(f);
        }
    }
    Quotient {
        num: n.tidy(),
        factors: out,
    }
}

/// `A` and `B` of a decoupled form from its `M`, `K`, `U` (`None` when
/// `M` is singular identically).
pub fn state_space(
    m: &[Vec<RatFn>],
    k: &[Vec<RatFn>],
    u: &[Vec<RatFn>],
    rel: &Relations,
) -> Option<StateSpace> {
    let n = m.len();
    // det(M) as the product of its blocks' determinants
    let mut factors: Vec<Poly> = Vec::new();
    let mut den_mono = RatFn::poly(Poly::one());
    for b in blocks(m) {
        let sub: Vec<Vec<RatFn>> = b
            .iter()
            .map(|&i| b.iter().map(|&j| m[i][j].clone()).collect())
            .collect();
        let d = det(&sub);
        if rel.is_zero(&d) {
            return None;
        }
        // the block determinant's own denominator (a monomial) goes up
        den_mono = den_mono.mul(&RatFn::poly(d.den.clone()));
        let p = rel.reduce(&d.num);
        // split off a monomial factor
        let content = p.monomial_content();
        let p = p.div_monomial(&content).unwrap_or(p);
        if !content.is_empty() {
            factors.push(Poly::term(content, BigRational::one()));
        }
        factors.push(p);
    }
    let full_det = det(m);
    // adj(M)[i][j] = (-1)^(i+j) minor(j, i)
    let adj: Vec<Vec<RatFn>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let minor: Vec<Vec<RatFn>> = (0..n)
                        .filter(|&r| r != j)
                        .map(|r| {
                            (0..n)
                                .filter(|&c| c != i)
                                .map(|c| m[r][c].clone())
                                .collect()
                        })
                        .collect();
                    let d = det(&minor);
                    if (i + j) % 2 == 0 {
                        d
                    } else {
                        d.neg()
                    }
                })
                .collect()
        })
        .collect();
    // det(M) = den_mono^-1 * prod(factors) * (a constant): check and fold
    let mut prod = Poly::one();
    for f in &factors {
        prod = prod.mul(f);
    }
    let check = RatFn {
        num: prod,
        den: Poly::one(),
    }
    .div(&den_mono)?;
    // full_det / check is a constant (checked by exact division)
    let a = rel.reduce(&full_det.num.mul(&check.den));
    let b = rel.reduce(&check.num.mul(&full_det.den));
    let ratio_c = divide_exact(&a, &b)?.as_constant()?;
    if ratio_c.is_zero() {
        return None;
    }
    let scale = RatFn {
        num: den_mono
            .num
            .mul_term(&Vec::new(), &(BigRational::one() / ratio_c)),
        den: Poly::one(),
    };
    let prod_entry = |rhs: &[Vec<RatFn>], i: usize, j: usize, sign: bool| -> Quotient {
        let mut acc = RatFn::zero();
        for (kk, row) in rhs.iter().enumerate() {
            if adj[i][kk].is_zero() || row[j].is_zero() {
                continue;
            }
            acc = acc.add(&adj[i][kk].mul(&row[j]));
        }
        let acc = acc.mul(&scale);
        let acc = if sign { acc.neg() } else { acc };
        cancel(acc, &factors, rel)
    };
    let a = (0..n)
        .map(|i| (0..k[0].len()).map(|j| prod_entry(k, i, j, true)).collect())
        .collect();
    let b = (0..n)
        .map(|i| {
            (0..u[0].len())
                .map(|j| prod_entry(u, i, j, false))
                .collect()
        })
        .collect();
    let det_factors = factors
        .into_iter()
        .filter(|f| f.as_constant().is_none())
        .collect();
    Some(StateSpace { a, b, det_factors })
}
