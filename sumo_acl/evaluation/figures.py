"""The report's figures as PNG (matplotlib's Agg canvas: no display, no pyplot state) and a GIF."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from sumo_acl.atomic import atomic_write
from sumo_acl.evaluation.efficiency import Curve, on_grid
from sumo_acl.evaluation.paper import PAPER_NAMES, method_name
from sumo_acl.evaluation.stats import savgol
from sumo_acl.evaluation.trace import Trace

#: Size of the curve figures, inches, and their resolution: 800 x 450 pixels.
CURVE_SIZE_IN = (8.0, 4.5)
#: Size of the trajectory figure, inches: 700 x 700 pixels.
TRAJECTORY_SIZE_IN = (7.0, 7.0)
DPI = 100
#: Savitzky-Golay window (episodes) and polynomial order of the reward curves; the paper
#: smooths with this filter without giving its settings.
SMOOTH_WINDOW = 301
SMOOTH_ORDER = 3
#: GIF frame time, ms: two action periods of 1 s per second of animation.
GIF_FRAME_MS = 500


def _save(fig: Figure, path: Path) -> None:
    """Render and write atomically."""
    FigureCanvasAgg(fig)
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=DPI, format="png"))


def _label(method: str) -> str:
    return method_name(method)


def _stack(series: Sequence[np.ndarray]) -> np.ndarray:
    """Per-seed series cut to the shortest, as rows."""
    n = min(len(s) for s in series)
    return np.stack([np.asarray(s[:n], dtype=float) for s in series])


def reward_curves(returns: Mapping[str, Sequence[np.ndarray]], path: Path, title: str) -> None:
    """Fig. 2: episode return over training, the mean over seeds, Savitzky-Golay smoothed.

    ``returns`` maps a method to its seeds' per-episode returns; the band spans the seeds'
    smoothed curves (min to max).
    """
    fig = Figure(figsize=CURVE_SIZE_IN)
    ax = fig.add_subplot()
    for method in [m for m in PAPER_NAMES if m in returns] + sorted(
        set(returns) - set(PAPER_NAMES)
    ):
        rows = _stack(returns[method])
        # Short runs (tests, smoke runs) get a window of a quarter of the run.
        window = min(SMOOTH_WINDOW, (rows.shape[1] // 4) | 1)
        smooth = np.stack([savgol(r, window, SMOOTH_ORDER) for r in rows])
        x = np.arange(1, rows.shape[1] + 1)
        seeds = f"{len(rows)} seed{'s' if len(rows) > 1 else ''}"
        line = ax.plot(x, smooth.mean(axis=0), lw=1.5, label=f"{_label(method)} ({seeds})")[0]
        if len(rows) > 1:
            ax.fill_between(x, smooth.min(axis=0), smooth.max(axis=0), color=line.get_color(),
                            alpha=0.15, lw=0)  # fmt: skip
    ax.set_xlabel("episode")
    ax.set_ylabel("episode return")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    _save(fig, path)


def arm_probabilities(probs: Sequence[np.ndarray], path: Path, title: str) -> None:
    """Figs. 3-4: the curriculum's probability of each arm N_sv over training.

    ``probs`` holds one (episodes, 7) array per seed; the lines are the mean over seeds.
    """
    stacked = np.stack([p[: min(len(q) for q in probs)] for p in probs])
    mean = stacked.mean(axis=0)
    fig = Figure(figsize=CURVE_SIZE_IN)
    ax = fig.add_subplot()
    x = np.arange(1, mean.shape[0] + 1)
    colours = [f"C{i}" for i in range(mean.shape[1])]
    for i in range(mean.shape[1]):
        ax.plot(x, mean[:, i], lw=1.3, color=colours[i], label=f"$N_{{sv}}={i}$")
    ax.set_xlabel("episode")
    ax.set_ylabel("arm probability")
    ax.set_ylim(0, 1)
    ax.set_title(f"{title} (mean over {len(probs)} seed{'s' if len(probs) > 1 else ''})",
                 fontsize=10)  # fmt: skip
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=7, loc="upper center")
    fig.tight_layout()
    _save(fig, path)


def trajectory(trace: Trace, extent_m: float, path: Path, title: str) -> None:
    """Fig. 5: the EV's path and the SVs' positions over an episode, coloured by time.

    The first frame (the road and the starting scene) is drawn underneath when recorded.
    """
    fig = Figure(figsize=TRAJECTORY_SIZE_IN)
    ax = fig.add_subplot()
    if trace.frames:
        ax.imshow(trace.frames[0], extent=(-extent_m, extent_m, -extent_m, extent_m),
                  alpha=0.45, zorder=0)  # fmt: skip
    t_end = max(trace.times[-1], 1e-9)
    ego = np.stack(trace.ego)
    ax.plot(ego[:, 0], ego[:, 1], color="red", lw=1.5, zorder=2)
    points = ax.scatter(ego[:, 0], ego[:, 1], c=trace.times, cmap="viridis", vmin=0, vmax=t_end,
                        s=40, marker="o", edgecolors="red", zorder=3, label="EV")  # fmt: skip
    sv_xy = [(t, s[:, :2]) for t, s in zip(trace.times, trace.svs, strict=True) if len(s)]
    if sv_xy:
        xy = np.concatenate([p for _, p in sv_xy])
        ts = np.concatenate([np.full(len(p), t) for t, p in sv_xy])
        ax.scatter(xy[:, 0], xy[:, 1], c=ts, cmap="viridis", vmin=0, vmax=t_end, s=18, marker="s",
                   edgecolors="blue", linewidths=0.6, zorder=2, label="SVs")  # fmt: skip
    for t, (x, y) in zip(trace.times, ego[:, :2], strict=True):
        if round(t, 3) % 2 == 0:
            ax.annotate(f"{t:.0f}s", (x, y), xytext=(4, 4), textcoords="offset points",
                        fontsize=7)  # fmt: skip
    fig.colorbar(points, ax=ax, shrink=0.7, label="time, s")
    ax.set_xlim(-extent_m, extent_m)
    ax.set_ylim(-extent_m, extent_m)
    ax.set_aspect("equal")
    ax.set_xlabel("x, m (east)")
    ax.set_ylabel("y, m (north)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    _save(fig, path)


def animation(frames: Sequence[np.ndarray], path: Path) -> None:
    """An animated GIF of RGB frames, written atomically."""
    from PIL import Image

    if not frames:
        raise ValueError("animation: no frames")
    images = [Image.fromarray(f) for f in frames]
    atomic_write(path, lambda tmp: images[0].save(
        tmp, format="GIF", save_all=True, append_images=images[1:], duration=GIF_FRAME_MS, loop=0
    ))  # fmt: skip


def learning_curves(
    curves: Mapping[str, Sequence[Curve]],
    drivers: Mapping[str, tuple[float, float]],
    path: Path,
    title: str,
) -> None:
    """Test success of the policy snapshots against training, 2 x 2 panels.

    Mean over N_sv and at N_sv = 6, against episodes and env steps. Lines are the mean over
    seeds, bands span the seeds; ``drivers`` (name -> (mean success, success at 6)) are flat
    dashed lines.
    """
    fig = Figure(figsize=(CURVE_SIZE_IN[0] * 1.5, CURVE_SIZE_IN[1] * 1.5))
    axes = fig.subplots(2, 2, sharey=True)
    panels = [(0, "mean_success", "episodes"), (0, "mean_success", "steps"),
              (1, "success_densest", "episodes"), (1, "success_densest", "steps")]  # fmt: skip
    for ax, (row, values, x) in zip(axes.ravel(), panels, strict=True):
        for method, seeds in curves.items():
            grid, ys = on_grid(seeds, values, x)
            if np.isnan(ys).all():
                continue
            line = ax.plot(grid, 100 * ys.mean(axis=0), lw=1.5,
                           label=f"{_label(method)} ({len(seeds)} seeds)")[0]  # fmt: skip
            if len(seeds) > 1:
                ax.fill_between(grid, 100 * ys.min(axis=0), 100 * ys.max(axis=0),
                                color=line.get_color(), alpha=0.15, lw=0)  # fmt: skip
        for i, (name, levels) in enumerate(drivers.items()):
            ax.axhline(100 * levels[row], ls="--", lw=1, color=f"C{7 + i}", label=f"{name} driver")
        ax.set_xlabel("training episodes" if x == "episodes" else "env steps")
        ax.set_ylabel("test success %, " + ("mean over N_sv" if row == 0 else "N_sv = 6"))
        ax.grid(alpha=0.3)
    axes[1, 1].legend(fontsize=7, loc="lower right")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    _save(fig, path)
