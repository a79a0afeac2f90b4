"""Tutorial (Python): the first eigenfunctions of a segmented image's surface.

The shape of a segmented object is read from its image file, the spectrum of L_h computed on
its digital surface, and the eigenfunctions written as face properties: to PLY by dlap, and to
VTU through meshio (ParaView), and the eigenvalues to a CSV file.

    /usr/bin/python3 image_eigenfunctions.py [IMAGE] [--out DIR]

IMAGE defaults to the project's data/bunny-32.vol (a DGtal volume, voxel units: lengths in
voxels, eigenvalues in voxels⁻²). Any format of `dlap --help` works (NIfTI, NRRD, TIFF, ...);
a file that states its voxel size in mm gives eigenvalues in mm⁻².
"""
import argparse
import os

import numpy as np

import dlap

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("image", nargs="?", default=os.path.join(HERE, "..", "..", "data", "bunny-32.vol"))
    parser.add_argument("--out", default=".", help="folder for eigenfunctions.ply, .vtu and eigenvalues.csv")
    parser.add_argument("--count", type=int, default=6, help="number of eigenpairs")
    args = parser.parse_args()

    # 1. The image's object (values >= 1) and its digital surface, in the file's units.
    s = dlap.DigitalSurface.from_file(args.image)
    unit = s.length_unit or "voxel-size units"
    print(f"{os.path.basename(args.image)}: {s.number_of_surfels} surfels, voxel size {s.h} ({unit})")

    # 2. L_h with the default t (and II normals for its measures μ), then its spectrum:
    #    L_h φ = λ φ, λ ≤ 0 in ascending |λ|, φ orthonormal for the measures μ.
    L = s.heat_laplacian()
    values, vectors, report = L.eigenpairs(args.count, return_report=True,
                                           progress=lambda what, fraction: None)
    print(f"t = {L.t:.3f}, {report['evaluation']} evaluation, {report['operations']} Lanczos operations")
    for i, value in enumerate(values):
        print(f"  λ{i} = {value:.5f}")

    # 3. The eigenfunctions on the surface: PLY (phi_0 ... phi_k-1) and VTU with meshio.
    ply = os.path.join(args.out, "eigenfunctions.ply")
    s.write(ply, phi=vectors)
    vtu = os.path.join(args.out, "eigenfunctions.vtu")
    mesh = dlap.to_meshio(s, **{f"phi_{i}": vectors[:, i] for i in range(args.count)})
    mesh.write(vtu)
    csv = os.path.join(args.out, "eigenvalues.csv")
    np.savetxt(csv, values, header=f"eigenvalues of L_h (1/length^2, t = {L.t})")
    print(f"wrote {ply}, {vtu} and {csv}")

    # λ0 = 0 with a constant φ0 (L_h 1 = 0); the others are negative and ascending in |λ|.
    mu = L.measures
    constant = np.allclose(vectors[:, 0], vectors[0, 0], rtol=1e-6) and abs(mu @ vectors[:, 0] ** 2 - 1) < 1e-8
    ok = abs(values[0]) < 1e-8 and constant and np.all(np.diff(values) <= 1e-12) and np.all(values[1:] < 0)
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
