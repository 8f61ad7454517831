"""XML attribute values quoted as xml.sax.saxutils.quoteattr quotes them.

The standard library's module imports urllib.request (and with it http.client and ssl, about
20 ms) for a reader no run uses. quoteattr is short; the files written stay the same bytes.
"""

from __future__ import annotations

_ENTITIES = (("&", "&amp;"), (">", "&gt;"), ("<", "&lt;"), ("\n", "&#10;"), ("\r", "&#13;"), ("\t", "&#9;"))


def quoteattr(data: str) -> str:
    """data escaped and quoted for use as an attribute value (xml.sax.saxutils.quoteattr's rules)."""
    for char, entity in _ENTITIES:  # the ampersand first
        data = data.replace(char, entity)
    if '"' not in data:
        return f'"{data}"'
    if "'" not in data:
        return f"'{data}'"
    return '"%s"' % data.replace('"', "&quot;")
