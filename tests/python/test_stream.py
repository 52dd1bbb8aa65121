# pdrnav.Core: samples pushed from NumPy give run()'s track.
import numpy as np
import pytest

import pdrnav
from conftest import CONFIG

CHUNK = 1000


def stream(core, samples):
    footfalls = []
    for i in range(0, len(samples), CHUNK):
        footfalls += core.push(samples[i:i + CHUNK])
    footfalls += core.finish()
    return footfalls


def test_stream_equals_batch(walk32):
    batch = pdrnav.run(CONFIG / "pdr-only.yaml", walk32, sensor="lord-3dm-gx5-25")
    samples = pdrnav.read_imu(walk32, sensor="lord-3dm-gx5-25")
    assert samples.shape[1] == 10 and samples.dtype == np.float64
    assert len(samples) == batch.summary["samples"]
    core = pdrnav.Core(CONFIG / "pdr-only.yaml", sensor="lord-3dm-gx5-25")
    footfalls = stream(core, samples)
    # Same samples through the same navigator: identical, not merely close.
    assert len(footfalls) == len(batch.track["t"])
    assert [f.t for f in footfalls] == list(batch.track["t"])
    assert [f.x for f in footfalls] == list(batch.track["x"])
    assert [f.heading_deg for f in footfalls] == list(batch.track["heading_deg"])
    assert [f.step for f in footfalls] == list(batch.track["step_length_m"])
    assert [f.source for f in footfalls] == list(batch.track["source"])
    track = core.track()
    for name, values in batch.track.items():
        np.testing.assert_array_equal(track[name], values, err_msg=name)
    s = core.summary()
    for key in ("samples", "footfalls", "distance_m", "duration_s", "mount_yaw_deg", "final_position_m", "warnings"):
        assert s[key] == batch.summary[key], key
    assert core.samples == len(samples) and core.footfalls == len(footfalls)
    gcp = walk32.parent / "SensorConnectData_32_GCP.csv"
    a, b = pdrnav.evaluate_gcp(core, gcp), pdrnav.evaluate_gcp(batch, gcp)
    assert a["mean_m"] == b["mean_m"] and a["max_pct"] == b["max_pct"]


def test_stream_with_aids_equals_batch(tmp_path, walk32):
    import shutil

    for d in ("a", "b"):
        (tmp_path / d).mkdir()
        shutil.copy(CONFIG / "auto.yaml", tmp_path / d / "auto.yaml")
    batch = pdrnav.run(tmp_path / "a" / "auto.yaml", walk32, sensor="lord-3dm-gx5-25")
    core = pdrnav.Core(tmp_path / "b" / "auto.yaml", sensor="lord-3dm-gx5-25")
    stream(core, pdrnav.read_imu(walk32, sensor="lord-3dm-gx5-25"))
    for name, values in batch.track.items():
        np.testing.assert_array_equal(core.track()[name], values, err_msg=name)


def test_rate_hz_without_time_column():
    sim = pdrnav.simulate(CONFIG / "scenarios" / "short.yaml", 3)
    samples = sim["samples"]
    rate = sim["meta"]["rate_hz"]
    np.testing.assert_allclose(samples[:, 0], np.arange(len(samples)) / rate, atol=1e-9)
    timed = pdrnav.Core(CONFIG / "pdr-only.yaml")
    stream(timed, samples)
    untimed = pdrnav.Core(CONFIG / "pdr-only.yaml", rate_hz=rate)
    stream(untimed, samples[:, 1:])
    assert untimed.footfalls == timed.footfalls > 100
    np.testing.assert_allclose(untimed.track()["x"], timed.track()["x"], atol=1e-6)
    # 6 columns: no magnetometer.
    no_mag = pdrnav.Core(CONFIG / "pdr-only.yaml", rate_hz=rate)
    stream(no_mag, np.ascontiguousarray(samples[:, 1:7]))
    assert no_mag.footfalls == timed.footfalls


def test_push_checks_its_columns():
    core = pdrnav.Core(CONFIG / "pdr-only.yaml")
    with pytest.raises(ValueError, match="rate_hz"):
        core.push(np.zeros((10, 6)))
    with pytest.raises(ValueError, match="2-D"):
        core.push(np.zeros(7))
    with pytest.raises(ValueError, match="6 columns"):
        pdrnav.Core(CONFIG / "pdr-only.yaml", rate_hz=200).push(np.zeros((10, 7)))
    # Another dtype or layout is converted once per batch, not refused.
    assert core.push(np.zeros((10, 7), dtype=np.float32)) == []
