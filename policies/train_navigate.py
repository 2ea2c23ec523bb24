"""Train the navigate DQN on ``OceanNavigate-v0`` camera images (stable-baselines3 DQN, our CNN).

    python -m policies.train_navigate                    # the working default, 10-17 min on 2 shared cores
    python -m policies.train_navigate --preset paper     # the paper's table and reward
    python -m policies.train_navigate --smoke            # seconds: a test that the loop runs
    python -m policies.train_navigate --ship             # also copy the selected policy into policies/
    python -m policies.train_navigate --ship-from runs/NAME   # ship a finished run's selection

Reads top to bottom: config, env factory, exploration, the model (SB3's features extractor over our
CNN: only this script imports stable-baselines3, a mission never does), demonstrations, logging
callback (CSV of per-episode reward and Huber loss, validation and checkpoint selection), the run,
the plot, the shipped JSON. Checkpoints are selected on validation seeds (:data:`VALIDATION_SEEDS`),
disjoint from the training courses (``reset()`` draws seeds >= 1,000,000) and from the held-out test
seeds 5000-5049, which are evaluated once, after selection.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import stable_baselines3
import torch
from stable_baselines3 import DQN
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.common.vec_env import DummyVecEnv
from tqdm import tqdm

import sim  # noqa: F401  (registers OceanNavigate-v0)
from policies.evaluate import dqn_actor, run_episodes
from policies.navigate import SHIPPED, NavigatePolicy, network_params, save_policy
from policies.networks import DEFAULT_CHANNELS, DEFAULT_FEATURES, NavigateFeatures, QNetwork
from sim.oracle import OracleNavigator

VALIDATION_SEEDS = range(20_000, 20_080)
TEST_SEEDS = range(5000, 5050)


@dataclass(frozen=True)
class TrainConfig:
    """Everything a run depends on; the defaults are what reached the target here."""

    seed: int = 1
    """Seeds torch, the exploration RNG and the training-course draws."""
    reward: str = "progress"
    """'progress' (+0.1/m toward the goal, -2 on failure) or 'paper' (-0.1 step, -0.1 collision, +10 goal)."""
    on_collision: str = "push_back"
    """'push_back' (collision penalised, episode goes on) or 'terminate' (the trial that learned to fail early)."""
    image_size: int = 64
    """Camera image edge (pixels)."""
    channels: tuple[int, int, int] = (16, 32, 32)
    """Conv channels (half the Nature-DQN width: ~10 ms per update on two CPU cores)."""
    features_dim: int = 256
    """Width of the fully connected layer before the Q head."""
    gamma: float = 0.95
    """Discount factor (paper: 0.95)."""
    buffer_size: int = 60_000
    """Replay memory size (paper: 60,000)."""
    batch_size: int = 64
    """Replay batch size (paper: 64)."""
    learning_rate: float = 5e-4
    """Adam step size (paper: 0.005, which diverged here to 'always forward')."""
    learning_starts: int = 2000
    """Environment steps before the first update (paper: 2,000 initial samples)."""
    target_update: int = 2000
    """Environment steps between target-network copies (paper: 500)."""
    train_freq: int = 4
    """Environment steps per gradient step (4 keeps a run within the time budget)."""
    n_steps: int = 3
    """n-step returns: the +10 goal reward reaches earlier steps sooner."""
    episodes: int = 5000
    """Training episodes (paper: 5,000); the time budget may end the run first."""
    time_budget_min: float = 25.0
    """Wall-clock minutes of training (validation included) after which the run stops."""
    eps_start: float = 1.0
    """Initial exploration rate."""
    eps_final: float = 0.05
    """Exploration floor (paper: 0.05)."""
    eps_fraction: float = 0.25
    """Share of the step budget (episodes x 30) over which epsilon decays linearly."""
    explore_probs: tuple[float, float, float, float] = (0.2, 0.2, 0.45, 0.15)
    """Random-action probabilities (left, right, forward, up): biased forward, so random courses end
    near the goal plane more often than a uniform walk does."""
    demo_episodes: int = 0
    """Oracle episodes (sim.oracle, ground truth) put in the replay memory before training. Off by
    default: with the progress reward and forward-biased exploration DQN learns as fast without them
    (policies/README.md); the option stays for harder envs."""
    eval_every: int = 8000
    """Environment steps between validation runs (checkpoint selection)."""
    validation_episodes: int = len(VALIDATION_SEEDS)
    """Validation seeds used (from 20,000 upward)."""
    test_episodes: int = len(TEST_SEEDS)
    """Held-out test seeds (from 5000 upward) evaluated once on the selected checkpoint."""
    torch_threads: int = 1
    """Torch CPU threads (the env and the learner share the CPU cores)."""
    out: str = "runs"
    """Folder the run's folder is created in."""
    name: str = ""
    """Run name; empty: '<preset>-s<seed>-<time>'."""
    preset: str = "default"
    """Which preset produced this config (recorded)."""


PRESETS: dict[str, dict[str, Any]] = {
    "default": {},
    "paper": {
        "reward": "paper",
        "learning_rate": 0.005,
        "target_update": 500,
        "n_steps": 1,
        "explore_probs": (0.25, 0.25, 0.25, 0.25),
        "eps_fraction": 0.1,
    },
    "smoke": {
        "episodes": 6,
        "learning_starts": 64,
        "batch_size": 16,
        "train_freq": 1,
        "target_update": 50,
        "demo_episodes": 1,
        "eval_every": 100,
        "validation_episodes": 2,
        "test_episodes": 2,
        "buffer_size": 1000,
        "time_budget_min": 2.0,
    },
}


def make_env(cfg: TrainConfig) -> gym.Env:
    return gym.make("OceanNavigate-v0", image_size=cfg.image_size, reward=cfg.reward, on_collision=cfg.on_collision)


class BiasedDiscrete(gym.spaces.Discrete):
    """A Discrete(4) whose ``sample()`` follows ``probs``: SB3 DQN draws its warm-up and epsilon
    actions from ``model.action_space.sample()``, so this is where exploration is biased."""

    def __init__(self, probs, seed: int):
        super().__init__(len(probs), seed=seed)
        self.probs = np.asarray(probs, float) / np.sum(probs)

    def sample(self, mask=None, probability=None):
        return np.int64(self.np_random.choice(self.n, p=self.probs))


class NavigateCNN(BaseFeaturesExtractor):
    """:class:`~policies.networks.NavigateFeatures` as SB3's features extractor. It holds the same
    ``cnn`` and ``linear`` layers under the same names, so ``model.q_net.state_dict()`` is a
    :class:`~policies.networks.QNetwork`'s and the run-time policy never imports SB3."""

    def __init__(
        self,
        observation_space: gym.spaces.Box,
        channels: tuple[int, int, int] = DEFAULT_CHANNELS,
        features_dim: int = DEFAULT_FEATURES,
    ):
        super().__init__(observation_space, features_dim)
        c, h, w = observation_space.shape
        plain = NavigateFeatures((c, h, w), channels, features_dim)
        self.cnn, self.linear = plain.cnn, plain.linear

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return self.linear(self.cnn(observations))  # NavigateFeatures.forward, on the same layers


class LossRecordingDQN(DQN):
    """SB3 DQN that keeps the Huber loss of every ``train()`` call for the per-episode log."""

    def _setup_model(self) -> None:
        super()._setup_model()
        self.recent_losses: list[float] = []

    def train(self, gradient_steps: int, batch_size: int = 100) -> None:
        super().train(gradient_steps, batch_size)
        self.recent_losses.append(float(self.logger.name_to_value["train/loss"]))


def build_model(cfg: TrainConfig, env: DummyVecEnv) -> LossRecordingDQN:
    model = LossRecordingDQN(
        "CnnPolicy",
        env,
        learning_rate=cfg.learning_rate,
        buffer_size=cfg.buffer_size,
        learning_starts=cfg.learning_starts,
        batch_size=cfg.batch_size,
        gamma=cfg.gamma,
        train_freq=cfg.train_freq,
        gradient_steps=1,
        target_update_interval=cfg.target_update,
        n_steps=cfg.n_steps,
        exploration_fraction=cfg.eps_fraction,
        exploration_initial_eps=cfg.eps_start,
        exploration_final_eps=cfg.eps_final,
        seed=cfg.seed,
        device="cpu",
        policy_kwargs={
            "features_extractor_class": NavigateCNN,
            "net_arch": [],
            "features_extractor_kwargs": {"channels": cfg.channels, "features_dim": cfg.features_dim},
        },
    )
    model.action_space = BiasedDiscrete(cfg.explore_probs, cfg.seed)
    return model


def add_demonstrations(model: DQN, episodes: int) -> int:
    """Play oracle episodes through the model's own (image-transposing) VecEnv into its replay
    memory; returns the transitions added. The oracle plans from ground truth; only the images,
    actions and rewards are stored."""
    venv, memory = model.get_env(), model.replay_buffer
    if venv is None or memory is None or not isinstance(venv.unwrapped, DummyVecEnv):
        raise TypeError("demonstrations need a model from build_model: a DummyVecEnv and a replay memory")
    oracle = OracleNavigator(venv.unwrapped.envs[0])
    added, obs, done = 0, np.asarray(venv.reset()), 0  # image observations: arrays, not dicts or tuples
    while done < episodes:
        action = np.array([oracle.act()])
        step_obs, rewards, dones, infos = venv.step(action)
        new_obs = np.asarray(step_obs)
        next_obs = infos[0]["terminal_observation"][None] if dones[0] else new_obs
        memory.add(obs, next_obs, action, rewards, dones, infos)
        obs, added, done = new_obs, added + 1, done + int(dones[0])
    return added


def current_policy(model: DQN, cfg: TrainConfig) -> NavigatePolicy:
    net = QNetwork((cfg.image_size, cfg.image_size), cfg.channels, cfg.features_dim)
    net.load_state_dict(model.q_net.state_dict())
    return NavigatePolicy(net, {"network": network_params((cfg.image_size,) * 2, cfg.channels, cfg.features_dim)})


class TrainingLog(BaseCallback):
    """Per-episode CSV (reward, mean Huber loss of the episode's updates, success, steps), validation
    every ``eval_every`` steps with the best checkpoint kept, and the stop at the episode/time budget."""

    model: LossRecordingDQN  # BaseCallback types it as any algorithm; this one trains build_model's

    def __init__(self, cfg: TrainConfig, run_dir: Path, t0: float):
        super().__init__()
        self.cfg, self.run_dir, self.t0 = cfg, run_dir, t0
        self.val_env = make_env(cfg)
        self.episodes = 0
        self.ep_reward = 0.0
        self.best: dict | None = None
        self.ep_file = (run_dir / "episodes.csv").open("w", newline="")
        self.ep_csv = csv.writer(self.ep_file)
        self.ep_csv.writerow(["episode", "timesteps", "reward", "huber_loss", "success", "steps", "wall_s"])
        self.val_file = (run_dir / "validation.csv").open("w", newline="")
        self.val_csv = csv.writer(self.val_file)
        self.val_csv.writerow(["episode", "timesteps", "success_rate", "collision_rate", "mean_steps", "wall_s"])
        self.bar = tqdm(total=cfg.episodes, desc=f"train {run_dir.name}", unit="ep", smoothing=0.05)

    def _on_step(self) -> bool:
        self.ep_reward += float(self.locals["rewards"][0])
        if self.locals["dones"][0]:
            info = self.locals["infos"][0]
            losses = self.model.recent_losses
            loss = float(np.mean(losses)) if losses else ""
            losses.clear()
            self.episodes += 1
            self.ep_csv.writerow(
                [
                    self.episodes,
                    self.num_timesteps,
                    round(self.ep_reward, 3),
                    loss,
                    int(info["success"]),
                    info["steps"],
                    round(time.monotonic() - self.t0, 1),
                ]
            )
            self.ep_reward = 0.0
            self.bar.update(1)
        if self.num_timesteps % self.cfg.eval_every == 0:
            self.validate()
        return self.episodes < self.cfg.episodes and self.elapsed_min() < self.cfg.time_budget_min

    def elapsed_min(self) -> float:
        return (time.monotonic() - self.t0) / 60.0

    def validate(self) -> None:
        seeds = list(VALIDATION_SEEDS)[: self.cfg.validation_episodes]
        m = run_episodes(self.val_env, dqn_actor(current_policy(self.model, self.cfg)), seeds)
        self.val_csv.writerow(
            [
                self.episodes,
                self.num_timesteps,
                m.success_rate,
                m.collision_rate,
                m.mean_steps,
                round(time.monotonic() - self.t0, 1),
            ]
        )
        self.val_file.flush()
        self.ep_file.flush()
        if self.best is None or (m.success_rate, -m.mean_steps) > (self.best["success_rate"], -self.best["mean_steps"]):
            self.best = {**dataclasses.asdict(m), "timesteps": self.num_timesteps, "episode": self.episodes}
            torch.save(self.model.q_net.state_dict(), self.run_dir / "best.pt")
        self.bar.set_postfix(val=f"{m.success_rate:.0%}", best=f"{self.best['success_rate']:.0%}")

    def close(self) -> None:
        self.bar.close()
        self.ep_file.close()
        self.val_file.close()
        self.val_env.close()


def plot_curves(run_dir: Path, title: str) -> Path:
    """The paper's figure: reward and Huber loss over episodes (raw and a 100-episode moving mean)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = list(csv.DictReader((run_dir / "episodes.csv").open()))
    ep = np.array([int(r["episode"]) for r in rows])
    reward = np.array([float(r["reward"]) for r in rows])
    loss = np.array([float(r["huber_loss"]) if r["huber_loss"] else np.nan for r in rows])
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, y, label in ((axes[0], reward, "episode reward"), (axes[1], loss, "Huber loss")):
        ax.plot(ep, y, lw=0.4, alpha=0.35, color="tab:blue")
        ok = ~np.isnan(y)
        if ok.sum() >= 2:
            k = min(100, int(ok.sum()))
            ax.plot(
                ep[ok][k - 1 :],
                np.convolve(y[ok], np.ones(k) / k, mode="valid"),
                color="tab:red",
                label=f"{k}-episode mean",
            )
            ax.legend(loc="best", fontsize=8)
        ax.set_xlabel("episode")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1].set_yscale("log")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = run_dir / "curves.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def train(cfg: TrainConfig) -> dict:
    """Run one training; returns the summary written beside the selected weights (``<run>/policy.json``)."""
    torch.set_num_threads(cfg.torch_threads)
    name = cfg.name or f"{cfg.preset}-s{cfg.seed}-{time.strftime('%Y%m%d-%H%M%S')}"
    run_dir = Path(cfg.out) / name
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "config.json").write_text(json.dumps(dataclasses.asdict(cfg), indent=2) + "\n")
    t0 = time.monotonic()
    env = DummyVecEnv([lambda: make_env(cfg)])
    model = build_model(cfg, env)
    demos = add_demonstrations(model, cfg.demo_episodes) if cfg.demo_episodes else 0
    log = TrainingLog(cfg, run_dir, t0)
    try:
        model.learn(total_timesteps=cfg.episodes * 30, callback=log)
        log.validate()
    finally:
        log.close()
    wall = time.monotonic() - t0
    policy = current_policy(model, cfg)
    policy.net.load_state_dict(torch.load(run_dir / "best.pt", weights_only=True))
    env.close()
    test_env = make_env(cfg)
    test = run_episodes(test_env, dqn_actor(policy), list(TEST_SEEDS)[: cfg.test_episodes])
    test_env.close()
    summary = {
        "network": network_params((cfg.image_size,) * 2, cfg.channels, cfg.features_dim),
        "config": dataclasses.asdict(cfg),
        "run": name,
        "train_wall_s": round(wall, 1),
        "timesteps": int(model.num_timesteps),
        "episodes": log.episodes,
        "updates": int(model._n_updates),
        "demo_transitions": demos,
        "selected": log.best,
        "validation_seeds": f"{VALIDATION_SEEDS.start}-{VALIDATION_SEEDS.start + cfg.validation_episodes - 1}",
        "heldout": {
            **dataclasses.asdict(test),
            "seeds": f"{TEST_SEEDS.start}-{TEST_SEEDS.start + cfg.test_episodes - 1}",
        },
        "versions": {"torch": torch.__version__, "stable_baselines3": stable_baselines3.__version__},
    }
    save_policy(run_dir / "policy.pt", policy.net.state_dict(), summary)
    plot_curves(run_dir, f"DQN navigate, preset {cfg.preset}: held-out success {test.success_rate:.0%}")
    return summary


def config_from_args(argv: list[str] | None = None) -> tuple[TrainConfig, argparse.Namespace]:
    """CLI flags for every TrainConfig field, applied over the chosen preset."""
    ap = argparse.ArgumentParser(prog="python -m policies.train_navigate", description=__doc__.split("\n\n")[0])
    ap.add_argument("--preset", choices=[p for p in PRESETS if p != "smoke"], default="default")
    ap.add_argument("--smoke", action="store_true", help="a tiny step budget (seconds), for tests")
    ap.add_argument("--ship", action="store_true", help="copy the selected policy to " + str(SHIPPED))
    ap.add_argument("--ship-from", metavar="RUN_DIR", help="ship a finished run's selected policy; no training")
    for f in dataclasses.fields(TrainConfig):
        if f.name == "preset":
            continue
        kind = type(f.default) if f.default is not dataclasses.MISSING else str
        if kind is tuple:
            ap.add_argument(f"--{f.name.replace('_', '-')}", type=float if "probs" in f.name else int, nargs="+")
        else:
            ap.add_argument(f"--{f.name.replace('_', '-')}", type=kind)
    args = ap.parse_args(argv)
    values = {**PRESETS[args.preset], **(PRESETS["smoke"] if args.smoke else {}), "preset": args.preset}
    for f in dataclasses.fields(TrainConfig):
        given = getattr(args, f.name, None)
        if given is not None and f.name != "preset":
            values[f.name] = tuple(given) if isinstance(given, list) else given
    return TrainConfig(**values), args


def ship(run_dir: Path) -> Path:
    """Copy a finished run's selected policy (weights + JSON as training wrote them) to SHIPPED."""
    policy_pt = Path(run_dir) / "policy.pt"
    meta = json.loads(policy_pt.with_suffix(".json").read_text())
    return save_policy(SHIPPED, torch.load(policy_pt, weights_only=True), meta)


def main(argv: list[str] | None = None) -> int:
    cfg, options = config_from_args(argv)
    if options.ship_from:
        print(f"shipped {ship(Path(options.ship_from))}")
        return 0
    summary = train(cfg)
    print(
        json.dumps(
            {k: summary[k] for k in ("run", "train_wall_s", "timesteps", "episodes", "selected", "heldout")}, indent=2
        )
    )
    if options.ship:
        print(f"shipped {ship(Path(cfg.out) / summary['run'])}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
