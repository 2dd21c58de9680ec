from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sumo_acl.scenario import ConfigError, Scenario, load_scenario
from sumo_acl.typedconfig import dumps, load


def test_paper_scenario_loads_with_paper_values(repo: Path) -> None:
    s = load_scenario(repo / "scenarios" / "paper.toml")
    assert (s.ppo.actor_hidden, s.ppo.critic_hidden) == (128, 64)
    assert (s.ppo.actor_lr, s.ppo.critic_lr, s.ppo.gamma) == (5e-4, 1e-3, 0.9)
    assert (s.ppo.epochs, s.ppo.clip) == (20, 0.2)
    assert (s.curriculum.eta, s.curriculum.n_mab, s.curriculum.fixed_n_sv) == (0.2, 1000, 6)
    assert (s.traffic.n_sv_min, s.traffic.n_sv_max) == (0, 6)
    assert s.reward.efficiency == "remaining"
    assert Path(s.network.dir) == (repo / "networks" / "cross4").resolve()
    assert s.episode.steps_per_action == 10 and s.episode.max_actions == 30
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.ppo.gamma = 0.5  # type: ignore[misc]


def test_fixed_track_is_the_paper_scenario_in_fixed_traffic(repo: Path) -> None:
    """scenarios/fixed.toml: the committed fixed-traffic results' scenario."""
    fixed = load_scenario(repo / "scenarios" / "fixed.toml")
    assert fixed.traffic.mode == "fixed" and fixed.curriculum.exp_reading == "literal"
    assert fixed.ego.goal == "exit_end" and not fixed.ppo.mask_actions
    assert not fixed.observation.lanes and not fixed.observation.arrival


@pytest.mark.parametrize("name", ["paper.toml", "fixed.toml"])
def test_scenario_file_states_every_setting(repo: Path, name: str) -> None:
    """The file spells out every value (none is left to a code default), each with a comment."""
    import tomllib

    text = (repo / "scenarios" / name).read_text()
    data = tomllib.loads(text)

    def keys(cls: type, prefix: str = "") -> set[str]:
        out = set()
        for f in dataclasses.fields(cls):
            if dataclasses.is_dataclass(f.default):
                out |= keys(type(f.default), prefix + f.name + ".")
            else:
                out.add(prefix + f.name)
        return out

    def present(d: dict, prefix: str = "") -> set[str]:
        out = set()
        for k, v in d.items():
            out |= present(v, prefix + k + ".") if isinstance(v, dict) else {prefix + k}
        return out

    assert present(data) == keys(Scenario)
    for line in text.splitlines():
        if "=" in line and not line.lstrip().startswith("#"):
            assert "# [paper]" in line or "# [ours]" in line, line


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "s.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[ppo]\ngama = 0.9\n", "ppo.gama: unknown key; allowed here: "),
        ("[rewards]\n", "rewards: unknown key"),
        ("[ppo]\nepochs = 2.5\n", "ppo.epochs = 2.5: expected an integer"),
        ("[ppo]\nepochs = true\n", "ppo.epochs = True: expected an integer"),
        ("[ppo]\ngamma = 'high'\n", "ppo.gamma = 'high': expected a number"),
        ("[ppo]\ngamma = 1.5\n", "ppo.gamma = 1.5: must be <= 1.0"),
        ("[traffic]\nn_sv_max = 7\n", "traffic.n_sv_max = 7: must be <= 6"),
        ("[traffic]\nn_sv_min = 5\nn_sv_max = 2\n", "n_sv_min = 5: must not exceed n_sv_max"),
        ("[traffic.idm]\ntau = -1.0\n", "traffic.idm.tau = -1.0: must be > 0.0"),
        ("[traffic]\nspawn_distance = [60.0]\n", "spawn_distance = [60.0]: expected a list of 2"),
        ("[reward]\nefficiency = 'fast'\n", "efficiency = 'fast': not allowed; allowed: 'rem"),
        ("[episode]\naction_period = 0.25\nstep_length = 0.1\n", "whole multiple of step_length"),
        ("[ego]\ntarget_speeds = [9.0, 4.5]\n", "must increase"),
        ("[ego]\nstart_speed_index = 9\n", "start_speed_index = 9: must be <"),
        ("[curriculum]\nmanual_schedule = [[5, 1]]\n", "must start at 0"),
        ("[curriculum]\nmanual_schedule = [[0, 9]]\n", "N_sv 9 must be in 0..6"),
        ("ppo = 3\n", "ppo = 3: expected a table"),
        ("[ppo\n", "not valid TOML"),
        ("[ppo]\nclip = nan\n", "must be a finite number"),
        ("[ppo]\nrollout_steps = 99999999999999\n", "rollout_steps = 99999999999999: must be <="),
        ("[ppo]\nmask_actions = true\n", "needs observation.lanes = true"),
        ("[ego]\ngoal = 'exit_sideways'\n", "goal = 'exit_sideways': not allowed"),
        ("[curriculum]\nexp_reading = 'ln'\n", "exp_reading = 'ln': not allowed"),
    ],
)
def test_bad_scenarios_name_key_value_and_allowed(tmp_path: Path, text: str, message: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        load_scenario(path)
    assert message in str(err.value)
    assert str(path) in str(err.value)
    assert "\n" not in str(err.value)


def test_missing_scenario_file(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="no such file"):
        load_scenario(tmp_path / "nope.toml")


def test_round_trip_through_toml() -> None:
    import tomllib

    s = Scenario()
    assert load(Scenario, tomllib.loads(dumps(s))) == s


@settings(max_examples=200, deadline=None)
@given(
    st.dictionaries(
        st.sampled_from(["ppo", "traffic", "reward", "episode", "bogus"]),
        st.dictionaries(
            st.sampled_from(["gamma", "epochs", "n_sv_max", "alpha1", "t_max", "clip", "x"]),
            st.one_of(
                st.integers(-10, 10),
                st.floats(allow_nan=True),
                st.text(max_size=3),
                st.booleans(),
                st.lists(st.integers(), max_size=2),
            ),
            max_size=3,
        ),
        max_size=3,
    )
)
def test_loader_fuzz_only_config_errors(data: dict) -> None:
    """Arbitrary input either loads into a valid Scenario or raises ConfigError, nothing else."""
    try:
        s = load(Scenario, data)
    except ConfigError as err:
        assert str(err)
    else:
        assert isinstance(s, Scenario)
