#!/usr/bin/env python3
"""The plain ZUPT-aided INS that pdrnav is compared with, as a yardstick.

The 2018-era peer design (PyShoe; Wagstaff, Peretroukhin and Kelly, IPIN 2017): the SHOE
detector (Skog et al., IEEE TBME 57(11), 2010, eq. 13: a generalised likelihood ratio over
W samples) with one fixed threshold, and a 9-state error-state EKF (position, velocity,
attitude) whose only measurement is v = 0 while the detector says still. No bias states,
no rolling contact, no gating. Parameters are that design's published defaults.

It reads a canonical IMU CSV (`pdrnav convert` writes one from any sensor's log) and writes
a track CSV with one row per footfall (the end of each detected stance), so
`pdrnav evaluate` scores it exactly like a pdrnav track. Heading starts at 0: score it
with `--truth DIR --align 5` (or against GCPs, which align by themselves).

  python3 tools/zupt-baseline.py IMU.csv TRACK.csv [--threshold G] [--window W] [--json]
"""
import argparse
import gzip
import json
import sys

import numpy as np

GRAVITY = 9.8029  # the peer's constant; pdrnav's own core uses the site's normal gravity


def read_canonical(path):
    opener = gzip.open if open(path, "rb").read(2) == b"\x1f\x8b" else open
    with opener(path, "rt") as f:
        header = f.readline().strip().split(",")
        try:
            cols = [header.index(c) for c in ("t", "gx", "gy", "gz", "ax", "ay", "az")]
        except ValueError as e:
            raise SystemExit(f"{path}:1: not a canonical IMU CSV ({e})")
        try:
            data = np.loadtxt(f, delimiter=",", ndmin=2)
        except ValueError as e:  # numpy names the row (counted after the header) and column
            raise SystemExit(f"{path}: {e}")
    if data.shape[0] < 50:
        raise SystemExit(f"{path}: only {data.shape[0]} samples")
    return data[:, cols[0]], data[:, cols[1:4]], data[:, cols[4:7]]


def shoe_still(acc, gyro, window, threshold, sigma_a=0.01, sigma_w=0.1 * np.pi / 180):
    """SHOE (Skog 2010, eq. 13) on non-overlapping windows of W samples, as the peer does."""
    n = acc.shape[0]
    still = np.zeros(n, dtype=bool)
    for k in range(0, n - window + 1, window):
        a = acc[k:k + window]
        w = gyro[k:k + window]
        u = a.mean(axis=0)
        u = u / np.linalg.norm(u)
        stat = (np.sum((a - GRAVITY * u) ** 2) / sigma_a**2 + np.sum(w**2) / sigma_w**2) / window
        still[k:k + window] = stat < threshold
    return still


def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rotation(phi):
    """Rodrigues: the rotation matrix of the rotation vector phi."""
    a = np.linalg.norm(phi)
    if a < 1e-12:
        return np.eye(3) + skew(phi)
    k = skew(phi / a)
    return np.eye(3) + np.sin(a) * k + (1.0 - np.cos(a)) * k @ k


def run(t, gyro, acc, window, threshold):
    n = t.size
    still = shoe_still(acc, gyro, window, threshold)
    # Roll and pitch from the mean of the first 20 samples; heading 0 (ENU world, FLU body).
    f0 = acc[:20].mean(axis=0)
    roll = np.arctan2(f0[1], f0[2])
    pitch = np.arctan2(-f0[0], np.hypot(f0[1], f0[2]))
    cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
    R = np.array([[cp, sp * sr, sp * cr], [0.0, cr, -sr], [-sp, cp * sr, cp * cr]])
    p = np.zeros(3)
    v = np.zeros(3)
    P = np.diag([1e-10] * 6 + [(0.1 * np.pi / 180) ** 2] * 3)
    q_acc, q_gyro = 0.5**2, (0.5 * np.pi / 180) ** 2
    r_vel = 0.01**2
    g = np.array([0.0, 0.0, GRAVITY])
    rows = []
    in_stance = False
    last = None
    progress = sys.stderr.isatty() and n > 200000  # a long log takes a while in Python
    for k in range(1, n):
        if progress and k % 20000 == 0:
            print(f"\rzupt-baseline: {100 * k // n:3d} %", end="", file=sys.stderr, flush=True)
        dt = t[k] - t[k - 1]
        if not dt > 0:
            continue
        R = R @ rotation(gyro[k] * dt)
        a_n = R @ acc[k] - g
        p = p + dt * v + 0.5 * dt * dt * a_n
        v = v + dt * a_n
        F = np.eye(9)
        F[0:3, 3:6] = dt * np.eye(3)
        F[3:6, 6:9] = -dt * skew(R @ acc[k])
        G = np.zeros((9, 6))
        G[3:6, 0:3] = dt * R
        G[6:9, 3:6] = -dt * R
        P = F @ P @ F.T + G @ np.diag([q_acc] * 3 + [q_gyro] * 3) @ G.T
        if still[k]:
            S = P[3:6, 3:6] + r_vel * np.eye(3)
            K = P[:, 3:6] @ np.linalg.inv(S)
            dx = K @ (-v)
            p = p + dx[0:3]
            v = v + dx[3:6]
            R = (np.eye(3) + skew(dx[6:9])) @ R
            P = (np.eye(9) - K[:, :] @ np.hstack([np.zeros((3, 3)), np.eye(3), np.zeros((3, 3))])) @ P
            P = 0.5 * (P + P.T)
        if in_stance and not still[k]:
            # The stance ended at the previous sample: that is the footfall.
            if last is None or np.hypot(*(p[:2] - last[:2])) > 1e-9:
                d = p[:2] - (last[:2] if last is not None else np.zeros(2))
                heading = (np.degrees(np.arctan2(d[0], d[1])) + 360.0) % 360.0
            else:
                heading = 0.0
            rows.append((t[k - 1], p[0], p[1], p[2], heading))
            last = p.copy()
        in_stance = bool(still[k])
    if progress:
        print("\r" + " " * 24 + "\r", end="", file=sys.stderr, flush=True)
    if in_stance:
        rows.append((t[-1], p[0], p[1], p[2], rows[-1][4] if rows else 0.0))
    return rows, int(still.sum())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("imu", help="canonical IMU CSV (t,gx,gy,gz,ax,ay,az; .gz fine)")
    ap.add_argument("track", help="track CSV to write (t,x,y,z,heading_deg, one row per footfall)")
    ap.add_argument("--threshold", type=float, default=1e7, help="SHOE threshold G (default 1e7, the peer's walking value)")
    ap.add_argument("--window", type=int, default=5, help="SHOE window W in samples (default 5)")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of a line")
    a = ap.parse_args()
    t, gyro, acc = read_canonical(a.imu)
    rows, still = run(t, gyro, acc, a.window, a.threshold)
    with open(a.track, "w") as f:
        f.write("t,x,y,z,heading_deg\n")
        for r in rows:
            f.write("%.6f,%.4f,%.4f,%.4f,%.3f\n" % r)
    summary = {"samples": int(t.size), "still_samples": still, "footfalls": len(rows), "threshold": a.threshold,
               "window": a.window}
    print(json.dumps(summary) if a.json else
          f"{a.imu}: {t.size} samples, {still} still, {len(rows)} footfalls -> {a.track}")
    return 0 if rows else 1


if __name__ == "__main__":
    sys.exit(main())
