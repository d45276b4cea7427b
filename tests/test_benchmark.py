"""Benchmark scoring (seed 004 §5): eq. 3 deviations, eq. 4 scores, eq. 5 weights, Engineering score."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evbench.core.errors import InputError
from evbench.evaluate.benchmark import (
    Direction,
    VehicleScore,
    adapted_deviation_pct,
    deviation_pct,
    load_definition,
    load_weights,
    run_benchmark,
    score_fleet,
    scores_from_adapted,
    survey_weights,
    votes_weights,
)

DEFN = load_definition()


def _entries(values: dict[str, dict[str, tuple[float, float]]]) -> list[VehicleScore]:
    """Entries from {vehicle: {criterion: (sim, real)}}."""
    out = []
    for vid, crit in values.items():
        e = VehicleScore(id=vid, name=vid, mode="specified")
        for c, (s, r) in crit.items():
            e.sim[c] = s
            e.real[c] = r
        out.append(e)
    return out


FULL = {
    "a": {"acceleration": (5.0, 5.5), "consumption": (16.0, 15.0), "range": (400, 380), "h61_1": (1000, 990),
          "h61_2": (960, 975), "l50_2": (900, 880), "trunk": (450, 420), "charging": (30, 28), "slalom": (65, 66)},
    "b": {"acceleration": (6.0, 5.8), "consumption": (18.0, 19.0), "range": (350, 390), "h61_1": (1010, 1000),
          "h61_2": (950, 940), "l50_2": (880, 900), "trunk": (500, 520), "charging": (25, 30), "slalom": (63, 62)},
    "c": {"acceleration": (7.0, 7.7), "consumption": (15.0, 15.5), "range": (420, 400), "h61_1": (990, 1000),
          "h61_2": (955, 950), "l50_2": (890, 870), "trunk": (380, 400), "charging": (40, 35), "slalom": (60, 61)},
}  # fmt: skip


def test_deviation_eq3_and_sign_convention():
    # eq. 3: positive when the real car realises a lower value than its reference model
    assert deviation_pct(5.5, 5.0) == pytest.approx(10.0)
    assert adapted_deviation_pct(10.0, Direction.LOWER_IS_BETTER) == 10.0  # real car quicker: good
    assert adapted_deviation_pct(10.0, Direction.HIGHER_IS_BETTER) == -10.0  # real car less range: bad


def test_scores_eq4_linear_between_min_and_max():
    s = scores_from_adapted({"a": -10.0, "b": 0.0, "c": 30.0})
    assert s == pytest.approx({"a": 0.0, "b": 25.0, "c": 100.0})
    assert scores_from_adapted({"a": 2.0, "b": 2.0}) == {"a": 50.0, "b": 50.0}


def test_full_fleet_scores_and_engineering_score():
    res = score_fleet(_entries(FULL), DEFN)
    assert not res.skipped
    for c in DEFN.criteria:
        pts = [v.scores[c.name] for v in res.vehicles]
        assert all(0.0 <= p <= 100.0 for p in pts)
        assert min(pts) == pytest.approx(0.0) and max(pts) == pytest.approx(100.0)
    for v in res.vehicles:
        # Engineering score = weighted sum of the reported scores with the reported weights (Table 2)
        assert sum(v.weights_used.values()) == pytest.approx(1.0)
        assert v.weights_used == pytest.approx(res.weights)
        assert v.engineering_score == pytest.approx(sum(w * v.scores[k] for k, w in res.weights.items()))
        # Z score = mean of H61-1 and H61-2, X score = L50-2 (§5.3.2)
        assert v.scores["head_space"] == pytest.approx((v.scores["h61_1"] + v.scores["h61_2"]) / 2)
        assert v.scores["leg_space"] == pytest.approx(v.scores["l50_2"])
    # ranking sorted by Engineering score
    es = [v.engineering_score for v in res.vehicles]
    assert es == sorted(es, reverse=True) and [v.rank for v in res.vehicles] == [1, 2, 3]
    # sign: vehicle a realises 5.5 s vs 5.0 s simulated -> Δ = -9.1 %, worse than b (+3.4 %) and c (-9.1 %)
    a = res.vehicle("a")
    assert a.deviations_pct["acceleration"] == pytest.approx((5.0 - 5.5) / 5.5 * 100)
    assert a.deviations_pct["range"] == pytest.approx((400 - 380) / 380 * 100)
    assert a.adapted_pct["range"] == pytest.approx(-a.deviations_pct["range"])
    # sub-scores: performance over the performance keys only
    perf = {k: w for k, w in res.weights.items() if DEFN.group_of(k) == "performance"}
    assert a.performance_score == pytest.approx(sum(w * a.scores[k] for k, w in perf.items()) / sum(perf.values()))


def test_table2_default_weights():
    table2 = {"acceleration": 9.5, "consumption": 15.5, "range": 19.7, "charging": 17.7, "slalom": 9.7,
              "head_space": 10.2, "leg_space": 6.6, "trunk": 11.0}  # fmt: skip
    total = sum(table2.values())
    assert DEFN.weights == pytest.approx({k: v / total for k, v in table2.items()})


def test_eq5_survey_hand_computed():
    # n = 3 criteria, p = 2 participants: Σ i = 6
    w = survey_weights([["x", "y", "z"], ["y", "x", "z"]])
    # w_x = (1*3 + 1*2) / (2*6) = 5/12, w_y = 5/12, w_z = (2*1) / 12 = 1/6
    assert w == pytest.approx({"x": 5 / 12, "y": 5 / 12, "z": 1 / 6})
    # same from the vote table N_x,i
    assert votes_weights({"x": [1, 1, 0], "y": [1, 1, 0], "z": [0, 0, 2]}) == pytest.approx(w)
    # p = 3, n = 2: [a, b], [a, b], [b, a] -> w_a = (2*2 + 1*1) / (3*3) = 5/9
    assert survey_weights([["a", "b"], ["a", "b"], ["b", "a"]]) == pytest.approx({"a": 5 / 9, "b": 4 / 9})
    with pytest.raises(InputError, match="exactly once"):
        survey_weights([["x", "y", "z"], ["x", "x", "z"]])


def test_weights_files(tmp_path):
    from evbench.data.registry import data_path

    w = load_weights(data_path("benchmark/example_survey.yaml"), DEFN)
    assert sum(w.values()) == pytest.approx(1.0) and set(w) == set(DEFN.weights)
    assert max(w, key=w.get) == "range"  # 3 of 5 participants put range first
    user = tmp_path / "w.yaml"
    user.write_text("weights: {acceleration: 1, consumption: 1, range: 1, charging: 1, slalom: 1, head_space: 1, "
                    "leg_space: 1, trunk: 2}\n")  # fmt: skip
    w = load_weights(user, DEFN)
    assert w["trunk"] == pytest.approx(2 / 9)
    csvf = tmp_path / "s.csv"
    keys = list(DEFN.weights)
    csvf.write_text(",".join(f"rank_{i + 1}" for i in range(len(keys))) + "\n" + ",".join(keys) + "\n")
    w = load_weights(csvf, DEFN)
    n = len(keys)
    assert w[keys[0]] == pytest.approx(n / (n * (n + 1) / 2))
    bad = tmp_path / "bad.yaml"
    bad.write_text("weights: {acceleration: 1, warp_drive: 3}\n")
    with pytest.raises(InputError, match="warp_drive"):
        load_weights(bad, DEFN)
    bad.write_text("weights: {acceleration: -1}\n")
    with pytest.raises(InputError, match=">= 0"):
        load_weights(bad, DEFN)


def test_missing_values_exclude_and_median():
    data = {k: dict(v) for k, v in FULL.items()}
    del data["c"]["range"]  # no real Ecotest value for c
    res = score_fleet(_entries(data), DEFN, missing="exclude")
    c = res.vehicle("c")
    assert "range" not in c.scores and "range" in c.missing
    assert sum(c.weights_used.values()) == pytest.approx(1.0)
    assert c.engineering_score == pytest.approx(sum(w * c.scores[k] for k, w in c.weights_used.items()))
    assert c.weights_used["trunk"] == pytest.approx(res.weights["trunk"] / (1 - res.weights["range"]))
    assert {"criterion": "range", "vehicle": "c"}.items() <= next(s for s in res.skipped if s["vehicle"] == "c").items()
    res_m = score_fleet(_entries(data), DEFN, missing="median")
    cm = res_m.vehicle("c")
    assert cm.imputed == ["range"]
    # median of two adapted deviations = midpoint -> 50 points
    assert cm.scores["range"] == pytest.approx(50.0)
    assert cm.weights_used == pytest.approx(res_m.weights)


def test_criterion_with_fewer_than_two_values_is_skipped():
    data = {k: {c: v for c, v in d.items() if c != "slalom"} for k, d in FULL.items()}
    data["a"]["slalom"] = (65, 66)
    res = score_fleet(_entries(data), DEFN)
    skip = [s for s in res.skipped if s["criterion"] == "slalom" and s["vehicle"] is None]
    assert skip and "eq. 4 needs 2" in skip[0]["reason"]
    assert all("slalom" not in v.scores for v in res.vehicles)
    for v in res.vehicles:
        assert v.engineering_score == pytest.approx(sum(w * v.scores[k] for k, w in v.weights_used.items()))


def test_low_coverage_vehicle_not_ranked():
    data = {k: dict(v) for k, v in FULL.items()}
    data["d"] = {"acceleration": (6.0, 5.0)}  # best acceleration but nothing else known
    res = score_fleet(_entries(data), DEFN)
    d = res.vehicle("d")
    assert d.engineering_score == pytest.approx(100.0) and d.rank is None
    assert res.vehicles[-1].id == "d" and "not ranked" in d.notes[0]


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.integers(-4000, 4000), min_size=3, max_size=8, unique=True),
    st.integers(-8000, 8000),
)
def test_adding_a_vehicle_changes_scores_only_through_min_max(adapted_cents, extra_cents):
    adapted = [a / 100 for a in adapted_cents]  # adapted deviations in %, 0.01 % apart at least
    extra = extra_cents / 100
    fleet = {f"v{i}": a for i, a in enumerate(adapted)}
    before = scores_from_adapted(fleet)
    after = scores_from_adapted(fleet | {"new": extra})
    lo, hi = min(adapted + [extra]), max(adapted + [extra])
    for k, a in fleet.items():
        assert after[k] == pytest.approx(100 * (a - lo) / (hi - lo), abs=1e-9)
    if min(adapted) <= extra <= max(adapted):
        for k in fleet:
            assert after[k] == pytest.approx(before[k], abs=1e-9)
    # the order of the old vehicles never changes
    assert sorted(fleet, key=before.get) == sorted(fleet, key=after.get)


def test_builtin_fleet_end_to_end(fleet):
    res = run_benchmark(fleet.values(), explain=False)
    out = res.to_json()
    json.dumps(out, allow_nan=False)
    assert set(out) >= {"vehicles", "weights", "explanations", "skipped"}
    for v in out["vehicles"]:
        assert {"id", "engineering_score", "scores", "deviations_pct"} <= set(v)
        for k, s in v["scores"].items():
            assert 0.0 <= s <= 100.0, (v["id"], k)
        if v["engineering_score"] is not None:
            assert v["engineering_score"] == pytest.approx(
                sum(w * v["scores"][k] for k, w in v["weights_used"].items())
            )
    scored = {c for v in res.vehicles for c in v.deviations_pct}
    assert {"acceleration", "consumption", "range"} <= scored
    for c in scored:
        pts = [v.scores[c] for v in res.vehicles if c in v.scores]
        assert min(pts) == pytest.approx(0.0) and max(pts) == pytest.approx(100.0)
    # Ecotest range criterion: real range = net energy / real Ecotest consumption
    m3 = res.vehicle("tesla_m3_srp_2021")
    v = fleet["tesla_m3_srp_2021"]
    assert m3.real["range"] == pytest.approx(
        v.battery.net_energy_j / 3.6e6 / v.real.ecotest_consumption_kwh_100km * 100
    )
    # every criterion of the definition is either scored somewhere or listed as skipped
    skipped = {s["criterion"] for s in res.skipped if s["vehicle"] is None}
    assert scored | skipped == {c.name for c in DEFN.criteria}
    assert res.metrics and all(math.isfinite(x) for x in res.metrics.values())


def test_explanations_with_a_reference_model(fleet):
    """A stand-in reference model (heavier, draggier) must show up as ranked contributions."""
    ids = ["tesla_m3_srp_2021", "peugeot_e208_2020", "renault_zoe_r135_ze50_2019"]
    vehicles = [fleet[i] for i in ids]

    def reference(v):
        return v.with_changes({"mass.test_mass_kg": v.mass.test_mass_kg * 1.15,
                               "aero.drag_coefficient": v.aero.drag_coefficient * 1.10})  # fmt: skip

    res = run_benchmark(vehicles, mode="reference", reference_fn=reference)
    assert not res.notes  # reference mode: no "specified" note
    ex = res.explanations["tesla_m3_srp_2021"]
    assert ex["status"] == "ok" and ex["mode"] == "reference"
    cons = ex["criteria"]["consumption"]
    params = [r["parameter"] for r in cons["contributions"]]
    assert set(params) == {"mass", "drag area CdA"}
    # the heavier, draggier reference consumes more: swapping in the real values lowers x_sim -> positive
    assert all(r["contribution_pct"] > 0 for r in cons["contributions"])
    total = sum(r["contribution_pct"] for r in cons["contributions"]) + cons["residual_pct"]
    assert total == pytest.approx(cons["deviation_pct"])
    # the reference simulation is deviated from the specified one by the parameter change
    spec = run_benchmark(vehicles, mode="specified", explain=False)
    assert res.vehicle("tesla_m3_srp_2021").sim["consumption"] > spec.vehicle("tesla_m3_srp_2021").sim["consumption"]
    eb = ex["energy_breakdown_kwh_100km"]
    assert set(eb) == {"wltc_class3b", "ecotest"}
    assert eb["ecotest"]["aero"] > eb["wltc_class3b"]["aero"] > 0


def test_bad_input():
    with pytest.raises(InputError, match="at least 2"):
        run_benchmark([])
    with pytest.raises(InputError, match="missing policy"):
        score_fleet(_entries(FULL), DEFN, missing="guess")
    with pytest.raises(InputError, match="file not found"):
        load_definition("/nonexistent/benchmark.yaml")


def test_user_definition_with_an_extra_criterion(fleet, tmp_path):
    """The criteria list is data: a user criterion (top speed) is simulated, scored and weighted."""
    defn = tmp_path / "bench.yaml"
    defn.write_text(
        "criteria:\n"
        "  - {name: acceleration, metric: accel_0_100_s, real: accel_0_100_s, direction: lower_is_better,"
        " provider: longitudinal}\n"
        "  - {name: vmax, label: top speed, unit: km/h, metric: top_speed_kmh, real: top_speed_kmh,"
        " direction: higher_is_better, group: performance, provider: longitudinal}\n"
        "weights: {acceleration: 1, vmax: 3}\n"
    )
    d = load_definition(defn)
    assert d.weights == pytest.approx({"acceleration": 0.25, "vmax": 0.75})
    ids = ["tesla_m3_srp_2021", "peugeot_e208_2020", "renault_zoe_r135_ze50_2019"]
    res = run_benchmark([fleet[i] for i in ids], d, mode="specified", explain=False)
    assert not res.skipped
    for v in res.vehicles:
        assert set(v.scores) == {"acceleration", "vmax"}
        assert v.engineering_score == pytest.approx(0.25 * v.scores["acceleration"] + 0.75 * v.scores["vmax"])
    bad = tmp_path / "bad.yaml"
    bad.write_text("criteria:\n  - {name: x, metric: m, real: r, direction: sideways}\n")
    with pytest.raises(InputError, match="direction"):
        load_definition(bad)


def _crashing_provider(vehicle, settings):
    raise TypeError("a bug in someone's provider")


def test_crashing_provider_is_reported_not_fatal(fleet, tmp_path, monkeypatch):
    from evbench.evaluate import evaluation

    monkeypatch.setitem(evaluation.PROVIDERS, "crashy", f"{__name__}:_crashing_provider")
    defn = tmp_path / "bench.yaml"
    defn.write_text(
        "criteria:\n"
        "  - {name: acceleration, metric: accel_0_100_s, real: accel_0_100_s, direction: lower_is_better,"
        " provider: longitudinal}\n"
        "  - {name: vmax, metric: top_speed_kmh, real: top_speed_kmh, direction: higher_is_better, provider: crashy}\n"
    )
    ids = ["tesla_m3_srp_2021", "peugeot_e208_2020", "renault_zoe_r135_ze50_2019"]
    res = run_benchmark([fleet[i] for i in ids], load_definition(defn), mode="specified", explain=False)
    v = res.vehicle("tesla_m3_srp_2021")
    assert any("crashy" in n and "TypeError" in n for n in v.notes)
    assert "acceleration" in v.scores  # the other provider's criteria are still scored


def test_seed_table3_comparison():
    from evbench.evaluate.benchmark import BenchmarkResult

    seed = {"tesla_m3_srp_2021": 80.2, "peugeot_e208_2020": 59.4, "jaguar_ipace_ev400_2018": 43.9,
            "audi_etron55_2019": 33.9, "tesla_ms_85d_2015": None}  # fmt: skip

    def result(sign: float) -> BenchmarkResult:
        vs = [VehicleScore(id=i, name=i, mode="reference", engineering_score=50 + sign * (s or 0) / 10, rank=1)
              for i, s in seed.items()]  # fmt: skip
        return BenchmarkResult(vs, DEFN.weights, DEFN, "exclude")

    same = result(+1).seed_comparison
    assert same["n"] == 4  # the Model S is not in Table 3
    assert same["spearman_rho"] == pytest.approx(1.0)
    assert result(-1).seed_comparison["spearman_rho"] == pytest.approx(-1.0)
    assert {r["id"]: r["seed_score"] for r in same["vehicles"]}["audi_etron55_2019"] == 33.9
