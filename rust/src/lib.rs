//! pathpacer's compiled hot loops. Python keeps the API, the validation, the reports and the I/O.

use numpy::ndarray::Dimension;
use numpy::{Element, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3,
            PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The elements of an array in C order; an error naming ``name`` for any other layout (rust-numpy's
/// ``as_slice`` takes a Fortran-ordered array too, whose elements it would hand over transposed).
fn c_order<'a, T: Element, D: Dimension>(array: &'a PyReadonlyArray<'_, T, D>, name: &str) -> PyResult<&'a [T]> {
    if !array.is_c_contiguous() {
        return Err(PyValueError::new_err(format!("{name} must be a C-ordered array (numpy.ascontiguousarray)")));
    }
    Ok(array.as_slice()?)
}

mod check;
mod dense;
mod linear;
mod path;
mod reachability;
mod rows;

use check::joint_quantities;

/// The greedy (reachability) solution z (N + 1,) of the piecewise-linear max-speed LP, and where it failed.
///
/// Rows ``lower[r] ≤ alpha[r] z[k] + beta[r] z[k + 1] ≤ upper[r]`` with k = ``interval[r]``; column bounds
/// ``col_lower ≤ z ≤ col_upper`` (inf: no cap). Returns ``(z, failed, top)``: ``failed`` is -1 on success, the
/// interval k whose rows (with the later ones) leave no feasible z_k, or N when the start value cannot be kept;
/// with ``tops``, ``top`` (N + 1,) bounds the z of every profile that keeps the rows at each node (the LP's
/// optimum has at most w · top of ∫z, w the objective weights; they cost half the solve again), else it is empty.
#[pyfunction]
#[pyo3(name = "reachability", signature = (interval, alpha, beta, lower, upper, col_lower, col_upper, tops = false))]
#[allow(clippy::too_many_arguments)]
fn reachability_py<'py>(
    py: Python<'py>,
    interval: PyReadonlyArray1<'py, i64>,
    alpha: PyReadonlyArray1<'py, f64>,
    beta: PyReadonlyArray1<'py, f64>,
    lower: PyReadonlyArray1<'py, f64>,
    upper: PyReadonlyArray1<'py, f64>,
    col_lower: PyReadonlyArray1<'py, f64>,
    col_upper: PyReadonlyArray1<'py, f64>,
    tops: bool,
) -> PyResult<Greedy<'py>> {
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
    let outcome = py.detach(|| reachability::solve(&rows, col_lower, col_upper, tops));
    Ok(solved(py, outcome, n_nodes))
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
    let (breaks, coef, s) = (breaks.as_slice()?, c_order(&coef, "coef")?, s.as_slice()?);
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

/// A joint limit's (lower, upper) per joint, borrowed, or None.
fn sides<'a>(bounds: &'a Bounds, n: usize) -> PyResult<Option<rows::Sides<'a>>> {
    match bounds {
        None => Ok(None),
        Some((lower, upper)) => {
            let (lower, upper) = (lower.as_slice()?, upper.as_slice()?);
            if lower.len() != n || upper.len() != n {
                return Err(PyValueError::new_err("limits: (lower, upper), one value per joint each"));
            }
            Ok(Some(rows::Sides { lower, upper }))
        }
    }
}

/// (z, failed) of a solve: failed −1 on success, else the interval whose set is empty (N: the start).
type Greedy<'py> = (Bound<'py, PyArray1<f64>>, i64, Bound<'py, PyArray1<f64>>);

fn solved(py: Python<'_>, outcome: Result<reachability::Solution, reachability::Failure>, n_nodes: usize) -> Greedy<'_> {
    let nothing = || vec![f64::NAN; n_nodes];
    let (z, failed, top) = match outcome {
        Ok(solution) => (solution.z, -1, solution.top),
        Err(reachability::Failure::EmptySet(k)) => (nothing(), k as i64, nothing()),
        Err(reachability::Failure::StartOutside) => (nothing(), (n_nodes - 1) as i64, nothing()),
    };
    (PyArray1::from_vec(py, z), failed, PyArray1::from_vec(py, top))
}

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
    let (dq_s, ddq_s, dddq_s) = (c_order(&dq, "dq")?, c_order(&ddq, "ddq")?, c_order(&dddq, "dddq")?);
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
        let values = c_order(values, "torque values")?;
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

/// The path of ``breaks`` (P + 1,) and ``coef`` (k + 1, P, n) (scipy's PPoly layout) on x = x_start + length s.
fn pieces<'a>(breaks: &'a PyReadonlyArray1<f64>, coef: &'a PyReadonlyArray3<f64>, x_start: f64, length: f64)
              -> PyResult<linear::Path<'a>> {
    let shape = coef.shape().to_vec();
    let (breaks, coef) = (breaks.as_slice()?, c_order(coef, "coef")?);
    if breaks.len() < 2 || shape[1] != breaks.len() - 1 || shape[0] == 0 {
        return Err(PyValueError::new_err("coef must be (k + 1, P, n) for P + 1 breaks"));
    }
    let pieces = path::PiecewisePolynomial { breaks, coef, degree: shape[0] - 1, n_joints: shape[2] };
    Ok(linear::Path { pieces, x_start, length })
}

/// An (M, n) array of ``values`` for Python.
fn matrix<'py>(py: Python<'py>, values: &[f64], n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_slice(py, values).reshape([values.len() / n.max(1), n])
}

/// The (M, n) C-ordered array a Python callable returned, copied; an error naming ``what`` otherwise.
fn returned(value: &Bound<'_, PyAny>, m: usize, n: usize, what: &str) -> PyResult<Vec<f64>> {
    let array: PyReadonlyArray2<f64> = value.extract()?;
    if array.shape() != [m, n] {
        return Err(PyValueError::new_err(format!("{what} must return an ({m}, {n}) array")));
    }
    Ok(c_order(&array, what)?.to_vec())
}

/// The arguments of ``plan_linear`` and ``linear_problem`` up to the time unit: the problem (rows, columns,
/// unit), or why there is none.
#[allow(clippy::too_many_arguments)]
fn linear_problem<'py>(
    py: Python<'py>,
    breaks: &PyReadonlyArray1<'py, f64>,
    coef: &PyReadonlyArray3<'py, f64>,
    x_start: f64,
    length: f64,
    grid: &PyReadonlyArray1<'py, f64>,
    spacing: f64,
    extra: (&PyReadonlyArray1<'py, i64>, &PyReadonlyArray1<'py, f64>),
    limits: &(Bounds<'py>, Bounds<'py>, Bounds<'py>),
    ends: (f64, f64, &PyReadonlyArray1<'py, i64>),
    project: Option<Bound<'py, PyAny>>,
) -> PyResult<Result<linear::Problem, linear::Unsolved>> {
    let path = pieces(breaks, coef, x_start, length)?;
    let n = path.pieces.n_joints;
    let grid = grid.as_slice()?;
    let (extra_k, extra_theta, stop_nodes) = (extra.0.as_slice()?, extra.1.as_slice()?, ends.2.as_slice()?);
    if grid.len() < 3 || extra_k.len() != extra_theta.len()
        || extra_k.iter().chain(stop_nodes).any(|&k| k < 0 || k as usize >= grid.len() - 1)
    {
        return Err(PyValueError::new_err("grid: at least 3 nodes; extra_k, extra_theta and stop_nodes in 0 … N − 1"));
    }
    let limits = rows::Limits { velocity: sides(&limits.0, n)?, acceleration: sides(&limits.1, n)?,
                                torque: sides(&limits.2, n)? };
    let points = py.detach(|| linear::RowPoints::new(&path, grid, spacing, extra_k, extra_theta));
    let dynamics = match (&limits.torque, &project) {
        (None, _) => None,
        (Some(_), None) => return Err(PyValueError::new_err("a torque limit needs project(q, dq, ddq)")),
        (Some(_), Some(project)) => {
            let [q, dq, ddq, _] = &points.samples;
            let abc = project.call1((matrix(py, q, n)?, matrix(py, dq, n)?, matrix(py, ddq, n)?))?;
            let m = points.s.len();
            let [a, b, c] = [0, 1, 2].map(|i| abc.get_item(i).and_then(|x| returned(&x, m, n, "project")));
            Some([a?, b?, c?])
        }
    };
    let ends = linear::Ends { z_start: ends.0, z_end: ends.1, stop_nodes };
    Ok(py.detach(|| {
        let torque = dynamics.as_ref().map(|[a, b, c]| [a.as_slice(), b.as_slice(), c.as_slice()]);
        linear::problem(&points, grid, &limits, torque, &ends, n)
    }))
}

/// Why a problem has no profile, as a number: 1 infeasible, 2 a node where q' = 0 under a velocity limit,
/// 3 unbounded.
fn unsolved_code(why: linear::Unsolved) -> i64 {
    match why {
        linear::Unsolved::Infeasible => 1,
        linear::Unsolved::OpenNode => 2,
        linear::Unsolved::Unbounded => 3,
    }
}

/// The greedy profile of the piecewise-linear max-speed LP for the joint limits, from the path's pieces
/// (rust/src/linear.rs): ``(z, seconds, code, solve_s)``.
///
/// Path: ``breaks``, ``coef``, ``x_start``, ``length`` as ``evaluate_path``; ``grid`` (N + 1,); rows inside the
/// intervals at most ``spacing`` of the path apart and at the ``extra_k``, ``extra_theta`` points; ``limits``
/// (velocity, acceleration, torque), each (lower, upper) per joint in SI or None; ``z_start``, ``z_end`` the
/// squared boundary speeds [1/s²]; ``stop_nodes``; ``project(q, dq, ddq)`` → (a, b, c), each (S, n) in SI,
/// the projected dynamics at the samples (with a torque limit). ``z`` is in the time unit ``seconds``
/// (z T²); ``code`` 0 when solved, else ``unsolved_code`` (then ``z`` is None); ``solve_s`` the time of the
/// solve.
#[pyfunction]
#[pyo3(name = "plan_linear")]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn plan_linear_py<'py>(
    py: Python<'py>,
    breaks: PyReadonlyArray1<'py, f64>,
    coef: PyReadonlyArray3<'py, f64>,
    x_start: f64,
    length: f64,
    grid: PyReadonlyArray1<'py, f64>,
    spacing: f64,
    extra_k: PyReadonlyArray1<'py, i64>,
    extra_theta: PyReadonlyArray1<'py, f64>,
    limits: (Bounds<'py>, Bounds<'py>, Bounds<'py>),
    z_start: f64,
    z_end: f64,
    stop_nodes: PyReadonlyArray1<'py, i64>,
    project: Option<Bound<'py, PyAny>>,
) -> PyResult<(Option<Bound<'py, PyArray1<f64>>>, f64, i64, f64)> {
    let problem = linear_problem(py, &breaks, &coef, x_start, length, &grid, spacing, (&extra_k, &extra_theta),
                                 &limits, (z_start, z_end, &stop_nodes), project)?;
    let problem = match problem {
        Ok(problem) => problem,
        Err(why) => return Ok((None, 1.0, unsolved_code(why), 0.0)),
    };
    let started = std::time::Instant::now();
    let solved = py.detach(|| problem.solve());
    let elapsed = started.elapsed().as_secs_f64();
    Ok(match solved {
        Ok(z) => (Some(PyArray1::from_vec(py, z)), problem.seconds, 0, elapsed),
        Err(why) => (None, problem.seconds, unsolved_code(why), elapsed),
    })
}

/// The rows and column bounds that ``plan_linear`` solves (same arguments): ``(interval, alpha, beta, lower,
/// upper, col_lower, col_upper, seconds)``, each row ``lower ≤ alpha z[k] + beta z[k + 1] ≤ upper`` in the time
/// unit; None where ``plan_linear`` gives a code of 2.
#[pyfunction]
#[pyo3(name = "linear_rows")]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn linear_rows_py<'py>(
    py: Python<'py>,
    breaks: PyReadonlyArray1<'py, f64>,
    coef: PyReadonlyArray3<'py, f64>,
    x_start: f64,
    length: f64,
    grid: PyReadonlyArray1<'py, f64>,
    spacing: f64,
    extra_k: PyReadonlyArray1<'py, i64>,
    extra_theta: PyReadonlyArray1<'py, f64>,
    limits: (Bounds<'py>, Bounds<'py>, Bounds<'py>),
    z_start: f64,
    z_end: f64,
    stop_nodes: PyReadonlyArray1<'py, i64>,
    project: Option<Bound<'py, PyAny>>,
) -> PyResult<Option<(Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>,
                      Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>,
                      Bound<'py, PyArray1<f64>>, f64)>> {
    let problem = linear_problem(py, &breaks, &coef, x_start, length, &grid, spacing, (&extra_k, &extra_theta),
                                 &limits, (z_start, z_end, &stop_nodes), project)?;
    Ok(problem.ok().map(|p| {
        let r = p.rows;
        (PyArray1::from_vec(py, r.interval), PyArray1::from_vec(py, r.alpha), PyArray1::from_vec(py, r.beta),
         PyArray1::from_vec(py, r.lower), PyArray1::from_vec(py, r.upper), PyArray1::from_vec(py, p.col_lower),
         PyArray1::from_vec(py, p.col_upper), p.seconds)
    }))
}

type Checks<'py> = Vec<(Bound<'py, PyArray1<usize>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>,
                        Vec<f64>, Vec<f64>)>;

/// The dense check of a piecewise-linear profile for the joint limits (rust/src/dense.rs): ``(k, theta, s,
/// largest, violating, n_peaks, n_points)``.
///
/// Path as ``evaluate_path``; ``grid`` (N + 1,), ``z`` (N + 1,) [1/s²] the profile at its nodes and ``node_times``
/// (N + 1,) [s] there; ``per`` check
/// points to an interval (both ends included), then the ``extra_k``, ``extra_theta`` points; ``more_k``,
/// ``more_theta``: points checked with the peaks (verify.steep_points, near_rest_points); ``limits``
/// (velocity, acceleration, torque) (lower, upper) per joint in SI or None; ``thresholds`` (repair, near, above,
/// rise) as ``check_limits``; ``torque(q, qd, qdd, direction)`` → (M, n) the torque of a motion (with a torque
/// limit). Returns every point checked (k, θ, s; the peaks last), per checked quantity (index, ratio, value, s,
/// t) of each joint's largest ratio (s and t as lists), the points above the repair threshold, the number of
/// peaks and of distinct points.
#[pyfunction]
#[pyo3(name = "check_linear")]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn check_linear_py<'py>(
    py: Python<'py>,
    breaks: PyReadonlyArray1<'py, f64>,
    coef: PyReadonlyArray3<'py, f64>,
    x_start: f64,
    length: f64,
    grid: PyReadonlyArray1<'py, f64>,
    z: PyReadonlyArray1<'py, f64>,
    node_times: PyReadonlyArray1<'py, f64>,
    per: usize,
    extra_k: PyReadonlyArray1<'py, i64>,
    extra_theta: PyReadonlyArray1<'py, f64>,
    more_k: PyReadonlyArray1<'py, i64>,
    more_theta: PyReadonlyArray1<'py, f64>,
    limits: (Bounds<'py>, Bounds<'py>, Bounds<'py>),
    thresholds: (f64, f64, f64, f64),
    torque: Option<Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Checks<'py>,
               Bound<'py, PyArray1<bool>>, usize, usize)> {
    let path = pieces(&breaks, &coef, x_start, length)?;
    let n = path.pieces.n_joints;
    let (grid, z, node_times) = (grid.as_slice()?, z.as_slice()?, node_times.as_slice()?);
    let (extra_k, extra_theta) = (extra_k.as_slice()?, extra_theta.as_slice()?);
    let (more_k, more_theta) = (more_k.as_slice()?, more_theta.as_slice()?);
    let outside = |k: &[i64]| k.iter().any(|&k| k < 0 || k as usize >= grid.len() - 1);
    if grid.len() < 2 || z.len() != grid.len() || node_times.len() != grid.len() || per < 2 || extra_k.len() != extra_theta.len()
        || more_k.len() != more_theta.len() || outside(extra_k) || outside(more_k)
    {
        return Err(PyValueError::new_err("z, node_times: one per node; per ≥ 2; extra_k, extra_theta, more_k, more_theta \
                                          one θ per k, k in 0 … N − 1"));
    }
    let checked = dense::Checked { velocity: sides(&limits.0, n)?, acceleration: sides(&limits.1, n)?,
                                   torque: sides(&limits.2, n)? };
    if checked.torque.is_some() && torque.is_none() {
        return Err(PyValueError::new_err("a torque limit needs torque(q, qd, qdd, direction)"));
    }
    let (repair, near, above, rise) = thresholds;
    let thresholds = dense::Thresholds { repair, near, above, rise };
    let profile = dense::Profile { grid, z, node_times };
    let mut inverse_dynamics = |motion: dense::Motion| -> PyResult<Vec<f64>> {
        let callable = torque.as_ref().expect("checked above");
        let values = callable.call1((matrix(py, motion.q, n)?, matrix(py, motion.qd, n)?, matrix(py, motion.qdd, n)?,
                                     matrix(py, motion.direction, n)?))?;
        returned(&values, motion.q.len() / n.max(1), n, "torque")
    };
    let outcome = dense::check(&path, &profile, per, (extra_k, extra_theta), (more_k, more_theta), &checked, &thresholds,
                               &mut inverse_dynamics)?;
    let largest = outcome
        .largest
        .into_iter()
        .map(|(b, s, t)| (PyArray1::from_vec(py, b.index), PyArray1::from_vec(py, b.ratio), PyArray1::from_vec(py, b.value),
                          s, t))
        .collect();
    Ok((PyArray1::from_vec(py, outcome.k), PyArray1::from_vec(py, outcome.theta), PyArray1::from_vec(py, outcome.s),
        largest, PyArray1::from_vec(py, outcome.violating), outcome.n_peaks, outcome.n_points))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("NO_CAP", reachability::NO_CAP)?;
    m.add_function(wrap_pyfunction!(reachability_py, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_path_py, m)?)?;
    m.add_function(wrap_pyfunction!(check_limits_py, m)?)?;
    m.add_function(wrap_pyfunction!(plan_linear_py, m)?)?;
    m.add_function(wrap_pyfunction!(linear_rows_py, m)?)?;
    m.add_function(wrap_pyfunction!(check_linear_py, m)?)?;
    Ok(())
}
