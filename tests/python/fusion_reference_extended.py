"""numpy forward pass of the extended fusion variant (docs/fusion.md "Variants").

Written from docs/fusion.md and docs/checkpoint.md: the paper's phi (the
untouched fusion_reference.py, method.md sections 2 to 6), then the leader
block computed here from the sample's neighbours, the standstill gate, the MLP
and the softmax. Shares no code with the C++ implementation.
"""
import json
import math

import numpy as np

import fusion_reference as ref

CHECKSUM_KEY = ',"checksum":"'


def load_checkpoint(path):
    raw = open(path, "rb").read()
    doc = json.loads(raw)
    at = raw.rfind(CHECKSUM_KEY.encode())
    if doc["checksum"] != "fnv1a64:" + ref.fnv1a64_hex(raw[:at]):
        raise ValueError("checksum mismatch")
    if doc["format"] not in ("trajfuse.fusion-checkpoint/2", "trajfuse.fusion-checkpoint/3",
                             "trajfuse.fusion-checkpoint/4", "trajfuse.fusion-checkpoint/5"):
        raise ValueError("not an extended checkpoint: " + doc["format"])
    return doc


def paper_phi(doc, history, c0):
    pred = ref.Predictor(doc["config"]["predictor"])
    x_hat, cands, pi, summary = pred.candidates(history)
    origin = np.array(history[-1], dtype=float)
    if doc["features"]["frame"] == "heading":
        c, s = math.cos(x_hat[2]), math.sin(x_hat[2])
    else:
        c, s = 1.0, 0.0
    rot = np.array([[c, s], [-s, c]])
    world = [np.array(c0, dtype=float)] + cands
    local = [((p - origin) @ rot.T).reshape(-1) for p in world]
    c_bar = sum(pi[k] * local[k + 1] for k in range(5))
    onehot = np.zeros(5)
    onehot[int(np.argmax(pi))] = 1.0
    phi = np.concatenate([local[0]] + [local[k] - local[0] for k in range(1, 6)] +
                         [c_bar - local[0], pi, onehot, summary])
    return phi, world, x_hat


def find_leader(cfg, sample, x_hat):
    """(local x, neighbour) of the nearest car ahead in the lane corridor, or None."""
    q = np.array(sample["history"][-1], dtype=float)
    th = x_hat[2]
    best = None
    for nb in sample.get("neighbors") or []:
        h = nb["history"]
        if not h:
            continue
        d = np.array(h[-1], dtype=float) - q
        x = math.cos(th) * d[0] + math.sin(th) * d[1]
        y = -math.sin(th) * d[0] + math.cos(th) * d[1]
        if not (0.0 < x <= cfg["range"] and abs(y) <= cfg["lane_half_width"]):
            continue
        if abs(ref.wrap(nb.get("heading", 0.0) - th)) > cfg["max_heading_difference"]:
            continue
        if best is None or x < best[0]:
            best = (x, nb)
    return best


def gap_and_along(sample, x_hat, best):
    """Bumper-to-bumper gap to the leader found by find_leader, and its speed along our heading."""
    x, nb = best
    own_len = (sample.get("size") or [0.0, 0.0])[0]
    nb_len = (nb.get("size") or [0.0, 0.0])[0]
    return x - 0.5 * (own_len + nb_len), nb.get("speed", 0.0) * math.cos(ref.wrap(nb.get("heading", 0.0) - x_hat[2]))


def follow_trajectory(cfg, leader_cfg, sample, x_hat, cv, dt, horizon):
    """The follow candidate (docs/fusion.md "The follow candidate"): IDM behind the leader, else CV."""
    best = find_leader(leader_cfg, sample, x_hat)
    if best is None:
        return np.array(cv, dtype=float)
    lead, along = gap_and_along(sample, x_hat, best)
    v_lead = max(along, 0.0)
    v = x_hat[3]
    v0 = max(v, v_lead, cfg["min_desired_speed"])
    a, b = cfg["accel"], cfg["decel"]
    h = dt / cfg["substeps"]
    s = 0.0
    points = []
    for _ in range(horizon):
        for _ in range(cfg["substeps"]):
            gap = max(lead - s, 0.1)
            wanted = cfg["min_gap"] + max(0.0, v * cfg["time_headway"] + v * (v - v_lead) / (2.0 * math.sqrt(a * b)))
            acc = max(a * (1.0 - (v / v0) ** 4 - (wanted / gap) ** 2), -cfg["max_decel"])
            v_next = max(v + acc * h, 0.0)
            s += 0.5 * (v + v_next) * h
            v = v_next
            lead += v_lead * h
        points.append([x_hat[0] + s * math.cos(x_hat[2]), x_hat[1] + s * math.sin(x_hat[2])])
    return np.array(points)


def sharp_turn_trajectories(cfg, predictor_cfg, x_hat, omega_rep):
    """The two sharp-turn candidates (docs/fusion.md "The sharp-turn candidates"):
    the unicycle from x_hat under (accel, max(omega_rep, yaw_rate)) and (accel, min(omega_rep, -yaw_rate))."""
    pred = ref.Predictor(predictor_cfg)
    out = []
    for om in (max(omega_rep, cfg["yaw_rate"]), min(omega_rep, -cfg["yaw_rate"])):
        x, traj = np.array(x_hat, dtype=float), []
        for _ in range(pred.horizon):
            x = pred.f(x, np.array([cfg["accel"], om]))
            traj.append([x[0], x[1]])
        out.append(np.array(traj))
    return out


def leader_block(cfg, sample, x_hat, dt):
    """[present, gap, leader speed along, closing, required decel, leader accel, accel known]."""
    out = np.zeros(7)
    v = x_hat[3]
    best = find_leader(cfg, sample, x_hat)
    if best is None:
        return out
    nb = best[1]
    gap, along = gap_and_along(sample, x_hat, best)
    closing = v - along
    req = min(closing ** 2 / (2.0 * max(gap, cfg["min_gap"])), cfg["max_required_decel"]) if closing > 0 else 0.0
    out[:5] = [1.0, gap, along, closing, req]
    h = np.array(nb["history"], dtype=float)
    if len(h) >= 4:
        v1 = np.linalg.norm(h[-1] - h[-2]) / dt
        v0 = np.linalg.norm(h[-3] - h[-4]) / dt
        out[5] = (v1 - v0) / (2.0 * dt)
        out[6] = 1.0
    return out


def map_block(cfg, sample, x_hat):
    """[own lane found, lane ends ahead, distance to its end, lane heading lookahead m on minus ours]."""
    out = np.zeros(4)
    q = np.array(sample["history"][-1], dtype=float)
    th = x_hat[2]
    best = None
    for lane in sample.get("map") or []:
        pts = np.array(lane["centerline"], dtype=float)
        for j in range(len(pts) - 1):
            d = pts[j + 1] - pts[j]
            l2 = float(d @ d)
            if l2 <= 0:
                continue
            if abs(ref.wrap(math.atan2(d[1], d[0]) - th)) > cfg["max_heading_difference"]:
                continue
            t = min(max(float((q - pts[j]) @ d) / l2, 0.0), 1.0)
            dist = float(np.linalg.norm(q - (pts[j] + t * d)))
            if dist <= cfg["lane_half_width"] and (best is None or dist < best[0]):
                best = (dist, pts, j, t)
    if best is None:
        return out
    _, pts, j0, t0 = best
    # Arc length from the projection to each later vertex.
    lens = [np.linalg.norm(pts[j + 1] - pts[j]) * ((1 - t0) if j == j0 else 1.0) for j in range(j0, len(pts) - 1)]
    walked = sum(lens)
    heading = None
    acc = 0.0
    for i, j in enumerate(range(j0, len(pts) - 1)):
        d = pts[j + 1] - pts[j]
        if acc + lens[i] >= cfg["lookahead"] and float(d @ d) > 0:
            heading = math.atan2(d[1], d[0])
            break
        acc += lens[i]
    if heading is None:
        for j in range(len(pts) - 1, j0, -1):
            d = pts[j] - pts[j - 1]
            if float(d @ d) > 0:
                heading = math.atan2(d[1], d[0])
                break
    if heading is None:
        heading = 0.0
    ends = walked < cfg["range"] - cfg["end_margin"]
    out[:] = [1.0, 1.0 if ends else 0.0, walked if ends else 0.0, ref.wrap(heading - th)]
    return out


def standing(history, gate, dt):
    h = np.array(history, dtype=float)
    steps = gate["steps"]
    if len(h) < steps + 1:
        return False
    return all(np.linalg.norm(h[i] - h[i - 1]) < gate["speed"] * dt for i in range(len(h) - steps, len(h)))


def baseline_alternatives(count, prediction, c0):
    """The baseline's modes other than C_0, most probable first (ties: the
    earlier mode), padded with C_0 at probability 0; and p(C_0)."""
    modes = [np.array(m, dtype=float) for m in prediction["modes"]] if prediction else []
    probs = list(prediction["probs"]) if prediction else []
    ranked = sorted(range(len(modes)), key=lambda k: -probs[k])
    p0, alts, alt_probs = (1.0 if not modes else 0.0), [], []
    c0_seen = False
    for k in ranked:
        if not c0_seen and np.array_equal(modes[k], c0):
            c0_seen, p0 = True, probs[k]
        elif len(alts) < count:
            alts.append(modes[k])
            alt_probs.append(probs[k])
    while len(alts) < count:
        alts.append(np.array(c0, dtype=float))
        alt_probs.append(0.0)
    return p0, alts, alt_probs


def fuse(doc, sample, c0, prediction=None):
    """prediction: the baseline's record (modes, probs), for baseline_modes."""
    ext = doc["config"]["fusion"]["extended"]
    dt = doc["config"]["predictor"]["sample"]["dt"]
    phi, world, x_hat = paper_phi(doc, sample["history"], c0)
    omega_rep = phi[-3]  # s = [v, a_rep, omega_rep, ...] ends the paper's phi
    if ext["leader"]["enabled"]:
        phi = np.concatenate([phi, leader_block(ext["leader"], sample, x_hat, dt)])
    if ext["map"]["enabled"]:
        phi = np.concatenate([phi, map_block(ext["map"], sample, x_hat)])
    extras = []
    if ext.get("follow", {}).get("enabled", False):
        extras.append(follow_trajectory(ext["follow"], ext["leader"], sample, x_hat, world[1], dt, len(c0)))
    if ext.get("sharp_turns", {}).get("enabled", False):
        extras += sharp_turn_trajectories(ext["sharp_turns"], doc["config"]["predictor"], x_hat, omega_rep)
    if ext.get("baseline_modes", {}).get("enabled", False):
        p0, alts, alt_probs = baseline_alternatives(ext["baseline_modes"]["count"], prediction,
                                                    np.array(c0, dtype=float))
        phi = np.concatenate([phi, [p0] + alt_probs])
        extras += alts
    if extras:
        if doc["features"]["frame"] == "heading":
            c, s = math.cos(x_hat[2]), math.sin(x_hat[2])
        else:
            c, s = 1.0, 0.0
        rot = np.array([[c, s], [-s, c]])
        origin = np.array(sample["history"][-1], dtype=float)
        local0 = ((world[0] - origin) @ rot.T).reshape(-1)
        for traj in extras:
            phi = np.concatenate([phi, ((traj - origin) @ rot.T).reshape(-1) - local0])
        world = world + extras
    assert phi.size == doc["features"]["length"]
    a = (phi - np.array(doc["features"]["mean"])) / np.array(doc["features"]["std"])
    layers = doc["network"]["layers"]
    for i, layer in enumerate(layers):
        a = np.array(layer["weight"], dtype=float) @ a + np.array(layer["bias"], dtype=float)
        if i + 1 < len(layers):
            a = np.maximum(a, 0.0)
    e = np.exp(a - a.max())
    w = e / e.sum()
    if ext["standstill_gate"]["enabled"] and standing(sample["history"], ext["standstill_gate"], dt):
        w = np.zeros(len(world))
        w[0] = 1.0
    return w, sum(w[k] * world[k] for k in range(len(world)))
