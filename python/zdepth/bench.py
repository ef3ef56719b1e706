"""The twin as a speed peer (issue 27): times DepthNet and ConfidenceNet of zdepth.model with
zdepth.loss, on random images, and prints one JSON line, so that benchmarks/compare_pytorch.sh
can set it against build/benchmarks/trainer_benchmark row by row.

    PYTHONPATH=python /usr/bin/python3 -m zdepth.bench fwd   --h 256 --w 512 --batch 1
    PYTHONPATH=python /usr/bin/python3 -m zdepth.bench fwdc  --h 256 --w 512 --batch 1
    PYTHONPATH=python /usr/bin/python3 -m zdepth.bench train --h 256 --w 512 --batch 4 --loss mean
    PYTHONPATH=python /usr/bin/python3 -m zdepth.bench train --h 256 --w 512 --batch 4 --loss paper --with-conf

The modes and flags are those of the earlier peer (../shared/bench/depthnet_torch.py), so the
two take the same arguments; the rows they pair with ours:
  fwd                          DepthNet inference                 (trainer_benchmark --mode fwd)
  fwdc                         DepthNet + ConfidenceNet inference (--mode fwdc)
  train --loss mean            DepthNet forward, backward of the mean of the 4 scales' outputs
                               and Adam: the network alone        (--mode train)
  train --loss paper --with-conf
                               the Trainer's step: Eq. 2 (zncc) at 4 scales and both views on
                               DepthNet, Eq. 9 on ConfidenceNet, Adam on both (--mode step)
The step is zdepth.loss.training_step_loss, the function whose gradient python/tests checks
against the C++ backward, so this peer times the same computation as ours.

Output keys: median_s, min_s, times (each timed step), imgs_per_s, peak_rss_MB (the process's
maximum resident set), self_cores / other_cores (CPU time of this process / of everything else
during the timed steps, in cores: other_cores > 0.1 means the machine was not idle), torch.
"""

import argparse
import json
import os
import resource
import statistics
import sys
import time

import torch

from . import loss as zl
from . import model as zm


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="python3 -m zdepth.bench", description=__doc__.split("\n\n")[0])
    ap.add_argument("mode", choices=["fwd", "fwdc", "train"])
    ap.add_argument("--h", type=int, default=256, help="input height (a multiple of 128)")
    ap.add_argument("--w", type=int, default=512, help="input width (a multiple of 128)")
    ap.add_argument("--batch", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2, help="torch.set_num_threads")
    ap.add_argument("--warm", type=int, default=3, help="untimed steps first")
    ap.add_argument("--reps", type=int, default=7, help="timed steps")
    ap.add_argument("--net", choices=list(zm.SIZES), default="paper")
    ap.add_argument("--loss", choices=["mean", "paper"], default="mean",
                    help="train: 'mean' (the network alone) or 'paper' (Eq. 2 with zncc)")
    ap.add_argument("--with-conf", action="store_true",
                    help="train: also ConfidenceNet (Eq. 9 with --loss paper; its mean with --loss mean)")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    if a.h <= 0 or a.w <= 0 or a.h % 128 or a.w % 128:
        ap.error(f"--h and --w must be positive multiples of 128, got {a.w}x{a.h}")
    if a.batch < 1 or a.threads < 1 or a.warm < 0 or a.reps < 1:
        ap.error("--batch, --threads and --reps must be >= 1, --warm >= 0")
    return a


def busy_ticks():
    """All CPUs' busy time since boot, in clock ticks (/proc/stat: user .. steal, not idle/iowait)."""
    fields = [int(v) for v in open("/proc/stat").readline().split()[1:9]]
    return sum(fields) - fields[3] - fields[4]


def time_steps(step, warm, reps):
    """Each timed step's seconds, and the cores this process and the others used meanwhile."""
    for _ in range(warm):
        step()
    hz = os.sysconf("SC_CLK_TCK")
    ticks0, cpu0, wall0 = busy_ticks(), os.times(), time.perf_counter()
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        step()
        times.append(time.perf_counter() - t0)
    wall = time.perf_counter() - wall0
    cpu1 = os.times()
    own = (cpu1.user - cpu0.user) + (cpu1.system - cpu0.system)
    others = (busy_ticks() - ticks0) / hz - own
    return times, round(own / wall, 2), round(max(others, 0.0) / wall, 2)


def make_step(a, depth, conf, left, right):
    if a.mode in ("fwd", "fwdc"):
        depth.eval()
        conf.eval()

        def infer():
            with torch.no_grad():
                depth(left)
                if a.mode == "fwdc":
                    conf(left)
        return infer

    params = list(depth.parameters()) + (list(conf.parameters()) if a.with_conf else [])
    adam = torch.optim.Adam(params, lr=1e-4)
    options = zl.LossOptions(loss="zncc")

    def train():
        adam.zero_grad(set_to_none=True)
        if a.loss == "paper":
            total = zl.training_step_loss(depth, conf, left, right, options, train_confidence=a.with_conf)["total"]
        else:
            total = sum(d.mean() for d in depth(left))
            if a.with_conf:
                total = total + conf(left).mean()
        total.backward()
        adam.step()
    return train


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    depth, conf = zm.make_networks(a.net)
    left = torch.rand(a.batch, 3, a.h, a.w)
    right = torch.rand(a.batch, 3, a.h, a.w)
    times, own, others = time_steps(make_step(a, depth, conf, left, right), a.warm, a.reps)
    median = statistics.median(times)
    print(json.dumps({
        "peer": "zdepth.bench", "mode": a.mode, "net": a.net, "W": a.w, "H": a.h, "batch": a.batch,
        "threads": torch.get_num_threads(), "loss": a.loss if a.mode == "train" else None,
        "with_conf": a.with_conf, "median_s": round(median, 4), "min_s": round(min(times), 4),
        "times": [round(t, 4) for t in times], "imgs_per_s": round(a.batch / median, 3),
        "peak_rss_MB": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1),
        "self_cores": own, "other_cores": others, "torch": torch.__version__}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
