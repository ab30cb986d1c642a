"""U-Net and U-Net++ with a plain convolutional encoder; width and depth are parameters.

Only ops that OpenCV 4.6's cv::dnn imports are used: 3x3 Conv, BatchNorm (folded into the
convolutions before export), ReLU, 2x2 MaxPool, 2x2 stride-2 ConvTranspose, Concat, Sigmoid.
The nets are fully convolutional; input sides must be multiples of 2**depth.
"""

import torch
from torch import nn


def conv_block(in_ch, out_ch):
    """Two (3x3 conv, BN, ReLU) stages. Each stage is a Sequential(conv, bn, relu) so that
    fold_batchnorm() can find the pairs."""
    return nn.Sequential(
        nn.Sequential(nn.Conv2d(in_ch, out_ch, 3, padding=1, bias=False), nn.BatchNorm2d(out_ch), nn.ReLU(inplace=True)),
        nn.Sequential(nn.Conv2d(out_ch, out_ch, 3, padding=1, bias=False), nn.BatchNorm2d(out_ch), nn.ReLU(inplace=True)),
    )


def widths(width, depth):
    """Channels per level: width, 2*width, ... for levels 0..depth."""
    return [width * 2 ** i for i in range(depth + 1)]


class UNet(nn.Module):
    def __init__(self, in_channels=1, width=16, depth=4):
        super().__init__()
        ch = widths(width, depth)
        self.depth = depth
        self.down = nn.ModuleList([conv_block(in_channels if i == 0 else ch[i - 1], ch[i]) for i in range(depth + 1)])
        self.pool = nn.MaxPool2d(2)
        self.up = nn.ModuleList([nn.ConvTranspose2d(ch[i + 1], ch[i], 2, stride=2) for i in range(depth)])
        self.dec = nn.ModuleList([conv_block(2 * ch[i], ch[i]) for i in range(depth)])
        self.head = nn.Conv2d(ch[0], 1, 1)

    def forward(self, x):
        skips = []
        for i in range(self.depth):
            x = self.down[i](x)
            skips.append(x)
            x = self.pool(x)
        x = self.down[self.depth](x)
        for i in reversed(range(self.depth)):
            x = self.dec[i](torch.cat([skips[i], self.up[i](x)], dim=1))
        return self.head(x)  # logits


class UNetPP(nn.Module):
    """U-Net++ (Zhou et al. 2018): nested dense skip paths, X[i][j] = conv(cat(X[i][0..j-1],
    up(X[i+1][j-1]))). No deep supervision; the head reads X[0][depth]."""

    def __init__(self, in_channels=1, width=16, depth=4):
        super().__init__()
        ch = widths(width, depth)
        self.depth = depth
        self.pool = nn.MaxPool2d(2)
        self.enc = nn.ModuleList([conv_block(in_channels if i == 0 else ch[i - 1], ch[i]) for i in range(depth + 1)])
        # node (i, j) for j >= 1, i + j <= depth
        self.nodes = nn.ModuleDict()
        self.ups = nn.ModuleDict()
        for j in range(1, depth + 1):
            for i in range(depth + 1 - j):
                self.ups[f"{i}_{j}"] = nn.ConvTranspose2d(ch[i + 1], ch[i], 2, stride=2)
                self.nodes[f"{i}_{j}"] = conv_block(ch[i] * (j + 1), ch[i])
        self.head = nn.Conv2d(ch[0], 1, 1)

    def forward(self, x):
        grid = [[None] * (self.depth + 1) for _ in range(self.depth + 1)]
        for i in range(self.depth + 1):
            x = self.enc[i](x if i == 0 else self.pool(grid[i - 1][0]))
            grid[i][0] = x
        for j in range(1, self.depth + 1):
            for i in range(self.depth + 1 - j):
                key = f"{i}_{j}"
                parts = [grid[i][k] for k in range(j)] + [self.ups[key](grid[i + 1][j - 1])]
                grid[i][j] = self.nodes[key](torch.cat(parts, dim=1))
        return self.head(grid[0][self.depth])


def build(arch, width, depth, in_channels=1):
    if arch == "unet":
        return UNet(in_channels, width, depth)
    if arch == "unetpp":
        return UNetPP(in_channels, width, depth)
    raise ValueError(f"--arch {arch!r}: expected unet or unetpp")


def fold_batchnorm(model):
    """Folds every BatchNorm into the convolution before it (eval statistics) and replaces it
    with an Identity module, which the tracer drops. cv::dnn 4.6 rejects the Identity nodes
    the exporter leaves for BatchNorm layers, and folding also saves the work at inference."""
    for module in model.modules():
        if isinstance(module, nn.Sequential) and len(module) >= 2 and isinstance(module[0], nn.Conv2d) \
                and isinstance(module[1], nn.BatchNorm2d):
            conv, bn = module[0], module[1]
            scale = bn.weight.detach() / torch.sqrt(bn.running_var + bn.eps)
            bias = conv.bias.detach() if conv.bias is not None else torch.zeros_like(bn.running_mean)
            fused = nn.Conv2d(conv.in_channels, conv.out_channels, conv.kernel_size, conv.stride, conv.padding, bias=True)
            fused.weight.data = conv.weight.detach() * scale.reshape(-1, 1, 1, 1)
            fused.bias.data = (bias - bn.running_mean) * scale + bn.bias.detach()
            module[0] = fused
            module[1] = nn.Identity()
    return model


class WithSigmoid(nn.Module):
    """What is exported: probabilities, not logits."""

    def __init__(self, net):
        super().__init__()
        self.net = net

    def forward(self, x):
        return torch.sigmoid(self.net(x))
