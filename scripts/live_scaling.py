#!/usr/bin/python3
"""Per-tick cost of `trajfuse live` against the number of vehicles on the road
(issue 19 item 4), from the `per_tick` rows of one or more timing.json files.

    scripts/live_scaling.py OUT.svg RUN_DIR [RUN_DIR ...]

Prints a Markdown table (ticks binned by vehicles on the road: mean CPU ms
per tick of SUMO's step, the state read, the prediction and the output, the
wall ms of all stages, and the prediction's CPU us per predicted vehicle) and
writes an SVG scatter of every tick's CPU ms (all stages, and the prediction
alone) against the vehicles on the road. Standard library only.
"""
import json
import sys


def rows_of(run_dir):
    t = json.load(open(run_dir + "/timing.json"))
    cols = t["per_tick"]["columns"]
    rows = [dict(zip(cols, r)) for r in t["per_tick"]["rows"]]
    # Since the pipeline (session 8) the copy of the tracks out of the recorder
    # is timed on the SUMO thread as its own column; before, it was part of
    # the prediction's CPU. Folded back in, so old and new runs compare.
    for r in rows:
        r["cpu_predict_ms"] += r.pop("cpu_gather_ms", 0.0)
    return rows


def table(rows, width):
    bins = {}
    for r in rows:
        bins.setdefault(int(r["present"]) // width, []).append(r)
    out = ["| vehicles on the road | ticks | SUMO step | state read | prediction | output | all (CPU) | all (wall, loaded) | prediction per vehicle |",
           "|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for b in sorted(bins):
        rs = bins[b]
        n = len(rs)
        mean = lambda k: sum(r[k] for r in rs) / n
        cpu = mean("cpu_sumo_step_ms") + mean("cpu_state_read_ms") + mean("cpu_predict_ms") + mean("cpu_output_ms")
        pred = sum(r["predicted"] for r in rs)
        per = 1e3 * sum(r["cpu_predict_ms"] for r in rs) / pred if pred else 0.0
        out.append(f"| {b * width}-{(b + 1) * width - 1} | {n} | {mean('cpu_sumo_step_ms'):.1f} ms | {mean('cpu_state_read_ms'):.2f} ms | "
                   f"{mean('cpu_predict_ms'):.1f} ms | {mean('cpu_output_ms'):.1f} ms | {cpu:.1f} ms | {mean('all_ms'):.0f} ms | {per:.1f} us |")
    return "\n".join(out)


def svg(rows, path):
    w, h, m = 640, 400, 60
    xmax = max(r["present"] for r in rows) * 1.05 or 1
    total = lambda r: r["cpu_sumo_step_ms"] + r["cpu_state_read_ms"] + r["cpu_predict_ms"] + r["cpu_output_ms"]
    ymax = max(max(total(r) for r in rows), 1.0) * 1.05
    X = lambda v: m + (w - 2 * m) * v / xmax
    Y = lambda v: h - m - (h - 2 * m) * v / ymax
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
             f'<rect width="{w}" height="{h}" fill="white"/>',
             f'<line x1="{m}" y1="{h - m}" x2="{w - m}" y2="{h - m}" stroke="black"/>',
             f'<line x1="{m}" y1="{m}" x2="{m}" y2="{h - m}" stroke="black"/>',
             f'<text x="{w / 2}" y="{h - 15}" text-anchor="middle">vehicles on the road at the tick</text>',
             f'<text x="15" y="{h / 2}" transform="rotate(-90 15 {h / 2})" text-anchor="middle">CPU ms per 0.5 s tick</text>',
             f'<text x="{m + 10}" y="{m - 20}" fill="#c0392b">all stages (SUMO step, state read, prediction, output)</text>',
             f'<text x="{m + 10}" y="{m - 6}" fill="#2471a3">prediction (context, baseline, candidates, fusion, warnings)</text>']
    for k in range(6):
        xv, yv = xmax * k / 5, ymax * k / 5
        parts.append(f'<text x="{X(xv):.0f}" y="{h - m + 16}" text-anchor="middle">{xv:.0f}</text>')
        parts.append(f'<text x="{m - 6}" y="{Y(yv) + 4:.0f}" text-anchor="end">{yv:.0f}</text>')
    for r in rows:
        parts.append(f'<circle cx="{X(r["present"]):.1f}" cy="{Y(total(r)):.1f}" r="1.5" fill="#c0392b" fill-opacity="0.5"/>')
        parts.append(f'<circle cx="{X(r["present"]):.1f}" cy="{Y(r["cpu_predict_ms"]):.1f}" r="1.5" fill="#2471a3" fill-opacity="0.5"/>')
    parts.append("</svg>")
    open(path, "w").write("\n".join(parts) + "\n")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    rows = [r for d in sys.argv[2:] for r in rows_of(d)]
    vmax = max(r["present"] for r in rows)
    print(table(rows, 500 if vmax > 2000 else 100))
    svg(rows, sys.argv[1])


if __name__ == "__main__":
    main()
