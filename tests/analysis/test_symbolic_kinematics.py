"""The symbolic chain that chapter 4's identification works on."""

import numpy as np
import pytest

from opspace.analysis.identification import find_conditions

from conftest import make_identifier


@pytest.mark.parametrize("robot", ["puma560", "pa10", "puma560_xr4000"])
def test_symbolic_wrist_jacobian_equals_drakes(robot):
    """The sympy J of the wrist point, evaluated, is Drake's numeric J."""
    ident = make_identifier(robot, seed=5)
    entries = ident.chain.lambdify_system(list(ident.J_sym))[0]
    for _ in range(10):
        q = ident.random_q()
        J_symbolic = entries(q).reshape(ident.J_sym.shape)
        np.testing.assert_allclose(J_symbolic, ident.J(q), atol=1e-12)


@pytest.mark.parametrize(
    "robot", ["pa10", pytest.param("puma560_xr4000", marks=pytest.mark.slow)]
)
def test_condition_system_jacobian_is_the_derivative(robot):
    """The analytic dF/dq that the least-squares solve uses, against central
    differences, for every factor of the robot at once (revolute and
    prismatic joints)."""
    ident = make_identifier(robot, seed=6)
    conditions, _ = find_conditions(ident)
    F, dF = ident.chain.lambdify_system([c.expr for c in conditions])
    h = 1e-6
    for _ in range(5):
        q = ident.random_q()
        np.testing.assert_allclose(
            F(q), [float(c.function(q)) for c in conditions], atol=1e-12
        )
        numeric = np.column_stack(
            [(F(q + h * e) - F(q - h * e)) / (2 * h) for e in np.eye(q.size)]
        )
        assert np.abs(dF(q)).max() > 0.1
        np.testing.assert_allclose(dF(q), numeric, atol=1e-8)
