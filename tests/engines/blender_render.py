"""Render jobs in Blender with an exported hatchgen material (EEVEE): the engine side of the Blender tests.

    blender -b --factory-startup --python blender_render.py -- JOBS.json

JOBS.json: {"jobs": [{"script": exported <name>_material.py, "out": PNG, "mesh": "sphere" | OBJ path,
"size": px, "camera": {"theta", "phi", "r", "fov"} (hatchrender's Y-up orbit) or {"ortho_distance"}
(mesh "plane": an orthographic view straight down at that distance), "light": [x, y, z]
(direction towards a sun), "sun_strength": float, "shadows": bool, "samples"/"filter_size" (default 1 / 0: no anti-aliasing), "material": build_material keywords}]}.
Each job starts from an empty factory scene with a black world, so only the sun lights the mesh.
"""
import json
import math
import runpy
import sys

import bpy
from mathutils import Vector


def y_up(v):
    """hatchrender's Y-up coordinates -> Blender's Z-up (a +90 degree turn about X, as the OBJ importer)."""
    return Vector((v[0], -v[2], v[1]))


def orbit(theta, phi, r):
    return y_up((r * math.sin(theta) * math.cos(phi), r * math.cos(theta), r * math.sin(theta) * math.sin(phi)))


def add_mesh(source):
    if source == "sphere":
        bpy.ops.mesh.primitive_uv_sphere_add(segments=64, ring_count=32, radius=1.0)
    elif source == "plane":   # 2 x 2 in the XY plane facing +Z, uv (0, 0) at (-1, -1)
        bpy.ops.mesh.primitive_plane_add(size=2.0)
    else:
        bpy.ops.wm.obj_import(filepath=source)
    obj = bpy.context.selected_objects[0]
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.shade_smooth()
    return obj


def set_up_scene(job):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "BLENDER_EEVEE"
    scene.render.resolution_x = scene.render.resolution_y = job["size"]
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = True
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGBA"
    scene.eevee.taa_render_samples = job.get("samples", 1)
    scene.render.filter_size = job.get("filter_size", 0.0)   # 0: no film blur, one sample per pixel
    scene.eevee.use_soft_shadows = False
    world = bpy.data.worlds.new("black")
    world.color = (0.0, 0.0, 0.0)
    scene.world = world
    return scene


def add_camera(scene, cam):
    data = bpy.data.cameras.new("camera")
    if "ortho_distance" in cam:   # looking down at the plane: its 2 x 2 fills the frame, View Distance fixed
        data.type = "ORTHO"
        data.ortho_scale = 2.0
        data.clip_start, data.clip_end = 0.01, 2.0 * cam["ortho_distance"]
        obj = bpy.data.objects.new("camera", data)
        obj.location = (0.0, 0.0, cam["ortho_distance"])
        scene.collection.objects.link(obj)
        scene.camera = obj
        return
    data.sensor_fit = "VERTICAL"
    data.angle_y = math.radians(cam["fov"])
    data.clip_start, data.clip_end = max(cam["r"] - 1.5, cam["r"] * 1e-3), cam["r"] + 1.5
    obj = bpy.data.objects.new("camera", data)
    obj.location = orbit(cam["theta"], cam["phi"], cam["r"])
    obj.rotation_euler = (-obj.location).to_track_quat("-Z", "Y").to_euler()
    scene.collection.objects.link(obj)
    scene.camera = obj


def add_sun(scene, direction, strength, shadows):
    data = bpy.data.lights.new("sun", type="SUN")
    data.energy = strength
    data.use_shadow = shadows
    obj = bpy.data.objects.new("sun", data)
    obj.rotation_euler = y_up(direction).normalized().to_track_quat("Z", "Y").to_euler()   # emits along -Z
    scene.collection.objects.link(obj)


def render(job):
    scene = set_up_scene(job)
    exported = runpy.run_path(job["script"], run_name="hatchgen_material")
    exported["setup_render"](scene)
    obj = add_mesh(job["mesh"])
    obj.data.materials.clear()
    obj.data.materials.append(exported["build_material"](**job.get("material", {})))
    add_camera(scene, job["camera"])
    add_sun(scene, job["light"], job.get("sun_strength", 1.0), job.get("shadows", True))
    scene.render.filepath = job["out"]
    bpy.ops.render.render(write_still=True)


def main():
    jobs = json.load(open(sys.argv[sys.argv.index("--") + 1]))["jobs"]
    for job in jobs:
        render(job)
        print(f"hatchgen-test: rendered {job['out']}", flush=True)


main()
