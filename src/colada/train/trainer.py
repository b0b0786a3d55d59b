"""The one training loop every policy uses.

AdamW with separate backbone learning rate, grad-norm clipping, warmup + cosine (or constant)
schedule, seeding, a rich progress bar or a callback, validation loss, and periodic checkpoints
(safetensors + JSON metadata, never pickle) that `fit` resumes from.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import torch
from safetensors.torch import load_file, save_file

from colada.errors import ConfigError
from colada.io import atomic_path


class Sampler(Protocol):
    def sample(self, rng: np.random.Generator) -> dict[str, Any]: ...


class Trainable(Protocol):
    def compute_loss(self, batch: dict[str, Any]) -> tuple[torch.Tensor, dict[str, float]]: ...

    def named_parameters(self) -> Any: ...

    def train(self, mode: bool = True) -> Any: ...


@dataclass(frozen=True)
class TrainConfig:
    """Optimization recipe. Defaults follow ACT (AdamW, weight decay 1e-4, backbone lr 1e-5)."""

    steps: int = 2000
    batch_size: int = 32
    lr: float = 1e-4
    lr_backbone: float = 1e-5
    weight_decay: float = 1e-4
    grad_clip: float = 10.0
    schedule: str = "cosine"
    warmup_steps: int = 0
    min_lr_ratio: float = 0.1
    seed: int = 0
    val_every: int = 0  # 0: validate once at the end (when a validation set exists)
    val_batches: int = 4
    checkpoint_every: int = 0  # 0: no periodic checkpoints

    def __post_init__(self) -> None:
        if self.steps < 1:
            raise ConfigError(f"steps must be >= 1, got {self.steps}")
        if self.batch_size < 1:
            raise ConfigError(f"batch_size must be >= 1, got {self.batch_size}")
        if self.lr <= 0:
            raise ConfigError(f"lr must be > 0, got {self.lr}")
        if self.schedule not in ("cosine", "constant"):
            raise ConfigError(f"schedule must be 'cosine' or 'constant', got '{self.schedule}'")

    def lr_factor(self, step: int) -> float:
        if self.warmup_steps and step < self.warmup_steps:
            return (step + 1) / self.warmup_steps
        if self.schedule == "constant":
            return 1.0
        span = max(1, self.steps - self.warmup_steps)
        progress = min(1.0, (step - self.warmup_steps) / span)
        return self.min_lr_ratio + (1 - self.min_lr_ratio) * 0.5 * (
            1 + math.cos(math.pi * progress)
        )


@dataclass
class TrainResult:
    steps: int
    seconds: float
    losses: list[float] = field(default_factory=list)  # mean training loss per logging window
    val_losses: list[tuple[int, float]] = field(default_factory=list)
    resumed_from: int = 0

    @property
    def final_loss(self) -> float:
        return self.losses[-1] if self.losses else float("nan")

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


Progress = Callable[[int, int, float, float], None]  # (step, total, loss, eta_s)


def make_optimizer(groups: list[dict[str, Any]]) -> torch.optim.AdamW:
    """The optimizer `Trainer.fit` steps: AdamW over `groups` (each with its own lr), fused: one
    pass over each parameter instead of a dozen (7.7x faster for ResNet-18's 11.7M parameters on
    one CPU core), the same update."""
    return torch.optim.AdamW(groups, fused=True)


def train_step(
    model: Trainable,
    batch: dict[str, Any],
    optimizer: torch.optim.Optimizer,
    trainable: list[torch.nn.Parameter],
    grad_clip: float,
) -> torch.Tensor:
    """One optimizer step on `batch`; returns the (detached) loss. Raises on a non-finite loss."""
    loss, _ = model.compute_loss(batch)
    if not torch.isfinite(loss):
        raise ConfigError(f"training diverged: loss is {float(loss.detach())}")
    optimizer.zero_grad(set_to_none=True)
    loss.backward()
    if grad_clip > 0:
        torch.nn.utils.clip_grad_norm_(trainable, grad_clip)
    optimizer.step()
    return loss.detach()


def to_device(batch: dict[str, Any], device: torch.device) -> dict[str, Any]:
    """A batch's tensors on `device` (other values as they are)."""
    return {
        k: v.to(device, non_blocking=True) if isinstance(v, torch.Tensor) else v
        for k, v in batch.items()
    }


class Trainer:
    """Runs `config.steps` optimizer steps of `model.compute_loss` on batches from `sampler`."""

    def __init__(
        self,
        config: TrainConfig,
        device: torch.device | str = "cpu",
        *,
        progress: bool | Progress = True,
        description: str = "training",
        log_every: int = 25,
    ) -> None:
        self.config = config
        self.device = torch.device(device)
        self.progress = progress
        self.description = description
        self.log_every = log_every

    def fit(
        self,
        model: Trainable,
        param_groups: list[dict[str, Any]],
        sampler: Sampler,
        val_sampler: Sampler | None = None,
        checkpoint: str | Path | None = None,
    ) -> TrainResult:
        cfg = self.config
        names = {id(p): n for n, p in model.named_parameters()}
        groups = []
        for g in param_groups:
            params = [p for p in g["params"] if p.requires_grad]
            if not params:
                continue
            lr = cfg.lr_backbone if g.get("group") == "backbone" else cfg.lr
            groups.append(
                {"params": params, "lr": lr, "base_lr": lr, "weight_decay": cfg.weight_decay}
            )
        if not groups:
            raise ConfigError("nothing to train: no parameter requires a gradient")
        trainable = [p for g in groups for p in g["params"]]
        optimizer = make_optimizer(groups)

        torch.manual_seed(cfg.seed)
        rng = np.random.default_rng(cfg.seed)
        start = 0
        ckpt = Path(checkpoint) if checkpoint else None
        signature = self._signature(trainable, names)
        if ckpt is not None and ckpt.exists():
            start, rng = self._load_checkpoint(ckpt, trainable, names, optimizer, signature)

        result = TrainResult(steps=cfg.steps, seconds=0.0, resumed_from=start)
        model.train()
        t0 = time.perf_counter()
        window: list[float] = []
        bar = self._bar()
        task = bar.add_task(self.description, total=cfg.steps, completed=start) if bar else None
        try:
            for step in range(start, cfg.steps):
                for g in optimizer.param_groups:
                    g["lr"] = g["base_lr"] * cfg.lr_factor(step)
                batch = to_device(sampler.sample(rng), self.device)
                try:
                    loss = train_step(model, batch, optimizer, trainable, cfg.grad_clip)
                except ConfigError as e:
                    raise ConfigError(f"{e} at step {step}") from None
                window.append(float(loss))
                done = step + 1
                if done % self.log_every == 0 or done == cfg.steps:
                    result.losses.append(float(np.mean(window)))
                    window = []
                if (
                    val_sampler is not None
                    and cfg.val_every
                    and done % cfg.val_every == 0
                    and done < cfg.steps
                ):
                    result.val_losses.append((done, self.validate(model, val_sampler)))
                if (
                    ckpt is not None
                    and cfg.checkpoint_every
                    and done % cfg.checkpoint_every == 0
                    and done < cfg.steps
                ):
                    self._save_checkpoint(ckpt, done, trainable, names, optimizer, rng, signature)
                elapsed = time.perf_counter() - t0
                eta = elapsed / max(1, done - start) * (cfg.steps - done)
                if bar is not None and task is not None:
                    bar.update(
                        task,
                        completed=done,
                        description=f"{self.description} loss {window[-1] if window else result.losses[-1]:.3f}",
                    )
                elif callable(self.progress):
                    self.progress(done, cfg.steps, float(loss), eta)
        finally:
            if bar is not None:
                bar.stop()
        if val_sampler is not None:
            result.val_losses.append((cfg.steps, self.validate(model, val_sampler)))
        result.seconds = time.perf_counter() - t0
        if ckpt is not None and ckpt.exists():
            ckpt.unlink()  # the run finished; its result is what the caller keeps
        model.train(False)
        return result

    def validate(self, model: Trainable, sampler: Sampler) -> float:
        """Mean loss over `val_batches` fixed batches, without gradients or dropout."""
        rng = np.random.default_rng(self.config.seed + 1)
        state = torch.get_rng_state()
        model.train(False)
        losses = []
        with torch.no_grad():
            for _ in range(self.config.val_batches):
                loss, _ = model.compute_loss(to_device(sampler.sample(rng), self.device))
                losses.append(float(loss))
        torch.set_rng_state(state)
        model.train(True)
        return float(np.mean(losses))

    # -- progress -------------------------------------------------------------------------
    def _bar(self) -> Any:
        if self.progress is not True:
            return None
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        bar = Progress(
            TextColumn("{task.description}"),
            BarColumn(),
            TextColumn("{task.completed}/{task.total}"),
            TimeRemainingColumn(),
            transient=True,
        )
        bar.start()
        return bar

    # -- checkpoints ----------------------------------------------------------------------
    @staticmethod
    def _signature(trainable: list[torch.nn.Parameter], names: dict[int, str]) -> str:
        return json.dumps([[names[id(p)], list(p.shape)] for p in trainable])

    def _save_checkpoint(
        self,
        path: Path,
        step: int,
        trainable: list[torch.nn.Parameter],
        names: dict[int, str],
        optimizer: torch.optim.Optimizer,
        rng: np.random.Generator,
        signature: str,
    ) -> None:
        tensors: dict[str, torch.Tensor] = {}
        steps: dict[str, float] = {}
        for p in trainable:
            n = names[id(p)]
            tensors[f"param/{n}"] = p.detach().cpu().contiguous()
            st = optimizer.state.get(p, {})
            if "exp_avg" in st:
                tensors[f"exp_avg/{n}"] = st["exp_avg"].cpu().contiguous()
                tensors[f"exp_avg_sq/{n}"] = st["exp_avg_sq"].cpu().contiguous()
                steps[n] = float(st["step"])
        tensors["torch_rng"] = torch.get_rng_state()
        meta = {
            "step": str(step),
            "signature": signature,
            "adam_steps": json.dumps(steps),
            "numpy_rng": json.dumps(rng.bit_generator.state),
            "config": json.dumps(asdict(self.config)),
        }
        with atomic_path(path) as tmp:
            save_file(tensors, str(tmp), metadata=meta)

    def _load_checkpoint(
        self,
        path: Path,
        trainable: list[torch.nn.Parameter],
        names: dict[int, str],
        optimizer: torch.optim.Optimizer,
        signature: str,
    ) -> tuple[int, np.random.Generator]:
        from safetensors import safe_open

        with safe_open(str(path), framework="pt") as f:
            meta = f.metadata() or {}
        if meta.get("signature") != signature:
            raise ConfigError(
                f"{path}: checkpoint belongs to a different model or skill; delete it to start over"
            )
        tensors = load_file(str(path))
        steps = json.loads(meta["adam_steps"])
        with torch.no_grad():
            for p in trainable:
                n = names[id(p)]
                p.copy_(tensors[f"param/{n}"])
                if n in steps:
                    optimizer.state[p] = {
                        "step": torch.tensor(steps[n]),
                        "exp_avg": tensors[f"exp_avg/{n}"].to(p.device),
                        "exp_avg_sq": tensors[f"exp_avg_sq/{n}"].to(p.device),
                    }
        torch.set_rng_state(tensors["torch_rng"])
        rng = np.random.default_rng()
        rng.bit_generator.state = json.loads(meta["numpy_rng"])
        return int(meta["step"]), rng


def resolve_device(device: str = "auto") -> torch.device:
    """ "auto" picks CUDA when present, else CPU."""
    if device == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    try:
        dev = torch.device(device)
    except RuntimeError:
        raise ConfigError(f"unknown device '{device}' (use auto, cpu or cuda[:N])") from None
    if dev.type == "cuda" and not torch.cuda.is_available():
        raise ConfigError("device 'cuda' requested but CUDA is not available")
    return dev
