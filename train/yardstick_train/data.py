"""Reads a `yardstick generate` split (SPLIT/images/*.png, SPLIT/masks/*.png, 255 = symbol
area) into memory as grayscale and draws seeded random crops at the dataset's resolution."""

import hashlib
import json
import os

import numpy as np
from PIL import Image


class InputError(Exception):
    """Bad input: the message names the file or flag. The entry point exits 2."""


def to_gray(image):
    # PIL's "L" is ITU-R 601-2 luma (0.299 R + 0.587 G + 0.114 B), what cv::cvtColor's
    # BGR2GRAY computes at inference.
    return np.asarray(image.convert("L"), dtype=np.uint8)


def load_split(split_dir, limit=0):
    images_dir = os.path.join(split_dir, "images")
    masks_dir = os.path.join(split_dir, "masks")
    if not os.path.isdir(images_dir) or not os.path.isdir(masks_dir):
        raise InputError(f"{split_dir}: expected images/ and masks/ (the output of yardstick generate)")
    names = sorted(n for n in os.listdir(images_dir) if n.endswith(".png"))
    if limit > 0:
        names = names[:limit]
    if not names:
        raise InputError(f"{images_dir}: no .png images")
    images, masks = [], []
    for name in names:
        mask_path = os.path.join(masks_dir, name)
        if not os.path.exists(mask_path):
            raise InputError(f"{mask_path}: missing mask for {name}")
        with Image.open(os.path.join(images_dir, name)) as im:
            image = to_gray(im)
        with Image.open(mask_path) as m:
            mask = np.asarray(m.convert("L"), dtype=np.uint8) > 127
        if image.shape != mask.shape:
            raise InputError(f"{mask_path}: size {mask.shape} differs from its image {image.shape}")
        images.append(image)
        masks.append(mask)
    return names, images, masks


def read_manifest(dataset_dir):
    """The dataset's manifest.json content and its SHA-256, for the model sidecar."""
    path = os.path.join(dataset_dir, "manifest.json")
    if not os.path.exists(path):
        return None
    with open(path, "rb") as f:
        raw = f.read()
    try:
        content = json.loads(raw)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not JSON ({e})")
    return {"path": os.path.abspath(path), "sha256": hashlib.sha256(raw).hexdigest(), "content": content}


def batch_crops(images, masks, batch, crop, rng, scale_min=1.0, photometric=0.0):
    """`batch` random crop x crop windows with a random horizontal flip, as float arrays
    N x 1 x crop x crop: images in [0, 1], masks 0/1. Images smaller than the crop are
    zero-padded. By default the crops are at the dataset's resolution; `scale_min` < 1 takes
    a window up to 1/scale_min larger and shrinks it to the crop (smaller codes, as in video),
    and `photometric` is the share of crops whose contrast, brightness and gamma are drawn
    anew (lower contrast and shade than the generator's, as on rendered pallets)."""
    xs = np.zeros((batch, 1, crop, crop), dtype=np.float32)
    ys = np.zeros((batch, 1, crop, crop), dtype=np.float32)
    for b in range(batch):
        k = int(rng.integers(len(images)))
        image, mask = images[k], masks[k]
        h, w = image.shape
        s = float(rng.uniform(scale_min, 1.0)) if scale_min < 1.0 else 1.0
        window = min(int(round(crop / s)), h, w) if s < 1.0 else crop
        y0 = int(rng.integers(max(h - window, 0) + 1))
        x0 = int(rng.integers(max(w - window, 0) + 1))
        im = image[y0:y0 + window, x0:x0 + window]
        ma = mask[y0:y0 + window, x0:x0 + window]
        if window != crop and im.shape == (window, window):
            im = np.asarray(Image.fromarray(im).resize((crop, crop), Image.BILINEAR))
            ma = np.asarray(Image.fromarray(ma.astype(np.uint8) * 255).resize((crop, crop), Image.BILINEAR)) > 127
        if rng.integers(2):
            im, ma = im[:, ::-1], ma[:, ::-1]
        x = im / 255.0
        if photometric > 0 and rng.random() < photometric:
            contrast = rng.uniform(0.3, 1.0)
            m = x.mean()
            x = m + contrast * (x - m) + rng.uniform(-0.25, 0.15)
            x = np.clip(x, 0.0, 1.0) ** rng.uniform(0.7, 1.5)
            x = np.clip(x + rng.normal(0.0, rng.uniform(0.0, 0.03), x.shape), 0.0, 1.0)
        xs[b, 0, :im.shape[0], :im.shape[1]] = x
        ys[b, 0, :ma.shape[0], :ma.shape[1]] = ma
    return xs, ys
