"""The engine interface (tetrisdrag.engines.base): every engine implements it, and
each one's stated capabilities are what it does."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

from tetrisdrag import Params, Simulation
from tetrisdrag.engines import ENGINE_NAMES, Batching, Engine, engine_class
from tetrisdrag.observables import InterfaceProfile
from tetrisdrag.trace import config_sha256

P = Params(W=32, H0=14, D=2, seed=4)


def made(name, **kw):
    e = engine_class(name)(P, np.random.default_rng(P.seed), **kw)
    e.settle()
    return e


def protocol_methods(proto):
    return {name: member for name, member in vars(proto).items()
            if inspect.isfunction(member) and not name.startswith("_")}


@pytest.mark.parametrize("name", ENGINE_NAMES)
def test_every_engine_implements_the_interface(name):
    """Every method of the protocol, with every parameter it names, in order."""
    e = made(name)
    assert isinstance(e, Engine) and e.name == name
    cls = engine_class(name)
    for method, proto in protocol_methods(Engine).items():
        want = list(inspect.signature(proto).parameters)
        got = list(inspect.signature(getattr(cls, method)).parameters)
        assert got[:len(want)] == want, f"{name}.{method}{got} is not {want}"


@pytest.mark.parametrize("name", ENGINE_NAMES)
def test_capabilities_are_what_the_engine_does(name):
    cls = engine_class(name)
    caps = cls.capabilities
    assert caps.batches == isinstance(made(name), Batching)
    assert caps.untracked == ("ids" in inspect.signature(cls).parameters)
    if caps.untracked:
        assert not made(name, ids=False).tracks_ids
    assert made(name).tracks_ids


@pytest.mark.parametrize("name", ENGINE_NAMES)
def test_each_engine_hashes_its_own_configuration(name):
    """The engine's own hash is the plain one of its dimers, after settling and steps."""
    e = made(name)
    for k in range(3):
        assert e.config_sha256() == config_sha256(*e.configuration()), k
        e.step(k)


def test_the_simulation_follows_the_capabilities():
    """A batching engine makes many steps an advance, the reference one; the
    reference keeps ids though asked not to, so an observer still attaches."""
    fast, ref = Simulation(P), Simulation(P, engine="reference", ids=False)
    fast.settle(), ref.settle()
    assert len(fast.advance()) > 1 and len(ref.advance()) == 1
    ref.attach(InterfaceProfile())
    untracked = Simulation(P, ids=False)
    with pytest.raises(ValueError, match="ids=True"):
        untracked.attach(InterfaceProfile())
