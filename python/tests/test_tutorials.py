"""The Python tutorials of examples/python run and check their own results."""
import os
import subprocess
import sys

import numpy as np

from conftest import read_ply_faces

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python")


def run(script, *args):
    return subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args], capture_output=True, text=True,
                          timeout=600)


def test_porous_curvature(tmp_path):
    done = run("porous_curvature.py", "--out", str(tmp_path))
    assert done.returncode == 0, done.stdout + done.stderr
    assert (tmp_path / "porous_curvature.png").stat().st_size > 10000
    faces = read_ply_faces(str(tmp_path / "porous.ply"))
    wall = faces["pore_wall"] == 1
    # The script's own check (|median H / (-1/r) - 1| < 5 %), read back from its output file.
    assert abs(np.median(faces["H_cnc"][wall]) / -0.05 - 1) < 0.05


def test_image_eigenfunctions(tmp_path):
    meshio = __import__("meshio")
    done = run("image_eigenfunctions.py", "--out", str(tmp_path), "--count", "4")
    assert done.returncode == 0, done.stdout + done.stderr
    faces = read_ply_faces(str(tmp_path / "eigenfunctions.ply"))
    mesh = meshio.read(str(tmp_path / "eigenfunctions.vtu"))
    np.testing.assert_allclose(mesh.cell_data["phi_1"][0], faces["phi_1"], rtol=1e-12)
    values = np.loadtxt(tmp_path / "eigenvalues.csv")
    assert values.shape == (4,) and abs(values[0]) < 1e-8 and np.all(values[1:] < 0)
