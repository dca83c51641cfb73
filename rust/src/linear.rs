//! The piecewise-linear max-speed LP for the joint limits from the path itself: the row points, the path
//! there, the time unit, the velocity caps at the nodes, the rows (rows.rs) and their greedy solution
//! (reachability.rs), as the general route (src/pathpacer/planner.py, families.py, scaling.py) places and
//! builds them. The projected dynamics of a torque limit come from the caller (Pinocchio), between the two
//! halves: ``RowPoints::new`` and ``problem``.

use crate::path::PiecewisePolynomial;
use crate::reachability::{self, Failure, NO_CAP};
use crate::rows::{self, Limits, Points, Samples, Sides};

/// A path as pieces on the spline's own parameter x = x_start + length · s.
pub struct Path<'a> {
    pub pieces: PiecewisePolynomial<'a>,
    pub x_start: f64,
    pub length: f64,
}

impl Path<'_> {
    /// q, q', q'', q''' (M, n) at ``s``.
    pub fn evaluate(&self, s: &[f64]) -> [Vec<f64>; 4] {
        let size = s.len() * self.pieces.n_joints;
        let mut out = [vec![0.0; size], vec![0.0; size], vec![0.0; size], vec![0.0; size]];
        {
            let [a, b, c, d] = &mut out;
            self.pieces.evaluate(s, self.x_start, self.length, [a, b, c, d]);
        }
        out
    }
}

/// The row points of a plan and the path at them: the samples are the nodes (each once), then the points
/// inside the intervals (``spacing`` of the path apart at most, families.inner_points), then the ``extra``
/// points (both sides of the path's corners and of friction reversals); the row points are both ends of
/// every interval, then the samples after the nodes, each with a velocity row.
pub struct RowPoints {
    pub interval: Vec<i64>,
    pub theta: Vec<f64>,
    pub sample: Vec<i64>,
    pub velocity_row: Vec<bool>,
    /// Path parameter of each sample, and the path there: q, q', q'', q''' (S, n).
    pub s: Vec<f64>,
    pub samples: [Vec<f64>; 4],
}

impl RowPoints {
    pub fn new(path: &Path, grid: &[f64], spacing: f64, extra_k: &[i64], extra_theta: &[f64]) -> RowPoints {
        let n = grid.len() - 1;
        let span = grid[n] - grid[0];
        let mut interval: Vec<i64> = (0..n as i64).chain(0..n as i64).collect();
        let mut theta: Vec<f64> = std::iter::repeat_n(0.0, n).chain(std::iter::repeat_n(1.0, n)).collect();
        let mut sample: Vec<i64> = (0..n as i64).chain(1..=n as i64).collect();
        let mut s = grid.to_vec();
        let mut add = |k: usize, t: f64, interval: &mut Vec<i64>, theta: &mut Vec<f64>, sample: &mut Vec<i64>| {
            interval.push(k as i64);
            theta.push(t);
            sample.push(s.len() as i64);
            s.push(grid[k] + t * (grid[k + 1] - grid[k]));
        };
        for k in 0..n {
            let width = (grid[k + 1] - grid[k]) / span;
            let count = ((width / spacing - 1e-9).ceil() as i64 - 1).max(0);
            for rank in 0..count {
                add(k, (rank + 1) as f64 / (count + 1) as f64, &mut interval, &mut theta, &mut sample);
            }
        }
        for (&k, &t) in extra_k.iter().zip(extra_theta) {
            add(k as usize, t, &mut interval, &mut theta, &mut sample);
        }
        let velocity_row = (0..interval.len()).map(|i| i >= 2 * n).collect();
        let samples = path.evaluate(&s);
        RowPoints { interval, theta, sample, velocity_row, s, samples }
    }
}

/// The largest z (n_nodes,) the velocity limit allows at each of the first ``n_nodes`` samples:
/// min over joints of (v / q')² on the side of q' (inf where no joint bounds it), as ``JointVelocity.caps``.
pub fn velocity_caps(dq: &[f64], velocity: &Sides, n_nodes: usize, n: usize) -> Vec<f64> {
    (0..n_nodes)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let rate = dq[i * n + j];
                    let side = if rate >= 0.0 { velocity.upper[j] } else { -velocity.lower[j] };
                    (side / rate.abs()).powi(2)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// The time unit T [s] of scaling.time_unit: the power of two nearest to 1/√z_typ, z_typ the median over the
/// nodes of the largest z that the velocity caps and the acceleration limit allow there (A/|q''| and A/|q'|);
/// 1 without a finite one.
pub fn time_unit(caps: &[f64], dq: &[f64], ddq: &[f64], acceleration: Option<&Sides>, n: usize) -> f64 {
    let mut z: Vec<f64> = caps.to_vec();
    if let Some(a) = acceleration {
        for (i, zi) in z.iter_mut().enumerate() {
            for j in 0..n {
                let limit = a.upper[j].min(-a.lower[j]);
                *zi = zi.min(limit / ddq[i * n + j].abs()).min(limit / dq[i * n + j].abs());
            }
        }
    }
    let mut z: Vec<f64> = z.into_iter().filter(|v| v.is_finite() && *v > 0.0).collect();
    if z.is_empty() {
        return 1.0;
    }
    z.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let middle = z.len() / 2;
    let median = if z.len() % 2 == 1 { z[middle] } else { 0.5 * (z[middle - 1] + z[middle]) };
    (-0.5 * median.log2()).round_ties_even().exp2()
}

/// Why a plan is left to the general route.
#[derive(Debug, PartialEq)]
pub enum Unsolved {
    /// The rows leave no profile: the exact LP and the diagnosis must speak.
    Infeasible,
    /// q' = 0 at a node with a velocity limit: the general route caps z there by its neighbours' midpoints.
    OpenNode,
    /// No limit bounds z somewhere.
    Unbounded,
}

/// What the caller fixes: the squared boundary speeds [1/s²] and the nodes where the motion stops.
pub struct Ends<'a> {
    pub z_start: f64,
    pub z_end: f64,
    pub stop_nodes: &'a [i64],
}

/// The problem in its time unit ``seconds`` (z̃ = z T²): the rows and the column bounds.
pub struct Problem {
    pub rows: rows::OwnedRows,
    pub col_lower: Vec<f64>,
    pub col_upper: Vec<f64>,
    pub seconds: f64,
}

impl Problem {
    /// The greedy profile z (n_nodes,) in the time unit.
    pub fn solve(&self) -> Result<Vec<f64>, Unsolved> {
        match reachability::solve(&self.rows.view(), &self.col_lower, &self.col_upper, false) {
            Ok(solution) if solution.z.iter().all(|v| *v < 0.1 * NO_CAP) => Ok(solution.z),
            Ok(_) => Err(Unsolved::Unbounded),
            Err(Failure::EmptySet(_)) | Err(Failure::StartOutside) => Err(Unsolved::Infeasible),
        }
    }
}

/// The largest z at a node in the time unit, as planner.Z_CEILING (where the path nearly stops the velocity caps
/// reach 1e13 there: no solver keeps its accuracy over such a range).
pub const Z_CEILING: f64 = 1e8;

/// The problem for the limits in SI and, with a torque limit, the projected dynamics (a, b, c) (S, n) in SI at
/// the samples.
pub fn problem(points: &RowPoints, grid: &[f64], limits: &Limits, torque: Option<[&[f64]; 3]>, ends: &Ends,
               n: usize) -> Result<Problem, Unsolved> {
    let n_nodes = grid.len();
    let (dq, ddq) = (&points.samples[1], &points.samples[2]);
    let caps_si = match &limits.velocity {
        Some(v) => velocity_caps(dq, v, n_nodes, n),
        None => vec![f64::INFINITY; n_nodes],
    };
    let seconds = time_unit(&caps_si, dq, ddq, limits.acceleration.as_ref(), n);
    let square = seconds * seconds;
    // HiGHS reads bounds from 1e20 on as infinite: such a cap (in the unit) marks a node where the path stops
    if limits.velocity.is_some() && caps_si.iter().any(|c| !(c * square < 1e20)) {
        return Err(Unsolved::OpenNode);
    }
    // every limit in the time unit: velocity · T, acceleration and torque · T² (powers of two: exact)
    let scaled = |sides: &Option<Sides>, power: i32| {
        sides.as_ref().map(|s| {
            let f = seconds.powi(power);
            (s.lower.iter().map(|x| x * f).collect::<Vec<_>>(), s.upper.iter().map(|x| x * f).collect::<Vec<_>>())
        })
    };
    let (velocity, acceleration, torque_sides) =
        (scaled(&limits.velocity, 1), scaled(&limits.acceleration, 2), scaled(&limits.torque, 2));
    fn sides(pair: &Option<(Vec<f64>, Vec<f64>)>) -> Option<Sides<'_>> {
        pair.as_ref().map(|(lower, upper)| Sides { lower, upper })
    }
    let in_unit = Limits { velocity: sides(&velocity), acceleration: sides(&acceleration), torque: sides(&torque_sides) };
    let c_unit: Option<Vec<f64>> = torque.map(|[_, _, c]| c.iter().map(|x| x * square).collect());
    let samples = Samples {
        dq,
        ddq,
        torque: torque.map(|[a, b, _]| [a, b, c_unit.as_deref().unwrap()]),
    };
    let row_points = Points {
        interval: &points.interval,
        theta: &points.theta,
        sample: &points.sample,
        velocity_row: &points.velocity_row,
    };
    let rows = rows::linear_rows(grid, &row_points, &samples, &in_unit, n);
    // the columns: 0 ≤ z_k ≤ cap_k (T² cap_k in the unit, at most Z_CEILING), 0 at a stop, the ends fixed
    let mut col_lower = vec![0.0; n_nodes];
    let mut col_upper: Vec<f64> = caps_si.iter().map(|c| (c * square).min(Z_CEILING)).collect();
    for &k in ends.stop_nodes {
        col_upper[k as usize] = 0.0;
    }
    col_lower[0] = ends.z_start * square;
    col_upper[0] = ends.z_start * square;
    col_lower[n_nodes - 1] = ends.z_end * square;
    col_upper[n_nodes - 1] = ends.z_end * square;
    Ok(Problem { rows, col_lower, col_upper, seconds })
}
