#!/usr/bin/env bash
# Regenerates the UI's font subsets: DejaVu Sans (licence: DejaVu-LICENSE.txt) and Hack (Hack-LICENSE.txt). egui picks a face per
# grapheme cluster by its base character, so θ̂, q̇ and ẋ shape with their combining marks only in a face
# that has both: this subset comes first in the viewer's and the HUD's proportional family. (DejaVu Sans
# Mono draws a mark in a cell of its own, beside the letter, so the UI sets no estimate in monospace.)
# Needs fontTools (`pip install fonttools`), Debian's fonts-dejavu-core and egui's font crate in Cargo's
# registry (the sources).
set -euo pipefail
cd "$(dirname "$0")"
ranges="U+0020-007E,U+00A0-017F,U+0300-036F,U+0370-03FF,U+1D40,U+1E00-1EFF,U+2000-206F,U+2070-209F,U+2190-21FF,U+2200-22FF,U+2500-259F,U+25A0-25FF"
pyftsubset /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf --unicodes="$ranges" --layout-features='*' --output-file=DejaVuSans-ui.ttf
# Hack, the monospace face (egui_plot's readouts), for ASCII and Latin-1 only: egui falls back to the DejaVu
# subset behind it for any other character, and the page downloads 120 kB less (gzipped).
hack=$(ls "${CARGO_HOME:-$HOME/.cargo}"/registry/src/*/epaint_default_fonts-0.37.*/fonts/Hack-Regular.ttf | tail -n 1)
pyftsubset "$hack" --unicodes="U+0020-007E,U+00A0-00FF,U+2026,U+2212" --layout-features='*' --output-file=Hack-ui.ttf
# θ̂ as one precomposed glyph (θ with the circumflex centred over it, made from the font's own two glyphs),
# at U+E000 (private use) and as a ccmp ligature of θ + U+0302: egui (0.37) shapes θ̂ into it, because its
# mark-positioned circumflex is lost at some sizes (12.5 and 13 px, egui's body text, among them; see
# docs/VIEWER.md), and plotters' bitmap text, which places every glyph at the pen, draws U+E000.
python3 - <<'PY'
from fontTools.ttLib import TTFont
from fontTools.pens.boundsPen import BoundsPen
from fontTools.ttLib.tables._g_l_y_f import Glyph, GlyphComponent
font = TTFont("DejaVuSans-ui.ttf")
cmap = font.getBestCmap()
theta, hat = cmap[0x03B8], cmap[0x0302]
glyf, hmtx, gs = font["glyf"], font["hmtx"], font.getGlyphSet()
def bounds(name):
    pen = BoundsPen(gs)
    gs[name].draw(pen)
    return pen.bounds
tx0, _, tx1, ty1 = bounds(theta)
hx0, hy0, hx1, _ = bounds(hat)
# The hat's centre over θ's centre, its foot 120 units (6 % of the em) above θ's top, so that a gap shows
# even at 9 px.
dx = round((tx0 + tx1) / 2 - (hx0 + hx1) / 2)
dy = max(0, round(ty1 + 120 - hy0))
composite = Glyph()
composite.numberOfContours = -1
composite.components = []
for name, x, y in [(theta, 0, 0), (hat, dx, dy)]:
    c = GlyphComponent()
    c.glyphName, c.x, c.y, c.flags = name, x, y, 0
    composite.components.append(c)
glyf["theta_hat"] = composite
hmtx["theta_hat"] = hmtx[theta]
assert "theta_hat" in font.getGlyphOrder()
for table in font["cmap"].tables:
    if table.isUnicode():
        table.cmap[0xE000] = "theta_hat"
# The ligature, appended to the font's own ccmp feature (its other lookups stay).
from fontTools.ttLib.tables import otTables
gsub = font["GSUB"].table
subst = otTables.LigatureSubst()
subst.Format = 1
subst.ligatures = {theta: [otTables.Ligature()]}
subst.ligatures[theta][0].LigGlyph = "theta_hat"
subst.ligatures[theta][0].Component = [hat]
subst.ligatures[theta][0].CompCount = 2
lookup = otTables.Lookup()
lookup.LookupType = 4
lookup.LookupFlag = 0
lookup.SubTable = [subst]
lookup.SubTableCount = 1
gsub.LookupList.Lookup.append(lookup)
gsub.LookupList.LookupCount = len(gsub.LookupList.Lookup)
index = gsub.LookupList.LookupCount - 1
ccmp = [r for r in gsub.FeatureList.FeatureRecord if r.FeatureTag == "ccmp"]
assert ccmp, "no ccmp feature to extend"
for record in ccmp:
    record.Feature.LookupListIndex.append(index)
    record.Feature.LookupCount = len(record.Feature.LookupListIndex)
font.save("DejaVuSans-ui.ttf")
PY
