#!/usr/bin/env bash
# Installs SUMO (sumo, netconvert) from the distribution's packages if it is missing; the
# benchmark and co-simulation scripts source this before they start.
if ! command -v sumo >/dev/null || ! command -v netconvert >/dev/null; then
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends sumo >/dev/null
fi
