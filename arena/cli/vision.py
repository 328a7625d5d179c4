"""arena vision IMAGE [--json] [--draw OUT.png]: what vision sees in a screenshot.

Prints the Scene: the sling (MBR box, scale, reference point), the ground, and every
object with its type, shape, bounding box, centre, angle and area; --json prints the
whole Scene as one JSON object (vertices included); --draw writes the image with the
Scene drawn over it (docs/vision.md)."""

from __future__ import annotations

import argparse
import math

import cv2

from arena.cli.options import add_command
from arena.files import read_image, write_png
from arena.vision import segment
from arena.vision.draw import draw
from arena.vision.scene import Scene


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = add_command(subparsers, "vision", "segment a screenshot into a Scene (sling, terrain, objects, birds)", __doc__)
    p.add_argument("image", help="a screenshot (PNG, JPEG, ...), normally 840 x 480")
    p.add_argument("--json", action="store_true", help="print the Scene as one JSON object")
    p.add_argument("--draw", metavar="OUT.png", help="write the image with the Scene drawn over it")
    p.add_argument("--threads", type=int, help="OpenCV threads (default: OpenCV's choice)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Segment ``args.image``; exit code 0 if a sling was found, 2 if the scene is empty."""
    if args.threads is not None:
        cv2.setNumThreads(args.threads)
    image = read_image(args.image)
    scene = segment(image)
    if args.json:
        print(scene.to_json())
    else:
        print(describe(scene))
    if args.draw:
        write_png(args.draw, draw(image, scene))
        if not args.json:
            print(f"wrote {args.draw}")
    return 2 if scene.empty else 0


def describe(scene: Scene) -> str:
    """The Scene as readable lines."""
    lines = []
    if scene.sling:
        s = scene.sling
        lines.append(f"sling: box {s.bbox}, scale {s.scale}, reference point {s.reference_point}")
    else:
        lines.append(f"sling: none ({scene.reason})")
    lines.append(f"ground: y = {scene.ground}" if scene.ground is not None else "ground: none")
    if scene.sling_bird:
        lines.append(
            f"bird on the sling: {scene.sling_bird.colour}; queue: "
            + (", ".join(b.colour for b in scene.queue) or "empty")
        )
    for b in scene.flying:
        lines.append(f"bird in flight: {b.colour} at ({b.centre[0]:.1f}, {b.centre[1]:.1f})")
    for o in (*scene.hills, *scene.objects):
        extra = f" r {o.radius:.1f}" if o.radius else f" {o.size[0]:.1f} x {o.size[1]:.1f}"
        angle = f" angle {math.degrees(o.angle):.1f} deg" if o.shape.value == "rect" else ""
        lines.append(
            f"{o.type.label:10} {o.shape.value:8} box {o.bbox} centre ({o.centre[0]:.1f}, {o.centre[1]:.1f})"
            f"{extra}{angle} area {o.area:.0f}{' hollow' if o.hollow else ''}"
        )
    if scene.trajectory:
        lines.append(f"trajectory: {len(scene.trajectory)} dots")
    lines.append(
        f"{len(scene.objects)} objects, {len(scene.hills)} terrain pieces, {len(scene.birds)} birds "
        f"in {scene.seconds * 1000:.1f} ms"
    )
    return "\n".join(lines)
