"""Writing result files without harming what the user already has.

An output is refused when it is one of the files the command read (``gears x.yaml --csv
x.yaml`` would otherwise replace the transmission with a table), and it is written to a
temporary file in the same folder and renamed over the target only when complete, so an
interrupted run leaves the old file whole.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterable, Iterator
from contextlib import contextmanager, suppress
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import OutputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def _same(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist (yet): compare the resolved names
        return a.resolve() == b.resolve()


def check_outputs(outputs: Iterable[str | Path | None], inputs: Iterable[str | Path]) -> None:
    """Refuse an output path that is an input of the command, or another output."""
    read = [Path(p) for p in inputs if p]
    seen: list[Path] = []
    for out in outputs:
        if not out:
            continue
        target = Path(out)
        for src in read:
            if _same(target, src):
                same = "it" if str(src) == str(out) else f"the same file as {src}"
                raise OutputError(
                    f"refusing to write {out}: this command reads {same}",
                    "give the output another name",
                )
        for other in seen:
            if _same(target, other):
                raise OutputError(
                    f"{out} is named for two outputs", "give each output its own file"
                )
        seen.append(target)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def replacing(path: str | Path) -> Iterator[Path]:
    """A temporary path (same folder, same suffix) to write to; renamed over ``path`` when
    the block completes, removed if it fails."""
    target = Path(path)
    if target.is_dir():
        raise OutputError(f"cannot write {path}: it is a folder", "give a file name")
    try:
        fd, name = tempfile.mkstemp(
            prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent
        )
    except OSError as exc:
        raise OutputError(
            f"cannot write {path}: {exc.strerror or exc}",
            "check that the folder exists and is writable",
        ) from None
    os.close(fd)
    tmp = Path(name)
    try:
        if target.exists():
            shutil.copymode(target, tmp)
        else:
            os.chmod(tmp, 0o666 & ~_umask())
        yield tmp
        os.replace(tmp, target)
    except OSError as exc:
        with suppress(OSError):
            tmp.unlink()
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}", None) from None
    except BaseException:
        with suppress(OSError):
            tmp.unlink()
        raise


def save_figure(fig: Figure, path: str | Path) -> None:
    """Write a matplotlib figure (its format from the suffix) and release it."""
    import matplotlib.pyplot as plt

    fig.savefig(path)
    plt.close(fig)
