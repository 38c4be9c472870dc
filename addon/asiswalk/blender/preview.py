"""A headless preview render of a scan: Workbench, a camera framing the points.

Workbench draws neither loose vertices nor, with their colours, Geometry Nodes
point clouds (5.0 loses the active colour attribute on evaluated geometry), so
the preview draws its own temporary mesh: a small octahedron per point (all of
them up to ``max_points``, else an even subsample) with a point colour
attribute, which Workbench shows in both Blender 3.4 and 5.x.
"""
import bpy
import numpy as np
from mathutils import Matrix, Vector

from .compat import WORKBENCH_ENGINE

PREVIEW_NAME = "asiswalk preview points"

# Height ramp for scans without colours: blue (low) - green - yellow - red (high).
_RAMP = np.array([[0.13, 0.30, 0.80], [0.10, 0.70, 0.55], [0.55, 0.82, 0.20],
                  [0.98, 0.80, 0.15], [0.90, 0.25, 0.15]], dtype=np.float32)

_OCTAHEDRON = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]],
                       dtype=np.float32)
_OCTAHEDRON_FACES = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
                              [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]], dtype=np.int32)


def height_colors(positions):
    """(N,3) float32 sRGB in [0,1] from a ramp over the points' height range."""
    z = positions[:, 2].astype(np.float64)
    low, high = float(z.min()), float(z.max())
    t = (z - low) / (high - low) if high > low else np.zeros_like(z)
    stops = np.linspace(0.0, 1.0, len(_RAMP))
    return np.stack([np.interp(t, stops, _RAMP[:, c]) for c in range(3)], axis=1).astype(np.float32)


def subsample(n, max_points):
    """Indices of an even, deterministic subsample of at most ``max_points`` of ``n``."""
    if n <= max_points:
        return np.arange(n)
    return np.linspace(0, n - 1, max_points).astype(np.int64)


def cutaway(positions, height, cell=0.5):
    """Indices of the points less than ``height`` metres above the lowest point of their
    ``cell`` x ``cell`` m column: floors, ramps and stairs with low wall stubs, so a
    building's walk surfaces are not hidden behind its walls."""
    ij = np.floor(positions[:, :2] / cell).astype(np.int64)
    ij -= ij.min(axis=0)
    key = ij[:, 0] * (int(ij[:, 1].max()) + 1) + ij[:, 1]
    _, column = np.unique(key, return_inverse=True)
    floor = np.full(column.max() + 1, np.inf)
    np.minimum.at(floor, column, positions[:, 2])
    return np.nonzero(positions[:, 2] - floor[column] < height)[0]


def octahedra_mesh(name, centres, colors_srgb, radius):
    """A mesh with an octahedron of ``radius`` metres around each of ``centres`` (M,3)
    coloured by ``colors_srgb`` (M,3) floats in [0,1] (point attribute ``preview_color``)."""
    m = len(centres)
    verts = (centres[:, None, :].astype(np.float32) + _OCTAHEDRON[None] * np.float32(radius))
    faces = (_OCTAHEDRON_FACES[None] + (6 * np.arange(m, dtype=np.int32))[:, None, None])
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(6 * m)
    mesh.vertices.foreach_set("co", verts.reshape(-1))
    mesh.loops.add(24 * m)
    mesh.loops.foreach_set("vertex_index", faces.reshape(-1))
    mesh.polygons.add(8 * m)
    mesh.polygons.foreach_set("loop_start", np.arange(0, 24 * m, 3, dtype=np.int32))
    try:  # 3.x needs loop_total; 4.0+ derives it (read-only)
        mesh.polygons.foreach_set("loop_total", np.full(8 * m, 3, dtype=np.int32))
    except (AttributeError, TypeError):
        pass
    mesh.update(calc_edges=True)
    color = mesh.attributes.new("preview_color", "BYTE_COLOR", "POINT")
    rgba = np.ones((6 * m, 4), dtype=np.float32)
    rgba[:, :3] = np.repeat(colors_srgb, 6, axis=0)
    color.data.foreach_set("color_srgb", rgba.reshape(-1))
    mesh.color_attributes.active_color = mesh.color_attributes["preview_color"]
    mesh.color_attributes.render_color_index = mesh.color_attributes.active_color_index
    return mesh


def frame_camera(scene, points, resolution, view_direction=(-0.45, -0.8, 1.6), margin=1.06):
    """An orthographic camera looking along -``view_direction`` that frames every
    point of ``points`` (world, (N,3)); returns the camera object (scene.camera)."""
    forward = -Vector(view_direction).normalized()  # the camera looks along -Z
    rotation = forward.to_track_quat("-Z", "Y").to_matrix()
    basis = np.array(rotation, dtype=np.float64)      # columns: camera x, y, z in world
    pts = np.asarray(points, dtype=np.float64)
    local = pts @ basis                                # coordinates in the camera frame
    low, high = local.min(axis=0), local.max(axis=0)
    centre_local = (low + high) / 2.0
    width, height = high[0] - low[0], high[1] - low[1]
    aspect = resolution[0] / resolution[1]
    scale = max(width, height * aspect, 1e-3) * margin
    depth = high[2] - low[2]
    eye_local = np.array([centre_local[0], centre_local[1], high[2] + depth + 1.0])
    eye = basis @ eye_local
    data = bpy.data.cameras.new("asiswalk preview camera")
    data.type = "ORTHO"
    data.ortho_scale = float(scale)
    data.clip_start = 0.01
    data.clip_end = float(2 * depth + 10.0)
    cam = bpy.data.objects.new("asiswalk preview camera", data)
    cam.matrix_world = Matrix.Translation(Vector(eye)) @ rotation.to_4x4()
    scene.collection.objects.link(cam)
    scene.camera = cam
    return cam


def render_preview(scene, scan_object, filepath, resolution=(960, 540), max_points=400_000,
                   point_radius=None, cutaway_height=None):
    """Renders ``scan_object``'s points to the PNG ``filepath`` with Workbench: coloured
    by the scan's ``color`` attribute when it has one, else by height; with
    ``cutaway_height`` (metres) only the points that low above the local floor (see
    ``cutaway``; the camera still frames the whole scan). Adds a camera
    (kept, as scene.camera) and a world colour; the temporary points mesh is removed.
    Returns the camera object."""
    mesh = scan_object.data
    n = len(mesh.vertices)
    if n == 0:
        raise ValueError("the scan object %r has no points to render" % scan_object.name)
    positions = np.empty(n * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", positions)
    positions = positions.reshape(n, 3)
    pick = subsample(n, max_points)
    matrix = np.array(scan_object.matrix_world, dtype=np.float64)
    world = positions[pick] @ matrix[:3, :3].T.astype(np.float32) + matrix[:3, 3].astype(np.float32)
    color = mesh.attributes.get("color")
    if color is not None and color.data_type in ("BYTE_COLOR", "FLOAT_COLOR"):
        rgba = np.empty(n * 4, dtype=np.float32)
        color.data.foreach_get("color_srgb", rgba)
        colors = rgba.reshape(n, 4)[pick, :3]
    else:
        colors = None

    cam = frame_camera(scene, world, resolution)
    if cutaway_height is not None:
        keep = cutaway(world, cutaway_height)
        world = world[keep]
        colors = None if colors is None else colors[keep]
    if colors is None:
        colors = height_colors(world)     # over the height range of what is drawn
    if point_radius is None:
        # about two pixels across, so sparse or large scenes still show every point
        point_radius = cam.data.ortho_scale / resolution[0]
    preview_mesh = octahedra_mesh(PREVIEW_NAME, world, colors, point_radius)
    preview = bpy.data.objects.new(PREVIEW_NAME, preview_mesh)
    scene.collection.objects.link(preview)
    hidden = scan_object.hide_render
    scan_object.hide_render = True
    try:
        if scene.world is None:
            scene.world = bpy.data.worlds.new("asiswalk preview world")
        scene.world.color = (0.045, 0.05, 0.06)
        render = scene.render
        render.engine = WORKBENCH_ENGINE
        render.resolution_x, render.resolution_y = resolution
        render.resolution_percentage = 100
        render.film_transparent = False
        render.image_settings.file_format = "PNG"
        render.filepath = filepath
        shading = scene.display.shading
        scene.display.render_aa = "FXAA"  # one sample: software GL (llvmpipe) is slow
        shading.light = "FLAT"
        shading.color_type = "VERTEX"   # "Attribute" in the UI: the active colour attribute
        bpy.ops.render.render(write_still=True, scene=scene.name)
    finally:
        scan_object.hide_render = hidden
        bpy.data.objects.remove(preview)
        bpy.data.meshes.remove(preview_mesh)
    return cam

