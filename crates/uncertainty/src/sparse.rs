//! Compressed sparse rows: the storage of every transition and observation table.
//!
//! A RockSample(7,8) transition table is 12,545 × 12,545 per action but holds one entry
//! per row; Tag's observation table has one per row. Dense storage would take gigabytes,
//! so every table is a [`SparseMatrix`] and every product walks only its non-zeros.

/// A row-major sparse matrix of `f64` in compressed-row form (no explicit zeros).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SparseMatrix {
    cols: usize,
    start: Vec<usize>,
    index: Vec<u32>,
    value: Vec<f64>,
}

impl SparseMatrix {
    /// Builds a matrix from rows of `(column, value)` pairs; each row is sorted by column,
    /// duplicate columns are summed and zeros are dropped.
    ///
    /// # Panics
    /// When a column is `>= cols` (callers validate indices first).
    pub fn from_rows(cols: usize, rows: impl IntoIterator<Item = Vec<(u32, f64)>>) -> Self {
        let mut m = SparseMatrix {
            cols,
            start: vec![0],
            index: Vec::new(),
            value: Vec::new(),
        };
        for mut row in rows {
            row.sort_by_key(|&(j, _)| j);
            let row_begin = m.index.len();
            for (j, v) in row {
                assert!((j as usize) < cols, "column {j} out of range {cols}");
                if m.index.len() > row_begin && *m.index.last().unwrap() == j {
                    *m.value.last_mut().unwrap() += v;
                } else {
                    m.index.push(j);
                    m.value.push(v);
                }
            }
            // Drop entries that are (or summed to) zero.
            let mut w = row_begin;
            for r in row_begin..m.index.len() {
                if m.value[r] != 0.0 {
                    m.index[w] = m.index[r];
                    m.value[w] = m.value[r];
                    w += 1;
                }
            }
            m.index.truncate(w);
            m.value.truncate(w);
            m.start.push(m.index.len());
        }
        m
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.start.len() - 1
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Number of stored (non-zero) entries.
    pub fn nnz(&self) -> usize {
        self.index.len()
    }

    /// Row `r` as parallel slices of column indices (ascending) and values.
    #[inline]
    pub fn row(&self, r: usize) -> (&[u32], &[f64]) {
        let (a, b) = (self.start[r], self.start[r + 1]);
        (&self.index[a..b], &self.value[a..b])
    }

    /// The entry at `(r, c)` (zero when not stored); a binary search in the row.
    pub fn get(&self, r: usize, c: usize) -> f64 {
        let (idx, val) = self.row(r);
        match idx.binary_search(&(c as u32)) {
            Ok(k) => val[k],
            Err(_) => 0.0,
        }
    }

    /// The sum of row `r`.
    pub fn row_sum(&self, r: usize) -> f64 {
        self.row(r).1.iter().sum()
    }

    /// `y = M x` for a dense `x` of length `cols` (`y` has length `rows`).
    pub fn mul_dense(&self, x: &[f64], y: &mut [f64]) {
        for (r, out) in y.iter_mut().enumerate().take(self.rows()) {
            let (idx, val) = self.row(r);
            *out = idx.iter().zip(val).map(|(&j, &v)| v * x[j as usize]).sum();
        }
    }

    /// The transpose.
    pub fn transpose(&self) -> SparseMatrix {
        let mut rows: Vec<Vec<(u32, f64)>> = vec![Vec::new(); self.cols];
        for r in 0..self.rows() {
            let (idx, val) = self.row(r);
            for (&j, &v) in idx.iter().zip(val) {
                rows[j as usize].push((r as u32, v));
            }
        }
        SparseMatrix::from_rows(self.rows(), rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_sorted_summed_and_zero_free() {
        let m = SparseMatrix::from_rows(
            3,
            vec![
                vec![(2, 0.5), (0, 0.25), (2, 0.25)],
                vec![],
                vec![(1, 0.0), (0, 1.0)],
            ],
        );
        assert_eq!(m.rows(), 3);
        assert_eq!(m.nnz(), 3);
        assert_eq!(m.row(0), (&[0u32, 2][..], &[0.25, 0.75][..]));
        assert_eq!(m.row(1).0.len(), 0);
        assert_eq!(m.get(2, 0), 1.0);
        assert_eq!(m.get(2, 1), 0.0);
        assert_eq!(m.row_sum(0), 1.0);
        let t = m.transpose();
        assert_eq!(t.get(2, 0), 0.75);
        assert_eq!(t.get(0, 2), 1.0);
        let mut y = [0.0; 3];
        m.mul_dense(&[1.0, 2.0, 4.0], &mut y);
        assert_eq!(y, [3.25, 0.0, 1.0]);
    }
}
