#!/usr/bin/env python3
"""Writes the hand-made reproducers of tests/fuzz/regressions/ from the shipped inputs.

Each is the smallest input that shows one class of fuzz finding (see README.md). Run it
again only to regenerate them; the files are committed, and the ones the fuzzer saved
(minimized) sit beside them.
"""
import copy
import json
import pathlib

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]
EX = ROOT / "experiments"


def load(rel):
    return json.loads((EX / rel).read_text())


def write(rel, text):
    path = HERE / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


def dumps(doc, raws=None):
    """json.dumps with "@RAWn@" strings replaced by raw text (1e999, deep nesting)."""
    text = json.dumps(doc, indent=1, ensure_ascii=False)
    for k, raw in enumerate(raws or []):
        text = text.replace(json.dumps(f"@RAW{k}@"), raw)
    return text


DEEP = "[" * 100000 + "1" + "]" * 100000  # overflows an 8 MiB stack in any recursive pass
DEEPISH = "[" * 5000 + "1" + "]" * 5000     # far beyond a nesting limit, but small

# --- spec: load_experiment + expand_cases --------------------------------------------------
fresnel = load("render/fresnel.json")
whitted = load("render/whitted_cornell.json")

d = copy.deepcopy(fresnel)
d["outputs"]["metrics"] = ["R_normal"] * 20000
write("spec/render--fresnel--outputs-metrics-20000-duplicates.json", json.dumps(d))

d = copy.deepcopy(fresnel)
d["outputs"]["metrics"] = [f"m{i}" for i in range(20000)]
write("spec/render--fresnel--outputs-metrics-20000-distinct.json", json.dumps(d))

d = copy.deepcopy(fresnel)
d["params"]["samples"] = "@RAW0@"
write("spec/render--fresnel--params-nested-100000.json", dumps(d, [DEEP]))

d = copy.deepcopy(fresnel)
d["title"] = "t" * 30000
write("spec/render--fresnel--title-30000-chars.json", dumps(d))

d = copy.deepcopy(fresnel)
d["rng_seed"] = "@RAW0@"
write("spec/render--fresnel--rng_seed-1e999.json", dumps(d, ["1e999"]))

d = copy.deepcopy(fresnel)
d["rng_seed"] = "@RAW0@"
write("spec/render--fresnel--rng_seed-2pow64.json", dumps(d, ["18446744073709551616"]))

d = copy.deepcopy(whitted)
d["scales"]["quick"]["params"]["width"] = "@RAW0@"
write("spec/render--whitted_cornell--width-4294967328.json", dumps(d, ["4294967328"]))

d = copy.deepcopy(whitted)
d["scales"]["full"]["params"]["width"] = 1000000
d["scales"]["full"]["params"]["height"] = 1000000
write("spec/render--whitted_cornell--image-1e12-pixels.json", dumps(d))

d = copy.deepcopy(whitted)
d["sweep"]["whitted_variant"] = ["exact"] * 20000
write("spec/render--whitted_cornell--sweep-20000-equal-values.json", json.dumps(d))

d = copy.deepcopy(whitted)
d["sweep"] = {f"k{i}": [1, 2] for i in range(64)}
write("spec/render--whitted_cornell--sweep-2pow64-cases.json", dumps(d))

d = copy.deepcopy(whitted)
d["params"]["scene"] = "../scenes/render/fuzz.fifo"
write("spec/render--whitted_cornell--scene-fifo.json", dumps(d))

d = copy.deepcopy(whitted)
d["params"]["scene"] = "/dev/zero"
write("spec/render--whitted_cornell--scene-dev-zero.json", dumps(d))

d = copy.deepcopy(whitted)
d["params"]["scene"] = "a/" * 15000 + "x.json"
write("spec/render--whitted_cornell--scene-path-30000-chars.json", dumps(d))

# --- render_scene: load_scene on JSON ---------------------------------------------------------
scene = json.loads((ROOT / "tests/fuzz/corpus/render/fuzz_mesh_scene.json").read_text())

d = copy.deepcopy(scene)
d["camera"]["fov_deg"] = "@RAW0@"
write("render_scene/number-1e999.json", dumps(d, ["1e999"]))

d = copy.deepcopy(scene)
d["camera"]["position"] = "@RAW0@"
write("render_scene/nested-5000.json", dumps(d, [DEEPISH]))

d = copy.deepcopy(scene)
d["objects"][0]["file"] = "/dev/zero"
write("render_scene/mesh-dev-zero.json", dumps(d))

d = copy.deepcopy(scene)
d["objects"][0]["file"] = "fuzz.fifo"
write("render_scene/mesh-fifo.json", dumps(d))

d = copy.deepcopy(scene)
d["camera"]["width"] = "@RAW0@"
write("render_scene/width-4294967328.json", dumps(d, ["4294967328"]))

d = copy.deepcopy(scene)
d["objects"][0]["scale"] = 1e308
write("render_scene/mesh-scale-1e308.json", dumps(d))

d = copy.deepcopy(scene)
d["materials"][0]["name"] = "m" * 30000
d["objects"][0]["material"] = "m" * 30000
write("render_scene/material-name-30000-chars.json", dumps(d))

# --- scn: load_scene on NRenderer's text format -----------------------------------------------
scn = (EX / "scenes/render/ray_cast_cornel.scn").read_text()
write("scn/numbers-overflow-float.scn",
      scn.replace("R 0.4", "R 1e39", 1).replace("0.73 0.73 0.73", "nan inf 1e999", 1))
write("scn/material-type-2pow32.scn", scn.replace("Material White", "Material White 4294967296", 1))
write("scn/name-30000-chars.scn", scn.replace("Material White", "Material " + "W" * 30000, 1))
write("scn/sphere-huge-translation.scn", "Begin Material\nMaterial W 0\nEnd\nBegin Model\nModel M\n"
      "Translation 3e38 3e38 3e38\nSphere S W\nP 3e38 3e38 3e38\nR 3e38\nEnd\n")

# --- obj: load_obj ------------------------------------------------------------------------------
tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
write("obj/face-index-abc.obj", tri + "f abc 1 2\n")
write("obj/face-index-4294967328.obj", tri + "f 4294967328 1 2\n")
write("obj/face-index-int-min.obj", tri + "f -2147483648 1 2\n")
write("obj/face-index-zero.obj", tri + "f 0 1 2\n")
write("obj/face-slashes-only.obj", tri + "f // 1 2\n")
write("obj/face-30000-indices.obj", tri + "f" + " 1 2 3" * 10000 + "\n")
write("obj/vertex-1e999.obj", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")

# --- euler_scene: the euler scene files through the spec loader --------------------------------
plate = load("scenes/euler/plate2d.json")
d = copy.deepcopy(plate)
d["dim"] = 7
write("euler_scene/euler--smoke2d_plate--plate2d--dim-7.json", dumps(d))
d = copy.deepcopy(plate)
del d["dim"]
write("euler_scene/euler--smoke2d_plate--plate2d--dim-missing.json", dumps(d))
write("euler_scene/euler--smoke2d_plate--plate2d--not-an-object.json", "null\n")
d = copy.deepcopy(plate)
d["size"] = "@RAW0@"
write("euler_scene/euler--smoke2d_plate--plate2d--nested-100000.json", dumps(d, [DEEP]))
d = copy.deepcopy(plate)
d["cell_size"] = "@RAW0@"
write("euler_scene/euler--smoke2d_plate--plate2d--number-1e999.json", dumps(d, ["1e999"]))
cube = load("scenes/euler/cube3d.json")
d = copy.deepcopy(cube)
d["size"] = [100000, 100000, 100000]
write("euler_scene/euler--smoke3d_cube--cube3d--size-1e15-cells.json", dumps(d))
write("euler_scene/euler--smoke3d_cube--cube3d--size-1e15-cells.json.expect", "rejected\n")
d = copy.deepcopy(cube)
d["size"] = [65536, 65536, 65536]
write("euler_scene/euler--smoke3d_cube--cube3d--size-65536-cubed.json", dumps(d))
write("euler_scene/euler--smoke3d_cube--cube3d--size-65536-cubed.json.expect", "rejected\n")
d = copy.deepcopy(cube)
d["size"] = ["@RAW0@", 36, 36]
write("euler_scene/euler--smoke3d_cube--cube3d--size-4294967328.json", dumps(d, ["4294967328"]))

# --- sph_scene: the SPH scene files through the spec loader ------------------------------------
block = load("scenes/sph/block2d_seed.json")
write("sph_scene/sph--block2d--block2d_seed--not-an-object.json", "[1, 2, 3]\n")
d = copy.deepcopy(block)
d["spacing"] = "@RAW0@"
write("sph_scene/sph--block2d--block2d_seed--nested-5000.json", dumps(d, [DEEPISH]))
d = copy.deepcopy(block)
d["h"] = "@RAW0@"
write("sph_scene/sph--block2d--block2d_seed--number-1e999.json", dumps(d, ["1e999"]))
d = copy.deepcopy(block)
d["spacing"] = "@RAW0@"
write("sph_scene/sph--block2d--block2d_seed--spacing-1e-320.json", dumps(d, ["1e-320"]))
d = copy.deepcopy(block)
d["blocks"] = [block["blocks"][0]] * 1025
write("sph_scene/sph--block2d--block2d_seed--blocks-1025.json", json.dumps(d))
d = copy.deepcopy(block)
d["box_lo"] = [-1e308, -1e308]
d["box_hi"] = [1e308, 1e308]
write("sph_scene/sph--block2d--block2d_seed--box-1e308.json", dumps(d))

# --- render_spec_scene: the render scenes through the render specs -----------------------------
wscene = load("scenes/render/whitted_cornell.json")
write("render_spec_scene/render--whitted_cornell--whitted_cornell--not-an-object.json", "null\n")
d = copy.deepcopy(wscene)
d["camera"]["fov_deg"] = "@RAW0@"
write("render_spec_scene/render--whitted_cornell--whitted_cornell--number-1e999.json", dumps(d, ["1e999"]))
d = copy.deepcopy(wscene)
d["camera"]["position"] = "@RAW0@"
write("render_spec_scene/render--whitted_cornell--whitted_cornell--nested-100000.json", dumps(d, [DEEP]))
d = copy.deepcopy(wscene)
d["objects"] = [{"type": "mesh", "file": "/dev/zero", "material": "White"}]
write("render_spec_scene/render--whitted_cornell--whitted_cornell--mesh-dev-zero.json", dumps(d))
d = copy.deepcopy(wscene)
d["objects"] = [{"type": "mesh", "file": "fuzz_cube.obj", "material": "White"}] * 2000
write("render_spec_scene/render--dielectric--whitted_cornell--mesh-2000-times.json", json.dumps(d))
