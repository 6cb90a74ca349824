#!/usr/bin/python3
"""The report embeds a case's video: a tiny block2d case with animation_frames set, run by
lumiflow, gives a report whose block2d section holds a <video> of that case (the file copied
beside the figures, byte for byte, captioned with what it shows); the same case without
animation_frames (as at the quick scale) gives a report without any <video>. The page with
the video passes the browser check (headless Chromium loads it without an error).

    video_embed_test.py LUMIFLOW
"""
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PYTHON = "/usr/bin/python3"


def tiny_block2d(experiments: Path, animation_frames: int) -> Path:
    """The shipped block2d spec at a tiny size (8 cm spacing, 0.3 s), in a folder of its own."""
    spec = json.loads((ROOT / "experiments" / "sph" / "block2d.json").read_text())
    spec["params"].update({"scene": str(ROOT / "experiments" / "scenes" / "sph" / "block2d_seed.json"),
                           "spacing": 0.08, "h": 0.16, "t_end": 0.3, "frames": [0.0, 0.1, 0.2, 0.3],
                           "report_times": [0.1, 0.2], "image_size": 64, "animation_frames": animation_frames})
    spec.pop("scales", None)
    spec.pop("$schema", None)
    path = experiments / "sph" / "block2d.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(spec, indent=2))
    return path


def report(lumiflow: str, work: Path, animation_frames: int) -> tuple[Path, Path]:
    """Runs the tiny case and the report on it; returns (the case directory, the report folder)."""
    experiments, store, out = work / "experiments", work / "results", work / "report"
    spec = tiny_block2d(experiments, animation_frames)
    run = subprocess.run([lumiflow, "run", str(spec), "--out", str(store), "--quiet"], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"FAIL: lumiflow run exited {run.returncode}: {run.stdout}{run.stderr}")
    made = subprocess.run([PYTHON, str(ROOT / "report" / "make_report.py"), "--force", "--experiments", str(experiments),
                           "--results", str(store), "--out", str(out)], capture_output=True, text=True)
    if "block2d: figure module failed" in made.stderr or not (out / "index.html").exists():
        sys.exit(f"FAIL: make_report failed: {made.stdout}{made.stderr}")
    (case,) = [d for d in (store / "block2d").iterdir() if (d / "DONE").exists()]
    return case, out


PLAYER = """<!doctype html><html><head><meta charset="utf-8"></head><body><video id="v" muted src="{src}"></video>
<pre id="result">pending</pre><script>
var v = document.getElementById('v'), out = document.getElementById('result');
v.addEventListener('loadeddata', function () {{ out.textContent = 'loaded ' + v.videoWidth + 'x' + v.videoHeight; }});
v.addEventListener('error', function () {{ out.textContent = 'error ' + (v.error && v.error.code) + ' ' + (v.error && v.error.message); }});
</script></body></html>"""


def plays_in_chromium(out: Path, src: str) -> str:
    """What headless Chromium says of the video: "loaded WxH" once its first frame is decoded."""
    sys.path.insert(0, str(ROOT / "tests" / "report"))
    from browser_check import browser
    page = out / ".play-check.html"
    page.write_text(PLAYER.format(src=src))
    try:
        run = browser("--virtual-time-budget=10000", "--dump-dom", page.resolve().as_uri())
    finally:
        page.unlink()
    found = re.search(r'<pre id="result">([^<]*)</pre>', run.stdout)
    return found.group(1) if found else f"no result (exit {run.returncode}): {run.stderr[-300:]}"


def main() -> int:
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    lumiflow = sys.argv[1]
    problems = []
    with tempfile.TemporaryDirectory(prefix="lumiflow_video_report_") as tmp:
        case, out = report(lumiflow, Path(tmp) / "with", 10)
        page = (out / "index.html").read_text()
        videos = re.findall(r'<figure><video ([^>]*)></video><figcaption>(.*?)</figcaption>', page, re.S)
        if len(videos) != 1:
            problems.append(f"{len(videos)} <video> figures in the report of one case with a video")
        for attributes, caption in videos:
            for a in ("controls", "muted", "loop", "playsinline"):
                if not re.search(rf"\b{a}\b", attributes):
                    problems.append(f"the <video> lacks {a}: {attributes}")
            src = re.search(r'src="([^"]+)"', attributes).group(1)
            copied = out / src
            if not copied.is_file() or copied.read_bytes() != (case / "motion.mp4").read_bytes():
                problems.append(f"{src}: not a copy of {case / 'motion.mp4'}")
            for words in ("Animation (motion) of case default", "10 frames", "frames/s", "coloured by density",
                          "--scale full"):
                if words not in caption:
                    problems.append(f"the caption lacks {words!r}: {caption}")
        # Chromium decodes it: the video's first frame loads with its size.
        if videos:
            decoded = plays_in_chromium(out, re.search(r'src="([^"]+)"', videos[0][0]).group(1))
            expected = f"loaded {json.loads((case / 'manifest.json').read_text())['animations']['motion']['width']}x"
            if not decoded.startswith(expected):
                problems.append(f"Chromium did not decode the video: {decoded}")
        check = subprocess.run([PYTHON, str(ROOT / "tests" / "report" / "browser_check.py"), str(out)],
                               capture_output=True, text=True)
        if check.returncode != 0:
            problems.append(f"the browser check failed on the page with the video: {check.stdout}{check.stderr}")

        _, still = report(lumiflow, Path(tmp) / "without", 0)
        if "<video" in (still / "index.html").read_text():
            problems.append("a report of a case without animation_frames has a <video>")
    for p in problems:
        print(f"FAIL: {p}")
    print(f"video embedding: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
