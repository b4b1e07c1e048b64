"""safedock: satellite docking with a funnel controller and safe reinforcement learning.

The C++ library (libsafedock) in Python (docs/python.md):

- scenarios and training configs: DockingScenario, TrainingConfig (YAML load/save, fields);
- environments in Gymnasium's shape: DockingEnv, DockingVectorEnv (the C++ thread pool);
- run_episode(scenario, policy, seed): one episode's trajectory and summary;
- plan(scene, goal, ...): a planned, certified reference;
- TrainedPolicy.load(checkpoint).act(obs);
- DiagramBuilder, the blocks (Gain, SatellitePlant, FunnelController, ...) and Simulator.
"""

from ._safedock import *  # noqa: F401,F403
from ._safedock import __version__, DiagramBuilder, DockingScenario, TrainingConfig  # noqa: F401
from .environments import DockingEnv, DockingVectorEnv  # noqa: F401
from .spaces import HAVE_GYMNASIUM  # noqa: F401


def _add_system(self, block_class, *args, **kwargs):
    """Adds a new block of `block_class` (e.g. safedock.Gain) made from the C++
    constructor's arguments, and returns it (it refers into the builder's diagram)."""
    name = getattr(block_class, "__name__", repr(block_class))
    add = getattr(self, "_add_" + name, None)
    if add is None:
        known = sorted(a[len("_add_"):] for a in dir(self) if a.startswith("_add_"))
        raise TypeError(f"{name} is not a block DiagramBuilder can add; expected one of {', '.join(known)}")
    return add(*args, **kwargs)


DiagramBuilder.AddSystem = _add_system


def load_filters(path):
    """Loads a shared library that registers safety filters with libsafedock (its
    static initializers call RegisterSafetyFilter, as examples/user_filter's
    safedock_joint_pd_filter does) and returns the names it added. Afterwards a
    scenario may name them: scenario.safety_filter = "joint_pd"."""
    import ctypes
    import os
    if not os.path.isfile(path):
        raise FileNotFoundError(f"load_filters: no library at '{path}'")
    before = {f["name"] for f in safety_filters()}  # noqa: F405
    ctypes.CDLL(os.path.abspath(path), mode=ctypes.RTLD_GLOBAL)
    return [f["name"] for f in safety_filters() if f["name"] not in before]  # noqa: F405


def _scenario_to_dict(self):
    """The scenario as a dict (its YAML, parsed): edit it and pass it to from_dict."""
    import yaml
    return yaml.safe_load(self.to_yaml())


def _scenario_from_dict(data, source="<dict>"):
    """A scenario from a dict of the YAML format (keys left out keep their defaults)."""
    import yaml
    return DockingScenario.from_yaml(yaml.safe_dump(data), source)


DockingScenario.to_dict = _scenario_to_dict
DockingScenario.from_dict = staticmethod(_scenario_from_dict)
