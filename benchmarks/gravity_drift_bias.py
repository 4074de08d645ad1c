"""Can the accelerometer measure the gyro bias in motion on a shank? A measurement, not a
part of shankcal: it decided that `calibrate` does not take the bias from gravity in motion.

usage: gravity_drift_bias.py SHANKCAL [--realdata DIR]
                             [--span 8 | --mid-stance DEG_S | --stride-closure]
                             [--only NAME ...] [--accel-lag-ms MS] [--gyro-axis-lag-ms X,Y,Z]
                             [--real-only]

The idea (issue 11, item 1; VQF's motion bias estimation works on the same principle):
integrate the gyro, minus a bias b, into an orientation chain, and use gravity as the
reference that the chain must keep. Over a span of T seconds the mean specific force is
gravity plus (v_end - v_start) / T, so each T-second span's mean, expressed in the frame of
its middle sample, gives the gravity direction there to about |dv| / (g T). Two consecutive
spans i and j must then agree: g_i = R_ij(b) g_j, where R_ij is the chain's rotation from
j's middle sample to i's. To first order in db, R_ij(b + db) g_j = R_ij g_j +
R_ij [g_j]x A_ij db with A_ij = sum_k R_jk dt_k (the standard preintegration Jacobian), so
the pairs give a linear least-squares problem in b, solved with Huber weights on the
pairs' misfits, relinearised three times. It informs the bias across gravity (the
sensor's x and z on a shank); along the shank (y) it is weak.

Measured (8 s spans, at 5d2220a): on both simulated gaits (straight_walk.json, gait models
a and b), which have no gyro error beyond bias and white noise, it recovers x to 0.06 and
0.13 deg/s and z to 0.01 and 0.02, with pair misfits of 0.45-0.53 deg. On the real shin
recordings, with the rest cut out (the real-data benchmark's part 2), it misses the
recording's own still-window mean on x by 0.3-1.7 deg/s on NCSU and 0.5-4.1 on HuGaDB (z:
0.02-0.32 and 1.0-2.7), at a largest |error / sigma| of 3.3-7.5 and 3.3-18.6, with pair misfits of
2.3-4.3 deg; with 16 s spans the misfits grow (s001_01 3.5 -> 4.9 deg), where a velocity
error would halve: the real chain drifts by more than any constant bias explains (gyro
scale and g-sensitivity, the integration of 40 Hz swings; trapezoidal rates with a coning
term changed nothing). RealWorld's irregular timing leaves no span pairs. That is worse
than the zero-mean prior's error on these recordings (z: 0.01-0.29 deg/s on NCSU), so
shankcal does not use it.

--mid-stance DEG_S takes gravity at quasi-static instants instead of span means, as issue 11
suggests: each local minimum of |w| over +-0.3 s below DEG_S whose specific force (5
samples) is within 15 % of 1 g, paired with the next such instant up to 2.5 s later. At
stop 26, at 25 deg/s: the simulated straight walk's pair misfits are 4.3 and 3.2 deg (gait
models a and b; 0.45-0.53 with 8 s spans), its x error -0.05 and 0.75 deg/s; on the real
recordings with the rest cut out the misfits are 2.8-7.3 deg on NCSU (90-190 pairs) and
0.6-11.8 on HuGaDB, the x error 0.1-2.9 deg/s on NCSU and 0.2-5.5 on HuGaDB. At 60 deg/s
(580-1010 pairs on NCSU) the NCSU misfits are 5.5-14.9 deg and the x error up to 11 deg/s.
Worse than the spans, and than the prior: a shank at mid-stance turns over the ankle, so
its specific force is not gravity alone, even in the simulator.
--accel-lag-ms MS reads the accelerometer MS later than the gyro (interpolated), to test
whether the two sample at different instants. At stop 28, 8 s spans, NCSU s001_01,
s002_04 and s005_02, lags of -40, -20, 0, 20 and 40 ms: the pair misfits moved by at most
0.6 deg (lowest at 0 to -20 ms) and the x error stayed between -0.3 and -1.2 deg/s on all
three: a time offset does not explain the real chain's drift.
--phase-spans starts and ends each span at a stance instant (the same gait phase, so the
sensor's velocity, which swings between about 0 and 4 m/s in a stride, is about the same at
both ends). At stop 29: the simulated misfits fall from 0.45 / 0.53 to 0.06 / 0.08 deg, the
real ones do not (NCSU 2.4-3.9 deg, HuGaDB 2.4-4.0; x error -1.8 to +0.5 deg/s on NCSU).
--gyro-gain estimates a 3x3 gyro gain (scale and misalignment) with the bias: at stop 29
the NCSU misfits are 1.7-3.9 deg and the x error -1.2 to +0.4 deg/s, and the gain's entries
come out at 8-16 % on the simulator too, which has no gain error: it fits the noise.
--stride-closure takes no gravity at all (DESIGN.md, "Observability"): from one swing peak
to the next the shank's rotation must be the identity, apart from the heading's change,
whatever the stride's coning. At stop 30 the simulated walks close to 1.9-2.5 deg a stride
and give the bias to 0.01 / 0.18 deg/s (gait models a / b); NCSU's strides miss closing by
7-9 deg and its bias by 0.75-2.3 deg/s (norm; x -2.0 to +0.7), HuGaDB's by 3.8-9.3 deg/s,
RealWorld's by 3.1: worse than the prior there too.
--gyro-axis-lag-ms X,Y,Z reads each gyro axis that much later (interpolated): with y 10 ms
later, NCSU's closure x errors fall to -0.6 to +0.2 deg/s (z stays up to +1.25), about
0.05-0.14 deg/s per ms; a bias from motion needs the axes' relative timing to a few ms.
Prints one line per recording. Needs numpy.
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import realdata_benchmark as rb  # noqa: E402  (the recordings' axes and still windows)

WITH_GAIN = False  # --gyro-gain


def quat_mul(q, r):
    w1, x1, y1, z1 = q
    w2, x2, y2, z2 = r
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def quat_exp(v):
    angle = np.linalg.norm(v)
    if angle < 1e-12:
        return np.array([1.0, 0.5 * v[0], 0.5 * v[1], 0.5 * v[2]])
    s = math.sin(angle / 2) / angle
    return np.array([math.cos(angle / 2), s * v[0], s * v[1], s * v[2]])


def quat_to_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def integrate(t, gyro_rad_s, bias_rad_s, gain=None):
    """chain_from_sample[k] (the chain frame from sample k's), the running sum of
    chain_from_sample * dt, and the chain each sample is in (a new one after a gap).
    With `gain` (3x3, the gyro's scale and misalignment: w = (I + gain) (w_meas - b)),
    also the running sum of chain_from_sample[:, a] * w[b] * dt, for the gain's Jacobian."""
    n = len(t)
    dt = np.diff(t)
    gap_s = 3 * np.median(dt)
    chain_from_sample = np.zeros((n, 3, 3))
    running = np.zeros((n, 3, 3))
    running_gain = np.zeros((n, 3, 3, 3)) if gain is not None else None
    chain = np.zeros(n, int)
    q, s, c = np.array([1.0, 0, 0, 0]), np.zeros((3, 3)), 0
    s2 = np.zeros((3, 3, 3))
    correction = np.eye(3) + (gain if gain is not None else 0.0)
    for k in range(n):
        chain_from_sample[k], running[k], chain[k] = quat_to_matrix(q), s, c
        if gain is not None:
            running_gain[k] = s2
        if k + 1 == n:
            break
        if dt[k] > gap_s:
            c, q, s = c + 1, np.array([1.0, 0, 0, 0]), np.zeros((3, 3))
            s2 = np.zeros((3, 3, 3))
            continue
        w = correction @ (gyro_rad_s[k] - bias_rad_s)
        q = quat_mul(q, quat_exp(w * dt[k]))
        q /= np.linalg.norm(q)
        r = quat_to_matrix(q)
        s = s + r * dt[k]
        if gain is not None:
            s2 = s2 + r[:, :, None] * (gyro_rad_s[k] - bias_rad_s)[None, None, :] * dt[k]
    return chain_from_sample, running, chain, running_gain


def refine_bias(t, gyro_rad_s, gravity_pairs, min_pairs, iterations=3, huber=2.5,
                with_gain=False):
    """The bias (rad/s), its model 1-sigma, the number of pairs and their misfit scale
    (rad), from pairs of gravity directions that the gyro, less the bias, must carry into
    each other. gravity_pairs(chain_from_sample, chain) gives (i, j, g_i, g_j): samples
    i < j of one chain and gravity in each one's frame; None when fewer than min_pairs.
    with_gain: the gyro's 3x3 scale and misalignment too, jointly (12 unknowns)."""
    bias = np.zeros(3)
    gain = np.zeros((3, 3)) if with_gain else None
    for _ in range(iterations + (3 if with_gain else 0)):
        chain_from_sample, running, chain, running_gain = integrate(t, gyro_rad_s, bias, gain)
        misfit, jacobian = [], []
        for i, j, gi, gj in gravity_pairs(chain_from_sample, chain):
            gi, gj = gi / np.linalg.norm(gi), gj / np.linalg.norm(gj)
            r_ij = chain_from_sample[i].T @ chain_from_sample[j]
            a_ij = chain_from_sample[j].T @ (running[j] - running[i])
            misfit.append(gi - r_ij @ gj)
            jac = r_ij @ skew(gj) @ a_ij
            if with_gain:
                b_ij = np.einsum("ac,abe->cbe", chain_from_sample[j],
                                 running_gain[j] - running_gain[i]).reshape(3, 9)
                jac = np.hstack([jac @ (np.eye(3) + gain), -r_ij @ skew(gj) @ b_ij])
            jacobian.append(jac)
        if len(misfit) < min_pairs:
            return None
        step, information, scale, pairs = solve_huber(np.array(misfit), np.array(jacobian), huber)
        bias = bias + step[:3]
        if with_gain:
            gain = gain + step[3:].reshape(3, 3)
    sigma = np.sqrt(np.diag(np.linalg.inv(information))[:3]) * scale
    if with_gain:
        print("    gain (I + G - I), per mille:", np.round(1000 * gain, 1).tolist(), flush=True)
    return bias, sigma, pairs, scale


def estimate(t, gyro_rad_s, accel_m_s2, gravity_m_s2, span_s):
    """refine_bias with gravity from the mean specific force of consecutive spans."""
    n = len(t)

    def span_pairs(chain_from_sample, chain):
        spans = []  # (first, last, middle sample, gravity in the middle sample's frame)
        k = 0
        while k < n:
            j = k
            while j + 1 < n and chain[j + 1] == chain[k] and t[j + 1] - t[k] < span_s:
                j += 1
            if t[j] - t[k] >= 0.9 * span_s:
                m = (k + j) // 2
                mean_chain = np.einsum("nij,nj->ni", chain_from_sample[k:j + 1],
                                       accel_m_s2[k:j + 1]).mean(0)
                spans.append((k, j, m, chain_from_sample[m].T @ mean_chain))
            k = j + 1
        for (_, last_i, i, gi), (first_j, _, j, gj) in zip(spans[:-1], spans[1:]):
            if first_j != last_i + 1 or chain[i] != chain[j]:
                continue
            if max(abs(np.linalg.norm(gi) - gravity_m_s2),
                   abs(np.linalg.norm(gj) - gravity_m_s2)) > 0.1 * gravity_m_s2:
                continue  # a span that is not near 1 g on average: not walking or standing
            yield i, j, gi, gj

    return refine_bias(t, gyro_rad_s, span_pairs, min_pairs=2, with_gain=WITH_GAIN)


def estimate_phase_spans(t, gyro_rad_s, accel_m_s2, gravity_m_s2, span_s, max_rate_deg_s=100.0):
    """refine_bias with gravity from span means whose ends are at the same gait phase: each
    span runs from one stance instant (a local minimum of |w| over +-0.3 s) to the first
    one at least span_s later. The mean specific force over a span is gravity plus
    (v_end - v_start) / T for the sensor's velocity v, which swings between about 0 and
    4 m/s within a stride: ends at arbitrary phases err by up to 4 m/s / 8 s, 3 deg, while
    ends a whole number of strides apart share their velocity to the stride's variation."""
    rate = np.linalg.norm(gyro_rad_s, axis=1)
    half = max(1, int(round(0.3 / np.median(np.diff(t)))))
    padded = np.pad(rate, (half, half), constant_values=np.inf)
    neighbourhood = np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1).min(1)
    instants = np.flatnonzero((rate <= neighbourhood) & (rate < math.radians(max_rate_deg_s)))

    def span_pairs(chain_from_sample, chain):
        spans = []  # (first, last, middle, gravity in the middle sample's frame)
        a = 0
        while a < len(instants):
            k = instants[a]
            b = a + 1
            while b < len(instants) and t[instants[b]] - t[k] < span_s:
                b += 1
            if b == len(instants):
                break
            j = instants[b]
            if chain[j] != chain[k] or t[j] - t[k] > 1.5 * span_s:
                a = b
                continue
            dt = np.diff(t[k:j + 1])
            world = np.einsum("nij,nj->ni", chain_from_sample[k:j], accel_m_s2[k:j])
            mean_chain = (world * dt[:, None]).sum(0) / dt.sum()
            m = (k + j) // 2
            spans.append((k, j, m, chain_from_sample[m].T @ mean_chain))
            a = b
        for (_, last_i, i, gi), (first_j, _, j, gj) in zip(spans[:-1], spans[1:]):
            if first_j != last_i or chain[i] != chain[j]:
                continue
            if max(abs(np.linalg.norm(gi) - gravity_m_s2),
                   abs(np.linalg.norm(gj) - gravity_m_s2)) > 0.1 * gravity_m_s2:
                continue
            yield i, j, gi, gj

    return refine_bias(t, gyro_rad_s, span_pairs, min_pairs=2, with_gain=WITH_GAIN)


def quasi_static_instants(t, gyro_rad_s, accel_m_s2, gravity_m_s2, max_rate_deg_s,
                          half_s=0.3, tolerance=0.15):
    """(sample, specific force) at each local minimum of |w| over +-half_s below
    max_rate_deg_s, whose 5-sample mean specific force is within `tolerance` of 1 g."""
    rate = np.linalg.norm(gyro_rad_s, axis=1)
    half = max(1, int(round(half_s / np.median(np.diff(t)))))
    padded = np.pad(rate, (half, half), constant_values=np.inf)
    neighbourhood = np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1).min(1)
    found = []
    for k in np.flatnonzero((rate <= neighbourhood) & (rate < math.radians(max_rate_deg_s))):
        force = accel_m_s2[max(0, k - 2):k + 3].mean(0)
        if abs(np.linalg.norm(force) - gravity_m_s2) < tolerance * gravity_m_s2:
            found.append((k, force))
    return found


def estimate_mid_stance(t, gyro_rad_s, accel_m_s2, gravity_m_s2, max_rate_deg_s,
                        max_pair_s=2.5):
    """refine_bias with gravity from consecutive quasi-static instants."""
    found = quasi_static_instants(t, gyro_rad_s, accel_m_s2, gravity_m_s2, max_rate_deg_s)

    def instant_pairs(_, chain):
        for (i, fi), (j, fj) in zip(found[:-1], found[1:]):
            if chain[i] == chain[j] and t[j] - t[i] <= max_pair_s:
                yield i, j, fi, fj

    return refine_bias(t, gyro_rad_s, instant_pairs, min_pairs=5)


def rotation_log(r):
    """The rotation vector of the rotation matrix r (its angle below pi)."""
    angle = math.acos(min(1.0, max(-1.0, (np.trace(r) - 1.0) / 2.0)))
    axis2 = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return axis2 / 2.0 if angle < 1e-9 else angle / (2.0 * math.sin(angle)) * axis2


def swing_peaks(t, gyro_rad_s, min_rate_deg_s=100.0, half_width_s=0.3):
    """Samples where |w| is largest within +-half_width_s and at least min_rate_deg_s:
    the peaks of the swing, one per stride of this leg."""
    rate = np.linalg.norm(gyro_rad_s, axis=1)
    half = max(1, int(round(half_width_s / np.median(np.diff(t)))))
    peaks = []
    for k in range(half, len(rate) - half):
        if rate[k] >= math.radians(min_rate_deg_s) and rate[k] == rate[k - half:k + half + 1].max():
            peaks.append(k)
    return peaks


def estimate_stride_closure(t, gyro_rad_s, min_stride_s=0.6, max_stride_s=2.5):
    """The bias from strides that close (DESIGN.md, "Observability"): from one swing peak to
    the next the shank comes back to the same orientation, apart from the heading's
    change, so the chain's rotation between them, R_ij, must be the identity, however much
    the stride cones (its mean rate is not zero; its rotation is). To first order in db,
    Log R_ij(b + db) = Log R_ij(b) - C_i^T (S_j - S_i) db (S the running sum of the chain
    frames times dt: the left-perturbation Jacobian near the identity). Needs no
    accelerometer."""
    peaks = swing_peaks(t, gyro_rad_s)
    bias = np.zeros(3)
    for _ in range(4):
        chain_from_sample, running, chain, _ = integrate(t, gyro_rad_s, bias)
        misfit, jacobian = [], []
        for i, j in zip(peaks[:-1], peaks[1:]):
            if chain[i] != chain[j] or not min_stride_s <= t[j] - t[i] <= max_stride_s:
                continue
            misfit.append(rotation_log(chain_from_sample[i].T @ chain_from_sample[j]))
            jacobian.append(chain_from_sample[i].T @ (running[j] - running[i]))
        if len(misfit) < 2:
            return None
        # solve_huber's misfit is r - J step; here Log R(b + db) = misfit - J db.
        step, information, scale, pairs = solve_huber(np.array(misfit), np.array(jacobian), 2.5)
        bias = bias + step
    sigma = np.sqrt(np.diag(np.linalg.inv(information))) * scale
    return bias, sigma, pairs, scale


def solve_huber(r, jac, huber):
    """The Huber-weighted least-squares step of the pairs: (step, information, misfit
    scale, pairs)."""
    weights = np.ones(len(r))
    for _ in range(10):
        information = np.einsum("n,nji,njk->ik", weights, jac, jac) + 1e-9 * np.eye(jac.shape[2])
        step = np.linalg.solve(information, np.einsum("n,nji,nj->i", weights, jac, r))
        norm = np.linalg.norm(r - np.einsum("nij,j->ni", jac, step), axis=1)
        scale = np.median(norm) / 1.1774  # the median of a 2-D Rayleigh variable
        weights = np.minimum(1.0, huber * scale / np.maximum(norm, 1e-12))
    return step, information, scale, len(r)


def report(name, reference_rad_s, result):
    if result is None:
        print(f"{name:42s} fewer than 2 span pairs (dropouts or irregular timing)")
        return
    bias, sigma, pairs, scale = result
    error = np.degrees(bias - reference_rad_s)
    z = np.abs(error / np.degrees(sigma))
    print(f"{name:42s} reference {np.degrees(reference_rad_s).round(2)} error (deg/s) "
          f"{error.round(2)} sigma {np.degrees(sigma).round(2)} |z| x,z {z[0]:.1f},{z[2]:.1f} "
          f"pairs {pairs} misfit {math.degrees(scale):.2f} deg", flush=True)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("shankcal")
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--realdata", default=os.path.join(here, "..", "..", "shared", "realdata"))
    parser.add_argument("--span", type=float, default=8.0, help="span length, s")
    parser.add_argument("--mid-stance", type=float, metavar="DEG_S",
                        help="gravity at quasi-static instants below this rate, not span means")
    parser.add_argument("--only", nargs="*")
    parser.add_argument("--accel-lag-ms", type=float, default=0.0,
                        help="read the accelerometer this much later than the gyro, ms")
    parser.add_argument("--real-only", action="store_true", help="skip the simulated walks")
    parser.add_argument("--stride-closure", action="store_true",
                        help="the bias from strides that close (swing peak to swing peak), "
                             "not from gravity: needs no accelerometer")
    parser.add_argument("--gyro-axis-lag-ms", default="0,0,0", metavar="X,Y,Z",
                        help="read each gyro axis this much later, ms (inter-axis timing)")
    parser.add_argument("--phase-spans", action="store_true",
                        help="spans that start and end at stance instants (the same gait phase)")
    parser.add_argument("--gyro-gain", action="store_true",
                        help="estimate the gyro's 3x3 scale and misalignment with the bias")
    args = parser.parse_args(argv)
    global WITH_GAIN
    WITH_GAIN = args.gyro_gain

    axis_lag_s = [float(v) * 1e-3 for v in args.gyro_axis_lag_ms.split(",")]

    def measure(t, gyro, accel, gravity):
        if any(axis_lag_s):
            gyro = np.stack([np.interp(t + axis_lag_s[i], t, gyro[:, i]) for i in range(3)], 1)
        if args.stride_closure:
            return estimate_stride_closure(t, gyro)
        if args.accel_lag_ms != 0.0:
            accel = np.stack([np.interp(t + args.accel_lag_ms * 1e-3, t, accel[:, i])
                              for i in range(3)], 1)
        if args.mid_stance is not None:
            return estimate_mid_stance(t, gyro, accel, gravity, args.mid_stance)
        if args.phase_spans:
            return estimate_phase_spans(t, gyro, accel, gravity, args.span)
        return estimate(t, gyro, accel, gravity, args.span)

    with tempfile.TemporaryDirectory() as tmp:
        for model in () if args.real_only else ("a", "b"):
            rec_path, truth_path = os.path.join(tmp, "rec.csv"), os.path.join(tmp, "truth.csv")
            subprocess.run([args.shankcal, "simulate", "--scenario",
                            os.path.join(here, "..", "datasets", "straight_walk.json"),
                            "--gait-model", model, "--out", rec_path, "--truth", truth_path],
                           check=True, capture_output=True)
            d = np.genfromtxt(rec_path, delimiter=",", names=True)
            truth = np.genfromtxt(truth_path, delimiter=",", names=True)
            reference = np.array([truth["bx"].mean(), truth["by"].mean(), truth["bz"].mean()])
            result = measure(d["t"], np.stack([d["gx"], d["gy"], d["gz"]], 1),
                             np.stack([d["ax"], d["ay"], d["az"]], 1), 9.81)
            report(f"simulated straight walk, gait model {model}", reference, result)

    for path in sorted(os.listdir(args.realdata)):
        kind = next((k for k in rb.RECORDING_KINDS if path.startswith(k[0])), None)
        if kind is None or not path.endswith(".csv") or path.endswith(".labels.csv"):
            continue
        if args.only and not any(word in path for word in args.only):
            continue
        rec = rb.load_recording(os.path.join(args.realdata, path), kind[2], kind[1])
        if rec.a is None and not args.stride_closure:
            continue
        still_ids, cells, reference = rb.still_cells(rec)
        if reference is None:
            print(f"{rec.name:42s} no still windows to compare with")
            continue
        # As the real-data benchmark's part 2: the still windows and 1 s either side cut out.
        near = rb.near_still(cells, still_ids)
        gravity = (None if rec.a is None else
                   float(np.median(np.linalg.norm(rec.a[np.isin(cells, still_ids)], axis=1))))
        keep = ~near
        report(rec.name, reference,
               measure(rec.t[keep], rec.g[keep], None if rec.a is None else rec.a[keep], gravity))


if __name__ == "__main__":
    main(sys.argv[1:])
