"""The "asiswalk" tab of the 3D view's sidebar."""
import bpy

from . import scan_import
from .operators_scan import ASISWALK_OT_import_scan


class ASISWALK_PT_scan(bpy.types.Panel):
    bl_idname = "ASISWALK_PT_scan"
    bl_label = "Scan"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "asiswalk"

    def draw(self, context):
        layout = self.layout
        layout.operator(ASISWALK_OT_import_scan.bl_idname, icon="IMPORT")
        obj = context.active_object
        if obj is None or scan_import.ORIGIN_PROPERTY not in obj or obj.type != "MESH":
            return
        col = layout.column(align=True)
        col.label(text="%s: %d points" % (obj.name, len(obj.data.vertices)))
        origin = obj[scan_import.ORIGIN_PROPERTY]
        col.label(text="Origin %.2f, %.2f, %.2f m" % tuple(origin))
        attrs = [a for a in ("intensity", scan_import.COLOR_ATTRIBUTE, "classification",
                             scan_import.NORMAL_ATTRIBUTE) if a in obj.data.attributes]
        col.label(text="Attributes: " + (", ".join(attrs) if attrs else "none"))


CLASSES = (ASISWALK_PT_scan,)
