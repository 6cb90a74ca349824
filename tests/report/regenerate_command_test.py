#!/usr/bin/python3
"""The command under each figure regenerates it at the scale its cases ran at: a report drawn
from a full-scale store says --scale full, a quick or mixed one --scale quick, and a video
(full scale only) always --scale full."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "report"))
from make_report import regenerate_command  # noqa: E402


def main() -> int:
    spec = "experiments/sph/kernels.json"
    checks = [
        ("--scale full" in regenerate_command(spec, {"full"}, "figure"), "full-scale cases"),
        ("--scale quick" in regenerate_command(spec, {"quick"}, "table"), "quick-scale cases"),
        ("--scale quick" in regenerate_command(spec, {"quick", "full"}, "figure"), "mixed scales"),
        ("--scale quick" in regenerate_command(spec, {None}, "figure"), "a manifest without a scale"),
        ("--scale full" in regenerate_command(spec, {"quick"}, "video"), "a video"),
        (regenerate_command(spec, {"full"}, "figure").startswith(f"build/bin/lumiflow run {spec} "), "names the spec"),
    ]
    failed = [what for ok, what in checks if not ok]
    for what in failed:
        print(f"FAIL: {what}")
    print(f"regenerate command: {len(checks) - len(failed)} of {len(checks)} checks pass")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
