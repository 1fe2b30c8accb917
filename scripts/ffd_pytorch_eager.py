#!/usr/bin/env python3
"""FFD in plain PyTorch eager mode: the same network as detector/model.cc, loaded from our
safetensors weights (parsed here with json + struct: no safetensors package), checked against a
reference forward written by `ffd_train reference`, then timed per batch size on a device.

Needs only Python 3 and torch. On the GPU machine (docs/detector.md, "GPU inference speed"):

  ffd_train init-weights /tmp/ffd.safetensors            # or trained weights
  ffd_train reference /tmp/ffd.safetensors /tmp/ffd_ref.safetensors
  ffd_train bench-infer weights=/tmp/ffd.safetensors device=cuda batches=1,64
  python3 scripts/ffd_pytorch_eager.py --weights /tmp/ffd.safetensors \
      --reference /tmp/ffd_ref.safetensors --device cuda --batches 1,64

Exit status 1 when the outputs differ from the reference beyond the tolerance.
"""
import argparse
import json
import os
import socket
import struct
import sys
import time

import torch
from torch import nn

DTYPES = {
    "F64": torch.float64, "F32": torch.float32, "F16": torch.float16, "BF16": torch.bfloat16,
    "I64": torch.int64, "I32": torch.int32, "I16": torch.int16, "I8": torch.int8,
    "U8": torch.uint8, "BOOL": torch.bool,
}


def read_safetensors(path):
    """Returns ({name: tensor}, metadata) of a safetensors file (little-endian host)."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 8:
        raise ValueError(f"{path}: {len(data)} bytes, not a safetensors file")
    (n,) = struct.unpack("<Q", data[:8])
    if 8 + n > len(data):
        raise ValueError(f"{path}: header of {n} bytes runs past the end ({len(data)} bytes)")
    header = json.loads(data[8:8 + n].decode("utf-8"))
    metadata = header.pop("__metadata__", {})
    body = memoryview(data)[8 + n:]
    tensors = {}
    for name, entry in header.items():
        begin, end = entry["data_offsets"]
        dtype = DTYPES[entry["dtype"]]
        raw = bytearray(body[begin:end])
        t = torch.frombuffer(raw, dtype=dtype) if raw else torch.empty(0, dtype=dtype)
        tensors[name] = t.reshape(entry["shape"]).clone()
    return tensors, metadata


def model_config(metadata, source):
    def get(key):
        if "model." + key not in metadata:
            raise ValueError(f"{source}: metadata has no model.{key}")
        return metadata["model." + key]

    ints = lambda key: [int(v) for v in get(key).split(",")]
    return {
        "image_width": int(get("image_width")), "image_height": int(get("image_height")),
        "backbone_layers": ints("backbone_layers"), "backbone_channels": ints("backbone_channels"),
        "tile_size": int(get("tile_size")), "queries_per_tile": int(get("queries_per_tile")),
        "query_dim": int(get("query_dim")), "lor_repeats": int(get("lor_repeats")),
        "ccgc_expansion": int(get("ccgc_expansion")), "ccgc_gate": get("ccgc_gate"),
        "box_ffn_layers": int(get("box_ffn_layers")),
        # Files written before model.downsample existed pooled after every stage.
        "downsample": metadata.get("model.downsample", "pool"),
    }


def stage_strides(cfg):
    """ModelConfig::StageStrides: 2 per stage, adjusted from the last stage to the tile size."""
    strides = [2] * len(cfg["backbone_layers"])
    total = 2 ** len(strides)
    tile = cfg["tile_size"]
    for i in range(len(strides) - 1, -1, -1):
        if total == tile:
            break
        if total > tile:
            total //= strides[i]
            strides[i] = 1
            if total < tile:
                strides[i] = tile // total
                total = tile
        else:
            strides[i] *= tile // total
            total = tile
    return strides


class FFD(nn.Module):
    """detector/model.cc in PyTorch; parameter and buffer names match the weights file."""

    def __init__(self, cfg):
        super().__init__()
        self.cfg = cfg
        self.backbone = nn.ModuleList()
        c_in = 3
        for layers, c_out, stride in zip(cfg["backbone_layers"], cfg["backbone_channels"],
                                         stage_strides(cfg)):
            # ModelConfig::Sampling: "conv" strides the stage's first conv (at most 2), pools the rest.
            conv_stride = min(stride, 2) if cfg["downsample"] == "conv" else 1
            pool = stride // conv_stride
            stage = []
            for layer in range(layers):
                stage += [nn.Conv2d(c_in, c_out, 3, stride=conv_stride if layer == 0 else 1,
                                    padding=1, bias=False), nn.BatchNorm2d(c_out), nn.ReLU()]
                c_in = c_out
            if pool > 1:
                stage.append(nn.MaxPool2d(pool))
            self.backbone.append(nn.Sequential(*stage))
        d, n_g, r = cfg["query_dim"], cfg["queries_per_tile"], cfg["ccgc_expansion"]
        c = d * n_g
        self.to_queries = nn.Conv2d(c_in, c, 1)
        self.qt = nn.ModuleList([nn.Conv2d(c, c, 1) for _ in range(cfg["lor_repeats"])])
        self.ccgc_expand = nn.ModuleList([nn.Conv2d(c, r * c, 1) for _ in range(cfg["lor_repeats"])])
        self.ccgc_squeeze = nn.ModuleList([nn.Conv2d(r * c, c, 1) for _ in range(cfg["lor_repeats"])])
        self.ffn_c = nn.Linear(d, 2)
        ffn_b = []
        for _ in range(cfg["box_ffn_layers"] - 1):
            ffn_b += [nn.Linear(d, d), nn.ReLU()]
        ffn_b.append(nn.Linear(d, 4))
        self.ffn_b = nn.Sequential(*ffn_b)

    def forward(self, images):
        t = images
        for stage in self.backbone:
            t = stage(t)
        t = self.to_queries(t)
        for qt, expand, squeeze in zip(self.qt, self.ccgc_expand, self.ccgc_squeeze):
            t = torch.relu(qt(t) + t)
            z = squeeze(torch.relu(expand(t.mean((2, 3), keepdim=True))))
            t = t * (torch.softmax(z, 1) if self.cfg["ccgc_gate"] == "softmax" else torch.sigmoid(z))
        b, _, h_o, w_o = t.shape
        n_g, d = self.cfg["queries_per_tile"], self.cfg["query_dim"]
        q = t.view(b, n_g, d, h_o, w_o).permute(0, 3, 4, 1, 2).reshape(b, h_o * w_o * n_g, d)
        return self.ffn_c(q), self.ffn_b(q)


def preprocess(rgb_u8):
    """PreprocessImages: [B, H, W, 3] uint8 -> [B, 3, H, W] float, (x / 255 - 0.5) / 0.25."""
    return ((rgb_u8.permute(0, 3, 1, 2).float() / 255.0 - 0.5) / 0.25).contiguous()


def load_model(path):
    tensors, metadata = read_safetensors(path)
    if metadata.get("format") != "ffd-weights":
        raise ValueError(f"{path}: format '{metadata.get('format')}', expected ffd-weights")
    model = FFD(model_config(metadata, path))
    model.load_state_dict(tensors, strict=True)
    return model.eval()


def check_reference(model, path, device):
    ref, _ = read_safetensors(path)
    with torch.no_grad():
        logits, boxes = model(preprocess(ref["images"]).to(device))
    logits, boxes = logits.cpu(), boxes.cpu()
    # float32 on another runtime and device (cuDNN may pick other conv algorithms, TF32 is off).
    errors = {"logits": (logits - ref["logits"]).abs().max().item(),
              "boxes": (boxes - ref["boxes"]).abs().max().item()}
    ok = all(e < 1e-3 for e in errors.values())
    print(f"reference {path}: {ref['images'].shape[0]} images, max |diff| logits "
          f"{errors['logits']:.2e}, boxes {errors['boxes']:.2e} (tolerance 1e-3): "
          f"{'match' if ok else 'MISMATCH'}")
    return ok


def bench(model, device, batches, iterations):
    cfg = model.cfg
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else -1
    print(f"pytorch-eager: host {socket.gethostname()}, {os.cpu_count()} CPUs, load average "
          f"{load:.2f}, torch {torch.__version__}, device {device}, {torch.get_num_threads()} torch "
          f"threads, input {cfg['image_width']}x{cfg['image_height']}, median of {iterations} "
          f"forwards after 5 warm-up")
    gen = torch.Generator().manual_seed(0)
    for batch in batches:
        rgb = torch.randint(0, 256, (batch, cfg["image_height"], cfg["image_width"], 3),
                            dtype=torch.uint8, generator=gen)
        images = preprocess(rgb).to(device)
        ms = []
        with torch.no_grad():
            for k in range(iterations + 5):
                t0 = time.perf_counter()
                _, boxes = model(images)
                boxes[0, 0, 0].item()  # waits for the device, as ffd_train bench-infer does
                if k >= 5:
                    ms.append(1e3 * (time.perf_counter() - t0))
        ms.sort()
        median = ms[len(ms) // 2]
        print(f"  batch {batch:4d}: median {median:9.3f} ms, p90 {ms[len(ms) * 9 // 10]:9.3f} ms "
              f"per forward, {1e3 * batch / median:10.1f} frames/s")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--weights", required=True, help="FFD weights (*.safetensors)")
    parser.add_argument("--reference", help="output of `ffd_train reference` to check against")
    parser.add_argument("--device", default="cuda", help="cpu, cuda or cuda:N")
    parser.add_argument("--batches", default="1,64", help="comma-separated batch sizes")
    parser.add_argument("--iterations", type=int, default=50, help="timed forwards per batch")
    args = parser.parse_args()
    torch.backends.cudnn.allow_tf32 = False  # match LibTorch's float32 defaults
    torch.backends.cuda.matmul.allow_tf32 = False
    device = torch.device(args.device)
    model = load_model(args.weights).to(device)
    ok = check_reference(model, args.reference, device) if args.reference else True
    bench(model, device, [int(b) for b in args.batches.split(",")], args.iterations)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
