"""A linear policy for the airship's Gymnasium environments, trained on the CPU in under a minute
by basic random search (Mania, Guy & Recht, "Simple random search provides a competitive approach
to reinforcement learning", NeurIPS 2018: ARS, its V1-t form).

    python -m airshipsim.examples.random_search [--iterations 20] [--directions 8] [--top 4]
        [--seconds 60] [--seed 0]

The policy is ``a = clip(K (obs / OBSERVATION_SCALE), -1, 1)``, a (6, 23) gain on the
observation in physical scales.  Each iteration perturbs ``K`` along ``directions`` random
directions, flies each ``K +- nu delta`` on one episode (both signs on the same seed: common random
numbers), keeps the ``top`` directions by their better return and steps along their return
differences, scaled by those returns' standard deviation.  After each iteration ``K`` flies the
same three evaluation seeds (wind, turbulence, payload drawn by the environment): the learning
curve printed, and returned, is their mean return.  docs/tutorials/rl-agent.md shows a run.
"""

import argparse

import gymnasium as gym
import numpy as np

import airshipsim.envs  # noqa: F401 - registers the environments

# the observation's physical scales (airshipsim.envs.airship_env): position error 10 m, the two
# attitudes 1, air velocity 5 m/s, rates 0.1 rad/s, wind and reference velocity 2 m/s
OBSERVATION_SCALE = np.array([10.0] * 3 + [1.0] * 8 + [5.0] * 3 + [0.1] * 3 + [2.0] * 6)
EVALUATION_SEEDS = (101, 102, 103)


def episode_return(env, K, seed: int) -> float:
    """The return of the linear policy ``K`` over one episode of ``env`` reset with ``seed``."""
    obs, _ = env.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        action = np.clip(K @ (obs / OBSERVATION_SCALE), -1.0, 1.0).astype(np.float32)
        obs, reward, terminated, truncated, _ = env.step(action)
        total, done = total + reward, terminated or truncated
    return total


def train(env_id: str = "airshipsim/Positioning-v0", iterations: int = 20, directions: int = 8, top: int = 4,
          step_size: float = 0.02, exploration: float = 0.03, seconds: float = 60.0, seed: int = 0,
          log=print) -> tuple[np.ndarray, list[float]]:
    """Basic random search of ``K`` (module docstring) on ``env_id`` with episodes of ``seconds``;
    returns ``K`` and the mean evaluation return before the first iteration and after each."""
    env = gym.make(env_id, overrides={"simulation__duration": seconds})
    rng = np.random.default_rng(seed)
    K = np.zeros((env.action_space.shape[0], OBSERVATION_SCALE.size))

    def evaluate():
        return float(np.mean([episode_return(env, K, s) for s in EVALUATION_SEEDS]))

    curve = [evaluate()]
    log(f"iteration  0: mean return {curve[0]:8.1f}")
    for iteration in range(1, iterations + 1):
        deltas = rng.standard_normal((directions, *K.shape))
        seeds = rng.integers(0, 2**31 - 1, directions)
        plus = np.array([episode_return(env, K + exploration * d, int(s)) for d, s in zip(deltas, seeds)])
        minus = np.array([episode_return(env, K - exploration * d, int(s)) for d, s in zip(deltas, seeds)])
        best = np.argsort(np.maximum(plus, minus))[-top:]
        spread = np.concatenate([plus[best], minus[best]]).std() or 1.0
        K = K + step_size / (top * spread) * np.tensordot(plus[best] - minus[best], deltas[best], axes=1)
        curve.append(evaluate())
        log(f"iteration {iteration:2d}: mean return {curve[-1]:8.1f}")
    env.close()
    return K, curve


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=20)
    parser.add_argument("--directions", type=int, default=8)
    parser.add_argument("--top", type=int, default=4)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    train(iterations=args.iterations, directions=args.directions, top=args.top, seconds=args.seconds, seed=args.seed)


if __name__ == "__main__":
    main()
