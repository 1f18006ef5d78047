#!/usr/bin/env python3
"""A policy-side client on loopback sees the installed node's joint_states (scripts/test_package.sh).

Usage: .venv/bin/python tests/package/check_joint_states.py DOMAIN NAMESPACE [TIMEOUT_S]
CYCLONEDDS_URI must name the loopback-only config (openral_client.client refuses to start without).
Prints one line: the samples seen, the first stamp and the joint names; exit 1 on a timeout.
"""

from __future__ import annotations

import sys
import time

from openral_client.client import HalClient  # noqa: E402


def main() -> int:
    domain, namespace = int(sys.argv[1]), sys.argv[2]
    timeout = float(sys.argv[3]) if len(sys.argv) > 3 else 20.0
    client = HalClient(domain, namespace=namespace)
    try:
        start = time.monotonic()
        js = client.wait_sample("joint_states", lambda s: len(s.name) == 11, timeout)
        first_s = time.monotonic() - start
        # A few more ticks: the stream goes on, not one stray sample.
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            client.poll()
            time.sleep(0.05)
        n = len(client.received["joint_states"].samples)
        status = client.latest_status()
        tick = status.tick if status is not None else -1
        print(f"joint_states on {namespace}: {n} samples in ~1 s after the first ({first_s:.2f} s to it), "
              f"{len(js.name)} joints [{js.name[0]} .. {js.name[-1]}], status tick {tick}")
        return 0 if n >= 2 else 1
    except TimeoutError as e:
        print(f"FAIL: {e}", file=sys.stderr)
        return 1
    finally:
        client.close()


if __name__ == "__main__":
    sys.exit(main())
