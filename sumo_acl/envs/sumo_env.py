"""``sumo_acl/SumoIntersection-v0``: the intersection MDP on SUMO through libsumo."""

from __future__ import annotations

from pathlib import Path
from typing import Any, SupportsFloat

import numpy as np

from sumo_acl.envs.intersection import Backend, IntersectionEnv, import_backend
from sumo_acl.envs.render import TopDownRenderer
from sumo_acl.scenario import Scenario


class SumoIntersectionEnv(IntersectionEnv):
    """An ego vehicle crossing a four-way unsignalized junction among 0-6 SUMO vehicles.

    The paper's MDP (RD-ACPPO, section II-B) on SUMO. The junction network, traffic, reward
    and timing come from a scenario file (default ``scenarios/paper.toml``). One libsumo
    simulation per process: for parallel envs use subprocess vector envs.

    ## Action Space
    ``Discrete(5)``, the paper's order, each held for ``episode.action_period`` (1 s of
    0.1 s SUMO steps by default; the last period is cut short at ``episode.t_max``):

    | Num | Action      | SUMO command                                                        |
    |-----|-------------|---------------------------------------------------------------------|
    | 0   | lane left   | ``changeLane`` one lane left, a 1.5 s sideways manoeuvre; a no-op   |
    |     |             | inside the junction, with no lane there, onto an approach lane that |
    |     |             | does not lead to the task, below 3.3 m/s, or while a change is on   |
    | 1   | keep        | nothing: lane and target speed are kept                             |
    | 2   | lane right  | as 0, to the right                                                  |
    | 3   | decelerate  | target speed one rung down ``ego.target_speeds`` (0/4.5/9/13.5 m/s) |
    | 4   | accelerate  | target speed one rung up                                            |

    What the EV can do, and cannot (measured with ``scripts/studies/fidelity_audit.py physics`` over
    250 random-policy episodes, and pinned by ``tests/test_fidelity.py``):

    * It ramps to its target at ``ego.accel`` / ``ego.decel`` (SUMO speed mode 6). The target
      is capped by the speed limit of its lane and by the speed from which it can still brake,
      at half ``ego.decel``, to the next lane's limit, which is lower on turns (cross4: 6.62
      m/s right, 9.55 m/s left): no simulation step above its lane's limit (before issue 13:
      1,016 of 46,055, the right turn taken at 13.5 m/s).
    * A lane change moves it sideways at a constant 2.33 m/s for
      :data:`~sumo_acl.sim.physics.LANE_CHANGE_DURATION_S` = 1.5 s (at most 0.24 m per
      0.1 s step; before: a 3.5 m jump in one step, also from standstill). Below 3.3 m/s
      (2.33 m/s at a 45-degree heading) it cannot make that sideways speed, and the request is
      a no-op. ``info["lane_changed"]`` (and its penalty) is True only when SUMO began the
      change; one begun near the stop line is finished inside the junction. SUMO makes no
      lane change of its own (lane change mode 0).
    * It neither yields nor brakes for vehicles ahead (safe-speed and right-of-way checks
      off): the policy alone decides, and it can collide.

    ## Observation Space
    ``Box(low, high, (10, 6), float32)`` on ``scenarios/paper.toml``, bounded by the network's
    extent and the fastest vehicle (``(8, 6)`` on ``scenarios/fixed.toml``, ``(7, 6)`` with no
    extra row). Row 0 the EV, rows 1-6 the SVs nearest the EV first, zero rows for absent
    vehicles; then, each when on: the clock (the share of the episode left), right of way,
    arrival and lanes rows (:mod:`sumo_acl.envs.observation`). World
    frame (with ``observation.frame = "ego"`` the SV rows'
    x, y, vx, vy are relative to the EV's): origin at the junction centre, x east, y north,
    psi counter-clockwise from east; positions of vehicle centres (SUMO's front-bumper positions
    and clockwise-from-north angles are converted).

    | Col | Observation | Unit / scale                          |
    |-----|-------------|---------------------------------------|
    | 0   | x           | m / ``observation.position_scale``    |
    | 1   | y           | m / ``observation.position_scale``    |
    | 2   | vx          | m/s / ``observation.velocity_scale``  |
    | 3   | vy          | m/s / ``observation.velocity_scale``  |
    | 4   | sin psi     | -                                     |
    | 5   | cos psi     | -                                     |

    ## Rewards
    r = r_S + r_C + r_TO + r_OfR + r_LC + r_l (paper Eq. 8-9), each term in
    ``info["reward_terms"]`` every step: success ``alpha1 f(t_c) N_sv^2 + alpha2`` with
    f(t_c) = 1 - t_c/t_max by default (``reward.efficiency``); collision
    ``alpha3 v_EV N_sv^2 + alpha4``; constants for time-out, off-road and each lane change
    begun; ``living`` for every step that does not end in a collision; [ours]
    ``reward.hard_braking`` for each SV the EV makes brake harder than comfortable (0: off).
    With ``hard_braking=True`` (every evaluation), ``info["hard_braking"]``,
    the SVs the EV has made brake harder than comfortable so far in the episode
    (:mod:`sumo_acl.sim.braking`).

    ## Starting State
    The EV on the ``network.ego_arm`` approach (south), heading north, its front bumper
    ``ego.start_distance`` m before the stop line, on a lane that serves its task (left,
    straight or right: ``options["task"]`` or drawn among ``env.unwrapped.tasks``, the
    movements the EV's arm has on the loaded network; a T junction's stem has no straight),
    at the start rung of the speed ladder.
    Exactly ``n_sv`` SVs (``options["n_sv"]`` in 0..6, or drawn from
    ``traffic.n_sv_min..n_sv_max``) on the other arms' approaches at drawn lanes, positions,
    speeds and legal movements, at least ``traffic.min_spacing`` apart on a lane; a placement
    SUMO refuses to insert is drawn again, never dropped (drawn speeds are capped so that it
    accepts them: measured, no reset of 1,000 at N_sv = 6 needed a second round). All draws
    come from the reset seed; SUMO itself draws nothing (no driver imperfection, no speed
    deviation).

    What the SVs do: SUMO's IDM car-following and junction right-of-way model (they yield to
    vehicles with priority, and on the major road drive through); they keep the lane they
    were placed on (it serves their movement), as on highway-env. That model lets a vehicle
    with right of way drive on into a car that cut in front of it; so while the EV is inside
    the junction, an SV whose path the EV covers, or will cover within the next second at its
    speed and heading, brakes (up to its emergency deceleration) to stop 1 m short of it, or
    keeps behind it where the EV drives along its path. Measured by paired runs (each of 300
    seeds at N_sv = 6 with the EV always accelerating, and again with it stopping before the
    junction; ``scripts/studies/fidelity_audit.py reaction``): of the collisions, those where the
    hit SV drove on at its speed without the EV though it could have stopped were 1 of 52 (2%;
    before: 31 of 81, 38%). SVs do not react to an EV that is still on its approach.

    ## Episode End
    Terminated on ``"success"`` (the EV at its goal, ``ego.goal``: ``ego.goal_margin`` m
    before the end of its exit arm, or ``ego.exit_distance`` m along it; the final observation
    shows it there) or ``"collision"``: the EV's rectangle (``ego.length``
    x ``ego.width`` about its centre, at its heading) overlaps another vehicle's, inside the
    junction included. The backend tests this after every 0.1 s SUMO step from SUMO's positions
    and angles, the same rule as on highway-env (SUMO's own check, with its smaller
    passenger-car outline, is off). Measured with an independent rectangle recorder
    (``scripts/studies/fidelity_audit.py contacts``, 1,000 random-policy episodes at N_sv =
    0..6): every contact reported in the step it happened (before issue 13: of 147 contacts, 8
    missed and 22 reported 1-18 steps late, and 1 collision reported without contact). Truncated on
    ``"timeout"`` at ``episode.t_max``. ``info["outcome"]`` names it on the final step.
    ``"offroad"`` cannot happen on SUMO: vehicles are always on a lane. With ``ssm=True`` the
    final step's info also has ``info["ssm"]``, a
    :class:`~sumo_acl.backends.sumo.SafetyMeasures` (the EV's minimum time-to-collision and
    post-encroachment time over the episode, NaN where SUMO measured none).

    ## Arguments
    ``gymnasium.make("sumo_acl/SumoIntersection-v0", scenario=None, render_mode=None,
    ssm=False)``: ``scenario`` a :class:`~sumo_acl.scenario.Scenario` or a TOML path (default
    ``scenarios/paper.toml``); ``render_mode`` ``"rgb_array"`` (headless top-down frames) or
    ``"human"`` (sumo-gui; needs a display); ``ssm`` gives the EV SUMO's SSM device (surrogate
    safety measures for evaluation; it does not change the simulation, but costs time per step).

    ## Version History
    * v0: initial version; issue 13 (same id): contacts by the rectangle each step, SVs that
      brake for the EV in the junction, curve speeds and lane-change durations.
    * v0, 2026-12-18 (same id): the committed scenario turns the clock row on (8 x 6).
    """

    def __init__(
        self,
        scenario: Scenario | str | Path | None = None,
        render_mode: str | None = None,
        ssm: bool = False,
        hard_braking: bool = False,
    ) -> None:
        self._renderer: TopDownRenderer | None = None
        self._ssm = ssm
        super().__init__(scenario, render_mode, hard_braking)

    def _network_changed(self) -> None:
        self._renderer = None

    def _make_backend(self) -> Backend:
        # libsumo is imported only there, and only now.
        backend = import_backend("sumo_acl.backends.sumo", "libsumo", "libsumo~=1.28.0")
        return backend.SumoBackend(
            self.scenario,
            self.junction,
            gui=self.render_mode == "human",
            ssm=self._ssm,
            braking=self._measure_braking,
        )

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Apply one action for the action period; ``info["ssm"]`` at the end with ``ssm``."""
        obs, reward, terminated, truncated, info = super().step(action)
        if self._ssm and (terminated or truncated):
            from sumo_acl.backends.sumo import SumoBackend

            backend = self.backend
            assert isinstance(backend, SumoBackend)
            info["ssm"] = backend.safety_measures()
        return obs, reward, terminated, truncated, info

    def render(self) -> np.ndarray | None:
        """An RGB top-down frame in ``rgb_array`` mode; sumo-gui draws itself in ``human``."""
        if self.render_mode != "rgb_array":
            return None
        from sumo_acl.backends.sumo import SumoBackend

        backend = self.backend
        assert isinstance(backend, SumoBackend)
        if self._renderer is None:
            self._renderer = TopDownRenderer(backend.spec.arm_length)
            self._renderer.set_lanes([(s.points, s.width) for s in backend.lane_shapes()])
        return self._renderer.draw(backend.vehicle_boxes())
