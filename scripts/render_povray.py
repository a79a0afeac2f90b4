#!/usr/bin/python3
"""Colour-mapped POV-Ray rendering of a scalar property of a dlap PLY surface.

usage: /usr/bin/python3 scripts/render_povray.py IN.ply OUT.png [options]

  --property NAME [NAME ...]  face or vertex property to show (default: mean_curvature);
                              several names make a montage of panels with one colour bar
  --grid ROWS COLS            layout of the montage (default: one row)
  --colours {vertex,face}     vertex (default): the face values averaged over the faces
                              around each vertex, interpolated across the faces (smoother);
                              face: one flat colour per face (per surfel)
  --shading {flat,smooth}     flat (default): the true surfels; smooth: vertex normals
                              averaged from the faces (--normal-smoothing N more passes,
                              default 2), which hides the staircase but may show artefacts
  --shadows                   soft shadows from an area light (slower; default: none)
  --range LO HI               colour range; values outside get the end colours
  --percentile P              otherwise the range is the P-th and (100-P)-th percentiles
                              (default 1), made symmetric about 0 (±max |.|) unless
  --sequential                sequential map over [LO, HI] (default: a diverging map
                              symmetric about 0, for signed curvature and eigenfunctions)
  --cmap NAME                 matplotlib colour map (default: RdBu_r, or viridis)
  --title TEXT                title of the picture
  --label TEXT                label of the colour bar (default: the property names)
  --panel-titles T [T ...]    one title per panel
  --spectrum-json FILE        what `dlap spectrum --json` printed: panel titles
                              "φk, λ = ..." for the properties phiK
                              (titles and labels may use matplotlib's $...$ mathtext)
  --up AXIS                   axis drawn upwards: x y z -x -y -z (default z; write a
                              negative one as --up=-y)
  --azimuth DEG               viewing direction about the up axis (default 35)
  --elevation DEG             and above the horizontal plane (default 25)
  --width PX                  width of the final PNG (default 720)
  --panel-size PX             size of each raw rendering (default: 1.5 x its width in OUT)
  --png {dithered,palette,full}  dithered (default): 256-colour palette, Floyd-Steinberg;
                              palette: the same without dithering; full: 24-bit RGB
  --threads N                 POV-Ray worker threads (default 2)
  --keep-scene FILE.pov       keep the POV-Ray scene of the first panel
  --povray PATH               the POV-Ray binary (default: povray on PATH)

Reads the PLY files that dlap writes (binary little- or big-endian, or ASCII; vertices
x y z, faces as vertex index lists, scalar face and vertex properties), maps the property
to colours, writes a POV-Ray scene (a mesh2 with vertex_vectors, optional normal_vectors,
a texture_list of 256 levels of the colour map and face_indices that split each quad into
two triangles; a perspective camera fitted to the surface from the azimuth and elevation;
a key and a fill light near the eye, soft ambient, white background), runs POV-Ray
headless (+W +H +A -D), crops the raw image and adds a title and a colour bar with
matplotlib.

Needs POV-Ray 3.7 (Debian: apt-get install povray) and matplotlib with its numpy and PIL
(Debian: apt-get install python3-matplotlib). Exit status: 0 done, 2 bad usage or input
(missing file, unknown property, bad PLY), 3 a dependency is missing, 4 POV-Ray failed.

Example (scripts/make_pictures.sh makes every picture of doc/pictures/ this way):
  build/dlap curvature --shape goursat --h 0.1 --estimator lh --c 1.5 --radius-k 3 -o goursat.ply
  /usr/bin/python3 scripts/render_povray.py goursat.ply goursat.png \\
      --property mean_curvature --range -0.35 0.35 --label "mean curvature Ĥ (L_h)"
  build/dlap spectrum --shape goursat --h 0.25 --count 8 --json -o phi.ply > phi.json
  /usr/bin/python3 scripts/render_povray.py phi.ply phi.png --property phi1 phi2 phi3 \\
      phi4 --grid 2 2 --spectrum-json phi.json
"""
import argparse
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

PROGRAM = "render_povray.py"
TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
         "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
         "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}
LEVELS = 256  # colour levels in the POV-Ray texture_list


def fail(message, code=2):
    print(PROGRAM + ": error: " + message, file=sys.stderr)
    sys.exit(code)


def warn(message):
    print(PROGRAM + ": warning: " + message, file=sys.stderr)


# ----------------------------------------------------------------------------- PLY reading

def parse_header(path, blob):
    if not blob.startswith(b"ply"):
        fail(path + " is not a PLY file (no 'ply' magic)")
    match = re.search(rb"end_header\r?\n", blob)
    if not match:
        fail(path + " is not a PLY file (no end_header)")
    header = blob[:match.start()].decode("ascii", "replace").splitlines()
    fmt, elements = None, []
    for number, line in enumerate(header, 1):
        words = line.split()
        if not words or words[0] in ("ply", "comment", "obj_info"):
            continue
        try:
            if words[0] == "format":
                fmt = words[1]
            elif words[0] == "element":
                elements.append({"name": words[1], "count": int(words[2]), "props": []})
            elif words[0] == "property":
                if words[1] == "list":
                    elements[-1]["props"].append((words[4], TYPES[words[2]], TYPES[words[3]]))
                else:
                    elements[-1]["props"].append((words[2], TYPES[words[1]], None))
            else:
                raise ValueError(words[0])
        except (IndexError, KeyError, ValueError):
            fail("%s: cannot read PLY header line %d: %s" % (path, number, line))
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        fail("%s: unsupported PLY format %s" % (path, fmt))
    return fmt, elements, blob[match.end():]


def as_table(lists, np):
    """A list of index lists as a 2-D array when they all have the same length."""
    if lists and all(len(row) == len(lists[0]) for row in lists):
        return np.array(lists, dtype=np.int64).reshape(len(lists), len(lists[0]))
    return lists


def read_ply(path, np):
    """Returns {element: {property: numpy array}}; list properties as 2-D arrays (rows of the
    same length) or lists of arrays."""
    try:
        with open(path, "rb") as f:
            blob = f.read()
    except OSError as e:
        fail("cannot read %s: %s" % (path, e.strerror or e))
    fmt, elements, body = parse_header(path, blob)
    data = {}
    if fmt == "ascii":
        tokens = body.split()
        pos = 0
        for element in elements:
            count, props = element["count"], element["props"]
            columns = {}
            if count and all(p[2] is None for p in props):
                n = len(props)
                block = np.array(tokens[pos:pos + n * count], dtype=float)
                if block.size != n * count:
                    fail("%s: truncated ASCII PLY element %s" % (path, element["name"]))
                block = block.reshape(count, n)
                for i, p in enumerate(props):
                    columns[p[0]] = block[:, i]
                pos += n * count
            elif count:
                rows = {p[0]: [] for p in props}
                try:
                    for _ in range(count):
                        for name, kind, item in props:
                            if item is None:
                                rows[name].append(float(tokens[pos]))
                                pos += 1
                            else:
                                k = int(tokens[pos])
                                rows[name].append([int(float(t)) for t in tokens[pos + 1:pos + 1 + k]])
                                pos += 1 + k
                except (IndexError, ValueError):
                    fail("%s: truncated or malformed ASCII PLY element %s" % (path, element["name"]))
                for name, kind, item in props:
                    columns[name] = as_table(rows[name], np) if item is not None else np.array(rows[name])
            data[element["name"]] = columns
    else:
        order = "<" if fmt == "binary_little_endian" else ">"
        pos = 0
        for element in elements:
            count, props = element["count"], element["props"]
            columns, done = {}, False
            lists = [p for p in props if p[2] is not None]
            if count and len(lists) <= 1:
                # Fast path: every list has the length of the first row's list.
                fields, length = [], 0
                offset = pos
                for name, kind, item in props:
                    if item is None:
                        offset += np.dtype(kind).itemsize
                    else:
                        if offset + np.dtype(kind).itemsize > len(body):
                            break
                        length = int(np.frombuffer(body, order + kind, 1, offset)[0])
                        break
                for name, kind, item in props:
                    if item is None:
                        fields.append((name, order + kind))
                    else:
                        fields.append((name + "#count", order + kind))
                        fields.append((name, order + item, (length,)))
                dtype = np.dtype(fields)
                if pos + dtype.itemsize * count <= len(body):
                    table = np.frombuffer(body, dtype, count, pos)
                    if not lists or np.all(table[lists[0][0] + "#count"] == length):
                        for name, kind, item in props:
                            columns[name] = np.array(table[name])
                        pos += dtype.itemsize * count
                        done = True
            if count and not done:
                rows = {p[0]: [] for p in props}
                try:
                    for _ in range(count):
                        for name, kind, item in props:
                            if item is None:
                                (value,) = struct.unpack_from(order + np.dtype(kind).char, body, pos)
                                rows[name].append(value)
                                pos += np.dtype(kind).itemsize
                            else:
                                (k,) = struct.unpack_from(order + np.dtype(kind).char, body, pos)
                                pos += np.dtype(kind).itemsize
                                rows[name].append(list(struct.unpack_from(
                                    order + "%d%s" % (k, np.dtype(item).char), body, pos)))
                                pos += k * np.dtype(item).itemsize
                except struct.error:
                    fail("%s: truncated binary PLY element %s" % (path, element["name"]))
                for name, kind, item in props:
                    columns[name] = as_table(rows[name], np) if item is not None else np.array(rows[name])
            data[element["name"]] = columns
    return data


def surface(path, data, np):
    """Returns (points (V, 3), faces): faces a (F, k) array, or a list of index arrays when
    the faces have different numbers of vertices."""
    vertex, face = data.get("vertex", {}), data.get("face", {})
    if not all(c in vertex for c in "xyz"):
        fail(path + " has no vertex coordinates x y z")
    points = np.stack([vertex["x"], vertex["y"], vertex["z"]], axis=1).astype(float)
    indices = face.get("vertex_indices", face.get("vertex_index"))
    if indices is None or len(indices) == 0:
        fail(path + " has no faces")
    if isinstance(indices, np.ndarray):
        faces = indices.astype(np.int64)
        flat = faces.ravel()
        if faces.ndim != 2 or faces.shape[1] < 3:
            fail(path + " has faces with fewer than 3 vertices")
    else:
        faces = [np.asarray(p, dtype=np.int64) for p in indices]
        if min(len(p) for p in faces) < 3:
            fail(path + " has faces with fewer than 3 vertices")
        flat = np.concatenate(faces)
    if flat.min() < 0 or flat.max() >= len(points):
        fail(path + " has faces with vertex indices out of range")
    return points, faces


def triangles_of(faces, np):
    """Fan triangulation; returns (triangles (T, 3), face of each triangle (T,))."""
    if isinstance(faces, np.ndarray):
        k = faces.shape[1]
        tris = [faces[:, [0, j, j + 1]] for j in range(1, k - 1)]
        owner = np.tile(np.arange(len(faces)), k - 2)
        return np.concatenate(tris), owner
    tris, owner = [], []
    for f, p in enumerate(faces):
        for j in range(1, len(p) - 1):
            tris.append((p[0], p[j], p[j + 1]))
            owner.append(f)
    return np.array(tris, dtype=np.int64), np.array(owner)


def property_values(path, data, name, faces, n_vertices, np):
    """Returns (face_values, vertex_values) of a face or vertex property."""
    vertex, face = data.get("vertex", {}), data.get("face", {})
    if name in face and not isinstance(face[name], list) and face[name].ndim == 1:
        f_values = face[name].astype(float)
        return f_values, face_to_vertex(f_values, faces, n_vertices, np)
    if name in vertex and vertex[name].ndim == 1 and name not in ("x", "y", "z"):
        v_values = vertex[name].astype(float)
        if isinstance(faces, np.ndarray):
            f_values = v_values[faces].mean(axis=1)
        else:
            f_values = np.array([v_values[p].mean() for p in faces])
        return f_values, v_values
    scalars = [n for n, c in face.items() if not isinstance(c, list) and c.ndim == 1] + \
              [n for n, c in vertex.items() if c.ndim == 1 and n not in ("x", "y", "z")]
    fail("%s has no face or vertex property '%s' (it has: %s)" %
         (path, name, ", ".join(scalars) if scalars else "none"))


def face_to_vertex(f_values, faces, n_vertices, np):
    """Mean of the values of the faces around each vertex."""
    total, count = np.zeros(n_vertices), np.zeros(n_vertices)
    if isinstance(faces, np.ndarray):
        np.add.at(total, faces.ravel(), np.repeat(f_values, faces.shape[1]))
        np.add.at(count, faces.ravel(), 1.0)
    else:
        for value, p in zip(f_values, faces):
            total[p] += value
            count[p] += 1.0
    return total / np.maximum(count, 1.0)


def vertex_normals(points, tris, passes, np):
    """Area-weighted vertex normals, then `passes` rounds of averaging over the triangles."""
    n_t = np.cross(points[tris[:, 1]] - points[tris[:, 0]], points[tris[:, 2]] - points[tris[:, 0]])
    normals = np.zeros_like(points)
    for j in range(3):
        np.add.at(normals, tris[:, j], n_t)
    for _ in range(passes):
        summed = normals[tris].sum(axis=1)
        normals = np.zeros_like(points)
        for j in range(3):
            np.add.at(normals, tris[:, j], summed)
    length = np.linalg.norm(normals, axis=1)
    length[length == 0] = 1.0
    return normals / length[:, None]


# ----------------------------------------------------------------------------- POV-Ray

def rotate_up(points, up, np):
    """Rotates the points (a cyclic permutation of the axes, then a half turn about x for a
    negative axis) so that the axis `up` points along +z."""
    axis = "xyz".index(up[-1])
    p = np.roll(points, 2 - axis, axis=1)  # axis -> z, keeps the orientation
    if up.startswith("-"):
        p = p * np.array([1.0, -1.0, -1.0])
    return p


def camera_frame(azimuth, elevation, np):
    """Right-handed frame with z up: view direction d (from the surface to the eye), right, up."""
    a, e = np.radians(azimuth), np.radians(elevation)
    d = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    right = np.cross([0.0, 0.0, 1.0], d)
    if np.linalg.norm(right) < 1e-9:
        right = np.array([0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(d, right)
    return d, right, up


def pov(v):
    """A right-handed z-up vector as a POV-Ray (left-handed, y-up) vector."""
    return "<%.6f, %.6f, %.6f>" % (v[0], v[2], v[1])


def write_scene(path, points, normals, tris, tri_textures, colours, azimuth, elevation, shadows, np,
                aspect=1.0):
    centre = (points.min(axis=0) + points.max(axis=0)) / 2
    p = points - centre
    scale = np.abs(p).max()
    p = p / scale
    d, right, up = camera_frame(azimuth, elevation, np)
    angle = 28.0  # horizontal field of view, degrees
    tan_h = np.tan(np.radians(angle) / 2)
    tan_v = tan_h / aspect
    u, v, w = p @ right, p @ up, p @ d
    # Camera centred on the projected extent, at the smallest distance that sees every vertex.
    u0, v0 = (u.min() + u.max()) / 2, (v.min() + v.max()) / 2
    distance = max(np.max(w + np.abs(u - u0) / tan_h), np.max(w + np.abs(v - v0) / tan_v)) * 1.04
    target = u0 * right + v0 * up
    eye = target + distance * d
    # Lights near the eye, above it and to its right, so that the three orientations of
    # the surfels that face the camera are all lit (a digital surface is axis-aligned).
    light_key = target + 8.0 * (d + 0.6 * up - 0.25 * right)
    light_fill = target + 8.0 * (d + 0.5 * right - 0.1 * up)
    out = []
    out.append("// written by scripts/render_povray.py\n#version 3.7;\n")
    out.append("global_settings { assumed_gamma 1.0 ambient_light rgb <1, 1, 1> }\n")
    out.append("background { rgb <1, 1, 1> }\n")
    out.append("camera { perspective location %s sky <0, 1, 0> right x * %.6f up y "
               "angle %.3f look_at %s }\n" % (pov(eye), aspect, angle, pov(target)))
    if shadows:  # soft shadows from an area light
        out.append("light_source { %s rgb <0.78, 0.78, 0.76> area_light %s, %s, 4, 4 adaptive 1 "
                   "jitter circular orient }\n" % (pov(light_key), pov(0.8 * right), pov(0.8 * up)))
    else:
        out.append("light_source { %s rgb <0.78, 0.78, 0.76> shadowless }\n" % pov(light_key))
    out.append("light_source { %s rgb <0.36, 0.37, 0.40> shadowless }\n" % pov(light_fill))
    out.append("#declare F = finish { ambient 0.2 diffuse 0.8 specular 0.12 roughness 0.05 }\n")
    out.append("mesh2 {\n vertex_vectors { %d,\n" % len(p))
    out.append(",\n".join("<%.5f,%.5f,%.5f>" % (x, z, y) for x, y, z in p.tolist()))
    out.append("\n }\n")
    if normals is not None:
        out.append(" normal_vectors { %d,\n" % len(normals))
        out.append(",\n".join("<%.4f,%.4f,%.4f>" % (x, z, y) for x, y, z in normals.tolist()))
        out.append("\n }\n")
    out.append(" texture_list { %d,\n" % len(colours))
    out.append("\n".join("  texture { pigment { rgb <%.4f,%.4f,%.4f> } finish { F } }" % tuple(c)
                         for c in colours))
    out.append("\n }\n face_indices { %d,\n" % len(tris))
    if tri_textures.ndim == 1:
        rows = ("<%d,%d,%d>,%d" % (a, b, c, t) for (a, b, c), t in zip(tris.tolist(), tri_textures.tolist()))
    else:
        rows = ("<%d,%d,%d>,%d,%d,%d" % (a, b, c, s, t, r)
                for (a, b, c), (s, t, r) in zip(tris.tolist(), tri_textures.tolist()))
    out.append(",\n".join(rows))
    out.append("\n }\n}\n")
    with open(path, "w") as f:
        f.write("".join(out))


def run_povray(binary, scene, image, width, height, threads):
    command = [binary, "+I" + scene, "+O" + image, "+W%d" % width, "+H%d" % height,
               "+A0.1", "+AM2", "+R3", "+FN", "-D", "-V", "-GS", "-GR", "+WT%d" % threads,
               "+L" + os.path.dirname(scene)]
    try:
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    except OSError as e:
        fail("cannot run POV-Ray (%s): %s; install it with: apt-get install povray" % (binary, e), 3)
    if result.returncode != 0 or not os.path.exists(image):
        # POV-Ray's messages after its banner (which ends at the first "==== [...]" line).
        messages = (result.stderr + result.stdout).decode("utf-8", "replace").splitlines()
        starts = [i for i, line in enumerate(messages) if line.startswith("====")]
        shown = messages[starts[0]:] if starts else messages[-25:]
        sys.stderr.write("".join(line + "\n" for line in shown[-40:]))
        fail("POV-Ray failed with exit code %d: %s" % (result.returncode, " ".join(command)), 4)


def crop_white(image, np, margin=6):
    """Crops an RGB(A) float image to its non-white content plus a margin."""
    rgb = image[:, :, :3]
    mask = np.any(rgb < 0.985, axis=2)
    if not mask.any():
        return image
    rows, cols = np.where(mask.any(axis=1))[0], np.where(mask.any(axis=0))[0]
    r0, r1 = max(rows[0] - margin, 0), min(rows[-1] + margin + 1, image.shape[0])
    c0, c1 = max(cols[0] - margin, 0), min(cols[-1] + margin + 1, image.shape[1])
    return image[r0:r1, c0:c1]


# ----------------------------------------------------------------------------- main

def main():
    class Help(argparse.Action):
        def __call__(self, parser, namespace, values, option_string=None):
            print(__doc__.strip())
            parser.exit()

    parser = argparse.ArgumentParser(prog=PROGRAM, add_help=False,
                                     usage="%(prog)s IN.ply OUT.png [options] (--help: all of them)")
    parser.add_argument("-h", "--help", action=Help, nargs=0)
    parser.add_argument("input", help="PLY surface written by dlap")
    parser.add_argument("output", help="PNG picture to write")
    parser.add_argument("--property", nargs="+", default=["mean_curvature"])
    parser.add_argument("--grid", nargs=2, type=int, metavar=("ROWS", "COLS"))
    parser.add_argument("--colours", "--colors", choices=("vertex", "face"), default="vertex")
    parser.add_argument("--shading", choices=("smooth", "flat"), default="flat")
    parser.add_argument("--shadows", action="store_true")
    parser.add_argument("--up", choices=("x", "y", "z", "-x", "-y", "-z"), default="z")
    parser.add_argument("--normal-smoothing", type=int, default=2)
    parser.add_argument("--range", nargs=2, type=float, metavar=("LO", "HI"))
    parser.add_argument("--percentile", type=float, default=1.0)
    parser.add_argument("--sequential", action="store_true")
    parser.add_argument("--cmap")
    parser.add_argument("--title", default="")
    parser.add_argument("--label")
    parser.add_argument("--panel-titles", nargs="+")
    parser.add_argument("--spectrum-json")
    parser.add_argument("--azimuth", type=float, default=35.0)
    parser.add_argument("--elevation", type=float, default=25.0)
    parser.add_argument("--width", type=int, default=720)
    parser.add_argument("--panel-size", type=int)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--png", choices=("dithered", "palette", "full"), default="dithered")
    parser.add_argument("--keep-scene")
    parser.add_argument("--povray", default="povray")
    args = parser.parse_args()

    if not 0 <= args.percentile < 50:
        fail("--percentile must be in [0, 50)")
    if args.range and not args.range[0] < args.range[1]:
        fail("--range needs LO < HI")
    if args.width < 100:
        fail("--width must be at least 100 pixels")
    try:
        import numpy as np
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail("matplotlib and numpy are needed (%s); install them with: apt-get install "
             "python3-matplotlib" % e, 3)
    binary = shutil.which(args.povray)
    if binary is None:
        fail("POV-Ray (%s) is not installed; install it with: apt-get install povray" % args.povray, 3)
    cmap_name = args.cmap or ("viridis" if args.sequential else "RdBu_r")
    try:
        cmap = matplotlib.colormaps[cmap_name]
    except KeyError:
        fail("unknown matplotlib colour map '%s'" % cmap_name)
    n_panels = len(args.property)
    rows, cols = args.grid if args.grid else (1, n_panels)
    if rows * cols < n_panels:
        fail("--grid %d %d has fewer cells than the %d properties" % (rows, cols, n_panels))
    titles = args.panel_titles
    if titles and len(titles) != n_panels:
        fail("--panel-titles needs one title per property (%d)" % n_panels)
    if args.spectrum_json and not titles:
        try:
            with open(args.spectrum_json) as f:
                eigenvalues = json.load(f)["eigenvalues"]
        except (OSError, ValueError, KeyError) as e:
            fail("cannot read the eigenvalues from %s: %s" % (args.spectrum_json, e))
        titles = []
        for name in args.property:
            m = re.fullmatch(r"phi(\d+)", name)
            if m and int(m.group(1)) < len(eigenvalues):
                value = ("%.4g" % eigenvalues[int(m.group(1))]).replace("-", "\u2212")
                titles.append(r"$\varphi_{%s}$,  $\lambda$ = %s" % (m.group(1), value))
            else:
                titles.append(name)
    if n_panels == 1 and titles and not args.title:
        args.title, titles = titles[0], None

    data = read_ply(args.input, np)
    points, faces = surface(args.input, data, np)
    points = rotate_up(points, args.up, np)
    tris, owner = triangles_of(faces, np)
    values = [property_values(args.input, data, name, faces, len(points), np) for name in args.property]
    for name, (f_values, v_values) in zip(args.property, values):
        if not np.all(np.isfinite(f_values)):
            warn("%s: %d non-finite values of %s (drawn grey)" % (args.input, int(np.sum(~np.isfinite(f_values))), name))

    # One colour range for all panels.
    shown = np.concatenate([(v if args.colours == "vertex" else f) for f, v in values])
    finite = shown[np.isfinite(shown)]
    if finite.size == 0:
        fail("the property has no finite values")
    if args.range:
        lo, hi = args.range
    else:
        lo, hi = (float(np.percentile(finite, args.percentile)), float(np.percentile(finite, 100 - args.percentile)))
        if not args.sequential:
            hi = max(abs(lo), abs(hi))
            lo = -hi
    if not hi > lo:
        lo, hi = lo - 1.0, hi + 1.0
    norm = matplotlib.colors.Normalize(vmin=lo, vmax=hi)
    colours = [cmap(i / (LEVELS - 1))[:3] for i in range(LEVELS)] + [(0.6, 0.6, 0.6)]
    colours = [[c ** 2.2 for c in rgb] for rgb in colours]  # sRGB to linear (assumed_gamma 1)

    # Raw renderings, one per panel.
    dpi = 100.0
    width_in = args.width / dpi
    bar_in = 1.05
    cell_w = (width_in - bar_in) / cols
    cell_px = args.panel_size or int(round(cell_w * dpi * 1.5))
    normals = None
    if args.shading == "smooth":
        normals = vertex_normals(points, tris, max(args.normal_smoothing, 0), np)
    renders = []
    work = tempfile.mkdtemp(prefix="render_povray.")
    try:
        for k, (name, (f_values, v_values)) in enumerate(zip(args.property, values)):
            def level(x):
                t = np.clip((x - lo) / (hi - lo), 0.0, 1.0)
                idx = np.rint(t * (LEVELS - 1)).astype(np.int64)
                idx[~np.isfinite(x)] = LEVELS
                return idx
            if args.colours == "vertex":
                tri_textures = level(v_values)[tris]
            else:
                tri_textures = level(f_values)[owner]
            scene = os.path.join(work, "panel%d.pov" % k)
            write_scene(scene, points, normals, tris, tri_textures, colours, args.azimuth, args.elevation,
                        args.shadows, np)
            if k == 0 and args.keep_scene:
                shutil.copyfile(scene, args.keep_scene)
            image = os.path.join(work, "panel%d.png" % k)
            run_povray(binary, scene, image, cell_px, cell_px, args.threads)
            renders.append(crop_white(plt.imread(image), np))
            print("%s: rendered %s (%d triangles, %dx%d px)" % (PROGRAM, name, len(tris), cell_px, cell_px))
    finally:
        shutil.rmtree(work, ignore_errors=True)

    # Compositing: panels, colour bar, title.
    aspect = max(r.shape[0] / r.shape[1] for r in renders)
    title_in = 0.45 if args.title else 0.12
    panel_title_in = 0.3 if titles else 0.0
    cell_h = cell_w * min(aspect, 1.25) + panel_title_in
    height_in = rows * cell_h + title_in + 0.1
    figure = plt.figure(figsize=(width_in, height_in), dpi=dpi)
    for k, render in enumerate(renders):
        r, c = divmod(k, cols)
        left = c * cell_w / width_in
        bottom = (height_in - title_in - (r + 1) * cell_h) / height_in
        ax = figure.add_axes([left, bottom, cell_w / width_in, (cell_h - panel_title_in) / height_in])
        ax.imshow(render, interpolation="antialiased")
        ax.set_axis_off()
        if titles:
            ax.set_title(titles[k], fontsize=11, pad=3)
    bar_h = min(rows * cell_h * 0.75, 4.2)
    bar_bottom = (height_in - title_in - rows * cell_h / 2 - bar_h / 2) / height_in
    bar_ax = figure.add_axes([(cols * cell_w + 0.12) / width_in, bar_bottom, 0.2 / width_in, bar_h / height_in])
    extend = {(False, False): "neither", (True, False): "min", (False, True): "max", (True, True): "both"}[
        (bool(finite.min() < lo), bool(finite.max() > hi))]
    bar = figure.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), cax=bar_ax, extend=extend)
    bar.set_label(args.label or ", ".join(args.property), fontsize=10)
    bar.ax.tick_params(labelsize=9)
    if args.title:
        figure.text(0.5, 1 - 0.06 / height_in, args.title, ha="center", va="top", fontsize=13)
    try:
        figure.savefig(args.output, dpi=dpi, facecolor="white")
    except OSError as e:
        fail("cannot write %s: %s" % (args.output, e.strerror or e))
    plt.close(figure)
    if args.png != "full":
        try:
            from PIL import Image
            with Image.open(args.output) as picture:
                rgb = picture.convert("RGB")
            palette = rgb.quantize(colors=256, method=Image.Quantize.MEDIANCUT)
            if args.png == "dithered":
                palette = rgb.quantize(palette=palette, dither=Image.Dither.FLOYDSTEINBERG)
            # Pure white stays pure white (the background), whatever the quantizer chose.
            colours = palette.getpalette()[:768]
            colours += [0] * (768 - len(colours))
            indices = np.array(palette)
            white = np.all(np.array(rgb) == 255, axis=2)
            if white.any():
                entry = int(np.bincount(indices[white].ravel(), minlength=256).argmax())
                colours[3 * entry:3 * entry + 3] = [255, 255, 255]
                indices[white] = entry
            palette = Image.fromarray(indices.astype(np.uint8), "P")
            palette.putpalette(colours)
            palette.save(args.output, optimize=True)
        except ImportError:
            warn("PIL is missing: %s stays a full-colour PNG" % args.output)
        except Exception as e:  # the full-colour PNG is still there
            warn("could not reduce %s to a palette: %s" % (args.output, e))
    print("%s: wrote %s (%s, range [%.4g, %.4g], %d bytes)" %
          (PROGRAM, args.output, ", ".join(args.property), lo, hi, os.path.getsize(args.output)))


if __name__ == "__main__":
    main()
