"""DigitalSurface from numpy arrays, shapes, formulas, files and mesh arrays."""
import numpy as np
import pytest

import dlap
from conftest import data_dir, run_cli, unit_ball_volume


def test_unit_ball_from_numpy_has_the_article_count():
    volume, origin = unit_ball_volume(0.1)
    s = dlap.DigitalSurface(volume, spacing=0.1, origin=origin)
    # 1902 surfels: the unit ball at h = 0.1 of the article's Table 1 (and of DGtal).
    assert s.number_of_surfels == 1902
    assert len(s) == 1902
    assert s.euler_characteristic == 2


def test_numpy_ball_is_the_digitized_sphere():
    volume, origin = unit_ball_volume(0.1)
    a = dlap.DigitalSurface(volume, spacing=0.1, origin=origin)
    b = dlap.DigitalSurface.from_shape("sphere", h=0.1)
    ca = a.centroids()[np.lexsort(a.centroids().T)]
    cb = b.centroids()[np.lexsort(b.centroids().T)]
    np.testing.assert_allclose(ca, cb, atol=1e-12)
    assert a.digital_area == pytest.approx(1902 * 0.01, rel=1e-12)


def test_arrays_have_the_documented_shapes_and_types():
    s = dlap.DigitalSurface.from_shape("sphere", h=0.2)
    n = s.number_of_surfels
    assert s.faces.shape == (n, 4) and s.faces.dtype == np.int64
    assert s.vertices.shape[1] == 3 and s.vertices.dtype == np.float64
    assert s.faces.min() == 0 and s.faces.max() == s.vertices.shape[0] - 1
    assert s.centroids().shape == (n, 3)
    # Each centroid is the mean of its quad's corners.
    np.testing.assert_allclose(s.vertices[s.faces].mean(axis=1), s.centroids(), atol=1e-12)
    surfels = s.surfels
    assert surfels.shape == (n, 5)
    # The centroid is the voxel centre moved half a voxel along sign e_axis.
    h = 0.2
    expected = surfels[:, :3] * h
    expected[np.arange(n), surfels[:, 3]] += 0.5 * h * surfels[:, 4]
    np.testing.assert_allclose(s.centroids(), expected, atol=1e-12)


@pytest.mark.parametrize("dtype", [bool, np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32,
                                   np.uint64, np.int64, np.float32, np.float64, ">u2"])
def test_every_supported_dtype_gives_the_same_surface(dtype):
    volume, origin = unit_ball_volume(0.1)
    s = dlap.DigitalSurface(volume.astype(dtype), spacing=0.1, origin=origin)
    assert s.number_of_surfels == 1902


def test_non_contiguous_arrays_are_read_through_their_strides():
    volume, origin = unit_ball_volume(0.1)
    big = np.zeros((46, 23, 23), dtype=np.uint8)
    big[::2] = volume  # every other x slice: a strided view
    view = big[::2]
    assert not view.flags.c_contiguous
    assert dlap.DigitalSurface(view, spacing=0.1).number_of_surfels == 1902
    transposed = np.ascontiguousarray(volume.transpose(2, 1, 0)).transpose(2, 1, 0)  # Fortran order
    assert dlap.DigitalSurface(transposed, spacing=0.1).number_of_surfels == 1902


def test_selection_by_range_and_labels():
    labels = np.zeros((8, 8, 8), dtype=np.uint8)
    labels[1:3, 1:3, 1:3] = 1   # a 2-cube: 24 surfels
    labels[5:7, 5:7, 5:6] = 7   # a 2 x 2 x 1 box: 16 surfels
    assert dlap.DigitalSurface(labels).number_of_surfels == 40
    assert dlap.DigitalSurface(labels, labels=[7]).number_of_surfels == 16
    assert dlap.DigitalSurface(labels, lower=2).number_of_surfels == 16
    assert dlap.DigitalSurface(labels, upper=1).number_of_surfels == 24


def test_spacing_and_origin_place_the_voxels():
    volume = np.zeros((3, 3, 3), dtype=bool)
    volume[1, 1, 1] = True
    s = dlap.DigitalSurface(volume, spacing=(0.5, 1.0, 2.0), origin=(10, 20, 30))
    assert s.number_of_surfels == 6
    np.testing.assert_allclose(s.centroids().mean(axis=0), [10.5, 21.0, 32.0])
    assert s.spacing == [0.5, 1.0, 2.0] or tuple(s.spacing) == (0.5, 1.0, 2.0)
    assert s.h == 2.0  # the rules' h: the largest voxel size
    assert s.digital_area == pytest.approx(2 * (0.5 * 1 + 1 * 2 + 0.5 * 2))


def test_bad_volumes_are_refused_clearly():
    with pytest.raises(ValueError, match="3-D array"):
        dlap.DigitalSurface(np.ones((4, 4), dtype=bool))
    with pytest.raises(ValueError, match="not supported"):
        dlap.DigitalSurface(np.ones((4, 4, 4), dtype=complex))
    with pytest.raises(dlap.InputError, match="no voxel"):
        dlap.DigitalSurface(np.zeros((4, 4, 4), dtype=bool))
    with pytest.raises(ValueError, match="positive finite"):
        dlap.DigitalSurface(np.ones((4, 4, 4), dtype=bool), spacing=-1)
    with pytest.raises(ValueError, match="three"):
        dlap.DigitalSurface(np.ones((4, 4, 4), dtype=bool), spacing=(1, 2))
    with pytest.raises(ValueError, match="adjacency"):
        dlap.DigitalSurface(np.ones((4, 4, 4), dtype=bool), adjacency=26)
    with pytest.raises(ValueError, match="length_scale"):
        dlap.DigitalSurface(np.ones((4, 4, 4), dtype=bool), length_scale="big")


def test_shapes_and_formulas_match_the_tool():
    for args, surface in [
        (["--shape", "torus", "--h", "0.1"], dlap.DigitalSurface.from_shape("torus", h=0.1, params=[1, 0.4])),
        (["--formula", "x^4+y^4+z^4-1", "--h", "0.1"], dlap.DigitalSurface.from_formula("x^4+y^4+z^4-1", h=0.1)),
        (["--shape", "sphere", "--spacing", "0.05,0.05,0.1"],
         dlap.DigitalSurface.from_shape("sphere", spacing=(0.05, 0.05, 0.1))),
    ]:
        summary = run_cli("surface", *args)
        assert surface.number_of_surfels == summary["surfels"]
        assert surface.euler_characteristic == summary["euler_characteristic"]
    with pytest.raises(ValueError, match="both"):
        dlap.DigitalSurface.from_shape("sphere", h=0.1, spacing=0.1)
    with pytest.raises(ValueError, match="parameters"):
        dlap.DigitalSurface.from_shape("torus", params=[1])


def test_files_match_the_tool():
    vol = data_dir() + "/bunny-32.vol"
    s = dlap.DigitalSurface.from_file(vol)
    summary = run_cli("surface", "--input", vol)
    assert s.number_of_surfels == summary["surfels"]
    assert s.h == 1.0
    mesh = data_dir() + "/tref.off"
    m = dlap.DigitalSurface.from_file(mesh)
    assert m.number_of_surfels == run_cli("surface", "--input", mesh)["surfels"]
    assert m.has_true_surface
    with pytest.raises(dlap.InputError, match="no such file"):
        dlap.DigitalSurface.from_file(data_dir() + "/missing.vol")


def test_mesh_arrays_give_the_voxels_of_the_mesh_file(tmp_path):
    # An octahedron |x| + |y| + |z| <= 1 as arrays and as an OFF file: the same voxels.
    V = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
    F = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
    a = dlap.DigitalSurface.from_mesh(V, F, h=0.1)
    path = tmp_path / "octahedron.off"
    path.write_text("OFF\n6 8 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in V) +
                    "".join(f"3 {i} {j} {k}\n" for i, j, k in F))
    b = dlap.DigitalSurface.from_file(str(path), h=0.1)
    assert a.number_of_surfels == b.number_of_surfels
    np.testing.assert_allclose(np.sort(a.centroids(), axis=0), np.sort(b.centroids(), axis=0))
    # A millimetre mesh in metres: the same voxels (default h = longest side / 64), lengths / 1000.
    mm = dlap.DigitalSurface.from_mesh(V * 1000, F)
    m = dlap.DigitalSurface.from_mesh(V, F)
    assert mm.number_of_surfels == m.number_of_surfels
    assert mm.h == pytest.approx(1000 * m.h, rel=1e-12)
    with pytest.raises(ValueError, match="not closed"):
        dlap.DigitalSurface.from_mesh(V, F[:7], h=0.1)
    with pytest.raises(ValueError, match="refers to point"):
        dlap.DigitalSurface.from_mesh(V, F + 10, h=0.1)


def test_write_ply_with_values_and_refusals(tmp_path):
    from conftest import read_ply_faces
    s = dlap.DigitalSurface.from_shape("sphere", h=0.25)
    n = s.number_of_surfels
    c = s.centroids()
    out = tmp_path / "s.ply"
    s.write(str(out), ascii=True, z=c[:, 2], xyz=c)
    faces = read_ply_faces(str(out))
    np.testing.assert_allclose(faces["z"], c[:, 2], rtol=1e-15)
    np.testing.assert_allclose(faces["xyz_1"], c[:, 1], rtol=1e-15)
    with pytest.raises(ValueError, match="rows"):
        s.write(str(tmp_path / "t.ply"), z=np.zeros(n + 1))
    with pytest.raises(ValueError, match="PLY"):
        s.write(str(tmp_path / "t.off"), z=c[:, 2])
    with pytest.raises(ValueError, match="property name"):
        s.write(str(tmp_path / "t.ply"), **{"bad name": c[:, 2]})
    assert not (tmp_path / "t.ply").exists()
    s.write(str(tmp_path / "plain.off"))
    assert (tmp_path / "plain.off").read_text().startswith("OFF")


def test_to_meshio_keeps_the_quads_and_values():
    meshio = pytest.importorskip("meshio")
    s = dlap.DigitalSurface.from_shape("sphere", h=0.25)
    H = s.mean_curvature()
    mesh = dlap.to_meshio(s, H=H)
    assert isinstance(mesh, meshio.Mesh)
    assert mesh.cells[0].type == "quad" and mesh.cells[0].data.shape == (s.number_of_surfels, 4)
    np.testing.assert_array_equal(mesh.cell_data["H"][0], H)


def test_a_box_of_an_image_is_the_surface_of_its_voxels(tmp_path):
    # A raw NRRD written here; the box's surface is the one of the numpy sub-array, whose
    # surfels are the faces between a voxel of the box and a voxel outside it (or outside the box).
    rng = np.random.default_rng(7)
    nx, ny, nz = 21, 17, 13
    voxels = (rng.random((nz, ny, nx)) < 0.4).astype(np.uint8)  # C order [z, y, x]: x fastest
    path = tmp_path / "noise.nrrd"
    path.write_bytes(f"NRRD0004\ntype: uchar\ndimension: 3\nsizes: {nx} {ny} {nz}\nencoding: raw\n\n".encode() +
                     voxels.tobytes())
    lower, dims = (3, 2, 4), (11, 9, 6)
    part = dlap.DigitalSurface.from_file(str(path), box=(lower, dims))
    sub = voxels[lower[2]:lower[2] + dims[2], lower[1]:lower[1] + dims[1], lower[0]:lower[0] + dims[0]]
    padded = np.pad(sub, 1).astype(np.int8)
    faces = sum(int(np.abs(np.diff(padded, axis=a)).sum()) for a in range(3))
    assert part.number_of_surfels == faces
    # At the box's place in the image: the centroids of the array's surface moved by lower.
    same = dlap.DigitalSurface(sub.transpose(2, 1, 0).astype(bool), spacing=1.0, origin=lower)
    np.testing.assert_allclose(np.sort(part.centroids(), axis=0), np.sort(same.centroids(), axis=0), atol=1e-12)
    with pytest.raises(dlap.InputError, match="is not inside the image"):
        dlap.DigitalSurface.from_file(str(path), box=((0, 0, 10), dims))
    with pytest.raises(dlap.InputError, match="box: expected"):
        dlap.DigitalSurface.from_file(str(path), box=(lower,))
