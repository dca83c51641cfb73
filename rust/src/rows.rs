//! The rows of the piecewise-linear max-speed LP for the joint limits (velocity, acceleration, torque), built
//! straight from the path at the row points, as the limit kinds build them (src/pathpacer/kinds/joint_*.py,
//! then ``RowBlock.in_units_of_its_limit`` and the pairing of solvers/reachability.py), with the same
//! arithmetic in the same order.
//!
//! A point θ of interval k has z = (1 − θ) z_k + θ z_{k+1} and z' = (z_{k+1} − z_k) / Δ_k, so every row
//! ``lower ≤ c_z z + c_dz z' ≤ upper`` reads ``lower ≤ α z_k + β z_{k+1} ≤ upper``:
//! - velocity (only at points with a velocity row, for the joint with the smallest cap (v / q')²):
//!   q'² z ≤ v² on the side of q';
//! - acceleration: q'' z + ½ q' z' within [lower, upper];
//! - torque: b z + a z' + c within [lower, upper] (the projected dynamics, without viscous friction).
//!
//! Each row is divided by its limit's magnitude (max(upper, −lower), squared for velocity; 1 where that is
//! not a finite positive number), so that its bounds are of order one. A joint whose limit is unset on both
//! sides has no rows.

use crate::reachability::Rows;

/// A joint limit's bounds (n,) in the problem's time unit.
pub struct Sides<'a> {
    pub lower: &'a [f64],
    pub upper: &'a [f64],
}

/// The row points: interval ``interval[i]``, position ``theta[i]`` in it, the path there in row ``sample[i]``
/// of the samples; ``velocity_row[i]`` if it gets a velocity row (points inside intervals: at the nodes the
/// velocity limit bounds z as a column cap instead).
pub struct Points<'a> {
    pub interval: &'a [i64],
    pub theta: &'a [f64],
    pub sample: &'a [i64],
    pub velocity_row: &'a [bool],
}

/// The path's q', q'' (S, n) at the samples, and the projected dynamics a, b, c (S, n) with a torque limit.
pub struct Samples<'a> {
    pub dq: &'a [f64],
    pub ddq: &'a [f64],
    pub torque: Option<[&'a [f64]; 3]>,
}

pub struct Limits<'a> {
    pub velocity: Option<Sides<'a>>,
    pub acceleration: Option<Sides<'a>>,
    pub torque: Option<Sides<'a>>,
}

/// Rows lower ≤ α z_k + β z_{k+1} ≤ upper, owned.
#[derive(Default)]
pub struct OwnedRows {
    pub interval: Vec<i64>,
    pub alpha: Vec<f64>,
    pub beta: Vec<f64>,
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
}

impl OwnedRows {
    pub fn view(&self) -> Rows<'_> {
        Rows { interval: &self.interval, alpha: &self.alpha, beta: &self.beta, lower: &self.lower, upper: &self.upper }
    }

    /// The row ``lower ≤ c_z z + c_dz z' ≤ upper`` (already divided by its scale) at a point of interval k.
    #[allow(clippy::too_many_arguments)]
    fn push(&mut self, k: i64, theta: f64, width: f64, c_z: f64, c_dz: f64, lower: f64, upper: f64) {
        // z = (1 − θ) z_k + θ z_{k+1}, z' = (−1/Δ) z_k + (1/Δ) z_{k+1}: linear_point_maps' weights
        let (slope_k, slope_next) = (-1.0 / width, 1.0 / width);
        self.interval.push(k);
        self.alpha.push(c_z * (1.0 - theta) + c_dz * slope_k);
        self.beta.push(c_z * theta + c_dz * slope_next);
        self.lower.push(lower);
        self.upper.push(upper);
    }
}

/// A limit's magnitude as the rows' unit: 1 where it is not a finite positive number.
fn unit_of(scale: f64) -> f64 {
    if scale.is_finite() && scale > 0.0 {
        scale
    } else {
        1.0
    }
}

/// Every row at every point, point by point, limit by limit (velocity, acceleration, torque), joint by joint.
pub fn linear_rows(grid: &[f64], points: &Points, samples: &Samples, limits: &Limits, n: usize) -> OwnedRows {
    let mut rows = OwnedRows::default();
    let capacity = points.interval.len() * (2 * n + 1);
    rows.interval.reserve(capacity);
    rows.alpha.reserve(capacity);
    rows.beta.reserve(capacity);
    rows.lower.reserve(capacity);
    rows.upper.reserve(capacity);
    let magnitude = |sides: &Sides, j: usize| sides.upper[j].max(-sides.lower[j]);
    let unset = |sides: &Sides, j: usize| sides.upper[j].is_infinite() && sides.lower[j].is_infinite();
    for i in 0..points.interval.len() {
        let k = points.interval[i];
        let theta = points.theta[i];
        let width = grid[k as usize + 1] - grid[k as usize];
        let at = points.sample[i] as usize * n;
        let (dq, ddq) = (&samples.dq[at..at + n], &samples.ddq[at..at + n]);
        if let (Some(v), true) = (&limits.velocity, points.velocity_row[i]) {
            // only the joint with the smallest cap binds: its row alone (the first of equal caps, as argmin)
            let mut best: Option<(usize, f64)> = None;
            for j in 0..n {
                let side = if dq[j] >= 0.0 { v.upper[j] } else { -v.lower[j] };
                let cap = (side / dq[j].abs()).powi(2);
                if best.is_none_or(|(_, c)| cap < c) {
                    best = Some((j, cap));
                }
            }
            if let Some((j, cap)) = best {
                if cap.is_finite() && !unset(v, j) {
                    let side = if dq[j] >= 0.0 { v.upper[j] } else { -v.lower[j] };
                    let scale = unit_of(magnitude(v, j).powi(2));
                    rows.push(k, theta, width, dq[j].powi(2) / scale, 0.0 / scale, f64::NEG_INFINITY / scale,
                              side.powi(2) / scale);
                }
            }
        }
        if let Some(a) = &limits.acceleration {
            for j in 0..n {
                if unset(a, j) {
                    continue;
                }
                let scale = unit_of(magnitude(a, j));
                rows.push(k, theta, width, ddq[j] / scale, 0.5 * dq[j] / scale, a.lower[j] / scale - 0.0 / scale,
                          a.upper[j] / scale - 0.0 / scale);
            }
        }
        if let (Some(t), Some([pa, pb, pc])) = (&limits.torque, &samples.torque) {
            for j in 0..n {
                if unset(t, j) {
                    continue;
                }
                let scale = unit_of(magnitude(t, j));
                let constant = pc[at + j] / scale;
                rows.push(k, theta, width, pb[at + j] / scale, pa[at + j] / scale, t.lower[j] / scale - constant,
                          t.upper[j] / scale - constant);
            }
        }
    }
    rows
}
