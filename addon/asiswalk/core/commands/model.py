"""Build the environment model (method §3) of a scan and save it.

``python -m asiswalk model SCAN [SCAN...] -o MODEL [--voxel-size M] [--cell-size M]
[--set STAGE.FIELD=VALUE ...] [--summary FILE] [--quiet]``

Writes the folder MODEL (model.json + arrays.npz, docs/environment_model.md) and a JSON
summary (counts, surfaces, flights, ramps, stage timings) to MODEL/summary.json (or
--summary FILE), and prints the summary unless --quiet.
"""
from __future__ import annotations

import json
import os
import sys
import time

from ..errors import ParameterError
from ..scan import UNITS, read_scan


def add_arguments(parser):
    parser.add_argument("scans", nargs="+", metavar="SCAN", help="scan file(s), merged")
    parser.add_argument("-o", "--output", required=True, metavar="MODEL",
                        help="model folder to write")
    parser.add_argument("--units", choices=UNITS, default="auto",
                        help="input unit (default: what the file says, else metres)")
    parser.add_argument("--voxel-size", type=float, default=None, metavar="M",
                        help="down-sampling voxel edge in metres (default 0.03)")
    parser.add_argument("--cell-size", type=float, default=None, metavar="M",
                        help="walk-surface image cell in metres (default 0.05)")
    parser.add_argument("--set", action="append", default=[], metavar="STAGE.FIELD=VALUE",
                        help="any stage option, e.g. nav_graph.node_spacing=0.4 or "
                             "stairs.boundary.iterations=2 (repeatable)")
    parser.add_argument("--summary", default=None, metavar="FILE",
                        help="where to write the JSON summary (default MODEL/summary.json)")
    parser.add_argument("--quiet", action="store_true", help="print nothing on success")


def _value(text: str):
    low = text.lower()
    if low in ("true", "false"):
        return low == "true"
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    raise ParameterError(f"--set: {text!r} is not a number or true/false", parameter="--set")


def parse_options(args) -> dict:
    options: dict = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        parts = key.strip().split(".")
        if not sep or len(parts) < 2 or not all(parts):
            if sep and len(parts) == 1 and parts[0] == "min_points":
                options["min_points"] = _value(value)
                continue
            raise ParameterError(f"--set: expected STAGE.FIELD=VALUE, got {item!r}",
                                 parameter="--set")
        node = options
        for p in parts[:-1]:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise ParameterError(f"--set: {key!r} conflicts with another --set",
                                     parameter="--set")
        node[parts[-1]] = _value(value)
    if args.voxel_size is not None:
        options.setdefault("downsample", {})["voxel_size"] = args.voxel_size
    if args.cell_size is not None:
        options.setdefault("nav_graph", {})["cell_size"] = args.cell_size
    return options


def run(args) -> int:
    from ..environment import build_environment
    options = parse_options(args)
    out = os.fspath(args.output)
    if os.path.exists(out) and not os.path.isdir(out):
        raise ParameterError(f"-o: {out} exists and is not a folder", parameter="-o")
    t0 = time.perf_counter()
    cloud = read_scan(args.scans, units=args.units)
    read_s = time.perf_counter() - t0
    model = build_environment(cloud, options)
    model.save(out)
    summary = model.summary()
    summary["timings_s"] = {"read": read_s, **summary["timings_s"]}
    summary["sources"] = [os.fspath(s) for s in args.scans]
    summary["model"] = out
    path = args.summary or os.path.join(out, "summary.json")
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(summary, fh, indent=2)
    if not args.quiet:
        json.dump(summary, sys.stdout, indent=2)
        print()
    return 0
