"""`yardstick train`: Dice loss, Adam (--lr, then --lr-final for the second half, as the
paper), batches of random full-resolution crops, validation IoU per epoch, checkpoints and
--resume, ONNX + JSON sidecar export at the end."""

import argparse
import json
import os
import sys
import time

import numpy as np
import torch

from . import data, export, model as models


def parse_args(argv):
    p = argparse.ArgumentParser(prog="yardstick train", description=__doc__)
    p.add_argument("--dataset", default="", help="output folder of yardstick generate (uses train/ and val/)")
    p.add_argument("--arch", default="unet", choices=["unet", "unetpp"])
    p.add_argument("--out", required=True, help="MODEL: writes MODEL.onnx, MODEL.json and the checkpoint MODEL.ckpt")
    p.add_argument("--width", type=int, default=16, help="channels at full resolution (doubling per level)")
    p.add_argument("--depth", type=int, default=4, help="down-sampling levels")
    p.add_argument("--epochs", type=int, default=20)
    p.add_argument("--steps-per-epoch", type=int, default=0, help="0 = train images / batch")
    p.add_argument("--steps", type=int, default=0, help="total steps; overrides --epochs (a short run)")
    p.add_argument("--batch", type=int, default=8)
    p.add_argument("--crop", type=int, default=256, help="side of the random training crops, pixels")
    p.add_argument("--scale-min", type=float, default=1.0,
                   help="< 1: crops from windows up to 1/scale-min larger, shrunk (smaller codes); 1 = full resolution only")
    p.add_argument("--photometric", type=float, default=0.0,
                   help="share of crops with random contrast, brightness, gamma and noise (0 = none)")
    p.add_argument("--lr", type=float, default=1e-4, help="Adam learning rate, first half")
    p.add_argument("--lr-final", type=float, default=1e-5, help="Adam learning rate, second half")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2, help="torch CPU threads")
    p.add_argument("--train-images", type=int, default=0, help="use only the first N training images (0 = all)")
    p.add_argument("--val-images", type=int, default=100, help="validation images scored per epoch (0 = all)")
    p.add_argument("--max-side", type=int, default=None,
                   help="written to the sidecar: inference segments frames whose long side exceeds this at that "
                        "long side (0 = always full size; default 720, or the checkpoint's with --export-only)")
    p.add_argument("--threshold", type=float, default=None, help="written to the sidecar (default 0.5)")
    p.add_argument("--min-component-px", type=int, default=None,
                   help="written to the sidecar: inference drops mask components smaller than this (default 0)")
    p.add_argument("--test-time-views", type=int, default=None,
                   help="written to the sidecar: inference averages the net over this many mirrored/turned views "
                        "of each frame, 1 to 8 (default 1; the per-epoch validation always uses 1)")
    p.add_argument("--small-image-px", type=int, default=None,
                   help="written to the sidecar: inference segments an image whose shorter side is under this "
                        "inside a white margin (default 0: off)")
    p.add_argument("--log-every", type=int, default=25, help="steps between loss lines")
    p.add_argument("--checkpoint-every", type=int, default=100, help="steps between checkpoints")
    p.add_argument("--init", default="", help="start from the weights of this checkpoint (a fine-tune; a new schedule)")
    p.add_argument("--resume", action="store_true", help="continue from MODEL.ckpt")
    p.add_argument("--export-only", action="store_true", help="export MODEL.onnx/.json from MODEL.ckpt and exit")
    p.add_argument("--no-export", action="store_true", help="train only (tests)")
    args = p.parse_args(argv)
    if not args.dataset and not args.export_only:
        raise data.InputError("--dataset is required (the output folder of yardstick generate)")
    for name in ("width", "depth", "epochs", "batch", "crop", "threads", "log_every", "checkpoint_every"):
        if getattr(args, name) < 1:
            raise data.InputError(f"--{name.replace('_', '-')} {getattr(args, name)}: must be >= 1")
    if not 0.1 <= args.scale_min <= 1.0:
        raise data.InputError(f"--scale-min {args.scale_min}: expected 0.1 to 1")
    if not 0.0 <= args.photometric <= 1.0:
        raise data.InputError(f"--photometric {args.photometric}: expected 0 to 1")
    if args.max_side is not None and args.max_side < 0:
        raise data.InputError(f"--max-side {args.max_side}: must be >= 0")
    if args.min_component_px is not None and args.min_component_px < 0:
        raise data.InputError(f"--min-component-px {args.min_component_px}: must be >= 0")
    if args.threshold is not None and not 0.0 < args.threshold < 1.0:
        raise data.InputError(f"--threshold {args.threshold}: expected (0, 1)")
    if args.small_image_px is not None and args.small_image_px < 0:
        raise data.InputError(f"--small-image-px {args.small_image_px}: must be >= 0")
    if args.test_time_views is not None and not 1 <= args.test_time_views <= 8:
        raise data.InputError(f"--test-time-views {args.test_time_views}: expected 1 to 8")
    if args.crop % (2 ** args.depth):
        raise data.InputError(f"--crop {args.crop}: must be a multiple of 2**depth = {2 ** args.depth}")
    return args


def dice_loss(logits, target, eps=1.0):
    prob = torch.sigmoid(logits)
    inter = (prob * target).sum()
    return 1.0 - (2.0 * inter + eps) / (prob.sum() + target.sum() + eps)


def predict(net, gray, depth):
    """Probability map of one uint8 grayscale image (padded to a multiple of 2**depth)."""
    h, w = gray.shape
    m = 2 ** depth
    ph, pw = -h % m, -w % m
    x = np.zeros((1, 1, h + ph, w + pw), dtype=np.float32)
    x[0, 0, :h, :w] = gray / 255.0
    with torch.no_grad():
        x = torch.from_numpy(x).contiguous(memory_format=torch.channels_last)
        return torch.sigmoid(net(x))[0, 0, :h, :w].contiguous().numpy()


def image_iou(pred, truth):
    union = np.logical_or(pred, truth).sum()
    if union == 0:
        return 1.0  # nothing to find and nothing found, as `yardstick eval segmentation`
    return float(np.logical_and(pred, truth).sum()) / float(union)


def validate(net, images, masks, depth, threshold):
    net.eval()
    ious = [image_iou(predict(net, im, depth) > threshold, ma) for im, ma in zip(images, masks)]
    net.train()
    return float(np.mean(ious))


def lr_at(step, total, args):
    return args.lr if step < total // 2 else args.lr_final


def save_checkpoint(path, state):
    tmp = path + ".partial"
    torch.save(state, tmp)
    os.replace(tmp, path)


def log(msg):
    print(msg, flush=True)


def run(argv):
    args = parse_args(argv)
    torch.set_num_threads(args.threads)
    ckpt_path = args.out + ".ckpt"
    if args.export_only:
        if not os.path.exists(ckpt_path):
            raise data.InputError(f"{ckpt_path}: no checkpoint to export")
        state = torch.load(ckpt_path)
        if args.max_side is not None:
            state["max_side"] = args.max_side
        if args.threshold is not None:
            state["threshold"] = args.threshold
        if args.min_component_px is not None:
            state["min_component_px"] = args.min_component_px
        if args.test_time_views is not None:
            state["test_time_views"] = args.test_time_views
        if args.small_image_px is not None:
            state["small_image_px"] = args.small_image_px
        net = models.build(state["arch"], state["width"], state["depth"])
        net.load_state_dict(state["model"])
        export.export(net, args.out, state)
        log(f"exported {args.out}.onnx and {args.out}.json from {ckpt_path}")
        return 0

    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    train_dir = os.path.join(args.dataset, "train")
    val_dir = os.path.join(args.dataset, "val")
    t0 = time.time()
    _, train_images, train_masks = data.load_split(train_dir, args.train_images)
    if os.path.isdir(val_dir):
        _, val_images, val_masks = data.load_split(val_dir, args.val_images)
    else:
        val_images, val_masks = [], []
    log(f"loaded {len(train_images)} training and {len(val_images)} validation images in {time.time() - t0:.1f} s")

    steps_per_epoch = args.steps_per_epoch or max(1, len(train_images) // args.batch)
    total = args.steps if args.steps > 0 else args.epochs * steps_per_epoch
    epochs = (total + steps_per_epoch - 1) // steps_per_epoch

    net = models.build(args.arch, args.width, args.depth)
    # channels-last runs the convolutions through oneDNN about 1.5-2x faster on this CPU.
    net = net.to(memory_format=torch.channels_last)
    optimizer = torch.optim.Adam(net.parameters(), lr=args.lr)
    state = {
        "arch": args.arch, "width": args.width, "depth": args.depth, "seed": args.seed,
        "command": ["yardstick", "train"] + list(argv), "step": 0, "history": [],
        "steps_total": total, "steps_per_epoch": steps_per_epoch, "batch": args.batch, "crop": args.crop,
        "lr": args.lr, "lr_final": args.lr_final, "scale_min": args.scale_min, "photometric": args.photometric,
        "max_side": 720 if args.max_side is None else args.max_side,
        "threshold": 0.5 if args.threshold is None else args.threshold,
        "min_component_px": args.min_component_px or 0,
        "test_time_views": args.test_time_views or 1,
        "small_image_px": args.small_image_px or 0,
        "dataset": {"path": os.path.abspath(args.dataset), "train_images": len(train_images),
                    "val_images_scored": len(val_images), "manifest": data.read_manifest(args.dataset)},
    }
    if args.init and not args.resume:
        if not os.path.exists(args.init):
            raise data.InputError(f"--init {args.init}: does not exist")
        init = torch.load(args.init)
        for key in ("arch", "width"):
            if init[key] != state[key]:
                raise data.InputError(f"--init: {args.init} has {key} {init[key]}, the flags say {state[key]}")
        # A deeper net keeps every tensor of the shallower one whose name and shape it shares
        # (the encoder, the shallower decoder levels, the head); only the new levels start fresh.
        own = net.state_dict()
        shared = {k: v for k, v in init["model"].items() if k in own and own[k].shape == v.shape}
        if init["depth"] == state["depth"] and len(shared) != len(own):
            raise data.InputError(f"--init: {args.init} does not match a {args.arch} of width {args.width}, depth {args.depth}")
        own.update(shared)
        net.load_state_dict(own)
        state["init"] = {"checkpoint": os.path.abspath(args.init), "command": init.get("command_first", init["command"]),
                         "steps": init["step"], "history": init["history"], "depth": init["depth"],
                         "tensors_loaded": len(shared), "tensors_total": len(own),
                         "initialised_from": init.get("init")}  # the whole chain of fine-tunes
        log(f"initialised from {args.init} (step {init['step']}, depth {init['depth']}): "
            f"{len(shared)} of {len(own)} tensors loaded")
    if args.resume:
        if not os.path.exists(ckpt_path):
            raise data.InputError(f"--resume: {ckpt_path} does not exist")
        saved = torch.load(ckpt_path)
        for key in ("arch", "width", "depth"):
            if saved[key] != state[key]:
                raise data.InputError(f"--resume: {ckpt_path} has {key} {saved[key]}, the flags say {state[key]}")
        net.load_state_dict(saved["model"])
        optimizer.load_state_dict(saved["optimizer"])
        state["step"], state["history"] = saved["step"], saved["history"]
        state["command_first"] = saved.get("command_first", saved["command"])
        log(f"resumed from {ckpt_path} at step {state['step']}")
    n_params = sum(p.numel() for p in net.parameters())
    log(f"{args.arch} width {args.width} depth {args.depth}: {n_params} parameters; {total} steps "
        f"({epochs} epochs of {steps_per_epoch}), batch {args.batch}, crop {args.crop}, {args.threads} threads")

    def checkpoint():
        state["model"] = net.state_dict()
        state["optimizer"] = optimizer.state_dict()
        save_checkpoint(ckpt_path, state)

    net.train()
    epoch_losses = []
    t_epoch = time.time()
    while state["step"] < total:
        step = state["step"]
        for group in optimizer.param_groups:
            group["lr"] = lr_at(step, total, args)
        # The crops of a step depend on (seed, step) only, so a resumed run draws what an
        # uninterrupted one would.
        rng = np.random.default_rng([args.seed, step])
        xs, ys = data.batch_crops(train_images, train_masks, args.batch, args.crop, rng, args.scale_min, args.photometric)
        x = torch.from_numpy(xs).contiguous(memory_format=torch.channels_last)
        loss = dice_loss(net(x), torch.from_numpy(ys).contiguous(memory_format=torch.channels_last))
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        epoch_losses.append(float(loss))
        state["step"] = step = step + 1
        if step % args.log_every == 0 or step == total:
            log(f"step {step} loss {np.mean(epoch_losses[-args.log_every:]):.4f} lr {lr_at(step - 1, total, args):g} "
                f"{(time.time() - t_epoch) / len(epoch_losses):.3f} s/step")
        if step % steps_per_epoch == 0 or step == total:
            epoch = (step + steps_per_epoch - 1) // steps_per_epoch
            val_iou = validate(net, val_images, val_masks, args.depth, state["threshold"]) if val_images else None
            entry = {"epoch": epoch, "step": step, "loss": float(np.mean(epoch_losses)), "val_iou": val_iou,
                     "seconds": round(time.time() - t_epoch, 1)}
            state["history"].append(entry)
            log(f"epoch {epoch}/{epochs} step {step} loss {entry['loss']:.4f} val_iou "
                f"{'-' if val_iou is None else f'{val_iou:.4f}'} ({entry['seconds']} s)")
            epoch_losses = []
            t_epoch = time.time()
            checkpoint()
        elif step % args.checkpoint_every == 0:
            checkpoint()
    checkpoint()
    if not args.no_export:
        export.export(net, args.out, state)
        log(f"wrote {args.out}.onnx and {args.out}.json")
    return 0


def main(argv=None):
    try:
        return run(sys.argv[1:] if argv is None else argv)
    except data.InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
