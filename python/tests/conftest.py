"""Shared helpers of the Python tests: the dlap tool (to compare with), ASCII PLY face properties."""
import json
import os
import subprocess

import numpy as np
import pytest


def cli_path():
    path = os.environ.get("DLAP_CLI", "")
    if not path or not os.path.exists(path):
        pytest.skip("the dlap tool is not built (DLAP_CLI)")
    return path


def run_cli(*args):
    """Runs `dlap ARGS --json -q` and returns its summary."""
    done = subprocess.run([cli_path(), *args, "--json", "-q"], capture_output=True, text=True, check=True)
    return json.loads(done.stdout)


def data_dir():
    return os.environ.get("DLAP_DATA", os.path.join(os.path.dirname(__file__), "..", "..", "data"))


def read_ply_faces(path):
    """The face properties of a PLY written by dlap (ASCII or binary little-endian; vertex
    properties and face values are doubles, the face list is uchar count + int indices):
    {name: (n,) array}."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    binary = "format binary_little_endian 1.0" in header
    counts, properties, element = {}, {"vertex": [], "face": []}, None
    for line in header:
        words = line.split()
        if words[:1] == ["element"]:
            element = words[1]
            counts[element] = int(words[2])
        elif words[:1] == ["property"] and words[1] != "list":
            assert words[1] == "double", line
            properties[element].append(words[-1])
    names = properties["face"]
    if not binary:
        lines = data[end:].decode().splitlines()
        rows = [line.split() for line in lines[counts["vertex"]:counts["vertex"] + counts["face"]]]
        values = np.array([[float(w) for w in row[1 + int(row[0]):]] for row in rows]).reshape(-1, len(names))
    else:
        offset = end + 8 * len(properties["vertex"]) * counts["vertex"]
        values = np.empty((counts["face"], len(names)))
        for i in range(counts["face"]):
            k = data[offset]
            offset += 1 + 4 * k
            values[i] = np.frombuffer(data, dtype="<f8", count=len(names), offset=offset)
            offset += 8 * len(names)
    return {name: values[:, i] for i, name in enumerate(names)}


def unit_ball_volume(h=0.1):
    """The Gauss digitization of the unit ball at step h as a numpy array, by integer arithmetic
    (i² + j² + k² <= (1/h)²: no rounding at the voxels on the sphere), with its origin."""
    m = int(round(1 / h)) + 1
    i, j, k = np.mgrid[-m:m + 1, -m:m + 1, -m:m + 1]
    return i**2 + j**2 + k**2 <= int(round(1 / h)) ** 2, (-m * h, -m * h, -m * h)
