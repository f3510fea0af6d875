"""Reports of an Explanation: text (rich markup), JSON and Markdown (text.py), the goal list
as a graph of needs in DOT and SVG (graph.py), and one self-contained HTML page (html.py)."""

from .graph import as_dot, needs_svg
from .html import as_html
from .text import TITLES, as_json, as_markdown, as_text

__all__ = ["TITLES", "as_dot", "as_html", "as_json", "as_markdown", "as_text", "needs_svg"]
