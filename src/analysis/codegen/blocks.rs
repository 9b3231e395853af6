//! `A = -M^-1 K`, `B = M^-1 U` (2.103), (2.110) solved on the expression
//! graph: `M` is permuted to block lower-triangular form by the strongly
//! connected components of its pattern (row `i` depends on column `j` when
//! `M[i][j]` is not the constant 0), each diagonal block is inverted by
//! its adjugate over its determinant, and the blocks are solved in turn
//! (block forward substitution). `det M` is the product of the blocks'
//! determinants, so `M` is singular exactly when one of them is zero, and
//! the generated code then yields a non-finite `A` (reported by its status).
//!
//! For the rigid aircraft the blocks have at most three rows: the
//! aerodynamic model sees `v'` but not `omega'` or `e'`, so `M` is `[[F, 0,
//! 0], [G, J, 0], [0, 0, S321]]` or finer, whatever the model.

use crate::model::symbolic::{Graph, NodeId};

/// Tarjan's strongly connected components of the pattern `nz` (`n x n`,
/// row-major), in solve order: each component depends only on components
/// listed before it.
fn components(n: usize, nz: &[bool]) -> Vec<Vec<usize>> {
    struct St<'a> {
        n: usize,
        nz: &'a [bool],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut St, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on[v] = true;
        for w in 0..s.n {
            if w == v || !s.nz[v * s.n + w] {
                continue;
            }
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on[w] => s.low[v] = s.low[v].min(iw),
                _ => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut c = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on[w] = false;
                c.push(w);
                if w == v {
                    break;
                }
            }
            c.sort_unstable();
            s.out.push(c);
        }
    }
    let mut s = St {
        n,
        nz,
        index: vec![None; n],
        low: vec![0; n],
        on: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

/// `sum_k a[k] * b[k]` on the graph (zeros dropped by the graph).
fn dot(g: &mut Graph, terms: &[(NodeId, NodeId)]) -> NodeId {
    let mut s = crate::model::symbolic::graph::ZERO;
    for (a, b) in terms {
        let p = g.mul(*a, *b);
        s = g.add(s, p);
    }
    s
}

/// The inverse of the square block `m` (`n x n`, row-major node ids) as
/// node ids: by the adjugate for `n <= 3`, else by Gauss-Jordan elimination
/// in row order (no pivoting; the rigid aircraft never needs it).
fn inverse(g: &mut Graph, n: usize, m: &[NodeId]) -> Vec<NodeId> {
    let e = |i: usize, j: usize| m[i * n + j];
    match n {
        1 => vec![g.pow(e(0, 0), -1)],
        2 => {
            let ad = g.mul(e(0, 0), e(1, 1));
            let bc = g.mul(e(0, 1), e(1, 0));
            let det = g.sub(ad, bc);
            let r = g.pow(det, -1);
            let nb = g.neg(e(0, 1));
            let nc = g.neg(e(1, 0));
            [e(1, 1), nb, nc, e(0, 0)]
                .into_iter()
                .map(|x| g.mul(x, r))
                .collect()
        }
        3 => {
            // cofactor C[i][j] = (-1)^(i+j) minor(i, j); inverse = C^T / det
            let mut cof = [crate::model::symbolic::graph::ZERO; 9];
            for i in 0..3 {
                for j in 0..3 {
                    let (r0, r1) = match i {
                        0 => (1, 2),
                        1 => (0, 2),
                        _ => (0, 1),
                    };
                    let (c0, c1) = match j {
                        0 => (1, 2),
                        1 => (0, 2),
                        _ => (0, 1),
                    };
                    let p = g.mul(e(r0, c0), e(r1, c1));
                    let q = g.mul(e(r0, c1), e(r1, c0));
                    let minor = g.sub(p, q);
                    cof[i * 3 + j] = if (i + j) % 2 == 0 {
                        minor
                    } else {
                        g.neg(minor)
                    };
                }
            }
            let det = dot(
                g,
                &[(e(0, 0), cof[0]), (e(0, 1), cof[1]), (e(0, 2), cof[2])],
            );
            let r = g.pow(det, -1);
            (0..9)
                .map(|k| {
                    let (i, j) = (k / 3, k % 3);
                    g.mul(cof[j * 3 + i], r)
                })
                .collect()
        }
        _ => {
            // Gauss-Jordan on [m | I] in row order
            let mut a: Vec<Vec<NodeId>> = (0..n)
                .map(|i| {
                    let mut row: Vec<NodeId> = (0..n).map(|j| e(i, j)).collect();
                    row.extend((0..n).map(|j| {
                        if i == j {
                            crate::model::symbolic::graph::ONE
                        } else {
                            crate::model::symbolic::graph::ZERO
                        }
                    }));
                    row
                })
                .collect();
            for p in 0..n {
                let rp = g.pow(a[p][p], -1);
                a[p] = a[p].iter().map(|x| g.mul(*x, rp)).collect();
                for r in 0..n {
                    if r == p {
                        continue;
                    }
                    let f = a[r][p];
                    a[r] = a[r]
                        .iter()
                        .zip(&a[p])
                        .map(|(x, y)| {
                            let t = g.mul(f, *y);
                            g.sub(*x, t)
                        })
                        .collect();
                }
            }
            (0..n * n).map(|k| a[k / n][n + k % n]).collect()
        }
    }
}

/// `A = -M^-1 K` (`n x n`) and `B = M^-1 U` (`n x nu`), all row-major node
/// ids, with the diagonal blocks used (state indices, in solve order).
pub fn state_space(
    g: &mut Graph,
    m: &[NodeId],
    k: &[NodeId],
    u: &[NodeId],
) -> (Vec<NodeId>, Vec<NodeId>, Vec<Vec<usize>>) {
    let zero = crate::model::symbolic::graph::ZERO;
    let n = (m.len() as f64).sqrt() as usize;
    let nu = u.len() / n;
    let nz: Vec<bool> = m.iter().map(|e| *e != zero).collect();
    let blocks = components(n, &nz);
    // right-hand sides: [-K | U], rows of n + nu
    let w = n + nu;
    let mut rhs: Vec<NodeId> = Vec::with_capacity(n * w);
    for i in 0..n {
        for j in 0..n {
            let x = g.neg(k[i * n + j]);
            rhs.push(x);
        }
        for j in 0..nu {
            rhs.push(u[i * nu + j]);
        }
    }
    let mut y = vec![zero; n * w];
    let mut solved: Vec<usize> = Vec::new();
    for blk in &blocks {
        let s = blk.len();
        // r_b = rhs_b - M[b][solved] Y[solved]
        let mut r: Vec<NodeId> = Vec::with_capacity(s * w);
        for &i in blk {
            for c in 0..w {
                let terms: Vec<(NodeId, NodeId)> = solved
                    .iter()
                    .map(|&j| (m[i * n + j], y[j * w + c]))
                    .collect();
                let t = dot(g, &terms);
                let v = g.sub(rhs[i * w + c], t);
                r.push(v);
            }
        }
        let sub: Vec<NodeId> = blk
            .iter()
            .flat_map(|&i| blk.iter().map(move |&j| (i, j)))
            .map(|(i, j)| m[i * n + j])
            .collect();
        let inv = inverse(g, s, &sub);
        for (a, &i) in blk.iter().enumerate() {
            for c in 0..w {
                let terms: Vec<(NodeId, NodeId)> =
                    (0..s).map(|b| (inv[a * s + b], r[b * w + c])).collect();
                y[i * w + c] = dot(g, &terms);
            }
        }
        solved.extend(blk.iter().copied());
    }
    let a = (0..n * n).map(|q| y[(q / n) * w + q % n]).collect();
    let b = (0..n * nu).map(|q| y[(q / nu) * w + n + q % nu]).collect();
    (a, b, blocks)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_come_in_solve_order() {
        // 0 depends on 2; 1 and 2 on each other; 3 alone
        let mut nz = vec![false; 16];
        for (i, j) in [(0, 0), (0, 2), (1, 1), (1, 2), (2, 1), (2, 2), (3, 3)] {
            nz[i * 4 + j] = true;
        }
        let c = components(4, &nz);
        let pos = |v: usize| c.iter().position(|b| b.contains(&v)).unwrap();
        assert_eq!(c.len(), 3);
        assert_eq!(pos(1), pos(2));
        assert!(pos(2) < pos(0), "{c:?}");
    }
}
