"""The GIL is released while the C++ environments step: two Python threads, each
stepping its own environment, make progress at the same time. Thread A notes the
other thread's step counter before and after each of its own steps; if the GIL were
held through a step, no Python code of thread B could run during it and the counter
could never move. The interpreter's switch interval is raised to 1000 s for the test,
so a thread gives up the GIL only where it blocks or C++ releases it: with the GIL
held through a step, B could not run at all while A steps. No timing is judged, only
whether B advanced during a step of A."""

import sys

import threading
import unittest

import numpy as np

import safedock

STEPS = 300


def step_forever(env, counter, stop, observed=None, other=None):
    """Steps `env` (resetting at episode ends) until `stop` is set or STEPS steps are
    done; counter[0] counts steps. With `other`, appends whether other[0] changed
    during each step to `observed`."""
    env.reset(seed=0)
    zeros = np.zeros(env_action_shape(env))
    for _ in range(STEPS):
        if stop.is_set():
            return
        before = other[0] if other is not None else 0
        *_, terminated, truncated, _ = env.step(zeros)
        if other is not None:
            observed.append(other[0] != before)
        counter[0] += 1
        if np.any(terminated) or np.any(truncated):
            if isinstance(env, safedock.DockingEnv):
                env.reset()


def env_action_shape(env):
    return env.action_space.shape


class GilTest(unittest.TestCase):
    def setUp(self):
        self._interval = sys.getswitchinterval()
        sys.setswitchinterval(1000.0)

    def tearDown(self):
        sys.setswitchinterval(self._interval)

    def check_concurrent(self, make_env):
        a_count, b_count = [0], [0]
        observed = []
        stop = threading.Event()
        a_env, b_env = make_env(), make_env()
        b = threading.Thread(target=step_forever, args=(b_env, b_count, stop))
        a = threading.Thread(target=step_forever, args=(a_env, a_count, stop, observed, b_count))
        b.start()
        a.start()
        a.join()
        stop.set()
        b.join()
        self.assertEqual(a_count[0], STEPS)
        self.assertGreater(b_count[0], 0)
        self.assertTrue(any(observed), "thread B never advanced during a step of thread A: the GIL is held")

    def test_docking_env_steps_release_the_gil(self):
        self.check_concurrent(lambda: safedock.DockingEnv())

    def test_vector_env_steps_release_the_gil(self):
        self.check_concurrent(lambda: safedock.DockingVectorEnv(2, num_threads=1))

    def test_one_environment_is_refused_to_a_second_thread(self):
        env = safedock.DockingEnv()
        env.reset(seed=0)
        errors, stop = [], threading.Event()

        def intrude():
            while not stop.is_set():
                try:
                    env.step(np.zeros(9))
                except RuntimeError as e:
                    errors.append(str(e))
                    return

        other = threading.Thread(target=intrude)
        other.start()
        for _ in range(40):
            if errors or env._core.done:
                break
            try:
                env.step(np.zeros(9))
            except RuntimeError as e:  # the intruder held it: the refusal works both ways
                errors.append(str(e))
        stop.set()
        other.join()
        self.assertTrue(errors, "two threads stepped one environment at once without an error")
        self.assertIn("is being reset or stepped by another thread", errors[0])


if __name__ == "__main__":
    unittest.main()
