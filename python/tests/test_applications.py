"""Spectra, heat diffusion and geodesic distances against the sphere's analytic values."""
import numpy as np
import pytest

import dlap


@pytest.fixture(scope="module")
def ball():
    return dlap.DigitalSurface.from_shape("sphere", h=0.1)


def test_first_eigenpairs_of_the_sphere(ball):
    values, vectors = ball.eigenpairs(4)
    assert values.shape == (4,) and vectors.shape == (ball.number_of_surfels, 4)
    assert abs(values[0]) < 1e-10  # constants
    # λ1 = λ2 = λ3 = -2 on the unit sphere: within 3 % (the parameter model's target).
    np.testing.assert_allclose(values[1:], -2, rtol=0.03)
    mu = ball.measures()
    np.testing.assert_allclose(vectors.T @ (mu[:, None] * vectors), np.eye(4), atol=1e-8)  # M-orthonormal
    L = ball.heat_laplacian()
    np.testing.assert_allclose(L.apply(vectors), vectors * values, atol=1e-7)


def test_exact_and_sparse_evaluations_agree(ball):
    L = ball.heat_laplacian()
    exact, _ = L.eigenpairs(4, evaluation="exact")
    sparse, _, report = L.eigenpairs(4, evaluation="sparse", return_report=True)
    assert report["evaluation"] == "sparse"
    np.testing.assert_allclose(sparse, exact, rtol=1e-9, atol=1e-10)
    with pytest.raises(ValueError, match="fewer"):
        L.eigenpairs(ball.number_of_surfels)
    with pytest.raises(ValueError, match="shift-invert"):
        L.eigenpairs(4, evaluation="exact", mode="shift-invert")


def test_diffusion_conserves_heat_and_damps_the_first_harmonic(ball):
    L = ball.heat_laplacian()
    mu = L.measures
    u = np.zeros(ball.number_of_surfels)
    u[0] = 1 / mu[0]
    v = L.diffuse(u, tau=0.1, steps=5)
    assert mu @ v == pytest.approx(1.0, rel=1e-10)  # implicit Euler conserves Σ μ u
    assert v.max() < u.max()
    # An eigenvector decays by (1 - τ λ)^-steps exactly (up to the CG tolerance).
    values, vectors = L.eigenpairs(2)
    phi = vectors[:, 1]
    np.testing.assert_allclose(L.diffuse(phi, tau=0.2, steps=3), phi / (1 - 0.2 * values[1]) ** 3, atol=1e-8)


def test_geodesic_distances_follow_great_circles(ball):
    c = ball.centroids()
    source = int(np.argmax(c[:, 2]))  # the north pole
    d = ball.geodesic_distances([source])
    assert d[source] == pytest.approx(0, abs=1e-9)
    p = c / np.linalg.norm(c, axis=1)[:, None]
    truth = np.arccos(np.clip(p @ p[source], -1, 1))
    # The heat method converges at O(h) on Γ: a mean error of about h = 0.1 at most.
    assert np.abs(d - truth).mean() < 0.1
    assert np.corrcoef(d, truth)[0, 1] > 0.99
    with pytest.raises(ValueError, match="not a surfel"):
        ball.geodesic_distances([ball.number_of_surfels])
    with pytest.raises(ValueError, match="at least one"):
        ball.geodesic_distances([])
