"""The scenario: every setting of a run, as nested frozen dataclasses.

Defaults here are the paper's settings where it gives them and our documented choices where it
does not; ``scenarios/paper.toml`` spells every one out with the reason. Ranges are checked when
a scenario file is loaded (:func:`sumo_acl.scenario.load_scenario`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from sumo_acl.typedconfig import ConfigError, setting

#: Rows of the observation after the EV's: the paper's maximum number of SVs.
MAX_SV = 6
#: The largest size of a reward constant (the search's widest is 291): far larger ones overflow a
#: return to inf (alpha3 * v * N_sv^2 is up to 1440 times the constant).
MAX_REWARD = 1000.0
#: Episodes of a curriculum window or copy period at most: more than any run trains.
MAX_EPISODES = 10_000_000

Efficiency = Literal["remaining", "elapsed"]
Activation = Literal["tanh", "relu"]
Frame = Literal["world", "ego", "approach"]
TrafficMode = Literal["fixed", "steady"]
ExpReading = Literal["literal", "log"]
MemberDraw = Literal["uniform", "failures", "collisions"]
RewardScaling = Literal["none", "returns"]


def _ordered(name: str, pair: tuple[float, float]) -> None:
    if pair[0] > pair[1]:
        raise ConfigError(f"{name} = {list(pair)}: the first value must not exceed the second")


@dataclass(frozen=True)
class NetworkSettings:
    """Which generated junction network to drive on."""

    dir: str = "../networks/cross4"
    """Network folder (made by ``sumo-acl network generate``), relative to the scenario file."""
    ego_arm: str = "S"
    """Arm the EV starts on."""


@dataclass(frozen=True)
class IdmSettings:
    """SUMO IDM car-following parameters of the surrounding vehicles.

    The IDM exponent stays at SUMO's (and the IDM's standard) 4: SUMO offers no way to set it
    at run time, only in the network's vType definition.
    """

    accel: float = setting(2.6, gt=0.0, le=10.0)
    """Maximum acceleration, m/s^2."""
    decel: float = setting(4.5, gt=0.0, le=10.0)
    """Comfortable deceleration, m/s^2."""
    emergency_decel: float = setting(9.0, gt=0.0, le=15.0)
    """Physical maximum deceleration, m/s^2."""
    tau: float = setting(1.0, gt=0.0, le=5.0)
    """Desired time headway, s."""
    min_gap: float = setting(2.0, ge=0.0, le=10.0)
    """Standstill gap to the leader, m."""

    def __post_init__(self) -> None:
        if self.emergency_decel < self.decel:
            raise ConfigError(
                f"emergency_decel = {self.emergency_decel}: must be >= decel ({self.decel})"
            )


@dataclass(frozen=True)
class TrafficSettings:
    """The surrounding vehicles (SVs)."""

    n_sv_min: int = setting(0, ge=0, le=MAX_SV)
    """Fewest SVs drawn when a reset does not name ``n_sv``."""
    n_sv_max: int = setting(MAX_SV, ge=0, le=MAX_SV)
    """Most SVs drawn when a reset does not name ``n_sv``."""
    spawn_distance: tuple[float, float] = setting((5.0, 60.0), ge=0.0)
    """Range of an SV's start, m of its front bumper before the stop line (a start beyond an
    approach begins at its far end; a range wholly beyond one is refused)."""
    spawn_speed: tuple[float, float] = setting((4.0, 10.0), ge=0.0, le=40.0)
    """Range of an SV's start speed, m/s."""
    min_spacing: float = setting(12.0, ge=0.0, le=100.0)
    """Least distance between two vehicles started on the same lane, m."""
    length: float = setting(5.0, gt=0.0, le=20.0)
    """SV length, m."""
    width: float = setting(2.0, gt=0.0, le=4.0)
    """SV width, m."""
    mode: TrafficMode = "fixed"
    """"fixed": the N_sv SVs are placed at reset and none follows; "steady": an SV that leaves
    the scene is replaced by a new one entering at the far end of a drawn approach arm, so
    that N_sv SVs are present for the whole episode."""
    idm: IdmSettings = IdmSettings()
    """Car-following model."""

    def __post_init__(self) -> None:
        if self.n_sv_min > self.n_sv_max:
            raise ConfigError(
                f"n_sv_min = {self.n_sv_min}: must not exceed n_sv_max ({self.n_sv_max})"
            )
        _ordered("spawn_distance", self.spawn_distance)
        _ordered("spawn_speed", self.spawn_speed)


@dataclass(frozen=True)
class EgoSettings:
    """The ego vehicle (EV) and how the five actions drive it."""

    start_distance: tuple[float, float] = setting((30.0, 60.0), ge=0.0)
    """Range of the EV's start, m of its front bumper before the stop line (as
    ``traffic.spawn_distance``: clamped to the approach, refused wholly beyond it)."""
    target_speeds: tuple[float, ...] = setting((0.0, 4.5, 9.0, 13.5), ge=0.0, le=40.0)
    """Speed ladder, m/s: accelerate/decelerate move the target one rung up/down."""
    start_speed_index: int = setting(2, ge=0)
    """Rung of ``target_speeds`` the EV starts at (and at which speed)."""
    accel: float = setting(3.0, gt=0.0, le=10.0)
    """Acceleration towards a higher target speed, m/s^2."""
    decel: float = setting(8.0, gt=0.0, le=15.0)
    """Deceleration towards a lower target speed, m/s^2."""
    length: float = setting(5.0, gt=0.0, le=20.0)
    """EV length, m."""
    width: float = setting(2.0, gt=0.0, le=4.0)
    """EV width, m."""
    goal: Literal["exit_end", "exit_road"] = "exit_end"
    """Where the EV arrives: ``goal_margin`` m before the end of its exit arm ("exit_end"), or
    ``exit_distance`` m along its exit arm past the junction ("exit_road", highway-env's
    ``has_arrived``)."""
    goal_margin: float = setting(5.0, ge=0.0, le=50.0)
    """"exit_end": the EV has arrived this many m before the end of its exit arm."""
    exit_distance: float = setting(25.0, gt=0.0, le=500.0)
    """"exit_road": the EV has arrived when its front is this many m along its exit arm."""

    def __post_init__(self) -> None:
        _ordered("start_distance", self.start_distance)
        if len(self.target_speeds) < 2:
            raise ConfigError("target_speeds: give at least two speeds")
        if list(self.target_speeds) != sorted(set(self.target_speeds)):
            raise ConfigError(f"target_speeds = {list(self.target_speeds)}: must increase")
        if self.start_speed_index >= len(self.target_speeds):
            raise ConfigError(
                f"start_speed_index = {self.start_speed_index}: must be < "
                f"{len(self.target_speeds)} (the number of target speeds)"
            )

    def goal_position(self, exit_length: float) -> float:
        """Where on an exit arm of ``exit_length`` m the EV's front arrives, m from its start."""
        if self.goal == "exit_road":
            position = self.exit_distance
        else:
            position = exit_length - self.goal_margin
        if not 0.0 < position <= exit_length:
            raise ConfigError(
                f"ego.{'exit_distance' if self.goal == 'exit_road' else 'goal_margin'}: the goal "
                f"falls at {position:g} m of an exit arm {exit_length:g} m long; it must lie on "
                "the arm"
            )
        return position


@dataclass(frozen=True)
class EpisodeSettings:
    """Timing of an episode."""

    step_length: float = setting(0.1, gt=0.0, le=1.0)
    """Simulation step, s."""
    action_period: float = setting(1.0, gt=0.0, le=10.0)
    """Time one action is held, s (a whole number of simulation steps)."""
    t_max: float = setting(30.0, gt=0.0, le=600.0)
    """Time-out, s."""

    def __post_init__(self) -> None:
        ratio = self.action_period / self.step_length
        if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
            raise ConfigError(
                f"action_period = {self.action_period}: must be a whole multiple of "
                f"step_length ({self.step_length})"
            )

    @property
    def steps_per_action(self) -> int:
        """Simulation steps per action."""
        return round(self.action_period / self.step_length)

    @property
    def max_actions(self) -> int:
        """Actions until the time-out."""
        return math.ceil(self.t_max / self.action_period - 1e-9)

    @property
    def max_sim_steps(self) -> int:
        """Simulation steps until the time-out (the last action's period is cut to fit)."""
        return math.ceil(self.t_max / self.step_length - 1e-9)


@dataclass(frozen=True)
class ObservationSettings:
    """Scales, frame and extra rows (clock, right of way, arrival, lanes) of the observation."""

    position_scale: float = setting(100.0, ge=1.0, le=10_000.0)
    """x and y are divided by this, m (from 1 m: a smaller scale blows the rows up to inf)."""
    velocity_scale: float = setting(20.0, ge=0.1, le=1000.0)
    """vx and vy are divided by this, m/s."""
    frame: Frame = "world"
    """SV rows' x, y, vx, vy: "world" (the paper's), "ego" (minus the EV's; heading stays), or
    "approach": every row turned about the junction centre so that the EV's arm points south,
    positions divided by the network's arm length instead of ``position_scale`` (a frame that
    transfers between junctions of other arm angles and sizes)."""
    clock: bool = False
    """[ours] An eighth row ``[1 - t / t_max, 0, 0, 0, 0, 0]``, the share of the episode left.
    Without it an EV standing before an empty junction sees the same state early, when going
    still pays, and late, when the time-out can no longer be escaped (the paper has no clock)."""
    right_of_way: bool = False
    """[ours] A last row: column j is nonzero when the EV's movement must yield to that of the
    SV in row j + 1 under the junction's rules (netconvert's right-of-way table: a major road,
    right before left, all-way stop): 1 when the SV's link is a priority one (it never slows
    for the junction), 0.5 when it yields to others too (it slows to look); else 0. Only a
    vehicle still to cross the junction (not yet on its exit arm) has right of way. The SV
    rows then hold the 1s first, then the 0.5s, then the rest, each group nearest first. Arm
    angles alone do not say which road is the major one
    (netconvert picks it among equal priorities), nor who comes from the right."""
    arrival: bool = False
    """[ours] A last row: column j is the time the SV in row j + 1 needs, at its present speed
    (at least 1 m/s), to bring its front to its stop line (0 inside the junction), over 10 s
    and clipped to [0, 1]; 1 for absent SVs and for SVs on their exit arm. Positions and
    speeds hold it only as a quotient, of a distance to a stop line the observation does not
    show by a speed."""
    lanes: bool = False
    """[ours] A last row ``[left, right, 0, 0, 0, 0]``: 1 where a lane change to that side
    would start now, 0 where the action is a no-op (inside the junction, too slow, a change
    under way, no lane there that leads to the EV's exit). With ``[ppo] mask_actions`` the
    actor never picks a no-op lane change."""


@dataclass(frozen=True)
class RewardSettings:
    """Reward terms of the paper's Eq. (8)-(9)."""

    alpha1: float = setting(1.5, ge=-MAX_REWARD, le=MAX_REWARD)
    """Success: weight of f(t_c) * N_sv^2."""
    alpha2: float = setting(10.0, ge=-MAX_REWARD, le=MAX_REWARD)
    """Success: constant part."""
    alpha3: float = setting(-0.05, ge=-MAX_REWARD, le=MAX_REWARD)
    """Collision: weight of v_EV * N_sv^2 (per m/s)."""
    alpha4: float = setting(-10.0, ge=-MAX_REWARD, le=MAX_REWARD)
    """Collision: constant part."""
    timeout: float = setting(-5.0, ge=-MAX_REWARD, le=MAX_REWARD)
    """r_TO, on a time-out."""
    offroad: float = setting(-10.0, ge=-MAX_REWARD, le=MAX_REWARD)
    """r_OfR, on leaving the road."""
    lane_change: float = setting(-0.2, ge=-MAX_REWARD, le=MAX_REWARD)
    """r_LC, on each lane change made."""
    living: float = setting(0.1, ge=-MAX_REWARD, le=MAX_REWARD)
    """r_l, each step the EV survives."""
    hard_braking: float = setting(0.0, ge=-MAX_REWARD, le=0.0)
    """[ours] Per SV the EV makes brake harder than comfortable (:mod:`sumo_acl.sim.braking`);
    0 leaves the paper's reward (and saves counting them during training)."""
    efficiency: Efficiency = "remaining"
    """f(t_c): 'remaining' = 1 - t_c/t_max (finishing sooner pays), 'elapsed' = t_c/t_max."""


@dataclass(frozen=True)
class PpoSettings:
    """The learner (paper section IV-A) and the settings the paper leaves open."""

    actor_hidden: int = setting(128, ge=1, le=4096)
    """Units of the actor's one hidden layer."""
    critic_hidden: int = setting(64, ge=1, le=4096)
    """Units of the critic's one hidden layer."""
    actor_lr: float = setting(5e-4, gt=0.0, le=1.0)
    """Actor Adam learning rate."""
    critic_lr: float = setting(1e-3, gt=0.0, le=1.0)
    """Critic Adam learning rate."""
    gamma: float = setting(0.9, ge=0.0, le=1.0)
    """Discount factor."""
    gae_lambda: float = setting(0.95, ge=0.0, le=1.0)
    """GAE lambda."""
    epochs: int = setting(20, ge=1, le=1000)
    """Passes over each rollout."""
    clip: float = setting(0.2, gt=0.0, lt=1.0)
    """PPO clip epsilon."""
    rollout_steps: int = setting(2048, ge=1, le=1_000_000)
    """Env steps (over all envs) per update."""
    minibatch_size: int = setting(256, ge=1, le=1_000_000)
    """Samples per gradient step."""
    entropy_coef: float = setting(0.01, ge=0.0, le=1.0)
    """Entropy bonus weight."""
    max_grad_norm: float = setting(0.5, gt=0.0, le=100.0)
    """Gradient clipping norm (each network)."""
    activation: Activation = "tanh"
    """Hidden-layer activation."""
    bootstrap_timeouts: bool = True
    """Bootstrap the value at a time-out (it is a truncation, not a terminal state)."""
    normalize_advantages: bool = True
    """Normalise advantages per minibatch."""
    reward_scaling: RewardScaling = "none"
    """"returns": divide rewards by the running std of the discounted return (as SB3's
    VecNormalize) before GAE; "none": the rewards as they are."""
    mask_actions: bool = False
    """[ours] No-op lane changes get probability 0 (their logits masked, in training and in
    greedy evaluation), read from the observation's lanes row: a bad "faster" then moves
    probability onto the actions that change something, not onto free aliases of "keep"."""
    torch_threads: int = setting(1, ge=1, le=256)
    """torch threads per process."""


@dataclass(frozen=True)
class CurriculumSettings:
    """The bandit curriculum (paper section III-B) and the baselines' schedules."""

    eta: float = setting(0.2, ge=0.0, le=1.0)
    """Uniform-exploration mix of the sampling distribution."""
    n_mab: int = setting(1000, ge=1, le=MAX_EPISODES)
    """Episodes between copies of the target bandit's weights into the sampling bandit."""
    alpha: float = setting(0.002, gt=0.0, lt=1.0)
    """Growth rate of the importance weights."""
    k0: float = setting(1.0, gt=0.0, le=100.0)
    """Rescaling constant applied to R_min."""
    k1: float = setting(1.0, gt=0.0, le=100.0)
    """Rescaling constant applied to R_max."""
    exp_reading: ExpReading = "literal"
    """The paper's "Exp" initial weights (rd-acppo-exp, rd-acppo-lp): w_i = e^{-2i} inside the
    softmax ("literal") or w_i = -2i, so that p_i is proportional to e^{-2i} ("log")."""
    lp_window: int = setting(100, ge=1, le=MAX_EPISODES)
    """rd-acppo-lp: returns per window of an arm's learning progress (two windows compared)."""
    manual_schedule: tuple[tuple[int, int], ...] = (
        (0, 0),
        (1000, 1),
        (2000, 2),
        (3000, 3),
        (4000, 4),
        (5000, 5),
        (6000, 6),
    )
    """Manual CPPO: (first episode, N_sv) stages, episodes increasing from 0."""
    fixed_n_sv: int = setting(MAX_SV, ge=0, le=MAX_SV)
    """Fixed PPO: the N_sv of every episode."""
    members: MemberDraw = "uniform"
    """On a junction family, each episode's member: ``uniform`` (the env's draw), ``failures``
    (more often the members whose recent episodes failed) or ``collisions`` (... ended in a
    collision); :class:`sumo_acl.curriculum.members.MemberSampler`."""
    member_mix: float = setting(0.5, ge=0.0, le=1.0)
    """``failures``: the share of the draw that stays uniform over the members."""
    member_rate: float = setting(0.02, gt=0.0, le=1.0)
    """``failures``: step of each member's moving average of failures (about 1/rate episodes)."""

    def __post_init__(self) -> None:
        starts = [s for s, _ in self.manual_schedule]
        if not starts or starts[0] != 0 or starts != sorted(set(starts)):
            raise ConfigError(
                f"manual_schedule = {[list(s) for s in self.manual_schedule]}: first episodes "
                "must start at 0 and increase"
            )
        for _, n in self.manual_schedule:
            if not 0 <= n <= MAX_SV:
                raise ConfigError(f"manual_schedule: N_sv {n} must be in 0..{MAX_SV}")


@dataclass(frozen=True)
class Scenario:
    """A whole scenario: network, traffic, EV, episode, observation, reward, learner, curriculum."""

    network: NetworkSettings = NetworkSettings()
    traffic: TrafficSettings = TrafficSettings()
    ego: EgoSettings = EgoSettings()
    episode: EpisodeSettings = EpisodeSettings()
    observation: ObservationSettings = ObservationSettings()
    reward: RewardSettings = RewardSettings()
    ppo: PpoSettings = PpoSettings()
    curriculum: CurriculumSettings = CurriculumSettings()

    def __post_init__(self) -> None:
        if self.ppo.mask_actions and not self.observation.lanes:
            raise ConfigError(
                "ppo.mask_actions = true needs observation.lanes = true: the actor reads which "
                "lane changes are possible from that row"
            )
