"""The field study and fleet diagnosis on a Dask cluster.

The work is our `diagnostics` binary's: a study is cut into its shards
(`diagnostics field --shard I/N`), each simulated by a worker, and merged
here (`diagnostics field --merge`), which gives the one-machine study byte
for byte; a fleet's recordings are spread over the workers, each judged by
`diagnostics diagnose`. Dask schedules, shows progress and runs a shard
again when its worker dies.
"""
