"""The [run] section: the run's seed and where run folders go."""

from __future__ import annotations

from dataclasses import dataclass

from .errors import ConfigError

# Run seeds are integers in [0, MAX_SEED]: numpy's SeedSequence takes no negative seed, and a sweep
# keeps seeds in int64 columns. SUMO takes fewer (a signed 32-bit int): sumo/seed.py maps them.
MAX_SEED = 2**63 - 1


@dataclass(frozen=True)
class RunConfig:
    """The run's seed and where its folder goes."""

    seed: int = 0                        # root of every random choice in the run, in [0, MAX_SEED] (seed_streams.py)
    out_dir: str = "@project/logs"       # run folders go below this

    def check(self) -> None:
        """A seed numpy and a sweep's int64 columns take."""
        if not 0 <= self.seed <= MAX_SEED:
            raise ConfigError(f"run.seed: {self.seed} is not in [0, 2**63 - 1]")
