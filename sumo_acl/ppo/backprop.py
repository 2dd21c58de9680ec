"""The PPO losses of :mod:`sumo_acl.ppo.loss` and their gradients, by hand, in numpy.

For networks this small, torch spends far more time dispatching its operators than computing
them (a gradient step of actor and critic: about 1.8 ms in torch, 0.45 ms here, on the 2-core
development machine). :mod:`sumo_acl.ppo.loss` stays the definition: the tests hold these
gradients to torch's autograd of it.
"""

from __future__ import annotations

import numpy as np

from sumo_acl.ppo.numpy_actor import ACTIVATIONS

#: float32 throughout, as torch's default: the same precision as the networks it trains.
DTYPE = np.float32


class Mlp:
    """One hidden layer, out = w2 · act(w1 · x + b1) + b2, over one flat float32 buffer.

    ``params`` holds w1, b1, w2, b2 back to back (torch's Linear layout: weights are
    (out, in)) and ``grad`` their gradients in the same layout, so that gradient clipping and
    Adam work on two arrays instead of eight.
    """

    def __init__(self, n_in: int, hidden: int, n_out: int, activation: str) -> None:
        if activation not in ACTIVATIONS:
            raise ValueError(f"activation {activation!r}: allowed: {', '.join(ACTIVATIONS)}")
        self.activation = activation
        self.shapes = ((hidden, n_in), (hidden,), (n_out, hidden), (n_out,))
        size = sum(int(np.prod(s)) for s in self.shapes)
        self.params = np.zeros(size, dtype=DTYPE)
        self.grad = np.zeros(size, dtype=DTYPE)
        self.w1, self.b1, self.w2, self.b2 = self.views(self.params)
        self._g_w1, self._g_b1, self._g_w2, self._g_b2 = self.views(self.grad)

    def views(self, flat: np.ndarray) -> list[np.ndarray]:
        """``flat`` cut into w1, b1, w2, b2 (views, not copies)."""
        out, start = [], 0
        for shape in self.shapes:
            n = int(np.prod(shape))
            out.append(flat[start : start + n].reshape(shape))
            start += n
        return out

    def forward(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(hidden activations, outputs) of a batch ``x`` of shape (batch, n_in)."""
        hidden = x @ self.w1.T + self.b1
        hidden = np.tanh(hidden) if self.activation == "tanh" else np.maximum(hidden, 0)
        return hidden, hidden @ self.w2.T + self.b2

    def backward(self, x: np.ndarray, hidden: np.ndarray, d_out: np.ndarray) -> None:
        """Fill :attr:`grad` from d(loss)/d(outputs) of the batch :meth:`forward` saw."""
        self._g_w2[...] = d_out.T @ hidden
        self._g_b2[...] = d_out.sum(axis=0)
        d_hidden = d_out @ self.w2
        # tanh' = 1 - tanh²; relu' = 1 where the unit is on (0 at 0, as torch).
        d_hidden *= 1 - hidden * hidden if self.activation == "tanh" else hidden > 0
        self._g_w1[...] = d_hidden.T @ x
        self._g_b1[...] = d_hidden.sum(axis=0)


def log_softmax(logits: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(log-probabilities, probabilities) of each row of ``logits``."""
    shifted = logits - logits.max(axis=1, keepdims=True)
    exp = np.exp(shifted)
    total = exp.sum(axis=1, keepdims=True)
    return shifted - np.log(total), exp / total


def actor_loss_grad(
    logits: np.ndarray,
    actions: np.ndarray,
    old_log_p: np.ndarray,
    advantages: np.ndarray,
    clip: float,
    entropy_coef: float,
) -> tuple[np.ndarray, np.ndarray]:
    """d(loss)/d(logits) of :func:`sumo_acl.ppo.loss.actor_loss`, and its terms.

    Returns the gradient (n, A) and [loss, entropy, approx_kl, clip_fraction]. The clipped
    term passes gradient only where min(r A, clip(r) A) is r A (torch splits a tie between the
    two branches, which then carry the same gradient: the whole of it).
    """
    n = len(actions)
    rows = np.arange(n)
    log_p_all, p = log_softmax(logits)
    log_ratio = log_p_all[rows, actions] - old_log_p
    ratio = np.exp(log_ratio)
    unclipped = ratio * advantages
    clipped = np.clip(ratio, 1.0 - clip, 1.0 + clip) * advantages
    surrogate = np.minimum(unclipped, clipped)
    entropy_each = -(p * log_p_all).sum(axis=1)
    entropy = entropy_each.mean()
    # d(-mean L^CLIP)/d(log pi(a|s)) = -r A / n where the unclipped branch is the minimum.
    d_log_p = np.where(unclipped <= clipped, -unclipped, 0.0).astype(DTYPE) / n
    d_logits = -p * d_log_p[:, None]
    d_logits[rows, actions] += d_log_p
    # d(-c_H mean H)/d(logit_k) = c_H / n * p_k (log p_k + H).
    d_logits += (entropy_coef / n) * p * (log_p_all + entropy_each[:, None])
    terms = np.array(
        [
            -surrogate.mean() - entropy_coef * entropy,
            entropy,
            ((ratio - 1.0) - log_ratio).mean(),
            (np.abs(ratio - 1.0) > clip).mean(),
        ]
    )
    return d_logits, terms


def critic_loss_grad(values: np.ndarray, returns: np.ndarray) -> tuple[np.ndarray, float]:
    """d(loss)/d(values) of :func:`sumo_acl.ppo.loss.critic_loss`, and the loss."""
    error = values - returns
    return error / len(values), float(0.5 * (error * error).mean())
