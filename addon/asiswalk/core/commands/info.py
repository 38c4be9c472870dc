"""Print what a scan holds: point count, bounds, units, origin, fields.

``python -m asiswalk info SCAN [SCAN...] [--units auto|m|ft|us-ft] [--json]``;
several files are merged as read_scan merges them.
"""
from __future__ import annotations

import json

from ..scan import UNITS, read_scan


def add_arguments(parser):
    parser.add_argument("scans", nargs="+", metavar="SCAN", help="scan file(s), merged")
    parser.add_argument("--units", choices=UNITS, default="auto",
                        help="input unit (default: what the file says, else metres)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def describe(cloud) -> dict:
    lo, hi = cloud.bounds()
    return {
        "points": len(cloud),
        "dropped_nonfinite": cloud.dropped_nonfinite,
        "units": cloud.units,
        "source_units": list(cloud.source_units),
        "origin": [float(v) for v in cloud.origin],
        "bounds_min": [float(v) for v in lo],
        "bounds_max": [float(v) for v in hi],
        "fields": ["positions"] + cloud.fields(),
        "viewpoints": cloud.viewpoints.tolist(),
        "sources": list(cloud.sources),
    }


def run(args) -> int:
    info = describe(read_scan(args.scans, units=args.units))
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    fmt = lambda v: "(" + ", ".join(f"{x:.3f}" for x in v) + ")"  # noqa: E731
    print(f"points:     {info['points']} ({info['dropped_nonfinite']} non-finite dropped)")
    print(f"units:      {info['units']} (converted to metres)")
    print(f"origin:     {fmt(info['origin'])} m")
    print(f"bounds:     {fmt(info['bounds_min'])} .. {fmt(info['bounds_max'])} m (world)")
    print(f"fields:     {', '.join(info['fields'])}")
    print(f"viewpoints: {len(info['viewpoints'])}")
    for source, unit in zip(info["sources"], info["source_units"]):
        print(f"source:     {source} [{unit}]")
    return 0
