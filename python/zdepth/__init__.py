"""zdepth: the PyTorch twin of the C++ networks in src/nn/ (project issue 27).

- zdepth.model: DepthNet, ConfidenceNet (torch.nn.Module), make_networks(size), the
  architecture configs of the four sizes (paper, half, quarter, tiny).
- zdepth.checkpoint: the C++ checkpoint format read and written directly (numpy only), and
  load_into / state_dicts_from / checkpoint_from between checkpoints and the modules.
- zdepth.loss: Eq. 2 (zncc, l1, ssim_l1) at 4 scales and both views, and Eq. 9, for autograd.
- python3 -m zdepth.export / python3 -m zdepth.import (= zdepth.import_checkpoint) /
  python3 -m zdepth.predict: the command-line tools (docs/pytorch.md).

The checkpoint functions are imported here eagerly (they need only numpy); the torch
modules on first use (`zdepth.DepthNet` imports torch then), so that reading and writing
checkpoints works without torch.
"""

from .checkpoint import (  # noqa: F401
    Checkpoint,
    CheckpointError,
    Section,
    TensorInfo,
    checkpoint_bytes,
    checkpoint_from,
    check_run_record,
    check_trainer_layout,
    fnv1a64,
    load_into,
    network_size_of,
    parse_checkpoint,
    parse_metadata,
    read_checkpoint,
    state_dicts_from,
    write_checkpoint,
)

_MODEL_NAMES = (
    "SIZES",
    "DepthNet",
    "ConfidenceNet",
    "DepthNetConfig",
    "ConfidenceNetConfig",
    "make_networks",
    "configs_for",
    "depth_net_entries",
    "confidence_net_entries",
)


def __getattr__(name):  # PEP 562: import torch only when a model name is asked for
    if name in _MODEL_NAMES:
        from . import model

        return getattr(model, name)
    raise AttributeError(f"module 'zdepth' has no attribute '{name}'")


__all__ = [
    "Checkpoint",
    "CheckpointError",
    "Section",
    "TensorInfo",
    "checkpoint_bytes",
    "checkpoint_from",
    "check_run_record",
    "check_trainer_layout",
    "fnv1a64",
    "load_into",
    "network_size_of",
    "parse_checkpoint",
    "parse_metadata",
    "read_checkpoint",
    "state_dicts_from",
    "write_checkpoint",
    *_MODEL_NAMES,
]
