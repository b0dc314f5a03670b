//! Matrix products with nalgebra's rounding, faster where a dimension is
//! small.
//!
//! nalgebra multiplies dynamic matrices with matrixmultiply's kernels when
//! the result and the left factor have more than 5 rows and more than 5
//! columns each. Otherwise it goes column by column, one axpy per term:
//! each element is its first term's product, then every further product is
//! added in turn, unfused, and stored back after each term. The network's
//! output layer (4 classes) takes that path in three products of every
//! pass. Here those sums are made in the same order, each element held in a
//! register over all its terms, so every bit is nalgebra's.

use nalgebra::{DMatrix, DMatrixView};

/// Above this in every dimension nalgebra hands a product to matrixmultiply.
const SMALL_DIM: usize = 5;

/// A column-major matrix borrowed as a slice.
#[derive(Clone, Copy, Debug)]
pub struct Columns<'a> {
    data: &'a [f64],
    rows: usize,
    cols: usize,
}

impl<'a> Columns<'a> {
    /// `data` read as `rows` x `cols`, column by column.
    pub fn new(data: &'a [f64], rows: usize, cols: usize) -> Self {
        assert_eq!(data.len(), rows * cols, "a {rows} x {cols} matrix");
        Columns { data, rows, cols }
    }

    fn view(self) -> DMatrixView<'a, f64> {
        DMatrixView::from_slice(self.data, self.rows, self.cols)
    }

    fn column(self, j: usize) -> &'a [f64] {
        &self.data[j * self.rows..(j + 1) * self.rows]
    }
}

impl<'a> From<&'a DMatrix<f64>> for Columns<'a> {
    fn from(m: &'a DMatrix<f64>) -> Self {
        Columns::new(m.as_slice(), m.nrows(), m.ncols())
    }
}

/// `a * b`, to the bit as nalgebra's.
pub fn product(a: Columns, b: Columns) -> DMatrix<f64> {
    assert_eq!(a.cols, b.rows, "a product's inner dimensions");
    if uses_matrixmultiply(a.rows, b.cols, a.cols) {
        return a.view() * b.view();
    }
    small::<false>(a, b, a.rows)
}

/// `a^T * b`, to the bit as nalgebra's `a.transpose() * b`, without the
/// transposed copy.
pub fn transposed_product(a: Columns, b: Columns) -> DMatrix<f64> {
    assert_eq!(a.rows, b.rows, "a transposed product's inner dimensions");
    if uses_matrixmultiply(a.cols, b.cols, a.rows) {
        return a.view().transpose() * b.view();
    }
    small::<true>(a, b, a.cols)
}

/// Whether nalgebra computes an `m` x `n` result of `k` terms with
/// matrixmultiply (which sums in its own blocked order).
fn uses_matrixmultiply(m: usize, n: usize, k: usize) -> bool {
    m > SMALL_DIM && n > SMALL_DIM && k > SMALL_DIM
}

/// The `m` rows of `a` (of `a^T` if `TRANSPOSED`) times `b`, in blocks of
/// 4 x 4 elements, the edges in smaller ones.
fn small<const TRANSPOSED: bool>(a: Columns, b: Columns, m: usize) -> DMatrix<f64> {
    let n = b.cols;
    let mut y = DMatrix::zeros(m, n);
    if b.rows == 0 {
        return y;
    }
    let (rows, cols) = (m / 4 * 4, n / 4 * 4);
    for j in (0..cols).step_by(4) {
        for i in (0..rows).step_by(4) {
            block::<TRANSPOSED, 4, 4>(a, b, (i, j), &mut y);
        }
        for i in rows..m {
            block::<TRANSPOSED, 1, 4>(a, b, (i, j), &mut y);
        }
    }
    for j in cols..n {
        for i in (0..rows).step_by(4) {
            block::<TRANSPOSED, 4, 1>(a, b, (i, j), &mut y);
        }
        for i in rows..m {
            block::<TRANSPOSED, 1, 1>(a, b, (i, j), &mut y);
        }
    }
    y
}

/// The `R` x `C` elements of `y` from (`i0`, `j0`): each the product of its
/// first terms, then each further term's product added in order.
fn block<const TRANSPOSED: bool, const R: usize, const C: usize>(
    a: Columns,
    b: Columns,
    (i0, j0): (usize, usize),
    y: &mut DMatrix<f64>,
) {
    let terms = b.rows;
    let b: [&[f64]; C] = std::array::from_fn(|c| b.column(j0 + c));
    let rows_of_a: [&[f64]; R] =
        std::array::from_fn(|r| if TRANSPOSED { a.column(i0 + r) } else { &[] });
    // Term k of each row and of each column of the block.
    let term = |k: usize| -> ([f64; R], [f64; C]) {
        let x = if TRANSPOSED {
            std::array::from_fn(|r| rows_of_a[r][k])
        } else {
            a.column(k)[i0..i0 + R].try_into().expect("R rows")
        };
        (x, std::array::from_fn(|c| b[c][k]))
    };
    let (x, w) = term(0);
    let mut acc: [[f64; R]; C] = std::array::from_fn(|c| x.map(|v| v * w[c]));
    for k in 1..terms {
        let (x, w) = term(k);
        for (column, w) in acc.iter_mut().zip(w) {
            for (sum, x) in column.iter_mut().zip(x) {
                *sum += x * w;
            }
        }
    }
    for (c, column) in acc.iter().enumerate() {
        for (r, v) in column.iter().enumerate() {
            y[(i0 + r, j0 + c)] = *v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values whose products and sums round: a different order of addition
    /// or a fused multiply-add shows in the last bits.
    fn matrix(rows: usize, cols: usize, seed: u64) -> DMatrix<f64> {
        let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        DMatrix::from_fn(rows, cols, |_, _| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
    }

    /// The first element (column-major) whose bits differ, if any.
    fn first_difference(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Option<(usize, f64, f64)> {
        assert_eq!(a.shape(), b.shape());
        let pairs = a.iter().zip(b.iter()).enumerate();
        pairs
            .map(|(i, (x, y))| (i, *x, *y))
            .find(|(_, x, y)| x.to_bits() != y.to_bits())
    }

    #[test]
    fn products_have_nalgebras_bits_on_either_path() {
        for (m, k, n) in [
            (1200, 10, 4),
            (1200, 4, 10),
            (4, 1200, 10),
            (7, 3, 5),
            (6, 6, 6),
            (9, 20, 13),
            (1, 1, 1),
            (5, 0, 3),
        ] {
            let (a, b) = (matrix(m, k, 1), matrix(k, n, 2));
            let ours = product((&a).into(), (&b).into());
            let theirs = &a * &b;
            assert_eq!(
                first_difference(&ours, &theirs),
                None,
                "{m} x {k} times {k} x {n}"
            );
            let at = a.transpose();
            let ours = transposed_product((&at).into(), (&b).into());
            let theirs = at.transpose() * &b;
            assert_eq!(
                first_difference(&ours, &theirs),
                None,
                "the transpose of {k} x {m} times {k} x {n}"
            );
        }
    }
}
