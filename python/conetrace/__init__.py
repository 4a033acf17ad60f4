"""conetrace from Python: render scenes (JSON files or dicts in the same format) to numpy arrays.

    import conetrace
    image, stats = conetrace.render("scenes/three-spheres.json", width=320, height=180, shadows="rays")
    # image: float32 array (H, W, 3) of linear RGB, bit-identical to `conetrace render ... -o out.exr`

Scenes are parsed and validated by the CLI's own loader: a bad scene raises conetrace.SceneError with the CLI's
message and, for a bad value, its JSON path (e.g. "objects[2].radius").
"""

import json
import os
import re

from . import _conetrace

__all__ = ["Scene", "SceneError", "load_scene", "render", "compare", "read_image", "write_image"]
__version__ = _conetrace.__version__

# Overrides that belong to the scene's "image" section; every other override goes to "render".
_IMAGE_KEYS = ("width", "height", "exposure", "tonemap")
# A JSON path as the loader writes it: (root), or keys and [index] / ["key"] subscripts.
_JSON_PATH = r"(\(root\)|(?:[A-Za-z_]\w*|\[[^\]]*\])(?:\.[A-Za-z_]\w*|\[[^\]]*\])*)"


class SceneError(ValueError):
    """A scene that cannot be loaded. str(e) is the CLI's message; json_path is the JSON path of a bad value
    ("render.spp", "objects[2].radius", "(root)"), or None for a syntax error, which has line and column."""

    def __init__(self, message, source):
        super().__init__(message)
        self.message = message
        self.source = source
        self.json_path = None
        self.line = self.column = None
        syntax = re.match(re.escape(source) + r":(\d+):(\d+): ", message)
        semantic = re.match(re.escape(source) + r": " + _JSON_PATH + r": ", message)
        if syntax:
            self.line, self.column = int(syntax.group(1)), int(syntax.group(2))
        elif semantic:
            self.json_path = semantic.group(1)


class Scene:
    """A loaded, validated scene. Keeps where it came from so that render() can apply overrides to it."""

    def __init__(self, native, origin, base_dir):
        self._native = native
        self._origin = origin
        self._base_dir = base_dir

    width = property(lambda self: self._native.width)
    height = property(lambda self: self._native.height)
    source = property(lambda self: self._native.source)

    def __repr__(self):
        return f"conetrace.Scene({self.source!r}, {self.width}x{self.height})"


def _with_overrides(doc, overrides):
    doc = dict(doc)
    for key, value in overrides.items():
        section = "image" if key in _IMAGE_KEYS else "render"
        doc[section] = {**doc.get(section, {}), key: value}
    return doc


def _no_duplicates(pairs):
    keys = [k for k, _ in pairs]
    if len(set(keys)) != len(keys):
        raise ValueError("duplicate key")
    return dict(pairs)


def _parse(native_call, source):
    try:
        return native_call()
    except _conetrace.NativeSceneError as e:
        raise SceneError(str(e), source) from None


def load_scene(scene, base_dir=None, **overrides):
    """Load and validate a scene: a path to a JSON scene file or a glTF file (.gltf, .glb), a dict in the JSON
    format, or a Scene.

    Overrides are the "image" and "render" keys (width, height, spp, shadows, reflections, shadow_samples,
    glossy_samples, cone_buffer, max_depth, seed, ...) and are validated like the file's own values. Mesh paths of
    a dict are relative to base_dir (default: the current folder). Raises SceneError."""
    if isinstance(scene, Scene):
        if not overrides:
            return scene
        return load_scene(scene._origin, scene._base_dir if base_dir is None else base_dir, **overrides)
    if isinstance(scene, dict):
        source = "<dict>"
        text = json.dumps(_with_overrides(scene, overrides))
        folder = os.fspath(base_dir) if base_dir is not None else ""
        return Scene(_parse(lambda: _conetrace.parse_text(text, source, folder), source), scene, base_dir)
    path = os.fspath(scene)
    if not overrides:
        return Scene(_parse(lambda: _conetrace.load_file(path), path), path, base_dir)
    if _conetrace.is_gltf_path(path):
        # A glTF file takes overrides as the JSON scene that imports it (docs/scene-format.md, "import").
        text = json.dumps(_with_overrides({"import": os.path.basename(path)}, overrides))
        folder = os.path.dirname(path)
        return Scene(_parse(lambda: _conetrace.parse_text(text, path, folder), path), path, base_dir)
    try:
        with open(path, "rb") as f:
            doc = json.loads(f.read(), object_pairs_hook=_no_duplicates)
        if not isinstance(doc, dict):
            raise ValueError("not an object")
    except (OSError, ValueError):
        # Unreadable or malformed: the native loader raises the CLI's exact message (file:line:column).
        _parse(lambda: _conetrace.load_file(path), path)
        raise
    text = json.dumps(_with_overrides(doc, overrides))
    folder = base_dir if base_dir is not None else os.path.dirname(path)
    return Scene(_parse(lambda: _conetrace.parse_text(text, path, os.fspath(folder)), path), path, base_dir)


def render(scene, threads=0, aov="color", progress=False, **overrides):
    """Render a scene (path, dict or Scene; overrides as in load_scene).

    Returns (image, stats): a float32 array of shape (height, width, 3) of linear RGB, bit-identical to the CLI's
    EXR output, and the dict `conetrace render --stats-json` writes (without scene and output). The look
    overrides exposure= and tonemap= (the "image" keys) are validated but change only the CLI's PNG output: the
    array stays linear, and write_image does not apply them. threads=0 uses every core; aov is "color" or "visibility". The GIL is released while rendering; Ctrl-C (KeyboardInterrupt)
    stops the render."""
    loaded = load_scene(scene, **overrides)
    return _conetrace.render(loaded._native, threads=threads, aov=aov, progress=progress)


def compare(a, b):
    """Metrics of test image a against reference b (arrays (H, W, 3) of linear RGB): rmse, psnr, mean_rel_error,
    ssim, as `conetrace compare`. Raises ValueError when the sizes differ."""
    return _conetrace.compare(a, b)


def read_image(path):
    """Read a .png (sRGB, returned linear) or .exr image as a float32 array (H, W, 3)."""
    return _conetrace.read_image(os.fspath(path))


def write_image(path, image):
    """Write an array (H, W, 3) of linear RGB to .png (8-bit sRGB) or .exr (32-bit float), atomically."""
    _conetrace.write_image(os.fspath(path), image)
