"""``python3 -m zdepth.predict``: build/experiments/predict's list mode in PyTorch.

    PYTHONPATH=python python3 -m zdepth.predict --checkpoint RUN/checkpoints/best.ckpt \\
        --data_path D --filenames_file F --out DIR [--batch_size 4]

The same preprocessing and post-processing as ``experiments/predict/main.cpp``:

* each listed left image decoded by OpenCV (``cv2.imread``, BGR, 8 bit), to RGB float in
  [0, 1] (``src/image/cv_convert.cpp``), then area-resized per channel to the run's input
  size (``cv2.INTER_AREA``, ``src/image/pyramid.cpp``; bilinear when enlarging);
* DepthNet on the image and its mirror image; ``disparities.npy`` is the left-view channel
  of scale 0 of the image, ``disparities_pp.npy`` monodepth's post-processing of it with the
  mirror's (``src/inference/disparity_post_process.cpp``);
* ``confidences.npy``: ConfidenceNet on the image (when the run trained it);
* ``pm_confidences.npy``: 1 - L_PM of the left view at full network resolution with the
  listed right image, the predicted disparity, the run's full-scale patch size and the ZNCC
  regularisation 1e-6 (``src/inference/patch_matching_confidence.h``).

Every file is (N, H, W) float32 at the network's input size, as the C++ writes it.
"""

import argparse
import os
import sys

import numpy as np
import torch

from . import checkpoint as ck
from . import loss as zl
from . import model as zm


def read_list(data_path, filenames_file):
    pairs = []
    with open(filenames_file) as f:
        for number, line in enumerate(f, 1):
            fields = line.split()
            if not fields:
                continue
            if len(fields) < 2:
                raise ValueError(f"{filenames_file}:{number}: need '<left> <right>'")
            pairs.append((os.path.join(data_path, fields[0]), os.path.join(data_path, fields[1])))
    if not pairs:
        raise ValueError(f"{filenames_file}: no pairs")
    return pairs


def load_image(path, width, height):
    """(3, height, width) float32 RGB in [0, 1], as LoadImageFile + ResizeArea."""
    import cv2

    bgr = cv2.imread(path, cv2.IMREAD_COLOR)
    if bgr is None:
        raise ValueError(f"cannot read image '{path}'")
    rgb = (bgr.astype(np.float32) * np.float32(1.0 / 255.0))[:, :, ::-1]
    shrink = width <= rgb.shape[1] and height <= rgb.shape[0]
    interpolation = cv2.INTER_AREA if shrink else cv2.INTER_LINEAR
    planes = [cv2.resize(np.ascontiguousarray(rgb[:, :, c]), (width, height), interpolation=interpolation)
              for c in range(3)]
    return np.stack(planes, 0)


def post_process(d, d_flipped):
    """monodepth's post-processing of (H, W) d with the disparity of the mirror image."""
    width = d.shape[-1]
    u = np.arange(width, dtype=np.float64) / max(width - 1, 1)
    a = 1.0 - np.clip(20.0 * (u - 0.05), 0.0, 1.0)
    b = a[::-1]
    mirrored = d_flipped[..., ::-1].astype(np.float64)
    direct = d.astype(np.float64)
    return (b * direct + a * mirrored + (1.0 - a - b) * 0.5 * (direct + mirrored)).astype(np.float32)


def predict(args):
    c = ck.read_checkpoint(args.checkpoint)
    record = ck.parse_metadata(c.metadata) or {}
    size = ck.network_size_of(c)
    width = int(record["option.input_width"]) if "option.input_width" in record else int(record["input_width"])
    height = int(record["option.input_height"]) if "option.input_height" in record else int(record["input_height"])
    trained_confidence = record.get("option.train_confidence", record.get("train_confidence", "true")) == "true"
    patches = record.get("option.patch_sizes", record.get("patch_sizes", "5,5,7,9"))
    patch = int(patches.split(",")[0])
    depth, conf = zm.make_networks(size)
    ck.load_into((depth, conf), c)
    depth.eval()
    conf.eval()
    pairs = read_list(args.data_path, args.filenames_file)
    out = {"disparities": [], "disparities_pp": [], "confidences": [], "pm_confidences": []}
    torch.set_num_threads(args.threads)
    with torch.no_grad():
        for first in range(0, len(pairs), args.batch_size):
            batch = pairs[first:first + args.batch_size]
            images = torch.from_numpy(np.stack([load_image(l, width, height) for l, _ in batch], 0))
            rights = torch.from_numpy(np.stack([load_image(r, width, height) for _, r in batch], 0))
            both = torch.cat([images, torch.flip(images, dims=[3])], 0)
            d0 = depth(both)[0][:, 0].numpy()
            n = len(batch)
            for k in range(n):
                out["disparities"].append(d0[k])
                out["disparities_pp"].append(post_process(d0[k], d0[n + k]))
            if trained_confidence:
                out["confidences"].extend(conf(images)[:, 0].numpy())
            p = torch.from_numpy(d0[:n])[:, None] * width
            grey_l = images.mean(1, keepdim=True)
            grey_r = rights.mean(1, keepdim=True)
            lpm = zl.patch_matching_map(grey_l, grey_r, p, -1.0, patch, zl.ZNCC_EPSILON)
            out["pm_confidences"].extend((1.0 - lpm[:, 0]).numpy())
            print(f"  {first + n} / {len(pairs)} images", flush=True)
    os.makedirs(args.out, exist_ok=True)
    for name, stack in out.items():
        if stack:
            np.save(os.path.join(args.out, name + ".npy"), np.stack(stack, 0).astype(np.float32))
    print(f"zdepth.predict: {len(pairs)} images, {size} net at {width}x{height}; wrote {args.out}")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m zdepth.predict", description=__doc__.split("\n")[0])
    parser.add_argument("--checkpoint", required=True, help="a train checkpoint")
    parser.add_argument("--data_path", required=True, help="data root of --filenames_file")
    parser.add_argument("--filenames_file", required=True, help="monodepth list: '<left> <right>' per line")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--batch_size", type=int, default=4, help="images per forward pass (each with its mirror)")
    parser.add_argument("--threads", type=int, default=2, help="torch threads")
    args = parser.parse_args(argv)
    if args.batch_size < 1 or args.threads < 1:
        parser.error("--batch_size and --threads must be >= 1")
    try:
        predict(args)
    except (ValueError, OSError) as e:
        print(f"zdepth.predict: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
