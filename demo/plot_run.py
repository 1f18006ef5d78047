"""PNG plot of a demo run: end-effector xyz, gripper opening, base pose and object height
against time, with the phase boundaries marked."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot(run, path: Path) -> None:
    t = [k.t for k in run.ticks]
    fig, axes = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    ax = axes[0]
    for i, label in enumerate("xyz"):
        ax.plot(t, [k.ee[i] for k in run.ticks], label=f"ee {label}")
    ax.set_ylabel("end effector [m]")
    ax.legend(loc="lower right", ncol=3, fontsize=8)
    axes[1].plot(t, [k.gripper * 1000 for k in run.ticks], color="tab:purple")
    axes[1].set_ylabel("gripper opening [mm]")
    ax = axes[2]
    ax.plot(t, [k.base[0] for k in run.ticks], label="base x [m]")
    ax.plot(t, [k.base[1] for k in run.ticks], label="base y [m]")
    ax.plot(t, [k.base[2] for k in run.ticks], label="base yaw [rad]")
    ax.set_ylabel("base pose")
    ax.legend(loc="lower right", ncol=3, fontsize=8)
    axes[3].plot(t, [k.object_z for k in run.ticks], color="tab:red")
    axes[3].set_ylabel("object height [m]")
    axes[3].set_xlabel("sim time [s]")
    for ax in axes:
        for ts, _name in run.phases:
            ax.axvline(ts, color="grey", linestyle="--", linewidth=0.8)
        ax.grid(alpha=0.3)
    for ts, name in run.phases:
        axes[0].annotate(name, (ts, 1.0), xycoords=("data", "axes fraction"), rotation=90, va="top", fontsize=8)
    fig.suptitle(f"panda_mobile pick demo over DDS ({run.backend} backend)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
