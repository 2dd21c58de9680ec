"""No-op lane changes masked out of the actor's choice, read from the observation's lanes row.

With ``[ppo] mask_actions`` the observation's last row says whether a lane change left (column
0) or right (column 1) would start now (:func:`sumo_acl.envs.observation.lanes_row`); where it
would not, that action's logit gets :data:`MASKED_LOGIT`, so that its probability is 0 to float
precision, in sampling, in the update (no gradient reaches it) and in greedy evaluation.
"""

from __future__ import annotations

import numpy as np

#: Added to a no-op lane change's logit: exp of it underflows to exactly 0 in float32.
MASKED_LOGIT = -1.0e9
#: The actions the lanes row's columns 0 and 1 stand for: lane change left, lane change right.
LANE_ACTIONS = (0, 2)


def lane_mask(flat_obs: np.ndarray, lanes_at: int, n_actions: int) -> np.ndarray:
    """Logit offsets (batch, n_actions): :data:`MASKED_LOGIT` at impossible lane changes.

    ``flat_obs`` is a batch of flattened observations, ``lanes_at`` the flat index of the lanes
    row's first column.
    """
    offsets = np.zeros((len(flat_obs), n_actions), dtype=flat_obs.dtype)
    for column, action in enumerate(LANE_ACTIONS):
        offsets[:, action] = np.where(flat_obs[:, lanes_at + column] > 0.5, 0.0, MASKED_LOGIT)
    return offsets
