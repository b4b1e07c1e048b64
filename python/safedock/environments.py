"""DockingEnv and DockingVectorEnv: the C++ docking task (learning/docking/
docking_environment.h) in Gymnasium's API shape.

Actions are normalised to [-1, 1]^9 (clipped there, then scaled to the scenario's
action bounds); observations are the task's 37 (observation 'full') or 18 ('seed')
numbers. Every step runs in C++ with the GIL released.
"""

import os

import numpy as np

from . import _safedock
from .spaces import HAVE_GYMNASIUM, make_box

if HAVE_GYMNASIUM:  # pragma: no cover - gymnasium is not installed in this project's CI
    import gymnasium

    _EnvBase = gymnasium.Env
else:
    _EnvBase = object

_SEED_MODULUS = 2**64


def _training_config(config, scenario, observation, exit_test):
    """A TrainingConfig from `config` (None: the seed's; a TrainingConfig; or the path of
    a YAML file) with the given overrides."""
    if config is None:
        config = _safedock.TrainingConfig()
    elif isinstance(config, (str, os.PathLike)):
        config = _safedock.TrainingConfig.load(os.fspath(config))
    elif isinstance(config, _safedock.TrainingConfig):
        config = config.copy()
    else:
        raise TypeError(f"config is a {type(config).__name__}; expected None, a safedock.TrainingConfig or a YAML path")
    if scenario is not None:
        if isinstance(scenario, (str, os.PathLike)):
            scenario = _safedock.DockingScenario.load(os.fspath(scenario))
        config.scenario = scenario
    if observation is not None:
        config.observation = observation
    if exit_test is not None:
        config.exit_test = exit_test
    return config


def _check_seed(seed, what="seed"):
    """`seed` as an int in [0, 2^64), or ValueError."""
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"{what} is a {type(seed).__name__}; expected an int in [0, 2**64)")
    seed = int(seed)
    if not 0 <= seed < _SEED_MODULUS:
        raise ValueError(f"{what} = {seed} is out of range; expected 0 <= {what} < 2**64")
    return seed


def _check_options(options):
    if options not in (None, {}):
        raise ValueError(f"options = {options!r}; the docking environments take no reset options (expected None)")


class DockingEnv(_EnvBase):
    """The seed paper's docking task, one environment (a gymnasium.Env when Gymnasium
    is installed; the same API otherwise).

    config: None (the seed's training config), a safedock.TrainingConfig or a YAML
    file; scenario (a DockingScenario or a file), observation ('full' or 'seed') and
    exit_test ('sampled' or 'continuous') override its fields; funnel=True/False
    switches the safety filter (None: the scenario's funnel_enabled).

    reset(seed=None) starts an episode from the scenario's initial state (the seed
    drives the episode's randomness, e.g. measurement noise); without a seed the
    previous seed + 1 is used (0 first). step() returns (obs, reward, terminated,
    truncated, info); when the episode ends, info['episode'] holds its metrics.
    """

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, config=None, *, funnel=None, scenario=None, observation=None, exit_test=None):
        self.config = _training_config(config, scenario, observation, exit_test)
        self._core = _safedock._DockingEnvCore(self.config, funnel)
        n = self._core.observation_size
        self.observation_space = make_box(np.full(n, -np.inf), np.full(n, np.inf))
        self.action_space = make_box(-np.ones(self._core.action_size), np.ones(self._core.action_size))
        self._seed = None

    @property
    def scenario(self):
        """The scenario the task was built from (a copy)."""
        return self._core.scenario

    @property
    def observation_names(self):
        """Names of the observation entries."""
        return self._core.observation_names

    def reset(self, *, seed=None, options=None):
        """Starts an episode; returns (observation, info)."""
        _check_options(options)
        if HAVE_GYMNASIUM:  # pragma: no cover
            super().reset(seed=seed)
        if seed is not None:
            self._seed = _check_seed(seed)
        else:
            self._seed = 0 if self._seed is None else (self._seed + 1) % _SEED_MODULUS
        observation = self._core.reset(self._seed)
        return observation, {"episode_seed": self._seed, "time": self._core.time}

    def step(self, action):
        """Applies `action` (9 numbers, clipped to [-1, 1]) for one policy period;
        returns (observation, reward, terminated, truncated, info)."""
        observation, reward, terminated, truncated = self._core.step(action)
        info = {"time": self._core.time}
        if terminated or truncated:
            info["episode"] = self._core.metrics()
            info["episode_return"] = self._core.episode_return
        return observation, reward, terminated, truncated, info

    def close(self):
        """Nothing to release (for Gymnasium's API)."""


class DockingVectorEnv:
    """num_envs docking environments stepped together on the C++ thread pool
    (learning/environments/vector_environment.h) with the GIL released; batched NumPy
    arrays (num_envs x ...). Gymnasium's vector API shape with same-step autoreset: an
    environment whose episode ends in step() is reset in that step; its last
    observation is in info['final_observation'][i] (info['_final_observation'][i] is
    True), its metrics in info['episode'][i].

    Seeds: reset(seed=s) starts environment i with seed s + i; its j-th autoreset uses
    s + i + j * num_envs (mod 2^64). Results do not depend on num_threads.
    Options as for DockingEnv.
    """

    metadata = {"render_modes": [], "autoreset_mode": "same-step"}

    def __init__(self, num_envs, config=None, *, num_threads=None, funnel=None, scenario=None, observation=None,
                 exit_test=None):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs = {num_envs!r}; expected an int >= 1")
        if num_threads is None:
            num_threads = min(int(num_envs), os.cpu_count() or 1)
        self.config = _training_config(config, scenario, observation, exit_test)
        self._core = _safedock._DockingVectorEnvCore(self.config, funnel, int(num_envs), int(num_threads))
        self.num_envs = self._core.num_envs
        n, a = self._core.observation_size, self._core.action_size
        self.single_observation_space = make_box(np.full(n, -np.inf), np.full(n, np.inf))
        self.single_action_space = make_box(-np.ones(a), np.ones(a))
        self.observation_space = make_box(np.full((self.num_envs, n), -np.inf), np.full((self.num_envs, n), np.inf))
        self.action_space = make_box(-np.ones((self.num_envs, a)), np.ones((self.num_envs, a)))
        self._base_seed = None
        self._episodes = np.zeros(self.num_envs, dtype=np.uint64)

    @property
    def num_threads(self):
        """Threads of the C++ pool."""
        return self._core.num_threads

    def _seeds(self, episodes):
        """The reset seed of each environment's episode number `episodes[i]`:
        base + i + episodes[i] * num_envs (mod 2^64), in Python integers (no overflow)."""
        return [(self._base_seed + i + int(e) * self.num_envs) % _SEED_MODULUS for i, e in enumerate(episodes)]

    def reset(self, *, seed=None, options=None):
        """Resets every environment; returns (observations (num_envs, obs), info)."""
        _check_options(options)
        if seed is not None:
            self._base_seed = _check_seed(seed)
        else:
            self._base_seed = 0 if self._base_seed is None else (self._base_seed + self.num_envs) % _SEED_MODULUS
        self._episodes[:] = 0
        seeds = self._seeds(self._episodes)
        return self._core.reset(seeds), {"episode_seed": np.array(seeds, dtype=np.uint64)}

    def step(self, actions):
        """Steps every environment with its row of `actions` (num_envs, 9); returns
        (observations, rewards, terminated, truncated, info) as arrays over environments."""
        # Seeds for the environments whose episode ends in this step (before reset():
        # any, the core refuses the step).
        next_seeds = self._seeds(self._episodes + 1) if self._base_seed is not None else [0] * self.num_envs
        observations, rewards, terminated, truncated, final, metrics = self._core.step(actions, next_seeds)
        done = terminated | truncated
        self._episodes[done] += 1
        info = {}
        if done.any():
            info["final_observation"] = final
            info["_final_observation"] = done
            info["episode"] = metrics
        return observations, rewards, terminated, truncated, info

    def close(self):
        """Nothing to release (for Gymnasium's API)."""
