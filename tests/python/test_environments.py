"""DockingEnv and DockingVectorEnv: API shapes, determinism, bit-equality with the
C++ VectorEnvironment (docking_env_reference, the library stepped directly), autoreset
and the errors for bad input."""

import os
import sys
import unittest

import numpy as np

import safedock
from support import TempFolder, program, run


def reference_steps(funnel, observation, envs, seed, actions):
    """The C++ VectorEnvironment's results for `actions` (steps x envs x 9):
    {(step, env): (reward, terminated, truncated, observation)}, bit-exact."""
    with TempFolder() as folder:
        path = os.path.join(folder, "actions.txt")
        with open(path, "w") as f:
            for step in actions:
                f.write(" ".join(repr(float(x)) for x in step.reshape(-1)) + "\n")
        out = run([program("SAFEDOCK_ENV_REFERENCE"), "on" if funnel else "off", observation, str(envs), str(seed),
                   "2", path])
    results = {}
    for line in out.splitlines():
        fields = line.split()
        obs = np.array([float.fromhex(x) for x in fields[5:]])
        results[(int(fields[0]), int(fields[1]))] = (float.fromhex(fields[2]), fields[3] == "1", fields[4] == "1", obs)
    return results


def random_actions(steps, envs, seed, scale=1.0):
    return np.random.default_rng(seed).uniform(-scale, scale, size=(steps, envs, 9))


class ShapesTest(unittest.TestCase):
    def test_spaces_and_step_shapes(self):
        env = safedock.DockingEnv()
        self.assertEqual(env.observation_space.shape, (37,))
        self.assertEqual(env.action_space.shape, (9,))
        np.testing.assert_array_equal(env.action_space.low, -np.ones(9))
        np.testing.assert_array_equal(env.action_space.high, np.ones(9))
        self.assertTrue(np.all(np.isinf(env.observation_space.high)))
        obs, info = env.reset(seed=0)
        self.assertEqual(obs.shape, (37,))
        self.assertEqual(obs.dtype, np.float64)
        self.assertIsInstance(info, dict)
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        self.assertEqual(obs.shape, (37,))
        self.assertIsInstance(reward, float)
        self.assertIsInstance(terminated, bool)
        self.assertIsInstance(truncated, bool)
        self.assertEqual(len(env.observation_names), 37)
        if safedock.HAVE_GYMNASIUM:  # not installed in this project's CI
            import gymnasium
            self.assertIsInstance(env, gymnasium.Env)

    def test_seed_observation_and_options(self):
        env = safedock.DockingEnv(observation="seed", funnel=False)
        self.assertEqual(env.observation_space.shape, (18,))
        self.assertFalse(env.scenario.funnel_enabled)
        obs, _ = env.reset()
        np.testing.assert_array_equal(obs, env.scenario.initial_state)

    def test_vector_shapes(self):
        venv = safedock.DockingVectorEnv(3, num_threads=2)
        self.assertEqual(venv.observation_space.shape, (3, 37))
        self.assertEqual(venv.action_space.shape, (3, 9))
        self.assertEqual(venv.single_action_space.shape, (9,))
        obs, info = venv.reset(seed=5)
        self.assertEqual(obs.shape, (3, 37))
        np.testing.assert_array_equal(info["episode_seed"], [5, 6, 7])
        obs, rewards, terminated, truncated, info = venv.step(np.zeros((3, 9)))
        self.assertEqual((obs.shape, rewards.shape, terminated.shape, truncated.shape), ((3, 37), (3,), (3,), (3,)))
        self.assertEqual((rewards.dtype, terminated.dtype), (np.float64, np.bool_))


class DeterminismTest(unittest.TestCase):
    def rollout(self, env, actions, seed):
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        for a in actions:
            obs, reward, terminated, truncated, _ = env.step(a)
            trace.append(np.append(obs, reward))
            if terminated or truncated:
                break
        return np.concatenate(trace)

    def test_same_seed_and_actions_same_episode(self):
        actions = random_actions(60, 1, 1)[:, 0]
        a = self.rollout(safedock.DockingEnv(funnel=True), actions, 4)
        b = self.rollout(safedock.DockingEnv(funnel=True), actions, 4)
        np.testing.assert_array_equal(a, b)
        other = self.rollout(safedock.DockingEnv(funnel=True), random_actions(60, 1, 2)[:, 0], 4)
        self.assertFalse(np.array_equal(a, other))

    def test_vector_results_do_not_depend_on_the_thread_count(self):
        actions = random_actions(20, 4, 3)
        traces = []
        for threads in (1, 2):
            venv = safedock.DockingVectorEnv(4, num_threads=threads)
            obs, _ = venv.reset(seed=9)
            trace = [obs]
            for a in actions:
                obs, rewards, _, _, _ = venv.step(a)
                trace += [obs, rewards[:, None]]
            traces.append(np.hstack([t.reshape(4, -1) for t in trace]))
        np.testing.assert_array_equal(traces[0], traces[1])


class EqualsTheCppEnvironmentTest(unittest.TestCase):
    def check(self, funnel, observation, scale):
        envs, seed, steps = 3, 11, 61
        actions = random_actions(steps, envs, 100 + int(funnel), scale)
        truth = reference_steps(funnel, observation, envs, seed, actions)
        venv = safedock.DockingVectorEnv(envs, num_threads=2, funnel=funnel, observation=observation)
        venv.reset(seed=seed)
        single = [safedock.DockingEnv(funnel=funnel, observation=observation) for _ in range(envs)]
        for i, env in enumerate(single):
            env.reset(seed=seed + i)
        finished = [False] * envs
        compared = 0
        for step in range(steps):
            obs, rewards, terminated, truncated, info = venv.step(actions[step])
            for i in range(envs):
                if finished[i]:
                    continue
                reward, term, trunc, true_obs = truth[(step, i)]
                done = terminated[i] or truncated[i]
                last_obs = info["final_observation"][i] if done else obs[i]
                self.assertEqual(rewards[i], reward, f"step {step}, environment {i}")  # bit-equal
                self.assertEqual((bool(terminated[i]), bool(truncated[i])), (term, trunc))
                np.testing.assert_array_equal(last_obs, true_obs)
                s_obs, s_reward, s_term, s_trunc, _ = single[i].step(actions[step, i])
                self.assertEqual(s_reward, reward)
                np.testing.assert_array_equal(s_obs, true_obs)
                self.assertEqual((s_term, s_trunc), (term, trunc))
                finished[i] = done
                compared += 1
        self.assertEqual(compared, len(truth))
        return truth

    def test_funnel_on(self):
        truth = self.check(True, "full", 1.0)
        self.assertTrue(any(t[2] or t[1] for t in truth.values()))  # an episode reached its end

    def test_funnel_off_with_exits(self):
        truth = self.check(False, "seed", 1.0)
        self.assertTrue(any(t[1] for t in truth.values()), "no episode left the funnel: the penalty went untested")


class AutoresetTest(unittest.TestCase):
    def test_a_finished_environment_restarts_with_its_next_seed(self):
        venv = safedock.DockingVectorEnv(2, num_threads=1)
        venv.reset(seed=20)
        for _ in range(60):
            obs, _, terminated, truncated, info = venv.step(np.zeros((2, 9)))
        self.assertTrue(np.all(terminated | truncated))
        self.assertTrue(np.all(info["_final_observation"]))
        fresh = safedock.DockingEnv()
        for i in range(2):
            first, _ = fresh.reset(seed=20 + i + 2)  # episode 1 of environment i: seed + i + 1 * num_envs
            np.testing.assert_array_equal(obs[i], first)
            self.assertIn("violated", info["episode"][i])
        self.assertFalse(np.array_equal(info["final_observation"][0], obs[0]))


GYMNASIUM_STUB = """
import numpy as np
class Env:
    def reset(self, *, seed=None, options=None):
        self.reset_seed = seed
class _Spaces:
    class Box:
        def __init__(self, low, high, dtype):
            self.low, self.high, self.dtype, self.shape = low, high, dtype, low.shape
spaces = _Spaces()
"""

CHECK_WITH_STUB = """
import numpy as np, gymnasium, safedock
assert safedock.HAVE_GYMNASIUM
env = safedock.DockingEnv()
assert isinstance(env, gymnasium.Env)
assert isinstance(env.action_space, gymnasium.spaces.Box) and env.action_space.shape == (9,)
obs, info = env.reset(seed=7)
assert env.reset_seed == 7 and obs.shape == (37,)
obs, reward, terminated, truncated, info = env.step(np.zeros(9))
venv = safedock.DockingVectorEnv(2, num_threads=1)
assert isinstance(venv.single_observation_space, gymnasium.spaces.Box)
print("ok")
"""


class GymnasiumPathTest(unittest.TestCase):
    def test_with_an_importable_gymnasium(self):
        # Gymnasium is not installed here: a stub of the few names the module uses
        # checks that the Gymnasium branch is taken and its calls are well-formed (not
        # that it works with the real package).
        with TempFolder() as folder:
            os.mkdir(os.path.join(folder, "gymnasium"))
            with open(os.path.join(folder, "gymnasium", "__init__.py"), "w") as f:
                f.write(GYMNASIUM_STUB)
            env = dict(os.environ, PYTHONPATH=folder + os.pathsep + os.environ.get("PYTHONPATH", ""))
            self.assertEqual(run([sys.executable, "-c", CHECK_WITH_STUB], env=env).strip(), "ok")


class BadInputTest(unittest.TestCase):
    def test_messages(self):
        env = safedock.DockingEnv()
        with self.assertRaisesRegex(RuntimeError, "Step before Reset"):
            env.step(np.zeros(9))
        env.reset(seed=0)
        with self.assertRaisesRegex(ValueError, r"action has shape \(3,\); expected \(9,\)"):
            env.step(np.zeros(3))
        with self.assertRaisesRegex(ValueError, r"action holds nan at flat index 2; expected finite numbers"):
            env.step([0, 0, np.nan, 0, 0, 0, 0, 0, 0])
        with self.assertRaisesRegex(ValueError, "action holds inf"):
            env.step(np.full(9, np.inf))
        with self.assertRaisesRegex(ValueError, "not an array of numbers"):
            env.step("nine numbers")
        with self.assertRaisesRegex(ValueError, r"seed = -1 is out of range"):
            env.reset(seed=-1)
        with self.assertRaisesRegex(ValueError, "no reset options"):
            env.reset(options={"x": 1})
        with self.assertRaisesRegex(ValueError, "observation = 'all'"):
            safedock.DockingEnv(observation="all")
        venv = safedock.DockingVectorEnv(2, num_threads=1)
        venv.reset(seed=0)
        with self.assertRaisesRegex(ValueError, r"actions has shape \(9,\); expected \(2, 9\)"):
            venv.step(np.zeros(9))
        with self.assertRaisesRegex(ValueError, r"num_envs = 0; expected an int >= 1"):
            safedock.DockingVectorEnv(0)

    def test_bad_config_file_names_file_and_line(self):
        with TempFolder() as folder:
            path = os.path.join(folder, "train.yaml")
            with open(path, "w") as f:
                f.write("iterations: 3\ngamma: lots\n")
            with self.assertRaisesRegex(ValueError, r"train\.yaml:2: gamma = 'lots' is not a number"):
                safedock.DockingEnv(path)


if __name__ == "__main__":
    unittest.main()
