"""Parameter sweeps: a grid of coverage runs on Dask, a results table that survives a crash, plots.

`swarmphys.sweep(...)` is the Python API (returns a pandas DataFrame); `swarmphys sweep` the
command (:mod:`.command`). One idea per module: :mod:`.grid` (parameters, values, runs),
:mod:`.task` (one run on a worker), :mod:`.cluster` (LocalCluster or an existing scheduler),
:mod:`.table` (the CSV table), :mod:`.runner` (the driver), :mod:`.plots` (the PNGs).
Nothing here imports pandas, matplotlib or dask until a sweep runs, so `swarmphys run` stays quick.
"""
