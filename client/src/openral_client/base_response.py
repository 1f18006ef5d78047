"""robosuite 1.5's Omron base response, for policies that learnt it.

robosuite's PandaOmron base joints have `frictionloss="250"` against velocity actuators of kv
1000 (forward, side) and 1500 (yaw) (robosuite/models/assets/bases/omron_mobile_base.xml). In
steady state kv (v_cmd - v) equals the friction, so the base runs 0.25 m/s and 0.167 rad/s
slower than commanded, and not at all below that. The node's base servo tracks the commanded
twist, as a real velocity-controlled base does; a policy trained on robosuite pushes past the
dead band and drives faster here. `robosuite_base_twist` applies that dead band to the twist
before it is sent, so the same action gives robosuite's base motion (docs/robosuite-motion.md).
"""

from __future__ import annotations

import numpy as np

# frictionloss / kv of omron_mobile_base.xml: forward [m/s], side [m/s], yaw [rad/s].
ROBOSUITE_DEAD_BAND = (250.0 / 1000.0, 250.0 / 1000.0, 250.0 / 1500.0)


def robosuite_base_twist(twist) -> np.ndarray:
    """The steady-state twist robosuite's base reaches for a commanded (vx, vy, wz): each
    component's magnitude less its dead band, zero inside it, its sign kept."""
    t = np.asarray(twist, dtype=np.float64)
    return np.sign(t) * np.maximum(np.abs(t) - np.asarray(ROBOSUITE_DEAD_BAND), 0.0)


def apply_to_action(action: np.ndarray, start: int, scale) -> np.ndarray:
    """The 12-D action with its base slots (`start`.. `start+2`, packed as twist * scale)
    replaced by those of robosuite's base response. Returns a new array."""
    out = np.array(action, dtype=np.float64)
    s = np.asarray(scale, dtype=np.float64)
    out[start:start + 3] = robosuite_base_twist(out[start:start + 3] / s) * s
    return out
