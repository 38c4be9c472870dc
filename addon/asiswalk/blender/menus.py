"""The add-on's entries in Blender's menus."""
import bpy

from .operators_scan import ASISWALK_OT_import_scan

CLASSES = ()

IMPORT_LABEL = "Laser Scan (.ply .pcd .xyz .pts .txt .csv .las .laz .e57)"


def _menu_import(self, context):
    self.layout.operator(ASISWALK_OT_import_scan.bl_idname, text=IMPORT_LABEL)


def register_extra():
    bpy.types.TOPBAR_MT_file_import.append(_menu_import)


def unregister_extra():
    bpy.types.TOPBAR_MT_file_import.remove(_menu_import)
