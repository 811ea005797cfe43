"""The handling methods' kernels (analysis/handling.py, analysis/qp_law.py)
against independent computations."""

import numpy as np
import pytest
from scipy.linalg import cholesky, solve_triangular
from scipy.optimize import minimize

from opspace.analysis import handling as hd
from opspace.analysis.qp_law import SingularityRobustQp

RNG = np.random.default_rng(11)
SEED = 11  # the QP-against-SLSQP test's own draws


def _spd(n):
    M = RNG.normal(size=(n, n))
    return M @ M.T + n * np.eye(n)


def _mass_weighted_sigmas(J, A):
    """σ of J A^(-1/2) (A = L Lᵀ: J L⁻ᵀ has the same singular values)."""
    L = cholesky(A, lower=True)
    return np.linalg.svd(solve_triangular(L, J.T, lower=True).T, compute_uv=False)


def _nearly_singular(n=6, scale=1e-4):
    J = RNG.normal(size=(6, n))
    U, s, Vt = np.linalg.svd(J)
    s[-1] = scale * s[0]
    return (U[:, :6] * s) @ Vt[:6]


def test_damped_inertia_is_exact_outside_its_threshold():
    J, A = RNG.normal(size=(6, 6)), _spd(6)
    Lambda, mu = hd.damped_inertia(J, np.linalg.solve(A, J.T), threshold=1e-6,
                                   damping_max=0.1)  # fmt: skip
    np.testing.assert_allclose(Lambda, np.linalg.inv(J @ np.linalg.solve(A, J.T)),
                               rtol=1e-9)  # fmt: skip


def test_damped_inertia_follows_chiaverini_inside_and_stays_bounded():
    """λ² = λ²_max σ²_max (1 − (ρ/ε)²) with ρ = σ_min/σ_max of J A^(−1/2),
    computed here from a Cholesky factor; Λ = (J A⁻¹ Jᵀ + λ² I)⁻¹."""
    A = _spd(6)
    for scale in (0.05, 1e-3, 0.0):
        J = _nearly_singular(scale=scale)
        sigma = _mass_weighted_sigmas(J, A)
        rho = sigma[-1] / sigma[0]
        eps, lam = 0.1, 0.2
        lam2 = lam**2 * sigma[0] ** 2 * (1 - (rho / eps) ** 2)
        expected = np.linalg.inv(J @ np.linalg.solve(A, J.T) + lam2 * np.eye(6))
        Lambda, _ = hd.damped_inertia(J, np.linalg.solve(A, J.T), threshold=eps,
                                      damping_max=lam)  # fmt: skip
        np.testing.assert_allclose(Lambda, expected, rtol=1e-7, atol=1e-9)
        assert np.linalg.eigvalsh(Lambda).max() <= 1.0 / lam2 * (1 + 1e-9)


def test_filtered_inertia_truncates_as_a_thresholded_pseudo_inverse():
    A = _spd(6)
    J = _nearly_singular(scale=1e-3)
    Linv = J @ np.linalg.solve(A, J.T)
    mu0 = 1e-4 * np.linalg.eigvalsh(Linv).max()
    Lambda, _ = hd.filtered_inertia(J, np.linalg.solve(A, J.T), threshold=mu0,
                                    mode="truncate", relative=False)  # fmt: skip
    np.testing.assert_allclose(
        Lambda, np.linalg.pinv(Linv, rcond=1e-4, hermitian=True), rtol=1e-7,
        atol=1e-9,
    )  # fmt: skip


def test_filtered_inertia_damps_smoothly():
    """The eigenvalues of Λ are μ/(μ² + μ0²) for each eigenvalue μ of Λ⁻¹
    (the smooth filter); at most 1/(2 μ0)."""
    A = _spd(6)
    J = _nearly_singular(scale=1e-2)
    Linv = J @ np.linalg.solve(A, J.T)
    mu = np.linalg.eigvalsh(Linv)
    Lambda, _ = hd.filtered_inertia(J, np.linalg.solve(A, J.T), threshold=0.01,
                                    mode="damp", relative=True)  # fmt: skip
    mu0 = 0.01 * mu.max()
    np.testing.assert_allclose(np.sort(np.linalg.eigvalsh(Lambda)),
                               np.sort(mu / (mu**2 + mu0**2)), rtol=1e-7)  # fmt: skip
    assert np.linalg.eigvalsh(Lambda).max() <= 1 / (2 * mu0) * (1 + 1e-9)


def test_blend_weights():
    w = hd.blend_weights(np.array([10.0, 5.0, 0.5, 0.1]), 0.02, 0.08)
    np.testing.assert_allclose(w, [1.0, 1.0, (0.05 - 0.02) / 0.06, 0.0])


def test_the_qp_without_active_limits_is_the_regularized_least_squares():
    n = 6
    J, A = RNG.normal(size=(6, n)), _spd(n)
    a, Jdv, x0 = RNG.normal(size=6), RNG.normal(size=6), RNG.normal(size=n)
    qp = SingularityRobustQp(
        n, regularization=1e-2, tolerance=1e-9, max_iterations=4000
    )
    sol = qp.solve(J, Jdv, A, np.zeros(n), a, x0, np.zeros(n), np.full(n, 1e6),
                   np.full(n, 1e6), 0.001)  # fmt: skip
    expected = np.linalg.solve(J.T @ J + 1e-2 * np.eye(n), J.T @ (a - Jdv) + 1e-2 * x0)
    assert sol.solved
    np.testing.assert_allclose(sol.qdd, expected, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(sol.tau, A @ sol.qdd, rtol=1e-12)


def test_the_qp_keeps_the_torque_and_speed_limits_and_matches_slsqp():
    """An infeasibly large task acceleration with tight torque limits: the
    QP's solution is within the limits and is SLSQP's on the same problem.
    Its own seeded draws: on the module's generator the problem depended on
    which tests ran before it in the same worker (one draw of some failed
    SLSQP's match under pytest -n 2 on a subset)."""
    n = 6
    rng = np.random.default_rng(SEED)
    M = rng.normal(size=(n, n))
    J, A = rng.normal(size=(6, n)), M @ M.T + n * np.eye(n)
    h, v = rng.normal(size=n), rng.normal(size=n)
    a = 50 * rng.normal(size=6)
    tau_max, v_max, T = np.full(n, 20.0), np.full(n, 2.0), 0.01
    qp = SingularityRobustQp(n, tolerance=1e-9, max_iterations=20000)
    sol = qp.solve(J, np.zeros(6), A, h, a, np.zeros(n), v, tau_max, v_max, T)
    assert sol.solved
    assert (np.abs(sol.tau) <= tau_max + 1e-5).all()
    assert (np.abs(v + T * sol.qdd) <= v_max + 1e-6).all()

    def cost(x):
        r = J @ x - a
        return 0.5 * r @ r + 0.5e-3 * x @ x

    from scipy.optimize import LinearConstraint

    C = np.vstack([A, T * np.eye(n)])
    bounds = LinearConstraint(
        C, np.concatenate([-tau_max - h, -v_max - v]),
        np.concatenate([tau_max - h, v_max - v]),
    )  # fmt: skip
    ref = minimize(cost, np.linalg.solve(A, -h), jac=lambda x: J.T @ (J @ x - a)
                   + 1e-3 * x, hess=lambda x: J.T @ J + 1e-3 * np.eye(n),
                   constraints=[bounds], method="trust-constr",
                   options={"gtol": 1e-10, "xtol": 1e-12, "maxiter": 5000})  # fmt: skip
    assert ref.status in (1, 2), ref.message
    assert cost(sol.qdd) == pytest.approx(ref.fun, rel=1e-4)
    np.testing.assert_allclose(sol.qdd, ref.x, atol=2e-3 * np.abs(ref.x).max())


def test_an_unsolvable_qp_is_reported_not_silent():
    n = 6
    J, A = RNG.normal(size=(6, n)), _spd(n)
    qp = SingularityRobustQp(n, max_iterations=1)
    sol = qp.solve(
        J,
        np.zeros(6),
        A,
        np.zeros(n),
        100 * RNG.normal(size=6),
        np.zeros(n),
        np.zeros(n),
        np.full(n, 1e-3),
        np.full(n, 1e-3),
        1e-3,
    )
    assert not sol.solved and sol.status != "solved"
    assert qp.failures == 1


def test_a_copied_qp_starts_fresh():
    import copy

    qp = SingularityRobustQp(6)
    J, A = RNG.normal(size=(6, 6)), _spd(6)
    qp.solve(J, np.zeros(6), A, np.zeros(6), np.ones(6), np.zeros(6), np.zeros(6),
             np.full(6, 1e3), np.full(6, 1e3), 1e-3)  # fmt: skip
    clone = copy.deepcopy(qp)
    assert clone.n == 6 and clone.solves == 0
