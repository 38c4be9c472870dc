"""One adapter for writing baked animation in Blender 3.4 and in 4.4+/5.x.

Blender 3.4 keeps F-curves on ``Action.fcurves``; 4.4 introduced slotted actions
(``action.slots``, ``action.layers[].strips[].channelbag(slot).fcurves``) and 5.0
removed ``Action.fcurves``. ``BakeAction`` hides that: it makes a *new* action with
a versioned name (never reusing one of the user's: ``asiswalk_walk``,
``asiswalk_walk.001``, ...), assigns it to the data-block (keeping the user's
previous action alive with a fake user), and writes whole F-curves at once:
``keyframe_points.add(n)`` + ``foreach_set("co")`` + ``foreach_set("interpolation")``.

    bake = BakeAction(armature_object, "asiswalk_walk")
    bake.write("location", frames, xyz)                       # (n,) and (n, 3)
    bake.write('pose.bones["thigh.L"].rotation_euler', frames, angles, group="thigh.L")
"""
import bpy
import numpy as np

_INTERPOLATION = {item.identifier: item.value
                  for item in bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items}


def slotted_actions():
    """True where actions hold slots and layers (Blender 4.4+)."""
    return "slots" in bpy.types.Action.bl_rna.properties


def unique_action_name(base):
    """``base`` if no action has that name, else the first free ``base.001``, ``base.002``..."""
    if base not in bpy.data.actions:
        return base
    number = 1
    while "%s.%03d" % (base, number) in bpy.data.actions:
        number += 1
    return "%s.%03d" % (base, number)


def _channelbag(action, slot):
    try:
        from bpy_extras.anim_utils import action_ensure_channelbag_for_slot
    except ImportError:          # 4.4/4.5: build the layer, strip and channelbag here
        layer = action.layers[0] if action.layers else action.layers.new("Layer")
        strip = layer.strips[0] if layer.strips else layer.strips.new(type="KEYFRAME")
        return strip.channelbag(slot, ensure=True)
    return action_ensure_channelbag_for_slot(action, slot)


class BakeAction:
    """A new action assigned to ``id_data``, with bulk F-curve writing."""

    def __init__(self, id_data, base_name="asiswalk_walk"):
        self.id_data = id_data
        anim = id_data.animation_data or id_data.animation_data_create()
        previous = anim.action
        if previous is not None and previous.users <= 1:
            previous.use_fake_user = True     # the user's action stays in the file
        self.action = bpy.data.actions.new(unique_action_name(base_name))
        self.slot = None
        if slotted_actions():
            self.slot = self.action.slots.new(id_type=id_data.id_type, name=id_data.name)
            self._fcurves = _channelbag(self.action, self.slot).fcurves
            anim.action = self.action
            anim.action_slot = self.slot
        else:
            self._fcurves = self.action.fcurves
            anim.action = self.action

    @property
    def fcurves(self):
        """The F-curves of this bake (``Action.fcurves`` or the slot's channelbag's)."""
        return self._fcurves

    def new_fcurve(self, data_path, index=0, group=None):
        if self.slot is not None:
            return self._fcurves.new(data_path, index=index, group_name=group or "")
        return self._fcurves.new(data_path, index=index, action_group=group or "")

    def write_curve(self, data_path, index, frames, values, group=None,
                    interpolation="LINEAR"):
        """One F-curve with a key at each of ``frames`` (n,) holding ``values`` (n,)."""
        frames = np.asarray(frames, dtype=np.float32).reshape(-1)
        values = np.asarray(values, dtype=np.float32).reshape(-1)
        if frames.shape != values.shape:
            raise ValueError("frames (%d) and values (%d) differ in length for %s[%d]"
                             % (len(frames), len(values), data_path, index))
        fcurve = self.new_fcurve(data_path, index, group)
        points = fcurve.keyframe_points
        points.add(len(frames))
        co = np.empty(2 * len(frames), dtype=np.float32)
        co[0::2] = frames
        co[1::2] = values
        points.foreach_set("co", co)
        points.foreach_set("interpolation",
                           np.full(len(frames), _INTERPOLATION[interpolation], dtype=np.int32))
        fcurve.update()
        return fcurve

    def write(self, data_path, frames, values, group=None, interpolation="LINEAR"):
        """F-curves for every component of ``values`` (n,) or (n, k): index 0..k-1."""
        values = np.asarray(values, dtype=np.float32)
        if values.ndim == 1:
            return [self.write_curve(data_path, 0, frames, values, group, interpolation)]
        return [self.write_curve(data_path, i, frames, values[:, i], group, interpolation)
                for i in range(values.shape[1])]
