"""``movie``: an animation of the fracture.

Each frame of the atom dump (or every K-th, or a stage selection) is drawn
like a ``figures`` panel (``particles``, ``springs``, ``forces`` or
``cracks``; default ``cracks``: faint discs and springs and every broken
spring so far as a crack mark) and streamed to ffmpeg as raw RGBA
pixels, so memory does not grow with the number of frames. The output is
MP4 (H.264) through ffmpeg; when ffmpeg is missing, or the output name ends
in .gif, a GIF is written with Pillow (which keeps the palette frames in
memory: W x H bytes per frame).
"""
from __future__ import annotations

import argparse
import shutil
import subprocess
from pathlib import Path

import numpy as np

from .. import draw
from ..errors import AnalysisError
from ..run import Run
from . import common

KINDS = ("particles", "springs", "forces", "cracks")


class FfmpegWriter:
    """Raw RGBA frames into an ffmpeg process (H.264 MP4)."""

    def __init__(self, path: Path, width: int, height: int, fps: float, ffmpeg: str) -> None:
        self.path = path
        codec = ["-vcodec", "libx264", "-pix_fmt", "yuv420p", "-crf", "20"]
        cmd = [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba",
               "-s", f"{width}x{height}", "-r", f"{fps:g}", "-i", "-",
               "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"] + codec + [str(path)]
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)

    def write(self, rgba: memoryview) -> None:
        try:
            self.proc.stdin.write(rgba)
        except BrokenPipeError:
            err = self.proc.stderr.read().decode(errors="replace")
            raise AnalysisError(f"ffmpeg stopped: {err.strip()}", self.path) from None

    def close(self) -> None:
        self.proc.stdin.close()
        err = self.proc.stderr.read().decode(errors="replace")
        if self.proc.wait() != 0:
            raise AnalysisError(f"ffmpeg failed: {err.strip()}", self.path)


class GifWriter:
    def __init__(self, path: Path, width: int, height: int, fps: float) -> None:
        self.path = path
        self.size = (width, height)
        self.duration = int(round(1000.0 / fps))
        self.frames = []

    def write(self, rgba: memoryview) -> None:
        from PIL import Image
        im = Image.frombuffer("RGBA", self.size, bytes(rgba), "raw", "RGBA", 0, 1)
        self.frames.append(im.convert("RGB").convert("P", palette=Image.ADAPTIVE, colors=64))

    def close(self) -> None:
        if not self.frames:
            raise AnalysisError("no frame to write", self.path)
        self.frames[0].save(self.path, save_all=True, append_images=self.frames[1:],
                            duration=self.duration, loop=0)


def make_movie(run: Run, out: str | Path, stages: str = "all", every: int = 1,
               kind: str = "cracks", color: str = "fragment", fps: float = 10.0,
               width: float = 6.0, dpi: float = 120.0, fmax: float | None = None,
               ffmpeg: str | None = "auto", xcol: str | None = None,
               progress: bool | None = None) -> Path:
    if kind not in KINDS:
        raise AnalysisError(f"unknown movie kind {kind!r} (choose from {', '.join(KINDS)})")
    frames = run.atom_index.select(stages)
    if every > 1:
        frames = frames[::every] + ([frames[-1]] if (len(frames) - 1) % every else [])
    if not frames:
        raise AnalysisError("no frame selected", run.atom_index.label)
    # fixed axes: the union of the frames' boxes (known without reading them)
    boxes = [f.box for f in frames if f.box is not None]
    top = run.topology
    rmax = float(np.max(top.radius)) if top.radius is not None else 0.0
    if boxes:
        x0 = min(b.lo[0] for b in boxes) - rmax
        x1 = max(b.hi[0] for b in boxes) + rmax
        y0 = min(b.lo[1] for b in boxes) - rmax
        y1 = max(b.hi[1] for b in boxes) + rmax
        extent = (x0, x1, y0, y1)
    else:
        extent = common.extent_of([top.pos], rmax, 0.1)
    if kind == "forces" and fmax is None:
        fmax = 1.0
        bd = run.bond_dump
        if bd is None:
            raise AnalysisError("the forces movie needs the bond dump (--bonds)")
        # scale from the frame with the most tension/compression among a few samples
        for info in frames[:: max(1, len(frames) // 8)]:
            st = run.bonds_at(info.step, True)
            if len(st):
                fmax = max(fmax, float(np.max(np.abs(st.fn))))
    xlabel = None
    if xcol:
        from ..thermo import thermo_table
        if not run.files.log:
            raise AnalysisError("--label needs the LAMMPS log (--log)")
        t = thermo_table(run.files.log, ["Step", xcol])
        xlabel = (t.col("Step"), t.col(xcol), t.names[1])
    aspect = (extent[3] - extent[2]) / (extent[1] - extent[0])
    h_in = width * aspect + 0.4
    fig = draw.new_figure(width, h_in, dpi)
    wpx, hpx = fig.canvas.get_width_height()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    exe = shutil.which("ffmpeg") if ffmpeg == "auto" else ffmpeg
    if out.suffix.lower() == ".gif" or not exe:
        if out.suffix.lower() != ".gif":
            out = out.with_suffix(".gif")
            run.warn(f"ffmpeg not found: writing a GIF ({out}) instead")
        writer = GifWriter(out, wpx, hpx, fps)
    else:
        if not out.suffix:
            out = out.with_suffix(".mp4")
        writer = FfmpegWriter(out, wpx, hpx, fps, exe)
    ok = False
    try:
        for snap in run.trajectory.iterate(frames, progress, "movie"):
            fig.clear()
            ax = fig.add_axes([0.01, 0.01, 0.98, (h_in - 0.4) / h_in])
            sd = common.stage_data(run, snap, kind == "forces", prefer="breaks")
            title = f"step {snap.step}"
            if xlabel is not None:
                title += f"   {xlabel[2]} = {np.interp(snap.step, xlabel[0], xlabel[1]):.4g}"
            title += f"   broken {len(sd.broken)}"
            draw.setup_space(ax, extent, title)
            if kind == "particles":
                common.draw_particles(ax, run, sd, color)
            elif kind == "springs":
                common.draw_springs(ax, sd)
            elif kind == "forces":
                common.draw_forces(ax, sd, fmax)
            else:
                common.draw_cracks(ax, run, sd)
            fig.canvas.draw()
            writer.write(fig.canvas.buffer_rgba())
        ok = True
    finally:
        if ok:
            writer.close()
        elif isinstance(writer, FfmpegWriter):
            writer.proc.kill()
            writer.proc.wait()
    return out


def add_parser(sub, parents) -> None:
    p = sub.add_parser("movie", parents=parents, help="animation of the fracture (MP4 through "
                       "ffmpeg, GIF without it)", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--stages", default="all", help="frames, as for figures (default all)")
    p.add_argument("--every", type=int, default=1, help="every K-th selected frame")
    p.add_argument("--kind", choices=KINDS, default="cracks")
    p.add_argument("--color", choices=common.COLOR_MODES, default="fragment",
                   help="disc colours for --kind particles")
    p.add_argument("--fps", type=float, default=10.0)
    p.add_argument("--width", type=float, default=6.0, help="inches")
    p.add_argument("--dpi", type=float, default=120.0)
    p.add_argument("--fmax", type=float, help="force of the full colour scale (--kind forces)")
    p.add_argument("--label", dest="xcol", help="thermo column shown in the title (with --log)")
    p.add_argument("--gif", action="store_true", help="write a GIF even if ffmpeg is there")
    p.add_argument("-o", "--out", default="fracture.mp4")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    run = common.run_from_args(args)
    out = Path(args.out)
    if args.gif:
        out = out.with_suffix(".gif")
    path = make_movie(run, out, args.stages, args.every, args.kind, args.color, args.fps,
                      args.width, args.dpi, args.fmax, "auto", args.xcol, args.progress)
    print(path)
    return 0
