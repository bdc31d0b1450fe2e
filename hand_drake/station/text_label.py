"""A line of text as a textured quad mesh (Wavefront OBJ + MTL + PNG) for Meshcat.

Drake's Meshcat draws shapes and meshes but no text, so the viewer's status label is a
mesh: one rectangle whose texture is the text, rendered with Pillow in matplotlib's DejaVu
Sans (both installed with matplotlib). Drake's ``Meshcat.SetObject`` sends the OBJ with its
material and texture, so the label shows live and in the static HTML.

The quad lies in its frame's x–z plane, facing −y, centred on the origin: text runs along
+x and up along +z.
"""

from __future__ import annotations

from pathlib import Path

from matplotlib import font_manager
from PIL import Image, ImageDraw, ImageFont

FONT_PX = 40  # rendered glyph size, px: sharp at the label's few centimetres on screen
PAD_PX = 10
TEXT_RGB = (255, 255, 255)
BACKGROUND_RGB = (28, 32, 48)


def _font():
    return ImageFont.truetype(font_manager.findfont("DejaVu Sans"), FONT_PX)


def write_label_mesh(text: str, directory, stem: str, *, height_m: float = 0.025) -> Path:
    """Writes ``<stem>.obj``, ``<stem>.mtl`` and ``<stem>.png`` into ``directory``: ``text`` on a
    quad ``height_m`` tall (m) and as wide as the text needs. Returns the OBJ's path."""
    directory = Path(directory)
    font = _font()
    left, top, right, bottom = ImageDraw.Draw(Image.new("RGB", (1, 1))).textbbox((0, 0), text, font=font)
    width_px, height_px = right - left + 2 * PAD_PX, bottom - top + 2 * PAD_PX
    image = Image.new("RGB", (width_px, height_px), BACKGROUND_RGB)
    ImageDraw.Draw(image).text((PAD_PX - left, PAD_PX - top), text, font=font, fill=TEXT_RGB)
    image.save(directory / f"{stem}.png")
    half_w, half_h = 0.5 * height_m * width_px / height_px, 0.5 * height_m
    (directory / f"{stem}.mtl").write_text(
        f"newmtl label\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nmap_Kd {stem}.png\n")
    obj = directory / f"{stem}.obj"
    obj.write_text(
        f"mtllib {stem}.mtl\n"
        f"v {-half_w} 0 {-half_h}\nv {half_w} 0 {-half_h}\nv {half_w} 0 {half_h}\nv {-half_w} 0 {half_h}\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 -1 0\nusemtl label\n"
        "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")
    return obj
