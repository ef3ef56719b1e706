"""Export a C++ checkpoint to PyTorch (and optionally ONNX).

    PYTHONPATH=python python3 -m zdepth.export --checkpoint run/checkpoints/best.ckpt \\
        --out model.pt [--config model.json] [--onnx model.onnx [--onnx_confidence conf.onnx]]

Writes
- <out>: torch.save({'depth_net': state_dict, 'confidence_net': state_dict}); the keys of
  each state dict are the C++ parameter names ("enc1a.weight", ..., "conf.head.bias"), so
  DepthNet / ConfidenceNet of zdepth.model load them with load_state_dict(strict=True);
- <config> (default: <out> with the suffix .json): the network size, the architecture
  numbers, the training input size and the input / disparity conventions;
- with --onnx: DepthNet as ONNX at the checkpoint's training input size (batch dynamic),
  and ConfidenceNet as a second file (default <onnx stem>_confidence.onnx), each checked
  with onnx.checker.check_model. onnx is imported only there.

The networks are built for the checkpoint's size (network_size_of: its section
architectures and its run record's --net) and the checkpoint is loaded into them with every
check of the C++ loader (zdepth.checkpoint.load_into) before anything is written.
"""

from __future__ import annotations

import argparse
import inspect
import json
import os
import sys
from typing import Dict, List, Optional

from .checkpoint import Checkpoint, CheckpointError, load_into, network_size_of, read_checkpoint

CONFIG_FORMAT = "zdepth-torch-export 1"


def _bool_option(value: Optional[str]) -> Optional[bool]:
    return None if value is None else value == "true"


def build_config(ckpt: Checkpoint, size: str, checkpoint_path: str, input_size) -> Dict[str, object]:
    """The JSON written next to the state dicts. No absolute path is recorded: the checkpoint
    appears by its file name only."""
    from . import model

    depth_config, confidence_config = model.configs_for(size)
    options = ckpt.run_options()
    state = ckpt.run_state()
    train_confidence = _bool_option(options.get("train_confidence"))
    height, width = input_size if input_size is not None else (None, None)

    def section_info(name: str, config) -> Dict[str, object]:
        sec = ckpt.sections[name]
        info = config.to_json()
        info.update({"section": name, "parameters": sec.count,
                     "adam_step": sec.step if sec.has_adam else None})
        return info

    return {
        "format": CONFIG_FORMAT,
        "size": size,
        "checkpoint": os.path.basename(checkpoint_path),
        "run": {
            # From the run record (src/training/run_state.h:8-13); null when it has none.
            "step": int(state["step"]) if "step" in state else None,
            "net": options.get("net"),
            "loss": options.get("loss"),
            "seed": options.get("seed"),
            "train_confidence": train_confidence,
        },
        "depth_net": section_info(model.DEPTH_SECTION, depth_config),
        "confidence_net": section_info(model.CONFIDENCE_SECTION, confidence_config),
        "input": {
            # option.input_height / input_width: the size the networks were trained at.
            "height": height,
            "width": width,
            "channels": depth_config.in_channels,
            "layout": "NCHW float32; the left image, RGB planes, intensities in [0, 1] "
                      "(src/image/image.h, src/image/cv_convert.cpp)",
            "depth_net_multiple": model.DEPTH_INPUT_MULTIPLE,
            "confidence_net_multiple": model.CONFIDENCE_INPUT_MULTIPLE,
        },
        "disparity": {
            "outputs": "DepthNet.forward returns 4 tensors, scale s = 0 (full) .. 3 (1/8), "
                       "each (N, 2, H >> s, W >> s)",
            "channel_0": "left-view disparity",
            "channel_1": "right-view disparity",
            "unit": "fraction of the image width: multiply by (W >> s) for pixels at scale s",
            "range": [0.0, depth_config.disparity_scale],
        },
        "confidence": {
            "output": "ConfidenceNet.forward returns (N, 1, H, W) in [0, 1]",
            "trained": train_confidence,
        },
        "state_dict_keys": "the C++ ParameterSet names, in its order (src/nn/conv_layer.cpp, "
                           "src/nn/encoder.h, src/nn/depth_net.cpp, src/nn/confidence_net.cpp)",
    }


def _export_kwargs(torch) -> Dict[str, object]:
    # torch >= 2.5 has a `dynamo` switch whose default may become True; the TorchScript
    # exporter is the one every version has (Debian bookworm: torch 1.13).
    params = inspect.signature(torch.onnx.export).parameters
    return {"dynamo": False} if "dynamo" in params else {}


def export_onnx(depth_net, confidence_net, height: int, width: int, depth_path: str, confidence_path: str,
                opset: int) -> None:
    try:
        import onnx  # only here (Debian: python3-onnx)
    except ImportError as e:
        raise RuntimeError("--onnx needs the onnx package (Debian: apt-get install python3-onnx)") from e
    import torch

    extra = _export_kwargs(torch)
    depth_net.eval()
    confidence_net.eval()
    image = torch.zeros(1, depth_net.config.in_channels, height, width)
    disparity_names = [f"disparity{s}" for s in range(4)]
    with torch.no_grad():
        torch.onnx.export(depth_net, (image,), depth_path, input_names=["image"], output_names=disparity_names,
                          dynamic_axes={n: {0: "batch"} for n in ["image"] + disparity_names},
                          opset_version=opset, do_constant_folding=True, **extra)
        torch.onnx.export(confidence_net, (image,), confidence_path, input_names=["image"],
                          output_names=["confidence"],
                          dynamic_axes={"image": {0: "batch"}, "confidence": {0: "batch"}},
                          opset_version=opset, do_constant_folding=True, **extra)
    for path in (depth_path, confidence_path):
        onnx.checker.check_model(onnx.load(path))


def _default_confidence_onnx(onnx_path: str) -> str:
    stem, ext = os.path.splitext(onnx_path)
    return stem + "_confidence" + (ext or ".onnx")


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python3 -m zdepth.export", description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument("--checkpoint", required=True, help="a checkpoint of build/experiments/train")
    parser.add_argument("--out", required=True, help="the torch.save file to write (e.g. model.pt)")
    parser.add_argument("--config", help="the JSON config to write (default: --out with suffix .json)")
    parser.add_argument("--onnx", help="also export DepthNet to this ONNX file")
    parser.add_argument("--onnx_confidence", help="ConfidenceNet's ONNX file (default: <onnx stem>_confidence.onnx)")
    parser.add_argument("--height", type=int, help="ONNX input height (default: the run's --input_height)")
    parser.add_argument("--width", type=int, help="ONNX input width (default: the run's --input_width)")
    parser.add_argument("--opset", type=int, default=13, help="ONNX opset (default 13)")
    args = parser.parse_args(argv)

    try:
        import torch
        from . import model

        ckpt = read_checkpoint(args.checkpoint)
        size = network_size_of(ckpt)
        if size is None:
            raise CheckpointError(f"checkpoint '{args.checkpoint}' names no network size "
                                  "(no depthnet/confidencenet section and no run record)")
        depth_net, confidence_net = model.make_networks(size)
        load_into((depth_net, confidence_net), ckpt)

        input_size = ckpt.input_size()
        if args.height is not None or args.width is not None:
            if args.height is None or args.width is None:
                raise ValueError("--height and --width go together")
            input_size = (args.height, args.width)
        if input_size is not None:
            h, w = input_size
            if h < 128 or w < 128 or h % 128 or w % 128:
                raise ValueError(f"input {w}x{h}: both sides must be positive multiples of 128")

        config_path = args.config or os.path.splitext(args.out)[0] + ".json"
        config = build_config(ckpt, size, args.checkpoint, input_size)
        torch.save({"depth_net": depth_net.state_dict(), "confidence_net": confidence_net.state_dict()}, args.out)
        with open(config_path, "w", encoding="utf-8") as f:
            json.dump(config, f, indent=2)
            f.write("\n")
        print(f"export: {size} networks ({depth_net.parameter_count()} + {confidence_net.parameter_count()} "
              f"parameters) -> {args.out}, {config_path}")
        if config["confidence"]["trained"] is False:
            print("export: note: the run had --train_confidence false: ConfidenceNet holds its initial weights")

        if args.onnx:
            if input_size is None:
                raise ValueError("--onnx: the checkpoint has no run record with the input size; "
                                 "pass --height and --width")
            confidence_path = args.onnx_confidence or _default_confidence_onnx(args.onnx)
            export_onnx(depth_net, confidence_net, input_size[0], input_size[1], args.onnx, confidence_path,
                        args.opset)
            print(f"export: ONNX at {input_size[1]}x{input_size[0]} -> {args.onnx}, {confidence_path} (checked)")
    except (CheckpointError, ValueError, RuntimeError, OSError, ImportError) as e:
        print(f"export: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
