#!/usr/bin/python3
"""Fails when a deterministic benchmark counter differs from the baseline.

Deterministic counters are the user counters of Google Benchmark JSON that count work
(iterations, rays, pairs, cells ...): the same code must do the same work. A counter is
taken as deterministic when its name names no time, rate or memory unit (s_/ms/us/ns
prefixes or suffixes, per_, rate, time, rss, bytes, speedup) and, where the baseline has
repetitions, its standard deviation there is zero. Times and rates are left to compare.py.
"""
import json
import re
import sys

NOISY_NAME = re.compile(r"(^|_)(s|ms|us|ns)(_|$)|/s$|per_|rate|time|seconds|rss|bytes|speedup", re.IGNORECASE)
STANDARD = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations", "real_time",
            "cpu_time", "time_unit", "family_index", "per_family_instance_index", "aggregate_name", "aggregate_unit",
            "bytes_per_second", "items_per_second", "label", "error_occurred", "error_message"}


def counters(path):
    """{(benchmark, counter): value} of the deterministic counters (means of repetitions)."""
    out, varying = {}, set()
    for b in json.load(open(path))["benchmarks"]:
        run = b.get("run_name", b["name"])
        aggregate = b.get("aggregate_name") if b.get("run_type") == "aggregate" else None
        for k, v in b.items():
            if k in STANDARD or not isinstance(v, (int, float)) or NOISY_NAME.search(k):
                continue
            if aggregate == "stddev" and v != 0:
                varying.add((run, k))
            elif aggregate in (None, "mean"):
                out[(run, k)] = v
    return {key: v for key, v in out.items() if key not in varying}


def main(old_path, new_path):
    old, new = counters(old_path), counters(new_path)
    bad = 0
    for key, v in sorted(new.items()):
        if key in old and old[key] != v:
            print(f"REGRESSION {key[0]} counter {key[1]}: {old[key]} -> {v}")
            bad += 1
    print(f"deterministic counters: {len(new)} compared, {bad} changed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
