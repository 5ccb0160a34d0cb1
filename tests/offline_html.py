"""What a single HTML page would fetch from anywhere but itself (for the Meshcat recordings)."""

import base64
import re
from html.parser import HTMLParser
from urllib.parse import unquote_to_bytes

# attributes that make a browser fetch what they name (href on <a> only when followed, so not here)
_FETCHING = {"src", "srcset", "href", "poster", "data", "action", "formaction", "background", "xlink:href",
             "codebase", "manifest", "ping", "longdesc", "icon"}
# what a page's own script could do to reach the network
_SCRIPT_LOADS = [r"new\s+WebSocket\b", r"\bXMLHttpRequest\b", r"\bimport\s*\(", r"^\s*import\s", r"\bimportScripts\b",
                 r"\bEventSource\b", r"\bsendBeacon\b", r"\.(?:src|href|srcset)\s*=", r"\.connect\s*\(",
                 r"\blocation\s*(?:\.href\s*)?=", r"\bwindow\.open\s*\("]
_REMOTE = re.compile(rb"(?:https?|wss?|ftp):|//[a-z0-9.-]+\.[a-z]{2,}/", re.IGNORECASE)


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.loads, self.scripts, self.styles, self._in = [], [], [], None

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            value = (value or "").strip()
            if name in _FETCHING and value and not (tag == "a" and name == "href") and not value.startswith("#") \
                    and not value.lower().startswith("data:"):
                self.loads.append(value)
            if name == "style":
                self.styles.append(value)
        if tag == "meta" and dict(attrs).get("http-equiv", "").lower() == "refresh":
            self.loads.append(dict(attrs).get("content", ""))
        self._in = tag if tag in ("script", "style") else None
        if tag == "script":
            self.scripts.append("")
        elif tag == "style":
            self.styles.append("")

    def handle_endtag(self, tag):
        self._in = None

    def handle_data(self, data):
        if self._in == "script":
            self.scripts[-1] += data
        elif self._in == "style":
            self.styles[-1] += data


def _payload(url):
    head, _, body = url.partition(",")
    return base64.b64decode(body) if head.lower().endswith(";base64") else unquote_to_bytes(body)


def external_loads(page: str):
    """(what the page would load from outside itself, the payloads of its data: fetches).

    Outside loads: the fetching attributes (src, srcset, href but a link's, poster, …) of any element
    that are not data: URLs or fragments, a meta refresh, any CSS url() or @import but of data:, a
    URL inside a data: payload, and in the page's own scripts (all but the first, the viewer's
    library, which only defines what they call) a fetch() of anything but a data: URL, or a
    WebSocket, XMLHttpRequest, import, EventSource, beacon, src/href assignment, location change or
    the viewer's connect()."""
    p = _Page()
    p.feed(page)
    outside = list(p.loads)
    for css in p.styles:
        outside += [u for u in re.findall(r"""url\(\s*['"]?([^'")]+)""", css, re.I) if not u.lower().startswith("data:")]
        outside += re.findall(r"@import\s+[^;]+", css, re.I)
    payloads = []
    for script in p.scripts[1:]:
        for target in re.findall(r"""\bfetch\s*\(\s*(['"`][^'"`]*['"`]|[^)]*)""", script):
            url = target.strip("'\"` ")
            if target[:1] in "'\"`" and url.lower().startswith("data:"):
                payloads.append(_payload(url))
            else:
                outside.append(f"fetch({target[:60]})")
        for pattern in _SCRIPT_LOADS:
            outside += [m.group(0).strip() for m in re.finditer(pattern, script, re.M)]
    outside += [f"payload: {m.group(0).decode(errors='replace')}" for b in payloads for m in _REMOTE.finditer(b)]
    return outside, payloads
