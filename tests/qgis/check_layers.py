#!/usr/bin/python3
"""Open every layer of a dataset's layer schema in real QGIS and render them.

Usage (headless):
    QT_QPA_PLATFORM=offscreen /usr/bin/python3 tests/qgis/check_layers.py \
        --dbname DB --schema ds_example --expect expect.json --png out.png

`expect.json` maps each layer to {"count": n, "type": "PointZ" | "LineStringZ" |
"MultiPolygonZ"}; `--srid` is the CRS every layer must have. For each layer the
script asserts, through the `postgres` provider (views need a named key:
key='id'), that the layer is valid, has the expected feature count, WKB type and
CRS, and that its default style came from public.layer_styles (the doors are
red, stair nodes orange, subspace nodes white, edges of the navigation graph
that a wheelchair cannot use are dashed). Then it renders all layers to a PNG and
checks that the image is not blank. Prints one line per check; exit status 0
only when every check passed.
"""

import json
import sys

# qgis_common first: it sets QT_QPA_PLATFORM before QGIS is loaded.
from qgis_common import (
    MIN_NONBLANK_PIXELS,
    MIN_RED_PIXELS,
    PIXEL_STEP,
    arg_parser,
    check,
    count_pixels,
    extent_of,
    finish,
    is_red,
    render,
    start_qgis,
)
from qgis.core import QgsDataSourceUri, QgsVectorLayer, QgsWkbTypes
from qgis.PyQt.QtGui import QColor


def open_layer(args, name):
    uri = QgsDataSourceUri()
    uri.setConnection(args.host, str(args.port), args.dbname, args.user, "")
    uri.setDataSource(args.schema, name, "geom", "", "id")
    return QgsVectorLayer(uri.uri(False), name, "postgres")


def is_orange(c):
    return c.red() >= 230 and 100 <= c.green() <= 170 and c.blue() <= 40


def symbol_for(renderer, feature, context):
    syms = renderer.symbolsForFeature(feature, context)
    return syms[0] if syms else None


def main():
    ap = arg_parser()
    ap.add_argument("--schema", required=True)
    ap.add_argument("--srid", type=int, required=True)
    ap.add_argument("--expect", required=True)
    ap.add_argument("--png", required=True)
    args = ap.parse_args()
    expect = json.load(open(args.expect))

    app = start_qgis()
    from qgis.core import Qgis, QgsProviderRegistry

    check("postgres" in QgsProviderRegistry.instance().providerList(),
          "QGIS %s started with the postgres provider" % Qgis.QGIS_VERSION)

    layers = {}
    for name, exp in expect.items():
        lyr = open_layer(args, name)
        if not check(lyr.isValid(), "%s: valid postgres layer (%s)" % (name, lyr.error().summary() if not lyr.isValid() else "key id")):
            continue
        layers[name] = lyr
        n = lyr.featureCount()
        check(n == exp["count"], "%s: %d features (expected %d)" % (name, n, exp["count"]))
        wkb = QgsWkbTypes.displayString(lyr.wkbType())
        check(wkb == exp["type"], "%s: geometry type %s (expected %s)" % (name, wkb, exp["type"]))
        crs = lyr.crs()
        check(crs.isValid() and crs.postgisSrid() == args.srid,
              "%s: CRS %s (expected SRID %d)" % (name, crs.authid(), args.srid))
        # Every feature has a geometry of the layer's type (the typmod cast worked).
        bad = sum(1 for f in lyr.getFeatures() if f.hasGeometry() and f.geometry().wkbType() != lyr.wkbType())
        check(bad == 0, "%s: every geometry is %s (%d are not)" % (name, wkb, bad))
        # The default style came from layer_styles: the renderer is ours, not QGIS's random single symbol.
        exp_renderer = exp.get("renderer")
        if exp_renderer:
            got = lyr.renderer().type() if lyr.renderer() else None
            check(got == exp_renderer, "%s: default style applied, renderer %s (expected %s)" % (name, got, exp_renderer))

    from qgis.core import QgsRenderContext

    ctx = QgsRenderContext()
    if "doors" in layers:
        r = layers["doors"].renderer()
        c = r.symbol().color() if r.type() == "singleSymbol" else QColor()
        check(is_red(c), "doors: symbol colour %s is red" % c.name())
    if "stair_nodes" in layers:
        r = layers["stair_nodes"].renderer()
        c = r.symbol().color() if r.type() == "singleSymbol" else QColor()
        check(is_orange(c), "stair_nodes: symbol colour %s is orange" % c.name())
    if "nodes" in layers:
        r = layers["nodes"].renderer()
        cats = {c.value(): c.symbol().color() for c in r.categories()} if r.type() == "categorizedSymbol" else {}
        check("subspace" in cats and cats["subspace"].name() == "#ffffff", "nodes: subspace nodes white (%s)" % {k: v.name() for k, v in cats.items()})
        check("door" in cats and is_red(cats["door"]), "nodes: door nodes red")
        check("stair" in cats and is_orange(cats["stair"]), "nodes: stair nodes orange")
    if "spaces" in layers:
        r = layers["spaces"].renderer()
        cats = r.categories() if r.type() == "categorizedSymbol" else []
        colours = {c.symbol().color().name() for c in cats}
        n = expect["spaces"]["count"]
        check(len(cats) == n, "spaces: one category per space (%d)" % len(cats))
        check(len(colours) >= min(n, 5), "spaces: coloured by space (%d colours)" % len(colours))
    if "navigation_edges" in layers:
        lyr = layers["navigation_edges"]
        r = lyr.renderer()
        r.startRender(ctx, lyr.fields())
        styles = {}
        for f in lyr.getFeatures():
            s = symbol_for(r, f, ctx)
            pen = s.symbolLayer(0).penStyle() if s is not None else None
            styles.setdefault(bool(f["wheelchair"]), set()).add(int(pen) if pen is not None else None)
        r.stopRender(ctx)
        # Qt.SolidLine = 1, Qt.DashLine = 2
        check(styles.get(True) == {1}, "navigation_edges: wheelchair edges solid (%s)" % styles.get(True))
        check(styles.get(False) == {2}, "navigation_edges: edges closed to wheelchairs dashed (%s)" % styles.get(False))

    # Render every layer (polygons at the bottom, points on top).
    order = [n for n in ["navigation_nodes", "doors", "stair_nodes", "navigation_edges", "connectivity_edges",
                         "wall_voxels", "walkable_voxels", "spaces"] if n in layers]
    extent = extent_of([layers[n] for n in order], 1.1)
    crs = layers[order[0]].crs() if order else None
    img, seconds = render([layers[n] for n in order], extent, (1000, 600), crs)
    check(img.save(args.png, "PNG"), "rendered %s in %.2f s" % (args.png, seconds))
    # Not blank: count the pixels that differ from the white background; doors must show red.
    nonwhite, red = count_pixels(img)
    check(nonwhite > MIN_NONBLANK_PIXELS,
          "render: %d non-background pixels (of %d sampled)" % (nonwhite, img.width() * img.height() // PIXEL_STEP**2))
    check(red > MIN_RED_PIXELS, "render: %d red (door) pixels" % red)
    print("render_seconds=%.3f nonblank_pixels=%d" % (seconds, nonwhite), flush=True)

    return finish(app)


if __name__ == "__main__":
    sys.exit(main())
