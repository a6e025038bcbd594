"""The results table written as chunks are recorded (issue 16, item 3): one Parquet row group per
chunk, in design order whatever order the chunks finish in, never more than one chunk table held.

The reference is the table of the chunks themselves, computed by ``compute_chunk`` and
concatenated by pandas (what the table is, however it is written).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from wingflutter.campaign import runner
from wingflutter.campaign.runner import TableWriter, VerifiedChunks, compute_chunk, read_results, run_sweep
from wingflutter.campaign.store import ChunkStore, Manifest
from wingflutter.campaign.sweep_def import sweep_from_dict

SECTION = {"semichord": 1.0, "mass_ratio": 20.0, "radius_of_gyration_squared": 0.24, "elastic_axis": -0.2,
           "cg_offset": 0.1, "frequency_ratio": 0.4, "pitch_frequency": 50.0}
CHUNK = 7


def definition():
    # cg_offset 0.6 > r = 0.49: invalid designs (their own status messages) in some chunks.
    return sweep_from_dict({"section": dict(SECTION), "aero": {"model": "quasi-steady", "apparent_mass": True},
                            "sweep": {"section.mass_ratio": {"start": 5.0, "stop": 80.0, "num": 6, "scale": "log"},
                                      "section.cg_offset": [-0.1, 0.1, 0.6],
                                      "section.elastic_axis": [-0.4, 0.0]}})


def concatenated(d, chunk_size):
    return pd.concat([compute_chunk(d, k, chunk_size) for k in range(runner.chunk_count(d, chunk_size))])


def test_table_is_the_chunks_concatenated_one_row_group_each(tmp_path):
    d = definition()
    table = run_sweep(d, tmp_path / "out", chunk_size=CHUNK, local=True).table
    pd.testing.assert_frame_equal(read_results(table), concatenated(d, CHUNK))
    groups = pq.ParquetFile(table).metadata
    assert groups.num_row_groups == runner.chunk_count(d, CHUNK) == 6
    assert [groups.row_group(k).num_rows for k in range(groups.num_row_groups)] == [7, 7, 7, 7, 7, 1]


def test_chunks_recorded_out_of_order_are_written_in_design_order(tmp_path):
    """A chunk recorded before its predecessors waits as an index (no table is held for it) and is
    written as soon as they are: memory is one chunk table, by construction."""
    d = definition()
    out = tmp_path / "out"
    store = ChunkStore(out)
    manifest = Manifest(out / "sweep.json", {})
    n = runner.chunk_count(d, CHUNK)
    for k in range(n):
        manifest.add(k, store.write(k, compute_chunk(d, k, CHUNK)))
    chunks = VerifiedChunks(store, manifest, d, CHUNK)
    with TableWriter(chunks, n, "parquet", d) as writer:
        for k in (5, 3, 4, 1, 2):
            writer.add(k)
            assert writer.next == 0 and writer.waiting <= set(range(n)) and all(type(i) is int for i in writer.waiting)
        writer.add(0)
        assert writer.next == n and not writer.waiting
        table = writer.finish()
        summary = writer.summary.result()
    expected = concatenated(d, CHUNK)
    pd.testing.assert_frame_equal(read_results(table), expected)
    assert chunks.recomputed == 0
    # The summary, from the same tables: counts and the lowest flutter speed by an independent pandas reading.
    status = expected["status"].astype(str).str.split(":").str[0]
    assert summary["counts"] == {k: int(v) for k, v in status.value_counts().items()}
    flutter = expected["flutter_speed"][status == "flutter"]
    assert summary["lowest_design"] == int(flutter.idxmin()) and summary["lowest_flutter_speed"] == flutter.min()


@pytest.mark.parametrize("fmt", ["csv", "parquet"])
def test_an_interrupted_writer_leaves_no_table(tmp_path, fmt):
    d = definition()

    def interrupt(index):
        if index == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(d, tmp_path / "out", chunk_size=CHUNK, local=True, fmt=fmt, on_chunk=interrupt)
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["chunks", "sweep.json"]
    # Resumed, the table is the whole sweep's.
    table = run_sweep(d, tmp_path / "out", chunk_size=CHUNK, local=True, fmt=fmt, resume=True).table
    np.testing.assert_array_equal(read_results(table).index, np.arange(d.size))
