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
from evbench.data.registry import data_path
from evbench.errors import InputError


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
