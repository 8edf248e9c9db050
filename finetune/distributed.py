"""Sampling across machines with torch.distributed (gloo, CPU): ``torchrun ... -m k2p.cli finetune``.

Every rank runs its own workers and envs (env indices offset by rank, so no two ranks sample the
same episodes), computes its minibatch gradients, and the gradients are averaged across ranks
before each optimizer step; observation statistics are gathered from all ranks. The weights
start equal (the same seed) and stay equal. Rank 0 alone writes the run folder.
"""

from __future__ import annotations

import os

import torch
import torch.distributed as dist


class Distributed:
    def __init__(self) -> None:
        if not dist.is_initialized():
            dist.init_process_group("gloo")
        self.rank = dist.get_rank()
        self.world_size = dist.get_world_size()

    @staticmethod
    def requested() -> bool:
        """Started by torchrun with more than one process?"""
        return int(os.environ.get("WORLD_SIZE", "1")) > 1

    def average_gradients(self, params: list[torch.Tensor], finite: bool) -> bool:
        """All-reduce the gradients (mean); a step is taken only if every rank's was finite."""
        grads = [p.grad if p.grad is not None else torch.zeros_like(p) for p in params]
        flat = torch.cat([g.reshape(-1) for g in grads]) if finite else torch.zeros(sum(p.numel() for p in params))
        flag = torch.tensor([1.0 if finite and bool(torch.isfinite(flat).all()) else 0.0])
        dist.all_reduce(flag, op=dist.ReduceOp.MIN)
        dist.all_reduce(flat)
        flat /= self.world_size
        offset = 0
        for p in params:
            n = p.numel()
            p.grad = flat[offset : offset + n].view_as(p).clone()
            offset += n
        return bool(flag.item() == 1.0)

    def all_gather(self, x: torch.Tensor) -> torch.Tensor:
        """(T, N, ...) from every rank -> (T, world_size·N, ...)."""
        parts = [torch.zeros_like(x) for _ in range(self.world_size)]
        dist.all_gather(parts, x.contiguous())
        return torch.cat(parts, dim=1)

    def close(self) -> None:
        if dist.is_initialized():
            dist.destroy_process_group()
