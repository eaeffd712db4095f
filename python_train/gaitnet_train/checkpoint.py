"""Checkpoints that survive a kill: written to a temporary file in the same
folder, flushed to disk, then renamed over the previous one (an atomic
replace on POSIX), so ``kill -9`` at any moment leaves either the old or the
new checkpoint, never a torn one."""
import os
import tempfile
from pathlib import Path

import torch


def save_atomic(obj, path):
    """``torch.save(obj)`` to ``path`` atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            torch.save(obj, f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


class CheckpointError(RuntimeError):
    """A checkpoint file that cannot be read back (truncated, corrupt, missing)."""


def load(path):
    """A checkpoint written by ``save_atomic``; a file that cannot be read
    (truncated by a copy, damaged on disk) raises ``CheckpointError`` naming it."""
    path = Path(path)
    try:
        return torch.load(path, map_location="cpu", weights_only=False)
    except FileNotFoundError as e:
        raise CheckpointError(f"{path}: no such checkpoint") from e
    except Exception as e:  # torch raises RuntimeError, EOFError, UnpicklingError or zipfile errors by where the file breaks.
        size = path.stat().st_size if path.exists() else 0
        raise CheckpointError(
            f"{path}: cannot read the checkpoint ({size} bytes: {type(e).__name__}: {e}); it is truncated or corrupt. "
            "The trainer replaces checkpoints atomically, so a file damaged after writing is the likely cause: "
            "restore it from a copy, or start the stage again without --resume"
        ) from e
