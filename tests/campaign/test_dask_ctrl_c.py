"""Ctrl-C during a Dask sweep ends as an interruption, not as a lost cluster (issue 14, item 12).

Regression: Dask's client took the KeyboardInterrupt of a Ctrl-C for a lost scheduler and cancelled
every future, so the run printed "the Dask cluster lost its scheduler ..." with exit 1 instead of
the interrupted line (exit 130). Checked by hand on a LocalCluster: one line, exit 130.
"""

from __future__ import annotations

import os
import signal
import time

import pytest

from wingflutter.campaign.distributed import _ctrl_c_noted
from wingflutter.campaign.pool import WorkerDied


def _sigint_swallowed_then_cluster_lost():
    try:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1.0)  # the signal arrives here
    except KeyboardInterrupt:
        pass  # what Dask's client does with it
    raise WorkerDied("the Dask cluster lost its scheduler")


@pytest.mark.skipif(not hasattr(signal, "SIGINT") or os.name != "posix", reason="needs POSIX signals")
def test_a_lost_cluster_after_a_ctrl_c_is_an_interruption():
    with pytest.raises(KeyboardInterrupt):
        with _ctrl_c_noted():
            _sigint_swallowed_then_cluster_lost()


def test_a_lost_cluster_without_a_ctrl_c_stays_a_lost_cluster():
    # The handler before is restored, whatever it was (a test runner's worker may have its own).
    before = signal.getsignal(signal.SIGINT)
    with pytest.raises(WorkerDied):
        with _ctrl_c_noted():
            raise WorkerDied("the Dask cluster lost its scheduler")
    assert signal.getsignal(signal.SIGINT) is before
