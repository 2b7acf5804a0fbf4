"""The one entry point for random numbers (MODEL.md section 4).

Every engine draws from the generator made here, one ``rng.random()`` at a
time, so a seed fixes a run bit for bit.  Checkpoints store the bit
generator's state as JSON, never as a pickle.
"""

from __future__ import annotations

import json

import numpy as np


def make_rng(seed: int) -> np.random.Generator:
    """``numpy.random.default_rng(seed)``: PCG64 seeded through SeedSequence."""
    return np.random.default_rng(seed)


def rng_state_json(rng: np.random.Generator) -> str:
    """The generator's full state as a JSON string."""
    return json.dumps(rng.bit_generator.state)


def rng_from_state_json(text: str) -> np.random.Generator:
    """A generator that continues exactly where the saved one stopped."""
    state = json.loads(text)
    if state.get("bit_generator") != "PCG64":
        raise ValueError(f"expected a PCG64 state, got {state.get('bit_generator')!r}")
    bg = np.random.PCG64()
    bg.state = state
    return np.random.Generator(bg)
