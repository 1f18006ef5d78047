"""Another process holding a DDS domain reservation (openral_client.domains) until it is killed:
the second process of the tests that check reservations across processes."""

from __future__ import annotations

import subprocess
import sys

_HOLD = ("import sys; from openral_client import domains; r = domains.reserve({start}); "
         "print(r.id, flush=True); sys.stdin.read()")


def hold_in_another_process(start: int) -> tuple[subprocess.Popen, str]:
    """A child that reserves the first free id from `start` (in the OPENRAL_DOMAIN_DIR it
    inherits) and holds it until killed. @return (the child, the id it printed, as text)."""
    holder = subprocess.Popen([sys.executable, "-c", _HOLD.format(start=start)], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True)
    return holder, holder.stdout.readline().strip()
