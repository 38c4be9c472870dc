"""The few bpy calls whose spelling differs between Blender 3.4 and 5.x, in one place."""
import bpy


def eevee_engine() -> str:
    """EEVEE's engine id: BLENDER_EEVEE (3.x, 5.x) or BLENDER_EEVEE_NEXT (4.2 to 4.5)."""
    items = bpy.types.RenderSettings.bl_rna.properties["engine"].enum_items.keys()
    for name in ("BLENDER_EEVEE_NEXT", "BLENDER_EEVEE"):
        if name in items:
            return name
    raise RuntimeError("this Blender has no EEVEE render engine")


WORKBENCH_ENGINE = "BLENDER_WORKBENCH"  # the same id in every version


def new_geometry_node_group(name: str):
    """A geometry node group with one Geometry input and one Geometry output socket,
    its Group Input and Group Output nodes; returns (group, input_node, output_node).

    Blender 4.0 replaced ``group.inputs/outputs.new`` by ``group.interface.new_socket``.
    """
    group = bpy.data.node_groups.new(name, "GeometryNodeTree")
    if hasattr(group, "interface"):
        group.interface.new_socket("Geometry", in_out="INPUT", socket_type="NodeSocketGeometry")
        group.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    else:
        group.inputs.new("NodeSocketGeometry", "Geometry")
        group.outputs.new("NodeSocketGeometry", "Geometry")
    group_in = group.nodes.new("NodeGroupInput")
    group_out = group.nodes.new("NodeGroupOutput")
    group_in.location = (-400, 0)
    group_out.location = (400, 0)
    return group, group_in, group_out
