"""Dask's preload for the local cluster's worker processes (sil/campaign.py): SIGINT ignored in
each worker, so that a Ctrl-C at the terminal reaches the harness alone. The harness cancels the
campaign and closes the cluster; the workers stop on SIGTERM, and the nodes of the runs they were
flying with them (each asked the kernel for SIGTERM when its parent dies). Without it every worker
took the Ctrl-C too and printed the nanny's KeyboardInterrupt traceback. A run's nodes, started by
a worker, inherit the ignored SIGINT and keep it (configs.wire.spec.catch_stop_signals)."""

from __future__ import annotations

import signal
import threading
from typing import Any


def dask_setup(worker: Any) -> None:
    """Called by Dask in the worker process as the worker starts (its event loop, the main thread)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
