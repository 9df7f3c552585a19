"""anguilla.experiments: the sweep points of Sect. 4 return what they say."""
import numpy as np
import pytest

from anguilla.collection import experiments
from anguilla.theory import taylor
from anguilla.shapes import profiles


def test_amplitude_for_inverts_eq14_and_the_shapes_own_wavelength():
    r = 0.12
    assert experiments.amplitude_for("sine", r, 0.2) == pytest.approx(
        float(taylor.amplitude_from_b_over_lambda(r, 0.2)), rel=1e-12)
    for shape in ("sine-of-curvature", "square-wave"):
        B = experiments.amplitude_for(shape, r, 0.2)
        assert B / profiles.Profile(shape, B, 0.2).wavelength == pytest.approx(r, rel=1e-9)
    with pytest.raises(ValueError, match="b_over_lambda = 5.0 is out of range for the square-wave"):
        experiments.amplitude_for("square-wave", 5.0, 0.2)


def test_swim_point_returns_the_documented_keys_in_si():
    out = experiments.swim_point(n_links=10, t_end=2.0)
    assert set(out) == {"mas", "time_to_mas_s", "lateral_oscillation_m", "axial_oscillation_m"}
    assert 0.2 < out["mas"] < 0.6 and 0 < out["lateral_oscillation_m"] < 0.01


def test_accuracy_grid_gives_every_parameter_and_starts_at_the_base_case():
    grid = experiments.accuracy_grid()
    assert len(grid) == len(experiments.ACCURACY_CASES)
    assert grid[0]["amplitude"] == 0.025 and grid[0]["n_links"] == 40
    assert all(set(g) == set(grid[0]) for g in grid)


def test_swimmer_point_scales_the_amplitude_with_the_wavelength_and_closes_the_energy():
    one = experiments.swimmer_point(wavelengths=1.0, b_over_lambda=0.08, n_links=20, t_end=3.0, periods=1)
    two = experiments.swimmer_point(wavelengths=2.0, b_over_lambda=0.08, n_links=20, t_end=3.0, periods=1)
    assert two["amplitude_m"] == pytest.approx(one["amplitude_m"] / 2, rel=1e-12)
    assert two["wave_speed_u_m_s"] == pytest.approx(one["wave_speed_u_m_s"] / 2, rel=1e-12)
    for out in (one, two):
        assert abs(out["balance_residual"]) < 1e-4
        # the speed along the slow heading (the kinematics' default frame) is the mass centre's displacement
        # over the window (the MAS's V) times the cosine of the angle between them: measured 1e-8 below 1 here
        assert out["speed_m_s"] == pytest.approx(out["mas"] * out["wave_speed_u_m_s"], rel=1e-7)
        # the cost of transport divides by the displacement's speed (anguilla.analysis.energetics)
        assert out["cost_of_transport_j_kg_m"] == pytest.approx(
            out["active_power_w"] / (out["mass_kg"] * out["mas"] * out["wave_speed_u_m_s"]), rel=1e-9)


def test_midline_swimmer_point_swims_the_body_wave_it_was_given():
    r = experiments.midline_swimmer_point(wavelengths=1.75, n_links=20, t_end=4.0)
    # the stiff rod (0.7 MPa) keeps its intrinsic shape: the measured body wavelength is the
    # prescribed l / 1.75 (along the swimming direction, as the midline's x-wavelength)
    assert r["body_wavelength_bl"] == pytest.approx(1 / 1.75, rel=0.02)
    assert r["posterior_curvature_1_m"] == pytest.approx(r["preferred_posterior_curvature_1_m"], rel=0.02)
    # the tail lies at x < l, where the envelope is below 1: amplitude a little under 0.08 l
    assert 0.06 < r["tail_amplitude_bl"] < 0.08
    assert r["speed_bl_s"] == pytest.approx(r["stride_bl"] * r["frequency_hz"], rel=1e-12)
    assert abs(r["balance_residual"]) < 1e-4 and not r["warned"]
    with pytest.raises(ValueError, match="tail_amplitude"):
        experiments.midline_swimmer_point(tail_amplitude=0.6)


def test_hydrodynamics_point_adds_the_reactive_model_and_closes_the_energy():
    plain = experiments.hydrodynamics_point("resistive", n_links=12, t_end=3.0)
    both = experiments.hydrodynamics_point("resistive+reactive", n_links=12, t_end=3.0)
    assert plain["wake_power_w"] == 0.0 and both["wake_power_w"] > 0.0
    assert both["mas"] != pytest.approx(plain["mas"], rel=1e-2)
    for r in (plain, both):
        assert abs(r["balance_residual"]) < 1e-4 and not r["warned"]


def test_every_point_that_returns_a_mas_declares_its_accuracy_floor():
    # the reproduction compares a MAS as the simulator's contract measures it: relative, with the
    # floor MAS_FLOOR (a swimmer slower than 0.01 u is compared absolutely); sweep.floors
    from anguilla.simulator import simulation
    from anguilla.collection import sweep

    for name in ("prescribed_point", "turning_point", "swim_point", "swimmer_point", "midline_swimmer_point",
                 "hydrodynamics_point", "accuracy_point"):
        assert sweep.physical_floors(getattr(experiments, name)).get("mas") == simulation.MAS_FLOOR, name
    assert sweep.physical_floors(experiments.deficit_point)["elastic_mas"] == simulation.MAS_FLOOR
    # and the residuals of one point are not the floors of another (each function its own dict)
    assert "balance_residual" not in sweep.residual_scales(experiments.swim_point)


def test_a_run_too_short_for_its_analysis_window_is_refused_before_any_work(monkeypatch):
    # it was found only after the run: "periods = 2 is out of range: allowed [1, 1]"
    from anguilla.simulator import simulation

    def no_run(**kwargs):
        raise AssertionError("simulate was called")

    monkeypatch.setattr(simulation, "simulate", no_run)
    with pytest.raises(ValueError, match=r"periods = 2 at frequency = 0\.1 Hz need t_end >= 20 s \(t_end = 10 s given\)"):
        experiments.midline_swimmer_point(frequency=0.1)
    with pytest.raises(ValueError, match=r"periods = 4 at frequency = 2 Hz need t_end >= 2 s"):
        experiments.closed_loop_point(t_end=1.0)


def test_body_swimmer_point_on_the_rod_is_midline_swimmer_point():
    # the same run by the two entry points: every shared key equal, the body's extras added
    kwargs = dict(frequency=2.0, n_links=12, t_end=2.0, hydrodynamics="resistive+reactive")
    plain = experiments.midline_swimmer_point(**kwargs)
    rod = experiments.body_swimmer_point(body="rod", **kwargs)
    assert {k: rod[k] for k in plain} == plain
    assert rod["mass_kg"] == pytest.approx(1e3 * np.pi * 0.01**2 * 0.2, rel=1e-13)
    assert rod["tail_depth_m"] == pytest.approx(0.01, rel=1e-13) and rod["wake_power_w"] > 0.0


def test_body_swimmer_point_builds_the_named_body_it_is_given():
    from anguilla.rod import body as bodymod
    row = experiments.body_swimmer_point(body="american-eel", height_ratio=2.0, fin_depth=0.03, n_links=12, t_end=2.0,
                                         hydrodynamics="resistive+reactive")
    eel = bodymod.named_body("american-eel", n_links=12, height_ratio=2.0, fin_depth=0.03)
    assert row["mass_kg"] == pytest.approx(eel.total_mass, rel=1e-13)
    assert row["tail_depth_m"] == pytest.approx(eel.depth_nodes[-1], rel=1e-13)
    assert 0.9 * 0.03 * 0.2 < row["tail_depth_m"] < 0.03 * 0.2  # the finned section's, a little under the fin's
