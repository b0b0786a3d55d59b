"""The kitchen's control-mode table (the seed's GMM joint-position question) from two bench runs.

    colada bench --suite kitchen --preset kitchen --control joint --out K-joint
    colada bench --suite kitchen --preset kitchen --control ee --out K-ee
    python benchmarks/kitchen_control_table.py joint=K-joint ee=K-ee

prints each policy's pre-trained, fine-tuned, overall success and forgetting under each control
mode, from each folder's results.json (docs/benchmark-kitchen.md).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "runs", nargs="+", metavar="MODE=DIR", help="a control mode and its --out folder"
    )
    args = ap.parse_args()
    from colada.bench.tables import control_table

    runs = {}
    for item in args.runs:
        mode, _, folder = item.partition("=")
        if not folder:
            ap.error(f"expected MODE=DIR, got '{item}'")
        runs[mode] = json.loads((Path(folder) / "results.json").read_text())
    print(control_table(runs))


if __name__ == "__main__":
    main()
