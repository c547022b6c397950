"""Cart-pole (dm_control suite) as a position-only POMDP with the mirror symmetry Z2."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")   # headless machines: dm_control picks GL at import

from symrl.registry import register_task  # noqa: E402
from symrl.tasks.cartpole.config import CartpoleConfig  # noqa: E402
from symrl.tasks.cartpole.task import CartpoleTask, make_task  # noqa: E402

register_task("cartpole", CartpoleConfig, make_task,
              doc="dm_control cart-pole balance / swing-up observing positions only (cart x, "
                  "cos θ, sin θ); mirror symmetry Z2.")

__all__ = ["CartpoleConfig", "CartpoleTask", "make_task"]
