# Runs inside Blender (bench/reference/compare_cycles.py calls it):
#   blender -b --factory-startup -noaudio --python cycles_render.py -- \
#       SCENE.glb OUT.exr WIDTH HEIGHT SPP BOUNCES SKY THREADS [lambert]
# Imports the glTF file (its camera "shot_camera"; lights in glTF's own units, the importer's
# COMPAT lighting mode), renders it with Cycles on the CPU at exactly SPP samples per pixel (no
# adaptive sampling, no denoising, no clamping, box pixel filter 1 px wide, caustics on),
# under a constant background of radiance SKY, and writes linear float RGBA to OUT.exr.
# With "lambert", every Principled BSDF the importer made becomes a Diffuse BSDF (Lambert, its
# base colour) plus its emission: the model flythrough draws for specularFactor 0.
# Prints "CYCLES_RENDER_S <seconds>": the time of the render call alone (Cycles builds its BVH
# inside it).
import json
import struct
import sys
import time

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
glb, out = args[0], args[1]
width, height, spp, bounces = (int(a) for a in args[2:6])
sky, threads = float(args[6]), int(args[7])
lambert = len(args) > 8 and args[8] == "lambert"


def gltf_json(path):
    data = open(path, "rb").read()
    if data[:4] == b"glTF":
        length = struct.unpack("<I", data[12:16])[0]
        return json.loads(data[20:20 + length])
    return json.loads(data)


# Debian 12's Blender 3.4 glTF importer still uses numpy's bool alias, removed in the numpy
# Debian ships (1.24): restore it before importing.
try:
    import numpy
except ImportError:  # Blender's Python found another python3 first on PATH (e.g. pyenv): Debian's packages
    sys.path.append("/usr/lib/python3/dist-packages")
    import numpy
if not hasattr(numpy, "bool"):
    numpy.bool = bool

bpy.ops.wm.read_factory_settings(use_empty=True)
# COMPAT: a directional light's lux become the sun's W/m^2 and a point light's candela its
# W/sr (x 4 pi as power): glTF's photometric values read as radiometric ones, as flythrough does.
bpy.ops.import_scene.gltf(filepath=glb, convert_lighting_mode="COMPAT")
scene = bpy.context.scene

doc = gltf_json(glb)
cam_node = next(n for n in doc["nodes"] if "camera" in n)
yfov = doc["cameras"][cam_node["camera"]]["perspective"]["yfov"]
cams = [o for o in scene.objects if o.type == "CAMERA"]
if not cams:
    sys.exit("no camera in " + glb)
cam = next((o for o in cams if o.name.startswith(cam_node.get("name", ""))), cams[0])
scene.camera = cam
cam.data.sensor_fit = "VERTICAL"
cam.data.angle_y = yfov
cam.data.clip_start = 1e-3
cam.data.clip_end = 1e6
for o in scene.objects:
    if o.type == "LIGHT" and o.data.type == "SUN":
        o.data.angle = 0.0  # glTF directional lights are delta lights

world = bpy.data.worlds.new("constant")
world.use_nodes = True
bg = world.node_tree.nodes["Background"]
bg.inputs["Color"].default_value = (sky, sky, sky, 1.0)
bg.inputs["Strength"].default_value = 1.0
scene.world = world

c = scene.cycles
scene.render.engine = "CYCLES"
c.device = "CPU"
c.samples = spp
c.use_adaptive_sampling = False
c.use_denoising = False
c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = bounces
c.transparent_max_bounces = 32
c.volume_bounces = 0
c.caustics_reflective = c.caustics_refractive = True
c.blur_glossy = 0.0
c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
c.pixel_filter_type = "BOX"
c.filter_width = 1.0
c.seed = 0
scene.render.resolution_x, scene.render.resolution_y = width, height
scene.render.resolution_percentage = 100
scene.render.threads_mode = "FIXED"
scene.render.threads = threads
scene.render.film_transparent = False
scene.view_settings.view_transform = "Standard"
scene.view_settings.look = "None"
scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_depth = "32"
scene.render.image_settings.exr_codec = "ZIP"
scene.render.filepath = out

def make_lambert(material):
    nt = material.node_tree
    out = next(x for x in nt.nodes if x.type == "OUTPUT_MATERIAL")
    for n in [x for x in nt.nodes if x.type == "BSDF_PRINCIPLED"]:
        d = nt.nodes.new("ShaderNodeBsdfDiffuse")
        d.inputs["Roughness"].default_value = 0.0
        base = n.inputs["Base Color"]
        if base.is_linked:
            nt.links.new(base.links[0].from_socket, d.inputs["Color"])
        else:
            d.inputs["Color"].default_value = base.default_value
        shader = d.outputs[0]
        strength = n.inputs["Emission Strength"].default_value
        if strength > 0.0 and max(n.inputs["Emission"].default_value[:3]) > 0.0:
            e = nt.nodes.new("ShaderNodeEmission")
            e.inputs["Color"].default_value = n.inputs["Emission"].default_value
            e.inputs["Strength"].default_value = strength
            add = nt.nodes.new("ShaderNodeAddShader")
            nt.links.new(shader, add.inputs[0])
            nt.links.new(e.outputs[0], add.inputs[1])
            shader = add.outputs[0]
        nt.links.new(shader, out.inputs["Surface"])


if lambert:
    for m in bpy.data.materials:
        if m.node_tree:
            make_lambert(m)

t0 = time.time()
bpy.ops.render.render(write_still=True)
print("CYCLES_RENDER_S %.4f" % (time.time() - t0), flush=True)
