#!/usr/bin/env bash
# Install Debian's QGIS (python3-qgis) for the headless QGIS test, within a time budget.
# Exit 0 when QGIS is usable afterwards, 1 otherwise (the QGIS test then reports itself skipped, with the reason).
set -uo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
if /usr/bin/python3 -c "import qgis.core" >/dev/null 2>&1; then exit 0; fi
BUDGET="${QGIS_INSTALL_BUDGET:-600}"
echo "setup-qgis: installing python3-qgis (budget ${BUDGET}s)" >&2
DEBIAN_FRONTEND=noninteractive timeout "$BUDGET" $SUDO apt-get install -y -qq --no-install-recommends python3-qgis qgis-providers >/tmp/indoorload-qgis-install.log 2>&1
if /usr/bin/python3 -c "import qgis.core" >/dev/null 2>&1; then
  echo "setup-qgis: QGIS ready" >&2; exit 0
fi
echo "setup-qgis: QGIS could not be installed in ${BUDGET}s (see /tmp/indoorload-qgis-install.log)" > /tmp/indoorload-qgis-skip-reason
exit 1
