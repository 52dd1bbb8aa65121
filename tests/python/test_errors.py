# Bad input raises pdrnav.InputError / pdrnav.ConfigError (ValueError) with the CLI's message.
import gzip

import numpy as np
import pytest

import pdrnav
from conftest import CONFIG, LORD, cli


def cli_error(*args):
    p = cli(*args, check=False)
    assert p.returncode != 0
    line = [l for l in p.stderr.splitlines() if l.startswith("pdrnav: error: ")][-1]
    return line[len("pdrnav: error: "):]


def test_error_classes():
    assert issubclass(pdrnav.InputError, ValueError)
    assert issubclass(pdrnav.ConfigError, ValueError)


def test_missing_input_file(tmp_path):
    missing = tmp_path / "nope.csv"
    with pytest.raises(pdrnav.InputError) as e:
        pdrnav.run(CONFIG / "pdr-only.yaml", missing)
    assert str(missing) in str(e.value)
    assert str(e.value) == cli_error("run", "--config", CONFIG / "pdr-only.yaml", "--input", missing, "--output",
                                     tmp_path / "t.csv")
    with pytest.raises(pdrnav.InputError):
        pdrnav.read_imu(missing)


def test_malformed_csv_line(tmp_path):
    # The first 2000 rows of a real walk, then a row with a word where a number belongs.
    with gzip.open(LORD / "SensorConnectData_32.csv.gz", "rt") as f:
        lines = [next(f) for _ in range(2000)]
    fields = lines[-1].rstrip("\n").split(",")
    fields[3] = "oops"
    bad = tmp_path / "bad.csv"
    bad.write_text("".join(lines) + ",".join(fields) + "\n" + lines[-1])
    with pytest.raises(pdrnav.InputError) as e:
        pdrnav.run(CONFIG / "pdr-only.yaml", bad, sensor="lord-3dm-gx5-25")
    assert str(e.value).startswith(f"{bad}:2001: ")
    assert e.value.file == str(bad) and e.value.line == 2001
    assert str(e.value) == cli_error("run", "--config", CONFIG / "pdr-only.yaml", "--sensor", "lord-3dm-gx5-25",
                                     "--input", bad, "--output", tmp_path / "t.csv")
    # skip_bad_rows as the config's input.skip_bad_rows or --skip-bad-rows.
    r = pdrnav.run(CONFIG / "pdr-only.yaml", bad, sensor="lord-3dm-gx5-25", skip_bad_rows=True)
    assert r.summary["rows_skipped"] == 1


def test_bad_config_key(tmp_path):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text("version: 1\npdr:\n  alignment:\n    initial_heading_dge: 0\n")
    with pytest.raises(pdrnav.ConfigError) as e:
        pdrnav.run(cfg, LORD / "SensorConnectData_32.csv.gz")
    assert str(e.value).startswith(f"{cfg}:4")
    assert str(e.value) == cli_error("run", "--config", cfg, "--input", LORD / "SensorConnectData_32.csv.gz",
                                     "--output", tmp_path / "t.csv")
    with pytest.raises(pdrnav.ConfigError):
        pdrnav.Core(cfg)


def test_unknown_sensor_and_bad_site():
    with pytest.raises(pdrnav.ConfigError):
        pdrnav.run(CONFIG / "pdr-only.yaml", LORD / "SensorConnectData_32.csv.gz", sensor="no-such-sensor")
    with pytest.raises(ValueError):
        pdrnav.run(CONFIG / "pdr-only.yaml", LORD / "SensorConnectData_32.csv.gz", site="91,0,0,2025-01-01")


def test_push_bad_time_names_the_row():
    core = pdrnav.Core(CONFIG / "pdr-only.yaml")
    rows = np.zeros((20, 7))
    rows[:, 0] = np.arange(20) / 200.0
    rows[:, 6] = 9.81
    rows[12, 0] = np.nan
    with pytest.raises(pdrnav.InputError) as e:
        core.push(rows)
    assert str(e.value).startswith("<samples>:13: ")
    assert e.value.line == 13
