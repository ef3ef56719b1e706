"""``python3 -m zdepth.predict``: build/experiments/predict in PyTorch.

    PYTHONPATH=python python3 -m zdepth.predict --checkpoint RUN/checkpoints/best.ckpt \\
        --data_path D --filenames_file F --out DIR [--batch_size 4]
    PYTHONPATH=python python3 -m zdepth.predict --checkpoint C --image a.png b.png --out DIR

The same inputs, preprocessing, post-processing and outputs as ``experiments/predict/main.cpp``
with ``src/inference/predictor.cpp``:

* the networks, the input size and whether ConfidenceNet was trained come from the
  checkpoint's training-run record (option.net, option.input_width / input_height,
  option.train_confidence == "true"); a checkpoint without one is refused, as the C++ does;
* each image is decoded by OpenCV (``cv2.imread(IMREAD_COLOR)``: 3 channels, 8 bit), made
  RGB float in [0, 1] (``src/image/cv_convert.cpp``: BGR -> RGB, x 1/255), then resized per
  channel to the run's input size (``src/image/pyramid.cpp`` ResizeArea: ``cv2.INTER_AREA``
  when shrinking in both directions, else ``cv2.INTER_LINEAR``); no other normalisation;
* DepthNet runs on each image and its mirror image; ``disparities.npy`` is the left-view
  channel of scale 0 of the image (a fraction of the width), ``disparities_pp.npy`` monodepth's
  post-processing with the mirror's (``src/inference/disparity_post_process.cpp``);
* ``confidences.npy``: ConfidenceNet on the image (only if the run trained it);
* ``pm_confidences.npy`` (list mode, unless --pm_confidence=false): 1 - L_PM of the left view
  at full network resolution with the listed right image (resized alike), the predicted
  disparity, the run's full-scale patch size and ZNCC eps 1e-6
  (``src/inference/patch_matching_confidence.cpp``), evaluated in float64 as the C++ does;
* ``depths.npy`` with --focal and --baseline: f B / (disparity x the image's original width),
  0 where the disparity is not positive.

Every file is (N, H, W) float32 at the network's input size ('<f4', C order), in the order of
the list. Not in the twin: the per-image PNGs (--pictures) and --kitti_calibration.
"""

import argparse
import os
import sys

import numpy as np
import torch

from . import checkpoint as ck
from . import loss as zl
from . import model as zm

IMAGE_EXTENSIONS = (".jpg", ".jpeg", ".png")  # src/kitti/file_list.h


def read_list(data_path, filenames_file):
    """(left, right) paths of a monodepth list: two fields per non-blank line, .jpg/.jpeg/.png
    (src/kitti/file_list.cpp), joined to data_path as ResolveDataPath (absolute paths kept)."""
    pairs = []
    with open(filenames_file, encoding="utf-8", errors="surrogateescape") as f:
        for number, line in enumerate(f, 1):
            fields = line.split()
            if not fields:
                continue
            if len(fields) != 2:
                raise ValueError(f"file list '{filenames_file}' line {number}: expected '<left> <right>', "
                                 f"got {len(fields)} fields")
            for p in fields:
                if not p.lower().endswith(IMAGE_EXTENSIONS):
                    raise ValueError(f"file list '{filenames_file}' line {number}: '{p}' is not a "
                                     ".jpg, .jpeg or .png path")
            pairs.append(tuple(os.path.join(data_path, p) for p in fields))
    if not pairs:
        raise ValueError(f"file list '{filenames_file}' has no entries")
    for pair in pairs:
        for path in pair:
            if not os.path.isfile(path):
                raise ValueError(f"file list '{filenames_file}': image '{path}' does not exist")
    return pairs


_SCALES = {np.dtype(np.uint8): 1.0 / 255.0, np.dtype(np.uint16): 1.0 / 65535.0, np.dtype(np.float32): 1.0}


def load_image(path, width, height):
    """((3, height, width) float32 RGB in [0, 1], the file's width): LoadImageFile + ResizeArea."""
    import cv2

    bgr = cv2.imread(path, cv2.IMREAD_COLOR)
    if bgr is None:
        raise ValueError(f"cannot read image '{path}'")
    if bgr.dtype not in _SCALES:
        raise ValueError(f"image '{path}': unsupported pixel type {bgr.dtype}")
    full_height, full_width = bgr.shape[:2]
    rgb = bgr.astype(np.float32) * np.float32(_SCALES[bgr.dtype])
    if rgb.ndim == 2:
        rgb = np.repeat(rgb[:, :, None], 3, axis=2)
    shrink = width <= full_width and height <= full_height
    interpolation = cv2.INTER_AREA if shrink else cv2.INTER_LINEAR
    # OpenCV stores B, G, R: plane c of the Image is channel 2 - c.
    planes = [cv2.resize(np.ascontiguousarray(rgb[:, :, 2 - c]), (width, height), interpolation=interpolation)
              for c in range(3)]
    return np.stack(planes, 0).astype(np.float32, copy=False), full_width


def post_process(d, d_flipped):
    """monodepth's post-processing of (H, W) d with the left disparity of the mirror image
    (PostProcessDisparity: the ramps in double, the result rounded to float32)."""
    width = d.shape[-1]
    u = np.arange(width, dtype=np.float64) / (width - 1) if width > 1 else np.zeros(width)
    a = 1.0 - np.clip(20.0 * (u - 0.05), 0.0, 1.0)
    b = a[::-1]
    mirrored = d_flipped[..., ::-1].astype(np.float64)
    direct = d.astype(np.float64)
    return (b * direct + a * mirrored + (1.0 - a - b) * 0.5 * (direct + mirrored)).astype(np.float32)


def pm_confidence(left, right, disparity, patch_size, epsilon=zl.ZNCC_EPSILON):
    """1 - L_PM (N, H, W) float32 of the left view: left, right (N, 3, H, W), disparity
    (N, H, W) width fractions (PatchMatchingConfidence, computed in float64)."""
    left = torch.as_tensor(left).double()
    right = torch.as_tensor(right).double()
    width = left.shape[-1]
    p = torch.as_tensor(disparity).double()[:, None] * width
    lpm = zl.patch_matching_map(left.mean(1, keepdim=True), right.mean(1, keepdim=True), p, -1.0, patch_size,
                                epsilon)
    return (1.0 - lpm[:, 0]).float().numpy()


def _networks(checkpoint):
    c = ck.read_checkpoint(checkpoint)
    if c.run_record is None:  # Predictor: DecodeRunRecord
        raise ck.CheckpointError(f"checkpoint '{checkpoint}' holds no training-run record (metadata format "
                                 f"must be '{ck.RUN_RECORD_FORMAT}')")
    ck.check_run_record(c.run_record, checkpoint)
    options = c.run_options()
    if options.get("net") not in zm.SIZES:
        raise ck.CheckpointError(f"checkpoint '{checkpoint}': its run record names no known --net")
    size = ck.network_size_of(c)
    for key in ("input_width", "input_height"):
        if key not in options:
            raise ck.CheckpointError(f"checkpoint '{checkpoint}': run record without '{key}'")
    width, height = int(options["input_width"]), int(options["input_height"])
    has_confidence = options.get("train_confidence") == "true"
    depth, conf = zm.make_networks(size)
    ck.load_into((depth, conf), c)  # both networks, as Predictor's LoadCheckpoint (no Adam)
    depth.eval()
    conf.eval()
    return options, size, width, height, has_confidence, depth, conf


def predict(args):
    options, size, width, height, has_confidence, depth, conf = _networks(args.checkpoint)
    if args.filenames_file:
        pairs = read_list(args.data_path, args.filenames_file)
    else:
        pairs = []
        for p in args.image:
            if not os.path.isfile(p):
                raise ValueError(f"image '{p}' does not exist")
            pairs.append((p, None))
    with_pm = bool(args.filenames_file) and args.pm_confidence
    patch = None
    if with_pm:
        if "patch_sizes" not in options:
            raise ValueError("--checkpoint: the run record has no patch_sizes")
        patch = int(options["patch_sizes"].split(",")[0])
    with_depth = args.focal > 0.0
    names = ["disparities", "disparities_pp"] + (["confidences"] if has_confidence else []) + \
            (["pm_confidences"] if with_pm else []) + (["depths"] if with_depth else [])
    out = {name: [] for name in names}
    torch.set_num_threads(args.threads)
    print(f"zdepth.predict: {len(pairs)} images, {size} net at {width}x{height}, from '{args.checkpoint}'")
    with torch.no_grad():
        for first in range(0, len(pairs), args.batch_size):
            batch = pairs[first:first + args.batch_size]
            loaded = [load_image(l, width, height) for l, _ in batch]
            images = torch.from_numpy(np.stack([planes for planes, _ in loaded], 0))
            n = len(batch)
            # Items 0..n-1 the images, n..2n-1 their mirrors (Predictor::Predict).
            both = torch.cat([images, torch.flip(images, dims=[3])], 0)
            d0 = depth(both)[0][:, 0].numpy()  # (2n, H, W): scale 0, channel 0 (the left view)
            for k in range(n):
                out["disparities"].append(d0[k].copy())
                out["disparities_pp"].append(post_process(d0[k], d0[n + k]))
            if has_confidence:
                out["confidences"].extend(conf(images)[:, 0].numpy().copy())
            if with_pm:
                rights = np.stack([load_image(r, width, height)[0] for _, r in batch], 0)
                out["pm_confidences"].extend(pm_confidence(images.numpy(), rights, d0[:n], patch))
            if with_depth:
                fb = args.focal * args.baseline
                for k, (_, full_width) in enumerate(loaded):
                    d = d0[k]
                    scaled = (d * np.float32(full_width)).astype(np.float64)  # float x int in the C++
                    with np.errstate(divide="ignore"):
                        z = np.where(d > 0.0, fb / np.where(scaled > 0.0, scaled, 1.0), 0.0)
                    out["depths"].append(z.astype(np.float32))
            print(f"  {first + n} / {len(pairs)} images", flush=True)
    os.makedirs(args.out, exist_ok=True)
    for name in names:
        np.save(os.path.join(args.out, name + ".npy"), np.stack(out[name], 0).astype(np.float32))
    print(f"zdepth.predict: wrote {', '.join(n + '.npy' for n in names)} ({len(pairs)} x {height} x {width}) "
          f"to {args.out}")


def _bool(text):
    if text.lower() in ("true", "1", "yes"):
        return True
    if text.lower() in ("false", "0", "no"):
        return False
    raise argparse.ArgumentTypeError(f"expected true or false, got '{text}'")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m zdepth.predict", description=__doc__.split("\n")[0])
    parser.add_argument("--checkpoint", required=True, help="a train checkpoint (latest.ckpt or best.ckpt)")
    parser.add_argument("--data_path", default="", help="data root of --filenames_file")
    parser.add_argument("--filenames_file", default="", help="monodepth list: '<left> <right>' per line")
    parser.add_argument("--image", nargs="+", default=[], help="images to predict instead of a list")
    parser.add_argument("--out", required=True, help="output folder (created)")
    parser.add_argument("--batch_size", type=int, default=4, help="images per forward pass (each with its mirror)")
    parser.add_argument("--pm_confidence", type=_bool, nargs="?", const=True, default=True,
                        help="list mode: also write pm_confidences.npy (default true)")
    parser.add_argument("--focal", type=float, default=0.0, help="focal length in pixels of the original image")
    parser.add_argument("--baseline", type=float, default=0.0, help="stereo baseline in metres")
    parser.add_argument("--threads", type=int, default=2, help="torch threads")
    args = parser.parse_args(argv)
    # --image also takes comma-separated lists, as the C++ flag.
    args.image = [p for item in args.image for p in item.split(",") if p]
    if bool(args.filenames_file) == bool(args.image):
        parser.error("give either --data_path D --filenames_file F, or --image A.png ..., not both or neither")
    if args.batch_size < 1 or args.threads < 1:
        parser.error("--batch_size and --threads must be >= 1")
    if (args.focal != 0.0 or args.baseline != 0.0) and not (args.focal > 0.0 and args.baseline > 0.0
                                                              and np.isfinite(args.focal) and np.isfinite(args.baseline)):
        parser.error("--focal and --baseline must both be given and > 0")
    try:
        predict(args)
    except (ValueError, OSError, KeyError) as e:
        print(f"zdepth.predict: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
