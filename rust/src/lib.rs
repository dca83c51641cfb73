//! pathpacer's compiled hot loops. Python keeps the API, the validation, the reports and the I/O.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

mod check;
mod path;

use check::joint_quantities;
mod reachability;

/// The greedy (reachability) solution z (N + 1,) of the piecewise-linear max-speed LP, and where it failed.
///
/// Rows ``lower[r] ≤ alpha[r] z[k] + beta[r] z[k + 1] ≤ upper[r]`` with k = ``interval[r]``; column bounds
/// ``col_lower ≤ z ≤ col_upper`` (inf: no cap). Returns ``(z, failed)``: ``failed`` is -1 on success, the
/// interval k whose rows (with the later ones) leave no feasible z_k, or N when the start value cannot be kept.
#[pyfunction]
#[pyo3(name = "reachability")]
fn reachability_py<'py>(
    py: Python<'py>,
    interval: PyReadonlyArray1<'py, i64>,
    alpha: PyReadonlyArray1<'py, f64>,
    beta: PyReadonlyArray1<'py, f64>,
    lower: PyReadonlyArray1<'py, f64>,
    upper: PyReadonlyArray1<'py, f64>,
    col_lower: PyReadonlyArray1<'py, f64>,
    col_upper: PyReadonlyArray1<'py, f64>,
) -> PyResult<(Bound<'py, PyArray1<f64>>, i64)> {
    let (interval, alpha, beta) = (interval.as_slice()?, alpha.as_slice()?, beta.as_slice()?);
    let (lower, upper) = (lower.as_slice()?, upper.as_slice()?);
    let (col_lower, col_upper) = (col_lower.as_slice()?, col_upper.as_slice()?);
    let n_nodes = col_lower.len();
    if n_nodes < 2 || col_upper.len() != n_nodes {
        return Err(PyValueError::new_err("col_lower and col_upper: one value per node, at least 2 nodes"));
    }
    let r = interval.len();
    if [alpha.len(), beta.len(), lower.len(), upper.len()].iter().any(|&m| m != r) {
        return Err(PyValueError::new_err("interval, alpha, beta, lower, upper: one value per row"));
    }
    if interval.iter().any(|&k| k < 0 || k as usize >= n_nodes - 1) {
        return Err(PyValueError::new_err("interval: each row's interval must lie in 0 … N − 1"));
    }
    let rows = reachability::Rows { interval, alpha, beta, lower, upper };
    let outcome = py.detach(|| reachability::solve(&rows, col_lower, col_upper));
    let (z, failed) = match outcome {
        Ok(z) => (z, -1),
        Err(reachability::Failure::EmptySet(k)) => (vec![f64::NAN; n_nodes], k as i64),
        Err(reachability::Failure::StartOutside) => (vec![f64::NAN; n_nodes], (n_nodes - 1) as i64),
    };
    Ok((PyArray1::from_vec(py, z), failed))
}

/// q, q′, q″, q‴ (each (M, n)) of a path given as piecewise polynomials, at ``s`` (M,); x = x_start + length s.
///
/// ``breaks`` (P + 1,) and ``coef`` (k + 1, P, n) as scipy's PPoly (highest power first, local to each piece's
/// start); derivatives with respect to s (scaled by length^order).
#[pyfunction]
#[pyo3(name = "evaluate_path")]
fn evaluate_path_py<'py>(
    py: Python<'py>,
    breaks: PyReadonlyArray1<'py, f64>,
    coef: PyReadonlyArray3<'py, f64>,
    s: PyReadonlyArray1<'py, f64>,
    x_start: f64,
    length: f64,
) -> PyResult<[Bound<'py, PyArray2<f64>>; 4]> {
    let shape = coef.shape().to_vec();
    let (breaks, coef, s) = (breaks.as_slice()?, coef.as_slice()?, s.as_slice()?);
    if breaks.len() < 2 || shape[1] != breaks.len() - 1 || shape[0] == 0 {
        return Err(PyValueError::new_err("coef must be (k + 1, P, n) for P + 1 breaks"));
    }
    let path = path::PiecewisePolynomial { breaks, coef, degree: shape[0] - 1, n_joints: shape[2] };
    let size = s.len() * shape[2];
    let mut out = [vec![0.0; size], vec![0.0; size], vec![0.0; size], vec![0.0; size]];
    {
        let [a, b, c, d] = &mut out;
        py.detach(|| path.evaluate(s, x_start, length, [a, b, c, d]));
    }
    let [a, b, c, d] = out;
    let shaped = |v: Vec<f64>| PyArray1::from_vec(py, v).reshape([s.len(), shape[2]]);
    Ok([shaped(a)?, shaped(b)?, shaped(c)?, shaped(d)?])
}

type Bounds<'py> = Option<(PyReadonlyArray1<'py, f64>, PyReadonlyArray1<'py, f64>)>;

/// The dense check's arithmetic at M points (rust/src/check.rs): returns ``(largest, violating, peaks)``.
///
/// ``dq``, ``ddq``, ``dddq`` (M, n): the path's derivatives there; ``z``, ``dz``, ``d2z`` (M,): the profile.
/// ``velocity``, ``acceleration``, ``jerk``: (lower, upper) per joint, or None if not checked; ``torque``:
/// (values (M, n), lower, upper) or None. ``largest``: per checked quantity in that order, (index (n,), ratio
/// (n,), value (n,)); ``violating`` (M,): a ratio above ``repair_threshold``; ``peaks``: k + θ of the vertices
/// between the first ``n_regular`` points (``per`` to an interval) above ``above`` where a window reaches ``near``,
/// and above each joint's largest ratio where a window comes within ``rise`` of it.
#[pyfunction]
#[pyo3(name = "check_limits")]
#[allow(clippy::too_many_arguments)]
fn check_limits_py<'py>(
    py: Python<'py>,
    dq: PyReadonlyArray2<'py, f64>,
    ddq: PyReadonlyArray2<'py, f64>,
    dddq: PyReadonlyArray2<'py, f64>,
    z: PyReadonlyArray1<'py, f64>,
    dz: PyReadonlyArray1<'py, f64>,
    d2z: PyReadonlyArray1<'py, f64>,
    velocity: Bounds<'py>,
    acceleration: Bounds<'py>,
    jerk: Bounds<'py>,
    torque: Option<(PyReadonlyArray2<'py, f64>, PyReadonlyArray1<'py, f64>, PyReadonlyArray1<'py, f64>)>,
    repair_threshold: f64,
    n_regular: usize,
    per: usize,
    near: f64,
    above: f64,
    rise: f64,
) -> PyResult<(Vec<(Bound<'py, PyArray1<usize>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)>, Bound<'py, PyArray1<bool>>, Bound<'py, PyArray1<f64>>)> {
    let n = dq.shape()[1];
    let (dq_s, ddq_s, dddq_s) = (dq.as_slice()?, ddq.as_slice()?, dddq.as_slice()?);
    let (z, dz, d2z) = (z.as_slice()?, dz.as_slice()?, d2z.as_slice()?);
    let m = z.len();
    if dq_s.len() != m * n || ddq_s.len() != m * n || dddq_s.len() != m * n || dz.len() != m || d2z.len() != m
        || n_regular > m
    {
        return Err(PyValueError::new_err("dq, ddq, dddq (M, n) and z, dz, d2z (M,) must match"));
    }
    let want = [velocity.is_some(), acceleration.is_some(), jerk.is_some()];
    let computed = joint_quantities(dq_s, ddq_s, dddq_s, z, dz, d2z, n, want);
    let mut quantities = Vec::new();
    let sides = [&velocity, &acceleration, &jerk];
    let mut slices = Vec::new();
    for (side, values) in sides.iter().zip(computed.iter()) {
        if let Some((lower, upper)) = side {
            slices.push((values.as_slice(), lower.as_slice()?, upper.as_slice()?));
        }
    }
    if let Some((values, lower, upper)) = &torque {
        let values = values.as_slice()?;
        if values.len() != m * n {
            return Err(PyValueError::new_err("torque values must be (M, n)"));
        }
        slices.push((values, lower.as_slice()?, upper.as_slice()?));
    }
    for (values, lower, upper) in slices {
        if lower.len() != n || upper.len() != n {
            return Err(PyValueError::new_err("bounds: one per joint"));
        }
        quantities.push(check::Quantity { values, lower, upper });
    }
    let (best, violating, found) = py.detach(|| {
        let (best, violating) = check::largest(&quantities, m, n, repair_threshold);
        (best, violating, check::peaks(&quantities, n_regular, per, n, near, above, rise))
    });
    let best = best
        .into_iter()
        .map(|b| (PyArray1::from_vec(py, b.index), PyArray1::from_vec(py, b.ratio), PyArray1::from_vec(py, b.value)))
        .collect();
    Ok((best, PyArray1::from_vec(py, violating), PyArray1::from_vec(py, found)))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("NO_CAP", reachability::NO_CAP)?;
    m.add_function(wrap_pyfunction!(reachability_py, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_path_py, m)?)?;
    m.add_function(wrap_pyfunction!(check_limits_py, m)?)?;
    Ok(())
}
