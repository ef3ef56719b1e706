"""Import PyTorch weights back into a C++ checkpoint that `train --resume` can continue from.

    PYTHONPATH=python python3 -m zdepth.import --state_dict model.pt \\
        --config model.json --template RUN/checkpoints/latest.ckpt --out new.ckpt

`python3 -m zdepth.import` (zdepth/import.py) and `python3 -m zdepth.import_checkpoint` are
the same tool. `import` is a Python keyword, so the code lives here, under a name an import
statement can spell; `-m` runs zdepth/import.py by its file name and needs no such statement.

--state_dict: a torch.save file {'depth_net': state_dict, 'confidence_net': state_dict} as
zdepth.export writes (keys: the C++ parameter names). --config: the JSON zdepth.export wrote
with it; its size and architectures must be the template's. --template: a checkpoint of the
same run (or of a run with the same --net).

Only the parameter values come from the state dicts. Everything else comes from the template,
byte for byte: the metadata (the training-run record: state.step, the data loader's epoch and
batch, which with the seed fix every later shuffle and augmentation draw, best_val_loss, ...
and every run-defining option, src/training/run_state.h), the section names and
architectures, and the Adam state of each network: its first and second moments and its step
(the bias correction's t, src/nn/adam.h). So a resumed run continues the template's step
count, data order and learning-rate schedule, with the imported weights and the template's
moments. With an unmodified state dict (as exported from the template) the output is
bit-identical to the template.

To resume: put the output at <run out>/checkpoints/latest.ckpt and run the C++ `train` with
the run's options and --resume (src/training/training_run.cpp compares them with the record).
A state dict that lacks one of the two networks keeps the template's values for it.
"""

from __future__ import annotations

import argparse
import json
import pickle
import sys
from typing import List, Optional

import numpy as np

from .checkpoint import (CheckpointError, check_trainer_layout, checkpoint_from, read_checkpoint,
                         write_checkpoint)
from .export import CONFIG_FORMAT

_KEYS = {"depth_net": "depthnet", "confidence_net": "confidencenet"}


def _load_state_dicts(path: str):
    import torch

    try:
        try:
            # weights_only exists from torch 1.13 on (Debian 12's version): tensors and plain
            # containers (the OrderedDict of state_dict() included), no arbitrary pickled code.
            data = torch.load(path, map_location="cpu", weights_only=True)
        except TypeError:  # an older torch without weights_only
            data = torch.load(path, map_location="cpu")
    except pickle.UnpicklingError as e:
        raise ValueError(f"'{path}' is not a torch.save file of tensors: {e}") from e
    if not isinstance(data, dict) or not data or any(k not in _KEYS for k in data):
        keys = list(data) if isinstance(data, dict) else type(data).__name__
        raise ValueError(f"'{path}' is not a zdepth export: expected a dict with 'depth_net' and/or "
                         f"'confidence_net', got {keys}")
    for key, sd in data.items():
        if not isinstance(sd, dict):
            raise ValueError(f"'{path}': '{key}' is a {type(sd).__name__}, not a state dict")
    return data


def _check_config(config: dict, template, size: str, config_path: str) -> None:
    if not isinstance(config, dict) or config.get("format") != CONFIG_FORMAT:
        found = config.get("format") if isinstance(config, dict) else type(config).__name__
        raise ValueError(f"'{config_path}' is not a zdepth.export config (format {found!r}, "
                         f"expected {CONFIG_FORMAT!r})")
    if config.get("size") != size:
        raise ValueError(f"'{config_path}' is for {config.get('size')} networks, the template "
                         f"'{template.source}' holds {size}")
    for key, section in _KEYS.items():
        arch = (config.get(key) or {}).get("architecture")
        if arch != template.sections[section].architecture:
            raise ValueError(f"'{config_path}': {key} architecture {arch!r} differs from the template's "
                             f"{template.sections[section].architecture!r}")


def _differing(a, b) -> int:
    a = np.ascontiguousarray(a, dtype=np.float32).view(np.uint32)
    b = np.ascontiguousarray(b, dtype=np.float32).view(np.uint32)
    return int(np.count_nonzero(a != b))


def main(argv: Optional[List[str]] = None, prog: str = "python3 -m zdepth.import_checkpoint") -> int:
    parser = argparse.ArgumentParser(prog=prog, description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument("--state_dict", required=True, help="the torch.save file of zdepth.export")
    parser.add_argument("--config", required=True, help="the JSON config of zdepth.export")
    parser.add_argument("--template", required=True,
                        help="the checkpoint supplying metadata, Adam moments and steps")
    parser.add_argument("--out", required=True, help="the checkpoint to write")
    parser.add_argument("--allow_without_optimizer", action="store_true",
                        help="accept a template without Adam state (the output then cannot be resumed)")
    args = parser.parse_args(argv)

    try:
        from . import model

        template = read_checkpoint(args.template)
        size = check_trainer_layout(template, need_adam=not args.allow_without_optimizer)
        with open(args.config, encoding="utf-8") as f:
            config = json.load(f)
        _check_config(config, template, size, args.config)
        state_dicts = _load_state_dicts(args.state_dict)
        # The torch modules' own strict check (names, shapes) before the checkpoint's.
        depth_net, confidence_net = model.make_networks(size)
        for key, module in (("depth_net", depth_net), ("confidence_net", confidence_net)):
            if key in state_dicts:
                module.load_state_dict(state_dicts[key], strict=True)
        out = checkpoint_from(state_dicts, template)
        write_checkpoint(args.out, out)

        for key, section in _KEYS.items():
            sec, tsec = out.sections[section], template.sections[section]
            source = "the state dict" if key in state_dicts else "the template (not in the state dict)"
            print(f"import: {section}: values from {source}, {_differing(sec.values, tsec.values)} of "
                  f"{sec.count} differ from the template; Adam step {tsec.step if tsec.has_adam else 'none'} "
                  f"and moments from the template")
        record_step = template.run_state().get("step")
        print(f"import: run record (state.step {record_step}) from the template -> {args.out}")
    except (CheckpointError, ValueError, RuntimeError, OSError, ImportError, KeyError) as e:
        print(f"{prog.split()[-1]}: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
