"""dlap: the pointwise-convergent Laplace-Beltrami operator of digital surfaces, from numpy.

Differential geometry directly on the boundary of a voxel set (Caissard, Coeurjolly, Lachaud,
Roussillon, JMIV 2019): normals, measures, the heat-kernel operator L_h, mean curvature,
spectra, heat diffusion and geodesic distances, in the physical units of the input.

    import numpy as np, dlap
    x, y, z = np.mgrid[-12:13, -12:13, -12:13] * 0.1
    s = dlap.DigitalSurface(x**2 + y**2 + z**2 <= 1, spacing=0.1, origin=(-1.2, -1.2, -1.2))
    H = s.mean_curvature()               # (n,) per surfel, 1/length
    values, vectors = s.eigenpairs(8)    # L_h phi = lambda phi
    s.write("ball.ply", H=H, phi=vectors)

Arrays are indexed [x, y, z]; every length is in the unit of the voxel size (an image's own
unit when it names one: DigitalSurface.length_unit), every area in its square, curvatures in
its inverse, eigenvalues in its inverse square. Errors: dlap.InputError (a ValueError) for bad
input, dlap.ResourceError (a MemoryError) when the memory limit (DLAP_MEMORY_LIMIT) is reached,
dlap.Error (a RuntimeError) otherwise. The manual's "Python" section has more.
"""

from ._dlap import (  # noqa: F401
    __version__,
    DigitalSurface,
    Error,
    HeatLaplacian,
    InputError,
    ResourceError,
    SurfaceOperator,
    mean_curvature_estimators,
    operator_names,
)

__all__ = [
    "DigitalSurface",
    "HeatLaplacian",
    "SurfaceOperator",
    "Error",
    "InputError",
    "ResourceError",
    "mean_curvature_estimators",
    "operator_names",
    "to_meshio",
]


def to_meshio(surface, **values):
    """The quads of `surface` as a meshio.Mesh, with per-surfel values as cell data.

    Each keyword argument is an array of shape (n,) or (n, k), n = surface.number_of_surfels;
    meshio then writes any format it knows (VTU, XDMF, ...): dlap.to_meshio(s, H=H).write("s.vtu").
    """
    import meshio
    import numpy as np

    cells = [("quad", np.asarray(surface.faces))]
    n = surface.number_of_surfels
    data = {}
    for name, value in values.items():
        array = np.asarray(value, dtype=float)
        if array.shape[:1] != (n,):
            raise InputError(f"to_meshio: {name} must have {n} rows (one per surfel); got shape {array.shape}")
        data[name] = [array]
    return meshio.Mesh(surface.vertices, cells, cell_data=data)
