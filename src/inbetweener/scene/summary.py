"""What ``inbetweener check`` says of a scene: layers, shots, frames, duration, what it uses."""

from __future__ import annotations

from typing import Any

from .timeline import Scene

__all__ = ["summary", "summary_text"]


def summary(scene: Scene) -> dict[str, Any]:
    layers = []
    for lm, layer in zip(scene.model.layers, scene.layers, strict=True):
        carried = None
        if lm.carried_by is not None:
            c = lm.carried_by
            carried = {"layer": c.layer, "part": c.part, "tip": c.tip, "base": c.base}
        layers.append(
            {
                "name": lm.name,
                "start": layer.start,
                "frames": layer.duration,
                "after": lm.after,
                "opacity": lm.opacity,
                "visible": lm.visible,
                "carried_by": carried,
                "shots": [
                    {"kind": shot.kind, "frames": clip.duration}
                    for shot, clip in zip(lm.shots, layer.clips, strict=True)
                ],
            }
        )
    return {
        "canvas": {"width": scene.width, "height": scene.height, "fps": scene.fps},
        "frames": scene.frame_count,
        "duration": scene.duration,
        "layers": layers,
        "drawings": sorted(scene.drawings),
        "figures": list(scene.uses.get("figures", ())),
        "surfaces": list(scene.uses.get("surfaces", ())),
    }


def summary_text(info: dict[str, Any], *, name: str) -> str:
    c = info["canvas"]
    lines = [
        f"{name}: ok: {info['frames']} frames, {info['duration']:.2f} s at {c['fps']:g} fps, "
        f"{c['width']}x{c['height']}",
        f"{len(info['layers'])} layer(s), bottom to top:",
    ]
    for layer in info["layers"]:
        shots = ", ".join(f"{s['kind']} ({s['frames']})" for s in layer["shots"])
        extra = []
        if layer["start"]:
            extra.append(f"starts at frame {layer['start']:g}")
        if layer["after"] == "hide":
            extra.append("hidden after its last shot")
        if layer["opacity"] < 1:
            extra.append(f"opacity {layer['opacity']:g}")
        if not layer["visible"]:
            extra.append("not shown")
        if layer["carried_by"]:
            cb = layer["carried_by"]
            how = (
                f"part {cb['part']!r}"
                if cb["part"] is not None
                else (f"points {cb['tip']} and {cb['base']}")
            )
            extra.append(f"carried by layer {cb['layer']!r}, {how}")
        more = f"; {'; '.join(extra)}" if extra else ""
        lines.append(f"  {layer['name']}: {layer['frames']} frames: {shots}{more}")
    lines.append(f"drawings: {', '.join(info['drawings']) or 'none'}")
    if info["figures"]:
        lines.append(f"figures: {', '.join(info['figures'])}")
    if info["surfaces"]:
        lines.append(f"surfaces: {', '.join(info['surfaces'])}")
    return "\n".join(lines)
