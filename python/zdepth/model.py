"""DepthNet and ConfidenceNet of the C++ project (src/nn/) as torch.nn.Module.

Every choice below follows the C++ source. References are file:line in src/nn/ unless a path
says otherwise.

Convolution (conv2d.h:4-10, conv2d_reference.cpp:9-34):
  pre(n, o, y, x) = b(o) + sum_{i,ky,kx} W(o, i, ky, kx) in(n, i, s*y + ky - p, s*x + kx - p)
  with p = k // 2 (conv2d.h:41) on both sides, taps outside the image read 0, stride 1 or 2,
  Ho = (H + 2p - k) // s + 1 (conv2d.h:42-43). That is a cross-correlation with symmetric
  zero padding, i.e. exactly torch.nn.Conv2d(Ci, Co, k, stride=s, padding=k // 2). The
  weight is (Co, Ci, k, k) row-major (conv_layer.cpp:16-17, conv2d_reference.cpp:24-27: index
  ((o*Ci + i)*k + ky)*k + kx), the same layout as torch's Conv2d.weight: no transposition
  or flipping is needed anywhere. Every layer has a bias (Co) (conv_layer.cpp:18).
  For stride 2 with odd k and even H: Ho = H / 2 and the first tap of output row y is input
  row 2y - p: torch computes the same (it is not TensorFlow's asymmetric 'SAME').
Activations (activation.cpp:10-22, activation.h:7-9):
  ELU with alpha 1: x > 0 ? x : expm1(x)        -> torch.nn.functional.elu (alpha 1.0)
  scaled sigmoid  : s / (1 + exp(-x))            -> s * torch.sigmoid(x)
  (s * sigmoid rather than s / (1 + exp(-x)): the same function, rounded differently in the
  last bit, and its autograd stays finite where exp(-x) overflows.)
  The C++ float build evaluates these with its own vector expm1/exp (activation.cpp:40-80),
  so float outputs agree to rounding, not bit for bit.
Upsampling (upsample.cpp:10-20): nearest x2, out(2y + a, 2x + b) = in(y, x) ->
  torch.nn.functional.interpolate(scale_factor=2, mode="nearest") (source index floor(dst/2)).
Concatenation (concat.cpp:26-37, depth_net.cpp:77-84): channel order
  [upconv output, encoder skip (stages 7..2), upsampled coarser disparity (stages 3..1)].

Parameter names are the names the C++ registers in its ParameterSet (conv_layer.cpp:16-18:
"<layer>.weight", "<layer>.bias"; encoder.h:22-31: "<prefix><i>a" / "<prefix><i>b";
depth_net.cpp:30-36: "upconv<j>", "iconv<j>", "disp<j>"; confidence_net.cpp:14-18:
"conf.enc<i>a|b", "conf.upconv<j>", "conf.head"), in the C++ registration order. The modules
register their parameters in that same order, so module.state_dict() keys and order equal the
checkpoint's tensor table one to one (ConfidenceNet keeps its layers in a child module named
"conf" so that its keys carry the C++ "conf." prefix).
"""

from __future__ import annotations

import dataclasses
from collections import OrderedDict
from typing import Dict, List, NamedTuple, Tuple

import torch
import torch.nn.functional as F
from torch import nn

__all__ = [
    "SIZES",
    "DEPTH_SECTION",
    "CONFIDENCE_SECTION",
    "DEPTH_INPUT_MULTIPLE",
    "CONFIDENCE_INPUT_MULTIPLE",
    "DepthNetConfig",
    "ConfidenceNetConfig",
    "LayerSpec",
    "configs_for",
    "depth_net_layers",
    "confidence_net_layers",
    "depth_net_entries",
    "confidence_net_entries",
    "upsample2x",
    "DepthNet",
    "ConfidenceNet",
    "make_networks",
    "describe_for",
    "entries_for",
]

# src/training/training_options.cpp:9-26 (NetworkSizeName / ParseNetworkSize).
SIZES = ("paper", "half", "quarter", "tiny")

# Section names under which src/trainer/trainer.cpp:185-196 saves / loads the two networks.
DEPTH_SECTION = "depthnet"
CONFIDENCE_SECTION = "confidencenet"

ENCODER_BLOCKS = 7      # network_config.h:16 kEncoderBlocks
DISPARITY_SCALES = 4    # network_config.h:17 kDisparityScales
CONFIDENCE_BLOCKS = 5   # confidence_net.h:29 kBlocks
# depth_net.cpp:68 CheckNetworkInput(..., 128, "DepthNet"); confidence_net.cpp:41 (..., 32, ...).
DEPTH_INPUT_MULTIPLE = 1 << ENCODER_BLOCKS
CONFIDENCE_INPUT_MULTIPLE = 1 << CONFIDENCE_BLOCKS


def _join(values) -> str:
    return ",".join(str(int(v)) for v in values)


def _cpp_double(value: float) -> str:
    # `std::ostream << double` with the default flags is printf's "%g" at precision 6
    # (network_config.cpp:20, "disp_scale=" << disparity_scale): 0.3 -> "0.3".
    return "%g" % value


# ----------------------------------------------------------------------------- configs


@dataclasses.dataclass(frozen=True)
class DepthNetConfig:
    """network_config.h:19-48 (DepthNetConfig)."""

    in_channels: int = 3
    encoder_kernels: Tuple[int, ...] = (7, 5, 3, 3, 3, 3, 3)
    encoder_channels: Tuple[int, ...] = (32, 64, 128, 256, 512, 512, 512)
    # Upconv channels of stages 7, 6, ..., 1.
    decoder_channels: Tuple[int, ...] = (512, 512, 256, 128, 64, 32, 16)
    disparity_scale: float = 0.3

    @classmethod
    def paper(cls) -> "DepthNetConfig":
        return cls()

    @classmethod
    def half(cls) -> "DepthNetConfig":
        # network_config.h:28-33: `n /= 2` on positive ints, i.e. floor division.
        c = cls()
        return dataclasses.replace(c, encoder_channels=tuple(n // 2 for n in c.encoder_channels),
                                   decoder_channels=tuple(n // 2 for n in c.decoder_channels))

    @classmethod
    def quarter(cls) -> "DepthNetConfig":
        # network_config.h:34-39
        c = cls()
        return dataclasses.replace(c, encoder_channels=tuple(n // 4 for n in c.encoder_channels),
                                   decoder_channels=tuple(n // 4 for n in c.decoder_channels))

    @classmethod
    def tiny(cls) -> "DepthNetConfig":
        # network_config.h:40-45
        return dataclasses.replace(cls(), encoder_channels=(3, 4, 5, 6, 6, 5, 4),
                                   decoder_channels=(5, 4, 4, 3, 3, 3, 2))

    def describe(self) -> str:
        """The C++ DepthNetConfig::Describe() (network_config.cpp:17-22), which a checkpoint
        stores as the section's architecture and which C++ LoadCheckpoint compares."""
        return (f"DepthNet in={self.in_channels} enc_k={_join(self.encoder_kernels)} "
                f"enc_c={_join(self.encoder_channels)} dec_c={_join(self.decoder_channels)} "
                f"disp_scale={_cpp_double(self.disparity_scale)}")

    def validate(self) -> None:
        for field, n in (("encoder_kernels", ENCODER_BLOCKS), ("encoder_channels", ENCODER_BLOCKS),
                         ("decoder_channels", ENCODER_BLOCKS)):
            if len(getattr(self, field)) != n:
                raise ValueError(f"DepthNetConfig.{field} needs {n} entries, got {getattr(self, field)}")
        if self.in_channels < 1 or min(self.encoder_channels) < 1 or min(self.decoder_channels) < 1:
            raise ValueError(f"DepthNetConfig: channel counts must be >= 1: {self.describe()}")
        # conv2d.cpp:31 accepts kernels 1..16; only odd ones give the 'same' size (conv2d.h:10).
        if any(k < 1 or k > 16 or k % 2 == 0 for k in self.encoder_kernels):
            raise ValueError(f"DepthNetConfig: encoder kernels must be odd and in [1, 16]: {self.encoder_kernels}")
        if not self.disparity_scale > 0.0:  # conv2d.cpp:36
            raise ValueError(f"DepthNetConfig: disparity_scale must be > 0, got {self.disparity_scale}")

    def to_json(self) -> Dict[str, object]:
        return {"in_channels": self.in_channels, "encoder_kernels": list(self.encoder_kernels),
                "encoder_channels": list(self.encoder_channels),
                "decoder_channels": list(self.decoder_channels), "disparity_scale": self.disparity_scale,
                "architecture": self.describe()}

    @classmethod
    def from_json(cls, d: Dict[str, object]) -> "DepthNetConfig":
        return cls(in_channels=int(d["in_channels"]), encoder_kernels=tuple(int(v) for v in d["encoder_kernels"]),
                   encoder_channels=tuple(int(v) for v in d["encoder_channels"]),
                   decoder_channels=tuple(int(v) for v in d["decoder_channels"]),
                   disparity_scale=float(d["disparity_scale"]))


@dataclasses.dataclass(frozen=True)
class ConfidenceNetConfig:
    """network_config.h:50-79 (ConfidenceNetConfig): encoder blocks 1..5 of the DepthNet
    table, five upconvs, a sigmoid head."""

    in_channels: int = 3
    encoder_kernels: Tuple[int, ...] = (7, 5, 3, 3, 3)
    encoder_channels: Tuple[int, ...] = (32, 64, 128, 256, 512)
    decoder_channels: Tuple[int, ...] = (256, 128, 64, 32, 16)

    @classmethod
    def paper(cls) -> "ConfidenceNetConfig":
        return cls()

    @classmethod
    def half(cls) -> "ConfidenceNetConfig":
        # network_config.h:59-64
        c = cls()
        return dataclasses.replace(c, encoder_channels=tuple(n // 2 for n in c.encoder_channels),
                                   decoder_channels=tuple(n // 2 for n in c.decoder_channels))

    @classmethod
    def quarter(cls) -> "ConfidenceNetConfig":
        # network_config.h:65-70
        c = cls()
        return dataclasses.replace(c, encoder_channels=tuple(n // 4 for n in c.encoder_channels),
                                   decoder_channels=tuple(n // 4 for n in c.decoder_channels))

    @classmethod
    def tiny(cls) -> "ConfidenceNetConfig":
        # network_config.h:71-76
        return dataclasses.replace(cls(), encoder_channels=(3, 4, 5, 6, 6), decoder_channels=(5, 4, 3, 3, 2))

    def describe(self) -> str:
        """ConfidenceNetConfig::Describe() (network_config.cpp:24-29)."""
        return (f"ConfidenceNet in={self.in_channels} enc_k={_join(self.encoder_kernels)} "
                f"enc_c={_join(self.encoder_channels)} dec_c={_join(self.decoder_channels)}")

    def validate(self) -> None:
        for field in ("encoder_kernels", "encoder_channels", "decoder_channels"):
            if len(getattr(self, field)) != CONFIDENCE_BLOCKS:
                raise ValueError(f"ConfidenceNetConfig.{field} needs {CONFIDENCE_BLOCKS} entries, "
                                 f"got {getattr(self, field)}")
        if self.in_channels < 1 or min(self.encoder_channels) < 1 or min(self.decoder_channels) < 1:
            raise ValueError(f"ConfidenceNetConfig: channel counts must be >= 1: {self.describe()}")
        if any(k < 1 or k > 16 or k % 2 == 0 for k in self.encoder_kernels):
            raise ValueError(f"ConfidenceNetConfig: encoder kernels must be odd and in [1, 16]: "
                             f"{self.encoder_kernels}")

    def to_json(self) -> Dict[str, object]:
        return {"in_channels": self.in_channels, "encoder_kernels": list(self.encoder_kernels),
                "encoder_channels": list(self.encoder_channels),
                "decoder_channels": list(self.decoder_channels), "architecture": self.describe()}

    @classmethod
    def from_json(cls, d: Dict[str, object]) -> "ConfidenceNetConfig":
        return cls(in_channels=int(d["in_channels"]), encoder_kernels=tuple(int(v) for v in d["encoder_kernels"]),
                   encoder_channels=tuple(int(v) for v in d["encoder_channels"]),
                   decoder_channels=tuple(int(v) for v in d["decoder_channels"]))


def configs_for(size: str) -> Tuple[DepthNetConfig, ConfidenceNetConfig]:
    """src/training/training_options.cpp:28-40 (DepthConfigFor / ConfidenceConfigFor)."""
    if size not in SIZES:
        raise ValueError(f"unknown network size '{size}': expected one of {', '.join(SIZES)}")
    return getattr(DepthNetConfig, size)(), getattr(ConfidenceNetConfig, size)()


# ---------------------------------------------------------------- the C++ layer tables


class LayerSpec(NamedTuple):
    """One ConvLayer<T>::Configure call (conv_layer.cpp:5-19)."""

    name: str           # the C++ layer name; its tensors are name + ".weight" / ".bias"
    in_channels: int
    out_channels: int
    kernel: int
    stride: int
    activation: str     # "elu" or "sigmoid" (activation.h:18)


def _encoder_layers(prefix: str, in_channels: int, kernels, channels, out: List[LayerSpec]) -> None:
    # encoder.h:23-31: block i (1-based) registers "<prefix>ia" (stride 2) then "<prefix>ib"
    # (stride 1), both k_i x k_i with ELU, block by block.
    for i in range(len(channels)):
        block = f"{prefix}{i + 1}"
        out.append(LayerSpec(block + "a", in_channels if i == 0 else channels[i - 1], channels[i], kernels[i], 2, "elu"))
        out.append(LayerSpec(block + "b", channels[i], channels[i], kernels[i], 1, "elu"))


def depth_net_layers(config: DepthNetConfig) -> List[LayerSpec]:
    """The DepthNet layers in C++ registration order (depth_net.cpp:22-39)."""
    ec, dc = config.encoder_channels, config.decoder_channels
    layers: List[LayerSpec] = []
    _encoder_layers("enc", config.in_channels, config.encoder_kernels, ec, layers)
    for d in range(ENCODER_BLOCKS):
        j = ENCODER_BLOCKS - d                     # stage 7 .. 1
        skip = j - 2 if j >= 2 else -1             # depth_net.cpp:16 SkipBlock: encoder block index
        takes_disparity = j <= 3                   # depth_net.cpp:17
        # depth_net.cpp:30 UpConv::Define -> upconv.h:31-33: 3x3, stride 1, ELU.
        layers.append(LayerSpec(f"upconv{j}", ec[ENCODER_BLOCKS - 1] if d == 0 else dc[d - 1], dc[d], 3, 1, "elu"))
        # depth_net.cpp:31-33
        iconv_in = dc[d] + (ec[skip] if skip >= 0 else 0) + (2 if takes_disparity else 0)
        layers.append(LayerSpec(f"iconv{j}", iconv_in, dc[d], 3, 1, "elu"))
        if j <= DISPARITY_SCALES:                  # depth_net.cpp:18 HasHead; :34-36
            layers.append(LayerSpec(f"disp{j}", dc[d], 2, 3, 1, "sigmoid"))
    return layers


def confidence_net_layers(config: ConfidenceNetConfig) -> List[LayerSpec]:
    """The ConfidenceNet layers in C++ registration order (confidence_net.cpp:11-20)."""
    ec, dc = config.encoder_channels, config.decoder_channels
    layers: List[LayerSpec] = []
    _encoder_layers("conf.enc", config.in_channels, config.encoder_kernels, ec, layers)
    for d in range(CONFIDENCE_BLOCKS):
        # confidence_net.cpp:15-17: "conf.upconv5" .. "conf.upconv1"
        layers.append(LayerSpec(f"conf.upconv{CONFIDENCE_BLOCKS - d}",
                                ec[CONFIDENCE_BLOCKS - 1] if d == 0 else dc[d - 1], dc[d], 3, 1, "elu"))
    # confidence_net.cpp:18: 3x3 to one channel, sigmoid with scale 1.
    layers.append(LayerSpec("conf.head", dc[CONFIDENCE_BLOCKS - 1], 1, 3, 1, "sigmoid"))
    return layers


def _entries(layers: List[LayerSpec]) -> List[Tuple[str, Tuple[int, ...]]]:
    # conv_layer.cpp:16-18: weight (Co, Ci, k, k) then bias (Co), per layer. ParameterSet::Add
    # (parameter_set.cpp:10-23) lays the tensors one after another in this order in one flat
    # buffer (offset = running total), each tensor row-major.
    out: List[Tuple[str, Tuple[int, ...]]] = []
    for l in layers:
        out.append((l.name + ".weight", (l.out_channels, l.in_channels, l.kernel, l.kernel)))
        out.append((l.name + ".bias", (l.out_channels,)))
    return out


def depth_net_entries(config: DepthNetConfig) -> List[Tuple[str, Tuple[int, ...]]]:
    """(name, shape) of every DepthNet parameter tensor, in the C++ ParameterSet order."""
    return _entries(depth_net_layers(config))


def confidence_net_entries(config: ConfidenceNetConfig) -> List[Tuple[str, Tuple[int, ...]]]:
    """(name, shape) of every ConfidenceNet parameter tensor, in the C++ ParameterSet order."""
    return _entries(confidence_net_layers(config))


# ------------------------------------------------------------------------------ modules


def upsample2x(x: torch.Tensor) -> torch.Tensor:
    """Nearest-neighbour x2 (upsample.cpp:10-20): out[..., 2y + a, 2x + b] = in[..., y, x]."""
    return F.interpolate(x, scale_factor=2.0, mode="nearest")


def _check_input(x: torch.Tensor, multiple: int, net: str, in_channels: int) -> None:
    # network_config.cpp:31-36 (CheckNetworkInput): batch >= 1, then both sides positive
    # multiples of `multiple`; the same wording. The channel check is Python's own (the C++
    # Forward takes a raw pointer and trusts the caller).
    if not isinstance(x, torch.Tensor):
        raise TypeError(f"{net}: input must be a torch.Tensor, got {type(x).__name__}")
    if torch.jit.is_tracing():
        # While tracing (torch.onnx.export) sizes may be traced values: converting them to
        # ints only adds TracerWarnings, and the exporter passes a valid example input.
        return
    if x.dim() != 4:
        raise ValueError(f"{net}: input must be 4-D (N, C, H, W), got shape {tuple(x.shape)}")
    n, c, h, w = (int(v) for v in x.shape)
    if n < 1:
        raise ValueError(f"{net}: batch must be >= 1, got {n}")
    if h < multiple or w < multiple or h % multiple != 0 or w % multiple != 0:
        raise ValueError(f"{net}: input {w}x{h} must have sides that are positive multiples of {multiple}")
    if c != in_channels:
        raise ValueError(f"{net}: input has {c} channels, the network takes {in_channels}")


def _conv(spec: LayerSpec) -> nn.Conv2d:
    # conv2d.h:41 pad = k / 2, symmetric; bias always present (conv_layer.cpp:18).
    return nn.Conv2d(spec.in_channels, spec.out_channels, spec.kernel, stride=spec.stride,
                     padding=spec.kernel // 2, bias=True)


def _check_order(module: nn.Module, expected: List[Tuple[str, Tuple[int, ...]]], net: str) -> None:
    got = [(name, tuple(p.shape)) for name, p in module.named_parameters()]
    if got != expected:  # a bug in this file, not a user error
        raise AssertionError(f"{net}: torch parameters {got} differ from the C++ ParameterSet {expected}")


class DepthNet(nn.Module):
    """depth_net.h:4-17 / depth_net.cpp:67-98.

    encoder block i = 1..7: enc_i = ELU(conv_{k_i, s1}(ELU(conv_{k_i, s2}(enc_{i-1})))), enc_0 = x
    decoder stage j = 7..1: up_j = ELU(upconv_j(nearest_x2(x_{j+1}))), x_8 = enc_7
                            x_j  = ELU(iconv_j(cat(up_j, enc_{j-1} [j >= 2],
                                                   nearest_x2(disp_{j+1}) [j <= 3])))
    heads j = 4..1:         disp_j = disparity_scale * sigmoid(disp_j conv(x_j))

    forward(x) with x (N, in_channels, H, W), H and W positive multiples of 128, returns
    (disp_scale0, ..., disp_scale3): scale s = j - 1 has shape (N, 2, H >> s, W >> s),
    channel 0 the left-view disparity, channel 1 the right-view one, both as a fraction of
    the width of that scale's image (depth_net.h:13-15; multiply by W >> s for pixels).
    The C++ input is the left image, RGB planes in [0, 1] (src/image/image.h:4,
    src/image/cv_convert.cpp:8-35, src/trainer/stereo_batch.h:17).
    """

    SECTION = DEPTH_SECTION
    INPUT_MULTIPLE = DEPTH_INPUT_MULTIPLE

    def __init__(self, config: DepthNetConfig = DepthNetConfig(), size: str = None):
        super().__init__()
        config.validate()
        self.config = config
        self.size = size  # 'paper' / 'half' / 'quarter' / 'tiny' when made by make_networks
        self._layers = depth_net_layers(config)
        for spec in self._layers:  # registration order = C++ ParameterSet order
            self.add_module(spec.name, _conv(spec))
        self._entries = _entries(self._layers)
        _check_order(self, self._entries, "DepthNet")

    def cpp_entries(self) -> List[Tuple[str, Tuple[int, ...]]]:
        """(name, shape) of the C++ ParameterSet entries, in order (= named_parameters())."""
        return list(self._entries)

    def parameter_count(self) -> int:
        """C++ DepthNet::parameter_count() (depth_net.h:56)."""
        return sum(p.numel() for p in self.parameters())

    def forward(self, x: torch.Tensor) -> Tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        _check_input(x, DEPTH_INPUT_MULTIPLE, "DepthNet", self.config.in_channels)
        skips: List[torch.Tensor] = []
        for i in range(1, ENCODER_BLOCKS + 1):  # encoder.h:59-66 (a then b, block by block)
            x = F.elu(getattr(self, f"enc{i}a")(x))
            x = F.elu(getattr(self, f"enc{i}b")(x))
            skips.append(x)
        disparities: List[torch.Tensor] = [None] * DISPARITY_SCALES  # type: ignore[list-item]
        up_disp = None
        for j in range(ENCODER_BLOCKS, 0, -1):  # depth_net.cpp:73-97, stage j = 7 - d
            up = F.elu(getattr(self, f"upconv{j}")(upsample2x(x)))  # upconv.h:46-60
            parts = [up]                                             # depth_net.cpp:78-83
            if j >= 2:
                parts.append(skips[j - 2])
            if j <= 3:
                parts.append(up_disp)
            x = F.elu(getattr(self, f"iconv{j}")(torch.cat(parts, dim=1) if len(parts) > 1 else up))
            if j <= DISPARITY_SCALES:                                # depth_net.cpp:87-95
                disp = self.config.disparity_scale * torch.sigmoid(getattr(self, f"disp{j}")(x))
                disparities[j - 1] = disp
                if j >= 2:
                    up_disp = upsample2x(disp)
        return tuple(disparities)  # type: ignore[return-value]


class _LayerGroup(nn.Module):
    """A container without forward: gives ConfidenceNet's parameters the C++ "conf." prefix."""


class ConfidenceNet(nn.Module):
    """confidence_net.h:4-10 / confidence_net.cpp:39-51.

    encoder blocks 1..5 as DepthNet's, five upconvs u = ELU(conv3x3(nearest_x2(u_prev)))
    without skips, head P = sigmoid(conv3x3(u)) with one channel at full resolution.
    forward(x) with x (N, in_channels, H, W), H and W positive multiples of 32, returns
    (N, 1, H, W) in [0, 1].
    """

    SECTION = CONFIDENCE_SECTION
    INPUT_MULTIPLE = CONFIDENCE_INPUT_MULTIPLE

    def __init__(self, config: ConfidenceNetConfig = ConfidenceNetConfig(), size: str = None):
        super().__init__()
        config.validate()
        self.config = config
        self.size = size
        self._layers = confidence_net_layers(config)
        self.conf = _LayerGroup()
        for spec in self._layers:
            assert spec.name.startswith("conf.")
            self.conf.add_module(spec.name[len("conf."):], _conv(spec))
        self._entries = _entries(self._layers)
        _check_order(self, self._entries, "ConfidenceNet")

    def cpp_entries(self) -> List[Tuple[str, Tuple[int, ...]]]:
        return list(self._entries)

    def parameter_count(self) -> int:
        return sum(p.numel() for p in self.parameters())

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        _check_input(x, CONFIDENCE_INPUT_MULTIPLE, "ConfidenceNet", self.config.in_channels)
        layers = self.conf
        for i in range(1, CONFIDENCE_BLOCKS + 1):
            x = F.elu(getattr(layers, f"enc{i}a")(x))
            x = F.elu(getattr(layers, f"enc{i}b")(x))
        for j in range(CONFIDENCE_BLOCKS, 0, -1):  # confidence_net.cpp:46-49
            x = F.elu(getattr(layers, f"upconv{j}")(upsample2x(x)))
        return torch.sigmoid(layers.head(x))       # scale 1.0 (confidence_net.cpp:18)


def make_networks(size: str) -> Tuple[DepthNet, ConfidenceNet]:
    """The two networks of a C++ run with --net <size> (training_options.cpp:91-93)."""
    depth_config, confidence_config = configs_for(size)
    return DepthNet(depth_config, size=size), ConfidenceNet(confidence_config, size=size)


def describe_for(size: str) -> Dict[str, str]:
    """{section name: the architecture string a checkpoint of that size stores}."""
    d, c = configs_for(size)
    return {DEPTH_SECTION: d.describe(), CONFIDENCE_SECTION: c.describe()}


def entries_for(size: str) -> Dict[str, List[Tuple[str, Tuple[int, ...]]]]:
    """{section name: the C++ tensor table of that size}."""
    d, c = configs_for(size)
    return OrderedDict(((DEPTH_SECTION, depth_net_entries(d)), (CONFIDENCE_SECTION, confidence_net_entries(c))))
