"""Scenes: layers of shots on a timeline, read from files and compiled to frames.

- :mod:`.model`: the file's structure (pydantic), whence the shipped JSON Schema;
- :mod:`.upgrade`: version 1 files as version 2;
- :mod:`.compile`: one compiler per shot kind (:data:`SHOT_COMPILERS`), layers, carrying;
- :mod:`.clips` and :mod:`.timeline`: frames computed when asked for, at any frame rate;
- :mod:`.load`: reading files, with errors that name the file and the JSON path.
"""

from ..frame import Frame, Layer
from .load import load_scene, scene_from_json, validate_scene
from .timeline import Scene

__all__ = ["Frame", "Layer", "Scene", "load_scene", "scene_from_json", "validate_scene"]
