"""The policy side's own error: the node did not do what was asked in time, or exited. The env,
the evaluation and the demo raise it; openral-eval counts it as a fault of the machinery, never
as a policy failure."""


class NodeError(RuntimeError):
    """The node did not do what was asked in time (or exited)."""
