#!/usr/bin/python3
"""SciPy SLSQP on the placement problems dumped by placement_bench --dump.

The same objective as the refiners (sum of squared distances to the candidates) and the same
constraints: region half-planes, linear relations, near bounds, and non-overlap with a separating
axis fixed at the candidates (the SAT axis of largest separation at the candidate positions; for
a disc pair the centre direction). Writes one JSON line per problem with the poses and the CPU
time; placement_bench --check-slsqp runs the exact check on them.

  /usr/bin/python3 slsqp_compare.py problems.jsonl slsqp_results.jsonl [--limit N]
"""
import json
import math
import sys
import time

import numpy as np
from scipy.optimize import minimize


def proj_radius(o, u):
    if o["shape"] == "cylinder":
        return 0.5 * o["size_m"][0]
    c, s = math.cos(o["yaw"]), math.sin(o["yaw"])
    return 0.5 * (o["size_m"][0] * abs(u[0] * c + u[1] * s) + o["size_m"][1] * abs(-u[0] * s + u[1] * c))


def half_aabb(o):
    return proj_radius(o, (1.0, 0.0)), proj_radius(o, (0.0, 1.0))


def sep_axis(a, b, d):
    """Separating axis (unit, from a to b) of largest separation at offset d = pb - pa."""
    da, db = a["shape"] == "cylinder", b["shape"] == "cylinder"
    if da and db:
        n = math.hypot(*d)
        return (d[0] / n, d[1] / n) if n > 1e-12 else (1.0, 0.0)
    if da != db:
        box, sign = (b, -1.0) if da else (a, 1.0)
        dd = (-d[0], -d[1]) if da else d
        c, s = math.cos(box["yaw"]), math.sin(box["yaw"])
        q = (c * dd[0] + s * dd[1], -s * dd[0] + c * dd[1])
        h = (0.5 * box["size_m"][0], 0.5 * box["size_m"][1])
        e = (abs(q[0]) - h[0], abs(q[1]) - h[1])
        if e[0] > 0 or e[1] > 0:
            v = (max(e[0], 0.0), max(e[1], 0.0))
            n = math.hypot(*v)
            gq = (math.copysign(v[0], q[0]) / n, math.copysign(v[1], q[1]) / n)
        elif e[0] > e[1]:
            gq = (math.copysign(1.0, q[0]), 0.0)
        else:
            gq = (0.0, math.copysign(1.0, q[1]))
        g = (c * gq[0] - s * gq[1], s * gq[0] + c * gq[1])
        return (sign * g[0], sign * g[1])
    best, axis = -1e300, (1.0, 0.0)
    for yaw in (a["yaw"], b["yaw"]):
        for k in range(2):
            ang = yaw + k * math.pi / 2
            u = (math.cos(ang), math.sin(ang))
            p = u[0] * d[0] + u[1] * d[1]
            sep = abs(p) - proj_radius(a, u) - proj_radius(b, u)
            if sep > best:
                best, axis = sep, (u if p >= 0 else (-u[0], -u[1]))
    return axis


def solve(problem):
    objs = []
    for o in problem["objects"]:
        pose = o["candidate_pose"] if o["movable"] else o["current_pose"]
        objs.append({"id": o["id"], "shape": o["shape"], "size_m": o["size_m"], "yaw": pose.get("yaw_rad", 0.0),
                     "movable": o["movable"], "c": (pose["x"], pose["y"]), "fixed": (o["current_pose"]["x"], o["current_pose"]["y"])})
    var = {}
    for k, o in enumerate(objs):
        if o["movable"]:
            var[k] = len(var)
    nv = len(var)
    cand = np.zeros(2 * nv)
    for k, v in var.items():
        cand[2 * v:2 * v + 2] = objs[k]["c"]
    clear = problem.get("clearance_m", 0.01)
    rows_a, rows_b = [], []  # linear: A x >= b
    def lin(coeffs, rhs):
        row = np.zeros(2 * nv)
        const = 0.0
        for k, (cx, cy) in coeffs:
            if k in var:
                row[2 * var[k]] += cx
                row[2 * var[k] + 1] += cy
            else:
                const += cx * objs[k]["fixed"][0] + cy * objs[k]["fixed"][1]
        rows_a.append(row)
        rows_b.append(rhs - const)
    # region (CCW rectangle / convex polygon): n . p + r(n) <= b  ->  -n . p >= r(n) - b
    reg = problem["region"]
    area = sum(reg[i][0] * reg[(i + 1) % len(reg)][1] - reg[(i + 1) % len(reg)][0] * reg[i][1] for i in range(len(reg)))
    if area < 0:
        reg = reg[::-1]
    for i in range(len(reg)):
        a, b = reg[i], reg[(i + 1) % len(reg)]
        e = (b[0] - a[0], b[1] - a[1])
        ln = math.hypot(*e)
        n = (e[1] / ln, -e[0] / ln)
        off = n[0] * a[0] + n[1] * a[1]
        for k in var:
            lin([(k, (-n[0], -n[1]))], proj_radius(objs[k], n) - off)
    # pairs with the axis fixed at the candidates
    pos = [o["c"] for o in objs]
    for i in range(len(objs)):
        for j in range(i + 1, len(objs)):
            if i not in var and j not in var:
                continue
            d = (pos[j][0] - pos[i][0], pos[j][1] - pos[i][1])
            ri = math.hypot(*objs[i]["size_m"]) / 2 if objs[i]["shape"] == "box" else objs[i]["size_m"][0] / 2
            rj = math.hypot(*objs[j]["size_m"]) / 2 if objs[j]["shape"] == "box" else objs[j]["size_m"][0] / 2
            if math.hypot(*d) - ri - rj > clear + 0.15:
                continue
            u = sep_axis(objs[i], objs[j], d)
            lin([(j, u), (i, (-u[0], -u[1]))], proj_radius(objs[i], u) + proj_radius(objs[j], u) + clear)
    # relations
    ids = {o["id"]: k for k, o in enumerate(objs)}
    nonlin = []
    for c in problem.get("constraints", []):
        rel = c["relation"]
        if rel not in ("left_of", "right_of", "in_front_of", "behind", "near") or "reference" not in c:
            continue
        r = ids[c["reference"]]
        m = c.get("margin_m", 0.0)
        for sid in c["subjects"]:
            s = ids[sid]
            hs, hr = half_aabb(objs[s]), half_aabb(objs[r])
            if rel == "left_of":      # xr - xs >= hs + hr + m
                lin([(r, (1, 0)), (s, (-1, 0))], hs[0] + hr[0] + m)
            elif rel == "right_of":
                lin([(s, (1, 0)), (r, (-1, 0))], hs[0] + hr[0] + m)
            elif rel == "in_front_of":
                lin([(r, (0, 1)), (s, (0, -1))], hs[1] + hr[1] + m)
            elif rel == "behind":
                lin([(s, (0, 1)), (r, (0, -1))], hs[1] + hr[1] + m)
            else:
                nonlin.append((s, r, c.get("min_m", 0.0), c.get("max_m", math.inf)))
    A, bvec = np.array(rows_a), np.array(rows_b)

    def p_of(x, k):
        return x[2 * var[k]:2 * var[k] + 2] if k in var else np.array(objs[k]["fixed"])

    cons = [{"type": "ineq", "fun": lambda x: A @ x - bvec, "jac": lambda x: A}]
    for (s, r, mn, mx) in nonlin:
        def f(x, s=s, r=r, mn=mn, mx=mx):
            d = np.linalg.norm(p_of(x, s) - p_of(x, r))
            out = []
            if math.isfinite(mx):
                out.append(mx - d)
            if mn > 0:
                out.append(d - mn)
            return np.array(out)
        def jf(x, s=s, r=r, mn=mn, mx=mx):
            dv = p_of(x, s) - p_of(x, r)
            n = max(np.linalg.norm(dv), 1e-12)
            g = np.zeros(2 * nv)
            if s in var:
                g[2 * var[s]:2 * var[s] + 2] += dv / n
            if r in var:
                g[2 * var[r]:2 * var[r] + 2] -= dv / n
            out = []
            if math.isfinite(mx):
                out.append(-g)
            if mn > 0:
                out.append(g)
            return np.array(out)
        if math.isfinite(mx) or mn > 0:
            cons.append({"type": "ineq", "fun": f, "jac": jf})
    t0 = time.process_time()
    res = minimize(lambda x: float(np.sum((x - cand) ** 2)), cand, jac=lambda x: 2 * (x - cand),
                   method="SLSQP", constraints=cons, options={"maxiter": 200, "ftol": 1e-10})
    ms = (time.process_time() - t0) * 1e3
    poses = []
    for k, o in enumerate(objs):
        p = p_of(res.x, k) if k in var else np.array(o["fixed"])
        poses.append([float(p[0]), float(p[1])])
    return poses, ms, bool(res.success)


def main():
    src, dst = sys.argv[1], sys.argv[2]
    limit = int(sys.argv[4]) if len(sys.argv) > 4 and sys.argv[3] == "--limit" else None
    counts = {}
    with open(src) as f, open(dst, "w") as out:
        for line in f:
            j = json.loads(line)
            if not j["feasible_by_construction"]:
                continue
            counts[j["size"]] = counts.get(j["size"], 0) + 1
            if limit is not None and counts[j["size"]] > limit:
                continue
            poses, ms, ok = solve(j["problem"])
            out.write(json.dumps({"size": j["size"], "index": j["index"], "poses": poses, "time_ms": ms, "success": ok}) + "\n")


if __name__ == "__main__":
    main()
