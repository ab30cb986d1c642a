"""Exports a trained net as MODEL.onnx (probabilities, BatchNorm folded, dynamic H/W) plus
the sidecar MODEL.json that `--segmenter model:MODEL.json` reads."""

import copy
import hashlib
import json
import os

import torch

from . import model as models

SIDECAR_FORMAT = "yardstick-segmenter"
SIDECAR_VERSION = 1


def export(net, out, state):
    net = models.fold_batchnorm(copy.deepcopy(net).eval())
    wrapped = models.WithSigmoid(net).eval()
    m = 2 ** state["depth"]
    dummy = torch.zeros(1, 1, 4 * m, 4 * m)
    onnx_path = out + ".onnx"
    tmp = onnx_path + ".partial"
    torch.onnx.export(wrapped, dummy, tmp, input_names=["image"], output_names=["probability"],
                      dynamic_axes={"image": {2: "height", 3: "width"}, "probability": {2: "height", 3: "width"}},
                      opset_version=11, do_constant_folding=True)
    with open(tmp, "rb") as f:
        onnx_sha = hashlib.sha256(f.read()).hexdigest()
    history = state["history"]
    last = history[-1] if history else {}
    sidecar = {
        "format": SIDECAR_FORMAT,
        "version": SIDECAR_VERSION,
        "onnx": os.path.basename(onnx_path),
        "onnx_sha256": onnx_sha,
        "arch": state["arch"],
        "width": state["width"],
        "depth": state["depth"],
        "input": {
            "channels": 1,
            "color": "gray",  # ITU-R 601 luma (cv::COLOR_BGR2GRAY)
            "scale": 1.0 / 255.0,
            "mean": 0.0,
            "multiple": m,  # pad H and W up to a multiple of this
            "layout": "NCHW",
        },
        "output": "probability",
        "threshold": state["threshold"],
        "max_side": state["max_side"],
        "min_component_px": state.get("min_component_px", 0),
        "test_time_views": state.get("test_time_views", 1),
        "small_image_px": state.get("small_image_px", 0),
        "command": state.get("command_first", state["command"]),
        "resumed_with": state["command"] if "command_first" in state else None,
        "seed": state["seed"],
        "initialised_from": state.get("init"),
        "dataset": state["dataset"],
        "training": {
            "steps": state["step"],
            "steps_planned": state.get("steps_total"),
            "steps_per_epoch": state["steps_per_epoch"],
            "batch": state["batch"],
            "crop": state["crop"],
            "lr": state["lr"],
            "lr_final": state["lr_final"],
            "scale_min": state.get("scale_min", 1.0),
            "photometric": state.get("photometric", 0.0),
            "loss": "dice",
            "optimizer": "adam",
            "final_loss": last.get("loss"),
            "val_iou": last.get("val_iou"),
            "history": history,
        },
    }
    os.replace(tmp, onnx_path)
    json_tmp = out + ".json.partial"
    with open(json_tmp, "w") as f:
        json.dump(sidecar, f, indent=2)
        f.write("\n")
    os.replace(json_tmp, out + ".json")
