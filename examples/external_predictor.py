#!/usr/bin/env python3
"""An external trajfuse predictor using only the standard library.

It speaks the protocol of docs/external_predictor.md on stdin/stdout: answer
the handshake, then one response line per request line. The forecast here is
a two-mode one (constant velocity, and constant velocity at 70 % speed) so
that the multimodal path is exercised; put your own model in predict().

Run it inside trajfuse:
    trajfuse predict --predictor external --command "python3 examples/external_predictor.py" \
        --samples samples.jsonl --out predictions.jsonl
"""
import json
import sys

PROTOCOL = "trajfuse.external/1"


def predict(agent, horizon):
    history = agent["history"]
    x, y = history[-1]
    if len(history) >= 2:
        vx, vy = x - history[-2][0], y - history[-2][1]
    else:
        vx, vy = 0.0, 0.0
    cv = [[x + vx * t, y + vy * t] for t in range(1, horizon + 1)]
    slow = [[x + 0.7 * vx * t, y + 0.7 * vy * t] for t in range(1, horizon + 1)]
    return {"id": agent["id"], "modes": [cv, slow], "probs": [0.8, 0.2]}


def main():
    for line in sys.stdin:
        if not line.strip():
            continue
        request = json.loads(line)
        if request.get("type") == "hello":
            reply = {"protocol": PROTOCOL, "name": "example-cv"}
        else:
            horizon = request["horizon"]
            reply = {"predictions": [predict(a, horizon) for a in request["agents"]]}
        sys.stdout.write(json.dumps(reply) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
