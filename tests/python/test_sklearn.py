"""Our PCA, K-means and network against scikit-learn's on the dataset the
`paper` command exported: same windows, same hold-out split."""

import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest
from sklearn.cluster import KMeans
from sklearn.decomposition import PCA
from sklearn.neural_network import MLPClassifier
from sklearn.preprocessing import StandardScaler

from conftest import ROOT


@pytest.fixture(scope="module")
def paper():
    directory = pathlib.Path(os.environ.get("PAPER_DIR", ROOT / "target/paper-test"))
    if not (directory / "report.json").exists():
        pytest.fail(f"{directory} holds no complete paper run: run `cargo xtask test`")
    rows = list(csv.DictReader(open(directory / "dataset.csv")))
    columns = list(rows[0])
    features = columns[: columns.index("label")]
    return {
        "dir": directory,
        "x": np.array([[float(r[c]) for c in features] for r in rows]),
        "label": np.array([r["label"] for r in rows]),
        "holdout": np.array([r["holdout"] == "1" for r in rows]),
        "model": json.load(open(directory / "model.json")),
        "report": json.load(open(directory / "report.json")),
    }


def training_scores(paper):
    train = ~paper["holdout"]
    scaler = StandardScaler().fit(paper["x"][train])
    return scaler, scaler.transform(paper["x"][train])


def test_scaler_and_pca_equal_scikit_learn(paper):
    model = paper["model"]
    scaler, z = training_scores(paper)
    np.testing.assert_allclose(model["classifier"]["scaler"]["mean"], scaler.mean_, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(model["classifier"]["scaler"]["scale"], scaler.scale_, rtol=1e-12)
    pca = PCA(n_components=len(model["pca"]["components"])).fit(z)
    np.testing.assert_allclose(model["pca"]["explained_variance"], pca.explained_variance_, rtol=1e-9)
    np.testing.assert_allclose(
        model["pca"]["explained_variance_ratio"], pca.explained_variance_ratio_, rtol=1e-9
    )
    # Same axes up to sign; ours fix the sign (largest loading positive).
    for ours, theirs in zip(model["pca"]["components"], pca.components_):
        assert abs(abs(np.dot(ours, theirs)) - 1) < 1e-9


def test_kmeans_inertia_is_no_worse_than_scikit_learn(paper, tmp_path):
    starts = 10
    binary = os.environ.get("DIAGNOSTICS", str(ROOT / "target/debug/diagnostics"))
    model_path = tmp_path / "model.json"
    subprocess.run(
        [binary, "train", "--dataset", str(paper["dir"] / "dataset.csv"),
         "--kmeans-replicates", str(starts), "--out", str(model_path)],
        check=True,
        capture_output=True,
    )
    ours = json.load(open(model_path))
    _, z = training_scores(paper)
    scores = PCA(n_components=len(ours["pca"]["components"])).fit_transform(z)
    theirs = KMeans(n_clusters=4, n_init=starts, max_iter=100, random_state=0).fit(scores)
    assert ours["kmeans_inertia"] <= theirs.inertia_ * (1 + 1e-12), (ours["kmeans_inertia"], theirs.inertia_)


def test_network_holdout_accuracy_within_two_points_of_scikit_learn(paper):
    train = ~paper["holdout"]
    labelled = paper["label"] != ""
    scaler = StandardScaler().fit(paper["x"][train])
    fit_rows = train & labelled
    net = MLPClassifier(
        hidden_layer_sizes=(20, 10), solver="lbfgs", alpha=0, max_iter=1000, random_state=0
    ).fit(scaler.transform(paper["x"][fit_rows]), paper["label"][fit_rows])
    test = paper["holdout"]
    theirs = np.mean(net.predict(scaler.transform(paper["x"][test])) == paper["label"][test])
    ours = paper["report"]["validation"]["accuracy"]
    assert paper["report"]["validation"]["samples"] == test.sum()
    assert abs(ours - theirs) <= 0.02, (ours, theirs)
