"""Times the `paper` run on two threads and on one, then our training against scikit-learn's on the
same feature matrix, and prints the ratio measured in this one run.

    cargo xtask paper && .venv/bin/python tests/python/bench_training.py

Both sides do the same work: z-score, PCA (3), K-means (K = 4, 10 starts),
and seven 20-10 ReLU networks (the hold-out, the run hold-out and five
folds), each the best of 4 starts trained by L-BFGS for at most 1000
iterations, on the windows of `target/paper/dataset.csv`. Ours uses both cores (rayon); scikit-learn's
numpy uses what its BLAS uses."""

import csv
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np
import figures
from sklearn.cluster import KMeans
from sklearn.decomposition import PCA
from sklearn.model_selection import StratifiedKFold
from sklearn.neural_network import MLPClassifier
from sklearn.preprocessing import StandardScaler

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = ROOT / "target/release/diagnostics"
FMU = ROOT / "target/fmu/suspension.fmu"
DATA = ROOT / "target/paper/dataset.csv"


def timed(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def main():
    if not (BIN.exists() and FMU.exists() and DATA.exists()):
        sys.exit("run `cargo xtask paper` first")
    with tempfile.TemporaryDirectory() as tmp:
        def paper_on(threads):
            env = {**os.environ, "RAYON_NUM_THREADS": str(threads)}
            return timed(lambda: subprocess.run(
                [BIN, "paper", "--fmu", FMU, "--out", pathlib.Path(tmp) / f"paper-{threads}"],
                check=True, capture_output=True, env=env))
        paper = paper_on(2)
        serial = paper_on(1)
        ours = timed(lambda: subprocess.run(
            [BIN, "train", "--dataset", DATA, "--out", pathlib.Path(tmp) / "m.json"],
            check=True, capture_output=True))

    rows = list(csv.DictReader(open(DATA)))
    columns = list(rows[0])
    x = np.array([[float(r[c]) for c in columns[: columns.index("label")]] for r in rows])
    label = np.array([r["label"] for r in rows])
    holdout = np.array([r["holdout"] == "1" for r in rows])
    runs = np.array([r["run"] for r in rows])

    def sklearn_training():
        train = ~holdout
        z = StandardScaler().fit_transform(x[train])
        KMeans(4, n_init=10, random_state=0).fit(PCA(3).fit_transform(z))
        labelled = label != ""
        held_runs = set(sorted(set(runs[labelled]))[::5])
        splits = [(train & labelled, holdout), (labelled & ~np.isin(runs, list(held_runs)), None)]
        idx = np.flatnonzero(labelled)
        for fit_rows, _ in StratifiedKFold(5, shuffle=True, random_state=0).split(idx, label[idx]):
            mask = np.zeros(len(x), bool)
            mask[idx[fit_rows]] = True
            splits.append((mask, None))
        for fit_rows, _ in splits:
            scaler = StandardScaler().fit(x[fit_rows])
            for start in range(4):
                MLPClassifier(hidden_layer_sizes=(20, 10), solver="lbfgs", alpha=0, max_iter=1000,
                              random_state=start).fit(scaler.transform(x[fit_rows]), label[fit_rows])

    theirs = timed(sklearn_training)
    print("paper run (46 FMU runs + 8 test sets + 36 fed back + 33 exposure runs, two trainings,"
          f" report): {paper:.2f} s")
    print(f"paper run on 1 thread:               {serial:.2f} s ({serial / paper:.2f} x slower)")
    print(f"training, ours (diagnostics train):  {ours:.2f} s")
    print(f"training, scikit-learn, same work:   {theirs:.2f} s")
    print(f"ratio scikit-learn / ours:           {theirs / ours:.2f}")
    figures.write("training", "cargo xtask paper && .venv/bin/python tests/python/bench_training.py", [
        figures.figure("the whole `paper` run, 2 threads", paper, f"{paper:.2f} s", at_most=2.0),
        figures.figure("`paper` on 2 threads against 1", serial / paper,
                       f"{serial / paper:.2f}x ({serial:.2f} s on 1 thread)", at_least=1.7),
        figures.figure("our training against scikit-learn's time", ours / theirs,
                       f"{ours / theirs:.2f}x ({ours:.2f} s against {theirs:.2f} s)", at_most=0.7),
    ])


if __name__ == "__main__":
    main()
