//! A small Cholesky factorisation `G = L Lᵀ` that skips the structural zeros
//! of the coordination system's matrix `G = w I + J_F J_Fᵀ` (n × n, n = the
//! actuated DoFs).
//!
//! `G` couples two DoFs only when some muscle spans both, so it is block
//! structured (each limb, the trunk). At load the union pattern over all
//! muscles is ordered by greedy minimum degree (Tinney & Walker 1967; George &
//! Liu 1989, "The evolution of the minimum degree ordering algorithm", SIAM
//! Review 31), which puts the limbs first and the trunk they share last, and
//! the fill of the factor is computed symbolically. The numeric factorisation
//! then visits only the structural non-zeros of `L`. Storage is a dense n × n
//! row-major array in the permuted order (n is at most a few dozen).

/// The ordering and the symbolic structure of the factor.
#[derive(Clone, Debug)]
pub(crate) struct CholeskyPattern {
    n: usize,
    /// `perm[k]` = original index placed at position k.
    perm: Vec<usize>,
    /// `inv[i]` = position of original index i.
    inv: Vec<usize>,
    /// Row i of L (permuted): columns `cols[row_start[i]..row_start[i+1]]`, all < i, ascending.
    row_start: Vec<usize>,
    cols: Vec<usize>,
    /// Column k of L (permuted): rows `col_rows[col_start[k]..col_start[k+1]]`, all > k, ascending.
    col_start: Vec<usize>,
    col_rows: Vec<usize>,
}

impl CholeskyPattern {
    /// Orders and analyses the pattern made of the given cliques (each a set
    /// of original indices < n that are mutually coupled).
    pub(crate) fn new<'a>(n: usize, cliques: impl Iterator<Item = &'a [usize]>) -> CholeskyPattern {
        let mut adj = vec![vec![false; n]; n];
        for c in cliques {
            for &i in c {
                for &j in c {
                    if i != j {
                        adj[i][j] = true;
                    }
                }
            }
        }
        // Greedy minimum degree with explicit fill (n is small).
        let mut eliminated = vec![false; n];
        let mut perm = Vec::with_capacity(n);
        for _ in 0..n {
            let degree = |i: usize| (0..n).filter(|&j| !eliminated[j] && adj[i][j]).count();
            let next = (0..n)
                .filter(|&i| !eliminated[i])
                .min_by_key(|&i| (degree(i), i))
                .unwrap_or(0);
            let nbrs: Vec<usize> = (0..n).filter(|&j| !eliminated[j] && adj[next][j]).collect();
            for &a in &nbrs {
                for &b in &nbrs {
                    if a != b {
                        adj[a][b] = true;
                    }
                }
            }
            eliminated[next] = true;
            perm.push(next);
        }
        let mut inv = vec![0; n];
        for (k, &i) in perm.iter().enumerate() {
            inv[i] = k;
        }
        // With the filled adjacency, row i of L has the columns j < i adjacent to i.
        let mut row_start = vec![0];
        let mut cols = Vec::new();
        for i in 0..n {
            for j in 0..i {
                if adj[perm[i]][perm[j]] {
                    cols.push(j);
                }
            }
            row_start.push(cols.len());
        }
        let mut col_start = vec![0];
        let mut col_rows = Vec::new();
        for k in 0..n {
            for i in k + 1..n {
                if adj[perm[i]][perm[k]] {
                    col_rows.push(i);
                }
            }
            col_start.push(col_rows.len());
        }
        CholeskyPattern {
            n,
            perm,
            inv,
            row_start,
            cols,
            col_start,
            col_rows,
        }
    }

    /// Matrix size.
    pub(crate) fn n(&self) -> usize {
        self.n
    }

    /// Position of original index `i` in the permuted order.
    #[inline]
    pub(crate) fn position(&self, i: usize) -> usize {
        self.inv[i]
    }

    #[inline]
    fn row(&self, i: usize) -> &[usize] {
        &self.cols[self.row_start[i]..self.row_start[i + 1]]
    }

    /// Factorises in place the permuted lower triangle in `a` (row-major n × n,
    /// entries outside the pattern must be zero). Returns the position of a
    /// non-positive pivot on failure.
    pub(crate) fn factor(&self, a: &mut [f64]) -> Result<(), usize> {
        let n = self.n;
        for i in 0..n {
            let row_i = self.row(i);
            for &j in row_i {
                let mut s = a[i * n + j];
                for &k in self.row(j) {
                    s -= a[i * n + k] * a[j * n + k];
                }
                a[i * n + j] = s / a[j * n + j];
            }
            let mut d = a[i * n + i];
            for &k in row_i {
                d -= a[i * n + k] * a[i * n + k];
            }
            if d.is_nan() || d <= 0.0 {
                return Err(i);
            }
            a[i * n + i] = d.sqrt();
        }
        Ok(())
    }

    /// Solves `L Lᵀ x = b` in the permuted order, in place (`x` holds `b` on entry).
    pub(crate) fn solve(&self, l: &[f64], x: &mut [f64]) {
        let n = self.n;
        for i in 0..n {
            let mut s = x[i];
            for &k in self.row(i) {
                s -= l[i * n + k] * x[k];
            }
            x[i] = s / l[i * n + i];
        }
        for i in (0..n).rev() {
            x[i] /= l[i * n + i];
            let xi = x[i];
            for &k in self.row(i) {
                x[k] -= l[i * n + k] * xi;
            }
        }
    }

    /// Rank-one modification of a factor in place: `L Lᵀ ± x xᵀ` (`add`
    /// selects the sign), where the non-zeros of `x` (permuted order, length
    /// n, overwritten) are a clique of the pattern, such as one muscle's
    /// DoFs, so the result keeps the pattern (Gill, Golub, Murray & Saunders
    /// 1974, "Methods for modifying matrix factorizations", Math. Comp. 28).
    /// Visits only the columns on the elimination path of `x`. Returns the
    /// position of a pivot that a downdate would make non-positive; `l` is
    /// then partly modified and must be factorised afresh.
    pub(crate) fn modify(&self, l: &mut [f64], x: &mut [f64], add: bool) -> Result<(), usize> {
        let n = self.n;
        let sign = if add { 1.0 } else { -1.0 };
        for k in 0..n {
            let xk = x[k];
            if xk == 0.0 {
                continue;
            }
            let lkk = l[k * n + k];
            let r2 = lkk * lkk + sign * xk * xk;
            if r2.is_nan() || r2 <= 0.0 {
                return Err(k);
            }
            let r = r2.sqrt();
            let inv_lkk = 1.0 / lkk;
            let (c, s) = (r * inv_lkk, xk * inv_lkk);
            let (inv_c, signed_s) = (lkk / r, sign * s);
            l[k * n + k] = r;
            x[k] = 0.0;
            for &i in &self.col_rows[self.col_start[k]..self.col_start[k + 1]] {
                let lik = (l[i * n + k] + signed_s * x[i]) * inv_c;
                l[i * n + k] = lik;
                x[i] = c * x[i] - s * lik;
            }
        }
        Ok(())
    }

    /// The original index at permuted position `k`.
    #[inline]
    pub(crate) fn original(&self, k: usize) -> usize {
        self.perm[k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factor_and_solve_match_dense() {
        // Two 3-blocks coupled through a shared index: an arrowhead.
        let cliques: Vec<Vec<usize>> = vec![vec![0, 1, 6], vec![2, 3], vec![3, 4, 6], vec![5]];
        let p = CholeskyPattern::new(7, cliques.iter().map(|c| c.as_slice()));
        let n = 7;
        // G = I + Σ c cᵀ with column values from the cliques.
        let mut g = vec![0.0; n * n];
        for i in 0..n {
            g[i * n + i] = 1.0;
        }
        for (ci, c) in cliques.iter().enumerate() {
            for (a, &i) in c.iter().enumerate() {
                for (b, &j) in c.iter().enumerate() {
                    g[i * n + j] += (1.0 + ci as f64 + a as f64) * (2.0 - 0.5 * b as f64);
                    g[j * n + i] += (1.0 + ci as f64 + a as f64) * (2.0 - 0.5 * b as f64);
                }
            }
        }
        // Make it SPD by diagonal dominance.
        for i in 0..n {
            let s: f64 = (0..n).map(|j| g[i * n + j].abs()).sum();
            g[i * n + i] += s;
        }
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..=i {
                a[p.position(i).max(p.position(j)) * n + p.position(i).min(p.position(j))] =
                    g[i * n + j];
            }
        }
        p.factor(&mut a).unwrap();
        let b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let mut x = vec![0.0; n];
        for i in 0..n {
            x[p.position(i)] = b[i];
        }
        p.solve(&a, &mut x);
        for i in 0..n {
            let gx: f64 = (0..n).map(|j| g[i * n + j] * x[p.position(j)]).sum();
            assert!((gx - b[i]).abs() < 1e-12, "row {i}: {gx} vs {}", b[i]);
        }
        // The shared index is eliminated last.
        assert_eq!(p.original(n - 1), 6);
        // Adding then removing a clique's column x xᵀ: the factor of G + x xᵀ,
        // then back to that of G.
        let clique = &cliques[2];
        let column = |scale: f64| {
            let mut x = vec![0.0; n];
            for (a, &i) in clique.iter().enumerate() {
                x[p.position(i)] = scale * (0.5 + a as f64);
            }
            x
        };
        let factor0 = a.clone();
        p.modify(&mut a, &mut column(3.0), true).unwrap();
        let mut x = vec![0.0; n];
        for i in 0..n {
            x[p.position(i)] = b[i];
        }
        p.solve(&a, &mut x);
        let xc = column(3.0);
        let xtx: f64 = (0..n).map(|k| xc[k] * x[k]).sum();
        for i in 0..n {
            let gx: f64 = (0..n).map(|j| g[i * n + j] * x[p.position(j)]).sum::<f64>()
                + xc[p.position(i)] * xtx;
            assert!(
                (gx - b[i]).abs() < 1e-10,
                "updated row {i}: {gx} vs {}",
                b[i]
            );
        }
        p.modify(&mut a, &mut column(3.0), false).unwrap();
        for (u, v) in a.iter().zip(&factor0) {
            assert!((u - v).abs() < 1e-12, "downdate: {u} vs {v}");
        }
        // A downdate that removes more than the matrix holds is refused.
        assert!(p.modify(&mut a, &mut column(1e3), false).is_err());
    }
}
