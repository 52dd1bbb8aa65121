# Shared by the pytest suite of the Python module (ctest: python.pytest). Runs against the
# module in PYTHONPATH (build/python) and compares it with the CLI next to it. Nothing here
# writes into the source tree: outputs go to tmp_path, configs that write files are copied.
import csv
import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import pdrnav

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(os.environ.get("PDRNAV_TEST_DATA_DIR", REPO / "tests" / "data"))
CONFIG = pathlib.Path(os.environ.get("PDRNAV_CONFIG_DIR", REPO / "config"))
CLI = pathlib.Path(os.environ.get("PDRNAV_CLI", REPO / "build" / "bin" / "pdrnav"))
LORD = DATA / "lord-3dm-gx5-25"


def cli(*args, check=True):
    """The CLI's stdout (it must succeed unless check=False)."""
    p = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"pdrnav {' '.join(map(str, args))} failed:\n{p.stderr}")
    return p


def cli_json(*args):
    return json.loads(cli(*args, "--json").stdout)


def read_track_csv(path):
    """The CLI's track CSV as {column: array} (strings for source and context)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = rows[0].keys() if rows else []
    return {c: np.array([r[c] for r in rows], dtype=str if c in ("source", "context") else float) for c in cols}


# The CSV spells two columns shorter than the arrays.
CSV_NAME = {"step_length_m": "step_m", "sigma_horizontal_m": "sigma_xy_m"}


def copy_config(name, tmp_path):
    """A config copied into tmp_path, so the files its plugins write (calibration) land there."""
    dst = tmp_path / name
    shutil.copy(CONFIG / name, dst)
    return dst


@pytest.fixture(scope="session")
def walk32():
    return LORD / "SensorConnectData_32.csv.gz"
