"""The vehicle detector: a small fully convolutional, anchor-free net.

Per cell of a stride-4 grid it predicts a vehicle score (a centre heatmap,
CenterNet-like), the offset from the cell's centre to the vehicle's centre
and the vehicle's log width and height.  For export the decoding is part of
the graph (grid offsets are constant tensors, sizes go through Exp, the score
through Sigmoid) and the result is reshaped to the YOLOv8 layout
[1, 4 + 1, N]: rows cx, cy, w, h in input pixels, then the score.

Only ops that OpenCV 4.6's ONNX importer reads: Conv (plain, depthwise),
Resize (nearest, x2), Relu, Add, Mul, Sigmoid, Exp, Concat, Reshape.  (Dilated
depthwise convolutions and ConvTranspose import too but run 20-40 times
slower than a plain depthwise one in OpenCV 4.6: not used.)
"""
import numpy as np
import torch
import torch.nn as nn

STRIDE = 4


def conv_bn(cin, cout, k=3, s=1, d=1, groups=1, act=True):
    layers = [nn.Conv2d(cin, cout, k, s, padding=d * (k // 2), dilation=d,
                        groups=groups, bias=False),
              nn.BatchNorm2d(cout)]
    if act:
        layers.append(nn.ReLU(inplace=True))
    return nn.Sequential(*layers)


class DWBlock(nn.Module):
    """Depthwise (dilated) 3x3 + pointwise, residual."""

    def __init__(self, c, d=1):
        super().__init__()
        self.dw = conv_bn(c, c, 3, 1, d, groups=c, act=False)
        self.pw = conv_bn(c, c, 1)

    def forward(self, x):
        return x + self.pw(self.dw(x))


class VehicleNet(nn.Module):
    """Stride 4 features, context from strides 8 and 16 brought back by
    nearest-neighbour upsampling (Resize), added."""

    def __init__(self, c4=24, c8=48, c16=64):
        super().__init__()
        self.stem = nn.Sequential(conv_bn(3, 8, 3, 2), conv_bn(8, c4, 3, 2))
        self.s4a = DWBlock(c4)
        self.down8 = nn.Sequential(conv_bn(c4, c4, 3, 2, groups=c4, act=False),
                                   conv_bn(c4, c8, 1))
        self.s8a = nn.Sequential(DWBlock(c8), DWBlock(c8))
        self.down16 = nn.Sequential(conv_bn(c8, c8, 3, 2, groups=c8, act=False),
                                    conv_bn(c8, c16, 1))
        self.s16 = nn.Sequential(DWBlock(c16), DWBlock(c16), DWBlock(c16))
        self.lat16 = conv_bn(c16, c8, 1, act=False)
        self.s8b = DWBlock(c8)
        self.lat8 = conv_bn(c8, c4, 1, act=False)
        self.s4b = nn.Sequential(DWBlock(c4), DWBlock(c4))
        self.up = nn.Upsample(scale_factor=2, mode="nearest")
        # Three 1x1 heads rather than one sliced: no Slice in the graph.
        self.score = nn.Conv2d(c4, 1, 1)
        self.offset = nn.Conv2d(c4, 2, 1)
        self.size = nn.Conv2d(c4, 2, 1)
        with torch.no_grad():
            self.score.bias.fill_(-4.0)       # few cells are centres
            self.offset.bias.zero_()
            self.size.bias.fill_(2.0)         # log size in cells: about 30 px

    def forward(self, x):
        """Raw maps at stride 4: score logit [B, 1, H/4, W/4], offset dx, dy
        and log w, log h (in cells) [B, 2, H/4, W/4] each.  H and W must be
        multiples of 16."""
        a = self.s4a(self.stem(x))
        b = self.s8a(self.down8(a))
        c = self.s16(self.down16(b))
        b = self.s8b(torch.relu(b + self.up(self.lat16(c))))
        f = self.s4b(torch.relu(a + self.up(self.lat8(b))))
        return self.score(f), self.offset(f), self.size(f)


class Exported(nn.Module):
    """VehicleNet with its decoding, for a fixed input of height x width.

    Given several nets (an ensemble), the graph runs each on the input and
    writes the mean of their decoded outputs, cell by cell: the boxes and
    the scores of the members averaged, so that what one member alone takes
    for a vehicle is scored half as high.  The members must share the
    architecture's stride; the grid is one constant tensor for all."""

    def __init__(self, net, height, width):
        super().__init__()
        nets = list(net) if isinstance(net, (list, tuple)) else [net]
        if len(nets) == 1:
            self.net = nets[0]
        else:
            self.nets = nn.ModuleList(nets)
        gh, gw = height // STRIDE, width // STRIDE
        ys, xs = np.meshgrid(np.arange(gh, dtype=np.float32),
                             np.arange(gw, dtype=np.float32), indexing="ij")
        grid = np.stack([xs, ys])[None] + 0.5
        self.register_buffer("grid", torch.from_numpy(grid * STRIDE))
        self.n = gh * gw

    def decode(self, net, x):
        logit, offset, logsize = net(x)
        centre = offset * STRIDE + self.grid
        size = torch.exp(logsize) * STRIDE
        score = torch.sigmoid(logit)
        return torch.cat([centre, size, score], 1)

    def forward(self, x):
        if hasattr(self, "net"):
            out = self.decode(self.net, x)
        else:
            out = self.decode(self.nets[0], x)
            for net in self.nets[1:]:
                out = out + self.decode(net, x)
            out = out * (1.0 / len(self.nets))
        return out.reshape(1, 5, self.n)
