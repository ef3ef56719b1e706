"""The training loss of the paper (Eq. 2, its SSIM + L1 variant, and Eq. 9) in PyTorch.

A twin of the C++ definition, written from ``src/losses/paper_loss.h`` (the one definition
of Eq. 2) and the layers it names, so that autograd's gradient of this loss can be compared
with the trainer's analytic backward (``src/losses/stereo_loss.cpp``). Conventions, all as in
the C++:

* Disparity ``d`` of scale ``s`` and view ``v`` is a fraction of the width (DepthNet's
  output, channel 0 left, 1 right); every per-pixel term samples at ``p = W_s d`` pixels.
* The left view reads the right image at ``x - p``, the right view the left image at
  ``x + p`` (``src/image/stereo_view.h``).
* The one sampler (``src/image/horizontal_sampler.h``) interpolates linearly along the row
  between taps ``i0 = clamp(floor(u), 0, W - 2)`` and ``i0 + 1`` and clamps to the edge
  pixel; a clamped position (``u <= 0`` or ``u >= W - 1``) has no derivative, an interior
  integer position the right-hand slope. Rows outside the image read the edge row.
* ``L_PM`` (Eq. 3-4, ``src/image/patch_statistics.h``): regularised ZNCC of the n x n grey
  target patch (integer columns and rows clamped) against the grey source patch with every
  sample shifted by the centre disparity (fronto-parallel);
  ``C = (cov - eps) / (sqrt(var_l var_r + 1e-30) + eps)`` with eps = 1e-6 and the moments
  over n^2, ``l = 1 - (1 + C) / 2``; n = 5, 5, 7, 9 from full scale to 1/8.
* ``L_VR`` (Eq. 5): mean over channels of ``|T - S(x -+ p)|``.
* ``L_DS`` (Eq. 6): forward differences of ``p`` weighted by ``exp(-mean_c |dI|)`` of the
  view's own colour image; the last column (row) has no x (y) term; the mean divides by
  ``H W``; then times ``1 / W_s`` (width units).
* ``L_DC`` (Eq. 7): ``|p - o(x -+ p)|`` with the other view's disparity ``o`` (pixels)
  sampled on the row; the gradient reaches both views (no detach); times ``1 / W_s``.
* ``L_SSIM`` (Godard et al.): monodepth's 3x3 SSIM (plain means, C1 = 0.01^2, C2 = 0.03^2)
  of the target against the warped source (each sample at its own disparity),
  ``clip((1 - SSIM) / 2, 0, 1)``, mean over channels and the ``(H - 2)(W - 2)`` interior
  (VALID pooling).
* Per scale and view the per-pixel mean, then the mean over the 2 views and 4 scales (every
  scale weighs the same), then Eq. 2's weights (0.5, 1, 0.1, 1), or
  ``0.85 L_SSIM + 0.15 L_VR + w_d L_DS + w_c L_DC`` (``--loss ssim_l1``; ``--loss l1`` is
  Eq. 2 with w_p = 0). L_PM is computed under every loss (the ConfidenceNet target).
* The batch loss is the mean over the items; ``L_conf`` (Eq. 9) is the mean of
  ``|(1 - L_PM) - P|`` over the items and full-resolution pixels, ``L_PM`` the per-pixel
  patch cost of the left view at scale 0, detached ("static copy": no gradient reaches
  DepthNet through the confidence loss).

The images are constants (no gradient). The pyramid of an image is the 2 x 2 area mean
(OpenCV's INTER_AREA at an exact halving, ``src/image/pyramid.cpp``), the grey image the
mean of the channels, the edge weights those of ``src/losses/disparity_smoothness_loss.cpp``.
``torch.abs`` has derivative 0 at 0, as the C++ ``SignOf``; ``torch.clamp`` passes the
derivative on its closed interval, as ``SsimWithSlopes``.

Precision: the C++ evaluates every loss layer in double from float images and disparities.
In float32 the moments of ZNCC and SSIM (E[v^2] - mu^2 of nearly constant windows) lose
digits to cancellation, so compare gradients with the loss (and the networks) in float64:
``model.double()`` and double images; the module works in the dtype it is given.
"""

from dataclasses import dataclass, field
from typing import Dict, List, Mapping, Optional, Tuple

import torch
import torch.nn.functional as F

SCALES = 4
ZNCC_EPSILON = 1e-6       # src/image/patch_statistics.h kZnccEpsilon
ZNCC_SQRT_FLOOR = 1e-30   # kZnccSqrtFloor
SSIM_C1 = 0.01 ** 2       # src/image/ssim_window.h
SSIM_C2 = 0.03 ** 2
TERMS = ("pm", "vr", "ds", "dc", "ssim")


@dataclass
class LossOptions:
    """``--loss zncc|l1|ssim_l1``, the weights of Eq. 2 and the patch sizes
    (``src/losses/paper_loss.h`` StereoLossOptions, ``experiments/train/main.cpp`` flags)."""

    loss: str = "zncc"
    w_p: float = 0.5
    w_v: float = 1.0
    w_d: float = 0.1
    w_c: float = 1.0
    patch_sizes: Tuple[int, int, int, int] = (5, 5, 7, 9)
    zncc_epsilon: float = ZNCC_EPSILON
    ssim_alpha: float = 0.85
    # Negative control: the named term ("pm", "vr", "ds", "dc", "ssim"; "" = none) enters the
    # total with its sign flipped, so that autograd's gradient is the one the C++ computes
    # under --flipped_backward <term> (experiments/step_gradients; StereoLossOptions::
    # flipped_backward, which flips only that term's backward: the C++ values and total stay
    # the unflipped ones, while here the returned total is the flipped sum).
    flipped_term: str = ""

    def __post_init__(self):
        if self.loss not in ("zncc", "l1", "ssim_l1"):
            raise ValueError(f"loss must be zncc, l1 or ssim_l1, not '{self.loss}'")
        if self.loss == "l1":
            self.w_p = 0.0  # experiments/train/main.cpp: --loss l1 is Eq. 2 with w_p = 0
        self.patch_sizes = tuple(int(n) for n in self.patch_sizes)
        if len(self.patch_sizes) != SCALES or any(n < 1 or n % 2 == 0 or n > 15 for n in self.patch_sizes):
            raise ValueError(f"patch sizes must be 4 odd numbers in 1..15, got {self.patch_sizes}")
        if self.flipped_term not in ("",) + TERMS:
            raise ValueError(f"flipped_term must be one of {TERMS} or '', not '{self.flipped_term}'")
        if not 0.0 <= self.ssim_alpha <= 1.0 or not self.zncc_epsilon > 0.0:
            raise ValueError("ssim_alpha must be in [0, 1] and zncc_epsilon > 0")

    @classmethod
    def from_run_options(cls, options: Mapping[str, str]) -> "LossOptions":
        """The loss of a training run from its record's options (Checkpoint.run_options():
        loss, w_p, w_v, w_d, w_c, patch_sizes; src/training/training_options.cpp
        RunDefiningOptions). Missing keys take the defaults."""
        kwargs = {"loss": options.get("loss", "zncc")}
        for key in ("w_p", "w_v", "w_d", "w_c"):
            if key in options:
                kwargs[key] = float(options[key])
        if "patch_sizes" in options:
            kwargs["patch_sizes"] = tuple(int(n) for n in options["patch_sizes"].split(","))
        return cls(**kwargs)

    def weight(self, term: str) -> float:
        """d L_total / d L_X (``TotalWeight`` of ``src/losses/paper_loss.cpp``), times -1 for
        the flipped term."""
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
    """exp(-mean_c |I(x+1) - I(x)|), 0 in the last column; the same along y, 0 in the last row
    (ComputeEdgeWeightMaps, src/image/edge_weight.h)."""
    wx = torch.zeros_like(image[:, :1])
    wy = torch.zeros_like(image[:, :1])
    wx[..., :, :-1] = torch.exp(-(image[..., :, 1:] - image[..., :, :-1]).abs().mean(1, keepdim=True))
    wy[..., :-1, :] = torch.exp(-(image[..., 1:, :] - image[..., :-1, :]).abs().mean(1, keepdim=True))
    return wx, wy


def build_pyramid(left: torch.Tensor, right: torch.Tensor) -> StereoPyramid:
    """left, right: (N, C, H, W) in [0, 1], H and W divisible by 8 (4 exact halvings, as the
    network's inputs, multiples of 128, always are); the pyramid has their dtype."""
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


def sample_rows(image: torch.Tensor, u: torch.Tensor, u_taps: Optional[torch.Tensor] = None) -> torch.Tensor:
    """The shared sampler: image (N, C, H, W) read on each row at positions u (N, 1, H, W) px.

    Linear between taps i0 = clamp(floor(u), 0, W - 2) and i0 + 1; u clamped to [0, W - 1],
    where the sample carries no derivative with respect to u (TapsAt / SampleSlope). The
    gradient with respect to image (the other view's disparity in L_DC) goes to both taps.
    u_taps (default u): the positions that choose the taps and the clamp, see
    LossOptions.taps_from_float32.
    """
    width = image.shape[-1]
    branch = (u if u_taps is None else u_taps).detach()
    inside = (branch > 0) & (branch < width - 1)
    clamped = branch.clamp(0.0, width - 1.0)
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
                       n: int, eps: float = ZNCC_EPSILON, p_taps: Optional[torch.Tensor] = None) -> torch.Tensor:
    """Per-pixel L_PM (N, 1, H, W) of grey target, source for disparity p (N, 1, H, W) pixels
    (PatchMatchingRow / ShiftedPatchZnccBlock). p_taps (default p): the disparity that
    chooses the sampler's taps (LossOptions.taps_from_float32), as in every map below."""
    p_taps = p if p_taps is None else p_taps
    _, _, height, width = target.shape
    r = n // 2
    x = _pixel_grid(p)
    target_rows = F.pad(target, (0, 0, r, r), mode="replicate")  # rows beyond the image: the edge row
    source_rows = F.pad(source, (0, 0, r, r), mode="replicate")
    target_cols = F.pad(target_rows, (r, r, 0, 0), mode="replicate")  # integer columns clamped
    samples_l, samples_s = [], []
    for j in range(n):
        s_row = source_rows[:, :, j:j + height, :]
        for i in range(n):
            samples_l.append(target_cols[:, :, j:j + height, i:i + width])
            # Source columns are not clamped before sampling: the sampler clamps x + i - r + s p.
            samples_s.append(sample_rows(s_row, x + (i - r) + direction * p, x + (i - r) + direction * p_taps))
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
                            direction: float, p_taps: Optional[torch.Tensor] = None) -> torch.Tensor:
    """Per-pixel L_VR (N, 1, H, W) (ViewReconstructionRow)."""
    p_taps = p if p_taps is None else p_taps
    warped = sample_rows(source, _pixel_grid(p) + direction * p, _pixel_grid(p) + direction * p_taps)
    return (target - warped).abs().mean(1, keepdim=True)


def smoothness_map(p: torch.Tensor, wx: torch.Tensor, wy: torch.Tensor) -> torch.Tensor:
    """Per-pixel L_DS in pixels (N, 1, H, W) (DisparitySmoothnessRow)."""
    l = torch.zeros_like(p)
    l = l + F.pad((p[..., :, 1:] - p[..., :, :-1]).abs() * wx[..., :, :-1], (0, 1, 0, 0))
    l = l + F.pad((p[..., 1:, :] - p[..., :-1, :]).abs() * wy[..., :-1, :], (0, 0, 0, 1))
    return l


def consistency_map(p: torch.Tensor, p_other: torch.Tensor, direction: float,
                    p_taps: Optional[torch.Tensor] = None) -> torch.Tensor:
    """Per-pixel L_DC in pixels (N, 1, H, W) (LrConsistencyRow)."""
    p_taps = p if p_taps is None else p_taps
    return (p - sample_rows(p_other, _pixel_grid(p) + direction * p, _pixel_grid(p) + direction * p_taps)).abs()


def ssim_map(target: torch.Tensor, source: torch.Tensor, p: torch.Tensor, direction: float,
             p_taps: Optional[torch.Tensor] = None) -> torch.Tensor:
    """Per-window l (N, 1, H - 2, W - 2), mean over channels, of monodepth's 3x3 SSIM (SsimRow)."""
    p_taps = p if p_taps is None else p_taps
    warped = sample_rows(source, _pixel_grid(p) + direction * p, _pixel_grid(p) + direction * p_taps)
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


def stereo_loss(pyramid: StereoPyramid, disparities: List[torch.Tensor], options: LossOptions,
                branch_disparities: Optional[List[torch.Tensor]] = None):
    """L_total of a batch (the mean over its items) and its terms.

    disparities: DepthNet's 4 outputs, scale 0..3, each (N, 2, H_s, W_s) width fractions.
    branch_disparities (default: disparities): the disparities, of the same shapes, whose
    positions choose the sampler's taps. The sampler's derivative is one-sided at integer
    positions; a check against another implementation passes that implementation's own
    disparities here, so that both take the same side. (The C++ float32 DepthNet's outputs
    differ from a float64 twin's by ~1e-6 relative; where a position lies that close to an
    integer, the two take the slopes of different neighbour pairs, and one such pixel moved
    a full-scale layer's gradient by 8e-4 relative. The values still use `disparities`.)
    Returns (total, terms, lpm_left_full): total a 0-dim tensor; terms a dict of the
    term means L_X (0-dim tensors, over views, scales and items; "ssim" 0 unless ssim_l1)
    in the units of StereoLossForwardBackward's LossTerms; lpm_left_full the per-pixel L_PM
    of the left view at full resolution (N, 1, H, W), detached (the ConfidenceNet target).
    """
    if len(disparities) != SCALES:
        raise ValueError(f"need the {SCALES} disparity scales, got {len(disparities)}")
    batch = disparities[0].shape[0]
    sums: Dict[str, object] = {t: 0.0 for t in TERMS}
    lpm_left_full: Optional[torch.Tensor] = None
    for s in range(SCALES):
        d = disparities[s]
        width = d.shape[-1]
        if tuple(pyramid.grey["left"][s].shape[-2:]) != tuple(d.shape[-2:]) or d.shape[1] != 2:
            raise ValueError(f"scale {s}: disparity {tuple(d.shape)} does not fit the pyramid "
                             f"{tuple(pyramid.colour['left'][s].shape)}")
        for v, (view, other) in enumerate((("left", "right"), ("right", "left"))):
            direction = _direction(view)
            p = d[:, v:v + 1] * width
            p_other = d[:, 1 - v:2 - v] * width
            branch = d if branch_disparities is None else branch_disparities[s].to(d.dtype)
            p_taps = branch[:, v:v + 1].detach() * width
            pm = patch_matching_map(pyramid.grey[view][s], pyramid.grey[other][s], p, direction,
                                    options.patch_sizes[s], options.zncc_epsilon, p_taps)
            if s == 0 and view == "left":
                lpm_left_full = pm.detach()
            means = {
                "pm": pm.mean(dim=(1, 2, 3)),
                "vr": view_reconstruction_map(pyramid.colour[view][s], pyramid.colour[other][s], p,
                                              direction, p_taps).mean(dim=(1, 2, 3)),
                "ds": smoothness_map(p, pyramid.edge_x[view][s], pyramid.edge_y[view][s]).mean(dim=(1, 2, 3)) / width,
                "dc": consistency_map(p, p_other, direction, p_taps).mean(dim=(1, 2, 3)) / width,
            }
            if options.loss == "ssim_l1":
                means["ssim"] = ssim_map(pyramid.colour[view][s], pyramid.colour[other][s], p,
                                         direction, p_taps).mean(dim=(1, 2, 3))
            for t, m in means.items():
                sums[t] = sums[t] + m.sum() / batch  # the batch mean of the items' values
    dtype, device = disparities[0].dtype, disparities[0].device
    terms = {t: (sums[t] / (2 * SCALES) if torch.is_tensor(sums[t]) else torch.zeros((), dtype=dtype, device=device))
             for t in TERMS}
    total = sum(options.weight(t) * terms[t] for t in TERMS)
    return total, terms, lpm_left_full


def confidence_loss(confidence: torch.Tensor, lpm_left_full: torch.Tensor, flipped: bool = False) -> torch.Tensor:
    """Eq. 9: mean over items and full-resolution pixels of |(1 - L_PM) - P|; L_PM a constant
    (src/losses/confidence_loss.h). flipped: the sign of the C++ Trainer's negative control
    (TrainerOptions::flipped_confidence_backward)."""
    loss = (confidence - (1.0 - lpm_left_full.detach())).abs().mean()
    return -loss if flipped else loss


def training_step_loss(depth_net, confidence_net, left: torch.Tensor, right: torch.Tensor,
                       options: LossOptions, train_confidence: bool = True,
                       branch_disparities: Optional[List[torch.Tensor]] = None):
    """The losses of one C++ Trainer step (src/trainer/trainer.cpp Losses): DepthNet and
    ConfidenceNet on the left images, Eq. 2 at 4 scales and both views, Eq. 9 against the
    detached full-scale left L_PM. left, right: (N, 3, H, W) in [0, 1] in the networks'
    dtype. Returns a dict: total (L_total + L_conf, what to call backward() on), depth
    (L_total), confidence (L_conf, or None), terms, disparities, confidence_map, lpm.
    DepthNet's parameters get dL_total only, ConfidenceNet's dL_conf only, as in the C++.
    branch_disparities: see stereo_loss."""
    disparities = depth_net(left)
    pyramid = build_pyramid(left, right)
    depth_total, terms, lpm = stereo_loss(pyramid, list(disparities), options, branch_disparities)
    confidence_map = l_conf = None
    total = depth_total
    if train_confidence:
        confidence_map = confidence_net(left)
        l_conf = confidence_loss(confidence_map, lpm)
        total = depth_total + l_conf
    return {"total": total, "depth": depth_total, "confidence": l_conf, "terms": terms,
            "disparities": disparities, "confidence_map": confidence_map, "lpm": lpm}
