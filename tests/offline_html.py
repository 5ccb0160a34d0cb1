"""What a single HTML page would fetch from anywhere but itself (for the Meshcat recordings)."""

import base64
import re
from html.parser import HTMLParser

_LOADING = {"script": "src", "img": "src", "iframe": "src", "link": "href", "source": "src", "video": "src",
            "audio": "src", "embed": "src", "object": "data", "track": "src"}


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.loads, self.scripts, self._in_script = [], [], False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag in _LOADING and attrs.get(_LOADING[tag]):
            self.loads.append(attrs[_LOADING[tag]])
        self._in_script = tag == "script"
        if self._in_script:
            self.scripts.append("")

    def handle_endtag(self, tag):
        if tag == "script":
            self._in_script = False

    def handle_data(self, data):
        if self._in_script:
            self.scripts[-1] += data


def external_loads(page: str):
    """(what the page would load from outside itself, the payloads of its data: fetches).

    Outside loads are the src/href/data attributes of resource elements that are not data: URLs,
    CSS url(...)/@import of anything but data:, and, in the page's own scripts (all but the first,
    the viewer's library), a fetch() of anything but a data: URL or a call of the viewer's
    connect() (its WebSocket)."""
    p = _Page()
    p.feed(page)
    outside = [u for u in p.loads if not u.startswith("data:")]
    outside += [u for u in re.findall(r"""url\(\s*['"]?([^'")]+)""", page) if u.startswith(("http:", "https:", "//"))]
    outside += re.findall(r"@import\s+['\"]?(?:url\()?['\"]?(https?:[^'\")]+)", page)
    payloads = []
    for script in p.scripts[1:]:
        for target in re.findall(r"""fetch\(\s*(['"][^'"]*['"]|[^)'"]+)""", script):
            if not target.startswith(("'data:", '"data:')):
                outside.append(f"fetch({target[:60]})")
            else:
                payloads.append(base64.b64decode(target.strip("'\"").split(",", 1)[1]))
        outside += [f"connect({m[:60]})" for m in re.findall(r"\.connect\(([^)]*)\)", script)]
    return outside, payloads
