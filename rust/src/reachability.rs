//! Reachability analysis of the piecewise-linear max-speed LP.
//!
//! Variables z_0 … z_N (squared path speed at the grid nodes). Every row couples only the two nodes of one
//! interval k: lower ≤ α z_k + β z_{k+1} ≤ upper. Each node has its column bounds z_k ∈ [col_lower, col_upper]
//! (the first and last fixed to the boundary speeds).
//!
//! Backward pass: the controllable set K_k, the z_k from which some z_{k+1} ∈ K_{k+1} keeps interval k's rows,
//! is an interval: its ends are two 2-variable LPs over (z_k, z_{k+1}), solved by Seidel's incremental
//! algorithm. Forward pass: from z_0, each z_{k+1} is the largest value in K_{k+1} that interval k's rows
//! allow with z_k fixed, a 1-variable problem. O(N) in all.

/// A stand-in for "no cap" (a column without a velocity limit): large, but far from overflow when multiplied
/// by a row's coefficients.
pub const NO_CAP: f64 = 1e100;

/// Relative margin by which each controllable set is shrunk after the backward pass, so that the forward pass
/// always finds a non-empty range despite rounding in the LPs.
const SET_MARGIN: f64 = 1e-12;

/// Rounding allowed in the two-variable LPs, relative to the size of the numbers involved.
const RELATIVE_TOLERANCE: f64 = 1e-13;

/// Half-plane a·p ≤ b with |a| = 1; ``slot``: its place among its interval's half-planes (before the shuffle).
#[derive(Clone, Copy, Debug)]
struct HalfPlane {
    a: [f64; 2],
    b: f64,
    slot: u32,
}

/// No half-plane (the box) defines a vertex.
const NO_SLOT: u32 = u32::MAX;

/// Why a solve stopped without a profile.
#[derive(Debug, PartialEq)]
pub enum Failure {
    /// The rows of interval k (with the later ones) leave no z_k within its bounds.
    EmptySet(usize),
    /// z_0 = the start value lies outside K_0 (the start speed cannot be kept to the end).
    StartOutside,
}

pub struct Rows<'a> {
    pub interval: &'a [i64],
    pub alpha: &'a [f64],
    pub beta: &'a [f64],
    pub lower: &'a [f64],
    pub upper: &'a [f64],
}

/// Rows grouped by interval: the indices of interval k's rows are order[start[k]..start[k + 1]].
fn group(interval: &[i64], n_intervals: usize) -> (Vec<usize>, Vec<usize>) {
    let mut start = vec![0usize; n_intervals + 1];
    for &k in interval {
        start[k as usize + 1] += 1;
    }
    for k in 0..n_intervals {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut order = vec![0usize; interval.len()];
    for (r, &k) in interval.iter().enumerate() {
        order[fill[k as usize]] = r;
        fill[k as usize] += 1;
    }
    (order, start)
}

/// The half-planes of one interval's rows in (z_k, z_{k+1}); Err if a row without coefficients is broken.
fn half_planes(rows: &Rows, indices: &[usize], out: &mut Vec<HalfPlane>) -> Result<(), ()> {
    out.clear();
    for &r in indices {
        let (alpha, beta) = (rows.alpha[r], rows.beta[r]);
        let norm = (alpha * alpha + beta * beta).sqrt(); // not hypot: 10× slower, and rows are in units of their limit
        let (lower, upper) = (rows.lower[r], rows.upper[r]);
        if norm == 0.0 {
            if lower > 0.0 || upper < 0.0 {
                return Err(());
            }
            continue;
        }
        let slot = out.len() as u32;
        if upper.is_finite() {
            out.push(HalfPlane { a: [alpha / norm, beta / norm], b: upper / norm, slot });
        }
        if lower.is_finite() {
            out.push(HalfPlane { a: [-alpha / norm, -beta / norm], b: -lower / norm, slot: slot + 1 });
        }
    }
    Ok(())
}

/// A small deterministic shuffle (Seidel's algorithm needs a random order, not a secret one).
fn shuffle(items: &mut [HalfPlane], seed: &mut u64) {
    for i in (1..items.len()).rev() {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        let j = (((*seed >> 32) * (i as u64 + 1)) >> 32) as usize; // in 0 ..= i, without a division
        items.swap(i, j);
    }
}

/// How far a point may lie outside a half-plane a·p ≤ b and count as inside: rounding, relative to |b| (the
/// line's distance from the origin, so of the size of the coordinates near it).
fn slack(b: f64) -> f64 {
    RELATIVE_TOLERANCE * (1.0 + b.abs())
}

/// Lexicographic maximum of (c·p, c2·p) over the box [x0, x1] × [y0, y1] and the half-planes (Seidel), or None
/// if they leave nothing. c and c2 orthonormal.
fn lp2d(c: [f64; 2], c2: [f64; 2], bbox: [f64; 4], planes: &[HalfPlane]) -> Option<([f64; 2], [u32; 2])> {
    let [x0, x1, y0, y1] = bbox;
    if x0 > x1 + slack(x1) || y0 > y1 + slack(y1) {
        return None;
    }
    let pick = |lo: f64, hi: f64, up: bool| if up { hi } else { lo };
    // the box's best corner
    let cx = if c[0] != 0.0 { c[0] > 0.0 } else { c2[0] > 0.0 };
    let cy = if c[1] != 0.0 { c[1] > 0.0 } else { c2[1] > 0.0 };
    let mut p = [pick(x0, x1, cx), pick(y0, y1, cy)];
    let boxes = [
        HalfPlane { a: [1.0, 0.0], b: x1, slot: NO_SLOT },
        HalfPlane { a: [-1.0, 0.0], b: -x0, slot: NO_SLOT },
        HalfPlane { a: [0.0, 1.0], b: y1, slot: NO_SLOT },
        HalfPlane { a: [0.0, -1.0], b: -y0, slot: NO_SLOT },
    ];
    let mut defining = [NO_SLOT; 2];
    for (i, h) in planes.iter().enumerate() {
        if h.a[0] * p[0] + h.a[1] * p[1] <= h.b + slack(h.b) {
            continue;
        }
        // the optimum lies on this plane's line: p0 + t d
        let d = [-h.a[1], h.a[0]];
        let p0 = [h.a[0] * h.b, h.a[1] * h.b];
        let (mut t_lo, mut t_hi) = (f64::NEG_INFINITY, f64::INFINITY);
        let (mut by_lo, mut by_hi) = (NO_SLOT, NO_SLOT);
        for g in boxes.iter().chain(planes[..i].iter()) {
            let slope = g.a[0] * d[0] + g.a[1] * d[1];
            let room = g.b - (g.a[0] * p0[0] + g.a[1] * p0[1]);
            if slope.abs() <= 1e-15 {
                if room < -slack(g.b) {
                    return None; // parallel and on the wrong side
                }
            } else if slope > 0.0 {
                if room / slope < t_hi {
                    t_hi = room / slope;
                    by_hi = g.slot;
                }
            } else if room / slope > t_lo {
                t_lo = room / slope;
                by_lo = g.slot;
            }
        }
        if t_lo > t_hi {
            // empty up to rounding: the two bounds cross by less than the tolerance along the line
            if t_lo - t_hi > slack(h.b) {
                return None;
            }
            let middle = 0.5 * (t_lo + t_hi);
            t_lo = middle;
            t_hi = middle;
        }
        let along = c[0] * d[0] + c[1] * d[1];
        let up = if along.abs() > 1e-15 { along > 0.0 } else { c2[0] * d[0] + c2[1] * d[1] > 0.0 };
        let t = if up { t_hi } else { t_lo };
        if !t.is_finite() {
            return None; // cannot happen inside a finite box
        }
        p = [p0[0] + t * d[0], p0[1] + t * d[1]];
        defining = [h.slot, if up { by_hi } else { by_lo }];
    }
    Some((p, defining))
}

/// Moves the half-planes of ``slots`` to the front (the ones that defined the neighbouring interval's optimum:
/// met first, they make most of the others pass at once, instead of each moving the optimum again).
fn to_front(planes: &mut [HalfPlane], slots: [u32; 2]) {
    let mut front = 0;
    for slot in slots {
        if slot == NO_SLOT {
            continue;
        }
        if let Some(i) = planes[front..].iter().position(|h| h.slot == slot) {
            planes.swap(front, front + i);
            front += 1;
        }
    }
}

/// The greedy profile of the LP and a bound on how far it may fall short of the LP's optimum.
pub struct Solution {
    /// z (N + 1,): the greedy profile.
    pub z: Vec<f64>,
    /// (N + 1,), if asked for: at each node, at least the largest z_k of any profile that keeps every row (the top of the
    /// set reachable from z_0, within K_k). The greedy profile reaches it wherever the rows are monotone; where
    /// it does not, the LP's optimum may lie above the greedy one by as much as these tops allow: w · top bounds
    /// the LP's ∫z (solvers/reachability.py's ``shortfall``).
    pub top: Vec<f64>,
}

/// The greedy profile z (N + 1) of the LP (with the tops of its reachable sets if ``tops``: they cost half as
/// much again; else ``top`` is empty), or where it fails.
pub fn solve(rows: &Rows, col_lower: &[f64], col_upper: &[f64], tops: bool) -> Result<Solution, Failure> {
    let n_nodes = col_lower.len();
    let n_intervals = n_nodes - 1;
    let (order, start) = group(rows.interval, n_intervals);
    let cap = |k: usize| col_upper[k].min(NO_CAP);
    // backward: K_k = [low[k], high[k]]
    let mut low = vec![0.0; n_nodes];
    let mut high = vec![0.0; n_nodes];
    low[n_intervals] = col_lower[n_intervals];
    high[n_intervals] = cap(n_intervals);
    if low[n_intervals] > high[n_intervals] {
        return Err(Failure::EmptySet(n_intervals - 1));
    }
    let mut planes = Vec::new();
    let mut seed = 0x9E3779B97F4A7C15u64;
    let (mut hint_top, mut hint_bottom) = ([NO_SLOT; 2], [NO_SLOT; 2]);
    for k in (0..n_intervals).rev() {
        let indices = &order[start[k]..start[k + 1]];
        half_planes(rows, indices, &mut planes).map_err(|_| Failure::EmptySet(k))?;
        shuffle(&mut planes, &mut seed);
        let bbox = [col_lower[k], cap(k), low[k + 1], high[k + 1]];
        to_front(&mut planes, hint_top);
        let (top, defining) = lp2d([1.0, 0.0], [0.0, 1.0], bbox, &planes).ok_or(Failure::EmptySet(k))?;
        hint_top = defining;
        to_front(&mut planes, hint_bottom);
        let (bottom, defining) = lp2d([-1.0, 0.0], [0.0, 1.0], bbox, &planes).ok_or(Failure::EmptySet(k))?;
        hint_bottom = defining;
        // both LPs found a point, so the set is not empty; their x may stray from the box by rounding (a box of
        // one value, z at a rest end, gave x = 2.8e-17 for x ≤ 0): clamp, and a crossing of the ends is rounding
        let hi = top[0].clamp(bbox[0], bbox[1]);
        let lo = bottom[0].clamp(bbox[0], bbox[1]).min(hi);
        // a lower end within rounding of the column's own (z_0 = 0 at a rest start gave x = 1e-17 > 0, and z_0 = 0
        // fell outside K_0 once shrunk: a feasible problem called infeasible)
        let lo = if lo - bbox[0] <= slack(hi) { bbox[0] } else { lo };
        // shrink by a hair, so that the forward pass never meets an empty range from rounding
        let shrink = SET_MARGIN * hi.abs().max(1e-300);
        let (lo_m, hi_m) = (lo + shrink, hi - shrink);
        if lo_m <= hi_m {
            low[k] = if lo > 0.0 { lo_m } else { lo };
            high[k] = hi_m;
        } else {
            low[k] = lo;
            high[k] = hi;
        }
    }
    // forward
    let mut z = vec![0.0; n_nodes];
    z[0] = col_lower[0];
    if z[0] > high[0] * (1.0 + 1e-9) + 1e-300 || z[0] < low[0] * (1.0 - 1e-9) {
        return Err(Failure::StartOutside);
    }
    for k in 0..n_intervals {
        let x = z[k];
        let (mut lo, mut hi) = (low[k + 1], high[k + 1]);
        for &r in &order[start[k]..start[k + 1]] {
            let (alpha, beta) = (rows.alpha[r], rows.beta[r]);
            if beta == 0.0 {
                continue;
            }
            let rest = alpha * x;
            let (a, b) = ((rows.lower[r] - rest) / beta, (rows.upper[r] - rest) / beta);
            let (from, to) = if beta > 0.0 { (a, b) } else { (b, a) };
            lo = lo.max(from);
            hi = hi.min(to);
        }
        // an empty range can only come from rounding here: stay inside K_{k+1}
        z[k + 1] = hi.max(lo).clamp(low[k + 1], high[k + 1]);
    }
    // the tops of the reachable sets: the largest z_{k+1} in K_{k+1} that interval k's rows allow from some
    // z_k in K_k up to the top before (below it, K_k's own lower end: a larger box, so still an upper bound)
    if !tops {
        return Ok(Solution { z, top: Vec::new() });
    }
    let mut top = vec![0.0; n_nodes];
    top[0] = z[0];
    let mut hint = [NO_SLOT; 2];
    for k in 0..n_intervals {
        let indices = &order[start[k]..start[k + 1]];
        let from = if k == 0 { z[0] } else { low[k].min(z[k]) };
        let bbox = [from, top[k].max(z[k]), low[k + 1], high[k + 1]];
        let found = half_planes(rows, indices, &mut planes).ok().and_then(|_| {
            to_front(&mut planes, hint);
            lp2d([0.0, 1.0], [1.0, 0.0], bbox, &planes)
        });
        top[k + 1] = match found {
            Some((p, defining)) => {
                hint = defining;
                p[1].max(z[k + 1])
            }
            None => high[k + 1].max(z[k + 1]), // rounding: K_{k+1}'s top bounds it anyway
        };
    }
    Ok(Solution { z, top })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(interval: &[i64], alpha: &[f64], beta: &[f64], lower: &[f64], upper: &[f64], lo: &[f64], up: &[f64]) -> Result<Vec<f64>, Failure> {
        solve(&Rows { interval, alpha, beta, lower, upper }, lo, up, true).map(|solution| solution.z)
    }

    #[test]
    fn acceleration_limited_ramp_is_the_analytic_bang_bang() {
        // z' = (z_{k+1} − z_k)/Δ within ±2a (s̈ = z'/2 within ±a), from rest to rest, no cap
        let n = 10;
        let delta = 0.1;
        let a = 1.0;
        let interval: Vec<i64> = (0..n as i64).collect();
        let alpha = vec![-1.0 / delta; n];
        let beta = vec![1.0 / delta; n];
        let lower = vec![-2.0 * a; n];
        let upper = vec![2.0 * a; n];
        let mut lo = vec![0.0; n + 1];
        let mut up = vec![f64::INFINITY; n + 1];
        lo[0] = 0.0;
        up[0] = 0.0;
        lo[n] = 0.0;
        up[n] = 0.0;
        let z = run(&interval, &alpha, &beta, &lower, &upper, &lo, &up).unwrap();
        for (k, &zk) in z.iter().enumerate() {
            let s = k as f64 * delta;
            let expect = 2.0 * a * s.min(1.0 - s);
            assert!((zk - expect).abs() < 1e-9, "z[{k}] = {zk}, expected {expect}");
        }
    }

    #[test]
    fn an_unreachable_end_is_reported() {
        // z_1 ≤ 1 but the end is fixed at 4 and z may rise by at most 1 per interval
        let interval = [0i64, 1];
        let z = run(&interval, &[-1.0, -1.0], &[1.0, 1.0], &[-1.0, -1.0], &[1.0, 1.0], &[0.0, 0.0, 4.0], &[0.0, 1.0, 4.0]);
        assert!(z.is_err());
    }
}
