#!/usr/bin/python3
"""Trains the small free-space segmenter that `vilivo --segmenter onnx` runs, and exports it to ONNX.

Input: folders written by `vilivo segmenter data` (<frame>_view.png, the 384 x 384 surround view,
and <frame>_mask.png, its free-space labels: 0 obstacle, 128 unobserved, 255 free). The network
follows the convention of vilivo/frontend/onnx_segmenter.h: RGB in [0, 1], 1 x 3 x 384 x 384 in,
a 1 x 1 x 384 x 384 free-space logit out.

The network, "FreeSpaceNet": an ICNet-sized idea on a CPU budget. An encoder of three stride-2
stages (16, 32, 48 channels) with a dilated context block at 1/8 resolution, a decoder of two
transposed convolutions with skip connections, and a 1x1 head upsampled to full size: about 92k
parameters.

Augmentations as the paper's: random scale 0.5-2 (then a random 256 x 256 crop of the scaled
image, padded with "unobserved" where it runs out), horizontal flips, and colour-channel noise (a
random gain and offset per channel). The loss is the binary cross-entropy over the observed
pixels.

Run scripts/train-segmenter.sh for the whole documented step (scenes, data, training, export,
validation); this script is its training part:

  /usr/bin/python3 scripts/train_segmenter.py DATA_DIR... -o MODEL.onnx [--epochs N] [--seed S]
"""

import argparse
import glob
import math
import os
import random
import sys
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F
from PIL import Image

SIZE = 384
CROP = 256
IGNORE = 128


def load_samples(dirs):
    samples = []
    for d in dirs:
        views = sorted(glob.glob(os.path.join(d, "*_view.png")))
        if not views:
            sys.exit(f"{d}: expected <frame>_view.png files written by `vilivo segmenter data`, found none")
        for v in views:
            m = v[: -len("_view.png")] + "_mask.png"
            if not os.path.exists(m):
                sys.exit(f"{v}: expected its mask {m}, found none")
            img = np.asarray(Image.open(v).convert("RGB"), dtype=np.uint8)
            mask = np.asarray(Image.open(m), dtype=np.uint8)
            if img.shape != (SIZE, SIZE, 3) or mask.shape != (SIZE, SIZE):
                sys.exit(f"{v}: expected a {SIZE}x{SIZE} view and mask, found {img.shape} and {mask.shape}")
            samples.append((img, mask))
    return samples


def conv(cin, cout, stride=1, dilation=1):
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, stride=stride, padding=dilation, dilation=dilation, bias=False),
        nn.BatchNorm2d(cout),
        nn.ReLU(inplace=True),
    )


class FreeSpaceNet(nn.Module):
    def __init__(self):
        super().__init__()
        self.enc1 = nn.Sequential(conv(3, 16, 2), conv(16, 16))  # 1/2
        self.enc2 = nn.Sequential(conv(16, 32, 2), conv(32, 32))  # 1/4
        self.enc3 = nn.Sequential(conv(32, 48, 2), conv(48, 48, dilation=2), conv(48, 48, dilation=4))  # 1/8
        self.up3 = nn.ConvTranspose2d(48, 32, 2, stride=2)  # -> 1/4
        self.dec2 = conv(32, 32)
        self.up2 = nn.ConvTranspose2d(32, 16, 2, stride=2)  # -> 1/2
        self.dec1 = conv(16, 16)
        self.head = nn.ConvTranspose2d(16, 1, 2, stride=2)  # -> full size, the logit

    def forward(self, x):
        e1 = self.enc1(x)
        e2 = self.enc2(e1)
        e3 = self.enc3(e2)
        d2 = self.dec2(self.up3(e3) + e2)
        d1 = self.dec1(self.up2(d2) + e1)
        return self.head(d1)


def augment(img, mask, rng):
    """Random scale 0.5-2 and a CROP x CROP crop, a horizontal flip, colour-channel noise."""
    s = math.exp(rng.uniform(math.log(0.5), math.log(2.0)))
    n = max(8, int(round(SIZE * s)))
    im = Image.fromarray(img).resize((n, n), Image.BILINEAR)
    mk = Image.fromarray(mask).resize((n, n), Image.NEAREST)
    im, mk = np.asarray(im), np.asarray(mk)
    out_i = np.zeros((CROP, CROP, 3), np.uint8)
    out_m = np.full((CROP, CROP), IGNORE, np.uint8)
    # A crop window anywhere that overlaps the scaled image.
    x0 = rng.randint(min(0, n - CROP), max(0, n - CROP))
    y0 = rng.randint(min(0, n - CROP), max(0, n - CROP))
    sx, sy = max(x0, 0), max(y0, 0)
    ex, ey = min(x0 + CROP, n), min(y0 + CROP, n)
    out_i[sy - y0 : ey - y0, sx - x0 : ex - x0] = im[sy:ey, sx:ex]
    out_m[sy - y0 : ey - y0, sx - x0 : ex - x0] = mk[sy:ey, sx:ex]
    if rng.random() < 0.5:
        out_i, out_m = out_i[:, ::-1], out_m[:, ::-1]
    x = out_i.astype(np.float32) / 255.0
    gain = np.array([rng.gauss(1.0, 0.12) for _ in range(3)], np.float32)
    offset = np.array([rng.gauss(0.0, 0.04) for _ in range(3)], np.float32)
    x = np.clip(x * gain + offset, 0.0, 1.0)
    return np.ascontiguousarray(x.transpose(2, 0, 1)), np.ascontiguousarray(out_m)


def batches(samples, batch, rng):
    order = list(range(len(samples)))
    rng.shuffle(order)
    for i in range(0, len(order) - batch + 1, batch):
        xs, ms = zip(*(augment(*samples[j], rng) for j in order[i : i + batch]))
        yield torch.from_numpy(np.stack(xs)), torch.from_numpy(np.stack(ms))


def masked_bce(logit, mask):
    observed = mask != IGNORE
    target = (mask == 255).float()
    loss = F.binary_cross_entropy_with_logits(logit[:, 0], target, reduction="none")
    return (loss * observed).sum() / observed.sum().clamp(min=1)


def iou(model, samples):
    """Free-space IoU over the observed pixels, as vilivo's freeSpaceIoU, mean over samples."""
    model.eval()
    total = 0.0
    with torch.no_grad():
        for img, mask in samples:
            x = torch.from_numpy(img.astype(np.float32).transpose(2, 0, 1)[None] / 255.0)
            free = model(x)[0, 0].numpy() > 0
            obs = mask != IGNORE
            ref = mask == 255
            inter = np.sum(free & ref & obs)
            union = np.sum((free | ref) & obs)
            total += 1.0 if union == 0 else inter / union
    model.train()
    return total / max(len(samples), 1)


def export(model, path, shape=(1, 3, SIZE, SIZE)):
    model.eval()
    tmp = path + ".tmp"
    torch.onnx.export(model, torch.zeros(*shape), tmp, opset_version=11, input_names=["image"],
                      output_names=["free_logit"], do_constant_folding=True)
    os.replace(tmp, path)


def write_test_models(folder):
    """Models that break the convention, for vilivo's bad-input tests."""
    os.makedirs(folder, exist_ok=True)
    torch.manual_seed(0)
    one_channel = nn.Sequential(nn.Conv2d(1, 1, 3, padding=1))
    export(one_channel, os.path.join(folder, "one-channel-input.onnx"), (1, 1, SIZE, SIZE))
    three_class = nn.Sequential(nn.Conv2d(3, 3, 3, padding=1))
    export(three_class, os.path.join(folder, "three-class-output.onnx"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("data", nargs="*", help="folders of <frame>_view.png / _mask.png")
    ap.add_argument("-o", "--output", help="ONNX model to write")
    ap.add_argument("--validation", nargs="*", default=[], help="folders to report IoU on after each epoch")
    ap.add_argument("--epochs", type=int, default=24)
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--lr", type=float, default=3e-3)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--test-models", help="also write the convention-breaking test models into this folder")
    a = ap.parse_args()
    if a.test_models:
        write_test_models(a.test_models)
        if not a.data:
            return
    if not a.data or not a.output:
        ap.error("DATA and -o are required (unless only --test-models)")

    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    rng = random.Random(a.seed)
    samples = load_samples(a.data)
    validation = load_samples(a.validation) if a.validation else []
    model = FreeSpaceNet()
    params = sum(p.numel() for p in model.parameters())
    print(f"{len(samples)} training samples, {len(validation)} validation; {params} parameters", flush=True)
    opt = torch.optim.Adam(model.parameters(), lr=a.lr)
    steps = a.epochs * (len(samples) // a.batch)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=a.lr, total_steps=max(steps, 1))
    t0 = time.time()
    for epoch in range(a.epochs):
        total, n = 0.0, 0
        for x, m in batches(samples, a.batch, rng):
            opt.zero_grad()
            loss = masked_bce(model(x), m)
            loss.backward()
            opt.step()
            sched.step()
            total += loss.item()
            n += 1
        line = f"epoch {epoch + 1}/{a.epochs}: loss {total / max(n, 1):.4f}, {time.time() - t0:.0f} s"
        if validation:
            line += f", validation IoU {iou(model, validation):.4f}"
        print(line, flush=True)
    export(model, a.output)
    print(f"wrote {a.output} ({os.path.getsize(a.output)} bytes) after {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
