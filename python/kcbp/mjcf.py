"""MJCF text for the harness: a scene without the kcbp plugin (MuJoCo's own collisions), and
two-geom "pair models" that pose one geom against another."""
import os
import xml.etree.ElementTree as ET

import numpy as np

PLUGIN = "kcbp.collision"
TYPE_NAMES = {0: "plane", 1: "hfield", 2: "sphere", 3: "capsule", 4: "ellipsoid", 5: "cylinder", 6: "box", 7: "mesh", 8: "sdf"}


def _absolute_dirs(root, model_dir):
    """from_xml_string has no base folder: make the compiler's asset folders absolute."""
    compiler = root.find("compiler")
    if compiler is None:
        compiler = ET.Element("compiler")
        root.insert(0, compiler)
    for key in ("meshdir", "texturedir", "assetdir"):
        if key in compiler.attrib:
            compiler.set(key, os.path.normpath(os.path.join(model_dir, compiler.get(key))))
    if "meshdir" not in compiler.attrib and "assetdir" not in compiler.attrib:
        compiler.set("meshdir", model_dir)
    for inc in root.iter("include"):
        inc.set("file", os.path.normpath(os.path.join(model_dir, inc.get("file"))))


def scene_xml(path, with_plugin):
    """The model at `path` as XML text, with or without kcbp (without: every <plugin> of kcbp
    removed, so MuJoCo collides those geoms itself)."""
    root = ET.parse(path).getroot()
    _absolute_dirs(root, os.path.dirname(os.path.abspath(path)))
    if not with_plugin:
        instances = set()
        for ext in root.findall("extension"):
            for pl in ext.findall("plugin"):
                if pl.get("plugin") == PLUGIN:
                    instances |= {i.get("name") for i in pl.findall("instance")}
                    ext.remove(pl)
            if len(ext) == 0:
                root.remove(ext)
        for parent in root.iter():
            for child in list(parent):
                if child.tag == "plugin" and child.get("instance") in instances:
                    parent.remove(child)
    return ET.tostring(root, encoding="unicode")


def plugin_config(path):
    """The <config> pairs of the scene's first kcbp instance, to build pair models the same way."""
    root = ET.parse(path).getroot()
    for pl in root.iter("plugin"):
        if pl.get("plugin") == PLUGIN:
            inst = pl.find("instance")
            if inst is not None:
                return {c.get("key"): c.get("value") for c in inst.findall("config")}
    return {}


def _nums(a):
    return " ".join(f"{x:.17g}" for x in np.asarray(a, dtype=float).ravel())


class Shape:
    """One geom, enough to rebuild it elsewhere: type name, MuJoCo size, and for a mesh its
    vertices (in the geom frame, as MuJoCo stores them) and faces."""

    def __init__(self, type, size, vertices=None, faces=None, name="", rgba=(0.7, 0.7, 0.7, 1)):
        self.type, self.size, self.name, self.rgba = type, np.asarray(size, float), name, rgba
        self.vertices = None if vertices is None else np.asarray(vertices, float)
        self.faces = None if faces is None else np.asarray(faces, np.int64)

    @staticmethod
    def from_model(m, g):
        import mujoco
        t = TYPE_NAMES[int(m.geom_type[g])]
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or f"geom{g}"
        if t == "mesh":
            i = int(m.geom_dataid[g])
            va, vn = m.mesh_vertadr[i], m.mesh_vertnum[i]
            fa, fn = m.mesh_faceadr[i], m.mesh_facenum[i]
            return Shape(t, m.geom_size[g], m.mesh_vert[va:va + vn].copy(), m.mesh_face[fa:fa + fn].copy(), name,
                         tuple(m.geom_rgba[g]))
        return Shape(t, m.geom_size[g], name=name, rgba=tuple(m.geom_rgba[g]))

    def geom_xml(self, geom_name, mesh_name, plugin):
        attrs = f'name="{geom_name}" type="{self.type}" rgba="{_nums(self.rgba)}"'
        if self.type == "mesh":
            attrs += f' mesh="{mesh_name}"'
        else:
            attrs += f' size="{_nums(self.size)}"'
        attrs += ' mass="1"' if self.type != "plane" else ""
        inner = '<plugin instance="kcbp"/>' if plugin and self.type == "mesh" else ""
        return f"<geom {attrs}>{inner}</geom>"

    def mesh_xml(self, mesh_name):
        # shell inertia: open meshes (a bowl, a hole) have no volume; the frame is re-read from the data anyway
        return (f'<mesh name="{mesh_name}" inertia="shell" vertex="{_nums(self.vertices)}" '
                f'face="{" ".join(str(int(x)) for x in self.faces.ravel())}"/>')


def pair_xml(a, b, plugin, config=None):
    """A model with geom A fixed in the world and geom B on a free body (so MuJoCo's parent filter,
    which spares the world body, lets them collide). `plugin`: mesh geoms carry kcbp."""
    config = config or {}
    ext = ""
    if plugin:
        cfg = "".join(f'<config key="{k}" value="{v}"/>' for k, v in config.items())
        ext = f'<extension><plugin plugin="{PLUGIN}"><instance name="kcbp">{cfg}</instance></plugin></extension>'
    assets = "".join(s.mesh_xml(n) for s, n in ((a, "mesh_a"), (b, "mesh_b")) if s.type == "mesh")
    return (f'<mujoco model="pair"><option gravity="0 0 0"/>{ext}<asset>{assets}</asset><worldbody>'
            f'{a.geom_xml("A", "mesh_a", plugin)}<body name="B"><freejoint/>{b.geom_xml("B", "mesh_b", plugin)}</body>'
            f'</worldbody></mujoco>')
