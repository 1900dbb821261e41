#!/usr/bin/env python3
"""Reads a rerun .rrd file back with the rerun SDK of the matching version and
prints what it holds, as JSON, for the tests (tests/log_rrd.rs):

    {"entities": {"/probes/acc_x": {"static_rows": 1, "rows": {"sim_time": 25600},
                                    "range": {"sim_time": [0, 999960937]},
                                    "components": ["Scalars:scalars", ...]}, ...}}

`rows` counts the temporal rows per timeline, `range` gives the first and
last time of each timeline as stored (nanoseconds for durations), `static_rows`
the static ones; for scalar series `scalars` gives the count and mean of the
values, for transforms `last` the translation and quaternion of the row with
the latest `sim_time`. Run it with the venv of tools/setup.sh:
    ~/.cache/geartwin-venv/bin/python tools/rrd_summary.py run.rrd
"""

import json
import sys

from rerun.experimental import RrdReader


def summary(path):
    entities = {}
    for chunk in RrdReader(path).store().stream().to_chunks():
        e = entities.setdefault(
            str(chunk.entity_path), {"static_rows": 0, "rows": {}, "range": {}, "components": set()}
        )
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            if ":" in name and not name.startswith("rerun."):
                e["components"].add(name)
        if chunk.is_static:
            e["static_rows"] += chunk.num_rows
            continue
        if "Scalars:scalars" in batch.schema.names:
            values = batch.column("Scalars:scalars").flatten().to_pylist()
            n0, s0 = e.get("scalars", {}).get("count", 0), e.get("scalars", {}).get("sum", 0.0)
            n1, s1 = n0 + len(values), s0 + sum(values)
            e["scalars"] = {"count": n1, "sum": s1, "mean": s1 / n1 if n1 else None}
        if "Transform3D:quaternion" in batch.schema.names and "sim_time" in batch.schema.names:
            times = batch.column("sim_time").cast("int64").to_pylist()
            i = max(range(len(times)), key=lambda k: times[k])
            if times[i] >= e.get("last", {}).get("sim_time", -1):
                e["last"] = {
                    "sim_time": times[i],
                    "quaternion": batch.column("Transform3D:quaternion")[i].as_py()[0],
                    "translation": batch.column("Transform3D:translation")[i].as_py()[0],
                }
        for timeline in chunk.timeline_names:
            e["rows"][timeline] = e["rows"].get(timeline, 0) + chunk.num_rows
            column = batch.column(timeline).cast("int64").to_pylist()
            lo, hi = min(column), max(column)
            old = e["range"].get(timeline)
            e["range"][timeline] = [lo, hi] if old is None else [min(old[0], lo), max(old[1], hi)]
    for e in entities.values():
        e["components"] = sorted(e["components"])
    return {"entities": entities}


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: rrd_summary.py FILE.rrd")
    json.dump(summary(sys.argv[1]), sys.stdout, indent=1, sort_keys=True)
    print()
