"""python -m suspension_dask field|diagnose ...: see --help."""

import argparse
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _arguments():
    p = argparse.ArgumentParser(
        prog="python -m suspension_dask",
        description="The field study and fleet diagnosis on a Dask cluster, by our diagnostics binary.",
    )
    p.add_argument(
        "--scheduler",
        help="The cluster's scheduler, tcp://HOST:PORT; a LocalCluster on this machine when absent.",
    )
    p.add_argument(
        "--workers", type=int, default=os.cpu_count(), help="A LocalCluster's workers, one thread each."
    )
    p.add_argument(
        "--binary",
        default=os.environ.get("DIAGNOSTICS", str(ROOT / "target/release/diagnostics")),
        help="The diagnostics binary, at the same path on every worker (default: $DIAGNOSTICS, else this "
        "checkout's release build).",
    )
    commands = p.add_subparsers(dest="command", required=True)
    field = commands.add_parser("field", help="The field study, its shards on the workers, merged here.")
    field.add_argument("--fmu", required=True, help="The car's FMU, at the same path on every worker.")
    field.add_argument("--plan", help="TOML plan, shipped with each shard; the full study when absent.")
    field.add_argument("--shards", type=int, help="Shards to cut the study into (default: 4 per worker).")
    field.add_argument("--out", required=True, help="The study's folder; its shards go to OUT/shards.")
    diagnose = commands.add_parser("diagnose", help="A verdict on every recording of a folder.")
    diagnose.add_argument("--model", required=True, help="A field model (field's model.json), shipped to the workers.")
    diagnose.add_argument(
        "--recordings",
        "--csv-dir",
        dest="recordings",
        required=True,
        help="A folder of loggers' recordings (*.csv, *.mf4), at the same path on every worker.",
    )
    diagnose.add_argument(
        "--channels", help="A TOML map of the loggers' channels to the model's, shipped with each task."
    )
    diagnose.add_argument(
        "--speed-channel",
        "--speed-column",
        dest="speed_channel",
        help="The recordings' channel that logs the car's speed, in its own unit (m/s, km/h, mph).",
    )
    diagnose.add_argument("--batch", type=int, default=16, help="Recordings per task.")
    diagnose.add_argument("--out", required=True, help="The verdicts' CSV, one row per recording.")
    return p.parse_args()


def _client(args):
    from distributed import Client, LocalCluster

    if args.scheduler:
        return Client(args.scheduler)
    if args.workers < 1:
        raise ValueError(f"--workers {args.workers} must be at least 1")
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, dashboard_address=None)
    return Client(cluster)


def _check_imports(client):
    """The scheduler and every worker import our tasks (the graph names
    them); without, Dask would wait for ever. `exec` is a builtin, so any
    Python can run it, and returns None, which any client can take back."""
    for run, who in ((client.run_on_scheduler, "the scheduler"), (client.run, "a worker")):
        try:
            run(exec, "import suspension_dask.tasks")
        except ImportError as e:
            raise RuntimeError(f"{who} cannot import suspension_dask ({e}): start it with PYTHONPATH=cluster")


def main():
    args = _arguments()
    from . import field, fleet

    try:
        with _client(args) as client:
            _check_imports(client)
            workers = len(client.scheduler_info()["workers"]) or 1
            if args.command == "field":
                shards = args.shards or 4 * workers
                if shards < 1:
                    raise ValueError(f"--shards {shards} must be at least 1")
                field.run(client, args.binary, args.fmu, args.plan, args.out, shards)
            else:
                if args.batch < 1:
                    raise ValueError(f"--batch {args.batch} must be at least 1")
                n, refused = fleet.run(client, args.binary, args.model, args, args.out, args.batch)
                print(f"verdicts: {n} recordings, {refused} refused: {args.out}")
    except Exception as e:  # one clear line, whatever failed
        print(f"suspension_dask: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
