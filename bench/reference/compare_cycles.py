#!/usr/bin/env python3
"""flythrough against Blender Cycles on three scenes, path tracing with equal bounces.

    python3 bench/reference/compare_cycles.py [--flythrough build/app/flythrough] [--out DIR]

Scenes, each a glTF file both renderers read with its camera "shot_camera":
  helmet    DamagedHelmet (textured PBR), exported by `flythrough export` from
            scenes/examples/helmet_flyaround.json at t = 1 s, under a constant sky of radiance 1;
  city      the built-in city with its sun, exported from the default shot at t = 1 s
            (procedural materials baked to textures), under a constant sky of radiance 1;
  interior  a closed room lit only by an emissive ceiling panel (written by this script);
  lambert   the same room with every material pure Lambert in both renderers (glTF
            KHR_materials_specular 0 here, Cycles' Diffuse BSDF there): the integrators alone.
For each: both renderers at --ref-spp (the converged reference) and at each spp of --ladder,
2 threads, box pixel filter, no denoising or clamping (bench/reference/cycles_render.py sets
Cycles up). Prints per scene: the mean relative difference of the two converged images
(mean over pixels and channels of |f - c| / (c + 0.01)) and the ratio of their mean values;
and for each renderer the spp it needs to reach the RMSE that Cycles reaches at --quality-spp
(64; values clamped to [0, 1], as a display shows them), each against its own converged image
(log-log interpolation along the ladder), its render time per spp and fixed set-up time (a linear
fit of time against spp over the ladder; Cycles' set-up includes its BVH build, flythrough's
render_s excludes it), and their product: the time to that quality, equal quality rather
than equal spp. speed-up = Cycles' time / flythrough's. Needs Blender with its glTF
importer (Debian: blender, python3-numpy) and oiiotool; says what is missing and exits 2.
"""
import argparse
import base64
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def run(cmd, ok_codes=(0,)):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in ok_codes:
        sys.exit("failed (%d): %s\n%s%s" % (r.returncode, " ".join(cmd), r.stdout[-2000:], r.stderr[-2000:]))
    return r.stdout + r.stderr


def interior_gltf(path, lambert=False):
    """A 6 x 3 x 6 m room (white walls, inward normals), two boxes, a 1.2 m emissive panel."""
    pos, nrm, idx, prims = [], [], [], []

    def quad(c, e1, e2, n, material):
        base = len(pos)
        for p in (c, [c[i] + e1[i] for i in range(3)], [c[i] + e1[i] + e2[i] for i in range(3)], [c[i] + e2[i] for i in range(3)]):
            pos.append(p)
            nrm.append(n)
        first = len(idx)
        idx.extend([base, base + 1, base + 2, base, base + 2, base + 3])
        prims.append((first, material))

    def box(lo, hi, material, inward):
        (x0, y0, z0), (x1, y1, z1) = lo, hi
        s = -1 if inward else 1
        faces = [([x0, y0, z1], [x1 - x0, 0, 0], [0, y1 - y0, 0], [0, 0, 1]), ([x1, y0, z0], [x0 - x1, 0, 0], [0, y1 - y0, 0], [0, 0, -1]),
                 ([x1, y0, z1], [0, 0, z0 - z1], [0, y1 - y0, 0], [1, 0, 0]), ([x0, y0, z0], [0, 0, z1 - z0], [0, y1 - y0, 0], [-1, 0, 0]),
                 ([x0, y1, z1], [x1 - x0, 0, 0], [0, 0, z0 - z1], [0, 1, 0]), ([x0, y0, z0], [x1 - x0, 0, 0], [0, 0, z1 - z0], [0, -1, 0])]
        for c, e1, e2, n in faces:
            if inward:  # swap the winding and flip the normal
                quad(c, e2, e1, [s * v for v in n], material)
            else:
                quad(c, e1, e2, n, material)

    box([-3, 0, -3], [3, 3, 3], 0, True)
    box([-1.8, 0, -1.2], [-0.6, 1.4, 0.0], 1, False)
    box([0.5, 0, 0.2], [1.5, 0.8, 1.2], 2, False)
    quad([-0.6, 2.98, -0.6], [1.2, 0, 0], [0, 0, 1.2], [0, -1, 0], 3)  # counter-clockwise seen from below: faces down
    blob = b"".join(struct.pack("<3f", *p) for p in pos) + b"".join(struct.pack("<3f", *n) for n in nrm)
    ioff = len(blob)
    blob += b"".join(struct.pack("<I", i) for i in idx)
    n = len(pos)
    mins = [min(p[i] for p in pos) for i in range(3)]
    maxs = [max(p[i] for p in pos) for i in range(3)]
    accessors = [{"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": mins, "max": maxs},
                 {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"}]
    primitives = []
    for k, (first, material) in enumerate(prims):
        accessors.append({"bufferView": 2, "byteOffset": 4 * first, "componentType": 5125, "count": 6, "type": "SCALAR"})
        primitives.append({"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": len(accessors) - 1, "material": material})

    def mat(name, rgb, emissive=None):
        # Double-sided: Cycles renders both sides of every face whatever glTF says (the panel's
        # back lights the ceiling above it in both renderers).
        m = {"name": name, "doubleSided": True, "pbrMetallicRoughness": {"baseColorFactor": rgb + [1], "metallicFactor": 0, "roughnessFactor": 1}}
        m["extensions"] = {"KHR_materials_specular": {"specularFactor": 0.0}} if lambert else {}
        if emissive:
            m["emissiveFactor"] = [1, 1, 1]
            m["extensions"]["KHR_materials_emissive_strength"] = {"emissiveStrength": emissive}
        return m

    doc = {"asset": {"version": "2.0", "generator": "flythrough bench/reference"},
           "extensionsUsed": ["KHR_materials_emissive_strength"] + (["KHR_materials_specular"] if lambert else []),
           "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
           "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 12 * n}, {"buffer": 0, "byteOffset": 12 * n, "byteLength": 12 * n},
                           {"buffer": 0, "byteOffset": ioff, "byteLength": 4 * len(idx)}],
           "accessors": accessors,
           "materials": [mat("walls", [0.8, 0.8, 0.8]), mat("red box", [0.7, 0.15, 0.1]), mat("blue box", [0.1, 0.2, 0.7]),
                         mat("panel", [0, 0, 0], emissive=20.0)],
           "meshes": [{"name": "room", "primitives": primitives}],
           "cameras": [{"name": "shot_camera", "type": "perspective", "perspective": {"yfov": 1.0, "aspectRatio": 16 / 9, "znear": 0.01}}],
           "nodes": [{"name": "room", "mesh": 0},
                     {"name": "shot_camera", "camera": 0, "translation": [2.4, 1.6, 2.6], "rotation": [-0.0858, 0.3768, 0.0349, 0.9215]}],
           "scenes": [{"nodes": [0, 1]}], "scene": 0}
    with open(path, "w") as f:
        json.dump(doc, f)


def flythrough_render(exe, scene_file, out_dir, size, spp, sky, threads):
    shot = {"scene": {"gltf": os.path.abspath(scene_file), "use_camera": "shot_camera",
                      "sky": {"type": "constant", "color": [sky, sky, sky]}},
            "camera": {"timing": {"duration": 1}},
            "output": {"dir": os.path.abspath(out_dir), "fps": 1, "resolution": list(size), "spp": spp,
                       "integrator": "path", "max_bounces": 8}}
    shot_file = out_dir + ".json"
    with open(shot_file, "w") as f:
        json.dump(shot, f)
    run([exe, "render", shot_file, "--quiet", "--no-contact-sheet", "--overwrite", "--threads", str(threads)])
    manifest = json.load(open(os.path.join(out_dir, "manifest.json")))
    return os.path.join(out_dir, "frame.0000.exr"), manifest["frames"][0]["render_s"]


def cycles_render(blender, scene_file, out_file, size, spp, sky, threads, lambert):
    log = run([blender, "-b", "--factory-startup", "-noaudio", "--python", os.path.join(HERE, "cycles_render.py"), "--",
               os.path.abspath(scene_file), os.path.abspath(out_file), str(size[0]), str(size[1]), str(spp), "8", str(sky), str(threads)]
              + (["lambert"] if lambert else []))
    m = re.search(r"CYCLES_RENDER_S ([0-9.]+)", log)
    if not m:
        sys.exit("no render time from Blender:\n" + log[-3000:])
    return out_file, float(m.group(1))


def oiio(*args):
    return run(["oiiotool"] + list(args), ok_codes=(0, 1, 2))  # --diff exits 1 or 2 when images differ


def mean_of(img):
    m = re.search(r"Stats Avg: ([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+)", oiio(img, "--ch", "R,G,B", "--printstats"))
    return sum(float(v) for v in m.groups()) / 3.0


def rmse(a, b):
    """RMSE of RGB clamped to [0, 1]: the error a display shows, not dominated by rare fireflies."""
    out = oiio(a, "--ch", "R,G,B", "--clamp:min=0:max=1", b, "--ch", "R,G,B", "--clamp:min=0:max=1", "--diff")
    return float(re.search(r"RMS error = ([-0-9.e]+)", out).group(1))


def linear_fit(xs, ys):
    """Least-squares y = a + b x."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0
    return my - b * mx, b


def mean_relative_difference(a, ref):
    out = oiio(a, "--ch", "R,G,B", ref, "--ch", "R,G,B", "--absdiff", ref, "--ch", "R,G,B", "--addc", "0.01", "--div", "--printstats")
    m = re.search(r"Stats Avg: ([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+)", out)
    return sum(float(v) for v in m.groups()) / 3.0


def spp_to_quality(points, target):
    """points: [(spp, rmse)] by increasing spp; the spp at rmse = target, interpolated log-log
    (the first crossing), nan when the ladder does not get there."""
    for (n0, e0), (n1, e1) in zip(points, points[1:]):
        if e1 <= target <= e0 and e0 > e1 > 0:
            f = (math.log(e0) - math.log(target)) / (math.log(e0) - math.log(e1))
            return math.exp(math.log(n0) + f * (math.log(n1) - math.log(n0)))
    if points and points[0][1] <= target:
        return points[0][0]
    return float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--flythrough", default=os.path.join(ROOT, "build", "app", "flythrough"))
    ap.add_argument("--blender", default="blender")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "reference_cycles"))
    ap.add_argument("--size", default="160x90")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--ref-spp", type=int, default=1024)
    ap.add_argument("--ladder", default="4,16,64,256")
    ap.add_argument("--quality-spp", type=int, default=64, help="equal quality: the RMSE of Cycles at this spp (on the ladder)")
    ap.add_argument("--scenes", default="helmet,city,interior,lambert")
    a = ap.parse_args()
    missing = [t for t in (a.blender, "oiiotool") if not shutil.which(t)]
    if not os.access(a.flythrough, os.X_OK):
        missing.append(a.flythrough)
    if missing:
        print("compare_cycles: missing " + ", ".join(missing) + " (Debian: apt-get install blender python3-numpy openimageio-tools; build flythrough first)")
        sys.exit(2)
    size = tuple(int(v) for v in a.size.split("x"))
    ladder = [int(v) for v in a.ladder.split(",")]
    if a.quality_spp not in ladder:
        sys.exit("compare_cycles: --quality-spp %d is not on the ladder %s" % (a.quality_spp, ladder))
    os.makedirs(a.out, exist_ok=True)
    scenes = {}
    wanted = a.scenes.split(",")
    if "helmet" in wanted:
        p = os.path.join(a.out, "helmet.glb")
        run([a.flythrough, "export", os.path.join(ROOT, "scenes", "examples", "helmet_flyaround.json"), "--time", "1", "--out", p])
        scenes["helmet"] = (p, 1.0, False)
    if "city" in wanted:
        p = os.path.join(a.out, "city.glb")
        run([a.flythrough, "export", "--time", "1", "--out", p])
        scenes["city"] = (p, 1.0, False)
    if "interior" in wanted:
        p = os.path.join(a.out, "interior.gltf")
        interior_gltf(p)
        scenes["interior"] = (p, 0.0, False)
    if "lambert" in wanted:
        p = os.path.join(a.out, "interior_lambert.gltf")
        interior_gltf(p, lambert=True)
        scenes["lambert"] = (p, 0.0, True)
    print("%-9s %9s %9s %8s | %-30s | %-30s | %s" % ("scene", "mean rel", "mean f/c", "rmse", "flythrough: spp, s/spp, s, setup",
                                                       "Cycles: spp, s/spp, s, setup", "speed-up"))
    for name, (scene_file, sky, lambert) in scenes.items():
        base = os.path.join(a.out, name)
        f_ref, _ = flythrough_render(a.flythrough, scene_file, base + "_fly_ref", size, a.ref_spp, sky, a.threads)
        c_ref, _ = cycles_render(a.blender, scene_file, base + "_cyc_ref.exr", size, a.ref_spp, sky, a.threads, lambert)
        rows = []
        for render, ref, tag in ((lambda spp: flythrough_render(a.flythrough, scene_file, base + "_fly_%d" % spp, size, spp, sky, a.threads), f_ref, "fly"),
                                 (lambda spp: cycles_render(a.blender, scene_file, base + "_cyc_%d.exr" % spp, size, spp, sky, a.threads, lambert), c_ref, "cyc")):
            pts = []
            for spp in ladder:
                img, t = render(spp)
                pts.append((spp, t, rmse(img, ref)))
            rows.append(pts)
        # Equal quality: the RMSE Cycles reaches at --quality-spp.
        target = next(p[2] for p in rows[1] if p[0] == a.quality_spp)
        results = []
        for pts in rows:
            setup, per_spp = linear_fit([p[0] for p in pts], [p[1] for p in pts])
            need = spp_to_quality([(p[0], p[2]) for p in pts], target)
            results.append((need, per_spp, need * per_spp, setup, pts))
        (fn, fb, ft, fa, fpts), (cn, cb, ct, ca, cpts) = results
        print("%-9s %8.1f%% %9.3f %8.4f | %5.0f, %.2e, %6.3f, %5.2f | %5.0f, %.2e, %6.3f, %5.2f | %.2fx" % (
            name, 100 * mean_relative_difference(f_ref, c_ref), mean_of(f_ref) / mean_of(c_ref), target,
            fn, fb, ft, fa, cn, cb, ct, ca, ct / ft if ft > 0 else float("nan")), flush=True)
        for tag, pts in (("flythrough", fpts), ("Cycles", cpts)):
            print("          %-10s %s" % (tag, "  ".join("%d spp: %.3f s, rmse %.4f" % p for p in pts)), flush=True)


if __name__ == "__main__":
    main()
