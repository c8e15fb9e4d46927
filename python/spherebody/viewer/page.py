"""The built page (``page/``, made by ``npm run build`` in ``viewer/``) and the one-file
HTML of ``export-html``: the page's script inlined and the scene baked in as base64."""

from __future__ import annotations

import base64
import re
from importlib import resources

from .._files import write_atomic

_SCRIPT = re.compile(r'<script type="module" crossorigin src="\./assets/viewer\.js"></script>')


def page_dir():
    """The folder of the built page; a clear error when it has not been built."""
    d = resources.files(__package__).joinpath("page")
    if not d.joinpath("index.html").is_file():
        raise FileNotFoundError("the viewer page is not built: run `make build` (npm run build in viewer/)")
    return d


def index_html() -> str:
    return page_dir().joinpath("index.html").read_text(encoding="utf-8")


def standalone_html(scene: bytes) -> str:
    """One self-contained HTML file: no server, no network, the scene inside."""
    html = index_html()
    script = page_dir().joinpath("assets", "viewer.js").read_text(encoding="utf-8").replace("</script", "<\\/script")
    if not _SCRIPT.search(html):
        raise RuntimeError("viewer page: index.html does not load assets/viewer.js as expected")
    data = base64.b64encode(scene).decode("ascii")
    baked = f'<script type="application/octet-stream" id="spherebody-data">{data}</script>\n<script type="module">{script}</script>'
    return _SCRIPT.sub(lambda _: baked, html, count=1)


def write_standalone(scene: bytes, path) -> None:
    write_atomic(path, standalone_html(scene))
