"""Evaluation of trained policies: test episodes, outcome rates, intervals."""

from sumo_acl.evaluation.episodes import (
    EpisodeRecord,
    Summary,
    eval_seeds,
    evaluate,
    format_table,
    summarize,
)
from sumo_acl.evaluation.stats import Rate, wilson

__all__ = [
    "EpisodeRecord",
    "Rate",
    "Summary",
    "eval_seeds",
    "evaluate",
    "format_table",
    "summarize",
    "wilson",
]
