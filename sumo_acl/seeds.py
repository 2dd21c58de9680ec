"""Seed ranges: training and evaluation episodes never share an env seed."""

#: Training episodes draw their env seeds from [0, TRAIN_SEED_LIMIT).
TRAIN_SEED_LIMIT = 2**31
#: Evaluation episodes use env seeds from [TRAIN_SEED_LIMIT, EVAL_SEED_LIMIT).
EVAL_SEED_LIMIT = 2**32


def is_training_seed(seed: int) -> bool:
    """Whether an env seed lies in the training range."""
    return 0 <= seed < TRAIN_SEED_LIMIT
