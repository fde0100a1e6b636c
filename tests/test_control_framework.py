"""The unified framework: one law for four controllers, the SISO chain relations, a non-airship system."""

import numpy as np
import pytest

from airshipsim.control.framework import Gains, SwitchingLaw, law_gains, lyapunov_function, unified_acceleration
from airshipsim.control.siso import SISOChain
from airshipsim.examples.marine_vessel import run as run_vessel


def test_variants_differ_in_exactly_the_terms_of_table_1():
    gains = Gains.paper_defaults()
    bs, smc, bsmc, bsmc1 = (law_gains(gains, v) for v in ("bs", "smc", "bsmc", "bsmc1"))
    assert bs.switching == SwitchingLaw.NONE and bsmc.switching == smc.switching == SwitchingLaw.SAT
    np.testing.assert_array_equal(bs.Lambda1, bsmc.Lambda1)
    assert not smc.Lambda1.any() and not bsmc1.Lambda1.any()
    np.testing.assert_array_equal(bsmc1.C, gains.K1)
    assert not bsmc.C.any()
    with pytest.raises(ValueError, match="unknown controller"):
        law_gains(gains, "pid")


def test_table_2_gains_bs_p_and_d_and_the_smc_difference():
    """For a unit error the law gives -(Lambda1 + Lambda2 K1) (P) and -(K1 + Lambda2) (D)."""
    gains = Gains.paper_defaults()
    z0, z1 = np.zeros(7), np.ones(7)
    for variant, P_gain in (("bs", gains.Lambda1 + gains.Lambda2 * gains.K1), ("smc", gains.Lambda2 * gains.K1)):
        G = law_gains(gains, variant)
        p, d = np.empty(7), np.empty(7)
        unified_acceleration(G, z1, z0, G.K1 * z1, z0, p)  # sigma = z2 = K1 z1
        unified_acceleration(G, z0, z1, z1, z0, d)
        np.testing.assert_allclose(-p - (0 if variant == "bs" else G.Lambda_s * (G.K1 / (G.K1 + G.epsilon))), P_gain)
        if variant == "bs":
            np.testing.assert_allclose(-d, gains.K1 + gains.Lambda2)


def test_variable_gain_is_max_lambda1_z1_plus_rho0():
    gains = Gains.paper_defaults(variable_gain=True, rho0=0.05, switching=SwitchingLaw.SIGN)
    G = law_gains(gains, "bsmc")
    z1 = np.array([3.0, -1.0, 0.0, 0.5, 0.0, 0.0, 0.0])
    out = np.empty(7)
    sigma = np.array([1.0, 1, 1, 1, 1, 1, 1])
    unified_acceleration(G, z1, np.zeros(7), sigma, np.zeros(7), out)
    rho = max(abs(gains.Lambda1 * z1)) + 0.05
    np.testing.assert_allclose(out, -G.Lambda1 * z1 - G.Lambda2 * sigma - rho)


def test_lyapunov_function_follows_table_1():
    gains = Gains.paper_defaults()
    z1, z1d, z2, z2d = (np.full(7, v) for v in (1.0, 2.0, 3.0, 4.0))
    V, Vd = lyapunov_function(law_gains(gains, "smc"), z1, z1d, z2, z2d)
    assert (V, Vd) == (pytest.approx(0.5 * 9 * 7), pytest.approx(12 * 7))
    V, Vd = lyapunov_function(law_gains(gains, "bsmc"), z1, z1d, z2, z2d)
    assert V == pytest.approx(0.5 * gains.Lambda1.sum() + 0.5 * 63)
    assert Vd == pytest.approx(2 * gains.Lambda1.sum() + 84)


def _chain(n, variant, **kw):
    k = np.arange(1.0, n + 1)
    lam = np.full(n - 1, 1.5)
    return SISOChain(n, k, lam, f=lambda x: -np.sin(x[0]) + 0.1 * x[-1], g=lambda x: 1.0 + 0.2 * np.cos(x[0]),
                     variant=variant, **kw)


def test_siso_surfaces_are_combinations_of_z1_and_its_derivatives():
    """n = 2: sigma = z1' + k1 z1; n = 3: sigma = z1'' + (k1 + k2) z1' + (lambda + k1 k2) z1."""
    for n in (2, 3):
        chain = _chain(n, "bs")
        t, x, z, _ = chain.simulate([1.0] + [0.0] * (n - 1), 2.0, dt=1e-3)
        z1 = z[:, 0]
        d1 = np.gradient(z1, t)
        if n == 2:
            predicted = d1 + chain.k[0] * z1
        else:
            predicted = np.gradient(d1, t) + (chain.k[0] + chain.k[1]) * d1 + (chain.lam[0] + chain.k[0] * chain.k[1]) * z1
        np.testing.assert_allclose(predicted[5:-5], z[5:-5, -1], atol=5e-4)


def test_siso_bs_follows_property_1():
    """BS: V = 1/2 sum lambda-weighted z_i^2 decreases as -sum k_i z_i^2 (cross terms cancel)."""
    chain = _chain(3, "bs")
    t, x, z, _ = chain.simulate([1.0, -0.5, 0.3], 5.0, dt=1e-3)
    w = np.array([chain.lam[0] * chain.lam[1], chain.lam[1], 1.0])  # weights making the cross terms cancel
    V = 0.5 * (w * z**2).sum(axis=1)
    V_dot = np.gradient(V, t)
    expected = -(w * chain.k * z**2).sum(axis=1)
    np.testing.assert_allclose(V_dot[5:-5], expected[5:-5], rtol=5e-3, atol=1e-3)  # held input, 1 ms steps


def _reaching(sigma, t, band):
    """``sigma sigma_dot`` while off the surface, and the time from which the surface is held."""
    outside = np.nonzero(np.abs(sigma) > band)[0]
    s_dot = np.gradient(sigma, t)
    return (sigma * s_dot)[outside[1:]], outside[-1] + 1


def test_siso_bsmc2_dual_behaviour_and_the_critical_gain():
    """With a fixed rho the surface repels while rho < rho_crit = lambda_{n-1} |z_{n-1}| (sigma
    sigma_dot > 0 at times: backstepping-like), and is held once rho_crit drops below rho.
    With rho(t) = rho_crit(t) + rho0, sigma sigma_dot < 0 all the way to the surface."""
    fixed = _chain(2, "bsmc2", rho=0.3)
    t, x, z, sigma = fixed.simulate([3.0, 0.0], 12.0, dt=1e-3)
    band = 5 * fixed.rho * 1e-3
    s_sdot, held_from = _reaching(sigma, t, band)
    assert s_sdot.max() > 0  # the surface is not attractive while the gain is sub-critical
    assert fixed.critical_gain(z[0]) > fixed.rho
    assert fixed.critical_gain(z[held_from]) <= fixed.rho * 1.05  # held once rho_crit < rho
    variable = _chain(2, "bsmc2", variable_gain=True, rho0=0.3)
    t2, _, z2, sigma2 = variable.simulate([3.0, 0.0], 12.0, dt=1e-3)
    rho_max = variable.critical_gain(z2[0]) + variable.rho0
    s_sdot2, _ = _reaching(sigma2, t2, 5 * rho_max * 1e-3)  # chattering band of the larger gain
    assert s_sdot2.max() < 0


def test_siso_bsmc1_surface_is_always_attractive():
    chain = _chain(3, "bsmc1", rho=0.2, c=np.array([2.0, 3.0]))
    t, x, z, sigma = chain.simulate([1.0, 0.0, 0.0], 6.0, dt=1e-3)
    s_sdot, _ = _reaching(sigma, t, 1e-3)
    assert s_sdot.max() < 0
    assert np.abs(z[-1]).max() < 0.05


@pytest.mark.parametrize("variant", ["bs", "smc", "bsmc", "bsmc1"])
def test_framework_on_a_marine_vessel(variant):
    t, errors = run_vessel(variant, t_end=60.0)
    assert np.abs(errors[0]).max() == pytest.approx(2.0)
    assert np.abs(errors[-1]).max() < 1e-4
