#!/usr/bin/env bash
# Installs what the firmware scripts need if it is missing: QEMU and the ARM binutils (apt),
# flip-link and defmt-print (cargo), the thumbv7em-none-eabihf target (rustup). ci.sh and hil.sh
# source it.
SUDO=""
[ "$(id -u)" = 0 ] || SUDO=sudo
if ! command -v qemu-system-arm >/dev/null || ! command -v arm-none-eabi-size >/dev/null; then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends qemu-system-arm binutils-arm-none-eabi >/dev/null
fi
# unoptimized: a third less build time, and the tools only link and decode a few kilobytes of log
command -v flip-link >/dev/null || cargo install --locked --debug flip-link
command -v defmt-print >/dev/null || cargo install --locked --debug defmt-print
rustup target add thumbv7em-none-eabihf >/dev/null
