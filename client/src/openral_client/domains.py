"""DDS domain ids reserved per host, so that concurrent runs (two `openral-eval`s, a Ray
cluster's env actors, a test session) never put two lockstep nodes on one domain.

A reservation is an exclusive flock(2) on DIR/<id>.lock, held by an open file for as long as
the reservation lives. The kernel drops the lock when the holder exits, SIGKILL included, so a
crashed run frees its ids without any clean-up, and a stale file means nothing. flock locks
belong to the open file, so two reservations in one process conflict as well.

DIR is OPENRAL_DOMAIN_DIR, else /tmp/openral-domains (world-writable and sticky, shared by
every user of the host: DDS domains are per host, not per user). Standard library only.

  with domains.reserve() as domain:   # an int-like Reservation; .id is the number
      start_node(..., domain.id, ...)
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
from pathlib import Path

FIRST, LAST = 1, 230  # Cyclone maps domain d to UDP ports 7400 + 250 d + ...: ids above 232 overflow


class NoFreeDomain(RuntimeError):
    """Every domain id in the range is held by a live process on this host."""


def directory() -> Path:
    d = Path(os.environ.get("OPENRAL_DOMAIN_DIR") or "/tmp/openral-domains")
    if not d.is_dir():
        with contextlib.suppress(FileExistsError):
            d.mkdir(parents=True)
            with contextlib.suppress(PermissionError):
                d.chmod(0o1777)
    return d


class Reservation:
    """A domain id held until release() (or the process' exit)."""

    def __init__(self, domain: int, fd: int, path: Path) -> None:
        self.id, self._fd, self.path = domain, fd, path

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)  # the lock goes with the last descriptor of the open file
            self._fd = None

    @property
    def held(self) -> bool:
        return self._fd is not None

    def __int__(self) -> int:
        return self.id

    def __enter__(self) -> Reservation:
        return self

    def __exit__(self, *exc) -> None:
        self.release()

    def __repr__(self) -> str:
        return f"Reservation(domain={self.id}, held={self.held})"


def _try(domain: int, d: Path) -> Reservation | None:
    path = d / f"{domain}.lock"
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
    except PermissionError:
        fd = os.open(path, os.O_RDONLY | os.O_CLOEXEC)  # another user's file: flock needs no write access
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as e:
        os.close(fd)
        if e.errno in (errno.EWOULDBLOCK, errno.EAGAIN):
            return None
        raise
    with contextlib.suppress(OSError):  # for a human looking at DIR: who holds it
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
    return Reservation(domain, fd, path)


def reserve(start: int | None = None, first: int = FIRST, last: int = LAST) -> Reservation:
    """The first free id from `start` (default: OPENRAL_TEST_DOMAIN, else one derived from the
    process id, so concurrent processes rarely contend for the same file), wrapping within
    [first, last]. @raise NoFreeDomain if every id is held."""
    if not FIRST <= first <= last <= LAST:
        raise ValueError(f"domain range [{first}, {last}] is not within [{FIRST}, {LAST}]")
    n = last - first + 1
    if start is None:
        start = int(os.environ.get("OPENRAL_TEST_DOMAIN") or first + os.getpid() % n)
    d = directory()
    for k in range(n):
        got = _try(first + (start - first + k) % n, d)
        if got is not None:
            return got
    raise NoFreeDomain(f"every DDS domain id in [{first}, {last}] is reserved under {d}")
