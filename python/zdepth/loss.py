"""The training loss of the paper (Eq. 2, its SSIM + L1 variant, and Eq. 9) in PyTorch.

A twin of the C++ definition, written from ``src/losses/paper_loss.h`` (the one definition
of Eq. 2) and the layers it names, so that autograd's gradient of this loss can be compared
with the trainer's analytic backward. Conventions, all as in the C++:

* Disparity ``d`` of scale ``s`` and view ``v`` is a fraction of the width (DepthNet's
  output, channel 0 left, 1 right); every per-pixel term samples at ``p = W_s d`` pixels.
* The left view reads the right image at ``x - p``, the right view the left image at
  ``x + p`` (``src/image/stereo_view.h``).
* The one sampler (``src/image/horizontal_sampler.h``) interpolates linearly along the row
  and clamps to the edge pixel; a clamped position (``u <= 0`` or ``u >= W - 1``) has no
  derivative. Rows outside the image read the edge row.
* ``L_PM`` (Eq. 3-4): regularised ZNCC of the n x n target patch (integer columns clamped)
  against the source patch with every sample shifted by the centre disparity;
  ``C = (cov - eps) / (sqrt(var_l var_r + 1e-30) + eps)``, ``l = 1 - (1 + C) / 2``.
* ``L_VR`` (Eq. 5): mean over channels of ``|T - S(x -+ p)|``.
* ``L_DS`` (Eq. 6): forward differences of ``p`` weighted by ``exp(-mean_c |dI|)`` of the
  view's own image; the last column (row) has no x (y) term; the mean divides by ``H W``;
  then times ``1 / W_s`` (width units).
* ``L_DC`` (Eq. 7): ``|p - o(x -+ p)|`` with the other view's disparity ``o`` (pixels)
  sampled on the row; times ``1 / W_s``.
* ``L_SSIM`` (Godard et al.): monodepth's 3x3 SSIM of the target against the warped source
  (each sample at its own disparity), ``clip((1 - SSIM) / 2, 0, 1)``, mean over channels
  and the ``(H - 2)(W - 2)`` interior (VALID pooling).
* Per scale and view the per-pixel mean, then the mean over the 2 views and 4 scales, then
  Eq. 2's weights (0.5, 1, 0.1, 1), or ``0.85 L_SSIM + 0.15 L_VR + w_d L_DS + w_c L_DC``.
* The batch loss is the mean over the items; ``L_conf`` (Eq. 9) is the mean of
  ``|(1 - L_PM) - P|`` over the full-resolution pixels, ``L_PM`` of the left view taken as a
  constant ("static copy").

The pyramid of an image is the 2 x 2 area mean (OpenCV's INTER_AREA at an exact halving, as
``src/image/pyramid.cpp``), the grey image the mean of the channels. ``torch.abs`` and
``torch.sign`` have derivative 0 at 0, as the C++ ``SignOf``; ``torch.clamp`` passes the
derivative on its closed interval, as ``SsimWithSlopes``.
"""

from dataclasses import dataclass, field
from typing import Dict, List, Tuple

import torch
import torch.nn.functional as F

SCALES = 4
ZNCC_EPSILON = 1e-6
ZNCC_SQRT_FLOOR = 1e-30
SSIM_C1 = 0.01 ** 2
SSIM_C2 = 0.03 ** 2


@dataclass
class LossOptions:
    """``--loss zncc|l1|ssim_l1`` and the weights of Eq. 2 (``src/training/training_options.h``)."""

    loss: str = "zncc"
    w_p: float = 0.5
    w_v: float = 1.0
    w_d: float = 0.1
    w_c: float = 1.0
    patch_sizes: Tuple[int, int, int, int] = (5, 5, 7, 9)
    zncc_epsilon: float = ZNCC_EPSILON
    ssim_alpha: float = 0.85
    # The negative control of the C++ checks: the named term's contribution enters with
    # its sign flipped ("pm", "vr", "ds", "dc", "ssim"; "" = none). Here it flips the
    # term in the total itself, so that autograd's gradient is the flipped one.
    flipped_term: str = ""

    def __post_init__(self):
        if self.loss not in ("zncc", "l1", "ssim_l1"):
            raise ValueError(f"loss must be zncc, l1 or ssim_l1, not '{self.loss}'")
        if self.loss == "l1":
            self.w_p = 0.0
        for n in self.patch_sizes:
            if n < 1 or n % 2 == 0 or n > 15:
                raise ValueError(f"patch sizes must be odd in 1..15, got {self.patch_sizes}")

    def weight(self, term: str) -> float:
        """d L_total / d L_X (``TotalWeight`` of ``src/losses/paper_loss.cpp``)."""
        sign = -1.0 if term == self.flipped_term else 1.0
        if self.loss == "ssim_l1":
            w = {"pm": 0.0, "vr": 1.0 - self.ssim_alpha, "ds": self.w_d, "dc": self.w_c,
                 "ssim": self.ssim_alpha}[term]
        else:
            w = {"pm": self.w_p, "vr": self.w_v, "ds": self.w_d, "dc": self.w_c, "ssim": 0.0}[term]
        return sign * w


@dataclass
class StereoPyramid:
    """The images the losses read at 4 scales (``src/losses/stereo_pyramid.h``)."""

    colour: Dict[str, List[torch.Tensor]] = field(default_factory=dict)  # view -> [(N, C, H_s, W_s)]
    grey: Dict[str, List[torch.Tensor]] = field(default_factory=dict)    # view -> [(N, 1, H_s, W_s)]
    edge_x: Dict[str, List[torch.Tensor]] = field(default_factory=dict)  # view -> [(N, 1, H_s, W_s)]
    edge_y: Dict[str, List[torch.Tensor]] = field(default_factory=dict)


def _edge_weights(image: torch.Tensor) -> Tuple[torch.Tensor, torch.Tensor]:
    """exp(-mean_c |I(x+1) - I(x)|), 0 in the last column; the same along y, 0 in the last row."""
    wx = torch.zeros_like(image[:, :1])
    wy = torch.zeros_like(image[:, :1])
    wx[..., :, :-1] = torch.exp(-(image[..., :, 1:] - image[..., :, :-1]).abs().mean(1, keepdim=True))
    wy[..., :-1, :] = torch.exp(-(image[..., 1:, :] - image[..., :-1, :]).abs().mean(1, keepdim=True))
    return wx, wy


def build_pyramid(left: torch.Tensor, right: torch.Tensor) -> StereoPyramid:
    """left, right: (N, C, H, W) in [0, 1], H and W divisible by 8 (4 exact halvings)."""
    if left.shape != right.shape or left.dim() != 4:
        raise ValueError(f"the views differ or are not (N, C, H, W): {tuple(left.shape)}, {tuple(right.shape)}")
    h, w = left.shape[-2:]
    if h % 8 or w % 8 or h < 16 or w < 16:
        raise ValueError(f"the views are {w}x{h}; 4 scales need sides that are multiples of 8, >= 16")
    p = StereoPyramid()
    for view, image in (("left", left), ("right", right)):
        levels = [image.detach()]
        for _ in range(1, SCALES):
            levels.append(F.avg_pool2d(levels[-1], 2))
        p.colour[view] = levels
        p.grey[view] = [level.mean(1, keepdim=True) for level in levels]
        weights = [_edge_weights(level) for level in levels]
        p.edge_x[view] = [wx for wx, _ in weights]
        p.edge_y[view] = [wy for _, wy in weights]
    return p


def sample_rows(image: torch.Tensor, u: torch.Tensor) -> torch.Tensor:
    """The shared sampler: image (N, C, H, W) read on each row at positions u (N, 1, H, W') px.

    Linear between taps i0 = clamp(floor(u), 0, W - 2) and i0 + 1; u clamped to [0, W - 1],
    where the sample carries no derivative with respect to u.
    """
    width = image.shape[-1]
    inside = (u > 0) & (u < width - 1)
    clamped = u.detach().clamp(0.0, width - 1.0)
    position = torch.where(inside, u, clamped)
    i0 = clamped.floor().clamp(0, width - 2).long()
    t = position - i0.to(position.dtype)
    channels = image.shape[1]
    i0 = i0.expand(-1, channels, -1, -1)
    a = torch.gather(image, 3, i0)
    b = torch.gather(image, 3, i0 + 1)
    return a + (b - a) * t


def _pixel_grid(like: torch.Tensor) -> torch.Tensor:
    """x (pixel column index) as a (1, 1, 1, W) tensor of like's dtype and device."""
    return torch.arange(like.shape[-1], dtype=like.dtype, device=like.device).view(1, 1, 1, -1)


def _direction(view: str) -> float:
    return -1.0 if view == "left" else 1.0


def patch_matching_map(target: torch.Tensor, source: torch.Tensor, p: torch.Tensor, direction: float,
                       n: int, eps: float) -> torch.Tensor:
    """Per-pixel L_PM (N, 1, H, W) of grey target, source for disparity p (N, 1, H, W) pixels."""
    _, _, height, width = target.shape
    r = n // 2
    x = _pixel_grid(target)
    target_rows = F.pad(target, (0, 0, r, r), mode="replicate")  # rows beyond the image: the edge row
    source_rows = F.pad(source, (0, 0, r, r), mode="replicate")
    target_cols = F.pad(target_rows, (r, r, 0, 0), mode="replicate")  # integer columns clamped
    samples_l, samples_s = [], []
    for j in range(n):
        s_row = source_rows[:, :, j:j + height, :]
        for i in range(n):
            samples_l.append(target_cols[:, :, j:j + height, i:i + width])
            samples_s.append(sample_rows(s_row, x + (i - r) + direction * p))
    l = torch.stack(samples_l, 0)
    s = torch.stack(samples_s, 0)
    count = n * n
    a = l - l.mean(0, keepdim=True)
    b = s - s.mean(0, keepdim=True)
    cov = (a * b).sum(0) / count
    var_l = (a * a).sum(0) / count
    var_r = (b * b).sum(0) / count
    norm = torch.sqrt(var_l * var_r + ZNCC_SQRT_FLOOR) + eps
    zncc = (cov - eps) / norm
    return 1.0 - (1.0 + zncc) / 2.0


def view_reconstruction_map(target: torch.Tensor, source: torch.Tensor, p: torch.Tensor,
                            direction: float) -> torch.Tensor:
    warped = sample_rows(source, _pixel_grid(target) + direction * p)
    return (target - warped).abs().mean(1, keepdim=True)


def smoothness_map(p: torch.Tensor, wx: torch.Tensor, wy: torch.Tensor) -> torch.Tensor:
    l = torch.zeros_like(p)
    l = l + F.pad((p[..., :, 1:] - p[..., :, :-1]).abs() * wx[..., :, :-1], (0, 1, 0, 0))
    l = l + F.pad((p[..., 1:, :] - p[..., :-1, :]).abs() * wy[..., :-1, :], (0, 0, 0, 1))
    return l


def consistency_map(p: torch.Tensor, p_other: torch.Tensor, direction: float) -> torch.Tensor:
    return (p - sample_rows(p_other, _pixel_grid(p) + direction * p)).abs()


def ssim_map(target: torch.Tensor, source: torch.Tensor, p: torch.Tensor, direction: float) -> torch.Tensor:
    """Per-window l (N, 1, H - 2, W - 2), mean over channels, of monodepth's 3x3 SSIM."""
    warped = sample_rows(source, _pixel_grid(target) + direction * p)
    mu_x = F.avg_pool2d(target, 3, 1)
    mu_y = F.avg_pool2d(warped, 3, 1)
    e_xx = F.avg_pool2d(target * target, 3, 1)
    e_yy = F.avg_pool2d(warped * warped, 3, 1)
    e_xy = F.avg_pool2d(target * warped, 3, 1)
    a1 = 2.0 * mu_x * mu_y + SSIM_C1
    a2 = 2.0 * (e_xy - mu_x * mu_y) + SSIM_C2
    b1 = mu_x * mu_x + mu_y * mu_y + SSIM_C1
    b2 = (e_xx - mu_x * mu_x) + (e_yy - mu_y * mu_y) + SSIM_C2
    ssim = a1 * a2 / (b1 * b2)
    return torch.clamp((1.0 - ssim) / 2.0, 0.0, 1.0).mean(1, keepdim=True)


TERMS = ("pm", "vr", "ds", "dc", "ssim")


def stereo_loss(pyramid: StereoPyramid, disparities: List[torch.Tensor], options: LossOptions):
    """L_total of a batch (the mean over its items) and its terms.

    disparities: DepthNet's 4 outputs, scale 0..3, each (N, 2, H_s, W_s) width fractions.
    Returns (total, terms, lpm_left_full): total a 0-dim tensor; terms a dict of the
    term means L_X (0-dim tensors, over views, scales and items); lpm_left_full the
    per-pixel L_PM of the left view at full resolution (N, 1, H, W), detached.
    """
    batch = disparities[0].shape[0]
    sums = {t: 0.0 for t in TERMS}
    lpm_left_full = None
    for s in range(SCALES):
        d = disparities[s]
        width = d.shape[-1]
        for v, (view, other) in enumerate((("left", "right"), ("right", "left"))):
            direction = _direction(view)
            p = d[:, v:v + 1] * width
            p_other = d[:, 1 - v:2 - v] * width
            pm = patch_matching_map(pyramid.grey[view][s], pyramid.grey[other][s], p, direction,
                                    options.patch_sizes[s], options.zncc_epsilon)
            if s == 0 and view == "left":
                lpm_left_full = pm.detach()
            means = {
                "pm": pm.mean(dim=(1, 2, 3)),
                "vr": view_reconstruction_map(pyramid.colour[view][s], pyramid.colour[other][s], p,
                                              direction).mean(dim=(1, 2, 3)),
                "ds": smoothness_map(p, pyramid.edge_x[view][s], pyramid.edge_y[view][s]).mean(dim=(1, 2, 3)) / width,
                "dc": consistency_map(p, p_other, direction).mean(dim=(1, 2, 3)) / width,
            }
            if options.loss == "ssim_l1":
                means["ssim"] = ssim_map(pyramid.colour[view][s], pyramid.colour[other][s], p,
                                         direction).mean(dim=(1, 2, 3))
            for t, m in means.items():
                sums[t] = sums[t] + m.sum() / batch  # the batch mean of the items' values
    terms = {t: (sums[t] / (2 * SCALES) if torch.is_tensor(sums[t]) else torch.zeros((), dtype=disparities[0].dtype))
             for t in TERMS}
    total = sum(options.weight(t) * terms[t] for t in TERMS)
    return total, terms, lpm_left_full


def confidence_loss(confidence: torch.Tensor, lpm_left_full: torch.Tensor, flipped: bool = False) -> torch.Tensor:
    """Eq. 9: mean over items and full-resolution pixels of |(1 - L_PM) - P|; L_PM a constant."""
    loss = (confidence - (1.0 - lpm_left_full.detach())).abs().mean()
    return -loss if flipped else loss
