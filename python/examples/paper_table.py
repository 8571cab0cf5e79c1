"""The paper's table from Python: the benchmark grid of ``cargo xtask paper`` on the
emulated arm (8 controllers x 8 tasks x 3 seeds by default) and its Markdown tables.

``taskspace.paper`` runs the grid on ``--jobs`` threads with the GIL released and writes no
files; the identified controller model is read from (or identified into) ``--out``
(default: the repository's ``results/``).

usage: python paper_table.py [--controllers 1,5] [--tasks 1,2] [--seeds 1] [--out DIR]
"""
import argparse

import taskspace as ts


def numbers(s):
    return [int(x) for x in s.split(",")]


ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--controllers", type=numbers)
ap.add_argument("--tasks", type=numbers)
ap.add_argument("--seeds", type=numbers)
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--out")
args = ap.parse_args()
result = ts.paper(controllers=args.controllers, tasks=args.tasks, seeds=args.seeds,
                  jobs=args.jobs, out=args.out)
print(result["tables"])
best = min(result["runs"], key=lambda r: r["rms_position"])
print(f"best single run: controller {best['controller']}, task {best['task']}, seed "
      f"{best['seed']}: {best['rms_position'] * 1e3:.2f} mm")
