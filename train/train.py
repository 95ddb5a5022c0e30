"""Trains the vehicle detector from scratch on the training images of
train/split.txt (aerial-cars-dev less its held-out images; minsk-dji0005 is
held out whole) and writes a checkpoint.

    python train/train.py --out /work/train-out/vehicles.pt [--steps N] [--seed S]

Deterministic: a fixed seed for numpy and torch, one thread (--threads;
on this 2-core machine shared with other work a step cost 0.22 CPU seconds
with one thread and 1.34 with two, the second thread mostly waiting),
torch.use_deterministic_algorithms(True), samples made in the main process
in a fixed order.
"""
import argparse
import json
import math
import os
import resource
import sys
import time

import cv2
import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import augment  # noqa: E402
from model import VehicleNet  # noqa: E402


def focal_loss(logit, hm):
    """CenterNet's penalty-reduced focal loss, per vehicle."""
    p = torch.sigmoid(logit).clamp(1e-4, 1 - 1e-4)
    pos = hm.eq(1).float()
    neg = 1.0 - pos
    pos_loss = torch.log(p) * (1 - p) ** 2 * pos
    neg_loss = torch.log(1 - p) * p ** 2 * (1 - hm) ** 4 * neg
    n = pos.sum().clamp(min=1.0)
    return -(pos_loss.sum() + neg_loss.sum()) / n


def batch(sampler, n, size):
    imgs, hms, offs, lszs, wts = [], [], [], [], []
    for _ in range(n):
        img, boxes = sampler.sample()
        hm, off, lsz, wt = augment.targets(boxes, size)
        imgs.append(img.transpose(2, 0, 1))
        hms.append(hm[None])
        offs.append(off)
        lszs.append(lsz)
        wts.append(wt[None])
    x = torch.from_numpy(np.stack(imgs)).float().div_(255.0)
    return (x, torch.from_numpy(np.stack(hms)), torch.from_numpy(np.stack(offs)),
            torch.from_numpy(np.stack(lszs)), torch.from_numpy(np.stack(wts)))


def cpu_seconds():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True, help="checkpoint to write (.pt)")
    ap.add_argument("--data", default=None, help="the shared data folder")
    ap.add_argument("--steps", type=int, default=2800)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--size", type=int, default=192, help="training crop side")
    ap.add_argument("--lr", type=float, default=4e-3)
    ap.add_argument("--seed", type=int, default=20261217)
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args()

    t_wall, t_cpu = time.time(), cpu_seconds()
    torch.manual_seed(a.seed)
    np.random.seed(a.seed)
    torch.set_num_threads(a.threads)
    torch.set_num_interop_threads(1)
    torch.use_deterministic_algorithms(True)
    cv2.setNumThreads(1)

    images = augment.load_training_images(a.data)
    if not images:
        sys.exit("no training images under %s" % (a.data or "../shared/data"))
    print("training images: %d (%s)" % (len(images), ", ".join(
        "%s %d" % (k, sum(im.kind == k for im in images))
        for k in sorted({im.kind for im in images}))), flush=True)
    sampler = augment.Sampler(images, a.size, a.seed)

    net = VehicleNet().to(memory_format=torch.channels_last)
    decay = [p for n, p in net.named_parameters() if p.ndim > 1]
    no_decay = [p for n, p in net.named_parameters() if p.ndim <= 1]
    opt = torch.optim.AdamW([{"params": decay, "weight_decay": 5e-4},
                             {"params": no_decay, "weight_decay": 0.0}], lr=a.lr)
    warm = min(200, a.steps // 10)

    def lr_at(step):
        if step < warm:
            return a.lr * (step + 1) / warm
        q = (step - warm) / max(1, a.steps - warm)
        return a.lr * (0.02 + 0.98 * 0.5 * (1 + math.cos(math.pi * q)))

    net.train()
    log = []
    run = None
    for step in range(a.steps):
        for g in opt.param_groups:
            g["lr"] = lr_at(step)
        x, hm, off, lsz, wt = batch(sampler, a.batch, a.size)
        logit, poff, plsz = net(x.contiguous(memory_format=torch.channels_last))
        l_hm = focal_loss(logit, hm)
        wsum = wt.sum().clamp(min=1.0)
        l_off = (torch.abs(poff - off) * wt).sum() / wsum
        l_sz = (torch.abs(plsz - lsz) * wt).sum() / wsum
        loss = l_hm + l_off + l_sz
        opt.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(net.parameters(), 10.0)
        opt.step()
        v = np.array([loss.item(), l_hm.item(), l_off.item(), l_sz.item()])
        run = v if run is None else 0.98 * run + 0.02 * v
        if step % 20 == 0 or step == a.steps - 1:
            e = {"step": step, "loss": round(float(run[0]), 4), "heatmap": round(float(run[1]), 4),
                 "offset": round(float(run[2]), 4), "size": round(float(run[3]), 4),
                 "lr": round(lr_at(step), 6), "wall_s": round(time.time() - t_wall, 1),
                 "cpu_s": round(cpu_seconds() - t_cpu, 1)}
            log.append(e)
            print(json.dumps(e), flush=True)

    net.eval()
    info = {"steps": a.steps, "batch": a.batch, "size": a.size, "lr": a.lr, "seed": a.seed,
            "threads": a.threads, "wall_s": round(time.time() - t_wall, 1),
            "cpu_s": round(cpu_seconds() - t_cpu, 1), "torch": torch.__version__,
            "training_images": [im.name for im in images]}
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    torch.save({"model": net.state_dict(), "arch": {}, "info": info, "log": log}, a.out)
    print(json.dumps({k: v for k, v in info.items() if k != "training_images"}), flush=True)


if __name__ == "__main__":
    main()
