"""What tests/qgis/check_layers.py and check_project.py share: the check log,
starting and stopping headless QGIS, rendering layers to an image and counting
the image's non-background and red (door) pixels.

Imported by the scripts from their own folder (Python puts a script's folder
first on sys.path), under QGIS's Python (/usr/bin/python3 with python3-qgis).
"""

import argparse
import os
import sys
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from qgis.core import (  # noqa: E402
    QgsApplication,
    QgsMapRendererSequentialJob,
    QgsMapSettings,
    QgsRectangle,
)
from qgis.PyQt.QtCore import QSize  # noqa: E402
from qgis.PyQt.QtGui import QColor  # noqa: E402

#: Background of every rendered map (RGB).
BACKGROUND = (255, 255, 255)
#: Every PIXEL_STEP-th pixel in x and in y is sampled when counting.
PIXEL_STEP = 2
#: A render with at most this many sampled non-background pixels is blank.
MIN_NONBLANK_PIXELS = 2000
#: A render showing doors has more than this many sampled red pixels.
MIN_RED_PIXELS = 10

FAILURES = []


def arg_parser():
    """An argument parser with the PostgreSQL connection: --host, --port,
    --user (defaults: the test server) and --dbname (required)."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=5432)
    ap.add_argument("--user", default="postgres")
    ap.add_argument("--dbname", required=True)
    return ap


def check(ok, what):
    """Print one `ok`/`FAIL` line; remember a failure. Returns `ok`."""
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        FAILURES.append(what)
    return ok


def is_red(c):
    """The door colour of the default styles."""
    return c.red() >= 200 and c.green() <= 60 and c.blue() <= 60


def start_qgis():
    """Start headless QGIS with Debian's prefix; returns the application."""
    QgsApplication.setPrefixPath("/usr", True)
    app = QgsApplication([], False)
    app.initQgis()
    return app


def extent_of(layers, scale):
    """The combined extent of `layers`, scaled by `scale` about its centre."""
    extent = QgsRectangle()
    extent.setMinimal()
    for lyr in layers:
        extent.combineExtentWith(lyr.extent())
    extent.scale(scale)
    return extent


def render(layers, extent, size, crs=None, labels=False):
    """Render `layers` (first on top) over `extent` to an image of `size`
    (width, height) in `crs` (the settings' default when None), with labels
    when asked. Returns (image, seconds the render took)."""
    settings = QgsMapSettings()
    settings.setLayers(layers)
    settings.setExtent(extent)
    settings.setOutputSize(QSize(*size))
    settings.setBackgroundColor(QColor(*BACKGROUND))
    if crs is not None:
        settings.setDestinationCrs(crs)
    if labels:
        settings.setFlag(QgsMapSettings.DrawLabeling, True)
    t0 = time.time()
    job = QgsMapRendererSequentialJob(settings)
    job.start()
    job.waitForFinished()
    return job.renderedImage(), time.time() - t0


def count_pixels(img):
    """(non-background, red) pixels among every PIXEL_STEP-th in x and y."""
    nonwhite = red = 0
    for y in range(0, img.height(), PIXEL_STEP):
        for x in range(0, img.width(), PIXEL_STEP):
            c = QColor(img.pixel(x, y))
            if (c.red(), c.green(), c.blue()) != BACKGROUND:
                nonwhite += 1
            if is_red(c):
                red += 1
    return nonwhite, red


def finish(app):
    """Stop QGIS; the exit status: 0 only when every check passed."""
    app.exitQgis()
    if FAILURES:
        print("%d check(s) failed" % len(FAILURES), file=sys.stderr)
        return 1
    return 0
