"""``sumo_acl/HighwayIntersection-v0``: the intersection MDP on highway-env."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sumo_acl.envs.intersection import Backend, IntersectionEnv, import_backend
from sumo_acl.envs.render import TopDownRenderer
from sumo_acl.scenario import Scenario


class HighwayIntersectionEnv(IntersectionEnv):
    """An ego vehicle crossing a four-way unsignalized junction among 0-6 highway-env vehicles.

    The paper's MDP (RD-ACPPO, section II-B) on highway-env, the simulator the paper trained
    in, with the same observation, actions, reward and outcomes as
    ``sumo_acl/SumoIntersection-v0`` and the same scenario file. The road is the SUMO
    network's junction rebuilt in highway-env: the spec's arms, two lanes per direction, lane
    width and arm length, the junction size and lane connections netconvert chose, and each
    turn one circular arc between SUMO's lane ends (with a straight piece where the turn is
    not symmetric). highway-env runs at ``1 / step_length``
    Hz. Pure Python, with highway-env's hot paths cached (``fast``): about 13x slower per step
    than SUMO (``scripts/bench_env.py``).

    ## Action Space
    ``Discrete(5)``, the paper's order, each held for ``episode.action_period`` (1 s of
    0.1 s highway-env steps by default; the last period is cut short at ``episode.t_max``):

    | Num | Action      | highway-env command                                                 |
    |-----|-------------|---------------------------------------------------------------------|
    | 0   | lane left   | steer to the lane on the left over about 1.5 s; a no-op inside the  |
    |     |             | junction, with no lane there, onto an approach lane that does not   |
    |     |             | lead to the task, below 3.3 m/s, or while a change is under way     |
    | 1   | keep        | nothing: lane and target speed are kept                             |
    | 2   | lane right  | as 0, to the right                                                  |
    | 3   | decelerate  | target speed one rung down ``ego.target_speeds`` (0/4.5/9/13.5 m/s) |
    | 4   | accelerate  | target speed one rung up                                            |

    What the EV can do, and cannot, as on SUMO (``tests/test_fidelity.py`` runs both):

    * It ramps to its target at ``ego.accel`` / ``ego.decel``; the target is capped by its
      lane's speed limit and by the speed from which it can brake, at half ``ego.decel``, to
      the next lane's (lower on turns): no simulation step above its lane's limit (before
      issue 13: 966 of 46,655 over 250 random-policy episodes).
    * A lane change is highway-env's kinematic car steered along a sideways profile of
      constant speed that eases into the new lane; it comes within 0.1 m of the new lane's
      centre in 1.3-1.4 s at 4.5-12 m/s (SUMO: 1.5 s; its sideways offset is at most 0.81 m
      off SUMO's at any step), median 1.3 s (1.0-7.2 s) over 274 changes in random-policy
      episodes; before issue 13 highway-env's lane keeping took a median 1.9 s (0.8-12 s).
      Below 3.3 m/s it is a no-op (a car cannot move sideways at the needed speed).
    * It never yields by itself (highway-env's priority rules do not apply to it), so it can
      collide.

    ## Observation Space
    ``Box(low, high, (10, 6), float32)`` on ``scenarios/paper.toml``, bounded by the network's
    extent and the fastest vehicle (``(8, 6)`` on ``scenarios/fixed.toml``, ``(7, 6)`` with no
    extra row). Row 0 the EV, rows 1-6 the SVs nearest the EV first, zero rows for absent
    vehicles; then, each when on: the clock (the share of the episode left), right of way,
    arrival and lanes rows (:mod:`sumo_acl.envs.observation`). World
    frame (with ``observation.frame = "ego"`` the SV rows'
    x, y, vx, vy are relative to the EV's): origin at the junction centre, x east, y north,
    psi counter-clockwise from east (highway-env's y-down plane is converted); positions of
    vehicle centres.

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
    begun; ``living`` for every step that does not end in a collision or off the road; [ours]
    ``reward.hard_braking`` for each SV the EV makes brake harder than comfortable (0: off).
    With ``hard_braking=True`` (every evaluation), ``info["hard_braking"]``,
    the SVs the EV has made brake harder than comfortable so far in the episode
    (:mod:`sumo_acl.sim.braking`).

    ## Starting State
    As on SUMO, from the same draws of the same seed (so the same scene, vehicle for vehicle):
    the EV on the ``network.ego_arm`` approach (south), heading north, its front bumper
    ``ego.start_distance`` m before the stop line, on a lane that serves its task (drawn among
    ``env.unwrapped.tasks``, the movements its arm has on the network, unless given), at the
    start rung of the speed ladder. Exactly ``n_sv`` SVs (``options["n_sv"]`` in 0..6, or drawn
    from ``traffic.n_sv_min..n_sv_max``) on the other arms' approaches at drawn lanes,
    positions, speeds and legal movements, at least ``traffic.min_spacing`` apart on a lane.
    SVs are highway-env IDM vehicles with the scenario's IDM constants (set on each vehicle,
    exponent 4, no lane changes of their own), desired speed the lane's limit (lower on
    turns, as SUMO's), and they yield by highway-env's ``RegulatedRoad`` rules: left-turn
    paths have lower priority; otherwise the vehicle behind yields. They do not get the SUMO
    backend's braking for an EV blocking their path in the junction. None is added during
    the episode; an SV leaves only at the end of its exit arm.

    ## Episode End
    Terminated on ``"success"`` (the EV's front at its goal, ``ego.goal``: ``ego.goal_margin``
    m before the end of its exit arm, or ``ego.exit_distance`` m along it), ``"collision"``
    (the EV's rectangle overlaps another vehicle's, tested after every simulation step by the
    rule the SUMO backend uses; highway-env's own test,
    which also flagged the overlap it predicted for the next step, is off: before issue 13 it
    ended 77 of 1,000 random-policy episodes without any contact) or ``"offroad"`` (the EV's
    centre off every lane). Truncated on ``"timeout"`` at ``episode.t_max``.
    ``info["outcome"]`` names it on the final step.

    ## Arguments
    ``gymnasium.make("sumo_acl/HighwayIntersection-v0", scenario=None, render_mode=None,
    fast=True)``: ``scenario`` a :class:`~sumo_acl.scenario.Scenario` or a TOML path (default
    ``scenarios/paper.toml``); ``render_mode`` ``"rgb_array"`` (headless top-down frames, as
    the SUMO env's) or ``"human"`` (highway-env's pygame window; needs a display); ``fast``
    our exact caches of highway-env's road hot paths (``sumo_acl.backends.fast_road``:
    the same trajectories bit for bit), or ``False`` for highway-env's own code paths. Any
    number of instances may share a process.

    ## Version History
    * v0: initial version; issue 13 (same id): contacts by the rectangle each step, curve
      speeds and lane-change durations as on SUMO.
    * v0, 2026-12-18 (same id): the committed scenario turns the clock row on (8 x 6).
    """

    def __init__(
        self,
        scenario: Scenario | str | Path | None = None,
        render_mode: str | None = None,
        fast: bool = True,
        hard_braking: bool = False,
    ) -> None:
        self._renderer: TopDownRenderer | None = None
        self._fast = fast
        super().__init__(scenario, render_mode, hard_braking)

    shares_process = True  # highway-env roads are plain objects: any number per process

    def _network_changed(self) -> None:
        self._renderer = None

    def _make_backend(self) -> Backend:
        # highway_env is imported only there, and only now.
        backend = import_backend("sumo_acl.backends.highway", "highway-env", "highway-env>=1.10")
        return backend.HighwayBackend(
            self.scenario,
            self.junction,
            human=self.render_mode == "human",
            fast=self._fast,
            braking=self._measure_braking,
        )

    def render(self) -> np.ndarray | None:
        """An RGB top-down frame in ``rgb_array`` mode; highway-env's window in ``human``."""
        from sumo_acl.backends.highway import HighwayBackend

        backend = self.backend
        assert isinstance(backend, HighwayBackend)
        if self.render_mode == "human":
            backend.show()
            return None
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._renderer = TopDownRenderer(backend.spec.arm_length)
            self._renderer.set_lanes([(s.points, s.width) for s in backend.lane_shapes()])
        return self._renderer.draw(backend.vehicle_boxes())
