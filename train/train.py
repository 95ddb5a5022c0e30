"""Trains the vehicle detector from scratch on the training images of
train/split.txt (aerial-cars-dev and minsk-dji0005 less their held-out
images), and with --synthetic on train/scenegen.py's frames too, and writes a
checkpoint.

    python train/train.py --out /work/train-out/vehicles.pt [--synthetic DIR]
        [--steps N] [--seed S] [--ema DECAY]

Deterministic: a fixed seed for numpy and torch, one torch thread
(--threads; on this 2-core machine shared with other work a step cost 0.22
CPU seconds with one thread and 1.34 with two, the second thread mostly
waiting), torch.use_deterministic_algorithms(True).  The samples are made by
one sampler in a fixed order, either in the main process (--workers 0) or in
one worker process (--workers 1, the default) that makes the next batches
while the net trains on this one: the same batches in the same order either
way, so the same weights.

With --ema the checkpoint's model is an exponential moving average of the
weights over the run (Polyak averaging, as YOLOv5's and YOLOX's trainers
keep one), the last step's weights kept beside it as model_raw
(export.py --raw): the average only reads the net, so both come from the
same run and model_raw is exactly the model the same run without --ema
writes.
"""
import argparse
import hashlib
import json
import math
import multiprocessing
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


def batch_np(sampler, n, size):
    imgs, hms, offs, lszs, wts = [], [], [], [], []
    for _ in range(n):
        img, boxes = sampler.sample()
        hm, off, lsz, wt = augment.targets(boxes, size)
        imgs.append(img.transpose(2, 0, 1))
        hms.append(hm[None])
        offs.append(off)
        lszs.append(lsz)
        wts.append(wt[None])
    return np.stack(imgs), np.stack(hms), np.stack(offs), np.stack(lszs), np.stack(wts)


def to_torch(b):
    x = torch.from_numpy(b[0]).float().div_(255.0)
    return (x,) + tuple(torch.from_numpy(v) for v in b[1:])


def produce(sampler, n, size, steps, queue):
    """The worker process: every batch of the run, in order."""
    cv2.setNumThreads(1)
    for _ in range(steps):
        queue.put(batch_np(sampler, n, size))


def batches(sampler, n, size, steps, workers):
    """The run's batches in order, made here or by one worker process (the
    same sampler state either way: the worker is forked from this one)."""
    if workers == 0:
        for _ in range(steps):
            yield to_torch(batch_np(sampler, n, size))
        return
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue(maxsize=6)
    proc = ctx.Process(target=produce, args=(sampler, n, size, steps, queue), daemon=True)
    proc.start()
    try:
        for _ in range(steps):
            yield to_torch(queue.get())
    finally:
        proc.join(timeout=10)
        if proc.is_alive():
            proc.terminate()
            proc.join()


def ema_update(ema, net, decay, step):
    """One step of the moving average: the decay ramps up from 0.5 over the
    first steps ((1 + step) / (10 + step)) so that the random start is soon
    forgotten; running statistics are averaged as the weights are, the
    batch counter copied.  It reads the net and changes only ema, so training
    follows the same path with or without it."""
    d = min(decay, (1.0 + step) / (10.0 + step))
    with torch.no_grad():
        for k, v in net.state_dict().items():
            if v.dtype.is_floating_point:
                ema[k].mul_(d).add_(v.detach(), alpha=1.0 - d)
            else:
                ema[k].copy_(v)


def cpu_seconds():
    """CPU seconds of this process and of its finished worker."""
    t = 0.0
    for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN):
        r = resource.getrusage(who)
        t += r.ru_utime + r.ru_stime
    return t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True, help="checkpoint to write (.pt)")
    ap.add_argument("--data", default=None, help="the shared data folder")
    ap.add_argument("--synthetic", default=None,
                    help="a folder of train/scenegen.py's images, trained on too")
    ap.add_argument("--hard-negatives", default=None,
                    help="a file of train/mine.py: crops centred on its hard "
                         "negatives too (augment.HARD_SHARE)")
    ap.add_argument("--large-weight", type=float, default=1.0,
                    help="weight of a truck, bus or minibus against a car's 1 "
                         "in choosing the vehicle a crop is centred near")
    ap.add_argument("--steps", type=int, default=18000)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--size", type=int, default=192, help="training crop side")
    ap.add_argument("--lr", type=float, default=4e-3)
    ap.add_argument("--seed", type=int, default=20261217)
    ap.add_argument("--ema", type=float, default=0.0,
                    help="decay of an exponential moving average of the weights "
                         "(and batch-norm statistics), written as the model, the "
                         "last step's weights beside it as model_raw; 0: none")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--workers", type=int, default=1, choices=(0, 1),
                    help="sampler processes beside the training one")
    ap.add_argument("--width", type=int, nargs=3, default=(32, 64, 96),
                    metavar=("C4", "C8", "C16"), help="channels at strides 4, 8, 16")
    a = ap.parse_args()

    t_wall, t_cpu = time.time(), cpu_seconds()
    torch.manual_seed(a.seed)
    np.random.seed(a.seed)
    torch.set_num_threads(a.threads)
    torch.set_num_interop_threads(1)
    torch.use_deterministic_algorithms(True)
    cv2.setNumThreads(1)

    images = augment.load_training_images(a.data, synthetic=a.synthetic)
    if not images:
        sys.exit("no training images under %s" % (a.data or "../shared/data"))
    print("training images: %d (%s)" % (len(images), ", ".join(
        "%s %d" % (k, sum(im.kind == k for im in images))
        for k in sorted({im.kind for im in images}))), flush=True)
    hard = {}
    if a.hard_negatives:
        hard = augment.load_hard_negatives(a.hard_negatives)
        names = {im.name for im in images}
        unknown = sorted(set(hard) - names)
        if unknown:
            sys.exit("%s: %d images are no training image (%s ...)"
                     % (a.hard_negatives, len(unknown), unknown[0]))
        print("hard negatives: %d on %d images (%s)" % (
            sum(len(v) for v in hard.values()), len(hard), a.hard_negatives), flush=True)
    sampler = augment.Sampler(images, a.size, a.seed, hard, a.large_weight)

    arch = {"c4": a.width[0], "c8": a.width[1], "c16": a.width[2]}
    net = VehicleNet(**arch).to(memory_format=torch.channels_last)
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

    ema = None
    if a.ema:
        if not 0.0 < a.ema < 1.0:
            sys.exit("--ema: a decay in (0, 1), not %g" % a.ema)
        ema = {k: v.detach().clone() for k, v in net.state_dict().items()}

    net.train()
    log = []
    run = None
    for step, (x, hm, off, lsz, wt) in enumerate(
            batches(sampler, a.batch, a.size, a.steps, a.workers)):
        for g in opt.param_groups:
            g["lr"] = lr_at(step)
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
        if ema is not None:
            ema_update(ema, net, a.ema, step)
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
            "threads": a.threads, "workers": a.workers, "arch": arch,
            "large_weight": a.large_weight, "ema": a.ema,
            "hard_negatives": (None if not a.hard_negatives else {
                "file": os.path.basename(a.hard_negatives),
                "md5": hashlib.md5(open(a.hard_negatives, "rb").read()).hexdigest(),
                "images": len(hard), "points": int(sum(len(v) for v in hard.values())),
                "vehicle_share": augment.VEHICLE_SHARE, "hard_share": augment.HARD_SHARE}),
            "wall_s": round(time.time() - t_wall, 1),
            "cpu_s": round(cpu_seconds() - t_cpu, 1), "torch": torch.__version__,
            "training_images": [im.name for im in images]}
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    ck = {"model": net.state_dict(), "arch": arch, "info": info, "log": log}
    if ema is not None:
        ck["model_raw"], ck["model"] = ck["model"], ema
    torch.save(ck, a.out)
    print(json.dumps({k: v for k, v in info.items() if k != "training_images"}), flush=True)


if __name__ == "__main__":
    main()
