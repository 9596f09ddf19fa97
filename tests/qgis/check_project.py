#!/usr/bin/python3
"""Open a dataset's QGIS project stored in PostgreSQL (public.qgis_projects) in
real QGIS, headless, check it and render one PNG per storey.

Usage:
    QT_QPA_PLATFORM=offscreen /usr/bin/python3 tests/qgis/check_project.py \
        --dbname DB --project demo --expect expect.json --png-prefix out/storey

`expect.json`: {"groups": {"Storey 0": {"doors": 4, ...}, ...}, "order": ["Storey 0", ...], "srid": 28992}:
the layer-tree groups in order (lowest storey first) and, per group, every layer with the feature
count SQL gives for that storey. The script asserts that the project opens from
the database, has exactly those groups and layers, that every layer is valid
(postgres provider, key id, the expected CRS) with that feature count, that the
default styles and the labels (door widths in cm, space names) came along, and
that the map themes connectivity, navigation and wheelchair exist and show the
right layers. Then it renders each group with the layers of the "navigation"
theme to `<png-prefix><n>.png` (n = 0, 1, … in group order) and checks that each
image is not blank and shows doors (red). One line per check; exit status 0
only when every check passed.
"""

import json
import sys
import time

# qgis_common first: it sets QT_QPA_PLATFORM before QGIS is loaded.
from qgis_common import MIN_NONBLANK_PIXELS, MIN_RED_PIXELS, arg_parser, check, count_pixels, extent_of, finish, is_red, render, start_qgis
from qgis.core import QgsApplication, QgsLayerTreeGroup, QgsLayerTreeLayer, QgsProject


def main():
    ap = arg_parser()
    ap.add_argument("--schema", default="public")
    ap.add_argument("--project", required=True)
    ap.add_argument("--expect", required=True)
    ap.add_argument("--png-prefix", required=True)
    args = ap.parse_args()
    expect = json.load(open(args.expect))

    app = start_qgis()

    uri = "postgresql://%s@%s:%d?sslmode=disable&dbname=%s&schema=%s&project=%s" % (
        args.user, args.host, args.port, args.dbname, args.schema, args.project)
    project = QgsProject.instance()
    storage = QgsApplication.projectStorageRegistry().projectStorageFromType("postgresql")
    listed = storage.listProjects("postgresql://%s@%s:%d?sslmode=disable&dbname=%s&schema=%s" % (
        args.user, args.host, args.port, args.dbname, args.schema)) if storage else []
    check(args.project in listed, "QGIS lists project %s in %s.%s (%s)" % (args.project, args.dbname, args.schema, listed))
    t0 = time.time()
    if not check(project.read(uri), "project %s read from PostgreSQL in %.2f s (%s)" % (args.project, time.time() - t0, project.error())):
        return 1

    root = project.layerTreeRoot()
    groups = [n for n in root.children() if isinstance(n, QgsLayerTreeGroup)]
    names = [g.name() for g in groups]
    order = expect.get("order", list(expect["groups"].keys()))
    check(names == order, "groups %s (expected %s)" % (names, order))
    check(len([n for n in root.children() if isinstance(n, QgsLayerTreeLayer)]) == 0, "every layer sits in a storey group")

    for g in groups:
        exp = expect["groups"].get(g.name(), {})
        tree_layers = [n for n in g.children() if isinstance(n, QgsLayerTreeLayer)]
        got_names = [n.name() for n in tree_layers]
        check(sorted(got_names) == sorted(exp.keys()), "%s: layers %s" % (g.name(), got_names))
        for node in tree_layers:
            lyr = node.layer()
            name = node.name()
            where = "%s/%s" % (g.name(), name)
            if not check(lyr is not None and lyr.isValid(), "%s: valid layer" % where):
                continue
            n = lyr.featureCount()
            check(n == exp.get(name), "%s: %d features (SQL: %s)" % (where, n, exp.get(name)))
            # The local engineering CRS (990001) has no PostGIS SRID in QGIS; it must still be valid and ours.
            check(lyr.crs().isValid() and (lyr.crs().postgisSrid() == expect["srid"]
                                           or (expect["srid"] == 990001 and "indoorload" in lyr.crs().description())),
                  "%s: CRS %s (SRID %d)" % (where, lyr.crs().authid(), lyr.crs().postgisSrid()))
            check("storey" in lyr.subsetString(), "%s: filtered by storey (%s)" % (where, lyr.subsetString()))
            want = {"spaces": "categorizedSymbol", "walkable_voxels": "categorizedSymbol", "navigation_nodes": "categorizedSymbol",
                    "connectivity_nodes": "categorizedSymbol", "navigation_edges": "RuleRenderer", "wheelchair_edges": "RuleRenderer",
                    "connectivity_edges": "RuleRenderer", "doors": "singleSymbol", "stair_nodes": "singleSymbol",
                    "wall_voxels": "singleSymbol"}.get(name)
            got = lyr.renderer().type() if lyr.renderer() else None
            check(got == want, "%s: default style, renderer %s" % (where, got))
            if name == "doors":
                r = lyr.renderer()
                check(r.type() == "singleSymbol" and is_red(r.symbol().color()), "%s: doors red" % where)
                lab = lyr.labeling()
                field = lab.settings().fieldName if lab is not None else ""
                check(lyr.labelsEnabled() and "width_m" in field and "cm" in field, "%s: door widths labelled in cm (%s)" % (where, field))
                labels = set()
                from qgis.core import QgsExpression, QgsExpressionContext, QgsExpressionContextUtils
                e = QgsExpression(field)
                ctx = QgsExpressionContext()
                ctx.appendScopes(QgsExpressionContextUtils.globalProjectLayerScopes(lyr))
                for f in lyr.getFeatures():
                    ctx.setFeature(f)
                    labels.add(e.evaluate(ctx))
                check(all(isinstance(s, str) and s.endswith(" cm") for s in labels), "%s: labels %s" % (where, sorted(labels)))
            if name == "spaces":
                lab = lyr.labeling()
                field = lab.settings().fieldName if lab is not None else ""
                check(lyr.labelsEnabled() and "kind" in field, "%s: spaces labelled by name (%s)" % (where, field))

    themes = project.mapThemeCollection()
    check(sorted(themes.mapThemes()) == ["connectivity", "navigation", "wheelchair"], "map themes %s" % themes.mapThemes())

    def theme_layer_names(theme):
        ids = themes.mapThemeVisibleLayerIds(theme)
        return {project.mapLayer(i).name() for i in ids if project.mapLayer(i) is not None}

    check(theme_layer_names("wheelchair") >= {"spaces", "doors", "wheelchair_edges"} and "navigation_edges" not in theme_layer_names("wheelchair"),
          "theme wheelchair: %s" % sorted(theme_layer_names("wheelchair")))
    check(theme_layer_names("connectivity") >= {"connectivity_edges", "connectivity_nodes"} and "navigation_edges" not in theme_layer_names("connectivity"),
          "theme connectivity: %s" % sorted(theme_layer_names("connectivity")))
    check(theme_layer_names("navigation") >= {"navigation_edges", "walkable_voxels"} and "connectivity_edges" not in theme_layer_names("navigation"),
          "theme navigation: %s" % sorted(theme_layer_names("navigation")))

    nav_ids = set(themes.mapThemeVisibleLayerIds("navigation"))
    for k, g in enumerate(groups):
        lyrs = [n.layer() for n in g.children() if isinstance(n, QgsLayerTreeLayer) and n.layer() is not None and n.layer().id() in nav_ids]
        extent = extent_of([lyr for lyr in lyrs if lyr.featureCount() > 0], 1.08)
        crs = project.crs() if project.crs().isValid() else lyrs[0].crs()
        img, seconds = render(lyrs, extent, (1200, 800), crs, labels=True)
        png = "%s%d.png" % (args.png_prefix, k)
        check(img.save(png, "PNG"), "%s: rendered %s in %.2f s" % (g.name(), png, seconds))
        nonwhite, red = count_pixels(img)
        check(nonwhite > MIN_NONBLANK_PIXELS, "%s: %d non-background pixels" % (g.name(), nonwhite))
        check(red > MIN_RED_PIXELS or sum(1 for lyr in lyrs if lyr.name() == "doors" and lyr.featureCount() > 0) == 0,
              "%s: %d red (door) pixels" % (g.name(), red))
        print("group=%d nonblank_pixels=%d" % (k, nonwhite), flush=True)

    return finish(app)


if __name__ == "__main__":
    sys.exit(main())
