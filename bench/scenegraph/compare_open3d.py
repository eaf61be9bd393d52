#!/usr/bin/python3
"""Open3D's usual tabletop pipeline on the same clouds, with the same scoring as spatialcot.

Pipeline: voxel down-sampling -> RANSAC plane (segment_plane) -> DBSCAN (cluster_dbscan) on the
points off the plane -> clusters with enough points are objects; every input point takes its
voxel's cluster. Scoring = ScoreAgainstLabels (scenegraph/src/scoring.cc): mOSD labels >= 10 are
segments, segments of >= 2000 points are scored, greedy one-to-one matching at IoU >= 0.5,
unmatched detections mostly made of unscored segments are ignored, centroid error of matches.

The labels come from `scenegraph_compare --dump-labels DIR` (Open3D's PCD reader drops them).
Run with Debian's python (open3d 0.16):
  OMP_NUM_THREADS=1 /usr/bin/python3 bench/scenegraph/compare_open3d.py --labels DIR CLOUD...
"""
import argparse
import json
import os
import sys
import time

import numpy as np
import open3d as o3d


def score(labels, det, centroids, min_points=2000, min_iou=0.5, first_object=10):
    """labels: (n,) uint32; det: (n,) int detection index or -1; centroids: per detection."""
    seg_ids, seg_counts = np.unique(labels[labels >= first_object], return_counts=True)
    seg_count = dict(zip(seg_ids.tolist(), seg_counts.tolist()))
    n_det = len(centroids)
    det_count = np.bincount(det[det >= 0], minlength=n_det) if n_det else np.zeros(0, int)
    mask = (det >= 0) & (labels >= first_object)
    pairs = {}
    for l, d in zip(labels[mask].tolist(), det[mask].tolist()):
        pairs[(l, d)] = pairs.get((l, d), 0) + 1
    cands = []
    for (l, d), c in pairs.items():
        if seg_count[l] < min_points:
            continue
        iou = c / (seg_count[l] + det_count[d] - c)
        if iou >= min_iou:
            cands.append((iou, l, d))
    cands.sort(reverse=True)
    used_s, used_d, errors, ious = set(), set(), [], []
    for iou, l, d in cands:
        if l in used_s or d in used_d:
            continue
        used_s.add(l)
        used_d.add(d)
        ious.append(iou)
        errors.append(np.linalg.norm(centroids[d] - SEG_CENTROIDS[l]))
    ignored = 0
    for d in range(n_det):
        if d in used_d or det_count[d] == 0:
            continue
        on_small = sum(c for (l, dd), c in pairs.items() if dd == d and seg_count[l] < min_points)
        if 2 * on_small > det_count[d]:
            ignored += 1
    n_seg = sum(1 for c in seg_count.values() if c >= min_points)
    counted = n_det - ignored
    return {
        "n_segments": n_seg,
        "n_objects": n_det,
        "n_matched": len(used_s),
        "precision": len(used_s) / counted if counted else (1.0 if n_seg == 0 else 0.0),
        "recall": len(used_s) / n_seg if n_seg else 1.0,
        "median_centroid_error_m": float(np.median(errors)) if errors else 0.0,
        "mean_iou": float(np.mean(ious)) if ious else 0.0,
    }


SEG_CENTROIDS = {}


def pipeline(pcd_full, valid, args):
    """Returns per-input-point detection index (-1 none) and detection centroids."""
    pts_full = np.asarray(pcd_full.points)
    pcd = pcd_full.select_by_index(np.flatnonzero(valid))
    lo, hi = pcd.get_min_bound(), pcd.get_max_bound()
    down, _, traces = pcd.voxel_down_sample_and_trace(args.voxel, lo - args.voxel, hi + args.voxel)
    plane, inliers = down.segment_plane(args.plane_dist, 3, args.ransac_iters)
    keep = np.ones(len(down.points), bool)
    keep[inliers] = False
    rest_idx = np.flatnonzero(keep)
    rest = down.select_by_index(rest_idx)
    lab = np.asarray(rest.cluster_dbscan(eps=args.eps, min_points=args.min_points))
    # Clusters with enough input points are objects.
    vox_label = np.full(len(down.points), -1)
    vox_label[rest_idx] = lab
    valid_idx = np.flatnonzero(valid)
    det = np.full(len(pts_full), -1)
    for v, tr in enumerate(traces):
        if vox_label[v] >= 0:
            det[valid_idx[np.asarray(tr)]] = vox_label[v]
    ids, counts = np.unique(det[det >= 0], return_counts=True)
    remap = np.full(max(ids.max() + 1, 1) if len(ids) else 1, -1)
    k = 0
    for i, c in zip(ids, counts):
        if c >= args.min_object_points:
            remap[i] = k
            k += 1
    det = np.where(det >= 0, remap[np.maximum(det, 0)], -1)
    centroids = [pts_full[det == d].mean(axis=0) for d in range(k)]
    return det, centroids


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("clouds", nargs="+")
    ap.add_argument("--labels", required=True, help="folder of <stem>.labels files")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--voxel", type=float, default=0.005)
    ap.add_argument("--plane-dist", type=float, default=0.01)
    ap.add_argument("--ransac-iters", type=int, default=1000)
    ap.add_argument("--eps", type=float, default=0.015)
    ap.add_argument("--min-points", type=int, default=10)
    ap.add_argument("--min-object-points", type=int, default=300)
    args = ap.parse_args()
    o3d.utility.random.seed(1) if hasattr(o3d.utility, "random") else None
    for f in args.clouds:
        pcd = o3d.io.read_point_cloud(f, remove_nan_points=False, remove_infinite_points=False)
        pts = np.asarray(pcd.points)
        valid = np.isfinite(pts).all(axis=1)
        lab_file = os.path.join(args.labels, os.path.splitext(os.path.basename(f))[0] + ".labels")
        labels = np.fromfile(lab_file, dtype="<u4") if os.path.exists(lab_file) else None
        times, cpu = [], []
        for _ in range(args.repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            det, centroids = pipeline(pcd, valid, args)
            times.append(1000 * (time.perf_counter() - t0))
            cpu.append(1000 * (time.process_time() - c0))
        out = {"file": f, "median_ms": float(np.median(times)), "min_ms": float(np.min(times)),
               "median_cpu_ms": float(np.median(cpu)), "n_objects": len(centroids)}
        if labels is not None and len(labels) == len(pts) and (labels > 0).any():
            SEG_CENTROIDS.clear()
            m = valid & (labels >= 10)
            for l in np.unique(labels[m]):
                SEG_CENTROIDS[int(l)] = pts[m & (labels == l)].mean(axis=0)
            out.update(score(labels * valid, np.where(valid, det, -1), centroids))
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    sys.exit(main())
