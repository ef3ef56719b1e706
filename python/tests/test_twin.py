"""The PyTorch twin (python/zdepth) against the C++ (issue 27).

Run from anywhere after a Release build; nothing is skipped, and a missing binary or package
is a failure that names it:

    ZDEPTH_BINARY_DIR=build /usr/bin/python3 -m pytest python/tests -v

ZDEPTH_BINARY_DIR (default <repo>/build; a relative path is taken from the current folder) is
the build tree whose experiments/ holds synthesize_kitti, train, step_gradients and predict.
The tests make their own data: a small world with synthesize_kitti (3 drives x 4 frames at
320x160 png: 6 training pairs, 4 test pairs), a tiny run of 3 Adam steps with train, and one
training step's batch, outputs and analytic gradients with step_gradients (its header lists
the files; here read as written: float32 (N, H, W) stacks).

* Checkpoints: read and written back, through state dicts, through modules and through the
  export / import CLIs, bit-identical; the C++ reader's refusals; weights edited in PyTorch
  and imported are what the C++ Trainer::Load (the loader of train --resume) trains from.
* Forward: DepthNet's 4 scales and ConfidenceNet agree with the C++ to 1e-5 relative per
  tensor (||twin - C++|| / ||C++||), the twin in float32 and in float64, for every size.
* The whole step: autograd's dL_total/dtheta (Eq. 2, 4 scales, both views) of DepthNet and
  dL_conf/dtheta (Eq. 9) of ConfidenceNet agree with the trainer's analytic backward to 1e-4
  relative per parameter tensor, for --loss zncc, l1 and ssim_l1 (and the loss values, the
  L_PM target, to 1e-5). The twin runs in float64 there: the C++ float32 step is checked
  against an exact reference, not against a second float32 rounding.
* Negative controls, which must fail the same checks: one parameter moved by 1e-3 (forward),
  one loss term's sign flipped in the C++ backward (step_gradients --flipped_backward) and,
  separately, in the twin's loss (gradient).
* predict: zdepth.predict writes what build/experiments/predict writes (disparities,
  post-processed disparities, confidences, 1 - L_PM), to 1e-5 relative.
* ONNX: both networks export and pass onnx.checker.
"""

import json
import os
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from zdepth import checkpoint as ck
from zdepth import loss as zl
from zdepth import model as zm
from zdepth import predict as zp

REPO = Path(__file__).resolve().parents[2]
PYTHON_DIR = REPO / "python"
BINARY_DIR = Path(os.environ.get("ZDEPTH_BINARY_DIR") or REPO / "build").resolve()
EXPERIMENTS = BINARY_DIR / "experiments"

FORWARD_BOUND = 1e-5   # issue 27: network outputs, float32, relative per tensor
GRADIENT_BOUND = 1e-4  # issue 27: dL/dparameters, float32, relative per parameter tensor
TERM_BOUND = 1e-5      # the loss values (relative, with an absolute floor of 1e-8)

NET, WIDTH, HEIGHT, BATCH, TRAIN_STEPS = "tiny", 256, 128, 2, 3
SCALES = zl.SCALES
FLIPS = [("zncc", "pm"), ("zncc", "vr"), ("zncc", "ds"), ("zncc", "dc"), ("ssim_l1", "ssim")]


# ------------------------------------------------------------------------------ helpers


def binary(name):
    path = EXPERIMENTS / name
    if not (path.is_file() and os.access(path, os.X_OK)):
        pytest.fail(f"{path} does not exist: build the project (scripts/build.sh release) or set "
                    f"ZDEPTH_BINARY_DIR to the build tree whose experiments/ holds {name} "
                    f"(now: {BINARY_DIR})", pytrace=False)
    return path


def run(command, env=None):
    command = [str(a) for a in command]
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    if result.returncode != 0:
        pytest.fail(f"`{' '.join(command)}` exited with {result.returncode}\n--- stdout\n{result.stdout}"
                    f"\n--- stderr\n{result.stderr}", pytrace=False)
    return result.stdout


def run_python(module, *args):
    """`python3 -m <module>` in a child process: this interpreter, python/ on PYTHONPATH."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(PYTHON_DIR), env.get("PYTHONPATH")) if p)
    return run([sys.executable, "-m", module, *args], env=env)


def relative(a, b):
    """||a - b|| / ||b|| in float64, b the C++ values (||a - b|| if b is all zeros)."""
    a = np.asarray(a, dtype=np.float64).reshape(-1)
    b = np.asarray(b, dtype=np.float64).reshape(-1)
    assert a.shape == b.shape, (a.shape, b.shape)
    diff, norm = np.linalg.norm(a - b), np.linalg.norm(b)
    return float(diff / norm) if norm > 0 else float(diff)


def load_stack(path, stack_shape, shape):
    """A .npy as src/kitti/npy.h writes it (float32 (N, H, W), C order), reshaped."""
    a = np.load(path)
    assert a.dtype == np.float32 and a.shape == tuple(stack_shape), \
        f"{path}: {a.dtype} {a.shape}, expected float32 {tuple(stack_shape)}"
    return a.reshape(shape)


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float32).view(np.uint32)


class CppStep:
    """The files of one experiments/step_gradients run."""

    def __init__(self, out: Path):
        self.out = out
        self.summary = s = json.loads((out / "summary.json").read_text())
        n, h, w = s["batch"], s["input_height"], s["input_width"]
        assert (n, h, w) == (BATCH, HEIGHT, WIDTH), s
        self.net = s["net"]
        self.left = load_stack(out / "left.npy", (n * 3, h, w), (n, 3, h, w))
        self.right = load_stack(out / "right.npy", (n * 3, h, w), (n, 3, h, w))
        self.disparities = [load_stack(out / f"disparity_{k}.npy", (n * 2, h >> k, w >> k), (n, 2, h >> k, w >> k))
                            for k in range(SCALES)]
        self.confidence = load_stack(out / "confidence.npy", (n, h, w), (n, 1, h, w))
        self.lpm = load_stack(out / "lpm.npy", (n, h, w), (n, 1, h, w))
        self.depth_gradients = load_stack(out / "depth_gradients.npy", (1, 1, s["depth_parameters"]), (-1,))
        self.confidence_gradients = load_stack(out / "confidence_gradients.npy",
                                               (1, 1, s["confidence_parameters"]), (-1,))
        self.weights = out / "weights.ckpt"  # saved before the step's Adam update
        self._weights = None

    def weights_checkpoint(self):
        """weights.ckpt, read (and its hash checked) once; the Adam moments dropped: the twin
        needs the values only (the paper net's file is ~450 MB)."""
        if self._weights is None:
            c = ck.read_checkpoint(self.weights)
            for sec in c.sections.values():
                sec.adam = None
            self._weights = c
        return self._weights


def twin_networks(cpp, dtype=torch.float32):
    c = cpp.weights_checkpoint()
    depth, conf = zm.make_networks(ck.network_size_of(c))
    ck.load_into((depth, conf), c)  # float32, exactly; .to(float64) widens exactly
    return depth.to(dtype), conf.to(dtype)


def twin_forward(cpp, dtype, perturb=None):
    depth, conf = twin_networks(cpp, dtype)
    with torch.no_grad():
        if perturb is not None:
            perturb(depth, conf)
        left = torch.from_numpy(cpp.left).to(dtype)
        return [d.numpy() for d in depth(left)], conf(left).numpy()


def forward_errors(cpp, disparities, confidence):
    errors = {f"disparity scale {k}": relative(d, cpp.disparities[k]) for k, d in enumerate(disparities)}
    errors["confidence"] = relative(confidence, cpp.confidence)
    return errors


def twin_step(cpp, loss, flipped_term=""):
    """The twin's whole training step in float64 on step_gradients' batch and weights."""
    depth, conf = twin_networks(cpp, torch.float64)
    left = torch.from_numpy(cpp.left).double()
    right = torch.from_numpy(cpp.right).double()
    # The taps from the C++ disparities: the sampler's one-sided derivative at integer
    # positions then takes the C++'s side (stereo_loss, branch_disparities).
    branch = [torch.from_numpy(d) for d in cpp.disparities]
    result = zl.training_step_loss(depth, conf, left, right, zl.LossOptions(loss=loss, flipped_term=flipped_term),
                                   branch_disparities=branch)
    result["total"].backward()
    return depth, conf, result


def gradient_errors(cpp, depth, conf):
    """Per parameter tensor (C++ names): relative difference of autograd's and the C++ gradient,
    the C++ flat buffers cut in the checkpoint order (= named_parameters())."""
    errors = {}
    for module, flat in ((depth, cpp.depth_gradients), (conf, cpp.confidence_gradients)):
        assert flat.size == module.parameter_count()
        offset = 0
        for name, p in module.named_parameters():
            assert p.grad is not None, f"{name}: no gradient"
            errors[name] = relative(p.grad.numpy(), flat[offset:offset + p.numel()])
            offset += p.numel()
    return errors


def worst(errors, prefix=None, exclude=None):
    chosen = {k: v for k, v in errors.items()
              if (prefix is None or k.startswith(prefix)) and (exclude is None or not k.startswith(exclude))}
    key = max(chosen, key=chosen.get)
    return key, chosen[key]


# ----------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="session")
def world(tmp_path_factory):
    out = tmp_path_factory.mktemp("world") / "w"
    run([binary("synthesize_kitti"), "--out", out, "--drives", 3, "--test_drives", 1, "--frames", 4,
         "--width", 320, "--height", 160, "--format", "png", "--val_every", 4, "--stereo_frames", 0,
         "--threads", 2])
    for split in ("train_files.txt", "test_files.txt"):
        assert (out / "splits" / split).is_file(), f"synthesize_kitti wrote no splits/{split}"
    return out


@pytest.fixture(scope="session")
def trained(world, tmp_path_factory):
    """A tiny run of TRAIN_STEPS steps: a run record, both networks and both Adam states."""
    out = tmp_path_factory.mktemp("train") / "run"
    run([binary("train"), "--data_path", world, "--filenames_file", world / "splits" / "train_files.txt",
         "--net", NET, "--input_width", WIDTH, "--input_height", HEIGHT, "--batch_size", BATCH,
         "--max_steps", TRAIN_STEPS, "--loss", "zncc", "--learning_rate", 1e-3, "--threads", 1, "--out", out])
    path = out / "checkpoints" / "latest.ckpt"
    assert path.is_file(), f"train wrote no {path}"
    return path


@pytest.fixture(scope="session")
def cpp_step(world, trained, tmp_path_factory):
    """cpp_step(loss, flipped, checkpoint=None, net=NET): one step_gradients run (cached). The
    tiny net starts from the trained checkpoint, other sizes from the Glorot weights of seed 1."""
    cache = {}

    def get(loss="zncc", flipped="none", checkpoint=None, net=NET):
        if checkpoint is None and net == NET:
            checkpoint = trained
        key = (loss, flipped, str(checkpoint), net)
        if key not in cache:
            out = tmp_path_factory.mktemp(f"step_{net}_{loss}_{flipped}")
            command = [binary("step_gradients"), "--net", net, "--loss", loss, "--data_path", world,
                       "--filenames_file", world / "splits" / "train_files.txt", "--input_width", WIDTH,
                       "--input_height", HEIGHT, "--batch_size", BATCH, "--flipped_backward", flipped,
                       "--out", out]
            if checkpoint is not None:
                command += ["--checkpoint", checkpoint]
            run(command)
            cache[key] = CppStep(out)
        return cache[key]

    return get


# ----------------------------------------------------------------------------- checkpoints


def test_the_step_files_have_the_documented_layout(cpp_step):
    cpp = cpp_step()
    s = cpp.summary
    depth, conf = zm.make_networks(NET)
    assert (s["net"], s["loss"], s["flipped_backward"]) == (NET, "zncc", "none")
    assert s["depth_parameters"] == depth.parameter_count()
    assert s["confidence_parameters"] == conf.parameter_count()
    assert (s["depth_net"], s["confidence_net"]) == (depth.config.describe(), conf.config.describe())
    weights = ck.read_checkpoint(cpp.weights)
    assert list(weights.sections) == [zm.DEPTH_SECTION, zm.CONFIDENCE_SECTION]
    assert weights.metadata == ""  # Trainer::Save without a run record
    for module in (depth, conf):
        sec = weights.sections[module.SECTION]
        assert [(t.name, t.shape) for t in sec.tensors] == module.cpp_entries()
        assert sec.has_adam and sec.step == TRAIN_STEPS  # the trained run's Adam state, loaded
    for d in cpp.disparities:
        assert 0.0 <= d.min() and d.max() <= 0.3
    assert 0.0 <= cpp.confidence.min() and cpp.confidence.max() <= 1.0


def test_a_checkpoint_read_and_written_back_is_bit_identical(trained, cpp_step):
    # A run's checkpoint (run record, Adam state) and step_gradients' (no metadata).
    for path in (trained, cpp_step().weights):
        data = Path(path).read_bytes()
        c = ck.read_checkpoint(path)
        assert ck.checkpoint_bytes(c) == data
        assert ck.checkpoint_bytes(ck.checkpoint_from(ck.state_dicts_from(c), c)) == data
        depth, conf = zm.make_networks(NET)
        ck.load_into((depth, conf), c)
        rebuilt = ck.checkpoint_from({"depth_net": depth.state_dict(), "confidence_net": conf.state_dict()}, c)
        assert ck.checkpoint_bytes(rebuilt) == data
        copy = Path(str(path) + ".rewritten")
        ck.write_checkpoint(copy, rebuilt)
        assert copy.read_bytes() == data
        copy.unlink()
    # What a run's checkpoint holds besides the weights, all kept above.
    c = ck.read_checkpoint(trained)
    assert ck.check_trainer_layout(c) == NET
    assert c.run_state()["step"] == str(TRAIN_STEPS)
    assert c.run_options()["net"] == NET and c.input_size() == (HEIGHT, WIDTH)
    for sec in c.sections.values():
        assert sec.has_adam and sec.step == TRAIN_STEPS
        assert np.any(sec.adam[0] != 0) and np.all(sec.adam[1] >= 0)


def test_the_reader_refuses_what_the_cpp_reader_refuses(trained):
    data = Path(trained).read_bytes()
    body = data[:-8]
    assert ck.fnv1a64(body) == struct.unpack("<Q", data[-8:])[0]
    assert ck.fnv1a64(body[:5000]) == ck.fnv1a64_reference(body[:5000])  # the vectorised hash = the loop

    def sealed(b):
        return bytes(b) + struct.pack("<Q", ck.fnv1a64(bytes(b)))

    def refused(blob, message):
        with pytest.raises(ck.CheckpointError, match=message):
            ck.parse_checkpoint(bytes(blob), "x")

    corrupt = bytearray(data)
    corrupt[len(data) // 2] ^= 1
    refused(corrupt, "content hash mismatch")
    refused(b"NOTACKPT" + data[8:], "bad magic number")
    refused(data[:12], "truncated")
    version = bytearray(body)
    version[8:12] = struct.pack("<I", 3)
    refused(sealed(version), "format version 3")
    refused(sealed(body + b"\0\0\0\0"), "4 unexpected bytes")
    refused(sealed(body[:-4]), "ends inside the optimizer moments")
    with pytest.raises(ck.CheckpointError):
        ck.load_into(zm.make_networks("half"), ck.parse_checkpoint(data, "x"))


def test_export_then_import_is_bit_identical(trained, tmp_path):
    model_pt, config, new = tmp_path / "model.pt", tmp_path / "model.json", tmp_path / "new.ckpt"
    run_python("zdepth.export", "--checkpoint", trained, "--out", model_pt)
    cfg = json.loads(config.read_text())
    assert cfg["size"] == NET and (cfg["input"]["height"], cfg["input"]["width"]) == (HEIGHT, WIDTH)
    state = torch.load(model_pt)
    depth, conf = zm.make_networks(NET)
    depth.load_state_dict(state["depth_net"], strict=True)
    conf.load_state_dict(state["confidence_net"], strict=True)
    # The CLI under the name (zdepth/import.py) and under its importable name.
    for module in ("zdepth.import", "zdepth.import_checkpoint"):
        run_python(module, "--state_dict", model_pt, "--config", config, "--template", trained, "--out", new)
        assert new.read_bytes() == Path(trained).read_bytes(), module
        new.unlink()


def test_weights_edited_in_pytorch_are_what_the_cpp_trainer_loads(trained, cpp_step, tmp_path):
    model_pt, edited_pt, config, new = (tmp_path / n for n in ("model.pt", "edited.pt", "model.json", "new.ckpt"))
    run_python("zdepth.export", "--checkpoint", trained, "--out", model_pt)
    state = torch.load(model_pt)
    with torch.no_grad():
        state["depth_net"]["disp1.bias"] += 0.25
        state["depth_net"]["enc1a.weight"] *= 0.5
        state["confidence_net"]["conf.head.bias"] -= 0.5
    torch.save(state, edited_pt)
    run_python("zdepth.import", "--state_dict", edited_pt, "--config", config, "--template", trained, "--out", new)
    template, imported = ck.read_checkpoint(trained), ck.read_checkpoint(new)
    assert imported.metadata == template.metadata
    # step_gradients loads it with Trainer::Load (the loader of train --resume: hash, layout,
    # architectures, Adam state) and saves what it loaded before its step.
    cpp = cpp_step(checkpoint=new)
    saved = ck.read_checkpoint(cpp.weights)
    for key, section in (("depth_net", zm.DEPTH_SECTION), ("confidence_net", zm.CONFIDENCE_SECTION)):
        expected = np.concatenate([t.numpy().reshape(-1) for t in state[key].values()])
        assert np.array_equal(bits(saved.sections[section].values), bits(expected)), section
        tsec, ssec = template.sections[section], saved.sections[section]
        assert ssec.step == tsec.step
        assert np.array_equal(bits(ssec.adam[0]), bits(tsec.adam[0]))
        assert np.array_equal(bits(ssec.adam[1]), bits(tsec.adam[1]))
    # ... and computes with them what the twin computes.
    errors = forward_errors(cpp, *twin_forward(cpp, torch.float32))
    assert max(errors.values()) < FORWARD_BOUND, errors


def test_onnx_export_passes_the_checker(trained, tmp_path):
    import onnx  # Debian: python3-onnx

    run_python("zdepth.export", "--checkpoint", trained, "--out", tmp_path / "model.pt", "--onnx",
               tmp_path / "model.onnx")
    for name, outputs in (("model.onnx", [f"disparity{s}" for s in range(SCALES)]),
                          ("model_confidence.onnx", ["confidence"])):
        m = onnx.load(str(tmp_path / name))
        onnx.checker.check_model(m)
        assert [i.name for i in m.graph.input] == ["image"], name
        assert [o.name for o in m.graph.output] == outputs, name
        dims = m.graph.input[0].type.tensor_type.shape.dim
        assert dims[0].dim_param == "batch" and [d.dim_value for d in dims[1:]] == [3, HEIGHT, WIDTH]


# ------------------------------------------------------------------------------- forward


@pytest.mark.parametrize("net", ["tiny", "quarter", "half", "paper"])
@pytest.mark.parametrize("dtype", [torch.float32, torch.float64], ids=["float32", "float64"])
def test_the_forward_outputs_agree_with_the_cpp(cpp_step, net, dtype):
    cpp = cpp_step(net=net)
    errors = forward_errors(cpp, *twin_forward(cpp, dtype))
    key, value = worst(errors)
    print(f"{net} {dtype}: worst output {key}: {value:.3g}")
    assert value < FORWARD_BOUND, errors


@pytest.mark.parametrize("name, index", [("enc1a.weight", (0, 0, 3, 3)), ("disp1.bias", (0,)),
                                         ("conf.head.bias", (0,))])
def test_one_parameter_moved_by_1e3_fails_the_forward_check(cpp_step, name, index):
    cpp = cpp_step()
    assert max(forward_errors(cpp, *twin_forward(cpp, torch.float32)).values()) < FORWARD_BOUND

    def perturb(depth, conf):
        module = conf if name.startswith("conf.") else depth
        dict(module.named_parameters())[name][index] += 1e-3

    errors = forward_errors(cpp, *twin_forward(cpp, torch.float32, perturb))
    key, value = worst(errors)
    print(f"{name}{list(index)} + 1e-3: worst output {key}: {value:.3g}")
    assert value > FORWARD_BOUND, errors


# ------------------------------------------------------------------------- the whole step


def check_step(cpp, loss):
    depth, conf, r = twin_step(cpp, loss)
    errors = forward_errors(cpp, [d.detach().numpy() for d in r["disparities"]], r["confidence_map"].detach().numpy())
    assert max(errors.values()) < FORWARD_BOUND, errors
    assert relative(r["lpm"].numpy(), cpp.lpm) < FORWARD_BOUND, "the L_PM target"
    expected = cpp.summary["terms"]
    values = {t: float(r["terms"][t]) for t in zl.TERMS}
    values["total"], values["confidence"] = float(r["depth"]), float(r["confidence"])
    for key, value in values.items():
        assert abs(value - expected[key]) <= TERM_BOUND * max(abs(expected[key]), 1e-3), (key, value, expected[key])
    errors = gradient_errors(cpp, depth, conf)
    for prefix, exclude in ((None, "conf."), ("conf.", None)):
        key, value = worst(errors, prefix, exclude)
        print(f"{cpp.net} {loss}: worst gradient tensor {key}: {value:.3g}")
    key, value = worst(errors)
    assert value < GRADIENT_BOUND, errors


@pytest.mark.parametrize("loss", ["zncc", "l1", "ssim_l1"])
def test_the_whole_steps_gradient_agrees_with_the_cpp(cpp_step, loss):
    check_step(cpp_step(loss), loss)


@pytest.mark.parametrize("net", ["quarter", "half", "paper"])
def test_the_whole_steps_gradient_agrees_with_the_cpp_for_every_size(cpp_step, net):
    # The C++ float kernels route layers by their sizes (src/nn/conv2d.h): the larger nets
    # take passes (Winograd, the fused upconv, im2col + GEMM) the tiny one may not.
    check_step(cpp_step(net=net), "zncc")


@pytest.mark.parametrize("loss, term", FLIPS)
def test_a_sign_flipped_in_the_cpp_backward_fails_the_gradient_check(cpp_step, loss, term):
    normal, flipped = cpp_step(loss), cpp_step(loss, flipped=term)
    # --flipped_backward changes the backward only: the same forward values.
    for key, value in normal.summary["terms"].items():
        assert flipped.summary["terms"][key] == pytest.approx(value, rel=1e-12, abs=1e-15), key
    depth, conf, _ = twin_step(flipped, loss)
    errors = gradient_errors(flipped, depth, conf)
    key, value = worst(errors, exclude="conf.")
    print(f"C++ {term} flipped: worst DepthNet tensor {key}: {value:.3g}")
    assert value > GRADIENT_BOUND, errors
    # ConfidenceNet's loss has no depth term in it: its gradient still agrees.
    assert worst(errors, prefix="conf.")[1] < GRADIENT_BOUND, errors


@pytest.mark.parametrize("loss, term", FLIPS)
def test_a_sign_flipped_in_the_twin_fails_the_gradient_check(cpp_step, loss, term):
    cpp = cpp_step(loss)
    depth, conf, _ = twin_step(cpp, loss, flipped_term=term)
    errors = gradient_errors(cpp, depth, conf)
    key, value = worst(errors, exclude="conf.")
    print(f"twin {term} flipped: worst DepthNet tensor {key}: {value:.3g}")
    assert value > GRADIENT_BOUND, errors


# ------------------------------------------------------------------------------- predict


PREDICT_FILES = ("disparities", "disparities_pp", "confidences", "pm_confidences")


def compare_predictions(cpp_out, twin_out, names, count):
    for name in names:
        cpp = np.load(cpp_out / f"{name}.npy")
        twin = np.load(twin_out / f"{name}.npy")
        assert cpp.dtype == twin.dtype == np.float32, name
        assert cpp.shape == twin.shape == (count, HEIGHT, WIDTH), (name, cpp.shape, twin.shape)
        error = relative(twin, cpp)
        print(f"predict {name}: {error:.3g}")
        assert error < FORWARD_BOUND, name


def twin_predict(args):
    threads = torch.get_num_threads()
    try:
        assert zp.main([str(a) for a in args]) == 0
    finally:
        torch.set_num_threads(threads)


def test_predict_writes_what_the_cpp_predict_writes(world, trained, tmp_path):
    listing = world / "splits" / "test_files.txt"
    count = len(zp.read_list(str(world), str(listing)))
    common = ["--checkpoint", trained, "--data_path", world, "--filenames_file", listing, "--batch_size", 3,
              "--threads", 1]
    run([binary("predict"), *common, "--out", tmp_path / "cpp", "--pictures=false"])
    twin_predict([*common, "--out", tmp_path / "twin"])
    compare_predictions(tmp_path / "cpp", tmp_path / "twin", PREDICT_FILES, count)

    # --image mode (no right images: no pm_confidences), two images as one comma-separated flag.
    images = [left for left, _ in zp.read_list(str(world), str(listing))[:2]]
    single = ["--checkpoint", trained, "--image", ",".join(images), "--threads", 1]
    run([binary("predict"), *single, "--out", tmp_path / "cpp_images", "--pictures=false"])
    twin_predict([*single, "--out", tmp_path / "twin_images"])
    compare_predictions(tmp_path / "cpp_images", tmp_path / "twin_images", PREDICT_FILES[:3], 2)
    assert not (tmp_path / "twin_images" / "pm_confidences.npy").exists()
