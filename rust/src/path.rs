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
        let (k, n, p) = (self.degree, self.n_joints, self.pieces());
        let [q, dq, ddq, dddq] = out;
        let scale = [1.0, length, length * length, length * length * length];
        for (row, &si) in s.iter().enumerate() {
            let x = x_start + length * si;
            let i = self.piece(x);
            let h = x - self.breaks[i];
            for j in 0..n {
                // Horner for the value and the first three derivatives at once
                let (mut v0, mut v1, mut v2, mut v3) = (0.0, 0.0, 0.0, 0.0);
                for m in 0..=k {
                    let c = self.coef[(m * p + i) * n + j];
                    v3 = v3 * h + 3.0 * v2;
                    v2 = v2 * h + 2.0 * v1;
                    v1 = v1 * h + v0;
                    v0 = v0 * h + c;
                }
                // v2 holds q''/2 and v3 q'''/6 (the derivatives of the Taylor sums, by Horner's scheme)
                let at = row * n + j;
                q[at] = v0;
                dq[at] = v1 * scale[1];
                ddq[at] = v2 * scale[2];
                dddq[at] = v3 * scale[3];
            }
        }
    }
}
