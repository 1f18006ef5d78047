"""Where one lockstep env step goes beyond the physics, as `openral-eval` runs it: the built-in
scripted pick on `OpenRalEnv` (20 Hz MuJoCo node, no cameras), episode after episode. Three views
of the same steps:

  phases     each step split at the node's own stamps in the status of the tick that applied it
             (TickPhases: CLOCK_MONOTONIC, the same clock as this process' on one host) and at the
             link's arrival stamp of that status; medians and means [us] (the means add up to
             the step's).
  datagrams  UDP datagrams sent on this host per step (/proc/net/snmp, Udp OutDatagrams): the
             policy's chunks and the node's state, one datagram a sample on loopback. The count is
             host-wide: run it on a quiet host.
  threads    CPU per step of every thread of this process and of the node [us], by thread name
             (/proc/<pid>/task/<tid>/schedstat: nanoseconds on CPU, not 10 ms ticks).

  .venv/bin/python bench/step_phases.py [--steps 1000] [--warmup 200] [--json out/step_phases.json]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
os.environ["CYCLONEDDS_URI"] = (REPO / "config" / "cyclonedds-loopback.xml").as_uri()

from e2e_breakdown import PHASES  # noqa: E402  (TickPhases, in LinkStatus.phases order)
from node_latency import thread_cpu_ns  # noqa: E402

# (part, from, to): "call" is env.step's call, "status" the status' arrival, "return" its return.
PARTS = (
    ("the policy's send until the node's reader has the whole trace", "call", "input_queued_ns"),
    ("the tick's wake-up", "input_queued_ns", "tick_start_ns"),
    ("the tick before the physics (accumulator, pack)", "tick_start_ns", "step_start_ns"),
    ("the physics (backend step)", "step_start_ns", "step_end_ns"),
    ("snapshot, counters, hand-off to the publisher", "step_end_ns", "record_queued_ns"),
    ("the publisher thread's wake-up", "record_queued_ns", "joint_states_write_ns"),
    ("the joint_states write", "joint_states_write_ns", "joint_states_written_ns"),
    ("poses and status written, until the link has the status", "joint_states_written_ns", "status"),
    ("from then until env.step returns (wake-up, observation, info)", "status", "return"),
)


def parts_us(row: dict) -> dict:
    """One step's row (PARTS' stamps [ns]) as its parts [us]."""
    return {name: (row[b] - row[a]) / 1e3 for name, a, b in PARTS}


def breakdown(rows: list[dict]) -> dict:
    """Median and mean [us] of each part over the rows, and of the whole step (call to return):
    the means add up to the whole step's, the medians need not."""
    per = [parts_us(r) for r in rows]
    whole = [(r["return"] - r["call"]) / 1e3 for r in rows]
    return {"n": len(rows),
            "parts_median_us": {name: statistics.median(p[name] for p in per) for name, _, _ in PARTS},
            "parts_mean_us": {name: statistics.fmean(p[name] for p in per) for name, _, _ in PARTS},
            "step_median_us": statistics.median(whole), "step_mean_us": statistics.fmean(whole)}


def udp_out_datagrams(snmp: str) -> int:
    """Udp OutDatagrams of a /proc/net/snmp text."""
    udp = [line.split() for line in snmp.splitlines() if line.startswith("Udp:")]
    return int(udp[1][udp[0].index("OutDatagrams")])


def per_step_by_name(before: dict, after: dict, steps: int) -> dict[str, float]:
    """CPU [us] per step of each thread name (threads of one name summed) between two
    thread_cpu_ns readings; a thread that started in between counts from zero."""
    out: dict[str, float] = {}
    for key, ns in after.items():
        out[key[1]] = out.get(key[1], 0.0) + (ns - before.get(key, 0)) / 1e3 / steps
    return dict(sorted(out.items(), key=lambda kv: -kv[1]))


def run(steps: int, warmup: int, build: Path | None) -> dict:
    from openral_client import process

    process.use_loopback_dds()
    from openral_client.env import OpenRalEnv
    from openral_client.eval import load_policy, policy_calls

    act, begin, _ = policy_calls(load_policy("openral_client.policies:ScriptedPick"))
    kw = {"build_dir": build} if build else {}
    rows: list[dict] = []
    with OpenRalEnv(cameras=(), task="pick_kettle", **kw) as env:
        node = env._proc.pid
        seed, obs, taken = 0, None, -warmup
        cpu0 = snmp0 = t0 = None
        while taken < steps:
            if obs is None:
                begin(seed)
                obs, _ = env.reset(seed=seed)
                seed += 1
            if taken == 0:
                cpu0 = {"policy": thread_cpu_ns(os.getpid()), "node": thread_cpu_ns(node)}
                snmp0, t0 = udp_out_datagrams(Path("/proc/net/snmp").read_text()), time.monotonic()
            a = act(obs)
            call = time.monotonic_ns()
            obs, _, terminated, truncated, _ = env.step(a)
            ret = time.monotonic_ns()
            status = env.link.status
            if taken >= 0 and status.last_applied_trace_id == env._trace:
                rows.append({"call": call, **dict(zip(PHASES, (int(p) for p in status.phases))),
                             "status": int(status.arrival_ns), "return": ret})
            taken += 1
            if terminated or truncated:
                obs = None
        wall = time.monotonic() - t0
        datagrams = udp_out_datagrams(Path("/proc/net/snmp").read_text()) - snmp0
        cpu = {"policy": per_step_by_name(cpu0["policy"], thread_cpu_ns(os.getpid()), steps),
               "node": per_step_by_name(cpu0["node"], thread_cpu_ns(node), steps)}
    return {"steps": steps, "episodes": seed, "steps_per_s": steps / wall, "load_avg": os.getloadavg()[0],
            **breakdown(rows), "datagrams_per_step": datagrams / steps, "thread_cpu_us_per_step": cpu,
            "cpu_us_per_step": {k: sum(v.values()) for k, v in cpu.items()}}


def print_report(r: dict, argv: list[str]) -> None:
    print(f"one lockstep env step of the scripted pick, {r['steps']} steps ({r['episodes']} episodes), "
          f"{r['steps_per_s']:.0f} steps/s, load {r['load_avg']:.1f}")
    print("| part | median us | mean us |\n|---|---|---|")
    for name, us in r["parts_median_us"].items():
        print(f"| {name} | {us:.0f} | {r['parts_mean_us'][name]:.0f} |")
    print(f"| the whole step | {r['step_median_us']:.0f} | {r['step_mean_us']:.0f} |")
    print(f"UDP datagrams sent on this host per step: {r['datagrams_per_step']:.2f}")
    for side, threads in r["thread_cpu_us_per_step"].items():
        shown = ", ".join(f"{name} {us:.0f}" for name, us in threads.items() if us >= 0.5)
        print(f"CPU per step [us], {side} ({r['cpu_us_per_step'][side]:.0f} in all): {shown}")
    print("reproduce: .venv/bin/python bench/step_phases.py " + " ".join(argv))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=1000)
    p.add_argument("--warmup", type=int, default=200)
    p.add_argument("--build", type=Path, default=None, help="build dir (default: OPENRAL_BUILD_DIR or build/)")
    p.add_argument("--json", type=Path, default=None)
    args = p.parse_args()
    r = run(args.steps, args.warmup, args.build)
    print_report(r, sys.argv[1:])
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(r, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
