"""A read scan (``asiswalk.core`` PointCloud) as a Blender object, in bulk.

The object holds a vertex-only mesh in the cloud's local frame (metres, Z up):
the object sits at the world origin and its custom property ``asiswalk_origin``
(three doubles, metres) is the offset that was subtracted from the file's
coordinates, so a point's georeferenced position is

    georeferenced = object.matrix_world @ vertex.co + object["asiswalk_origin"]

(``vertex.co`` alone when the object was not moved). Point attributes:
``scan_normal`` (FLOAT_VECTOR; Blender's own ``normal`` name is reserved),
``intensity`` (FLOAT), ``color`` (FLOAT_COLOR, scene linear as Blender wants; its
``color_srgb`` gives the file's 8-bit sRGB values back exactly: x 255, rounded),
``classification`` (INT), each present only when the scan has it. FLOAT_COLOR
rather than BYTE_COLOR: writing bytes goes through a per-element conversion in
Blender that costs more than the whole rest of a 10 M-point import.

A vertex-only mesh shows nothing in Object Mode, so ``add_point_display`` puts
a Geometry Nodes "Mesh to Points" modifier on it (spheres in the viewport and
in Cycles/EEVEE); the mesh data itself stays vertex-only.
"""
import bpy
import numpy as np

from .compat import new_geometry_node_group

ORIGIN_PROPERTY = "asiswalk_origin"
UNITS_PROPERTY = "asiswalk_units"
SOURCES_PROPERTY = "asiswalk_sources"
DROPPED_PROPERTY = "asiswalk_dropped_nonfinite"
NORMAL_ATTRIBUTE = "scan_normal"
COLOR_ATTRIBUTE = "color"
POINTS_MODIFIER = "asiswalk points"

# sRGB byte -> scene-linear float (IEC 61966-2-1), the conversion Blender inverts exactly.
_srgb = np.arange(256, dtype=np.float64) / 255.0
_SRGB_TO_LINEAR = np.where(_srgb <= 0.04045, _srgb / 12.92,
                           ((_srgb + 0.055) / 1.055) ** 2.4).astype(np.float32)
del _srgb


def _set_positions(mesh, positions):
    flat = np.ascontiguousarray(positions, dtype=np.float32).reshape(-1)
    position = mesh.attributes.get("position")
    if position is not None:  # Blender 3.5+: generic attribute, a plain copy (20x faster in 5.0)
        position.data.foreach_set("vector", flat)
    else:
        mesh.vertices.foreach_set("co", flat)


def _add_attribute(mesh, name, kind, field, values):
    attribute = mesh.attributes.new(name, kind, "POINT")
    attribute.data.foreach_set(field, values.reshape(-1))
    return attribute


def fill_point_mesh(mesh, cloud):
    """Writes ``cloud``'s positions and attributes into the empty ``mesh``."""
    n = int(cloud.positions.shape[0])
    mesh.vertices.add(n)
    _set_positions(mesh, cloud.positions)
    if cloud.normals is not None:
        _add_attribute(mesh, NORMAL_ATTRIBUTE, "FLOAT_VECTOR", "vector",
                       np.ascontiguousarray(cloud.normals, dtype=np.float32))
    if cloud.intensity is not None:
        _add_attribute(mesh, "intensity", "FLOAT", "value",
                       np.ascontiguousarray(cloud.intensity, dtype=np.float32))
    if cloud.colors is not None:
        rgba = np.empty((n, 4), dtype=np.float32)
        rgba[:, 3] = 1.0
        rgba[:, :3] = _SRGB_TO_LINEAR[cloud.colors]
        _add_attribute(mesh, COLOR_ATTRIBUTE, "FLOAT_COLOR", "color", rgba)
        colors = mesh.color_attributes
        colors.active_color = colors[COLOR_ATTRIBUTE]
        colors.render_color_index = colors.active_color_index
    if cloud.classification is not None:
        _add_attribute(mesh, "classification", "INT", "value",
                       np.ascontiguousarray(cloud.classification, dtype=np.int32))
    mesh.update()
    return mesh


def create_point_cloud_object(collection, cloud, name="Scan"):
    """A new object named ``name`` (Blender adds .001 on a clash) in ``collection``
    with ``cloud`` as a vertex-only mesh; see the module docstring."""
    mesh = bpy.data.meshes.new(name)
    fill_point_mesh(mesh, cloud)
    obj = bpy.data.objects.new(name, mesh)
    origin = np.asarray(cloud.origin, dtype=np.float64)
    obj[ORIGIN_PROPERTY] = [float(v) for v in origin]  # doubles: georeferenced values survive
    obj[UNITS_PROPERTY] = str(cloud.units)
    # IDProperties hold no string lists in 3.4: one path per line.
    obj[SOURCES_PROPERTY] = "\n".join(str(s) for s in cloud.sources)
    obj[DROPPED_PROPERTY] = int(cloud.dropped_nonfinite)
    collection.objects.link(obj)
    return obj


def point_material(use_colors):
    """The material of the displayed points: the ``color`` attribute in EEVEE/Cycles
    when ``use_colors`` (an Attribute node reads black where there is none), else grey."""
    name = "asiswalk scan colours" if use_colors else "asiswalk scan points"
    material = bpy.data.materials.get(name)
    if material is not None:
        return material
    material = bpy.data.materials.new(name)
    material.diffuse_color = (0.8, 0.8, 0.8, 1.0)
    if use_colors:
        if bpy.app.version < (5, 0, 0):   # 5.0: always node-based (use_nodes deprecated)
            material.use_nodes = True
        nodes = material.node_tree.nodes
        bsdf = next(n for n in nodes if n.type == "BSDF_PRINCIPLED")
        attribute = nodes.new("ShaderNodeAttribute")
        attribute.attribute_name = COLOR_ATTRIBUTE
        attribute.location = (-300, 200)
        material.node_tree.links.new(attribute.outputs["Color"], bsdf.inputs["Base Color"])
    return material


def add_point_display(obj, radius=0.01):
    """Makes the vertex-only scan visible: a Geometry Nodes modifier "Mesh to Points"
    (``radius`` metres) with a material showing its colours. Returns the modifier."""
    group, group_in, group_out = new_geometry_node_group("asiswalk scan points")
    to_points = group.nodes.new("GeometryNodeMeshToPoints")
    to_points.inputs["Radius"].default_value = float(radius)
    set_material = group.nodes.new("GeometryNodeSetMaterial")
    set_material.inputs["Material"].default_value = point_material(
        COLOR_ATTRIBUTE in obj.data.attributes)
    group.links.new(group_in.outputs[0], to_points.inputs["Mesh"])
    group.links.new(to_points.outputs["Points"], set_material.inputs["Geometry"])
    group.links.new(set_material.outputs["Geometry"], group_out.inputs[0])
    modifier = obj.modifiers.new(POINTS_MODIFIER, "NODES")
    modifier.node_group = group
    return modifier
