"""Loading an SB3 model's ``.zip`` as a policy to evaluate, from its weights alone by default.

SB3's own ``load`` unpickles the zip's ``data`` (the policy class, the spaces, the policy's
keyword arguments), and unpickling runs whatever code the file's author put there. Here the
policy is rebuilt instead from the env's own spaces and what the weights (``policy.pth``, read
with ``torch.load(weights_only=True)``) and the human-readable parts of ``data`` show: the
layer widths from the weights' shapes, the activation from the readable name SB3 writes beside
the pickle. That covers SB3's MLP policies of PPO and A2C (actor-critic) and DQN; any other
needs the unpickling path, which only an explicit ``trust_pickle=True`` (``--trust-pickle``)
takes.
"""

from __future__ import annotations

import io
import json
import math
import re
import zipfile
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3.common.policies import ActorCriticPolicy, BasePolicy
from stable_baselines3.common.save_util import load_from_zip_file
from stable_baselines3.dqn.policies import DQNPolicy
from torch import nn

from sumo_acl.envs.intersection import ACTIONS
from sumo_acl.envs.observation import observation_shape
from sumo_acl.ppo.policy import check_policy_path, first_line
from sumo_acl.scenario import load_scenario

#: Activations a weights-only load rebuilds, by the class name SB3 writes in readable form.
ACTIVATIONS: dict[str, type[nn.Module]] = {
    "Tanh": nn.Tanh, "ReLU": nn.ReLU, "ELU": nn.ELU, "LeakyReLU": nn.LeakyReLU, "GELU": nn.GELU,
    "SiLU": nn.SiLU, "Sigmoid": nn.Sigmoid,
}  # fmt: skip
TRUST_HINT = "if you trust the file's author, load it with --trust-pickle (trust_pickle=True)"


def load_sb3_policy(
    path: str | Path, obs_shape: tuple[int, ...] | None = None, trust_pickle: bool = False
) -> BasePolicy:
    """The policy of a model saved by SB3's ``model.save``, on the CPU.

    ``sumo_acl.evaluation.evaluate`` runs it greedily (its ``predict(deterministic=True)``).
    Checked against the env's observation (``obs_shape``; None: the committed paper
    scenario's) and its five actions; a clear ``ValueError`` otherwise. By default nothing in
    the file is unpickled (PPO, A2C and DQN MLP policies); ``trust_pickle`` unpickles it as
    SB3's own ``load`` does, for any policy: only for files you trust.
    """
    if obs_shape is None:
        obs_shape = observation_shape(load_scenario().observation)
    path = Path(path)
    check_policy_path(path, "model .zip")
    try:
        policy = _trusted(path) if trust_pickle else _from_weights(path, tuple(obs_shape))
    except _Refused as err:
        raise ValueError(f"policy file {path}: {err}") from None
    except Exception as err:
        raise ValueError(
            f"policy file {path}: not a readable stable-baselines3 .zip ({first_line(err)})"
        ) from None
    _check_spaces(path, policy, tuple(obs_shape))
    for name, tensor in policy.state_dict().items():
        # A NaN weight makes every greedy action the first one, with no error at all.
        if tensor.is_floating_point() and not torch.isfinite(tensor).all():
            raise ValueError(f"policy file {path}: non-finite weights (NaN or inf) in {name}")
    policy.set_training_mode(False)
    return policy


class _Refused(Exception):
    """A readable file this loader will not turn into a policy; the message says why."""


def _from_weights(path: Path, obs_shape: tuple[int, ...]) -> BasePolicy:
    with zipfile.ZipFile(path) as archive:
        names = set(archive.namelist())
        if not {"data", "policy.pth"} <= names:
            raise _Refused("a .zip without an SB3 policy (no data or policy.pth)")
        data = json.loads(archive.read("data"))
        state = torch.load(
            io.BytesIO(archive.read("policy.pth")), map_location="cpu", weights_only=True
        )
    observations = gym.spaces.Box(-np.inf, np.inf, obs_shape, np.float32)
    actions = gym.spaces.Discrete(len(ACTIONS))
    activation = _activation(data.get("policy_kwargs"))
    policy: BasePolicy
    if any(k.startswith("mlp_extractor.") for k in state):  # PPO, A2C: ActorCriticPolicy
        net_arch = {
            "pi": _widths(state, "mlp_extractor.policy_net."),
            "vf": _widths(state, "mlp_extractor.value_net."),
        }
        first = "mlp_extractor.policy_net.0.weight" if net_arch["pi"] else "action_net.weight"
        _check_io(_shape(state, first, 1), _shape(state, "action_net.weight", 0), obs_shape)
        policy = ActorCriticPolicy(
            observations, actions, _constant, net_arch=net_arch,
            activation_fn=activation or nn.Tanh,
        )  # fmt: skip
    elif any(k.startswith("q_net.q_net.") for k in state):  # DQN
        layers = _widths(state, "q_net.q_net.")
        _check_io(_shape(state, "q_net.q_net.0.weight", 1), layers[-1], obs_shape)
        policy = DQNPolicy(
            observations, actions, _constant, net_arch=layers[:-1],
            activation_fn=activation or nn.ReLU,
        )  # fmt: skip
    else:
        raise _Refused(f"a policy this loader cannot rebuild from its weights; {TRUST_HINT}")
    try:
        policy.load_state_dict(state)
    except RuntimeError as err:
        raise _Refused(
            f"weights that do not fit an SB3 MLP policy ({first_line(err)}); {TRUST_HINT}"
        ) from None
    return policy


def _constant(_: float) -> float:
    """The learning-rate schedule a policy wants built; never used to evaluate."""
    return 0.0


def _widths(state: dict[str, Any], prefix: str) -> list[int]:
    """The output widths of the linear layers ``prefix{i}.weight``, in order."""
    found = {}
    for key, value in state.items():
        match = re.fullmatch(re.escape(prefix) + r"(\d+)\.weight", key)
        if match:
            found[int(match[1])] = int(value.shape[0])
    return [found[i] for i in sorted(found)]


def _shape(state: dict[str, Any], key: str, axis: int) -> int | None:
    """A weight's size along ``axis``; None where the weights have no such key."""
    value = state.get(key)
    return int(value.shape[axis]) if isinstance(value, torch.Tensor) and value.ndim == 2 else None


def _check_io(inputs: int | None, outputs: int | None, obs_shape: tuple[int, ...]) -> None:
    """The weights take the env's observation in and give its five actions out."""
    if inputs != math.prod(obs_shape) or outputs != len(ACTIONS):
        raise _Refused(
            f"weights for {inputs} observation values and {outputs} actions; the env has "
            f"observation {obs_shape} ({math.prod(obs_shape)} values) and {len(ACTIONS)} actions"
        )


def _activation(kwargs: Any) -> type[nn.Module] | None:
    """The activation the policy's keyword arguments name readably (None: not named)."""
    if not isinstance(kwargs, dict) or "activation_fn" not in kwargs:
        return None
    text = str(kwargs["activation_fn"])
    match = re.fullmatch(r"<class 'torch\.nn\.modules\.activation\.(\w+)'>", text)
    if not match or match[1] not in ACTIVATIONS:
        raise _Refused(f"activation {text}: not one of {', '.join(ACTIVATIONS)}; {TRUST_HINT}")
    return ACTIVATIONS[match[1]]


def _trusted(path: Path) -> BasePolicy:
    """SB3's own reading: the zip's data unpickled (runs the file's code)."""
    data, params, _ = load_from_zip_file(path, device="cpu", print_system_info=False)
    if not data or "policy_class" not in data or not params or "policy" not in params:
        raise _Refused("a .zip without an SB3 policy")
    kwargs = data.get("policy_kwargs") or {}
    policy = data["policy_class"](
        data["observation_space"], data["action_space"], _constant, **kwargs
    )
    policy.load_state_dict(params["policy"])
    return policy


def _check_spaces(path: Path, policy: BasePolicy, obs_shape: tuple[int, ...]) -> None:
    obs, act = policy.observation_space, policy.action_space
    if getattr(obs, "shape", None) != obs_shape or getattr(act, "n", None) != len(ACTIONS):
        raise ValueError(
            f"policy file {path}: observation {getattr(obs, 'shape', None)} and "
            f"{getattr(act, 'n', None)} actions; the env has observation {obs_shape} and "
            f"{len(ACTIONS)} actions"
        )
