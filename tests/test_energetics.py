"""anguilla.energetics: the energy balance closes, limits without fluid or damping, and Taylor's
prescribed sine delivers the power of Taylor's theory."""
import numpy as np
import pytest

import anguilla
from anguilla.theory import taylor


@pytest.mark.parametrize("kwargs", [dict(), dict(taper=0.5, circular=False, activation="constant-activation"),
                                    dict(amplitude=0.02, wavelengths=1.5)])
def test_energy_balance_closes_over_whole_periods(kwargs):
    res = anguilla.simulate(n_links=20, t_end=4.0, **kwargs)
    e = res.energetics(periods=2)
    # the samples are 100 per period, and the trapezoidal rule is spectrally accurate for the
    # (nearly) periodic integrands (the balance counted with the mechanism's power hardly sees the
    # time integration's error: it is the muscles' work below that shows it)
    assert abs(e.balance_residual) < 1e-4
    assert e.power_to_fluid > 0 and e.damping_power > 0 and e.active_power > 0
    assert e.positive_work > 0 > e.negative_work
    # <P_active> = (positive + negative work) per period / T, to the default scheme's accuracy: the
    # muscles' positive and negative work are each about 65 times the net (measured 1.0e-3 apart
    # at tolerance 1e-3, 1.3e-5 at 1e-5: test_muscle_work_converges_to_the_active_power)
    assert e.active_power == pytest.approx((e.positive_work + e.negative_work) / res.period, rel=3e-3)
    # the energetics' speed is the mass centre's displacement over the window, as in the uniform frame;
    # the heading frame's speed along the slow path differs only by the swimmer's residual acceleration
    assert e.swimming_speed == pytest.approx(res.kinematics(periods=2, frame="uniform").swimming_speed, rel=1e-12)
    assert e.swimming_speed == pytest.approx(res.kinematics(periods=2).swimming_speed, rel=1e-5)
    assert 0 < e.efficiency < 1 and e.efficiency_active < e.efficiency
    assert e.cost_of_transport == pytest.approx(e.active_power / (res.body.total_mass * e.swimming_speed))


def test_without_fluid_no_power_goes_to_the_fluid_and_the_activation_feeds_the_damping():
    res = anguilla.simulate(n_links=10, t_end=3.0, fluid=False)
    from anguilla.analysis import kinematics

    with pytest.warns(kinematics.KinematicsWarning, match="cost of transport is NaN"):
        e = res.energetics()
    assert np.isnan(e.cost_of_transport)  # no motion without fluid: it was 1.1e8 J/(kg m)
    assert e.power_to_fluid == 0.0
    dH = e.kinetic_energy_change + e.elastic_energy_change
    assert e.active_power == pytest.approx(e.damping_power + dH / res.period, rel=1e-4)
    assert np.isnan(e.efficiency)


def test_without_damping_the_activation_feeds_only_the_fluid_and_the_energy():
    # undamped, the rod rings at its bending frequencies: the balance needs finer samples
    # (residual 1.4e-3 at the default 1 ms, 1.7e-4 at 0.5 ms, 2e-5 at 0.25 ms)
    # (with the collection's scheme: at the default tolerance 1e-3 the time error alone leaves 1.4e-3)
    res = anguilla.simulate(n_links=10, t_end=3.0, damping=0.0, output_interval=2.5e-4, scheme="extrapolated")
    e = res.energetics()
    assert abs(e.balance_residual) < 1e-4
    assert e.damping_power == 0.0
    dH = e.kinetic_energy_change + e.elastic_energy_change
    assert e.active_power == pytest.approx(e.power_to_fluid + dH / res.period, rel=1e-4)


def test_prescribed_sine_delivers_taylors_rate_of_working():
    # Sect. 4.1's rod carrying Taylor's sine, N = 100: its power to the fluid is Taylor's rate of
    # working (per unit length, units rho_f a C_N V^3) at its own speed, to the finite-rod effect
    B = 0.025
    res = anguilla.simulate(prescribed_shape="sine", amplitude=B, n_links=100, t_end=10.0)
    e = res.energetics()
    r = taylor.b_over_lambda_from_amplitude(B, 0.2)
    P = np.sqrt(taylor.reynolds_number(0.01, 0.4))
    V = taylor.swimming_speed(r, P, "body") * 0.4
    expected = taylor.rate_of_working(r, P, "body") * 1e3 * 0.01 * 1.0 * V**3 * 0.2
    assert e.power_to_fluid == pytest.approx(expected, rel=1e-2)
    assert e.swimming_speed == pytest.approx(V, rel=1e-2)
    # Taylor's least work is a lower bound on any sine's power at that speed
    assert e.least_power <= e.power_to_fluid * 1.01 and 0.9 < e.efficiency <= 1.01
    assert np.isnan(e.positive_work) and np.isnan(e.damping_power) and np.isnan(e.balance_residual)


def test_energetics_refuses_what_it_cannot_balance():
    with pytest.raises(ValueError, match="softening = True"):
        anguilla.simulate(n_links=10, t_end=1.0, softening=True).energetics()
    with pytest.raises(ValueError, match="less than one period"):
        anguilla.simulate(n_links=10, t_end=0.3).energetics()
    with pytest.raises(ValueError, match="periods = 5 is out of range"):
        anguilla.simulate(n_links=10, t_end=1.0).energetics(periods=5)


def test_muscle_work_is_force_times_shortening_velocity_and_converges_to_the_active_power():
    # issue 22: split as the active moment EI kappa_pref times the bending rate, the base case's muscles
    # do about +-1.3 J per period (an independent review's figure) for a net 40.7 mW; split as the
    # mechanism's power it was +26 / -6 mJ
    base = anguilla.simulate(t_end=4.0).energetics(periods=2)
    assert base.positive_work == pytest.approx(1.33, rel=0.02)
    assert base.negative_work == pytest.approx(-1.31, rel=0.02)
    assert base.active_power == pytest.approx(0.0407, rel=2e-3)
    gaps = []
    for tolerance in (1e-3, 1e-5):
        res = anguilla.simulate(n_links=20, t_end=4.0, tolerance=tolerance)
        e = res.energetics(periods=2)
        gaps.append(abs((e.positive_work + e.negative_work) / res.period / e.active_power - 1))
    assert gaps[0] < 3e-3 and gaps[1] < 1e-4 and gaps[1] < gaps[0] / 10
