//! The dense check of a piecewise-linear profile for the joint limits, from the path's pieces: the check points,
//! the path and the profile there, every ratio, the peaks between the points and the path and profile at
//! them, as ``DenseCheck`` (src/pathpacer/verify.py) does it for any profile with numpy and check.rs. The
//! torque at the points comes from the caller (inverse dynamics on the motion there, Pinocchio).

use crate::check::{joint_quantities, largest, peaks, Largest, Quantity};
use crate::linear::Path;
use crate::rows::Sides;

/// A piecewise-linear profile: z (N + 1,) [1/s²] at the nodes of ``grid``, z ≥ 0, and the time [s] at each node.
pub struct Profile<'a> {
    pub grid: &'a [f64],
    pub z: &'a [f64],
    pub node_times: &'a [f64],
}

impl Profile<'_> {
    /// s, z, z' at θ of interval k (PiecewiseLinearProfile.at_points).
    fn at(&self, k: usize, theta: f64) -> (f64, f64, f64) {
        let delta = self.grid[k + 1] - self.grid[k];
        let rise = self.z[k + 1] - self.z[k];
        (self.grid[k] + delta * theta, self.z[k] + rise * theta, rise / delta)
    }

    /// The time [s] at θ of interval k: s̈ is constant there, so t = t_k + 2 (s − s_k) / (ṡ_k + ṡ).
    fn time(&self, k: usize, theta: f64) -> f64 {
        if theta == 0.0 {
            return self.node_times[k];
        }
        let (s, z, _) = self.at(k, theta);
        self.node_times[k] + 2.0 * (s - self.grid[k]) / (self.z[k].sqrt() + z.sqrt())
    }
}

/// The motion at M points as the torque needs it: q, q̇ = q' √z, q̈ = q'' z + ½ q' z', and q' (the direction
/// of travel, for Coulomb friction), each (M, n).
pub struct Motion<'a> {
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub qdd: &'a [f64],
    pub direction: &'a [f64],
}

/// The joint limits checked, per joint in SI (None: not checked); the torque's values come from ``torque``.
pub struct Checked<'a> {
    pub velocity: Option<Sides<'a>>,
    pub acceleration: Option<Sides<'a>>,
    pub torque: Option<Sides<'a>>,
}

/// The thresholds of the check (DenseCheck._limits): a ratio above ``repair`` marks a violating point; the
/// peak search's ``near``, ``above`` and ``rise`` (check::peaks).
pub struct Thresholds {
    pub repair: f64,
    pub near: f64,
    pub above: f64,
    pub rise: f64,
}

/// The outcome: every point (k, θ, s) checked — the regular ones (``per`` to an interval), the extra ones,
/// then the peaks —, per checked quantity (velocity, acceleration, torque, those checked) each joint's largest
/// ratio, its point, value, s and time, the points above the repair threshold, and how many peaks and distinct
/// points.
pub struct Outcome {
    pub k: Vec<i64>,
    pub theta: Vec<f64>,
    pub s: Vec<f64>,
    pub largest: Vec<(Largest, Vec<f64>, Vec<f64>)>,
    pub violating: Vec<bool>,
    pub n_peaks: usize,
    pub n_points: usize,
}

/// The ratios at the points (k, θ) and each quantity's largest, the violating points and the peaks to look at
/// (between the first ``n_regular``, ``per`` to an interval).
#[allow(clippy::too_many_arguments)]
fn at_points<E>(path: &Path, profile: &Profile, k: &[i64], theta: &[f64], checked: &Checked, limits: &Thresholds,
                n_regular: usize, per: usize, torque: &mut dyn FnMut(Motion) -> Result<Vec<f64>, E>)
                -> Result<(Vec<f64>, Vec<Largest>, Vec<bool>, Vec<f64>), E> {
    let n = path.pieces.n_joints;
    let m = k.len();
    let (mut s, mut z, mut dz) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    for i in 0..m {
        (s[i], z[i], dz[i]) = profile.at(k[i] as usize, theta[i]);
    }
    // the path at the points, from their own s (grid[k] + Δ θ: the profile's, as the reference evaluates it)
    let [q, dq, ddq, dddq] = path.evaluate(&s);
    let d2z = vec![0.0; m];
    let want = [checked.velocity.is_some(), checked.acceleration.is_some(), false];
    let [velocity, acceleration, _] = joint_quantities(&dq, &ddq, &dddq, &z, &dz, &d2z, n, want);
    let torque_values = match checked.torque {
        Some(_) => {
            let (mut qd, mut qdd) = (vec![0.0; m * n], vec![0.0; m * n]);
            for i in 0..m {
                let (root, zc) = (z[i].max(0.0).sqrt(), z[i].max(0.0));
                for j in 0..n {
                    let at = i * n + j;
                    qd[at] = dq[at] * root;
                    qdd[at] = ddq[at] * zc + 0.5 * dq[at] * dz[i];
                }
            }
            Some(torque(Motion { q: &q, qd: &qd, qdd: &qdd, direction: &dq })?)
        }
        None => None,
    };
    let mut quantities = Vec::new();
    for (sides, values) in [(&checked.velocity, &velocity), (&checked.acceleration, &acceleration)] {
        if let Some(sides) = sides {
            quantities.push(Quantity { values, lower: sides.lower, upper: sides.upper });
        }
    }
    if let (Some(sides), Some(values)) = (&checked.torque, &torque_values) {
        quantities.push(Quantity { values, lower: sides.lower, upper: sides.upper });
    }
    let (best, violating) = largest(&quantities, m, n, limits.repair);
    let keys = peaks(&quantities, n_regular, per, n, limits.near, limits.above, limits.rise);
    Ok((s, best, violating, keys))
}

/// The dense check of ``profile`` on ``path`` at both ends and ``per`` − 2 points inside every interval, at the
/// ``extra`` points (both sides of corners and friction reversals), and with the peaks between them at the
/// ``more`` points (k, θ) the caller asks for (where z changes steeply, near rest points: verify.steep_points),
/// each once, in the order of (k, θ) (as verify._joined_points).
#[allow(clippy::too_many_arguments)]
pub fn check<E>(path: &Path, profile: &Profile, per: usize, extra: (&[i64], &[f64]), more: (&[i64], &[f64]),
                checked: &Checked, limits: &Thresholds, torque: &mut dyn FnMut(Motion) -> Result<Vec<f64>, E>)
                -> Result<Outcome, E> {
    let (extra_k, extra_theta) = extra;
    let n_intervals = profile.grid.len() - 1;
    // θ as numpy's linspace(0, 1, per): i · (1 / (per − 1)), the last exactly 1
    let step = 1.0 / (per - 1) as f64;
    let u: Vec<f64> = (0..per).map(|i| if i == per - 1 { 1.0 } else { i as f64 * step }).collect();
    let mut k: Vec<i64> = (0..n_intervals as i64).flat_map(|k| std::iter::repeat_n(k, per)).collect();
    let mut theta: Vec<f64> = (0..n_intervals).flat_map(|_| u.iter().copied()).collect();
    k.extend_from_slice(extra_k);
    theta.extend_from_slice(extra_theta);
    let n_regular = n_intervals * per;
    let (mut s, mut best, mut violating, keys) =
        at_points(path, profile, &k, &theta, checked, limits, n_regular, per, torque)?;
    let mut distinct = s.clone();
    distinct.sort_by(|a, b| a.partial_cmp(b).unwrap());
    distinct.dedup();
    let n_points = distinct.len();
    let mut joined: Vec<(i64, f64)> = keys.iter().map(|key| (key.floor() as i64, key - key.floor()))
        .chain(more.0.iter().copied().zip(more.1.iter().copied()))
        .collect();
    joined.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.partial_cmp(&b.1).unwrap()));
    joined.dedup();
    let n_peaks = joined.len();
    if !joined.is_empty() {
        let (peak_k, peak_theta): (Vec<i64>, Vec<f64>) = joined.into_iter().unzip();
        let (peak_s, peak_best, peak_violating, _) =
            at_points(path, profile, &peak_k, &peak_theta, checked, limits, 0, 0, torque)?;
        let offset = k.len();
        for (old, new) in best.iter_mut().zip(peak_best) {
            for j in 0..old.ratio.len() {
                if new.ratio[j] > old.ratio[j] {  // strictly: on a tie the regular point, as argmax over both
                    (old.index[j], old.ratio[j], old.value[j]) = (new.index[j] + offset, new.ratio[j], new.value[j]);
                }
            }
        }
        k.extend(peak_k);
        theta.extend(peak_theta);
        s.extend(peak_s);
        violating.extend(peak_violating);
    }
    let largest = best
        .into_iter()
        .map(|b| {
            let at_s = b.index.iter().map(|&i| s[i]).collect();
            let at_t = b.index.iter().map(|&i| profile.time(k[i] as usize, theta[i])).collect();
            (b, at_s, at_t)
        })
        .collect();
    Ok(Outcome { k, theta, s, largest, violating, n_peaks, n_points })
}
