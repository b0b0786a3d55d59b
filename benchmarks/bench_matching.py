"""Calibrate SkillMatcher's threshold on the labelled paraphrases; print accuracy vs threshold.

    python benchmarks/bench_matching.py

A step counts as right when its best skill is the labelled one and clears the threshold, or when
it is labelled unknown (null) and no skill clears it. The chosen threshold is the middle of the
widest run of thresholds with the best accuracy (robust to where exactly the data sits).
"""

from __future__ import annotations

import time
from importlib import resources

import numpy as np
import yaml

from colada.skills.matching import DEFAULT_THRESHOLD, SkillMatcher


def main() -> None:
    raw = yaml.safe_load(
        (resources.files("colada.skills") / "matching_paraphrases.yaml").read_text()
    )
    best_names, best_sims, labels = [], [], []
    t0 = time.perf_counter()
    n_texts = 0
    for group in raw["sets"]:
        matcher = SkillMatcher(group["skills"], threshold=0.0)
        texts = [t for t, _ in group["steps"]]
        n_texts += len(texts)
        sims = matcher.similarities(texts)
        names = list(group["skills"])
        for row, (_, label) in zip(sims, group["steps"]):
            j = int(np.argmax(row))
            best_names.append(names[j])
            best_sims.append(float(row[j]))
            labels.append(label)
    elapsed = time.perf_counter() - t0
    sims = np.array(best_sims)
    thresholds = np.round(np.arange(0.40, 0.951, 0.01), 2)
    accuracy = []
    for thr in thresholds:
        right = sum(
            (name == label and s >= thr) or (label is None and s < thr)
            for name, s, label in zip(best_names, sims, labels)
        )
        accuracy.append(right / len(labels))
    accuracy = np.array(accuracy)
    print(
        f"{len(labels)} labelled steps ({sum(lbl is None for lbl in labels)} unknown), "
        f"embedded in {elapsed:.2f} s (incl. model load)"
    )
    print("threshold  accuracy")
    for thr, acc in zip(thresholds, accuracy):
        print(f"  {thr:.2f}     {acc:.3f}")
    top = accuracy.max()
    runs, start = [], None
    for i, acc in enumerate(accuracy):
        if acc == top and start is None:
            start = i
        if (acc != top or i == len(accuracy) - 1) and start is not None:
            end = i if acc == top else i - 1
            runs.append((end - start, start, end))
            start = None
    _, lo, hi = max(runs)
    chosen = round(float((thresholds[lo] + thresholds[hi]) / 2), 2)
    at_default = accuracy[int(np.argmin(abs(thresholds - DEFAULT_THRESHOLD)))]
    print(
        f"best accuracy {top:.3f} for thresholds {thresholds[lo]:.2f}..{thresholds[hi]:.2f}; "
        f"chosen {chosen:.2f}"
    )
    print(
        f"DEFAULT_THRESHOLD in colada.skills.matching = {DEFAULT_THRESHOLD:.2f} "
        f"(accuracy {at_default:.3f})"
    )


if __name__ == "__main__":
    main()
