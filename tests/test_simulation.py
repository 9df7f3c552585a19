"""anguilla.simulate (Sects. 4.2-4.3): swimming, convergence, symmetry, errors, periodic ends, results."""
import warnings

import numpy as np
import pytest

import anguilla
from anguilla.shapes import curvature
from anguilla.rod import body as bodymod
from anguilla.theory import taylor
from anguilla.simulator.simulation import AccuracyWarning


@pytest.fixture(scope="module")
def base_runs():
    return {dt: anguilla.simulate(t_end=6.0, dt=dt, output_interval=2e-3) for dt in (2e-3, 1e-3, 5e-4)}


def test_base_case_swims_forward_toward_minus_x(base_runs):
    res = base_runs[5e-4]
    assert 0.3 < res.mas < 0.6
    assert abs(abs(res.heading) - np.pi) < np.radians(20)  # head first, along -x (a few deg off)
    pred = taylor.predict(0.025, 0.2, 0.01, 0.4)
    assert res.mas < pred.n_body  # Sect. 4.3.2: below Taylor's curve


def test_mas_converges_at_second_order_in_dt(base_runs):
    m = [base_runs[dt].mas for dt in (2e-3, 1e-3, 5e-4)]
    order = np.log2(abs(m[0] - m[1]) / abs(m[1] - m[2]))
    assert 1.7 < order < 2.3
    assert abs(m[2] - m[1]) / 3 < 1e-3  # Richardson estimate of the default step's error


def test_mas_converges_in_n_links():
    mas = [anguilla.simulate(n_links=n, t_end=4.0).mas for n in (10, 20, 40)]
    assert abs(mas[2] - mas[1]) < abs(mas[1] - mas[0])


def test_zero_mean_curvature_swims_straight_and_turns_are_symmetric():
    def turning_rate(kbar):
        return anguilla.simulate(n_links=20, t_end=5.0, mean_curvature=kbar).turning_rate()

    straight = turning_rate(0.0)
    left, right = turning_rate(2.0), turning_rate(-2.0)
    assert abs(straight) < 1e-3
    assert left * right < 0 and abs(left) > 0.05
    assert abs(left + right) < 0.02 * abs(left)


@pytest.mark.parametrize("kwargs,match", [
    (dict(n_links=1), r"n_links = 1 is out of range: allowed \[2, 100000\]"),
    (dict(length=0.0), r"length = 0\.0 is out of range"),
    (dict(youngs_modulus=-1.0), r"youngs_modulus = -1\.0"),
    (dict(density=float("nan")), r"density = nan must be finite"),
    (dict(taper=1.0), r"taper = 1\.0 is out of range: allowed \[0\.0, 1\.0\)"),
    (dict(damping=-1e-6), r"damping = -1e-06"),
    (dict(activation="sine"), r"activation = 'sine' is not one of"),
    (dict(amplitude=0.06), r"amplitude = 0\.06 is out of range: allowed \[0\.0, 0\.05\)"),
    (dict(dt=0.0), r"dt = 0\.0"),
    (dict(output_interval=0.1), r"output_interval = 0\.1 s must resolve the activation period"),
    (dict(n_links=10, fluid=lambda *a: (0, 0), dt=4e-4, output_interval=1e-3), r"must be a multiple of dt"),
    (dict(fluid=lambda *a: (0, 0)), r"a user force law \(fluid = callable\) runs with a fixed step"),
    (dict(dt=1e-3, rtol=1e-6), r"give one of them"),
    (dict(atol=1e-6), r"atol = 1e-06 is used only by the scipy methods"),
    (dict(max_step=1e-3), r"max_step = 0\.001 is an option of the locally error-controlled step"),
    (dict(method="RK45", dt=1e-3), r"dt = 0\.001 is the step of method = 'sbdf2'"),
    (dict(frequency=1e4, t_end=0.01), r"output_interval = 0\.001 s must resolve"),
    (dict(initial_state=5), r"initial_state = 5 must be a dict"),
    (dict(initial_state={"q": "abc"}), r"initial_state\['q'\] and \['v'\] must be arrays"),
    (dict(prescribed_shape="sine", method="RK45"), r"method = 'RK45' cannot be used with prescribed_shape"),
    (dict(prescribed_shape="sine", ends="periodic"), r"ends = 'periodic' cannot be used with prescribed_shape"),
    (dict(prescribed_shape="sine", softening=True), r"softening = True cannot be used with prescribed_shape"),
    (dict(prescribed_shape="sine", initial_state={"q": [0]}), r"with prescribed_shape it must be"),
    (dict(n_links=100000), r"n_links = 100000, t_end = 10\.0 s .* GiB of samples"),
    (dict(coarse_step=1e-3, dt=1e-3), r"coarse_step = 0\.001 is an option of the default"),
    (dict(coarse_step=1e-3, method="Radau"), r"coarse_step = 0\.001 is an option of method = 'sbdf2'"),
    (dict(method="euler"), r"method = 'euler'"),
    (dict(fluid="water"), r"fluid = 'water' must be True, False, a forcing .* or a force law"),
    (dict(softening=True, method="RK45"), r"softening = True is supported with method = 'sbdf2'"),
    (dict(muscle_arm=0.0), r"muscle_arm = 0\.0"),
    (dict(tolerance=0.5), r"tolerance = 0\.5 is out of range"),
    (dict(tolerance="abc"), r"tolerance = 'abc'"),
    (dict(tolerance=1e-4, dt=1e-3), r"tolerance = 0\.0001 is the option of scheme = 'tolerance'.*'fixed' \(chosen by dt\)"),
    (dict(tolerance=1e-4, scheme="extrapolated"), r"tolerance = 0\.0001 is the option of scheme = 'tolerance'"),
    (dict(scheme="fixed"), r"scheme = 'fixed' needs dt"),
    (dict(scheme="adaptive"), r"scheme = 'adaptive' needs rtol"),
    (dict(scheme="tolerance", dt=1e-3), r"scheme = 'tolerance' cannot be used with dt = 0\.001"),
    (dict(scheme="rk4"), r"scheme = 'rk4' is not one of"),
    (dict(tolerance=1e-4, method="RK45"), r"tolerance = 0\.0001 is an option of method = 'sbdf2'"),
    (dict(scheme="extrapolated", prescribed_shape="sine"), r"scheme = 'extrapolated' is an option of method = 'sbdf2'"),
])
def test_invalid_input_raises_before_any_work(kwargs, match):
    # (n_links = 40.0 from a YAML file is an integer: accepted below)
    with pytest.raises(ValueError, match=match):
        anguilla.simulate(**kwargs)


def test_divergence_raises_simulation_error_with_partial_result():
    def exploding(x, y, vx, vy, phi, t):
        w = np.full_like(x, np.inf if t > 0.05 else 0.0)
        return w, w

    with pytest.raises(anguilla.SimulationError, match="non-finite") as err:
        anguilla.simulate(n_links=6, t_end=0.2, dt=5e-4, fluid=exploding)
    partial = err.value.result
    assert partial is not None and not partial.complete
    assert 0.04 < partial.t[-1] < 0.06


def test_periodic_rod_reproduces_the_cnoidal_wave_at_second_order():
    from anguilla.theory import cnoidal, elliptic

    k, l, c = 0.5, 0.2, 0.2
    alpha = 4 * elliptic.ellipk(k) / l  # one wave per rod length, eq. (22)
    errors = []
    for n in (10, 20, 40):
        body = bodymod.make_body(n_links=n, length=l)
        st = cnoidal.travelling_wave_initial_data(body.s_nodes, k, alpha, c)  # eq. (57)
        q = np.concatenate([[st.x[0], st.y[0]], st.phi])
        v = np.concatenate([[st.x_t[0], st.y_t[0]], st.phi_t])
        res = anguilla.simulate(n_links=n, length=l, ends="periodic", fluid=False, damping=0.0,
                                activation=lambda s, t: np.zeros_like(s), t_end=0.05, rtol=1e-10,
                                atol=1e-13, initial_state={"q": q, "v": v})
        exact = np.array([cnoidal.tangent_angle(alpha * (body.s_nodes - c * t), k) for t in res.t])
        errors.append(np.abs(res.phi - exact).max())
        # the period vector is conserved (94)
        period = body.h * np.stack([np.cos(res.phi).sum(1), np.sin(res.phi).sum(1)], -1)
        assert np.ptp(period, axis=0).max() < 1e-9
    order = np.log2(errors[0] / errors[1]), np.log2(errors[1] / errors[2])
    assert all(1.7 < o < 2.6 for o in order), (errors, order)
    assert errors[-1] < 5e-4


def test_periodic_ends_need_a_uniform_rod():
    with pytest.raises(ValueError, match=r"ends = 'periodic' needs a uniform rod; taper = 0\.3"):
        anguilla.simulate(ends="periodic", taper=0.3)


def test_run_until_mas_has_converged():
    res = anguilla.simulate(n_links=20, t_end=30.0, until_converged=True, mas_tolerance=1e-3)
    assert res.t[-1] < 30.0
    k = res.samples_per_period
    vbar = res.period_speed()
    last3 = vbar[[-1, -1 - k, -1 - 2 * k]]
    assert np.ptp(last3) < 1e-3


def test_shapes_in_lab_and_mass_centre_frames():
    res = anguilla.simulate(n_links=16, t_end=1.0)
    lab = res.shapes([0.0, 0.5, 1.0])
    com = res.shapes([0.0, 0.5, 1.0], frame="com")
    assert lab.shape == (3, 17, 2)
    seg = np.linalg.norm(np.diff(lab, axis=1), axis=-1)
    np.testing.assert_allclose(seg, res.body.h, rtol=1e-12)  # inextensible
    mid = 0.5 * (com[:, 1:] + com[:, :-1])  # link midpoints, mass-weighted mean is the com
    np.testing.assert_allclose(np.einsum("tnk,n->tk", mid, res.body.mass) / res.body.total_mass, 0,
                               atol=1e-15)
    np.testing.assert_allclose(lab[:, 0], res.head[[0, 500, 1000]], atol=1e-15)


def test_two_wavelengths_per_body_length():
    body = bodymod.make_body()
    act2 = curvature.sine_activation(0.012, body, wavelengths=2.0)
    s = np.linspace(0, 0.1, 11)
    np.testing.assert_allclose(act2(s, 0.0), act2(s + 0.1, 0.0), atol=1e-9)  # period l/2
    assert act2.wave_speed == pytest.approx(2.0 * 0.1)  # u = f l / w
    res = anguilla.simulate(amplitude=0.012, wavelengths=2.0, n_links=40, t_end=3.0)
    assert 0.1 < res.mas < 1.0


def test_alternative_speed_and_time_definitions():
    res = anguilla.simulate(n_links=20, t_end=6.0)
    assert res.time_to_reach(0.01) == res.time_to_mas
    assert res.time_to_reach(0.005) >= res.time_to_reach(0.01) >= res.time_to_reach(0.02)
    # along -x the speed is the path speed times the cosine of the heading offset
    along_x = res.period_speed_x()[-1]
    assert along_x == pytest.approx(res.mas * abs(np.cos(res.heading)), rel=1e-9)
    with pytest.raises(ValueError, match=r"band = 0\.0"):
        res.time_to_reach(0.0)


def test_integral_floats_are_accepted_as_integers():
    assert anguilla.simulate(n_links=12.0, t_end=0.6).body.n_links == 12


def test_too_few_links_for_the_curvature_is_a_warning_not_silent_nonsense():
    with pytest.warns(anguilla.DiscretisationWarning, match=r"turns by up to 2.70 rad .* n_links >= 108"):
        anguilla.simulate(amplitude=0.02, wavelengths=2.0, n_links=20, t_end=0.05)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", anguilla.DiscretisationWarning)
        anguilla.simulate(n_links=10, t_end=0.05)        # the coarsest case of Fig. 15: 0.70 rad


def test_the_amplitude_limit_says_where_it_comes_from():
    with pytest.raises(ValueError, match=r"B < l / \(4 wavelengths\) = 0.025 m for l = 0.2 m and wavelengths = 2"):
        anguilla.simulate(wavelengths=2.0)


# --- reactive (added-mass) hydrodynamics, beyond the paper ------------------------------------
@pytest.mark.parametrize("kwargs, match", [
    ({"hydrodynamics": "potential"}, "hydrodynamics = 'potential'"),
    ({"hydrodynamics": "reactive", "fluid": False, "method": "RK45"}, "needs fluid = True"),
    ({"hydrodynamics": "reactive", "prescribed_shape": "sine"}, "prescribed_shape = 'sine' cannot"),
    ({"hydrodynamics": "reactive", "ends": "periodic", "method": "RK45"}, "ends = 'periodic' cannot"),
    ({"hydrodynamics": "reactive", "method": "RK45", "added_mass_coefficient": -1.0}, "added_mass_coefficient"),
    ({"hydrodynamics": "resistive+reactive", "fluid": lambda *a: (0 * a[0], 0 * a[0]), "dt": 1e-3},
     "user force law runs on the reference path only"),
])
def test_reactive_hydrodynamics_refuses_what_it_cannot_do(kwargs, match):
    with pytest.raises(ValueError, match=match):
        anguilla.simulate(n_links=6, t_end=0.1, **kwargs)


def test_reactive_energy_balance_closes_with_the_fluid_energy_and_the_wake():
    # reference path (solve_ivp): d(H + T)/dt = P_drag - D + P_active + P_wake over the window
    res = anguilla.simulate(n_links=6, amplitude=0.01, t_end=1.0, method="RK45", output_interval=5e-4,
                            hydrodynamics="resistive+reactive")
    e = res.energetics(periods=1)
    assert abs(e.balance_residual) < 1e-5
    # the fluid's terms matter: without them the balance would be off by far more than it is
    duration = e.window[1] - e.window[0]
    fluid_terms = abs(e.fluid_kinetic_energy_change + e.wake_power * duration)
    assert fluid_terms > 100 * abs(e.balance_residual * e.active_power * duration)


REACTIVE = dict(n_links=6, amplitude=0.01, t_end=1.5, hydrodynamics="resistive+reactive")


def test_compiled_reactive_run_matches_the_reference_path():
    # the added mass in the compiled 4-band solve and the explicit reactive forces of the SBDF2
    # loop against solve_ivp on the augmented system (rod.accelerations with the link model)
    ref = anguilla.simulate(method="RK45", **REACTIVE)
    run = anguilla.simulate(**REACTIVE)
    # measured 2.2e-5 rad, on angles swinging by 0.8 rad
    assert np.abs(run.phi[-1] - ref.phi[-1]).max() < 2e-4
    assert run.mas == pytest.approx(ref.mas, rel=1e-3)


def test_compiled_reactive_fixed_step_converges_at_second_order():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        phi = [anguilla.simulate(dt=dt, **REACTIVE).phi[-1] for dt in (5e-4, 2.5e-4, 1.25e-4)]
    ratio = np.abs(phi[0] - phi[1]).max() / np.abs(phi[1] - phi[2]).max()
    # 4 for second order; measured 3.6 here (3.05 one halving coarser: not yet asymptotic there)
    assert 3.3 < ratio < 4.5


@pytest.mark.parametrize("model", ["reactive", "resistive+reactive"])
def test_compiled_reactive_energy_balance_closes(model):
    # the collection's scheme: the residual is the time integration's error (1.9e-5 at the default's 1e-3)
    res = anguilla.simulate(n_links=20, t_end=3.0, hydrodynamics=model, output_interval=5e-4, scheme="extrapolated")
    e = res.energetics(periods=1)
    assert abs(e.balance_residual) < 1e-5  # measured 1.3e-6 and 1.6e-7
    assert e.wake_power > 0  # the swimming tail sheds energy into the wake


def test_a_crumpling_rod_is_refused_unless_asked_for():
    with pytest.raises(anguilla.SimulationError, match=r"turns by up to 10.50 rad .* crumples .* nothing was run") as e:
        anguilla.simulate(amplitude=0.049, t_end=1.0)
    assert e.value.result is None
    with pytest.warns(anguilla.DiscretisationWarning, match="past 2.7 rad per link the rod crumples"):
        res = anguilla.simulate(amplitude=0.049, t_end=0.05, allow_unreliable=True)
    assert res.parameters["allow_unreliable"] is True
    with pytest.raises(ValueError, match="allow_unreliable = 'yes'"):
        anguilla.simulate(allow_unreliable="yes")


def test_an_extrapolation_that_gives_up_is_refused_with_its_result(monkeypatch):
    from anguilla.simulator import routes

    # make the error control give up at once: no halving allowed, and any estimate too large
    monkeypatch.setattr(routes, "MAX_REFINEMENTS", 0)
    monkeypatch.setattr(routes, "REFINE_THRESHOLD", 1e-12)
    monkeypatch.setattr(routes, "NEGLIGIBLE_ESTIMATE", 1e-13)
    with pytest.raises(anguilla.SimulationError, match=r"halved 0 times .* the result is in \.result") as e:
        anguilla.simulate(n_links=10, t_end=1.0)
    assert e.value.result is not None and e.value.result.complete and np.isfinite(e.value.result.mas)
    with pytest.warns(AccuracyWarning, match="halved 0 times"):
        res = anguilla.simulate(n_links=10, t_end=1.0, allow_unreliable=True)
    assert res.mas == e.value.result.mas


def test_slow_swimmers_run_and_the_added_mass_coefficient_is_always_checked():
    # every step bound scales with the period: 0.1 Hz was refused ("max_step = 0.5 ... [1e-07, 0.1]")
    res = anguilla.simulate(frequency=0.1, n_links=10, t_end=12.0)
    assert res.complete and res.t[-1] == pytest.approx(12.0)
    assert anguilla.simulate(frequency=0.1, n_links=10, t_end=12.0, rtol=1e-4).complete
    with pytest.raises(ValueError, match=r"max_step = 2\.5 is out of range: allowed \[1e-07, 2(\.0)?\]"):
        anguilla.simulate(frequency=0.1, n_links=10, t_end=1.0, rtol=1e-4, max_step=2.5)
    with pytest.raises(ValueError, match="added_mass_coefficient = 'abc'"):
        anguilla.simulate(added_mass_coefficient="abc", t_end=0.1)
    # and refused where it would be ignored: the resistive model has no added mass
    with pytest.raises(ValueError, match=r"added_mass_coefficient = 2\.0 applies to the reactive models"):
        anguilla.simulate(added_mass_coefficient=2.0, t_end=0.1)
    from anguilla.collection import experiments

    with pytest.raises(ValueError, match=r"added_mass_coefficient = 5\.0 applies to the reactive models"):
        experiments.midline_swimmer_point(added_mass_coefficient=5.0, n_links=10, t_end=1.0)


def test_a_window_short_of_its_margin_says_so_and_the_margin_is_checked():
    res = anguilla.simulate(n_links=10, t_end=0.5)  # exactly one period
    with pytest.raises(ValueError, match=r"hold 1 period\(s\) .* but not the 1 sample\(s\) of margin"):
        res.reactive_forces()  # the time derivatives need a sample before the period
    with pytest.raises(ValueError, match=r"margin = 10000 is out of range: allowed \[0, 500\]"):
        res.last_periods(1, margin=10000)


def test_shapes_take_a_flat_array_of_times():
    res = anguilla.simulate(n_links=10, t_end=0.5)
    assert res.shapes(0.25).shape == (1, 11, 2)
    with pytest.raises(ValueError, match=r"times must be one time or a one-dimensional array .* \(2, 1\)"):
        res.shapes(np.array([[0.1], [0.2]]))


@pytest.mark.parametrize("given, named", [({"frequency": 3.0}, r"frequency = 3\.0"), ({"amplitude": 0.01}, r"amplitude = 0\.01"),
                                          ({"mean_curvature": 1.0, "amplitude": 0.02}, r"amplitude = 0\.02, mean_curvature = 1\.0")])
def test_the_sine_activations_arguments_are_refused_with_an_activation_object(given, named):
    # an activation object brings its own drive: simulate(activation=WilliamsMuscles(...), frequency=3.0)
    # ran at the drive's 2 Hz without a word
    from anguilla.drives import muscles as md

    for obj in (md.WilliamsMuscles(md.BurstDrive()), anguilla.shapes.curvature.SineCurvature(0.025, 0.2)):
        with pytest.raises(ValueError, match=named + r" would be ignored with activation = \w+\(\.\.\.\)"):
            anguilla.simulate(activation=obj, n_links=10, t_end=0.1, **given)
    # the object's own frequency, given again, is no conflict
    obj = anguilla.shapes.curvature.SineCurvature(0.025, 0.2, frequency=3.0)
    assert anguilla.simulate(activation=obj, frequency=3.0, n_links=10, t_end=0.5).complete


def test_a_step_count_no_machine_finishes_is_refused_and_a_run_shorter_than_a_period_warns():
    # dt = 1e-9 for 1 s ran for hours without a word; a 1 s run at 0.1 Hz returned MAS = NaN silently
    with pytest.raises(ValueError, match=r"dt = 1e-09 would take 1e\+09 steps for t_end = 1\.0 s"):
        anguilla.simulate(n_links=12, t_end=1.0, dt=1e-9)
    with pytest.warns(anguilla.AccuracyWarning, match=r"t_end = 1\.0 s is shorter than one activation period \(10 s"):
        res = anguilla.simulate(n_links=12, t_end=1.0, frequency=0.1)
    assert np.isnan(res.mas)
