"""ISO 2631-1 frequency weightings and evaluation quantities (components/iso2631.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

import evbench
from evbench.components import iso2631 as iso
from evbench.core.errors import InputError

F = np.geomspace(0.1, 100.0, 200)


@pytest.mark.parametrize("name", ["Wk", "Wd", "We", "Wf", "Wc", "Wj"])
def test_filter_chain_matches_the_standards_formula(name):
    assert np.allclose(evbench.iso2631_weighting(name, F), iso.weighting_formula(name, F), rtol=1e-10)


# ISO 2631-1:1997 Table 3 / Table 4 weighting factors (x1000) at selected one-third-octave centres
TABLE = {
    "wk": {1.0: 482, 2.0: 531, 4.0: 967, 6.3: 1054, 8.0: 1036, 12.5: 902, 16.0: 768},
    "wd": {1.0: 1011, 2.0: 890, 4.0: 512, 8.0: 253},
}


@pytest.mark.parametrize("name", sorted(TABLE))
def test_magnitudes_against_tabulated_values(name):
    f = np.array(list(TABLE[name]))
    ref = np.array(list(TABLE[name].values())) / 1000
    assert np.allclose(iso.iso2631_weighting(name, f), ref, rtol=0.01)


def test_digital_filter_matches_analogue_magnitude():
    fs = 1000.0
    f = np.geomspace(0.5, 80.0, 40)
    _, h = signal.sosfreqz(iso.weighting_sos("wk", fs), worN=f, fs=fs)
    assert np.allclose(np.abs(h), iso.iso2631_weighting("wk", f), rtol=0.03)


def test_weighted_rms_of_a_sine():
    fs, f0, a = 1000.0, 6.3, 1.5
    t = np.arange(0, 20, 1 / fs)
    x = a * np.sin(2 * math.pi * f0 * t)
    aw = iso.weight_signal("wk", x, fs)[int(5 * fs) :]
    assert iso.rms(aw) == pytest.approx(a / math.sqrt(2) * iso.iso2631_weighting("wk", f0)[0], rel=0.01)
    assert iso.crest_factor(aw) == pytest.approx(math.sqrt(2), rel=0.01)
    assert iso.mtvv(aw, fs) == pytest.approx(iso.rms(aw), rel=0.02)


def test_vdv_and_running_rms_of_known_signals():
    fs, a, T = 500.0, 2.0, 8.0
    t = np.arange(0, T, 1 / fs)
    x = a * np.sin(2 * math.pi * 5 * t)
    assert iso.vdv(x, fs) == pytest.approx(a * (3 * T / 8) ** 0.25, rel=1e-3)
    shock = np.zeros(int(10 * fs))
    shock[2000:2100] = 3.0  # 0.2 s at 3 m/s^2
    assert iso.mtvv(shock, fs) == pytest.approx(3.0 * math.sqrt(0.2), rel=1e-6)
    assert iso.mtvv(shock, fs) > iso.rms(shock)


def test_comfort_categories_and_bad_names():
    assert iso.comfort_category(0.2) == "not uncomfortable"
    assert iso.comfort_category(0.5) == "a little uncomfortable"
    assert iso.comfort_category(1.2) == "uncomfortable"
    assert iso.comfort_category(3.0) == "extremely uncomfortable"
    with pytest.raises(InputError, match="Wk"):
        iso.iso2631_weighting("Wx", 1.0)
    with pytest.raises(InputError):
        iso.iso2631_weighting("Wk", -1.0)
