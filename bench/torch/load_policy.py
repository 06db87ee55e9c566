#!/usr/bin/env python3
"""Opens a hybridnav policy file in PyTorch, with no library beyond torch.

The file is safetensors: an 8-byte little-endian header length, a JSON header, raw tensors. Its
metadata holds the architecture (PyTorch class names) and the actor's tensors are the state_dict
of that nn.Sequential under the prefix "actor.". MLP actors only (Linear, ReLU, LeakyReLU, Tanh);
a Conv1d encoder also passes trailing observation rows through, which nn.Sequential cannot.

Usage: /usr/bin/python3 bench/torch/load_policy.py POLICY [OBS ...]
prints the architecture, the spec, and the action for the observation if one is given.
"""
import json
import struct
import sys

import torch
from torch import nn

DTYPES = {"F32": torch.float32, "F64": torch.float64, "I64": torch.int64, "U8": torch.uint8}


def read_safetensors(path):
    with open(path, "rb") as f:
        data = f.read()
    (n,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8:8 + n])
    metadata = header.pop("__metadata__", {})
    body = data[8 + n:]
    tensors = {}
    for name, info in header.items():
        begin, end = info["data_offsets"]
        t = torch.frombuffer(bytearray(body[begin:end]), dtype=DTYPES[info["dtype"]])
        tensors[name] = t.reshape(info["shape"])
    return tensors, metadata


def build(architecture):
    layers, width = [], architecture["input_dim"]
    for layer in architecture["layers"]:
        kind = layer["type"]
        if kind == "Linear":
            layers.append(nn.Linear(width, layer["out_features"]))
            width = layer["out_features"]
        elif kind == "ReLU":
            layers.append(nn.ReLU())
        elif kind == "LeakyReLU":
            layers.append(nn.LeakyReLU(layer["negative_slope"]))
        elif kind == "Tanh":
            layers.append(nn.Tanh())
        else:
            raise SystemExit(f"layer type {kind} is not supported by this script")
    return nn.Sequential(*layers)


def load_policy(path):
    tensors, metadata = read_safetensors(path)
    actor = build(json.loads(metadata["architecture"]))
    state = {k[len("actor."):]: v for k, v in tensors.items() if k.startswith("actor.")}
    actor.load_state_dict(state, strict=True)
    return actor, metadata


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    actor, metadata = load_policy(sys.argv[1])
    print(actor)
    print("spec:", metadata["spec"])
    if len(sys.argv) > 2:
        obs = torch.tensor([float(x) for x in sys.argv[2:]])
        with torch.no_grad():
            print("action:", actor(obs).tolist())


if __name__ == "__main__":
    main()
