#!/usr/bin/env python3
"""Writes docs/katex-header.html: the vendored KaTeX (docs/katex/) inlined, fonts included.

rustdoc puts the header into every page at every depth of the tree, so relative links to the
files would break; inlined, the equations render offline, locally and on docs.rs alike.
"""
import base64
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parent.parent
KATEX = ROOT / "docs" / "katex"
OUT = ROOT / "docs" / "katex-header.html"


def inline_fonts(css: str) -> str:
    """Each @font-face's src list becomes its WOFF2 file as a data: URI."""

    def woff2(match: re.Match) -> str:
        font = (KATEX / match.group(1)).read_bytes()
        return 'src:url(data:font/woff2;base64,%s) format("woff2")' % base64.b64encode(font).decode()

    out, count = re.subn(r'src:url\((fonts/[^)]+\.woff2)\) format\("woff2"\)(?:,url\([^)]*\) format\("[^"]*"\))*', woff2, css)
    if count == 0 or "url(fonts/" in out:
        raise SystemExit("katex.min.css: unexpected @font-face format")
    return out


def script(path: pathlib.Path) -> str:
    text = path.read_text(encoding="utf-8")
    if "</script" in text.lower():
        raise SystemExit(f"{path}: cannot be inlined (contains </script)")
    return text


css = inline_fonts((KATEX / "katex.min.css").read_text(encoding="utf-8"))
version = re.search(r"KaTeX (\d+\.\d+\.\d+)", (KATEX / "README.md").read_text()).group(1)
header = f"""<!-- KaTeX {version} (MIT licence, docs/katex/LICENSE), inlined by
     scripts/katex-header.py: do not edit. Inline math is $...$, display math is $$...$$. -->
<style>{css}</style>
<style>
/* rustdoc scrolls wide blocks sideways (overflow-x: auto), which makes the vertical overflow of
   inline formulas' struts scroll too: show a scrollbar only for real width. */
.docblock > p, .docblock > ul, .docblock > ol {{ overflow-y: hidden; }}
</style>
<script>{script(KATEX / "katex.min.js")}</script>
<script>{script(KATEX / "contrib" / "auto-render.min.js")}</script>
<script>
document.addEventListener("DOMContentLoaded", function () {{
  renderMathInElement(document.body, {{
    delimiters: [
      {{ left: "$$", right: "$$", display: true }},
      {{ left: "$", right: "$", display: false }},
    ],
    ignoredTags: ["script", "noscript", "style", "textarea", "pre", "code"],
  }});
}});
</script>
"""
OUT.write_text(header, encoding="utf-8")
print(f"wrote {OUT.relative_to(ROOT)} ({len(header.encode()) // 1024} KiB)")
