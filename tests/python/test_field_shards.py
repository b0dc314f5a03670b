"""The field study cut into shards on one machine and merged: the same
study as one run, however it is cut."""

import subprocess

import pytest

from conftest import BINARY, FIELD_PLAN, assert_same_study


@pytest.mark.parametrize("count", [1, 3])
def test_a_study_merged_from_its_shards_is_the_one_machine_study(field, fmu, tmp_path, count):
    shards = tmp_path / "shards"
    for i in range(1, count + 1):
        run = subprocess.run(
            [BINARY, "field", "--fmu", fmu, "--plan", str(FIELD_PLAN), "--shard", f"{i}/{count}", "--out", str(shards)],
            capture_output=True,
            text=True,
        )
        assert run.returncode == 0, run.stderr
        assert f"shard {i}/{count}: " in run.stdout
        # Only the shard: nothing that needs all runs.
        assert sorted(p.name for p in shards.iterdir()) == [f"shard-{j}-of-{count}.json" for j in range(1, i + 1)]
    merged = tmp_path / "merged"
    run = subprocess.run([BINARY, "field", "--merge", str(shards), "--out", str(merged)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert f"merged from {count} shards" in (merged / "report.md").read_text()
    assert_same_study(field, merged)
