"""The Python module and the dlap tool compute the same numbers, surfel by surfel, with the
same defaults (one implementation: the library)."""
import numpy as np
import pytest

import dlap
from conftest import read_ply_faces, run_cli, unit_ball_volume


def test_lh_of_z_on_the_unit_ball_equals_dlap_laplace(tmp_path):
    out = tmp_path / "laplace.ply"
    run_cli("laplace", "--shape", "sphere", "--h", "0.1", "--function", "z", "-o", str(out), "--ascii")
    tool = read_ply_faces(str(out))
    # The same ball from a numpy array (the tool digitizes the sphere; same voxels).
    volume, origin = unit_ball_volume(0.1)
    s = dlap.DigitalSurface(volume, spacing=0.1, origin=origin)
    # Row i of the tool's PLY is surfel i of its surface; match the rows by centroid.
    c = s.centroids()
    order = np.lexsort(c.T)
    shape = dlap.DigitalSurface.from_shape("sphere", h=0.1)
    tool_order = np.lexsort(shape.centroids().T)
    f = c[:, 2] / np.linalg.norm(c, axis=1)  # z(ξ(ṡ)): the tube extension of the tool
    lu = s.heat_laplacian().apply(f)
    np.testing.assert_allclose(f[order], tool["f"][tool_order], rtol=0, atol=1e-15)
    np.testing.assert_allclose(lu[order], tool["lu"][tool_order], rtol=0, atol=1e-9)
    np.testing.assert_allclose(s.measures()[order], tool["mu"][tool_order], rtol=0, atol=1e-15)


@pytest.mark.parametrize("estimator", ["lh", "ii", "cnc", "icnc", "jet", "rloc"])
def test_mean_curvature_equals_dlap_curvature(tmp_path, estimator):
    out = tmp_path / "curvature.ply"
    summary = run_cli("curvature", "--shape", "sphere", "--h", "0.2", "--estimator", estimator, "-o", str(out), "--ascii")
    tool = read_ply_faces(str(out))
    s = dlap.DigitalSurface.from_shape("sphere", h=0.2)
    H, report = s.mean_curvature(estimator, return_report=True)
    np.testing.assert_allclose(H, tool["mean_curvature"], rtol=0, atol=1e-9)
    assert summary["surfels"] == s.number_of_surfels
    assert isinstance(report, dict)


def test_eigenvalues_equal_dlap_spectrum():
    summary = run_cli("spectrum", "--shape", "sphere", "--h", "0.1", "--count", "8")
    s = dlap.DigitalSurface.from_shape("sphere", h=0.1)
    values, vectors, report = s.eigenpairs(8, return_report=True)
    np.testing.assert_allclose(values, summary["eigenvalues"], rtol=1e-9, atol=1e-12)
    assert report["evaluation"] == summary["evaluation"]
    assert vectors.shape == (s.number_of_surfels, 8)


@pytest.mark.parametrize("estimator", ["ii", "jet", "trivial", "true"])
def test_normals_equal_dlap_normals(tmp_path, estimator):
    out = tmp_path / "normals.ply"
    run_cli("normals", "--shape", "ellipsoid", "--h", "0.1", "--estimator", estimator, "-o", str(out))
    tool = read_ply_faces(str(out))
    s = dlap.DigitalSurface.from_shape("ellipsoid", h=0.1, params=[1, 0.8, 0.6])
    n = s.normals(estimator)
    np.testing.assert_allclose(n, np.column_stack([tool["nx"], tool["ny"], tool["nz"]]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(s.measures(), tool["mu"], rtol=0, atol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1, atol=1e-12)


def test_kernel_coherence_equals_dlap_curvature(tmp_path):
    # A plate 4 voxels thick: its two large faces see each other through the kernel.
    out = tmp_path / "plate.ply"
    formula = "max(abs(z)-0.1,max(abs(x),abs(y))-1)"
    box = "-1.2,-1.2,-0.3,1.2,1.2,0.3"
    summary = run_cli("curvature", "--estimator", "lh", "--formula", formula, "--bbox", box, "--h", "0.05", "-o", str(out), "--ascii")
    tool = read_ply_faces(str(out))
    s = dlap.DigitalSurface.from_formula(formula, h=0.05, bbox=[float(v) for v in box.split(",")])
    with pytest.warns(UserWarning, match="facing sheets"):
        H, report = s.mean_curvature("lh", return_report=True)
    c = s.kernel_coherence()
    np.testing.assert_allclose(c, tool["kernel_coherence"], rtol=0, atol=1e-12)
    assert report["incoherent_kernel_surfels"] == summary["incoherent_kernel_surfels"] == int(np.sum(c < 0.5))
    assert report["incoherent_kernel_surfels"] > 0.8 * s.number_of_surfels
    # Asked off, nothing is measured and nothing is said; H is the same to round-off.
    H_off, off = s.mean_curvature("lh", return_report=True, kernel_coherence=False)
    assert off["kernel_coherence_checked"] is False and "incoherent_kernel_surfels" not in off
    np.testing.assert_allclose(H_off, H, rtol=0, atol=1e-12 * np.abs(H).max())
    with pytest.raises(ValueError, match="kernel_coherence"):
        s.mean_curvature("cnc", kernel_coherence=True)
