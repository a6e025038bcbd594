"""The output folder of a sweep run: its lock, its manifest and its chunk files.

Layout of ``OUT``::

    OUT/.wingflutter-sweep.lock   locked by the running sweep; holds its pid, host and start time
    OUT/sweep.json                the manifest: what the chunks are of, and one record per chunk
    OUT/chunks/chunk-<k>.parquet  chunk k: designs [k c, (k + 1) c) for the chunk size c

What holds (``docs/guarantees.md`` states it for users, with the tests that check it):

* **Lock.** A run holds an exclusive lock on the lock file for its lifetime (:func:`lock_folder`);
  a second run into the same folder is refused with one line naming the holder. It is a POSIX
  record lock (``fcntl.lockf``; ``msvcrt.locking`` on Windows): the operating system drops it when
  the holding process ends, however it ends, and forked worker processes do not inherit it, so a
  killed run never blocks the next one.
* **Atomic files.** Chunk files and the manifest are written to a temporary file beside them and
  moved into place (:func:`wingflutter.io.export.atomic_write_bytes`): each is complete or absent.
* **Records.** A chunk's :class:`ChunkRecord` (design range, SHA-256 and size of its file) enters
  the manifest only after the file is in place, and the manifest is rewritten atomically as chunks
  finish (:class:`Manifest`): a record always describes a complete file.
* **Verification.** A chunk is reused only if its file's bytes have the recorded SHA-256 and size
  and its range is the one its index gives (:func:`verified_records`), and every read for the
  final table checks the bytes again (:meth:`ChunkStore.read_bytes`): flipped bytes, a truncated,
  emptied or swapped file and a chunk of another sweep are recomputed, never used.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import socket
import time
from dataclasses import asdict, dataclass
from datetime import datetime, timezone
from pathlib import Path

from wingflutter.core.validate import InputError
from wingflutter.io.export import atomic_write_bytes, atomic_write_text

try:
    import fcntl
except ImportError:  # Windows
    fcntl = None
    import msvcrt

MANIFEST_NAME = "sweep.json"
LOCK_NAME = ".wingflutter-sweep.lock"
CHUNKS = "chunks"
CHUNK_NAME = re.compile(r"chunk-(\d{7,})\.parquet")
#: The names of chunk files, whose temporaries a run removes (io.tempfiles.remove_temporaries).
CHUNK_TARGETS = CHUNK_NAME.pattern
# The lock covers one byte far beyond the holder's text: a Windows lock is mandatory (a locked
# byte cannot be read), and a refused run must still read who holds the folder.
LOCK_OFFSET = 1 << 20
# A run that finishes deletes the lock file; one that opened it just before retries on the new file.
LOCK_ATTEMPTS = 10
HOLDER_BYTES = 4096
# The manifest is rewritten after a chunk only once FLUSH_SPACING times its last write time has
# passed since that write: its rewrites then take at most 1 / FLUSH_SPACING (5 %) of a run's time
# however many chunks it has (a rewrite costs time in proportion to the records), and a kill loses
# at most that interval's records, whose chunks a resume recomputes.
FLUSH_SPACING = 20.0
HASH_BLOCK = 1 << 20
#: The index column of every table.
DESIGN = "design"

_held: dict[Path, list] = {}


@dataclass(frozen=True, kw_only=True)
class ChunkRecord:
    """What the manifest records of a chunk file.

    Attributes
    ----------
    start, stop : int
        Its designs are ``start <= i < stop``.
    sha256 : str
        SHA-256 of the file's bytes (hex).
    size : int
        The file's size [bytes].
    """

    start: int
    stop: int
    sha256: str
    size: int

    @property
    def designs(self) -> int:
        """Number of designs in the chunk."""
        return self.stop - self.start

    @classmethod
    def parse(cls, item) -> tuple[int, ChunkRecord] | None:
        """``(index, record)`` of one manifest entry, or None when it is malformed."""
        if not isinstance(item, dict):
            return None
        fields = ("index", "start", "stop", "size")
        if not all(type(item.get(k)) is int and item[k] >= 0 for k in fields):
            return None
        sha = item.get("sha256")
        if not (isinstance(sha, str) and re.fullmatch(r"[0-9a-f]{64}", sha)):
            return None
        return item["index"], cls(start=item["start"], stop=item["stop"], sha256=sha, size=item["size"])


class ChunkInvalid(Exception):
    """A chunk file that does not match its record (or has none): it is to be recomputed."""


@dataclass(frozen=True)
class ChunkStore:
    """The chunk files of the run in ``out`` (picklable: worker processes write through it)."""

    out: Path

    @property
    def folder(self) -> Path:
        """Where chunk files live."""
        return Path(self.out) / CHUNKS

    def path(self, index: int) -> Path:
        """File of chunk ``index``."""
        return self.folder / f"chunk-{index:07d}.parquet"

    def entries(self) -> dict[int, Path]:
        """Every entry named like a chunk file, by index (files or not; other names are ignored)."""
        try:
            names = os.listdir(self.folder)
        except (FileNotFoundError, NotADirectoryError):
            return {}
        found = (CHUNK_NAME.fullmatch(name) for name in names)
        indices = ((int(m.group(1)), m.group(0)) for m in found if m)
        # Only the name path() gives: "chunk-00000001.parquet" is a stray, not chunk 1.
        return {k: self.folder / name for k, name in indices if self.path(k).name == name}

    def write(self, index: int, frame) -> ChunkRecord:
        """Write chunk ``index`` (a DataFrame indexed by design) atomically; its record."""
        return self.write_data(index, frame_to_parquet_bytes(frame), (int(frame.index[0]), int(frame.index[-1]) + 1))

    def write_data(self, index: int, data: bytes, designs: tuple[int, int]) -> ChunkRecord:
        """Write the Parquet bytes ``data`` of chunk ``index`` (designs ``[start, stop)``) atomically; its record."""
        atomic_write_bytes(self.path(index), data)
        return ChunkRecord(start=designs[0], stop=designs[1], sha256=hashlib.sha256(data).hexdigest(), size=len(data))

    def read_bytes(self, index: int, record: ChunkRecord | None) -> bytes:
        """The bytes of chunk ``index``, checked against ``record``.

        Raises
        ------
        ChunkInvalid
            No record, an unreadable file, or bytes whose size or SHA-256 differ from the record.
        """
        if record is None:
            raise ChunkInvalid(f"chunk {index} has no record")
        try:
            data = self.path(index).read_bytes()
        except OSError as exc:
            raise ChunkInvalid(f"chunk {index}: {exc.strerror or exc}") from None
        if len(data) != record.size or hashlib.sha256(data).hexdigest() != record.sha256:
            raise ChunkInvalid(f"chunk {index} differs from its record")
        return data

    def matches(self, index: int, record: ChunkRecord) -> bool:
        """True when the file of chunk ``index`` has the size and SHA-256 of ``record`` (read in blocks)."""
        digest = hashlib.sha256()
        size = 0
        try:
            with open(self.path(index), "rb") as fh:
                while block := fh.read(HASH_BLOCK):
                    digest.update(block)
                    size += len(block)
        except OSError:
            return False
        return size == record.size and digest.hexdigest() == record.sha256

    def remove_partial(self) -> None:
        """Delete the temporaries of chunk files whose writing was cut short (a killed worker's)."""
        from wingflutter.io.tempfiles import remove_temporaries

        remove_temporaries(self.folder, CHUNK_TARGETS)


def frame_to_parquet_bytes(frame) -> bytes:
    """Parquet bytes of one chunk table (one row group, encoded by :func:`parquet_options`).

    Without column statistics: a chunk is only ever read whole (the results table has them).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(frame, preserve_index=True)
    buf = pa.BufferOutputStream()
    pq.write_table(table, buf, row_group_size=max(table.num_rows, 1), write_statistics=False,
                   **parquet_options(table.schema.names))
    return buf.getvalue().to_pybytes()


def parquet_options(columns) -> dict:
    """Encodings of the Parquet files of a sweep (chunks and table), by column name.

    The result floats (:data:`~wingflutter.campaign.per_design.FLOAT_COLUMNS`) differ from design
    to design, so a dictionary would only be built to be thrown away: they are stored plain,
    which halves the time to write a chunk (benchmarks/bench_sweep_10m.py). Every other column
    (swept values, statuses and labels) repeats and is dictionary-encoded; the ``design`` index
    counts up by one and is delta-encoded.
    """
    from wingflutter.campaign.per_design import FLOAT_COLUMNS

    return {"use_dictionary": [name for name in columns if name not in FLOAT_COLUMNS and name != DESIGN],
            "column_encoding": {DESIGN: "DELTA_BINARY_PACKED"} if DESIGN in columns else None}


class Manifest:
    """``OUT/sweep.json``: a header (what the chunks are of) and the records of the chunks written.

    Only the run's own process writes it, after each chunk file is in place (:meth:`add`), at most
    as often as :data:`FLUSH_SPACING` allows, and always on :meth:`flush`.
    """

    def __init__(self, path: Path, header: dict, records: dict[int, ChunkRecord] | None = None) -> None:
        self.path = Path(path)
        self.header = dict(header)
        self.records: dict[int, ChunkRecord] = dict(records or {})
        self._dirty = True
        self._next = 0.0

    def add(self, index: int, record: ChunkRecord) -> None:
        """Record chunk ``index`` (its file complete) and rewrite the manifest when due."""
        self.records[index] = record
        self._dirty = True
        if time.monotonic() >= self._next:
            self.flush()

    def flush(self) -> None:
        """Write the manifest now (atomically) if it changed."""
        if not self._dirty:
            return
        t0 = time.monotonic()
        chunks = [{"index": k, **asdict(r)} for k, r in sorted(self.records.items())]
        atomic_write_text(self.path, json.dumps({**self.header, "chunks": chunks}, indent=1, sort_keys=True) + "\n")
        self._dirty = False
        now = time.monotonic()
        self._next = now + FLUSH_SPACING * (now - t0)


class ManifestUnreadable(ValueError):
    """``sweep.json`` exists but is not a manifest."""


def read_manifest(path) -> dict | None:
    """The parsed manifest at ``path``, None when there is none.

    Raises
    ------
    ManifestUnreadable
        The file cannot be read or is not a JSON object.
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError) as exc:
        raise ManifestUnreadable(str(exc)) from None
    try:
        document = json.loads(text)
    except ValueError as exc:
        raise ManifestUnreadable(f"not JSON ({exc})") from None
    if not isinstance(document, dict):
        raise ManifestUnreadable("not a JSON object")
    return document


def records_of(document: dict) -> dict[int, ChunkRecord]:
    """The well-formed chunk records of a manifest (malformed entries are left out: recomputed)."""
    entries = document.get("chunks")
    parsed = (ChunkRecord.parse(item) for item in (entries if isinstance(entries, list) else ()))
    return dict(p for p in parsed if p is not None)


def verified_records(store: ChunkStore, records: dict[int, ChunkRecord], bounds,
                     n_chunks: int) -> dict[int, ChunkRecord]:
    """The records of the chunks that can be reused: file present, range ``bounds(k)``, bytes as recorded.

    Every other chunk (no record, a stray or foreign file, flipped bytes, truncated or emptied,
    swapped with another chunk) is left out, to be computed again.

    Raises
    ------
    InputError
        A folder stands where a chunk file belongs (this tool never deletes a folder).
    """
    valid = {}
    for index, path in sorted(store.entries().items()):
        if path.is_dir():
            raise InputError(f"{path} is a folder, not a chunk file: remove it, then rerun with --resume")
        record = records.get(index)
        if index < n_chunks and record is not None and (record.start, record.stop) == bounds(index) \
                and store.matches(index, record):
            valid[index] = record
    return valid


def recorded_chunks(out) -> int:
    """Number of chunks of ``out``'s manifest whose files are present (what a resume may reuse)."""
    store = ChunkStore(Path(out))
    try:
        document = read_manifest(Path(out) / MANIFEST_NAME)
    except ManifestUnreadable:
        return 0
    present = store.entries()
    return sum(1 for k in records_of(document or {}) if k in present)


@contextlib.contextmanager
def lock_folder(out):
    """Hold the exclusive lock of the output folder ``out`` (created if need be) for the block.

    Re-entrant within one process (the command line holds it around the run and its map). A
    folder created here and left empty (a run refused before writing) is removed again.

    Raises
    ------
    InputError
        Another process holds it; the message names that process (pid, host, start time).
    """
    folder = Path(out)
    created = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    key = folder.resolve()
    if key in _held:
        _held[key][1] += 1
        try:
            yield
        finally:
            _held[key][1] -= 1
        return
    path = folder / LOCK_NAME
    fd = _acquire(path, folder)
    _held[key] = [fd, 1]
    try:
        yield
    finally:
        del _held[key]
        # Deleted while still locked, so a run that opens the name later makes a new file; one that
        # opened this file just before sees it gone after locking, and retries (_acquire).
        with contextlib.suppress(OSError):
            path.unlink()
        _unlock(fd)
        os.close(fd)
        if created:
            with contextlib.suppress(OSError):
                folder.rmdir()  # only if empty


def _acquire(path: Path, folder: Path) -> int:
    for _ in range(LOCK_ATTEMPTS):
        fd = os.open(path, os.O_RDWR | os.O_CREAT | getattr(os, "O_BINARY", 0), 0o666)
        if not _try_lock(fd):
            os.close(fd)
            raise InputError(f"--out {folder} is in use by another sweep ({holder(path)}); wait for it to end "
                             "or choose another --out folder")
        if _same_file(fd, path):
            _write_holder(fd)
            return fd
        _unlock(fd)
        os.close(fd)
    raise InputError(f"--out {folder}: could not lock {path} (it was replaced {LOCK_ATTEMPTS} times)")


def _try_lock(fd: int) -> bool:
    try:
        if fcntl is not None:
            fcntl.lockf(fd, fcntl.LOCK_EX | fcntl.LOCK_NB, 1, LOCK_OFFSET, os.SEEK_SET)
        else:
            os.lseek(fd, LOCK_OFFSET, os.SEEK_SET)
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
    except OSError:
        return False
    return True


def _unlock(fd: int) -> None:
    with contextlib.suppress(OSError):
        if fcntl is not None:
            fcntl.lockf(fd, fcntl.LOCK_UN, 1, LOCK_OFFSET, os.SEEK_SET)
        else:
            os.lseek(fd, LOCK_OFFSET, os.SEEK_SET)
            msvcrt.locking(fd, msvcrt.LK_UNLCK, 1)


def _same_file(fd: int, path: Path) -> bool:
    try:
        named = os.stat(path)
    except FileNotFoundError:
        return False
    mine = os.fstat(fd)
    return (named.st_dev, named.st_ino) == (mine.st_dev, mine.st_ino)


def _write_holder(fd: int) -> None:
    started = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")
    text = json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "started": started}) + "\n"
    os.ftruncate(fd, 0)
    os.lseek(fd, 0, os.SEEK_SET)
    os.write(fd, text.encode("utf-8"))


def holder(path) -> str:
    """Who holds the lock file ``path``, as text (``pid 12 on host h, started ...``)."""
    try:
        with open(path, "rb") as fh:
            info = json.loads(fh.read(HOLDER_BYTES).decode("utf-8"))
        return f"pid {int(info['pid'])} on {info['host']}, started {info['started']}"
    except (OSError, ValueError, KeyError, TypeError):
        return "a process that has not recorded itself yet"
