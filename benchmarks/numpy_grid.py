#!/usr/bin/python3
"""The yardstick: a vectorised numpy 1-degree grid search over a shankcal recording CSV.

Usage: numpy_grid.py IN.csv [--out ARGMIN.csv] [--reader loadtxt|genfromtxt|fromstring]
                            [--chunk-steps N] [--window S]

This is what a competent user would write instead of running `shankcal grid`: read the CSV
with numpy, cut 1 s windows, and for every window and each of the 180 angles -89..90 deg
sum the exact step arc 2*asin(sin(|w| dt / 2) |n x u|), u = (sin theta, 0, cos theta),
n = w / |w|, vectorised over steps x angles and chunked (whole windows per chunk) so that
memory stays bounded (about 40 bytes x chunk-steps x 180 angles at peak: ~150 MB by default).

Windows follow the C++ rule (src/windows.cc): step k runs from sample k to k+1 over
dt_k = t[k+1] - t[k]; steps longer than 3 x median dt are dropouts and excluded; a step's
window is floor((t_k - t_0) / 1 s + 1e-9), split in two where a dropout falls inside it; a
window spanning less than half its length is left out. Ties in the sweep go to the first
angle (np.argmin), as in the C++. No bias is removed (the paper's grid, like `shankcal grid`).

Reader: the default is np.loadtxt(path, delimiter=',', skiprows=1, usecols=...), since
numpy >= 1.23 parses it in C and it is the plain thing to write; --reader genfromtxt is the
older idiom (several times slower); --reader fromstring reads the bytes and parses them with
np.fromstring(sep=',') after turning newlines into commas (the fastest pure-numpy path).

With --out, writes one row per window: t,grid_deg,stl_min_rad,stl_mean_rad (the columns of
`shankcal grid --out`), for benchmarks/compare_grid.py. Prints the time spent reading and
sweeping on stderr, and a one-line summary on stdout.

Interpreter: /usr/bin/python3 with Debian's python3-numpy (apt-get install -y python3-numpy),
which is what a fresh Debian machine has; any python3 with numpy >= 1.23 works.
"""
import argparse
import sys
import time

import numpy as np

ANGLES_DEG = np.arange(-89, 91, dtype=np.int64)  # -89 .. 90: (-90, 90] in 1-degree steps


def read_csv(path, reader):
    with open(path, "r") as f:
        header = f.readline().strip().lstrip("\ufeff").split(",")
    header = [h.strip() for h in header]
    try:
        cols = [header.index(c) for c in ("t", "gx", "gy", "gz")]
    except ValueError:
        sys.exit(f"numpy_grid.py: {path}: needs columns t,gx,gy,gz, has {','.join(header)}")
    if reader == "loadtxt":
        data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=cols, dtype=np.float64)
    elif reader == "genfromtxt":
        data = np.genfromtxt(path, delimiter=",", skip_header=1, usecols=cols, dtype=np.float64)
    elif reader == "fromstring":
        with open(path, "rb") as f:
            f.readline()
            raw = f.read()
        flat = np.fromstring(raw.replace(b"\r", b"").replace(b"\n", b","), sep=",")
        data = flat.reshape(-1, len(header))[:, cols]
    else:
        raise ValueError(reader)
    t = np.ascontiguousarray(data[:, 0])
    g = np.ascontiguousarray(data[:, 1:4])
    return t, g


def cut_windows(t, window_s=1.0, gap_factor=3.0, min_fraction=0.5):
    """Returns (first_step, end_step) arrays of the windows, as src/windows.cc cuts them."""
    dt = np.diff(t)
    median_dt = np.median(dt)
    # A long step is a dropout unless the samples catch up within 8 steps, at most one
    # interval lost (a phone's burst).
    long_steps = np.flatnonzero(dt > gap_factor * median_dt)
    caught_up_at = np.minimum(long_steps + 8, dt.size)
    lost = t[caught_up_at] - t[long_steps] > (caught_up_at - long_steps + 1) * median_dt
    gap = np.zeros(dt.size, dtype=bool)
    gap[long_steps[lost]] = True
    cell = np.floor((t[:-1] - t[0]) / window_s + 1e-9).astype(np.int64)
    segment = np.cumsum(gap)  # steps between two dropouts share a segment id
    keep = np.flatnonzero(~gap)
    if keep.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), gap
    # A window is a run of kept steps with the same (segment, cell). Kept steps of one
    # window are contiguous (a dropout changes the segment).
    c, s = cell[keep], segment[keep]
    starts = np.flatnonzero(np.r_[True, (c[1:] != c[:-1]) | (s[1:] != s[:-1])])
    first = keep[starts]
    end = np.r_[keep[starts[1:] - 1], keep[-1]] + 1
    span = t[end] - t[first]
    ok = span >= min_fraction * window_s - 1e-12
    return first[ok], end[ok], gap


def sweep(t, g, first, end, chunk_steps):
    theta = np.deg2rad(ANGLES_DEG.astype(np.float64))
    sin_t, cos_t = np.sin(theta), np.cos(theta)
    dt = np.diff(t)
    n_win = first.size
    stl = np.empty((n_win, ANGLES_DEG.size))
    w = 0
    while w < n_win:
        # Whole windows per chunk, about chunk_steps steps.
        w_end = int(np.searchsorted(first, first[w] + chunk_steps, side="left"))
        w_end = max(w_end, w + 1)
        lo, hi = first[w], end[w_end - 1]
        steps_dt = dt[lo:hi]
        rate = g[lo:hi]
        norm = np.sqrt(np.einsum("ij,ij->i", rate, rate))
        safe = np.where(norm > 0.0, norm, 1.0)
        nx = rate[:, 0] / safe
        nz = rate[:, 2] / safe
        half_sin = np.where(norm > 0.0, np.sin(0.5 * norm * steps_dt), 0.0)
        # |n x u| = sqrt(1 - (n . u)^2), u = (sin theta, 0, cos theta)
        along = nx[:, None] * sin_t[None, :]
        along += nz[:, None] * cos_t[None, :]
        np.square(along, out=along)
        np.subtract(1.0, along, out=along)
        np.maximum(along, 0.0, out=along)
        np.sqrt(along, out=along)
        along *= half_sin[:, None]
        np.minimum(along, 1.0, out=along)
        np.arcsin(along, out=along)
        along *= 2.0
        # Steps of the chunk that lie in its windows (a dropped window or a dropout step
        # between two windows lies outside): sum each window's rows.
        offsets = first[w:w_end] - lo
        lengths = end[w:w_end] - first[w:w_end]
        sums = np.add.reduceat(along, offsets, axis=0)
        # reduceat sums up to the next offset; trim rows after a window's end (gaps).
        tail = offsets + lengths
        for i in np.flatnonzero(tail < np.r_[offsets[1:], hi - lo]):
            stop = offsets[i + 1] if i + 1 < offsets.size else hi - lo
            sums[i] -= along[tail[i]:stop].sum(axis=0)
        stl[w:w_end] = sums
        w = w_end
    return stl


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("input")
    p.add_argument("--out", help="per-window argmin CSV: t,grid_deg,stl_min_rad,stl_mean_rad")
    p.add_argument("--reader", default="loadtxt", choices=["loadtxt", "genfromtxt", "fromstring"])
    p.add_argument("--chunk-steps", type=int, default=20000)
    p.add_argument("--window", type=float, default=1.0)
    a = p.parse_args(argv[1:])

    t0 = time.perf_counter()
    t, g = read_csv(a.input, a.reader)
    t1 = time.perf_counter()
    first, end, gap = cut_windows(t, a.window)
    stl = sweep(t, g, first, end, a.chunk_steps)
    best = np.argmin(stl, axis=1)  # first minimum: ties go to the first angle, as in C++
    grid_deg = ANGLES_DEG[best]
    stl_min = stl[np.arange(stl.shape[0]), best]
    stl_mean = stl.mean(axis=1)
    centre = 0.5 * (t[first] + t[end])
    t2 = time.perf_counter()
    if a.out:
        out = np.column_stack([centre, grid_deg, stl_min, stl_mean])
        np.savetxt(a.out, out, delimiter=",", header="t,grid_deg,stl_min_rad,stl_mean_rad",
                   comments="", fmt=["%.5f", "%d", "%.9g", "%.9g"])
    t3 = time.perf_counter()
    print(f"numpy_grid: read {t1 - t0:.3f} s ({a.reader}), sweep {t2 - t1:.3f} s, "
          f"write {t3 - t2:.3f} s", file=sys.stderr)
    print(f"numpy_grid: {t.size} samples, {first.size} windows, {int(gap.sum())} dropouts")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
