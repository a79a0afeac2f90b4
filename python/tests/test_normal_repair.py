"""The II normals' repair from Python: warnings, the per-surfel record, the switch."""
import numpy as np
import pytest

import dlap


def ball_in_shell(gap):
    """A ball of radius 16 inside a shell from 16 + gap to 24 (voxels of side 1)."""
    r = np.arange(-26, 27, dtype=float)
    x, y, z = np.meshgrid(r + 0.173, r + 0.311, r + 0.237, indexing="ij")
    d = np.sqrt(x * x + y * y + z * z)
    return (d <= 16) | ((d >= 16 + gap) & (d <= 24)), (x[0, 0, 0], y[0, 0, 0], z[0, 0, 0])


def flipped(s, n):
    surfels = s.surfels
    own = np.zeros_like(n)
    own[np.arange(len(n)), surfels[:, 3]] = surfels[:, 4]
    return int(np.sum(np.sum(n * own, axis=1) < 0))


def test_normals_across_a_thin_gap_are_repaired_and_said_so():
    volume, origin = ball_in_shell(2)
    # One L: every unrepaired surfel keeps the ball of radius R (local scales would shrink some).
    s = dlap.DigitalSurface(volume, spacing=1.0, origin=origin, length_scale="global")
    plain = s.normals("ii", normal_repair=False)
    assert flipped(s, plain) > 0.1 * len(s)  # the ball holds the facing sheet
    assert s.normals_info["repaired"] == 0
    with pytest.warns(UserWarning, match="came from smaller balls"):
        n = s.normals("ii")
    assert flipped(s, n) == 0
    info = s.normals_info
    codes, radii = s.normal_repairs(), s.normal_radii()
    assert codes.dtype == np.uint8 and codes.shape == (len(s),)
    assert info["repaired"] == int(np.sum(codes == 1)) > 0.1 * len(s)
    assert info["fallbacks"] == int(np.sum(codes == 3))
    assert info["smallest_radius"] == 1.5
    assert np.all(radii[codes == 0] == info["radius"])
    assert np.all((radii[codes == 1] >= 1.5) & (radii[codes == 1] < info["radius"]))
    # Unrepaired normals are unchanged.
    np.testing.assert_array_equal(n[codes == 0], plain[codes == 0])
    # Other normals carry no record.
    s.normals("trivial")
    assert s.normal_repairs() is None and s.normal_radii() is None
    with pytest.raises(ValueError, match="normal_repair applies to the ii normals"):
        s.normals("jet", normal_repair=False)


def test_the_repair_scales_with_the_voxel_size():
    volume, origin = ball_in_shell(3)
    a = dlap.DigitalSurface(volume, spacing=1.0, origin=origin)
    b = dlap.DigitalSurface(volume, spacing=0.25, origin=tuple(0.25 * np.array(origin)))
    with pytest.warns(UserWarning):
        na = a.normals()
    with pytest.warns(UserWarning):
        nb = b.normals()
    np.testing.assert_array_equal(a.normal_repairs(), b.normal_repairs())
    np.testing.assert_allclose(b.normal_radii(), 0.25 * a.normal_radii(), rtol=1e-14, atol=0)
    np.testing.assert_allclose(na, nb, rtol=0, atol=1e-12)
