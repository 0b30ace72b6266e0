#!/usr/bin/python3
"""What the rotational drift of a trajectory is made of: bias or per-step noise.

usage: bench/drift_budget.py GT.tum EST.tum

Prints the KITTI-style drift over 10..80 m segments (docs/METRICS.md section 6, the numbers
`lvo eval` reports) three times: as estimated; with the run's mean per-step rotation error
removed from every step (what a perfect bias removal could reach); and with every step's
rotation replaced by the ground truth's (the translation part's own share). Also the summed
body-frame step rotation error per axis. Needs python3-numpy and python3-scipy (Debian).
Both files must hold one pose per scan, in the same order (as `lvo run` and `lvo sim` write).
"""
import sys

import numpy as np
from scipy.spatial.transform import Rotation

SEGMENT_LENGTHS_M = range(10, 81, 10)
SEGMENT_START_STRIDE = 10  # frames between segment starts, as the KITTI devkit


def load_tum(path):
    poses = []
    for row in np.loadtxt(path, ndmin=2):
        T = np.eye(4)
        T[:3, :3] = Rotation.from_quat(row[4:8]).as_matrix()
        T[:3, 3] = row[1:4]
        poses.append(T)
    return poses


def segment_drift(T_world_gt, T_world_est):
    """Mean translation error [%] and rotation error [deg/m] over the segments."""
    n = len(T_world_gt)
    steps_m = [np.linalg.norm(T_world_gt[i + 1][:3, 3] - T_world_gt[i][:3, 3]) for i in range(n - 1)]
    distance_m = np.concatenate([[0.0], np.cumsum(steps_m)])
    t_err, r_err = [], []
    for length_m in SEGMENT_LENGTHS_M:
        for first in range(0, n, SEGMENT_START_STRIDE):
            last = int(np.searchsorted(distance_m, distance_m[first] + length_m))
            if last >= n:
                break
            gt = np.linalg.inv(T_world_gt[first]) @ T_world_gt[last]
            est = np.linalg.inv(T_world_est[first]) @ T_world_est[last]
            err = np.linalg.inv(gt) @ est
            t_err.append(np.linalg.norm(err[:3, 3]) / length_m)
            r_err.append(np.degrees(np.linalg.norm(Rotation.from_matrix(err[:3, :3]).as_rotvec())) / length_m)
    if not t_err:
        raise SystemExit("the trajectory is shorter than the shortest segment (10 m)")
    return 100.0 * np.mean(t_err), np.mean(r_err)


def chain(T_first, steps):
    poses = [T_first]
    for step in steps:
        poses.append(poses[-1] @ step)
    return poses


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    gt, est = load_tum(sys.argv[1]), load_tum(sys.argv[2])
    n = min(len(gt), len(est))
    if n < 2:
        raise SystemExit("need at least two poses in each file")
    gt, est = gt[:n], est[:n]
    gt_steps = [np.linalg.inv(gt[k]) @ gt[k + 1] for k in range(n - 1)]
    est_steps = [np.linalg.inv(est[k]) @ est[k + 1] for k in range(n - 1)]
    # Body-frame step rotation error E_i (docs/METRICS.md section 5).
    err_rotvec = np.array([Rotation.from_matrix((np.linalg.inv(g) @ e)[:3, :3]).as_rotvec() for g, e in zip(gt_steps, est_steps)])
    mean_err = err_rotvec.mean(axis=0)
    path_m = sum(np.linalg.norm(s[:3, 3]) for s in gt_steps)
    summed_deg = np.degrees(err_rotvec.sum(axis=0))
    print("path %.1f m, %d steps; summed step rotation error roll %+.3f pitch %+.3f yaw %+.3f deg (%+.4f %+.4f %+.4f deg/m)"
          % (path_m, n - 1, *summed_deg, *(summed_deg / path_m)))
    print("as estimated:                        drift %.3f %%, %.4f deg/m" % segment_drift(gt, est))
    unbiased = []
    for s in est_steps:
        u = s.copy()
        u[:3, :3] = s[:3, :3] @ Rotation.from_rotvec(-mean_err).as_matrix()
        unbiased.append(u)
    print("mean step rotation error removed:    drift %.3f %%, %.4f deg/m" % segment_drift(gt, chain(est[0], unbiased)))
    true_rotation = []
    for g, s in zip(gt_steps, est_steps):
        u = s.copy()
        u[:3, :3] = g[:3, :3]
        true_rotation.append(u)
    print("ground-truth step rotations:         drift %.3f %%, %.4f deg/m" % segment_drift(gt, chain(est[0], true_rotation)))


if __name__ == "__main__":
    main()
