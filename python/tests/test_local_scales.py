"""Local scales from Python: the default rule, its record, the global rule, the errors."""
import warnings

import numpy as np
import pytest

import dlap
from conftest import data_dir


def test_the_default_normals_use_local_scales_and_say_so():
    s = dlap.DigitalSurface.from_shape("goursat", h=0.3125)
    assert s.length_scale_rule == "auto"
    s.normals()
    info = s.normals_info
    L = s.length_scale
    ell, rho, curvature = s.local_length_scales(), s.feature_radii(), s.curvature_radii()
    assert info["local_scale_passes"] == 1
    assert ell.shape == rho.shape == curvature.shape == (len(s),)
    assert info["reduced_local_length"] == int(np.sum(ell < L)) > len(s) // 3
    assert info["least_local_length"] == ell.min() and info["largest_local_length"] == ell.max() <= L
    # The feature radius is the radius of curvature or shorter, and shorter somewhere on this shape.
    assert np.all(rho <= curvature) and np.any(rho < curvature)
    # ℓ is L 2^(-j/4), the smallest such length at least ρ (and at least 2 voxels).
    j = np.rint(-4 * np.log2(ell / L))
    np.testing.assert_allclose(ell, L * 2.0 ** (-j / 4), rtol=1e-12)
    reduced = ell < L
    assert np.all(ell[reduced] >= np.maximum(rho[reduced], 2 * s.h) * (1 - 1e-12))
    assert np.all(ell[reduced] * 2 ** -0.25 < np.maximum(rho[reduced], 2 * s.h))


def test_the_global_rule_keeps_one_length():
    local = dlap.DigitalSurface.from_shape("goursat", h=0.3125)
    one = dlap.DigitalSurface.from_shape("goursat", h=0.3125, length_scale="global")
    assert one.length_scale_rule == "global" and one.length_scale == local.length_scale
    one.normals()
    assert "local_scale_passes" not in one.normals_info
    assert one.curvature_radii() is None and one.feature_radii() is None
    np.testing.assert_array_equal(one.local_length_scales(), np.full(len(one), one.length_scale))
    # The local balls change icnc on this shape; asked for explicitly, local scales give the default.
    assert not np.array_equal(one.mean_curvature("icnc"), local.mean_curvature("icnc"))
    one.normals(local_scales=True)
    np.testing.assert_array_equal(one.mean_curvature("icnc"), local.mean_curvature("icnc"))


def test_local_scales_refuse_what_they_cannot_use():
    s = dlap.DigitalSurface.from_shape("sphere", h=0.125)
    with pytest.raises(ValueError, match="local_scales applies to the ii normals"):
        s.normals("jet", local_scales=True)
    with pytest.raises(ValueError, match="give radius_k, not radius"):
        s.normals("ii", radius=0.3, local_scales=True)
    with pytest.raises(ValueError, match="'auto', 'global', 'article' or a length"):
        dlap.DigitalSurface.from_shape("sphere", h=0.125, length_scale="local")


def test_mean_curvature_defaults_to_icnc_at_local_scales():
    # As `dlap curvature`: icnc, with the local-scale normals when none are set.
    by_default = dlap.DigitalSurface.from_shape("torus", h=0.05, params=[1, 0.4]).mean_curvature()
    named = dlap.DigitalSurface.from_shape("torus", h=0.05, params=[1, 0.4])
    np.testing.assert_array_equal(by_default, named.mean_curvature("icnc"))
    assert named.local_length_scales().min() < named.length_scale


def test_a_ball_below_two_grid_steps_is_warned_as_in_the_cli():
    # bunny-32's ears: local lengths held at 2 voxels give icnc balls of 2^(2/3) = 1.59 voxels.
    s = dlap.DigitalSurface.from_file(data_dir() + "/bunny-32.vol")
    with pytest.warns(UserWarning, match=r"the smallest icnc radius \(local scales\) 1\.58\d* is 1\.58\d* grid steps \(below 2\)"):
        s.mean_curvature("icnc")
    # One L: the radius 4.25 voxels is not warned about.
    s = dlap.DigitalSurface.from_file(data_dir() + "/bunny-32.vol", length_scale="global")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        s.mean_curvature("icnc")
    assert not [w for w in caught if "grid steps (below 2)" in str(w.message)]

