"""Writing study outputs atomically: a folder appears whole or not at all."""
from contextlib import contextmanager
from pathlib import Path
import json
import os
import shutil
import tempfile


@contextmanager
def atomic_dir(final: Path):
    """Yield a temporary folder beside ``final``; on success it replaces ``final``, on error it is removed."""
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}.", dir=final.parent))
    tmp.chmod(0o755)    # mkdtemp makes it private; a report folder is meant to be read (served) by others
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    if final.exists():
        old = final.with_name(f".{final.name}.old")
        shutil.rmtree(old, ignore_errors=True)
        final.rename(old)
    tmp.rename(final)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def write_json(path: Path, data: dict):
    Path(path).write_text(json.dumps(data, indent=2, default=str) + "\n")


def check_can_create_dir(path, option: str = "--out"):
    """Raise InputError (one line) if folder ``path`` cannot be created or written, BEFORE any work:
    a run must not simulate for minutes and then fail on its output folder. Creates nothing."""
    import os
    from .errors import InputError
    target = Path(path).absolute()
    existing = target
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        what = "is" if existing == target else "is inside"
        raise InputError(option, str(path), f"cannot create the output folder: it {what} {existing}, which is not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(option, str(path), f"cannot create the output folder: {existing} is not writable")


def _file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _replace_atomically(folder: Path, contents: dict):
    tmps = {}
    mode = _file_mode()    # mkstemp makes 0600 files; outputs should be readable like any other
    try:
        for name, text in contents.items():
            fd, tmp = tempfile.mkstemp(prefix=f".{name}.", dir=folder)
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
            os.chmod(tmp, mode)
            tmps[name] = tmp
        for name, tmp in tmps.items():
            os.replace(tmp, folder / name)
    except BaseException:
        for tmp in tmps.values():
            if os.path.exists(tmp):
                os.unlink(tmp)
        raise


def write_files(out: Path, contents: dict) -> dict:
    """OUT/<name> for every rendered file, all or none: a folder this call made is removed again if
    nothing could be written into it. Every text is rendered before the call, so bad input or a failed
    computation never reaches the disk; each file goes to a temporary file beside its target and is
    renamed over it (a whole-folder swap would wipe what else lives in OUT)."""
    out = Path(out)
    created = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    try:
        _replace_atomically(out, contents)
    except BaseException:
        if created and not any(out.iterdir()):
            out.rmdir()
        raise
    return {name: out / name for name in contents}
