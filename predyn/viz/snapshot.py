"""Screenshots of the viewer page with a headless Chromium (Debian's, driven by Playwright).

    python -m predyn.viz.snapshot PAGE --out PNG [--time T] [--size 1200x800] [--controls]

PAGE is a standalone HTML file (from :func:`predyn.viz.export_html`) or a viewer URL. WebGL
renders in software (SwiftShader), so this works without a GPU or display. Playwright's Python
package is a test dependency; the browser is the system's ``/usr/bin/chromium`` (``apt-get
install chromium``), never one downloaded by ``playwright install``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from predyn.errors import InputError

CHROMIUM = Path("/usr/bin/chromium")
#: Flags for headless Chromium in a container: no sandbox (root), WebGL by SwiftShader, and no
#: background traffic (updates, sync, QUIC) that a test machine has no use for.
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]
INSTALL_HINT = "apt-get install chromium"

#: True once the page's viewer exists and holds the predyn scene and its animation clip.
SCENE_READY_JS = """() => {
    if (typeof viewer === "undefined" || !document.querySelector("canvas")) return false;
    const root = viewer.scene_tree.children["meshcat"];
    const predyn = root && root.children["predyn"];
    const skeleton = predyn && predyn.children["skeleton"];
    return !!skeleton && Object.keys(skeleton.children).length > 0
        && viewer.animator.actions.length > 0;
}"""


def launch_chromium(playwright):
    """A headless Chromium from ``/usr/bin/chromium`` (InputError when it is not installed)."""
    if not CHROMIUM.exists():
        raise InputError(f"{CHROMIUM} not found: {INSTALL_HINT}")
    return playwright.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)


def page_url(page: str | Path) -> str:
    """A URL for ``page``: unchanged if it is one, ``file://`` for a path."""
    text = str(page)
    if "://" in text:
        return text
    path = Path(text).resolve()
    if not path.is_file():
        raise InputError("no such file", file=text)
    return path.as_uri()


def snapshot(page: str | Path, out: str | Path, *, time: float | None = None,
             size: tuple[int, int] = (1200, 800), controls: bool = False,
             timeout_s: float = 30.0) -> Path:
    """Load ``page``, pause its clip at ``time`` seconds (default: as loaded) and write a PNG.

    With ``controls`` the page's control panel (with the animation's play/pause/time/speed) is
    opened. Returns the PNG path.
    """
    from playwright.sync_api import sync_playwright

    from predyn.atomic import atomic_write

    url = page_url(page)
    with sync_playwright() as pw:
        browser = launch_chromium(pw)
        try:
            view = browser.new_page(viewport={"width": size[0], "height": size[1]})
            view.goto(url)
            view.wait_for_function(SCENE_READY_JS, timeout=timeout_s * 1000)
            if time is not None:
                view.evaluate("(t) => { viewer.animator.play(); viewer.animator.pause();"
                              " viewer.animator.seek(t); viewer.animator.display_progress(t); }",
                              float(time))
            if controls:
                view.evaluate("() => { viewer.gui.open(); viewer.gui.__folders['Scene']"
                              " && viewer.gui.__folders['Scene'].close(); }")
            view.wait_for_timeout(400)
            png = view.screenshot()
        finally:
            browser.close()
    return atomic_write(Path(out), lambda fh: fh.write(png), mode="wb")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m predyn.viz.snapshot",
                                     description="Screenshot of a predyn viewer page.")
    parser.add_argument("page", help="standalone HTML file or viewer URL")
    parser.add_argument("--out", type=Path, required=True, help="PNG to write")
    parser.add_argument("--time", type=float, default=None, help="clip time to show (s)")
    parser.add_argument("--size", default="1200x800", help="viewport WIDTHxHEIGHT (px)")
    parser.add_argument("--controls", action="store_true", help="open the control panel")
    args = parser.parse_args(argv)
    try:
        w, h = (int(x) for x in args.size.lower().split("x"))
        out = snapshot(args.page, args.out, time=args.time, size=(w, h), controls=args.controls)
    except (InputError, ValueError) as exc:
        print(f"snapshot: error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
