"""An independent numpy implementation of the fusion forward pass.

Written from docs/method.md (sections 2 to 7) and docs/checkpoint.md only:
history -> observations -> EKF -> mode candidates -> features -> standardised
-> MLP -> softmax weights -> fused trajectory. It shares no code with the C++
implementation, so agreement to 1e-9 checks both.
"""
import json
import math

import numpy as np

CHECKSUM_KEY = ',"checksum":"'


def fnv1a64_hex(data: bytes) -> str:
    h = 0xCBF29CE484222325
    for byte in data:
        h ^= byte
        h = (h * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return "%016x" % h


def load_checkpoint(path):
    """Reads a checkpoint and verifies its checksum (docs/checkpoint.md)."""
    raw = open(path, "rb").read()
    doc = json.loads(raw)
    at = raw.rfind(CHECKSUM_KEY.encode())
    expected = "fnv1a64:" + fnv1a64_hex(raw[:at])
    if doc["checksum"] != expected:
        raise ValueError("checksum mismatch: %s vs %s" % (doc["checksum"], expected))
    if doc["format"] != "trajfuse.fusion-checkpoint/1":
        raise ValueError("unknown format " + doc["format"])
    return doc


def wrap(a):
    w = a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))
    if w >= math.pi:
        w -= 2.0 * math.pi
    if w < -math.pi:
        w += 2.0 * math.pi
    return w


def clip(x, lo, hi):
    return min(max(x, lo), hi)


class Predictor:
    """Sections 2 to 5 with the constants of the checkpoint's config.predictor."""

    def __init__(self, cfg):
        self.dt = cfg["sample"]["dt"]
        self.horizon = cfg["sample"]["horizon"]
        obs = cfg["observations"]
        self.min_step = obs["min_heading_step"]
        self.v_max = obs["v_max"]
        self.a_min, self.a_max = obs["a_min"], obs["a_max"]
        self.omega_max = obs["omega_max"]
        self.p0 = np.diag(cfg["ekf"]["p0"]).astype(float)
        self.q = np.diag(cfg["ekf"]["q"]).astype(float)
        self.r = np.diag(cfg["ekf"]["r"]).astype(float)
        self.modes = cfg["modes"]
        self.scores = cfg["scores"]

    def observations(self, hist):
        n = len(hist)
        theta = [0.0] * n
        v = [0.0] * n
        defined = [False] * n
        for i in range(1, n):
            dx, dy = hist[i][0] - hist[i - 1][0], hist[i][1] - hist[i - 1][1]
            length = math.hypot(dx, dy)
            v[i] = clip(length / self.dt, 0.0, self.v_max)
            if length >= self.min_step:
                theta[i] = wrap(math.atan2(dy, dx))
                defined[i] = True
        firsts = [i for i in range(1, n) if defined[i]]
        last = theta[firsts[0]] if firsts else 0.0
        for i in range(1, n):
            if defined[i]:
                last = theta[i]
            else:
                theta[i] = last
        theta[0], v[0] = theta[1], v[1]
        z = [np.array([hist[i][0], hist[i][1], theta[i], v[i]]) for i in range(n)]
        u = [np.zeros(2)]
        for i in range(1, n):
            a = clip((v[i] - v[i - 1]) / self.dt, self.a_min, self.a_max)
            om = clip(wrap(theta[i] - theta[i - 1]) / self.dt, -self.omega_max, self.omega_max)
            u.append(np.array([a, om]))
        return z, u

    def mid(self, x, u):
        return x[2] + u[1] * self.dt / 2.0, clip(x[3] + u[0] * self.dt / 2.0, 0.0, self.v_max)

    def f(self, x, u):
        th_mid, v_mid = self.mid(x, u)
        return np.array([x[0] + v_mid * math.cos(th_mid) * self.dt,
                         x[1] + v_mid * math.sin(th_mid) * self.dt,
                         wrap(x[2] + u[1] * self.dt),
                         clip(x[3] + u[0] * self.dt, 0.0, self.v_max)])

    def jacobian(self, x, u):
        th_mid, v_mid = self.mid(x, u)
        F = np.eye(4)
        F[0, 2] = -v_mid * math.sin(th_mid) * self.dt
        F[0, 3] = math.cos(th_mid) * self.dt
        F[1, 2] = v_mid * math.cos(th_mid) * self.dt
        F[1, 3] = math.sin(th_mid) * self.dt
        return F

    def ekf(self, z, u):
        x, P = z[0].copy(), self.p0.copy()
        for i in range(1, len(z)):
            F = self.jacobian(x, u[i])
            x_pred = self.f(x, u[i])
            P_pred = F @ P @ F.T + self.q
            y = z[i] - x_pred
            y[2] = wrap(y[2])
            K = P_pred @ np.linalg.inv(P_pred + self.r)
            x = x_pred + K @ y
            x[2] = wrap(x[2])
            x[3] = clip(x[3], 0.0, self.v_max)
            P = (np.eye(4) - K) @ P_pred
            P = (P + P.T) / 2.0
        return x, P

    def candidates(self, hist):
        z, u = self.observations(hist)
        x_hat, P_hat = self.ekf(z, u)
        n = len(hist)
        w = min(self.modes["control_window"], n - 1)
        a_rep = sum(u[i][0] for i in range(n - w, n)) / w
        om_rep = sum(u[i][1] for i in range(n - w, n)) / w
        m = self.modes
        controls = [(0.0, 0.0), (max(a_rep, m["accel_min"]), 0.0), (min(a_rep, m["decel_max"]), 0.0),
                    (0.0, max(om_rep, m["left_min"])), (0.0, min(om_rep, m["right_max"]))]
        cands = []
        for a, om in controls:
            x, traj = x_hat.copy(), []
            for _ in range(self.horizon):
                x = self.f(x, np.array([a, om]))
                traj.append([x[0], x[1]])
            cands.append(np.array(traj))
        s = self.scores
        aa, aw = abs(a_rep), abs(om_rep)
        score = np.array([
            s["cv"]["bias"] - aa / s["cv"]["a_scale"] - aw / s["cv"]["omega_scale"],
            (a_rep - s["a_thr"]) / s["longitudinal"]["a_scale"] - aw / s["longitudinal"]["omega_scale"],
            (-a_rep - s["a_thr"]) / s["longitudinal"]["a_scale"] - aw / s["longitudinal"]["omega_scale"],
            (om_rep - s["omega_thr"]) / s["turning"]["omega_scale"] - aa / s["turning"]["a_scale"],
            (-om_rep - s["omega_thr"]) / s["turning"]["omega_scale"] - aa / s["turning"]["a_scale"]])
        e = np.exp(score - score.max())
        pi = e / e.sum()
        summary = np.array([x_hat[3], a_rep, om_rep, math.sqrt(P_hat[0, 0] + P_hat[1, 1]),
                            math.sqrt(P_hat[3, 3])])
        return x_hat, cands, pi, summary


def fuse(doc, history, c0):
    """Weights (6) and fused trajectory (T x 2, world) for one agent."""
    pred = Predictor(doc["config"]["predictor"])
    x_hat, cands, pi, summary = pred.candidates(history)
    origin = np.array(history[-1], dtype=float)
    if doc["features"]["frame"] == "heading":
        c, s = math.cos(x_hat[2]), math.sin(x_hat[2])
    else:
        c, s = 1.0, 0.0
    rot = np.array([[c, s], [-s, c]])  # local = R(-theta) (p - origin)
    world = [np.array(c0, dtype=float)] + cands
    local = [((p - origin) @ rot.T).reshape(-1) for p in world]  # time-major x1, y1, ...
    c_bar = sum(pi[k] * local[k + 1] for k in range(5))
    onehot = np.zeros(5)
    onehot[int(np.argmax(pi))] = 1.0
    phi = np.concatenate([local[0]] + [local[k] - local[0] for k in range(1, 6)] +
                         [c_bar - local[0], pi, onehot, summary])
    assert phi.size == doc["features"]["length"]
    a = (phi - np.array(doc["features"]["mean"])) / np.array(doc["features"]["std"])
    layers = doc["network"]["layers"]
    for i, layer in enumerate(layers):
        a = np.array(layer["weight"], dtype=float) @ a + np.array(layer["bias"], dtype=float)
        if i + 1 < len(layers):
            a = np.maximum(a, 0.0)
    e = np.exp(a - a.max())
    w = e / e.sum()
    fused = sum(w[k] * world[k] for k in range(6))
    return w, fused


def most_probable(prediction):
    probs = prediction["probs"]
    best = 0
    for k in range(1, len(probs)):
        if probs[k] > probs[best]:
            best = k
    return prediction["modes"][best]
