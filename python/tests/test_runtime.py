"""The module as a Python citizen: errors, progress, Ctrl-C, the GIL, reference counts."""
import gc
import os
import subprocess
import sys
import textwrap
import threading
import time
import tracemalloc

import numpy as np
import pytest

import dlap
from conftest import cli_path


def run_python(code, **env):
    """Runs `code` in a fresh interpreter (the same one, with this module's path)."""
    environment = dict(os.environ, **env)
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          env=environment, timeout=300)


def test_errors_are_python_exceptions_with_the_tool_messages():
    assert issubclass(dlap.InputError, ValueError)
    assert issubclass(dlap.ResourceError, MemoryError)
    assert issubclass(dlap.Error, RuntimeError)
    with pytest.raises(dlap.InputError) as python:
        dlap.DigitalSurface.from_formula("x^2+y^2+z^2-", h=0.1)
    tool = subprocess.run([cli_path(), "surface", "--formula", "x^2+y^2+z^2-", "--h", "0.1"], capture_output=True, text=True)
    assert tool.returncode == 2
    assert str(python.value) in tool.stderr


def test_the_memory_limit_raises_memory_error():
    done = run_python("""
        import dlap
        try:
            dlap.DigitalSurface.from_shape("sphere", h=0.002)
        except MemoryError as e:
            print("MemoryError:", type(e).__name__, e)
    """, DLAP_MEMORY_LIMIT="10M")
    assert "MemoryError: ResourceError" in done.stdout, done.stderr
    assert "memory limit" in done.stdout


def test_progress_reports_fractions_up_to_one():
    s = dlap.DigitalSurface.from_shape("sphere", h=0.05)
    seen = []
    s.normals("ii", progress=lambda what, fraction: seen.append((what, fraction)))
    assert seen and all(what == "II normals" for what, _ in seen)
    # Worker threads report as they finish their ranges: in any order, the last one at 1.
    fractions = [f for _, f in seen]
    assert max(fractions) == pytest.approx(1.0)
    assert all(0 < f <= 1 for f in fractions)
    assert len(set(fractions)) == len(fractions)  # each range counted once
    lanczos = []
    s.eigenpairs(4, progress=lambda what, fraction: lanczos.append(what))
    assert lanczos and lanczos[0].startswith("Lanczos")


def test_an_exception_in_the_callback_stops_the_computation_and_propagates():
    s = dlap.DigitalSurface.from_shape("sphere", h=0.05)

    def stop(what, fraction):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        s.normals("ii", progress=stop)
    assert s.normals_info is None  # the surface kept no half-estimated normals

    def fail(what, fraction):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        s.eigenpairs(4, progress=fail)
    with pytest.raises(TypeError):
        s.normals("ii", progress=lambda: None)  # a callback of the wrong signature


@pytest.mark.parametrize("h", [0.1, 0.05])
def test_a_callback_calling_back_into_its_surface_raises_instead_of_crashing(h):
    # In a fresh interpreter: before the fix this segfaulted (h = 0.1) or hung (h = 0.05).
    result = run_python(f"""
        import dlap
        s = dlap.DigitalSurface.from_shape("sphere", h={h})
        def reenter(what, fraction):
            s.mean_curvature("ii")
        try:
            s.heat_laplacian(progress=reenter)
        except RuntimeError as e:
            print("raised:", e)
        other = dlap.DigitalSurface.from_shape("sphere", h=0.2)
        calls = []
        s.normals("ii", progress=lambda what, fraction: calls.append(other.centroids().shape))
        print("other surface:", len(calls) > 0, calls[0] == (len(other), 3))
        print("after:", s.mean_curvature("ii").shape[0] == len(s))
    """)
    assert result.returncode == 0, result.stderr
    assert "raised: DigitalSurface: a progress callback called a method of a surface whose computation" in result.stdout
    assert "other surface: True True" in result.stdout  # another surface's methods stay callable
    assert "after: True" in result.stdout


# Ctrl-C is checked every 256 surfels (II normals) or after each product with L_h (Lanczos).
# The call runs once to the end (T seconds; the surface is refined until T > 1 s, whatever the
# machine's speed), then again with SIGINT after 0.3 s: it must stop well before T (a call that
# ignored the signal would raise KeyboardInterrupt only at its end).
@pytest.mark.parametrize("call, h", [("s.normals('ii')", 0.01), ("s.eigenpairs(16, evaluation='exact')", 0.04)])
def test_ctrl_c_interrupts_a_long_computation(call, h):
    done = run_python(f"""
        import os, signal, threading, time, dlap
        h = {h}
        while True:
            s = dlap.DigitalSurface.from_shape("sphere", h=h)
            s.normals("trivial")
            start = time.time()
            {call}
            full = time.time() - start
            if full > 1.0 or h < 0.002:
                break
            h *= 0.7
        threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        start = time.time()
        try:
            {call}
            print("finished", time.time() - start, full)
        except KeyboardInterrupt:
            print("interrupted after", time.time() - start, full)
    """)
    assert "interrupted after" in done.stdout, done.stdout + done.stderr
    elapsed, full = (float(w) for w in done.stdout.split()[-2:])
    assert full > 1.0, done.stdout
    assert elapsed < 0.3 + 0.5 * (full - 0.3), done.stdout


def test_long_calls_release_the_gil():
    s = dlap.DigitalSurface.from_shape("sphere", h=0.02)
    L = s.heat_laplacian()
    # Enough columns for one apply to last 0.3 s or more (GEMM cost grows with them), so that
    # the bound below stays far above the scheduler's time slices on a loaded machine.
    f = s.centroids()
    while True:
        start = time.perf_counter()
        L.apply(f)
        one_apply = time.perf_counter() - start
        if one_apply > 0.3 or f.shape[1] >= 96:
            break
        f = np.hstack([f, f])
    ticks = []
    running = threading.Event()
    finished = threading.Event()

    def work():
        running.set()
        start = time.perf_counter()
        while time.perf_counter() - start < max(1.0, 3 * one_apply):
            L.apply(f)
        finished.set()

    worker = threading.Thread(target=work)
    worker.start()
    running.wait()
    while not finished.is_set():
        ticks.append(time.perf_counter())
    worker.join()
    gaps = np.diff(ticks)
    # Holding the GIL through an apply would stall this loop for a whole apply. The copies of f
    # in and of L f out hold it (rightly): up to 0.11 s of a 0.35 s apply measured with the
    # whole suite in one process, hence half an apply as the bound.
    assert len(ticks) > 1000 and gaps.max() < 0.5 * one_apply, (gaps.max(), one_apply)


def test_no_reference_or_memory_leak_over_1000_calls():
    s = dlap.DigitalSurface.from_shape("sphere", h=0.2)
    L = s.heat_laplacian()
    f = np.ascontiguousarray(s.centroids()[:, 2])
    for _ in range(10):  # warm-up: caches, interned strings
        L.apply(f), s.measures(), s.centroids(), s.faces
    gc.collect()
    before_refs, before_objects = sys.getrefcount(f), len(gc.get_objects())
    tracemalloc.start()
    start = tracemalloc.get_traced_memory()[0]
    for _ in range(1000):
        L.apply(f)
        s.measures()
        s.centroids()
        s.faces
        s.mean_curvature("cnc")
        try:
            L.apply(f[:-1])
        except ValueError:
            pass
    gc.collect()
    grown = tracemalloc.get_traced_memory()[0] - start
    tracemalloc.stop()
    assert sys.getrefcount(f) == before_refs
    assert len(gc.get_objects()) - before_objects < 50
    # 1000 leaked results would be 1000 x 6 arrays of 222 to 666 values: > 5 MB.
    assert grown < 500_000


def test_threads_sharing_a_surface_get_the_sequential_results():
    from concurrent.futures import ThreadPoolExecutor

    def work(s):
        s.normals("ii")
        return s.mean_curvature("cnc"), s.heat_laplacian().apply(s.centroids()), s.measures()

    reference = work(dlap.DigitalSurface.from_shape("sphere", h=0.05))
    shared = dlap.DigitalSurface.from_shape("sphere", h=0.05)
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda _: work(shared), range(8)))
    for result in results:
        for got, expected in zip(result, reference):
            np.testing.assert_array_equal(got, expected)
