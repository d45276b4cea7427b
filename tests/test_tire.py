"""Tyres: .tir reader, Magic Formula properties, linear/quadratic tyres, size scaling."""

from __future__ import annotations

import math

import numpy as np
import pytest

import evbench
from evbench.components.tire import (
    SHIPPED,
    default_tire,
    linear_tire,
    load_tire,
    parse_tir_text,
    quadratic_tire,
)
from evbench.core.errors import InputError
from evbench.data.registry import data_path


@pytest.fixture(scope="module")
def tyres():
    return {n: load_tire(n) for n in SHIPPED}


def _text(name="pac2002_185_80R14"):
    return data_path(f"tires/{name}.tir").read_text()


def test_shipped_tyres_load_and_evaluate(tyres):
    for n, t in tyres.items():
        assert t.version == "MF5.2"
        f = t.forces(4000.0, 0.0, 0.05)
        assert f.fy_n < -1000.0, n  # ISO: positive slip angle -> negative lateral force
        assert t.forces(4000.0, 0.1, 0.0).fx_n > 1000.0  # driving slip -> positive Fx
        assert f.mz_nm > 0.0  # aligning moment
    assert evbench.load_tire("pac2002_185_80R14").name == "pac2002_185_80R14"


def test_pure_slip_file_records_generic_combined_coefficients(tyres):
    t = tyres["pac2002_245_40R18_pure_slip"]
    assert "RBX1" in t.defaulted and "generic" in t.defaulted["RBX1"]
    assert "RBX1" not in tyres["pac2002_185_80R14"].defaulted


def test_forces_broadcast_scalars_and_arrays(tyres):
    t = tyres["pac2002_185_80R14"]
    a = np.linspace(-0.2, 0.2, 7)
    f = t.forces(4000.0, 0.0, a)
    assert np.shape(f.fy_n) == (7,)
    f2 = t.forces(np.full((2, 7), 4000.0), 0.0, a)
    assert np.shape(f2.fx_n) == (2, 7)
    assert isinstance(t.forces(4000.0, 0.0, 0.01).fy_n, float)
    np.testing.assert_allclose(f2.fy_n[1], f.fy_n)


def test_fy_odd_for_symmetric_tyre(tyres):
    for t in tyres.values():
        s = t.symmetric()
        a = np.linspace(0.001, 0.3, 40)
        for fz in (2000.0, 4000.0, 6000.0):
            pos = s.forces(fz, 0.0, a)
            neg = s.forces(fz, 0.0, -a)
            np.testing.assert_allclose(neg.fy_n, -pos.fy_n, rtol=1e-12, atol=1e-9)
            np.testing.assert_allclose(neg.mz_nm, -pos.mz_nm, rtol=1e-12, atol=1e-9)
        # the original tyre is not symmetric (ply-steer/conicity shifts): the test can fail
        assert abs(t.forces(4000.0, 0.0, 0.05).fy_n + t.forces(4000.0, 0.0, -0.05).fy_n) > 1.0


def test_cornering_stiffness_is_bcd_at_nominal_load(tyres):
    for t in tyres.values():
        s = t.symmetric()
        c = s.coefficients
        fz0 = c.FNOMIN * c.LFZO
        h = 1e-6
        numeric = -(s.forces(fz0, 0.0, h).fy_n - s.forces(fz0, 0.0, -h).fy_n) / (2 * h)
        closed = -c.PKY1 * fz0 * math.sin(2 * math.atan(1.0 / c.PKY2)) * c.LKY  # B*C*D
        assert numeric == pytest.approx(closed, rel=1e-4)
        assert s.cornering_stiffness_n_per_rad(fz0) == pytest.approx(closed, rel=1e-12)


def test_mirror_is_reflection(tyres):
    t = tyres["pac2002_185_80R14"]
    a, g = 0.04, 0.02
    m = t.forces(4000.0, 0.05, a, g, mirror=True)
    o = t.forces(4000.0, 0.05, -a, -g)
    assert m.fy_n == pytest.approx(-o.fy_n)
    assert m.mz_nm == pytest.approx(-o.mz_nm)
    assert m.fx_n == pytest.approx(o.fx_n)


def test_combined_slip_reduces_both_forces(tyres):
    t = tyres["pac2002_185_80R14"]
    assert abs(t.forces(4000.0, 0.1, 0.08).fy_n) < 0.9 * abs(t.forces(4000.0, 0.0, 0.08).fy_n)
    assert abs(t.forces(4000.0, 0.1, 0.08).fx_n) < 0.9 * abs(t.forces(4000.0, 0.1, 0.0).fx_n)


def test_friction_and_relaxation_plausible(tyres):
    for t in tyres.values():
        mux, muy = t.peak_friction(t.nominal_load_n)
        assert 0.8 < mux < 1.4 and 0.8 < muy < 1.3
        s_k, s_a = t.relaxation_lengths_m(t.nominal_load_n)
        assert 0.05 < s_a < 1.5 and 0.05 < s_k < 1.5


def test_missing_coefficient_names_key():
    text = "\n".join(line for line in _text().splitlines() if not line.startswith("PKY1 "))
    with pytest.raises(InputError, match="PKY1") as exc:
        parse_tir_text(text, source="x.tir")
    assert "x.tir" in str(exc.value) and "line" in str(exc.value)


def test_bad_value_names_key_and_line():
    lines = _text().splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith("PDY1 "))
    lines[i] = "PDY1                     = abc"
    with pytest.raises(InputError, match=rf"line {i + 1}.*PDY1"):
        parse_tir_text("\n".join(lines), source="bad.tir")


def test_partial_group_is_an_error():
    text = "\n".join(line for line in _text().splitlines() if not line.startswith("RCX1 "))
    with pytest.raises(InputError, match="RCX1"):
        parse_tir_text(text)


def test_unsupported_fittyp_and_units():
    with pytest.raises(InputError, match="FITTYP"):
        parse_tir_text(_text().replace("[MODEL]", "[MODEL]\nFITTYP = 99"))
    with pytest.raises(InputError, match="LENGTH"):
        parse_tir_text(_text().replace("LENGTH                   ='meter'", "LENGTH ='mm'"))


def test_mf61_pressure_terms():
    base = _text().replace("[MODEL]", "[MODEL]\nFITTYP = 61")
    with pytest.raises(InputError, match="PKY4|NOMPRES"):
        parse_tir_text(base)
    extra = "\n[OPERATING_CONDITIONS]\nNOMPRES = 200000\nINFLPRES = {p}\n[LATERAL_COEFFICIENTS]\nPKY4 = 2\nPPY1 = 0.5\n"
    t_nom = parse_tir_text(base + extra.format(p=200000))
    t_hi = parse_tir_text(base + extra.format(p=240000))
    assert t_nom.version == "MF6.1"
    from evbench.components.tire import MagicFormulaTire

    k_nom = MagicFormulaTire.from_tir(t_nom).cornering_stiffness_n_per_rad(3800.0)
    k_hi = MagicFormulaTire.from_tir(t_hi).cornering_stiffness_n_per_rad(3800.0)
    assert k_hi / k_nom == pytest.approx(1.0 + 0.5 * 0.2, rel=1e-9)  # (1 + PPY1 dpi)


def test_size_scaling():
    t = default_tire("235/45 R18")
    assert t.unloaded_radius_m == pytest.approx(0.5 * 18 * 0.0254 + 0.235 * 0.45)
    base = load_tire("pac2002_245_40R18_pure_slip")
    assert t.coefficients.FNOMIN < base.coefficients.FNOMIN  # narrower, similar diameter
    big = default_tire("275/40 R21")
    assert big.coefficients.FNOMIN > base.coefficients.FNOMIN
    with pytest.raises(InputError):
        default_tire("not a size")


def test_linear_and_quadratic_tyres():
    lin = linear_tire(15.0)
    assert lin.forces(4000.0, 0.0, 0.01).fy_n == pytest.approx(-15.0 * 4000.0 * 0.01)
    q = quadratic_tire()
    fz, a = 4000.0, 0.01
    expected = -(-1.8e-5 * fz + 9.3e-4 * fz**2) * a  # seed 003 eq. 5 (ISO sign)
    assert q.forces(fz, 0.0, a).fy_n == pytest.approx(max(expected, -fz))
    assert q.forces(fz, 0.0, 0.5).fy_n == pytest.approx(-fz)  # limited to mu Fz
    with pytest.raises(InputError):
        load_tire("/no/such/file.tir")


def test_indices_match_names():
    from evbench.components.tire import indices
    from evbench.components.tire.coefficients import NAMES

    assert indices.N == len(NAMES)
    assert all(getattr(indices, n) == i for i, n in enumerate(NAMES))


def _ulp_err(got, ref):
    return abs(got - ref) / max(abs(ref), 1e-300)


def test_fast_atan_sincos_match_math_over_the_real_line():
    from numba import njit

    from evbench.components.tire.magic_formula import fast_atan, fast_sincos

    rng = np.random.default_rng(1)
    mags = np.concatenate([10.0 ** rng.uniform(-300, 300, 4000), rng.uniform(0, 4, 4000), np.arange(17) / 16,
                           np.arange(17) / 16 + 1e-12, 16.0 / np.arange(1, 17), [0.0, 5e-324, 1e16, 1e17, 2e17]])  # fmt: skip
    xs = np.concatenate([mags, -mags])
    for x in xs:
        assert abs(fast_atan(x) - math.atan(x)) <= 2.3e-16 * max(abs(math.atan(x)), 1e-300) + 1e-320, x
    assert math.isnan(fast_atan(math.nan))
    assert fast_atan(math.inf) == math.pi / 2 and fast_atan(-math.inf) == -math.pi / 2
    # sin/cos: reduction range (|x| <= 1e5), near multiples of pi/2, and the libm fallback beyond
    ys = np.concatenate([rng.uniform(-4, 4, 4000), rng.uniform(-1e5, 1e5, 4000), np.arange(-40, 41) * (math.pi / 2),
                         10.0 ** rng.uniform(-300, 0, 500), [2e5, -3e7, 1e300, 0.0]])  # fmt: skip
    for y in ys:
        s, c = fast_sincos(y)
        assert abs(s - math.sin(y)) <= 3.4e-16 and abs(c - math.cos(y)) <= 3.4e-16, y
        if abs(y) < 0.5:
            assert _ulp_err(s, math.sin(y)) <= 2.3e-16, y
    s, c = fast_sincos(math.inf)
    assert math.isnan(s) and math.isnan(c)

    # inlined into fastmath callers (as in the vehicle loops) they keep their accuracy (no reassociation)
    @njit(fastmath=True)
    def inside(v):
        out = np.empty((v.size, 3))
        for i in range(v.size):
            out[i, 0] = fast_atan(v[i])
            out[i, 1], out[i, 2] = fast_sincos(v[i])
        return out

    v = np.concatenate([rng.uniform(-1e5, 1e5, 2000), rng.uniform(-3, 3, 2000)])
    out = inside(v)
    np.testing.assert_allclose(out[:, 0], np.arctan(v), rtol=2.3e-16, atol=0)
    np.testing.assert_allclose(out[:, 1], np.sin(v), rtol=0, atol=3.4e-16)
    np.testing.assert_allclose(out[:, 2], np.cos(v), rtol=0, atol=3.4e-16)


def _mf61_tire():
    base = _text().replace("[MODEL]", "[MODEL]\nFITTYP = 61")
    extra = ("\n[OPERATING_CONDITIONS]\nNOMPRES = 200000\nINFLPRES = 230000\n[LATERAL_COEFFICIENTS]\nPKY4 = 2\n"
             "PPY1 = 0.5\nPKY6 = -0.9\nPKY7 = -0.2\nPVY3 = -0.3\nPKY5 = 0.1\n")  # fmt: skip
    from evbench.components.tire import MagicFormulaTire

    return MagicFormulaTire.from_tir(parse_tir_text(base + extra))


def test_fast_mf_equals_reference(tyres):
    """The vehicle loops' MF kernel (mf_forces_fast, via tire_forces) equals the reference mf_forces."""
    from evbench.components.tire import MAGIC_FORMULA, tire_forces
    from evbench.components.tire.kernel import placeholder_params
    from evbench.components.tire.magic_formula import mf_forces, mf_forces_fast

    _c, s_dummy = placeholder_params()
    cases = [*tyres.values(), _mf61_tire(), tyres["pac2002_185_80R14"].scaled_to_size("235/45 R18")]
    n = 0
    for t in cases:
        c = t.array
        fz0 = t.nominal_load_n
        r0 = t.unloaded_radius_m
        for fz in (-10.0, 0.0, 50.0, 0.3 * fz0, fz0, 1.7 * fz0, 5.0 * fz0):
            for kappa in (-0.8, -0.1, -0.01, 0.0, 0.003, 0.05, 0.3, 2.0):
                for alpha in (-1.0, -0.2, -0.03, 0.0, 0.001, 0.08, 0.4, 2.0):
                    for gamma in (-0.1, 0.0, 0.03):
                        for mirror in (False, True):
                            ref = mf_forces(c, fz, kappa, alpha, gamma, 20.0, mirror, True)
                            fast = mf_forces_fast(c, fz, kappa, alpha, gamma, mirror, True)
                            via = tire_forces(MAGIC_FORMULA, c, s_dummy, fz, kappa, alpha, gamma, 20.0, mirror, True)
                            scale = max(fz, 1.0)
                            for j, a_tol in ((0, 1e-9 * scale), (1, 1e-9 * scale), (2, 1e-9 * scale * r0)):
                                assert abs(fast[j] - ref[j]) <= max(1e-9 * abs(ref[j]), a_tol), (t.name, fz, kappa,
                                                                                                  alpha, gamma, j)  # fmt: skip
                                assert via[j] == fast[j]
                            nomz = mf_forces_fast(c, fz, kappa, alpha, gamma, mirror, False)
                            assert nomz[2] == 0.0 and nomz[0] == fast[0] and nomz[1] == fast[1]
                            n += 1
    assert n == 4 * 7 * 8 * 8 * 3 * 2
