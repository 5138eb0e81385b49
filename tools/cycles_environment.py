"""Cycles references under an equirectangular environment map, in restir's convention.

Renders: runs ../shared/tools/cycles_reference.py (given by --reference-tool; its scene, camera,
material and render setup, unchanged) with its constant world replaced by the map, mapped and
scaled as restir's --environment, --environment-rotation, --environment-intensity and
--environment-visible do (docs/environment.md):

  blender -b --factory-startup --python tools/cycles_environment.py -- \\
      --reference-tool ../shared/tools/cycles_reference.py --environment MAP.hdr|MAP.exr \\
      [--environment-rotation DEG] [--environment-intensity X] [--environment-visible on|off] \\
      [--float-textures] SCENE.gltf|SCENE.glb --out OUT.exr [any other option of cycles_reference.py]

Statistics (no rendering): per-channel image means, and the means of the left and right thirds
of the image (for bench/cycles_environment.sh's "which side is lit" check), as one JSON line:

  blender -b --factory-startup --python tools/cycles_environment.py -- --stats A.exr [B.exr ...]

Averaging (no rendering): the pixel mean of same-sized images, written as a float32 RGB EXR with
ZIP compression (two half-sample renders with different seeds make one image and a measure of its
noise; with one input it converts a map that restir's EXR reader cannot decompress, such as
Blender's studio lights, to one it can):

  blender -b --factory-startup --python tools/cycles_environment.py -- --average OUT.exr A.exr B.exr ...

The mapping.  restir: a map direction (u, v) -> d_map = (sin phi sin theta, cos theta,
-cos phi sin theta) with phi = 2 pi (u - 1/2), theta = pi v (row 0 at the zenith), in glTF axes
(+Y up), and the world direction is R_y(rotation) d_map.  Cycles' equirectangular lookup
(direction_to_equirectangular) puts u = 1/2 along its +X (glTF +X) and u = 3/4 along its -Y (glTF
+Z), the zenith at its +Z (glTF +Y): restir's lookup at rotation -90 degrees.  So restir at
rotation a sees the map at R_y(-90 - a) applied to the world direction in Cycles' default lookup;
glTF's R_y(b) is Blender's R_z(b) (glTF (x, y, z) is Blender (x, -z, y), a proper rotation), so
the world's texture coordinate goes through a Mapping node (type Vector, which rotates) of
rotation Z = -(90 + a) degrees.  bench/cycles_environment.sh checks it with a sun that must light
a known face.

--environment-intensity is the Background's Strength (a scale of the radiance, as in restir).
--environment-visible off hides the world from camera rays (black background, same lighting),
as restir's flag does.  Cycles samples the world with its own importance map (sampling method
Automatic); that changes only its noise.  With --material-model lambert (or lambert_ggx) the
shared tool's Lambert BSDF gets base colour x (1 - metallic), glTF's diffuse lobe, which restir's
--lambert renders; the shared tool alone would render metals as diffuse base colour.  The JSON
sidecar (OUT.exr.json) gets an "environment" entry with all of this.

Needs NumPy inside Blender (Debian: python3-numpy) for the glTF importer and --stats.
"""

import importlib.util
import json
import math
import os
import sys

import bpy


def fail(message):
    # One line and a non-zero exit; Blender itself would print a traceback and exit 0.
    print("cycles_environment.py: " + message, file=sys.stderr)
    sys.stdout.flush()
    os._exit(2)


def split_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ours = {"reference_tool": None, "environment": None, "rotation": 0.0, "intensity": 1.0, "visible": True,
            "stats": None, "average": None, "float_textures": False}
    rest = []
    i = 0
    while i < len(argv):
        a = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else None
        takes = ("--reference-tool", "--environment", "--environment-rotation", "--environment-intensity",
                 "--environment-visible")
        if a in takes and nxt is None:
            fail("%s needs a value" % a)
        if a == "--stats":
            ours["stats"] = argv[i + 1:]
            break
        if a == "--average":
            ours["average"] = argv[i + 1:]
            break
        if a == "--float-textures":
            ours["float_textures"] = True
        elif a == "--reference-tool":
            ours["reference_tool"] = nxt; i += 1
        elif a == "--environment":
            ours["environment"] = nxt; i += 1
        elif a == "--environment-rotation":
            ours["rotation"] = number(a, nxt, -360.0, 360.0); i += 1
        elif a == "--environment-intensity":
            ours["intensity"] = number(a, nxt, 0.0, 1.0e6); i += 1
        elif a == "--environment-visible":
            if nxt not in ("on", "off"):
                fail("--environment-visible: expected on or off, got %r" % nxt)
            ours["visible"] = nxt == "on"; i += 1
        else:
            rest.append(a)
        i += 1
    return ours, rest


def number(name, text, lo, hi):
    try:
        value = float(text)
    except ValueError:
        fail("%s: expected a number, got %r" % (name, text))
    if not (lo <= value <= hi):  # also rejects NaN
        fail("%s: expected %g..%g, got %s" % (name, lo, hi, text))
    return value


# ---- --stats ------------------------------------------------------------------------------------

def stats(paths):
    import numpy as np
    if not paths:
        fail("--stats needs at least one .exr")
    out = {}
    for path in paths:
        rgb = load_rgb(path)[:, :, :3]
        h, w = rgb.shape[:2]
        third = max(w // 3, 1)
        out[path] = {
            "width": w, "height": h,
            "mean_rgb": rgb.mean(axis=(0, 1)).tolist(),
            "left_third_rgb": rgb[:, :third].mean(axis=(0, 1)).tolist(),
            "right_third_rgb": rgb[:, w - third:].mean(axis=(0, 1)).tolist(),
            "finite": bool(np.isfinite(rgb).all()),
        }
    print("CYCLES_ENVIRONMENT_STATS " + json.dumps(out))


def load_rgb(path):
    import numpy as np
    if not os.path.isfile(path):
        fail("%s: file not found" % path)
    image = bpy.data.images.load(os.path.abspath(path))
    w, h = image.size
    if w == 0 or h == 0:
        fail("%s: cannot read the image" % path)
    return np.array(image.pixels[:], dtype=np.float64).reshape(h, w, 4)


def average(args):
    if len(args) < 2:
        fail("--average needs OUT.exr and at least one input")
    out, inputs = args[0], args[1:]
    pixels = [load_rgb(p) for p in inputs]
    if any(p.shape != pixels[0].shape for p in pixels):
        fail("--average: the images differ in size")
    mean = sum(pixels) / len(pixels)
    mean[:, :, 3] = 1.0
    h, w = mean.shape[:2]
    image = bpy.data.images.new("average", w, h, alpha=True, float_buffer=True)
    image.colorspace_settings.name = "Linear"
    image.pixels[:] = mean.astype("float32").ravel()
    scene = bpy.context.scene
    settings = scene.render.image_settings
    settings.file_format = "OPEN_EXR"
    settings.color_mode = "RGB"
    settings.color_depth = "32"
    settings.exr_codec = "ZIP"
    image.filepath_raw = os.path.abspath(out)
    image.file_format = "OPEN_EXR"
    image.save_render(os.path.abspath(out), scene=scene)
    print("CYCLES_ENVIRONMENT_AVERAGE " + json.dumps({"out": out, "inputs": inputs}))


# ---- rendering ----------------------------------------------------------------------------------

def load_reference_tool(path):
    if not path:
        fail("--reference-tool PATH (../shared/tools/cycles_reference.py) is required")
    if not os.path.isfile(path):
        fail("%s: file not found" % path)
    spec = importlib.util.spec_from_file_location("cycles_reference", os.path.abspath(path))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)  # defines functions only; its main() runs when we call it
    for name in ("main", "setup_world", "override_materials"):
        if not hasattr(module, name):
            fail("%s has no %s(): not the expected cycles_reference.py" % (path, name))
    return module


def make_world(env):
    """The world: Background(Strength = intensity) of an Environment Texture looked up at
    Mapping(rotation Z = -(90 + rotation)) of the world direction (module docstring)."""
    image = bpy.data.images.load(os.path.abspath(env["environment"]))
    if image.size[0] == 0 or image.size[1] == 0:
        fail("%s: Blender cannot read the map" % env["environment"])
    image.colorspace_settings.name = "Linear"  # Blender 3.x's scene-linear Rec.709: radiance as stored
    world = bpy.data.worlds.new("EnvironmentWorld")
    world.use_nodes = True
    nt = world.node_tree
    background = nt.nodes.get("Background")
    coords = nt.nodes.new("ShaderNodeTexCoord")
    mapping = nt.nodes.new("ShaderNodeMapping")
    mapping.vector_type = "VECTOR"
    z_radians = math.radians(-(90.0 + env["rotation"]))
    mapping.inputs["Rotation"].default_value = (0.0, 0.0, z_radians)
    texture = nt.nodes.new("ShaderNodeTexEnvironment")
    texture.image = image
    texture.projection = "EQUIRECTANGULAR"
    texture.interpolation = "Linear"  # bilinear, as restir's sampler
    nt.links.new(coords.outputs["Generated"], mapping.inputs["Vector"])
    nt.links.new(mapping.outputs["Vector"], texture.inputs["Vector"])
    nt.links.new(texture.outputs["Color"], background.inputs["Color"])
    background.inputs["Strength"].default_value = env["intensity"]
    world.cycles_visibility.camera = env["visible"]
    world.cycles.sampling_method = "AUTOMATIC"
    bpy.context.scene.world = world
    return {
        "map": os.path.abspath(env["environment"]), "map_size": list(image.size),
        "rotation_degrees": env["rotation"], "mapping_rotation_z_degrees": -(90.0 + env["rotation"]),
        "intensity": env["intensity"], "visible": env["visible"], "world_sampling": "AUTOMATIC",
    }


def diffuse_times_one_minus_metallic():
    """Multiplies the colour of each Lambert BSDF the shared tool added by (1 - metallic) of the
    Principled BSDF it replaced (whose Metallic input is still wired as the importer left it)."""
    changed = []
    for mat in bpy.data.materials:
        if not mat.use_nodes:
            continue
        nt = mat.node_tree
        principled = [n for n in nt.nodes if n.type == "BSDF_PRINCIPLED"]
        diffuse = [n for n in nt.nodes if n.type == "BSDF_DIFFUSE"]
        if len(principled) != 1 or len(diffuse) != 1:
            continue
        metallic = principled[0].inputs["Metallic"]
        if not metallic.is_linked and metallic.default_value == 0.0:
            continue
        colour = diffuse[0].inputs["Color"]
        one_minus = nt.nodes.new("ShaderNodeMath")
        one_minus.operation = "SUBTRACT"
        one_minus.inputs[0].default_value = 1.0
        if metallic.is_linked:
            nt.links.new(metallic.links[0].from_socket, one_minus.inputs[1])
        else:
            one_minus.inputs[1].default_value = metallic.default_value
        product = nt.nodes.new("ShaderNodeVectorMath")
        product.operation = "MULTIPLY"
        if colour.is_linked:
            nt.links.new(colour.links[0].from_socket, product.inputs[0])
        else:
            product.inputs[0].default_value = colour.default_value[:3]
        nt.links.new(one_minus.outputs[0], product.inputs[1])
        nt.links.new(product.outputs[0], colour)
        changed.append(mat.name)
    return changed


def decode_srgb_textures_to_float():
    """Replaces each 8-bit sRGB image of the materials by a float copy holding the decoded linear
    values. Cycles keeps 8-bit sRGB textures as bytes and decodes after its bilinear filter
    (svm_image_texture: color_srgb_to_linear after the lookup); Vulkan's sRGB formats decode each
    texel before filtering. sRGB's curve is convex, so Cycles' order makes thin bright lines on a
    dark texture (DamagedHelmet's emission) darker, by 7 % of that emission's image mean at
    128 x 128. With float texels both filter linear values."""
    import numpy as np
    replaced = {}
    for mat in bpy.data.materials:
        if not mat.use_nodes:
            continue
        for node in mat.node_tree.nodes:
            image = getattr(node, "image", None) if node.type == "TEX_IMAGE" else None
            if image is None or image.is_float or image.colorspace_settings.name != "sRGB":
                continue
            if image.name not in replaced:
                w, h = image.size
                px = np.array(image.pixels[:], dtype=np.float32).reshape(h, w, 4)  # sRGB-encoded, 0..1
                rgb = px[:, :, :3]
                px[:, :, :3] = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
                copy = bpy.data.images.new(image.name + " (linear float)", w, h, alpha=True, float_buffer=True)
                copy.colorspace_settings.name = "Linear"
                copy.alpha_mode = image.alpha_mode
                copy.pixels[:] = px.ravel()
                copy.pack()
                replaced[image.name] = copy
            node.image = replaced[image.name]
    return sorted(replaced)


def render(env, rest):
    tool = load_reference_tool(env["reference_tool"])
    if not env["environment"]:
        fail("--environment MAP.hdr|MAP.exr is required")
    if not os.path.isfile(env["environment"]):
        fail("%s: file not found" % env["environment"])
    if not env["environment"].lower().endswith((".hdr", ".exr")):
        fail("%s: expected an .hdr or .exr map" % env["environment"])
    record = {}
    override = tool.override_materials

    def setup_world(opts):
        record.update(make_world(env))

    def override_materials(opts):
        done = override(opts)
        if opts["material_model"] in ("lambert", "lambert_ggx"):
            record["diffuse_times_one_minus_metallic"] = diffuse_times_one_minus_metallic()
        if env["float_textures"]:
            record["srgb_textures_decoded_to_float"] = decode_srgb_textures_to_float()
        return done

    tool.setup_world = setup_world
    tool.override_materials = override_materials
    sys.argv = [sys.argv[0], "--"] + rest
    opts = tool.parse_args()
    tool.main()
    with open(opts["info"]) as f:
        info = json.load(f)
    info.pop("world_rgb", None)  # the constant world was replaced
    info["environment"] = record
    with open(opts["info"], "w") as f:
        json.dump(info, f, indent=1)
    print("CYCLES_ENVIRONMENT " + json.dumps(record))


def main():
    env, rest = split_args()
    if env["stats"] is not None:
        stats(env["stats"])
    elif env["average"] is not None:
        average(env["average"])
    else:
        render(env, rest)


if __name__ == "__main__":
    try:
        main()
    except SystemExit as e:  # the shared tool's usage and argument errors
        if e.code not in (None, 0):
            fail(str(e.code).strip().splitlines()[-1] if isinstance(e.code, str) else "exit %s" % e.code)
        raise
