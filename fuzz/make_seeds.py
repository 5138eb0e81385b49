#!/usr/bin/env python3
"""Writes the fuzz seeds that tests/data does not have yet (tests/data/hostile/): a GLB with a BIN chunk and
an image in a bufferView, a glTF with a sparse accessor, lights and a camera, a camera path, and
OpenEXR files in each compression restir reads (NONE, ZIPS, ZIP). gradient_8x8.{png,jpg} come
from stb_image_write (see the README's "Fuzzing" section). Run from anywhere."""
import base64
import json
import os
import struct
import zlib

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "hostile")


def quad_bin():
    positions = [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0]
    uvs = [0, 1, 1, 1, 1, 0, 0, 0]
    return (struct.pack("<12f", *positions) + struct.pack("<8f", *uvs) + struct.pack("<6H", 0, 1, 2, 0, 2, 3))


def quad_doc(buffer):
    return {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1]}}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                        {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                        {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
        "buffers": [buffer],
    }


def glb(doc, binary):
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * ((4 - len(js) % 4) % 4)
    binary += b"\0" * ((4 - len(binary) % 4) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def write(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def textured_glb():
    with open(os.path.join(HERE, "gradient_8x8.png"), "rb") as f:
        png = f.read()
    binary = quad_bin()
    binary += b"\0" * ((4 - len(binary) % 4) % 4)
    doc = quad_doc({"byteLength": len(binary) + len(png)})
    doc["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(png)})
    doc["images"] = [{"bufferView": 3, "mimeType": "image/png"}]
    doc["textures"] = [{"source": 0, "sampler": 0}]
    doc["samplers"] = [{"magFilter": 9728, "minFilter": 9987, "wrapS": 33071, "wrapT": 10497}]
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
    doc["materials"][0]["emissiveTexture"] = {"index": 0}
    doc["materials"][0]["emissiveFactor"] = [1, 1, 1]
    return glb(doc, binary + png)


def sparse_lights_camera():
    raw = quad_bin() + struct.pack("<I", 1) + struct.pack("<3f", 0.5, 0.5, 0.25)
    doc = quad_doc({"byteLength": len(raw),
                    "uri": "data:application/octet-stream;base64," + base64.b64encode(raw).decode()})
    doc["bufferViews"] += [{"buffer": 0, "byteOffset": 92, "byteLength": 4},
                           {"buffer": 0, "byteOffset": 96, "byteLength": 12}]
    doc["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": 3, "componentType": 5125},
                                     "values": {"bufferView": 4}}
    doc["extensionsUsed"] = ["KHR_lights_punctual", "KHR_materials_emissive_strength"]
    doc["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "spot", "intensity": 20, "color": [1, 0.9, 0.8], "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
        {"type": "directional", "intensity": 2}]}}
    doc["materials"][0]["emissiveFactor"] = [1, 0.5, 0.25]
    doc["materials"][0]["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}
    doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.01, "zfar": 100}}]
    doc["nodes"] += [{"camera": 0, "translation": [0, 0, 3]},
                     {"extensions": {"KHR_lights_punctual": {"light": 0}}, "rotation": [0, 0, 0, 1]},
                     {"extensions": {"KHR_lights_punctual": {"light": 1}}, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 2, 0, 1]}]
    doc["scenes"][0]["nodes"] = [0, 1, 2, 3]
    return json.dumps(doc, indent=1)


def exr(compression, channels, width, height, lines_per_chunk):
    """channels: list of (name, pixel type 1 HALF / 2 FLOAT); pixel value 0.25 (x + y) + channel."""
    def attribute(name, kind, value):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value
    chlist = b"".join(n.encode() + b"\0" + struct.pack("<iBBBBii", t, 0, 0, 0, 0, 1, 1) for n, t in channels) + b"\0"
    box = struct.pack("<4i", 0, 0, width - 1, height - 1)
    header = struct.pack("<II", 20000630, 2)
    header += attribute("channels", "chlist", chlist) + attribute("compression", "compression", bytes([compression]))
    header += attribute("dataWindow", "box2i", box) + attribute("displayWindow", "box2i", box)
    header += attribute("lineOrder", "lineOrder", b"\0") + attribute("pixelAspectRatio", "float", struct.pack("<f", 1))
    header += attribute("screenWindowCenter", "v2f", struct.pack("<2f", 0, 0))
    header += attribute("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0"
    chunks = []
    for y0 in range(0, height, lines_per_chunk):
        raw = b""
        for y in range(y0, min(height, y0 + lines_per_chunk)):
            for c, (_, t) in enumerate(channels):
                values = [0.25 * (x + y) + c for x in range(width)]
                raw += struct.pack("<%de" % width, *values) if t == 1 else struct.pack("<%df" % width, *values)
        data = raw
        if compression in (2, 3):
            interleaved = raw[0::2] + raw[1::2]
            predicted = bytes([interleaved[0]]) + bytes(
                (interleaved[i] - interleaved[i - 1] + 128) & 0xFF for i in range(1, len(interleaved)))
            packed = zlib.compress(predicted)
            if len(packed) < len(raw):
                data = packed
        chunks.append(struct.pack("<ii", y0, len(data)) + data)
    table_end = len(header) + 8 * len(chunks)
    offsets, position = [], table_end
    for chunk in chunks:
        offsets.append(position)
        position += len(chunk)
    return header + b"".join(struct.pack("<Q", o) for o in offsets) + b"".join(chunks)


def main():
    write("textured.glb", textured_glb())
    write("sparse_lights_camera.gltf", sparse_lights_camera())
    write("orbit_path.json", json.dumps({"keyframes": [
        {"frame": 0, "position": [0, 1, 5], "target": [0, 0, 0]},
        {"frame": 30, "position": [5, 1, 0], "target": [0, 0, 0], "up": [0, 1, 0], "yfov_degrees": 50}]}))
    write("rgb_none_4x3.exr", exr(0, [("B", 2), ("G", 2), ("R", 2)], 4, 3, 1))
    write("y_half_zips_5x4.exr", exr(2, [("Y", 1)], 5, 4, 1))
    write("abgr_zip_16x17.exr", exr(3, [("A", 2), ("B", 2), ("G", 1), ("R", 1)], 16, 17, 16))


if __name__ == "__main__":
    main()
