"""Fluid force models (anguilla.fluids.resistive): chosen by type, constants taken by the compiled kernels."""
import pytest

import anguilla
from anguilla.rod import body as bodymod
from anguilla.fluids import resistive
from anguilla.simulator import simulation


def test_taylor_drag_is_chosen_by_type_and_its_constants_reach_the_kernel():
    law = simulation.taylor_drag_law(bodymod.make_body(n_links=10), normal_coefficient=1.2)
    assert isinstance(law, resistive.TaylorDrag) and law.constants == (1e3, 1e-3, 1.2)
    # the compiled path takes the constants from the model: C_N = 1.2 swims faster than 1.0
    faster = anguilla.simulate(n_links=10, t_end=3.0, normal_coefficient=1.2).mas
    assert faster > anguilla.simulate(n_links=10, t_end=3.0).mas
    with pytest.raises(ValueError, match=r"normal_coefficient = -1\.0 is out of range"):
        anguilla.simulate(normal_coefficient=-1.0)
