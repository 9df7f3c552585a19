"""anguilla.validation: clear errors naming the parameter, its value and the allowed range."""
import numpy as np
import pytest

from anguilla.common import validation as v


def test_real_accepts_numbers_and_rejects_the_rest():
    assert v.real("x", 3) == 3.0 and isinstance(v.real("x", np.float32(2.5)), float)
    with pytest.raises(ValueError, match=r"x = 'a' must be a real number"):
        v.real("x", "a")
    with pytest.raises(ValueError, match=r"x = True must be a real number"):
        v.real("x", True)
    with pytest.raises(ValueError, match=r"x = inf must be finite"):
        v.real("x", float("inf"))
    with pytest.raises(ValueError, match=r"x = 0\.0 is out of range: allowed \(0\.0, 1\.0\]"):
        v.real("x", 0.0, 0.0, 1.0, low_open=True)


def test_integer_and_choice_and_boolean():
    assert v.integer("n", 40.0) == 40
    with pytest.raises(ValueError, match=r"n = 2\.5 must be an integer"):
        v.integer("n", 2.5)
    with pytest.raises(ValueError, match=r"n = 1 is out of range: allowed \[2, inf\]"):
        v.integer("n", 1, 2)
    with pytest.raises(ValueError, match=r"frame = 'x' is not one of 'a', 'b'"):
        v.choice("frame", "x", ("a", "b"))
    assert v.boolean("b", np.bool_(True)) is True
    with pytest.raises(ValueError, match=r"b = 'yes' must be True or False"):
        v.boolean("b", "yes")


def test_real_array_names_the_first_bad_element():
    np.testing.assert_array_equal(v.real_array("a", [1, 2]), [1.0, 2.0])
    with pytest.raises(ValueError, match=r"a = nan \(element \(0, 1\)\)"):
        v.real_array("a", [[1.0, np.nan]])
    with pytest.raises(ValueError, match=r"must be a real number or an array"):
        v.real_array("a", ["x"])


def test_sequence_and_known_parameters():
    from anguilla.common import validation

    assert validation.sequence("xs", (1, 2)) == [1, 2]
    with pytest.raises(ValueError, match=r"P_values = 3000 must be a list"):
        validation.sequence("P_values", 3000)
    injected = "# Parameters\nreccompute = True\nn_links = 4\n"
    ns = {"In": ["", injected, "current cell"]}
    with pytest.raises(ValueError, match=r"unknown parameter 'reccompute': this notebook's parameters are "
                                         r"n_links, recompute"):
        validation.known_parameters(ns, "n_links recompute")
    validation.known_parameters({"In": ["", "# Parameters\nn_links = 4\n", "x"]}, ["n_links"])
    validation.known_parameters({"In": ["", "x = 1", "y"]}, [])  # not run by papermill
    validation.known_parameters({}, [])
