#!/usr/bin/python3
"""Fails when a deterministic benchmark counter differs from the baseline.

Deterministic counters are the user counters of Google Benchmark JSON whose names do not
describe a rate or a time (iterations, rays, pairs, elements ...): the same code must do
the same work. Rates (per_second, /s) and times are noise and are left to compare.py.
"""
import json
import sys

RATE_WORDS = ("per_second", "_per_s", "rate", "time", "seconds", "ms", "bytes_per", "items_per")
STANDARD = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations", "real_time",
            "cpu_time", "time_unit", "family_index", "per_family_instance_index", "aggregate_name", "aggregate_unit",
            "bytes_per_second", "items_per_second", "label", "error_occurred", "error_message"}


def counters(path):
    out = {}
    for b in json.load(open(path))["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "mean":
            continue
        for k, v in b.items():
            if k in STANDARD or not isinstance(v, (int, float)) or any(w in k.lower() for w in RATE_WORDS):
                continue
            out[(b["run_name"] if "run_name" in b else b["name"], k)] = v
    return out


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
