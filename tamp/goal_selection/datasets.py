"""Write the labelled datasets of ``domains/<d>/data/`` by simulated interactions (reproducible:
the seed comes from the domain's learning seed and the user's seed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .acquisition import acquire
from .features import feature_map
from .kind import TidyingDomain, save_dataset
from .users import SimUser


def write_dataset(domain: TidyingDomain, user: SimUser, path: Path | None = None) -> Path:
    """Run ``user.interactions`` interactions and save the labelled states as JSON."""
    rng = np.random.default_rng([domain.parts.learning.seed, user.seed])
    acq = acquire(user, domain.scene.with_objects(()), rng, domain.parts.profile, domain.parts.planner.annealing,
                  until_good=False, max_interactions=user.interactions)
    path = Path(path) if path is not None else (user.dataset or domain.source.parent / "data" / f"{user.name}.json")
    save_dataset(path, acq.dataset, feature_map(domain.scene).names,
                 {"user": user.name, "interactions": acq.interactions, "seed": [domain.parts.learning.seed, user.seed]})
    return path
