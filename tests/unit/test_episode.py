"""What both phases share (phases/episode.py): the random streams of a run."""

from __future__ import annotations

from swarmphys.phases.episode import Stream, stream

SEEDS = (1, 2, 12345)


def test_every_random_stream_of_a_run_draws_its_own_numbers() -> None:
    """Catches two streams given one number (an enum alias): the controller's placement miss
    and the camera's bearing noise, say, would draw the same numbers, correlated noise that
    also changes when either one is switched on or off."""
    for seed in SEEDS:
        draws = {name: tuple(stream(seed, s).random(4)) for name, s in Stream.__members__.items()}
        assert len(set(draws.values())) == len(draws), draws.keys()
