"""anguilla.rod.body (Sects. 3.1, 4): masses, inertias, stiffness and damping of the discretised rod."""
import numpy as np
import pytest

from anguilla.rod import body as bodymod


def test_uniform_circular_rod_has_the_closed_form_properties():
    b, l, n, rho, E = 0.01, 0.2, 40, 1e3, 0.7e6
    body = bodymod.make_body(length=l, n_links=n, radius=b, density=rho, youngs_modulus=E)
    h = l / n
    assert body.h == pytest.approx(h)
    assert body.total_mass == pytest.approx(rho * np.pi * b**2 * l, rel=1e-13)        # (29)
    np.testing.assert_allclose(body.inertia, rho * np.pi * b**4 / 4 * h, rtol=1e-13)  # (30)-(31)
    np.testing.assert_allclose(body.EI, E * np.pi * b**4 / 4, rtol=1e-13)             # (32)
    # the damping reading delta = 2 b^2 delta_bar (docs/readings.md#damping), delta_bar = 0.01 N s
    np.testing.assert_allclose(body.delta, 2 * b**2 * 1e-2, rtol=1e-13)
    np.testing.assert_allclose(body.s_nodes, (np.arange(n) + 0.5) * h)
    np.testing.assert_allclose(body.s_joints, np.arange(1, n) * h)
    assert body.uniform


def test_taper_is_linear_and_the_cross_section_follows_the_choice():
    circ = bodymod.make_body(taper=0.6, n_links=20)
    ell = bodymod.make_body(taper=0.6, n_links=20, circular=False)
    np.testing.assert_allclose(circ.b_nodes, 0.01 * (1 - 0.6 * circ.s_nodes / 0.2), rtol=1e-14)
    np.testing.assert_allclose(circ.a_nodes, circ.b_nodes, rtol=1e-14)       # a = b
    np.testing.assert_allclose(ell.a_nodes, 0.01, rtol=1e-14)                # a = a0
    # A = pi a b, I = pi a b^3 / 4: the elliptic rod is heavier and stiffer by a0 / b(s)
    np.testing.assert_allclose(ell.mass / circ.mass, 0.01 / circ.b_nodes, rtol=1e-13)
    assert not circ.uniform


def test_explicit_damping_overrides_the_coefficient():
    body = bodymod.make_body(n_links=5, damping=lambda s: 1e-6 * (1 + s))
    np.testing.assert_allclose(body.delta, 1e-6 * (1 + body.s_joints))
    assert np.all(bodymod.make_body(n_links=5, damping=0.0).delta == 0)


@pytest.mark.parametrize("kwargs,match", [
    (dict(taper=1.0), r"taper = 1\.0"), (dict(n_links=1), "n_links = 1"),
    (dict(radius=-0.01), r"radius = -0\.01"), (dict(youngs_modulus=0.0), "youngs_modulus = 0"),
    (dict(damping_coefficient=-1.0), r"damping_coefficient = -1\.0")])
def test_bad_geometry_is_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        bodymod.make_body(**kwargs)


# --- tabulated profiles and the named bodies (issue 22, item 2) ---------------------------------

def test_a_linear_profile_is_the_papers_tapered_rod():
    # profile_body on the two end values of the paper's taper gives make_body's rod, to round-off
    for circular in (True, False):
        rod = bodymod.make_body(taper=0.6, n_links=20, circular=circular)
        b = 0.01 * np.array([1.0, 0.4])
        a = b if circular else np.full(2, 0.01)
        tab = bodymod.profile_body([0.0, 1.0], b, half_height=a, length=0.2, n_links=20)
        for field in ("mass", "inertia", "EI", "delta", "a_nodes", "b_nodes", "b_joints"):
            np.testing.assert_allclose(getattr(tab, field), getattr(rod, field), rtol=1e-13, err_msg=field)
        np.testing.assert_array_equal(tab.depth_nodes, tab.a_nodes)     # no fin: the water sees the height
        np.testing.assert_array_equal(rod.depth_nodes, rod.a_nodes)


def _integrate(f, n=200_001):
    x = np.linspace(0.0, 1.0, n)
    y = f(x)
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


@pytest.mark.parametrize("name,column", [("american-eel", "eel"), ("sea-lamprey-ammocoete", "ammocoete")])
def test_a_named_body_has_the_published_width_and_converges_to_its_mass(name, column):
    from anguilla.common import published
    widths = published.body_widths()
    L = 0.2
    body = bodymod.named_body(name, length=L, n_links=40)
    # the half-width at the link midpoints is half the published width, interpolated
    np.testing.assert_allclose(body.b_nodes, 0.5 * L * np.interp(body.s_nodes / L, widths["s"], widths[column]),
                               rtol=1e-14)
    assert "fishmechr" in body.source and "not measured" in body.source and body.name == name
    # mass: rho pi a b integrated along the body, by fine quadrature of the tabulated profile;
    # the midpoint sum converges to it (not at a clean order: the profile's kinks fall between midpoints)
    exact = 1e3 * np.pi * L * _integrate(lambda x: (0.5 * L * np.interp(x, widths["s"], widths[column])) ** 2)
    errors = [abs(bodymod.named_body(name, n_links=n).total_mass - exact) / exact for n in (40, 80, 160)]
    assert errors[0] < 1e-3 and errors[0] > errors[1] > errors[2], errors  # measured 5.7e-4 (eel), 5.6e-5
    # a taller section: mass and stiffness grow with the height, the drag radius too
    tall = bodymod.named_body(name, height_ratio=2.0)
    np.testing.assert_allclose(tall.mass, 2 * body.mass, rtol=1e-13)
    np.testing.assert_allclose(tall.EI, 2 * body.EI, rtol=1e-13)
    np.testing.assert_allclose(tall.a_nodes, 2 * tall.b_nodes, rtol=1e-13)


def test_the_median_fin_adds_depth_for_the_water_only():
    from anguilla.fluids import reactive
    L, fin = 0.2, 0.03
    bare = bodymod.named_body("american-eel", n_links=40)
    finned = bodymod.named_body("american-eel", n_links=40, fin_depth=fin, fin_start=0.5)
    behind = (finned.s_nodes >= 0.5 * L) & (fin * L > finned.a_nodes)
    np.testing.assert_allclose(finned.depth_nodes[behind], bodymod.finned_depth(finned.a_nodes[behind], finned.b_nodes[behind],
                                                                              fin * L), rtol=1e-14)
    np.testing.assert_allclose(finned.depth_nodes[~behind], finned.a_nodes[~behind], rtol=1e-14)
    assert np.all(finned.depth_nodes[behind] > finned.a_nodes[behind]) and behind.sum() == 20
    for field in ("mass", "inertia", "EI", "a_nodes", "b_nodes"):
        np.testing.assert_allclose(getattr(finned, field), getattr(bare, field), rtol=1e-13, err_msg=field)
    # the reactive model's added mass is that of the depth: at the thin tail link nearly the fin's, rho pi (fin L)^2
    links = reactive.LinkModel.for_body(finned)
    assert links.mass_per_length[-1] == pytest.approx(1e3 * np.pi * finned.depth_nodes[-1] ** 2, rel=1e-13)
    assert links.mass_per_length[-1] == pytest.approx(1e3 * np.pi * (fin * L) ** 2, rel=5e-3)  # measured 0.3 %
    # the bare eel's width tapers to a point: its tail link's added mass is small beside the fin's
    assert reactive.LinkModel.for_body(bare).mass_per_length[-1] < 0.05 * links.mass_per_length[-1]


def test_profile_and_named_bodies_refuse_bad_input_by_name():
    with pytest.raises(ValueError, match=r"name = 'trout' is not a named body"):
        bodymod.named_body("trout")
    with pytest.raises(ValueError, match=r"height_ratio = 0\.0 is out of range"):
        bodymod.named_body("american-eel", height_ratio=0.0)
    with pytest.raises(ValueError, match=r"fin_depth = 0\.5 is out of range"):
        bodymod.named_body("american-eel", fin_depth=0.5)
    with pytest.raises(ValueError, match=r"fin_start = 1\.0 is out of range"):
        bodymod.named_body("american-eel", fin_start=1.0)
    with pytest.raises(ValueError, match=r"s must increase strictly from 0"):
        bodymod.profile_body([0.0, 0.5], [0.01, 0.01], length=0.2)
    with pytest.raises(ValueError, match=r"half_height must have one value per point of s"):
        bodymod.profile_body([0.0, 1.0], [0.01, 0.01], half_height=[0.01], length=0.2)
    with pytest.raises(ValueError, match=r"half_width is zero at s = "):
        bodymod.profile_body([0.0, 0.5, 1.0], [0.01, 0.0, 0.01], length=0.2, n_links=4)
    with pytest.raises(ValueError, match=r"half_width = .* is out of range|half_width.*-0\.01"):
        bodymod.profile_body([0.0, 1.0], [0.01, -0.01], length=0.2)
    with pytest.raises(ValueError, match=r"depth\[1\] = 0\.001 m is below the section's half-height 0\.01 m there \(s = 1 l\)"):
        bodymod.profile_body([0.0, 1.0], [0.01, 0.01], depth=[0.01, 0.001], length=0.2)
    deeper = bodymod.profile_body([0.0, 1.0], [0.01, 0.01], depth=[0.01, 0.02], length=0.2, n_links=4)
    assert np.all(deeper.depth_nodes >= deeper.a_nodes)  # a fin's depth is accepted


def test_simulate_takes_a_body_and_refuses_what_it_would_ignore():
    import anguilla
    eel = bodymod.named_body("american-eel", n_links=12)
    with pytest.raises(ValueError, match=r"radius = 0\.02 would be ignored with body = 'american-eel'"):
        anguilla.simulate(body=eel, radius=0.02, t_end=0.6)
    with pytest.raises(ValueError, match=r"n_links = 20, taper = 0\.3 would be ignored"):
        anguilla.simulate(body=eel, n_links=20, taper=0.3, t_end=0.6)
    with pytest.raises(ValueError, match=r"body = 'eel' must be an anguilla.rod.body.Body"):
        anguilla.simulate(body="eel", t_end=0.6)
    with pytest.raises(ValueError, match=r"'constant-activation' is defined for the paper's linearly tapered rod"):
        anguilla.simulate(body=eel, activation="constant-activation", t_end=0.6)
    with pytest.raises(ValueError, match=r"radius = array\(\[0\.01, 0\.01\]\) would be ignored"):
        anguilla.simulate(body=eel, radius=np.array([0.01, 0.01]), t_end=0.6)
    # the body's own values are not a conflict; the record names the body, not the default rod
    res = anguilla.simulate(body=eel, t_end=0.6, amplitude=0.01, length=0.2, n_links=12)
    assert res.body is eel and res.parameters["body"]["name"] == "american-eel"
    assert res.parameters["body"]["n_links"] == 12
    assert not {"radius", "length", "n_links", "taper"} & set(res.parameters)


def test_the_finned_sections_added_mass_has_its_exact_limits():
    a = np.array([0.004, 0.004, 0.004, 0.002])
    b = np.array([0.004, 0.002, 0.008, 0.004])
    # no fin (d = a): the ellipse's own added mass for sideways motion, rho pi a^2
    np.testing.assert_allclose(bodymod.finned_depth(a, b, a), a, rtol=1e-12)
    # a round body with fins: Bryson's rho pi (d^2 - a^2 + a^4 / d^2)
    d = np.array([0.005, 0.006, 0.01, 0.04])
    r = np.full(4, 0.004)
    np.testing.assert_allclose(bodymod.finned_depth(r, r, d) ** 2, d**2 - r**2 + r**4 / d**2, rtol=1e-12)
    # a flat plate (b -> 0) with coplanar fins is a plate of half-height d: rho pi d^2
    np.testing.assert_allclose(bodymod.finned_depth(a, 1e-12 * a, d), d, rtol=1e-9)
    # far beyond the body the fin alone counts; in between, less than rho pi d^2 and more than the body's
    np.testing.assert_allclose(bodymod.finned_depth(a, b, 1e3 * a), 1e3 * a, rtol=1e-5)
    mid = bodymod.finned_depth(a, b, 1.5 * a)
    assert np.all(mid < 1.5 * a) and np.all(mid > a)


def test_the_juvenile_lamprey_has_the_published_mass_for_its_length_and_the_ammocoete_shape():
    from anguilla.common import published
    data = bodymod.juvenile_lamprey_data()
    assert data["length"] == 0.14 and data["condition_factor"] == (1.45, 1.50)
    assert data["modulus_range"] == (0.4e6, 0.8e6)  # a tenth of the hagfish notochord's 4-8 MPa
    for n in (20, 40, 80):
        body = bodymod.named_body("juvenile-sea-lamprey", n_links=n)
        # CF = 10^6 m[g] / L[mm]^3 is numerically mass / l^3 in kg and m: 1.475 x 0.14^3 = 4.05 g at any N
        assert body.total_mass == pytest.approx(1.475 * 0.14**3, rel=1e-12)
        assert body.length == 0.14 and body.youngs_modulus == pytest.approx(np.sqrt(0.4e6 * 0.8e6), rel=1e-15)
    # the shape of the ammocoete's width profile, scaled: the same ratios along the body
    widths = published.body_widths()
    shape = np.interp(body.s_nodes / 0.14, widths["s"], widths["ammocoete"])
    ratio = body.b_nodes / shape
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-12)
    assert 2 * body.b_nodes.max() / 0.14 == pytest.approx(0.054, abs=0.001)  # the widest, 5.4 % of the length
    # the mass follows the condition factor, at any height ratio (the width rescaled to it)
    heavy = bodymod.named_body("juvenile-sea-lamprey", n_links=80, condition_factor=1.5, height_ratio=1.5)
    assert heavy.total_mass == pytest.approx(1.5 * 0.14**3, rel=1e-12)
    assert "Holmes & Youson" in body.source and "Long et al. 2002" in body.source
    # the other bodies keep their published scale and the paper's defaults
    eel = bodymod.named_body("american-eel")
    assert eel.length == 0.2 and eel.youngs_modulus == 0.7e6
    with pytest.raises(ValueError, match=r"condition_factor = 1\.5 applies only to 'juvenile-sea-lamprey'"):
        bodymod.named_body("american-eel", condition_factor=1.5)
    with pytest.raises(ValueError, match=r"condition_factor = 5\.0 is out of range"):
        bodymod.named_body("juvenile-sea-lamprey", condition_factor=5.0)


def test_a_constant_loss_tangent_makes_damping_proportional_to_stiffness():
    # delta = tan(phi) EI / (2 pi f): the damping moment delta kappa_t of a bending kappa0 sin(2 pi f t)
    # has amplitude tan(phi) times the elastic moment's EI kappa0, at every joint of a tapered body
    body = bodymod.make_body(taper=0.6, n_links=30)
    lossy = bodymod.with_loss_tangent(body, 1 / 7, 2.0)
    np.testing.assert_allclose(lossy.delta * 2 * np.pi * 2.0 / lossy.EI, 1 / 7, rtol=1e-14)
    for field in ("mass", "inertia", "EI", "a_nodes", "b_nodes"):
        np.testing.assert_array_equal(getattr(lossy, field), getattr(body, field))
    assert "loss tangent" in lossy.source
    # against the paper's reading delta = 2 b^2 delta_bar, which falls like b^2 toward a tapered tail,
    # this one falls like EI ~ b^4
    assert (lossy.delta[-1] / lossy.delta[0]) == pytest.approx((body.b_joints[-1] / body.b_joints[0]) ** 4, rel=1e-12)
    with pytest.raises(ValueError, match=r"loss_tangent = -0\.1 is out of range"):
        bodymod.with_loss_tangent(body, -0.1, 2.0)
    with pytest.raises(ValueError, match=r"frequency = 0\.0 is out of range"):
        bodymod.with_loss_tangent(body, 0.1, 0.0)
    with pytest.raises(ValueError, match=r"body = 'rod' must be an anguilla.rod.body.Body"):
        bodymod.with_loss_tangent("rod", 0.1, 2.0)
