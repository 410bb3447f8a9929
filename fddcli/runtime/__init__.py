"""Where commands run: many assets at once (a fleet) and one long series as chained tasks.

:mod:`.tasks` holds one frozen option object per fleet command and what one asset runs (the
API function of the command, called directly); :mod:`.fleet` expands inputs into assets and runs
them here, in local worker processes or on a dask.distributed cluster; :mod:`.series` cuts one
series into spans diagnosed one after another, the state handed from task to task; and
:mod:`.signals` makes SIGTERM unwind a task so that its temporary outputs are removed.
"""
