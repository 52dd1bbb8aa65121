# evaluate_gcp, igrf and simulate give what `pdrnav evaluate --gcp`, `pdrnav igrf` and
# `pdrnav simulate` give; tools/zupt-baseline.py tracks a simulated walk.
import csv
import json
import subprocess
import sys

import numpy as np
import pytest

import pdrnav
from conftest import CONFIG, LORD, REPO, cli, cli_json


@pytest.mark.parametrize("walk", ["32", "35"])
def test_evaluate_gcp_equals_cli(tmp_path, walk):
    log = LORD / f"SensorConnectData_{walk}.csv.gz"
    gcp = LORD / f"SensorConnectData_{walk}_GCP.csv"
    track_csv = tmp_path / "track.csv"
    cli("run", "--config", CONFIG / "pdr-only.yaml", "--sensor", "lord-3dm-gx5-25", "--input", log, "--output",
        track_csv, "--no-progress")
    expected = cli_json("evaluate", track_csv, "--gcp", gcp)
    # From the same CSV: the very same figures.
    score = pdrnav.evaluate_gcp(track_csv, gcp)
    per = score.pop("per_stride")
    assert score == expected
    assert len(per["error_m"]) == expected["strides"]
    assert per["error_m"].max() == pytest.approx(expected["max_m"])
    # From the in-memory track (not rounded to the CSV's 4 decimals): the same within that.
    r = pdrnav.run(CONFIG / "pdr-only.yaml", log, sensor="lord-3dm-gx5-25")
    for track in (r, r.track):
        s = pdrnav.evaluate_gcp(track, gcp)
        for key in ("mean_m", "max_m", "final_m", "mean_pct", "max_pct", "final_pct", "distance_m"):
            assert s[key] == pytest.approx(expected[key], abs=1e-3), key
        assert s["missed"] == expected["missed"] and s["mirrored"] == expected["mirrored"]


def test_evaluate_gcp_bad_track(tmp_path):
    bad = tmp_path / "track.csv"
    bad.write_text("t,x,y,z,heading_deg\n1,0,0,0,0\n2,1,x,0,0\n")
    with pytest.raises(pdrnav.InputError, match=f"{bad}:3"):
        pdrnav.evaluate_gcp(bad, LORD / "SensorConnectData_32_GCP.csv")


@pytest.mark.parametrize("lat,lon,alt,date", [(-31.9398, 115.9665, 20.0, "2025-08-16"), (48.1, 11.6, 500.0, "2021-03-01"),
                                              (-77.85, 166.67, 0.0, "2026-12-31")])
def test_igrf_equals_cli(lat, lon, alt, date):
    expected = cli_json("igrf", "--lat", lat, "--lon", lon, "--alt-m", alt, "--date", date)
    f = pdrnav.igrf(lat, lon, alt, date)
    assert f["decimal_year"] == expected["decimal_year"]
    assert f["coefficients"] == expected["igrf"]["coefficients"]
    for key, value in expected["igrf"].items():
        if key.endswith("_nT"):
            assert f[key] == pytest.approx(value, abs=0.0051), key
        elif key.endswith("_deg"):
            assert f[key] == pytest.approx(value, abs=0.000051), key
    # A decimal year works as well as a date.
    assert pdrnav.igrf(lat, lon, alt, f["decimal_year"]) == f


def test_igrf_out_of_range():
    with pytest.raises(ValueError):
        pdrnav.igrf(0, 0, 0, 1800.0)
    with pytest.raises(ValueError):
        pdrnav.igrf(0, 0, 0, "2025-02-30")


def test_simulate_equals_cli(tmp_path):
    scenario = CONFIG / "scenarios" / "short.yaml"
    cli("simulate", "--scenario", scenario, "--output", tmp_path, "--seed", 7, "--no-progress")
    sim = pdrnav.simulate(scenario, 7)
    imu = np.loadtxt(tmp_path / "imu.csv", delimiter=",", skiprows=1)
    samples = sim["samples"]
    assert samples.shape == imu.shape
    np.testing.assert_allclose(samples[:, 0], imu[:, 0], rtol=0, atol=5.1e-7)
    np.testing.assert_allclose(samples[:, 1:], imu[:, 1:], rtol=1e-8, atol=1e-12)
    with open(tmp_path / "truth.csv", newline="") as f:
        truth = list(csv.DictReader(f))
    assert len(truth) == len(samples)
    for name in ("x", "y", "z"):
        np.testing.assert_allclose(sim["truth"][name], [float(r[name]) for r in truth], atol=5.1e-7)
    assert list(sim["truth"]["stance"]) == [r["stance"] == "1" for r in truth]
    assert list(sim["truth"]["context"]) == [r["context"] for r in truth]
    with open(tmp_path / "footfalls.csv", newline="") as f:
        footfalls = list(csv.DictReader(f))
    np.testing.assert_allclose(sim["footfalls"]["t"], [float(r["t"]) for r in footfalls], atol=5.1e-7)
    assert sim["meta"] == json.loads((tmp_path / "meta.json").read_text())
    # The simulated walk runs through the core as the CLI runs imu.csv.
    r = pdrnav.run(CONFIG / "pdr-only.yaml", tmp_path / "imu.csv")
    core = pdrnav.Core(CONFIG / "pdr-only.yaml")
    core.push(samples)
    core.finish()
    assert abs(core.footfalls - r.summary["footfalls"]) <= 1


def test_simulate_bad_scenario(tmp_path):
    bad = tmp_path / "s.yaml"
    bad.write_text("name: x\nsegments:\n  - {type: straigth, length_m: 3}\n")
    with pytest.raises(pdrnav.ConfigError, match=f"{bad}:3"):
        pdrnav.simulate(bad, 1)


def test_simulate_sampling_as_cli(tmp_path):
    scenario = CONFIG / "scenarios" / "short.yaml"
    cli("simulate", "--scenario", scenario, "--output", tmp_path, "--seed", 2, "--rate", 60,
        "--sampling", "average", "--no-progress")
    sim = pdrnav.simulate(scenario, 2, rate_hz=60, sampling="average")
    assert sim["meta"]["imu"]["sampling"] == "average"
    imu = np.loadtxt(tmp_path / "imu.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(sim["samples"][:, 1:], imu[:, 1:], rtol=1e-8, atol=1e-12)
    point = pdrnav.simulate(scenario, 2, rate_hz=60)
    assert point["meta"]["imu"]["sampling"] == "point"
    # The swings' heel-strike burst differs between the instant and the interval's mean.
    assert np.abs(point["samples"][:, 4:7] - sim["samples"][:, 4:7]).max() > 5.0
    with pytest.raises(ValueError, match="sampling"):
        pdrnav.simulate(scenario, 2, sampling="sometimes")


def test_simulate_dropouts_as_cli(tmp_path):
    scenario = CONFIG / "scenarios" / "short.yaml"
    cli("simulate", "--scenario", scenario, "--output", tmp_path, "--seed", 3, "--dropouts", 6, "--no-progress")
    sim = pdrnav.simulate(scenario, 3, dropouts_per_minute=6)
    imu = np.loadtxt(tmp_path / "imu.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(sim["samples"][:, 1:], imu[:, 1:], rtol=1e-8, atol=1e-12)
    gaps = sim["meta"]["imu"]["dropouts"]["intervals"]
    assert len(gaps) > 10
    # The truth keeps every sample; the samples lack the dropouts' ones.
    assert len(sim["truth"]["t"]) == len(sim["samples"]) + sim["meta"]["imu"]["dropouts"]["samples"]
    t = sim["samples"][:, 0]
    for t0, t1 in gaps:
        assert not np.any((t >= t0 + 1e-9) & (t < t1 - 1e-9))
    # And the core bridges them.
    core = pdrnav.Core(CONFIG / "pdr-only.yaml")
    core.push(sim["samples"])
    core.finish()
    assert core.summary()["timing"]["gaps_bridged"] >= 10


def test_zupt_baseline_tracks_a_simulated_walk(tmp_path):
    # tools/zupt-baseline.py, the plain ZUPT INS pdrnav is compared with (docs/accuracy.md):
    # its track is scored by `pdrnav evaluate` like pdrnav's own, footfall by footfall.
    sim = tmp_path / "sim"
    cli("simulate", "--scenario", CONFIG / "scenarios" / "short.yaml", "--output", sim, "--seed", 1,
        "--rate", 100, "--sampling", "average", "--no-progress")
    track = tmp_path / "baseline.csv"
    p = subprocess.run([sys.executable, str(REPO / "tools" / "zupt-baseline.py"), str(sim / "imu.csv"), str(track),
                        "--threshold", "1e5", "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout)
    assert summary["footfalls"] > 250
    score = cli_json("evaluate", track, "--truth", sim, "--align", 5)
    assert score["missed"] <= 2 and score["extra"] <= 2
    assert 0.98 < score["stride_ratio"] < 1.02
    # No bias states: its heading drifts with the gyro's, a few % of distance, not tens.
    assert score["mean_pct"] < 4.0
    # A file that is not a canonical IMU CSV is one line naming it, exit non-zero.
    bad = tmp_path / "bad.csv"
    bad.write_text("time,a,b\n1,2,3\n")
    p = subprocess.run([sys.executable, str(REPO / "tools" / "zupt-baseline.py"), str(bad), str(tmp_path / "x.csv")],
                       capture_output=True, text=True)
    assert p.returncode != 0 and "bad.csv" in p.stderr and len(p.stderr.strip().splitlines()) == 1
