"""The Python module against the CLI: same images bit for bit, same errors, overrides, shapes, Ctrl-C."""

import json
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import conetrace

SCENES = os.environ.get("CONETRACE_SCENES", os.path.join(os.path.dirname(__file__), "..", "..", "scenes"))
BINARY = os.environ.get("CONETRACE_BINARY", "conetrace")
SPHERES = os.path.join(SCENES, "three-spheres.json")

SMALL = {
    "camera": {"eye": [0, 1, 4], "look_at": [0, 0.5, 0], "fov": 45},
    "image": {"width": 24, "height": 16},
    "materials": {"grey": {"diffuse": [0.6, 0.6, 0.6]}, "shiny": {"diffuse": [0.2, 0.2, 0.2],
                                                                   "specular": [0.5, 0.5, 0.5], "exponent": 40}},
    "lights": [{"type": "sphere", "center": [1, 3, 1], "radius": 0.5, "radiance": [8, 8, 8]}],
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "grey"},
                {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "shiny"}],
}


def cli_render(tmp_path, scene_path, *flags):
    out = tmp_path / "cli.exr"
    subprocess.run([BINARY, "render", str(scene_path), "-o", str(out), "--quiet", *flags], check=True)
    return conetrace.read_image(out)


def test_render_from_dict_has_shape_dtype_and_stats():
    image, stats = conetrace.render(SMALL)
    assert image.shape == (16, 24, 3)
    assert image.dtype == np.float32
    assert np.isfinite(image).all() and image.max() > 0
    assert stats["width"] == 24 and stats["height"] == 16
    assert stats["primary_rays"] == 24 * 16 * stats["spp"]
    for key in ("render_seconds", "setup_seconds", "shadow_rays", "reflection_rays", "cones", "threads", "shadows"):
        assert key in stats


@pytest.mark.parametrize("flags", [
    {"width": 64, "height": 36},
    {"width": 48, "height": 27, "spp": 3, "shadows": "rays", "shadow_samples": 9, "reflections": "rays"},
    {"width": 40, "height": 24, "shadows": "hard", "reflections": "mirror", "cone_buffer": 16, "seed": 7},
])
def test_render_from_path_is_bit_identical_to_the_cli_exr(tmp_path, flags):
    cli_flags = []
    for key, value in flags.items():
        cli_flags += ["--" + key.replace("_", "-"), str(value)]
    expected = cli_render(tmp_path, SPHERES, *cli_flags)
    image, _ = conetrace.render(SPHERES, **flags)
    assert image.shape == expected.shape
    assert np.array_equal(image, expected)


def test_dict_and_path_render_the_same_and_match_the_cli(tmp_path):
    path = tmp_path / "small.json"
    path.write_text(json.dumps(SMALL))
    from_dict, _ = conetrace.render(SMALL)
    from_path, _ = conetrace.render(path)
    assert np.array_equal(from_dict, from_path)
    assert np.array_equal(from_path, cli_render(tmp_path, path))


def test_overrides_apply():
    base, base_stats = conetrace.render(SMALL)
    wide, wide_stats = conetrace.render(SMALL, width=30, height=10, shadows="hard", threads=1)
    assert wide.shape == (10, 30, 3)
    assert wide_stats["shadows"] == "hard" and base_stats["shadows"] == "cone"
    assert wide_stats["threads"] == 1
    assert SMALL["image"]["width"] == 24, "the caller's dict must not change"
    buf16, s16 = conetrace.render(SMALL, cone_buffer=16)
    assert s16["cone_buffer"] == 16
    assert not np.array_equal(buf16, base)


def test_look_overrides_are_image_keys_and_leave_the_array_linear():
    base, _ = conetrace.render(SMALL)
    looked, _ = conetrace.render(SMALL, exposure=1.5, tonemap="aces")
    assert np.array_equal(looked, base)
    with pytest.raises(conetrace.SceneError) as e:
        conetrace.load_scene(SMALL, tonemap="sepia")
    assert e.value.json_path == "image.tonemap"


def test_bad_scene_raises_with_the_json_path_and_the_cli_message(tmp_path):
    bad = json.loads(json.dumps(SMALL))
    bad["objects"][1]["radius"] = -1
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    with pytest.raises(conetrace.SceneError) as e:
        conetrace.load_scene(path)
    assert e.value.json_path == "objects[1].radius"
    cli = subprocess.run([BINARY, "render", str(path), "-o", str(tmp_path / "x.png")], capture_output=True, text=True)
    assert cli.returncode == 2
    assert cli.stderr.strip() == "conetrace render: " + str(e.value)
    with pytest.raises(conetrace.SceneError) as d:
        conetrace.render(bad)
    assert d.value.json_path == "objects[1].radius" and "must be > 0" in str(d.value)


def test_bad_override_and_syntax_errors():
    with pytest.raises(conetrace.SceneError) as e:
        conetrace.render(SMALL, cone_buffer=2)
    assert e.value.json_path == "render.cone_buffer"
    with pytest.raises(conetrace.SceneError) as u:
        conetrace.load_scene(SMALL, shadow="rays")
    assert u.value.json_path == "render.shadow" and "did you mean 'shadows'" in str(u.value)


def test_syntax_error_in_a_file_names_line_and_column(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{\n  "camera": ,\n}\n')
    for overrides in ({}, {"width": 8}):
        with pytest.raises(conetrace.SceneError) as e:
            conetrace.load_scene(path, **overrides)
        assert (e.value.line, e.value.json_path) == (2, None)
        assert str(e.value).startswith(str(path) + ":2:")


def test_compare_on_arrays():
    image, _ = conetrace.render(SMALL)
    same = conetrace.compare(image, image.copy())
    assert same["rmse"] == 0 and same["ssim"] == pytest.approx(1)
    brighter = conetrace.compare(image * 1.5, image)
    assert brighter["rmse"] > 0 and brighter["psnr"] < same["psnr"]
    expected_rmse = float(np.sqrt(np.mean((image.astype(np.float64) * 0.5) ** 2)))
    assert brighter["rmse"] == pytest.approx(expected_rmse, rel=1e-5)
    with pytest.raises(ValueError):
        conetrace.compare(image, image[:-1])


def test_ctrl_c_stops_a_render_and_the_gil_is_released():
    # Hours of work at 2048x2048 and 1024 spp; the interrupt comes from a Python thread, which can only run while
    # render() has released the GIL. Without both this test does not finish (ctest's timeout fails it).
    big = dict(SMALL, image={"width": 2048, "height": 2048}, render={"spp": 1024})
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            conetrace.render(big)
    finally:
        timer.cancel()
    image, _ = conetrace.render(SMALL)  # the module still works afterwards
    assert image.shape == (16, 24, 3)


def test_dict_with_a_mesh_resolves_it_from_base_dir_also_after_overrides():
    with open(os.path.join(SCENES, "bunny.json")) as f:
        bunny = json.load(f)
    scene = conetrace.load_scene(bunny, base_dir=SCENES)
    from_dict, _ = conetrace.render(scene, width=32, height=18, spp=1)
    from_path, _ = conetrace.render(os.path.join(SCENES, "bunny.json"), width=32, height=18, spp=1)
    assert np.array_equal(from_dict, from_path)
    with pytest.raises(conetrace.SceneError):
        conetrace.load_scene(bunny, base_dir=os.path.join(SCENES, "no-such-folder"))


def write_gltf(folder, camera=True):
    """A glTF file: a floor quad (two triangles, grey) seen from a camera above (unless not `camera`: then the
    loader frames the bounds), lit by one point light."""
    import struct
    positions = [-2, 0, -2, 2, 0, -2, 2, 0, 2, -2, 0, 2]
    indices = [0, 3, 2, 0, 2, 1]
    data = struct.pack("<12f", *positions) + struct.pack("<6H", *indices) + b"\0\0"
    (folder / "floor.bin").write_bytes(data)
    gltf = {
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "scene": 0, "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [{"mesh": 0},
                  {"camera": 0, "translation": [0, 3, 3], "rotation": [-0.3826834, 0, 0, 0.9238795]},
                  {"translation": [0, 1, 0], "extensions": {"KHR_lights_punctual": {"light": 0}}}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "aspectRatio": 2.0, "znear": 0.1}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.7, 0.7, 1], "metallicFactor": 0}}],
        "buffers": [{"uri": "floor.bin", "byteLength": len(data)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                        {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "count": 4, "componentType": 5126, "type": "VEC3",
                       "min": [-2, 0, -2], "max": [2, 0, 2]},
                      {"bufferView": 1, "count": 6, "componentType": 5123, "type": "SCALAR"}],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 5}]}},
    }
    if not camera:
        del gltf["cameras"], gltf["nodes"][1]["camera"]
    path = folder / ("floor.gltf" if camera else "floor-nocam.gltf")
    path.write_text(json.dumps(gltf))
    return path


def test_gltf_file_loads_and_renders_like_the_cli(tmp_path):
    path = write_gltf(tmp_path)
    scene = conetrace.load_scene(path)
    image, stats = conetrace.render(scene, spp=1)
    assert image.shape == (scene.height, scene.width, 3)
    assert image.max() > 0  # the lit floor
    small, _ = conetrace.render(path, width=40, height=20, spp=1)
    assert small.shape == (20, 40, 3)
    assert np.array_equal(small, cli_render(tmp_path, path, "--width", "40", "--height", "20", "--spp", "1"))


def test_gltf_with_one_side_takes_the_other_from_its_aspect_ratio(tmp_path):
    # Issue 11: render("x.glb", width=W) failed because the JSON import needed both sides. The file's camera
    # (aspect ratio 2) fills in the other side, as `conetrace render x.gltf --width W` does.
    path = write_gltf(tmp_path)
    wide, _ = conetrace.render(path, width=40, spp=1)
    assert wide.shape == (20, 40, 3)
    assert np.array_equal(wide, cli_render(tmp_path, path, "--width", "40", "--spp", "1"))
    tall, _ = conetrace.render(path, height=15, spp=1)
    assert tall.shape == (15, 30, 3)
    assert np.array_equal(tall, cli_render(tmp_path, path, "--height", "15", "--spp", "1"))
    # Without a camera the view framing the bounds is chosen for the size asked for, as in the CLI.
    framed = write_gltf(tmp_path, camera=False)
    for size in (("width", 30), ("height", 30)):
        image, _ = conetrace.render(framed, spp=1, **dict([size]))
        assert np.array_equal(image, cli_render(tmp_path, framed, "--" + size[0], str(size[1]), "--spp", "1"))
    both, _ = conetrace.render(framed, width=24, height=24, spp=1)
    assert np.array_equal(both, cli_render(tmp_path, framed, "--width", "24", "--height", "24", "--spp", "1"))
