"""What a resume trusts (issue 14, items 1, 3, 9 and 10): the definition's digest, each chunk's
recorded SHA-256 and range, and nothing half-written. Every fault is injected by the test; a run
that completes must write the table of an uninterrupted run, byte for byte."""

from __future__ import annotations

import json
import os
import shutil

import pytest
from click.testing import CliRunner

from wingflutter.campaign.runner import run_sweep
from wingflutter.campaign.sweep_def import load_sweep, sweep_from_dict
from wingflutter.cli.main import cli
from wingflutter.core.validate import InputError
from hp_case import SECTION_TOML

SECTION = {"semichord": 1.0, "mass_ratio": 20.0, "radius_of_gyration_squared": 0.24, "elastic_axis": -0.2,
           "cg_offset": 0.1, "frequency_ratio": 0.4, "pitch_frequency": 50.0}
BASE = "\n" + SECTION_TOML + """
[aero]
model = "quasi-steady"
apparent_mass = true
"""
KEYS = ('"section.mass_ratio" = {start = 5.0, stop = 80.0, num = 6}\n',
        '"section.cg_offset" = [-0.1, 0.1, 0.3]\n',
        '"section.frequency_ratio" = {start = 0.2, stop = 1.2, num = 4}\n')
CHUNK = 10  # 72 designs: 8 chunks


def sweep_text(order=(0, 1, 2)) -> str:
    return BASE + "\n[sweep]\n" + "".join(KEYS[i] for i in order)


def definition(**sweep):
    return sweep_from_dict({"section": dict(SECTION), "aero": {"model": "quasi-steady", "apparent_mass": True},
                            "sweep": sweep or {"section.mass_ratio": {"start": 5.0, "stop": 80.0, "num": 6},
                                               "section.cg_offset": [-0.1, 0.1, 0.3]}})


def stop_after(n):
    def hook(index):
        hook.seen += 1
        if hook.seen == n:
            raise KeyboardInterrupt
    hook.seen = 0
    return hook


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """Tables of the uninterrupted run of ``definition()`` (chunk size 4), Parquet and CSV bytes."""
    out = tmp_path_factory.mktemp("reference")
    parquet = run_sweep(definition(), out, chunk_size=4, local=True).table.read_bytes()
    csv = run_sweep(definition(), out, chunk_size=4, local=True, resume=True, fmt="csv").table.read_bytes()
    return {"parquet": parquet, "csv": csv}


def complete(tmp_path, reference):
    out = tmp_path / "out"
    run_sweep(definition(), out, chunk_size=4, local=True)
    assert (out / "results.parquet").read_bytes() == reference["parquet"]
    return out


def resumed(out, reference, fmt="parquet"):
    """Resume the run in ``out``; the summary, after checking its table against the reference."""
    summary = run_sweep(definition(), out, chunk_size=4, local=True, resume=True, fmt=fmt)
    assert summary.table.read_bytes() == reference[fmt]
    return summary


def folder_bytes(out) -> dict:
    """Name and bytes of every file in ``out`` and ``out/chunks``."""
    return {p.name: p.read_bytes() for folder in (out, out / "chunks") for p in folder.iterdir() if p.is_file()}


def chunk(out, k):
    return out / "chunks" / f"chunk-{k:07d}.parquet"


# --- item 1: the digest covers what defines the designs, their order and the columns -------------

def test_digest_changes_with_the_key_order_and_values_only():
    a = definition(**{"section.mass_ratio": [5.0, 10.0], "section.cg_offset": [0.0, 0.1]})
    reordered = definition(**{"section.cg_offset": [0.0, 0.1], "section.mass_ratio": [5.0, 10.0]})
    assert a.digest() != reordered.digest()
    # The same designs, in the same order, written another way (a range for a list, tables reordered).
    same = sweep_from_dict({"aero": {"apparent_mass": True, "model": "quasi-steady"},
                            "section": dict(reversed(list(SECTION.items()))),
                            "sweep": {"section.mass_ratio": {"start": 5.0, "stop": 10.0, "num": 2},
                                      "section": {"cg_offset": [0.0, 0.1]}}})
    assert same.digest() == a.digest()
    assert definition(**{"section.mass_ratio": [5.0, 10.5], "section.cg_offset": [0.0, 0.1]}).digest() != a.digest()
    other_base = sweep_from_dict({"section": {**SECTION, "elastic_axis": -0.3}, "aero": {"model": "quasi-steady",
                                  "apparent_mass": True}, "sweep": {"section.mass_ratio": [5.0, 10.0],
                                                                     "section.cg_offset": [0.0, 0.1]}})
    assert other_base.digest() != a.digest()


@pytest.mark.parametrize("fmt", ["parquet", "csv"])
def test_a_reordered_sweep_table_refuses_resume_and_leaves_the_store_resumable(tmp_path, fmt):
    original, reordered = tmp_path / "SWEEP.toml", tmp_path / "REORDERED.toml"
    original.write_text(sweep_text(), encoding="utf-8")
    reordered.write_text(sweep_text((2, 0, 1)), encoding="utf-8")
    args = ["--local", "--chunk-size", str(CHUNK), "--format", fmt, "--quiet"]
    ref = CliRunner().invoke(cli, ["sweep", str(original), "--out", str(tmp_path / "ref"), *args])
    assert ref.exit_code == 0, ref.output
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        run_sweep(load_sweep(original), out, chunk_size=CHUNK, local=True, on_chunk=stop_after(3))
    before = folder_bytes(out)

    refused = CliRunner().invoke(cli, ["sweep", str(reordered), "--out", str(out), "--resume", *args])
    assert refused.exit_code == 2
    assert refused.stderr.count("\n") == 1 and "another order" in refused.stderr, refused.stderr
    assert refused.stdout == ""
    assert folder_bytes(out) == before and not (out / f"results.{fmt}").exists()

    done = CliRunner().invoke(cli, ["sweep", str(original), "--out", str(out), "--resume", *args])
    assert done.exit_code == 0, done.output
    assert "5 computed, 3 reused" in done.stdout
    assert (out / f"results.{fmt}").read_bytes() == (tmp_path / "ref" / f"results.{fmt}").read_bytes()


def test_a_changed_value_or_chunk_size_is_refused(tmp_path):
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        run_sweep(definition(), out, chunk_size=4, local=True, on_chunk=stop_after(2))
    changed = definition(**{"section.mass_ratio": {"start": 5.0, "stop": 81.0, "num": 6},
                            "section.cg_offset": [-0.1, 0.1, 0.3]})
    with pytest.raises(InputError, match="swept values differ"):
        run_sweep(changed, out, chunk_size=4, local=True, resume=True)
    with pytest.raises(InputError, match="chunk size is 4, this run's 5"):
        run_sweep(definition(), out, chunk_size=5, local=True, resume=True)


# --- item 3: chunk contents are checked against the manifest's records --------------------------

def test_the_manifest_records_every_chunk_range_and_sha256(tmp_path, reference):
    import hashlib

    out = complete(tmp_path, reference)
    manifest = json.loads((out / "sweep.json").read_text(encoding="utf-8"))
    # 18 designs in chunks of 4.
    assert [(c["index"], c["start"], c["stop"]) for c in manifest["chunks"]] == \
        [(0, 0, 4), (1, 4, 8), (2, 8, 12), (3, 12, 16), (4, 16, 18)]
    for c in manifest["chunks"]:
        data = chunk(out, c["index"]).read_bytes()
        assert c["sha256"] == hashlib.sha256(data).hexdigest() and c["size"] == len(data)


def test_flipped_bytes_are_recomputed(tmp_path, reference):
    out = complete(tmp_path, reference)
    path = chunk(out, 2)
    data = bytearray(path.read_bytes())
    middle = len(data) // 2
    data[middle:middle + 64] = bytes(b ^ 0x5A for b in data[middle:middle + 64])
    path.write_bytes(bytes(data))
    assert resumed(out, reference).computed == 1


def test_swapped_chunk_files_are_recomputed(tmp_path, reference):
    out = complete(tmp_path, reference)
    a, b = chunk(out, 0), chunk(out, 3)
    data = a.read_bytes()
    a.write_bytes(b.read_bytes())
    b.write_bytes(data)
    assert resumed(out, reference, fmt="csv").computed == 2


def test_a_chunk_of_another_sweep_is_recomputed(tmp_path, reference):
    out = complete(tmp_path, reference)
    other = definition(**{"section.mass_ratio": {"start": 6.0, "stop": 90.0, "num": 6},
                          "section.cg_offset": [-0.1, 0.1, 0.3]})
    run_sweep(other, tmp_path / "other", chunk_size=4, local=True)
    shutil.copyfile(chunk(tmp_path / "other", 1), chunk(out, 1))
    assert resumed(out, reference).computed == 1


def test_a_chunk_changed_before_assembly_is_recomputed(tmp_path, reference):
    """Bytes flipped after the chunk was written and recorded, before the table reads it (the
    table is written as chunks are recorded: ``on_chunk`` runs in between)."""
    out = tmp_path / "out"

    def flip_chunk_4(index):
        if index == 4:
            path = chunk(out, 4)
            path.write_bytes(path.read_bytes()[::-1])

    summary = run_sweep(definition(), out, chunk_size=4, local=True, on_chunk=flip_chunk_4)
    assert summary.computed == summary.chunks + 1
    assert summary.table.read_bytes() == reference["parquet"]


# --- item 9: truncated, empty, stray and folder chunk files ----------------------------------

@pytest.mark.parametrize("damage", ["truncated", "empty", "deleted"])
def test_a_truncated_empty_or_missing_chunk_is_recomputed(tmp_path, reference, damage):
    out = complete(tmp_path, reference)
    path = chunk(out, 3)
    if damage == "deleted":
        path.unlink()
    else:
        os.truncate(path, path.stat().st_size // 2 if damage == "truncated" else 0)
    assert resumed(out, reference).computed == 1


def test_a_stray_chunk_name_is_ignored(tmp_path, reference):
    out = complete(tmp_path, reference)
    (out / "chunks" / "chunk-abc.parquet").write_bytes(b"junk")
    (out / "chunks" / "chunk-12.parquet").write_bytes(b"junk")
    (out / "chunks" / "chunk-00000001.parquet").write_bytes(b"junk")
    assert resumed(out, reference).computed == 0
    fresh = tmp_path / "fresh" / "chunks"
    fresh.mkdir(parents=True)
    (fresh / "chunk-abc.parquet").write_bytes(b"junk")
    assert run_sweep(definition(), fresh.parent, chunk_size=4, local=True).table.read_bytes() == reference["parquet"]


def test_a_folder_in_place_of_a_chunk_is_one_line(tmp_path, reference):
    out = complete(tmp_path, reference)
    chunk(out, 1).unlink()
    chunk(out, 1).mkdir()
    (tmp_path / "SWEEP.toml").write_text(BASE + "\n[sweep]\n" + KEYS[0] + KEYS[1], encoding="utf-8")
    result = CliRunner().invoke(cli, ["sweep", str(tmp_path / "SWEEP.toml"), "--out", str(out), "--resume", "--local",
                                      "--chunk-size", "4"])
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr.count("\n") == 1 and "is a folder, not a chunk file" in result.stderr, result.stderr
    chunk(out, 1).rmdir()
    assert resumed(out, reference).computed == 1


# --- item 10: temporaries of a killed run are removed by the next ------------------------------

def test_stale_temporaries_of_this_tool_are_removed_and_nothing_else(tmp_path, reference):
    out = complete(tmp_path, reference)
    stale = [out / ".results.parquet.0123456789ab.tmp", out / ".results.csv.ba9876543210.tmp",
             out / ".results.nc.00000000abcd.tmp", out / ".sweep.json.0a0b0c0d0e0f.tmp",
             out / "chunks" / ".chunk-0000002.parquet.fedcba987654.tmp"]
    kept = [out / ".results.parquet.mine.tmp", out / "results.parquet.0123456789ab.tmp", out / "notes.tmp",
            out / ".results.parquet.0123456789ab.tmp.bak", out / "chunks" / ".chunk-2.parquet.fedcba987654.tmp"]
    for path in stale + kept:
        path.write_bytes(b"\0" * 1024)
    resumed(out, reference)
    assert [p for p in stale if p.exists()] == []
    assert all(p.exists() for p in kept)
