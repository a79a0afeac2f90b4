"""What the Python module adds to the library's own work: the same computations timed from
Python and through the dlap tool, and the cost of reading a numpy volume.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [--dlap build/dlap] [--h 0.02 0.01]

Prints one line per case (seconds, best of --repeat runs). Results: doc/benchmarks.md.
"""
import argparse
import subprocess
import time

import numpy as np

import dlap


def best(f, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def python_laplace(h):
    s = dlap.DigitalSurface.from_shape("sphere", h=h)
    c = s.centroids()
    s.heat_laplacian().apply(c[:, 2] / np.linalg.norm(c, axis=1))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dlap", default="build/dlap")
    parser.add_argument("--h", type=float, nargs="+", default=[0.02, 0.01])
    parser.add_argument("--side", type=int, nargs="+", default=[128, 256])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    for h in args.h:
        tool = best(lambda: subprocess.run([args.dlap, "laplace", "--shape", "sphere", "--h", str(h), "-q"],
                                           check=True, capture_output=True), args.repeat)
        python = best(lambda: python_laplace(h), args.repeat)
        print(f"laplace z on the unit sphere, h = {h}: dlap tool {tool:.3f} s (whole process), Python {python:.3f} s")
    for side in args.side:
        i, j, k = np.ogrid[:side, :side, :side]
        r = side / 2 - 2
        volume = (i - side / 2) ** 2 + (j - side / 2) ** 2 + (k - side / 2) ** 2 <= r * r
        for dtype in (bool, np.uint16, np.float32):
            array = volume.astype(dtype)
            seconds = best(lambda: dlap.DigitalSurface(array), args.repeat)
            strided = np.asfortranarray(array)
            strided_seconds = best(lambda: dlap.DigitalSurface(strided), args.repeat)
            print(f"DigitalSurface of a {side}^3 {np.dtype(dtype).name} ball: {seconds:.3f} s "
                  f"(Fortran order {strided_seconds:.3f} s)")
        shape_seconds = best(lambda: dlap.DigitalSurface.from_shape("sphere", params=[r], h=1.0), args.repeat)
        print(f"  the same ball digitized by from_shape: {shape_seconds:.3f} s")


if __name__ == "__main__":
    main()
