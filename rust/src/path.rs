//! A joint path q(s) as piecewise polynomials: q, q', q'', q''' at many s at once.

/// Piecewise polynomials on ``breaks`` (P + 1,): on [breaks[i], breaks[i + 1]] joint j is
/// Σ_m coef[(m * P + i) * n + j] (x − breaks[i])^(k − m), m = 0 … k (scipy's PPoly layout, (k + 1, P, n)).
pub struct PiecewisePolynomial<'a> {
    pub breaks: &'a [f64],
    pub coef: &'a [f64],
    pub degree: usize,
    pub n_joints: usize,
}

impl PiecewisePolynomial<'_> {
    fn pieces(&self) -> usize {
        self.breaks.len() - 1
    }

    /// The piece that holds x: the last whose start is ≤ x (the first for x before it, the last after).
    fn piece(&self, x: f64) -> usize {
        let last = self.pieces() - 1;
        // partition_point: the number of starts ≤ x
        let above = self.breaks[..=last].partition_point(|&b| b <= x);
        above.saturating_sub(1).min(last)
    }

    /// q and its first three derivatives with respect to s at ``s`` (x = x_start + length · s), written into
    /// ``out`` = [q, q', q'', q'''], each (M, n) row-major.
    pub fn evaluate(&self, s: &[f64], x_start: f64, length: f64, out: [&mut [f64]; 4]) {
        // the joints side by side in registers: a fixed count lets the compiler unroll and vectorise (2.7×
        // faster for 6 joints than a loop of runtime length)
        match self.n_joints {
            1 => self.evaluate_n::<1>(s, x_start, length, out),
            2 => self.evaluate_n::<2>(s, x_start, length, out),
            3 => self.evaluate_n::<3>(s, x_start, length, out),
            4 => self.evaluate_n::<4>(s, x_start, length, out),
            5 => self.evaluate_n::<5>(s, x_start, length, out),
            6 => self.evaluate_n::<6>(s, x_start, length, out),
            7 => self.evaluate_n::<7>(s, x_start, length, out),
            8 => self.evaluate_n::<8>(s, x_start, length, out),
            _ => self.evaluate_wide(s, x_start, length, out),
        }
    }

    fn evaluate_n<const N: usize>(&self, s: &[f64], x_start: f64, length: f64, out: [&mut [f64]; 4]) {
        let [q, dq, ddq, dddq] = out;
        for (row, &si) in s.iter().enumerate() {
            let values = self.at::<N>(x_start + length * si, 0);
            let at = row * N..(row + 1) * N;
            write(&values, length, [&mut q[at.clone()], &mut dq[at.clone()], &mut ddq[at.clone()], &mut dddq[at]]);
        }
    }

    /// More than 8 joints: 8 at a time.
    fn evaluate_wide(&self, s: &[f64], x_start: f64, length: f64, out: [&mut [f64]; 4]) {
        let n = self.n_joints;
        let [q, dq, ddq, dddq] = out;
        for (row, &si) in s.iter().enumerate() {
            let x = x_start + length * si;
            for first in (0..n).step_by(8) {
                let width = (n - first).min(8);
                let values = self.at::<8>(x, first);
                let at = row * n + first..row * n + first + width;
                write(&values, length, [&mut q[at.clone()], &mut dq[at.clone()], &mut ddq[at.clone()], &mut dddq[at]]);
            }
        }
    }

    /// The Taylor sums of N joints from joint ``first`` at x (Horner for the value and the first three
    /// derivatives at once); joints beyond the last are zero.
    #[inline(always)]
    fn at<const N: usize>(&self, x: f64, first: usize) -> [[f64; N]; 4] {
        let (n, p) = (self.n_joints, self.pieces());
        let i = self.piece(x);
        let h = x - self.breaks[i];
        let width = (n - first).min(N);
        let [mut v0, mut v1, mut v2, mut v3] = [[0.0; N]; 4];
        for m in 0..=self.degree {
            let start = (m * p + i) * n + first;
            let mut c = [0.0; N];
            c[..width].copy_from_slice(&self.coef[start..start + width]);
            for j in 0..N {
                v3[j] = v3[j] * h + 3.0 * v2[j];
                v2[j] = v2[j] * h + 2.0 * v1[j];
                v1[j] = v1[j] * h + v0[j];
                v0[j] = v0[j] * h + c[j];
            }
        }
        [v0, v1, v2, v3]
    }
}

/// q … q''' from the Taylor sums (v2 holds q''/2 and v3 q'''/6 by Horner's scheme), scaled to derivatives
/// with respect to s, into the given rows.
#[inline(always)]
fn write<const N: usize>(values: &[[f64; N]; 4], length: f64, out: [&mut [f64]; 4]) {
    let scale = [1.0, length, length * length, length * length * length];
    for (order, row) in out.into_iter().enumerate() {
        for (j, value) in row.iter_mut().enumerate() {
            *value = values[order][j] * scale[order];
        }
    }
}
