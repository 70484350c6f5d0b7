#!/usr/bin/env python3
"""Summarises hop-eval reports of several draws of one flight.

    scripts/summarise-draws.py build/eval/levir-2date/draws/seed-*/report.json

Where most frames fail registration one draw's figures swing with any change
(docs/evaluation.md, "How much one run says"), so a change is judged on the
draws together: per method, each draw's RMSE, failures, wrong fixes and
covariance, their median and the worst, and the draws on which a method ends
worse than optical flow alone. Each report is named by its folder (seed-N).
"""
import json
import os
import statistics
import sys

# (report key, heading, scale, whether the largest value is the worst) per
# figure; a covariance figure is bad both ways, so it has no worst.
FIGURES = [
    ("rmse_m", "RMSE m", 1.0, True),
    ("failure_rate", "failures %", 100.0, True),
    ("wrong_fix_rate", "wrong fixes %", 100.0, True),
    ("covariance.within_95", "within 95 % ellipse %", 100.0, False),
    ("covariance.nees_mean", "NEES mean", 1.0, False),
    ("first_fix_s", "first fix s", 1.0, True),
]


def fail(message):
    print(f"summarise-draws: {message}", file=sys.stderr)
    sys.exit(1)


def value(method, key):
    v = method
    for part in key.split("."):
        if not isinstance(v, dict) or part not in v:
            return None
        v = v[part]
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            report = json.load(f)
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    except json.JSONDecodeError as e:
        fail(f"{path}: not JSON ({e.msg}, line {e.lineno})")
    methods = report.get("methods") if isinstance(report, dict) else None
    if not isinstance(methods, dict) or not methods:
        fail(f"{path}: no 'methods' in it (is it a hop-eval --json report?)")
    return methods


def name_of(path):
    folder = os.path.basename(os.path.dirname(os.path.abspath(path)))
    return folder or os.path.basename(path)


def summarise(paths):
    draws = [(name_of(p), load(p)) for p in paths]
    names = [n for n, _ in draws]
    if len(set(names)) != len(names):
        names = [os.path.abspath(p) for p in paths]  # two reports of one folder name: say which
    methods = []
    for _, m in draws:
        methods += [k for k in m if k not in methods]
    width = max(len(n) for n in names + ["median"]) + 2
    lines = [f"{len(draws)} draws: {', '.join(names)}"]
    for method in methods:
        lines.append("")
        lines.append(f"{method}:")
        lines.append(f"  {'':<22}" + "".join(f"{n:>{width}}" for n in names) + f"{'median':>{width}}{'worst':>{width}}")
        for key, heading, scale, largest_is_worst in FIGURES:
            got = [value(m.get(method, {}), key) for _, m in draws]
            cells = "".join(f"{'-' if v is None else f'{v * scale:.2f}':>{width}}" for v in got)
            known = [v * scale for v in got if v is not None]
            median = f"{statistics.median(known):.2f}" if known else "-"
            worst = f"{max(known):.2f}" if known and largest_is_worst else ""
            lines.append(f"  {heading:<22}{cells}{median:>{width}}{worst:>{width}}")
        if method != "of_only" and any("of_only" in m for _, m in draws):
            rmse = [value(m.get(method, {}), "rmse_m") for _, m in draws]
            flow = [value(m.get("of_only", {}), "rmse_m") for _, m in draws]
            worse = [n for n, a, b in zip(names, rmse, flow) if a is not None and b is not None and a > b]
            lines.append(f"  worse than of_only on: {', '.join(worse) if worse else 'none'}")
    return "\n".join(lines)


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) >= 2 else 1
    print(summarise(argv[1:]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
