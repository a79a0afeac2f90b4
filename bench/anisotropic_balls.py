#!/usr/bin/env python3
"""Balls sampled with anisotropic voxels: dlap on the anisotropic lattice and with --resample.

For each radius and voxel size, writes a NIfTI-1 file by hand (Gauss digitization of the ball
of radius r centred at 0 with voxels sx x sy x sz), runs `dlap normals` (II normals: the area
sum of mu) and `dlap curvature` (L_h, the default estimator; mean of H over the surfels from the
ASCII PLY), and prints a Markdown table of the errors against 4 pi r^2 and 1/r: on the
anisotropic lattice itself (the default) and, for anisotropic voxels, resampled to cubes of the
smallest size (--resample, the fallback).

    /usr/bin/python3 bench/anisotropic_balls.py [--dlap build/dlap] [--radii 10,20]
"""
import argparse
import json
import math
import os
import struct
import subprocess
import tempfile
import time


def write_ball_nifti(path, r, s, margin=2):
    n = [2 * (int(math.ceil(r / si)) + margin) + 1 for si in s]
    c = [(ni - 1) / 2 for ni in n]
    vox = bytearray(n[0] * n[1] * n[2])
    at = 0
    for k in range(n[2]):
        z = (k - c[2]) * s[2]
        for j in range(n[1]):
            y = (j - c[1]) * s[1]
            for i in range(n[0]):
                x = (i - c[0]) * s[0]
                vox[at] = 1 if x * x + y * y + z * z <= r * r else 0
                at += 1
    h = bytearray(348)  # NIfTI-1 header, fields as in nifti1.h
    struct.pack_into('<i', h, 0, 348)
    struct.pack_into('<8h', h, 40, 3, n[0], n[1], n[2], 1, 1, 1, 1)
    struct.pack_into('<hh', h, 70, 2, 8)  # DT_UINT8
    struct.pack_into('<8f', h, 76, 1, s[0], s[1], s[2], 1, 1, 1, 1)
    struct.pack_into('<f', h, 108, 352.0)
    h[123] = 2  # mm
    h[344:348] = b'n+1\0'
    with open(path, 'wb') as f:
        f.write(bytes(h) + b'\0' * 4 + bytes(vox))


def mean_face_property(ply, name):
    with open(ply) as f:
        lines = f.read().split('\n')
    i, nv, nf, props, element = 0, 0, 0, [], None
    while lines[i] != 'end_header':
        t = lines[i].split()
        if t[:2] == ['element', 'vertex']:
            nv, element = int(t[2]), 'v'
        elif t[:2] == ['element', 'face']:
            nf, element = int(t[2]), 'f'
        elif t and t[0] == 'property' and element == 'f':
            props.append(t[-1])
        i += 1
    i += 1
    column = props.index(name) - 1  # after the vertex list
    total = 0.0
    for line in lines[i + nv:i + nv + nf]:
        t = line.split()
        total += float(t[1 + int(t[0]) + column])
    return total / nf


def run(dlap, args):
    out = subprocess.run([dlap] + args + ['--json', '-q'], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--dlap', default='build/dlap')
    p.add_argument('--radii', default='10,20')
    a = p.parse_args()
    spacings = [(0.5, 0.5, 0.5), (0.5, 0.5, 1.0), (0.5, 0.5, 2.0), (0.5, 1.0, 2.0), (1.0, 1.0, 1.0), (1.0, 1.0, 2.0),
                (1.0, 1.0, 4.0)]
    print('| r | voxels | path | h | surfels | area error | mean H error | seconds |')
    print('|---|---|---|---|---|---|---|---|')
    with tempfile.TemporaryDirectory() as tmp:
        nii, ply = os.path.join(tmp, 'ball.nii'), os.path.join(tmp, 'ball.ply')
        for r in [float(v) for v in a.radii.split(',')]:
            for s in spacings:
                write_ball_nifti(nii, r, s)
                for path, extra in [('native', [])] + ([('resampled', ['--resample'])] if len(set(s)) > 1 else []):
                    start = time.time()
                    normals = run(a.dlap, ['normals', '--input', nii] + extra)
                    curvature = run(a.dlap, ['curvature', '--input', nii, '--ascii', '-o', ply] + extra)
                    seconds = time.time() - start
                    area = normals['area'] / (4 * math.pi * r * r) - 1
                    H = mean_face_property(ply, 'mean_curvature') * r - 1
                    print(f"| {r:g} | {' x '.join(f'{v:g}' for v in s)} | {path} | {curvature['h']:g} | "
                          f"{curvature['surfels']} | {100 * area:+.2f} % | {100 * H:+.2f} % | {seconds:.1f} |", flush=True)


if __name__ == '__main__':
    main()
