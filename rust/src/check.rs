//! The dense check's arithmetic: every limit's ratio at the check points, each limit and joint's largest, the
//! points above the repair threshold, and the peaks between check points (parabola vertices) to look at again.
//! The torque comes in already computed (inverse dynamics on the motion, in Python through Pinocchio).

/// One checked quantity at M points: its values (M, n) row-major, and its bounds per joint.
pub struct Quantity<'a> {
    pub values: &'a [f64],
    pub lower: &'a [f64],
    pub upper: &'a [f64],
}

/// Per quantity and joint: the index of the largest ratio, the ratio and the value there.
pub struct Largest {
    pub index: Vec<usize>,
    pub ratio: Vec<f64>,
    pub value: Vec<f64>,
}

/// |value| / limit on the side of the value's sign (> 1: exceeded), as ``JointBounds.ratio``.
#[inline]
fn ratio(value: f64, lower: f64, upper: f64) -> f64 {
    if value >= 0.0 {
        value / upper
    } else {
        value / lower
    }
}

/// The velocity, acceleration and jerk along the path for a profile: q' √z, q'' z + ½ q' z',
/// (q''' z + 3/2 q'' z' + ½ q' z'') √z, each (M, n), only those asked for.
pub fn joint_quantities(
    dq: &[f64],
    ddq: &[f64],
    dddq: &[f64],
    z: &[f64],
    dz: &[f64],
    d2z: &[f64],
    n: usize,
    want: [bool; 3],
) -> [Vec<f64>; 3] {
    let m = z.len();
    let mut out = [Vec::new(), Vec::new(), Vec::new()];
    for (q, flag) in out.iter_mut().zip(want) {
        if flag {
            *q = vec![0.0; m * n];
        }
    }
    let [velocity, acceleration, jerk] = &mut out;
    for i in 0..m {
        let root = z[i].max(0.0).sqrt();
        for j in 0..n {
            let at = i * n + j;
            if want[0] {
                velocity[at] = dq[at] * root;
            }
            if want[1] {
                acceleration[at] = ddq[at] * z[i] + 0.5 * dq[at] * dz[i];
            }
            if want[2] {
                jerk[at] = (dddq[at] * z[i] + 1.5 * ddq[at] * dz[i] + 0.5 * dq[at] * d2z[i]) * root;
            }
        }
    }
    out
}

/// Each quantity's largest ratio per joint over the M points, and which points exceed ``repair_threshold``.
pub fn largest(quantities: &[Quantity], m: usize, n: usize, repair_threshold: f64) -> (Vec<Largest>, Vec<bool>) {
    let mut violating = vec![false; m];
    let mut out = Vec::with_capacity(quantities.len());
    for q in quantities {
        let mut best = Largest { index: vec![0; n], ratio: vec![f64::NEG_INFINITY; n], value: vec![0.0; n] };
        for i in 0..m {
            for j in 0..n {
                let value = q.values[i * n + j];
                let r = ratio(value, q.lower[j], q.upper[j]);
                if r > repair_threshold {
                    violating[i] = true;
                }
                // strictly greater: the first of equal maxima, as numpy's argmax
                if i == 0 || r > best.ratio[j] {
                    best.ratio[j] = r;
                    best.index[j] = i;
                    best.value[j] = value;
                }
            }
        }
        out.push(best);
    }
    (out, violating)
}

/// The peaks between the regular check points: the first ``per`` × (number of intervals) points are both ends
/// and the inner points of each interval, ``per`` to an interval. Wherever three neighbouring points of one
/// interval of some ratio reach above ``near`` (the repair threshold less the largest rise of a peak between
/// check points), the parabola through them is taken; its vertex counts if it is a maximum strictly inside the
/// window (up to the interval's end beside its first and last inner points) and above ``above``. The same for
/// the windows within ``rise`` of their joint's largest ratio whose vertex rises above it. Returns the vertices
/// as k + θ (interval + position in it), sorted, each once.
pub fn peaks(quantities: &[Quantity], n_regular: usize, per: usize, n: usize, near: f64, above: f64,
             rise: f64) -> Vec<f64> {
    let mut keys = Vec::new();
    if per < 3 {
        return keys;
    }
    let intervals = n_regular / per;
    for q in quantities {
        let r = |i: usize, j: usize| ratio(q.values[i * n + j], q.lower[j], q.upper[j]);
        // each joint's largest ratio among the regular points: a peak that may rise above it is looked at too
        let mut largest = vec![f64::NEG_INFINITY; n];
        for i in 0..intervals * per {
            for (j, top) in largest.iter_mut().enumerate() {
                *top = top.max(r(i, j));
            }
        }
        for k in 0..intervals {
            for j in 0..n {
                let (near_j, above_j) = (near.min(largest[j] - rise), above.min(largest[j]));
                let (mut left, mut middle) = (r(k * per, j), r(k * per + 1, j));
                for m in 0..per - 2 {
                    let right = r(k * per + m + 2, j);
                    if left.max(middle).max(right) > near_j {
                        let bend = left - 2.0 * middle + right;
                        let rising = left - right;
                        let offset = 0.5 * rising / bend;
                        let top = middle - 0.125 * rising * rising / bend;
                        let lowest = if m == 0 { -1.0 } else { -0.5 };
                        let farthest = if m == per - 3 { 1.0 } else { 0.5 };
                        if bend < 0.0 && offset > lowest && offset < farthest && top > above_j {
                            keys.push(k as f64 + (m as f64 + 1.0 + offset) / (per as f64 - 1.0));
                        }
                    }
                    left = middle;
                    middle = right;
                }
            }
        }
    }
    keys.sort_by(|a, b| a.partial_cmp(b).unwrap());
    keys.dedup();
    keys
}
