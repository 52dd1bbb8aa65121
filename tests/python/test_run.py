# pdrnav.run gives the CLI's rows and summary.
import numpy as np
import pytest

import pdrnav
from conftest import CONFIG, CSV_NAME, LORD, cli, copy_config, read_track_csv

# Figures of the wall clock and the config's path (copied per run) differ by nature.
VOLATILE = {"wall_s", "samples_per_s", "track", "config", "plugin_files", "pdrnav_version"}


def compare_with_cli(tmp_path, config_name, walk, sensor="lord-3dm-gx5-25", copy=False):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    cli_dir.mkdir()
    py_dir.mkdir()
    # A config whose aids write a calibration file gets its own copy per run: the second run
    # would otherwise start from the first one's calibration.
    cfg_cli = copy_config(config_name, cli_dir) if copy else CONFIG / config_name
    cfg_py = copy_config(config_name, py_dir) if copy else CONFIG / config_name
    out = cli_dir / "track.csv"
    import json

    summary_cli = json.loads(
        cli("run", "--config", cfg_cli, "--sensor", sensor, "--input", walk, "--output", out, "--json",
            "--no-progress").stdout)
    result = pdrnav.run(cfg_py, walk, sensor=sensor)
    expected = read_track_csv(out)
    track = result.track
    assert len(track["t"]) == len(expected["t"]) > 20
    for name, values in track.items():
        if name == "index":
            continue
        col = expected[CSV_NAME.get(name, name)]
        if values.dtype.kind == "U":
            assert list(values) == list(col), name
        else:
            # The CSV rounds to 4 decimals (3 for degrees): half a unit of the last digit.
            np.testing.assert_allclose(values, col, rtol=0, atol=0.00051 if name.endswith("_deg") else 0.000051,
                                       err_msg=name)
    s = result.summary
    assert set(s) == set(summary_cli)
    for key in set(s) - VOLATILE - {"input"}:
        assert s[key] == summary_cli[key], key
    return result


def test_run_equals_cli_pdr_only(tmp_path, walk32):
    r = compare_with_cli(tmp_path, "pdr-only.yaml", walk32)
    assert r.summary["footfalls"] == len(r.track["t"])
    assert set(r.track["source"]) == {"pdr"}


def test_run_equals_cli_second_walk(tmp_path):
    compare_with_cli(tmp_path, "pdr-only.yaml", LORD / "SensorConnectData_35.csv.gz")


def test_run_equals_cli_with_aids(tmp_path, walk32):
    # The deployment with the magnetometer, HDE and the context classifier.
    r = compare_with_cli(tmp_path, "auto.yaml", walk32, copy=True)
    assert r.summary["aids"]


def test_run_result_fields(walk32):
    r = pdrnav.run(CONFIG / "pdr-only.yaml", str(walk32), sensor="lord-3dm-gx5-25", origin="-31.95,115.86,20")
    for name in ("t", "x", "y", "z", "heading_deg", "step_length_m", "sigma_horizontal_m", "source", "context",
                 "lat_deg", "lon_deg", "alt_m"):
        assert name in r.track
    assert r.track["t"].dtype == np.float64
    for key in ("samples", "footfalls", "distance_m", "duration_s", "warnings", "mount_yaw_deg"):
        assert key in r.summary
    assert r.summary["origin"] == {"lat_deg": -31.95, "lon_deg": 115.86, "alt_m": 20.0}
    assert np.all(np.abs(r.track["lat_deg"] + 31.95) < 0.01)
    assert "footfalls" in repr(r)
