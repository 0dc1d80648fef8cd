"""homebot's detector network (PyTorch, training only): a small CenterNet on the half-size frame.

CenterNet (Zhou et al., *Objects as Points*, 2019) predicts, on a grid of stride 4, one heatmap per
class (a peak at each object's centre), the box size and the sub-cell offset of the centre: no
anchors, no NMS beyond a 3x3 max filter, and one small output tensor that OpenCV's DNN module runs
and numpy decodes. The input is the 640x480 frame shrunk to 320x240 (objects the robot must grasp
are 10 px or more there); the backbone is a plain stride-2 conv pyramid (BN + ReLU, 16 to 96
channels) down to stride 32 for context, with an FPN-style top-down path back to stride 4 (one
output cell per 8x8 pixels of the full frame): about 0.2 GMAC per frame, trained in minutes on two
CPU cores, about 1 MB as ONNX.

The network takes raw RGB 0-255 (N x 3 x H x W, H and W divisible by 4) and normalises inside, so
the runtime needs no preprocessing beyond the layout. Output: N x (C + 4) x H/4 x W/4 = class
heatmaps (sigmoid applied), then log box width, log box height (in cells), and x, y offsets of the
centre within its cell.
"""

from __future__ import annotations

import torch
from torch import nn

from skills.perception.detectors.grid import INPUT_HW, STRIDE  # noqa: F401 (re-exported)


def _cbr(cin: int, cout: int, stride: int = 1, k: int = 3) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(cin, cout, k, stride, k // 2, bias=False), nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


def _up(x: torch.Tensor, like: torch.Tensor) -> torch.Tensor:
    """Nearest upsampling to ``like``'s size (240 is not a multiple of 32: 8 -> 15 rows, not 16)."""
    return nn.functional.interpolate(x, size=(int(like.shape[-2]), int(like.shape[-1])), mode="nearest")


class CenterNetSmall(nn.Module):
    def __init__(self, n_classes: int, width: int = 24) -> None:
        super().__init__()
        w = width
        self.n_classes = n_classes
        self.stem = nn.Sequential(_cbr(3, 16, 2), _cbr(16, w, 2))                 # stride 4
        self.s8 = nn.Sequential(_cbr(w, 2 * w, 2), _cbr(2 * w, 2 * w))           # stride 8
        self.s16 = nn.Sequential(_cbr(2 * w, 3 * w, 2), _cbr(3 * w, 3 * w))      # stride 16
        self.s32 = nn.Sequential(_cbr(3 * w, 4 * w, 2), _cbr(4 * w, 4 * w))      # stride 32
        self.lat16 = _cbr(3 * w, 4 * w, k=1)
        self.top16 = _cbr(4 * w, 2 * w)
        self.lat8 = _cbr(2 * w, 2 * w, k=1)
        self.top8 = _cbr(2 * w, w)
        self.lat4 = _cbr(w, w, k=1)
        self.top4 = _cbr(w, w)
        self.head = nn.Sequential(_cbr(w, w), nn.Conv2d(w, n_classes + 4, 1))
        self.head[-1].bias.data[:n_classes] = -4.6  # prior 1 %: the focal loss starts calm (CenterNet)
        self.register_buffer("mean", torch.tensor([0.5, 0.5, 0.5]).view(1, 3, 1, 1) * 255.0)
        self.register_buffer("scale", torch.tensor([1 / (0.25 * 255.0)] * 3).view(1, 3, 1, 1))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = (x - self.mean) * self.scale
        f4 = self.stem(x)
        f8 = self.s8(f4)
        f16 = self.s16(f8)
        f32 = self.s32(f16)
        t = self.top16(self.lat16(f16) + _up(f32, f16))
        t = self.top8(self.lat8(f8) + _up(t, f8))
        t = self.top4(self.lat4(f4) + _up(t, f4))
        out = self.head(t)
        heat = torch.sigmoid(out[:, : self.n_classes])
        return torch.cat([heat, out[:, self.n_classes:]], dim=1)
