"""The PyTorch twin against the C++ (issue 27), run by CTest (tests/CMakeLists.txt) as
``python3 -m pytest python/tests`` with ZDEPTH_BINARY_DIR set to the build tree.

* Round trip: a checkpoint of ``train`` read and written back, and through state dicts,
  is bit-identical.
* Forward: the twin's DepthNet and ConfidenceNet on the batch of ``step_gradients`` agree
  with the C++ outputs (float32 on both sides: 1e-5 relative per tensor, the norm of the
  difference over the norm).
* The whole step: autograd's gradient of L_total (Eq. 2 or its SSIM + L1 variant, 4 scales,
  both views) and of Eq. 9 for every parameter tensor of both networks agrees with the
  trainer's analytic backward (float32: 1e-4 relative per tensor), for every loss.
* Negative controls that must fail: one weight perturbed by 1e-3, and the C++ backward of
  one term run with its sign flipped.
"""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
import torch

from zdepth import checkpoint as ck
from zdepth import loss as zl
from zdepth import model as zm

BIN = Path(os.environ.get("ZDEPTH_BINARY_DIR", "build")) / "experiments"
FORWARD_BOUND = 1e-5
GRADIENT_BOUND = 1e-4


def run(*args):
    result = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    assert result.returncode == 0, f"{args[0]} failed:\n{result.stdout}\n{result.stderr}"
    return result.stdout


@pytest.fixture(scope="session")
def world(tmp_path_factory):
    """3 drives x 4 frames at 320x160 (png), one test drive: 6 training pairs."""
    out = tmp_path_factory.mktemp("world")
    run(BIN / "synthesize_kitti", "--out", out, "--drives", 3, "--test_drives", 1, "--frames", 4, "--width", 320,
        "--height", 160, "--format", "png", "--val_every", 4, "--stereo_frames", 0, "--threads", 2)
    return out


def train_run(world, out, loss="zncc", steps=3):
    run(BIN / "train", "--data_path", world, "--filenames_file", world / "splits/train_files.txt", "--net", "tiny",
        "--input_width", 256, "--input_height", 128, "--batch_size", 2, "--max_steps", steps, "--loss", loss,
        "--learning_rate", 1e-3, "--threads", 1, "--out", out)
    return out / "checkpoints/latest.ckpt"


def step(world, out, checkpoint, loss="zncc", flipped="none"):
    run(BIN / "step_gradients", "--checkpoint", checkpoint, "--net", "tiny", "--loss", loss, "--data_path", world,
        "--filenames_file", world / "splits/train_files.txt", "--input_width", 256, "--input_height", 128,
        "--batch_size", 2, "--flipped_backward", flipped, "--out", out)
    return out


def npy(path, shape=None):
    a = np.load(path)
    return a.reshape(shape) if shape is not None else a


def relative(a, b):
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    return float(np.linalg.norm(a - b) / max(np.linalg.norm(b), 1e-30))


def twin_step(out, loss, perturb=None):
    """The twin's forward and autograd gradients on step_gradients' batch and weights."""
    depth, conf = zm.make_networks("tiny")
    ck.load_into((depth, conf), ck.read_checkpoint(out / "weights.ckpt"))
    if perturb is not None:
        with torch.no_grad():
            perturb(depth)
    summary = json.loads((out / "summary.json").read_text())
    n, h, w = summary["batch"], summary["input_height"], summary["input_width"]
    left = torch.from_numpy(npy(out / "left.npy", (n, 3, h, w)))
    right = torch.from_numpy(npy(out / "right.npy", (n, 3, h, w)))
    disparities = depth(left)
    confidence = conf(left)
    pyramid = zl.build_pyramid(left, right)
    total, terms, lpm = zl.stereo_loss(pyramid, list(disparities), zl.LossOptions(loss=loss))
    l_conf = zl.confidence_loss(confidence, lpm)
    (total + l_conf).backward()
    return depth, conf, disparities, confidence, terms, total, l_conf, summary


def gradient_errors(out, depth, conf):
    """Per parameter tensor: relative difference of autograd's and the C++ gradient."""
    errors = {}
    for module, name in ((depth, "depth_gradients.npy"), (conf, "confidence_gradients.npy")):
        flat = npy(out / name).reshape(-1)
        offset = 0
        for key, p in module.named_parameters():
            count = p.numel()
            errors[key] = relative(p.grad.numpy().reshape(-1), flat[offset:offset + count])
            offset += count
        assert offset == flat.size
    return errors


def test_checkpoint_round_trip_is_bit_identical(world, tmp_path):
    path = train_run(world, tmp_path / "run")
    data = path.read_bytes()
    c = ck.read_checkpoint(path)
    assert ck.checkpoint_bytes(c) == data
    assert ck.checkpoint_bytes(ck.checkpoint_from(ck.state_dicts_from(c), c)) == data
    depth, conf = zm.make_networks("tiny")
    ck.load_into((depth, conf), c)
    rebuilt = ck.checkpoint_from({"depth_net": depth.state_dict(), "confidence_net": conf.state_dict()}, c)
    assert ck.checkpoint_bytes(rebuilt) == data
    # A one-byte change is refused (the file's hash).
    corrupt = bytearray(data)
    corrupt[len(corrupt) // 2] ^= 1
    with pytest.raises(ValueError):
        ck.parse_checkpoint(bytes(corrupt))


@pytest.mark.parametrize("loss", ["zncc", "l1", "ssim_l1"])
def test_forward_and_the_whole_steps_gradient_agree_with_the_cpp(world, tmp_path, loss):
    checkpoint = train_run(world, tmp_path / "run", loss)
    out = step(world, tmp_path / "step", checkpoint, loss)
    depth, conf, disparities, confidence, terms, total, l_conf, s = twin_step(out, loss)
    n, h, w = s["batch"], s["input_height"], s["input_width"]
    for k, d in enumerate(disparities):
        cpp = npy(out / f"disparity_{k}.npy", (n, 2, h >> k, w >> k))
        assert relative(d.detach().numpy(), cpp) < FORWARD_BOUND, f"disparity scale {k}"
    assert relative(confidence.detach().numpy(), npy(out / "confidence.npy", (n, 1, h, w))) < FORWARD_BOUND
    for t in ("pm", "vr", "ds", "dc", "ssim"):
        assert abs(float(terms[t]) - s["terms"][t]) <= 1e-5 * max(abs(s["terms"][t]), 1e-6), t
    assert abs(float(total) - s["terms"]["total"]) <= 1e-5 * abs(s["terms"]["total"])
    errors = gradient_errors(out, depth, conf)
    worst = max(errors, key=errors.get)
    print(f"{loss}: worst gradient tensor {worst}: {errors[worst]:.3g}")
    assert errors[worst] < GRADIENT_BOUND, errors


def test_a_perturbed_weight_is_caught(world, tmp_path):
    checkpoint = train_run(world, tmp_path / "run")
    out = step(world, tmp_path / "step", checkpoint)

    def perturb(depth):
        depth.enc1a.weight[0, 0, 3, 3] += 1e-3

    _, _, disparities, _, _, _, _, s = twin_step(out, "zncc", perturb)
    n, h, w = s["batch"], s["input_height"], s["input_width"]
    worst = max(relative(d.detach().numpy(), npy(out / f"disparity_{k}.npy", (n, 2, h >> k, w >> k)))
                for k, d in enumerate(disparities))
    assert worst > FORWARD_BOUND


@pytest.mark.parametrize("term", ["dc", "pm"])
def test_a_flipped_cpp_backward_is_caught(world, tmp_path, term):
    checkpoint = train_run(world, tmp_path / "run")
    out = step(world, tmp_path / "step", checkpoint, "zncc", flipped=term)
    depth, conf, *_ = twin_step(out, "zncc")
    errors = gradient_errors(out, depth, conf)
    assert max(v for k, v in errors.items() if not k.startswith("conf.")) > GRADIENT_BOUND
